"""The MCAP writer of the logs against the ``mcap`` package's own writer and readers.

The reference is ``mcap.writer.Writer`` (the library cablesim wrote its logs with before),
configured as the log contract says (zstd chunks, every index, statistics, summary offsets,
CRCs) and given the same records in the same order: the files must be equal byte for byte (so
the writer's CRC32s, zlib-ng's, are checked against the reference's ``zlib.crc32``). Logs
of the seed scenarios are rewritten record by record through that writer, read back with CRC
checks by ``mcap``'s readers and, where node is installed, by the TypeScript MCAP library
(``@mcap/core``, an independent implementation); a run killed mid-way is recovered by
``cablesim recover``.
"""

from __future__ import annotations

import io
import json
import os
import random
import shutil
import subprocess
import sys
import time
from pathlib import Path
from types import SimpleNamespace
from typing import Any
from unittest import mock

import mcap.writer
import orjson
import pytest
import zstandard
from mcap.reader import SeekingReader
from mcap.records import Attachment, Channel, Chunk, DataEnd, Header, Message, Metadata, Schema
from mcap.stream_reader import StreamReader
from mcap.writer import CompressionType, IndexType, Writer

from cablesim.recording import ANALYTIC_TOPIC, DEFAULT_CHUNK_SIZE, STATE_TOPIC, read_mcap
from cablesim.recording.foxglove import SCENE_TOPIC
from cablesim.recording.mcap_writer import ZSTD_LEVEL, McapWriter, ZstdSettings, chunk_compressor
from cablesim.recording.packed import MessageBlock
from cablesim.recording.recorder import CHUNK_ZSTD

REPO = Path(__file__).resolve().parents[1]
SCENARIOS = REPO / "scenarios"
CABLESIM = [sys.executable, "-m", "cablesim.cli"]
#: the TypeScript reader (reads every record, checks every CRC, parses every JSON payload)
TS_CHECK = Path("/work/shared/tools/mcap-ts/check.sh")
#: simulated time of each seed scenario's run [s]: a few blocks of the compiled loop, a few chunks
SEED_DURATION = 0.6
SEED_SCENARIOS = (
    "khosravi2011_setpoint",
    "trevisani2006_circle",
    "trevisani2006_circle_slack",
    "kntu_oscillation100",
    "kntu_lspb_qp",
)
RECORD_TOPICS = (STATE_TOPIC, ANALYTIC_TOPIC)
PERIOD_ORDER = {STATE_TOPIC: 0, SCENE_TOPIC: 1, ANALYTIC_TOPIC: 2}
# a killed run is given this long to start and write a few chunks (loaded 2-core machine) [s]
START_WAIT = 120.0
#: bytes a killed run's log must have reached before the kill: several 256 kB chunks
KILL_AFTER_BYTES = 3 * DEFAULT_CHUNK_SIZE // 4


def reference_writer(stream: io.BytesIO, chunk_size: int, library: str, profile: str) -> Writer:
    writer = Writer(
        stream,
        chunk_size=chunk_size,
        compression=CompressionType.ZSTD,
        index_types=IndexType.ALL,
    )
    writer.start(profile=profile, library=library)
    return writer


def random_calls(seed: int) -> list[tuple[Any, ...]]:
    """Attachments, metadata, schemas, channels (one with metadata) and messages on three
    channels, times growing per channel but not across them, a few metadata records between
    messages, empty and non-ASCII payloads, as a log's writer meets them."""
    r = random.Random(seed)
    calls: list[tuple[Any, ...]] = [
        ("attachment", "scenario.toml", "application/toml", b"t_max = 1  # \xcf\x86\n" * 40),
        ("attachment", "empty", "text/plain", b""),
        ("metadata", "cablesim", {"robot": "r", "φ": "ω", "": ""}),
        ("schema", "cablesim.RobotRecord", "jsonschema", b'{"type": "object"}'),
        ("channel", "/cablesim/state", "json", 1, {}),
        ("channel", "/cablesim/analytic/state", "json", 1, {"source": "analytic"}),
        ("schema", "foxglove.SceneUpdate", "jsonschema", b"{}"),
        ("channel", "/cablesim/scene", "json", 2, {}),
    ]
    t = [0, 0, 0]
    for i in range(r.randint(0, 2500)):
        channel = r.choice((1, 1, 1, 2, 3))
        t[channel - 1] += r.randint(0, 2_000_000)
        size = r.choice((0, r.randint(1, 50), r.randint(300, 1500)))
        calls.append(("message", channel, t[channel - 1], r.randbytes(size)))
        if r.random() < 0.002:
            calls.append(("metadata", f"late_{i}", {"i": str(i)}))
    calls.append(("metadata", "cablesim_run", {"status": "completed"}))
    return calls


