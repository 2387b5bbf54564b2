"""The generic analytic plant (:class:`cablesim.analytic.generic.GenericPlatformModel`: a rigid
platform on massless cables, straight or over swivel pulleys, by Newton–Euler) in compiled code,
for every drive family it describes: its right-hand side and its state as numba kernels,
integrated by the compiled DOP853 (:mod:`cablesim.compiled.plant_dop853`) with the Python
model's tolerances.

No MuJoCo here: the equations are those of :mod:`cablesim.analytic.generic`, cable by cable.
With y = (p (3), quaternion q (4), the task's rows of the world twist ν = (v_O, ω) (k), and for
elastic winches the pay-outs s (n) and their rates ṡ (n)):

    R = R(q/|q|),  ρ = R c,  I_O = R I_G Rᵀ + m (|ρ|² 1 − ρ ρᵀ)
    ([m 1, −m[ρ]×; m[ρ]×, I_O] + A) ν̇ = (m g − m ω×(ω×ρ), ρ × m g − ω × I_O ω) − Jᵀ T

on the task's rows, A = diag(a_v, R diag(a_ω) Rᵀ) the joints' armature, J_i = (u_iᵀ,
(R b_i × u_i)ᵀ) with u_i from the anchor (or the swivel's exit point, the closed form of
:func:`cablesim.compiled.swivel.swivel_exit`) to the attachment, and T by the drive family:
the command clipped (``tension``); τ/r + (J_p/r²) L̈ + (c_p/r²) L̇ with the L̈ part moved to the
left (``inextensible``); the elastic winch's law :func:`cablesim.drives.elastic_winch.
tension_law` (compiled), with m_s s̈ + d_s ṡ = g u + T (``elastic_spool``).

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
from cablesim.compiled.swivel import swivel_exit
from cablesim.drives import elastic_winch
from cablesim.robots.swivel import per_cable

__all__ = [
    "generic_derivative",
    "generic_plant_params",
    "generic_state",
]

# task codes of the kernels (the task's rows of ν decide the rest)
_PLANAR, _PLANAR_TRANSLATIONAL, _SPATIAL, _SPATIAL_TRANSLATIONAL = 0, 1, 2, 3
_TASK_CODES = {
    "planar": _PLANAR,
    "planar_translational": _PLANAR_TRANSLATIONAL,
    "spatial": _SPATIAL,
    "spatial_translational": _SPATIAL_TRANSLATIONAL,
}
# drive family codes (Drive.plant_family)
_TENSION, _INEXTENSIBLE, _ELASTIC = 0, 1, 2
_FAMILY_CODES = {"tension": _TENSION, "inextensible": _INEXTENSIBLE, "elastic_spool": _ELASTIC}
# columns of the per-cable work rows: L, u (3), R b_i (3), T, L̇, the free segment l_f, J (6)
_L, _U, _E, _T, _LDOT, _FREE, _J = 0, 1, 4, 7, 8, 9, 10
_CABLE_COLUMNS = 16

_elastic_tension = njit(elastic_winch.tension_law)


@njit(cache=True)
def _cable_row(
    c: int, y: np.ndarray, nu: np.ndarray, R: np.ndarray, params: Any, row: np.ndarray
) -> float:
    """Cable c's geometry at y into ``row`` (the work row's columns); returns its h [m/s²] of
    L̈ = J ν̇ + h (:meth:`GenericPlatformModel._terms`)."""
    anchors, attachments = params[3], params[4]
    swivel_radii, swivel_frames = params[20], params[21]
    point, exit_point = params[-1][8], params[-1][9]
    b0, b1, b2 = attachments[c, 0], attachments[c, 1], attachments[c, 2]
    e0 = R[0, 0] * b0 + R[0, 1] * b1 + R[0, 2] * b2
    e1 = R[1, 0] * b0 + R[1, 1] * b1 + R[1, 2] * b2
    e2 = R[2, 0] * b0 + R[2, 1] * b1 + R[2, 2] * b2
    v0, v1, v2, w0, w1, w2 = nu[0], nu[1], nu[2], nu[3], nu[4], nu[5]
    # Ḃ = v + ω × R b
    s0 = v0 + (w1 * e2 - w2 * e1)
    s1 = v1 + (w2 * e0 - w0 * e2)
    s2 = v2 + (w0 * e1 - w1 * e0)
    point[0], point[1], point[2] = y[0] + e0, y[1] + e1, y[2] + e2
    turn = 0.0
    if swivel_radii[c] > 0.0:
        length = swivel_exit(anchors, swivel_frames, swivel_radii, c, point, exit_point)
        d0 = point[0] - exit_point[0]
        d1 = point[1] - exit_point[1]
        d2 = point[2] - exit_point[2]
        # the swivel's turn ρ_C ρ_B γ̇² (analytic.generic._swivel_terms), in the pulley frame
        f = swivel_frames[c]
        a0, a1, a2 = anchors[c, 0], anchors[c, 1], anchors[c, 2]
        bx = f[0, 0] * (point[0] - a0) + f[1, 0] * (point[1] - a1) + f[2, 0] * (point[2] - a2)
        by = f[0, 1] * (point[0] - a0) + f[1, 1] * (point[1] - a1) + f[2, 1] * (point[2] - a2)
        dbx = f[0, 0] * s0 + f[1, 0] * s1 + f[2, 0] * s2
        dby = f[0, 1] * s0 + f[1, 1] * s1 + f[2, 1] * s2
        cx = f[0, 0] * (exit_point[0] - a0) + f[1, 0] * (exit_point[1] - a1)
        cx += f[2, 0] * (exit_point[2] - a2)
        cy = f[0, 1] * (exit_point[0] - a0) + f[1, 1] * (exit_point[1] - a1)
        cy += f[2, 1] * (exit_point[2] - a2)
        rho_b2 = bx * bx + by * by
        gamma_dot = (bx * dby - by * dbx) / rho_b2
        turn = math.hypot(cx, cy) * math.sqrt(rho_b2) * gamma_dot * gamma_dot
        free = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
    else:
        d0 = point[0] - anchors[c, 0]
        d1 = point[1] - anchors[c, 1]
        d2 = point[2] - anchors[c, 2]
        free = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
        length = free
    u0, u1, u2 = d0 / free, d1 / free, d2 / free
    row[_L] = length
    row[_U], row[_U + 1], row[_U + 2] = u0, u1, u2
    row[_E], row[_E + 1], row[_E + 2] = e0, e1, e2
    row[_FREE] = free
    row[_J], row[_J + 1], row[_J + 2] = u0, u1, u2
    row[_J + 3] = e1 * u2 - e2 * u1
    row[_J + 4] = e2 * u0 - e0 * u2
    row[_J + 5] = e0 * u1 - e1 * u0
    ldot = 0.0
    for j in range(6):
        ldot += row[_J + j] * nu[j]
    row[_LDOT] = ldot
    # h = u·(ω×(ω×R b)) + (|Ḃ|² − L̇² − turn)/l_f
    we = w0 * e0 + w1 * e1 + w2 * e2
    ww = w0 * w0 + w1 * w1 + w2 * w2
    centripetal = u0 * (w0 * we - e0 * ww) + u1 * (w1 * we - e1 * ww) + u2 * (w2 * we - e2 * ww)
    return centripetal + (s0 * s0 + s1 * s1 + s2 * s2 - ldot * ldot - turn) / free


@njit(cache=True)
def _accelerations(y: np.ndarray, u: np.ndarray, params: Any) -> None:
    """The twist rate on the task's rows into ``work[6]`` (k,), with everything the state
    needs in the work buffers: R, ν (6,), the cables' rows (n, 16) (L, u, R b_i, T, L̇, l_f,
    J), s̈ (n,) for elastic winches."""
    (_, family, rows, _, _, mass, com, inertia, gravity, lo, hi, armature) = params[:12]
    radius, reference, cable_armature, cable_damping = (
        params[12],
        params[13],
        params[14],
        params[15],
    )
    stiffness, spool_mass, spool_damping, gear = params[16:20]
    R, nu, M, rhs, cables, a_rows, acc, sdd = params[-1][:8]
    n = cables.shape[0]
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
    # f = (m g − m ω×(ω×ρ), ρ × m g − ω × I_O ω), with I_O before the armature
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
    # the armature: diag(a_v) on v_O, R diag(a_ω) Rᵀ on ω
    for i in range(3):
        M[i, i] += armature[i]
        for j in range(3):
            s = 0.0
            for a in range(3):
                s += R[i, a] * armature[3 + a] * R[j, a]
            M[3 + i, 3 + j] += s
    # the cables: T (or its part without the pulleys' L̈) along −Jᵀ
    for c in range(n):
        row = cables[c]
        h = _cable_row(c, y, nu, R, params, row)
        cmd = min(max(u[c], lo[c]), hi[c])
        if family == _TENSION:
            tension = cmd
        elif family == _INEXTENSIBLE:
            # T without the (J_p/r²) J ν̇ part, which joins the mass matrix
            tension = cmd / radius + cable_armature[c] * h + cable_damping[c] * row[_LDOT]
            for i in range(6):
                for j in range(6):
                    M[i, j] += cable_armature[c] * row[_J + i] * row[_J + j]
        else:
            s_c, sd_c = y[7 + k + c], y[7 + k + n + c]
            tension = _elastic_tension(
                stiffness[c], cable_damping[c], row[_L], reference[c] + s_c, row[_LDOT] - sd_c
            )
            sdd[c] = (gear[c] * cmd + tension - spool_damping[c] * sd_c) / spool_mass[c]
        row[_T] = tension
        for j in range(6):
            rhs[j] -= row[_J + j] * tension
    for i in range(k):
        acc[i] = rhs[rows[i]]
        for j in range(k):
            a_rows[i, j] = M[rows[i], rows[j]]
    solve_in_place(a_rows, k, acc.reshape((k, 1)))  # acc ← ν̇ on the task's rows
    if family == _INEXTENSIBLE:
        for c in range(n):
            jacc = 0.0
            for j in range(k):
                jacc += cables[c, _J + rows[j]] * acc[j]
            cables[c, _T] += cable_armature[c] * jacc


@njit(cache=True)
def generic_derivative(t: float, y: np.ndarray, u: np.ndarray, params: Any, dy: np.ndarray) -> None:
    """dy/dt of the generic plant's state y (7 + k, and 2n more for elastic winches) under the
    command u (tensions [N] or motor torques [N·m], (n,)), as
    :meth:`GenericPlatformModel.derivative`. ``params`` from :func:`generic_plant_params`
    (its work buffers are overwritten)."""
    _accelerations(y, u, params)
    work = params[-1]
    nu, acc, sdd = work[1], work[6], work[7]
    w0, w1, w2 = nu[3], nu[4], nu[5]
    qw, qx, qy, qz = y[3], y[4], y[5], y[6]
    dy[0], dy[1], dy[2] = nu[0], nu[1], nu[2]
    # q̇ = ½ (0, ω) ⊗ q for the world-frame ω
    dy[3] = 0.5 * (-w0 * qx - w1 * qy - w2 * qz)
    dy[4] = 0.5 * (w0 * qw + w1 * qz - w2 * qy)
    dy[5] = 0.5 * (-w0 * qz + w1 * qw + w2 * qx)
    dy[6] = 0.5 * (w0 * qy - w1 * qx + w2 * qw)
    k = acc.shape[0]
    for j in range(k):
        dy[7 + j] = acc[j]
    if params[1] == _ELASTIC:
        n = sdd.shape[0]
        for c in range(n):
            dy[7 + k + c] = y[7 + k + n + c]
            dy[7 + k + n + c] = sdd[c]


@njit(cache=True)
def generic_state(params: Any, y: np.ndarray, u: np.ndarray, t: float, st: Any) -> None:
    """Fill the kernel state ``st`` (:class:`~cablesim.compiled.buffers.KState`) from the
    generic plant's state ``y`` and its last command ``u``, as
    :meth:`GenericPlatformModel.state` does."""
    _accelerations(y, u, params)
    task, family, rows = params[0], params[1], params[2]
    radius, reference = params[12], params[13]
    nu, cables = params[-1][1], params[-1][4]
    k = rows.shape[0]
    n = cables.shape[0]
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
    if task == _PLANAR_TRANSLATIONAL or task == _SPATIAL_TRANSLATIONAL:
        st.orientation[0], st.orientation[1] = 1.0, 0.0
        st.orientation[2], st.orientation[3] = 0.0, 0.0
    else:
        for j in range(4):
            st.orientation[j] = y[3 + j]
    for c in range(n):
        for j in range(k):
            st.jacobian[c, j] = cables[c, _J + rows[j]]
        length, ldot = cables[c, _L], cables[c, _LDOT]
        st.cable_length[c] = length
        st.cable_velocity[c] = ldot
        st.tension[c] = cables[c, _T]
        st.cable_rest_length[c] = length
        if family == _INEXTENSIBLE:
            st.motor_angle[c] = (reference[c] - length) / radius
            st.motor_velocity[c] = -ldot / radius
        elif family == _ELASTIC:
            st.motor_angle[c] = y[7 + k + c] / radius
            st.motor_velocity[c] = y[7 + k + n + c] / radius
            st.cable_rest_length[c] = reference[c] + y[7 + k + c]


def _per_cable(values: np.ndarray | None, n: int) -> np.ndarray:
    """A parameter of n cables as a float64 array, zeros where the drive has none."""
    if values is None:
        return np.zeros(n)
    return np.ascontiguousarray(values, dtype=np.float64)


def generic_plant_params(model: GenericPlatformModel) -> tuple[Any, ...]:
    """The kernels' parameter tuple of ``model``: (task code, family code, the task's rows of ν
    (k,), A_i (n, 3) [m], b_i (n, 3) [m], m [kg], c (3,) [m], I_G (3, 3) [kg·m²], g (3,)
    [m/s²], the command range (n,), (n,), the armature (6,), r [m], L0 (n,) [m], J_p/r² (n,)
    [kg], c_p/r² or c_t (n,) [N·s/m], K (n,) [N/m], m_s (n,) [kg], d_s (n,) [N·s/m], g (n,)
    [1/m], the swivels' r_p (n,) [m] (0: a straight cable) and R_P (n, 3, 3), work buffers);
    zeros where the drive has no such parameter."""
    p = model.params
    rows = np.array(model.wrench_rows, dtype=np.int64)
    n, k = p.n_cables, rows.shape[0]
    swivel_radii, swivel_frames = per_cable(n, p.swivel_rows, p.swivel_frames, p.swivel_radii)
    work = (
        np.empty((3, 3)),  # R
        np.empty(6),  # ν
        np.empty((6, 6)),  # the mass matrix
        np.empty(6),  # the right-hand side
        np.empty((n, _CABLE_COLUMNS)),  # per cable: L, u, R b_i, T, L̇, l_f, J
        np.empty((k, k)),  # the task's rows of the mass matrix, then their LU factors
        np.empty(k),  # the right-hand side on the task's rows, then ν̇ there
        np.zeros(n),  # s̈ (elastic winches)
        np.empty(3),  # an attachment point B
        np.empty(3),  # a swivel's exit point C
    )
    radius = float(p.winch_radius) if math.isfinite(p.winch_radius) else 0.0
    return (
        _TASK_CODES[p.task],
        _FAMILY_CODES[str(p.drive.plant_family)],
        rows,
        np.ascontiguousarray(p.anchors, dtype=np.float64),
        np.ascontiguousarray(p.attachments, dtype=np.float64),
        float(p.mass),
        np.ascontiguousarray(p.com, dtype=np.float64),
        np.ascontiguousarray(p.inertia, dtype=np.float64),
        np.ascontiguousarray(p.gravity, dtype=np.float64),
        np.ascontiguousarray(p.command_range[:, 0], dtype=np.float64),
        np.ascontiguousarray(p.command_range[:, 1], dtype=np.float64),
        np.ascontiguousarray(p.armature, dtype=np.float64),
        radius,
        _per_cable(p.reference_length, n),
        _per_cable(p.cable_armature, n),
        _per_cable(p.cable_damping, n),
        _per_cable(p.stiffness, n),
        _per_cable(p.spool_mass, n),
        _per_cable(p.spool_damping, n),
        _per_cable(p.motor_gear, n),
        np.ascontiguousarray(swivel_radii, dtype=np.float64),
        np.ascontiguousarray(swivel_frames, dtype=np.float64),
        work,
    )
