"""The compiled tension distribution against the Python TensionSolver (DAQP), scipy's HiGHS LP
and bounded least squares, quadprog, numpy's lstsq and the hand-solved reference problems, on
structure matrices of real cable layouts (planar point 4×2, planar 4×3, spatial 8×6) and on the
problems the scenarios' controllers solve period by period."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import quadprog
from scipy.optimize import linprog, lsq_linear
from scipy.spatial.transform import Rotation

from cablesim.compiled.tension import (
    FALLBACK_CLIP,
    FALLBACK_LEAST_VIOLATION,
    FALLBACK_NONE,
    FALLBACK_RAISE,
    METHOD_LP,
    METHOD_PINV,
    METHOD_QP,
    RESULT_EDGE,
    RESULT_FAILED,
    RESULT_FALLBACK,
    RESULT_OPTIMAL,
    RESULT_RAISE,
    fallback_code,
    method_code,
    minimum_norm,
    solve_distribution,
    tension_work,
)
from cablesim.control.reference_problems import (
    PLANAR_ATTACHMENTS,
    SPATIAL_ANCHORS,
    SPATIAL_ATTACHMENTS,
    SQUARE_ANCHORS,
    lp_problems,
    planar_structure_matrix,
    point_structure_matrix,
    qp_problems,
    spatial_structure_matrix,
)
from cablesim.control.tension_problem import default_reference_tension
from cablesim.control.tension_solution import BOUND_TOL, FALLBACKS, RESIDUAL_TOL
from cablesim.control.tension_solver import TensionSolver
from cablesim.exceptions import InfeasibleTensions
from cablesim.runner import prepare_run
from cablesim.scenario import load_scenario

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"

# Both DAQP (dual active set) and the kernel (primal active set) reach a QP optimum by factorising
# the active constraints: the error is round-off, ~1e-13 N at tensions of 1–1000 N through
# conditions of ~100 (observed: 4e-12 N); 1e-9 N leaves three orders of margin.
ACTIVE_SET_TOL = 1e-9
# A vertex by a basis solve (HiGHS's simplex, the kernel's active set): round-off, as above.
VERTEX_TOL = 1e-9
# DAQP solves an LP by proximal-point outer iterations that stop near, not on, the vertex: ~1e-8 N
# here, but 1.3e-5 N (objective 3.4e-5 above HiGHS's) with a cable whose bounds coincide. The
# kernel is held to HiGHS's vertex (VERTEX_TOL) and to DAQP's only within this.
DAQP_LP_TOL = 1e-4
# Relative agreement of LP objectives (kernel vs HiGHS): round-off of a sum of m ≤ 8 products at
# the vertex, with HiGHS's own basis solve; 1e-10 relative.
OBJECTIVE_RTOL = 1e-10
# Least-violation residual ‖W t − w‖ [N, N·m] against scipy's BVLS (an exact active set at
# tol = 1e-15): round-off of the two least-squares solves (observed 1e-13); 1e-10.
LV_RESIDUAL_TOL = 1e-10
# The exact reference of the second least-violation stage (the objective over W t = w*) puts the
# tensions on a face of the box where the constraints are degenerate; quadprog/HiGHS declare it
# inconsistent at w* unless the bounds are relaxed by REFERENCE_RELAX [N]; the relaxed optimum
# moves by up to ~100× that on these layouts (observed 4e-8 N). BOUND_TOL is the accuracy the
# tension checks accept.
REFERENCE_RELAX = 1e-9
LV_REFERENCE_TOL = BOUND_TOL
# DAQP's least-violation QP has a singular Hessian: its proximal iterations stop with W t* within
# ~1e-11 of the exact projection (observed excess residual 2.5e-11), but the tensions of that
# approximate reachable wrench, where the second stage is degenerate, move by up to 1e-3 N
# (observed 8e-4 N on the spatial layout, 2e-9 N median). The kernel's residual may not exceed
# DAQP's by more than round-off (LV_RESIDUAL_TOL); its tensions are checked against the exact
# reference above, and against DAQP's only to this size.
DAQP_LV_TENSION_TOL = 1e-2
# The clip fallback: t_ref + W⁺(w − W t_ref) by an n×n Gram solve (kernel) against numpy's SVD
# lstsq (Python), then clipped: round-off of both, 1e-9 N.
CLIP_TOL = 1e-9
# Minimum-norm tensions: Cholesky of W Wᵀ against numpy's SVD lstsq, both backward stable:
# ~1e-14 relative at conditions of ~10–100; 1e-11 relative.
PINV_RTOL = 1e-11
# Wrench residual ‖W t − w‖ [N, N·m] of a reachable solve: the final correction onto W t = w
# leaves the round-off of an n×n triangular solve, ~1e-12 at tensions of 1e3 N; 1e-9.
SOLVED_RESIDUAL = 1e-9
# How far [N] a free cable may sit beyond its bound: that correction moves the free tensions by
# about the residual before it (round-off, ~1e-12 N); 1e-10 N.
BOUND_ROUNDOFF = 1e-10
# HiGHS's vertex counts as the unique optimum when n cables are farther than its primal
# feasibility tolerance (1e-7 N) from their bounds and every other reduced cost exceeds 1e-6
# relative to the multipliers (far above its dual tolerance, 1e-7).
HIGHS_PRIMAL_TOL = 1e-7
UNIQUE_REDUCED_COST = 1e-6
# Distance [N, N·m] of the edge wrenches beyond the reachable set: between _CLEARLY_REACHABLE
# (1e-9) and RESIDUAL_TOL (1e-6); built as w* + d ν, whose least-violation residual is d up to the
# round-off of w* (~1e-13): relative 1e-4.
EDGE_DISTANCE = 1e-7
EDGE_RTOL = 1e-4

# Round-off of a residual W t − w computed in another order (numpy's matmul against the kernel's
# loops): m products and sums, each within a unit round-off of the largest term |W||t|.
EPS = np.finfo(float).eps


def _residual_roundoff(W: np.ndarray, t: np.ndarray) -> float:
    """4 m ε max(|W| |t|) [N, N·m]: the round-off of ‖W t − w‖ for tensions t, shape (m,)."""
    return 4.0 * W.shape[1] * EPS * float(np.max(np.abs(W) @ np.abs(t)))


# Per-cable bound spread of the random problems [N]
T_LOW, T_HIGH = 5.0, 300.0
SIZES = ["point_4x2", "planar_4x3", "spatial_8x6"]
N_RANDOM = 150


def _layout(size: str, rng: np.random.Generator) -> np.ndarray:
    """W, shape (n, m), at a random pose inside the layout's frame."""
    if size == "point_4x2":
        return point_structure_matrix(SQUARE_ANCHORS, rng.uniform(-0.7, 0.7, 2))
    if size == "planar_4x3":
        pose = np.array([*rng.uniform(-0.5, 0.5, 2), rng.uniform(-0.4, 0.4)])
        return planar_structure_matrix(SQUARE_ANCHORS, PLANAR_ATTACHMENTS, pose)
    rotation = Rotation.from_rotvec(rng.uniform(-0.3, 0.3, 3)).as_matrix()
    return spatial_structure_matrix(
        SPATIAL_ANCHORS, SPATIAL_ATTACHMENTS, rng.uniform(-0.4, 0.4, 3), rotation
    )


