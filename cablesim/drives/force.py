"""``force`` (paper 002): force-controlled cables.

MJCF: motor ``cable_i`` on tendon ``cable_i`` with ``gear="-1"``, ``ctrlrange="0 Tmax"``: the
command is the cable tension [N], clipped to the actuator's range.
"""

from __future__ import annotations

from typing import Any, ClassVar

import mujoco
import numpy as np

from cablesim.drives.base import CableRates, Drive, DriveBinding

__all__ = ["Force", "tension_bounds", "tension_law"]


def tension_law(command: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """The commanded tension [N] clipped to [lower, upper] [N], as MuJoCo clips ``ctrl``
    (floats or arrays, elementwise; the compiled kernels wrap it with ``numba.njit``)."""
    return np.minimum(np.maximum(command, lower), upper)


def tension_bounds(model: mujoco.MjModel, actuators: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(lower, upper) [N], shape (m,) each: the force actuators' ``ctrlrange``, or ∓inf where
    ``ctrllimited`` is off (MuJoCo does not clip those)."""
    limited = model.actuator_ctrllimited[actuators].astype(bool)
    ranges = model.actuator_ctrlrange[actuators]
    return np.where(limited, ranges[:, 0], -np.inf), np.where(limited, ranges[:, 1], np.inf)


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
    tension_kernel: ClassVar[Any] = "cablesim.compiled.drive_kernels:force_tension"

    def kernel_params(
        self, model: mujoco.MjModel, data: mujoco.MjData, binding: DriveBinding
    ) -> tuple[Any, ...]:
        """(lower, upper) [N], shape (m,) each: :func:`tension_bounds`."""
        return tension_bounds(model, binding.actuators)

    def tension(
        self, model: mujoco.MjModel, data: mujoco.MjData, binding: DriveBinding, rates: CableRates
    ) -> np.ndarray:
        lower, upper = tension_bounds(model, binding.actuators)
        return tension_law(data.ctrl[binding.actuators], lower, upper)
