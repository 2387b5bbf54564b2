"""Replaying a recorded run: the model as run, posed at any simulation time from the log.

Nothing is simulated. :class:`LogReplay` loads the MJCF from the log's ``model.xml`` attachment
and, for a time t, interpolates the records linearly (orientation by normalised linear
interpolation of the quaternion) and poses the model:

* platform: the free joint from ``position``/``orientation`` (spatial robots), otherwise a
  Newton solve of the platform's joints so that ``platform_center`` and the platform's
  orientation match the record; recorded ``passive_joint_angle`` values are set first (the SCARA
  of cddr_scara then needs no solve);
* spools: ``winch_i`` = L2_i − L0_i from ``cable_rest_length`` (elastic_winch, slack_pulley);
* ``mj_forward`` for every derived quantity the renderer draws.
"""

from __future__ import annotations

import math
import os
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from cablesim.drives import find_drive
from cablesim.drives.base import custom_numeric as _custom_numeric
from cablesim.rendering.backend import RenderError
from cablesim.rendering.colors import SLACK_TENSION
from cablesim.rendering.frame import cable_names, force_tension_range

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

__all__ = ["POSE_TOLERANCE", "LogReplay", "ReplayState", "frame_times"]

#: Newton iterations stop when the platform's pose error is below this [m, rad]. They converge
#: quadratically; 1e-12 is far below a pixel and a few orders above float64 noise of metre-sized
#: coordinates.
POSE_TOLERANCE = 1e-12
_POSE_MAX_ITER = 50
#: the frame count floor(duration·fps) tolerates this relative rounding of duration·fps
_FRAME_COUNT_SLACK = 1e-9


def frame_times(t_start: float, t_end: float, fps: float) -> np.ndarray:
    """Times of the video frames [s]: t_k = t_start + k/fps for k = 0 … N−1,
    N = floor((t_end − t_start)·fps).

    Frame k is shown during [t_k, t_k + 1/fps), so the video lasts exactly N/fps, the simulated
    duration when it is a whole number of frames; the final state at t_end itself is not a frame.
    A run shorter than one frame still gives the frame at t_start.
    """
    if not fps > 0:
        raise ValueError(f"fps must be > 0, got {fps}")
    span = max(0.0, t_end - t_start) * fps
    n = max(1, math.floor(span * (1.0 + _FRAME_COUNT_SLACK) + _FRAME_COUNT_SLACK))
    return t_start + np.arange(n) / fps


@dataclass
class ReplayState:
    """The recorded quantities the renderer needs at one time."""

    t: float
    """simulation time [s]"""
    position: np.ndarray
    """platform reference point [m], shape (3,)"""
    orientation: np.ndarray
    """platform quaternion [w, x, y, z], shape (4,)"""
    tension: np.ndarray
    """cable tensions [N], shape (m,)"""
    rest_length: np.ndarray | None
    """unstretched cable lengths L2 [m], shape (m,), or None"""
    passive_joint_angle: np.ndarray | None
    """passive joint angles [rad], or None"""
    reference_position: np.ndarray | None
    """commanded reference point [m], shape (3,), or None"""


def _custom_text(model: mujoco.MjModel, name: str) -> str | None:
    tid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_TEXT, name)
    if tid < 0:
        return None
    adr, size = int(model.text_adr[tid]), int(model.text_size[tid])
    return bytes(model.text_data[adr : adr + size]).split(b"\0", 1)[0].decode().strip()


def _field(log: Any, name: str) -> np.ndarray | None:
    fields = log.fields
    if name not in fields:
        return None
    value = np.asarray(fields[name])
    if value.dtype == object or value.dtype.kind not in "fiu":
        return None
    return value.astype(float)


def _load_model(log: Any) -> mujoco.MjModel:
    xml = log.attachments.get("model.xml")
    problem = "it has no model.xml attachment"
    if xml is not None:
        try:
            return mujoco.MjModel.from_xml_string(bytes(xml).decode("utf-8"))
        except ValueError as err:  # e.g. meshes referenced by a relative path
            problem = f"its model.xml does not load alone ({err})"
    robot_file = log.metadata.get("robot_file")
    if robot_file and Path(robot_file).is_file():
        return mujoco.MjModel.from_xml_path(robot_file)
    raise RenderError(f"{log.path}: cannot rebuild the model: {problem}")


