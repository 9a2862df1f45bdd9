"""`mvms simulate`, the project's own co-simulation master, against libcosim and the FMPy master
of masters.py on the shipped systems: the same histories, bit for bit, and the refusals a user
meets with a wrong system or option."""

import os
import re
import shutil
import subprocess
import sys
import sysconfig
import textwrap
import zipfile

import numpy as np
import pytest

from harness import FMU_DIR, ROOT
from masters import FmpyMaster, SystemStructure, run_libcosim

MVMS = ROOT / "target" / "release" / "mvms"


def simulate(*arguments, check=True, env=None):
    done = subprocess.run([str(MVMS), "simulate", *map(str, arguments), "--quiet"], capture_output=True, text=True,
                          timeout=600, env=env)
    if check:
        assert done.returncode == 0, done.stderr
    return done


def read_csv(path):
    """The CSV as pandas would read it: a header of names, then one row of numbers per point."""
    with open(path) as f:
        names = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return names, data


@pytest.mark.slow
@pytest.mark.libcosim
@pytest.mark.parametrize("name,step,stop", [("ActuatorMode", 1e-3, 100.0), ("SensorMode", 1e-4, 100.0)])
def test_the_shipped_loops_give_libcosims_histories_bit_for_bit(tmp_path, name, step, stop):
    structure = SystemStructure(name)
    record = [("plant", "u2"), ("plant", "a1")]
    times, libcosim, _ = run_libcosim(structure, step, stop, record)
    output = tmp_path / "history.csv"
    simulate(FMU_DIR / f"{name}.ssp", "--stop", stop, "--step", step, "--output", output,
             *[a for c, v in record for a in ("--record", f"{c}.{v}")])
    names, data = read_csv(output)
    assert names == ["time", "plant.u2", "plant.a1"]
    n = int(round(stop / step))
    assert data.shape == (n + 1, 3)
    # libcosim's observer hands back the points from t = 0 (this version leaves out the last).
    m = len(times)
    assert m >= n
    assert np.array_equal(data[:m, 0], times)
    for j, key in enumerate(record, start=1):
        assert np.any(libcosim[key] != 0.0)
        assert np.array_equal(data[:m, j], libcosim[key]), f"{key}: largest difference {np.max(np.abs(data[:m, j] - libcosim[key]))}"


def unpacked_ssd(tmp_path, name):
    """ssp/NAME.ssd beside a resources/ folder of the built FMUs, as a user keeps an .ssd."""
    folder = tmp_path / name
    (folder / "resources").mkdir(parents=True)
    shutil.copy(ROOT / "ssp" / f"{name}.ssd", folder / f"{name}.ssd")
    for fmu in FMU_DIR.glob("*.fmu"):
        shutil.copy(fmu, folder / "resources" / fmu.name)
    return folder / f"{name}.ssd"


@pytest.mark.libcosim
@pytest.mark.parametrize("case", ["set", "enumeration", "replace"])
def test_an_ssd_with_overrides_gives_the_fmpy_masters_histories(tmp_path, case):
    """--set of a Real and an Integer, a choice (the plant's damping, an Integer with items since
    libcosim ignores Enumerations), and a --replace of the plant by MvmsCondensedCB: the FMPy
    master with the same changes."""
    ssd = unpacked_ssd(tmp_path, "ActuatorMode")
    structure = SystemStructure("ActuatorMode")
    step, stop = 1e-3, 20.0
    arguments, overrides = [], {}
    if case == "set":
        arguments = ["--set", "skyhook.g=400", "--set", "ground.seed=7"]
        overrides = {"skyhook": {"g": 400.0}, "ground": {"seed": 7}}
    elif case == "enumeration":
        arguments = ["--set", "plant.damping=2"]
        overrides = {"plant": {"damping": 2}}
    else:
        arguments = ["--replace", f"plant={FMU_DIR / 'MvmsCondensedCB.fmu'}"]
        identifier, parameters = structure.components["plant"]
        structure.components["plant"] = ("MvmsCondensedCB", parameters)
    record = [("plant", "a1"), ("plant", "a2"), ("skyhook", "f_c")]
    master = FmpyMaster(structure, overrides)
    _, fmpy = master.run(step, stop, record)
    master.free()
    output = tmp_path / "history.csv"
    simulate(ssd, "--stop", stop, "--output", output, *arguments,
             *[a for c, v in record for a in ("--record", f"{c}.{v}")])
    names, data = read_csv(output)
    assert names == ["time"] + [f"{c}.{v}" for c, v in record]
    for j, key in enumerate(record, start=1):
        assert np.any(fmpy[key] != 0.0)
        assert np.array_equal(data[:, j], fmpy[key]), key


