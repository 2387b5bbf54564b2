"""A generic analytic plant: a rigid platform on massless cables (straight, or over swivel pulleys),
by Newton–Euler.

For any robot that follows docs/robot-conventions.md, independently of MuJoCo's equations: the
geometry (anchors A_i, attachments b_i in the platform frame), the platform's mass m, centre of
mass c and inertia I_G, the drive's parameters and the gravity are read from the compiled model by
name (:func:`params_from_robot`); the equations below are integrated by DOP853 at the tolerances
of :mod:`cablesim.analytic.base`.

Platform. Pose (p, R) of the body ``platform`` (origin O), world twist ν = (v_O, ω). With
ρ = R c the centre of mass offset and I_O = I_G + m([ρ]ᵀ[ρ]) the inertia about O (world axes),

    ([m 1, −m[ρ]×; m[ρ]×, I_O] + A) ν̇ + (m ω×(ω×ρ), ω×I_O ω) = 𝓕_cables + (m g, ρ × m g),

A = diag(a_v, R diag(a_ω) Rᵀ) the platform joints' armature (MuJoCo adds a joint's armature to
the diagonal of the joint-space inertia: a free joint's translations are v_O in the world's axes,
its rotations ω in the body's; a slide or the hinge moves one row of ν; no gyroscopic term).

A task keeps the rows of the platform's joints (:attr:`cablesim.tasks.TaskKind.wrench_rows`):
(v_x, v_y, ω_z) for ``planar``, (v_x, v_y) for ``planar_translational``, (v_x, v_y, v_z) for
``spatial_translational`` (the joints carry the rest: the slides' axes and the hinge's axis z pass
through O, which the reader checks).

Cables. B_i = p + R b_i, s_i = B_i − A_i, L_i = |s_i|, u_i = s_i/L_i, L̇_i = J_i ν with the row
J_i = (u_iᵀ, (R b_i × u_i)ᵀ), L̈_i = J_i ν̇ + h_i with h_i = u_i·(ω×(ω×R b_i)) + (|ṡ_i|² − L̇_i²)/L_i.
The tensions T ≥ 0 pull: 𝓕_cables = −Jᵀ T. A cable over a swivel pulley (built robots' bodies
``swivel_<i>``) runs from the pulley's exit point C_i instead (the closed form of
:mod:`cablesim.robots.swivel`): L_i = r_p β_i + l_f is the wrapped length, u_i = (B_i − C_i)/l_f
(∂L_i/∂B_i: the wrap only moves C along u_i), and h_i has its free segment l_f for L_i and the
swivel's turn (:func:`_swivel_terms`). Drives, by their ``plant_family``
(:mod:`cablesim.drives`; a drive without one has no generic plant):

- ``tension`` (``force``): T = the command clipped to the actuators' range.
- ``inextensible`` (``rigid_pulley``, and ``slack_pulley`` while every cable is taut): a
  pulley of radius r, inertia J_p and friction c_p per cable, β = (L0 − L)/r, so
  T = τ/r + (J_p/r²) L̈ + (c_p/r²) L̇ for the motor torque τ clipped to its range; the L̈ term
  moves to the left-hand side, adding Jᵀ diag(J_p/r²) J to the mass matrix.
- ``elastic_spool`` (``elastic_winch``): spool pay-out s_i [m] on a slide of mass m_s and
  damping d_s, unstretched length L2 = L0 + s, the tension T of MuJoCo's cable law
  (:func:`cablesim.drives.elastic_winch.tension_law`: the spring K max(0, L − L2) and the
  tendon's damper c_t (L̇ − ṡ) combined, pull-only, zero in slack), and m_s s̈ + d_s ṡ = g u + T
  for the command u through the motor gear g (= 1/r).

The state is y = (p (3), quaternion of R (4), the task's velocities (k), and for elastic winches
s (n), ṡ (n)). The reported task state follows :meth:`cablesim.robot.Robot.state`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import mujoco
import numpy as np

from cablesim.analytic.base import ATOL, RTOL, AnalyticModel
from cablesim.cable_inertia import CableInertia
from cablesim.drives import Drive
from cablesim.drives.elastic_winch import tension_law as elastic_tension
from cablesim.exceptions import MassiveCables, ModelError
from cablesim.robots.swivel import swivel_exits, swivel_pulleys
from cablesim.state import RobotState
from cablesim.tasks import TASKS

if TYPE_CHECKING:
    from cablesim.robot import Robot

__all__ = ["GEOMETRY_TOL", "GenericParams", "GenericPlatformModel", "analytic_plant"]

#: agreement asked between two descriptions of one MJCF position (a joint on the platform
#: origin, platform_center on it): the file's ~16 digits agree to ~1e-15 m, 1e-9 m catches real
#: mismatches
GEOMETRY_TOL = 1e-9

#: the drive families the plant's equations describe (``Drive.plant_family``): the command is
#: the tension; taut inextensible cables on pulleys; elastic cables from spools
PLANT_FAMILIES = ("tension", "inextensible", "elastic_spool")

# rows of the world twist (v, ω) each task keeps (cablesim.tasks)
_TASK_ROWS = {name: task.wrench_rows for name, task in TASKS.items()}


def _cross(a: np.ndarray) -> np.ndarray:
    """[a]×, shape (3, 3): [a]× b = a × b."""
    return np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])


def _quat_to_mat(q: np.ndarray) -> np.ndarray:
    w, x, y, z = q / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


@dataclass(frozen=True, eq=False)
class GenericParams:
    """The robot as the generic plant sees it (n cables)."""

    drive: Drive
    """the robot's drive; its ``plant_family`` picks the equations"""
    task: str
    anchors: np.ndarray
    """A_i in the world [m], shape (n, 3)"""
    attachments: np.ndarray
    """b_i in the platform body's frame, from its origin [m], shape (n, 3)"""
    mass: float
    """platform mass m [kg] (the body and its subtree)"""
    com: np.ndarray
    """centre of mass c in the platform body's frame [m], shape (3,)"""
    inertia: np.ndarray
    """I_G about the centre of mass, in the platform body's frame [kg·m²], shape (3, 3)"""
    gravity: np.ndarray
    """g [m/s²], shape (3,)"""
    command_range: np.ndarray
    """the actuators' control range (force [N] or torque [N·m]), shape (n, 2)"""
    winch_radius: float = float("nan")
    """r [m] (winch and pulley drives)"""
    reference_length: np.ndarray | None = None
    """L0 [m], shape (n,) (winch and pulley drives)"""
    cable_armature: np.ndarray | None = None
    """pulley drives: J_p/r² [kg], shape (n,)"""
    cable_damping: np.ndarray | None = None
    """pulley drives: c_p/r² [N·s/m]; elastic winch: the tendon damping c_t, shape (n,)"""
    stiffness: np.ndarray | None = None
    """elastic winch: K [N/m], shape (n,)"""
    spool_mass: np.ndarray | None = None
    """elastic winch: m_s [kg], shape (n,)"""
    spool_damping: np.ndarray | None = None
    """elastic winch: d_s [N·s/m], shape (n,)"""
    motor_gear: np.ndarray | None = None
    """elastic winch: g [1/m], shape (n,)"""
    armature: np.ndarray = field(default_factory=lambda: np.zeros(6))
    """the platform joints' armature on each row of the twist ν = (v_O, ω), shape (6,): [kg] on
    v_O in the world's axes, [kg·m²] on ω in the platform body's axes (a free joint's
    rotational DOFs; a hinge's axis z is the body's and the world's)"""
    swivel_rows: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))
    """0-based cables that leave over a swivel pulley at their anchor, shape (k,)"""
    swivel_frames: np.ndarray = field(default_factory=lambda: np.zeros((0, 3, 3)))
    """their pulley frames R_P (columns: the axes in the world, origin A_i), shape (k, 3, 3)"""
    swivel_radii: np.ndarray = field(default_factory=lambda: np.zeros(0))
    """their pulley radii r_p [m], shape (k,)"""

    @property
    def n_cables(self) -> int:
        return int(self.anchors.shape[0])