class LogReplay:
    """A recorded run and its model, ready to be posed at any recorded time.

    Args:
        log: a :class:`cablesim.recording.Log` (from ``read_mcap``) or the path of an MCAP file.
        model: the model to pose; ``None`` = the log's ``model.xml`` attachment.

    Raises:
        RenderError: the model cannot be rebuilt, or the log lacks ``t``/``position``.
    """

    def __init__(self, log: Any, model: mujoco.MjModel | None = None) -> None:
        if isinstance(log, (str, os.PathLike)):
            from cablesim.recording import read_mcap

            log = read_mcap(log)
        self.log = log
        self.model = model if model is not None else _load_model(log)
        self.data = mujoco.MjData(self.model)
        m = self.model
        home = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_KEY, "home")
        if home >= 0:
            mujoco.mj_resetDataKeyframe(m, self.data, home)
        drive_name = _custom_text(m, "cablesim_drive") or ""
        drive = find_drive(drive_name)  # None: a plug-in drive this process has not loaded
        self.drive = drive if drive is not None else drive_name
        self.task = _custom_text(m, "cablesim_task") or ""
        self.cables = cable_names(m)

        t = _field(log, "t")
        position = _field(log, "position")
        if t is None or position is None or len(t) == 0:
            raise RenderError(f"{log.path}: the log has no records with t and position")
        order = np.argsort(t, kind="stable")
        self.t = t[order]
        self._position = position[order]
        q = _field(log, "orientation")
        if q is None:
            q = np.tile([1.0, 0.0, 0.0, 0.0], (len(self.t), 1))
        else:
            q = q[order]
            # one hemisphere, so that interpolating neighbours takes the short way
            for k in range(1, len(q)):
                if float(q[k] @ q[k - 1]) < 0.0:
                    q[k] = -q[k]
        self._orientation = q
        self._tension = self._take(_field(log, "tension"), order, len(self.cables))
        self._rest = self._take(_field(log, "cable_rest_length"), order, len(self.cables))
        self._passive = self._take(_field(log, "passive_joint_angle"), order, None)
        self._reference = self._take(_field(log, "reference_position"), order, 3)

        self._winch_joints: list[str] = []
        reference_length = _custom_numeric(m, "cablesim_reference_length")
        if drive is not None and drive.has_spool and reference_length is not None:
            self._winch_joints = [f"winch_{i}" for i in range(1, len(self.cables) + 1)]
        self._reference_length = reference_length
        self._passive_joints = [
            m.joint(j).name for j in range(m.njnt) if m.joint(j).name.startswith("scara_")
        ]
        winch_dofs = {int(m.joint(n).dofadr[0]) for n in self._winch_joints}
        self._platform_dofs = np.array([d for d in range(m.nv) if d not in winch_dofs], dtype=int)
        self._has_free = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "platform_free") >= 0
        self._platform_body = "platform"
        self._jacp = np.zeros((3, m.nv))
        self._jacr = np.zeros((3, m.nv))

    @staticmethod
    def _take(values: np.ndarray | None, order: np.ndarray, width: int | None) -> np.ndarray | None:
        if values is None or values.ndim != 2:
            return None
        if width is not None and values.shape[1] != width:
            return None
        return values[order]

    # ------------------------------------------------------------------------------ queries
    @property
    def duration(self) -> float:
        """Recorded time span [s]."""
        return float(self.t[-1] - self.t[0])

    def reference_path(self) -> np.ndarray | None:
        """Every recorded reference point [m], shape (N, 3), or None if not logged."""
        return None if self._reference is None else self._reference.copy()

    def tension_bounds(self) -> tuple[float, float]:
        """The colormap's tension range [N]: the scenario's [controller.tension] t_min … t_max,
        else the force actuators' control range, else 0 … the largest recorded tension."""
        text = self.log.attachments.get("scenario.toml")
        if text is not None:
            try:
                scenario = tomllib.loads(bytes(text).decode("utf-8"))
                bounds = scenario.get("controller", {}).get("tension", {})
                if "t_min" in bounds and "t_max" in bounds:
                    return float(bounds["t_min"]), float(bounds["t_max"])
            except (tomllib.TOMLDecodeError, UnicodeDecodeError, AttributeError, ValueError):
                pass
        actuators = force_tension_range(self.model)
        if actuators is not None:
            return actuators
        if self._tension is not None:
            finite = self._tension[np.isfinite(self._tension)]
            if finite.size and finite.max() > 0:
                return 0.0, float(finite.max())
        return 0.0, 1.0

    def carried_tension_range(self, slack: float = SLACK_TENSION) -> tuple[float, float] | None:
        """(smallest, largest) tension [N] the recorded cables carried while taut (above
        ``slack``), or None when no taut cable was recorded: the range the video's colours
        span, so that cables carrying 10-71 N of a 10-1000 N bound still differ in colour."""
        if self._tension is None:
            return None
        taut = self._tension[np.isfinite(self._tension) & (self._tension > slack)]
        if not taut.size:
            return None
        return float(taut.min()), float(taut.max())

    def state_at(self, t: float) -> ReplayState:
        """The records interpolated linearly at time ``t`` [s] (clamped to the recorded span)."""
        times = self.t
        t = float(np.clip(t, times[0], times[-1]))
        k = int(np.searchsorted(times, t, side="right")) - 1
        k = min(max(k, 0), len(times) - 1)
        if k + 1 < len(times) and times[k + 1] > times[k]:
            w = (t - times[k]) / (times[k + 1] - times[k])
        else:
            w = 0.0
        j = min(k + 1, len(times) - 1)

        def lerp(values: np.ndarray | None) -> np.ndarray | None:
            if values is None:
                return None
            return (1.0 - w) * values[k] + w * values[j]

        q = lerp(self._orientation)
        assert q is not None
        norm = float(np.linalg.norm(q))
        q = q / norm if norm > 0 else np.array([1.0, 0.0, 0.0, 0.0])
        position = lerp(self._position)
        assert position is not None
        tension = lerp(self._tension)
        return ReplayState(
            t=t,
            position=position,
            orientation=q,
            tension=tension if tension is not None else np.full(len(self.cables), np.nan),
            rest_length=lerp(self._rest),
            passive_joint_angle=lerp(self._passive),
            reference_position=lerp(self._reference),
        )

    # ------------------------------------------------------------------------------ posing
    def pose(self, state: ReplayState) -> mujoco.MjData:
        """Set :attr:`data` to ``state`` and run ``mj_forward``; returns :attr:`data`."""
        m, d = self.model, self.data
        d.time = state.t
        d.qvel[:] = 0.0
        if state.passive_joint_angle is not None:
            for name, angle in zip(self._passive_joints, state.passive_joint_angle, strict=False):
                d.joint(name).qpos[0] = angle
        if self._has_free:
            self._pose_free(state)
        else:
            self._pose_joints(state)
        if self._winch_joints and state.rest_length is not None:
            assert self._reference_length is not None
            payout = state.rest_length - self._reference_length
            for name, s in zip(self._winch_joints, payout, strict=True):
                d.joint(name).qpos[0] = s
        mujoco.mj_forward(m, d)
        return d

    def _pose_free(self, state: ReplayState) -> None:
        m, d = self.model, self.data
        qpos = d.joint("platform_free").qpos
        qpos[3:7] = state.orientation
        qpos[0:3] = state.position
        mujoco.mj_kinematics(m, d)
        # platform_center may sit off the body origin: shift the body by the site's offset
        qpos[0:3] += state.position - d.site("platform_center").xpos

    def _pose_joints(self, state: ReplayState) -> None:
        """Newton solve of the platform's joints for the recorded point (and orientation)."""
        m, d = self.model, self.data
        use_rotation = self.task == "planar"
        passive_set = state.passive_joint_angle is not None and len(self._passive_joints) > 0
        dofs = self._platform_dofs
        if passive_set:
            passive = {int(m.joint(n).dofadr[0]) for n in self._passive_joints}
            dofs = np.array([k for k in dofs if k not in passive], dtype=int)
        site = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, "platform_center")
        body = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, self._platform_body)
        target_q = state.orientation
        current_q = np.zeros(4)
        rot_err = np.zeros(3)
        for _ in range(_POSE_MAX_ITER):
            mujoco.mj_kinematics(m, d)
            err = state.position - d.site_xpos[site]
            if use_rotation:
                current_q[:] = d.xquat[body]
                # body-frame rotation taking the current orientation to the target, in world axes
                mujoco.mju_subQuat(rot_err, target_q, current_q)
                err = np.concatenate([err, d.xmat[body].reshape(3, 3) @ rot_err])
            if dofs.size == 0 or float(np.max(np.abs(err))) < POSE_TOLERANCE:
                return
            mujoco.mj_comPos(m, d)
            mujoco.mj_jacSite(m, d, self._jacp, self._jacr, site)
            jac = self._jacp[:, dofs]
            if use_rotation:
                jac = np.vstack([jac, self._jacr[:, dofs]])
            step = np.zeros(m.nv)
            step[dofs] = np.linalg.lstsq(jac, err, rcond=None)[0]
            mujoco.mj_integratePos(m, d.qpos, step, 1.0)
        raise RenderError(
            f"{self.log.path}: the platform cannot be placed at {state.position} "
            f"(t = {state.t:.6g} s); the log does not fit its model"
        )
