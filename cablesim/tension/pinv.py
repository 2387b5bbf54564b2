"""The minimum-norm tensions t = W⁺ w (paper 002), without bounds.

W t = w holds exactly where W has full row rank, but nothing keeps t ≥ 0: a cable may be asked to
push. The solution says whether the tensions fit the bounds (``feasible``); the controller decides
what it commands (paper 002's controller clamps to the actuators' range). The backend name
(``solver``) is not used.
"""

from __future__ import annotations

import numpy as np

from cablesim.control.tension_distribution import pseudo_inverse_tensions
from cablesim.control.tension_options import TensionOptions
from cablesim.control.tension_solution import TensionSolution
from cablesim.tension.method import Bound, TensionMethod, checked_tensions

__all__ = ["PseudoInverseTensions", "pinv_kernel_code"]


class PseudoInverseTensions(TensionMethod):
    """The minimum-norm tensions (see the module docstring)."""

    def solve(
        self, W: np.ndarray, w: np.ndarray, t_min: Bound = None, t_max: Bound = None
    ) -> TensionSolution:
        """W⁺ w [N], shape (m,), checked against this step's bounds (status "feasible" or
        "infeasible", solver "pseudo_inverse")."""
        lo, hi = self.bounds(t_min, t_max)
        return checked_tensions(pseudo_inverse_tensions(W, w), W, w, lo, hi, "pseudo_inverse")


def pinv_kernel_code(options: TensionOptions) -> int:
    """The compiled distribution's minimum-norm solve (any backend name)."""
    from cablesim.compiled.tension import METHOD_PINV

    return METHOD_PINV