def test_a_setting_the_fmu_refuses_is_reported_with_the_fmus_reason():
    done = simulate(FMU_DIR / "ActuatorMode.ssp", "--stop", 0.01, "--set", "plant.damping=7", check=False)
    assert done.returncode == 1
    assert ("mvms: component plant: fmi2SetInteger failed: setting damping: fmi2SetInteger: damping = 7.0 is not an "
            "item of Damping (viscous = 1, rayleigh = 2, modal = 3)") in done.stderr, done.stderr
    done = simulate(FMU_DIR / "ActuatorMode.ssp", "--stop", 0.01, "--set", "plant.damping=rayleigh", check=False)
    assert done.returncode == 1
    assert "plant.damping is Integer; \"rayleigh\" is not a whole number" in done.stderr, done.stderr


def test_options_that_cannot_be_honoured_are_refused():
    """A connected input cannot be set (the connection would overwrite it), and a run must be a
    whole number of steps."""
    done = simulate(FMU_DIR / "ActuatorMode.ssp", "--stop", 0.01, "--set", "plant.f_c1=1", check=False)
    assert done.returncode == 1
    assert "--set plant.f_c1: the input is driven by the connection skyhook.f_c -> plant.f_c1" in done.stderr, done.stderr
    done = simulate(FMU_DIR / "ActuatorMode.ssp", "--stop", 1, "--step", 0.3, check=False)
    assert done.returncode == 1
    assert "from 0 s to 1 s is not a whole number of steps of 0.3 s" in done.stderr, done.stderr


def rewritten_ssd(tmp_path, old, new):
    ssd = unpacked_ssd(tmp_path, "ActuatorMode")
    text = ssd.read_text()
    assert old in text
    ssd.write_text(text.replace(old, new, 1))
    return ssd


REFUSALS = {
    "missing variable": ('endConnector="f_c1"', 'endConnector="f_c9"', "component plant (Mvms2Dof.fmu) has no variable f_c9"),
    "output to output": ('endElement="plant" endConnector="f_c1"', 'endElement="plant" endConnector="a2"',
                         "connection skyhook.f_c -> plant.a2: plant.a2 is output, not an input"),
    "type mismatch": ('endElement="plant" endConnector="f_c1"', 'endElement="plant" endConnector="actuators"',
                      "plant.actuators is parameter, not an input"),
    "unsupported element": ("<ssd:Connections>", "<ssd:SignalDictionaries/><ssd:Connections>",
                            "<SignalDictionaries> in the system is not supported by mvms simulate"),
}


@pytest.mark.parametrize("case", sorted(REFUSALS))
def test_a_wrong_system_is_refused_by_name(tmp_path, case):
    old, new, message = REFUSALS[case]
    ssd = rewritten_ssd(tmp_path, old, new)
    output = tmp_path / "history.csv"
    done = simulate(ssd, "--stop", 0.01, "--output", output, check=False)
    assert done.returncode == 1
    assert message in done.stderr, done.stderr
    assert not output.exists() and not (tmp_path / "history.csv.partial").exists()


def test_a_corrupt_ssp_is_refused(tmp_path):
    broken = tmp_path / "broken.ssp"
    broken.write_bytes((FMU_DIR / "ActuatorMode.ssp").read_bytes()[:5000])
    done = simulate(broken, "--stop", 0.01, check=False)
    assert done.returncode == 1
    assert f"{broken}: not a readable SSP (zip) archive" in done.stderr, done.stderr
    without = tmp_path / "without.ssp"
    with zipfile.ZipFile(FMU_DIR / "ActuatorMode.ssp") as source, zipfile.ZipFile(without, "w") as target:
        for item in source.infolist():
            if item.filename != "SystemStructure.ssd":
                target.writestr(item, source.read(item))
    done = simulate(without, "--stop", 0.01, check=False)
    assert done.returncode == 1 and "SystemStructure.ssd" in done.stderr, done.stderr


