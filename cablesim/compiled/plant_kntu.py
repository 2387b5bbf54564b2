"""The KNTU analytic plant (:class:`cablesim.analytic.kntu.KntuModel`) in compiled code: its
right-hand side as a numba kernel, integrated by the compiled DOP853
(:mod:`cablesim.compiled.plant_dop853`) with the Python model's tolerances.

No MuJoCo here either: the geometry and the mass matrix and bias of eq. (1) are the kernels of the
KNTU feed-forward (:func:`cablesim.compiled.decentralized_pd.kntu_geometry`,
:func:`~cablesim.compiled.decentralized_pd.kntu_dynamics`, each tested against the Python model);
the twist rate solves M ν̇ = W τ − h by Gaussian elimination with partial pivoting (as LAPACK's
``gesv`` that ``np.linalg.solve`` calls).

:class:`cablesim.compiled.plants.CompiledKntuModel` integrates it.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numba import njit

from cablesim.analytic.kntu import KntuModel
from cablesim.compiled.decentralized_pd import kntu_dynamics, kntu_geometry

__all__ = ["kntu_derivative", "kntu_plant_params"]


@njit(cache=True)
def _solve(a: np.ndarray, b: np.ndarray, x: np.ndarray) -> None:
    """x = a⁻¹ b for a (n, n) (overwritten by its LU factors) by Gaussian elimination with
    partial pivoting; b (n,) overwritten."""
    n = b.shape[0]
    for k in range(n):
        p = k
        big = abs(a[k, k])
        for i in range(k + 1, n):
            if abs(a[i, k]) > big:
                big = abs(a[i, k])
                p = i
        if p != k:
            for j in range(n):
                a[k, j], a[p, j] = a[p, j], a[k, j]
            b[k], b[p] = b[p], b[k]
        piv = a[k, k]
        for i in range(k + 1, n):
            m = a[i, k] / piv
            a[i, k] = m
            for j in range(k + 1, n):
                a[i, j] -= m * a[k, j]
            b[i] -= m * b[k]
    for i in range(n - 1, -1, -1):
        s = b[i]
        for j in range(i + 1, n):
            s -= a[i, j] * x[j]
        x[i] = s / a[i, i]


@njit(cache=True)
def kntu_derivative(t: float, y: np.ndarray, u: np.ndarray, params: Any, dy: np.ndarray) -> None:
    """dy/dt (13,) of the KNTU state y = [g, q, v, ω] (13,) under the tensions u [N] (m,), as
    :meth:`cablesim.analytic.kntu.KntuModel.derivative`. ``params`` from
    :func:`kntu_plant_params`."""
    (mass, inertia, rho, gravity, anchors, attachments, cable_inertia, cable_weight, work) = params
    R, arm, attach, length, unit, jac, Mm, h, force, rhs, acc = work
    m = anchors.shape[0]
    kntu_geometry(anchors, attachments, y[0:3], y[3:7], R, arm, attach, length, unit, jac)
    kntu_dynamics(
        mass,
        inertia,
        rho,
        gravity,
        anchors,
        R,
        arm,
        attach,
        length,
        unit,
        y[7:10],
        y[10:13],
        cable_inertia,
        cable_weight,
        True,
        Mm,
        h,
        force,
    )
    # right-hand side W τ − h: the tension −τ_i ŝ_i at B_i and its moment E_i × (−τ_i ŝ_i)
    for j in range(6):
        rhs[j] = -h[j]
    for c in range(m):
        f0 = -u[c] * unit[c, 0]
        f1 = -u[c] * unit[c, 1]
        f2 = -u[c] * unit[c, 2]
        e0, e1, e2 = arm[c, 0], arm[c, 1], arm[c, 2]
        rhs[0] += f0
        rhs[1] += f1
        rhs[2] += f2
        rhs[3] += e1 * f2 - e2 * f1
        rhs[4] += e2 * f0 - e0 * f2
        rhs[5] += e0 * f1 - e1 * f0
    _solve(Mm, rhs, acc)
    qw, qx, qy, qz = y[3], y[4], y[5], y[6]
    wx, wy, wz = y[10], y[11], y[12]
    dy[0] = y[7]
    dy[1] = y[8]
    dy[2] = y[9]
    # q̇ = ½ (0, ω) ⊗ q for the world-frame angular velocity
    dy[3] = -0.5 * (wx * qx + wy * qy + wz * qz)
    dy[4] = 0.5 * (qw * wx + wy * qz - wz * qy)
    dy[5] = 0.5 * (qw * wy + wz * qx - wx * qz)
    dy[6] = 0.5 * (qw * wz + wx * qy - wy * qx)
    for j in range(6):
        dy[7 + j] = acc[j]


def kntu_plant_params(model: KntuModel) -> tuple[Any, ...]:
    """The kernels' parameter tuple of ``model``: (M [kg], I_G (3, 3) [kg·m²], ρ [kg/m],
    g⃗ (3,) [m/s²], A_i (m, 3) [m], b_i (m, 3) [m], cable inertia, cable weight, work buffers
    of :func:`kntu_derivative`)."""
    p = model.params
    m = int(np.asarray(p.anchors).shape[0])
    work = (
        np.empty((3, 3)),  # R
        np.empty((m, 3)),  # E_i
        np.empty((m, 3)),  # B_i
        np.empty(m),  # L_i
        np.empty((m, 3)),  # ŝ_i
        np.empty((m, 6)),  # J
        np.empty((6, 6)),  # M(x), then its LU factors
        np.empty(6),  # h
        np.empty((m, 3)),  # rod forces
        np.empty(6),  # W τ − h
        np.empty(6),  # ν̇
    )
    return (
        float(p.M),
        np.ascontiguousarray(p.inertia, dtype=np.float64),
        float(p.rho),
        np.ascontiguousarray(p.gravity, dtype=np.float64),
        np.ascontiguousarray(p.anchors, dtype=np.float64),
        np.ascontiguousarray(p.attachments, dtype=np.float64),
        bool(model.cable_inertia),
        bool(model.cable_weight),
        work,
    )
