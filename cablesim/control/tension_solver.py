"""A reusable tension distribution for the control loop: DAQP's own API on preallocated buffers.

Each control step gives a new structure matrix W (the pose moved) and a new wrench w; the sizes,
bounds and objective rarely change. :class:`TensionSolver` keeps DAQP's arrays (Hessian, cost,
stacked bounds ``[t_min | w] ≤ [I; W] t ≤ [t_max | w]``, constraint senses) between calls and
writes only W and w, so a solve costs DAQP's own time plus two small checks (the wrench residual
and the bounds). Anything that fails the checks goes to the same infeasibility handling as
:func:`~cablesim.control.tension_distribution.solve_tensions`.
"""

from __future__ import annotations

import math
from ctypes import c_int
from typing import NamedTuple

import daqp
import numpy as np

from cablesim.control.tension_distribution import resolve_infeasible
from cablesim.control.tension_problem import (
    TensionProblem,
    build_tension_lp,
    build_tension_qp,
    default_reference_tension,
)
from cablesim.control.tension_solution import (
    BOUND_TOL,
    FALLBACKS,
    RESIDUAL_TOL,
    TensionSolution,
)

__all__ = ["TensionSolver", "TensionSolverParams"]

_METHODS = ("qp", "lp")


class TensionSolverParams(NamedTuple):
    """What a compiled kernel needs of a :class:`TensionSolver` (copies, safe to keep)."""

    method: str
    """the objective: "qp" or "lp"."""
    fallback: str
    """the default policy when the wrench is out of reach"""
    t_min: np.ndarray
    """lower tension bounds [N], shape (m,)"""
    t_max: np.ndarray
    """upper tension bounds [N], shape (m,)"""
    t_ref: np.ndarray
    """the QP's target tensions [N], shape (m,)"""
    weights: np.ndarray
    """the QP's weights ρ, shape (m,)"""
    cost: np.ndarray
    """the LP's cost c, shape (m,)"""
    residual_tol: float
    """accepted ‖W t − w‖ [N, N·m]"""
    bound_tol: float
    """accepted bound violation [N]"""


