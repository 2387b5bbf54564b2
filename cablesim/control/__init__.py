"""Controllers and the positive-tension distribution they share."""

from cablesim.control.controller import Controller, ControlOutput
from cablesim.control.tension_distribution import (
    closed_form_tensions,
    least_violation_tensions,
    pseudo_inverse_tensions,
    solve_tensions,
)
from cablesim.control.tension_options import TensionOptions
from cablesim.control.tension_problem import (
    TensionProblem,
    build_least_violation_qp,
    build_tension_lp,
    build_tension_qp,
    pulley_torque_map,
)
from cablesim.control.tension_solution import (
    BOUND_TOL,
    FALLBACKS,
    RESIDUAL_TOL,
    TensionSolution,
    TensionSolverError,
)
from cablesim.control.tension_solver import TensionSolver

__all__ = [
    "BOUND_TOL",
    "FALLBACKS",
    "RESIDUAL_TOL",
    "ControlOutput",
    "Controller",
    "TensionOptions",
    "TensionProblem",
    "TensionSolution",
    "TensionSolver",
    "TensionSolverError",
    "build_least_violation_qp",
    "build_tension_lp",
    "build_tension_qp",
    "closed_form_tensions",
    "least_violation_tensions",
    "pseudo_inverse_tensions",
    "pulley_torque_map",
    "solve_tensions",
]
