"""Independent reference models, written in NumPy straight from docs/models.md.

Nothing here is computed by the project's code: the tests compare the FMUs against these.
"""

import numpy as np
from scipy import signal

# docs/models.md 2.5 and 1 (actuators).
STUDY = dict(
    m1=202.5, m2=67.1, k1=2500.0, k2=1499.0, c1=92.3824, c2=41.2,
    rayleigh_alpha=0.17400, rayleigh_beta=0.012243, xi=0.05,
    mass_ratio=1e6, k0=1.0, L=6e-4, R=6.0, mu=2.5,
)

INPUTS = ["a0", "act1", "act2", "f_iut"]
OUTPUTS = ["a1", "a2", "v1", "v2", "u1", "u2", "d_mplat", "f_act1", "f_act2",
           "i1", "i2", "u0", "v0", "a_base"]


def relative_mck(p, damping="viscous"):
    """M, C, K of the 2DoF model in coordinates relative to the ground [3.7]."""
    M = np.diag([p["m1"], p["m2"]])
    K = np.array([[p["k1"] + p["k2"], -p["k2"]], [-p["k2"], p["k2"]]])
    if damping == "viscous":
        C = np.array([[p["c1"] + p["c2"], -p["c2"]], [-p["c2"], p["c2"]]])
    elif damping == "rayleigh":
        C = p["rayleigh_alpha"] * M + p["rayleigh_beta"] * K  # [2.26]
    elif damping == "modal":
        # Mass-normalised modes Phi: Phi^T M Phi = I, Phi^T K Phi = diag(w^2);
        # modal damping diag(2 xi w) gives C = M Phi diag(2 xi w) Phi^T M.
        w2, V = np.linalg.eig(np.linalg.solve(M, K))
        Phi = V / np.sqrt(np.einsum("ij,ij->j", V, M @ V))
        C = M @ Phi @ np.diag(2 * p["xi"] * np.sqrt(w2)) @ Phi.T @ M
    else:
        raise ValueError(damping)
    return M, C, K


def closed_form_paths(f, p, damping="viscous"):
    """P1, P2, S1, S2 of docs/models.md 3.1 at frequencies f (Hz)."""
    M, C, K = relative_mck(p, damping)
    P = np.empty((len(f), 2), complex)
    S = np.empty((len(f), 2), complex)
    for n, fn in enumerate(f):
        s = 2j * np.pi * fn
        Z = s * s * M + s * C + K
        P[n] = s * s * np.linalg.solve(Z, [-p["m1"], -p["m2"]]) + 1.0
        S[n] = s * s * np.linalg.solve(Z, [1.0, 0.0])
    return P[:, 0], P[:, 1], S[:, 0], S[:, 1]


