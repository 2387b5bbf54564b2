"""Scalar time laws s(t): the fraction of a path covered at time t, rising from 0 to 1.

A law starts at ``t0`` [s], lasts ``duration`` [s], is 0 before ``t0`` and 1 after
``t0 + duration``; its rates are zero outside that window. Paths (lines, circles, rotations)
multiply their total length or angle by s, ṡ and s̈.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from typing import Any

import numpy as np

__all__ = ["LSPBTimeLaw", "QuinticTimeLaw", "TimeLaw", "check_time"]


def check_time(value: float, name: str, *, positive: bool = False) -> float:
    """``value`` as a finite float [s]; with ``positive``, also > 0. Raises ValueError naming it."""
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number [s], got {value!r}") from None
    if not math.isfinite(x):
        raise ValueError(f"{name} must be finite, got {x}")
    if positive and x <= 0.0:
        raise ValueError(f"{name} must be > 0 [s], got {x}")
    return x


class TimeLaw(ABC):
    """s(t) on [t0, t0 + duration], with s(t0) = 0, s(t0 + duration) = 1."""

    def __init__(self, duration: float, t0: float = 0.0) -> None:
        self.duration = check_time(duration, "duration", positive=True)
        self.t0 = check_time(t0, "t0")

    @property
    def t_end(self) -> float:
        """Time [s] at which the law reaches 1 and holds."""
        return self.t0 + self.duration

    def evaluate(self, t: float) -> tuple[float, float, float]:
        """(s [-], ṡ [1/s], s̈ [1/s²]) at time ``t`` [s]; (0, 0, 0) before, (1, 0, 0) after."""
        tau = (t - self.t0) / self.duration
        if tau <= 0.0:
            return 0.0, 0.0, 0.0
        if tau >= 1.0:
            return 1.0, 0.0, 0.0
        return self._inside(tau)

    def evaluate_many(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """:meth:`evaluate` at each of the times ``t`` [s], shape (n,): (s, ṡ, s̈), each (n,).
        Vectorised where the law's ``_inside_many`` computes what its ``_inside`` does (the
        shipped laws), else ``_inside`` per instant; a law that overrides ``evaluate`` itself
        gets ``evaluate`` per instant."""
        from cablesim.trajectories.base import batch_applies

        t = np.asarray(t, dtype=float)
        cls = type(self)
        if not batch_applies(cls, "evaluate_many", "evaluate"):
            each = np.array([self.evaluate(float(x)) for x in t], dtype=float)
            each = each.reshape(t.shape[0], 3)
            return each[:, 0].copy(), each[:, 1].copy(), each[:, 2].copy()
        tau = (t - self.t0) / self.duration
        s = np.where(tau >= 1.0, 1.0, 0.0)
        sd = np.zeros(t.shape)
        sdd = np.zeros(t.shape)
        inside = ~((tau <= 0.0) | (tau >= 1.0))  # (NaN: inside, as evaluate)
        if inside.any():
            if batch_applies(cls, "_inside_many", "_inside"):
                s[inside], sd[inside], sdd[inside] = self._inside_many(tau[inside])
            else:
                laws = [self._inside(float(x)) for x in tau[inside]]
                s[inside], sd[inside], sdd[inside] = np.array(laws, dtype=float).T
        return s, sd, sdd

    @abstractmethod
    def _inside(self, tau: float) -> tuple[float, float, float]:
        """(s, ṡ, s̈) for normalised time 0 < τ < 1."""

    def _inside_many(self, tau: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """:meth:`_inside` at each of ``tau``, shape (n,), 0 < τ < 1: (s, ṡ, s̈), each (n,)."""
        laws = [self._inside(float(x)) for x in tau]
        s, sd, sdd = np.array(laws, dtype=float).reshape(len(laws), 3).T
        return s, sd, sdd


class QuinticTimeLaw(TimeLaw):
    """s(τ) = 10τ³ − 15τ⁴ + 6τ⁵, τ = (t − t0)/T: zero velocity and acceleration at both ends.

    Peak rate ṡ = 15/(8T) at τ = ½ (paper 001's straight line and circle).
    """

    def _inside(self, tau: float) -> tuple[float, float, float]:
        return _quintic(tau, self.duration)

    def _inside_many(self, tau: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return _quintic(tau, self.duration)


def _quintic(tau: Any, T: float) -> tuple[Any, Any, Any]:
    """(s, ṡ, s̈) of the quintic law of duration ``T`` [s] at normalised time ``tau``: a float
    or an array of them (the same operations in the same order, so a batch equals the instants
    bit for bit)."""
    t2 = tau * tau
    s = t2 * tau * (10.0 + tau * (-15.0 + 6.0 * tau))
    sd = t2 * (30.0 + tau * (-60.0 + 30.0 * tau)) / T
    sdd = tau * (60.0 + tau * (-180.0 + 120.0 * tau)) / (T * T)
    return s, sd, sdd


class LSPBTimeLaw(TimeLaw):
    """Linear segment with parabolic blends (paper 002): constant acceleration for ``blend_time``,
    constant rate, constant deceleration for ``blend_time``.

    With T the duration and t_b the blend time (0 < t_b ≤ T/2), the cruise rate is
    V = 1/(T − t_b) [1/s] and the blend acceleration V/t_b [1/s²]. t_b = T/2 leaves no linear
    segment (bang-bang). The acceleration jumps at t0, t0 + t_b, t0 + T − t_b and t0 + T.
    """

    def __init__(self, duration: float, blend_time: float, t0: float = 0.0) -> None:
        super().__init__(duration, t0)
        tb = check_time(blend_time, "blend_time", positive=True)
        if tb > 0.5 * self.duration:
            raise ValueError(
                f"blend_time must be at most duration/2 = {0.5 * self.duration} s, got {tb}"
            )
        self.blend_time = tb
        self.rate = 1.0 / (self.duration - tb)
        self.blend_acceleration = self.rate / tb

    @classmethod
    def from_acceleration(
        cls, distance: float, duration: float, acceleration: float, t0: float = 0.0
    ) -> LSPBTimeLaw:
        """The law that covers ``distance`` [m] (or [rad]) in ``duration`` [s] with blend
        ``acceleration`` [m/s²] (or [rad/s²]).

        Solves a·t_b² − a·T·t_b + D = 0 for the smaller root; needs a ≥ 4D/T².
        """
        T = check_time(duration, "duration", positive=True)
        D = float(distance)
        if not (math.isfinite(D) and D > 0.0):
            raise ValueError(
                f"acceleration needs a nonzero distance to cover, got {D}; give blend_time instead"
            )
        try:
            a = float(acceleration)
        except (TypeError, ValueError):
            raise ValueError(f"acceleration must be a number, got {acceleration!r}") from None
        a_min = 4.0 * D / (T * T)
        if not (math.isfinite(a) and a >= a_min):
            raise ValueError(
                f"acceleration must be at least 4·distance/duration² = {a_min} to cover "
                f"{D} in {T} s, got {a}"
            )
        disc = max(0.0, a * a * T * T - 4.0 * a * D)
        tb = 0.5 * T - math.sqrt(disc) / (2.0 * a)
        # At a = a_min round-off can push t_b a hair past T/2.
        return cls(T, min(tb, 0.5 * T), t0)

    def _inside(self, tau: float) -> tuple[float, float, float]:
        t = tau * self.duration
        T, tb, a, v = self.duration, self.blend_time, self.blend_acceleration, self.rate
        if t < tb:
            return 0.5 * a * t * t, a * t, a
        if t <= T - tb:
            return v * (t - 0.5 * tb), v, 0.0
        r = T - t
        return 1.0 - 0.5 * a * r * r, a * r, -a

    def _inside_many(self, tau: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        # _inside's three pieces, each on the instants it holds
        t = tau * self.duration
        T, tb, a, v = self.duration, self.blend_time, self.blend_acceleration, self.rate
        up = t < tb
        cruise = ~up & (t <= T - tb)
        down = ~(up | cruise)
        s, sd, sdd = np.empty(t.shape), np.empty(t.shape), np.empty(t.shape)
        tu = t[up]
        s[up], sd[up], sdd[up] = 0.5 * a * tu * tu, a * tu, a
        s[cruise], sd[cruise], sdd[cruise] = v * (t[cruise] - 0.5 * tb), v, 0.0
        r = T - t[down]
        s[down], sd[down], sdd[down] = 1.0 - 0.5 * a * r * r, a * r, -a
        return s, sd, sdd
