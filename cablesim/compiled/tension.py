"""Tension distribution as numba kernels: the QP, the LP and the pseudo-inverse of
:class:`~cablesim.control.tension_solver.TensionSolver`, with its infeasibility handling.

:func:`solve_distribution` gives the numbers of ``TensionSolver.solve`` (DAQP backend) for a
structure matrix W, shape (n, m), and a wrench w, shape (n,), m ≤ 16 cables:

- QP: min ½ Σ ρ_i (t_i − t_ref,i)² s.t. W t = w, t_min ≤ t ≤ t_max.
- LP: min cᵀ t s.t. the same constraints.
- PINV: t = Wᵀ (W Wᵀ)⁻¹ w, no bounds.

Method (exact active sets, no iteration tolerance):

1. The active set the last verified solve ended with (kept in the work arrays; at first none)
   is tried: the QP's optimum with those cables held at their bounds (with none held, the closed
   form t_ref + D⁻¹Wᵀ(W D⁻¹Wᵀ)⁻¹(w − W t_ref), D = diag ρ), or the LP's vertex with exactly n
   free cables. It is returned when it satisfies the optimality conditions (the free cables
   within their bounds, every held cable's multiplier of its bound's sign; for the LP by a margin
   that makes the vertex the unique optimum): the same solution, to round-off, as steps 2–3
   give, which run otherwise. A control loop's active set changes seldom from one period to the
   next, so most periods end here.
2. Otherwise the least-violation problem min ½‖W t − w‖² over the box is solved by a primal
   active set (Lawson–Hanson style: from the vertex t = t_min, the free cables' columns stay
   linearly independent, each step a Householder least-squares solve). Its minimiser t* gives the
   reachable wrench w* = W t*, unique. This is also the feasible starting point of step 3.
3. The original objective is minimised over W t = w*, t_min ≤ t ≤ t_max by a primal active set in
   the null space of the free cables' columns (kept of full row rank n): for the QP the
   reduced Newton step, for the LP the projected cost direction (from a vertex: the simplex
   method). The LP lands on the optimal vertex where it is unique; on a degenerate LP it returns a
   point of the optimal face.

The outcome follows ``TensionSolver.solve`` and ``resolve_infeasible``: a least-violation residual
‖W t* − w‖ ≤ ``_CLEARLY_REACHABLE`` means the wrench is reachable (RESULT_OPTIMAL after the checks
RESIDUAL_TOL/BOUND_TOL); up to RESIDUAL_TOL it is on the edge (RESULT_EDGE, the tensions of
step 3 with w*); beyond it the fallback policy applies (least violation, clip, none, raise).
Near the edge (least-violation residuals within about BOUND_TOL of zero) DAQP's own tolerances may
classify a wrench differently from these exact solves; the tensions then differ by about BOUND_TOL.

Not covered: a structure matrix without full row rank (RESULT_FAILED where the wrench is
reachable), tension maps other than the identity (``build_tension_lp``'s torque variables: pass the
LP in tensions, as TensionSolver does). Cost per call from a cold start (8 cables, 6 DOF, one
core): QP 0.6 µs with no active bound, ~1.6 µs with some, ~5.5 µs out of reach; LP ~5 µs. A call
that ends at step 1 costs about what the closed form does (paper 001's minimum-torque LP, 4 cables
and 2 DOF: 0.35 µs against 1.9 µs cold).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from cablesim.compiled.tension_work import TensionWork, tension_work
from cablesim.control.tension_distribution import _CLEARLY_REACHABLE
from cablesim.control.tension_solution import BOUND_TOL, FALLBACKS, RESIDUAL_TOL
from cablesim.plugins import TENSION_FAMILIES

__all__ = [
    "FALLBACK_CLIP",
    "FALLBACK_LEAST_VIOLATION",
    "FALLBACK_NONE",
    "FALLBACK_RAISE",
    "METHOD_LP",
    "METHOD_PINV",
    "METHOD_QP",
    "RESULT_EDGE",
    "RESULT_FAILED",
    "RESULT_FALLBACK",
    "RESULT_OPTIMAL",
    "RESULT_RAISE",
    "TensionWork",
    "fallback_code",
    "method_code",
    "minimum_norm",
    "minimum_norm_in",
    "solve_distribution",
    "tension_work",
]

METHOD_QP = 0
METHOD_LP = 1
METHOD_PINV = 2

# in the order of cablesim.control.tension_solution.FALLBACKS
FALLBACK_RAISE = 0
FALLBACK_LEAST_VIOLATION = 1
FALLBACK_CLIP = 2
FALLBACK_NONE = 3

#: verified: residual ≤ RESIDUAL_TOL, bounds within BOUND_TOL (TensionSolver: status "optimal")
RESULT_OPTIMAL = 0
#: on the edge: only the least-violation solve meets the wrench (status "feasible",
#: fallback "least_violation", feasible)
RESULT_EDGE = 1
#: out of reach; the fallback's tensions are in t_out (feasible False, fallback = the policy)
RESULT_FALLBACK = 2
#: out of reach under "raise": t_out holds the least-violation tensions (InfeasibleTensions)
RESULT_RAISE = 3
#: reachable but no valid answer found (TensionSolverError)
RESULT_FAILED = 4

_METHOD_NAMES = TENSION_FAMILIES  # ("qp", "lp", "pinv"): METHOD_* in this order
_FALLBACK_NAMES = FALLBACKS  # FALLBACK_* in this order

# Bounds the iteration count of each active-set phase: every iteration adds or removes one bound,
# an LP visits a few vertices; a problem of m ≤ 16 cables needs far fewer than this.
_MAX_ITER_PER_CABLE = 20

# Relative size [-] below which a step component, a multiplier or a Gram–Schmidt remainder counts
# as zero: ~1e4 times the double precision unit round-off, the error of the few Householder and
# triangular solves that produce them.
_ZERO_REL = 1e-12


def method_code(name: str) -> int:
    """METHOD_* code of a method name ("qp", "lp", "pinv")."""
    return _METHOD_NAMES.index(name)


def fallback_code(name: str) -> int:
    """FALLBACK_* code of a fallback policy name (see FALLBACKS)."""
    return _FALLBACK_NAMES.index(name)


# --- small dense linear algebra -------------------------------------------------------------


@njit(cache=True)
def _cholesky_solve(K, k, b):
    """Solve K[:k, :k] x = b[:k] in place in b (K symmetric positive definite; K overwritten by
    its Cholesky factor L below the diagonal and 1/L_jj on it: one division per column, the
    substitutions multiply). Returns False if a pivot is not positive."""
    for j in range(k):
        s = K[j, j]
        for p in range(j):
            s -= K[j, p] * K[j, p]
        if not s > 0.0:
            return False
        inv = 1.0 / math.sqrt(s)
        K[j, j] = inv
        for i in range(j + 1, k):
            s = K[i, j]
            for p in range(j):
                s -= K[i, p] * K[j, p]
            K[i, j] = s * inv
    for i in range(k):
        s = b[i]
        for p in range(i):
            s -= K[i, p] * b[p]
        b[i] = s * K[i, i]
    for i in range(k - 1, -1, -1):
        s = b[i]
        for p in range(i + 1, k):
            s -= K[p, i] * b[p]
        b[i] = s * K[i, i]
    return True


@njit(cache=True)
def _householder(A, r, c, V, beta):
    """Householder QR of A[:r, :c] (r ≥ c) in place: R in the upper triangle of A, reflector j
    (I − beta[j] v vᵀ) in V[j:r, j]."""
    for j in range(c):
        s = 0.0
        for i in range(j, r):
            s += A[i, j] * A[i, j]
        normx = math.sqrt(s)
        if normx == 0.0:
            beta[j] = 0.0
            for i in range(j, r):
                V[i, j] = 0.0
            continue
        a = A[j, j]
        alpha = -normx if a >= 0.0 else normx
        v0 = a - alpha
        V[j, j] = v0
        vv = v0 * v0
        for i in range(j + 1, r):
            V[i, j] = A[i, j]
            vv += A[i, j] * A[i, j]
        bj = 2.0 / vv
        beta[j] = bj
        A[j, j] = alpha
        for i in range(j + 1, r):
            A[i, j] = 0.0
        for q in range(j + 1, c):
            s = 0.0
            for i in range(j, r):
                s += V[i, j] * A[i, q]
            s *= bj
            for i in range(j, r):
                A[i, q] -= s * V[i, j]


@njit(cache=True)
def _apply_qt(V, beta, r, c, x):
    """x[:r] ← Qᵀ x[:r] for the Q of :func:`_householder`."""
    for j in range(c):
        s = 0.0
        for i in range(j, r):
            s += V[i, j] * x[i]
        s *= beta[j]
        for i in range(j, r):
            x[i] -= s * V[i, j]


@njit(cache=True)
def _apply_q(V, beta, r, c, x):
    """x[:r] ← Q x[:r] for the Q of :func:`_householder`."""
    for j in range(c - 1, -1, -1):
        s = 0.0
        for i in range(j, r):
            s += V[i, j] * x[i]
        s *= beta[j]
        for i in range(j, r):
            x[i] -= s * V[i, j]


@njit(cache=True)
def _solve_r(A, k, b, x):
    """x[:k] ← R⁻¹ b[:k] for the upper triangle R of A[:k, :k] (back substitution)."""
    for q in range(k - 1, -1, -1):
        s = b[q]
        for qq in range(q + 1, k):
            s -= A[q, qq] * x[qq]
        x[q] = s / A[q, q]


@njit(cache=True)
def _solve_rt(A, k, x):
    """x[:k] ← R⁻ᵀ x[:k] in place for the upper triangle R of A[:k, :k] (forward
    substitution)."""
    for q in range(k):
        s = x[q]
        for qq in range(q):
            s -= A[qq, q] * x[qq]
        x[q] = s / A[q, q]


@njit(cache=True)
def _reduced_cost(W, i, gi, lam):
    """g_i − W_iᵀ λ: the multiplier of cable i's bound for the gradient entry ``gi`` and the
    multipliers λ (n,) of W t = w."""
    mu = gi
    for q in range(lam.shape[0]):
        mu -= W[q, i] * lam[q]
    return mu


@njit(cache=True)
def minimum_norm(W, w, t_out):
    """:func:`minimum_norm_in` with work arrays of its own (two allocations per call: for
    callers outside a control period)."""
    n = W.shape[0]
    _minimum_norm(W, w, t_out, np.empty((n, n)), np.empty(n))


@njit(cache=True)
def minimum_norm_in(W, w, t_out, work):
    """Minimum-norm tensions t = Wᵀ (W Wᵀ)⁻¹ w [N] into ``t_out``, shape (m,), for the structure
    matrix W, shape (n, m), of full row rank and the wrench w [N, N·m], shape (n,) (an n×n
    Cholesky solve; NaN where W Wᵀ is singular), in ``work``'s arrays (a
    :class:`~cablesim.compiled.tension_work.TensionWork` for W's shape: no allocation)."""
    _minimum_norm(W, w, t_out, work.G, work.y)


