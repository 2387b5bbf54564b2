"""Which kernel the compiled loop calls, chosen at compile time from a literal kind code.

The loop takes the controller and the step hook as integer codes (``CONTROLLER_KINDS``,
``HOOK_KINDS``) that numba treats as compile-time constants: each code gets its own cached
machine code, with the chosen kernel called directly. (Passing the kernels themselves as
arguments would also work, but numba cannot cache a function whose signature holds kernels.)

The robot's drive is a third code (``DRIVE_KINDS``, :func:`drive_kind`): its pair of kernels,
the tension law and the motor ↔ cable maps (:mod:`cablesim.compiled.drive_kernels`), called
through :func:`call_drive_tension` and :func:`call_drive_state`. Built-in drives and plug-in
drives take the same path.

The built-in kernels have fixed codes, so the loop's machine code for them is cached on disk. A
plug-in's kernel (:func:`controller_kind` and :func:`drive_kind` give it a code of
:data:`PLUGIN_KINDS` or above, for this process only) runs in a loop compiled in memory
(:func:`loop_for`): a code that meant another kernel in another process must never reach the
disk cache.
"""

from __future__ import annotations

import types as pytypes
from typing import Any

from numba import njit, types
from numba.extending import overload

from cablesim.compiled.cable_inertia import _kernel as cable_inertia_kernel
from cablesim.compiled.cable_space_pd import cable_space_pd_kernel
from cablesim.compiled.computed_torque import computed_torque_kernel
from cablesim.compiled.decentralized_pd import decentralized_pd_kernel
from cablesim.compiled.drive_kernels import (
    elastic_tension,
    force_tension,
    no_motor_state,
    pulley_state,
    rigid_tension,
    slack_tension,
    spool_state,
)
from cablesim.compiled.open_loop import open_loop_kernel
from cablesim.compiled.swivel import _kernel as swivel_kernel

__all__ = [
    "CONTROLLER_KINDS",
    "DRIVE_KINDS",
    "HOOK_KINDS",
    "PLUGIN_KINDS",
    "call_controller",
    "call_controller_inline",
    "call_drive_state",
    "call_drive_tension",
    "call_hook",
    "controller_kind",
    "drive_kind",
    "is_kernel",
    "loop_for",
    "no_hook",
    "rebound",
]

#: first kind code of a plug-in's controller kernel (codes below are the built-ins')
PLUGIN_KINDS = 1000


@njit(cache=True)
def no_hook(params: Any) -> None:
    """The step hook of a robot without one."""
    return None


#: controller kernel → kind code
CONTROLLER_KINDS = {
    open_loop_kernel: 0,
    cable_space_pd_kernel: 1,
    computed_torque_kernel: 2,
    decentralized_pd_kernel: 3,
}
#: step-hook kernel → kind code
HOOK_KINDS = {no_hook: 0, cable_inertia_kernel: 1, swivel_kernel: 2}
#: (tension kernel, motor-state kernel) of a drive → kind code (the built-in drives')
DRIVE_KINDS = {
    (elastic_tension, spool_state): 0,
    (slack_tension, spool_state): 1,
    (rigid_tension, pulley_state): 2,
    (force_tension, no_motor_state): 3,
}
_CONTROLLERS = {code: kernel for kernel, code in CONTROLLER_KINDS.items()}
_DRIVES = {code: kernels for kernels, code in DRIVE_KINDS.items()}
_HOOKS = {code: kernel for kernel, code in HOOK_KINDS.items()}
#: trajectory kernel → the loop compiled in memory around it (plug-in kernels only)
_LOOPS: dict[Any, Any] = {}


def is_kernel(kernel: Any) -> bool:
    """Whether ``kernel`` is a numba-compiled function (``@numba.njit``) the loop can call."""
    from numba.core.registry import CPUDispatcher

    return isinstance(kernel, CPUDispatcher)


