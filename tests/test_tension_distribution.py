"""Positive-tension distribution against hand-solved problems, finite differences and independent
solvers (scipy's HiGHS LP and bounded least squares)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import linprog, lsq_linear
from scipy.spatial.transform import Rotation

from cablesim.control.reference_problems import (
    PLANAR_ATTACHMENTS,
    SPATIAL_ANCHORS,
    SPATIAL_ATTACHMENTS,
    SQUARE_ANCHORS,
    ReferenceQP,
    cable_lengths,
    lp_problems,
    planar_structure_matrix,
    qp_problems,
    spatial_structure_matrix,
)
from cablesim.control.tension_distribution import (
    closed_form_tensions,
    least_violation_tensions,
    pseudo_inverse_tensions,
    solve_tensions,
)
from cablesim.control.tension_problem import (
    build_tension_lp,
    build_tension_qp,
    pulley_torque_map,
)
from cablesim.control.tension_solution import BOUND_TOL, RESIDUAL_TOL, TensionSolverError
from cablesim.control.tension_solver import TensionSolver
from cablesim.exceptions import InfeasibleTensions

# Active-set QP solvers (DAQP, quadprog) reach the optimum by factorising the active constraints:
# the error is rounding, ~1e-13 N at tensions of 10–100 N; 1e-9 N leaves four orders of margin.
ACTIVE_SET_TOL = 1e-9
# DAQP on an LP or the semidefinite least-violation QP runs proximal-point outer iterations that
# stop ~1e-10 N from the exact vertex here; 1e-8 N.
PROXIMAL_TOL = 1e-8
# Clarabel (interior point) at the 1e-10 gap/feasibility tolerances of BACKEND_SETTINGS: relative
# error 1e-10 × tensions of ~100 N → ~1e-8 N; 1e-7 N.
INTERIOR_POINT_TOL = 1e-7
# Central differences of cable lengths with step h: truncation ~h²·|L'''| ≈ 1e-10 m/m at h = 1e-5
# on metre-scale cables, rounding ~1e-16/h ≈ 1e-11.
FD_STEP = 1e-5
FD_TOL = 1e-8

#: every backend that is accurate on these problems (OSQP is not installed; at its default
#: tolerance it would miss the 1e-6 N target and is left out on purpose)
QP_SOLVERS = [None, "solver_object", "quadprog", "clarabel", "daqp"]
LP_SOLVERS = [None, "clarabel", "daqp"]


def _tol(solver: str | None) -> float:
    return INTERIOR_POINT_TOL if solver == "clarabel" else ACTIVE_SET_TOL


def _solve(ref: ReferenceQP, solver: str | None, fallback: str = "raise"):
    if solver == "solver_object":
        m = ref.W.shape[1]
        ts = TensionSolver(m, ref.W.shape[0], ref.t_min, ref.t_max, t_ref=ref.t_ref)
        return ts.solve(ref.W, ref.w, fallback=fallback)
    problem = build_tension_qp(ref.W, ref.w, ref.t_min, ref.t_max, t_ref=ref.t_ref)
    return solve_tensions(problem, solver=solver, fallback=fallback)


# --- geometry -----------------------------------------------------------------------------------


def _rotvec_matrix(rotvec: np.ndarray) -> np.ndarray:
    return Rotation.from_rotvec(rotvec).as_matrix()


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_spatial_structure_matrix_is_minus_jacobian_transpose(seed: int) -> None:
    rng = np.random.default_rng(seed)
    p = rng.uniform(-0.3, 0.3, 3)
    R = _rotvec_matrix(rng.uniform(-0.5, 0.5, 3))
    W = spatial_structure_matrix(SPATIAL_ANCHORS, SPATIAL_ATTACHMENTS, p, R)
    J = np.empty((8, 6))
    for k in range(6):
        e = np.zeros(6)
        e[k] = FD_STEP
        # ω in the world frame: R(h) = exp(h [ω]×) R.
        plus = cable_lengths(
            SPATIAL_ANCHORS, SPATIAL_ATTACHMENTS, p + e[:3], _rotvec_matrix(e[3:]) @ R
        )
        minus = cable_lengths(
            SPATIAL_ANCHORS, SPATIAL_ATTACHMENTS, p - e[:3], _rotvec_matrix(-e[3:]) @ R
        )
        J[:, k] = (plus - minus) / (2 * FD_STEP)
    np.testing.assert_allclose(W, -J.T, atol=FD_TOL)


def test_planar_structure_matrix_is_minus_jacobian_transpose() -> None:
    pose = np.array([0.15, -0.2, 0.3])

    anchors = np.hstack([SQUARE_ANCHORS, np.zeros((4, 1))])  # the plane z = 0
    attachments = np.hstack([PLANAR_ATTACHMENTS, np.zeros((4, 1))])

    def lengths(q: np.ndarray) -> np.ndarray:
        R = Rotation.from_rotvec([0.0, 0.0, q[2]]).as_matrix()
        return cable_lengths(anchors, attachments, np.array([q[0], q[1], 0.0]), R)

    J = np.column_stack(
        [
            (lengths(pose + FD_STEP * e) - lengths(pose - FD_STEP * e)) / (2 * FD_STEP)
            for e in np.eye(3)
        ]
    )
    W = planar_structure_matrix(SQUARE_ANCHORS, PLANAR_ATTACHMENTS, pose)
    np.testing.assert_allclose(W, -J.T, atol=FD_TOL)


@pytest.mark.parametrize("name", ["square_free", "planar_free", "spatial_free"])
def test_symmetric_layouts_have_the_closed_form_premises(name: str) -> None:
    """The hand solutions rest on W 1 = 0 and a diagonal W Wᵀ of full rank."""
    ref = next(r for r in qp_problems() if r.name == name)
    np.testing.assert_allclose(ref.W @ np.ones(ref.W.shape[1]), 0.0, atol=1e-14)
    gram = ref.W @ ref.W.T
    np.testing.assert_allclose(gram - np.diag(np.diag(gram)), 0.0, atol=1e-14)
    assert np.min(np.diag(gram)) > 1e-3


# --- QP reference problems -------------------------------------------------------------------


@pytest.mark.parametrize("solver", QP_SOLVERS)
@pytest.mark.parametrize("ref", [r for r in qp_problems() if r.feasible], ids=lambda r: r.name)
def test_reference_qp_solved_to_hand_solution(ref: ReferenceQP, solver: str | None) -> None:
    sol = _solve(ref, solver)
    assert sol.status == "optimal" and sol.feasible and sol.fallback is None
    np.testing.assert_allclose(sol.tensions, ref.expected, rtol=0, atol=_tol(solver))
    assert sol.residual <= RESIDUAL_TOL
    assert np.all(sol.tensions >= ref.t_min - BOUND_TOL)
    assert np.all(sol.tensions <= ref.t_max + BOUND_TOL)
    np.testing.assert_allclose(ref.W @ sol.tensions, ref.w, atol=RESIDUAL_TOL)
    assert sol.active_lower.tolist() == ref.active_lower
    assert sol.active_upper.tolist() == ref.active_upper


@pytest.mark.parametrize("solver", QP_SOLVERS)
@pytest.mark.parametrize("ref", [r for r in qp_problems() if not r.feasible], ids=lambda r: r.name)
def test_reference_qp_infeasible_detected(ref: ReferenceQP, solver: str | None) -> None:
    with pytest.raises(InfeasibleTensions) as info:
        _solve(ref, solver)
    evidence = info.value.evidence
    # The backend itself reported the failure (not our check of an "optimal" answer).
    assert not evidence["backend_status"].startswith("optimal")
    assert evidence["residual"] == pytest.approx(ref.expected_residual, abs=PROXIMAL_TOL)
    assert evidence["active_lower"].tolist() == ref.active_lower
    assert evidence["active_upper"].tolist() == ref.active_upper
    assert info.value.problem is not None

    lv = _solve(ref, solver, fallback="least_violation")
    assert not lv.feasible and lv.fallback == "least_violation" and lv.status == "infeasible"
    np.testing.assert_allclose(lv.tensions, ref.expected, atol=PROXIMAL_TOL)
    assert lv.residual == pytest.approx(ref.expected_residual, abs=PROXIMAL_TOL)


@pytest.mark.parametrize("ref", [r for r in qp_problems() if not r.feasible], ids=lambda r: r.name)
def test_clip_and_none_fallbacks_are_flagged(ref: ReferenceQP) -> None:
    clip = _solve(ref, None, fallback="clip")
    assert clip.fallback == "clip" and not clip.feasible
    assert np.all(clip.tensions >= ref.t_min) and np.all(clip.tensions <= ref.t_max)
    # Clipping cannot beat the least-violation residual.
    assert clip.residual >= ref.expected_residual - PROXIMAL_TOL
    none = _solve(ref, None, fallback="none")
    assert none.status == "infeasible" and not none.feasible and np.all(np.isnan(none.tensions))


# --- LP ------------------------------------------------------------------------------------------


@pytest.mark.parametrize("solver", LP_SOLVERS)
@pytest.mark.parametrize("ref", lp_problems(), ids=lambda r: r.name)
def test_reference_lp(ref, solver: str | None) -> None:
    problem = build_tension_lp(
        ref.W, ref.w, ref.cost, ref.t_min, ref.t_max, ref.tension_map, ref.x_min, ref.x_max
    )
    if not ref.feasible:
        with pytest.raises(InfeasibleTensions):
            solve_tensions(problem, solver=solver)
        return
    sol = solve_tensions(problem, solver=solver)
    assert ref.expected_x is not None and problem.lb is not None and problem.ub is not None
    x = sol.tensions if sol.variables is None else sol.variables
    tol = INTERIOR_POINT_TOL if solver == "clarabel" else PROXIMAL_TOL
    np.testing.assert_allclose(x, ref.expected_x, atol=tol)
    assert sol.residual <= RESIDUAL_TOL
    assert np.all(sol.tensions >= ref.t_min - BOUND_TOL)
    # The hand solution is also HiGHS's (an independent LP solver).
    highs = linprog(
        problem.q,
        A_eq=problem.A,
        b_eq=problem.b,
        bounds=list(zip(problem.lb, problem.ub, strict=True)),
        method="highs",
    )
    np.testing.assert_allclose(highs.x, ref.expected_x, atol=1e-9)


def test_paper001_lp_in_tension_space_matches_torque_space() -> None:
    """TensionSolver's LP with cost r and bounds [0, (τ_max − d)/r] is eq. 27–28 in torques."""
    ref = next(r for r in lp_problems() if r.name == "square_pulley_lp")
    assert ref.tension_map is not None and ref.expected_x is not None
    T, t0 = ref.tension_map
    r = 1.0 / np.diag(T)
    d = -t0 * r  # J β̈ + c β̇
    torque = solve_tensions(
        build_tension_lp(ref.W, ref.w, 1.0, 0.0, np.inf, ref.tension_map, x_max=20.0)
    )
    ts = TensionSolver(4, 2, 0.0, np.inf, method="lp", cost=r)
    sol = ts.solve(ref.W, ref.w, t_min=0.0, t_max=(20.0 - d) / r)
    assert torque.variables is not None
    np.testing.assert_allclose(r * sol.tensions + d, torque.variables, atol=PROXIMAL_TOL)
    np.testing.assert_allclose(torque.variables, ref.expected_x, atol=PROXIMAL_TOL)


