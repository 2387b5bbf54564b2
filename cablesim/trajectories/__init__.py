"""Reference trajectories for cable robot controllers.

Every trajectory has ``evaluate(t) -> TrajectoryPoint`` (position, velocity, acceleration,
orientation quaternion [w, x, y, z], world-frame angular velocity and acceleration, and the yaw
angle of planar robots), ``evaluate_many(times) -> TrajectoryPoints`` (the same at n instants,
each field stacked along a first axis), a start time ``t0`` [s] and a ``duration`` [s]; it
holds its first point before ``t0`` and its final point from ``t0 + duration`` on.
:meth:`TrajectoryPoint.task_position` and its rates give the task vector of a robot kind
("planar" (x, y, φ), "planar_translational" (x, y), "spatial" (x, y, z) with (v, ω) rates),
matching :class:`cablesim.state.RobotState`.
"""

from cablesim.trajectories.base import Trajectory
from cablesim.trajectories.circle import QuinticCircle
from cablesim.trajectories.constant import Hold, Step
from cablesim.trajectories.factory import TRAJECTORY_TYPES, trajectory_from_dict
from cablesim.trajectories.figure_eight import FigureEight
from cablesim.trajectories.line import LSPB, QuinticLine, StraightLine
from cablesim.trajectories.point import TASK_KINDS, TrajectoryPoint, TrajectoryPoints
from cablesim.trajectories.rotation import FixedAxisRotation, quat_conjugate, quat_multiply
from cablesim.trajectories.spline import Spline
from cablesim.trajectories.time_law import LSPBTimeLaw, QuinticTimeLaw, TimeLaw
from cablesim.trajectories.waypoints import MultiWaypoint

__all__ = [
    "LSPB",
    "TASK_KINDS",
    "TRAJECTORY_TYPES",
    "FigureEight",
    "FixedAxisRotation",
    "Hold",
    "LSPBTimeLaw",
    "MultiWaypoint",
    "QuinticCircle",
    "QuinticLine",
    "QuinticTimeLaw",
    "Spline",
    "Step",
    "StraightLine",
    "TimeLaw",
    "Trajectory",
    "TrajectoryPoint",
    "TrajectoryPoints",
    "quat_conjugate",
    "quat_multiply",
    "trajectory_from_dict",
]
