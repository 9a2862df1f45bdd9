"""Hostile input at the C interface, each a reproduction of a call that returned fmi2OK with a
NaN or an infinity, accepted a forged state, accepted a plant file's bad defaults, or took a
step that was out of sequence: every one must now be refused with fmi2Error and a logged
reason, and leave the instance with good numbers only."""

import pathlib
import shutil
import struct
import zlib

import numpy as np
import pytest
from fmpy import extract

from harness import FMU_DIR, Slave, call_status, cleanup, fmu_path
from blocks import controller_fmu, refused_instantiation, state_space_file

ERROR = 3


def step_until_refused(slave, step, steps):
    """Steps until a step is refused; returns (index of the refused step, its time)."""
    t = 0.0
    for k in range(steps):
        status = call_status(slave.fmu.doStep, t, step)
        if status != 0:
            assert status == ERROR
            return k, t
        t += step
    raise AssertionError(f"{steps} steps without a refusal")


def all_outputs_finite(slave):
    outputs = [v for v in slave.description.modelVariables if v.causality == "output" and v.type == "Real"]
    return np.all(np.isfinite(slave.fmu.getReal([v.valueReference for v in outputs])))


def test_hinf_controller_driven_to_overflow_refuses_the_step_and_keeps_good_numbers():
    s = Slave("HinfController")
    s.set({"d_meas": 1e300})
    state = s.fmu.getFMUstate()
    k, t = step_until_refused(s, 1e-4, 1000)
    errors = s.logbook.errors()
    assert any("is not finite" in m and f"t = {t} s" in m for m in errors), errors
    assert all_outputs_finite(s)
    # An earlier state still restores, and stepping goes on from it.
    s.fmu.setFMUstate(state)
    s.set({"d_meas": 1e-6})
    for j in range(10):
        s.fmu.doStep(j * 1e-4, 1e-4)
    assert all_outputs_finite(s)
    s.free()


def test_cb_plant_with_an_overflowing_ground_acceleration_refuses_its_first_step():
    s = Slave("MvmsCB")
    s.set({"a0_z": 1e308})
    k, t = step_until_refused(s, 1e-4, 5)
    assert k == 0
    assert any("not finite" in m for m in s.logbook.errors())
    assert all_outputs_finite(s)
    s.free()


def test_unstable_controller_file_ends_in_an_error_not_in_minus_infinity(tmp_path):
    # K(s) = 1/(s - 700): e^(700 t) overflows near t = 1.01 s.
    import control as ct
    directory = controller_fmu(tmp_path, state_space_file(ct.ss([[700.0]], [[1.0]], [[1.0]], [[0.0]])))
    s = Slave("HinfController", {"f_sat": 0.0}, unzip_dir=directory)
    s.set({"d_meas": 1.0})
    k, t = step_until_refused(s, 1e-3, 2000)
    assert 0.9 < t < 1.1, t
    assert any("f_demand" in m or "f_c" in m or "internal state" in m for m in s.logbook.errors()), s.logbook.errors()
    assert all_outputs_finite(s)
    s.free()


@pytest.mark.parametrize("identifier,name,value", [
    ("GroundNoise", "sample_time", 5e-324),
    ("IutDisturbance", "frequency", 1e308),
    ("MvmsCB", "mass_ratio", 1e20),
    ("MvmsCondensedCB", "mass_ratio", 1e30),
])
def test_parameters_outside_the_range_of_correct_results_are_refused(identifier, name, value):
    s = Slave(identifier, initialise=False)
    assert call_status(s.fmu.setReal, [s.vr(name)], [value]) == ERROR
    assert any(name in m for m in s.logbook.errors())
    s.free()


