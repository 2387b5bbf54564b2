"""Video of a live run: :class:`VideoRecorder` renders a robot as it is simulated.

The run's loop calls :meth:`VideoRecorder.capture` after every control step with the state at
simulated time t. Frame k is due at t_k = t_0 + k/fps; each call renders every frame due at or
before t from the current state, so frames follow simulated time whatever the physics step or
the control period (with a period longer than 1/fps a state fills several frames; with a
shorter one most calls render nothing). A frame therefore shows the first state at or after t_k,
late by less than one control period. With ``duration`` given, frames stop before t_0 + duration,
as for :func:`cablesim.rendering.render_log`: a run of duration D gives floor(D·fps) frames.
"""

from __future__ import annotations

import os
import time
from collections.abc import Sequence
from pathlib import Path
from types import TracebackType
from typing import Any, Literal

import mujoco
import numpy as np

from cablesim.rendering.colors import SLACK_TENSION
from cablesim.rendering.encoder import DEFAULT_CRF, DEFAULT_PRESET, Mp4Writer
from cablesim.rendering.frame import FrameRenderer, Quality, force_tension_range
from cablesim.rendering.video import RenderResult

__all__ = ["VideoRecorder"]

#: a frame due at t_k is taken by a capture at t ≥ t_k − this [s]: absorbs the rounding of
#: t = k·period accumulated by the stepping loop (float64, ~1e-16 relative per step)
_TIME_SLACK = 1e-9


