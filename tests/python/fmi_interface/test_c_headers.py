"""The generated headers fmu/include/<id>.h, used as a C or C++ user would: beside the standard
FMI 2.0 headers (FMPy ships them), compiled with gcc and g++, linked against the FMU's binary,
driving the FMU by the header's value-reference names. Every value the program reads back must
be the one FMPy reads through the modelDescription.xml names, after the same calls.

The macro names follow the rule the headers document: <IDENTIFIER>_VR_<NAME>, upper case,
with '+' and '-' of the actuator labels spelt P and M and any other character that C does not
allow in a name spelt '_'.
"""

import pathlib
import re
import subprocess

import fmpy
import numpy as np
import pytest
from fmpy import extract, read_model_description

from harness import FMU_DIR, Slave, cleanup

ALL_FMUS = sorted(FMU_DIR.glob("*.fmu"))
INCLUDE = FMU_DIR / "include"
STANDARD_HEADERS = pathlib.Path(fmpy.__file__).parent / "c-code"
STEPS = 5
STEP = 1e-3


def c_name(text):
    text = text.replace("+", "P").replace("-", "M")
    return re.sub(r"[^A-Za-z0-9_]", "_", text).upper()


def macro(identifier, variable):
    return f"{c_name(identifier)}_VR_{c_name(variable)}"


def input_value(k):
    """Distinct, small input values, so that a wrong value reference shows in the outputs."""
    return 0.01 * (k + 1) * (-1) ** k


def program(identifier, description):
    """A program that sets every Real input to a distinct value by its macro, steps, and prints
    every variable by its macro."""
    inputs = [v for v in description.modelVariables if v.causality == "input" and v.type == "Real"]
    lines = [
        "#include <stdio.h>",
        "#include <stdlib.h>",
        "#include <stdarg.h>",
        '#include "fmi2Functions.h"',
        f'#include "{identifier}.h"',
        "static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status, fmi2String category, fmi2String message, ...) {",
        "    (void)env; (void)name; (void)category;",
        '    if (status >= fmi2Error) fprintf(stderr, "%s\\n", message);',
        "}",
        "int main(int argc, char **argv) {",
        "    if (argc != 2) return 2;",
        "    fmi2CallbackFunctions callbacks = {logger, calloc, free, NULL, NULL};",
        f"    fmi2Component c = fmi2Instantiate(\"c\", fmi2CoSimulation, {c_name(identifier)}_GUID, argv[1], &callbacks, fmi2False, fmi2False);",
        "    if (!c) return 3;",
        "    if (fmi2SetupExperiment(c, fmi2False, 0.0, 0.0, fmi2False, 0.0) != fmi2OK) return 4;",
        "    if (fmi2EnterInitializationMode(c) != fmi2OK) return 5;",
        "    if (fmi2ExitInitializationMode(c) != fmi2OK) return 6;",
    ]
    for k, v in enumerate(inputs):
        lines.append(f"    {{ fmi2ValueReference vr = {macro(identifier, v.name)}; fmi2Real x = {input_value(k)!r}; if (fmi2SetReal(c, &vr, 1, &x) != fmi2OK) return 7; }}")
    lines.append(f"    for (int k = 0; k < {STEPS}; k++) if (fmi2DoStep(c, k * {STEP!r}, {STEP!r}, fmi2True) != fmi2OK) return 8;")
    for v in description.modelVariables:
        name = macro(identifier, v.name)
        if v.type == "Real":
            lines.append(f'    {{ fmi2ValueReference vr = {name}; fmi2Real x; if (fmi2GetReal(c, &vr, 1, &x) != fmi2OK) return 9; printf("%s %.17g\\n", "{v.name}", x); }}')
        elif v.type == "Integer":
            lines.append(f'    {{ fmi2ValueReference vr = {name}; fmi2Integer x; if (fmi2GetInteger(c, &vr, 1, &x) != fmi2OK) return 9; printf("%s %d\\n", "{v.name}", x); }}')
        elif v.type == "Boolean":
            lines.append(f'    {{ fmi2ValueReference vr = {name}; fmi2Boolean x; if (fmi2GetBoolean(c, &vr, 1, &x) != fmi2OK) return 9; printf("%s %d\\n", "{v.name}", x ? 1 : 0); }}')
    lines += ["    fmi2Terminate(c);", "    fmi2FreeInstance(c);", "    return 0;", "}", ""]
    return "\n".join(lines)


