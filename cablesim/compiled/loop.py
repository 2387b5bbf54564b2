"""The control loop as one numba kernel: reference → controller → step → record row → state, for
a block of control periods, exactly in the order of :func:`cablesim.runner.run_scenario`.

Records are rows of a float64 array (:class:`RecordLayout` names the columns); the caller turns
them into log messages between blocks. The loop stops at the first period that needs the
caller: the last one, a controller error, a non-finite command or state, or a new MuJoCo
warning of a bad state.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import numpy as np
from numba import literally, njit

from cablesim.compiled.borrow import borrowed
from cablesim.compiled.dispatch import call_controller_inline
from cablesim.compiled.robot_kernels import read_state, step_period
from cablesim.compiled.trajectories import trajectory_kernel

__all__ = [
    "FIELDS",
    "LOOP_COMPLETED",
    "LOOP_CONTROLLER_ERROR",
    "LOOP_DIVERGED",
    "LOOP_NONFINITE_COMMAND",
    "LOOP_RUNNING",
    "LOOP_WARNING",
    "STATS_FIELDS",
    "RecordLayout",
    "run_block",
]

LOOP_RUNNING = 0  # the block is done, periods remain
LOOP_COMPLETED = 1  # every period ran and the final state is recorded
LOOP_CONTROLLER_ERROR = 2  # the controller kernel returned an error code (in ``detail``)
LOOP_NONFINITE_COMMAND = 3
LOOP_DIVERGED = 4  # non-finite state after the step
LOOP_WARNING = 5  # a MuJoCo bad-state warning during the step

#: record columns in row order (the log's field names; ``solver_status`` holds the status code)
FIELDS = (
    "t",
    "position",
    "orientation",
    "linear_velocity",
    "angular_velocity",
    "reference_position",
    "reference_orientation",
    "cable_length",
    "cable_rest_length",
    "tension",
    "tension_command",
    "solver_status",
    "task_position",
    "task_reference",
    "motor_angle",
    "motor_velocity",
    "motor_torque",
    "passive_joint_angle",
    "passive_joint_velocity",
)
#: running statistics over every control period, in the order of ``stats``
STATS_FIELDS = (
    "position_error",
    "orientation_error",
    "tension_min",
    "tension_max",
    "torque_max",
    "infeasible",
    "periods",
)


class RecordLayout(NamedTuple):
    """Column ranges of a record row: field ``FIELDS[i]`` is ``row[start[i]:start[i] + width[i]]``
    (width 0: the field is not logged for this robot)."""

    start: np.ndarray  # (len(FIELDS),) int64
    width: np.ndarray  # (len(FIELDS),) int64
    size: int

    @classmethod
    def for_robot(
        cls, m: int, n_task: int, n_reference: int, motors: bool, winch: bool, passive: int
    ) -> RecordLayout:
        widths = {
            "t": 1,
            "position": 3,
            "orientation": 4,
            "linear_velocity": 3,
            "angular_velocity": 3,
            "reference_position": 3,
            "reference_orientation": 4,
            "cable_length": m,
            "cable_rest_length": m,
            "tension": m,
            "tension_command": m,
            "solver_status": 1,
            "task_position": n_task,
            "task_reference": n_reference,
            "motor_angle": m if motors else 0,
            "motor_velocity": m if motors else 0,
            "motor_torque": m if motors and winch else 0,
            "passive_joint_angle": passive,
            "passive_joint_velocity": passive,
        }
        width = np.array([widths[f] for f in FIELDS], dtype=np.int64)
        start = np.concatenate(([0], np.cumsum(width)[:-1])).astype(np.int64)
        return cls(start, width, int(width.sum()))

    @classmethod
    def for_state(cls, st: Any, n_reference: int, winch: bool) -> RecordLayout:
        """The layout of the rows of a kernel state ``st`` (its fields' widths), a reference of
        ``n_reference`` task coordinates and, for ``winch`` drives, the motor torques."""
        return cls.for_robot(
            st.cable_length.shape[0],
            st.task_position.shape[0],
            n_reference,
            st.motor_angle.size > 0,
            winch,
            st.passive_joint_angle.shape[0],
        )


@njit(cache=True, inline="always")
def _put(row: np.ndarray, s: int, w: int, values: np.ndarray) -> None:
    # columns s … s + w − 1 of ``row``; the caller reads s and w from the layout (a literal
    # field index here would compile one copy of this per field)
    for j in range(w):
        row[s + j] = values[j]


# inlined into the loop (as _put): a call passed the state's, reference's and output's arrays by
# value, ~240 words on the stack per recorded period
@njit(cache=True, inline="always")
def _write_row(
    row: np.ndarray,
    start: np.ndarray,
    width: np.ndarray,
    t: float,
    st: Any,
    tension: np.ndarray,
    ref_pos: np.ndarray,
    ref: Any,
    task_ref: np.ndarray,
    out: Any,
) -> None:
    row[start[0]] = t
    _put(row, start[1], width[1], st.position)
    _put(row, start[2], width[2], st.orientation)
    _put(row, start[3], width[3], st.linear_velocity)
    _put(row, start[4], width[4], st.angular_velocity)
    _put(row, start[5], width[5], ref_pos)
    _put(row, start[6], width[6], ref.orientation)
    _put(row, start[7], width[7], st.cable_length)
    _put(row, start[8], width[8], st.cable_rest_length)
    _put(row, start[9], width[9], tension)
    _put(row, start[10], width[10], out.tension_command)
    row[start[11]] = float(out.status[0])
    _put(row, start[12], width[12], st.task_position)
    _put(row, start[13], width[13], task_ref)
    _put(row, start[14], width[14], st.motor_angle)
    _put(row, start[15], width[15], st.motor_velocity)
    _put(row, start[16], width[16], out.command)
    _put(row, start[17], width[17], st.passive_joint_angle)
    _put(row, start[18], width[18], st.passive_joint_velocity)


@njit(cache=True)
def _keep_tension(state_tension: np.ndarray, row: int, tension: np.ndarray) -> None:
    # the state's own tensions beside record row ``row`` (where the buffer has rows)
    if state_tension.shape[0] > 0:
        for i in range(tension.shape[0]):
            state_tension[row, i] = tension[i]


@njit(cache=True)
def _reference_fields(
    ref: Any, z0: float, planar: bool, ref_pos: np.ndarray, task_ref: np.ndarray
) -> None:
    """The reference as a record row holds it: ``ref_pos`` [m], shape (3,) (a planar robot's at
    the platform height ``z0``), and ``task_ref`` in task coordinates (x, y, φ for a planar
    robot that turns, else the position), shape (task size,)."""
    ref_pos[0] = ref.position[0]
    ref_pos[1] = ref.position[1]
    ref_pos[2] = z0 if planar else ref.position[2]
    if task_ref.shape[0] == 3 and planar:
        task_ref[0] = ref.position[0]
        task_ref[1] = ref.position[1]
        task_ref[2] = ref.yaw[0]
    else:
        for j in range(task_ref.shape[0]):
            task_ref[j] = ref.position[j]


@njit(cache=True)
def _quat_angle(a: np.ndarray, b: np.ndarray) -> float:
    # as cablesim.runner._quat_angle: sign-insensitive rotation angle between unit quaternions
    na = math.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2] + a[3] * a[3])
    nb = math.sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2] + b[3] * b[3])
    dot = abs(a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]) / max(na * nb, 1e-300)
    return 2.0 * math.acos(min(1.0, dot))


@njit(cache=True)
def _update_stats(
    stats: np.ndarray,
    st: Any,
    tension: np.ndarray,
    ref_pos: np.ndarray,
    ref: Any,
    out: Any,
    winch: bool,
) -> None:
    stats[6] += 1.0
    d0 = st.position[0] - ref_pos[0]
    d1 = st.position[1] - ref_pos[1]
    d2 = st.position[2] - ref_pos[2]
    stats[0] = max(stats[0], math.sqrt(d0 * d0 + d1 * d1 + d2 * d2))
    stats[1] = max(stats[1], _quat_angle(st.orientation, ref.orientation))
    for i in range(tension.shape[0]):
        stats[2] = min(stats[2], tension[i])
        stats[3] = max(stats[3], tension[i])
    if winch:
        for i in range(out.command.shape[0]):
            stats[4] = max(stats[4], abs(out.command[i]))
    if out.feasible[0] == 0:
        stats[5] += 1.0


@njit(cache=True, nogil=True)
def run_block(controller: int, hook: int, drive: int, args: tuple[Any, ...]) -> Any:
    """Control periods k0 ≤ k < k1 of n (k = n: the final state's record), with the controller,
    step-hook and drive kernels of the kind codes ``controller``, ``hook`` and ``drive``
    (:mod:`cablesim.compiled.dispatch`; compile-time constants) and the trajectory kernel.

    ``args`` = (rp, hook_params, controller_params, trajectory_params, st, ref, out, applied,
    records, start, width, stats, warnings0, bad_warnings, clock, k0, k1, n, nsub, stride,
    period, timestep, z0, winch, state_tension). ``st`` holds the state at t = k0·period (with
    fresh kinematics), ``clock[0]`` MuJoCo's time [s]; ``out`` the last command. Records go to
    ``records`` rows from 0. ``state_tension`` (rows, m): with rows > 0, each period's state
    carries its own tensions (under the command held into it, as ``Robot.state(tension=True)``;
    for pulleys an extra acceleration stage) and row ``i`` of it gets those of record row
    ``i``'s state (the analytic comparison compares them; the record rows log the tensions
    each command produced); with no rows, states skip them where they cost.

    It runs without the interpreter lock (nothing in it is a Python object): the log's writer
    threads go on while it steps.

    Returns:
        (loop status, the period it stopped at, rows written, detail: the controller's error
        code for LOOP_CONTROLLER_ERROR, the index into ``bad_warnings`` for LOOP_WARNING, else
        0).
    """
    (
        rp_,
        hook_params_,
        controller_params_,
        trajectory_params_,
        st_,
        ref_,
        out_,
        applied_,
        records_,
        start_,
        width_,
        stats_,
        warnings0_,
        bad_warnings_,
        clock_,
        k0,
        k1,
        n,
        nsub,
        stride,
        period,
        timestep,
        z0,
        winch,
        state_tension_,
    ) = args
    # no reference counting inside the block: the caller holds the arrays (each part borrowed
    # on its own: borrowing the whole tuple at once compiles ~10 s longer, for the same code)
    rp = borrowed(rp_)
    hook_params = borrowed(hook_params_)
    controller_params = borrowed(controller_params_)
    trajectory_params = borrowed(trajectory_params_)
    st = borrowed(st_)
    ref = borrowed(ref_)
    out = borrowed(out_)
    applied = borrowed(applied_)
    records = borrowed(records_)
    start = borrowed(start_)
    width = borrowed(width_)
    stats = borrowed(stats_)
    warnings0 = borrowed(warnings0_)
    bad_warnings = borrowed(bad_warnings_)
    clock = borrowed(clock_)
    state_tension = borrowed(state_tension_)
    literally(controller)
    literally(hook)
    literally(drive)
    row = 0
    with_tension = state_tension.shape[0] > 0
    task_ref = np.zeros(width[13])
    ref_pos = np.zeros(3)
    planar = ref.position.shape[0] == 2
    warnings = rp.warnings
    for k in range(k0, k1):
        t = k * period
        trajectory_kernel(t, trajectory_params, ref)
        _reference_fields(ref, z0, planar, ref_pos, task_ref)
        if k == n:
            if n > 0:
                tension = st.tension
                _write_row(records[row], start, width, t, st, tension, ref_pos, ref, task_ref, out)
                _keep_tension(state_tension, row, st.tension)
                row += 1
            return 1, k, row, 0
        # the kernel's body inlined: a call would pass its arguments by value, every array of
        # them flattened onto the stack (~670 words for the cable-space PD, ~0.5 µs a period)
        code = call_controller_inline(controller, t, st, ref, controller_params, out)
        if code != 0:
            return 2, k, row, code
        for i in range(out.command.shape[0]):
            if not math.isfinite(out.command[i]):
                return 3, k, row, 0
        ok = step_period(rp, hook, hook_params, out.command, nsub, applied, drive)
        clock[0] += nsub * timestep
        if not ok:
            if k % stride == 0:
                _write_row(records[row], start, width, t, st, applied, ref_pos, ref, task_ref, out)
                _keep_tension(state_tension, row, st.tension)
                row += 1
            return 4, k, row, 0
        if k % stride == 0:
            _write_row(records[row], start, width, t, st, applied, ref_pos, ref, task_ref, out)
            _keep_tension(state_tension, row, st.tension)
            row += 1
        _update_stats(stats, st, applied, ref_pos, ref, out, winch)
        for j in range(bad_warnings.shape[0]):
            w = bad_warnings[j]
            if warnings[w] != warnings0[j]:
                return 5, k, row, j
        read_state(rp, st, with_tension or k + 1 == n, clock[0], drive)
    return 0, k1, row, 0
