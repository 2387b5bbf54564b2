"""Computed-torque control of the CDDR with passive SCARA (paper 001, eqs. 26–28 and §6).

The controller's model terms come from the analytic model; the references here are independent of
it: MuJoCo's own dynamics (the commanded tension is what MuJoCo's cables carry only if MuJoCo's
acceleration is the commanded one), scipy's HiGHS on the LP of eqs. 27–28 written in the torques,
the closed-form error response of ë + K_d ė + K_p e = 0, and the closed-form speed of the quintic
circle.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from functools import cache
from typing import Any

import numpy as np
import pytest
from scipy.optimize import linprog

from cablesim.analytic.trevisani2006 import (
    TrevisaniModel,
    TrevisaniParams,
    cable_jacobian,
    cable_lengths,
    cable_tensions,
    m_eqx,
    n_x,
    structure_matrix,
    task_acceleration,
)
from cablesim.bridges.cddr_scara import analytic_plant, params_from_robot, scara_branch
from cablesim.control.computed_torque import PAPER_GAINS, ComputedTorque
from cablesim.control.tension_options import TensionOptions
from cablesim.exceptions import ModelError
from cablesim.robot import Robot
from cablesim.trajectories import QuinticCircle, QuinticLine, Step, Trajectory

DT = 1e-3  # [s] the MJCF timestep; the controller runs every step (the paper's ZOH assumption)
TAU_MAX = 20.0  # [N·m] §6

# --- tolerances -----------------------------------------------------------------------------
# MuJoCo and analytic plants under the same controller: the foundation bound of the rigid model.
# Open loop they agree to ~1e-11 m (tests/test_cddr_scara.py); the feedback only damps it.
CLOSED_LOOP_TOL = 1e-6  # [m]
# Least tension a commanded cable may show. The LP puts unused cables exactly at T = 0, so the
# plant's tension there is round-off plus two tolerances: DAQP's primal tolerance on the bound
# (BOUND_TOL = 1e-6 N) and the model mismatch of the acceleration, 1e-9 relative on ~40 m/s²
# through the reflected pulley inertia J/r² ≈ 9.9 kg (4e-7 N).
TENSION_FLOOR = -2e-6  # [N]
# Commanded acceleration reproduced by the analytic dynamics: the same 2×2 mass matrix inverted
# after a product, ~1e2 condition number times double round-off; relative to |a| + 1 m/s².
ACCEL_RTOL = 1e-9
# The control force met by the chosen torques: DAQP's equality residual (RESIDUAL_TOL = 1e-6 N
# on W T = w) times r, and the final clip to ±τ_max by at most r·BOUND_TOL.
FORCE_TOL = 1e-6 * 9e-3 * 2  # [N·m]
# The LP's optimum against HiGHS: HiGHS's primal/dual feasibility tolerance 1e-7 on torques of
# O(10 N·m), four of them, and DAQP's bound tolerance × r; the objective (Σ τ) is unique even
# where the vertex is not.
LP_OBJECTIVE_TOL = 1e-6  # [N·m]
# MuJoCo's cable tensions under the commanded torques against the controller's commanded tension:
# equal iff MuJoCo accelerates as commanded. MuJoCo's mass matrix and bias agree with M_eqX, N_X
# to 1e-9 relative (test_cddr_scara); through (J/r²)·|a| ≈ 9.9 kg·40 m/s² and the 1e3 N tensions
# this is ~1e-6 N.
MUJOCO_TENSION_TOL = 1e-5  # [N]
# "pulleys" feedback (eqs. 3, 8) against the SCARA's: the same X to round-off of a square root
# (~1e-15 m), amplified by K_p·M_eqX ≈ 289·0.5 kg·m per metre: ≪ 1e-9 N·m.
FEEDBACK_TOL = 1e-9  # [N·m]
# Step response against the continuous solution e(t) = e0 (1 + ω t) e^{−ω t}, ω = √K_p = 17 1/s.
# The torque is held over each 1 ms step (ZOH), which delays the loop by about dt/2: to first
# order the response differs by max|ė|·dt/2 = e0 ω e⁻¹·dt/2 = 3.1e-4 m (measured 2.9e-4 m). Twice
# the first-order estimate leaves room for its second-order terms and for the dynamics varying
# within a hold.
STEP_SHAPE_TOL = 2.0 * 0.1 * 17.0 / math.e * DT / 2.0  # [m]
# Paper §6 and the figures' claims.
STEP_OVERSHOOT = 1e-3  # [m] "no overshoot": below 1 mm
STEP_SETTLED = 1e-4  # [m] |error| after 1 s
LINE_MAX_ERROR = 5e-4  # [m] fig. 9
CIRCLE_MAX_ERROR = 1e-3  # [m] fig. 12
# Crossings of 1 m/s located on the 1 ms sample grid, shifted by the velocity error (measured
# ≤ 3e-4 m/s over a speed slope ≈ 5 m/s²: < 0.1 ms): two samples.
SPEED_CROSSING_TOL = 2 * DT  # [s]
# The paper prints 0.828–1.176 s; the closed form of the quintic law gives 0.8302–1.1698 s, which
# round to the 0.829–1.171 s quoted for the reproduction within 2 ms.
PAPER_CROSSING_TOL = 2e-3  # [s]
# The same inputs after another solve history: DAQP warm-starts from its previous active set, so
# the factorisations run in another order; round-off of ~1e3 eps on torques of up to 20 N·m
# (measured 1.1e-13 N·m).
HISTORY_TOL = 1e3 * np.finfo(float).eps * TAU_MAX  # [N·m]
# Unilateral variant against the rigid robot under the same controller: the cables stretch by the
# softness of the tendon limit (≤ 3e-5 m at ~160 N, tests/test_cddr_scara.py) and the LP's zero-
# tension cables may sag by as much; measured 5.9e-6 m on the circle.
SLACK_DEVIATION_TOL = 3e-5  # [m]

STEP = Step([0.0, 0.0], [0.1, 0.1], t_step=0.0)
LINE = QuinticLine([0.0, 0.0], [0.3, 0.3], duration=1.0)
CIRCLE = QuinticCircle([-0.2, 0.1], 0.18, start_angle=0.0, duration=2.0)
CASES: dict[str, tuple[Trajectory, tuple[float, float], float]] = {
    "step": (STEP, (0.0, 0.0), 1.5),
    "line": (LINE, (0.0, 0.0), 1.5),
    "circle": (CIRCLE, (-0.02, 0.1), 2.5),
}


# --- helpers --------------------------------------------------------------------------------


@dataclass
class Run:
    t: np.ndarray  # [s], (N,)
    X: np.ndarray  # [m], (N, 2) at the start of each period
    V: np.ndarray  # [m/s], (N, 2)
    X_ref: np.ndarray  # [m], (N, 2)
    tau: np.ndarray  # [N·m], (N, 4)
    tension: np.ndarray  # [N], (N, 4) carried by the plant during each period
    status: list[str]
    X_end: np.ndarray  # [m], (2,) after the last period


def mujoco_robot(name: str, x0: tuple[float, float], **overrides: Any) -> Robot:
    robot = Robot.load(name, overrides)
    robot.set_task_state(np.array(x0))
    if robot.drive == "slack_pulley":
        robot.set_rest_lengths(robot.cable_lengths())  # every cable exactly taut at the start
    return robot


@cache
def run_mujoco(case: str, name: str = "cddr_scara") -> Run:
    traj, x0, duration = CASES[case]
    robot = mujoco_robot(name, x0)
    controller = ComputedTorque.from_config({"kp": 289.0, "kd": 34.0}, robot)
    rows: dict[str, list[Any]] = {k: [] for k in ("t", "X", "V", "X_ref", "tau", "tension", "s")}
    for _ in range(round(duration / DT)):
        state = robot.state()
        ref = traj.evaluate(state.t)
        out = controller.compute(state.t, state, ref)
        robot.step(out.command)
        for key, value in zip(
            rows,
            (
                state.t,
                state.task_position,
                state.task_velocity,
                ref.position,
                out.command,
                robot.applied_tensions.copy(),
                out.solver_status,
            ),
            strict=True,
        ):
            rows[key].append(value)
    return Run(*(np.array(rows[k]) for k in list(rows)[:-1]), rows["s"], robot.task_position())


@cache
def run_analytic(case: str) -> Run:
    traj, x0, duration = CASES[case]
    robot = mujoco_robot("cddr_scara", x0)
    plant = analytic_plant(robot)
    controller = ComputedTorque.from_config({"kp": 289.0, "kd": 34.0}, robot)
    p = plant.params
    rows: dict[str, list[Any]] = {k: [] for k in ("t", "X", "V", "X_ref", "tau", "tension", "s")}
    for _ in range(round(duration / DT)):
        state = plant.state()
        ref = traj.evaluate(state.t)
        out = controller.compute(state.t, state, ref)
        X, V = state.task_position, state.task_velocity
        tau = plant.saturate(out.command)
        acc = task_acceleration(p, X, V, tau, plant.branch)
        plant.advance(out.command, DT)
        for key, value in zip(
            rows,
            (
                state.t,
                X,
                V,
                ref.position,
                out.command,
                cable_tensions(p, X, V, acc, tau),
                out.solver_status,
            ),
            strict=True,
        ):
            rows[key].append(value)
    return Run(*(np.array(rows[k]) for k in list(rows)[:-1]), rows["s"], plant.y[:2].copy())


def sample_states(rng: np.random.Generator, n: int) -> list[tuple[np.ndarray, ...]]:
    """(X, Ẋ, X_ref, Ẋ_ref, Ẍ_ref) in the paper's workspace at moderate speeds, shape (2,) each;
    the control forces they ask for are within the 20 N·m torques (checked by the tests)."""
    out = []
    for _ in range(n):
        X = rng.uniform([-0.35, -0.15], [0.35, 0.25])
        V = rng.uniform(-0.8, 0.8, 2)
        # tracking errors of a few mm and cm/s, as along the paper's paths
        ref = (X + rng.uniform(-0.005, 0.005, 2), V + rng.uniform(-0.05, 0.05, 2))
        out.append((X, V, *ref, rng.uniform(-5.0, 5.0, 2)))
    return out


class _Point:
    """A trajectory point with only what the controller reads."""

    def __init__(self, position: np.ndarray, velocity: np.ndarray, acceleration: np.ndarray):
        self.position, self.velocity, self.acceleration = position, velocity, acceleration


def analytic_state(params: TrevisaniParams, X: np.ndarray, V: np.ndarray) -> Any:
    model = TrevisaniModel(params)
    model.set_state(X, V)
    return model.state()


# --- construction ---------------------------------------------------------------------------


def test_from_config_follows_robot_and_paper_defaults() -> None:
    robot = mujoco_robot("cddr_scara", (0.0, 0.0), payload_mass=10.0, winch_inertia=1e-3)
    ctrl = ComputedTorque.from_config({"kp": [289.0, 100.0], "kd": 34.0}, robot)
    assert ctrl.params == params_from_robot(robot)
    assert (ctrl.params.m, ctrl.params.J, ctrl.params.tau_max) == (10.0, 1e-3, TAU_MAX)
    np.testing.assert_array_equal(ctrl.kp, [289.0, 100.0])
    np.testing.assert_array_equal(ctrl.kd, [34.0, 34.0])
    assert (ctrl.tension.method, ctrl.tension.t_min, ctrl.tension.t_max) == ("lp", 0.0, math.inf)
    assert ctrl.branch == scara_branch(robot) == 1
    limited = ComputedTorque.from_config(
        {"kp": 1.0, "kd": 1.0, "torque_limit": 15.0, "tension": {"method": "qp", "t_max": 500.0}},
        robot,
    )
    assert limited.params.tau_max == 15.0
    assert (limited.tension.method, limited.tension.t_min, limited.tension.t_max) == (
        "qp",
        0.0,
        500.0,
    )
    with pytest.raises(ValueError, match="unknown key"):
        ComputedTorque.from_config({"kp": 1.0, "kd": 1.0, "ki": 3.0}, robot)
    assert PAPER_GAINS == (289.0, 2.0 * math.sqrt(289.0))


def test_bridge_rejects_models_outside_the_analytic_model() -> None:
    robot = mujoco_robot("cddr_scara", (0.0, 0.0))
    robot.model.body("scara_link_2").ipos[0] = 0.3  # centre of mass off mid-length
    with pytest.raises(ModelError, match="mid-length"):
        params_from_robot(robot)


def test_analytic_plant_copies_the_robot_state() -> None:
    robot = mujoco_robot("cddr_scara_slack", (-0.1, 0.05))
    robot.set_task_state(np.array([-0.1, 0.05]), velocity=np.array([0.3, -0.2]))
    state = analytic_plant(robot).state()
    np.testing.assert_allclose(state.task_position, robot.task_position(), rtol=0, atol=1e-15)
    np.testing.assert_allclose(state.task_velocity, robot.task_velocity(), rtol=0, atol=1e-14)


# --- one control step -----------------------------------------------------------------------


@pytest.mark.parametrize("method", ["lp", "qp", "pinv"])
def test_control_force_linearizes_the_dynamics(method: str) -> None:
    """Eq. 26 + the distribution: the analytic dynamics under the torques give the commanded
    acceleration, the tensions they imply are the commanded ones, and S τ is the control force."""
    params = TrevisaniParams()
    opts = TensionOptions(method=method, t_min=0.0 if method != "qp" else 5.0, t_max=1500.0)
    ctrl = ComputedTorque(params, tension=opts)
    for X, V, Xr, Vr, Ar in sample_states(np.random.default_rng(1), 30):
        out = ctrl.compute(0.0, analytic_state(params, X, V), _Point(Xr, Vr, Ar))
        a = out.info["commanded_acceleration"]
        np.testing.assert_allclose(a, Ar + 34.0 * (Vr - V) + 289.0 * (Xr - X), rtol=1e-14)
        force = m_eqx(params, X) @ a + n_x(params, X, V)
        np.testing.assert_allclose(out.info["control_force"], force, rtol=1e-14)
        if method != "pinv":
            assert out.feasible and out.solver_status == "optimal"
        np.testing.assert_allclose(structure_matrix(params, X) @ out.command, force, atol=FORCE_TOL)
        acc = task_acceleration(params, X, V, out.command)
        np.testing.assert_allclose(acc, a, rtol=0, atol=ACCEL_RTOL * (np.abs(a).max() + 1.0))
        carried = cable_tensions(params, X, V, acc, out.command)
        np.testing.assert_allclose(carried, out.info["commanded_tension"], rtol=1e-9, atol=1e-7)
        if method == "pinv":
            continue  # no bounds: cables may be asked to push
        assert np.all(np.abs(out.command) <= TAU_MAX)
        assert np.all(carried >= opts.t_min + TENSION_FLOOR)
        assert np.all(carried <= opts.t_max - TENSION_FLOOR)


def test_lp_is_optimal_against_highs_in_the_torques() -> None:
    """Eqs. 27–28 as written (variables τ) solved by HiGHS: same Σ τ as the controller's fast
    tension-space LP and as the same LP through qpsolvers/clarabel."""
    params = TrevisaniParams()
    fast = ComputedTorque(params)
    slow = ComputedTorque(params, tension=TensionOptions(method="lp", solver="clarabel", t_min=0.0))
    r, J, c = params.r, params.J, params.c
    for X, V, Xr, Vr, Ar in sample_states(np.random.default_rng(2), 20):
        state, ref = analytic_state(params, X, V), _Point(Xr, Vr, Ar)
        out = fast.compute(0.0, state, ref)
        a = out.info["commanded_acceleration"]
        u = cable_jacobian(params, X)
        h = (V @ V - (u @ V) ** 2) / cable_lengths(params, X)
        lower = J * (-(u @ a + h) / r) + c * (-(u @ V) / r)  # τ_i ≥ J β̈_i + c β̇_i
        ref_lp = linprog(
            np.ones(4),
            A_eq=structure_matrix(params, X),
            b_eq=out.info["control_force"],
            bounds=[(max(lo, -TAU_MAX), TAU_MAX) for lo in lower],
            method="highs",
        )
        assert ref_lp.status == 0
        assert abs(out.command.sum() - ref_lp.fun) <= LP_OBJECTIVE_TOL
        assert abs(slow.compute(0.0, state, ref).command.sum() - ref_lp.fun) <= LP_OBJECTIVE_TOL


def test_distribution_is_deterministic() -> None:
    """Identical histories give bit-identical torques; another history changes only round-off."""
    params = TrevisaniParams()
    samples = sample_states(np.random.default_rng(4), 25)
    runs = []
    for _ in range(2):
        ctrl = ComputedTorque(params)
        runs.append(
            [
                ctrl.compute(0.0, analytic_state(params, X, V), _Point(Xr, Vr, Ar)).command
                for X, V, Xr, Vr, Ar in samples
            ]
        )
    np.testing.assert_array_equal(runs[0], runs[1])
    for (X, V, Xr, Vr, Ar), tau in zip(samples, runs[0], strict=True):
        fresh = ComputedTorque(params).compute(
            0.0, analytic_state(params, X, V), _Point(Xr, Vr, Ar)
        )
        np.testing.assert_allclose(fresh.command, tau, rtol=0, atol=HISTORY_TOL)


def test_mujoco_cables_carry_the_commanded_tension() -> None:
    """MuJoCo's own dynamics (tendon armature, SCARA tree) accelerate as eq. 26 commands."""
    robot = mujoco_robot("cddr_scara", (0.0, 0.0))
    ctrl = ComputedTorque.from_config({"kp": 289.0, "kd": 34.0}, robot)
    for X, V, Xr, Vr, Ar in sample_states(np.random.default_rng(3), 8):
        robot.set_task_state(X, velocity=V)
        out = ctrl.compute(0.0, robot.state(), _Point(Xr, Vr, Ar))
        robot.set_command(out.command)
        carried = robot.cable_tensions()
        np.testing.assert_allclose(carried, out.info["commanded_tension"], atol=MUJOCO_TENSION_TOL)
        assert np.all(carried >= TENSION_FLOOR)


