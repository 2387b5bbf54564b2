"""The cable-inertia step hook (:class:`cablesim.cable_inertia.CableInertia`) as a numba kernel.

``kernel(params)`` does what ``CableInertia.apply(model, data)`` does, operation for operation:
from the free joint's state predicted at mid-step (qpos + ½dt·qvel, qvel + ½dt·qacc) it writes the
carrier masses m_i = ρ L_i / 3 [kg] into ``model.body_mass`` and the rods' velocity forces (and,
with ``include_weight``, their weight) [N] into the carriers' rows of ``data.xfrc_applied``
(torque columns zeroed). The quaternion integration and the quaternion-to-matrix conversion are
MuJoCo's own C functions (``mju_quatIntegrate``, ``mju_quat2Mat``), linked by name from the
library the bindings ship; the rest is ``apply``'s arithmetic written out per cable.

Covered: every :class:`CableInertia` (any number of cables, carriers in any body order, with or
without the weight). The kernel reads ``model.opt.timestep`` and ``model.opt.gravity`` at every
call, as ``apply`` does. The density ρ and the geometry (anchors A_i in the world, attachments in
the platform frame) are the hook's at :func:`compile_cable_inertia` time, as in ``apply``. The
kernel also updates the hook's ``length``, ``mass`` and ``force`` arrays, so they read as after
``apply``.

``params`` holds views of the model's and data's memory: it is valid while both live, and for the
``MjData`` it was built on (build again for another one).
"""

from __future__ import annotations

import ctypes
from typing import Any

import llvmlite.binding as llvm
import mujoco
import numba
import numpy as np
from numba import types

from cablesim.cable_inertia import CableInertia
from cablesim.compiled import mjapi
from cablesim.compiled.buffers import CompiledHook

__all__ = ["cable_inertia_kernel", "compile_cable_inertia"]

# MuJoCo's C functions, declared as mjapi declares its own: external symbols of the library the
# bindings ship (loaded into the JIT's symbol table), pointers passed as uint64
llvm.load_library_permanently(mjapi.LIBRARY)
_ptr = types.uint64
# (quat (4,), vel (3,), scale): quat ← quat ⊗ exp(½ scale vel), vel in the body frame
mju_quatIntegrate = types.ExternalFunction(
    "mju_quatIntegrate", types.void(_ptr, _ptr, types.float64)
)
# (res (9,), quat (4,)): rotation matrix, row major
mju_quat2Mat = types.ExternalFunction("mju_quat2Mat", types.void(_ptr, _ptr))

# mjOption fields searched for ``timestep`` before ``gravity`` (mjOption starts with timestep and
# a handful of other mjtNum fields; 16 leaves room for fields later versions add)
_OPTION_SEARCH = 16


def _timestep_view(model: mujoco.MjModel) -> np.ndarray | None:
    """A (1,) float64 view of ``model.opt.timestep`` [s], or ``None`` where it is not found.

    The bindings give ``opt.gravity`` as a view of the ``mjModel`` struct but ``opt.timestep`` only
    as a number; ``timestep`` lies a few doubles before ``gravity`` in ``mjOption``. It is found by
    writing two distinct values and keeping the one address that holds both in turn.
    """
    base = int(model.opt.gravity.ctypes.data)
    old = float(model.opt.timestep)
    found: list[int] = []
    try:
        for probe in (0.123456789012345, 0.987654321098765):
            model.opt.timestep = probe
            hits = {
                base - 8 * k
                for k in range(1, _OPTION_SEARCH + 1)
                if ctypes.c_double.from_address(base - 8 * k).value == probe
            }
            found = sorted(hits if not found else hits & set(found))
    finally:
        model.opt.timestep = old
    if len(found) != 1:
        return None
    view = np.ctypeslib.as_array((ctypes.c_double * 1).from_address(found[0]))
    return view if view[0] == old else None


