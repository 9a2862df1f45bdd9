"""Where the rigid-body six-DoF IUT wrench estimate errs, on the plant's own matrices
(docs/models.md 4.3, "Why the rigid-body estimate falls short"): prints the figures that section
quotes. MplatController now uses the estimate fitted on the plant instead (its check against the
plant's response is tests/python/loops/test_six_dof.py); `rigid_estimate = true` gives this one back.

The model is the one `MvmsCB` steps (data/mvms_cb.plant, its feet on the large masses, 5 % damping
on every mode), in the frequency domain, with two idealisations of the loops:
- the MPLAT held at zero displacement: the six interferometer readings are constrained to zero,
  and the six MPLAT coil forces are the constraint's multipliers;
- the VIBISIO's loop an ideal sky-hook per DoF at the study's gain per unit inertia
  (824.83 N s/m over the 202.5 kg VIBISIO), a damper to the inertial frame at the vibisio.* ports.

The estimate is the one MplatController forms: M (S a_seismometers + I d'') minus the coils'
wrench, with the geometry file's matrices. Each estimate is reported per DoF over 0.03-10 Hz:
its gain range, and its largest reading of a unit component of another DoF (N or N m per N or N m,
as the test reads cross-talk).

Run from the repository root, with the test command's venv:
    target/venv/bin/python tools/estimate_analysis.py
"""

import json
import pathlib
import sys

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "python"))
from plant_file import Plant, assembled  # noqa: E402

DOFS = ["x", "y", "z", "rx", "ry", "rz"]
BAND = np.geomspace(0.03, 10.0, 61)
SKYHOOK_PER_MASS = 824.83 / 202.5  # 1/s: the study's vertical gain over the VIBISIO's mass [3.44]

plant = Plant(ROOT / "data" / "mvms_cb.plant")
geometry = json.loads((ROOT / "data" / "mvms_cb.geometry.json").read_text())
T, M, K, C_structure, _ = assembled(plant, xi=0.05)
n = M.shape[0]


def ports(names):
    return np.array([T.T @ plant.ports[name] for name in names]).T


coils = ports(geometry["mplat_actuators"]["outputs"])
seismometers = ports(geometry["seismometers"]["inputs"])
interferometers = ports(geometry["interferometers"]["inputs"])
top_plate = ports([f"top_plate.{d}" for d in DOFS])
vibisio = ports([f"vibisio.{d}" for d in DOFS])
S = np.array(geometry["seismometers"]["matrix"])
I = np.array(geometry["interferometers"]["matrix"])
wrench_of_forces = np.linalg.inv(np.array(geometry["mplat_actuators"]["matrix"]))
mplat_mass = np.array(geometry["mplat_mass"])
vibisio_mass = np.array(geometry["vibisio_mass"])


def responses(skyhook, frequencies):
    """Per frequency, for a unit IUT wrench component in each column: the structure's
    displacements u and the MPLAT coil forces F that hold the interferometers at zero."""
    C = C_structure + skyhook * vibisio @ vibisio_mass @ vibisio.T
    result = []
    for f in frequencies:
        w = 2 * np.pi * f
        bordered = np.zeros((n + 6, n + 6), complex)
        bordered[:n, :n] = K - w**2 * M + 1j * w * C
        bordered[:n, n:] = -coils
        bordered[n:, :n] = interferometers.T
        rhs = np.zeros((n + 6, 6), complex)
        rhs[:n] = top_plate
        x = np.linalg.solve(bordered, rhs)
        result.append((w, x[:n], x[n:]))
    return result


def estimate(skyhook, acceleration="sensors"):
    """The estimate's response to each unit IUT component, per frequency (6 x 6 each)."""
    out = []
    for w, u, F in responses(skyhook, BAND):
        if acceleration == "sensors":
            a = -(w**2) * (S @ (seismometers.T @ u) + I @ (interferometers.T @ u))
        else:  # the MPLAT's own acceleration at the top-plate centre
            a = -(w**2) * (top_plate.T @ u)
        H = mplat_mass @ a - wrench_of_forces @ F
        out.append(H)
    return np.array(out)


def fitted(skyhook):
    """The constant 6 x 15 estimate from the rigid-fit VIBISIO acceleration (the nine channels
    through S) and the six coil forces that is best, by least squares, over the band."""
    regressors = [np.vstack([-(w**2) * (S @ (seismometers.T @ u)), F]) for w, u, F in responses(skyhook, BAND)]
    columns = np.hstack([part for r in regressors for part in (r.real, r.imag)])
    targets = np.hstack([part for _ in regressors for part in (np.eye(6), np.zeros((6, 6)))])
    E = targets @ np.linalg.pinv(columns)
    return np.array([E @ r for r in regressors])


def db(x):
    return 20 * np.log10(np.abs(x))


def report(label, H):
    print(label)
    for d, name in enumerate(DOFS):
        gain = db(H[:, d, d])
        others = [j for j in range(6) if j != d]
        cross = db(np.abs(H[:, d, others]).max())
        print(f"  {name:2s} gain {gain.min():+6.2f} to {gain.max():+6.2f} dB, cross-talk {cross:+6.1f} dB")


if __name__ == "__main__":
    report("VIBISIO passive, the estimate from the sensors", estimate(0.0))
    study = estimate(SKYHOOK_PER_MASS)
    report("VIBISIO sky-hook at the study's gain, the estimate from the sensors", study)
    true = estimate(SKYHOOK_PER_MASS, acceleration="true")
    report("the same with the MPLAT's own acceleration (the load path alone)", true)
    print("  x per frequency: sensors / own acceleration (dB); x read from ry (dB)")
    for k in range(0, len(BAND), 5):
        print(f"    {BAND[k]:6.3f} Hz  {db(study[k, 0, 0]):+6.2f} / {db(true[k, 0, 0]):+6.2f}   {db(study[k, 0, 4]):+6.1f}")
    # The static calibration: the estimate's response at 1e-4 Hz, inverted.
    w, u, F = responses(SKYHOOK_PER_MASS, [1e-4])[0]
    at_dc = mplat_mass @ (-(w**2) * (S @ (seismometers.T @ u) + I @ (interferometers.T @ u))) - wrench_of_forces @ F
    calibration = np.linalg.inv(at_dc.real)
    report("with the static calibration (the DC response inverted)", np.array([calibration @ h for h in study]))
    report("a constant estimate fitted over the band", fitted(SKYHOOK_PER_MASS))
