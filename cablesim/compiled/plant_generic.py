"""The generic analytic plant (:class:`cablesim.analytic.generic.GenericPlatformModel`: a rigid
platform on massless straight cables, by Newton–Euler) in compiled code, for force-controlled
cables: its right-hand side and its state as numba kernels, integrated by the compiled DOP853
(:mod:`cablesim.compiled.plant_dop853`) with the Python model's tolerances.

No MuJoCo here: the equations are those of :mod:`cablesim.analytic.generic`, cable by cable.
With y = (p (3), quaternion q (4), the task's rows of the world twist ν = (v_O, ω) (k)):

    R = R(q/|q|),  ρ = R c,  I_O = R I_G Rᵀ + m (|ρ|² 1 − ρ ρᵀ)
    [m 1, −m[ρ]×; m[ρ]×, I_O] ν̇ = (m g − m ω×(ω×ρ), ρ × m g − ω × I_O ω) − Jᵀ T

on the task's rows, T the command clipped to the actuators' range [N] and J_i = (u_iᵀ,
(R b_i × u_i)ᵀ). The other drives (pulleys, elastic winches) keep the Python plant: their
tension laws live with the drives.

:class:`cablesim.compiled.plants.CompiledGenericModel` integrates it; it is tested against the
scipy plant.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numba import njit

from cablesim.analytic.generic import GenericPlatformModel
from cablesim.compiled.decentralized_pd import rotation_matrix
from cablesim.compiled.linalg import solve_in_place

__all__ = [
    "generic_derivative",
    "generic_plant_params",
    "generic_state",
    "generic_unsupported",
]

# task codes of the kernels (the task's rows of ν decide the rest)
_PLANAR, _PLANAR_TRANSLATIONAL, _SPATIAL = 0, 1, 2
_TASK_CODES = {
    "planar": _PLANAR,
    "planar_translational": _PLANAR_TRANSLATIONAL,
    "spatial": _SPATIAL,
}


@njit(cache=True)
def _accelerations(y: np.ndarray, u: np.ndarray, params: Any) -> None:
    """The twist rate on the task's rows into ``work[6]`` (k, 1), with everything the state
    needs in the work buffers: R, ν (6,), the cables' (L, u (3), R b_i (3), T) rows (n, 8)."""
    (_, rows, anchors, attachments, mass, com, inertia, gravity, lo, hi, work) = params
    R, nu, M, rhs, cables, a_rows, acc = work
    k = rows.shape[0]
    for j in range(6):
        nu[j] = 0.0
    for j in range(k):
        nu[rows[j]] = y[7 + j]
    nq = math.sqrt(y[3] * y[3] + y[4] * y[4] + y[5] * y[5] + y[6] * y[6])
    qw, qx, qy, qz = y[3] / nq, y[4] / nq, y[5] / nq, y[6] / nq
    rotation_matrix(qw, qx, qy, qz, R)
    w0, w1, w2 = nu[3], nu[4], nu[5]
    r0 = R[0, 0] * com[0] + R[0, 1] * com[1] + R[0, 2] * com[2]
    r1 = R[1, 0] * com[0] + R[1, 1] * com[1] + R[1, 2] * com[2]
    r2 = R[2, 0] * com[0] + R[2, 1] * com[1] + R[2, 2] * com[2]
    rr = r0 * r0 + r1 * r1 + r2 * r2
    rho = (r0, r1, r2)
    # I_O = R I_G Rᵀ + m (|ρ|² 1 − ρ ρᵀ) into M's lower right block
    for i in range(3):
        for j in range(3):
            s = 0.0
            for a in range(3):
                for b in range(3):
                    s += R[i, a] * inertia[a, b] * R[j, b]
            s -= mass * rho[i] * rho[j]
            if i == j:
                s += mass * rr
            M[3 + i, 3 + j] = s
    for i in range(3):
        for j in range(3):
            M[i, j] = mass if i == j else 0.0
    # m[ρ]× below, −m[ρ]× above
    M[3, 0], M[3, 1], M[3, 2] = 0.0, -mass * r2, mass * r1
    M[4, 0], M[4, 1], M[4, 2] = mass * r2, 0.0, -mass * r0
    M[5, 0], M[5, 1], M[5, 2] = -mass * r1, mass * r0, 0.0
    for i in range(3):
        for j in range(3):
            M[j, 3 + i] = -M[3 + j, i]
    # f = (m g − m ω×(ω×ρ), ρ × m g − ω × I_O ω)
    wr = w0 * r0 + w1 * r1 + w2 * r2
    ww = w0 * w0 + w1 * w1 + w2 * w2
    g0, g1, g2 = mass * gravity[0], mass * gravity[1], mass * gravity[2]
    rhs[0] = g0 - mass * (w0 * wr - r0 * ww)
    rhs[1] = g1 - mass * (w1 * wr - r1 * ww)
    rhs[2] = g2 - mass * (w2 * wr - r2 * ww)
    i0 = M[3, 3] * w0 + M[3, 4] * w1 + M[3, 5] * w2
    i1 = M[4, 3] * w0 + M[4, 4] * w1 + M[4, 5] * w2
    i2 = M[5, 3] * w0 + M[5, 4] * w1 + M[5, 5] * w2
    rhs[3] = (r1 * g2 - r2 * g1) - (w1 * i2 - w2 * i1)
    rhs[4] = (r2 * g0 - r0 * g2) - (w2 * i0 - w0 * i2)
    rhs[5] = (r0 * g1 - r1 * g0) - (w0 * i1 - w1 * i0)
    # −Jᵀ T, T the command clipped to the actuators' range
    for c in range(anchors.shape[0]):
        b0, b1, b2 = attachments[c, 0], attachments[c, 1], attachments[c, 2]
        e0 = R[0, 0] * b0 + R[0, 1] * b1 + R[0, 2] * b2
        e1 = R[1, 0] * b0 + R[1, 1] * b1 + R[1, 2] * b2
        e2 = R[2, 0] * b0 + R[2, 1] * b1 + R[2, 2] * b2
        d0 = y[0] + e0 - anchors[c, 0]
        d1 = y[1] + e1 - anchors[c, 1]
        d2 = y[2] + e2 - anchors[c, 2]
        length = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
        u0, u1, u2 = d0 / length, d1 / length, d2 / length
        tension = min(max(u[c], lo[c]), hi[c])
        cables[c, 0] = length
        cables[c, 1], cables[c, 2], cables[c, 3] = u0, u1, u2
        cables[c, 4], cables[c, 5], cables[c, 6] = e0, e1, e2
        cables[c, 7] = tension
        rhs[0] -= u0 * tension
        rhs[1] -= u1 * tension
        rhs[2] -= u2 * tension
        rhs[3] -= (e1 * u2 - e2 * u1) * tension
        rhs[4] -= (e2 * u0 - e0 * u2) * tension
        rhs[5] -= (e0 * u1 - e1 * u0) * tension
    for i in range(k):
        acc[i, 0] = rhs[rows[i]]
        for j in range(k):
            a_rows[i, j] = M[rows[i], rows[j]]
    solve_in_place(a_rows, k, acc)  # acc ← ν̇ on the task's rows


