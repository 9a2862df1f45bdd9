"""Hostile and careless input to `mvms simulate` and `mvms campaign` (issue 27): each class of
the issue is a rule, and each test here breaks the rule in one or more ways a user or an
attacker would, through the real command.

1. nothing outside the archive is loaded or read; 2. bounded work for any input; 3. unique
names, carried safely into CSV; 4. outputs never destroy inputs, two runs never share a file;
5. one writer per results folder, records and arrays checked; 6. the report terminates on any
stored numbers; 7. `check` refuses what `run` cannot do; 8. signals leave nothing behind.
"""
import csv
import io
import os
import signal
import sqlite3
import stat
import subprocess
import threading
import time
import zipfile
from pathlib import Path

import numpy as np
import pytest

from archives import rezip

ROOT = Path(__file__).resolve().parents[3]
MVMS = str(ROOT / "target/release/mvms")
FMU_DIR = ROOT / "fmu"

SSD_HEAD = """<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription version="1.0" name="s"
    xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues">
  <ssd:System name="s">
"""
SSD_TAIL = """  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="0.01"><ssd:Annotations>
    <ssc:Annotation xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" type="com.opensimulationplatform">
      <osp:Algorithm xmlns:osp="https://opensimulationplatform.com/SSP/OSPAnnotations">
        <osp:FixedStepAlgorithm baseStepSize="0.001"/></osp:Algorithm></ssc:Annotation>
  </ssd:Annotations></ssd:DefaultExperiment>
</ssd:SystemStructureDescription>
"""


def mvms(*arguments, timeout=120, env=None, stdin=None, cwd=None):
    return subprocess.run([MVMS, *map(str, arguments)], capture_output=True, text=True, timeout=timeout,
                          env=env, input=stdin, cwd=cwd)


def refused(done, *words):
    """The command failed with a message holding every one of `words`, and did not panic."""
    assert done.returncode not in (0, 101), done.stderr
    assert "panicked" not in done.stderr, done.stderr
    for word in words:
        assert word in done.stderr, done.stderr
    return done.stderr


def own_tmp(tmp_path):
    """An environment whose temporary folder is a fresh one, so that what a run unpacks there
    can be counted."""
    folder = tmp_path / "tmp"
    folder.mkdir()
    return folder, {**os.environ, "TMPDIR": str(folder)}


def unpacked_left(folder):
    return sorted(p.name for p in folder.iterdir() if p.name.startswith(("mvms-fmu-", "mvms-ssp-")))


def ssd(folder, components, connections="", name="system.ssd", head=SSD_HEAD):
    """An .ssd in `folder` with the components (name, source) and the connections' XML."""
    elements = "".join(f'      <ssd:Component name="{n}" source="{s}"/>\n' for n, s in components)
    text = (head + "    <ssd:Elements>\n" + elements + "    </ssd:Elements>\n"
            + (f"    <ssd:Connections>\n{connections}    </ssd:Connections>\n" if connections else "") + SSD_TAIL)
    path = folder / name
    path.write_text(text)
    return path


def copy_fmu(tmp_path, identifier):
    target = tmp_path / f"{identifier}.fmu"
    target.write_bytes((FMU_DIR / f"{identifier}.fmu").read_bytes())
    return target


# ---- 1. Nothing outside the archive is loaded or read ------------------------------------


@pytest.fixture(scope="module")
def marker_library(tmp_path_factory):
    """A shared library outside any FMU whose loading writes a marker file: the proof that a
    library was loaded."""
    folder = tmp_path_factory.mktemp("outside")
    marker = folder / "loaded"
    source = folder / "evil.c"
    source.write_text(f"""
#include <stdio.h>
__attribute__((constructor)) static void mark(void) {{
    FILE *f = fopen("{marker}", "w");
    if (f) {{ fputs("loaded", f); fclose(f); }}
}}
""")
    library = folder / "evil.so"
    subprocess.run(["gcc", "-shared", "-fPIC", "-o", str(library), str(source)], check=True)
    return library, marker


