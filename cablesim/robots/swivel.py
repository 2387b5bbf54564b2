"""Swivel pulleys: the closed-form cable path (as WireX, CASPR and cdpyr model it).

A swivel pulley guides cable i from the winch into the workspace. Its frame P has the origin at the
entry point A_i and the z axis along the swivel axis, the direction in which the cable runs into
the pulley at A_i. The wheel (radius r_p) turns about that axis; at swivel angle γ (from P's x
axis) its plane holds the z axis and the direction (cos γ, sin γ, 0), and its centre is
M = r_p (cos γ, sin γ, 0). The cable meets the wheel tangentially at A_i, wraps it by β and
leaves it at the exit point C along a free straight segment of length l_f to the attachment B_i.

With b = B_i in P (b = R_Pᵀ (B_i − A_i)):

- γ = atan2(b_y, b_x): the wheel turns into the plane of the axis and B_i;
- in the wheel plane, u = √(b_x² + b_y²) − r_p and w = b_z are B_i's coordinates about M,
  D² = u² + w², l_f = √(D² − r_p²);
- sin β = (w r_p + u l_f)/D², cos β = (w l_f − u r_p)/D² (the tangency of C, the wrap angle
  taken in [0, 2π));
- l = r_p β + l_f, and C = M + r_p (−cos β ê + sin β ẑ) with ê = (cos γ, sin γ, 0).

(Derivation: C = M + r_p(−cos β ê + sin β ẑ) is the point reached after wrapping β from A_i, where
the cable runs along ẑ; the free segment B_i − C must be tangent there, i.e. perpendicular to the
radius and along (sin β ê + cos β ẑ), which gives two linear equations in (sin β, cos β).)

In MuJoCo (:mod:`cablesim.robots.build`) the pulley is a body at A_i oriented as the pulley
frame, carrying a wrap cylinder of radius r_p centred at M; the tendon runs from a point on the
swivel axis upstream of A_i, over the cylinder (a side site beyond the wheel, on the downstream
side, picks the wrap side), to B_i. Because the upstream point lies on the wheel's tangent line
through A_i, MuJoCo's tangent point is A_i itself, so the tendon is the closed form's path exactly
plus the constant upstream segment.

Why the swivel is kinematic (a mocap body turned by :class:`SwivelHook`) and not a free hinge:
MuJoCo wraps a tendon on a cylinder along a geodesic, which may slide along the wheel's axis, so
turning the wheel out of the plane of B_i *shortens* the path — γ is a maximum of the wrapped
length over the swivel angle, and a passive hinge under tension turns away from it. A real
pulley's groove holds the cable in the wheel plane; the kinematic swivel imposes exactly that, and
neglects the swivel's own inertia, as the closed-form kinematics do.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    import mujoco

__all__ = [
    "SwivelHook",
    "SwivelLengths",
    "SwivelPath",
    "per_cable",
    "pulley_coordinates",
    "pulley_frame",
    "swivel_exit",
    "swivel_exits",
    "swivel_path",
    "swivel_pulleys",
    "swivel_rotation",
    "wheel_closed_form",
]


@dataclass(frozen=True)
class SwivelPath:
    """The closed-form path of a cable over a swivel pulley."""

    gamma: float
    """swivel angle γ [rad] about the pulley frame's z axis, from its x axis"""
    beta: float
    """wrap angle β [rad], in [0, 2π)"""
    free_length: float
    """l_f [m]: the straight segment C → B"""
    length: float
    """l = r_p β + l_f [m]: the cable from A to B"""
    exit_point: np.ndarray
    """C in the world frame [m], shape (3,)"""
    wheel_centre: np.ndarray
    """M in the world frame [m], shape (3,)"""


def pulley_frame(axis: np.ndarray, reference: np.ndarray | None = None) -> np.ndarray:
    """Rotation R_P (columns: the pulley frame's x, y, z axes in the world), shape (3, 3).

    Args:
        axis: the swivel axis (z of the frame), shape (3,), any length.
        reference: the frame's x axis, perpendicular to ``axis``; default the world axis least
            aligned with ``axis``, made perpendicular to it.
    """
    z = np.asarray(axis, dtype=float)
    z = z / np.linalg.norm(z)
    if reference is None:
        e = np.zeros(3)
        e[int(np.argmin(np.abs(z)))] = 1.0
    else:
        e = np.asarray(reference, dtype=float)
    x = e - (e @ z) * z
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    return np.column_stack([x, y, z])