def test_pulley_feedback_matches_scara_feedback() -> None:
    robot = mujoco_robot("cddr_scara", (0.0, 0.0))
    robot.set_task_state(np.array([0.12, -0.05]), velocity=np.array([0.4, 0.7]))
    task = ComputedTorque.from_config({"kp": 289.0, "kd": 34.0}, robot)
    pulleys = ComputedTorque.from_config({"kp": 289.0, "kd": 34.0, "feedback": "pulleys"}, robot)
    ref = CIRCLE.evaluate(0.9)
    state = robot.state()
    np.testing.assert_allclose(
        pulleys.compute(0.0, state, ref).command,
        task.compute(0.0, state, ref).command,
        rtol=0,
        atol=FEEDBACK_TOL,
    )


def test_saturation_is_flagged_and_respects_the_limit() -> None:
    """With an 8 N·m limit the double step's first control force is out of reach: the fallback
    (least violation) keeps every torque within the limit and says so."""
    params = dataclasses.replace(TrevisaniParams(), tau_max=8.0)
    ctrl = ComputedTorque(params)
    out = ctrl.compute(0.0, analytic_state(params, np.zeros(2), np.zeros(2)), STEP.evaluate(0.0))
    assert not out.feasible and out.solver_status == "fallback:least_violation"
    assert np.all(np.abs(out.command) <= 8.0)
    with pytest.raises(Exception, match="no tensions"):
        raising = ComputedTorque(params, tension=TensionOptions("lp", t_min=0.0, fallback="raise"))
        raising.compute(0.0, analytic_state(params, np.zeros(2), np.zeros(2)), STEP.evaluate(0.0))


