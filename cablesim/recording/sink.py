"""The MCAP writing end of a recorder, in-process or as a separate writer process.

:class:`McapSink` makes every call into ``mcap.Writer`` that a log needs, in one fixed order, so a
recorder writing in the calling thread and one feeding a writer process through a pipe produce
byte-identical files. The file descriptor is written without a user-space buffer: each chunk
reaches the operating system as soon as it is complete, so a killed process leaves every finished
chunk on disk for :func:`cablesim.recording.recover`.

Run as a script (``python sink.py FD``), this module is the writer process: it reads frames from
standard input and writes the log to the inherited descriptor ``FD``. It imports only the standard
library and ``mcap`` so that it starts quickly and does not load the simulator.
"""

from __future__ import annotations

import os
import pickle
import signal
import struct
import sys
import traceback
from typing import Any

from mcap.well_known import MessageEncoding, SchemaEncoding
from mcap.writer import LIBRARY_IDENTIFIER, CompressionType, IndexType, Writer

__all__ = ["FRAME", "KIND_CALL", "KIND_MESSAGE", "MESSAGE_FRAME", "FdStream", "McapSink"]

#: frame header in the pipe: kind, body length [bytes]
FRAME = struct.Struct("<BI")
#: message frame header: kind, body length, channel id, log time [ns]; the payload follows
MESSAGE_FRAME = struct.Struct("<BIHQ")
_MESSAGE_BODY = struct.Struct("<HQ")
KIND_CALL = 0  # body: pickled (method name, args) of McapSink
KIND_MESSAGE = 1

_SEQUENCE_MODULUS = 2**32  # MCAP's sequence field is uint32


class FdStream:
    """A write-only stream over an OS file descriptor, without user-space buffering.

    ``mcap.Writer`` only needs ``write`` and ``tell``; it writes whole records (a chunk with its
    message indexes at a time), so skipping the buffer costs a few system calls per chunk.
    """

    def __init__(self, fd: int) -> None:
        self._fd = fd
        self._position = 0

    def write(self, data: bytes | bytearray | memoryview) -> int:
        view = memoryview(data)
        while view:
            written = os.write(self._fd, view)
            view = view[written:]
            self._position += written
        return len(data)

    def tell(self) -> int:
        return self._position

    def flush(self) -> None:
        """Nothing is buffered here."""

    def close(self) -> None:
        os.close(self._fd)


class McapSink:
    """Writes one log: header, attachments, metadata, schema, channels, messages, summary.

    Args:
        fd: an open, writable, empty file; the sink owns and closes it.
        chunk_size: uncompressed bytes after which a chunk is compressed (zstd) and written.
        library: the header's library string.
    """

    def __init__(self, fd: int, chunk_size: int, library: str) -> None:
        self._stream = FdStream(fd)
        self._writer = Writer(
            self._stream,  # type: ignore[arg-type]  # duck-typed stream
            chunk_size=chunk_size,
            compression=CompressionType.ZSTD,
            index_types=IndexType.ALL,
        )
        self._writer.start(profile="", library=f"{library} {LIBRARY_IDENTIFIER}")
        self._sequence: dict[int, int] = {}
        self._finished = False

    def add_attachment(self, name: str, media_type: str, data: bytes) -> None:
        # times are 0 (the start of simulation) so that a log depends on its inputs only
        self._writer.add_attachment(
            create_time=0, log_time=0, name=name, media_type=media_type, data=data
        )

    def add_metadata(self, name: str, data: dict[str, str]) -> None:
        self._writer.add_metadata(name, data)

    def add_schema(self, name: str, data: bytes) -> int:
        return self._writer.register_schema(name, SchemaEncoding.JSONSchema, data)

    def add_channel(self, topic: str, schema_id: int) -> int:
        channel_id = self._writer.register_channel(topic, MessageEncoding.JSON, schema_id)
        self._sequence[channel_id] = 0
        return channel_id

    def add_message(self, channel_id: int, log_time: int, data: bytes) -> None:
        """One message; log time = publish time [ns]; sequence = its index on the channel."""
        sequence = self._sequence[channel_id]
        self._sequence[channel_id] = (sequence + 1) % _SEQUENCE_MODULUS
        self._writer.add_message(
            channel_id=channel_id,
            log_time=log_time,
            data=data,
            publish_time=log_time,
            sequence=sequence,
        )

    def finish(self) -> None:
        """Write the last chunk and the summary (indexes, statistics), then close the file."""
        if self._finished:
            return
        self._finished = True
        try:
            self._writer.finish()
        finally:
            self._stream.close()


def _serve(out_fd: int) -> int:
    """Writer-process loop: apply frames from stdin to a sink until a ``finish`` call or EOF."""
    sink: McapSink | None = None
    buffer = bytearray()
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
                assert sink is not None
                sink.add_message(
                    channel_id, log_time, bytes(buffer[start + _MESSAGE_BODY.size : start + length])
                )
            else:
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
