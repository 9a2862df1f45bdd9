"""The SciPy peer of benches/craig_bampton.rs: the same Craig-Bampton reduction on the matrices
it wrote. Constraint modes by scipy.sparse.linalg.splu of K_ii, fixed-interface modes by eigsh
in shift-invert mode (sigma = 0), asked for as many modes as ours found plus ten and then
cut at the same frequency. Prints the time (matrices already read), the peak memory and the
largest frequency difference to ours."""

import sys
import time

import numpy as np
import scipy.io
import scipy.sparse.linalg

folder, cut_off = sys.argv[1], float(sys.argv[2])
k = scipy.io.mmread(f"{folder}/stiffness.mtx").tocsc()
m = scipy.io.mmread(f"{folder}/mass.mtx").tocsc()
boundary = np.loadtxt(f"{folder}/interface.txt", dtype=int) - 1
ours = np.loadtxt(f"{folder}/ours.txt", ndmin=1)
interior = np.setdiff1d(np.arange(k.shape[0]), boundary)

start = time.perf_counter()
k_ii = k[interior][:, interior].tocsc()
m_ii = m[interior][:, interior].tocsc()
k_ib = k[interior][:, boundary].toarray()
psi = -scipy.sparse.linalg.splu(k_ii).solve(k_ib)
w2, phi = scipy.sparse.linalg.eigsh(k_ii, k=len(ours) + 10, M=m_ii, sigma=0.0, which="LM")
frequencies = np.sort(np.sqrt(np.abs(w2)) / (2 * np.pi))
frequencies = frequencies[frequencies <= cut_off]
seconds = time.perf_counter() - start

# VmHWM, not getrusage's ru_maxrss: on Linux that survives execve and would report the Rust
# parent's peak.
peak_mib = next(float(line.split()[1]) for line in open("/proc/self/status") if line.startswith("VmHWM:")) / 1024.0
print(f"scipy (splu + eigsh shift-invert):     {seconds:8.2f} s, {len(frequencies)} fixed-interface modes to {cut_off:g} Hz, peak memory {peak_mib:.0f} MiB (reading the files included)")
print(f"scipy_seconds {seconds}")
if len(frequencies) == len(ours):
    print(f"largest relative frequency difference to ours: {np.max(np.abs(frequencies / ours - 1)):.2e}")
else:
    print(f"mode counts differ: scipy {len(frequencies)}, ours {len(ours)}")
