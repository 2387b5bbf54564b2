"""Where one control period of the Python control loop spends its time, per scenario.

    python tools/profile_step.py [SCENARIO ...] [--periods N] [--repeats R] [--run] [--cprofile]

For each scenario (default: one per seed robot) the Python control loop of
:func:`cablesim.runner.run_scenario` (``--engine python``; the default compiled loop runs the same
stages in one kernel, see ``tools/bench_kernels.py`` for its parts) is replayed stage by stage on
the scenario's own robot, trajectory and controller, and each stage is timed:

* ``state``: ``robot.state()``;
* ``reference``: the trajectory point and the reference position;
* ``controller``: ``controller.compute`` (tension distribution included);
* ``step``: ``robot.step(command, steps_per_period)`` (step hooks such as the cable-inertia model
  included);
* ``record``: the logged state, the record's fields, ``Recorder.record`` (writer thread) and the
  run statistics.

The floor is bare ``mujoco.mj_step(m, d)`` called from Python on the same model (integrator and
timestep of the scenario, the command held at the controller's first output), measured in the
same process between the loop's repeats. The ratio is the loop's µs per physics step over the
floor's. ``--run`` also times ``run_scenario`` itself (the compiled loop) for two durations and
takes the difference, so that start-up (compilation, log header) cancels. Every figure is the
best of the repeats: the machine may be shared, and the minimum is least disturbed by other load.
"""

from __future__ import annotations

import argparse
import cProfile
import importlib.util
import pstats
import sys
import tempfile
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from cablesim.scenario import Scenario, load_scenario

REPO = Path(__file__).resolve().parents[1]
SCENARIOS = REPO / "scenarios"
#: one scenario per seed robot (CDDR with SCARA, planar elastic, KNTU CDRPM)
DEFAULT_SCENARIOS = ("trevisani2006_circle", "khosravi2011_setpoint", "kntu_oscillation100")
STAGES = ("state", "reference", "controller", "step", "record")
#: the goal for the full step against the bare physics step
RATIO_GOAL = 2.0


def stage_loop(scenario: Scenario, periods: int, folder: Path) -> dict[str, float]:
    """µs per control period of each stage over ``periods`` periods of the runner's loop (the
    benchmark's stage loop, ``tools/bench.py``, grouped into this tool's stages)."""
    ns = _bench().stage_loop(scenario, periods, folder)
    per_period = {key: value / 1e3 / periods for key, value in ns.items()}
    return {
        "state": per_period["robot.state"],
        "reference": per_period["reference"],
        "controller": per_period["controller.compute"],
        "step": per_period["robot.step"],
        "record": per_period["record"] + per_period["bookkeeping"],
    }


def _bench() -> Any:
    """``tools/bench.py`` as a module (it sits beside this file, outside the package)."""
    spec = importlib.util.spec_from_file_location(
        "cablesim_tools_bench", Path(__file__).with_name("bench.py")
    )
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # its dataclasses look their module up there
    spec.loader.exec_module(module)
    return module


def bare_step(scenario: Scenario, steps: int) -> float:
    """µs per ``mj_step(m, d)`` from Python, the command held at the controller's first output:
    the benchmark's floor (``tools/bench.py``), one repeat of ``steps`` steps."""
    bench = _bench()
    sizes = replace(bench.QUICK, floor_steps=steps, repeats=1)
    return float(bench.floor(scenario, sizes)["mj_step_python_us"])


def run_per_period(scenario: Scenario, folder: Path, quick: bool) -> float:
    """µs per control period of ``run_scenario`` (the compiled loop), measured as
    ``tools/bench.py`` measures it."""
    bench = _bench()
    result = bench.run_step(scenario, bench.QUICK if quick else bench.FULL, folder)
    return float(result["us_per_period"])


def profile_scenario(
    name: str, periods: int, repeats: int, folder: Path, run: bool
) -> dict[str, Any]:
    """Best-of-``repeats`` stage times [µs/period], the floor [µs/step] and the ratios."""
    scenario = load_scenario(SCENARIOS / (name if name.endswith(".toml") else f"{name}.toml"))
    nsub = scenario.steps_per_period
    best = dict.fromkeys(STAGES, np.inf)
    floor = np.inf
    for _ in range(repeats):
        for key, value in stage_loop(scenario, periods, folder).items():
            best[key] = min(best[key], value)
        floor = min(floor, bare_step(scenario, periods * nsub))
    total = sum(best.values())
    row: dict[str, Any] = {
        "scenario": scenario.name,
        "steps_per_period": nsub,
        "stages_us": best,
        "total_us_per_step": total / nsub,
        "mj_step_us": floor,
        "ratio": total / nsub / floor,
    }
    if run:
        per_period = run_per_period(scenario, folder, quick=repeats < 3)
        row["run_us_per_step"] = per_period / nsub
        row["run_ratio"] = per_period / nsub / floor
    return row


def _print(row: dict[str, Any]) -> None:
    stages = "  ".join(f"{k} {v:7.1f}" for k, v in row["stages_us"].items())
    print(f"{row['scenario']}  [µs/period, {row['steps_per_period']} physics step(s)/period]")
    print(f"  {stages}")
    line = (
        f"  total {row['total_us_per_step']:.1f} µs/step   bare mj_step {row['mj_step_us']:.1f} "
        f"µs   Python loop ratio {row['ratio']:.2f}"
    )
    if "run_us_per_step" in row:
        line += (
            f"   run_scenario {row['run_us_per_step']:.1f} µs/step, ratio {row['run_ratio']:.2f} "
            f"(goal ≤ {RATIO_GOAL:g})"
        )
    print(line, flush=True)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("scenarios", nargs="*", default=list(DEFAULT_SCENARIOS))
    parser.add_argument("--periods", type=int, default=1000, help="control periods per repeat")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--run", action="store_true", help="also time run_scenario itself")
    parser.add_argument("--cprofile", action="store_true", help="print cProfile's top functions")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        for name in args.scenarios:
            if args.cprofile:
                scenario = load_scenario(SCENARIOS / f"{name}.toml")
                profiler = cProfile.Profile()
                profiler.enable()
                stage_loop(scenario, args.periods, folder)
                profiler.disable()
                print(f"== {name}")
                pstats.Stats(profiler).sort_stats("tottime").print_stats(18)
                continue
            _print(profile_scenario(name, args.periods, args.repeats, folder, args.run))
    return 0


if __name__ == "__main__":
    sys.exit(main())
