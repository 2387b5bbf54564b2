"""The MCAP writing end of a recorder, in-process or as a separate writer process.

:class:`McapSink` makes every call into :class:`~cablesim.recording.mcap_writer.McapWriter`
that a log needs, in one fixed order, so a recorder writing in the calling thread and one feeding
a writer process through a pipe produce byte-identical files. Each chunk reaches the operating
system as soon as it is complete, so a killed process leaves every finished chunk on disk for
:func:`cablesim.recording.recover`.

Run as a script (``python sink.py FD``), this module is the writer process: it reads frames from
standard input and writes the log to the inherited descriptor ``FD``. It imports only the standard
library and :mod:`cablesim.recording.mcap_writer` (standard library, ``zstandard`` and
``zlib_ng``) so that it starts quickly and does not load the simulator.
"""

from __future__ import annotations

import os
import pickle
import signal
import struct
import sys
import traceback
from collections.abc import Sequence
from typing import Any

if __name__ == "__main__":  # the writer process: the module beside this file, not the package
    from mcap_writer import ZSTD_LEVEL, McapWriter, ZstdSettings
else:
    from cablesim.recording.mcap_writer import ZSTD_LEVEL, McapWriter, ZstdSettings

__all__ = ["FRAME", "KIND_CALL", "KIND_MESSAGE", "MESSAGE_FRAME", "McapSink"]

#: frame header in the pipe: kind, body length [bytes]
FRAME = struct.Struct("<BI")
#: message frame header: kind, body length, channel id, log time [ns]; the payload follows
MESSAGE_FRAME = struct.Struct("<BIHQ")
_MESSAGE_BODY = struct.Struct("<HQ")
KIND_CALL = 0  # body: pickled (method name, args) of McapSink
KIND_MESSAGE = 1

#: MCAP's schema and message encodings of a channel unless given (the JSON records and scene)
SCHEMA_ENCODING = "jsonschema"
MESSAGE_ENCODING = "json"


class McapSink:
    """Writes one log: header, attachments, metadata, schema, channels, messages, summary.

    Args:
        fd: an open, writable, empty file; the sink owns and closes it.
        chunk_size: uncompressed bytes after which a chunk is compressed (zstd) and written.
        library: the header's library string.
        zstd: how the chunks are compressed (a zstd level or parameters:
            :func:`~cablesim.recording.mcap_writer.chunk_compressor`).
    """

    def __init__(
        self, fd: int, chunk_size: int, library: str, zstd: ZstdSettings = ZSTD_LEVEL
    ) -> None:
        self._writer = McapWriter(fd, chunk_size, library, zstd=zstd)

    def add_attachment(self, name: str, media_type: str, data: bytes) -> None:
        # times are 0 (the start of simulation) so that a log depends on its inputs only
        self._writer.add_attachment(name, media_type, data, log_time=0, create_time=0)

    def add_metadata(self, name: str, data: dict[str, str]) -> None:
        self._writer.add_metadata(name, data)

    def add_schema(self, name: str, data: bytes, encoding: str = SCHEMA_ENCODING) -> int:
        return self._writer.add_schema(name, encoding, data)

    def add_channel(self, topic: str, schema_id: int, encoding: str = MESSAGE_ENCODING) -> int:
        return self._writer.add_channel(topic, encoding, schema_id)

    def add_messages(
        self, channel_ids: Sequence[int], log_times: Sequence[int], payloads: Sequence[bytes]
    ) -> None:
        """Messages in file order; log time = publish time [ns]; sequence = the message's index
        on its channel."""
        self._writer.add_messages(channel_ids, log_times, payloads)

    def add_packed(self, block: Any) -> None:
        """The messages of a :class:`~cablesim.recording.packed.MessageBlock`, as
        :meth:`add_messages` writes them."""
        self._writer.add_packed(
            block.channel_ids, block.log_times, block.data, block.starts, block.sizes
        )

    def finish(self) -> None:
        """Write the last chunk and the summary (indexes, statistics), then close the file."""
        self._writer.finish()


def _serve(out_fd: int) -> int:
    """Writer-process loop: apply frames from stdin to a sink until a ``finish`` call or EOF."""
    sink: McapSink | None = None
    buffer = bytearray()
    # the messages of the frames read so far, written before the next call and after each read
    channel_ids: list[int] = []
    log_times: list[int] = []
    payloads: list[bytes] = []

    def flush() -> None:
        if payloads:
            assert sink is not None
            sink.add_messages(channel_ids, log_times, payloads)
            channel_ids.clear()
            log_times.clear()
            payloads.clear()

    while True:
        block = os.read(0, 1 << 20)
        if not block:
            break  # the recording process is gone: keep what arrived and finalise the file
        buffer += block
        position = 0
        end = len(buffer)
        while end - position >= FRAME.size:
            kind, length = FRAME.unpack_from(buffer, position)
            start = position + FRAME.size
            if end - start < length:
                break
            if kind == KIND_MESSAGE:
                channel_id, log_time = _MESSAGE_BODY.unpack_from(buffer, start)
                channel_ids.append(channel_id)
                log_times.append(log_time)
                payloads.append(bytes(buffer[start + _MESSAGE_BODY.size : start + length]))
            else:
                flush()
                method, args = pickle.loads(buffer[start : start + length])
                if method == "open":
                    sink = McapSink(out_fd, *args)
                else:
                    assert sink is not None
                    getattr(sink, method)(*args)
                    if method == "finish":
                        return 0
            position = start + length
        del buffer[:position]
        flush()
    if sink is not None:
        sink.finish()
    return 0


def main(argv: list[str]) -> int:
    """Entry point of the writer process: ``sink.py OUT_FD``."""
    # Ctrl-C reaches the whole process group; the recording process decides when the log ends
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        return _serve(int(argv[1]))
    except Exception:
        traceback.print_exc(file=sys.stderr)
        return 1


def call_frame(method: str, *args: Any) -> bytes:
    """A frame asking the writer process to call ``McapSink.<method>(*args)``."""
    body = pickle.dumps((method, args), protocol=pickle.HIGHEST_PROTOCOL)
    return FRAME.pack(KIND_CALL, len(body)) + body


if __name__ == "__main__":
    sys.exit(main(sys.argv))
