"""The wrench-feasible workspace of a cable robot on a position grid.

A pose is wrench-feasible when tensions within [t_min, t_max] produce every wrench the platform
needs there: for each task acceleration a of the given set (at rest) and each external wrench f
of the given set, W t = M a − g − f, with M the task-space inertia and g the gravity wrench
(``external_wrenches`` are applied *to* the platform by its surroundings, like its weight). With
no set given the requirement is static equilibrium, W t = −g. The sets are taken as the vertices
of polytopes: feasibility for every combination of vertices is feasibility for the whole
(Minkowski-summed) polytope, since the producible wrenches form a convex set.
"""

from __future__ import annotations

import time
from collections.abc import Sequence

import mujoco
import numpy as np
from numpy.typing import ArrayLike

from cablesim.robot import Robot
from cablesim.tasks import TASKS
from cablesim.workspace.feasibility import FeasibilityChecker, FeasibilityStats
from cablesim.workspace.geometry import (
    GRID_DIM,
    WorkspaceGeometry,
    structure_matrices,
    task_dynamics_mujoco,
)
from cablesim.workspace.result import WorkspaceResult

__all__ = [
    "CHUNK",
    "DEFAULT_GRID",
    "DEFAULT_T_MIN",
    "default_tension_max",
    "frame_bounds",
    "grid_points",
    "wrench_feasible_workspace",
]

#: points per axis when ``grid`` is not given: planar, spatial
DEFAULT_GRID = {2: 41, 3: 21}
#: default lower tension bound [N]: a small pretension that keeps every cable taut (a taut-cable
#: model means nothing at zero tension); pass the robot's own value where known
DEFAULT_T_MIN = 1.0
#: poses per vectorised batch: keeps the (poses × subsets) temporaries in cache (measured: 1024
#: runs ~2× faster per pose than 8000 at once on the 8-cable robot)
CHUNK = 1024


def default_tension_max(robot: Robot) -> np.ndarray:
    """The cable tension rating [N], shape (m,), from the actuators' ``ctrlrange``.

    ``force``: the tension limit itself; pulley drives: τ_max/r (the static tension the motor
    torque limit holds; the pulley's own inertia and friction take nothing at rest); unlimited
    actuators (the ``elastic_winch`` robot): inf.
    """
    model = robot.model
    prefix = robot.drive.actuator_prefix
    out = np.full(robot.n_cables, np.inf)
    for i in range(robot.n_cables):
        act = model.actuator(f"{prefix}{i + 1}")
        if not model.actuator_ctrllimited[act.id]:
            continue
        hi = float(np.max(np.abs(act.ctrlrange)))
        gear = abs(float(act.gear[0]))
        # force actuators: ctrl is the tension (gear −1); motors: ctrl is the torque and the
        # tendon/slide force is gear·ctrl = τ/r
        out[i] = hi * gear
    return out


def frame_bounds(anchors: np.ndarray, d: int) -> tuple[np.ndarray, np.ndarray]:
    """(low, high) corners [m], shape (d,) each, of the frame the anchors (m, 3) [m] span: their
    bounding box over the first ``d`` axes. A suspended robot has every anchor at (about) one
    height, which would make the box flat: an axis under 1 % of the largest extent runs to the
    world's origin plane (the floor) instead."""
    lo = np.asarray(anchors, dtype=float).min(axis=0)[:d]
    hi = np.asarray(anchors, dtype=float).max(axis=0)[:d]
    flat = (hi - lo) < 0.01 * float(np.max(hi - lo))
    return np.where(flat, np.minimum(lo, 0.0), lo), np.where(flat, np.maximum(hi, 0.0), hi)


