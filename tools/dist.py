"""Packages and merges the FMUs of other builds, with Python's standard library only.

    python3 tools/dist.py package --library linux64=LIB [--library win64=DLL ...] --source fmu --output dist
        Each <id>.fmu and <name>.ssp of --source, with the binary of each PLATFORM=LIB put in
        binaries/PLATFORM/ (the host build's replaced, another platform's added), written to
        --output; the headers of --source/include are copied beside them.

    python3 tools/dist.py merge A.fmu B.fmu [...] --output C.fmu
        One FMU with the binaries/ folders of all the inputs (for example linux64 from this
        machine, win64 and darwin64 from `cargo build --release` on those systems). The inputs
        must be the same FMU: identical modelDescription.xml (so the same GUID) and identical
        resources; a platform that two inputs carry must hold the same bytes. .ssp files merge
        the same way, FMU by FMU.

Every archive is written to a temporary file and renamed, so a failure leaves no half-written
FMU; entries carry a fixed timestamp, so the same inputs give the same bytes.
"""

import argparse
import io
import os
import pathlib
import shutil
import sys
import tempfile
import zipfile

FIXED_TIME = (1980, 1, 1, 0, 0, 0)
LIBRARY_SUFFIX = {"linux64": ".so", "linux32": ".so", "win64": ".dll", "win32": ".dll", "darwin64": ".dylib"}


class DistError(Exception):
    pass


def read_entries(data, name):
    """The (name, bytes) entries of a zip archive held in `data`."""
    try:
        with zipfile.ZipFile(io.BytesIO(data)) as archive:
            return [(info.filename, archive.read(info)) for info in archive.infolist() if not info.is_dir()]
    except zipfile.BadZipFile as e:
        raise DistError(f"{name}: not a zip archive ({e})") from None


def archive_bytes(entries):
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w") as archive:
        for name, content in entries:
            info = zipfile.ZipInfo(name, date_time=FIXED_TIME)
            info.compress_type = zipfile.ZIP_DEFLATED
            executable = name.startswith("binaries/")
            info.external_attr = ((0o755 if executable else 0o644) | 0o100000) << 16
            archive.writestr(info, content)
    return buffer.getvalue()


def write_atomically(path, content):
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".partial")
    try:
        with os.fdopen(handle, "wb") as out:
            out.write(content)
        os.chmod(temporary, 0o644)
        os.replace(temporary, path)
    except BaseException:
        pathlib.Path(temporary).unlink(missing_ok=True)
        raise


def identifier_of(entries, name):
    for entry, _ in entries:
        parts = entry.split("/")
        if len(parts) == 3 and parts[0] == "binaries" and parts[2]:
            return pathlib.Path(parts[2]).stem
    raise DistError(f"{name}: no binaries/<platform>/<id> entry")


def with_libraries(fmu_bytes, name, libraries):
    """The FMU with binaries/<platform>/<id><suffix> set to each (platform: bytes) of
    `libraries`: a platform it has keeps its place, another is added last."""
    entries = dict(read_entries(fmu_bytes, name))
    identifier = identifier_of(list(entries.items()), name)
    for platform, library in libraries.items():
        entries[f"binaries/{platform}/{identifier}{LIBRARY_SUFFIX[platform]}"] = library
    return archive_bytes(list(entries.items()))


def platform_libraries(pairs):
    """`PLATFORM=PATH` pairs: the bytes of each platform's library."""
    libraries = {}
    for pair in pairs:
        platform, _, path = pair.partition("=")
        if platform not in LIBRARY_SUFFIX or not path:
            raise DistError(f"--library {pair}: expected PLATFORM=PATH, PLATFORM one of {', '.join(sorted(LIBRARY_SUFFIX))}")
        if platform in libraries:
            raise DistError(f"--library {pair}: a second library for {platform}")
        libraries[platform] = pathlib.Path(path).read_bytes()
    return libraries