@njit(cache=True)
def _minimum_norm(W, w, t_out, G, y):
    """The minimum-norm solve of :func:`minimum_norm_in` with W Wᵀ in G (n, n) and the
    right-hand side in y (n,)."""
    n, m = W.shape
    for i in range(n):
        y[i] = w[i]
        for j in range(i + 1):
            s = 0.0
            for k in range(m):
                s += W[i, k] * W[j, k]
            G[i, j] = s
            G[j, i] = s
    if not _cholesky_solve(G, n, y):
        for k in range(m):
            t_out[k] = np.nan
        return
    for k in range(m):
        s = 0.0
        for i in range(n):
            s += W[i, k] * y[i]
        t_out[k] = s


@njit(cache=True)
def _residual(W, w, t, res):
    """res ← W t − w, shape (n,); returns ‖W t − w‖."""
    n, m = W.shape
    s2 = 0.0
    for i in range(n):
        s = -w[i]
        for k in range(m):
            s += W[i, k] * t[k]
        res[i] = s
        s2 += s * s
    return math.sqrt(s2)


# --- the active-set phases ------------------------------------------------------------------

# state of a cable in an active set: free, or held at its lower / upper bound
_FREE = 0
_AT_LOWER = 1
_AT_UPPER = 2


@njit(cache=True)
def _ratio_test(t, p, F, nf, lo, hi, alpha_max):
    """Largest step α ≤ alpha_max keeping t_F + α p_F within the bounds, and the blocking free
    position (−1 when none blocks)."""
    pmax = 0.0
    for a in range(nf):
        ap = abs(p[a])
        if ap > pmax:
            pmax = ap
    small = _ZERO_REL * pmax
    alpha = alpha_max
    block = -1
    for a in range(nf):
        i = F[a]
        pa = p[a]
        if pa < -small:
            r = (lo[i] - t[i]) / pa
        elif pa > small and hi[i] < np.inf:
            r = (hi[i] - t[i]) / pa
        else:
            continue
        if r < 0.0:
            r = 0.0
        if r < alpha:
            alpha = r
            block = a
    return alpha, block