def grid_points(
    geometry: WorkspaceGeometry,
    grid: int | Sequence[ArrayLike] | ArrayLike | None,
    bounds: Sequence[tuple[float, float]] | None = None,
) -> tuple[np.ndarray, tuple[np.ndarray, ...] | None]:
    """Grid points (P, d) [m] and their axes (or None for an explicit list of points).

    ``grid``: N points per axis at the cell centres of ``bounds`` (default: the anchors'
    bounding box, so no point sits on an anchor; a flat axis, every anchor at one height, runs
    to the origin plane); a sequence (list/tuple) of d axes; or a numpy
    array of points, shape (P, d). d = 2 (x, y) for planar robots, 3 for spatial ones.
    """
    d = GRID_DIM[geometry.task]
    if isinstance(grid, np.ndarray) and grid.ndim == 2:
        if grid.shape[1] != d:
            raise ValueError(f"{geometry.name}: grid points must have {d} coordinates")
        return np.asarray(grid, dtype=float), None
    if grid is not None and not isinstance(grid, int | np.integer):
        axes = tuple(np.asarray(a, dtype=float).ravel() for a in grid)  # type: ignore[union-attr]
        if len(axes) != d:
            raise ValueError(f"{geometry.name}: give {d} grid axes, got {len(axes)}")
    else:
        count = DEFAULT_GRID[d] if grid is None else int(grid)
        if count < 1:
            raise ValueError(f"grid must be ≥ 1 point per axis, got {count}")
        if bounds is None:
            lo, hi = frame_bounds(geometry.anchors, d)
            bounds = list(zip(lo, hi, strict=True))
        if len(bounds) != d:
            raise ValueError(f"{geometry.name}: give {d} (low, high) bounds, got {len(bounds)}")
        axes = tuple(lo + (np.arange(count) + 0.5) * (hi - lo) / count for lo, hi in bounds)
    mesh = np.meshgrid(*axes, indexing="ij")
    return np.stack([m.ravel() for m in mesh], axis=1), axes


def _vectors(values: ArrayLike | None, n: int, name: str) -> np.ndarray:
    if values is None:
        return np.zeros((0, n))
    arr = np.atleast_2d(np.asarray(values, dtype=float))
    if arr.shape[1] != n or not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite vectors of {n} task components, got {arr.shape}")
    return arr


def _required_wrenches(
    mass_matrix: np.ndarray, gravity: np.ndarray, accelerations: np.ndarray, external: np.ndarray
) -> np.ndarray:
    """All M a − g − f, shape (max(J,1)·max(K,1), n)."""
    n = gravity.shape[-1]
    acc = accelerations if len(accelerations) else np.zeros((1, n))
    ext = external if len(external) else np.zeros((1, n))
    inertial = acc @ mass_matrix.T  # (J, n)
    return (inertial[:, None, :] - gravity - ext[None, :, :]).reshape(-1, n)