def fmpy_values(identifier, description):
    """The same calls through FMPy, by the names of modelDescription.xml."""
    inputs = [v for v in description.modelVariables if v.causality == "input" and v.type == "Real"]
    slave = Slave(identifier)
    slave.set({v.name: input_value(k) for k, v in enumerate(inputs)})
    for k in range(STEPS):
        slave.fmu.doStep(k * STEP, STEP)
    values = {}
    for v in description.modelVariables:
        if v.type == "Real":
            values[v.name] = slave.fmu.getReal([v.valueReference])[0]
        elif v.type == "Integer":
            values[v.name] = float(slave.fmu.getInteger([v.valueReference])[0])
        elif v.type == "Boolean":
            values[v.name] = float(bool(slave.fmu.getBoolean([v.valueReference])[0]))
    slave.free()
    return values


@pytest.mark.parametrize("compiler,suffix", [("gcc", "c"), ("g++", "cpp")])
@pytest.mark.parametrize("path", ALL_FMUS, ids=lambda p: p.stem)
def test_a_c_and_a_cpp_program_drive_the_fmu_by_the_header_names(path, compiler, suffix, tmp_path):
    identifier = path.stem
    header = INCLUDE / f"{identifier}.h"
    assert header.is_file(), f"{header} is missing"
    description = read_model_description(str(path))
    source = tmp_path / f"drive.{suffix}"
    source.write_text(program(identifier, description))
    unzipped = extract(str(path))
    try:
        binary_dir = pathlib.Path(unzipped) / "binaries" / "linux64"
        executable = tmp_path / "drive"
        # -Werror: the standard headers and ours together compile without a single warning.
        compiled = subprocess.run(
            [compiler, "-std=c11" if suffix == "c" else "-std=c++17", "-Wall", "-Wextra", "-Werror",
             f"-I{STANDARD_HEADERS}", f"-I{INCLUDE}", str(source), "-o", str(executable),
             f"-L{binary_dir}", f"-l:{identifier}.so", f"-Wl,-rpath,{binary_dir}"],
            capture_output=True, text=True)
        assert compiled.returncode == 0, compiled.stderr
        resources = (pathlib.Path(unzipped) / "resources").as_uri()
        ran = subprocess.run([str(executable), resources], capture_output=True, text=True, timeout=120)
        assert ran.returncode == 0, f"exit {ran.returncode}: {ran.stderr}"
        printed = dict(line.split(" ", 1) for line in ran.stdout.splitlines())
        expected = fmpy_values(identifier, description)
        assert set(printed) == set(expected)
        for name, value in expected.items():
            # %.17g round-trips a double exactly.
            assert float(printed[name]) == value or (np.isnan(value) and np.isnan(float(printed[name]))), name
    finally:
        cleanup(unzipped)


def test_the_headers_define_no_short_names_and_no_fmi_types():
    """One-letter macros (K, L, R, ...) break ordinary user code, and types of our own would
    clash with the standard headers: every macro carries its FMU's prefix, and no header
    declares a typedef or a function."""
    headers = sorted(INCLUDE.glob("*.h"))
    assert [h.stem for h in headers] == [p.stem for p in ALL_FMUS]
    for header in headers:
        text = header.read_text()
        prefix = c_name(header.stem) + "_"
        for name in re.findall(r"^#define\s+(\w+)", text, re.M):
            assert name.startswith(prefix) or name == f"{prefix}H", f"{header.name}: {name}"
        assert "typedef" not in text and "(" not in re.sub(r"/\*.*?\*/", "", text, flags=re.S), header.name


