"""Run under target/venv-nastran (pyNastran needs numpy < 2.4): writes the OP4 and DMIG files
that tests/python/readers/test_readers.py reads back with our readers. Arguments: a JSON file of
{"kind": ..., "path": ..., "matrices": {name: {"rows", "cols", "entries": [[i, j, v], ...]}}}."""

import json
import sys

import numpy as np
import scipy.sparse as sp
from pyNastran.op4.op4 import OP4
import pyNastran.op4.op4 as op4_module


def matrix(spec):
    rows, cols, entries = spec["rows"], spec["cols"], spec["entries"]
    i, j, v = (np.array([e[k] for e in entries]) for k in range(3))
    return sp.coo_matrix((v.astype(float), (i.astype(int), j.astype(int))), shape=(rows, cols))


job = json.load(open(sys.argv[1]))
kind, path = job["kind"], job["path"]
if kind == "op4_dense":
    OP4().write_op4(path, {n: (2, matrix(m).toarray()) for n, m in job["matrices"].items()}, is_binary=False)
elif kind == "op4_dense_single":
    OP4().write_op4(path, {n: (2, matrix(m).toarray().astype(np.float32)) for n, m in job["matrices"].items()},
                    is_binary=False, precision="single")
elif kind in ("op4_sparse", "op4_bigmat"):
    with open(path, "w") as f:
        for name, m in job["matrices"].items():
            op4_module._write_sparse_matrix_ascii(f, name, matrix(m), form=2, is_big_mat=kind == "op4_bigmat")
elif kind == "dmig":
    # Each matrix: "form" (1, 2, 6), "rows"/"cols" as (grid, component) labels, entries by index.
    from pyNastran.bdf.bdf import BDF
    model = BDF(debug=None)
    for name, m in job["matrices"].items():
        gcj = [tuple(m["col_labels"][e[1]]) for e in m["entries"]]
        gci = [tuple(m["row_labels"][e[0]]) for e in m["entries"]]
        values = [e[2] for e in m["entries"]]
        model.add_dmig(name, m["form"], 2, 2, 0, 0, gcj, gci, values)
    model.write_bdf(path, size=16, is_double=True)
else:
    raise SystemExit(f"unknown kind {kind}")
