"""The KNTU analytic plant (:class:`cablesim.analytic.kntu.KntuModel`) in compiled code: its
right-hand side as a numba kernel, integrated by the compiled DOP853
(:mod:`cablesim.compiled.plant_dop853`) with the Python model's tolerances.

No MuJoCo here either: the cable geometry, the mass matrix M(x) and the right-hand side W τ − h of
eq. (1) are summed cable by cable in one pass (the equations of :mod:`cablesim.analytic.kntu`,
written out without temporaries: 13 evaluations per control period make this the plant's cost),
and the twist rate solves M ν̇ = W τ − h by its block structure: M = [[D I, −[s]×], [[s]×, J]]
(D the platform's and the rods' masses, s their first moment about G, J their inertia) leaves
a 3×3 symmetric positive definite Schur complement for ω̇, solved by its adjugate, and v̇ from
ω̇ (where ``np.linalg.solve`` in the Python model runs LAPACK's ``gesv`` on the whole 6×6:
the two agree to round-off, ~3e-14 of the largest derivative on the seed scenarios' states, as
the 6×6 elimination did). It is tested against the scipy plant, not against the feed-forward's
model kernels (:mod:`cablesim.compiled.decentralized_pd`).

:class:`cablesim.compiled.plants.CompiledKntuModel` integrates it. The kernel is inlined into the
integrator's machine code (``inline="always"``): a call passes the parameter tuple's arrays
field by field, 13 times a period; inlined, a period cost ~13 % less on the 2-core AMD EPYC
machine of docs/performance.md.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numba import njit

from cablesim.analytic.kntu import KntuModel
from cablesim.compiled.decentralized_pd import rotation_matrix

__all__ = ["kntu_derivative", "kntu_plant_params"]


@njit(cache=True, inline="always")
def kntu_derivative(t: float, y: np.ndarray, u: np.ndarray, params: Any, dy: np.ndarray) -> None:
    """dy/dt (13,) of the KNTU state y = [g, q, v, ω] (13,) under the tensions u [N] (m,), as
    :meth:`cablesim.analytic.kntu.KntuModel.derivative`: M(x) ν̇ = W τ − h(x, ν) of eq. (1) with
    the cable rods' point masses m_i = ρ L_i / 3 at B_i, their velocity terms and (optionally)
    weight, solved for ν̇. ``params`` from :func:`kntu_plant_params` (its work buffers are
    overwritten)."""
    (mass, inertia, rho, gravity, anchors, attachments, cable_inertia, cable_weight, work) = params
    R = work[0]
    m = anchors.shape[0]
    qw, qx, qy, qz = y[3], y[4], y[5], y[6]
    v0, v1, v2 = y[7], y[8], y[9]
    w0, w1, w2 = y[10], y[11], y[12]
    rotation_matrix(qw, qx, qy, qz, R)
    k = rho / 3.0
    ww = w0 * w0 + w1 * w1 + w2 * w2
    g0, g1, g2 = gravity[0], gravity[1], gravity[2]
    # sums over the cables: Σ m, Σ m E, Σ m E Eᵀ (symmetric), Σ f, Σ E × f
    msum = 0.0
    s0 = s1 = s2 = 0.0
    p00 = p01 = p02 = p11 = p12 = p22 = 0.0
    f0 = f1 = f2 = 0.0
    n0 = n1 = n2 = 0.0
    for c in range(m):
        b0, b1, b2 = attachments[c, 0], attachments[c, 1], attachments[c, 2]
        e0 = R[0, 0] * b0 + R[0, 1] * b1 + R[0, 2] * b2
        e1 = R[1, 0] * b0 + R[1, 1] * b1 + R[1, 2] * b2
        e2 = R[2, 0] * b0 + R[2, 1] * b1 + R[2, 2] * b2
        a0 = y[0] + e0
        a1 = y[1] + e1
        a2 = y[2] + e2
        d0 = a0 - anchors[c, 0]
        d1 = a1 - anchors[c, 1]
        d2 = a2 - anchors[c, 2]
        L = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
        inv_l = 1.0 / L
        u0, u1, u2 = d0 * inv_l, d1 * inv_l, d2 * inv_l
        # the tension: −τ ŝ at B_i
        fc0 = -u[c] * u0
        fc1 = -u[c] * u1
        fc2 = -u[c] * u2
        if cable_inertia:
            mc = k * L
            msum += mc
            s0 += mc * e0
            s1 += mc * e1
            s2 += mc * e2
            p00 += mc * e0 * e0
            p01 += mc * e0 * e1
            p02 += mc * e0 * e2
            p11 += mc * e1 * e1
            p12 += mc * e1 * e2
            p22 += mc * e2 * e2
            # v_B = v + ω × E; F_v = −(ρ/3)(L̇ v_B − ½ |v_B|² ŝ) (the rods' centripetal
            # forces −m ω × (ω × E) are summed after the loop)
            vb0 = v0 + (w1 * e2 - w2 * e1)
            vb1 = v1 + (w2 * e0 - w0 * e2)
            vb2 = v2 + (w0 * e1 - w1 * e0)
            ldot = u0 * vb0 + u1 * vb1 + u2 * vb2
            half_vb = 0.5 * (vb0 * vb0 + vb1 * vb1 + vb2 * vb2)
            fc0 -= k * (ldot * vb0 - half_vb * u0)
            fc1 -= k * (ldot * vb1 - half_vb * u1)
            fc2 -= k * (ldot * vb2 - half_vb * u2)
        if cable_weight:
            # F_w = ρ [(g⃗ · (A + B)/2) ŝ + (L/2) g⃗]
            mid = 0.5 * ((anchors[c, 0] + a0) * g0 + (anchors[c, 1] + a1) * g1)
            mid += 0.5 * (anchors[c, 2] + a2) * g2
            fc0 += rho * (mid * u0 + 0.5 * L * g0)
            fc1 += rho * (mid * u1 + 0.5 * L * g1)
            fc2 += rho * (mid * u2 + 0.5 * L * g2)
        f0 += fc0
        f1 += fc1
        f2 += fc2
        n0 += e1 * fc2 - e2 * fc1
        n1 += e2 * fc0 - e0 * fc2
        n2 += e0 * fc1 - e1 * fc0
    if cable_inertia:
        # Σ −m ω × (ω × E) = ω × (s × ω) = |ω|² s − (ω · s) ω, with s = Σ m E, and their
        # moments Σ E × (−m ω × (ω × E)) = ω × (P ω), P = Σ m E Eᵀ
        sw = s0 * w0 + s1 * w1 + s2 * w2
        f0 -= sw * w0 - ww * s0
        f1 -= sw * w1 - ww * s1
        f2 -= sw * w2 - ww * s2
        pw0 = p00 * w0 + p01 * w1 + p02 * w2
        pw1 = p01 * w0 + p11 * w1 + p12 * w2
        pw2 = p02 * w0 + p12 * w1 + p22 * w2
        n0 += w1 * pw2 - w2 * pw1
        n1 += w2 * pw0 - w0 * pw2
        n2 += w0 * pw1 - w1 * pw0
    # I_w = R I_G Rᵀ (symmetric: its upper triangle from T = R I_G) and the gyroscopic term
    # −ω × I_w ω
    r00, r01, r02 = R[0, 0], R[0, 1], R[0, 2]
    r10, r11, r12 = R[1, 0], R[1, 1], R[1, 2]
    r20, r21, r22 = R[2, 0], R[2, 1], R[2, 2]
    i00, i01, i02 = inertia[0, 0], inertia[0, 1], inertia[0, 2]
    i10, i11, i12 = inertia[1, 0], inertia[1, 1], inertia[1, 2]
    i20, i21, i22 = inertia[2, 0], inertia[2, 1], inertia[2, 2]
    t00 = r00 * i00 + r01 * i10 + r02 * i20
    t01 = r00 * i01 + r01 * i11 + r02 * i21
    t02 = r00 * i02 + r01 * i12 + r02 * i22
    t10 = r10 * i00 + r11 * i10 + r12 * i20
    t11 = r10 * i01 + r11 * i11 + r12 * i21
    t12 = r10 * i02 + r11 * i12 + r12 * i22
    t20 = r20 * i00 + r21 * i10 + r22 * i20
    t21 = r20 * i01 + r21 * i11 + r22 * i21
    t22 = r20 * i02 + r21 * i12 + r22 * i22
    j00 = t00 * r00 + t01 * r01 + t02 * r02
    j01 = t00 * r10 + t01 * r11 + t02 * r12
    j02 = t00 * r20 + t01 * r21 + t02 * r22
    j11 = t10 * r10 + t11 * r11 + t12 * r12
    j12 = t10 * r20 + t11 * r21 + t12 * r22
    j22 = t20 * r20 + t21 * r21 + t22 * r22
    iw0 = j00 * w0 + j01 * w1 + j02 * w2
    iw1 = j01 * w0 + j11 * w1 + j12 * w2
    iw2 = j02 * w0 + j12 * w1 + j22 * w2
    # W τ − h: the force, then the moment about G
    r0 = mass * g0 + f0
    r1 = mass * g1 + f1
    r2 = mass * g2 + f2
    r3 = (w2 * iw1 - w1 * iw2) + n0
    r4 = (w0 * iw2 - w2 * iw0) + n1
    r5 = (w1 * iw0 - w0 * iw1) + n2
    # M(x) = [[D I, −[s]×], [[s]×, J]], D = M + Σ m, s = Σ m E, J = I_w + Σ m (|E|² I − E Eᵀ):
    # by block elimination, (J − (|s|² I − s sᵀ) / D) ω̇ = r_ω − s × r_v / D (the Schur
    # complement, symmetric positive definite as M is) and v̇ = (r_v + s × ω̇) / D
    dm = mass + msum
    inv_dm = 1.0 / dm
    trace = p00 + p11 + p22
    ss = s0 * s0 + s1 * s1 + s2 * s2
    c00 = j00 + (trace - p00) - (ss - s0 * s0) * inv_dm
    c11 = j11 + (trace - p11) - (ss - s1 * s1) * inv_dm
    c22 = j22 + (trace - p22) - (ss - s2 * s2) * inv_dm
    c01 = j01 - p01 + s0 * s1 * inv_dm
    c02 = j02 - p02 + s0 * s2 * inv_dm
    c12 = j12 - p12 + s1 * s2 * inv_dm
    b0 = r3 - (s1 * r2 - s2 * r1) * inv_dm
    b1 = r4 - (s2 * r0 - s0 * r2) * inv_dm
    b2 = r5 - (s0 * r1 - s1 * r0) * inv_dm
    # the 3×3 solve by the adjugate of the symmetric Schur complement
    a00 = c11 * c22 - c12 * c12
    a01 = c02 * c12 - c01 * c22
    a02 = c01 * c12 - c02 * c11
    a11 = c00 * c22 - c02 * c02
    a12 = c01 * c02 - c00 * c12
    a22 = c00 * c11 - c01 * c01
    inv_det = 1.0 / (c00 * a00 + c01 * a01 + c02 * a02)
    al0 = (a00 * b0 + a01 * b1 + a02 * b2) * inv_det
    al1 = (a01 * b0 + a11 * b1 + a12 * b2) * inv_det
    al2 = (a02 * b0 + a12 * b1 + a22 * b2) * inv_det
    dy[7] = (r0 + (s1 * al2 - s2 * al1)) * inv_dm
    dy[8] = (r1 + (s2 * al0 - s0 * al2)) * inv_dm
    dy[9] = (r2 + (s0 * al1 - s1 * al0)) * inv_dm
    dy[10] = al0
    dy[11] = al1
    dy[12] = al2
    dy[0] = v0
    dy[1] = v1
    dy[2] = v2
    # q̇ = ½ (0, ω) ⊗ q for the world-frame angular velocity
    dy[3] = -0.5 * (w0 * qx + w1 * qy + w2 * qz)
    dy[4] = 0.5 * (qw * w0 + w1 * qz - w2 * qy)
    dy[5] = 0.5 * (qw * w1 + w2 * qx - w0 * qz)
    dy[6] = 0.5 * (qw * w2 + w0 * qy - w1 * qx)


def kntu_plant_params(model: KntuModel) -> tuple[Any, ...]:
    """The kernels' parameter tuple of ``model``: (M [kg], I_G (3, 3) [kg·m²], ρ [kg/m],
    g⃗ (3,) [m/s²], A_i (m, 3) [m], b_i (m, 3) [m], cable inertia, cable weight, work buffers
    of :func:`kntu_derivative` and of the state kernel)."""
    p = model.params
    m = int(np.shape(p.anchors)[0])
    work = (
        np.empty((3, 3)),  # R
        np.empty((3, m, 3)),  # the state's arms E_i, attachments B_i, unit vectors ŝ_i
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
