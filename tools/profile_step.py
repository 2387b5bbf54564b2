"""Where one control period of ``cablesim run`` spends its time, per scenario.

    python tools/profile_step.py [SCENARIO ...] [--periods N] [--repeats R] [--run] [--cprofile]

For each scenario (default: one per seed robot) the control loop of
:func:`cablesim.runner.run_scenario` is replayed stage by stage on the scenario's own robot,
trajectory and controller, and each stage is timed:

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
floor's. ``--run`` also times ``run_scenario`` itself for two durations and takes the
difference, so that start-up (compilation, log header) cancels. Every figure is the best of the
repeats: the machine may be shared, and the minimum is least disturbed by other load.
"""

from __future__ import annotations

import argparse
import copy
import cProfile
import pstats
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from cablesim.recording.recorder import STATE_TOPIC, Recorder
from cablesim.recording.schema import state_record
from cablesim.robot import Robot
from cablesim.runner import (
    _reference,
    _Stats,
    _update,
    prepare_run,
    run_scenario,
)
from cablesim.scenario import Scenario, load_scenario

REPO = Path(__file__).resolve().parents[1]
SCENARIOS = REPO / "scenarios"
#: one scenario per seed robot (CDDR with SCARA, planar elastic, KNTU CDRPM)
DEFAULT_SCENARIOS = ("trevisani2006_circle", "khosravi2011_setpoint", "kntu_oscillation100")
STAGES = ("state", "reference", "controller", "step", "record")
#: the goal for the full step against the bare physics step
RATIO_GOAL = 2.0


def _prepared(scenario: Scenario) -> tuple[Robot, Any, Any]:
    """The scenario's robot in its initial state, its trajectory and its controller, built by the
    runner's own :func:`cablesim.runner.prepare_run`."""
    robot, state, trajectory, controller = prepare_run(scenario)
    controller.reset(state)
    return robot, trajectory, controller


def stage_loop(scenario: Scenario, periods: int, folder: Path) -> dict[str, float]:
    """µs per control period of each stage over ``periods`` periods of the runner's loop."""
    robot, trajectory, controller = _prepared(scenario)
    recorder = Recorder(
        folder / "profile.mcap", metadata={}, n_cables=robot.n_cables, background="thread"
    )
    task = robot.task
    winch = robot.drive != "force"
    nsub, period, stride = scenario.steps_per_period, scenario.period, scenario.record_every
    stats = _Stats()
    totals = dict.fromkeys(STAGES, 0.0)
    clock = time.perf_counter
    state = robot.state()
    z0 = float(state.position[2])
    try:
        for k in range(periods):
            t = k * period
            t0 = clock()
            ref, ref_pos = _reference(trajectory, t, task, z0)
            t1 = clock()
            out = controller.compute(t, state, ref)
            command = np.asarray(out.command, dtype=float)
            t2 = clock()
            robot.step(command, nsub)
            t3 = clock()
            logged = copy.copy(state)
            logged.tension = robot.applied_tensions.copy()
            if k % stride == 0:
                fields = state_record(
                    logged,
                    reference_position=ref_pos,
                    reference_orientation=np.asarray(ref.orientation, dtype=float),
                    tension_command=np.asarray(out.tension_command, dtype=float),
                    solver_status=str(out.solver_status),
                    motor_torque=command if winch else None,
                    task_reference=np.asarray(ref.task_position(task), dtype=float),
                )
                if logged.passive_joint_angle.size:
                    fields["passive_joint_velocity"] = logged.passive_joint_velocity
                recorder.record(STATE_TOPIC, t, fields)
            _update(stats, logged, ref, ref_pos, command if winch else None, out)
            t4 = clock()
            # as the runner: the loop logs robot.applied_tensions, not the state's own tensions
            state = robot.state(tension=k + 1 == periods)
            t5 = clock()
            totals["reference"] += t1 - t0
            totals["controller"] += t2 - t1
            totals["step"] += t3 - t2
            totals["record"] += t4 - t3
            totals["state"] += t5 - t4
    finally:
        recorder.close()
    return {key: 1e6 * value / periods for key, value in totals.items()}


def bare_step(scenario: Scenario, steps: int) -> float:
    """µs per ``mj_step(m, d)`` from Python, the command held at the controller's first output."""
    robot, trajectory, controller = _prepared(scenario)
    state = robot.state()
    ref, _ = _reference(trajectory, 0.0, robot.task, float(state.position[2]))
    robot.set_command(np.asarray(controller.compute(0.0, state, ref).command, dtype=float))
    model, data = robot.model, copy.copy(robot.data)
    step = mujoco.mj_step
    t0 = time.perf_counter()
    for _ in range(steps):
        step(model, data)
    return 1e6 * (time.perf_counter() - t0) / steps


def run_per_period(scenario: Scenario, periods: int, folder: Path, repeats: int) -> float:
    """µs per control period of ``run_scenario`` (two durations, differenced, best of repeats)."""
    n1, n2 = max(10, periods // 10), max(10, periods // 10) + periods
    best = {n1: np.inf, n2: np.inf}
    for _ in range(repeats):
        for n in (n1, n2):
            t0 = time.perf_counter()
            run_scenario(scenario, folder, quiet=True, duration=n * scenario.period)
            best[n] = min(best[n], time.perf_counter() - t0)
    return 1e6 * (best[n2] - best[n1]) / (n2 - n1)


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
        per_period = run_per_period(scenario, periods, folder, repeats)
        row["run_us_per_step"] = per_period / nsub
        row["run_ratio"] = per_period / nsub / floor
    return row


def _print(row: dict[str, Any]) -> None:
    stages = "  ".join(f"{k} {v:7.1f}" for k, v in row["stages_us"].items())
    print(f"{row['scenario']}  [µs/period, {row['steps_per_period']} physics step(s)/period]")
    print(f"  {stages}")
    line = (
        f"  total {row['total_us_per_step']:.1f} µs/step   bare mj_step {row['mj_step_us']:.1f} "
        f"µs   ratio {row['ratio']:.2f} (goal ≤ {RATIO_GOAL:g})"
    )
    if "run_us_per_step" in row:
        line += (
            f"   run_scenario {row['run_us_per_step']:.1f} µs/step, ratio {row['run_ratio']:.2f}"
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
