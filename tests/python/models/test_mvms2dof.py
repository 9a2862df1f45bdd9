"""Mvms2Dof through FMPy against SciPy and the closed forms of docs/models.md."""

import itertools

import numpy as np
import pytest
from scipy import signal
from fmpy import simulate_fmu

from harness import Slave, fmu_path
from reference import OUTPUTS, STUDY, closed_form_paths, dlsim, fmu_parameters, plant

CONFIGURATIONS = list(itertools.product(["viscous", "rayleigh", "modal"], ["relative", "large_mass"], ["force", "voltage"]))


def input_names(actuators):
    return ["a0", "f_c1", "f_c2", "f_iut"] if actuators == "force" else ["a0", "e1", "e2", "f_iut"]


def relative_error(actual, expected):
    """Largest deviation of each channel, relative to that channel's largest magnitude."""
    scale = np.max(np.abs(expected), axis=0)
    scale[scale == 0] = 1.0
    return np.max(np.abs(actual - expected), axis=0) / scale


@pytest.mark.parametrize("damping,excitation,actuators", CONFIGURATIONS)
def test_fmu2slave_matches_scipy_dlsim(damping, excitation, actuators):
    step, n = 1e-3, 10_000
    rng = np.random.default_rng(7)
    u = np.column_stack([
        rng.normal(0, 1e-2, n),            # a0, m/s2
        rng.normal(0, 1.0, n),             # actuator 1, N or V
        rng.normal(0, 1.0, n),             # actuator 2
        rng.normal(0, 0.1, n),             # f_iut, N
    ])
    slave = Slave("Mvms2Dof", fmu_parameters(damping, excitation, actuators))
    y_fmu = slave.run(u, input_names(actuators), OUTPUTS, step)
    slave.free()

    y_ref = dlsim(u, step, damping=damping, excitation=excitation, actuators=actuators)
    error = relative_error(y_fmu, y_ref)
    worst = int(np.argmax(error))
    assert error.max() < 1e-9, f"{OUTPUTS[worst]} deviates by {error[worst]:.2e} relative"


def test_simulate_fmu_step_response_matches_scipy():
    """FMPy's own simulation loop, a 1 N step on the VIBISIO actuator, against lsim."""
    step, stop = 1e-3, 5.0
    result = simulate_fmu(
        fmu_path("Mvms2Dof"), stop_time=stop, step_size=step, output_interval=step,
        start_values={"f_c1": 1.0, "f_sat": 0.0}, output=OUTPUTS,
    )
    t = result["time"]
    A, B, C, D = plant(STUDY)
    u = np.zeros((len(t), 4))
    u[:, 1] = 1.0
    _, y_ref, _ = signal.lsim((A, B, C, D), u, t, interp=False)
    y_fmu = np.column_stack([result[name] for name in OUTPUTS])
    assert np.allclose(t, np.arange(len(t)) * step, rtol=0, atol=1e-12)
    assert relative_error(y_fmu, y_ref).max() < 1e-9


def multisine_response(parameters, bins_by_input, window, settle, step, outputs):
    """Steady-state gains from a multisine: input j carries unit sines at its own DFT bins of
    a window of `window` s; after `settle` s the response is periodic and one DFT per channel
    gives output/input at each bin."""
    n_window = int(round(window / step))
    n_total = int(round((settle + window) / step))
    t = np.arange(n_total) * step
    rng = np.random.default_rng(3)
    names = list(bins_by_input)
    u = np.zeros((n_total, len(names)))
    for j, name in enumerate(names):
        for k in bins_by_input[name]:
            u[:, j] += np.cos(2 * np.pi * k / window * t + rng.uniform(0, 2 * np.pi))
    slave = Slave("Mvms2Dof", parameters)
    y = slave.run(u, names, outputs, step)
    slave.free()
    U = np.fft.rfft(u[-n_window:], axis=0)
    Y = np.fft.rfft(y[-n_window:], axis=0)
    gains = {}
    for j, name in enumerate(names):
        k = np.array(bins_by_input[name])
        gains[name] = (k / window, Y[k] / U[k, j][:, None])
    return gains


