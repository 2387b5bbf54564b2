"""Any spatial rigid platform on m force-controlled cables, seen by the decentralised PD's model.

The platform (mass m, inertia I_G about its centre of mass G, both constant) has its pose given
at the reference point P (site ``platform_center``) by (p, R), and its world twist ν = (v_P, ω).
Cable i runs from the anchor A_i (world) to B_i = p + E_i, E_i = R b_i, with b_i the attachment
in the platform's axes measured from P; over a swivel pulley from the pulley's exit point C_i
(ŝ_i = (B_i − C_i)/l_f, the closed form of :mod:`cablesim.robots.swivel`; no cable rods there). With
ρ = R c the centre of mass seen from P and

    I_P = R I_G Rᵀ + m (|ρ|² 1 − ρ ρᵀ)                                   inertia about P [kg·m²]

Newton–Euler about P gives M(x) ν̇ + h(x, ν) = W τ, W = −Jᵀ, J_i = [ŝ_iᵀ, (E_i × ŝ_i)ᵀ], with

    M(x) = [[m 1, −m [ρ]×], [m [ρ]×, I_P]] + Σ m_i J_Biᵀ J_Bi
    h(x, ν) = [m ω × (ω × ρ) − m g⃗,  ω × I_P ω − ρ × m g⃗] + (the cable rods' terms)

The cable rods (density ρ_c [kg/m], when the robot simulates them) are paper 002's model
(:mod:`cablesim.analytic.kntu`, for any m): a point mass m_i = ρ_c L_i / 3 at B_i plus the
velocity terms of its varying mass and, when on, the rods' weight. With G on P (ρ = 0) and an
isotropic I_G this is paper 002's eq. (1).

The model is one set of plain functions over arrays (:func:`platform_geometry`,
:func:`swivel_geometry`, :func:`platform_dynamics`), written as scalar loops into the caller's
buffers: :func:`cable_geometry`, :func:`mass_matrix`, :func:`bias` and :func:`dynamics_terms`
call them for the Python loop, and numba compiles the same functions into the compiled loop's
kernels (:mod:`cablesim.compiled.decentralized_pd`). Its independent references are paper 002's
own model (:mod:`cablesim.analytic.kntu`), MuJoCo's rigid-body terms and finite differences of
the cable lengths (``tests/test_spatial_platform.py``).

:func:`params_from_robot` reads everything from the compiled model by name: anchors (sites
``anchor_i`` on the world body), attachments (sites ``attachment_i`` on body ``platform``), the
mass, centre of mass and full inertia of body ``platform`` and every massive body welded to it
(the rod carriers ``cable_mass_i`` excepted: the rod terms model them), ``model.opt.gravity``, the
rods' density.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import mujoco
import numpy as np

from cablesim.analytic.kntu import KntuParams
from cablesim.cable_inertia import CableInertia
from cablesim.exceptions import ModelError
from cablesim.robots.swivel import per_cable, swivel_exit, swivel_pulleys

if TYPE_CHECKING:
    from cablesim.robot import Robot

__all__ = [
    "MIN_CABLES",
    "PlatformGeometry",
    "SpatialPlatformParams",
    "bias",
    "cable_density",
    "cable_direction",
    "cable_geometry",
    "dynamics_terms",
    "mass_matrix",
    "params_from_robot",
    "platform_dynamics",
    "platform_geometry",
    "rotation_matrix",
    "swivel_geometry",
]

#: a platform wrench (6,) needs a structure matrix of rank 6: at least six cables
MIN_CABLES = 6

#: bodies that carry the cable rods' point masses (:mod:`cablesim.cable_inertia`): the rod
#: terms of the model describe them, not the platform's mass properties
ROD_CARRIER_PREFIX = "cable_mass_"


@dataclass(frozen=True, eq=False)
class SpatialPlatformParams:
    """The decentralised PD's model of a spatial platform on m cables (module docstring)."""

    anchors: np.ndarray
    """A_i in the world [m], shape (m, 3)"""
    attachments: np.ndarray
    """b_i in the platform's axes, from the reference point P [m], shape (m, 3)"""
    mass: float
    """platform mass m [kg] (the body and every massive body welded to it)"""
    com: np.ndarray
    """centre of mass c in the platform's axes, from P [m], shape (3,)"""
    inertia: np.ndarray
    """I_G about the centre of mass, platform axes [kg·m²], shape (3, 3)"""
    rho: float
    """cable density ρ_c [kg/m] (the rod model; 0 for massless cables)"""
    gravity: np.ndarray
    """g⃗ [m/s²], shape (3,)"""
    swivel_rows: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))
    """0-based cables that leave over a swivel pulley at their anchor, shape (k,): they pull
    from the pulley's exit point C_i (:func:`cablesim.robots.swivel.swivel_exits`)"""
    swivel_frames: np.ndarray = field(default_factory=lambda: np.zeros((0, 3, 3)))
    """their pulley frames R_P (columns: the axes in the world, origin A_i), shape (k, 3, 3)"""
    swivel_radii: np.ndarray = field(default_factory=lambda: np.zeros(0))
    """their pulley radii r_p [m], shape (k,)"""

    def __post_init__(self) -> None:
        anchors = np.array(self.anchors, dtype=float)
        attachments = np.array(self.attachments, dtype=float)
        com = np.array(self.com, dtype=float)
        inertia = np.array(self.inertia, dtype=float)
        gravity = np.array(self.gravity, dtype=float)
        m = anchors.shape[0] if anchors.ndim == 2 else -1
        if (
            anchors.shape != (m, 3)
            or attachments.shape != (m, 3)
            or com.shape != (3,)
            or inertia.shape != (3, 3)
            or gravity.shape != (3,)
        ):
            raise ValueError(
                "anchors and attachments must be (m, 3), com and gravity (3,), inertia (3, 3)"
            )
        for name, value in (
            ("anchors", anchors),
            ("attachments", attachments),
            ("com", com),
            ("inertia", inertia),
            ("gravity", gravity),
        ):
            value.setflags(write=False)
            object.__setattr__(self, name, value)
        object.__setattr__(self, "mass", float(self.mass))
        object.__setattr__(self, "rho", float(self.rho))

    @property
    def n_cables(self) -> int:
        return int(self.anchors.shape[0])

    def per_cable_swivels(self) -> tuple[np.ndarray, np.ndarray]:
        """The swivels one row per cable, as :func:`swivel_geometry` takes them: (r_p [m],
        shape (m,), 0 for a straight cable; R_P, shape (m, 3, 3))."""
        return per_cable(self.n_cables, self.swivel_rows, self.swivel_frames, self.swivel_radii)

    @property
    def M(self) -> float:
        """Platform mass [kg] (paper 002's name for :attr:`mass`)."""
        return self.mass

    @classmethod
    def from_kntu(cls, params: KntuParams) -> SpatialPlatformParams:
        """Paper 002's platform model (:class:`KntuParams`: G on P, one moment of inertia)."""
        return cls(
            anchors=params.anchors,
            attachments=params.attachments,
            mass=params.M,
            com=np.zeros(3),
            inertia=params.inertia,
            rho=params.rho,
            gravity=params.gravity,
        )


