"""The structural pipeline's commands (README, "The structural pipeline") against SciPy on the
matrices they write: the reference model's modes and effective masses, and the Craig-Bampton
reduction's frequencies against the full model's."""

import pathlib
import re
import subprocess

import numpy as np
import pytest
import scipy.io
import scipy.linalg
import scipy.sparse.linalg

ROOT = pathlib.Path(__file__).resolve().parents[3]
MVMS = str(ROOT / "target/release/mvms")


def readme_commands():
    readme = (ROOT / "README.md").read_text()
    block = [b for b in re.findall(r"```sh\n(.*?)```", readme, re.S) if "mvms reference" in b][0]
    return [line.replace("target/release/mvms", MVMS).split() for line in block.strip().splitlines()]


@pytest.fixture(scope="module")
def pipeline(tmp_path_factory):
    folder = tmp_path_factory.mktemp("structure")
    outputs = []
    for command in readme_commands():
        done = subprocess.run(command, cwd=folder, capture_output=True, text=True, timeout=600)
        assert done.returncode == 0, done.stderr
        outputs.append(done.stdout)
    return folder, outputs


def dense(path):
    return scipy.io.mmread(str(path)).toarray()


def test_modal_table_agrees_with_scipy(pipeline):
    folder, outputs = pipeline
    # SciPy's shift-invert Lanczos (ARPACK) on the sparse matrices. A dense eigh of these
    # matrices is not a fair peer: its absolute error is eps times the largest eigenvalue
    # (stiff short links, ~1e14 rad^2/s^2), which is 1e-4 of the 0.4 Hz modes.
    k = scipy.io.mmread(str(folder / "ref_fixed/stiffness.mtx")).tocsc()
    m = scipy.io.mmread(str(folder / "ref_fixed/mass.mtx")).tocsc()
    r = dense(folder / "ref_fixed/influence.mtx")
    w2, phi = scipy.sparse.linalg.eigsh(k, k=20, M=m, sigma=0, which="LM")
    order = np.argsort(w2)
    w2, phi = w2[order], phi[:, order]
    within = w2 <= (2 * np.pi * 60.0) ** 2
    w2, phi = w2[within], phi[:, within]
    frequencies = np.sqrt(w2) / (2 * np.pi)
    rows = [line.split() for line in outputs[1].splitlines() if re.match(r"\s*\d+\s", line)]
    assert len(rows) == len(frequencies)
    ours = np.array([[float(x) for x in row] for row in rows])
    # Printed with 6 decimals; ARPACK itself varies by a few 1e-7 between random starts.
    np.testing.assert_allclose(ours[:, 1], frequencies, rtol=2e-6, atol=6e-7)
    # Effective-mass shares [2.40]: (phi^T M r)^2 / (r^T M r), per direction, in %.
    gamma = phi.T @ m @ r
    shares = 100 * gamma**2 / np.diag(r.T @ m @ r)
    for d in range(6):
        # Each degenerate pair (the x/y modes of a symmetric structure) has no unique split
        # between T1 and T2, so the pairs are compared summed.
        for first, second in [(0, 1), (4, 5), (7, 8), (10, 11)]:
            ours[first, 2 + 2 * d] += ours[second, 2 + 2 * d]
            ours[second, 2 + 2 * d] = 0.0
            shares[first, d] += shares[second, d]
            shares[second, d] = 0.0
        np.testing.assert_allclose(ours[:, 2 + 2 * d], shares[:, d], atol=2e-3)
    # The study's first ten modes (docs/models.md 2.1) and its vertical shares.
    study = [0.396, 0.397, 0.454, 0.601, 0.637, 0.640, 0.928, 1.139, 1.141, 1.347]
    np.testing.assert_allclose(frequencies[:10], study, rtol=0.05)
    assert abs(shares[2, 2] - 62.5) < 1.5 and abs(shares[6, 2] - 2.9) < 0.3


