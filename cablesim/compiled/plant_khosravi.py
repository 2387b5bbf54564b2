"""The Khosravi & Taghirad (2011) analytic plant (:class:`cablesim.analytic.khosravi2011.
KhosraviModel`: a planar platform on four elastic cables, each reeled by a winch) in compiled
code: its right-hand side and its state as numba kernels, integrated by the compiled DOP853
(:mod:`cablesim.compiled.plant_dop853`) with the Python model's tolerances.

No MuJoCo here: the equations are those of :mod:`cablesim.analytic.khosravi2011`, written cable by
cable in scalars. With y = [x, y, φ, q (4), ẋ, ẏ, φ̇, q̇ (4)] (14,):

    B_i = P + R(φ) b_i,  L1_i = |B_i − A_i|,  s_i = (B_i − A_i)/L1_i,
    L2_i = L0_i + r q_i,  τ_i = K max(0, L1_i − L2_i)                               (tension-only)
    ẍ = M⁻¹ ((m g, 0) − Jᵀ τ),  J_i = [s_ix, s_iy, (R b_i) × s_i]                  (eq. 13)
    q̈ = (u − D q̇ + r τ) / Im                                                        (eq. 14)

for the motor torques u [N·m], shape (4,). :class:`cablesim.compiled.plants.CompiledKhosraviModel`
integrates it; it is tested against the scipy plant.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numba import njit

from cablesim.analytic.khosravi2011 import KhosraviModel

__all__ = ["khosravi_derivative", "khosravi_plant_params", "khosravi_state"]


@njit(cache=True)
def _cable(
    anchors: np.ndarray, attachments: np.ndarray, x: float, y: float, c: float, s: float, i: int
) -> tuple[float, float, float, float]:
    """Cable ``i`` at the pose (x, y, φ) with c = cos φ, s = sin φ: (L1 [m], s_x, s_y, the
    moment arm (R b_i) × s_i [m])."""
    bx = c * attachments[i, 0] - s * attachments[i, 1]
    by = s * attachments[i, 0] + c * attachments[i, 1]
    dx = x + bx - anchors[i, 0]
    dy = y + by - anchors[i, 1]
    length = math.sqrt(dx * dx + dy * dy)
    ux, uy = dx / length, dy / length
    return length, ux, uy, bx * uy - by * ux


@njit(cache=True)
def khosravi_derivative(
    t: float, y: np.ndarray, u: np.ndarray, params: Any, dy: np.ndarray
) -> None:
    """dy/dt (14,) of the Khosravi state y = [x, y, φ, q (4), ẋ, ẏ, φ̇, q̇ (4)] (14,) under the
    motor torques u [N·m] (4,), as :meth:`KhosraviModel.derivative` (eqs. 13–14 with
    tension-only cables). ``params`` from :func:`khosravi_plant_params`."""
    (anchors, attachments, rest0, inv_mass, gravity_wrench, stiffness, radius, damping, winch_i) = (
        params
    )
    m = anchors.shape[0]
    c, s = math.cos(y[2]), math.sin(y[2])
    fx, fy, mz = 0.0, 0.0, 0.0  # Jᵀ τ
    for i in range(m):
        length, ux, uy, arm = _cable(anchors, attachments, y[0], y[1], c, s, i)
        tension = stiffness * max(length - (rest0[i] + radius * y[3 + i]), 0.0)
        fx += ux * tension
        fy += uy * tension
        mz += arm * tension
        dy[3 + i] = y[6 + m + i]
        dy[6 + m + i] = (u[i] - damping * y[6 + m + i] + radius * tension) / winch_i
    for j in range(3):
        dy[j] = y[3 + m + j]
    dy[3 + m] = inv_mass[0] * (gravity_wrench[0] - fx)
    dy[4 + m] = inv_mass[1] * (gravity_wrench[1] - fy)
    dy[5 + m] = inv_mass[2] * (gravity_wrench[2] - mz)


@njit(cache=True)
def khosravi_state(params: Any, y: np.ndarray, u: np.ndarray, t: float, st: Any) -> None:
    """Fill the kernel state ``st`` (:class:`~cablesim.compiled.buffers.KState`) from the
    Khosravi state ``y`` (14,), as :meth:`KhosraviModel.state` does (``u`` is not needed: the
    elastic cables' tensions follow from the state)."""
    anchors, attachments, rest0 = params[0], params[1], params[2]
    stiffness, radius = params[5], params[6]
    m = anchors.shape[0]
    c, s = math.cos(y[2]), math.sin(y[2])
    st.t[0] = t
    for j in range(3):
        st.task_position[j] = y[j]
        st.task_velocity[j] = y[3 + m + j]
    st.position[0], st.position[1], st.position[2] = y[0], y[1], 0.0
    half = 0.5 * y[2]
    st.orientation[0], st.orientation[1] = math.cos(half), 0.0
    st.orientation[2], st.orientation[3] = 0.0, math.sin(half)
    st.linear_velocity[0], st.linear_velocity[1] = y[3 + m], y[4 + m]
    st.linear_velocity[2] = 0.0
    st.angular_velocity[0], st.angular_velocity[1] = 0.0, 0.0
    st.angular_velocity[2] = y[5 + m]
    for i in range(m):
        length, ux, uy, arm = _cable(anchors, attachments, y[0], y[1], c, s, i)
        rest = rest0[i] + radius * y[3 + i]
        st.jacobian[i, 0], st.jacobian[i, 1], st.jacobian[i, 2] = ux, uy, arm
        st.cable_length[i] = length
        st.cable_velocity[i] = ux * y[3 + m] + uy * y[4 + m] + arm * y[5 + m]
        st.cable_rest_length[i] = rest
        st.tension[i] = stiffness * max(length - rest, 0.0)
        st.motor_angle[i] = y[3 + i]
        st.motor_velocity[i] = y[6 + m + i]


def khosravi_plant_params(model: KhosraviModel) -> tuple[Any, ...]:
    """The kernels' parameter tuple of ``model``: (A_i (m, 2) [m], b_i (m, 2) [m], L0 (m,) [m],
    1/(m, m, Iz) (3,), the weight (m g_x, m g_y, 0) (3,) [N], K [N/m], r [m], D [N·m·s],
    Im [kg·m²])."""
    p = model.params
    return (
        np.ascontiguousarray(p.anchors, dtype=np.float64),
        np.ascontiguousarray(p.attachments, dtype=np.float64),
        np.ascontiguousarray(p.L0, dtype=np.float64),
        1.0 / np.array([p.mass, p.mass, p.inertia], dtype=np.float64),
        np.ascontiguousarray(p.gravity_wrench, dtype=np.float64),
        float(p.stiffness),
        float(p.winch_radius),
        float(p.winch_damping),
        float(p.winch_inertia),
    )
