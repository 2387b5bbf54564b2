"""Compiled :class:`~cablesim.control.open_loop.OpenLoop`: a constant or piecewise-constant
command (motor torques [N·m] or cable tensions [N]) as a numba kernel.

The kernel picks the schedule entry exactly as :meth:`OpenLoop.command_at` does: the last entry
whose start time t_k satisfies t_k ≤ t + 1e-9·max(1, |t|) (``SCHEDULE_TIME_TOLERANCE``), found by
the same ``searchsorted(..., side="right")``. A constant command is a one-entry schedule at t = 0.
Every configuration of :class:`OpenLoop` is covered.
"""

from __future__ import annotations

import numba
import numpy as np

from cablesim.compiled.buffers import CompiledController, status_code
from cablesim.control.open_loop import SCHEDULE_TIME_TOLERANCE, OpenLoop

__all__ = ["compile_open_loop", "open_loop_kernel"]

_OPEN_LOOP = status_code("open_loop")


@numba.njit(cache=True)
def open_loop_kernel(t, state, ref, params, out):
    """Write the command in force at ``t`` [s] into ``out``; the state and reference are unused.

    ``params`` = (times (K,) [s], commands (K, m), tension_is_command (1,) int64, tol (1,)):
    ``tension_is_command`` 1 for force-controlled cables (``tension_command`` is the command),
    0 for torque-driven winches (``tension_command`` is NaN). Returns 0.
    """
    times, commands, tension_is_command, tol = params
    value = t + tol[0] * max(1.0, abs(t))
    k = np.searchsorted(times, value, side="right") - 1
    if k < 0:
        k = 0
    m = commands.shape[1]
    for i in range(m):
        c = commands[k, i]
        out.command[i] = c
        out.tension_command[i] = c if tension_is_command[0] == 1 else np.nan
    out.status[0] = _OPEN_LOOP
    out.feasible[0] = 1
    return 0


def compile_open_loop(controller: OpenLoop) -> CompiledController:
    """The compiled :class:`OpenLoop` (every configuration is covered).

    ``params`` hold copies of the schedule: start times (K,) [s] and commands (K, m) in the
    controller's units (N·m or N).
    """
    times = np.ascontiguousarray(controller.times, dtype=np.float64).copy()
    commands = np.ascontiguousarray(np.vstack(controller.commands), dtype=np.float64)
    kind = np.array([1 if controller.input_kind == "cable_tension" else 0], dtype=np.int64)
    tol = np.array([SCHEDULE_TIME_TOLERANCE])
    return CompiledController(open_loop_kernel, (times, commands, kind, tol), {})
