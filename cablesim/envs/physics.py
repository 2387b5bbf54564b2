"""dm_control Physics of a cable robot, with named accessors for cables and platform.

Built from the robot's compiled model as run (overrides applied): ``CablePhysics.from_robot(robot)``
copies ``robot.model`` exactly. (``Physics.from_xml_string(robot.to_xml())`` also works, but the
XML that MjSpec writes rounds numbers to 6 significant digits — e.g. cddr_scara's gear −1/r
becomes −111.111 — so that physics differs from the robot by ~1e-6 relative.) Every
quantity is read through names of docs/robot-conventions.md (``cable_<i>``, ``anchor_<i>``,
``attachment_<i>``, ``platform_center``, ``winch_<i>``).

Cable tension by drive: the robot's drive (:mod:`cablesim.drives`) computes it from this
physics' model and data, the same law as ``cablesim.Robot.cable_tensions``; a drive whose tension
needs the acceleration stage (rigid and slack-capable pulleys) gets it from ``mj_forward`` under
the current command first.
"""

from __future__ import annotations

import copy

import mujoco
import numpy as np
from dm_control import mujoco as dm_mujoco
from dm_control.mujoco import wrapper

from cablesim.drives import Drive, DriveBinding, find_drive
from cablesim.exceptions import ModelError
from cablesim.robot import Robot, cable_rates_accel, rate_groups
from cablesim.tasks import TASKS

__all__ = ["CablePhysics"]


def _text(model: mujoco.MjModel, name: str) -> str:
    tid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_TEXT, name)
    if tid < 0:
        raise ModelError(f"model has no <text name='{name}'> (docs/robot-conventions.md)")
    adr, size = int(model.text_adr[tid]), int(model.text_size[tid])
    return bytes(model.text_data[adr : adr + size]).split(b"\0", 1)[0].decode().strip()


class CablePhysics(dm_mujoco.Physics):
    """A cable robot's physics for dm_control, with named accessors.

    Shapes: m cables; n task DOF (planar (x, y, φ), translational (x, y), spatial (x, y, z) with
    (v, ω) velocities).
    """

    @classmethod
    def from_robot(cls, robot: Robot) -> CablePhysics:
        """The physics of ``robot``'s compiled model as run (an exact copy of ``robot.model``)."""
        return cls.from_model(wrapper.MjModel(copy.copy(robot.model)))

    # dm_control builds Physics objects in several ways (from_xml_string, copy, reload); the
    # cable metadata is read lazily so that each of them works.
    def _meta(self) -> dict:
        meta = getattr(self, "_cable_meta", None)
        if meta is not None:
            return meta
        model = self.model.ptr
        m = 0
        while mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_TENDON, f"cable_{m + 1}") >= 0:
            m += 1
        name = _text(model, "cablesim_drive")
        drive = find_drive(name)
        if drive is None:
            raise ModelError(f"model names an unregistered drive {name!r} (cablesim.drives)")
        tendons = np.array([model.tendon(f"cable_{i}").id for i in range(1, m + 1)], dtype=int)
        meta = {
            "m": m,
            "drive": drive,
            "binding": drive.bind(model, "physics", tendons),
            "task": _text(model, "cablesim_task"),
            "cables": [f"cable_{i}" for i in range(1, m + 1)],
            "actuators": [f"{drive.actuator_prefix}{i}" for i in range(1, m + 1)],
            "rate_groups": rate_groups(
                model,
                np.array([model.site(f"attachment_{i}").id for i in range(1, m + 1)]),
                np.array([model.site(f"anchor_{i}").id for i in range(1, m + 1)]),
            ),
            "jacp": np.zeros((3, model.nv)),
            "jacp_dot": np.zeros((3, model.nv)),
        }
        self._cable_meta = meta
        return meta

    @property
    def n_cables(self) -> int:
        return int(self._meta()["m"])

    @property
    def drive(self) -> Drive:
        """The cable drive (:mod:`cablesim.drives`; a string equal to its name)."""
        drive: Drive = self._meta()["drive"]
        return drive

    @property
    def task_kind(self) -> str:
        """The ``cablesim_task`` (:mod:`cablesim.tasks`)."""
        return str(self._meta()["task"])

    @property
    def actuator_names(self) -> list[str]:
        """Actuators in cable order: ``cable_<i>`` (tensions [N]) or ``winch_<i>`` (torques)."""
        return list(self._meta()["actuators"])

    # ------------------------------------------------------------------ platform
    def platform_position(self) -> np.ndarray:
        """``platform_center`` [m], shape (3,)."""
        return self.named.data.site_xpos["platform_center"].copy()

    def platform_quaternion(self) -> np.ndarray:
        """Platform orientation [w, x, y, z], shape (4,)."""
        return self.named.data.xquat["platform"].copy()

    def _task_jacobian(self) -> np.ndarray:
        model, data = self.model.ptr, self.data.ptr
        jacp, jacr = np.zeros((3, model.nv)), np.zeros((3, model.nv))
        mujoco.mj_jacSite(model, data, jacp, jacr, model.site("platform_center").id)
        return np.vstack([jacp, jacr])[list(TASKS[self.task_kind].wrench_rows)]

    def task_position(self) -> np.ndarray:
        """Planar (x, y, φ) [m, m, rad]; planar translational (x, y) [m]; spatial and spatial
        translational (x, y, z) [m]."""
        p = self.platform_position()
        if self.task_kind == "planar":
            q = self.platform_quaternion()
            return np.array([p[0], p[1], 2.0 * np.arctan2(q[3], q[0])])
        return p[: TASKS[self.task_kind].dim]

    def task_velocity(self) -> np.ndarray:
        """Task velocity, shape (n,): planar (ẋ, ẏ, φ̇); translational (ẋ, ẏ); spatial (v, ω)."""
        return self._task_jacobian() @ self.data.qvel

    def reference_point(self) -> np.ndarray:
        """The tracked point: (x, y) for planar robots, (x, y, z) for spatial ones [m]."""
        return self.platform_position()[: TASKS[self.task_kind].dim]

    # ------------------------------------------------------------------ cables
    def cable_lengths(self) -> np.ndarray:
        """Geometric cable lengths |B_i − A_i| [m], shape (m,)."""
        xpos = self.named.data.site_xpos
        out = np.empty(self.n_cables)
        for i in range(self.n_cables):
            d = xpos[f"attachment_{i + 1}"] - xpos[f"anchor_{i + 1}"]
            out[i] = np.sqrt(d @ d)
        return out

    def _cable_rates(self) -> tuple[np.ndarray, np.ndarray]:
        """(L̇, L̈) of every cable [m/s, m/s²], shape (m,) each (the robot's rate code)."""
        meta = self._meta()
        model, data = self.model.ptr, self.data.ptr
        return cable_rates_accel(
            model, data, meta["rate_groups"], self.n_cables, meta["jacp"], meta["jacp_dot"]
        )

    def cable_tensions(self) -> np.ndarray:
        """Tension each cable carries [N], shape (m,) (the drive's law, see the module
        docstring)."""
        model, data = self.model.ptr, self.data.ptr
        drive = self.drive
        binding: DriveBinding = self._meta()["binding"]
        if drive.tension_needs_acceleration:
            mujoco.mj_forward(model, data)  # the acceleration under the current command
        return np.asarray(drive.tension(model, data, binding, self._cable_rates), dtype=float)

    def motor_commands(self) -> np.ndarray:
        """Current actuator commands (torques [N·m] or tensions [N]), shape (m,)."""
        return np.array([float(self.data.ptr.actuator(a).ctrl[0]) for a in self.actuator_names])
