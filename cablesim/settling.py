"""How a run's tracking ended: the error at the last record and the settling time after the
reference's last change, accumulated record block by record block while the run goes on.

:class:`SettlingTracker` is fed the recorded rows (record times, the reference point
``platform_center`` and the reference position) in blocks of any size and keeps O(1) state, so a
run of any length costs no memory and no second pass over its log; :func:`settling_metrics` is
the same over whole arrays. Both loops of ``cablesim run`` feed it every recorded row through
:class:`cablesim.diagnostics.RunDiagnostics`, and the run's summary carries the result
(``final_position_error_m``, ``settling_time_s``; the sweep's results table has them as columns).

The settling time is the time from the reference's last change until the error enters the band
of :data:`SETTLING_FRACTION` of the reference's travel (its largest distance from the platform's
initial position) and stays there: 0 when the error is inside as the reference settles, ``inf``
when it is still outside at the end, ``None`` when the reference never leaves the initial
position. Its resolution is the recording period (``recording.rate``). A NaN error counts as
outside the band. numpy is imported on first use (a sweep's worker imports this before it sets
its thread environment).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from cablesim.evaluation import EVALUATION_METHODS, KernelChoice  # (re-exported: its old home)

__all__ = ["EVALUATION_METHODS", "SETTLING_FRACTION", "SettlingTracker", "settling_metrics"]

#: the settling band as a fraction of the reference's travel (the classic 2 % criterion): a step
#: of 0.1414 m has settled once the error stays within 2.8 mm
SETTLING_FRACTION = 0.02


class SettlingTracker:
    """The final error and the settling time of the records fed so far (see the module
    docstring); feed blocks in time order with :meth:`add`, read :meth:`metrics`.

    ``method``: how a block's arrays are evaluated (:class:`cablesim.evaluation.KernelChoice`):
    "numba" (:mod:`cablesim.settling_kernel`, one pass), "numpy" (the reference), "auto" (numba
    where it imports; loaded on the first block), or "cached" (numba where its machine code is
    in numba's cache at the first block, else numpy: no compile on the caller's way)."""

    def __init__(self, method: str = "auto") -> None:
        self._choice = KernelChoice(method, _kernel, "the settling kernel")
        self._out: Any = None  # the kernel's output buffers, on the first block
        self._start: Any = None  # the platform's position at the first record
        self._travel = 0.0  # [m] largest |reference − start| so far (NaN once one is NaN)
        self._records = 0
        self._final_error = math.nan
        # the final run of equal references: its value, its first record's time, the last
        # record in it outside the band (index, whether a later record exists, that one's time)
        self._reference: Any = None
        self._since = 0.0
        self._outside: int | None = None
        self._after_outside: float | None = None
        self._shape_ok = True

    def add(self, t: Any, position: Any, reference: Any) -> None:
        """One block of records: times [s] shape (N,), the reference point and the reference
        position [m] shape (N, 3)."""
        import numpy as np

        times = np.asarray(t, dtype=float).reshape(-1)
        p, r = np.asarray(position, dtype=float), np.asarray(reference, dtype=float)
        if p.shape != r.shape or p.ndim != 2 or p.shape[0] != times.size:
            self._shape_ok = False
            return
        n = times.size
        if n == 0:
            return
        if self._start is None:
            self._start = p[0].copy()
        if self._out is None:
            self._out = np.zeros(2), np.zeros(2, dtype=np.int64)
        out, index = self._out
        previous = r[0] if self._reference is None else self._reference
        self._choice.call(
            np.ascontiguousarray(p),
            np.ascontiguousarray(r),
            self._start,
            np.ascontiguousarray(previous),
            self._travel,
            SETTLING_FRACTION,
            out,
            index,
            otherwise=_settling_rows_numpy,
        )
        self._travel, self._final_error = float(out[0]), float(out[1])
        start, last = int(index[0]), int(index[1])
        first = max(start, 0)
        if start >= 0:
            self._since = float(times[first])
            self._outside = None
            self._after_outside = None
        elif self._reference is None:
            self._since = float(times[0])
        self._reference = r[-1].copy()
        if self._after_outside is None and self._outside is not None:
            self._after_outside = float(times[0])  # the record after the last one outside
        if last >= 0:
            self._outside = self._records + last
            self._after_outside = float(times[last + 1]) if last + 1 < n else None
        self._records += n

    def metrics(self) -> dict[str, float | None]:
        """``final_position_error_m`` [m] (None before any record) and ``settling_time_s`` [s]
        (None when the reference never moves)."""
        if not self._shape_ok or self._records == 0:
            return {"final_position_error_m": None, "settling_time_s": None}
        out: dict[str, float | None] = {
            "final_position_error_m": self._final_error,
            "settling_time_s": None,
        }
        if not self._travel > 0:
            return out
        if self._outside is None:
            out["settling_time_s"] = 0.0
        elif self._outside == self._records - 1 or self._after_outside is None:
            out["settling_time_s"] = math.inf
        else:
            out["settling_time_s"] = self._after_outside - self._since
        return out


def _settling_rows_numpy(
    position: Any,
    reference: Any,
    start: Any,
    previous: Any,
    travel: float,
    fraction: float,
    out: Any,
    index: Any,
) -> None:
    """The reference evaluation of one block, vectorised with numpy, with the arguments and
    outputs of :func:`cablesim.settling_kernel.settling_rows`: ``out`` = [the travel including
    the block, the last record's error] [m], ``index`` = [the last record whose reference
    differs from the one before, the last record from there on outside the band] (−1: none)."""
    import numpy as np

    distance = np.linalg.norm(reference - start, axis=1)
    # NaN propagates, as np.max over the whole run would
    travel = float(np.max(np.append(distance, travel)))
    error = np.linalg.norm(position - reference, axis=1)
    # where a new run of equal references starts in this block (a row unlike the one before)
    before = np.vstack([previous[None], reference[:-1]])
    starts = np.flatnonzero(np.any(reference != before, axis=1))
    changed = int(starts[-1]) if starts.size else -1
    first = max(changed, 0)
    outside = np.flatnonzero(~(error[first:] <= fraction * travel))
    out[0], out[1] = travel, float(error[-1])
    index[0] = changed
    index[1] = first + int(outside[-1]) if outside.size else -1


def _kernel() -> Any:
    """:func:`cablesim.settling_kernel.settling_rows`, or ``None`` without numba."""
    try:
        from cablesim.settling_kernel import settling_rows
    except ImportError:
        return None
    return settling_rows


def settling_metrics(
    t: Sequence[float] | Any, position: Any, reference: Any
) -> dict[str, float | None]:
    """:meth:`SettlingTracker.metrics` of one block holding every record: ``t`` [s] shape (N,),
    ``position`` (the reference point) and ``reference`` [m] shape (N, 3)."""
    tracker = SettlingTracker()
    tracker.add(t, position, reference)
    return tracker.metrics()