# ------------------------------------------------------------------- the model (one home)
# Plain functions over arrays, written as scalar loops into the caller's buffers: the Python
# faces below call them as they are, the compiled loop compiles them where its kernels call them
# (cablesim.compiled.decentralized_pd, cablesim.compiled.plants; numba's register_jitable), so
# the decentralised PD's model is this one code in both loops. Quaternions are [w, x, y, z],
# twists in world axes.


def rotation_matrix(qw: float, qx: float, qy: float, qz: float, R: np.ndarray) -> None:
    """R (3, 3) ← the rotation of the unit quaternion [w, x, y, z]."""
    R[0, 0] = 1 - 2 * (qy * qy + qz * qz)
    R[0, 1] = 2 * (qx * qy - qw * qz)
    R[0, 2] = 2 * (qx * qz + qw * qy)
    R[1, 0] = 2 * (qx * qy + qw * qz)
    R[1, 1] = 1 - 2 * (qx * qx + qz * qz)
    R[1, 2] = 2 * (qy * qz - qw * qx)
    R[2, 0] = 2 * (qx * qz - qw * qy)
    R[2, 1] = 2 * (qy * qz + qw * qx)
    R[2, 2] = 1 - 2 * (qx * qx + qy * qy)


def cable_direction(
    i: int,
    d0: float,
    d1: float,
    d2: float,
    norm: float,
    e0: float,
    e1: float,
    e2: float,
    unit: np.ndarray,
    jac: np.ndarray,
) -> None:
    """Row i of the unit vectors and the Jacobian for the cable vector (d0, d1, d2) of length
    ``norm`` [m] towards B_i and the arm E_i = (e0, e1, e2) [m]: ``unit[i]`` ← ŝ_i = d/|d|,
    ``jac[i]`` ← J_i = [ŝ_iᵀ, (E_i × ŝ_i)ᵀ]."""
    u0 = d0 / norm
    u1 = d1 / norm
    u2 = d2 / norm
    unit[i, 0], unit[i, 1], unit[i, 2] = u0, u1, u2
    jac[i, 0], jac[i, 1], jac[i, 2] = u0, u1, u2
    jac[i, 3] = e1 * u2 - e2 * u1
    jac[i, 4] = e2 * u0 - e0 * u2
    jac[i, 5] = e0 * u1 - e1 * u0


