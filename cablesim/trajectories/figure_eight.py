"""A figure-eight (lemniscate of Gerono) traced lap after lap, starting and ending at rest.

p(θ) = c + (w/2)·sin θ·u + (h/2)·sin 2θ·v: width w along u, height h along v, the two loops
meeting at the centre c, where the path starts (θ0 = 0) and ends. The phase θ(t) ramps up from
rest with a quintic law on its rate, θ̇ = Ω·s(τ) with s(τ) = 10τ³ − 15τ⁴ + 6τ⁵ over the ramp
time T_r (so θ̈ and the jerk's phase part start at zero too), runs at the constant rate
Ω = 2π/period, and ramps down the same way. Each ramp covers Ω·T_r/2 of phase; the cruise between
them lasts laps·period − T_r, so the whole motion covers 2π·laps of phase in laps·period + T_r
and, for whole laps, stops at the centre. Position, velocity and acceleration are continuous
throughout (the phase is C³).

The speed |ṗ| = θ̇·√((w/2)²·cos²θ + h²·cos²2θ) peaks where both cosines are ±1, at the centre:
peak speed Ω·√((w/2)² + h²) during the cruise (:attr:`FigureEight.peak_speed`).
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike
from pydantic import BaseModel, ConfigDict, Field

from cablesim.trajectories.base import Trajectory, as_position, as_times
from cablesim.trajectories.circle import BASIS_TOL, plane_basis
from cablesim.trajectories.point import TrajectoryPoint, TrajectoryPoints
from cablesim.trajectories.rotation import ZERO3, FixedAxisRotation, Orientation
from cablesim.trajectories.time_law import check_time

__all__ = ["BASIS_TOL", "FigureEight", "FigureEightConfig"]


def _positive(value: float, name: str) -> float:
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {value!r}") from None
    if not (math.isfinite(x) and x > 0.0):
        raise ValueError(f"{name} must be finite and > 0, got {x}")
    return x


class FigureEight(Trajectory):
    """The figure-eight of the module docstring.

    Args:
        center: crossing point c [m], shape (d,), d = 2 or 3; the start and end point.
        width: w [m] > 0, extent along u (from c − w/2·u to c + w/2·u).
        height: h [m] > 0, extent along v (each loop h/2 to one side).
        period: time of one lap at the cruise rate [s] > 0.
        laps: number of laps > 0 (whole laps end at the centre).
        ramp_time: T_r [s], 0 < T_r ≤ laps·period, of each of the ramps from and to rest;
            default one period (capped at laps·period).
        t0: start time [s].
        orientation: fixed platform orientation (None, yaw [rad] or quaternion [w, x, y, z]).
        basis: orthonormal in-plane axes (u, v), each shape (d,); default x and y.
    """

    def __init__(
        self,
        center: ArrayLike,
        width: float,
        height: float,
        period: float,
        laps: float = 1.0,
        ramp_time: float | None = None,
        t0: float = 0.0,
        orientation: Orientation = None,
        basis: tuple[ArrayLike, ArrayLike] | None = None,
    ) -> None:
        self.center = as_position(center, "center")
        self.dim = self.center.shape[0]
        self.width = _positive(width, "width")
        self.height = _positive(height, "height")
        self.period = check_time(period, "period", positive=True)
        self.laps = _positive(laps, "laps")
        lap_time = self.laps * self.period
        if ramp_time is None:
            self.ramp_time = min(self.period, lap_time)
        else:
            self.ramp_time = check_time(ramp_time, "ramp_time", positive=True)
            if self.ramp_time > lap_time:
                raise ValueError(
                    f"ramp_time must be at most laps·period = {lap_time} s, got {self.ramp_time}"
                )
        self.t0 = check_time(t0, "t0")
        self.rate = 2.0 * math.pi / self.period
        self.cruise_time = lap_time - self.ramp_time
        self.duration = lap_time + self.ramp_time
        self.sweep = 2.0 * math.pi * self.laps
        self._rotation = FixedAxisRotation.constant(orientation)
        u, v = plane_basis(basis, self.dim)
        self.basis = (u, v)
        # (c_k, (w/2)·u_k, (h/2)·v_k) per coordinate k
        self.components = [
            (float(x0), 0.5 * self.width * float(uk), 0.5 * self.height * float(vk))
            for x0, uk, vk in zip(self.center, u, v, strict=True)
        ]

    @property
    def peak_speed(self) -> float:
        """Ω·√((w/2)² + h²) [m/s], reached at the centre during the cruise."""
        return self.rate * math.hypot(0.5 * self.width, self.height)

    def phase(self, t: float) -> tuple[float, float, float]:
        """(θ [rad], θ̇ [rad/s], θ̈ [rad/s²]) at time ``t`` [s]; 0 before ``t0``, 2π·laps after
        ``t_end``, at rest outside the motion."""
        x = t - self.t0
        if x <= 0.0:
            return 0.0, 0.0, 0.0
        if x >= self.duration:
            return self.sweep, 0.0, 0.0
        om, tr = self.rate, self.ramp_time
        if x < tr:
            tau = x / tr
            return _ramp(om, tr, tau)
        down = self.duration - x
        if down < tr:
            th, thd, thdd = _ramp(om, tr, down / tr)
            return self.sweep - th, thd, -thdd
        return om * (x - 0.5 * tr), om, 0.0

    def evaluate(self, t: float) -> TrajectoryPoint:
        th, thd, thdd = self.phase(t)
        s1, c1 = math.sin(th), math.cos(th)
        s2, c2 = math.sin(2.0 * th), math.cos(2.0 * th)
        thd2 = thd * thd
        p, v, a = [], [], []
        for x0, bu, cv in self.components:
            # dp/dθ and d²p/dθ²
            d1 = bu * c1 + 2.0 * cv * c2
            d2 = -bu * s1 - 4.0 * cv * s2
            p.append(x0 + bu * s1 + cv * s2)
            v.append(thd * d1)
            a.append(thdd * d1 + thd2 * d2)
        rot = self._rotation
        return TrajectoryPoint(
            t, np.array(p), np.array(v), np.array(a), rot.start, ZERO3, ZERO3, rot.start_yaw
        )

    def phases(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """:meth:`phase` at each of the times ``t`` [s], shape (n,): (θ, θ̇, θ̈), each (n,)."""
        x = t - self.t0
        th, thd, thdd = np.zeros(x.shape), np.zeros(x.shape), np.zeros(x.shape)
        om, tr = self.rate, self.ramp_time
        before = x <= 0.0
        after = ~before & (x >= self.duration)
        th[after] = self.sweep
        rest = ~(before | after)  # (NaN: the cruise, as phase)
        up = rest & (x < tr)
        down = self.duration - x
        ramp_down = rest & ~up & (down < tr)
        cruise = rest & ~(up | ramp_down)
        th[up], thd[up], thdd[up] = _ramp(om, tr, x[up] / tr)
        r_th, r_thd, r_thdd = _ramp(om, tr, down[ramp_down] / tr)
        th[ramp_down], thd[ramp_down], thdd[ramp_down] = self.sweep - r_th, r_thd, -r_thdd
        th[cruise], thd[cruise] = om * (x[cruise] - 0.5 * tr), om
        return th, thd, thdd

    def evaluate_many(self, times: ArrayLike) -> TrajectoryPoints:
        t = as_times(times)
        th, thd, thdd = self.phases(t)
        s1, c1 = np.sin(th)[:, None], np.cos(th)[:, None]
        s2, c2 = np.sin(2.0 * th)[:, None], np.cos(2.0 * th)[:, None]
        thd2 = (thd * thd)[:, None]
        x0, bu, cv = (np.array(k) for k in zip(*self.components, strict=True))
        d1 = bu * c1 + 2.0 * cv * c2
        d2 = -bu * s1 - 4.0 * cv * s2
        rot = self._rotation
        n = t.shape[0]
        return TrajectoryPoints(
            t,
            x0 + bu * s1 + cv * s2,
            thd[:, None] * d1,
            thdd[:, None] * d1 + thd2 * d2,
            np.tile(rot.start, (n, 1)),
            np.zeros((n, 3)),
            np.zeros((n, 3)),
            np.full(n, rot.start_yaw),
        )


def _ramp(om: float, tr: float, tau: float) -> tuple[float, float, float]:
    """Phase, rate and acceleration a time τ·T_r into the ramp from rest to the rate Ω:
    θ̇ = Ω·(10τ³ − 15τ⁴ + 6τ⁵), θ = Ω·T_r·(2.5τ⁴ − 3τ⁵ + τ⁶), θ̈ = (Ω/T_r)·30τ²(1 − τ)²."""
    t2 = tau * tau
    th = om * tr * t2 * t2 * (2.5 + tau * (-3.0 + tau))
    thd = om * t2 * tau * (10.0 + tau * (-15.0 + 6.0 * tau))
    thdd = om / tr * t2 * (30.0 + tau * (-60.0 + 30.0 * tau))
    return th, thd, thdd


class FigureEightConfig(BaseModel):
    """``[trajectory]`` with ``type = "figure_eight"``: the arguments of :class:`FigureEight`."""

    model_config = ConfigDict(strict=True, extra="forbid", allow_inf_nan=False, frozen=True)

    type: Literal["figure_eight"]
    center: list[float] = Field(min_length=2, max_length=3)
    """[m]"""
    width: float = Field(gt=0)
    """[m]"""
    height: float = Field(gt=0)
    """[m]"""
    period: float = Field(gt=0)
    """[s] per lap at the cruise rate"""
    laps: float = Field(default=1.0, gt=0)
    ramp_time: float | None = Field(default=None, gt=0)
    """[s], at most laps·period"""
    t0: float = 0.0
    """[s]"""
    orientation: float | list[float] | None = None
    """yaw [rad] or quaternion [w, x, y, z]"""
    basis: tuple[list[float], list[float]] | None = None
    """orthonormal (u, v), each like center"""

    def build(self) -> FigureEight:
        """The trajectory (raises ValueError for what only the construction finds)."""
        return FigureEight(**self.model_dump(exclude={"type"}))
