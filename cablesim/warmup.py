"""Getting the compiled loop's machine code into numba's cache before it is needed.

The compiled loop (:mod:`cablesim.compiled`) is compiled once per controller, robot and step hook
(tens of seconds) and then loaded from numba's disk cache in well under a second. Two ways to pay
that once, ahead of the run that wants it:

- :func:`warmup` (``cablesim warmup [FILE ...] [--jobs N]``) compiles the kernels of the given
  scenario files, or of every shipped one, in the foreground: in parallel processes (one per
  core by default), the first file of each distinct loop first, a line per file as it is done.
  Ctrl-C skips the rest (exit 0): a run whose kernels are missing compiles them or takes the
  Python loop, as without a warmup.
- :func:`start_background_compile`: when a run finds its kernels missing and the Python loop is
  quicker for it than compiling them (:func:`python_loop_is_quicker`), the runner runs the Python
  loop and starts a detached, low-priority process (``python -m cablesim.warmup --background
  FILE``) that compiles them for the next run, once the run is over (or after the time the run
  should take, if its process lives on). That run does not compile the kernels of its
  pre-flight check, run diagnostics and settling metrics either (their numpy evaluation is
  quicker than compiling them, :class:`cablesim.evaluation.KernelChoice`): the background
  process compiles those too.

Both compile, beside the loop, every kernel a run calls around it: the pre-flight check's and
the run diagnostics' interference test, the run diagnostics' conditions and the settling
metrics (:mod:`cablesim.diagnostics_kernel`, :mod:`cablesim.settling_kernel`), the log writer's
rows, message records and indexes (:mod:`cablesim.recording._kernels`): a run after them
compiles nothing.

Every compile holds its kernel's lock (:func:`cablesim.compiled._cache.compile_locked`): two
processes that need the same kernel compile it once (the second loads what the first wrote),
while distinct kernels compile at the same time; writes of numba's index hold the cache's lock.
Background compiles are off under pytest and where ``CABLESIM_BACKGROUND_COMPILE=0``.
"""

from __future__ import annotations

import argparse
import math
import os
import subprocess
import sys
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from cablesim.scenario import Scenario

__all__ = [
    "BACKGROUND_ENV",
    "COMPARISON_PERIOD_SECONDS",
    "COMPILE_SECONDS",
    "CONTROLLER_SECONDS",
    "LOOP_PERIOD_SECONDS",
    "PLANT_PERIOD_SECONDS",
    "PYTHON_PERIOD_SECONDS",
    "WarmupResult",
    "background_compile_allowed",
    "compile_controller_kernels",
    "compile_order",
    "controller_kernel_choices",
    "controller_seconds",
    "loop_key",
    "plant_period_seconds",
    "present_slowdown",
    "python_loop_estimate",
    "python_loop_is_quicker",
    "python_loop_seconds",
    "shipped_scenarios",
    "start_background_compile",
    "warmup",
    "warmup_scenario",
]

#: ``0``: never start a background compile; ``1``: start them even under pytest
BACKGROUND_ENV = "CABLESIM_BACKGROUND_COMPILE"

#: what compiling one run's loop costs [s] on a 2-core machine to itself (measured: 20–50 s for
#: the seed scenarios' controllers; the low end is taken so that a run the Python loop would make
#: much longer compiles instead)
COMPILE_SECONDS = 20.0
#: what a control period of the Python loop costs besides its controller [s], CPU time on the
#: same machine: MuJoCo's step and state, the record, the run diagnostics (measured: 0.18–0.55 ms
#: for the seed scenarios, 0.25 ms for most)
LOOP_PERIOD_SECONDS = 2.5e-4
#: what a controller's ``compute`` costs [s] where there is none at hand to time (measured:
#: 10–170 µs for the seed scenarios' controllers)
CONTROLLER_SECONDS = 1.0e-4
#: the Python loop's period with the typical controller [s]
PYTHON_PERIOD_SECONDS = LOOP_PERIOD_SECONDS + CONTROLLER_SECONDS
#: one period of the analytic plant under its controller [s] (the controller's ``compute`` on
#: the plant's state and ``solve_ivp`` over the period) where there is none at hand to time
#: (measured: 0.36 ms for Khosravi's planar plant, 0.67 ms for the SCARA's, 1.6–1.8 ms for the
#: KNTU spatial plant under its QP or pseudo-inverse controller)
PLANT_PERIOD_SECONDS = 1.5e-3
#: what the analytic comparison costs per period besides its plant's period [s]: the plant's
#: state, the deviation and the plant's record (measured 0.45–0.7 ms: the Python loop with the
#: comparison less the loop without it and the timed plant period)
COMPARISON_PERIOD_SECONDS = 5.0e-4
#: calls each probe times after a first one (the fastest counts: a short call that the
#: scheduler did not interrupt, so that a busy machine does not inflate the estimate)
_PROBE_CALLS = 5
#: background compiler's niceness: the run in the foreground keeps the cores it needs
_NICENESS = 10


