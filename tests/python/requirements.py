"""Says whether this Python holds exactly the pins of a requirements file.

`python requirements.py FILE` exits 0 when every `name==version` line of FILE is installed at
that version, and otherwise prints each pin that is missing or at another version and exits 1.
tests/setup.sh runs it before pip (to decide whether to install) and after (to fail loudly when
the install did not bring what the file asks for). Only the standard library is used, since it
runs in a venv that may still be empty.
"""

import importlib.metadata
import re
import sys


def pins(path):
    """The (name, version) pins of a requirements file; anything else is an error."""
    result = []
    with open(path, encoding="utf-8") as lines:
        for number, line in enumerate(lines, 1):
            text = line.split("#", 1)[0].strip()
            if not text:
                continue
            match = re.fullmatch(r"([A-Za-z0-9][A-Za-z0-9._-]*)==([A-Za-z0-9.+!-]+)", text)
            if not match:
                raise SystemExit(f"{path}:{number}: '{text}' is not a name==version pin")
            result.append((match.group(1), match.group(2)))
    return result


def problems(path):
    found = []
    for name, version in pins(path):
        try:
            installed = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            found.append(f"{name}=={version}: not installed")
            continue
        if installed != version:
            found.append(f"{name}=={version}: version {installed} is installed")
    return found


if __name__ == "__main__":
    if len(sys.argv) != 2:
        raise SystemExit("usage: python requirements.py REQUIREMENTS_FILE")
    missing = problems(sys.argv[1])
    for line in missing:
        print(f"{sys.argv[1]}: {line}", file=sys.stderr)
    sys.exit(1 if missing else 0)
