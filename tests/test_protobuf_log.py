"""The ``protobuf`` encoding of the cable-robot records against ``google.protobuf`` and against the
JSON encoding of the same run.

The references are independent of cablesim's encoder: ``google.protobuf``'s own parser (upb),
given the message class built from the ``FileDescriptorSet`` in the log's schema record, must
decode the block encoder's bytes to the values put in, bit for bit; and a seed scenario logged
once as JSON and once as protobuf must read back (``read_mcap``, ``cablesim plot``'s loader,
``cablesim info``, ``recover``) to equal records, exact doubles included.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
from google.protobuf import descriptor_pb2, descriptor_pool, message_factory
from test_mcap_writer import CABLESIM, REPO, SCENARIOS, encoded_text, ts_check

from cablesim.recording.errors import RecordingError
from cablesim.recording.info import describe
from cablesim.recording.protobuf import FIELD_NUMBERS, RecordEncoder, file_descriptor_set
from cablesim.recording.reader import read_contents, read_mcap
from cablesim.recording.recorder import ANALYTIC_TOPIC, STATE_TOPIC, Recorder
from cablesim.recording.recover import recover
from cablesim.recording.schema import SCHEMA_NAME
from cablesim.scenario import ScenarioError, parse_scenario

#: simulated time of each run [s]: a few compiled blocks (256 periods each) and chunks
DURATION = 0.6
#: the statuses the tension distribution reports, and two strings no status has
STATUSES = ("optimal", "fallback:least_violation", "pseudo_inverse:clamped", "", "ünïcode")
#: doubles whose bits a careless encoder loses: signed zero, subnormal, extremes, non-finite
SPECIAL = (-0.0, 5e-324, -1.7976931348623157e308, np.inf, -np.inf, np.nan, 1 / 3)


def message_class() -> type:
    """``cablesim.RobotRecord`` as google.protobuf builds it from the schema record's bytes."""
    files = descriptor_pb2.FileDescriptorSet.FromString(file_descriptor_set())
    pool = descriptor_pool.DescriptorPool()
    for proto in files.file:
        pool.Add(proto)
    return message_factory.GetMessageClass(pool.FindMessageTypeByName(SCHEMA_NAME))


def bits(values: object) -> np.ndarray:
    return np.asarray(values, dtype=np.float64).view(np.int64)


def robot_columns(shape: str) -> list[tuple[str, int, int]]:
    """(name, start, stop) of the numeric fields of the compiled loop's record rows: a 4-cable
    winch robot, and an 8-cable force-driven one with passive joints whose columns come in
    another order than the field numbers (a motor field of width 0: left out)."""
    from cablesim.compiled.loop import FIELDS, RecordLayout

    if shape == "winch4":
        layout = RecordLayout.for_robot(4, 3, 3, True, True, 0)
    else:
        layout = RecordLayout.for_robot(8, 2, 2, False, False, 2)
    columns = [
        (name, int(a), int(a + w))
        for name, a, w in zip(FIELDS, layout.start, layout.width, strict=True)
        if name != "solver_status"
    ]
    return columns if shape == "winch4" else columns[::-1]


@pytest.mark.parametrize("shape", ["winch4", "force8_passive"])
def test_google_protobuf_parses_the_encoders_bytes_to_the_same_values(shape: str) -> None:
    columns = robot_columns(shape)
    width = max(b for _, _, b in columns) + 1  # the status code's column stays unused
    rng = np.random.default_rng(7)
    n = 300
    rows = rng.normal(size=(n, width)) * 10.0 ** rng.integers(-300, 300, (n, 1))
    rows.flat[rng.choice(rows.size, size=60, replace=False)] = rng.choice(SPECIAL, size=60)
    statuses = [STATUSES[i] for i in rng.integers(0, len(STATUSES), n)]
    # a non-contiguous block (every other row of a larger array), as a stride would give
    wide = np.zeros((2 * n, rows.shape[1] + 1))
    wide[::2, 1:] = rows
    encoder = RecordEncoder(columns)
    payloads = encoder.encode(wide[::2, 1:], statuses)  # joined in Python
    # the block path's compiled copies give the same bytes
    names = list(dict.fromkeys(statuses))
    data, ends = encoder.packed(wide[::2, 1:], np.array([names.index(s) for s in statuses]), names)
    starts = [0, *ends[:-1].tolist()]
    assert [data[a:b].tobytes() for a, b in zip(starts, ends, strict=True)] == payloads
    parse = message_class().FromString
    for row, status, payload in zip(rows, statuses, payloads, strict=True):
        message = parse(payload)
        assert message.solver_status == status
        for name, start, stop in columns:
            value = getattr(message, name)
            if name == "t":
                assert bits(value) == bits(row[start])
            else:
                assert bits(list(value)).tolist() == bits(row[start:stop]).tolist(), name
        # nothing but the fields put in (an empty field decodes as absent)
        present = {f.name for f, _ in message.ListFields()}
        assert present <= {name for name, a, b in columns if b > a} | {"solver_status", "t"}


