"""Sensors, sources and controllers through FMPy, against python-control / SciPy on the
transfer functions of docs/models.md."""

import json
import pathlib
import shutil

import control as ct
import numpy as np
import pytest
from fmpy import extract
from scipy import signal

from blocks import (assert_close, controller_fmu, inputs, refused_instantiation, seismometer_tf,
                    state_space_file, zoh_response)
from harness import Slave, call_status, fmu_path

TWO_PI = 2 * np.pi


def test_seismometer_matches_its_transfer_function():
    step, n = 1e-4, 20_000
    s = Slave("Seismometer", {"f_low": 0.02, "f_high": 50.0})
    u = inputs(n, step)
    y = s.run(u, ["a"], ["a_meas", "v_meas", "volt"], step)
    s.free()
    H = seismometer_tf(0.02, 50.0)
    assert_close(y[:, 0], zoh_response(H, u, step)[:, 0])
    velocity = H * ct.tf([1], [1, 0])
    velocity = ct.tf(velocity.num[0][0][:-1], velocity.den[0][0][:-1])  # cancel the s
    assert_close(y[:, 1], zoh_response(velocity, u, step)[:, 0])
    assert np.allclose(y[:, 2], 2000.0 * y[:, 1], rtol=1e-15, atol=0)


def test_interferometer_without_noise_is_its_high_pass():
    step, n = 1e-2, 20_000
    s = Slave("Interferometer", {"noise": 0.0, "f_high_pass": 0.05})
    u = inputs(n, step)
    y = s.run(u, ["d"], ["d_meas"], step)
    s.free()
    assert_close(y[:, 0], zoh_response(ct.tf([1, 0], [1, TWO_PI * 0.05]), u, step)[:, 0])   # [3.74]


def test_interferometer_noise_is_uniform_bounded_and_held():
    s = Slave("Interferometer", {"noise": 1e-9, "sample_time": 1e-3, "seed": 9})
    y = s.run(np.zeros((50_000, 1)), ["d"], ["d_meas"], 1e-4)[:, 0]
    s.free()
    assert np.abs(y).max() <= 1e-9
    held = y.reshape(-1, 10)
    assert np.all(held == held[:, :1]), "each sample is held for sample_time = 10 steps"
    samples = held[:, 0] / 1e-9
    assert abs(samples.mean()) < 0.03 and abs(samples.var() - 1 / 3) < 0.02


def test_skyhook_feedback_matches_its_transfer_function():
    step, n = 1e-3, 20_000
    s = Slave("SkyhookFeedback", {"f_sat": 0.0, "g": 824.83, "xi": 0.707, "f_int": 0.01})
    u = inputs(n, step, columns=2) * [1e-3, 0.2]
    y = s.run(u, ["a_meas", "f_ff"], ["f_c", "f_demand"], step)
    s.free()
    w = TWO_PI * 0.01
    pseudo_integrator = ct.tf([1, 0], [1, 2 * 0.707 * w, w * w])         # [3.41]
    expected = zoh_response(-824.83 * pseudo_integrator, u[:, :1], step)[:, 0] + u[:, 1]
    assert_close(y[:, 0], expected)
    assert np.array_equal(y[:, 0], y[:, 1])


def test_skyhook_saturation_and_flag():
    s = Slave("SkyhookFeedback", {"f_sat": 3.0, "g": 0.0})
    f_c = s.run([[0.0, 5.0], [0.0, -2.0], [0.0, -7.0]], ["a_meas", "f_ff"], ["f_c", "f_demand"], 1e-3)
    flags = s.fmu.getBoolean([s.vr("saturated")])
    s.free()
    assert f_c.tolist() == [[3.0, 5.0], [-2.0, -2.0], [-3.0, -7.0]]
    assert flags == [True]


def test_disturbance_feedforward_matches_its_transfer_function():
    step, n = 1e-3, 20_000
    alpha, c1, k1 = TWO_PI * 0.209, 92.3824, 2500.0
    s = Slave("DisturbanceFeedforward")
    u = inputs(n, step) * 1e-3
    y = s.run(u, ["a0_meas"], ["f_ff"], step)
    s.free()
    leaky = ct.tf([1], [1, alpha])
    feedforward = -leaky * (c1 + k1 * leaky)                                 # [3.54]
    assert_close(y[:, 0], zoh_response(feedforward, u, step)[:, 0])


