"""Local-pool speedup of ``cablesim sweep``: the same N cases on 1 worker and on W workers.

The cases are the Trevisani double step (``scenarios/trevisani2006_step.toml``) with N distinct
gains Kp spread over [200, 400] 1/s², each run for ``--duration`` seconds of simulated time. Each
configuration is one whole sweep in a fresh folder, timed from start to results table: worker
start-up (spawn, imports), validation and log writing included, as a user sees it. Reported:
wall time per configuration, the sum of the cases' own times, the speedup t(1) / t(W) and the
parallel efficiency speedup / W (goal: speedup >= 0.8 W). The sweeps must agree on every metric.

Usage: ``python tools/bench_sweep.py [--cases N] [--duration S] [--workers 1 2] [--json PATH]``
"""

from __future__ import annotations

import argparse
import json
import os
import tempfile
import time
from pathlib import Path
from typing import Any

from cablesim.sweep import parse_sweep, run_sweep
from cablesim.sweep.results import METRIC_COLUMNS

REPO = Path(__file__).resolve().parents[1]
BASE = REPO / "scenarios" / "trevisani2006_step.toml"
#: the speedup a pool of W workers should reach on W free cores (start-up and the parent's own
#: work, validation and writing the table, are the serial part)
GOAL_EFFICIENCY = 0.8


def sweep_text(n: int) -> str:
    gains = [200.0 + 200.0 * k / max(1, n - 1) for k in range(n)]
    return f'base = "{BASE.as_posix()}"\n\n[grid]\n"controller.kp" = {gains}\n'


def run(n: int, duration: float, workers: int, folder: Path) -> dict[str, Any]:
    spec = parse_sweep(sweep_text(n), path=folder / "bench.toml")
    t0 = time.perf_counter()
    result = run_sweep(
        spec,
        out_dir=folder / f"w{workers}",
        workers=workers,
        duration=duration,
        quiet=True,
        force=True,
    )
    wall = time.perf_counter() - t0
    if result.exit_code != 0:
        raise SystemExit(f"{workers} workers: {len(result.failed)} cases failed")
    return {
        "workers": workers,
        "wall_s": wall,
        "case_time_sum_s": sum(float(r["case_time_s"]) for r in result.rows),
        "metrics": [[r[c] for c in METRIC_COLUMNS if c != "wall_time_s"] for r in result.rows],
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cases", type=int, default=8, help="cases per sweep (default 8)")
    parser.add_argument(
        "--duration", type=float, default=5.0, help="simulated time per case [s] (default 5)"
    )
    parser.add_argument(
        "--workers", type=int, nargs="+", default=[1, 2], help="pool sizes (default: 1 2)"
    )
    parser.add_argument("--json", metavar="PATH", help="also write the numbers as JSON")
    args = parser.parse_args()

    with tempfile.TemporaryDirectory(prefix="cablesim-bench-sweep-") as tmp:
        results = [run(args.cases, args.duration, w, Path(tmp)) for w in args.workers]
    reference = results[0]
    same = all(r["metrics"] == reference["metrics"] for r in results)
    print(
        f"{args.cases} cases x {args.duration:g} s simulated (trevisani2006_step), "
        f"{os.cpu_count()} CPUs"
    )
    rows = []
    for r in results:
        # against the first pool size (1 by default): efficiency 1 is perfect scaling from it
        speedup = reference["wall_s"] / r["wall_s"]
        efficiency = speedup / (r["workers"] / reference["workers"])
        rows.append(
            {
                "workers": r["workers"],
                "wall_s": r["wall_s"],
                "case_time_sum_s": r["case_time_sum_s"],
                "speedup": speedup,
                "efficiency": efficiency,
                "goal_met": efficiency >= GOAL_EFFICIENCY,
            }
        )
        print(
            f"  {r['workers']:2d} workers: {r['wall_s']:6.2f} s wall, "
            f"cases {r['case_time_sum_s']:6.2f} s in all, speedup {speedup:4.2f} "
            f"(efficiency {efficiency:4.2f}, goal >= {GOAL_EFFICIENCY})"
        )
    print(f"  metrics identical across pool sizes: {same}")
    if args.json:
        payload = {
            "cases": args.cases,
            "duration_s": args.duration,
            "cpus": os.cpu_count(),
            "metrics_identical": same,
            "runs": rows,
        }
        Path(args.json).write_text(json.dumps(payload, indent=2) + "\n")


if __name__ == "__main__":
    main()