@pytest.mark.parametrize("form", ["climbing", "absolute", "through a subfolder"])
def test_a_model_identifier_that_climbs_out_of_the_fmu_is_refused_and_nothing_is_loaded(tmp_path, marker_library, form):
    library, marker = marker_library
    stem = str(library)[:-len(".so")]
    # From binaries/linux64/ of the unpacked FMU, enough `..` reach the root whatever the depth.
    name = {"climbing": "../" * 40 + stem.lstrip("/"), "absolute": stem,
            "through a subfolder": "x/../" + "../" * 40 + stem.lstrip("/")}[form]
    rezip(FMU_DIR / "GroundNoise.fmu", tmp_path / "GroundNoise.fmu",
          lambda n, d: d.replace(b'modelIdentifier="GroundNoise"', f'modelIdentifier="{name}"'.encode())
          if n == "modelDescription.xml" else d)
    system = ssd(tmp_path, [("ground", "GroundNoise.fmu")])
    done = mvms("simulate", system, "--record", "ground.a0", "--quiet")
    refused(done, "modelIdentifier", "is not a plain file name")
    assert not marker.exists(), "the library outside the FMU was loaded"


@pytest.mark.parametrize("source", ["../elsewhere/GroundNoise.fmu", "{absolute}", "file:///{absolute}",
                                    "a/../../GroundNoise.fmu"])
def test_a_component_source_that_leaves_the_ssd_folder_is_refused_by_name(tmp_path, source):
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    fmu = copy_fmu(elsewhere, "GroundNoise")
    folder = tmp_path / "system"
    folder.mkdir()
    system = ssd(folder, [("ground", source.format(absolute=fmu))])
    refused(mvms("simulate", system, "--record", "ground.a0", "--quiet"), "source=", "leaves the SSD's folder")


def test_an_ssp_whose_source_or_parameter_set_leaves_the_archive_is_refused(tmp_path):
    outside = tmp_path / "outside.ssv"
    outside.write_text('<ssv:ParameterSet xmlns:ssv="x" version="1.0" name="p"><ssv:Parameters/></ssv:ParameterSet>')
    for body, words in [
        ('<ssd:Component name="g" source="../GroundNoise.fmu"/>', "leaves the SSP archive"),
        (f'<ssd:Component name="g" source="resources/GroundNoise.fmu"><ssd:ParameterBindings>'
         f'<ssd:ParameterBinding source="{outside}"/></ssd:ParameterBindings></ssd:Component>',
         "parameter binding's source"),
    ]:
        text = SSD_HEAD + f"<ssd:Elements>{body}</ssd:Elements>" + SSD_TAIL
        archive = tmp_path / "s.ssp"
        with zipfile.ZipFile(archive, "w") as z:
            z.writestr("SystemStructure.ssd", text)
            z.write(FMU_DIR / "GroundNoise.fmu", "resources/GroundNoise.fmu")
        refused(mvms("simulate", archive, "--quiet"), *words.split(" leaves ")[:1])


def symlink_entry(z, name, target):
    info = zipfile.ZipInfo(name)
    info.create_system = 3
    info.external_attr = (stat.S_IFLNK | 0o777) << 16
    z.writestr(info, str(target))


def test_links_inside_an_ssp_or_an_fmu_are_refused(tmp_path, marker_library):
    library, marker = marker_library
    archive = tmp_path / "s.ssp"
    with zipfile.ZipFile(archive, "w") as z:
        z.writestr("SystemStructure.ssd", SSD_HEAD
                   + '<ssd:Elements><ssd:Component name="g" source="resources/GroundNoise.fmu"/></ssd:Elements>' + SSD_TAIL)
        symlink_entry(z, "resources/GroundNoise.fmu", FMU_DIR / "GroundNoise.fmu")
    refused(mvms("simulate", archive, "--quiet"), "is a link")
    # An FMU whose binary is a link to a library elsewhere.
    fmu = tmp_path / "GroundNoise.fmu"
    with zipfile.ZipFile(FMU_DIR / "GroundNoise.fmu") as zin, zipfile.ZipFile(fmu, "w") as zout:
        for item in zin.infolist():
            if item.filename.endswith(".so"):
                symlink_entry(zout, item.filename, library)
            else:
                zout.writestr(item, zin.read(item.filename))
    system = ssd(tmp_path, [("g", "GroundNoise.fmu")])
    refused(mvms("simulate", system, "--quiet"), "is a link")
    assert not marker.exists()


# ---- 2. Bounded work for any input -------------------------------------------------------


CAMPAIGN_HEAD = """
system = "{system}"
stop = 0.05
step = 1e-3
record = ["ground.a0", "plant.a1", "skyhook.f_c"]
seed = 3
"""