@njit(cache=True)
def _step_to_bound(t, p, F, nf, lo, hi, alpha_max, state):
    """Move the free cables F along p by the largest step ≤ alpha_max that keeps them within
    their bounds, and hold the cable that blocks the step at its bound. Returns the blocking
    free position, −1 when the whole step was taken, −2 (t unchanged) when nothing bounds an
    unbounded step."""
    alpha, block = _ratio_test(t, p, F, nf, lo, hi, alpha_max)
    if block < 0 and alpha == np.inf:
        return -2
    for a in range(nf):
        t[F[a]] += alpha * p[a]
    if block >= 0:
        i = F[block]
        if p[block] < 0.0:
            t[i] = lo[i]
            state[i] = _AT_LOWER
        else:
            t[i] = hi[i]
            state[i] = _AT_UPPER
    return block


@njit(cache=True)
def _least_violation(W, w, lo, hi, t, state, res, work):
    """min ½‖W t − w‖² s.t. lo ≤ t ≤ hi from the vertex t = lo (all cables held at t_min).

    Writes t (m,), state (m,) (the final active set: the free cables' columns are linearly
    independent) and res = W t − w; returns (‖W t − w‖, iterations, ok). ``work``: a
    :class:`~cablesim.compiled.tension_work.TensionWork` (A, V, beta, p, F)."""
    n, m = W.shape
    A, V, beta, p, F = work.A, work.V, work.beta, work.p, work.F
    for i in range(m):
        t[i] = lo[i]
        state[i] = _AT_LOWER
    wscale = 0.0
    for i in range(n):
        wscale = max(wscale, abs(w[i]))
    at_min = True
    iterations = 0
    for _ in range(_MAX_ITER_PER_CABLE * m):
        iterations += 1
        r = _residual(W, w, t, res)
        nf = 0
        for i in range(m):
            if state[i] == _FREE:
                F[nf] = i
                nf += 1
        if not at_min and nf > 0:
            # least-squares step of the free cables: min ‖W_F p + res‖ (W_F = Q R, full rank)
            for a in range(nf):
                i = F[a]
                for k in range(n):
                    A[k, a] = W[k, i]
            _householder(A, n, nf, V, beta)
            for k in range(n):
                p[nf + k] = -res[k]
            x = p[nf:]
            _apply_qt(V, beta, n, nf, x)
            _solve_r(A, nf, x, p)
            if _step_to_bound(t, p, F, nf, lo, hi, 1.0, state) < 0:
                at_min = True
            continue
        if nf >= n or r == 0.0:
            return r, iterations, True
        # at the minimiser over the free cables: release the held cable whose gradient
        # g_i = W_iᵀ (W t − w) points most into the box
        best = 0.0
        pick = -1
        for i in range(m):
            if state[i] == _FREE or lo[i] == hi[i]:
                continue
            g = 0.0
            cn = 0.0
            for k in range(n):
                g += W[k, i] * res[k]
                cn += abs(W[k, i])
            tol = _ZERO_REL * cn * (r + wscale)
            score = -g if state[i] == _AT_LOWER else g
            if score > tol and score > best:
                best = score
                pick = i
        if pick < 0:
            return r, iterations, True
        state[pick] = _FREE
        at_min = False
    return _residual(W, w, t, res), iterations, False


