"""Paper 002's decentralised PD on the KNTU CDRPM: the controller, its model bridge and the
closed-loop reproduction of §IV (figs. 8–9).

The move (paper 002 gives none): an LSPB from the centroid to (0.3, 0.3, 0.3) m with a 10° turn
about y, in 3 s with 1 s blends, then 0.5 s at rest. A 10° turn about x or z at that point leaves
the wrench-feasible workspace for tensions in [10, 1000] N (the cables run nearly through the
platform's centre, so their moment arms are short); the turn about y keeps every tension in bounds.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from cablesim.analytic.kntu import KntuModel, KntuParams, mass_matrix
from cablesim.bridges.kntu_cdrpm import analytic_plant, params_from_robot
from cablesim.control.decentralized_pd import (
    TABLE_I_KD,
    TABLE_I_KP,
    DecentralizedPD,
    rotation_error,
)
from cablesim.control.registry import build_controller
from cablesim.control.tension_distribution import pseudo_inverse_tensions
from cablesim.control.tension_options import TensionOptions
from cablesim.control.tension_solution import BOUND_TOL, RESIDUAL_TOL
from cablesim.robot import Robot
from cablesim.scenario import load_scenario
from cablesim.state import RobotState
from cablesim.trajectories import LSPB, TrajectoryPoint, trajectory_from_dict

# Paper 002, §IV / fig. 9: tracking errors below 0.1 mm in position and 0.05° in orientation.
PAPER_POSITION_TOL = 1e-4  # [m]
PAPER_ORIENTATION_TOL = math.radians(0.05)  # [rad]
# MuJoCo against the analytic model in closed loop: the foundation's agreement (RK4 at 1 ms is
# ~1e-10 m from the analytic model with massless cables; the rod model's carrier masses and forces
# are held over each RK4 step, first order in their variation: ≤ 3e-7 m open loop,
# cablesim/cable_inertia.py). The controller is deterministic (DAQP active set), so a
# deviation δx in the state moves the tensions by ~K_p δx / σ_min(W) and no more.
MASSLESS_AGREEMENT = 1e-6  # [m]
INERTIA_AGREEMENT = 1e-5  # [m]
# Angle agreement [rad]: the same budget over the platform's 0.1 m half-size (1e-6 m at a vertex
# is 1e-5 rad).
MASSLESS_ANGLE_AGREEMENT = 1e-5
INERTIA_ANGLE_AGREEMENT = 1e-4
# Test-case tension bounds and the QP's preferred tension [N]: cables taut at 10 N, the internal
# force kept low (the platform weighs 49 N); see scenarios/kntu_lspb_qp.toml.
T_MIN, T_MAX, T_REF = 10.0, 1000.0, 50.0
MOVE_END = (0.3, 0.3, 0.3)  # [m]
TURN = math.radians(10.0)  # [rad] about y
MOVE_TIME, BLEND_TIME, REST_TIME = 3.0, 1.0, 0.5  # [s]
# Rotation vectors compared with scipy's: both are double-precision evaluations of the same
# closed form (2 atan2(|v|, w) v/|v|), so they agree to a few ulps of π.
ROTVEC_TOL = 1e-12


def lspb() -> LSPB:
    return LSPB(
        [0.0, 0.0, 0.0],
        MOVE_END,
        MOVE_TIME,
        blend_time=BLEND_TIME,
        start_orientation=[1.0, 0.0, 0.0, 0.0],
        end_orientation=[math.cos(TURN / 2), 0.0, math.sin(TURN / 2), 0.0],
    )


def options(method: str = "qp") -> dict[str, Any]:
    return {"method": method, "t_min": T_MIN, "t_max": T_MAX, "t_ref": T_REF}


def config(method: str = "qp") -> dict[str, Any]:
    return {"kp": TABLE_I_KP, "kd": TABLE_I_KD, "feedforward": True, "tension": options(method)}


def closed_loop(
    controller: DecentralizedPD,
    state: Callable[[], RobotState],
    step: Callable[[np.ndarray], None],
    duration: float,
    dt: float,
) -> dict[str, np.ndarray]:
    """state → reference point → compute → step, the way the scenario runner drives a plant.

    Returns per control instant t_k: position [m], quaternion, position error [m] and angle error
    [rad] against the reference at t_k; per period: the commanded and requested tensions [N], the
    requested wrench, the structure matrix the controller used, feasibility.
    """
    traj = lspb()
    n = round(duration / dt)
    out: dict[str, list[object]] = {
        k: []
        for k in ("pos", "quat", "pos_err", "ang_err", "cmd", "req", "wrench", "W", "feasible")
    }
    s = state()
    controller.reset(s)
    for k in range(n + 1):
        t = k * dt
        ref = traj.evaluate(t)
        out["pos"].append(s.position)
        out["quat"].append(s.orientation)
        out["pos_err"].append(float(np.linalg.norm(ref.position - s.position)))
        out["ang_err"].append(float(np.linalg.norm(rotation_error(ref.orientation, s.orientation))))
        if k == n:
            break
        o = controller.compute(t, s, ref)
        out["cmd"].append(o.command)
        out["req"].append(o.tension_command)
        out["wrench"].append(o.info["wrench"])
        out["W"].append(o.info["structure_matrix"])
        out["feasible"].append(o.feasible)
        step(o.command)
        s = state()
    return {k: np.array(v) for k, v in out.items()}


def mujoco_loop(
    robot: Robot, controller: DecentralizedPD, duration: float
) -> dict[str, np.ndarray]:
    return closed_loop(controller, robot.state, lambda u: robot.step(u), duration, robot.timestep)


def analytic_loop(
    plant: KntuModel, controller: DecentralizedPD, duration: float, dt: float
) -> dict[str, np.ndarray]:
    return closed_loop(controller, plant.state, lambda u: plant.advance(u, dt), duration, dt)


# ----------------------------------------------------------------------------------- unit checks
def test_rotation_error_is_the_rotation_vector_of_r_ref_rt() -> None:
    rng = np.random.default_rng(2)
    for _ in range(50):
        r_ref, r = Rotation.random(random_state=rng), Rotation.random(random_state=rng)
        q_ref = np.roll(r_ref.as_quat(), 1)  # scipy is [x, y, z, w]
        q = np.roll(r.as_quat(), 1)
        expected = (r_ref * r.inv()).as_rotvec()
        for sign in (1.0, -1.0):  # either quaternion sign is the same rotation
            got = rotation_error(sign * q_ref, q)
            assert np.allclose(got, expected, atol=ROTVEC_TOL, rtol=0.0)
    tiny = np.array([1.0, 1e-14, 0.0, 0.0])
    assert np.allclose(rotation_error(tiny, np.array([1.0, 0, 0, 0])), [2e-14, 0, 0], rtol=1e-12)


def test_pd_wrench_with_half_period_prediction_by_hand() -> None:
    """𝓕 = K_p e + K_d ė half a period ahead (module docstring), written out with scipy's
    rotations: the reference point carried h ahead at constant acceleration (about a fixed axis,
    where that is exact), the platform by its measured twist, its twist by the reference
    accelerations. Feed-forward off: the PD part alone."""
    T = 2e-3  # [s] control period
    h = 0.5 * T
    kp = np.array([100.0, 120.0, 140.0, 20.0, 30.0, 40.0])
    kd = np.array([10.0, 11.0, 12.0, 2.0, 3.0, 4.0])
    ctrl = DecentralizedPD(
        KntuParams(), kp=kp, kd=kd, tension=TensionOptions(method="pinv"), feedforward="none",
        period=T,
    )  # fmt: skip
    rng = np.random.default_rng(11)
    for _ in range(20):
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        angle, rate, accel = rng.uniform(-0.3, 0.3), rng.uniform(-2, 2), rng.uniform(-5, 5)
        p_r, v_r, a_r = rng.uniform(-0.2, 0.2, 3), rng.uniform(-1, 1, 3), rng.uniform(-3, 3, 3)
        r_ref = Rotation.from_rotvec(angle * axis)
        ref = TrajectoryPoint(
            0.0, p_r, v_r, a_r, np.roll(r_ref.as_quat(), 1), rate * axis, accel * axis, math.nan
        )
        r_s = Rotation.random(random_state=rng)
        p_s, v_s, w_s = rng.uniform(-0.2, 0.2, 3), rng.uniform(-1, 1, 3), rng.uniform(-2, 2, 3)
        zeros8 = np.zeros(8)
        state = RobotState(
            0.0, np.zeros(6), np.zeros(6), p_s, np.roll(r_s.as_quat(), 1), v_s, w_s,
            zeros8, zeros8, zeros8, zeros8,
        )  # fmt: skip
        # expected, by hand
        g_d = p_r + h * v_r + 0.5 * h * h * a_r
        v_d, w_d = v_r + h * a_r, (rate + h * accel) * axis
        R_d = Rotation.from_rotvec((angle + h * rate + 0.5 * h * h * accel) * axis)
        g, v, w = p_s + h * v_s, v_s + h * a_r, w_s + h * accel * axis
        R = Rotation.from_rotvec(h * w_s) * r_s
        e = np.concatenate((g_d - g, (R_d * R.inv()).as_rotvec()))
        expected = kp * e + kd * np.concatenate((v_d - v, w_d - w))
        F, error, pos, quat = ctrl.wrench(0.0, state, ref)
        np.testing.assert_allclose(error, e, rtol=0, atol=ROTVEC_TOL)
        np.testing.assert_allclose(pos, g, rtol=0, atol=ROTVEC_TOL)
        assert abs(abs(float(quat @ np.roll(R.as_quat(), 1))) - 1.0) <= ROTVEC_TOL
        # the gains times the errors' few ulps of 1
        np.testing.assert_allclose(F, expected, rtol=0, atol=float(kp.max()) * ROTVEC_TOL)


def test_params_follow_the_robot_and_its_overrides() -> None:
    robot = Robot.load("kntu_cdrpm")
    p, ref = params_from_robot(robot), KntuParams()
    assert np.array_equal(p.anchors, ref.anchors)
    assert np.allclose(p.attachments, ref.attachments, atol=1e-15)
    assert (p.M, p.I, p.rho) == (ref.M, ref.I, ref.rho)  # Table I
    assert np.allclose(p.gravity, [0.0, 0.0, -9.81])

    heavy = Robot.load("kntu_cdrpm", {"payload_mass": 7.5, "gravity": False})
    p2 = params_from_robot(heavy)
    assert p2.M == 7.5 and p2.I == ref.I and not np.any(p2.gravity)
    ctrl = DecentralizedPD.from_config(config(), heavy)
    assert ctrl.params.M == 7.5 and ctrl.cable_inertia
    assert not DecentralizedPD.from_config(
        config(), Robot.load("kntu_cdrpm", {"cable_inertia": False})
    ).cable_inertia

    # the analytic twin starts from the robot's state
    q = np.array([math.cos(0.1), 0.0, math.sin(0.1), 0.0])
    robot.set_task_state([0.1, -0.2, 0.05], [0.1, 0.0, -0.1, 0.0, 0.2, 0.0], q)
    plant, s = analytic_plant(robot).state(), robot.state()
    for name in ("position", "orientation", "linear_velocity", "angular_velocity", "cable_length"):
        assert np.allclose(getattr(plant, name), getattr(s, name), atol=1e-12), name
    assert np.allclose(plant.jacobian, s.jacobian, atol=1e-12)


def test_from_config_checks_its_keys_and_gains() -> None:
    robot = Robot.load("kntu_cdrpm")
    with pytest.raises(ValueError, match="unknown key"):
        DecentralizedPD.from_config({**config(), "ki": 1.0}, robot)
    with pytest.raises(ValueError, match="kp"):
        DecentralizedPD.from_config({**config(), "kp": [1.0, 2.0]}, robot)
    ctrl = DecentralizedPD.from_config({"kp": [1, 2, 3, 4, 5, 6], "kd": 0.5}, robot)
    assert ctrl.kp.tolist() == [1, 2, 3, 4, 5, 6] and ctrl.kd.tolist() == [0.5] * 6
    assert ctrl.feedforward == "full" and ctrl.input_kind == "cable_tension"
    assert ctrl.period == robot.timestep
    built = build_controller("decentralized_pd", config(), robot)
    assert isinstance(built, DecentralizedPD) and built.tension.t_ref == T_REF


@pytest.mark.parametrize("cable_inertia", [False, True])
def test_feedforward_makes_the_model_follow_the_reference_acceleration(
    cable_inertia: bool,
) -> None:
    """On the reference and without the half-period prediction, the QP tensions applied to the
    analytic model's forward dynamics give exactly the reference acceleration: the wrench is
    M(x) ν̇_d + h(x, ν) and the distribution meets it."""
    params = KntuParams()
    ctrl = DecentralizedPD(params, tension=TensionOptions(**options()), cable_inertia=cable_inertia)
    plant = KntuModel(params, cable_inertia=cable_inertia)
    ref = lspb().evaluate(0.7)  # inside the first blend: moving and accelerating
    plant.set_state(ref.position, ref.orientation, ref.velocity, ref.angular_velocity)
    out = ctrl.compute(0.7, plant.state(), ref)
    assert out.feasible and out.solver_status == "optimal"
    assert np.all(out.command >= T_MIN - BOUND_TOL)
    nu_dot = plant.acceleration(plant.y, out.command)
    # the wrench residual (≤ RESIDUAL_TOL) over the smallest eigenvalue of M bounds the error
    M = mass_matrix(params, ref.position, ref.orientation, cable_inertia)
    tol = RESIDUAL_TOL / float(np.linalg.eigvalsh(M).min())
    expected = np.concatenate((ref.acceleration, ref.angular_acceleration))
    assert np.max(np.abs(nu_dot - expected)) < tol


# ------------------------------------------------------------------------- closed-loop reproduction
def test_lspb_tracking_meets_paper_002_accuracy_with_taut_cables() -> None:
    """The full paper experiment on MuJoCo (cable inertia on): errors within fig. 9's bounds,
    every tension in [t_min, t_max]; the pseudo-inverse tensions of the same wrenches reported
    beside it."""
    robot = Robot.load("kntu_cdrpm", {"cable_inertia": True})
    ctrl = DecentralizedPD.from_config(config(), robot)
    run = mujoco_loop(robot, ctrl, MOVE_TIME + REST_TIME)
    pos_err, ang_err = run["pos_err"].max(), run["ang_err"].max()
    # what τ = J^{T†} 𝓕 (paper 002) would ask for the same wrenches along the same motion
    pinv_min = min(
        float(pseudo_inverse_tensions(W, w).min())
        for W, w in zip(run["W"], run["wrench"], strict=True)
    )
    print(
        f"\nQP: max position error {pos_err * 1e3:.4f} mm, max orientation error "
        f"{math.degrees(ang_err):.2e} deg, tensions in [{run['req'].min():.3f}, "
        f"{run['req'].max():.1f}] N; pseudo-inverse minimum tension {pinv_min:.1f} N"
    )
    assert np.allclose(run["pos"][-1], MOVE_END, atol=PAPER_POSITION_TOL)
    assert pos_err < PAPER_POSITION_TOL
    assert ang_err < PAPER_ORIENTATION_TOL
    assert run["feasible"].all()
    assert run["req"].min() >= T_MIN - BOUND_TOL and run["req"].max() <= T_MAX + BOUND_TOL
    assert np.array_equal(run["cmd"], np.clip(run["req"], 0.0, T_MAX))
    # the paper's redundancy resolution asks cables to push on this move
    assert pinv_min < 0.0


def test_half_period_prediction_removes_the_sampling_error() -> None:
    """Tensions held over a 1 ms period while the cables turn with the platform pull off the
    requested wrench by ~½ T (dW/dt) τ; evaluating the law half a period ahead removes that first
    order error. Without it the Table I gains miss the paper's 0.1 mm by the cruise phase."""
    errors = {}
    for period in (None, 1e-3):
        robot = Robot.load("kntu_cdrpm", {"cable_inertia": False})
        ctrl = DecentralizedPD.from_config(config(), robot)
        ctrl.period = period
        errors[period] = mujoco_loop(robot, ctrl, 1.5)["pos_err"].max()
    print(
        f"\nmax position error to 1.5 s: sampled {errors[None]:.3e} m, "
        f"predicted {errors[1e-3]:.3e} m"
    )
    assert errors[None] > PAPER_POSITION_TOL > errors[1e-3]
    assert errors[1e-3] < errors[None] / 3


