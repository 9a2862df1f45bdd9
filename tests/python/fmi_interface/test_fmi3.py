"""The FMI 3.0 twins under fmu/fmi3/: valid for FMPy, the FMI 2.0 twin's variables under the
same names, the same bits when driven the same way (by hand through the C interface and by
FMPy's FMI 3.0 master), and the FMI 2.0 side's refusals, worded in FMI 3.0's names."""
import ctypes
import pathlib
import subprocess
import sys

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.fmi3 import fmi3Boolean, fmi3Float64, fmi3Instance, fmi3ValueReference
from fmpy.validation import validate_fmu

from harness import ERROR, FMI3_FMU_DIR, FMU_DIR, ROOT, Slave, Slave3, call_status, refused

FMI3_FMUS = sorted(FMI3_FMU_DIR.glob("*.fmu"))


def identifiers():
    return [p.stem for p in FMI3_FMUS]


def test_every_fmu_has_an_fmi3_twin_whose_description_is_the_committed_one():
    assert identifiers() == sorted(p.stem for p in FMU_DIR.glob("*.fmu"))
    assert identifiers(), "no FMU under fmu/fmi3/"
    committed = ROOT / "modelDescription" / "fmi3"
    assert identifiers() == sorted(p.stem for p in committed.glob("*.xml"))
    import zipfile

    for path in FMI3_FMUS:
        with zipfile.ZipFile(path) as archive:
            assert archive.read("modelDescription.xml") == (committed / f"{path.stem}.xml").read_bytes()
            assert f"binaries/x86_64-linux/{path.stem}.so" in archive.namelist()


@pytest.mark.parametrize("path", FMI3_FMUS, ids=lambda p: p.stem)
def test_fmpy_validates_every_fmi3_fmu(path):
    assert validate_fmu(str(path)) == []
    fmpy_command = pathlib.Path(sys.executable).parent / "fmpy"
    completed = subprocess.run([str(fmpy_command), "validate", str(path)], capture_output=True, text=True)
    assert completed.returncode == 0, completed.stdout + completed.stderr
    assert completed.stdout.strip() == "No problems found."


FMI3_TYPE = {"Real": "Float64", "Boolean": "Boolean"}


@pytest.mark.parametrize("identifier", identifiers())
def test_every_variable_of_the_fmi2_twin_is_there_under_its_name(identifier):
    two = read_model_description(str(FMU_DIR / f"{identifier}.fmu"))
    three = read_model_description(str(FMI3_FMU_DIR / f"{identifier}.fmu"))
    assert three.fmiVersion == "3.0"
    assert three.instantiationToken == two.guid
    # FMI 3.0 wants its independent variable declared: the time, after the twin's variables.
    *variables, time = three.modelVariables
    assert (time.name, time.causality, time.valueReference) == ("time", "independent", len(two.modelVariables))
    assert [v.name for v in variables] == [v.name for v in two.modelVariables]
    enumerations = {t.name: t for t in three.typeDefinitions if t.type == "Enumeration"}
    for v2, v3 in zip(two.modelVariables, variables):
        assert (v3.valueReference, v3.causality, v3.variability) == (v2.valueReference, v2.causality, v2.variability)
        assert v3.start == v2.start, v3.name
        if v2.type == "Integer" and v3.type == "Enumeration":
            # FMI 2.0 spells the items in the description (libcosim skips Enumerations); FMI
            # 3.0 declares them, and every item is in the FMI 2.0 text with its number.
            items = enumerations[v3.declaredType.name].items
            assert items
            for item in items:
                assert f"{item.value} = {item.name}" in v2.description, (v2.name, item.name)
        elif v2.type == "Integer":
            assert v3.type == "Int32", v3.name
        else:
            assert v3.type == FMI3_TYPE[v2.type], v3.name
    # The same dependency analysis: FMI 2.0's indices are value reference + 1.
    outputs2 = {o.variable.name: sorted(d.name for d in o.dependencies) for o in two.outputs}
    outputs3 = {o.variable.name: sorted(d.name for d in o.dependencies) for o in three.outputs}
    assert outputs3 == outputs2


def real_ports(description, causality):
    return [v.name for v in description.modelVariables if v.causality == causality and v.type in ("Real", "Float64")]


# A non-default choice for every model that has enumerations, set in both twins, so that the
# FMI 3.0 Enumeration reaches the model as the FMI 2.0 Integer does.
CHOICES = {"Mvms2Dof": {"actuators": 2, "damping": 2}, "MvmsCB": {"actuators": 2}}


@pytest.mark.parametrize("identifier", identifiers())
def test_every_fmu_steps_with_the_bits_of_its_fmi2_twin(identifier):
    choices = CHOICES.get(identifier, {})
    two = Slave(identifier, parameters=choices)
    three = Slave3(identifier, parameters=choices)
    inputs, outputs = real_ports(two.description, "input"), real_ports(two.description, "output")
    u = np.random.default_rng(30).normal(size=(300, len(inputs))) * 1e-3
    y2 = two.run(u, inputs, outputs, 1e-4)
    y3 = three.run(u, inputs, outputs, 1e-4)
    assert np.all(np.isfinite(y2))
    assert np.array_equal(y2.view(np.uint64), y3.view(np.uint64))
    two.free()
    three.free()


