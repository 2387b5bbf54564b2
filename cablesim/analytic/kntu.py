"""Spatial 6-DOF cable robot with eight force-controlled cables and cable inertia (KNTU CDRPM).

Geometry (paper 002, Table I): the world frame A has its origin O at the centroid of a fixed frame
of half-dimensions f_a × f_b × f_h = 1 × 1.5 × 2 m; the platform is a cube of half-size C = 0.1 m
with its frame B at the centroid G. Cable i runs from the frame vertex A_i = (s_x f_a, s_y f_b,
s_z f_h) to the platform vertex B_i = g + R b_i, b_i = (s_x C, s_y C, s_z C), with the sign pattern
of :data:`VERTEX_SIGNS` (cables 1–4 on top, 5–8 below, each face counter-clockwise from (+x, +y)).

Kinematics:

    E_i = R b_i                                                     attachment in world axes [m]
    L_i = |g + E_i − A_i|                                           cable length (eq. 3) [m]
    ŝ_i = (g + E_i − A_i) / L_i                                     unit vector A_i → B_i
    J_i = [ŝ_iᵀ, (E_i × ŝ_i)ᵀ]                                      L̇ = J ν, J: (8, 6) (eq. 10)

with the twist ν = (v, ω): v the velocity of G and ω the angular velocity, both in world axes. The
platform-frame vector b_i is rotated first (E_i = R b_i), then crossed with ŝ_i.

Dynamics. The platform (mass M, inertia I_G about G, both constant) is pulled by the tensions τ_i
[N] along −ŝ_i; its wrench is W τ with the structure matrix W = −Jᵀ. Each cable is a uniform rod of
density ρ [kg/m] from A_i to B_i whose point at arc length s moves with (s/L_i) v_Bi,
v_Bi = v + ω × E_i (the paper's eq. 22 is this field at s = L/2). Its kinetic energy is

    T_i = ∫₀^L ½ ρ (s/L)² |v_Bi|² ds = ρ L_i |v_Bi|² / 6,

that of a point mass m_i = ρ L_i / 3 at B_i whose mass depends on the pose. Lagrange's equations of
T_i in the coordinates of B_i, with ∇_B L_i = ŝ_i and L̇_i = ŝ_i · v_Bi, give the force of the rod on
the platform at B_i (beyond the tension):

    F_i = −m_i a_Bi + F_v,i,    F_v,i = −(ρ/3) (L̇_i v_Bi − ½ |v_Bi|² ŝ_i)

where a_Bi = v̇ + ω̇ × E_i + ω × (ω × E_i) and F_v,i collects the velocity-dependent terms of the
varying mass (ṁ v_B and −½|v_B|² ∇m). The Lagrangian takes the reeled-in cable as leaving the rod at
A_i at rest (the field vanishes at s = 0), so no momentum is carried through A_i. With the cable
weight (the paper neglects it), V_i = −ρ L_i g⃗ · (A_i + B_i)/2 — with g⃗ = (0, 0, −g) this is
ρ g L_i (z_A + z_B)/2, datum z = 0 at O — adds

    F_w,i = −∇_B V_i = ρ [ (g⃗ · (A_i + B_i)/2) ŝ_i + (L_i / 2) g⃗ ].

The ŝ_i part depends on the datum (where the reeled-in cable is taken to be stored); with the
datum at O it is at most ρ g f_h = 0.14 N along the cable for Table I. Mapping F_i to the twist
coordinates with J_Bi = [I₃, −[E_i]×] (so the wrench of a force f at B_i is (f, E_i × f)) gives

    M(x) ν̇ + h(x, ν) = W τ                                                        (1)

    M(x) = [[M I₃, 0], [0, I_w]] + Σ m_i J_Biᵀ J_Bi,      I_w = R I_G Rᵀ
    h(x, ν) = [−M g⃗, ω × I_w ω] + Σ J_Biᵀ (m_i ω × (ω × E_i) − F_v,i − F_w,i)

:func:`mass_matrix` and :func:`bias` return M and h, so an inverse-dynamics feed-forward is
W τ = M ν̇_d + h. With the cable inertia off, M is block-diagonal and h holds only the platform's
gravity and gyroscopic terms (the paper's eqs. 30–31 with F_Bi = −τ_i ŝ_i).

Tension at the platform end: the force the cable exerts on the platform at B_i is
F_B,i = −τ_i ŝ_i − m_i a_Bi + F_v,i + F_w,i, which is not along ŝ_i in general (the rod model
carries transverse force); its axial part −ŝ_i · F_B,i is the tension at the platform end, equal to
the actuator tension τ_i only for massless cables (:func:`platform_end_forces`).

Energy: without gravity and tensions, T = ½ νᵀ M(x) ν (platform plus Σ T_i) is conserved.

State: y = [g (3), q (4, [w, x, y, z], renormalised after every step), v (3, world), ω (3, world)],
shape (13,); the quaternion obeys q̇ = ½ (0, ω) ⊗ q for the world-frame ω. Input: tensions τ [N],
shape (8,).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from cablesim.analytic.base import ATOL, RTOL, AnalyticModel
from cablesim.state import RobotState

__all__ = [
    "VERTEX_SIGNS",
    "CableGeometry",
    "KntuModel",
    "KntuParams",
    "bias",
    "cable_geometry",
    "cable_jacobian",
    "cable_lengths",
    "dynamics_terms",
    "kinetic_energy",
    "mass_matrix",
    "platform_end_forces",
    "quat_multiply",
    "quat_to_matrix",
]

#: Sign pattern (s_x, s_y, s_z) of cable i = 1..8 (row i − 1), shape (8, 3): cables 1–4 on the top
#: face, 5–8 on the bottom face, each face counter-clockwise seen from above starting at (+x, +y);
#: cable i + 4 lies directly below cable i.
VERTEX_SIGNS = np.array(
    [
        [1, 1, 1],
        [-1, 1, 1],
        [-1, -1, 1],
        [1, -1, 1],
        [1, 1, -1],
        [-1, 1, -1],
        [-1, -1, -1],
        [1, -1, -1],
    ],
    dtype=float,
)

#: Standard gravity [m/s²] (the paper's eq. 30 uses 9.81).
GRAVITY = 9.81


def _default_gravity() -> np.ndarray:
    return np.array([0.0, 0.0, -GRAVITY])


@dataclass(frozen=True, eq=False)
class KntuParams:
    """Geometric and inertial parameters (defaults: paper 002, Table I).

    ``anchors`` and ``attachments`` default to the frame and cube vertices of :data:`VERTEX_SIGNS`
    scaled by the half-dimensions; pass them to model another layout.
    """

    f_a: float = 1.0
    """half-length of the fixed frame along x [m]"""
    f_b: float = 1.5
    """half-width of the fixed frame along y [m]"""
    f_h: float = 2.0
    """half-height of the fixed frame along z [m]"""
    C: float = 0.1
    """half-size of the cubic platform [m]"""
    M: float = 5.0
    """platform mass [kg]"""
    I: float = 0.033  # noqa: E741 - the paper's symbol
    """platform moment of inertia about each axis through G [kg·m²]"""
    rho: float = 0.007
    """cable mass per unit length ρ [kg/m]"""
    anchors: np.ndarray = None  # type: ignore[assignment]
    """frame anchors A_i in world coordinates [m], shape (8, 3)"""
    attachments: np.ndarray = None  # type: ignore[assignment]
    """platform attachments b_i in the platform frame [m], shape (8, 3)"""
    gravity: np.ndarray = field(default_factory=_default_gravity)
    """gravitational acceleration g⃗ [m/s²], shape (3,)"""

    def __post_init__(self) -> None:
        # frozen: fill the derived defaults through object.__setattr__, and store read-only copies
        anchors = (
            VERTEX_SIGNS * np.array([self.f_a, self.f_b, self.f_h])
            if self.anchors is None
            else np.array(self.anchors, dtype=float)
        )
        attachments = (
            VERTEX_SIGNS * self.C if self.attachments is None else np.array(self.attachments, float)
        )
        gravity = np.array(self.gravity, dtype=float)
        if anchors.shape != (8, 3) or attachments.shape != (8, 3) or gravity.shape != (3,):
            raise ValueError("anchors and attachments must be (8, 3) and gravity (3,)")
        for name, value in (
            ("anchors", anchors),
            ("attachments", attachments),
            ("gravity", gravity),
        ):
            value.setflags(write=False)
            object.__setattr__(self, name, value)

    @property
    def inertia(self) -> np.ndarray:
        """Platform inertia tensor about G in the platform frame [kg·m²], shape (3, 3)."""
        return self.I * np.eye(3)


def quat_to_matrix(q: np.ndarray) -> np.ndarray:
    """Rotation matrix of a unit quaternion [w, x, y, z], shape (3, 3)."""
    w, x, y, z = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def quat_multiply(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Hamilton product p ⊗ q of quaternions [w, x, y, z], shape (4,)."""
    pw, px, py, pz = p
    qw, qx, qy, qz = q
    return np.array(
        [
            pw * qw - px * qx - py * qy - pz * qz,
            pw * qx + px * qw + py * qz - pz * qy,
            pw * qy - px * qz + py * qw + pz * qx,
            pw * qz + px * qy - py * qx + pz * qw,
        ]
    )


