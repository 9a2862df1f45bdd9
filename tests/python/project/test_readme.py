"""The README's Python example runs as written and prints what it says."""

import pytest
import pathlib
import re
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[3]


def test_readme_example_runs():
    readme = (ROOT / "README.md").read_text()
    blocks = re.findall(r"```python\n(.*?)```", readme, re.S)
    assert blocks, "the README has no Python example"
    done = subprocess.run([sys.executable, "-c", blocks[0]], cwd=ROOT, capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    lines = done.stdout.strip().splitlines()
    assert len(lines) == 5 and lines[0].startswith("t = 0.0 s"), done.stdout
    # After 2 s under a steady 1 N push, both platforms have moved up.
    u1 = float(re.search(r"u1 = (\S+) m", lines[-1]).group(1))
    assert u1 > 0


@pytest.mark.libcosim
def test_readme_libcosim_example_runs():
    readme = (ROOT / "README.md").read_text()
    block = [b for b in re.findall(r"```python\n(.*?)```", readme, re.S) if "libcosimpy" in b][0]
    done = subprocess.run([sys.executable, "-c", block], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-2000:]


def test_readme_controller_files_are_accepted_by_the_fmu(tmp_path):
    from fmpy import extract
    from harness import Slave, fmu_path
    readme = (ROOT / "README.md").read_text()
    blocks = [b for b in re.findall(r"```json\n(.*?)```", readme, re.S) if "mvms-lti-controller" in b]
    assert len(blocks) == 2
    for k, block in enumerate(blocks):
        directory = extract(fmu_path("HinfController"), unzipdir=str(tmp_path / f"c{k}"))
        (pathlib.Path(directory) / "resources" / "hinf_controller.json").write_text(block)
        s = Slave("HinfController", unzip_dir=directory)
        s.run([[1e-6]] * 10, ["d_meas"], ["f_c"], 1e-3)
        s.free()


def test_readme_hinf_command_designs_writes_and_packages(tmp_path):
    """The README's `mvms hinf` line, run as written in a scratch folder: the controller file,
    the repackaged FMU (run through FMPy) and the two PNG plots all appear."""
    import json
    import numpy as np
    from fmpy import simulate_fmu
    readme = (ROOT / "README.md").read_text()
    line = [l for l in re.findall(r"```sh\n(.*?)```", readme, re.S) if "mvms hinf" in l][0].strip()
    command = line.replace("target/release/mvms", str(ROOT / "target/release/mvms")).split()
    command += ["--template", str(ROOT / "fmu/HinfController.fmu")]
    done = subprocess.run(command, cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    assert "gamma: optimum" in done.stdout and "phase margin" in done.stdout, done.stdout
    doc = json.loads((tmp_path / "my_controller.json").read_text())
    assert doc["format"] == "mvms-lti-controller" and len(doc["state_space"]["A"]) > 0
    for name in ("closed_loop_singular_values.png", "weighted_sensitivity.png"):
        assert (tmp_path / "plots" / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # The packaged FMU runs the new controller: a 1 um step of d_meas gives the controller's
    # own step response, checked against python-control on the written file.
    import control as ct
    K = ct.ss(*(np.array(doc["state_space"][m]) for m in "ABCD"))
    result = simulate_fmu(str(tmp_path / "MyController.fmu"), stop_time=0.01, step_size=1e-4, output_interval=1e-4,
                          start_values={"d_meas": 1e-6, "f_sat": 0.0}, output=["f_c"])
    t = result["time"]
    expected = ct.forced_response(ct.c2d(K, 1e-4, "zoh"), T=t, U=np.full(len(t), 1e-6)).outputs
    assert np.allclose(result["f_c"], np.ravel(expected), rtol=1e-6, atol=1e-9 * np.max(np.abs(expected)))


def test_hinf_refuses_a_plant_file_without_the_named_input(tmp_path):
    plant = {"format": "mvms-lti-plant", "version": 1, "inputs": ["f_iut", "force"], "outputs": ["d_mplat"],
             "state_space": {"A": [[-1.0]], "B": [[1.0, 1.0]], "C": [[1.0]], "D": [[0.0, 0.0]]}}
    path = tmp_path / "plant.json"
    path.write_text(__import__("json").dumps(plant))
    done = subprocess.run([str(ROOT / "target/release/mvms"), "hinf", "--plant-file", str(path)],
                          capture_output=True, text=True, timeout=60)
    assert done.returncode != 0
    assert "no input named \"f_c2\"" in done.stderr and "f_iut, force" in done.stderr, done.stderr


def test_readme_export_plant_lines_build_a_valid_fmu(tmp_path):
    """The README's `mvms reference-plants` and `mvms export-plant` lines, run as written in a
    scratch folder: the exported FMU passes fmpy validate, carries the chosen xi and runs."""
    from fmpy import read_model_description
    from fmpy.validation import validate_fmu
    from harness import Slave
    readme = (ROOT / "README.md").read_text()
    block = [b for b in re.findall(r"```sh\n(.*?)```", readme, re.S) if "mvms export-plant" in b][0]
    for line in block.strip().splitlines():
        command = line.replace("target/release/mvms", str(ROOT / "target/release/mvms")).split()
        if command[1] == "export-plant":
            command += ["--template", str(ROOT / "fmu/MvmsCB.fmu")]
        done = subprocess.run(command, cwd=tmp_path, capture_output=True, text=True, timeout=300)
        assert done.returncode == 0, done.stderr
    fmu = tmp_path / "my_plant" / "MvmsCB.fmu"
    assert validate_fmu(str(fmu)) == []
    xi = [v for v in read_model_description(str(fmu)).modelVariables if v.name == "xi"][0]
    assert float(xi.start) == 0.02
    s = Slave("MvmsCB", path=fmu)
    y = s.run([[1.0]] * 2000, ["a0_z"], ["a_top_plate_z", "xi"], 1e-4)
    s.free()
    assert y[-1, 1] == 0.02 and abs(y[-1, 0]) > 0
