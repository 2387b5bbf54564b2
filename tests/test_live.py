"""``cablesim run --live`` and ``cablesim serve``: a real Foxglove WebSocket server (foxglove-sdk)
in a subprocess, a WebSocket client of the test's own speaking the Foxglove protocol, and the MCAP
log the same run wrote as the reference for every message received."""

from __future__ import annotations

import asyncio
import json
import os
import re
import signal
import socket
import struct
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import orjson
import pytest
import websockets

from cablesim.live import SUBPROTOCOL, LiveServer
from cablesim.live.pacing import Decimator, Pacer
from cablesim.recording import read_mcap
from cablesim.recording.foxglove import SCENE_TOPIC
from cablesim.recording.reader import read_contents
from cablesim.recording.recorder import ANALYTIC_TOPIC, STATE_TOPIC

REPO = Path(__file__).resolve().parents[1]
SCENARIOS = REPO / "scenarios"
CABLESIM = [sys.executable, "-m", "cablesim.cli"]
#: the first run of the compiled loop in a fresh checkout compiles its kernels (~1-3 min on a
#: loaded 2-core machine); every wait below is bounded by this
START_WAIT = 400.0
#: wall time a test gives a finished process to exit [s]
EXIT_WAIT = 60.0
#: Foxglove WebSocket protocol, server → client binary opcodes (the SDK's ws-protocol)
OP_MESSAGE_DATA = 0x01
OP_TIME = 0x02
#: the live channels' state rate (cablesim.live.publisher.STATE_RATE_HZ), restated: the test
#: checks the spacing of the records it receives against it
STATE_RATE_HZ = 60.0
#: wait after an advertisement before subscribing [s] (see _client)
SUBSCRIBE_DELAY = 0.1


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@dataclass
class Received:
    """What a client saw: serverInfo, advertised channels by id, messages per topic."""

    server_info: dict[str, Any] = field(default_factory=dict)
    channels: dict[int, dict[str, Any]] = field(default_factory=dict)
    #: topic → [(timestamp [ns], payload, wall arrival [s])]
    messages: dict[str, list[tuple[int, bytes, float]]] = field(default_factory=dict)
    times: list[int] = field(default_factory=list)
    status: list[dict[str, Any]] = field(default_factory=list)

    def topic(self, name: str) -> dict[str, Any]:
        return next(c for c in self.channels.values() if c["topic"] == name)


async def _client(port: int, deadline: float, listen_for: float | None) -> Received:
    """Connect (retrying until the server is up), subscribe to every channel as it is advertised,
    collect until the server closes the connection, ``listen_for`` seconds after the first
    message, or ``deadline`` (monotonic)."""
    got = Received()
    ws = None
    while ws is None:
        try:
            ws = await websockets.connect(
                f"ws://127.0.0.1:{port}", subprotocols=[SUBPROTOCOL], open_timeout=5
            )
        except (OSError, websockets.exceptions.InvalidHandshake, asyncio.TimeoutError):
            if time.monotonic() > deadline:
                raise
            await asyncio.sleep(0.1)
    assert ws.subprotocol == SUBPROTOCOL
    first: float | None = None
    try:
        while True:
            now = time.monotonic()
            end = deadline if first is None or listen_for is None else first + listen_for
            if now >= min(deadline, end):
                break
            try:
                frame = await asyncio.wait_for(ws.recv(), min(deadline, end) - now)
            except (asyncio.TimeoutError, websockets.exceptions.ConnectionClosed):
                break
            if isinstance(frame, str):
                op = json.loads(frame)
                if op["op"] == "serverInfo":
                    got.server_info = op
                elif op["op"] == "advertise":
                    subs = []
                    for channel in op["channels"]:
                        got.channels[channel["id"]] = channel
                        subs.append({"id": channel["id"], "channelId": channel["id"]})
                    # foxglove-sdk 0.30 sends the advertisement of a new channel a moment before
                    # it accepts subscriptions to it ("subscribe to unknown channel" otherwise)
                    await asyncio.sleep(SUBSCRIBE_DELAY)
                    await ws.send(json.dumps({"op": "subscribe", "subscriptions": subs}))
                elif op["op"] == "status":
                    got.status.append(op)
                continue
            if frame[0] == OP_MESSAGE_DATA:
                sub, stamp = struct.unpack_from("<IQ", frame, 1)
                topic = got.channels[sub]["topic"]
                arrival = time.monotonic()
                got.messages.setdefault(topic, []).append((stamp, bytes(frame[13:]), arrival))
                if first is None:
                    first = arrival
            elif frame[0] == OP_TIME:
                got.times.append(struct.unpack_from("<Q", frame, 1)[0])
    finally:
        await ws.close()
    return got


