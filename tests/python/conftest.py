"""Set-up shared by every Python test.

A test run extracts hundreds of FMUs (5 MB each) and starts `mvms`, libcosim and Dask processes
that make temporary folders of their own. A process that a test kills on purpose (the Dask
worker) cannot remove its folders, and neither can a test that fails half-way. So each pytest
worker points the system's temporary folder (Python's `tempfile` and, for the processes it
starts, `TMPDIR`) at one folder of its own and removes that folder when it ends: a run leaves
nothing behind in /tmp however it ends, and a machine that runs the tests many times does not
fill its disk.
"""
import os
import pathlib
import shutil
import sys
import tempfile

import pytest

# The tests are grouped in folders by what they protect (README, "Tests"); what they share is in
# support/: the FMPy harness, the FMPy master, the closed forms, edited archives, the plant
# file's reader and the helpers of more than one group.
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent / "support"))


@pytest.fixture(scope="session", autouse=True)
def temporary_folder_of_this_worker():
    folder = tempfile.mkdtemp(prefix="mvms-tests-")
    saved_environment, saved_tempdir = os.environ.get("TMPDIR"), tempfile.tempdir
    os.environ["TMPDIR"] = folder
    tempfile.tempdir = folder
    try:
        yield folder
    finally:
        tempfile.tempdir = saved_tempdir
        if saved_environment is None:
            os.environ.pop("TMPDIR", None)
        else:
            os.environ["TMPDIR"] = saved_environment
        shutil.rmtree(folder, ignore_errors=True)
