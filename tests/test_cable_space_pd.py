"""Paper 000's cable-space PD (eq. 18) on the planar elastic-cable robot, MuJoCo and analytic.

References: the analytic model of eqs. 13–14 (``cablesim.analytic.khosravi2011``), the fixed point
of the closed loop in closed form, an independent QP backend (clarabel) for the tensions, MuJoCo's
own tendon Jacobian for eqs. 19–20, and the closed loop linearised by central differences.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from cablesim.analytic.khosravi2011 import (
    KhosraviModel,
    KhosraviParams,
    cable_jacobian,
    cable_lengths,
    static_equilibrium,
)
from cablesim.bridges.planar_elastic import analytic_plant, params_from_robot
from cablesim.control.cable_space_pd import CableSpacePD
from cablesim.control.registry import build_controller
from cablesim.control.tension_distribution import solve_tensions
from cablesim.control.tension_options import TensionOptions
from cablesim.control.tension_solution import BOUND_TOL, RESIDUAL_TOL
from cablesim.robot import Robot
from cablesim.scenario import load_scenario
from cablesim.state import RobotState
from cablesim.trajectories import Hold

SCENARIO = Path(__file__).resolve().parents[1] / "scenarios" / "khosravi2011_setpoint.toml"

# Paper 000 §4: gains and the set-point step of the unstretched lengths L2 [m].
PAPER_GAINS = {"kp": 3000.0, "kv": 1500.0, "ks": 1000.0}
L2_START = np.array([2.0, 1.0, 3.0, 4.0])  # the `home` keyframe's equilibrium
L2_TARGET = np.array([5.0, 2.0, 6.0, 8.0])
# Commanded tensions in [10, 1000] N (the scenario's [controller.tension]).
TENSION = TensionOptions(t_min=10.0, t_max=1000.0)

# The full paper experiment on MuJoCo [s]. The paper's gains damp this robot's platform weakly
# (test_paper_gains_linearised_closed_loop): the translational vibration decays at ~0.03 1/s, so
# the winches bring L2 within 1 cm of the target after ~70 s. 80 s costs ~17 s of CPU here.
PAPER_DURATION = 80.0
# MuJoCo vs analytic closed loop [s]: the first 3 s hold the whole winch transient (L2 moves by
# up to 4 m) and the first platform swing; the analytic plant costs ~1 ms per control period.
COMPARE_DURATION = 3.0

# --- tolerances -------------------------------------------------------------------------------
# Foundation agreement of the two plants: RK4 at 1 ms against DOP853 at rtol 1e-11, cables taut
# (no tension kink): ~1e-10 m open loop (assets/planar_elastic/README.md). The closed loop feeds
# the difference back through the gains but is stable, so it stays of that order (measured
# 8e-13 m); 1e-6 m is the agreement asked of every plant pair.
AGREEMENT_TOL = 1e-6  # [m], [rad]
# Tensions follow the pose through K = 100 N/m times |J| ≤ 1.3 and L2: 100 × 3 × 1e-6 m.
TENSION_AGREEMENT_TOL = 3e-4  # [N]
# Jᵀ Q = 0, Jᵀ Q_G = G with MuJoCo's Jacobian: the distribution meets W t = w to RESIDUAL_TOL and
# MuJoCo's J differs from the model's by rounding (~1e-16 per entry on O(500 N) tensions).
WRENCH_TOL = RESIDUAL_TOL  # [N, N·m]
# The same input twice: DAQP's warm-started active set changes only the rounding of the answer
# (~1e-13 N on O(500 N)); times r and summed with the PD terms it stays ≲ 1e-11 N·m.
DETERMINISM_TOL = 1e-9  # [N·m]
# Steady state after STEADY_DURATION from rest at the target equilibrium: the slowest winch mode
# of the linearised loop decays at ~2.2 1/s, so the ~1e-3 m initial offset leaves ~1e-3·e^(−2.2·8)
# ≈ 2e-11 m; the clarabel reference tensions (1e-10 settings, ~3e-10 N) move the prediction by
# 3e-10 N / 3e5 N/m ≈ 1e-15 m. 1e-8 m is a comfortable bound on both.
STEADY_DURATION = 8.0  # [s]
STEADY_TOL = 1e-8  # [m], [rad]
# Re-tensioning at a fixed pose moves L2 by up to ~3 m; at rest the winch error obeys
# Im ë + (Kv + D − r Ks) ė + (Kp + r² K) e = 0, slowest root 2.27 1/s, so 12 s leave
# 3 m · e^(−27) ≈ 5e-12 m, inside STEADY_TOL.
RETENSION_DURATION = 12.0  # [s]
# Decay of the vibration envelope against the linearised loop's decay rates: the envelope is a
# sum of modes sampled over finite windows, so only its order is predicted. A factor 2 either way.
DECAY_BAND = 2.0
# Cable-space PD with a QP-chosen internal force: steady-state error of L2 [m] asked of the
# paper experiment.
FINAL_REST_LENGTH_TOL = 1e-2
# Linearisation by central differences: step on states of O(1) [m, rad, m/s].
FD_STEP = 1e-6


@dataclass
class Run:
    t: np.ndarray
    pose: np.ndarray
    speed: np.ndarray  # |(ẋ, ẏ)| [m/s]
    rest_length: np.ndarray
    tension: np.ndarray
    tension_command: np.ndarray
    feasible: bool
    last: RobotState


def _robot(overrides: dict[str, Any] | None = None) -> Robot:
    return Robot.load("planar_elastic", overrides)


def _controller(params: KhosraviParams, **kwargs: object) -> CableSpacePD:
    kwargs.setdefault("target_rest_length", L2_TARGET)
    g = PAPER_GAINS
    return CableSpacePD(params, g["kp"], g["kv"], g["ks"], tension=TENSION, **kwargs)  # type: ignore[arg-type]


def _run(robot: Robot, ctl: CableSpacePD, duration: float, reference: object = None) -> Run:
    """Closed loop on MuJoCo, one control period per physics step (zero-order hold)."""
    n = round(duration / robot.timestep)
    m = robot.n_cables
    t, speed = np.empty(n), np.empty(n)
    pose, rest, tension, command = (np.empty((n, k)) for k in (3, m, m, m))
    feasible = True
    state = robot.state()
    ctl.reset(state)
    for k in range(n):
        out = ctl.compute(state.t, state, reference)
        t[k], pose[k] = state.t, state.task_position
        speed[k] = np.hypot(*state.task_velocity[:2])
        rest[k], tension[k], command[k] = (
            state.cable_rest_length,
            state.tension,
            out.tension_command,
        )
        feasible &= out.feasible
        robot.step(out.command)
        state = robot.state()
    return Run(t, pose, speed, rest, tension, command, feasible, state)


def _fixed_point_rest_length(params: KhosraviParams, pose: np.ndarray) -> np.ndarray:
    """L2 where the loop rests at the target equilibrium ``pose`` of L2_TARGET (scalar gains).

    At rest eq. 14 with eq. 18 reads Kp(q_d − q) = −r(τ − t*); with δ = L2 − L2_d this is
    (Kp/r²) δ = τ − t*, and τ = τ_eq − K δ, so δ = (τ_eq − t*)/(Kp/r² + K). Both τ_eq and t*
    hold the weight at ``pose``, so δ lies in the null space of Jᵀ and the pose stays ``pose``.
    t* is solved here by clarabel, independently of the controller's DAQP path.
    """
    r, K = params.winch_radius, params.stiffness
    tau_eq = K * (cable_lengths(pose, params) - L2_TARGET)
    W = -cable_jacobian(pose, params).T
    t_star = solve_tensions(
        W, -params.gravity_wrench, TENSION.t_min, TENSION.t_max, solver="clarabel"
    ).tensions
    return L2_TARGET + (tau_eq - t_star) / (PAPER_GAINS["kp"] / r**2 + K)


def _closed_loop_jacobian(params: KhosraviParams, mode: str) -> tuple[np.ndarray, np.ndarray]:
    """Fixed point y* and eigenvalues of d(ẏ)/dy of the analytic plant under the controller."""
    plant = KhosraviModel(params)
    ctl = _controller(params, internal_force=mode)
    m = params.n_cables

    def f(y: np.ndarray) -> np.ndarray:
        plant.y = y.copy()
        u = ctl.compute(0.0, plant.state(), None).command
        return plant.derivative(0.0, y, u)

    eq = static_equilibrium(L2_TARGET, params)
    L2 = _fixed_point_rest_length(params, eq.pose)
    y = np.concatenate([eq.pose, (L2 - params.L0) / params.winch_radius, np.zeros(3 + m)])
    cols = [(f(y + FD_STEP * e) - f(y - FD_STEP * e)) / (2 * FD_STEP) for e in np.eye(y.size)]
    return y, np.linalg.eigvals(np.column_stack(cols))


# --- model bridge -----------------------------------------------------------------------------
def test_bridge_follows_overrides_and_copies_state() -> None:
    overrides = {
        "payload_mass": 30.0,
        "cable_stiffness": 250.0,
        "winch_inertia": 12.0,
        "winch_damping": 4.0,
        "gravity": False,
    }
    robot = _robot(overrides)
    p = params_from_robot(robot)
    assert p.mass == pytest.approx(30.0, rel=1e-12)
    assert p.stiffness == pytest.approx(250.0, rel=1e-12)
    assert p.winch_inertia == pytest.approx(12.0, rel=1e-12)
    assert p.winch_damping == pytest.approx(4.0, rel=1e-12)
    assert np.all(p.gravity == 0.0)
    defaults = KhosraviParams()  # the README's values, written independently of the MJCF
    np.testing.assert_allclose(p.anchors, defaults.anchors, atol=1e-12)
    np.testing.assert_allclose(p.attachments, defaults.attachments, atol=1e-12)
    np.testing.assert_allclose(p.L0, defaults.L0, atol=1e-12)
    assert p.inertia == pytest.approx(defaults.inertia, rel=1e-12)

    robot.set_task_state([0.3, -0.4, 0.05], velocity=[0.1, -0.2, 0.03])
    robot.set_rest_lengths(L2_TARGET)
    robot.set_winch_velocities([0.5, -0.5, 1.0, 0.0])
    a, b = analytic_plant(robot).state(), robot.state()
    for field in ("task_position", "task_velocity", "cable_length", "cable_velocity",
                  "cable_rest_length", "motor_angle", "motor_velocity", "jacobian"):  # fmt: skip
        np.testing.assert_allclose(getattr(a, field), getattr(b, field), atol=1e-12, err_msg=field)
    np.testing.assert_allclose(a.tension, b.tension, atol=1e-9)


# --- the law ----------------------------------------------------------------------------------
def test_internal_force_and_gravity_terms_against_mujoco_jacobian() -> None:
    """Eqs. 19–20 with MuJoCo's tendon Jacobian, at poses along the start of the paper step."""
    robot = _robot()
    p = params_from_robot(robot)
    ctl = _controller(p)
    G = -p.gravity_wrench  # the paper's G(x) = −m g
    for k in range(1500):
        state = robot.state()
        out = ctl.compute(state.t, state, None)
        if k % 250 == 0:
            J = state.jacobian  # MuJoCo's ten_J, not the analytic function the controller uses
            Q, Q_G = out.info["internal_force"], out.info["gravity_term"]
            np.testing.assert_allclose(J.T @ Q, 0.0, atol=WRENCH_TOL)
            np.testing.assert_allclose(J.T @ Q_G, G, atol=WRENCH_TOL)
            # Q + r Q_G is the holding torque of the commanded tensions: −r t
            np.testing.assert_allclose(
                Q + p.winch_radius * Q_G, -p.winch_radius * out.tension_command, atol=1e-9
            )
            assert np.all(out.tension_command >= TENSION.t_min - BOUND_TOL)
            assert out.feasible and out.solver_status == "optimal"
        robot.step(out.command)


