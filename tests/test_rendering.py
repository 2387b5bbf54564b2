"""Headless rendering: videos of recorded and live runs, stills, visual aids, the GL backend.

The logs replayed here come from real simulations run in this file with raw MuJoCo (named
access) and written with :class:`cablesim.recording.Recorder`, so the replay is checked against
geometry the simulation produced, not against its own output. Frames are small (160×120) to keep
the file fast on a CPU renderer.
"""

from __future__ import annotations

import os
import subprocess
import sys
from fractions import Fraction
from pathlib import Path

import av
import mujoco
import numpy as np
import pytest

from cablesim.assets import resolve_robot
from cablesim.exceptions import CablesimError
from cablesim.recording import Recorder
from cablesim.rendering import (
    FrameRenderer,
    LogReplay,
    RenderError,
    VideoRecorder,
    configure_gl,
    frame_times,
    render_log,
    render_still,
)
from cablesim.rendering.backend import egl_problem
from cablesim.rendering.colors import SLACK_RGBA, TENSION_STOPS, tension_rgba
from cablesim.rendering.encoder import write_png
from cablesim.rendering.video import video_tension_range

ROOT = Path(__file__).resolve().parent.parent
W, H = 160, 120
DRIVES = {"kntu_cdrpm": "force", "planar_elastic": "elastic_winch", "cddr_scara": "rigid_pulley"}

#: Replayed platform point against the recorded one [m]: the pose solve stops at 1e-12 m and
#: interpolation at a record's own time is exact up to rounding, so 1e-9 m leaves ample room while
#: catching any wrong joint, sign or offset (mm and more).
POSE_TOL = 1e-9
#: The replay's model comes from the log's model.xml, which MuJoCo's XML writer stores with 6
#: significant digits: every anchor and attachment coordinate c may move by up to 5e-7·|c|. The
#: replayed cable lengths are compared within that bound (plus POSE_TOL).
XML_RELATIVE_ROUNDING = 5e-7
#: A frame is "not blank" when its pixel standard deviation exceeds this (0-255 scale): a uniform
#: frame has 0; the smallest scene here (cddr_scara at 160×120) gives ~15.
MIN_PIXEL_STD = 5.0
#: The moving runs below shift the platform by more than this many pixels on screen.
MIN_SHIFT_PX = 3.0
#: PSNR [dB] of a decoded H.264 frame against the frame rendered directly: x264 at crf 23 gives
#: ~30-40 dB on these flat scenes; a wrong frame (other time, other camera) gives < 20 dB.
MIN_PSNR_DB = 25.0


# ----------------------------------------------------------------------------- simulated logs
def _model(robot: str) -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_path(str(resolve_robot(robot, scene=True)))


def _cables(model: mujoco.MjModel) -> list[int]:
    out: list[int] = []
    while mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_TENDON, f"cable_{len(out) + 1}") >= 0:
        out.append(len(out) + 1)
    return out


def _reference_length(model: mujoco.MjModel) -> np.ndarray | None:
    try:
        return np.array(model.numeric("cablesim_reference_length").data, dtype=float)
    except KeyError:
        return None


