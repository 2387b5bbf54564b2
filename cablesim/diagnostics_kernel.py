"""The run diagnostics' conditions (:mod:`cablesim.diagnostics`) as one numba kernel over a block
of records: the same comparisons, row by row, without numpy's temporaries (a block of 256
records cost ~30 numpy calls, ~0.5 µs per record on the thread that writes the log). The numpy
evaluation in :meth:`cablesim.diagnostics.RunDiagnostics._evaluate_numpy` stays the reference
(tests/test_diagnostics.py compares them on rows that trigger each condition). The interference
test is :func:`cablesim.workspace.interference_kernel.contacts_block` (the closed forms of
``check_block``, the booleans the counts take, the work that cannot change them skipped),
compiled in.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numba import njit

from cablesim.bridges import spatial_platform
from cablesim.compiled import swivel as compiled_swivel
from cablesim.compiled._cache import stamp_with
from cablesim.robots import swivel
from cablesim.workspace import interference_kernel

# the kernel compiles in the interference kernel, the swivel's closed form and the platform
# model's quaternion rotation: its cached machine code follows those files
stamp_with(
    __file__,
    interference_kernel.__file__,
    swivel.__file__,
    compiled_swivel.__file__,
    spatial_platform.__file__,
)
contacts_block: Any = interference_kernel.contacts_block
_rotation_matrix = njit(inline="always")(spatial_platform.rotation_matrix)

__all__ = [
    "CABLE_CABLE",
    "CABLE_PLATFORM",
    "COMMAND_LIMIT",
    "N_CONDITIONS",
    "OUTSIDE_FRAME",
    "OVER_RATING",
    "PUSHING",
    "SLACK",
    "evaluate_block",
]

#: rows of the kernel's outputs, one per condition (the order of ``diagnostics.CONDITIONS``)
SLACK, PUSHING, OVER_RATING, OUTSIDE_FRAME, COMMAND_LIMIT, CABLE_CABLE, CABLE_PLATFORM = range(7)
N_CONDITIONS = 7


@njit(cache=True, inline="always")
def _hit(
    condition: int, row: int, column: int, first: np.ndarray, which: np.ndarray
) -> None:  # pragma: no cover - compiled
    """Record that ``condition`` held in record ``row`` for ``column`` (a cable, a pair)."""
    which[condition, column] = True
    if first[condition] < 0:
        first[condition] = row


@njit(cache=True)
def evaluate_block(
    records: np.ndarray,
    columns: np.ndarray,
    slack_applies: bool,
    slack_tension: float,
    rating_above: np.ndarray,
    frame_low: np.ndarray,
    frame_high: np.ndarray,
    command_high_at: np.ndarray,
    command_low_at: np.ndarray,
    pair_gap: np.ndarray,
    interference: tuple[Any, ...],
    rows: np.ndarray,
    first: np.ndarray,
    which: np.ndarray,
) -> None:  # pragma: no cover - compiled
    """The conditions of N records, the rows of ``records`` (N, W), read in place from the
    columns that ``columns`` (4,) int64 say they start at: ``position`` [m] (3 columns),
    ``orientation`` [w, x, y, z] (4), ``tension`` [N] (m) and ``command`` (m); the thresholds as
    :class:`~cablesim.diagnostics.RunDiagnostics` holds them (``rating_above`` (m,): the
    tension above which a cable is over its rating; ``frame_low``/``frame_high`` (d,): the
    frame's box widened by ``FRAME_TOL``, over the task's first d coordinates), ``pair_gap``
    (P,) [m] the distance below which a pair touches; ``interference``: ``check_block``'s
    arguments before the poses (the interference model's arrays and the through tolerance).
    Out, per condition (:data:`N_CONDITIONS` rows): ``rows`` the records in which it held,
    ``first`` the first such record's index (−1: none), ``which`` (C, W) bool the cables
    (pairs; column 0: the platform) involved. NaN compares false: a NaN tension or command
    counts for nothing."""
    n, m = records.shape[0], rating_above.shape[0]
    position = records[:, columns[0] : columns[0] + 3]
    orientation = records[:, columns[1] : columns[1] + 4]
    tension = records[:, columns[2] : columns[2] + m]
    command = records[:, columns[3] : columns[3] + m]
    d = frame_low.shape[0]
    rows[:] = 0
    first[:] = -1
    which[:, :] = False
    finite = np.empty(n, dtype=np.bool_)
    n_finite = 0
    for p in range(n):
        slack = pushing = over = limit = outside = False
        for i in range(m):
            ti = tension[p, i]
            if slack_applies and ti <= slack_tension:
                slack = True
                _hit(SLACK, p, i, first, which)
            if ti < -slack_tension:
                pushing = True
                _hit(PUSHING, p, i, first, which)
            if ti > rating_above[i]:
                over = True
                _hit(OVER_RATING, p, i, first, which)
            ci = command[p, i]
            if ci >= command_high_at[i] or ci <= command_low_at[i]:
                limit = True
                _hit(COMMAND_LIMIT, p, i, first, which)
        for k in range(d):
            if position[p, k] < frame_low[k] or position[p, k] > frame_high[k]:
                outside = True
        if outside:
            _hit(OUTSIDE_FRAME, p, 0, first, which)
        rows[SLACK] += slack
        rows[PUSHING] += pushing
        rows[OVER_RATING] += over
        rows[COMMAND_LIMIT] += limit
        rows[OUTSIDE_FRAME] += outside
        ok = True
        for k in range(3):
            ok = ok and math.isfinite(position[p, k])
        for k in range(4):
            ok = ok and math.isfinite(orientation[p, k])
        finite[p] = ok
        n_finite += ok
    if n_finite == 0 or (interference[4].shape[0] == 0 and interference[5].shape[0] == 0):
        return  # no pose to test, or no pair and no platform box to test for
    # the interference test of the finite poses (the others: identity at the origin, not
    # counted), the rotations as cablesim.workspace.interference.rotations_from_quaternions
    positions = np.zeros((n, 3))
    rotations = np.empty((n, 3, 3))
    for p in range(n):
        if finite[p]:
            positions[p] = position[p]
            w0, x0 = orientation[p, 0], orientation[p, 1]
            y0, z0 = orientation[p, 2], orientation[p, 3]
        else:
            w0, x0, y0, z0 = 1.0, 0.0, 0.0, 0.0
        norm = math.sqrt(w0 * w0 + x0 * x0 + y0 * y0 + z0 * z0)
        _rotation_matrix(w0 / norm, x0 / norm, y0 / norm, z0 / norm, rotations[p])
    touching = np.empty((n, pair_gap.shape[0]), dtype=np.bool_)
    through = np.empty((n, m), dtype=np.bool_)
    contacts_block(*interference, positions, rotations, pair_gap, touching, through)
    for p in range(n):
        if not finite[p]:
            continue
        hit_pair = passing = False
        for q in range(pair_gap.shape[0]):
            if touching[p, q]:
                hit_pair = True
                _hit(CABLE_CABLE, p, q, first, which)
        for i in range(m):
            if through[p, i]:
                passing = True
                _hit(CABLE_PLATFORM, p, i, first, which)
        rows[CABLE_CABLE] += hit_pair
        rows[CABLE_PLATFORM] += passing
