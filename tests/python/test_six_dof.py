"""Issue 15: the six-DoF loops on the full Craig-Bampton plant (docs/models.md 3.5), run by
`mvms simulate`, libcosim and the FMPy master, and judged by transmissibilities that SciPy
estimates from the histories (Welch, Hann, 8192 points at 100 Hz, as the study reads them)."""

import subprocess

import numpy as np
import pytest
import scipy.signal as signal

from harness import FMU_DIR, ROOT
from masters import FmpyMaster, SystemStructure, run_libcosim

MVMS = ROOT / "target" / "release" / "mvms"
VIBISIO_ACTUATORS = ["ACT_VB_L_-X-Y", "ACT_VB_H_-X-Y", "ACT_VB_L_-X+Y", "ACT_VB_H_-X+Y", "ACT_VB_L_+X", "ACT_VB_H_+X"]
MPLAT_ACTUATORS = ["ACT_MP_L_+X", "ACT_MP_L_-X-Y", "ACT_MP_L_-X+Y", "ACT_MP_H_-X", "ACT_MP_H_+X-Y", "ACT_MP_H_+X+Y"]
DOFS = ["x", "y", "z", "rx", "ry", "rz"]
GAINS = ["g_" + d for d in DOFS]
#: The VIBISIO controller's limit per actuator (its start value, the study's 1 N).
LIMIT = 1.0


def simulate(system, output, *arguments):
    done = subprocess.run([str(MVMS), "simulate", str(system), "--quiet", "--output", str(output), *map(str, arguments)],
                          capture_output=True, text=True, timeout=900)
    assert done.returncode == 0, done.stderr
    names = open(output).readline().strip().split(",")
    data = np.loadtxt(output, delimiter=",", skiprows=1, ndmin=2)
    return {name: data[:, k] for k, name in enumerate(names)}


def transmissibility(x, y):
    """|H1| = |P_xy / P_xx| as MATLAB's tfestimate gives it, with its frequencies."""
    f, pxy = signal.csd(x, y, fs=100.0, window="hann", nperseg=8192)
    _, pxx = signal.welch(x, fs=100.0, window="hann", nperseg=8192)
    return f, np.abs(pxy / pxx)


def db(x):
    return 20.0 * np.log10(x)


def actuator_mode_cb(tmp_path, axis, closed, seed=None, extra=()):
    """1000 s of ground noise along `axis` only; open loop = every sky-hook gain 0."""
    record = [f"ground_{axis}.a0"] + [f"plant.a_vibisio_{d}" for d in DOFS] + [f"plant.a_top_plate_{d}" for d in DOFS]
    record += [f"plant.f_act_{a}" for a in VIBISIO_ACTUATORS + MPLAT_ACTUATORS]
    arguments = ["--record-interval", 0.01]
    for r in record:
        arguments += ["--record", r]
    for other in "xyz":
        if other != axis:
            arguments += ["--set", f"ground_{other}.k=0"]
    if seed is not None:
        arguments += ["--set", f"ground_{axis}.seed={seed}"]
    if not closed:
        for g in GAINS:
            arguments += ["--set", f"vibisio.{g}=0"]
    return simulate(FMU_DIR / "ActuatorModeCB.ssp", tmp_path / f"{axis}-{closed}.csv", *arguments, *extra)


def check_forces(history):
    for a in VIBISIO_ACTUATORS:
        force = np.abs(history[f"plant.f_act_{a}"])
        assert force.max() <= LIMIT * (1 + 1e-12), f"{a}: {force.max()} N"
        # Force mode: the coil current the amplifier drives is f / mu, within the coil's
        # 1.2 N / 2.5 N/A peak.
        assert force.max() / 2.5 <= 1.2 / 2.5
    for a in MPLAT_ACTUATORS:
        assert not np.any(history[f"plant.f_act_{a}"])


