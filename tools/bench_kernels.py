"""Microseconds per call of each compiled kernel, inside a numba loop, against its Python call.

Each kernel the compiled control loop calls (``cablesim.compiled``) runs ≥ 10⁴ times in a
numba-compiled loop (best of 3), on states of the seed scenarios (``scenarios/*.toml``, built by
:func:`cablesim.runner.prepare_run` and stepped by the runner's Python loop); next to it, measured
in the same run on the same inputs, the Python call it replaces (best of 3):

* controllers (``kernel(t, state, ref, params, out)`` against ``controller.compute``):
  open_loop on kntu_oscillation100, cable_space_pd on khosravi2011_setpoint and
  khosravi2011_pose_target, computed_torque on trevisani2006_line and trevisani2006_circle_slack,
  decentralized_pd on kntu_lspb_qp and kntu_lspb_pinv, at states spread over the run;
* the trajectory kernel against ``trajectory.evaluate``, once per trajectory type of the seed
  scenarios, at times spread over the scenario's duration;
* the cable-inertia step hook against ``hook.apply`` (kntu_lspb_qp);
* ``robot_kernels.read_state`` against ``robot.state`` per robot (``tension=False``, what the
  loop reads every period; pulley drives also with the tensions, which need the acceleration
  stage);
* ``tension.solve_distribution`` against ``TensionSolver.solve`` on the problems the scenarios'
  controllers solve period by period: QP 4×3 (khosravi2011_setpoint), QP 8×6 (kntu_lspb_qp), LP
  4×2 (trevisani2006_line), LP 8×6 (kntu_lspb_qp with method = "lp") and out of reach 8×6
  (kntu_lspb_qp with t_max = 15 N: the least-violation fallback every period).

The ratio is Python µs ÷ kernel µs. Before a kernel's time counts its outputs are compared with
the Python call's at every timed input (the largest deviation is in the table, relative to the
largest reference value, absolute below 1); the run stops where they differ beyond AGREE_RTOL.

    python tools/bench_kernels.py [--quick] [--json PATH]
"""

from __future__ import annotations

import argparse
import copy
import math
import platform
import sys
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import mujoco
import numba
import numpy as np
import orjson

from cablesim.compiled.buffers import STATUS_NAMES, kernel_output, kernel_reference, kernel_state
from cablesim.compiled.cable_inertia import compile_cable_inertia
from cablesim.compiled.cable_space_pd import compile_cable_space_pd
from cablesim.compiled.computed_torque import compile_computed_torque
from cablesim.compiled.decentralized_pd import compile_decentralized_pd
from cablesim.compiled.open_loop import compile_open_loop
from cablesim.compiled.robot_kernels import read_state, read_state_kernel, robot_params
from cablesim.compiled.tension import (
    RESULT_FAILED,
    RESULT_RAISE,
    fallback_code,
    method_code,
    solve_distribution,
    tension_work,
)
from cablesim.compiled.trajectories import compile_trajectory, trajectory_kernel
from cablesim.control.registry import build_controller
from cablesim.control.tension_solver import TensionSolver
from cablesim.exceptions import InfeasibleTensions
from cablesim.runner import prepare_run
from cablesim.scenario import Scenario, load_scenario

REPO = Path(__file__).resolve().parents[1]
SCENARIOS = REPO / "scenarios"

# The loosest agreement tests/test_compiled_*.py accept between a kernel and its Python call:
# DAQP's least-violation tensions, which stop up to 1e-2 N from the exact optimum on tensions of
# 1–1000 N (DAQP_LV_TENSION_TOL there), here relative to the largest reference value. The
# benchmark only refuses to time a kernel that does other work than its Python call; the
# table shows the deviations found (round-off, ~1e-15, almost everywhere).
AGREE_RTOL = 1e-2


@dataclass(frozen=True)
class Sizes:
    """How much each measurement runs."""

    kernel_calls: int
    """kernel calls per timed numba loop (≥ 10⁴)"""
    python_calls: int
    """Python calls per timed Python loop (per state; the tension cases: each problem once)"""
    repeats: int
    """timed loops per measurement; the best counts"""
    periods: int
    """control periods of each scenario run the states are taken from (at most its duration)"""
    samples: int
    """states per run at which the controllers, the hook and the robot state are timed"""


