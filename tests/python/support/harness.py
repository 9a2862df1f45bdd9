"""Drives the project's FMUs through FMPy's FMU2Slave (the C interface), for the tests.

The stepping loop follows scipy.signal.dlsim's convention so that results compare one to one:
at step k the inputs u[k] are set, the outputs y[k] = C x[k] + D u[k] are read, then the FMU
advances x[k] -> x[k+1] over the step with u[k] held.
"""

import ctypes
import os
import pathlib
import shutil
import tempfile

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2Real,
    fmi2ValueReference,
)

ROOT = pathlib.Path(__file__).resolve().parents[3]
FMU_DIR = ROOT / "fmu"


def fmu_path(identifier):
    path = FMU_DIR / f"{identifier}.fmu"
    assert path.is_file(), f"{path} is missing: run `cargo build --release` first"
    return str(path)


class Logbook:
    """Collects what the FMU logs, through a callback of our own (FMPy's C proxy formats the
    printf-style message first, as any C importer would)."""

    def __init__(self):
        self.messages = []

        def log(env, instance_name, status, category, message):
            self.messages.append((status, category.decode(), message.decode()))

        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = fmi2CallbackLoggerTYPE(log)
        libc = ctypes.CDLL(None)
        libc.calloc.restype = ctypes.c_void_p
        self.callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(libc.calloc)
        self.callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(libc.free)
        try:
            from fmpy.logging import addLoggerProxy

            addLoggerProxy(ctypes.byref(self.callbacks))
        except Exception:  # pragma: no cover - FMPy without its C proxy
            pass

    def clear(self):
        self.messages.clear()

    def errors(self):
        return [m for s, c, m in self.messages if s >= 3]


