"""Cable geometry and platform dynamics of a robot, evaluated for many poses at once with numpy.

A :class:`WorkspaceGeometry` is read once from a robot's MJCF (anchors A_i in the world frame,
attachments b_i in the platform frame relative to ``platform_center``, the platform's mass
properties). From it, :func:`structure_matrices` gives the structure matrix W of every pose of a
grid in one vectorised pass, with the columns [û_i; (R b_i) × û_i] of
:mod:`cablesim.control.reference_problems` (û_i from the platform to the frame, moments about
``platform_center``, world frame) restricted to the task rows, so that W = −Jᵀ of
``Robot.jacobian()``.

The wrench the cables must supply for a task acceleration a at rest is W t = M a − g, with M the
task-space inertia and g the gravity wrench. For a platform that is one free rigid body
(no passive joints), :meth:`WorkspaceGeometry.task_dynamics` gives M and g in closed form; for a
platform carried by a passive mechanism (the SCARA of ``cddr_scara``), :func:`task_dynamics_mujoco`
evaluates them from MuJoCo's mass matrix at each pose.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import mujoco
import numpy as np

from cablesim.robot import Robot
from cablesim.robots.swivel import swivel_exits, swivel_pulleys
from cablesim.tasks import TASKS

__all__ = [
    "TASK_ROWS",
    "WorkspaceGeometry",
    "rotation_from_rpy",
    "structure_matrices",
    "task_dynamics_mujoco",
]

#: rows of the spatial wrench (fx, fy, fz, mx, my, mz) that each task kind keeps
TASK_ROWS = {name: task.wrench_rows for name, task in TASKS.items()}
#: number of position coordinates spanned by the grid for each task kind
GRID_DIM = {name: task.dim for name, task in TASKS.items()}


def rotation_from_rpy(rx: float, ry: float, rz: float) -> np.ndarray:
    """R = Rz(rz)·Ry(ry)·Rx(rx), angles in degrees (rotations about the fixed world axes x, then
    y, then z), shape (3, 3)."""
    a, b, c = np.radians([rx, ry, rz])
    ca, sa, cb, sb, cc, sc = np.cos(a), np.sin(a), np.cos(b), np.sin(b), np.cos(c), np.sin(c)
    rot_x = np.array([[1.0, 0.0, 0.0], [0.0, ca, -sa], [0.0, sa, ca]])
    rot_y = np.array([[cb, 0.0, sb], [0.0, 1.0, 0.0], [-sb, 0.0, cb]])
    rot_z = np.array([[cc, -sc, 0.0], [sc, cc, 0.0], [0.0, 0.0, 1.0]])
    return rot_z @ rot_y @ rot_x


def _skew(v: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def _subtree(model: mujoco.MjModel, root: int) -> list[int]:
    out = []
    for body in range(model.nbody):
        b = body
        while b > 0 and b != root:
            b = int(model.body_parentid[b])
        if b == root:
            out.append(body)
    return out


@dataclass(frozen=True)
class WorkspaceGeometry:
    """What the workspace computation needs of a robot, read once from its model."""

    name: str
    task: str
    """a ``cablesim_task`` (:mod:`cablesim.tasks`)"""
    anchors: np.ndarray
    """A_i, world frame [m], shape (m, 3)"""
    attachments: np.ndarray
    """b_i, platform frame, relative to ``platform_center`` [m], shape (m, 3)"""
    home_rotation: np.ndarray
    """platform orientation at the ``home`` keyframe, shape (3, 3) (kept by translational
    platforms)"""
    mass: float
    """mass of the platform subtree [kg]"""
    com: np.ndarray
    """centre of mass relative to ``platform_center``, platform frame [m], shape (3,)"""
    inertia: np.ndarray
    """rotational inertia about the centre of mass, platform frame [kg·m²], shape (3, 3)"""
    gravity: np.ndarray
    """the model's gravity vector [m/s²], shape (3,)"""
    passive: bool
    """the platform is carried by passive joints: use :func:`task_dynamics_mujoco`"""
    swivel_rows: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))
    """0-based cables that leave over a swivel pulley at their anchor, shape (k,)"""
    swivel_frames: np.ndarray = field(default_factory=lambda: np.zeros((0, 3, 3)))
    """their pulley frames R_P (columns: the axes in the world), shape (k, 3, 3)"""
    swivel_radii: np.ndarray = field(default_factory=lambda: np.zeros(0))
    """their pulley radii r_p [m], shape (k,)"""

    @property
    def n_cables(self) -> int:
        return int(self.anchors.shape[0])

    @property
    def n_dof(self) -> int:
        return len(TASK_ROWS[self.task])

    @classmethod
    def from_robot(cls, robot: Robot) -> WorkspaceGeometry:
        """Read the geometry at the robot's ``home`` keyframe (resets the robot)."""
        robot.reset()
        model, data = robot.model, robot.data
        m = robot.n_cables
        anchors = np.array([data.site(f"anchor_{i}").xpos for i in range(1, m + 1)])
        center = data.site("platform_center").xpos.copy()
        rot = data.body("platform").xmat.reshape(3, 3).copy()
        attach = np.array([data.site(f"attachment_{i}").xpos for i in range(1, m + 1)])
        attachments = (attach - center) @ rot
        bodies = _subtree(model, model.body("platform").id)
        masses = model.body_mass[bodies]
        mass = float(masses.sum())
        com_world = (masses[:, None] * data.xipos[bodies]).sum(axis=0) / mass
        inertia = np.zeros((3, 3))
        for body, mb in zip(bodies, masses, strict=True):
            r_b = data.ximat[body].reshape(3, 3)
            r = data.xipos[body] - com_world
            inertia += r_b @ np.diag(model.body_inertia[body]) @ r_b.T
            inertia += mb * (float(r @ r) * np.eye(3) - np.outer(r, r))
        # swivel pulleys of a built robot: body swivel_<i>
        rows, frames, radii = swivel_pulleys(model, m)
        return cls(
            name=robot.name,
            task=robot.task,
            anchors=anchors,
            attachments=attachments,
            home_rotation=rot,
            mass=mass,
            com=rot.T @ (com_world - center),
            inertia=rot.T @ inertia @ rot,
            gravity=np.array(model.opt.gravity, dtype=float),
            passive=bool(robot.passive_joint_names()),
            swivel_rows=rows,
            swivel_frames=frames,
            swivel_radii=radii,
        )

    def platform_rotation(self, rpy_deg: np.ndarray) -> np.ndarray:
        """Platform rotation for an orientation slice (rx, ry, rz) [deg], shape (3, 3).

        Spatial: R(rx, ry, rz) (see :func:`rotation_from_rpy`) applied to the platform frame;
        planar: the yaw φ = rz about z (rx = ry = 0); translational: the home orientation.
        """
        rx, ry, rz = (float(v) for v in rpy_deg)
        if not TASKS[self.task].rotates:
            if rx or ry or rz:
                raise ValueError(f"{self.name}: a translational platform has no orientation")
            return self.home_rotation
        if self.task == "planar" and (rx or ry):
            raise ValueError(f"{self.name}: a planar platform only turns about z (rx = ry = 0)")
        return rotation_from_rpy(rx, ry, rz)

    def task_dynamics(self, rotation: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(M, g): task-space inertia, shape (n, n), and gravity wrench [N, N·m], shape (n,), of
        the free rigid platform at rest with orientation ``rotation`` (independent of position).

        With c = R·com: M = [[m I, −m[c]×], [m[c]×, I_c − m[c]×[c]×]] acting on (a, α) of
        ``platform_center``; g = [m g; c × m g]. Velocity-product terms vanish at rest.
        """
        if self.passive:
            raise ValueError(f"{self.name}: passive joints carry the platform; use MuJoCo")
        c = rotation @ self.com
        sc = _skew(c)
        ic = rotation @ self.inertia @ rotation.T
        m = self.mass
        full = np.block([[m * np.eye(3), -m * sc], [m * sc, ic - m * sc @ sc]])
        weight = m * self.gravity
        g_full = np.concatenate([weight, np.cross(c, weight)])
        rows = list(TASK_ROWS[self.task])
        return full[np.ix_(rows, rows)], g_full[rows]

    def task_coordinates(self, position: np.ndarray, rpy_deg: np.ndarray) -> np.ndarray:
        """The task position that ``Robot.set_task_state`` takes for a grid point."""
        if self.task == "planar":
            return np.array([position[0], position[1], np.radians(float(rpy_deg[2]))])
        return np.asarray(position[: TASKS[self.task].dim], dtype=float)


def structure_matrices(
    geometry: WorkspaceGeometry, positions: np.ndarray, rotation: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Structure matrices of many poses, vectorised.

    A cable over a swivel pulley pulls along its free segment, from B_i towards the pulley's
    exit point C_i (the closed form, :func:`cablesim.robots.swivel.swivel_exits`), not towards
    A_i; its length is the wrapped r_p β + l_f, as ``Robot.cable_lengths()`` gives it.

    Args:
        positions: ``platform_center`` positions [m], shape (N, 3) (z = 0 for planar robots).
        rotation: platform rotation, shape (3, 3) (one orientation for every pose) or (N, 3, 3).

    Returns:
        (W, lengths): W, shape (N, n, m), W t = wrench [N, N·m] about ``platform_center`` in the
        world frame; cable lengths [m], shape (N, m).
    """
    rb = np.einsum("...ij,mj->...mi", rotation, geometry.attachments)  # (m, 3) or (N, m, 3)
    rb = np.broadcast_to(rb, (positions.shape[0], *rb.shape[-2:]))
    d = geometry.anchors[None, :, :] - positions[:, None, :] - rb  # (N, m, 3)
    lengths = np.sqrt(np.einsum("pij,pij->pi", d, d))
    rows = geometry.swivel_rows
    if len(rows):
        points = positions[:, None, :] + rb[:, rows]
        exits, wrapped = swivel_exits(
            geometry.anchors[rows], geometry.swivel_frames, geometry.swivel_radii, points
        )
        d[:, rows] = exits - points
        lengths[:, rows] = wrapped
    with np.errstate(divide="ignore", invalid="ignore"):
        u = d / np.sqrt(np.einsum("pij,pij->pi", d, d))[..., None]
    task_rows = TASK_ROWS[geometry.task]
    n, m = len(task_rows), geometry.n_cables
    W = np.empty((positions.shape[0], n, m))
    for k, row in enumerate(task_rows):
        if row < 3:
            W[:, k, :] = u[:, :, row]
        else:  # moment (R b) × û, component row − 3
            i, j = ((1, 2), (2, 0), (0, 1))[row - 3]
            W[:, k, :] = rb[:, :, i] * u[:, :, j] - rb[:, :, j] * u[:, :, i]
    return W, lengths


def task_dynamics_mujoco(
    robot: Robot, task_position: np.ndarray, quaternion: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """(M, g) of the platform at one pose at rest, from MuJoCo's mass matrix and bias forces.

    The platform's DOFs q (every DOF but the winch spools) obey M_q q̈ + b = J_tᵀ W t, and the
    task acceleration is a = J_t q̈ (J_t: ``platform_center``'s task Jacobian), so
    W t = M a − g with M = (J_t M_q⁻¹ J_tᵀ)⁻¹ and g = −M J_t M_q⁻¹ b. The winch/pulley inertia
    reflected onto the cables (tendon armature) acts on the motors, not on the cable tension, so
    it is left out (and restored afterwards). The robot is left at the pose.

    Returns:
        M, shape (n, n) [kg, kg·m, kg·m²]; g, shape (n,) [N, N·m].
    """
    model, data = robot.model, robot.data
    armature = model.tendon_armature.copy()
    model.tendon_armature[:] = 0.0
    try:
        robot.set_task_state(task_position, orientation=quaternion)
    finally:
        model.tendon_armature[:] = armature
    winch_dofs = set()
    for j in range(model.njnt):
        if model.joint(j).name.startswith("winch_"):
            winch_dofs.add(int(model.jnt_dofadr[j]))
    dofs = np.array([d for d in range(model.nv) if d not in winch_dofs], dtype=int)
    full = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, data, full)
    mq = full[np.ix_(dofs, dofs)]
    jacp = np.zeros((3, model.nv))
    jacr = np.zeros((3, model.nv))
    mujoco.mj_jacSite(model, data, jacp, jacr, model.site("platform_center").id)
    jt = np.vstack([jacp, jacr])[list(TASK_ROWS[robot.task])][:, dofs]
    minv_jt = np.linalg.solve(mq, jt.T)
    lam = np.linalg.inv(jt @ minv_jt)
    g = -lam @ (minv_jt.T @ data.qfrc_bias[dofs])
    return lam, g