def package(arguments):
    libraries = platform_libraries(arguments.library)
    source, output = pathlib.Path(arguments.source), pathlib.Path(arguments.output)
    fmus = sorted(source.glob("*.fmu"))
    if not fmus:
        raise DistError(f"{source}: no FMU (run `cargo build --release` first)")
    for fmu in fmus:
        write_atomically(output / fmu.name, with_libraries(fmu.read_bytes(), str(fmu), libraries))
    for ssp in sorted(source.glob("*.ssp")):
        entries = read_entries(ssp.read_bytes(), str(ssp))
        rewritten = [(n, with_libraries(c, f"{ssp}:{n}", libraries) if n.endswith(".fmu") else c) for n, c in entries]
        write_atomically(output / ssp.name, archive_bytes(rewritten))
    headers = source / "include"
    if headers.is_dir():
        (output / "include").mkdir(parents=True, exist_ok=True)
        for header in sorted(headers.glob("*.h")):
            shutil.copyfile(header, output / "include" / header.name)
    platforms = ", ".join(f"binaries/{p}" for p in libraries)
    print(f"{len(fmus)} FMUs with {platforms} in {output}/")


def merged_fmu(parts):
    """parts: (name, bytes) of the same FMU built on several platforms."""
    merged, origin = {}, {}
    for name, data in parts:
        for entry, content in read_entries(data, name):
            if entry in merged and merged[entry] != content:
                what = "binary" if entry.startswith("binaries/") else "entry"
                raise DistError(f"{name}: its {what} {entry} differs from the one in {origin[entry]}: these are not builds of the same FMU")
            if entry not in merged:
                merged[entry], origin[entry] = content, name
    first_entries = {e for e, _ in read_entries(parts[0][1], parts[0][0]) if not e.startswith("binaries/")}
    for name, data in parts[1:]:
        entries = {e for e, _ in read_entries(data, name) if not e.startswith("binaries/")}
        if entries != first_entries:
            raise DistError(f"{name}: its files other than binaries/ ({sorted(entries ^ first_entries)}) differ from {parts[0][0]}'s")
    return archive_bytes(sorted(merged.items()))


def merge(arguments):
    inputs = [pathlib.Path(p) for p in arguments.inputs]
    if len(inputs) < 2:
        raise DistError("merge takes two or more FMUs (or .ssp files)")
    parts = [(str(p), p.read_bytes()) for p in inputs]
    if all(p.suffix == ".ssp" for p in inputs):
        structures = [(name, dict(read_entries(data, name))) for name, data in parts]
        names = set(structures[0][1])
        for name, entries in structures[1:]:
            if set(entries) != names:
                raise DistError(f"{name}: holds other files than {structures[0][0]}")
        result = []
        for entry in sorted(names):
            contents = [(f"{name}:{entry}", entries[entry]) for name, entries in structures]
            if entry.endswith(".fmu"):
                result.append((entry, merged_fmu(contents)))
            elif any(c != contents[0][1] for _, c in contents):
                raise DistError(f"{contents[0][0]} and the others differ in {entry}")
            else:
                result.append((entry, contents[0][1]))
        write_atomically(arguments.output, archive_bytes(result))
    elif all(p.suffix == ".fmu" for p in inputs):
        write_atomically(arguments.output, merged_fmu(parts))
    else:
        raise DistError("merge takes either FMUs or .ssp files, not both")
    print(f"{arguments.output}: merged from {len(inputs)} builds")


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    commands = parser.add_subparsers(dest="command", required=True)
    p = commands.add_parser("package")
    p.add_argument("--library", required=True, action="append", metavar="PLATFORM=PATH")
    p.add_argument("--source", default="fmu")
    p.add_argument("--output", default="dist")
    m = commands.add_parser("merge")
    m.add_argument("inputs", nargs="+")
    m.add_argument("--output", required=True)
    arguments = parser.parse_args(argv)
    try:
        (package if arguments.command == "package" else merge)(arguments)
    except (DistError, OSError) as e:
        print(f"tools/dist.py: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