def test_controller_with_direct_feedthrough_is_refused_by_name(tmp_path):
    """HinfController declares f_c independent of d_meas at the same instant, so a controller
    whose D is not zero would make that declaration false: it is refused at instantiation."""
    directory = controller_fmu(tmp_path, state_space_file(ct.ss([[-1.0]], [[1.0]], [[1.0]], [[0.5]])))
    errors = refused_instantiation(directory)
    assert any("direct feedthrough (D = 5e-1)" in m for m in errors), errors


def test_controller_fmu_runs_a_controller_written_by_python_control(tmp_path):
    rng = np.random.default_rng(11)
    # python-control's rss draws from NumPy's global generator, which nothing seeded: each run
    # tested another controller, and one of them missed the 1e-9 of assert_close (by 2.1e-9,
    # through its own conditioning). Seeded here, and the generator given back as it was.
    saved = np.random.get_state()
    np.random.seed(11)
    try:
        controller = ct.rss(5, 1, 1, strictly_proper=True)
        while np.max(np.real(ct.poles(controller))) > -0.1:   # a clearly stable random controller
            controller = ct.rss(5, 1, 1, strictly_proper=True)
    finally:
        np.random.set_state(saved)
    directory = controller_fmu(tmp_path, state_space_file(controller))
    s = Slave("HinfController", {"f_sat": 0.0}, unzip_dir=directory)
    step, n = 1e-3, 20_000
    u = inputs(n, step) * rng.uniform(0.5, 2.0)
    y = s.run(u, ["d_meas"], ["f_c"], step)
    s.free()
    assert_close(y[:, 0], zoh_response(controller, u, step)[:, 0])


def test_shipped_controller_is_the_h_infinity_design_and_stabilises_the_plant(tmp_path):
    """The shipped K, put around the sensor-mode plant by python-control: the closed loop is
    stable with the design's Rayleigh damping and with the FMU's default viscous damping, and
    the loop holds d far below its open-loop value in the band."""
    from reference import STUDY, relative_mck
    directory = extract(fmu_path("HinfController"), unzipdir=str(tmp_path / "hinf"))
    doc = json.loads((pathlib.Path(directory) / "resources" / "hinf_controller.json").read_text())
    assert "H-infinity" in doc["description"] and "mvms hinf" in doc["description"]
    s = Slave("HinfController", unzip_dir=directory)
    assert "H-infinity design" in s.description.description
    s.free()
    K = ct.ss(*(np.array(doc["state_space"][m]) for m in "ABCD"))
    for damping in ("viscous", "rayleigh"):
        M, C, Kmat = relative_mck(STUDY, damping)      # rayleigh: the control-design values
        Minv = np.linalg.inv(M)
        A = np.block([[np.zeros((2, 2)), np.eye(2)], [-Minv @ Kmat, -Minv @ C]])
        B = np.hstack([np.vstack([np.zeros((2, 1)), Minv @ [[-1.0], [1.0]]]),   # f_c2: m2 up, m1 down
                       np.vstack([np.zeros((2, 1)), Minv @ [[0.0], [1.0]]])])   # f_iut on m2
        plant = ct.ss(A, B, [[-1.0, 1.0, 0.0, 0.0]], 0)                         # d = u2 - u1
        interferometer = ct.ss(ct.tf([1, 0], [1, TWO_PI * 1e-3]))
        loop = ct.feedback(plant[0, 0], interferometer * K, sign=+1)           # f_c = K H_int d
        assert np.max(np.real(ct.poles(loop))) < 0, damping
        for f in (0.03, 0.1, 0.45, 0.93, 3.0):
            s_ = 2j * np.pi * f
            g_control, g_iut = plant(s_)[0, 0], plant(s_)[0, 1]
            closed = g_iut / (1 - g_control * interferometer(s_) * K(s_))           # f_iut -> d
            assert abs(g_iut) / abs(closed) > 100, (damping, f, abs(g_iut / closed))