def test_lp_with_general_tension_map_agrees_with_highs() -> None:
    rng = np.random.default_rng(7)
    W = spatial_structure_matrix(SPATIAL_ANCHORS, SPATIAL_ATTACHMENTS, np.zeros(3), np.eye(3))
    T = np.eye(8) + 0.1 * rng.normal(size=(8, 8))
    t0 = rng.uniform(-1, 1, 8)
    cost = rng.uniform(0.5, 1.5, 8)
    for _ in range(5):
        w = W @ rng.uniform(30, 70, 8)
        problem = build_tension_lp(W, w, cost, 10.0, 100.0, (T, t0))
        assert problem.G is not None  # the non-diagonal map went to inequality rows
        highs = linprog(
            cost,
            A_ub=problem.G,
            b_ub=problem.h,
            A_eq=problem.A,
            b_eq=problem.b,
            bounds=(None, None),
            method="highs",
        )
        for solver in LP_SOLVERS:
            sol = solve_tensions(problem, solver=solver)
            assert sol.objective == pytest.approx(highs.fun, abs=1e-6)
            assert np.all(sol.tensions >= 10.0 - BOUND_TOL)
            assert np.all(sol.tensions <= 100.0 + BOUND_TOL)


# --- random problems ------------------------------------------------------------------------


