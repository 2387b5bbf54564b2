"""A still image of a robot: its ``home`` keyframe (or any pose) rendered to PNG."""

from __future__ import annotations

import os
from pathlib import Path

import mujoco
import numpy as np

from cablesim.rendering.encoder import write_png
from cablesim.rendering.frame import FrameRenderer, Quality

__all__ = ["render_still"]


def render_still(
    robot: str | os.PathLike[str] | mujoco.MjModel,
    out_png: str | os.PathLike[str],
    *,
    data: mujoco.MjData | None = None,
    camera: str = "iso",
    width: int = 640,
    height: int = 480,
    quality: Quality = "fast",
    overlay: bool = False,
    tensions: np.ndarray | None = None,
    tension_range: tuple[float, float] | None = None,
) -> Path:
    """Render one frame of a robot to a PNG file.

    Args:
        robot: a shipped robot's name (its scene is loaded), an MJCF path, or a model.
        out_png: the PNG to write.
        data: the state to draw; ``None`` = the ``home`` keyframe (or the model's qpos0).
        camera, width, height, quality, overlay: as for :class:`FrameRenderer`.
        tensions, tension_range: cable tensions [N], shape (m,), and the colormap's range [N];
            ``None`` draws the model's own cable colours.

    Returns:
        the path written.

    Raises:
        RobotNotFound: unknown robot name.
        RenderError: no OpenGL backend.
    """
    if isinstance(robot, mujoco.MjModel):
        model = robot
    else:
        from cablesim.assets import resolve_robot

        model = mujoco.MjModel.from_xml_path(str(resolve_robot(robot, scene=True)))
    if data is None:
        data = mujoco.MjData(model)
        home = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_KEY, "home")
        if home >= 0:
            mujoco.mj_resetDataKeyframe(model, data, home)
        mujoco.mj_forward(model, data)
    with FrameRenderer(
        model, width=width, height=height, camera=camera, quality=quality, overlay=overlay
    ) as renderer:
        rgb = renderer.render(data, tensions=tensions, tension_range=tension_range)
    return write_png(out_png, rgb)
