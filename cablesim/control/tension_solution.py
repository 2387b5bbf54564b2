"""The result of a tension distribution and the checks every result passes before it is returned."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cablesim.exceptions import CablesimError

__all__ = [
    "BOUND_TOL",
    "FALLBACKS",
    "RESIDUAL_TOL",
    "TensionSolution",
    "TensionSolverError",
]

# Wrench residual ‖W t − w‖ [N, N·m] a returned solution may have. The active-set solvers (DAQP,
# quadprog) meet the equality by factorisation, to ~1e-13 at tensions of 1–1e3 N; clarabel, run
# at the 1e-10 feasibility/gap tolerances set in tension_distribution, reaches ~1e-10. 1e-6 is the
# accuracy the controller needs (the exactness target of the default path) with room for both.
RESIDUAL_TOL = 1e-6

# Bound violation [N] a returned solution may have: DAQP's primal feasibility tolerance
# (primal_tol = 1e-6) — an inactive bound may be crossed by up to this before DAQP activates it.
BOUND_TOL = 1e-6

#: what to do when no tension vector meets the wrench within the bounds:
#: "raise" → InfeasibleTensions; "least_violation" → the bounded t minimising ‖W t − w‖;
#: "clip" → the closed-form t_ref + W⁺(w − W t_ref) clipped to the bounds;
#: "none" → a solution with status "infeasible" and NaN tensions.
FALLBACKS = ("raise", "least_violation", "clip", "none")


class TensionSolverError(CablesimError):
    """A backend failed on a problem that has a solution (the wrench is reachable), or returned
    an answer that fails the wrench or bound checks."""


@dataclass(slots=True)
class TensionSolution:
    """Cable tensions for one commanded wrench.

    ``feasible`` is True only when ``tensions`` meet the wrench within :data:`RESIDUAL_TOL` and the
    bounds within :data:`BOUND_TOL`; otherwise ``fallback`` names the policy that produced them.
    """

    tensions: np.ndarray
    """cable tensions [N], shape (m,) (NaN when status is "infeasible" and fallback is None)"""
    status: str
    """"optimal" (verified optimum), "feasible" (verified, optimality not claimed: closed form),
    or "infeasible" (the wrench is out of reach)"""
    solver: str
    """backend that produced the tensions ("daqp", "quadprog", "clarabel", "closed_form", ...)"""
    residual: float
    """‖W t − w‖ [N, N·m]"""
    t_min: np.ndarray
    """lower tension bounds used [N], shape (m,)"""
    t_max: np.ndarray
    """upper tension bounds used [N], shape (m,)"""
    iterations: int | None = None
    """solver iterations, where the backend reports them"""
    feasible: bool = True
    """True when the tensions meet the wrench and the bounds"""
    fallback: str | None = None
    """None, or the fallback policy that produced the tensions ("least_violation", "clip")"""
    variables: np.ndarray | None = None
    """the decision variable when it is not the tension vector (paper 001: motor torques [N·m])"""
    objective: float | None = None
    """objective value at the solution, where known"""

    @property
    def active_lower(self) -> np.ndarray:
        """Indices (0-based) of cables at their lower bound (within :data:`BOUND_TOL`)."""
        return np.flatnonzero(self.tensions <= self.t_min + BOUND_TOL)

    @property
    def active_upper(self) -> np.ndarray:
        """Indices (0-based) of cables at their upper bound (within :data:`BOUND_TOL`)."""
        return np.flatnonzero(self.tensions >= self.t_max - BOUND_TOL)

    @property
    def bound_violation(self) -> float:
        """max(t_min − t, t − t_max, 0) [N]."""
        return float(
            max(0.0, np.max(self.t_min - self.tensions), np.max(self.tensions - self.t_max))
        )