# --- FMI 3.0: fmu/include/fmi3/<id>.h beside the standard fmi3Functions.h ------------------------

FMI3_FMUS = sorted((FMU_DIR / "fmi3").glob("*.fmu"))
FMI3_INCLUDE = INCLUDE / "fmi3"


def program3(identifier, description):
    """The FMI 3.0 program: the same inputs by macro, the same steps, every variable printed."""
    inputs = [v for v in description.modelVariables if v.causality == "input" and v.type == "Float64"]
    prefix = c_name(identifier)
    lines = [
        "#include <stdio.h>",
        '#include "fmi3Functions.h"',
        f'#include "{identifier}.h"',
        "static void logger(fmi3InstanceEnvironment env, fmi3Status status, fmi3String category, fmi3String message) {",
        "    (void)env; (void)category;",
        '    if (status >= fmi3Error) fprintf(stderr, "%s\\n", message);',
        "}",
        "int main(int argc, char **argv) {",
        "    if (argc != 2) return 2;",
        f"    fmi3Instance c = fmi3InstantiateCoSimulation(\"c\", {prefix}_INSTANTIATION_TOKEN, argv[1], fmi3False, fmi3False, fmi3False, fmi3False, NULL, 0, NULL, logger, NULL);",
        "    if (!c) return 3;",
        "    if (fmi3EnterInitializationMode(c, fmi3False, 0.0, 0.0, fmi3False, 0.0) != fmi3OK) return 5;",
        "    if (fmi3ExitInitializationMode(c) != fmi3OK) return 6;",
    ]
    for k, v in enumerate(inputs):
        lines.append(f"    {{ fmi3ValueReference vr = {macro(identifier, v.name)}; fmi3Float64 x = {input_value(k)!r}; if (fmi3SetFloat64(c, &vr, 1, &x, 1) != fmi3OK) return 7; }}")
    lines.append("    fmi3Boolean event, terminate, early; fmi3Float64 last;")
    lines.append(f"    for (int k = 0; k < {STEPS}; k++) if (fmi3DoStep(c, k * {STEP!r}, {STEP!r}, fmi3True, &event, &terminate, &early, &last) != fmi3OK) return 8;")
    for v in description.modelVariables:
        name = macro(identifier, v.name)
        if v.type == "Float64":
            lines.append(f'    {{ fmi3ValueReference vr = {name}; fmi3Float64 x; if (fmi3GetFloat64(c, &vr, 1, &x, 1) != fmi3OK) return 9; printf("%s %.17g\\n", "{v.name}", x); }}')
        elif v.type == "Int32":
            lines.append(f'    {{ fmi3ValueReference vr = {name}; fmi3Int32 x; if (fmi3GetInt32(c, &vr, 1, &x, 1) != fmi3OK) return 9; printf("%s %d\\n", "{v.name}", (int)x); }}')
        elif v.type == "Enumeration":
            lines.append(f'    {{ fmi3ValueReference vr = {name}; fmi3Int64 x; if (fmi3GetInt64(c, &vr, 1, &x, 1) != fmi3OK) return 9; printf("%s %lld\\n", "{v.name}", (long long)x); }}')
        elif v.type == "Boolean":
            lines.append(f'    {{ fmi3ValueReference vr = {name}; fmi3Boolean x; if (fmi3GetBoolean(c, &vr, 1, &x, 1) != fmi3OK) return 9; printf("%s %d\\n", "{v.name}", x ? 1 : 0); }}')
    lines += ["    fmi3Terminate(c);", "    fmi3FreeInstance(c);", "    return 0;", "}", ""]
    return "\n".join(lines)


