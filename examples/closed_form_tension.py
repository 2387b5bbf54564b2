"""A tension method of one's own that runs in the compiled loop: the improved closed form
(``improved_closed_form``), as one plug-in file (docs/extending.md, "Adding a tension method").

Around the middle of each step's bounds t_mid = (t_min + t_max)/2 the closed form
t = t_mid + W⁺(w − W t_mid) is the tension vector nearest t_mid that meets the wrench; where a
cable leaves its bounds, the worst one is held at the bound it crossed and the others are
recomputed, until they fit or fewer free cables than DOF remain. Fast (a few small solves) but
neither optimal once a cable is held nor complete: where it finds no tensions the tension QP
solves the step (:class:`~cablesim.tension.kernel.KernelTensions`), with the options' fallback.

The law is one numba kernel, :func:`closed_form_kernel`: the Python loop calls it through
``ImprovedClosedForm.solve``, and the built-in controllers' compiled kernels call it in place of
their compiled distribution, so both loops compute the same tensions.

Use: ``cablesim run examples/closed_form_tension.toml --plugin examples/closed_form_tension.py``.
"""

from __future__ import annotations

from typing import Any, ClassVar

import numba
import numpy as np

from cablesim import register_tension_method
from cablesim.compiled.tension import minimum_norm
from cablesim.control import BOUND_TOL
from cablesim.tension.kernel import KernelTensions


@numba.njit
def closed_form_kernel(W, w, t_min, t_max, t_out):  # type: ignore[no-untyped-def]
    """The improved closed form around the middle of the bounds: tensions [N] into ``t_out``,
    shape (m,), for W, shape (n, m), the wrench w [N, N·m], shape (n,), and this step's bounds
    t_min, t_max [N], shape (m,). Returns 0 where the tensions fit the bounds (to BOUND_TOL),
    1 where the cables ran out first."""
    n, m = W.shape
    free = np.ones(m, dtype=np.bool_)
    mid = 0.5 * (t_min + t_max)
    for k in range(m):
        t_out[k] = mid[k]
    while True:
        nf = 0
        for k in range(m):
            if free[k]:
                nf += 1
        Wf = np.empty((n, nf))
        rhs = w.copy()  # w − W t: the held cables at their bounds, the free ones at t_mid
        for i in range(n):
            j = 0
            for k in range(m):
                rhs[i] -= W[i, k] * t_out[k]
                if free[k]:
                    Wf[i, j] = W[i, k]
                    j += 1
        step = np.empty(nf)
        minimum_norm(Wf, rhs, step)  # W_f⁺ (w − W t)
        j = 0
        worst, violation = -1, -np.inf
        for k in range(m):
            if free[k]:
                t_out[k] = mid[k] + step[j]
                j += 1
                v = max(t_min[k] - t_out[k], t_out[k] - t_max[k])
                if v > violation:
                    worst, violation = k, v
        if violation <= BOUND_TOL:
            return 0
        if nf - 1 < n:
            return 1
        t_out[worst] = t_min[worst] if t_out[worst] < t_min[worst] else t_max[worst]
        free[worst] = False
        for k in range(m):
            if free[k]:
                t_out[k] = mid[k]


class ImprovedClosedForm(KernelTensions):
    """The improved closed form (see the module docstring); the tension QP where it fails."""

    kernel: ClassVar[Any] = closed_form_kernel
    solver_name: ClassVar[str] = "improved_closed_form"


register_tension_method(
    "improved_closed_form",
    factory=ImprovedClosedForm,
    family="qp",  # within the bounds; the QP (and the options' fallback) where it finds none
    kernel=closed_form_kernel,  # the built-in controllers' compiled kernels call it
    summary="the improved closed form around the middle of the bounds, the QP where it fails",
)
