"""The peer half of `cargo bench --bench six_dof`: libcosim on fmu/<system>.ssp over 10 s at
1e-4 s, recording one variable. Arguments: the system, the component, the variable. Prints the
wall time in seconds."""

import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / "tests" / "python"))
from masters import SystemStructure, run_libcosim  # noqa: E402

system, component, variable = sys.argv[1:4]
_, _, wall = run_libcosim(SystemStructure(system), 1e-4, 10.0, [(component, variable)])
print(wall)