def test_the_vertical_loop_on_the_cb_plant_matches_the_2dof_loop_at_both_resonances(tmp_path):
    """Issue 15: vertical ground noise, the CB plant's VIBISIO and top-plate transmissibilities at
    0.45 and 0.93 Hz within 1 dB of the Mvms2Dof loop at the same gain (sky-hook alone, the same
    noise), and the open-loop peaks of both reduced."""
    # The 2DoF plant's viscous dampers give both vertical modes xi = 0.0649; the CB plant's modal
    # damping is set to the same ratio, so that the plants, not the loops, agree.
    same_damping = ["--set", "plant.xi=0.0649"]
    cb = actuator_mode_cb(tmp_path, "z", True, seed=1, extra=same_damping)
    cb_open = actuator_mode_cb(tmp_path, "z", False, seed=1, extra=same_damping)
    check_forces(cb)
    two_dof = simulate(FMU_DIR / "ActuatorMode.ssp", tmp_path / "2dof.csv", "--record-interval", 0.01,
                       "--record", "ground.a0", "--record", "plant.a1", "--record", "plant.a2",
                       "--set", "feedforward.c1_hat=0", "--set", "feedforward.k1_hat=0", "--set", "ground.seed=1")
    two_dof_open_loop = simulate(FMU_DIR / "ActuatorMode.ssp", tmp_path / "2dof-open.csv", "--record-interval", 0.01,
                       "--record", "ground.a0", "--record", "plant.a1", "--record", "plant.a2", "--set", "skyhook.g=0",
                       "--set", "feedforward.c1_hat=0", "--set", "feedforward.k1_hat=0", "--set", "ground.seed=1")
    for (cb_name, two_dof_name) in [("plant.a_vibisio_z", "plant.a1"), ("plant.a_top_plate_z", "plant.a2")]:
        f, ours = transmissibility(cb["ground_z.a0"], cb[cb_name])
        _, theirs = transmissibility(two_dof["ground.a0"], two_dof[two_dof_name])
        _, opened = transmissibility(cb_open["ground_z.a0"], cb_open[cb_name])
        for frequency in (0.45, 0.93):
            difference = db(np.interp(frequency, f, ours)) - db(np.interp(frequency, f, theirs))
            reduction = db(np.interp(frequency, f, opened)) - db(np.interp(frequency, f, ours))
            _, two_dof_open = transmissibility(two_dof_open_loop["ground.a0"], two_dof_open_loop[two_dof_name])
            open_difference = db(np.interp(frequency, f, opened)) - db(np.interp(frequency, f, two_dof_open))
            print(f"{cb_name} at {frequency} Hz: CB - 2DoF {difference:+.2f} dB (open loop {open_difference:+.2f}), reduced {reduction:.1f} dB")
            assert abs(difference) < 1.0
            assert reduction > 0.0


@pytest.mark.parametrize("axis,rocking", [("x", "ry"), ("y", "rx")])
def test_the_lateral_and_rocking_peaks_are_reduced(tmp_path, axis, rocking):
    """Issue 15: lateral ground noise; at the open-loop peaks of the lateral/rocking modes (0.3 to
    0.8 Hz: the facility's pairs near 0.39 and 0.64 Hz), the transmissibilities to the VIBISIO
    and to the top plate, in translation and in rocking. Every peak of the top plate, where the
    IUT sits, and every peak of the first pair drops by 10 dB at least. The second pair is
    mostly the MPLAT rocking on its own isolator, which the VIBISIO's loop reaches only through
    that isolator (as with the second vertical mode): the VIBISIO's own readings of it drop
    less (9.8 dB in translation, 5.7 dB in rocking at the defaults), which this test bounds at
    5 dB and docs/models.md 3.5 reports. No actuator leaves its limit."""
    closed = actuator_mode_cb(tmp_path, axis, True)
    opened = actuator_mode_cb(tmp_path, axis, False)
    check_forces(closed)
    ground = f"ground_{axis}.a0"
    failures = []
    for body in ("vibisio", "top_plate"):
        for dof in (axis, rocking):
            name = f"plant.a_{body}_{dof}"
            f, before = transmissibility(opened[ground], opened[name])
            _, after = transmissibility(closed[ground], closed[name])
            band = (f > 0.3) & (f < 0.8)
            peaks, _ = signal.find_peaks(db(before[band]), prominence=3.0)
            assert len(peaks) > 0, f"{name}: no open-loop peak in 0.3-0.8 Hz"
            for k in peaks:
                frequency = f[band][k]
                reduction = db(before[band][k] / after[band][k])
                print(f"{name}: open-loop peak {db(before[band][k]):.1f} dB at {frequency:.3f} Hz, reduced {reduction:.1f} dB")
                required = 5.0 if body == "vibisio" and frequency > 0.5 else 10.0
                if reduction < required:
                    failures.append(f"{name} at {frequency:.3f} Hz: {reduction:.1f} dB < {required}")
    assert not failures, failures


