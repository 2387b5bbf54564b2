"""Replaying a recorded MCAP log to a Foxglove WebSocket server (``cablesim serve``).

Every channel of the log is advertised with its own schema and message encoding, and its
messages go out at their log times, paced to the wall clock × rate, with the state channels
thinned as a live run thins them (:data:`cablesim.live.publisher.STATE_RATE_HZ`). The server
advertises the log's time range, so the Foxglove app shows a timeline: its play, pause, speed and
seek controls reach :meth:`Replay.control` (the SDK's playback-control capability).
"""

from __future__ import annotations

import bisect
import os
import threading
import time
from pathlib import Path
from typing import Any

from cablesim.live.pacing import MAX_SLEEP, Decimator, Pacer, check_rate
from cablesim.live.publisher import STATE_RATE_HZ, state_interval
from cablesim.live.server import DEFAULT_HOST, DEFAULT_PORT, LiveServer
from cablesim.signals import StopFlag, catch_signals

__all__ = ["Replay", "ReplayStop", "serve_log"]


#: the replay's signal flag (:class:`cablesim.signals.StopFlag`)
ReplayStop = StopFlag
_signals = catch_signals


class Replay:
    """The messages of one log, published on ``server`` in log-time order.

    Args:
        path: the MCAP log.
        rate: simulated seconds per wall second (0: as fast as it goes).
        loop: start again from the first message after the last.
        state_rate_hz: state messages per wall second (0: every record).

    Raises:
        RecordingError: the log cannot be read or holds no messages.

    :meth:`attach` advertises the channels on a server; :meth:`run` plays.
    """

    def __init__(
        self,
        path: str | os.PathLike[str],
        rate: float = 1.0,
        loop: bool = False,
        state_rate_hz: float = STATE_RATE_HZ,
    ) -> None:
        from cablesim.recording.errors import RecordingError
        from cablesim.recording.reader import read_contents
        from cablesim.recording.schema import SCHEMA_NAME

        self.path = Path(path)
        self.rate = check_rate(rate)
        self.loop = loop
        self.state_rate_hz = float(state_rate_hz)
        contents = read_contents(self.path)
        if not contents.messages:
            raise RecordingError(f"{self.path}: the log holds no messages to serve")
        messages = sorted(contents.messages, key=lambda m: m.log_time)  # stable: ties keep order
        self.times = [m.log_time for m in messages]
        self._payloads = [bytes(m.data) for m in messages]
        self._channel_ids = [m.channel_id for m in messages]
        #: channel id → (topic, schema name, schema bytes, message encoding, schema encoding)
        self.channels: dict[int, tuple[str, str, bytes, str, str]] = {}
        self._state_ids: set[int] = set()
        for cid, channel in contents.channels.items():
            schema = contents.schemas.get(channel.schema_id)
            name = schema.name if schema is not None else ""
            data = bytes(schema.data) if schema is not None else b""
            kind = schema.encoding if schema is not None else ""
            self.channels[cid] = (channel.topic, name, data, channel.message_encoding, kind)
            if name == SCHEMA_NAME:
                self._state_ids.add(cid)
        self._server: LiveServer | None = None
        self._live: dict[int, Any] = {}
        self._decimators: dict[int, Decimator] = {}
        self._lock = threading.Lock()
        self._index = 0
        self._playing = True
        self._speed = self.rate
        self._pending_seek: int | None = None
        self._pending_speed: float | None = None
        self._pacer = Pacer(self.rate)
        self.published = 0
        self.loops = 0

    @property
    def time_range(self) -> tuple[int, int]:
        """(first, last) log time [ns]."""
        return self.times[0], self.times[-1]

    @property
    def current_time(self) -> int:
        """Log time [ns] of the next message (the last one once played out)."""
        return self.times[min(self._index, len(self.times) - 1)]

    def attach(self, server: LiveServer) -> None:
        """Advertise the log's channels on ``server``."""
        self._server = server
        interval = state_interval(self.rate, self.state_rate_hz)
        for cid, (topic, name, data, encoding, kind) in self.channels.items():
            self._live[cid] = server.channel(topic, name, data, encoding, kind)
            if cid in self._state_ids:
                self._decimators[cid] = Decimator(interval)

    # -- playback control ----------------------------------------------------------------------

    def control(
        self, play: bool | None = None, speed: float | None = None, seek_ns: int | None = None
    ) -> tuple[bool, int, float]:
        """Play or pause, change the speed (> 0), seek to ``seek_ns`` [ns]; thread-safe, applied
        by the playing loop before its next message. Returns (playing, current time [ns],
        speed) as they will be."""
        with self._lock:
            if play is not None:
                self._playing = bool(play)
            if speed is not None and speed > 0.0 and speed != self._speed:
                self._pending_speed = self._speed = float(speed)
            if seek_ns is not None:
                self._pending_seek = int(seek_ns)
            now = self._pending_seek if self._pending_seek is not None else self.current_time
            return self._playing, now, self._speed

    def on_playback_control_request(self, request: Any) -> Any:
        """The SDK's playback-control callback (``foxglove.websocket.ServerListener``)."""
        from foxglove.websocket import PlaybackCommand, PlaybackState, PlaybackStatus

        playing, now, speed = self.control(
            play=request.playback_command == PlaybackCommand.Play,
            speed=request.playback_speed,
            seek_ns=request.seek_time,
        )
        return PlaybackState(
            status=PlaybackStatus.Playing if playing else PlaybackStatus.Paused,
            current_time=now,
            playback_speed=speed,
            did_seek=request.seek_time is not None,
            request_id=request.request_id,
        )

    def _broadcast_state(self, status: str, did_seek: bool = False) -> None:
        if self._server is None:
            return
        from foxglove.websocket import PlaybackState, PlaybackStatus

        self._server.broadcast_playback_state(
            PlaybackState(
                status=getattr(PlaybackStatus, status),
                current_time=self.current_time,
                playback_speed=self._speed,
                did_seek=did_seek,
                request_id=None,
            )
        )

    def _restart(self, index: int) -> None:
        """Go on from message ``index``: the clock and the state rate start again there."""
        self._index = index
        ns = self.times[min(index, len(self.times) - 1)]
        for decimator in self._decimators.values():
            decimator.reset(ns)
        self._pacer.start(ns * 1e-9)

    def _apply_pending(self) -> bool:
        """Apply a pending speed change or seek; whether playback is on."""
        with self._lock:
            seek, self._pending_seek = self._pending_seek, None
            speed, self._pending_speed = self._pending_speed, None
            playing = self._playing
        if speed is not None:
            self._pacer = Pacer(speed)
            self._restart(self._index)
        if seek is not None:
            self._restart(bisect.bisect_left(self.times, seek))
            self._broadcast_state("Playing" if playing else "Paused", did_seek=True)
        return playing

    # -- playing -------------------------------------------------------------------------------

    def run(self, stop: Any = None) -> None:
        """Publish until the end (or, with ``loop``, until ``stop.signum`` is set)."""
        if self._server is None:
            raise RuntimeError("attach the replay to a server first")
        server = self._server
        times, payloads, ids = self.times, self._payloads, self._channel_ids
        n = len(times)
        self._restart(0)
        paused = False
        while stop is None or stop.signum is None:
            if not self._apply_pending():
                if not paused:
                    paused = True
                time.sleep(MAX_SLEEP)
                continue
            if paused:  # resume where it stopped, on the wall clock of now
                paused = False
                self._restart(self._index)
            i = self._index
            if i >= n:
                if not self.loop:
                    self._broadcast_state("Ended")
                    return
                self.loops += 1
                self._restart(0)
                self._broadcast_state("Playing", did_seek=True)
                continue
            ns = times[i]
            left = self._pacer.delay(ns * 1e-9)
            if left > 0.0:
                time.sleep(min(left, MAX_SLEEP))
                continue
            self._index = i + 1
            cid = ids[i]
            decimator = self._decimators.get(cid)
            if decimator is not None and not decimator.due(ns):
                continue
            self._live[cid].log(payloads[i], log_time=ns)
            server.broadcast_time(ns)
            self.published += 1


