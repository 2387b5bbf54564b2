"""The swivel-pulley step hook (:class:`cablesim.robots.swivel.SwivelHook`) as a numba kernel, and
the wrapped cable lengths of swivel cables for the compiled state.

``kernel(params)`` does what ``SwivelHook.apply(model, data)`` does, with the same functions of
:mod:`cablesim.robots.swivel` compiled (``pulley_coordinates``, ``swivel_rotation``): MuJoCo's
``mj_kinematics`` at the current ``qpos``, then per swivel pulley k the closed-form swivel angle
γ_k = atan2(b_y, b_x) of its attachment B_k in the pulley frame (b = R_Pᵀ (B_k − A_k)), and the
swivel body's orientation R_P R_z(γ_k) written into its ``data.mocap_quat`` row (the
matrix-to-quaternion conversion is MuJoCo's ``mju_mat2Quat``, as in ``apply``).

:func:`swivel_length_ids` gives the ids the compiled state (:func:`~cablesim.compiled.
robot_kernels.read_state`) needs to report a swivel cable's wrapped length l = r_p β + l_f as
``Robot.cable_lengths()`` does: the tendon's length less its straight upstream segment from the
first site of its path to A_i (:class:`~cablesim.robots.swivel.SwivelLengths`).

:func:`swivel_exit` (:func:`cablesim.robots.swivel.swivel_exit`, registered here for numba) is
the closed form's exit point and wrapped length for kernels (the decentralised PD's cable
geometry, the interference check).

``params`` holds views of the model's and data's memory and their ``_address`` pointers: it is
valid while both live, and for the ``MjData`` it was built on.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import mujoco
import numba
import numpy as np
from numba.extending import register_jitable

from cablesim.compiled import mjapi
from cablesim.compiled.buffers import CompiledHook
from cablesim.robots.swivel import (
    SwivelHook,
    pulley_coordinates,
    swivel_exit,
    swivel_rotation,
    wheel_closed_form,
)

if TYPE_CHECKING:
    from cablesim.robot import Robot

__all__ = ["compile_swivel", "swivel_exit", "swivel_kernel", "swivel_length_ids"]


@numba.njit(cache=True)
def swivel_kernel(
    model: np.uint64,
    data: np.uint64,
    site_xpos: np.ndarray,
    mocap_quat: np.ndarray,
    mocap_ids: np.ndarray,
    sites: np.ndarray,
    anchors: np.ndarray,
    frames: np.ndarray,
    rot: np.ndarray,
) -> None:
    """``SwivelHook.apply`` on arrays.

    Args:
        model, data: the ``mjModel*`` and ``mjData*`` (``_address``).
        site_xpos: ``data.site_xpos`` (nsite, 3) [m].
        mocap_quat: ``data.mocap_quat`` (nmocap, 4), written at ``mocap_ids``.
        mocap_ids: the swivels' mocap indices (k,) int64.
        sites: their cables' ``attachment_<i>`` site ids (k,) int64.
        anchors: A_k, the pulley frames' origins in the world (k, 3) [m].
        frames: R_P, columns the pulley frames' axes in the world (k, 3, 3).
        rot: scratch (9,): R_P R_z(γ), row major.
    """
    mjapi.mj_kinematics(model, data)
    for k in range(mocap_ids.shape[0]):
        bx, by, _ = pulley_coordinates(anchors, frames, k, site_xpos[sites[k]])
        swivel_rotation(frames, k, math.atan2(by, bx), rot)
        quat = mocap_quat[mocap_ids[k]]
        mjapi.mju_mat2Quat(np.uint64(quat.ctypes.data), np.uint64(rot.ctypes.data))


# the pulley frame, the closed form and its exit point (cablesim.robots.swivel: the Python
# hook and the platform model call them as they are), compiled where kernels call them
register_jitable(wheel_closed_form)
for _law in (pulley_coordinates, swivel_rotation, swivel_exit):
    register_jitable(inline="always")(_law)


@numba.njit(cache=True)
def _kernel(params: tuple[Any, ...]) -> None:
    # the CompiledHook form: the arguments of swivel_kernel as one tuple
    swivel_kernel(*params)


def compile_swivel(hook: SwivelHook, model: mujoco.MjModel, data: mujoco.MjData) -> CompiledHook:
    """The kernel of ``hook.apply(model, data)`` on this model and data (views are kept)."""
    frames = np.ascontiguousarray(hook.frames, dtype=np.float64).reshape(-1, 3, 3)
    params = (
        np.uint64(model._address),
        np.uint64(data._address),
        data.site_xpos,
        data.mocap_quat,
        np.asarray(hook.mocap_ids, dtype=np.int64),
        np.asarray(hook.attachment_sites, dtype=np.int64),
        np.ascontiguousarray(hook.anchors, dtype=np.float64).reshape(-1, 3),
        frames,
        np.zeros(9),
    )
    return CompiledHook(_kernel, params)


def swivel_length_ids(robot: Robot) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(rows, tendons, first sites, anchor sites), int64 arrays of shape (k,): the 0-based cable
    indices that run over a swivel pulley, their tendon ids, the first site of each tendon's path
    and each cable's ``anchor_<i>`` site (all empty for a robot without swivels)."""
    hook = next((h for h in robot.hooks if isinstance(h, SwivelHook)), None)
    if hook is None:
        empty = np.zeros(0, dtype=np.int64)
        return empty, empty.copy(), empty.copy(), empty.copy()
    reader = hook.length_reader(robot.model, robot.kernel_ids()["tendons"])

    def ints(values: Any) -> np.ndarray:
        return np.asarray(values, dtype=np.int64).reshape(-1)

    return ints(reader.rows), ints(reader.tendons), ints(reader.first_sites), ints(reader.anchors)
