"""A block of log messages as flat arrays: what the compiled loop's writer thread hands the
recorder per block of control periods (:meth:`Recorder.record_packed`), and the MCAP writer packs
into chunk records in one compiled call (:meth:`McapWriter.add_packed`), with no Python object
per message on the way."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

__all__ = ["MessageBlock", "payload_starts", "split_payloads"]


def payload_starts(ends: np.ndarray | Sequence[int]) -> np.ndarray:
    """Where each of the payloads lying back to back in one buffer starts, from where each
    ends (``ends[i]``: one past payload ``i``'s last byte; the first starts at 0): int64, the
    shape of ``ends`` (1-D)."""
    ends = np.asarray(ends, dtype=np.int64)
    starts = np.empty_like(ends)
    starts[:1] = 0
    starts[1:] = ends[:-1]
    return starts


def split_payloads(data: np.ndarray, ends: np.ndarray | Sequence[int]) -> list[bytes]:
    """The payloads lying back to back in ``data`` (uint8, 1-D), payload ``i`` ending at
    ``ends[i]`` (what the row encoders give), one ``bytes`` each (an empty payload: ``b""``;
    no ends: ``[]``)."""
    text = data.tobytes()
    return [
        text[a:b]
        for a, b in zip(payload_starts(ends).tolist(), np.asarray(ends).tolist(), strict=True)
    ]


@dataclass(frozen=True)
class MessageBlock:
    """Messages in file order: message ``i`` is on channel ``channel_ids[i]`` at
    ``log_times[i]`` [ns] (= its publish time), its payload ``data[starts[i]:starts[i] +
    sizes[i]]``. All arrays are 1-D: ``data`` uint8, the others int64 of one length."""

    channel_ids: np.ndarray
    log_times: np.ndarray
    data: np.ndarray
    starts: np.ndarray
    sizes: np.ndarray

    def __len__(self) -> int:
        return int(self.sizes.shape[0])

    @classmethod
    def of_channel(
        cls, channel_id: int, log_times: np.ndarray, data: np.ndarray, ends: np.ndarray
    ) -> MessageBlock:
        """Messages on one channel whose payloads lie back to back in ``data``, message ``i``
        ending at ``ends[i]`` (what the row encoders give)."""
        ends = np.asarray(ends, dtype=np.int64)
        starts = payload_starts(ends)
        ids = np.full(ends.shape[0], channel_id, dtype=np.int64)
        return cls(ids, np.asarray(log_times, dtype=np.int64), data, starts, ends - starts)

    @classmethod
    def from_payloads(
        cls, channel_ids: Sequence[int], log_times: Sequence[int], payloads: Sequence[bytes]
    ) -> MessageBlock:
        """Messages given one by one (channel ids, log times [ns], payloads)."""
        sizes = np.fromiter(map(len, payloads), dtype=np.int64, count=len(payloads))
        starts = np.zeros_like(sizes)
        np.cumsum(sizes[:-1], out=starts[1:])
        # writable, as the row encoders' buffers are: one signature of the compiled packer
        data = np.frombuffer(bytearray(b"".join(payloads)), dtype=np.uint8)
        return cls(
            np.asarray(channel_ids, dtype=np.int64).reshape(-1),
            np.asarray(log_times, dtype=np.int64).reshape(-1),
            data,
            starts,
            sizes,
        )

    @classmethod
    def merge(cls, parts: Sequence[MessageBlock], order: np.ndarray) -> MessageBlock:
        """The messages of ``parts`` in the order ``order`` (indices into the parts' messages
        one part after the other)."""
        shifts = np.cumsum([0, *(p.data.shape[0] for p in parts[:-1])])
        starts = np.concatenate([p.starts + s for p, s in zip(parts, shifts, strict=True)])
        return cls(
            np.concatenate([p.channel_ids for p in parts])[order],
            np.concatenate([p.log_times for p in parts])[order],
            np.concatenate([p.data for p in parts]),
            starts[order],
            np.concatenate([p.sizes for p in parts])[order],
        )

    @classmethod
    def interleaved(
        cls,
        channel_id: int,
        log_times: np.ndarray,
        data: np.ndarray,
        ends: np.ndarray,
        other_id: int,
        rows: np.ndarray,
        other_times: np.ndarray,
        other_data: np.ndarray,
        other_ends: np.ndarray,
    ) -> MessageBlock:
        """:meth:`merge` of two channels' blocks (:meth:`of_channel`'s arguments each) where
        the second's message ``j`` follows the first's message ``rows[j]`` (non-decreasing):
        the same messages in the same order, in one compiled pass
        (:func:`cablesim.recording._kernels.interleave_messages`)."""
        from cablesim.recording._kernels import interleave_messages

        n, k = int(np.shape(log_times)[0]), int(np.shape(rows)[0])
        if not (np.shape(ends) == (n,) and np.shape(other_times) == np.shape(other_ends) == (k,)):
            raise ValueError("a channel's log times and payload ends differ in length")
        out = np.empty((4, n + k), dtype=np.int64)
        joined = np.empty(data.shape[0] + other_data.shape[0], dtype=np.uint8)
        ok = interleave_messages(
            channel_id,
            np.asarray(log_times, dtype=np.int64),
            data,
            np.asarray(ends, dtype=np.int64),
            other_id,
            np.asarray(rows, dtype=np.int64),
            np.asarray(other_times, dtype=np.int64),
            other_data,
            np.asarray(other_ends, dtype=np.int64),
            out[0],
            out[1],
            joined,
            out[2],
            out[3],
        )
        if not ok:
            raise ValueError("the second channel's rows are not rows of the first, in order")
        return cls(out[0], out[1], joined, out[2], out[3])

    def channels(self, last: np.ndarray) -> np.ndarray | None:
        """Per channel ``c`` (1 … ``last.shape[0]`` − 1; rows of the (3, channels) result) the
        index of its first message, its message count and its last log time [ns], in one
        compiled pass (:func:`cablesim.recording._kernels.block_channels`) — or ``None`` where a
        message is on no such channel or a channel's times go back, from ``last[c]`` (its last
        log time before the block [ns], −1 for none, int64) on."""
        from cablesim.recording._kernels import block_channels

        found = np.zeros((3, last.shape[0]), dtype=np.int64)
        ok = block_channels(
            np.ascontiguousarray(self.channel_ids, dtype=np.int64),
            np.ascontiguousarray(self.log_times, dtype=np.int64),
            last,
            found[0],
            found[1],
            found[2],
        )
        return found if ok else None

    def payload(self, i: int) -> bytes:
        """The payload of message ``i``."""
        start = int(self.starts[i])
        return self.data[start : start + int(self.sizes[i])].tobytes()

    def lists(self) -> tuple[list[int], list[int], list[bytes]]:
        """(channel ids, log times [ns], payloads) one by one."""
        data = self.data.tobytes()
        payloads = [
            data[a : a + s] for a, s in zip(self.starts.tolist(), self.sizes.tolist(), strict=True)
        ]
        return self.channel_ids.tolist(), self.log_times.tolist(), payloads