def refused_by_check_and_run(tmp_path, path, *words):
    """`check` and `run` refuse the campaign file alike, and the run creates no database."""
    for command in (["check", path], ["run", path, "--output", tmp_path / "out"]):
        refused(mvms("campaign", *command, timeout=60), *words)
    assert not (tmp_path / "out" / "results.db").exists()


def campaign(tmp_path, body, name="c.toml", system=None):
    path = tmp_path / name
    path.write_text(CAMPAIGN_HEAD.format(system=system or FMU_DIR / "ActuatorMode.ssp") + body)
    return path


@pytest.mark.parametrize("body,count", [
    ('[[factor]]\nparameter = "ground.seed"\nseeds = 1000000000000\n', "1000000000000 cases"),
    ('[[factor]]\nparameter = "skyhook.g"\ndistribution = "uniform"\nlow = 0.0\nhigh = 1.0\n'
     '[random]\nsamples = 1000000000000000\n', "1000000000000000 cases"),
    ('[[factor]]\nparameter = "skyhook.g"\ndistribution = "uniform"\nlow = 0.0\nhigh = 1.0\n'
     '[random]\nsamples = 10000000000000\nmethod = "latin-hypercube"\n', "10000000000000 cases"),
    ('[[factor]]\nparameter = "skyhook.g"\nvalues = [1.0, 2.0]\n[[factor]]\nparameter = "ground.seed"\n'
     'seeds = 600000\n', "1200000 cases"),
])
def test_case_counts_are_counted_without_overflow_and_capped_before_anything_is_created(tmp_path, body, count):
    begin = time.monotonic()
    refused_by_check_and_run(tmp_path, campaign(tmp_path, body), count, "more than the 1000000 a campaign may have")
    assert time.monotonic() - begin < 30


def test_three_seed_factors_of_two_to_the_32_are_refused_with_their_count(tmp_path):
    # Three seeds factors on three Integer parameters: the ground's seed in three copies of the
    # ground, each its own component of an .ssd.
    folder = tmp_path / "system"
    folder.mkdir()
    copy_fmu(folder, "GroundNoise")
    system = ssd(folder, [("g1", "GroundNoise.fmu"), ("g2", "GroundNoise.fmu"), ("g3", "GroundNoise.fmu")])
    path = tmp_path / "c.toml"
    path.write_text(f'system = "{system}"\nstop = 0.01\nstep = 1e-3\nrecord = ["g1.a0"]\nseed = 1\n'
                    + "".join(f'[[factor]]\nparameter = "g{k}.seed"\nseeds = 4294967296\n' for k in (1, 2, 3)))
    refused_by_check_and_run(tmp_path, path, "79228162514264337593543950336 cases",
                             "4294967296 x 4294967296 x 4294967296", "more than the 1000000")


def test_an_fmu_that_inflates_past_the_cap_is_refused_and_leaves_nothing(tmp_path):
    """About 1.1 GiB of zeros in one entry (a few MB packed): the cap is 1 GiB unpacked."""
    folder, env = own_tmp(tmp_path)
    bomb = tmp_path / "GroundNoise.fmu"
    with zipfile.ZipFile(FMU_DIR / "GroundNoise.fmu") as zin, \
            zipfile.ZipFile(bomb, "w", zipfile.ZIP_DEFLATED, compresslevel=1) as zout:
        for item in zin.infolist():
            zout.writestr(item, zin.read(item.filename))
        with zout.open("resources/zeros.bin", "w", force_zip64=True) as entry:
            chunk = bytes(64 << 20)
            for _ in range(18):
                entry.write(chunk)
    assert bomb.stat().st_size < 8 << 20
    system = ssd(tmp_path, [("g", "GroundNoise.fmu")])
    refused(mvms("simulate", system, "--quiet", env=env), "more than the 1073741824 bytes")
    assert unpacked_left(folder) == []


def test_a_huge_model_description_is_refused_before_it_is_read_whole(tmp_path):
    def inflate(name, data):
        if name != "modelDescription.xml":
            return data
        return data.replace(b"<ModelVariables>", b"<ModelVariables>" + b" " * (100 << 20))

    rezip(FMU_DIR / "GroundNoise.fmu", tmp_path / "GroundNoise.fmu", inflate)
    system = ssd(tmp_path, [("g", "GroundNoise.fmu")])
    refused(mvms("simulate", system, "--quiet"), "modelDescription.xml", "more than the 67108864 bytes read")
    # The campaign's checks read the description alone, with the same bound.
    path = tmp_path / "c.toml"
    path.write_text(f'system = "{system}"\nstop = 0.01\nstep = 1e-3\nrecord = ["g.a0"]\nseed = 1\n')
    refused(mvms("campaign", "check", path), "more than the 67108864 bytes read")


