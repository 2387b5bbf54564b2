"""Reading MCAP logs back as numpy arrays, including logs whose writer was killed.

A log closed properly has a summary (indexes, statistics) and is read through it with
``mcap.reader.SeekingReader``. A log without one (a killed writer, a cut file) is read front to
back with ``mcap.stream_reader.StreamReader`` — the engine of ``mcap.reader.NonSeekingReader`` —
in a single pass that collects schemas, channels, attachments, metadata and messages together and
stops at the first record that is cut or fails its CRC. Everything before that point is kept.
"""

from __future__ import annotations

import os
import struct
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import zstandard
from mcap.exceptions import McapError
from mcap.reader import SeekingReader
from mcap.records import Attachment, Channel, Header, Message, Metadata, Schema
from mcap.stream_reader import StreamReader
from mcap.summary import Summary

from cablesim.recording.decode import decode_schema, decoder
from cablesim.recording.errors import RecordingError
from cablesim.recording.recorder import METADATA_NAME, STATE_TOPIC

__all__ = ["Contents", "Log", "read_contents", "read_mcap"]

# What a cut or damaged file raises inside mcap's readers: a short read (EndOfFile is an
# McapError), a truncated struct, an incomplete zstd frame, a CRC mismatch (a ValueError), or bytes
# that are not UTF-8 where a string was expected (also a ValueError).
_DAMAGE = (McapError, struct.error, zstandard.ZstdError, ValueError, EOFError)


@dataclass
class Contents:
    """Every record that could be read from an MCAP file, in file order."""

    header: Header
    schemas: dict[int, Schema]
    channels: dict[int, Channel]
    messages: list[Message]
    """messages on known channels (those on the requested topics only, when filtered)"""
    attachments: list[Attachment]
    metadata: list[Metadata]
    complete: bool
    """whether the file ends with its footer and summary (the writer closed it)"""
    message_counts: dict[str, int] = field(default_factory=dict)
    """topic -> number of readable messages, over every topic (filtered or not)"""
    damage: str = ""
    """why reading stopped early, empty when the whole file was read"""
    summary: Summary | None = None


def read_contents(path: str | os.PathLike[str], topics: list[str] | None = None) -> Contents:
    """All readable records of ``path``; messages limited to ``topics`` when given.

    Raises:
        RecordingError: the file cannot be opened or does not start like an MCAP file.
    """
    path = Path(path)
    try:
        stream = path.open("rb")
    except OSError as err:
        raise RecordingError(f"cannot read {path}: {err.strerror}") from err
    with stream:
        summary = _summary(stream)
        if summary is not None:
            return _read_indexed(stream, summary, topics)
        stream.seek(0)
        return _read_sequential(path, stream, topics)


def _summary(stream: Any) -> Summary | None:
    try:
        reader = SeekingReader(stream)
        return reader.get_summary()
    except _DAMAGE:
        return None  # no footer, or a cut one: read the file front to back


def _read_indexed(stream: Any, summary: Summary, topics: list[str] | None) -> Contents:
    reader = SeekingReader(stream, validate_crcs=True)
    header = reader.get_header()
    messages = [m for _, _, m in reader.iter_messages(topics=topics, log_time_order=False)]
    counts = {c.topic: 0 for c in summary.channels.values()}
    if summary.statistics is not None:
        for channel_id, n in summary.statistics.channel_message_counts.items():
            counts[summary.channels[channel_id].topic] = n
    else:
        for message in messages:
            counts[summary.channels[message.channel_id].topic] += 1
    return Contents(
        header=header,
        schemas=dict(summary.schemas),
        channels=dict(summary.channels),
        messages=messages,
        attachments=list(reader.iter_attachments()),
        metadata=list(reader.iter_metadata()),
        complete=True,
        message_counts=counts,
        summary=summary,
    )


def _read_sequential(path: Path, stream: Any, topics: list[str] | None) -> Contents:
    size = path.stat().st_size
    records = StreamReader(stream, validate_crcs=True, record_size_limit=size).records
    header: Header | None = None
    contents = Contents(
        header=Header("", ""),
        schemas={},
        channels={},
        messages=[],
        attachments=[],
        metadata=[],
        complete=False,
    )
    wanted = set(topics) if topics is not None else None
    counts = contents.message_counts
    try:
        for record in records:
            if isinstance(record, Message):
                channel = contents.channels.get(record.channel_id)
                if channel is None:
                    continue  # its channel record was lost: the message cannot be decoded
                counts[channel.topic] += 1
                if wanted is None or channel.topic in wanted:
                    contents.messages.append(record)
            elif isinstance(record, Header):
                header = record
            elif isinstance(record, Schema):
                contents.schemas[record.id] = record
            elif isinstance(record, Channel):
                contents.channels[record.id] = record
                counts.setdefault(record.topic, 0)
            elif isinstance(record, Attachment):
                contents.attachments.append(record)
            elif isinstance(record, Metadata):
                contents.metadata.append(record)
    except _DAMAGE as err:
        if header is None:
            raise RecordingError(f"{path} is not an MCAP file ({err})") from err
        contents.damage = f"{type(err).__name__}: {err}" if str(err) else type(err).__name__
    else:
        # the whole file parsed, footer included, yet there was no summary to read it by
        contents.complete = True
    if header is None:
        raise RecordingError(f"{path} is not an MCAP file")
    contents.header = header
    return contents


