"""The spool shared by the drives whose cables run from a slide ``winch_<i>`` (``elastic_winch``,
``slack_pulley``): the slide's position is the cable paid out s [m], the winch angle is
``gear_sign``·s/r and the unstretched cable length is L0 + s.

The laws are plain functions on floats or numpy arrays (elementwise); the compiled robot kernels
wrap them with ``numba.njit``, so both loops compute the same numbers.
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np

from cablesim.drives.base import Drive, DriveBinding

__all__ = ["SpoolDrive", "spool_angle", "spool_rest_length"]


def spool_angle(sign: float, radius: float, payout: np.ndarray) -> np.ndarray:
    """Winch angle [rad] (or rate [rad/s]) of a spool that paid out ``payout`` [m] (or pays out
    at ``payout`` [m/s]): sign·s/r, ``sign`` the motor gear's sign (+1: a positive angle pays
    out, paper 000; −1: it reels in, paper 001)."""
    return sign * payout / radius


def spool_rest_length(reference_length: np.ndarray, payout: np.ndarray) -> np.ndarray:
    """Unstretched cable length L2 = L0 + s [m] after a pay-out s [m]."""
    return reference_length + payout


class SpoolDrive(Drive):
    """A drive whose cables run from a spool slide ``winch_<i>`` (tendon path
    ``spool_<i> → anchor_<i> → attachment_<i>``)."""

    has_spool: ClassVar[bool] = True
    winch_reflected_on: ClassVar[str | None] = "joint"
    motor_kernel: ClassVar[Any] = "cablesim.compiled.drive_kernels:spool_state"

    def motor_angle(
        self, binding: DriveBinding, qpos: np.ndarray, length: np.ndarray
    ) -> np.ndarray:
        assert binding.radius is not None
        return spool_angle(self.gear_sign, binding.radius, qpos[binding.winch_qpos])

    def motor_rate(
        self, binding: DriveBinding, qvel: np.ndarray, length_rate: np.ndarray
    ) -> np.ndarray:
        assert binding.radius is not None
        return spool_angle(self.gear_sign, binding.radius, qvel[binding.winch_dof])

    def rest_length(
        self, binding: DriveBinding, qpos: np.ndarray, length: np.ndarray
    ) -> np.ndarray:
        assert binding.reference_length is not None
        return spool_rest_length(binding.reference_length, qpos[binding.winch_qpos])
