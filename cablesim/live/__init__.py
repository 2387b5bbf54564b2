"""Watching a run live in Foxglove: a WebSocket server, the publisher a run logs through, pacing
to the wall clock, and the replay of a recorded log.

``cablesim run FILE.toml --live`` publishes ``/cablesim/state``, ``/cablesim/scene`` and (with
``--compare``) ``/cablesim/analytic/state`` while the run goes on, with the log's schemas and the
log's payload bytes; ``cablesim serve LOG.mcap`` replays a log to the same server. Open
``ws://127.0.0.1:8765`` in Foxglove (*Open connection → Foxglove WebSocket*) and import the
layout ``docs/foxglove/cablesim.json``. See ``docs/live.md``.
"""

from cablesim.live.pacing import Decimator, Pacer
from cablesim.live.publisher import STATE_RATE_HZ, LivePublisher, Tee, state_interval
from cablesim.live.replay import Replay, serve_log
from cablesim.live.server import (
    DEFAULT_HOST,
    DEFAULT_PORT,
    SUBPROTOCOL,
    LiveServer,
    LiveServerError,
)

__all__ = [
    "DEFAULT_HOST",
    "DEFAULT_PORT",
    "STATE_RATE_HZ",
    "SUBPROTOCOL",
    "Decimator",
    "LivePublisher",
    "LiveServer",
    "LiveServerError",
    "Pacer",
    "Replay",
    "Tee",
    "serve_log",
    "state_interval",
]