class Slave:
    """One FMU instance, instantiated and optionally initialised."""

    def __init__(self, identifier, parameters=None, initialise=True, unzip_dir=None, name="test", path=None):
        self.identifier = identifier
        self.path = str(path) if path else fmu_path(identifier)
        self.description = read_model_description(self.path)
        self.variables = {v.name: v for v in self.description.modelVariables}
        # A folder this Slave extracted is its own and goes with it (free); one handed in is the
        # caller's. An extracted FMU is 5 MB, and a test run makes hundreds of them.
        self.owns_unzip_dir = unzip_dir is None
        self.unzip_dir = unzip_dir or extract(self.path)
        self.logbook = Logbook()
        self.fmu = FMU2Slave(
            guid=self.description.guid,
            unzipDirectory=self.unzip_dir,
            modelIdentifier=self.description.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self.fmu.instantiate(callbacks=self.logbook.callbacks)
        self.time = 0.0
        if initialise:
            self.fmu.setupExperiment(startTime=0.0)
            self.fmu.enterInitializationMode()
            self.set(parameters or {})
            self.fmu.exitInitializationMode()

    def vr(self, name):
        return self.variables[name].valueReference

    def set(self, values):
        for name, value in values.items():
            v = self.variables[name]
            if v.type == "Real":
                self.fmu.setReal([v.valueReference], [float(value)])
            elif v.type in ("Integer", "Enumeration"):
                self.fmu.setInteger([v.valueReference], [int(value)])
            elif v.type == "Boolean":
                self.fmu.setBoolean([v.valueReference], [bool(value)])
            else:
                raise TypeError(name)

    def get(self, names):
        return np.array(self.fmu.getReal([self.vr(n) for n in names]))

    def run(self, inputs, input_names, output_names, step):
        """Steps len(inputs) times; returns y[k] read after setting u[k], before the step."""
        inputs = np.atleast_2d(np.asarray(inputs, dtype=float))
        n_in, n_out = len(input_names), len(output_names)
        vr_in = (fmi2ValueReference * n_in)(*[self.vr(n) for n in input_names])
        vr_out = (fmi2ValueReference * n_out)(*[self.vr(n) for n in output_names])
        u = (fmi2Real * n_in)()
        y = (fmi2Real * n_out)()
        y_view = np.ctypeslib.as_array(y)
        rows = inputs.tolist()
        result = np.empty((len(rows), n_out))
        set_real, get_real, do_step = self.fmu.fmi2SetReal, self.fmu.fmi2GetReal, self.fmu.fmi2DoStep
        component = self.fmu.component
        t = self.time
        for k, row in enumerate(rows):
            u[:] = row
            set_real(component, vr_in, n_in, u)
            get_real(component, vr_out, n_out, y)
            result[k] = y_view
            do_step(component, t, step, 1)
            t += step
        self.time = t
        return result

    def free(self):
        self.fmu.freeInstance()
        if self.owns_unzip_dir:
            self.fmu.freeLibrary()
            cleanup(self.unzip_dir)


def call_status(function, *args):
    """The fmi2Status of an FMPy call (FMPy raises above fmi2Warning)."""
    try:
        function(*args)
        return 0
    except FMICallException as e:
        return e.status


ERROR = 3


def refused(slave, function, *args, mentions=None):
    """The call returns the error status (3 in both standards) and logs a reason through the
    slave's logbook (one containing `mentions`); the reasons logged."""
    slave.logbook.clear()
    status = call_status(function, *args)
    assert status == ERROR, f"status {status}"
    errors = slave.logbook.errors()
    assert errors, "no reason was logged"
    if mentions:
        assert any(mentions in m for m in errors), errors
    return errors


def cleanup(directory):
    shutil.rmtree(directory, ignore_errors=True)


FMI3_FMU_DIR = FMU_DIR / "fmi3"


def fmi3_fmu_path(identifier):
    path = FMI3_FMU_DIR / f"{identifier}.fmu"
    assert path.is_file(), f"{path} is missing: run `cargo build --release` first"
    return str(path)


class Logbook3:
    """Collects what an FMI 3.0 instance logs (a finished message, no printf format)."""

    def __init__(self):
        from fmpy.fmi3 import fmi3LogMessageCallback

        self.messages = []

        def log(env, status, category, message):
            self.messages.append((status, category.decode(), message.decode()))

        self.function = log
        self.callback_type = fmi3LogMessageCallback

    def clear(self):
        self.messages.clear()

    def errors(self):
        return [m for s, c, m in self.messages if s >= 3]


class Slave3:
    """One FMI 3.0 instance through FMPy's FMU3Slave, driven as `Slave` drives the FMI 2.0
    twin: the same names, the same dlsim convention of `run`."""

    def __init__(self, identifier, parameters=None, initialise=True, name="test", path=None):
        from fmpy.fmi3 import FMU3Slave

        self.identifier = identifier
        self.path = str(path) if path else fmi3_fmu_path(identifier)
        self.description = read_model_description(self.path)
        self.variables = {v.name: v for v in self.description.modelVariables}
        self.unzip_dir = extract(self.path)
        self.logbook = Logbook3()
        self.fmu = FMU3Slave(
            guid=self.description.instantiationToken,
            unzipDirectory=self.unzip_dir,
            modelIdentifier=self.description.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self.fmu.instantiate(logMessage=self.logbook.function)
        self.time = 0.0
        if initialise:
            self.fmu.enterInitializationMode(startTime=0.0)
            self.set(parameters or {})
            self.fmu.exitInitializationMode()

    def vr(self, name):
        return self.variables[name].valueReference

    def set(self, values):
        for name, value in values.items():
            v = self.variables[name]
            if v.type == "Float64":
                self.fmu.setFloat64([v.valueReference], [float(value)])
            elif v.type == "Int32":
                self.fmu.setInt32([v.valueReference], [int(value)])
            elif v.type == "Enumeration":
                self.fmu.setInt64([v.valueReference], [int(value)])
            elif v.type == "Boolean":
                self.fmu.setBoolean([v.valueReference], [bool(value)])
            else:
                raise TypeError(name)

    def get(self, names):
        return np.array(self.fmu.getFloat64([self.vr(n) for n in names]))

    def run(self, inputs, input_names, output_names, step):
        """Steps len(inputs) times; returns y[k] read after setting u[k], before the step."""
        from fmpy.fmi3 import fmi3Boolean, fmi3Float64, fmi3ValueReference

        inputs = np.atleast_2d(np.asarray(inputs, dtype=float))
        n_in, n_out = len(input_names), len(output_names)
        vr_in = (fmi3ValueReference * n_in)(*[self.vr(n) for n in input_names])
        vr_out = (fmi3ValueReference * n_out)(*[self.vr(n) for n in output_names])
        u = (fmi3Float64 * n_in)()
        y = (fmi3Float64 * n_out)()
        y_view = np.ctypeslib.as_array(y)
        flags = [fmi3Boolean() for _ in range(3)]
        last = fmi3Float64()
        rows = inputs.tolist()
        result = np.empty((len(rows), n_out))
        set_float, get_float, do_step = self.fmu.fmi3SetFloat64, self.fmu.fmi3GetFloat64, self.fmu.fmi3DoStep
        instance = self.fmu.component
        refs = [ctypes.byref(f) for f in flags] + [ctypes.byref(last)]
        t = self.time
        for k, row in enumerate(rows):
            u[:] = row
            set_float(instance, vr_in, n_in, u, n_in)
            get_float(instance, vr_out, n_out, y, n_out)
            result[k] = y_view
            do_step(instance, t, step, True, *refs)
            t += step
        self.time = t
        return result

    def free(self):
        self.fmu.freeInstance()
        self.fmu.freeLibrary()
        cleanup(self.unzip_dir)
