"""Offscreen rendering of one frame of a cable robot, with its visual aids.

:class:`FrameRenderer` owns a headless OpenGL context (:mod:`cablesim.rendering.backend`), a
MuJoCo scene and a camera. Each :meth:`FrameRenderer.render` call draws the model at a given
``MjData`` and adds:

* cables coloured by tension between the tension bounds (:mod:`cablesim.rendering.colors`), slack
  cables grey and thin; the edits go to the scene's geoms, never to the model;
* the reference path as a polyline and the current reference point as a sphere;
* an overlay with the simulation time and the smallest and largest tension, and a colour bar.

Shadows, reflections and multisampling are off by default (``quality="fast"``): on a CPU (Mesa's
llvmpipe) they cost a factor of ten or more in frame rate.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from types import TracebackType
from typing import Any, Literal

import mujoco
import numpy as np

from cablesim.rendering.backend import RenderError, create_context
from cablesim.rendering.cameras import SceneCamera
from cablesim.rendering.colors import (
    SLACK_TENSION,
    SLACK_WIDTH_SCALE,
    TENSION_STOPS,
    tension_rgba,
)

__all__ = [
    "PATH_RGBA",
    "FrameRenderer",
    "Quality",
    "cable_names",
    "colour_bar_label",
    "force_tension_range",
]

Quality = Literal["fast", "high"]

#: colour of the reference path and of the reference point marker
PATH_RGBA = np.array([1.0, 0.35, 0.9, 1.0], dtype=np.float32)
#: the reference path is drawn as lines this wide [px] per 480 px of frame height (lines keep
#: their width in pixels at any distance, unlike capsules, which thin out below a pixel)
PATH_WIDTH = 2.0
#: the reference point marker's radius, in model extents (mjModel.stat.extent)
MARKER_RADIUS = 0.008
#: cables are drawn at least this thick (radius, in model extents) so that they stay visible in
#: views of the whole frame: 0.005 × 3 m = 15 mm for the 6 m tall KNTU frame, about 1.5 px at
#: 640×480 from its ``iso`` camera (thinner, unsmoothed cylinders break up into dashes)
CABLE_MIN_RADIUS = 0.005
#: longest polyline drawn: longer paths are subsampled evenly (each segment is one scene geom)
MAX_PATH_SEGMENTS = 300
#: scene geoms kept free for the visual aids, beyond those of the model
_EXTRA_GEOMS = MAX_PATH_SEGMENTS + 64
#: MSAA samples in ``quality="high"`` when the model asks for none
_HIGH_SAMPLES = 4
#: shadow map size [px] in ``quality="high"`` when the model asks for none
_HIGH_SHADOW = 4096
#: colour-bar steps (rectangles) and size as a fraction of the frame
_BAR_STEPS = 32
_BAR_WIDTH = 0.3
_BAR_HEIGHT = 0.025


def cable_names(model: mujoco.MjModel) -> list[str]:
    """``cable_1`` … ``cable_m``: the model's cables in order (docs/robot-conventions.md)."""
    names: list[str] = []
    while mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_TENDON, f"cable_{len(names) + 1}") >= 0:
        names.append(f"cable_{len(names) + 1}")
    return names


def colour_bar_label(low: float, high: float, bounds: tuple[float, float] | None = None) -> str:
    """The text under the colour bar: its range [N], and the run's tension bounds when given."""
    text = f"{low:.4g} - {high:.4g} N"
    if bounds is not None:
        text += f" (bounds {bounds[0]:.4g} - {bounds[1]:.4g} N)"
    return text


def force_tension_range(model: mujoco.MjModel) -> tuple[float, float] | None:
    """(low, high) [N] of force-controlled cables: the control range of actuators ``cable_i``;
    ``None`` when the model has none or one is unlimited."""
    lows, highs = [], []
    i = 1
    while mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, f"cable_{i}") >= 0:
        actuator = model.actuator(f"cable_{i}")
        if not actuator.ctrllimited[0]:
            return None
        lows.append(float(actuator.ctrlrange[0]))
        highs.append(float(actuator.ctrlrange[1]))
        i += 1
    return (min(lows), max(highs)) if lows else None


def _font_scale(height: int) -> int:
    # MuJoCo's bitmap font is ~13 px tall at scale 100: keep the overlay readable at any size
    # without covering small frames
    if height <= 200:
        return int(mujoco.mjtFontScale.mjFONTSCALE_50)
    if height <= 400:
        return int(mujoco.mjtFontScale.mjFONTSCALE_100)
    if height <= 900:
        return int(mujoco.mjtFontScale.mjFONTSCALE_150)
    return int(mujoco.mjtFontScale.mjFONTSCALE_200)


