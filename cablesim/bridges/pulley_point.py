"""Any point-mass robot on pulley-driven cables, seen by the computed-torque law's model.

A ``planar_translational`` robot whose platform translates on the slides ``platform_x``,
``platform_y``, or a ``spatial_translational`` one (a suspended camera) on ``platform_x``,
``platform_y``, ``platform_z``, whose cables are massless and inextensible, each wound on a
pulley of radius r,
inertia J_i and viscous friction c_i (drive ``rigid_pulley`` or, while taut, ``slack_pulley``).
With the platform at X (its reference point ``platform_center``) and cable i running from the
anchor A_i to the attachment B_i = X + b_i, the unit vector u_i = (X + b_i − A_i)/L_i and the
pulley angle β_i = (L0_i − L_i)/r give, for pulley torques τ [N·m],

    T_i = τ_i/r + (J_i/r²) L̈_i + (c_i/r²) L̇_i,     L̈_i = u_i·Ẍ + (|Ẋ|² − L̇_i²)/L_i,
    M_p Ẍ + D_p Ẋ = −Σ u_i T_i + m g_task,

so that the control force S τ = −Uᵀ τ the law asks for is

    S τ = r [(M_p + Uᵀ diag(J/r²) U) Ẍ + Uᵀ((c/r²) L̇ + (J/r²) h) + D_p Ẋ − m g_task].

X has d = 2 (x, y) or 3 (x, y, z) coordinates; g_task is gravity along them. M_p = diag(m + a_x,
m + a_y[, m + a_z]): the mass that moves with the slides (the platform body and its subtree) plus
the slides' armature a; D_p the slides' damping. Only the platform's reference point
matters: the platform does not turn, so an offset attachment b_i is an anchor moved to A_i − b_i.

:func:`params_from_robot` reads all of this from the compiled model by name; the SCARA robot of
paper 001 has its own exact model (:mod:`cablesim.bridges.cddr_scara`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import mujoco
import numpy as np

from cablesim.evaluation import KernelChoice
from cablesim.exceptions import ModelError
from cablesim.tasks import PLANAR_TRANSLATIONAL, SPATIAL_TRANSLATIONAL

if TYPE_CHECKING:
    from cablesim.robot import Robot

__all__ = [
    "PulleyPlanarParams",
    "PulleyPointParams",
    "has_scara",
    "params_from_robot",
    "planar_params_from_robot",
    "point_dynamics_terms",
]

#: the drives this model describes: taut inextensible cables on pulleys (``Drive.plant_family``)
PULLEY_FAMILY = "inextensible"


@dataclass(frozen=True, eq=False)
class PulleyPointParams:
    """The computed-torque model of a point-mass pulley robot (module docstring).

    Shapes use n for the number of cables and d for the point's coordinates (2 or 3).
    """

    anchors: np.ndarray
    """effective anchors A_i − b_i [m], shape (n, d)"""
    mass: np.ndarray
    """M_p's diagonal [kg], shape (d,): moving mass plus slide armature along each axis"""
    damping: np.ndarray
    """D_p's diagonal [N·s/m], shape (d,): the slides' viscous damping"""
    gravity_force: np.ndarray
    """m g_task [N], shape (d,): the weight of the moving mass along the task axes"""
    J: np.ndarray
    """pulley inertias [kg·m²], shape (n,)"""
    c: np.ndarray
    """pulley viscous friction [N·m·s], shape (n,)"""
    r: float
    """pulley radius [m]"""
    tau_max: float
    """torque limit [N·m] (the smallest of the motors' symmetric ranges)"""
    reference_length: np.ndarray | None = None
    """L0 [m], shape (n,): the cable lengths at zero pulley angle, L = L0 − r β (what the pulley
    feedback of :class:`~cablesim.control.computed_torque.ComputedTorque` reads)"""

    @property
    def n_cables(self) -> int:
        return int(self.anchors.shape[0])

    @property
    def dim(self) -> int:
        """d: the point's coordinates, 2 (x, y) or 3 (x, y, z)."""
        return int(self.anchors.shape[1])

    terms_choice: KernelChoice = field(
        default_factory=lambda: KernelChoice("cached", _point_terms_kernel, "the point model"),
        init=False,
        repr=False,
    )
    """which of the compiled :func:`cablesim.compiled.computed_torque.point_terms` and
    :func:`point_dynamics_terms` :meth:`dynamics_terms` takes: the kernel only where numba's
    cache holds it (a Python-loop run does not wait for a compile; ``cablesim warmup`` compiles
    it for the next run, :meth:`KernelChoice.compile_on_use`)"""

    def dynamics_terms(
        self, X: np.ndarray, V: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(M_X [kg·m] (d, d), N_X [N·m] (d,), U (n, d), L [m] (n,)) at X [m], Ẋ [m/s]: the
        control force is S τ = M_X Ẍ + N_X. The compiled loop's own routine,
        :func:`cablesim.compiled.computed_torque.point_terms`, where :attr:`terms_choice` takes
        it, else its numpy twin :func:`point_dynamics_terms` (the same numbers to round-off)."""
        n, d = self.n_cables, self.dim
        f64 = np.ascontiguousarray
        model = (
            f64(self.anchors, dtype=np.float64),
            f64(np.broadcast_to(self.J, (n,)), dtype=np.float64),
            f64(np.broadcast_to(self.c, (n,)), dtype=np.float64),
            float(self.r),
            f64(self.mass, dtype=np.float64),
            f64(self.damping, dtype=np.float64),
            f64(self.gravity_force, dtype=np.float64),
            f64(X[:d], dtype=np.float64),
            f64(V[:d], dtype=np.float64),
        )
        out = (np.empty((d, d)), np.empty(d), np.empty((n, d)), np.empty(n))

        def numpy_terms(*arguments: Any) -> None:
            # the kernel's arguments: the model's, then the outputs to fill
            terms = point_dynamics_terms(*arguments[: len(model)])
            for target, value in zip(out, terms, strict=True):
                target[...] = value

        self.terms_choice.call(*model, *out, otherwise=numpy_terms)
        return out


def _point_terms_kernel() -> Any:
    """The compiled point-mass model (``cablesim.compiled.computed_torque.point_terms``)."""
    from cablesim.compiled.computed_torque import point_terms

    return point_terms


def point_dynamics_terms(
    anchors: np.ndarray,
    J: np.ndarray,
    c: np.ndarray,
    r: float,
    mass: np.ndarray,
    damping: np.ndarray,
    gravity_force: np.ndarray,
    X: np.ndarray,
    V: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The point-mass model (module docstring) in numpy: (M_X [kg·m] (d, d), N_X [N·m] (d,),
    U (n, d), L [m] (n,)) for the effective anchors (n, d) [m], pulley inertias J (n,)
    [kg·m²] and friction c (n,) [N·m·s], radius r [m], M_p's and D_p's diagonals (d,), m g_task
    (d,) [N], at X [m] and Ẋ [m/s] (d,). The twin of the compiled
    :func:`cablesim.compiled.computed_torque.point_terms`, for a run that does not wait for its
    compile.

    With L̇_i = u_i·Ẋ and h_i = (|Ẋ|² − L̇_i²)/L_i: M_X = r (M_p + Uᵀ diag(J/r²) U) and
    N_X = r (Uᵀ((c/r²) L̇ + (J/r²) h) + D_p Ẋ − m g_task)."""
    s = X - anchors
    L = np.sqrt(np.sum(s * s, axis=1))
    U = s / L[:, None]
    jr = J / r**2
    Ldot = U @ V
    per_cable = (c / r**2) * Ldot + jr * ((V @ V - Ldot * Ldot) / L)
    M = r * (np.diag(mass) + U.T @ (jr[:, None] * U))
    bias = r * (U.T @ per_cable + damping * V - gravity_force)
    return M, bias, U, L


@dataclass(frozen=True, eq=False)
class PulleyPlanarParams:
    """The computed-torque model of a planar (x, y, φ) pulley robot: a rigid platform turning
    about z on the slides ``platform_x``, ``platform_y`` and the hinge ``platform_yaw``, all at
    the platform's origin (its reference point and centre of mass). With ρ_i = R(φ) b_i,
    s_i = p + ρ_i − A_i, u_i = s_i/L_i, the cable Jacobian row is j_i = (u_x, u_y, ρ_i × u_i),
    L̈_i = j_i·Ẍ + h_i with h_i = −φ̇² u_i·ρ_i + (|ṡ_i|² − L̇_i²)/L_i, and the control force is

        S τ = −Jᵀ τ = r [(M_p + Jᵀ diag(J/r²) J) Ẍ + Jᵀ((c/r²) L̇ + (J/r²) h) + D_p Ẋ − G],

    M_p = diag(m + a_x, m + a_y, I_z + a_φ), D_p the joints' damping, G the in-plane weight.
    """

    anchors: np.ndarray
    """A_i [m], shape (n, 2)"""
    attachments: np.ndarray
    """b_i in the platform frame, from its origin [m], shape (n, 2)"""
    mass: np.ndarray
    """M_p's diagonal [kg, kg, kg·m²], shape (3,)"""
    damping: np.ndarray
    """D_p's diagonal [N·s/m, N·s/m, N·m·s], shape (3,)"""
    gravity_force: np.ndarray
    """G [N, N, N·m], shape (3,) (the centre of mass on the origin: no moment)"""
    J: np.ndarray
    """pulley inertias [kg·m²], shape (n,)"""
    c: np.ndarray
    """pulley viscous friction [N·m·s], shape (n,)"""
    r: float
    """pulley radius [m]"""
    tau_max: float
    """torque limit [N·m]"""

    @property
    def n_cables(self) -> int:
        return int(self.anchors.shape[0])

    def dynamics_terms(
        self, X: np.ndarray, V: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(M_X [kg·m, ...] (3, 3), N_X [N·m, ...] (3,), the cable Jacobian (n, 3), L̇ [m/s]
        (n,), h [m/s²] (n,)) at X = (x, y, φ), Ẋ: S τ = M_X Ẍ + N_X. Loop by loop, as the
        compiled kernel does."""
        n = self.n_cables
        r = self.r
        Jc = np.empty((n, 3))
        Ldot = np.empty(n)
        h = np.empty(n)
        M = np.zeros((3, 3))
        b = np.zeros(3)
        x, y, phi = float(X[0]), float(X[1]), float(X[2])
        vx, vy, w = float(V[0]), float(V[1]), float(V[2])
        cphi, sphi = np.cos(phi), np.sin(phi)
        for i in range(n):
            rx = cphi * self.attachments[i, 0] - sphi * self.attachments[i, 1]
            ry = sphi * self.attachments[i, 0] + cphi * self.attachments[i, 1]
            dx = x + rx - self.anchors[i, 0]
            dy = y + ry - self.anchors[i, 1]
            L = np.sqrt(dx * dx + dy * dy)
            ux, uy = dx / L, dy / L
            row = (ux, uy, rx * uy - ry * ux)
            Jc[i, 0], Jc[i, 1], Jc[i, 2] = row
            sx, sy = vx - w * ry, vy + w * rx
            Ldot[i] = ux * sx + uy * sy
            h[i] = -w * w * (ux * rx + uy * ry) + (sx * sx + sy * sy - Ldot[i] * Ldot[i]) / L
            jr = self.J[i] / r**2
            cr = self.c[i] / r**2
            per_cable = cr * Ldot[i] + jr * h[i]
            for a in range(3):
                b[a] += row[a] * per_cable
                for k in range(3):
                    M[a, k] += row[a] * row[k] * jr
        for a in range(3):
            M[a, a] += self.mass[a]
        M *= r
        b[0] = (b[0] + self.damping[0] * vx - self.gravity_force[0]) * r
        b[1] = (b[1] + self.damping[1] * vy - self.gravity_force[1]) * r
        b[2] = (b[2] + self.damping[2] * w - self.gravity_force[2]) * r
        return M, b, Jc, Ldot, h


def has_scara(robot: Robot) -> bool:
    """Whether ``robot`` carries the passive SCARA of paper 001 (joint ``scara_shoulder``)."""
    return mujoco.mj_name2id(robot.model, mujoco.mjtObj.mjOBJ_JOINT, "scara_shoulder") >= 0


def _numeric(model: mujoco.MjModel, name: str) -> np.ndarray:
    try:
        return np.array(model.numeric(name).data, dtype=float)
    except KeyError:
        raise ModelError(
            f"{name!r} missing: pulley drives need <numeric name={name!r}> "
            f"(docs/robot-conventions.md)"
        ) from None


_AXES = {"platform_x": (1, 0, 0), "platform_y": (0, 1, 0), "platform_z": (0, 0, 1)}
#: the point-mass tasks and their slides (joint name, world axis), from :mod:`cablesim.tasks`
POINT_SLIDES = {
    task.name: tuple((joint, _AXES[joint]) for joint, _ in task.platform_joints)
    for task in (PLANAR_TRANSLATIONAL, SPATIAL_TRANSLATIONAL)
}


def params_from_robot(robot: Robot) -> PulleyPointParams:
    """The point-mass model of ``robot`` read from ``robot.model`` by name (overrides included).

    Raises:
        ModelError: the robot is not a point-mass pulley robot (another drive or task, a
            platform on other joints, anchors off the world, attachments off the platform, motor
            gears other than −1/r or torque ranges that are not symmetric).
    """
    model = robot.model
    name = robot.name
    if robot.drive.plant_family != PULLEY_FAMILY or robot.task not in POINT_SLIDES:
        raise ModelError(
            f"{name}: the point-mass pulley model needs drive rigid_pulley or slack_pulley and "
            f"task {' or '.join(POINT_SLIDES)}, got {robot.drive} ({robot.task})"
        )
    slides = POINT_SLIDES[robot.task]
    d = len(slides)
    n = robot.n_cables
    platform = model.body("platform")
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    center = np.array(data.site("platform_center").xpos)
    anchors = np.empty((n, d))
    for i in range(1, n + 1):
        anchor = model.site(f"anchor_{i}")
        attach = model.site(f"attachment_{i}")
        if int(anchor.bodyid[0]) != 0:
            raise ModelError(f"{name}: anchor_{i} must sit on the world body")
        if int(attach.bodyid[0]) != int(platform.id):
            raise ModelError(f"{name}: attachment_{i} must sit on body 'platform'")
        b = np.array(data.site(f"attachment_{i}").xpos) - center
        anchors[i - 1] = np.array(data.site(f"anchor_{i}").xpos)[:d] - b[:d]

    # The slides: their armature and damping act on the platform's coordinates directly.
    mass = np.zeros(d)
    damping = np.zeros(d)
    moving = float(model.body_subtreemass[platform.id])
    for k, (joint_name, axis) in enumerate(slides):
        joint = model.joint(joint_name)
        if int(joint.type[0]) != int(mujoco.mjtJoint.mjJNT_SLIDE) or not np.allclose(
            data.xaxis[joint.id], axis, rtol=0.0, atol=1e-12
        ):
            raise ModelError(f"{name}: {joint_name} must be a slide along world {axis}")
        dof = int(joint.dofadr[0])
        mass[k] = moving + float(model.dof_armature[dof])
        damping[k] = float(model.dof_damping[dof])
    names = [joint for joint, _ in slides]
    for j in range(model.njnt):
        jname = model.joint(j).name
        if jname not in names and not jname.startswith("winch_"):
            raise ModelError(
                f"{name}: joint {jname!r} is not part of a point-mass pulley robot (its model "
                f"has the slides {', '.join(names)} and the winch_<i> spools only)"
            )
    gravity_force = moving * np.array(model.opt.gravity, dtype=float)[:d]

    r, J, c, tau_max = _pulleys(robot)
    return PulleyPointParams(
        anchors=anchors,
        mass=mass,
        damping=damping,
        gravity_force=gravity_force,
        J=J,
        c=c,
        r=r,
        tau_max=tau_max,
        reference_length=None
        if robot.reference_length is None
        else np.array(robot.reference_length, dtype=float),
    )


def _pulleys(robot: Robot) -> tuple[float, np.ndarray, np.ndarray, float]:
    """(r [m], J (n,) [kg·m²], c (n,) [N·m·s], τ_max [N·m]) of the robot's pulleys."""
    model, name, n = robot.model, robot.name, robot.n_cables
    r = float(_numeric(model, "cablesim_winch_radius")[0])
    armature, tdamping = robot.drive.winch_reflection(model, n)
    limits = []
    for i in range(1, n + 1):
        act = model.actuator(f"winch_{i}")
        if not np.isclose(float(act.gear[0]), -1.0 / r, rtol=1e-6, atol=0.0):
            raise ModelError(f"{name}: winch_{i}'s gear must be −1/r = {-1.0 / r}")
        lo, hi = (float(v) for v in act.ctrlrange)
        if not bool(act.ctrllimited[0]):
            lo, hi = -np.inf, np.inf
        if not np.isclose(lo, -hi, rtol=1e-6, atol=0.0):
            raise ModelError(f"{name}: winch_{i}'s torque range must be symmetric")
        limits.append(hi)
    return r, armature * r**2, tdamping * r**2, float(min(limits))


def planar_params_from_robot(robot: Robot) -> PulleyPlanarParams:
    """The planar model of ``robot`` read from ``robot.model`` by name (overrides included).

    Raises:
        ModelError: not a planar pulley robot this model describes (another drive or task, the
            platform's joints or centre of mass or ``platform_center`` off its origin, anchors
            off the world, attachments off the platform, other joints, motor gears other than
            −1/r or torque ranges that are not symmetric).
    """
    model = robot.model
    name = robot.name
    if robot.drive.plant_family != PULLEY_FAMILY or robot.task != "planar":
        raise ModelError(
            f"{name}: the planar pulley model needs drive rigid_pulley or slack_pulley and "
            f"task planar, got {robot.drive} ({robot.task})"
        )
    n = robot.n_cables
    platform = model.body("platform")
    pid = int(platform.id)
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    R = data.xmat[pid].reshape(3, 3)
    origin = np.array(data.xpos[pid])
    if np.max(np.abs(data.site("platform_center").xpos - origin)) > 1e-9:
        raise ModelError(f"{name}: platform_center must sit on the platform body's origin")
    if np.max(np.abs(model.body_ipos[pid])) > 1e-9 or float(model.body_subtreemass[pid]) != float(
        model.body_mass[pid]
    ):
        raise ModelError(
            f"{name}: the planar pulley model needs the platform's centre of mass on its "
            f"origin and no bodies carried by it"
        )
    anchors = np.empty((n, 2))
    attachments = np.empty((n, 2))
    for i in range(1, n + 1):
        if int(model.site(f"anchor_{i}").bodyid[0]) != 0:
            raise ModelError(f"{name}: anchor_{i} must sit on the world body")
        if int(model.site(f"attachment_{i}").bodyid[0]) != pid:
            raise ModelError(f"{name}: attachment_{i} must sit on body 'platform'")
        anchors[i - 1] = np.array(data.site(f"anchor_{i}").xpos)[:2]
        attachments[i - 1] = ((np.array(data.site(f"attachment_{i}").xpos) - origin) @ R)[:2]
    rot = np.zeros(9)
    mujoco.mju_quat2Mat(rot, model.body_iquat[pid])
    Rb = R @ rot.reshape(3, 3)
    izz = float((Rb @ np.diag(model.body_inertia[pid]) @ Rb.T)[2, 2])
    mass = np.zeros(3)
    damping = np.zeros(3)
    m = float(model.body_mass[pid])
    base = (m, m, izz)
    axes = (
        ("platform_x", mujoco.mjtJoint.mjJNT_SLIDE, (1, 0, 0)),
        ("platform_y", mujoco.mjtJoint.mjJNT_SLIDE, (0, 1, 0)),
        ("platform_yaw", mujoco.mjtJoint.mjJNT_HINGE, (0, 0, 1)),
    )
    for k, (joint_name, kind, axis) in enumerate(axes):
        joint = model.joint(joint_name)
        if (
            int(joint.type[0]) != int(kind)
            or int(joint.bodyid[0]) != pid
            or np.max(np.abs(joint.pos)) > 1e-9
            or not np.allclose(data.xaxis[joint.id], axis, rtol=0.0, atol=1e-12)
        ):
            raise ModelError(
                f"{name}: {joint_name} must act along/about world {axis} at the origin"
            )
        dof = int(joint.dofadr[0])
        mass[k] = base[k] + float(model.dof_armature[dof])
        damping[k] = float(model.dof_damping[dof])
    for j in range(model.njnt):
        jname = model.joint(j).name
        if jname not in ("platform_x", "platform_y", "platform_yaw") and not jname.startswith(
            "winch_"
        ):
            raise ModelError(f"{name}: joint {jname!r} is not part of a planar pulley robot")
    gravity_force = np.zeros(3)
    gravity_force[:2] = m * np.array(model.opt.gravity, dtype=float)[:2]
    r, J, c, tau_max = _pulleys(robot)
    return PulleyPlanarParams(
        anchors=anchors,
        attachments=attachments,
        mass=mass,
        damping=damping,
        gravity_force=gravity_force,
        J=J,
        c=c,
        r=r,
        tau_max=tau_max,
    )
