"""Compiled smooth trajectories: :class:`~cablesim.trajectories.Spline` and
:class:`~cablesim.trajectories.FigureEight` in the table of :mod:`cablesim.compiled.trajectories`.

Both fill the same :data:`~cablesim.compiled.trajectories.TrajectoryParams` tuple as every other
compiled trajectory (so the loop compiles once for all); :func:`smooth_kernel` is called by
``trajectory_kernel`` for the kind codes here and reads the table as laid out below. It repeats
the Python ``evaluate`` operations in the same order, so the kernel's point equals the Python one
up to the ≤ 1 ulp by which compiled cos/sin may differ.

Spline, S pieces, P = 1 + 6·S rows:

- row 0: scalars (t0, t_end, has rotation, yaw tracks, –, –, reference yaw, end yaw, –); a the
  first waypoint, b the last [m]; q0 the reference orientation, q0 of row 1 the end orientation.
- rows 1 + 6·i + m (m = 0…5) for piece i: a the position coefficient c_m [m] and axis the
  rotation-vector coefficient [rad] of τᵐ; scalars (knot time t_i [s], duration h_i [s]) on the
  row m = 0. joins are the interior knot times.

Figure-eight, one row: scalars (t0 [s], ramp time [s], rate Ω [rad/s], duration [s],
sweep 2π·laps [rad], –, yaw [rad], –, –); a the centre, b = (w/2)·u, c = (h/2)·v [m]; q0 the
orientation.
"""

from __future__ import annotations

import math
from typing import Any

import numba
import numpy as np

__all__ = [
    "KIND_FIGURE_EIGHT",
    "KIND_SMOOTH",
    "KIND_SPLINE",
    "SERIES_BELOW",
    "compile_smooth",
    "smooth_kernel",
]

#: params[0] of a spline (kind codes from here on are this module's)
KIND_SPLINE = 3
#: params[0] of a figure-eight
KIND_FIGURE_EIGHT = 4
#: the first kind code :func:`smooth_kernel` handles
KIND_SMOOTH = KIND_SPLINE

# The same series as cablesim.trajectories.spline (kept here: the kernel cache is stamped with
# this package's sources only); tests check that they agree.
SERIES_BELOW = 0.5
_N_SERIES = 8
_SA = np.array([(-1) ** n / math.factorial(2 * n + 2) for n in range(_N_SERIES)])
_SB = np.array([(-1) ** n / math.factorial(2 * n + 3) for n in range(_N_SERIES)])
_SDA = np.array([(-1) ** n * 2 * n / math.factorial(2 * n + 2) for n in range(1, _N_SERIES + 1)])
_SDB = np.array([(-1) ** n * 2 * n / math.factorial(2 * n + 3) for n in range(1, _N_SERIES + 1)])

# scalars columns of the header rows
_T0 = 0
_TEND = 1  # spline: t_end [s]; figure-eight: ramp time [s]
_ROT = 2  # spline: 1.0 when the orientation turns; figure-eight: rate Ω [rad/s]
_TRACK = 3  # spline: 1.0 when the yaw follows r_z; figure-eight: duration [s]
_SWEEP = 4  # figure-eight: 2π·laps [rad]
_YAW0 = 6  # reference / fixed yaw [rad] (NaN: none), the column trajectory_kernel uses
_YAWEND = 7  # spline: end yaw [rad]
_NO_NRT: dict[str, Any] = {"_nrt": False}


@numba.njit(cache=True, **_NO_NRT)
def _horner(coefficients, x):
    acc = 0.0
    for j in range(coefficients.shape[0] - 1, -1, -1):
        acc = acc * x + coefficients[j]
    return acc