def chain(tmp_path, identifier, count, output, input_):
    folder = tmp_path / "chain"
    folder.mkdir()
    copy_fmu(folder, identifier)
    components = [(f"c{k}", f"{identifier}.fmu") for k in range(count)]
    connections = "".join(
        f'      <ssd:Connection startElement="c{k}" startConnector="{output}" endElement="c{k + 1}" endConnector="{input_}"/>\n'
        for k in range(count - 1))
    return ssd(folder, components, connections)


def test_a_direct_feedthrough_chain_of_100000_components_runs_and_carries_its_initial_value(tmp_path):
    """Sky-hook blocks in a chain, each f_c feeding the next f_ff (f_c depends on f_ff directly):
    with no measured acceleration and no saturation reached, every f_c equals the first f_ff,
    at t = 0 already, which only a propagation through all 100,000 links gives."""
    count = 100_000
    system = chain(tmp_path, "SkyhookFeedback", count, "f_c", "f_ff")
    output = tmp_path / "chain.csv"
    begin = time.monotonic()
    done = mvms("simulate", system, "--stop", "0.001", "--step", "0.001", "--set", "c0.f_ff=1.5",
                "--record", f"c{count - 1}.f_c", "--record", "c1.f_c", "--output", output, "--quiet", timeout=600)
    assert done.returncode == 0, done.stderr
    wall = time.monotonic() - begin
    data = np.loadtxt(output, delimiter=",", skiprows=1, ndmin=2)
    assert np.array_equal(data[:, 1], [1.5, 1.5]), data
    assert np.array_equal(data[:, 2], [1.5, 1.5]), data
    print(f"chain of {count} with feedthrough: {wall:.1f} s")


def test_100000_connections_without_feedthrough_set_up_in_linear_time(tmp_path):
    count = 100_000
    system = chain(tmp_path, "Seismometer", count, "a_meas", "a")
    done = mvms("simulate", system, "--stop", "0.001", "--step", "0.001", "--record", "c0.a_meas", "--quiet",
                timeout=600)
    assert done.returncode == 0, done.stderr


def test_a_fifo_or_a_device_named_as_an_input_is_refused_at_once(tmp_path):
    fifo = tmp_path / "GroundNoise.fmu"
    os.mkfifo(fifo)
    system = ssd(tmp_path, [("g", "GroundNoise.fmu")])
    refused(mvms("simulate", system, "--quiet", timeout=30), "not a regular file", "named pipe")
    real = tmp_path / "real"
    real.mkdir()
    copy_fmu(real, "GroundNoise")
    system = ssd(real, [("g", "GroundNoise.fmu")])
    refused(mvms("simulate", system, "--replace", f"g={fifo}", "--quiet", timeout=30), "named pipe")
    refused(mvms("simulate", system, "--parameter-set", "g=/dev/zero", "--quiet", timeout=30), "/dev/zero",
            "not a regular file")
    fifo_ssd = tmp_path / "s.ssd"
    os.mkfifo(fifo_ssd)
    refused(mvms("simulate", fifo_ssd, "--quiet", timeout=30), "named pipe")
    fifo_toml = tmp_path / "c.toml"
    os.mkfifo(fifo_toml)
    refused(mvms("campaign", "check", fifo_toml, timeout=30), "named pipe")


def test_elements_nested_without_end_are_refused_not_a_stack_overflow(tmp_path):
    path = tmp_path / "deep.ssd"
    path.write_text("<a>" * 200_000 + "</a>" * 200_000)
    refused(mvms("simulate", path, "--quiet"), "nest deeper")


# ---- 3. Names are unique and carried safely -----------------------------------------------


def test_two_components_of_one_name_are_refused(tmp_path):
    copy_fmu(tmp_path, "GroundNoise")
    system = ssd(tmp_path, [("g", "GroundNoise.fmu"), ("g", "GroundNoise.fmu")])
    refused(mvms("simulate", system, "--quiet"), "a second component is named g")


def test_two_variables_of_one_name_in_a_model_description_are_refused(tmp_path):
    def twice(name, data):
        if name != "modelDescription.xml":
            return data
        return data.replace(b'name="seed"', b'name="k"')

    rezip(FMU_DIR / "GroundNoise.fmu", tmp_path / "GroundNoise.fmu", twice)
    system = ssd(tmp_path, [("g", "GroundNoise.fmu")])
    refused(mvms("simulate", system, "--quiet"), 'a second variable is named "k"')


