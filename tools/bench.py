"""Simulation speed against the physical floor: bare ``mj_step`` vs the ``cablesim run`` step.

    python tools/bench.py [--quick] [--json PATH] [--markdown PATH] [--scenario NAME ...]
                          [--profile] [--no-extras] [--live] [--writer]

For each seed scenario in ``scenarios/``, and the plug-in example ``examples/sliding_mode.toml``
(a controller from outside cablesim, with its own kernel, loaded as ``--plugin`` loads it; it is
followed by the same scenario with a built-in controller, :data:`PLUGIN_BASELINE`, so that the
plug-in's ratio has a built-in one of the same run beside it):

* **floor**: MuJoCo alone on the scenario's own model (the robot with its overrides, integrator
  and timestep), the command held at the controller's first output, measured both as
  ``mujoco.mj_step(m, d, nstep=N)`` (the loop in C) and as a Python loop of ``mj_step`` calls,
  with MuJoCo's stage timers off as in a run (:mod:`cablesim.stage_timers`; the bindings' default,
  timers on, is reported beside it as ``mj_step_timed_us``);
* **run**: :func:`cablesim.runner.run_scenario` (state, reference, controller with its tension
  distribution, zero-order-hold stepping, MCAP recording) for two durations; the start-up (model
  compilation, log header, git revision) cancels in (T₂ − T₁)/(steps₂ − steps₁). Measured as the
  file says (``as file``: with the analytic comparison where ``[compare] enabled``) and with
  MuJoCo alone (``mujoco only``);
* **ratio**: run µs per physics step over the floor's µs per physics step (goal ≤ 2).

Also: the tension distribution per solver on the 4×2, 4×3 and 8×6 reference problems
(``tools/bench_tension.py``), the MCAP recording overhead (``tools/bench_recording.py``), and the
video, sweep and workspace figures of ``tools/bench_render.py``, ``tools/bench_sweep.py`` and
``tools/bench_workspace.py`` where those tools exist (each is run with ``--json``; "n/a" if
absent). ``--profile`` times each stage of the control loop (robot.state, the reference,
controller.compute and the tension solve inside it, robot.step, the record, the analytic plant)
on one scenario per robot. ``--live`` measures only what ``cablesim run --live`` costs with no
viewer connected and ``--rate 0``: the wall time of a seed scenario's run with the live publisher
over the same run without it, per control loop (goal < 1.1). ``--writer`` measures only the log
writer's share: wall and whole-process CPU time per physics step of five seed scenarios (MuJoCo
only, scene channel on) recording every step, every 10th and not at all, each against the floor
``mj_step(m, d, nstep=N)`` of the same run (its wall and its CPU time), with the load average.

Every time is the best of several repeats: the machine is shared, and the minimum is the
figure least disturbed by other load.

``--markdown PATH`` writes the tables as the README's Performance section shows them (the step
table; with ``--writer`` the whole-process table, with ``--quickstart`` the first-run table, with
``--scaling`` the cable-count table), the last two followed by every column measured, with
the versions and the load average of the run.
"""

from __future__ import annotations

import argparse
import copy
import cProfile
import importlib.metadata
import importlib.util
import json
import os
import platform
import pstats
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, replace
from pathlib import Path
from types import ModuleType
from typing import Any

import mujoco
import numpy as np

from cablesim.control.registry import build_controller
from cablesim.recording.recorder import STATE_TOPIC, Recorder
from cablesim.recording.schema import state_record
from cablesim.robot import Robot
from cablesim.runner import prepare_run, run_scenario
from cablesim.scenario import CompareSection, Scenario, load_scenario
from cablesim.stage_timers import stage_timers_off

REPO = Path(__file__).resolve().parents[1]
TOOLS = REPO / "tools"
SCENARIOS = REPO / "scenarios"
#: the seed papers' scenarios (kntu_* is every KNTU CDRPM file)
SEED_SCENARIOS = (
    "khosravi2011_setpoint",
    "khosravi2011_pose_target",
    "trevisani2006_step",
    "trevisani2006_line",
    "trevisani2006_circle",
    "trevisani2006_circle_slack",
)
#: plug-in examples: (scenario, the plug-in file that registers its controller)
PLUGIN_EXAMPLES = (
    (REPO / "examples" / "sliding_mode.toml", REPO / "examples" / "sliding_mode.py"),
)
#: the built-in controller benched beside each plug-in example on the example's own scenario
#: (robot, trajectory, timing, recording), so that the two ratios come from the same run: paper
#: 002's PD with the pseudo-inverse distribution (force-controlled cables, spatial task)
PLUGIN_BASELINE = {"type": "decentralized_pd", "tension": {"method": "pinv"}}
#: one scenario per robot for the stage profile
PROFILE_SCENARIOS = ("khosravi2011_setpoint", "trevisani2006_line", "kntu_lspb_qp")
#: the ratio the full step should stay within, against the bare physics step
RATIO_GOAL = 2.0


@dataclass(frozen=True)
class Sizes:
    """How much each measurement runs."""

    floor_steps: int
    """physics steps per floor measurement"""
    run_short: int
    """control periods of the short run (T₁)"""
    run_extra: int
    """extra control periods of the long run (T₂ − T₁)"""
    repeats: int
    profile_periods: int
    tension_problems: int
    tension_rounds: int
    recording_steps: int


FULL = Sizes(5000, 500, 5000, 3, 1000, 200, 3, 20000)
QUICK = Sizes(1000, 200, 2000, 2, 200, 40, 1, 3000)
#: run lengths for the Python loop (tens of times slower per period than the compiled one)
PYTHON_RUN = {FULL: (100, 1500), QUICK: (50, 250)}


# ------------------------------------------------------------------------------ scenario setup
def _scenario_files(names: list[str] | None) -> list[Path]:
    if names:
        return [
            Path(n)
            if Path(n).is_file()
            else SCENARIOS / (n if n.endswith(".toml") else f"{n}.toml")
            for n in names
        ]
    files = [SCENARIOS / f"{n}.toml" for n in SEED_SCENARIOS]
    examples = [scenario for scenario, _ in PLUGIN_EXAMPLES if scenario.is_file()]
    return [f for f in files if f.is_file()] + sorted(SCENARIOS.glob("kntu_*.toml")) + examples


def with_builtin_controller(scenario: Scenario) -> Scenario:
    """``scenario`` with the :data:`PLUGIN_BASELINE` controller in place of its own, named
    ``<name>_<controller type>``."""
    from cablesim.scenario import DecentralizedPDConfig

    config = DecentralizedPDConfig.model_validate(PLUGIN_BASELINE)
    path = Path(f"{scenario.name}_{config.type}.toml")
    if scenario.path is not None:
        path = scenario.path.with_name(path.name)
    file = scenario.file.model_copy(update={"controller": config})
    return replace(scenario, file=file, controller=config, path=path)


def _benched(names: list[str] | None) -> list[Scenario]:
    """The scenarios of :func:`_scenario_files`, each plug-in example followed by
    :func:`with_builtin_controller` of it (measured in the same run)."""
    examples = {scenario.resolve() for scenario, _ in PLUGIN_EXAMPLES}
    out = []
    for path in _scenario_files(names):
        out.append(load_scenario(path))
        if path.resolve() in examples:
            out.append(with_builtin_controller(out[-1]))
    return out


def _without_compare(scenario: Scenario) -> Scenario:
    return replace(scenario, file=scenario.file.model_copy(update={"compare": CompareSection()}))


def _prepared(scenario: Scenario) -> tuple[Robot, Any, Any]:
    """The scenario's robot in its initial state, its trajectory and its controller, built by the
    runner's own :func:`cablesim.runner.prepare_run`."""
    robot, state, trajectory, controller = prepare_run(scenario)
    controller.reset(state)
    return robot, trajectory, controller


# ------------------------------------------------------------------------------------ floor
def _floor_start(scenario: Scenario) -> tuple[Any, Any]:
    """(model, data) the floors step from: the scenario's model in its initial state, the
    command held at the controller's first output (so that the platform moves as in the run,
    not in free fall)."""
    from cablesim.runner.tracking import _reference

    robot, trajectory, controller = _prepared(scenario)
    state = robot.state()
    ref, _ = _reference(trajectory, 0.0, robot.task, float(state.position[2]))
    robot.set_command(np.asarray(controller.compute(0.0, state, ref).command, dtype=float))
    return robot.model, copy.copy(robot.data)


def floor(scenario: Scenario, sizes: Sizes) -> dict[str, float]:
    """µs per bare ``mj_step`` on the scenario's model from :func:`_floor_start`'s state."""
    model, start = _floor_start(scenario)
    n = sizes.floor_steps
    c_loop, py_loop, timed = np.inf, np.inf, np.inf
    for _ in range(sizes.repeats):
        data = copy.copy(start)
        t0 = time.perf_counter()
        mujoco.mj_step(model, data, nstep=n)  # the bindings' default: every stage timed
        timed = min(timed, time.perf_counter() - t0)
        with stage_timers_off():  # as cablesim runs it
            data = copy.copy(start)
            t0 = time.perf_counter()
            mujoco.mj_step(model, data, nstep=n)
            c_loop = min(c_loop, time.perf_counter() - t0)
            data = copy.copy(start)
            step = mujoco.mj_step
            t0 = time.perf_counter()
            for _ in range(n):
                step(model, data)
            py_loop = min(py_loop, time.perf_counter() - t0)
    return {
        "mj_step_nstep_us": 1e6 * c_loop / n,
        "mj_step_python_us": 1e6 * py_loop / n,
        "mj_step_timed_us": 1e6 * timed / n,
    }


