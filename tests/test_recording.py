"""MCAP trajectory logs: contract, round trip, determinism, damage and recovery.

Every check reads files back with mcap's own readers or the standard library's json where it can,
so the recorder is not checked against itself. Comparisons are exact: JSON numbers written by
orjson are the shortest repr of the float64 and parse back to the same bits.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
import threading
import time
from pathlib import Path
from typing import Any, Literal

import numpy as np
import orjson
import pytest
from mcap.reader import SeekingReader

from cablesim.recording import (
    ANALYTIC_TOPIC,
    SCHEMA_NAME,
    STATE_TOPIC,
    Recorder,
    RecordingError,
    describe,
    read_mcap,
    record_schema,
    recover,
    state_record,
    validate,
)
from cablesim.recording import recorder as recorder_module
from cablesim.state import RobotState

CABLES = 4
DT = 1e-3  # [s] control period of the synthetic runs
SMALL_CHUNK = 8 * 1024  # [bytes] ~8 records per chunk, so short runs still span many chunks
METADATA = {"robot": "test_planar_4", "timestep": "0.001", "integrator": "RK4", "git": "0" * 40}
SCENARIO = (
    'robot = "test_planar_4"\n# tension limits [N] — non-ASCII survives: φ, ω\nt_max = 200.0\n'
)
ATTACHMENTS = {
    "scenario.toml": ("application/toml", SCENARIO.encode()),
    "model.xml": ("application/xml", b'<mujoco model="m"><option timestep="0.001"/></mujoco>'),
}
REPO = Path(__file__).resolve().parents[1]
# [s] a killed run is given this long to write a few chunks; generous for a loaded 2-core machine
KILL_WAIT = 30.0
EXTRA_TOPIC = "/cablesim/extra"  # a channel of ready-made payloads (as the scene's)


def make_record(i: int, m: int = CABLES) -> dict[str, Any]:
    """A deterministic record: full-precision floats from a seeded generator."""
    rng = np.random.default_rng(i)
    q = rng.normal(size=4)
    return {
        "position": rng.normal(size=3),
        "orientation": q / np.linalg.norm(q),
        "linear_velocity": rng.normal(size=3),
        "angular_velocity": rng.normal(size=3),
        "reference_position": rng.normal(size=3),
        "reference_orientation": np.array([1.0, 0.0, 0.0, 0.0]),
        "cable_length": rng.uniform(0.5, 2.0, m),
        "cable_rest_length": rng.uniform(0.5, 2.0, m),
        "tension": rng.uniform(0.0, 200.0, m),
        "tension_command": rng.uniform(0.0, 200.0, m),
        "motor_angle": rng.normal(size=m),
        "motor_velocity": rng.normal(size=m),
        "motor_torque": rng.normal(size=m),
        "passive_joint_angle": rng.normal(size=2),
        "task_position": rng.normal(size=3),
        "solver_status": ("optimal", "clamped", "infeasible")[i % 3],
    }


def write_log(
    path: Path,
    n: int,
    *,
    background: bool | Literal["thread", "process"] = False,
    chunk_size: int = SMALL_CHUNK,
    analytic: bool = False,
) -> None:
    channels = (STATE_TOPIC, ANALYTIC_TOPIC) if analytic else (STATE_TOPIC,)
    with Recorder(
        path,
        metadata=METADATA,
        attachments=ATTACHMENTS,
        channels=channels,
        n_cables=CABLES,
        background=background,
        chunk_size=chunk_size,
    ) as rec:
        for i in range(n):
            rec.record(STATE_TOPIC, i * DT, make_record(i))
            if analytic:
                rec.record(ANALYTIC_TOPIC, i * DT, make_record(10_000 + i))


def assert_records(log: Any, first: int, count: int, offset: int = 0) -> None:
    """log holds exactly records first..first+count-1 of make_record(offset + i)."""
    assert len(log) == count
    np.testing.assert_array_equal(log.t, np.arange(first, first + count) * DT)
    expected = [make_record(offset + i) for i in range(first, first + count)]
    for name in expected[0]:
        values = [r[name] for r in expected]
        if isinstance(values[0], str):
            assert list(log[name]) == values, name
        else:
            assert np.array_equal(log[name], np.array(values)), name


def chunk_ends(path: Path) -> list[tuple[int, int]]:
    """(end offset of the chunk record [bytes], number of messages up to and including the chunk)
    per chunk, from the summary's chunk indexes and the message times they cover."""
    with path.open("rb") as f:
        reader = SeekingReader(f)
        summary = reader.get_summary()
        assert summary is not None
        times = sorted(m.log_time for _, _, m in reader.iter_messages())
    out = []
    for index in sorted(summary.chunk_indexes, key=lambda c: c.chunk_start_offset):
        end = index.chunk_start_offset + index.chunk_length
        out.append((end, sum(t <= index.message_end_time for t in times)))
    return out