@pytest.mark.parametrize("packed", [False, True], ids=["lists", "packed"])
@pytest.mark.parametrize(
    ("seed", "chunk_size"),
    [(0, DEFAULT_CHUNK_SIZE), (1, 8 * 1024), (2, 1), (3, 1000), (4, 64 * 1024), (5, 8 * 1024)],
)
def test_same_calls_give_the_bytes_of_the_mcap_package(
    seed: int, chunk_size: int, packed: bool, tmp_path: Path
) -> None:
    # packed: the messages as flat arrays (add_packed, what the compiled loop's blocks take)
    path = tmp_path / "ours.mcap"
    assert write_both(random_calls(seed), chunk_size, packed, path) == path.read_bytes()


@pytest.mark.parametrize("packed", [False, True], ids=["lists", "packed"])
@pytest.mark.parametrize("encoding", sorted(CHUNK_ZSTD))
@pytest.mark.parametrize(("seed", "chunk_size"), [(0, DEFAULT_CHUNK_SIZE), (1, 8 * 1024)])
def test_the_logs_zstd_parameters_give_the_bytes_of_the_mcap_package(
    seed: int, chunk_size: int, encoding: str, packed: bool, tmp_path: Path
) -> None:
    # the chunks compressed at a log's own zstd parameters: the mcap package's bytes when its
    # zstandard.compress is a compressor made from those parameters here (not by
    # chunk_compressor); every chunk a zstd frame with its content size and no checksum
    zstd = CHUNK_ZSTD[encoding]
    assert not isinstance(zstd, int)
    compress = zstandard.ZstdCompressor(
        compression_params=zstandard.ZstdCompressionParameters(**zstd)
    ).compress
    path = tmp_path / "ours.mcap"
    with mock.patch.object(mcap.writer, "zstandard", SimpleNamespace(compress=compress)):
        reference = write_both(random_calls(seed), chunk_size, packed, path, zstd)
    data = path.read_bytes()
    assert reference == data
    assert data != write_both(random_calls(seed), chunk_size, packed, tmp_path / "3.mcap")
    with path.open("rb") as f:
        records = StreamReader(f, emit_chunks=True, validate_crcs=True).records
        chunks = [r for r in records if isinstance(r, Chunk)]
    assert chunks
    for chunk in chunks:
        frame = zstandard.get_frame_parameters(chunk.data)
        assert frame.content_size == chunk.uncompressed_size
        assert not frame.has_checksum
        assert chunk_compressor(zstd).compress(zstandard.decompress(chunk.data)) == chunk.data


def write_both(
    calls: list[tuple[Any, ...]],
    chunk_size: int,
    packed: bool,
    path: Path,
    zstd: ZstdSettings = ZSTD_LEVEL,
) -> bytes:
    """The log of ``calls`` by :class:`McapWriter` (to ``path``, at ``zstd``) and by the
    ``mcap`` package's writer (returned)."""
    stream = io.BytesIO()
    reference = reference_writer(stream, chunk_size, "cablesim/test", "")
    ours = McapWriter(
        os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC), chunk_size, "cablesim/test", zstd=zstd
    )
    sequence: dict[int, int] = {}
    batch: list[tuple[int, int, bytes]] = []

    def flush() -> None:
        if batch:
            ids, times, payloads = zip(*batch, strict=True)
            if packed:
                block = MessageBlock.from_payloads(ids, times, payloads)
                ours.add_packed(ids, times, block.data, block.starts, block.sizes)
            else:
                ours.add_messages(list(ids), list(times), list(payloads))
            batch.clear()

    for kind, *args in calls:
        if kind == "message":
            channel, log_time, data = args
            s = sequence.get(channel, 0)
            sequence[channel] = s + 1
            reference.add_message(channel, log_time, data, log_time, s)
            batch.append((channel, log_time, data))
            if len(batch) == 97:  # batches that do not line up with the chunks
                flush()
            continue
        flush()
        if kind == "attachment":
            reference.add_attachment(0, 0, *args)
            ours.add_attachment(*args)
        elif kind == "metadata":
            reference.add_metadata(*args)
            ours.add_metadata(*args)
        elif kind == "schema":
            assert reference.register_schema(*args) == ours.add_schema(*args)
        else:
            assert reference.register_channel(*args) == ours.add_channel(*args)
    flush()
    reference.finish()
    ours.finish()
    return stream.getvalue()


