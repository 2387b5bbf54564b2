"""The MuJoCo cable robot: loading with overrides, named accessors, stepping.

:class:`Robot` wraps an MJCF model that follows ``docs/robot-conventions.md``. It reads every
quantity through names (``robot.cable_length("cable_3")``), computes the cable Jacobian / structure
matrix from MuJoCo's tendon Jacobian, and steps the physics with the command held for a control
period.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any, Protocol

import mujoco
import numpy as np

from cablesim.assets import resolve_robot
from cablesim.drives import Drive, DriveBinding, drive_names, find_drive, model_ids
from cablesim.drives.base import custom_numeric as _custom_numeric
from cablesim.exceptions import ModelError, SimulationDiverged
from cablesim.state import RobotState
from cablesim.tasks import TASKS, TaskKind

__all__ = [
    "TASK_DOF",
    "Overrides",
    "RateGroup",
    "Robot",
    "StepHook",
    "cable_rates_accel",
    "rate_groups",
]

#: ``cablesim_task`` → task DOF n (:mod:`cablesim.tasks`)
TASK_DOF = {name: task.n_dof for name, task in TASKS.items()}
INTEGRATORS = {
    "euler": mujoco.mjtIntegrator.mjINT_EULER,
    "rk4": mujoco.mjtIntegrator.mjINT_RK4,
    "implicit": mujoco.mjtIntegrator.mjINT_IMPLICIT,
    "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
}
_INTEGRATOR_NAMES = {v: k for k, v in INTEGRATORS.items()}

# Newton iterations of the position-level inverse kinematics used by ``set_task_state`` converge
# quadratically; 1e-14 m is a few ulps of metre-sized coordinates, so finite differences of
# poses set this way stay accurate.
_IK_TOLERANCE = 1e-14
_IK_MAX_ITER = 50


_JOINT_TYPES = {
    "slide": mujoco.mjtJoint.mjJNT_SLIDE,
    "hinge": mujoco.mjtJoint.mjJNT_HINGE,
    "free": mujoco.mjtJoint.mjJNT_FREE,
}
#: joints docs/robot-conventions.md names for each task's platform: name → MuJoCo joint type
_PLATFORM_JOINTS = {
    name: {joint: _JOINT_TYPES[kind] for joint, kind in task.platform_joints}
    for name, task in TASKS.items()
    if task.joints_required
}


def _check_platform_joints(spec: mujoco.MjSpec, name: str) -> None:
    """The platform joints the task needs (:attr:`cablesim.tasks.TaskKind.platform_joints`:
    ``planar``: x, y slides and the yaw hinge; ``spatial``: a free joint;
    ``spatial_translational``: x, y, z slides), by name and type; checked before compiling, so
    that a keyframe sized for the missing joint does not hide the cause.

    Raises:
        ModelError: naming the missing or mistyped joint and the fix.
    """
    task = _spec_text(spec, "cablesim_task") or ""
    joints = {j.name: mujoco.mjtJoint(j.type) for j in spec.joints}
    for joint, kind in _PLATFORM_JOINTS.get(task, {}).items():
        if joint not in joints:
            raise ModelError(
                f"{name}: a {task} task needs a joint named {joint!r} on body 'platform' "
                f"({', '.join(_PLATFORM_JOINTS[task])}; see docs/robot-conventions.md)"
            )
        if joints[joint] != kind:
            raise ModelError(
                f"{name}: joint {joint!r} must be a {kind.name[6:].lower()} joint, got "
                f"{joints[joint].name[6:].lower()}"
            )


#: cables sharing one attachment point: (attachment site, its body, cable indices, their anchor
#: sites)
RateGroup = tuple[int, int, np.ndarray, np.ndarray]


def rate_groups(
    model: mujoco.MjModel, attachments: np.ndarray, anchors: np.ndarray
) -> list[RateGroup]:
    """The cables grouped by attachment point, for :func:`cable_rates_accel`: cables whose
    attachment sites coincide (same body, same local position: all four on the SCARA share one
    point) share one point Jacobian and its derivative. ``attachments``, ``anchors``: site ids
    in cable order, shape (m,)."""
    groups: dict[tuple[int, tuple[float, ...]], list[int]] = {}
    for k, b in enumerate(attachments):
        key = (int(model.site_bodyid[b]), tuple(float(x) for x in model.site_pos[b]))
        groups.setdefault(key, []).append(k)
    return [
        (
            int(attachments[ks[0]]),
            body,
            np.array(ks, dtype=int),
            np.asarray(anchors)[np.array(ks, dtype=int)],
        )
        for (body, _), ks in groups.items()
    ]


def cable_rates_accel(
    model: mujoco.MjModel,
    data: mujoco.MjData,
    groups: list[RateGroup],
    m: int,
    jacp: np.ndarray,
    jacp_dot: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """L̇ and L̈ [m/s, m/s²], shape (m,), of straight cables from the attachment points'
    velocity and acceleration (after MuJoCo's acceleration stage): L̇ = ŝ·v,
    L̈ = ŝ·a + (|v|² − (ŝ·v)²)/L. ``jacp``, ``jacp_dot``: C-contiguous work arrays (3, nv)."""
    ldot = np.empty(m)
    lddot = np.empty(m)
    qvel, qacc, xpos = data.qvel, data.qacc, data.site_xpos
    jac, jac_dot = mujoco.mj_jac, mujoco.mj_jacDot
    # only the translational Jacobians: MuJoCo skips the rotational rows when given None
    for site, body, cables, anchors in groups:
        point = xpos[site]
        jac(model, data, jacp, None, point, body)
        jac_dot(model, data, jacp_dot, None, point, body)
        v = jacp @ qvel
        a = jacp @ qacc + jacp_dot @ qvel
        d = point - xpos[anchors]  # (k, 3)
        length = np.sqrt(np.einsum("ij,ij->i", d, d))
        s = d / length[:, None]
        sv = s @ v
        ldot[cables] = sv
        lddot[cables] = s @ a + (v @ v - sv * sv) / length
    return ldot, lddot


class StepHook(Protocol):
    """Something applied before every physics step (for example the cable-inertia model)."""

    def apply(self, model: mujoco.MjModel, data: mujoco.MjData) -> None: ...


@dataclass
class Overrides:
    """Parameter overrides applied to the MJCF (through MjSpec) without editing files.

    ``None`` keeps the file's value.
    """

    gravity: bool | None = None
    """gravity on (the file's vector, or −z if the file has none) or off"""
    payload_mass: float | None = None
    """mass of the ``platform`` body [kg] (its rotational inertia is kept)"""
    cable_stiffness: float | None = None
    """axial stiffness K of every elastic cable [N/m]"""
    winch_inertia: float | None = None
    """winch/pulley rotational inertia [kg·m²] (reflected onto the cable as I/r²)"""
    winch_damping: float | None = None
    """winch/pulley viscous friction [N·m·s] (reflected onto the cable as D/r²)"""
    tension_max: float | None = None
    """upper limit of force-controlled cable actuators [N]"""
    cable_inertia: bool | None = None
    """rod model of the cables' inertia (robots with ``cablesim_cable_density``)"""
    cable_weight: bool | None = None
    """weight of the cables (with the rod model)"""
    timestep: float | None = None
    """physics timestep [s]"""
    integrator: str | None = None
    """``"RK4"``, ``"Euler"``, ``"implicit"`` or ``"implicitfast"``"""

    @classmethod
    def from_dict(cls, values: dict[str, Any] | None) -> Overrides:
        """Build from a plain mapping; unknown keys raise ``ValueError`` naming them."""
        values = dict(values or {})
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(values) - known)
        if unknown:
            raise ValueError(f"unknown override(s) {unknown}; known: {sorted(known)}")
        return cls(**values)


def mujoco_message(err: Exception) -> str:
    """MuJoCo's error text on one line, whole: its lines (the element and the line number of an
    XML error come on the second) joined with "; "."""
    lines = [line.strip() for line in str(err).strip().splitlines() if line.strip()]
    return "; ".join(lines) or "bad MJCF"


def _custom_text(model: mujoco.MjModel, name: str) -> str | None:
    tid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_TEXT, name)
    if tid < 0:
        return None
    adr, size = int(model.text_adr[tid]), int(model.text_size[tid])
    raw = bytes(model.text_data[adr : adr + size])
    return raw.split(b"\0", 1)[0].decode().strip()


