"""``elastic_winch`` (paper 000): elastic cables paid out by winches.

MJCF: tendon ``cable_i`` = ``spool_i → anchor_i → attachment_i`` with ``stiffness="K"
springlength="0 d0+L0_i"`` (a tension-only spring); the slide ``winch_i`` pays out s = r·q
metres; motor ``winch_i`` on the slide with gear +1/r (a positive torque pays out, paper 000
eq. 14). The unstretched length is L2 = L0 + r·q and the tension K·max(0, L1 − L2).
"""

from __future__ import annotations

from typing import Any, ClassVar

import mujoco
import numpy as np

from cablesim.drives.base import CableBuild, CableRates, DriveBinding
from cablesim.drives.spool import SpoolDrive

__all__ = ["ElasticWinch", "tension_law"]


def tension_law(stiffness: np.ndarray, length: np.ndarray, spring_length: np.ndarray) -> np.ndarray:
    """K·max(0, L − L_spring) [N]: the tension of a tension-only spring of stiffness ``K``
    [N/m] and length ``L`` [m] whose spring (dead-band upper) length is ``L_spring`` [m]
    (floats or arrays, elementwise; the compiled kernels wrap it with ``numba.njit``)."""
    return stiffness * np.maximum(length - spring_length, 0.0)


class ElasticWinch(SpoolDrive):
    """Elastic cables on winches that pay out with a positive torque (paper 000)."""

    name: ClassVar[str] = "elastic_winch"
    input_kind: ClassVar[str] = "motor_torque"
    can_go_slack: ClassVar[bool] = True
    elastic: ClassVar[bool] = True
    gear_sign: ClassVar[float] = 1.0
    gear_form: ClassVar[str] = "positive (1/r)"
    positive_command: ClassVar[str] = "pays cable out (paper 000 eq. 14)"
    plant_family: ClassVar[str | None] = "elastic_spool"
    built_from: ClassVar[tuple[str, str] | None] = ("winch", "elastic")
    tension_kernel: ClassVar[Any] = "cablesim.compiled.drive_kernels:elastic_tension"

    def configure_tendon(self, tendon: mujoco.MjsTendon, cable: CableBuild) -> None:
        tendon.stiffness = [float(cable.stiffness or 0.0), 0.0, 0.0]
        tendon.springlength = [0.0, cable.rest]  # tension only: no force below the rest length
        tendon.damping = [cable.damping, 0.0, 0.0]

    def tension(
        self, model: mujoco.MjModel, data: mujoco.MjData, binding: DriveBinding, rates: CableRates
    ) -> np.ndarray:
        ids = binding.tendons
        return tension_law(
            model.tendon_stiffness[ids], data.ten_length[ids], model.tendon_lengthspring[ids, 1]
        )