@numba.njit(cache=True, **_NO_NRT)
def _exp_map_coefficients(theta):
    """exp_map_coefficients of cablesim.trajectories.spline."""
    if theta < SERIES_BELOW:
        x = theta * theta
        return _horner(_SA, x), _horner(_SB, x), _horner(_SDA, x), _horner(_SDB, x)
    s = math.sin(theta)
    c = math.cos(theta)
    t2 = theta * theta
    a = (1.0 - c) / t2
    b = (theta - s) / (t2 * theta)
    da = (s / theta - 2.0 * a) / t2
    db = (a - 3.0 * b) / t2
    return a, b, da, db


@numba.njit(cache=True, **_NO_NRT)
def _bisect(joins, t):
    lo = 0
    hi = joins.shape[0]
    while lo < hi:
        mid = (lo + hi) // 2
        if t < joins[mid]:
            hi = mid
        else:
            lo = mid + 1
    return lo


@numba.njit(cache=True, **_NO_NRT)
def _piece(coef, row, k, tau, h):
    """(x, ẋ, ẍ) of coordinate ``k`` of the quintic in rows row…row+5 of ``coef``."""
    c0 = coef[row, k]
    c1 = coef[row + 1, k]
    c2 = coef[row + 2, k]
    c3 = coef[row + 3, k]
    c4 = coef[row + 4, k]
    c5 = coef[row + 5, k]
    p = c0 + tau * (c1 + tau * (c2 + tau * (c3 + tau * (c4 + tau * c5))))
    v = (c1 + tau * (2.0 * c2 + tau * (3.0 * c3 + tau * (4.0 * c4 + tau * 5.0 * c5)))) / h
    a = (2.0 * c2 + tau * (6.0 * c3 + tau * (12.0 * c4 + tau * 20.0 * c5))) / (h * h)
    return p, v, a


@numba.njit(cache=True, **_NO_NRT)
def _rotate_into(q, vx, vy, vz, out):
    """out = R(q)·v, as cablesim.trajectories.spline._rotate."""
    w = q[0, 0]
    x = q[0, 1]
    y = q[0, 2]
    z = q[0, 3]
    tx = 2.0 * (y * vz - z * vy)
    ty = 2.0 * (z * vx - x * vz)
    tz = 2.0 * (x * vy - y * vx)
    out[0] = vx + w * tx + (y * tz - z * ty)
    out[1] = vy + w * ty + (z * tx - x * tz)
    out[2] = vz + w * tz + (x * ty - y * tx)


@numba.njit(cache=True, **_NO_NRT)
def _cross(ax, ay, az, bx, by, bz):
    return ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx


