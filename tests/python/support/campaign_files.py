"""A campaign file on the actuator-mode loop, the `mvms campaign` runner, and the comparison
of whole results databases, shared by the campaign tests and the Dask tests."""

import sqlite3
import subprocess

from harness import ROOT

MVMS = str(ROOT / "target/release/mvms")


def campaign_file(tmp_path, stop=100.0, gains=(0.0, 300.0, 600.0, 824.83), seeds=2, extra=""):
    text = f"""
system = "{ROOT / 'fmu/ActuatorMode.ssp'}"
stop = {stop}
step = 1e-3
record = ["ground.a0", "plant.a1", "skyhook.f_c", "skyhook.saturated"]
record_interval = 0.01
seed = 99
{extra}
[baseline]
set = {{ "skyhook.g" = 0.0 }}

[[factor]]
parameter = "skyhook.g"
values = {list(gains)}

[[factor]]
parameter = "ground.seed"
seeds = {seeds}

[[metric]]
name = "a1_first"
kind = "transmissibility"
input = "ground.a0"
output = "plant.a1"
segment = 2048
band = [0.3, 1.5]
relative = true
offset = 20.0

[[metric]]
name = "f_rms"
kind = "rms"
signal = "skyhook.f_c"
from = 10.0

[[metric]]
name = "saturated"
kind = "fraction_true"
signal = "skyhook.saturated"

[[requirement]]
name = "isolation"
metric = "a1_first"
max = 0.0

[[requirement]]
name = "never_saturates"
metric = "saturated"
max = 0.0

[[search]]
name = "largest_gain"
parameter = "skyhook.g"
bracket = [0.0, 4000.0]
tolerance = 100.0
requirement = "never_saturates"
"""
    path = tmp_path / "campaign.toml"
    path.write_text(text)
    return path


def run(*arguments, check=True):
    done = subprocess.run([MVMS, "campaign", *map(str, arguments)], capture_output=True, text=True, timeout=600)
    if check:
        assert done.returncode == 0, done.stderr
    return done


def contents(database):
    """Every table's rows, sorted, without the wall times (the one column that may differ)."""
    with sqlite3.connect(database) as db:
        tables = [r[0] for r in db.execute("SELECT name FROM sqlite_master WHERE type = 'table' ORDER BY name")]
        out = {}
        for table in tables:
            columns = [r[1] for r in db.execute(f"PRAGMA table_info({table})") if r[1] != "wall_seconds"]
            out[table] = sorted(db.execute(f"SELECT {', '.join(columns)} FROM {table}").fetchall(), key=repr)
        return out


def assert_same_as_a_clean_run(tmp_path, path, database, grid_cases):
    """The database equals that of a clean `mvms campaign run` of the same file (every column
    but the wall time), and holds each case once."""
    run("run", path, "--output", tmp_path / "clean")
    got, clean = contents(database), contents(tmp_path / "clean/results.db")
    assert got == clean
    ids = [row[0] for row in got["cases"]]
    assert len(ids) == len(set(ids)) == 1 + grid_cases + db_search_evaluations(database)


def db_search_evaluations(database):
    with sqlite3.connect(database) as db:
        return db.execute("SELECT SUM(evaluations) FROM searches").fetchone()[0]