def platform_geometry(
    anchors: np.ndarray,
    attachments: np.ndarray,
    p: np.ndarray,
    q: np.ndarray,
    R: np.ndarray,
    arm: np.ndarray,
    attach: np.ndarray,
    length: np.ndarray,
    unit: np.ndarray,
    jac: np.ndarray,
) -> None:
    """Straight cables A_i → B_i at the pose (p [m] of P, shape (3,); q [w, x, y, z], shape
    (4,)), into the buffers: R (3, 3) rotation, arm (m, 3) E_i = R b_i [m], attach (m, 3)
    B_i = p + E_i [m], length (m,) L_i = |B_i − A_i| [m], unit (m, 3) ŝ_i (A_i → B_i), jac (m, 6)
    J = [ŝ_iᵀ, (E_i × ŝ_i)ᵀ] (L̇ = J ν). ``anchors`` A_i and ``attachments`` b_i: (m, 3) [m]."""
    rotation_matrix(q[0], q[1], q[2], q[3], R)
    r00, r01, r02 = R[0, 0], R[0, 1], R[0, 2]
    r10, r11, r12 = R[1, 0], R[1, 1], R[1, 2]
    r20, r21, r22 = R[2, 0], R[2, 1], R[2, 2]
    p0, p1, p2 = p[0], p[1], p[2]
    for i in range(anchors.shape[0]):
        b0, b1, b2 = attachments[i, 0], attachments[i, 1], attachments[i, 2]
        e0 = b0 * r00 + b1 * r01 + b2 * r02
        e1 = b0 * r10 + b1 * r11 + b2 * r12
        e2 = b0 * r20 + b1 * r21 + b2 * r22
        a0, a1, a2 = p0 + e0, p1 + e1, p2 + e2
        arm[i, 0], arm[i, 1], arm[i, 2] = e0, e1, e2
        attach[i, 0], attach[i, 1], attach[i, 2] = a0, a1, a2
        d0 = a0 - anchors[i, 0]
        d1 = a1 - anchors[i, 1]
        d2 = a2 - anchors[i, 2]
        L = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
        length[i] = L
        cable_direction(i, d0, d1, d2, L, e0, e1, e2, unit, jac)


