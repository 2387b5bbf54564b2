"""``cablesim robot build FILE.toml -o DIR``: build a robot from its description file;
``cablesim robot import caspr FOLDER`` / ``cablesim robot import wirex FILE.wcrfx``: import another
tool's robot model as a description file (``DIR/<name>.toml``) and build it.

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
    imp = sub.add_parser(
        "import",
        help="import a CASPR model folder or a WireX .wcrfx file (description + built robot)",
        description="Import another tool's robot model: write DIR/<name>.toml and build it into "
        "DIR (the README names the source, its licence and what was not imported).",
    )
    imp.add_argument("tool", choices=("caspr", "wirex"), help="the source format")
    imp.add_argument(
        "file",
        metavar="PATH",
        help="CASPR: the model folder (<Name>_bodies.xml, "
        "<Name>_cables.xml); WireX: the .wcrfx file",
    )
    imp.add_argument(
        "-o", "--output", metavar="DIR", help="output folder (default: out/robots/<name>)"
    )
    imp.add_argument("--name", help="the robot's name (snake_case; default from the source)")
    imp.add_argument(
        "--cable-set", metavar="ID", help="CASPR: the cable set (default: default_cable_set)"
    )
    imp.add_argument(
        "--home",
        type=float,
        nargs="+",
        metavar="X",
        help="home position [m] (WireX files have none: default the anchors' box centre)",
    )


def cli_main(args: argparse.Namespace) -> int:
    """Run ``cablesim robot …``; returns the exit code."""
    if args.robot_command == "import":
        return _import_main(args)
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


def _import_main(args: argparse.Namespace) -> int:
    from cablesim.robots.caspr import import_caspr
    from cablesim.robots.importer import RobotImportError, write_imported
    from cablesim.robots.spec import RobotFileError
    from cablesim.robots.wirex import import_wirex

    try:
        if args.tool == "caspr":
            imported = import_caspr(args.file, cable_set=args.cable_set, name=args.name)
            if args.home is not None:
                imported.mapping["home"]["position"] = list(args.home)
                imported.choices.append(f"home position {list(args.home)} m (given)")
        else:
            if args.cable_set is not None:
                print("--cable-set: applies to CASPR models only", file=sys.stderr)
                return EXIT_BAD_INPUT
            imported = import_wirex(args.file, name=args.name, home=args.home)
        out = args.output or f"out/robots/{imported.name}"
        built = write_imported(imported, out)
    except (RobotImportError, RobotFileError) as err:
        for line in str(err).splitlines():
            print(line, file=sys.stderr)
        return EXIT_BAD_INPUT
    except (FileNotFoundError, NotADirectoryError) as err:
        print(f"{args.file}: {err}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except OSError as err:
        print(f"{args.file}: {err.strerror or err}", file=sys.stderr)
        return EXIT_BAD_INPUT
    print(f"{out}/{imported.name}.toml")
    print(f"{built.robot_file}")
    print(f"{built.scene_file}")
    print(f"{built.readme_file}")
    home = built.home
    print(f"drive {built.info.drive}, task {built.info.task}, {len(home.tensions)} cables")
    print("home tensions [N]: " + " ".join(f"{t:.4f}" for t in home.tensions))
    print(f"home net generalised force (mj_forward): {home.residual:.3g}")
    return 0