def _random_spatial(rng: np.random.Generator) -> np.ndarray:
    p = rng.uniform(-0.4, 0.4, 3)
    R = _rotvec_matrix(rng.uniform(-0.3, 0.3, 3))
    return spatial_structure_matrix(SPATIAL_ANCHORS, SPATIAL_ATTACHMENTS, p, R)


def test_random_feasible_problems_all_solvers_agree_and_meet_kkt() -> None:
    rng = np.random.default_rng(11)
    ts = TensionSolver(8, 6, 10.0, 100.0)
    n_active = 0
    for _ in range(40):
        W = _random_spatial(rng)
        w = W @ rng.uniform(10.0, 100.0, 8)  # reachable; wide enough to activate bounds
        base = ts.solve(W, w)
        for solver in ["quadprog", "clarabel", "daqp", None]:
            other = solve_tensions(W, w, 10.0, 100.0, solver=solver)
            np.testing.assert_allclose(other.tensions, base.tensions, atol=_tol(solver))
        # KKT, independent of any solver: t − t_ref = Wᵀλ + μ with μ ≥ 0 on lower-active cables,
        # μ ≤ 0 on upper-active ones, μ = 0 elsewhere.
        t = base.tensions
        g = t - 55.0
        free = (t > 10.0 + 1e-7) & (t < 100.0 - 1e-7)
        lam = np.linalg.lstsq(W[:, free].T, g[free], rcond=None)[0]
        mu = g - W.T @ lam
        np.testing.assert_allclose(mu[free], 0.0, atol=1e-8)
        assert np.all(mu[t <= 10.0 + 1e-7] >= -1e-8)
        assert np.all(mu[t >= 100.0 - 1e-7] <= 1e-8)
        n_active += int((~free).sum())
    assert n_active > 0  # the sample exercised active bounds


