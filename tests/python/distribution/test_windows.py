"""The win64 side of the distribution build (tools/build-dist.sh), run where Windows programs run
on this machine: under wine.

- Every dist/ FMU carries binaries/win64/<id>.dll beside binaries/linux64/<id>.so (the FMUs
  inside dist/*.ssp are those of dist/: test_dist.py); each DLL is a stripped PE32+ x86-64 library that imports only DLLs
  Windows 10 ships (no MinGW runtime DLL).
- A C driver (fmu_driver.c), compiled with gcc and with MinGW from the same source, takes each
  FMU through the whole call sequence (instantiate with its resources at a Windows-style
  location, initialise, set inputs, step, get outputs, get, serialise, deserialise and set the
  state, reset, free): the win64 DLL under wine gives the outputs of the linux64 .so, bit for
  bit.
- The FMI 3.0 twins of dist/fmi3/ likewise: a driver of the same sequence through the FMI 3.0
  functions (fmu_driver3.c), with the resources at a native Windows path, gives under wine the
  outputs of the x86_64-linux build and of the FMI 2.0 twin, bit for bit.
- dist/mvms.exe simulates the shipped loops under wine, loading the FMUs' win64 binaries, and
  writes the CSV that the Linux build writes.

Wine 8 has no bcryptprimitives.dll, from which Rust's standard library imports ProcessPrng
(Windows 10 has it): the tests build a shim (ProcessPrng forwarding to RtlGenRandom) with
MinGW and put it beside the test's own executables only, never into an FMU or dist/.
"""

import os
import pathlib
import shutil
import subprocess
import urllib.parse
import zipfile

import numpy as np
import pytest
from fmpy import read_model_description

from harness import ROOT

DIST = ROOT / "dist"
FMUS = sorted(DIST.glob("*.fmu"))
MINGW = "x86_64-w64-mingw32-gcc"
OBJDUMP = "x86_64-w64-mingw32-objdump"
FMI_HEADERS = pathlib.Path(__import__("fmpy").__file__).parent / "c-code"
# The DLLs a 64-bit Windows 10 ships, which a binary of ours may import.
WINDOWS_DLLS = {"kernel32.dll", "ntdll.dll", "msvcrt.dll", "userenv.dll", "ws2_32.dll", "bcryptprimitives.dll",
                "advapi32.dll", "bcrypt.dll", "ole32.dll", "oleaut32.dll", "shell32.dll", "user32.dll",
                "secur32.dll", "crypt32.dll"}

SHIM = r"""
#include <windows.h>
/* RtlGenRandom, exported by advapi32 as SystemFunction036. */
BOOLEAN WINAPI SystemFunction036(PVOID buffer, ULONG length);
__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T length) {
    while (length > 0) {
        ULONG chunk = length > 0x7fffffff ? 0x7fffffff : (ULONG)length;
        if (!SystemFunction036(data, chunk)) return FALSE;
        data += chunk;
        length -= chunk;
    }
    return TRUE;
}
"""


def windows_imports(binary):
    text = subprocess.run([OBJDUMP, "-p", str(binary)], capture_output=True, text=True, check=True).stdout
    return {line.split("DLL Name:")[1].strip().lower() for line in text.splitlines() if "DLL Name:" in line}


@pytest.fixture(scope="module")
def programs(tmp_path_factory):
    """The driver for Linux (gcc) and for Windows (MinGW), the ProcessPrng shim beside the
    latter, and a wine prefix of the test's own."""
    folder = tmp_path_factory.mktemp("programs")
    source = ROOT / "tests/python/support/fmu_driver.c"
    subprocess.run(["gcc", "-O1", "-std=c99", "-Wall", "-Werror", "-I", str(FMI_HEADERS), str(source), "-o",
                    str(folder / "fmu_driver"), "-ldl"], check=True)
    windows = folder / "windows"
    windows.mkdir()
    subprocess.run([MINGW, "-O1", "-std=c99", "-Wall", "-Werror", "-I", str(FMI_HEADERS), str(source), "-o",
                    str(windows / "fmu_driver.exe")], check=True)
    source3 = ROOT / "tests/python/support/fmu_driver3.c"
    subprocess.run(["gcc", "-O1", "-std=c99", "-Wall", "-Werror", "-I", str(FMI_HEADERS), str(source3), "-o",
                    str(folder / "fmu_driver3"), "-ldl"], check=True)
    subprocess.run([MINGW, "-O1", "-std=c99", "-Wall", "-Werror", "-I", str(FMI_HEADERS), str(source3), "-o",
                    str(windows / "fmu_driver3.exe")], check=True)
    (folder / "shim.c").write_text(SHIM)
    subprocess.run([MINGW, "-shared", "-O1", str(folder / "shim.c"), "-o", str(windows / "bcryptprimitives.dll"),
                    "-ladvapi32"], check=True)
    environment = dict(os.environ, WINEPREFIX=str(folder / "wine"), WINEDEBUG="-all",
                       WINEDLLOVERRIDES="mscoree,mshtml=")
    subprocess.run(["wineboot", "--init"], env=environment, check=True, capture_output=True, timeout=600)
    return folder, windows, environment


