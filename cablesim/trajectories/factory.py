"""Trajectories from plain dictionaries, as written in scenario files.

A spec names its type in ``type`` and passes the factory's arguments by name::

    {"type": "quintic_line", "start": [0, 0], "end": [0.3, 0.3], "duration": 1.0}

Every type is one :func:`~cablesim.plugins.register_trajectory` entry: its name, the pydantic
model of its table (types, shapes, units, ranges), its class (or a factory) and optionally its
compiled kernel builder. The built-ins are registered below; a new trajectory module registers
itself the same way (see ``docs/extending.md``).

Positions are lists of 2 or 3 numbers [m]; an orientation is a number (yaw about z [rad]) or a
list of 4 numbers (quaternion [w, x, y, z]); times are in seconds.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from typing import Any

from pydantic import ValidationError

from cablesim.plugins import PluginError, TrajectoryEntry, register_trajectory, trajectories
from cablesim.trajectories.base import Trajectory

__all__ = [
    "TRAJECTORY_TYPES",
    "TrajectorySpecError",
    "trajectory_entry",
    "trajectory_from_dict",
    "validate_trajectory",
]

_KERNEL = "cablesim.compiled.trajectories:compile_trajectory"

register_trajectory(
    "hold",
    config="cablesim.trajectories.constant:HoldConfig",
    factory="cablesim.trajectories.constant:Hold",
    kernel=_KERNEL,
    summary="one pose at rest",
)
register_trajectory(
    "step",
    config="cablesim.trajectories.constant:StepConfig",
    factory="cablesim.trajectories.constant:Step",
    kernel=_KERNEL,
    summary="a jump from one pose to another at t_step",
)
register_trajectory(
    "quintic_line",
    config="cablesim.trajectories.line:QuinticLineConfig",
    factory="cablesim.trajectories.line:QuinticLine",
    kernel=_KERNEL,
    summary="a straight line with the quintic time law",
)
register_trajectory(
    "quintic_circle",
    config="cablesim.trajectories.circle:QuinticCircleConfig",
    factory="cablesim.trajectories.circle:QuinticCircle",
    kernel=_KERNEL,
    summary="a circle with the quintic law on the polar angle",
)
register_trajectory(
    "lspb",
    config="cablesim.trajectories.line:LSPBConfig",
    factory="cablesim.trajectories.line:LSPB",
    kernel=_KERNEL,
    summary="a straight line with parabolic blends",
)
register_trajectory(
    "multi_waypoint",
    config="cablesim.trajectories.waypoints:MultiWaypointConfig",
    factory="cablesim.trajectories.waypoints:MultiWaypoint",
    kernel=_KERNEL,
    summary="rest-to-rest segments through waypoints",
)
register_trajectory(
    "spline",
    config="cablesim.trajectories.spline:SplineConfig",
    factory="cablesim.trajectories.spline:Spline",
    kernel=_KERNEL,
    summary="a minimum-jerk spline through waypoints (C⁴), times given or from a speed limit",
)
register_trajectory(
    "figure_eight",
    config="cablesim.trajectories.figure_eight:FigureEightConfig",
    factory="cablesim.trajectories.figure_eight:FigureEight",
    kernel=_KERNEL,
    summary="a figure-eight (lemniscate of Gerono) from rest to rest",
)


class TrajectorySpecError(ValueError):
    """A trajectory spec fails validation.

    Attributes:
        issues: ``(field path inside the table, reason)`` per problem; the path is empty for a
            problem of the whole table.
    """

    def __init__(self, kind: Any, issues: list[tuple[tuple[Any, ...], str]]) -> None:
        self.issues = issues
        where = f"trajectory spec {kind!r}" if isinstance(kind, str) else "trajectory spec"
        parts = [
            f"field {'.'.join(str(p) for p in path)!r}: {reason}" if path else reason
            for path, reason in issues
        ]
        super().__init__(f"{where}: " + "; ".join(parts))


class _Types(Mapping[str, type[Trajectory]]):
    """Read-only mapping ``type`` value → trajectory class (or factory) of every registered
    trajectory, imported on first access."""

    def __getitem__(self, name: str) -> type[Trajectory]:
        if name not in trajectories:
            raise KeyError(name)
        return trajectories.get(name).build  # type: ignore[return-value]

    def __iter__(self) -> Iterator[str]:
        return iter(trajectories)

    def __len__(self) -> int:
        return len(trajectories)

    def __contains__(self, name: object) -> bool:
        return name in trajectories


#: ``type`` value → trajectory class
TRAJECTORY_TYPES: Mapping[str, type[Trajectory]] = _Types()


def trajectory_entry(spec: Mapping[str, Any]) -> TrajectoryEntry:
    """The registry entry a spec's ``type`` names.

    Raises:
        TrajectorySpecError: ``type`` is missing or names no registered trajectory.
    """
    if "type" not in spec:
        raise TrajectorySpecError(
            None, [(("type",), f"missing required field; {trajectories.known()}")]
        )
    kind = spec["type"]
    if not isinstance(kind, str) or kind not in trajectories:
        raise TrajectorySpecError(
            None, [(("type",), f"unknown trajectory {kind!r}; {trajectories.known()}")]
        )
    return trajectories.get(kind)


def validate_trajectory(spec: Mapping[str, Any]) -> tuple[TrajectoryEntry, Any]:
    """(entry, validated config model) of a spec.

    Raises:
        TrajectorySpecError: every problem, each with its field path (pydantic's messages).
    """
    if not isinstance(spec, Mapping):
        raise TrajectorySpecError(
            None, [((), f"a trajectory spec must be a table, got {type(spec).__name__}")]
        )
    entry = trajectory_entry(spec)
    model = entry.config_model
    try:
        return entry, model.model_validate(dict(spec))
    except ValidationError as err:
        from cablesim.scenario.issues import _reason

        issues = [
            (tuple(e["loc"]), _reason(e, model, tuple(e["loc"])))
            for e in err.errors(include_url=False)
        ]
        raise TrajectorySpecError(spec["type"], issues) from None


def trajectory_from_dict(spec: Mapping[str, Any]) -> Trajectory:
    """Build the trajectory described by ``spec``.

    Raises:
        ValueError (a :class:`TrajectorySpecError` for a field the config model rejects) naming
        the offending field: a missing or unknown ``type``, an unknown or missing field, a value
        of the wrong type, shape or range, or a value the constructor rejects.
        PluginError: the trajectory's module cannot be imported.
    """
    entry, config = validate_trajectory(spec)
    fields = config.factory_arguments() if hasattr(config, "factory_arguments") else {}
    if not hasattr(config, "factory_arguments"):
        fields = config.model_dump(exclude_unset=True, exclude={"type"})
    try:
        return entry.make(fields)
    except PluginError:
        raise
    except (TypeError, ValueError) as err:
        raise ValueError(f"trajectory spec {entry.name!r}: {err}") from err