def controller_kind(kernel: Any) -> int:
    """The kind code of a controller kernel: a built-in's fixed code, or a plug-in's (given on
    first use, ``PLUGIN_KINDS`` and up, valid in this process only).

    Raises:
        TypeError: ``kernel`` is not an ``@numba.njit`` function.
    """
    code = CONTROLLER_KINDS.get(kernel)
    if code is not None:
        return code
    if not is_kernel(kernel):
        raise TypeError(
            f"a controller kernel must be an @numba.njit function, got {type(kernel).__name__}"
        )
    code = PLUGIN_KINDS + sum(1 for c in _CONTROLLERS if c >= PLUGIN_KINDS)
    CONTROLLER_KINDS[kernel] = code
    _CONTROLLERS[code] = kernel
    return code


def drive_kind(tension: Any, motor_state: Any) -> int:
    """The kind code of a drive's pair of kernels: a built-in drive's fixed code, or a
    plug-in's (given on first use, ``PLUGIN_KINDS`` and up, valid in this process only).

    Raises:
        TypeError: a kernel is not an ``@numba.njit`` function.
    """
    code = DRIVE_KINDS.get((tension, motor_state))
    if code is not None:
        return code
    for kernel in (tension, motor_state):
        if not is_kernel(kernel):
            raise TypeError(
                f"a drive kernel must be an @numba.njit function, got {type(kernel).__name__}"
            )
    code = PLUGIN_KINDS + sum(1 for c in _DRIVES if c >= PLUGIN_KINDS)
    DRIVE_KINDS[(tension, motor_state)] = code
    _DRIVES[code] = (tension, motor_state)
    return code


def loop_for(controller: int, trajectory_kernel: Any, drive: int = 0) -> Any:
    """The ``run_block`` dispatcher for a controller kind, a trajectory kernel and a drive
    kind: the cached one of :mod:`cablesim.compiled.loop` for built-in kernels, else the same
    loop compiled in memory (not cached) with ``trajectory_kernel`` in place of the built-in
    one."""
    from cablesim.compiled import loop
    from cablesim.compiled.trajectories import trajectory_kernel as builtin_trajectory

    builtin = controller < PLUGIN_KINDS and drive < PLUGIN_KINDS
    if builtin and trajectory_kernel is builtin_trajectory:
        return loop.run_block
    if not is_kernel(trajectory_kernel):
        raise TypeError(
            "a trajectory kernel must be an @numba.njit function, got "
            f"{type(trajectory_kernel).__name__}"
        )
    found = _LOOPS.get(trajectory_kernel)
    if found is None:
        # the loop with ``trajectory_kernel``, and the robot kernels that read the drive's kind
        # (cached on disk for the built-in kinds), as copies compiled in memory: a plug-in's
        # kind code must never reach the disk cache
        found = rebound(
            loop.run_block,
            {
                "trajectory_kernel": trajectory_kernel,
                "call_drive_tension": call_drive_tension,
                "call_drive_state": call_drive_state,
            },
        )
        _LOOPS[trajectory_kernel] = found
    return found


def _global_names(code: pytypes.CodeType) -> set[str]:
    """The global names ``code`` and the code objects nested in it read."""
    names = set(code.co_names)
    for const in code.co_consts:
        if isinstance(const, pytypes.CodeType):
            names |= _global_names(const)
    return names


def rebound(kernel: Any, replacements: dict[str, Any], _memo: dict[Any, Any] | None = None) -> Any:
    """``kernel`` (an ``@numba.njit`` function) with each global ``name`` of ``replacements``
    read as ``replacements[name]`` in it and in every numba function it calls that reads one,
    directly or further down: copies of those functions, compiled in memory (never cached: a
    replacement is this process's); ``kernel`` itself where nothing it reaches reads one. A
    plug-in's part goes in the place of a built-in one this way without an edit of the
    kernels (a name replaced by its own value gives in-memory copies of what reads it)."""
    memo: dict[Any, Any] = {} if _memo is None else _memo
    if kernel in memo:
        return memo[kernel]
    memo[kernel] = kernel  # (recursive kernels: the original until the copy is made)
    source = kernel.py_func
    scope = source.__globals__
    changes: dict[str, Any] = {}
    for global_name in _global_names(source.__code__):
        value = scope.get(global_name)
        if global_name in replacements and value is not None:
            changes[global_name] = replacements[global_name]
        elif is_kernel(value):
            copy = rebound(value, replacements, memo)
            if copy is not value:
                changes[global_name] = copy
    if not changes:
        return kernel
    function = pytypes.FunctionType(
        source.__code__,
        {**scope, **changes},
        source.__name__,
        source.__defaults__,
        source.__closure__,
    )
    options = {k: v for k, v in kernel.targetoptions.items() if k not in ("cache", "nopython")}
    memo[kernel] = njit(**options)(function)
    return memo[kernel]