# --- closed loop on MuJoCo: §6 ---------------------------------------------------------------


def assert_cables_and_motors_ok(run: Run) -> None:
    assert all(s == "optimal" for s in run.status)
    assert np.abs(run.tau).max() <= TAU_MAX
    assert run.tension.min() >= TENSION_FLOOR


def test_double_step_figs_6_7() -> None:
    run = run_mujoco("step")
    assert_cables_and_motors_ok(run)
    overshoot = run.X.max(axis=0) - 0.1
    assert np.all(overshoot < STEP_OVERSHOOT)
    settled = run.t >= 1.0
    assert np.abs(run.X[settled] - 0.1).max() < STEP_SETTLED
    # The linearised loop is ë + 34 ė + 289 e = 0: critically damped, e0 = 0.1 m per axis.
    w = math.sqrt(289.0)
    ideal = 0.1 - 0.1 * (1.0 + w * run.t) * np.exp(-w * run.t)
    assert np.abs(run.X - ideal[:, None]).max() <= STEP_SHAPE_TOL


def test_straight_line_figs_8_10() -> None:
    run = run_mujoco("line")
    assert_cables_and_motors_ok(run)
    assert np.linalg.norm(run.X - run.X_ref, axis=1).max() <= LINE_MAX_ERROR
    assert np.abs(run.X_end - [0.3, 0.3]).max() < STEP_SETTLED