def _fastest(call: Callable[[], object]) -> float:
    """The fastest of a first and :data:`_PROBE_CALLS` more calls of ``call`` [s]."""
    best = math.inf
    for _ in range(_PROBE_CALLS + 1):
        start = time.perf_counter()
        call()
        best = min(best, time.perf_counter() - start)
    return best


def controller_seconds(
    make: Callable[[], Any] | None = None, state: Any = None, trajectory: Any = None
) -> float:
    """What one ``compute`` of a controller costs [s]: the fastest of a few by one that ``make``
    builds for the purpose (of the run's kind; it is reset to ``state``, the run's initial
    state, and computes at the reference's start; the run's own controller is not touched).
    :data:`CONTROLLER_SECONDS` without one, or where it cannot be built or compute so."""
    if make is None or state is None or trajectory is None:
        return CONTROLLER_SECONDS
    try:
        probe = make()
        probe.reset(state)
        reference = trajectory.evaluate(0.0)
        return _fastest(lambda: probe.compute(0.0, state, reference))
    except Exception:  # whatever the probe cannot do, the run's controller still may
        return CONTROLLER_SECONDS


def plant_period_seconds(
    plant: Any = None,
    make: Callable[[], Any] | None = None,
    trajectory: Any = None,
    period: float = 0.0,
) -> float:
    """What one period of the analytic ``plant`` under its controller costs [s]: the fastest of
    the first few periods of the comparison, run on a copy of the plant (``copy.deepcopy``)
    under a controller that ``make`` builds for the purpose, each its ``compute`` at
    ``t = k·period`` on the plant's state and the plant's ``advance`` over ``period`` [s] (the
    run's plant and controller are not touched). :data:`PLANT_PERIOD_SECONDS` without them, or
    where they cannot be copied, built or run so."""
    if plant is None or make is None or trajectory is None or not period > 0.0:
        return PLANT_PERIOD_SECONDS
    import copy

    import numpy as np

    try:
        probe, controller = copy.deepcopy(plant), make()
        controller.reset(probe.state())
        periods = iter(range(_PROBE_CALLS + 1))

        def one_period() -> None:
            t = next(periods) * period
            out = controller.compute(t, probe.state(), trajectory.evaluate(t))
            probe.advance(np.asarray(out.command, dtype=float), period)

        return _fastest(one_period)
    except Exception:  # a plug-in's plant or controller that takes no such calls
        return PLANT_PERIOD_SECONDS


def python_loop_seconds(
    n_periods: int,
    compare: bool = False,
    controller: float = CONTROLLER_SECONDS,
    plant_period: float = PLANT_PERIOD_SECONDS,
) -> float:
    """Estimated time [s] of ``n_periods`` control periods in the Python loop on a machine to
    itself (:func:`present_slowdown` gives the present one's factor): each
    :data:`LOOP_PERIOD_SECONDS` and the controller's ``compute`` (``controller`` [s],
    :func:`controller_seconds`), and with ``compare`` the analytic comparison beside it, the
    plant's period (``plant_period`` [s], :func:`plant_period_seconds`) and
    :data:`COMPARISON_PERIOD_SECONDS`. The defaults are the typical costs."""
    per_period = LOOP_PERIOD_SECONDS + controller
    if compare:
        per_period += plant_period + COMPARISON_PERIOD_SECONDS
    return n_periods * per_period


