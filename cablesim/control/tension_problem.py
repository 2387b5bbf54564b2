"""Tension-distribution problems of a redundantly actuated cable robot, built apart from solving.

A robot with ``m`` cables and ``n`` task degrees of freedom (``m > n``) has a structure matrix
``W``, shape (n, m): the platform wrench of the cable tensions ``t`` [N] is ``w = W t``. Among the
∞^(m−n) tension vectors that produce a commanded wrench, the controller picks one with every cable
taut and below its limit, ``t_min ≤ t ≤ t_max``.

The builders return a :class:`TensionProblem`, a ``qpsolvers.Problem`` in the decision variable
``x`` that also remembers the cable data (``W``, ``w``, the tension bounds and the affine map
``t = T x + t0`` from the decision variable to the tensions), so that any qpsolvers backend can
solve it and the answer can be checked against the cable equations:

- :func:`build_tension_qp`: min ½ Σ ρ_i (t_i − t_ref,i)² s.t. W t = w, t_min ≤ t ≤ t_max.
- :func:`build_tension_lp`: min cᵀx s.t. W (T x + t0) = w, t_min ≤ T x + t0 ≤ t_max,
  x_min ≤ x ≤ x_max — paper 001 eqs. 27–28 with x the motor torques τ (see
  :func:`pulley_torque_map`).
- :func:`build_least_violation_qp`: min ½ ‖W t − w‖² over the same feasible set without the wrench
  equality: the tensions that come closest to a wrench the cables cannot produce.
"""

from __future__ import annotations

import numpy as np
import qpsolvers

__all__ = [
    "TensionProblem",
    "build_least_violation_qp",
    "build_tension_lp",
    "build_tension_qp",
    "default_reference_tension",
    "pulley_torque_map",
]


class TensionProblem(qpsolvers.Problem):
    """A ``qpsolvers.Problem`` in the decision variable ``x`` plus the cable data it came from.

    Attributes (besides qpsolvers' ``P, q, G, h, A, b, lb, ub``):
        kind: "qp", "lp" or "least_violation".
        structure_matrix: W [N/N, N·m/N], shape (n, m).
        wrench: requested platform wrench w [N, N·m], shape (n,).
        t_min, t_max: tension bounds [N], shape (m,) (``t_max`` may hold ``inf``).
        tension_map: T, shape (m, m), with tensions t = T x + t0.
        tension_offset: t0 [N], shape (m,).
        t_ref: reference tensions [N], shape (m,) (the QP's target; ``None`` for an LP).
    """

    def __init__(
        self,
        P: np.ndarray,
        q: np.ndarray,
        *,
        G: np.ndarray | None,
        h: np.ndarray | None,
        A: np.ndarray | None,
        b: np.ndarray | None,
        lb: np.ndarray | None,
        ub: np.ndarray | None,
        kind: str,
        structure_matrix: np.ndarray,
        wrench: np.ndarray,
        t_min: np.ndarray,
        t_max: np.ndarray,
        tension_map: np.ndarray,
        tension_offset: np.ndarray,
        t_ref: np.ndarray | None,
    ) -> None:
        super().__init__(P, q, G, h, A, b, lb, ub)
        self.kind = kind
        self.structure_matrix = structure_matrix
        self.wrench = wrench
        self.t_min = t_min
        self.t_max = t_max
        self.tension_map = tension_map
        self.tension_offset = tension_offset
        self.t_ref = t_ref

    @property
    def n_cables(self) -> int:
        """m, the number of cables."""
        return int(self.structure_matrix.shape[1])

    @property
    def n_dof(self) -> int:
        """n, the number of task degrees of freedom (rows of W)."""
        return int(self.structure_matrix.shape[0])

    def tensions(self, x: np.ndarray) -> np.ndarray:
        """Cable tensions t = T x + t0 [N], shape (m,), of the decision variable x, shape (m,)."""
        return self.tension_map @ x + self.tension_offset

    def with_wrench(self, wrench: np.ndarray) -> TensionProblem:
        """The same problem for another wrench [N, N·m], shape (n,) (only the equality moves)."""
        if self.kind == "least_violation":
            raise ValueError(
                "a least-violation problem has the wrench in its objective; rebuild it"
            )
        w = _vector(wrench, self.n_dof, "wrench")
        b = w - self.structure_matrix @ self.tension_offset
        return TensionProblem(
            self.P,
            self.q,
            G=self.G,
            h=self.h,
            A=self.A,
            b=b,
            lb=self.lb,
            ub=self.ub,
            kind=self.kind,
            structure_matrix=self.structure_matrix,
            wrench=w,
            t_min=self.t_min,
            t_max=self.t_max,
            tension_map=self.tension_map,
            tension_offset=self.tension_offset,
            t_ref=self.t_ref,
        )


