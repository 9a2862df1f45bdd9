#!/usr/bin/env bash
# The distribution build: the same FMUs and system structures as `cargo build --release`, each
# FMU with two binaries, into dist/:
#   binaries/linux64/<id>.so   linked against glibc 2.17's symbol versions (RHEL/CentOS 7 and
#                              later, so every enterprise Linux that test benches still run)
#   binaries/win64/<id>.dll    for 64-bit Windows 10 and later (Simulink, LabVIEW), built here
#                              with MinGW-w64
#   dist/<id>.fmu, dist/<name>.ssp, dist/include/<id>.h, dist/mvms.exe (the command for Windows)
# `cargo build --release` stays the build for the machine it runs on. On a fresh machine this
# script first installs its toolchains: zig and cargo-zigbuild (pinned Python wheels, into
# target/venv-dist) for linux64; Debian's Rust (rustc-web, cargo-web: a second compiler beside
# rustup's, which stays first on PATH), its standard library's source (rust-web-src, which
# -Zbuild-std compiles for the Windows target) and the MinGW-w64 linker for win64.
set -euo pipefail
cd "$(dirname "$0")/.."

# --- win64's toolchain: Debian packages, each asked for exactly -------------------------------
WINDOWS_PACKAGES=(rustc-web cargo-web rust-web-src gcc-mingw-w64-x86-64 binutils-mingw-w64-x86-64)
package_installed() {
    [ "$(dpkg-query -W -f='${db:Status-Status}' "$1" 2>/dev/null)" = "installed" ]
}
missing=()
for package in "${WINDOWS_PACKAGES[@]}"; do
    package_installed "$package" || missing+=("$package")
done
if [ ${#missing[@]} -gt 0 ]; then
    echo "== installing Debian packages: ${missing[*]}"
    sudo=""
    [ "$(id -u)" -eq 0 ] || sudo="sudo"
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
for package in "${WINDOWS_PACKAGES[@]}"; do
    if ! package_installed "$package"; then
        echo "tools/build-dist.sh: the Debian package $package is still not installed after the install step" >&2
        exit 1
    fi
done
# Debian's compiler, by its package's path: rustup's `cargo` and `rustc` come first on PATH.
DEBIAN_CARGO=/usr/bin/cargo
DEBIAN_RUSTC=/usr/bin/rustc
for tool in "$DEBIAN_CARGO" "$DEBIAN_RUSTC" x86_64-w64-mingw32-gcc x86_64-w64-mingw32-objdump; do
    if ! command -v "$tool" >/dev/null; then
        echo "tools/build-dist.sh: $tool is missing although its package is installed" >&2
        exit 1
    fi
done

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
    cargo zigbuild --release --package mvms-fmu --lib --target "$TARGET.$GLIBC" --target-dir target/dist-build
LIBRARY="target/dist-build/$TARGET/release/libmvms.so"

# The symbol versions the binary asks for: none may be newer than the baseline.
newest=$(objdump -T "$LIBRARY" | grep -o 'GLIBC_[0-9][0-9.]*' | sed 's/GLIBC_//' | sort -V | tail -1)
if [ "$(printf '%s\n%s\n' "$newest" "$GLIBC" | sort -V | tail -1)" != "$GLIBC" ]; then
    echo "tools/build-dist.sh: $LIBRARY needs GLIBC_$newest, newer than the $GLIBC baseline" >&2
    exit 1
fi
echo "== $LIBRARY: newest glibc symbol version $newest (baseline $GLIBC)"

# --- win64 ------------------------------------------------------------------------------------
# Debian's rustc ships no standard library for Windows: -Zbuild-std compiles it from
# rust-web-src (RUSTC_BOOTSTRAP lets a stable compiler take the flag). The profile unwinds, so
# panic_unwind. Everything lands in target/win-build, which a rerun reuses.
WINDOWS=x86_64-pc-windows-gnu
windows_build() {
    env RUSTC_BOOTSTRAP=1 RUSTC="$DEBIAN_RUSTC" MVMS_SKIP_PACKAGING=1 \
        CARGO_TARGET_X86_64_PC_WINDOWS_GNU_LINKER=x86_64-w64-mingw32-gcc \
        CC_x86_64_pc_windows_gnu=x86_64-w64-mingw32-gcc AR_x86_64_pc_windows_gnu=x86_64-w64-mingw32-ar \
        "$DEBIAN_CARGO" build --release --target "$WINDOWS" -Zbuild-std=std,panic_unwind \
        --target-dir target/win-build "$@"
}
# The two builds are of two packages (the FMU library, the command line), and each leaves its own
# mvms.dll in the same folder: each output is taken as soon as its build ends.
STAGE=target/win-build/stage
mkdir -p "$STAGE"
DLL="$STAGE/mvms.dll"
EXE="$STAGE/mvms.exe"
echo "== $("$DEBIAN_RUSTC" --version): cargo build --lib --target $WINDOWS"
windows_build --package mvms-fmu --lib
cp "target/win-build/$WINDOWS/release/mvms.dll" "$DLL"
echo "== cargo build --bin mvms --target $WINDOWS (the command line for Windows)"
windows_build --package mvms-cli --bin mvms
cp "target/win-build/$WINDOWS/release/mvms.exe" "$EXE"

# Each Windows binary is stripped and imports only DLLs that ship with Windows 10: a DLL of
# MinGW's runtime (libgcc_s_seh-1, libwinpthread-1, libstdc++-6) would be missing on a user's
# machine, and the FMU would not load.
ALLOWED_DLLS="kernel32.dll ntdll.dll msvcrt.dll userenv.dll ws2_32.dll bcryptprimitives.dll advapi32.dll \
bcrypt.dll ole32.dll oleaut32.dll shell32.dll user32.dll secur32.dll crypt32.dll"
for binary in "$DLL" "$EXE"; do
    x86_64-w64-mingw32-strip "$binary"
    if x86_64-w64-mingw32-objdump -h "$binary" | grep -q '\.debug_'; then
        echo "tools/build-dist.sh: $binary still carries debug sections after stripping" >&2
        exit 1
    fi
    imports=$(x86_64-w64-mingw32-objdump -p "$binary" | sed -n 's/^\s*DLL Name: //p' | tr 'A-Z' 'a-z' | sort -u)
    for dll in $imports; do
        # The API sets (api-ms-win-*) are Windows' own names for its system DLLs.
        case "$dll" in api-ms-win-*) continue ;; esac
        case " $ALLOWED_DLLS " in
            *" $dll "*) ;;
            *) echo "tools/build-dist.sh: $binary imports $dll, which Windows does not ship" >&2; exit 1 ;;
        esac
    done
    echo "== $binary: $(stat -c %s "$binary") bytes, imports $(echo $imports | tr ' ' ',')"
done

target/release/mvms dist package --library "linux64=$LIBRARY" --library "win64=$DLL" --source fmu --output dist
cp "$EXE" dist/mvms.exe.partial
mv dist/mvms.exe.partial dist/mvms.exe