def swivel_geometry(
    anchors: np.ndarray,
    radii: np.ndarray,
    frames: np.ndarray,
    attach: np.ndarray,
    arm: np.ndarray,
    length: np.ndarray,
    unit: np.ndarray,
    jac: np.ndarray,
    exit_point: np.ndarray,
) -> None:
    """After :func:`platform_geometry`: the rows of cables over a swivel pulley (``radii`` r_p
    (m,) [m] > 0, 0 for a straight cable; ``frames`` R_P (m, 3, 3)) run from the pulley's exit
    point C_i (``exit_point`` (3,), a work buffer; :func:`cablesim.robots.swivel.swivel_exit`):
    length r_p β + l_f, ŝ_i = (B_i − C_i)/l_f and its Jacobian row."""
    for i in range(radii.shape[0]):
        if radii[i] <= 0.0:
            continue
        length[i] = swivel_exit(anchors, frames, radii, i, attach[i], exit_point)
        d0 = attach[i, 0] - exit_point[0]
        d1 = attach[i, 1] - exit_point[1]
        d2 = attach[i, 2] - exit_point[2]
        free = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
        cable_direction(i, d0, d1, d2, free, arm[i, 0], arm[i, 1], arm[i, 2], unit, jac)


def platform_dynamics(
    mass: float,
    inertia: np.ndarray,
    com: np.ndarray,
    rho: float,
    gravity: np.ndarray,
    anchors: np.ndarray,
    R: np.ndarray,
    arm: np.ndarray,
    attach: np.ndarray,
    length: np.ndarray,
    unit: np.ndarray,
    v: np.ndarray,
    w: np.ndarray,
    cable_inertia: bool,
    cable_weight: bool,
    with_mass: bool,
    Mm: np.ndarray,
    h: np.ndarray,
    force: np.ndarray,
) -> None:
    """Mass matrix M(x) (6, 6) [kg, kg·m, kg·m²] (into ``Mm`` when ``with_mass``; without,
    ``Mm`` is a work buffer that receives the platform's I_P in its rotation block) and bias
    h(x, ν) (6,) [N, N·m] (into ``h``) of the platform (module docstring) at a geometry from
    :func:`platform_geometry` (and :func:`swivel_geometry`), for the world twist v [m/s],
    ω [rad/s] (3,) each.

    ``mass`` m [kg], ``inertia`` I_G (3, 3) [kg·m²] in the platform frame, ``com`` c (3,) [m]
    the centre of mass from the reference point P in the platform frame (the twist is P's),
    ``rho`` ρ_c [kg/m], ``gravity`` g⃗ (3,) [m/s²], ``anchors`` (m, 3) [m]; ``cable_inertia``:
    the rods' point masses and velocity terms, ``cable_weight``: their weight. ``force`` (m, 3)
    receives the rods' forces [N] on B_i beyond −τ ŝ − m_i (v̇ + ω̇ × E)."""
    m = arm.shape[0]
    # I_P = R I_G Rᵀ (row-wise R I_G first) + m (|ρ|² 1 − ρ ρᵀ), ρ = R c, into Mm's rotation
    # block (the bias reads it there too: Mm is written whether or not ``with_mass``)
    for i in range(3):
        ri0, ri1, ri2 = R[i, 0], R[i, 1], R[i, 2]
        a0 = ri0 * inertia[0, 0] + ri1 * inertia[1, 0] + ri2 * inertia[2, 0]
        a1 = ri0 * inertia[0, 1] + ri1 * inertia[1, 1] + ri2 * inertia[2, 1]
        a2 = ri0 * inertia[0, 2] + ri1 * inertia[1, 2] + ri2 * inertia[2, 2]
        for j in range(3):
            Mm[3 + i, 3 + j] = a0 * R[j, 0] + a1 * R[j, 1] + a2 * R[j, 2]
    c0, c1, c2 = com[0], com[1], com[2]
    r0 = R[0, 0] * c0 + R[0, 1] * c1 + R[0, 2] * c2
    r1 = R[1, 0] * c0 + R[1, 1] * c1 + R[1, 2] * c2
    r2 = R[2, 0] * c0 + R[2, 1] * c1 + R[2, 2] * c2
    offset = c0 != 0.0 or c1 != 0.0 or c2 != 0.0
    if offset:
        rr = r0 * r0 + r1 * r1 + r2 * r2
        rv = (r0, r1, r2)
        for i in range(3):
            for j in range(3):
                Mm[3 + i, 3 + j] += mass * ((rr if i == j else 0.0) - rv[i] * rv[j])
    w0, w1, w2 = w[0], w[1], w[2]
    iw0 = Mm[3, 3] * w0 + Mm[3, 4] * w1 + Mm[3, 5] * w2
    iw1 = Mm[4, 3] * w0 + Mm[4, 4] * w1 + Mm[4, 5] * w2
    iw2 = Mm[5, 3] * w0 + Mm[5, 4] * w1 + Mm[5, 5] * w2
    v0, v1, v2 = v[0], v[1], v[2]
    g0, g1, g2 = gravity[0], gravity[1], gravity[2]
    ww = w0 * w0 + w1 * w1 + w2 * w2
    k = rho / 3.0
    rods = with_mass and cable_inertia
    # the rods, one pass: their point masses m_i = ρ_c L_i / 3 at B_i (Σ m_i, Σ m_i E_i,
    # Σ m_i E_i E_iᵀ, Σ m_i |E_i|²) and their forces f_i on B_i (Σ f_i, Σ E_i ⊗ f_i)
    msum = 0.0
    s0 = mass * r0
    s1 = mass * r1
    s2 = mass * r2
    trace = 0.0
    p00 = p01 = p02 = p11 = p12 = p22 = 0.0  # Σ m_i E_i E_iᵀ (symmetric)
    f0 = f1 = f2 = 0.0
    n0 = n1 = n2 = 0.0  # Σ E_i × f_i
    for c in range(m):
        e0, e1, e2 = arm[c, 0], arm[c, 1], arm[c, 2]
        L = length[c]
        if rods:
            mc = k * L
            msum += mc
            me0 = mc * e0
            me1 = mc * e1
            me2 = mc * e2
            s0 += me0
            s1 += me1
            s2 += me2
            trace += me0 * e0 + me1 * e1 + me2 * e2
            p00 += me0 * e0
            p01 += me0 * e1
            p02 += me0 * e2
            p11 += me1 * e1
            p12 += me1 * e2
            p22 += me2 * e2
        fc0 = fc1 = fc2 = 0.0
        u0 = u1 = u2 = 0.0
        if cable_inertia or cable_weight:
            u0, u1, u2 = unit[c, 0], unit[c, 1], unit[c, 2]
        if cable_inertia:
            vb0 = v0 + (w1 * e2 - w2 * e1)
            vb1 = v1 + (w2 * e0 - w0 * e2)
            vb2 = v2 + (w0 * e1 - w1 * e0)
            ldot = u0 * vb0 + u1 * vb1 + u2 * vb2
            vb_sq = vb0 * vb0 + vb1 * vb1 + vb2 * vb2
            fc0 -= k * (ldot * vb0 - 0.5 * vb_sq * u0)
            fc1 -= k * (ldot * vb1 - 0.5 * vb_sq * u1)
            fc2 -= k * (ldot * vb2 - 0.5 * vb_sq * u2)
            # ω × (ω × E) = ω (ω · E) − |ω|² E
            we = e0 * w0 + e1 * w1 + e2 * w2
            kl = k * L
            fc0 -= kl * (we * w0 - ww * e0)
            fc1 -= kl * (we * w1 - ww * e1)
            fc2 -= kl * (we * w2 - ww * e2)
        if cable_weight:
            mid = (
                0.5 * (anchors[c, 0] + attach[c, 0]) * g0
                + 0.5 * (anchors[c, 1] + attach[c, 1]) * g1
                + 0.5 * (anchors[c, 2] + attach[c, 2]) * g2
            )
            hl = 0.5 * L
            fc0 += rho * (mid * u0 + hl * g0)
            fc1 += rho * (mid * u1 + hl * g1)
            fc2 += rho * (mid * u2 + hl * g2)
        f0 += fc0
        f1 += fc1
        f2 += fc2
        force[c, 0], force[c, 1], force[c, 2] = fc0, fc1, fc2
        n0 += e1 * fc2 - e2 * fc1
        n1 += e2 * fc0 - e0 * fc2
        n2 += e0 * fc1 - e1 * fc0
    # −h = (m g⃗ + Σ f, −ω × I_P ω + Σ E × f)
    h[0] = -(mass * g0 + f0)
    h[1] = -(mass * g1 + f1)
    h[2] = -(mass * g2 + f2)
    h[3] = -((w2 * iw1 - w1 * iw2) + n0)
    h[4] = -((w0 * iw2 - w2 * iw0) + n1)
    h[5] = -((w1 * iw0 - w0 * iw1) + n2)
    if offset:
        # + m ω × (ω × ρ) on the force rows, − ρ × m g⃗ on the moment rows
        x0 = w1 * r2 - w2 * r1
        x1 = w2 * r0 - w0 * r2
        x2 = w0 * r1 - w1 * r0
        h[0] += mass * (w1 * x2 - w2 * x1)
        h[1] += mass * (w2 * x0 - w0 * x2)
        h[2] += mass * (w0 * x1 - w1 * x0)
        mg0, mg1, mg2 = mass * g0, mass * g1, mass * g2
        h[3] -= r1 * mg2 - r2 * mg1
        h[4] -= r2 * mg0 - r0 * mg2
        h[5] -= r0 * mg1 - r1 * mg0
    if not with_mass:
        return
    # the translation block and ±[s]× off the diagonal, s = m ρ + Σ m_i E_i; the rods'
    # Σ m_i (|E_i|² 1 − E_i E_iᵀ) in the rotation block
    dm = mass + msum
    for i in range(3):
        for j in range(3):
            Mm[i, j] = dm if i == j else 0.0
    if rods:
        sym = (p00, p01, p02, p01, p11, p12, p02, p12, p22)
        for i in range(3):
            for j in range(3):
                Mm[3 + i, 3 + j] -= sym[3 * i + j]
            Mm[3 + i, 3 + i] += trace
    # S = [s]×, Mm[3:, :3] = S and Mm[:3, 3:] = −S = Sᵀ
    s = (s0, s1, s2)
    for i in range(3):
        Mm[3 + i, i] = 0.0
        Mm[i, 3 + i] = 0.0
        a, b = (i + 1) % 3, (i + 2) % 3
        Mm[3 + a, i] = s[b]
        Mm[3 + b, i] = -s[a]
        Mm[i, 3 + a] = s[b]
        Mm[i, 3 + b] = -s[a]