def test_least_violation_matches_bounded_least_squares() -> None:
    rng = np.random.default_rng(5)
    for _ in range(10):
        W = _random_spatial(rng)
        w = W @ rng.uniform(0.0, 150.0, 8) + rng.normal(0.0, 50.0, 6)
        bvls = lsq_linear(W, w, bounds=(10.0, 100.0), method="bvls", tol=1e-14)
        best = float(np.linalg.norm(W @ bvls.x - w))
        lv = least_violation_tensions(build_tension_qp(W, w, 10.0, 100.0))
        assert lv.residual == pytest.approx(best, abs=1e-7)
        assert np.all(lv.tensions >= 10.0 - BOUND_TOL) and np.all(lv.tensions <= 100.0 + BOUND_TOL)


# --- guards, baselines ----------------------------------------------------------------------


def test_inaccurate_backend_answer_is_rejected() -> None:
    """A backend stopped early on a reachable wrench is an error, never returned as tensions."""
    ref = next(r for r in qp_problems() if r.name == "spatial_active")
    problem = build_tension_qp(ref.W, ref.w, ref.t_min, ref.t_max, t_ref=ref.t_ref)
    with pytest.raises(TensionSolverError):
        solve_tensions(problem, solver="clarabel", max_iter=1, fallback="least_violation")


