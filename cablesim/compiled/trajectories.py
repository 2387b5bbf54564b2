"""Compiled reference trajectories: :meth:`Trajectory.evaluate` as one numba kernel.

Every covered trajectory is a table of pieces that one kernel, :func:`trajectory_kernel`, reads:
the piece in force at ``t`` is found by the same ``bisect_right`` on the interior join times as
:class:`~cablesim.trajectories.MultiWaypoint` uses, and its numbers come from the same
operations, in the same order, as the Python classes (so the kernel's point equals
``evaluate(t)`` to the last bit, up to the ≤ 1 ulp by which the compiled cos/sin may differ
from Python's). Every compiled trajectory has the same kernel and a ``params`` tuple of the same
types (:data:`TrajectoryParams`), so a compiled loop that takes one compiles once for all.

Covered (exact type, not subclasses):

- :class:`~cablesim.trajectories.Hold` and :class:`~cablesim.trajectories.Step`: constant pieces.
- :class:`~cablesim.trajectories.StraightLine`, :class:`~cablesim.trajectories.QuinticLine` and
  :class:`~cablesim.trajectories.LSPB` with a :class:`~cablesim.trajectories.QuinticTimeLaw` or
  :class:`~cablesim.trajectories.LSPBTimeLaw` and a
  :class:`~cablesim.trajectories.FixedAxisRotation` (any orientation path, 2-D or 3-D).
- :class:`~cablesim.trajectories.QuinticCircle` (any basis, turns and fixed orientation).
- :class:`~cablesim.trajectories.MultiWaypoint` whose segments are covered straight lines.
- :class:`~cablesim.trajectories.Spline` and :class:`~cablesim.trajectories.FigureEight`: kind
  codes and table layout in :mod:`cablesim.compiled.trajectories_smooth`.

Anything else (another class, a subclass, a user-written time law or rotation) gives ``None``:
the caller then evaluates the trajectory in Python. The tables are copies taken when compiling:
changing the trajectory object afterwards does not change the kernel's point.
"""

from __future__ import annotations

import math
from typing import Any

import numba
import numpy as np

from cablesim.compiled.buffers import CompiledTrajectory
from cablesim.compiled.trajectories_smooth import KIND_SMOOTH, compile_smooth, smooth_kernel
from cablesim.trajectories.circle import QuinticCircle
from cablesim.trajectories.constant import Hold, Step
from cablesim.trajectories.line import LSPB, QuinticLine, StraightLine
from cablesim.trajectories.rotation import FixedAxisRotation
from cablesim.trajectories.time_law import LSPBTimeLaw, QuinticTimeLaw
from cablesim.trajectories.waypoints import MultiWaypoint

__all__ = [
    "KIND_CIRCLE",
    "KIND_CONSTANT",
    "KIND_LINE",
    "LAW_LSPB",
    "LAW_QUINTIC",
    "TrajectoryParams",
    "compile_trajectory",
    "trajectory_kernel",
]

#: params[0]: the pieces are constant points (Hold, Step)
KIND_CONSTANT = 0
#: params[0]: the pieces are straight lines with a time law and a fixed-axis rotation
KIND_LINE = 1
#: params[0]: one circle with the quintic law on its polar angle
KIND_CIRCLE = 2

#: params[2][i]: piece i follows the quintic law
LAW_QUINTIC = 0
#: params[2][i]: piece i follows the linear segment with parabolic blends
LAW_LSPB = 1

# Columns of the per-piece scalar table params[3], shape (pieces, _NCOL).
_T0 = 0  # start of the time law [s]
_DUR = 1  # duration T of the time law [s]
_TB = 2  # LSPB blend time t_b [s]
_ACC = 3  # LSPB blend acceleration [1/s²]
_RATE = 4  # LSPB cruise rate [1/s]
_ANGLE = 5  # total rotation angle [rad] (line) or sweep 2π·turns [rad] (circle)
_YAW0 = 6  # yaw at the start of the piece [rad] (NaN: no yaw)
_YAWGAIN = 7  # d yaw / d s [rad] (line)
_THETA0 = 8  # start polar angle θ0 [rad] (circle)
_NCOL = 9

