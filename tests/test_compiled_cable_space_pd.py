"""The compiled cable-space PD (paper 000, eq. 18) against :meth:`CableSpacePD.compute`.

The torque law (``cable_space_pd_torques``, checked against eq. 18 written out in
``test_cable_space_pd.py``), the planar kinematics (``planar_cable_kinematics``, checked against
MuJoCo's tendon Jacobian and finite differences in ``test_planar_elastic.py``), the minimum-norm
tensions (``minimum_norm``, checked against least squares in ``test_compiled_tension.py``) and the
target memory (``TargetMemory``) are one implementation each, for both loops. What the kernel
does on its own is compared here: its compiled tension distribution and the status it reports,
against DAQP's reusable solver in the Python controller; the memory it ends with is checked
against the paper's equations.

Reference: the Python controller. Each test runs the MuJoCo closed loop the way
``cablesim.runner.run_scenario`` runs it (state → reference → Python controller → step) and calls
the kernel at every visited state with the same time and reference, its memory carried from call
to call in its own params: command, tension command, status and feasibility must agree at every
period.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numba
import numpy as np
import pytest

from cablesim.analytic.khosravi2011 import cable_jacobian, cable_lengths
from cablesim.compiled.buffers import STATUS_NAMES, kernel_output, kernel_reference, kernel_state
from cablesim.compiled.cable_space_pd import (
    ERROR_INFEASIBLE,
    compile_cable_space_pd,
    reset_cable_space_pd,
)
from cablesim.control.cable_space_pd import CableSpacePD
from cablesim.control.tension_options import TensionOptions
from cablesim.control.tension_solution import BOUND_TOL, RESIDUAL_TOL
from cablesim.exceptions import InfeasibleTensions
from cablesim.runner import prepare_run
from cablesim.scenario import load_scenario
from cablesim.trajectories import QuinticLine

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"
SETPOINT = SCENARIOS / "khosravi2011_setpoint.toml"
POSE_TARGET = SCENARIOS / "khosravi2011_pose_target.toml"

# Control periods compared per run: 2 s at the scenarios' 1 ms period, the first part of the
# winch transient (L2 moves by metres, the platform swings).
PERIODS = 2000

# --- tolerances -------------------------------------------------------------------------------
# Tensions: the kernel's distribution and DAQP solve the same active-set KKT system of a 4-cable,
# 3-DOF problem, DAQP through its rank-one LDLᵀ updates along its iterations, the kernel through
# fresh Cholesky/Householder solves (the pseudo-inverse: SVD in Python, normal equations in the
# kernel). They agree to a few 1e-12 relative (measured ≤ 4e-12 on bounds-active QPs and LP
# vertices); 1e-11 of the 1000 N upper bound leaves a factor 2.5.
TENSION_TOL = 1e-8  # [N]
# Out of reach, fallback "least_violation": Python's tensions come from DAQP's proximal-point
# iterations on the singular least-violation QP (Hessian WᵀW), which stop at its tolerances: the
# free cables' gradient Wᵀ(W t − w) is left at up to ~1e-6 (measured 9e-7) where the kernel's
# exact active set leaves ~1e-13. On the free cables' columns (smallest singular value² ~ 2e-3)
# that moves the tensions by ~5e-4 N (measured). Such periods compare to 2e-3 N, and the kernel's
# tensions are checked against the optimality conditions instead.
FALLBACK_TENSION_TOL = 2e-3  # [N]
# Optimality of the kernel's least-violation tensions: the gradient Wᵀ(W t − w) on free cables is
# zero, and of the sign that pushes into the bound on the others, to the round-off of the
# products, |W|² |t| · eps ≈ 2.5 × 1e3 N × 2.2e-16 ≈ 6e-13 N (measured ≤ 5e-14).
KKT_TOL = 1e-10  # [N]
# Cables within this of a bound count as at the bound in the optimality check: the kernel puts
# them exactly there; BOUND_TOL is the distribution's own bound tolerance.
AT_BOUND = BOUND_TOL  # [N]
# Round-off of the PD sums: their terms reach Kp |q_d − q| ≈ 3000 N·m/rad × 40 rad ≈ 1.2e5 N·m
# early in the set-point step, and q_d = (L2_d − L0)/r carries the ulps of L ≈ 5 m (1e-15 m)
# times Kp/r = 3e4: a few ulps of 1e5 N·m each, ~1e-11 N·m; 1e-9 N·m is ~50 such ulps.
ROUND_OFF_TOL = 1e-9  # [N·m]
# The held L2_d = L1(x_d) − t_d/K put back into the spring law τ = K (L1 − L2) (eq. 8): the
# difference L1 − L2_d carries a few ulps of L1 ≈ 5 m (1e-15 m each), times K = 100 N/m:
# ~1e-13 N; 1e-10 N leaves a factor 1000.
SPRING_TOL = 1e-10  # [N]
# MuJoCo's tendon Jacobian against the model's J(x): both exact, only rounding differs
# (``test_planar_elastic.py``'s JACOBIAN_TOL).
JACOBIAN_TOL = 1e-12


def _tension_gain(controller: CableSpacePD) -> float:
    """|∂u/∂t| [N·m/N]: tensions enter u as −r t (Q + r Q_G); for a trajectory target also
    through L2_d = L1(x_d) − t_d/K, i.e. q_d moves by t_d/(K r) and u by Kp/(K r) per newton
    (300 N·m/N with the paper's values)."""
    p = controller.params
    r = p.winch_radius
    gain = r
    if not controller._fixed_target:  # a trajectory target
        gain += float(np.max(np.abs(controller.kp).sum(axis=1))) / (p.stiffness * r)
    return gain


def _structure_matrix(controller: CableSpacePD, state) -> np.ndarray:
    """W = −Jᵀ, shape (3, m), where the Python controller distributes this period."""
    if controller.internal_force == "current":
        jac = np.asarray(state.jacobian)
        if jac.shape != (controller.n_cables, 3):
            jac = cable_jacobian(state.task_position, controller.params)
        return -jac.T
    return -cable_jacobian(controller.target_pose(), controller.params).T


def _least_violation_optimal(controller: CableSpacePD, W: np.ndarray, t: np.ndarray) -> None:
    """``t`` minimises ‖W t − w‖ over [t_min, t_max] (the optimality conditions)."""
    o = controller.tension_options
    g = W.T @ (W @ t - controller._wrench)
    free = (t > o.t_min + AT_BOUND) & (t < o.t_max - AT_BOUND)
    assert np.all(np.abs(g[free]) <= KKT_TOL), g
    assert np.all(g[t <= o.t_min + AT_BOUND] >= -KKT_TOL), g
    assert np.all(g[t >= o.t_max - AT_BOUND] <= KKT_TOL), g


def _compare(controller: CableSpacePD, state, expected, out, where: str) -> tuple[float, float]:
    """Kernel output ``out`` against the Python ``expected`` at ``state``; (|Δu|, |Δt|)."""
    assert STATUS_NAMES[int(out.status[0])] == expected.solver_status, where
    assert bool(out.feasible[0]) == expected.feasible, where
    tension_tol = TENSION_TOL
    if expected.solver_status == "fallback:least_violation" and not expected.feasible:
        tension_tol = FALLBACK_TENSION_TOL
        W = _structure_matrix(controller, state)
        _least_violation_optimal(controller, W, out.tension_command)
        w = controller._wrench
        # the exact minimiser misses the wrench by no more than DAQP's answer
        assert (
            np.linalg.norm(W @ out.tension_command - w)
            <= np.linalg.norm(W @ expected.tension_command - w) + KKT_TOL
        )
    command_tol = ROUND_OFF_TOL + _tension_gain(controller) * tension_tol
    du = float(np.max(np.abs(out.command - expected.command)))
    dt = float(np.max(np.abs(out.tension_command - expected.tension_command)))
    assert du <= command_tol, f"{where}: |Δu| {du:.3g} > {command_tol:.3g} N·m"
    assert dt <= tension_tol, f"{where}: |Δt| {dt:.3g} > {tension_tol:.3g} N"
    return du, dt


def _loop(path: Path, config: dict[str, Any] | None = None, trajectory: Any = None):
    """(robot, state, trajectory, controller, scenario) of a scenario, the controller rebuilt
    from ``config`` (the scenario's ``[controller]`` table updated) where given."""
    scenario = load_scenario(path)
    robot, state, traj, controller = prepare_run(scenario)
    if config is not None:
        config = dict(config)
        values = dict(scenario.controller_config)
        tension = dict(values.pop("tension", {}) or {})
        tension.update(config.pop("tension", {}))
        values.update(config)
        values["tension"] = TensionOptions.from_dict(tension)
        controller = CableSpacePD.from_config(values, robot)
    return robot, state, trajectory or traj, controller, scenario


def _run(path: Path, config: dict[str, Any] | None = None, trajectory: Any = None) -> dict:
    """Step the Python loop PERIODS periods; the kernel's outputs at every state. Returns the
    largest deviations and the statuses seen."""
    robot, state, traj, controller, scenario = _loop(path, config, trajectory)
    compiled = compile_cable_space_pd(controller)
    assert compiled is not None
    m = controller.n_cables
    controller.reset(state)
    reset_cable_space_pd(compiled.params)
    out = kernel_output(m)
    worst = {"command": 0.0, "tension": 0.0, "statuses": set()}
    for k in range(PERIODS):
        t = k * scenario.period
        ref = traj.evaluate(t)
        expected = controller.compute(t, state, ref)
        rc = compiled.kernel(t, kernel_state(state), kernel_reference(ref), compiled.params, out)
        assert rc == 0, f"period {k}: {compiled.errors.get(rc)}"
        du, dt = _compare(controller, state, expected, out, f"period {k}")
        worst["command"] = max(worst["command"], du)
        worst["tension"] = max(worst["tension"], dt)
        worst["statuses"].add(expected.solver_status)
        robot.step(expected.command, scenario.steps_per_period)
        state = robot.state()
    _check_memory(controller, compiled.params.target)
    return worst


def _check_memory(controller: CableSpacePD, memory) -> None:
    """The kernel's target memory against the paper's equations: a cable-space target is the
    one given; a pose target's L2_d stretches the cables at x_d to the held tensions (eq. 8),
    and those meet the distribution's wrench there (W t_d = w, eqs. 19–20)."""
    p = controller.params
    if controller._fixed_target:
        np.testing.assert_array_equal(memory.rest_length, controller.target_rest_length)
        return
    pose = memory.pose
    # the paper's linear spring K (L1 − L2) (the pseudo-inverse's tensions may be negative)
    stretch = cable_lengths(pose, p) - memory.rest_length
    np.testing.assert_allclose(p.stiffness * stretch, memory.tensions, rtol=0, atol=SPRING_TOL)
    W = -cable_jacobian(pose, p).T
    assert np.linalg.norm(W @ memory.tensions - controller._wrench) <= RESIDUAL_TOL


def test_setpoint_scenario() -> None:
    """Cable-space target, internal force at the measured pose, QP (the scenario as written)."""
    worst = _run(SETPOINT)
    assert worst["statuses"] == {"optimal"}


def test_pose_target_scenario() -> None:
    """Trajectory target, internal force at the target pose, QP (the scenario as written)."""
    worst = _run(POSE_TARGET)
    assert worst["statuses"] == {"optimal"}


@pytest.mark.parametrize(
    "config",
    [
        {"internal_force": "target"},  # the equilibrium of L2_d, solved once in the builder
        {"gravity_compensation": False},
        {"tension": {"method": "pinv"}},
        {"tension": {"method": "lp"}},
        {"internal_force": "target", "gravity_compensation": False, "tension": {"method": "lp"}},
    ],
)
def test_setpoint_variants(config: dict[str, Any]) -> None:
    _run(SETPOINT, config)


@pytest.mark.parametrize(
    "config",
    [
        {"internal_force": "current"},
        {"gravity_compensation": False},
        {"tension": {"method": "pinv"}},
        {"internal_force": "current", "tension": {"method": "lp"}},
    ],
)
def test_pose_target_variants(config: dict[str, Any]) -> None:
    _run(POSE_TARGET, config)


def test_moving_pose_target() -> None:
    """A pose target that changes every period for 1.5 s, then holds: the kernel re-distributes
    at each new target pose and feeds the held distribution forward (internal force at the
    target)."""
    scenario = load_scenario(POSE_TARGET)
    _, state, _, _ = prepare_run(scenario)
    line = QuinticLine(state.task_position[:2], [0.6, -2.0], 1.5, 0.0, 0.0, 0.0)
    _run(POSE_TARGET, {"internal_force": "target"}, trajectory=line)


@pytest.mark.parametrize("fallback", ["least_violation", "clip", "raise"])
def test_out_of_reach_fallbacks(fallback: str) -> None:
    """Bounds the weight cannot be held within (t_max = 60 N for a 490 N platform): every
    period falls back, or raises, as the Python controller does."""
    robot, state, traj, controller, scenario = _loop(
        SETPOINT, {"tension": {"t_max": 60.0, "fallback": fallback}}
    )
    compiled = compile_cable_space_pd(controller)
    assert compiled is not None
    out = kernel_output(controller.n_cables)
    for k in range(50):
        t = k * scenario.period
        ref = traj.evaluate(t)
        rc = compiled.kernel(t, kernel_state(state), kernel_reference(ref), compiled.params, out)
        if fallback == "raise":
            with pytest.raises(InfeasibleTensions):
                controller.compute(t, state, ref)
            assert rc == ERROR_INFEASIBLE
            assert compiled.errors[rc].startswith("InfeasibleTensions")
            command = np.zeros(controller.n_cables)
        else:
            expected = controller.compute(t, state, ref)
            assert rc == 0
            _compare(controller, state, expected, out, f"period {k}")
            assert expected.solver_status == f"fallback:{fallback}"
            assert not expected.feasible
            command = expected.command
        robot.step(command, scenario.steps_per_period)
        state = robot.state()


def test_state_without_jacobian() -> None:
    """A state without the cable Jacobian: the kernel distributes with the model's
    J(task_position), which is MuJoCo's tendon Jacobian of the same state."""
    _, state, traj, controller, _ = _loop(SETPOINT)
    compiled = compile_cable_space_pd(controller)
    assert compiled is not None
    mujoco_jacobian = np.array(state.jacobian)
    state.jacobian = np.zeros((0, 0))
    ref = traj.evaluate(0.0)
    out = kernel_output(controller.n_cables)
    assert (
        compiled.kernel(0.0, kernel_state(state), kernel_reference(ref), compiled.params, out) == 0
    )
    np.testing.assert_allclose(compiled.params.W, -mujoco_jacobian.T, rtol=0, atol=JACOBIAN_TOL)
    assert STATUS_NAMES[int(out.status[0])] == "optimal"


def test_other_backend_not_covered() -> None:
    _, _, _, controller, _ = _loop(SETPOINT, {"tension": {"solver": "clarabel"}})
    assert compile_cable_space_pd(controller) is None
    _, _, _, controller, _ = _loop(SETPOINT, {"tension": {"solver": "clarabel", "method": "pinv"}})
    assert compile_cable_space_pd(controller) is not None  # pinv ignores the solver


@numba.njit
def _calls(kernel, calls, ks, kr, params, out):
    """``calls`` kernel calls from compiled code, as the step loop makes them."""
    rc = 0
    for k in range(calls):
        rc += kernel(k * 1e-3, ks, kr, params, out)
    return rc


@pytest.mark.parametrize("path", [SETPOINT, POSE_TARGET])
def test_kernel_in_a_compiled_loop(path: Path) -> None:
    """The kernel called from compiled code, as the step loop calls it, returns 0 at every call
    (its cost per call is in ``tools/bench_kernels.py``)."""
    _, state, traj, controller, _ = _loop(path)
    compiled = compile_cable_space_pd(controller)
    ref = traj.evaluate(0.0)
    ks, kr, out = kernel_state(state), kernel_reference(ref), kernel_output(controller.n_cables)
    assert _calls(compiled.kernel, 10, ks, kr, compiled.params, out) == 0
    assert _calls(compiled.kernel, 5000, ks, kr, compiled.params, out) == 0