def python_loop_estimate(
    n_periods: int,
    period: float,
    make: Callable[[], Any] | None,
    state: Any,
    trajectory: Any,
    plant: Any = None,
) -> float:
    """Estimated time [s] of a run of ``n_periods`` control periods of ``period`` [s] in the
    Python loop on a machine to itself (:func:`python_loop_seconds`): the ``compute`` of a
    controller that ``make`` builds, of the run's kind, timed at the run's initial ``state``
    and the start of its ``trajectory`` (:func:`controller_seconds`), and with the analytic
    ``plant`` the plant's period timed on a copy of it under another
    (:func:`plant_period_seconds`); the run's own controller and plant are not touched."""
    compute = controller_seconds(make, state, trajectory)
    if plant is None:
        return python_loop_seconds(n_periods, False, compute)
    plant_period = plant_period_seconds(plant, make, trajectory, period)
    return python_loop_seconds(n_periods, True, compute, plant_period)


def present_slowdown() -> float:
    """How many times longer than on a machine to itself a CPU-bound run takes now: the load
    average of the last minute per CPU, at least 1 (1 where the system does not say). A
    compile is slowed as much as the Python loop (measured on 2 cores at load 5–6: the Python
    loop took 2.4–2.7× its CPU time; the load per CPU read 2.9–3.0)."""
    try:
        load = os.getloadavg()[0]
    except (AttributeError, OSError):
        return 1.0
    return max(1.0, load / (os.cpu_count() or 1))


def python_loop_is_quicker(n_periods: int, compare: bool = False) -> bool:
    """Whether ``n_periods`` control periods in the Python loop take less time than compiling
    the compiled loop first (both estimated, for a machine to itself: a busy one slows both
    alike: :func:`python_loop_seconds` with the typical controller and plant,
    :data:`COMPILE_SECONDS`). ``compare``: the analytic plant runs beside it."""
    return python_loop_seconds(n_periods, compare) < COMPILE_SECONDS


def background_compile_allowed() -> bool:
    """Background compiles run unless ``CABLESIM_BACKGROUND_COMPILE=0``; under pytest only with
    ``CABLESIM_BACKGROUND_COMPILE=1`` (a test must not leave a compiler running)."""
    value = os.environ.get(BACKGROUND_ENV, "").strip()
    if value == "0":
        return False
    if "PYTEST_CURRENT_TEST" in os.environ:
        return value == "1"
    return True


def start_background_compile(
    scenario: Scenario, compare: bool = False, defer: float = 0.0
) -> subprocess.Popen[bytes] | None:
    """Start a detached process that compiles ``scenario``'s kernels into the cache (see the
    module docstring; ``compare``: the analytic comparison's too, as ``--compare`` runs it);
    ``None`` when not allowed (:func:`background_compile_allowed`) or the scenario has no file.
    The process outlives its parent, ignores the terminal's signals and writes nothing; it starts
    compiling when this process has exited or after ``defer`` [s], whichever comes first (on two
    cores the run in the foreground keeps both meanwhile), and exits when the kernels are in the
    cache."""
    if scenario.path is None or not background_compile_allowed():
        return None
    command = [sys.executable, "-m", "cablesim.warmup", "--background", str(scenario.path)]
    command += ["--after", str(os.getpid()), "--defer", f"{max(0.0, defer):.3f}"]
    if compare:
        command.append("--compare")
    try:
        return subprocess.Popen(
            command,
            stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            start_new_session=True,
            close_fds=True,
        )
    except OSError:
        return None


@dataclass(frozen=True)
class WarmupResult:
    """What :func:`warmup_scenario` did for one scenario file."""

    name: str
    """the scenario's stem"""
    status: str
    """``"compiled"``, ``"cached"`` (nothing to do) or ``"python"`` (the run has parts without
    a kernel: it runs in the Python loop, nothing to compile)"""
    seconds: float
    """wall time [s]"""
    note: str = ""
    """why ``"python"``"""