def _skew(a: np.ndarray) -> np.ndarray:
    """[a]× of a 3-vector, shape (3, 3): [a]× b = a × b."""
    return np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])


def _moment_sum(arm: np.ndarray, force: np.ndarray) -> np.ndarray:
    """Σ_i E_i × f_i, shape (3,), from the antisymmetric part of Σ_i E_i f_iᵀ (one matmul)."""
    P = arm.T @ force
    return np.array([P[1, 2] - P[2, 1], P[2, 0] - P[0, 2], P[0, 1] - P[1, 0]])


@dataclass(frozen=True)
class CableGeometry:
    """Cable geometry at one platform pose (world axes)."""

    rotation: np.ndarray
    """platform rotation matrix R, shape (3, 3)"""
    arm: np.ndarray
    """E_i = R b_i [m], shape (8, 3)"""
    attachment: np.ndarray
    """B_i = g + E_i [m], shape (8, 3)"""
    length: np.ndarray
    """L_i [m], shape (8,)"""
    unit: np.ndarray
    """ŝ_i, unit vectors A_i → B_i, shape (8, 3)"""

    @property
    def jacobian(self) -> np.ndarray:
        """J = [ŝ_iᵀ, (E_i × ŝ_i)ᵀ], L̇ = J ν for the world twist ν = (v, ω), shape (8, 6)."""
        # E × ŝ column by column: np.cross's axis handling costs more than the products here
        u, e = self.unit, self.arm
        jac = np.empty((u.shape[0], 6))
        jac[:, :3] = u
        jac[:, 3] = e[:, 1] * u[:, 2] - e[:, 2] * u[:, 1]
        jac[:, 4] = e[:, 2] * u[:, 0] - e[:, 0] * u[:, 2]
        jac[:, 5] = e[:, 0] * u[:, 1] - e[:, 1] * u[:, 0]
        return jac


