"""SIGINT/SIGTERM during a long loop: the handler only records the signal, the loop checks the
flag where it can stop cleanly (between control periods, between compiled blocks, between replayed
messages) and finalises what it writes."""

from __future__ import annotations

import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from types import FrameType

__all__ = ["StopFlag", "catch_signals"]


class StopFlag:
    """Signal flag: ``signum`` is the last SIGINT/SIGTERM received, else ``None``."""

    def __init__(self) -> None:
        self.signum: int | None = None

    def __call__(self, signum: int, frame: FrameType | None) -> None:
        self.signum = signum


@contextmanager
def catch_signals(stop: StopFlag) -> Iterator[None]:
    """Route SIGINT and SIGTERM to ``stop`` inside the block (main thread only: elsewhere Python
    cannot install handlers, and the block runs with the handlers as they are)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    old = {s: signal.signal(s, stop) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        yield
    finally:
        for s, handler in old.items():
            signal.signal(s, handler)
