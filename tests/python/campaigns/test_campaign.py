"""`mvms campaign`: runs through the Rust master, results in SQLite, resumable after SIGKILL,
metrics checked against SciPy on the recorded histories, export read by pandas
(docs/campaigns.md)."""
import contextlib
import os
import signal
import sqlite3
import subprocess
import time

import numpy as np
import pytest
from scipy import signal as sps

from campaign_files import (MVMS, ROOT, assert_same_as_a_clean_run, campaign_file, contents,
                            db_search_evaluations, run)

EXAMPLE = ROOT / "campaigns/skyhook_sweep.toml"


def test_a_campaign_run_twice_and_with_one_or_two_jobs_gives_the_same_database(tmp_path):
    path = campaign_file(tmp_path)
    run("run", path, "--output", tmp_path / "a", "--jobs", "2")
    run("run", path, "--output", tmp_path / "b", "--jobs", "1")
    a, b = contents(tmp_path / "a/results.db"), contents(tmp_path / "b/results.db")
    assert a == b
    assert len(a["cases"]) == 1 + 4 * 2 + db_search_evaluations(tmp_path / "a/results.db")
    assert all(row[3] == "done" for row in a["cases"]), a["cases"]


def test_a_rerun_skips_finished_cases_and_a_changed_file_is_refused_unless_restart(tmp_path):
    path = campaign_file(tmp_path, gains=(0.0, 824.83), seeds=1)
    run("run", path, "--output", tmp_path / "out")
    again = run("run", path, "--output", tmp_path / "out")
    assert "0 cases run" in again.stderr and "3 done before" in again.stderr, again.stderr
    path.write_text(path.read_text().replace("stop = 100.0", "stop = 120.0"))
    refused = run("run", path, "--output", tmp_path / "out", check=False)
    assert refused.returncode != 0
    assert "results.db" in refused.stderr and "another version of the campaign file" in refused.stderr, refused.stderr
    restarted = run("run", path, "--output", tmp_path / "out", "--restart")
    assert "0 done before" in restarted.stderr, restarted.stderr