def serve_log(
    path: str | os.PathLike[str],
    *,
    host: str = DEFAULT_HOST,
    port: int = DEFAULT_PORT,
    rate: float = 1.0,
    loop: bool = False,
    state_rate_hz: float = STATE_RATE_HZ,
    announce: Any = None,
) -> int:
    """Serve ``path`` until it has played out (or forever with ``loop``) or a signal comes.

    ``announce(replay, server)`` is called once the server is up. Returns the exit code: 0 played
    out, 128 + the signal number when interrupted (130 for Ctrl-C).

    Raises:
        RecordingError: the log cannot be read; LiveServerError: the server cannot start.
    """
    replay = Replay(path, rate=rate, loop=loop, state_rate_hz=state_rate_hz)
    stop = ReplayStop()
    server = LiveServer(
        host, port, playback_time_range=replay.time_range, listener=_listener_for(replay)
    )
    try:
        replay.attach(server)
        if announce is not None:
            announce(replay, server)
        with _signals(stop):
            replay.run(stop)
    finally:
        server.stop()
    return 128 + stop.signum if stop.signum is not None else 0


def _listener_for(replay: Replay) -> Any:
    """A ``foxglove.websocket.ServerListener`` that hands playback control to ``replay``."""
    from foxglove.websocket import ServerListener

    class Listener(ServerListener):
        def on_playback_control_request(self, playback_control_request: Any) -> Any:
            return replay.on_playback_control_request(playback_control_request)

    return Listener()