def listen(port: int, timeout: float, listen_for: float | None = None) -> Received:
    return asyncio.run(_client(port, time.monotonic() + timeout, listen_for))


def logged(path: Path, topic: str) -> dict[int, bytes]:
    """log time [ns] → payload of ``topic`` in the MCAP file."""
    contents = read_contents(path, [topic])
    return {m.log_time: bytes(m.data) for m in contents.messages}


def schema_of(path: Path, topic: str) -> tuple[str, str]:
    contents = read_contents(path, [topic])
    channel = next(c for c in contents.channels.values() if c.topic == topic)
    schema = contents.schemas[channel.schema_id]
    return schema.name, schema.data.decode()


def check_channels(got: Received, path: Path, topics: list[str]) -> None:
    """Every log topic advertised with the log's schema name, schema text and encoding."""
    assert sorted(c["topic"] for c in got.channels.values()) == sorted(topics)
    for topic in topics:
        channel = got.topic(topic)
        name, text = schema_of(path, topic)
        assert channel["schemaName"] == name
        assert channel["schema"] == text
        assert channel["encoding"] == "json"
        assert channel["schemaEncoding"] == "jsonschema"


def check_state_messages(got: Received, path: Path, topic: str, rate: float) -> int:
    """Each state message received is the log's record at its time: same bytes, and decoded,
    the same fields and values as ``read_mcap`` gives; records spaced at the state rate."""
    log = read_mcap(path, topic)
    index = {int(ns): i for i, ns in enumerate(log.log_time)}
    raw = logged(path, topic)
    received = got.messages.get(topic, [])
    for stamp, payload, _ in received:
        assert stamp in index, f"{topic}: {stamp} ns is not a record time of the log"
        assert payload == raw[stamp]
        record = orjson.loads(payload)
        i = index[stamp]
        assert set(record) <= set(log.fields)
        for name, value in record.items():
            expect = log[name][i]
            if isinstance(value, str):
                assert value == expect
            else:
                np.testing.assert_array_equal(np.asarray(value, dtype=float), expect)
    stamps = np.array([s for s, _, _ in received], dtype=np.int64)
    assert np.all(np.diff(stamps) > 0)
    period_ns = int(np.min(np.diff(log.log_time)))
    interval_ns = rate / STATE_RATE_HZ * 1e9
    gaps = np.diff(stamps)
    # one per interval of simulated time: a gap is the interval rounded up to a record time
    assert np.all(gaps >= interval_ns - period_ns), gaps.min()
    return len(received)


def start(*args: str) -> subprocess.Popen[str]:
    return subprocess.Popen(
        [*CABLESIM, *args],
        cwd=REPO,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, "PYTHONPATH": str(REPO)},
    )


def finish(process: subprocess.Popen[str], timeout: float = EXIT_WAIT) -> tuple[str, str]:
    try:
        return process.communicate(timeout=timeout)
    finally:
        if process.poll() is None:
            process.kill()
            process.wait()


def port_is_free(port: int) -> bool:
    with socket.socket() as s:
        # a listening socket still refuses the bind; one in TIME_WAIT after a close does not
        s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            s.bind(("127.0.0.1", port))
        except OSError:
            return False
    return True


# ------------------------------------------------------------------------------------ run --live
def listen_to_run(process: subprocess.Popen[str], port: int) -> tuple[Received, str, str]:
    """What a client receives from a ``cablesim run --live`` on ``port`` until the run ends
    (exit 0); and the run's stdout and stderr."""
    try:
        got = listen(port, START_WAIT)
    except BaseException:
        process.kill()  # finish() below would wait for the run first
        process.wait()
        raise
    stdout, stderr = finish(process)  # kills the run should it not end in time
    assert process.returncode == 0, stderr
    return got, stdout, stderr


