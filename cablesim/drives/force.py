"""``force`` (paper 002): force-controlled cables.

MJCF: motor ``cable_i`` on tendon ``cable_i`` with ``gear="-1"``, ``ctrlrange="0 Tmax"``: the
command is the cable tension [N], clipped to the actuator's range.
"""

from __future__ import annotations

from typing import ClassVar

import mujoco
import numpy as np

from cablesim.drives.base import CableRates, Drive, DriveBinding

__all__ = ["Force", "tension_law"]


def tension_law(
    command: np.ndarray, lower: np.ndarray, upper: np.ndarray, limited: np.ndarray
) -> np.ndarray:
    """The commanded tension [N] clipped to [lower, upper] where ``limited`` (MuJoCo's
    ``ctrllimited``), as MuJoCo clips ``ctrl`` (floats or arrays; the compiled kernels wrap it
    with ``numba.njit``)."""
    return np.where(limited, np.minimum(np.maximum(command, lower), upper), command)


class Force(Drive):
    """Cables whose tension is commanded directly (paper 002)."""

    name: ClassVar[str] = "force"
    input_kind: ClassVar[str] = "cable_tension"
    can_go_slack: ClassVar[bool] = True
    actuator_prefix: ClassVar[str] = "cable_"
    has_winch: ClassVar[bool] = False
    gear_form: ClassVar[str] = "negative (-1)"
    plant_family: ClassVar[str | None] = "tension"
    built_from: ClassVar[tuple[str, str] | None] = ("force", "rigid")
    kernel_code: ClassVar[int | None] = 3

    def tension(
        self, model: mujoco.MjModel, data: mujoco.MjData, binding: DriveBinding, rates: CableRates
    ) -> np.ndarray:
        ids = binding.actuators
        return tension_law(
            data.ctrl[ids],
            model.actuator_ctrlrange[ids, 0],
            model.actuator_ctrlrange[ids, 1],
            model.actuator_ctrllimited[ids].astype(bool),
        )
