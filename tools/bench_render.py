"""Rendering speed: frames per second rendered, encoded, and both, for each shipped robot.

    python tools/bench_render.py [--robot NAME ...] [--width 640] [--height 480] [--seconds 2]
                                 [--fps 30] [--camera iso] [--quality fast] [--json PATH]

For each robot a run is simulated with raw MuJoCo (platform launched with a push so that every
frame differs) and logged to a temporary MCAP; then

* ``render``: pose from the log + render + read back the pixels (no encoding);
* ``encode``: H.264 encoding of the rendered frames alone;
* ``render+encode``: :func:`cablesim.rendering.render_log` end to end (replay, render, encode,
  MP4 file).

Wall-clock rates depend on the machine and its load; the CPU milliseconds per frame (all threads)
are steadier. The target is ≥ 30 frames/s render+encode at 640×480
with the default ``fast`` quality on a CPU (Mesa llvmpipe).
"""

from __future__ import annotations

import argparse
import json
import platform
import sys
import tempfile
import time
from pathlib import Path

import mujoco
import numpy as np

from cablesim.assets import resolve_robot
from cablesim.recording import Recorder
from cablesim.rendering import FrameRenderer, LogReplay, configure_gl, frame_times, render_log
from cablesim.rendering.encoder import Mp4Writer

ROBOTS = ("kntu_cdrpm", "planar_elastic", "cddr_scara")
_RECORD_DT = 0.01  # [s] one record per 10 ms, finer than a 30 fps frame
_PUSH = {  # initial joint velocities that set each robot moving
    "kntu_cdrpm": ("platform_free", [0.5, 0.0, 0.3, 0.4, 0.3, 0.8]),
    "planar_elastic": ("platform_x", [1.0]),
    "cddr_scara": ("scara_shoulder", [0.3]),
}


def _cables(model: mujoco.MjModel) -> list[str]:
    names: list[str] = []
    while mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_TENDON, f"cable_{len(names) + 1}") >= 0:
        names.append(f"cable_{len(names) + 1}")
    return names


def simulate(robot: str, path: Path, seconds: float) -> Path:
    """Log a short run of ``robot`` (positions, orientations, lengths; tensions 0 … 100 N)."""
    scene = resolve_robot(robot, scene=True)
    model = mujoco.MjModel.from_xml_path(str(scene))
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    joint, qvel = _PUSH[robot]
    data.joint(joint).qvel[:] = qvel
    cables = _cables(model)
    for name in cables:
        if mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_ACTUATOR, name) >= 0:
            data.actuator(name).ctrl[0] = 100.0
    mujoco.mj_forward(model, data)
    xml = mujoco.MjSpec.from_file(str(scene)).to_xml().encode()
    steps = round(_RECORD_DT / model.opt.timestep)
    with Recorder(
        path,
        metadata={"robot": robot},
        attachments={"model.xml": ("application/xml", xml)},
        n_cables=len(cables),
    ) as recorder:
        n = round(seconds / _RECORD_DT)
        for k in range(n + 1):
            t = k * _RECORD_DT
            anchors = np.array([data.site(f"anchor_{i}").xpos for i in range(1, len(cables) + 1)])
            attach = np.array(
                [data.site(f"attachment_{i}").xpos for i in range(1, len(cables) + 1)]
            )
            length = np.linalg.norm(attach - anchors, axis=1)
            tension = 50.0 + 50.0 * np.sin(2 * np.pi * t + np.arange(len(cables)))
            recorder.record(
                "/cablesim/state",
                t,
                {
                    "position": data.site("platform_center").xpos.copy(),
                    "orientation": data.body("platform").xquat.copy(),
                    "linear_velocity": np.zeros(3),
                    "angular_velocity": np.zeros(3),
                    "reference_position": data.site("platform_center").xpos.copy(),
                    "reference_orientation": np.array([1.0, 0.0, 0.0, 0.0]),
                    "cable_length": length,
                    "cable_rest_length": length,
                    "tension": tension,
                    "tension_command": tension,
                    "solver_status": "optimal",
                },
            )
            if k < n:
                mujoco.mj_step(model, data, steps)
    return path


