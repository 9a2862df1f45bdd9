"""Issue 30, item 3: `mvms simulate` and `mvms campaign` on FMI 3.0 FMUs. Every shipped system is
built twice (fmu/<name>.ssp of the FMI 2.0 FMUs, fmu/fmi3/<name>.ssp of their FMI 3.0 twins);
the master runs each, and systems that mix the two standards, to the same histories bit for
bit. The FMI 2.0 histories are the reference: test_simulate.py holds them to libcosim's and the
FMPy master's."""

import io
import sqlite3
import subprocess
import zipfile

import numpy as np
import pytest

from archives import rezip
from campaign_files import campaign_file, contents
from campaign_files import run as campaign
from harness import FMU_DIR, ROOT

MVMS = ROOT / "target" / "release" / "mvms"
FMI3_DIR = FMU_DIR / "fmi3"
SYSTEMS = ["SensorMode", "ActuatorMode", "SensorModeCB", "ActuatorModeCB", "StudyActuatorMode"]


def simulate(system, output, *arguments, check=True):
    done = subprocess.run([str(MVMS), "simulate", str(system), "--quiet", "--output", str(output),
                           *map(str, arguments)], capture_output=True, text=True, timeout=600)
    if check:
        assert done.returncode == 0, done.stderr
    return done


def components(ssp):
    """The FMU entries of a system archive."""
    with zipfile.ZipFile(ssp) as archive:
        return sorted(n for n in archive.namelist() if n.endswith(".fmu"))


def fmi_version(fmu_bytes):
    """The fmiVersion of an FMU held in memory."""
    with zipfile.ZipFile(io.BytesIO(fmu_bytes)) as fmu:
        text = fmu.read("modelDescription.xml").decode()
    return text.split('fmiVersion="', 1)[1].split('"', 1)[0]


@pytest.mark.parametrize("system", SYSTEMS)
def test_every_system_of_fmi3_fmus_gives_the_fmi2_history_bit_for_bit(tmp_path, system):
    """Both builds of the system, 2 s at the structure's step with every connected output
    recorded (every Real, Integer and Boolean a connection moves): the same file, byte for byte."""
    fmi3 = FMI3_DIR / f"{system}.ssp"
    assert components(fmi3) == components(FMU_DIR / f"{system}.ssp")
    with zipfile.ZipFile(fmi3) as archive:
        versions = {n: fmi_version(archive.read(n)) for n in components(fmi3)}
    assert set(versions.values()) == {"3.0"}, versions
    simulate(FMU_DIR / f"{system}.ssp", tmp_path / "fmi2.csv", "--stop", 2)
    simulate(fmi3, tmp_path / "fmi3.csv", "--stop", 2)
    assert (tmp_path / "fmi3.csv").read_bytes() == (tmp_path / "fmi2.csv").read_bytes()


#: Choices (Integers in FMI 2.0, Enumerations set through fmi3SetInt64 in FMI 3.0), an Int32
#: (fmi3SetInt32) and Booleans (fmi3SetBoolean).
SENSOR_MODE_SETTINGS = [
    "--set", "plant.damping=2", "--set", "plant.excitation=2", "--set", "iut.seed=11",
    "--set", "iut.random=false", "--set", "iut.harmonic=true",
]
#: The same choices by item name, which only FMI 3.0's real Enumerations declare.
BY_NAME = {"plant.damping=2": "plant.damping=rayleigh", "plant.excitation=2": "plant.excitation=large_mass"}
#: A Boolean output and an Enumeration parameter among the recorded.
SENSOR_MODE_RECORDS = [
    "--record", "iut.f_iut", "--record", "plant.d_mplat", "--record", "controller.f_c",
    "--record", "controller.saturated", "--record", "plant.damping",
]


