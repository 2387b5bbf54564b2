"""An MCAP file writer for trajectory logs: chunked, zstd-compressed, fully indexed.

It writes the records of the MCAP format (https://mcap.dev/spec) itself, in the layout of the
``mcap`` package's ``Writer(chunk_size=..., compression=ZSTD, index_types=ALL)`` with its other
defaults (schemas and channels repeated in the summary, statistics, summary offsets, CRCs of the
chunks, attachments and summary, no data-section CRC): given the same calls and the same zstd
compressor (:func:`chunk_compressor`; ``mcap.Writer`` calls ``zstandard.compress``, level 3),
the two write the same bytes (``tests/test_mcap_writer.py`` checks that). What it saves is the
per-message Python work of that writer: :meth:`McapWriter.add_messages` takes a batch of
messages, packs each message record with one ``struct`` call, and builds a chunk's message
indexes, statistics and chunk index once per chunk from the offsets and times it collected;
:meth:`McapWriter.add_packed` takes a block of messages as flat arrays and builds its message
records in compiled calls straight into a chunk buffer that is reused from chunk to chunk and
compressed without a copy, and the chunk's message indexes in one more.

Records reach the file descriptor without a user-space buffer: a chunk with its message indexes
is one ``writev`` as soon as it is complete, so a killed process leaves every finished chunk on
disk for :func:`cablesim.recording.recover`. It imports only the standard library,
``zstandard`` and ``zlib_ng`` (it runs in the writer process of :mod:`cablesim.recording.sink`
too); the CRC32s are zlib-ng's (the same CRC as ``zlib.crc32``, with the carry-less multiply
instructions: ~45 GB/s against zlib's ~5 GB/s here, 0.01 against 0.12 µs per protobuf record);
:meth:`McapWriter.add_packed`, which the writer process does not call, imports numpy and the
compiled kernels of :mod:`cablesim.recording._kernels` when first called.

All integers are little-endian; times are nanoseconds.
"""

from __future__ import annotations

import itertools
import os
import struct
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

import zstandard
from zlib_ng.zlib_ng import crc32 as _crc32

__all__ = ["MAGIC", "ZSTD_LEVEL", "McapWriter", "ZstdSettings", "chunk_compressor"]

#: the file's first and last 8 bytes
MAGIC = b"\x89MCAP0\r\n"
#: zstd level of the chunks: the level of ``zstandard.compress``, which ``mcap.Writer`` calls
ZSTD_LEVEL = 3
#: how the chunks are compressed: a zstd level, or zstd's compression parameters by name (the
#: keywords of ``zstandard.ZstdCompressionParameters``: window_log, hash_log, min_match, ...);
#: plain data, so that it crosses the pipe to the writer process
ZstdSettings = int | Mapping[str, int]


def chunk_compressor(settings: ZstdSettings) -> zstandard.ZstdCompressor:
    """The zstd compressor of the chunks: ``ZstdCompressor(level=settings)`` for a level, else
    one with the compression parameters ``settings``. Frames with the content size and without
    a checksum (``zstandard``'s defaults, which ``zstandard.compress`` and so ``mcap.Writer``
    use; the chunk record has its own CRC). One is made per file and reused for every chunk."""
    if isinstance(settings, int):
        return zstandard.ZstdCompressor(level=settings)
    return zstandard.ZstdCompressor(
        compression_params=zstandard.ZstdCompressionParameters(**settings)
    )


# opcodes of the MCAP records
_HEADER = 0x01
_FOOTER = 0x02
_SCHEMA = 0x03
_CHANNEL = 0x04
_MESSAGE = 0x05
_CHUNK = 0x06
_MESSAGE_INDEX = 0x07
_CHUNK_INDEX = 0x08
_ATTACHMENT = 0x09
_ATTACHMENT_INDEX = 0x0A
_STATISTICS = 0x0B
_METADATA = 0x0C
_METADATA_INDEX = 0x0D
_SUMMARY_OFFSET = 0x0E
_DATA_END = 0x0F

#: a message record up to its data: opcode, record length, channel id, sequence, log time,
#: publish time
_MESSAGE_HEAD = struct.Struct("<BQHIQQ")
_MESSAGE_OVERHEAD = _MESSAGE_HEAD.size - 9  # record length of a message = this + data bytes
#: a chunk record up to its compressed records: opcode, length, start and end time,
#: uncompressed size and CRC, then the compression string and the records' byte length
_CHUNK_HEAD = struct.Struct("<BQQQQI")
_COMPRESSION = b"zstd"
_SEQUENCE_MASK = 0xFFFFFFFF  # the sequence field is a uint32: it wraps
_U16 = struct.Struct("<H")
_U32 = struct.Struct("<I")
_U64 = struct.Struct("<Q")
_RECORD_HEAD = struct.Struct("<BQ")
_SUMMARY_OFFSET_RECORD = struct.Struct("<BQBQQ")
_FOOTER_HEAD = struct.Struct("<BQQQ")
_FOOTER_LENGTH = 8 + 8 + 4