def forge(blob, values=None, time=None):
    """A state blob with some values (by index) or the time replaced, and its CRC recomputed,
    as a forger would."""
    magic, version, length = blob[:8], *struct.unpack_from("<II", blob, 8)
    payload = bytearray(blob[16:16 + length])
    (guid_length,) = struct.unpack_from("<H", payload, 0)
    at = 2 + guid_length + 2
    if time is not None:
        struct.pack_into("<d", payload, at + 8, time)
    at += 16
    (count,) = struct.unpack_from("<I", payload, at)
    at += 4
    for index, value in (values or {}).items():
        assert index < count
        struct.pack_into("<d", payload, at + 8 * index, value)
    body = magic + struct.pack("<II", version, length) + bytes(payload)
    return body + struct.pack("<I", zlib.crc32(body))


@pytest.mark.parametrize("change", ["a0=nan", "f_sat=-1", "damping=99", "time=nan"])
def test_forged_fmu_state_passes_the_checks_of_a_set_call(change):
    s = Slave("Mvms2Dof")
    s.fmu.doStep(0.0, 1e-3)
    blob = bytes(s.fmu.serializeFMUstate(s.fmu.getFMUstate()))
    name, value = change.split("=")
    value = float(value)
    forged = forge(blob, time=value) if name == "time" else forge(blob, values={s.vr(name): value})
    s.logbook.clear()
    status = 0
    try:
        state = s.fmu.deSerializeFMUstate(forged)
        status = call_status(s.fmu.setFMUstate, state)
    except Exception:
        status = ERROR
    assert status == ERROR
    errors = s.logbook.errors()
    assert any(("time" in m) if name == "time" else (name in m) for m in errors), errors
    # The instance is unchanged and goes on.
    s.fmu.doStep(1e-3, 1e-3)
    assert all_outputs_finite(s)
    s.free()


def with_default(tmp_path, identifier, resource, name, value):
    """The FMU unpacked with one more default in its plant file (checksum recomputed)."""
    directory = pathlib.Path(extract(fmu_path(identifier), unzipdir=str(tmp_path / identifier)))
    path = directory / "resources" / resource
    raw = path.read_bytes()
    body = raw[:-8]
    # The defaults follow the description: u32 count, then (u16 length, name, f64) each; the
    # shipped plant has none. The stored decompositions (version 2) come after them.
    from plant_file import Plant, fnv1a
    plant = Plant(path)
    count_at = plant.defaults_at
    assert struct.unpack_from("<I", body, count_at) == (0,) and not plant.defaults, "the shipped plant carries no defaults"
    forged = struct.pack("<I", 1) + struct.pack("<H", len(name)) + name.encode() + struct.pack("<d", value)
    body = body[:count_at] + forged + body[count_at + 4:]
    path.write_bytes(body + struct.pack("<Q", fnv1a(body)))
    return directory


@pytest.mark.parametrize("name,value", [("f_sat", -5.0), ("stepping", 2.5), ("damping", 99.0)])
def test_plant_file_defaults_pass_the_parameter_checks(tmp_path, name, value):
    from fmpy import read_model_description
    from fmpy.fmi2 import FMU2Slave
    from harness import Logbook
    directory = with_default(tmp_path, "MvmsCB", "mvms_cb.plant", name, value)
    logbook = Logbook()
    fmu = FMU2Slave(guid=read_model_description(fmu_path("MvmsCB")).guid, unzipDirectory=str(directory),
                    modelIdentifier="MvmsCB", instanceName="p")
    with pytest.raises(Exception):
        fmu.instantiate(callbacks=logbook.callbacks)
    assert any("mvms_cb.plant" in m and "its default" in m and name in m for m in logbook.errors()), logbook.errors()


@pytest.mark.parametrize("identifier", ["Mvms2Dof", "Seismometer", "SkyhookFeedback"])
def test_a_step_too_long_for_the_exponential_is_refused_at_once(identifier):
    """The call_sequence fuzz target found an fmi2DoStep of Mvms2Dof that never returned: a huge
    finite step made the matrix exponential's squaring count infinite. Such a step is refused
    with fmi2Error and a reason; a state saved before it restores, and stepping goes on."""
    s = Slave(identifier)
    state = s.fmu.getFMUstate()
    assert call_status(s.fmu.doStep, 0.0, 1e50) == ERROR
    assert any("matrix exponential for step 1e50 s cannot be formed" in m for m in s.logbook.errors()), s.logbook.errors()
    s.fmu.setFMUstate(state)
    for j in range(10):
        s.fmu.doStep(j * 1e-3, 1e-3)
    assert all_outputs_finite(s)
    s.free()


