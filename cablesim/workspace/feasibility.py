"""Exact wrench feasibility of many poses: is there t_min ≤ t ≤ t_max with W t = w?

For a pose with structure matrix W, shape (n, m), the wrenches the cables can produce form the
zonotope {W t : t_min ≤ t ≤ t_max}; a pose sustains a set of wrenches iff it sustains each of
them (the set of producible wrenches is convex, so the vertices of a polytopic set suffice).

The quantity computed is the signed **tension margin** of each pose: the largest s with
t_min + s ≤ t ≤ t_max − s and W t = w for every wrench of the set — positive inside the workspace
(how far every cable can stay from both bounds), negative outside (how much the bounds would have
to widen). A pose is feasible iff its margin is ≥ −BOUND_TOL (the bound tolerance of the tension
solvers).

:class:`FeasibilityChecker` computes it two ways:

- **vectorised, exact, for redundancy r = m − n ≤ 2** (all shipped robots): every solution is
  t = t_p + N λ with t_p the closed-form tensions t_ref + W⁺(w − W t_ref) and N an orthonormal
  basis of null(W), both from one batched solve with W Wᵀ. The box constraints are m strips in
  λ-space R^r, and by Helly's theorem they intersect iff every r + 1 of them do, which is a
  closed-form test per subset (see :meth:`FeasibilityChecker.subset_margins`);
- **per pose by LP** (any r, and the rare poses where a subset is degenerate): DAQP's dual
  active-set method on reused buffers, each answer checked against the cable equations, and
  HiGHS (``scipy.optimize.linprog``) for anything DAQP does not settle.
"""

from __future__ import annotations

import math
from ctypes import c_int
from dataclasses import dataclass, field
from itertools import combinations

import daqp
import numpy as np
from numpy.typing import ArrayLike

from cablesim.control.tension_problem import default_reference_tension
from cablesim.control.tension_solution import BOUND_TOL, RESIDUAL_TOL

__all__ = ["INFINITE_MARGIN_CAP", "FeasibilityChecker", "FeasibilityStats"]

#: margin reported [N] where t_max is infinite and the pose can raise every tension without
#: bound (the margin LP needs a finite optimum); read values at the cap as "unbounded"
INFINITE_MARGIN_CAP = 1e6

# A Helly subset whose null-space rows are (nearly) dependent, ‖c‖₁ below this, makes the
# closed-form test ill-conditioned: its margin divides by ‖c‖₁. The basis is orthonormal, so
# ‖c‖₁ is O(1) for well-spread cables; 1e-8 leaves ~1e-8 relative error at worst before such a
# pose is handed to the LP.
_DEGENERATE_SUBSET = 1e-8

_DAQP_OPTIMAL = 1
_DAQP_INFEASIBLE = -1


@dataclass
class FeasibilityStats:
    """How many (pose, wrench) checks each stage settled."""

    vectorised: int = 0
    """(pose, wrench) pairs settled by the vectorised Helly test"""
    lp_solves: int = 0
    """DAQP feasibility LPs"""
    highs_solves: int = 0
    """LPs DAQP left undecided, solved by HiGHS"""
    degenerate: int = 0
    """poses with a zero-length cable (the attachment on the anchor): infeasible"""
    extra: dict[str, float] = field(default_factory=dict)