# The kernels are compiled without numba's reference-counting runtime (``_nrt=False``): they
# allocate nothing, and without it a call saves the ~15 atomic incref/decref pairs on the
# arrays of ``params`` and ``ref`` (≈ 150 ns of a ≈ 180 ns call).
_NO_NRT: dict[str, Any] = {"_nrt": False}

#: (kind int64, joins (J,) [s], laws (P,) int64, scalars (P, 9), a (P, d), b (P, d), c (P, d),
#: q0 (P, 4), axis (P, 3)); P pieces, J = P − 1 interior join times. Constant pieces: a the
#: position [m], q0 the orientation; lines: a the start [m], b the displacement end − start [m],
#: q0 the start orientation, axis the world rotation axis; circle: a the centre [m], b = R·u,
#: c = R·v [m]. Unused arrays are zeros.
TrajectoryParams = tuple[
    int,
    np.ndarray,
    np.ndarray,
    np.ndarray,
    np.ndarray,
    np.ndarray,
    np.ndarray,
    np.ndarray,
    np.ndarray,
]


@numba.njit(cache=True, **_NO_NRT)
def _piece(joins, t):
    """``bisect.bisect_right(joins, t)``: the number of join times ≤ ``t`` (NaN: all)."""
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
def _time_law(law, scalars, i, t):
    """(s [-], ṡ [1/s], s̈ [1/s²]) of :meth:`TimeLaw.evaluate` for piece ``i``."""
    T = scalars[i, _DUR]
    tau = (t - scalars[i, _T0]) / T
    if tau <= 0.0:
        return 0.0, 0.0, 0.0
    if tau >= 1.0:
        return 1.0, 0.0, 0.0
    if law == LAW_QUINTIC:
        t2 = tau * tau
        s = t2 * tau * (10.0 + tau * (-15.0 + 6.0 * tau))
        sd = t2 * (30.0 + tau * (-60.0 + 30.0 * tau)) / T
        sdd = tau * (60.0 + tau * (-180.0 + 120.0 * tau)) / (T * T)
        return s, sd, sdd
    tt = tau * T
    tb = scalars[i, _TB]
    a = scalars[i, _ACC]
    v = scalars[i, _RATE]
    if tt < tb:
        return 0.5 * a * tt * tt, a * tt, a
    if tt <= T - tb:
        return v * (tt - 0.5 * tb), v, 0.0
    r = T - tt
    return 1.0 - 0.5 * a * r * r, a * r, -a