# ---------------------------------------------------------------------- the Python faces
@dataclass(frozen=True)
class PlatformGeometry:
    """The cables at one platform pose (world axes; arrays of m rows), from
    :func:`platform_geometry` and :func:`swivel_geometry`."""

    rotation: np.ndarray
    """platform rotation R, shape (3, 3)"""
    arm: np.ndarray
    """E_i = R b_i [m], shape (m, 3)"""
    attachment: np.ndarray
    """B_i = p + E_i [m], shape (m, 3)"""
    length: np.ndarray
    """L_i [m], shape (m,) (over a swivel pulley: r_p β + l_f)"""
    unit: np.ndarray
    """ŝ_i, the unit vector along the cable's last straight segment towards B_i, shape (m, 3)"""
    jacobian: np.ndarray
    """J = [ŝ_iᵀ, (E_i × ŝ_i)ᵀ], L̇ = J ν for the world twist ν = (v, ω), shape (m, 6); the
    structure matrix is W = −Jᵀ"""


def cable_geometry(
    params: SpatialPlatformParams, position: np.ndarray, quaternion: np.ndarray
) -> PlatformGeometry:
    """Cable geometry at the pose (p [m] of P, shape (3,); q [w, x, y, z], shape (4,)); a cable
    over a swivel pulley runs from its exit point C_i (unit (B_i − C_i)/l_f, length
    r_p β + l_f)."""
    m = params.n_cables
    R = np.empty((3, 3))
    arm = np.empty((m, 3))
    attach = np.empty((m, 3))
    length = np.empty(m)
    unit = np.empty((m, 3))
    jac = np.empty((m, 6))
    p = np.asarray(position, dtype=float)
    q = np.asarray(quaternion, dtype=float)
    platform_geometry(params.anchors, params.attachments, p, q, R, arm, attach, length, unit, jac)
    if len(params.swivel_rows):
        radii, frames = params.per_cable_swivels()
        swivel_geometry(params.anchors, radii, frames, attach, arm, length, unit, jac, np.empty(3))
    return PlatformGeometry(R, arm, attach, length, unit, jac)