def cable_geometry(
    params: KntuParams, position: np.ndarray, quaternion: np.ndarray
) -> CableGeometry:
    """Cable geometry at the pose (g [m], shape (3,); q [w, x, y, z], shape (4,))."""
    R = quat_to_matrix(np.asarray(quaternion, dtype=float))
    arm = params.attachments @ R.T
    attachment = np.asarray(position, dtype=float) + arm
    d = attachment - params.anchors
    length = np.sqrt((d * d).sum(axis=1))
    return CableGeometry(R, arm, attachment, length, d / length[:, None])


def cable_lengths(params: KntuParams, position: np.ndarray, quaternion: np.ndarray) -> np.ndarray:
    """Cable lengths L_i = |g + R b_i − A_i| (eq. 3) [m], shape (8,)."""
    return cable_geometry(params, position, quaternion).length


def cable_jacobian(params: KntuParams, position: np.ndarray, quaternion: np.ndarray) -> np.ndarray:
    """Cable Jacobian (eq. 10) for the world twist (v, ω), shape (8, 6): L̇ = J ν."""
    return cable_geometry(params, position, quaternion).jacobian


def _world_inertia(params: KntuParams, geo: CableGeometry) -> np.ndarray:
    return geo.rotation @ params.inertia @ geo.rotation.T