def test_round_trip_is_exact_on_both_channels(tmp_path: Path) -> None:
    path = tmp_path / "run.mcap"
    write_log(path, 200, analytic=True)
    state = read_mcap(path)
    assert state.complete and state.topic == STATE_TOPIC
    assert state.topics == {STATE_TOPIC: 200, ANALYTIC_TOPIC: 200}
    assert_records(state, 0, 200)
    analytic = read_mcap(path, ANALYTIC_TOPIC)
    assert_records(analytic, 0, 200, offset=10_000)
    assert state["tension"].shape == (200, CABLES) and state["solver_status"].shape == (200,)
    with pytest.raises(KeyError, match="no field"):
        state["nonexistent"]
    with pytest.raises(RecordingError, match="no topic"):
        read_mcap(path, "/elsewhere")


def test_log_time_is_simulation_time_in_nanoseconds(tmp_path: Path) -> None:
    path = tmp_path / "times.mcap"
    # irregular times, including ones whose ns value needs rounding rather than truncation
    times = [0.0, 0.1 + 0.2, 0.7, 1.0 - 1e-12, 1.23456789012, 2.5, 1e3 / 3]
    with Recorder(path, metadata={}) as rec:
        for i, t in enumerate(times):
            rec.record(STATE_TOPIC, t, make_record(i))
    with path.open("rb") as f:
        messages = list(SeekingReader(f).iter_messages(log_time_order=False))
    assert len(messages) == len(times)
    for (_, channel, message), t in zip(messages, times, strict=True):
        assert channel.topic == STATE_TOPIC and channel.message_encoding == "json"
        record = json.loads(message.data)  # the standard library, not orjson
        assert record["t"] == t
        assert message.log_time == message.publish_time == round(t * 1e9)
    assert [m.sequence for _, _, m in messages] == list(range(len(times)))


# JSON Schema 2020-12 keywords (core, applicator, validation, meta-data vocabularies) and types
_KEYWORDS = {
    "$schema", "$id", "$ref", "$defs", "$comment", "title", "description", "default", "examples",
    "type", "enum", "const", "properties", "required", "additionalProperties", "items",
    "prefixItems", "minItems", "maxItems", "anyOf", "allOf", "oneOf", "not", "minimum", "maximum",
}  # fmt: skip
_TYPES = {"object", "array", "string", "number", "integer", "boolean", "null"}


def _check_schema_structure(schema: Any, where: str = "$") -> None:
    """The structural rules of the 2020-12 meta-schema for the keywords in use."""
    assert isinstance(schema, dict), where
    assert set(schema) <= _KEYWORDS, f"{where}: unknown keywords {set(schema) - _KEYWORDS}"
    kinds = schema.get("type", [])
    for kind in [kinds] if isinstance(kinds, str) else kinds:
        assert kind in _TYPES, f"{where}: type {kind}"
    for key in ("minItems", "maxItems"):
        if key in schema:
            assert isinstance(schema[key], int) and schema[key] >= 0, where
    if "required" in schema:
        assert len(set(schema["required"])) == len(schema["required"]), where
        assert set(schema["required"]) <= set(schema.get("properties", {})), where
    for name, sub in schema.get("properties", {}).items():
        _check_schema_structure(sub, f"{where}.{name}")
    for key in ("items", "additionalProperties"):
        if isinstance(schema.get(key), dict):
            _check_schema_structure(schema[key], f"{where}.{key}")
    for i, sub in enumerate(schema.get("anyOf", [])):
        _check_schema_structure(sub, f"{where}.anyOf[{i}]")


