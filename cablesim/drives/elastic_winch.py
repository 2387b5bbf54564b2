"""``elastic_winch`` (paper 000): elastic cables paid out by winches.

MJCF: tendon ``cable_i`` = ``spool_i → anchor_i → attachment_i`` with ``stiffness="K"
springlength="0 d0+L0_i"`` (a tension-only spring); the slide ``winch_i`` pays out s = r·q
metres; motor ``winch_i`` on the slide with gear +1/r (a positive torque pays out, paper 000
eq. 14). The unstretched length is L2 = L0 + r·q. With tendon damping c the tendon is a MuJoCo
*cable* (springlength ``"0 L"``, MuJoCo ≥ 4.1): spring and damper combine into one pull-only
tension (:func:`tension_law`), which is what MuJoCo applies.
"""

from __future__ import annotations

from typing import Any, ClassVar

import mujoco
import numpy as np

from cablesim.drives.base import CableBuild, CableRates, DriveBinding
from cablesim.drives.spool import SpoolDrive
from cablesim.drives.tendon_spring import tendon_spring_state

__all__ = ["ElasticWinch", "tension_law"]

#: floor of the root √(S² + q D²) [N] in :func:`tension_law`: reached only where S = D = 0
_TINY = 1e-300


def tension_law(
    stiffness: np.ndarray,
    damping: np.ndarray,
    length: np.ndarray,
    spring_length: np.ndarray,
    length_rate: np.ndarray,
) -> np.ndarray:
    """The tension [N] of a MuJoCo cable (a spatial tendon with springlength ``"0 L"``): stiffness
    K [N/m], damping c [N·s/m], length L [m] and rate L̇ [m/s] of the tendon, spring length L [m]
    (floats or arrays, elementwise; the compiled kernels wrap it with ``numba.njit``).

    MuJoCo combines the spring S = K·max(0, L − L_spring) and the damper D = c·L̇ into a pull-only
    tension (MuJoCo's documentation, "Cables"): T = 0 where S ≤ 0, else T = S (1 + D/√(S² + D²))
    for D ≤ 0 and T = S (1 + 2D/√(4S² + D²)) = S (1 + D/√(S² + D²/4)) for D > 0. It is S + D
    for |D| ≪ S (less D³/(2S²), D³/(8S²)), never negative, at most 3S, and S where c = 0.
    """
    spring = stiffness * np.maximum(length - spring_length, 0.0)
    damper = damping * length_rate
    # q = 1 where D ≤ 0, 1/4 where D > 0
    q = 1.0 - 0.75 * np.maximum(np.sign(damper), 0.0)
    root = np.sqrt(spring * spring + q * damper * damper)
    # S = D = 0: no force (the ratio's 0/0 is taken as 0)
    return spring + spring * damper / np.maximum(root, _TINY)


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
        return tension_law(*tendon_spring_state(model, data, binding.tendons))
