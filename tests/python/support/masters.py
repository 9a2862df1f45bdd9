"""Two co-simulation masters for the SSP system structures of ssp/:

- libcosim (the Open Simulation Platform's engine, through libcosimpy), which loads the
  packaged fmu/<name>.ssp itself and does the stepping and the connections;
- a small fixed-step master on FMPy's FMU2Slave that reads the same .ssd and uses libcosim's
  update order (Jacobi: every FMU steps from the same instant with the inputs of the previous
  communication point, then all connections are transferred).
"""

import ctypes
import pathlib
import time
import xml.etree.ElementTree as ET

import numpy as np

from harness import FMU_DIR, ROOT, Slave

SSD = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
       "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues"}
NANOSECONDS = 1_000_000_000


class SystemStructure:
    """Components, parameter values and connections of one .ssd file."""

    def __init__(self, name):
        self.name = name
        self.path = ROOT / "ssp" / f"{name}.ssd"
        root = ET.parse(self.path).getroot()
        self.components = {}
        for c in root.iterfind(".//ssd:Component", SSD):
            identifier = pathlib.Path(c.get("source")).stem
            parameters = {}
            for p in c.iterfind(".//ssv:Parameter", SSD):
                (value,) = list(p)
                kind = value.tag.split("}")[1]
                text = value.get("value")
                parameters[p.get("name")] = (float(text) if kind == "Real" else text == "true" if kind == "Boolean"
                                             else int(text))
            self.components[c.get("name")] = (identifier, parameters)
        self.connections = [(c.get("startElement"), c.get("startConnector"), c.get("endElement"), c.get("endConnector"))
                            for c in root.iterfind(".//ssd:Connection", SSD)]

    def ssp(self):
        return str(FMU_DIR / f"{self.name}.ssp")