@pytest.mark.slow
def test_sigkill_in_the_middle_loses_no_finished_case_and_the_rerun_does_each_case_once(tmp_path):
    path = campaign_file(tmp_path, stop=200.0, gains=[100.0 * k for k in range(12)], seeds=2)
    database = tmp_path / "killed/results.db"
    process = subprocess.Popen([MVMS, "campaign", "run", str(path), "--output", str(tmp_path / "killed")],
                               stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    done = 0
    deadline = time.monotonic() + 300
    while done < 5 and time.monotonic() < deadline and process.poll() is None:
        time.sleep(0.02)
        if database.exists():
            try:
                with sqlite3.connect(database, timeout=1) as db:
                    done = db.execute("SELECT COUNT(*) FROM cases").fetchone()[0]
            except sqlite3.OperationalError:
                pass
    assert process.poll() is None, "the campaign finished before it could be killed"
    os.kill(process.pid, signal.SIGKILL)
    process.wait()
    with sqlite3.connect(database) as db:
        survived = db.execute("SELECT COUNT(*) FROM cases").fetchone()[0]
        # No torn case: every case that is there has all of its metrics.
        torn = db.execute("SELECT COUNT(*) FROM cases WHERE status = 'done' AND id NOT IN "
                          "(SELECT case_id FROM metrics GROUP BY case_id HAVING COUNT(*) = 3)").fetchone()[0]
        finished_search = db.execute("SELECT COALESCE(SUM(evaluations), 0) FROM searches").fetchone()[0]
    assert survived >= 5 and torn == 0
    resumed = run("run", path, "--output", tmp_path / "killed")
    # Every surviving case is skipped (those of a finished search are not even looked at).
    assert f" {survived - finished_search} done before" in resumed.stderr, resumed.stderr
    assert_same_as_a_clean_run(tmp_path, path, database, grid_cases=24)


def test_metrics_agree_with_scipy_on_the_recorded_histories(tmp_path):
    path = campaign_file(tmp_path, gains=(0.0, 600.0), seeds=1, extra="histories = true")
    run("run", path, "--output", tmp_path / "out")
    with sqlite3.connect(tmp_path / "out/results.db") as db:
        rows = db.execute("SELECT case_id, name, raw, value FROM metrics WHERE case_id IN (0, 1, 2)").fetchall()
        searches = db.execute("SELECT boundary, failing_end FROM searches").fetchall()
    metrics = {(c, n): (raw, value) for c, n, raw, value in rows}
    for case in (0, 1, 2):
        data = np.genfromtxt(tmp_path / f"out/histories/case-{case}.csv", delimiter=",", names=True)
        x, y = data["grounda0"], data["planta1"]
        # MATLAB's hann(N), the symmetric window tfestimate takes.
        window = sps.windows.hann(2048, sym=True)
        f, pxy = sps.csd(x, y, fs=100.0, window=window, noverlap=1024, detrend=False)
        _, pxx = sps.welch(x, fs=100.0, window=window, noverlap=1024, detrend=False)
        magnitude = 20 * np.log10(np.abs(pxy / pxx))
        band = (f >= 0.3) & (f <= 1.5)
        assert metrics[(case, "a1_first")][0] == pytest.approx(magnitude[band].max(), abs=1e-9)
        force = data["skyhookf_c"][data["time"] >= 10.0 - 1e-9]
        assert metrics[(case, "f_rms")][0] == pytest.approx(np.sqrt(np.mean(force ** 2)), rel=1e-12)
        assert metrics[(case, "saturated")][0] == pytest.approx(np.mean(data["skyhooksaturated"] != 0), abs=0)
    # Relative: minus the baseline's peak, plus the offset of 20 dB.
    open_peak = metrics[(0, "a1_first")][0]
    for case in (0, 1, 2):
        raw, value = metrics[(case, "a1_first")]
        assert value == pytest.approx(raw - open_peak + 20.0, abs=1e-12)
    # The search brackets the saturation boundary: the passing end never saturated, the failing end did.
    boundary, failing = searches[0]
    assert failing - boundary == pytest.approx(4000.0 / 64) and boundary < failing


def test_a_failing_case_is_recorded_with_its_message_and_the_others_run(tmp_path):
    path = campaign_file(tmp_path, gains=(0.0, 600.0, 824.83), seeds=1)
    # A saturation below the declared minimum of 0 N: SkyhookFeedback refuses it when it is set.
    text = path.read_text().replace('parameter = "skyhook.g"\nvalues = [0.0, 600.0, 824.83]',
                                    'parameter = "skyhook.f_sat"\nvalues = [3.0, -1.0, 4.0]')
    assert "skyhook.f_sat" in text
    path.write_text(text)
    run("run", path, "--output", tmp_path / "out")
    with sqlite3.connect(tmp_path / "out/results.db") as db:
        rows = db.execute("SELECT label, status, message FROM cases WHERE kind = 'case' ORDER BY id").fetchall()
    assert [r[1] for r in rows] == ["done", "failed", "done"]
    assert "skyhook" in rows[1][2] and "f_sat" in rows[1][2], rows[1]


def test_export_is_one_table_pandas_reads_in_one_call(tmp_path):
    import pandas as pd
    path = campaign_file(tmp_path, gains=(0.0, 824.83), seeds=2)
    run("run", path, "--output", tmp_path / "out")
    run("export", tmp_path / "out", "--csv", tmp_path / "table.csv")
    table = pd.read_csv(tmp_path / "table.csv")
    cases = table[table["kind"] == "case"]
    assert len(cases) == 4
    for column in ("skyhook.g", "ground.seed", "a1_first", "f_rms", "saturated", "isolation.pass", "isolation.margin"):
        assert column in table.columns, list(table.columns)
    assert sorted(cases["skyhook.g"].unique()) == [0.0, 824.83]
    # The margin is the limit minus the metric, as documented.
    assert np.allclose(cases["isolation.margin"], 0.0 - cases["a1_first"])
    assert (cases["isolation.pass"] == (cases["isolation.margin"] >= 0)).all()


def test_malformed_files_and_missing_results_are_refused_with_the_file_and_line(tmp_path):
    path = campaign_file(tmp_path)
    path.write_text(path.read_text().replace('parameter = "ground.seed"', 'parameter = "gound.seed"'))
    done = run("run", path, "--output", tmp_path / "out", check=False)
    assert done.returncode != 0 and "campaign.toml: line" in done.stderr and "no component gound" in done.stderr, done.stderr
    assert not (tmp_path / "out").exists()
    missing = run("export", tmp_path / "nothing", check=False)
    assert missing.returncode != 0 and "results.db" in missing.stderr and "does not exist" in missing.stderr


def test_the_shipped_example_is_the_one_the_documentation_shows_and_it_runs(tmp_path):
    docs = (ROOT / "docs/campaigns.md").read_text()
    assert EXAMPLE.read_text() in docs
    shorter = tmp_path / "example.toml"
    text = EXAMPLE.read_text().replace('"../fmu/ActuatorMode.ssp"', f'"{ROOT / "fmu/ActuatorMode.ssp"}"')
    shorter.write_text(text.replace("stop = 200.0", "stop = 100.0"))
    run("run", shorter, "--output", tmp_path / "out")
    with sqlite3.connect(tmp_path / "out/results.db") as db:
        statuses = db.execute("SELECT status, COUNT(*) FROM cases GROUP BY status").fetchall()
    assert statuses == [("done", 1 + 9 * 2 + db_search_evaluations(tmp_path / "out/results.db"))]


@contextlib.contextmanager
def chromium_page(tmp_path, folder):
    """index.html of `folder`, served on localhost and opened by Debian's chromium through
    chromium-driver: yields the driver."""
    import functools
    import http.server
    import threading
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service

    handler = functools.partial(http.server.SimpleHTTPRequestHandler, directory=str(folder))
    handler.log_message = lambda *args: None
    server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), handler)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    options = webdriver.ChromeOptions()
    options.binary_location = "/usr/bin/chromium"
    for flag in ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync",
                 f"--user-data-dir={tmp_path / 'profile'}"):
        options.add_argument(flag)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=options)
    try:
        driver.get(f"http://127.0.0.1:{server.server_address[1]}/index.html")
        yield driver
    finally:
        driver.quit()
        server.shutdown()


