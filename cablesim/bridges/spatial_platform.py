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
isotropic I_G this is exactly paper 002's eq. (1) — the same operations in the same order, so
the KNTU robot's feed-forward is unchanged.

:func:`params_from_robot` reads everything from the compiled model by name: anchors (sites
``anchor_i`` on the world body), attachments (sites ``attachment_i`` on body ``platform``), the
mass, centre of mass and full inertia of body ``platform`` and every massive body welded to it
(the rod carriers ``cable_mass_i`` excepted: the rod terms model them), ``model.opt.gravity``, the
rods' density.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import mujoco
import numpy as np

from cablesim.analytic.kntu import CableGeometry, KntuParams, quat_to_matrix
from cablesim.cable_inertia import CableInertia
from cablesim.exceptions import ModelError
from cablesim.robots.swivel import swivel_exits, swivel_pulleys

if TYPE_CHECKING:
    from cablesim.robot import Robot

__all__ = [
    "MIN_CABLES",
    "SpatialPlatformParams",
    "bias",
    "cable_density",
    "cable_geometry",
    "dynamics_terms",
    "mass_matrix",
    "params_from_robot",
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


def cable_geometry(
    params: SpatialPlatformParams, position: np.ndarray, quaternion: np.ndarray
) -> CableGeometry:
    """Cable geometry at the pose (p [m] of P, shape (3,); q [w, x, y, z], shape (4,)); arrays of
    m rows. The operations of :func:`cablesim.analytic.kntu.cable_geometry`; a cable over a
    swivel pulley runs from its exit point C_i (unit (B_i − C_i)/l_f, length r_p β + l_f)."""
    R = quat_to_matrix(np.asarray(quaternion, dtype=float))
    arm = params.attachments @ R.T
    attachment = np.asarray(position, dtype=float) + arm
    d = attachment - params.anchors
    length = np.sqrt((d * d).sum(axis=1))
    rows = params.swivel_rows
    if len(rows) == 0:
        return CableGeometry(R, arm, attachment, length, d / length[:, None])
    free = length.copy()
    exits, length[rows] = swivel_exits(
        params.anchors[rows], params.swivel_frames, params.swivel_radii, attachment[rows]
    )
    d[rows] = attachment[rows] - exits
    free[rows] = np.sqrt((d[rows] * d[rows]).sum(axis=1))
    return CableGeometry(R, arm, attachment, length, d / free[:, None])


def _skew(a: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])