def split_bins(window, f_low, f_high, count):
    bins = np.unique(np.round(np.geomspace(f_low, f_high, count) * window).astype(int))
    return sorted(bins[0::2]), sorted(bins[1::2])


def test_frequency_response_matches_closed_forms():
    """a1/a0, a2/a0 (P1, P2) and a1/f_c, a2/f_c (S1, S2) of docs/models.md 3.1 within 0.1 dB from
    0.01 to 100 Hz. The FMU sees the sines sampled and held at h = 5e-4 s, which bends the
    magnitude by sinc(f h): at most 0.036 dB at 100 Hz, inside the tolerance."""
    window, settle, step = 100.0, 150.0, 5e-4
    a0_bins, fc_bins = split_bins(window, 0.01, 100.0, 60)
    a0_bins = sorted(set(a0_bins) | {1, 10000})
    fc_bins = sorted(set(fc_bins) - {1, 10000} | {2, 9999})
    gains = multisine_response(fmu_parameters(), {"a0": a0_bins, "f_c1": fc_bins}, window, settle, step, ["a1", "a2"])
    report = []
    for name, (f, H) in gains.items():
        P1, P2, S1, S2 = closed_form_paths(f, STUDY)
        expected = np.column_stack([P1, P2] if name == "a0" else [S1, S2])
        error_db = 20 * np.log10(np.abs(H) / np.abs(expected))
        report.append((name, f.min(), f.max(), np.abs(error_db).max()))
        assert np.abs(error_db).max() < 0.1, (name, f[np.argmax(np.abs(error_db).max(axis=1))])
    print("\nfrequency response vs closed forms (input, f_min, f_max, worst dB):", report)


def test_resonances_from_the_free_response():
    """Undamped natural frequencies identified from the FMU's free response after a force
    impulse (an exact AR(4) fit of the sampled response, whose roots are e^{s h}): 0.4535 and
    0.9276 Hz within 0.2 %."""
    step, n = 0.01, 3000
    slave = Slave("Mvms2Dof", fmu_parameters(damping="rayleigh"))
    u = np.zeros((n, 1))
    u[0, 0] = 100.0
    y = slave.run(u, ["f_c1"], ["d_mplat"], step)[1:, 0]
    slave.free()
    order = 4
    rows = np.column_stack([y[order - j - 1: len(y) - j - 1] for j in range(order)])
    coefficients, *_ = np.linalg.lstsq(rows, y[order:], rcond=None)
    z = np.roots(np.concatenate([[1.0], -coefficients]))
    s = np.log(z.astype(complex)) / step
    natural = np.unique(np.round(np.abs(s) / (2 * np.pi), 6))
    print("\nidentified natural frequencies [Hz]:", natural)
    assert len(natural) == 2
    assert abs(natural[0] / 0.4535 - 1) < 2e-3
    assert abs(natural[1] / 0.9276 - 1) < 2e-3


def test_large_mass_approaches_relative_excitation():
    """a1/a0 and a2/a0 of the large-mass (3DoF) model equal those of the exact relative model
    within 0.01 dB from 0.05 to 100 Hz at a mass ratio of 1e6; the error grows as the ratio
    falls, roughly as 1/ratio."""
    window, settle, step = 20.0, 60.0, 1e-3
    bins = {"a0": sorted(set(np.round(np.geomspace(0.05, 100.0, 40) * window).astype(int)))}
    _, exact = multisine_response(fmu_parameters(), bins, window, settle, step, ["a1", "a2"])["a0"]
    worst = {}
    for ratio in [1e6, 1e5, 1e4, 1e3]:
        params = fmu_parameters(excitation="large_mass", mass_ratio=ratio)
        _, approx = multisine_response(params, bins, window, settle, step, ["a1", "a2"])["a0"]
        worst[ratio] = np.abs(20 * np.log10(np.abs(approx) / np.abs(exact))).max()
    print("\nlarge-mass error vs relative excitation, worst over 0.05-100 Hz [dB]:",
          {f"{r:.0e}": f"{e:.2e}" for r, e in worst.items()})
    assert worst[1e6] < 0.01
    errors = [worst[r] for r in [1e6, 1e5, 1e4, 1e3]]
    assert all(a < b for a, b in zip(errors, errors[1:])), "the error must grow as the ratio falls"


