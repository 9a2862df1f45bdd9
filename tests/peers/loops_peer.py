"""The peer half of `cargo bench`'s loop figures: the 1000 s actuator-mode loop (g = 824.83,
feedforward on, 3 N saturation) at a 1 ms step in libcosim and in the FMPy master. Prints the
two wall times in seconds."""

import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "tests" / "python" / "support"))
from masters import FmpyMaster, SystemStructure, run_libcosim  # noqa: E402

structure = SystemStructure("ActuatorMode")
record = [("plant", "a1")]
_, _, libcosim_wall = run_libcosim(structure, 1e-3, 1000.0, record)
master = FmpyMaster(structure)
master.run(1e-3, 1000.0, record)
master.free()
print(libcosim_wall, master.wall_time)