# ------------------------------------------------------------------------------------- live
#: (scenario, control loop, duration [s]) of the live-overhead measurement
LIVE_RUNS = (
    ("trevisani2006_circle_slack", "compiled", 2.5),
    ("trevisani2006_circle", "python", 1.0),
)
#: what --live may cost with no viewer at --rate 0
LIVE_GOAL = 1.1


def live_overhead(sizes: Sizes, folder: Path) -> list[dict[str, Any]]:
    """Wall time of ``run_scenario`` with a :class:`cablesim.live.LivePublisher` (rate 0, no
    client) over the same run without, best of the repeats, the two interleaved."""
    from cablesim.live import LivePublisher, LiveServer

    rows = []
    with LiveServer(port=0) as server:
        for name, engine, duration in LIVE_RUNS:
            scenario = load_scenario(SCENARIOS / f"{name}.toml").with_duration(duration)
            best = {"plain": np.inf, "live": np.inf}
            run_scenario(scenario, folder, quiet=True, engine=engine)  # warm: kernels, caches
            for _ in range(max(5, 2 * sizes.repeats)):  # a shared machine: the best of many
                for kind in best:
                    live = LivePublisher(server, rate=0.0) if kind == "live" else None
                    result = run_scenario(scenario, folder, quiet=True, engine=engine, live=live)
                    wall = float(result.summary["wall_time_s"])
                    if live is not None:
                        t1 = time.perf_counter()
                        live.close()
                        wall += time.perf_counter() - t1
                    best[kind] = min(best[kind], wall)
            rows.append(
                {
                    "scenario": name,
                    "engine": str(result.summary["engine"]),
                    "periods": scenario.n_periods,
                    "plain_s": best["plain"],
                    "live_s": best["live"],
                    "ratio": best["live"] / best["plain"],
                }
            )
    return rows


def _print_live(rows: list[dict[str, Any]]) -> None:
    print("cablesim run --live, no viewer, --rate 0 (wall time of the run, best of the repeats)")
    for r in rows:
        print(
            f"  {r['scenario']:28s} {r['engine'].split()[0]:8s} {r['periods']:6d} periods  "
            f"plain {r['plain_s']:.3f} s  live {r['live_s']:.3f} s  ratio {r['ratio']:.3f}"
        )
    over = [r["scenario"] for r in rows if r["ratio"] >= LIVE_GOAL]
    print(f"goal < {LIVE_GOAL:g}×: {len(over)} run(s) at or above it")


# -------------------------------------------------------------------------------------- run
def run_step(
    scenario: Scenario, sizes: Sizes, folder: Path, engine: str = "auto"
) -> dict[str, float | str]:
    """µs per control period of ``run_scenario``: (T₂ − T₁)/(n₂ − n₁), best of the repeats,
    with T the run's own wall time (the control loop and the log's completion, without the
    model compilation and the log header, which the difference would cancel anyway)."""
    n1, extra = (sizes.run_short, sizes.run_extra) if engine != "python" else PYTHON_RUN[sizes]
    n2 = n1 + extra
    best = {n1: np.inf, n2: np.inf}
    total = {n1: np.inf, n2: np.inf}
    status = "completed"
    infeasible = 0
    used = ""
    for _ in range(sizes.repeats):
        for n in (n1, n2):
            t0 = time.perf_counter()
            result = run_scenario(
                scenario, folder, quiet=True, duration=n * scenario.period, engine=engine
            )
            total[n] = min(total[n], time.perf_counter() - t0)
            best[n] = min(best[n], float(result.summary["wall_time_s"]))
            if result.status != "completed" and not result.status.startswith("failed"):
                status = result.status
            infeasible = int(result.summary["infeasible_tension_steps"])
            used = str(result.summary["engine"])
    per_period = (best[n2] - best[n1]) / (n2 - n1)
    return {
        "us_per_period": 1e6 * per_period,
        "us_per_physics_step": 1e6 * per_period / scenario.steps_per_period,
        "startup_ms": 1e3 * (total[n1] - n1 * per_period),
        "status": status,
        "infeasible_steps_long_run": infeasible,
        "engine": used,
    }


def bench_scenario(path: Path | Scenario, sizes: Sizes, folder: Path) -> dict[str, Any]:
    scenario = path if isinstance(path, Scenario) else load_scenario(path)
    row: dict[str, Any] = {
        "scenario": scenario.name,
        "robot": scenario.file.robot.name,
        "integrator": scenario.integrator,
        "timestep_s": scenario.timestep,
        "steps_per_period": scenario.steps_per_period,
        "compare": scenario.file.compare.enabled,
    }
    row.update(floor(scenario, sizes))
    mujoco_only = _without_compare(scenario)
    row["run_mujoco_only"] = run_step(mujoco_only, sizes, folder)
    row["run_python_loop"] = run_step(mujoco_only, sizes, folder, engine="python")
    if scenario.file.compare.enabled:
        # the analytic comparison beside the loop (compiled where the plant has kernels)
        row["run_as_file"] = run_step(scenario, sizes, folder)
    else:
        row["run_as_file"] = row["run_mujoco_only"]
    base = row["mj_step_nstep_us"]
    row["ratio_mujoco_only"] = row["run_mujoco_only"]["us_per_physics_step"] / base
    row["ratio_as_file"] = row["run_as_file"]["us_per_physics_step"] / base
    row["ratio_python_loop"] = row["run_python_loop"]["us_per_physics_step"] / base
    row["ratio_vs_python_loop"] = (
        row["run_mujoco_only"]["us_per_physics_step"] / row["mj_step_python_us"]
    )
    return row


# ---------------------------------------------------------------------------------- profile
_TENSION_FUNCTIONS = {
    ("tension_solver.py", "solve"),
    ("tension_distribution.py", "solve_tensions"),
    ("tension_distribution.py", "pseudo_inverse_tensions"),
    ("tension_distribution.py", "closed_form_tensions"),
}


def stage_loop(
    scenario: Scenario,
    periods: int,
    folder: Path,
    profiler: cProfile.Profile | None = None,
    clock: Any = time.perf_counter_ns,
) -> dict[str, float]:
    """The runner's per-period sequence with a timer around each stage; ns per stage, summed.
    ``profiler`` runs during the loop only (not the set-up). ``tools/profile_step.py`` uses this
    loop too: it follows :func:`cablesim.runner.run_scenario` (recording stride, writer thread,
    tensions read only where the runner reads them)."""
    from cablesim.runner.run import _RECORDER_MODE
    from cablesim.runner.setup import _make_controller
    from cablesim.runner.tracking import _reference, _Stats, _update

    robot, trajectory, controller = _prepared(scenario)
    plant = plant_controller = None
    if scenario.file.compare.enabled:
        from cablesim.plants import analytic_plant

        plant = analytic_plant(robot)
        plant_controller = _make_controller(build_controller, scenario, robot)
    task, nsub = robot.task, scenario.steps_per_period
    winch = robot.drive.input_kind == "motor_torque"  # commands are motor torques
    period, stride = scenario.period, scenario.record_every
    state = robot.state()
    if plant is not None and plant_controller is not None:
        state_a = plant.state()
        plant_controller.reset(state_a)
    z0 = float(state.position[2])
    stats = _Stats()
    spent = dict.fromkeys(
        ("robot.state", "reference", "controller.compute", "robot.step", "record", "bookkeeping"),
        0,
    )
    if plant is not None:
        spent["analytic plant"] = 0
    recorder = Recorder(
        folder / "profile.mcap",
        metadata={"robot": robot.name},
        channels=[STATE_TOPIC],
        n_cables=robot.n_cables,
        background=_RECORDER_MODE,
    )
    if profiler is not None:
        profiler.enable()
    try:
        for k in range(periods):
            t = k * period
            c0 = clock()
            ref, ref_pos = _reference(trajectory, t, task, z0)
            c1 = clock()
            out = controller.compute(t, state, ref)
            command = np.asarray(out.command, dtype=float)
            c2 = clock()
            robot.step(command, nsub)
            c3 = clock()
            logged = copy.copy(state)
            logged.tension = robot.applied_tensions.copy()
            _update(stats, logged, ref, ref_pos, command if winch else None, out)
            c4 = clock()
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
            c5 = clock()
            if plant is not None and plant_controller is not None:
                out_a = plant_controller.compute(t, state_a, ref)
                plant.advance(np.asarray(out_a.command, dtype=float), period)
                state_a = plant.state()
            c6 = clock()
            state = robot.state(tension=plant is not None or k + 1 == periods)
            c7 = clock()
            spent["reference"] += c1 - c0
            spent["controller.compute"] += c2 - c1
            spent["robot.step"] += c3 - c2
            spent["bookkeeping"] += c4 - c3
            spent["record"] += c5 - c4
            if plant is not None:
                spent["analytic plant"] += c6 - c5
            spent["robot.state"] += c7 - c6
    finally:
        if profiler is not None:
            profiler.disable()
        recorder.close()
    return {k: float(v) for k, v in spent.items()}