@njit(cache=True)
def _objective_phase(method, W, wt, lo, hi, t_ref, rho, cost, t, state, work):
    """min of the QP or LP objective s.t. W t = W t₀, lo ≤ t ≤ hi, from the feasible t = t₀ with
    the active set ``state`` (free cables' columns linearly independent). Writes t and state;
    ``wt`` (n,) is the wrench the final correction step meets. Returns (iterations, ok).
    ``work``: a :class:`~cablesim.compiled.tension_work.TensionWork` (A, V, beta, p, F, U, g, h,
    K, Z, lam)."""
    n, m = W.shape
    A, V, beta, p, F, U = work.A, work.V, work.beta, work.p, work.F, work.U
    # Free cables: those free after the least-violation phase, plus held ones until their
    # columns span the wrench space (Gram–Schmidt on the columns; U holds the orthonormal basis).
    rank = 0
    for sweep in range(2):
        for i in range(m):
            if rank == n:
                break
            if (sweep == 0) != (state[i] == _FREE):
                continue
            cn = 0.0
            for k in range(n):
                U[k, rank] = W[k, i]
                cn += W[k, i] * W[k, i]
            for _ in range(2):
                for j in range(rank):
                    s = 0.0
                    for k in range(n):
                        s += U[k, j] * U[k, rank]
                    for k in range(n):
                        U[k, rank] -= s * U[k, j]
            s = 0.0
            for k in range(n):
                s += U[k, rank] * U[k, rank]
            if s > _ZERO_REL * cn:
                s = 1.0 / math.sqrt(s)
                for k in range(n):
                    U[k, rank] *= s
                rank += 1
                state[i] = _FREE
            elif sweep == 0:
                return 0, False  # the least-violation free columns must be independent
    if rank < n:
        return 0, False  # W has not full row rank
    g, h, K, Z, lam = work.g, work.h, work.K, work.Z, work.lam
    gscale = 0.0
    for i in range(m):
        gscale = max(gscale, abs(cost[i]) if method == 1 else rho[i] * max(abs(t_ref[i]), 1.0))
    at_min = False
    iterations = 0
    for _ in range(_MAX_ITER_PER_CABLE * m):
        iterations += 1
        nf = 0
        for i in range(m):
            if state[i] == _FREE:
                F[nf] = i
                nf += 1
        k = nf - n
        # W_Fᵀ = Q [R; 0]: the last k columns of Q span the null space of W_F
        for a in range(nf):
            i = F[a]
            for q in range(n):
                A[a, q] = W[q, i]
        _householder(A, nf, n, V, beta)
        for i in range(m):
            g[i] = cost[i] if method == 1 else rho[i] * (t[i] - t_ref[i])
        if not at_min:
            if k == 0:
                at_min = True
            else:
                for j in range(k):
                    x = Z[j]
                    for a in range(nf):
                        x[a] = 0.0
                    x[n + j] = 1.0
                    _apply_q(V, beta, nf, n, x)
                hn = 0.0
                gn = 0.0
                for j in range(k):
                    s = 0.0
                    for a in range(nf):
                        s += Z[j, a] * g[F[a]]
                    h[j] = s
                    hn = max(hn, abs(s))
                for a in range(nf):
                    gn = max(gn, abs(g[F[a]]))
                alpha_max = 1.0
                if method == 1:
                    # LP: the projected cost direction −Z Zᵀ c, to the next bound
                    if hn <= _ZERO_REL * gn:
                        at_min = True
                    else:
                        for j in range(k):
                            h[j] = -h[j]
                        alpha_max = np.inf
                else:
                    # QP: the reduced Newton step z = −(Zᵀ D Z)⁻¹ Zᵀ g
                    for j in range(k):
                        for jj in range(j + 1):
                            s = 0.0
                            for a in range(nf):
                                s += Z[j, a] * rho[F[a]] * Z[jj, a]
                            K[j, jj] = s
                            K[jj, j] = s
                        h[j] = -h[j]
                    if not _cholesky_solve(K, k, h):
                        return iterations, False
                if not at_min:
                    for a in range(nf):
                        s = 0.0
                        for j in range(k):
                            s += Z[j, a] * h[j]
                        p[a] = s
                    block = _step_to_bound(t, p, F, nf, lo, hi, alpha_max, state)
                    if block == -2:
                        return iterations, False  # unbounded LP
                    if block < 0:
                        at_min = True
                    continue
        # at the minimiser over the free cables: multipliers λ of W_Fᵀ λ = g_F (R λ = Q₁ᵀ g_F)
        for a in range(nf):
            p[a] = g[F[a]]
        _apply_qt(V, beta, nf, n, p)
        _solve_r(A, n, p, lam)
        best = 0.0
        pick = -1
        for i in range(m):
            if state[i] == _FREE or lo[i] == hi[i]:
                continue
            mu = _reduced_cost(W, i, g[i], lam)
            score = -mu if state[i] == _AT_LOWER else mu
            if score > _ZERO_REL * gscale and score > best:
                best = score
                pick = i
        if pick < 0:
            # final correction of the free cables to W t = wt: t_F += Q₁ R⁻ᵀ (wt − W t)
            for q in range(n):
                s = wt[q]
                for i in range(m):
                    s -= W[q, i] * t[i]
                p[q] = s
            _solve_rt(A, n, p)
            for a in range(n, nf):
                p[a] = 0.0
            _apply_q(V, beta, nf, n, p)
            for a in range(nf):
                t[F[a]] += p[a]
            return iterations, True
        state[pick] = _FREE
        at_min = False
    return iterations, False