@pytest.mark.parametrize(
    ("cable_inertia", "tol", "angle_tol"),
    [
        (False, MASSLESS_AGREEMENT, MASSLESS_ANGLE_AGREEMENT),
        (True, INERTIA_AGREEMENT, INERTIA_ANGLE_AGREEMENT),
    ],
)
def test_mujoco_and_analytic_closed_loops_agree(
    cable_inertia: bool, tol: float, angle_tol: float
) -> None:
    """The same controller class drives both plants over the whole move."""
    robot = Robot.load("kntu_cdrpm", {"cable_inertia": cable_inertia})
    plant = analytic_plant(robot)
    assert plant.cable_inertia == cable_inertia
    dt, duration = robot.timestep, MOVE_TIME + REST_TIME
    a = mujoco_loop(robot, DecentralizedPD.from_config(config(), robot), duration)
    b = analytic_loop(plant, DecentralizedPD.from_config(config(), robot), duration, dt)
    dev = np.abs(a["pos"] - b["pos"]).max()
    angle = max(
        float(np.linalg.norm(rotation_error(qa, qb)))
        for qa, qb in zip(a["quat"], b["quat"], strict=True)
    )
    print(
        f"\ncable inertia {cable_inertia}: MuJoCo vs analytic {dev:.2e} m, {angle:.2e} rad, "
        f"tensions {np.abs(a['cmd'] - b['cmd']).max():.2e} N"
    )
    assert dev < tol
    assert angle < angle_tol
    assert b["pos_err"].max() < PAPER_POSITION_TOL