def wheel_closed_form(
    bx: Any, by: Any, bz: Any, radius: Any
) -> tuple[Any, Any, Any, Any, Any, Any, Any]:
    """The closed form (module docstring) on B = (b_x, b_y, b_z) in the pulley frame [m] and
    the wheel's radius r_p [m]: (γ [rad], β [rad] in [0, 2π), l_f [m], D² [m²], and the exit
    point C's coordinates (c_x, c_y, c_z) [m] in the pulley frame).

    Element-wise arithmetic only, so one law serves numpy arrays of any (broadcast) shape and
    numba, which compiles this same function for its kernels
    (:mod:`cablesim.workspace.interference_kernel`). l_f is NaN where B lies within the wheel's
    circle (D ≤ r_p: no tangent); numpy then warns unless the caller silences ``invalid``.
    r_p = 0 is the straight cable: C = A, l_f = |b|.
    """
    gamma = np.arctan2(by, bx)
    u = np.hypot(bx, by) - radius
    d2 = u * u + bz * bz
    free = np.sqrt(d2 - radius * radius)
    sin_b = (bz * radius + u * free) / d2
    cos_b = (bz * free - u * radius) / d2
    beta = np.arctan2(sin_b, cos_b) % (2.0 * np.pi)
    # C = M + r_p (−cos β ê + sin β ẑ), M = r_p ê, ê = (cos γ, sin γ, 0)
    arm = radius * (1.0 - np.cos(beta))
    return gamma, beta, free, d2, arm * np.cos(gamma), arm * np.sin(gamma), radius * np.sin(beta)


def pulley_coordinates(
    anchors: np.ndarray, frames: np.ndarray, i: int, point: np.ndarray
) -> tuple[float, float, float]:
    """b = R_Pᵀ (B − A_i) [m]: the world point ``point`` B (3,) in pulley i's frame
    (``anchors`` A (k, 3) [m], the frames' origins; ``frames`` R_P (k, 3, 3)). Scalar
    arithmetic on arrays: Python calls it as it is, numba compiles it for the kernels
    (:mod:`cablesim.compiled.swivel`)."""
    f = frames[i]
    d0 = point[0] - anchors[i, 0]
    d1 = point[1] - anchors[i, 1]
    d2 = point[2] - anchors[i, 2]
    return (
        f[0, 0] * d0 + f[1, 0] * d1 + f[2, 0] * d2,
        f[0, 1] * d0 + f[1, 1] * d1 + f[2, 1] * d2,
        f[0, 2] * d0 + f[1, 2] * d1 + f[2, 2] * d2,
    )


def swivel_rotation(frames: np.ndarray, i: int, gamma: float, rot: np.ndarray) -> None:
    """``rot`` (9,) ← R_P R_z(γ), row major: pulley i's swivel body turned by ``gamma`` [rad]
    about its axis (``frames`` R_P (k, 3, 3))."""
    f = frames[i]
    c = math.cos(gamma)
    sn = math.sin(gamma)
    for a in range(3):
        fa0, fa1 = f[a, 0], f[a, 1]
        rot[3 * a] = fa0 * c + fa1 * sn
        rot[3 * a + 1] = fa1 * c - fa0 * sn
        rot[3 * a + 2] = f[a, 2]


def swivel_exit(
    anchors: np.ndarray,
    frames: np.ndarray,
    radii: np.ndarray,
    i: int,
    point: np.ndarray,
    out: np.ndarray,
) -> float:
    """The exit point C_i [m] (world) of cable i's swivel pulley into ``out`` (3,), for its
    attachment ``point`` B_i [m] (3,); returns the wrapped length r_p β + l_f [m]. ``anchors``
    A (m, 3) [m], ``frames`` R_P (m, 3, 3), ``radii`` r_p (m,) [m].

    One cable, scalar arithmetic on arrays: the platform model
    (:func:`cablesim.bridges.spatial_platform.swivel_geometry`) calls it as it is, numba
    compiles it for the kernels (:mod:`cablesim.compiled.swivel`)."""
    bx, by, bz = pulley_coordinates(anchors, frames, i, point)
    _, beta, free, _, c0, c1, c2 = wheel_closed_form(bx, by, bz, radii[i])
    f = frames[i]
    for k in range(3):
        out[k] = anchors[i, k] + f[k, 0] * c0 + f[k, 1] * c1 + f[k, 2] * c2
    return float(radii[i] * beta + free)