@njit(cache=True)
def generic_derivative(t: float, y: np.ndarray, u: np.ndarray, params: Any, dy: np.ndarray) -> None:
    """dy/dt of the generic plant's state y = (p, q, the task's twist rows) (7 + k,) under the
    cable tensions commanded u [N] (n,), as :meth:`GenericPlatformModel.derivative` for
    force-controlled cables. ``params`` from :func:`generic_plant_params` (its work buffers
    are overwritten)."""
    _accelerations(y, u, params)
    nu, acc = params[-1][1], params[-1][6]
    w0, w1, w2 = nu[3], nu[4], nu[5]
    qw, qx, qy, qz = y[3], y[4], y[5], y[6]
    dy[0], dy[1], dy[2] = nu[0], nu[1], nu[2]
    # q̇ = ½ (0, ω) ⊗ q for the world-frame ω
    dy[3] = 0.5 * (-w0 * qx - w1 * qy - w2 * qz)
    dy[4] = 0.5 * (w0 * qw + w1 * qz - w2 * qy)
    dy[5] = 0.5 * (-w0 * qz + w1 * qw + w2 * qx)
    dy[6] = 0.5 * (w0 * qy - w1 * qx + w2 * qw)
    for j in range(acc.shape[0]):
        dy[7 + j] = acc[j, 0]