def _record_fields(
    model: mujoco.MjModel, data: mujoco.MjData, drive: str, ref: np.ndarray
) -> dict[str, object]:
    """One record of the simulated state, every quantity read by name."""
    idx = _cables(model)
    anchors = np.array([data.site(f"anchor_{i}").xpos for i in idx])
    attachments = np.array([data.site(f"attachment_{i}").xpos for i in idx])
    length = np.linalg.norm(attachments - anchors, axis=1)
    if drive == "elastic_winch":
        l0 = _reference_length(model)
        assert l0 is not None
        rest = l0 + np.array([data.joint(f"winch_{i}").qpos[0] for i in idx])
        # tendon views have no spring fields in MuJoCo 4: index by the id looked up by name
        tid = [model.tendon(f"cable_{i}").id for i in idx]
        stretch = np.array([data.tendon(f"cable_{i}").length[0] for i in idx])
        stretch -= model.tendon_lengthspring[tid, 1]
        tension = model.tendon_stiffness[tid] * np.maximum(stretch, 0.0)
    elif drive == "force":
        rest = length
        tension = np.array([data.actuator(f"cable_{i}").ctrl[0] for i in idx])
    else:  # rigid pulleys at zero torque: the cables carry nothing (drawn slack)
        rest = length
        tension = np.zeros(len(idx))
    fields: dict[str, object] = {
        "position": data.site("platform_center").xpos.copy(),
        "orientation": data.body("platform").xquat.copy(),
        "linear_velocity": np.zeros(3),
        "angular_velocity": np.zeros(3),
        "reference_position": ref,
        "reference_orientation": np.array([1.0, 0.0, 0.0, 0.0]),
        "cable_length": length,
        "cable_rest_length": rest,
        "tension": tension,
        "tension_command": tension,
        "solver_status": "optimal",
    }
    scara = [
        model.joint(j).name for j in range(model.njnt) if model.joint(j).name.startswith("scara_")
    ]
    if scara:
        fields["orientation"] = np.array([1.0, 0.0, 0.0, 0.0])  # translational task
        fields["passive_joint_angle"] = np.array([data.joint(n).qpos[0] for n in scara])
    return fields


def simulate_log(robot: str, path: Path, duration: float = 1.0, record_dt: float = 0.01) -> Path:
    """Simulate ``robot`` moving for ``duration`` s and log it as the runner would."""
    model = _model(robot)
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    drive_name = DRIVES[robot]
    if robot == "kntu_cdrpm":
        # 100 N in every cable under gravity: the platform sinks and oscillates (paper 002);
        # launched sideways with a spin about a tilted axis, it also drifts and turns
        for i in _cables(model):
            data.actuator(f"cable_{i}").ctrl[0] = 100.0
        data.joint("platform_free").qvel[:] = [0.6, 0.0, 0.3, 0.4, 0.3, 0.8]
    elif robot == "cddr_scara":
        data.joint("scara_shoulder").qvel[0] = 0.3
        data.joint("scara_elbow").qvel[0] = -0.4
    # planar_elastic: released from its home equilibrium with a push, the elastic cables swing it
    if robot == "planar_elastic":
        data.joint("platform_x").qvel[0] = 1.0
        data.joint("platform_yaw").qvel[0] = 0.3
    mujoco.mj_forward(model, data)
    steps_per_record = round(record_dt / model.opt.timestep)
    n_records = round(duration / record_dt)
    p0 = data.site("platform_center").xpos.copy()
    spec = mujoco.MjSpec.from_file(str(resolve_robot(robot, scene=True)))
    with Recorder(
        path,
        metadata={"robot": robot},
        attachments={"model.xml": ("application/xml", spec.to_xml().encode())},
        n_cables=len(_cables(model)),
    ) as recorder:
        for k in range(n_records + 1):
            t = k * record_dt
            ref = p0 + np.array([0.1 * np.sin(2 * np.pi * t), 0.05 * t, 0.0])
            recorder.record("/cablesim/state", t, _record_fields(model, data, drive_name, ref))
            if k < n_records:
                mujoco.mj_step(model, data, steps_per_record)
    return path


@pytest.fixture(scope="module")
def logs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    folder = tmp_path_factory.mktemp("logs")
    return {
        r: simulate_log(r, folder / f"{r}.mcap")
        for r in ("kntu_cdrpm", "planar_elastic", "cddr_scara")
    }


def _decode(path: Path) -> tuple[list[np.ndarray], tuple[str, str, Fraction]]:
    with av.open(str(path)) as container:
        stream = container.streams.video[0]
        info = (stream.codec_context.name, stream.format.name, stream.average_rate)
        frames = [f.to_ndarray(format="rgb24") for f in container.decode(video=0)]
    return frames, info


