"""The test command's set-up (tests/setup.sh, tests/python/requirements.py) decides by asking
exactly for what it installs, and fails loudly when an install did not bring it. The package
manager is replaced here by stand-ins on PATH, so that the checks run without touching the
machine."""

import importlib.metadata
import os
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[3]


def stand_in(directory, name, body):
    path = directory / name
    path.write_text("#!/usr/bin/env bash\n" + body)
    path.chmod(0o755)


def run_setup(tmp_path, installed):
    """tests/setup.sh debian with a dpkg-query that reports `installed` packages as installed
    (and every other as not), and an apt-get that only records how it was called."""
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    log = tmp_path / "apt-get.log"
    cases = "\n".join(f'    {name}) echo -n installed ;;' for name in installed)
    stand_in(bin_dir, "dpkg-query", f'for last; do :; done\ncase "$last" in\n{cases}\n    *) echo -n not-installed ;;\nesac\n')
    stand_in(bin_dir, "apt-get", f'echo "$@" >> {log}\n')
    stand_in(bin_dir, "sudo", '"$@"\n')
    environment = dict(os.environ, PATH=f"{bin_dir}:{os.environ['PATH']}")
    done = subprocess.run(["bash", str(ROOT / "tests" / "setup.sh"), "debian"], capture_output=True, text=True,
                          env=environment, timeout=60)
    return done, (log.read_text() if log.exists() else "")


# The packages installed without their recommendations (tests/setup.sh, LEAN_DEBIAN_PACKAGES).
LEAN = ["wine", "wine64", "gcc-mingw-w64-x86-64", "binutils-mingw-w64-x86-64"]


def test_a_debian_package_that_is_not_installed_is_installed_whatever_files_lie_around(tmp_path):
    """The defect of the old glob: libclang-cpp.so.14 on a fresh machine passed for libclang,
    and libclang-dev was never installed. The package manager is asked instead; when even the
    install leaves the package missing, the set-up stops and names it."""
    done, apt_calls = run_setup(tmp_path, installed=["binutils", "gcc", "g++", "chromium", "chromium-driver", *LEAN])
    assert "install -y -qq libclang-dev" in apt_calls, apt_calls
    assert done.returncode == 1
    assert "the Debian package libclang-dev is still not installed" in done.stderr, done.stderr


def test_installed_debian_packages_are_not_installed_again(tmp_path):
    done, apt_calls = run_setup(tmp_path, installed=["libclang-dev", "binutils", "gcc", "g++", "chromium",
                                                     "chromium-driver", *LEAN])
    assert apt_calls == ""
    # This machine's own libclang.so (libclang-dev was installed by the real set-up) is found.
    assert done.returncode == 0, done.stderr


def test_wine_and_mingw_are_installed_without_their_recommendations(tmp_path):
    """wine recommends its 32-bit half, which no test uses: the lean packages go in an install
    of their own, with --no-install-recommends, and are checked like the others."""
    done, apt_calls = run_setup(tmp_path, installed=["libclang-dev", "binutils", "gcc", "g++", "chromium",
                                                     "chromium-driver", "wine64"])
    assert "install -y -qq --no-install-recommends wine gcc-mingw-w64-x86-64 binutils-mingw-w64-x86-64" in apt_calls, apt_calls
    assert done.returncode == 1
    assert "the Debian package wine is still not installed" in done.stderr, done.stderr


def check_pins(tmp_path, lines):
    requirements = tmp_path / "requirements.txt"
    requirements.write_text("\n".join(lines) + "\n")
    return subprocess.run([sys.executable, str(ROOT / "tests" / "python" / "requirements.py"), str(requirements)],
                          capture_output=True, text=True)


def test_the_pin_checker_names_every_missing_or_other_version(tmp_path):
    pytest_version = importlib.metadata.version("pytest")
    done = check_pins(tmp_path, ["# a comment", f"pytest=={pytest_version}", "numpy==0.0.1", "no-such-distribution-here==1.0"])
    assert done.returncode == 1
    assert "numpy==0.0.1: version" in done.stderr and "is installed" in done.stderr
    assert "no-such-distribution-here==1.0: not installed" in done.stderr
    assert "pytest==" not in done.stderr
    assert check_pins(tmp_path, [f"pytest=={pytest_version}"]).returncode == 0


def test_the_pin_checker_refuses_what_is_not_an_exact_pin(tmp_path):
    done = check_pins(tmp_path, ["numpy>=2"])
    assert done.returncode != 0
    assert "requirements.txt:1: 'numpy>=2' is not a name==version pin" in done.stderr
