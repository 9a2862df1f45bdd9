"""What a libcosim (OSP) user meets first: the shipped .ssp files load with their own step size,
and every parameter of every FMU can be set from libcosim, including the choices among items
(damping, excitation, actuators, stepping), which an FMI Enumeration would hide from it."""

import subprocess
import sys
import textwrap

import numpy as np
import pytest
from fmpy import read_model_description

from harness import FMU_DIR, Slave
from masters import NANOSECONDS, FmpyMaster, SystemStructure

ALL_FMUS = sorted(FMU_DIR.glob("*.fmu"))


@pytest.mark.libcosim
@pytest.mark.parametrize("name,step", [("ActuatorMode", 1e-3), ("SensorMode", 1e-4)])
def test_libcosim_runs_the_shipped_ssp_with_its_own_step_size(name, step):
    """`CosimExecution.from_ssp_file(path)` with no step size: libcosim takes the structure's
    annotation. It runs in a child process, since a libcosim without a step size crashes the
    process; the histories must be those of the FMPy master at the annotated step."""
    stop = 0.2
    n = int(round(stop / step))
    script = textwrap.dedent(f"""
        import numpy as np
        from libcosimpy.CosimEnums import CosimVariableType
        from libcosimpy.CosimExecution import CosimExecution
        from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
        from libcosimpy.CosimObserver import CosimObserver
        log_output_level(CosimLogLevel.ERROR)
        execution = CosimExecution.from_ssp_file({str(FMU_DIR / (name + ".ssp"))!r})
        index = {{info.name.decode(): info.index for info in execution.slave_infos()}}
        plant = index["plant"]
        reference = {{v.name.decode(): v.reference for v in execution.slave_variables(plant)}}["u2"]
        observer = CosimObserver.create_time_series(buffer_size={n + 2})
        execution.add_observer(observer)
        observer.start_time_series(plant, reference, CosimVariableType.REAL)
        assert execution.simulate_until({int(round(stop * NANOSECONDS))})
        samples = observer.time_series_real_samples(plant, reference, from_step=0, sample_count={n + 1})
        for t, value in zip(samples[0], samples[2]):
            print(int(t), float(value).hex())
    """)
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    rows = [line.split() for line in done.stdout.splitlines()]
    times = np.array([int(t) for t, _ in rows])
    libcosim = np.array([float.fromhex(value) for _, value in rows])
    # libcosim's observer hands back the points from t = 0 (this version leaves out the last).
    assert len(times) >= n, f"{len(times)} communication points"
    assert np.array_equal(np.diff(times), np.full(len(times) - 1, round(step * NANOSECONDS))), "libcosim did not step at the annotated step size"
    master = FmpyMaster(SystemStructure(name))
    _, fmpy = master.run(step, stop, [("plant", "u2")])
    master.free()
    assert np.any(libcosim != 0.0)
    assert np.array_equal(libcosim, fmpy[("plant", "u2")][: len(libcosim)])


def libcosim_parameters(path):
    """The parameter names libcosim sees in an FMU, read in a child process."""
    script = textwrap.dedent(f"""
        from libcosimpy.CosimExecution import CosimExecution
        from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
        from libcosimpy.CosimSlave import CosimLocalSlave
        log_output_level(CosimLogLevel.ERROR)
        execution = CosimExecution.from_step_size(step_size=100_000)
        index = execution.add_local_slave(CosimLocalSlave(fmu_path={str(path)!r}, instance_name="x"))
        for v in execution.slave_variables(index):
            print(v.name.decode())
    """)
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    return set(done.stdout.split())


@pytest.mark.libcosim
@pytest.mark.parametrize("path", ALL_FMUS, ids=lambda p: p.stem)
def test_libcosim_sees_every_parameter(path):
    description = read_model_description(str(path))
    declared = {v.name for v in description.modelVariables}
    missing = sorted(declared - libcosim_parameters(path))
    assert not missing, f"variables libcosim cannot see: {missing}"


@pytest.mark.libcosim
def test_voltage_actuators_set_through_libcosim_give_what_fmpy_gives():
    """Mvms2Dof with `actuators` = 2 (voltage) set as an initial value in libcosim and 1 V on
    the VIBISIO coil: the same history as FMPy with the same settings, bit for bit."""
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    step, stop = 1e-4, 0.5
    n = int(round(stop / step))
    log_output_level(CosimLogLevel.ERROR)
    execution = CosimExecution.from_step_size(step_size=int(round(step * NANOSECONDS)))
    plant = execution.add_local_slave(CosimLocalSlave(fmu_path=str(FMU_DIR / "Mvms2Dof.fmu"), instance_name="plant"))
    refs = {v.name.decode(): v.reference for v in execution.slave_variables(plant)}
    assert execution.integer_initial_value(plant, refs["actuators"], 2)
    assert execution.real_initial_value(plant, refs["e1"], 1.0)
    observer = CosimObserver.create_time_series(buffer_size=n + 2)
    execution.add_observer(observer)
    for name in ("u1", "i1"):
        observer.start_time_series(plant, refs[name], CosimVariableType.REAL)
    assert execution.simulate_until(int(round(stop * NANOSECONDS)))
    libcosim = {name: np.array(observer.time_series_real_samples(plant, refs[name], from_step=0, sample_count=n + 1)[2])
                for name in ("u1", "i1")}

    slave = Slave("Mvms2Dof", {"actuators": 2})
    history = {"u1": [], "i1": []}
    slave.set({"e1": 1.0})
    for k in range(n + 1):
        if k:
            slave.fmu.doStep((k - 1) * step, step)
        for name in history:
            history[name].append(slave.get([name])[0])
    slave.free()
    # In voltage mode the coil carries current: 1 V over R = 6 Ohm, less the back-EMF.
    assert 0.1 < np.max(libcosim["i1"]) < 1.0 / 6.0 + 1e-9
    for name in history:
        recorded = len(libcosim[name])
        assert recorded >= n, recorded
        assert np.array_equal(libcosim[name], np.array(history[name])[:recorded]), name