FULL = Sizes(kernel_calls=50_000, python_calls=400, repeats=3, periods=1500, samples=6)
QUICK = Sizes(kernel_calls=10_000, python_calls=100, repeats=3, periods=300, samples=3)

#: (kernel, scenario) of the controller rows
CONTROLLER_CASES: tuple[tuple[str, str], ...] = (
    ("open_loop", "kntu_oscillation100"),
    ("cable_space_pd", "khosravi2011_setpoint"),
    ("cable_space_pd", "khosravi2011_pose_target"),
    ("computed_torque", "trevisani2006_line"),
    ("computed_torque", "trevisani2006_circle_slack"),
    ("decentralized_pd", "kntu_lspb_qp"),
    ("decentralized_pd", "kntu_lspb_pinv"),
)
_BUILDERS: dict[str, Callable[[Any], Any]] = {
    "open_loop": compile_open_loop,
    "cable_space_pd": compile_cable_space_pd,
    "computed_torque": compile_computed_torque,
    "decentralized_pd": compile_decentralized_pd,
}
#: one scenario per robot for the robot state
STATE_SCENARIOS = (
    "khosravi2011_setpoint",
    "trevisani2006_line",
    "trevisani2006_circle_slack",
    "kntu_lspb_qp",
)
HOOK_SCENARIO = "kntu_lspb_qp"
#: (case, scenario, tension table changes) of the tension distribution rows
TENSION_CASES: tuple[tuple[str, str, dict[str, Any]], ...] = (
    ("QP 4×3", "khosravi2011_setpoint", {}),
    ("QP 8×6", "kntu_lspb_qp", {}),
    ("LP 4×2", "trevisani2006_line", {}),
    ("LP 8×6", "kntu_lspb_qp", {"method": "lp"}),
    ("out of reach 8×6", "kntu_lspb_qp", {"t_max": 15.0}),
)


# ---------------------------------------------------------------------------- numba loops
# Plain njit: a loop that takes a kernel as an argument cannot be cached; each kernel compiles
# its loop once per run (a second or so), before any timing.
@numba.njit
def _controller_loop(calls, kernel, t, st, ref, params, out):
    """``calls`` controller-kernel calls at (t, st, ref), as the compiled loop makes them."""
    rc = 0
    for _ in range(calls):
        rc |= kernel(t, st, ref, params, out)
    return rc


@numba.njit
def _trajectory_loop(calls, times, params, ref):
    """``calls`` trajectory-kernel calls, cycling over ``times`` [s]."""
    s = 0.0
    n = times.shape[0]
    for k in range(calls):
        trajectory_kernel(times[k % n], params, ref)
        s += ref.position[0]
    return s


@numba.njit
def _hook_loop(calls, kernel, params):
    """``calls`` step-hook kernel calls."""
    for _ in range(calls):
        kernel(params)


@numba.njit
def _state_loop(calls, rp, st, with_tension, t, drive):
    """``calls`` robot-state reads (``drive``: the drive's kind code, a compile-time
    constant)."""
    numba.literally(drive)
    s = 0.0
    for _ in range(calls):
        read_state(rp, st, with_tension, t, drive)
        s += st.cable_length[0]
    return s


@numba.njit
def _tension_loop(calls, method, fallback, W, w, lo, hi, t_ref, rho, cost, t_out, info):
    """``calls`` tension distributions, cycling over the problems (W[i], w[i], ...)."""
    codes = 0
    n = W.shape[0]
    work = tension_work(W.shape[1], W.shape[2])
    for k in range(calls):
        i = k % n
        codes += solve_distribution(
            method, fallback, W[i], w[i], lo[i], hi[i], t_ref[i], rho[i], cost[i], t_out, info,
            work,
        )  # fmt: skip
    return codes


# ---------------------------------------------------------------------------------- helpers
def _best_us(run: Callable[[], Any], calls: int, repeats: int) -> float:
    """µs per call: the fastest of ``repeats`` runs of ``run`` (which makes ``calls`` calls)."""
    best = math.inf
    for _ in range(repeats):
        start = time.perf_counter_ns()
        run()
        best = min(best, time.perf_counter_ns() - start)
    return best / calls * 1e-3


def _loop_us(loop: Callable[..., Any], calls: int, repeats: int, *args: Any) -> float:
    """µs per kernel call of the numba loop ``loop(calls, *args)``, compiled first."""
    loop(1, *args)
    return _best_us(lambda: loop(calls, *args), calls, repeats)