def call_controller(kind: int, t: float, st: Any, ref: Any, params: Any, out: Any) -> int:
    """The controller kernel of ``kind`` (compiled code only)."""
    raise NotImplementedError("call_controller runs in compiled code only")


def call_controller_inline(kind: int, t: float, st: Any, ref: Any, params: Any, out: Any) -> int:
    """:func:`call_controller` with the kernel's body inlined into the caller (numba's
    ``inline="always"``; compiled code only). A call of the kernel passes its arguments by value,
    every array of the state, the reference, the output and the controller's parameter tuple
    flattened into words on the stack: ~670 for the cable-space PD, ~0.5 µs a period in the
    compiled loop (5-7 % of an ``mj_step``), where the kernel's own work is ~0.8 µs."""
    raise NotImplementedError("call_controller_inline runs in compiled code only")


def call_hook(kind: int, params: Any) -> None:
    """The step-hook kernel of ``kind`` (compiled code only)."""
    raise NotImplementedError("call_hook runs in compiled code only")


def call_drive_tension(kind: int, rp: Any, params: Any, out: Any) -> None:
    """The tension kernel of the drive of ``kind`` (compiled code only)."""
    raise NotImplementedError("call_drive_tension runs in compiled code only")


def call_drive_state(kind: int, rp: Any, params: Any, st: Any) -> None:
    """The motor-state kernel of the drive of ``kind`` (compiled code only)."""
    raise NotImplementedError("call_drive_state runs in compiled code only")


@overload(call_controller, prefer_literal=True)
def _call_controller(kind: Any, t: Any, st: Any, ref: Any, params: Any, out: Any) -> Any:
    if not isinstance(kind, types.IntegerLiteral):
        return None
    kernel = _CONTROLLERS[kind.literal_value]

    def call(kind: Any, t: Any, st: Any, ref: Any, params: Any, out: Any) -> Any:
        return kernel(t, st, ref, params, out)

    return call


#: controller kernel → its copy inlined where it is called (``inline="always"``)
_INLINE_CONTROLLERS: dict[Any, Any] = {}


def _inline_copy(kernel: Any) -> Any:
    found = _INLINE_CONTROLLERS.get(kernel)
    if found is None:
        options = {
            k: v
            for k, v in kernel.targetoptions.items()
            if k not in ("cache", "nopython", "inline")
        }
        found = njit(inline="always", **options)(kernel.py_func)
        _INLINE_CONTROLLERS[kernel] = found
    return found


@overload(call_controller_inline, prefer_literal=True, inline="always")
def _call_controller_inline(kind: Any, t: Any, st: Any, ref: Any, params: Any, out: Any) -> Any:
    if not isinstance(kind, types.IntegerLiteral):
        return None
    kernel = _inline_copy(_CONTROLLERS[kind.literal_value])

    def call(kind: Any, t: Any, st: Any, ref: Any, params: Any, out: Any) -> Any:
        return kernel(t, st, ref, params, out)

    return call


@overload(call_hook, prefer_literal=True)
def _call_hook(kind: Any, params: Any) -> Any:
    if not isinstance(kind, types.IntegerLiteral):
        return None
    kernel = _HOOKS[kind.literal_value]

    def call(kind: Any, params: Any) -> None:
        kernel(params)

    return call


def _drive_call(index: int) -> Any:
    """The overload of a drive's kernel ``index`` (0: tension, 1: motor state) of a kind."""

    def typer(kind: Any, rp: Any, params: Any, arg: Any) -> Any:
        if not isinstance(kind, types.IntegerLiteral):
            return None
        kernel = _DRIVES[kind.literal_value][index]

        def call(kind: Any, rp: Any, params: Any, arg: Any) -> None:
            kernel(rp, params, arg)

        return call

    return typer


overload(call_drive_tension, prefer_literal=True, inline="always")(_drive_call(0))
overload(call_drive_state, prefer_literal=True, inline="always")(_drive_call(1))