@pytest.mark.parametrize(
    ("scenario", "engine", "extra", "topics"),
    [
        # the compiled loop: records come in blocks of 256 periods from the writer thread
        ("trevisani2006_circle_slack", "compiled", (), [STATE_TOPIC, SCENE_TOPIC]),
        # the Python loop, with the analytic plant beside it on its own channel
        (
            "trevisani2006_circle",
            "python",
            ("--compare",),
            [STATE_TOPIC, SCENE_TOPIC, ANALYTIC_TOPIC],
        ),
    ],
)
def test_live_run_publishes_the_logged_records(
    tmp_path: Path, scenario: str, engine: str, extra: tuple[str, ...], topics: list[str]
) -> None:
    port = free_port()
    duration, rate = 1.5, 1.0
    process = start(
        "run",
        str(SCENARIOS / f"{scenario}.toml"),
        "--out",
        str(tmp_path),
        "--duration",
        str(duration),
        "--engine",
        engine,
        "--live",
        "--port",
        str(port),
        "--rate",
        str(rate),
        *extra,
    )
    got, stdout, stderr = listen_to_run(process, port)
    assert f"ws://127.0.0.1:{port}" in stderr
    assert f"ws://127.0.0.1:{port}" in stdout  # the summary
    path = tmp_path / f"{scenario}.mcap"
    assert read_mcap(path).metadata["control_loop"].startswith(engine)
    check_channels(got, path, topics)
    for topic in topics:
        if topic == SCENE_TOPIC:
            continue
        n = check_state_messages(got, path, topic, rate)
        # the client subscribes while the run starts: most of the 1.5 s at 60 Hz arrive
        assert n >= 0.5 * duration * STATE_RATE_HZ, (topic, n)
    scene = logged(path, SCENE_TOPIC)
    received = got.messages[SCENE_TOPIC]
    assert len(received) >= 0.5 * duration * 30.0
    for stamp, payload, _ in received:
        assert payload == scene[stamp]  # every scene frame the log has, as logged
    # paced to real time: the messages arrive spread over (at least most of) their sim time span
    state = got.messages[STATE_TOPIC]
    span_sim = (state[-1][0] - state[0][0]) * 1e-9
    span_wall = state[-1][2] - state[0][2]
    assert span_wall >= 0.8 * span_sim / rate, (span_wall, span_sim)
    # the server's clock is the simulated time of the state records
    assert got.times and set(got.times) >= {s for s, _, _ in state}
    assert port_is_free(port)  # the server stopped with the run


def test_live_without_a_viewer_logs_the_same_file(tmp_path: Path) -> None:
    """No client, --rate 0: the run completes and its log holds the same records as a run
    without --live."""
    scenario = str(SCENARIOS / "trevisani2006_circle_slack.toml")
    common = ["run", scenario, "--duration", "0.6", "--quiet"]
    port = free_port()
    live = start(
        *common, "--out", str(tmp_path / "live"), "--live", "--port", str(port), "--rate", "0"
    )
    _, stderr = finish(live, START_WAIT)
    assert live.returncode == 0, stderr
    plain = start(*common, "--out", str(tmp_path / "plain"))
    _, stderr = finish(plain, START_WAIT)
    assert plain.returncode == 0, stderr
    name = "trevisani2006_circle_slack.mcap"
    for topic in (STATE_TOPIC, SCENE_TOPIC):
        a, b = logged(tmp_path / "live" / name, topic), logged(tmp_path / "plain" / name, topic)
        assert len(a) > 100 if topic == STATE_TOPIC else len(a) > 10
        assert a == b
    assert port_is_free(port)


def test_live_on_a_busy_port_is_bad_input(tmp_path: Path) -> None:
    with LiveServer(port=0) as server:  # a live server already holds the port
        port = server.port
        process = start(
            "run",
            str(SCENARIOS / "kntu_freefall.toml"),
            "--out",
            str(tmp_path),
            "--live",
            "--port",
            str(port),
        )
        _, stderr = finish(process)
    assert process.returncode == 2
    assert f"port {port}" in stderr and "in use" in stderr
    assert "Traceback" not in stderr
    assert not (tmp_path / "kntu_freefall.mcap").exists()  # refused before the run


@pytest.mark.parametrize(
    ("flag", "value"), [("--rate", "-1"), ("--rate", "nan"), ("--port", "70000")]
)
def test_bad_live_options_are_bad_input(tmp_path: Path, flag: str, value: str) -> None:
    process = start(
        "run", str(SCENARIOS / "kntu_freefall.toml"), "--out", str(tmp_path), "--live", flag, value
    )
    _, stderr = finish(process)
    assert process.returncode == 2
    assert flag in stderr and "Traceback" not in stderr
    assert not (tmp_path / "kntu_freefall.mcap").exists()


