"""What the pre-flight check adds to a run: its time against the run's wall time.

    python tools/bench_preflight.py [--repeats N] [--scenario NAME ...] [--json PATH]
                                    [--interference]

For each seed scenario in ``scenarios/`` (or those named), N times: the pre-flight check alone
on the prepared run (``runner.setup._preflight``), then the whole ``run_scenario`` call (robot,
pre-flight check, compiled loop from its cache, stepping, log). Headline ("in run", "of run"): the
check as the run times it (the summary's ``preflight.wall_time_s``) and its share of that same
run, check / (run − check), median over the runs. Goal: share < 2 %. Then the check alone (its
share of the run, and of the stepping loop alone, the summary's ``wall_time_s``, a stricter
figure for runs whose start-up dominates), its CPU time and share, and the CPU time the run's
diagnostics spent on the records (on the compiled loop's writer thread, beside the loop), against
the loop.

Last, what a user waits for: the whole ``cablesim run FILE --quiet`` process (interpreter start,
imports, robot, check, loop, log; the kernels loaded from the cache), median wall time over the
repeats, and the check's share of it ("of process").

With ``--interference``: what the check's interference test costs a warm run by its kernel or
by numpy, the figures behind ``cablesim.checks.preflight.NUMPY_POSE_CABLES``. On a warm run
(every kernel in numba's cache) the kernel's machine code is loaded at its first call; the numpy
evaluation loads nothing. For each scenario (default: the seed papers' scenarios, those of
``tools/bench.py`` and every KNTU CDRPM file), after one check that fills the cache, N pairs of
fresh processes, the two methods ("numba", "numpy") one after the other (in turn which goes
first), each the run's pre-flight check with its method forced, after the imports a warm run
makes either way (numba, the kernels' modules): the poses the check evaluated, the cables,
poses × cables, and the median of the check's CPU time by each method.

Times are wall clock and CPU (``process_time``: every thread of the process), each the median of
the repeats (after one warm-up run, the check and the run one after the other in each repeat,
in the same process): the machine is shared, and the median is the figure a single run sees; the
CPU time is what the check itself costs when other work competes for the cores.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from cablesim.runner import prepare_run, run_scenario  # noqa: E402
from cablesim.runner.setup import _preflight  # noqa: E402
from cablesim.scenario import load_scenario  # noqa: E402

SCENARIOS = REPO / "scenarios"


def measure(path: Path, repeats: int) -> dict[str, Any]:
    scenario = load_scenario(path)
    robot, state, trajectory, _ = prepare_run(scenario)
    check, check_cpu = [], []
    runs, runs_cpu, loops, diags, inside = [], [], [], [], []
    with tempfile.TemporaryDirectory() as out:
        run_scenario(scenario, out, quiet=True)  # warm: kernels loaded, lazy imports done
        for _ in range(repeats):
            # the check and the run one after the other in each repeat: both see the same load
            t0, c0 = time.perf_counter(), time.process_time()
            report = _preflight(scenario, robot, state, trajectory)
            check.append(time.perf_counter() - t0)
            check_cpu.append(time.process_time() - c0)
            t0, c0 = time.perf_counter(), time.process_time()
            result = run_scenario(scenario, out, quiet=True)
            runs.append(time.perf_counter() - t0)
            runs_cpu.append(time.process_time() - c0)
            loops.append(float(result.summary["wall_time_s"]))
            inside.append(float(result.summary["preflight"]["wall_time_s"]))
            diags.append(float(result.summary["diagnostics"]["cpu_time_s"]))
    med = statistics.median
    c, r, loop = med(check), med(runs), med(loops)
    # the check as the run itself timed it, against the rest of that same run
    shares = [a / max(b - a, 1e-12) for a, b in zip(inside, runs, strict=True)]
    return {
        "scenario": path.stem,
        "samples": report.samples,
        "evaluations": report.evaluations,
        "preflight_s": c,
        "run_s": r,
        "loop_s": loop,
        "in_run_s": med(inside),
        "in_run_share": med(shares),
        "share_of_run": c / max(r - c, 1e-12),
        "share_of_loop": c / max(loop, 1e-12),
        "preflight_cpu_s": med(check_cpu),
        "run_cpu_s": med(runs_cpu),
        "cpu_share_of_run": med(check_cpu) / max(med(runs_cpu) - med(check_cpu), 1e-12),
        "diagnostics_s": med(diags),
        "diagnostics_share_of_loop": med(diags) / max(loop, 1e-12),
        "engine": result.summary["engine"],
    }


def process_wall(path: Path, repeats: int) -> float:
    """Median wall time [s] of the whole ``cablesim run FILE --quiet`` process."""
    env = {**os.environ, "PYTHONPATH": str(REPO), "CABLESIM_BACKGROUND_COMPILE": "0"}
    walls = []
    with tempfile.TemporaryDirectory() as out:
        for _ in range(repeats):
            t0 = time.perf_counter()
            subprocess.run(
                [sys.executable, "-m", "cablesim.cli", "run", str(path), "--out", out, "--quiet"],
                env=env,
                check=True,
                capture_output=True,
            )
            walls.append(time.perf_counter() - t0)
    return statistics.median(walls)


#: the pre-flight check of one warm run with its interference method forced (argv: the
#: scenario, the method, the file its figures go to as JSON), after the imports a warm run makes
#: either way (numba, the kernels' modules and the cache's look-up, which the compiled loop and
#: the run diagnostics import): the check's CPU time by each method is then what the method
#: adds to the run
_FORCED = """
import json, sys, time
from pathlib import Path
from cablesim.runner import prepare_run
from cablesim.runner.setup import _preflight
from cablesim.scenario import load_scenario

