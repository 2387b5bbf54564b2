"""Piecewise-straight trajectories through waypoints, stopping at each one."""

from __future__ import annotations

import bisect
import dataclasses
import itertools
import math
from collections.abc import Sequence
from typing import Annotated, Any, Literal

import numpy as np
from numpy.typing import ArrayLike
from pydantic import Field, ValidationInfo, field_validator

from cablesim.trajectories.base import Trajectory, as_position, as_times, points_at
from cablesim.trajectories.fields import (
    OrientationField,
    Position,
    TrajectoryConfig,
    check_same_dimension,
)
from cablesim.trajectories.line import StraightLine
from cablesim.trajectories.point import TrajectoryPoint, TrajectoryPoints
from cablesim.trajectories.rotation import FixedAxisRotation, Orientation, as_quaternion, is_yaw
from cablesim.trajectories.time_law import LSPBTimeLaw, QuinticTimeLaw, TimeLaw, check_time

__all__ = ["SEGMENT_KINDS", "MultiWaypoint", "MultiWaypointConfig"]

#: time laws a segment can use
SEGMENT_KINDS = ("quintic", "lspb")
_FIELDS = tuple(f.name for f in dataclasses.fields(TrajectoryPoints))


class MultiWaypoint(Trajectory):
    """Straight segments between consecutive waypoints, each starting and ending at rest.

    Segment i runs from ``waypoints[i]`` at ``times[i]`` to ``waypoints[i+1]`` at ``times[i+1]``
    with its own time law, so the platform stops at every waypoint (zero velocity there). With
    ``segment="quintic"`` the acceleration is also zero at every waypoint, so position, velocity
    and acceleration are continuous throughout; with ``segment="lspb"`` each segment blends for
    ``blend_fraction`` of its duration and the acceleration jumps at the blends.

    Args:
        waypoints: positions [m], shape (k, d), k ≥ 2, d = 2 or 3.
        times: arrival times [s], shape (k,), strictly increasing; ``t0 = times[0]``.
        segment: "quintic" or "lspb".
        blend_fraction: t_b / segment duration for "lspb", 0 < f ≤ 0.5.
        orientations: None (identity throughout) or one orientation per waypoint. All yaw angles
            [rad]: the platform turns about z by each difference (unwrapped). Otherwise each is
            taken as a quaternion [w, x, y, z] and each segment turns the shorter way about the
            axis of its relative rotation.
    """

    def __init__(
        self,
        waypoints: ArrayLike,
        times: Sequence[float] | np.ndarray,
        segment: str = "quintic",
        blend_fraction: float = 0.25,
        orientations: Sequence[Orientation] | None = None,
    ) -> None:
        try:
            pts = [np.asarray(w, dtype=float) for w in waypoints]  # type: ignore[union-attr]
        except (TypeError, ValueError):
            raise ValueError(f"waypoints must be a list of positions, got {waypoints!r}") from None
        if len(pts) < 2:
            raise ValueError(f"waypoints needs at least 2 positions, got {len(pts)}")
        first = as_position(pts[0], "waypoints[0]")
        self.dim = first.shape[0]
        self.waypoints = np.array(
            [first] + [as_position(w, f"waypoints[{i}]", self.dim) for i, w in enumerate(pts) if i]
        )
        self.waypoints.flags.writeable = False
        k = len(pts)
        if np.ndim(times) != 1 or len(times) != k:
            raise ValueError(
                f"times must be a list with one time per waypoint ({k}), got {times!r}"
            )
        self.times = np.array([check_time(x, f"times[{i}]") for i, x in enumerate(times)])
        if np.any(np.diff(self.times) <= 0.0):
            raise ValueError(f"times must be strictly increasing, got {self.times.tolist()}")
        self.times.flags.writeable = False
        if segment not in SEGMENT_KINDS:
            raise ValueError(f"segment must be one of {SEGMENT_KINDS}, got {segment!r}")
        self.segment = segment
        if segment == "lspb":
            bf = float(blend_fraction)
            if not (0.0 < bf <= 0.5):
                raise ValueError(f"blend_fraction must be in (0, 0.5], got {blend_fraction}")
        self.blend_fraction = float(blend_fraction)
        rotations = _rotations(orientations, k)
        self.segments: list[StraightLine] = []
        for i in range(k - 1):
            t_a, t_b = float(self.times[i]), float(self.times[i + 1])
            law: TimeLaw
            if segment == "quintic":
                law = QuinticTimeLaw(t_b - t_a, t_a)
            else:
                law = LSPBTimeLaw(t_b - t_a, self.blend_fraction * (t_b - t_a), t_a)
            self.segments.append(
                StraightLine(self.waypoints[i], self.waypoints[i + 1], law, rotations[i])
            )
        self.t0 = float(self.times[0])
        self.duration = float(self.times[-1] - self.times[0])
        # interior arrival times: bisect on them picks the segment
        self._joins = [float(x) for x in self.times[1:-1]]

    def evaluate(self, t: float) -> TrajectoryPoint:
        return self.segments[bisect.bisect_right(self._joins, t)].evaluate(t)

    def evaluate_many(self, times: ArrayLike) -> TrajectoryPoints:
        t = as_times(times)
        # bisect_right's segment of each instant (NaN: the last, as bisect_right)
        segment = np.searchsorted(np.asarray(self._joins), t, side="right")
        first = int(segment[0]) if t.shape[0] else 0
        # (a segment is evaluated as points_at evaluates a trajectory: one a caller replaced
        # by a subclass with its own evaluate instant by instant)
        out = points_at(self.segments[first], t)
        for i in np.unique(segment):
            if i != first:
                rows = segment == i
                part = points_at(self.segments[int(i)], t[rows])
                for name in _FIELDS:
                    getattr(out, name)[rows] = getattr(part, name)
        return out


