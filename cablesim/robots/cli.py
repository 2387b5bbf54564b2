"""``cablesim robot build FILE.toml -o DIR``: build a robot from its description file.

Writes ``DIR/<name>.xml`` (the robot), ``DIR/scene.xml`` (robot + world) and ``DIR/README.md``;
prints the files and the home equilibrium. Exit 0 built; 2 bad input (each problem on stderr as
``FILE:LINE: field: why``, no traceback).
"""

from __future__ import annotations

import argparse
import sys

__all__ = ["add_cli_arguments", "cli_main"]

EXIT_BAD_INPUT = 2


def add_cli_arguments(parser: argparse.ArgumentParser) -> None:
    """The ``robot`` command's subcommands."""
    sub = parser.add_subparsers(dest="robot_command", metavar="SUBCOMMAND", required=True)
    build = sub.add_parser(
        "build",
        help="build a robot's MJCF, scene and README from its description (.toml)",
        description="Build a robot's MJCF, scene and README from its description file.",
    )
    build.add_argument("file", metavar="FILE.toml", help="robot description file")
    build.add_argument(
        "-o", "--output", metavar="DIR", help="output folder (default: out/robots/<name>)"
    )


def cli_main(args: argparse.Namespace) -> int:
    """Run ``cablesim robot …``; returns the exit code."""
    from cablesim.robots.build import build_file
    from cablesim.robots.spec import RobotFileError, load_description

    try:
        if args.output is None:
            desc = load_description(args.file)
            out = f"out/robots/{desc.name}"
        else:
            out = args.output
        built = build_file(args.file, out)
    except RobotFileError as err:
        for line in str(err).splitlines():
            print(line, file=sys.stderr)
        return EXIT_BAD_INPUT
    except OSError as err:
        print(f"{args.file}: cannot write {args.output}: {err.strerror or err}", file=sys.stderr)
        return EXIT_BAD_INPUT
    home = built.home
    info = built.info
    print(f"{built.robot_file}")
    print(f"{built.scene_file}")
    print(f"{built.readme_file}")
    print(f"drive {info.drive}, task {info.task}, {len(home.tensions)} cables")
    print("home tensions [N]: " + " ".join(f"{t:.4f}" for t in home.tensions))
    print("home commands: " + " ".join(f"{u:.10g}" for u in home.ctrl))
    print(f"home net generalised force (mj_forward): {home.residual:.3g}")
    return 0