def test_voltage_mode_blocked_coil_current_rises_as_an_rl_circuit():
    """With the masses made immovable, a 1 V step gives i = e/R (1 - exp(-R t/L)) and f = mu i."""
    step, n = 1e-5, 200
    params = fmu_parameters(actuators="voltage", m1=1e15, m2=1e15)
    slave = Slave("Mvms2Dof", params)
    u = np.ones((n, 1))
    y = slave.run(u, ["e1"], ["i1", "f_act1", "i2"], step)
    slave.free()
    t = np.arange(n) * step
    expected = 1.0 / STUDY["R"] * (1 - np.exp(-STUDY["R"] * t / STUDY["L"]))
    assert np.max(np.abs(y[:, 0] - expected)) < 1e-9 * expected.max()
    assert np.allclose(y[:, 1], STUDY["mu"] * y[:, 0], rtol=1e-14, atol=0)
    # Only the (vanishing) back-EMF of the barely moving masses reaches the other coil.
    assert np.abs(y[:, 2]).max() < 1e-12 * expected.max()


def test_voltage_mode_steady_state_current_and_deflection():
    """Constant voltage on the free plant: once the motion has died out, i = e/R, and the
    VIBISIO and MPLAT sit at the static deflection mu e/R / k1 above the ground."""
    step, n, e = 0.01, 40_000, 2.0
    slave = Slave("Mvms2Dof", fmu_parameters(actuators="voltage"))
    y = slave.run(np.full((n, 1), e), ["e1"], ["i1", "u1", "u2", "f_act1"], step)
    slave.free()
    current = e / STUDY["R"]
    deflection = STUDY["mu"] * current / STUDY["k1"]
    assert abs(y[-1, 0] / current - 1) < 1e-9
    assert abs(y[-1, 1] / deflection - 1) < 1e-9
    assert abs(y[-1, 2] / deflection - 1) < 1e-9


@pytest.mark.parametrize("damping", ["viscous", "rayleigh"])
def test_voltage_mode_passive_plant_never_gains_energy(damping):
    """Coils short-circuited (e = 0), the MPLAT kicked by the IUT, then left alone: kinetic
    plus elastic plus magnetic energy must never grow."""
    step, n, kick = 1e-3, 100_000, 100
    slave = Slave("Mvms2Dof", fmu_parameters(damping, actuators="voltage"))
    u = np.zeros((n, 1))
    u[:kick, 0] = 1.0
    names = ["v1", "v2", "u1", "u2", "i1", "i2"]
    y = slave.run(u, ["f_iut"], names, step)[kick:]
    slave.free()
    p = STUDY
    v1, v2, u1, u2, i1, i2 = y.T
    energy = 0.5 * (p["m1"] * v1**2 + p["m2"] * v2**2 + p["k1"] * u1**2 + p["k2"] * (u2 - u1) ** 2
                    + p["L"] * (i1**2 + i2**2))
    assert energy[0] > 0
    growth = np.diff(energy)
    assert growth.max() <= 1e-12 * energy[0], f"energy grew by {growth.max():.3e} J"
    assert energy[-1] < 1e-3 * energy[0]
    # The coils did carry current: the back-EMF is part of the dissipation.
    assert np.abs(i2).max() > 0


def test_saturation_clips_the_applied_force():
    slave = Slave("Mvms2Dof", {"f_sat": 3.0})
    y = slave.run([[10.0, -10.0], [1.0, 2.5]], ["f_c1", "f_c2"], ["f_act1", "f_act2"], 1e-3)
    slave.free()
    assert y.tolist() == [[3.0, -3.0], [1.0, 2.5]]