def bench_robot(robot: str, args: argparse.Namespace, folder: Path) -> dict[str, float | int | str]:
    log = simulate(robot, folder / f"{robot}.mcap", args.seconds)
    replay = LogReplay(log)
    times = frame_times(float(replay.t[0]), float(replay.t[-1]), args.fps)
    bounds = (0.0, 100.0)
    path = replay.reference_path()
    frames = []
    with FrameRenderer(
        replay.model,
        width=args.width,
        height=args.height,
        camera=args.camera,
        quality=args.quality,
    ) as renderer:
        backend = renderer.backend
        state = replay.state_at(float(times[0]))
        renderer.render(replay.pose(state))  # warm-up: shader compilation, buffer allocation
        wall0, cpu0 = time.perf_counter(), time.process_time()
        for t in times:
            state = replay.state_at(float(t))
            frames.append(
                renderer.render(
                    replay.pose(state),
                    time=float(t),
                    tensions=state.tension,
                    tension_range=bounds,
                    reference_path=path,
                    reference_point=state.reference_position,
                )
            )
        render_s = time.perf_counter() - wall0
        render_cpu = time.process_time() - cpu0
    wall0 = time.perf_counter()
    with Mp4Writer(folder / f"{robot}_encode.mp4", args.width, args.height, args.fps) as writer:
        for rgb in frames:
            writer.write(rgb)
    encode_s = time.perf_counter() - wall0
    cpu0 = time.process_time()
    result = render_log(
        log,
        folder / f"{robot}.mp4",
        camera=args.camera,
        width=args.width,
        height=args.height,
        fps=args.fps,
        quality=args.quality,
        tension_range=bounds,
    )
    full_cpu = time.process_time() - cpu0
    n = len(frames)
    return {
        "robot": robot,
        "frames": n,
        "backend": backend,
        "render_fps": n / render_s,
        "encode_fps": n / encode_s,
        "render_encode_fps": result.throughput,
        # CPU time of every thread of the process (llvmpipe and x264 run threads) per frame:
        # comparable between runs on a loaded machine, where the wall-clock rates are not
        "render_cpu_ms": 1e3 * render_cpu / n,
        "render_encode_cpu_ms": 1e3 * full_cpu / n,
        "mp4_bytes": (folder / f"{robot}.mp4").stat().st_size,
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--robot", action="append", choices=ROBOTS, help="(default: all)")
    parser.add_argument("--width", type=int, default=640)
    parser.add_argument("--height", type=int, default=480)
    parser.add_argument("--seconds", type=float, default=2.0, help="simulated time per robot [s]")
    parser.add_argument("--fps", type=float, default=30.0)
    parser.add_argument("--camera", default="iso")
    parser.add_argument("--quality", choices=("fast", "high"), default="fast")
    parser.add_argument("--json", metavar="PATH", help="also write the results as JSON")
    args = parser.parse_args(argv)
    configure_gl()

    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for robot in args.robot or ROBOTS:
            row = bench_robot(robot, args, Path(tmp))
            rows.append(row)
            print(
                f"{robot:15s} {row['frames']:4d} frames {args.width}×{args.height} "
                f"{args.quality} ({row['backend']}): render {row['render_fps']:6.1f} fps, "
                f"encode {row['encode_fps']:6.1f} fps, "
                f"render+encode {row['render_encode_fps']:6.1f} fps "
                f"(CPU {row['render_cpu_ms']:.1f} / {row['render_encode_cpu_ms']:.1f} ms per frame)"
            )
    if args.json:
        report = {
            "width": args.width,
            "height": args.height,
            "fps": args.fps,
            "camera": args.camera,
            "quality": args.quality,
            "machine": platform.processor() or platform.machine(),
            "python": sys.version.split()[0],
            "mujoco": mujoco.__version__,
            "results": rows,
        }
        Path(args.json).write_text(json.dumps(report, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
