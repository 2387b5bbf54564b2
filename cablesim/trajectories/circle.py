"""A circle traced with a quintic law on the polar angle (paper 001's circular test)."""

from __future__ import annotations

import math
from typing import Annotated, Any, Literal

import numpy as np
from numpy.typing import ArrayLike
from pydantic import Field, ValidationInfo, field_validator

from cablesim.trajectories.base import Trajectory, as_position, as_times
from cablesim.trajectories.fields import (
    Duration,
    OrientationField,
    Position,
    StartTime,
    TrajectoryConfig,
    check_same_dimension,
)
from cablesim.trajectories.point import TrajectoryPoint, TrajectoryPoints
from cablesim.trajectories.rotation import ZERO3, FixedAxisRotation, Orientation
from cablesim.trajectories.time_law import QuinticTimeLaw

__all__ = ["BASIS_TOL", "QuinticCircle", "QuinticCircleConfig", "plane_basis"]

# Tolerance on the orthonormality of a user-given plane basis (u, v): rounding of unit vectors
# written with ~12 digits.
BASIS_TOL = 1e-9


def plane_basis(basis: Any, dim: int) -> tuple[np.ndarray, np.ndarray]:
    """The in-plane axes (u, v) of a planar curve, each shape (dim,): x and y when ``basis`` is
    None, else the given pair, which must be orthonormal to :data:`BASIS_TOL` (ValueError)."""
    if basis is None:
        u, v = np.eye(dim)[:2]
        return u, v
    u = as_position(basis[0], "basis[0]", dim)
    v = as_position(basis[1], "basis[1]", dim)
    gram = np.array(((u @ u, u @ v), (u @ v, v @ v)))
    if not np.allclose(gram, np.eye(2), rtol=0.0, atol=BASIS_TOL):
        raise ValueError(f"basis (u, v) must be orthonormal, got u={u}, v={v}")
    return u, v


