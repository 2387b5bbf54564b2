"""The reference a trajectory gives at one instant (:class:`TrajectoryPoint`) or at many
(:class:`TrajectoryPoints`): position, orientation and their derivatives."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from cablesim.tasks import TASKS, TaskKind, task_kind

__all__ = ["TASK_KINDS", "TrajectoryPoint", "TrajectoryPoints"]

#: task-space kinds of docs/robot-conventions.md (``cablesim_task``, :mod:`cablesim.tasks`)
TASK_KINDS = tuple(TASKS)


@dataclass(slots=True)
class TrajectoryPoint:
    """Reference pose at time ``t`` and its first two time derivatives.

    ``d`` is the dimension of the position: 2 for planar robots, 3 for spatial ones. Angular
    quantities are always three-dimensional and expressed in the world frame; planar robots rotate
    about world z. Trajectories without a rotation give the fixed orientation and zero rates.

    The arrays may be shared between points (constant parts are precomputed once and marked
    read-only): treat a point as immutable and copy an array before changing it.
    """

    t: float
    """time [s]"""
    position: np.ndarray
    """reference point [m], shape (d,)"""
    velocity: np.ndarray
    """[m/s], shape (d,)"""
    acceleration: np.ndarray
    """[m/s²], shape (d,)"""
    orientation: np.ndarray
    """unit quaternion [w, x, y, z], shape (4,); equal rotations may differ in sign"""
    angular_velocity: np.ndarray
    """world frame [rad/s], shape (3,)"""
    angular_acceleration: np.ndarray
    """world frame [rad/s²], shape (3,)"""
    yaw: float
    """rotation angle about world z [rad], continuous (not wrapped) along the trajectory; NaN when
    the orientation is not a pure rotation about z"""

    @property
    def yaw_rate(self) -> float:
        """dφ/dt = ω_z [rad/s]."""
        return float(self.angular_velocity[2])

    @property
    def yaw_acceleration(self) -> float:
        """d²φ/dt² = α_z [rad/s²]."""
        return float(self.angular_acceleration[2])

    def task_position(self, kind: str) -> np.ndarray:
        """Task coordinates as in :attr:`cablesim.state.RobotState.task_position`.

        ``planar``: (x, y, φ) [m, m, rad], shape (3,); ``planar_translational``: (x, y) [m],
        shape (2,); ``spatial``: (x, y, z) [m], shape (3,) (orientation in :attr:`orientation`);
        ``spatial_translational``: (x, y, z) [m], shape (3,).
        """
        return _check_kind(self, kind).reference_position(self.position, self.yaw)

    def task_velocity(self, kind: str) -> np.ndarray:
        """Task velocity as in :attr:`cablesim.state.RobotState.task_velocity`.

        ``planar``: (ẋ, ẏ, φ̇), shape (3,); ``planar_translational``: (ẋ, ẏ), shape (2,);
        ``spatial``: (v [m/s], ω [rad/s]), world frame, shape (6,); ``spatial_translational``:
        (ẋ, ẏ, ż), shape (3,).
        """
        return _check_kind(self, kind).reference_rate(self.velocity, self.angular_velocity)

    def task_acceleration(self, kind: str) -> np.ndarray:
        """Time derivative of :meth:`task_velocity`: ``planar`` (ẍ, ÿ, φ̈), shape (3,);
        ``planar_translational`` (ẍ, ÿ), shape (2,); ``spatial`` (a [m/s²], α [rad/s²]), shape (6,);
        ``spatial_translational`` (ẍ, ÿ, z̈), shape (3,).
        """
        return _check_kind(self, kind).reference_rate(self.acceleration, self.angular_acceleration)


@dataclass(slots=True)
class TrajectoryPoints:
    """The reference at n instants: the fields of :class:`TrajectoryPoint`, stacked along a
    first axis of length n (``Trajectory.evaluate_many``). Units as there; ``d`` the dimension
    of the position. The arrays may be shared or read-only: copy one before changing it."""

    t: np.ndarray
    """times [s], shape (n,)"""
    position: np.ndarray
    """[m], shape (n, d)"""
    velocity: np.ndarray
    """[m/s], shape (n, d)"""
    acceleration: np.ndarray
    """[m/s²], shape (n, d)"""
    orientation: np.ndarray
    """unit quaternions [w, x, y, z], shape (n, 4)"""
    angular_velocity: np.ndarray
    """world frame [rad/s], shape (n, 3)"""
    angular_acceleration: np.ndarray
    """world frame [rad/s²], shape (n, 3)"""
    yaw: np.ndarray
    """[rad], shape (n,); NaN where the orientation is not a rotation about z"""

    def __len__(self) -> int:
        return int(self.t.shape[0])

    def point(self, i: int) -> TrajectoryPoint:
        """The reference at the ``i``-th instant (views of these arrays)."""
        return TrajectoryPoint(
            float(self.t[i]),
            self.position[i],
            self.velocity[i],
            self.acceleration[i],
            self.orientation[i],
            self.angular_velocity[i],
            self.angular_acceleration[i],
            float(self.yaw[i]),
        )

    @classmethod
    def stack(cls, points: Sequence[TrajectoryPoint], dim: int) -> TrajectoryPoints:
        """The points, in order, as one batch; ``dim``: d (the shape of an empty batch)."""
        n = len(points)

        def rows(name: str, width: int) -> np.ndarray:
            values = [getattr(p, name) for p in points]
            return np.array(values, dtype=float).reshape(n, width)

        return cls(
            t=np.array([p.t for p in points], dtype=float).reshape(n),
            position=rows("position", dim),
            velocity=rows("velocity", dim),
            acceleration=rows("acceleration", dim),
            orientation=rows("orientation", 4),
            angular_velocity=rows("angular_velocity", 3),
            angular_acceleration=rows("angular_acceleration", 3),
            yaw=np.array([p.yaw for p in points], dtype=float).reshape(n),
        )

    @classmethod
    def constant(cls, times: np.ndarray, point: TrajectoryPoint) -> TrajectoryPoints:
        """``point`` at every time of ``times`` (n,) [s] (its pose, rates and yaw)."""
        n = times.shape[0]

        def rows(value: np.ndarray) -> np.ndarray:
            return np.tile(np.asarray(value, dtype=float), (n, 1))

        return cls(
            t=times,
            position=rows(point.position),
            velocity=rows(point.velocity),
            acceleration=rows(point.acceleration),
            orientation=rows(point.orientation),
            angular_velocity=rows(point.angular_velocity),
            angular_acceleration=rows(point.angular_acceleration),
            yaw=np.full(n, float(point.yaw)),
        )


def _check_kind(point: TrajectoryPoint, kind: str) -> TaskKind:
    """The task kind ``kind``, once ``point`` is known to be expressible in it.

    Raises:
        ValueError: an unknown kind, a trajectory of the wrong dimension, or (planar) an
            orientation that is not a turn about z.
    """
    task = task_kind(kind)
    d = point.position.shape[0]
    if d != task.dim:
        raise ValueError(f"task kind {kind!r} needs a {task.dim}-D trajectory, this one has d={d}")
    if task.planar and task.rotates and np.isnan(point.yaw):
        raise ValueError(
            f"task kind {kind!r} needs an orientation that rotates about z only; "
            "this trajectory's orientation has no yaw angle"
        )
    return task
