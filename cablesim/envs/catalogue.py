"""Which tasks each robot has, and ``load(robot, task)``.

Every reference starts at the robot's ``home`` position, so an episode begins on the trajectory.
Sizes follow each robot's frame: cddr_scara's line and circle have paper 001's dimensions
(0.3 m diagonal in 1 s; radius 0.18 m in 2 s), the others are scaled to their frames. Every other
shipped robot (the imported ones) has the same three tasks, sized by :data:`GENERIC_FRACTION` of
its anchors' smallest horizontal span.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import lru_cache
from typing import Any

import numpy as np
from dm_control.rl import control

from cablesim.envs.tasks import make_environment
from cablesim.robot import Robot
from cablesim.trajectories import Hold, QuinticCircle, QuinticLine, Trajectory

__all__ = ["ALL_TASKS", "CONTROL_TIMESTEP", "default_time_limit", "load", "task_names"]

#: control period [s]: 10 physics steps of 1 ms, the command held over them
CONTROL_TIMESTEP = 0.01
#: time after the motion ends that an episode goes on [s] (settling)
SETTLE_TIME = 1.0
#: length of a "hold" episode [s]
HOLD_TIME = 2.0

# robot → task → (kind, size [m], duration [s]); size: line displacement per axis or radius
_TASKS: dict[str, dict[str, tuple[str, float, float]]] = {
    "cddr_scara": {
        "hold": ("hold", 0.0, 0.0),
        "line": ("line", 0.3, 1.0),
        "circle": ("circle", 0.18, 2.0),
    },
    "planar_elastic": {
        "hold": ("hold", 0.0, 0.0),
        "line": ("line", 1.0, 4.0),
        "circle": ("circle", 0.5, 6.0),
    },
    "kntu_cdrpm": {
        "hold": ("hold", 0.0, 0.0),
        "line": ("line", 0.2, 2.0),
        "circle": ("circle", 0.2, 3.0),
    },
}

#: robots without an entry above: the line moves this fraction of the anchors' smallest
#: horizontal span per axis (in 2 s), the circle has half of it as radius (in 3 s)
GENERIC_FRACTION = 0.05

#: (robot, task) pairs that ``load`` accepts
ALL_TASKS: tuple[tuple[str, str], ...] = tuple(
    (robot, task) for robot, tasks in _TASKS.items() for task in tasks
)


@lru_cache(maxsize=64)
def _tasks_of(robot: str) -> dict[str, tuple[str, float, float]]:
    """The task table of ``robot``: its own entry, or the generic one sized by its frame."""
    if robot in _TASKS:
        return _TASKS[robot]
    from cablesim.assets import available_robots

    if robot not in available_robots():
        raise KeyError(f"no environments for {robot!r}; robots: {available_robots()}")
    model = Robot.load(robot)
    anchors = np.array([model.data.site(f"anchor_{i}").xpos for i in range(1, model.n_cables + 1)])
    size = GENERIC_FRACTION * float(np.min(np.ptp(anchors[:, :2], axis=0)))
    return {
        "hold": ("hold", 0.0, 0.0),
        "line": ("line", size, 2.0),
        "circle": ("circle", 0.5 * size, 3.0),
    }


def task_names(robot: str) -> list[str]:
    """Tasks available for ``robot`` (any shipped robot)."""
    return list(_tasks_of(robot))


def default_time_limit(robot: str, task: str) -> float:
    """Episode length [s]: the motion plus SETTLE_TIME, or HOLD_TIME for "hold"."""
    if task not in task_names(robot):
        raise KeyError(f"{robot} has no task {task!r}; tasks: {task_names(robot)}")
    kind, _, duration = _tasks_of(robot)[task]
    return HOLD_TIME if kind == "hold" else duration + SETTLE_TIME


def _trajectory(start: np.ndarray, kind: str, size: float, duration: float) -> Trajectory:
    if kind == "hold":
        return Hold(start)
    if kind == "line":
        end = start.copy()
        end[:2] += size  # diagonal in the x-y plane, as paper 001's (0, 0) → (0.3, 0.3) m
        return QuinticLine(start, end, duration)
    center = start.copy()
    center[0] -= size  # the home point is the circle's start (polar angle 0)
    return QuinticCircle(center, size, 0.0, duration)


def load(
    robot: str,
    task: str,
    time_limit: float | None = None,
    random: int | np.random.RandomState | None = None,
    overrides: dict[str, Any] | None = None,
    environment_kwargs: dict[str, Any] | None = None,
) -> control.Environment:
    """The dm_control environment of ``robot`` (a shipped robot's name) doing ``task``.

    Args:
        time_limit: episode length [s]; default :func:`default_time_limit`.
        random: seed for the task's random state.
        overrides: ``cablesim.Overrides`` fields for the MJCF, e.g. ``{"payload_mass": 25}``
            (``cable_inertia`` is always off: the cables are massless here).
        environment_kwargs: passed to ``dm_control.rl.control.Environment``.
    """
    tasks = task_names(robot)
    if task not in tasks:
        raise KeyError(f"{robot} has no task {task!r}; tasks: {tasks}")
    kind, size, duration = _tasks_of(robot)[task]
    # cablesim's rod model of the cables' inertia is a hook that cablesim.Robot runs before each
    # of its own steps; dm_control steps MuJoCo directly, so these cables are massless
    model = Robot.load(robot, {**(overrides or {}), "cable_inertia": False})
    dim = model.task_kind.dim
    start = model.platform_position()[:dim]
    trajectory = _trajectory(start, kind, size, duration)
    if time_limit is None:
        time_limit = default_time_limit(robot, task)
    builder: Callable[..., control.Environment] = make_environment
    return builder(
        model,
        trajectory,
        time_limit=time_limit,
        control_timestep=CONTROL_TIMESTEP,
        random=random,
        **(environment_kwargs or {}),
    )
