"""The structural plant FMUs (MvmsCondensedCB, MvmsCB) and `mvms export-plant`, through their C
interface (FMPy's FMU2Slave, libcosim), against frequency responses computed here from the
plant files' own matrices with NumPy (plant_file.py)."""

import ctypes
import json
import re
import struct
import subprocess
import time

import numpy as np
import pytest
import scipy.io
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from fmpy.validation import validate_fmu
from scipy import signal

from harness import FMU_DIR, ROOT, Logbook, Slave, cleanup
from masters import FmpyMaster, SystemStructure
from plant_file import DATA, Plant, fnv1a, transmissibility

MVMS = ROOT / "target/release/mvms"
NASTRAN_PYTHON = ROOT / "target/venv-nastran/bin/python"
COILS = (6e-4, 6.0, 2.5)  # L, R, mu: the FMUs' start values
LABELS = ["ACT_VB_L_-X-Y", "ACT_VB_H_-X-Y", "ACT_VB_L_-X+Y", "ACT_VB_H_-X+Y", "ACT_VB_L_+X", "ACT_VB_H_+X",
          "ACT_MP_L_+X", "ACT_MP_L_-X-Y", "ACT_MP_L_-X+Y", "ACT_MP_H_-X", "ACT_MP_H_+X-Y", "ACT_MP_H_+X+Y"]
db = lambda z: 20 * np.log10(np.abs(z))

# (FMU, plant file, ground input, outputs with their ports, shorted coils in the default mode)
PLANTS = {
    "MvmsCondensedCB": ("mvms_condensed_cb.plant", "a0", [("a1", "vibisio"), ("a2", "mplat")], None),
    "MvmsCB": ("mvms_cb.plant", "a0_z", [("a_vibisio_z", "vibisio.z"), ("a_top_plate_z", "top_plate.z")], LABELS),
}