def test_circle_figs_11_13() -> None:
    run = run_mujoco("circle")
    assert_cables_and_motors_ok(run)
    assert np.linalg.norm(run.X - run.X_ref, axis=1).max() <= CIRCLE_MAX_ERROR
    # Reference speed R·2π·ṡ with ṡ = 30 τ²(1 − τ)²/T: it is 1 m/s where τ(1 − τ) = q.
    T, R = 2.0, 0.18
    q = math.sqrt(T / (60.0 * math.pi * R))
    tau_1 = (1.0 - math.sqrt(1.0 - 4.0 * q)) / 2.0
    crossings = np.array([T * tau_1, T * (1.0 - tau_1)])
    np.testing.assert_allclose(crossings, [0.829, 1.171], atol=PAPER_CROSSING_TOL)
    fast = run.t[np.linalg.norm(run.V, axis=1) > 1.0]
    np.testing.assert_allclose([fast[0], fast[-1]], crossings, atol=SPEED_CROSSING_TOL)


# --- the same controller on both plants ------------------------------------------------------


@pytest.mark.parametrize("case", ["step", "line", "circle"])
def test_mujoco_and_analytic_closed_loops_agree(case: str) -> None:
    mj, an = run_mujoco(case), run_analytic(case)
    np.testing.assert_array_equal(mj.t, an.t)
    assert np.abs(mj.X - an.X).max() <= CLOSED_LOOP_TOL
    assert np.abs(mj.X_end - an.X_end).max() <= CLOSED_LOOP_TOL
    assert an.tension.min() >= TENSION_FLOOR
    assert all(s == "optimal" for s in an.status)


def test_circle_on_the_unilateral_variant() -> None:
    """cddr_scara_slack: cables that can go slack. The LP keeps them at T ≥ 0, so the motion is the
    rigid one up to the tendon limit's softness."""
    rigid, slack = run_mujoco("circle"), run_mujoco("circle", "cddr_scara_slack")
    assert_cables_and_motors_ok(slack)
    assert np.abs(slack.X - rigid.X).max() <= SLACK_DEVIATION_TOL
    assert np.linalg.norm(slack.X - slack.X_ref, axis=1).max() <= CIRCLE_MAX_ERROR