def test_schema_is_json_schema_and_every_record_validates(tmp_path: Path) -> None:
    path = tmp_path / "schema.mcap"
    write_log(path, 50, analytic=True)
    with path.open("rb") as f:
        reader = SeekingReader(f)
        summary = reader.get_summary()
        assert summary is not None
        (schema_record,) = summary.schemas.values()
        payloads = [json.loads(m.data) for _, _, m in reader.iter_messages()]
    assert schema_record.name == SCHEMA_NAME and schema_record.encoding == "jsonschema"
    schema = json.loads(schema_record.data)
    assert schema["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    _check_schema_structure(schema)
    assert len(payloads) == 100
    for payload in payloads:
        assert validate(payload, schema) == []
    try:  # the reference implementation, where it is installed
        import jsonschema
    except ImportError:
        pass
    else:
        jsonschema.Draft202012Validator.check_schema(schema)
        for payload in payloads:
            jsonschema.validate(payload, schema)

    # the validator rejects what the schema forbids, so the checks above can fail
    good = payloads[0]
    assert validate({k: v for k, v in good.items() if k != "tension"}, schema)
    assert validate({**good, "tension": good["tension"][:-1]}, schema)  # m is fixed to 4
    assert validate({**good, "position": [0.0, 1.0]}, schema)
    assert validate({**good, "solver_status": 3}, schema)
    assert validate({**good, "extra": "text"}, schema)  # extras must be numeric
    assert validate({**good, "t": True}, schema)
    # NaN is logged as null: the recorder's check admits it, the file's schema (what Foxglove
    # reads, one type per field) says number
    nullable = record_schema(n_cables=CABLES, nullable=True)
    assert validate({**good, "extra": [1.0, None]}, nullable) == []
    assert validate({**good, "tension": [1.0, None, 2.0, 3.0]}, nullable) == []
    assert validate({**good, "tension": [1.0, None, 2.0, 3.0]}, schema)
    assert validate(good, record_schema(n_cables=None)) == []


def test_foxglove_reads_the_record_schema() -> None:
    # Foxglove refuses a channel whose JSON Schema it cannot turn into message definitions
    from cablesim.recording.foxglove import foxglove_schema_errors

    for m in (None, 4, 8):
        schema = record_schema(n_cables=m)
        assert foxglove_schema_errors(schema) == []
        # every field a record carries is declared, so that Foxglove offers it in its panels
        assert {"task_position", "task_reference", "passive_joint_velocity"} <= set(
            schema["properties"]
        )
    assert foxglove_schema_errors(record_schema(nullable=True))  # the check can fail


def test_first_record_is_checked_against_the_schema(tmp_path: Path) -> None:
    with Recorder(tmp_path / "bad.mcap", metadata={}, n_cables=CABLES) as rec:
        record = make_record(0)
        del record["tension"]
        with pytest.raises(RecordingError, match="missing required field 'tension'"):
            rec.record(STATE_TOPIC, 0.0, record)
        with pytest.raises(RecordingError, match="expected at least 4"):
            rec.record(STATE_TOPIC, 0.0, {**make_record(0), "tension": np.zeros(3)})
        rec.record(STATE_TOPIC, 0.0, make_record(0))
        with pytest.raises(RecordingError, match="time went back"):
            rec.record(STATE_TOPIC, -DT, make_record(1))
        with pytest.raises(RecordingError, match="no channel"):
            rec.record(ANALYTIC_TOPIC, DT, make_record(1))
        with pytest.raises(RecordingError, match="finite"):
            rec.record(STATE_TOPIC, float("nan"), make_record(1))


def test_non_finite_values_read_back_as_nan(tmp_path: Path) -> None:
    path = tmp_path / "nan.mcap"
    record = make_record(0)
    record["tension"] = np.array([1.0, np.nan, np.inf, 2.0])
    with Recorder(path, metadata={}) as rec:
        rec.record(STATE_TOPIC, 0.0, record)
    tension = read_mcap(path)["tension"][0]
    np.testing.assert_array_equal(tension, [1.0, np.nan, np.nan, 2.0])


def test_attachments_and_metadata_round_trip(tmp_path: Path) -> None:
    path = tmp_path / "meta.mcap"
    write_log(path, 5)
    log = read_mcap(path)
    assert log.metadata == METADATA
    assert log.attachments == {name: data for name, (_, data) in ATTACHMENTS.items()}
    assert log.attachment_media_types == {name: mt for name, (mt, _) in ATTACHMENTS.items()}
    assert log.attachments["scenario.toml"].decode() == SCENARIO
    with path.open("rb") as f:  # and through mcap's own reader
        reader = SeekingReader(f)
        (metadata,) = reader.iter_metadata()
        attachments = {a.name: (a.media_type, a.data) for a in reader.iter_attachments()}
    assert metadata.name == "cablesim" and metadata.metadata == METADATA
    assert attachments == ATTACHMENTS
    with pytest.raises(RecordingError, match="str to str"):
        Recorder(tmp_path / "x.mcap", metadata={"timestep": 0.001})  # type: ignore[dict-item]
    assert not (tmp_path / "x.mcap").exists()


def test_a_log_that_replaces_one_is_a_new_file_and_a_link_is_written_through(
    tmp_path: Path,
) -> None:
    # a reader of the old log keeps reading the old file (its inode); the new log is whole
    path = tmp_path / "run.mcap"
    write_log(path, 5)
    old = path.read_bytes()
    with path.open("rb") as reader:
        write_log(path, 7)
        assert reader.read() == old
    assert_records(read_mcap(path), 0, 7)
    # a symbolic link: the file it names gets the log, the link stays a link
    target = tmp_path / "target.mcap"
    link = tmp_path / "link.mcap"
    write_log(target, 3)
    link.symlink_to(target)
    write_log(link, 4)
    assert link.is_symlink()
    assert_records(read_mcap(target), 0, 4)


@pytest.mark.skipif(os.geteuid() == 0, reason="root may write a read-only file")
def test_a_read_only_log_is_not_replaced(tmp_path: Path) -> None:
    path = tmp_path / "kept.mcap"
    write_log(path, 5)
    old = path.read_bytes()
    path.chmod(0o444)
    with pytest.raises(RecordingError, match=r"kept\.mcap"):
        write_log(path, 7)
    assert path.read_bytes() == old


def test_chunks_are_zstd_and_indexed(tmp_path: Path) -> None:
    path = tmp_path / "chunks.mcap"
    write_log(path, 300)
    with path.open("rb") as f:
        summary = SeekingReader(f).get_summary()
    assert summary is not None and summary.statistics is not None
    assert summary.statistics.message_count == 300
    assert len(summary.chunk_indexes) > 10  # 300 records of ~1.3 kB in 8 kB chunks
    for index in summary.chunk_indexes:
        assert index.compression == "zstd"
        assert index.compressed_size < index.uncompressed_size
        assert index.message_index_offsets  # message indexes written per chunk
    assert summary.statistics.message_start_time == 0
    assert summary.statistics.message_end_time == round(299 * DT * 1e9)


def test_background_writes_the_same_bytes_as_foreground(tmp_path: Path) -> None:
    foreground, background = tmp_path / "fg.mcap", tmp_path / "bg.mcap"
    write_log(foreground, 400, analytic=True)
    write_log(background, 400, analytic=True, background="process")
    assert foreground.read_bytes() == background.read_bytes()
    threaded = tmp_path / "thread.mcap"
    write_log(threaded, 400, analytic=True, background="thread")
    assert foreground.read_bytes() == threaded.read_bytes()
    # payloads depend on the values only, not on the order fields were put in the dict
    shuffled = tmp_path / "shuffled.mcap"
    with Recorder(
        shuffled,
        metadata=METADATA,
        attachments=ATTACHMENTS,
        n_cables=CABLES,
        chunk_size=SMALL_CHUNK,
    ) as rec:
        for i in range(400):
            record = make_record(i)
            rec.record(STATE_TOPIC, i * DT, dict(reversed(list(record.items()))))
    state_only = tmp_path / "state_only.mcap"
    write_log(state_only, 400)
    assert shuffled.read_bytes() == state_only.read_bytes()


@pytest.mark.parametrize("background", [False, "thread", "process"])
def test_a_batch_writes_the_bytes_of_one_record_at_a_time(
    tmp_path: Path, background: bool | Literal["thread", "process"]
) -> None:
    # record_batch with the payloads record() writes, interleaved with an extra channel as the
    # compiled loop logs a block: the file of record_json and record_raw one at a time
    options = orjson.OPT_SERIALIZE_NUMPY | orjson.OPT_SORT_KEYS
    messages = []
    for i in range(300):
        for topic, seed in ((STATE_TOPIC, i), (ANALYTIC_TOPIC, 10_000 + i)):
            payload = orjson.dumps({"t": i * DT, **make_record(seed)}, option=options)
            messages.append((topic, i, payload))
        if i % 7 == 0:
            messages.append((EXTRA_TOPIC, i, b'{"frame": %d}' % i))
    paths = {}
    for how in ("single", "batch"):
        paths[how] = tmp_path / f"{how}.mcap"
        with Recorder(
            paths[how],
            metadata=METADATA,
            attachments=ATTACHMENTS,
            channels=(STATE_TOPIC, ANALYTIC_TOPIC),
            n_cables=CABLES,
            background=background,
            chunk_size=SMALL_CHUNK,
            extra_channels={EXTRA_TOPIC: ("extra.Schema", b"{}")},
        ) as rec:
            if how == "single":
                for topic, i, payload in messages:
                    if topic == EXTRA_TOPIC:
                        rec.record_raw(topic, round(i * DT * 1e9), payload)
                    else:
                        rec.record_json(topic, i * DT, payload)
            else:
                for start in range(0, len(messages), 250):  # blocks, cut anywhere
                    block = messages[start : start + 250]
                    rec.record_batch(
                        [rec.channel_id(topic) for topic, _, _ in block],
                        [round(i * DT * 1e9) for _, i, _ in block],
                        [payload for _, _, payload in block],
                    )
            assert rec.message_count == 600
    assert paths["batch"].read_bytes() == paths["single"].read_bytes()


def test_a_batch_is_checked_as_single_records_are(tmp_path: Path) -> None:
    good = orjson.dumps({"t": 0.0, **make_record(0)}, option=orjson.OPT_SERIALIZE_NUMPY)
    with Recorder(tmp_path / "checked.mcap", metadata=METADATA, n_cables=CABLES) as rec:
        state = rec.channel_id(STATE_TOPIC)
        assert rec.topic(state) == STATE_TOPIC
        with pytest.raises(RecordingError, match="no channel"):
            rec.channel_id("/nowhere")
        with pytest.raises(RecordingError, match="no channel id 9"):
            rec.topic(9)
        with pytest.raises(RecordingError, match="no channel ids"):
            rec.record_batch([state, 9], [0, 1], [good, good])
        with pytest.raises(RecordingError, match="differ in length"):
            rec.record_batch([state], [0, 1], [good])
        with pytest.raises(RecordingError, match="does not match the schema"):
            rec.record_batch([state], [0], [b'{"t": 0.0, "position": "here"}'])
        with pytest.raises(RecordingError, match="time went back in the batch"):
            rec.record_batch([state, state], [5, 4], [good, good])
        rec.record_batch([state, state], [5, 6], [good, good])
        with pytest.raises(RecordingError, match="time went back from"):
            rec.record_batch([state], [4], [good])
        assert rec.message_count == 2
    assert len(read_mcap(tmp_path / "checked.mcap")) == 2


def test_truncated_file_is_read_and_recovered(tmp_path: Path) -> None:
    path = tmp_path / "full.mcap"
    write_log(path, 200)
    data = path.read_bytes()
    ends = chunk_ends(path)
    first_chunk = ends[0][0]
    for fraction in (0.23, 0.5, 0.81):
        cut = int(len(data) * fraction)
        # a message is readable when its whole chunk is there
        expected = max((n for end, n in ends if end <= cut), default=0)
        cut_path = tmp_path / f"cut_{fraction}.mcap"
        cut_path.write_bytes(data[:cut])
        log = read_mcap(cut_path)
        assert not log.complete and log.damage
        assert len(log) == expected > 0
        assert_records(log, 0, len(log))
        assert log.metadata == METADATA
        out = tmp_path / f"recovered_{fraction}.mcap"
        assert recover(cut_path, out) == len(log)
        with out.open("rb") as f:
            summary = SeekingReader(f).get_summary()
        assert summary is not None and summary.statistics is not None
        assert summary.statistics.message_count == len(log)
        assert summary.chunk_indexes and all(c.compression == "zstd" for c in summary.chunk_indexes)
        recovered = read_mcap(out)
        assert recovered.complete and recovered.metadata == METADATA
        assert recovered.attachments == log.attachments
        assert_records(recovered, 0, len(log))
    assert first_chunk < len(data) * 0.23  # the cuts above did land after some chunks

    # cut before the first chunk: attachments and metadata are there, no messages
    early = tmp_path / "early.mcap"
    early.write_bytes(data[: first_chunk - 10])
    assert recover(early, tmp_path / "early_recovered.mcap") == 0
    assert "no summary" in describe(early)

    # in place: the file is replaced by its indexed version
    in_place = tmp_path / "in_place.mcap"
    in_place.write_bytes(data[: len(data) // 2])
    n = len(read_mcap(in_place))
    assert recover(in_place, in_place) == n
    assert read_mcap(in_place).complete

    not_mcap = tmp_path / "not.mcap"
    not_mcap.write_bytes(b"plain text, not a log")
    with pytest.raises(RecordingError, match="not an MCAP file"):
        read_mcap(not_mcap)


_CHILD = textwrap.dedent(
    """
    import sys, time
    sys.path[:0] = [{tests!r}, {repo!r}]
    from test_recording import ATTACHMENTS, CABLES, DT, METADATA, SMALL_CHUNK, make_record
    from cablesim.recording import Recorder
    rec = Recorder({path!r}, metadata=METADATA, attachments=ATTACHMENTS, n_cables=CABLES,
                   chunk_size=SMALL_CHUNK, background={background})
    i = 0
    while True:
        rec.record("/cablesim/state", i * DT, make_record(i))
        i += 1
        if i == 1000:
            print("ready", flush=True)
        if i > 1000:
            time.sleep(1e-4)
    """
)


def _run_and_kill(path: Path, background: bool) -> None:
    code = _CHILD.format(
        tests=str(REPO / "tests"), repo=str(REPO), path=str(path), background=background
    )
    child = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    try:
        assert child.stdout is not None
        assert child.stdout.readline().strip() == "ready"
        time.sleep(0.2)
    finally:
        child.send_signal(signal.SIGKILL)
        child.wait()


def test_killed_writer_leaves_a_recoverable_file(tmp_path: Path) -> None:
    path = tmp_path / "killed.mcap"
    _run_and_kill(path, background=False)
    log = read_mcap(path)
    assert not log.complete
    assert len(log) >= 1000 - recorder_module.DEFAULT_BATCH - 10  # at most a batch + a chunk lost
    assert_records(log, 0, len(log))
    out = tmp_path / "recovered.mcap"
    saved = recover(path, out)
    assert saved == len(log)
    # the file holds whole chunks: the count is a chunk boundary of the same records written fully
    reference = tmp_path / "reference.mcap"
    write_log(reference, saved + 100)
    assert saved in [n for _, n in chunk_ends(reference)]
    recovered = read_mcap(out)
    assert recovered.complete and recovered.attachments == read_mcap(reference).attachments
    assert_records(recovered, 0, saved)


def test_killed_recording_process_lets_the_writer_process_finish(tmp_path: Path) -> None:
    path = tmp_path / "killed_bg.mcap"
    _run_and_kill(path, background=True)
    # the writer process sees the pipe close, writes what it received and the summary
    deadline = time.monotonic() + KILL_WAIT
    while not path.read_bytes().endswith(b"\x89MCAP0\r\n") or path.stat().st_size < 100:
        assert time.monotonic() < deadline, "writer process did not finish the file"
        time.sleep(0.05)
    time.sleep(0.05)
    log = read_mcap(path)
    assert log.complete
    assert len(log) >= 1000 - recorder_module.DEFAULT_BATCH  # batches sent before "ready"
    assert_records(log, 0, len(log))


@pytest.mark.parametrize("background", [False, "thread", "process"])
@pytest.mark.parametrize("source", ["in_loop", "timer"])
def test_close_from_a_signal_handler_finalises_the_file(
    tmp_path: Path, background: bool | Literal["thread", "process"], source: str
) -> None:
    """SIGINT whose handler closes the log: sent at a known record, or from another thread at an
    arbitrary moment (often while a batch is being written, which must not be torn)."""
    path = tmp_path / "sigint.mcap"
    rec = Recorder(path, metadata=METADATA, background=background, chunk_size=SMALL_CHUNK)
    stop_at = 333  # not a multiple of the batch: records are still queued when it arrives

    def handler(signum: int, frame: Any) -> None:
        rec.close()
        rec.close()  # idempotent
        raise KeyboardInterrupt

    returned = 0
    old = signal.signal(signal.SIGINT, handler)
    timer = threading.Timer(0.05, os.kill, (os.getpid(), signal.SIGINT))
    try:
        if source == "timer":
            timer.start()
        with pytest.raises(KeyboardInterrupt):
            for i in range(1_000_000):
                rec.record(STATE_TOPIC, i * DT, make_record(i % 1000))
                returned += 1
                if source == "in_loop" and i == stop_at:
                    os.kill(os.getpid(), signal.SIGINT)
    finally:
        timer.cancel()
        signal.signal(signal.SIGINT, old)
    assert rec.closed
    rec.close()
    with pytest.raises(RecordingError, match="closed"):
        rec.record(STATE_TOPIC, 1e6, make_record(0))
    log = read_mcap(path)
    assert log.complete
    if source == "in_loop":
        assert len(log) == stop_at + 1 == returned
    else:
        # the record in flight when the signal came is either in the log or not, never torn
        assert returned > 0 and len(log) in (returned, returned + 1)
    np.testing.assert_array_equal(log.t, np.arange(len(log)) * DT)
    expected = [make_record(i % 1000) for i in range(len(log))]
    for name in ("tension", "position", "motor_torque"):
        assert np.array_equal(log[name], np.array([r[name] for r in expected])), name
    assert list(log["solver_status"]) == [r["solver_status"] for r in expected]


def test_output_problems_raise_before_anything_is_written(tmp_path: Path) -> None:
    missing = tmp_path / "no_such_dir" / "run.mcap"
    with pytest.raises(RecordingError, match="does not exist"):
        Recorder(missing, metadata={})
    assert not missing.parent.exists()
    with pytest.raises(RecordingError, match="is a directory"):
        Recorder(tmp_path, metadata={})
    if os.geteuid() == 0:
        # root writes through permission bits; sysfs refuses new files even to root
        locked = Path("/sys/cablesim_run.mcap")
        if not Path("/sys").is_dir():
            pytest.skip("no unwritable directory for root on this system")
    else:
        (tmp_path / "locked").mkdir(mode=0o500)
        locked = tmp_path / "locked" / "run.mcap"
    with pytest.raises(RecordingError, match=f"cannot write {locked}: Permission denied"):
        Recorder(locked, metadata={}, background=True)
    assert not locked.exists()
    made = tmp_path / "made" / "deep" / "run.mcap"
    with Recorder(made, metadata={}, make_dirs=True) as rec:
        rec.record(STATE_TOPIC, 0.0, make_record(0))
    assert len(read_mcap(made)) == 1


def test_describe_lists_topics_counts_duration_and_fields(tmp_path: Path) -> None:
    path = tmp_path / "info.mcap"
    write_log(path, 101, analytic=True)
    text = describe(path)
    assert f"{STATE_TOPIC}  101 messages" in text and f"{ANALYTIC_TOPIC}  101 messages" in text
    assert "duration: 0.1 s" in text
    assert "zstd" in text and SCHEMA_NAME in text
    assert "tension[4]" in text and "position[3]" in text and "solver_status" in text
    assert "scenario.toml" in text and "application/xml" in text and "robot=test_planar_4" in text
    assert "no summary" not in text


def test_state_record_follows_the_drive() -> None:
    m = CABLES
    common: dict[str, Any] = {
        "t": 0.5,
        "task_position": np.array([0.1, 0.2, 0.3]),
        "task_velocity": np.zeros(3),
        "position": np.array([0.1, 0.2, 0.0]),
        "orientation": np.array([1.0, 0.0, 0.0, 0.0]),
        "linear_velocity": np.zeros(3),
        "angular_velocity": np.zeros(3),
        "cable_length": np.ones(m),
        "cable_velocity": np.zeros(m),
        "cable_rest_length": np.ones(m),
        "tension": np.full(m, 10.0),
    }
    refs: dict[str, Any] = {
        "reference_position": np.zeros(3),
        "reference_orientation": np.array([1.0, 0.0, 0.0, 0.0]),
        "tension_command": np.full(m, 10.0),
        "solver_status": "optimal",
    }
    force = state_record(RobotState(**common), **refs)
    assert not {"motor_angle", "motor_velocity", "motor_torque", "passive_joint_angle"} & set(force)
    winch = state_record(
        RobotState(**common, motor_angle=np.zeros(m), motor_velocity=np.zeros(m)),
        **refs,
        motor_torque=np.zeros(m),
    )
    assert {"motor_angle", "motor_velocity", "motor_torque"} <= set(winch)
    scara = state_record(RobotState(**common, passive_joint_angle=np.zeros(2)), **refs)
    assert "passive_joint_angle" in scara
    schema = record_schema(m)
    for record in (force, winch, scara):
        encoded = json.loads(json.dumps({"t": 0.5, **record}, default=lambda a: a.tolist()))
        assert validate(encoded, schema) == []