def warmup_scenario(path: str | os.PathLike[str], compare: bool = False) -> WarmupResult:
    """Compile (or find in the cache) the compiled loop of the scenario file ``path``, as
    ``cablesim run FILE`` would build it (``compare``: as ``cablesim run FILE --compare``), and
    the kernels of its pre-flight check, run diagnostics and settling metrics and the log
    writer's, for the arguments the run passes them; nothing is simulated or written but the
    cache."""
    import numpy as np

    from cablesim.compiled._cache import KernelsNotCached
    from cablesim.control.registry import build_controller
    from cablesim.diagnostics import RunDiagnostics
    from cablesim.recording._kernels import compile_writer_kernels
    from cablesim.runner import compile_loop, prepare_run
    from cablesim.runner.compare import _make_plant
    from cablesim.runner.setup import _preflight
    from cablesim.scenario import load_scenario

    start = time.perf_counter()
    scenario = load_scenario(path)
    robot, state, trajectory, controller = prepare_run(scenario)
    # what the run evaluates before and beside its loop, on the same inputs: their kernels
    # (cablesim.workspace.interference_kernel; the run diagnostics' and the settling metrics',
    # which a record block compiles: the "auto" method compiles where "cached" would not)
    # compile here too, not in the first run. The pre-flight check's kernel by "numba": a check
    # within NUMPY_POSE_CABLES (cablesim.checks.preflight) evaluates with numpy, a longer one
    # then finds the kernel cached
    _preflight(scenario, robot, state, trajectory, "numba")
    diagnostics = RunDiagnostics(robot, scenario.period, method="auto")
    command = np.zeros(robot.n_cables)
    diagnostics.add_record(0.0, state.position, state.orientation, state.tension, command)
    diagnostics.flush()
    compile_writer_kernels()  # the log writer's, beside the loop in every recorded run
    plant = plant_controller = None
    if compare or scenario.file.compare.enabled:  # the analytic plant beside MuJoCo
        plant, plant_controller, _ = _make_plant(build_controller, scenario, robot)
    loop = (scenario, robot, state, trajectory, controller, plant, plant_controller)
    try:
        program, comparison, why = compile_loop(*loop, cached_only=True)
        status = "cached"
    except KernelsNotCached:
        program, comparison, why = compile_loop(*loop)
        # waiting for another compiler of the same kernels ends in loading its machine code
        compiled = program is not None and program.compiled_here
        compiled = compiled or (comparison is not None and comparison.compiled_here)
        status = "compiled" if compiled else "cached"
    if program is None:
        status = "python"
    compile_controller_kernels(controller, state, trajectory)
    return WarmupResult(scenario.name, status, time.perf_counter() - start, why)


def controller_kernel_choices(controller: Any) -> list[Any]:
    """The :class:`cablesim.evaluation.KernelChoice` attributes of ``controller`` and of its
    attributes (its model's, e.g. the point-mass model of computed torque)."""
    from cablesim.evaluation import KernelChoice

    holders = [controller, *(v for v in vars(controller).values() if hasattr(v, "__dict__"))]
    return [v for h in holders for v in vars(h).values() if isinstance(v, KernelChoice)]


def compile_controller_kernels(controller: Any, state: Any, trajectory: Any) -> int:
    """Compile the kernels that a controller's Python side takes only where they are cached
    (:func:`controller_kernel_choices`: the Python loop of a video, live or first run) by one
    ``compute`` at the reference's start after ``reset(state)``.

    Returns:
        how many kernel choices the controller holds (0: nothing was computed)."""
    choices = controller_kernel_choices(controller)
    if choices:
        for choice in choices:
            choice.compile_on_use()
        controller.reset(state)
        controller.compute(0.0, state, trajectory.evaluate(0.0))
    return len(choices)


def shipped_scenarios() -> list[Path]:
    """The scenario files that come with cablesim (``scenarios/*.toml``), sorted."""
    folder = Path(__file__).resolve().parent.parent / "scenarios"
    return sorted(folder.glob("*.toml"))