def test_pseudo_inverse_is_min_norm_and_can_push() -> None:
    ref = next(r for r in qp_problems() if r.name == "square_free")
    t = pseudo_inverse_tensions(ref.W, ref.w)
    np.testing.assert_allclose(t, ref.W.T @ np.linalg.solve(ref.W @ ref.W.T, ref.w), atol=1e-12)
    assert np.min(t) < 0.0  # a cable would have to push: why the bounded QP is needed


@pytest.mark.parametrize("name", ["square_free", "planar_free", "spatial_free"])
def test_closed_form_equals_qp_when_no_bound_is_active(name: str) -> None:
    ref = next(r for r in qp_problems() if r.name == name)
    sol = closed_form_tensions(ref.W, ref.w, ref.t_min, ref.t_max, ref.t_ref)
    assert sol.feasible
    np.testing.assert_allclose(sol.tensions, ref.expected, atol=ACTIVE_SET_TOL)


@pytest.mark.parametrize("name", ["square_active", "spatial_active"])
def test_improved_closed_form_finds_feasible_tensions(name: str) -> None:
    ref = next(r for r in qp_problems() if r.name == name)
    plain = closed_form_tensions(ref.W, ref.w, ref.t_min, ref.t_max, ref.t_ref, improved=False)
    assert not plain.feasible
    sol = closed_form_tensions(ref.W, ref.w, ref.t_min, ref.t_max, ref.t_ref)
    assert sol.feasible and sol.residual <= RESIDUAL_TOL
    assert np.all(sol.tensions >= ref.t_min - BOUND_TOL)


def test_solver_bounds_change_between_calls() -> None:
    ref = next(r for r in qp_problems() if r.name == "spatial_free")
    ts = TensionSolver(8, 6, 0.0, 1.0)
    first = ts.solve(ref.W, np.zeros(6))
    sol = ts.solve(ref.W, ref.w, t_min=ref.t_min, t_max=ref.t_max)
    np.testing.assert_allclose(sol.tensions, ref.expected, atol=ACTIVE_SET_TOL)
    np.testing.assert_allclose(first.t_max, 1.0)  # earlier results keep their bounds
    assert not np.shares_memory(first.tensions, sol.tensions)


def test_pulley_torque_map_is_eq17() -> None:
    T, t0 = pulley_torque_map(0.05, 2e-3, 1e-2, np.array([1.0, 2.0]), np.array([3.0, -1.0]))
    tau = np.array([4.0, 5.0])
    tension = T @ tau + t0
    np.testing.assert_allclose(
        tau - 2e-3 * np.array([1.0, 2.0]) - 1e-2 * np.array([3.0, -1.0]), 0.05 * tension
    )


def test_wrench_on_the_edge_of_the_feasible_set_is_not_an_error() -> None:
    """DAQP calls this wrench infeasible while the exact least-violation solve meets it within
    RESIDUAL_TOL (paper 002's cube turned 10° about x, holding its weight): the loop gets the
    verified least-violation tensions, flagged, instead of a TensionSolverError."""
    from cablesim.analytic.kntu import KntuParams, cable_jacobian

    half = np.radians(10.0) / 2
    quat = np.array([np.cos(half), np.sin(half), 0.0, 0.0])
    W = -cable_jacobian(KntuParams(), np.zeros(3), quat).T
    w = np.array([0.0, 0.0, 49.05, -190.5396088957787, 0.0, 0.0])
    sol = solve_tensions(W, w, 10.0, 1000.0, t_ref=50.0, fallback="least_violation")
    assert sol.residual <= RESIDUAL_TOL
    assert np.all(sol.tensions >= 10.0 - BOUND_TOL) and np.all(sol.tensions <= 1000.0 + BOUND_TOL)
