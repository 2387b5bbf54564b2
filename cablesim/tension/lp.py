"""The tension LP: the least costly tensions within the bounds (paper 001's min Σ τ).

    min cᵀ t   s.t.   W t = w,   t_min ≤ t ≤ t_max

with the controller's cost c per newton (1 by default; r for paper 001's torques). Solved by
DAQP (``solver = "daqp"``) or any qpsolvers backend; in the compiled loop by the active-set
kernel of :mod:`cablesim.compiled.tension` (the simplex method from the least-violation vertex).
"""

from __future__ import annotations

import numpy as np

from cablesim.control.tension_options import TensionOptions
from cablesim.control.tension_problem import TensionProblem, build_tension_lp
from cablesim.tension.method import BoundedTensions

__all__ = ["LPTensions", "lp_kernel_code"]


class LPTensions(BoundedTensions):
    """The tension LP (see the module docstring)."""

    objective = "lp"

    def problem(
        self, W: np.ndarray, w: np.ndarray, t_min: np.ndarray, t_max: np.ndarray
    ) -> TensionProblem:
        """``build_tension_lp`` for one step."""
        return build_tension_lp(W, w, self.cost, t_min, t_max)


def lp_kernel_code(options: TensionOptions) -> int | None:
    """The compiled distribution's LP, for the DAQP backend (the kernel gives its numbers)."""
    from cablesim.compiled.tension import METHOD_LP

    return METHOD_LP if options.solver == "daqp" else None
