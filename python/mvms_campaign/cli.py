"""`mvms-campaign run FILE --output DIR [--scheduler tcp://HOST:PORT]`."""

import argparse
import sys

from .runner import find_mvms, run_campaign


def main(argv=None):
    parser = argparse.ArgumentParser(prog="mvms-campaign", description=__doc__)
    commands = parser.add_subparsers(dest="command", required=True)
    run = commands.add_parser("run", help="run a campaign's cases on a Dask cluster")
    run.add_argument("file", help="the campaign file (TOML, docs/campaigns.md)")
    run.add_argument("--output", required=True, help="the results folder (results.db), as for mvms campaign run")
    run.add_argument("--scheduler", help="an existing dask.distributed scheduler, tcp://HOST:PORT "
                                         "(default: a LocalCluster on this machine)")
    run.add_argument("--workers", type=int, default=None, help="workers of the LocalCluster (default: one per core)")
    run.add_argument("--mvms", help="the mvms binary (default: $MVMS, else mvms on PATH); the workers run it "
                                    "at the same path")
    run.add_argument("--restart", action="store_true", help="discard results of another version of the file")
    run.add_argument("--report", action="store_true", help="write DIR/report/index.html at the end")
    arguments = parser.parse_args(argv)
    try:
        mvms = find_mvms(arguments.mvms)
    except RuntimeError as error:
        print(f"mvms-campaign: {error}", file=sys.stderr)
        return 1
    from distributed import Client, LocalCluster
    if arguments.scheduler:
        client = Client(arguments.scheduler)
        cluster = None
    else:
        cluster = LocalCluster(n_workers=arguments.workers, threads_per_worker=1, processes=True)
        client = Client(cluster)
    try:
        written = run_campaign(arguments.file, arguments.output, client, mvms=mvms,
                               restart=arguments.restart, report=arguments.report)
    except RuntimeError as error:
        print(f"mvms-campaign: {error}", file=sys.stderr)
        return 1
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    print(f"{arguments.output}: {written} records received", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
