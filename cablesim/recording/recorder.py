"""Recording a run to an MCAP log, one message per control step.

In the control loop :meth:`Recorder.record` only serialises the record (orjson, or the protobuf
encoder of :mod:`cablesim.recording.protobuf`) and appends it to a queue;
:meth:`Recorder.record_packed` (and :meth:`Recorder.record_batch`) appends a block of
ready-made records as one entry. A writer thread — the only thread that touches the MCAP writer
(:class:`~cablesim.recording.mcap_writer.McapWriter`) or the pipe — takes the queue in batches
and either writes the MCAP file itself while the calling thread waits (``background=False``), or
writes it while the calling thread goes on (``"thread"``; zstd releases the interpreter lock,
the rest of the MCAP writer does not), or forwards the records through a pipe to a separate
writer process (``"process"``, or ``True``), which keeps the MCAP writer off the stepping loop's
interpreter lock altogether. All modes make byte-identical files.

Keeping the MCAP writer off the thread that runs signal handlers is what makes :meth:`close`
safe to call from a SIGINT handler: Python runs handlers in the main thread between bytecodes,
and a handler that lands inside the MCAP writer and finalises the file would tear the chunk
being built.
"""

from __future__ import annotations

import atexit
import fcntl
import os
import stat
import subprocess
import sys
import threading
import time
from collections import deque
from collections.abc import Iterable, Mapping, Sequence
from importlib import metadata as importlib_metadata
from pathlib import Path
from types import TracebackType
from typing import Any, Literal

import numpy as np
import orjson
import zstandard

from cablesim.recording import protobuf as _protobuf
from cablesim.recording import sink as _sink
from cablesim.recording.decode import ENCODINGS, decode_json, protobuf_decoder
from cablesim.recording.errors import RecordingError
from cablesim.recording.mcap_writer import ZstdSettings
from cablesim.recording.packed import MessageBlock
from cablesim.recording.schema import SCHEMA_NAME, record_schema, validate

__all__ = [
    "ANALYTIC_TOPIC",
    "CHUNK_ZSTD",
    "DEFAULT_BATCH",
    "DEFAULT_CHUNK_SIZE",
    "METADATA_NAME",
    "STATE_TOPIC",
    "Recorder",
    "open_output",
]

STATE_TOPIC = "/cablesim/state"
ANALYTIC_TOPIC = "/cablesim/analytic/state"
METADATA_NAME = "cablesim"

#: Uncompressed chunk size [bytes]. A record of a 4-cable robot is ~1 kB of JSON, so a chunk holds
#: ~250 records: a killed process loses at most that many plus one batch, and zstd still gets
#: most of its ratio (JSON numbers repeat their leading digits from step to step).
DEFAULT_CHUNK_SIZE = 256 * 1024
#: How a log's chunks are compressed, by encoding of its records (zstd parameters:
#: :func:`~cablesim.recording.mcap_writer.chunk_compressor`): the parameters of a zstd level
#: for a chunk (just over 256 kB) with the window cut from 2¹⁹ to 2¹⁸ bytes, still a whole
#: chunk, where zstd's fast strategy checks matches without branches. JSON: level 1's (7-byte
#: matches) with a hash table of 2¹³ instead of 2¹⁴ entries, the ratio of level 1 within 0.5 %
#: at 26–30 % less CPU on the seed scenarios' chunks. Protobuf: level −1's (6-byte matches)
#: with a hash table of 2¹² entries and ``target_length`` 8 (level −1 has 1): where nothing
#: matched, zstd's fast strategy steps on by 9 positions, not 2, before it looks again. A
#: protobuf record's ratio comes from the fields that kept their value since the record
#: before (its changed doubles do not compress), which the skipped positions find less often.
#: On the seed scenarios' every-period chunks (state and scene records, 20 000 periods) zstd
#: takes 17–25 % less CPU than at ``target_length`` 4 (0.40 against 0.53 µs per period on
#: khosravi2011_setpoint, 0.93 against 1.12 on kntu_lspb_qp) for 15–16 % more bytes (381
#: against 332 B per period there, 552 against 476), whose write gives ~0.02 µs per period of
#: that back. A reader needs nothing but zstd.
CHUNK_ZSTD: dict[str, ZstdSettings] = {
    "json": {
        "window_log": 18,
        "chain_log": 13,
        "hash_log": 13,
        "search_log": 1,
        "min_match": 7,
        "target_length": 0,
        "strategy": zstandard.STRATEGY_FAST,
    },
    "protobuf": {
        "window_log": 18,
        "chain_log": 12,
        "hash_log": 12,
        "search_log": 1,
        "min_match": 6,
        "target_length": 8,
        "strategy": zstandard.STRATEGY_FAST,
    },
}
#: Records queued before the writer thread is woken: amortises the thread hand-off (tens of µs)
#: over many records while keeping what a killed process loses small.
DEFAULT_BATCH = 128
#: In the background modes the calling thread waits once this many records are queued, so a
#: writer that cannot keep up slows the loop instead of filling the memory.
_MAX_QUEUED = 64 * DEFAULT_BATCH
#: the same for batches (:meth:`Recorder.record_batch`: a block of a few hundred records each)
_MAX_QUEUED_BATCHES = 32
_BACKPRESSURE_SLEEP = 1e-4  # [s] poll period while the background writer catches up
_PIPE_BLOCK = 1 << 17  # [bytes] frames gathered per write to the writer process
_DUMPS_OPTIONS = orjson.OPT_SERIALIZE_NUMPY | orjson.OPT_SORT_KEYS
_F_SETPIPE_SZ = 1031  # Linux fcntl: grow the pipe so the writer process absorbs bursts
_PIPE_SIZE = 1 << 20
_WRITER_PROCESS_TIMEOUT = 120.0  # [s] to finalise a file after close(); summaries are small