def _dynamics(
    params: SpatialPlatformParams,
    geo: PlatformGeometry,
    v: np.ndarray,
    w: np.ndarray,
    cable_inertia: bool,
    cable_weight: bool,
    with_mass: bool,
) -> tuple[np.ndarray, np.ndarray]:
    """(M(x) (6, 6), zero without ``with_mass``; h(x, ν) (6,)) at ``geo``."""
    Mm = np.zeros((6, 6))
    h = np.empty(6)
    platform_dynamics(
        params.mass, params.inertia, params.com, params.rho, params.gravity, params.anchors,
        geo.rotation, geo.arm, geo.attachment, geo.length, geo.unit,
        np.asarray(v, dtype=float), np.asarray(w, dtype=float),
        cable_inertia, cable_weight, with_mass, Mm, h, np.empty((params.n_cables, 3)),
    )  # fmt: skip
    return Mm, h


def mass_matrix(
    params: SpatialPlatformParams,
    position: np.ndarray,
    quaternion: np.ndarray,
    cable_inertia: bool = True,
) -> np.ndarray:
    """M(x) for the twist (v_P, ω), shape (6, 6) [kg, kg·m, kg·m²]."""
    geo = cable_geometry(params, position, quaternion)
    return _dynamics(params, geo, np.zeros(3), np.zeros(3), cable_inertia, False, True)[0]


