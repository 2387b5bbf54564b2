"""The Foxglove WebSocket server a live run or a replay publishes on.

:class:`LiveServer` wraps ``foxglove.start_server`` (the ``foxglove-sdk`` package) with a context
of its own, so that its channels reach this server only, and turns a port that cannot be bound
into :class:`LiveServerError` naming the port, raised before anything runs.

Clients connect with the WebSocket subprotocol :data:`SUBPROTOCOL` (the Foxglove app does this by
itself: *Open connection → Foxglove WebSocket*, URL :attr:`LiveServer.address`).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from cablesim.exceptions import CablesimError

__all__ = [
    "DEFAULT_HOST",
    "DEFAULT_PORT",
    "SCHEMA_ENCODING",
    "SUBPROTOCOL",
    "LiveServer",
    "LiveServerError",
]

#: bound to the loopback interface unless asked otherwise: the data of a run stays on the machine
DEFAULT_HOST = "127.0.0.1"
#: the Foxglove app's default WebSocket port
DEFAULT_PORT = 8765
#: the WebSocket subprotocol the SDK's server accepts (``foxglove.sdk.v1``; the older
#: ``foxglove.websocket.v1`` is refused with HTTP 400 by foxglove-sdk 0.30)
SUBPROTOCOL = "foxglove.sdk.v1"
#: every cablesim channel carries JSON described by a JSON Schema, as in the MCAP log
SCHEMA_ENCODING = "jsonschema"
MESSAGE_ENCODING = "json"


class LiveServerError(CablesimError):
    """The server cannot start (port in use, bad host) or the SDK is missing."""


class LiveServer:
    """A running Foxglove WebSocket server.

    Args:
        host: interface to bind (``"127.0.0.1"``; ``"0.0.0.0"`` for every interface).
        port: TCP port; 0 picks a free one (see :attr:`port`).
        name: the server name clients show.
        playback_time_range: (start, end) [ns] of a recorded log: clients then show a timeline
            and send play/pause/seek requests to ``listener``.
        listener: a ``foxglove.websocket.ServerListener`` (playback control requests).

    Raises:
        LiveServerError: the port is in use or the host cannot be bound; the message names both.

    Use as a context manager or call :meth:`stop` (idempotent).
    """

    def __init__(
        self,
        host: str = DEFAULT_HOST,
        port: int = DEFAULT_PORT,
        *,
        name: str = "cablesim",
        playback_time_range: tuple[int, int] | None = None,
        listener: Any = None,
    ) -> None:
        try:
            import foxglove
            from foxglove.websocket import Capability
        except ImportError as err:  # pragma: no cover - a dependency of the package
            raise LiveServerError(
                f"live viewing needs the foxglove-sdk package ({err}): pip install foxglove-sdk"
            ) from None
        self._foxglove = foxglove
        self.host = host
        self.context = foxglove.Context()
        self._channels: dict[str, Any] = {}
        capabilities = [Capability.Time]
        try:
            self._server = foxglove.start_server(
                name=name,
                host=host,
                port=port,
                capabilities=capabilities,
                context=self.context,
                playback_time_range=playback_time_range,
                server_listener=listener,
            )
        except (RuntimeError, OSError, ValueError, TypeError) as err:
            text = str(err)
            if "in use" in text.lower():
                raise LiveServerError(
                    f"port {port} is already in use on {host}: stop the program that holds it "
                    f"or choose another port with --port"
                ) from None
            raise LiveServerError(f"cannot serve on {host}:{port}: {text}") from None
        self.port: int = self._server.port
        self._stopped = False

    @property
    def address(self) -> str:
        """The URL to open in Foxglove (``ws://HOST:PORT``)."""
        host = self.host if ":" not in self.host else f"[{self.host}]"
        return f"ws://{host}:{self.port}"

    def channel(
        self,
        topic: str,
        schema_name: str,
        schema: bytes,
        encoding: str = MESSAGE_ENCODING,
        schema_encoding: str = SCHEMA_ENCODING,
    ) -> Any:
        """The channel ``topic`` (created and advertised on first use) with the schema
        ``schema`` (the bytes of the log's schema record: a JSON Schema, or a protobuf
        ``FileDescriptorSet`` with ``schema_encoding="protobuf"``) named ``schema_name``."""
        channel = self._channels.get(topic)
        if channel is None:
            fx = self._foxglove
            channel = fx.Channel(
                topic,
                schema=fx.Schema(name=schema_name, encoding=schema_encoding, data=bytes(schema)),
                message_encoding=encoding,
                context=self.context,
            )
            self._channels[topic] = channel
        return channel

    @property
    def channels(self) -> Mapping[str, Any]:
        return dict(self._channels)

    def broadcast_time(self, ns: int) -> None:
        """Tell clients the current (simulated) time [ns]."""
        self._server.broadcast_time(int(ns))

    def broadcast_playback_state(self, state: Any) -> None:
        self._server.broadcast_playback_state(state)

    def stop(self) -> None:
        """Close the channels and stop the server; idempotent."""
        if self._stopped:
            return
        self._stopped = True
        try:
            for channel in self._channels.values():
                channel.close()
        finally:
            self._server.stop()

    def __enter__(self) -> LiveServer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.stop()