def _mass_matrix(params: KntuParams, geo: CableGeometry, cable_inertia: bool) -> np.ndarray:
    Mm = np.zeros((6, 6))
    Mm[3:, 3:] = _world_inertia(params, geo)
    if not cable_inertia:
        Mm[0, 0] = Mm[1, 1] = Mm[2, 2] = params.M
        return Mm
    # the rod's kinetic energy ρL|v_B|²/6 is that of a point mass m_i = ρL_i/3 at B_i;
    # Σ J_Bᵀ m J_B with J_B = [I, −[E]×]: ±[Σ m E]× off the diagonal, Σ m (|E|² I − E Eᵀ) below
    m = (params.rho / 3.0) * geo.length
    mE = m[:, None] * geo.arm
    Mm[0, 0] = Mm[1, 1] = Mm[2, 2] = params.M + float(m.sum())
    S = _skew(mE.sum(axis=0))
    Mm[:3, 3:] = -S
    Mm[3:, :3] = S
    Mm[3:, 3:] -= mE.T @ geo.arm
    trace = float((mE * geo.arm).sum())
    Mm[3, 3] += trace
    Mm[4, 4] += trace
    Mm[5, 5] += trace
    return Mm


def _rod_forces(
    params: KntuParams,
    geo: CableGeometry,
    v: np.ndarray,
    w: np.ndarray,
    cable_inertia: bool,
    cable_weight: bool,
) -> np.ndarray:
    """F_v,i + F_w,i − m_i ω × (ω × E_i): the rod's force on B_i beyond −τ ŝ − m (v̇ + ω̇ × E),
    shape (8, 3) [N]."""
    F = np.zeros((8, 3))
    if cable_inertia:
        arm, unit = geo.arm, geo.unit
        wxE = arm @ _skew(w).T
        vB = v + wxE
        Ldot = (unit * vB).sum(axis=1)
        vB2 = (vB * vB).sum(axis=1)
        k = params.rho / 3.0
        F -= k * (Ldot[:, None] * vB - 0.5 * vB2[:, None] * unit)
        # ω × (ω × E) = ω (ω · E) − |ω|² E
        centripetal = (arm @ w)[:, None] * w - float(w @ w) * arm
        F -= (k * geo.length)[:, None] * centripetal
    if cable_weight:
        g = params.gravity
        mid = 0.5 * (params.anchors + geo.attachment) @ g
        F += params.rho * (mid[:, None] * geo.unit + 0.5 * geo.length[:, None] * g)
    return F


def _free_wrench(
    params: KntuParams,
    geo: CableGeometry,
    v: np.ndarray,
    w: np.ndarray,
    cable_inertia: bool,
    cable_weight: bool,
    force: np.ndarray | None = None,
) -> np.ndarray:
    """−h(x, ν) plus the wrench of extra per-cable forces ``force`` at B_i, shape (6,)."""
    Iw = _world_inertia(params, geo)
    Iww = Iw @ w
    f = _rod_forces(params, geo, v, w, cable_inertia, cable_weight)
    if force is not None:
        f += force
    out = np.empty(6)
    out[:3] = params.M * params.gravity + f.sum(axis=0)
    # gyroscopic term −ω × I_w ω
    out[3] = w[2] * Iww[1] - w[1] * Iww[2]
    out[4] = w[0] * Iww[2] - w[2] * Iww[0]
    out[5] = w[1] * Iww[0] - w[0] * Iww[1]
    out[3:] += _moment_sum(geo.arm, f)
    return out


def _bias(
    params: KntuParams,
    geo: CableGeometry,
    v: np.ndarray,
    w: np.ndarray,
    cable_inertia: bool,
    cable_weight: bool,
) -> np.ndarray:
    return -_free_wrench(params, geo, v, w, cable_inertia, cable_weight)


def mass_matrix(
    params: KntuParams, position: np.ndarray, quaternion: np.ndarray, cable_inertia: bool = True
) -> np.ndarray:
    """Mass matrix M(x) of eq. (1) for the world twist (v, ω), shape (6, 6) [kg, kg·m, kg·m²]."""
    return _mass_matrix(params, cable_geometry(params, position, quaternion), cable_inertia)