path, forced, into = sys.argv[1:4]
scenario = load_scenario(path)
robot, state, trajectory, _ = prepare_run(scenario)
import numba, cablesim.compiled._cache, cablesim.diagnostics_kernel
import cablesim.workspace.interference_kernel
c0 = time.process_time()
report = _preflight(scenario, robot, state, trajectory, forced)
cpu = time.process_time() - c0
figures = {"check_cpu_s": cpu, "cables": robot.n_cables, "method": report.interference_method}
Path(into).write_text(json.dumps({**figures, "poses": report.evaluations}))
"""
#: the interference methods compared: the kernel (from the cache) and numpy
INTERFERENCE_METHODS = ("numba", "numpy")


def forced_run(path: Path, method: str) -> dict[str, Any]:
    """The figures of one :data:`_FORCED` process for the scenario file ``path``."""
    env = {**os.environ, "PYTHONPATH": str(REPO), "CABLESIM_BACKGROUND_COMPILE": "0"}
    with tempfile.TemporaryDirectory() as folder:
        into = Path(folder) / "figures.json"
        command = [sys.executable, "-c", _FORCED, str(path), method, str(into)]
        subprocess.run(command, env=env, check=True, stdout=subprocess.DEVNULL)
        return dict(json.loads(into.read_text()))


def interference_methods(path: Path, repeats: int) -> dict[str, Any]:
    """The check's CPU time [ms] by each method of :data:`INTERFERENCE_METHODS`, medians of
    ``repeats`` fresh processes per method, interleaved, on a warm cache."""
    forced_run(path, "auto")  # fills the cache with the interference kernel
    runs: dict[str, list[float]] = {m: [] for m in INTERFERENCE_METHODS}
    for r in range(repeats):
        order = INTERFERENCE_METHODS if r % 2 == 0 else INTERFERENCE_METHODS[::-1]
        for method in order:
            figures = forced_run(path, method)
            if figures["method"] != method:
                raise RuntimeError(f"{path.stem}: {method} ran {figures['method']}")
            runs[method].append(1e3 * figures["check_cpu_s"])
    row: dict[str, Any] = {"scenario": path.stem, "poses": figures["poses"]}
    row.update(cables=figures["cables"], poses_x_cables=figures["poses"] * figures["cables"])
    for method, times in runs.items():
        row[f"check_{method}_ms"] = statistics.median(times)
        row[f"check_{method}_all_ms"] = times
    return row


def print_interference(rows: list[dict[str, Any]], repeats: int) -> None:
    """The table of :func:`interference_methods`' rows."""
    print(
        f"{'scenario':28} {'poses':>6} {'m':>3} {'poses*m':>8} {'kernel':>8} {'numpy':>8} "
        f"{'numpy/kernel':>12}   (the check's CPU ms, medians of {repeats})"
    )
    for row in rows:
        kernel, numpy = row["check_numba_ms"], row["check_numpy_ms"]
        print(
            f"{row['scenario']:28} {row['poses']:6d} {row['cables']:3d} "
            f"{row['poses_x_cables']:8d} {kernel:8.0f} {numpy:8.0f} {numpy / kernel:12.2f}"
        )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--scenario", action="append", metavar="NAME")
    parser.add_argument("--json", metavar="PATH")
    parser.add_argument(
        "--interference", action="store_true", help="the interference test's kernel vs numpy"
    )
    args = parser.parse_args(argv)
    if args.interference:
        sys.path.insert(0, str(REPO / "tools"))
        from bench import SEED_SCENARIOS

        kntu = sorted(p.stem for p in SCENARIOS.glob("kntu_*.toml"))
        files = [SCENARIOS / f"{n}.toml" for n in args.scenario or (*SEED_SCENARIOS, *kntu)]
        found = [interference_methods(f, args.repeats) for f in files]
        print_interference(found, args.repeats)
        if args.json:
            Path(args.json).write_text(json.dumps(found, indent=2))
        return 0
    names = args.scenario or sorted(p.stem for p in SCENARIOS.glob("*.toml"))
    rows = [measure(SCENARIOS / f"{n}.toml", args.repeats) for n in names]
    for row in rows:
        row["process_s"] = process_wall(SCENARIOS / f"{row['scenario']}.toml", args.repeats)
        row["share_of_process"] = row["in_run_s"] / max(row["process_s"], 1e-12)
    print(
        f"{'scenario':34s} {'samples':>7s} {'in run':>7s} {'of run':>7s} "
        f"{'check [ms]':>10s} {'run [s]':>8s} "
        f"{'loop [s]':>8s} {'of run':>7s} {'of loop':>7s} {'cpu [ms]':>8s} {'of run':>7s} "
        f"{'diag [ms]':>9s} {'of loop':>7s} {'process [s]':>11s} {'of process':>10s}"
    )
    for row in rows:
        print(
            f"{row['scenario']:34s} {row['evaluations']:7d} {1e3 * row['in_run_s']:5.1f}ms "
            f"{100 * row['in_run_share']:6.2f}% {1e3 * row['preflight_s']:10.1f} "
            f"{row['run_s']:8.3f} {row['loop_s']:8.3f} {100 * row['share_of_run']:6.2f}% "
            f"{100 * row['share_of_loop']:6.2f}% {1e3 * row['preflight_cpu_s']:8.1f} "
            f"{100 * row['cpu_share_of_run']:6.2f}% {1e3 * row['diagnostics_s']:9.1f} "
            f"{100 * row['diagnostics_share_of_loop']:6.2f}% {row['process_s']:11.3f} "
            f"{100 * row['share_of_process']:9.2f}%"
        )
    if args.json:
        Path(args.json).write_text(json.dumps(rows, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
