"""Issue 15: the six-DoF loops on the full Craig-Bampton plant (docs/models.md 3.5), run by
`mvms simulate`, libcosim and the FMPy master, and judged by transmissibilities that SciPy
estimates from the histories (Welch, Hann, 8192 points at 100 Hz, as the study reads them)."""

import json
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


def check_same_histories(tmp_path, name, step, stop, record):
    """libcosim, the FMPy master and `mvms simulate` on fmu/<name>.ssp: bit-identical histories;
    `mvms simulate` on one thread, on one per core (the default) and on three (more lanes than
    this machine has cores) alike."""
    structure = SystemStructure(name)
    times, libcosim, _ = run_libcosim(structure, step, stop, record)
    _, fmpy = FmpyMaster(structure).run(step, stop, record)
    fmpy = np.column_stack([fmpy[key] for key in record])
    ours = simulate(FMU_DIR / f"{name}.ssp", tmp_path / "ours.csv", "--stop", stop, "--step", step,
                    *[a for c, v in record for a in ("--record", f"{c}.{v}")])
    m = len(times)
    for j, (c, v) in enumerate(record):
        key = f"{c}.{v}"
        assert np.any(ours[key] != 0.0), key
        assert np.array_equal(ours[key][:m], libcosim[(c, v)]), key
        assert np.array_equal(ours[key], fmpy[:, j]), key
    for threads in (1, 3):
        lanes = simulate(FMU_DIR / f"{name}.ssp", tmp_path / f"threads{threads}.csv", "--stop", stop, "--step", step,
                         "--threads", threads, *[a for c, v in record for a in ("--record", f"{c}.{v}")])
        for c, v in record:
            assert np.array_equal(lanes[f"{c}.{v}"], ours[f"{c}.{v}"]), (threads, c, v)


@pytest.mark.libcosim
def test_the_actuator_mode_cb_loop_gives_the_same_histories_in_libcosim_fmpy_and_mvms_simulate(tmp_path):
    check_same_histories(tmp_path, "ActuatorModeCB", 1e-3, 2.0,
                         [("plant", "a_vibisio_z"), ("plant", "a_top_plate_x"), ("plant", "a_vibisio_ry"),
                          ("vibisio", "f_c_ACT_VB_L_-X-Y"), ("vibisio", "f_c_ACT_VB_H_+X")])


def test_the_seismometer_array_is_twelve_band_passes_on_the_velocity():
    """Each channel: sensitivity x b s / ((s + a)(s + b)) on its velocity [3.38], and no channel
    leaks into another (SciPy's zero-order hold on the same transfer function)."""
    import control as ct
    from harness import Slave
    from blocks import assert_close, inputs, seismometer_tf, zoh_response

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
    from blocks import assert_close, zoh_response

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


#: The IUT force estimate's band (issue 15): within 1 dB and 10 degrees of the applied force.
BAND = (0.03, 10.0)


def phasors(t, signals, frequencies):
    """Least-squares amplitudes (complex, of sin) of each signal at the given frequencies,
    with a constant; the frequencies are the multisines' own, so no window is needed."""
    columns = [np.ones_like(t)]
    for f in frequencies:
        columns += [np.sin(2 * np.pi * f * t), np.cos(2 * np.pi * f * t)]
    basis = np.column_stack(columns)
    fit = np.linalg.lstsq(basis, np.column_stack(signals), rcond=None)[0]
    return (fit[1::2] + 1j * fit[2::2]).T


