"""Cost of recording in the control loop: foreground vs background (writer process) MCAP writing.

For each mode it runs a 4-cable planar robot (force-controlled cables, RK4) and records one
message per physics step, and reports:

* µs per record spent in the calling thread (inside ``Recorder.record``, plus ``close``),
* records/s of the whole loop (physics + record) and of a bare record loop (no physics),
* the bare ``mj_step`` time and the orjson share, for reference,
* whether both modes wrote byte-identical files.

Usage: ``python tools/bench_recording.py [--steps N] [--out DIR]``
"""

from __future__ import annotations

import argparse
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
import orjson

from cablesim.recording import Recorder

# A 2 m x 2 m frame with a 0.2 m square platform on planar joints, four tension-controlled cables.
MJCF = """
<mujoco model="bench_planar_4">
  <compiler angle="radian"/>
  <option timestep="0.001" integrator="RK4" gravity="0 -9.81 0"/>
  <worldbody>
    <site name="anchor_1" pos="-1 1 0"/><site name="anchor_2" pos="1 1 0"/>
    <site name="anchor_3" pos="1 -1 0"/><site name="anchor_4" pos="-1 -1 0"/>
    <body name="platform">
      <joint name="platform_x" type="slide" axis="1 0 0"/>
      <joint name="platform_y" type="slide" axis="0 1 0"/>
      <joint name="platform_yaw" type="hinge" axis="0 0 1"/>
      <inertial pos="0 0 0" mass="5" diaginertia="0.05 0.05 0.05"/>
      <site name="platform_center"/>
      <site name="attachment_1" pos="-0.1 0.1 0"/><site name="attachment_2" pos="0.1 0.1 0"/>
      <site name="attachment_3" pos="0.1 -0.1 0"/><site name="attachment_4" pos="-0.1 -0.1 0"/>
    </body>
  </worldbody>
  <tendon>
    <spatial name="cable_1"><site site="anchor_1"/><site site="attachment_1"/></spatial>
    <spatial name="cable_2"><site site="anchor_2"/><site site="attachment_2"/></spatial>
    <spatial name="cable_3"><site site="anchor_3"/><site site="attachment_3"/></spatial>
    <spatial name="cable_4"><site site="anchor_4"/><site site="attachment_4"/></spatial>
  </tendon>
  <actuator>
    <motor name="cable_1" tendon="cable_1" gear="-1" ctrlrange="0 200" ctrllimited="true"/>
    <motor name="cable_2" tendon="cable_2" gear="-1" ctrlrange="0 200" ctrllimited="true"/>
    <motor name="cable_3" tendon="cable_3" gear="-1" ctrlrange="0 200" ctrllimited="true"/>
    <motor name="cable_4" tendon="cable_4" gear="-1" ctrlrange="0 200" ctrllimited="true"/>
  </actuator>
</mujoco>
"""
CABLES = 4


def _setup() -> tuple[mujoco.MjModel, mujoco.MjData]:
    model = mujoco.MjModel.from_xml_string(MJCF)
    data = mujoco.MjData(model)
    # tensions that roughly hold the platform against gravity, with a small imbalance
    for i in range(1, CABLES + 1):
        data.actuator(f"cable_{i}").ctrl = 40.0 if i <= 2 else 10.0 + i
    return model, data


def _fields_reader(data: mujoco.MjData) -> Callable[[], dict[str, object]]:
    """Bind the named views once, as a control loop would; returns a record builder."""
    center = data.site("platform_center")
    body = data.body("platform")
    cables = [data.tendon(f"cable_{i}") for i in range(1, CABLES + 1)]
    motors = [data.actuator(f"cable_{i}") for i in range(1, CABLES + 1)]
    reference = np.array([0.0, 0.0, 0.0])
    identity = np.array([1.0, 0.0, 0.0, 0.0])

    def fields() -> dict[str, object]:
        length = np.array([c.length[0] for c in cables])
        tension = np.array([m.ctrl[0] for m in motors])
        return {
            "position": center.xpos,
            "orientation": body.xquat,
            "linear_velocity": body.cvel[3:],
            "angular_velocity": body.cvel[:3],
            "reference_position": reference,
            "reference_orientation": identity,
            "cable_length": length,
            "cable_rest_length": length,
            "tension": tension,
            "tension_command": tension,
            "solver_status": "optimal",
        }

    return fields


def _bench_mode(path: Path, steps: int, background: Any) -> dict[str, float]:
    model, data = _setup()
    fields = _fields_reader(data)
    in_record = 0.0
    start = time.perf_counter()
    recorder = Recorder(path, metadata={"robot": "bench_planar_4"}, background=background)
    opened = time.perf_counter()
    for _ in range(steps):
        mujoco.mj_step(model, data)
        f = fields()
        t0 = time.perf_counter()
        recorder.record("/cablesim/state", data.time, f)
        in_record += time.perf_counter() - t0
    loop_end = time.perf_counter()
    recorder.close()
    end = time.perf_counter()

    # bare record loop on the last record: the writer's throughput without physics in between
    bare_path = path.with_name(path.stem + "_bare.mcap")
    f = fields()
    with Recorder(bare_path, metadata={}, background=background) as bare:
        b0 = time.perf_counter()
        for i in range(steps):
            bare.record("/cablesim/state", i * 1e-3, f)
        b1 = time.perf_counter()
    b2 = time.perf_counter()
    return {
        "open_ms": (opened - start) * 1e3,
        "record_us": in_record / steps * 1e6,
        "close_ms": (end - loop_end) * 1e3,
        "calling_thread_us": (in_record + end - loop_end) / steps * 1e6,
        "loop_rate": steps / (end - opened),
        "bare_us": (b1 - b0) / steps * 1e6,
        "bare_rate": steps / (b2 - b0),
        "size_kB": path.stat().st_size / 1e3,
    }


def _bench_step(steps: int) -> tuple[float, float]:
    model, data = _setup()
    fields = _fields_reader(data)
    t0 = time.perf_counter()
    for _ in range(steps):
        mujoco.mj_step(model, data)
    t1 = time.perf_counter()
    record = {"t": 0.0, **fields()}
    options = orjson.OPT_SERIALIZE_NUMPY | orjson.OPT_SORT_KEYS
    for _ in range(steps):
        orjson.dumps(record, option=options)
    t2 = time.perf_counter()
    return (t1 - t0) / steps * 1e6, (t2 - t1) / steps * 1e6


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=20000)
    parser.add_argument("--out", type=Path, default=None, help="folder for the logs (temporary)")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        out = args.out or Path(tmp)
        step_us, dumps_us = _bench_step(args.steps)
        print(f"mj_step (RK4, 4 cables): {step_us:.2f} µs   orjson.dumps: {dumps_us:.2f} µs")
        results = {}
        for background in (False, "thread", "process"):
            mode = background or "foreground"
            results[mode] = r = _bench_mode(out / f"{mode}.mcap", args.steps, background)
            print(
                f"{mode:>10}: record() {r['record_us']:.2f} µs, close {r['close_ms']:.1f} ms, "
                f"calling thread {r['calling_thread_us']:.2f} µs/record; "
                f"loop {r['loop_rate']:.0f} steps/s; bare record loop {r['bare_us']:.2f} µs "
                f"({r['bare_rate']:.0f} records/s incl. close); open {r['open_ms']:.1f} ms; "
                f"{r['size_kB']:.0f} kB"
            )
        logs = [(out / f"{mode}.mcap").read_bytes() for mode in results]
        same = all(log == logs[0] for log in logs)
        print(f"byte-identical files: {same}")


if __name__ == "__main__":
    main()