@pytest.mark.parametrize("identifier", identifiers())
def test_fmpys_fmi3_master_gives_the_fmi2_twins_history(identifier):
    description = read_model_description(str(FMU_DIR / f"{identifier}.fmu"))
    inputs, outputs = real_ports(description, "input"), real_ports(description, "output")
    time = np.arange(0, 201) * 1e-4
    rng = np.random.default_rng(7)
    signals = np.zeros(len(time), dtype=[("time", np.float64)] + [(name, np.float64) for name in inputs])
    signals["time"] = time
    for name in inputs:
        signals[name] = rng.normal(size=len(time)) * 1e-3
    histories = []
    for folder in (FMU_DIR, FMI3_FMU_DIR):
        result = simulate_fmu(
            str(folder / f"{identifier}.fmu"),
            fmi_type="CoSimulation",
            stop_time=0.02,
            step_size=1e-4,
            output_interval=1e-4,
            input=signals if inputs else None,
            output=outputs,
        )
        histories.append(np.column_stack([result[name] for name in ["time"] + outputs]))
    assert histories[0].shape == (201, len(outputs) + 1)
    assert np.array_equal(histories[0].view(np.uint64), histories[1].view(np.uint64))



def test_calls_in_the_wrong_state_are_refused_in_fmi3_words():
    s = Slave3("Mvms2Dof", initialise=False)
    f = s.fmu
    refused(s, f.doStep, 0.0, 1e-3, mentions="fmi3DoStep is not allowed in state Instantiated")
    refused(s, f.getFloat64, [s.vr("a1")], mentions="fmi3GetFloat64 is not allowed in state Instantiated")
    refused(s, f.exitInitializationMode, mentions="fmi3ExitInitializationMode")
    refused(s, f.terminate, mentions="fmi3Terminate")
    refused(s, f.enterInitializationMode, None, 1.0, 0.5, mentions="stop time 0.5 is before the start time 1")
    f.enterInitializationMode(startTime=0.0)
    refused(s, f.enterInitializationMode, mentions="fmi3EnterInitializationMode")
    f.exitInitializationMode()
    f.doStep(0.0, 1e-3)
    refused(s, f.setFloat64, [s.vr("m1")], [300.0], mentions="fixed parameter; it can only be set before fmi3ExitInitializationMode")
    f.setFloat64([s.vr("f_sat")], [2.0])
    refused(s, f.enterEventMode, mentions="no events")
    refused(s, f.enterStepMode, mentions="hasEventMode=false")
    refused(s, f.enterConfigurationMode, mentions="structural parameters")
    f.terminate()
    refused(s, f.doStep, 1e-3, 1e-3, mentions="state Terminated")
    assert s.get(["a1"]).shape == (1,)
    f.reset()
    f.enterInitializationMode(startTime=0.0)
    f.exitInitializationMode()
    f.doStep(0.0, 1e-3)
    s.free()


def test_each_type_reads_and_writes_its_own_variables_only():
    s = Slave3("Mvms2Dof")
    f = s.fmu
    refused(s, f.getFloat64, [999], mentions="unknown value reference 999")
    refused(s, f.setFloat64, [s.vr("a0"), 4242], [1.0, 2.0], mentions="4242")
    assert s.get(["a0"])[0] == 0.0
    refused(s, f.getInt32, [s.vr("damping")], mentions="damping")
    refused(s, f.getFloat64, [s.vr("damping")], mentions="damping")
    refused(s, f.getInt64, [s.vr("a1")], mentions="a1")
    refused(s, f.getFloat32, [s.vr("a1")], mentions="a1")
    refused(s, f.getString, [0])
    refused(s, f.getBinary, [0])
    refused(s, f.setFloat64, [s.vr("a1")], [1.0], mentions="output")
    # An Enumeration through Int64: its items only.
    assert f.getInt64([s.vr("damping")]) == [1]
    refused(s, f.setInt64, [s.vr("damping")], [7], mentions="damping")
    s.free()
    s = Slave3("Mvms2Dof", initialise=False)
    s.fmu.enterInitializationMode(startTime=0.0)
    s.fmu.setInt64([s.vr("damping")], [3])
    assert s.fmu.getInt64([s.vr("damping")]) == [3]
    s.fmu.exitInitializationMode()
    s.free()


