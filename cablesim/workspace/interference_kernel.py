"""The interference check of :class:`~cablesim.workspace.interference.InterferenceModel` as one
numba kernel over the poses of a block: the same closed forms (the clamped closest-point
parameters of two segments; slab clipping of a segment against each platform box and the
attachments' hull) written per pose and per cable, without numpy's temporaries. The numpy
implementation in :mod:`cablesim.workspace.interference` stays the reference
(tests/test_interference.py compares them). A cable over a swivel pulley starts at the
pulley's exit point C_i: the closed form is :func:`cablesim.robots.swivel.wheel_closed_form`
itself, compiled (:func:`cablesim.compiled.swivel.swivel_exit`; one law for numpy and numba).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from cablesim.compiled import swivel as compiled_swivel
from cablesim.compiled._cache import stamp_with
from cablesim.robots import swivel

# the kernel compiles in the swivel's closed form: its cached machine code follows those files
stamp_with(__file__, swivel.__file__, compiled_swivel.__file__)
swivel_exit = compiled_swivel.swivel_exit

__all__ = ["check_block", "contacts_block"]

_EPS = 1e-18  # [m²]: as interference._EPS
#: [m per m of the largest coordinate, at least 1 m]: what :func:`contacts_block` adds to a
#: pair's contact distance before it skips the pair for its segments' bounding boxes' gap —
#: far above the rounding of the closed form's distance (a few ulp, ~1e-15 of the coordinates)
_GAP_MARGIN = 1e-9
#: [1]: sin² of the angle between two segments above which :func:`contacts_block` takes their
#: closed-form distance as a lower bound (less :data:`_GAP_MARGIN`) for later poses: the
#: parameters' rounding, ~2⁻⁵² / sin², then moves the distance by ~1e-12 of the coordinates;
#: closer to parallel, the closed form's first parameter is its fall-back (or rounding) and
#: only the bounding boxes' gap bounds the pair
_CONDITIONED = 1e-4


@njit(cache=True, inline="always")
def _segment_distance(
    start: np.ndarray, vector: np.ndarray, i: int, j: int
) -> float:  # pragma: no cover - compiled
    """Distance between segment i (start[i], start[i] + vector[i]) and segment j."""
    return _segment_distance_conditioned(start, vector, i, j)[0]


@njit(cache=True, inline="always")
def _segment_distance_conditioned(
    start: np.ndarray, vector: np.ndarray, i: int, j: int
) -> tuple[float, bool]:  # pragma: no cover - compiled
    """(distance between segment i (start[i], start[i] + vector[i]) and segment j, whether
    the segments are far from parallel: sin² of their angle above :data:`_CONDITIONED`, where
    the closed form's parameters, and so its distance, are the exact ones within rounding)."""
    r0 = start[i, 0] - start[j, 0]
    r1 = start[i, 1] - start[j, 1]
    r2 = start[i, 2] - start[j, 2]
    u0, u1, u2 = vector[i, 0], vector[i, 1], vector[i, 2]
    v0, v1, v2 = vector[j, 0], vector[j, 1], vector[j, 2]
    a = u0 * u0 + u1 * u1 + u2 * u2
    e = v0 * v0 + v1 * v1 + v2 * v2
    f = v0 * r0 + v1 * r1 + v2 * r2
    c = u0 * r0 + u1 * r1 + u2 * r2
    b = u0 * v0 + u1 * v1 + u2 * v2
    denom = a * e - b * b
    s = 0.0
    if a > _EPS and denom > _EPS * max(a * e, 1.0):
        s = min(max((b * f - c * e) / denom, 0.0), 1.0)
    u = 0.0
    if e > _EPS:
        u = min(max((b * s + f) / e, 0.0), 1.0)
    s = min(max((b * u - c) / a, 0.0), 1.0) if a > _EPS else 0.0
    x = r0 + s * u0 - u * v0
    y = r1 + s * u1 - u * v1
    z = r2 + s * u2 - u * v2
    return math.sqrt(x * x + y * y + z * z), a > _EPS and e > _EPS and denom > _CONDITIONED * a * e


@njit(cache=True, inline="always")
def _pose_cables(
    anchors: np.ndarray,
    radii: np.ndarray,
    frames: np.ndarray,
    attachments: np.ndarray,
    position: np.ndarray,
    rot: np.ndarray,
    b: np.ndarray,
    start: np.ndarray,
    cable: np.ndarray,
    swivels: bool,
) -> None:  # pragma: no cover - compiled
    """The cables of one pose (``position`` (3,) [m], ``rot`` (3, 3)): ``b`` the attachments
    in the world, ``start`` where each cable starts (A_i, or a swivel pulley's exit point C_i,
    found where ``swivels``: some radius > 0), ``cable`` b − start (m, 3) [m]. (The swivels'
    closed form is a call of its own behind one flag: inlined, or behind a test per cable,
    numba's machine code took ~4 times as long for robots without a pulley.)"""
    m = anchors.shape[0]
    for i in range(m):
        for k in range(3):
            b[i, k] = position[k] + (
                rot[k, 0] * attachments[i, 0]
                + rot[k, 1] * attachments[i, 1]
                + rot[k, 2] * attachments[i, 2]
            )
    if swivels:
        _swivel_starts(anchors, radii, frames, b, start)
    for i in range(m):
        for k in range(3):
            cable[i, k] = b[i, k] - start[i, k]


@njit(cache=True, inline="always")
def _any_positive(values: np.ndarray) -> bool:  # pragma: no cover - compiled
    """Whether some value is > 0."""
    for v in values:
        if v > 0.0:
            return True
    return False


@njit(cache=True)
def _swivel_starts(
    anchors: np.ndarray, radii: np.ndarray, frames: np.ndarray, b: np.ndarray, start: np.ndarray
) -> None:  # pragma: no cover - compiled
    """Where each cable over a swivel pulley starts: its exit point C_i [m] into ``start``
    (m, 3), from its attachment ``b`` (m, 3) [m]."""
    for i in range(anchors.shape[0]):
        if radii[i] > 0.0:
            swivel_exit(anchors, frames, radii, i, b[i], start[i])


@njit(cache=True, inline="always")
def _hull_range(
    hull_normals: np.ndarray,
    hull_offsets: np.ndarray,
    through_tol: float,
    attachments: np.ndarray,
    position: np.ndarray,
    rot: np.ndarray,
    start: np.ndarray,
    i: int,
    ap: np.ndarray,
) -> tuple[float, float]:  # pragma: no cover - compiled
    """(s0, s1): the part of cable ``i`` within the attachments' hull (platform frame; shrunk
    by ``through_tol`` as the boxes are), as parameters along it from its start (``ap``:
    scratch (3,))."""
    for k in range(3):
        ap[k] = (
            rot[0, k] * (start[i, 0] - position[0])
            + rot[1, k] * (start[i, 1] - position[1])
            + rot[2, k] * (start[i, 2] - position[2])
        )
    h0, h1 = 0.0, 1.0
    for f in range(hull_normals.shape[0]):
        na = 0.0
        nd = 0.0
        for k in range(3):
            na += hull_normals[f, k] * ap[k]
            nd += hull_normals[f, k] * (attachments[i, k] - ap[k])
        room = (hull_offsets[f] - through_tol) - na
        if abs(nd) <= 1e-300:
            if room < 0.0:
                h1 = -math.inf
        elif nd > 0.0:
            h1 = min(h1, room / nd)
        else:
            h0 = max(h0, room / nd)
    return h0, h1


@njit(cache=True, inline="always")
def _box_frame(
    position: np.ndarray,
    rot: np.ndarray,
    box_centers: np.ndarray,
    box_rotations: np.ndarray,
    g: int,
    center: np.ndarray,
    axes: np.ndarray,
) -> None:  # pragma: no cover - compiled
    """Box ``g`` in the world: its axes R·R_g into ``axes`` (3, 3), its centre x + R·c_g [m]
    into ``center`` (3,)."""
    for k in range(3):
        center[k] = position[k] + (
            rot[k, 0] * box_centers[g, 0]
            + rot[k, 1] * box_centers[g, 1]
            + rot[k, 2] * box_centers[g, 2]
        )
        for c in range(3):
            axes[k, c] = (
                rot[k, 0] * box_rotations[g, 0, c]
                + rot[k, 1] * box_rotations[g, 1, c]
                + rot[k, 2] * box_rotations[g, 2, c]
            )


@njit(cache=True, inline="always")
def _box_chord(
    center: np.ndarray,
    axes: np.ndarray,
    box_half: np.ndarray,
    g: int,
    through_tol: float,
    start: np.ndarray,
    b: np.ndarray,
    cable: np.ndarray,
    i: int,
    s0: float,
    s1: float,
    la: np.ndarray,
    lb: np.ndarray,
) -> float:  # pragma: no cover - compiled
    """The length [m] of the part of cable ``i`` within box ``g`` (in the world: ``center``,
    ``axes``; its half sizes shrunk by ``through_tol``) and within parameters [s0, s1] along
    it (0 where none; ``la``, ``lb``: scratch (3,)). Narrower [s0, s1] (s0 larger, s1
    smaller) never give a longer chord: the slab clipping only raises s0 and lowers s1."""
    for k in range(3):
        la[k] = 0.0
        lb[k] = 0.0
        for jj in range(3):
            la[k] += axes[jj, k] * (start[i, jj] - center[jj])
            lb[k] += axes[jj, k] * (b[i, jj] - center[jj])
    for k in range(3):
        h = max(box_half[g, k] - through_tol, 0.0)
        dk = lb[k] - la[k]
        if abs(dk) <= 1e-300:
            if abs(la[k]) > h:
                s1 = -math.inf
            continue
        t_lo = (-h - la[k]) / dk
        t_hi = (h - la[k]) / dk
        s0 = max(s0, min(t_lo, t_hi))
        s1 = min(s1, max(t_lo, t_hi))
    ci = cable[i]
    length = math.sqrt(ci[0] * ci[0] + ci[1] * ci[1] + ci[2] * ci[2])
    return max(s1 - s0, 0.0) * length


@njit(cache=True)
def check_block(
    anchors: np.ndarray,
    radii: np.ndarray,
    frames: np.ndarray,
    attachments: np.ndarray,
    pairs: np.ndarray,
    box_centers: np.ndarray,
    box_rotations: np.ndarray,
    box_half: np.ndarray,
    hull_normals: np.ndarray,
    hull_offsets: np.ndarray,
    through_tol: float,
    positions: np.ndarray,
    rotations: np.ndarray,
    pair_distance: np.ndarray,
    through: np.ndarray,
) -> None:  # pragma: no cover - compiled
    """Fill ``pair_distance`` (N, P) [m] and ``through`` (N, m) bool for N poses (arguments as
    :meth:`InterferenceModel.check` and the model's fields; ``radii`` (m,) [m] and ``frames``
    (m, 3, 3) the swivel pulleys, radius 0 for a cable without one)."""
    n, m = positions.shape[0], anchors.shape[0]
    b = np.empty((m, 3))
    start = anchors.copy()
    swivels = _any_positive(radii)
    cable = np.empty((m, 3))
    la = np.empty(3)
    lb = np.empty(3)
    center = np.empty(3)
    axes = np.empty((3, 3))
    ap = np.empty(3)
    hull_s0 = np.empty(m)
    hull_s1 = np.empty(m)
    for p in range(n):
        rot, position = rotations[p], positions[p]
        _pose_cables(anchors, radii, frames, attachments, position, rot, b, start, cable, swivels)
        for q in range(pairs.shape[0]):
            i, j = pairs[q, 0], pairs[q, 1]
            pair_distance[p, q] = _segment_distance(start, cable, i, j)
        for i in range(m):
            through[p, i] = False
            hull_s0[i], hull_s1[i] = _hull_range(
                hull_normals, hull_offsets, through_tol, attachments, position, rot, start, i, ap
            )
        for g in range(box_centers.shape[0]):
            _box_frame(position, rot, box_centers, box_rotations, g, center, axes)
            for i in range(m):
                chord = _box_chord(
                    center, axes, box_half, g, through_tol, start, b, cable, i,
                    hull_s0[i], hull_s1[i], la, lb,
                )  # fmt: skip
                if chord > through_tol:
                    through[p, i] = True


#: [1 per pose]: what :func:`contacts_block` multiplies a cable's summed movement by before it
#: compares it with a budget: the rounding of a sum of N movements stays below N·2⁻⁵² of it
#: (four times that is taken)
_SUM_ROUNDING = 4 * 2.0**-52
#: [m per m of the largest coordinate, at least 1 m]: the rounding allowed for a cable end's
#: coordinates in a platform box's frame (a few ulp of the world coordinates it comes from;
#: far below :data:`~cablesim.workspace.interference.THROUGH_TOL`, which an attachment on
#: the box's face stands outside the shrunk box by)
_BOX_MARGIN = 1e-12


@njit(cache=True, inline="always")
def _separation(
    center: np.ndarray,
    axes: np.ndarray,
    box_half: np.ndarray,
    g: int,
    through_tol: float,
    start: np.ndarray,
    b: np.ndarray,
    i: int,
    margin: float,
) -> float:  # pragma: no cover - compiled
    """How far [m] the start of cable ``i`` may move in the platform frame, its attachment
    staying, before a face plane of box ``g`` (``center``, ``axes`` in the world; half sizes
    shrunk by ``through_tol``) no longer has both its ends outside by more than ``margin``
    (≤ 0: no face has): while it has, the cable leaves no chord in the box
    (:func:`_box_chord` gives 0: each slab parameter lies beyond [0, 1])."""
    best = -math.inf
    for k in range(3):
        la = 0.0
        lb = 0.0
        for jj in range(3):
            la += axes[jj, k] * (start[i, jj] - center[jj])
            lb += axes[jj, k] * (b[i, jj] - center[jj])
        h = max(box_half[g, k] - through_tol, 0.0)
        if lb - h > margin:
            best = max(best, la - h - margin)
        elif -h - lb > margin:
            best = max(best, -h - la - margin)
    return best


@njit(cache=True, inline="always")
def _pose_bounds(
    start: np.ndarray, b: np.ndarray, low: np.ndarray, high: np.ndarray
) -> tuple[bool, float, float]:  # pragma: no cover - compiled
    """The cables' bounding boxes (``low``, ``high`` (m, 3) [m]) of one pose's ends, and
    (whether every end is finite, :data:`_GAP_MARGIN` and :data:`_BOX_MARGIN` of its largest
    coordinate, at least 1 m [m])."""
    scale = 1.0
    finite = True
    for i in range(start.shape[0]):
        for k in range(3):
            u, v = start[i, k], b[i, k]
            finite = finite and math.isfinite(u) and math.isfinite(v)
            low[i, k] = min(u, v)
            high[i, k] = max(u, v)
            scale = max(scale, abs(u), abs(v))
    return finite, _GAP_MARGIN * scale, _BOX_MARGIN * scale


@njit(cache=True)
def contacts_block(
    anchors: np.ndarray,
    radii: np.ndarray,
    frames: np.ndarray,
    attachments: np.ndarray,
    pairs: np.ndarray,
    box_centers: np.ndarray,
    box_rotations: np.ndarray,
    box_half: np.ndarray,
    hull_normals: np.ndarray,
    hull_offsets: np.ndarray,
    through_tol: float,
    positions: np.ndarray,
    rotations: np.ndarray,
    pair_gap: np.ndarray,
    touching: np.ndarray,
    through: np.ndarray,
) -> None:  # pragma: no cover - compiled
    """What :func:`check_block` finds, as the run diagnostics count it: ``touching`` (N, P)
    bool where a pair's distance is below ``pair_gap`` (P,) [m], ``through`` (N, m) bool as
    :func:`check_block`'s — the same booleans, by the same closed forms, with the work that
    cannot change them skipped (the poses in order, as a run's records come):

    * a pair whose segments' bounding boxes lie more than ``pair_gap`` + :data:`_GAP_MARGIN`
      apart is not measured (the closed form's distance, of two points on the segments, is
      never below that less its rounding);
    * nor, at the poses after, while its cables' ends have moved less in all than that lower
      bound (or, for a well-conditioned closed form, the distance itself) exceeded the contact
      distance by: a segment whose ends each move by at most δ stays within δ of where it
      was, so the distance of two segments is 1-Lipschitz in their ends' movements;
    * a cable is tested against a box only where a box alone leaves a chord longer than
      ``through_tol`` (the hull only narrows the parameters, :func:`_box_chord`), and not at
      all while its start has moved less, in the platform's frame, than the room a face plane
      of the box with both the cable's ends outside it gave (its attachment is fixed there:
      :func:`_separation`).

    The movements are summed from pose to pose over the block (each end's step, the larger
    of a cable's two ends; the sums' rounding allowed for by :data:`_SUM_ROUNDING`). Poses
    with a non-finite cable end take every test that is not skipped, and set no budget; a
    cable with a NaN or infinite end has its tests skipped no more in the block (its summed
    movement is NaN or ∞ from there on, and comparisons with NaN decide nothing)."""
    n, m = positions.shape[0], anchors.shape[0]
    n_pairs, n_boxes = pairs.shape[0], box_centers.shape[0]
    touching[:, :] = False
    through[:, :] = False
    if n_pairs == 0 and n_boxes == 0:
        return  # nothing to touch or pass through
    b = np.empty((m, 3))
    start = anchors.copy()
    swivels = _any_positive(radii)
    cable = np.empty((m, 3))
    low = np.empty((m, 3))
    high = np.empty((m, 3))
    la = np.empty(3)
    lb = np.empty(3)
    centers = np.empty((n_boxes, 3))
    axes = np.empty((n_boxes, 3, 3))
    ap = np.empty(3)
    # the summed movements: of each cable's ends in the world, of its start in the platform
    # frame [m]; the ends and platform-frame start of the pose before
    moved = np.zeros(m)
    moved_local = np.zeros(m)
    last_start = np.empty((m, 3))
    last_b = np.empty((m, 3))
    last_local = np.empty((m, 3))
    # skip pair q while (moved[i] + moved[j]) · grow < pair_budget[q]; cable i's test against
    # box g while moved_local[i] · grow < box_budget[i, g]
    pair_budget = np.full(n_pairs, -math.inf)
    box_budget = np.full((m, n_boxes), -math.inf)
    grow = 1.0 + _SUM_ROUNDING * (n + 1)
    for p in range(n):
        rot, position = rotations[p], positions[p]
        _pose_cables(anchors, radii, frames, attachments, position, rot, b, start, cable, swivels)
        for i in range(m):
            # the start in the platform frame
            for k in range(3):
                ap[k] = (
                    rot[0, k] * (start[i, 0] - position[0])
                    + rot[1, k] * (start[i, 1] - position[1])
                    + rot[2, k] * (start[i, 2] - position[2])
                )
            if p > 0:
                ds = 0.0
                db = 0.0
                dl = 0.0
                for k in range(3):
                    if radii[i] > 0.0:  # else the start is the fixed anchor
                        d = start[i, k] - last_start[i, k]
                        ds += d * d
                    d = b[i, k] - last_b[i, k]
                    db += d * d
                    d = ap[k] - last_local[i, k]
                    dl += d * d
                moved[i] += math.sqrt(ds if ds > db else db)
                moved_local[i] += math.sqrt(dl)
                if not (ds <= math.inf and db <= math.inf):
                    moved[i] = math.nan  # a NaN end: this cable's tests are skipped no more
            for k in range(3):
                last_start[i, k] = start[i, k]
                last_b[i, k] = b[i, k]
                last_local[i, k] = ap[k]
        # the bounding boxes, the margins and the boxes' frames once a test is not skipped
        measured = False
        finite = True
        margin = box_margin = 0.0
        for q in range(n_pairs):
            i, j = pairs[q, 0], pairs[q, 1]
            if (moved[i] + moved[j]) * grow < pair_budget[q]:
                continue
            if not measured:
                measured = True
                finite, margin, box_margin = _pose_bounds(start, b, low, high)
            if finite:
                gap2 = 0.0
                for k in range(3):
                    g = max(low[j, k] - high[i, k], low[i, k] - high[j, k], 0.0)
                    gap2 += g * g
                reach = pair_gap[q] + margin
                if gap2 > reach * reach:
                    pair_budget[q] = math.sqrt(gap2) - reach + (moved[i] + moved[j])
                    continue
            distance, conditioned = _segment_distance_conditioned(start, cable, i, j)
            touching[p, q] = distance < pair_gap[q]
            if finite and conditioned:
                pair_budget[q] = distance - (pair_gap[q] + margin) + (moved[i] + moved[j])
        framed = False
        for i in range(m):
            skipped = True
            for g in range(n_boxes):
                skipped = skipped and moved_local[i] * grow < box_budget[i, g]
            if skipped:
                continue
            if not measured:
                measured = True
                finite, margin, box_margin = _pose_bounds(start, b, low, high)
            if not framed:
                framed = True
                for g in range(n_boxes):
                    _box_frame(position, rot, box_centers, box_rotations, g, centers[g], axes[g])
            if finite:
                maybe = False
                for g in range(n_boxes):
                    if moved_local[i] * grow < box_budget[i, g]:
                        continue
                    chord = _box_chord(
                        centers[g], axes[g], box_half, g, through_tol, start, b, cable, i,
                        0.0, 1.0, la, lb,
                    )  # fmt: skip
                    if chord > through_tol:
                        maybe = True
                    else:
                        room = _separation(
                            centers[g], axes[g], box_half, g, through_tol, start, b, i,
                            box_margin,
                        )  # fmt: skip
                        box_budget[i, g] = room + moved_local[i]
                if not maybe:
                    continue
            h0, h1 = _hull_range(
                hull_normals, hull_offsets, through_tol, attachments, position, rot, start, i, ap
            )
            for g in range(n_boxes):
                chord = _box_chord(
                    centers[g], axes[g], box_half, g, through_tol, start, b, cable, i,
                    h0, h1, la, lb,
                )  # fmt: skip
                if chord > through_tol:
                    through[p, i] = True