def _python_us(call: Callable[..., Any], calls: int, repeats: int, *args: Any) -> float:
    """µs per call of ``call(*args)`` in a Python loop of ``calls`` calls."""

    def run() -> None:
        for _ in range(calls):
            call(*args)

    return _best_us(run, calls, repeats)


def _deviation(got: Any, expected: Any) -> float:
    """max |got − expected| over max(1, max |expected|), NaN where both are NaN ignored; inf
    where only one of them is NaN."""
    a = np.asarray(got, dtype=float).ravel()
    b = np.asarray(expected, dtype=float).ravel()
    both = np.isnan(a) & np.isnan(b)
    if np.any(np.isnan(a) != np.isnan(b)):
        return math.inf
    a, b = a[~both], b[~both]
    if a.size == 0:
        return 0.0
    return float(np.max(np.abs(a - b))) / max(1.0, float(np.max(np.abs(b))))


def _check(label: str, deviation: float) -> float:
    if not deviation <= AGREE_RTOL:
        raise SystemExit(f"{label}: the kernel differs from the Python call by {deviation:.3g}")
    return deviation


def _prepared(
    name: str, tension: dict[str, Any] | None = None
) -> tuple[Scenario, Any, Any, Any, Any]:
    """(scenario, robot, state, trajectory, controller) as the runner builds them; ``tension``
    changes the controller's tension table (the controller rebuilt from its config)."""
    scenario = load_scenario(SCENARIOS / f"{name}.toml")
    robot, state, trajectory, controller = prepare_run(scenario)
    if tension:
        config = copy.deepcopy(dict(scenario.controller_config))
        config["tension"] = {**dict(config.get("tension") or {}), **tension}
        controller = build_controller(scenario.controller.type, config, robot)
        if hasattr(controller, "period"):
            controller.period = scenario.period  # as the runner's _make_controller
    return scenario, robot, state, trajectory, controller


def _run(
    scenario: Scenario, robot: Any, state: Any, trajectory: Any, controller: Any, sizes: Sizes
) -> Iterator[tuple[int, float, Any, Any, Any, bool]]:
    """The runner's Python loop (reference → controller → step → state): yields (k, t, state,
    reference, Python output, sampled) each period before the step; ``sizes.samples`` periods
    spread over the run are marked sampled."""
    periods = min(sizes.periods, scenario.n_periods)
    picks = {int((i + 0.5) * periods / sizes.samples) for i in range(sizes.samples)}
    controller.reset(state)
    for k in range(periods):
        t = k * scenario.period
        ref = trajectory.evaluate(t)
        out = controller.compute(t, state, ref)
        yield k, t, state, ref, out, k in picks
        robot.step(np.asarray(out.command, dtype=float), scenario.steps_per_period)
        state = robot.state(tension=False)


def _row(
    kernel: str,
    case: str,
    python_call: str,
    kernel_us: list[float],
    python_us: list[float],
    deviation: float,
    calls: int,
    **extra: Any,
) -> dict[str, Any]:
    k = float(np.mean(kernel_us))
    p = float(np.mean(python_us))
    return {
        "kernel": kernel,
        "case": case,
        "python_call": python_call,
        "kernel_us": k,
        "python_us": p,
        "ratio": p / k,
        "max_rel_deviation": deviation,
        "kernel_calls_per_loop": calls,
        "kernel_us_per_sample": kernel_us,
        "python_us_per_sample": python_us,
        **extra,
    }