class FrameRenderer:
    """Renders RGB frames of ``model`` offscreen.

    Args:
        model: the model to draw. Its offscreen buffer is enlarged if smaller than the frame, and
            in ``"fast"`` quality its shadow map and multisampling are turned off while the
            context is created; every other model field is left alone (a live robot's model may be
            passed).
        width, height: frame size [px].
        camera: a model camera or a preset (:data:`cablesim.rendering.cameras.CAMERA_PRESETS`).
        quality: ``"fast"`` (no shadows, reflections or MSAA) or ``"high"`` (all three).
        overlay: draw the time/tension text and the colour bar.

    Raises:
        ValueError: bad size or unknown camera.
        RenderError: no headless OpenGL backend works (the message says what to install).

    Use as a context manager or call :meth:`close`: the OpenGL context is bound to the thread
    that created it, so render from that thread.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        *,
        width: int = 640,
        height: int = 480,
        camera: str = "iso",
        quality: Quality = "fast",
        overlay: bool = True,
    ) -> None:
        if width < 1 or height < 1:
            raise ValueError(f"frame size must be positive, got {width}×{height}")
        if quality not in ("fast", "high"):
            raise ValueError(f"quality must be 'fast' or 'high', got {quality!r}")
        self.model = model
        self.width, self.height = int(width), int(height)
        self.quality: Quality = quality
        self.overlay = overlay
        self.view = SceneCamera(model, camera)

        vis = model.vis
        if vis.global_.offwidth < self.width:
            vis.global_.offwidth = self.width
        if vis.global_.offheight < self.height:
            vis.global_.offheight = self.height
        # the shadow map and MSAA buffers are sized when the context is made: set them for it only
        saved = (int(vis.quality.shadowsize), int(vis.quality.offsamples))
        if quality == "fast":
            vis.quality.shadowsize, vis.quality.offsamples = 0, 0
        else:
            vis.quality.shadowsize = saved[0] or _HIGH_SHADOW
            vis.quality.offsamples = saved[1] or _HIGH_SAMPLES
        self._gl: Any = None
        self._context: mujoco.MjrContext | None = None
        try:
            self._gl, self.backend = create_context(self.width, self.height)
            self._context = mujoco.MjrContext(model, _font_scale(self.height))
        except RenderError:
            raise
        except Exception as err:  # a context that cannot make MuJoCo's buffers
            self.close()
            raise RenderError(f"cannot create MuJoCo's render context: {err}") from err
        finally:
            vis.quality.shadowsize, vis.quality.offsamples = saved
        mujoco.mjr_setBuffer(mujoco.mjtFramebuffer.mjFB_OFFSCREEN, self._context)
        if self._context.offWidth < self.width or self._context.offHeight < self.height:
            size = f"{self._context.offWidth}×{self._context.offHeight}"
            self.close()
            raise RenderError(f"the offscreen buffer is {size}, smaller than {width}×{height}")

        self.scene = mujoco.MjvScene(model, maxgeom=model.ngeom + 4 * model.ntendon + _EXTRA_GEOMS)
        high = quality == "high"
        self.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = high
        self.scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = high
        self.option = mujoco.MjvOption()
        self._perturb = mujoco.MjvPerturb()
        self._viewport = mujoco.MjrRect(0, 0, self.width, self.height)
        self._rgb = np.zeros((self.height, self.width, 3), dtype=np.uint8)
        names = cable_names(model)
        self._cable_of_tendon = {
            int(mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_TENDON, n)): k
            for k, n in enumerate(names)
        }
        self.n_cables = len(names)
        self._path_width = max(1.0, PATH_WIDTH * self.height / 480)
        self._marker_radius = MARKER_RADIUS * float(model.stat.extent)
        self._cable_radius = CABLE_MIN_RADIUS * float(model.stat.extent)

    # ------------------------------------------------------------------------------ rendering
    def render(
        self,
        data: mujoco.MjData,
        *,
        time: float | None = None,
        tensions: np.ndarray | None = None,
        tension_range: tuple[float, float] | None = None,
        reference_path: np.ndarray | None = None,
        reference_point: np.ndarray | Sequence[float] | None = None,
        slack_tension: float = SLACK_TENSION,
        tension_bounds: tuple[float, float] | None = None,
    ) -> np.ndarray:
        """One RGB frame of ``data`` (its kinematics must be current, e.g. after ``mj_forward``).

        Args:
            data: the state to draw.
            time: simulation time shown in the overlay [s]; ``None`` = ``data.time``.
            tensions: cable tensions [N], shape (m,); ``None`` keeps the model's cable colours.
            tension_range: (low, high) [N] for the colormap; ``None`` = (0, max(tensions)).
            reference_path: points of the reference path [m], shape (K, 3), drawn as a polyline.
            reference_point: the current reference point [m], shape (3,), drawn as a sphere.
            slack_tension: tensions at or below this [N] draw the cable slack.
            tension_bounds: the run's tension bounds (t_min, t_max) [N], written beside the
                colour bar when the colours span another range; ``None`` writes none.

        Returns:
            the frame, uint8, shape (height, width, 3), top row first.
        """
        assert self._context is not None, "the renderer is closed"
        self._gl.make_current()
        self.view.update(data)
        mujoco.mjv_updateScene(
            self.model,
            data,
            self.option,
            self._perturb,
            self.view.camera,
            int(mujoco.mjtCatBit.mjCAT_ALL),
            self.scene,
        )
        low, high = 0.0, 0.0
        t_array: np.ndarray | None = None
        if tensions is not None:
            t_array = np.asarray(tensions, dtype=float).reshape(-1)
            if t_array.size != self.n_cables:
                raise ValueError(f"{t_array.size} tensions for {self.n_cables} cables")
            if tension_range is None:
                finite = t_array[np.isfinite(t_array)]
                high = float(finite.max()) if finite.size else 1.0
            else:
                low, high = float(tension_range[0]), float(tension_range[1])
        self._style_cables(t_array, low, high, slack_tension)
        if reference_path is not None:
            self._add_polyline(np.asarray(reference_path, dtype=float).reshape(-1, 3))
        if reference_point is not None:
            self._add_marker(np.asarray(reference_point, dtype=float).reshape(3))
        mujoco.mjr_render(self._viewport, self.scene, self._context)
        if self.overlay:
            shown = float(data.time) if time is None else float(time)
            self._draw_overlay(shown, t_array, low, high, slack_tension, tension_bounds)
        mujoco.mjr_readPixels(self._rgb, None, self._viewport, self._context)
        return np.ascontiguousarray(self._rgb[::-1])

    def segment(self, data: mujoco.MjData) -> np.ndarray:
        """Which object each pixel shows, from the same camera, without the visual aids.

        Returns:
            int32, shape (height, width, 2): (``mjtObj`` type, object id) per pixel, top row
            first; (−1, −1) where nothing is drawn. Model geoms give (mjOBJ_GEOM, geom id),
            cables (mjOBJ_TENDON, tendon id).
        """
        assert self._context is not None, "the renderer is closed"
        self._gl.make_current()
        self.view.update(data)
        mujoco.mjv_updateScene(
            self.model,
            data,
            self.option,
            self._perturb,
            self.view.camera,
            int(mujoco.mjtCatBit.mjCAT_ALL),
            self.scene,
        )
        self._style_cables(None, 0.0, 0.0, 0.0)
        flags = self.scene.flags
        saved = (flags[mujoco.mjtRndFlag.mjRND_SEGMENT], flags[mujoco.mjtRndFlag.mjRND_IDCOLOR])
        flags[mujoco.mjtRndFlag.mjRND_SEGMENT] = flags[mujoco.mjtRndFlag.mjRND_IDCOLOR] = 1
        try:
            mujoco.mjr_render(self._viewport, self.scene, self._context)
        finally:
            flags[mujoco.mjtRndFlag.mjRND_SEGMENT], flags[mujoco.mjtRndFlag.mjRND_IDCOLOR] = saved
        mujoco.mjr_readPixels(self._rgb, None, self._viewport, self._context)
        rgb = self._rgb[::-1].astype(np.int64)
        # with IDCOLOR, scene geom i is drawn in the colour i + 1 packed little-endian into RGB
        segid = rgb[..., 0] + (rgb[..., 1] << 8) + (rgb[..., 2] << 16) - 1
        table = np.full((self.scene.ngeom + 1, 2), -1, dtype=np.int32)
        for i in range(self.scene.ngeom):
            geom = self.scene.geoms[i]
            table[i] = (geom.objtype, geom.objid)
        segid = np.where((segid >= 0) & (segid < self.scene.ngeom), segid, self.scene.ngeom)
        return table[segid]

    def _style_cables(
        self, tensions: np.ndarray | None, low: float, high: float, slack: float
    ) -> None:
        """Thicken thin cables; with ``tensions``, colour them and thin the slack ones."""
        rgba, is_slack = (None, None)
        if tensions is not None:
            rgba, is_slack = tension_rgba(tensions, low, high, slack)
        tendon = int(mujoco.mjtObj.mjOBJ_TENDON)
        scene = self.scene
        for i in range(scene.ngeom):
            geom = scene.geoms[i]
            if geom.objtype != tendon:
                continue
            k = self._cable_of_tendon.get(int(geom.objid))
            if k is None:
                continue
            radius = max(float(geom.size[0]), self._cable_radius)
            if rgba is not None and is_slack is not None:
                geom.rgba[:] = rgba[k]
                if is_slack[k]:
                    radius *= SLACK_WIDTH_SCALE
            geom.size[0] = geom.size[1] = radius

    def _new_geom(self) -> Any:
        scene = self.scene
        if scene.ngeom >= scene.maxgeom:
            return None
        geom = scene.geoms[scene.ngeom]
        scene.ngeom += 1
        return geom

    def _add_polyline(self, points: np.ndarray) -> None:
        points = points[np.all(np.isfinite(points), axis=1)]
        if len(points) < 2:
            return
        if len(points) > MAX_PATH_SEGMENTS + 1:
            pick = np.linspace(0, len(points) - 1, MAX_PATH_SEGMENTS + 1).round().astype(int)
            points = points[pick]
        # zero-length segments (a held reference) would be degenerate capsules
        keep = np.ones(len(points), dtype=bool)
        keep[1:] = np.linalg.norm(np.diff(points, axis=0), axis=1) > 1e-9
        points = points[keep]
        line = int(mujoco.mjtGeom.mjGEOM_LINE)
        identity = np.eye(3).reshape(9)
        for a, b in itertools.pairwise(points):
            geom = self._new_geom()
            if geom is None:
                return
            mujoco.mjv_initGeom(geom, line, np.zeros(3), np.zeros(3), identity, PATH_RGBA)
            mujoco.mjv_connector(geom, line, self._path_width, a, b)
            geom.category = int(mujoco.mjtCatBit.mjCAT_DECOR)

    def _add_marker(self, point: np.ndarray) -> None:
        if not np.all(np.isfinite(point)):
            return
        geom = self._new_geom()
        if geom is None:
            return
        radius = self._marker_radius
        mujoco.mjv_initGeom(
            geom,
            int(mujoco.mjtGeom.mjGEOM_SPHERE),
            np.array([radius, radius, radius]),
            point,
            np.eye(3).reshape(9),
            PATH_RGBA,
        )
        geom.category = int(mujoco.mjtCatBit.mjCAT_DECOR)

    def _draw_overlay(
        self,
        t: float,
        tensions: np.ndarray | None,
        low: float,
        high: float,
        slack: float,
        bounds: tuple[float, float] | None = None,
    ) -> None:
        context = self._context
        assert context is not None
        font = int(mujoco.mjtFont.mjFONT_NORMAL)
        titles, values = ["t"], [f"{t:.3f} s"]
        if tensions is not None and tensions.size:
            finite = tensions[np.isfinite(tensions)]
            if finite.size:
                titles += ["T min", "T max"]
                values += [f"{finite.min():.4g} N", f"{finite.max():.4g} N"]
            n_slack = int(np.count_nonzero(~(tensions > slack)))
            if n_slack:
                titles.append("slack")
                values.append(f"{n_slack} of {tensions.size}")
        mujoco.mjr_overlay(
            font,
            int(mujoco.mjtGridPos.mjGRID_TOPLEFT),
            self._viewport,
            "\n".join(titles),
            "\n".join(values),
            context,
        )
        if tensions is None:
            return
        # colour bar above a "low … high N" label in the bottom-left corner
        label_height = int(context.charHeight) + 8
        mujoco.mjr_overlay(
            font,
            int(mujoco.mjtGridPos.mjGRID_BOTTOMLEFT),
            self._viewport,
            colour_bar_label(low, high, bounds),
            "",
            context,
        )
        bar_w = max(_BAR_STEPS, int(_BAR_WIDTH * self.width))
        bar_h = max(4, int(_BAR_HEIGHT * self.height))
        step = bar_w / _BAR_STEPS
        x0, y0 = 4, label_height + 4
        stops = len(TENSION_STOPS) - 1
        for k in range(_BAR_STEPS):
            x = (k + 0.5) / _BAR_STEPS * stops
            j = min(int(x), stops - 1)
            w = x - j
            rgb = (1.0 - w) * TENSION_STOPS[j] + w * TENSION_STOPS[j + 1]
            rect = mujoco.MjrRect(int(x0 + k * step), y0, int(np.ceil(step)), bar_h)
            mujoco.mjr_rectangle(rect, float(rgb[0]), float(rgb[1]), float(rgb[2]), 1.0)

    # ------------------------------------------------------------------------------ lifetime
    def close(self) -> None:
        """Free the MuJoCo and OpenGL contexts (idempotent)."""
        if self._context is not None:
            self._context.free()
            self._context = None
        if self._gl is not None:
            self._gl.free()
            self._gl = None

    def __enter__(self) -> FrameRenderer:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()

    def __del__(self) -> None:
        try:
            self.close()
        except Exception:  # interpreter shutdown: the GL library may be gone already
            pass
