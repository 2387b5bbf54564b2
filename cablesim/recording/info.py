"""A human-readable summary of an MCAP log, for ``cablesim info FILE.mcap``."""

from __future__ import annotations

import os
from pathlib import Path

from cablesim.recording.decode import decoder
from cablesim.recording.errors import RecordingError
from cablesim.recording.reader import read_contents

__all__ = ["describe"]


def _size(n: int) -> str:
    for unit in ("B", "kB", "MB"):
        if n < 1000:
            return f"{n:.0f} {unit}" if unit == "B" else f"{n:.1f} {unit}"
        n /= 1000  # type: ignore[assignment]
    return f"{n:.1f} GB"


def describe(path: str | os.PathLike[str]) -> str:
    """Topics with message counts and time span, record fields with shapes, chunks, metadata and
    attachments of the log at ``path``; notes when the file has no summary (killed writer).

    Raises:
        RecordingError: the file cannot be read or is not MCAP.
    """
    path = Path(path)
    contents = read_contents(path)
    lines = [f"{path}  {_size(path.stat().st_size)}  ({contents.header.library})"]
    if not contents.complete:
        lines.append(
            "  no summary: the writer did not close this file"
            + (f"; reading stopped at: {contents.damage}" if contents.damage else "")
            + ". cablesim.recording.recover() rewrites it indexed."
        )
    by_channel: dict[int, list[int]] = {}
    first: dict[int, bytes] = {}
    for message in contents.messages:
        by_channel.setdefault(message.channel_id, []).append(message.log_time)
        first.setdefault(message.channel_id, message.data)
    times = [t for ts in by_channel.values() for t in ts]
    if times:
        start, end = min(times) * 1e-9, max(times) * 1e-9
        lines.append(f"  duration: {end - start:.6g} s  ({start:.6g} s to {end:.6g} s)")
    summary = contents.summary
    if summary is not None and summary.chunk_indexes:
        compressions = sorted({c.compression or "none" for c in summary.chunk_indexes})
        packed = sum(c.compressed_size for c in summary.chunk_indexes)
        raw = sum(c.uncompressed_size for c in summary.chunk_indexes)
        lines.append(
            f"  chunks: {len(summary.chunk_indexes)} ({', '.join(compressions)}), "
            f"{_size(raw)} -> {_size(packed)}"
        )
    lines.append("  topics:")
    for channel_id, channel in contents.channels.items():
        schema = contents.schemas.get(channel.schema_id)
        kind = f"{schema.name} ({schema.encoding})" if schema else "no schema"
        lines.append(
            f"    {channel.topic}  {len(by_channel.get(channel_id, []))} messages  "
            f"{channel.message_encoding}, {kind}"
        )
        if channel_id in first:
            try:
                record = decoder(channel.topic, channel.message_encoding, schema)(first[channel_id])
            except RecordingError as err:
                lines.append(f"      fields: not decoded ({err})")
                continue
            shapes = [
                f"{name}[{len(value)}]" if isinstance(value, list) else name
                for name, value in record.items()
            ]
            lines.append(f"      fields: {', '.join(shapes)}")
    for metadata in contents.metadata:
        entries = ", ".join(f"{k}={v}" for k, v in metadata.metadata.items())
        lines.append(f"  metadata {metadata.name}: {entries}")
    for attachment in contents.attachments:
        lines.append(
            f"  attachment {attachment.name}  {attachment.media_type}  "
            f"{_size(len(attachment.data))}"
        )
    return "\n".join(lines)