class FeasibilityChecker:
    """Wrench feasibility for m cables and n task DOF with fixed tension bounds.

    Args:
        n_cables: m. n_dof: n.
        t_min, t_max: tension bounds [N], scalars or shape (m,) (``t_max`` may be ``inf``).
    """

    def __init__(
        self,
        n_cables: int,
        n_dof: int,
        t_min: ArrayLike,
        t_max: ArrayLike,
    ) -> None:
        m, n = int(n_cables), int(n_dof)
        if m < n:
            raise ValueError(f"need at least as many cables as DOF, got m={m}, n={n}")
        lo = np.broadcast_to(np.asarray(t_min, dtype=float), (m,)).copy()
        hi = np.broadcast_to(np.asarray(t_max, dtype=float), (m,)).copy()
        if not np.all(np.isfinite(lo)) or np.any(lo > hi):
            raise ValueError(f"need finite t_min ≤ t_max, got t_min={lo}, t_max={hi}")
        self.n_cables, self.n_dof = m, n
        self.t_min, self.t_max = lo, hi
        self.t_ref = default_reference_tension(lo, hi)
        self.redundancy = m - n
        self.vectorised = self.redundancy <= 2
        self._subsets = np.array(list(combinations(range(m), self.redundancy + 1)), dtype=int)

        # Feasibility LP (H = 0: DAQP's proximal-point iterations): min 0 s.t.
        # t_min ≤ t ≤ t_max (simple bounds), W t = w (sense 5).
        self._A = np.zeros((n, m))
        self._bu = np.concatenate([hi, np.zeros(n)])
        self._bl = np.concatenate([lo, np.zeros(n)])
        sense = np.zeros(m + n, dtype=c_int)
        sense[m:] = 5
        self._lp = daqp.Model()
        self._lp.setup(np.zeros((m, m)), np.zeros(m), self._A, self._bu, self._bl, sense)

        # Margin LP in x = (t, s): max s s.t. t − s ≥ t_min, t + s ≤ t_max, W t = w, s ≤ cap.
        cap = 0.5 * float(np.min(hi - lo)) if np.all(np.isfinite(hi)) else INFINITE_MARGIN_CAP
        self.margin_cap = cap
        self._mA = np.zeros((2 * m + n, m + 1))
        self._mA[:m, :m] = np.eye(m)
        self._mA[:m, m] = -1.0
        self._mA[m : 2 * m, :m] = np.eye(m)
        self._mA[m : 2 * m, m] = 1.0
        inf = np.full(m, np.inf)
        self._mbu = np.concatenate([inf, [cap], inf, hi, np.zeros(n)])
        self._mbl = np.concatenate([-inf, [-np.inf], lo, -inf, np.zeros(n)])
        msense = np.zeros(3 * m + 1 + n, dtype=c_int)
        msense[3 * m + 1 :] = 5
        cost = np.zeros(m + 1)
        cost[m] = -1.0
        self._margin_lp = daqp.Model()
        self._margin_lp.setup(
            np.zeros((m + 1, m + 1)), cost, self._mA, self._mbu, self._mbl, msense
        )

    # ------------------------------------------------------------------ vectorised (r ≤ 2)
    def closed_form(self, W: np.ndarray, w: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Closed-form tensions and the null-space projector of each pose.

        Args:
            W: shape (N, n, m), full row rank. w: shape (N, K, n).

        Returns:
            (t, P): t = t_ref + W⁺(w − W t_ref) [N], shape (N, K, m), the minimiser of ‖t − t_ref‖
            on W t = w; P = I − W⁺W, shape (N, m, m), the projector onto null(W).

        Raises:
            numpy.linalg.LinAlgError: some W W ᵀ is singular.
        """
        gram = W @ W.transpose(0, 2, 1)
        rhs = (w - np.einsum("pnm,m->pn", W, self.t_ref)[:, None, :]).transpose(0, 2, 1)
        sol = np.linalg.solve(gram, np.concatenate([rhs, W], axis=2))  # G⁻¹ [rhs | W]
        K = rhs.shape[2]
        t = self.t_ref + np.einsum("pnm,pnk->pkm", W, sol[:, :, :K])
        proj = np.eye(self.n_cables) - W.transpose(0, 2, 1) @ sol[:, :, K:]
        return t, proj

    def null_basis(self, proj: np.ndarray) -> np.ndarray:
        """Orthonormal basis of null(W), shape (N, m, r), from the projector P (shape (N, m, m))
        by pivoted deflation: the column of largest norm (P_ii ≥ r/m) is taken and removed, r
        times."""
        N, m, _ = proj.shape
        r = self.n_cables - self.n_dof
        basis = np.empty((N, m, r))
        p = proj.copy()
        rows = np.arange(N)
        for k in range(r):
            diag = np.einsum("pii->pi", p)
            i = np.argmax(diag, axis=1)
            v = p[rows, :, i] / np.sqrt(diag[rows, i])[:, None]
            basis[:, :, k] = v
            p -= v[:, :, None] * v[:, None, :]
        return basis

    def subset_margins(self, t: np.ndarray, basis: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Exact tension margins from Helly's theorem, for redundancy r = m − n ≤ 2.

        With t = t_p + N λ (t_p: shape (N, K, m), any solution of W t = w; N: null basis, shape
        (N, m, r)), the tensions in the box [t_min + s, t_max − s] form the intersection of m strips
        in λ-space R^r; by Helly's theorem it is nonempty iff every r + 1 of them intersect. For a
        subset S with c ⊥ the columns of N_S (c: the cross product of N_S's columns; 1 for r = 0),
        r + 1 strips intersect iff the plane t_p,S + range(N_S) meets the box, i.e.
        cᵀ t_p,S ∈ [−h(−c) + s‖c‖₁, h(c) − s‖c‖₁] with h(c) = Σ_i max(c_i t_min,i, c_i t_max,i).
        The margin is the least of (h(c) − cᵀt_p)/‖c‖₁ and (h(−c) + cᵀt_p)/‖c‖₁ over the
        subsets.

        Returns:
            (margin [N], shape (N, K); degenerate, shape (N,) bool: some subset has rank-deficient
            N_S, where the test is not exact — solve those poses by LP).
        """
        r = basis.shape[2]
        cols = [self._subsets[:, j] for j in range(r + 1)]
        # c for every subset, one array (N, S) per component (gathers of per-pose arrays are
        # faster than stacking (N, S, r+1, r) blocks)
        if r == 0:
            c = [np.ones((basis.shape[0], len(cols[0])))]
        elif r == 1:
            b = basis[:, :, 0]
            c = [b[:, cols[1]], -b[:, cols[0]]]
        else:
            b0, b1 = basis[:, :, 0], basis[:, :, 1]
            pair = b0[:, :, None] * b1[:, None, :] - b1[:, :, None] * b0[:, None, :]
            c = [pair[:, cols[1], cols[2]], pair[:, cols[2], cols[0]], pair[:, cols[0], cols[1]]]
        l1 = np.sum([np.abs(cj) for cj in c], axis=0)  # (N, S)
        degenerate = np.any(l1 < _DEGENERATE_SUBSET, axis=1)
        h_plus = np.zeros_like(l1)
        h_minus = np.zeros_like(l1)
        proj = np.zeros((t.shape[0], t.shape[1], l1.shape[1]))
        with np.errstate(invalid="ignore"):
            for cj, col in zip(c, cols, strict=True):
                lo, hi = self.t_min[col], self.t_max[col]
                # fmax ignores the NaN of 0·inf: a zero coefficient contributes nothing
                h_plus += np.fmax(cj * lo, cj * hi)
                h_minus += np.fmax(-cj * lo, -cj * hi)
                proj += cj[:, None, :] * t[:, :, col]
        slack = np.minimum(h_plus[:, None, :] - proj, h_minus[:, None, :] + proj)
        with np.errstate(divide="ignore", invalid="ignore"):
            margin = np.min(slack / l1[:, None, :], axis=-1)
        return np.minimum(margin, self.margin_cap), degenerate

    # ------------------------------------------------------------------ exact per-pose solves
    def _check(self, W: np.ndarray, w: np.ndarray, t: np.ndarray) -> bool:
        residual = math.sqrt(float(np.sum((W @ t - w) ** 2)))
        violation = max(float(np.max(self.t_min - t)), float(np.max(t - self.t_max)))
        return residual <= RESIDUAL_TOL and violation <= BOUND_TOL

    def _highs_feasible(self, W: np.ndarray, w: np.ndarray) -> bool:
        bounds = [
            (lo, None if math.isinf(hi) else hi)
            for lo, hi in zip(self.t_min, self.t_max, strict=True)
        ]
        from scipy.optimize import linprog  # on first use: DAQP settles most poses

        res = linprog(np.zeros(self.n_cables), A_eq=W, b_eq=w, bounds=bounds, method="highs")
        return bool(res.status == 0 and self._check(W, w, res.x))

    def solve_feasible(self, W: np.ndarray, w: np.ndarray, stats: FeasibilityStats) -> bool:
        """Exact feasibility of one wrench w, shape (n,), for W, shape (n, m)."""
        np.copyto(self._A, W)
        self._bu[self.n_cables :] = w
        self._bl[self.n_cables :] = w
        self._lp.update(None, None, self._A, self._bu, self._bl)
        x, _, exitflag, _ = self._lp.solve()
        stats.lp_solves += 1
        if exitflag == _DAQP_OPTIMAL and self._check(W, w, np.asarray(x)):
            return True
        if exitflag == _DAQP_INFEASIBLE:
            return False
        stats.highs_solves += 1
        return self._highs_feasible(W, w)

    def _highs_margin(self, W: np.ndarray, w: np.ndarray) -> float:
        m, n = self.n_cables, self.n_dof
        cost = np.zeros(m + 1)
        cost[m] = -1.0
        a_ub = np.vstack([self._mA[:m] * -1.0, self._mA[m : 2 * m]])
        b_ub = np.concatenate([-self.t_min, self.t_max])
        finite = np.isfinite(b_ub)
        a_eq = np.hstack([W, np.zeros((n, 1))])
        from scipy.optimize import linprog  # on first use: DAQP settles most poses

        res = linprog(
            cost,
            A_ub=a_ub[finite],
            b_ub=b_ub[finite],
            A_eq=a_eq,
            b_eq=w,
            bounds=[(None, None)] * m + [(None, self.margin_cap)],
            method="highs",
        )
        return float(res.x[m]) if res.status == 0 else -math.inf

    def margin(self, W: np.ndarray, w: np.ndarray, stats: FeasibilityStats | None = None) -> float:
        """Signed tension margin [N] of one wrench w, shape (n,), for W, shape (n, m): the largest
        s with t_min + s ≤ t ≤ t_max − s and W t = w (−inf where W t = w has no solution)."""
        m = self.n_cables
        self._mA[2 * m :, :m] = W
        self._mbu[3 * m + 1 :] = w
        self._mbl[3 * m + 1 :] = w
        self._margin_lp.update(None, None, self._mA, self._mbu, self._mbl)
        x, _, exitflag, _ = self._margin_lp.solve()
        if stats is not None:
            stats.lp_solves += 1
        if exitflag == _DAQP_OPTIMAL:
            x = np.asarray(x)
            t, s = x[:m], float(x[m])
            residual = math.sqrt(float(np.sum((W @ t - w) ** 2)))
            inside = max(float(np.max(self.t_min + s - t)), float(np.max(t + s - self.t_max)))
            if residual <= RESIDUAL_TOL and inside <= BOUND_TOL:
                return s
        if stats is not None:
            stats.highs_solves += 1
        return self._highs_margin(W, w)

    def margins(
        self,
        W: np.ndarray,
        w: np.ndarray,
        stats: FeasibilityStats | None = None,
        method: str = "auto",
    ) -> np.ndarray:
        """Signed tension margin [N] per pose, shape (N,): the least over the pose's wrench set.

        Args:
            W: structure matrices, shape (N, n, m); a non-finite matrix marks a degenerate pose
                (a cable of zero length), which gets −inf.
            w: required cable wrenches [N, N·m], shape (N, K, n), or (K, n) for the same set at
                every pose.
            method: "auto" (vectorised where r ≤ 2, else LP), "vectorised" or "lp".

        A pose is feasible iff its margin is ≥ −BOUND_TOL (see :meth:`feasible`).
        """
        if method not in ("auto", "vectorised", "lp"):
            raise ValueError(f"method must be 'auto', 'vectorised' or 'lp', got {method!r}")
        if method == "vectorised" and not self.vectorised:
            raise ValueError(f"the vectorised test needs m − n ≤ 2, got {self.redundancy}")
        stats = stats if stats is not None else FeasibilityStats()
        N = W.shape[0]
        w = np.broadcast_to(w, (N, *np.shape(w)[-2:])) if np.ndim(w) == 2 else np.asarray(w)
        good = np.all(np.isfinite(W), axis=(1, 2)) & np.all(np.isfinite(w), axis=(1, 2))
        stats.degenerate += int(N - good.sum())
        out = np.full(N, -math.inf)
        idx = np.flatnonzero(good)
        per_pose = idx
        if idx.size and self.vectorised and method != "lp":
            try:
                t, proj = self.closed_form(W[idx], w[idx])
                margin, singular = self.subset_margins(t, self.null_basis(proj))
            except np.linalg.LinAlgError:
                margin = np.full((idx.size, w.shape[1]), np.nan)
                singular = np.ones(idx.size, dtype=bool)
            singular |= ~np.all(np.isfinite(margin) | (margin == -math.inf), axis=1)
            done = ~singular
            out[idx[done]] = margin[done].min(axis=1)
            stats.vectorised += int(done.sum()) * w.shape[1]
            per_pose = idx[singular]
        for p in per_pose:
            out[p] = min(self.margin(W[p], wk, stats) for wk in w[p])
        return out

    def feasible(
        self,
        W: np.ndarray,
        w: np.ndarray,
        stats: FeasibilityStats | None = None,
        method: str = "auto",
    ) -> np.ndarray:
        """Whether each pose sustains every wrench of its set, shape (N,) bool: margin ≥
        −BOUND_TOL. Arguments as :meth:`margins`."""
        return self.margins(W, w, stats, method) >= -BOUND_TOL
