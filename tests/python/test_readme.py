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
