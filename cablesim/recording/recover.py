"""Rewriting what survives of a cut MCAP log (a killed writer) as a valid, indexed file."""

from __future__ import annotations

import os
from pathlib import Path

from cablesim.recording.mcap_writer import McapWriter
from cablesim.recording.reader import read_contents
from cablesim.recording.recorder import DEFAULT_CHUNK_SIZE, open_output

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
    writer = McapWriter(
        open_output(written),
        DEFAULT_CHUNK_SIZE,
        library=contents.header.library,
        profile=contents.header.profile,
    )
    try:
        for attachment in contents.attachments:
            writer.add_attachment(
                attachment.name,
                attachment.media_type,
                attachment.data,
                log_time=attachment.log_time,
                create_time=attachment.create_time,
            )
        for metadata in contents.metadata:
            writer.add_metadata(metadata.name, dict(metadata.metadata))
        schema_ids = {
            old: writer.add_schema(s.name, s.encoding, s.data)
            for old, s in contents.schemas.items()
        }
        schema_ids[0] = 0  # "no schema"
        channel_ids = {
            old: writer.add_channel(
                c.topic, c.message_encoding, schema_ids[c.schema_id], dict(c.metadata)
            )
            for old, c in contents.channels.items()
            if c.schema_id in schema_ids
        }
        kept = [m for m in contents.messages if m.channel_id in channel_ids]
        writer.add_messages(
            [channel_ids[m.channel_id] for m in kept],
            [m.log_time for m in kept],
            [m.data for m in kept],
            publish_times=[m.publish_time for m in kept],
            sequences=[m.sequence for m in kept],
        )
        writer.finish()
    except BaseException:
        writer.close()
        written.unlink(missing_ok=True)
        raise
    if in_place:
        os.replace(written, target)
    return len(kept)
