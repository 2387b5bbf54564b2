"""Headless rendering of cable robots: PNG stills, MP4 videos of recorded and of live runs.

* :func:`render_log` — replay an MCAP log (no re-simulation) into an H.264 MP4.
* :class:`VideoRecorder` — render a live :class:`cablesim.Robot` every 1/fps of simulated time.
* :func:`render_still` — one PNG of a robot.
* :class:`FrameRenderer` — one frame at a time, with the visual aids (tension colours, slack
  cables, reference path, overlay).

Rendering is offscreen through EGL (Mesa renders on the CPU when there is no GPU) or OSMesa;
importing this package chooses the backend before MuJoCo is imported (:func:`configure_gl`).
"""

from cablesim.rendering.backend import RenderError, configure_gl

# MuJoCo reads MUJOCO_GL when it is first imported: choose the headless backend before that
configure_gl()

from cablesim.rendering.cameras import CAMERA_PRESETS  # noqa: E402
from cablesim.rendering.frame import FrameRenderer  # noqa: E402
from cablesim.rendering.live import VideoRecorder  # noqa: E402
from cablesim.rendering.replay import LogReplay, frame_times  # noqa: E402
from cablesim.rendering.still import render_still  # noqa: E402
from cablesim.rendering.video import RenderResult, render_log  # noqa: E402

__all__ = [
    "CAMERA_PRESETS",
    "FrameRenderer",
    "LogReplay",
    "RenderError",
    "RenderResult",
    "VideoRecorder",
    "configure_gl",
    "frame_times",
    "render_log",
    "render_still",
]