@numba.njit(cache=True, **_NO_NRT)
def _spline(t, joins, scalars, a, b, q0, axis, ref):
    """Spline.evaluate."""
    d = a.shape[1]
    if t <= scalars[0, _T0] or t >= scalars[0, _TEND]:
        start = t <= scalars[0, _T0]
        for k in range(d):
            ref.position[k] = a[0, k] if start else b[0, k]
            ref.velocity[k] = 0.0
            ref.acceleration[k] = 0.0
        qrow = 0 if start else 1
        for k in range(4):
            ref.orientation[k] = q0[qrow, k]
        for k in range(3):
            ref.angular_velocity[k] = 0.0
            ref.angular_acceleration[k] = 0.0
        ref.yaw[0] = scalars[0, _YAW0] if start else scalars[0, _YAWEND]
        return
    i = _bisect(joins, t)
    row = 1 + 6 * i
    h = scalars[row, 1]
    tau = (t - scalars[row, 0]) / h
    for k in range(d):
        p, v, acc = _piece(a, row, k, tau, h)
        ref.position[k] = p
        ref.velocity[k] = v
        ref.acceleration[k] = acc
    if scalars[0, _ROT] == 0.0:
        for k in range(4):
            ref.orientation[k] = q0[0, k]
        for k in range(3):
            ref.angular_velocity[k] = 0.0
            ref.angular_acceleration[k] = 0.0
        ref.yaw[0] = scalars[0, _YAW0]
        return
    r0, rd0, rdd0 = _piece(axis, row, 0, tau, h)
    r1, rd1, rdd1 = _piece(axis, row, 1, tau, h)
    r2, rd2, rdd2 = _piece(axis, row, 2, tau, h)
    # rotation_from_log
    theta = math.sqrt(r0 * r0 + r1 * r1 + r2 * r2)
    ca, cb, cda, cdb = _exp_map_coefficients(theta)
    half = 0.5 * theta
    kk = math.sin(half) / theta if theta > 0.0 else 0.5
    qw = math.cos(half)
    qx = kk * r0
    qy = kk * r1
    qz = kk * r2
    pw = q0[0, 0]
    px = q0[0, 1]
    py = q0[0, 2]
    pz = q0[0, 3]
    ref.orientation[0] = pw * qw - px * qx - py * qy - pz * qz
    ref.orientation[1] = pw * qx + px * qw + py * qz - pz * qy
    ref.orientation[2] = pw * qy - px * qz + py * qw + pz * qx
    ref.orientation[3] = pw * qz + px * qy - py * qx + pz * qw
    vx, vy, vz = _cross(r0, r1, r2, rd0, rd1, rd2)
    wx, wy, wz = _cross(r0, r1, r2, vx, vy, vz)
    ax, ay, az = _cross(r0, r1, r2, rdd0, rdd1, rdd2)
    bx, by, bz = _cross(r0, r1, r2, ax, ay, az)
    ux, uy, uz = _cross(rd0, rd1, rd2, vx, vy, vz)
    rv = r0 * rd0 + r1 * rd1 + r2 * rd2
    ad = cda * rv
    bd = cdb * rv
    _rotate_into(
        q0,
        rd0 + ca * vx + cb * wx,
        rd1 + ca * vy + cb * wy,
        rd2 + ca * vz + cb * wz,
        ref.angular_velocity,
    )
    _rotate_into(
        q0,
        rdd0 + ad * vx + ca * ax + bd * wx + cb * (ux + bx),
        rdd1 + ad * vy + ca * ay + bd * wy + cb * (uy + by),
        rdd2 + ad * vz + ca * az + bd * wz + cb * (uz + bz),
        ref.angular_acceleration,
    )
    ref.yaw[0] = scalars[0, _YAW0] + r2 if scalars[0, _TRACK] != 0.0 else math.nan


@numba.njit(cache=True, **_NO_NRT)
def _ramp(om, tr, tau):
    t2 = tau * tau
    th = om * tr * t2 * t2 * (2.5 + tau * (-3.0 + tau))
    thd = om * t2 * tau * (10.0 + tau * (-15.0 + 6.0 * tau))
    thdd = om / tr * t2 * (30.0 + tau * (-60.0 + 30.0 * tau))
    return th, thd, thdd


@numba.njit(cache=True, **_NO_NRT)
def _figure_eight(t, scalars, a, b, c, q0, ref):
    """FigureEight.evaluate."""
    x = t - scalars[0, _T0]
    tr = scalars[0, _TEND]
    om = scalars[0, _ROT]
    duration = scalars[0, _TRACK]
    sweep = scalars[0, _SWEEP]
    if x <= 0.0:
        th, thd, thdd = 0.0, 0.0, 0.0
    elif x >= duration:
        th, thd, thdd = sweep, 0.0, 0.0
    elif x < tr:
        th, thd, thdd = _ramp(om, tr, x / tr)
    elif duration - x < tr:
        th, thd, thdd = _ramp(om, tr, (duration - x) / tr)
        th = sweep - th
        thdd = -thdd
    else:
        th, thd, thdd = om * (x - 0.5 * tr), om, 0.0
    s1 = math.sin(th)
    c1 = math.cos(th)
    s2 = math.sin(2.0 * th)
    c2 = math.cos(2.0 * th)
    thd2 = thd * thd
    for k in range(a.shape[1]):
        bu = b[0, k]
        cv = c[0, k]
        d1 = bu * c1 + 2.0 * cv * c2
        d2 = -bu * s1 - 4.0 * cv * s2
        ref.position[k] = a[0, k] + bu * s1 + cv * s2
        ref.velocity[k] = thd * d1
        ref.acceleration[k] = thdd * d1 + thd2 * d2
    for k in range(4):
        ref.orientation[k] = q0[0, k]
    for k in range(3):
        ref.angular_velocity[k] = 0.0
        ref.angular_acceleration[k] = 0.0
    ref.yaw[0] = scalars[0, _YAW0]


