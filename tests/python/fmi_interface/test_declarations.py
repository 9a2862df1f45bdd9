"""What modelDescription.xml declares is what the FMU does, through the C interface:

- every output's declared dependencies (ModelStructure) are exactly the inputs that move it at
  the same instant, over every combination of the configuration parameters (a declared pair
  that never moves makes Simulink report an algebraic loop that is not there; a missing pair
  hides one);
- every declared min and max of a parameter is accepted, and a value just outside is refused.
"""

import itertools

import numpy as np
import pytest
from fmpy import read_model_description

from harness import FMU_DIR, Slave, call_status

ALL_FMUS = sorted(FMU_DIR.glob("*.fmu"))
ERROR = 3
# Values set on each input in turn: a small one, and large ones of both signs that drive every
# saturation into its limit (so that a `saturated` flag shows its dependency too).
PROBES = (1.0, 1e3, -1e3)


def configuration_parameters(description):
    """The parameters that choose a model's configuration: Booleans, and Integers with a
    declared range of at most 8 values (the former enumerations; seeds have no max)."""
    chosen = []
    for v in description.modelVariables:
        if v.causality != "parameter":
            continue
        if v.type == "Boolean":
            chosen.append((v, [False, True]))
        elif v.type == "Integer" and v.min is not None and v.max is not None:
            low, high = int(v.min), int(v.max)
            if high - low < 8:
                chosen.append((v, list(range(low, high + 1))))
    return chosen


def read_outputs(slave, outputs):
    values = []
    for v in outputs:
        if v.type == "Real":
            values.append(slave.fmu.getReal([v.valueReference])[0])
        elif v.type == "Boolean":
            values.append(float(slave.fmu.getBoolean([v.valueReference])[0]))
        else:
            values.append(float(slave.fmu.getInteger([v.valueReference])[0]))
    return np.array(values)


def observed_dependencies(path):
    """{output name: set of input names} that change the output at the same instant, in any
    configuration the FMU accepts; also the number of configurations it accepted."""
    description = read_model_description(str(path))
    inputs = [v for v in description.modelVariables if v.causality == "input"]
    outputs = [v for v in description.modelVariables if v.causality == "output"]
    found = {v.name: set() for v in outputs}
    chosen = configuration_parameters(description)
    accepted = 0
    identifier = path.stem
    for combination in itertools.product(*[values for _, values in chosen]):
        slave = Slave(identifier, initialise=False)
        f = slave.fmu
        f.setupExperiment(startTime=0.0)
        f.enterInitializationMode()
        slave.set({v.name: value for (v, _), value in zip(chosen, combination)})
        if call_status(f.exitInitializationMode) != 0:
            slave.free()
            continue
        accepted += 1
        baseline = read_outputs(slave, outputs)
        for v in inputs:
            if v.type != "Real":
                continue
            for probe in PROBES:
                f.setReal([v.valueReference], [probe])
                moved = read_outputs(slave, outputs) != baseline
                for output, is_moved in zip(outputs, moved):
                    if is_moved:
                        found[output.name].add(v.name)
            f.setReal([v.valueReference], [float(v.start or 0.0)])
        slave.free()
    return found, accepted


def declared_dependencies(path):
    description = read_model_description(str(path))
    return {u.variable.name: {d.name for d in (u.dependencies or [])} for u in description.outputs}


@pytest.mark.parametrize("path", ALL_FMUS, ids=lambda p: p.stem)
def test_declared_direct_dependencies_are_exactly_the_observed_ones(path):
    observed, accepted = observed_dependencies(path)
    assert accepted > 0
    declared = declared_dependencies(path)
    assert set(declared) == set(observed)
    missing = {o: sorted(observed[o] - declared[o]) for o in observed if observed[o] - declared[o]}
    spurious = {o: sorted(declared[o] - observed[o]) for o in observed if declared[o] - observed[o]}
    assert not missing, f"outputs that move with undeclared inputs: {missing}"
    assert not spurious, f"declared dependencies that never move the output: {spurious}"


def beyond(value, direction):
    """The next value past a bound, far enough to be outside in any rounding."""
    step = max(abs(value) * 1e-9, 1e-300)
    return value + direction * step


@pytest.mark.parametrize("path", ALL_FMUS, ids=lambda p: p.stem)
def test_declared_parameter_bounds_are_what_the_fmu_accepts(path):
    description = read_model_description(str(path))
    checked = 0
    for v in description.modelVariables:
        if v.causality != "parameter" or v.type not in ("Real", "Integer"):
            continue
        for bound, direction in ((v.min, -1), (v.max, +1)):
            if bound is None:
                continue
            bound = float(bound)
            # The bound itself: accepted when set and when the model is built from it. (For
            # the choices among items, an Integer, whether each item builds depends on the
            # others: the dependency test above runs every combination.)
            if v.type == "Real":
                slave = Slave(path.stem, initialise=False)
                slave.fmu.setupExperiment(startTime=0.0)
                slave.fmu.enterInitializationMode()
                slave.set({v.name: bound})
                status = call_status(slave.fmu.exitInitializationMode)
                assert status == 0, f"{v.name} = {bound} (its declared {'min' if direction < 0 else 'max'}) is refused: {slave.logbook.errors()}"
                slave.free()
            # Just outside: refused when set, with the reason logged.
            slave = Slave(path.stem, initialise=False)
            outside = beyond(bound, direction) if v.type == "Real" else bound + direction
            if v.type == "Real":
                status = call_status(slave.fmu.setReal, [v.valueReference], [outside])
            else:
                status = call_status(slave.fmu.setInteger, [v.valueReference], [int(outside)])
            assert status == ERROR, f"{v.name} = {outside} (outside its declared range) is accepted"
            assert any(v.name in m for m in slave.logbook.errors())
            slave.free()
            checked += 1
    parameters = [v for v in description.modelVariables if v.causality == "parameter"]
    assert checked > 0 or not any(v.min is not None or v.max is not None for v in parameters)