def fmpy_values3(identifier, description):
    from harness import Slave3

    inputs = [v for v in description.modelVariables if v.causality == "input" and v.type == "Float64"]
    slave = Slave3(identifier)
    slave.set({v.name: input_value(k) for k, v in enumerate(inputs)})
    for k in range(STEPS):
        slave.fmu.doStep(k * STEP, STEP)
    values = {}
    for v in description.modelVariables:
        if v.type == "Float64":
            values[v.name] = slave.fmu.getFloat64([v.valueReference])[0]
        elif v.type == "Int32":
            values[v.name] = float(slave.fmu.getInt32([v.valueReference])[0])
        elif v.type == "Enumeration":
            values[v.name] = float(slave.fmu.getInt64([v.valueReference])[0])
        elif v.type == "Boolean":
            values[v.name] = float(bool(slave.fmu.getBoolean([v.valueReference])[0]))
    slave.free()
    return values


@pytest.mark.parametrize("compiler,suffix", [("gcc", "c"), ("g++", "cpp")])
@pytest.mark.parametrize("path", FMI3_FMUS, ids=lambda p: p.stem)
def test_a_c_and_a_cpp_program_drive_the_fmi3_fmu_by_its_header_names(path, compiler, suffix, tmp_path):
    identifier = path.stem
    assert (FMI3_INCLUDE / f"{identifier}.h").is_file()
    description = read_model_description(str(path))
    source = tmp_path / f"drive.{suffix}"
    source.write_text(program3(identifier, description))
    unzipped = extract(str(path))
    try:
        binary_dir = pathlib.Path(unzipped) / "binaries" / "x86_64-linux"
        executable = tmp_path / "drive"
        compiled = subprocess.run(
            [compiler, "-std=c11" if suffix == "c" else "-std=c++17", "-Wall", "-Wextra", "-Werror",
             f"-I{STANDARD_HEADERS}", f"-I{FMI3_INCLUDE}", str(source), "-o", str(executable),
             f"-L{binary_dir}", f"-l:{identifier}.so", f"-Wl,-rpath,{binary_dir}"],
            capture_output=True, text=True)
        assert compiled.returncode == 0, compiled.stderr
        # FMI 3.0 names the resources by a native path, ending in a separator.
        resources = str(pathlib.Path(unzipped) / "resources") + "/"
        ran = subprocess.run([str(executable), resources], capture_output=True, text=True, timeout=120)
        assert ran.returncode == 0, f"exit {ran.returncode}: {ran.stderr}"
        printed = dict(line.split(" ", 1) for line in ran.stdout.splitlines())
        expected = fmpy_values3(identifier, description)
        assert set(printed) == set(expected)
        for name, value in expected.items():
            assert float(printed[name]) == value or (np.isnan(value) and np.isnan(float(printed[name]))), name
    finally:
        cleanup(unzipped)


def test_the_fmi3_headers_carry_the_fmi2_numbers_and_no_fmi_types():
    headers = sorted(FMI3_INCLUDE.glob("*.h"))
    assert [h.stem for h in headers] == [p.stem for p in FMI3_FMUS]
    for header in headers:
        text = header.read_text()
        fmi2 = dict(re.findall(r"^#define\s+(\w+_VR_\w+)\s+(\d+)u", (INCLUDE / header.name).read_text(), re.M))
        fmi3 = dict(re.findall(r"^#define\s+(\w+_VR_\w+)\s+(\d+)u", text, re.M))
        time = fmi3.pop(f"{c_name(header.stem)}_VR_TIME")
        assert fmi3 == fmi2, header.name
        assert int(time) == len(fmi2), header.name
        prefix = c_name(header.stem) + "_"
        for name in re.findall(r"^#define\s+(\w+)", text, re.M):
            assert name.startswith(prefix), f"{header.name}: {name}"
        assert "typedef" not in text and "(" not in re.sub(r"/\*.*?\*/", "", text, flags=re.S), header.name