def _platform_mask(model: mujoco.MjModel, seg: np.ndarray) -> np.ndarray:
    geoms = np.flatnonzero(model.geom_bodyid == model.body("platform").id)
    return (seg[..., 0] == int(mujoco.mjtObj.mjOBJ_GEOM)) & np.isin(seg[..., 1], geoms)


def _psnr(a: np.ndarray, b: np.ndarray) -> float:
    mse = float(np.mean((a.astype(float) - b.astype(float)) ** 2))
    return 10 * np.log10(255.0**2 / max(mse, 1e-12))


# ----------------------------------------------------------------------------- timing
def test_frame_times_follow_simulated_time() -> None:
    times = frame_times(0.0, 1.0, 30.0)
    assert len(times) == 30  # duration × fps, t = 0 included, t = duration not
    np.testing.assert_allclose(times, np.arange(30) / 30.0, rtol=0, atol=1e-15)
    assert len(frame_times(0.5, 1.0, 24.0)) == 12
    assert len(frame_times(0.0, 1.01, 30.0)) == 30  # a partial frame interval is not a frame
    assert len(frame_times(0.0, 0.1 * 3, 10.0)) == 3  # 0.30000000000000004 · 10 rounds to 3
    assert len(frame_times(0.0, 0.0, 30.0)) == 1
    with pytest.raises(ValueError):
        frame_times(0.0, 1.0, 0.0)