def test_the_actuator_mode_cb_loop_gives_the_same_histories_in_libcosim_fmpy_and_mvms_simulate(tmp_path):
    structure = SystemStructure("ActuatorModeCB")
    step, stop = 1e-3, 2.0
    record = [("plant", "a_vibisio_z"), ("plant", "a_top_plate_x"), ("plant", "a_vibisio_ry"),
              ("vibisio", "f_c_ACT_VB_L_-X-Y"), ("vibisio", "f_c_ACT_VB_H_+X")]
    times, libcosim, _ = run_libcosim(structure, step, stop, record)
    _, fmpy = FmpyMaster(structure).run(step, stop, record)
    fmpy = np.column_stack([fmpy[key] for key in record])
    ours = simulate(FMU_DIR / "ActuatorModeCB.ssp", tmp_path / "ours.csv", "--stop", stop, "--step", step,
                    *[a for c, v in record for a in ("--record", f"{c}.{v}")])
    m = len(times)
    for j, (c, v) in enumerate(record):
        key = f"{c}.{v}"
        assert np.any(ours[key] != 0.0), key
        assert np.array_equal(ours[key][:m], libcosim[(c, v)]), key
        assert np.array_equal(ours[key], fmpy[:, j]), key


def test_the_seismometer_array_is_twelve_band_passes_on_the_velocity():
    """Each channel: sensitivity x b s / ((s + a)(s + b)) on its velocity [3.38], and no channel
    leaks into another (SciPy's zero-order hold on the same transfer function)."""
    import control as ct
    from harness import Slave
    from test_blocks import assert_close, inputs, seismometer_tf, zoh_response

    step, n = 1e-4, 20_000
    channels = [f"seismometer{k}_{a}" for k in range(1, 5) for a in "xyz"]
    s = Slave("SeismometerArray", {"f_low": 0.02, "f_high": 50.0, "sensitivity": 1500.0})
    u = inputs(n, step, columns=12)
    y = s.run(u, [f"v_{c}" for c in channels], [f"volt_{c}" for c in channels], step)
    s.free()
    expected = zoh_response(1500.0 * seismometer_tf(0.02, 50.0) * ct.tf([1], [1]), u[:, :1], step)[:, 0]
    for k in range(12):
        assert_close(y[:, k], expected * (1 + 0.5 * k))


def test_the_vibisio_controller_is_a_skyhook_per_dof_through_the_geometry():
    """With the reference geometry: seismometer voltages of a rigid VIBISIO velocity in one DoF
    (built from the geometry file's own least-squares inverse: G = pinv of it) give, in that DoF
    only, the wrench -g H~(s) s v of [3.41], and the coil forces are the wrench through the
    actuator mapping (python-control on the same transfer function)."""
    import json
    import control as ct
    from harness import Slave
    from test_blocks import assert_close, zoh_response

    geometry = json.loads((ROOT / "data" / "mvms_cb.geometry.json").read_text())
    to_motion = np.array(geometry["seismometers"]["matrix"])            # 6 x 9
    kinematics = np.linalg.pinv(to_motion)                                # 9 x 6: channels of a motion
    to_forces = np.array(geometry["vibisio_actuators"]["matrix"])        # 6 x 6
    step, n, sensitivity = 1e-3, 20_000, 2000.0
    t = np.arange(n) * step
    velocity = 1e-6 * np.sin(TWO_PI * 0.5 * t) + 1e-7 * (t > 5.0)
    channels = [f"seismometer{k}_{a}" for k in range(1, 5) for a in "xyz"]
    limits = {f"f_sat_{a}": 0.0 for a in VIBISIO_ACTUATORS}
    settings = dict(limits, g_z=500.0, xi_z=0.5, f_int_z=0.02, g_ry=40.0, xi_ry=0.9, f_int_ry=0.005)
    for dof, gain, xi, f_int in ((2, 500.0, 0.5, 0.02), (4, 40.0, 0.9, 0.005)):
        s = Slave("VibisioController", settings)
        volts = np.zeros((n, 12))
        volts[:, :9] = sensitivity * np.outer(velocity, kinematics[:, dof])
        y = s.run(volts, [f"volt_{c}" for c in channels],
                  ["f_x", "f_y", "f_z", "m_x", "m_y", "m_z"] + [f"f_c_{a}" for a in VIBISIO_ACTUATORS], step)
        s.free()
        w = TWO_PI * f_int
        skyhook = -gain * ct.tf([1, 0, 0], [1, 2 * xi * w, w * w])
        expected = zoh_response(skyhook, velocity[:, None], step)[:, 0]
        assert_close(y[:, dof], expected, 1e-9)
        others = np.delete(y[:, :6], dof, axis=1)
        assert np.abs(others).max() < 1e-9 * np.abs(expected).max()
        assert_close(y[:, 6:], y[:, :6] @ to_forces.T, 1e-12)


TWO_PI = 2 * np.pi