def _bounds(m: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    lo = rng.uniform(T_LOW, 3 * T_LOW, m)
    hi = lo + rng.uniform(0.3, 1.0, m) * (T_HIGH - T_LOW)
    return lo, hi


def _kernel(
    method: str,
    fallback: str,
    W: np.ndarray,
    w: np.ndarray,
    lo: np.ndarray,
    hi: np.ndarray,
    t_ref: np.ndarray,
    rho: np.ndarray,
    cost: np.ndarray,
    work: object = None,
) -> tuple[int, np.ndarray, np.ndarray]:
    """(result code, tensions, info) of the kernel; ``work``: the work arrays to reuse (as a
    controller's kernel does from period to period), fresh ones by default."""
    m = W.shape[1]
    out = np.full(m, -1.0)
    info = np.full(2, -1.0)
    code = solve_distribution(
        method_code(method),
        fallback_code(fallback),
        W,
        w,
        lo,
        hi,
        t_ref,
        rho,
        cost,
        out,
        info,
        tension_work(*W.shape) if work is None else work,
    )
    return code, out, info


def _python(solver: TensionSolver, W: np.ndarray, w: np.ndarray, fallback: str | None = None):
    """(expected result code, tensions) of TensionSolver.solve."""
    try:
        sol = solver.solve(W, w, fallback=fallback)
    except InfeasibleTensions as exc:
        return RESULT_RAISE, exc.solution.tensions
    if sol.feasible and sol.fallback is None:
        assert sol.status == "optimal"
        return RESULT_OPTIMAL, sol.tensions
    if sol.feasible:
        assert sol.status == "feasible" and sol.fallback == "least_violation"
        return RESULT_EDGE, sol.tensions
    assert sol.status == "infeasible"
    return RESULT_FALLBACK, sol.tensions


def _qp_reference(W, b, lo, hi, t_ref, rho, relax=0.0):
    """quadprog's min ½ Σ ρ (t − t_ref)² s.t. W t = b, lo − relax ≤ t ≤ hi + relax."""
    m = W.shape[1]
    finite = np.isfinite(hi)
    C = np.hstack([W.T, np.eye(m), -np.eye(m)[:, finite]])
    rhs = np.concatenate([b, lo - relax, -(hi[finite] + relax)])
    return quadprog.solve_qp(np.diag(rho), rho * t_ref, C, rhs, meq=W.shape[0])[0]


def _lp_reference(W, b, lo, hi, cost, relax=0.0):
    """HiGHS dual simplex: min costᵀ t s.t. W t = b, lo − relax ≤ t ≤ hi + relax."""
    bounds = list(zip(lo - relax, hi + relax, strict=True))
    res = linprog(cost, A_eq=W, b_eq=b, bounds=bounds, method="highs-ds")
    assert res.status == 0, res.message
    return res


# --- pseudo-inverse ----------------------------------------------------------------------------


@pytest.mark.parametrize("size", SIZES)
def test_minimum_norm_matches_lstsq(size: str) -> None:
    rng = np.random.default_rng(1)
    for _ in range(50):
        W = _layout(size, rng)
        w = rng.normal(size=W.shape[0]) * 100.0
        t = np.empty(W.shape[1])
        minimum_norm(W, w, t)
        expected = np.linalg.lstsq(W, w, rcond=None)[0]
        np.testing.assert_allclose(t, expected, rtol=0, atol=PINV_RTOL * np.max(np.abs(expected)))
        code, out, info = _kernel("pinv", "none", W, w, *_bounds(W.shape[1], rng), *[t] * 3)
        assert code == RESULT_OPTIMAL and np.array_equal(out, t)
        assert info[0] == pytest.approx(np.linalg.norm(W @ t - w), abs=_residual_roundoff(W, t))
        assert info[1] == 0.0


def test_method_codes_follow_the_python_names() -> None:
    assert [fallback_code(f) for f in FALLBACKS] == [
        FALLBACK_RAISE,
        FALLBACK_LEAST_VIOLATION,
        FALLBACK_CLIP,
        FALLBACK_NONE,
    ]
    assert [method_code(m) for m in ("qp", "lp", "pinv")] == [METHOD_QP, METHOD_LP, METHOD_PINV]


# --- feasible problems ---------------------------------------------------------------------------


@pytest.mark.parametrize("size", SIZES)
def test_feasible_qp_matches_daqp(size: str) -> None:
    """Random bounds, targets, weights and wrenches W t₀ (t₀ within the bounds, so reachable):
    the exact QP optimum of DAQP, with bounds active or not."""
    rng = np.random.default_rng(2)
    active = 0
    for k in range(N_RANDOM):
        W = _layout(size, rng)
        n, m = W.shape
        lo, hi = _bounds(m, rng)
        t_ref = rng.uniform(lo - 20.0, hi + 20.0) if k % 2 else default_reference_tension(lo, hi)
        rho = rng.uniform(0.5, 2.0, m) if k % 3 else np.ones(m)
        w = W @ rng.uniform(lo, hi)
        solver = TensionSolver(m, n, lo, hi, t_ref=t_ref, weights=rho)
        expected_code, expected = _python(solver, W, w)
        assert expected_code == RESULT_OPTIMAL
        code, t, info = _kernel("qp", "raise", W, w, lo, hi, t_ref, rho, rho)
        assert code == RESULT_OPTIMAL, k
        np.testing.assert_allclose(t, expected, rtol=0, atol=ACTIVE_SET_TOL, err_msg=f"case {k}")
        assert info[0] == pytest.approx(np.linalg.norm(W @ t - w), abs=_residual_roundoff(W, t))
        assert info[0] <= SOLVED_RESIDUAL
        active += bool(np.any(t <= lo + BOUND_TOL) or np.any(t >= hi - BOUND_TOL))
    assert active > N_RANDOM // 10  # the active-set path is exercised, not only the closed form


def _unique_vertex(res, lo: np.ndarray, hi: np.ndarray, n: int) -> bool:
    """HiGHS's optimum is the unique one: n cables strictly inside their bounds (a nondegenerate
    vertex) and every other cable's reduced cost clearly nonzero."""
    x = res.x
    margin = UNIQUE_REDUCED_COST * (1.0 + np.max(np.abs(res.eqlin.marginals)))
    inside = (x > lo + HIGHS_PRIMAL_TOL) & (x < hi - HIGHS_PRIMAL_TOL)
    reduced = np.abs(res.lower.marginals) + np.abs(res.upper.marginals)
    return int(inside.sum()) == n and bool(np.all(reduced[~inside] > margin))


def _check_lp(W, w, lo, hi, cost, t, expected, label) -> bool:
    """The kernel's LP answer ``t`` against HiGHS (the optimal value; the vertex where it is the
    unique optimum) and DAQP's ``expected``; returns whether the optimum was unique."""
    n = W.shape[0]
    assert np.linalg.norm(W @ t - w) <= SOLVED_RESIDUAL, label
    assert np.all(t >= lo - BOUND_ROUNDOFF) and np.all(t <= hi + BOUND_ROUNDOFF), label
    res = _lp_reference(W, w, lo, hi, cost)
    assert cost @ t == pytest.approx(res.fun, rel=OBJECTIVE_RTOL, abs=0.0), label
    if not _unique_vertex(res, lo, hi, n):
        return False
    np.testing.assert_allclose(t, res.x, rtol=0, atol=VERTEX_TOL, err_msg=label)
    np.testing.assert_allclose(t, expected, rtol=0, atol=DAQP_LP_TOL, err_msg=label)
    return True


@pytest.mark.parametrize("size", SIZES)
def test_feasible_lp_matches_highs_and_daqp(size: str) -> None:
    """Positive costs (as min Σ t or min Σ r t): HiGHS's optimal value always, its vertex where
    it is the unique optimum, DAQP's answer to its LP accuracy."""
    rng = np.random.default_rng(3)
    unique = 0
    for k in range(N_RANDOM):
        W = _layout(size, rng)
        n, m = W.shape
        lo, hi = _bounds(m, rng)
        if k % 5 == 0:
            hi = np.full(m, np.inf)  # no upper limit (paper 001's LP)
        cost = np.ones(m) if k % 2 else rng.uniform(0.5, 2.0, m)
        w = W @ rng.uniform(lo, np.minimum(hi, 10 * T_HIGH))
        code, t, info = _kernel("lp", "raise", W, w, lo, hi, lo, cost, cost)
        assert code == RESULT_OPTIMAL, k
        assert info[0] == pytest.approx(np.linalg.norm(W @ t - w), abs=_residual_roundoff(W, t))
        solver = TensionSolver(m, n, lo, hi, method="lp", cost=cost)
        expected_code, expected = _python(solver, W, w)
        assert expected_code == RESULT_OPTIMAL
        unique += _check_lp(W, w, lo, hi, cost, t, expected, f"case {k}")
    assert unique > N_RANDOM // 2


# --- warm start: the last period's active set ----------------------------------------------------

# periods of the path of test_warm_start_along_a_path
N_PATH = 200


def _path_layout(size: str, s: float) -> np.ndarray:
    """W, shape (n, m), at the pose a fraction s ∈ [0, 1] along a straight move of the layout."""
    if size == "point_4x2":
        return point_structure_matrix(SQUARE_ANCHORS, np.array([-0.5 + s, 0.3 - 0.6 * s]))
    if size == "planar_4x3":
        pose = np.array([-0.4 + 0.8 * s, 0.2, -0.3 + 0.6 * s])
        return planar_structure_matrix(SQUARE_ANCHORS, PLANAR_ATTACHMENTS, pose)
    rotation = Rotation.from_rotvec([0.2 * s, -0.1, 0.3 * s]).as_matrix()
    position = np.array([-0.3 + 0.6 * s, 0.1, 0.2 - 0.4 * s])
    return spatial_structure_matrix(SPATIAL_ANCHORS, SPATIAL_ATTACHMENTS, position, rotation)


@pytest.mark.parametrize("method", ["qp", "lp"])
@pytest.mark.parametrize("size", SIZES)
def test_warm_start_along_a_path(size: str, method: str) -> None:
    """One work reused period by period along a move, then across unrelated random problems: the
    last active set is taken where it is optimal (no active-set iteration: info[1] = 0) in most
    periods, and every answer is the independent reference's (quadprog's QP optimum; HiGHS's
    optimal value, and its vertex where that is the unique optimum)."""
    rng = np.random.default_rng(11)
    m = _path_layout(size, 0.0).shape[1]
    lo, hi = _bounds(m, rng)
    # a target below the bounds (QP: cables held at t_min); the LP's costs unequal
    t_ref = lo - 20.0
    rho = rng.uniform(0.5, 2.0, m)
    cost = rng.uniform(0.5, 2.0, m)
    ta, tb = rng.uniform(lo, hi), rng.uniform(lo, hi)
    work = tension_work(*_path_layout(size, 0.0).shape)
    warm = held = 0
    problems = []
    for k in range(N_PATH):
        s = k / (N_PATH - 1)
        W = _path_layout(size, s)
        problems.append((W, W @ ((1.0 - s) * ta + s * tb), lo, hi))
    for _ in range(N_RANDOM // 3):
        W = _layout(size, rng)
        rlo, rhi = _bounds(m, rng)
        problems.append((W, W @ rng.uniform(rlo, rhi), rlo, rhi))
    for k, (W, w, plo, phi) in enumerate(problems):
        ref = t_ref if method == "qp" else plo
        code, t, info = _kernel(method, "raise", W, w, plo, phi, ref, rho, cost, work)
        assert code == RESULT_OPTIMAL, k
        assert np.linalg.norm(W @ t - w) <= SOLVED_RESIDUAL, k
        if method == "qp":
            expected = _qp_reference(W, w, plo, phi, t_ref, rho)
            np.testing.assert_allclose(t, expected, rtol=0, atol=ACTIVE_SET_TOL, err_msg=f"{k}")
        else:
            res = _lp_reference(W, w, plo, phi, cost)
            assert cost @ t == pytest.approx(res.fun, rel=OBJECTIVE_RTOL, abs=0.0), k
            if _unique_vertex(res, plo, phi, W.shape[0]):
                np.testing.assert_allclose(t, res.x, rtol=0, atol=VERTEX_TOL, err_msg=f"{k}")
        if k < N_PATH and info[1] == 0.0:
            warm += 1
            held += bool(np.any(t <= plo + BOUND_TOL) or np.any(t >= phi - BOUND_TOL))
    assert warm > N_PATH // 2
    assert held > N_PATH // 2  # warm with bounds active: not only the QP's closed form


def test_fixed_cables_and_infinite_bounds() -> None:
    """t_min = t_max on some cables (a per-step torque limit that leaves no range), t_max = inf
    on others: the QP matches DAQP, the LP HiGHS."""
    rng = np.random.default_rng(4)
    for k in range(60):
        W = _layout("spatial_8x6", rng)
        n, m = W.shape
        lo, hi = _bounds(m, rng)
        fixed = rng.choice(m, 2, replace=False)
        hi[fixed] = lo[fixed] + 20.0 * rng.uniform(size=2)
        lo[fixed[0]] = hi[fixed[0]]
        hi[rng.choice(np.setdiff1d(np.arange(m), fixed), 2, replace=False)] = np.inf
        w = W @ rng.uniform(lo, np.minimum(hi, T_HIGH))
        ones = np.ones(m)
        for method in ("qp", "lp"):
            solver = TensionSolver(m, n, lo, hi, method=method)
            expected_code, expected = _python(solver, W, w)
            code, t, _ = _kernel(method, "raise", W, w, lo, hi, solver.t_ref, ones, ones)
            assert code == expected_code == RESULT_OPTIMAL
            assert t[fixed[0]] == lo[fixed[0]]
            if method == "qp":
                np.testing.assert_allclose(t, expected, rtol=0, atol=ACTIVE_SET_TOL)
            else:
                _check_lp(W, w, lo, hi, ones, t, expected, f"case {k}")


# --- out of reach: the fallback policies --------------------------------------------------------


def _out_of_reach(size: str, rng: np.random.Generator):
    """A random problem whose wrench lies beyond the reachable set (checked by BVLS)."""
    while True:
        W = _layout(size, rng)
        lo, hi = _bounds(W.shape[1], rng)
        w = W @ rng.uniform(lo, hi) + rng.normal(size=W.shape[0]) * 200.0
        lv = lsq_linear(W, w, bounds=(lo, hi), method="bvls", tol=1e-15)
        if np.linalg.norm(W @ lv.x - w) > 1e3 * RESIDUAL_TOL:
            return W, w, lo, hi, lv.x


@pytest.mark.parametrize("method", ["qp", "lp"])
@pytest.mark.parametrize("size", SIZES)
def test_out_of_reach_matches_python_fallbacks(size: str, method: str) -> None:
    """Every fallback policy: the result code ↔ Python's exception/status/fallback, the tensions
    (least violation: the exact lexicographic optimum, checked against BVLS + quadprog/HiGHS)."""
    rng = np.random.default_rng(5)
    worst_daqp = 0.0
    for k in range(40):
        W, w, lo, hi, t_bvls = _out_of_reach(size, rng)
        n, m = W.shape
        cost = np.ones(m)
        solver = TensionSolver(m, n, lo, hi, method=method, cost=cost)
        t_ref = solver.t_ref
        # exact reference: the objective over the reachable wrench w* = W t_bvls (unique)
        w_star = W @ t_bvls
        if method == "qp":
            reference = _qp_reference(W, w_star, lo, hi, t_ref, np.ones(m), REFERENCE_RELAX)
        else:
            reference = _lp_reference(W, w_star, lo, hi, cost, REFERENCE_RELAX).x
        residual = np.linalg.norm(W @ t_bvls - w)
        for fallback in FALLBACKS:
            expected_code, expected = _python(solver, W, w, fallback)
            code, t, info = _kernel(method, fallback, W, w, lo, hi, t_ref, np.ones(m), cost)
            assert code == expected_code, (k, fallback)
            if fallback == "none":
                assert code == RESULT_FALLBACK and np.all(np.isnan(t))
                assert np.all(np.isnan(expected))
                assert info[0] == pytest.approx(residual, abs=LV_RESIDUAL_TOL)
                continue
            if fallback == "clip":
                assert code == RESULT_FALLBACK
                np.testing.assert_allclose(t, expected, rtol=0, atol=CLIP_TOL)
                assert info[0] == pytest.approx(
                    np.linalg.norm(W @ t - w), abs=_residual_roundoff(W, t)
                )
                continue
            assert code == (RESULT_RAISE if fallback == "raise" else RESULT_FALLBACK)
            assert np.linalg.norm(W @ t - w) == pytest.approx(residual, abs=LV_RESIDUAL_TOL)
            assert info[0] == pytest.approx(np.linalg.norm(W @ t - w), abs=_residual_roundoff(W, t))
            assert np.all(t >= lo - BOUND_ROUNDOFF) and np.all(t <= hi + BOUND_ROUNDOFF)
            np.testing.assert_allclose(t, reference, rtol=0, atol=LV_REFERENCE_TOL)
            # DAQP's tensions may cross a bound by BOUND_TOL: the wrench moves by ≤ ‖W‖_F BOUND_TOL
            daqp_residual = np.linalg.norm(W @ expected - w)
            assert np.linalg.norm(W @ t - w) == pytest.approx(
                daqp_residual, abs=np.linalg.norm(W) * BOUND_TOL
            )
            worst_daqp = max(worst_daqp, float(np.max(np.abs(t - expected))))
    assert worst_daqp <= DAQP_LV_TENSION_TOL


@pytest.mark.parametrize("method", ["qp", "lp"])
def test_edge_of_the_reachable_set(method: str) -> None:
    """A wrench EDGE_DISTANCE beyond the reachable set (between _CLEARLY_REACHABLE and
    RESIDUAL_TOL): the exact least-violation tensions, flagged as on the edge.

    DAQP's least-violation residual is itself off by up to ~1e-5 here (proximal iterations, and a
    second stage that may cross a bound by BOUND_TOL), so the Python path calls these wrenches
    reachable, on the edge or out of reach case by case; its tensions agree to its accuracy."""
    rng = np.random.default_rng(6)
    python_codes = set()
    for _ in range(30):
        W, w_far, lo, hi, t_bvls = _out_of_reach("planar_4x3", rng)
        n, m = W.shape
        ones = np.ones(m)
        w_star = W @ t_bvls
        # the projection of every point of the segment [w*, w_far] onto the reachable set is w*
        w = w_star + EDGE_DISTANCE * (w_far - w_star) / np.linalg.norm(w_far - w_star)
        solver = TensionSolver(m, n, lo, hi, method=method)
        code, t, info = _kernel(method, "raise", W, w, lo, hi, solver.t_ref, ones, ones)
        assert code == RESULT_EDGE
        assert info[0] == pytest.approx(EDGE_DISTANCE, rel=EDGE_RTOL)
        assert np.all(t >= lo - BOUND_ROUNDOFF) and np.all(t <= hi + BOUND_ROUNDOFF)
        if method == "qp":
            reference = _qp_reference(W, w_star, lo, hi, solver.t_ref, ones, REFERENCE_RELAX)
        else:
            reference = _lp_reference(W, w_star, lo, hi, ones, REFERENCE_RELAX).x
        np.testing.assert_allclose(t, reference, rtol=0, atol=LV_REFERENCE_TOL)
        expected_code, expected = _python(solver, W, w, "raise")
        python_codes.add(expected_code)
        assert expected_code in (RESULT_OPTIMAL, RESULT_EDGE, RESULT_RAISE)
        np.testing.assert_allclose(t, expected, rtol=0, atol=DAQP_LV_TENSION_TOL)
    assert RESULT_EDGE in python_codes or method == "lp"


def test_non_finite_wrench_fails() -> None:
    W = _layout("planar_4x3", np.random.default_rng(7))
    lo, hi = np.full(4, 10.0), np.full(4, 100.0)
    for method in ("qp", "lp"):
        code, t, _ = _kernel(
            method, "least_violation", W, np.array([np.nan, 0, 0]), lo, hi, lo, lo, lo
        )
        assert code == RESULT_FAILED and np.all(np.isnan(t))


# --- reference problems (solutions by hand) ------------------------------------------------------


@pytest.mark.parametrize("ref", qp_problems(), ids=lambda r: r.name)
def test_reference_qp(ref) -> None:
    m = ref.W.shape[1]
    lo, hi = np.full(m, ref.t_min), np.full(m, ref.t_max)
    code, t, info = _kernel("qp", "raise", ref.W, ref.w, lo, hi, ref.t_ref, np.ones(m), lo)
    np.testing.assert_allclose(t, ref.expected, rtol=0, atol=ACTIVE_SET_TOL)
    if ref.feasible:
        assert code == RESULT_OPTIMAL and info[0] <= SOLVED_RESIDUAL
    else:
        assert code == RESULT_RAISE
        assert info[0] == pytest.approx(ref.expected_residual, abs=LV_RESIDUAL_TOL)
    assert np.flatnonzero(t <= lo + BOUND_TOL).tolist() == ref.active_lower
    assert np.flatnonzero(t >= hi - BOUND_TOL).tolist() == ref.active_upper


@pytest.mark.parametrize("ref", lp_problems(), ids=lambda r: r.name)
def test_reference_lp(ref) -> None:
    """The LPs in tensions: with the pulley map t = (τ − d)/r, min Σ τ is min Σ r t + const and the
    torque bounds x_min ≤ τ ≤ x_max are the tension bounds (x − d)/r (as ComputedTorque builds
    them)."""
    m = ref.W.shape[1]
    if ref.tension_map is None:
        scale, offset = np.ones(m), np.zeros(m)
    else:
        scale, offset = np.diag(ref.tension_map[0]), ref.tension_map[1]  # t = scale τ + offset
    lo = np.maximum(ref.t_min, scale * ref.x_min + offset)
    hi = np.minimum(ref.t_max, scale * ref.x_max + offset)
    cost = ref.cost / scale
    code, t, info = _kernel("lp", "raise", ref.W, ref.w, lo, hi, lo, np.ones(m), cost)
    if ref.feasible:
        assert code == RESULT_OPTIMAL
        np.testing.assert_allclose(t, scale * ref.expected_x + offset, rtol=0, atol=VERTEX_TOL)
    else:
        assert code == RESULT_RAISE
        lv = lsq_linear(ref.W, ref.w, bounds=(lo, hi), method="bvls", tol=1e-15)
        assert info[0] == pytest.approx(np.linalg.norm(ref.W @ lv.x - ref.w), abs=LV_RESIDUAL_TOL)


# --- the problems the scenarios' controllers solve -----------------------------------------------


@pytest.mark.parametrize(
    ("name", "periods", "tension", "extra"),
    [
        # ComputedTorque, LP 4×2 with per-step bounds
        ("trevisani2006_circle", 400, None, None),
        # a torque limit below the step's need: the first periods are out of reach
        ("trevisani2006_step", 300, {"fallback": "least_violation"}, {"torque_limit": 3.0}),
        ("trevisani2006_step", 300, {"method": "qp", "fallback": "clip"}, {"torque_limit": 3.0}),
        ("trevisani2006_step", 300, {"fallback": "raise"}, {"torque_limit": 3.0}),
        # CableSpacePD, QP 4×3
        ("khosravi2011_setpoint", 300, None, None),
        ("khosravi2011_setpoint", 300, {"t_max": 60.0}, None),
        # DecentralizedPD, QP 8×6 (and the LP)
        ("kntu_lspb_qp", 300, None, None),
        ("kntu_lspb_qp", 300, {"t_max": 15.0}, None),
        ("kntu_lspb_qp", 300, {"method": "lp"}, None),
    ],
)
def test_scenario_problems(
    name: str, periods: int, tension: dict | None, extra: dict | None, monkeypatch
) -> None:
    """Every TensionSolver.solve of the Python loop (controllers built as the scenario builds
    them, with the ``tension``/``extra`` options changed), replayed through the kernel."""
    calls: list[tuple] = []
    original = TensionSolver.solve

    def recording(self, W, w, t_min=None, t_max=None, fallback=None):
        W, w = np.array(W, dtype=float), np.array(w, dtype=float)
        try:
            sol = original(self, W, w, t_min, t_max, fallback)
        except InfeasibleTensions:
            calls.append((self, W, w, self.t_min, self.t_max, fallback, None))
            raise
        calls.append((self, W, w, self.t_min, self.t_max, fallback, sol))
        return sol

    monkeypatch.setattr(TensionSolver, "solve", recording)
    scenario = load_scenario(SCENARIOS / f"{name}.toml")
    robot, state, trajectory, controller = prepare_run(scenario)
    if tension is not None or extra is not None:
        cfg = dict(scenario.controller_config)
        cfg["tension"] = {**dict(cfg.get("tension") or {}), **(tension or {})}
        cfg.update(extra or {})
        controller = type(controller).from_config(cfg, robot)
    for k in range(periods):
        t = k * scenario.period
        try:
            out = controller.compute(t, state, trajectory.evaluate(t))
        except InfeasibleTensions:
            break
        robot.step(np.asarray(out.command, dtype=float), scenario.steps_per_period)
        state = robot.state()
    for i, (solver, W, w, lo, hi, fallback, sol) in enumerate(calls):
        policy = solver.fallback if fallback is None else fallback
        code, t, _ = _kernel(
            solver.method, policy, W, w, lo, hi, solver.t_ref, solver._rho, solver._cost
        )
        if sol is None:
            assert code == RESULT_RAISE
            continue
        if sol.feasible and sol.fallback is None:
            assert code == RESULT_OPTIMAL, i
            tol = ACTIVE_SET_TOL if solver.method == "qp" else DAQP_LP_TOL
        else:
            assert code == (RESULT_EDGE if sol.feasible else RESULT_FALLBACK), i
            tol = CLIP_TOL if sol.fallback == "clip" else DAQP_LV_TENSION_TOL
        np.testing.assert_allclose(t, sol.tensions, rtol=0, atol=tol, err_msg=f"{name} call {i}")
    assert len(calls) >= (1 if policy == "raise" else periods)
