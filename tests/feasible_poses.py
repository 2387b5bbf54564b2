"""Seeded random wrench-feasible poses of a robot, for the tests that check its structure matrix
away from home.

A pose is drawn uniformly in a box around the home pose (each position axis ± ``BOX_FRACTION`` of
the frame's extent, :func:`cablesim.workspace.compute.frame_bounds`; spatial platforms turned
by up to ``MAX_TURN`` about a random axis, planar ones by up to ``MAX_TURN`` in yaw), the robot is
put there through ``Robot.set_task_state`` and the pose is kept when the workspace module's
feasibility test (:class:`cablesim.workspace.FeasibilityChecker`, on the robot's own structure
matrix at the pose) finds tensions within the limits that hold the platform's weight.
"""

from __future__ import annotations

from pathlib import Path
from typing import NamedTuple

import mujoco
import numpy as np

from cablesim.robot import Robot
from cablesim.robots import load_description
from cablesim.workspace import (
    DEFAULT_T_MIN,
    FeasibilityChecker,
    WorkspaceGeometry,
    default_tension_max,
    task_dynamics_mujoco,
)
from cablesim.workspace.compute import frame_bounds
from cablesim.workspace.geometry import GRID_DIM

__all__ = ["BOX_FRACTION", "MAX_TURN", "Pose", "feasible_poses", "set_pose", "tension_limits"]

REPO = Path(__file__).resolve().parents[1]
#: half-width of the box of positions around home, as a fraction of the frame's extent per axis:
#: a quarter reaches well into the workspace's edges (where cables grow long and steep) without
#: most draws falling outside it
BOX_FRACTION = 0.25
#: largest platform turn from home [rad] (≈ 11°): beyond it most platforms' coplanar attachments
#: leave the wrench-feasible workspace
MAX_TURN = 0.2
#: draws per wanted pose before the sampler gives up (the test then fails: too few poses)
TRIES_PER_POSE = 60


class Pose(NamedTuple):
    """A task pose as ``Robot.set_task_state`` takes it."""

    position: np.ndarray
    """task position: (x, y, z) [m], (x, y, φ) [m, m, rad] (1R2T) or (x, y) [m] (2T)"""
    quaternion: np.ndarray | None
    """[w, x, y, z] for spatial platforms, else None"""


def tension_limits(robot: Robot) -> tuple[np.ndarray, np.ndarray]:
    """(t_min, t_max) [N], shape (m,) each: an imported robot's description's limits (t_min at
    least the workspace's taut-cable default), else the workspace's defaults
    (``DEFAULT_T_MIN`` and the actuators' rating)."""
    path = REPO / "robots" / "imported" / f"{robot.name}.toml"
    if path.is_file():
        lo, hi = (np.asarray(v, dtype=float) for v in load_description(path).tension_bounds())
        return np.maximum(lo, DEFAULT_T_MIN), hi
    return np.full(robot.n_cables, DEFAULT_T_MIN), default_tension_max(robot)


def set_pose(robot: Robot, pose: Pose) -> None:
    """Put ``robot`` at ``pose`` at rest."""
    if pose.quaternion is not None:
        robot.set_task_state(pose.position, orientation=pose.quaternion)
    else:
        robot.set_task_state(pose.position)


def _turn(quat: np.ndarray, axis: np.ndarray, angle: float) -> np.ndarray:
    rot = np.zeros(4)
    mujoco.mju_axisAngle2Quat(rot, axis / np.linalg.norm(axis), angle)
    out = np.zeros(4)
    mujoco.mju_mulQuat(out, rot, quat)
    return out


def feasible_poses(robot: Robot, count: int, seed: int) -> list[Pose]:
    """``count`` seeded random wrench-feasible poses of ``robot`` (see the module docstring); the
    robot is left at the last one.

    Raises:
        AssertionError: fewer than ``count`` feasible poses in ``TRIES_PER_POSE · count`` draws.
    """
    rng = np.random.default_rng(seed)
    geometry = WorkspaceGeometry.from_robot(robot)  # resets to home
    home_x = robot.task_position().copy()
    home_q = robot.state().orientation.copy()
    d = GRID_DIM[robot.task]
    lo, hi = frame_bounds(geometry.anchors, d)
    half = BOX_FRACTION * (hi - lo)
    checker = FeasibilityChecker(robot.n_cables, robot.n_dof, *tension_limits(robot))
    platform = robot.model.body("platform").id
    out: list[Pose] = []
    for _ in range(TRIES_PER_POSE * count):
        x = home_x.copy()
        x[:d] += rng.uniform(-half, half)
        quat = None
        if robot.task == "spatial":
            quat = _turn(home_q, rng.normal(size=3), float(rng.uniform(0.0, MAX_TURN)))
        elif robot.task == "planar":
            x[2] += rng.uniform(-MAX_TURN, MAX_TURN)
        pose = Pose(x, quat)
        robot.reset("home")
        try:
            if geometry.passive:  # the weight as the passive mechanism carries it there
                _, gravity = task_dynamics_mujoco(robot, x, quat)
            else:
                set_pose(robot, pose)
                rotation = robot.data.xmat[platform].reshape(3, 3)
                _, gravity = geometry.task_dynamics(rotation)
        except ValueError:  # a passive mechanism or the inverse kinematics cannot reach it
            continue
        W = robot.structure_matrix()
        if checker.feasible(W[None], -gravity[None, None])[0]:
            out.append(pose)
            if len(out) == count:
                return out
    raise AssertionError(
        f"{robot.name}: only {len(out)} of {count} wrench-feasible poses in "
        f"{TRIES_PER_POSE * count} draws around home"
    )