def bias(
    params: KntuParams,
    position: np.ndarray,
    quaternion: np.ndarray,
    linear_velocity: np.ndarray,
    angular_velocity: np.ndarray,
    cable_inertia: bool = True,
    cable_weight: bool = False,
) -> np.ndarray:
    """Bias h(x, ν) of eq. (1): gravity, gyroscopic and cable-rod terms [N, N·m], shape (6,).

    The platform moves by M ν̇ + h = W τ; an inverse-dynamics feed-forward solves W τ = M ν̇_d + h.
    Velocities in world axes: v [m/s], ω [rad/s], shape (3,) each.
    """
    geo = cable_geometry(params, position, quaternion)
    v = np.asarray(linear_velocity, dtype=float)
    w = np.asarray(angular_velocity, dtype=float)
    return _bias(params, geo, v, w, cable_inertia, cable_weight)


def dynamics_terms(
    params: KntuParams,
    position: np.ndarray,
    quaternion: np.ndarray,
    linear_velocity: np.ndarray,
    angular_velocity: np.ndarray,
    cable_inertia: bool = True,
    cable_weight: bool = False,
) -> tuple[CableGeometry, np.ndarray, np.ndarray]:
    """(cable geometry, M(x) (6, 6), h(x, ν) (6,)) at one pose, the geometry computed once.

    The same numbers as :func:`cable_geometry`, :func:`mass_matrix` and :func:`bias` (the same
    operations): an inverse-dynamics control law needs all three every period.
    """
    geo = cable_geometry(params, position, quaternion)
    v = np.asarray(linear_velocity, dtype=float)
    w = np.asarray(angular_velocity, dtype=float)
    return (
        geo,
        _mass_matrix(params, geo, cable_inertia),
        _bias(params, geo, v, w, cable_inertia, cable_weight),
    )


def kinetic_energy(
    params: KntuParams,
    position: np.ndarray,
    quaternion: np.ndarray,
    linear_velocity: np.ndarray,
    angular_velocity: np.ndarray,
    cable_inertia: bool = True,
) -> float:
    """Kinetic energy of platform and cables ½ νᵀ M(x) ν [J] (conserved without forces)."""
    nu = np.concatenate([linear_velocity, angular_velocity])
    return 0.5 * float(nu @ mass_matrix(params, position, quaternion, cable_inertia) @ nu)


def platform_end_forces(
    params: KntuParams,
    position: np.ndarray,
    quaternion: np.ndarray,
    linear_velocity: np.ndarray,
    angular_velocity: np.ndarray,
    linear_acceleration: np.ndarray,
    angular_acceleration: np.ndarray,
    tension: np.ndarray,
    cable_inertia: bool = True,
    cable_weight: bool = False,
) -> tuple[np.ndarray, np.ndarray]:
    """Force of each cable on the platform at B_i, and the tension at the platform end.

    F_B,i = −τ_i ŝ_i − m_i a_Bi + F_v,i + F_w,i [N], shape (8, 3); the platform-end tension is
    −ŝ_i · F_B,i [N], shape (8,), equal to the actuator tension τ_i for massless cables. Negative
    values mean the rod model pushes (it is rigid). Velocities and accelerations in world axes.
    """
    geo = cable_geometry(params, position, quaternion)
    v = np.asarray(linear_velocity, dtype=float)
    w = np.asarray(angular_velocity, dtype=float)
    F = _rod_forces(params, geo, v, w, cable_inertia, cable_weight)
    F -= np.asarray(tension, dtype=float)[:, None] * geo.unit
    if cable_inertia:
        # the centripetal part of −m a_B is already in _rod_forces
        acc = (
            np.asarray(linear_acceleration, dtype=float)
            + geo.arm @ _skew(np.asarray(angular_acceleration, dtype=float)).T
        )
        F -= ((params.rho / 3.0) * geo.length)[:, None] * acc
    return F, -(geo.unit * F).sum(axis=1)


