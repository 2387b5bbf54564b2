"""Positive-tension distribution: the cable tensions that produce a commanded platform wrench.

``solve_tensions`` solves a :class:`~cablesim.control.tension_problem.TensionProblem` (or builds
the QP from ``W, w, t_min, t_max``) and returns a checked :class:`TensionSolution`:

- ``solver=None`` (default): DAQP's dual active-set method called directly on dense arrays — exact
  (active-set: the optimum up to rounding) and without qpsolvers' conversions. For the control
  loop, :class:`~cablesim.control.tension_solver.TensionSolver` does the same with preallocated
  buffers (a few µs per solve).
- ``solver="quadprog" | "clarabel" | …``: any qpsolvers backend through ``qpsolvers.solve_problem``.

Whatever the backend returns is checked against the cable equations (‖W t − w‖ ≤ RESIDUAL_TOL,
bounds within BOUND_TOL). When no tension vector meets the wrench, the least-violation tensions
(min ‖W t − w‖ within the bounds, solved exactly by DAQP) give the evidence, and ``fallback``
decides what the caller gets (see :data:`~cablesim.control.tension_solution.FALLBACKS`).

Baselines: :func:`pseudo_inverse_tensions` (paper 002's minimum-norm solution, no bounds) and
:func:`closed_form_tensions` (t_ref + W⁺(w − W t_ref), optionally the improved closed form that
fixes violated cables at their bounds one by one — fast, but neither optimal nor complete).
"""

from __future__ import annotations

import math
import warnings
from ctypes import c_int
from dataclasses import replace
from typing import Any

import daqp
import numpy as np
import qpsolvers

from cablesim.control.tension_problem import (
    TensionProblem,
    build_least_violation_qp,
    build_tension_qp,
    default_reference_tension,
)
from cablesim.control.tension_solution import (
    BOUND_TOL,
    FALLBACKS,
    RESIDUAL_TOL,
    TensionSolution,
    TensionSolverError,
)
from cablesim.exceptions import InfeasibleTensions

__all__ = [
    "BACKEND_SETTINGS",
    "closed_form_tensions",
    "daqp_solve",
    "least_violation_tensions",
    "pseudo_inverse_tensions",
    "resolve_infeasible",
    "solve_tensions",
]

#: Settings passed to a qpsolvers backend unless the caller overrides them. Clarabel's defaults
#: (1e-8) leave ~3e-8 N error in the tensions; 1e-10 brings it to ~3e-10 N at no measurable cost
#: for these 8-variable problems, well inside the 1e-6 N exactness target.
BACKEND_SETTINGS: dict[str, dict[str, float]] = {
    "clarabel": {"tol_gap_abs": 1e-10, "tol_gap_rel": 1e-10, "tol_feas": 1e-10},
}

# DAQP exit flags (https://darnstrom.github.io/daqp/parameters): 1 optimal, 2 soft optimal,
# -1 infeasible, -2 cycling, -3 unbounded, -4 iteration limit, -5 non-convex, -6 overdetermined.
_DAQP_STATUS = {
    1: "optimal",
    2: "soft_optimal",
    -1: "infeasible",
    -2: "cycling",
    -3: "unbounded",
    -4: "iteration_limit",
    -5: "nonconvex",
    -6: "overdetermined_initial_active_set",
}


# A least-violation residual this far below RESIDUAL_TOL means the wrench is plainly reachable, so a
# backend that found nothing failed; between this and RESIDUAL_TOL the wrench sits on the edge of
# the feasible set, where active-set and interior-point solvers may legitimately disagree.
_CLEARLY_REACHABLE = 1e-3 * RESIDUAL_TOL


