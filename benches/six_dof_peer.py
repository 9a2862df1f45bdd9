"""The peer half of `cargo bench --bench six_dof`: libcosim on fmu/ActuatorModeCB.ssp over 10 s
at 1e-4 s. Prints the wall time in seconds."""

import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "tests" / "python"))
from masters import SystemStructure, run_libcosim  # noqa: E402

_, _, wall = run_libcosim(SystemStructure("ActuatorModeCB"), 1e-4, 10.0, [("plant", "a_top_plate_z")])
print(wall)
