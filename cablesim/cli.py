"""The ``cablesim`` command line.

    cablesim run FILE.toml [--out DIR] [--quiet] [--duration S] [--compare] [--video [PATH]]
    cablesim info FILE.mcap
    cablesim recover FILE.mcap [-o OUT]
    cablesim robots

Exit codes: 0 done; 1 the run failed (diverged, controller failure, comparison beyond
tolerance); 2 bad input (invalid scenario, unknown robot, unwritable output directory, unreadable
log), one line per problem on stderr and no traceback; 130 / 143 interrupted by SIGINT / SIGTERM
(the log is finalised first).

Further commands (``plot``, ``render``, ``compare``, ``sweep``, ``workspace``, ``bench``) appear
when their command-line module exists: one of the files listed in :data:`OPTIONAL_COMMANDS`
(``cablesim/rendering/cli.py`` for ``render``, ...), defining
``add_cli_arguments(parser: argparse.ArgumentParser) -> None`` and
``cli_main(args: argparse.Namespace) -> int``. Presence is checked by the file alone; the module
is imported only when its command runs, so it may import what it likes at the top.

Nothing heavy is imported here at module level (no MuJoCo, no numpy): ``cablesim --help`` stays
fast.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence
from pathlib import Path

__all__ = ["EXIT_BAD_INPUT", "OPTIONAL_COMMANDS", "build_parser", "main"]

EXIT_BAD_INPUT = 2

#: command → (one-line help, candidate files under cablesim/, in order of preference)
OPTIONAL_COMMANDS: dict[str, tuple[str, tuple[str, ...]]] = {
    "plot": ("paper-style PNG figures of a log", ("plotting/cli.py", "plotting.py", "plot.py")),
    "render": ("render a run to video", ("rendering/cli.py", "render.py")),
    "compare": ("compare two logs field by field", ("comparison/cli.py", "compare.py")),
    "sweep": ("run a scenario over a parameter grid", ("sweep/cli.py", "sweep.py")),
    "workspace": ("compute a robot's wrench-feasible workspace", ("workspace/cli.py",)),
    "bench": ("measure simulation speed", ("bench/cli.py", "bench.py")),
    "warmup": ("compile the compiled loop of scenario files ahead of their run", ("warmup.py",)),
}
_PACKAGE_DIR = Path(__file__).resolve().parent


def _module_for(command: str) -> str | None:
    """The first candidate module of an optional command whose file exists (not imported)."""
    for relative in OPTIONAL_COMMANDS[command][1]:
        if (_PACKAGE_DIR / relative).is_file():
            return "cablesim." + relative.removesuffix(".py").replace("/", ".")
    return None


def _error(message: str) -> None:
    for line in str(message).splitlines() or [""]:
        print(line, file=sys.stderr)


# ----------------------------------------------------------------------------------- commands
def _cmd_run(args: argparse.Namespace) -> int:
    from cablesim.exceptions import CablesimError, ModelError, RobotNotFound
    from cablesim.scenario import ScenarioError, load_scenario

    try:
        scenario = load_scenario(args.file)
        if args.duration is not None:
            scenario = scenario.with_duration(args.duration)
    except ScenarioError as err:
        _error(str(err))
        return EXIT_BAD_INPUT

    if args.video is not None or scenario.file.render.enabled:
        # EGL must be chosen before MuJoCo is first imported
        from cablesim.rendering.backend import configure_gl

        configure_gl()

    from cablesim.control.registry import ControllerUnavailable
    from cablesim.recording.errors import RecordingError
    from cablesim.runner import EngineUnavailable, OutputNotWritable, run_scenario

    try:
        result = run_scenario(
            scenario,
            args.out,
            quiet=args.quiet,
            compare=args.compare,
            video=args.video,
            engine=args.engine,
            quick_start=True,
        )
    except ScenarioError as err:
        _error(str(err))
        return EXIT_BAD_INPUT
    except (OutputNotWritable, RecordingError) as err:
        _error(f"{args.file}: {err}")
        return EXIT_BAD_INPUT
    except (RobotNotFound, ModelError, ControllerUnavailable, EngineUnavailable) as err:
        _error(f"{args.file}: {err}")
        return EXIT_BAD_INPUT
    except CablesimError as err:
        _error(f"{args.file}: {type(err).__name__}: {err}")
        return 1
    if result.exit_code != 0 and args.quiet and result.message:
        _error(f"{args.file}: {result.status}: {result.message}")
    return result.exit_code


def _cmd_info(args: argparse.Namespace) -> int:
    from cablesim.recording import RecordingError, describe

    try:
        print(describe(args.file))
    except (RecordingError, OSError) as err:
        _error(f"{args.file}: {err}")
        return EXIT_BAD_INPUT
    return 0


def _cmd_recover(args: argparse.Namespace) -> int:
    from cablesim.recording import RecordingError, recover

    source = Path(args.file)
    out = Path(args.output) if args.output else source.with_name(f"{source.stem}.recovered.mcap")
    try:
        n = recover(source, out)
    except (RecordingError, OSError) as err:
        _error(f"{args.file}: {err}")
        return EXIT_BAD_INPUT
    print(f"{out}: {n} messages recovered")
    return 0


def _cmd_robots(args: argparse.Namespace) -> int:
    from cablesim.assets import assets_dir, available_robots

    names = available_robots()
    if not names:
        _error(f"no robots found in {assets_dir()}")
        return 1
    for name in names:
        print(name)
    return 0


def _cmd_optional(args: argparse.Namespace) -> int:
    module = importlib.import_module(args.module)
    result: int = module.cli_main(args)
    return int(result or 0)


# ------------------------------------------------------------------------------------- parser
def build_parser(argv: Sequence[str] | None = None) -> argparse.ArgumentParser:
    """The argument parser. ``argv`` says which command will run: only that optional command's
    module is imported to add its arguments."""
    parser = argparse.ArgumentParser(
        prog="cablesim",
        description="Simulate cable-driven parallel robots in MuJoCo and log runs to MCAP.",
        epilog="exit codes: 0 done, 1 run failed, 2 bad input, 130/143 interrupted",
    )
    from cablesim import __version__

    parser.add_argument("--version", action="version", version=f"cablesim {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)

    run = sub.add_parser("run", help="run a scenario file", description="Run a scenario file.")
    run.add_argument("file", metavar="FILE", help="scenario (.toml)")
    run.add_argument(
        "--out",
        default="out",
        metavar="DIR",
        help="output folder (default: out/); the log is DIR/<file stem>.mcap",
    )
    run.add_argument("--quiet", action="store_true", help="no progress bar and no summary")
    run.add_argument(
        "--duration", type=float, metavar="S", help="simulated time [s] instead of the file's"
    )
    run.add_argument(
        "--compare", action="store_true", help="also run the analytic plant and report deviations"
    )
    run.add_argument(
        "--video",
        nargs="?",
        const=True,
        default=None,
        metavar="PATH",
        help="render an H.264 video while running (default PATH: the log's name with .mp4)",
    )
    run.add_argument(
        "--engine",
        choices=("auto", "compiled", "python"),
        default="auto",
        help="control loop: compiled (numba kernels calling MuJoCo's C library), python, or auto "
        "(compiled where every part of the run has a kernel; the default)",
    )
    run.set_defaults(func=_cmd_run)

    info = sub.add_parser("info", help="summarise an MCAP log")
    info.add_argument("file", metavar="FILE.mcap")
    info.set_defaults(func=_cmd_info)

    recover = sub.add_parser("recover", help="rewrite what survives of a cut MCAP log")
    recover.add_argument("file", metavar="FILE.mcap")
    recover.add_argument(
        "-o", "--output", metavar="OUT", help="output file (default: FILE.recovered.mcap)"
    )
    recover.set_defaults(func=_cmd_recover)

    robots = sub.add_parser("robots", help="list the shipped robots")
    robots.set_defaults(func=_cmd_robots)

    chosen = _chosen_command(argv)
    for command, (help_text, _) in OPTIONAL_COMMANDS.items():
        module = _module_for(command)
        if module is None:
            continue
        p = sub.add_parser(command, help=help_text)
        p.set_defaults(func=_cmd_optional, module=module)
        if command == chosen:
            mod = importlib.import_module(module)
            add = getattr(mod, "add_cli_arguments", None)
            if add is None or not hasattr(mod, "cli_main"):
                p.set_defaults(func=None, unavailable=f"{module} has no command-line entry point")
            else:
                add(p)
    return parser


def _chosen_command(argv: Sequence[str] | None) -> str | None:
    for arg in argv or ():
        if not arg.startswith("-"):
            return arg
    return None


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``cablesim`` command; returns the exit code."""
    args_list = list(sys.argv[1:] if argv is None else argv)
    parser = build_parser(args_list)
    args = parser.parse_args(args_list)
    if getattr(args, "func", None) is None:
        _error(f"cablesim {args.command}: {getattr(args, 'unavailable', 'not available')}")
        return EXIT_BAD_INPUT
    try:
        code: int = args.func(args)
    except KeyboardInterrupt:
        _error("interrupted")
        return 130
    return code


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
