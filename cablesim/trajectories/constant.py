"""Piecewise-constant references: a hold and a step (paper 001's double step)."""

from __future__ import annotations

from typing import Any, Literal

from numpy.typing import ArrayLike
from pydantic import ValidationInfo, field_validator, model_validator

from cablesim.trajectories.base import Trajectory, as_position, as_times
from cablesim.trajectories.fields import (
    OrientationField,
    Position,
    StartTime,
    TrajectoryConfig,
    check_orientation_pair,
    check_same_dimension,
)
from cablesim.trajectories.point import TrajectoryPoint, TrajectoryPoints
from cablesim.trajectories.rotation import ZERO3, FixedAxisRotation, Orientation
from cablesim.trajectories.time_law import check_time

__all__ = ["Hold", "HoldConfig", "Step", "StepConfig"]


def _at_rest(
    position: ArrayLike, orientation: Orientation, names: tuple[str, str]
) -> TrajectoryPoint:
    """A point at rest (t = 0) with read-only arrays, shared by every evaluation."""
    p = as_position(position, names[0])
    rot = FixedAxisRotation.constant(orientation, names[1])
    zero = ZERO3[: p.shape[0]]
    return TrajectoryPoint(0.0, p, zero, zero, rot.start, ZERO3, ZERO3, rot.start_yaw)


class Hold(Trajectory):
    """A fixed pose: ``position`` [m], shape (d,), and ``orientation`` (None, yaw [rad] or
    quaternion [w, x, y, z]), with zero rates. ``duration`` is 0."""

    def __init__(self, position: ArrayLike, orientation: Orientation = None) -> None:
        self._point = _at_rest(position, orientation, ("position", "orientation"))
        self.dim = self._point.position.shape[0]
        self.t0 = 0.0
        self.duration = 0.0

    def evaluate(self, t: float) -> TrajectoryPoint:
        p = self._point
        return TrajectoryPoint(
            t, p.position, p.velocity, p.acceleration, p.orientation, ZERO3, ZERO3, p.yaw
        )

    def evaluate_many(self, times: ArrayLike) -> TrajectoryPoints:
        return TrajectoryPoints.constant(as_times(times), self._point)


class Step(Trajectory):
    """A jump from ``start`` to ``end`` [m], shape (d,), at ``t_step`` [s]; rates are zero.

    The reference is ``start`` for t < t_step and ``end`` from t_step on. Orientations (both or
    neither) jump with the position. ``t0 = t_step`` and ``duration = 0``.
    """

    def __init__(
        self,
        start: ArrayLike,
        end: ArrayLike,
        t_step: float = 0.0,
        start_orientation: Orientation = None,
        end_orientation: Orientation = None,
    ) -> None:
        if (start_orientation is None) != (end_orientation is None):
            raise ValueError("give both start_orientation and end_orientation, or neither")
        self._before = _at_rest(start, start_orientation, ("start", "start_orientation"))
        self._after = _at_rest(end, end_orientation, ("end", "end_orientation"))
        self.dim = self._before.position.shape[0]
        if self._after.position.shape[0] != self.dim:
            raise ValueError(
                f"start and end must have the same dimension, got {self.dim} and "
                f"{self._after.position.shape[0]}"
            )
        self.t0 = check_time(t_step, "t_step")
        self.duration = 0.0

    def evaluate(self, t: float) -> TrajectoryPoint:
        p = self._before if t < self.t0 else self._after
        return TrajectoryPoint(
            t, p.position, p.velocity, p.acceleration, p.orientation, ZERO3, ZERO3, p.yaw
        )

    def evaluate_many(self, times: ArrayLike) -> TrajectoryPoints:
        t = as_times(times)
        out = TrajectoryPoints.constant(t, self._after)
        before = t < self.t0
        if before.any():
            b = self._before
            out.position[before] = b.position
            out.orientation[before] = b.orientation
            out.yaw[before] = b.yaw
        return out


class HoldConfig(TrajectoryConfig):
    """``type = "hold"``: one pose, at rest."""

    type: Literal["hold"] = "hold"
    position: Position
    """[m], 2 or 3 entries"""
    orientation: OrientationField | None = None
    """yaw [rad] or quaternion [w, x, y, z]"""


class StepConfig(TrajectoryConfig):
    """``type = "step"``: ``start`` before ``t_step``, ``end`` from then on."""

    type: Literal["step"] = "step"
    start: Position
    """[m]"""
    end: Position
    """[m], as many entries as ``start``"""
    t_step: StartTime = 0.0
    """[s]"""
    start_orientation: OrientationField | None = None
    end_orientation: OrientationField | None = None

    @field_validator("end")
    @classmethod
    def _same_dimension(cls, end: list[float], info: ValidationInfo) -> list[float]:
        if "start" in info.data:
            check_same_dimension(("start", info.data["start"]), ("end", end))
        return end

    @field_validator("end_orientation")
    @classmethod
    def _pair(cls, end: Any, info: ValidationInfo) -> Any:
        if "start_orientation" in info.data or end is not None:
            check_orientation_pair(info.data.get("start_orientation"), end)
        return end

    @model_validator(mode="after")
    def _both(self) -> StepConfig:
        check_orientation_pair(self.start_orientation, self.end_orientation)
        return self
