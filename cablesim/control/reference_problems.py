"""Tension-distribution problems whose solution is known by hand, built from cable geometry.

Geometry: cable i runs from the platform attachment B_i = p + R b_i to the frame anchor A_i. Its
length is L_i = |A_i − B_i| and its unit vector û_i = (A_i − B_i)/L_i points from the platform to
the frame (the direction a taut cable pulls). The structure matrix has the columns
[û_i; (R b_i) × û_i] — rotate b first, then cross — and equals −Jᵀ where L̇ = J [v; ω]
(v: velocity of p, ω: angular velocity, both in the world frame).

The symmetric layouts make W Wᵀ diagonal and W 1 = 0 (every reflection of the layout maps a cable
to another one, and each wrench component is odd under some reflection), so the QP optimum with
no active bound is t = t_ref + Wᵀ (W Wᵀ)⁻¹ w in closed form; the active-bound cases are solved by
hand from the KKT conditions (derivations in each function's docstring).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from cablesim.control.tension_problem import pulley_torque_map

__all__ = [
    "ReferenceLP",
    "ReferenceQP",
    "cable_lengths",
    "lp_problems",
    "planar_structure_matrix",
    "point_structure_matrix",
    "qp_problems",
    "spatial_structure_matrix",
]

T_MIN = 10.0
"""lower tension bound of the reference problems [N]"""
T_MAX = 100.0
"""upper tension bound of the reference problems [N]"""
T_MID = 0.5 * (T_MIN + T_MAX)


def cable_lengths(
    anchors: np.ndarray, attachments: np.ndarray, position: np.ndarray, rotation: np.ndarray
) -> np.ndarray:
    """L_i = |A_i − p − R b_i| [m], shape (m,).

    Args:
        anchors: A_i in the world frame [m], shape (m, 3).
        attachments: b_i in the platform frame [m], shape (m, 3).
        position: p [m], shape (3,). rotation: R, shape (3, 3).
    """
    return np.linalg.norm(anchors - position - attachments @ rotation.T, axis=1)


def spatial_structure_matrix(
    anchors: np.ndarray, attachments: np.ndarray, position: np.ndarray, rotation: np.ndarray
) -> np.ndarray:
    """W, shape (6, m): columns [û_i; (R b_i) × û_i], wrench about p in the world frame.

    Args as :func:`cable_lengths`.
    """
    rb = attachments @ rotation.T
    d = anchors - position - rb
    u = d / np.linalg.norm(d, axis=1, keepdims=True)
    return np.vstack([u.T, np.cross(rb, u).T])


def planar_structure_matrix(
    anchors: np.ndarray, attachments: np.ndarray, pose: np.ndarray
) -> np.ndarray:
    """W, shape (3, m), of a planar platform at pose (x [m], y [m], φ [rad]).

    Rows: force x, force y, moment about z. ``anchors`` and ``attachments`` have shape (m, 2).
    """
    x, y, phi = pose
    c, s = np.cos(phi), np.sin(phi)
    rotation = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    W = spatial_structure_matrix(
        _lift(anchors), _lift(attachments), np.array([x, y, 0.0]), rotation
    )
    return W[[0, 1, 5]]


def point_structure_matrix(anchors: np.ndarray, position: np.ndarray) -> np.ndarray:
    """W, shape (d, m), of a point platform (d = 2 or 3): the columns are the unit vectors û_i."""
    d = np.asarray(anchors, dtype=float) - np.asarray(position, dtype=float)
    return (d / np.linalg.norm(d, axis=1, keepdims=True)).T


def _lift(points: np.ndarray) -> np.ndarray:
    points = np.asarray(points, dtype=float)
    return np.hstack([points, np.zeros((len(points), 1))])


# --- layouts -----------------------------------------------------------------------------------

#: square frame of half-side 1 m; anchors numbered counter-clockwise from (+1, +1)
SQUARE_ANCHORS = np.array([[1.0, 1.0], [-1.0, 1.0], [-1.0, -1.0], [1.0, -1.0]])
#: rectangular platform attachments (±0.2, ±0.1) m, each in its anchor's quadrant
PLANAR_ATTACHMENTS = np.array([[0.2, 0.1], [-0.2, 0.1], [-0.2, -0.1], [0.2, -0.1]])
_SIGNS = np.array([[sx, sy, sz] for sz in (1.0, -1.0) for sy in (1.0, -1.0) for sx in (1.0, -1.0)])
#: paper 002's frame: anchors at the corners of the box of half-dimensions (1, 1.5, 2) m
SPATIAL_ANCHORS = _SIGNS * np.array([1.0, 1.5, 2.0])
#: paper 002's cube platform of half-size 0.1 m; cable i joins same-octant corners
SPATIAL_ATTACHMENTS = _SIGNS * 0.1


@dataclass
class ReferenceQP:
    """min ½‖t − t_ref‖² s.t. W t = w, t_min ≤ t ≤ t_max, with its solution known by hand."""

    name: str
    W: np.ndarray
    """structure matrix, shape (n, m)"""
    w: np.ndarray
    """wrench [N, N·m], shape (n,)"""
    t_ref: np.ndarray
    """target tensions [N], shape (m,)"""
    expected: np.ndarray
    """optimal tensions [N], shape (m,); for an infeasible case, the least-violation tensions"""
    feasible: bool = True
    expected_residual: float = 0.0
    """min ‖W t − w‖ over the bounds [N, N·m] (zero when feasible)"""
    active_lower: list[int] = field(default_factory=list)
    """0-based cables at t_min at the optimum"""
    active_upper: list[int] = field(default_factory=list)
    t_min: float = T_MIN
    t_max: float = T_MAX


@dataclass
class ReferenceLP:
    """min cᵀx s.t. W (T x + t0) = w, t_min ≤ T x + t0 ≤ t_max, x_min ≤ x ≤ x_max, by hand."""

    name: str
    W: np.ndarray
    w: np.ndarray
    cost: np.ndarray
    expected_x: np.ndarray | None
    """optimal decision variable (None when infeasible)"""
    t_min: float = 0.0
    t_max: float = np.inf
    tension_map: tuple[np.ndarray, np.ndarray] | None = None
    x_min: float = -np.inf
    x_max: float = np.inf

    @property
    def feasible(self) -> bool:
        return self.expected_x is not None


def _one_dof() -> list[ReferenceQP]:
    """A point between two anchors at x = ∓1: W = [−1, 1], the wrench is −t1 + t2 = w.

    Free optimum t = t_ref ∓ w/2. With t_ref = 20, w = 30 it gives t1 = 5 < t_min, so t1 = t_min
    and t2 = t_min + w = 40; KKT: t − t_ref = Wᵀλ + μ e_1 gives λ = 20 and μ = 10 > 0. The largest
    reachable w is t_max − t_min = 90: w = 95 misses it by 5, at (t_min, t_max).
    """
    W = point_structure_matrix(np.array([[-1.0], [1.0]]), np.zeros(1))
    mid = np.full(2, T_MID)
    return [
        ReferenceQP("one_dof_free", W, np.array([20.0]), mid, mid + np.array([-10.0, 10.0])),
        ReferenceQP(
            "one_dof_active",
            W,
            np.array([30.0]),
            np.full(2, 20.0),
            np.array([T_MIN, T_MIN + 30.0]),
            active_lower=[0],
        ),
        ReferenceQP(
            "one_dof_infeasible",
            W,
            np.array([95.0]),
            mid,
            np.array([T_MIN, T_MAX]),
            feasible=False,
            expected_residual=5.0,
            active_lower=[0],
            active_upper=[1],
        ),
    ]


def _square() -> list[ReferenceQP]:
    """A point mass at the centre of the square frame: û_i = A_i/|A_i|, W Wᵀ = 2 I, W 1 = 0.

    Free optimum t_i = t_ref + û_i·w/2. A pull f along d = −û_1 moves only cables 1 and 3
    (û_2, û_4 ⟂ d): t_1 = t_ref − f/2, t_3 = t_ref + f/2. With t_ref = 30, f = 50, t_1 = 5 < t_min;
    KKT with t_1 = t_min: cables 2, 4 stay at t_ref, t_3 = f + t_min, the multiplier of t_1 ≥ t_min
    is f − 2 (t_ref − t_min) = 10 > 0. The reachable d·w is at most t_max − t_min = 90 (t_1 = t_min,
    t_3 = t_max, any t_2 = t_4): f = 95 misses by 5, and the tensions closest to t_ref = 55 among
    the least-violation ones keep t_2 = t_4 = 55.
    """
    W = point_structure_matrix(SQUARE_ANCHORS, np.zeros(2))
    u = W.T
    mid = np.full(4, T_MID)
    w_free = np.array([12.0, -5.0])
    d = -u[0]
    return [
        ReferenceQP("square_free", W, w_free, mid, mid + u @ w_free / 2.0),
        ReferenceQP(
            "square_active",
            W,
            50.0 * d,
            np.full(4, 30.0),
            np.array([T_MIN, 30.0, T_MIN + 50.0, 30.0]),
            active_lower=[0],
        ),
        ReferenceQP(
            "square_infeasible",
            W,
            95.0 * d,
            mid,
            np.array([T_MIN, T_MID, T_MAX, T_MID]),
            feasible=False,
            expected_residual=5.0,
            active_lower=[0],
            active_upper=[2],
        ),
    ]


def _planar() -> list[ReferenceQP]:
    """The planar (x, y, φ) platform at the centre, mirror-symmetric about both axes.

    With c = (u_x, u_y, m) the column of cable 1, the rows of W are c_k h_k with the orthogonal
    sign vectors h_x = (1, −1, −1, 1), h_y = (1, 1, −1, −1), h_φ = (1, −1, 1, −1), so
    t = t_ref + Σ_k h_k w_k / (4 c_k).
    """
    W = planar_structure_matrix(SQUARE_ANCHORS, PLANAR_ATTACHMENTS, np.zeros(3))
    c = W[:, 0]
    h = np.array([[1, -1, -1, 1], [1, 1, -1, -1], [1, -1, 1, -1]], dtype=float)
    mid = np.full(4, T_MID)
    w = np.array([15.0, -8.0, 2.0])
    return [ReferenceQP("planar_free", W, w, mid, mid + h.T @ (w / (4.0 * c)))]


def _spatial() -> list[ReferenceQP]:
    """The 8-cable spatial platform at the centre (paper 002's frame and cube).

    The layout is symmetric under the three coordinate reflections; row k of W is c_k χ_k with
    c the column of cable 1 and χ_k the reflection parity of wrench component k: sign x, sign y,
    sign z for the forces and sign y·sign z, sign x·sign z, sign x·sign y for the moments (a
    moment is a pseudo-vector). The χ_k are orthogonal, so t = t_ref + Σ_k χ_k w_k / (8 c_k).

    A vertical force f with t_ref = 30: the four lower cables (χ_z = −1) drop to
    t_ref − f/(8 u_z); at f = 200 that is below t_min, so they sit at t_min and, by the symmetry
    left (x and y reflections), the upper four share t_min + f/(4 u_z); the KKT multiplier of the
    lower bounds is 2 t_min − 2 t_ref + f/(4 u_z) > 0. The largest vertical force is
    4 u_z (t_max − t_min): f = 300 exceeds it, the closest wrench has the upper cables at t_max.
    """
    W = spatial_structure_matrix(SPATIAL_ANCHORS, SPATIAL_ATTACHMENTS, np.zeros(3), np.eye(3))
    c = W[:, 0]
    s = _SIGNS.T
    chi = np.vstack([s[0], s[1], s[2], s[1] * s[2], s[0] * s[2], s[0] * s[1]])
    mid = np.full(8, T_MID)
    w = np.array([5.0, -3.0, 40.0, 0.5, -0.2, 0.3])
    upper = np.flatnonzero(s[2] > 0).tolist()
    lower = np.flatnonzero(s[2] < 0).tolist()
    uz = c[2]
    f_active, f_out = 200.0, 300.0
    active = np.where(s[2] > 0, T_MIN + f_active / (4.0 * uz), T_MIN)
    reach = 4.0 * uz * (T_MAX - T_MIN)
    return [
        ReferenceQP("spatial_free", W, w, mid, mid + chi.T @ (w / (8.0 * c))),
        ReferenceQP(
            "spatial_active",
            W,
            np.array([0.0, 0.0, f_active, 0.0, 0.0, 0.0]),
            np.full(8, 30.0),
            active,
            active_lower=lower,
        ),
        ReferenceQP(
            "spatial_infeasible",
            W,
            np.array([0.0, 0.0, f_out, 0.0, 0.0, 0.0]),
            mid,
            np.where(s[2] > 0, T_MAX, T_MIN),
            feasible=False,
            expected_residual=f_out - reach,
            active_lower=lower,
            active_upper=upper,
        ),
    ]


def qp_problems() -> list[ReferenceQP]:
    """All QP reference cases (1-DOF, 4×2 square, 4×3 planar, 8×6 spatial)."""
    return _one_dof() + _square() + _planar() + _spatial()


def lp_problems() -> list[ReferenceLP]:
    """LP reference cases.

    - one_dof_lp: min t1 + t2 s.t. −t1 + t2 = 20, 10 ≤ t ≤ 100 → t = (10, 30).
    - square_pulley_lp (paper 001 eqs. 27–28): x = τ, T = (τ − J β̈ − c β̇)/r ≥ 0, τ ≤ 20 N·m,
      min Σ τ = r Σ T + const. Σ T ≥ |Σ T_i û_i| = |w| with equality only for the cables along
      w, so w = g û_3 gives T = g e_3 and τ = J β̈ + c β̇ + r g e_3.
    - square_torque_limit_lp: for w = −f e_x the sum of the two force rows gives
      T_1 = T_3 − f/√2, so T_1 ≥ 0 needs T_3 ≥ f/√2 and τ_3 ≥ d_3 + r f/√2 > 20 N·m at f = 600 N:
      infeasible.
    """
    W1 = point_structure_matrix(np.array([[-1.0], [1.0]]), np.zeros(1))
    Wsq = point_structure_matrix(SQUARE_ANCHORS, np.zeros(2))
    r, J, c = 0.05, 2e-3, 1e-2
    beta_ddot = np.array([3.0, -2.0, 5.0, 1.0])
    beta_dot = np.array([-4.0, 1.0, 2.0, 6.0])
    tension_map = pulley_torque_map(r, J, c, beta_ddot, beta_dot, n_cables=4)
    d = J * beta_ddot + c * beta_dot
    g = 50.0
    return [
        ReferenceLP(
            "one_dof_lp",
            W1,
            np.array([20.0]),
            np.ones(2),
            np.array([T_MIN, T_MIN + 20.0]),
            t_min=T_MIN,
            t_max=T_MAX,
        ),
        ReferenceLP(
            "square_pulley_lp",
            Wsq,
            g * Wsq[:, 2],
            np.ones(4),
            d + r * g * np.eye(4)[2],
            tension_map=tension_map,
            x_max=20.0,
        ),
        ReferenceLP(
            "square_torque_limit_lp",
            Wsq,
            np.array([-600.0, 0.0]),
            np.ones(4),
            None,
            tension_map=tension_map,
            x_max=20.0,
        ),
    ]
