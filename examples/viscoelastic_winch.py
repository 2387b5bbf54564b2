"""A cable drive of one's own: elastic winches whose cables are also viscous
(``viscoelastic_winch``), as one plug-in file (docs/extending.md, "Adding a drive").

The MJCF is an elastic winch robot's (docs/robot-conventions.md: spool slides ``winch_<i>``,
tendons ``cable_<i>`` = ``spool_<i> → anchor_<i> → attachment_<i>`` with ``stiffness="K"
springlength="0 d0+L0_i"``, motors ``winch_<i>`` with gear +1/r) with tendon damping c > 0
[N·s/m] on every cable and ``<text name="cablesim_drive" data="viscoelastic_winch"/>``. The
cable is then a Kelvin–Voigt element, and its tension is

    T = K·max(0, L_t − L_spring) + c·L̇_t

with L_t, L̇_t MuJoCo's tendon length and rate. MuJoCo's tendon damping acts while a cable is
slack too (it then pushes, and T < 0 says so: the run's diagnostics count it as pushing), so the
model suits cables that stay taut.

The same law, compiled (:func:`tension_kernel`, the drive's ``tension_kernel``), runs in the
compiled loop: the drive's ``kernel_params`` hands it the tendon ids and live views of MuJoCo's
arrays; the spool's motor angles and rest lengths come with :class:`SpoolDrive`'s kernel.

Use: ``cablesim run my_scenario.toml --plugin examples/viscoelastic_winch.py`` (the scenario's
robot file names the drive), or ``cablesim.load_plugin("examples/viscoelastic_winch.py")`` in
Python.
"""

from __future__ import annotations

from typing import Any, ClassVar

import mujoco
import numba
import numpy as np

from cablesim.drives import CableRates, DriveBinding, SpoolDrive, register_drive
from cablesim.exceptions import ModelError


def tension_law(
    stiffness: np.ndarray,
    damping: np.ndarray,
    length: np.ndarray,
    spring_length: np.ndarray,
    length_rate: np.ndarray,
) -> np.ndarray:
    """T = K·max(0, L − L_spring) + c·L̇ [N], elementwise: stiffness K [N/m], damping c
    [N·s/m], tendon length L [m], spring length L_spring [m], tendon rate L̇ [m/s]."""
    return stiffness * np.maximum(length - spring_length, 0.0) + damping * length_rate


_law = numba.njit(tension_law)  # the same function, compiled: both loops compute one law


@numba.njit
def tension_kernel(rp, params, out):  # type: ignore[no-untyped-def]
    """The compiled loop's tension law: ``out`` [N], shape (m,), from ``params`` (see
    :meth:`ViscoelasticWinch.kernel_params`); ``rp``, the robot's kernel parameters, is not
    needed here."""
    ids, stiffness, damping, spring_length, length, rate = params
    for i in range(ids.shape[0]):
        t = ids[i]
        out[i] = _law(stiffness[t], damping[t], length[t], spring_length[t, 1], rate[t])


class ViscoelasticWinch(SpoolDrive):
    """Viscoelastic cables on winches that pay out with a positive torque."""

    name: ClassVar[str] = "viscoelastic_winch"
    input_kind: ClassVar[str] = "motor_torque"  # controllers command winch torques [N·m]
    can_go_slack: ClassVar[bool] = True
    elastic: ClassVar[bool] = True  # the cable_stiffness override applies
    gear_sign: ClassVar[float] = 1.0
    gear_form: ClassVar[str] = "positive (1/r)"
    positive_command: ClassVar[str] = "pays cable out"
    tension_kernel: ClassVar[Any] = tension_kernel  # the compiled loop's law

    def bind(self, model: mujoco.MjModel, robot: str, tendons: np.ndarray) -> DriveBinding:
        binding = super().bind(model, robot, tendons)  # actuators, spools, gears, metadata
        for i, tendon in enumerate(binding.tendons, start=1):
            if not model.tendon_damping[tendon] > 0.0:
                raise ModelError(
                    f"{robot}: a viscoelastic_winch cable needs tendon damping > 0 N·s/m; "
                    f"cable_{i} has {model.tendon_damping[tendon]:g}"
                )
        return binding

    def kernel_params(
        self, model: mujoco.MjModel, data: mujoco.MjData, binding: DriveBinding
    ) -> tuple[Any, ...]:
        """(tendon ids, K, c, spring lengths, L_t, L̇_t): the ids and views of the whole
        MuJoCo arrays (they alias its memory: the kernel sees each step's lengths and rates)."""
        return (
            np.asarray(binding.tendons, dtype=np.int64),
            model.tendon_stiffness,
            model.tendon_damping,
            model.tendon_lengthspring,
            data.ten_length,
            data.ten_velocity,
        )

    def tension(
        self, model: mujoco.MjModel, data: mujoco.MjData, binding: DriveBinding, rates: CableRates
    ) -> np.ndarray:
        ids = binding.tendons
        stiffness, damping = model.tendon_stiffness[ids], model.tendon_damping[ids]
        spring_length = model.tendon_lengthspring[ids, 1]  # the dead band's upper end [m]
        return tension_law(
            stiffness, damping, data.ten_length[ids], spring_length, data.ten_velocity[ids]
        )


register_drive(ViscoelasticWinch)