# ------------------------------------------------------------------------------ controllers
def controller_row(kind: str, name: str, sizes: Sizes) -> dict[str, Any]:
    """The controller kernel against ``controller.compute`` at ``sizes.samples`` states of the
    scenario's run (the kernel is called every period, so its memory follows the Python
    controller's)."""
    scenario, robot, state, trajectory, controller = _prepared(name)
    controller.reset(state)
    compiled = _BUILDERS[kind](controller)
    if compiled is None:
        raise SystemExit(f"{name}: the {kind} kernel does not cover this configuration")
    out = kernel_output(robot.n_cables)
    kernel_us: list[float] = []
    python_us: list[float] = []
    worst = 0.0
    mismatched = 0
    statuses: set[str] = set()
    for k, t, visited, ref, expected, sampled in _run(
        scenario, robot, state, trajectory, controller, sizes
    ):
        ks, kr = kernel_state(visited), kernel_reference(ref)
        rc = compiled.kernel(t, ks, kr, compiled.params, out)
        if rc != 0:
            raise SystemExit(f"{name} period {k}: {compiled.errors.get(rc, rc)}")
        if not sampled:
            continue
        dev = max(
            _deviation(out.command, expected.command),
            _deviation(out.tension_command, expected.tension_command),
        )
        worst = max(worst, _check(f"{kind} {name} period {k}", dev))
        mismatched += STATUS_NAMES[int(out.status[0])] != expected.solver_status
        statuses.add(str(expected.solver_status))
        kernel_us.append(
            _loop_us(
                _controller_loop,
                sizes.kernel_calls,
                sizes.repeats,
                compiled.kernel,
                t,
                ks,
                kr,
                compiled.params,
                out,
            )
        )
        python_us.append(
            _python_us(controller.compute, sizes.python_calls, sizes.repeats, t, visited, ref)
        )
    return _row(
        kind,
        name,
        "controller.compute",
        kernel_us,
        python_us,
        worst,
        sizes.kernel_calls,
        statuses=sorted(statuses),
        status_mismatches=mismatched,
    )


# ----------------------------------------------------------------------------- trajectories
def _evaluate_all(trajectory: Any, times: list[float]) -> None:
    evaluate = trajectory.evaluate
    for t in times:
        evaluate(t)


def trajectory_rows(sizes: Sizes) -> list[dict[str, Any]]:
    """The trajectory kernel against ``trajectory.evaluate``, for the first seed scenario of
    each trajectory type and dimension, at ``sizes.python_calls`` times over its duration."""
    rows = []
    seen: set[tuple[str, int]] = set()
    for path in sorted(SCENARIOS.glob("*.toml")):
        scenario = load_scenario(path)
        _, _, trajectory, _ = prepare_run(scenario)
        key = (type(trajectory).__name__, int(trajectory.dim))
        if key in seen:
            continue
        seen.add(key)
        compiled = compile_trajectory(trajectory)
        if compiled is None:
            continue
        times = np.linspace(0.0, scenario.duration, sizes.python_calls)
        ref = kernel_reference(trajectory.evaluate(0.0))
        worst = 0.0
        for t in times:
            compiled.kernel(float(t), compiled.params, ref)
            point = trajectory.evaluate(float(t))
            for field in ("position", "velocity", "acceleration", "orientation"):
                dev = _deviation(getattr(ref, field), getattr(point, field))
                worst = max(worst, _check(f"trajectory {path.stem} t = {t:g} {field}", dev))
        n = max(sizes.kernel_calls, times.size) // times.size * times.size  # each t as often
        kernel_us = _loop_us(_trajectory_loop, n, sizes.repeats, times, compiled.params, ref)
        python_us = (
            _python_us(_evaluate_all, 1, sizes.repeats, trajectory, times.tolist()) / times.size
        )
        rows.append(
            _row(
                "trajectory",
                f"{path.stem} ({key[0]}, {key[1]}-D)",
                "trajectory.evaluate",
                [kernel_us],
                [python_us],
                worst,
                n,
            )
        )
    return rows


# ------------------------------------------------------------------------------------ hook
def hook_row(sizes: Sizes) -> dict[str, Any]:
    """The cable-inertia kernel against ``hook.apply`` at sampled states of the run."""
    scenario, robot, state, trajectory, controller = _prepared(HOOK_SCENARIO)
    hook = robot.hooks[0]
    model, data = robot.model, robot.data
    compiled = compile_cable_inertia(hook, model, data)
    if compiled is None:
        raise SystemExit(f"{HOOK_SCENARIO}: the cable-inertia hook has no kernel here")
    kernel_us: list[float] = []
    python_us: list[float] = []
    worst = 0.0
    for k, *_, sampled in _run(scenario, robot, state, trajectory, controller, sizes):
        if not sampled:
            continue
        # both write the same arrays (the hook's, model.body_mass, data.xfrc_applied)
        compiled.kernel(compiled.params)
        got = np.r_[hook.force.ravel(), data.xfrc_applied.ravel(), model.body_mass]
        hook.apply(model, data)
        expected = np.r_[hook.force.ravel(), data.xfrc_applied.ravel(), model.body_mass]
        worst = max(worst, _check(f"hook {HOOK_SCENARIO} period {k}", _deviation(got, expected)))
        kernel_us.append(
            _loop_us(
                _hook_loop, sizes.kernel_calls, sizes.repeats, compiled.kernel, compiled.params
            )
        )
        python_us.append(_python_us(hook.apply, sizes.python_calls, sizes.repeats, model, data))
    return _row(
        "cable_inertia",
        HOOK_SCENARIO,
        "hook.apply",
        kernel_us,
        python_us,
        worst,
        sizes.kernel_calls,
    )


