"""The distribution build (tools/build-dist.sh, run by the test command before the tests):
dist/ holds the same FMUs and system structures as fmu/, with a linux64 binary that loads on
glibc 2.17 and later, and behaves bit for bit as the host build's; the shipped binaries are
stripped; and `mvms dist merge` merges the builds of several platforms into one FMU. The win64
binaries are tested under wine (test_windows.py)."""

import pathlib
import re
import subprocess
import zipfile

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

from harness import FMU_DIR, ROOT

DIST = ROOT / "dist"
FMUS = sorted(FMU_DIR.glob("*.fmu"))
BASELINE = (2, 17)


def binary_of(fmu, tmp_path):
    with zipfile.ZipFile(fmu) as archive:
        (name,) = [n for n in archive.namelist() if n.startswith("binaries/linux64/")]
        target = tmp_path / pathlib.Path(name).name
        target.write_bytes(archive.read(name))
    return target


def newest_glibc(binary):
    dynamic = subprocess.run(["objdump", "-T", str(binary)], capture_output=True, text=True, check=True).stdout
    versions = {tuple(int(x) for x in v.split(".")) for v in re.findall(r"GLIBC_(\d+(?:\.\d+)+)", dynamic)}
    assert versions, "no glibc symbol versions found: is it a dynamic library?"
    return max(versions)


def test_dist_holds_every_fmu_and_system_structure():
    assert sorted(p.name for p in DIST.glob("*.fmu")) == [p.name for p in FMUS]
    assert sorted(p.name for p in DIST.glob("*.ssp")) == sorted(p.name for p in FMU_DIR.glob("*.ssp"))
    assert sorted(p.name for p in (DIST / "include").glob("*.h")) == sorted(p.name for p in (FMU_DIR / "include").glob("*.h"))


@pytest.mark.parametrize("path", FMUS, ids=lambda p: p.stem)
def test_portable_fmu_needs_at_most_glibc_2_17_and_validates(path, tmp_path):
    portable = DIST / path.name
    newest = newest_glibc(binary_of(portable, tmp_path))
    assert newest <= BASELINE, f"{portable.name} needs GLIBC_{'.'.join(map(str, newest))}"
    assert validate_fmu(str(portable)) == []
    # Everything but the binaries is the host build's; the distribution adds win64's.
    with zipfile.ZipFile(path) as host, zipfile.ZipFile(portable) as dist:
        assert sorted(host.namelist() + [f"binaries/win64/{path.stem}.dll"]) == sorted(dist.namelist())
        for name in host.namelist():
            if not name.startswith("binaries/"):
                assert host.read(name) == dist.read(name), name


@pytest.mark.parametrize("path", FMUS, ids=lambda p: p.stem)
def test_shipped_binaries_are_stripped(path, tmp_path):
    """Both builds' binaries carry no symbol table and no debug info (only the dynamic symbols
    an importer loads)."""
    for fmu in (path, DIST / path.name):
        binary = binary_of(fmu, tmp_path)
        sections = subprocess.run(["objdump", "-h", str(binary)], capture_output=True, text=True, check=True).stdout
        assert ".symtab" not in sections and ".debug_info" not in sections, f"{fmu} is not stripped"
        # A stripped library is a few MB (5.0 MB since it exports FMI 3.0's functions beside FMI
        # 2.0's); one with its symbols and debug info is several times that.
        assert binary.stat().st_size < 6_000_000, f"{fmu}: {binary.stat().st_size} bytes"


@pytest.mark.parametrize("identifier,inputs", [
    ("Mvms2Dof", {"f_c1": 1.0, "a0": 0.1}), ("MvmsCB", {"e_ACT_VB_L_-X-Y": 1.0, "a0_z": 0.1}),
    ("GroundNoise", {}), ("IutDisturbance", {"harmonic": True}), ("HinfController", {"d_meas": 1e-6}),
])
def test_portable_fmu_gives_the_host_builds_bits(identifier, inputs):
    results = [simulate_fmu(str(directory / f"{identifier}.fmu"), stop_time=0.5, step_size=1e-4, output_interval=1e-4,
                            start_values=inputs) for directory in (FMU_DIR, DIST)]
    for name in results[0].dtype.names:
        assert np.array_equal(results[0][name], results[1][name]), name


def test_portable_ssp_carries_the_portable_fmus():
    for ssp in DIST.glob("*.ssp"):
        with zipfile.ZipFile(ssp) as archive:
            for name in archive.namelist():
                if name.endswith(".fmu"):
                    assert archive.read(name) == (DIST / pathlib.Path(name).name).read_bytes(), f"{ssp.name}: {name}"


