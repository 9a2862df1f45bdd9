"""An independent reader of the plant files the structural FMUs carry (format: the module
documentation of src/io/plant_data.rs), and their frequency responses computed directly from
the matrices with NumPy/SciPy: the reference the FMUs' time-domain responses are checked
against."""

import struct

import numpy as np
import scipy.linalg

from harness import ROOT

DATA = ROOT / "data"


def fnv1a(data):
    h = 0xCBF29CE484222325
    for b in data:
        h = ((h ^ b) * 0x100000001B3) & 0xFFFFFFFFFFFFFFFF
    return h


class Plant:
    def __init__(self, path):
        raw = open(path, "rb").read()
        assert raw[:8] == b"MVMSPLNT"
        body, digest = raw[:-8], struct.unpack("<Q", raw[-8:])[0]
        assert fnv1a(body) == digest, "checksum"
        at = 8
        version, n, flags, groups, modal, ports = struct.unpack_from("<6I", body, at)
        at += 24
        assert version in (1, 2)

        def matrix():
            nonlocal at
            m = np.frombuffer(body, "<f8", n * n, at).reshape((n, n), order="F").copy()
            at += 8 * n * n
            return m

        def text():
            nonlocal at
            (length,) = struct.unpack_from("<H", body, at)
            at += 2
            value = body[at:at + length].decode()
            at += length
            return value

        def u32s(count):
            nonlocal at
            values = list(struct.unpack_from(f"<{count}I", body, at))
            at += 4 * count
            return values

        self.n = n
        self.mass, self.stiffness = matrix(), matrix()
        self.damping = matrix() if flags & 1 else None
        self.ground = []
        for _ in range(groups):
            name = text()
            (count,) = u32s(1)
            self.ground.append((name, u32s(count)))
        self.modal = u32s(modal)
        self.ports = {}
        for _ in range(ports):
            name = text()
            self.ports[name] = np.frombuffer(body, "<f8", n, at).copy()
            at += 8 * n
        self.description = text()
        # Where the defaults' count is: what a test that forges a default rewrites.
        self.defaults_at = at
        (count,) = u32s(1)
        self.defaults = {}
        for _ in range(count):
            name = text()
            self.defaults[name] = struct.unpack_from("<d", body, at)[0]
            at += 8
        # Version 2: the stored eigen-decompositions of the system matrix's coupled components,
        # as (matrix digest, V, [(first column, size, 2x2 entries)]).
        self.decompositions = []
        if version >= 2:
            (count,) = u32s(1)
            for _ in range(count):
                (matrix_digest,) = struct.unpack_from("<Q", body, at)
                at += 8
                (size,) = u32s(1)
                vectors = np.frombuffer(body, "<f8", size * size, at).reshape((size, size), order="F").copy()
                at += 8 * size * size
                (blocks,) = u32s(1)
                listed = []
                for _ in range(blocks):
                    first, width = u32s(2)
                    listed.append((first, width, struct.unpack_from("<4d", body, at)))
                    at += 32
                self.decompositions.append((matrix_digest, vectors, listed))
        assert at == len(body)

    def tied(self):
        """(T, free): u = T u_tied, each ground group's rows tied to one DoF after the free ones."""
        grounded = {r: g for g, (_, rows) in enumerate(self.ground) for r in rows}
        free = [r for r in range(self.n) if r not in grounded]
        size = len(free) + len(self.ground)
        T = np.zeros((self.n, size))
        for new, r in enumerate(free):
            T[r, new] = 1.0
        for r, g in grounded.items():
            T[r, len(free) + g] = 1.0
        return T, len(free)


def assembled(plant, xi=0.05, mass_ratio=1e6, k0=1.0):
    """The FMUs' model of the plant, in NumPy: the ground rows tied to one DoF per direction,
    each carrying a large mass (mass_ratio times the structure's mass in that direction, from
    the static ground-motion shape) on a spring k0, and damping ratio xi on every undamped mode.
    Returns (T, M, K, C, ground) with ground[name] = (row, m0)."""
    T, free = plant.tied()
    M, K = T.T @ plant.mass @ T, T.T @ plant.stiffness @ T
    size = M.shape[0]
    ground = {}
    for g, (name, _) in enumerate(plant.ground):
        row = free + g
        s = np.zeros(size)
        s[row] = 1.0
        s[:free] = -np.linalg.solve(K[:free, :free], K[:free, row])
        m0 = mass_ratio * s @ M @ s
        M[row, row] += m0
        K[row, row] += k0
        ground[name] = (row, m0)
    w2, phi = scipy.linalg.eigh(K, M)
    C = M @ phi @ np.diag(2 * xi * np.sqrt(np.maximum(w2, 0.0))) @ phi.T @ M
    return T, M, K, C, ground


def transmissibility(plant, f, outputs, ground="z", xi=0.05, mass_ratio=1e6, k0=1.0, coils=None):
    """a_out / a0 along the named ports for ground acceleration in group `ground`, on the
    `assembled` plant, optionally with shorted voice coils (coils = (L, R, mu, actuator port
    names)): f = -mu^2 / (R + j w L) v_rel."""
    T, M, K, C, groups = assembled(plant, xi, mass_ratio, k0)
    drive, m_drive = groups[ground]
    P = np.array([T.T @ plant.ports[name] for name in outputs])
    coil_ports = [T.T @ plant.ports[name] for name in (coils[3] if coils else [])]
    F = np.zeros(M.shape[0])
    F[drive] = m_drive
    result = np.empty((len(outputs), len(f)), dtype=complex)
    for k, fk in enumerate(f):
        omega = 2 * np.pi * fk
        Z = K - omega**2 * M + 1j * omega * C
        if coils:
            L, R, mu, _ = coils
            for p in coil_ports:
                Z += 1j * omega * mu**2 / (R + 1j * omega * L) * np.outer(p, p)
        u = np.linalg.solve(Z, F)
        result[:, k] = -(omega**2) * (P @ u)
    return result