def test_communication_points_far_into_a_run_are_held_to_the_step_not_to_the_time():
    s = Slave("Mvms2Dof", initialise=False)
    start = 1e6
    s.fmu.setupExperiment(startTime=start)
    s.fmu.enterInitializationMode()
    s.fmu.exitInitializationMode()
    h = 1e-4
    s.fmu.doStep(start, h)
    now = start + h
    for wrong in (now + 5e-4, now - 9e-4):
        assert call_status(s.fmu.doStep, wrong, h) == ERROR
        assert any("out of sequence" in m for m in s.logbook.errors())
    # A step too small to move a time of 1e6 s is refused, not taken without advancing.
    s.logbook.clear()
    assert call_status(s.fmu.doStep, now, 1e-12) == ERROR
    assert any("would not advance time" in m for m in s.logbook.errors())
    # The master's rounding of k h is still accepted.
    s.fmu.doStep(start + 1 * h, h)
    s.fmu.doStep(start + 2 * h, h)
    s.free()


@pytest.mark.parametrize("identifier,inputs,outputs", [
    ("MvmsCB", ["a0_x", "a0_z", "e_ACT_VB_L_-X-Y", "f_iut_y"], ["a_top_plate_rz", "a_top_plate_z", "d_interferometer1"]),
    ("MvmsCondensedCB", ["a0", "f_c1", "f_iut"], ["a1", "a2", "d_mplat"]),
])
def test_at_the_declared_largest_mass_ratio_modal_stepping_still_agrees_with_dense(identifier, inputs, outputs):
    """1e20 gave -1.31 where the dense form gave 1.5e-7; the declared max of mass_ratio is
    where the two forms still agree."""
    rng = np.random.default_rng(5)
    u = np.repeat(rng.standard_normal((40, len(inputs))), 50, axis=0)
    runs = []
    for stepping in (1, 2):
        s = Slave(identifier, {"mass_ratio": 1e9, "stepping": stepping})
        runs.append(s.run(u, inputs, outputs, 1e-4))
        s.free()
    scale = np.max(np.abs(runs[1]), axis=0)
    assert np.all(np.max(np.abs(runs[0] - runs[1]), axis=0) <= 1e-6 * scale), (np.max(np.abs(runs[0] - runs[1]), axis=0), scale)



