"""SciPy's solve_continuous_are on the problems a Rust test writes (JSON in, JSON out)."""

import json
import sys

import numpy as np
from scipy.linalg import solve_continuous_are

problems = json.load(open(sys.argv[1]))
solutions = []
for p in problems:
    a, b, q = (np.array(p[k]) for k in ("a", "b", "q"))
    x = solve_continuous_are(a, b, q, np.eye(b.shape[1]))
    solutions.append(x.tolist())
json.dump(solutions, open(sys.argv[2], "w"))