# ----------------------------------------------------------------------------- replay
@pytest.mark.parametrize("robot", ["kntu_cdrpm", "planar_elastic", "cddr_scara"])
def test_replay_reproduces_simulated_geometry(logs: dict[str, Path], robot: str) -> None:
    """Posing the model from position/orientation (and spools from L2) gives back the cable
    lengths the simulation had."""
    replay = LogReplay(logs[robot])
    recorded = replay.log["cable_length"]
    rest = replay.log["cable_rest_length"]
    idx = _cables(replay.model)
    original = _model(robot)
    length_tol = POSE_TOL + XML_RELATIVE_ROUNDING * np.array(
        [
            np.abs(original.site(f"anchor_{i}").pos).sum()
            + np.abs(original.site(f"attachment_{i}").pos).sum()
            for i in idx
        ]
    )
    worst = 0.0
    for k in (0, len(replay.t) // 3, len(replay.t) - 1):
        state = replay.state_at(float(replay.t[k]))
        if robot == "cddr_scara" and k > 0:
            state.passive_joint_angle = None  # the pose solve alone must find the SCARA pose
        data = replay.pose(state)
        lengths = np.array(
            [
                np.linalg.norm(data.site(f"attachment_{i}").xpos - data.site(f"anchor_{i}").xpos)
                for i in idx
            ]
        )
        worst = max(worst, float(np.max(np.abs(lengths - recorded[k]) / length_tol)))
        np.testing.assert_allclose(
            data.site("platform_center").xpos, replay.log["position"][k], atol=POSE_TOL
        )
        if robot == "planar_elastic":
            l0 = _reference_length(replay.model)
            assert l0 is not None
            payout = np.array([data.joint(f"winch_{i}").qpos[0] for i in idx])
            np.testing.assert_allclose(l0 + payout, rest[k], atol=POSE_TOL)
    assert worst < 1.0, f"{robot}: cable lengths off by {worst:.3g} × the rounding bound"


def test_replay_interpolates_between_records(logs: dict[str, Path]) -> None:
    replay = LogReplay(logs["kntu_cdrpm"])
    t0, t1 = float(replay.t[10]), float(replay.t[11])
    state = replay.state_at(0.25 * t0 + 0.75 * t1)
    p = replay.log["position"]
    np.testing.assert_allclose(state.position, 0.25 * p[10] + 0.75 * p[11], atol=1e-15)
    assert abs(np.linalg.norm(state.orientation) - 1.0) < 1e-12
    # clamped outside the recorded span
    np.testing.assert_allclose(replay.state_at(-1.0).position, p[0], atol=0)
    np.testing.assert_allclose(replay.state_at(99.0).position, p[-1], atol=0)


# ----------------------------------------------------------------------------- videos
def test_render_log_video_decodes_with_right_frames(logs: dict[str, Path], tmp_path: Path) -> None:
    out = tmp_path / "kntu.mp4"
    result = render_log(logs["kntu_cdrpm"], out, camera="front", width=W, height=H, fps=30)
    assert result.backend == configure_gl()
    if egl_problem() is None:
        assert result.backend == "egl"
    frames, (codec, pix_fmt, rate) = _decode(out)
    assert (codec, pix_fmt, rate) == ("h264", "yuv420p", 30)
    assert len(frames) == result.frames == 30  # 1 s × 30 fps
    assert frames[0].shape == (H, W, 3)
    assert min(float(f.std()) for f in frames) > MIN_PIXEL_STD

    # where the platform is in the first and last frame, from an ID render of the same poses
    replay = LogReplay(logs["kntu_cdrpm"])
    times = frame_times(float(replay.t[0]), float(replay.t[-1]), 30)
    with FrameRenderer(replay.model, width=W, height=H, camera="front") as renderer:
        first = _platform_mask(
            replay.model, renderer.segment(replay.pose(replay.state_at(times[0])))
        )
        last = _platform_mask(
            replay.model, renderer.segment(replay.pose(replay.state_at(times[-1])))
        )
        direct_last = renderer.render(
            replay.data,
            time=float(times[-1]),
            tensions=replay.state_at(times[-1]).tension,
            # the video's colours: the tensions the run carried, the bounds written beside them
            tension_range=video_tension_range(replay)[0],
            tension_bounds=video_tension_range(replay)[1],
            reference_path=replay.reference_path(),
            reference_point=replay.state_at(times[-1]).reference_position,
        )
    assert first.sum() > 4 and last.sum() > 4
    shift = np.linalg.norm(np.argwhere(first).mean(0) - np.argwhere(last).mean(0))
    assert shift > MIN_SHIFT_PX, f"platform moved {shift:.1f} px on screen"
    # the video shows that motion: the platform's first-frame pixels changed by the last frame
    only_first = first & ~last
    change = np.abs(frames[-1][only_first].astype(float) - frames[0][only_first].astype(float))
    assert change.mean() > 20.0
    assert _psnr(frames[-1], direct_last) > MIN_PSNR_DB


@pytest.mark.parametrize("robot", ["planar_elastic", "cddr_scara"])
def test_render_log_other_robots_track_camera(
    logs: dict[str, Path], tmp_path: Path, robot: str
) -> None:
    out = tmp_path / f"{robot}.mp4"
    result = render_log(logs[robot], out, camera="track", width=W, height=H, fps=10)
    frames, _ = _decode(out)
    assert len(frames) == result.frames == 10
    assert min(float(f.std()) for f in frames) > MIN_PIXEL_STD
    # the tracking camera keeps the platform near the image centre while it moves
    replay = LogReplay(logs[robot])
    with FrameRenderer(replay.model, width=W, height=H, camera="track") as renderer:
        for t in (replay.t[0], replay.t[-1]):
            mask = _platform_mask(
                replay.model, renderer.segment(replay.pose(replay.state_at(float(t))))
            )
            assert mask.any()
            centre = np.argwhere(mask).mean(0)
            assert np.all(np.abs(centre - [H / 2, W / 2]) < [0.2 * H, 0.2 * W]), centre


def test_video_recorder_live_run(tmp_path: Path) -> None:
    """A live run with a control period of 20 ms at 30 fps: frames follow simulated time."""
    model = _model("kntu_cdrpm")
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    for i in _cables(model):
        data.actuator(f"cable_{i}").ctrl[0] = 100.0
    mujoco.mj_forward(model, data)

    class Live:  # what the recorder reads from a robot: model and data
        pass

    live = Live()
    live.model, live.data = model, data  # type: ignore[attr-defined]
    period, duration = 0.02, 1.0
    tensions = np.full(len(_cables(model)), 100.0)
    out = tmp_path / "live.mp4"
    calls = []
    with VideoRecorder(
        live, out, camera="iso", width=W, height=H, fps=30, duration=duration
    ) as video:
        for k in range(round(duration / period) + 1):
            calls.append(
                video.capture(k * period, tensions=tensions, reference_position=np.zeros(3))
            )
            mujoco.mj_step(model, data, round(period / model.opt.timestep))
    result = video.close()
    assert result.backend == configure_gl()
    frames, (codec, pix_fmt, rate) = _decode(out)
    assert (codec, pix_fmt, rate) == ("h264", "yuv420p", 30)
    assert len(frames) == result.frames == 30 == sum(calls)
    assert max(calls) == 1  # a 20 ms period is shorter than a frame: never two frames per state
    assert min(float(f.std()) for f in frames) > MIN_PIXEL_STD
    assert _psnr(frames[0], frames[-1]) < 40.0  # the platform sank: the picture changed


def test_video_recorder_fills_frames_when_control_is_slow(tmp_path: Path) -> None:
    model = _model("cddr_scara")
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)

    class Live:
        pass

    live = Live()
    live.model, live.data = model, data  # type: ignore[attr-defined]
    with VideoRecorder(
        live, tmp_path / "slow.mp4", width=W, height=H, fps=25, duration=1.0
    ) as video:
        counts = [video.capture(k * 0.1) for k in range(11)]
    assert counts[0] == 1 and sum(counts) == 25  # 100 ms periods, 40 ms frames
    assert len(_decode(tmp_path / "slow.mp4")[0]) == 25