def windows_path(path):
    """A path of this machine as wine's Windows programs see it (drive Z: is the root)."""
    return "Z:" + str(path).replace("/", "\\")


def windows_uri(folder):
    """The resource location as a Windows importer passes it: file:///Z:/..., percent-encoded."""
    return "file:///Z:" + urllib.parse.quote(str(folder)) + "/"


def plan_of(description, steps, step):
    lines = [f"guid {description.guid}", f"steps {steps} {step!r}"]
    for v in description.modelVariables:
        if v.causality == "input" and v.type == "Real":
            lines.append(f"real_input {v.valueReference} {1.0 if v.start is None else max(abs(float(v.start)), 1.0)!r}")
        elif v.causality == "input" and v.type == "Integer":
            lines.append(f"integer_input {v.valueReference} {int(v.start or 0)}")
        elif v.causality == "input" and v.type == "Boolean":
            lines.append(f"boolean_input {v.valueReference}")
        elif v.causality == "output" and v.type == "Real":
            lines.append(f"real_output {v.valueReference}")
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize("fmu", FMUS, ids=lambda p: p.stem)
def test_every_fmu_carries_a_stripped_win64_dll_that_imports_only_windows_dlls(fmu, tmp_path):
    with zipfile.ZipFile(fmu) as archive:
        names = archive.namelist()
        dll = f"binaries/win64/{fmu.stem}.dll"
        assert dll in names and f"binaries/linux64/{fmu.stem}.so" in names, names
        (tmp_path / "x.dll").write_bytes(archive.read(dll))
    header = subprocess.run([OBJDUMP, "-f", "-h", str(tmp_path / "x.dll")], capture_output=True, text=True,
                            check=True).stdout
    assert "file format pei-x86-64" in header
    assert ".debug_" not in header, f"{fmu.name}: its DLL is not stripped"
    imports = windows_imports(tmp_path / "x.dll")
    assert imports and all(d in WINDOWS_DLLS or d.startswith("api-ms-win-") for d in imports), imports


def test_the_windows_command_imports_only_windows_dlls():
    exe = DIST / "mvms.exe"
    assert "file format pei-x86-64" in subprocess.run([OBJDUMP, "-f", str(exe)], capture_output=True, text=True,
                                                       check=True).stdout
    imports = windows_imports(exe)
    assert all(d in WINDOWS_DLLS or d.startswith("api-ms-win-") for d in imports), imports