def _rotations(orientations: Sequence[Orientation] | None, k: int) -> list[FixedAxisRotation]:
    """One orientation path per segment, each starting where the previous one ended."""
    if orientations is None:
        return [FixedAxisRotation.constant(None)] * (k - 1)
    try:
        n = len(orientations)
    except TypeError:
        n = -1
    if n != k:
        raise ValueError(
            f"orientations must be a list with one entry per waypoint ({k}), got {orientations!r}"
        )
    if any(o is None for o in orientations):
        raise ValueError("orientations must not contain None; give the identity [1, 0, 0, 0]")
    names = [f"orientations[{i}]" for i in range(k)]
    if all(is_yaw(o) for o in orientations):
        return [
            FixedAxisRotation.between(
                orientations[i], orientations[i + 1], (names[i], names[i + 1])
            )
            for i in range(k - 1)
        ]
    quats = [as_quaternion(o, name)[0] for o, name in zip(orientations, names, strict=True)]
    rotations = [FixedAxisRotation.between(quats[0], quats[1], (names[0], names[1]))]
    for i in range(1, k - 1):
        prev = rotations[-1]
        r = FixedAxisRotation.between(prev.end, quats[i + 1], (names[i], names[i + 1]))
        # Continue from the previous segment's quaternion (same sign, so q(t) is continuous) and
        # from its unwrapped yaw.
        yaw = r.start_yaw
        if not (math.isnan(yaw) or math.isnan(prev.end_yaw)):
            yaw = prev.end_yaw
        rotations.append(FixedAxisRotation(r.start, r.axis, r.angle, yaw))
    return rotations


class MultiWaypointConfig(TrajectoryConfig):
    """``type = "multi_waypoint"``: rest-to-rest segments through ``waypoints`` at ``times``."""

    type: Literal["multi_waypoint"] = "multi_waypoint"
    waypoints: Annotated[list[Position], Field(min_length=2)]
    """[m], k ≥ 2 positions of one dimension"""
    times: Annotated[list[Annotated[float, Field(ge=0)]], Field(min_length=2)]
    """[s], k strictly increasing arrival times"""
    segment: Literal["quintic", "lspb"] = "quintic"
    blend_fraction: Annotated[float, Field(gt=0, le=0.5)] = 0.25
    """t_b / segment duration ("lspb")"""
    orientations: list[OrientationField] | None = None
    """one per waypoint: yaw [rad] or quaternion [w, x, y, z]"""

    @field_validator("waypoints")
    @classmethod
    def _one_dimension(cls, waypoints: list[list[float]]) -> list[list[float]]:
        check_same_dimension(
            ("waypoints[0]", waypoints[0]),
            *((f"waypoints[{k}]", w) for k, w in enumerate(waypoints[1:], 1)),
        )
        return waypoints

    @field_validator("times")
    @classmethod
    def _increasing(cls, times: list[float], info: ValidationInfo) -> list[float]:
        if any(b <= a for a, b in itertools.pairwise(times)):
            raise ValueError(f"times must increase strictly, got {times}")
        waypoints = info.data.get("waypoints")
        if waypoints is not None and len(times) != len(waypoints):
            raise ValueError(
                f"expected {len(waypoints)} times (one per waypoint), got {len(times)}"
            )
        return times

    @field_validator("orientations")
    @classmethod
    def _one_each(cls, orientations: Any, info: ValidationInfo) -> Any:
        waypoints = info.data.get("waypoints")
        if orientations is not None and waypoints is not None:
            if len(orientations) != len(waypoints):
                raise ValueError(
                    f"expected {len(waypoints)} orientations (one per waypoint), "
                    f"got {len(orientations)}"
                )
        return orientations
