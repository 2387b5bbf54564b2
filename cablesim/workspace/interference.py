"""Cable interference of straight cables: two cables closer than their diameter, or a cable that
passes through the platform.

Cables are straight segments from the anchor A_i to the attachment B_i; a cable over a swivel pulley
from the pulley's exit point C_i instead (its free segment, the closed form of
:mod:`cablesim.robots.swivel`; the few centimetres wrapped on the wheel are left out). Two cables
interfere where the distance between their segments is below the cable diameter (the sum of the two
radii); a cable passes through the platform where its segment runs through one of the platform's box
geoms. All distances are closed forms, vectorised over poses (numpy), cheap enough to evaluate at
every recorded step:

- :func:`segment_distances`: the distance between two segments (the clamped closest-point
  parameters of the two lines, with parallel and zero-length segments handled);
- :func:`segment_box_distances`: the distance from a segment to a solid box (0 when they meet):
  the segment meets the box iff slab clipping leaves an interval, otherwise the closest pair is an
  endpoint against the box or the segment against one of the box's 12 edges;
- :func:`segment_box_chords`: the length of a segment inside a box (slab clipping), which is how
  :class:`InterferenceModel` tells a cable that leaves its attachment corner outwards (chord 0)
  from one that cuts through the platform (chord > 0).

The platform's solid is its box geoms trimmed to the convex hull of the attachments (the prism
over their polygon where they lie in one plane; :func:`attachment_hull`): the cables attach on
the platform's surface, so its body lies within their hull, while a box drawn around attachments
that are not the corners of one box (CoGiRo's) sticks out past some of them, and a cable leaving
such an attachment outwards would cut the box's corner although it clears the platform.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from itertools import combinations
from typing import Any

import mujoco
import numpy as np

from cablesim.robots.swivel import per_cable, swivel_exits, swivel_pulleys

__all__ = [
    "FLAT_HULL",
    "SHARED_POINT_TOL",
    "THROUGH_TOL",
    "InterferenceModel",
    "InterferenceResult",
    "attachment_hull",
    "interference_free_map",
    "interference_kernel",
    "rotations_from_quaternions",
    "save_interference_map",
    "segment_box_chords",
    "segment_box_distances",
    "segment_distances",
]

#: end points closer than this [m] are one point (cables meeting at one attachment): far below any
#: cable diameter, far above the rounding of site positions (~1e-16 m)
SHARED_POINT_TOL = 1e-9
#: a cable passes through the platform when more than this length [m] of it lies inside a box of
#: the platform shrunk by the same amount: the attachment sits on the box's surface (rounding
#: ~1e-16 m), so a cable leaving its corner outwards has no chord at all
THROUGH_TOL = 1e-9
#: attachments whose spread across their plane is below this fraction of their extent make a flat
#: platform (the builder draws one as a box of at least 1 % of the frame's size, so a thinner
#: hull than that is no part of the solid)
FLAT_HULL = 0.01
# squared lengths below this [m²] are zero-length segments / parallel lines
_EPS = 1e-18


def rotations_from_quaternions(q: np.ndarray) -> np.ndarray:
    """Rotation matrices, shape (N, 3, 3), of unit quaternions [w, x, y, z], shape (N, 4)
    (normalised here)."""
    q = np.asarray(q, dtype=float)
    q = q / np.sqrt((q * q).sum(axis=1))[:, None]
    w, x, y, z = q.T
    out = np.empty((q.shape[0], 3, 3))
    out[:, 0, 0] = 1 - 2 * (y * y + z * z)
    out[:, 0, 1] = 2 * (x * y - w * z)
    out[:, 0, 2] = 2 * (x * z + w * y)
    out[:, 1, 0] = 2 * (x * y + w * z)
    out[:, 1, 1] = 1 - 2 * (x * x + z * z)
    out[:, 1, 2] = 2 * (y * z - w * x)
    out[:, 2, 0] = 2 * (x * z - w * y)
    out[:, 2, 1] = 2 * (y * z + w * x)
    out[:, 2, 2] = 1 - 2 * (x * x + y * y)
    return out


def _distances(p0: np.ndarray, d1: np.ndarray, q0: np.ndarray, d2: np.ndarray) -> np.ndarray:
    """Segment distances with the coordinates first: p0, q0 the start points and d1, d2 the
    segment vectors, shape (3, ...) (broadcast); returns shape (...)."""
    r = p0 - q0
    a = (d1 * d1).sum(0)
    e = (d2 * d2).sum(0)
    f = (d2 * r).sum(0)
    c = (d1 * r).sum(0)
    b = (d1 * d2).sum(0)
    denom = a * e - b * b
    with np.errstate(divide="ignore", invalid="ignore"):
        # closest point of the infinite lines, clamped to the first segment (s = 0 where the lines
        # are parallel or the first segment is a point)
        s = np.where(denom > _EPS * np.maximum(a * e, 1.0), (b * f - c * e) / denom, 0.0)
        s = np.clip(np.where(a > _EPS, s, 0.0), 0.0, 1.0)
        # the second segment's parameter for that s, clamped; then s again for the clamped u
        u = np.clip(np.where(e > _EPS, (b * s + f) / e, 0.0), 0.0, 1.0)
        s = np.where(a > _EPS, np.clip((b * u - c) / a, 0.0, 1.0), 0.0)
    diff = r + s * d1 - u * d2
    return np.sqrt((diff * diff).sum(0))


def segment_distances(p0: np.ndarray, p1: np.ndarray, q0: np.ndarray, q1: np.ndarray) -> np.ndarray:
    """Distance [m] between the segments [p0, p1] and [q0, q1], broadcast over leading axes.

    Args:
        p0, p1, q0, q1: end points [m], shape (..., 3).

    Returns:
        shape (...,): min over s, u ∈ [0, 1] of |p0 + s (p1 − p0) − q0 − u (q1 − q0)|.
    """
    p0, p1, q0, q1 = (np.moveaxis(np.asarray(v, dtype=float), -1, 0) for v in (p0, p1, q0, q1))
    return _distances(p0, p1 - p0, q0, q1 - q0)


def _clip_components(
    a: np.ndarray, b: np.ndarray, half: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Liang–Barsky clipping of a + s (b − a), s ∈ [0, 1], against |x_k| ≤ half_k, coordinates
    first (a, b: shape (3, ...), box frame; half: shape (3, ...)): the interval (s0, s1) inside
    the box; empty where s0 > s1."""
    s0 = np.zeros(np.broadcast_shapes(a.shape[1:], b.shape[1:], half.shape[1:]))
    s1 = np.ones_like(s0)
    with np.errstate(divide="ignore", invalid="ignore"):
        for k in range(3):
            ak, hk = a[k], half[k]
            dk = b[k] - ak
            parallel = np.abs(dk) <= 1e-300
            t_lo = (-hk - ak) / dk
            t_hi = (hk - ak) / dk
            s0 = np.maximum(s0, np.where(parallel, -np.inf, np.minimum(t_lo, t_hi)))
            s1 = np.minimum(s1, np.where(parallel, np.inf, np.maximum(t_lo, t_hi)))
            s1 = np.where(parallel & (np.abs(ak) > hk), -np.inf, s1)
    return s0, s1