@pytest.mark.wine
@pytest.mark.parametrize("fmu", FMUS, ids=lambda p: p.stem)
def test_each_win64_fmu_under_wine_gives_the_linux64_outputs(fmu, programs, tmp_path):
    folder, windows, environment = programs
    unpacked = tmp_path / "unpacked fmu"
    with zipfile.ZipFile(fmu) as archive:
        archive.extractall(unpacked)
    description = read_model_description(str(fmu))
    step = 1e-3
    plan = tmp_path / "plan.txt"
    plan.write_text(plan_of(description, 1000, step))
    resources = unpacked / "resources"
    resources.mkdir(exist_ok=True)
    linux = tmp_path / "linux.bin"
    subprocess.run([str(folder / "fmu_driver"), str(unpacked / f"binaries/linux64/{fmu.stem}.so"), str(plan),
                    "file://" + urllib.parse.quote(str(resources)) + "/", str(linux)], check=True, timeout=300)
    # The DLL beside the driver (an ASCII path for LoadLibraryA); the resources where the FMU
    # was unpacked, named by a Windows location with a percent-encoded space.
    shutil.copyfile(unpacked / f"binaries/win64/{fmu.stem}.dll", windows / f"{fmu.stem}.dll")
    win = tmp_path / "win.bin"
    done = subprocess.run(["wine", str(windows / "fmu_driver.exe"), windows_path(windows / f"{fmu.stem}.dll"),
                           windows_path(plan), windows_uri(resources), windows_path(win)],
                          env=environment, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr[-3000:]
    a = np.frombuffer(linux.read_bytes(), dtype="<f8")
    b = np.frombuffer(win.read_bytes(), dtype="<f8")
    assert a.size == b.size and a.size > 0
    assert np.all(np.isfinite(a)) and np.all(np.isfinite(b))
    # Bit for bit, MvmsCB's 57 outputs over 1000 steps included: glibc's and msvcrt's libm are
    # not reached with arguments where they round differently. Should that change, the message
    # says how many values moved and by how much.
    differ = a != b
    assert not differ.any(), (f"{fmu.stem}: {np.count_nonzero(differ)} of {a.size} values differ, by at most "
                              f"{np.max(np.abs(a - b) / np.maximum(np.abs(a), 1e-300)):.2e} relative")


@pytest.mark.wine
@pytest.mark.parametrize("name", ["ActuatorMode", "SensorMode"])
def test_mvms_exe_under_wine_simulates_the_loops_as_the_linux_build(name, programs, tmp_path):
    folder, windows, environment = programs
    shutil.copyfile(DIST / "mvms.exe", windows / "mvms.exe")
    linux = tmp_path / "linux.csv"
    arguments = ["--stop", "2.0", "--quiet"]
    subprocess.run([str(ROOT / "target/release/mvms"), "simulate", str(DIST / f"{name}.ssp"), *arguments, "--output",
                    str(linux)], check=True, timeout=300)
    win = tmp_path / "win.csv"
    done = subprocess.run(["wine", str(windows / "mvms.exe"), "simulate", windows_path(DIST / f"{name}.ssp"),
                           *arguments, "--output", windows_path(win)], env=environment, capture_output=True,
                          text=True, timeout=600)
    assert done.returncode == 0, done.stderr[-3000:]
    a = np.loadtxt(linux, delimiter=",", skiprows=1)
    assert a.shape[0] > 100
    # The same numbers, written the same way: the same bytes.
    assert win.read_bytes() == linux.read_bytes()


FMI3_TYPES = {"Float64": "real", "Int32": "integer", "Enumeration": "enumeration", "Boolean": "boolean"}


def plan3_of(description, steps, step):
    """fmu_driver.c's plan for an FMI 3.0 description: the same lines for the same variables
    (the twins share names and value references), an Enumeration input as enumeration_input."""
    lines = [f"guid {description.instantiationToken}", f"steps {steps} {step!r}"]
    for v in description.modelVariables:
        kind = FMI3_TYPES.get(v.type)
        if v.causality == "input" and kind == "real":
            lines.append(f"real_input {v.valueReference} {1.0 if v.start is None else max(abs(float(v.start)), 1.0)!r}")
        elif v.causality == "input" and kind in ("integer", "enumeration"):
            lines.append(f"{kind}_input {v.valueReference} {int(v.start or 0)}")
        elif v.causality == "input" and kind == "boolean":
            lines.append(f"boolean_input {v.valueReference}")
        elif v.causality == "output" and kind == "real":
            lines.append(f"real_output {v.valueReference}")
    return "\n".join(lines) + "\n"


@pytest.mark.wine
@pytest.mark.parametrize("fmu", sorted((DIST / "fmi3").glob("*.fmu")), ids=lambda p: p.stem)
def test_each_fmi3_fmu_under_wine_gives_the_linux_and_the_fmi2_twins_outputs(fmu, programs, tmp_path):
    folder, windows, environment = programs
    unpacked = tmp_path / "unpacked fmu"
    with zipfile.ZipFile(fmu) as archive:
        archive.extractall(unpacked)
    resources = unpacked / "resources"
    resources.mkdir(exist_ok=True)
    steps, step = 300, 1e-3
    plan = tmp_path / "plan3.txt"
    plan.write_text(plan3_of(read_model_description(str(fmu)), steps, step))
    linux = tmp_path / "linux.bin"
    subprocess.run([str(folder / "fmu_driver3"), str(unpacked / f"binaries/x86_64-linux/{fmu.stem}.so"), str(plan),
                    str(resources) + "/", str(linux)], check=True, timeout=300)
    shutil.copyfile(unpacked / f"binaries/x86_64-windows/{fmu.stem}.dll", windows / f"{fmu.stem}.dll")
    win = tmp_path / "win.bin"
    done = subprocess.run(["wine", str(windows / "fmu_driver3.exe"), windows_path(windows / f"{fmu.stem}.dll"),
                           windows_path(plan), windows_path(resources) + "\\", windows_path(win)],
                          env=environment, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr[-3000:]
    # The FMI 2.0 twin of dist/, driven through the FMI 2.0 functions with the same plan.
    twin = DIST / fmu.name
    twin_unpacked = tmp_path / "twin"
    with zipfile.ZipFile(twin) as archive:
        archive.extractall(twin_unpacked)
    (twin_unpacked / "resources").mkdir(exist_ok=True)
    plan2 = tmp_path / "plan2.txt"
    plan2.write_text(plan_of(read_model_description(str(twin)), steps, step))
    fmi2 = tmp_path / "fmi2.bin"
    subprocess.run([str(folder / "fmu_driver"), str(twin_unpacked / f"binaries/linux64/{fmu.stem}.so"), str(plan2),
                    "file://" + urllib.parse.quote(str(twin_unpacked / "resources")) + "/", str(fmi2)],
                   check=True, timeout=300)
    a, b, c = (np.frombuffer(f.read_bytes(), dtype="<f8") for f in (linux, win, fmi2))
    assert a.size == b.size == c.size and a.size > 0
    assert np.all(np.isfinite(a))
    assert np.array_equal(a.view(np.uint64), b.view(np.uint64)), f"{fmu.stem}: x86_64-windows differs from x86_64-linux"
    assert np.array_equal(a.view(np.uint64), c.view(np.uint64)), f"{fmu.stem}: FMI 3.0 differs from its FMI 2.0 twin"