@pytest.mark.parametrize("content,mentions", [
    ('{"format": "mvms-lti-controller", "version": 1, "state_space": '
     '{"A": [[1.0, 2.0]], "B": [[1.0]], "C": [[1.0]], "D": [[0.0]]}}', "matrix A must be 1x1"),
    ('{"format": "mvms-lti-controller", "version": 1, "transfer_function": '
     '{"numerator": [1e999], "denominator": [1.0, 2.0]}}', "line 1"),
    ('{"format": "mvms-lti-controller", "version": 1, "transfer_function": '
     '{"numerator": [NaN], "denominator": [1.0, 2.0]}}', "hinf_controller.json"),
    ('{"format": "something-else", "version": 1}', "is not \"mvms-lti-controller\""),
    ('not json at all', "line 1"),
])
def test_bad_controller_files_are_refused_at_instantiation(tmp_path, content, mentions):
    errors = refused_instantiation(controller_fmu(tmp_path, content))
    assert any(mentions in m for m in errors), errors


def test_missing_controller_file_is_refused_at_instantiation(tmp_path):
    directory = controller_fmu(tmp_path, "{}")
    (pathlib.Path(directory) / "resources" / "hinf_controller.json").unlink()
    errors = refused_instantiation(directory)
    assert any("hinf_controller.json" in m and "cannot read" in m for m in errors), errors


def test_nan_measurements_are_refused_and_change_nothing():
    s = Slave("SkyhookFeedback")
    before = s.run([[1e-3, 0.0]], ["a_meas", "f_ff"], ["f_c"], 1e-3)
    assert call_status(s.fmu.setReal, [s.vr("a_meas")], [float("nan")]) == 3
    assert any("finite" in m for m in s.logbook.errors())
    assert s.get(["a_meas"])[0] == 1e-3
    s.free()
    c = Slave("HinfController")
    assert call_status(c.fmu.setReal, [c.vr("d_meas")], [float("inf")]) == 3
    c.free()


def run_source(identifier, parameters, step, n, output):
    s = Slave(identifier, parameters)
    y = s.run(np.zeros((n, 0)), [], [output], step)[:, 0]
    s.free()
    return y


def test_ground_noise_level_matches_the_band_limited_white_noise_block():
    """1000 s at fs = 100 Hz: variance k^2 P / Ts, one-sided PSD 2 k^2 P, within 5 %."""
    k, power, ts = 0.00045, 1.0, 0.01
    a0 = run_source("GroundNoise", {}, ts, 100_000, "a0")
    variance = k**2 * power / ts
    assert abs(a0.mean()) < 4 * np.sqrt(variance / a0.size)
    assert abs(a0.var() / variance - 1) < 0.05
    f, psd = signal.welch(a0, fs=1 / ts, window="hann", nperseg=8192)
    band = (f > 0.1) & (f < 40)
    assert abs(psd[band].mean() / (2 * k**2 * power) - 1) < 0.05
    # Flat: each tenth of the band is within 5 % too (about 400 averaged bins each).
    for chunk in np.array_split(psd[band], 10):
        assert abs(chunk.mean() / (2 * k**2 * power) - 1) < 0.05


def test_ground_noise_does_not_depend_on_the_communication_step():
    reference = run_source("GroundNoise", {"seed": 4}, 0.01, 300, "a0")
    for step in [1e-3, 2.5e-3, 1e-4]:
        y = run_source("GroundNoise", {"seed": 4}, step, int(round(3.0 / step)), "a0")
        per_sample = int(round(0.01 / step))
        assert np.array_equal(y[::per_sample].view(np.uint64), reference.view(np.uint64)), step
    # Irregular steps, as a variable-step master takes them: the value at each time is the
    # sample of the 10 ms slot it falls into.
    s = Slave("GroundNoise", {"seed": 4})
    rng = np.random.default_rng(0)
    t = 0.0
    while t < 2.9:
        value = s.get(["a0"])[0]
        assert value == reference[int(np.floor(t / 0.01 + 1e-9))]
        h = rng.choice([1e-3, 3e-3, 7e-3, 1.3e-2])
        s.fmu.doStep(t, h)
        t += h
    s.free()


