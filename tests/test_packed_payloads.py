"""The payloads of a block of record rows built in one pass (JSON and protobuf), against the
record written one at a time, and the flat message blocks that carry them to the MCAP writer."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import orjson
import pytest
from google.protobuf import descriptor_pool, message_factory
from google.protobuf.descriptor_pb2 import FileDescriptorSet

from cablesim.recording import RecordingError
from cablesim.recording.json_rows import JsonRowEncoder
from cablesim.recording.packed import MessageBlock, payload_starts, split_payloads
from cablesim.recording.protobuf import RecordEncoder, file_descriptor_set
from cablesim.recording.schema import SCHEMA_NAME

#: what Recorder.record writes for numpy fields (the log's JSON contract)
DUMPS = orjson.OPT_SERIALIZE_NUMPY | orjson.OPT_SORT_KEYS
STATUSES = ("optimal", "feasible", "infeasible", "pseudo_inverse")
#: a record's fields and their widths in the rows (t first), in an order that is not the keys'
FIELDS = (
    ("t", 1),
    ("tension", 4),
    ("position", 3),
    ("orientation", 4),
    ("cable_length", 4),
    ("task_position", 2),
    ("motor_angle", 0),  # left out of the record
    ("angular_velocity", 3),
    ("passive_joint_angle", 1),
)


def columns() -> list[tuple[str, int, int]]:
    out, at = [], 0
    for name, width in FIELDS:
        out.append((name, at, at + width))
        at += width
    return out


def random_rows(seed: int, n: int) -> np.ndarray:
    """Rows of doubles of every kind orjson writes differently: exponents from 1e-300 to 1e300,
    integers, zero and −0, subnormals, NaN and infinities (written as null)."""
    rng = np.random.default_rng(seed)
    width = sum(w for _, w in FIELDS)
    rows = rng.standard_normal((n, width)) * 10.0 ** rng.integers(-300, 300, (n, width))
    special = np.array([0.0, -0.0, 1.0, 5e-324, 1e16, np.nan, np.inf, -np.inf, 0.1, 123.0])
    mask = rng.random((n, width)) < 0.1
    rows[mask] = rng.choice(special, int(mask.sum()))
    rows[:, 0] = np.cumsum(rng.random(n)) * 1e-3
    return rows


def one_at_a_time(rows: np.ndarray, codes: np.ndarray) -> list[bytes]:
    """orjson of each record as Recorder.record builds it (numpy fields, t added)."""
    out = []
    for row, code in zip(rows, codes, strict=True):
        fields = {name: row[a:b] for name, a, b in columns() if name != "t" and b > a}
        fields["solver_status"] = STATUSES[code]
        out.append(orjson.dumps({"t": row[0], **fields}, option=DUMPS))
    return out


def test_split_payloads_cuts_at_the_ends() -> None:
    payloads = [b'{"t":0.0}', b"", b"ab", b"", b"\x00\xff"]
    data = np.frombuffer(b"".join(payloads), dtype=np.uint8)
    ends = np.cumsum([len(p) for p in payloads])
    assert payload_starts(ends).tolist() == [0, 9, 9, 11, 11]
    assert split_payloads(data, ends) == payloads
    # one payload, one empty payload, none at all
    assert split_payloads(data[:9], np.array([9])) == [b'{"t":0.0}']
    assert split_payloads(np.zeros(0, dtype=np.uint8), np.array([0])) == [b""]
    assert split_payloads(np.zeros(0, dtype=np.uint8), np.zeros(0, dtype=np.int64)) == []
    assert payload_starts(np.zeros(0, dtype=np.int64)).shape == (0,)
    # a message block of one channel cuts the same way
    block = MessageBlock.of_channel(3, np.arange(5), data, ends)
    assert block.starts.tolist() == payload_starts(ends).tolist()
    assert block.sizes.tolist() == [len(p) for p in payloads]


@pytest.mark.parametrize(("seed", "n"), [(0, 1), (1, 257), (2, 1000)])
def test_json_rows_are_the_bytes_of_each_record_written_alone(seed: int, n: int) -> None:
    rows = random_rows(seed, n)
    codes = np.random.default_rng(seed).integers(0, len(STATUSES), n)
    data, ends = JsonRowEncoder(columns()).encode(rows, codes, STATUSES)
    assert split_payloads(data, ends) == one_at_a_time(rows, codes)
    assert ends[-1] == data.shape[0]


def test_json_rows_of_no_rows_and_bad_input() -> None:
    encoder = JsonRowEncoder(columns())
    data, ends = encoder.encode(random_rows(0, 0), np.zeros(0, dtype=int), STATUSES)
    assert data.shape == ends.shape == (0,)
    with pytest.raises(RecordingError, match="string codes"):
        encoder.encode(random_rows(0, 3), np.array([0, 1, 4]), STATUSES)
    with pytest.raises(RecordingError, match="one number"):
        JsonRowEncoder([("t", 0, 2)])
    with pytest.raises(RecordingError, match="given twice"):
        JsonRowEncoder([("t", 0, 1), ("position", 1, 4), ("position", 4, 7)])


def record_class() -> type:
    files = FileDescriptorSet.FromString(file_descriptor_set())
    pool = descriptor_pool.DescriptorPool()
    for proto in files.file:
        pool.Add(proto)
    return message_factory.GetMessageClass(pool.FindMessageTypeByName(SCHEMA_NAME))


def test_protobuf_rows_parse_back_bit_for_bit() -> None:
    rows = random_rows(3, 300)
    codes = np.random.default_rng(3).integers(0, len(STATUSES), 300)
    encoder = RecordEncoder(columns())
    data, ends = encoder.packed(rows, codes, STATUSES)
    payloads = split_payloads(data, ends)
    record = record_class()
    for row, code, payload in zip(rows, codes, payloads, strict=True):
        message = record.FromString(payload)
        assert message.solver_status == STATUSES[code]
        for name, a, b in columns():
            got = [message.t] if name == "t" else list(getattr(message, name))
            assert np.array(got).tobytes() == row[a:b].tobytes(), name


def test_protobuf_rows_too_narrow_are_refused() -> None:
    with pytest.raises(RecordingError, match="columns needed"):
        RecordEncoder(columns()).packed(np.zeros((2, 5)), np.zeros(2, dtype=int), STATUSES)


def test_message_blocks_merge_in_the_given_order() -> None:
    a = MessageBlock.from_payloads([1, 1, 1], [10, 20, 30], [b"a0", b"", b"a2"])
    b = MessageBlock.of_channel(2, np.array([15, 25]), np.frombuffer(b"b0b11", np.uint8), [2, 5])
    merged = MessageBlock.merge([a, b], np.array([0, 3, 1, 4, 2]))
    assert merged.lists() == (
        [1, 2, 1, 2, 1],
        [10, 15, 20, 25, 30],
        [b"a0", b"b0", b"", b"b11", b"a2"],
    )
    assert [merged.payload(i) for i in range(len(merged))] == merged.lists()[2]


@pytest.mark.parametrize("seed", range(30))
def test_interleaved_blocks_are_the_merged_blocks(seed: int) -> None:
    """Two channels' messages interleaved in one pass: the messages and bytes of
    :meth:`MessageBlock.merge` in the order the block writer sorts them (each message of the
    second after its row's message of the first: several after one row, none, after the first
    or the last row; empty payloads and blocks)."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(0, 40))
    k = int(rng.integers(0, 12)) if n else 0
    sizes = rng.integers(0, 9, n + k)
    text = rng.integers(0, 256, int(sizes.sum()), dtype=np.uint8)
    ends = np.cumsum(sizes)
    split = int(ends[n - 1]) if n else 0
    # the first's data may run past its last payload, as the encoders' buffers do
    first_data = np.concatenate([text[:split], np.full(3, 7, np.uint8)])
    second_data = text[split:].copy()
    first_ends, second_ends = ends[:n], ends[n:] - split
    rows = np.sort(rng.integers(0, max(n, 1), k))
    times = np.cumsum(rng.integers(0, 3, n))
    second_times = times[rows] if n else rows
    merged = MessageBlock.merge(
        [
            MessageBlock.of_channel(1, times, first_data, first_ends),
            MessageBlock.of_channel(3, second_times, second_data, second_ends),
        ],
        np.argsort(np.concatenate([2 * np.arange(n), 2 * rows + 1]), kind="stable"),
    )
    block = MessageBlock.interleaved(
        1, times, first_data, first_ends, 3, rows, second_times, second_data, second_ends
    )
    assert block.lists() == merged.lists()
    for name in ("channel_ids", "log_times", "data", "starts", "sizes"):
        assert np.array_equal(getattr(block, name), getattr(merged, name)), name


