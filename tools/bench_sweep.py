"""Local-pool speed-up of ``cablesim sweep``: the same sweep on 1 worker and on W workers, measured
back to back in one run.

The sweep is ``sweeps/trevisani2006_circle_gains.toml`` (48 cases of 5 s simulated: paper 001's
circle under four Kp, three Kd and four payloads) unless ``--sweep`` names another. Each
measurement is one whole ``cablesim sweep FILE --workers W`` process into a fresh folder, timed
as a user meets it: the interpreter and cablesim's imports, validation, the workers' start-up
(the fork server's imports, the kernels loaded from the cache), every case and its log, the
table. The pool sizes are measured in turn, ``--repeats`` rounds (1, 2, 1, 2, ...), and the best
wall time of each is kept: the machine is shared, and adjacent measurements are what makes a
ratio meaningful. Reported per pool size: wall time,
cases/s, the load average around the measurement, the speed-up t(1) / t(W) and the parallel
efficiency speed-up / W (goal >= 0.8). Every sweep must give the same metrics.

The shipped sweep logs its cases at 100 Hz; ``--every-step`` measures the same cases logging
every control period as well (the base scenario's rate), where writing each log costs about as
much CPU as simulating it (the log writer's thread already keeps the second core busy under one
worker).

Where other sessions keep the cores busy (the load average above the core count), Linux shares
the CPU between sessions (autogroups), not processes: the sweep then gets its session's share
whatever its pool size, and no speed-up measured then says what the pool does on free cores.
The "cores busy" figure (the cases' CPU time, from the results table's ``case_cpu_s``, over the
sweep's wall time) shows it: two workers on two free cores keep close to two cores busy.

CPU accounting, which the load does not distort as it does the wall time: this process adopts the
sweep's orphans (a Linux child subreaper), so the fork server, the workers it forked and the
resource tracker are reaped here and their CPU time is counted with the ``cablesim sweep``
process's: "all CPU" is the whole process tree's, "outside the cases" that less the cases' own
(the interpreter, imports, validation, the fork server's imports and exit, the workers' start,
the processes a case runs, the table). From the best wall times the serial part a pool of W
workers leaves is estimated as Amdahl's law has it, s = (W t(W) - t(1)) / (W - 1): meaningful
only on free cores.

Usage: ``python tools/bench_sweep.py [--sweep FILE] [--workers 1 2] [--repeats N]
[--duration S] [--every-step] [--json PATH]``
"""

from __future__ import annotations

import argparse
import csv
import ctypes
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from cablesim.sweep import SweepSpec, load_sweep
from cablesim.sweep.results import METRIC_COLUMNS
from cablesim.sweep.toml_text import dumps

REPO = Path(__file__).resolve().parents[1]
SWEEP = REPO / "sweeps" / "trevisani2006_circle_gains.toml"
#: the speed-up a pool of W workers should reach on W free cores (start-up and the parent's own
#: work, validation and writing the table, are the serial part)
GOAL_EFFICIENCY = 0.8
#: columns that measure the machine, not the simulation
_TIME_COLUMNS = {"wall_time_s"}
#: prctl option: orphaned descendants are reparented to this process (Linux 3.4+)
_PR_SET_CHILD_SUBREAPER = 36


def adopt_orphans() -> bool:
    """Make this process the subreaper of its descendants (Linux), so that the sweep's fork
    server and its workers, which outlive the ``cablesim sweep`` process by a moment, are reaped
    here and their CPU time is counted in ``RUSAGE_CHILDREN``; False where that is not
    available."""
    try:
        libc = ctypes.CDLL(None, use_errno=True)
        return libc.prctl(_PR_SET_CHILD_SUBREAPER, 1, 0, 0, 0) == 0
    except (OSError, AttributeError):
        return False


def _children_cpu_s() -> float:
    """[s] user + system CPU time of this process's reaped descendants, once every orphan left
    is reaped."""
    while True:
        try:
            pid, _ = os.waitpid(-1, 0)
        except ChildProcessError:
            break
        if pid == 0:
            break
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def every_step_file(spec: SweepSpec, folder: Path) -> Path:
    """A copy of the grid sweep ``spec`` whose cases log every control period."""
    if spec.random is not None:
        raise SystemExit("--every-step: only for a grid sweep")
    table: dict[str, Any] = {
        "base": str(spec.base_path),
        "grid": {**spec.grid, "recording.rate": ["every_step"]},
    }
    if spec.run.duration is not None:
        table["run"] = {"duration": spec.run.duration}
    path = folder / f"{spec.name}_every_step.toml"
    path.write_text(dumps(table))
    return path