@pytest.mark.libcosim
@pytest.mark.parametrize("threads", [1, 2])
def test_a_failing_fmu_stops_the_run_and_keeps_every_good_point(tmp_path, threads):
    """An IUT force of 1e306 N drives the loop until the controller's force overflows; the
    controller refuses the step, and the run stops with the component, the time and the FMU's
    own message, and the CSV holds every point before; on one thread and on two lanes alike
    (the failure comes after the 250 steps that run on one thread before the lanes split)."""
    output = tmp_path / "history.csv"
    done = simulate(FMU_DIR / "SensorMode.ssp", "--stop", 10, "--set", "iut.harmonic=true", "--set",
                    "iut.amplitude=1e306", "--record", "plant.a2", "--output", output, "--threads", threads,
                    check=False)
    assert done.returncode == 1, done.stderr
    last = done.stderr.strip().splitlines()[-1]
    assert last.startswith("mvms: component controller: fmi2DoStep at t = "), done.stderr
    # Which way the force overflows first depends on the last bits of the controller's sums.
    assert re.search(r"output f_demand \(= -?inf\) is not finite", last), done.stderr
    assert "Terminate" not in done.stderr, done.stderr
    names, data = read_csv(output)
    assert names == ["time", "plant.a2"]
    assert np.all(np.isfinite(data))
    # Every communication point from the start, at libcosim's instants (integer nanoseconds),
    # up to the one the failed step started from.
    assert np.array_equal(data[:, 0], np.arange(len(data)) * 100_000 / 1e9)
    assert f"fmi2DoStep at t = {data[-1, 0]} s failed" in last
    assert len(data) > 251, "the failure must come after the lanes split"


def test_gauss_seidel_steps_in_the_dependency_order_and_gives_the_fmpy_masters_histories(tmp_path):
    """Gauss-Seidel: the order follows the connections (sources first; the feedback loop through
    the plant is opened at the plant, the first declared of the loop), and every history is what
    the FMPy master gives stepping the same order."""
    output = tmp_path / "history.csv"
    record = [("plant", "a1"), ("skyhook", "f_c")]
    done = simulate(FMU_DIR / "ActuatorMode.ssp", "--stop", 5, "--algorithm", "gauss-seidel", "--output", output,
                    *[a for c, v in record for a in ("--record", f"{c}.{v}")])
    order = ["ground", "ground_seismometer", "feedforward", "plant", "vibisio_seismometer", "skyhook"]
    assert f"stepping order: {', '.join(order)}" in done.stderr, done.stderr
    master = FmpyMaster(SystemStructure("ActuatorMode"))
    _, fmpy = master.run_gauss_seidel(1e-3, 5.0, record, order)
    master.free()
    _, data = read_csv(output)
    jacobi = tmp_path / "jacobi.csv"
    simulate(FMU_DIR / "ActuatorMode.ssp", "--stop", 5, "--output", jacobi,
             *[a for c, v in record for a in ("--record", f"{c}.{v}")])
    _, jacobi_data = read_csv(jacobi)
    for j, key in enumerate(record, start=1):
        assert np.any(fmpy[key] != 0.0)
        assert np.array_equal(data[:, j], fmpy[key]), key
        # The two algorithms differ: under Gauss-Seidel the sensor sees the plant's new state.
        assert not np.array_equal(data[:, j], jacobi_data[:, j]), key


def test_an_algebraic_loop_is_reported_by_the_names_in_it(tmp_path):
    """The plant's a1 depends directly on f_c1, and the sky-hook's f_c on f_ff: wiring a1 into
    f_ff closes a loop that no fixed-step master can solve."""
    ssd = rewritten_ssd(tmp_path, 'startElement="feedforward" startConnector="f_ff"',
                        'startElement="plant" startConnector="a1"')
    done = simulate(ssd, "--stop", 0.01, check=False)
    assert done.returncode == 1
    line = done.stderr.strip().splitlines()[-1]
    assert line.startswith("mvms: algebraic loop: "), done.stderr
    loop = line.removeprefix("mvms: algebraic loop: ").split(" (")[0].split(" -> ")
    assert loop[0] == loop[-1] and set(loop) == {"plant.f_c1", "plant.a1", "skyhook.f_ff", "skyhook.f_c"}, line