def profile(path: Path, sizes: Sizes, folder: Path, top: int = 12) -> dict[str, Any]:
    """µs per control period in each stage (best of the repeats), the tension solve's share of
    ``controller.compute`` (from cProfile), and cProfile's most expensive functions."""
    scenario = load_scenario(path)
    n = sizes.profile_periods
    stage_loop(scenario, min(50, n), folder)  # warm-up: imports, first allocations
    best: dict[str, float] = {}
    for _ in range(sizes.repeats):
        for stage, ns in stage_loop(scenario, n, folder).items():
            best[stage] = min(best.get(stage, np.inf), ns / n / 1e3)
    profiler = cProfile.Profile()
    stage_loop(scenario, n, folder, profiler)
    stats = pstats.Stats(profiler)
    raw: dict[Any, Any] = stats.stats  # type: ignore[attr-defined]
    compute = tension = 0.0
    functions = []
    for (filename, _, name), (_, _, tottime, cumtime, _) in raw.items():
        base = Path(filename).name
        if name == "compute" and "/control/" in filename and base != "controller.py":
            compute = max(compute, cumtime)
        if (base, name) in _TENSION_FUNCTIONS:
            tension += cumtime
        where = f"{base}:{name}" if base else name
        functions.append((tottime, cumtime, where))
    functions.sort(reverse=True)
    share = min(1.0, tension / compute) if compute > 0 else 0.0
    best["tension solve (in compute)"] = share * best["controller.compute"]
    total = sum(v for k, v in best.items() if k != "tension solve (in compute)")
    return {
        "scenario": scenario.name,
        "robot": scenario.file.robot.name,
        "periods": n,
        "us_per_period": best,
        "total_us_per_period": total,
        "cprofile_top_tottime": [
            {
                "function": w,
                "tottime_us_per_period": 1e6 * tt / n,
                "cumtime_us_per_period": 1e6 * ct / n,
            }
            for tt, ct, w in functions[:top]
        ],
    }


