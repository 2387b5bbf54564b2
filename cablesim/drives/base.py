"""What every cable drive provides: :class:`Drive` and the ids it reads, :class:`DriveBinding`.

A drive is the way a robot's motors move its cables (docs/robot-conventions.md, "Drives"): what
the MJCF must contain for it, how the cable tension follows from the MuJoCo state, how motor
angles map onto cable lengths, what a controller commands (tensions or motor torques) and
whether a cable can go slack. Each drive is one module of :mod:`cablesim.drives` holding one
:class:`Drive` subclass; the robot, the compiled loop, the dm_control physics, the workspace,
the replay and the robot builder ask it instead of comparing names.

A drive object is a string equal to its registered name (``robot.drive == "force"`` and
``f"{robot.drive}"`` read as before; logs and summaries carry the name), with the drive's
behaviour as attributes and methods.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, ClassVar

import mujoco
import numpy as np

from cablesim.exceptions import ModelError

__all__ = ["CableBuild", "CableRates", "Drive", "DriveBinding", "custom_numeric", "model_ids"]

#: ``rates() -> (L̇, L̈)`` [m/s, m/s²], shape (m,) each: the cables' length rate and acceleration
#: at the current state and command (after MuJoCo's acceleration stage)
CableRates = Callable[[], tuple[np.ndarray, np.ndarray]]

_EMPTY = np.zeros(0, dtype=int)


@dataclass(frozen=True)
class CableBuild:
    """What the robot builder knows of one cable when it writes its tendon
    (:meth:`Drive.configure_tendon`)."""

    rest: float
    """the tendon's length at zero pay-out (spools) or the cable's length at home [m]"""
    stiffness: float | None
    """the cable's axial stiffness K [N/m] (``None``: rigid)"""
    damping: float
    """the cable's damping [N·s/m]"""
    timestep: float
    """the physics step [s]"""
    radius: float | None
    """the winch's effective radius r [m] (``None``: no winch)"""
    inertia: float | None
    """the winch's inertia [kg·m²] (``None``: no winch)"""
    friction: float | None
    """the winch's viscous friction [N·m·s] (``None``: no winch)"""


@dataclass(frozen=True)
class DriveBinding:
    """The MuJoCo ids and constants a drive reads in one compiled model, in cable order
    (built by :meth:`Drive.bind`, which checks that they exist).

    Shapes: m cables; the spool and sensor arrays are empty where the drive has none.
    """

    tendons: np.ndarray
    """tendon ids of ``cable_<i>``, (m,)"""
    actuators: np.ndarray
    """actuator ids of the motors (``winch_<i>``) or force actuators (``cable_<i>``), (m,)"""
    winch_qpos: np.ndarray
    """qpos addresses of the spool slides ``winch_<i>`` [m of cable paid out], (m,) or (0,)"""
    winch_dof: np.ndarray
    """dof addresses of the spool slides, (m,) or (0,)"""
    limit_sensor_adr: np.ndarray
    """sensordata addresses of the ``cable_<i>_tension`` tendon-limit sensors, (m,) or (0,)"""
    radius: float | None
    """winch/pulley radius r [m] (``None``: no winch)"""
    reference_length: np.ndarray | None
    """L0 [m], (m,): the cable length at zero winch angle (``None``: no winch)"""


def model_ids(
    model: mujoco.MjModel, robot: str, kind: mujoco.mjtObj, names: list[str]
) -> np.ndarray:
    """Ids of the named elements of ``kind``, shape (len(names),).

    Raises:
        ModelError: ``"<robot>: missing <kind> '<name>'"`` for the first one missing.
    """
    out = []
    for n in names:
        i = mujoco.mj_name2id(model, kind, n)
        if i < 0:
            raise ModelError(f"{robot}: missing {kind.name[6:].lower()} {n!r}")
        out.append(i)
    return np.array(out, dtype=int)