# Margin [-], relative to the largest |cost|, by which every held cable's reduced cost must have
# the sign of its bound for a guessed LP vertex to be taken. Then the vertex is the LP's unique
# optimum (any other feasible point moves a held cable off its bound, which costs more), and it is
# the vertex the active-set phases end on: their zero is _ZERO_REL, a thousand times smaller, so
# they cannot stop elsewhere on a rounding error.
_UNIQUE_REL = 1e-9


@njit(cache=True)
def _lp_vertex(W, lo, hi, cost, t_out, work):
    """The LP part of :func:`_verified_guess`: the vertex of the n free cables ``work.F[:n]``
    for the free share ``work.res`` of the wrench, into ``t_out``, and its optimality test.

    A function of its own so that the QP's closed form, the common warm path, compiles as a
    smaller function (measured: the 8×6 QP's verified guess 0.44 → 0.37 µs a call)."""
    n, m = W.shape
    last, F, res = work.last, work.F, work.res
    # LP at a vertex: W_Fᵀ = Q R (n × n); W_F t_F = res by Rᵀ z = res, t_F = Q z; multipliers
    # W_Fᵀ λ = c_F by R λ = Qᵀ c_F; reduced costs c − Wᵀ λ of the held cables
    A, V, beta, p, lam = work.A, work.V, work.beta, work.p, work.lam
    rscale = 0.0
    for a in range(n):
        k = F[a]
        for q in range(n):
            A[a, q] = W[q, k]
            rscale = max(rscale, abs(W[q, k]))
    _householder(A, n, n, V, beta)
    for q in range(n):
        if not abs(A[q, q]) > _ZERO_REL * rscale:
            return False  # the free columns are (nearly) dependent: no vertex
    for q in range(n):
        p[q] = res[q]
    _solve_rt(A, n, p)
    _apply_q(V, beta, n, n, p)
    for a in range(n):
        k = F[a]
        t_out[k] = p[a]
        if not (lo[k] <= p[a] <= hi[k]):
            return False
    gscale = 0.0
    for a in range(n):
        p[a] = cost[F[a]]
    for k in range(m):
        gscale = max(gscale, abs(cost[k]))
    _apply_qt(V, beta, n, n, p)
    _solve_r(A, n, p, lam)
    for k in range(m):
        if last[k] == _FREE or lo[k] == hi[k]:
            continue
        mu = _reduced_cost(W, k, cost[k], lam)
        score = mu if last[k] == _AT_LOWER else -mu
        if not score > _UNIQUE_REL * gscale:
            return False
    return True