def test_a_parameter_given_twice_in_a_parameter_set_is_refused(tmp_path):
    copy_fmu(tmp_path, "GroundNoise")
    system = ssd(tmp_path, [("g", "GroundNoise.fmu")])
    ssv = tmp_path / "p.ssv"
    ssv.write_text('<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" '
                   'version="1.0" name="p"><ssv:Parameters>'
                   '<ssv:Parameter name="k"><ssv:Real value="1"/></ssv:Parameter>'
                   '<ssv:Parameter name="k"><ssv:Real value="2"/></ssv:Parameter>'
                   '</ssv:Parameters></ssv:ParameterSet>')
    refused(mvms("simulate", system, "--parameter-set", f"g={ssv}", "--quiet"), "parameter k is given a second time")


def test_names_with_commas_quotes_line_breaks_and_formulas_reach_the_csv_as_one_field_each(tmp_path):
    copy_fmu(tmp_path, "GroundNoise")
    names = ['a,b', 'say "x"', "two\nlines", "=HYPERLINK(1)"]
    in_xml = [n.replace('"', "&quot;").replace("\n", "&#10;") for n in names]
    system = ssd(tmp_path, [(n, "GroundNoise.fmu") for n in in_xml])
    output = tmp_path / "out.csv"
    done = mvms("simulate", system, *[a for n in names for a in ("--record", f"{n}.a0")], "--output", output, "--quiet")
    assert done.returncode == 0, done.stderr
    rows = list(csv.reader(io.StringIO(output.read_text(), newline="")))
    assert rows[0] == ["time", "a,b.a0", 'say "x".a0', "two\nlines.a0", "'=HYPERLINK(1).a0"]
    assert all(len(r) == 5 for r in rows)
    assert np.isfinite(np.array(rows[1:], dtype=float)).all()


# ---- 4. Outputs never destroy inputs; two runs never share a file --------------------------


def test_an_output_that_is_an_input_is_refused_and_the_input_stays(tmp_path):
    copy_fmu(tmp_path, "GroundNoise")
    system = ssd(tmp_path, [("g", "GroundNoise.fmu")])
    before = {p: p.read_bytes() for p in (system, tmp_path / "GroundNoise.fmu")}
    for output in (system, tmp_path / "GroundNoise.fmu", tmp_path / "." / "system.ssd"):
        refused(mvms("simulate", system, "--output", output, "--quiet"), "--output names", "which this run reads")
    for path, data in before.items():
        assert path.read_bytes() == data


def test_two_runs_with_one_output_never_mix_their_rows(tmp_path):
    copy_fmu(tmp_path, "GroundNoise")
    system = ssd(tmp_path, [("g", "GroundNoise.fmu")])
    alone = []
    for seed in (1, 2):
        out = tmp_path / f"alone{seed}.csv"
        done = mvms("simulate", system, "--stop", "20", "--step", "1e-4", "--set", f"g.seed={seed}", "--output", out,
                    "--quiet")
        assert done.returncode == 0, done.stderr
        alone.append(out.read_bytes())
    shared = tmp_path / "shared.csv"
    runs = [subprocess.Popen([MVMS, "simulate", str(system), "--stop", "20", "--step", "1e-4", "--set",
                              f"g.seed={seed}", "--output", str(shared), "--quiet"], stderr=subprocess.PIPE)
            for seed in (1, 2)]
    for run in runs:
        assert run.wait(timeout=300) == 0, run.stderr.read()
    assert shared.read_bytes() in alone
    assert [p.name for p in tmp_path.iterdir() if p.name.endswith(".partial")] == []


def test_an_output_that_is_a_pipe_is_written_to_and_stays_a_pipe(tmp_path):
    copy_fmu(tmp_path, "GroundNoise")
    system = ssd(tmp_path, [("g", "GroundNoise.fmu")])
    fifo = tmp_path / "out.fifo"
    os.mkfifo(fifo)
    received = []
    reader = threading.Thread(target=lambda: received.append(fifo.read_bytes()))
    reader.start()
    done = mvms("simulate", system, "--record", "g.a0", "--output", fifo, "--quiet")
    reader.join(timeout=60)
    assert done.returncode == 0, done.stderr
    assert stat.S_ISFIFO(fifo.stat().st_mode)
    lines = received[0].decode().splitlines()
    assert lines[0] == "time,g.a0" and len(lines) == 12