def plant(p, damping="viscous", excitation="relative", actuators="force"):
    """Continuous state space (A, B, C, D) with inputs INPUTS and outputs OUTPUTS.

    Actuator 1 pushes m1 against the ground, actuator 2 pushes m2 against m1 (docs/models.md 2.5,
    [2.25]); in voltage mode each coil obeys L di/dt = e - R i - mu (v_coil - v_body) and
    pushes with mu i (docs/models.md 2.3). With the large mass, damping acts on the relative motion
    (rows of C sum to zero, as [2.25] shows for the viscous case).
    """
    M2, C2, K2 = relative_mck(p, damping)
    voltage = actuators == "voltage"
    if excitation == "relative":
        nq = 2
        M, C, K = M2, C2, K2
        ground_force = -np.array([p["m1"], p["m2"]])   # -m_i a0
        coil = [0, 1]
        body = [None, 0]
    else:
        nq = 3
        m0 = p["mass_ratio"] * (p["m1"] + p["m2"])
        E = np.array([[1.0, 0.0, -1.0], [0.0, 1.0, -1.0]])
        M = np.diag([p["m1"], p["m2"], m0])
        C = E.T @ C2 @ E
        K = E.T @ K2 @ E
        K[2, 2] += p["k0"]
        ground_force = np.array([0.0, 0.0, m0])         # m0 a on the large mass
        coil = [0, 1]
        body = [2, 0]
    pattern = np.zeros((nq, 2))
    for j in range(2):
        pattern[coil[j], j] += 1.0
        if body[j] is not None:
            pattern[body[j], j] -= 1.0
    n_ground = 2 if excitation == "relative" else 0
    n_current = 2 if voltage else 0
    n = 2 * nq + n_ground + n_current
    g0, i0 = 2 * nq, 2 * nq + n_ground
    Minv = np.linalg.inv(M)
    A = np.zeros((n, n))
    B = np.zeros((n, 4))
    A[:nq, nq:2 * nq] = np.eye(nq)
    A[nq:2 * nq, :nq] = -Minv @ K
    A[nq:2 * nq, nq:2 * nq] = -Minv @ C
    B[nq:2 * nq, 0] = Minv @ ground_force
    iut = np.zeros(nq)
    iut[1] = 1.0
    B[nq:2 * nq, 3] = Minv @ iut
    if voltage:
        A[nq:2 * nq, i0:i0 + 2] = Minv @ pattern * p["mu"]
        for j in range(2):
            A[i0 + j, i0 + j] = -p["R"] / p["L"]
            A[i0 + j, nq:2 * nq] = -p["mu"] * pattern[:, j] / p["L"]
            B[i0 + j, 1 + j] = 1.0 / p["L"]
    else:
        B[nq:2 * nq, 1:3] = Minv @ pattern
    if excitation == "relative":
        A[g0, g0 + 1] = 1.0
        B[g0 + 1, 0] = 1.0

    Cm = np.zeros((14, n))
    Dm = np.zeros((14, 4))
    out = {name: k for k, name in enumerate(OUTPUTS)}
    for i, (a, v, u) in enumerate([("a1", "v1", "u1"), ("a2", "v2", "u2")]):
        Cm[out[a]] = A[nq + i]
        Dm[out[a]] = B[nq + i]
        Cm[out[v], nq + i] = 1.0
        Cm[out[u], i] = 1.0
        if excitation == "relative":
            Dm[out[a], 0] += 1.0
            Cm[out[v], g0 + 1] = 1.0
            Cm[out[u], g0] = 1.0
    Cm[out["d_mplat"], 1] = 1.0
    Cm[out["d_mplat"], 0] = -1.0
    for j in range(2):
        if voltage:
            Cm[out[f"f_act{j + 1}"], i0 + j] = p["mu"]
            Cm[out[f"i{j + 1}"], i0 + j] = 1.0
        else:
            Dm[out[f"f_act{j + 1}"], 1 + j] = 1.0
    if excitation == "relative":
        Cm[out["u0"], g0] = 1.0
        Cm[out["v0"], g0 + 1] = 1.0
        Dm[out["a_base"], 0] = 1.0
    else:
        Cm[out["u0"], 2] = 1.0
        Cm[out["v0"], nq + 2] = 1.0
        Cm[out["a_base"]] = A[nq + 2]
        Dm[out["a_base"]] = B[nq + 2]
    return A, B, Cm, Dm


def fmu_parameters(damping="viscous", excitation="relative", actuators="force", **extra):
    """The FMU parameter values that select a configuration."""
    values = {
        "damping": {"viscous": 1, "rayleigh": 2, "modal": 3}[damping],
        "excitation": {"relative": 1, "large_mass": 2}[excitation],
        "actuators": {"force": 1, "voltage": 2}[actuators],
        "f_sat": 0.0,
    }
    values.update(extra)
    return values


def dlsim(u, step, p=STUDY, **configuration):
    """Outputs y[k] = C x[k] + D u[k] of the plant discretised by SciPy (zero-order hold)."""
    A, B, C, D = plant(p, **configuration)
    Ad, Bd, Cd, Dd, _ = signal.cont2discrete((A, B, C, D), step, method="zoh")
    return signal.dlsim((Ad, Bd, Cd, Dd, step), u)[1]
