"""The Trevisani, Gallina & Williams (2006) analytic plant (:class:`cablesim.analytic.
trevisani2006.TrevisaniModel`: a point end-effector on four rigid cables wound on pulleys,
carried by a passive SCARA) in compiled code: its right-hand side and its state as numba
kernels, integrated by the compiled DOP853 (:mod:`cablesim.compiled.plant_dop853`) with the
Python model's tolerances.

No MuJoCo here: the equations are those of :mod:`cablesim.analytic.trevisani2006` (eq. 25 solved
for Ẍ), in scalars; the SCARA's task-space inertia and bias (its inverse kinematics on the
model's branch, J_k⁻¹ in closed form) are the computed-torque controller's kernel
(:func:`cablesim.analytic.trevisani2006.scara_task_terms`, the Python model's own function
compiled). With y = (x, y, ẋ, ẏ) (4,) and the pulley torques
τ [N·m] (4,) clipped to ±τ_max:

    (m I + (J/r²) UᵀU + J_k⁻ᵀ M_φ J_k⁻¹) Ẍ = −Uᵀ τ / r − Uᵀ ((c/r²) U Ẋ + (J/r²) h) − b_S

:class:`cablesim.compiled.plants.CompiledTrevisaniModel` integrates it; it is tested against the
scipy plant.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numba import njit

from cablesim.analytic.trevisani2006 import (
    G_C,
    G_J,
    G_L0,
    G_M,
    G_R,
    G_TAU_MAX,
    G_Z1,
    G_Z2,
    TrevisaniModel,
)

# the model's SCARA functions, registered for numba where the computed-torque kernel compiles them
from cablesim.compiled.computed_torque import scara_angles, scara_geometry, scara_task_terms

__all__ = [
    "trevisani_derivative",
    "trevisani_plant_params",
    "trevisani_saturate",
    "trevisani_state",
]


@njit(cache=True)
def _acceleration(
    params: Any, y: np.ndarray, u: np.ndarray, cables: np.ndarray
) -> tuple[bool, float, float]:
    """Ẍ (ax, ay) [m/s²] at the state y (4,) under the torques u [N·m] (4,) (already clipped),
    as :func:`cablesim.analytic.trevisani2006.task_acceleration`; ``cables`` (4, 4) receives
    each cable's (L [m], u_x, u_y, h [m/s²]). False (and zeros) out of the SCARA's reach."""
    geom, anchors, branch, m_s, b_s = params[0], params[1], params[2], params[3], params[4]
    payload, inertia, friction, r = geom[G_M], geom[G_J], geom[G_C], geom[G_R]
    x, yy, vx, vy = y[0], y[1], y[2], y[3]
    if not scara_task_terms(geom, x, yy, vx, vy, branch, m_s, b_s):
        return False, 0.0, 0.0
    jr = inertia / (r * r)
    cr = friction / (r * r)
    vv = vx * vx + vy * vy
    uu00 = uu01 = uu11 = 0.0
    f0 = f1 = 0.0  # −Uᵀ τ / r − Uᵀ (c/r² L̇ + J/r² h)
    for i in range(anchors.shape[0]):
        dx = x - anchors[i, 0]
        dy = yy - anchors[i, 1]
        length = math.sqrt(dx * dx + dy * dy)
        ux, uy = dx / length, dy / length
        ud = ux * vx + uy * vy
        h = (vv - ud * ud) / length
        cables[i, 0], cables[i, 1], cables[i, 2], cables[i, 3] = length, ux, uy, h
        uu00 += ux * ux
        uu01 += ux * uy
        uu11 += uy * uy
        per_cable = u[i] / r + cr * ud + jr * h
        f0 -= ux * per_cable
        f1 -= uy * per_cable
    a00 = payload + jr * uu00 + m_s[0, 0]
    a01 = jr * uu01 + m_s[0, 1]
    a10 = jr * uu01 + m_s[1, 0]
    a11 = payload + jr * uu11 + m_s[1, 1]
    f0 -= b_s[0]
    f1 -= b_s[1]
    det = a00 * a11 - a01 * a10
    return True, (a11 * f0 - a01 * f1) / det, (a00 * f1 - a10 * f0) / det


@njit(cache=True)
def trevisani_derivative(
    t: float, y: np.ndarray, u: np.ndarray, params: Any, dy: np.ndarray
) -> None:
    """dy/dt (4,) of the Trevisani state y = (x, y, ẋ, ẏ) [m, m/s] under the pulley torques
    u [N·m] (4,) (clipped by :func:`trevisani_saturate` before), as
    :meth:`TrevisaniModel.derivative`; NaN out of the SCARA's reach (the integration then
    fails). ``params`` from :func:`trevisani_plant_params` (its work buffer is overwritten)."""
    ok, ax, ay = _acceleration(params, y, u, params[5])
    dy[0] = y[2]
    dy[1] = y[3]
    dy[2] = ax if ok else math.nan
    dy[3] = ay if ok else math.nan


@njit(cache=True)
def trevisani_saturate(params: Any, u: np.ndarray) -> None:
    """The pulley torques u [N·m] (4,) clipped to ±τ_max in place (as
    :meth:`TrevisaniModel.saturate`)."""
    top = params[0][G_TAU_MAX]
    for i in range(u.shape[0]):
        u[i] = min(max(u[i], -top), top)


@njit(cache=True)
def trevisani_state(params: Any, y: np.ndarray, u: np.ndarray, t: float, st: Any) -> None:
    """Fill the kernel state ``st`` (:class:`~cablesim.compiled.buffers.KState`) from the
    Trevisani state ``y`` (4,) and the last clipped torques ``u`` [N·m], as
    :meth:`TrevisaniModel.state` does (tensions of eq. 17 under ``u``; SCARA joint angles with
    the shoulder in (−π, π])."""
    geom, branch, cables = params[0], params[2], params[5]
    z1, z2, inertia, friction, r = geom[G_Z1], geom[G_Z2], geom[G_J], geom[G_C], geom[G_R]
    rest0 = geom[G_L0]
    x, yy, vx, vy = y[0], y[1], y[2], y[3]
    ok, ax, ay = _acceleration(params, y, u, cables)
    _, p1, p2 = scara_angles(geom, x, yy, branch)
    st.t[0] = t
    st.task_position[0], st.task_position[1] = x, yy
    st.task_velocity[0], st.task_velocity[1] = vx, vy
    st.position[0], st.position[1], st.position[2] = x, yy, 0.0
    st.orientation[0], st.orientation[1] = 1.0, 0.0
    st.orientation[2], st.orientation[3] = 0.0, 0.0
    st.linear_velocity[0], st.linear_velocity[1], st.linear_velocity[2] = vx, vy, 0.0
    for j in range(3):
        st.angular_velocity[j] = 0.0
    for i in range(cables.shape[0]):
        length, ux, uy, h = cables[i, 0], cables[i, 1], cables[i, 2], cables[i, 3]
        ud = ux * vx + uy * vy
        st.jacobian[i, 0], st.jacobian[i, 1] = ux, uy
        st.cable_length[i] = length
        st.cable_velocity[i] = ud
        st.cable_rest_length[i] = length
        beta_dot = -ud / r
        beta_ddot = -(ux * ax + uy * ay + h) / r
        st.tension[i] = (u[i] - inertia * beta_ddot - friction * beta_dot) / r
        if not ok:
            st.tension[i] = math.nan
        st.motor_angle[i] = (rest0 - length) / r
        st.motor_velocity[i] = beta_dot
    # the shoulder angle wrapped to (−π, π] (scara_inverse_kinematics), the rates by J_k⁻¹
    shoulder = (p1 + math.pi) % (2.0 * math.pi) - math.pi
    if shoulder == -math.pi:
        shoulder = math.pi
    elbow = p2 - p1
    s1, c1 = math.sin(shoulder), math.cos(shoulder)
    s2, c2 = math.sin(shoulder + elbow), math.cos(shoulder + elbow)
    det = (-z1 * s1) * (z2 * c2) - (-z2 * s2) * (z1 * c1)
    w1 = (z2 * c2 * vx + z2 * s2 * vy) / det
    w2 = (-z1 * c1 * vx - z1 * s1 * vy) / det
    st.passive_joint_angle[0], st.passive_joint_angle[1] = shoulder, elbow
    st.passive_joint_velocity[0], st.passive_joint_velocity[1] = w1, w2 - w1


def trevisani_plant_params(model: TrevisaniModel) -> tuple[Any, ...]:
    """The kernels' parameter tuple of ``model``: (the geometry array of
    :func:`cablesim.compiled.computed_torque.scara_geometry` (15,), A_i (4, 2) [m], the SCARA
    branch (±1), work buffers: the SCARA's task inertia (2, 2) and bias (2,), the cables'
    (L, u_x, u_y, h) (4, 4))."""
    p = model.params
    return (
        scara_geometry(p),
        np.ascontiguousarray(p.anchors, dtype=np.float64),
        int(model.branch),
        np.empty((2, 2)),
        np.empty(2),
        np.empty((4, 4)),
    )