def pseudo_inverse_tensions(W: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Minimum-norm tensions t = W⁺ w [N], shape (m,) (paper 002), with no bounds at all.

    W t = w holds exactly where W has full row rank, but nothing keeps t ≥ 0: a cable may be asked
    to push. Use it as a baseline, not as a controller's tension distribution.
    """
    t, *_ = np.linalg.lstsq(np.asarray(W, dtype=float), np.asarray(w, dtype=float), rcond=None)
    return np.asarray(t)


def closed_form_tensions(
    W: np.ndarray,
    w: np.ndarray,
    t_min: np.ndarray | float,
    t_max: np.ndarray | float,
    t_ref: np.ndarray | float | None = None,
    improved: bool = True,
) -> TensionSolution:
    """The closed-form tension distribution t = t_ref + W⁺(w − W t_ref) (Pott's method).

    It is the minimiser of ‖t − t_ref‖ over W t = w, so it equals the QP optimum whenever it lies
    within the bounds. With ``improved`` a cable that leaves its bounds is fixed at the violated
    bound and the remaining cables are recomputed (the improved closed form); this stops when the
    tensions fit (status "feasible": the bounds and the wrench hold, optimality is not claimed) or
    when fewer free cables than DOF remain (status "infeasible", tensions of the last iterate).

    Returns:
        a :class:`TensionSolution` with ``solver="closed_form"``.
    """
    W = np.asarray(W, dtype=float)
    w = np.asarray(w, dtype=float)
    n, m = W.shape
    lo = np.broadcast_to(np.asarray(t_min, dtype=float), (m,))
    hi = np.broadcast_to(np.asarray(t_max, dtype=float), (m,))
    ref = default_reference_tension(lo, hi) if t_ref is None else np.broadcast_to(t_ref, (m,))
    t = np.array(ref, dtype=float)
    free = np.ones(m, dtype=bool)
    iterations = 0
    while True:
        iterations += 1
        Wf = W[:, free]
        rhs = w - W[:, ~free] @ t[~free] - Wf @ ref[free]
        t[free] = ref[free] + pseudo_inverse_tensions(Wf, rhs)
        violation = np.maximum(lo - t, t - hi)
        violation[~free] = -np.inf
        worst = int(np.argmax(violation))
        if violation[worst] <= BOUND_TOL or not improved or free.sum() - 1 < n:
            break
        t[worst] = lo[worst] if t[worst] < lo[worst] else hi[worst]
        free[worst] = False
    residual = float(np.linalg.norm(W @ t - w))
    ok = residual <= RESIDUAL_TOL and bool(
        np.all(t >= lo - BOUND_TOL) and np.all(t <= hi + BOUND_TOL)
    )
    return TensionSolution(
        tensions=t,
        status="feasible" if ok else "infeasible",
        solver="closed_form",
        residual=residual,
        t_min=np.array(lo),
        t_max=np.array(hi),
        iterations=iterations,
        feasible=ok,
    )


def daqp_solve(problem: TensionProblem, **settings: Any) -> tuple[np.ndarray | None, str, int]:
    """Solve a :class:`TensionProblem` with DAQP's own API on dense arrays (no qpsolvers).

    Returns:
        (x or None, DAQP status name, iterations). A singular P (an LP, the least-violation QP) is
        handled by DAQP's proximal-point iterations.
    """
    m = problem.P.shape[0]
    rows: list[np.ndarray] = []
    upper: list[np.ndarray] = [
        np.full(m, np.inf) if problem.ub is None else np.asarray(problem.ub, dtype=float)
    ]
    lower: list[np.ndarray] = [
        np.full(m, -np.inf) if problem.lb is None else np.asarray(problem.lb, dtype=float)
    ]
    senses = [np.zeros(m, dtype=c_int)]
    if problem.G is not None and problem.h is not None:
        rows.append(np.asarray(problem.G, dtype=float))
        upper.append(np.asarray(problem.h, dtype=float))
        lower.append(np.full(len(problem.h), -np.inf))
        senses.append(np.zeros(len(problem.h), dtype=c_int))
    if problem.A is not None and problem.b is not None:
        rows.append(np.asarray(problem.A, dtype=float))
        upper.append(np.asarray(problem.b, dtype=float))
        lower.append(np.asarray(problem.b, dtype=float))
        senses.append(np.full(len(problem.b), 5, dtype=c_int))  # 5: equality
    A = np.ascontiguousarray(np.vstack(rows)) if rows else np.zeros((0, m))
    P = np.asarray(problem.P, dtype=float)
    H = None if not np.any(P) else np.ascontiguousarray(P)  # None: a linear program
    x, _, exitflag, info = daqp.solve(
        H,
        np.ascontiguousarray(problem.q, dtype=float),
        A,
        np.concatenate(upper),
        np.concatenate(lower),
        np.concatenate(senses),
        **settings,
    )
    status = _DAQP_STATUS.get(int(exitflag), f"exitflag {exitflag}")
    return (np.asarray(x) if exitflag == 1 else None), status, int(info["iterations"])


def _violations(problem: TensionProblem, x: np.ndarray) -> tuple[np.ndarray, float, float]:
    """(tensions [N], wrench residual ‖W t − w‖, worst bound/inequality violation) of ``x``."""
    t = problem.tensions(x)
    residual = float(np.linalg.norm(problem.structure_matrix @ t - problem.wrench))
    worst = max(0.0, float(np.max(problem.t_min - t)), float(np.max(t - problem.t_max)))
    if problem.lb is not None:
        worst = max(worst, float(np.max(problem.lb - x)))
    if problem.ub is not None:
        worst = max(worst, float(np.max(x - problem.ub)))
    if problem.G is not None and problem.h is not None:
        worst = max(worst, float(np.max(problem.G @ x - problem.h, initial=0.0)))
    if not np.all(np.isfinite(t)):
        residual = worst = math.inf
    return t, residual, worst


def _solution(
    problem: TensionProblem,
    x: np.ndarray,
    t: np.ndarray,
    residual: float,
    status: str,
    solver: str,
    iterations: int | None,
    feasible: bool = True,
    fallback: str | None = None,
) -> TensionSolution:
    is_tension = problem.kind != "lp" or (
        np.array_equal(problem.tension_map, np.eye(problem.n_cables))
        and not np.any(problem.tension_offset)
    )
    return TensionSolution(
        tensions=t,
        status=status,
        solver=solver,
        residual=residual,
        t_min=problem.t_min,
        t_max=problem.t_max,
        iterations=iterations,
        feasible=feasible,
        fallback=fallback,
        variables=None if is_tension else x,
        objective=float(0.5 * x @ problem.P @ x + problem.q @ x),
    )


def least_violation_tensions(problem: TensionProblem) -> TensionSolution:
    """The tensions within the bounds that minimise ‖W t − w‖, solved exactly by DAQP.

    The reachable wrench W t* is unique; among the tensions that produce it, the one preferred by
    ``problem``'s own objective (closest to t_ref for a QP, least cost for an LP) is returned, so
    the result varies continuously as the command leaves the reachable set.

    Returns:
        a :class:`TensionSolution` with ``feasible`` True only if the residual is within
        RESIDUAL_TOL (then it solves ``problem``), flagged ``fallback="least_violation"``.
    """
    lv = build_least_violation_qp(problem)
    x, status, iterations = daqp_solve(lv)
    if x is None:
        raise TensionSolverError(
            f"DAQP failed on the least-violation problem ({status}): the bounds themselves are "
            "inconsistent or the problem is ill-posed",
        )
    t, residual, _ = _violations(problem, x)
    # Among the minimisers, pick the one the original objective prefers: the same problem with
    # the reachable wrench W t* as its target (feasible by construction).
    reachable = problem.with_wrench(problem.structure_matrix @ t)
    x2, _, it2 = daqp_solve(reachable)
    if x2 is not None:
        t2, residual2, worst2 = _violations(reachable, x2)
        if worst2 <= BOUND_TOL and residual2 <= RESIDUAL_TOL:
            x, t, iterations = x2, t2, iterations + it2
            residual = float(np.linalg.norm(problem.structure_matrix @ t - problem.wrench))
    feasible = residual <= RESIDUAL_TOL
    return _solution(
        problem,
        x,
        t,
        residual,
        "optimal" if feasible else "infeasible",
        "daqp",
        iterations,
        feasible=feasible,
        fallback=None if feasible else "least_violation",
    )


def resolve_infeasible(
    problem: TensionProblem, solver: str, backend_status: str, fallback: str
) -> TensionSolution:
    """What the caller gets when ``solver`` found no verified solution of ``problem``.

    The exact least-violation residual decides: if the wrench is reachable the backend failed
    (TensionSolverError, whatever the fallback); otherwise ``fallback`` applies.
    """
    if fallback not in FALLBACKS:
        raise ValueError(f"fallback must be one of {FALLBACKS}, got {fallback!r}")
    lv = least_violation_tensions(problem)
    if lv.feasible and lv.residual > _CLEARLY_REACHABLE:
        # On the edge of the feasible set: the backend calls it infeasible, the exact
        # least-violation solve meets the wrench within RESIDUAL_TOL. Those tensions are a valid,
        # verified answer; return them flagged rather than stopping a control loop.
        return replace(lv, status="feasible", feasible=True, fallback="least_violation")
    if lv.feasible:
        raise TensionSolverError(
            f"{solver} returned no valid tensions ({backend_status}) although the wrench is "
            f"reachable (least-violation residual {lv.residual:.3g})"
        )
    evidence = {
        "backend_status": backend_status,
        "solver": solver,
        "requested_wrench": problem.wrench,
        "reachable_wrench": problem.structure_matrix @ lv.tensions,
        "residual": lv.residual,
        "residual_vector": problem.structure_matrix @ lv.tensions - problem.wrench,
        "active_lower": lv.active_lower,
        "active_upper": lv.active_upper,
    }
    if fallback == "raise":
        raise InfeasibleTensions(
            f"no tensions in [t_min, t_max] produce the wrench {problem.wrench}: the closest "
            f"reachable wrench misses it by {lv.residual:.6g} (cables at lower bound "
            f"{(lv.active_lower + 1).tolist()}, at upper bound {(lv.active_upper + 1).tolist()})",
            problem=problem,
            solution=lv,
            evidence=evidence,
        )
    if fallback == "least_violation":
        return lv
    if fallback == "clip":
        ref = problem.t_ref
        if ref is None:
            ref = default_reference_tension(problem.t_min, problem.t_max)
        W = problem.structure_matrix
        t = np.clip(
            ref + pseudo_inverse_tensions(W, problem.wrench - W @ ref), problem.t_min, problem.t_max
        )
        x = np.linalg.lstsq(problem.tension_map, t - problem.tension_offset, rcond=None)[0]
        residual = float(np.linalg.norm(W @ t - problem.wrench))
        return _solution(
            problem,
            x,
            t,
            residual,
            "infeasible",
            "closed_form",
            None,
            feasible=False,
            fallback="clip",
        )
    nan = np.full(problem.n_cables, np.nan)
    return TensionSolution(
        tensions=nan,
        status="infeasible",
        solver=solver,
        residual=lv.residual,
        t_min=problem.t_min,
        t_max=problem.t_max,
        feasible=False,
    )


def solve_tensions(
    problem: TensionProblem | np.ndarray,
    w: np.ndarray | None = None,
    t_min: np.ndarray | float | None = None,
    t_max: np.ndarray | float | None = None,
    *,
    t_ref: np.ndarray | float | None = None,
    weights: np.ndarray | float | None = None,
    solver: str | None = None,
    fallback: str = "raise",
    **solver_settings: Any,
) -> TensionSolution:
    """Solve a tension distribution problem and check the answer.

    Args:
        problem: a :class:`TensionProblem` (from ``build_tension_qp``/``build_tension_lp``), or
            the structure matrix W, shape (n, m), with ``w``, ``t_min``, ``t_max`` (and optionally
            ``t_ref``, ``weights``) to build the QP.
        solver: None for DAQP's own API (exact, fast), or any qpsolvers backend name.
        fallback: "raise" | "least_violation" | "clip" | "none" (see FALLBACKS).
        solver_settings: forwarded to the backend (over :data:`BACKEND_SETTINGS`).

    Returns:
        a verified :class:`TensionSolution`; ``feasible`` is False only under a fallback.

    Raises:
        InfeasibleTensions: the wrench is out of reach and ``fallback="raise"``.
        TensionSolverError: the backend failed although the wrench is reachable.
    """
    if fallback not in FALLBACKS:
        raise ValueError(f"fallback must be one of {FALLBACKS}, got {fallback!r}")
    if not isinstance(problem, TensionProblem):
        if w is None or t_min is None or t_max is None:
            raise TypeError("give a TensionProblem, or W together with w, t_min and t_max")
        problem = build_tension_qp(problem, w, t_min, t_max, t_ref=t_ref, weights=weights)
    iterations: int | None
    if solver is None:
        name = "daqp"
        x, status, iterations = daqp_solve(problem, **solver_settings)
    else:
        name = solver
        settings = {**BACKEND_SETTINGS.get(solver, {}), **solver_settings}
        try:
            with warnings.catch_warnings():
                # qpsolvers warns about dense→sparse conversion and on infeasibility; the status
                # is read from the result instead.
                warnings.simplefilter("ignore")
                result = qpsolvers.solve_problem(problem, solver=solver, **settings)
        except qpsolvers.SolverNotFound:
            raise
        except Exception as exc:  # a backend's own error (e.g. quadprog on an LP's singular P)
            raise TensionSolverError(f"{solver} failed: {exc}") from exc
        x = result.x if result.found else None
        status = "optimal" if result.found else "not found"
        iterations = None
    if x is not None:
        t, residual, worst = _violations(problem, x)
        if residual <= RESIDUAL_TOL and worst <= BOUND_TOL:
            return _solution(problem, x, t, residual, "optimal", name, iterations)
        status = f"{status}, but residual {residual:.3g} and bound violation {worst:.3g}"
    return resolve_infeasible(problem, name, status, fallback)