def test_pseudo_inverse_is_exact_but_clamped_and_reported() -> None:
    """Paper 002's τ = J^{T†} 𝓕 meets the wrench exactly, needs negative tensions to hold the
    platform, and the actuators' clamp at 0 N is reported as an infeasible step."""
    robot = Robot.load("kntu_cdrpm")
    ctrl = DecentralizedPD.from_config(config("pinv"), robot)
    s = robot.state()
    ctrl.reset(s)
    traj = lspb()
    for k in range(50):
        out = ctrl.compute(k * robot.timestep, s, traj.evaluate(k * robot.timestep))
        W = out.info["structure_matrix"]
        assert np.linalg.norm(W @ out.tension_command - out.info["wrench"]) < RESIDUAL_TOL
        assert out.tension_command.min() < 0.0  # the lower cables would have to push
        assert out.solver_status == "pseudo_inverse:clamped" and not out.feasible
        assert np.array_equal(out.command, np.clip(out.tension_command, 0.0, T_MAX))
        assert set(out.info["clamped"]) == set(np.flatnonzero(out.tension_command < 0.0))
        robot.step(out.command)
        s = robot.state()
    # the clamped wrench cannot hold the platform: it sags below the reference
    assert s.position[2] < traj.evaluate(robot.time).position[2] - PAPER_POSITION_TOL


@pytest.mark.parametrize("name", ["kntu_lspb_qp", "kntu_lspb_pinv"])
def test_scenario_files_build_the_controller_and_trajectory(name: str) -> None:
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "scenarios" / f"{name}.toml"
    scenario = load_scenario(path)
    table = scenario.controller.model_dump(exclude={"type"})
    robot = Robot.load(scenario.robot_name, scenario.file.robot.overrides.model_dump())
    ctrl = build_controller("decentralized_pd", table, robot)
    assert isinstance(ctrl, DecentralizedPD)
    assert ctrl.tension.method == ("qp" if name.endswith("qp") else "pinv")
    assert ctrl.cable_inertia and ctrl.feedforward == "full"
    assert np.all(ctrl.kp == TABLE_I_KP) and np.all(ctrl.kd == TABLE_I_KD)
    traj = trajectory_from_dict(scenario.file.trajectory or {})
    end = traj.evaluate(MOVE_TIME)
    ref = lspb().evaluate(MOVE_TIME)
    assert np.allclose(end.position, ref.position) and np.allclose(end.orientation, ref.orientation)
    assert scenario.duration == pytest.approx(MOVE_TIME + REST_TIME)
