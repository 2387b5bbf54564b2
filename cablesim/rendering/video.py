"""Video of a recorded run: :func:`render_log` replays an MCAP log into an H.264 MP4.

Frame timing follows simulated time, not the physics step: frame k shows the recorded state at
t_k = t_0 + k/fps (records interpolated linearly), k = 0 … N−1 with N = floor(duration·fps), so a
1 s run at 30 fps gives 30 frames and a 1 s video (see
:func:`cablesim.rendering.replay.frame_times`).
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from cablesim.rendering.colors import SLACK_TENSION
from cablesim.rendering.encoder import DEFAULT_CRF, DEFAULT_PRESET, Mp4Writer
from cablesim.rendering.frame import FrameRenderer, Quality
from cablesim.rendering.replay import LogReplay, frame_times

__all__ = ["RenderResult", "render_log", "video_tension_range"]


@dataclass
class RenderResult:
    """What a video render produced."""

    path: Path
    """the MP4 file"""
    frames: int
    """frames written"""
    fps: float
    """frames per second of the video"""
    width: int
    """[px]"""
    height: int
    """[px]"""
    camera: str
    backend: str
    """OpenGL backend used: ``"egl"`` or ``"osmesa"``"""
    quality: str
    wall_time: float
    """wall-clock time spent rendering and encoding [s]"""

    @property
    def duration(self) -> float:
        """Length of the video [s]: frames / fps."""
        return self.frames / self.fps

    @property
    def throughput(self) -> float:
        """Frames rendered and encoded per wall-clock second."""
        return self.frames / self.wall_time if self.wall_time > 0 else float("inf")


def video_tension_range(
    replay: LogReplay,
    tension_range: tuple[float, float] | None = None,
    slack_tension: float = SLACK_TENSION,
) -> tuple[tuple[float, float], tuple[float, float] | None]:
    """(colour range, bounds to mark) [N] of a replayed run's video.

    The colours span ``tension_range`` when given, else what the run's cables carried while taut
    (:meth:`LogReplay.carried_tension_range`), else the bounds; the bounds (the scenario's
    ``[controller.tension]`` t_min, t_max, else the force actuators' range) are written beside the
    colour bar whenever the colours span something else.
    """
    bounds = replay.tension_bounds()
    if tension_range is not None:
        colours = (float(tension_range[0]), float(tension_range[1]))
    else:
        colours = replay.carried_tension_range(slack_tension) or bounds
    return colours, (bounds if bounds != colours else None)


def render_log(
    mcap_path: str | os.PathLike[str],
    out_mp4: str | os.PathLike[str] | None = None,
    *,
    camera: str = "iso",
    width: int = 640,
    height: int = 480,
    fps: float = 30.0,
    quality: Quality = "fast",
    overlay: bool = True,
    reference: bool = True,
    tension_range: tuple[float, float] | None = None,
    slack_tension: float = SLACK_TENSION,
    t_start: float | None = None,
    t_end: float | None = None,
    crf: int = DEFAULT_CRF,
    preset: str = DEFAULT_PRESET,
    progress: Callable[[int, int], None] | None = None,
) -> RenderResult:
    """Re-render a recorded run to an H.264 MP4 (yuv420p) by replaying its recorded states.

    Args:
        mcap_path: log written by the runner (``model.xml`` attachment and state records).
        out_mp4: video to write; ``None`` = the log's path with ``.mp4``.
        camera: ``front``, ``top``, ``iso``, ``track`` (follows the platform) or any model camera.
        width, height: frame size [px], even; larger than the model's offscreen buffer is fine.
        fps: frames per simulated second.
        quality: ``"fast"`` (no shadows, reflections, MSAA) or ``"high"``.
        overlay: draw time, min/max tension and the colour bar.
        reference: draw the recorded reference path and the current reference point.
        tension_range: (low, high) [N] of the cable colormap; ``None`` = the smallest and
            largest tension the recorded cables carried, with the scenario's
            ``[controller.tension]`` bounds (else the force actuators' range) written beside
            the colour bar (:func:`video_tension_range`).
        slack_tension: tensions at or below this [N] draw the cable grey and thin.
        t_start, t_end: part of the run to render [s]; ``None`` = the recorded span.
        crf, preset: x264 quality and speed.
        progress: called as ``progress(frames_done, frames_total)``.

    Returns:
        the frames written, backend, timing.

    Raises:
        RecordingError: the log cannot be read.
        RenderError: no OpenGL backend, or the model cannot be rebuilt.
        ValueError: bad size, fps or camera.
    """
    replay = LogReplay(mcap_path)
    out = Path(out_mp4) if out_mp4 is not None else Path(mcap_path).with_suffix(".mp4")
    first = float(replay.t[0]) if t_start is None else float(t_start)
    last = float(replay.t[-1]) if t_end is None else float(t_end)
    times = frame_times(first, last, fps)
    bounds, marked = video_tension_range(replay, tension_range, slack_tension)
    path = replay.reference_path() if reference else None
    wall0 = time.perf_counter()
    with (
        FrameRenderer(
            replay.model,
            width=width,
            height=height,
            camera=camera,
            quality=quality,
            overlay=overlay,
        ) as renderer,
        Mp4Writer(out, width, height, fps, crf=crf, preset=preset) as writer,
    ):
        for k, t in enumerate(times):
            state = replay.state_at(float(t))
            data = replay.pose(state)
            rgb = renderer.render(
                data,
                time=float(t),
                tensions=state.tension,
                tension_range=bounds,
                tension_bounds=marked,
                reference_path=path,
                reference_point=state.reference_position if reference else None,
                slack_tension=slack_tension,
            )
            writer.write(rgb)
            if progress is not None:
                progress(k + 1, len(times))
        backend = renderer.backend
        frames = writer.frames
    return RenderResult(
        path=out,
        frames=frames,
        fps=float(fps),
        width=width,
        height=height,
        camera=camera,
        backend=backend,
        quality=quality,
        wall_time=time.perf_counter() - wall0,
    )
