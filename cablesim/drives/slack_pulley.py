"""``slack_pulley`` (paper 001, unilateral): inextensible cables that can go slack.

MJCF: the spool slide of ``elastic_winch``, tendon ``cable_i`` limited to ``range="0 d0+L0_i"``
so the cable can go slack but not stretch (beyond the constraint's softness); motor ``winch_i``
with gear −1/r (it pulls); sensor ``cable_i_tension`` (``tendonlimitfrc``) reads the limit
force, which is the tension.
"""

from __future__ import annotations

from typing import Any, ClassVar

import mujoco
import numpy as np

from cablesim.drives.base import CableBuild, CableRates, DriveBinding
from cablesim.drives.spool import SpoolDrive
from cablesim.exceptions import ModelError

__all__ = ["SlackPulley", "tension_law"]


def tension_law(limit_force: np.ndarray) -> np.ndarray:
    """|f| [N]: the tension of a cable held by its tendon-length limit, from the limit's
    constraint force ``f`` [N] (floats or arrays; the compiled kernels wrap it with
    ``numba.njit``)."""
    return np.abs(limit_force)


class SlackPulley(SpoolDrive):
    """Pulley-driven inextensible cables held by a tendon-length limit (paper 001)."""

    name: ClassVar[str] = "slack_pulley"
    input_kind: ClassVar[str] = "motor_torque"
    can_go_slack: ClassVar[bool] = True
    tension_needs_acceleration: ClassVar[bool] = True
    plant_family: ClassVar[str | None] = "inextensible"
    built_from: ClassVar[tuple[str, str] | None] = ("winch", "slack")
    tension_kernel: ClassVar[Any] = "cablesim.compiled.drive_kernels:slack_tension"

    def configure_tendon(self, tendon: mujoco.MjsTendon, cable: CableBuild) -> None:
        tendon.limited = mujoco.mjtLimited.mjLIMITED_TRUE
        tendon.range = [0.0, cable.rest]  # slack below, no stretch above
        tendon.solref_limit = [2.0 * cable.timestep, 1.0]  # the stiffest limit the step resolves

    def add_sensors(self, spec: mujoco.MjSpec, m: int) -> None:
        for i in range(1, m + 1):
            spec.add_sensor(
                name=f"cable_{i}_tension",
                type=mujoco.mjtSensor.mjSENS_TENDONLIMITFRC,
                objtype=mujoco.mjtObj.mjOBJ_TENDON,
                objname=f"cable_{i}",
            )

    def limit_sensors(self, model: mujoco.MjModel, robot: str, m: int) -> np.ndarray:
        adr = []
        for i in range(1, m + 1):
            sid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SENSOR, f"cable_{i}_tension")
            if sid < 0:
                raise ModelError(f"{robot}: slack_pulley needs sensor cable_{i}_tension")
            adr.append(int(model.sensor_adr[sid]))
        return np.array(adr, dtype=int)

    def tension(
        self, model: mujoco.MjModel, data: mujoco.MjData, binding: DriveBinding, rates: CableRates
    ) -> np.ndarray:
        return tension_law(data.sensordata[binding.limit_sensor_adr])