def _matrix(W: np.ndarray) -> np.ndarray:
    W = np.array(W, dtype=float, ndmin=2)
    if W.ndim != 2 or W.shape[0] > W.shape[1]:
        raise ValueError(f"structure matrix must be (n, m) with m ≥ n, got shape {W.shape}")
    if not np.all(np.isfinite(W)):
        raise ValueError("structure matrix has non-finite entries")
    return W


def _vector(v: np.ndarray | float, size: int, name: str) -> np.ndarray:
    out = np.broadcast_to(np.asarray(v, dtype=float), (size,)).copy()
    if np.any(np.isnan(out)):
        raise ValueError(f"{name} has NaN entries")
    return out


def _bounds(t_min: np.ndarray | float, t_max: np.ndarray | float, m: int) -> tuple[np.ndarray, ...]:
    lo = _vector(t_min, m, "t_min")
    hi = _vector(t_max, m, "t_max")
    if np.any(lo > hi):
        raise ValueError(f"t_min must not exceed t_max: t_min={lo}, t_max={hi}")
    if np.any(np.isinf(lo)):
        raise ValueError("t_min must be finite: a cable tension is bounded below")
    return lo, hi


def default_reference_tension(t_min: np.ndarray, t_max: np.ndarray) -> np.ndarray:
    """The QP's default target tensions [N], shape (m,): the midpoint of the bounds.

    The midpoint keeps the largest margin to both limits, so the unconstrained optimum
    t = t_ref + W⁺(w − W t_ref) (the closed-form method) leaves the box last as the wrench grows.
    Where ``t_max`` is infinite the target is ``t_min`` (the least tension that keeps the cable
    taut).
    """
    return np.where(np.isfinite(t_max), 0.5 * (t_min + t_max), t_min)


def build_tension_qp(
    W: np.ndarray,
    w: np.ndarray,
    t_min: np.ndarray | float,
    t_max: np.ndarray | float,
    t_ref: np.ndarray | float | None = None,
    weights: np.ndarray | float | None = None,
) -> TensionProblem:
    """min ½ Σ ρ_i (t_i − t_ref,i)² s.t. W t = w, t_min ≤ t ≤ t_max.

    Args:
        W: structure matrix, shape (n, m), m ≥ n.
        w: requested platform wrench [N, N·m], shape (n,).
        t_min, t_max: tension bounds [N], scalars or shape (m,) (``t_max`` may be ``inf``).
        t_ref: target tensions [N], shape (m,); default :func:`default_reference_tension`.
        weights: ρ > 0, shape (m,); default 1 (the Euclidean distance to ``t_ref``).

    Returns:
        a :class:`TensionProblem` whose decision variable is the tension vector itself.
    """
    W = _matrix(W)
    n, m = W.shape
    w = _vector(w, n, "wrench")
    lo, hi = _bounds(t_min, t_max, m)
    ref = default_reference_tension(lo, hi) if t_ref is None else _vector(t_ref, m, "t_ref")
    rho = np.ones(m) if weights is None else _vector(weights, m, "weights")
    if np.any(rho <= 0.0):
        raise ValueError("weights must be positive (the QP must be strictly convex)")
    return TensionProblem(
        np.diag(rho),
        -rho * ref,
        G=None,
        h=None,
        A=W,
        b=w,
        lb=lo,
        ub=hi,
        kind="qp",
        structure_matrix=W,
        wrench=w,
        t_min=lo,
        t_max=hi,
        tension_map=np.eye(m),
        tension_offset=np.zeros(m),
        t_ref=ref,
    )