@pytest.mark.slow
def test_the_2dof_sensor_mode_measures_the_iut_force_from_0_03_to_10_hz(tmp_path):
    """Issue 15, delivery 3 on Mvms2Dof: HinfController's f_iut_est (the coil force plus the
    MPLAT's inertial force from the VIBISIO seismometer and the interferometer) against the
    IUT force applied: a multisine of 24 sines from 0.03 to 10 Hz on top of the study's random
    force, 1000 s. -f_c alone (the measured-force principle as the study reads it) misses the
    band at the modes."""
    frequencies = np.geomspace(BAND[0], BAND[1], 24)
    history = simulate(FMU_DIR / "SensorMode.ssp", tmp_path / "sensor.csv", "--stop", 1000, "--record-interval", 0.005,
                       "--set", "iut.multisine=true", "--set", "iut.sines=24",
                       "--record", "iut.f_iut", "--record", "controller.f_iut_est", "--record", "controller.f_c")
    t = history["time"]
    keep = t >= 100.0
    applied, estimate, principle = phasors(t[keep], [history["iut.f_iut"][keep], history["controller.f_iut_est"][keep],
                                                     -history["controller.f_c"][keep]], frequencies)
    ratio = estimate / applied
    gain, phase = db(np.abs(ratio)), np.angle(ratio, deg=True)
    print(f"f_iut_est: {gain.min():+.2f} to {gain.max():+.2f} dB, {phase.min():+.1f} to {phase.max():+.1f} deg")
    assert np.all(np.abs(gain) < 1.0), (frequencies, gain)
    assert np.all(np.abs(phase) < 10.0), (frequencies, phase)
    assert np.abs(db(np.abs(principle / applied))).max() > 3.0


#: What the test holds each estimated component to (the issue's): within 1 dB and 10 degrees of
#: the applied wrench over the band, and every other component read below -30 dB.
GAIN_LIMIT, PHASE_LIMIT, CROSS_LIMIT = 1.0, 10.0, -30.0
VIBISIO_WRENCH = ["f_x", "f_y", "f_z", "m_x", "m_y", "m_z"]
ESTIMATES = ["f_iut_est_x", "f_iut_est_y", "f_iut_est_z", "m_iut_est_x", "m_iut_est_y", "m_iut_est_z"]


def test_the_fitted_wrench_estimate_reads_the_plants_own_response(tmp_path):
    """The geometry's wrench estimate (docs/models.md 4.3) against the plant's frequency response
    computed here with NumPy (plant_file.assembled: the same plant file, ground tied on large
    masses, 5 % on every mode), not by the code that fitted it. Over 0.03-10 Hz: a unit IUT
    component reads as itself within 0.05 dB and 0.5 degrees; a unit of another component or
    of any coil force reads below -45 dB; a unit ground acceleration below 0.05 N or N m.
    The rigid-body estimate of 4.2, on the same response, misses the band by more than 1 dB
    laterally: the reason for the fit."""
    from plant_file import Plant, assembled
    plant = Plant(ROOT / "data" / "mvms_cb.plant")
    geometry = json.loads((ROOT / "data" / "mvms_cb.geometry.json").read_text())
    fitted = geometry["wrench_estimate"]
    assert fitted["outputs"] == DOFS and len(fitted["inputs"]) == 45 and fitted["xi"] == 0.05
    E = np.array(fitted["matrix"])
    T, M, K, C, ground = assembled(plant, xi=fitted["xi"])

    def ports(names):
        return np.array([T.T @ plant.ports[name] for name in names]).T

    coils = ports([f"ACT_VB_{s}" for s in ["L_-X-Y", "H_-X-Y", "L_-X+Y", "H_-X+Y", "L_+X", "H_+X"]])
    assert np.allclose(coils, ports(geometry["vibisio_actuators"]["outputs"]))
    mplat_coils = ports(geometry["mplat_actuators"]["outputs"])
    seismometers = ports(geometry["seismometers"]["inputs"])
    ground_seismometer = ports(["seismometer4.x", "seismometer4.y", "seismometer4.z"])
    interferometers = ports(geometry["interferometers"]["inputs"])
    S, I = np.array(geometry["seismometers"]["matrix"]), np.array(geometry["interferometers"]["matrix"])
    # Loads: the IUT's six components, the MPLAT's coils, the VIBISIO's, the ground's accelerations.
    drive = np.zeros((M.shape[0], 3))
    for g, name in enumerate(["x", "y", "z"]):
        row, m0 = ground[name]
        drive[row, g] = m0
    loads = np.hstack([ports([f"top_plate.{d}" for d in DOFS]), mplat_coils, coils, drive])
    mplat_mass = np.array(geometry["mplat_mass"])
    wrench_of_forces = np.linalg.inv(np.array(geometry["mplat_actuators"]["matrix"]))
    worst = {"gain": 0.0, "phase": 0.0, "leak": 0.0, "ground": 0.0, "rigid": 0.0}
    for f in np.geomspace(*BAND, 41):
        s = 2j * np.pi * f
        u = np.linalg.solve(K + s**2 * M + s * C, loads)
        vibisio, relative = S @ (seismometers.T @ u), I @ (interferometers.T @ u)
        forces = np.zeros((12, loads.shape[1]))
        forces[:, 6:18] = np.eye(12)
        signals = np.vstack([s**2 * vibisio, s * vibisio, s * (ground_seismometer.T @ u),
                             s**2 * relative, s * relative, relative, forces])
        read = E @ signals
        own = np.diag(read[:, :6])
        worst["gain"] = max(worst["gain"], np.abs(db(own)).max())
        worst["phase"] = max(worst["phase"], np.abs(np.angle(own, deg=True)).max())
        worst["leak"] = max(worst["leak"], np.abs(read[:, :18] - np.hstack([np.eye(6), np.zeros((6, 12))])).max())
        worst["ground"] = max(worst["ground"], np.abs(read[:, 18:]).max())
        # The rigid-body estimate with the MPLAT held (its coils balance the load, d = 0).
        bordered = np.block([[K + s**2 * M + s * C, -mplat_coils], [interferometers.T, np.zeros((6, 6))]])
        held = np.linalg.solve(bordered, np.vstack([loads[:, :6], np.zeros((6, 6))]))
        rigid = mplat_mass @ (s**2 * S @ (seismometers.T @ held[:-6])) - wrench_of_forces @ held[-6:]
        worst["rigid"] = max(worst["rigid"], np.abs(db(np.diag(rigid))).max())
    print({k: f"{v:.3g}" for k, v in worst.items()})
    assert worst["gain"] < 0.05 and worst["phase"] < 0.5
    assert worst["leak"] < 10 ** (-45 / 20)
    assert worst["ground"] < 0.05
    assert worst["rigid"] > 1.0


