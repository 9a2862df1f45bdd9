"""The two closed loops of the study (ssp/ActuatorMode.ssd, ssp/SensorMode.ssd) run by two real
masters, libcosim and an FMPy master, against the closed forms of docs/models.md 3.1."""

import subprocess

import numpy as np
import pytest
from scipy import signal

from harness import ROOT
from masters import FmpyMaster, SystemStructure, run_libcosim
from loop_forms import FS, SEGMENT, as_estimated, closed_loop
from reference import STUDY

TWO_PI = 2 * np.pi
STEP, STOP = 1e-3, 1000.0
RECORD = [("ground", "a0"), ("plant", "a1"), ("plant", "a2"), ("skyhook", "f_demand"), ("skyhook", "f_c")]


def tfestimate(x, y):
    """MATLAB tfestimate's H1 with the study's settings (docs/models.md 3.4), by SciPy."""
    window = signal.windows.hann(SEGMENT, sym=True)
    f, pxy = signal.csd(x, y, fs=FS, window=window, noverlap=SEGMENT // 2, detrend=False)
    _, pxx = signal.welch(x, fs=FS, window=window, noverlap=SEGMENT // 2, detrend=False)
    return f, pxy / pxx


def overrides(g, feedforward, f_sat=0.0):
    values = {"skyhook": {"g": g, "f_sat": f_sat}}
    if not feedforward:
        values["feedforward"] = {"c1_hat": 0.0, "k1_hat": 0.0}
    return values


def at_100_hz(history):
    return history[:: int(round(1 / (FS * STEP)))]


CASES = [(g, ff) for ff in (False, True) for g in (0.0, 200.0, 400.0, 824.83)]


@pytest.mark.slow
@pytest.mark.libcosim
@pytest.mark.parametrize("g,feedforward", CASES, ids=[f"g{g:g}-{'ff' if ff else 'noff'}" for g, ff in CASES])
def test_actuator_mode_transmissibility_in_both_masters(g, feedforward):
    structure = SystemStructure("ActuatorMode")
    times, cosim, cosim_wall = run_libcosim(structure, STEP, STOP, RECORD, overrides(g, feedforward))
    master = FmpyMaster(structure, overrides(g, feedforward))
    _, fmpy = master.run(STEP, STOP, RECORD)
    master.free()
    n = len(times)
    assert n >= STOP / STEP
    report = [f"g = {g}, FF {'on' if feedforward else 'off'}: libcosim {cosim_wall:.1f} s, FMPy master {master.wall_time:.1f} s"]
    # Same update order, same histories.
    for key in RECORD:
        a, b = cosim[key], fmpy[key][:n]
        assert np.all(np.isfinite(a))
        assert np.max(np.abs(a - b)) <= 1e-12 * np.max(np.abs(a)), key
    for name, history in (("libcosim", cosim), ("FMPy", fmpy)):
        a0 = at_100_hz(history[("ground", "a0")][:n])
        f, T1 = tfestimate(a0, at_100_hz(history[("plant", "a1")][:n]))
        _, T2 = tfestimate(a0, at_100_hz(history[("plant", "a2")][:n]))
        for f_check in (0.45, 0.93):
            k = int(np.argmin(np.abs(f - f_check)))
            line = f"  {name} {f[k]:.4f} Hz:"
            for label, T, j in (("T1", T1, 0), ("T2", T2, 1)):
                exact = closed_loop(np.array([f[k]]), g, feedforward)[j][0]
                seen = as_estimated(lambda x: closed_loop(x, g, feedforward)[j], [f[k]])[0]
                db = lambda z: 20 * np.log10(abs(z))
                line += f" |{label}| {db(T[k]):7.2f} dB (closed form {db(exact):7.2f}, as estimated {db(seen):7.2f})"
                assert abs(db(T[k]) - db(seen)) < 1.0, line
            report.append(line)
    demand = cosim[("skyhook", "f_demand")]
    report.append(f"  largest demanded force {np.max(np.abs(demand)):.3f} N")
    print("\n" + "\n".join(report))


@pytest.mark.slow
@pytest.mark.libcosim
@pytest.mark.parametrize("feedforward", [False, True], ids=["noff", "ff"])
def test_actuator_mode_saturation_holds_the_force_within_3_newton(feedforward):
    structure = SystemStructure("ActuatorMode")
    record = RECORD + [("plant", "f_act1")]
    _, history, _ = run_libcosim(structure, STEP, STOP, record, overrides(824.83, feedforward, f_sat=3.0))
    applied, demand = history[("plant", "f_act1")], history[("skyhook", "f_demand")]
    assert np.all(np.isfinite(applied))
    assert np.max(np.abs(applied)) <= 3.0
    assert np.max(np.abs(history[("skyhook", "f_c")])) <= 3.0
    saturated = np.mean(np.abs(demand) > 3.0)
    print(f"\nsaturation at 3 N, g = 824.83, FF {'on' if feedforward else 'off'}: largest demand "
          f"{np.max(np.abs(demand)):.3f} N, {100 * saturated:.3f} % of the samples saturated")


def test_our_tfestimate_agrees_with_scipy(tmp_path):
    """`mvms tfestimate` on a loop's time histories gives SciPy's H1 estimate."""
    structure = SystemStructure("ActuatorMode")
    master = FmpyMaster(structure, overrides(400.0, True))
    _, history = master.run(STEP, 200.0, [("ground", "a0"), ("plant", "a2")])
    master.free()
    a0, a2 = at_100_hz(history[("ground", "a0")]), at_100_hz(history[("plant", "a2")])
    csv = tmp_path / "loop.csv"
    np.savetxt(csv, np.column_stack([a0, a2]), delimiter=",", header="a0,a2", comments="", fmt="%.17g")
    done = subprocess.run([str(ROOT / "target" / "release" / "mvms"), "tfestimate", str(csv), "a0", "a2"],
                          capture_output=True, text=True, check=True)
    ours = np.loadtxt(done.stdout.splitlines(), delimiter=",", skiprows=1)
    f, H = tfestimate(a0, a2)
    assert np.allclose(ours[:, 0], f, rtol=1e-12, atol=0)
    H_ours = ours[:, 1] + 1j * ours[:, 2]
    assert np.max(np.abs(H_ours - H)[1:]) <= 1e-9 * np.max(np.abs(H))


@pytest.mark.slow
@pytest.mark.libcosim
def test_sensor_mode_loop_holds_the_mplat_and_measures_the_iut_force():
    """docs/models.md 4 through libcosim and the FMPy master: IutDisturbance, Mvms2Dof, Interferometer
    and the shipped H-infinity HinfController at 1e-4 s for 100 s."""
    step, stop = 1e-4, 100.0
    structure = SystemStructure("SensorMode")
    record = [("plant", "d_mplat"), ("plant", "u2"), ("controller", "f_c"), ("iut", "f_iut")]
    times, cosim, wall = run_libcosim(structure, step, stop, record)
    master = FmpyMaster(structure)
    _, fmpy = master.run(step, stop, record)
    master.free()
    n = len(times)
    for key in record:
        assert np.max(np.abs(cosim[key] - fmpy[key][:n])) <= 1e-12 * np.max(np.abs(cosim[key])), key
    open_loop = FmpyMaster(structure, without={("controller", "f_c", "plant", "f_c2")})
    _, free = open_loop.run(step, stop, [("plant", "d_mplat"), ("plant", "u2")])
    open_loop.free()
    closed_d = cosim[("plant", "d_mplat")]
    assert np.all(np.isfinite(closed_d))
    last = times >= stop / 2
    std_closed = np.std(closed_d[last])
    std_open = np.std(free[("plant", "d_mplat")][:n][last])
    u2_ratio = np.std(free[("plant", "u2")][:n][last]) / np.std(cosim[("plant", "u2")][last])
    force, f_iut = cosim[("controller", "f_c")], cosim[("iut", "f_iut")]

    # f_c / f_iut by Welch's H1 at the full 10 kHz rate (decimating f_c would alias the loop's
    # response above 50 Hz into the band), 2^18-sample Hann segments with 50 % overlap.
    segment = 2 ** 18
    window = signal.windows.hann(segment, sym=True)
    f, pxy = signal.csd(f_iut, force, fs=1 / step, window=window, noverlap=segment // 2, detrend="constant")
    _, pxx = signal.welch(f_iut, fs=1 / step, window=window, noverlap=segment // 2, detrend="constant")
    ratio = pxy / pxx
    within = (np.abs(20 * np.log10(np.abs(ratio))) <= 1.0) & (np.abs(np.abs(np.angle(ratio, deg=True)) - 180) <= 10)
    first = np.argmax(f >= 0.03)
    last_bin = first
    while last_bin + 1 < len(f) and within[last_bin + 1]:
        last_bin += 1
    band = (f[first], f[last_bin]) if within[first] else None
    # Above the combined resonance the VIBISIO, no longer held by the ground, moves with the
    # plate: with d held at zero, f_c = -f_iut m1 / (m1 + m2) (both masses move as one, and
    # only m1's share of the IUT force is reacted by the actuator).
    m1, m2 = STUDY["m1"], STUDY["m2"]
    high = (f >= 3.0) & (f <= 10.0)
    share_db = 20 * np.log10(m1 / (m1 + m2))
    high_db = 20 * np.log10(np.abs(ratio[high]))

    print(f"\nsensor mode, 100 s at 1e-4 s (libcosim {wall:.1f} s, FMPy master {master.wall_time:.1f} s): "
          f"std of d_mplat over the last 50 s {std_open:.3e} m open loop, {std_closed:.3e} m closed loop "
          f"({std_open / std_closed:.0f} times lower); u2 {u2_ratio:.1f} times lower; largest force {np.max(np.abs(force)):.4f} N; "
          f"f_c/f_iut within 1 dB of -1 from {band[0] if band else float('nan'):.3f} to {band[1] if band else float('nan'):.3f} Hz; "
          f"3-10 Hz: {high_db.min():.2f} to {high_db.max():.2f} dB against m1/(m1+m2) = {share_db:.2f} dB")
    # Stable: the second half does not grow.
    quarter = len(closed_d) // 4
    assert np.max(np.abs(closed_d[-quarter:])) <= 2 * np.max(np.abs(closed_d[-2 * quarter:-quarter])) + 1e-9
    assert std_open / std_closed >= 100
    assert np.max(np.abs(force)) <= 3.0
    assert band is not None and band[0] <= 0.04 and band[1] >= 0.2, band
    assert np.all(np.abs(high_db - share_db) <= 0.5), (high_db, share_db)
