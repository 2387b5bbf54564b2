"""Publishing a run's records to a Foxglove WebSocket server while it is logged.

:class:`LivePublisher` is the runner's ``live`` hook (:func:`cablesim.runner.run_scenario`):

* :meth:`LivePublisher.attach` wraps the run's :class:`~cablesim.recording.Recorder` in a
  :class:`Tee` that writes every record to the MCAP log exactly as before and offers the same
  payload bytes to the live channel of the same topic (same schema name, schema bytes and
  encoding: ``json``, or ``protobuf`` for the record channels of a protobuf log):
  ``/cablesim/state``, ``/cablesim/scene`` and, with the comparison, ``/cablesim/analytic/state``.
* :meth:`LivePublisher.paced` wraps the run's progress callback so that the loop — between
  records in the Python loop, between blocks of 256 periods in the compiled one — keeps simulated
  time ≤ wall time × rate.

Rates on the wire. The scene goes out as logged (30 frames per simulated second, the video frame
rate). The state channels are thinned to :data:`STATE_RATE_HZ` messages per wall second at
``rate`` > 0 (one record per rate / STATE_RATE_HZ simulated seconds; at rate 0 one per
1 / STATE_RATE_HZ simulated seconds): a browser plots that smoothly, while a 1 kHz control loop
would flood it. The log keeps every record.

At rate > 0 a sender thread hands each message to the server when its simulated time is due on
the wall clock, so the 256 records a compiled block produces at once reach the viewer spread over
the block's duration. At rate 0 messages go out at once. Nothing here waits for a viewer: the
SDK's server drops what no client subscribed to, and a slow client loses its oldest messages.
"""

from __future__ import annotations

import threading
from collections import deque
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import orjson

from cablesim.live.pacing import MAX_SLEEP, Decimator, Pacer, check_rate
from cablesim.live.server import LiveServer

__all__ = ["STATE_RATE_HZ", "LivePublisher", "Tee", "state_interval"]

#: state messages per wall second on the live channels (a browser's plots keep up with this;
#: the full rate stays in the log)
STATE_RATE_HZ = 60.0
_CLOSE_TIMEOUT = 5.0  # [s] to hand the last queued messages to the server


def state_interval(rate: float, state_rate_hz: float = STATE_RATE_HZ) -> float:
    """Simulated seconds between published state records: rate / state_rate_hz (1 /
    state_rate_hz at rate 0); 0 (every record) when ``state_rate_hz`` is 0."""
    if state_rate_hz <= 0.0:
        return 0.0
    return (rate if rate > 0.0 else 1.0) / state_rate_hz


class Tee:
    """A :class:`~cablesim.recording.Recorder` that also offers each record to a publisher.

    ``record``, ``record_json``, ``record_raw`` and ``record_batch`` log exactly what the recorder
    would (``record`` serialises once, in the recorder's encoding (:meth:`Recorder.encode`), and
    logs the bytes with ``record_json``); the same bytes go to
    ``publish(topic, log_time_ns, payload)``. Everything else is the recorder's.
    """

    def __init__(self, recorder: Any, publish: Callable[[str, int, bytes], None]) -> None:
        self._recorder = recorder
        self._publish = publish
        # bound once: the Python loop calls these once per record
        self._record_json = recorder.record_json
        self._record_raw = recorder.record_raw

    def record(self, topic: str, t: float, fields: Mapping[str, Any]) -> None:
        if "t" in fields:
            self._recorder.record(topic, t, fields)  # the recorder's own error
        payload = self._recorder.encode(t, fields)
        self._record_json(topic, t, payload)
        self._publish(topic, round(t * 1e9), payload)

    def record_json(self, topic: str, t: float, payload: bytes) -> None:
        self._record_json(topic, t, payload)
        self._publish(topic, round(t * 1e9), payload)

    def record_raw(self, topic: str, log_time_ns: int, payload: bytes) -> None:
        self._record_raw(topic, log_time_ns, payload)
        self._publish(topic, int(log_time_ns), payload)

    def record_batch(
        self, channel_ids: Sequence[int], log_times: Sequence[int], payloads: Sequence[bytes]
    ) -> None:
        """A block of records (the compiled loop's): logged as one batch, published one by
        one in the log's order."""
        self._recorder.record_batch(channel_ids, log_times, payloads)
        topics = {c: self._recorder.topic(c) for c in set(channel_ids)}
        for channel_id, log_time, payload in zip(channel_ids, log_times, payloads, strict=True):
            self._publish(topics[channel_id], int(log_time), payload)

    def close(self) -> None:
        self._recorder.close()

    def __getattr__(self, name: str) -> Any:
        return getattr(self._recorder, name)