@dataclass
class Log:
    """One topic of an MCAP log as arrays.

    ``fields[name]`` has shape (N,) for scalars and strings, (N, k) for arrays, where N is the
    number of messages; values that were not finite (logged as JSON null) read back as NaN.
    """

    path: Path
    topic: str
    fields: dict[str, np.ndarray]
    log_time: np.ndarray
    """log time of each message [ns], shape (N,), int64"""
    topics: dict[str, int]
    """every topic in the file -> its number of (readable) messages"""
    metadata: dict[str, str]
    """the ``cablesim`` metadata record"""
    attachments: dict[str, bytes]
    attachment_media_types: dict[str, str] = field(default_factory=dict)
    metadata_records: dict[str, dict[str, str]] = field(default_factory=dict)
    """every metadata record by name"""
    schema: dict[str, Any] | None = None
    """the topic's JSON Schema (``None`` for a protobuf channel: see :attr:`encoding`)"""
    encoding: str = "json"
    """the topic's message encoding: ``json`` or ``protobuf``"""
    complete: bool = True
    """False for a file without summary (killed writer): :func:`recover` can index it"""
    damage: str = ""

    @property
    def t(self) -> np.ndarray:
        """simulation time [s], shape (N,)"""
        return self.fields.get("t", np.zeros(0))

    def __getitem__(self, name: str) -> np.ndarray:
        try:
            return self.fields[name]
        except KeyError:
            raise KeyError(
                f"{self.path}: no field {name!r} on {self.topic} (have {list(self.fields)})"
            ) from None

    def __len__(self) -> int:
        return len(self.log_time)


def read_mcap(path: str | os.PathLike[str], topic: str = STATE_TOPIC) -> Log:
    """Read the messages of ``topic`` from an MCAP log written by :class:`Recorder`.

    Reads logs without a summary (the writer was killed) up to the first damaged record, in
    either message encoding (``json`` or ``protobuf``, :mod:`cablesim.recording.decode`): the
    same record gives the same arrays.

    Raises:
        RecordingError: the file cannot be read, is not MCAP, or has no channel ``topic``.
    """
    contents = read_contents(path, [topic])
    channel = next((c for c in contents.channels.values() if c.topic == topic), None)
    if channel is None:
        have = sorted({c.topic for c in contents.channels.values()})
        raise RecordingError(f"{path}: no topic {topic!r} (have {have})")
    schema_record = contents.schemas.get(channel.schema_id)
    decode = decoder(topic, channel.message_encoding, schema_record)
    records = [decode(m.data) for m in contents.messages]
    metadata_records = {m.name: dict(m.metadata) for m in contents.metadata}
    return Log(
        path=Path(path),
        topic=topic,
        fields=columns(records),
        log_time=np.array([m.log_time for m in contents.messages], dtype=np.int64),
        topics=dict(contents.message_counts),
        metadata=metadata_records.get(METADATA_NAME, {}),
        attachments={a.name: a.data for a in contents.attachments},
        attachment_media_types={a.name: a.media_type for a in contents.attachments},
        metadata_records=metadata_records,
        schema=decode_schema(schema_record),
        encoding=channel.message_encoding,
        complete=contents.complete,
        damage=contents.damage,
    )


def columns(records: list[dict[str, Any]]) -> dict[str, np.ndarray]:
    """Decoded records -> one array per field, keys in order of first appearance.

    Strings give arrays of ``str``; numbers and arrays of numbers give float arrays of shape (N,)
    or (N, k), with NaN for null and for records that lack the field. Ragged arrays give object
    arrays.
    """
    names: dict[str, None] = {}
    for record in records:
        for name in record:
            names.setdefault(name)
    out: dict[str, np.ndarray] = {}
    for name in names:
        values = [record.get(name) for record in records]
        present = [v for v in values if v is not None]
        if present and all(isinstance(v, str) for v in present):
            out[name] = np.array([v if v is not None else "" for v in values], dtype=str)
            continue
        if len(present) < len(values) and present and isinstance(present[0], list):
            missing = [None] * len(present[0])
            values = [missing if v is None else v for v in values]
        try:
            out[name] = np.array(values, dtype=float)
        except (ValueError, TypeError):
            out[name] = np.array(values, dtype=object)
    return out