def run(sweep: Path, workers: int, folder: Path, duration: float | None) -> dict[str, Any]:
    """One whole ``cablesim sweep`` process on ``workers`` local workers."""
    out = folder / f"w{workers}"
    command = [sys.executable, "-m", "cablesim.cli", "sweep", str(sweep), "--out", str(out)]
    command += ["--workers", str(workers), "--quiet", "--force"]
    if duration is not None:
        command += ["--duration", str(duration)]
    load0 = os.getloadavg()[0]
    cpu0 = _children_cpu_s()
    t0 = time.perf_counter()
    done = subprocess.run(command, capture_output=True, text=True, check=False)
    wall = time.perf_counter() - t0
    cpu = _children_cpu_s() - cpu0
    if done.returncode != 0:
        raise SystemExit(f"{workers} workers: exit {done.returncode}: {done.stderr.strip()}")
    with (out / "results.csv").open(newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    case_cpu = sum(float(r["case_cpu_s"]) for r in rows)
    return {
        "workers": workers,
        "cases": len(rows),
        "wall_s": wall,
        "cases_per_s": len(rows) / wall,
        "case_time_sum_s": sum(float(r["case_time_s"]) for r in rows),
        "case_cpu_sum_s": case_cpu,
        "cpu_s": cpu,
        "cpu_outside_cases_s": cpu - case_cpu,
        "load_before": load0,
        "load_after": os.getloadavg()[0],
        "metrics": [[r[c] for c in METRIC_COLUMNS if c not in _TIME_COLUMNS] for r in rows],
    }


def measure(
    sweep: Path, pool_sizes: list[int], repeats: int, duration: float | None = None
) -> dict[str, Any]:
    """Every pool size ``repeats`` times, in turn; the best wall time of each (see the module
    docstring)."""
    runs: dict[int, list[dict[str, Any]]] = {w: [] for w in pool_sizes}
    with tempfile.TemporaryDirectory(prefix="cablesim-bench-sweep-") as tmp:
        for _ in range(repeats):
            for w in pool_sizes:
                runs[w].append(run(sweep, w, Path(tmp), duration))
    best = {w: min(rs, key=lambda r: r["wall_s"]) for w, rs in runs.items()}
    first = best[pool_sizes[0]]
    rows = []
    for w in pool_sizes:
        b = best[w]
        # against the first pool size (1 by default): efficiency 1 is perfect scaling from it
        scale = w / pool_sizes[0]
        speedup = first["wall_s"] / b["wall_s"]
        efficiency = speedup / scale
        rows.append(
            {
                **{k: v for k, v in b.items() if k != "metrics"},
                "wall_s_all": [r["wall_s"] for r in runs[w]],
                "cpu_s_all": [r["cpu_s"] for r in runs[w]],
                "speedup": speedup,
                "efficiency": efficiency,
                "goal_met": efficiency >= GOAL_EFFICIENCY,
                # Amdahl: t(w) = s + p / scale against the first pool size, t(1) = s + p
                "serial_s": (
                    (scale * b["wall_s"] - first["wall_s"]) / (scale - 1) if scale > 1 else None
                ),
            }
        )
    metrics = [r["metrics"] for rs in runs.values() for r in rs]
    spec = load_sweep(sweep)
    rate = spec.grid.get("recording.rate", ["the base's"])
    return {
        "sweep": str(sweep.relative_to(REPO) if sweep.is_relative_to(REPO) else sweep),
        "recording_rate": rate[0] if len(rate) == 1 else rate,
        "cases": first["cases"],
        "duration_s": duration,
        "cpus": os.cpu_count(),
        "repeats": repeats,
        "metrics_identical": all(m == metrics[0] for m in metrics),
        "runs": rows,
    }


def print_report(report: dict[str, Any]) -> None:
    print(
        f"{report['sweep']}: {report['cases']} cases logging at {report['recording_rate']}, "
        f"{report['cpus']} CPUs, best of {report['repeats']} (pool sizes measured in turn)"
    )
    for r in report["runs"]:
        print(
            f"  {r['workers']:2d} workers: {r['wall_s']:6.2f} s wall ({r['cases_per_s']:5.2f} "
            f"cases/s), the cases' CPU {r['case_cpu_sum_s']:.1f} s ("
            f"{r['case_cpu_sum_s'] / r['wall_s']:.2f} cores busy), load "
            f"{r['load_before']:.1f}–{r['load_after']:.1f}; speed-up "
            f"{r['speedup']:4.2f} "
            f"(efficiency {r['efficiency']:4.2f}, goal >= {GOAL_EFFICIENCY})"
        )
        serial = "" if r["serial_s"] is None else f"; Amdahl's serial part {r['serial_s']:.2f} s"
        print(
            f"             all CPU {r['cpu_s']:.1f} s, outside the cases "
            f"{r['cpu_outside_cases_s']:.2f} s{serial}"
        )
    print(f"  metrics identical across pool sizes and repeats: {report['metrics_identical']}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sweep", type=Path, default=SWEEP, help="sweep file (default: 16 cases)")
    parser.add_argument(
        "--workers", type=int, nargs="+", default=[1, 2], help="pool sizes (default: 1 2)"
    )
    parser.add_argument("--repeats", type=int, default=3, help="rounds (default 3)")
    parser.add_argument(
        "--duration", type=float, help="simulated time per case [s] (default: the sweep's)"
    )
    parser.add_argument(
        "--every-step",
        action="store_true",
        help="also the same cases logging every control period",
    )
    parser.add_argument("--json", metavar="PATH", help="also write the numbers as JSON")
    args = parser.parse_args()
    if not adopt_orphans():
        print("no child subreaper here: the CPU totals miss the fork server and its workers")
    sweep = args.sweep.resolve()
    reports = []
    with tempfile.TemporaryDirectory(prefix="cablesim-bench-sweep-") as tmp:
        files = [sweep]
        if args.every_step:
            files.append(every_step_file(load_sweep(sweep), Path(tmp)))
        for f in files:
            reports.append(measure(f, args.workers, max(1, args.repeats), args.duration))
            print_report(reports[-1])
    if args.json:
        payload = reports[0] if len(reports) == 1 else {**reports[0], "every_step": reports[1]}
        Path(args.json).write_text(json.dumps(payload, indent=2) + "\n")


if __name__ == "__main__":
    main()