def test_the_sensor_loop_with_every_type_set_and_recorded_agrees_over_twenty_seconds(tmp_path):
    """20 s of the sensor-mode loop with choices, integers and Booleans set on the components and
    a choice and a Boolean recorded: the same history from either standard, the FMI 3.0 choices
    given by number or by item name."""
    arguments = ["--stop", 20, *SENSOR_MODE_SETTINGS, *SENSOR_MODE_RECORDS]
    simulate(FMU_DIR / "SensorMode.ssp", tmp_path / "fmi2.csv", *arguments)
    simulate(FMI3_DIR / "SensorMode.ssp", tmp_path / "fmi3.csv", *arguments)
    simulate(FMI3_DIR / "SensorMode.ssp", tmp_path / "names.csv", *[BY_NAME.get(a, a) for a in arguments])
    fmi2 = (tmp_path / "fmi2.csv").read_bytes()
    assert (tmp_path / "fmi3.csv").read_bytes() == fmi2
    assert (tmp_path / "names.csv").read_bytes() == fmi2
    data = np.loadtxt(tmp_path / "fmi2.csv", delimiter=",", skiprows=1)
    # The recorded choice is the item set (rayleigh = 2), and the settings took effect: a
    # harmonic disturbance is not the default random one.
    assert np.all(data[:, -1] == 2)
    simulate(FMI3_DIR / "SensorMode.ssp", tmp_path / "default.csv", "--stop", 20, *SENSOR_MODE_RECORDS)
    default = np.loadtxt(tmp_path / "default.csv", delimiter=",", skiprows=1)
    assert np.all(default[:, -1] == 1) and not np.array_equal(default[:, 1], data[:, 1])


def mixed_system(tmp_path, name, fmi3_components):
    """`name`'s system with the FMUs named in `fmi3_components` (file names) taken from the
    FMI 3.0 build and the others from the FMI 2.0 build."""
    with zipfile.ZipFile(FMI3_DIR / f"{name}.ssp") as fmi3:
        def pick(entry, data):
            return fmi3.read(entry) if entry.rsplit("/", 1)[-1] in fmi3_components else data

        return rezip(FMU_DIR / f"{name}.ssp", tmp_path / f"{name}-mixed.ssp", pick)


@pytest.mark.parametrize("system,fmi3_components", [
    ("SensorMode", {"Mvms2Dof.fmu", "HinfController.fmu"}),
    ("SensorMode", {"IutDisturbance.fmu", "Interferometer.fmu", "Seismometer.fmu"}),
    ("ActuatorModeCB", {"MvmsCB.fmu"}),
    ("ActuatorModeCB", {"VibisioController.fmu", "SeismometerArray.fmu", "GroundNoise.fmu"}),
])
def test_a_system_that_mixes_the_standards_gives_the_same_history(tmp_path, system, fmi3_components):
    """An SSP whose components are partly FMI 2.0 and partly FMI 3.0 FMUs, and the FMI 2.0
    system with components replaced by FMI 3.0 twins on the command line: the FMI 2.0 history."""
    assert fmi3_components <= {c.rsplit("/", 1)[-1] for c in components(FMU_DIR / f"{system}.ssp")}
    simulate(FMU_DIR / f"{system}.ssp", tmp_path / "fmi2.csv", "--stop", 1)
    simulate(mixed_system(tmp_path, system, fmi3_components), tmp_path / "mixed.csv", "--stop", 1)
    assert (tmp_path / "mixed.csv").read_bytes() == (tmp_path / "fmi2.csv").read_bytes()
    with zipfile.ZipFile(FMU_DIR / f"{system}.ssp") as archive:
        ssd = archive.read("SystemStructure.ssd").decode()
    replaced = []
    for fmu in sorted(fmi3_components):
        component = ssd.split(f'source="resources/{fmu}"', 1)[0].rsplit('name="', 1)[1].split('"', 1)[0]
        replaced += ["--replace", f"{component}={FMI3_DIR / fmu}"]
    simulate(FMU_DIR / f"{system}.ssp", tmp_path / "replaced.csv", "--stop", 1, *replaced)
    assert (tmp_path / "replaced.csv").read_bytes() == (tmp_path / "fmi2.csv").read_bytes()


def test_refusals_name_the_standard_s_function_and_fmi3_s_time_is_the_components_time(tmp_path):
    """A choice that is no item reaches the FMU (the master passes any whole number) and is
    refused there, through fmi3SetInt64 on the FMI 3.0 side and fmi2SetInteger on the FMI 2.0 side.
    FMI 3.0's independent variable `time`, recorded, is each component's time: after the step
    from the master's t(k-1), t(k-1) + h as the FMU adds it (the master counts whole
    nanoseconds, so the two differ in the last bits only)."""
    for directory, function in ((FMU_DIR, "fmi2SetInteger"), (FMI3_DIR, "fmi3SetInt64")):
        done = simulate(directory / "SensorMode.ssp", tmp_path / "refused.csv", "--stop", 1,
                        "--set", "plant.damping=7", check=False)
        assert done.returncode != 0
        assert function in done.stderr and "plant" in done.stderr and "damping" in done.stderr, done.stderr
        assert not (tmp_path / "refused.csv").exists(), "a refused run leaves no file"
    simulate(FMI3_DIR / "SensorMode.ssp", tmp_path / "time.csv", "--stop", 1, "--record", "plant.time",
             "--record", "controller.time")
    data = np.loadtxt(tmp_path / "time.csv", delimiter=",", skiprows=1)
    for column in (1, 2):
        assert data[0, column] == 0.0
        assert np.array_equal(data[1:, column], data[:-1, 0] + 1e-4)
        assert np.allclose(data[:, column], data[:, 0], rtol=0, atol=1e-12)
    done = simulate(FMU_DIR / "SensorMode.ssp", tmp_path / "time2.csv", "--stop", 1, "--record", "plant.time",
                    check=False)
    assert done.returncode != 0 and "has no variable time" in done.stderr, done.stderr