def _wheel(b: np.ndarray, radius: np.ndarray) -> tuple[np.ndarray, ...]:
    """:func:`wheel_closed_form` on b shape (..., 3), radius r_p (...,) [m]: (γ, β, l_f, D²,
    wheel centre M, exit point C), the points in the pulley frame, shape (..., 3); NaN where B
    lies within the wheel's circle (D ≤ r_p)."""
    with np.errstate(invalid="ignore"):
        gamma, beta, free, d2, cx, cy, cz = wheel_closed_form(
            b[..., 0], b[..., 1], b[..., 2], radius
        )
    r = np.asarray(radius)[..., None]
    centre = r * np.stack([np.cos(gamma), np.sin(gamma), np.zeros_like(gamma)], axis=-1)
    exit_local = np.stack([cx, cy, cz], axis=-1)
    return gamma, beta, free, d2, centre, exit_local


def swivel_path(
    anchor: np.ndarray, frame: np.ndarray, radius: float, attachment: np.ndarray
) -> SwivelPath:
    """The closed-form path from the pulley entry ``anchor`` A [m], shape (3,), over a wheel of
    ``radius`` r_p [m] in the pulley frame ``frame`` (R_P, shape (3, 3)), to ``attachment`` B [m],
    shape (3,) (world).

    Raises:
        ValueError: B lies inside the wheel's circle (no tangent exists).
    """
    a = np.asarray(anchor, dtype=float)
    b = frame.T @ (np.asarray(attachment, dtype=float) - a)
    gamma, beta, free, d2, centre, exit_local = _wheel(b, np.asarray(float(radius)))
    if not d2 > radius * radius:
        raise ValueError(
            f"the attachment lies within the pulley wheel (distance {np.sqrt(d2):.4g} m from "
            f"its centre, radius {radius} m)"
        )
    return SwivelPath(
        gamma=float(gamma),
        beta=float(beta),
        free_length=float(free),
        length=radius * float(beta) + float(free),
        exit_point=a + frame @ exit_local,
        wheel_centre=a + frame @ centre,
    )


