#!/usr/bin/env bash
# Runs every test of the project. On a fresh machine it first installs what the tests need
# (tests/setup.sh).
set -euo pipefail
cd "$(dirname "$0")/.."

# --- What the tests need ----------------------------------------------------------------------
bash tests/setup.sh

# --- Hygiene ---------------------------------------------------------------------------------
echo "== cargo fmt --check"
cargo fmt --all -- --check
echo "== cargo clippy --all-targets -- -D warnings"
cargo clippy --all-targets --quiet -- -D warnings

# --- Build -----------------------------------------------------------------------------------
echo "== cargo build --release (every FMU)"
cargo build --release

# The committed descriptions must be what the build generates.
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
    # Untracked files too: a new description (a new model, a new standard) must be committed.
    if [ -n "$(git status --porcelain -- modelDescription)" ]; then
        git status --short -- modelDescription >&2
        echo "modelDescription/ is stale: commit the files the build regenerated" >&2
        exit 1
    fi
fi

# So must every other generated file: the plants, the geometry, the controller designs and
# the six-DoF systems (docs/regenerate.md).
echo "== mvms regenerate --check"
target/release/mvms regenerate --check

echo "== distribution build (glibc 2.17 baseline, into dist/)"
bash tools/build-dist.sh

echo "== cargo test --release (every crate)"
cargo test --release

# The Rust tests that need the FMUs of the build above or the Python peers of tests/setup.sh
# are named tests/with_fmus_*.rs and tests/with_python_*.rs, and ignored by a plain `cargo
# test`, which so runs without either; here they run.
with_tests=()
for file in tests/with_fmus_*.rs tests/with_python_*.rs; do
    [ -f "$file" ] && with_tests+=(--test "$(basename "$file" .rs)")
done
if [ ${#with_tests[@]} -eq 0 ]; then
    echo "tests/run.sh: no tests/with_*.rs found" >&2
    exit 1
fi
echo "== cargo test --release ${with_tests[*]} -- --ignored"
cargo test --release "${with_tests[@]}" -- --ignored

echo "== Python tests (FMPy, SciPy, libcosim, gcc)"
cd tests/python
# Two workers: the machine has two cores, and the closed-loop runs dominate.
exec ../../target/venv/bin/python -m pytest -q -p no:cacheprovider -n 2 -rA --no-header