# ------------------------------------------------------------------------------------ extras
def _tool(name: str) -> ModuleType | None:
    """``tools/<name>.py`` imported as a module, or None if the file is absent."""
    file = TOOLS / f"{name}.py"
    if not file.is_file():
        return None
    spec = importlib.util.spec_from_file_location(f"cablesim_tools_{name}", file)
    if spec is None or spec.loader is None:
        return None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def tension(sizes: Sizes) -> dict[str, Any]:
    """Median µs per tension distribution per method on 4×2, 4×3, 8×6 (bench_tension's
    problems and methods; the slow methods on a subset, as there)."""
    tools = _tool("bench_tension")
    if tools is None:
        return {"status": "n/a (tools/bench_tension.py absent)"}
    import warnings

    warnings.simplefilter("ignore")  # qpsolvers' dense→sparse conversion notices
    rng = np.random.default_rng(0)
    out: dict[str, Any] = {}
    for case, problems in tools._cases(rng, sizes.tension_problems).items():
        n, m = problems[0][0].shape
        rows = {}
        for name, method in tools._methods(n, m).items():
            subset = problems[: max(20, len(problems) // 8)] if name in tools.SLOW else problems
            for W, w in subset[:10]:  # warm-up
                method(W, w)
            us = tools._time(method, subset, sizes.tension_rounds)
            rows[name] = float(np.median(us))
        if hasattr(tools, "_time_compiled"):
            # the compiled control loop's distribution, timed inside a numba loop
            us = tools._time_compiled(problems, sizes.tension_rounds)
            rows[tools.COMPILED] = float(np.median(us))
        out[case] = rows
    return out


def recording(sizes: Sizes, folder: Path) -> dict[str, Any]:
    """µs per record in the calling thread, foreground and background writer, against a bare
    ``mj_step`` of bench_recording's 4-cable planar robot."""
    tools = _tool("bench_recording")
    if tools is None:
        return {"status": "n/a (tools/bench_recording.py absent)"}
    steps = sizes.recording_steps
    step_us, dumps_us = tools._bench_step(steps)
    out: dict[str, Any] = {"mj_step_us": step_us, "orjson_dumps_us": dumps_us}
    for background in (False, True):
        mode = "background" if background else "foreground"
        r = tools._bench_mode(folder / f"rec_{mode}.mcap", steps, background)
        out[mode] = {
            "calling_thread_us_per_record": r["calling_thread_us"],
            "record_call_us": r["record_us"],
            "open_ms": r["open_ms"],
        }
    return out


#: optional tools: (file stem, arguments for --quick, arguments otherwise, summary of its JSON)
def _render_summary(report: Any) -> dict[str, Any]:
    return {
        r["robot"]: {
            "render_encode_fps": r["render_encode_fps"],
            "render_fps": r["render_fps"],
            "backend": r["backend"],
        }
        for r in report.get("results", [])
    } | {"size": f"{report.get('width')}x{report.get('height')}", "quality": report.get("quality")}


def _workspace_summary(report: Any) -> dict[str, Any]:
    return {
        f"{r['robot']} ({r['poses']} poses, {r['wrenches_per_pose']} wrench/pose)": {
            "us_per_pose": r["us_per_pose"],
            "lp_us_per_pose": r["lp_us_per_pose"],
        }
        for r in report
    }


def _raw(report: Any) -> Any:
    return report


EXTRA_TOOLS: dict[str, tuple[str, list[str], list[str], Any]] = {
    "video": ("bench_render", ["--robot", "kntu_cdrpm", "--seconds", "1"], [], _render_summary),
    "sweep": ("bench_sweep", [], [], _raw),
    "workspace": ("bench_workspace", ["--rounds", "1"], [], _workspace_summary),
}
#: an optional tool gets this long [s] before it is reported as timed out
EXTRA_TIMEOUT = 900.0


def extras(quick: bool, folder: Path) -> dict[str, Any]:
    """Each optional tool run as ``python tools/<tool>.py --json FILE``; "n/a" where absent."""
    out: dict[str, Any] = {}
    for key, (stem, quick_args, full_args, summary) in EXTRA_TOOLS.items():
        file = TOOLS / f"{stem}.py"
        if not file.is_file():
            out[key] = "n/a"
            continue
        target = folder / f"{stem}.json"
        args = [sys.executable, str(file), *(quick_args if quick else full_args)]
        try:
            proc = subprocess.run(
                [*args, "--json", str(target)],
                capture_output=True,
                text=True,
                timeout=EXTRA_TIMEOUT,
                cwd=REPO,
                check=False,
            )
        except subprocess.TimeoutExpired:
            out[key] = f"timed out after {EXTRA_TIMEOUT:.0f} s"
            continue
        if proc.returncode != 0 or not target.is_file():
            tail = (proc.stderr.strip().splitlines() or ["no output"])[-1]
            out[key] = f"failed (exit {proc.returncode}): {tail}"
            continue
        try:
            out[key] = summary(json.loads(target.read_text()))
        except (KeyError, TypeError, AttributeError, ValueError) as err:
            out[key] = {"unparsed": f"{type(err).__name__}: {err}"}
    return out


# ------------------------------------------------------------------------------------ report
def _scenario_table(rows: list[dict[str, Any]]) -> list[str]:
    lines = [
        "| scenario | robot | integrator, dt | mj_step nstep [µs] | mj_step loop [µs] "
        "| run, MuJoCo only [µs/step] | ratio | Python loop [µs/step] | ratio "
        "| run as file [µs/step] | ratio |",
        "|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for r in rows:
        as_file = (
            f"{r['run_as_file']['us_per_physics_step']:.0f} | {r['ratio_as_file']:.1f}×"
            if r["compare"]
            else "(same) | "
        )
        lines.append(
            f"| {r['scenario']} | {r['robot']} | {r['integrator']}, "
            f"{1e3 * r['timestep_s']:g} ms ×{r['steps_per_period']} "
            f"| {r['mj_step_nstep_us']:.1f} | {r['mj_step_python_us']:.1f} "
            f"| {r['run_mujoco_only']['us_per_physics_step']:.0f} "
            f"| {r['ratio_mujoco_only']:.1f}× "
            f"| {r['run_python_loop']['us_per_physics_step']:.0f} "
            f"| {r['ratio_python_loop']:.1f}× | {as_file} |"
        )
    return lines


def _profile_table(rows: list[dict[str, Any]]) -> list[str]:
    stages = [
        "robot.state",
        "reference",
        "controller.compute",
        "tension solve (in compute)",
        "robot.step",
        "record",
        "bookkeeping",
        "analytic plant",
    ]
    lines = [
        "| stage [µs per control period] | " + " | ".join(r["scenario"] for r in rows) + " |",
        "|---|" + "---:|" * len(rows),
    ]
    for stage in stages:
        cells = []
        for r in rows:
            v = r["us_per_period"].get(stage)
            cells.append("–" if v is None else f"{v:.1f}")
        lines.append(f"| {stage} | " + " | ".join(cells) + " |")
    lines.append(
        "| **total** | " + " | ".join(f"**{r['total_us_per_period']:.0f}**" for r in rows) + " |"
    )
    return lines


def _tension_table(result: dict[str, Any]) -> list[str]:
    if "status" in result:
        return [result["status"]]
    cases = list(result)
    methods = list(result[cases[0]])
    lines = [
        "| method [median µs] | " + " | ".join(cases) + " |",
        "|---|" + "---:|" * len(cases),
    ]
    for m in methods:
        lines.append(f"| {m} | " + " | ".join(f"{result[c][m]:.1f}" for c in cases) + " |")
    return lines


def _load_text(start: tuple[float, ...], end: tuple[float, ...]) -> str:
    """The load average (1, 5 and 15 min) at a benchmark's start and end, and the cores."""
    return (
        f"load average (1, 5, 15 min) {start[0]:.1f} {start[1]:.1f} {start[2]:.1f} at the "
        f"start, {end[0]:.1f} {end[1]:.1f} {end[2]:.1f} at the end, {os.cpu_count()} cores"
    )


def _conditions(report: dict[str, Any]) -> str:
    """One line: the versions the report was measured with, and the load where it has one."""
    m = report["machine"]
    line = f"{m['processor']}, Python {m['python']}, MuJoCo {m['mujoco']}, numpy {m['numpy']}"
    if "numba" in m:
        line += f", numba {m['numba']}"
    if "load" in report:
        line += "; " + _load_text(report["load"]["start"], report["load"]["end"])
    return line


def markdown(report: dict[str, Any], scenarios: bool = True) -> str:
    """The report as Markdown tables, after a line of the versions and the load average
    (``scenarios=False``: every section but the first, without that line)."""
    out = [_conditions(report), ""] if scenarios else []
    if scenarios and report["scenarios"]:
        out += ["## Simulation step against the floor", "", *_scenario_table(report["scenarios"])]
        out.append("")
    if report.get("profile"):
        out += ["## Where the time goes", "", *_profile_table(report["profile"]), ""]
    if report.get("cpu"):
        out += ["## CPU time against the floor", "", *_cpu_table(report["cpu"]), ""]
    if report.get("rates"):
        out += ["## Recording rate", "", *_rates_table(report["rates"]), ""]
    if report.get("first_run"):
        out += ["## First run", "", *_first_run_table(report["first_run"]), ""]
    if report.get("quickstart"):
        out += ["## First run after install", "", *_quickstart_table(report["quickstart"]), ""]
    if report.get("scaling"):
        out += ["## Step cost against the number of cables", ""]
        out += [*_scaling_summary_table(report["scaling"]), ""]
        out += ["Every column (wall time as well as CPU time):", ""]
        out += [*_scaling_table(report["scaling"]), ""]
    if report.get("tension"):
        out += ["## Tension distribution", "", *_tension_table(report["tension"]), ""]
    if report.get("recording"):
        rec = report["recording"]
        out += ["## Recording", ""]
        if "status" in rec:
            out.append(rec["status"])
        else:
            out.append(
                f"mj_step {rec['mj_step_us']:.1f} µs; orjson.dumps {rec['orjson_dumps_us']:.1f} "
                f"µs; calling thread per record: foreground "
                f"{rec['foreground']['calling_thread_us_per_record']:.1f} µs, background "
                f"{rec['background']['calling_thread_us_per_record']:.1f} µs"
            )
        out.append("")
    if report.get("extras"):
        out += ["## Other tools", ""]
        for key, value in report["extras"].items():
            out.append(f"- {key}: {json.dumps(value)}")
        out.append("")
    return "\n".join(out)


def _print_console(report: dict[str, Any]) -> None:
    print(
        f"{'scenario':24s} {'nstep':>7s} {'loop':>7s} {'run':>8s} {'ratio':>6s} "
        f"{'python':>8s} {'ratio':>6s} {'as file':>8s} {'ratio':>6s}   [µs per physics step]"
    )
    for r in report["scenarios"]:
        as_file = r["run_as_file"]["us_per_physics_step"]
        print(
            f"{r['scenario']:24s} {r['mj_step_nstep_us']:7.1f} {r['mj_step_python_us']:7.1f} "
            f"{r['run_mujoco_only']['us_per_physics_step']:8.1f} {r['ratio_mujoco_only']:5.1f}× "
            f"{r['run_python_loop']['us_per_physics_step']:8.1f} {r['ratio_python_loop']:5.1f}× "
            f"{as_file:8.1f} {r['ratio_as_file']:5.1f}×"
        )
    over = [r["scenario"] for r in report["scenarios"] if r["ratio_mujoco_only"] > RATIO_GOAL]
    print(f"goal ≤ {RATIO_GOAL:g}× the bare mj_step: {len(over)} scenario(s) above it")
    print()
    print(markdown(report, scenarios=False))


# ------------------------------------------------------------------------------- first run
_FIRST_RUN = """
import json, sys
from cablesim.runner import run_scenario
r = run_scenario(sys.argv[1], sys.argv[2], quiet=True, quick_start=True)
print(json.dumps({"engine": r.summary["engine"], "loop_s": r.summary["wall_time_s"],
                  "pid": r.summary.get("background_compile_pid")}))
"""


def _cold_env(cache: Path) -> dict[str, str]:
    import os

    env = dict(os.environ)
    env["NUMBA_CACHE_DIR"] = str(cache)  # an empty numba cache: nothing compiled yet
    env["PYTHONPATH"] = str(REPO) + os.pathsep + env.get("PYTHONPATH", "")
    env["CABLESIM_BACKGROUND_COMPILE"] = "1"
    return env


def _timed(command: list[str], env: dict[str, str]) -> tuple[float, str]:
    start = time.perf_counter()
    done = subprocess.run(command, env=env, capture_output=True, text=True, check=True)
    return time.perf_counter() - start, done.stdout


def _stop(pid: int | None) -> None:
    # the background compiler of a cold run: waited for (it fills the cache the next run of
    # the benchmark measures), never left behind
    import os
    import signal

    if pid is None:
        return
    deadline = time.monotonic() + 900
    while time.monotonic() < deadline:
        try:
            state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
        except (OSError, IndexError):
            return
        if state == "Z":
            return
        time.sleep(0.5)
    os.kill(pid, signal.SIGKILL)


def first_run(path: Path, folder: Path) -> dict[str, Any]:
    """Wall time of the first ``cablesim run FILE`` on an empty kernel cache (a fresh install)
    as a whole process, as the command line runs it (quick start: the Python loop where it is
    quicker than compiling, the kernels compiled in the background); then ``cablesim warmup
    FILE`` on another empty cache and the first run after it."""
    cli = [sys.executable, "-m", "cablesim.cli"]
    row: dict[str, Any] = {"scenario": path.stem}
    cold = Path(tempfile.mkdtemp(dir=folder))
    wall, out = _timed([sys.executable, "-c", _FIRST_RUN, str(path), str(folder)], _cold_env(cold))
    result = json.loads(out.strip().splitlines()[-1])
    row["cold_wall_s"] = wall
    row["cold_engine"] = result["engine"]
    _stop(result["pid"])
    row["second_wall_s"], _ = _timed(
        [*cli, "run", str(path), "--quiet", "--out", str(folder)], _cold_env(cold)
    )
    warm = Path(tempfile.mkdtemp(dir=folder))
    row["warmup_s"], _ = _timed([*cli, "warmup", str(path)], _cold_env(warm))
    row["after_warmup_wall_s"], _ = _timed(
        [*cli, "run", str(path), "--quiet", "--out", str(folder)], _cold_env(warm)
    )
    return row


def _first_run_table(rows: list[dict[str, Any]]) -> list[str]:
    lines = [
        "| scenario | first run, cold cache [s] | loop it ran | second run [s] "
        "| `cablesim warmup` [s] | first run after warmup [s] |",
        "|---|---:|---|---:|---:|---:|",
    ]
    for r in rows:
        loop = "compiled" if r["cold_engine"] == "compiled" else "Python"
        lines.append(
            f"| {r['scenario']} | {r['cold_wall_s']:.1f} | {loop} | {r['second_wall_s']:.1f} "
            f"| {r['warmup_s']:.0f} | {r['after_warmup_wall_s']:.1f} |"
        )
    return lines


# ------------------------------------------------------------------------------ quickstart
def quickstart(files: list[Path], folder: Path, warm: Path | None = None) -> dict[str, Any]:
    """What a fresh install meets (each run a whole process, as the command line runs it; wall
    time, and the process's CPU time, every thread, which the machine's other load does not
    inflate):

    * **cold**: each file's first run on an empty kernel cache, as ``cablesim run`` does it
      (the Python loop where it is quicker than compiling; files that compile first are not
      run, their row says so; no background compile is started);
    * **warmup**: ``cablesim warmup FILE ...`` of all the files on another empty cache, in
      parallel processes, as the Quickstart runs it;
    * **after warmup**: each file's first run on that cache.

    ``warm``: a cache folder to warm instead of an empty one (one a previous measurement
    warmed: the warmup then only checks it, and its time says so).
    """
    import os
    import resource

    from cablesim.warmup import python_loop_is_quicker

    def env(cache: Path) -> dict[str, str]:
        out = _cold_env(cache)
        out["CABLESIM_BACKGROUND_COMPILE"] = "0"  # nothing left running after the benchmark
        return out

    def children_cpu() -> float:
        usage = resource.getrusage(resource.RUSAGE_CHILDREN)
        return usage.ru_utime + usage.ru_stime

    def first(path: Path, cache: Path) -> tuple[float, float, str]:
        cpu = children_cpu()
        wall, out = _timed([sys.executable, "-c", _FIRST_RUN, str(path), str(folder)], env(cache))
        engine = str(json.loads(out.strip().splitlines()[-1])["engine"])
        return wall, children_cpu() - cpu, engine

    cold_cache = Path(tempfile.mkdtemp(dir=folder))
    warm_cache = warm if warm is not None else Path(tempfile.mkdtemp(dir=folder))
    rows: list[dict[str, Any]] = []
    load = [os.getloadavg()[0]]
    for path in files:
        scenario = load_scenario(path)
        row: dict[str, Any] = {"scenario": path.stem}
        if python_loop_is_quicker(scenario.n_periods, scenario.file.compare.enabled):
            row["cold_wall_s"], row["cold_cpu_s"], row["cold_engine"] = first(path, cold_cache)
        else:
            row["cold_wall_s"], row["cold_cpu_s"], row["cold_engine"] = None, None, "compiles first"
        rows.append(row)
    load.append(os.getloadavg()[0])
    warmup_s, _ = _timed(
        [sys.executable, "-m", "cablesim.cli", "warmup", *map(str, files)], env(warm_cache)
    )
    load.append(os.getloadavg()[0])
    for row, path in zip(rows, files, strict=True):
        wall, cpu, engine = first(path, warm_cache)
        row["after_warmup_wall_s"], row["after_warmup_cpu_s"], row["after_warmup_engine"] = (
            wall,
            cpu,
            engine,
        )
    load.append(os.getloadavg()[0])
    return {"warmup_s": warmup_s, "warm_cache_given": warm is not None, "load": load, "rows": rows}


def _quickstart_table(result: dict[str, Any]) -> list[str]:
    load = result["load"]
    cache = "a cache warmed before" if result.get("warm_cache_given") else "an empty cache"
    lines = [
        f"`cablesim warmup` of these files on {cache}: {result['warmup_s']:.0f} s; load "
        f"average {min(load):.1f}–{max(load):.1f}; wall time (CPU time) of each whole process",
        "",
        "| scenario | first run, empty cache [s] | loop it ran | first run after warmup [s] "
        "| loop it ran |",
        "|---|---:|---|---:|---|",
    ]
    for r in result["rows"]:
        cold = "–"
        if r["cold_wall_s"] is not None:
            cold = f"{r['cold_wall_s']:.1f} ({r['cold_cpu_s']:.1f})"
        after = f"{r['after_warmup_wall_s']:.1f} ({r['after_warmup_cpu_s']:.1f})"
        lines.append(
            f"| {r['scenario']} | {cold} | {r['cold_engine'].split(' (')[0]} "
            f"| {after} | {r['after_warmup_engine'].split(' (')[0]} |"
        )
    return lines


# -------------------------------------------------------------------------------- CPU time
def _floor_cpu_us(scenario: Scenario, sizes: Sizes) -> float:
    # the floor as process CPU time: what the machine's other load does not inflate; from the
    # same state as floor()'s
    model, start = _floor_start(scenario)
    best = np.inf
    for _ in range(sizes.repeats):
        data = copy.copy(start)
        with stage_timers_off():  # as cablesim runs it
            c0 = time.process_time()
            mujoco.mj_step(model, data, nstep=sizes.floor_steps)
            best = min(best, time.process_time() - c0)
    return 1e6 * best / sizes.floor_steps


def _run_cpu_us(scenario: Scenario, sizes: Sizes, folder: Path) -> tuple[float, str]:
    n1, n2 = sizes.run_short, sizes.run_short + sizes.run_extra
    cpu = {n1: np.inf, n2: np.inf}
    engine = ""
    for _ in range(sizes.repeats):
        for n in (n1, n2):
            c0 = time.process_time()
            result = run_scenario(scenario, folder, quiet=True, duration=n * scenario.period)
            cpu[n] = min(cpu[n], time.process_time() - c0)
            engine = str(result.summary["engine"])
    per_step = (cpu[n2] - cpu[n1]) / ((n2 - n1) * scenario.steps_per_period)
    return 1e6 * per_step, engine


def cpu_ratios(path: Path | Scenario, sizes: Sizes, folder: Path) -> dict[str, Any]:
    """CPU time per physics step (every thread of the process: loop, plant, log writers) of the
    run MuJoCo alone and as the file says (with its analytic comparison), against the floor's
    CPU time: on a machine busy with other work, wall time also counts the time the process
    waits for a core, CPU time does not."""
    scenario = path if isinstance(path, Scenario) else load_scenario(path)
    base = _floor_cpu_us(scenario, sizes)
    alone, engine_alone = _run_cpu_us(_without_compare(scenario), sizes, folder)
    as_file, engine_file = _run_cpu_us(scenario, sizes, folder)
    return {
        "scenario": scenario.name,
        "floor_cpu_us": base,
        "mujoco_only_cpu_us": alone,
        "as_file_cpu_us": as_file,
        "ratio_mujoco_only": alone / base,
        "ratio_as_file": as_file / base,
        "engine_as_file": engine_file,
        "engine_mujoco_only": engine_alone,
    }


def _cpu_table(rows: list[dict[str, Any]]) -> list[str]:
    lines = [
        "| scenario | floor CPU [µs/step] | MuJoCo only | ratio | as file | ratio |",
        "|---|---:|---:|---:|---:|---:|",
    ]
    for r in rows:
        lines.append(
            f"| {r['scenario']} | {r['floor_cpu_us']:.1f} | {r['mujoco_only_cpu_us']:.1f} "
            f"| {r['ratio_mujoco_only']:.1f}× | {r['as_file_cpu_us']:.1f} "
            f"| {r['ratio_as_file']:.1f}× |"
        )
    return lines


# -------------------------------------------------------------------------- recording rate
#: log every k-th control period (1 kHz control: 1000, 100 and 10 records per simulated second)
RECORD_STRIDES = (1, 10, 100)


def _run_costs(scenario: Scenario, sizes: Sizes, folder: Path) -> tuple[float, float]:
    """(wall, CPU) µs per physics step of ``run_scenario``: (T₂ − T₁)/(n₂ − n₁) of each, best of
    the repeats; wall is the run's own wall time, CPU the whole process's (every thread: the
    loop, the payload and MCAP writer threads)."""
    n1, n2 = sizes.run_short, sizes.run_short + sizes.run_extra
    wall = {n1: np.inf, n2: np.inf}
    cpu = {n1: np.inf, n2: np.inf}
    for _ in range(sizes.repeats):
        for n in (n1, n2):
            c0 = time.process_time()
            result = run_scenario(scenario, folder, quiet=True, duration=n * scenario.period)
            cpu[n] = min(cpu[n], time.process_time() - c0)
            wall[n] = min(wall[n], float(result.summary["wall_time_s"]))
    steps = (n2 - n1) * scenario.steps_per_period
    return 1e6 * (wall[n2] - wall[n1]) / steps, 1e6 * (cpu[n2] - cpu[n1]) / steps


def recording_rates(path: Path, sizes: Sizes, folder: Path) -> dict[str, Any]:
    """The compiled loop's wall and CPU time per physics step (all threads of the process: the
    loop, the payload and MCAP writer threads) against the record stride, MuJoCo alone: runs of
    two lengths, (T₂ − T₁)/(n₂ − n₁) as :func:`run_step` (best of the repeats), with the floor
    of the same run."""
    scenario = _without_compare(load_scenario(path))
    base = floor(scenario, sizes)["mj_step_nstep_us"]
    base_cpu = _floor_cpu_us(scenario, sizes)
    rows = []
    for stride in RECORD_STRIDES:
        case = replace(scenario, record_every=stride)
        wall_us, cpu_us = _run_costs(case, sizes, folder)
        rows.append(
            {
                "records_per_s": 1.0 / (stride * case.period),
                "wall_us_per_step": wall_us,
                "cpu_us_per_step": cpu_us,
                "wall_ratio": wall_us / base,
                "cpu_ratio": cpu_us / base_cpu,
            }
        )
    return {"scenario": scenario.name, "floor_us": base, "floor_cpu_us": base_cpu, "rows": rows}


# ------------------------------------------------------------------------------ log writer
#: seed scenarios of the log writer's benchmark
WRITER_SCENARIOS = (
    "khosravi2011_setpoint",
    "trevisani2006_circle",
    "trevisani2006_circle_slack",
    "kntu_oscillation100",
    "kntu_lspb_qp",
)
#: record strides of the log writer's benchmark; 0: no record but the first and the last
WRITER_STRIDES = {"every step": 1, "every 10th": 10, "off": 0}
#: the same with the protobuf message encoding (recording off is the same in both)
PROTOBUF_STRIDES = {"every step protobuf": 1, "every 10th protobuf": 10}
#: zstd levels compared on the chunks of each encoding's every-step log, beside the log's own
#: parameters ("log": CHUNK_ZSTD of its encoding)
ZSTD_LEVELS: tuple[int | str, ...] = (1, -1, "log")


def _with_recording(scenario: Scenario, **update: Any) -> Scenario:
    recording = scenario.file.recording.model_copy(update=update)
    return replace(scenario, file=scenario.file.model_copy(update={"recording": recording}))


def zstd_levels(path: Path, encoding: str, repeats: int = 7) -> dict[str, dict[str, float]]:
    """CPU µs per record and compressed bytes per record of the state channel's payloads of the
    log ``path``, cut into chunks as the writer cuts them, at each of :data:`ZSTD_LEVELS`
    (best of ``repeats``; "log": the zstd parameters of ``encoding``'s logs)."""
    from cablesim.recording import DEFAULT_CHUNK_SIZE
    from cablesim.recording.mcap_writer import chunk_compressor
    from cablesim.recording.reader import read_contents
    from cablesim.recording.recorder import CHUNK_ZSTD

    contents = read_contents(path)
    payloads = [
        m.data for m in contents.messages if contents.channels[m.channel_id].topic == STATE_TOPIC
    ]
    data = b"".join(payloads)
    # cut as the writer cuts: a chunk ends with the record that takes it past the chunk size
    # (zstd picks a level's parameters by the input's size: a chunk of 256 kB exactly is
    # compressed with a smaller window than one just over it)
    chunks, start, end = [], 0, 0
    for payload in payloads:
        end += len(payload)
        if end - start > DEFAULT_CHUNK_SIZE:
            chunks.append(data[start:end])
            start = end
    chunks.append(data[start:end])
    out = {}
    for level in ZSTD_LEVELS:
        compress = chunk_compressor(CHUNK_ZSTD[encoding] if level == "log" else level).compress
        best, size = np.inf, 0
        for _ in range(repeats):
            c0 = time.process_time()
            size = sum(len(compress(chunk)) for chunk in chunks)
            best = min(best, time.process_time() - c0)
        out[str(level)] = {
            "record_bytes": len(data) / len(payloads),
            "cpu_us_per_record": 1e6 * best / len(payloads),
            "compressed_bytes_per_record": size / len(payloads),
        }
    return out


def writer_side_cpu(scenario: Scenario, sizes: Sizes, folder: Path) -> dict[str, float]:
    """CPU µs per recorded period of the compiled loop's writer side alone, per encoding: the
    record blocks of ``sizes.run_extra`` periods of the scenario's compiled loop (MuJoCo only,
    a row every period) replayed through the runner's block writer into a :class:`Recorder` in
    thread mode with the scene channel on — its block thread (payloads, scene, batching) and
    MCAP writer thread (records, zstd, CRCs, writes), the loop and the run diagnostics left
    out; the whole process's CPU time, best of the repeats."""
    from cablesim.recording.foxglove import (
        SCENE_SCHEMA_NAME,
        SCENE_TOPIC,
        SceneTopic,
        scene_geometry_from_robot,
    )
    from cablesim.runner.compiled_loop import _BlockWriter, compile_program

    scenario = scenario.with_duration(sizes.run_extra * scenario.period)
    robot, state, trajectory, controller = prepare_run(scenario)
    controller.reset(state)
    program, _ = compile_program(scenario, robot, state, trajectory, controller, every_period=True)
    if program is None:
        return {}
    blocks, k = [], 0
    while k < sizes.run_extra:
        _, k, rows, _ = program.run_block(k)
        blocks.append(program.take(rows))
    periods = sum(b.shape[0] for b in blocks)
    top = max(1.0, 2.0 * float(np.nanmax(np.abs(state.tension))))
    out = {}
    for encoding in ("json", "protobuf"):
        best = np.inf
        for _ in range(sizes.repeats + 1):  # the first also loads the writer's kernels
            scene = SceneTopic(scene_geometry_from_robot(robot), tension_range=(0.0, top))
            recorder = Recorder(
                folder / "writer_side.mcap",
                metadata={},
                n_cables=robot.n_cables,
                background="thread",
                extra_channels={SCENE_TOPIC: (SCENE_SCHEMA_NAME, scene.schema_bytes)},
                encoding=encoding,
            )
            c0 = time.process_time()
            writer = _BlockWriter(program, recorder, scene)
            for block in blocks:
                writer.put(block)
            writer.close()
            recorder.close()
            best = min(best, time.process_time() - c0)
        out[encoding] = 1e6 * best / periods
    return out


def writer_ratios(path: Path, sizes: Sizes, folder: Path) -> dict[str, Any]:
    """Wall and whole-process CPU time per physics step of the compiled loop, MuJoCo alone,
    the Foxglove scene channel on, recording every control period, every 10th and none (the
    first and the final record only), in the JSON and (every step, every 10th) the protobuf
    message encoding, each against the floor ``mj_step(m, d, nstep=N)`` on the same model
    measured in the same run (its wall and its CPU time); and the zstd levels on the chunks of
    each encoding's every-step log (:func:`zstd_levels`)."""
    scenario = _with_recording(_without_compare(load_scenario(path)), scene=True)
    floors = floor(scenario, sizes)
    base = floors["mj_step_nstep_us"]
    base_cpu = _floor_cpu_us(scenario, sizes)
    row: dict[str, Any] = {
        "scenario": scenario.name,
        "floor_us": base,
        "floor_cpu_us": base_cpu,
        "floor_timed_us": floors["mj_step_timed_us"],  # the bindings' default: stages timed
    }
    cases = [(label, stride, "json") for label, stride in WRITER_STRIDES.items()]
    cases += [(label, stride, "protobuf") for label, stride in PROTOBUF_STRIDES.items()]
    row["zstd"] = {}
    for label, stride, encoding in cases:
        every = stride or sizes.run_short + sizes.run_extra + 1
        case = replace(_with_recording(scenario, encoding=encoding), record_every=every)
        wall_us, cpu_us = _run_costs(case, sizes, folder)
        row[label] = {
            "wall_us": wall_us,
            "cpu_us": cpu_us,
            "wall_ratio": wall_us / base,
            "cpu_ratio": cpu_us / base_cpu,
        }
        if stride == 1:  # the log of the case's last run
            row["zstd"][encoding] = zstd_levels(folder / f"{scenario.name}.mcap", encoding)
    row["writer_side_us"] = writer_side_cpu(scenario, sizes, folder)
    return row


def _writer_table(rows: list[dict[str, Any]]) -> list[str]:
    labels = [*WRITER_STRIDES, *PROTOBUF_STRIDES]
    head = " | ".join(f"{label} wall | CPU" for label in labels)
    lines = [
        f"| scenario | floor wall / CPU [µs/step] (stages timed) | {head} |",
        "|---|---:|" + "---:|" * (2 * len(labels)),
    ]
    for r in rows:
        cells = " | ".join(
            f"{r[label]['wall_ratio']:.2f}× | {r[label]['cpu_ratio']:.2f}×" for label in labels
        )
        lines.append(
            f"| {r['scenario']} | {r['floor_us']:.1f} / {r['floor_cpu_us']:.1f} "
            f"({r.get('floor_timed_us', float('nan')):.1f}) | {cells} |"
        )
    lines += [
        "",
        "the writer side alone (block and MCAP writer threads, blocks of a run replayed, "
        "scene on, diagnostics off): CPU µs per recorded period",
        "",
        "| scenario | JSON | protobuf |",
        "|---|---:|---:|",
    ]
    for r in rows:
        side = r.get("writer_side_us") or {}
        cells = " | ".join(f"{side[e]:.2f}" if e in side else "—" for e in ("json", "protobuf"))
        lines.append(f"| {r['scenario']} | {cells} |")
    lines += [
        "",
        "zstd on the state channel's chunks of the every-step logs: CPU µs per record, "
        "compressed bytes per record",
        "",
        "| scenario | encoding | bytes/record | "
        + " | ".join("the log's" if v == "log" else f"level {v}" for v in ZSTD_LEVELS)
        + " |",
        "|---|---|---:|" + "---:|" * len(ZSTD_LEVELS),
    ]
    for r in rows:
        for encoding, levels in r["zstd"].items():
            cells = " | ".join(
                f"{levels[str(v)]['cpu_us_per_record']:.2f} µs, "
                f"{levels[str(v)]['compressed_bytes_per_record']:.0f} B"
                for v in ZSTD_LEVELS
            )
            size = levels[str(ZSTD_LEVELS[0])]["record_bytes"]
            lines.append(f"| {r['scenario']} | {encoding} | {size:.0f} | {cells} |")
    return lines


#: the README's whole-process table: (heading, case of :func:`writer_ratios`, ratio key)
_WRITER_SUMMARY_COLUMNS = (
    ("CPU, every period, protobuf", "every step protobuf", "cpu_ratio"),
    ("CPU, every period, JSON", "every step", "cpu_ratio"),
    ("CPU, recording off", "off", "cpu_ratio"),
    ("wall, every period, protobuf", "every step protobuf", "wall_ratio"),
)


def _writer_summary_table(rows: list[dict[str, Any]]) -> list[str]:
    """The whole process against the floor, as the README shows it: the floor's CPU time
    (stage timers off, as a run steps) beside its wall time with the stages timed (the
    bindings' default), then the ratios of every-period and no recording."""
    heads = " | ".join(h for h, _, _ in _WRITER_SUMMARY_COLUMNS)
    lines = [
        f"| scenario | floor [µs/step]: CPU, untimed / wall, stages timed | {heads} |",
        "|---|---:|" + "---:|" * len(_WRITER_SUMMARY_COLUMNS),
    ]
    for r in rows:
        cells = " | ".join(f"{r[case][key]:.2f}×" for _, case, key in _WRITER_SUMMARY_COLUMNS)
        floors = f"{r['floor_cpu_us']:.1f} / {r.get('floor_timed_us', float('nan')):.1f}"
        lines.append(f"| {r['scenario']} | {floors} | {cells} |")
    return lines


def _writer_side_line(rows: list[dict[str, Any]]) -> str:
    """The range over the scenarios of the writer side's CPU per recorded period, per encoding
    (:func:`writer_side_cpu`); empty where no row has it."""
    parts = []
    for encoding, name in (("json", "JSON"), ("protobuf", "protobuf")):
        values = [r["writer_side_us"][encoding] for r in rows if r.get("writer_side_us")]
        if values:
            low, high = f"{min(values):.1f}", f"{max(values):.1f}"
            parts.append(f"{name} {low if low == high else low + '–' + high} µs")
    if not parts:
        return ""
    return f"The writer side alone, per recorded period: {', '.join(parts)} of CPU."


def writer_markdown(
    rows: list[dict[str, Any]], start: tuple[float, ...], end: tuple[float, ...]
) -> str:
    """``--writer``'s report as Markdown: the README's table and the writer side's range, then
    every measured column (:func:`_writer_table`)."""
    out = ["## Whole process with the log writer", ""]
    out += [_load_text(start, end) + "; ratios to the floor of the same run", ""]
    out += [*_writer_summary_table(rows), ""]
    side = _writer_side_line(rows)
    if side:
        out += [side, ""]
    out += ["Every column:", "", *_writer_table(rows), ""]
    return "\n".join(out)


def _rates_table(result: dict[str, Any]) -> list[str]:
    lines = [
        f"{result['scenario']}, floor {result['floor_us']:.1f} µs per step wall, "
        f"{result['floor_cpu_us']:.1f} CPU; CPU: every thread of the process (loop, payloads, "
        "MCAP writer), its ratio against the floor's CPU time",
        "",
        "| records per simulated second | wall [µs/step] | ratio | CPU [µs/step] | ratio |",
        "|---:|---:|---:|---:|---:|",
    ]
    for r in result["rows"]:
        lines.append(
            f"| {r['records_per_s']:.0f} | {r['wall_us_per_step']:.1f} | {r['wall_ratio']:.1f}× "
            f"| {r['cpu_us_per_step']:.1f} | {r['cpu_ratio']:.1f}× |"
        )
    return lines


# --------------------------------------------------------------------------- cable count
#: the generated suspended robots of the cable-count table: (cables, motion). A 6-DOF platform
#: needs six cables at least (3R3T); four cables hold a point (3T: every cable meets at its
#: centre, one cable more than its three DOF), the 4-cable row
POINT = "3T"
SPATIAL = "3R3T"
SCALING_ROBOTS = ((4, POINT), (6, SPATIAL), (8, SPATIAL), (12, SPATIAL), (16, SPATIAL))
#: what each row of the table is: the decentralised PD's kernel controls six DOF (a point runs
#: it in the Python loop), so the point flies under computed torque on winches, as skycam4 does
_KINDS = {
    POINT: "3T point, winches, computed torque",
    SPATIAL: "3R3T platform, force cables, decentralised PD",
}
#: [m] winch drum radius of the point robot: 200 N·m for its 2000 N rating
_DRUM = 0.1


def ring_robot(m: int, motion: str = SPATIAL) -> str:
    """Description file (``cablesim robot build``) of a suspended robot with ``m`` cables
    anchored on a circle of radius 2 m at 3 m height, 10 … 2000 N, a 20 kg platform homed at
    1 m height. 3R3T: force-controlled cables, the attachments on the platform's top face at
    radius 0.2 m, turned by ±15° about the vertical in turn (the cables lean both ways, so the
    platform resists yaw). 3T: every cable attached at the platform's centre (a point: nothing
    holds a rotation), on winches (100 mm drums, 0.01 kg·m², 0.01 N·m·s, 200 N·m)."""
    point = motion == POINT
    kind = "point" if point else "ring"
    lines = [
        f'name = "{kind}{m}"',
        f'description = "Suspended {_KINDS[motion]}, {m} cables on a ring (benchmark)."',
        f'motion = "{motion}"',
        "gravity = [0.0, 0.0, -9.81]",
        "[platform]",
        "mass = 20.0",
        "inertia = [0.1, 0.1, 0.15]",
        "[cables]",
        'model = "rigid"',
        "t_min = 10.0",
        "t_max = 2000.0",
        "[drive]",
    ]
    if point:
        lines += ['type = "winch"', f"radius = {_DRUM}", "inertia = 0.01", "friction = 0.01"]
        lines += [f"torque_max = {2000.0 * _DRUM}"]
    else:
        lines += ['type = "force"']
    for i in range(m):
        a = 2.0 * np.pi * i / m
        b = a + np.radians(15.0 if i % 2 == 0 else -15.0)
        at = "0.0, 0.0, 0.0" if point else f"{0.2 * np.cos(b):.9f}, {0.2 * np.sin(b):.9f}, 0.05"
        lines += [
            "[[cable]]",
            f"anchor = [{2.0 * np.cos(a):.9f}, {2.0 * np.sin(a):.9f}, 3.0]",
            f"attachment = [{at}]",
        ]
    lines += ["[home]", "position = [0.0, 0.0, 1.0]"]
    if point:
        lines += ["[visual]", 'platform = "sphere"', "size = [0.1]"]
    else:
        lines += ["orientation = [1.0, 0.0, 0.0, 0.0]"]
        lines += ["[visual]", 'platform = "box"', "size = [0.2, 0.2, 0.05]"]
    return "\n".join(lines) + "\n"


def ring_scenario(robot_xml: Path, motion: str = SPATIAL) -> str:
    """A move of 5 cm along x, y and z of the ring robot, logging every period: for the 3R3T
    platforms under the decentralised PD (feed-forward from the platform model), for the 3T
    point under computed torque (a 20 rad/s loop, critically damped), both with the tension QP
    (no infeasible step over the bench's runs)."""
    if motion == POINT:
        turn = ""
        controller = 'type = "computed_torque"\nkp = 400.0\nkd = 40.0'
        fallback = ""
    else:
        turn = ", orientation = [1.0, 0.0, 0.0, 0.0]"
        controller = 'type = "decentralized_pd"\nkp = 500.0\nkd = 60.0\nfeedforward = true'
        fallback = '\nfallback = "least_violation"'
    return f"""duration = 1.0
robot = {{ name = "{robot_xml.as_posix()}" }}
physics = {{ timestep = 0.001, integrator = "RK4" }}
control = {{ period = 0.001 }}
initial = {{ keyframe = "home", position = [0.0, 0.0, 1.0]{turn} }}
recording = {{ rate = "every_step" }}

[trajectory]
type = "lspb"
start = [0.0, 0.0, 1.0]
end = [0.05, 0.05, 1.05]
duration = 1.0
blend_time = 0.3

[controller]
{controller}

[controller.tension]
method = "qp"
t_min = 10.0
t_max = 2000.0
t_ref = 50.0{fallback}
"""


def cable_scaling(sizes: Sizes, folder: Path) -> list[dict[str, Any]]:
    """The step of the compiled loop against bare ``mj_step`` on the generated suspended robots
    of :data:`SCALING_ROBOTS` (:func:`ring_robot`, built by cablesim's robot builder): wall
    and CPU time per physics step as :func:`run_step` and :func:`cpu_ratios` measure them (a
    record every period), and the CPU time at 10 records per second (the loop without most of
    the log's work), each against the floor of its own model, measured beside it."""
    from cablesim.robots.build import build_file

    rows = []
    for m, motion in SCALING_ROBOTS:
        name = f"{'point' if motion == POINT else 'ring'}{m}"
        description = folder / f"{name}.toml"
        description.write_text(ring_robot(m, motion))
        built = build_file(description, folder / name)
        assert built.robot_file is not None
        path = folder / f"{name}_move.toml"
        path.write_text(ring_scenario(built.robot_file, motion))
        scenario = load_scenario(path)
        base = floor(scenario, sizes)["mj_step_nstep_us"]
        run = run_step(scenario, sizes, folder)
        base_cpu = _floor_cpu_us(scenario, sizes)
        cpu, _ = _run_cpu_us(scenario, sizes, folder)
        # the loop's own growth, with the log's writer mostly idle: 10 records per second
        sparse, _ = _run_cpu_us(replace(scenario, record_every=100), sizes, folder)
        rows.append(
            {
                "cables": m,
                "robot": _KINDS[motion],
                "floor_us": base,
                "run_us": run["us_per_physics_step"],
                "ratio": run["us_per_physics_step"] / base,
                "floor_cpu_us": base_cpu,
                "run_cpu_us": cpu,
                "cpu_ratio": cpu / base_cpu,
                "run_cpu_sparse_us": sparse,
                "cpu_ratio_sparse": sparse / base_cpu,
                "engine": run["engine"],
                "infeasible_steps": run["infeasible_steps_long_run"],
            }
        )
    return rows


#: the cable-count table: (heading, key, format)
_SCALING_COLUMNS = (
    ("cables", "cables", "{}"),
    ("robot", "robot", "{}"),
    ("floor `nstep` [µs/step]", "floor_us", "{:.1f}"),
    ("run, compiled [µs/step]", "run_us", "{:.1f}"),
    ("ratio", "ratio", "{:.1f}×"),
    ("floor CPU [µs/step]", "floor_cpu_us", "{:.1f}"),
    ("run CPU [µs/step]", "run_cpu_us", "{:.1f}"),
    ("CPU ratio", "cpu_ratio", "{:.1f}×"),
    ("run CPU, 10 records/s [µs/step]", "run_cpu_sparse_us", "{:.1f}"),
    ("CPU ratio", "cpu_ratio_sparse", "{:.1f}×"),
)


#: the README's cable-count table, CPU time only: (heading, key), formatted as
#: :data:`_SCALING_COLUMNS` formats the key
_SCALING_SUMMARY = (
    ("cables", "cables"),
    ("robot", "robot"),
    ("bare `mj_step` CPU [µs/step]", "floor_cpu_us"),
    ("compiled loop, 10 records/s, CPU [µs/step]", "run_cpu_sparse_us"),
    ("ratio", "cpu_ratio_sparse"),
    ("logging every period, CPU [µs/step]", "run_cpu_us"),
    ("ratio", "cpu_ratio"),
)


def _columns_table(
    columns: tuple[tuple[str, str, str], ...], rows: list[dict[str, Any]]
) -> list[str]:
    """A table of ``rows`` by ``columns`` ((heading, key, format) each), numbers right-aligned."""
    lines = ["| " + " | ".join(h for h, _, _ in columns) + " |"]
    lines.append("|" + "".join("---|" if k == "robot" else "---:|" for _, k, _ in columns))
    lines += ["| " + " | ".join(f.format(r[k]) for _, k, f in columns) + " |" for r in rows]
    return lines


def _scaling_summary_table(rows: list[dict[str, Any]]) -> list[str]:
    """The cable-count table as the README shows it (CPU time per physics step)."""
    formats = {key: form for _, key, form in _SCALING_COLUMNS}
    return _columns_table(tuple((h, k, formats[k]) for h, k in _SCALING_SUMMARY), rows)


def _scaling_table(rows: list[dict[str, Any]]) -> list[str]:
    return _columns_table(_SCALING_COLUMNS, rows)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer steps and repeats (~1 min)")
    parser.add_argument("--json", type=Path, metavar="PATH", help="write the numbers here")
    parser.add_argument("--markdown", type=Path, metavar="PATH", help="write Markdown tables")
    parser.add_argument(
        "--scenario", action="append", metavar="NAME", help="(default: the seed scenarios)"
    )
    parser.add_argument("--profile", action="store_true", help="time each stage of the loop")
    parser.add_argument(
        "--no-extras", action="store_true", help="skip the tension, recording and other tools"
    )
    parser.add_argument(
        "--live", action="store_true", help="only the cost of --live with no viewer (~1 min)"
    )
    parser.add_argument(
        "--first-run",
        action="store_true",
        help="also time the first run on an empty kernel cache, and after `cablesim warmup` "
        "(minutes per scenario: the kernels are compiled)",
    )
    parser.add_argument(
        "--rates",
        metavar="NAME",
        help="also time one scenario's compiled loop (wall and CPU) at 1000, 100, 10 records/s",
    )
    parser.add_argument(
        "--no-steps",
        action="store_true",
        help="skip the step-against-the-floor table (for the other measurements alone)",
    )
    parser.add_argument(
        "--quickstart",
        action="store_true",
        help="also each file's first run on an empty cache and after `cablesim warmup` of all "
        "of them (minutes: the kernels are compiled)",
    )
    parser.add_argument(
        "--warm-cache",
        type=Path,
        metavar="DIR",
        help="with --quickstart: warm this kernel cache folder instead of an empty one",
    )
    parser.add_argument(
        "--scaling",
        action="store_true",
        help="also the step cost against the cable count (generated suspended robots: a 3T "
        "point on 4 cables, 3R3T platforms on 6, 8, 12, 16)",
    )
    parser.add_argument(
        "--cpu",
        action="store_true",
        help="also the CPU time per step (MuJoCo only and as file) against the floor's CPU time",
    )
    parser.add_argument(
        "--writer",
        action="store_true",
        help="only the log writer's cost: wall and CPU ratios to the floor with every-step, "
        "every-10th and no recording, scene on (default: five seed scenarios)",
    )
    args = parser.parse_args(argv)
    sizes = QUICK if args.quick else FULL
    if args.writer:
        names = args.scenario or WRITER_SCENARIOS
        load = os.getloadavg()
        with tempfile.TemporaryDirectory() as tmp:
            rows = [writer_ratios(SCENARIOS / f"{n}.toml", sizes, Path(tmp)) for n in names]
        load_end = os.getloadavg()
        print(_load_text(load, load_end) + "; ratios to the floor of the same run")
        print("\n".join(_writer_table(rows)))
        if args.json is not None:
            args.json.write_text(json.dumps({"writer": rows}, indent=2) + "\n")
        if args.markdown is not None:
            args.markdown.write_text(writer_markdown(rows, load, load_end) + "\n")
        return 0
    if args.live:
        with tempfile.TemporaryDirectory() as tmp:
            rows = live_overhead(sizes, Path(tmp))
        _print_live(rows)
        if args.json is not None:
            args.json.write_text(json.dumps({"live": rows}, indent=2) + "\n")
        return 0
    from cablesim.plugins import load_plugin

    for _, plugin in PLUGIN_EXAMPLES:
        if plugin.is_file():
            load_plugin(plugin)
    report: dict[str, Any] = {
        "machine": {
            "processor": platform.processor() or platform.machine(),
            "python": sys.version.split()[0],
            "mujoco": mujoco.__version__,
            "numpy": np.__version__,
            "numba": importlib.metadata.version("numba"),
        },
        "quick": args.quick,
        "sizes": sizes.__dict__,
        "load": {"start": os.getloadavg()},
    }
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        benched = [] if args.no_steps else _benched(args.scenario)
        report["scenarios"] = [bench_scenario(s, sizes, folder) for s in benched]
        if args.profile:
            report["profile"] = [
                profile(SCENARIOS / f"{n}.toml", sizes, folder)
                for n in PROFILE_SCENARIOS
                if (SCENARIOS / f"{n}.toml").is_file()
            ]
        if args.cpu:
            report["cpu"] = [cpu_ratios(s, sizes, folder) for s in _benched(args.scenario)]
        if args.scaling:
            report["scaling"] = cable_scaling(sizes, folder)
        if args.quickstart:
            # the shipped scenario files (a plug-in example needs its --plugin)
            files = [f for f in _scenario_files(args.scenario) if f.parent == SCENARIOS]
            report["quickstart"] = quickstart(files, folder, args.warm_cache)
        if args.rates:
            report["rates"] = recording_rates(SCENARIOS / f"{args.rates}.toml", sizes, folder)
        if args.first_run:
            report["first_run"] = [first_run(f, folder) for f in _scenario_files(args.scenario)]
        if not args.no_extras:
            report["tension"] = tension(sizes)
            report["recording"] = recording(sizes, folder)
            report["extras"] = extras(args.quick, folder)
    report["load"]["end"] = os.getloadavg()
    _print_console(report)
    if args.json is not None:
        args.json.write_text(json.dumps(report, indent=2) + "\n")
    if args.markdown is not None:
        args.markdown.write_text(markdown(report) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