@numba.njit(cache=True)
def cable_inertia_kernel(
    qpos: np.ndarray,
    qvel: np.ndarray,
    qacc: np.ndarray,
    body_mass: np.ndarray,
    xfrc: np.ndarray,
    timestep: np.ndarray,
    gravity: np.ndarray,
    anchors: np.ndarray,
    local: np.ndarray,
    rows: np.ndarray,
    qadr: int,
    dadr: int,
    density: float,
    include_weight: bool,
    length: np.ndarray,
    mass: np.ndarray,
    force: np.ndarray,
    work: np.ndarray,
) -> None:
    """``CableInertia.apply`` on arrays.

    Args:
        qpos, qvel, qacc: ``data.qpos`` (nq,), ``data.qvel`` (nv,), ``data.qacc`` (nv,).
        body_mass: ``model.body_mass`` (nbody,) [kg], written at ``rows``.
        xfrc: ``data.xfrc_applied`` (nbody, 6) [N, N·m], written at ``rows``.
        timestep: (1,) view of ``model.opt.timestep`` [s].
        gravity: ``model.opt.gravity`` (3,) [m/s²].
        anchors: A_i in the world (m, 3) [m].
        local: B_i in the platform frame (m, 3) [m].
        rows: carrier body ids (m,) int64.
        qadr, dadr: the free joint's qpos and dof addresses.
        density: ρ [kg/m].
        include_weight: add the rods' weight.
        length, mass, force: written with L_i [m] (m,), m_i [kg] (m,) and the force at B_i [N]
            (m, 3).
        work: scratch (22,): mid-step qpos (7) and qvel (6), rotation matrix (9, row major).
    """
    h = 0.5 * timestep[0]
    qm = work[0:7]
    vm = work[7:13]
    for j in range(7):
        qm[j] = qpos[qadr + j]
    for j in range(6):
        vm[j] = qvel[dadr + j]
    for j in range(3):
        qm[j] += h * vm[j]
    quat = qm[3:7]
    mju_quatIntegrate(np.uint64(quat.ctypes.data), np.uint64(vm[3:6].ctypes.data), h)
    for j in range(6):
        vm[j] += h * qacc[dadr + j]
    R = work[13:22]
    mju_quat2Mat(np.uint64(R.ctypes.data), np.uint64(quat.ctypes.data))
    # ω in the world: the free joint's angular velocity is in the body frame
    w0 = R[0] * vm[3] + R[1] * vm[4] + R[2] * vm[5]
    w1 = R[3] * vm[3] + R[4] * vm[4] + R[5] * vm[5]
    w2 = R[6] * vm[3] + R[7] * vm[4] + R[8] * vm[5]
    k = density / 3.0
    g0, g1, g2 = gravity[0], gravity[1], gravity[2]
    for i in range(local.shape[0]):
        bx, by, bz = local[i, 0], local[i, 1], local[i, 2]
        # E_i = R b_i, B_i − A_i = E_i + x − A_i
        e0 = bx * R[0] + by * R[1] + bz * R[2]
        e1 = bx * R[3] + by * R[4] + bz * R[5]
        e2 = bx * R[6] + by * R[7] + bz * R[8]
        d0 = (e0 + qm[0]) - anchors[i, 0]
        d1 = (e1 + qm[1]) - anchors[i, 1]
        d2 = (e2 + qm[2]) - anchors[i, 2]
        L = np.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
        u0, u1, u2 = d0 / L, d1 / L, d2 / L
        # v_B = v + ω × E_i
        v0 = (e1 * -w2 + e2 * w1) + vm[0]
        v1 = (e0 * w2 + e2 * -w0) + vm[1]
        v2 = (e0 * -w1 + e1 * w0) + vm[2]
        Ldot = u0 * v0 + u1 * v1 + u2 * v2
        half_v2 = 0.5 * (v0 * v0 + v1 * v1 + v2 * v2)
        f0 = (Ldot * v0 - half_v2 * u0) * -k
        f1 = (Ldot * v1 - half_v2 * u1) * -k
        f2 = (Ldot * v2 - half_v2 * u2) * -k
        if include_weight:
            # (A_i + B_i)/2 · g⃗, written as ((2 A_i + (B_i − A_i)) · g⃗)/2
            a0 = 2.0 * anchors[i, 0] + d0
            a1 = 2.0 * anchors[i, 1] + d1
            a2 = 2.0 * anchors[i, 2] + d2
            mid = 0.5 * (a0 * g0 + a1 * g1 + a2 * g2)
            hl = 0.5 * L
            f0 += density * (mid * u0 + hl * g0)
            f1 += density * (mid * u1 + hl * g1)
            f2 += density * (mid * u2 + hl * g2)
        length[i] = L
        mass[i] = L * k
        force[i, 0], force[i, 1], force[i, 2] = f0, f1, f2
        r = rows[i]
        body_mass[r] = L * k
        xfrc[r, 0], xfrc[r, 1], xfrc[r, 2] = f0, f1, f2
        xfrc[r, 3], xfrc[r, 4], xfrc[r, 5] = 0.0, 0.0, 0.0


@numba.njit(cache=True)
def _kernel(params: tuple[Any, ...]) -> None:
    # the CompiledHook form: the arguments of cable_inertia_kernel as one tuple
    cable_inertia_kernel(*params)


def compile_cable_inertia(
    hook: CableInertia, model: mujoco.MjModel, data: mujoco.MjData
) -> CompiledHook | None:
    """The kernel of ``hook.apply(model, data)`` on this model and data.

    Args:
        hook: the hook, built on ``model``.
        model, data: the MuJoCo model and data the kernel reads and writes (views are kept).

    Returns:
        the :class:`CompiledHook` (``kernel(params)``), or ``None`` where ``model.opt.timestep``
        cannot be located in MuJoCo's memory (the hook then stays in Python).
    """
    timestep = _timestep_view(model)
    if timestep is None:
        return None
    kp = hook.kernel_params()
    params = (
        data.qpos,
        data.qvel,
        data.qacc,
        model.body_mass,
        data.xfrc_applied,
        timestep,
        model.opt.gravity,
        kp["anchors"],
        kp["attachments"],
        kp["carriers"],
        kp["qpos_adr"],
        kp["dof_adr"],
        kp["density"],
        kp["include_weight"],
        hook.length,
        hook.mass,
        hook.force,
        np.zeros(22),
    )
    return CompiledHook(_kernel, params)
