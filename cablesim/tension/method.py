"""What a tension-distribution method is: the solver a controller asks for the cable tensions.

A controller with m cables and n task DOF builds one :class:`TensionMethod` from its
:class:`~cablesim.control.tension_options.TensionOptions` (``[controller.tension]``) through the
registry (:func:`cablesim.tension.make_distribution`) and calls :meth:`TensionMethod.solve` each
control step with the structure matrix W, shape (n, m), and the wrench w [N, N·m], shape (n,).
The answer is a checked :class:`~cablesim.control.tension_solution.TensionSolution`.

Two families:

- bounded (``family`` "qp" or "lp"): the tensions stay within [t_min, t_max]; a wrench out of
  reach goes to the options' ``fallback`` (:class:`BoundedTensions` holds this for both, with
  DAQP's reusable solver for ``solver = "daqp"`` and any qpsolvers backend otherwise);
- unbounded (``family`` "pinv"): the tensions meet the wrench whatever their sign; ``feasible``
  says whether they are within the bounds, and the controller decides what to command.
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np

from cablesim.control.solver_status import FEASIBLE, INFEASIBLE
from cablesim.control.tension_distribution import solve_tensions
from cablesim.control.tension_options import TensionOptions
from cablesim.control.tension_problem import TensionProblem
from cablesim.control.tension_solution import BOUND_TOL, RESIDUAL_TOL, TensionSolution
from cablesim.control.tension_solver import TensionSolver, TensionSolverParams

__all__ = ["BoundedTensions", "TensionMethod", "checked_tensions"]

Bound = np.ndarray | float | None


class TensionMethod:
    """A tension distribution for ``n_cables`` cables and ``n_dof`` task DOF.

    Args:
        options: the ``[controller.tension]`` options (bounds [N], target [N], backend,
            fallback).
        n_cables: m. n_dof: n.
        t_min, t_max: the controller's bounds [N], scalars or shape (m,) (default: the
            options'); :meth:`solve` may change them per step.
        t_ref: the preferred tensions [N] (default: ``options.t_ref``; ``None`` there too: the
            middle of each step's bounds).
        cost: the cost per newton of each cable, shape (m,) or a scalar (default 1).

    Subclasses write :meth:`solve`. The registry sets :attr:`family` from the method's entry
    when it builds one (:func:`cablesim.tension.make_distribution`).
    """

    family: str = "qp"
    """"qp" or "lp" (bounded), "pinv" (unbounded: the controller checks the bounds)"""

    def __init__(
        self,
        options: TensionOptions,
        n_cables: int,
        n_dof: int,
        *,
        t_min: Bound = None,
        t_max: Bound = None,
        t_ref: Bound = None,
        cost: Bound = None,
    ) -> None:
        self.options = options
        self.n_cables, self.n_dof = int(n_cables), int(n_dof)
        self.t_min = self._vector(options.t_min if t_min is None else t_min)
        """lower bounds [N], shape (m,)"""
        self.t_max = self._vector(options.t_max if t_max is None else t_max)
        """upper bounds [N], shape (m,) (may hold inf)"""
        ref = options.t_ref if t_ref is None else t_ref
        self.t_ref = None if ref is None else self._vector(ref)
        """preferred tensions [N], shape (m,), or None: the middle of each step's bounds"""
        self.cost = self._vector(1.0 if cost is None else cost)
        """cost per newton, shape (m,)"""

    def _vector(self, value: Bound) -> np.ndarray:
        return np.broadcast_to(np.asarray(value, dtype=float), (self.n_cables,)).copy()

    def bounds(self, t_min: Bound, t_max: Bound) -> tuple[np.ndarray, np.ndarray]:
        """This step's bounds [N], shape (m,) each: those given, else the method's."""
        lo = self.t_min if t_min is None else self._vector(t_min)
        hi = self.t_max if t_max is None else self._vector(t_max)
        return lo, hi

    def solve(
        self, W: np.ndarray, w: np.ndarray, t_min: Bound = None, t_max: Bound = None
    ) -> TensionSolution:
        """Tensions [N], shape (m,), for W, shape (n, m), and the wrench w [N, N·m], shape (n,),
        within ``t_min``/``t_max`` for this step (default: the method's bounds).

        Raises:
            InfeasibleTensions: a bounded method, the wrench out of reach, fallback "raise".
            TensionSolverError: the solver failed on a reachable wrench.
        """
        raise NotImplementedError

    def kernel_params(self) -> TensionSolverParams | None:
        """The reusable DAQP solver's configuration for a compiled kernel, or ``None`` where the
        method uses none."""
        return None


def checked_tensions(
    tensions: np.ndarray,
    W: np.ndarray,
    w: np.ndarray,
    t_min: np.ndarray,
    t_max: np.ndarray,
    solver: str,
    iterations: int | None = None,
) -> TensionSolution:
    """A :class:`TensionSolution` of tensions [N], shape (m,), from a method that does not keep
    the bounds itself: ``feasible`` (and status "feasible" rather than "infeasible") when they
    meet the wrench within RESIDUAL_TOL and the bounds within BOUND_TOL."""
    residual = float(np.linalg.norm(W @ tensions - w))
    within = bool(np.all(tensions >= t_min - BOUND_TOL) and np.all(tensions <= t_max + BOUND_TOL))
    return TensionSolution(
        tensions,
        FEASIBLE if within else INFEASIBLE,
        solver,
        residual,
        t_min,
        t_max,
        iterations,
        feasible=within and residual <= RESIDUAL_TOL,
    )


class BoundedTensions(TensionMethod):
    """The QP or the LP of the tension distribution within the bounds (``family`` "qp" or
    "lp"): DAQP's reusable :class:`TensionSolver` for ``solver = "daqp"``, any qpsolvers
    backend through :func:`solve_tensions` otherwise. Subclasses give :attr:`objective` and
    :meth:`problem`."""

    objective: ClassVar[str] = "qp"
    """the DAQP solver's objective: "qp" (closest to t_ref) or "lp" (least cost)"""

    def __init__(self, options: TensionOptions, n_cables: int, n_dof: int, **targets: Any) -> None:
        super().__init__(options, n_cables, n_dof, **targets)
        if n_cables < n_dof:
            raise ValueError(f"need at least as many cables as DOF, got m={n_cables}, n={n_dof}")
        self._solver: TensionSolver | None = None
        if options.solver == "daqp":
            self._solver = TensionSolver(
                self.n_cables,
                self.n_dof,
                self.t_min,
                self.t_max,
                method=self.objective,
                t_ref=self.t_ref,
                cost=self.cost,
                fallback=options.fallback,
            )

    def problem(
        self, W: np.ndarray, w: np.ndarray, t_min: np.ndarray, t_max: np.ndarray
    ) -> TensionProblem:
        """The method's problem (``build_tension_qp``/``build_tension_lp``) for one step."""
        raise NotImplementedError

    def solve(
        self, W: np.ndarray, w: np.ndarray, t_min: Bound = None, t_max: Bound = None
    ) -> TensionSolution:
        """See :meth:`TensionMethod.solve`."""
        if self._solver is not None:
            return self._solver.solve(W, w, t_min, t_max)
        lo, hi = self.bounds(t_min, t_max)
        o = self.options
        return solve_tensions(self.problem(W, w, lo, hi), solver=o.solver, fallback=o.fallback)

    def kernel_params(self) -> TensionSolverParams | None:
        """See :meth:`TensionMethod.kernel_params`."""
        return None if self._solver is None else self._solver.kernel_params()
