"""Microseconds per pose of the wrench-feasible workspace (structure matrices included).

Cases: the 8-cable spatial robot (kntu_cdrpm, 21³ grid, bounds [1, 100] N, gravity), static and
with a set of 6 accelerations; the two planar robots (41² grids). Each case runs the vectorised
Helly test and, on a subsample, the per-pose margin LP (DAQP) for comparison; the two must give
the same margins. For scale (not measured here): the Python peer cdpyr's grid wrench-feasible
check takes 390–460 µs per pose on this machine class, CASPR reports 6–31 ms per pose.

    python tools/bench_workspace.py [--rounds 3] [--json PATH]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path
from typing import Any

import numpy as np
import orjson

from cablesim.robot import Robot
from cablesim.workspace import wrench_feasible_workspace

#: vectorised and LP margins must agree to the solvers' bound tolerance [N]
AGREE_TOL = 1e-6
LP_SUBSAMPLE = 1000

ACCELERATIONS = [
    [0, 0, 3.0, 0, 0, 0],
    [0, 0, -3.0, 0, 0, 0],
    [2.0, 0, 0, 0, 0, 0],
    [-2.0, 0, 0, 0, 0, 0],
    [0, 0, 0, 0, 0, 5.0],
    [0, 0, 0, 0, 0, -5.0],
]


def _case(name: str, rounds: int, **kwargs: Any) -> dict[str, Any]:
    robot = Robot.load(name, {"cable_inertia": False})
    lp_kwargs = {k: v for k, v in kwargs.items() if k != "grid"}
    wrench_feasible_workspace(robot, grid=4, **lp_kwargs)  # warm-up (imports, allocations)
    best = np.inf
    result = None
    for _ in range(rounds):
        result = wrench_feasible_workspace(robot, **kwargs)
        best = min(best, result.timing["us_per_pose"])
    assert result is not None
    rng = np.random.default_rng(0)
    sub = rng.choice(len(result.points), min(LP_SUBSAMPLE, len(result.points)), replace=False)
    start = time.perf_counter()
    lp = wrench_feasible_workspace(robot, grid=result.points[sub], method="lp", **lp_kwargs)
    lp_us = 1e6 * (time.perf_counter() - start) / len(sub)
    diff = float(np.max(np.abs(lp.margin[0] - result.margin[0, sub])))
    if diff > AGREE_TOL:
        raise AssertionError(f"{name}: vectorised and LP margins differ by {diff:.3g} N")
    return {
        "robot": name,
        "poses": result.n_poses,
        "wrenches_per_pose": max(1, len(kwargs.get("accelerations") or [])),
        "us_per_pose": best,
        "lp_us_per_pose": lp_us,
        "feasible_fraction": result.feasible_fraction,
        "max_margin_difference_N": diff,
        "lp_fallbacks": result.stats.lp_solves,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--json", type=Path)
    args = parser.parse_args()
    rows = [
        _case("kntu_cdrpm", args.rounds, grid=21, t_min=1.0, t_max=100.0),
        _case(
            "kntu_cdrpm",
            args.rounds,
            grid=21,
            t_min=1.0,
            t_max=100.0,
            accelerations=ACCELERATIONS,
        ),
        _case("planar_elastic", args.rounds, grid=41, t_min=5.0, t_max=2000.0),
        _case("cddr_scara", args.rounds, grid=41, t_min=10.0),
    ]
    print(
        f"{'robot':16} {'poses':>6} {'K':>3} {'µs/pose':>9} {'LP µs/pose':>11} "
        f"{'feasible':>9} {'Δmargin [N]':>12}"
    )
    for r in rows:
        print(
            f"{r['robot']:16} {r['poses']:6d} {r['wrenches_per_pose']:3d} {r['us_per_pose']:9.2f} "
            f"{r['lp_us_per_pose']:11.1f} {100 * r['feasible_fraction']:8.1f}% "
            f"{r['max_margin_difference_N']:12.2e}"
        )
    print("reference (not measured here): cdpyr 390–460 µs/pose, CASPR 6–31 ms/pose")
    if args.json:
        args.json.write_bytes(orjson.dumps(rows, option=orjson.OPT_INDENT_2))


if __name__ == "__main__":
    main()
