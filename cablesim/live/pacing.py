"""Pacing simulated time to the wall clock, and thinning a channel to a rate a viewer can take.

A :class:`Pacer` holds simulated time t at or below (wall time since its origin) × rate: the loop
calls :meth:`Pacer.pace` between control periods or compiled blocks, and the live publisher asks
:meth:`Pacer.delay` when a record is due on the wire. Rate 0 means as fast as the run goes.

A :class:`Decimator` lets one message through per interval of simulated time, on the same grid
as the scene channel (message k due at k·interval), so which records are published does not
depend on the machine's speed.
"""

from __future__ import annotations

import math
import time
from typing import Any

__all__ = ["MAX_SLEEP", "Decimator", "Pacer", "check_rate"]

#: longest single sleep [s]: a signal (Ctrl-C) is answered within this time
MAX_SLEEP = 0.05
_NS_PER_S = 1_000_000_000


def check_rate(rate: float) -> float:
    """``rate`` as a float, or ValueError: simulated seconds per wall second, ≥ 0 and finite."""
    rate = float(rate)
    if not (math.isfinite(rate) and rate >= 0.0):
        raise ValueError(
            f"the rate must be a finite number >= 0 (0: as fast as it goes), got {rate}"
        )
    return rate


class Pacer:
    """Keeps simulated time ≤ wall time × ``rate``.

    Args:
        rate: simulated seconds per wall second; 0 does not wait at all.
        clock: the wall clock [s] (``time.perf_counter``).

    The origin (simulated time 0 on the wall clock) is set by :meth:`start`, or by the first call
    of :meth:`pace` or :meth:`delay`.
    """

    def __init__(self, rate: float = 1.0, clock: Any = time.perf_counter) -> None:
        self.rate = check_rate(rate)
        self._clock = clock
        self.origin: float | None = None
        self._offset = 0.0  # simulated time [s] at the origin

    def start(self, t: float = 0.0) -> None:
        """Put simulated time ``t`` [s] at the present instant."""
        self.origin, self._offset = self._clock(), float(t)

    def wall_due(self, t: float) -> float:
        """The wall-clock instant [s] at which simulated time ``t`` [s] is due."""
        if self.origin is None:
            self.start()
        assert self.origin is not None
        return self.origin + (t - self._offset) / self.rate

    def delay(self, t: float) -> float:
        """Seconds until ``t`` [s] is due (≤ 0: due now; always 0 at rate 0)."""
        if self.rate == 0.0:
            return 0.0
        return self.wall_due(t) - self._clock()

    def pace(self, t: float, stop: Any = None) -> None:
        """Sleep until simulated time ``t`` [s] is due.

        ``stop``: an object whose ``signum`` attribute turns non-``None`` when the run is to stop
        (the runner's signal flag); the sleep ends within :data:`MAX_SLEEP` of that.
        """
        if self.rate == 0.0:
            return
        due = self.wall_due(t)
        while True:
            left = due - self._clock()
            if left <= 0.0 or (stop is not None and stop.signum is not None):
                return
            time.sleep(min(left, MAX_SLEEP))


class Decimator:
    """One message per ``interval`` [s] of simulated time; ``interval`` 0 lets all through.

    Message k is due at round(k·interval·1e9) ns; a message at or after that time goes through
    and skips every slot it covers (as :class:`cablesim.recording.foxglove.SceneTopic` does).
    """

    def __init__(self, interval: float) -> None:
        if not (math.isfinite(interval) and interval >= 0.0):
            raise ValueError(f"the interval must be finite and >= 0, got {interval}")
        self.interval_ns = interval * _NS_PER_S
        self._next_ns = 0

    def reset(self, ns: int = 0) -> None:
        """Start again: the next message at or after ``ns`` goes through."""
        self._next_ns = ns

    def due(self, ns: int) -> bool:
        """Whether a message at ``ns`` [ns] goes through (and, if so, take its slot)."""
        if ns < self._next_ns:
            return False
        step = self.interval_ns
        if step == 0.0:
            self._next_ns = ns + 1
            return True
        k = math.floor(ns / step) + 1
        while round(k * step) <= ns:
            k += 1
        self._next_ns = round(k * step)
        return True