def test_law_is_deterministic_and_matches_eq_18_by_hand() -> None:
    robot = _robot()
    p = params_from_robot(robot)
    warm = _controller(p)
    for _ in range(300):  # give DAQP a history (warm-started active sets)
        s = robot.state()
        robot.step(warm.compute(s.t, s, None).command)
    state = robot.state()
    a = warm.compute(state.t, state, None)
    b = _controller(p).compute(state.t, state, None)
    np.testing.assert_allclose(a.command, b.command, atol=DETERMINISM_TOL, rtol=0)

    # eq. 18 written out from the state, with the tensions of an independent QP backend
    r = p.winch_radius
    q_d = (L2_TARGET - p.L0) / r
    W = -state.jacobian.T
    t = solve_tensions(W, -p.gravity_wrench, TENSION.t_min, TENSION.t_max, solver="clarabel")
    u = (
        PAPER_GAINS["kp"] * (q_d - state.motor_angle)
        - PAPER_GAINS["kv"] * state.motor_velocity
        - r * t.tensions
        + PAPER_GAINS["ks"] * (r * state.motor_velocity - state.cable_velocity)
    )
    # clarabel's ~3e-10 N tension error times r, plus the PD sums of O(1e4 N·m) in rounding
    np.testing.assert_allclose(a.command, u, atol=1e-7, rtol=0)


