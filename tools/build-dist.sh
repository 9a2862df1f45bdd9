#!/usr/bin/env bash
# The distribution build: the same FMUs and system structures as `cargo build --release`, with
# a binary linked against glibc 2.17's symbol versions (RHEL/CentOS 7 and later, so every
# enterprise Linux that test benches and clusters still run), into dist/:
#   dist/<id>.fmu, dist/<name>.ssp, dist/include/<id>.h
# `cargo build --release` stays the build for the machine it runs on. On a fresh machine this
# script first installs its toolchain (zig and cargo-zigbuild, as pinned Python wheels) into
# target/venv-dist.
set -euo pipefail
cd "$(dirname "$0")/.."

GLIBC=2.17
TARGET=x86_64-unknown-linux-gnu
VENV=target/venv-dist
REQUIREMENTS=tools/requirements-dist.txt

if [ ! -x "$VENV/bin/python" ]; then
    echo "== creating $VENV"
    mkdir -p target
    python3 -m venv "$VENV"
fi
if ! "$VENV/bin/python" tests/python/requirements.py "$REQUIREMENTS" >/dev/null; then
    echo "== installing $REQUIREMENTS into $VENV"
    "$VENV/bin/pip" install -q --disable-pip-version-check -r "$REQUIREMENTS"
fi
"$VENV/bin/python" tests/python/requirements.py "$REQUIREMENTS"

# The host build packages the FMUs and writes their descriptions and headers; the portable
# binary then takes the place of the host's in each of them.
cargo build --release
echo "== cargo zigbuild --lib --target $TARGET.$GLIBC"
PATH="$PWD/$VENV/bin:$PATH" MVMS_SKIP_PACKAGING=1 \
    cargo zigbuild --release --lib --no-default-features --target "$TARGET.$GLIBC" --target-dir target/dist-build
LIBRARY="target/dist-build/$TARGET/release/libmvms.so"

# The symbol versions the binary asks for: none may be newer than the baseline.
newest=$(objdump -T "$LIBRARY" | grep -o 'GLIBC_[0-9][0-9.]*' | sed 's/GLIBC_//' | sort -V | tail -1)
if [ "$(printf '%s\n%s\n' "$newest" "$GLIBC" | sort -V | tail -1)" != "$GLIBC" ]; then
    echo "tools/build-dist.sh: $LIBRARY needs GLIBC_$newest, newer than the $GLIBC baseline" >&2
    exit 1
fi
echo "== $LIBRARY: newest glibc symbol version $newest (baseline $GLIBC)"

python3 tools/dist.py package --library "$LIBRARY" --platform linux64 --source fmu --output dist