class LivePublisher:
    """Publishes a run on ``server`` as it is logged, paced to ``rate``.

    Args:
        server: the started server.
        rate: simulated seconds per wall second (1: real time; 0: as fast as it goes).
        state_rate_hz: state messages per wall second (:data:`STATE_RATE_HZ`; 0: every record).

    Call :meth:`close` after the run (it hands the messages still queued to the server).
    """

    def __init__(
        self, server: LiveServer, rate: float = 1.0, state_rate_hz: float = STATE_RATE_HZ
    ) -> None:
        self.server = server
        self.rate = check_rate(rate)
        self.state_rate_hz = float(state_rate_hz)
        self.pacer = Pacer(self.rate)
        self._channels: dict[str, Any] = {}
        self._decimators: dict[str, Decimator] = {}
        self._time_topic: str | None = None
        self._queue: deque[tuple[int, Any, bytes, bool]] = deque()
        self._wake = threading.Event()
        self._closing = False
        self._drop = False
        self._thread: threading.Thread | None = None
        self.published = 0

    @property
    def address(self) -> str:
        return self.server.address

    # -- the runner's hook ---------------------------------------------------------------------

    def attach(
        self,
        recorder: Any,
        *,
        channels: Sequence[str],
        extra_channels: Mapping[str, tuple[str, bytes]],
        n_cables: int | None,
    ) -> Tee:
        """Advertise the log's channels and return the recorder to log through.

        Args:
            recorder: the run's recorder.
            channels: its record channels (``/cablesim/state``, ...): schema
                ``cablesim.RobotRecord``, thinned to the state rate.
            extra_channels: topic → (schema name, schema bytes) of its extra channels (the
                scene), published as logged.
            n_cables: the number of cables the record schema fixes.
        """
        from cablesim.recording.schema import SCHEMA_NAME, record_schema

        encoding = getattr(recorder, "encoding", "json")
        if encoding == "protobuf":
            from cablesim.recording import protobuf

            schema, kind = protobuf.file_descriptor_set(), protobuf.ENCODING
        else:
            schema = orjson.dumps(record_schema(n_cables), option=orjson.OPT_INDENT_2)
            kind = "jsonschema"
        interval = state_interval(self.rate, self.state_rate_hz)
        for topic in channels:
            self._channels[topic] = self.server.channel(topic, SCHEMA_NAME, schema, encoding, kind)
            self._decimators[topic] = Decimator(interval)
        for topic, (name, data) in extra_channels.items():
            self._channels[topic] = self.server.channel(topic, name, data)
        self._time_topic = next(iter(channels), None)
        if self.rate > 0.0 and self._thread is None:
            self._thread = threading.Thread(target=self._send, name="cablesim-live", daemon=True)
            self._thread.start()
        # the clock starts with the first record offered or the first pace, whichever comes
        # first: the compiled loop's first block (and its warm-up) is not behind the clock
        return Tee(recorder, self.offer)

    def paced(
        self, progress: Callable[[int, int], None] | None, period: float, stop: Any = None
    ) -> Callable[[int, int], None]:
        """A progress callback that first waits until ``done`` periods are due on the wall clock,
        then calls ``progress``; ``stop`` as in :meth:`Pacer.pace`."""
        pace = self.pacer.pace

        def paced_progress(done: int, total: int) -> None:
            pace(done * period, stop)
            if progress is not None:
                progress(done, total)

        return paced_progress

    # -- publishing ----------------------------------------------------------------------------

    def offer(self, topic: str, ns: int, payload: bytes) -> None:
        """A record logged on ``topic`` at ``ns`` [ns]: published if its channel is live and
        the state rate lets it through."""
        channel = self._channels.get(topic)
        if channel is None:
            return
        decimator = self._decimators.get(topic)
        if decimator is not None and not decimator.due(ns):
            return
        tick = topic == self._time_topic
        if self._thread is None:
            try:
                self._log(ns, channel, payload, tick)
            except Exception:  # a viewer must never stop the run (see _send)
                pass
        else:
            self._queue.append((ns, channel, payload, tick))
            self._wake.set()

    def _log(self, ns: int, channel: Any, payload: bytes, tick: bool) -> None:
        channel.log(payload, log_time=ns)
        self.published += 1
        if tick:
            self.server.broadcast_time(ns)

    def _send(self) -> None:
        """The sender thread: each queued message when its simulated time is due."""
        queue, wake, delay = self._queue, self._wake, self.pacer.delay
        while True:
            if not queue:
                if self._closing:
                    return
                wake.wait(MAX_SLEEP)
                wake.clear()
                continue
            if self._drop:
                queue.clear()
                continue
            ns, channel, payload, tick = queue[0]
            left = 0.0 if self._closing else delay(ns * 1e-9)
            if left > 0.0:
                wake.wait(min(left, MAX_SLEEP))
                wake.clear()
                continue
            queue.popleft()
            try:
                self._log(ns, channel, payload, tick)
            except Exception:  # a viewer must never stop the run: drop what cannot be sent
                pass

    def close(self, drop: bool = False) -> None:
        """Hand the messages still queued to the server (``drop``: forget them), stop the
        sender thread; idempotent."""
        self._drop = self._drop or drop
        self._closing = True
        self._wake.set()
        if self._thread is not None:
            self._thread.join(_CLOSE_TIMEOUT)
