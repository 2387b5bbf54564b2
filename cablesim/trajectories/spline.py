"""A smooth path through waypoints: the minimum-jerk (quintic, C⁴) spline, position and orientation.

Position. Between consecutive waypoints the path is a quintic polynomial; at every interior
waypoint position, velocity, acceleration, jerk and snap are continuous, and velocity and
acceleration at the two ends take given values (default zero: it starts and ends at rest). Of all
C² curves through the waypoints at the given times with those end values, this one minimises the
integrated squared jerk ∫|p⃛|² dt (its Euler–Lagrange equation is p⁽⁶⁾ = 0 between the knots, with
jerk and snap continuous across them), so it is smooth and does not overshoot more than it needs
to. It needs one linear solve of 2·(k − 2) unknowns per coordinate at construction.

Orientation. A spatial robot's orientation follows the same spline in log space about the first
waypoint's orientation q_0: q(t) = q_0 ⊗ exp(r(t)/2), r(t) ∈ ℝ³ the quintic spline through the
rotation vectors r_i = log(q̄_0 ⊗ q_i) (each the shorter way from q_0) with zero rates at both
ends. Why this one: it passes through every waypoint orientation exactly, it is C⁴ like the
position (the exponential map is analytic), and its angular velocity ω = R_0·J_l(r)·ṙ and
acceleration have closed forms (J_l the left Jacobian of SO(3)), so the compiled loop evaluates
them exactly. squad (spherical quadrangle interpolation) is only C¹ — its angular acceleration
jumps at every waypoint, which a computed-torque controller feeds straight into the cable
tensions — and the cumulative B-spline form (Kim, Kim & Shin 1995) is C² but approximates the
waypoints instead of passing through them. The price of log space is a dependence on the
reference q_0: the path between two waypoints is not the geodesic between them, which matters
little for the tilts of tens of degrees a cable robot's platform reaches. Planar robots give yaw
angles [rad]; their yaw is the spline through the yaw angles (unwrapped, as given).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike
from pydantic import BaseModel, ConfigDict, Field, ValidationInfo, field_validator, model_validator

from cablesim.trajectories.base import Trajectory, as_position, as_times
from cablesim.trajectories.point import TrajectoryPoint, TrajectoryPoints
from cablesim.trajectories.rotation import (
    PURE_YAW_TOL,
    ZERO3,
    Orientation,
    as_quaternion,
    hamilton,
    is_yaw,
    quat_conjugate,
    quat_multiply,
)
from cablesim.trajectories.time_law import check_time

__all__ = [
    "SERIES_BELOW",
    "Spline",
    "SplineConfig",
    "exp_map_coefficients",
    "quintic_spline",
]

# Below this rotation angle θ [rad] the coefficients of the exponential map's Jacobian and their
# derivatives are evaluated from their Taylor series (8 terms: the first one left out is below
# 0.5¹⁶/18! ≈ 2e-21 of the leading one), at and above it from the closed forms, whose
# cancellation then costs at most ~1e-13 relative (B's derivative: θ − sin θ over θ⁵ at θ = 0.5).
SERIES_BELOW = 0.5
_N_SERIES = 8

# Taylor coefficients in θ² (lowest order first) of
#   A(θ) = (1 − cos θ)/θ²         = Σ (−1)ⁿ θ²ⁿ/(2n+2)!
#   B(θ) = (θ − sin θ)/θ³         = Σ (−1)ⁿ θ²ⁿ/(2n+3)!
#   A'(θ)/θ                        = Σ_{n≥1} (−1)ⁿ 2n θ²ⁿ⁻²/(2n+2)!
#   B'(θ)/θ                        = Σ_{n≥1} (−1)ⁿ 2n θ²ⁿ⁻²/(2n+3)!
SERIES_A = tuple((-1) ** n / math.factorial(2 * n + 2) for n in range(_N_SERIES))
SERIES_B = tuple((-1) ** n / math.factorial(2 * n + 3) for n in range(_N_SERIES))
SERIES_DA = tuple((-1) ** n * 2 * n / math.factorial(2 * n + 2) for n in range(1, _N_SERIES + 1))
SERIES_DB = tuple((-1) ** n * 2 * n / math.factorial(2 * n + 3) for n in range(1, _N_SERIES + 1))

# Relative size of the bracket the duration search of ``max_speed`` narrows down to: the peak
# speed then lies within ~1e-12 of the limit, well below any speed a robot resolves.
_SPEED_SEARCH_RTOL = 1e-12


def _horner(coefficients: tuple[float, ...], x: float) -> float:
    acc = 0.0
    for c in reversed(coefficients):
        acc = acc * x + c
    return acc


def exp_map_coefficients(theta: float) -> tuple[float, float, float, float]:
    """(A, B, A'/θ, B'/θ) of the left Jacobian J_l(r) = I + A·[r]× + B·[r]×², θ = |r| [rad].

    A = (1 − cos θ)/θ², B = (θ − sin θ)/θ³ and the derivatives by θ divided by θ (so that
    dA/dt = (A'/θ)·(r·ṙ)); finite at θ = 0 (series below :data:`SERIES_BELOW`).
    """
    if theta < SERIES_BELOW:
        x = theta * theta
        return (
            _horner(SERIES_A, x),
            _horner(SERIES_B, x),
            _horner(SERIES_DA, x),
            _horner(SERIES_DB, x),
        )
    s, c = math.sin(theta), math.cos(theta)
    t2 = theta * theta
    a = (1.0 - c) / t2
    b = (theta - s) / (t2 * theta)
    da = (s / theta - 2.0 * a) / t2
    db = (a - 3.0 * b) / t2
    return a, b, da, db


def _exp_map_coefficients_many(
    theta: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """:func:`exp_map_coefficients` at each of ``theta`` (n,) [rad]: (A, B, A'/θ, B'/θ), each
    (n,), the series below :data:`SERIES_BELOW` and the closed forms above, as there."""
    series = theta < SERIES_BELOW
    x = theta * theta
    out = [_horner_many(c, x) for c in (SERIES_A, SERIES_B, SERIES_DA, SERIES_DB)]
    closed = ~series
    if closed.any():
        th = theta[closed]
        s, c = np.sin(th), np.cos(th)
        t2 = th * th
        a = (1.0 - c) / t2
        b = (th - s) / (t2 * th)
        out[0][closed], out[1][closed] = a, b
        out[2][closed] = (s / th - 2.0 * a) / t2
        out[3][closed] = (a - 3.0 * b) / t2
    return out[0], out[1], out[2], out[3]


def _horner_many(coefficients: tuple[float, ...], x: np.ndarray) -> np.ndarray:
    acc = np.zeros(x.shape)
    for c in reversed(coefficients):
        acc = acc * x + c
    return acc


# ------------------------------------------------------------------------------------ the spline
def _hermite(
    h: np.ndarray,
    p0: np.ndarray,
    p1: np.ndarray,
    v0: np.ndarray,
    v1: np.ndarray,
    a0: np.ndarray,
    a1: np.ndarray,
) -> np.ndarray:
    """Quintic Hermite coefficients c_0…c_5 in τ = (t − t_i)/h_i, shape (m, 6, d), of the pieces
    with end positions p, velocities v [·/s] and accelerations a [·/s²], each shape (m, d)."""
    hh = h[:, None]
    V0, V1 = v0 * hh, v1 * hh
    A0, A1 = a0 * hh * hh, a1 * hh * hh
    dp = p1 - p0
    c3 = 10.0 * dp - 6.0 * V0 - 4.0 * V1 - 1.5 * A0 + 0.5 * A1
    c4 = -15.0 * dp + 8.0 * V0 + 7.0 * V1 + 1.5 * A0 - A1
    c5 = 6.0 * dp - 3.0 * V0 - 3.0 * V1 - 0.5 * A0 + 0.5 * A1
    return np.stack((p0, V0, 0.5 * A0, c3, c4, c5), axis=1)


def _coefficients(
    times: np.ndarray, points: np.ndarray, vel: np.ndarray, acc: np.ndarray
) -> np.ndarray:
    """Pieces (k − 1, 6, d) from knot data: positions, velocities, accelerations, each (k, d)."""
    h = np.diff(times)
    return _hermite(h, points[:-1], points[1:], vel[:-1], vel[1:], acc[:-1], acc[1:])


def _jumps(times: np.ndarray, coef: np.ndarray) -> np.ndarray:
    """Jumps of jerk and snap at the interior knots, shape (2·(k − 2), d) (jerk and snap of the
    piece after the knot minus those of the piece before)."""
    h = np.diff(times)[:, None]
    c3, c4, c5 = coef[:, 3], coef[:, 4], coef[:, 5]
    jerk0 = 6.0 * c3 / h**3
    jerk1 = (6.0 * c3 + 24.0 * c4 + 60.0 * c5) / h**3
    snap0 = 24.0 * c4 / h**4
    snap1 = (24.0 * c4 + 120.0 * c5) / h**4
    return np.concatenate((jerk0[1:] - jerk1[:-1], snap0[1:] - snap1[:-1]), axis=0)


def quintic_spline(
    times: np.ndarray,
    points: np.ndarray,
    end_velocities: tuple[np.ndarray, np.ndarray],
    end_accelerations: tuple[np.ndarray, np.ndarray],
) -> np.ndarray:
    """Coefficients (k − 1, 6, d) of the C⁴ quintic spline through ``points`` (k, d) at
    ``times`` (k,) [s], strictly increasing, with the given velocity and acceleration, each
    shape (d,), at the first and last knot.

    Piece i is Σ_m c[i, m]·τᵐ with τ = (t − times[i])/(times[i+1] − times[i]). The unknowns,
    velocity and acceleration at the interior knots, make jerk and snap continuous there; the
    conditions are linear in them, so the matrix is built column by column from unit unknowns
    and solved once for every coordinate. The system is that of a strictly convex quadratic
    problem (minimum ∫|p⃛|²), so it is regular for any strictly increasing times.
    """
    k, d = points.shape
    vel = np.zeros((k, d))
    acc = np.zeros((k, d))
    vel[0], vel[-1] = end_velocities
    acc[0], acc[-1] = end_accelerations
    n = k - 2
    if n == 0:
        return _coefficients(times, points, vel, acc)
    base = _jumps(times, _coefficients(times, points, vel, acc))
    # One unit unknown at a time (the same one in every coordinate) gives one column of the
    # matrix; every coordinate shares it.
    matrix = np.empty((2 * n, 2 * n))
    ones = np.ones(1)
    zero_pts = np.zeros((k, 1))
    for j in range(2 * n):
        v = np.zeros((k, 1))
        a = np.zeros((k, 1))
        (v if j < n else a)[1 + j % n] = ones
        matrix[:, j] = _jumps(times, _coefficients(times, zero_pts, v, a))[:, 0]
    unknowns = np.linalg.solve(matrix, -base)
    vel[1:-1] = unknowns[:n]
    acc[1:-1] = unknowns[n:]
    return _coefficients(times, points, vel, acc)


def _peak_speed(times: np.ndarray, coef: np.ndarray) -> float:
    """max |ṗ(t)| over the spline [·/s]: on each piece the largest of |ṗ| at the ends and at the
    real roots in (0, 1) of d|ṗ|²/dτ, a degree-7 polynomial."""
    best = 0.0
    for h, c in zip(np.diff(times), coef, strict=True):
        # dp/dτ per coordinate, lowest order first, shape (5, d)
        dc = c[1:] * np.arange(1, 6)[:, None]
        sq = sum(np.polynomial.polynomial.polymul(dc[:, j], dc[:, j]) for j in range(c.shape[1]))
        cand = [0.0, 1.0]
        roots = np.polynomial.polynomial.polyroots(np.polynomial.polynomial.polyder(sq))
        cand += [float(r.real) for r in roots if abs(r.imag) < 1e-9 and 0.0 < r.real < 1.0]
        vals = np.polynomial.polynomial.polyval(np.array(cand), sq)
        best = max(best, math.sqrt(max(0.0, float(np.max(vals)))) / float(h))
    return best


def _vector(value: ArrayLike | None, name: str, dim: int) -> np.ndarray:
    if value is None:
        return np.zeros(dim)
    try:
        v = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a list of {dim} numbers, got {value!r}") from None
    if v.shape != (dim,):
        raise ValueError(f"{name} must have {dim} components like the waypoints, got {v.shape}")
    if not np.all(np.isfinite(v)):
        raise ValueError(f"{name} must be finite, got {v.tolist()}")
    return v


def _log_quaternion(q: np.ndarray) -> np.ndarray:
    """Rotation vector θ·a [rad], shape (3,), of a unit quaternion, |θ| ≤ π (the shorter way)."""
    if q[0] < 0.0:
        q = -q
    s = float(np.linalg.norm(q[1:]))
    if s == 0.0:
        return np.zeros(3)
    return q[1:] * (2.0 * math.atan2(s, float(q[0])) / s)


def _evaluate_piece(c: np.ndarray, tau: float, h: float) -> tuple[list[float], ...]:
    """(x, ẋ, ẍ) per coordinate of one piece's coefficients ``c`` (6, d) at τ (Horner)."""
    p, v, a = [], [], []
    for j in range(c.shape[1]):
        c0, c1, c2, c3, c4, c5 = (float(x) for x in c[:, j])
        p.append(c0 + tau * (c1 + tau * (c2 + tau * (c3 + tau * (c4 + tau * c5)))))
        v.append((c1 + tau * (2.0 * c2 + tau * (3.0 * c3 + tau * (4.0 * c4 + tau * 5.0 * c5)))) / h)
        a.append((2.0 * c2 + tau * (6.0 * c3 + tau * (12.0 * c4 + tau * 20.0 * c5))) / (h * h))
    return p, v, a


def _evaluate_pieces(
    c: np.ndarray, tau: np.ndarray, h: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`_evaluate_piece` at n instants: coefficients ``c`` (n, 6, d) of each instant's
    piece, τ and the piece's duration h [s], each (n,): (x, ẋ, ẍ), each (n, d)."""
    c0, c1, c2, c3, c4, c5 = (c[:, m] for m in range(6))
    tau, h = tau[:, None], h[:, None]
    p = c0 + tau * (c1 + tau * (c2 + tau * (c3 + tau * (c4 + tau * c5))))
    v = (c1 + tau * (2.0 * c2 + tau * (3.0 * c3 + tau * (4.0 * c4 + tau * 5.0 * c5)))) / h
    a = (2.0 * c2 + tau * (6.0 * c3 + tau * (12.0 * c4 + tau * 20.0 * c5))) / (h * h)
    return p, v, a


#: a 3-vector as a list or an array
_Vector3 = Sequence[float] | np.ndarray


def _cross(a: _Vector3, b: _Vector3) -> list[float]:
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def rotation_from_log(
    q_ref: np.ndarray, r: _Vector3, rd: _Vector3, rdd: _Vector3
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(q [w, x, y, z], ω [rad/s], α [rad/s²]) of q = q_ref ⊗ exp(r/2) for a rotation vector
    ``r`` [rad] and its rates, each shape (3,); ω and α in the world frame.

    ω = R_ref·(ṙ + A·r×ṙ + B·r×(r×ṙ)) and α its time derivative, with A, B of
    :func:`exp_map_coefficients`.
    """
    theta = math.sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2])
    a, b, da, db = exp_map_coefficients(theta)
    half = 0.5 * theta
    # sin(θ/2)/θ → 1/2 at θ = 0
    k = math.sin(half) / theta if theta > 0.0 else 0.5
    rel = (math.cos(half), k * r[0], k * r[1], k * r[2])
    q = quat_multiply(q_ref, rel)
    rxv = _cross(r, rd)
    rxrxv = _cross(r, rxv)
    rxa = _cross(r, rdd)
    rxrxa = _cross(r, rxa)
    vxrxv = _cross(rd, rxv)
    rv = r[0] * rd[0] + r[1] * rd[1] + r[2] * rd[2]
    ad, bd = da * rv, db * rv
    w_local = [rd[j] + a * rxv[j] + b * rxrxv[j] for j in range(3)]
    al_local = [
        rdd[j] + ad * rxv[j] + a * rxa[j] + bd * rxrxv[j] + b * (vxrxv[j] + rxrxa[j])
        for j in range(3)
    ]
    return q, _rotate(q_ref, w_local), _rotate(q_ref, al_local)


def _cross_many(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """:func:`_cross` of rows: a × b, each (n, 3) (its formula on the columns)."""
    return np.array(_cross(a.T, b.T)).T


def rotations_from_log(
    q_ref: np.ndarray, r: np.ndarray, rd: np.ndarray, rdd: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`rotation_from_log` at n instants: rotation vectors ``r`` [rad] and their rates,
    each (n, 3): (q (n, 4), ω (n, 3), α (n, 3)), the same operations on arrays."""
    r0, r1, r2 = r[:, 0], r[:, 1], r[:, 2]
    theta = np.sqrt(r0 * r0 + r1 * r1 + r2 * r2)
    a, b, da, db = _exp_map_coefficients_many(theta)
    half = 0.5 * theta
    with np.errstate(invalid="ignore", divide="ignore"):
        k = np.where(theta > 0.0, np.sin(half) / theta, 0.5)
    # q_ref ⊗ (cos(θ/2), k·r), as quat_multiply
    pw, px, py, pz = (float(v) for v in q_ref)
    q = np.column_stack(hamilton((pw, px, py, pz), (np.cos(half), k * r0, k * r1, k * r2)))
    rxv = _cross_many(r, rd)
    rxrxv = _cross_many(r, rxv)
    rxa = _cross_many(r, rdd)
    rxrxa = _cross_many(r, rxa)
    vxrxv = _cross_many(rd, rxv)
    rv = r0 * rd[:, 0] + r1 * rd[:, 1] + r2 * rd[:, 2]
    ad, bd = (da * rv)[:, None], (db * rv)[:, None]
    a, b = a[:, None], b[:, None]
    w_local = rd + a * rxv + b * rxrxv
    al_local = rdd + ad * rxv + a * rxa + bd * rxrxv + b * (vxrxv + rxrxa)
    return q, _rotate_many(q_ref, w_local), _rotate_many(q_ref, al_local)


def _rotate_many(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    """:func:`_rotate` of rows: R(q)·v for v (n, 3) (its formula on the columns)."""
    return _rotate(q, v.T).T


def _rotate(q: np.ndarray, v: _Vector3) -> np.ndarray:
    """R(q)·v for a unit quaternion q [w, x, y, z] and v shape (3,)."""
    w, x, y, z = (float(c) for c in q)
    # v + 2w (u × v) + 2 u × (u × v), u = (x, y, z)
    tx = 2.0 * (y * v[2] - z * v[1])
    ty = 2.0 * (z * v[0] - x * v[2])
    tz = 2.0 * (x * v[1] - y * v[0])
    return np.array(
        (
            v[0] + w * tx + (y * tz - z * ty),
            v[1] + w * ty + (z * tx - x * tz),
            v[2] + w * tz + (x * ty - y * tx),
        )
    )


class Spline(Trajectory):
    """The minimum-jerk quintic spline through ``waypoints`` (see the module docstring).

    Args:
        waypoints: positions [m], shape (k, d), k ≥ 2, d = 2 or 3.
        times: arrival times [s], shape (k,), strictly increasing; ``t0 = times[0]``. Give
            exactly one of ``times`` and ``max_speed``.
        max_speed: speed limit [m/s] > 0: the times are then chosen with the pieces' durations
            in proportion to the distances between consecutive waypoints (which must differ),
            scaled so that the peak speed max |ṗ| is ``max_speed``. With zero end velocities
            and accelerations the peak speed is inversely proportional to the total, so this is
            the shortest total within the limit; otherwise it is the first total at the limit
            above the lower bound (see :func:`_times_for_speed`).
        t0: start time [s] with ``max_speed`` (default 0); with ``times`` it is ``times[0]``.
        start_velocity, end_velocity: [m/s], shape (d,), default zero.
        start_acceleration, end_acceleration: [m/s²], shape (d,), default zero.
        orientations: None (the identity throughout) or one per waypoint: all yaw angles [rad]
            (planar robots; the yaw is splined as given, not wrapped) or quaternions
            [w, x, y, z] splined in log space about the first; the angular velocity and
            acceleration are zero at both ends.

    Before ``t0`` the first waypoint is held and from ``t_end`` on the last, at rest (with
    nonzero end velocities the velocity jumps there).
    """

    def __init__(
        self,
        waypoints: ArrayLike,
        times: Sequence[float] | np.ndarray | None = None,
        max_speed: float | None = None,
        t0: float | None = None,
        start_velocity: ArrayLike | None = None,
        end_velocity: ArrayLike | None = None,
        start_acceleration: ArrayLike | None = None,
        end_acceleration: ArrayLike | None = None,
        orientations: Sequence[Orientation] | None = None,
    ) -> None:
        try:
            pts = [np.asarray(w, dtype=float) for w in waypoints]  # type: ignore[union-attr]
        except (TypeError, ValueError):
            raise ValueError(f"waypoints must be a list of positions, got {waypoints!r}") from None
        if len(pts) < 2:
            raise ValueError(f"waypoints needs at least 2 positions, got {len(pts)}")
        first = as_position(pts[0], "waypoints[0]")
        self.dim = d = first.shape[0]
        self.waypoints = np.array(
            [first] + [as_position(w, f"waypoints[{i}]", d) for i, w in enumerate(pts) if i]
        )
        self.waypoints.flags.writeable = False
        k = len(pts)
        ends_v = (
            _vector(start_velocity, "start_velocity", d),
            _vector(end_velocity, "end_velocity", d),
        )
        ends_a = (
            _vector(start_acceleration, "start_acceleration", d),
            _vector(end_acceleration, "end_acceleration", d),
        )
        if (times is None) == (max_speed is None):
            raise ValueError("give exactly one of times (a list [s]) and max_speed [m/s]")
        if times is not None:
            if t0 is not None:
                raise ValueError("t0 is times[0] when times are given; leave t0 out")
            if np.ndim(times) != 1 or len(times) != k:
                raise ValueError(
                    f"times must be a list with one time per waypoint ({k}), got {times!r}"
                )
            knots = np.array([check_time(x, f"times[{i}]") for i, x in enumerate(times)])
            if np.any(np.diff(knots) <= 0.0):
                raise ValueError(f"times must be strictly increasing, got {knots.tolist()}")
            self.max_speed: float | None = None
        else:
            start = 0.0 if t0 is None else check_time(t0, "t0")
            self.max_speed = _positive_speed(max_speed)
            with np.errstate(all="ignore"):
                knots = _times_for_speed(self.waypoints, self.max_speed, start, ends_v, ends_a)
            _check_finite(knots, "waypoints and max_speed")
        self.times = knots
        self.times.flags.writeable = False
        self.t0 = float(knots[0])
        self.duration = float(knots[-1] - knots[0])
        with np.errstate(all="ignore"):
            self.coefficients = quintic_spline(knots, self.waypoints, ends_v, ends_a)
        _check_finite(self.coefficients, "waypoints, times and end values")
        self.coefficients.flags.writeable = False
        self.start_velocity, self.end_velocity = ends_v
        self.start_acceleration, self.end_acceleration = ends_a
        self._h = [float(x) for x in np.diff(knots)]
        self._joins = [float(x) for x in knots[1:-1]]
        self._setup_orientation(orientations, k)

    def _setup_orientation(self, orientations: Sequence[Orientation] | None, k: int) -> None:
        """q_ref, the rotation-vector spline (k − 1, 6, 3) or None, and the yaw rule."""
        self.rotation_coefficients: np.ndarray | None = None
        if orientations is None:
            q, yaw = as_quaternion(None)
            self.reference_orientation, self.reference_yaw = q, yaw
            self.end_orientation, self.end_yaw = q, yaw
            self.yaw_tracks = False
            return
        try:
            n = len(orientations)
        except TypeError:
            n = -1
        if n != k:
            raise ValueError(
                f"orientations must be a list with one entry per waypoint ({k}), "
                f"got {orientations!r}"
            )
        if any(o is None for o in orientations):
            raise ValueError("orientations must not contain None; give the identity [1, 0, 0, 0]")
        names = [f"orientations[{i}]" for i in range(k)]
        if all(is_yaw(o) for o in orientations):
            yaws = [as_quaternion(o, name)[1] for o, name in zip(orientations, names, strict=True)]
            q_ref, yaw_ref = as_quaternion(yaws[0], names[0])
            logs = np.array([(0.0, 0.0, y - yaws[0]) for y in yaws])
        else:
            quats = [as_quaternion(o, name)[0] for o, name in zip(orientations, names, strict=True)]
            q_ref, yaw_ref = quats[0], as_quaternion(quats[0])[1]
            conj = quat_conjugate(q_ref)
            logs = np.array([_log_quaternion(quat_multiply(conj, q)) for q in quats])
        self.reference_orientation, self.reference_yaw = q_ref, yaw_ref
        # The yaw is defined when every orientation turns about z from a yaw reference.
        self.yaw_tracks = not math.isnan(yaw_ref) and bool(
            np.all(np.abs(logs[:, :2]) <= PURE_YAW_TOL)
        )
        if self.yaw_tracks:
            logs[:, :2] = 0.0
        if not np.any(logs):
            # one orientation held throughout
            self.end_orientation, self.end_yaw = q_ref, yaw_ref
            return
        zero = np.zeros(3)
        with np.errstate(all="ignore"):
            self.rotation_coefficients = quintic_spline(
                self.times, logs, (zero, zero), (zero, zero)
            )
        _check_finite(self.rotation_coefficients, "orientations and times")
        self.rotation_coefficients.flags.writeable = False
        end = rotation_from_log(q_ref, logs[-1], zero, zero)[0]
        end.flags.writeable = False
        self.end_orientation = end
        self.end_yaw = yaw_ref + float(logs[-1, 2]) if self.yaw_tracks else math.nan
        self.reference_yaw = yaw_ref if self.yaw_tracks else math.nan

    def peak_speed(self) -> float:
        """max |ṗ(t)| over [t0, t_end] [m/s] (exact up to polynomial root-finding)."""
        return _peak_speed(self.times, self.coefficients)

    def evaluate(self, t: float) -> TrajectoryPoint:
        zero = ZERO3[: self.dim]
        if t <= self.t0:
            return TrajectoryPoint(
                t,
                self.waypoints[0],
                zero,
                zero,
                self.reference_orientation,
                ZERO3,
                ZERO3,
                self.reference_yaw,
            )
        if t >= self.t_end:
            return TrajectoryPoint(
                t, self.waypoints[-1], zero, zero, self.end_orientation, ZERO3, ZERO3, self.end_yaw
            )
        i = _bisect_right(self._joins, t)
        h = self._h[i]
        tau = (t - float(self.times[i])) / h
        p, v, a = _evaluate_piece(self.coefficients[i], tau, h)
        rc = self.rotation_coefficients
        if rc is None:
            q, w, al, yaw = self.reference_orientation, ZERO3, ZERO3, self.reference_yaw
        else:
            r, rd, rdd = _evaluate_piece(rc[i], tau, h)
            q, w, al = rotation_from_log(self.reference_orientation, r, rd, rdd)
            yaw = self.reference_yaw + r[2] if self.yaw_tracks else math.nan
        return TrajectoryPoint(t, np.array(p), np.array(v), np.array(a), q, w, al, yaw)

    def evaluate_many(self, times: ArrayLike) -> TrajectoryPoints:
        t = as_times(times)
        out = TrajectoryPoints.constant(
            t,
            TrajectoryPoint(
                0.0,
                self.waypoints[-1],
                ZERO3[: self.dim],
                ZERO3[: self.dim],
                self.end_orientation,
                ZERO3,
                ZERO3,
                self.end_yaw,
            ),
        )
        before = t <= self.t0
        out.position[before] = self.waypoints[0]
        out.orientation[before] = self.reference_orientation
        out.yaw[before] = self.reference_yaw
        inside = ~(before | (t >= self.t_end))  # (NaN: inside, as evaluate)
        if not inside.any():
            return out
        ti = t[inside]
        i = np.searchsorted(np.asarray(self._joins), ti, side="right")  # (NaN: the last piece)
        h = np.asarray(self._h)[i]
        tau = (ti - self.times[i]) / h
        out.position[inside], out.velocity[inside], out.acceleration[inside] = _evaluate_pieces(
            self.coefficients[i], tau, h
        )
        rc = self.rotation_coefficients
        if rc is not None:
            r, rd, rdd = _evaluate_pieces(rc[i], tau, h)
            q, w, al = rotations_from_log(self.reference_orientation, r, rd, rdd)
            out.orientation[inside], out.angular_velocity[inside] = q, w
            out.angular_acceleration[inside] = al
            out.yaw[inside] = self.reference_yaw + r[:, 2] if self.yaw_tracks else math.nan
        else:
            out.orientation[inside] = self.reference_orientation
            out.yaw[inside] = self.reference_yaw
        return out


def _bisect_right(joins: list[float], t: float) -> int:
    """``bisect.bisect_right(joins, t)`` written out as the compiled kernel does it (NaN: all)."""
    lo, hi = 0, len(joins)
    while lo < hi:
        mid = (lo + hi) // 2
        if t < joins[mid]:
            hi = mid
        else:
            lo = mid + 1
    return lo


def _check_finite(values: np.ndarray, what: str) -> None:
    if not np.all(np.isfinite(values)):
        raise ValueError(
            f"the spline through these {what} overflows floating point; use positions of "
            "metres and times of seconds on the scale of the robot"
        )


def _positive_speed(value: Any) -> float:
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"max_speed must be a number [m/s], got {value!r}") from None
    if not (math.isfinite(x) and x > 0.0):
        raise ValueError(f"max_speed must be finite and > 0 [m/s], got {x}")
    return x


def _times_for_speed(
    points: np.ndarray,
    max_speed: float,
    t0: float,
    ends_v: tuple[np.ndarray, np.ndarray],
    ends_a: tuple[np.ndarray, np.ndarray],
) -> np.ndarray:
    """Knot times [s] with durations ∝ the distances between the points, scaled to a total T
    whose peak speed is ``max_speed``.

    T = L/max_speed (L the sum of the distances) is a lower bound: the path is at least L long,
    so its mean speed, and hence its peak, is at least max_speed there. T doubles until the
    peak is within the limit, then bisection narrows [T_lo, T_hi] to :data:`_SPEED_SEARCH_RTOL`
    and returns T_hi (within the limit). With zero end rates the peak is ∝ 1/T, so T_hi is the
    shortest admissible total; nonzero end rates add terms that do not scale so, and a shorter
    admissible total below the first doubling interval is then not excluded.
    """
    chords = np.linalg.norm(np.diff(points, axis=0), axis=1)
    if np.any(chords == 0.0):
        i = int(np.argmin(chords))
        raise ValueError(
            f"max_speed needs distinct consecutive waypoints, but waypoints[{i}] and "
            f"waypoints[{i + 1}] coincide; give times instead"
        )
    if max(float(np.linalg.norm(ends_v[0])), float(np.linalg.norm(ends_v[1]))) >= max_speed:
        raise ValueError(
            f"start_velocity and end_velocity must be slower than max_speed = {max_speed} m/s"
        )
    fractions = np.concatenate(((0.0,), np.cumsum(chords))) / float(np.sum(chords))

    def peak(total: float) -> float:
        knots = fractions * total
        coef = quintic_spline(knots, points, ends_v, ends_a)
        _check_finite(coef, "waypoints and max_speed")
        return _peak_speed(knots, coef)

    lo = float(np.sum(chords)) / max_speed
    hi = lo
    for _ in range(60):
        if peak(hi) <= max_speed:
            break
        lo, hi = hi, 2.0 * hi
    else:
        raise ValueError(
            f"no duration keeps the peak speed within max_speed = {max_speed} m/s with these "
            "end accelerations; raise max_speed or give times"
        )
    while hi - lo > _SPEED_SEARCH_RTOL * hi:
        mid = 0.5 * (lo + hi)
        if peak(mid) <= max_speed:
            hi = mid
        else:
            lo = mid
    return t0 + fractions * hi


# ------------------------------------------------------------------------- scenario configuration
Number = float  # TOML ints are accepted where floats are expected (strict mode allows int → float)


class SplineConfig(BaseModel):
    """``[trajectory]`` with ``type = "spline"``: the arguments of :class:`Spline` (units there)."""

    model_config = ConfigDict(strict=True, extra="forbid", allow_inf_nan=False, frozen=True)

    type: Literal["spline"]
    waypoints: list[list[Number]] = Field(min_length=2)
    """positions [m], each 2 or 3 numbers"""
    times: list[Number] | None = None
    """arrival times [s], one per waypoint, strictly increasing"""
    max_speed: Number | None = Field(default=None, gt=0)
    """[m/s]: choose the times instead"""
    t0: Number | None = None
    """[s], with max_speed"""
    start_velocity: list[Number] | None = None
    end_velocity: list[Number] | None = None
    start_acceleration: list[Number] | None = None
    end_acceleration: list[Number] | None = None
    orientations: list[Number | list[Number]] | None = None
    """one per waypoint: yaw angles [rad] or quaternions [w, x, y, z]"""

    @field_validator("waypoints")
    @classmethod
    def _same_dimension(cls, value: list[list[float]]) -> list[list[float]]:
        d = len(value[0])
        if d not in (2, 3):
            raise ValueError(f"each waypoint must have 2 or 3 components, waypoints[0] has {d}")
        for i, w in enumerate(value):
            if len(w) != d:
                raise ValueError(f"waypoints[{i}] has {len(w)} components, waypoints[0] has {d}")
        return value

    @field_validator("times", "orientations")
    @classmethod
    def _one_per_waypoint(cls, value: list[Any] | None, info: ValidationInfo) -> list[Any] | None:
        k = len(info.data.get("waypoints") or ())
        if value is not None and k and len(value) != k:
            raise ValueError(f"must have one entry per waypoint ({k}), got {len(value)}")
        return value

    @field_validator("start_velocity", "end_velocity", "start_acceleration", "end_acceleration")
    @classmethod
    def _like_waypoints(cls, value: list[float] | None, info: ValidationInfo) -> list[float] | None:
        waypoints = info.data.get("waypoints")
        if value is not None and waypoints and len(value) != len(waypoints[0]):
            raise ValueError(f"must have {len(waypoints[0])} components like the waypoints")
        return value

    @model_validator(mode="after")
    def _times_or_speed(self) -> SplineConfig:
        if (self.times is None) == (self.max_speed is None):
            raise ValueError("give exactly one of times and max_speed")
        if self.times is not None and self.t0 is not None:
            raise ValueError("t0 is times[0] when times are given; leave t0 out")
        return self

    def build(self) -> Spline:
        """The trajectory (raises ValueError for what only the construction finds)."""
        return Spline(**self.model_dump(exclude={"type"}))
