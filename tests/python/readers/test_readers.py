"""The structural matrix readers against files that SciPy writes at test time: scipy.io.mmwrite
(Matrix Market) and scipy.io.savemat (MAT v5, dense and sparse, compressed or not). `mvms
convert` writes what our reader saw as Matrix Market with 17 digits; every entry is compared."""

import subprocess

import numpy as np
import pytest
import scipy.io
import scipy.sparse

from harness import ROOT

MVMS = str(ROOT / "target/release/mvms")


def convert(source, target, *extra):
    return subprocess.run([MVMS, "convert", str(source), str(target), *extra], capture_output=True, text=True, timeout=120)


def read_back(path):
    return scipy.io.mmread(str(path)).toarray()


def stiffness(n, seed):
    """A sparse symmetric positive definite matrix with a spread of magnitudes, like a stiffness."""
    rng = np.random.default_rng(seed)
    a = scipy.sparse.random(n, n, density=0.05, random_state=rng) * 1e6
    return (a + a.T + scipy.sparse.identity(n) * 1e7).tocsc()


@pytest.mark.parametrize("symmetry", ["general", "symmetric"])
def test_matrix_market_from_scipy(tmp_path, symmetry):
    k = stiffness(60, 1)
    source = tmp_path / "k.mtx"
    scipy.io.mmwrite(str(source), k, symmetry=symmetry, precision=17)
    done = convert(source, tmp_path / "out.mtx")
    assert done.returncode == 0, done.stderr
    assert np.array_equal(read_back(tmp_path / "out.mtx"), k.toarray())


def test_matrix_market_dense_array_from_scipy(tmp_path):
    m = np.random.default_rng(2).normal(size=(7, 5))
    scipy.io.mmwrite(str(tmp_path / "m.mtx"), m, precision=17)
    done = convert(tmp_path / "m.mtx", tmp_path / "out.mtx")
    assert done.returncode == 0, done.stderr
    assert np.array_equal(read_back(tmp_path / "out.mtx"), m)


@pytest.mark.parametrize("compressed", [False, True])
def test_mat5_dense_and_sparse_from_scipy(tmp_path, compressed):
    rng = np.random.default_rng(3)
    variables = {
        "K": stiffness(80, 4),                                # sparse double
        "M": np.diag(rng.uniform(1, 10, 40)),                  # dense double
        "B": rng.normal(size=(40, 3)),                         # rectangular
        "S": rng.normal(size=(4, 6)).astype(np.float32),       # single precision
        "I": rng.integers(-100, 100, size=(3, 3)).astype(np.int32),
    }
    source = tmp_path / "model.mat"
    scipy.io.savemat(str(source), variables, do_compression=compressed)
    for name, value in variables.items():
        done = convert(source, tmp_path / f"{name}.mtx", "--variable", name)
        assert done.returncode == 0, done.stderr
        expected = value.toarray() if scipy.sparse.issparse(value) else np.asarray(value, dtype=float)
        assert np.array_equal(read_back(tmp_path / f"{name}.mtx"), expected), name


def test_mat5_errors_name_the_file_and_the_problem(tmp_path):
    source = tmp_path / "model.mat"
    scipy.io.savemat(str(source), {"K": np.eye(3), "name": "a string"})
    done = convert(source, tmp_path / "out.mtx", "--variable", "name")
    assert done.returncode != 0 and "model.mat" in done.stderr and "char array" in done.stderr, done.stderr
    done = convert(source, tmp_path / "out.mtx", "--variable", "M")
    assert done.returncode != 0 and "no variable \"M\"" in done.stderr and "K" in done.stderr, done.stderr
    data = source.read_bytes()
    (tmp_path / "cut.mat").write_bytes(data[: len(data) - 40])
    done = convert(tmp_path / "cut.mat", tmp_path / "out.mtx", "--variable", "K")
    assert done.returncode != 0 and "cut.mat" in done.stderr, done.stderr
    (tmp_path / "junk.mat").write_bytes(b"not a mat file" * 20)
    done = convert(tmp_path / "junk.mat", tmp_path / "out.mtx")
    assert done.returncode != 0 and "not a Level 5 MAT-file" in done.stderr, done.stderr
    scipy.io.savemat(str(tmp_path / "c.mat"), {"C": np.eye(2) * (1 + 1j)})
    done = convert(tmp_path / "c.mat", tmp_path / "out.mtx")
    assert done.returncode != 0 and "complex" in done.stderr, done.stderr