def test_parameter_sets_and_the_record_interval(tmp_path):
    """--parameter-set applies an .ssv to one component, or one with Component.variable names to
    the system (as --set would), and --record-interval keeps every n-th communication point of
    the same run; with --record-mean, each row is the mean of the n points up to it (the start
    row stays the start point)."""
    ssv = tmp_path / "gain.ssv"
    ssv.write_text('''<?xml version="1.0" encoding="UTF-8"?>
<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="gain">
  <ssv:Parameters>
    <ssv:Parameter name="g"><ssv:Real value="400"/></ssv:Parameter>
  </ssv:Parameters>
</ssv:ParameterSet>
''')
    system_ssv = tmp_path / "system.ssv"
    system_ssv.write_text(ssv.read_text().replace('name="g"', 'name="skyhook.g"'))
    runs = {}
    for name, arguments in [("ssv", ["--parameter-set", f"skyhook={ssv}"]), ("set", ["--set", "skyhook.g=400"]),
                            ("system", ["--parameter-set", str(system_ssv)]),
                            ("every", ["--set", "skyhook.g=400", "--record-interval", "0.01"]),
                            ("mean", ["--set", "skyhook.g=400", "--record-interval", "0.01", "--record-mean"]),
                            ("nominal", [])]:
        output = tmp_path / f"{name}.csv"
        simulate(FMU_DIR / "ActuatorMode.ssp", "--stop", 2, "--record", "plant.a1", "--output", output, *arguments)
        runs[name] = read_csv(output)[1]
    assert np.array_equal(runs["ssv"], runs["set"])
    assert np.array_equal(runs["system"], runs["set"])
    assert not np.array_equal(runs["ssv"], runs["nominal"])
    assert np.array_equal(runs["every"], runs["set"][::10])
    every_step, mean = runs["set"][:, 1], runs["mean"][:, 1]
    means = every_step[1:].reshape(-1, 10).mean(axis=1)
    assert np.array_equal(runs["mean"][:, 0], runs["every"][:, 0])
    assert mean[0] == every_step[0] and len(mean) == len(means) + 1
    assert np.allclose(mean[1:], means, rtol=1e-12, atol=1e-12 * np.abs(every_step).max())
    assert not np.allclose(mean, runs["every"][:, 1])


GAIN = textwrap.dedent("""
    from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real


    class Gain(Fmi2Slave):
        author = "mvms-fmu tests"
        description = "y = k u, computed in each step; refuses every step that ends after fail_at (if >= 0)"

        def __init__(self, **kwargs):
            super().__init__(**kwargs)
            self.u, self.y, self.k, self.fail_at = 0.0, 0.0, 2.0, -1.0
            self.register_variable(Real("u", causality=Fmi2Causality.input))
            self.register_variable(Real("y", causality=Fmi2Causality.output))
            self.register_variable(Real("k", causality=Fmi2Causality.parameter, variability=Fmi2Variability.tunable))
            self.register_variable(Real("fail_at", causality=Fmi2Causality.parameter,
                                        variability=Fmi2Variability.tunable))

        def do_step(self, current_time, step_size):
            if self.fail_at >= 0 and current_time + step_size > self.fail_at + 1e-12:
                return False
            self.y = self.k * self.u
            return True
""")

THIRD_PARTY_SSD = """<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription version="1.0" name="ThirdParty"
    xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription"
    xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues">
  <ssd:System name="ThirdParty">
    <ssd:Elements>
      <ssd:Component name="ground" source="GroundNoise.fmu"/>
      <ssd:Component name="gain" source="Gain.fmu">
        <ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>
          <ssv:ParameterSet version="1.0" name="p"><ssv:Parameters>
            <ssv:Parameter name="k"><ssv:Real value="3"/></ssv:Parameter>
          </ssv:Parameters></ssv:ParameterSet>
        </ssd:ParameterValues></ssd:ParameterBinding></ssd:ParameterBindings>
      </ssd:Component>
      <ssd:Component name="seismometer" source="Seismometer.fmu"/>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="ground" startConnector="a0" endElement="gain" endConnector="u"/>
      <ssd:Connection startElement="gain" startConnector="y" endElement="seismometer" endConnector="a"/>
    </ssd:Connections>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="2"/>
</ssd:SystemStructureDescription>
"""


@pytest.fixture(scope="module")
def third_party(tmp_path_factory):
    """An .ssd with an FMU that PythonFMU exported (a gain) between two of ours, and the
    environment mvms needs to run it: PythonFMU's binary takes the Python C API from the
    process, so a host that is not Python preloads libpython and points it at the venv."""
    folder = tmp_path_factory.mktemp("third_party")
    (folder / "Gain.py").write_text(GAIN)
    subprocess.run([sys.executable, "-m", "pythonfmu", "build", "-f", "Gain.py", "-d", str(folder)], cwd=folder,
                   check=True, capture_output=True)
    for name in ("GroundNoise", "Seismometer"):
        shutil.copy(FMU_DIR / f"{name}.fmu", folder / f"{name}.fmu")
    (folder / "ThirdParty.ssd").write_text(THIRD_PARTY_SSD)
    env = dict(os.environ)
    env["LD_PRELOAD"] = os.path.join(sysconfig.get_config_var("LIBDIR"), sysconfig.get_config_var("INSTSONAME"))
    env["PYTHONPATH"] = sysconfig.get_paths()["purelib"]
    return folder, env