def _clip_halfspaces(
    a: np.ndarray, b: np.ndarray, normals: np.ndarray, offsets: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Clipping of a + s (b − a), s ∈ [0, 1], against n_f · x ≤ d_f − THROUGH_TOL (the hull
    shrunk as the boxes are), coordinates first (a, b: shape (3, ...)): the interval (s0, s1);
    (0, 1) without faces."""
    s0 = np.zeros(np.broadcast_shapes(a.shape[1:], b.shape[1:]))
    s1 = np.ones_like(s0)
    with np.errstate(divide="ignore", invalid="ignore"):
        for n_f, d_f in zip(normals, offsets, strict=True):
            na = n_f[0] * a[0] + n_f[1] * a[1] + n_f[2] * a[2]
            nd = n_f[0] * (b[0] - a[0]) + n_f[1] * (b[1] - a[1]) + n_f[2] * (b[2] - a[2])
            room = (d_f - THROUGH_TOL) - na
            parallel = np.abs(nd) <= 1e-300
            t = room / nd
            s0 = np.where(~parallel & (nd < 0), np.maximum(s0, t), s0)
            s1 = np.where(~parallel & (nd > 0), np.minimum(s1, t), s1)
            s1 = np.where(parallel & (room < 0), -np.inf, s1)
    return s0, s1


def attachment_hull(attachments: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(normals (F, 3), offsets (F,)) of the convex hull n_f · x ≤ d_f of the attachment points
    [m], shape (m, 3).

    Attachments that lie in one plane (their spread across it below ``FLAT_HULL`` of their
    extent: a planar robot's, or a flat platform's) give the prism over their polygon: its side
    faces only. Attachments on one line or at one point give no faces (the boxes alone count).
    """
    from scipy.spatial import ConvexHull

    points = np.unique(np.asarray(attachments, dtype=float).reshape(-1, 3), axis=0)
    empty = np.zeros((0, 3)), np.zeros(0)
    if len(points) < 3:
        return empty
    centre = points.mean(axis=0)
    _, spread, axes = np.linalg.svd(points - centre)
    rank = int(np.sum(spread > FLAT_HULL * spread[0])) if spread[0] > 0 else 0
    if rank < 2 or len(points) <= rank:
        return empty
    basis = axes[:rank]  # (rank, 3): the directions the attachments span
    hull = ConvexHull((points - centre) @ basis.T)
    normals = hull.equations[:, :rank] @ basis  # unit: the basis is orthonormal
    offsets = -hull.equations[:, rank] + normals @ centre
    return normals, offsets


def _clip_interval(
    a_local: np.ndarray, b_local: np.ndarray, half: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """:func:`_clip_components` with the coordinates last (shape (..., 3))."""
    return _clip_components(
        np.moveaxis(a_local, -1, 0), np.moveaxis(b_local, -1, 0), np.moveaxis(half, -1, 0)
    )


def _to_box(points: np.ndarray, center: np.ndarray, rotation: np.ndarray) -> np.ndarray:
    """Points [m], shape (..., 3), in the frame of a box (centre (..., 3), rotation (..., 3, 3)
    whose columns are the box axes in the world)."""
    return np.einsum("...ji,...j->...i", rotation, points - center)


def segment_box_chords(
    a: np.ndarray, b: np.ndarray, center: np.ndarray, rotation: np.ndarray, half: np.ndarray
) -> np.ndarray:
    """Length [m] of the segment [a, b] inside the solid box (0 where they do not meet).

    Args:
        a, b: end points [m], shape (..., 3).
        center: box centre [m], shape (..., 3). rotation: box axes in the world, shape (..., 3, 3)
            (columns). half: half sizes [m], shape (..., 3).
    """
    la, lb = _to_box(a, center, rotation), _to_box(b, center, rotation)
    s0, s1 = _clip_interval(la, lb, np.broadcast_to(half, la.shape))
    length = np.sqrt(np.einsum("...i,...i->...", b - a, b - a))
    return np.maximum(s1 - s0, 0.0) * length


def _point_box_distances(p: np.ndarray, half: np.ndarray) -> np.ndarray:
    """Distance [m] from points in the box frame, shape (..., 3), to the solid box |x| ≤ half."""
    out = np.maximum(np.abs(p) - half, 0.0)
    return np.sqrt(np.einsum("...i,...i->...", out, out))


def _box_edges(half: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The 12 edges of the box |x| ≤ half (box frame): start and end points, shape (..., 12, 3)."""
    corners = np.array(
        [[sx, sy, sz] for sx in (-1.0, 1.0) for sy in (-1.0, 1.0) for sz in (-1.0, 1.0)]
    )
    pairs = [(i, j) for i, j in combinations(range(8), 2) if np.sum(corners[i] != corners[j]) == 1]
    start = np.array([corners[i] for i, _ in pairs])
    end = np.array([corners[j] for _, j in pairs])
    h = np.asarray(half)[..., None, :]
    return start * h, end * h


def segment_box_distances(
    a: np.ndarray, b: np.ndarray, center: np.ndarray, rotation: np.ndarray, half: np.ndarray
) -> np.ndarray:
    """Distance [m] from the segment [a, b] to the solid box (0 where they meet).

    Arguments as :func:`segment_box_chords`. Where the segment misses the box, the closest pair of
    points is an end point of the segment and the box, or a point of the segment and one of the
    box's edges (a segment closest to a face's interior is parallel to that face, and then as
    close at an end point or where it crosses the face's edge).
    """
    la, lb = _to_box(a, center, rotation), _to_box(b, center, rotation)
    h = np.broadcast_to(half, la.shape)
    s0, s1 = _clip_interval(la, lb, h)
    ends = np.minimum(_point_box_distances(la, h), _point_box_distances(lb, h))
    e0, e1 = _box_edges(h)
    edges = segment_distances(la[..., None, :], lb[..., None, :], e0, e1).min(axis=-1)
    return np.where(s0 <= s1, 0.0, np.minimum(ends, edges))


def _poses(positions: np.ndarray, rotations: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """N poses as C-contiguous float64: positions (N, 3), rotations (N, 3, 3) (one rotation
    broadcast to every pose)."""
    positions = np.ascontiguousarray(positions, dtype=float)
    shape = (len(positions), 3, 3)
    return positions, np.ascontiguousarray(np.broadcast_to(rotations, shape), dtype=float)


def interference_kernel() -> Any:
    """The numba kernel :func:`cablesim.workspace.interference_kernel.check_block` (compiled or
    loaded from numba's cache on its first call; it takes :meth:`InterferenceModel.kernel_arguments`
    then the poses and the outputs), ``None`` without numba."""
    try:
        from cablesim.workspace.interference_kernel import check_block
    except ImportError:
        return None
    return check_block


@dataclass
class InterferenceResult:
    """Interference of N poses."""

    pair_distance: np.ndarray
    """distance between the cables of each checked pair [m], shape (N, P)"""
    pair_hit: np.ndarray
    """bool, shape (N, P): the pair is closer than its cables' diameter"""
    through: np.ndarray
    """bool, shape (N, m): the cable passes through a box of the platform"""

    @property
    def any(self) -> np.ndarray:
        """bool, shape (N,): some pair touches or some cable passes through the platform."""
        return np.asarray(self.pair_hit.any(axis=1) | self.through.any(axis=1))


@dataclass(frozen=True)
class InterferenceModel:
    """What the interference check needs of a robot: anchors, attachments, platform boxes and
    cable diameters, read once from its model.

    Attachments and boxes are in the platform frame relative to ``platform_center``, so that a
    pose (position of ``platform_center``, rotation of the platform) places them.
    """

    cable_names: tuple[str, ...]
    anchors: np.ndarray
    """A_i, world [m], shape (m, 3)"""
    attachments: np.ndarray
    """b_i, platform frame relative to ``platform_center`` [m], shape (m, 3)"""
    diameter: np.ndarray
    """cable diameters [m], shape (m,): twice the tendon's ``width`` (MuJoCo's radius)"""
    pairs: np.ndarray
    """cable pairs checked against each other, shape (P, 2) (pairs sharing an end point left
    out)"""
    box_centers: np.ndarray
    """platform box centres, platform frame relative to ``platform_center`` [m], shape (B, 3)"""
    box_rotations: np.ndarray
    """box axes in the platform frame, shape (B, 3, 3)"""
    box_half: np.ndarray
    """box half sizes [m], shape (B, 3)"""
    box_names: tuple[str, ...] = ()
    hull_normals: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    """outward unit normals n_f of the faces of the attachments' convex hull, platform frame,
    shape (F, 3) (F = 0 where the attachments do not span a volume: the boxes alone count)"""
    hull_offsets: np.ndarray = field(default_factory=lambda: np.zeros(0))
    """d_f [m], shape (F,): the hull is n_f · x ≤ d_f (x relative to ``platform_center``)"""
    swivel_rows: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))
    """0-based cables that leave over a swivel pulley at their anchor, shape (k,): drawn from
    the pulley's exit point C_i"""
    swivel_frames: np.ndarray = field(default_factory=lambda: np.zeros((0, 3, 3)))
    """their pulley frames R_P (columns: the axes in the world, origin A_i), shape (k, 3, 3)"""
    swivel_radii: np.ndarray = field(default_factory=lambda: np.zeros(0))
    """their pulley radii r_p [m], shape (k,)"""

    @classmethod
    def from_robot(cls, robot: object) -> InterferenceModel:
        """Read the model of a :class:`~cablesim.robot.Robot` at its current state (the
        attachments and boxes are fixed in the platform frame, so any state gives the same
        numbers; the state is not changed)."""
        from cablesim.robot import Robot

        assert isinstance(robot, Robot)
        model, data = robot.model, robot.data
        m = robot.n_cables
        mujoco.mj_kinematics(model, data)
        center = data.site("platform_center").xpos.copy()
        # translational platforms report the identity orientation (the body may still turn on
        # its passive joint): their points are read in the world's orientation
        rot = (
            data.body("platform").xmat.reshape(3, 3).copy()
            if robot.task_kind.rotates
            else np.eye(3)
        )
        anchors = np.array([data.site(f"anchor_{i}").xpos for i in range(1, m + 1)])
        attach = np.array([data.site(f"attachment_{i}").xpos for i in range(1, m + 1)])
        attachments = (attach - center) @ rot
        diameter = np.array(
            [2.0 * float(model.tendon_width[model.tendon(n).id]) for n in robot.cable_names]
        )
        ends = np.concatenate([anchors, attach])  # (2m, 3): both ends of every cable
        gap = np.linalg.norm(ends[:, None, :] - ends[None, :, :], axis=2)
        pairs = [
            (i, j)
            for i, j in combinations(range(m), 2)
            if gap[np.ix_([i, i + m], [j, j + m])].min() > SHARED_POINT_TOL
        ]
        platform = model.body("platform").id
        centers, rotations, halves, names = [], [], [], []
        for g in range(model.ngeom):
            if int(model.geom_bodyid[g]) != platform:
                continue
            if int(model.geom_type[g]) != int(mujoco.mjtGeom.mjGEOM_BOX):
                continue
            gr = data.geom_xmat[g].reshape(3, 3)
            centers.append(rot.T @ (data.geom_xpos[g] - center))
            rotations.append(rot.T @ gr)
            halves.append(model.geom_size[g].copy())
            names.append(model.geom(g).name)
        normals, offsets = attachment_hull(attachments)
        rows, frames, radii = swivel_pulleys(model, m)
        return cls(
            cable_names=tuple(robot.cable_names),
            anchors=anchors,
            attachments=attachments,
            diameter=diameter,
            pairs=np.array(pairs, dtype=int).reshape(-1, 2),
            box_centers=np.array(centers).reshape(-1, 3),
            box_rotations=np.array(rotations).reshape(-1, 3, 3),
            box_half=np.array(halves).reshape(-1, 3),
            box_names=tuple(names),
            hull_normals=normals,
            hull_offsets=offsets,
            swivel_rows=rows,
            swivel_frames=frames,
            swivel_radii=radii,
        )

    def pair_names(self) -> list[str]:
        """ "cable_i/cable_j" of each checked pair."""
        return [f"{self.cable_names[i]}/{self.cable_names[j]}" for i, j in self.pairs]

    def attachment_points(self, positions: np.ndarray, rotations: np.ndarray) -> np.ndarray:
        """B_i in the world [m], shape (N, m, 3), for ``platform_center`` positions (N, 3) and
        platform rotations (N, 3, 3)."""
        return positions[:, None, :] + np.einsum("nij,mj->nmi", rotations, self.attachments)

    def start_points(self, attachments: np.ndarray) -> np.ndarray:
        """Where each cable's straight part starts [m], shape (N, m, 3), for the attachments B_i
        in the world [m], shape (N, m, 3): A_i, or the exit point C_i of a swivel pulley."""
        start = np.array(np.broadcast_to(self.anchors, attachments.shape))
        rows = self.swivel_rows
        if len(rows):
            start[:, rows], _ = swivel_exits(
                self.anchors[rows], self.swivel_frames, self.swivel_radii, attachments[:, rows]
            )
        return start

    def kernel_arguments(self) -> tuple[Any, ...]:
        """The model as :func:`cablesim.workspace.interference_kernel.check_block` takes it, the
        arguments before the poses (every kernel that runs the interference test passes these):

        ``(anchors, radii, frames, attachments, pairs, box_centers, box_rotations, box_half,
        hull_normals, hull_offsets, through_tol)``: A_i in the world [m] (m, 3); the swivel
        pulleys one row per cable, r_p [m] (m,) (0: no pulley) and R_P (m, 3, 3) (the identity
        there); b_i in the platform frame relative to ``platform_center`` [m] (m, 3); the checked
        pairs, int64 (P, 2); the platform boxes' centres [m] (B, 3), axes (B, 3, 3) and half
        sizes [m] (B, 3); the attachments' hull, normals (F, 3) and offsets [m] (F,); and
        :data:`THROUGH_TOL` [m] (float). The arrays are C-contiguous float64 (the pairs int64),
        copies where the fields are not.
        """

        def c(a: np.ndarray) -> np.ndarray:
            return np.ascontiguousarray(a, dtype=float)

        radii, frames = per_cable(
            len(self.anchors), self.swivel_rows, self.swivel_frames, self.swivel_radii
        )
        return (
            c(self.anchors),
            radii,
            frames,
            c(self.attachments),
            np.ascontiguousarray(self.pairs, dtype=np.int64),
            c(self.box_centers),
            c(self.box_rotations),
            c(self.box_half),
            c(self.hull_normals),
            c(self.hull_offsets),
            float(THROUGH_TOL),
        )

    def block_arguments(self, positions: np.ndarray, rotations: np.ndarray) -> tuple[Any, ...]:
        """Every argument of :func:`cablesim.workspace.interference_kernel.check_block` for N
        poses, in its order: :meth:`kernel_arguments`, the ``platform_center`` positions [m]
        (N, 3) and platform rotations (N, 3, 3) (C-contiguous float64; rotations of shape
        (3, 3) or (1, 3, 3) hold for every pose), then the outputs it fills: the pair distances
        [m] (N, P) and whether each cable passes through the platform, bool (N, m). The types,
        and so the kernel's machine code, are the same for every N."""
        positions, rotations = _poses(positions, rotations)
        n = len(positions)
        distances = np.empty((n, len(self.pairs)))
        through = np.empty((n, len(self.anchors)), dtype=np.bool_)
        return (*self.kernel_arguments(), positions, rotations, distances, through)

    def contact_distances(self) -> np.ndarray:
        """The distance [m] below which the two cables of each checked pair touch, shape (P,):
        the sum of their radii (half the sum of their diameters)."""
        i, j = self.pairs[:, 0], self.pairs[:, 1]
        return np.ascontiguousarray(0.5 * (self.diameter[i] + self.diameter[j]), dtype=float)

    def check(
        self, positions: np.ndarray, rotations: np.ndarray, method: str = "auto"
    ) -> InterferenceResult:
        """Interference at N poses: ``platform_center`` positions [m], shape (N, 3); platform
        rotations, shape (N, 3, 3).

        ``method``: "numba" (:mod:`cablesim.workspace.interference_kernel`, ~0.3 µs a pose),
        "numpy" (the reference, vectorised over the poses), or "auto" (numba where it imports).
        """
        if method not in ("auto", "numba", "numpy"):
            raise ValueError(f"method must be 'auto', 'numba' or 'numpy', got {method!r}")
        if method != "numpy":
            kernel = interference_kernel()
            if kernel is not None:
                arguments = self.block_arguments(positions, rotations)
                kernel(*arguments)
                dist, through = arguments[-2:]
                return InterferenceResult(dist, dist < self.contact_distances(), through)
            if method == "numba":
                raise RuntimeError("numba is not available for the interference kernel")
        positions, rotations = _poses(positions, rotations)
        n, m = positions.shape[0], len(self.anchors)
        # coordinates first, (3, N, m): the start points (A_i, or C_i of a swivel pulley), the
        # attachments and the cable vectors
        att = self.attachments.T
        b = np.empty((3, n, m))
        for k in range(3):
            b[k] = positions[:, k, None] + (
                rotations[:, k, 0, None] * att[0]
                + rotations[:, k, 1, None] * att[1]
                + rotations[:, k, 2, None] * att[2]
            )
        anchors = np.moveaxis(self.start_points(np.moveaxis(b, 0, -1)), -1, 0)
        cable = b - anchors
        i, j = self.pairs[:, 0], self.pairs[:, 1]
        if len(self.pairs):
            dist = _distances(anchors[:, :, i], cable[:, :, i], anchors[:, :, j], cable[:, :, j])
            hit = dist < self.contact_distances()
        else:
            dist = np.zeros((n, 0))
            hit = np.zeros((n, 0), dtype=bool)
        through = np.zeros((n, m), dtype=bool)
        length = np.sqrt((cable * cable).sum(0))
        # the attachments' hull in the platform frame, the anchors there: Σ_j R_jk (A_j − x_j)
        ap = np.einsum("njk,jnm->knm", rotations, anchors - positions.T[:, :, None])
        h0, h1 = _clip_halfspaces(ap, att[:, None, :], self.hull_normals, self.hull_offsets)
        for c, r, h in zip(self.box_centers, self.box_rotations, self.box_half, strict=True):
            rot = rotations @ r  # box axes in the world, (N, 3, 3)
            center = positions + rotations @ c  # (N, 3)
            # anchors and attachments in the box frame: x_k = Σ_j rot[j, k] (p_j − c_j)
            la = np.zeros((3, n, m))
            lb = np.zeros((3, n, m))
            for k in range(3):
                for jj in range(3):
                    w = rot[:, jj, k, None]
                    la[k] += w * (anchors[jj] - center[:, jj, None])
                    lb[k] += w * (b[jj] - center[:, jj, None])
            shrunk = np.maximum(h - THROUGH_TOL, 0.0)[:, None, None]
            s0, s1 = _clip_components(la, lb, shrunk)
            s0, s1 = np.maximum(s0, h0), np.minimum(s1, h1)
            through |= np.maximum(s1 - s0, 0.0) * length > THROUGH_TOL
        return InterferenceResult(dist, hit, through)


def interference_free_map(robot: Any, result: Any) -> np.ndarray:
    """Interference-free poses of a workspace grid, bool shape (S, P) like ``result.feasible``.

    Args:
        robot: the robot (name, path or :class:`~cablesim.robot.Robot`) the workspace was
            computed for.
        result: a :class:`~cablesim.workspace.WorkspaceResult` (its points and orientation
            slices).
    """
    from cablesim.robot import Robot
    from cablesim.workspace.geometry import WorkspaceGeometry

    if not isinstance(robot, Robot):
        robot = Robot.load(robot, {"cable_inertia": False})
    geometry = WorkspaceGeometry.from_robot(robot)
    model = InterferenceModel.from_robot(robot)
    points = np.asarray(result.points, dtype=float)
    positions = np.zeros((len(points), 3))
    positions[:, : points.shape[1]] = points
    if points.shape[1] == 2:
        positions[:, 2] = robot.data.site("platform_center").xpos[2]
    free = np.empty((len(result.orientations), len(points)), dtype=bool)
    for s, rpy in enumerate(result.orientations):
        rotation = (
            geometry.platform_rotation(np.asarray(rpy, dtype=float))
            if robot.task_kind.rotates
            else np.eye(3)
        )
        rotations = np.broadcast_to(rotation, (len(points), 3, 3))
        free[s] = ~model.check(positions, rotations).any
    return free


def save_interference_map(path: Any, result: Any, free: np.ndarray) -> Any:
    """Write the map to an ``.npz`` file: ``points``, ``orientations``, ``interference_free``
    (S, P) and ``feasible`` (S, P, the wrench-feasible set of the same grid)."""
    from pathlib import Path

    path = Path(path)
    np.savez_compressed(
        path,
        robot=np.array(result.robot),
        points=result.points,
        orientations=result.orientations,
        interference_free=free,
        feasible=result.feasible,
    )
    return path
