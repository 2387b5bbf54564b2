"""MuJoCo's C functions for compiled kernels, declared to numba as external symbols of the C
library the Python bindings ship (``libmujoco.so`` beside the package).

The bindings' ``MjModel._address`` and ``MjData._address`` are the ``mjModel*`` and ``mjData*``
of that library; kernels pass them, and array pointers (``array.ctypes.data``), as unsigned
64-bit integers (``np.uint64``). Every function here is the C library's own: the kernels step
exactly what ``mujoco.mj_step`` steps.
"""

from __future__ import annotations

from typing import Any

import llvmlite.binding as llvm
from numba import types

from cablesim.mujoco_library import library_path

__all__ = [
    "LIBRARY",
    "mj_Euler",
    "mj_RungeKutta",
    "mj_checkAcc",
    "mj_fwdAcceleration",
    "mj_fwdActuation",
    "mj_fwdConstraint",
    "mj_implicit",
    "mj_jac",
    "mj_jacDot",
    "mj_jacSite",
    "mj_kinematics",
    "mj_sensorAcc",
    "mj_step1",
    "mju_mat2Quat",
]


LIBRARY = library_path()
# Loaded into the JIT's symbol table: kernels name the C functions as external symbols, which
# keeps them cacheable (a ctypes pointer would tie the compiled code to one process).
llvm.load_library_permanently(LIBRARY)

_ptr = types.uint64  # pointers travel as integers (numba passes them unchanged)
_void = types.void


def _fn(name: str, *argtypes: Any) -> Any:
    return types.ExternalFunction(name, _void(*argtypes))


mj_step1 = _fn("mj_step1", _ptr, _ptr)
mj_kinematics = _fn("mj_kinematics", _ptr, _ptr)
mj_fwdActuation = _fn("mj_fwdActuation", _ptr, _ptr)
mj_fwdAcceleration = _fn("mj_fwdAcceleration", _ptr, _ptr)
mj_fwdConstraint = _fn("mj_fwdConstraint", _ptr, _ptr)
mj_sensorAcc = _fn("mj_sensorAcc", _ptr, _ptr)
mj_checkAcc = _fn("mj_checkAcc", _ptr, _ptr)
mj_RungeKutta = _fn("mj_RungeKutta", _ptr, _ptr, types.intc)
mj_Euler = _fn("mj_Euler", _ptr, _ptr)
mj_implicit = _fn("mj_implicit", _ptr, _ptr)
# (m, d, jacp (3, nv) or 0, jacr (3, nv) or 0, site)
mj_jacSite = _fn("mj_jacSite", _ptr, _ptr, _ptr, _ptr, types.intc)
# (m, d, jacp, jacr, point (3,), body)
mj_jac = _fn("mj_jac", _ptr, _ptr, _ptr, _ptr, _ptr, types.intc)
mj_jacDot = _fn("mj_jacDot", _ptr, _ptr, _ptr, _ptr, _ptr, types.intc)
# (quat (4,), mat (9,), row major): the unit quaternion of a rotation matrix
mju_mat2Quat = _fn("mju_mat2Quat", _ptr, _ptr)