def test_matrix_market_errors(tmp_path):
    (tmp_path / "bad.mtx").write_text("%%MatrixMarket matrix coordinate real general\n3 3 2\n1 1 1.0\n4 1 2.0\n")
    done = convert(tmp_path / "bad.mtx", tmp_path / "out.mtx")
    assert done.returncode != 0 and "bad.mtx: line 4" in done.stderr and "row 4 is outside 1..3" in done.stderr, done.stderr


# ---------------------------------------------------------------- Nastran OP4

NASTRAN_PYTHON = ROOT / "target/venv-nastran/bin/python"


def pynastran_write(tmp_path, kind, matrices):
    """Has pyNastran write `matrices` ({name: dense array}) as `kind`; returns the path."""
    import json
    path = tmp_path / f"{kind}.op4"
    spec = {name: {"rows": m.shape[0], "cols": m.shape[1],
                   "entries": [[int(i), int(j), float(m[i, j])] for i, j in zip(*np.nonzero(m))]}
            for name, m in matrices.items()}
    job = tmp_path / f"{kind}.json"
    job.write_text(json.dumps({"kind": kind, "path": str(path), "matrices": spec}))
    done = subprocess.run([str(NASTRAN_PYTHON), str(ROOT / "tests/python/support/nastran_writer.py"), str(job)],
                          capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    return path


def structural(n, seed):
    return stiffness(n, seed).toarray()


@pytest.mark.nastran
@pytest.mark.parametrize("kind", ["op4_dense", "op4_sparse", "op4_bigmat"])
def test_op4_ascii_from_pynastran(tmp_path, kind):
    matrices = {"KAA": structural(30, 5), "MAA": np.diag(np.arange(1.0, 31.0)), "PHI": np.random.default_rng(6).normal(size=(30, 4))}
    path = pynastran_write(tmp_path, kind, matrices)
    for name, expected in matrices.items():
        done = convert(path, tmp_path / f"{name}.mtx", "--variable", name)
        assert done.returncode == 0, done.stderr
        assert np.array_equal(read_back(tmp_path / f"{name}.mtx"), expected), (kind, name)


@pytest.mark.nastran
def test_op4_ascii_single_precision_from_pynastran(tmp_path):
    m = np.random.default_rng(7).normal(size=(6, 5)).astype(np.float32)
    path = pynastran_write(tmp_path, "op4_dense_single", {"A": m.astype(float)})
    done = convert(path, tmp_path / "A.mtx")
    assert done.returncode == 0, done.stderr
    # pyNastran prints the single values with 16 digits, so they read back exactly as floats.
    assert np.array_equal(read_back(tmp_path / "A.mtx"), m.astype(float))


def write_binary_op4(path, matrices, endian, double, layout):
    """A binary OP4 written record by record with scipy.io.FortranFile, from the OUTPUT4 layout:
    header (NCOL, NROW, FORM, TYPE, name), then per column (ICOL, IROW, NW, values) - dense runs,
    or IROW = 0 and strings introduced by IS = IROW + 65536 (L + 1) (normal) or by L + 1, IROW
    (BIGMAT), L counting 4-byte words - and a closing column NCOL + 1."""
    from scipy.io import FortranFile
    integer = np.dtype(endian + "i4")
    real = np.dtype(endian + ("f8" if double else "f4"))
    words = 2 if double else 1
    out = FortranFile(str(path), "w", header_dtype=np.dtype(endian + "u4"))
    for name, m in matrices.items():
        nrow, ncol = m.shape
        header = np.array([ncol, -nrow if layout == "bigmat" else nrow, 2, 2 if double else 1], dtype=integer).tobytes()
        out.write_record(np.frombuffer(header + name.ljust(8).encode(), dtype=np.uint8))
        for j in range(ncol):
            rows = np.nonzero(m[:, j])[0]
            if len(rows) == 0:
                continue
            if layout == "dense":
                first, last = rows[0], rows[-1]
                values = m[first:last + 1, j].astype(real)
                record = np.array([j + 1, first + 1, words * len(values)], dtype=integer).tobytes() + values.tobytes()
            else:
                strings = np.split(rows, np.nonzero(np.diff(rows) != 1)[0] + 1)   # consecutive runs
                body = b""
                for run in strings:
                    values = m[run, j].astype(real)
                    l = words * len(values)
                    if layout == "bigmat":
                        body += np.array([l + 1, run[0] + 1], dtype=integer).tobytes()
                    else:
                        body += np.array([run[0] + 1 + 65536 * (l + 1)], dtype=integer).tobytes()
                    body += values.tobytes()
                record = np.array([j + 1, 0, len(body) // 4], dtype=integer).tobytes() + body
            out.write_record(np.frombuffer(record, dtype=np.uint8))
        closing = np.array([ncol + 1, 1, words], dtype=integer).tobytes() + np.array([1.0], dtype=real).tobytes()
        out.write_record(np.frombuffer(closing, dtype=np.uint8))
    out.close()


@pytest.mark.parametrize("endian", ["<", ">"])
@pytest.mark.parametrize("double", [True, False])
@pytest.mark.parametrize("layout", ["dense", "sparse", "bigmat"])
def test_op4_binary_from_fortranfile(tmp_path, endian, double, layout):
    matrices = {"KAA": structural(40, 8), "B": np.random.default_rng(9).normal(size=(40, 3))}
    if not double:
        matrices = {n: m.astype(np.float32).astype(float) for n, m in matrices.items()}
    path = tmp_path / "m.op4"
    write_binary_op4(path, matrices, endian, double, layout)
    for name, expected in matrices.items():
        done = convert(path, tmp_path / f"{name}.mtx", "--variable", name)
        assert done.returncode == 0, done.stderr
        assert np.array_equal(read_back(tmp_path / f"{name}.mtx"), expected), (endian, double, layout, name)


def test_op4_bad_files(tmp_path):
    good = tmp_path / "good.op4"
    write_binary_op4(good, {"K": structural(10, 10)}, "<", True, "sparse")
    data = good.read_bytes()
    (tmp_path / "cut.op4").write_bytes(data[:-30])
    done = convert(tmp_path / "cut.op4", tmp_path / "out.mtx")
    assert done.returncode != 0 and "cut.op4: record" in done.stderr, done.stderr
    (tmp_path / "text.op4").write_text("       3       3       6       2K       1P,3E23.16\n       1       1       2\n 1.0000000000000000E+00 abc\n")
    done = convert(tmp_path / "text.op4", tmp_path / "out.mtx")
    assert done.returncode != 0 and "text.op4: line 3" in done.stderr and "not a number" in done.stderr, done.stderr
    (tmp_path / "rows.op4").write_text("       2       2       1       2K       1P,3E23.16\n       1       2       2\n 1.0000000000000000E+00 2.0000000000000000E+00\n       3       1       1\n 1.0E+00\n")
    done = convert(tmp_path / "rows.op4", tmp_path / "out.mtx")
    assert done.returncode != 0 and "outside the 2x2 matrix" in done.stderr, done.stderr
    (tmp_path / "header.op4").write_text("this is not an op4 file\n")
    done = convert(tmp_path / "header.op4", tmp_path / "out.mtx")
    assert done.returncode != 0 and "header.op4: line 1" in done.stderr and "not an OP4 header" in done.stderr, done.stderr


# ---------------------------------------------------------------- Nastran DMIG

def dmig_case():
    """A symmetric stiffness on (grid, component) DoFs given by its lower triangle, and a
    rectangular matrix; labels deliberately out of order."""
    rng = np.random.default_rng(11)
    dofs = [(101, 3), (7, 1), (7, 2), (55, 6), (101, 1), (3000, 0)]
    n = len(dofs)
    k = rng.normal(size=(n, n)) * 1e5
    k = k + k.T
    order = sorted(range(n), key=lambda i: dofs[i])            # Nastran's order: grid, then component
    rect_rows = [(1, 1), (1, 2), (4, 3)]
    rect_cols = [(20, 1), (21, 2)]
    b = rng.normal(size=(3, 2))
    b[1, 0] = 0.0
    return dofs, k, order, rect_rows, rect_cols, b


def nastran_real(v, width):
    """Nastran's shorthand real: mantissa and signed exponent without the E (3.+5), fitted to width."""
    for digits in range(width, 0, -1):
        mantissa, exponent = f"{v:.{digits}e}".split("e")
        text = f"{mantissa.rstrip('0')}{int(exponent):+d}"
        if len(text) <= width:
            return text
    raise ValueError(v)


def small_field_dmig(name, form, entries, free=False):
    """DMIG cards in small field (or free field), one column card per column, continuations
    for the entries beyond the first: written from the card layout, not by pyNastran."""
    def card(fields):
        if free:
            return ",".join(fields) + "\n"
        return "".join(f"{f:<8}" for f in fields) + "\n"
    text = card(["DMIG", name, "0", str(form), "2", "2", "", "", "0"])
    columns = {}
    for (gj, cj), (gi, ci), v in entries:
        columns.setdefault((gj, cj), []).append((gi, ci, v))
    for (gj, cj), rows in columns.items():
        groups = [[str(gi), str(ci), nastran_real(v, 8 if not free else 16), ""] for gi, ci, v in rows]
        first = ["DMIG", name, str(gj), str(cj), ""] + groups[0]
        text += card(first)
        rest = groups[1:]
        for k in range(0, len(rest), 2):
            pair = rest[k] + (rest[k + 1] if k + 1 < len(rest) else ["", "", "", ""])
            text += card(["+"] + pair)
    return text


def expected_dmig(dofs, k, lower_only):
    entries = []
    for j, dj in enumerate(dofs):
        for i, di in enumerate(dofs):
            if not lower_only or di >= dj:
                entries.append((dj, di, k[i, j]))
    return entries


@pytest.mark.nastran
@pytest.mark.parametrize("style", ["pynastran_large", "small", "free"])
def test_dmig_from_pynastran_and_hand_written_cards(tmp_path, style):
    import json
    dofs, k, order, rect_rows, rect_cols, b = dmig_case()
    sym_entries = expected_dmig(dofs, k, lower_only=True)
    rect_entries = [(rect_cols[j], rect_rows[i], b[i, j]) for j in range(2) for i in range(3) if b[i, j] != 0]
    path = tmp_path / "model.pch"
    if style == "pynastran_large":
        labels = sorted(dofs)
        spec = {"KAAX": {"form": 6, "row_labels": labels, "col_labels": labels,
                         "entries": [[labels.index(di), labels.index(dj), v] for dj, di, v in sym_entries]},
                "BR": {"form": 2, "row_labels": rect_rows, "col_labels": rect_cols,
                       "entries": [[rect_rows.index(di), rect_cols.index(dj), v] for dj, di, v in rect_entries]}}
        job = tmp_path / "dmig.json"
        job.write_text(json.dumps({"kind": "dmig", "path": str(path), "matrices": spec}))
        done = subprocess.run([str(NASTRAN_PYTHON), str(ROOT / "tests/python/support/nastran_writer.py"), str(job)],
                              capture_output=True, text=True, timeout=300)
        assert done.returncode == 0, done.stderr
        tolerance = 1e-9        # pyNastran's large field keeps 11 significant digits
    else:
        free = style == "free"
        path.write_text("$ written from the DMIG card layout\n" + small_field_dmig("KAAX", 6, sym_entries, free)
                        + small_field_dmig("BR", 2, rect_entries, free))
        # Shorthand reals keep 4 to 5 significant digits in 8 characters, 12 in 16.
        tolerance = 1e-3 if not free else 1e-11
    done = convert(path, tmp_path / "k.mtx", "--variable", "KAAX")
    assert done.returncode == 0, done.stderr
    ours = read_back(tmp_path / "k.mtx")
    expected = k[np.ix_(order, order)]
    assert np.allclose(ours, expected, rtol=tolerance, atol=0) and np.array_equal(ours, ours.T)
    done = convert(path, tmp_path / "b.mtx", "--variable", "BR")
    assert done.returncode == 0, done.stderr
    assert np.allclose(read_back(tmp_path / "b.mtx"), b, rtol=tolerance, atol=0)


def test_dmig_bad_cards(tmp_path):
    bad = tmp_path / "bad.pch"
    bad.write_text("DMIG    K       0       6       2       2                       0\n"
                   "DMIG    K       1       1               1       1       1.0\n"
                   "DMIG    K       2       1               1       1       2.0\n"
                   "DMIG    K       1       1               2       1       2.0\n")
    done = convert(bad, tmp_path / "out.mtx")
    assert done.returncode != 0 and "bad.pch: line" in done.stderr and "one triangle" in done.stderr, done.stderr
    bad.write_text("DMIG    K       1       1               1       1       1.0\n")
    done = convert(bad, tmp_path / "out.mtx")
    assert done.returncode != 0 and "before its header" in done.stderr, done.stderr
    bad.write_text("DMIG    K       0       6       2       2                       0\n"
                   "DMIG    K       1       9               1       1       1.0\n")
    done = convert(bad, tmp_path / "out.mtx")
    assert done.returncode != 0 and "component 9" in done.stderr, done.stderr
