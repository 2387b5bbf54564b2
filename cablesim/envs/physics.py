"""dm_control Physics of a cable robot, with named accessors for cables and platform.

Built from the robot's compiled model as run (overrides applied): ``CablePhysics.from_robot(robot)``
copies ``robot.model`` exactly. (``Physics.from_xml_string(robot.to_xml())`` also works, but the
XML that MjSpec writes rounds numbers to 6 significant digits — e.g. cddr_scara's gear −1/r
becomes −111.111 — so that physics differs from the robot by ~1e-6 relative.) Every
quantity is read through names of docs/robot-conventions.md (``cable_<i>``, ``anchor_<i>``,
``attachment_<i>``, ``platform_center``, ``winch_<i>``).

Cable tension by drive (the same definitions as ``cablesim.Robot.cable_tensions``):

- ``force``: the commanded tension, clipped to the actuator's ``ctrlrange``;
- ``elastic_winch``: K·max(0, tendon length − spring length) (the deadband spring);
- ``slack_pulley``: the tendon-limit force, read from the ``cable_<i>_tension`` sensor;
- ``rigid_pulley``: derived from the model, T = τ/r + (J/r²) L̈ + (c/r²) L̇ (the pulley's inertia
  and friction reflected onto the cable as tendon armature and damping), with L̈ from the
  acceleration MuJoCo computes for the current state and command (``mj_forward``).
"""

from __future__ import annotations

import copy

import mujoco
import numpy as np
from dm_control import mujoco as dm_mujoco
from dm_control.mujoco import wrapper

from cablesim.exceptions import ModelError
from cablesim.robot import Robot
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
        drive = _text(model, "cablesim_drive")
        prefix = "cable_" if drive == "force" else "winch_"
        radius = None
        if drive != "force":
            radius = float(model.numeric("cablesim_winch_radius").data[0])
        meta = {
            "m": m,
            "drive": drive,
            "task": _text(model, "cablesim_task"),
            "cables": [f"cable_{i}" for i in range(1, m + 1)],
            "actuators": [f"{prefix}{i}" for i in range(1, m + 1)],
            "radius": radius,
        }
        self._cable_meta = meta
        return meta

    @property
    def n_cables(self) -> int:
        return int(self._meta()["m"])

    @property
    def drive(self) -> str:
        """``elastic_winch``, ``rigid_pulley``, ``slack_pulley`` or ``force``."""
        return str(self._meta()["drive"])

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

    def _attachment_rates(self, i: int) -> tuple[float, float]:
        """(L̇, L̈) of straight cable i from its attachment point's velocity and acceleration."""
        model, data = self.model.ptr, self.data.ptr
        site = model.site(f"attachment_{i + 1}").id
        body = int(model.site_bodyid[site])
        point = data.site_xpos[site]
        jacp, jacr = np.zeros((3, model.nv)), np.zeros((3, model.nv))
        jdp, jdr = np.zeros((3, model.nv)), np.zeros((3, model.nv))
        mujoco.mj_jac(model, data, jacp, jacr, point, body)
        mujoco.mj_jacDot(model, data, jdp, jdr, point, body)
        v = jacp @ data.qvel
        a = jacp @ data.qacc + jdp @ data.qvel
        d = point - data.site(f"anchor_{i + 1}").xpos
        length = float(np.sqrt(d @ d))
        s = d / length
        sv = float(s @ v)
        return sv, float(s @ a) + (float(v @ v) - sv * sv) / length

    def cable_tensions(self) -> np.ndarray:
        """Tension each cable carries [N], shape (m,) (see the module docstring per drive)."""
        model, data = self.model.ptr, self.data.ptr
        meta = self._meta()
        out = np.empty(self.n_cables)
        if self.drive == "rigid_pulley":
            mujoco.mj_forward(model, data)  # the acceleration under the current command
        for i, (cable, act) in enumerate(zip(meta["cables"], meta["actuators"], strict=True)):
            tid = model.tendon(cable).id
            if self.drive == "force":
                ctrl = float(data.actuator(act).ctrl[0])
                a = model.actuator(act)
                out[i] = np.clip(ctrl, *a.ctrlrange) if a.ctrllimited else ctrl
            elif self.drive == "elastic_winch":
                stretch = float(data.ten_length[tid]) - float(model.tendon_lengthspring[tid, 1])
                out[i] = float(model.tendon_stiffness[tid]) * max(stretch, 0.0)
            elif self.drive == "slack_pulley":
                out[i] = abs(float(data.sensor(f"{cable}_tension").data[0]))
            else:
                ldot, lddot = self._attachment_rates(i)
                tau = float(data.actuator(act).ctrl[0])
                out[i] = (
                    tau / meta["radius"]
                    + float(model.tendon_armature[tid]) * lddot
                    + float(model.tendon_damping[tid]) * ldot
                )
        return out

    def motor_commands(self) -> np.ndarray:
        """Current actuator commands (torques [N·m] or tensions [N]), shape (m,)."""
        return np.array([float(self.data.ptr.actuator(a).ctrl[0]) for a in self.actuator_names])
