"""The tension QP: the tensions closest to a reference within the bounds (the default method).

    min ½ Σ ρ_i (t_i − t_ref,i)²   s.t.   W t = w,   t_min ≤ t ≤ t_max

with t_ref the options' target (default: the middle of the bounds) and ρ = 1. Solved exactly by
DAQP's dual active set on preallocated buffers (``solver = "daqp"``), or by any qpsolvers backend;
in the compiled loop by the active-set kernel of :mod:`cablesim.compiled.tension`.
"""

from __future__ import annotations

import numpy as np

from cablesim.control.tension_options import TensionOptions
from cablesim.control.tension_problem import TensionProblem, build_tension_qp
from cablesim.tension.method import BoundedTensions

__all__ = ["QPTensions", "qp_kernel_code"]


class QPTensions(BoundedTensions):
    """The tension QP (see the module docstring)."""

    objective = "qp"

    def problem(
        self, W: np.ndarray, w: np.ndarray, t_min: np.ndarray, t_max: np.ndarray
    ) -> TensionProblem:
        """``build_tension_qp`` for one step."""
        return build_tension_qp(W, w, t_min, t_max, t_ref=self.t_ref)


def qp_kernel_code(options: TensionOptions) -> int | None:
    """The compiled distribution's QP, for the DAQP backend (the kernel gives its numbers)."""
    from cablesim.compiled.tension import METHOD_QP

    return METHOD_QP if options.solver == "daqp" else None