def pulley_torque_map(
    radius: np.ndarray | float,
    inertia: np.ndarray | float = 0.0,
    damping: np.ndarray | float = 0.0,
    beta_ddot: np.ndarray | float = 0.0,
    beta_dot: np.ndarray | float = 0.0,
    n_cables: int | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """The affine map from motor torques τ [N·m] to cable tensions T [N] of paper 001 eq. 17.

    τ − J β̈ − c β̇ = r T, so T = τ / r − (J β̈ + c β̇) / r.

    Args:
        radius: pulley radius r [m], scalar or shape (m,).
        inertia: pulley inertia J [kg·m²]; damping: viscous friction c [N·m·s].
        beta_ddot: pulley angular acceleration β̈ [rad/s²]; beta_dot: angular velocity β̇ [rad/s].
        n_cables: m, needed only when every argument is a scalar.

    Returns:
        (T, t0): T = diag(1/r), shape (m, m), and t0 = −(J β̈ + c β̇)/r [N], shape (m,).
    """
    arrays = [np.asarray(a, dtype=float) for a in (radius, inertia, damping, beta_ddot, beta_dot)]
    m = n_cables if n_cables is not None else max(a.size for a in arrays)
    r, J, c, bdd, bd = (np.broadcast_to(a, (m,)) for a in arrays)
    if np.any(r <= 0.0):
        raise ValueError("pulley radius must be positive")
    return np.diag(1.0 / r), -(J * bdd + c * bd) / r


def build_tension_lp(
    W: np.ndarray,
    w: np.ndarray,
    cost: np.ndarray | float,
    t_min: np.ndarray | float = 0.0,
    t_max: np.ndarray | float = np.inf,
    tension_map: tuple[np.ndarray, np.ndarray] | None = None,
    x_min: np.ndarray | float = -np.inf,
    x_max: np.ndarray | float = np.inf,
) -> TensionProblem:
    """min cᵀx s.t. W t = w, t_min ≤ t ≤ t_max, x_min ≤ x ≤ x_max, with t = T x + t0.

    Paper 001 eqs. 27–28: x = τ (motor torques), ``tension_map = pulley_torque_map(r, J, c, β̈, β̇)``,
    ``cost = 1`` (Σ τ_i), ``t_min = 0`` (taut cables: τ_i ≥ J_i β̈_i + c_i β̇_i, the per-cable
    dynamic bound of eq. 28) and ``x_max = 20`` N·m (the torque limit). Without a map the decision
    variable is the tension vector.

    A diagonal map turns the tension bounds into bounds on x (intersected with x_min, x_max); a
    general T adds the rows t_min − t0 ≤ T x ≤ t_max − t0 as inequalities G x ≤ h.

    Args:
        W: structure matrix, shape (n, m).
        w: requested wrench [N, N·m], shape (n,).
        cost: c, scalar or shape (m,) [units of the objective per unit of x].
        t_min, t_max: tension bounds [N], scalar or shape (m,).
        tension_map: (T, t0), shapes (m, m) and (m,); default identity and zero.
        x_min, x_max: bounds on the decision variable (for example torque limits [N·m]).

    Returns:
        a :class:`TensionProblem` (P = 0).
    """
    W = _matrix(W)
    n, m = W.shape
    w = _vector(w, n, "wrench")
    lo, hi = _bounds(t_min, t_max, m)
    c = _vector(cost, m, "cost")
    if tension_map is None:
        T, t0 = np.eye(m), np.zeros(m)
    else:
        T = np.array(tension_map[0], dtype=float, ndmin=2)
        t0 = _vector(tension_map[1], m, "tension offset")
        if T.shape != (m, m):
            raise ValueError(f"tension map must be ({m}, {m}), got {T.shape}")
    xlo = _vector(x_min, m, "x_min")
    xhi = _vector(x_max, m, "x_max")
    G: np.ndarray | None = None
    h: np.ndarray | None = None
    d = np.diag(T)
    if np.array_equal(T, np.diag(d)) and np.all(d != 0.0):
        # t_i = d_i x_i + t0_i: each tension bound is a bound on x_i (flipped where d_i < 0).
        a = (lo - t0) / d
        z = (hi - t0) / d
        xlo = np.maximum(xlo, np.where(d > 0, a, z))
        xhi = np.minimum(xhi, np.where(d > 0, z, a))
    else:
        finite = np.isfinite(hi)
        G = np.vstack([T[finite], -T])
        h = np.concatenate([(hi - t0)[finite], t0 - lo])
    return TensionProblem(
        np.zeros((m, m)),
        c,
        G=G,
        h=h,
        A=W @ T,
        b=w - W @ t0,
        lb=xlo,
        ub=xhi,
        kind="lp",
        structure_matrix=W,
        wrench=w,
        t_min=lo,
        t_max=hi,
        tension_map=T,
        tension_offset=t0,
        t_ref=None,
    )


def build_least_violation_qp(problem: TensionProblem) -> TensionProblem:
    """min ½ ‖W t − w‖² over the feasible set of ``problem`` without its wrench equality.

    The residual W t* − w is unique (the projection of w onto the convex set of reachable
    wrenches); the tensions generally are not (the Hessian (W T)ᵀ(W T) is only positive
    semidefinite), so a backend must accept a singular P (DAQP with proximal iterations, clarabel).
    """
    WT = problem.structure_matrix @ problem.tension_map
    rhs = problem.wrench - problem.structure_matrix @ problem.tension_offset
    return TensionProblem(
        WT.T @ WT,
        -WT.T @ rhs,
        G=problem.G,
        h=problem.h,
        A=None,
        b=None,
        lb=problem.lb,
        ub=problem.ub,
        kind="least_violation",
        structure_matrix=problem.structure_matrix,
        wrench=problem.wrench,
        t_min=problem.t_min,
        t_max=problem.t_max,
        tension_map=problem.tension_map,
        tension_offset=problem.tension_offset,
        t_ref=problem.t_ref,
    )