def _numeric(model: mujoco.MjModel, name: str) -> np.ndarray:
    try:
        return np.array(model.numeric(name).data, dtype=float)
    except KeyError:
        raise ModelError(f"generic analytic plant: missing <numeric name={name!r}>") from None


def _add_armature(
    model: mujoco.MjModel, data: mujoco.MjData, name: str, joint: str, armature: np.ndarray
) -> None:
    """Add platform joint ``joint``'s armature to ``armature`` (6,), on the twist rows it moves
    (``data`` after ``mj_kinematics``).

    MuJoCo adds a joint's armature to the diagonal of the joint-space inertia, on every DOF
    the joint has: a free joint's translations are v_O in the world's axes, its rotations ω
    in the body's; a slide's or the hinge's DOF must be one row of ν (its axis a world axis).

    Raises:
        ModelError: armature on a slide or hinge whose axis is no world axis."""
    jid = int(model.joint(joint).id)
    dof = int(model.jnt_dofadr[jid])
    if int(model.jnt_type[jid]) == int(mujoco.mjtJoint.mjJNT_FREE):
        armature += model.dof_armature[dof : dof + 6]
        return
    value = float(model.dof_armature[dof])
    if value == 0.0:
        return
    axis = np.array(data.xaxis[jid])
    row = int(np.argmax(np.abs(axis)))
    if abs(abs(axis[row]) - 1.0) > GEOMETRY_TOL:
        raise ModelError(
            f"{name}: the generic plant takes armature on joint {joint} only along a world "
            f"axis; its axis is {axis.tolist()}"
        )
    is_hinge = int(model.jnt_type[jid]) == int(mujoco.mjtJoint.mjJNT_HINGE)
    armature[row + 3 if is_hinge else row] += value


