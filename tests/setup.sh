#!/usr/bin/env bash
# Installs what the tests need, on a fresh machine or after a change of the pins:
#   bash tests/setup.sh           everything
#   bash tests/setup.sh debian    the Debian packages only
#   bash tests/setup.sh python    the Python venvs only
# Every step decides by asking exactly for what it installs (the package manager for a Debian
# package, the installed distributions for a Python pin), never by a file glob: a glob that
# happened to match another library (libclang-cpp for libclang) is how the test command once
# skipped an install on a fresh machine. After installing, each step checks again and fails
# loudly, naming what is still missing.
set -euo pipefail
cd "$(dirname "$0")/.."

# libclang-dev: the `fmi` crate (the independent Rust importer of the tests) generates its
#   bindings with bindgen, which loads libclang.so at build time.
# binutils: objdump, which checks the glibc symbol versions of the distribution build.
# gcc, g++: the C and C++ programs that drive the FMUs through the generated headers.
# chromium, chromium-driver: the headless browser that opens `mvms campaign report`'s page.
DEBIAN_PACKAGES=(libclang-dev binutils gcc g++ chromium chromium-driver)
# wine, gcc-mingw-w64-x86-64, binutils-mingw-w64-x86-64: the win64 FMUs and mvms.exe run under
#   wine, driven by a C program that MinGW compiles (tests/python/distribution/test_windows.py); without
#   their recommendations (wine's would pull the 32-bit half, which no test uses).
LEAN_DEBIAN_PACKAGES=(wine wine64 gcc-mingw-w64-x86-64 binutils-mingw-w64-x86-64)

debian_package_installed() {
    [ "$(dpkg-query -W -f='${db:Status-Status}' "$1" 2>/dev/null)" = "installed" ]
}

install_debian_packages() {
    local missing=() lean=() package
    for package in "${DEBIAN_PACKAGES[@]}"; do
        debian_package_installed "$package" || missing+=("$package")
    done
    for package in "${LEAN_DEBIAN_PACKAGES[@]}"; do
        debian_package_installed "$package" || lean+=("$package")
    done
    if [ ${#missing[@]} -gt 0 ] || [ ${#lean[@]} -gt 0 ]; then
        echo "== installing Debian packages: ${missing[*]} ${lean[*]}"
        local sudo=""
        [ "$(id -u)" -eq 0 ] || sudo="sudo"
        $sudo apt-get update -qq
        if [ ${#missing[@]} -gt 0 ]; then
            DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}" >/dev/null
        fi
        if [ ${#lean[@]} -gt 0 ]; then
            DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${lean[@]}" >/dev/null
        fi
    fi
    for package in "${DEBIAN_PACKAGES[@]}" "${LEAN_DEBIAN_PACKAGES[@]}"; do
        if ! debian_package_installed "$package"; then
            echo "tests/setup.sh: the Debian package $package is still not installed after the install step" >&2
            exit 1
        fi
    done
    # What bindgen (clang-sys) loads is libclang.so or libclang-<version>.so, never libclang-cpp.
    if ! compgen -G "/usr/lib/llvm-*/lib/libclang.so" >/dev/null \
        && ! compgen -G "/usr/lib/*/libclang-[0-9]*.so" >/dev/null; then
        echo "tests/setup.sh: libclang-dev is installed, but no libclang.so that bindgen can load was found" >&2
        exit 1
    fi
}

# A venv that holds exactly the pins of a requirements file: tests/python/requirements.py says
# which pins are missing or at another version, and pip installs only then.
ensure_venv() {
    local venv=$1 requirements=$2
    if [ ! -x "$venv/bin/python" ]; then
        echo "== creating $venv"
        mkdir -p "$(dirname "$venv")"
        python3 -m venv "$venv"
    fi
    if ! "$venv/bin/python" tests/python/requirements.py "$requirements" >/dev/null; then
        echo "== installing $requirements into $venv"
        "$venv/bin/pip" install -q --disable-pip-version-check -r "$requirements"
    fi
    # Fails loudly, naming each pin, when the install did not bring what the file asks for.
    "$venv/bin/python" tests/python/requirements.py "$requirements"
}

# The project's own Python package (python/, `mvms-campaign`), installed editable so that the
# venv runs this checkout's code; asked by importing it and comparing where it comes from.
ensure_project_package() {
    local venv=$1 check='import pathlib, sys, mvms_campaign; sys.exit(pathlib.Path(mvms_campaign.__file__).resolve().parent != pathlib.Path("python/mvms_campaign").resolve())'
    if ! "$venv/bin/python" -c "$check" 2>/dev/null || [ ! -x "$venv/bin/mvms-campaign" ]; then
        echo "== installing python/ (mvms-campaign) into $venv"
        "$venv/bin/pip" install -q --disable-pip-version-check --no-deps -e ./python
    fi
    if ! "$venv/bin/python" -c "$check" || [ ! -x "$venv/bin/mvms-campaign" ]; then
        echo "tests/setup.sh: python/ (mvms-campaign) is not installed from this checkout in $venv" >&2
        exit 1
    fi
}

install_python_venvs() {
    # The independent peers of the tests: FMPy, NumPy, SciPy, python-control, libcosim, pytest.
    ensure_venv target/venv tests/python/requirements.txt
    ensure_project_package target/venv
    # pyNastran (which needs numpy < 2.4) in a venv of its own.
    ensure_venv target/venv-nastran tests/python/requirements-nastran.txt
}

case "${1:-all}" in
    debian) install_debian_packages ;;
    python) install_python_venvs ;;
    all) install_debian_packages; install_python_venvs ;;
    *) echo "usage: bash tests/setup.sh [debian|python]" >&2; exit 2 ;;
esac
