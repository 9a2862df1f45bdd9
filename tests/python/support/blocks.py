"""Helpers of the block tests that other tests use too: SciPy's exact zero-order-hold
response, the step-and-sine input, a relative comparison, the seismometer's transfer function,
and HinfController unpacked with a controller file of one's own."""

import json
import pathlib

import control as ct
import numpy as np
import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave
from scipy import signal

from harness import Logbook, fmu_path

TWO_PI = 2 * np.pi


def zoh_response(system, u, step):
    """SciPy's exact zero-order-hold simulation of a python-control system, y[k] with u[k]."""
    ss = ct.ss(system)
    discrete = signal.cont2discrete((ss.A, ss.B, ss.C, ss.D), step, method="zoh")
    return signal.dlsim(discrete[:4] + (step,), u)[1]


def inputs(n, step, columns=1):
    """A step in the first half, a sine in the second: the two responses the issue asks for."""
    t = np.arange(n) * step
    u = np.where(t < t[n // 2], 1.0, np.sin(TWO_PI * 3.0 * t))
    return np.column_stack([u * (1 + 0.5 * j) for j in range(columns)])


def assert_close(actual, expected, tolerance=1e-9):
    scale = np.max(np.abs(expected), axis=0)
    error = np.max(np.abs(actual - expected), axis=0) / scale
    assert error.max() < tolerance, error


def seismometer_tf(f_low=0.01, f_high=100.0):
    a, b = TWO_PI * f_low, TWO_PI * f_high
    return ct.tf([b, 0], [1, a + b, a * b])   # [3.38] s/(s+a) b/(s+b)


def controller_fmu(tmp_path, content):
    """HinfController unpacked with `content` as its controller file."""
    directory = extract(fmu_path("HinfController"), unzipdir=str(tmp_path / "hinf"))
    (pathlib.Path(directory) / "resources" / "hinf_controller.json").write_text(content)
    return directory


def state_space_file(system, description="written by python-control"):
    ss = ct.ss(system)
    return json.dumps({
        "format": "mvms-lti-controller", "version": 1, "description": description,
        "state_space": {"A": ss.A.tolist(), "B": ss.B.tolist(), "C": ss.C.tolist(), "D": ss.D.tolist()},
    })


def refused_instantiation(directory):
    """Instantiating HinfController from `directory` fails; returns the logged errors."""
    logbook = Logbook()
    guid = read_model_description(fmu_path("HinfController")).guid
    fmu = FMU2Slave(guid=guid, unzipDirectory=directory, modelIdentifier="HinfController", instanceName="bad")
    with pytest.raises(Exception):
        fmu.instantiate(callbacks=logbook.callbacks)
    return logbook.errors()