class QuinticCircle(Trajectory):
    """p(t) = c + R·(cos θ·u + sin θ·v), θ(t) = θ0 + 2π·turns·s(t), s the quintic law.

    Args:
        center: circle centre c [m], shape (d,), d = 2 or 3.
        radius: R [m] > 0.
        start_angle: polar angle θ0 [rad] of the start point, measured from u towards v.
        duration: T [s] > 0.
        turns: revolutions (negative: clockwise about u × v); the end angle is θ0 + 2π·turns.
        t0: start time [s].
        orientation: fixed platform orientation (None, yaw [rad] or quaternion [w, x, y, z]).
        basis: orthonormal in-plane axes (u, v), each shape (d,); default x and y.

    The polar angle starts and ends with zero rate and zero acceleration. Paper 001: centre
    (−0.2, 0.1) m, R = 0.18 m, θ0 = 0 (start at (−0.02, 0.1) m), T = 2 s, one turn.
    """

    def __init__(
        self,
        center: ArrayLike,
        radius: float,
        start_angle: float,
        duration: float,
        turns: float = 1.0,
        t0: float = 0.0,
        orientation: Orientation = None,
        basis: tuple[ArrayLike, ArrayLike] | None = None,
    ) -> None:
        self.center = as_position(center, "center")
        self.dim = self.center.shape[0]
        self.radius = _positive(radius, "radius")
        self.start_angle = _finite(start_angle, "start_angle")
        self.turns = _finite(turns, "turns")
        if self.turns == 0.0:
            raise ValueError("turns must be nonzero")
        self.time_law = QuinticTimeLaw(duration, t0)
        self.t0 = self.time_law.t0
        self.duration = self.time_law.duration
        self.sweep = 2.0 * math.pi * self.turns
        self._rotation = FixedAxisRotation.constant(orientation)
        u, v = plane_basis(basis, self.dim)
        self.basis = (u, v)
        # (c_k, R·u_k, R·v_k) per coordinate k, as floats for evaluate()
        self._components = [
            (float(x0), self.radius * float(uk), self.radius * float(vk))
            for x0, uk, vk in zip(self.center, u, v, strict=True)
        ]

    def polar_angle(self, t: float) -> tuple[float, float, float]:
        """(θ [rad], θ̇ [rad/s], θ̈ [rad/s²]) at time ``t`` [s]."""
        s, sd, sdd = self.time_law.evaluate(t)
        return self.start_angle + self.sweep * s, self.sweep * sd, self.sweep * sdd

    def evaluate(self, t: float) -> TrajectoryPoint:
        th, thd, thdd = self.polar_angle(t)
        c, s = math.cos(th), math.sin(th)
        # p = c + R·e_r, v = θ̇·R·e_θ, a = θ̈·R·e_θ − θ̇²·R·e_r with R·e_r = ru·cos θ + rv·sin θ and
        # R·e_θ = rv·cos θ − ru·sin θ; on Python floats, one small array per vector.
        centripetal = -thd * thd
        p, v, a = [], [], []
        for x0, u, w in self._components:
            er = u * c + w * s
            et = w * c - u * s
            p.append(x0 + er)
            v.append(thd * et)
            a.append(thdd * et + centripetal * er)
        rot = self._rotation
        return TrajectoryPoint(
            t, np.array(p), np.array(v), np.array(a), rot.start, ZERO3, ZERO3, rot.start_yaw
        )

    def evaluate_many(self, times: ArrayLike) -> TrajectoryPoints:
        t = as_times(times)
        s, sd, sdd = self.time_law.evaluate_many(t)
        th, thd, thdd = self.start_angle + self.sweep * s, self.sweep * sd, self.sweep * sdd
        c, sn = np.cos(th)[:, None], np.sin(th)[:, None]
        x0, u, w = (np.array(k) for k in zip(*self._components, strict=True))
        er = u * c + w * sn
        et = w * c - u * sn
        centripetal = (-thd * thd)[:, None]
        rot = self._rotation
        n = t.shape[0]
        return TrajectoryPoints(
            t,
            x0 + er,
            thd[:, None] * et,
            thdd[:, None] * et + centripetal * er,
            np.tile(rot.start, (n, 1)),
            np.zeros((n, 3)),
            np.zeros((n, 3)),
            np.full(n, rot.start_yaw),
        )


def _finite(value: float, name: str) -> float:
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(x):
        raise ValueError(f"{name} must be finite, got {x}")
    return x


def _positive(value: float, name: str) -> float:
    x = _finite(value, name)
    if x <= 0.0:
        raise ValueError(f"{name} must be > 0, got {x}")
    return x


class QuinticCircleConfig(TrajectoryConfig):
    """``type = "quintic_circle"``: a circle traced with the quintic law on the polar angle."""

    type: Literal["quintic_circle"] = "quintic_circle"
    center: Position
    """[m]"""
    radius: Duration
    """[m] > 0"""
    start_angle: float
    """[rad]"""
    duration: Duration
    """[s]"""
    turns: float = 1.0
    """revolutions, nonzero (negative: clockwise)"""
    t0: StartTime = 0.0
    """[s]"""
    orientation: OrientationField | None = None
    basis: Annotated[list[Position], Field(min_length=2, max_length=2)] | None = None
    """orthonormal in-plane axes (u, v), each as many entries as ``center``"""

    @field_validator("turns")
    @classmethod
    def _nonzero(cls, turns: float) -> float:
        if turns == 0.0:
            raise ValueError("Input should be a nonzero number of revolutions, got 0")
        return turns

    @field_validator("basis")
    @classmethod
    def _same_dimension(cls, basis: Any, info: ValidationInfo) -> Any:
        if basis is not None and "center" in info.data:
            for k, axis in enumerate(basis):
                check_same_dimension(("center", info.data["center"]), (f"basis[{k}]", axis))
        return basis
