"""The cases of a campaign as Dask tasks.

The client (this process) owns the results database: it asks `mvms campaign plan` what is
left, runs the baseline first, sends each grid case and each search to the cluster, and
writes every record that comes back with `mvms campaign ingest`, as soon as it comes back.
A worker runs `mvms campaign case` or `mvms campaign search` and returns its JSON lines; it
needs the `mvms` binary and the campaign's files at the same paths as the client. A task
whose worker is lost is run again elsewhere (the cases are pure functions of the campaign
file and their id), and `ingest` skips a record it already holds.
"""

import json
import os
import shutil
import subprocess
import sys


def _mvms(mvms, *arguments, stdin=None):
    done = subprocess.run([mvms, "campaign", *map(str, arguments)], input=stdin, capture_output=True, text=True)
    if done.returncode != 0:
        raise RuntimeError(f"mvms campaign {arguments[0]}: {done.stderr.strip()}")
    return done


def run_case(mvms, campaign, case_id, baseline):
    """On a worker: one case, as the JSON line `mvms campaign case` prints."""
    arguments = ["case", campaign, "--id", case_id] + (["--baseline", baseline] if baseline else [])
    return _mvms(mvms, *arguments).stdout


def run_search(mvms, campaign, index, baseline):
    """On a worker: one search, its evaluations and result as JSON lines."""
    arguments = ["search", campaign, "--index", index] + (["--baseline", baseline] if baseline else [])
    return _mvms(mvms, *arguments).stdout


def find_mvms(mvms=None):
    found = mvms or os.environ.get("MVMS") or shutil.which("mvms")
    if not found:
        raise RuntimeError("no mvms binary: pass --mvms PATH, set MVMS, or put mvms on PATH")
    return os.path.abspath(found)


def run_campaign(campaign, output, client, mvms=None, restart=False, report=False, log=sys.stderr):
    """Runs `campaign` (a path) into `output` on the cluster behind `client`; returns the
    number of records the workers sent back (a record the database held already is skipped)."""
    mvms = find_mvms(mvms)
    campaign, output = os.path.abspath(campaign), os.path.abspath(output)
    plan = json.loads(_mvms(mvms, "plan", campaign, "--output", output, *(["--restart"] if restart else [])).stdout)

    # Task keys name the campaign's version, so that two campaigns can share a cluster.
    prefix = f"mvms-{plan['digest']}"

    def ingest(lines):
        _mvms(mvms, "ingest", campaign, "--output", output, stdin=lines)
        return sum(1 for line in lines.splitlines() if line.strip())

    written = 0
    from distributed import as_completed
    # The baselines first: every other case is compared with one of them.
    for future in as_completed([client.submit(run_case, mvms, campaign, case_id, None,
                                              key=f"{prefix}-baseline{case_id}", retries=3)
                                for case_id in plan["baselines"]]):
        written += ingest(future.result())
    baseline = (_mvms(mvms, "baseline", campaign, "--output", output).stdout.strip()
                if plan["has_baseline"] else None)
    futures = [client.submit(run_case, mvms, campaign, case_id, baseline, key=f"{prefix}-case-{case_id}", retries=3)
               for case_id in plan["cases"]]
    futures += [client.submit(run_search, mvms, campaign, index, baseline, key=f"{prefix}-search-{index}", retries=3)
                for index in plan["searches"]]
    done = 0
    for future in as_completed(futures):
        written += ingest(future.result())
        done += 1
        print(f"{done} of {len(futures)} tasks done", file=log, flush=True)
    if report:
        _mvms(mvms, "report", output)
    return written