def _inertia_about_p(params: SpatialPlatformParams, R: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(I_P (3, 3) [kg·m²] in world axes, ρ = R c (3,) [m])."""
    Iw = R @ params.inertia @ R.T
    rho = R @ params.com
    Iw = Iw + params.mass * (float(rho @ rho) * np.eye(3) - np.outer(rho, rho))
    return Iw, rho


def _mass_matrix(
    params: SpatialPlatformParams, geo: CableGeometry, cable_inertia: bool
) -> np.ndarray:
    Ip, rho = _inertia_about_p(params, geo.rotation)
    Mm = np.zeros((6, 6))
    Mm[3:, 3:] = Ip
    mr = _skew(params.mass * rho)
    Mm[:3, 3:] = -mr
    Mm[3:, :3] = mr
    if not cable_inertia:
        Mm[0, 0] = Mm[1, 1] = Mm[2, 2] = params.mass
        return Mm
    # the rods: point masses m_i = ρ_c L_i / 3 at B_i (paper 002's model, any m)
    m = (params.rho / 3.0) * geo.length
    mE = m[:, None] * geo.arm
    Mm[0, 0] = Mm[1, 1] = Mm[2, 2] = params.mass + float(m.sum())
    S = _skew(mE.sum(axis=0))
    Mm[:3, 3:] -= S
    Mm[3:, :3] += S
    Mm[3:, 3:] -= mE.T @ geo.arm
    trace = float((mE * geo.arm).sum())
    Mm[3, 3] += trace
    Mm[4, 4] += trace
    Mm[5, 5] += trace
    return Mm


def _rod_forces(
    params: SpatialPlatformParams,
    geo: CableGeometry,
    v: np.ndarray,
    w: np.ndarray,
    cable_inertia: bool,
    cable_weight: bool,
) -> np.ndarray:
    """The rods' forces on B_i beyond −τ ŝ − m_i (v̇ + ω̇ × E), shape (m, 3) [N]."""
    F = np.zeros((params.n_cables, 3))
    if cable_inertia:
        arm, unit = geo.arm, geo.unit
        wxE = arm @ _skew(w).T
        vB = v + wxE
        Ldot = (unit * vB).sum(axis=1)
        vB2 = (vB * vB).sum(axis=1)
        k = params.rho / 3.0
        F -= k * (Ldot[:, None] * vB - 0.5 * vB2[:, None] * unit)
        centripetal = (arm @ w)[:, None] * w - float(w @ w) * arm
        F -= (k * geo.length)[:, None] * centripetal
    if cable_weight:
        g = params.gravity
        mid = 0.5 * (params.anchors + geo.attachment) @ g
        F += params.rho * (mid[:, None] * geo.unit + 0.5 * geo.length[:, None] * g)
    return F


def _bias(
    params: SpatialPlatformParams,
    geo: CableGeometry,
    v: np.ndarray,
    w: np.ndarray,
    cable_inertia: bool,
    cable_weight: bool,
) -> np.ndarray:
    Ip, rho = _inertia_about_p(params, geo.rotation)
    Ipw = Ip @ w
    f = _rod_forces(params, geo, v, w, cable_inertia, cable_weight)
    weight = params.mass * params.gravity
    out = np.empty(6)
    # the free wrench −h: weight, rods, −m ω × (ω × ρ); −ω × I_P ω, the rods' moments, ρ × m g⃗
    out[:3] = weight + f.sum(axis=0)
    out[3] = w[2] * Ipw[1] - w[1] * Ipw[2]
    out[4] = w[0] * Ipw[2] - w[2] * Ipw[0]
    out[5] = w[1] * Ipw[0] - w[0] * Ipw[1]
    P = geo.arm.T @ f
    out[3:] += np.array([P[1, 2] - P[2, 1], P[2, 0] - P[0, 2], P[0, 1] - P[1, 0]])
    if np.any(params.com != 0.0):
        wr = np.cross(w, rho)
        out[:3] -= params.mass * np.cross(w, wr)
        out[3:] += np.cross(rho, weight)
    return -out


def mass_matrix(
    params: SpatialPlatformParams,
    position: np.ndarray,
    quaternion: np.ndarray,
    cable_inertia: bool = True,
) -> np.ndarray:
    """M(x) for the twist (v_P, ω), shape (6, 6) [kg, kg·m, kg·m²]."""
    return _mass_matrix(params, cable_geometry(params, position, quaternion), cable_inertia)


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
    v = np.asarray(linear_velocity, dtype=float)
    w = np.asarray(angular_velocity, dtype=float)
    return _bias(params, geo, v, w, cable_inertia, cable_weight)


def dynamics_terms(
    params: SpatialPlatformParams,
    position: np.ndarray,
    quaternion: np.ndarray,
    linear_velocity: np.ndarray,
    angular_velocity: np.ndarray,
    cable_inertia: bool = True,
    cable_weight: bool = False,
) -> tuple[CableGeometry, np.ndarray, np.ndarray]:
    """(cable geometry, M(x) (6, 6), h(x, ν) (6,)) at one pose, the geometry computed once."""
    geo = cable_geometry(params, position, quaternion)
    v = np.asarray(linear_velocity, dtype=float)
    w = np.asarray(angular_velocity, dtype=float)
    return (
        geo,
        _mass_matrix(params, geo, cable_inertia),
        _bias(params, geo, v, w, cable_inertia, cable_weight),
    )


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
