"""Where the passive SCARA's links and the cable anchors of the CDDR (Trevisani et al. 2006) are,
for drawing the robot to scale.

With the MJCF of the run (the log's ``model.xml``) the positions come from MuJoCo's forward
kinematics at the logged passive joint angles, so any link lengths and base placement are drawn
as simulated. Without it, from the published dimensions (Table I; assets/cddr_scara/README.md):
links z1 = z2 = 0.49 m, base {1} at (0, −L_A/2) = (0, −0.35) m, anchors at (±0.55, ±0.35) m.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

__all__ = ["ScaraPoses", "scara_poses"]

#: Table I: link lengths z1 = z2 [m]
LINK_LENGTH = 0.49
#: SCARA base {1}, the midpoint of side A1A2 [m]
BASE = (0.0, -0.35)
#: cable exit points A1..A4, counter-clockwise from (−L_B/2, −L_A/2) [m]
ANCHORS = ((-0.55, -0.35), (0.55, -0.35), (0.55, 0.35), (-0.55, 0.35))
# MJCF names (docs/robot-conventions.md): joints are ordered as the robot lists them, every joint
# whose name starts with "scara_" in model order (cablesim.robot)
_JOINT_PREFIX = "scara_"
_BODIES = ("scara_link_1", "scara_link_2", "platform")


@dataclass
class ScaraPoses:
    """Joint positions of the SCARA at K instants, in the plane of motion [m]."""

    base: np.ndarray
    """shoulder joint {1}, shape (K, 2)"""
    elbow: np.ndarray
    """elbow joint, shape (K, 2)"""
    end: np.ndarray
    """end-effector (wrist joint), shape (K, 2)"""
    anchors: np.ndarray
    """cable exit points A_i, shape (m, 2)"""


def scara_poses(angles: np.ndarray, model: mujoco.MjModel | None = None) -> ScaraPoses:
    """SCARA joint positions for passive joint angles ``angles`` [rad], shape (K, k) in the
    log's order (shoulder, elbow relative to link 1, wrist, ...).

    Uses the MJCF's forward kinematics when ``model`` has the SCARA bodies, else the published
    dimensions.
    """
    angles = np.atleast_2d(np.asarray(angles, dtype=float))
    if model is not None and _has_scara(model):
        return _from_model(angles, model)
    return _from_paper(angles)


def _has_scara(model: mujoco.MjModel) -> bool:
    for name in _BODIES:
        try:
            model.body(name)
        except KeyError:
            return False
    return True


def _from_model(angles: np.ndarray, model: mujoco.MjModel) -> ScaraPoses:
    data = mujoco.MjData(model)
    joints = [
        model.joint(j).name
        for j in range(model.njnt)
        if model.joint(j).name.startswith(_JOINT_PREFIX)
    ]
    out = {name: np.zeros((len(angles), 2)) for name in _BODIES}
    for k, row in enumerate(angles):
        for name, value in zip(joints, row, strict=False):
            data.joint(name).qpos[0] = value
        mujoco.mj_kinematics(model, data)
        for name in _BODIES:
            out[name][k] = data.body(name).xpos[:2]
    anchors = []
    i = 1
    while True:
        try:
            anchors.append(data.site(f"anchor_{i}").xpos[:2].copy())
        except KeyError:
            break
        i += 1
    return ScaraPoses(
        base=out["scara_link_1"],
        elbow=out["scara_link_2"],
        end=out["platform"],
        anchors=np.array(anchors).reshape(-1, 2),
    )


def _from_paper(angles: np.ndarray) -> ScaraPoses:
    # MuJoCo's elbow angle is relative to link 1: link 2 points along φ1 + φ2
    phi1 = angles[:, 0]
    phi12 = phi1 + (angles[:, 1] if angles.shape[1] > 1 else 0.0)
    base = np.tile(np.array(BASE), (len(angles), 1))
    elbow = base + LINK_LENGTH * np.column_stack([np.cos(phi1), np.sin(phi1)])
    end = elbow + LINK_LENGTH * np.column_stack([np.cos(phi12), np.sin(phi12)])
    return ScaraPoses(base=base, elbow=elbow, end=end, anchors=np.array(ANCHORS))
