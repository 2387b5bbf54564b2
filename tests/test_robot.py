"""The Robot wrapper on every shipped asset: naming, loading, overrides, accessors, stepping."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from cablesim import ModelError, Overrides, Robot, RobotNotFound
from cablesim.assets import available_robots, resolve_robot

ROBOTS = available_robots()

# Central finite differences with step h have truncation error ~h^2 L'''/6; with h = 1e-5 m and
# curvature of order 1/L ~ 1 per metre that is ~1e-11, while round-off (lengths and
# inverse-kinematics poses good to ~1e-14 m) is ~1e-14/h ~ 1e-9: 1e-8 leaves a margin of 10
# over both.
FD_STEP = 1e-5
FD_TOLERANCE = 1e-8

# Seeded random commands for the "steps without warnings" check: a fraction of each actuator's
# natural scale keeps the platform inside the frame for one second.
NOISE_SECONDS = 1.0


def test_shipped_robots_are_found() -> None:
    for name in ("planar_elastic", "cddr_scara", "cddr_scara_slack", "kntu_cdrpm"):
        assert name in ROBOTS, f"{name} missing from {ROBOTS}"


def test_unknown_robot_lists_the_known_ones() -> None:
    with pytest.raises(RobotNotFound, match=r"known robots: .*planar_elastic"):
        resolve_robot("no_such_robot")


@pytest.mark.parametrize("name", ROBOTS)
def test_every_element_is_named(name: str) -> None:
    model = mujoco.MjModel.from_xml_path(str(resolve_robot(name, scene=False)))
    for kind, count in (
        (mujoco.mjtObj.mjOBJ_BODY, model.nbody),
        (mujoco.mjtObj.mjOBJ_JOINT, model.njnt),
        (mujoco.mjtObj.mjOBJ_TENDON, model.ntendon),
        (mujoco.mjtObj.mjOBJ_SITE, model.nsite),
        (mujoco.mjtObj.mjOBJ_ACTUATOR, model.nu),
    ):
        for i in range(count):
            label = mujoco.mj_id2name(model, kind, i)
            if kind == mujoco.mjtObj.mjOBJ_BODY and i == 0:
                continue  # the world body
            assert label, f"{name}: unnamed {kind.name} #{i}"
            assert label == label.lower() and " " not in label, f"{name}: {label!r} not snake_case"


@pytest.mark.parametrize("name", ROBOTS)
def test_robot_file_has_no_world_dressing(name: str) -> None:
    # the floor and lights belong to scene.xml, not to the robot file
    model = mujoco.MjModel.from_xml_path(str(resolve_robot(name, scene=False)))
    assert model.nlight == 0, f"{name}: lights belong in scene.xml"
    for g in range(model.ngeom):
        assert model.geom_type[g] != mujoco.mjtGeom.mjGEOM_PLANE, f"{name}: floor in robot file"


@pytest.mark.parametrize("name", ROBOTS)
def test_steps_under_seeded_noise_without_warnings(name: str) -> None:
    robot = Robot.load(name)
    rng = np.random.default_rng(12345)
    home = robot.motor_commands()
    lo = robot.model.actuator_ctrlrange[:, 0]
    hi = robot.model.actuator_ctrlrange[:, 1]
    limited = robot.model.actuator_ctrllimited.astype(bool)
    scale = np.where(limited, 0.05 * (hi - lo), 0.05 * np.maximum(np.abs(home), 1.0))
    steps = round(NOISE_SECONDS / robot.timestep)
    for _ in range(steps // 10):
        cmd = home + scale * rng.standard_normal(robot.n_cables)
        if limited.any():
            cmd = np.where(limited, np.clip(cmd, lo, hi), cmd)
        robot.step(cmd, nstep=10)
    assert robot.warning_counts() == {}
    assert np.isfinite(robot.data.qpos).all()


@pytest.mark.parametrize("name", ROBOTS)
def test_jacobian_matches_finite_differences(name: str) -> None:
    robot = Robot.load(name)
    rng = np.random.default_rng(7)
    x0 = robot.task_position()
    q0 = robot.platform_quaternion()
    # a displaced, and for rotating platforms rotated, pose
    offset = 0.05 * rng.standard_normal(x0.size)
    if robot.task == "spatial":
        axis = rng.standard_normal(3)
        axis /= np.linalg.norm(axis)
        q = np.empty(4)
        mujoco.mju_axisAngle2Quat(q, axis, 0.3)
        robot.set_task_state(x0 + offset, orientation=q)
    else:
        if robot.task == "planar":
            offset[2] = 0.3
        robot.set_task_state(x0 + offset)
    jac = robot.jacobian()
    assert jac.shape == (robot.n_cables, robot.n_dof)
    np.testing.assert_allclose(robot.structure_matrix(), -jac.T)
    x = robot.task_position()
    q = robot.platform_quaternion() if robot.task == "spatial" else q0
    numeric = np.zeros_like(jac)
    for k in range(robot.n_dof):
        lengths = []
        for sign in (+1.0, -1.0):
            if robot.task == "spatial" and k >= 3:
                # a world-frame rotation about axis k by ±h
                dq = np.empty(4)
                mujoco.mju_axisAngle2Quat(dq, np.eye(3)[k - 3], sign * FD_STEP)
                qk = np.empty(4)
                mujoco.mju_mulQuat(qk, dq, q)
                robot.set_task_state(x, orientation=qk)
            else:
                xk = x.copy()
                xk[k] += sign * FD_STEP
                robot.set_task_state(xk, orientation=q if robot.task == "spatial" else None)
            lengths.append(robot.cable_lengths())
        numeric[:, k] = (lengths[0] - lengths[1]) / (2 * FD_STEP)
    np.testing.assert_allclose(jac, numeric, atol=FD_TOLERANCE)


@pytest.mark.parametrize("name", ROBOTS)
def test_state_snapshot_shapes(name: str) -> None:
    robot = Robot.load(name)
    s = robot.state()
    m, n = robot.n_cables, robot.n_dof
    assert s.position.shape == (3,) and s.orientation.shape == (4,)
    assert s.linear_velocity.shape == (3,) and s.angular_velocity.shape == (3,)
    assert s.cable_length.shape == (m,) and s.tension.shape == (m,)
    assert s.jacobian.shape == (m, n)
    assert s.task_velocity.shape == (n,)
    assert np.isclose(np.linalg.norm(s.orientation), 1.0)
    if robot.task != "spatial":
        assert s.position[2] == pytest.approx(s.position[2])  # finite
    if robot.drive == "force":
        assert s.motor_angle.size == 0
    else:
        assert s.motor_angle.shape == (m,)


def test_overrides_apply_without_editing_files() -> None:
    base = Robot.load("planar_elastic")
    soft = Robot.load("planar_elastic", {"cable_stiffness": 50.0, "gravity": False})
    assert np.allclose(soft.model.tendon_stiffness[soft._tendon_ids], 50.0)
    assert not np.any(soft.model.opt.gravity)
    assert np.any(base.model.opt.gravity)
    heavy = Robot.load("kntu_cdrpm", Overrides(payload_mass=7.5, timestep=5e-4))
    assert heavy.model.body("platform").mass[0] == pytest.approx(7.5)
    assert heavy.timestep == pytest.approx(5e-4)
    # the MJCF as run carries the overrides and loads alone
    reloaded = mujoco.MjModel.from_xml_string(heavy.to_xml())
    assert reloaded.body("platform").mass[0] == pytest.approx(7.5)


def test_override_errors_are_clear() -> None:
    with pytest.raises(ModelError, match="elastic"):
        Robot.load("kntu_cdrpm", {"cable_stiffness": 10.0})
    with pytest.raises(ValueError, match="unknown override"):
        Robot.load("kntu_cdrpm", {"stiffnes": 10.0})
    with pytest.raises(ModelError, match="timestep"):
        Robot.load("kntu_cdrpm", {"timestep": 0.0})


# The cable-inertia hook evaluated at a predicted mid-step state is second order in dt; measured
# ~4e-10 m against the analytic model over 0.5 s (tests/test_kntu_cdrpm.py). Through Robot the same
# bound must hold: 1e-7 m / rad fails if the hook ran after the position stage (~1e-6).
ROBOT_INERTIA_TOL = 1e-7


def test_robot_reproduces_cable_inertia_model() -> None:
    from cablesim.analytic.kntu import KntuModel

    duration = 0.5
    v0, w0 = np.array([0.2, 0.1, -0.3]), np.array([0.3, -0.5, 0.8])
    ref = KntuModel(cable_inertia=True)
    ref.set_state(np.zeros(3), [1, 0, 0, 0], v0, w0)
    ref.advance(np.zeros(8), duration)
    robot = Robot.load("kntu_cdrpm")
    assert robot.cable_inertia
    robot.set_task_state(np.zeros(3), np.r_[v0, w0], orientation=[1, 0, 0, 0])
    for _ in range(round(duration / robot.timestep)):
        robot.step(np.zeros(8))
    s = robot.state()
    assert np.abs(s.position - ref.y[0:3]).max() <= ROBOT_INERTIA_TOL
    q_err = np.empty(3)
    mujoco.mju_subQuat(q_err, s.orientation, ref.y[3:7])
    assert np.linalg.norm(q_err) <= ROBOT_INERTIA_TOL
    np.testing.assert_allclose(s.linear_velocity, ref.y[7:10], atol=1e-6)


OVERRIDE_SETS = {
    "planar_elastic": {"cable_stiffness": 123.456789, "gravity": False, "winch_inertia": 41.0},
    "cddr_scara": {"payload_mass": 17.3, "winch_damping": 0.0123, "timestep": 7e-4},
    "cddr_scara_slack": {"winch_inertia": 9e-4, "integrator": "Euler"},
    "kntu_cdrpm": {"tension_max": 777.7, "payload_mass": 5.5, "gravity": False},
}


@pytest.mark.parametrize("name", sorted(OVERRIDE_SETS))
def test_model_xml_compiles_to_the_model_that_ran(name: str) -> None:
    """The MJCF as run (the MCAP's model.xml) rebuilds the exact model: same numbers, not the
    6 significant digits of MuJoCo's XML writer."""
    robot = Robot.load(name, OVERRIDE_SETS[name])
    rebuilt = mujoco.MjModel.from_xml_string(robot.to_xml())
    for field in (
        "actuator_gear",
        "actuator_ctrlrange",
        "body_inertia",
        "dof_armature",
        "dof_damping",
        "tendon_stiffness",
        "tendon_lengthspring",
        "tendon_armature",
        "tendon_damping",
        "site_pos",
        "key_qpos",
        "key_ctrl",
        "numeric_data",
    ):
        np.testing.assert_array_equal(getattr(rebuilt, field), getattr(robot.model, field), field)
    # the cable-inertia model writes the carriers' masses at run time: compare the other bodies
    bodies = [
        b
        for b in range(robot.model.nbody)
        if not robot.model.body(b).name.startswith("cable_mass_")
    ]
    np.testing.assert_array_equal(rebuilt.body_mass[bodies], robot.model.body_mass[bodies])
    np.testing.assert_array_equal(rebuilt.opt.gravity, robot.model.opt.gravity)
    assert rebuilt.opt.timestep == robot.model.opt.timestep
    assert rebuilt.opt.integrator == robot.model.opt.integrator