def test_stability_condition_is_checked() -> None:
    p = KhosraviParams()
    with pytest.warns(RuntimeWarning, match="not positive definite"):
        ctl = CableSpacePD(p, 3000.0, 50.0, 1000.0, target_rest_length=L2_TARGET)
    # Kv + D − r Ks = 50 + 15 − 100
    assert ctl.stability_margin == pytest.approx(-35.0)
    assert _controller(p).stability_margin == pytest.approx(1415.0)


# --- closed loop ------------------------------------------------------------------------------
def test_paper_gains_linearised_closed_loop() -> None:
    """All 14 eigenvalues of the loop linearised at its fixed point are stable (both modes of the
    internal force), but the platform modes are damped only weakly: measured decay rates 0.034,
    0.025 (translation) and 0.003 1/s (rotation) at 2.45, 2.17 and 3.43 rad/s; the winch modes
    decay at 2.2–33 1/s. So a platform speed of 1e-3 m/s takes a few hundred seconds."""
    for mode in ("current", "target"):
        _, lam = _closed_loop_jacobian(KhosraviParams(), mode)
        assert np.max(lam.real) < 0.0, f"{mode}: unstable eigenvalue {lam[np.argmax(lam.real)]}"
        oscillatory = lam[np.abs(lam.imag) > 1e-6]
        assert oscillatory.size == 6  # three platform modes
        assert np.max(oscillatory.real) > -0.01  # the weak damping this robot shows
        real = lam[np.abs(lam.imag) <= 1e-6].real
        assert np.max(real) < -2.0  # winch modes: fast