@numba.njit(cache=True, **_NO_NRT)
def trajectory_kernel(t, params, ref):
    """Fill ``ref`` (:class:`~cablesim.compiled.buffers.KReference` of dimension d) with the
    trajectory's point at ``t`` [s]: position [m] (d,), velocity [m/s] (d,), acceleration
    [m/s²] (d,), orientation [w, x, y, z] (4,), world angular velocity [rad/s] (3,) and
    acceleration [rad/s²] (3,), yaw [rad] (1,) and ``t`` (1,).

    ``params``: :data:`TrajectoryParams`. Raises ValueError when ``ref``'s dimension is not the
    trajectory's d. Allocates nothing.
    """
    kind, joins, laws, scalars, a, b, c, q0, axis = params
    d = a.shape[1]
    if ref.position.shape[0] != d:
        raise ValueError("KReference dimension differs from the trajectory's")
    if kind >= KIND_SMOOTH:
        smooth_kernel(kind, t, joins, scalars, a, b, c, q0, axis, ref)
        return
    i = _piece(joins, t)
    ref.t[0] = t
    s, sd, sdd = 0.0, 0.0, 0.0
    if kind != KIND_CONSTANT:
        s, sd, sdd = _time_law(laws[i], scalars, i, t)
    if kind == KIND_CIRCLE:
        # QuinticCircle.evaluate
        sweep = scalars[i, _ANGLE]
        th = scalars[i, _THETA0] + sweep * s
        thd = sweep * sd
        thdd = sweep * sdd
        cs = math.cos(th)
        sn = math.sin(th)
        centripetal = -thd * thd
        for k in range(d):
            u = b[i, k]
            w = c[i, k]
            er = u * cs + w * sn
            et = w * cs - u * sn
            ref.position[k] = a[i, k] + er
            ref.velocity[k] = thd * et
            ref.acceleration[k] = thdd * et + centripetal * er
    elif kind == KIND_LINE:
        # StraightLine.evaluate
        for k in range(d):
            delta = b[i, k]
            ref.position[k] = delta * s + a[i, k]
            ref.velocity[k] = delta * sd
            ref.acceleration[k] = delta * sdd
    else:
        for k in range(d):
            ref.position[k] = a[i, k]
            ref.velocity[k] = 0.0
            ref.acceleration[k] = 0.0
    angle = scalars[i, _ANGLE]
    if kind == KIND_LINE and angle != 0.0:
        # FixedAxisRotation.evaluate of a turning path
        ref.yaw[0] = scalars[i, _YAW0] + s * scalars[i, _YAWGAIN]
        half = 0.5 * s * angle
        ch = math.cos(half)
        sh = math.sin(half)
        ux = sh * axis[i, 0]
        uy = sh * axis[i, 1]
        uz = sh * axis[i, 2]
        w0 = q0[i, 0]
        x0 = q0[i, 1]
        y0 = q0[i, 2]
        z0 = q0[i, 3]
        ref.orientation[0] = ch * w0 - ux * x0 - uy * y0 - uz * z0
        ref.orientation[1] = ch * x0 + ux * w0 + uy * z0 - uz * y0
        ref.orientation[2] = ch * y0 - ux * z0 + uy * w0 + uz * x0
        ref.orientation[3] = ch * z0 + ux * y0 - uy * x0 + uz * w0
        rate = sd * angle
        accel = sdd * angle
        for k in range(3):
            ref.angular_velocity[k] = axis[i, k] * rate
            ref.angular_acceleration[k] = axis[i, k] * accel
    else:
        # a fixed orientation (constant pieces, circles, lines that do not turn)
        ref.yaw[0] = scalars[i, _YAW0]
        for k in range(4):
            ref.orientation[k] = q0[i, k]
        for k in range(3):
            ref.angular_velocity[k] = 0.0
            ref.angular_acceleration[k] = 0.0


class _Table:
    """The piece table while it is being filled (P pieces of dimension d)."""

    def __init__(self, pieces: int, d: int) -> None:
        self.laws = np.zeros(pieces, dtype=np.int64)
        self.scalars = np.zeros((pieces, _NCOL))
        self.a = np.zeros((pieces, d))
        self.b = np.zeros((pieces, d))
        self.c = np.zeros((pieces, d))
        self.q0 = np.zeros((pieces, 4))
        self.axis = np.zeros((pieces, 3))

    def params(self, kind: int, joins: Any) -> TrajectoryParams:
        j = np.ascontiguousarray(np.asarray(joins, dtype=np.float64).reshape(-1)).copy()
        return (kind, j, self.laws, self.scalars, self.a, self.b, self.c, self.q0, self.axis)


def _set_law(table: _Table, i: int, law: Any) -> bool:
    """Piece ``i``'s time law into the table; False for a law the kernel does not cover."""
    row = table.scalars[i]
    if type(law) is QuinticTimeLaw:
        table.laws[i] = LAW_QUINTIC
    elif type(law) is LSPBTimeLaw:
        table.laws[i] = LAW_LSPB
        row[_TB] = law.blend_time
        row[_ACC] = law.blend_acceleration
        row[_RATE] = law.rate
    else:
        return False
    row[_T0] = law.t0
    row[_DUR] = law.duration
    return True