@njit(cache=True)
def _verified_guess(method, W, w, lo, hi, t_ref, rho, cost, t_out, work):
    """The optimum for the active set ``work.last`` (the last verified solve's), into ``t_out``,
    when it satisfies the QP's or LP's optimality conditions: the free cables meet W t = w within
    their bounds, and the multiplier of every held cable has the sign of its bound (LP: by the
    margin ``_UNIQUE_REL``, with exactly n free cables: a vertex). Returns whether it does.

    Where it does, ``t_out`` is the solution the active-set phases give, to round-off: the QP's
    optimum is unique (ρ > 0: strictly convex), and so is the LP's at a vertex with these margins.
    With every cable free this is the QP's closed form t_ref + D⁻¹Wᵀ(W D⁻¹ Wᵀ)⁻¹(w − W t_ref)
    (D = diag ρ). Writes ``work``'s F, res, g (1/ρ), G, A, V, beta, p and lam."""
    n, m = W.shape
    last, F, res = work.last, work.F, work.res
    qp = method == METHOD_QP
    nf = 0
    for k in range(m):
        held = last[k]
        if held == _FREE:
            F[nf] = k
            nf += 1
            t_out[k] = t_ref[k] if qp else 0.0
        elif held == _AT_LOWER:
            t_out[k] = lo[k]
        else:
            t_out[k] = hi[k]
        if not np.isfinite(t_out[k]):
            return False
    if nf < n or (not qp and nf != n):
        return False
    # the free cables' share of the wrench: res = w − W t₀ (t₀ the held bounds, the free t_ref)
    for i in range(n):
        s = w[i]
        for k in range(m):
            s -= W[i, k] * t_out[k]
        res[i] = s
    if qp:
        # t_F = t_ref,F + D_F⁻¹ W_Fᵀ y with (W_F D_F⁻¹ W_Fᵀ) y = res; multipliers of the held
        # cables ρ (t − t_ref) − Wᵀ y (≥ 0 at a lower bound, ≤ 0 at an upper one)
        G, inv = work.G, work.g
        for k in range(m):
            inv[k] = 1.0 / rho[k]
        if nf == m:
            # every cable free (the common case): contiguous rows, no index list
            for i in range(n):
                for j in range(i + 1):
                    s = 0.0
                    for k in range(m):
                        s += W[i, k] * W[j, k] * inv[k]
                    G[i, j] = s
                    G[j, i] = s
        else:
            for i in range(n):
                for j in range(i + 1):
                    s = 0.0
                    for a in range(nf):
                        k = F[a]
                        s += W[i, k] * W[j, k] * inv[k]
                    G[i, j] = s
                    G[j, i] = s
        if not _cholesky_solve(G, n, res):
            return False
        for k in range(m):
            s = 0.0
            for i in range(n):
                s += W[i, k] * res[i]
            if last[k] == _FREE:
                tk = t_ref[k] + s * inv[k]
                t_out[k] = tk
                if not (lo[k] <= tk <= hi[k]):
                    return False
            elif lo[k] != hi[k]:
                mu = rho[k] * (t_out[k] - t_ref[k]) - s
                if not (mu >= 0.0 if last[k] == _AT_LOWER else mu <= 0.0):
                    return False
        return True
    return _lp_vertex(W, lo, hi, cost, t_out, work)


