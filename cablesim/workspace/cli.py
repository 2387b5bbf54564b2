"""``cablesim workspace ROBOT``: compute, plot and save a robot's wrench-feasible workspace.

    cablesim workspace kntu_cdrpm --grid 21 --t-min 1 --t-max 100 --orientation 0,0,15 -o out/
    python -m cablesim.workspace cddr_scara --accel 2,0 --accel -2,0 -o out/

Writes ``DIR/<robot>_workspace.npz`` and ``DIR/<robot>_workspace.png`` and prints one summary
line per orientation slice. ``--interference`` also maps the interference-free set (no two
cables closer than their diameter, no cable through the platform) on the same grid:
``DIR/<robot>_interference.npz`` and one more line per slice. Exit codes: 0 done, 2 bad input
(unknown robot, malformed vector, unwritable folder).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from cablesim.exceptions import CablesimError

__all__ = ["EXIT_BAD_INPUT", "add_cli_arguments", "cli_main", "main"]

EXIT_BAD_INPUT = 2


def _vector(text: str) -> list[float]:
    try:
        values = [float(v) for v in text.replace(" ", "").split(",") if v != ""]
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected comma-separated numbers, got {text!r}"
        ) from None
    if not values:
        raise argparse.ArgumentTypeError("expected at least one number")
    return values


def _triple(text: str) -> list[float]:
    values = _vector(text)
    if len(values) != 3:
        raise argparse.ArgumentTypeError(f"expected RX,RY,RZ in degrees, got {text!r}")
    return values


def add_cli_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the ``workspace`` command's arguments to ``parser``."""
    parser.description = (
        "Wrench-feasible workspace on a position grid: the poses where tensions within "
        "[t_min, t_max] hold the platform (its weight, the given external wrenches) and give it "
        "each given acceleration."
    )
    parser.add_argument("robot", metavar="ROBOT", help="shipped robot name or MJCF path")
    parser.add_argument(
        "--grid",
        type=int,
        default=None,
        metavar="N",
        help="points per axis over the anchors' bounding box (default 41 planar, 21 spatial)",
    )
    parser.add_argument(
        "--t-min", type=float, default=1.0, metavar="N", help="lower tension bound [N] (1)"
    )
    parser.add_argument(
        "--t-max",
        type=float,
        default=None,
        metavar="N",
        help="upper tension bound [N] (default: the actuators' rating, inf if unlimited)",
    )
    parser.add_argument(
        "--orientation",
        type=_triple,
        action="append",
        metavar="RX,RY,RZ",
        help="orientation slice in degrees, R = Rz·Ry·Rx (repeat for several; planar: 0,0,PHI)",
    )
    parser.add_argument(
        "--accel",
        type=_vector,
        action="append",
        metavar="A1,...,An",
        help="task acceleration to reach [m/s², rad/s²], n components (repeat for a set; "
        "write --accel=-2,0 for a leading minus)",
    )
    parser.add_argument(
        "--wrench",
        type=_vector,
        action="append",
        metavar="W1,...,Wn",
        help="external wrench on the platform [N, N·m], n components (repeat for a set)",
    )
    parser.add_argument("--no-gravity", action="store_true", help="leave the weight out")
    parser.add_argument(
        "--method",
        choices=("auto", "vectorised", "lp"),
        default="auto",
        help="feasibility method (default: vectorised where m − n ≤ 2, else LP)",
    )
    parser.add_argument(
        "--interference",
        action="store_true",
        help="also map the interference-free set: no two cables closer than their diameter, no "
        "cable through the platform (writes <robot>_interference.npz)",
    )
    parser.add_argument(
        "-o", "--out", default=".", metavar="DIR", help="output folder (default: current)"
    )


def cli_main(args: argparse.Namespace) -> int:
    """Run the ``workspace`` command; returns the exit code."""
    from cablesim.workspace.compute import wrench_feasible_workspace

    out = Path(args.out)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        print(f"cannot write to {out}: {err}", file=sys.stderr)
        return EXIT_BAD_INPUT
    try:
        result = wrench_feasible_workspace(
            args.robot,
            grid=args.grid,
            orientations=args.orientation,
            t_min=args.t_min,
            t_max=args.t_max,
            external_wrenches=np.array(args.wrench) if args.wrench else None,
            accelerations=np.array(args.accel) if args.accel else None,
            gravity=not args.no_gravity,
            method=args.method,
        )
    except (CablesimError, ValueError) as err:
        print(f"{args.robot}: {err}", file=sys.stderr)
        return EXIT_BAD_INPUT
    stem = out / f"{result.robot}_workspace"
    try:
        data = result.save(stem.with_suffix(".npz"))
        image = result.plot(stem.with_suffix(".png"))
    except OSError as err:
        print(f"cannot write to {out}: {err}", file=sys.stderr)
        return EXIT_BAD_INPUT
    print(result.summary())
    print(f"wrote {data} and {image}")
    if getattr(args, "interference", False):
        from cablesim.workspace.interference import interference_free_map, save_interference_map

        try:
            free = interference_free_map(args.robot, result)
            path = save_interference_map(out / f"{result.robot}_interference.npz", result, free)
        except OSError as err:
            print(f"cannot write to {out}: {err}", file=sys.stderr)
            return EXIT_BAD_INPUT
        for s, rpy in enumerate(result.orientations):
            both = free[s] & result.feasible[s]
            print(
                f"{result.robot} orientation {tuple(float(v) for v in rpy)} deg: "
                f"{int(free[s].sum())}/{free.shape[1]} poses interference-free "
                f"({100.0 * free[s].mean():.1f} %), {int(both.sum())} also wrench-feasible"
            )
        print(f"wrote {path}")
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Stand-alone entry point: ``python -m cablesim.workspace ROBOT [options]``."""
    parser = argparse.ArgumentParser(prog="cablesim workspace")
    add_cli_arguments(parser)
    return cli_main(parser.parse_args(argv))
