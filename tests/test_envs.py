"""dm_control environments: spec conformance under a seeded random policy, the physics'
accessors against cablesim.Robot, a holding policy, and the reward's scale."""

from __future__ import annotations

import numpy as np
import pytest
from dm_env import StepType

from cablesim import envs
from cablesim.control import solve_tensions
from cablesim.envs import CablePhysics
from cablesim.robot import Robot

# Accessors of CablePhysics and cablesim.Robot compute the same quantities from the same MuJoCo
# state by different code paths (named dm_control views vs. cached ids): rounding only.
ACCESSOR_TOL = 1e-9
# Static balance through RK4 at 1 ms: the solver's residual (≤ 1e-6 N) accelerates 5 kg by
# ≤ 2e-7 m/s², i.e. ≤ 1e-6 m drift over 2 s — far inside the reward's 1 cm full-reward bound.
HOLD_DRIFT = 1e-5


@pytest.mark.parametrize(("robot", "task"), envs.ALL_TASKS)
def test_random_policy_rollout_conforms(robot: str, task: str) -> None:
    env = envs.load(robot, task, random=7)
    obs_spec, act_spec = env.observation_spec(), env.action_spec()
    assert set(obs_spec) == {
        "position",
        "velocity",
        "cable_lengths",
        "tensions",
        "min_tension",
        "slack",
        "reference",
        # the pose's rotation: spatial robots observe both orientations, planar ones the
        # reference's yaw (the platform's is the position's third entry)
        *(
            ("orientation", "reference_orientation")
            if robot == "kntu_cdrpm"
            else ("reference_yaw",)
            if robot == "planar_elastic"
            else ()
        ),
    }
    m = act_spec.shape[0]
    assert obs_spec["tensions"].shape == obs_spec["cable_lengths"].shape == (m,)
    assert np.all(np.isfinite(act_spec.minimum)) and np.all(np.isfinite(act_spec.maximum))
    rng = np.random.default_rng(7)
    timestep = env.reset()
    assert timestep.step_type == StepType.FIRST
    steps = 0
    while True:
        for key, spec in obs_spec.items():
            spec.validate(timestep.observation[key])
        if timestep.last():
            break
        timestep = env.step(rng.uniform(act_spec.minimum, act_spec.maximum))
        steps += 1
        assert 0.0 <= timestep.reward <= 1.0
        assert timestep.observation["slack"][0] == float(
            timestep.observation["tensions"].min() < envs.SLACK_TENSION
        )
    # the episode ends at the time limit (a truncation: discount 1)
    limit = envs.default_time_limit(robot, task)
    assert steps == round(limit / env.control_timestep())
    assert timestep.discount == 1.0
    assert env.physics.data.time == pytest.approx(limit, abs=1e-9)


def test_action_bounds() -> None:
    spec = envs.load("cddr_scara", "hold").action_spec()
    assert np.all(spec.minimum == -20.0) and np.all(spec.maximum == 20.0)  # paper 001 torque
    spec = envs.load("kntu_cdrpm", "hold").action_spec()
    assert np.all(spec.minimum == 0.0) and np.all(spec.maximum == 1000.0)  # ctrlrange
    spec = envs.load("planar_elastic", "hold").action_spec()
    assert np.all(spec.maximum == envs.TORQUE_BOUND)  # unlimited motors: documented bound
    with pytest.raises(KeyError):
        envs.load("planar_elastic", "figure_eight")


@pytest.mark.parametrize("name", ["cddr_scara", "planar_elastic", "kntu_cdrpm"])
def test_physics_accessors_equal_robot(name: str) -> None:
    robot = Robot.load(name, {"cable_inertia": False})
    physics = CablePhysics.from_robot(robot)
    rng = np.random.default_rng(3)
    point = robot.task_position() + rng.uniform(-0.05, 0.05, robot.task_position().shape)
    robot.set_task_state(point, velocity=rng.uniform(-0.2, 0.2, robot.n_dof))
    command = rng.uniform(1.0, 15.0, robot.n_cables)
    robot.set_command(command)
    robot.forward()
    physics.data.qpos[:] = robot.data.qpos
    physics.data.qvel[:] = robot.data.qvel
    physics.data.ctrl[:] = robot.data.ctrl
    physics.forward()
    np.testing.assert_allclose(physics.cable_lengths(), robot.cable_lengths(), atol=ACCESSOR_TOL)
    np.testing.assert_allclose(
        physics.cable_tensions(), robot.cable_tensions(), rtol=0, atol=ACCESSOR_TOL
    )
    np.testing.assert_allclose(physics.task_position(), robot.task_position(), atol=ACCESSOR_TOL)
    np.testing.assert_allclose(physics.task_velocity(), robot.task_velocity(), atol=ACCESSOR_TOL)
    np.testing.assert_allclose(physics.motor_commands(), command, atol=0)


def test_holding_policy_earns_full_reward() -> None:
    """kntu_cdrpm at home (the frame's centre): tensions with W t = −g, t in [10, 100] N, hold the
    platform in place, so the reward stays 1 and no cable is slack."""
    robot = Robot.load("kntu_cdrpm", {"cable_inertia": False})
    weight = robot.model.body("platform").mass[0] * robot.model.opt.gravity
    sol = solve_tensions(robot.structure_matrix(), -np.concatenate([weight, np.zeros(3)]), 10, 100)
    env = envs.load("kntu_cdrpm", "hold")
    timestep = env.reset()
    start = timestep.observation["position"].copy()
    rewards = []
    while not timestep.last():
        timestep = env.step(sol.tensions)
        rewards.append(timestep.reward)
        assert timestep.observation["slack"][0] == 0.0
        np.testing.assert_allclose(timestep.observation["tensions"], sol.tensions, atol=1e-12)
    assert min(rewards) == 1.0
    assert np.max(np.abs(timestep.observation["position"] - start)) < HOLD_DRIFT


def test_reward_scale() -> None:
    """1 within the bound; 0.1 (rewards.tolerance's value at the margin) one margin beyond."""
    env = envs.load("planar_elastic", "hold")
    env.reset()
    task, physics = env.task, env.physics
    assert task.get_reward(physics) == 1.0
    physics.named.data.qpos["platform_x"] += task.bound + task.margin
    physics.forward()
    assert task.get_reward(physics) == pytest.approx(0.1, abs=1e-9)