def test_interleaved_blocks_refuse_rows_out_of_order() -> None:
    data = np.frombuffer(bytearray(b"abc"), dtype=np.uint8)
    ends = np.array([1, 2, 3])
    for rows in ([2, 1], [3], [-1]):
        k = len(rows)
        with pytest.raises(ValueError, match="rows"):
            MessageBlock.interleaved(1, np.arange(3), data, ends, 2, rows, [0] * k, data, ends[:k])
    with pytest.raises(ValueError, match="differ in length"):
        MessageBlock.interleaved(1, np.arange(2), data, ends, 2, [0], [0], data, ends[:1])


@pytest.mark.parametrize("seed", range(40))
def test_block_channels_are_those_counted_one_message_at_a_time(seed: int) -> None:
    # first message, count and last time per channel, against a plain loop over the messages;
    # None for a channel id out of range or a time that goes back (in the block or from the
    # channel's last time before it)
    rng = np.random.default_rng(seed)
    n, channels = int(rng.integers(1, 60)), int(rng.integers(1, 5))
    ids = rng.integers(1, channels + 1, n)
    times = np.cumsum(rng.integers(0, 3, n))
    # the channels' last times before the block: none, or (seed % 4 == 3) some that it may undercut
    last = np.full(channels + 1, -1, dtype=np.int64)
    if seed % 4 == 3:
        last[1:] = rng.integers(-1, 3, channels)
    if seed % 4 == 1:
        ids[rng.integers(n)] = rng.choice([0, channels + 1])
    elif seed % 4 == 2:
        times = times[rng.permutation(n)]
    block = MessageBlock.from_payloads(ids, times, [b"x"] * n)
    expected: np.ndarray | None = np.zeros((3, channels + 1), dtype=np.int64)
    previous = dict(enumerate(last.tolist()))
    for i, (c, t) in enumerate(zip(ids.tolist(), times.tolist(), strict=True)):
        if expected is None:
            break
        if not 1 <= c <= channels or t < previous[c]:
            expected = None
            break
        if expected[1, c] == 0:
            expected[0, c] = i
        expected[1, c] += 1
        expected[2, c] = previous[c] = t
    found = block.channels(last)
    if expected is None:
        assert found is None
    else:
        assert found is not None and found.tolist() == expected.tolist()
    if seed % 4 == 0:
        assert found is not None  # the test meets both answers