def fmpy_in_a_child(folder, result):
    """The FMPy master on the same system, in a child process: PythonFMU's binary runs inside
    FMPy's own interpreter there, and the child leaves with os._exit once the histories are
    saved, so that PythonFMU's teardown at interpreter exit (not ours to test) cannot touch the
    test's process."""
    script = textwrap.dedent(f"""
        import os, sys, types
        import numpy as np
        sys.path.insert(0, {str(ROOT / "tests" / "python" / "support")!r})
        from masters import FmpyMaster
        structure = types.SimpleNamespace(
            components={{"ground": ("GroundNoise", {{}}), "gain": ({str(folder / "Gain.fmu")!r}, {{"k": 3.0}}),
                        "seismometer": ("Seismometer", {{}})}},
            connections=[("ground", "a0", "gain", "u"), ("gain", "y", "seismometer", "a")])
        master = FmpyMaster(structure)
        _, history = master.run(1e-3, 2.0, [("gain", "y"), ("seismometer", "a_meas")])
        master.free()
        np.save({str(result)!r}, np.column_stack([history[("gain", "y")], history[("seismometer", "a_meas")]]))
        sys.stdout.flush()
        os._exit(0)
    """)
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    return np.load(result)


def test_a_third_party_fmu_runs_beside_ours_as_in_fmpy(tmp_path, third_party):
    folder, env = third_party
    output = tmp_path / "history.csv"
    simulate(folder / "ThirdParty.ssd", "--step", 1e-3, "--output", output, "--record", "gain.y", "--record",
             "seismometer.a_meas", env=env)
    names, data = read_csv(output)
    assert names == ["time", "gain.y", "seismometer.a_meas"]
    fmpy = fmpy_in_a_child(folder, tmp_path / "fmpy.npy")
    assert data.shape == (2001, 3)
    for j in (1, 2):
        assert np.any(fmpy[:, j - 1] != 0.0)
        assert np.array_equal(data[:, j], fmpy[:, j - 1]), names[j]


def test_an_fmu_that_fails_at_half_a_second_stops_the_run_with_a_complete_csv(tmp_path, third_party):
    folder, env = third_party
    output = tmp_path / "history.csv"
    done = simulate(folder / "ThirdParty.ssd", "--step", 1e-3, "--set", "gain.fail_at=0.5", "--output", output,
                    check=False, env=env)
    assert done.returncode == 1
    assert done.stderr.strip().splitlines()[-1] == "mvms: component gain: fmi2DoStep at t = 0.5 s failed: the FMU logged no reason"
    names, data = read_csv(output)
    assert names == ["time", "ground.a0", "gain.y"]
    assert data.shape == (501, 3) and data[-1, 0] == 0.5
    assert np.all(np.isfinite(data))
    assert not (tmp_path / "history.csv.partial").exists()


def test_a_replacement_that_does_not_fit_is_named():
    """--replace of the plant by a Seismometer: the first connected variable the new FMU lacks is
    named with the component and the file."""
    done = simulate(FMU_DIR / "ActuatorMode.ssp", "--stop", 0.01, "--replace", f"plant={FMU_DIR / 'Seismometer.fmu'}",
                    check=False)
    assert done.returncode == 1
    assert "mvms: component plant (Seismometer.fmu) has no variable" in done.stderr, done.stderr
    done = simulate(FMU_DIR / "ActuatorMode.ssp", "--stop", 0.01, "--replace", f"pump={FMU_DIR / 'Seismometer.fmu'}",
                    check=False)
    assert done.returncode == 1
    assert "--replace: the system has no component pump (it has ground, plant," in done.stderr, done.stderr


def test_the_csv_is_what_mvms_tfestimate_reads(tmp_path):
    """The simulated actuator-mode histories through the project's own estimator: the VIBISIO's
    response to the ground well above the isolation corner is far below 1."""
    output = tmp_path / "history.csv"
    simulate(FMU_DIR / "ActuatorMode.ssp", "--stop", 200, "--record", "ground.a0", "--record", "plant.a1",
             "--output", output)
    done = subprocess.run([str(MVMS), "tfestimate", str(output), "ground.a0", "plant.a1", "--fs", "1000", "--segment",
                           "8192"], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    rows = np.array([[float(x) for x in line.split(",")] for line in done.stdout.splitlines()[1:]])
    frequency, magnitude_db = rows[:, 0], rows[:, 3]
    assert np.all(np.isfinite(rows))
    band = (frequency > 5) & (frequency < 20)
    assert np.max(magnitude_db[band]) < -20, np.max(magnitude_db[band])
