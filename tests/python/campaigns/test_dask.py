"""`mvms-campaign` (python/mvms_campaign) on a real Dask cluster: a scheduler and two workers
started here as processes on 127.0.0.1, each worker in a working folder of its own; one worker
is killed in the middle of the run. The database must hold what `mvms campaign run` writes on
one machine, bit for bit (every column but the wall time)."""
import json
import os
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import pytest

from campaign_files import MVMS, assert_same_as_a_clean_run, campaign_file

VENV = Path(sys.executable).parent
DASK = str(VENV / "dask")
CLIENT = str(VENV / "mvms-campaign")


def wait_for(condition, what, timeout=120):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if condition():
            return
        time.sleep(0.05)
    raise AssertionError(f"timed out waiting for {what}")


def count_cases(database):
    if not database.exists():
        return 0
    try:
        with sqlite3.connect(database, timeout=1) as db:
            return db.execute("SELECT COUNT(*) FROM cases").fetchone()[0]
    except sqlite3.OperationalError:
        return 0


@pytest.fixture
def cluster(tmp_path):
    """`dask scheduler` and two `dask worker` processes (without nannies, so that a killed
    worker stays dead), each in its own folder."""
    scheduler_file = tmp_path / "scheduler.json"
    processes = []
    environment = dict(os.environ, DASK_DISTRIBUTED__WORKER__DAEMON="False")
    scheduler = subprocess.Popen([DASK, "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                                  "--scheduler-file", str(scheduler_file)], cwd=tmp_path, env=environment,
                                 stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    processes.append(scheduler)
    wait_for(scheduler_file.exists, "the scheduler's file")
    address = json.loads(scheduler_file.read_text())["address"]
    workers = []
    for k in (1, 2):
        folder = tmp_path / f"worker{k}"
        folder.mkdir()
        worker = subprocess.Popen([DASK, "worker", address, "--no-nanny", "--nthreads", "1", "--no-dashboard",
                                   "--local-directory", str(folder), "--name", f"worker{k}"], cwd=folder,
                                  env=environment, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        processes.append(worker)
        workers.append(worker)
    from distributed import Client
    with Client(address, timeout=60) as client:
        client.wait_for_workers(2, timeout=60)
    yield address, workers
    for process in processes:
        if process.poll() is None:
            process.terminate()
    for process in processes:
        try:
            process.wait(timeout=20)
        except subprocess.TimeoutExpired:
            process.kill()


@pytest.mark.slow
@pytest.mark.dask
def test_a_campaign_on_a_dask_cluster_survives_a_killed_worker_and_matches_the_local_run(tmp_path, cluster):
    address, workers = cluster
    path = campaign_file(tmp_path, stop=300.0, gains=[100.0 * k for k in range(10)], seeds=2)
    database = tmp_path / "dask/results.db"
    client = subprocess.Popen([CLIENT, "run", str(path), "--output", str(tmp_path / "dask"), "--scheduler", address,
                               "--mvms", MVMS, "--report"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    # Kill one worker once the run is well under way: its task in flight runs again elsewhere.
    wait_for(lambda: count_cases(database) >= 5 or client.poll() is not None, "five finished cases", timeout=300)
    assert client.poll() is None, "the campaign ended before a worker could be killed"
    workers[0].send_signal(signal.SIGKILL)
    workers[0].wait()
    out, err = client.communicate(timeout=600)
    assert client.returncode == 0, err
    assert (tmp_path / "dask/report/index.html").exists()
    assert_same_as_a_clean_run(tmp_path, path, database, grid_cases=20)


@pytest.mark.dask
def test_without_a_scheduler_it_starts_a_local_cluster(tmp_path):
    path = campaign_file(tmp_path, gains=(0.0, 824.83), seeds=1)
    done = subprocess.run([CLIENT, "run", str(path), "--output", str(tmp_path / "dask"), "--workers", "2",
                           "--mvms", MVMS], capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    assert_same_as_a_clean_run(tmp_path, path, tmp_path / "dask/results.db", grid_cases=2)


@pytest.mark.dask
def test_a_client_without_an_mvms_binary_says_why_before_it_starts_a_cluster(tmp_path):
    path = campaign_file(tmp_path, gains=(0.0,), seeds=1)
    environment = {k: v for k, v in os.environ.items() if k != "MVMS"}
    environment["PATH"] = str(VENV)
    done = subprocess.run([CLIENT, "run", str(path), "--output", str(tmp_path / "out")], capture_output=True,
                          text=True, timeout=120, env=environment)
    assert done.returncode != 0 and "no mvms binary" in done.stderr, done.stderr
