"""Paper 002's decentralised PD (:class:`~cablesim.control.decentralized_pd.DecentralizedPD`) as a
numba kernel.

The kernel does what ``DecentralizedPD.compute(t, state, point)`` does for a trajectory point,
with the law's own functions of :mod:`cablesim.control.decentralized_pd` compiled
(``pd_wrench_ahead``, ``add_feedforward``, ``clamp_command``): the reference carried half a
control period ahead at constant acceleration, the measured pose carried forward by the measured
twist (the twist by the reference acceleration), the PD wrench 𝓕 = K_p e + K_d ė plus the
feed-forward of the controller's platform model
(:mod:`cablesim.bridges.spatial_platform`, paper 002's :mod:`cablesim.analytic.kntu` for any m
cables, with the centre of mass anywhere on the platform and a full inertia tensor:
M(x) ν̇_d + h(x, ν), or the static bias, or nothing), then the tension distribution at the
structure matrix W = −Jᵀ of the predicted pose.

Covered:

- feed-forward ``"full"``, ``"gravity"`` and ``"none"``, with and without the cable rods in the
  model (``cable_inertia``: rod mass matrix and velocity terms; ``cable_weight``: rod weight);
- ``period`` set (half-period prediction) or ``None`` (law evaluated at the sample);
- tension methods ``"qp"`` and ``"lp"`` with the DAQP backend (the controller's reusable
  :class:`~cablesim.control.tension_solver.TensionSolver`; the kernel calls
  :func:`cablesim.compiled.tension.solve_distribution`) under every fallback policy, and
  ``"pinv"`` (minimum-norm tensions, command clamped to [0, command_max]).

Not covered (:func:`compile_decentralized_pd` returns ``None``): the qpsolvers backends
(``tension.solver`` other than ``"daqp"``) and the registered tension methods without a compiled
form (``cablesim.tension.kernel_method_code``: a plug-in's). The hold behaviour for
``reference=None`` is not ported: the kernel always reads the
:class:`~cablesim.compiled.buffers.KReference` it is given.

The kernel reads the controller's configuration (gains, model, bounds, period) when it is
compiled: change the controller afterwards (e.g. its ``period``) and compile it again.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numba
import numpy as np
from numba.extending import register_jitable

from cablesim.compiled.buffers import CompiledController, status_code
from cablesim.compiled.swivel import swivel_exit
from cablesim.compiled.tension import (
    FALLBACK_CLIP,
    FALLBACK_LEAST_VIOLATION,
    FALLBACK_NONE,
    FALLBACK_RAISE,
    METHOD_PINV,
    METHOD_QP,
    RESULT_EDGE,
    RESULT_FAILED,
    RESULT_FALLBACK,
    RESULT_OPTIMAL,
    RESULT_RAISE,
    minimum_norm,
    solve_distribution,
)
from cablesim.control.decentralized_pd import (
    POSE_SIZE,
    add_feedforward,
    clamp_command,
    pd_wrench_ahead,
    pose_views,
    rotate_quaternion,
    write_rotation_error,
)
from cablesim.robots.swivel import per_cable
from cablesim.tension.registry import kernel_method_code

if TYPE_CHECKING:
    from cablesim.control.decentralized_pd import DecentralizedPD

__all__ = [
    "ERROR_INFEASIBLE",
    "ERROR_SOLVER",
    "FEEDFORWARD_FULL",
    "FEEDFORWARD_GRAVITY",
    "FEEDFORWARD_NONE",
    "STRUCTURE_PARAM",
    "WRENCH_PARAM",
    "compile_decentralized_pd",
    "decentralized_pd_kernel",
    "kntu_dynamics",
    "kntu_geometry",
    "rotation_matrix",
]

#: feed-forward modes of the kernel (``DecentralizedPD.feedforward``)
FEEDFORWARD_FULL = 0
FEEDFORWARD_GRAVITY = 1
FEEDFORWARD_NONE = 2
_FEEDFORWARD = {"full": FEEDFORWARD_FULL, "gravity": FEEDFORWARD_GRAVITY, "none": FEEDFORWARD_NONE}

_FALLBACK = {
    "raise": FALLBACK_RAISE,
    "least_violation": FALLBACK_LEAST_VIOLATION,
    "clip": FALLBACK_CLIP,
    "none": FALLBACK_NONE,
}

#: where ``CompiledController.params`` holds, after each call, the requested wrench 𝓕 (6,)
#: [N, N·m] and the structure matrix W (6, m) it was distributed with (``info["wrench"]`` and
#: ``info["structure_matrix"]`` of the Python output)
WRENCH_PARAM = 31
STRUCTURE_PARAM = 30

#: kernel return codes (keys of ``CompiledController.errors``)
ERROR_INFEASIBLE = 1
ERROR_SOLVER = 2

_ST_OPTIMAL = status_code("optimal")
_ST_PINV = status_code("pseudo_inverse")
_ST_PINV_CLAMPED = status_code("pseudo_inverse:clamped")
_ST_LEAST_VIOLATION = status_code("fallback:least_violation")
_ST_CLIP = status_code("fallback:clip")
_ST_NONE = status_code("fallback:none")

# the law's plain functions (cablesim.control.decentralized_pd), compiled where the kernel calls
# them
for _law in (
    pose_views,
    rotate_quaternion,
    write_rotation_error,
    pd_wrench_ahead,
    add_feedforward,
    clamp_command,
):
    register_jitable(_law)


# ---------------------------------------------------------------------------------- kinematics
@numba.njit(cache=True)
def rotation_matrix(qw, qx, qy, qz, R):  # pragma: no cover - compiled
    """R (3, 3) ← the rotation of the unit quaternion [w, x, y, z] (``quat_to_matrix`` of
    :mod:`cablesim.analytic.kntu`, operation by operation)."""
    R[0, 0] = 1 - 2 * (qy * qy + qz * qz)
    R[0, 1] = 2 * (qx * qy - qw * qz)
    R[0, 2] = 2 * (qx * qz + qw * qy)
    R[1, 0] = 2 * (qx * qy + qw * qz)
    R[1, 1] = 1 - 2 * (qx * qx + qz * qz)
    R[1, 2] = 2 * (qy * qz - qw * qx)
    R[2, 0] = 2 * (qx * qz - qw * qy)
    R[2, 1] = 2 * (qy * qz + qw * qx)
    R[2, 2] = 1 - 2 * (qx * qx + qy * qy)


@numba.njit(cache=True)
def kntu_geometry(anchors, attachments, p, q, R, arm, attach, length, unit, jac):
    """Cable geometry of the KNTU platform at the pose (g [m], shape (3,); q [w, x, y, z],
    shape (4,)), written into the buffers: R (3, 3) rotation, arm (m, 3) E_i = R b_i [m],
    attach (m, 3) B_i = g + E_i [m], length (m,) L_i [m], unit (m, 3) ŝ_i (A_i → B_i), jac (m, 6)
    J = [ŝ_iᵀ, (E_i × ŝ_i)ᵀ]. ``anchors`` A_i and ``attachments`` b_i: (m, 3) [m].
    Same operations as :func:`cablesim.analytic.kntu.cable_geometry`."""
    rotation_matrix(q[0], q[1], q[2], q[3], R)
    for i in range(anchors.shape[0]):
        b0, b1, b2 = attachments[i, 0], attachments[i, 1], attachments[i, 2]
        ss = 0.0
        for j in range(3):
            e = b0 * R[j, 0] + b1 * R[j, 1] + b2 * R[j, 2]
            arm[i, j] = e
            a = p[j] + e
            attach[i, j] = a
            d = a - anchors[i, j]
            unit[i, j] = d
            ss += d * d
        L = math.sqrt(ss)
        length[i] = L
        _direction(i, L, arm, unit, jac)


@numba.njit(cache=True, inline="always")
def _direction(i, norm, arm, unit, jac):
    """Row i: ``unit[i]`` (holding the cable vector, of length ``norm`` [m]) made the unit ŝ_i,
    and the Jacobian row J_i = [ŝ_iᵀ, (E_i × ŝ_i)ᵀ]."""
    u0 = unit[i, 0] / norm
    u1 = unit[i, 1] / norm
    u2 = unit[i, 2] / norm
    unit[i, 0], unit[i, 1], unit[i, 2] = u0, u1, u2
    e0, e1, e2 = arm[i, 0], arm[i, 1], arm[i, 2]
    jac[i, 0], jac[i, 1], jac[i, 2] = u0, u1, u2
    jac[i, 3] = e1 * u2 - e2 * u1
    jac[i, 4] = e2 * u0 - e0 * u2
    jac[i, 5] = e0 * u1 - e1 * u0


@numba.njit(cache=True)
def swivel_geometry(anchors, radii, frames, attach, arm, length, unit, jac, exit_point):
    """After :func:`kntu_geometry`: the rows of cables over a swivel pulley (``radii`` r_p (m,)
    [m] > 0; ``frames`` R_P (m, 3, 3)) run from the pulley's exit point C_i (``exit_point``
    (3,), a work buffer): length r_p β + l_f, ŝ_i = (B_i − C_i)/l_f and its Jacobian row, as
    :func:`cablesim.bridges.spatial_platform.cable_geometry`."""
    for i in range(radii.shape[0]):
        if radii[i] <= 0.0:
            continue
        length[i] = swivel_exit(anchors, frames, radii, i, attach[i], exit_point)
        ss = 0.0
        for j in range(3):
            d = attach[i, j] - exit_point[j]
            unit[i, j] = d
            ss += d * d
        _direction(i, math.sqrt(ss), arm, unit, jac)


@numba.njit(cache=True)
def kntu_dynamics(
    mass,
    inertia,
    com,
    rho,
    gravity,
    anchors,
    R,
    arm,
    attach,
    length,
    unit,
    v,
    w,
    cable_inertia,
    cable_weight,
    with_mass,
    Mm,
    h,
    force,
):
    """Mass matrix M(x) (6, 6) [kg, kg·m, kg·m²] (into ``Mm`` when ``with_mass``) and bias
    h(x, ν) (6,) [N, N·m] (into ``h``) of the KNTU platform at a geometry from
    :func:`kntu_geometry`, for the world twist v [m/s], ω [rad/s] (3,) each.

    ``mass`` M [kg], ``inertia`` I_G (3, 3) [kg·m²] in the platform frame, ``com`` c (3,) [m]
    the centre of mass from the reference point P in the platform frame (the twist is P's),
    ``rho`` ρ [kg/m],
    ``gravity`` g⃗ (3,) [m/s²], ``anchors`` (m, 3) [m]; ``force`` (m, 3) is a work buffer (the rod
    forces [N] on B_i on return). Same operations as :func:`cablesim.analytic.kntu.mass_matrix`
    and :func:`cablesim.analytic.kntu.bias`, extended as
    :mod:`cablesim.bridges.spatial_platform` (centre of mass off P: the inertia about P and the
    terms of ρ = R c)."""
    m = arm.shape[0]
    # I_w = R I_G Rᵀ (row-wise R I_G first, as the matmul chain associates)
    RI = np.empty((3, 3))
    for i in range(3):
        for j in range(3):
            RI[i, j] = R[i, 0] * inertia[0, j] + R[i, 1] * inertia[1, j] + R[i, 2] * inertia[2, j]
    Iw = np.empty((3, 3))
    for i in range(3):
        for j in range(3):
            Iw[i, j] = RI[i, 0] * R[j, 0] + RI[i, 1] * R[j, 1] + RI[i, 2] * R[j, 2]
    # ρ = R c and the inertia about P: I_P = R I_G Rᵀ + M (|ρ|² 1 − ρ ρᵀ)
    r0 = R[0, 0] * com[0] + R[0, 1] * com[1] + R[0, 2] * com[2]
    r1 = R[1, 0] * com[0] + R[1, 1] * com[1] + R[1, 2] * com[2]
    r2 = R[2, 0] * com[0] + R[2, 1] * com[1] + R[2, 2] * com[2]
    offset = com[0] != 0.0 or com[1] != 0.0 or com[2] != 0.0
    if offset:
        rr = r0 * r0 + r1 * r1 + r2 * r2
        rv = (r0, r1, r2)
        for i in range(3):
            for j in range(3):
                Iw[i, j] += mass * ((rr if i == j else 0.0) - rv[i] * rv[j])
    k = rho / 3.0
    if with_mass:
        for i in range(6):
            for j in range(6):
                Mm[i, j] = 0.0
        for i in range(3):
            for j in range(3):
                Mm[3 + i, 3 + j] = Iw[i, j]
        # ±[M ρ]× off the diagonal (zero with G on P)
        s0 = mass * r0
        s1 = mass * r1
        s2 = mass * r2
        if not cable_inertia:
            Mm[0, 0] = mass
            Mm[1, 1] = mass
            Mm[2, 2] = mass
        else:
            # point masses m_i = ρ L_i / 3 at B_i: ±[Σ m E]× off the diagonal,
            # Σ m (|E|² I − E Eᵀ) in the rotation block
            msum = 0.0
            trace = 0.0
            P = np.zeros((3, 3))
            for c in range(m):
                mc = k * length[c]
                msum += mc
                me0 = mc * arm[c, 0]
                me1 = mc * arm[c, 1]
                me2 = mc * arm[c, 2]
                s0 += me0
                s1 += me1
                s2 += me2
                trace += me0 * arm[c, 0] + me1 * arm[c, 1] + me2 * arm[c, 2]
                for i in range(3):
                    mei = me0 if i == 0 else (me1 if i == 1 else me2)
                    for j in range(3):
                        P[i, j] += mei * arm[c, j]
            dm = mass + msum
            Mm[0, 0] = dm
            Mm[1, 1] = dm
            Mm[2, 2] = dm
            for i in range(3):
                for j in range(3):
                    Mm[3 + i, 3 + j] -= P[i, j]
            Mm[3, 3] += trace
            Mm[4, 4] += trace
            Mm[5, 5] += trace
        # S = [s]×, s = M ρ + Σ m_i E_i; Mm[:3, 3:] = −S, Mm[3:, :3] = S
        Mm[3, 1] = -s2
        Mm[3, 2] = s1
        Mm[4, 0] = s2
        Mm[4, 2] = -s0
        Mm[5, 0] = -s1
        Mm[5, 1] = s0
        Mm[0, 4] = s2
        Mm[0, 5] = -s1
        Mm[1, 3] = -s2
        Mm[1, 5] = s0
        Mm[2, 3] = s1
        Mm[2, 4] = -s0
    # rod forces on B_i beyond −τ ŝ − m (v̇ + ω̇ × E)
    w0, w1, w2 = w[0], w[1], w[2]
    ww = w0 * w0 + w1 * w1 + w2 * w2
    for c in range(m):
        force[c, 0] = 0.0
        force[c, 1] = 0.0
        force[c, 2] = 0.0
    if cable_inertia:
        for c in range(m):
            e0, e1, e2 = arm[c, 0], arm[c, 1], arm[c, 2]
            u0, u1, u2 = unit[c, 0], unit[c, 1], unit[c, 2]
            vb0 = v[0] + (w1 * e2 - w2 * e1)
            vb1 = v[1] + (w2 * e0 - w0 * e2)
            vb2 = v[2] + (w0 * e1 - w1 * e0)
            ldot = u0 * vb0 + u1 * vb1 + u2 * vb2
            vb_sq = vb0 * vb0 + vb1 * vb1 + vb2 * vb2
            force[c, 0] -= k * (ldot * vb0 - 0.5 * vb_sq * u0)
            force[c, 1] -= k * (ldot * vb1 - 0.5 * vb_sq * u1)
            force[c, 2] -= k * (ldot * vb2 - 0.5 * vb_sq * u2)
            # ω × (ω × E) = ω (ω · E) − |ω|² E
            we = e0 * w0 + e1 * w1 + e2 * w2
            kl = k * length[c]
            force[c, 0] -= kl * (we * w0 - ww * e0)
            force[c, 1] -= kl * (we * w1 - ww * e1)
            force[c, 2] -= kl * (we * w2 - ww * e2)
    if cable_weight:
        g0, g1, g2 = gravity[0], gravity[1], gravity[2]
        for c in range(m):
            mid = (
                0.5 * (anchors[c, 0] + attach[c, 0]) * g0
                + 0.5 * (anchors[c, 1] + attach[c, 1]) * g1
                + 0.5 * (anchors[c, 2] + attach[c, 2]) * g2
            )
            hl = 0.5 * length[c]
            force[c, 0] += rho * (mid * unit[c, 0] + hl * g0)
            force[c, 1] += rho * (mid * unit[c, 1] + hl * g1)
            force[c, 2] += rho * (mid * unit[c, 2] + hl * g2)
    # −h = (M g⃗ + Σ f, −ω × I_w ω + Σ E × f)
    f0 = 0.0
    f1 = 0.0
    f2 = 0.0
    P01 = 0.0
    P02 = 0.0
    P10 = 0.0
    P12 = 0.0
    P20 = 0.0
    P21 = 0.0
    for c in range(m):
        fc0, fc1, fc2 = force[c, 0], force[c, 1], force[c, 2]
        f0 += fc0
        f1 += fc1
        f2 += fc2
        e0, e1, e2 = arm[c, 0], arm[c, 1], arm[c, 2]
        P01 += e0 * fc1
        P02 += e0 * fc2
        P10 += e1 * fc0
        P12 += e1 * fc2
        P20 += e2 * fc0
        P21 += e2 * fc1
    iw0 = Iw[0, 0] * w0 + Iw[0, 1] * w1 + Iw[0, 2] * w2
    iw1 = Iw[1, 0] * w0 + Iw[1, 1] * w1 + Iw[1, 2] * w2
    iw2 = Iw[2, 0] * w0 + Iw[2, 1] * w1 + Iw[2, 2] * w2
    h[0] = -(mass * gravity[0] + f0)
    h[1] = -(mass * gravity[1] + f1)
    h[2] = -(mass * gravity[2] + f2)
    h[3] = -((w2 * iw1 - w1 * iw2) + (P12 - P21))
    h[4] = -((w0 * iw2 - w2 * iw0) + (P20 - P02))
    h[5] = -((w1 * iw0 - w0 * iw1) + (P01 - P10))
    if offset:
        # + M ω × (ω × ρ) on the force rows, − ρ × M g⃗ on the moment rows
        c0 = w1 * r2 - w2 * r1
        c1 = w2 * r0 - w0 * r2
        c2 = w0 * r1 - w1 * r0
        h[0] += mass * (w1 * c2 - w2 * c1)
        h[1] += mass * (w2 * c0 - w0 * c2)
        h[2] += mass * (w0 * c1 - w1 * c0)
        g0, g1, g2 = mass * gravity[0], mass * gravity[1], mass * gravity[2]
        h[3] -= r1 * g2 - r2 * g1
        h[4] -= r2 * g0 - r0 * g2
        h[5] -= r0 * g1 - r1 * g0


# ---------------------------------------------------------------------------------- the law
@numba.njit(cache=True)
def decentralized_pd_kernel(t, state, ref, params, out):
    """``CompiledController`` kernel of :class:`DecentralizedPD` (see the module docstring).

    Writes ``out.command`` and ``out.tension_command`` (m,) [N], ``out.status`` and
    ``out.feasible``; returns 0, :data:`ERROR_INFEASIBLE` (fallback "raise" and the wrench out
    of reach) or :data:`ERROR_SOLVER` (DAQP failed on a reachable wrench)."""
    (
        kp,
        kd,
        anchors,
        attachments,
        gravity,
        inertia,
        mass,
        rho,
        half_period,
        feedforward,
        cable_inertia,
        cable_weight,
        method,
        fallback,
        t_min,
        t_max,
        t_ref,
        weights,
        cost,
        command_max,
        pose,
        R,
        arm,
        attach,
        length,
        unit,
        jac,
        Mm,
        hx,
        force,
        W,
        F,
        info,
        com,
        swivel_radii,
        swivel_frames,
        exit_point,
    ) = params
    hp = half_period
    # the reference carried half a period ahead at constant acceleration, the measured pose
    # carried forward by the measured twist, the PD wrench there
    a_d = ref.acceleration
    al_d = ref.angular_acceleration
    pd_wrench_ahead(
        kp, kd, ref.position, ref.orientation, ref.velocity, ref.angular_velocity, a_d, al_d,
        hp, state.position, state.orientation, state.linear_velocity, state.angular_velocity,
        hp, pose, F,
    )  # fmt: skip
    _, _, _, _, p, q, v, w, _ = pose_views(pose)
    kntu_geometry(anchors, attachments, p, q, R, arm, attach, length, unit, jac)
    swivel_geometry(
        anchors, swivel_radii, swivel_frames, attach, arm, length, unit, jac, exit_point
    )
    if feedforward == FEEDFORWARD_FULL:
        kntu_dynamics(
            mass, inertia, com, rho, gravity, anchors, R, arm, attach, length, unit, v, w,
            cable_inertia, cable_weight, True, Mm, hx, force,
        )  # fmt: skip
        add_feedforward(F, Mm, hx, a_d, al_d, True)
    elif feedforward == FEEDFORWARD_GRAVITY:
        # the static bias: weight of the platform (and of the rods when modelled)
        z3 = np.zeros(3)
        kntu_dynamics(
            mass, inertia, com, rho, gravity, anchors, R, arm, attach, length, unit, z3, z3,
            cable_inertia, cable_weight, False, Mm, hx, force,
        )  # fmt: skip
        add_feedforward(F, Mm, hx, a_d, al_d, False)
    m = anchors.shape[0]
    for i in range(m):
        for j in range(6):
            W[j, i] = -jac[i, j]
    t_out = out.tension_command
    cmd = out.command
    if method == METHOD_PINV:
        minimum_norm(W, F, t_out)
        clamped = clamp_command(t_out, command_max, cmd)
        out.status[0] = _ST_PINV_CLAMPED if clamped else _ST_PINV
        out.feasible[0] = 0 if clamped else 1
        return 0
    result = solve_distribution(
        method, fallback, W, F, t_min, t_max, t_ref, weights, cost, t_out, info
    )
    if result == RESULT_RAISE:
        return ERROR_INFEASIBLE
    if result == RESULT_FAILED or (
        result != RESULT_OPTIMAL and result != RESULT_EDGE and result != RESULT_FALLBACK
    ):
        return ERROR_SOLVER
    # DAQP may leave an inactive bound crossed by up to its primal tolerance: the actuators'
    # range is the hard limit
    clamp_command(t_out, command_max, cmd)
    if result == RESULT_FALLBACK:
        out.feasible[0] = 0
        if fallback == FALLBACK_LEAST_VIOLATION:
            out.status[0] = _ST_LEAST_VIOLATION
        elif fallback == FALLBACK_CLIP:
            out.status[0] = _ST_CLIP
        else:
            out.status[0] = _ST_NONE
    else:
        out.feasible[0] = 1
        out.status[0] = _ST_OPTIMAL
    return 0


def compile_decentralized_pd(controller: DecentralizedPD) -> CompiledController | None:
    """The kernel of ``controller`` (a :class:`DecentralizedPD`) with its parameters and work
    buffers, or ``None`` when its tension distribution uses a solver other than DAQP or it
    drives a spatial point (three rows of the wrench).

    The configuration is read now (gains, model, feed-forward, bounds, period): compile again
    after changing the controller.
    """
    opts = controller.tension
    method = kernel_method_code(opts)  # the registered method's compiled form
    if method is None or opts.fallback not in _FALLBACK:
        return None
    if len(controller.rows) != 6:
        return None  # the kernel controls all six rows; a spatial point runs in Python
    solver = controller.kernel_params()["solver"]
    if method != METHOD_PINV and solver is None:
        return None
    prm = controller.params
    m = int(prm.anchors.shape[0])
    if method == METHOD_PINV:
        t_min = np.zeros(m)
        t_max = np.full(m, float(opts.t_max))
        t_ref = np.zeros(m)
        weights = np.ones(m)
        cost = np.ones(m)
    else:
        assert solver is not None  # qp and lp on DAQP always build it
        t_min = solver.t_min
        t_max = solver.t_max
        t_ref = solver.t_ref if method == METHOD_QP else np.zeros(m)
        weights = solver.weights
        cost = solver.cost
    half_period = 0.0 if controller.period is None else 0.5 * float(controller.period)
    radii, frames = per_cable(m, prm.swivel_rows, prm.swivel_frames, prm.swivel_radii)
    params = (
        np.ascontiguousarray(controller.kp, dtype=np.float64).copy(),
        np.ascontiguousarray(controller.kd, dtype=np.float64).copy(),
        np.ascontiguousarray(prm.anchors, dtype=np.float64).copy(),
        np.ascontiguousarray(prm.attachments, dtype=np.float64).copy(),
        np.ascontiguousarray(prm.gravity, dtype=np.float64).copy(),
        np.ascontiguousarray(prm.inertia, dtype=np.float64).copy(),
        float(prm.mass),
        float(prm.rho),
        half_period,
        int(_FEEDFORWARD[controller.feedforward]),
        bool(controller.cable_inertia),
        bool(controller.cable_weight),
        int(method),
        int(_FALLBACK[opts.fallback]),
        t_min,
        t_max,
        t_ref,
        weights,
        cost,
        float(controller.command_max),
        np.zeros(POSE_SIZE),  # pose: reference and predicted pose, error (pose_views)
        np.zeros((3, 3)),  # R
        np.zeros((m, 3)),  # arm E_i
        np.zeros((m, 3)),  # attachment B_i
        np.zeros(m),  # length L_i
        np.zeros((m, 3)),  # unit ŝ_i
        np.zeros((m, 6)),  # cable Jacobian J
        np.zeros((6, 6)),  # mass matrix
        np.zeros(6),  # bias h
        np.zeros((m, 3)),  # rod forces
        np.zeros((6, m)),  # structure matrix W = −Jᵀ
        np.zeros(6),  # requested wrench 𝓕
        np.zeros(2),  # distribution info: [residual, iterations]
        np.ascontiguousarray(prm.com, dtype=np.float64).copy(),  # centre of mass c from P
        radii,  # swivel pulleys: r_p (0 for a cable without one)
        frames,  # and their frames R_P
        np.zeros(3),  # exit point C_i
    )
    assert np.shape(params[WRENCH_PARAM]) == (6,)
    assert np.shape(params[STRUCTURE_PARAM]) == (6, m)
    errors = {
        ERROR_INFEASIBLE: (
            "InfeasibleTensions: no tensions in [t_min, t_max] produce the wrench the "
            "decentralized PD requests (tension fallback 'raise')"
        ),
        ERROR_SOLVER: (
            "TensionSolverError: the tension distribution found no valid tensions: the wrench "
            "the decentralized PD requests is not finite, or a reachable one found no verified "
            "answer"
        ),
    }
    from cablesim.compiled.tension_plugins import with_tension_method  # (imports dispatch)

    # a plug-in method's own kernel in place of the compiled distribution, where it has one
    return with_tension_method(CompiledController(decentralized_pd_kernel, params, errors), opts)
