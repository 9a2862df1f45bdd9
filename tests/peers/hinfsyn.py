"""The peer of tests/hinf.rs: python-control's hinfsyn (SLICOT SB10AD through slycot) on the
problems the Rust test writes, and an independent check of our controllers: python-control
forms the closed loop F_l(P, K) itself, reports its poles and sweeps its largest singular value
densely over frequency. JSON in, JSON out."""

import json
import multiprocessing
import sys

import numpy as np
import control as ct


def realisation(problem):
    a, b, c, d = (np.array(problem[k], dtype=float) for k in "ABCD")
    plant = ct.ss(a, b, c, d)
    return ct.minreal(plant, verbose=False) if problem.get("minimal") else plant


def hinfsyn_gamma(problem, queue):
    _, closed, gamma, _ = ct.hinfsyn(realisation(problem), problem["measurements"], problem["controls"])
    queue.put((float(gamma), peak_gain(closed)))


def sb10ad_bisection_gamma(problem, queue):
    """SB10AD itself with JOB = 1 (bisection only) from gamma = 1e8: hinfsyn asks for JOB = 3
    (bisection, then a scan towards zero) from gamma = 1e100, and that scan can run for minutes."""
    from slycot import sb10ad
    plant = realisation(problem)
    a, b, c, d = plant.A, plant.B, plant.C, plant.D
    n, m, p = a.shape[0], b.shape[1], c.shape[0]
    out = sb10ad(n, m, p, problem["controls"], problem["measurements"], 1e8, a, b, c, d, job=1)
    queue.put((float(out[0]), peak_gain(ct.ss(*out[5:9]))))


def in_child(target, problem, timeout):
    """SLICOT runs in a child process so that a long run can be stopped."""
    queue = multiprocessing.Queue()
    worker = multiprocessing.Process(target=target, args=(problem, queue))
    worker.start()
    worker.join(timeout)
    if worker.is_alive():
        worker.terminate()
        return None
    if worker.exitcode != 0 or queue.empty():
        return None
    return queue.get()


def slycot_gamma(problem):
    """(gamma SB10AD reports, the peak its own closed loop reaches, how it was obtained).
    The matrices as given first, then python-control's minimal realisation of the same plant."""
    for minimal in (False, True):
        attempt = dict(problem, minimal=minimal)
        form = "minimal realisation" if minimal else "matrices as given"
        answer = in_child(hinfsyn_gamma, attempt, 15.0)
        if answer is not None:
            return answer + (f"hinfsyn, {form}",)
        answer = in_child(sb10ad_bisection_gamma, attempt, 15.0)
        if answer is not None:
            return answer + (f"sb10ad job=1, {form} (hinfsyn did not finish in 15 s)",)
    return None, None, "neither hinfsyn nor sb10ad job=1 finished"


def peak_gain(closed):
    """The largest singular value over a dense logarithmic sweep and every pole's frequency."""
    poles = np.linalg.eigvals(closed.A) if closed.nstates else np.array([])
    omegas = np.concatenate([[0.0], np.logspace(-5, 6, 20001), np.abs(poles), np.abs(poles.imag)])
    A, B, C, D = closed.A, closed.B, closed.C, closed.D
    identity = np.eye(A.shape[0])
    return float(max(np.linalg.svd(C @ np.linalg.solve(1j * w * identity - A, B) + D, compute_uv=False)[0]
                     for w in omegas))


def closed_loop_check(problem, controller):
    a, b, c, d = (np.array(problem[k], dtype=float) for k in "ABCD")
    plant = ct.ss(a, b, c, d)
    k = ct.ss(*(np.atleast_2d(np.array(controller[m], dtype=float)) for m in "ABCD"))
    closed = plant.lft(k, nu=problem["controls"], ny=problem["measurements"])
    poles = np.linalg.eigvals(closed.A)
    return float(np.max(poles.real)), peak_gain(closed)


def main():
    problems = json.load(open(sys.argv[1]))
    answers = []
    for p in problems:
        gamma, achieved, how = slycot_gamma(p)
        abscissa, peak = closed_loop_check(p, p["ours"])
        answers.append({"slycot_gamma": gamma, "slycot_achieved": achieved, "slycot_how": how,
                        "closed_loop_abscissa": abscissa, "closed_loop_peak": peak})
    json.dump(answers, open(sys.argv[2], "w"))


if __name__ == "__main__":
    main()