def test_arrays_null_pointers_and_foreign_instances_are_refused():
    s = Slave3("Mvms2Dof")
    f, c = s.fmu, s.fmu.component
    one = (fmi3ValueReference * 1)(s.vr("a1"))
    two_values = (fmi3Float64 * 2)()
    refused(s, f.fmi3GetFloat64, c, one, 1, two_values, 2, mentions="every variable of this FMU is a scalar")
    refused(s, f.fmi3GetFloat64, c, None, 2, None, 2, mentions="NULL")
    refused(s, f.fmi3SetFloat64, c, one, 1, None, 1, mentions="NULL")
    assert call_status(f.fmi3GetFloat64, c, None, 0, None, 0) == 0
    flags = [fmi3Boolean() for _ in range(3)]
    refused(s, f.fmi3DoStep, c, 0.0, 1e-3, True, None, *[ctypes.byref(x) for x in flags[:2]], None, mentions="NULL")
    assert call_status(f.fmi3DoStep, fmi3Instance(), 0.0, 1e-3, True, None, None, None, None) == ERROR
    refused(s, f.fmi3SetDebugLogging, c, True, 1, (ctypes.c_char_p * 1)(b"logEverything"), mentions="logEverything")
    f.doStep(0.0, 1e-3)
    s.free()


def test_a_step_reports_no_event_no_early_return_and_its_end():
    s = Slave3("Mvms2Dof")
    time = s.vr("time")
    assert s.fmu.getFloat64([time, s.vr("a1")])[0] == 0.0
    event, terminate, early, last = s.fmu.doStep(0.0, 1e-3)
    assert (event, terminate, early, last) == (False, False, False, 1e-3)
    assert s.fmu.getFloat64([s.vr("a1"), time])[1] == 1e-3
    refused(s, s.fmu.setFloat64, [time], [0.0], mentions="independent variable")
    refused(s, s.fmu.setFloat64, [s.vr("a0")], [float("nan")], mentions="a0")
    s.free()


def test_a_wrong_token_and_other_interface_types_give_no_instance(tmp_path):
    from fmpy.fmi3 import FMU3Model, FMU3Slave
    from fmpy import extract

    path = FMI3_FMU_DIR / "Mvms2Dof.fmu"
    folder = extract(str(path), unzipdir=str(tmp_path / "unzipped"))
    messages = []
    slave = FMU3Slave(guid="{not-ours}", unzipDirectory=folder, modelIdentifier="Mvms2Dof", instanceName="x")
    with pytest.raises(Exception):
        slave.instantiate(logMessage=lambda env, status, category, message: messages.append(message.decode()))
    assert any("instantiation token {not-ours}" in m for m in messages), messages
    token = read_model_description(str(path)).instantiationToken
    model = FMU3Model(guid=token, unzipDirectory=folder, modelIdentifier="Mvms2Dof", instanceName="x")
    with pytest.raises(Exception):
        model.instantiate(logMessage=lambda env, status, category, message: messages.append(message.decode()))
    assert any("Model Exchange is not supported" in m for m in messages), messages


def test_states_restore_bit_for_bit_and_serialise_across_the_standards():
    inputs = ["a0", "f_c1", "f_c2"]
    outputs = ["a1", "a2", "u1", "u2", "i1"]
    u = np.random.default_rng(11).normal(size=(400, 3)) * 1e-3
    s = Slave3("Mvms2Dof")
    s.run(u[:200], inputs, outputs, 1e-4)
    state = s.fmu.getFMUState()
    blob = s.fmu.serializeFMUState(state)
    first = s.run(u[200:], inputs, outputs, 1e-4)
    s.fmu.setFMUState(state)
    s.time = 200 * 1e-4
    again = s.run(u[200:], inputs, outputs, 1e-4)
    assert np.array_equal(first.view(np.uint64), again.view(np.uint64))
    # The bytes are the FMI 2.0 side's: the FMI 2.0 twin continues from them with the same bits.
    two = Slave("Mvms2Dof")
    restored = two.fmu.deSerializeFMUstate(blob)
    two.fmu.setFMUstate(restored)
    two.time = 200 * 1e-4
    other = two.run(u[200:], inputs, outputs, 1e-4)
    assert np.array_equal(first.view(np.uint64), other.view(np.uint64))
    # A damaged blob is refused and the instance goes on.
    damaged = bytearray(blob)
    damaged[len(damaged) // 2] ^= 0xFF
    refused(s, s.fmu.deserializeFMUState, bytes(damaged))
    s.fmu.freeFMUState(state)
    s.fmu.doStep(s.time, 1e-4)
    two.free()
    s.free()


def test_mvms_describe_prints_either_standards_description():
    mvms = ROOT / "target" / "release" / "mvms"
    for flags, committed in ([[], ROOT / "modelDescription" / "Mvms2Dof.xml"],
                             [["--fmi", "3"], ROOT / "modelDescription" / "fmi3" / "Mvms2Dof.xml"]):
        done = subprocess.run([str(mvms), "describe", *flags, "Mvms2Dof"], capture_output=True, text=True)
        assert done.returncode == 0, done.stderr
        assert done.stdout == committed.read_text()
    refused = subprocess.run([str(mvms), "describe", "--fmi", "4", "Mvms2Dof"], capture_output=True, text=True)
    assert refused.returncode != 0 and "--fmi" in refused.stderr and refused.stdout == ""
