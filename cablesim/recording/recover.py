"""Rewriting what survives of a cut MCAP log (a killed writer) as a valid, indexed file."""

from __future__ import annotations

import os
from pathlib import Path

from mcap.writer import CompressionType, IndexType, Writer

from cablesim.recording.reader import read_contents
from cablesim.recording.recorder import DEFAULT_CHUNK_SIZE, open_output
from cablesim.recording.sink import FdStream

__all__ = ["recover"]


def recover(path: str | os.PathLike[str], out: str | os.PathLike[str]) -> int:
    """Write to ``out`` every record of ``path`` that can still be read, with a full summary.

    Schemas, channels, attachments and metadata that survived are kept, messages keep their
    order, log/publish times and sequence numbers. ``out`` may be ``path`` itself (the file is
    replaced only once the new one is complete).

    Returns:
        the number of messages saved.

    Raises:
        RecordingError: ``path`` is not an MCAP file or ``out`` cannot be written.
    """
    source, target = Path(path), Path(out)
    contents = read_contents(source)
    in_place = target.resolve() == source.resolve()
    written = target.with_name(f".{target.name}.recovering") if in_place else target
    fd = open_output(written)
    stream = FdStream(fd)
    try:
        writer = Writer(
            stream,  # type: ignore[arg-type]  # duck-typed stream
            chunk_size=DEFAULT_CHUNK_SIZE,
            compression=CompressionType.ZSTD,
            index_types=IndexType.ALL,
        )
        writer.start(profile=contents.header.profile, library=contents.header.library)
        for attachment in contents.attachments:
            writer.add_attachment(
                create_time=attachment.create_time,
                log_time=attachment.log_time,
                name=attachment.name,
                media_type=attachment.media_type,
                data=attachment.data,
            )
        for metadata in contents.metadata:
            writer.add_metadata(metadata.name, dict(metadata.metadata))
        schema_ids = {
            old: writer.register_schema(s.name, s.encoding, s.data)
            for old, s in contents.schemas.items()
        }
        schema_ids[0] = 0  # "no schema"
        channel_ids = {
            old: writer.register_channel(
                c.topic, c.message_encoding, schema_ids[c.schema_id], dict(c.metadata)
            )
            for old, c in contents.channels.items()
            if c.schema_id in schema_ids
        }
        saved = 0
        for message in contents.messages:
            channel_id = channel_ids.get(message.channel_id)
            if channel_id is None:
                continue
            writer.add_message(
                channel_id=channel_id,
                log_time=message.log_time,
                data=message.data,
                publish_time=message.publish_time,
                sequence=message.sequence,
            )
            saved += 1
        writer.finish()
    except BaseException:
        stream.close()
        written.unlink(missing_ok=True)
        raise
    stream.close()
    if in_place:
        os.replace(written, target)
    return saved
