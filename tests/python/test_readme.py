"""The README's Python example runs as written and prints what it says."""

import pathlib
import re
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]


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


def test_readme_libcosim_example_runs():
    readme = (ROOT / "README.md").read_text()
    block = [b for b in re.findall(r"```python\n(.*?)```", readme, re.S) if "libcosimpy" in b][0]
    done = subprocess.run([sys.executable, "-c", block], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-2000:]


def test_readme_controller_files_are_accepted_by_the_fmu(tmp_path):
    from fmpy import extract
    from harness import Slave, fmu_path
    readme = (ROOT / "README.md").read_text()
    blocks = re.findall(r"```json\n(.*?)```", readme, re.S)
    assert len(blocks) == 2
    for k, block in enumerate(blocks):
        directory = extract(fmu_path("HinfController"), unzipdir=str(tmp_path / f"c{k}"))
        (pathlib.Path(directory) / "resources" / "hinf_controller.json").write_text(block)
        s = Slave("HinfController", unzip_dir=directory)
        s.run([[1e-6]] * 10, ["d_meas"], ["f_c"], 1e-3)
        s.free()