def test_paper_setpoint_step_on_mujoco() -> None:
    """Paper 000 §4, figs. 2–4: L2 [2,1,3,4] → [5,2,6,8] from `home` with the paper's gains."""
    robot = _robot()
    p = params_from_robot(robot)
    run = _run(robot, _controller(p), PAPER_DURATION)

    # all cables taut throughout: the cables' own tensions (not only the commanded ones) stay
    # above t_min (measured minimum ≈ 33 N)
    assert run.feasible
    assert np.min(run.tension_command) >= TENSION.t_min - BOUND_TOL
    assert np.min(run.tension) >= TENSION.t_min, f"min tension {np.min(run.tension):.1f} N"
    # stable: the vibration decays at the rate of the linearised loop's translational modes
    window = round(10.0 / robot.timestep)
    early = np.max(run.speed[2 * window : 3 * window])  # [20, 30) s
    late = np.max(run.speed[-window:])  # [70, 80) s
    rate = np.log(early / late) / (PAPER_DURATION - 30.0)
    _, lam = _closed_loop_jacobian(p, "current")
    translation = np.sort(-lam[np.abs(lam.imag) > 1e-6].real)[2:]  # without the rotation mode
    assert translation.min() / DECAY_BAND < rate < translation.max() * DECAY_BAND, (rate, lam)
    # the winches have reached the target within the steady-state error of the QP's internal
    # force and the remaining vibration (~8 mm at 80 s)
    final_error = np.max(np.abs(run.last.cable_rest_length - L2_TARGET))
    assert final_error <= FINAL_REST_LENGTH_TOL, final_error
    # the pose swings about the equilibrium of the target lengths
    eq = static_equilibrium(L2_TARGET, p)
    centre = np.mean(run.pose[-window:], axis=0)
    assert np.max(np.abs(centre[:2] - eq.pose[:2])) < 0.1, (centre, eq.pose)


def test_mujoco_and_analytic_closed_loops_agree() -> None:
    robot = _robot()
    plant = analytic_plant(robot)
    p = params_from_robot(robot)
    c_mj, c_an = _controller(p), _controller(p)
    worst_pose, worst_rest, worst_tension = 0.0, 0.0, 0.0
    for _ in range(round(COMPARE_DURATION / robot.timestep)):
        s_mj, s_an = robot.state(), plant.state()
        worst_pose = max(worst_pose, np.max(np.abs(s_mj.task_position - s_an.task_position)))
        worst_rest = max(
            worst_rest, np.max(np.abs(s_mj.cable_rest_length - s_an.cable_rest_length))
        )
        worst_tension = max(worst_tension, np.max(np.abs(s_mj.tension - s_an.tension)))
        robot.step(c_mj.compute(s_mj.t, s_mj, None).command)
        plant.advance(c_an.compute(s_an.t, s_an, None).command, robot.timestep)
    assert np.max(np.abs(s_mj.cable_rest_length - L2_START)) > 2.0  # a large motion was compared
    assert worst_pose <= AGREEMENT_TOL, worst_pose
    assert worst_rest <= AGREEMENT_TOL, worst_rest
    assert worst_tension <= TENSION_AGREEMENT_TOL, worst_tension