def page_images_and_errors(driver):
    images = driver.execute_script(
        "return Array.from(document.images).map(i => [i.getAttribute('src'), i.complete, i.naturalWidth]);")
    errors = [entry for entry in driver.get_log("browser") if entry["level"] == "SEVERE"]
    return images, errors


def open_in_chromium(tmp_path, folder):
    with chromium_page(tmp_path, folder) as driver:
        return page_images_and_errors(driver)


@pytest.mark.browser
def test_the_report_opens_in_headless_chromium_with_every_image_and_table(tmp_path):
    """`mvms campaign report`, opened in headless Chromium (chromium_page): every image loads,
    the tables are there, the console stays clean, and the per-level table holds the means
    pandas computes from the export."""
    import pandas as pd
    from selenium.webdriver.common.by import By

    path = campaign_file(tmp_path, gains=(0.0, 300.0, 824.83), seeds=2)
    run("run", path, "--output", tmp_path / "out")
    run("report", tmp_path / "out")
    run("export", tmp_path / "out", "--csv", tmp_path / "table.csv")
    with chromium_page(tmp_path, tmp_path / "out/report") as driver:
        images, errors = page_images_and_errors(driver)
        # Three metrics against each of the two swept factors, and the curves by each.
        assert len(images) == 3 * 2 + 2, images
        assert all(complete and width > 0 for _, complete, width in images), images
        headings = [h.text for h in driver.find_elements(By.TAG_NAME, "h2")]
        assert {"Requirements", "Searches", "By skyhook.g", "By ground.seed", "Every case"} <= set(headings), headings
        tables = driver.find_elements(By.TAG_NAME, "table")
        by_gain = tables[headings.index("By skyhook.g")]
        header = [th.text for th in by_gain.find_elements(By.TAG_NAME, "th")]
        cells = [[td.text for td in tr.find_elements(By.TAG_NAME, "td")] for tr in by_gain.find_elements(By.TAG_NAME, "tr")[1:]]
        table = pd.read_csv(tmp_path / "table.csv")
        means = table[table["kind"] == "case"].groupby("skyhook.g")["a1_first"].mean()
        column = header.index("a1_first (mean)")
        for row in cells:
            assert float(row[column]) == pytest.approx(means[float(row[0])], abs=1e-4)
        assert errors == [], errors


def study_copy(tmp_path, seeds, stop=None, searches=True):
    """campaigns/study.toml with its seeds factor cut to `seeds` (and the run to `stop` s, and
    without its searches), its system named by absolute path: the test suite's share of it."""
    import re
    text = (ROOT / "campaigns/study.toml").read_text().replace('"../fmu/', f'"{ROOT}/fmu/')
    text, replaced = re.subn(r"\nvalues = \[1, 2, 3, [0-9, ]*\]\n", f"\nvalues = {list(seeds)}\n", text)
    assert replaced == 1
    if stop is not None:
        text = re.sub(r"\nstop = 1000\.0 ", f"\nstop = {stop} ", text)
    if not searches:
        text = re.sub(r"\n\[\[search\]\]\n(?:(?!\n\[).)*", "\n", text, flags=re.S)
        assert "[[search]]" not in text
    path = tmp_path / "study.toml"
    path.write_text(text)
    return path


def one_seed_study(tmp_path):
    return study_copy(tmp_path, [1], searches=False)