class VideoRecorder:
    """Renders a live robot to an H.264 MP4, one frame every 1/fps of simulated time.

    Args:
        robot: anything with ``model`` and ``data`` (a :class:`cablesim.Robot`); if it has
            ``cable_tensions()``, that gives the tensions when :meth:`capture` gets none.
        path: the .mp4 file to create.
        camera, width, height, quality, overlay: as for :class:`FrameRenderer`.
        fps: frames per simulated second.
        duration: simulated time to cover [s]; frames at or after t_0 + duration are skipped.
            ``None`` = no end (the last capture renders every frame due up to its time).
        tension_range: the run's tension bounds (low, high) [N]; ``None`` = the force
            actuators' range for force-controlled cables. With ``colours="carried"`` they are
            written beside the colour bar; with ``"bounds"`` the colours span them (else 0 …
            the frame's largest tension).
        colours: ``"carried"`` (default): the colours span the smallest to the largest tension
            of the taut cables seen so far in the run, so that cables far inside wide bounds
            still differ in colour; ``"bounds"``: they span ``tension_range``.
        reference_path: the whole reference path [m], shape (K, 3), drawn in every frame;
            ``None`` = the reference points passed to :meth:`capture` so far (a trail).
        slack_tension: tensions at or below this [N] draw the cable grey and thin.
        crf, preset: x264 quality and speed.

    The model is only read (its offscreen-buffer size may be raised to fit the frame). Render
    from the thread that made the recorder.
    """

    def __init__(
        self,
        robot: Any,
        path: str | os.PathLike[str],
        *,
        camera: str = "iso",
        width: int = 640,
        height: int = 480,
        fps: float = 30.0,
        quality: Quality = "fast",
        overlay: bool = True,
        duration: float | None = None,
        tension_range: tuple[float, float] | None = None,
        reference_path: np.ndarray | None = None,
        slack_tension: float = SLACK_TENSION,
        crf: int = DEFAULT_CRF,
        preset: str = DEFAULT_PRESET,
        colours: Literal["carried", "bounds"] = "carried",
    ) -> None:
        if not fps > 0:
            raise ValueError(f"fps must be > 0, got {fps}")
        if colours not in ("carried", "bounds"):
            raise ValueError(f"colours must be 'carried' or 'bounds', got {colours!r}")
        self.colours = colours
        self._carried: tuple[float, float] | None = None
        self.robot = robot
        self.model: mujoco.MjModel = robot.model
        self.data: mujoco.MjData = robot.data
        self.path = Path(path)
        self.fps = float(fps)
        self.camera = camera
        self.quality = quality
        self.duration = duration
        self.slack_tension = slack_tension
        self.tension_range = tension_range or force_tension_range(self.model)
        self._path = None if reference_path is None else np.asarray(reference_path, float)
        self._trail: list[np.ndarray] = []
        self._t0: float | None = None
        self._next = 0
        self._wall = 0.0
        self._result: RenderResult | None = None
        self._renderer = FrameRenderer(
            self.model,
            width=width,
            height=height,
            camera=camera,
            quality=quality,
            overlay=overlay,
        )
        try:
            self._writer = Mp4Writer(self.path, width, height, fps, crf=crf, preset=preset)
        except BaseException:
            self._renderer.close()
            raise

    @property
    def backend(self) -> str:
        """OpenGL backend in use: ``"egl"`` or ``"osmesa"``."""
        return self._renderer.backend

    @property
    def frames(self) -> int:
        """Frames written so far."""
        return self._writer.frames

    def next_frame_time(self) -> float | None:
        """Simulated time [s] of the next frame due, ``None`` before the first capture."""
        return None if self._t0 is None else self._t0 + self._next / self.fps

    def capture(
        self,
        t: float | None = None,
        *,
        tensions: Sequence[float] | np.ndarray | None = None,
        reference_position: Sequence[float] | np.ndarray | None = None,
    ) -> int:
        """Render every frame due at or before ``t`` from the robot's current state.

        Args:
            t: simulated time of the current state [s]; ``None`` = ``data.time``. The first
                call sets t_0.
            tensions: cable tensions [N], shape (m,); ``None`` = ``robot.cable_tensions()``
                when the robot has it.
            reference_position: the commanded point [m], shape (3,), drawn as a marker.

        Returns:
            the number of frames rendered (0 when none was due).
        """
        if self._result is not None:
            raise RuntimeError(f"{self.path}: the video is closed")
        now = float(self.data.time) if t is None else float(t)
        if self._t0 is None:
            self._t0 = now
        if reference_position is not None:
            point = np.asarray(reference_position, dtype=float).reshape(3)
            if not self._trail or np.any(point != self._trail[-1]):
                self._trail.append(point)
        due = 0
        while True:
            t_k = self._t0 + self._next / self.fps
            if t_k > now + _TIME_SLACK:
                break
            if self.duration is not None and t_k >= self._t0 + self.duration - _TIME_SLACK:
                break
            due += 1
            self._next += 1
        if due == 0:
            return 0
        wall0 = time.perf_counter()
        if tensions is None and hasattr(self.robot, "cable_tensions"):
            tensions = self.robot.cable_tensions()
        path = (
            self._path
            if self._path is not None
            else (np.array(self._trail) if len(self._trail) > 1 else None)
        )
        t_array = None if tensions is None else np.asarray(tensions, dtype=float)
        colour_range, marked = self.tension_range, None
        if self.colours == "carried" and t_array is not None:
            self._carried = _widen(self._carried, t_array, self.slack_tension)
            if self._carried is not None:
                colour_range, marked = self._carried, self.tension_range
        rgb = self._renderer.render(
            self.data,
            time=now,
            tensions=t_array,
            tension_range=colour_range,
            tension_bounds=marked,
            reference_path=path,
            reference_point=reference_position,
            slack_tension=self.slack_tension,
        )
        for _ in range(due):  # the same state fills every frame that fell due since the last call
            self._writer.write(rgb)
        self._wall += time.perf_counter() - wall0
        return due

    def close(self) -> RenderResult:
        """Finish the video and free the renderer (idempotent); returns what was written."""
        if self._result is None:
            wall0 = time.perf_counter()
            try:
                self._writer.close()
            finally:
                self._renderer.close()
            self._wall += time.perf_counter() - wall0
            self._result = RenderResult(
                path=self.path,
                frames=self._writer.frames,
                fps=self.fps,
                width=self._writer.width,
                height=self._writer.height,
                camera=self.camera,
                backend=self._renderer.backend,
                quality=self.quality,
                wall_time=self._wall,
            )
        return self._result

    def __enter__(self) -> VideoRecorder:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()


def _widen(
    seen: tuple[float, float] | None, tensions: np.ndarray, slack: float
) -> tuple[float, float] | None:
    """``seen`` (low, high) [N] widened to the taut (above ``slack``) entries of ``tensions``."""
    taut = tensions[np.isfinite(tensions) & (tensions > slack)]
    if not taut.size:
        return seen
    low, high = float(taut.min()), float(taut.max())
    if seen is not None:
        low, high = min(low, seen[0]), max(high, seen[1])
    return low, high