def _spec_numeric(spec: mujoco.MjSpec, name: str) -> np.ndarray | None:
    for numeric in spec.numerics:
        if numeric.name == name:
            return np.array(numeric.data, dtype=float)
    return None


def _set_spec_numeric(spec: mujoco.MjSpec, name: str, values: Sequence[float]) -> None:
    for numeric in spec.numerics:
        if numeric.name == name:
            numeric.data = list(values)
            return


def _spec_text(spec: mujoco.MjSpec, name: str) -> str | None:
    for text in spec.texts:
        if text.name == name:
            return str(text.data).strip()
    return None


def _cable_count(spec: mujoco.MjSpec) -> int:
    names = {t.name for t in spec.tendons}
    m = 0
    while f"cable_{m + 1}" in names:
        m += 1
    return m


def apply_overrides(spec: mujoco.MjSpec, overrides: Overrides) -> None:
    """Edit ``spec`` in place according to ``overrides``.

    Raises:
        ModelError: an override does not apply to this robot (e.g. stiffness of rigid cables).
    """
    name = _spec_text(spec, "cablesim_drive")
    drive = find_drive(name)  # None: Robot() reports the unknown drive
    m = _cable_count(spec)
    cables = [spec.tendon(f"cable_{i}") for i in range(1, m + 1)]
    radius_arr = _spec_numeric(spec, "cablesim_winch_radius")
    radius = float(radius_arr[0]) if radius_arr is not None and radius_arr.size else None

    if overrides.gravity is not None:
        if overrides.gravity:
            if not np.any(np.asarray(spec.option.gravity)):
                spec.option.gravity = [0.0, 0.0, -9.81]
        else:
            spec.option.gravity = [0.0, 0.0, 0.0]
    if overrides.payload_mass is not None:
        if not overrides.payload_mass > 0:
            raise ModelError(f"payload_mass must be > 0 kg, got {overrides.payload_mass}")
        body = spec.body("platform")
        body.mass = float(overrides.payload_mass)
        body.explicitinertial = True
    if overrides.cable_stiffness is not None:
        if drive is None or not drive.elastic:
            raise ModelError(f"cable_stiffness applies to elastic cables, this robot's are {name}")
        if not overrides.cable_stiffness > 0:
            raise ModelError(f"cable_stiffness must be > 0 N/m, got {overrides.cable_stiffness}")
        for tendon in cables:
            tendon.stiffness = [float(overrides.cable_stiffness), 0.0, 0.0]
    for value, field_name, key in (
        (overrides.winch_inertia, "winch_inertia", "cablesim_winch_inertia"),
        (overrides.winch_damping, "winch_damping", "cablesim_winch_damping"),
    ):
        if value is None:
            continue
        if drive is None or drive.winch_reflected_on is None or radius is None:
            raise ModelError(f"{field_name} applies to winch/pulley drives, not {name}")
        if value < 0:
            raise ModelError(f"{field_name} must be >= 0, got {value}")
        reflected = float(value) / radius**2
        if drive.winch_reflected_on == "tendon":
            for tendon in cables:
                if field_name == "winch_inertia":
                    tendon.armature = reflected
                else:
                    tendon.damping = [reflected, 0.0, 0.0]
        else:
            for i in range(1, m + 1):
                joint = spec.joint(f"winch_{i}")
                if field_name == "winch_inertia":
                    joint.armature = reflected
                else:
                    joint.damping = [reflected, 0.0, 0.0]
        _set_spec_numeric(spec, key, [float(value)])
    if overrides.tension_max is not None:
        if drive is None or drive.input_kind != "cable_tension":
            raise ModelError(f"tension_max applies to force-controlled cables, not {name}")
        if not overrides.tension_max > 0:
            raise ModelError(f"tension_max must be > 0 N, got {overrides.tension_max}")
        for i in range(1, m + 1):
            act = spec.actuator(f"cable_{i}")
            act.ctrlrange = [0.0, float(overrides.tension_max)]
    if overrides.timestep is not None:
        if not overrides.timestep > 0:
            raise ModelError(f"timestep must be > 0 s, got {overrides.timestep}")
        spec.option.timestep = float(overrides.timestep)
    if overrides.integrator is not None:
        key = overrides.integrator.lower()
        if key not in INTEGRATORS:
            raise ModelError(
                f"unknown integrator {overrides.integrator!r}; choose one of RK4, Euler, "
                "implicit, implicitfast"
            )
        spec.option.integrator = INTEGRATORS[key]