@pytest.mark.slow
def test_the_cb_sensor_mode_measures_the_iut_wrench_in_six_components(tmp_path):
    """Issue 15, delivery 3 on MvmsCB: an IUT wrench whose six components are multisines of
    eight sines each between 0.03 and 10 Hz, at frequencies of their own (every sixth of 48
    log-spaced ones), on top of the random disturbance. Each estimated component within 1 dB
    and 10 degrees of the applied one at its frequencies, every other component read below
    -30 dB, and each DoF's rms MPLAT displacement 100 times below the open loop's. The VIBISIO's
    own loop runs meanwhile, and none of its coils is asked for more than its 1 N.

    Both the estimate and the applied wrench are recorded as means over each 5 ms (a boxcar
    anti-alias filter, as a data acquisition would): the estimate differentiates the
    interferometers' noise twice and the random disturbance is a staircase, and sampled alone
    both fold into the band at -28 dB (docs/models.md 4.3)."""
    grid = np.geomspace(BAND[0], BAND[1], 48)
    arguments = ["--stop", 600, "--record-interval", 0.005, "--record-mean"]
    for c, axis in enumerate(DOFS):
        arguments += ["--set", f"iut_{axis}.multisine=true", "--set", f"iut_{axis}.f_first={float(grid[c])!r}",
                      "--set", f"iut_{axis}.f_last={float(grid[42 + c])!r}", "--set", f"iut_{axis}.sines=8",
                      "--record", f"iut_{axis}.f_iut", "--record", f"mplat.{ESTIMATES[c]}"]
    for k in range(1, 7):
        arguments += ["--record", f"plant.d_interferometer{k}"]
    arguments += [a for w in VIBISIO_WRENCH for a in ("--record", f"vibisio.{w}")]
    closed = simulate(FMU_DIR / "SensorModeCB.ssp", tmp_path / "closed.csv", *arguments)
    # Open loop: the designs' forces over a 1e15 kg MPLAT, at the structure's own 1 ms step.
    opened = simulate(FMU_DIR / "SensorModeCB.ssp", tmp_path / "open.csv", *arguments,
                      "--set", "mplat.design_mass=1e15", "--step", 1e-3)
    t = closed["time"]
    keep = t >= 100.0
    applied = phasors(t[keep], [closed[f"iut_{a}.f_iut"][keep] for a in DOFS], grid)
    estimated = phasors(t[keep], [closed[f"mplat.{e}"][keep] for e in ESTIMATES], grid)
    with open(ROOT / "data" / "mvms_cb.geometry.json") as f:
        geometry = json.load(f)
    interferometers = np.array(geometry["interferometers"]["matrix"])
    # The VIBISIO coils' demands before their saturation, from the wrench the controller asks.
    demands = np.column_stack([closed[f"vibisio.{w}"] for w in VIBISIO_WRENCH]) @ np.array(geometry["vibisio_actuators"]["matrix"]).T
    print(f"VIBISIO coils: largest demand {np.abs(demands).max():.3f} N")
    assert np.abs(demands).max() < 1.0

    def motions(history):
        d = np.column_stack([history[f"plant.d_interferometer{k}"] for k in range(1, 7)]) @ interferometers.T
        return d[history["time"] >= 100.0]

    rms_closed = np.sqrt(np.mean(motions(closed) ** 2, axis=0))
    rms_open = np.sqrt(np.mean(motions(opened) ** 2, axis=0))
    failures = []
    for c, axis in enumerate(DOFS):
        own = np.arange(c, 48, 6)
        ratio = estimated[c, own] / applied[c, own]
        gain, phase = db(np.abs(ratio)), np.angle(ratio, deg=True)
        others = np.setdiff1d(np.arange(48), own)
        # What component c reads at another component's frequencies, beyond its own force there.
        leak = np.abs(estimated[c, others] - applied[c, others]) / np.abs(applied[others % 6, others])
        cross = db(leak.max())
        reduction = rms_open[c] / rms_closed[c]
        print(f"{axis}: {gain.min():+.2f} to {gain.max():+.2f} dB, {phase.min():+.1f} to {phase.max():+.1f} deg, "
              f"cross-talk {cross:.1f} dB (worst from {DOFS[others[np.argmax(leak)] % 6]}), "
              f"rms displacement {rms_open[c]:.3g} -> {rms_closed[c]:.3g} ({reduction:.0f}x)")
        print("   ", " ".join(f"{f:.3g} Hz {g:+.2f} dB {p:+.1f}" for f, g, p in zip(grid[own], gain, phase)))
        if not (np.all(np.abs(gain) < GAIN_LIMIT) and np.all(np.abs(phase) < PHASE_LIMIT)):
            failures.append(f"{axis}: the estimate's band")
        if cross >= CROSS_LIMIT:
            failures.append(f"{axis}: cross-talk {cross:.1f} dB")
        if reduction < 100.0:
            failures.append(f"{axis}: displacement reduced {reduction:.0f}x")
    assert not failures, failures


