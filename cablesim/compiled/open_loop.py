"""Compiled :class:`~cablesim.control.open_loop.OpenLoop`: a constant or piecewise-constant
command (motor torques [N·m] or cable tensions [N]) as a numba kernel.

The law is the Python controller's own :func:`~cablesim.control.open_loop.write_open_loop_command`
(the schedule entry in force at t, :func:`~cablesim.control.open_loop.schedule_entry`), compiled
here. A constant command is a one-entry schedule at t = 0. Every configuration of
:class:`OpenLoop` is covered.
"""

from __future__ import annotations

import numba
import numpy as np
from numba.extending import register_jitable

from cablesim.compiled.buffers import CompiledController, status_code
from cablesim.control.open_loop import OpenLoop, schedule_entry, write_open_loop_command

__all__ = ["compile_open_loop", "open_loop_kernel"]

_OPEN_LOOP = status_code("open_loop")

# the law's plain functions, compiled where a kernel calls them
register_jitable(schedule_entry)
register_jitable(write_open_loop_command)


@numba.njit(cache=True)
def open_loop_kernel(t, state, ref, params, out):
    """Write the command in force at ``t`` [s] into ``out``; the state and reference are unused.

    ``params`` = (times (K,) [s], commands (K, m), tension_is_command (1,) int64):
    ``tension_is_command`` 1 for force-controlled cables (``tension_command`` is the command),
    0 for torque-driven winches (``tension_command`` is NaN). Returns 0.
    """
    times, commands, tension_is_command = params
    write_open_loop_command(
        times, commands, tension_is_command[0] == 1, t, out.command, out.tension_command
    )
    out.status[0] = _OPEN_LOOP
    out.feasible[0] = 1
    return 0


def compile_open_loop(controller: OpenLoop) -> CompiledController:
    """The compiled :class:`OpenLoop` (every configuration is covered).

    ``params`` hold copies of :meth:`OpenLoop.kernel_params`: the schedule's start times (K,)
    [s] and commands (K, m) in the controller's units (N·m or N).
    """
    memory = controller.kernel_params()
    times = np.ascontiguousarray(memory["times"], dtype=np.float64).copy()
    commands = np.ascontiguousarray(memory["commands"], dtype=np.float64).copy()
    kind = np.array([1 if memory["tension_is_command"] else 0], dtype=np.int64)
    return CompiledController(open_loop_kernel, (times, commands, kind), {})