def loop_key(path: str | os.PathLike[str]) -> tuple[str, ...]:
    """What mostly decides a scenario file's compiled loop, as far as its text says: the
    controller and whether the analytic comparison runs beside it (the loop is one kernel per
    controller kind; robots of one drive and task share it). Files with equal keys mostly share
    their kernels."""
    if sys.version_info >= (3, 11):
        import tomllib
    else:  # pragma: no cover - Python 3.10
        import tomli as tomllib

    try:
        data = tomllib.loads(Path(path).read_text("utf-8"))
    except (OSError, ValueError):
        return (str(path),)

    def field(table: str, key: str) -> str:
        value = data.get(table, {})
        return str(value.get(key, "")) if isinstance(value, dict) else ""

    return (field("controller", "type"), str(field("compare", "enabled") == "True"))


def compile_order(paths: Sequence[str | os.PathLike[str]]) -> list[int]:
    """Indices of ``paths`` in the order to compile them: the first file of each distinct
    :func:`loop_key` first (they compile side by side), then the rest (mostly found cached)."""
    seen: set[tuple[str, ...]] = set()
    first: list[int] = []
    later: list[int] = []
    for i, path in enumerate(paths):
        key = loop_key(path)
        (later if key in seen else first).append(i)
        seen.add(key)
    return first + later


def warmup(
    paths: Sequence[str | os.PathLike[str]] | None = None,
    report: Callable[[WarmupResult], None] | None = None,
    jobs: int = 1,
    compare: bool = False,
) -> list[WarmupResult]:
    """Compile the kernels of the scenario files ``paths`` (default: :func:`shipped_scenarios`)
    in ``jobs`` processes at once (1: one after the other, in this process), in the order of
    :func:`compile_order`; ``report`` is called with each result as it comes; the results are
    returned in the order of ``paths``. ``compare``: also the analytic comparison's kernels.

    Raises:
        ScenarioError: a file is invalid (checked before anything compiles).
        KeyboardInterrupt: interrupted; the kernels compiled so far stay in the cache.
    """
    from cablesim.scenario import load_scenario

    files = [str(p) for p in (paths if paths is not None else shipped_scenarios())]
    for path in files:
        load_scenario(path)  # every file valid before anything compiles
    results: dict[int, WarmupResult] = {}
    for i, result in _compiled(files, max(1, jobs), compare):
        results[i] = result
        if report is not None:
            report(result)
    return [results[i] for i in range(len(files))]


def _compiled(files: list[str], jobs: int, compare: bool) -> Iterator[tuple[int, WarmupResult]]:
    order = compile_order(files)
    if jobs == 1 or len(files) == 1:
        for i in order:
            yield i, warmup_scenario(files[i], compare)
        return
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor, as_completed

    # spawn: numba and MuJoCo are not safe to fork; each process compiles one file at a time
    context = multiprocessing.get_context("spawn")
    pool = ProcessPoolExecutor(max_workers=min(jobs, len(files)), mp_context=context)
    try:
        futures = {pool.submit(warmup_scenario, files[i], compare): i for i in order}
        for future in as_completed(futures):
            yield futures[future], future.result()
    except BaseException:
        # Ctrl-C (or a failed file): nothing queued starts, and a compile under way is stopped
        # now rather than at its end (a killed compiler leaves the cache as it was, and its
        # locks go with it)
        for process in list(getattr(pool, "_processes", {}).values()):
            process.terminate()
        pool.shutdown(wait=False, cancel_futures=True)
        raise
    pool.shutdown()


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except OSError:  # exists, not ours to signal
        return True
    try:  # a zombie has exited, its parent has not reaped it yet
        stat = Path(f"/proc/{pid}/stat").read_text()
        return stat.rsplit(")", 1)[1].split()[0] != "Z"
    except (OSError, IndexError):
        return True


