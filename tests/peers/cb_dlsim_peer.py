"""The SciPy peer of benches/cb_step.rs: the MvmsCB plant (voltage mode, modal damping 0.05,
large masses) built here from data/mvms_cb.plant with NumPy, discretised by
scipy.signal.cont2discrete (zero-order hold) and stepped by scipy.signal.dlsim with the same
inputs as the benchmark. Prints the best wall time and two outputs after the last step."""

import pathlib
import sys
import time

import numpy as np
from scipy import signal

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "tests" / "python" / "support"))
from plant_file import DATA, Plant, assembled  # noqa: E402

LABELS = ["ACT_VB_L_-X-Y", "ACT_VB_H_-X-Y", "ACT_VB_L_-X+Y", "ACT_VB_H_-X+Y", "ACT_VB_L_+X", "ACT_VB_H_+X",
          "ACT_MP_L_+X", "ACT_MP_L_-X-Y", "ACT_MP_L_-X+Y", "ACT_MP_H_-X", "ACT_MP_H_+X-Y", "ACT_MP_H_+X+Y"]
DOFS = ["x", "y", "z", "rx", "ry", "rz"]
L, R, MU, XI, RATIO, K0 = 6e-4, 6.0, 2.5, 0.05, 1e6, 1.0

steps, h = int(sys.argv[1]), 1e-4
plant = Plant(DATA / "mvms_cb.plant")
T, M, K, C, groups = assembled(plant, XI, RATIO, K0)
size = M.shape[0]
ground = [groups[name] for name in "xyz"]
port = lambda name: T.T @ plant.ports[name]
P = np.column_stack([port(label) for label in LABELS])
iut = np.column_stack([port(f"top_plate.{d}") for d in DOFS])
Minv = np.linalg.inv(M)
n = 2 * size + 12
A = np.zeros((n, n))
A[:size, size:2 * size] = np.eye(size)
A[size:2 * size, :size] = -Minv @ K
A[size:2 * size, size:2 * size] = -Minv @ C
A[size:2 * size, 2 * size:] = Minv @ P * MU
A[2 * size:, size:2 * size] = -MU / L * P.T
A[2 * size:, 2 * size:] = -R / L * np.eye(12)
B = np.zeros((n, 21))
for g, (row, m0) in enumerate(ground):
    B[size:2 * size, g] = Minv[:, row] * m0
B[2 * size:, 3:15] = np.eye(12) / L
B[size:2 * size, 15:] = Minv @ iut
rows_c, rows_d = [], []
def displacement(p):
    rows_c.append(np.concatenate([p, np.zeros(size + 12)])); rows_d.append(np.zeros(21))
def velocity(p):
    rows_c.append(np.concatenate([np.zeros(size), p, np.zeros(12)])); rows_d.append(np.zeros(21))
def acceleration(p):
    rows_c.append(p @ A[size:2 * size]); rows_d.append(p @ B[size:2 * size])
for k in range(1, 5):
    for d in "xyz":
        velocity(port(f"seismometer{k}.{d}"))
for k in range(1, 7):
    displacement(port(f"interferometer{k}"))
for d in DOFS:
    acceleration(port(f"top_plate.{d}"))
for d in DOFS:
    acceleration(port(f"vibisio.{d}"))
for j in range(12):
    e = np.zeros(n); e[2 * size + j] = 1.0
    rows_c.append(e); rows_d.append(np.zeros(21))
for j in range(12):
    e = np.zeros(n); e[2 * size + j] = MU
    rows_c.append(e); rows_d.append(np.zeros(21))
for row, _ in ground:
    e = np.zeros(size); e[row] = 1.0
    acceleration(e)
Cmat, Dmat = np.array(rows_c), np.array(rows_d)

k = np.arange(steps)[:, None]
u = 1e-3 * np.sin((k + np.arange(21)[None, :]) * 1e-3)
system = signal.cont2discrete((A, B, Cmat, Dmat), h, method="zoh")[:4] + (h,)
best = np.inf
for _ in range(2):
    begin = time.perf_counter()
    _, y, x = signal.dlsim(system, u)
    best = min(best, time.perf_counter() - begin)
Ad, Bd, Cd, Dd, _ = system
x_end = Ad @ x[-1] + Bd @ u[-1]
y_end = Cd @ x_end + Dd @ u[-1]
print(best, y_end[12], y_end[20])
