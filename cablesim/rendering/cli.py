"""``cablesim render``: a recorded run to MP4, or a robot to a PNG still.

    cablesim render LOG.mcap [-o OUT.mp4] [--camera iso] [--width 640] [--height 480] [--fps 30]
    cablesim render ROBOT_OR_MJCF [-o OUT.png] [--camera iso] [--width 640] [--height 480]

Also runs as ``python -m cablesim.rendering``. Exit codes: 0 done, 1 rendering failed (no OpenGL
backend, encoder error), 2 bad input (unreadable log, unknown robot or camera, bad size).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

__all__ = ["add_cli_arguments", "cli_main", "main"]

EXIT_FAILED = 1
EXIT_BAD_INPUT = 2


def add_cli_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the ``render`` command's arguments to ``parser``."""
    parser.description = (
        "Render a recorded run (LOG.mcap) to an H.264 MP4 by replaying its states, or a robot "
        "(name or MJCF file, home keyframe) to a PNG still."
    )
    parser.add_argument("source", metavar="SOURCE", help="LOG.mcap, a robot name or an MJCF file")
    parser.add_argument(
        "-o",
        "--output",
        metavar="OUT",
        help="output file (default: SOURCE stem + .mp4 / .png); missing folders are created",
    )
    parser.add_argument(
        "--camera", default="iso", help="front, top, iso, track or a model camera (default: iso)"
    )
    parser.add_argument("--width", type=int, default=640, help="[px] (default: 640)")
    parser.add_argument("--height", type=int, default=480, help="[px] (default: 480)")
    parser.add_argument(
        "--fps", type=float, default=30.0, help="frames per simulated second (default: 30)"
    )
    parser.add_argument(
        "--quality",
        choices=("fast", "high"),
        default="fast",
        help="fast: no shadows, reflections or MSAA (default); high: all three",
    )
    parser.add_argument(
        "--no-overlay", action="store_true", help="no time/tension overlay (stills have none)"
    )
    parser.add_argument("--no-reference", action="store_true", help="no reference path")
    parser.add_argument(
        "--tension-range",
        nargs=2,
        type=float,
        metavar=("LOW", "HIGH"),
        help="cable colormap range [N] (default: the scenario's tension bounds)",
    )
    parser.add_argument("--start", type=float, metavar="S", help="first simulated time [s]")
    parser.add_argument("--end", type=float, metavar="S", help="last simulated time [s]")
    parser.add_argument("--crf", type=int, default=23, help="x264 quality, 0-51 (default: 23)")


def cli_main(args: argparse.Namespace) -> int:
    """Run the ``render`` command; returns the exit code."""
    from cablesim.rendering.backend import configure_gl

    configure_gl()  # before MuJoCo is imported below

    from cablesim.exceptions import CablesimError, RobotNotFound
    from cablesim.recording import RecordingError
    from cablesim.rendering.backend import RenderError
    from cablesim.rendering.still import render_still
    from cablesim.rendering.video import render_log

    source = Path(args.source)
    is_log = source.suffix.lower() == ".mcap"
    out = (
        Path(args.output)
        if args.output
        else Path(source.stem).with_suffix(".mp4" if is_log else ".png")
    )
    try:
        out.parent.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        print(
            f"{out}: cannot create the output folder {out.parent}: {err.strerror or err}",
            file=sys.stderr,
        )
        return EXIT_BAD_INPUT
    try:
        if is_log:
            result = render_log(
                source,
                out,
                camera=args.camera,
                width=args.width,
                height=args.height,
                fps=args.fps,
                quality=args.quality,
                overlay=not args.no_overlay,
                reference=not args.no_reference,
                tension_range=tuple(args.tension_range) if args.tension_range else None,
                t_start=args.start,
                t_end=args.end,
                crf=args.crf,
            )
            print(
                f"{result.path}: {result.frames} frames, {result.width}×{result.height} at "
                f"{result.fps:g} fps ({result.duration:.3f} s), camera {result.camera}, "
                f"{result.backend}; {result.wall_time:.2f} s ({result.throughput:.1f} frames/s)"
            )
        else:
            path = render_still(
                args.source,
                out,
                camera=args.camera,
                width=args.width,
                height=args.height,
                quality=args.quality,
            )
            print(f"{path}: {args.width}×{args.height}, camera {args.camera}")
    except OSError as err:
        # name the file the error is about: the output when writing it failed
        culprit = out if err.filename is not None and Path(err.filename) == out else args.source
        print(f"{culprit}: {err.strerror or err}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except (RecordingError, RobotNotFound, ValueError) as err:
        print(f"{args.source}: {err}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except RenderError as err:
        print(f"{args.source}: {err}", file=sys.stderr)
        return EXIT_FAILED
    except CablesimError as err:
        print(f"{args.source}: {type(err).__name__}: {err}", file=sys.stderr)
        return EXIT_FAILED
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m cablesim.rendering``."""
    parser = argparse.ArgumentParser(prog="python -m cablesim.rendering")
    add_cli_arguments(parser)
    return cli_main(parser.parse_args(argv))
