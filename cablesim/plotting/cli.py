"""``cablesim plot FILE.mcap [-o DIR] [--format png|pdf|svg] [--dpi N]``: write a log's figures.

Exit codes: 0 written; 2 bad input (unreadable log, unwritable output folder), one line on stderr.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from cablesim.plotting.figure_sets import FORMATS, plot_log
from cablesim.plotting.style import DPI
from cablesim.recording import RecordingError

__all__ = ["add_cli_arguments", "cli_main"]

EXIT_BAD_INPUT = 2


def add_cli_arguments(parser: argparse.ArgumentParser) -> None:
    """The ``plot`` command's arguments."""
    parser.description = (
        "Write paper-style figures of a log: the robot's paper figures (cddr_scara, "
        "planar_elastic, kntu_cdrpm) or a generic set, plus tensions and solver status."
    )
    parser.add_argument("file", metavar="FILE.mcap", help="log written by `cablesim run`")
    parser.add_argument(
        "-o",
        "--output",
        metavar="DIR",
        default=None,
        help="output folder (default: the log's folder); files are DIR/<stem>_<figure>.<fmt>",
    )
    parser.add_argument("--format", choices=FORMATS, default="png", help="file format")
    parser.add_argument("--dpi", type=int, default=DPI, help=f"raster resolution (default {DPI})")


def cli_main(args: argparse.Namespace) -> int:
    """Run ``cablesim plot``; prints one written path per line."""
    out = Path(args.output) if args.output else Path(args.file).resolve().parent
    try:
        paths = plot_log(args.file, out, fmt=args.format, dpi=args.dpi)
    except (RecordingError, OSError) as err:
        print(f"{args.file}: {err}", file=sys.stderr)
        return EXIT_BAD_INPUT
    for path in paths:
        print(path)
    return 0