def run_merge(*arguments):
    return subprocess.run([str(ROOT / "target" / "release" / "mvms"), "dist", "merge", *map(str, arguments)],
                          capture_output=True, text=True)


def as_other_platform(fmu, target, platform, suffix):
    """A copy of `fmu` as another platform's build would make it: the same description and
    resources, the binary under binaries/<platform>/."""
    with zipfile.ZipFile(fmu) as source, zipfile.ZipFile(target, "w") as out:
        for name in source.namelist():
            content = source.read(name)
            if name.startswith("binaries/linux64/"):
                name = f"binaries/{platform}/{pathlib.Path(name).stem}{suffix}"
                content = b"MZ not really a DLL " + content[:64]
            out.writestr(name, content)


def test_merge_joins_the_platforms_of_one_fmu_and_refuses_another_fmu(tmp_path):
    host = FMU_DIR / "Mvms2Dof.fmu"
    windows = tmp_path / "windows" / "Mvms2Dof.fmu"
    windows.parent.mkdir()
    as_other_platform(host, windows, "win64", ".dll")
    merged = tmp_path / "Mvms2Dof.fmu"
    done = run_merge(host, windows, "--output", merged)
    assert done.returncode == 0, done.stderr
    with zipfile.ZipFile(merged) as archive, zipfile.ZipFile(host) as original:
        names = set(archive.namelist())
        assert {"binaries/linux64/Mvms2Dof.so", "binaries/win64/Mvms2Dof.dll"} <= names
        assert archive.read("modelDescription.xml") == original.read("modelDescription.xml")
        assert archive.read("binaries/linux64/Mvms2Dof.so") == original.read("binaries/linux64/Mvms2Dof.so")
    # The merged FMU still runs here, and validates.
    assert validate_fmu(str(merged)) == []
    simulate_fmu(str(merged), stop_time=0.01, step_size=1e-4)
    # Another FMU's build is refused by name, and nothing is written.
    other = tmp_path / "other.fmu"
    as_other_platform(FMU_DIR / "Seismometer.fmu", other, "win64", ".dll")
    refused = tmp_path / "refused.fmu"
    done = run_merge(host, other, "--output", refused)
    assert done.returncode == 1
    assert "modelDescription.xml differs" in done.stderr, done.stderr
    assert not refused.exists() and not list(tmp_path.glob(".refused.fmu.*"))


# --- The FMI 3.0 twins: dist/fmi3/ ---------------------------------------------------------------

FMI3_FMUS = sorted((FMU_DIR / "fmi3").glob("*.fmu"))


def test_dist_holds_every_fmi3_twin_and_its_header():
    assert FMI3_FMUS
    assert sorted(p.name for p in (DIST / "fmi3").glob("*.fmu")) == [p.name for p in FMI3_FMUS]
    assert sorted(p.name for p in (DIST / "include" / "fmi3").glob("*.h")) == sorted(
        p.name for p in (FMU_DIR / "include" / "fmi3").glob("*.h"))


@pytest.mark.parametrize("path", FMI3_FMUS, ids=lambda p: p.stem)
def test_portable_fmi3_fmu_carries_its_fmi2_twins_libraries_under_the_platform_tuples(path):
    """The same two libraries as the FMI 2.0 twin in dist/, under FMI 3.0's folder names; every
    other entry the host build's; and FMPy validates it."""
    portable = DIST / "fmi3" / path.name
    assert validate_fmu(str(portable)) == []
    identifier = path.stem
    with zipfile.ZipFile(path) as host, zipfile.ZipFile(portable) as dist, zipfile.ZipFile(DIST / path.name) as twin:
        expected = sorted(host.namelist() + [f"binaries/x86_64-windows/{identifier}.dll"])
        assert sorted(dist.namelist()) == expected
        for name in host.namelist():
            if not name.startswith("binaries/"):
                assert host.read(name) == dist.read(name), name
        assert dist.read(f"binaries/x86_64-linux/{identifier}.so") == twin.read(f"binaries/linux64/{identifier}.so")
        assert dist.read(f"binaries/x86_64-windows/{identifier}.dll") == twin.read(f"binaries/win64/{identifier}.dll")


def test_portable_fmi3_fmu_gives_the_host_builds_bits():
    inputs = {"e_ACT_VB_L_-X-Y": 1.0, "a0_z": 0.1}
    results = [simulate_fmu(str(directory / "MvmsCB.fmu"), stop_time=0.05, step_size=1e-4, output_interval=1e-4,
                            start_values=inputs) for directory in (FMU_DIR / "fmi3", DIST / "fmi3")]
    for name in results[0].dtype.names:
        assert np.array_equal(results[0][name], results[1][name]), name