class TensionSolver:
    """Tension distribution for m cables and n task DOF, solved by DAQP with reused buffers.

    ``method="qp"``: min ½ Σ ρ_i (t_i − t_ref,i)² s.t. W t = w, t_min ≤ t ≤ t_max
    (t_ref defaults to the midpoint of the bounds, recomputed when the bounds change).

    ``method="lp"``: min cᵀt s.t. the same constraints. Paper 001's min Σ τ with τ = r T + J β̈ + c β̇
    is this LP with ``cost = r`` and per-step bounds t_min = 0, t_max = (τ_max − J β̈ − c β̇)/r
    (pass them to :meth:`solve`); the torques are then τ = r t + J β̈ + c β̇.

    Args:
        n_cables: m. n_dof: n.
        t_min, t_max: tension bounds [N], scalars or shape (m,) (``t_max`` may be ``inf``).
        method: "qp" or "lp".
        t_ref: QP target tensions [N], shape (m,); None for the midpoint of the bounds.
        weights: QP weights ρ > 0, shape (m,); default 1.
        cost: LP cost c, shape (m,); default 1 (the sum of the tensions).
        fallback: default policy when the wrench is out of reach (see FALLBACKS).
        residual_tol: accepted ‖W t − w‖ [N, N·m]; bound_tol: accepted bound violation [N].
    """

    def __init__(
        self,
        n_cables: int,
        n_dof: int,
        t_min: np.ndarray | float,
        t_max: np.ndarray | float,
        *,
        method: str = "qp",
        t_ref: np.ndarray | float | None = None,
        weights: np.ndarray | float | None = None,
        cost: np.ndarray | float | None = None,
        fallback: str = "raise",
        residual_tol: float = RESIDUAL_TOL,
        bound_tol: float = BOUND_TOL,
    ) -> None:
        if method not in _METHODS:
            raise ValueError(f"method must be one of {_METHODS}, got {method!r}")
        if fallback not in FALLBACKS:
            raise ValueError(f"fallback must be one of {FALLBACKS}, got {fallback!r}")
        if n_cables < n_dof:
            raise ValueError(f"need at least as many cables as DOF, got m={n_cables}, n={n_dof}")
        m, n = int(n_cables), int(n_dof)
        self.n_cables, self.n_dof = m, n
        self.method = method
        self.fallback = fallback
        self.residual_tol = float(residual_tol)
        self.bound_tol = float(bound_tol)
        self._user_ref = None if t_ref is None else np.broadcast_to(t_ref, (m,)).astype(float)
        self._rho = np.ones(m) if weights is None else np.broadcast_to(weights, (m,)).astype(float)
        if np.any(self._rho <= 0.0):
            raise ValueError("weights must be positive (the QP must be strictly convex)")
        self._cost = np.ones(m) if cost is None else np.broadcast_to(cost, (m,)).astype(float)
        # DAQP's Model keeps its workspace between solves (its real-time interface). H = 0 is an
        # LP (DAQP's proximal-point iterations); the first m constraint rows are the simple bounds
        # on t, the last n rows (sense 5) are the equalities W t = w.
        self._H = np.diag(self._rho) if method == "qp" else np.zeros((m, m))
        self._f = np.empty(m)
        # One product checks the answer: M t − R = [t_min − t | t − t_max | W t − w] with
        # M = [−I; I; W] and R = [−t_min | t_max | w]; DAQP reads W and bupper = [t_max | w] as
        # views into M and R, so each solve writes W and w once.
        self._M = np.vstack([-np.eye(m), np.eye(m), np.zeros((n, m))])
        self._R = np.zeros(2 * m + n)
        self._check = np.empty(2 * m + n)
        self._A = self._M[2 * m :]
        self._bu = self._R[m:]
        self._bl = np.zeros(m + n)
        self._wu = self._R[2 * m :]
        self._wl = self._bl[m:]
        self._sense = np.zeros(m + n, dtype=c_int)
        self._sense[m:] = 5
        self.t_min = np.zeros(m)
        self.t_max = np.ones(m)
        self._f_set = False
        self._model = daqp.Model()
        self._model.setup(self._H, self._f, self._A, self._bu, self._bl, self._sense)
        self.set_bounds(t_min, t_max)

    @property
    def t_ref(self) -> np.ndarray:
        """QP target tensions [N], shape (m,)."""
        if self._user_ref is not None:
            return self._user_ref
        return default_reference_tension(self.t_min, self.t_max)

    def kernel_params(self) -> TensionSolverParams:
        """The solver's configuration for a compiled kernel: copies of its bounds, target,
        weights and cost as float64 arrays of shape (m,), and its tolerances."""

        def vec(value: np.ndarray) -> np.ndarray:
            return np.ascontiguousarray(value, dtype=np.float64).copy()

        return TensionSolverParams(
            method=self.method,
            fallback=self.fallback,
            t_min=vec(self.t_min),
            t_max=vec(self.t_max),
            t_ref=vec(self.t_ref),
            weights=vec(self._rho),
            cost=vec(self._cost),
            residual_tol=self.residual_tol,
            bound_tol=self.bound_tol,
        )

    def set_bounds(
        self, t_min: np.ndarray | float | None = None, t_max: np.ndarray | float | None = None
    ) -> None:
        """Change the tension bounds [N] (scalars or shape (m,)) for the next solves."""
        m = self.n_cables
        lo = self.t_min if t_min is None else self._bound(t_min)
        hi = self.t_max if t_max is None else self._bound(t_max)
        if (lo > hi).any() or not np.isfinite(lo).all():
            raise ValueError(f"need finite t_min ≤ t_max, got t_min={lo}, t_max={hi}")
        # New arrays (not in-place writes): solutions already returned keep the bounds they used.
        self.t_min, self.t_max = lo, hi
        self._bl[:m] = lo
        np.negative(lo, out=self._R[:m])
        self._R[m : 2 * m] = hi
        if self.method == "qp":
            np.multiply(self._rho, self.t_ref, out=self._f)
            np.negative(self._f, out=self._f)
            self._model.update(f=self._f)
        elif not self._f_set:
            # the LP's cost does not depend on the bounds: DAQP keeps it between solves
            self._f[:] = self._cost
            self._model.update(f=self._f)
            self._f_set = True

    def _bound(self, value: np.ndarray | float) -> np.ndarray:
        """A bound as a new float array, shape (m,) (per-step bounds: a copy, no broadcast)."""
        if type(value) is np.ndarray and value.shape == (self.n_cables,):
            return value.astype(float)
        return np.broadcast_to(value, (self.n_cables,)).astype(float)

    def problem(self, W: np.ndarray, w: np.ndarray) -> TensionProblem:
        """The :class:`TensionProblem` this solver solves for W, shape (n, m), and w, shape (n,)."""
        if self.method == "qp":
            return build_tension_qp(W, w, self.t_min, self.t_max, self.t_ref, self._rho)
        return build_tension_lp(W, w, self._cost, self.t_min, self.t_max)

    def solve(
        self,
        W: np.ndarray,
        w: np.ndarray,
        t_min: np.ndarray | float | None = None,
        t_max: np.ndarray | float | None = None,
        fallback: str | None = None,
    ) -> TensionSolution:
        """Tensions [N], shape (m,), for the structure matrix W, shape (n, m), and the wrench
        w [N, N·m], shape (n,).

        ``t_min``/``t_max`` change the bounds first (see :meth:`set_bounds`); ``fallback``
        overrides the solver's policy for this call.

        Raises:
            InfeasibleTensions: the wrench is out of reach and the policy is "raise".
            TensionSolverError: DAQP failed although the wrench is reachable.
        """
        if t_min is not None or t_max is not None:
            self.set_bounds(t_min, t_max)
        np.copyto(self._A, W)
        self._wu[:] = w
        self._wl[:] = w
        model = self._model
        model.update(None, None, self._A, self._bu, self._bl)
        x, fval, exitflag, info = model.solve()
        if exitflag == 1:
            check = self._check
            np.dot(self._M, x, out=check)
            np.subtract(check, self._R, out=check)
            values = check.tolist()
            m2 = 2 * self.n_cables
            violation = max(values[:m2])
            residual = math.hypot(*values[m2:])
            # Written so that NaN fails the test.
            if residual <= self.residual_tol and violation <= self.bound_tol:
                return TensionSolution(
                    x,
                    "optimal",
                    "daqp",
                    residual,
                    self.t_min,
                    self.t_max,
                    info["iterations"],
                    objective=fval,
                )
            status = f"optimal, but residual {residual:.3g}, bound violation {violation:.3g}"
        else:
            status = f"exitflag {exitflag}"
        return resolve_infeasible(
            self.problem(np.array(self._A), np.array(self._wl)),
            "daqp",
            status,
            self.fallback if fallback is None else fallback,
        )