def test_explicit_times_and_sequences_and_an_empty_log(tmp_path: Path) -> None:
    # publish times and sequence numbers as given (what recover keeps), and a log without any
    # message: its schema and channel are then only in the summary, as the mcap package does
    for n in (0, 500):
        stream = io.BytesIO()
        reference = reference_writer(stream, 4096, "lib", "profile")
        path = tmp_path / f"explicit_{n}.mcap"
        ours = McapWriter(os.open(path, os.O_WRONLY | os.O_CREAT), 4096, "lib", "profile")
        reference.register_schema("s", "jsonschema", b"{}")
        ours.add_schema("s", "jsonschema", b"{}")
        reference.register_channel("/a", "json", 1)
        ours.add_channel("/a", "json", 1)
        messages = [(10 * i, 10 * i + 3, (2**32 - 3 + i) % 2**32, b"{}" * i) for i in range(n)]
        for log_time, publish_time, sequence, data in messages:
            reference.add_message(1, log_time, data, publish_time, sequence)
        ours.add_messages(
            [1] * n,
            [m[0] for m in messages],
            [m[3] for m in messages],
            publish_times=[m[1] for m in messages],
            sequences=[m[2] for m in messages],
        )
        reference.finish()
        ours.finish()
        assert path.read_bytes() == stream.getvalue()


def rewrite_with_mcap(path: Path, zstd: ZstdSettings = ZSTD_LEVEL) -> bytes:
    """The log's records, in file order, through ``mcap.writer.Writer``, its chunks compressed
    at the zstd settings ``zstd`` (the package calls ``zstandard.compress``, level 3,
    mcap_writer's ZSTD_LEVEL: for other settings zstandard's compressor at those)."""
    stream = io.BytesIO()
    writer: Writer | None = None
    if isinstance(zstd, int):
        compress = zstandard.ZstdCompressor(level=zstd).compress
    else:  # the parameters given one by one, not through the writer's own function
        params = zstandard.ZstdCompressionParameters(**zstd)
        compress = zstandard.ZstdCompressor(compression_params=params).compress
    with (
        mock.patch.object(mcap.writer, "zstandard", SimpleNamespace(compress=compress)),
        path.open("rb") as f,
    ):
        for record in StreamReader(f, validate_crcs=True).records:
            if isinstance(record, Header):
                writer = reference_writer(
                    stream, DEFAULT_CHUNK_SIZE, record.library, record.profile
                )
                continue
            assert writer is not None
            if isinstance(record, Attachment):
                writer.add_attachment(
                    record.create_time,
                    record.log_time,
                    record.name,
                    record.media_type,
                    record.data,
                )
            elif isinstance(record, Metadata):
                writer.add_metadata(record.name, record.metadata)
            elif isinstance(record, Schema):
                assert (
                    writer.register_schema(record.name, record.encoding, record.data) == record.id
                )
            elif isinstance(record, Channel):
                channel_id = writer.register_channel(
                    record.topic, record.message_encoding, record.schema_id, record.metadata
                )
                assert channel_id == record.id
            elif isinstance(record, Message):
                writer.add_message(
                    record.channel_id,
                    record.log_time,
                    record.data,
                    record.publish_time,
                    record.sequence,
                )
            elif isinstance(record, DataEnd):
                break  # the summary follows: the writer makes its own
        assert writer is not None
        writer.finish()
    return stream.getvalue()


def ts_check(*paths: Path) -> None:
    if shutil.which("node") is None or not TS_CHECK.is_file():
        return
    done = subprocess.run(
        ["bash", str(TS_CHECK), *map(str, paths)], capture_output=True, text=True, timeout=600
    )
    assert done.returncode == 0, done.stdout + done.stderr
    assert "JSON errors 0" in done.stdout, done.stdout