def with_description(tmp_path, fmu, edit):
    """A copy of `fmu` whose modelDescription.xml is `edit` of the original, every other entry
    the same."""
    def description(entry, data):
        return edit(data.decode()).encode() if entry == "modelDescription.xml" else data

    return rezip(fmu, tmp_path / fmu.name, description)


def test_a_variable_the_master_cannot_move_is_refused_by_name_with_the_reason(tmp_path):
    """FMI 3.0 types the master does not move (a Float32, an array) are read, and a connection
    or recording that names one is refused saying why; the rest of the FMU still runs."""
    extra = ('<Float32 name="gain32" valueReference="900" causality="parameter" variability="fixed" start="1"/>'
             '<Float64 name="wrench" valueReference="901" causality="output"><Dimension start="6"/></Float64>')
    seismometer = with_description(tmp_path, FMI3_DIR / "Seismometer.fmu",
                                   lambda text: text.replace("</ModelVariables>", extra + "</ModelVariables>"))
    system = FMI3_DIR / "SensorMode.ssp"
    for name, why in (("gain32", "is Float32, a type this master does not move"),
                      ("wrench", "is an array (Float64), which this master does not move")):
        done = simulate(system, tmp_path / "out.csv", "--stop", 1, "--replace", f"seismometer={seismometer}",
                        "--record", f"seismometer.{name}", check=False)
        assert done.returncode != 0 and f"seismometer.{name}" in done.stderr and why in done.stderr, done.stderr
    simulate(system, tmp_path / "fmi3.csv", "--stop", 1, "--replace", f"seismometer={seismometer}")
    simulate(system, tmp_path / "plain.csv", "--stop", 1)
    assert (tmp_path / "fmi3.csv").read_bytes() == (tmp_path / "plain.csv").read_bytes()


def test_a_campaign_on_the_fmi3_system_gives_the_fmi2_campaign_s_results(tmp_path):
    """The same campaign over the actuator-mode loop of FMI 2.0 and of FMI 3.0 FMUs: every case,
    value, metric and search result the same; only the system's path differs."""
    # Short runs (20 s), two gains, one seed, the search of the shared campaign file.
    fmi2 = campaign_file(tmp_path, stop=20.0, gains=(0.0, 600.0), seeds=1).read_text()
    text = fmi2.replace("segment = 2048", "segment = 512")
    results = {}
    for label, ssp in (("fmi2", FMU_DIR / "ActuatorMode.ssp"), ("fmi3", FMI3_DIR / "ActuatorMode.ssp")):
        path = tmp_path / f"{label}.toml"
        path.write_text(text.replace(str(FMU_DIR / "ActuatorMode.ssp"), str(ssp)))
        campaign("run", path, "--output", tmp_path / label)
        results[label] = contents(tmp_path / label / "results.db")
    with sqlite3.connect(tmp_path / "fmi3" / "results.db") as db:
        tables = [r[0] for r in db.execute("SELECT name FROM sqlite_master WHERE type = 'table'")]
    assert "cases" in tables
    differing = [t for t in tables if results["fmi2"][t] != results["fmi3"][t]]
    # Only the campaign's own record differs: its file's text names the other system, and so its
    # digest differs. Every case, value, metric, verdict, curve and search is the same, and so is
    # each component's token and model name.
    assert differing == ["campaign"], differing
    unnamed = [[(key, value.replace(str(FMI3_DIR), str(FMU_DIR))) for key, value in results[label]["campaign"]
                if key != "digest"] for label in ("fmi2", "fmi3")]
    assert unnamed[0] == unnamed[1]
    assert len(results["fmi3"]["cases"]) >= 3 and all(row[3] == "done" for row in results["fmi3"]["cases"])