@pytest.mark.libcosim
def test_the_sensor_mode_cb_loop_gives_the_same_histories_in_libcosim_fmpy_and_mvms_simulate(tmp_path):
    check_same_histories(tmp_path, "SensorModeCB", 1e-4, 0.2,
                         [("plant", "d_interferometer1"), ("plant", "d_interferometer5"), ("mplat", "f_c_ACT_MP_L_+X"),
                          ("mplat", "f_c_ACT_MP_H_+X+Y"), ("mplat", "f_iut_est_z"), ("mplat", "m_iut_est_y")])


def test_a_run_that_reviews_its_threads_mid_run_keeps_the_one_thread_bits(tmp_path):
    """Past 102,250 steps a run on lanes gives the other way (one thread, or the lanes) a trial
    again and goes on with the faster (docs/simulate.md, "Threads"): 11 s of the sensor loop at
    1e-4 s crosses that point, so whichever way each stretch takes, and however often it
    changes, the history must be the one-thread run's, byte for byte."""
    record = [a for v in ("f_iut_est_z", "m_iut_est_y", "f_c_ACT_MP_L_+X") for a in ("--record", f"mplat.{v}")]
    outputs = {}
    for threads in (1, 2, 3):
        outputs[threads] = tmp_path / f"threads{threads}.csv"
        history = simulate(FMU_DIR / "SensorModeCB.ssp", outputs[threads], "--stop", 11, "--step", 1e-4,
                           "--record-interval", 1e-3, "--threads", threads, *record)
        assert len(history["time"]) == 11001
        assert np.any(history["mplat.f_iut_est_z"] != 0.0)
    assert outputs[2].read_bytes() == outputs[1].read_bytes()
    assert outputs[3].read_bytes() == outputs[1].read_bytes()
