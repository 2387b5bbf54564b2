"""Straight-line pose trajectories: the position moves along the segment start → end and the
orientation turns about one fixed axis, both following the same scalar time law.

:class:`QuinticLine` uses the quintic law (paper 001's straight line), :class:`LSPB` the linear
segment with parabolic blends (paper 002).
"""

from __future__ import annotations

import math
from typing import Annotated, Literal

import numpy as np
from numpy.typing import ArrayLike
from pydantic import Field, ValidationInfo, field_validator, model_validator

from cablesim.trajectories.base import Trajectory, as_position, as_times
from cablesim.trajectories.fields import (
    Duration,
    OrientationField,
    Position,
    StartTime,
    TrajectoryConfig,
    check_orientation_pair,
    check_same_dimension,
)
from cablesim.trajectories.point import TrajectoryPoint, TrajectoryPoints
from cablesim.trajectories.rotation import FixedAxisRotation, Orientation
from cablesim.trajectories.time_law import LSPBTimeLaw, QuinticTimeLaw, TimeLaw

__all__ = ["LSPB", "LSPBConfig", "QuinticLine", "QuinticLineConfig", "StraightLine"]


class StraightLine(Trajectory):
    """p(t) = start + s(t)·(end − start), q(t) = rotation(s(t)), with s from ``time_law``.

    Args:
        start, end: positions [m], shape (d,), d = 2 or 3.
        time_law: the scalar law s(t); it sets ``t0`` and ``duration``.
        rotation: the orientation path; ``None`` holds the identity.
    """

    def __init__(
        self,
        start: ArrayLike,
        end: ArrayLike,
        time_law: TimeLaw,
        rotation: FixedAxisRotation | None = None,
    ) -> None:
        self.start = as_position(start, "start")
        self.dim = self.start.shape[0]
        self.end = as_position(end, "end", self.dim)
        self.delta = self.end - self.start
        self.delta.flags.writeable = False
        self.time_law = time_law
        self.rotation = rotation if rotation is not None else FixedAxisRotation.constant(None)
        self.t0 = time_law.t0
        self.duration = time_law.duration

    @property
    def length(self) -> float:
        """Distance |end − start| [m]."""
        return float(np.linalg.norm(self.delta))

    def evaluate(self, t: float) -> TrajectoryPoint:
        s, sd, sdd = self.time_law.evaluate(t)
        p = self.delta * s
        p += self.start
        q, w, a, yaw = self.rotation.evaluate(s, sd, sdd)
        return TrajectoryPoint(t, p, self.delta * sd, self.delta * sdd, q, w, a, yaw)

    def evaluate_many(self, times: ArrayLike) -> TrajectoryPoints:
        t = as_times(times)
        s, sd, sdd = self.time_law.evaluate_many(t)
        p = s[:, None] * self.delta
        p += self.start
        q, w, a, yaw = self.rotation.evaluate_many(s, sd, sdd)
        return TrajectoryPoints(
            t, p, sd[:, None] * self.delta, sdd[:, None] * self.delta, q, w, a, yaw
        )


class QuinticLine(StraightLine):
    """Straight line from ``start`` to ``end`` [m] in ``duration`` [s] from ``t0`` [s] with the
    quintic law s(τ) = 10τ³ − 15τ⁴ + 6τ⁵: zero velocity and acceleration at both ends.

    Orientations (both or neither: None, yaw [rad] or quaternion [w, x, y, z]) turn with the same
    law; see :meth:`FixedAxisRotation.between`. Paper 001: (0, 0) → (0.3, 0.3) m in 1 s.
    """

    def __init__(
        self,
        start: ArrayLike,
        end: ArrayLike,
        duration: float,
        t0: float = 0.0,
        start_orientation: Orientation = None,
        end_orientation: Orientation = None,
    ) -> None:
        super().__init__(
            start,
            end,
            QuinticTimeLaw(duration, t0),
            FixedAxisRotation.between(start_orientation, end_orientation),
        )


class LSPB(StraightLine):
    """Straight line with a linear segment and parabolic blends (paper 002), in position and
    orientation alike.

    Give exactly one of ``blend_time`` [s] (0 < t_b ≤ duration/2) or ``acceleration`` [m/s²],
    the blend acceleration along the line (at least 4·|end − start|/duration²; it needs a
    nonzero translation). The orientation (both or neither: None, yaw [rad] or quaternion
    [w, x, y, z]) turns about the fixed axis of the relative rotation with the same blend times,
    so position and angle reach their cruise rates together.
    """

    def __init__(
        self,
        start: ArrayLike,
        end: ArrayLike,
        duration: float,
        blend_time: float | None = None,
        acceleration: float | None = None,
        t0: float = 0.0,
        start_orientation: Orientation = None,
        end_orientation: Orientation = None,
    ) -> None:
        if (blend_time is None) == (acceleration is None):
            raise ValueError("LSPB needs exactly one of blend_time or acceleration")
        law: TimeLaw
        if blend_time is not None:
            law = LSPBTimeLaw(duration, blend_time, t0)
        else:
            assert acceleration is not None
            p0 = as_position(start, "start")
            distance = math.dist(p0, as_position(end, "end", p0.shape[0]))
            law = LSPBTimeLaw.from_acceleration(distance, duration, acceleration, t0)
        super().__init__(
            start, end, law, FixedAxisRotation.between(start_orientation, end_orientation)
        )

    @property
    def blend_time(self) -> float:
        """Duration of each parabolic blend t_b [s]."""
        assert isinstance(self.time_law, LSPBTimeLaw)
        return self.time_law.blend_time


class QuinticLineConfig(TrajectoryConfig):
    """``type = "quintic_line"``: ``start`` → ``end`` in ``duration`` with the quintic law."""

    type: Literal["quintic_line"] = "quintic_line"
    start: Position
    """[m]"""
    end: Position
    """[m], as many entries as ``start``"""
    duration: Duration
    """[s]"""
    t0: StartTime = 0.0
    """[s]"""
    start_orientation: OrientationField | None = None
    end_orientation: OrientationField | None = None

    @field_validator("end")
    @classmethod
    def _same_dimension(cls, end: list[float], info: ValidationInfo) -> list[float]:
        if "start" in info.data:
            check_same_dimension(("start", info.data["start"]), ("end", end))
        return end

    @model_validator(mode="after")
    def _both(self) -> QuinticLineConfig:
        check_orientation_pair(self.start_orientation, self.end_orientation)
        return self


class LSPBConfig(QuinticLineConfig):
    """``type = "lspb"``: a straight line with parabolic blends; exactly one of ``blend_time``
    [s] (≤ duration/2) and ``acceleration`` [m/s²]."""

    type: Literal["lspb"] = "lspb"  # type: ignore[assignment]
    blend_time: Annotated[float, Field(gt=0)] | None = None
    """[s]"""
    acceleration: Annotated[float, Field(gt=0)] | None = None
    """[m/s²]"""

    @model_validator(mode="after")
    def _one_blend(self) -> LSPBConfig:
        if (self.blend_time is None) == (self.acceleration is None):
            raise ValueError("give exactly one of 'blend_time' and 'acceleration'")
        if self.blend_time is not None and self.blend_time > self.duration / 2:
            raise ValueError(
                f"blend_time ({self.blend_time} s) must be at most duration/2 "
                f"({self.duration / 2} s)"
            )
        return self