def params_from_robot(robot: Robot) -> GenericParams:
    """The generic plant's parameters for ``robot`` (overrides included), read by name.

    Raises:
        ModelError: a robot the generic plant does not describe (cable inertia on, a platform
            joint off the platform's origin, damping on it, armature on a slide or hinge off
            the world's axes, platform_center off it, other joints than the
            platform's and the spools', sites off the world or the platform, armature on an
            elastic cable).
    """
    model = robot.model
    name = robot.name
    drive, task = robot.drive, robot.task
    family = drive.plant_family
    if family not in PLANT_FAMILIES or task not in _TASK_ROWS:
        raise ModelError(
            f"{name}: the generic plant has no model of drive {str(drive)!r} or task {task!r}"
        )
    if any(isinstance(h, CableInertia) for h in robot.hooks):
        raise MassiveCables(
            f"{name}: no analytic plant to compare with: the generic one is a rigid platform on "
            f"massless cables, and this robot simulates the cables' mass "
            f"(cablesim_cable_density); set [robot.overrides] cable_inertia = false to compare, "
            f"or run without --compare"
        )
    n = robot.n_cables
    platform = model.body("platform")
    pid = int(platform.id)
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    R = data.xmat[pid].reshape(3, 3)
    origin = data.xpos[pid]
    center = (data.site("platform_center").xpos - origin) @ R
    if np.max(np.abs(center)) > GEOMETRY_TOL:
        raise ModelError(
            f"{name}: the generic plant needs platform_center on the platform body's origin, "
            f"it is {center.tolist()} away"
        )
    platform_joints = {joint for joint, _ in TASKS[task].platform_joints}
    armature = np.zeros(6)
    for j in range(model.njnt):
        joint = model.joint(j)
        if joint.name in platform_joints:
            if int(joint.bodyid[0]) != pid or np.max(np.abs(joint.pos)) > GEOMETRY_TOL:
                raise ModelError(f"{name}: joint {joint.name} must sit on the platform's origin")
            if float(joint.damping[0]) != 0.0:
                raise ModelError(f"{name}: the generic plant has no damping on {joint.name}")
            _add_armature(model, data, name, joint.name, armature)
        elif not (joint.name.startswith("winch_") and drive.has_spool):
            raise ModelError(
                f"{name}: joint {joint.name!r} is not a platform or spool joint: the generic "
                f"plant describes a free platform on cables only"
            )
    anchors = np.empty((n, 3))
    attachments = np.empty((n, 3))
    for i in range(1, n + 1):
        if int(model.site(f"anchor_{i}").bodyid[0]) != 0:
            raise ModelError(f"{name}: anchor_{i} must sit on the world body")
        if int(model.site(f"attachment_{i}").bodyid[0]) != pid:
            raise ModelError(f"{name}: attachment_{i} must sit on body 'platform'")
        anchors[i - 1] = data.site(f"anchor_{i}").xpos
        attachments[i - 1] = (data.site(f"attachment_{i}").xpos - origin) @ R

    # Mass properties of the platform and anything welded to it (children without joints).
    mass = 0.0
    first = np.zeros(3)
    inertia_o = np.zeros((3, 3))  # about the platform origin, platform axes
    for b in range(model.nbody):
        chain, welded = b, True
        while chain not in (pid, 0):
            if int(model.body_jntnum[chain]) != 0:
                welded = False
            chain = int(model.body_parentid[chain])
        if chain != pid or not welded:
            continue
        mb = float(model.body_mass[b])
        if mb == 0.0:
            continue
        Rb = R.T @ data.xmat[b].reshape(3, 3)  # body b's axes in the platform's
        rq = np.zeros(9)
        mujoco.mju_quat2Mat(rq, model.body_iquat[b])
        Ri = Rb @ rq.reshape(3, 3)
        cb = (data.xipos[b] - origin) @ R
        Ib = Ri @ np.diag(model.body_inertia[b]) @ Ri.T
        mass += mb
        first += mb * cb
        inertia_o += Ib + mb * (np.dot(cb, cb) * np.eye(3) - np.outer(cb, cb))
    com = first / mass
    inertia_g = inertia_o - mass * (np.dot(com, com) * np.eye(3) - np.outer(com, com))

    kw: dict[str, object] = {}
    act_names = [f"{drive.actuator_prefix}{i}" for i in range(1, n + 1)]
    ranges = np.empty((n, 2))
    for k, an in enumerate(act_names):
        act = model.actuator(an)
        ranges[k] = act.ctrlrange if bool(act.ctrllimited[0]) else (-np.inf, np.inf)
        gear = float(act.gear[0])
        if family == "tension" and gear != -1.0:
            raise ModelError(f"{name}: actuator {an} must have gear -1 (ctrl = tension)")
    tendons = [model.tendon(f"cable_{i}").id for i in range(1, n + 1)]
    if family != "tension":
        r = float(_numeric(model, "cablesim_winch_radius")[0])
        kw["winch_radius"] = r
        kw["reference_length"] = _numeric(model, "cablesim_reference_length")[:n]
        gears = np.array([float(model.actuator(a).gear[0]) for a in act_names])
        if family == "inextensible":
            if not np.allclose(gears, -1.0 / r, rtol=1e-9, atol=0.0):
                raise ModelError(f"{name}: pulley motors must have gear -1/r = {-1.0 / r}")
            kw["cable_armature"], kw["cable_damping"] = drive.winch_reflection(model, n)
        else:
            if np.any(np.asarray(model.tendon_armature)[tendons] != 0.0):
                raise ModelError(f"{name}: the generic plant has no armature on elastic cables")
            joints = [model.joint(f"winch_{i}") for i in range(1, n + 1)]
            kw["stiffness"] = np.asarray(model.tendon_stiffness, dtype=float)[tendons]
            kw["cable_damping"] = np.asarray(model.tendon_damping, dtype=float)[tendons]
            kw["spool_mass"] = np.array(
                [
                    float(j.armature[0]) + float(model.body_subtreemass[int(j.bodyid[0])])
                    for j in joints
                ]
            )
            kw["spool_damping"] = np.array([float(j.damping[0]) for j in joints])
            kw["motor_gear"] = gears
    rows, frames, radii = swivel_pulleys(model, n)
    return GenericParams(
        swivel_rows=rows,
        swivel_frames=frames,
        swivel_radii=radii,
        drive=drive,
        task=task,
        anchors=anchors,
        attachments=attachments,
        mass=mass,
        com=com,
        inertia=inertia_g,
        armature=armature,
        gravity=np.array(model.opt.gravity, dtype=float),
        command_range=ranges,
        **kw,  # type: ignore[arg-type]
    )