@njit(cache=True)
def generic_state(params: Any, y: np.ndarray, u: np.ndarray, t: float, st: Any) -> None:
    """Fill the kernel state ``st`` (:class:`~cablesim.compiled.buffers.KState`) from the
    generic plant's state ``y`` and its last command ``u`` [N], as
    :meth:`GenericPlatformModel.state` does."""
    _accelerations(y, u, params)
    task, rows = params[0], params[1]
    nu, cables = params[-1][1], params[-1][4]
    k = rows.shape[0]
    st.t[0] = t
    for j in range(3):
        st.position[j] = y[j]
        st.linear_velocity[j] = nu[j]
        st.angular_velocity[j] = nu[3 + j]
    for j in range(k):
        st.task_velocity[j] = nu[rows[j]]
    if task == _PLANAR:
        yaw = 2.0 * math.atan2(y[6], y[3])
        st.task_position[0], st.task_position[1] = y[0], y[1]
        st.task_position[2] = (yaw + math.pi) % (2 * math.pi) - math.pi
    else:
        for j in range(st.task_position.shape[0]):
            st.task_position[j] = y[j]
    if task == _PLANAR_TRANSLATIONAL:
        st.orientation[0], st.orientation[1] = 1.0, 0.0
        st.orientation[2], st.orientation[3] = 0.0, 0.0
    else:
        for j in range(4):
            st.orientation[j] = y[3 + j]
    for c in range(cables.shape[0]):
        u0, u1, u2 = cables[c, 1], cables[c, 2], cables[c, 3]
        e0, e1, e2 = cables[c, 4], cables[c, 5], cables[c, 6]
        row = (u0, u1, u2, e1 * u2 - e2 * u1, e2 * u0 - e0 * u2, e0 * u1 - e1 * u0)
        ldot = 0.0
        for j in range(6):
            ldot += row[j] * nu[j]
        for j in range(k):
            st.jacobian[c, j] = row[rows[j]]
        st.cable_length[c] = cables[c, 0]
        st.cable_velocity[c] = ldot
        st.cable_rest_length[c] = cables[c, 0]
        st.tension[c] = cables[c, 7]


def generic_unsupported(model: GenericPlatformModel) -> str:
    """Why ``model`` has no compiled kernels (``""``: it has)."""
    if model.params.drive != "force":
        return f"the compiled generic plant takes force-controlled cables, not {model.params.drive}"
    if model.params.swivel_rows.size:
        # its kernels draw straight cables from the anchors
        return "the compiled generic plant takes straight cables, not cables over swivel pulleys"
    return ""


def generic_plant_params(model: GenericPlatformModel) -> tuple[Any, ...]:
    """The kernels' parameter tuple of ``model`` (force-controlled cables): (task code, the
    task's rows of ν (k,), A_i (n, 3) [m], b_i (n, 3) [m], m [kg], c (3,) [m], I_G (3, 3)
    [kg·m²], g (3,) [m/s²], the command range (n,), (n,) [N], work buffers)."""
    p = model.params
    rows = np.array(model.wrench_rows, dtype=np.int64)
    n, k = p.n_cables, rows.shape[0]
    work = (
        np.empty((3, 3)),  # R
        np.empty(6),  # ν
        np.empty((6, 6)),  # the mass matrix
        np.empty(6),  # the right-hand side
        np.empty((n, 8)),  # per cable: L, u, R b_i, T
        np.empty((k, k)),  # the task's rows of the mass matrix, then their LU factors
        np.empty((k, 1)),  # the task's rows of the right-hand side, then ν̇ on them
    )
    return (
        _TASK_CODES[p.task],
        rows,
        np.ascontiguousarray(p.anchors, dtype=np.float64),
        np.ascontiguousarray(p.attachments, dtype=np.float64),
        float(p.mass),
        np.ascontiguousarray(p.com, dtype=np.float64),
        np.ascontiguousarray(p.inertia, dtype=np.float64),
        np.ascontiguousarray(p.gravity, dtype=np.float64),
        np.ascontiguousarray(p.command_range[:, 0], dtype=np.float64),
        np.ascontiguousarray(p.command_range[:, 1], dtype=np.float64),
        work,
    )