@pytest.mark.parametrize("mode", ["current", "target"])
def test_cable_space_target_steady_state_error(mode: str) -> None:
    """With the QP's internal force the loop rests at the predicted fixed point: the pose is the
    target equilibrium exactly, L2 is off L2_d in the null space of Jᵀ by ≈ 1.3 mm (measured
    max |L2 − L2_d| = 1.29e-3 m)."""
    robot = _robot()
    p = params_from_robot(robot)
    eq = static_equilibrium(L2_TARGET, p)
    robot.set_task_state(eq.pose)
    robot.set_rest_lengths(L2_TARGET)
    run = _run(robot, _controller(p, internal_force=mode), STEADY_DURATION)
    predicted = _fixed_point_rest_length(p, eq.pose)
    np.testing.assert_allclose(run.last.cable_rest_length, predicted, atol=STEADY_TOL, rtol=0)
    np.testing.assert_allclose(run.last.task_position, eq.pose, atol=STEADY_TOL, rtol=0)
    steady_error = np.max(np.abs(predicted - L2_TARGET))
    assert 1e-4 < steady_error <= FINAL_REST_LENGTH_TOL, steady_error


@pytest.mark.parametrize("mode", ["current", "target"])
def test_pose_target_has_exact_fixed_point(mode: str) -> None:
    """A task-space target x_d: L2_d = L1(x_d) − t_d/K makes (x_d, q_d) the exact fixed point.

    The platform starts at rest at x_d, held by the spring tensions of L2 = [5, 2, 6, 8] m; the
    controller re-tensions the cables to the QP's t_d (L2 moves by up to ~3 m, along the null space
    of Jᵀ, so the platform does not move) and q converges to q_d with no steady-state error.
    """
    robot = _robot()
    p = params_from_robot(robot)
    x_d = static_equilibrium(L2_TARGET, p).pose
    robot.set_task_state(x_d)
    robot.set_rest_lengths(L2_TARGET)
    reference = Hold(x_d[:2], float(x_d[2]))
    ctl = _controller(p, target_rest_length=None, internal_force=mode)
    run = _run(robot, ctl, RETENSION_DURATION, reference=reference.evaluate(0.0))
    t_d = solve_tensions(
        -cable_jacobian(x_d, p).T, -p.gravity_wrench, TENSION.t_min, TENSION.t_max,
        solver="clarabel",
    ).tensions  # fmt: skip
    L2_d = cable_lengths(x_d, p) - t_d / p.stiffness
    assert np.max(np.abs(L2_d - L2_TARGET)) > 1.0  # a real re-tensioning
    np.testing.assert_allclose(ctl.target_rest_length, L2_d, atol=1e-9)
    np.testing.assert_allclose(run.last.cable_rest_length, L2_d, atol=STEADY_TOL, rtol=0)
    np.testing.assert_allclose(run.last.task_position, x_d, atol=STEADY_TOL, rtol=0)
    np.testing.assert_allclose(run.last.tension, t_d, atol=p.stiffness * STEADY_TOL)
    assert np.min(run.tension) >= TENSION.t_min


# --- configuration ----------------------------------------------------------------------------
def test_scenario_builds_the_paper_controller() -> None:
    scenario = load_scenario(SCENARIO)
    robot = Robot.load(scenario.robot_name, scenario.overrides)
    ctl = build_controller("cable_space_pd", scenario.controller_config, robot)
    assert isinstance(ctl, CableSpacePD)
    np.testing.assert_array_equal(np.diag(ctl.kp), 3000.0)
    np.testing.assert_array_equal(np.diag(ctl.kv), 1500.0)
    np.testing.assert_array_equal(np.diag(ctl.ks), 1000.0)
    np.testing.assert_array_equal(ctl.target_rest_length, L2_TARGET)
    assert ctl.tension_options.t_min == TENSION.t_min
    assert ctl.tension_options.t_max == TENSION.t_max
    # the start is the paper's initial set-point
    np.testing.assert_allclose(robot.state().cable_rest_length, L2_START, atol=1e-12)

    with pytest.raises(ValueError, match="unknown key"):
        CableSpacePD.from_config({**PAPER_GAINS, "target": "trajectory", "kd": 1.0}, robot)
    with pytest.raises(ValueError, match="exactly one"):
        CableSpacePD.from_config(dict(PAPER_GAINS), robot)
    with pytest.raises(ValueError, match="needs a reference"):
        ctl = CableSpacePD.from_config({**PAPER_GAINS, "target": "trajectory"}, robot)
        ctl.compute(0.0, robot.state(), None)
