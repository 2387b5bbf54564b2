"""The scene channel: messages at a chosen rate of simulated time, registered on an MCAP writer."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
import orjson

from cablesim.recording.foxglove.constants import (
    _DUMPS_OPTIONS,
    _NS_PER_S,
    DEFAULT_RATE_HZ,
    MESSAGE_ENCODING,
    SCENE_SCHEMA_NAME,
    SCENE_TOPIC,
    SCHEMA_ENCODING,
    SLACK_TENSION,
)
from cablesim.recording.foxglove.geometry import SceneGeometry
from cablesim.recording.foxglove.messages import SceneStyle, _nanoseconds, scene_update
from cablesim.recording.foxglove.schema import scene_update_schema
from cablesim.recording.foxglove.template import _cut, _SceneTemplate

if TYPE_CHECKING:
    from mcap.writer import Writer

    from cablesim.state import RobotState

__all__ = [
    "SceneTopic",
]

#: log times [ns] below which :meth:`SceneTopic._due_rows` counts slots for a whole block: the
#: float64 quotient ns / period is then within an ulp of the exact one, too little to cross a
#: slot boundary that round(k·period) puts a whole nanosecond away
_EXACT_NS = 1 << 51


class SceneTopic:
    """Publishes :func:`scene_update` messages at a chosen rate of simulated time.

    Args:
        geometry: the robot's fixed geometry (:func:`scene_geometry_from_robot`).
        tension_range: (low, high) [N] of the colour map, typically the controller's tension
            bounds.
        rate_hz: messages per simulated second; ``None`` publishes at every :meth:`poll`.
            Message k is due at t = k / rate_hz; a poll at or after that time publishes it, so
            over a run the count matches the rate whatever the control period.
        slack_tension: cables at or below this tension [N] are drawn slack.
        style: line widths and colours.
        topic: the channel's topic.
        method: how the payloads' numbers and text are made, one of
            :data:`~cablesim.evaluation.EVALUATION_METHODS`: by the template's compiled kernels
            (``"auto"``: compiled on first use where numba's cache does not hold them), or
            ``"cached"``: by them where they are cached, else uncompiled (the numbers kernel's
            Python function and a ``%`` format: what a run that must not wait for a compile
            takes; the bytes are the same).

    Use :meth:`register` then :meth:`write` with an ``mcap.writer.Writer``, or :meth:`poll` to
    get (log time, payload) pairs for another writer.
    """

    def __init__(
        self,
        geometry: SceneGeometry,
        tension_range: tuple[float, float],
        rate_hz: float | None = DEFAULT_RATE_HZ,
        slack_tension: float = SLACK_TENSION,
        style: SceneStyle | None = None,
        topic: str = SCENE_TOPIC,
        method: str = "auto",
    ) -> None:
        if rate_hz is not None and not (math.isfinite(rate_hz) and rate_hz > 0):
            raise ValueError(f"rate_hz must be positive or None, got {rate_hz}")
        low, high = (float(v) for v in tension_range)
        if not high > low:
            raise ValueError(f"the tension bounds must satisfy low < high, got ({low}, {high})")
        self.geometry = geometry
        self.tension_range = (low, high)
        self.rate_hz = rate_hz
        self.slack_tension = slack_tension
        self.style = style or SceneStyle()
        self.topic = topic
        self.method = method
        self.schema = scene_update_schema()
        self._period_ns = None if rate_hz is None else _NS_PER_S / rate_hz
        self._next_k = 0  # index of the next message due
        self._last_ns = -1
        self._sequence = 0
        self._template: _SceneTemplate | None = None

    @property
    def schema_bytes(self) -> bytes:
        """The schema as written to the MCAP schema record."""
        return orjson.dumps(self.schema, option=orjson.OPT_INDENT_2)

    def due(self, t: float) -> bool:
        """Whether a poll at simulation time ``t`` [s] publishes (does not change the state)."""
        return self._due_ns(_nanoseconds(t))

    def _due_ns(self, ns: int) -> bool:
        if ns <= self._last_ns:
            return False
        if self._period_ns is None:
            return True
        # integer nanoseconds on both sides: k/rate rounded as the poll times are
        return ns >= round(self._next_k * self._period_ns)

    def first_due(self, ns: np.ndarray, start: int = 0) -> int | None:
        """The index of the first log time in ``ns`` (non-decreasing integers [ns]) from
        ``start`` on at which :meth:`poll` would publish, or ``None``; changes nothing. A block
        of records then costs a search per message instead of a check per record."""
        threshold = self._last_ns + 1
        if self._period_ns is not None:
            threshold = max(threshold, round(self._next_k * self._period_ns))
        i = start + int(np.searchsorted(ns[start:], threshold))
        return i if i < len(ns) else None

    def message(
        self,
        t: float,
        position: np.ndarray | Sequence[float],
        orientation: np.ndarray | Sequence[float],
        tensions: np.ndarray | Sequence[float],
    ) -> dict[str, Any]:
        """The scene at time ``t`` (see :func:`scene_update` for the arguments)."""
        return scene_update(
            self.geometry,
            t,
            position,
            orientation,
            tensions,
            self.tension_range,
            self.slack_tension,
            self.style,
        )

    def poll(
        self,
        t: float,
        position: np.ndarray | Sequence[float],
        orientation: np.ndarray | Sequence[float],
        tensions: np.ndarray | Sequence[float],
    ) -> tuple[int, bytes] | None:
        """(log time [ns], JSON payload) when a message is due at ``t``, else ``None``.

        Log time is round(t·1e9), the convention of :class:`cablesim.recording.Recorder`. The
        payload is ``orjson.dumps(self.message(t, ...), option=orjson.OPT_SORT_KEYS)`` byte for
        byte, filled into a template of the scene's fixed parts (~20 µs instead of ~200 µs).
        """
        ns = _nanoseconds(t)
        if not self._due_ns(ns):
            return None
        payload = self._payload(ns, t, position, orientation, tensions)
        self._published(ns)
        return ns, payload

    def _published(self, ns: int) -> None:
        """Note a message published at ``ns`` [ns]."""
        self._last_ns = ns
        if self._period_ns is not None:
            # skip every slot this poll covers: a long control period publishes once, not a burst
            self._next_k = math.floor(ns / self._period_ns) + 1
            while round(self._next_k * self._period_ns) <= ns:
                self._next_k += 1

    def _current_template(self) -> _SceneTemplate:
        """The template of the topic's settings (built again when one of them has changed)."""
        key = (self.geometry, self.style, self.tension_range, self.slack_tension, self.method)
        template = self._template
        if template is None or not template.matches(*key):
            template = self._template = _SceneTemplate(*key)
        return template

    def poll_block(
        self,
        ns: np.ndarray,
        times: np.ndarray,
        positions: np.ndarray,
        orientations: np.ndarray,
        tensions: np.ndarray,
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The messages due when :meth:`poll` is called at each of N times in turn, as flat
        arrays: (rows, log times [ns], data, ends), the payload of the message of row
        ``rows[j]`` (int64) being ``data[ends[j-1]:ends[j]]`` (uint8; ``ends`` int64).

        ``times`` [s], shape (N,), non-decreasing, ``ns`` their log times (int64 [ns]:
        round(t·1e9)); ``positions`` (N, 3), ``orientations`` (N, 4), ``tensions`` (N, m) the
        rows' arguments of :meth:`poll`. The publishing rows are found for the whole block
        (:meth:`_due_rows`) and their payloads built together
        (:meth:`_SceneTemplate.packed`)."""
        rows, stamps = self._due_rows(np.asarray(ns, dtype=np.int64), times)
        found = None
        if rows.shape[0]:
            found = self._current_template().packed(
                stamps, positions[rows], orientations[rows], tensions[rows]
            )
        if found is not None and bool(found[2].all()):
            return rows, stamps, found[0], found[1]
        payloads: list[bytes | None] = [None] * rows.shape[0] if found is None else _cut(*found)
        for j, i in enumerate(rows.tolist()):
            if payloads[j] is None:  # what the template leaves to scene_update (may raise)
                payloads[j] = self._payload(
                    int(stamps[j]), float(times[i]), positions[i], orientations[i], tensions[i]
                )
        done = [b for b in payloads if b is not None]
        ends = np.cumsum([len(b) for b in done], dtype=np.int64)
        return rows, stamps, np.frombuffer(bytearray(b"".join(done)), dtype=np.uint8), ends

    def _due_rows(self, ns: np.ndarray, times: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(rows, log times [ns]) at which :meth:`poll` at each of the times in turn would
        publish; the topic's state then is as after those polls.

        A poll publishes where its slot count (the slots k with round(k·period) ≤ its log
        time, as :meth:`_published` counts them) exceeds those of the polls before and the
        topic's next slot (without a rate: where its log time exceeds theirs and the last
        published one), so for log times in [0, :data:`_EXACT_NS`) one pass over the block
        finds them; elsewhere (and for times that go back) the polls run one at a time,
        :meth:`poll`'s checks and errors with them."""
        n = ns.shape[0]
        if n == 0:
            return np.zeros(0, dtype=np.int64), np.zeros(0, dtype=np.int64)
        if not (0 <= ns[0] and ns[-1] < _EXACT_NS) or bool(np.any(ns[1:] < ns[:-1])):
            return self._due_rows_one_by_one(ns, times)
        if self._period_ns is None:
            before = np.empty_like(ns)  # the last published time when each poll comes
            before[0] = self._last_ns
            before[1:] = ns[:-1]
            rows = np.flatnonzero(ns > np.maximum(before, self._last_ns))
        else:
            period = self._period_ns
            # what _published sets the next slot to after a poll at each time
            slots = np.floor(ns / period) + 1.0
            behind = np.rint(slots * period) <= ns
            while bool(behind.any()):
                slots += behind
                behind = np.rint(slots * period) <= ns
            before = np.empty_like(slots)  # the next slot when each poll comes
            before[0] = self._next_k
            np.maximum(slots[:-1], self._next_k, out=before[1:])
            rows = np.flatnonzero(slots > before)
        stamps = ns[rows]
        if rows.shape[0]:
            self._published(int(stamps[-1]))
        return rows, stamps

    def _due_rows_one_by_one(
        self, ns: np.ndarray, times: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`_due_rows` by one check per due message (:meth:`first_due`)."""
        rows: list[int] = []
        stamps: list[int] = []
        i = self.first_due(ns)
        while i is not None:
            ns_i = _nanoseconds(float(times[i]))
            if self._due_ns(ns_i):
                rows.append(i)
                stamps.append(ns_i)
                self._published(ns_i)
            i = self.first_due(ns, i + 1)
        return np.array(rows, dtype=np.int64), np.array(stamps, dtype=np.int64)

    def _payload(
        self,
        ns: int,
        t: float,
        position: np.ndarray | Sequence[float],
        orientation: np.ndarray | Sequence[float],
        tensions: np.ndarray | Sequence[float],
    ) -> bytes:
        """``orjson.dumps(self.message(t, ...), option=OPT_SORT_KEYS)``, through the template."""
        payload = self._current_template().payload(ns, position, orientation, tensions)
        if payload is None:  # input scene_update rejects: let it raise its error
            payload = orjson.dumps(
                self.message(t, position, orientation, tensions), option=_DUMPS_OPTIONS
            )
        return payload

    def poll_state(self, state: RobotState) -> tuple[int, bytes] | None:
        """:meth:`poll` with the time, pose and tensions of a
        :class:`~cablesim.state.RobotState`."""
        return self.poll(state.t, state.position, state.orientation, state.tension)

    def register(self, writer: Writer) -> int:
        """Register the schema and the channel on a started ``mcap.writer.Writer``.

        Returns:
            the channel id to pass to :meth:`write`.
        """
        schema_id = writer.register_schema(SCENE_SCHEMA_NAME, SCHEMA_ENCODING, self.schema_bytes)
        return writer.register_channel(self.topic, MESSAGE_ENCODING, schema_id)

    def write(
        self,
        writer: Writer,
        channel_id: int,
        t: float,
        position: np.ndarray | Sequence[float],
        orientation: np.ndarray | Sequence[float],
        tensions: np.ndarray | Sequence[float],
    ) -> bool:
        """Write the scene at ``t`` to ``writer`` when due; whether a message was written.

        log_time = publish_time = round(t·1e9) [ns]; ``sequence`` counts this topic's messages.
        """
        out = self.poll(t, position, orientation, tensions)
        if out is None:
            return False
        ns, payload = out
        writer.add_message(
            channel_id=channel_id,
            log_time=ns,
            data=payload,
            publish_time=ns,
            sequence=self._sequence,
        )
        self._sequence += 1
        return True