# ----------------------------------------------------------------------------- visual aids
def test_tension_colormap_and_slack_style() -> None:
    rgba, slack = tension_rgba(np.array([10.0, 100.0, 55.0, 0.0, np.nan, 500.0]), 10.0, 100.0)
    np.testing.assert_allclose(rgba[0, :3], TENSION_STOPS[0], atol=1e-6)
    np.testing.assert_allclose(rgba[1, :3], TENSION_STOPS[-1], atol=1e-6)
    np.testing.assert_allclose(rgba[2, :3], TENSION_STOPS[2], atol=1e-6)  # midpoint: middle stop
    np.testing.assert_allclose(rgba[5, :3], TENSION_STOPS[-1], atol=1e-6)  # clamped above
    assert slack.tolist() == [False, False, False, True, True, False]
    np.testing.assert_allclose(rgba[3], SLACK_RGBA)


def test_cables_drawn_in_tension_colours_and_slack_thin() -> None:
    model = _model("kntu_cdrpm")
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    m = len(_cables(model))
    tensions = np.linspace(0.0, 100.0, m)  # cable_1 slack, cable_m at the upper bound
    tendon = int(mujoco.mjtObj.mjOBJ_TENDON)
    with FrameRenderer(model, width=320, height=240, camera="front", overlay=False) as renderer:
        seg = renderer.segment(data)
        rgb = renderer.render(data, tensions=tensions, tension_range=(0.0, 100.0)).astype(float)
        widths: dict[str, float] = {}
        for i in range(renderer.scene.ngeom):
            geom = renderer.scene.geoms[i]
            if geom.objtype == tendon:
                widths.setdefault(model.tendon(geom.objid).name, float(geom.size[0]))
    high = rgb[(seg[..., 0] == tendon) & (seg[..., 1] == model.tendon(f"cable_{m}").id)]
    assert len(high) > 0
    assert high[:, 0].mean() > high[:, 2].mean() + 40  # red over blue at the upper bound
    low = rgb[(seg[..., 0] == tendon) & (seg[..., 1] == model.tendon("cable_2").id)]
    assert low[:, 2].mean() > low[:, 0].mean() + 40  # blue at the low end
    assert widths["cable_1"] < 0.5 * widths[f"cable_{m}"]  # slack: thin (and grey)