class Robot:
    """A cable robot simulated by MuJoCo.

    Args:
        spec: the model specification (already carrying any overrides).
        name: the robot's name (used in logs).
        cable_inertia: attach the rod model of the cables' inertia (robots whose MJCF declares
            ``cablesim_cable_density``); ``None`` = on where declared.
        cable_weight: include the cables' weight in the rod model.

    Use :meth:`load` to build one from a name or a path.
    """

    def __init__(
        self,
        spec: mujoco.MjSpec,
        name: str = "robot",
        cable_inertia: bool | None = None,
        cable_weight: bool | None = None,
        source: Path | None = None,
    ) -> None:
        self.name = name
        self.spec = spec
        self.source = source
        self.overrides = Overrides()
        _check_platform_joints(spec, name)
        self.model: mujoco.MjModel = spec.compile()
        self.data = mujoco.MjData(self.model)
        model = self.model

        drive_name = _custom_text(model, "cablesim_drive")
        task = _custom_text(model, "cablesim_task")
        drive = find_drive(drive_name)
        if drive is None:
            raise ModelError(
                f"{name}: <custom><text name='cablesim_drive'> must be one of "
                f"{drive_names()} (registered drives), got {drive_name!r} (add a drive with "
                "register_drive or --plugin FILE.py)"
            )
        if task not in TASK_DOF:
            raise ModelError(
                f"{name}: <custom><text name='cablesim_task'> must be one of {tuple(TASK_DOF)}, "
                f"got {task!r}"
            )
        self.drive: Drive = drive
        """the cable drive (:mod:`cablesim.drives`), a string equal to its name"""
        self.task: str = task
        self.task_kind: TaskKind = TASKS[task]
        """the task kind (:mod:`cablesim.tasks`): coordinates, shapes, wrench rows"""
        self.n_dof = self.task_kind.n_dof

        m = 0
        while True:
            try:
                model.tendon(f"cable_{m + 1}")
            except KeyError:
                break
            m += 1
        if m == 0:
            raise ModelError(f"{name}: no tendon named cable_1 (see docs/robot-conventions.md)")
        self.n_cables = m
        self.cable_names: tuple[str, ...] = tuple(f"cable_{i}" for i in range(1, m + 1))
        self._cable_index = {n: k for k, n in enumerate(self.cable_names)}

        def ids(kind: mujoco.mjtObj, names: Sequence[str]) -> np.ndarray:
            return model_ids(model, name, kind, list(names))

        self._tendon_ids = ids(mujoco.mjtObj.mjOBJ_TENDON, self.cable_names)
        self._anchor_ids = ids(mujoco.mjtObj.mjOBJ_SITE, [f"anchor_{i}" for i in range(1, m + 1)])
        self._attach_ids = ids(
            mujoco.mjtObj.mjOBJ_SITE, [f"attachment_{i}" for i in range(1, m + 1)]
        )
        self._platform_body = int(ids(mujoco.mjtObj.mjOBJ_BODY, ["platform"])[0])
        self._center_site = int(ids(mujoco.mjtObj.mjOBJ_SITE, ["platform_center"])[0])

        # what the drive needs of the MJCF (actuators, spools, sensors, winch metadata)
        binding = drive.bind(model, name, self._tendon_ids)
        self._binding = binding
        self.winch_radius = binding.radius
        self.reference_length = binding.reference_length
        self._actuator_ids = binding.actuators
        self._winch_qpos = binding.winch_qpos
        self._winch_dof = binding.winch_dof
        self._limit_sensor_adr = binding.limit_sensor_adr
        winch_dofs = [int(d) for d in binding.winch_dof]

        # platform DOFs: every DOF that is not a winch spool
        self._platform_dofs = np.array(
            [d for d in range(model.nv) if d not in set(winch_dofs)], dtype=int
        )
        self._passive_joints = [
            model.joint(j).name
            for j in range(model.njnt)
            if model.joint(j).name.startswith("scara_")
        ]
        self._passive_qpos = np.array(
            [model.jnt_qposadr[model.joint(n).id] for n in self._passive_joints], dtype=int
        )
        self._passive_dof = np.array(
            [model.jnt_dofadr[model.joint(n).id] for n in self._passive_joints], dtype=int
        )

        # preallocated work arrays
        self._ten_J = np.zeros((model.ntendon, model.nv))
        self._tendon_rows_platform = np.ix_(self._tendon_ids, self._platform_dofs)
        # [jacp; jacr] of the platform centre; jacp, jacr are contiguous views that MuJoCo fills
        self._jac6 = np.zeros((6, model.nv))
        self._jacp = self._jac6[:3]
        self._jacr = self._jac6[3:]
        task_rows = list(self.task_kind.wrench_rows)
        self._task_rows_cols = np.ix_(np.array(task_rows, dtype=int), self._platform_dofs)
        self._jacp_dot = np.zeros((3, model.nv))
        self._jacr_dot = np.zeros((3, model.nv))
        self._tension_now = np.zeros(m)
        self._rate_groups = rate_groups(model, self._attach_ids, self._anchor_ids)

        self.hooks: list[StepHook] = []
        density = _custom_numeric(model, "cablesim_cable_density")
        want_inertia = cable_inertia if cable_inertia is not None else density is not None
        if want_inertia:
            if density is None:
                raise ModelError(f"{name}: cable_inertia needs <numeric> cablesim_cable_density")
            from cablesim.cable_inertia import CableInertia

            self.hooks.append(
                CableInertia(model, density=float(density[0]), include_weight=bool(cable_weight))
            )
        elif cable_weight:
            raise ModelError(f"{name}: cable_weight needs the cable inertia model (cable_inertia)")
        # swivel pulleys (mocap bodies swivel_<i> of a built robot) turn with the platform
        from cablesim.robots.swivel import SwivelHook

        swivels = SwivelHook.from_model(model)
        self._swivel_lengths = None
        if swivels is not None:
            self.hooks.insert(0, swivels)
            self._swivel_lengths = swivels.length_reader(model, self._tendon_ids)
        self.cable_inertia = bool(want_inertia)

        self._fresh = False
        self._acc_fresh = False
        self.applied_tensions = np.zeros(m)
        self.reset()
        self._check_task_rank()

    def _check_task_rank(self) -> None:
        """The platform's joints must move every task coordinate (full row rank of the task
        Jacobian at the initial pose); otherwise the cable Jacobian is singular.

        Raises:
            ModelError: naming the task and its joints.
        """
        jt = self._task_jacobian()
        rank = int(np.linalg.matrix_rank(jt)) if jt.size else 0
        if rank < jt.shape[0]:
            joints = [
                self.model.joint(j).name or f"#{j}"
                for j in range(self.model.njnt)
                if int(self.model.jnt_dofadr[j]) in set(self._platform_dofs.tolist())
            ]
            raise ModelError(
                f"{self.name}: the platform's joints {joints} move only {rank} of the "
                f"{jt.shape[0]} coordinates of a {self.task} task at the initial pose "
                "(see docs/robot-conventions.md for the joints each task needs)"
            )

    # ------------------------------------------------------------------ construction
    @classmethod
    def load(
        cls,
        name_or_path: str | os.PathLike[str],
        overrides: Overrides | dict[str, Any] | None = None,
        scene: bool = True,
    ) -> Robot:
        """Load a shipped robot by name (``"kntu_cdrpm"``) or any MJCF path, applying overrides.

        Raises:
            RobotNotFound: unknown name or missing file.
            ModelError: the model breaks the conventions or an override does not apply.
        """
        path = resolve_robot(name_or_path, scene=scene)
        if not isinstance(overrides, Overrides):
            overrides = Overrides.from_dict(overrides)
        try:
            spec = mujoco.MjSpec.from_file(str(path))
        except ValueError as exc:  # MuJoCo's parse errors
            raise ModelError(f"{path}: {mujoco_message(exc)}") from None
        name = path.stem if path.stem not in ("scene",) else path.parent.name
        if path.stem.startswith("scene_"):
            name = f"{path.parent.name}_{path.stem[len('scene_') :]}"
        try:
            apply_overrides(spec, overrides)
            robot = cls(
                spec,
                name=name,
                cable_inertia=overrides.cable_inertia,
                cable_weight=overrides.cable_weight,
                source=path,
            )
        except ModelError as err:
            raise ModelError(f"{path}: {err}") from None  # name the file the robot came from
        except ValueError as err:  # MuJoCo's compiler (a keyframe of the wrong size, ...)
            raise ModelError(f"{path}: {mujoco_message(err)}") from None
        robot.overrides = overrides
        return robot

    def to_xml(self) -> str:
        """The MJCF as run (overrides applied); ``MjModel.from_xml_string`` loads it alone.

        For a robot loaded from a file the text is the source with its includes inlined and the
        overrides written in at full precision, so it compiles to the same numbers as :attr:`model`
        (MuJoCo's own XML writer, used otherwise, keeps 6 significant digits).
        """
        if self.source is not None:
            from cablesim.mjcf_text import model_xml

            return model_xml(
                self.source, self.overrides, self.drive, self.n_cables, self.winch_radius
            )
        return str(self.spec.to_xml())

    # ------------------------------------------------------------------ state handling
    @property
    def timestep(self) -> float:
        """Physics timestep [s]."""
        return float(self.model.opt.timestep)

    @property
    def integrator(self) -> str:
        """Integrator name (``"rk4"``, ``"euler"``, ``"implicit"``, ``"implicitfast"``)."""
        return _INTEGRATOR_NAMES[mujoco.mjtIntegrator(self.model.opt.integrator)]

    @property
    def time(self) -> float:
        """Simulation time [s]."""
        return float(self.data.time)

    def reset(self, keyframe: str | None = "home") -> None:
        """Reset to a keyframe (default ``home``; ``None`` or no ``home`` = the model's qpos0)."""
        mujoco.mj_resetData(self.model, self.data)
        if keyframe is not None:
            kid = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_KEY, keyframe)
            if kid >= 0:
                mujoco.mj_resetDataKeyframe(self.model, self.data, kid)
            elif keyframe != "home":
                raise ModelError(f"{self.name}: no keyframe named {keyframe!r}")
        self.forward()

    def forward(self) -> None:
        """Recompute every derived quantity at the current state and command (``mj_forward``)."""
        for hook in self.hooks:
            hook.apply(self.model, self.data)
        mujoco.mj_forward(self.model, self.data)
        self._fresh = True
        self._acc_fresh = True
        self._update_tension_now()
        self.applied_tensions = self._tension_now.copy()

    def _refresh_kinematics(self) -> None:
        # positions and velocities of the current state (everything that does not depend on ctrl).
        # Step hooks run first: the cable-inertia masses they set enter the inertia computed here.
        if not self._fresh:
            for hook in self.hooks:
                hook.apply(self.model, self.data)
            mujoco.mj_step1(self.model, self.data)
            self._fresh = True

    def _ensure_acceleration(self) -> None:
        # the acceleration stage at the current state and command; the first stage of the next
        # physics step reuses it, so reading acceleration-dependent quantities costs nothing extra
        if self._acc_fresh:
            return
        self._refresh_kinematics()
        model, data = self.model, self.data
        mujoco.mj_fwdActuation(model, data)
        mujoco.mj_fwdAcceleration(model, data)
        mujoco.mj_fwdConstraint(model, data)
        mujoco.mj_sensorAcc(model, data)
        mujoco.mj_checkAcc(model, data)
        self._acc_fresh = True
        self._update_tension_now()

    # ------------------------------------------------------------------ stepping
    def set_command(self, command: Sequence[float] | np.ndarray) -> None:
        """Set the actuator command: motor torques [N·m] or cable tensions [N], shape (m,)."""
        self.data.ctrl[self._actuator_ids] = command
        self._acc_fresh = False

    def step(self, command: Sequence[float] | np.ndarray | None = None, nstep: int = 1) -> None:
        """Advance ``nstep`` physics steps with ``command`` held (zero-order hold).

        After the call, :attr:`applied_tensions` holds the cable tensions at the start of the period
        under ``command`` (for rigid cables they depend on the acceleration the command causes).

        Raises:
            SimulationDiverged: the state became non-finite.
        """
        if command is not None:
            self.set_command(command)
        model, data = self.model, self.data
        integrator = model.opt.integrator
        if integrator == mujoco.mjtIntegrator.mjINT_RK4:
            advance = self._rk4
        elif integrator == mujoco.mjtIntegrator.mjINT_EULER:
            advance = mujoco.mj_Euler
        else:
            advance = mujoco.mj_implicit
        hooks = self.hooks
        self._ensure_acceleration()
        self.applied_tensions = self._tension_now.copy()
        advance(model, data)
        # later substeps: mj_step's two stages with the step hooks between them; the tensions
        # are only reported for the period's start, so they are not recomputed here
        for _ in range(nstep - 1):
            for hook in hooks:
                hook.apply(model, data)
            mujoco.mj_step1(model, data)
            mujoco.mj_fwdActuation(model, data)
            mujoco.mj_fwdAcceleration(model, data)
            mujoco.mj_fwdConstraint(model, data)
            mujoco.mj_sensorAcc(model, data)
            mujoco.mj_checkAcc(model, data)
            advance(model, data)
        self._fresh = False
        self._acc_fresh = False
        self._refresh_kinematics()
        if not (np.isfinite(data.qpos).all() and np.isfinite(data.qvel).all()):
            raise SimulationDiverged(f"{self.name}: non-finite state at t = {data.time:.6f} s")

    @staticmethod
    def _rk4(model: mujoco.MjModel, data: mujoco.MjData) -> None:
        mujoco.mj_RungeKutta(model, data, 4)

    def warning_counts(self) -> dict[str, int]:
        """MuJoCo warnings raised so far, by kind (only kinds that occurred)."""
        out = {}
        for i in range(int(mujoco.mjtWarning.mjNWARNING)):
            n = int(self.data.warning[i].number)
            if n:
                out[mujoco.mjtWarning(i).name[7:].lower()] = n
        return out

    # ------------------------------------------------------------------ named accessors
    def _cable(self, name: str) -> int:
        try:
            return self._cable_index[name]
        except KeyError:
            raise KeyError(f"no cable {name!r}; cables are {self.cable_names}") from None

    def cable_lengths(self) -> np.ndarray:
        """Geometric (stretched) cable lengths L1 = |B_i − A_i| [m], shape (m,)."""
        d = self.data.site_xpos[self._attach_ids] - self.data.site_xpos[self._anchor_ids]
        lengths = np.sqrt(np.einsum("ij,ij->i", d, d))
        if self._swivel_lengths is not None:  # cables wrapped over swivel pulleys
            self._swivel_lengths(self.data, lengths)
        return lengths

    def cable_length(self, name: str) -> float:
        """Geometric length L1 of one cable [m]."""
        return float(self.cable_lengths()[self._cable(name)])

    def cable_velocities(self) -> np.ndarray:
        """dL1/dt [m/s], shape (m,)."""
        return self.jacobian() @ self.task_velocity()

    def winch_payouts(self) -> np.ndarray:
        """Spool pay-out s [m] of spool drives (elastic_winch, slack_pulley), shape (m,)."""
        if not self.drive.has_spool:
            raise ModelError(f"{self.name}: {self.drive} cables have no spool")
        return self.data.qpos[self._winch_qpos].copy()

    def cable_rest_lengths(self) -> np.ndarray:
        """Unstretched lengths L2 [m], shape (m,): L0 + pay-out for spools, L1 for rigid cables."""
        return self.drive.rest_length(self._binding, self.data.qpos, self.cable_lengths())

    def cable_rest_length(self, name: str) -> float:
        """Unstretched length L2 of one cable [m]."""
        return float(self.cable_rest_lengths()[self._cable(name)])

    def _update_tension_now(self) -> None:
        self._tension_now[:] = self.drive.tension(
            self.model, self.data, self._binding, self._cable_rates_accel
        )

    def _cable_rates_accel(self) -> tuple[np.ndarray, np.ndarray]:
        """L̇ and L̈ [m/s, m/s²], shape (m,), of straight cables (:func:`cable_rates_accel`)."""
        return cable_rates_accel(
            self.model, self.data, self._rate_groups, self.n_cables, self._jacp, self._jacp_dot
        )

    def cable_tensions(self) -> np.ndarray:
        """Tension each cable carries at the current state under the current command [N], (m,).

        Elastic cables: K·max(0, L1 − L2). Force-controlled: the actuator force. Slack-capable
        pulleys: the tendon-limit force. Rigid cables: T = (τ − Jβ̈ − cβ̇)/r.
        """
        if self.drive.tension_needs_acceleration:
            self._ensure_acceleration()
        else:
            self._update_tension_now()
        return self._tension_now.copy()

    def cable_tension(self, name: str) -> float:
        """Tension of one cable [N]."""
        return float(self.cable_tensions()[self._cable(name)])

    def winch_angles(self) -> np.ndarray:
        """Winch/pulley angles [rad], shape (m,).

        elastic_winch (paper 000): q with L2 = L0 + r·q (positive pays out).
        rigid_pulley / slack_pulley (paper 001): β with L = L0 − r·β (positive reels in).
        """
        self._need_radius()
        return self.drive.motor_angle(self._binding, self.data.qpos, self.cable_lengths())

    def winch_velocities(self) -> np.ndarray:
        """Winch/pulley angular velocities [rad/s], shape (m,) (sign as :meth:`winch_angles`)."""
        self._need_radius()
        return self.drive.motor_rate(self._binding, self.data.qvel, self.cable_velocities())

    def _need_radius(self) -> float:
        if self.winch_radius is None:
            raise ModelError(f"{self.name}: force-controlled cables have no winch")
        return self.winch_radius

    def motor_commands(self) -> np.ndarray:
        """The command applied: motor torques [N·m] or cable tensions [N], shape (m,)."""
        return self.data.ctrl[self._actuator_ids].copy()

    def passive_joint_names(self) -> list[str]:
        """Names of the passive joints (SCARA), in order."""
        return list(self._passive_joints)

    def passive_joint_angles(self) -> np.ndarray:
        """Passive joint angles [rad] (MuJoCo's relative angles), in :meth:`passive_joint_names`
        order."""
        return self.data.qpos[self._passive_qpos].copy()

    def passive_joint_velocities(self) -> np.ndarray:
        """Passive joint rates [rad/s]."""
        return self.data.qvel[self._passive_dof].copy()

    def platform_position(self) -> np.ndarray:
        """Platform reference point (site ``platform_center``) [m], shape (3,)."""
        return self.data.site_xpos[self._center_site].copy()

    def platform_quaternion(self) -> np.ndarray:
        """Platform orientation [w, x, y, z], shape (4,); identity for translational robots."""
        if not self.task_kind.rotates:
            return np.array([1.0, 0.0, 0.0, 0.0])
        return self.data.xquat[self._platform_body].copy()

    def _platform_jacobian(self) -> tuple[np.ndarray, np.ndarray]:
        mujoco.mj_jacSite(self.model, self.data, self._jacp, self._jacr, self._center_site)
        return self._jacp, self._jacr

    def platform_linear_velocity(self) -> np.ndarray:
        """Velocity of ``platform_center`` in the world frame [m/s], shape (3,)."""
        jacp, _ = self._platform_jacobian()
        return jacp @ self.data.qvel

    def platform_angular_velocity(self) -> np.ndarray:
        """Platform angular velocity, world frame [rad/s], shape (3,) (zero if translational)."""
        if not self.task_kind.rotates:
            return np.zeros(3)
        _, jacr = self._platform_jacobian()
        return jacr @ self.data.qvel

    def _task_jacobian(self) -> np.ndarray:
        """Task velocity per platform DOF rate, shape (n, n_platform_dofs)."""
        jacp, jacr = self._platform_jacobian()
        cols = self._platform_dofs
        if self.task == "planar":
            return np.vstack([jacp[:2, cols], jacr[2:3, cols]])
        if self.task == "planar_translational":
            return jacp[:2, cols]
        if self.task == "spatial_translational":
            return jacp[:, cols]
        return np.vstack([jacp[:, cols], jacr[:, cols]])

    def task_position(self) -> np.ndarray:
        """Task coordinates: planar (x, y, φ); planar translational (x, y); spatial and spatial
        translational (x, y, z) (:meth:`cablesim.tasks.TaskKind.task_position`)."""
        return self.task_kind.task_position(
            self.platform_position(), self.data.xquat[self._platform_body]
        )

    def task_velocity(self) -> np.ndarray:
        """Task velocity: planar (ẋ, ẏ, φ̇); translational (ẋ, ẏ) or (ẋ, ẏ, ż); spatial (v, ω)
        world, (6,)."""
        return self._task_jacobian() @ self.data.qvel[self._platform_dofs]

    def jacobian(self) -> np.ndarray:
        """Cable Jacobian J, shape (m, n): dL1/dt = J · task_velocity (from MuJoCo's ten_J)."""
        return self._jacobian_from(self._task_jacobian())

    def structure_matrix(self) -> np.ndarray:
        """Structure matrix W = −Jᵀ, shape (n, m): platform wrench [N, N·m] per unit tension."""
        return -self.jacobian().T

    def _jacobian_from(self, jt: np.ndarray) -> np.ndarray:
        model, data = self.model, self.data
        mujoco.mju_sparse2dense(
            self._ten_J, data.ten_J, model.ten_J_rownnz, model.ten_J_rowadr, model.ten_J_colind
        )
        jq = self._ten_J[self._tendon_rows_platform]
        rows, cols = jt.shape
        if rows == cols:
            return np.linalg.solve(jt.T, jq.T).T
        # More platform DOFs than task coordinates (the SCARA: two arm joints and the end
        # effector's free rotation, jt of shape (2, 3) and full row rank): J = jq·jt⁺ with
        # jt⁺ = jtᵀ(jt jtᵀ)⁻¹, the same minimum-norm mapping as the SVD pseudo-inverse.
        gram = jt @ jt.T
        if rows == 2:
            # closed-form inverse of the symmetric 2×2 Gram matrix
            g00, g01, g11 = float(gram[0, 0]), float(gram[0, 1]), float(gram[1, 1])
            det = g00 * g11 - g01 * g01
            inv = np.array([[g11, -g01], [-g01, g00]]) / det
            return (jq @ jt.T) @ inv
        return np.linalg.solve(gram, jt @ jq.T).T

    @property
    def binding(self) -> DriveBinding:
        """The MuJoCo ids and constants the drive reads in this model (:meth:`Drive.bind`)."""
        return self._binding

    def kernel_ids(self) -> dict[str, Any]:
        """The MuJoCo ids and addresses a compiled kernel reads, by name (copies; int64 arrays):
        ``tendons``, ``anchors``, ``attachments`` (site ids), ``center_site``,
        ``platform_body``, ``platform_dofs``, ``winch_qpos``, ``winch_dof`` (spool drives; empty
        otherwise), ``limit_sensor_adr`` (slack_pulley; empty otherwise), ``actuators``,
        ``passive_qpos``, ``passive_dof`` and ``rate_groups`` ((attachment site, its body, the
        cables sharing it) per attachment point)."""

        def ints(values: Any) -> np.ndarray:
            return np.array(values, dtype=np.int64).reshape(-1)

        return {
            "tendons": ints(self._tendon_ids),
            "anchors": ints(self._anchor_ids),
            "attachments": ints(self._attach_ids),
            "center_site": int(self._center_site),
            "platform_body": int(self._platform_body),
            "platform_dofs": ints(self._platform_dofs),
            "winch_qpos": ints(self._winch_qpos),
            "winch_dof": ints(self._winch_dof),
            "limit_sensor_adr": ints(self._limit_sensor_adr),
            "actuators": ints(self._actuator_ids),
            "passive_qpos": ints(self._passive_qpos),
            "passive_dof": ints(self._passive_dof),
            "rate_groups": [
                (int(site), int(body), ints(cables)) for site, body, cables, _ in self._rate_groups
            ],
        }

    def state(self, tension: bool = True) -> RobotState:
        """Snapshot of the current state (every quantity computed once).

        Args:
            tension: ``False`` skips the cable tensions where they need the acceleration stage
                (rigid and slack-capable pulleys: the costliest part of the snapshot, which the
                next :meth:`step` redoes under its new command anyway); ``tension`` is then NaN,
                shape (m,). A control loop that logs :attr:`applied_tensions` passes ``False``.
                Elastic and force-controlled cables always carry their tensions.
        """
        data = self.data
        qvel = data.qvel
        mujoco.mj_jacSite(self.model, data, self._jacp, self._jacr, self._center_site)
        if self.task == "planar_translational":
            # (this gather is Fortran-ordered: numpy's matrix product, hence its rounding, follows
            # the layout, and the other accessors use the same expression)
            jt = self._jacp[:2, self._platform_dofs]
        else:
            # rows of [jacp; jacr] and columns of the platform DOFs in one precomputed gather,
            # laid out as np.vstack lays them
            jt = self._jac6[self._task_rows_cols]
        task_velocity = jt @ qvel[self._platform_dofs]
        jacobian = self._jacobian_from(jt)
        cable_velocity = jacobian @ task_velocity
        d = data.site_xpos[self._attach_ids] - data.site_xpos[self._anchor_ids]
        lengths = np.sqrt(np.einsum("ij,ij->i", d, d))
        if self._swivel_lengths is not None:  # cables wrapped over swivel pulleys
            self._swivel_lengths(self.data, lengths)
        drive, binding = self.drive, self._binding
        motor_angle = drive.motor_angle(binding, data.qpos, lengths)
        motor_velocity = drive.motor_rate(binding, qvel, cable_velocity)
        rest = drive.rest_length(binding, data.qpos, lengths)
        position = data.site_xpos[self._center_site].copy()
        task_position = self.task_kind.task_position(position, data.xquat[self._platform_body])
        if not self.task_kind.rotates:
            orientation = np.array([1.0, 0.0, 0.0, 0.0])
            angular_velocity = np.zeros(3)
        else:
            orientation = data.xquat[self._platform_body].copy()
            angular_velocity = self._jacr @ qvel
        return RobotState(
            t=float(data.time),
            task_position=task_position,
            task_velocity=task_velocity,
            position=position,
            orientation=orientation,
            linear_velocity=self._jacp @ qvel,
            angular_velocity=angular_velocity,
            cable_length=lengths,
            cable_velocity=cable_velocity,
            cable_rest_length=rest,
            tension=self.cable_tensions()
            if tension or not drive.tension_needs_acceleration
            else np.full(self.n_cables, np.nan),
            motor_angle=motor_angle,
            motor_velocity=motor_velocity,
            passive_joint_angle=data.qpos[self._passive_qpos],
            passive_joint_velocity=qvel[self._passive_dof],
            jacobian=jacobian,
        )

    # ------------------------------------------------------------------ setting state
    def set_task_state(
        self,
        position: Sequence[float] | np.ndarray,
        velocity: Sequence[float] | np.ndarray | None = None,
        orientation: Sequence[float] | np.ndarray | None = None,
    ) -> None:
        """Place the platform at task ``position`` (and ``orientation`` [w,x,y,z] for spatial
        robots) with task ``velocity``; passive joints follow by inverse kinematics. Winches are
        unchanged."""
        model, data = self.model, self.data
        target = np.asarray(position, dtype=float)
        size = self.task_kind.position_size
        if target.shape != (size,):
            raise ValueError(f"{self.name}: task position must have shape ({size},)")
        if self.task_kind.free_rotation:
            adr = model.jnt_qposadr[model.joint("platform_free").id]
            data.qpos[adr : adr + 3] = target
            if orientation is not None:
                q = np.asarray(orientation, dtype=float)
                data.qpos[adr + 3 : adr + 7] = q / np.linalg.norm(q)
            mujoco.mj_kinematics(model, data)
            # platform_center may sit off the body origin: correct the translation once
            data.qpos[adr : adr + 3] += target - data.site_xpos[self._center_site]
        else:
            for _ in range(_IK_MAX_ITER):
                mujoco.mj_kinematics(model, data)
                mujoco.mj_comPos(model, data)
                err = target - self.task_position()
                if self.task == "planar":
                    err[2] = (err[2] + np.pi) % (2 * np.pi) - np.pi
                if np.max(np.abs(err)) < _IK_TOLERANCE:
                    break
                jt = self._task_jacobian()
                dq = np.linalg.lstsq(jt, err, rcond=None)[0]
                qpos_step = np.zeros(model.nv)
                qpos_step[self._platform_dofs] = dq
                mujoco.mj_integratePos(model, data.qpos, qpos_step, 1.0)
            else:
                raise ValueError(f"{self.name}: task position {target} is not reachable")
        data.qvel[self._platform_dofs] = 0.0
        if velocity is not None:
            mujoco.mj_kinematics(model, data)
            mujoco.mj_comPos(model, data)
            jt = self._task_jacobian()
            data.qvel[self._platform_dofs] = np.linalg.lstsq(
                jt, np.asarray(velocity, dtype=float), rcond=None
            )[0]
        self.forward()

    def set_rest_lengths(self, rest_lengths: Sequence[float] | np.ndarray) -> None:
        """Set the spools so the unstretched lengths are ``rest_lengths`` [m], shape (m,)."""
        if not self.drive.has_spool:
            raise ModelError(f"{self.name}: {self.drive} cables have no rest length to set")
        assert self.reference_length is not None
        self.data.qpos[self._winch_qpos] = np.asarray(rest_lengths, float) - self.reference_length
        self.forward()

    def set_winch_velocities(self, velocities: Sequence[float] | np.ndarray) -> None:
        """Set spool winch angular velocities [rad/s] (sign as :meth:`winch_angles`)."""
        if not self.drive.has_spool:
            raise ModelError(f"{self.name}: {self.drive} cables have no spool velocity to set")
        r = self._need_radius()
        sign = self.drive.gear_sign
        self.data.qvel[self._winch_dof] = sign * r * np.asarray(velocities, dtype=float)
        self.forward()