# ------------------------------------------------------------------------------ robot state
def _state_after_step(robot: Any, with_tension: bool) -> Any:
    """``robot.state(tension=with_tension)`` as the loop calls it after a step: the acceleration
    stage not yet done (the robot would otherwise reuse the one of the previous call)."""
    robot._acc_fresh = False
    return robot.state(tension=with_tension)


def state_rows(name: str, sizes: Sizes) -> list[dict[str, Any]]:
    """``read_state`` against ``robot.state`` at sampled states of the run: without the
    tensions (every period of the loop), and with them where the drive needs the acceleration
    stage for them (rigid and slack pulleys)."""
    scenario, robot, state, trajectory, controller = _prepared(name)
    rp = robot_params(robot)
    modes = [False] + ([True] if robot.drive.tension_needs_acceleration else [])
    timings: dict[bool, tuple[list[float], list[float]]] = {m: ([], []) for m in modes}
    worst = dict.fromkeys(modes, 0.0)
    for k, *_, sampled in _run(scenario, robot, state, trajectory, controller, sizes):
        if not sampled:
            continue
        t = float(robot.data.time)
        for with_tension in modes:
            expected = kernel_state(robot.state(tension=with_tension))
            st = kernel_state(robot.state(tension=with_tension))
            for a in st:
                a[...] = np.nan
            read_state_kernel(rp, st, with_tension, t, int(rp.drive))
            dev = max(_deviation(a, b) for a, b in zip(st, expected, strict=True))
            label = f"read_state {name} period {k} tension={with_tension}"
            worst[with_tension] = max(worst[with_tension], _check(label, dev))
            timings[with_tension][0].append(
                _loop_us(
                    _state_loop,
                    sizes.kernel_calls,
                    sizes.repeats,
                    rp,
                    st,
                    with_tension,
                    t,
                    int(rp.drive),
                )
            )
            timings[with_tension][1].append(
                _python_us(
                    _state_after_step, sizes.python_calls, sizes.repeats, robot, with_tension
                )
            )
    return [
        _row(
            "read_state",
            f"{robot.name} ({scenario.name}){', with tension' if with_tension else ''}",
            f"robot.state(tension={with_tension})",
            timings[with_tension][0],
            timings[with_tension][1],
            worst[with_tension],
            sizes.kernel_calls,
        )
        for with_tension in modes
    ]


# -------------------------------------------------------------------------- tension solves
def _record_solves(name: str, tension: dict[str, Any], sizes: Sizes) -> list[tuple[Any, ...]]:
    """Every ``TensionSolver.solve`` of the scenario's run: (solver, W, w, t_min, t_max,
    fallback as passed, bounds after the call, Python tensions or None where it raised)."""
    calls: list[tuple[Any, ...]] = []
    original = TensionSolver.solve

    def recording(self, W, w, t_min=None, t_max=None, fallback=None):  # type: ignore[no-untyped-def]
        W, w = np.array(W, dtype=float), np.array(w, dtype=float)
        try:
            sol = original(self, W, w, t_min, t_max, fallback)
        except InfeasibleTensions:
            calls.append((self, W, w, t_min, t_max, fallback, self.t_min, self.t_max, None))
            raise
        calls.append(
            (self, W, w, t_min, t_max, fallback, self.t_min, self.t_max, sol.tensions.copy())
        )
        return sol

    scenario, robot, state, trajectory, controller = _prepared(name, tension)
    TensionSolver.solve = recording  # type: ignore[method-assign]
    try:
        for _ in _run(scenario, robot, state, trajectory, controller, sizes):
            pass
    finally:
        TensionSolver.solve = original  # type: ignore[method-assign]
    return calls