def test_reference_path_and_overlay_are_drawn() -> None:
    model = _model("kntu_cdrpm")
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    s = np.linspace(0, 2 * np.pi, 400)
    path = np.c_[0.8 * np.cos(s), np.zeros_like(s), 0.8 * np.sin(s)]
    with FrameRenderer(model, width=W, height=H, camera="front", overlay=False) as renderer:
        plain = renderer.render(data).astype(int)
        before = renderer.scene.ngeom
        with_path = renderer.render(data, reference_path=path, reference_point=path[0]).astype(int)
        added = renderer.scene.ngeom - before
    assert 2 <= added <= 302  # subsampled to at most 300 segments, plus the marker
    changed = np.abs(with_path - plain).sum(axis=2) > 60
    assert changed.sum() > 50
    # the changed pixels show the path's magenta (red and blue over green)
    px = with_path[changed]
    assert px[:, 0].mean() > px[:, 1].mean() and px[:, 2].mean() > px[:, 1].mean()
    with FrameRenderer(model, width=W, height=H, camera="front", overlay=True) as renderer:
        text = renderer.render(data, time=1.25, tensions=np.full(8, 50.0), tension_range=(0, 100))
    assert np.abs(text.astype(int) - plain).sum(axis=2).astype(bool)[: H // 3, : W // 2].sum() > 50


# ----------------------------------------------------------------------------- options
def test_large_frame_grows_offscreen_buffer_and_quality_switch() -> None:
    model = _model("cddr_scara")
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    assert model.vis.global_.offwidth < 1600
    shadow = int(model.vis.quality.shadowsize)
    with FrameRenderer(model, width=1600, height=200, camera="top") as renderer:
        rgb = renderer.render(data)
        assert not renderer.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW]
        assert not renderer.scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION]
    assert rgb.shape == (200, 1600, 3) and rgb.std() > MIN_PIXEL_STD
    assert model.vis.global_.offwidth >= 1600
    assert int(model.vis.quality.shadowsize) == shadow  # the model's own settings are kept
    with FrameRenderer(model, width=W, height=H, quality="high") as renderer:
        assert renderer.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW]
        assert renderer.render(data).std() > MIN_PIXEL_STD


def test_camera_presets_on_every_robot() -> None:
    for robot in ("kntu_cdrpm", "planar_elastic", "cddr_scara"):
        model = _model(robot)
        data = mujoco.MjData(model)
        mujoco.mj_forward(model, data)
        for camera in ("front", "top", "iso", "track"):
            with FrameRenderer(model, width=W, height=H, camera=camera, overlay=False) as r:
                seg = r.segment(data)
                # the robot is in view: its platform or its cables (planar_elastic's "top" camera
                # looks along its plane of motion, edge-on)
                cables = seg[..., 0] == int(mujoco.mjtObj.mjOBJ_TENDON)
                assert _platform_mask(model, seg).any() or cables.any(), (robot, camera)
                if camera in ("iso", "track"):
                    assert _platform_mask(model, seg).any(), (robot, camera)
    with pytest.raises(ValueError, match="no camera 'nope'"):
        FrameRenderer(model, width=64, height=48, camera="nope")


def test_odd_video_size_is_refused(logs: dict[str, Path], tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="even"):
        render_log(logs["cddr_scara"], tmp_path / "odd.mp4", width=161, height=120)