@pytest.mark.slow
def test_the_study_campaign_sky_hook_sweeps_agree_with_the_closed_form_loop(tmp_path):
    """campaigns/study.toml on its first seed: the sky-hook sweeps without the feedforward (on
    Rayleigh damping) and with it (on viscous damping) give, at the open-loop resonances, the
    closed-form T1 and T2 of docs/models.md 3.1 of the study's loop (the feedforward reads a0
    itself) on the same damping, as the Welch estimator sees them (test_loops.as_estimated),
    within 0.5 dB; every case runs, each relative metric against its own plant's open loop."""
    from loop_forms import FS, SEGMENT, as_estimated, closed_loop
    study = one_seed_study(tmp_path)
    done = run("run", study, "--output", tmp_path / "study")
    print("\n" + done.stderr)
    with sqlite3.connect(tmp_path / "study/results.db") as db:
        failed = db.execute("SELECT label, message FROM cases WHERE status != 'done'").fetchall()
        rows = db.execute(
            "SELECT v.value, m.name, m.raw FROM metrics m JOIN case_values v ON v.case_id = m.case_id "
            "WHERE v.name = 'scenario' AND v.value LIKE 'sky-hook%'").fetchall()
        gains = dict(db.execute("SELECT v.case_id, v.value FROM case_values v WHERE v.name = 'skyhook.g'").fetchall())
        labels = dict(db.execute("SELECT case_id, value FROM case_values WHERE name = 'scenario'").fetchall())
    assert failed == []
    measured = {(label, name): raw for label, name, raw in rows}
    g_of = {labels[c]: float(gains[c]) for c in labels}
    bins = np.arange(SEGMENT // 2 + 1) * FS / SEGMENT

    def estimated_db(g, feedforward, which, f):
        # The metric reads the estimate at f linearly in dB between the two nearest bins.
        k = int(np.searchsorted(bins, f))
        damping = "viscous" if feedforward else "rayleigh"
        seen = as_estimated(lambda x: closed_loop(x, g, feedforward, damping, measured_ground=False)[which],
                            [bins[k - 1], bins[k]])
        db = 20 * np.log10(np.abs(seen))
        w = (f - bins[k - 1]) / (bins[k] - bins[k - 1])
        return db[0] * (1 - w) + db[1] * w

    checked = 0
    report = []
    for label, g in sorted(g_of.items(), key=lambda item: (item[0], item[1])):
        if not label.startswith("sky-hook"):
            continue
        feedforward = label.startswith("sky-hook+FF")
        for name, which, f in (("a1_first", 0, 0.45), ("a1_second", 0, 0.93), ("a2_first", 1, 0.45), ("a2_second", 1, 0.93)):
            expected = estimated_db(g, feedforward, which, f)
            got = measured[(label, name)]
            report.append(f"{label:24s} {name:9s} {got:8.2f} dB, closed form as estimated {expected:8.2f} dB")
            assert abs(got - expected) < 0.5, report[-1]
            checked += 1
    print("\n".join(report))
    assert checked == 2 * 9 * 4
    # Each relative metric is against the open loop of its own plant: the raw value less the
    # raw value of its damping's baseline case, plus 20 dB.
    with sqlite3.connect(tmp_path / "study/results.db") as db:
        baselines = {label: dict(db.execute("SELECT name, raw FROM metrics WHERE case_id = ?", (case_id,)).fetchall())
                     for case_id, label in db.execute("SELECT id, label FROM cases WHERE kind = 'baseline'")}
        damping = dict(db.execute("SELECT case_id, value FROM case_values WHERE name = 'plant.damping'").fetchall())
        values = db.execute("SELECT case_id, name, raw, value FROM metrics WHERE name = 'a1_first'").fetchall()
    assert sorted(baselines) == ["baseline rayleigh, ground.seed=1", "baseline viscous, ground.seed=1"]
    assert baselines["baseline rayleigh, ground.seed=1"]["a1_first"] != baselines["baseline viscous, ground.seed=1"]["a1_first"]
    for case_id, name, raw, value in values:
        if case_id in damping:
            own = baselines["baseline rayleigh, ground.seed=1" if damping[case_id] == "2"
                            else "baseline viscous, ground.seed=1"][name]
            assert value == pytest.approx(raw - own + 20.0, abs=1e-9)


@pytest.mark.parametrize("name", ["skyhook_sweep", "study", "sensor_mode", "sensor_mode_cb"])
def test_every_shipped_campaign_checks_and_counts_the_cases_its_factors_give(name):
    """`mvms campaign check` on each file of campaigns/: the case count is the product of the
    factors' levels as Python's own TOML reader counts them."""
    import tomllib
    path = ROOT / "campaigns" / f"{name}.toml"
    spec = tomllib.loads(path.read_text())
    expected = 1
    for factor in spec.get("factor", []):
        expected *= factor["seeds"] if "seeds" in factor else len(factor.get("values", factor.get("fmus", [])))
    done = run("check", path)
    assert f"{path}: {expected} cases" in done.stdout, done.stdout
    baselines = spec.get("baseline", [])
    baselines = [baselines] if isinstance(baselines, dict) else baselines
    # One baseline case per level of each factor a baseline follows (per = [...]).
    levels = {f.get("name", f.get("parameter")): f["seeds"] if "seeds" in f else len(f.get("values", f.get("fmus", [])))
              for f in spec.get("factor", [])}
    cases = sum(int(np.prod([levels[name] for name in b.get("per", [])])) for b in baselines)
    assert done.stdout.count("\nbaseline case ") == cases, done.stdout
    assert done.stdout.count("\nsearch ") == len(spec.get("search", []))


def test_a_swap_factor_runs_the_other_fmu_as_mvms_simulate_replace_does(tmp_path):
    """A factor that swaps the plant: each case's recorded history is the one `mvms simulate
    --replace` (itself checked against the FMPy master) writes for the same settings, bit for
    bit, and the database records the GUID of both plants."""
    path = campaign_file(tmp_path, stop=20.0, gains=(600.0,), seeds=1, extra="histories = true")
    text = path.read_text().replace("[[factor]]\nparameter = \"ground.seed\"", f"""[[factor]]
replace = "plant"
fmus = ["{ROOT / 'fmu/Mvms2Dof.fmu'}", "{ROOT / 'fmu/MvmsCondensedCB.fmu'}"]

[[factor]]
parameter = "ground.seed\"""")
    text = text.replace("segment = 2048", "segment = 512")
    path.write_text(text)
    run("run", path, "--output", tmp_path / "out")
    with sqlite3.connect(tmp_path / "out/results.db") as db:
        cases = db.execute("SELECT c.id, v.value FROM cases c JOIN case_values v ON v.case_id = c.id "
                           "WHERE v.name = 'plant.fmu' ORDER BY c.id").fetchall()
        seeds = dict(db.execute("SELECT case_id, value FROM case_values WHERE name = 'ground.seed'").fetchall())
        models = sorted(r[0] for r in db.execute("SELECT model_name FROM components"))
    assert [fmu for _, fmu in cases] == ["Mvms2Dof.fmu", "MvmsCondensedCB.fmu"]
    assert "Mvms2Dof" in models and "MvmsCondensedCB" in models, models
    for case_id, fmu in cases:
        out = tmp_path / f"simulate-{case_id}.csv"
        done = subprocess.run([MVMS, "simulate", str(ROOT / "fmu/ActuatorMode.ssp"), "--stop", "20", "--step", "1e-3",
                               "--replace", f"plant={ROOT / 'fmu' / fmu}", "--set", "skyhook.g=600.0",
                               "--set", f"ground.seed={seeds[case_id]}", "--record-interval", "0.01",
                               "--record", "ground.a0", "--record", "plant.a1", "--record", "skyhook.f_c",
                               "--record", "skyhook.saturated", "--output", str(out), "--quiet"],
                              capture_output=True, text=True, timeout=300)
        assert done.returncode == 0, done.stderr
        assert out.read_text() == (tmp_path / f"out/histories/case-{case_id}.csv").read_text()


def test_record_mean_gives_the_metrics_the_interval_means_that_mvms_simulate_records(tmp_path):
    """`record_mean = true`: a case's recorded history is the one `mvms simulate --record-mean`
    writes for the same settings (itself checked against NumPy's means in test_simulate.py), bit
    for bit, and not the sampled one."""
    path = campaign_file(tmp_path, stop=20.0, gains=(600.0,), seeds=1, extra="histories = true\nrecord_mean = true")
    path.write_text(path.read_text().replace("segment = 2048", "segment = 512"))
    run("run", path, "--output", tmp_path / "out")
    with sqlite3.connect(tmp_path / "out/results.db") as db:
        seed = db.execute("SELECT value FROM case_values WHERE case_id = 1 AND name = 'ground.seed'").fetchone()[0]
    histories = {}
    for how, extra in (("mean", ["--record-mean"]), ("sampled", [])):
        out = tmp_path / f"simulate-{how}.csv"
        done = subprocess.run([MVMS, "simulate", str(ROOT / "fmu/ActuatorMode.ssp"), "--stop", "20", "--step", "1e-3",
                               "--set", "skyhook.g=600.0", "--set", f"ground.seed={seed}", "--record-interval", "0.01",
                               "--record", "ground.a0", "--record", "plant.a1", "--record", "skyhook.f_c",
                               "--record", "skyhook.saturated", "--output", str(out), "--quiet", *extra],
                              capture_output=True, text=True, timeout=300)
        assert done.returncode == 0, done.stderr
        histories[how] = out.read_text()
    case = (tmp_path / "out/histories/case-1.csv").read_text()
    assert case == histories["mean"]
    assert case != histories["sampled"]


NAMED_BASELINES = """
system = "{system}"
stop = 50.0
step = 1e-3
record = ["plant.a1"]
record_interval = 0.01
seed = 4
set = {{ "skyhook.f_sat" = 0.0, "skyhook.g" = 400.0 }}

[[baseline]]
name = "quiet"
set = {{ "ground.k" = 0.00045 }}
{per}
[[baseline]]
name = "loud"
set = {{ "ground.k" = 0.0009 }}
{per}
[[factor]]
name = "group"
parameter = "skyhook.xi"
values = [0.707, 0.707]
labels = ["against quiet", "against loud"]
baselines = ["quiet", "loud"]
{seeds}
[[metric]]
name = "a1_rms"
kind = "rms"
signal = "plant.a1"
decibels = true
relative = true
"""


def test_each_case_is_compared_with_its_own_groups_baseline(tmp_path):
    """Two groups of identical cases against two open loops whose ground noise differs by a
    factor of 2: the plant is linear (no saturation) and starts at rest, so the loud open loop's
    RMS is exactly twice the quiet one's, and the two groups' relative metrics differ by
    20 log10 2 dB. `check` says which baseline each case uses."""
    path = tmp_path / "named.toml"
    path.write_text(NAMED_BASELINES.format(system=ROOT / "fmu/ActuatorMode.ssp", per="", seeds=""))
    done = run("check", path)
    assert "baseline case 0 (baseline quiet): for 1 cases: 1" in done.stdout, done.stdout
    assert "baseline case -1 (baseline loud): for 1 cases: 2" in done.stdout, done.stdout
    run("run", path, "--output", tmp_path / "out")
    with sqlite3.connect(tmp_path / "out/results.db") as db:
        value = dict(db.execute("SELECT case_id, value FROM metrics WHERE name = 'a1_rms'").fetchall())
        raw = dict(db.execute("SELECT case_id, raw FROM metrics WHERE name = 'a1_rms'").fetchall())
    assert raw[1] == raw[2]
    assert raw[-1] - raw[0] == pytest.approx(20 * np.log10(2.0), abs=1e-9)
    assert value[1] - value[2] == pytest.approx(20 * np.log10(2.0), abs=1e-9)


def test_a_baseline_per_seed_compares_each_case_with_the_open_loop_of_its_own_noise(tmp_path):
    """`per = ["ground.seed"]`: one open loop per seed, and each case's relative metric is its
    raw value less the raw value of the baseline case of the same seed (its columns say which)."""
    path = tmp_path / "per.toml"
    path.write_text(NAMED_BASELINES.format(system=ROOT / "fmu/ActuatorMode.ssp", per='per = ["ground.seed"]',
                                           seeds='[[factor]]\nparameter = "ground.seed"\nseeds = 3\n'))
    done = run("check", path)
    assert done.stdout.count("\nbaseline case ") == 6, done.stdout
    run("run", path, "--output", tmp_path / "out")
    with sqlite3.connect(tmp_path / "out/results.db") as db:
        seed = dict(db.execute("SELECT case_id, value FROM case_values WHERE name = 'ground.seed'").fetchall())
        group = dict(db.execute("SELECT case_id, value FROM case_values WHERE name = 'group'").fetchall())
        label = dict(db.execute("SELECT id, label FROM cases").fetchall())
        metric = {r[0]: (r[1], r[2]) for r in db.execute("SELECT case_id, raw, value FROM metrics")}
    grid = [c for c in metric if c > 0]
    assert len(grid) == 6 and len(set(seed[c] for c in grid)) == 3
    for c in grid:
        name = "quiet" if group[c] == "against quiet" else "loud"
        own = [b for b in metric if b <= 0 and seed[b] == seed[c] and label[b].startswith(f"baseline {name}")]
        assert len(own) == 1, (c, own)
        assert metric[c][1] == pytest.approx(metric[c][0] - metric[own[0]][0], abs=1e-12)


REALISATIONS = """
system = "{system}"
stop = 100.0
step = 1e-3
record = ["ground.a0", "plant.a1", "skyhook.f_c", "skyhook.saturated"]
record_interval = 0.01
seed = 5

[baseline]
set = {{ "skyhook.g" = 0.0 }}
per = ["seed"]

[[factor]]
parameter = "skyhook.g"
values = [0.0, 300.0, 824.83]

[[factor]]
name = "seed"
parameter = "ground.seed"
values = [7, 1, 2, 3, 4]
realisations = true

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
name = "f_peak"
kind = "max_abs"
signal = "skyhook.f_c"

[[metric]]
name = "saturated"
kind = "fraction_true"
signal = "skyhook.saturated"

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
fraction = 0.8
"""


WRENCH_REALISATIONS = """
system = "{system}"
stop = 1.0
step = 1e-4
record = ["iut_x.f_iut", "iut_y.f_iut", "mplat.saturated"]
seed = 3

[[factor]]
parameter = "iut_x.f_max"
values = [0.1, 0.2]

[[factor]]
name = "wrench"
parameters = ["iut_x.seed", "iut_y.seed"]
seeds = 3
realisations = true

[[metric]]
name = "fx_rms"
kind = "rms"
signal = "iut_x.f_iut"

[[metric]]
name = "fy_rms"
kind = "rms"
signal = "iut_y.f_iut"
"""


def test_a_realisation_of_several_seeds_is_one_draw_and_no_part_of_a_design_point(tmp_path):
    """The six-DoF sensor loop with a seeds factor of two IUT components as its realisations:
    each case gets two distinct seeds, the cases of one f_max are one design point of three
    realisations (not one point a case), and `export --statistics` gives NumPy's mean and
    sample deviation of `export --csv`'s rows."""
    import pandas as pd
    path = tmp_path / "wrench.toml"
    path.write_text(WRENCH_REALISATIONS.format(system=ROOT / "fmu/SensorModeCB.ssp"))
    run("run", path, "--output", tmp_path / "out")
    run("export", tmp_path / "out", "--csv", tmp_path / "cases.csv", "--statistics", tmp_path / "stats.csv")
    cases = pd.read_csv(tmp_path / "cases.csv")
    stats = pd.read_csv(tmp_path / "stats.csv")
    grid = cases[cases["kind"] == "case"]
    assert len(grid) == 6
    draws = set(zip(grid["iut_x.seed"], grid["iut_y.seed"]))
    assert len(draws) == 3 and all(x != y for x, y in draws)
    rows = stats[stats["kind"] == "case"]
    assert "iut_x.seed" not in stats.columns and "iut_y.seed" not in stats.columns
    rows = rows.set_index("iut_x.f_max")
    assert list(rows.index) == [0.1, 0.2]
    assert (rows["realisations"] == 3).all()
    for f_max, at in grid.groupby("iut_x.f_max"):
        assert set(zip(at["iut_x.seed"], at["iut_y.seed"])) == draws
        for metric in ("fx_rms", "fy_rms"):
            values = at[metric].to_numpy()
            assert rows.loc[f_max, f"{metric}.mean"] == pytest.approx(np.mean(values), rel=1e-12)
            assert rows.loc[f_max, f"{metric}.std"] == pytest.approx(np.std(values, ddof=1), rel=1e-9)


def test_statistics_over_realisations_agree_with_numpy_on_the_exported_rows(tmp_path):
    """A factor of five seeds marked as realisations: `export --statistics` gives, per gain,
    each metric's mean and sample standard deviation over the seeds and its value at the first
    seed (7), as NumPy computes them from `export --csv`'s one row per case; `run` prints the
    same; the search over realisations passes a value when at least 4 of the 5 seeds pass, as
    the exported search rows recount."""
    import pandas as pd
    path = tmp_path / "seeds.toml"
    path.write_text(REALISATIONS.format(system=ROOT / "fmu/ActuatorMode.ssp"))
    checked = run("check", path)
    assert "each evaluation runs the 5 realisations of seed, a value passing in at least 80 % of them" in checked.stdout
    done = run("run", path, "--output", tmp_path / "out")
    run("export", tmp_path / "out", "--csv", tmp_path / "cases.csv", "--statistics", tmp_path / "stats.csv")
    cases = pd.read_csv(tmp_path / "cases.csv")
    stats = pd.read_csv(tmp_path / "stats.csv")
    grid = cases[cases["kind"] == "case"]
    assert len(grid) == 15 and set(grid["ground.seed"]) == {7, 1, 2, 3, 4}
    rows = stats[stats["kind"] == "case"].set_index("skyhook.g")
    assert list(rows.index) == [0.0, 300.0, 824.83]
    assert (rows["realisations"] == 5).all() and (rows["failed"] == 0).all()
    for g, at in grid.groupby("skyhook.g"):
        for metric in ("a1_first", "f_peak", "saturated"):
            values = at[metric].to_numpy()
            assert rows.loc[g, f"{metric}.mean"] == pytest.approx(np.mean(values), rel=1e-12, abs=1e-12)
            assert rows.loc[g, f"{metric}.std"] == pytest.approx(np.std(values, ddof=1), rel=1e-9, abs=1e-12)
            assert rows.loc[g, f"{metric}.reference"] == at[at["ground.seed"] == 7][metric].item()
        line = next(l for l in done.stdout.splitlines() if l.startswith(f"skyhook.g={g!r}"))
        f = at["f_peak"].to_numpy()
        assert f"{np.mean(f):.2f} ± {np.std(f, ddof=1):.2f} ({at[at['ground.seed'] == 7]['f_peak'].item():.2f})" in line, line
    # The baselines: one per seed, each a design point of its own seed only in the rows.
    assert (stats["kind"] == "baseline").sum() == 1
    # The search: each evaluation ran the five seeds; recount the passes per value.
    searches = cases[cases["kind"] == "search"]
    passes = searches.groupby("skyhook.g")["never_saturates.pass"].agg(lambda p: int(p.astype(bool).sum()))
    assert (searches.groupby("skyhook.g").size() == 5).all()
    with sqlite3.connect(tmp_path / "out/results.db") as db:
        boundary, failing, n, passing_count, failing_count, fraction, runs = db.execute(
            "SELECT boundary, failing_end, realisations, passing_count, failing_count, fraction, evaluations "
            "FROM searches").fetchone()
    assert (n, fraction, runs) == (5, 0.8, len(searches))
    assert failing - boundary <= 100.0
    assert passes[boundary] == passing_count >= 4 and passes[failing] == failing_count < 4
    # The boundary is the largest value that passed, below every value that failed.
    assert boundary == max(g for g, k in passes.items() if k >= 4)
    assert boundary < min(g for g, k in passes.items() if k < 4)
    assert f"passes in {passing_count} of 5 realisations" in done.stdout, done.stdout


def legend_entries(svg):
    """The series a plotters SVG draws: each has one legend sample, a horizontal line 20 px
    long."""
    import re
    count = 0
    for points in re.findall(r'<polyline[^>]*points="([^"]*)"', svg):
        xy = [tuple(map(float, p.split(","))) for p in points.split()]
        if len(xy) == 2 and xy[0][1] == xy[1][1] and xy[1][0] - xy[0][0] == 20:
            count += 1
    return count


@pytest.mark.slow
@pytest.mark.browser
def test_the_study_report_draws_each_selected_design_against_its_open_loop_and_target(tmp_path):
    """The study campaign on three seeds of 200 s, reported: no SVG draws more than 12 curves;
    each scenario of [report] scenarios has its a0->a1 and a0->a2 plots with the closed loop,
    the open loop and the -20 dB target, and its force history with the saturation limits; the
    design-point table holds each metric as mean ± std (seed 1), as the statistics export
    gives it; the page loads in headless Chromium with every image."""
    import re
    import tomllib
    import pandas as pd
    path = study_copy(tmp_path, [1, 2, 3], stop=200.0, searches=False)
    run("run", path, "--output", tmp_path / "out")
    run("report", tmp_path / "out")
    run("export", tmp_path / "out", "--statistics", tmp_path / "stats.csv")
    report = tmp_path / "out/report"
    svgs = sorted(report.glob("*.svg"))
    assert svgs
    for svg in svgs:
        assert 0 < legend_entries(svg.read_text()) <= 12, svg.name
    html = (report / "index.html").read_text()
    chosen = tomllib.loads((ROOT / "campaigns/study.toml").read_text())["report"]["scenarios"]
    assert len(chosen) == 3
    for k, scenario in enumerate(chosen, start=1):
        assert f"<h3>scenario={scenario}</h3>" in html
        for output in ("a1", "a2"):
            svg = (report / f"scenario{k}-{['a1', 'a2'].index(output) + 1}-plant_{output}.svg").read_text()
            assert f"plant.{output}" in svg and "closed loop (mean of 3 realisations)" in svg and "open loop" in svg
            assert "target: open loop - 20 dB" in svg and "0.45 Hz" in svg and "0.93 Hz" in svg
        history = (report / f"scenario{k}-history1-force_peak.svg").read_text()
        limit = re.search(r"at ([0-9.]+) N$", scenario)
        assert ("+skyhook.f_sat" in history) == bool(limit), scenario
        if limit:
            assert f"+skyhook.f_sat = {float(limit.group(1)):g}" in history
    # The design-point table against the statistics export.
    stats = pd.read_csv(tmp_path / "stats.csv")
    row = stats[stats["scenario"] == "scenario=sky-hook g=824.83"].iloc[0]
    text = f"{row['a1_first.mean']:.2f} ± {row['a1_first.std']:.2f} ({row['a1_first.reference']:.2f})"
    assert f"<td>{text}</td>" in html, text
    images, errors = open_in_chromium(tmp_path, report)
    assert len(images) == len(svgs) and all(complete and width > 0 for _, complete, width in images), images
    assert errors == [], errors