def _set_line(table: _Table, i: int, line: Any) -> bool:
    """Piece ``i`` = the straight line ``line``; False when it is not covered."""
    if type(line) not in (StraightLine, QuinticLine, LSPB):
        return False
    rot = line.rotation
    if type(rot) is not FixedAxisRotation or not _set_law(table, i, line.time_law):
        return False
    if line.start.shape[0] != table.a.shape[1]:
        return False
    table.a[i] = line.start
    table.b[i] = line.delta
    table.q0[i] = rot.start
    table.axis[i] = rot.axis
    row = table.scalars[i]
    row[_ANGLE] = rot.angle
    row[_YAW0] = rot.start_yaw
    # the gain FixedAxisRotation computes: angle·a_z
    row[_YAWGAIN] = rot.angle * float(rot.axis[2])
    return True


def _set_point(table: _Table, i: int, point: Any) -> None:
    table.a[i] = point.position
    table.q0[i] = point.orientation
    table.scalars[i, _YAW0] = point.yaw


def _set_point_orientation(table: _Table, i: int, point: Any) -> None:
    table.q0[i] = point.orientation
    table.scalars[i, _YAW0] = point.yaw


def compile_trajectory(trajectory: Any) -> CompiledTrajectory | None:
    """The compiled ``trajectory``: :func:`trajectory_kernel` with its :data:`TrajectoryParams`,
    or ``None`` for a trajectory the kernel does not cover (see the module docstring).

    The kernel's ``ref`` must be a :class:`~cablesim.compiled.buffers.KReference` of dimension
    ``trajectory.dim`` (e.g. ``kernel_reference(trajectory.evaluate(t0))``).
    """
    cls = type(trajectory)
    if cls is Hold:
        table = _Table(1, trajectory.dim)
        _set_point(table, 0, trajectory.evaluate(0.0))
        return CompiledTrajectory(trajectory_kernel, table.params(KIND_CONSTANT, ()))
    if cls is Step:
        # evaluate(t) is the start point for t < t_step and the end point from t_step on
        table = _Table(2, trajectory.dim)
        _set_point(table, 0, trajectory.evaluate(-math.inf))
        _set_point(table, 1, trajectory.evaluate(trajectory.t0))
        return CompiledTrajectory(trajectory_kernel, table.params(KIND_CONSTANT, (trajectory.t0,)))
    if cls is QuinticCircle:
        if type(trajectory.time_law) is not QuinticTimeLaw:
            return None
        d = trajectory.dim
        table = _Table(1, d)
        _set_law(table, 0, trajectory.time_law)
        u, v = trajectory.basis
        radius = trajectory.radius
        for k in range(d):
            # the (c_k, R·u_k, R·v_k) that QuinticCircle evaluates with
            table.a[0, k] = float(trajectory.center[k])
            table.b[0, k] = radius * float(u[k])
            table.c[0, k] = radius * float(v[k])
        row = table.scalars[0]
        row[_ANGLE] = trajectory.sweep
        row[_THETA0] = trajectory.start_angle
        # the orientation is fixed: the point's at any time
        _set_point_orientation(table, 0, trajectory.evaluate(trajectory.t0))
        return CompiledTrajectory(trajectory_kernel, table.params(KIND_CIRCLE, ()))
    if cls in (StraightLine, QuinticLine, LSPB):
        table = _Table(1, trajectory.dim)
        if not _set_line(table, 0, trajectory):
            return None
        return CompiledTrajectory(trajectory_kernel, table.params(KIND_LINE, ()))
    if cls is MultiWaypoint:
        segments = trajectory.segments
        table = _Table(len(segments), trajectory.dim)
        for i, segment in enumerate(segments):
            if not _set_line(table, i, segment):
                return None
        # the interior arrival times MultiWaypoint bisects on
        return CompiledTrajectory(
            trajectory_kernel, table.params(KIND_LINE, trajectory.times[1:-1])
        )
    smooth = compile_smooth(trajectory)
    return None if smooth is None else CompiledTrajectory(trajectory_kernel, smooth)