def test_ctrl_c_stops_a_live_run_and_finalises_the_log(tmp_path: Path) -> None:
    port = free_port()
    out = tmp_path / "kntu_oscillation100.mcap"
    process = start(
        "run",
        str(SCENARIOS / "kntu_oscillation100.toml"),
        "--out",
        str(tmp_path),
        "--duration",
        "100",
        "--live",
        "--port",
        str(port),
    )
    try:
        deadline = time.monotonic() + START_WAIT
        while not out.exists() and time.monotonic() < deadline:
            time.sleep(0.05)
        assert out.exists(), "the run did not start"
        time.sleep(1.0)  # paced to real time, no viewer: inside the loop
        process.send_signal(signal.SIGINT)
        stdout, stderr = finish(process)
    finally:
        if process.poll() is None:
            process.kill()
            process.wait()
    assert process.returncode == 130, stderr
    assert "interrupted" in stdout and "SIGINT" in stderr
    log = read_mcap(out)
    assert log.complete
    # real time: about one simulated second in the second it ran, far from the 100 s asked
    assert 0.2 < log.t[-1] < 20.0
    assert port_is_free(port)


# ----------------------------------------------------------------------------------------- serve
@pytest.fixture(scope="module")
def recorded(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("serve")
    process = start("run", str(SCENARIOS / "kntu_freefall.toml"), "--out", str(folder), "--quiet")
    _, stderr = finish(process, START_WAIT)
    assert process.returncode == 0, stderr
    return folder / "kntu_freefall.mcap"


def serve_in_a_loop(path: Path, listen_for: float) -> tuple[Received, int]:
    """What a client receives in ``listen_for`` seconds of ``cablesim serve PATH --loop`` at
    real time, which Ctrl-C then stops (exit 130); and the port it served on."""
    port = free_port()
    process = start("serve", str(path), "--port", str(port), "--loop", "--rate", "1")
    try:
        got = listen(port, START_WAIT, listen_for=listen_for)
        process.send_signal(signal.SIGINT)
        _, stderr = finish(process)
    finally:
        if process.poll() is None:
            process.kill()
            process.wait()
    assert process.returncode == 130, stderr
    return got, port


def test_serve_replays_the_log_in_a_loop(recorded: Path) -> None:
    # the log is 0.5 s: 1.6 s of listening sees it start again at least twice
    got, port = serve_in_a_loop(recorded, 1.6)
    contents = read_contents(recorded)
    check_channels(got, recorded, sorted(c.topic for c in contents.channels.values()))
    assert "playbackControl" in got.server_info["capabilities"]
    log = read_mcap(recorded)
    # the log's time range, for the app's timeline
    first, last = int(log.log_time[0]), int(log.log_time[-1])
    assert got.server_info["dataStartTime"] == {"sec": first // 10**9, "nsec": first % 10**9}
    assert got.server_info["dataEndTime"] == {"sec": last // 10**9, "nsec": last % 10**9}
    state = got.messages[STATE_TOPIC]
    stamps = np.array([s for s, _, _ in state])
    restarts = int(np.sum(np.diff(stamps) < 0))
    assert restarts >= 2
    raw = logged(recorded, STATE_TOPIC)
    for stamp, payload, _ in state:
        assert payload == raw[stamp]
    # within one pass, the state rate's spacing and the log's values
    first_pass = Received(channels=got.channels, messages={STATE_TOPIC: []})
    for item in state:
        if first_pass.messages[STATE_TOPIC] and item[0] < first_pass.messages[STATE_TOPIC][-1][0]:
            break
        first_pass.messages[STATE_TOPIC].append(item)
    assert check_state_messages(first_pass, recorded, STATE_TOPIC, 1.0) >= 10
    scene = logged(recorded, SCENE_TOPIC)
    assert all(payload == scene[stamp] for stamp, payload, _ in got.messages[SCENE_TOPIC])
    assert len(log) == 501
    assert port_is_free(port)


def test_serve_without_loop_ends_and_bad_logs_are_bad_input(recorded: Path, tmp_path: Path) -> None:
    process = start("serve", str(recorded), "--port", str(free_port()), "--rate", "0")
    _, stderr = finish(process)
    assert process.returncode == 0, stderr
    bad = tmp_path / "bad.mcap"
    bad.write_bytes(b"not an mcap file")
    process = start("serve", str(bad), "--port", str(free_port()))
    _, stderr = finish(process)
    assert process.returncode == 2
    assert "bad.mcap" in stderr and "Traceback" not in stderr


OP_PLAYBACK_CONTROL = 0x03  # client → server (binary): the SDK's playback-control request


def playback_request(play: bool, speed: float, seek_ns: int | None, request_id: str) -> bytes:
    """The SDK's playback-control request: opcode, command (0 play, 1 pause), speed (f32),
    had_seek, seek time [ns], request id (u32 length + UTF-8)."""
    rid = request_id.encode()
    return (
        struct.pack(
            "<BBfBQI",
            OP_PLAYBACK_CONTROL,
            0 if play else 1,
            speed,
            seek_ns is not None,
            seek_ns or 0,
            len(rid),
        )
        + rid
    )


async def _control_session(port: int, deadline: float) -> dict[str, Any]:
    """Play a little, seek forward, pause, then play again from the start; the state stamps
    received in each phase."""
    ws = None
    while ws is None:
        try:
            ws = await websockets.connect(f"ws://127.0.0.1:{port}", subprotocols=[SUBPROTOCOL])
        except OSError:
            if time.monotonic() > deadline:
                raise
            await asyncio.sleep(0.1)
    state_id = None
    phases: dict[str, list[int]] = {"start": [], "seek": [], "pause": [], "replay": []}
    phase = "start"

    async def pump(seconds: float) -> None:
        nonlocal state_id
        end = min(deadline, time.monotonic() + seconds)
        while time.monotonic() < end:
            try:
                frame = await asyncio.wait_for(ws.recv(), end - time.monotonic())
            except asyncio.TimeoutError:
                return
            if isinstance(frame, str):
                op = json.loads(frame)
                if op["op"] == "advertise":
                    await asyncio.sleep(SUBSCRIBE_DELAY)
                    subs = [{"id": c["id"], "channelId": c["id"]} for c in op["channels"]]
                    await ws.send(json.dumps({"op": "subscribe", "subscriptions": subs}))
                    for c in op["channels"]:
                        if c["topic"] == STATE_TOPIC:
                            state_id = c["id"]
            elif frame[0] == OP_MESSAGE_DATA:
                sub, stamp = struct.unpack_from("<IQ", frame, 1)
                if sub == state_id:
                    phases[phase].append(stamp)

    try:
        while not phases["start"] or phases["start"][-1] < 100_000_000:  # 0.1 s played
            await pump(0.05)
            assert time.monotonic() < deadline
        phase = "seek"
        await ws.send(playback_request(True, 0.5, 400_000_000, "seek"))
        await pump(0.3)
        await ws.send(playback_request(False, 0.5, None, "pause"))
        await pump(0.2)  # what was on its way
        phase = "pause"
        await pump(0.5)
        phase = "replay"
        await ws.send(playback_request(True, 0.5, 0, "replay"))
        await pump(0.3)
    finally:
        await ws.close()
    return phases


def test_serve_answers_seek_pause_and_play(recorded: Path) -> None:
    port = free_port()
    process = start("serve", str(recorded), "--port", str(port), "--loop", "--rate", "0.5")
    try:
        phases = asyncio.run(_control_session(port, time.monotonic() + START_WAIT))
        process.send_signal(signal.SIGINT)
        _, stderr = finish(process)
    finally:
        if process.poll() is None:
            process.kill()
            process.wait()
    assert process.returncode == 130, stderr
    # the seek jumps from ~0.1 s to 0.4 s: a gap no run at 0.5x (0.5/60 s per record) makes
    seek = [t for t in phases["seek"] if t >= 400_000_000]
    assert seek, phases["seek"]
    assert seek[0] - 400_000_000 < 50_000_000
    assert phases["pause"] == []  # paused: nothing on the wire
    assert phases["replay"] and phases["replay"][0] < 100_000_000  # from the start again


# ------------------------------------------------------------------------------------ the parts
def test_decimator_lets_one_record_per_interval_through() -> None:
    # 1 kHz records, 60 Hz: slots at round(k / 60 s); the first record at or after each slot
    decimator = Decimator(1.0 / 60.0)
    stamps = [k * 1_000_000 for k in range(1001)]
    passed = [ns for ns in stamps if decimator.due(ns)]
    expected = sorted({min(ns for ns in stamps if ns >= round(k * 1e9 / 60)) for k in range(61)})
    assert passed == expected
    everything = Decimator(0.0)
    assert all(everything.due(ns) for ns in stamps)


def test_pacer_holds_simulated_time_to_the_clock() -> None:
    now = [0.0]

    def clock() -> float:
        return now[0]

    pacer = Pacer(0.5, clock=clock)
    pacer.start()
    assert pacer.delay(1.0) == pytest.approx(2.0)  # 1 s of simulation at half speed
    now[0] = 2.5
    assert pacer.delay(1.0) == pytest.approx(-0.5)
    assert Pacer(0.0, clock=clock).delay(1e9) == 0.0
    with pytest.raises(ValueError, match="rate"):
        Pacer(-1.0)


# ----------------------------------------------------------------------------------- the layout
LAYOUT = REPO / "docs" / "foxglove" / "cablesim.json"
#: task coordinates have at most 3 entries: (x, y, φ) planar, (x, y, z) spatial
TASK_DIMENSION = 3
_PATH = re.compile(r"^(?P<topic>/[\w/]+)\.(?P<field>\w+)(?:\[(?P<index>\d+)\])?$")


def _panels(node: Any) -> list[str]:
    """Panel ids of a layout tree (a mosaic of ``first``/``second`` nodes or a panel id)."""
    if isinstance(node, str):
        return [node]
    return _panels(node["first"]) + _panels(node["second"])


def test_layout_plots_fields_of_the_state_schema() -> None:
    from cablesim.assets import available_robots
    from cablesim.recording.schema import record_schema
    from cablesim.robot import Robot

    layout = json.loads(LAYOUT.read_text())
    config = layout["configById"]
    # every panel placed, every placed panel configured (tabs hold layouts of their own)
    placed = _panels(layout["layout"])
    for panel in list(placed):
        if panel.startswith("Tab!"):
            for tab in config[panel]["tabs"]:
                placed += _panels(tab["layout"])
    assert sorted(placed) == sorted(config)
    kinds = {panel.split("!")[0] for panel in config}
    assert {"3D", "Plot", "StateTransitions"} <= kinds
    assert config["3D!scene"]["topics"] == {SCENE_TOPIC: {"visible": True}}

    properties = record_schema()["properties"]
    most_cables = max(Robot.load(name).n_cables for name in available_robots())
    scripts = {node["sourceCode"] for node in layout["userNodes"].values()}
    script_outputs = {
        m.group(1): source
        for source in scripts
        for m in [re.search(r'export const output = "([^"]+)"', source)]
        if m
    }
    plotted: list[str] = [p["value"] for panel in config.values() for p in panel.get("paths", ())]
    assert len(plotted) > 20
    seen_fields = set()
    for value in plotted:
        m = _PATH.match(value)
        assert m, f"not a message path: {value}"
        topic, name, index = m["topic"], m["field"], m["index"]
        if topic in script_outputs:  # a user script's output: a field its output type declares
            assert re.search(rf"\b{name}: number", script_outputs[topic]), value
            continue
        assert topic in (STATE_TOPIC, ANALYTIC_TOPIC), value
        assert name in properties, f"{value}: no field {name!r} in the state schema"
        seen_fields.add(name)
        spec = properties[name]
        if index is None:
            assert spec["type"] in ("number", "string"), value
            continue
        assert spec["type"] == "array", value
        length = spec.get("maxItems")
        if name.startswith("task_"):
            length = TASK_DIMENSION
        elif length is None:  # per cable
            length = most_cables
        assert int(index) < length, value
    # what the layout promises: tension vs command per cable, motor torques, solver status
    assert {"tension", "tension_command", "motor_torque", "solver_status"} <= seen_fields
    for i in range(most_cables):
        assert f"{STATE_TOPIC}.tension[{i}]" in plotted
        assert f"{STATE_TOPIC}.tension_command[{i}]" in plotted
    # the tracking-error script reads state fields the schema has, from the state topic
    for source in scripts:
        assert 'inputs = ["/cablesim/state"]' in source
        for name in re.findall(r"record\.(\w+)", source):
            assert name in properties, name