def wrench_feasible_workspace(
    robot: str | Robot,
    grid: int | Sequence[ArrayLike] | ArrayLike | None = None,
    orientations: Sequence[Sequence[float]] | None = None,
    t_min: float | ArrayLike = DEFAULT_T_MIN,
    t_max: float | ArrayLike | None = None,
    external_wrenches: ArrayLike | None = None,
    accelerations: ArrayLike | None = None,
    gravity: bool = True,
    bounds: Sequence[tuple[float, float]] | None = None,
    method: str = "auto",
) -> WorkspaceResult:
    """The wrench-feasible workspace of ``robot`` over a position grid.

    Args:
        robot: a shipped robot's name or MJCF path (loaded with massless cables), or a
            :class:`~cablesim.robot.Robot`.
        grid: points per axis, the axes, or an (P, d) array of points (see :func:`grid_points`).
        orientations: slices (rx, ry, rz) [deg], R = Rz(rz)·Ry(ry)·Rx(rx); planar robots take
            (0, 0, φ); default one slice at (0, 0, 0).
        t_min, t_max: tension bounds [N], scalars or shape (m,); ``t_max=None`` takes the
            actuators' rating (:func:`default_tension_max`).
        external_wrenches: wrenches applied to the platform [N, N·m] about ``platform_center``,
            world frame, shape (K, n) — each must be sustained.
        accelerations: task accelerations at rest [m/s², rad/s²], shape (J, n) — each must be
            reachable (the dynamic workspace).
        gravity: include the platform's weight (the model's gravity vector).
        bounds: (low, high) [m] per grid axis when ``grid`` is a count.
        method: "auto", "vectorised" or "lp" (see :class:`FeasibilityChecker`).

    Returns:
        a :class:`WorkspaceResult`.
    """
    start = time.perf_counter()
    if not isinstance(robot, Robot):
        robot = Robot.load(robot, {"cable_inertia": False})
    geometry = WorkspaceGeometry.from_robot(robot)
    n, m = geometry.n_dof, geometry.n_cables
    hi = default_tension_max(robot) if t_max is None else t_max
    checker = FeasibilityChecker(m, n, t_min, hi)
    points, axes = grid_points(geometry, grid, bounds)
    slices = np.array([(0.0, 0.0, 0.0)] if orientations is None else orientations, dtype=float)
    if slices.ndim != 2 or slices.shape[1] != 3:
        raise ValueError(f"orientations must be (rx, ry, rz) triples in degrees, got {slices}")
    acc = _vectors(accelerations, n, "accelerations")
    ext = _vectors(external_wrenches, n, "external_wrenches")

    positions = np.zeros((len(points), 3))
    positions[:, : points.shape[1]] = points
    if points.shape[1] == 2:
        positions[:, 2] = robot.data.site("platform_center").xpos[2]

    margins = np.empty((len(slices), len(points)))
    stats = FeasibilityStats()
    timing = {"structure_matrices": 0.0, "dynamics": 0.0, "feasibility": 0.0}
    for s, rpy in enumerate(slices):
        rotation = geometry.platform_rotation(rpy)
        t0 = time.perf_counter()
        wrenches = _pose_wrenches(robot, geometry, positions, rpy, rotation, acc, ext, gravity)
        timing["dynamics"] += time.perf_counter() - t0
        for c0 in range(0, len(points), CHUNK):
            t1 = time.perf_counter()
            W, _ = structure_matrices(geometry, positions[c0 : c0 + CHUNK], rotation)
            t2 = time.perf_counter()
            w = wrenches if wrenches.ndim == 2 else wrenches[c0 : c0 + CHUNK]
            margins[s, c0 : c0 + CHUNK] = checker.margins(W, w, stats, method)
            t3 = time.perf_counter()
            timing["structure_matrices"] += t2 - t1
            timing["feasibility"] += t3 - t2
    timing["total"] = time.perf_counter() - start
    n_poses = max(1, margins.size)
    timing["us_per_pose"] = 1e6 * (timing["structure_matrices"] + timing["feasibility"]) / n_poses
    from cablesim.control.tension_solution import BOUND_TOL

    return WorkspaceResult(
        robot=geometry.name,
        task=geometry.task,
        points=points,
        axes=axes,
        orientations=slices,
        feasible=margins >= -BOUND_TOL,
        margin=margins,
        t_min=checker.t_min,
        t_max=checker.t_max,
        anchors=geometry.anchors,
        gravity=gravity,
        accelerations=acc,
        external_wrenches=ext,
        timing=timing,
        stats=stats,
    )


def _pose_wrenches(
    robot: Robot,
    geometry: WorkspaceGeometry,
    positions: np.ndarray,
    rpy: np.ndarray,
    rotation: np.ndarray,
    acc: np.ndarray,
    ext: np.ndarray,
    gravity: bool,
) -> np.ndarray:
    """Required cable wrenches: shape (K, n) shared by the slice, or (P, K, n) per pose where a
    passive mechanism makes M and g depend on the position (NaN where it cannot reach)."""
    n = geometry.n_dof
    if not geometry.passive:
        mass_matrix, g = geometry.task_dynamics(rotation)
        return _required_wrenches(mass_matrix, g if gravity else np.zeros(n), acc, ext)
    if not len(acc) and not gravity:
        return _required_wrenches(np.zeros((n, n)), np.zeros(n), acc, ext)
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, rotation.ravel())
    out = np.full((len(positions), max(len(acc), 1) * max(len(ext), 1), n), np.nan)
    for p, pos in enumerate(positions):
        # start the inverse kinematics from the home configuration at every point: from the
        # previous point it can stall near a singular configuration or switch branches
        robot.reset()
        try:
            mass_matrix, g = task_dynamics_mujoco(
                robot,
                geometry.task_coordinates(pos, rpy),
                quat if TASKS[geometry.task].free_rotation else None,
            )
        except ValueError:  # the passive mechanism cannot reach this point
            continue
        out[p] = _required_wrenches(mass_matrix, g if gravity else np.zeros(n), acc, ext)
    robot.reset()
    return out