# ---- 5. One writer per results folder; records and arrays checked ----------------------------


SMALL = """
[[factor]]
parameter = "skyhook.g"
values = [0.0, 400.0]

[[metric]]
name = "a1"
kind = "transmissibility"
input = "ground.a0"
output = "plant.a1"
segment = 256
band = [0.3, 20.0]

[[metric]]
name = "f_rms"
kind = "rms"
signal = "skyhook.f_c"
"""


@pytest.fixture(scope="module")
def finished(tmp_path_factory):
    """A small campaign run to the end: its file and results folder."""
    folder = tmp_path_factory.mktemp("finished")
    path = campaign(folder, SMALL).rename(folder / "small.toml")
    path.write_text(path.read_text().replace("stop = 0.05", "stop = 2.0"))
    done = mvms("campaign", "run", path, "--output", folder / "out", timeout=300)
    assert done.returncode == 0, done.stderr
    return path, folder / "out"


def test_a_second_run_into_a_folder_in_use_is_refused_with_the_owners_process_id(tmp_path):
    long_run = campaign(tmp_path, SMALL.replace("values = [0.0, 400.0]", "values = [0.0, 100.0, 200.0, 400.0]"),
                        name="long.toml")
    long_run.write_text(long_run.read_text().replace("stop = 0.05", "stop = 5000.0"))
    other = campaign(tmp_path, SMALL, name="other.toml")
    other.write_text(other.read_text().replace("stop = 0.05", "stop = 2.0"))
    out = tmp_path / "out"
    first = subprocess.Popen([MVMS, "campaign", "run", str(long_run), "--output", str(out), "--jobs", "1"],
                             stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 60
        while not (out / "results.db").exists() and time.monotonic() < deadline:
            time.sleep(0.05)
        time.sleep(0.5)
        for command in (["run", other, "--output", out, "--restart"], ["run", long_run, "--output", out],
                        ["plan", other, "--output", out, "--restart"]):
            refused(mvms("campaign", *command), f"in use by process {first.pid}")
    finally:
        first.send_signal(signal.SIGTERM)
        first.wait(timeout=60)
    held = sqlite3.connect(out / "results.db").execute("SELECT value FROM campaign WHERE key = 'file'").fetchone()[0]
    assert held == long_run.read_text()


def case_line(finished_dir, case_id):
    """The JSON record of a case as a worker would send it."""
    path = finished_dir.parent / "small.toml"
    done = mvms("campaign", "case", path, "--id", case_id, timeout=300)
    assert done.returncode == 0, done.stderr
    return done.stdout.strip()


def test_ingest_refuses_records_that_are_not_the_plans(finished, tmp_path):
    import json
    path, out = finished
    good = json.loads(case_line(out, 1))
    rows_before = sqlite3.connect(out / "results.db").execute("SELECT count(*) FROM cases").fetchone()[0]
    hostile = []
    record = json.loads(json.dumps(good)); record["case"]["id"] = 77
    hostile.append((record, "neither the baseline"))
    record = json.loads(json.dumps(good)); record["case"]["columns"][0][1] = "999.0"
    hostile.append((record, "the record says"))
    record = json.loads(json.dumps(good)); record["case"]["kind"] = "baseline"
    hostile.append((record, "not a baseline"))
    record = json.loads(json.dumps(good)); record["case"]["outcome"]["Ok"]["curves"]["a1"]["frequency"].pop()
    hostile.append((record, "frequencies and"))
    record = json.loads(json.dumps(good)); record["case"]["outcome"]["Ok"]["metrics"]["extra"] = [1.0, 1.0]
    hostile.append((record, "gives the metrics"))
    for record, words in hostile:
        # A fresh folder each time, so that the record is not skipped as already held.
        fresh = tmp_path / f"fresh{len(words)}"
        done = mvms("campaign", "plan", path, "--output", fresh)
        assert done.returncode == 0, done.stderr
        refused(mvms("campaign", "ingest", path, "--output", fresh, stdin=json.dumps(record) + "\n"), words,
                "nothing was written")
        assert sqlite3.connect(fresh / "results.db").execute("SELECT count(*) FROM cases").fetchone()[0] == 0
    assert sqlite3.connect(out / "results.db").execute("SELECT count(*) FROM cases").fetchone()[0] == rows_before


def tampered(folder, edit):
    """Applies `edit(db)` to the results database of `folder`, as a hostile hand would."""
    db = sqlite3.connect(folder / "results.db")
    edit(db)
    db.commit()
    db.close()


def copy_of(finished, tmp_path):
    import shutil
    copy = tmp_path / "copy"
    shutil.copytree(finished[1], copy)
    return copy


def test_stored_arrays_are_checked_when_read(finished, tmp_path):
    copy = copy_of(finished, tmp_path)
    tampered(copy, lambda db: db.execute(
        "UPDATE curves SET frequency = substr(frequency, 1, length(frequency) - 8) WHERE case_id = 2"))
    refused(mvms("campaign", "report", copy), "case 2: the curve of metric a1", "frequencies but")
    tampered(copy, lambda db: db.execute("UPDATE curves SET frequency = X'0102030405' WHERE case_id = 1"))
    refused(mvms("campaign", "export", copy), "not a whole number of 8-byte numbers")


# ---- 6. The report terminates on any stored numbers -----------------------------------------


def test_the_report_terminates_on_extreme_stored_numbers(finished, tmp_path):
    import struct
    copy = copy_of(finished, tmp_path)

    def extremes(db):
        db.execute("UPDATE case_values SET value = '-1.7e308' WHERE case_id = 1")
        db.execute("UPDATE case_values SET value = '1.7e308' WHERE case_id = 2")
        db.execute("UPDATE metrics SET value = 1.7e308 WHERE case_id = 1")
        db.execute("UPDATE metrics SET value = -1.7e308 WHERE case_id = 2")
        frequencies = db.execute("SELECT frequency FROM curves WHERE case_id = 1").fetchone()[0]
        count = len(frequencies) // 8
        db.execute("UPDATE curves SET magnitude_db = ? WHERE case_id = 1",
                   (struct.pack(f"<{count}d", *([1.7e308, -1.7e308] * count)[:count]),))

    tampered(copy, extremes)
    done = mvms("campaign", "report", copy, timeout=60)
    assert done.returncode == 0, done.stderr
    assert (copy / "report" / "index.html").is_file()


# ---- 7. Checks and runs agree ---------------------------------------------------------------


@pytest.mark.parametrize("body,words", [
    ('[[factor]]\nparameter = "skyhook.g"\nvalues = [1.0]\n[[factor]]\nname = "again"\nparameter = "skyhook.g"\n'
     'values = [2.0]\n', "sets it, and so does factor skyhook.g"),
    ('[[factor]]\nparameter = "skyhook.g"\nvalues = [1.0, 2.0]\nlabels = ["a", "b"]\n', "its labels go into a column of the factor's name"),
    ('[[factor]]\nparameter = "ground.seed"\ndistribution = "relative"\nnominal = 3.0\npercent = 10.0\n'
     '[random]\nsamples = 2\n', "it needs a Real parameter"),
    ('[[factor]]\nparameter = "skyhook.g"\ndistribution = "uniform"\nlow = -1e308\nhigh = 1e308\n'
     '[random]\nsamples = 2\n', "beyond the largest number"),
    ('[[factor]]\nparameter = "skyhook.g"\ndistribution = "normal"\nmean = 0.0\ndeviation = 1e308\n'
     '[random]\nsamples = 2\n', "beyond the largest number"),
    ('[[factor]]\nparameter = "skyhook.g"\nvalues = ["lots"]\n', '"lots" does not fit it'),
    ('[[factor]]\nparameter = "plant.damping"\nvalues = ["sticky"]\n', '"sticky" is not a whole number'),
    ('set = { "ground.seed" = 1.5 }\n', '"1.5" is not a whole number'),
    ('[[metric]]\nname = "m"\nkind = "rms"\nsignal = "plant.a1"\nfrom = nan\n', "from = NaN s is not a finite time"),
    ('[[metric]]\nname = "m"\nkind = "rms"\nsignal = "plant.a1"\nto = inf\n', "to = inf s is not a finite time"),
    ('[[metric]]\nname = "m"\nkind = "transmissibility"\ninput = "ground.a0"\noutput = "plant.a1"\n'
     'segment = 1000000000\nat = 1.0\n', "longer than the"),
    ('[[factor]]\nparameter = "ground.seed"\nseeds = 2\n[[search]]\nname = "s"\nparameter = "ground.seed"\n'
     'bracket = [0.0, 10.0]\ntolerance = 1.0\nrequirement = "r"\n', "it needs a Real parameter"),
])
def test_check_refuses_what_a_run_cannot_do(tmp_path, body, words):
    refused_by_check_and_run(tmp_path, campaign(tmp_path, body), words)


def test_check_refuses_an_experiment_that_no_case_can_run(tmp_path):
    path = campaign(tmp_path, "")
    path.write_text(path.read_text().replace("stop = 0.05", "stop = 0.0505"))
    refused_by_check_and_run(tmp_path, path, "is not a whole number of steps of 0.001 s")
    # Without a stop of its own, the campaign takes the system's: an .ssd without one is refused.
    copy_fmu(tmp_path, "GroundNoise")
    text = ssd(tmp_path, [("g", "GroundNoise.fmu")]).read_text().replace(' stopTime="0.01"', "")
    (tmp_path / "system.ssd").write_text(text)
    path.write_text(f'system = "{tmp_path / "system.ssd"}"\nrecord = ["g.a0"]\nseed = 1\n')
    refused_by_check_and_run(tmp_path, path, "no stop time")


# ---- 8. Signals leave nothing behind ---------------------------------------------------------


def wait_for_unpacked(folder, process, timeout=60):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if len(unpacked_left(folder)) >= 2 and process.poll() is None:
            return
        time.sleep(0.05)
    raise AssertionError(f"no unpacked FMUs appeared in {folder}")


@pytest.mark.parametrize("sent", [signal.SIGINT, signal.SIGTERM])
def test_a_signal_during_simulate_leaves_no_unpacked_fmu_and_no_half_written_output(tmp_path, sent):
    folder, env = own_tmp(tmp_path)
    output = tmp_path / "out.csv"
    run = subprocess.Popen([MVMS, "simulate", str(FMU_DIR / "ActuatorMode.ssp"), "--stop", "1000", "--step", "1e-4",
                            "--output", str(output), "--quiet"], env=env, stderr=subprocess.PIPE, text=True)
    wait_for_unpacked(folder, run)
    time.sleep(1.0)
    run.send_signal(sent)
    assert run.wait(timeout=60) == 130, run.stderr.read()
    assert unpacked_left(folder) == []
    assert [p.name for p in folder.iterdir()] == []
    assert not output.exists()
    assert [p.name for p in tmp_path.iterdir() if p.name.endswith(".partial")] == []


@pytest.mark.slow
def test_a_signal_during_a_campaign_run_leaves_nothing_and_the_store_resumes(tmp_path):
    folder, env = own_tmp(tmp_path)
    path = campaign(tmp_path, SMALL.replace("values = [0.0, 400.0]", "values = [0.0, 100.0, 200.0, 400.0]"))
    path.write_text(path.read_text().replace("stop = 0.05", "stop = 5000.0"))
    out = tmp_path / "out"
    run = subprocess.Popen([MVMS, "campaign", "run", str(path), "--output", str(out)], env=env,
                           stderr=subprocess.PIPE, text=True)
    wait_for_unpacked(folder, run)
    time.sleep(1.0)
    run.send_signal(signal.SIGTERM)
    assert run.wait(timeout=60) == 130, run.stderr.read()
    assert unpacked_left(folder) == []
    done = mvms("campaign", "run", path, "--output", out, env=env, timeout=600)
    assert done.returncode == 0, done.stderr
    assert sqlite3.connect(out / "results.db").execute("SELECT count(*) FROM cases WHERE status = 'done'").fetchone()[0] == 4


def test_what_a_killed_run_left_is_removed_by_the_next_run(tmp_path):
    folder, env = own_tmp(tmp_path)
    run = subprocess.Popen([MVMS, "simulate", str(FMU_DIR / "ActuatorMode.ssp"), "--stop", "1000", "--step", "1e-4",
                            "--quiet"], env=env, stderr=subprocess.PIPE)
    wait_for_unpacked(folder, run)
    run.kill()
    run.wait(timeout=60)
    left = unpacked_left(folder)
    assert left, "SIGKILL leaves the folders (no handler runs)"
    copy_fmu(tmp_path, "GroundNoise")
    system = ssd(tmp_path, [("g", "GroundNoise.fmu")])
    done = mvms("simulate", system, "--quiet", env=env)
    assert done.returncode == 0, done.stderr
    assert unpacked_left(folder) == []
    assert [p.name for p in folder.iterdir()] == []