def test_still_png(tmp_path: Path) -> None:
    out = render_still("cddr_scara", tmp_path / "still.png", width=W, height=H)
    with av.open(str(out)) as container:
        image = next(container.decode(video=0)).to_ndarray(format="rgb24")
    assert image.shape == (H, W, 3) and image.std() > MIN_PIXEL_STD
    # the PNG holds the pixels exactly (lossless) as a direct render gives them
    model = _model("cddr_scara")
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    mujoco.mj_forward(model, data)
    with FrameRenderer(model, width=W, height=H, overlay=False) as renderer:
        np.testing.assert_array_equal(image, renderer.render(data))
    write_png(tmp_path / "tiny.png", np.zeros((3, 5, 3), np.uint8))
    assert (tmp_path / "tiny.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


# --------------------------------------------------------------------- command line, backend
def _run(args: list[str], env: dict[str, str] | None = None) -> subprocess.CompletedProcess[str]:
    full_env = {**os.environ, **(env or {})}
    return subprocess.run(
        [sys.executable, *args], capture_output=True, text=True, cwd=ROOT, env=full_env, timeout=120
    )


def test_command_line_renders_log_and_rejects_bad_camera(
    logs: dict[str, Path], tmp_path: Path
) -> None:
    out = tmp_path / "cli.mp4"
    done = _run(
        [
            "-m",
            "cablesim.rendering",
            str(logs["cddr_scara"]),
            "-o",
            str(out),
            "--width",
            "96",
            "--height",
            "64",
            "--fps",
            "5",
            "--camera",
            "top",
        ]
    )
    assert done.returncode == 0, done.stderr
    assert len(_decode(out)[0]) == 5
    bad = _run(
        ["-m", "cablesim.rendering", str(logs["cddr_scara"]), "-o", str(out), "--camera", "nope"]
    )
    assert bad.returncode == 2 and "no camera 'nope'" in bad.stderr


_PROBE = """
import warnings, json
warnings.simplefilter("always")
from cablesim.rendering import FrameRenderer, RenderError
import mujoco
m = mujoco.MjModel.from_xml_string("<mujoco><worldbody><geom size='1'/></worldbody></mujoco>")
d = mujoco.MjData(m); mujoco.mj_forward(m, d)
try:
    with warnings.catch_warnings(record=True) as caught:
        with FrameRenderer(m, width=32, height=24, camera="iso", overlay=False) as r:
            std = float(r.render(d).std())
    messages = [str(w.message) for w in caught]
    print(json.dumps({"backend": r.backend, "std": std, "warnings": messages}))
except RenderError as err:
    print(json.dumps({"error": str(err)}))
"""


def test_backend_is_chosen_before_mujoco_import() -> None:
    """Imported first, cablesim.rendering sets MUJOCO_GL; EGL is used where it works."""
    import json

    env = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "PYOPENGL_PLATFORM")}
    done = subprocess.run(
        [
            sys.executable,
            "-c",
            "import os, cablesim.rendering, mujoco; print(os.environ['MUJOCO_GL'])",
        ],
        capture_output=True,
        text=True,
        env=env,
        cwd=ROOT,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == ("egl" if egl_problem() is None else configure_gl())
    done = subprocess.run(
        [sys.executable, "-c", _PROBE],
        capture_output=True,
        text=True,
        env=env,
        cwd=ROOT,
        timeout=120,
    )
    out = json.loads(done.stdout.strip().splitlines()[-1])
    if egl_problem() is None:
        assert out["backend"] == "egl" and out["std"] > 0


def test_without_egl_falls_back_to_osmesa_or_says_what_to_install() -> None:
    """With no EGL vendor visible, OSMesa renders (with a warning) or RenderError names the fix."""
    import json

    env = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "PYOPENGL_PLATFORM")}
    env["__EGL_VENDOR_LIBRARY_FILENAMES"] = "/nonexistent/egl_vendor.json"  # glvnd finds no driver
    done = subprocess.run(
        [sys.executable, "-c", _PROBE],
        capture_output=True,
        text=True,
        env=env,
        cwd=ROOT,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr
    out = json.loads(done.stdout.strip().splitlines()[-1])
    from cablesim.rendering.backend import osmesa_problem

    if osmesa_problem() is None:
        assert out["backend"] == "osmesa" and out["std"] > 0
        assert any("apt-get install" in w for w in out["warnings"])
    else:
        assert "error" in out
        assert "libosmesa6" in out["error"] and "libegl1" in out["error"]
    assert issubclass(RenderError, CablesimError)