def _text(value: str) -> bytes:
    """A string field: its UTF-8 byte length (uint32), then the bytes."""
    data = value.encode()
    return _U32.pack(len(data)) + data


def _string_map(values: Mapping[str, str]) -> bytes:
    """A map<string, string> field: its byte length (uint32), then key, value, key, ..."""
    body = b"".join(_text(k) + _text(v) for k, v in values.items())
    return _U32.pack(len(body)) + body


def _record(opcode: int, *fields: bytes) -> bytes:
    body = b"".join(fields)
    return _RECORD_HEAD.pack(opcode, len(body)) + body


def _id_map(entries: Iterable[tuple[int, int]]) -> bytes:
    """A map<uint16, uint64> field (channel id to offset or count)."""
    body = b"".join(_U16.pack(key) + _U64.pack(value) for key, value in entries)
    return _U32.pack(len(body)) + body


class McapWriter:
    """Writes one MCAP file to an open, empty, writable file descriptor (owned from then on).

    Args:
        fd: the file descriptor; closed by :meth:`finish` (or :meth:`close`).
        chunk_size: a chunk is compressed and written as soon as its uncompressed records
            exceed this many bytes [bytes].
        library: the header's library string.
        profile: the header's profile string.
        zstd: how the chunks are compressed (:func:`chunk_compressor`; by default at
            :data:`ZSTD_LEVEL`, as ``mcap.Writer`` compresses them).

    Call :meth:`add_schema` and :meth:`add_channel` before the channel's messages;
    :meth:`add_attachment` and :meth:`add_metadata` write their record at once (before the
    chunk in progress); :meth:`finish` writes the last chunk and the summary.
    """

    def __init__(
        self,
        fd: int,
        chunk_size: int,
        library: str,
        profile: str = "",
        zstd: ZstdSettings = ZSTD_LEVEL,
    ) -> None:
        self._fd = fd
        self._position = 0
        self._chunk_size = int(chunk_size)
        self._compressor = chunk_compressor(zstd)
        # the chunk in progress: its records, their byte count, and per channel (in the order
        # of the channels' first message in it) the flat list time, offset, time, offset, ...
        self._parts: list[Any] = []  # bytes and uint8 arrays
        self._count = 0
        self._index: dict[int, list[int]] = {}
        # add_packed's records go into one buffer, reused from chunk to chunk: the chunk's
        # bytes in it up to _fill, those from _segment on not yet in _parts; its index entries
        # (channel id, log time, offset in the chunk), _k of them (numpy arrays, or None)
        self._buffer: Any = None
        self._fill = 0
        self._segment = 0
        self._entries: Any = None
        self._k = 0
        self._schemas: list[bytes] = []  # schema records, by id - 1
        self._channels: list[bytes] = []  # channel records, by id - 1
        self._sequence: dict[int, itertools.count[int]] = {}
        # the summary's parts
        self._chunk_indexes: list[bytes] = []
        self._attachment_indexes: list[bytes] = []
        self._metadata_indexes: list[bytes] = []
        self._message_counts: dict[int, int] = {}
        self._message_count = 0
        self._start_time = 0
        self._end_time = 0
        self._attachments = 0
        self._metadata = 0
        self._finished = False
        self._write(MAGIC, _record(_HEADER, _text(profile), _text(library)))

    # -- records before and beside the messages --------------------------------------------------

    def add_attachment(
        self, name: str, media_type: str, data: bytes, log_time: int = 0, create_time: int = 0
    ) -> None:
        """An attachment record (with its CRC) and its index; times [ns]."""
        body = (
            _U64.pack(log_time) + _U64.pack(create_time) + _text(name) + _text(media_type)
        ) + _U64.pack(len(data))
        crc = _crc32(data, _crc32(body))
        head = _RECORD_HEAD.pack(_ATTACHMENT, len(body) + len(data) + 4)
        offset = self._position
        self._write(head, body, data, _U32.pack(crc))
        length = self._position - offset
        self._attachments += 1
        fields = (offset, length, log_time, create_time, len(data))
        self._attachment_indexes.append(
            _record(
                _ATTACHMENT_INDEX,
                *(_U64.pack(v) for v in fields),
                _text(name),
                _text(media_type),
            )
        )

    def add_metadata(self, name: str, data: Mapping[str, str]) -> None:
        """A metadata record (a string map) and its index."""
        record = _record(_METADATA, _text(name), _string_map(data))
        offset = self._position
        self._write(record)
        self._metadata += 1
        self._metadata_indexes.append(
            _record(_METADATA_INDEX, _U64.pack(offset), _U64.pack(len(record)), _text(name))
        )

    def add_schema(self, name: str, encoding: str, data: bytes) -> int:
        """A schema record in the chunk in progress; returns its id (1, 2, ...)."""
        schema_id = len(self._schemas) + 1
        record = _record(
            _SCHEMA,
            _U16.pack(schema_id),
            _text(name),
            _text(encoding),
            _U32.pack(len(data)),
            bytes(data),
        )
        self._schemas.append(record)
        self._add_to_chunk(record)
        return schema_id

    def add_channel(
        self,
        topic: str,
        message_encoding: str,
        schema_id: int,
        metadata: Mapping[str, str] | None = None,
    ) -> int:
        """A channel record in the chunk in progress; returns its id (1, 2, ...)."""
        channel_id = len(self._channels) + 1
        record = _record(
            _CHANNEL,
            _U16.pack(channel_id),
            _U16.pack(schema_id),
            _text(topic),
            _text(message_encoding),
            _string_map(metadata or {}),
        )
        self._channels.append(record)
        self._sequence[channel_id] = itertools.count()
        self._add_to_chunk(record)
        return channel_id

    def _add_to_chunk(self, record: bytes) -> None:
        self._close_segment()
        self._parts.append(record)
        self._count += len(record)
        if self._count > self._chunk_size and (self._index or self._k):
            self._finish_chunk()

    # -- messages ------------------------------------------------------------------------------

    def add_messages(
        self,
        channel_ids: Sequence[int],
        log_times: Sequence[int],
        payloads: Sequence[bytes],
        publish_times: Sequence[int] | None = None,
        sequences: Sequence[int] | None = None,
    ) -> None:
        """Messages, in file order: channel ids, log times [ns] and payloads of equal length.

        ``publish_times`` default to the log times; ``sequences`` to the number of messages
        the channel received before without explicit sequences (mod 2³², the field's range):
        give them for every message of a channel or for none.
        """
        self._close_segment()
        if self._k:
            self._index_entries()
        if sequences is None:
            counters = self._sequence
            sequences = [next(counters[c]) & _SEQUENCE_MASK for c in channel_ids]
        pack = _MESSAGE_HEAD.pack
        parts, index, limit = self._parts, self._index, self._chunk_size
        count = self._count
        for channel_id, log_time, publish_time, sequence, data in zip(
            channel_ids,
            log_times,
            log_times if publish_times is None else publish_times,
            sequences,
            payloads,
            strict=True,
        ):
            entries = index.get(channel_id)
            if entries is None:
                entries = index[channel_id] = []
            entries += (log_time, count)
            size = len(data)
            parts += (
                pack(
                    _MESSAGE, _MESSAGE_OVERHEAD + size, channel_id, sequence, log_time, publish_time
                ),
                data,
            )
            count += _MESSAGE_HEAD.size + size
            if count > limit:
                self._count = count
                self._finish_chunk()
                count = 0
        self._count = count

    def add_packed(
        self,
        channel_ids: Any,
        log_times: Any,
        data: Any,
        starts: Any,
        sizes: Any,
    ) -> None:
        """Messages in file order as flat arrays (int64 but ``data``, uint8): message ``i`` on
        channel ``channel_ids[i]`` at ``log_times[i]`` [ns] (its publish time too), its data
        ``data[starts[i]:starts[i] + sizes[i]]``; sequences as :meth:`add_messages` numbers
        them. The same records as :meth:`add_messages` of those messages, built by compiled
        kernels (:mod:`cablesim.recording._kernels`, which this method imports with numpy: the
        writer process never calls it) straight into a chunk buffer that is compressed without
        a copy, with the message indexes from the offsets and times they collect."""
        import numpy as np

        from cablesim.recording._kernels import MESSAGE_HEAD, chunk_messages

        ids = np.asarray(channel_ids, dtype=np.int64)
        times = np.asarray(log_times, dtype=np.int64)
        starts = np.asarray(starts, dtype=np.int64)
        sizes = np.asarray(sizes, dtype=np.int64)
        if not isinstance(data, np.ndarray):
            data = np.frombuffer(data, dtype=np.uint8)
        n = sizes.shape[0]
        if not (ids.shape == times.shape == np.shape(starts) == (n,)):
            raise ValueError("channel ids, log times, starts and sizes differ in length")
        if n == 0:
            return
        # the kernel copies and counts without bounds checks
        if sizes.min() < 0 or starts.min() < 0 or int((starts + sizes).max()) > data.shape[0]:
            raise ValueError("a message's data lies outside the data array")
        if ids.min() < 1 or ids.max() > len(self._channels):
            raise KeyError(f"a message on a channel not added: {sorted(set(ids.tolist()))}")
        counters = self._sequence
        sequences = np.zeros(len(self._channels) + 1, dtype=np.int64)
        for channel_id, counter in counters.items():
            sequences[channel_id] = next(counter)
        total = int(sizes.sum()) + n * MESSAGE_HEAD
        limit = self._chunk_size
        a = 0
        while a < n:
            buffer, entries = self._reserve(total, n - a)
            a, self._fill, self._count, self._k = chunk_messages(
                ids,
                times,
                data,
                starts,
                sizes,
                a,
                n,
                sequences,
                buffer,
                self._fill,
                self._count,
                limit,
                entries,
                self._k,
            )
            if self._count > limit:
                self._finish_chunk()
        for channel_id in counters:
            counters[channel_id] = itertools.count(int(sequences[channel_id]))

    def _reserve(self, nbytes: int, messages: int) -> tuple[Any, Any]:
        """The chunk buffer and the index entries of :meth:`add_packed`, with room for
        ``nbytes`` more bytes and ``messages`` more entries (grown to twice what they need)."""
        import numpy as np

        buffer, entries = self._buffer, self._entries
        if buffer is None or buffer.shape[0] < self._fill + nbytes:
            grown = np.empty(2 * (self._fill + nbytes), dtype=np.uint8)
            if buffer is not None:
                # the bytes in parts are views of the old buffer, which they keep alive
                grown[self._segment : self._fill] = buffer[self._segment : self._fill]
            buffer = self._buffer = grown
        if entries is None or entries.shape[0] < self._k + messages:
            grown = np.empty((2 * (self._k + messages), 3), dtype=np.int64)
            if entries is not None:
                grown[: self._k] = entries[: self._k]
            entries = self._entries = grown
        return buffer, entries

    def _close_segment(self) -> None:
        """Put what :meth:`add_packed` wrote into the chunk buffer since the chunk's last part
        into the chunk's parts (before a part of another kind)."""
        if self._fill > self._segment:
            self._parts.append(self._buffer[self._segment : self._fill])
            self._segment = self._fill

    def _index_entries(self) -> None:
        """Move :meth:`add_packed`'s index entries of the chunk into :meth:`add_messages`'
        index (they follow its entries in the file)."""
        index = self._index
        for channel_id, log_time, offset in self._entries[: self._k].tolist():
            entries = index.get(channel_id)
            if entries is None:
                entries = index[channel_id] = []
            entries += (log_time, offset)
        self._k = 0

    def _finish_chunk(self) -> None:
        """Compress and write the chunk in progress, then its message indexes."""
        self._close_segment()
        parts = self._parts
        records = parts[0] if len(parts) == 1 else b"".join(parts)
        size = len(records)
        compressed = self._compressor.compress(records)
        if self._k and self._index:
            self._index_entries()
        if self._k:
            start, end, channels, indexes = self._packed_indexes()
        else:
            start, end, channels, indexes = self._listed_indexes()
        head = _CHUNK_HEAD.pack(
            _CHUNK,
            _CHUNK_HEAD.size - 9 + 4 + len(_COMPRESSION) + 8 + len(compressed),
            start,
            end,
            size,
            _crc32(records),
        )
        head += _U32.pack(len(_COMPRESSION)) + _COMPRESSION + _U64.pack(len(compressed))
        chunk_start = self._position
        chunk_length = len(head) + len(compressed)
        # message indexes, one per channel in the order of its first message in the chunk
        offsets: list[tuple[int, int]] = []
        at = chunk_start + chunk_length
        counts = self._message_counts
        for channel_id, n, length in channels:
            offsets.append((channel_id, at))
            at += length
            counts[channel_id] = counts.get(channel_id, 0) + n
            self._message_count += n
        self._write(head, compressed, *indexes)
        index_length = self._position - chunk_start - chunk_length
        if len(self._chunk_indexes) == 0:
            self._start_time = start
        self._start_time = min(self._start_time, start)
        self._end_time = max(self._end_time, end)
        self._chunk_indexes.append(
            _record(
                _CHUNK_INDEX,
                _U64.pack(start),
                _U64.pack(end),
                _U64.pack(chunk_start),
                _U64.pack(chunk_length),
                _id_map(offsets),
                _U64.pack(index_length),
                _U32.pack(len(_COMPRESSION)) + _COMPRESSION,
                _U64.pack(len(compressed)),
                _U64.pack(size),
            )
        )
        parts.clear()
        self._count = self._fill = self._segment = self._k = 0
        self._index.clear()

    def _listed_indexes(self) -> tuple[int, int, list[tuple[int, int, int]], list[bytes]]:
        """(least and greatest log time, (channel id, messages, record bytes) per message
        index, the records) of the chunk's index as :meth:`add_messages` keeps it."""
        index = self._index
        times = [t for entries in index.values() for t in entries[0::2]]
        channels: list[tuple[int, int, int]] = []
        indexes: list[bytes] = []
        for channel_id, entries in index.items():
            body = _U16.pack(channel_id) + _U32.pack(8 * len(entries))
            body += struct.pack(f"<{len(entries)}Q", *entries)
            indexes.append(_RECORD_HEAD.pack(_MESSAGE_INDEX, len(body)) + body)
            channels.append((channel_id, len(entries) // 2, len(indexes[-1])))
        return min(times), max(times), channels, indexes

    def _packed_indexes(self) -> tuple[int, int, list[tuple[int, int, int]], list[Any]]:
        """:meth:`_listed_indexes` of :meth:`add_packed`'s index entries (one compiled call)."""
        import numpy as np

        from cablesim.recording._kernels import MESSAGE_INDEX_HEAD, message_indexes

        k = self._k
        n_channels = len(self._channels)
        ids = np.zeros(n_channels, dtype=np.int64)
        counts = np.zeros(n_channels, dtype=np.int64)
        out = np.empty(n_channels * MESSAGE_INDEX_HEAD + 16 * k, dtype=np.uint8)
        n, length, start, end = message_indexes(self._entries, k, ids, counts, out)
        channels = [
            (c, m, MESSAGE_INDEX_HEAD + 16 * m)
            for c, m in zip(ids[:n].tolist(), counts[:n].tolist(), strict=True)
        ]
        return start, end, channels, [out[:length]]

    # -- the end -------------------------------------------------------------------------------

    def finish(self) -> None:
        """Write the last chunk (if it holds a message), the data end, the summary (schemas,
        channels, statistics, chunk, attachment and metadata indexes, summary offsets), the
        footer and the closing magic; then close the file descriptor. Idempotent."""
        if self._finished:
            return
        self._finished = True
        try:
            if self._index or self._k:
                self._finish_chunk()
            self._write(_record(_DATA_END, _U32.pack(0)))
            summary_start = self._position
            statistics = _record(
                _STATISTICS,
                _U64.pack(self._message_count),
                _U16.pack(len(self._schemas)),
                _U32.pack(len(self._channels)),
                _U32.pack(self._attachments),
                _U32.pack(self._metadata),
                _U32.pack(len(self._chunk_indexes)),
                _U64.pack(self._start_time),
                _U64.pack(self._end_time),
                _id_map(self._message_counts.items()),
            )
            groups = (
                (_SCHEMA, self._schemas),
                (_CHANNEL, self._channels),
                (_STATISTICS, [statistics]),
                (_CHUNK_INDEX, self._chunk_indexes),
                (_ATTACHMENT_INDEX, self._attachment_indexes),
                (_METADATA_INDEX, self._metadata_indexes),
            )
            summary = bytearray()
            offsets = bytearray()
            for opcode, records in groups:
                start = summary_start + len(summary)
                for record in records:
                    summary += record
                offsets += _SUMMARY_OFFSET_RECORD.pack(
                    _SUMMARY_OFFSET, 17, opcode, start, summary_start + len(summary) - start
                )
            offsets_start = summary_start + len(summary)
            summary += offsets
            footer = _FOOTER_HEAD.pack(_FOOTER, _FOOTER_LENGTH, summary_start, offsets_start)
            crc = _crc32(footer, _crc32(summary))
            self._write(bytes(summary), footer, _U32.pack(crc), MAGIC)
        finally:
            os.close(self._fd)

    def close(self) -> None:
        """Close the file descriptor without finishing the file (after a failure)."""
        if not self._finished:
            self._finished = True
            os.close(self._fd)

    def _write(self, *buffers: bytes) -> None:
        """Write the buffers in order, all of them (one system call unless the OS writes less)."""
        written = os.writev(self._fd, buffers)
        total = sum(len(b) for b in buffers)
        self._position += written
        if written < total:
            rest = memoryview(b"".join(buffers))[written:]
            while rest:
                n = os.write(self._fd, rest)
                rest = rest[n:]
                self._position += n
