"""Tracking tasks for cable robots: follow a cablesim reference trajectory, keep cables taut.

Reward per control step: ``rewards.tolerance`` of the distance between the platform's reference
point and the trajectory's, 1 within ``TRACKING_BOUND`` and falling off as a Gaussian over
``TRACKING_MARGIN`` (both scaled to the robot's size), so it lies in [0, 1]. The observation
carries the pose and the tension state: the task position and velocity, the reference point,
for spatial robots the platform's and the reference's orientation (unit quaternions [w, x, y, z]
with w ≥ 0), for planar robots the reference's yaw [rad] (the platform's is the position's third
entry), every cable's tension, the least of them, and a slack flag (1.0 when some cable is below
``SLACK_TENSION``).
"""

from __future__ import annotations

import collections
from typing import Any

import numpy as np
from dm_control.rl import control
from dm_control.suite import base
from dm_control.utils import rewards
from dm_env import specs

from cablesim.envs.physics import CablePhysics
from cablesim.robot import Robot
from cablesim.trajectories import Trajectory

__all__ = ["SLACK_TENSION", "TORQUE_BOUND", "CableTrackingTask"]

#: a cable below this tension [N] counts as slack in the observation: the tension solvers'
#: bound tolerance (1e-6 N), i.e. zero up to solver accuracy
SLACK_TENSION = 1e-6
#: action bound [N·m] for motors whose ``ctrlrange`` is unlimited (planar_elastic's winches):
#: about twice the largest holding torque at its home pose (54 N·m), so a policy can hold the
#: platform and move it, while a random policy stays within what the paper's winches deliver
TORQUE_BOUND = 100.0
#: distance [m] inside which the tracking reward is 1, as a fraction of the frame's size
TRACKING_BOUND = 0.002
#: distance [m] over which the reward falls to 0.1, as a fraction of the frame's size
TRACKING_MARGIN = 0.05


class CableTrackingTask(base.Task):
    """Follow ``trajectory`` with the platform's reference point; reset to the ``home`` pose.

    Args:
        robot: the cablesim robot the physics was built from (its ``home`` keyframe and frame
            size are used; it is not stepped).
        trajectory: reference from the platform's home position (dimension 2 for planar robots,
            3 for spatial ones).
        random: seed or ``numpy.random.RandomState`` (dm_control's convention).
    """

    def __init__(
        self,
        robot: Robot,
        trajectory: Trajectory,
        random: int | np.random.RandomState | None = None,
    ) -> None:
        super().__init__(random=random)
        self.trajectory = trajectory
        anchors = np.array(
            [robot.data.site(f"anchor_{i}").xpos for i in range(1, robot.n_cables + 1)]
        )
        size = float(np.max(np.ptp(anchors, axis=0)))
        self.bound = TRACKING_BOUND * size
        self.margin = TRACKING_MARGIN * size
        model = robot.model
        lo, hi = [], []
        for i in range(1, robot.n_cables + 1):
            act = model.actuator(f"{robot.drive.actuator_prefix}{i}")
            if model.actuator_ctrllimited[act.id]:
                lo.append(float(act.ctrlrange[0]))
                hi.append(float(act.ctrlrange[1]))
            else:
                lo.append(-TORQUE_BOUND)
                hi.append(TORQUE_BOUND)
        self._minimum, self._maximum = np.array(lo), np.array(hi)

    def action_spec(self, physics: CablePhysics) -> specs.BoundedArray:
        """Motor torques [N·m] (winch/pulley drives) or cable tensions [N] (force drive), shape
        (m,), bounded by the actuators' ``ctrlrange`` (or ±TORQUE_BOUND where unlimited)."""
        return specs.BoundedArray(
            shape=self._minimum.shape,
            dtype=float,
            minimum=self._minimum,
            maximum=self._maximum,
            name=",".join(physics.actuator_names),
        )

    def initialize_episode(self, physics: CablePhysics) -> None:
        """Reset to the ``home`` keyframe (state and holding command)."""
        with physics.reset_context():
            physics.reset(keyframe_id=0)

    def before_step(self, action: np.ndarray, physics: CablePhysics) -> None:
        action = np.clip(np.asarray(action, dtype=float), self._minimum, self._maximum)
        for name, value in zip(physics.actuator_names, action, strict=True):
            physics.named.data.ctrl[name] = value

    def reference(self, physics: CablePhysics) -> np.ndarray:
        """The trajectory's point at the current time [m], shape (2,) or (3,)."""
        return np.asarray(self.trajectory.evaluate(physics.data.time).position, dtype=float)

    def get_observation(self, physics: CablePhysics) -> collections.OrderedDict[str, Any]:
        tensions = physics.cable_tensions()
        obs: collections.OrderedDict[str, Any] = collections.OrderedDict()
        obs["position"] = physics.task_position()
        obs["velocity"] = physics.task_velocity()
        obs["cable_lengths"] = physics.cable_lengths()
        obs["tensions"] = tensions
        obs["min_tension"] = np.array([tensions.min()])
        obs["slack"] = np.array([float(tensions.min() < SLACK_TENSION)])
        obs["reference"] = self.reference(physics)
        task = physics.task_kind
        if task == "spatial":
            # the pose is position and orientation: both the platform's and the reference's
            obs["orientation"] = _canonical(physics.platform_quaternion())
            obs["reference_orientation"] = _canonical(self.reference_orientation(physics))
        elif task == "planar":
            # the platform's yaw is the third entry of "position"; the reference's comes apart
            obs["reference_yaw"] = np.array(
                [float(self.trajectory.evaluate(physics.data.time).yaw)]
            )
        return obs

    def reference_orientation(self, physics: CablePhysics) -> np.ndarray:
        """The trajectory's orientation at the current time, quaternion [w, x, y, z], (4,)."""
        point = self.trajectory.evaluate(physics.data.time)
        return np.asarray(point.orientation, dtype=float)

    def get_reward(self, physics: CablePhysics) -> float:
        distance = float(np.linalg.norm(physics.reference_point() - self.reference(physics)))
        return float(
            rewards.tolerance(
                distance, bounds=(0.0, self.bound), margin=self.margin, sigmoid="gaussian"
            )
        )


def _canonical(q: np.ndarray) -> np.ndarray:
    """Unit quaternion ``q`` [w, x, y, z] with w ≥ 0 (q and −q are the same rotation)."""
    q = np.asarray(q, dtype=float)
    return -q if q[0] < 0 else q.copy()


def make_environment(
    robot: Robot,
    trajectory: Trajectory,
    time_limit: float,
    control_timestep: float,
    random: int | np.random.RandomState | None = None,
    **environment_kwargs: Any,
) -> control.Environment:
    """A dm_control environment of ``robot`` tracking ``trajectory``."""
    physics = CablePhysics.from_robot(robot)
    task = CableTrackingTask(robot, trajectory, random=random)
    return control.Environment(
        physics,
        task,
        time_limit=time_limit,
        control_timestep=control_timestep,
        **environment_kwargs,
    )
