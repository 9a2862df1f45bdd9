"""The FMI 2.0 contract through the C interface (FMPy's FMU2Slave and ctypes): validation,
the state machine, argument checks, bad values, FMU state, and several instances at once."""

import ctypes
import pathlib
import subprocess
import sys

import numpy as np
import pytest
from fmpy import extract
from fmpy.fmi2 import fmi2FMUstate, fmi2Real, fmi2ValueReference
from fmpy.validation import validate_fmu

from harness import ERROR, FMU_DIR, Slave, call_status, fmu_path, refused
from reference import OUTPUTS, STUDY, dlsim, fmu_parameters

ALL_FMUS = sorted(FMU_DIR.glob("*.fmu"))


def test_every_fmu_is_packaged():
    assert [p.stem for p in ALL_FMUS] == sorted(p.stem for p in (FMU_DIR.parent / "modelDescription").glob("*.xml"))
    assert ALL_FMUS, "no FMU under fmu/"


@pytest.mark.parametrize("path", ALL_FMUS, ids=lambda p: p.stem)
def test_fmpy_validate_has_nothing_to_say(path):
    assert validate_fmu(str(path)) == []
    # The command-line tool too: its only line is the all-clear.
    fmpy_command = pathlib.Path(sys.executable).parent / "fmpy"
    completed = subprocess.run([str(fmpy_command), "validate", str(path)], capture_output=True, text=True)
    assert completed.returncode == 0, completed.stdout + completed.stderr
    assert completed.stdout.strip() == "No problems found." and completed.stderr == ""



def test_calls_in_the_wrong_state_are_refused_and_the_next_valid_call_works():
    s = Slave("Mvms2Dof", initialise=False)
    f = s.fmu
    refused(s, f.doStep, 0.0, 1e-3, mentions="fmi2DoStep is not allowed in state Instantiated")
    refused(s, f.getReal, [s.vr("a1")], mentions="not allowed in state Instantiated")
    refused(s, f.exitInitializationMode, mentions="fmi2ExitInitializationMode")
    refused(s, f.terminate, mentions="fmi2Terminate")
    f.setupExperiment(startTime=0.0)
    f.enterInitializationMode()
    refused(s, f.setupExperiment, None, 0.0, mentions="fmi2SetupExperiment")
    refused(s, f.enterInitializationMode, mentions="fmi2EnterInitializationMode")
    f.exitInitializationMode()
    f.doStep(0.0, 1e-3)
    refused(s, f.setReal, [s.vr("m1")], [300.0], mentions="fixed parameter")
    f.setReal([s.vr("f_sat")], [2.0])          # tunable: accepted while stepping
    f.terminate()
    refused(s, f.doStep, 1e-3, 1e-3, mentions="state Terminated")
    assert s.get(["a1"]).shape == (1,)          # getters stay allowed after terminate
    f.reset()
    f.setupExperiment(startTime=0.0)
    f.enterInitializationMode()
    f.exitInitializationMode()
    f.doStep(0.0, 1e-3)
    s.free()


def test_unknown_value_references_and_wrong_types_are_refused():
    s = Slave("Mvms2Dof")
    refused(s, s.fmu.getReal, [999], mentions="unknown value reference 999")
    refused(s, s.fmu.setReal, [s.vr("a0"), 4242], [1.0, 2.0], mentions="4242")
    # All or nothing: the valid first half of the refused call was not applied.
    assert s.get(["a0"])[0] == 0.0
    refused(s, s.fmu.getInteger, [s.vr("a1")], mentions="a1")
    refused(s, s.fmu.getBoolean, [s.vr("damping")], mentions="damping")
    refused(s, s.fmu.getString, [0])
    refused(s, s.fmu.setReal, [s.vr("a1")], [1.0], mentions="output")
    s.fmu.doStep(0.0, 1e-3)
    s.free()


def test_null_pointers_are_refused_and_zero_length_arrays_are_harmless():
    s = Slave("Mvms2Dof")
    f, c = s.fmu, s.fmu.component
    refused(s, f.fmi2GetReal, c, None, 2, None, mentions="NULL")
    refused(s, f.fmi2SetReal, c, (fmi2ValueReference * 1)(0), 1, None, mentions="NULL")
    assert call_status(f.fmi2GetReal, c, None, 0, None) == 0
    assert call_status(f.fmi2SetReal, c, None, 0, None) == 0
    refused(s, f.fmi2GetFMUstate, c, None, mentions="NULL")
    refused(s, f.fmi2SetFMUstate, c, None, mentions="NULL")
    # A NULL component cannot be logged to, but must not crash either.
    assert call_status(f.fmi2DoStep, None, 0.0, 1e-3, 1) == ERROR
    assert call_status(f.fmi2GetReal, None, None, 0, None) == ERROR
    f.doStep(0.0, 1e-3)
    s.free()