def test_field_numbers_and_types_of_the_schema() -> None:
    fields = {f.name: f for f in message_class().DESCRIPTOR.fields}
    assert {name: f.number for name, f in fields.items()} == FIELD_NUMBERS
    assert sorted(n for n, f in fields.items() if not f.is_repeated) == ["solver_status", "t"]
    assert fields["t"].type == fields["tension"].type == fields["tension"].TYPE_DOUBLE
    assert fields["solver_status"].type == fields["solver_status"].TYPE_STRING


def test_fields_without_a_protobuf_field_are_refused(tmp_path: Path) -> None:
    with pytest.raises(RecordingError, match=r"\['wind_speed'\] have no field.*encoding 'json'"):
        RecordEncoder([("t", 0, 1), ("wind_speed", 1, 2)])
    with Recorder(tmp_path / "x.mcap", metadata={}, encoding="protobuf") as recorder:
        with pytest.raises(RecordingError, match="wind_speed"):
            recorder.record(STATE_TOPIC, 0.0, {"wind_speed": [1.0], "solver_status": "optimal"})
    with pytest.raises(RecordingError, match="encoding must be one of json, protobuf"):
        Recorder(tmp_path / "y.mcap", metadata={}, encoding="cbor")  # type: ignore[arg-type]


def with_encoding(name: str, encoding: str) -> object:
    """The seed scenario ``name`` with ``[recording] encoding`` set."""
    return parse_scenario(encoded_text(name, encoding), path=SCENARIOS / f"{name}.toml")


def test_an_unknown_encoding_in_the_scenario_names_its_line() -> None:
    with pytest.raises(ScenarioError) as info:
        with_encoding("kntu_oscillation100", "cbor")
    (issue,) = info.value.issues
    text = (SCENARIOS / "kntu_oscillation100.toml").read_text()
    line = text.splitlines().index("[recording]") + 2
    assert (issue.line, issue.path) == (line, "recording.encoding")
    assert "json" in issue.reason and "protobuf" in issue.reason


def assert_same_log(a: object, b: object) -> None:
    assert list(a.fields) == list(b.fields)  # type: ignore[attr-defined]
    for name, values in a.fields.items():  # type: ignore[attr-defined]
        other = b.fields[name]  # type: ignore[attr-defined]
        assert values.dtype == other.dtype, name
        if values.dtype.kind == "f":  # exact doubles: equal bits (JSON logs write NaN as null)
            assert np.array_equal(values, other, equal_nan=True), name
            finite = np.isfinite(values)
            assert bits(values[finite]).tolist() == bits(other[finite]).tolist(), name
        else:
            assert values.tolist() == other.tolist(), name
    assert a.log_time.tolist() == b.log_time.tolist()  # type: ignore[attr-defined]