def h1(x, y, fs, segment):
    window = signal.windows.hann(segment, sym=True)
    f, pxy = signal.csd(x, y, fs=fs, window=window, noverlap=segment // 2, detrend=False)
    _, pxx = signal.welch(x, fs=fs, window=window, noverlap=segment // 2, detrend=False)
    return f, pxy / pxx


def as_estimated(response, f_bins, fs, segment):
    """What the H1 estimator returns on average for a linear system driven by white noise: the
    response averaged over the Hann segment's spectral window |W(f_k - f)|^2 (+-4 bins). Near
    the lightly damped resonances this averaging alone moves the estimate by tenths of a dB, so
    the matrices' response is compared as the estimator sees it."""
    window = signal.windows.hann(segment, sym=True)
    offsets = np.linspace(-4, 4, 33) * fs / segment
    n = np.arange(segment)
    kernel = np.abs(np.exp(-2j * np.pi * np.outer(offsets / fs, n)) @ window) ** 2
    kernel /= kernel.sum()
    grid = (np.asarray(f_bins)[:, None] + offsets[None, :]).ravel()
    values = response(grid).reshape(-1, len(f_bins), len(offsets))
    return np.einsum("obk,k->ob", values, kernel)


def peak(f, magnitude, low, high):
    """The frequency of the largest |T| in [low, high], refined by a parabola through the
    three bins around it (on the log magnitude)."""
    band = np.flatnonzero((f >= low) & (f <= high))
    k = band[np.argmax(magnitude[band])]
    a, b, c = np.log(magnitude[k - 1:k + 2])
    return f[k] + 0.5 * (a - c) / (a - 2 * b + c) * (f[1] - f[0])


def test_the_plant_files_hold_what_the_fmus_expect():
    condensed, cb = Plant(DATA / "mvms_condensed_cb.plant"), Plant(DATA / "mvms_cb.plant")
    for plant in (condensed, cb):
        for matrix in (plant.mass, plant.stiffness):
            assert np.max(np.abs(matrix - matrix.T)) <= 1e-12 * np.max(np.abs(matrix))
        assert np.all(np.linalg.eigvalsh(plant.mass) > 0)
    assert condensed.n == 14 and [g for g, _ in condensed.ground] == ["z"] and condensed.modal == list(range(3, 14))
    assert [g for g, _ in cb.ground] == ["x", "y", "z"] and all(len(rows) == 3 for _, rows in cb.ground)
    assert set(LABELS) <= set(cb.ports)
    # Each actuator port pushes its coil (+1) against its body (-1).
    for label in LABELS:
        assert sorted(cb.ports[label][cb.ports[label] != 0]) == [-1.0, 1.0]


@pytest.mark.slow
@pytest.mark.parametrize("identifier", PLANTS)
def test_vertical_time_responses_agree_with_the_matrices_frequency_responses(identifier):
    """White ground acceleration through FMPy for 3000 s at 1 ms; the Welch H1 estimate of each
    vertical transmissibility against NumPy's (K - w^2 M + j w C) u = m0 a0 on the same matrices
    (modal damping 0.05, large mass, and for MvmsCB its 12 coils shorted by their zero-volt
    amplifiers), within 0.5 dB from 0.1 to 20 Hz."""
    file, ground, outputs, coils = PLANTS[identifier]
    step, steps, segment = 1e-3, 3_000_000, 2**18
    a0 = np.random.default_rng(3).standard_normal(steps)
    slave = Slave(identifier)
    begin = time.perf_counter()
    y = slave.run(a0[:, None], [ground], [name for name, _ in outputs], step)
    wall = time.perf_counter() - begin
    slave.free()
    assert np.all(np.isfinite(y))
    f, _ = h1(a0, y[:, 0], 1 / step, segment)
    # Every 8th bin over the band, and every bin around the two resonances.
    index = np.flatnonzero((f >= 0.1) & (f <= 20.0))
    band = np.union1d(index[::8], index[(f[index] > 0.35) & (f[index] < 1.1)])
    plant = Plant(DATA / file)
    response = lambda grid: transmissibility(plant, grid, [port for _, port in outputs], ground="z",
                                             coils=(*COILS, coils) if coils else None)
    expected = as_estimated(response, f[band], 1 / step, segment)
    report = [f"{identifier}: {steps} steps in {wall:.1f} s through FMPy"]
    for j, (name, port) in enumerate(outputs):
        _, estimate = h1(a0, y[:, j], 1 / step, segment)
        error = db(estimate[band]) - db(expected[j])
        worst = int(np.argmax(np.abs(error)))
        report.append(f"  {name}: worst {error[worst]:+.3f} dB at {f[band][worst]:.3f} Hz over {len(band)} bins; "
                      f"peak {np.max(db(expected[j])):.2f} dB")
        assert np.max(np.abs(error)) < 0.5, report[-1]
    print("\n" + "\n".join(report))


def libcosim_ground_noise_run(fmu, step, stop, record, seed=1):
    """GroundNoise into the plant's a0_z, run by libcosim with its fixed-step algorithm;
    returns the recorded plant outputs and the ground acceleration at every step."""
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    log_output_level(CosimLogLevel.ERROR)
    nanoseconds = 1_000_000_000
    execution = CosimExecution.from_step_size(step_size=int(round(step * nanoseconds)))
    ground = execution.add_local_slave(CosimLocalSlave(fmu_path=str(FMU_DIR / "GroundNoise.fmu"), instance_name="ground"))
    plant = execution.add_local_slave(CosimLocalSlave(fmu_path=str(fmu), instance_name="plant"))
    refs = {index: {v.name.decode(): v.reference for v in execution.slave_variables(index)} for index in (ground, plant)}
    execution.integer_initial_value(ground, refs[ground]["seed"], seed)
    execution.connect_real_variables(ground, refs[ground]["a0"], plant, refs[plant]["a0_z"])
    n = int(round(stop / step))
    observer = CosimObserver.create_time_series(buffer_size=n + 2)
    execution.add_observer(observer)
    probes = [(ground, "a0")] + [(plant, name) for name in record]
    for index, name in probes:
        observer.start_time_series(index, refs[index][name], CosimVariableType.REAL)
    begin = time.perf_counter()
    assert execution.simulate_until(int(round(stop * nanoseconds)))
    wall = time.perf_counter() - begin
    history = {}
    for index, name in probes:
        samples = observer.time_series_real_samples(index, refs[index][name], from_step=0, sample_count=n + 1)
        history[name] = np.array(samples[2], dtype=float)
    return history, wall


def ground_noise_run(fmu, step, steps, record, seed=1):
    """GroundNoise into the plant's a0_z, stepped through FMPy's FMU2Slave (the C interface, by
    the ctypes functions FMPy loaded) in libcosim's order: both step from the same instant,
    then the new a0 is set. Returns a0 and the recorded plant outputs at every step."""
    ground, plant = Slave("GroundNoise", {"seed": seed}), Slave("MvmsCB", path=fmu)
    vr_a0 = (ctypes.c_uint * 1)(ground.vr("a0"))
    vr_in = (ctypes.c_uint * 1)(plant.vr("a0_z"))
    vr_out = (ctypes.c_uint * len(record))(*[plant.vr(n) for n in record])
    a0, y = (ctypes.c_double * 1)(), (ctypes.c_double * len(record))()
    history = np.empty((steps, 1 + len(record)))
    g, p = ground.fmu, plant.fmu
    step_g, step_p, get_g, get_p, set_p = g.fmi2DoStep, p.fmi2DoStep, g.fmi2GetReal, p.fmi2GetReal, p.fmi2SetReal
    cg, cp = g.component, p.component
    begin = time.perf_counter()
    get_g(cg, vr_a0, 1, a0)
    set_p(cp, vr_in, 1, a0)
    t = 0.0
    for k in range(steps):
        if step_g(cg, t, step, 1) or step_p(cp, t, step, 1):
            raise RuntimeError(f"fmi2DoStep refused at t = {t}")
        t += step
        get_g(cg, vr_a0, 1, a0)
        get_p(cp, vr_out, len(record), y)
        history[k, 0] = a0[0]
        history[k, 1:] = y
        set_p(cp, vr_in, 1, a0)
    wall = time.perf_counter() - begin
    ground.free()
    plant.free()
    return history, wall


@pytest.mark.slow
@pytest.mark.libcosim
def test_1000_s_of_the_full_cb_plant_at_0_1_ms_driven_by_ground_noise():
    """10^7 steps of MvmsCB (voltage mode, coils shorted) fed by GroundNoise through FMPy: no
    NaN, a bounded response, and the VIBISIO and MPLAT vertical transmissibilities peak within
    1 % of the frequencies NumPy finds on the plant file's matrices. (libcosim runs the same
    pair in the export-plant test; at 10^7 steps its per-step overhead, about 40 us with the
    time-series observer, would make this test take seven minutes.)"""
    step, steps = 1e-4, 10_000_000
    record = ["a_vibisio_z", "a_top_plate_z", "d_interferometer1"]
    history, wall = ground_noise_run(FMU_DIR / "MvmsCB.fmu", step, steps, record)
    assert np.all(np.isfinite(history))
    a0 = history[:, 0]
    assert np.max(np.abs(history[:, 2])) < 10 * np.max(np.abs(a0))
    decimation, segment = 100, 2**15
    fs = 1 / (step * decimation)
    plant = Plant(DATA / "mvms_cb.plant")
    fine = np.linspace(0.3, 1.2, 9001)
    exact = transmissibility(plant, fine, ["vibisio.z", "top_plate.z"], coils=(*COILS, LABELS))
    report = [f"MvmsCB + GroundNoise, {steps * step:.0f} s at {step} s through FMPy: {wall:.1f} s wall ({steps * step / wall:.1f} x real time)"]
    for j, name in enumerate(["a_vibisio_z", "a_top_plate_z"]):
        f, T = h1(a0[::decimation], history[::decimation, 1 + j], fs, segment)
        for low, high in ((0.35, 0.6), (0.8, 1.1)):
            seen = peak(f, np.abs(T), low, high)
            band = (fine >= low) & (fine <= high)
            expected = fine[band][np.argmax(np.abs(exact[j][band]))]
            report.append(f"  {name}: resonance {seen:.4f} Hz, NumPy on the matrices {expected:.4f} Hz ({100 * (seen / expected - 1):+.2f} %)")
            assert abs(seen / expected - 1) < 0.01, report[-1]
    print("\n" + "\n".join(report))


@pytest.mark.slow
def test_the_skyhook_loop_attenuates_the_condensed_plant_as_the_2dof_plant():
    """ssp/ActuatorMode.ssd with its plant swapped for MvmsCondensedCB (same connector names),
    modal damping 0.05 on both plants, feedforward off: the sky-hook feedback lowers T1 = a1/a0
    at the first resonance by the same amount on both plants, within 1 dB."""
    step, stop = 1e-3, 1000.0
    record = [("ground", "a0"), ("plant", "a1")]
    attenuation, report = {}, []
    modal = {"damping": 3, "xi": 0.05}
    for identifier, plant_values in (("Mvms2Dof", modal), ("MvmsCondensedCB", modal)):
        structure = SystemStructure("ActuatorMode")
        identifier_of_plant = structure.components["plant"]
        structure.components["plant"] = (identifier, identifier_of_plant[1])
        peaks = {}
        for g in (0.0, 824.83):
            overrides = {"skyhook": {"g": g, "f_sat": 0.0}, "feedforward": {"c1_hat": 0.0, "k1_hat": 0.0}, "plant": plant_values}
            master = FmpyMaster(structure, overrides)
            _, history = master.run(step, stop, record)
            master.free()
            a0, a1 = history[("ground", "a0")][::10], history[("plant", "a1")][::10]
            f, T1 = h1(a0, a1, 100.0, 8192)
            band = (f > 0.35) & (f < 0.6)
            peaks[g] = (f, np.abs(T1))
        f, open_loop = peaks[0.0]
        k = np.flatnonzero((f > 0.35) & (f < 0.6))[np.argmax(open_loop[(f > 0.35) & (f < 0.6)])]
        attenuation[identifier] = db(peaks[824.83][1][k]) - db(open_loop[k])
        report.append(f"  {identifier}: open-loop T1 peak {db(open_loop[k]):.2f} dB at {f[k]:.3f} Hz, closed loop {db(peaks[824.83][1][k]):.2f} dB: {attenuation[identifier]:+.2f} dB")
    print("\nsky-hook g = 824.83 at the first resonance:\n" + "\n".join(report))
    assert abs(attenuation["Mvms2Dof"] - attenuation["MvmsCondensedCB"]) < 1.0
    assert attenuation["MvmsCondensedCB"] < -10.0


def dof_map(plant):
    """The DOF map of the reference CB plant, read off its ports (1-based rows)."""
    row = lambda v, sign=1.0: int(np.flatnonzero(v == sign)[0]) + 1
    lines = ['description = "reference CB plant, exported from its own matrices"']
    for label in LABELS:
        p = plant.ports[label]
        lines += ["[[actuator]]", f'label = "{label}"', f"coil = {row(p)}", f"body = {row(p, -1.0)}"]
    feet = [[plant.ground[d][1][k] + 1 for d in range(3)] for k in range(3)]
    top = [row(plant.ports[f"top_plate.{d}"]) for d in ("x", "y", "z", "rx", "ry", "rz")]
    interferometers = [[row(plant.ports[f"interferometer{k}"], -1.0), row(plant.ports[f"interferometer{k}"])] for k in range(1, 7)]
    header = [f"feet = {feet}", f"top_plate = {top}", f"interferometer = {interferometers}",
              f"modal = [[{plant.modal[0] + 1}, {plant.modal[-1] + 1}]]"]
    return "\n".join(header + lines) + "\n"


def export(tmp_path, name, extra):
    out = tmp_path / name
    done = subprocess.run([str(MVMS), "export-plant", *extra, "--output", str(out)], capture_output=True, text=True)
    return done, out / "MvmsCB.fmu"


COMPARED = ["d_interferometer1", "d_interferometer4", "a_top_plate_z", "a_top_plate_rx", "i_ACT_VB_L_+X", "f_act_ACT_MP_H_-X", "a_base_z"]
DRIVEN = ["a0_x", "a0_z", "e_ACT_VB_L_+X", "e_ACT_MP_H_-X", "f_iut_z", "m_iut_x"]


def drive(path, identifier="MvmsCB"):
    inputs = np.random.default_rng(5).standard_normal((20_000, len(DRIVEN))).repeat(5, axis=0)
    slave = Slave(identifier, path=path)
    y = slave.run(inputs, DRIVEN, COMPARED, 1e-4)
    slave.free()
    return y


@pytest.fixture(scope="module")
def reference_matrices(tmp_path_factory):
    folder = tmp_path_factory.mktemp("export")
    plant = Plant(DATA / "mvms_cb.plant")
    (folder / "map.toml").write_text(dof_map(plant))
    scipy.io.savemat(folder / "cb.mat", {"K": plant.stiffness, "M": plant.mass})
    dense = lambda m: {"rows": m.shape[0], "cols": m.shape[1], "entries": [[int(i), int(j), float(m[i, j])] for i, j in zip(*np.nonzero(m))]}
    job = folder / "op4.json"
    job.write_text(json.dumps({"kind": "op4_dense", "path": str(folder / "cb.op4"), "matrices": {"KAA": dense(plant.stiffness), "MAA": dense(plant.mass)}}))
    done = subprocess.run([str(NASTRAN_PYTHON), str(ROOT / "tests/python/support/nastran_writer.py"), str(job)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return folder, plant


@pytest.mark.libcosim
@pytest.mark.parametrize("kind", ["mat", "op4"])
def test_export_plant_on_matrices_written_by_scipy_and_pynastran_behaves_as_the_shipped_plant(reference_matrices, tmp_path, kind):
    folder, plant = reference_matrices
    names = {"mat": ["--stiffness-variable", "K", "--mass-variable", "M"], "op4": ["--stiffness-variable", "KAA", "--mass-variable", "MAA"]}[kind]
    done, fmu = export(tmp_path, kind, ["--stiffness", str(folder / f"cb.{kind}"), "--mass", str(folder / f"cb.{kind}"), *names,
                                         "--dof-map", str(folder / "map.toml"), "--xi", "0.05"])
    assert done.returncode == 0, done.stderr
    assert "seismometer1.x" in done.stdout  # the map names no seismometer: reported as reading 0
    assert validate_fmu(str(fmu)) == []
    ours, shipped = drive(fmu), drive(None)
    scale = np.max(np.abs(shipped), axis=0)
    error = np.max(np.abs(ours - shipped), axis=0) / scale
    print(f"\nexport-plant from {kind}: largest relative difference to the shipped MvmsCB {np.max(error):.1e}")
    # .mat stores the doubles as they are; pyNastran's ASCII OP4 keeps 16 significant digits.
    assert np.max(error) < (1e-12 if kind == "mat" else 1e-9), dict(zip(COMPARED, error))
    # libcosim runs it too.
    history, _ = libcosim_ground_noise_run(fmu, 1e-4, 10.0, ["a_top_plate_z"])
    assert np.all(np.isfinite(history["a_top_plate_z"])) and np.max(np.abs(history["a_top_plate_z"])) > 0


def test_export_plant_refuses_a_missing_row_and_an_unsymmetric_stiffness(reference_matrices, tmp_path):
    folder, plant = reference_matrices
    lines = (folder / "map.toml").read_text().splitlines()
    top = next(k for k, line in enumerate(lines) if line.startswith("top_plate"))
    rows = json.loads(lines[top].split("=", 1)[1])
    lines[top] = f"top_plate = {[plant.n + 7] + rows[1:]}"
    (tmp_path / "bad.toml").write_text("\n".join(lines) + "\n")
    matrices = ["--stiffness", str(folder / "cb.mat"), "--mass", str(folder / "cb.mat"), "--stiffness-variable", "K", "--mass-variable", "M"]
    done, fmu = export(tmp_path, "row", [*matrices, "--dof-map", str(tmp_path / "bad.toml")])
    assert done.returncode != 0 and f"top_plate names row {plant.n + 7}" in done.stderr and not fmu.exists(), done.stderr
    K = plant.stiffness.copy()
    K[3, 10] += 1e-3 * np.max(np.abs(K))
    scipy.io.savemat(tmp_path / "skew.mat", {"K": K, "M": plant.mass})
    done, fmu = export(tmp_path, "skew", ["--stiffness", str(tmp_path / "skew.mat"), "--mass", str(tmp_path / "skew.mat"),
                                          "--stiffness-variable", "K", "--mass-variable", "M", "--dof-map", str(folder / "map.toml")])
    assert done.returncode != 0 and "not symmetric" in done.stderr and "skew.mat" in done.stderr and not fmu.exists(), done.stderr


def test_a_damaged_plant_resource_is_refused_at_instantiation():
    folder = extract(str(FMU_DIR / "MvmsCB.fmu"))
    try:
        resource = f"{folder}/resources/mvms_cb.plant"
        data = open(resource, "rb").read()
        open(resource, "wb").write(data[: len(data) // 2])
        logbook = Logbook()
        description = read_model_description(str(FMU_DIR / "MvmsCB.fmu"))
        fmu = FMU2Slave(guid=description.guid, unzipDirectory=str(folder), modelIdentifier="MvmsCB", instanceName="damaged")
        with pytest.raises(Exception):
            fmu.instantiate(callbacks=logbook.callbacks)
        assert any("mvms_cb.plant" in m and "truncated" in m for _, _, m in logbook.messages), logbook.messages
    finally:
        cleanup(folder)


def test_an_altered_stored_decomposition_is_refused_at_initialisation():
    """Issue 29: the plant file stores the eigen-decompositions the modal form needs; one whose
    eigenvectors were altered (and the file's checksum made right again, so that only the
    residual check can tell) no longer reproduces the plant's matrix, and an instance in
    voltage mode (whose coil currents couple the modes) refuses to initialise, naming the file.
    The same file unaltered initialises, and in force mode with modal damping (no coupled
    component, no decomposition used) the altered file is no obstacle."""
    shipped = Plant(DATA / "mvms_cb.plant")
    assert len(shipped.decompositions) >= 3
    folder = extract(str(FMU_DIR / "MvmsCB.fmu"))
    try:
        resource = f"{folder}/resources/mvms_cb.plant"
        raw = bytearray(open(resource, "rb").read())
        # One entry of every stored V, which starts after its digest (8 bytes) and size (4).
        for digest, _, _ in shipped.decompositions:
            at = raw.index(struct.pack("<Q", digest)) + 12 + 8 * 7
            value = struct.unpack_from("<d", raw, at)[0]
            struct.pack_into("<d", raw, at, value * (1 + 1e-6) + 1e-9)
        body = bytes(raw[:-8])
        open(resource, "wb").write(body + struct.pack("<Q", fnv1a(body)))
        description = read_model_description(str(FMU_DIR / "MvmsCB.fmu"))
        vr = {v.name: v.valueReference for v in description.modelVariables}

        def initialise(settings):
            logbook = Logbook()
            fmu = FMU2Slave(guid=description.guid, unzipDirectory=str(folder), modelIdentifier="MvmsCB",
                            instanceName="stored")
            fmu.instantiate(callbacks=logbook.callbacks)
            try:
                fmu.setupExperiment(startTime=0.0)
                fmu.enterInitializationMode()
                fmu.setInteger([vr[name] for name in settings], list(settings.values()))
                fmu.exitInitializationMode()
                return None
            except Exception:
                return logbook.messages
            finally:
                fmu.freeInstance()

        refused = initialise({"actuators": 2})
        assert refused is not None, "an altered decomposition was accepted"
        assert any("mvms_cb.plant" in m and "does not reproduce its matrix" in m for _, _, m in refused), refused
        assert initialise({"actuators": 1, "damping": 3}) is None
    finally:
        cleanup(folder)


def test_a_wrench_estimate_over_other_signals_is_refused_at_instantiation():
    """MplatController forms the 45 signals of docs/models.md 4.3 in their order: a geometry
    whose fitted estimate reads others (here two swapped) would mix them silently, so it is
    refused, and the log says why."""
    folder = extract(str(FMU_DIR / "MplatController.fmu"))
    try:
        resource = f"{folder}/resources/mvms_cb.geometry.json"
        geometry = json.loads(open(resource).read())
        names = geometry["wrench_estimate"]["inputs"]
        names[0], names[1] = names[1], names[0]
        open(resource, "w").write(json.dumps(geometry))
        logbook = Logbook()
        description = read_model_description(str(FMU_DIR / "MplatController.fmu"))
        fmu = FMU2Slave(guid=description.guid, unzipDirectory=str(folder), modelIdentifier="MplatController",
                        instanceName="swapped")
        with pytest.raises(Exception):
            fmu.instantiate(callbacks=logbook.callbacks)
        assert any("mvms_cb.geometry.json" in m and "wrench estimate reads" in m for _, _, m in logbook.messages), \
            logbook.messages
    finally:
        cleanup(folder)


@pytest.mark.slow
def test_the_condensed_design_holds_the_mplat_of_the_condensed_plant_in_sensor_mode():
    """ssp/SensorMode.ssd with its plant swapped for MvmsCondensedCB and HinfController on its
    second design (design = 2, the project's design for the condensed plant), through the FMPy
    master at 1e-4 s for 100 s: stable, the MPLAT displacement at least 100 times lower than in
    open loop over the last 50 s, the actuator force within 3 N."""
    step, stop = 1e-4, 100.0
    structure = SystemStructure("SensorMode")
    structure.components["plant"] = ("MvmsCondensedCB", structure.components["plant"][1])
    record = [("plant", "d_mplat"), ("controller", "f_c")]
    closed = FmpyMaster(structure, {"controller": {"design": 2}})
    times, history = closed.run(step, stop, record)
    closed.free()
    open_loop = FmpyMaster(structure, without={("controller", "f_c", "plant", "f_c2")})
    _, free = open_loop.run(step, stop, record)
    open_loop.free()
    d = history[("plant", "d_mplat")]
    assert np.all(np.isfinite(d))
    last = times >= stop / 2
    reduction = np.std(free[("plant", "d_mplat")][last]) / np.std(d[last])
    quarter = len(d) // 4
    print(f"\ncondensed plant, sensor mode, its own H-infinity design: d_mplat {reduction:.0f} times lower than open loop, "
          f"largest force {np.max(np.abs(history[('controller', 'f_c')])):.4f} N")
    assert np.max(np.abs(d[-quarter:])) <= 2 * np.max(np.abs(d[-2 * quarter:-quarter])) + 1e-9
    assert reduction >= 100
    assert np.max(np.abs(history[("controller", "f_c")])) <= 3.0


def test_export_plant_reduces_a_full_model_as_the_shipped_plant_was_reduced(tmp_path):
    """`mvms reference` writes the full FE model (2,163 DoFs); export-plant --cut-off 500
    reduces it onto the rows a DOF map names (the vertical actuators, the feet, the top-plate
    centre, the vertical interferometers; the map is read off the model's interface file). In
    force mode, driven by slow ground motion, actuator forces and an IUT force, the exported FMU
    follows the shipped MvmsCB (reduced onto a larger interface): displacements and forces
    within 1e-5 of each signal. The top plate's acceleration differs by a few per cent: its
    direct response to a point force (the feedthrough, which dominates its peak) depends on
    which fixed-interface modes the two reductions keep above 500 Hz."""
    model = tmp_path / "model"
    done = subprocess.run([str(MVMS), "reference", "--cells", "8", "--output", str(model)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    lines = [l.split() for l in (model / "interface.txt").read_text().splitlines() if l.strip() and not l.startswith("#")]
    vertical = lambda l: len(l) == 6 and [float(x) for x in l[3:]] == [0.0, 0.0, 1.0]
    text = []
    for j, label in enumerate(LABELS):
        coil, body = lines[2 * j], lines[2 * j + 1]
        if vertical(coil):
            text += ["[[actuator]]", f'label = "{label}"', f"coil = {coil[2]}", f"body = {body[2]}"]
    feet = [[int(lines[24 + 3 * k + d][0]) for d in range(3)] for k in range(3)]
    top = [int(lines[33 + d][0]) for d in range(6)]
    beams = [[int(lines[40 + 2 * k][2]), int(lines[41 + 2 * k][2])] for k in range(6) if vertical(lines[40 + 2 * k])]
    header = [f"feet = {feet}", f"top_plate = {top}", f"interferometer = {beams}"]
    (tmp_path / "map.toml").write_text("\n".join(header + text) + "\n")
    done, fmu = export(tmp_path, "full", ["--stiffness", str(model / "stiffness.mtx"), "--mass", str(model / "mass.mtx"),
                                          "--dof-map", str(tmp_path / "map.toml"), "--cut-off", "500"])
    assert done.returncode == 0, done.stderr
    assert "reduced from 2163 DoFs" in done.stdout, done.stdout
    t = np.arange(20_000) * 1e-3
    inputs = np.column_stack([0.05 * np.sin(2 * np.pi * 0.3 * t), 0.5 * np.sin(2 * np.pi * 1.7 * t), 0.3 * np.cos(2 * np.pi * 0.7 * t), 0.2 * np.sin(2 * np.pi * 2.3 * t)])
    driven = ["a0_z", "f_c_ACT_VB_L_+X", "f_c_ACT_MP_L_+X", "f_iut_z"]
    # The shipped plant's interferometers 1, 3, 5 are the vertical ones, the map's 1, 2, 3.
    ours_names = ["a_top_plate_z", "d_interferometer1", "d_interferometer2", "a_base_z", "f_act_ACT_MP_L_+X"]
    shipped_names = ["a_top_plate_z", "d_interferometer1", "d_interferometer3", "a_base_z", "f_act_ACT_MP_L_+X"]
    results = []
    for path, names in ((fmu, ours_names), (None, shipped_names)):
        slave = Slave("MvmsCB", {"actuators": 1, "f_sat": 0.0}, path=path)
        results.append(slave.run(inputs, driven, names, 1e-3))
        slave.free()
    ours, shipped = results
    error = np.max(np.abs(ours - shipped), axis=0) / np.max(np.abs(shipped), axis=0)
    print(f"\nexport-plant --cut-off 500 on the full model against the shipped MvmsCB: {dict(zip(shipped_names, np.round(error, 6)))}")
    assert np.all(error[1:] < 1e-5) and error[0] < 0.05, dict(zip(shipped_names, error))


def test_export_plant_repackages_the_six_dof_controllers_with_the_users_geometry(tmp_path):
    """A user's plant whose seismometers sit elsewhere: the reference CB plant's matrices from
    `mvms reference-plants --matrices`, with a DOF map that puts three tri-axial "seismometers"
    on nine single rows of the VIBISIO (the six MPLAT actuator bodies and three interferometer
    heads, so those actuators and interferometers leave the map). export-plant must repackage
    VibisioController with the geometry of that plant, from its stiffness. In ActuatorModeCB,
    200 s of ground noise at 1 ms through `mvms simulate`, the exported plant with the
    repackaged controller must give the shipped loop's histories (the VIBISIO is rigid in the
    loop's band, so the nine other sensors see the same rigid motion), and the shipped
    controller, whose mapping is for the shipped seismometers, must not. The map without any
    seismometers gets no controller, says why, and removes the one of the earlier export."""
    cb = tmp_path / "cb"
    done = subprocess.run([str(MVMS), "reference-plants", "--output", str(tmp_path / "data"), "--matrices", str(cb)],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    # The map without its own seismometers (reference-plants writes them as recovered readings).
    text = re.sub(r"# x, y, z of each seismometer[^\n]*\nseismometer = \[\n.*?\n\]\n", "", (cb / "dof_map.toml").read_text(), flags=re.S)
    assert "seismometer =" not in text
    (tmp_path / "no_seismometers.toml").write_text(text)
    header, *actuators = text.split("[[actuator]]")
    kept, bodies = [], []
    for block in actuators:
        label = block.split('label = "')[1].split('"')[0]
        if "_MP_" in label:
            bodies.append(int(block.split("body = ")[1].split()[0]))
        else:
            kept.append("[[actuator]]" + block)
    line = next(l for l in header.splitlines() if l.startswith("interferometer = "))
    heads = [pair[0] for pair in json.loads(line.split("=", 1)[1])]
    header = header.replace(line + "\n", "")
    seismometers = [bodies[0:3], bodies[3:6], heads[0:3]]
    (tmp_path / "map.toml").write_text(f"seismometer = {seismometers}\n" + header + "".join(kept))
    out = tmp_path / "out"
    export = lambda dof_map: subprocess.run([str(MVMS), "export-plant", "--stiffness", str(cb / "stiffness.mtx"), "--mass",
                                             str(cb / "mass.mtx"), "--dof-map", str(dof_map), "--output", str(out)],
                                            capture_output=True, text=True)
    done = export(tmp_path / "map.toml")
    assert done.returncode == 0, done.stderr
    assert f"{out / 'VibisioController.fmu'}: VibisioController with this plant's geometry" in done.stdout, done.stdout
    assert "MplatController not repackaged" in done.stdout and "no interferometer mapping" in done.stdout, done.stdout
    assert not (out / "MplatController.fmu").exists()
    assert validate_fmu(str(out / "VibisioController.fmu")) == []
    folder = extract(str(out / "VibisioController.fmu"))
    try:
        assert open(f"{folder}/resources/mvms_cb.geometry.json", "rb").read() == (out / "geometry.json").read_bytes()
    finally:
        cleanup(folder)

    recorded = ["plant.a_top_plate_z", "plant.a_top_plate_x", "vibisio.f_c_ACT_VB_L_+X", "vibisio.f_c_ACT_VB_H_-X+Y"]
    def run(name, replacements):
        csv = tmp_path / f"{name}.csv"
        arguments = [str(MVMS), "simulate", str(FMU_DIR / "ActuatorModeCB.ssp"), "--stop", "200", "--step", "1e-3", "--quiet",
                     "--output", str(csv)]
        arguments += [a for r in recorded for a in ("--record", r)]
        arguments += [a for r in replacements for a in ("--replace", r)]
        done = subprocess.run(arguments, capture_output=True, text=True)
        assert done.returncode == 0, done.stderr
        return np.loadtxt(csv, delimiter=",", skiprows=1)[:, 1:]
    shipped = run("shipped", [])
    user = run("user", [f"plant={out / 'MvmsCB.fmu'}", f"vibisio={out / 'VibisioController.fmu'}"])
    unadapted = run("unadapted", [f"plant={out / 'MvmsCB.fmu'}"])
    spread = lambda a: np.std(a - shipped, axis=0) / np.std(shipped, axis=0)
    print(f"\nexported plant and repackaged controller against the shipped loop: {dict(zip(recorded, spread(user).round(7)))}; "
          f"with the shipped controller: {dict(zip(recorded, spread(unadapted).round(3)))}")
    assert np.all(spread(user) < 1e-3), spread(user)
    assert np.all(spread(unadapted) > 0.1), spread(unadapted)

    done = export(tmp_path / "no_seismometers.toml")
    assert done.returncode == 0, done.stderr
    assert f"VibisioController not repackaged: it would refuse this geometry: resource {out / 'geometry.json'}: the geometry has no seismometer mapping" in done.stdout, done.stdout
    assert not (out / "VibisioController.fmu").exists() and (out / "geometry.json").exists()


def test_the_reference_plants_own_map_exports_the_shipped_plant_bit_for_bit_with_both_controllers(tmp_path):
    """`mvms reference-plants --matrices` writes the CB plant's matrices and a DOF map whose
    seismometers and VIBISIO centre, no DoFs of the reduced plant, are the weighted sums of rows
    that recover them. export-plant on that map must give the shipped plant file's matrices and
    every port bit for bit, and repackage both six-DoF controllers, whose geometry (from the
    stiffness) agrees with the shipped one (from the node coordinates) to the isolator modes'
    rounding; SensorModeCB with the three exported FMUs gives the shipped loop's histories. A
    recovered reading with a weight too few is refused, naming the seismometer."""
    cb = tmp_path / "cb"
    done = subprocess.run([str(MVMS), "reference-plants", "--output", str(tmp_path / "data"), "--matrices", str(cb)],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    out = tmp_path / "out"
    export = lambda dof_map, output=out: subprocess.run(
        [str(MVMS), "export-plant", "--stiffness", str(cb / "stiffness.mtx"), "--mass", str(cb / "mass.mtx"),
         "--dof-map", str(dof_map), "--output", str(output)], capture_output=True, text=True)
    done = export(cb / "dof_map.toml")
    assert done.returncode == 0, done.stderr
    ours, shipped = Plant(out / "plant.mvmsplant"), Plant(DATA / "mvms_cb.plant")
    assert np.array_equal(ours.stiffness, shipped.stiffness) and np.array_equal(ours.mass, shipped.mass)
    assert ours.ground == shipped.ground and ours.modal == shipped.modal
    assert set(ours.ports) == set(shipped.ports)
    assert [name for name in shipped.ports if not np.array_equal(ours.ports[name], shipped.ports[name])] == []
    assert "not in the DOF map" not in done.stdout, done.stdout
    for identifier in ("VibisioController", "MplatController"):
        assert f"{out / identifier}.fmu: {identifier} with this plant's geometry" in done.stdout, done.stdout
        assert validate_fmu(str(out / f"{identifier}.fmu")) == []
    geometry, reference = json.loads((out / "geometry.json").read_text()), json.loads((DATA / "mvms_cb.geometry.json").read_text())
    for key in ("seismometers", "interferometers", "vibisio_actuators", "mplat_actuators"):
        a, b = np.array(geometry[key]["matrix"]), np.array(reference[key]["matrix"])
        assert np.max(np.abs(a - b)) < 2e-6 * np.max(np.abs(b)), key

    recorded = ["mplat.f_iut_est_x", "mplat.m_iut_est_z", "mplat.f_c_ACT_MP_H_-X", "vibisio.f_c_ACT_VB_L_+X", "plant.d_interferometer2"]
    def run(name, replacements):
        csv = tmp_path / f"{name}.csv"
        arguments = [str(MVMS), "simulate", str(FMU_DIR / "SensorModeCB.ssp"), "--stop", "5", "--quiet", "--output", str(csv)]
        arguments += [a for r in recorded for a in ("--record", r)] + [a for r in replacements for a in ("--replace", r)]
        done = subprocess.run(arguments, capture_output=True, text=True)
        assert done.returncode == 0, done.stderr
        return np.loadtxt(csv, delimiter=",", skiprows=1)[:, 1:]
    theirs = run("shipped", [])
    mine = run("exported", [f"{c}={out / f}" for c, f in (("plant", "MvmsCB.fmu"), ("mplat", "MplatController.fmu"),
                                                         ("vibisio", "VibisioController.fmu"))])
    spread = np.std(mine - theirs, axis=0) / np.std(theirs, axis=0)
    print(f"\nreference-plants' own map through export-plant: SensorModeCB histories against the shipped loop {spread}")
    assert np.all(spread < 1e-5), spread

    lines = (cb / "dof_map.toml").read_text().split("\n")
    k = next(k for k, line in enumerate(lines) if line.startswith("seismometer = ")) + 2
    # Seismometer 1's x reading loses its first weight.
    lines[k] = re.sub(r"weights = \[[^,]*, ", "weights = [", lines[k], count=1)
    (tmp_path / "short.toml").write_text("\n".join(lines))
    done = export(tmp_path / "short.toml", tmp_path / "short")
    assert done.returncode != 0 and "short.toml" in done.stderr and "seismometer 1" in done.stderr \
        and "as many weights as rows" in done.stderr and not (tmp_path / "short").exists(), done.stderr


@pytest.mark.slow
def test_a_full_fe_model_exports_to_the_shipped_six_dof_plant_geometry_and_controllers(tmp_path):
    """`mvms reference` writes the full FE model (2,163 DoFs) with a DOF map that names every
    port at its node, the skewed lateral actuators and beams with their axes. export-plant
    --cut-off 500 on it must give, from the matrices alone (the stiffness route of
    docs/models.md 2.10), the geometry the shipped plant has from the node coordinates: to the
    rounding of the isolator modes (1e-6) for the seismometers and the VIBISIO actuators, to
    1e-9 for the rest. With the exported plant and controllers, the two six-DoF loops must give
    the shipped loops' histories: ActuatorModeCB over 200 s at 1 ms, SensorModeCB over 10 s at
    1e-4 s in the band below 10 Hz (the two reductions keep different modes above 500 Hz). A
    map entry whose ends are nodes but which gives no axis is refused, naming it."""
    model = tmp_path / "model"
    done = subprocess.run([str(MVMS), "reference", "--cells", "8", "--output", str(model)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    out = tmp_path / "out"
    export = lambda dof_map: subprocess.run([str(MVMS), "export-plant", "--stiffness", str(model / "stiffness.mtx"), "--mass",
                                             str(model / "mass.mtx"), "--dof-map", str(dof_map), "--cut-off", "500",
                                             "--output", str(out)], capture_output=True, text=True)
    text = (model / "dof_map.toml").read_text()
    lines = text.splitlines()
    first_axis = next(k for k, l in enumerate(lines) if l.startswith("axis = "))
    (tmp_path / "no_axis.toml").write_text("\n".join(lines[:first_axis] + lines[first_axis + 1:]) + "\n")
    done = export(tmp_path / "no_axis.toml")
    assert done.returncode != 0 and "no_axis.toml" in done.stderr and "actuator ACT_VB_L_-X-Y" in done.stderr \
        and "needs an axis" in done.stderr and not out.exists(), done.stderr
    done = export(model / "dof_map.toml")
    assert done.returncode == 0, done.stderr
    for identifier in ("VibisioController", "MplatController"):
        assert f"{out / identifier}.fmu: {identifier} with this plant's geometry" in done.stdout, done.stdout
    ours, shipped = json.loads((out / "geometry.json").read_text()), json.loads((DATA / "mvms_cb.geometry.json").read_text())
    report = {}
    for key, tolerance in (("seismometers", 2e-6), ("vibisio_actuators", 2e-6), ("interferometers", 1e-9), ("mplat_actuators", 1e-9)):
        a, b = np.array(ours[key]["matrix"]), np.array(shipped[key]["matrix"])
        report[key] = np.max(np.abs(a - b)) / np.max(np.abs(b))
        assert report[key] < tolerance, (key, report[key])
    for key in ("vibisio_mass", "mplat_mass"):
        assert np.allclose(ours[key], shipped[key], rtol=1e-12, atol=1e-12 * np.max(np.abs(shipped[key])))

    def run(system, stop, step, recorded, replacements):
        csv = tmp_path / f"run{len(list(tmp_path.glob('run*.csv')))}.csv"
        arguments = [str(MVMS), "simulate", str(FMU_DIR / system), "--stop", str(stop), "--step", str(step), "--quiet", "--output", str(csv)]
        arguments += [a for r in recorded for a in ("--record", r)] + [a for r in replacements for a in ("--replace", r)]
        done = subprocess.run(arguments, capture_output=True, text=True)
        assert done.returncode == 0, done.stderr
        return np.loadtxt(csv, delimiter=",", skiprows=1)[:, 1:]
    spread = lambda a, b: np.std(a - b, axis=0) / np.std(b, axis=0)
    recorded = ["plant.a_top_plate_z", "plant.a_top_plate_x", "vibisio.f_c_ACT_VB_L_+X", "vibisio.f_c_ACT_VB_H_-X+Y"]
    actuator = spread(run("ActuatorModeCB.ssp", 200, 1e-3, recorded, [f"plant={out / 'MvmsCB.fmu'}", f"vibisio={out / 'VibisioController.fmu'}"]),
                      run("ActuatorModeCB.ssp", 200, 1e-3, recorded, []))
    recorded = ["mplat.f_iut_est_z", "mplat.f_iut_est_x", "mplat.m_iut_est_y", "mplat.f_c_ACT_MP_L_+X", "plant.d_interferometer1"]
    ours = run("SensorModeCB.ssp", 10, 1e-4, recorded, [f"plant={out / 'MvmsCB.fmu'}", f"mplat={out / 'MplatController.fmu'}",
                                                        f"vibisio={out / 'VibisioController.fmu'}"])
    theirs = run("SensorModeCB.ssp", 10, 1e-4, recorded, [])
    band = signal.butter(4, 10.0, fs=1e4, output="sos")
    settled = slice(20_000, None)
    sensor = spread(signal.sosfiltfilt(band, ours, axis=0)[settled], signal.sosfiltfilt(band, theirs, axis=0)[settled])
    print(f"\nfull FE model through export-plant: geometry against the shipped one {report}; ActuatorModeCB histories "
          f"{actuator.round(8)}; SensorModeCB below 10 Hz {sensor.round(8)}")
    assert np.all(actuator < 1e-4), actuator
    assert np.all(sensor < 1e-3), sensor