class FmpyMaster:
    """Fixed-step Jacobi master on FMU2Slave."""

    def __init__(self, structure, overrides=None, without=()):
        overrides = overrides or {}
        self.connections = [c for c in structure.connections if (c[0], c[1], c[2], c[3]) not in without]
        self.slaves = {}
        for name, (identifier, parameters) in structure.components.items():
            values = dict(parameters)
            values.update(overrides.get(name, {}))
            # A component is one of the project's FMUs by identifier, or any FMU by path.
            path = None
            if str(identifier).endswith(".fmu"):
                path, identifier = identifier, pathlib.Path(identifier).stem
            slave = Slave(identifier, initialise=False, name=name, path=path)
            slave.fmu.setupExperiment(startTime=0.0)
            slave.fmu.enterInitializationMode()
            slave.set(values)
            self.slaves[name] = slave
        # Per component: the input variables it receives and the outputs others need.
        self.inputs = {n: [] for n in self.slaves}
        self.outputs = {n: [] for n in self.slaves}
        for source, output, target, input_name in self.connections:
            if output not in self.outputs[source]:
                self.outputs[source].append(output)
            self.inputs[target].append(input_name)
        self.buffers = {}
        for n, s in self.slaves.items():
            nin, nout = len(self.inputs[n]), len(self.outputs[n])
            self.buffers[n] = (
                (ctypes.c_uint * nin)(*[s.vr(v) for v in self.inputs[n]]), (ctypes.c_double * nin)(),
                (ctypes.c_uint * nout)(*[s.vr(v) for v in self.outputs[n]]), (ctypes.c_double * nout)(),
            )
        self.routes = [(source, self.outputs[source].index(output), target, self.inputs[target].index(input_name))
                       for source, output, target, input_name in self.connections]
        # Initialisation: propagate the initial outputs along every chain of the structure.
        for _ in range(len(self.slaves)):
            self.transfer()
        for s in self.slaves.values():
            s.fmu.exitInitializationMode()
        self.time = 0.0

    def transfer(self):
        """Reads every connected output, then sets every connected input. The calls go to the
        ctypes functions FMPy loaded (FMU2Slave.dll), without FMPy's Python wrapper, whose
        cost would dominate the loop; every status is checked."""
        status = 0
        for n, s in self.slaves.items():
            _, _, vr_out, out = self.buffers[n]
            if len(out):
                status |= s.fmu.dll.fmi2GetReal(s.fmu.component, vr_out, len(out), out)
        for source, k, target, j in self.routes:
            self.buffers[target][1][j] = self.buffers[source][3][k]
        for n, s in self.slaves.items():
            vr_in, values, _, _ = self.buffers[n]
            if len(values):
                status |= s.fmu.dll.fmi2SetReal(s.fmu.component, vr_in, len(values), values)
        if status:
            raise RuntimeError(f"an FMU refused a get or set (status bits {status})")

    def run(self, step, stop, record):
        """Steps to `stop`; returns the time and each recorded (component, variable), sampled
        at every communication point from 0 to stop."""
        n = int(round(stop / step))
        probes = [(self.slaves[c], (ctypes.c_uint * 1)(self.slaves[c].vr(v)), (ctypes.c_double * 1)()) for c, v in record]
        history = np.empty((n + 1, len(record)))
        calls = [(s.fmu.dll.fmi2DoStep, s.fmu.component) for s in self.slaves.values()]

        def sample(k):
            for j, (s, vr, out) in enumerate(probes):
                if s.fmu.dll.fmi2GetReal(s.fmu.component, vr, 1, out):
                    raise RuntimeError("fmi2GetReal refused")
                history[k, j] = out[0]

        # As libcosim does: outputs are read right after each step, before any input changes;
        # the new inputs then hold over the next step.
        sample(0)
        self.transfer()
        t = self.time
        begin = time.perf_counter()
        for k in range(1, n + 1):
            for do_step, component in calls:
                if do_step(component, t, step, 1):
                    raise RuntimeError(f"fmi2DoStep refused at t = {t}")
            t += step
            sample(k)
            self.transfer()
        self.wall_time = time.perf_counter() - begin
        self.time = t
        return np.arange(n + 1) * step, {key: history[:, j] for j, key in enumerate(record)}

    def run_gauss_seidel(self, step, stop, record, order):
        """Gauss-Seidel over the components in `order`: each steps, then its connected outputs
        are read and passed on at once, so the components after it step with them."""
        n = int(round(stop / step))
        history = np.empty((n + 1, len(record)))

        def read(name):
            s = self.slaves[name]
            _, _, vr_out, out = self.buffers[name]
            if len(out) and s.fmu.dll.fmi2GetReal(s.fmu.component, vr_out, len(out), out):
                raise RuntimeError("fmi2GetReal refused")

        def sample(k):
            for j, (c, v) in enumerate(record):
                history[k, j] = self.slaves[c].get([v])[0]

        def write(name):
            s = self.slaves[name]
            vr_in, values, _, _ = self.buffers[name]
            if len(values) and s.fmu.dll.fmi2SetReal(s.fmu.component, vr_in, len(values), values):
                raise RuntimeError("fmi2SetReal refused")

        sample(0)
        self.transfer()
        for k in range(1, n + 1):
            t = (k - 1) * round(step * NANOSECONDS) / NANOSECONDS
            for name in order:
                s = self.slaves[name]
                if s.fmu.dll.fmi2DoStep(s.fmu.component, ctypes.c_double(t), ctypes.c_double(step), 1):
                    raise RuntimeError(f"fmi2DoStep refused at t = {t}")
                read(name)
                targets = []
                for source, kk, target, jj in self.routes:
                    if source == name:
                        self.buffers[target][1][jj] = self.buffers[source][3][kk]
                        if target not in targets:
                            targets.append(target)
                for target in targets:
                    write(target)
            sample(k)
        return np.arange(n + 1) * step, {key: history[:, j] for j, key in enumerate(record)}

    def free(self):
        for s in self.slaves.values():
            s.free()


def run_libcosim(structure, step, stop, record, overrides=None):
    """libcosim loads the packaged .ssp, applies its parameter set, then the overrides as
    initial values, and steps with its fixed-step algorithm."""
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.ERROR)
    execution = CosimExecution.from_ssp_file(structure.ssp(), step_size=int(round(step * NANOSECONDS)))
    index = {info.name.decode(): info.index for info in execution.slave_infos()}
    references = {name: {v.name.decode(): (v.reference, v.type) for v in execution.slave_variables(i)}
                  for name, i in index.items()}
    for component, values in (overrides or {}).items():
        for variable, value in values.items():
            reference, kind = references[component][variable]
            if kind == CosimVariableType.REAL.value:
                execution.real_initial_value(index[component], reference, float(value))
            else:
                execution.integer_initial_value(index[component], reference, int(value))
    n = int(round(stop / step))
    observer = CosimObserver.create_time_series(buffer_size=n + 2)
    execution.add_observer(observer)
    for component, variable in record:
        observer.start_time_series(index[component], references[component][variable][0], CosimVariableType.REAL)
    begin = time.perf_counter()
    execution.simulate_until(int(round(stop * NANOSECONDS)))
    wall_time = time.perf_counter() - begin
    history = {}
    times = None
    for component, variable in record:
        samples = observer.time_series_real_samples(index[component], references[component][variable][0],
                                                    from_step=0, sample_count=n + 1)
        times = np.array(samples[0], dtype=float) / NANOSECONDS
        history[(component, variable)] = np.array(samples[2], dtype=float)
    return times, history, wall_time
