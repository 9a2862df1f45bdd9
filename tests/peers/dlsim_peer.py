"""The SciPy peer of benches/step.rs: scipy.signal.dlsim on the same discretised Mvms2Dof and
the same inputs. Prints the best wall time of the simulation and the last u1."""

import pathlib
import sys
import time

import numpy as np
from scipy import signal

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "tests" / "python" / "support"))
from reference import OUTPUTS, STUDY, plant  # noqa: E402

steps, h = int(sys.argv[1]), 1e-4
t = np.arange(steps) * h
u = np.column_stack([1e-3 * np.sin(7 * t), 0.5 * np.sin(3 * t), 0.2 * np.cos(11 * t), 0.01 * np.sin(29 * t)])
system = signal.cont2discrete(plant(STUDY), h, method="zoh")[:4] + (h,)
best = np.inf
for _ in range(3):
    begin = time.perf_counter()
    _, y, x = signal.dlsim(system, u)
    best = min(best, time.perf_counter() - begin)
# The FMU's last read follows the last step, so advance once more for the same instant.
Ad, Bd, Cd, Dd, _ = system
x_end = Ad @ x[-1] + Bd @ u[-1]
print(best, (Cd @ x_end + Dd @ u[-1])[OUTPUTS.index("u1")])