def protobufjs_check(path: Path) -> None:
    """Where node and the npm packages of ``check.sh`` are installed: protobufjs (Foxglove's
    protobuf library), given the log's descriptor set, decodes every record message to the
    values ``read_mcap`` gives, exact doubles included (JSON numbers are the doubles'
    shortest round-trip text)."""
    ts_check(path)  # installs the npm packages where node is present
    folder = Path(os.environ.get("MCAP_TS_DIR", "/tmp/mcap-ts"))
    if shutil.which("node") is None or not (folder / "node_modules" / "protobufjs").is_dir():
        return
    script = folder / "protobufjs_decode.mjs"
    shutil.copyfile(Path(__file__).with_name("protobufjs_decode.mjs"), script)
    done = subprocess.run(
        ["node", script.name, str(path.resolve())],
        cwd=folder,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert done.returncode == 0, done.stderr
    decoded: dict[str, list[dict[str, object]]] = {}
    for line in done.stdout.splitlines():
        message = json.loads(line)
        fields = {k: v for k, v in message["fields"].items() if v != []}  # absent arrays
        assert round(fields["t"] * 1e9) == int(message["log_time"])
        decoded.setdefault(message["topic"], []).append(fields)
    assert set(decoded) == {STATE_TOPIC, ANALYTIC_TOPIC}
    for topic, records in decoded.items():
        log = read_mcap(path, topic)
        assert len(records) == len(log)
        for name, values in log.fields.items():
            assert [r[name] for r in records] == values.tolist(), (topic, name)


# kntu_oscillation100: the compiled loop with the compiled analytic comparison (winch robot);
# trevisani2006_circle: the Python loop (its comparison has no kernel for force-driven cables)
@pytest.mark.parametrize("name", ["kntu_oscillation100", "trevisani2006_circle"])
def test_a_seed_scenario_reads_back_the_same_in_both_encodings(name: str, tmp_path: Path) -> None:
    from cablesim.plotting.source import load_source
    from cablesim.rendering.replay import LogReplay
    from cablesim.runner import run_scenario
    from cablesim.settling import settling_metrics

    paths = {}
    for encoding in ("json", "protobuf"):
        scenario = with_encoding(name, encoding)
        result = run_scenario(
            scenario, tmp_path / encoding, quiet=True, duration=DURATION, compare=True
        )
        assert result.status == "completed", result.message
        paths[encoding] = Path(result.path)
    contents = read_contents(paths["protobuf"])
    channels = {c.topic: c for c in contents.channels.values()}
    for topic in (STATE_TOPIC, ANALYTIC_TOPIC):
        assert channels[topic].message_encoding == "protobuf"
        assert contents.schemas[channels[topic].schema_id].encoding == "protobuf"
        json_log, protobuf_log = (
            read_mcap(paths["json"], topic),
            read_mcap(paths["protobuf"], topic),
        )
        assert len(json_log) > 0 and protobuf_log.encoding == "protobuf"
        assert_same_log(json_log, protobuf_log)
    # the scene stays JSON
    assert {
        c.message_encoding for t, c in channels.items() if t not in (STATE_TOPIC, ANALYTIC_TOPIC)
    } == {"json"}
    # cablesim plot's loader and cablesim info
    plotted = {e: load_source(p) for e, p in paths.items()}
    assert_same_log(plotted["json"].log, plotted["protobuf"].log)
    assert plotted["protobuf"].analytic is not None and plotted["json"].analytic is not None
    assert_same_log(plotted["json"].analytic, plotted["protobuf"].analytic)
    # the video replay's pose halfway through
    replays = {e: LogReplay(p) for e, p in paths.items()}
    middle = 0.5 * replays["json"].duration
    posed = {e: r.pose(r.state_at(middle)).qpos.tolist() for e, r in replays.items()}
    assert posed["json"] == posed["protobuf"]
    # the settling metrics of each log's records (as a sweep's table defines them)
    logs = {e: read_mcap(p) for e, p in paths.items()}
    settling = {
        e: settling_metrics(log.t, log["position"], log["reference_position"])
        for e, log in logs.items()
    }
    assert settling["json"] and settling["json"] == settling["protobuf"]
    info = describe(paths["protobuf"])
    assert "protobuf, cablesim.RobotRecord (protobuf)" in info and "tension[" in info
    protobufjs_check(paths["protobuf"])


def test_a_cut_protobuf_log_is_recovered(tmp_path: Path) -> None:
    from cablesim.runner import run_scenario

    scenario = with_encoding("kntu_oscillation100", "protobuf")
    result = run_scenario(scenario, tmp_path, quiet=True, duration=4.0)
    assert result.status == "completed", result.message
    whole = read_mcap(result.path)
    data = Path(result.path).read_bytes()
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(data[: len(data) * 2 // 3])  # what a killed writer leaves: no summary
    cut_log = read_mcap(cut)
    assert not cut_log.complete and 0 < len(cut_log) < len(whole)
    fixed = tmp_path / "fixed.mcap"
    done = subprocess.run(
        [*CABLESIM, "recover", str(cut), "-o", str(fixed)],
        cwd=REPO,
        capture_output=True,
        text=True,
    )
    assert done.returncode == 0, done.stderr
    assert (
        recover(cut, tmp_path / "again.mcap")
        == read_contents(fixed).summary.statistics.message_count
    )
    recovered = read_mcap(fixed)
    assert recovered.complete and recovered.encoding == "protobuf"
    assert_same_log(cut_log, recovered)
    prefix = whole.fields
    n = len(recovered)
    for name, values in recovered.fields.items():
        if values.dtype.kind == "f":
            assert np.array_equal(values, prefix[name][:n], equal_nan=True), name
        else:
            assert values.tolist() == prefix[name][:n].tolist(), name
    ts_check(fixed)


def test_a_message_encoding_no_reader_knows_is_a_clear_error(tmp_path: Path) -> None:
    from cablesim.recording.mcap_writer import McapWriter
    from cablesim.recording.recorder import open_output

    path = tmp_path / "cbor.mcap"
    writer = McapWriter(open_output(path), 1 << 16, library="test")
    schema = writer.add_schema(SCHEMA_NAME, "cbor-schema", b"")
    channel = writer.add_channel(STATE_TOPIC, "cbor", schema)
    writer.add_messages([channel], [0], [b"\xa0"])
    writer.finish()
    with pytest.raises(RecordingError, match=r"message encoding 'cbor' is not one cablesim reads"):
        read_mcap(path)
    assert "fields: not decoded" in describe(path)


def test_serve_advertises_and_replays_a_protobuf_log(tmp_path: Path) -> None:
    """``cablesim serve`` on a protobuf log: its record channels advertised with the protobuf
    schema (the descriptor set, base64 as the WebSocket protocol sends binary schemas) and
    their messages sent as logged."""
    import base64

    from test_live import logged, serve_in_a_loop

    from cablesim.runner import run_scenario

    scenario = with_encoding("kntu_oscillation100", "protobuf")
    result = run_scenario(scenario, tmp_path, quiet=True, duration=DURATION)
    assert result.status == "completed", result.message
    path = Path(result.path)
    got, _ = serve_in_a_loop(path, 1.0)
    channel = got.topic(STATE_TOPIC)
    assert (channel["encoding"], channel["schemaEncoding"]) == ("protobuf", "protobuf")
    assert channel["schemaName"] == SCHEMA_NAME
    assert base64.b64decode(channel["schema"]) == file_descriptor_set()
    assert got.topic("/cablesim/scene")["encoding"] == "json"
    raw = logged(path, STATE_TOPIC)
    received = got.messages[STATE_TOPIC]
    assert len(received) >= 10
    parse = message_class().FromString
    for stamp, payload, _ in received:
        assert payload == raw[stamp]
        assert round(parse(payload).t * 1e9) == stamp


@pytest.mark.parametrize("engine", ["compiled", "python"])
def test_a_live_run_publishes_its_protobuf_records(engine: str, tmp_path: Path) -> None:
    """``cablesim run --live`` with the protobuf encoding: the record channel advertised with
    the protobuf schema and each published message the logged bytes (the compiled loop's
    batches and the Python loop's single records)."""
    import base64

    from test_live import free_port, listen_to_run, logged, start

    scenario = tmp_path / "kntu_oscillation100.toml"
    scenario.write_text(encoded_text("kntu_oscillation100", "protobuf"))
    port = free_port()
    process = start(
        *("run", str(scenario), "--out", str(tmp_path), "--duration", "1.0", "--engine", engine),
        *("--live", "--port", str(port), "--rate", "1"),
    )
    got, _, _ = listen_to_run(process, port)
    path = tmp_path / "kntu_oscillation100.mcap"
    assert read_mcap(path).metadata["control_loop"].startswith(engine)
    channel = got.topic(STATE_TOPIC)
    assert (channel["encoding"], channel["schemaEncoding"]) == ("protobuf", "protobuf")
    assert base64.b64decode(channel["schema"]) == file_descriptor_set()
    raw = logged(path, STATE_TOPIC)
    received = got.messages[STATE_TOPIC]
    assert len(received) >= 10
    assert all(payload == raw[stamp] for stamp, payload, _ in received)


def test_protobuf_logs_are_the_same_bytes_in_every_writer_mode(tmp_path: Path) -> None:
    """The calling thread, the writer thread and the writer process write the same protobuf
    log (the process gets the schema, encodings and zstd level through its pipe); single
    records and a batch of the same records give the same file."""
    from test_recording import DT, make_record

    n = 700  # more than one 256 kB chunk of ~0.5 kB records
    files = []
    for mode in (False, "thread", "process"):
        path = tmp_path / f"{mode}.mcap"
        with Recorder(path, metadata={}, n_cables=4, background=mode, encoding="protobuf") as r:
            for i in range(n):
                r.record(STATE_TOPIC, i * DT, make_record(i))
        files.append(path.read_bytes())
    batch = tmp_path / "batch.mcap"
    with Recorder(batch, metadata={}, n_cables=4, encoding="protobuf") as r:
        payloads = [r.encode(i * DT, make_record(i)) for i in range(n)]
        channel = r.channel_id(STATE_TOPIC)
        r.record_batch([channel] * n, [round(i * DT * 1e9) for i in range(n)], payloads)
    files.append(batch.read_bytes())
    assert all(data == files[0] for data in files)
    log = read_mcap(batch)
    assert len(log) == n and log.encoding == "protobuf"
    expected = make_record(n - 1)
    for name in ("tension", "motor_torque", "passive_joint_angle"):
        assert bits(log[name][-1]).tolist() == bits(expected[name]).tolist(), name
    assert log["solver_status"][-1] == expected["solver_status"]
