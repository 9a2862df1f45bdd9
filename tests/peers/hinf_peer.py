"""Times python-control's hinfsyn (SB10AD through slycot) on the problems benches/hinf.rs
writes; prints JSON. hinfsyn runs SB10AD with JOB = 3 from gamma = 1e100; where that does not
finish within 60 s, SB10AD with JOB = 1 (bisection only) from gamma = 1e8 is timed instead."""

import json
import multiprocessing
import sys
import time

import numpy as np
import control as ct


def timed(problem, job, queue):
    a, b, c, d = (np.array(problem[k], dtype=float) for k in "ABCD")
    if job == 3:
        plant = ct.ss(a, b, c, d)
        start = time.perf_counter()
        _, _, gamma, _ = ct.hinfsyn(plant, problem["measurements"], problem["controls"])
        queue.put((time.perf_counter() - start, float(gamma)))
    else:
        from slycot import sb10ad
        start = time.perf_counter()
        out = sb10ad(a.shape[0], b.shape[1], c.shape[0], problem["controls"], problem["measurements"], 1e8, a, b, c, d, job=1)
        queue.put((time.perf_counter() - start, float(out[0])))


def measure(problem, job, timeout=60.0):
    queue = multiprocessing.Queue()
    worker = multiprocessing.Process(target=timed, args=(problem, job, queue))
    worker.start()
    worker.join(timeout)
    if worker.is_alive():
        worker.terminate()
        return None
    return None if queue.empty() else queue.get()


results = []
for p in json.load(open(sys.argv[1])):
    answer = measure(p, 3)
    how = "hinfsyn"
    if answer is None:
        answer, how = measure(p, 1), "sb10ad job=1 (hinfsyn did not finish in 60 s)"
    seconds, gamma = answer if answer else (float("nan"), float("nan"))
    results.append({"seconds": seconds, "gamma": gamma, "how": how})
print(json.dumps(results))