def bias(
    params: SpatialPlatformParams,
    position: np.ndarray,
    quaternion: np.ndarray,
    linear_velocity: np.ndarray,
    angular_velocity: np.ndarray,
    cable_inertia: bool = True,
    cable_weight: bool = False,
) -> np.ndarray:
    """h(x, ν) [N, N·m], shape (6,), for v_P [m/s], ω [rad/s] (world axes)."""
    geo = cable_geometry(params, position, quaternion)
    return _dynamics(
        params, geo, linear_velocity, angular_velocity, cable_inertia, cable_weight, False
    )[1]


def dynamics_terms(
    params: SpatialPlatformParams,
    position: np.ndarray,
    quaternion: np.ndarray,
    linear_velocity: np.ndarray,
    angular_velocity: np.ndarray,
    cable_inertia: bool = True,
    cable_weight: bool = False,
) -> tuple[PlatformGeometry, np.ndarray, np.ndarray]:
    """(cable geometry, M(x) (6, 6), h(x, ν) (6,)) at one pose, the geometry computed once."""
    geo = cable_geometry(params, position, quaternion)
    M, h = _dynamics(
        params, geo, linear_velocity, angular_velocity, cable_inertia, cable_weight, True
    )
    return geo, M, h


def cable_density(robot: Robot) -> float:
    """ρ_c [kg/m]: the density the robot's rod model runs with, else the MJCF's declaration
    (``cablesim_cable_density``; 0 when the file declares none: massless cables)."""
    for hook in robot.hooks:
        if isinstance(hook, CableInertia):
            return hook.density
    try:
        return float(robot.model.numeric("cablesim_cable_density").data[0])
    except KeyError:
        return 0.0


