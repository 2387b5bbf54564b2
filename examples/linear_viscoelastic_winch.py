"""A cable drive of one's own: winches whose cables are linear Kelvin–Voigt elements
(``linear_viscoelastic_winch``), as one plug-in file (docs/extending.md, "Adding a drive").

The MJCF is an elastic winch robot's (docs/robot-conventions.md: spool slides ``winch_<i>``,
tendons ``cable_<i>`` = ``spool_<i> → anchor_<i> → attachment_<i>``, motors ``winch_<i>`` with
gear +1/r) except that each cable's spring length is a single value, ``stiffness="K"
springlength="d0+L0_i"`` (no dead band), with tendon damping c > 0 [N·s/m] and
``<text name="cablesim_drive" data="linear_viscoelastic_winch"/>``. MuJoCo's spring is then
two-sided and its damper linear, and the cable's tension is exactly

    T = K·(L_t − L_s) + c·L̇_t

with L_t, L̇_t MuJoCo's tendon length and rate and L_s the spring length. T is negative where
the cable is shorter than L_s or shortens fast: the cable then pushes (the run's diagnostics
count it as pushing), so the model suits pre-tensioned cables that stay taut. A dead band
``springlength="0 L"`` makes the tendon MuJoCo's pull-only cable instead, spring and damper
combined: that is the built-in ``elastic_winch`` drive, and this drive refuses it.

The same law, compiled (:func:`tension_kernel`, the drive's ``tension_kernel``), runs in the
compiled loop: the drive's ``kernel_params`` hands it the tendon ids and live views of MuJoCo's
arrays; the spool's motor angles and rest lengths come with :class:`SpoolDrive`'s kernel.

Use: ``cablesim run my_scenario.toml --plugin examples/linear_viscoelastic_winch.py`` (the
scenario's robot file names the drive), or
``cablesim.load_plugin("examples/linear_viscoelastic_winch.py")`` in Python.
"""

from __future__ import annotations

from typing import Any, ClassVar

import mujoco
import numba
import numpy as np

from cablesim.drives import (
    CableRates,
    DriveBinding,
    SpoolDrive,
    register_drive,
    tendon_spring_state,
)
from cablesim.exceptions import ModelError

Array = np.ndarray  # floats or arrays of one shape: the law is elementwise


def tension_law(K: Array, c: Array, L: Array, L_s: Array, L_dot: Array) -> Array:
    """T = K·(L − L_s) + c·L̇ [N]: stiffness K [N/m], damping c [N·s/m], tendon length L [m],
    spring length L_s [m], tendon rate L̇ [m/s]; negative where the cable pushes."""
    return K * (L - L_s) + c * L_dot


_law = numba.njit(tension_law)  # the same function, compiled: both loops compute one law


@numba.njit
def tension_kernel(rp, params, out):  # type: ignore[no-untyped-def]
    """The compiled loop's tension law: ``out`` [N], shape (m,), from ``params`` (see
    :meth:`LinearViscoelasticWinch.kernel_params`); ``rp``, the robot's kernel parameters, is
    not needed here."""
    ids, stiffness, damping, spring_length, length, rate = params
    for i in range(ids.shape[0]):
        t = ids[i]
        out[i] = _law(stiffness[t], damping[t], length[t], spring_length[t, 1], rate[t])


class LinearViscoelasticWinch(SpoolDrive):
    """Linear Kelvin–Voigt cables on winches that pay out with a positive torque."""

    name: ClassVar[str] = "linear_viscoelastic_winch"
    input_kind: ClassVar[str] = "motor_torque"  # controllers command winch torques [N·m]
    can_go_slack: ClassVar[bool] = False  # a cable shorter than L_s pushes: never slack
    elastic: ClassVar[bool] = True  # the cable_stiffness override applies
    gear_sign: ClassVar[float] = 1.0
    gear_form: ClassVar[str] = "positive (1/r)"
    positive_command: ClassVar[str] = "pays cable out"
    tension_kernel: ClassVar[Any] = tension_kernel  # the compiled loop's law

    def bind(self, model: mujoco.MjModel, robot: str, tendons: np.ndarray) -> DriveBinding:
        binding = super().bind(model, robot, tendons)  # actuators, spools, gears, metadata
        for i, tendon in enumerate(binding.tendons, start=1):
            low, high = model.tendon_lengthspring[tendon]
            if low != high:
                raise ModelError(
                    f'{robot}: cable_{i}: springlength="{low:.17g} {high:.17g}" is a dead '
                    "band (from 0: MuJoCo's pull-only cable, the elastic_winch drive); a "
                    "linear_viscoelastic_winch cable needs one spring length, "
                    f'springlength="{high:.17g}"'
                )
            if not model.tendon_damping[tendon] > 0.0:
                raise ModelError(
                    f"{robot}: cable_{i}: a linear_viscoelastic_winch cable needs tendon "
                    f"damping > 0 N·s/m, got {model.tendon_damping[tendon]:g}"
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
        # (K, c, L_t, L_s, L̇_t): MuJoCo's spring and damper parameters and tendon state
        return tension_law(*tendon_spring_state(model, data, binding.tendons))


register_drive(LinearViscoelasticWinch)
