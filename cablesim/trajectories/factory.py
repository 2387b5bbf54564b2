"""Trajectories from plain dictionaries, as written in scenario files.

A spec names its class in ``type`` and passes the constructor's arguments by name::

    {"type": "quintic_line", "start": [0, 0], "end": [0.3, 0.3], "duration": 1.0}

Positions are lists of 2 or 3 numbers [m]; an orientation is a number (yaw about z [rad]) or a
list of 4 numbers (quaternion [w, x, y, z]); times are in seconds.
"""

from __future__ import annotations

import inspect
from collections.abc import Mapping
from typing import Any

from cablesim.trajectories.base import Trajectory
from cablesim.trajectories.circle import QuinticCircle
from cablesim.trajectories.constant import Hold, Step
from cablesim.trajectories.figure_eight import FigureEight
from cablesim.trajectories.line import LSPB, QuinticLine
from cablesim.trajectories.spline import Spline
from cablesim.trajectories.waypoints import MultiWaypoint

__all__ = ["TRAJECTORY_TYPES", "trajectory_from_dict"]

#: ``type`` value → trajectory class
TRAJECTORY_TYPES: dict[str, type[Trajectory]] = {
    "hold": Hold,
    "step": Step,
    "quintic_line": QuinticLine,
    "quintic_circle": QuinticCircle,
    "lspb": LSPB,
    "multi_waypoint": MultiWaypoint,
    "spline": Spline,
    "figure_eight": FigureEight,
}


def _fields(cls: type[Trajectory]) -> tuple[list[str], set[str]]:
    """(all argument names, required ones) of ``cls``'s constructor."""
    params = list(inspect.signature(cls.__init__).parameters.values())[1:]
    return [p.name for p in params], {
        p.name for p in params if p.default is inspect.Parameter.empty
    }


def trajectory_from_dict(spec: Mapping[str, Any]) -> Trajectory:
    """Build the trajectory described by ``spec``.

    Raises ValueError naming the offending field for a missing or unknown ``type``, an unknown
    or missing field, or a value the constructor rejects.
    """
    if not isinstance(spec, Mapping):
        raise ValueError(f"a trajectory spec must be a mapping, got {type(spec).__name__}")
    if "type" not in spec:
        raise ValueError(
            f"trajectory spec: missing field 'type' (one of {sorted(TRAJECTORY_TYPES)})"
        )
    kind = spec["type"]
    cls = TRAJECTORY_TYPES.get(kind) if isinstance(kind, str) else None
    if cls is None:
        raise ValueError(
            f"trajectory spec: field 'type' must be one of {sorted(TRAJECTORY_TYPES)}, got {kind!r}"
        )
    names, required = _fields(cls)
    args = {key: value for key, value in spec.items() if key != "type"}
    for key in args:
        if key not in names:
            raise ValueError(
                f"trajectory spec {kind!r}: unknown field {key!r}; expected some of {names}"
            )
    for key in names:
        if key in required and key not in args:
            raise ValueError(f"trajectory spec {kind!r}: missing field {key!r}")
    try:
        return cls(**args)
    except (TypeError, ValueError) as err:
        raise ValueError(f"trajectory spec {kind!r}: {err}") from err