def _background(path: str, compare: bool = False, after: int = 0, defer: float = 0.0) -> int:
    deadline = time.monotonic() + defer
    while after > 0 and time.monotonic() < deadline and _alive(after):
        time.sleep(0.2)
    try:
        os.nice(_NICENESS)
    except (AttributeError, OSError):
        pass
    try:
        warmup_scenario(path, compare)
    except Exception:  # a detached helper: the next run compiles in the foreground
        import traceback

        from cablesim.compiled._cache import cache_lock_path

        # nobody reads its output: the reason goes beside the cache's lock file
        with open(cache_lock_path().with_suffix(".log"), "a", encoding="utf-8") as log:
            log.write(f"{time.ctime()}: {path}\n{traceback.format_exc()}\n")
        return 1
    return 0


def add_cli_arguments(parser: argparse.ArgumentParser) -> None:
    """``cablesim warmup [FILE ...]``."""
    parser.description = (
        "Compile the compiled control loop of scenario files (default: every shipped scenario) "
        "into numba's cache, so that their first run starts at once. Takes a few minutes."
    )
    parser.add_argument(
        "files", nargs="*", metavar="FILE", help="scenario (.toml); default: scenarios/*.toml"
    )
    parser.add_argument(
        "--compare", action="store_true", help="also the analytic comparison's kernels"
    )
    parser.add_argument(
        "--jobs",
        type=int,
        metavar="N",
        default=os.cpu_count() or 1,
        help="compile in N processes at once (default: the CPU count)",
    )
    parser.add_argument("--background", action="store_true", help=argparse.SUPPRESS)
    parser.add_argument("--after", type=int, default=0, help=argparse.SUPPRESS)
    parser.add_argument("--defer", type=float, default=0.0, help=argparse.SUPPRESS)


def _line(result: WarmupResult) -> None:
    what = {
        "compiled": "compiled",
        "cached": "already in the cache",
        "python": f"runs in the Python loop ({result.note})",
    }[result.status]
    print(f"{result.name}: {what} ({result.seconds:.1f} s)", flush=True)


def cli_main(args: argparse.Namespace) -> int:
    """Run ``cablesim warmup``; exit code 2 for a bad scenario file."""
    from cablesim.exceptions import CablesimError
    from cablesim.scenario import ScenarioError

    if args.background:
        return max(
            [_background(f, args.compare, args.after, args.defer) for f in args.files], default=0
        )
    files = list(args.files) or shipped_scenarios()
    if not files:
        print("cablesim warmup: no shipped scenarios here; name the files", file=sys.stderr)
        return 2
    if args.jobs < 1:
        print(f"--jobs: expected an integer >= 1, got {args.jobs}", file=sys.stderr)
        return 2
    start = time.perf_counter()
    jobs = min(args.jobs, len(files))
    if len(files) > 1:
        print(
            f"compiling the control loops of {len(files)} scenario files in {jobs} "
            "process(es), one line per file as it is done; Ctrl-C skips the rest",
            flush=True,
        )
    done: list[WarmupResult] = []

    def report(result: WarmupResult) -> None:
        done.append(result)
        prefix = f"[{len(done)}/{len(files)}] " if len(files) > 1 else ""
        print(prefix, end="")
        _line(result)

    try:
        warmup(files, report, jobs, args.compare)
    except ScenarioError as err:
        print(str(err), file=sys.stderr)
        return 2
    except (CablesimError, OSError) as err:
        print(f"{err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        # skipping is not a failure: what is missing compiles at its first run (or that run
        # takes the Python loop), as without a warmup
        print(
            f"\nwarmup skipped after {time.perf_counter() - start:.1f} s: {len(done)} of "
            f"{len(files)} scenario(s) ready; the others compile at their first run",
            flush=True,
        )
        return 0
    print(f"kernels of {len(files)} scenario(s) ready in {time.perf_counter() - start:.1f} s")
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m cablesim.warmup [FILE ...]`` (as ``cablesim warmup``)."""
    parser = argparse.ArgumentParser(prog="python -m cablesim.warmup")
    add_cli_arguments(parser)
    return cli_main(parser.parse_args(argv))


if __name__ == "__main__":
    sys.exit(main())
