"""``rigid_pulley`` (paper 001): inextensible cables on pulleys, tension derived.

MJCF: tendon ``cable_i`` = ``anchor_i → attachment_i`` with ``armature="J/r²"`` and
``damping="c/r²"`` (the pulley's inertia and friction reflected onto the cable, exact for a
massless inextensible cable); motor ``winch_i`` on the tendon with gear −1/r (it pulls). The
pulley angle is kinematic, β = (L0 − L)/r, and the tension is derived,
T = (τ − Jβ̈ − cβ̇)/r = τ/r + (J/r²) L̈ + (c/r²) L̇. This model cannot go slack: a negative T
means the command pushed.
"""

from __future__ import annotations

from typing import Any, ClassVar

import mujoco
import numpy as np

from cablesim.drives.base import CableBuild, CableRates, Drive, DriveBinding

__all__ = ["RigidPulley", "pulley_angle", "pulley_rate", "tension_law"]


def tension_law(
    torque: np.ndarray,
    radius: float,
    armature: np.ndarray,
    damping: np.ndarray,
    length_rate: np.ndarray,
    length_accel: np.ndarray,
) -> np.ndarray:
    """T = τ/r + a·L̈ + b·L̇ [N]: the tension of an inextensible cable pulled by a pulley of
    radius ``r`` [m] with motor torque ``τ`` [N·m], whose inertia and friction sit on the cable
    as armature ``a`` = J/r² [kg] and damping ``b`` = c/r² [N·s/m]; ``L̇``, ``L̈`` [m/s, m/s²]
    (floats or arrays; the compiled kernels wrap it with ``numba.njit``)."""
    return torque / radius + armature * length_accel + damping * length_rate


def pulley_angle(radius: float, reference_length: np.ndarray, length: np.ndarray) -> np.ndarray:
    """β = (L0 − L)/r [rad]: the pulley angle of a cable of length ``L`` [m] (positive reels
    in; zero at the reference length L0 [m])."""
    return (reference_length - length) / radius


def pulley_rate(radius: float, length_rate: np.ndarray) -> np.ndarray:
    """β̇ = −L̇/r [rad/s]."""
    return -length_rate / radius


class RigidPulley(Drive):
    """Pulley-driven inextensible cables whose tension is derived from the motion (paper 001)."""

    name: ClassVar[str] = "rigid_pulley"
    input_kind: ClassVar[str] = "motor_torque"
    can_go_slack: ClassVar[bool] = False
    winch_reflected_on: ClassVar[str | None] = "tendon"
    tension_needs_acceleration: ClassVar[bool] = True
    plant_family: ClassVar[str | None] = "inextensible"
    built_from: ClassVar[tuple[str, str] | None] = ("winch", "rigid")
    tension_kernel: ClassVar[Any] = "cablesim.compiled.drive_kernels:rigid_tension"
    motor_kernel: ClassVar[Any] = "cablesim.compiled.drive_kernels:pulley_state"

    def configure_tendon(self, tendon: mujoco.MjsTendon, cable: CableBuild) -> None:
        r = cable.radius
        assert r is not None and cable.inertia is not None
        # the pulley's inertia and friction reflected onto the cable
        tendon.armature = cable.inertia / r**2
        tendon.damping = [(cable.friction or 0.0) / r**2, 0.0, 0.0]

    def tension(
        self, model: mujoco.MjModel, data: mujoco.MjData, binding: DriveBinding, rates: CableRates
    ) -> np.ndarray:
        assert binding.radius is not None
        ids = binding.tendons
        length_rate, length_accel = rates()
        return tension_law(
            data.ctrl[binding.actuators],
            binding.radius,
            model.tendon_armature[ids],
            model.tendon_damping[ids],
            length_rate,
            length_accel,
        )

    def motor_angle(
        self, binding: DriveBinding, qpos: np.ndarray, length: np.ndarray
    ) -> np.ndarray:
        assert binding.radius is not None and binding.reference_length is not None
        return pulley_angle(binding.radius, binding.reference_length, length)

    def motor_rate(
        self, binding: DriveBinding, qvel: np.ndarray, length_rate: np.ndarray
    ) -> np.ndarray:
        assert binding.radius is not None
        return pulley_rate(binding.radius, length_rate)