class KntuModel(AnalyticModel):
    """Platform Newton–Euler equations with the cable-rod Lagrangian terms under cable tensions.

    State y = [g (3), q (4), v (3, world), ω (3, world)], shape (13,); input τ [N], shape (8,).
    """

    task = "spatial"
    input_kind = "cable_tension"
    n_cables = 8

    def __init__(
        self,
        params: KntuParams | None = None,
        cable_inertia: bool = True,
        cable_weight: bool = False,
    ) -> None:
        self.params = params if params is not None else KntuParams()
        self.cable_inertia = cable_inertia
        self.cable_weight = cable_weight
        super().__init__()
        self.y[3] = 1.0
        self.u = np.zeros(self.n_cables)
        """last applied tensions [N], shape (8,)"""

    @property
    def state_size(self) -> int:
        return 13

    def set_state(
        self,
        position: ArrayLike,
        quaternion: ArrayLike,
        linear_velocity: ArrayLike | None = None,
        angular_velocity: ArrayLike | None = None,
    ) -> None:
        """Set g [m] (3,), q [w, x, y, z] (4,, normalised here), v [m/s] and ω [rad/s] (world)."""
        q = np.asarray(quaternion, dtype=float)
        self.y[0:3] = position
        self.y[3:7] = q / np.linalg.norm(q)
        self.y[7:10] = 0.0 if linear_velocity is None else np.asarray(linear_velocity, float)
        self.y[10:13] = 0.0 if angular_velocity is None else np.asarray(angular_velocity, float)

    def acceleration(self, y: np.ndarray, u: np.ndarray) -> np.ndarray:
        """Twist rate ν̇ = (v̇, ω̇) (world) from eq. (1) at state y under tensions u, shape (6,)."""
        geo = cable_geometry(self.params, y[0:3], y[3:7])
        tension_force = -np.asarray(u, dtype=float)[:, None] * geo.unit
        rhs = _free_wrench(
            self.params,
            geo,
            y[7:10],
            y[10:13],
            self.cable_inertia,
            self.cable_weight,
            tension_force,
        )
        return np.linalg.solve(_mass_matrix(self.params, geo, self.cable_inertia), rhs)

    def derivative(self, t: float, y: np.ndarray, u: np.ndarray) -> np.ndarray:
        dy = np.empty(13)
        q, w = y[3:7], y[10:13]
        dy[0:3] = y[7:10]
        # q̇ = ½ (0, ω) ⊗ q for the world-frame angular velocity
        qw, qx, qy, qz = q
        wx, wy, wz = w
        dy[3] = -0.5 * (wx * qx + wy * qy + wz * qz)
        dy[4] = 0.5 * (qw * wx + wy * qz - wz * qy)
        dy[5] = 0.5 * (qw * wy + wz * qx - wx * qz)
        dy[6] = 0.5 * (qw * wz + wx * qy - wy * qx)
        dy[7:13] = self.acceleration(y, u)
        return dy

    def advance(
        self,
        u: Sequence[float] | np.ndarray,
        duration: float,
        rtol: float = RTOL,
        atol: float = ATOL,
    ) -> None:
        """Integrate ``duration`` [s] with the tensions ``u`` [N] held (zero-order hold)."""
        self.u = np.asarray(u, dtype=float).copy()
        super().advance(self.u, duration, rtol, atol)

    def post_step(self) -> None:
        self.y[3:7] /= np.linalg.norm(self.y[3:7])

    def platform_end_tension(self) -> np.ndarray:
        """Tension at the platform end of each cable under the last input [N], shape (8,)."""
        a = self.acceleration(self.y, self.u)
        _, t = platform_end_forces(
            self.params,
            self.y[0:3],
            self.y[3:7],
            self.y[7:10],
            self.y[10:13],
            a[:3],
            a[3:],
            self.u,
            self.cable_inertia,
            self.cable_weight,
        )
        return t

    def state(self) -> RobotState:
        y = self.y
        geo = cable_geometry(self.params, y[0:3], y[3:7])
        J = geo.jacobian
        nu = y[7:13].copy()
        return RobotState(
            t=self.t,
            task_position=y[0:3].copy(),
            task_velocity=nu,
            position=y[0:3].copy(),
            orientation=y[3:7].copy(),
            linear_velocity=y[7:10].copy(),
            angular_velocity=y[10:13].copy(),
            cable_length=geo.length,
            cable_velocity=J @ nu,
            cable_rest_length=geo.length.copy(),
            tension=self.u.copy(),
            jacobian=J,
        )