Mode = Literal["thread", "process"]
Encoding = Literal["json", "protobuf"]


def _library() -> str:
    try:
        return f"cablesim/{importlib_metadata.version('cablesim')}"
    except importlib_metadata.PackageNotFoundError:
        return "cablesim"


class Recorder:
    """Writes one MCAP log (see :mod:`cablesim.recording` for the file's contract).

    Args:
        path: the .mcap file to create (replaced if it exists).
        metadata: the ``cablesim`` metadata record: robot, timestep, integrator, control_period,
            package versions, git revision, ... (strings only).
        attachments: name -> (media type, bytes), for example ``{"scenario.toml":
            ("application/toml", text), "model.xml": ("application/xml", xml)}``.
        channels: topics that :meth:`record` may publish on.
        n_cables: m; when given, the schema fixes the per-cable arrays to m entries.
        background: ``False`` (the calling thread waits while each batch is written),
            ``"thread"``, or ``"process"`` / ``True`` (see the module docstring).
        chunk_size: uncompressed chunk size [bytes] (see :data:`DEFAULT_CHUNK_SIZE`).
        make_dirs: create the output directory if it is missing.
        encoding: message encoding of the record channels: ``"json"`` (the default) or
            ``"protobuf"`` (:mod:`cablesim.recording.protobuf`: smaller and cheaper to write;
            Foxglove reads both). Extra channels are always JSON.

    Raises:
        RecordingError: the file cannot be created (nothing is written then), or an argument is
            malformed.

    Use as a context manager or call :meth:`close`; ``close`` is idempotent and safe to call from
    a signal handler. Records must come in non-decreasing time per channel.
    """

    def __init__(
        self,
        path: str | os.PathLike[str],
        *,
        metadata: Mapping[str, str],
        attachments: Mapping[str, tuple[str, bytes]] | None = None,
        channels: Iterable[str] = (STATE_TOPIC,),
        n_cables: int | None = None,
        background: bool | Mode = False,
        chunk_size: int = DEFAULT_CHUNK_SIZE,
        make_dirs: bool = False,
        extra_channels: Mapping[str, tuple[str, bytes]] | None = None,
        encoding: Encoding = "json",
    ) -> None:
        self.path = Path(path)
        if encoding not in ENCODINGS:
            raise RecordingError(
                f"encoding must be one of {', '.join(ENCODINGS)}, not {encoding!r}"
            )
        self.encoding: Encoding = encoding
        topics = tuple(channels)
        extras = dict(extra_channels or {})
        clash = sorted(set(extras) & set(topics))
        if clash:
            raise RecordingError(f"channels {clash} are given both as record and extra channels")
        _check_arguments(metadata, attachments or {}, topics)
        if background not in (False, True, "thread", "process"):
            raise RecordingError(
                f"background must be False, 'thread' or 'process', not {background!r}"
            )
        self.mode: Mode | None = "process" if background is True else (background or None)
        # The calling thread and the writer thread share only atomic operations (deque append and
        # popleft, attribute stores, C-level lock acquire/release): a signal handler that runs
        # close() in the calling thread can never find a lock held that the writer needs.
        # single records (channel id, log time, payload) and blocks (MessageBlock, None, None)
        self._queue: deque[tuple[Any, Any, Any]] = deque()
        self._wake = _locked()  # released to wake the writer thread
        self._idle = _locked()  # released by the writer thread after each pass
        self._closing = False  # no more records; the writer thread finishes the file
        self._done = False  # the writer thread has ended
        self._error: BaseException | None = None
        self._reported = False
        self._count = 0
        self._process: subprocess.Popen[bytes] | None = None
        self._pipe = -1
        self._sink: _sink.McapSink | None = None
        self._late_metadata: list[tuple[str, dict[str, str]]] = []

        fd = open_output(self.path, make_dirs)
        if encoding == "protobuf":
            schema_call = (SCHEMA_NAME, _protobuf.file_descriptor_set(), _protobuf.ENCODING)
            self._decode = protobuf_decoder(SCHEMA_NAME, schema_call[1])
        else:
            schema_json = orjson.dumps(record_schema(n_cables), option=orjson.OPT_INDENT_2)
            schema_call = (SCHEMA_NAME, schema_json, _sink.SCHEMA_ENCODING)
            self._decode = decode_json
        self._encoders: dict[Any, _protobuf.RecordEncoder] = {}
        # records are checked against the schema that admits null (a non-finite value)
        self._schema = record_schema(n_cables, nullable=True)
        # mcap numbers schemas and channels from 1 in registration order
        self._channel_ids = {topic: i for i, topic in enumerate(topics, start=1)}
        # extra channels (their own schema, raw JSON payloads: e.g. the Foxglove scene) follow
        self._raw_ids = {topic: len(topics) + i for i, topic in enumerate(extras, start=1)}
        self._raw_count = 0
        self._last_ns = dict.fromkeys([*self._channel_ids.values(), *self._raw_ids.values()], -1)
        self._validated: set[int] = set()
        calls: list[tuple[str, tuple[Any, ...]]] = [
            *(("add_attachment", (n, mt, bytes(d))) for n, (mt, d) in (attachments or {}).items()),
            ("add_metadata", (METADATA_NAME, dict(metadata))),
            ("add_schema", schema_call),
            *(("add_channel", (topic, 1, encoding)) for topic in topics),
            *(("add_schema", (name, bytes(data))) for name, data in extras.values()),
            *(("add_channel", (topic, i)) for i, topic in enumerate(extras, start=2)),
        ]
        if self.mode == "process":
            self._start_process(fd, chunk_size, CHUNK_ZSTD[encoding], calls)
        else:
            self._sink = _sink.McapSink(fd, chunk_size, _library(), CHUNK_ZSTD[encoding])
            for method, args in calls:
                getattr(self._sink, method)(*args)
        self._thread = threading.Thread(target=self._run, name=f"mcap writer {self.path.name}")
        # daemon: an unclosed recorder must not hang interpreter exit; atexit closes it first
        self._thread.daemon = True
        self._thread.start()
        atexit.register(self.close)

    # -- control loop ---------------------------------------------------------------------------

    def record(self, topic: str, t: float, fields: Mapping[str, Any]) -> None:
        """Log one record on ``topic`` at simulation time ``t`` [s].

        ``fields`` maps names to floats, strings or numpy arrays (float64 arrays keep every bit);
        ``t`` is added as the field ``t``. log_time = publish_time = round(t·1e9) [ns].
        """
        if "t" in fields:
            raise RecordingError("pass the time as the argument t, not as a field")
        channel_id, log_time = self._slot(topic, t)
        self._append(topic, channel_id, log_time, self.encode(t, fields))

    def encode(self, t: float, fields: Mapping[str, Any]) -> bytes:
        """The payload :meth:`record` logs for ``fields`` at ``t`` [s], in the log's encoding:
        the JSON object (keys sorted, as orjson writes them) or the protobuf message."""
        if self.encoding == "protobuf":
            return _protobuf.encode_record({"t": t, **fields}, self._encoders)
        return orjson.dumps({"t": t, **fields}, option=_DUMPS_OPTIONS)

    def record_json(self, topic: str, t: float, payload: bytes) -> None:
        """Log one record on ``topic`` at ``t`` [s] that is already serialised in the log's
        encoding: what :meth:`encode` gives (for JSON: the object :meth:`record` would write,
        its fields with ``t``, keys sorted, as orjson writes them).

        The first record of each channel is checked against the schema, as in :meth:`record`.
        """
        channel_id, log_time = self._slot(topic, t)
        self._append(topic, channel_id, log_time, payload)

    def _slot(self, topic: str, t: float) -> tuple[int, int]:
        """(channel id, log time [ns]) of a record on ``topic`` at ``t`` [s], checked."""
        if self._closing:
            raise RecordingError(f"{self.path}: the recorder is closed")
        channel_id = self._channel_ids.get(topic)
        if channel_id is None:
            raise RecordingError(
                f"{self.path}: no channel {topic!r} (have {list(self._channel_ids)})"
            )
        try:
            log_time = round(t * 1e9)
        except (ValueError, OverflowError):
            raise RecordingError(f"{topic}: time must be finite, got {t}") from None
        if log_time < self._last_ns[channel_id]:
            raise RecordingError(
                f"{topic}: time went back from {self._last_ns[channel_id] * 1e-9} s to {t} s"
            )
        return channel_id, log_time

    def _append(self, topic: str, channel_id: int, log_time: int, payload: bytes) -> None:
        if channel_id not in self._validated:
            self._check_first(topic, payload)
            self._validated.add(channel_id)
        self._last_ns[channel_id] = log_time
        # deque.append is atomic: a record is queued once or not at all, whatever interrupts
        self._queue.append((channel_id, log_time, payload))
        self._count += 1
        if self._count % DEFAULT_BATCH == 0:
            self._kick()

    def record_raw(self, topic: str, log_time_ns: int, payload: bytes) -> None:
        """Log a ready-made JSON ``payload`` on an extra channel at ``log_time_ns`` [ns].

        The payload is written as it is (the caller answers for its schema); records must come in
        non-decreasing time per channel.
        """
        if self._closing:
            raise RecordingError(f"{self.path}: the recorder is closed")
        channel_id = self._raw_ids.get(topic)
        if channel_id is None:
            raise RecordingError(
                f"{self.path}: no extra channel {topic!r} (have {list(self._raw_ids)})"
            )
        if log_time_ns < self._last_ns[channel_id]:
            raise RecordingError(f"{topic}: time went back to {log_time_ns * 1e-9} s")
        self._last_ns[channel_id] = log_time_ns
        self._queue.append((channel_id, int(log_time_ns), bytes(payload)))
        self._raw_count += 1
        if (self._count + self._raw_count) % DEFAULT_BATCH == 0:
            self._kick()

    def channel_id(self, topic: str) -> int:
        """The id of a record or extra channel, for :meth:`record_batch`."""
        found = self._channel_ids.get(topic, self._raw_ids.get(topic))
        if found is None:
            raise RecordingError(
                f"{self.path}: no channel {topic!r} (have {[*self._channel_ids, *self._raw_ids]})"
            )
        return found

    def topic(self, channel_id: int) -> str:
        """The topic of a channel id (:meth:`channel_id`'s inverse)."""
        for topic, found in (*self._channel_ids.items(), *self._raw_ids.items()):
            if found == channel_id:
                return topic
        raise RecordingError(f"{self.path}: no channel id {channel_id}")

    def record_batch(
        self, channel_ids: Sequence[int], log_times: Sequence[int], payloads: Sequence[bytes]
    ) -> None:
        """Log ready-made records in file order: per record its channel (:meth:`channel_id`),
        log time [ns] and payload — on a record channel what :meth:`encode` gives (JSON: the
        object :meth:`record` writes, fields with ``t``, keys sorted, as orjson writes them;
        protobuf: the message), on an extra channel what :meth:`record_raw` takes.
        log_time = publish_time. Checked and written as :meth:`record_packed` of them.
        """
        ids, times, payloads = list(channel_ids), list(log_times), list(payloads)
        if len(ids) != len(payloads) or len(times) != len(payloads):
            raise RecordingError("record_batch: ids, times and payloads differ in length")
        self.record_packed(MessageBlock.from_payloads(ids, times, payloads))

    def record_packed(self, block: MessageBlock) -> None:
        """Log the records of a :class:`~cablesim.recording.packed.MessageBlock` (payloads
        as :meth:`record_batch` takes them), what the compiled loop logs per block of periods.

        Checked as one at a time: the channels exist, times do not go back per channel, the
        first record of each record channel matches the schema. The block is one queue entry,
        handed to the MCAP writer whole, which packs its message records in one compiled call
        (:meth:`McapWriter.add_packed`).
        """
        if self._closing:
            raise RecordingError(f"{self.path}: the recorder is closed")
        n = len(block)
        if n == 0:
            return
        # channel ids run 1 … N: the record channels, then the extra ones
        ids = range(1, len(self._last_ns) + 1)
        last = np.array([-1, *(self._last_ns[c] for c in ids)], dtype=np.int64)
        found = block.channels(last)
        if found is None:  # a bad channel or time: the checks one channel at a time say which
            self._refuse(block)
            raise RecordingError(f"{self.path}: the block's channels or times are out of order")
        first, counts, final = found
        present = np.flatnonzero(counts).tolist()
        records = 0
        topics = self._channel_ids
        for topic, channel_id in topics.items():
            if counts[channel_id]:
                records += int(counts[channel_id])
                if channel_id not in self._validated:
                    self._check_first(topic, block.payload(int(first[channel_id])))
                    self._validated.add(channel_id)
        self._last_ns.update(zip(present, final[present].tolist(), strict=True))
        # deque.append is atomic: the block is queued whole or not at all
        self._queue.append((block, None, None))
        self._count += records
        self._raw_count += n - records
        self._kick(_MAX_QUEUED_BATCHES)

    def _refuse(self, block: MessageBlock) -> None:
        """Raise what is wrong with a block's channels or times (the first channel, by id,
        on which the block goes wrong; the schema of its record channels checked on the way,
        as :meth:`record_packed` checks them)."""
        ids, stamps = block.channel_ids, block.log_times
        channels = [int(c) for c in np.unique(ids)]
        topics = {i: t for t, i in (*self._channel_ids.items(), *self._raw_ids.items())}
        unknown = sorted(set(channels) - topics.keys())
        if unknown:
            raise RecordingError(f"{self.path}: no channel ids {unknown} (have {topics})")
        for channel_id in channels:
            where = np.flatnonzero(ids == channel_id)
            t = stamps[where]
            if bool(np.any(t[1:] < t[:-1])):
                raise RecordingError(f"{topics[channel_id]}: time went back in the batch")
            if int(t[0]) < self._last_ns[channel_id]:
                raise RecordingError(
                    f"{topics[channel_id]}: time went back from "
                    f"{self._last_ns[channel_id] * 1e-9} s to {int(t[0]) * 1e-9} s"
                )
            if channel_id in self._channel_ids.values() and channel_id not in self._validated:
                self._check_first(topics[channel_id], block.payload(int(where[0])))

    def add_metadata(self, name: str, data: Mapping[str, str]) -> None:
        """A further metadata record ``name``, written when the log is finished (before its
        summary): what is known only at the end of a run (its diagnostics)."""
        if self._closing:
            raise RecordingError(f"{self.path}: the recorder is closed")
        bad = [k for k, v in data.items() if not (isinstance(k, str) and isinstance(v, str))]
        if bad:
            raise RecordingError(f"metadata must map str to str; bad entries: {bad}")
        self._late_metadata.append((name, dict(data)))

    @property
    def message_count(self) -> int:
        """Records accepted so far on the record channels (extra channels not counted)."""
        return self._count

    @property
    def closed(self) -> bool:
        return self._closing

    def close(self) -> None:
        """Write everything queued, then the summary and indexes; idempotent.

        Raises:
            RecordingError: writing failed (the file keeps what had been written).
        """
        self._closing = True
        _release(self._wake)
        self._thread.join()
        atexit.unregister(self.close)
        self._raise_error()

    def __enter__(self) -> Recorder:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()

    # -- internals ------------------------------------------------------------------------------

    def _check_first(self, topic: str, payload: bytes) -> None:
        # Validating every record would cost ~20 µs each; the first one catches a wrong layout.
        errors = validate(self._decode(payload), self._schema)
        if errors:
            raise RecordingError(f"{topic}: record does not match the schema: {'; '.join(errors)}")

    def _raise_error(self) -> None:
        if self._error is not None and not self._reported:
            self._reported = True
            if isinstance(self._error, RecordingError):
                raise self._error
            raise RecordingError(f"{self.path}: writing failed: {self._error!r}") from self._error

    def _kick(self, limit: int = _MAX_QUEUED) -> None:
        """Wake the writer; wait for it in the foreground, or when more than ``limit`` queue
        entries wait."""
        if self._done:
            self._raise_error()
            return
        if self.mode is None:
            self._idle.acquire(blocking=False)  # forget a pass that ended before this batch
            _release(self._wake)
            self._idle.acquire()
        else:
            _release(self._wake)
            while len(self._queue) > limit and not self._done:
                time.sleep(_BACKPRESSURE_SLEEP)
        if self._done:
            self._raise_error()

    def _run(self) -> None:
        """The writer thread: write queued records until closed, then finish the file."""
        try:
            while True:
                self._wake.acquire()
                self._write_queued()
                if self._closing and not self._queue:
                    break
                _release(self._idle)
            self._finish()
        except BaseException as err:
            self._error = err
            self._queue.clear()
            self._abandon()
        finally:
            self._done = True
            self._closing = True
            _release(self._idle)

    def _write_queued(self) -> None:
        """Write what is queued: single records (channel id, log time, payload) and blocks
        (a :class:`MessageBlock`, None, None), in queue order."""
        queue = self._queue
        if self._sink is not None:
            ids: list[int] = []
            times: list[int] = []
            payloads: list[bytes] = []
            while queue:
                channel_id, log_time, payload = queue.popleft()
                if type(channel_id) is int:
                    ids.append(channel_id)
                    times.append(log_time)
                    payloads.append(payload)
                    continue
                if payloads:
                    self._sink.add_messages(ids, times, payloads)
                    ids, times, payloads = [], [], []
                self._sink.add_packed(channel_id)
            if payloads:
                self._sink.add_messages(ids, times, payloads)
            return
        frames = bytearray()
        pack = _sink.MESSAGE_FRAME.pack
        while queue:
            item = queue.popleft()
            batch = zip(*item[0].lists(), strict=True) if type(item[0]) is not int else (item,)
            for channel_id, log_time, payload in batch:
                frames += pack(_sink.KIND_MESSAGE, len(payload) + 10, channel_id, log_time)
                frames += payload
            if len(frames) >= _PIPE_BLOCK:
                self._send(frames)
                frames = bytearray()
        self._send(frames)

    def _finish(self) -> None:
        if self._sink is not None:
            for name, data in self._late_metadata:
                self._sink.add_metadata(name, data)
            self._sink.finish()
            return
        for name, data in self._late_metadata:
            self._send(_sink.call_frame("add_metadata", name, data))
        self._send(_sink.call_frame("finish"))
        self._stop_process()

    def _abandon(self) -> None:
        """After a failure: release the file or the writer process without raising again."""
        try:
            if self._sink is not None:
                self._sink.finish()
            elif self._process is not None:
                self._process.kill()
                self._process.wait()
        except Exception:
            pass

    def _start_process(
        self, fd: int, chunk_size: int, zstd: ZstdSettings, calls: list[tuple[str, tuple[Any, ...]]]
    ) -> None:
        try:
            self._process = subprocess.Popen(
                [sys.executable, _sink.__file__, str(fd)],
                stdin=subprocess.PIPE,
                stderr=subprocess.PIPE,
                pass_fds=(fd,),
                # out of the terminal's process group: Ctrl-C goes to the recording process,
                # whose handler closes the log; the writer process then finishes it
                start_new_session=True,
            )
        finally:
            os.close(fd)  # the writer process holds its own copy
        assert self._process.stdin is not None
        self._pipe = self._process.stdin.fileno()
        try:
            fcntl.fcntl(self._pipe, _F_SETPIPE_SZ, _PIPE_SIZE)
        except OSError:
            pass  # the default 64 KiB pipe works, it only blocks sooner
        self._send(
            _sink.call_frame("open", chunk_size, _library(), zstd)
            + b"".join(_sink.call_frame(method, *args) for method, args in calls)
        )

    def _send(self, data: bytes | bytearray) -> None:
        view = memoryview(data)
        try:
            while view:
                view = view[os.write(self._pipe, view) :]
        except BrokenPipeError:
            self._stop_process()  # raises with the writer process's own error message if any
            raise RecordingError(f"{self.path}: the writer process has gone") from None

    def _stop_process(self) -> None:
        process = self._process
        if process is None:
            return
        self._process = None
        assert process.stdin is not None and process.stderr is not None
        try:
            process.stdin.close()
        except BrokenPipeError:
            pass
        try:
            rc = process.wait(timeout=_WRITER_PROCESS_TIMEOUT)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait()
            raise RecordingError(f"{self.path}: the writer process did not finish") from None
        stderr = process.stderr.read().decode(errors="replace").strip()
        process.stderr.close()
        if rc != 0:
            raise RecordingError(f"{self.path}: the writer process failed (exit {rc}): {stderr}")


