#!/usr/bin/env bash
# Runs every test of the project. On a fresh machine it first installs what the tests need.
set -euo pipefail
cd "$(dirname "$0")/.."

# The `fmi` crate (the Rust importer in the tests) generates its bindings with bindgen,
# which needs libclang.
if ! ls /usr/lib/llvm-*/lib/libclang*.so* /usr/lib/*/libclang*.so* >/dev/null 2>&1; then
    echo "== installing libclang-dev (for the fmi crate's bindgen)"
    SUDO=""
    [ "$(id -u)" -eq 0 ] || SUDO="sudo"
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq libclang-dev >/dev/null
fi

# The independent peers of the tests: FMPy, NumPy, SciPy, python-control, pytest.
VENV=target/venv
REQUIREMENTS=tests/python/requirements.txt
if [ ! -x "$VENV/bin/python" ]; then
    echo "== creating $VENV"
    mkdir -p target
    python3 -m venv "$VENV"
fi
if ! cmp -s "$REQUIREMENTS" "$VENV/installed-requirements.txt"; then
    echo "== installing $REQUIREMENTS"
    "$VENV/bin/pip" install -q --disable-pip-version-check -r "$REQUIREMENTS"
    cp "$REQUIREMENTS" "$VENV/installed-requirements.txt"
fi

# pyNastran (which needs numpy < 2.4) in a venv of its own.
NASTRAN_VENV=target/venv-nastran
NASTRAN_REQUIREMENTS=tests/python/requirements-nastran.txt
if [ ! -x "$NASTRAN_VENV/bin/python" ]; then
    echo "== creating $NASTRAN_VENV"
    python3 -m venv "$NASTRAN_VENV"
fi
if ! cmp -s "$NASTRAN_REQUIREMENTS" "$NASTRAN_VENV/installed-requirements.txt"; then
    echo "== installing $NASTRAN_REQUIREMENTS"
    "$NASTRAN_VENV/bin/pip" install -q --disable-pip-version-check -r "$NASTRAN_REQUIREMENTS"
    cp "$NASTRAN_REQUIREMENTS" "$NASTRAN_VENV/installed-requirements.txt"
fi

echo "== cargo build --release (every FMU)"
cargo build --release

# The committed descriptions must be what the build generates.
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
    if ! git diff --exit-code --stat -- modelDescription; then
        echo "modelDescription/ is stale: commit the files the build regenerated" >&2
        exit 1
    fi
fi

echo "== cargo test --release"
cargo test --release

echo "== Python tests (FMPy, SciPy)"
cd tests/python
# Two workers: the machine has two cores, and the closed-loop runs dominate.
exec ../../$VENV/bin/python -m pytest -q -p no:cacheprovider -n 2 -rA --no-header
