"""Which kernel the compiled loop calls, chosen at compile time from a literal kind code.

The loop takes the controller and the step hook as integer codes (``CONTROLLER_KINDS``,
``HOOK_KINDS``) that numba treats as compile-time constants: each code gets its own cached
machine code, with the chosen kernel called directly. (Passing the kernels themselves as
arguments would also work, but numba cannot cache a function whose signature holds kernels.)
"""

from __future__ import annotations

from typing import Any

from numba import njit, types
from numba.extending import overload

from cablesim.compiled.cable_inertia import _kernel as cable_inertia_kernel
from cablesim.compiled.cable_space_pd import cable_space_pd_kernel
from cablesim.compiled.computed_torque import computed_torque_kernel
from cablesim.compiled.decentralized_pd import decentralized_pd_kernel
from cablesim.compiled.open_loop import open_loop_kernel

__all__ = ["CONTROLLER_KINDS", "HOOK_KINDS", "call_controller", "call_hook", "no_hook"]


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
HOOK_KINDS = {no_hook: 0, cable_inertia_kernel: 1}
_CONTROLLERS = {code: kernel for kernel, code in CONTROLLER_KINDS.items()}
_HOOKS = {code: kernel for kernel, code in HOOK_KINDS.items()}


def call_controller(kind: int, t: float, st: Any, ref: Any, params: Any, out: Any) -> int:
    """The controller kernel of ``kind`` (compiled code only)."""
    raise NotImplementedError("call_controller runs in compiled code only")


def call_hook(kind: int, params: Any) -> None:
    """The step-hook kernel of ``kind`` (compiled code only)."""
    raise NotImplementedError("call_hook runs in compiled code only")


@overload(call_controller, prefer_literal=True)
def _call_controller(kind: Any, t: Any, st: Any, ref: Any, params: Any, out: Any) -> Any:
    if not isinstance(kind, types.IntegerLiteral):
        return None
    kernel = _CONTROLLERS[kind.literal_value]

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