def tension_row(case: str, name: str, tension: dict[str, Any], sizes: Sizes) -> dict[str, Any]:
    """``solve_distribution`` against ``TensionSolver.solve`` on every problem of the run (the
    kernel cycling over them, the Python solver replaying each once per timed pass)."""
    calls = _record_solves(name, tension, sizes)
    if not calls:
        raise SystemExit(f"{case}: {name} made no tension solve")
    solver = calls[0][0]
    if any(c[0] is not solver for c in calls):
        raise SystemExit(f"{case}: {name} solves with more than one TensionSolver")
    m = calls[0][1].shape[1]
    policies = {solver.fallback if c[5] is None else c[5] for c in calls}
    if len(policies) != 1:
        raise SystemExit(f"{case}: several fallback policies in one run")
    method, fallback = method_code(solver.method), fallback_code(policies.pop())

    def stack(values: list[Any]) -> np.ndarray:
        return np.ascontiguousarray(np.array([np.broadcast_to(v, (m,)) for v in values], float))

    W = np.ascontiguousarray(np.array([c[1] for c in calls]))
    w = np.ascontiguousarray(np.array([c[2] for c in calls]))
    lo, hi = stack([c[6] for c in calls]), stack([c[7] for c in calls])
    p = len(calls)
    t_ref = stack([solver.t_ref] * p)
    rho, cost = stack([solver._rho] * p), stack([solver._cost] * p)
    t_out, info = np.zeros(m), np.zeros(2)
    worst = 0.0
    codes: dict[int, int] = {}
    work = tension_work(W.shape[1], W.shape[2])
    for i, c in enumerate(calls):
        code = solve_distribution(
            method, fallback, W[i], w[i], lo[i], hi[i], t_ref[i], rho[i], cost[i], t_out, info,
            work,
        )  # fmt: skip
        codes[int(code)] = codes.get(int(code), 0) + 1
        if code == RESULT_FAILED or (code == RESULT_RAISE) != (c[8] is None):
            raise SystemExit(f"{case} problem {i}: result {code} against Python's outcome")
        if c[8] is not None:
            worst = max(worst, _check(f"{case} problem {i}", _deviation(t_out, c[8])))
    n = max(sizes.kernel_calls, p) // p * p  # each problem as often
    args = (method, fallback, W, w, lo, hi, t_ref, rho, cost, t_out, info)
    kernel_us = _loop_us(_tension_loop, n, sizes.repeats, *args)

    def replay() -> None:
        for c in calls:
            try:
                solver.solve(c[1], c[2], c[3], c[4], c[5])
            except InfeasibleTensions:
                pass

    python_us = _best_us(replay, p, sizes.repeats)
    return _row(
        "solve_distribution",
        f"{case} ({name}{', ' + str(tension) if tension else ''})",
        "TensionSolver.solve",
        [kernel_us],
        [python_us],
        worst,
        n,
        problems=p,
        result_codes={str(k): v for k, v in sorted(codes.items())},
    )


# ---------------------------------------------------------------------------------- report
def _print(rows: list[dict[str, Any]]) -> None:
    print(
        f"{'kernel':18s} {'case':58s} {'kernel µs':>10s} {'Python µs':>10s} "
        f"{'Python÷kernel':>14s} {'max rel Δ':>10s}   Python call"
    )
    for r in rows:
        print(
            f"{r['kernel']:18s} {r['case']:58s} {r['kernel_us']:10.3f} {r['python_us']:10.2f} "
            f"{r['ratio']:13.0f}× {r['max_rel_deviation']:10.1e}   {r['python_call']}"
        )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer calls, states and periods")
    parser.add_argument("--json", type=Path, metavar="PATH", help="write the numbers here")
    args = parser.parse_args(argv)
    sizes = QUICK if args.quick else FULL
    rows: list[dict[str, Any]] = []
    for kind, name in CONTROLLER_CASES:
        rows.append(controller_row(kind, name, sizes))
    rows += trajectory_rows(sizes)
    rows.append(hook_row(sizes))
    for name in STATE_SCENARIOS:
        rows += state_rows(name, sizes)
    for case, name, tension in TENSION_CASES:
        rows.append(tension_row(case, name, tension, sizes))
    _print(rows)
    if args.json is not None:
        report = {
            "machine": {
                "processor": platform.processor() or platform.machine(),
                "python": sys.version.split()[0],
                "mujoco": mujoco.__version__,
                "numba": numba.__version__,
                "numpy": np.__version__,
            },
            "quick": args.quick,
            "sizes": sizes.__dict__,
            "agree_rtol": AGREE_RTOL,
            "rows": rows,
        }
        args.json.write_bytes(orjson.dumps(report, option=orjson.OPT_INDENT_2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
