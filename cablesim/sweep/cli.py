"""``cablesim sweep SWEEP.toml [--out DIR] [--workers N] [--scheduler ADDR] [--duration S]
[--plugin FILE.py|MODULE ...]`` (every worker loads the plug-ins too).

Exit codes: 0 every case completed; 1 a case did not (diverged, failed, error); 2 bad input
(invalid sweep file or case, one ``FILE:LINE: path: reason`` line per problem; unwritable output
folder; unreachable scheduler); 130 interrupted.
"""

from __future__ import annotations

import argparse
import os
import sys

__all__ = ["add_cli_arguments", "cli_main"]

_EXIT_BAD_INPUT = 2


def add_cli_arguments(parser: argparse.ArgumentParser) -> None:
    """The ``sweep`` command's arguments."""
    from cablesim.sweep.execute import ENV_SCHEDULER

    parser.description = (
        "Run a scenario over a parameter grid or random samples; write DIR/results.csv and "
        "DIR/cases/<case id>.mcap. A rerun skips the cases already finished."
    )
    parser.add_argument("file", metavar="SWEEP", help="sweep file (.toml)")
    parser.add_argument(
        "--out", metavar="DIR", help="results folder (default: [run] out, else out/<file stem>)"
    )
    parser.add_argument(
        "--workers",
        type=int,
        metavar="N",
        help="local worker processes (default: [run] workers, else the CPU count)",
    )
    parser.add_argument(
        "--scheduler",
        metavar="ADDR",
        default=os.environ.get(ENV_SCHEDULER) or None,
        help=f"run on the Dask cluster at ADDR (tcp://host:port; default ${ENV_SCHEDULER}); "
        "'local' for the local pool",
    )
    parser.add_argument(
        "--duration", type=float, metavar="S", help="simulated time [s] of every case"
    )
    parser.add_argument("--force", action="store_true", help="rerun the finished cases too")
    parser.add_argument("--quiet", action="store_true", help="no progress bar and no summary")
    from cablesim.cli import add_plugin_argument

    add_plugin_argument(parser)


def cli_main(args: argparse.Namespace) -> int:
    """Run the sweep; returns the exit code."""
    if args.workers is not None and args.workers < 1:
        _error(f"--workers: expected an integer >= 1, got {args.workers}")
        return _EXIT_BAD_INPUT
    scheduler = None if args.scheduler in (None, "", "local") else args.scheduler
    if scheduler is None:
        from cablesim.sweep.pool import worker_context

        worker_context()  # first: the fork server imports while this process reads the sweep
    from cablesim.cli import load_cli_plugins

    if not load_cli_plugins(args):
        return _EXIT_BAD_INPUT
    from cablesim.runner import OutputNotWritable
    from cablesim.sweep.execute import SchedulerUnavailable, run_sweep
    from cablesim.sweep.spec import SweepError

    try:
        result = run_sweep(
            args.file,
            out_dir=args.out,
            workers=args.workers,
            scheduler=scheduler,
            duration=args.duration,
            quiet=args.quiet,
            force=args.force,
        )
    except SweepError as err:
        _error(str(err))
        return _EXIT_BAD_INPUT
    except (OutputNotWritable, SchedulerUnavailable) as err:
        _error(f"{args.file}: {err}")
        return _EXIT_BAD_INPUT
    if not args.quiet:
        # the failures were printed as they happened; results.csv has them all
        failed = len(result.failed)
        print(
            f"{result.total} cases: {result.total - failed} completed, {failed} not "
            f"({result.ran} run now in {result.wall_time_s:.1f} s, {result.cases_per_s:.2f} "
            f"cases/s; {result.skipped} finished before); {result.results_path}"
        )
    if result.interrupted:
        _error("interrupted: rerun the same command to finish the remaining cases")
    return result.exit_code


def _error(message: str) -> None:
    for line in str(message).splitlines() or [""]:
        print(line, file=sys.stderr)