@njit(cache=True, inline="always")  # small: inlined where solve_distribution calls it
def _checks(W, w, t, lo, hi, res):
    """(‖W t − w‖, worst bound violation) of t, as TensionSolver.solve checks them."""
    r = _residual(W, w, t, res)
    worst = -np.inf
    for i in range(t.shape[0]):
        worst = max(worst, lo[i] - t[i], t[i] - hi[i])
    if not (r == r):
        r = np.inf
    return r, worst


@njit(cache=True)
def solve_distribution(method, fallback, W, w, t_min, t_max, t_ref, rho, cost, t_out, info, work):
    """Tension distribution of ``TensionSolver.solve`` (DAQP) with its fallback handling.

    Args:
        method: METHOD_QP, METHOD_LP or METHOD_PINV.
        fallback: FALLBACK_RAISE, FALLBACK_LEAST_VIOLATION, FALLBACK_CLIP or FALLBACK_NONE.
        W: structure matrix, shape (n, m), m ≤ 16.
        w: wrench [N, N·m], shape (n,).
        t_min, t_max: tension bounds [N], shape (m,), t_min ≤ t_max, t_min finite (t_max may be
            inf).
        t_ref, rho: QP target [N] and weights ρ > 0, shape (m,)
            (min ½ Σ ρ_i (t_i − t_ref,i)²).
        cost: LP cost, shape (m,) (min costᵀ t); its clip fallback uses the midpoint of the bounds
            (t_min where t_max is inf) as the reference, as Python does.
        t_out: tensions [N], shape (m,), written (NaN under FALLBACK_NONE out of reach).
        info: shape (2,), written: [‖W t − w‖ [N, N·m], active-set iterations].
        work: a :class:`~cablesim.compiled.tension_work.TensionWork` made for W's shape (n, m)
            (:func:`~cablesim.compiled.tension_work.tension_work`): every intermediate of the
            solve, overwritten (the solve allocates nothing).

    Returns:
        RESULT_OPTIMAL, RESULT_EDGE, RESULT_FALLBACK, RESULT_RAISE or RESULT_FAILED. PINV always
        gives RESULT_OPTIMAL (the caller checks the bounds).
    """
    n, m = W.shape
    if work.res.shape[0] != n or work.t.shape[0] != m:
        raise ValueError("solve_distribution: work arrays not made for W's shape")
    res = work.res
    if method == 2:
        minimum_norm_in(W, w, t_out, work)
        info[0] = _residual(W, w, t_out, res)
        info[1] = 0.0
        return RESULT_OPTIMAL
    for i in range(n):
        if not np.isfinite(w[i]):
            for k in range(m):
                t_out[k] = np.nan
            info[0] = np.nan
            info[1] = 0.0
            return RESULT_FAILED
    # the last verified solve's active set first (at the first call: no bound active, the QP's
    # closed form); taken only where it meets the optimality conditions
    if _verified_guess(method, W, w, t_min, t_max, t_ref, rho, cost, t_out, work):
        r, _ = _checks(W, w, t_out, t_min, t_max, res)
        info[0] = r
        info[1] = 0.0
        if r <= RESIDUAL_TOL:
            return RESULT_OPTIMAL
    # least violation, then the objective over the reachable wrench
    t, state, wt = work.t, work.state, work.wt
    r_lv, it1, ok1 = _least_violation(W, w, t_min, t_max, t, state, res, work)
    reachable = r_lv <= _CLEARLY_REACHABLE
    if reachable:
        for i in range(n):
            wt[i] = w[i]
    else:
        for i in range(n):
            wt[i] = res[i] + w[i]  # W t*
    it2, ok2 = _objective_phase(method, W, wt, t_min, t_max, t_ref, rho, cost, t, state, work)
    info[1] = it1 + it2
    if not ok1:
        for k in range(m):
            t_out[k] = t[k]
        info[0] = _residual(W, w, t_out, res)
        return RESULT_FAILED
    r, worst = _checks(W, wt, t, t_min, t_max, res)
    if not (ok2 and r <= RESIDUAL_TOL and worst <= BOUND_TOL):
        # the objective phase failed: the least-violation tensions stand (as in Python, whose
        # second DAQP solve must pass the same checks)
        _least_violation(W, w, t_min, t_max, t, state, res, work)
    for k in range(m):
        t_out[k] = t[k]
    r = _residual(W, w, t_out, res)
    info[0] = r
    if reachable:
        verified = ok2 and r <= RESIDUAL_TOL and worst <= BOUND_TOL
        if verified:
            for k in range(m):
                work.last[k] = state[k]
        return RESULT_OPTIMAL if verified else RESULT_FAILED
    if r_lv <= RESIDUAL_TOL:
        return RESULT_EDGE
    if fallback == FALLBACK_RAISE:
        return RESULT_RAISE
    if fallback == FALLBACK_LEAST_VIOLATION:
        return RESULT_FALLBACK
    if fallback == FALLBACK_CLIP:
        # clip(ref + W⁺ (w − W ref)) with ref the QP target (LP: the midpoint of the bounds)
        ref = work.ref
        for k in range(m):
            if method == 0:
                ref[k] = t_ref[k]
            elif t_max[k] < np.inf:
                ref[k] = 0.5 * (t_min[k] + t_max[k])
            else:
                ref[k] = t_min[k]
        for i in range(n):
            s = w[i]
            for k in range(m):
                s -= W[i, k] * ref[k]
            wt[i] = s
        minimum_norm_in(W, wt, t_out, work)
        for k in range(m):
            t_out[k] = min(max(ref[k] + t_out[k], t_min[k]), t_max[k])
        info[0] = _residual(W, w, t_out, res)
        return RESULT_FALLBACK
    for k in range(m):
        t_out[k] = np.nan
    info[0] = r_lv
    return RESULT_FALLBACK
