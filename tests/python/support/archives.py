"""Copies of FMU and .ssp archives with entries changed, for the tests that hand the master
edited or hostile files."""

import zipfile


def rezip(source, target, edit=None, extra=()):
    """Copies the FMU `source` to `target`, passing each entry's bytes through `edit(name, data)`
    and adding the (name, bytes) of `extra`."""
    with zipfile.ZipFile(source) as zin, zipfile.ZipFile(target, "w", zipfile.ZIP_DEFLATED) as zout:
        for item in zin.infolist():
            data = zin.read(item.filename)
            if edit is not None:
                data = edit(item.filename, data)
            zout.writestr(item, data)
        for name, data in extra:
            zout.writestr(name, data)
    return target