def test_craig_bampton_reduction_agrees_with_the_full_model(pipeline):
    folder, outputs = pipeline
    assert "52 interface DoFs" in outputs[3], outputs[3]
    mcb, kcb = dense(folder / "ref_cb/mass_cb.mtx"), dense(folder / "ref_cb/stiffness_cb.mtx")
    modal = np.loadtxt(folder / "ref_cb/fixed_interface_modes.csv", delimiter=",", skiprows=1, ndmin=2)[:, 1]
    nb = mcb.shape[0] - len(modal)
    assert nb == 52 and len(modal) > 20 and modal.max() <= 500.0
    # [2.9-2.10]: identity on the modal block, K_CB block diagonal with Omega^2.
    np.testing.assert_allclose(mcb[nb:, nb:], np.eye(len(modal)), atol=1e-9)
    np.testing.assert_allclose(np.diag(kcb)[nb:], (2 * np.pi * modal) ** 2, rtol=1e-12)
    assert np.abs(kcb[:nb, nb:]).max() <= 1e-8 * np.abs(kcb).max()
    boundary = []
    for line in (folder / "ref_free/interface.txt").read_text().splitlines():
        fields = line.split("#")[0].split()
        if len(fields) == 1:
            boundary.append(int(fields[0]) - 1)
    # Hold the feet (rows in the interface file) and compare the CB model, feet held, with
    # the full model held at its feet: every mode below 200 Hz within 0.5 %.
    feet = list(range(24, 33))  # after the 24 actuator DoFs, as interface.txt lists them
    keep = [i for i in range(mcb.shape[0]) if i not in feet]
    cb_w2 = scipy.linalg.eigh(kcb[np.ix_(keep, keep)], mcb[np.ix_(keep, keep)], eigvals_only=True)
    kf, mf = dense(folder / "ref_fixed/stiffness.mtx"), dense(folder / "ref_fixed/mass.mtx")
    full_w2 = scipy.linalg.eigh(kf, mf, eigvals_only=True, subset_by_value=(-np.inf, (2 * np.pi * 200.0) ** 2))
    ours = np.sqrt(np.abs(cb_w2[: len(full_w2)])) / (2 * np.pi)
    full = np.sqrt(full_w2) / (2 * np.pi)
    assert len(full) > 25
    np.testing.assert_allclose(ours, full, rtol=5e-3)
    assert len(boundary) == 16  # 9 feet rows, the MPLAT centre's 6, the VIBISIO centre's z


def test_reduce_refuses_bad_input_with_reasons(tmp_path, pipeline):
    folder, _ = pipeline
    k = folder / "ref_free/stiffness.mtx"
    m = folder / "ref_free/mass.mtx"
    bad_row = tmp_path / "interface.txt"
    bad_row.write_text("1\n999999\n")
    done = subprocess.run([MVMS, "reduce", "--stiffness", str(k), "--mass", str(m), "--interface", str(bad_row), "--output", str(tmp_path / "o")], capture_output=True, text=True, timeout=120)
    assert done.returncode != 0 and "line 2" in done.stderr and "outside" in done.stderr, done.stderr
    skew = scipy.io.mmread(str(k)).tolil().astype(float)
    skew[0, 1] += 1e3
    scipy.io.mmwrite(str(tmp_path / "skew.mtx"), skew)
    done = subprocess.run([MVMS, "reduce", "--stiffness", str(tmp_path / "skew.mtx"), "--mass", str(m), "--interface", str(bad_row), "--output", str(tmp_path / "o")], capture_output=True, text=True, timeout=120)
    assert done.returncode != 0 and "not symmetric" in done.stderr, done.stderr
    done = subprocess.run([MVMS, "modes", "--stiffness", str(k), "--mass", str(m)], capture_output=True, text=True, timeout=120)
    assert done.returncode != 0 and "rigid-body motion" in done.stderr, done.stderr