@pytest.fixture(scope="module")
def reference_matrices(tmp_path_factory):
    """The reference CB plant's matrices and DOF map, as `mvms reference-plants` writes them."""
    import subprocess
    from harness import ROOT
    folder = tmp_path_factory.mktemp("reference")
    mvms = str(ROOT / "target" / "release" / "mvms")
    done = subprocess.run([mvms, "reference-plants", "--output", str(folder / "plants"), "--matrices", str(folder / "cb")],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return mvms, folder / "cb"


def export_plant(reference, output, dof_map=None, extra=()):
    import subprocess
    from harness import ROOT
    mvms, cb = reference
    command = [mvms, "export-plant", "--stiffness", str(cb / "stiffness.mtx"), "--mass", str(cb / "mass.mtx"),
               "--dof-map", str(dof_map or cb / "dof_map.toml"), "--output", str(output),
               "--template", str(ROOT / "fmu" / "MvmsCB.fmu"), *extra]
    return subprocess.run(command, capture_output=True, text=True)


@pytest.mark.parametrize("edit,mentions", [
    (lambda t: t.replace("coil = 1\nbody = 2", "coil = 1\nbody = 1"), "actuator ACT_VB_L_-X-Y: coil and body are both row 1"),
    (lambda t: t.replace("modal = [[53, 105]]", "modal = [[105, 53]]"), "modal range [105, 53] runs backwards"),
    (lambda t: t.replace("top_plate = [34,", "top_plate = [25,"), "row 25 is foot 1 (tied to the ground) and also top_plate"),
])
def test_export_plant_refuses_a_dof_map_whose_rows_play_two_parts(reference_matrices, tmp_path, edit, mentions):
    dof_map = tmp_path / "map.toml"
    dof_map.write_text(edit((reference_matrices[1] / "dof_map.toml").read_text()))
    done = export_plant(reference_matrices, tmp_path / "out", dof_map)
    assert done.returncode == 1
    assert "map.toml" in done.stderr and mentions in done.stderr, done.stderr
    assert not (tmp_path / "out").exists()


def test_export_plant_refuses_a_damping_matrix_that_feeds_energy_in(reference_matrices, tmp_path):
    damping = tmp_path / "damping.mtx"
    damping.write_text("%%MatrixMarket matrix coordinate real symmetric\n105 105 1\n53 53 -1e6\n")
    done = export_plant(reference_matrices, tmp_path / "out", extra=["--damping", str(damping)])
    assert done.returncode == 1
    assert "damping.mtx" in done.stderr and "not positive semi-definite" in done.stderr, done.stderr
    assert not (tmp_path / "out").exists()


def test_a_failed_export_leaves_the_good_fmu_that_was_there(reference_matrices, tmp_path):
    import subprocess
    output = tmp_path / "out"
    assert export_plant(reference_matrices, output).returncode == 0
    good = (output / "MvmsCB.fmu").read_bytes()
    mvms, cb = reference_matrices
    done = subprocess.run([mvms, "export-plant", "--stiffness", str(cb / "stiffness.mtx"), "--mass", str(cb / "mass.mtx"),
                           "--dof-map", str(cb / "dof_map.toml"), "--output", str(output),
                           "--template", str(FMU_DIR / "Mvms2Dof.fmu")], capture_output=True, text=True)
    assert done.returncode == 1 and "is not an MvmsCB FMU" in done.stderr, done.stderr
    assert (output / "MvmsCB.fmu").read_bytes() == good
    assert sorted(p.name for p in output.iterdir()) == ["MplatController.fmu", "MvmsCB.fmu", "VibisioController.fmu",
                                                        "geometry.json", "plant.mvmsplant"]


def test_a_controller_above_the_documented_size_is_refused_at_instantiation(tmp_path):
    import json
    n = 201
    content = json.dumps({"format": "mvms-lti-controller", "version": 1, "state_space": {
        "A": (-np.eye(n)).tolist(), "B": np.ones((n, 1)).tolist(), "C": np.ones((1, n)).tolist(), "D": [[0.0]]}})
    errors = refused_instantiation(controller_fmu(tmp_path, content))
    assert any("201 states, more than the 200" in m for m in errors), errors


def mvms_command(*arguments, cwd=None):
    import subprocess
    from harness import ROOT
    return subprocess.run([str(ROOT / "target" / "release" / "mvms"), *map(str, arguments)], capture_output=True,
                          text=True, cwd=cwd)


def test_tfestimate_of_an_all_zero_input_is_an_error_not_nan(tmp_path):
    history = tmp_path / "h.csv"
    rng = np.random.default_rng(1)
    rows = ["t,a0,a1"] + [f"{k * 0.01},0,{rng.standard_normal()}" for k in range(20000)]
    history.write_text("\n".join(rows) + "\n")
    done = mvms_command("tfestimate", history, "a0", "a1", "--fs", 100, "--segment", 1024)
    assert done.returncode != 0 and "nan" not in done.stdout.lower()
    assert "no power at 0 Hz" in done.stderr, done.stderr


def test_reference_with_too_few_cells_is_refused_by_the_option_itself(tmp_path):
    done = mvms_command("reference", "--cells", 2, "--output", tmp_path / "r")
    assert done.returncode == 2 and "--cells" in done.stderr and "3.." in done.stderr, done.stderr
    assert not (tmp_path / "r").exists()
