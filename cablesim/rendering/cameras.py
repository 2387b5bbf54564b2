"""Camera presets: ``front``, ``top``, ``iso`` and ``track`` (follows the platform).

Every shipped scene defines the fixed cameras ``front``, ``top`` and ``iso``; a model camera of the
requested name is always used as is. Missing presets are synthesised: ``front``/``top``/``iso`` as
free cameras around the model's centre (z up), and ``track`` as a free camera that looks at the
platform from the direction of the ``front`` camera (or the model's default view), moving with it.
"""

from __future__ import annotations

import math

import mujoco
import numpy as np

__all__ = ["CAMERA_PRESETS", "SceneCamera", "available_cameras"]

#: preset names every model answers to
CAMERA_PRESETS = ("front", "top", "iso", "track")

# Free-camera views (azimuth, elevation) [deg] for presets the model lacks, z up: front looks along
# +y, top straight down, iso from the +x, −y, +z octant.
_FREE_VIEWS = {"front": (90.0, -5.0), "top": (90.0, -90.0), "iso": (135.0, -30.0)}
#: distance of synthesised free cameras, in model extents (mjv_defaultFreeCamera uses 1.5)
_FREE_DISTANCE = 1.8
#: the tracking camera stands this fraction of the front camera's distance from the platform
_TRACK_ZOOM = 0.6


def available_cameras(model: mujoco.MjModel) -> list[str]:
    """The model's named cameras followed by the presets it lacks."""
    names = [model.camera(i).name for i in range(model.ncam)]
    return names + [p for p in CAMERA_PRESETS if p not in names]


def _azimuth_elevation(forward: np.ndarray, up: np.ndarray) -> tuple[float, float]:
    """Free-camera angles [deg] that look along ``forward`` with image-up as close to ``up``.

    MuJoCo's free camera looks along (cos e cos a, cos e sin a, sin e); looking straight up or down
    its image-up is ∓(cos a, sin a, 0), so the azimuth is taken from ``up`` there.
    """
    f = forward / np.linalg.norm(forward)
    elevation = math.degrees(math.asin(float(np.clip(f[2], -1.0, 1.0))))
    if math.hypot(float(f[0]), float(f[1])) > 1e-6:
        azimuth = math.degrees(math.atan2(float(f[1]), float(f[0])))
    else:
        sign = 1.0 if f[2] < 0 else -1.0
        azimuth = math.degrees(math.atan2(sign * float(up[1]), sign * float(up[0])))
    return azimuth, elevation


class SceneCamera:
    """The ``mujoco.MjvCamera`` for a preset or model camera name.

    Args:
        model: the model to view.
        name: a camera of the model or one of :data:`CAMERA_PRESETS`.

    Raises:
        ValueError: unknown name (the message lists the choices).
    """

    def __init__(self, model: mujoco.MjModel, name: str) -> None:
        self.name = name
        self.camera = mujoco.MjvCamera()
        self.follows_platform = False
        self._has_platform = False
        camera_id = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, name)
        if camera_id >= 0:
            self.camera.type = mujoco.mjtCamera.mjCAMERA_FIXED
            self.camera.fixedcamid = camera_id
            return
        if name not in CAMERA_PRESETS:
            raise ValueError(f"no camera {name!r}; choose one of {available_cameras(model)}")
        mujoco.mjv_defaultFreeCamera(model, self.camera)
        self.camera.type = mujoco.mjtCamera.mjCAMERA_FREE
        if name != "track":
            self.camera.azimuth, self.camera.elevation = _FREE_VIEWS[name]
            self.camera.distance = _FREE_DISTANCE * float(model.stat.extent)
            return
        self.follows_platform = True
        self._has_platform = (
            mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, "platform_center") >= 0
        )
        front = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, "front")
        if front >= 0:
            # look the way the front camera looks (its −z axis), image up its +y axis
            mat = np.zeros(9)
            mujoco.mju_quat2Mat(mat, model.cam_quat[front])
            axes = mat.reshape(3, 3)
            az, el = _azimuth_elevation(-axes[:, 2], axes[:, 1])
            distance = float(np.linalg.norm(model.cam_pos[front] - model.stat.center))
        else:
            az, el = float(model.vis.global_.azimuth), float(model.vis.global_.elevation)
            distance = _FREE_DISTANCE * float(model.stat.extent)
        self.camera.azimuth, self.camera.elevation = az, el
        self.camera.distance = _TRACK_ZOOM * distance

    def update(self, data: mujoco.MjData) -> None:
        """Aim a following camera at the platform's current position (no-op otherwise)."""
        if self.follows_platform and self._has_platform:
            self.camera.lookat[:] = data.site("platform_center").xpos