def test_ground_noise_seeds_are_reproducible_and_uncorrelated():
    a = run_source("GroundNoise", {"seed": 1}, 0.01, 20_000, "a0")
    again = run_source("GroundNoise", {"seed": 1}, 0.01, 20_000, "a0")
    b = run_source("GroundNoise", {"seed": 2}, 0.01, 20_000, "a0")
    assert np.array_equal(a.view(np.uint64), again.view(np.uint64))
    limit = 4 / np.sqrt(a.size)
    assert abs(np.corrcoef(a, b)[0, 1]) < limit
    # Nor shifted copies of each other.
    lagged = [abs(np.corrcoef(a[lag:], b[:-lag])[0, 1]) for lag in range(1, 50)]
    assert max(lagged) < limit


def test_iut_disturbance_random_harmonic_and_both():
    ts = 0.01
    random_only = run_source("IutDisturbance", {}, ts, 50_000, "f_iut")
    assert random_only.min() >= 1e-5 and random_only.max() <= 0.1
    assert abs(random_only.mean() - (1e-5 + 0.1) / 2) < 0.002
    t = np.arange(2000) * 1e-3
    harmonic = run_source("IutDisturbance", {"random": False, "harmonic": True, "amplitude": 0.02,
                                             "frequency": 7.0, "phase": 0.3}, 1e-3, 2000, "f_iut")
    # The master accumulates its clock (t += h), which differs from k h by rounding only.
    assert np.allclose(harmonic, 0.02 * np.sin(TWO_PI * 7.0 * t + 0.3), rtol=0, atol=1e-12)
    both = run_source("IutDisturbance", {"harmonic": True, "amplitude": 0.02, "frequency": 7.0,
                                         "phase": 0.3}, 1e-3, 2000, "f_iut")
    random_part = run_source("IutDisturbance", {}, 1e-3, 2000, "f_iut")
    assert np.allclose(both, random_part + harmonic, rtol=0, atol=1e-15)


def test_iut_disturbance_multisine_is_its_formula_and_refuses_an_empty_band():
    """The multisine of the FMU's description: `sines` sines of sine_amplitude at
    f_k = f_first (f_last / f_first)^(k / (n - 1)), phases -pi k (k + 1) / n, summed; an FFT of
    10 s at 1 ms finds each of its lines with the amplitude given, and only those."""
    n, first, last, amplitude = 5, 1.0, 16.0, 0.003
    t = np.arange(10_000) * 1e-3
    y = run_source("IutDisturbance", {"random": False, "multisine": True, "sines": n, "f_first": first,
                                      "f_last": last, "sine_amplitude": amplitude}, 1e-3, t.size, "f_iut")
    k = np.arange(n)
    frequencies = first * (last / first) ** (k / (n - 1))   # 1, 2, 4, 8, 16 Hz: whole periods in 10 s
    expected = sum(amplitude * np.sin(TWO_PI * f * t - np.pi * j * (j + 1) / n) for j, f in zip(k, frequencies))
    assert np.allclose(y, expected, rtol=0, atol=1e-12)
    spectrum = np.abs(np.fft.rfft(y)) * 2 / t.size
    lines = np.round(frequencies * 10).astype(int)
    assert np.allclose(spectrum[lines], amplitude, rtol=1e-9)
    assert np.delete(spectrum, lines).max() < 1e-9
    s = Slave("IutDisturbance", initialise=False)
    s.fmu.setupExperiment(startTime=0.0)
    s.fmu.enterInitializationMode()
    s.set({"random": False, "multisine": True, "sines": 3, "f_first": 2.0, "f_last": 1.0})
    with pytest.raises(Exception):
        s.fmu.exitInitializationMode()
    errors = s.logbook.errors()
    assert any("f_last = 1 Hz must be above f_first = 2 Hz" in m for m in errors), errors