def _swivel_terms(
    prm: GenericParams, points: np.ndarray, rates: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The swivel cables' (free segment B − C [m], shape (k, 3); wrapped length r_p β + l_f [m],
    shape (k,); ρ_C ρ_B γ̇² [m²/s²], shape (k,)) for their attachments B [m] and velocities Ḃ
    [m/s], shape (k, 3) (the closed form, :func:`cablesim.robots.swivel.swivel_exits`).

    The exit point C moves along the free segment as the wrap β changes (no change of the
    direction u = (B − C)/l_f) and about the swivel axis at γ̇ = (b_x ḃ_y − b_y ḃ_x)/ρ_B²
    (b = R_Pᵀ (B − A), ρ_B = √(b_x² + b_y²)), perpendicular to the wheel plane that holds u:
    u̇ = (1 − u uᵀ)(Ḃ − Ċ)/l_f, so l̈ = u·B̈ + (|Ḃ|² − l̇² − γ̇ (ẑ × (C − A))·Ḃ)/l_f, and the last
    product is ρ_C ρ_B γ̇² with ρ_C = |C − A| off the axis."""
    rows = prm.swivel_rows
    anchors, frames = prm.anchors[rows], prm.swivel_frames
    exits, wrapped = swivel_exits(anchors, frames, prm.swivel_radii, points)
    b = np.einsum("kji,kj->ki", frames, points - anchors)
    db = np.einsum("kji,kj->ki", frames, rates)
    c = np.einsum("kji,kj->ki", frames, exits - anchors)
    rho_b2 = b[:, 0] ** 2 + b[:, 1] ** 2
    gamma_dot = (b[:, 0] * db[:, 1] - b[:, 1] * db[:, 0]) / rho_b2
    turn = np.hypot(c[:, 0], c[:, 1]) * np.sqrt(rho_b2) * gamma_dot**2
    return points - exits, wrapped, turn


class GenericPlatformModel(AnalyticModel):
    """The generic plant (module docstring) for :class:`GenericParams`."""

    def __init__(self, params: GenericParams) -> None:
        self.params = params
        self.task = params.task
        self.input_kind = params.drive.input_kind
        self.n_cables = params.n_cables
        self._rows = np.array(_TASK_ROWS[params.task])
        self._k = len(self._rows)
        self._family = params.drive.plant_family
        self._elastic = self._family == "elastic_spool"
        super().__init__()
        self.y[3] = 1.0
        self.u = np.zeros(self.n_cables)

    @property
    def wrench_rows(self) -> np.ndarray:
        """The rows of the platform's twist ν and wrench the task keeps (indices into 6)."""
        return self._rows

    @property
    def state_size(self) -> int:
        n = self.params.n_cables
        return 7 + len(_TASK_ROWS[self.params.task]) + (2 * n if self._elastic else 0)

    # ------------------------------------------------------------------ state
    def set_state(
        self,
        position: np.ndarray,
        orientation: np.ndarray,
        linear_velocity: np.ndarray,
        angular_velocity: np.ndarray,
        payout: np.ndarray | None = None,
        payout_rate: np.ndarray | None = None,
        t: float = 0.0,
        command: np.ndarray | None = None,
    ) -> None:
        """Platform origin p [m], quaternion [w, x, y, z], v_O [m/s], ω [rad/s] (world), and
        for elastic winches the pay-outs s [m] and their rates [m/s]."""
        y = np.zeros(self.state_size)
        y[:3] = position
        y[3:7] = np.asarray(orientation, dtype=float) / np.linalg.norm(orientation)
        nu = np.concatenate(
            (np.asarray(linear_velocity, float), np.asarray(angular_velocity, float))
        )
        k = self._k
        y[7 : 7 + k] = nu[self._rows]
        if self._elastic:
            n = self.n_cables
            y[7 + k : 7 + k + n] = payout if payout is not None else 0.0
            y[7 + k + n :] = payout_rate if payout_rate is not None else 0.0
        self.y = y
        self.t = float(t)
        if command is not None:
            self.u = np.array(command, dtype=float)

    def advance(
        self,
        u: Sequence[float] | np.ndarray,
        duration: float,
        rtol: float = RTOL,
        atol: float = ATOL,
    ) -> None:
        """Integrate ``duration`` [s] with the command ``u`` (tensions [N] or motor torques
        [N·m], shape (n,)) held; the reported tensions are those under this command."""
        self.u = np.asarray(u, dtype=float).copy()
        super().advance(self.u, duration, rtol, atol)

    def post_step(self) -> None:
        self.y[3:7] /= np.linalg.norm(self.y[3:7])

    def _split(
        self, y: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray | None, np.ndarray | None]:
        k, n = self._k, self.n_cables
        nu = np.zeros(6)
        nu[self._rows] = y[7 : 7 + k]
        s = y[7 + k : 7 + k + n] if self._elastic else None
        sd = y[7 + k + n :] if self._elastic else None
        return y[:3], y[3:7], nu, s, sd

    def _terms(self, y: np.ndarray) -> dict[str, np.ndarray]:
        """Every term of the equations of motion at y."""
        prm = self.params
        p, q, nu, s, sd = self._split(y)
        R = _quat_to_mat(q)
        v, w = nu[:3], nu[3:]
        rho = R @ prm.com
        I_o = R @ prm.inertia @ R.T + prm.mass * (np.dot(rho, rho) * np.eye(3) - np.outer(rho, rho))
        M = np.zeros((6, 6))
        M[:3, :3] = prm.mass * np.eye(3)
        M[:3, 3:] = -prm.mass * _cross(rho)
        M[3:, :3] = prm.mass * _cross(rho)
        M[3:, 3:] = I_o
        # the joints' armature: on the diagonal of the joint-space inertia, i.e. on v_O in the
        # world's axes and on ω in the body's (R diag(a) Rᵀ); no gyroscopic term (MuJoCo's)
        M[:3, :3] += np.diag(prm.armature[:3])
        M[3:, 3:] += R @ np.diag(prm.armature[3:]) @ R.T
        weight = prm.mass * prm.gravity
        f = np.concatenate(
            (
                weight - prm.mass * np.cross(w, np.cross(w, rho)),
                np.cross(rho, weight) - np.cross(w, I_o @ w),
            )
        )
        arms = prm.attachments @ R.T  # R b_i, shape (n, 3)
        d = p + arms - prm.anchors
        sdot = v + np.cross(w, arms)
        free = np.sqrt(np.einsum("ij,ij->i", d, d))
        L = free.copy()
        turn = np.zeros(len(L))  # the swivels' term of h, [m²/s²]
        rows = prm.swivel_rows
        if len(rows):
            d[rows], L[rows], turn[rows] = _swivel_terms(prm, p + arms[rows], sdot[rows])
            free[rows] = np.sqrt(np.einsum("ij,ij->i", d[rows], d[rows]))
        u = d / free[:, None]
        J = np.hstack((u, np.cross(arms, u)))
        Ldot = J @ nu
        h = (
            np.einsum("ij,ij->i", u, np.cross(w, np.cross(w, arms)))
            + (np.einsum("ij,ij->i", sdot, sdot) - Ldot**2 - turn) / free
        )
        return {
            "M": M,
            "f": f,
            "J": J,
            "L": L,
            "Ldot": Ldot,
            "h": h,
            "q": q,
            "nu": nu,
            "s": s,
            "sd": sd,
        }

    def _accelerations(
        self, y: np.ndarray, u: np.ndarray
    ) -> tuple[dict[str, np.ndarray], np.ndarray, np.ndarray, np.ndarray | None]:
        """(terms, ν̇ (6,) with zeros off the task's rows, tensions T (n,), s̈ or None)."""
        prm = self.params
        tm = self._terms(y)
        M, f, J, L, Ldot, h = tm["M"], tm["f"], tm["J"], tm["L"], tm["Ldot"], tm["h"]
        cmd = np.clip(np.asarray(u, dtype=float), prm.command_range[:, 0], prm.command_range[:, 1])
        rows = self._rows
        sdd = None
        if self._family == "tension":
            T = cmd
            A = M
            rhs = f - J.T @ T
        elif self._family == "inextensible":
            assert prm.cable_armature is not None and prm.cable_damping is not None
            ja, ca = prm.cable_armature, prm.cable_damping
            r = prm.winch_radius
            known = cmd / r + ja * h + ca * Ldot  # T without the J_p L̈ / r² ν̇ part
            A = M + J.T @ (ja[:, None] * J)
            rhs = f - J.T @ known
        else:
            assert prm.reference_length is not None and prm.stiffness is not None
            assert prm.cable_damping is not None and prm.spool_mass is not None
            assert prm.spool_damping is not None and prm.motor_gear is not None
            s, sd = tm["s"], tm["sd"]
            L2 = prm.reference_length + s
            T = elastic_tension(prm.stiffness, prm.cable_damping, L, L2, Ldot - sd)
            A = M
            rhs = f - J.T @ T
            sdd = (prm.motor_gear * cmd + T - prm.spool_damping * sd) / prm.spool_mass
        acc = np.zeros(6)
        acc[rows] = np.linalg.solve(A[np.ix_(rows, rows)], rhs[rows])
        if self._family == "inextensible":
            T = known + prm.cable_armature * (J @ acc)
        return tm, acc, T, sdd

    def derivative(self, t: float, y: np.ndarray, u: np.ndarray) -> np.ndarray:
        tm, acc, _, sdd = self._accelerations(y, u)
        nu, q = tm["nu"], tm["q"]
        w = nu[3:]
        dy = np.empty_like(y)
        dy[:3] = nu[:3]
        # q̇ = ½ (0, ω) ⊗ q for the world-frame ω
        qw, qx, qy, qz = q
        dy[3] = 0.5 * (-w[0] * qx - w[1] * qy - w[2] * qz)
        dy[4] = 0.5 * (w[0] * qw + w[1] * qz - w[2] * qy)
        dy[5] = 0.5 * (-w[0] * qz + w[1] * qw + w[2] * qx)
        dy[6] = 0.5 * (w[0] * qy - w[1] * qx + w[2] * qw)
        k = self._k
        dy[7 : 7 + k] = acc[self._rows]
        if self._elastic:
            n = self.n_cables
            dy[7 + k : 7 + k + n] = tm["sd"]
            dy[7 + k + n :] = sdd
        return dy

    def state(self) -> RobotState:
        prm = self.params
        tm, _, T, _ = self._accelerations(self.y, self.u)
        p, q, nu = self.y[:3].copy(), tm["q"].copy(), tm["nu"]
        rows = self._rows
        J = tm["J"][:, rows]
        L, Ldot = tm["L"], tm["Ldot"]
        kind = TASKS[prm.task]
        task_position = kind.task_position(p, q)
        if not kind.rotates:
            q = np.array([1.0, 0.0, 0.0, 0.0])
        motor_angle = motor_velocity = np.zeros(0)
        rest = L.copy()
        if self._family == "inextensible":
            assert prm.reference_length is not None
            motor_angle = (prm.reference_length - L) / prm.winch_radius
            motor_velocity = -Ldot / prm.winch_radius
        elif self._elastic:
            assert prm.reference_length is not None
            s, sd = tm["s"], tm["sd"]
            motor_angle = s / prm.winch_radius
            motor_velocity = sd / prm.winch_radius
            rest = prm.reference_length + s
        return RobotState(
            t=self.t,
            task_position=task_position,
            task_velocity=nu[rows].copy(),
            position=p,
            orientation=q,
            linear_velocity=nu[:3].copy(),
            angular_velocity=nu[3:].copy(),
            cable_length=L,
            cable_velocity=Ldot,
            cable_rest_length=rest,
            tension=T,
            motor_angle=motor_angle,
            motor_velocity=motor_velocity,
            jacobian=J,
        )


def analytic_plant(robot: Robot) -> GenericPlatformModel:
    """The generic plant with ``robot``'s parameters, in ``robot``'s current state (its held
    command included)."""
    params = params_from_robot(robot)
    plant = GenericPlatformModel(params)
    state = robot.state()
    data = robot.data
    payout = payout_rate = None
    if params.drive.plant_family == "elastic_spool":
        joints = [data.joint(f"winch_{i}") for i in range(1, params.n_cables + 1)]
        payout = np.array([float(j.qpos[0]) for j in joints])
        payout_rate = np.array([float(j.qvel[0]) for j in joints])
    names = [f"{params.drive.actuator_prefix}{i}" for i in range(1, params.n_cables + 1)]
    command = np.array([float(data.actuator(a).ctrl[0]) for a in names])
    plant.set_state(
        state.position,
        np.array(data.body("platform").xquat),
        state.linear_velocity,
        state.angular_velocity,
        payout,
        payout_rate,
        t=state.t,
        command=command,
    )
    return plant