def custom_numeric(model: mujoco.MjModel, name: str) -> np.ndarray | None:
    """The data of ``<numeric name=...>`` (a float array), or ``None`` where there is none."""
    try:
        return np.array(model.numeric(name).data, dtype=float)
    except KeyError:
        return None


class Drive(str):
    """A cable drive (a string equal to :attr:`name`).

    Subclasses set the class attributes and implement :meth:`tension`; a drive whose motor has
    an angle also implements :meth:`motor_state`. Register an instance with
    :func:`cablesim.drives.register_drive`.
    """

    name: ClassVar[str]
    """the registered name, the value of ``<text name="cablesim_drive">``"""
    input_kind: ClassVar[str]
    """what a controller commands: ``"cable_tension"`` [N] or ``"motor_torque"`` [N·m]"""
    can_go_slack: ClassVar[bool]
    """whether a cable of this drive can go slack in the model (tension ≥ 0 by construction)"""
    actuator_prefix: ClassVar[str] = "winch_"
    """the actuators' names: ``<prefix><i>`` (``winch_`` motors, ``cable_`` force actuators)"""
    has_winch: ClassVar[bool] = True
    """a winch or pulley of radius ``cablesim_winch_radius`` turns each cable (needs
    ``cablesim_winch_radius`` and ``cablesim_reference_length``)"""
    has_spool: ClassVar[bool] = False
    """each cable runs from a spool slide ``winch_<i>`` (a rest length to set, a pay-out)"""
    elastic: ClassVar[bool] = False
    """the cables are springs of stiffness K (the ``cable_stiffness`` override applies)"""
    winch_reflected_on: ClassVar[str | None] = None
    """where the winch's inertia and friction sit, reflected as I/r², D/r²: ``"tendon"``
    (armature, damping of ``cable_<i>``), ``"joint"`` (of the spool slide ``winch_<i>``) or
    ``None`` (no winch)"""
    tension_needs_acceleration: ClassVar[bool] = False
    """the tension depends on MuJoCo's acceleration stage under the command (constraint forces,
    accelerations), not only on positions and the command"""
    gear_sign: ClassVar[float] = -1.0
    """the sign of every motor's gear: +1 where a positive command pays cable out, −1 where it
    pulls"""
    gear_form: ClassVar[str] = "negative (-1/r)"
    """the gear as docs/robot-conventions.md writes it (for error messages)"""
    positive_command: ClassVar[str] = "pulls the cable"
    """what a positive command does (for error messages)"""
    plant_family: ClassVar[str | None] = None
    """which equations of the generic analytic plant (:mod:`cablesim.analytic.generic`)
    describe the drive: ``"tension"`` (the command is the tension), ``"inextensible"`` (taut
    inextensible cables on pulleys), ``"elastic_spool"`` (elastic cables from spool slides) or
    ``None`` (no analytic plant)"""
    built_from: ClassVar[tuple[str, str] | None] = None
    """(``drive.type``, cable ``model``) of a robot description (:mod:`cablesim.robots.spec`)
    that :mod:`cablesim.robots.build` builds with this drive; ``None``: the builder makes none"""
    tension_kernel: ClassVar[Any] = None
    """the tension law for the compiled loop: an ``@numba.njit`` function
    ``(rp, params, out) -> None`` that writes each cable's tension [N] into ``out``, shape (m),
    as :meth:`tension` gives it, or a ``"module:attribute"`` string naming one
    (:mod:`cablesim.compiled.drive_kernels` documents the arguments and holds the built-ins');
    ``None``: runs take the Python loop. It must be given by the class that defines
    :meth:`tension` (or a subclass of it): a subclass that changes the law without its kernel
    takes the Python loop"""
    motor_kernel: ClassVar[Any] = "cablesim.compiled.drive_kernels:no_motor_state"
    """the motor ↔ cable maps for the compiled loop: ``(rp, params, st) -> None`` writing the
    motor angles, rates and rest lengths of a kernel state as :meth:`motor_angle`,
    :meth:`motor_rate` and :meth:`rest_length` give them (here: no motor, the rest length is
    the length); given by the class that defines those three, like :attr:`tension_kernel`"""

    def __new__(cls) -> Drive:
        return super().__new__(cls, cls.name)

    def __repr__(self) -> str:
        return f"<drive {self.name}>"

    def __reduce__(self) -> tuple[type, tuple[()]]:
        return (type(self), ())

    # ------------------------------------------------------------------ the MJCF
    def bind(self, model: mujoco.MjModel, robot: str, tendons: np.ndarray) -> DriveBinding:
        """Check that ``model`` holds what this drive needs and gather its ids.

        Args:
            model: the compiled model.
            robot: the robot's name (for messages).
            tendons: tendon ids of ``cable_1 … cable_m``.

        Raises:
            ModelError: naming the missing element or the motor gear of the wrong sign.
        """
        m = len(tendons)
        actuators = model_ids(
            model, robot, mujoco.mjtObj.mjOBJ_ACTUATOR,
            [f"{self.actuator_prefix}{i}" for i in range(1, m + 1)],
        )  # fmt: skip
        winch_qpos = winch_dof = _EMPTY
        if self.has_spool:
            joints = model_ids(
                model, robot, mujoco.mjtObj.mjOBJ_JOINT, [f"winch_{i}" for i in range(1, m + 1)]
            )
            winch_qpos = model.jnt_qposadr[joints].astype(int)
            winch_dof = model.jnt_dofadr[joints].astype(int)
        self.check_gears(model, robot, actuators)
        radius_arr = custom_numeric(model, "cablesim_winch_radius")
        radius = float(radius_arr[0]) if radius_arr is not None and radius_arr.size else None
        ref = custom_numeric(model, "cablesim_reference_length")
        reference = ref if ref is not None and ref.size == m else None
        if self.has_winch and (radius is None or reference is None):
            raise ModelError(
                f"{robot}: drive {self.name} needs <numeric> cablesim_winch_radius and "
                f"cablesim_reference_length (shape ({m},))"
            )
        return DriveBinding(
            tendons=np.asarray(tendons, dtype=int),
            actuators=actuators,
            winch_qpos=winch_qpos,
            winch_dof=winch_dof,
            limit_sensor_adr=self.limit_sensors(model, robot, m),
            radius=radius,
            reference_length=reference,
        )

    def limit_sensors(self, model: mujoco.MjModel, robot: str, m: int) -> np.ndarray:
        """sensordata addresses of the tendon-limit sensors the tension reads (none here)."""
        return _EMPTY

    def check_gears(self, model: mujoco.MjModel, robot: str, actuators: np.ndarray) -> None:
        """Each motor's gear must have :attr:`gear_sign`, so that a positive command does
        :attr:`positive_command`.

        Raises:
            ModelError: naming the actuator whose gear has the wrong sign.
        """
        opposite = "reels it in" if self.gear_sign > 0 else "pushes it"
        for i in actuators:
            gear = float(model.actuator_gear[i, 0])
            if not gear * self.gear_sign > 0:
                actuator = model.actuator(int(i)).name
                raise ModelError(
                    f"{robot}: actuator {actuator!r} has gear {gear:g}, so a positive command "
                    f"{opposite}; a {self.name} motor's gear must be {self.gear_form}, so that "
                    f"a positive command {self.positive_command} (docs/robot-conventions.md)"
                )

    def kernel_params(
        self, model: mujoco.MjModel, data: mujoco.MjData, binding: DriveBinding
    ) -> tuple[Any, ...]:
        """The ``params`` tuple the drive's kernels read (arrays and numbers; views of
        ``model``'s and ``data``'s arrays where the kernels must see them change), built once
        per compiled run. Here: none."""
        return ()

    # ------------------------------------------------------------------ the cables
    def tension(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        binding: DriveBinding,
        rates: CableRates,
    ) -> np.ndarray:
        """The tension each cable carries at the current state and command [N], shape (m,)
        (after the acceleration stage where :attr:`tension_needs_acceleration`)."""
        raise NotImplementedError(f"drive {self.name} defines no tension")

    def motor_angle(
        self, binding: DriveBinding, qpos: np.ndarray, length: np.ndarray
    ) -> np.ndarray:
        """Motor angles [rad], shape (m,), from MuJoCo's ``qpos`` and the cable lengths [m],
        (m,); positive in the direction a positive command turns the motor. Here (no motor):
        empty."""
        return np.zeros(0)

    def motor_rate(
        self, binding: DriveBinding, qvel: np.ndarray, length_rate: np.ndarray
    ) -> np.ndarray:
        """Motor angular rates [rad/s], shape (m,), from MuJoCo's ``qvel`` and the cables'
        length rates [m/s], (m,). Here (no motor): empty."""
        return np.zeros(0)

    def rest_length(
        self, binding: DriveBinding, qpos: np.ndarray, length: np.ndarray
    ) -> np.ndarray:
        """Unstretched cable lengths L2 [m], shape (m,). Here (inextensible cables): the
        lengths themselves."""
        return length

    def winch_reflection(self, model: mujoco.MjModel, m: int) -> tuple[np.ndarray, np.ndarray]:
        """(armature I/r² [kg], damping D/r² [N·s/m]), shape (m,) each: the winches' inertia
        and friction as MuJoCo applies them, on the tendons ``cable_<i>`` or the spool slides
        ``winch_<i>`` (:attr:`winch_reflected_on`).

        Raises:
            ModelError: the drive has no winch.
        """
        if self.winch_reflected_on == "tendon":
            ids = [model.tendon(f"cable_{i}").id for i in range(1, m + 1)]
            return (
                np.asarray(model.tendon_armature, dtype=float)[ids],
                np.asarray(model.tendon_damping, dtype=float)[ids],
            )
        if self.winch_reflected_on == "joint":
            joints = [model.joint(f"winch_{i}") for i in range(1, m + 1)]
            return (
                np.array([float(j.armature[0]) for j in joints]),
                np.array([float(j.damping[0]) for j in joints]),
            )
        raise ModelError(f"{self.name} cables have no winch")

    # ------------------------------------------------------------------ building the MJCF
    def configure_tendon(self, tendon: mujoco.MjsTendon, cable: CableBuild) -> None:
        """Give the tendon ``cable_<i>`` what this drive needs (:mod:`cablesim.robots.build`).
        Here: nothing (an ideal cable)."""

    def add_motor(self, spec: mujoco.MjSpec, i: int, radius: float | None) -> mujoco.MjsActuator:
        """Add cable ``i``'s actuator ``<actuator_prefix><i>``: on the spool slide
        ``winch_<i>`` (:attr:`has_spool`) or on the tendon ``cable_<i>``, gear
        :attr:`gear_sign` (force actuators) or :attr:`gear_sign`/r (motors); the builder sets
        its control range."""
        on_spool = self.has_spool
        scale = 1.0 if self.input_kind == "cable_tension" else 1.0 / float(radius or 0.0)
        return spec.add_actuator(
            name=f"{self.actuator_prefix}{i}",
            trntype=mujoco.mjtTrn.mjTRN_JOINT if on_spool else mujoco.mjtTrn.mjTRN_TENDON,
            target=f"winch_{i}" if on_spool else f"cable_{i}",
            gear=[self.gear_sign * scale, 0, 0, 0, 0, 0],
        )

    def add_sensors(self, spec: mujoco.MjSpec, m: int) -> None:
        """Add the sensors :meth:`tension` reads (here: none)."""

    def command_at_rest(self, tension: np.ndarray, radius: float | None) -> np.ndarray:
        """The command that holds ``tension`` [N], (m,), with the motors at rest: motor torques
        [N·m] (r·T pulling, −r·T for a motor that pays out with positive torque) or the tensions
        themselves."""
        if self.input_kind == "cable_tension":
            return np.asarray(tension, dtype=float).copy()
        assert radius is not None
        return -self.gear_sign * radius * np.asarray(tension, dtype=float)