#: the writer's path after `cablesim warmup`, in a process of its own (numba's signatures of a
#: fresh process): the kernels must need no signature that compile_writer_kernels did not compile
WARM_SCRIPT = """
import sys, tempfile
from pathlib import Path
import numpy as np
from cablesim.recording import MessageBlock, Recorder
from cablesim.recording import _kernels
from cablesim.recording.foxglove import SceneGeometry, SceneTopic
from cablesim.recording.json_rows import JsonRowEncoder
from cablesim.recording.protobuf import RecordEncoder

_kernels.compile_writer_kernels()
kernels = (
    _kernels.block_channels,
    _kernels.json_rows,
    _kernels.protobuf_rows,
    _kernels.chunk_messages,
    _kernels.g6_texts,
    _kernels.interleave_messages,
    _kernels.message_indexes,
    _kernels.scene_numbers,
    _kernels.scene_payloads,
)
warm = [set(k.signatures) for k in kernels]
columns = [("t", 0, 1), ("position", 1, 4), ("tension", 4, 8)]
rows = np.random.default_rng(0).random((256, 9))
rows[:, 0] = np.arange(256) * 1e-3
codes = rows[:, 8].astype(np.int64) * 0
times = np.rint(rows[:, 0] * 1e9).astype(np.int64)
with tempfile.TemporaryDirectory() as folder:
    for encoding, encode in (
        ("json", JsonRowEncoder(columns).encode),
        ("protobuf", RecordEncoder(columns).packed),
    ):
        extra = {"/extra": ("extra.Schema", b"{}")}
        path = Path(folder) / f"{encoding}.mcap"
        with Recorder(path, metadata={}, extra_channels=extra, background="thread") as recorder:
            state = MessageBlock.of_channel(2, times, *encode(rows, codes, ("optimal",)))
            scene = MessageBlock.from_payloads([2], [times[3]], [b"{}"])
            order = np.array([0, 1, 2, 3, 256, *range(4, 256)])
            recorder.record_packed(MessageBlock.merge([state, scene], order))
            recorder.record_batch([2], [10**12], [b"{}"])
geometry = SceneGeometry.from_anchors(rows[:4, 1:4], rows[4:8, 1:4], [0.1, 0.05, 0.02])
topic = SceneTopic(geometry, (0.0, 2.0))
poses = rows[:, 1:4], rows[:, 4:8] + 1.0, rows[:, 4:8]
due = topic.poll_block(times, rows[:, 0], *poses)
assert len(due[0]) > 1
state = JsonRowEncoder(columns).encode(rows, codes, ("optimal",))
MessageBlock.interleaved(2, times, *state, 3, *due)
for kernel, before in zip(kernels, warm):
    extra = set(kernel.signatures) - before
    assert not extra, (kernel.__name__, extra)
print("same signatures")
"""


def test_warmup_compiles_the_signatures_the_writer_uses() -> None:
    # the test process's kernel cache (not an empty one): a signature the warm-up left out
    # shows in a fresh process as an extra one whether numba compiles it or loads it from there
    done = subprocess.run(
        [sys.executable, "-c", WARM_SCRIPT], capture_output=True, text=True, timeout=600
    )
    assert done.returncode == 0, done.stderr
    assert "same signatures" in done.stdout


def test_packed_messages_outside_their_data_are_refused(tmp_path: Path) -> None:
    from cablesim.recording.mcap_writer import McapWriter

    writer = McapWriter(os.open(tmp_path / "bad.mcap", os.O_WRONLY | os.O_CREAT), 1000, "test")
    writer.add_channel("/a", "json", 0)
    data = np.frombuffer(bytearray(b"{}{}"), dtype=np.uint8)
    for starts, sizes in (([0, 2], [2, 3]), ([-1, 2], [2, 2]), ([0, 2], [2, -1])):
        with pytest.raises(ValueError, match="outside the data"):
            writer.add_packed([1, 1], [0, 1], data, starts, sizes)
    writer.add_packed([1, 1], [0, 1], data, [0, 2], [2, 2])
    writer.finish()