def params_from_robot(robot: Robot) -> SpatialPlatformParams:
    """The model's parameters for ``robot`` (overrides included), read by name.

    Raises:
        ModelError: not a spatial platform on at least :data:`MIN_CABLES` cables, anchors off
            the world body, attachments off the platform, or a massive body on the platform that
            can move against it (a joint in the platform's subtree: not a rigid platform).
    """
    model = robot.model
    name = robot.name
    n = robot.n_cables
    # a free platform on six cables or more, or a spatial point (its slides hold the rotation)
    least = {"spatial": MIN_CABLES, "spatial_translational": 4}.get(robot.task)
    if least is None or n < least:
        raise ModelError(
            f"{name}: the spatial platform model needs a spatial platform on at least "
            f"{MIN_CABLES} cables (a spatial point on 4), got {n} cables and task {robot.task!r}"
        )
    platform = model.body("platform")
    pid = int(platform.id)
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    R = data.xmat[pid].reshape(3, 3)
    center = data.site("platform_center").xpos
    anchors = np.empty((n, 3))
    attachments = np.empty((n, 3))
    for i in range(1, n + 1):
        if int(model.site(f"anchor_{i}").bodyid[0]) != 0:
            raise ModelError(f"{name}: site anchor_{i} must sit on the world body")
        if int(model.site(f"attachment_{i}").bodyid[0]) != pid:
            raise ModelError(f"{name}: site attachment_{i} must sit on body 'platform'")
        anchors[i - 1] = data.site(f"anchor_{i}").xpos
        attachments[i - 1] = (data.site(f"attachment_{i}").xpos - center) @ R

    # (mass, centre of mass from P, inertia about it), platform axes
    bodies: list[tuple[float, np.ndarray, np.ndarray]] = []
    for b in range(model.nbody):
        chain, welded = b, True
        while chain not in (pid, 0):
            if int(model.body_jntnum[chain]) != 0:
                welded = False
            chain = int(model.body_parentid[chain])
        body_name = model.body(b).name
        if chain != pid or body_name.startswith(ROD_CARRIER_PREFIX):
            continue
        mb = float(model.body_mass[b])
        if mb == 0.0:
            continue
        if not welded:
            raise ModelError(
                f"{name}: body {body_name!r} ({mb} kg) moves against the platform on a joint: "
                f"the model is one rigid platform (weld it, or make it massless)"
            )
        principal = np.asarray(model.body_inertia[b], dtype=float)
        if np.all(principal == principal[0]):
            Ib = principal[0] * np.eye(3)  # isotropic: the principal axes do not matter
        else:
            rq = np.zeros(9)
            mujoco.mju_quat2Mat(rq, model.body_iquat[b])
            Ri = R.T @ data.xmat[b].reshape(3, 3) @ rq.reshape(3, 3)  # principal axes
            Ib = Ri @ np.diag(principal) @ Ri.T
        bodies.append((mb, (data.xipos[b] - center) @ R, Ib))
    if not bodies:
        raise ModelError(f"{name}: the platform has no mass")
    if len(bodies) == 1:
        mass, com, inertia_g = bodies[0]
    else:
        mass = sum(mb for mb, _, _ in bodies)
        com = np.sum([mb * cb for mb, cb, _ in bodies], axis=0) / mass
        inertia_g = np.zeros((3, 3))
        for mb, cb, Ib in bodies:
            d = cb - com
            inertia_g += Ib + mb * (np.dot(d, d) * np.eye(3) - np.outer(d, d))
    rows, frames, radii = swivel_pulleys(model, robot.n_cables)
    return SpatialPlatformParams(
        anchors=anchors,
        attachments=attachments,
        mass=mass,
        com=com,
        inertia=inertia_g,
        rho=cable_density(robot),
        gravity=np.array(model.opt.gravity, dtype=float),
        swivel_rows=rows,
        swivel_frames=frames,
        swivel_radii=radii,
    )