def test_non_finite_and_non_physical_values_are_refused_without_corrupting_the_instance():
    s = Slave("Mvms2Dof", initialise=False)
    f = s.fmu
    f.setupExperiment(startTime=0.0)
    f.enterInitializationMode()
    refused(s, f.setReal, [s.vr("m1")], [-1.0], mentions="minimum")
    refused(s, f.setReal, [s.vr("k2")], [float("inf")], mentions="finite")
    refused(s, f.setReal, [s.vr("c1")], [float("nan")], mentions="finite")
    refused(s, f.setInteger, [s.vr("damping")], [7], mentions="not an item")
    refused(s, f.setReal, [s.vr("m1")], [0.0], mentions="minimum")    # the declared min is 1 g
    f.exitInitializationMode()       # the instance stayed usable
    refused(s, f.setReal, [s.vr("a0")], [float("nan")], mentions="finite")
    refused(s, f.setReal, [s.vr("f_iut")], [float("-inf")], mentions="finite")
    refused(s, f.doStep, 0.0, 0.0, mentions="step size")
    refused(s, f.doStep, 0.0, -1e-3, mentions="step size")
    refused(s, f.doStep, 5.0, 1e-3, mentions="out of sequence")
    # Nothing of the refused calls leaked into the simulation: it matches the reference.
    u = np.zeros((100, 4))
    u[:, 1] = 1.0
    y = s.run(u, ["a0", "f_c1", "f_c2", "f_iut"], ["u1"], 1e-3)
    ref = dlsim(u, 1e-3)
    assert np.allclose(y[:, 0], ref[:, OUTPUTS.index("u1")], rtol=1e-10, atol=1e-18)
    s.free()


def test_a_wrong_guid_is_refused_with_a_reason(tmp_path):
    s = Slave("Mvms2Dof", initialise=False, unzip_dir=extract(fmu_path("Mvms2Dof"), unzipdir=str(tmp_path / "fmu")))
    s.free()
    from fmpy.fmi2 import FMU2Slave
    bogus = FMU2Slave(guid="{00000000-0000-0000-0000-000000000000}", unzipDirectory=s.unzip_dir,
                      modelIdentifier="Mvms2Dof", instanceName="bogus")
    with pytest.raises(Exception):
        bogus.instantiate(callbacks=s.logbook.callbacks)
    assert any("GUID" in m for m in s.logbook.errors())
    # The next valid instantiation works.
    Slave("Mvms2Dof", unzip_dir=s.unzip_dir).free()


def test_unknown_log_categories_are_refused():
    s = Slave("Mvms2Dof")
    refused(s, s.fmu.setDebugLogging, True, ["noSuchCategory"], mentions="noSuchCategory")
    s.fmu.setDebugLogging(True, ["logEvents"])
    s.fmu.reset()
    assert any("reset" in m for _, c, m in s.logbook.messages if c == "logEvents")
    s.free()


def test_percent_signs_reach_the_logger_as_text():
    """Messages are printf formats for the importer: a '%s' in a reason must come out as text
    (an unescaped one would make FMPy's C logger read an argument that is not there)."""
    s = Slave("Mvms2Dof")
    errors = refused(s, s.fmu.setDebugLogging, True, ["100%s%n"])
    assert any('"100%s%n"' in m for m in errors), errors
    s.free()


def replay_from_snapshot(s, u, inputs, outputs, split, step=1e-3):
    """Runs u[:split], takes the FMU state, runs the rest, restores, runs the rest again;
    returns both continuations."""
    s.run(u[:split], inputs, outputs, step)
    state = s.fmu.getFMUstate()
    first = s.run(u[split:], inputs, outputs, step)
    s.fmu.setFMUstate(state)
    s.time = split * step
    again = s.run(u[split:], inputs, outputs, step)
    s.fmu.freeFMUstate(state)
    return first, again


def test_fmu_state_get_set_restores_bit_for_bit():
    s = Slave("Mvms2Dof", fmu_parameters(actuators="voltage"))
    u = np.random.default_rng(1).normal(size=(2000, 4))
    first, again = replay_from_snapshot(s, u, ["a0", "e1", "e2", "f_iut"], OUTPUTS, 1000)
    assert np.array_equal(first.view(np.uint64), again.view(np.uint64))
    s.free()


