"""Orientation paths: a rotation about one fixed world axis, its angle driven by a time law.

Quaternions are [w, x, y, z] and compose as ``q_world = Δ ⊗ q_start``: Δ rotates about the world
axis a by θ, so the world-frame angular velocity is exactly ω = θ̇·a and the angular acceleration
α = θ̈·a. An orientation given to a trajectory is either ``None`` (identity), a yaw angle φ [rad]
about world z (planar robots), or a quaternion, shape (4,), normalised on input.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

__all__ = [
    "PURE_YAW_TOL",
    "FixedAxisRotation",
    "Orientation",
    "as_quaternion",
    "hamilton",
    "is_yaw",
    "quat_conjugate",
    "quat_multiply",
]

#: an orientation argument: None (identity), a yaw angle [rad], or a quaternion [w, x, y, z]
Orientation = float | ArrayLike | None

# A quaternion whose x and y parts are below this counts as a pure rotation about z (it has a yaw
# angle). A quaternion written out with 9–10 significant digits carries ~1e-10 of rounding.
PURE_YAW_TOL = 1e-9


def _frozen(values: ArrayLike) -> np.ndarray:
    a = np.array(values, dtype=float)
    a.flags.writeable = False
    return a


ZERO3 = _frozen((0.0, 0.0, 0.0))
IDENTITY = _frozen((1.0, 0.0, 0.0, 0.0))


def quat_multiply(p: ArrayLike, q: ArrayLike) -> np.ndarray:
    """Hamilton product p ⊗ q of quaternions [w, x, y, z], shape (4,)."""
    pw, px, py, pz = (float(v) for v in np.asarray(p))
    qw, qx, qy, qz = (float(v) for v in np.asarray(q))
    return np.array(hamilton((pw, px, py, pz), (qw, qx, qy, qz)))


def hamilton(p: tuple[Any, Any, Any, Any], q: tuple[Any, Any, Any, Any]) -> tuple[Any, ...]:
    """The components (w, x, y, z) of the Hamilton product p ⊗ q, from the components of p and
    q: floats, or arrays of one shape (n quaternions at once, the same operations in the same
    order, so a batch equals its instants bit for bit)."""
    pw, px, py, pz = p
    qw, qx, qy, qz = q
    return (
        pw * qw - px * qx - py * qy - pz * qz,
        pw * qx + px * qw + py * qz - pz * qy,
        pw * qy - px * qz + py * qw + pz * qx,
        pw * qz + px * qy - py * qx + pz * qw,
    )


def quat_conjugate(q: ArrayLike) -> np.ndarray:
    """q̄ = [w, −x, −y, −z]; the inverse of a unit quaternion."""
    w, x, y, z = np.asarray(q, dtype=float)
    return np.array((w, -x, -y, -z))


def _yaw_of(q: np.ndarray) -> float:
    """Angle φ ∈ (−π, π] of a pure z rotation [rad]; NaN for any other rotation."""
    if abs(q[1]) > PURE_YAW_TOL or abs(q[2]) > PURE_YAW_TOL:
        return math.nan
    return 2.0 * math.atan2(q[3], q[0]) if q[0] >= 0.0 else 2.0 * math.atan2(-q[3], -q[0])


def is_yaw(value: Orientation) -> bool:
    """True when the orientation ``value`` is a yaw angle (a scalar)."""
    return value is not None and np.ndim(value) == 0


def as_quaternion(value: Orientation, name: str = "orientation") -> tuple[np.ndarray, float]:
    """(unit quaternion [w, x, y, z], read-only shape (4,), yaw φ [rad] or NaN) of an orientation.

    A yaw angle keeps its value (not wrapped); a quaternion's yaw lies in (−π, π].
    Raises ValueError naming ``name`` for anything else.
    """
    if value is None:
        return IDENTITY, 0.0
    if is_yaw(value):
        try:
            phi = float(value)  # type: ignore[arg-type]
        except (TypeError, ValueError):
            raise ValueError(
                f"{name} must be a yaw angle [rad] or a quaternion, got {value!r}"
            ) from None
        if not math.isfinite(phi):
            raise ValueError(f"{name}: yaw angle must be finite, got {phi}")
        return _frozen((math.cos(0.5 * phi), 0.0, 0.0, math.sin(0.5 * phi))), phi
    try:
        q = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(
            f"{name} must be a yaw angle [rad] or a quaternion, got {value!r}"
        ) from None
    if q.shape != (4,):
        raise ValueError(f"{name}: a quaternion [w, x, y, z] has shape (4,), got {q.shape}")
    norm = float(np.linalg.norm(q))
    if not (math.isfinite(norm) and norm > 0.0):
        raise ValueError(f"{name}: quaternion must be finite and nonzero, got {q.tolist()}")
    q /= norm
    q.flags.writeable = False
    return q, _yaw_of(q)


class FixedAxisRotation:
    """q(s) = [cos(θ/2), sin(θ/2)·a] ⊗ q_start with θ = s·angle, a a fixed unit world axis.

    ``start_yaw`` [rad] is the yaw of ``q_start`` (NaN unless the whole path turns about z).
    """

    def __init__(self, start: np.ndarray, axis: ArrayLike, angle: float, start_yaw: float) -> None:
        self.start = start
        self.axis = _frozen(axis)
        self.angle = float(angle)
        self.start_yaw = float(start_yaw)
        planar = abs(self.axis[0]) <= PURE_YAW_TOL and abs(self.axis[1]) <= PURE_YAW_TOL
        if self.angle != 0.0 and not planar:
            self.start_yaw = math.nan
        # yaw(s) = start_yaw + s·angle·a_z, since the path turns about ±z when it has a yaw
        self._yaw_gain = self.angle * float(self.axis[2])
        self.end, self.end_yaw = self._at(1.0)

    @classmethod
    def constant(cls, orientation: Orientation, name: str = "orientation") -> FixedAxisRotation:
        """The orientation held fixed."""
        q, yaw = as_quaternion(orientation, name)
        return cls(q, (0.0, 0.0, 1.0), 0.0, yaw)

    @classmethod
    def between(
        cls,
        start: Orientation,
        end: Orientation,
        names: tuple[str, str] = ("start_orientation", "end_orientation"),
    ) -> FixedAxisRotation:
        """The path from ``start`` to ``end``; both ``None`` gives the identity held fixed.

        Two yaw angles turn about z by their difference, the long way if it exceeds π (a planar
        platform may turn more than half a revolution). Otherwise the path takes the shorter way
        about the axis of the relative rotation q_end ⊗ q̄_start, so it may end at −q_end.
        """
        if (start is None) != (end is None):
            raise ValueError(f"give both {names[0]} and {names[1]}, or neither")
        if start is None:
            return cls.constant(None)
        q0, yaw0 = as_quaternion(start, names[0])
        q1, yaw1 = as_quaternion(end, names[1])
        if is_yaw(start) and is_yaw(end):
            return cls(q0, (0.0, 0.0, 1.0), yaw1 - yaw0, yaw0)
        rel = quat_multiply(q1, quat_conjugate(q0))
        if rel[0] < 0.0:
            rel = -rel
        sin_half = float(np.linalg.norm(rel[1:]))
        if sin_half == 0.0:
            return cls(q0, (0.0, 0.0, 1.0), 0.0, yaw0)
        angle = 2.0 * math.atan2(sin_half, rel[0])
        planar = not (math.isnan(yaw0) or math.isnan(yaw1))
        return cls(q0, rel[1:] / sin_half, angle, yaw0 if planar else math.nan)

    def _at(self, s: float) -> tuple[np.ndarray, float]:
        yaw = self.start_yaw + s * self._yaw_gain
        if self.angle == 0.0:
            return self.start, yaw
        half = 0.5 * s * self.angle
        c, sn = math.cos(half), math.sin(half)
        ax, ay, az = self.axis
        w0, x0, y0, z0 = self.start
        q = np.array(hamilton((c, sn * ax, sn * ay, sn * az), (w0, x0, y0, z0)))
        return q, yaw

    @property
    def is_constant(self) -> bool:
        """True when the path does not turn."""
        return self.angle == 0.0

    def evaluate_many(
        self, s: np.ndarray, sd: np.ndarray, sdd: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """:meth:`evaluate` at each of the path fractions ``s`` and their rates, each shape (n,):
        (q (n, 4), ω (n, 3), α (n, 3), yaw (n,)), the same operations on arrays (numpy's cos
        and sin may differ from Python's by an ulp). A subclass that overrides ``evaluate`` or
        ``_at`` alone gets ``evaluate`` per instant."""
        from cablesim.trajectories.base import batch_applies

        cls = type(self)
        n = s.shape[0]
        if not (
            batch_applies(cls, "evaluate_many", "evaluate")
            and batch_applies(cls, "evaluate_many", "_at")
        ):
            each = [
                self.evaluate(float(a), float(b), float(c))
                for a, b, c in zip(s, sd, sdd, strict=True)
            ]
            q = np.array([e[0] for e in each], dtype=float).reshape(n, 4)
            w = np.array([e[1] for e in each], dtype=float).reshape(n, 3)
            al = np.array([e[2] for e in each], dtype=float).reshape(n, 3)
            return q, w, al, np.array([e[3] for e in each], dtype=float).reshape(n)
        if self.angle == 0.0:
            zeros = np.zeros((n, 3))
            return np.tile(self.start, (n, 1)), zeros, zeros.copy(), np.full(n, self.start_yaw)
        yaw = self.start_yaw + s * self._yaw_gain
        half = 0.5 * s * self.angle
        c, sn = np.cos(half), np.sin(half)
        ax, ay, az = (float(v) for v in self.axis)
        w0, x0, y0, z0 = (float(v) for v in self.start)
        q = np.column_stack(hamilton((c, sn * ax, sn * ay, sn * az), (w0, x0, y0, z0)))
        w = (sd * self.angle)[:, None] * self.axis
        al = (sdd * self.angle)[:, None] * self.axis
        return q, w, al, yaw

    def evaluate(
        self, s: float, sd: float, sdd: float
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
        """(q, shape (4,); ω [rad/s], shape (3,); α [rad/s²], shape (3,); yaw [rad]) for path
        fraction ``s`` and its rates ``sd`` [1/s], ``sdd`` [1/s²]."""
        if self.angle == 0.0:
            return self.start, ZERO3, ZERO3, self.start_yaw
        q, yaw = self._at(s)
        return q, self.axis * (sd * self.angle), self.axis * (sdd * self.angle), yaw