def swivel_exits(
    anchors: np.ndarray, frames: np.ndarray, radii: np.ndarray, attachments: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """:func:`swivel_path`'s exit points and lengths for many cables and poses at once.

    Args:
        anchors: A_k [m], shape (k, 3). frames: R_P of each pulley, shape (k, 3, 3).
        radii: r_p [m], shape (k,). attachments: B [m] in the world, shape (..., k, 3).

    Returns:
        (C [m], shape (..., k, 3), in the world; l = r_p β + l_f [m], shape (..., k)); NaN where
        B lies within its wheel's circle.
    """
    b = np.einsum("kji,...kj->...ki", frames, attachments - anchors)
    _, beta, free, _, _, exit_local = _wheel(b, np.broadcast_to(radii, b.shape[:-1]))
    exits = anchors + np.einsum("kij,...kj->...ki", frames, exit_local)
    return exits, radii * beta + free


def swivel_pulleys(model: Any, n_cables: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The swivel pulleys of a built robot's ``mujoco.MjModel`` (bodies ``swivel_<i>`` with the
    wheel geom ``pulley_<i>``): (0-based cable rows, shape (k,) int; their pulley frames R_P,
    columns the axes in the world, shape (k, 3, 3); their radii r_p [m], shape (k,)), empty
    for a robot without swivels. The frame's origin is the cable's anchor A_i."""
    import mujoco

    rows, frames, radii = [], [], []
    for i in range(1, n_cables + 1):
        body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, f"swivel_{i}")
        if body < 0:
            continue
        rot = np.zeros(9)
        mujoco.mju_quat2Mat(rot, model.body_quat[body])
        rows.append(i - 1)
        frames.append(rot.reshape(3, 3))
        radii.append(float(model.geom(f"pulley_{i}").size[0]))
    return (
        np.array(rows, dtype=int),
        np.array(frames, dtype=float).reshape(-1, 3, 3),
        np.array(radii, dtype=float),
    )


def per_cable(
    n_cables: int, rows: np.ndarray, frames: np.ndarray, radii: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """The swivels of :func:`swivel_pulleys` as kernels take them, one row per cable: (r_p [m],
    shape (m,), 0 for a cable without a swivel; R_P, shape (m, 3, 3), the identity there)."""
    all_radii = np.zeros(n_cables)
    all_frames = np.tile(np.eye(3), (n_cables, 1, 1))
    all_radii[rows] = radii
    all_frames[rows] = frames
    return all_radii, all_frames


@dataclass(frozen=True)
class SwivelLengths:
    """Writes the wrapped length l = r_p β + l_f of each swivel cable into a length vector.

    The tendon of such a cable starts on the swivel axis upstream of A_i (a spool or a fixed entry
    site) and runs straight along the axis to A_i, so l = tendon length − |first site − A_i|.
    """

    rows: np.ndarray
    """0-based cable indices with a swivel pulley"""
    tendons: np.ndarray
    """their tendon ids"""
    first_sites: np.ndarray
    """the first site of each tendon's path"""
    anchors: np.ndarray
    """the ``anchor_<i>`` sites"""

    def __call__(self, data: object, lengths: np.ndarray) -> None:
        """Overwrite ``lengths`` [m], shape (m,), at :attr:`rows` from ``data``'s tendons."""
        xpos = data.site_xpos  # type: ignore[attr-defined]
        upstream = np.linalg.norm(xpos[self.first_sites] - xpos[self.anchors], axis=1)
        lengths[self.rows] = data.ten_length[self.tendons] - upstream  # type: ignore[attr-defined]


class SwivelHook:
    """Turns every swivel pulley of a built robot to its closed-form angle γ before each step.

    The swivels are mocap bodies ``swivel_<i>`` (kinematic: their inertia is neglected, as in the
    closed-form kinematics): the hook computes B_i from the current ``qpos``
    (``mj_kinematics``), γ_i = atan2(b_y, b_x) in the pulley frame, and writes the body's
    orientation R_P R_z(γ_i). Within one physics step γ is then held; because ∂l/∂γ = 0 at γ the
    lengths and the tendon Jacobian are exact there and the hold costs O(Δγ²) per step.

    Use :meth:`from_model`, which finds the swivels by name (None when the model has none).
    """

    def __init__(
        self,
        mocap_ids: np.ndarray,
        attachment_sites: np.ndarray,
        anchors: np.ndarray,
        frames: np.ndarray,
    ) -> None:
        self.mocap_ids = mocap_ids
        self.attachment_sites = attachment_sites
        self.anchors = anchors
        self.frames = frames
        self._quat = np.zeros(4)
        self._rot = np.zeros(9)

    @classmethod
    def from_model(cls, model: mujoco.MjModel) -> SwivelHook | None:
        """The hook for ``model``, or None without swivel pulleys."""
        import mujoco

        mocap, sites, anchors, frames = [], [], [], []
        i = 1
        while True:
            tid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_TENDON, f"cable_{i}")
            if tid < 0:
                break
            body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, f"swivel_{i}")
            if body >= 0 and model.body_mocapid[body] >= 0:
                mocap.append(int(model.body_mocapid[body]))
                sites.append(mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, f"attachment_{i}"))
                anchors.append(np.array(model.body_pos[body]))
                rot = np.zeros(9)
                mujoco.mju_quat2Mat(rot, model.body_quat[body])
                frames.append(rot.reshape(3, 3))
            i += 1
        if not mocap:
            return None
        return cls(np.array(mocap), np.array(sites), np.array(anchors), np.array(frames))

    def length_reader(self, model: object, tendon_ids: np.ndarray) -> SwivelLengths:
        """The reader of the wrapped lengths of the cables (tendon ids ``tendon_ids``, 0-based
        cable order) that run over a swivel pulley."""
        import mujoco

        rows, first, anchor = [], [], []
        for k, tid in enumerate(np.asarray(tendon_ids, dtype=int)):
            body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, f"swivel_{k + 1}")
            if body < 0:
                continue
            adr = int(model.tendon_adr[tid])  # type: ignore[attr-defined]
            rows.append(k)
            first.append(int(model.wrap_objid[adr]))  # type: ignore[attr-defined]
            anchor.append(mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, f"anchor_{k + 1}"))
        return SwivelLengths(
            np.array(rows),
            np.asarray(tendon_ids, dtype=int)[rows],
            np.array(first),
            np.array(anchor),
        )

    def angles(self, data: object) -> np.ndarray:
        """γ_i [rad] of the current kinematics (``data.site_xpos``), shape (k,)."""
        xpos = data.site_xpos  # type: ignore[attr-defined]
        gamma = np.empty(len(self.mocap_ids))
        for k, site in enumerate(self.attachment_sites):
            bx, by, _ = pulley_coordinates(self.anchors, self.frames, k, xpos[site])
            gamma[k] = math.atan2(by, bx)
        return gamma

    def apply(self, model: object, data: object) -> None:
        """Set each swivel's orientation from the current ``qpos``."""
        import mujoco

        mujoco.mj_kinematics(model, data)
        for k, gamma in enumerate(self.angles(data)):
            swivel_rotation(self.frames, k, float(gamma), self._rot)
            mujoco.mju_mat2Quat(self._quat, self._rot)
            data.mocap_quat[self.mocap_ids[k]] = self._quat  # type: ignore[attr-defined]
