"""The compiled distribution's first guess (the last verified active set), against the active-set
phases it stands in for: every cable free (the QP's closed form over contiguous rows), some
held, an active set that changes (the guess fails and the solve falls back), and the LP's
vertex."""

from __future__ import annotations

import numpy as np
import pytest

from cablesim.compiled.tension import (
    FALLBACK_RAISE,
    METHOD_LP,
    METHOD_QP,
    RESULT_OPTIMAL,
    solve_distribution,
)
from cablesim.compiled.tension_work import tension_work

# [N] the guess and the active-set phases solve the same linear systems by different
# factorisations (Cholesky of W D⁻¹ Wᵀ against Householder QR of the null space): their
# answers agree to a few hundred ulps of the ~10³ N tensions
AGREE_TOL = 1e-9

_AT_UPPER = 2  # tension.py's state code: an active set no bounded problem here ends with


def _layout(rng: np.random.Generator, n: int = 6, m: int = 8) -> np.ndarray:
    """A structure matrix of full row rank with columns of unit force part."""
    W = rng.normal(size=(n, m))
    W[: min(n, 3)] /= np.linalg.norm(W[: min(n, 3)], axis=0)
    return W


def _solve(method, W, w, lo, hi, t_ref, rho, cost, work):
    m = W.shape[1]
    t = np.zeros(m)
    info = np.zeros(2)
    code = solve_distribution(method, FALLBACK_RAISE, W, w, lo, hi, t_ref, rho, cost, t, info, work)
    return code, t, info


def _cold(method, W, w, lo, hi, t_ref, rho, cost):
    """The active-set phases alone: a work whose last active set (every cable at its upper
    bound) cannot be verified."""
    work = tension_work(*W.shape)
    work.last[:] = _AT_UPPER
    return _solve(method, W, w, lo, hi, t_ref, rho, cost, work)


@pytest.mark.parametrize("shape", [(6, 8), (3, 4)])
def test_qp_guess_free_held_and_changing(shape: tuple[int, int]) -> None:
    rng = np.random.default_rng(5)
    n, m = shape
    W = _layout(rng, n, m)
    lo, hi = np.full(m, 10.0), np.full(m, 1000.0)
    t_ref = np.full(m, 300.0)
    rho = rng.uniform(0.5, 2.0, m)
    cost = np.ones(m)
    work = tension_work(n, m)
    # 1. near the target: every cable free, the closed form (no active-set iteration)
    w = W @ (t_ref + rng.uniform(-50.0, 50.0, m))
    code, t, info = _solve(METHOD_QP, W, w, lo, hi, t_ref, rho, cost, work)
    assert code == RESULT_OPTIMAL and info[1] == 0.0
    assert np.all(t > lo) and np.all(t < hi)
    code_c, t_c, info_c = _cold(METHOD_QP, W, w, lo, hi, t_ref, rho, cost)
    assert code_c == RESULT_OPTIMAL and info_c[1] > 0.0
    np.testing.assert_allclose(t, t_c, rtol=0.0, atol=AGREE_TOL)
    # 2. a target that puts cable 0 below its bound (the wrench stays reachable): the all-free
    # guess fails, the solve falls back to the active-set phases and ends with a cable held
    t_ref2 = t_ref.copy()
    t_ref2[0] = -2000.0
    w2 = W @ t_ref
    code, t2, info = _solve(METHOD_QP, W, w2, lo, hi, t_ref2, rho, cost, work)
    assert code == RESULT_OPTIMAL and info[1] > 0.0
    assert np.any(t2 == lo) or np.any(t2 == hi)  # a bound active
    _, t2_c, _ = _cold(METHOD_QP, W, w2, lo, hi, t_ref2, rho, cost)
    np.testing.assert_allclose(t2, t2_c, rtol=0.0, atol=AGREE_TOL)
    # 3. the same problem again: the held active set is taken (no iteration), same answer
    code, t3, info = _solve(METHOD_QP, W, w2, lo, hi, t_ref2, rho, cost, work)
    assert code == RESULT_OPTIMAL and info[1] == 0.0
    np.testing.assert_allclose(t3, t2_c, rtol=0.0, atol=AGREE_TOL)
    # 4. the first problem again: the held cable's multiplier has the wrong sign, fall back
    code, t4, info = _solve(METHOD_QP, W, w, lo, hi, t_ref, rho, cost, work)
    assert code == RESULT_OPTIMAL and info[1] > 0.0
    np.testing.assert_allclose(t4, t_c, rtol=0.0, atol=AGREE_TOL)


def test_lp_vertex_guess_and_fallback() -> None:
    rng = np.random.default_rng(7)
    n, m = 2, 4
    W = _layout(rng, n, m)
    lo, hi = np.zeros(m), np.full(m, 2000.0)
    rho, t_ref = np.ones(m), np.zeros(m)
    cost = rng.uniform(0.5, 2.0, m)
    w = W @ rng.uniform(100.0, 500.0, m)
    work = tension_work(n, m)
    code, t1, info = _solve(METHOD_LP, W, w, lo, hi, t_ref, rho, cost, work)
    assert code == RESULT_OPTIMAL
    # the same LP again: the vertex it ended on is verified and taken
    code, t2, info = _solve(METHOD_LP, W, w, lo, hi, t_ref, rho, cost, work)
    assert code == RESULT_OPTIMAL and info[1] == 0.0
    np.testing.assert_allclose(t2, t1, rtol=0.0, atol=AGREE_TOL)
    # costs that make the free cables dearer: that vertex is no longer optimal, fall back
    free = t1 > lo
    cost2 = np.where(free, 10.0, 0.1) * cost
    code, t3, info = _solve(METHOD_LP, W, w, lo, hi, t_ref, rho, cost2, work)
    assert code == RESULT_OPTIMAL and info[1] > 0.0
    _, t3_c, _ = _cold(METHOD_LP, W, w, lo, hi, t_ref, rho, cost2)
    assert cost2 @ t3 == pytest.approx(cost2 @ t3_c, rel=1e-12)
    assert cost2 @ t3 < cost2 @ t1
