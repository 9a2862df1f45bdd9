"""The peer half of `cargo bench --bench six_dof`: libcosim on fmu/<system>.ssp over 10 s at
1e-4 s, and the FMPy master of tests/python/support/masters.py (the same order, in Python over FMPy's
C calls) over 1 s, each recording one variable. Arguments: the system, the component, the
variable. Prints the two wall times in seconds, libcosim's first."""

import pathlib
import sys
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "tests" / "python" / "support"))
from masters import FmpyMaster, SystemStructure, run_libcosim  # noqa: E402

system, component, variable = sys.argv[1:4]
structure = SystemStructure(system)
_, _, wall = run_libcosim(structure, 1e-4, 10.0, [(component, variable)])
master = FmpyMaster(structure)
begin = time.perf_counter()
master.run(1e-4, 1.0, [(component, variable)])
print(wall, time.perf_counter() - begin)