@numba.njit(cache=True, **_NO_NRT)
def smooth_kernel(kind, t, joins, scalars, a, b, c, q0, axis, ref):
    """Fill ``ref`` with the point at ``t`` [s] of a trajectory of ``kind`` ≥
    :data:`KIND_SMOOTH`, from the table arrays of ``TrajectoryParams``. Allocates nothing."""
    ref.t[0] = t
    if kind == KIND_SPLINE:
        _spline(t, joins, scalars, a, b, q0, axis, ref)
    else:
        _figure_eight(t, scalars, a, b, c, q0, ref)


def _table(pieces: int, d: int) -> tuple[np.ndarray, ...]:
    """Zeroed (laws, scalars, a, b, c, q0, axis) of ``pieces`` rows."""
    return (
        np.zeros(pieces, dtype=np.int64),
        np.zeros((pieces, 9)),
        np.zeros((pieces, d)),
        np.zeros((pieces, d)),
        np.zeros((pieces, d)),
        np.zeros((pieces, 4)),
        np.zeros((pieces, 3)),
    )


def compile_smooth(trajectory: Any) -> tuple[Any, ...] | None:
    """The ``TrajectoryParams`` of a :class:`Spline` or :class:`FigureEight` (exact types), or
    ``None`` for anything else. The tables are copies."""
    from cablesim.trajectories.figure_eight import FigureEight
    from cablesim.trajectories.spline import Spline

    cls = type(trajectory)
    if cls is Spline:
        d = trajectory.dim
        coef = trajectory.coefficients
        pieces = coef.shape[0]
        laws, scalars, a, b, c, q0, axis = _table(1 + 6 * pieces, d)
        head = scalars[0]
        head[_T0] = trajectory.t0
        head[_TEND] = trajectory.t_end
        rot = trajectory.rotation_coefficients
        head[_ROT] = 0.0 if rot is None else 1.0
        head[_TRACK] = 1.0 if trajectory.yaw_tracks else 0.0
        head[_YAW0] = trajectory.reference_yaw
        head[_YAWEND] = trajectory.end_yaw
        a[0] = trajectory.waypoints[0]
        b[0] = trajectory.waypoints[-1]
        q0[0] = trajectory.reference_orientation
        q0[1] = trajectory.end_orientation
        times = trajectory.times
        for i in range(pieces):
            row = 1 + 6 * i
            a[row : row + 6] = coef[i]
            if rot is not None:
                axis[row : row + 6] = rot[i]
            scalars[row, 0] = times[i]
            scalars[row, 1] = times[i + 1] - times[i]
        joins = np.ascontiguousarray(times[1:-1], dtype=np.float64).copy()
        return (KIND_SPLINE, joins, laws, scalars, a, b, c, q0, axis)
    if cls is FigureEight:
        d = trajectory.dim
        laws, scalars, a, b, c, q0, axis = _table(1, d)
        head = scalars[0]
        head[_T0] = trajectory.t0
        head[_TEND] = trajectory.ramp_time
        head[_ROT] = trajectory.rate
        head[_TRACK] = trajectory.duration
        head[_SWEEP] = trajectory.sweep
        point = trajectory.evaluate(trajectory.t0)
        head[_YAW0] = point.yaw
        q0[0] = point.orientation
        for k, (x0, bu, cv) in enumerate(trajectory.components):
            a[0, k], b[0, k], c[0, k] = x0, bu, cv
        return (KIND_FIGURE_EIGHT, np.zeros(0), laws, scalars, a, b, c, q0, axis)
    return None