def test_corrupted_truncated_and_foreign_state_blobs_are_refused():
    s = Slave("Mvms2Dof")
    s.run(np.ones((10, 1)), ["f_c1"], ["a1"], 1e-3)
    state = s.fmu.getFMUstate()
    blob = s.fmu.serializeFMUstate(state)
    corrupted = bytearray(blob)
    corrupted[len(blob) // 2] ^= 0x01
    refused(s, s.fmu.deSerializeFMUstate, bytes(corrupted), mentions="checksum")
    refused(s, s.fmu.deSerializeFMUstate, blob[:-9], mentions="truncated")
    refused(s, s.fmu.deSerializeFMUstate, b"not a state of ours at all, really", mentions="not a state")
    refused(s, s.fmu.deSerializeFMUstate, b"", mentions="too short")
    # A valid blob still restores.
    restored = s.fmu.deSerializeFMUstate(blob)
    s.fmu.setFMUstate(restored)
    s.free()


RESTORE_SCRIPT = r"""
import sys, numpy as np
sys.path.insert(0, sys.argv[1])
from harness import Slave
from reference import OUTPUTS
blob = open(sys.argv[2], "rb").read()
u = np.load(sys.argv[3])
s = Slave("Mvms2Dof", {"actuators": 2, "excitation": 2})
s.fmu.setFMUstate(s.fmu.deSerializeFMUstate(blob))
s.time = float(sys.argv[5])
np.save(sys.argv[4], s.run(u, ["a0", "e1", "e2", "f_iut"], OUTPUTS, 1e-3))
"""


def test_serialized_state_continues_bit_identically_in_a_new_process(tmp_path):
    params = {"actuators": 2, "excitation": 2}
    s = Slave("Mvms2Dof", params)
    rng = np.random.default_rng(5)
    u = rng.normal(size=(3000, 4))
    names = ["a0", "e1", "e2", "f_iut"]
    s.run(u[:1500], names, OUTPUTS, 1e-3)
    blob = s.fmu.serializeFMUstate(s.fmu.getFMUstate())
    here = s.run(u[1500:], names, OUTPUTS, 1e-3)
    s.free()
    (tmp_path / "state.bin").write_bytes(blob)
    np.save(tmp_path / "u.npy", u[1500:])
    subprocess.run([sys.executable, "-c", RESTORE_SCRIPT, str(pathlib.Path(__file__).parents[1] / "support"),
                    str(tmp_path / "state.bin"), str(tmp_path / "u.npy"), str(tmp_path / "y.npy"), repr(1500 * 1e-3)],
                   check=True)
    there = np.load(tmp_path / "y.npy")
    assert np.array_equal(here.view(np.uint64), there.view(np.uint64))


def test_two_instances_with_different_parameters_in_one_process():
    light = Slave("Mvms2Dof", {"m1": 100.0, "f_sat": 0.0}, name="light")
    heavy = Slave("Mvms2Dof", {"m1": 400.0, "f_sat": 0.0}, name="heavy")
    u = np.ones((500, 1))
    y_light = light.run(u, ["f_c1"], ["a1"], 1e-3)
    y_heavy = heavy.run(u, ["f_c1"], ["a1"], 1e-3)
    # a1 at the first instant is f / m1 (no displacement or velocity yet).
    assert y_light[0, 0] == pytest.approx(1 / 100.0, rel=1e-15)
    assert y_heavy[0, 0] == pytest.approx(1 / 400.0, rel=1e-15)
    for m1, y in [(100.0, y_light), (400.0, y_heavy)]:
        uu = np.zeros((500, 4))
        uu[:, 1] = 1.0
        ref = dlsim(uu, 1e-3, dict(STUDY, m1=m1))
        assert np.allclose(y[:, 0], ref[:, 0], rtol=1e-9, atol=1e-15)
    light.free()
    heavy.free()


@pytest.mark.parametrize("path", ALL_FMUS, ids=lambda p: p.stem)
def test_every_fmu_restores_its_state_bit_for_bit_and_refuses_non_finite_inputs(path):
    """A generic check over the catalogue, from the modelDescription alone: drive every Real
    input with random values, snapshot, continue, restore, continue again."""
    s = Slave(path.stem)
    inputs = [v.name for v in s.description.modelVariables if v.causality == "input" and v.type == "Real"]
    outputs = [v.name for v in s.description.modelVariables if v.causality == "output" and v.type == "Real"]
    u = np.random.default_rng(13).normal(size=(400, len(inputs))) * 1e-3
    first, again = replay_from_snapshot(s, u, inputs, outputs, 200)
    assert np.array_equal(first.view(np.uint64), again.view(np.uint64))
    assert np.all(np.isfinite(first))
    for name in inputs:
        refused(s, s.fmu.setReal, [s.vr(name)], [float("nan")], mentions=name)
    s.fmu.doStep(s.time, 1e-3)
    s.free()


def test_a_state_restores_into_an_instance_with_other_parameters():
    """fmi2SetFMUstate brings its parameters along: an instance built with another mass takes
    the snapshot's model and continues exactly as the original does."""
    u = np.random.default_rng(3).normal(size=(600, 4))
    names = ["a0", "f_c1", "f_c2", "f_iut"]
    original = Slave("Mvms2Dof", {"f_sat": 0.0})
    original.run(u[:300], names, OUTPUTS, 1e-3)
    blob = original.fmu.serializeFMUstate(original.fmu.getFMUstate())
    expected = original.run(u[300:], names, OUTPUTS, 1e-3)
    original.free()
    other = Slave("Mvms2Dof", {"m1": 400.0, "f_sat": 0.0})
    other.fmu.setFMUstate(other.fmu.deSerializeFMUstate(blob))
    assert other.get(["m1"])[0] == STUDY["m1"]
    other.time = 0.3
    continued = other.run(u[300:], names, OUTPUTS, 1e-3)
    other.free()
    assert np.array_equal(expected.view(np.uint64), continued.view(np.uint64))