def _locked() -> threading.Lock:
    lock = threading.Lock()
    lock.acquire()
    return lock


def _release(lock: threading.Lock) -> None:
    """Release a lock used as a binary semaphore (a second release is a no-op)."""
    try:
        lock.release()
    except RuntimeError:
        pass


def _check_arguments(
    metadata: Mapping[str, str],
    attachments: Mapping[str, tuple[str, bytes]],
    topics: tuple[str, ...],
) -> None:
    bad = [k for k, v in metadata.items() if not (isinstance(k, str) and isinstance(v, str))]
    if bad:
        raise RecordingError(f"metadata must map str to str; bad entries: {bad}")
    for name, value in attachments.items():
        if not (
            isinstance(value, tuple)
            and len(value) == 2
            and isinstance(value[0], str)
            and isinstance(value[1], (bytes, bytearray))
        ):
            raise RecordingError(f"attachment {name!r} must be (media type, bytes)")
    if not topics or len(set(topics)) != len(topics):
        raise RecordingError(f"channels must be distinct topics, got {topics}")


def open_output(path: Path, make_dirs: bool = False) -> int:
    """Open ``path`` for writing; every failure is a RecordingError raised before any byte."""
    directory = path.parent
    if make_dirs:
        try:
            directory.mkdir(parents=True, exist_ok=True)
        except OSError as err:
            raise RecordingError(f"cannot write {path}: {err.strerror}") from err
    if not directory.is_dir():
        raise RecordingError(f"cannot write {path}: directory {directory} does not exist")
    if path.is_dir():
        raise RecordingError(f"cannot write {path}: it is a directory")
    try:
        # a log that replaces one is a new file, not the old one truncated: ext4 writes a
        # truncated and rewritten file out when it is closed (~1 ms of CPU per 8 MB, and
        # waits), and a reader of the old log keeps reading it. A link is written through; a
        # file this process may not write is left to the open below, which refuses it.
        if stat.S_ISREG(os.lstat(path).st_mode) and os.access(path, os.W_OK):
            os.unlink(path)
    except OSError:
        pass  # none there, or a folder that may not lose it: truncated then
    try:
        return os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC, 0o644)
    except OSError as err:
        raise RecordingError(f"cannot write {path}: {err.strerror}") from err
