"""Planar translational cable-direct-driven robot with a passive SCARA support.

Reference model of A. Trevisani, P. Gallina, R. L. Williams II, "Cable-direct-driven robot (CDDR)
with passive SCARA support: theory and simulation", J. Intell. Robot. Syst., 2006 (numpy only).

A point end-effector X = (x, y) [m] in frame {0} (the centroid of the L_B × L_A base rectangle)
is pulled by four massless inextensible cables from the rectangle's corners A_i and carried by a
passive 2R SCARA whose base {1} is the midpoint (0, −L_A/2) of side A1A2. Cable i winds on a
pulley of radius r, inertia J and viscous friction c driven by the torque τ_i [N·m]; its angle is
kinematic, β_i = (L0 − L_i)/r (eq. 1). Corners, counter-clockwise: A1 = (−L_B/2, −L_A/2),
A2 = (L_B/2, −L_A/2), A3 = (L_B/2, L_A/2), A4 = (−L_B/2, L_A/2).

SCARA angles follow the paper: φ = (φ1, φ2) are the *absolute* link angles from the x0 axis; the
relative elbow angle is φ2ʳ = φ2 − φ1 (the MuJoCo joint ``scara_elbow``). ``branch`` = +1 selects
φ2ʳ ∈ (0, π) ("elbow right" seen from the base towards +y), −1 selects φ2ʳ ∈ (−π, 0).

Dynamics (eq. 25) in the paper's scaling — every term multiplied by r, since S τ is in N·m::

    S(X) τ = M_eqX(X) Ẍ + N_X(X, Ẋ)
    M_eqX = r [m I + (J/r²) UᵀU + J_k⁻ᵀ M_φ J_k⁻¹]
    N_X   = r [(c/r²) UᵀU Ẋ + (J/r²) Uᵀ h + J_k⁻ᵀ (c_φ − M_φ J_k⁻¹ J̇_k φ̇)]

with U the (4, 2) matrix of unit cable vectors u_i = (X − A_i)/L_i (so S = −Uᵀ, eq. 15, and
∂β/∂X = −U/r, eq. 7), h_i = (|Ẋ|² − (u_i·Ẋ)²)/L_i the centripetal part of L̈_i, and M_φ, c_φ the
SCARA's Lagrangian mass matrix and velocity-product vector in the absolute angles. This is the
paper's expression with the SCARA reaction force −F_S of eq. (23) written as the joint-space
Lagrangian mapped through J_k (eq. 9) — the two are the same force.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from cablesim.analytic.base import ATOL, RTOL, AnalyticModel
from cablesim.state import RobotState

__all__ = [
    "TrevisaniModel",
    "TrevisaniParams",
    "cable_angles",
    "cable_jacobian",
    "cable_lengths",
    "cable_tensions",
    "dynamics_terms",
    "forward_kinematics",
    "forward_velocity",
    "kinetic_energy",
    "m_eqx",
    "n_x",
    "pulley_angles",
    "pulley_jacobian",
    "pulley_position",
    "pulley_velocity",
    "scara_angles",
    "scara_bias",
    "scara_dynamics_terms",
    "scara_forward_kinematics",
    "scara_inverse_kinematics",
    "scara_jacobian",
    "scara_joint_angles",
    "scara_mass_matrix",
    "scara_task_terms",
    "structure_matrix",
    "task_acceleration",
]

ArrayLike = Sequence[float] | np.ndarray


@dataclass(frozen=True)
class TrevisaniParams:
    """Geometry and inertia of the robot; defaults are Table I and §6 of the paper."""

    L_A: float = 0.7
    """rectangle side along y [m] (Table I)"""
    L_B: float = 1.1
    """rectangle side along x [m] (Table I)"""
    z1: float = 0.49
    """SCARA link 1 length [m] (Table I)"""
    z2: float = 0.49
    """SCARA link 2 length [m] (Table I)"""
    link_mass: float = 4.2
    """mass M of each SCARA link [kg] (Table I); uniform slender bars"""
    m: float = 20.0
    """end-effector payload mass [kg] (§6)"""
    J: float = 8e-4
    """pulley/motor inertia J_i [kg·m²] (Table I)"""
    c: float = 0.01
    """pulley viscous friction c_i [N·m·s] (Table I)"""
    r: float = 9e-3
    """pulley radius [m] (Table I)"""
    tau_max: float = 20.0
    """motor torque limit [N·m] (§6); torques are saturated to ±tau_max"""

    @cached_property
    def anchors(self) -> np.ndarray:
        """Cable exit points A_i in {0} [m], shape (4, 2), counter-clockwise from A1."""
        a, b = self.L_A / 2.0, self.L_B / 2.0
        anchors = np.array([[-b, -a], [b, -a], [b, a], [-b, a]])
        anchors.setflags(write=False)
        return anchors

    @cached_property
    def base(self) -> np.ndarray:
        """SCARA base {1} in {0} [m], shape (2,): the midpoint of side A1A2."""
        base = np.array([0.0, -self.L_A / 2.0])
        base.setflags(write=False)
        return base

    @property
    def L0(self) -> float:
        """Cable length with the end-effector at {0}, where every β_i = 0 [m] (eq. 1)."""
        return float(np.hypot(self.L_A / 2.0, self.L_B / 2.0))

    @property
    def link_inertia(self) -> tuple[float, float]:
        """Moments of inertia of links 1, 2 about their centres of mass [kg·m²]: M z²/12."""
        return (self.link_mass * self.z1**2 / 12.0, self.link_mass * self.z2**2 / 12.0)

    @cached_property
    def packed(self) -> np.ndarray:
        """The parameters as one float64 vector, shape (N_PACKED,), indexed by the G_*
        constants: (L_A, L_B, z1, z2 [m], link mass, payload m [kg], J [kg·m²], c [N·m·s],
        r [m], τ_max [N·m], L0, base x, base y [m], link inertias [kg·m²]); read-only. The form
        the model's plain functions (:func:`scara_task_terms`, :func:`scara_dynamics_terms`)
        take, in Python and compiled alike."""
        in1, in2 = self.link_inertia
        values = [self.L_A, self.L_B, self.z1, self.z2, self.link_mass, self.m, self.J, self.c]
        values += [self.r, self.tau_max, self.L0, float(self.base[0]), float(self.base[1])]
        packed = np.array([*values, in1, in2], dtype=np.float64)
        packed.setflags(write=False)
        return packed


# ---------------------------------------------------------------------------------------------
# Cable kinematics (eqs. 1–16)
# ---------------------------------------------------------------------------------------------


def cable_lengths(params: TrevisaniParams, X: ArrayLike) -> np.ndarray:
    """Cable lengths L_i = |X − A_i| [m], shape (4,) (eq. 5). ``X``: [m], shape (2,)."""
    return np.linalg.norm(np.asarray(X, dtype=float) - params.anchors, axis=1)


def cable_jacobian(params: TrevisaniParams, X: ArrayLike) -> np.ndarray:
    """Cable Jacobian, L̇ = J Ẋ, shape (4, 2): rows are the unit vectors u_i = (X − A_i)/L_i."""
    d = np.asarray(X, dtype=float) - params.anchors
    return d / np.linalg.norm(d, axis=1)[:, None]


def structure_matrix(params: TrevisaniParams, X: ArrayLike) -> np.ndarray:
    """Pseudostatics matrix S (eq. 15), shape (2, 4): the force on the end-effector is S T [N]."""
    return -cable_jacobian(params, X).T


def cable_angles(params: TrevisaniParams, X: ArrayLike) -> np.ndarray:
    """Cable angles θ_i = atan2(y − A_iy, x − A_ix) [rad], shape (4,) (eq. 16)."""
    d = np.asarray(X, dtype=float) - params.anchors
    return np.arctan2(d[:, 1], d[:, 0])


def pulley_angles(params: TrevisaniParams, X: ArrayLike) -> np.ndarray:
    """Pulley angles β = (L0 − L)/r [rad], shape (4,) (eq. 6)."""
    return (params.L0 - cable_lengths(params, X)) / params.r


def pulley_jacobian(params: TrevisaniParams, X: ArrayLike) -> np.ndarray:
    """∂β/∂X = −U/r [rad/m], shape (4, 2) (eq. 7): β̇ = (∂β/∂X) Ẋ."""
    return -cable_jacobian(params, X) / params.r


def pulley_position(geom: np.ndarray, b1: float, b2: float, X: np.ndarray) -> None:
    """End-effector position X [m] into ``X`` (2,) from pulley angles β1, β2 [rad] (eqs. 1–3):
    the intersection of the circles about A1 and A2 on the side y > −L_A/2 (NaN where they do
    not meet). ``geom``: :attr:`TrevisaniParams.packed`.

    The one implementation of the pulley feedback's position: :func:`forward_kinematics` calls it
    as it is, the compiled computed-torque law compiles it."""
    r = geom[G_R]
    L_A = geom[G_LA]
    L_B = geom[G_LB]
    L1 = geom[G_L0] - r * b1
    L2 = geom[G_L0] - r * b2
    xb = (L_B**2 + L1**2 - L2**2) / (2.0 * L_B)  # x measured from A1
    X[0] = xb - L_B / 2.0
    X[1] = np.sqrt(L1**2 - xb**2) - L_A / 2.0


def pulley_velocity(
    geom: np.ndarray, anchors: np.ndarray, X: np.ndarray, bd1: float, bd2: float, V: np.ndarray
) -> None:
    """End-effector velocity Ẋ [m/s] into ``V`` (2,) from β̇1, β̇2 [rad/s] at X [m] (2,)
    (eq. 8): the 2×2 system (−u_1/r; −u_2/r) Ẋ = (β̇1, β̇2) solved by LU with partial
    pivoting. Singular on side A1A2 (y = −L_A/2), where cables 1 and 2 are collinear.

    The one implementation of the pulley feedback's velocity: :func:`forward_velocity` calls it
    as it is, the compiled computed-torque law compiles it."""
    r = geom[G_R]
    # rows of pulley_jacobian(X)[:2] = −(X − A_i)/(|X − A_i| r)
    d0x = X[0] - anchors[0, 0]
    d0y = X[1] - anchors[0, 1]
    d1x = X[0] - anchors[1, 0]
    d1y = X[1] - anchors[1, 1]
    n0 = np.sqrt(d0x * d0x + d0y * d0y)
    n1 = np.sqrt(d1x * d1x + d1y * d1y)
    a00 = -(d0x / n0) / r
    a01 = -(d0y / n0) / r
    a10 = -(d1x / n1) / r
    a11 = -(d1y / n1) / r
    b0 = bd1
    b1 = bd2
    if abs(a10) > abs(a00):
        a00, a01, a10, a11 = a10, a11, a00, a01
        b0, b1 = b1, b0
    f = a10 * (1.0 / a00)
    u11 = a11 - f * a01
    y1 = b1 - f * b0
    V[1] = y1 / u11
    V[0] = (b0 - a01 * V[1]) / a00


def forward_kinematics(params: TrevisaniParams, beta12: ArrayLike) -> np.ndarray:
    """End-effector position X [m], shape (2,), from pulley angles β1, β2 [rad] (eqs. 1–3):
    :func:`pulley_position`."""
    b1, b2 = np.asarray(beta12, dtype=float)
    X = np.empty(2)
    pulley_position(params.packed, float(b1), float(b2), X)
    return X


def forward_velocity(params: TrevisaniParams, X: ArrayLike, beta_dot12: ArrayLike) -> np.ndarray:
    """End-effector velocity Ẋ [m/s], shape (2,), from β̇1, β̇2 [rad/s] at X (eq. 8):
    :func:`pulley_velocity`. Singular on side A1A2 (y = −L_A/2)."""
    bd1, bd2 = np.asarray(beta_dot12, dtype=float)
    V = np.empty(2)
    pulley_velocity(
        params.packed, params.anchors, np.asarray(X, dtype=float), float(bd1), float(bd2), V
    )
    return V


# ---------------------------------------------------------------------------------------------
# SCARA kinematics (eqs. 4, 9, 10) and dynamics (Lagrangian in the absolute angles)
# ---------------------------------------------------------------------------------------------


def scara_forward_kinematics(params: TrevisaniParams, phi: ArrayLike) -> np.ndarray:
    """End-effector X [m], shape (2,), from absolute link angles φ = (φ1, φ2) [rad] (eq. 4)."""
    p1, p2 = np.asarray(phi, dtype=float)
    return params.base + np.array(
        [
            params.z1 * np.cos(p1) + params.z2 * np.cos(p2),
            params.z1 * np.sin(p1) + params.z2 * np.sin(p2),
        ]
    )


def scara_inverse_kinematics(params: TrevisaniParams, X: ArrayLike, branch: int = 1) -> np.ndarray:
    """Absolute link angles φ = (φ1, φ2) [rad], shape (2,), placing the tip at X [m] (eq. 10).

    ``branch`` = +1: relative elbow angle φ2ʳ ∈ [0, π]; −1: φ2ʳ ∈ [−π, 0]. φ1 ∈ (−π, π].
    """
    if branch not in (1, -1):
        raise ValueError(f"branch must be +1 or -1, got {branch}")
    X = np.asarray(X, dtype=float)
    ok, p1, p2 = scara_angles(params.packed, float(X[0]), float(X[1]), branch)
    if not ok:
        raise ValueError(f"X = {X} is out of the SCARA's reach")
    p2r = p2 - p1
    p1 = (p1 + math.pi) % (2.0 * math.pi) - math.pi
    if p1 == -math.pi:
        p1 = math.pi
    return np.array([p1, p1 + p2r])


def scara_joint_angles(params: TrevisaniParams, X: ArrayLike, branch: int = 1) -> np.ndarray:
    """SCARA joint coordinates (shoulder φ1, relative elbow φ2ʳ = φ2 − φ1) [rad], shape (2,)."""
    phi = scara_inverse_kinematics(params, X, branch)
    return np.array([phi[0], phi[1] - phi[0]])


def scara_jacobian(params: TrevisaniParams, phi: ArrayLike) -> np.ndarray:
    """J_k = ∂X/∂φ [m/rad], shape (2, 2), in the absolute angles (eq. 9): Ẋ = J_k φ̇."""
    p1, p2 = np.asarray(phi, dtype=float)
    return np.array(
        [
            [-params.z1 * np.sin(p1), -params.z2 * np.sin(p2)],
            [params.z1 * np.cos(p1), params.z2 * np.cos(p2)],
        ]
    )


def scara_mass_matrix(params: TrevisaniParams, phi: ArrayLike) -> np.ndarray:
    """SCARA mass matrix M_φ [kg·m²], shape (2, 2), in the absolute angles φ.

    Kinetic energy ½ φ̇ᵀ M_φ φ̇ of two uniform links (centres of mass at mid-length).
    """
    p1, p2 = np.asarray(phi, dtype=float)
    m1 = m2 = params.link_mass
    i1, i2 = params.link_inertia
    a1, a2 = params.z1 / 2.0, params.z2 / 2.0
    k = m2 * params.z1 * a2 * np.cos(p1 - p2)
    return np.array([[i1 + m1 * a1**2 + m2 * params.z1**2, k], [k, i2 + m2 * a2**2]])


def scara_bias(params: TrevisaniParams, phi: ArrayLike, phi_dot: ArrayLike) -> np.ndarray:
    """SCARA velocity-product (centrifugal) torques c_φ [N·m], shape (2,), absolute angles.

    Equations of motion: M_φ φ̈ + c_φ = J_kᵀ f, with f the force applied at the tip [N].
    """
    p1, p2 = np.asarray(phi, dtype=float)
    w1, w2 = np.asarray(phi_dot, dtype=float)
    k = params.link_mass * params.z1 * (params.z2 / 2.0) * np.sin(p1 - p2)
    return np.array([k * w2**2, -k * w1**2])


# ---------------------------------------------------------------------------------------------
# Task-space dynamics (eqs. 17–25)
# ---------------------------------------------------------------------------------------------


# The parameters as one float64 vector (TrevisaniParams.packed), the form in which the model's
# plain functions below take them so that numba compiles them unchanged: indices.
G_LA, G_LB, G_Z1, G_Z2, G_LINK_MASS, G_M, G_J, G_C, G_R, G_TAU_MAX = range(10)
G_L0, G_BASE_X, G_BASE_Y, G_IN1, G_IN2 = range(10, 15)
N_PACKED = 15


def scara_angles(geom: np.ndarray, x: float, y: float, branch: int) -> tuple[bool, float, float]:
    """The SCARA's inverse kinematics (eq. 10) on ``branch`` (±1) at the tip X = (x, y) [m]:
    (in reach, φ1, φ2), the absolute link angles [rad] (φ1 not wrapped). ``geom``:
    :attr:`TrevisaniParams.packed`."""
    x1 = x - geom[G_BASE_X]
    y1 = y - geom[G_BASE_Y]
    z1 = geom[G_Z1]
    z2 = geom[G_Z2]
    c2 = (x1**2 + y1**2 - z1**2 - z2**2) / (2.0 * z1 * z2)
    if abs(c2) > 1.0:
        return False, 0.0, 0.0
    p2r = math.atan2(branch * math.sqrt(1.0 - c2**2), c2)
    p1 = math.atan2(y1, x1) - math.atan2(z2 * math.sin(p2r), z2 * math.cos(p2r) + z1)
    return True, p1, p1 + p2r


def scara_task_terms(
    geom: np.ndarray,
    x: float,
    y: float,
    vx: float,
    vy: float,
    branch: int,
    m_x: np.ndarray,
    b_x: np.ndarray,
) -> bool:
    """SCARA inertia J_k⁻ᵀ M_φ J_k⁻¹ [kg] into ``m_x`` (2, 2) and bias force [N] into ``b_x``
    (2,) in task space (the −F_S of eq. 23) at X = (x, y) [m], Ẋ = (vx, vy) [m/s]. Returns
    False (outputs untouched) when X is out of the SCARA's reach.

    The 2×2 algebra of :func:`scara_inverse_kinematics`, :func:`scara_jacobian`,
    :func:`scara_mass_matrix` and :func:`scara_bias` written out in scalars (J_k⁻¹ in closed
    form): the one implementation for the Python model, the computed-torque law and their
    compiled forms (numba compiles it as it is).
    """
    ok, p1, p2 = scara_angles(geom, x, y, branch)
    if not ok:
        return False
    z1 = geom[G_Z1]
    z2 = geom[G_Z2]
    s1, c1, s2, c2a = math.sin(p1), math.cos(p1), math.sin(p2), math.cos(p2)
    # J_k = [[−z1 s1, −z2 s2], [z1 c1, z2 c2]], det = z1 z2 sin(φ2 − φ1)
    det = z1 * z2 * (s2 * c1 - c2a * s1)
    i00, i01 = z2 * c2a / det, z2 * s2 / det
    i10, i11 = -z1 * c1 / det, -z1 * s1 / det
    w1 = i00 * vx + i01 * vy
    w2 = i10 * vx + i11 * vy
    # M_φ = [[A, k], [k, B]] (scara_mass_matrix)
    m = geom[G_LINK_MASS]
    in1 = geom[G_IN1]
    in2 = geom[G_IN2]
    a1, a2 = z1 / 2.0, z2 / 2.0
    big_a = in1 + m * a1**2 + m * z1**2
    big_b = in2 + m * a2**2
    k = m * z1 * a2 * math.cos(p1 - p2)
    # M_φ J_k⁻¹, then J_k⁻ᵀ M_φ J_k⁻¹
    n00, n01 = big_a * i00 + k * i10, big_a * i01 + k * i11
    n10, n11 = k * i00 + big_b * i10, k * i01 + big_b * i11
    m_x[0, 0] = i00 * n00 + i10 * n10
    m_x[0, 1] = i00 * n01 + i10 * n11
    m_x[1, 0] = i01 * n00 + i11 * n10
    m_x[1, 1] = i01 * n01 + i11 * n11
    # J̇_k φ̇ (eq. 13's velocity term): the tip's centripetal acceleration.
    w1s, w2s = w1 * w1, w2 * w2
    jx = -z1 * c1 * w1s - z2 * c2a * w2s
    jy = -z1 * s1 * w1s - z2 * s2 * w2s
    q0 = i00 * jx + i01 * jy
    q1 = i10 * jx + i11 * jy
    kb = m * z1 * a2 * math.sin(p1 - p2)  # scara_bias: c_φ = (kb ω2², −kb ω1²)
    r0 = kb * w2s - (big_a * q0 + k * q1)
    r1 = -kb * w1s - (k * q0 + big_b * q1)
    b_x[0] = i00 * r0 + i10 * r1
    b_x[1] = i01 * r0 + i11 * r1
    return True


def scara_dynamics_terms(
    geom: np.ndarray,
    anchors: np.ndarray,
    x: float,
    y: float,
    vx: float,
    vy: float,
    branch: int,
    mass: np.ndarray,
    bias: np.ndarray,
    U: np.ndarray,
    L: np.ndarray,
    m_s: np.ndarray,
    b_s: np.ndarray,
) -> bool:
    """Eq. (25)'s M_eqX [kg·m] into ``mass`` (2, 2) and N_X [N·m] into ``bias`` (2,), the unit
    cable vectors u_i into ``U`` (n, 2) and the lengths L_i [m] into ``L`` (n,) at X = (x, y)
    [m], Ẋ = (vx, vy) [m/s], for the anchors A_i (n, 2) [m]; ``m_s`` (2, 2), ``b_s`` (2,)
    receive the SCARA's terms (:func:`scara_task_terms`). Returns False when X is out of the
    SCARA's reach.

    The one implementation of the model terms: :func:`dynamics_terms` (the computed-torque law,
    the plant's :func:`task_acceleration`) calls it as it is, the compiled law compiles it.
    """
    if not scara_task_terms(geom, x, y, vx, vy, branch, m_s, b_s):
        return False
    n = anchors.shape[0]
    r = geom[G_R]
    jr = geom[G_J] / r**2
    cr = geom[G_C] / r**2
    uu00 = 0.0
    uu01 = 0.0
    uu11 = 0.0
    for i in range(n):
        dx = x - anchors[i, 0]
        dy = y - anchors[i, 1]
        length = math.sqrt(dx * dx + dy * dy)
        ux = dx / length
        uy = dy / length
        L[i] = length
        U[i, 0] = ux
        U[i, 1] = uy
        uu00 += ux * ux
        uu01 += ux * uy
        uu11 += uy * uy
    pm = geom[G_M]
    mass[0, 0] = (uu00 * jr + m_s[0, 0] + pm) * r
    mass[0, 1] = (uu01 * jr + m_s[0, 1]) * r
    mass[1, 0] = (uu01 * jr + m_s[1, 0]) * r
    mass[1, 1] = (uu11 * jr + m_s[1, 1] + pm) * r
    vv = vx * vx + vy * vy
    bias0 = 0.0
    bias1 = 0.0
    for i in range(n):
        ud = U[i, 0] * vx + U[i, 1] * vy
        per_cable = cr * ud + jr * ((vv - ud * ud) / L[i])  # (c/r²) L̇_i + (J/r²) h_i
        bias0 += U[i, 0] * per_cable
        bias1 += U[i, 1] * per_cable
    bias[0] = (bias0 + b_s[0]) * r
    bias[1] = (bias1 + b_s[1]) * r
    return True


def _centripetal(u: np.ndarray, L: np.ndarray, Xdot: np.ndarray) -> np.ndarray:
    """h_i = (|Ẋ|² − (u_i·Ẋ)²)/L_i [m/s²]: L̈_i = u_i·Ẍ + h_i."""
    return (Xdot @ Xdot - (u @ Xdot) ** 2) / L


def m_eqx(params: TrevisaniParams, X: ArrayLike, branch: int = 1) -> np.ndarray:
    """M_eqX(X) of eq. (25) [kg·m], shape (2, 2): r × the task-space mass matrix."""
    return dynamics_terms(params, X, np.zeros(2), branch)[0]


def n_x(params: TrevisaniParams, X: ArrayLike, Xdot: ArrayLike, branch: int = 1) -> np.ndarray:
    """N_X(X, Ẋ) of eq. (25) [N·m], shape (2,): pulley friction and velocity-product terms, × r."""
    return dynamics_terms(params, X, Xdot, branch)[1]


def dynamics_terms(
    params: TrevisaniParams, X: ArrayLike, Xdot: ArrayLike, branch: int = 1
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """M_eqX [kg·m] (2, 2), N_X [N·m] (2,), U (4, 2) and L [m] (4,) at (X, Ẋ) in one pass
    (:func:`scara_dynamics_terms`).

    Raises:
        ValueError: a branch other than ±1, or X out of the SCARA's reach.
    """
    if branch not in (1, -1):
        raise ValueError(f"branch must be +1 or -1, got {branch}")
    X = np.asarray(X, dtype=float)
    Xdot = np.asarray(Xdot, dtype=float)
    n = params.anchors.shape[0]
    mass, bias = np.empty((2, 2)), np.empty(2)
    U, L = np.empty((n, 2)), np.empty(n)
    x, y, vx, vy = float(X[0]), float(X[1]), float(Xdot[0]), float(Xdot[1])
    scara = (np.empty((2, 2)), np.empty(2))
    if not scara_dynamics_terms(
        params.packed, params.anchors, x, y, vx, vy, branch, mass, bias, U, L, *scara
    ):
        raise ValueError(f"X = {X} is out of the SCARA's reach")
    return mass, bias, U, L


def task_acceleration(
    params: TrevisaniParams, X: ArrayLike, Xdot: ArrayLike, tau: ArrayLike, branch: int = 1
) -> np.ndarray:
    """Ẍ [m/s²], shape (2,), under pulley torques τ [N·m], shape (4,): eq. (25) solved for Ẍ."""
    mass, bias, U, _ = dynamics_terms(params, X, Xdot, branch)
    # S τ = −Uᵀ τ [N·m]: the cable force on the end-effector, × r, if the pulleys were massless
    return np.linalg.solve(mass, -(U.T @ np.asarray(tau, dtype=float)) - bias)


def cable_tensions(
    params: TrevisaniParams, X: ArrayLike, Xdot: ArrayLike, Xddot: ArrayLike, tau: ArrayLike
) -> np.ndarray:
    """Cable tensions T = (τ − J β̈ − c β̇)/r [N], shape (4,) (eq. 17).

    ``X`` [m], ``Xdot`` [m/s], ``Xddot`` [m/s²], shape (2,); ``tau`` [N·m], shape (4,). Negative
    entries mean the command would need a cable that pushes.
    """
    X = np.asarray(X, dtype=float)
    Xdot = np.asarray(Xdot, dtype=float)
    u = cable_jacobian(params, X)
    L = cable_lengths(params, X)
    beta_dot = -(u @ Xdot) / params.r
    beta_ddot = -(u @ np.asarray(Xddot, dtype=float) + _centripetal(u, L, Xdot)) / params.r
    return (np.asarray(tau, dtype=float) - params.J * beta_ddot - params.c * beta_dot) / params.r


def kinetic_energy(
    params: TrevisaniParams, X: ArrayLike, Xdot: ArrayLike, branch: int = 1
) -> float:
    """Total kinetic energy [J]: payload, both SCARA links and the four pulleys.

    Computed body by body from the link velocities (not from M_eqX), as an independent check of
    the assembled task-space mass matrix: T = ½ Ẋᵀ (M_eqX/r) Ẋ.
    """
    X = np.asarray(X, dtype=float)
    Xdot = np.asarray(Xdot, dtype=float)
    phi = scara_inverse_kinematics(params, X, branch)
    w1, w2 = np.linalg.solve(scara_jacobian(params, phi), Xdot)
    e1 = np.array([-np.sin(phi[0]), np.cos(phi[0])])  # d/dφ1 of link 1's direction
    e2 = np.array([-np.sin(phi[1]), np.cos(phi[1])])
    v_g1 = 0.5 * params.z1 * w1 * e1
    v_g2 = params.z1 * w1 * e1 + 0.5 * params.z2 * w2 * e2
    i1, i2 = params.link_inertia
    beta_dot = pulley_jacobian(params, X) @ Xdot
    return float(
        0.5 * params.m * Xdot @ Xdot
        + 0.5 * params.link_mass * (v_g1 @ v_g1 + v_g2 @ v_g2)
        + 0.5 * (i1 * w1**2 + i2 * w2**2)
        + 0.5 * params.J * beta_dot @ beta_dot
    )


# ---------------------------------------------------------------------------------------------
# Plant
# ---------------------------------------------------------------------------------------------


class TrevisaniModel(AnalyticModel):
    """Rigid-cable CDDR with passive SCARA driven by pulley torques (eq. 25).

    State ``y = (x, y, ẋ, ẏ)`` [m, m, m/s, m/s], shape (4,); the SCARA angles follow from X on the
    fixed ``branch``. Inputs are pulley torques τ [N·m], shape (4,), saturated to ±``tau_max``
    (as the MuJoCo motors are) and held over each :meth:`advance`.
    """

    task = "planar_translational"
    input_kind = "motor_torque"
    n_cables = 4

    def __init__(self, params: TrevisaniParams | None = None, branch: int = 1) -> None:
        self.params = params if params is not None else TrevisaniParams()
        if branch not in (1, -1):
            raise ValueError(f"branch must be +1 or -1, got {branch}")
        self.branch = branch
        self._u = np.zeros(self.n_cables)
        super().__init__()

    @property
    def held_torque(self) -> np.ndarray:
        """The motor torques [N·m], shape (4,), held over the current advance (the last input,
        saturated)."""
        return self._u

    @held_torque.setter
    def held_torque(self, u: np.ndarray) -> None:
        self._u = u

    @property
    def state_size(self) -> int:
        return 4

    def saturate(self, u: ArrayLike) -> np.ndarray:
        """Pulley torques clipped to ±tau_max [N·m], shape (4,)."""
        return np.clip(np.asarray(u, dtype=float), -self.params.tau_max, self.params.tau_max)

    def set_state(
        self,
        task_position: ArrayLike,
        task_velocity: ArrayLike | None = None,
        t: float = 0.0,
        torque: ArrayLike | None = None,
    ) -> None:
        """Place the end-effector at ``task_position`` (x, y) [m] with ``task_velocity`` [m/s].

        ``torque`` [N·m], shape (4,), is the input the reported tension refers to (default zero).
        """
        v = np.zeros(2) if task_velocity is None else np.asarray(task_velocity, dtype=float)
        self.y = np.concatenate([np.asarray(task_position, dtype=float), v])
        self.t = float(t)
        self._u = self.saturate(np.zeros(4) if torque is None else torque)

    def derivative(self, t: float, y: np.ndarray, u: np.ndarray) -> np.ndarray:
        acc = task_acceleration(self.params, y[:2], y[2:], u, self.branch)
        return np.concatenate([y[2:], acc])

    def advance(
        self,
        u: Sequence[float] | np.ndarray,
        duration: float,
        rtol: float = RTOL,
        atol: float = ATOL,
    ) -> None:
        """Integrate ``duration`` [s] under the saturated torques ``u`` [N·m] held constant."""
        self._u = self.saturate(u)
        super().advance(self._u, duration, rtol=rtol, atol=atol)

    def state(self) -> RobotState:
        p = self.params
        X, V = self.y[:2].copy(), self.y[2:].copy()
        acc = task_acceleration(p, X, V, self._u, self.branch)
        jac = cable_jacobian(p, X)
        L = cable_lengths(p, X)
        phi = scara_inverse_kinematics(p, X, self.branch)
        phi_dot = np.linalg.solve(scara_jacobian(p, phi), V)
        return RobotState(
            t=self.t,
            task_position=X,
            task_velocity=V,
            position=np.array([X[0], X[1], 0.0]),
            orientation=np.array([1.0, 0.0, 0.0, 0.0]),
            linear_velocity=np.array([V[0], V[1], 0.0]),
            angular_velocity=np.zeros(3),
            cable_length=L,
            cable_velocity=jac @ V,
            cable_rest_length=L.copy(),
            tension=cable_tensions(p, X, V, acc, self._u),
            motor_angle=(p.L0 - L) / p.r,
            motor_velocity=-(jac @ V) / p.r,
            passive_joint_angle=np.array([phi[0], phi[1] - phi[0]]),
            passive_joint_velocity=np.array([phi_dot[0], phi_dot[1] - phi_dot[0]]),
            jacobian=jac,
        )
