"""Swivel pulleys: the closed form (cablesim.robots.swivel) against its own geometry and against
the MuJoCo construction of a built robot at random poses."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pytest
import tomllib

from cablesim.robot import Robot
from cablesim.robots import RobotDescription, build_robot, pulley_frame, swivel_path
from cablesim.robots.build import ENTRY_OFFSET

REPO = Path(__file__).resolve().parent.parent

# The construction is exact: the tendon's upstream point lies on the wheel's tangent line through
# A, so MuJoCo's first tangent point is A itself and the wrapped tendon is the closed form's path
# plus a constant segment. What remains is rounding: both sides evaluate O(10) float64 operations
# on lengths ≤ 5 m (≈ 10·5 m·2.2e-16 ≈ 1e-14 m). 1e-10 m leaves room for MuJoCo's wrap solver
# without admitting any geometric difference (a wrong side or tangent point is ≥ r_p·1e-3).
LENGTH_TOL = 1e-10
POINT_TOL = 1e-10
#: the tangency and circle conditions of the closed form, on unit-sized vectors
GEOMETRY_TOL = 1e-12


def _random_frame(rng: np.random.Generator) -> np.ndarray:
    axis = rng.normal(size=3)
    return pulley_frame(axis, None)


def test_closed_form_geometry() -> None:
    """C is on the wheel, the free segment is tangent there, the wheel plane holds B and the
    axis, and l = r_p β + |B − C| — checked on the returned points, not on the formulas."""
    rng = np.random.default_rng(1)
    for _ in range(500):
        frame = _random_frame(rng)
        anchor = rng.uniform(-2, 2, 3)
        radius = rng.uniform(0.01, 0.2)
        b = anchor + rng.uniform(-3, 3, 3)
        try:
            path = swivel_path(anchor, frame, radius, b)
        except ValueError:  # B within the wheel's circle: no path (tested below)
            continue
        c, centre = path.exit_point, path.wheel_centre
        z = frame[:, 2]
        assert abs(np.linalg.norm(c - centre) - radius) < GEOMETRY_TOL
        assert abs(np.linalg.norm(anchor - centre) - radius) < GEOMETRY_TOL
        assert abs((anchor - centre) @ z) < GEOMETRY_TOL  # the axis is tangent at A
        free = b - c
        assert abs(free @ (c - centre)) / (np.linalg.norm(free) * radius) < GEOMETRY_TOL
        normal = np.cross(z, centre - anchor)
        assert abs(normal @ (b - anchor)) / np.linalg.norm(normal) < 1e-9
        assert abs(path.free_length - np.linalg.norm(free)) < GEOMETRY_TOL
        assert path.length == pytest.approx(radius * path.beta + path.free_length, abs=1e-15)
        # the wrap runs forward from A (along +z) to C: the arc's mid point is on the wheel side
        # the cable travels to, i.e. the cable's direction at A, rotated by β, is the free one
        e = (centre - anchor) / radius
        tangent = np.sin(path.beta) * e + np.cos(path.beta) * z
        np.testing.assert_allclose(tangent, free / np.linalg.norm(free), atol=1e-9)


def test_closed_form_half_wrap() -> None:
    """B beside the wheel on the upstream side: β = π and l = π r_p + L exactly."""
    frame = np.eye(3)
    r, length = 0.05, 1.7
    path = swivel_path(np.zeros(3), frame, r, np.array([2 * r, 0.0, -length]))
    assert path.gamma == 0.0
    assert path.beta == pytest.approx(np.pi, abs=1e-15)
    assert path.length == pytest.approx(np.pi * r + length, abs=1e-15)
    np.testing.assert_allclose(path.exit_point, [2 * r, 0.0, 0.0], atol=1e-16)


def test_inside_the_wheel_raises() -> None:
    with pytest.raises(ValueError, match="within the pulley wheel"):
        swivel_path(np.zeros(3), np.eye(3), 0.1, np.array([0.1, 0.0, 0.05]))


@pytest.fixture(scope="module")
def robot(tmp_path_factory: pytest.TempPathFactory) -> tuple[RobotDescription, Robot]:
    data = tomllib.loads((REPO / "robots" / "spatial_winch8.toml").read_text())
    data["drive"] = {"type": "force"}
    data["cables"] = {"model": "rigid", "t_min": 10.0, "t_max": 500.0}
    # tilt the pulley axes so that the frames are not axis-aligned
    for k, c in enumerate(data["cable"]):
        sz = -1.0 if k < 4 else 1.0
        c["pulley"] = {"radius": 0.03 + 0.01 * k, "axis": [0.1 * (k % 3), -0.05 * k, sz]}
    desc = RobotDescription.model_validate(data)
    out = tmp_path_factory.mktemp("swivel")
    built = build_robot(desc, out)
    return desc, Robot.load(built.robot_file)


def _wrap_points(robot: Robot, i: int) -> np.ndarray:
    """The tendon path points of cable i (MuJoCo's wrap_xpos), shape (k, 3)."""
    model, data = robot.model, robot.data
    tid = model.tendon(f"cable_{i}").id
    adr, num = int(data.ten_wrapadr[tid]), int(data.ten_wrapnum[tid])
    return data.wrap_xpos.reshape(-1, 3)[adr : adr + num].copy()


def test_mujoco_construction_matches_the_closed_form(
    robot: tuple[RobotDescription, Robot],
) -> None:
    desc, rob = robot
    rng = np.random.default_rng(3)
    model, data = rob.model, rob.data
    for _ in range(50):
        x = np.array(desc.home_position()) + rng.uniform([-1.2, -0.9, -0.7], [1.2, 0.9, 0.7])
        quat = rng.normal(size=4)
        quat = quat / np.linalg.norm(quat)
        # small rotations keep the attachments away from the frame
        quat = np.array([1.0, *(0.15 * quat[1:])])
        rob.set_task_state(x, orientation=quat / np.linalg.norm(quat))
        reported = rob.cable_lengths()
        recorded = rob.state().cable_length
        for i, c in enumerate(desc.cable, start=1):
            assert c.pulley is not None
            frame = pulley_frame(np.array(c.pulley.axis))
            b = data.site_xpos[model.site(f"attachment_{i}").id]
            path = swivel_path(np.array(c.anchor), frame, c.pulley.radius, b)
            length = data.ten_length[model.tendon(f"cable_{i}").id] - ENTRY_OFFSET
            assert abs(length - path.length) < LENGTH_TOL
            # what Robot reports and records is the wrapped length too
            assert abs(reported[i - 1] - path.length) < LENGTH_TOL
            assert abs(recorded[i - 1] - path.length) < LENGTH_TOL
            points = _wrap_points(rob, i)
            # entry site, tangent point A, exit point C, attachment B
            assert len(points) == 4
            np.testing.assert_allclose(points[1], c.anchor, rtol=0, atol=POINT_TOL)
            np.testing.assert_allclose(points[2], path.exit_point, rtol=0, atol=POINT_TOL)
            np.testing.assert_allclose(points[3], b, rtol=0, atol=POINT_TOL)


def test_a_free_swivel_would_turn_away(robot: tuple[RobotDescription, Robot]) -> None:
    """Why the swivel is kinematic: turned off the closed-form γ, MuJoCo's wrapped tendon gets
    shorter (the geodesic slides along the wheel's axis), so γ maximises the length and a free
    hinge under tension would leave it."""
    desc, rob = robot
    model, data = rob.model, rob.data
    rob.reset("home")
    i = 1
    tid = model.tendon(f"cable_{i}").id
    mocap = model.body_mocapid[model.body(f"swivel_{i}").id]
    at_gamma = float(data.ten_length[tid])
    quat0 = data.mocap_quat[mocap].copy()
    frame = pulley_frame(np.array(desc.cable[0].pulley.axis))  # type: ignore[union-attr]
    for delta in (-0.05, 0.05):
        turn = np.zeros(4)
        mujoco.mju_axisAngle2Quat(turn, frame[:, 2], delta)
        q = np.zeros(4)
        mujoco.mju_mulQuat(q, turn, quat0)
        data.mocap_quat[mocap] = q
        mujoco.mj_kinematics(model, data)
        mujoco.mj_comPos(model, data)
        mujoco.mj_tendon(model, data)
        assert data.ten_length[tid] < at_gamma - 1e-6
    rob.reset("home")


def test_hook_follows_the_platform(robot: tuple[RobotDescription, Robot]) -> None:
    """After steps the swivels sit at the closed-form γ of the new pose."""
    desc, rob = robot
    rob.reset("home")
    rob.step(rob.motor_commands() * 1.05, nstep=200)
    rob.forward()
    model, data = rob.model, rob.data
    for i, c in enumerate(desc.cable, start=1):
        frame = pulley_frame(np.array(c.pulley.axis))  # type: ignore[union-attr]
        b = data.site_xpos[model.site(f"attachment_{i}").id]
        gamma = swivel_path(np.array(c.anchor), frame, c.pulley.radius, b).gamma  # type: ignore[union-attr]
        rot = data.xmat[model.body(f"swivel_{i}").id].reshape(3, 3)
        x_axis = frame.T @ rot[:, 0]
        assert np.arctan2(x_axis[1], x_axis[0]) == pytest.approx(gamma, abs=1e-12)