@pytest.mark.parametrize("name", SEED_SCENARIOS)
def test_seed_scenario_logs_are_what_the_mcap_package_writes(name: str, tmp_path: Path) -> None:
    from cablesim.runner import run_scenario
    from cablesim.scenario import load_scenario

    scenario = load_scenario(SCENARIOS / f"{name}.toml")
    result = run_scenario(scenario, tmp_path, quiet=True, duration=SEED_DURATION)
    assert result.status == "completed", result.message
    path = Path(result.path)
    data = path.read_bytes()
    assert rewrite_with_mcap(path, CHUNK_ZSTD["json"]) == data

    with path.open("rb") as f:
        reader = SeekingReader(f, validate_crcs=True)
        summary = reader.get_summary()
        assert summary is not None and summary.statistics is not None
        topics = {c.id: c.topic for c in summary.channels.values()}
        messages = list(reader.iter_messages())
        attachments = {a.name for a in reader.iter_attachments()}
        metadata = [m.name for m in reader.iter_metadata()]
    assert summary.statistics.message_count == len(messages) > 0
    assert all(c.compression == "zstd" for c in summary.chunk_indexes)
    assert attachments == {"scenario.toml", "model.xml"}
    assert metadata[0] == "cablesim" and "cablesim_run" in metadata
    records = [m for _, _, m in messages if topics[m.channel_id] in RECORD_TOPICS]
    assert len(records) == result.summary["records"]
    for message in records:
        # each payload is orjson's text of its own object, keys sorted (the file's contract)
        record = json.loads(message.data)
        assert orjson.dumps(record, option=orjson.OPT_SORT_KEYS) == message.data
        assert message.log_time == message.publish_time == round(record["t"] * 1e9)
    for topic in set(topics.values()):
        sequences = [m.sequence for _, _, m in messages if topics[m.channel_id] == topic]
        assert sequences == list(range(len(sequences))), topic
    # in the file, each period as the Python loop logs it: its record, the scene message when one
    # is due, the analytic plant's record
    with path.open("rb") as f:
        order = [
            (r.log_time, PERIOD_ORDER[topics[r.channel_id]])
            for r in StreamReader(f).records
            if isinstance(r, Message)
        ]
    assert order == sorted(order)
    ts_check(path)


def encoded_text(name: str, encoding: str) -> str:
    """The TOML text of the seed scenario ``name`` with ``[recording] encoding`` set."""
    text = (SCENARIOS / f"{name}.toml").read_text()
    assert "[recording]\n" in text
    return text.replace("[recording]\n", f'[recording]\nencoding = "{encoding}"   # here\n', 1)


def wait_for_bytes(path: Path, size: int, process: subprocess.Popen[bytes]) -> None:
    """Until ``path`` holds more than ``size`` bytes (the process still running)."""
    deadline = time.monotonic() + START_WAIT
    while not (path.exists() and path.stat().st_size > size):
        assert process.poll() is None, process.communicate()[1]
        assert time.monotonic() < deadline, f"{path} stayed under {size} bytes"
        time.sleep(0.05)


def test_protobuf_logs_are_what_the_mcap_package_writes_at_their_level(tmp_path: Path) -> None:
    # protobuf chunks are compressed at their own zstd parameters (CHUNK_ZSTD): the bytes are
    # still the mcap package's for those records at those parameters
    from cablesim.runner import run_scenario
    from cablesim.scenario import load_scenario

    path = tmp_path / "trevisani2006_circle.toml"
    path.write_text(encoded_text("trevisani2006_circle", "protobuf"))
    result = run_scenario(load_scenario(path), tmp_path, quiet=True, duration=SEED_DURATION)
    assert result.status == "completed", result.message
    log = Path(result.path)
    assert read_mcap(log).encoding == "protobuf"
    assert CHUNK_ZSTD["protobuf"] != CHUNK_ZSTD["json"]  # the test would show nothing
    assert rewrite_with_mcap(log, CHUNK_ZSTD["protobuf"]) == log.read_bytes()


@pytest.mark.parametrize("encoding", ["json", "protobuf"])
def test_a_killed_run_is_recovered(encoding: str, tmp_path: Path) -> None:
    out = tmp_path / "kntu_oscillation100.mcap"
    scenario = str(SCENARIOS / "kntu_oscillation100.toml")
    if encoding != "json":
        scenario = str(tmp_path / "kntu_oscillation100.toml")
        Path(scenario).write_text(encoded_text("kntu_oscillation100", encoding))
    command = [*CABLESIM, "run", scenario, "--out", str(tmp_path), "--duration", "1000"]
    process = subprocess.Popen(command, cwd=REPO, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        wait_for_bytes(out, KILL_AFTER_BYTES, process)
    finally:
        process.kill()  # SIGKILL: no handler runs, the log keeps what reached the OS
        process.wait()
    cut = read_mcap(out)
    assert not cut.complete and len(cut) > 0
    fixed = tmp_path / "fixed.mcap"
    done = subprocess.run(
        [*CABLESIM, "recover", str(out), "-o", str(fixed)], cwd=REPO, capture_output=True
    )
    assert done.returncode == 0, done.stderr
    recovered = read_mcap(fixed)
    assert recovered.complete and len(recovered) == len(cut)
    assert cut.encoding == recovered.encoding == encoding
    for name, values in cut.fields.items():
        assert values.tolist() == recovered[name].tolist(), name
    assert set(recovered.attachments) == {"scenario.toml", "model.xml"}
    # the recovered file is what the mcap package writes for its records, and reads in node
    assert rewrite_with_mcap(fixed) == fixed.read_bytes()
    ts_check(fixed)
