"""MuJoCo's stage timers, switched off while cablesim runs a scenario.

Importing the ``mujoco`` Python bindings sets MuJoCo's timer callback (``mjcb_time``), so that
``data.timer`` holds each stage's wall time. MuJoCo then reads the clock at the start and the
end of every stage of every step. On a virtual machine whose clock read is slow (~0.27 µs
here) that is a third of a bare ``mj_step`` of the seed robots: 12.9 against 8.4 µs per step of
``planar_elastic`` with and without the callback, in one process, in turn. Nothing cablesim
logs or checks reads ``data.timer``, so :func:`run_scenario` runs with the callback unset
(:func:`stage_timers_off`) and sets it back after; MuJoCo keeps counting the stages
(``timer[i].number``) but their durations stay 0 meanwhile. The steps themselves are the same.

Where the bindings' C library or its ``mjcb_time`` symbol cannot be found (another platform's
build), the timers stay as they are and :func:`stage_timers_off` does nothing.
"""

from __future__ import annotations

import ctypes
import threading
from collections.abc import Iterator
from contextlib import contextmanager

__all__ = ["stage_timers_off", "timer_callback"]

_lock = threading.Lock()
_depth = 0  # runs (threads, nested calls) inside stage_timers_off
_saved: int | None = None  # the callback to set back when the last one leaves
_symbol: ctypes.c_void_p | bool | None = False  # False: not looked up yet; None: not found


def _callback_symbol() -> ctypes.c_void_p | None:
    global _symbol
    if _symbol is False:
        try:
            from cablesim.mujoco_library import library_path

            _symbol = ctypes.c_void_p.in_dll(ctypes.CDLL(library_path()), "mjcb_time")
        except (ImportError, OSError, ValueError):
            _symbol = None
    return _symbol  # type: ignore[return-value]


def timer_callback() -> int | None:
    """The address of MuJoCo's timer callback now (``None``: unset, or the library's symbol is
    not found)."""
    symbol = _callback_symbol()
    return None if symbol is None else symbol.value


@contextmanager
def stage_timers_off() -> Iterator[None]:
    """MuJoCo's timer callback unset inside; the one before is set back when the last of the
    threads (or nested calls) inside leaves. Usable as a decorator."""
    global _depth, _saved
    symbol = _callback_symbol()
    if symbol is None:
        yield
        return
    with _lock:
        if _depth == 0:
            _saved = symbol.value
            symbol.value = None
        _depth += 1
    try:
        yield
    finally:
        with _lock:
            _depth -= 1
            if _depth == 0:
                symbol.value = _saved
                _saved = None
