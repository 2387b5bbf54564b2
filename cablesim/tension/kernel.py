"""A tension method with a numba kernel of its own: :class:`KernelTensions`.

The method's kernel ``kernel(W, w, t_min, t_max, t_out) -> int`` (an ``@numba.njit`` function;
W (n, m), w (n,) [N, N·m], this step's bounds t_min, t_max (m,) [N]) writes tensions [N] into
``t_out`` (m,) and returns 0 where it found tensions that meet the wrench within the bounds,
nonzero where it found none. Both loops call the same kernel: the Python loop through
:meth:`KernelTensions.solve`, the compiled loop from the built-in controllers' kernels
(:mod:`cablesim.compiled.tension_plugins`). Tensions the kernel found count where they pass the
checks every method's answer passes (``‖W t − w‖ ≤ RESIDUAL_TOL``, bounds to ``BOUND_TOL``):
the step's ``solver_status`` is then ``"optimal"`` (the method's own answer, verified). Elsewhere
the tension QP (:class:`~cablesim.tension.qp.QPTensions`, with the options' fallback) solves the
step, in Python by DAQP and compiled by the active-set QP, as for the built-in ``qp``.

Register such a method with its kernel: ``register_tension_method(name, factory=MyMethod,
family="qp", kernel=my_kernel)``.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any, ClassVar

import numpy as np

from cablesim.control.solver_status import OPTIMAL
from cablesim.control.tension_solution import TensionSolution
from cablesim.tension.method import Bound, checked_tensions
from cablesim.tension.qp import QPTensions

__all__ = ["KernelTensions"]


class KernelTensions(QPTensions):
    """The kernel's tensions where they pass the checks, the tension QP elsewhere (see the
    module docstring). Subclasses set :attr:`kernel` and :attr:`solver_name`."""

    kernel: ClassVar[Any] = None
    """the method's ``@numba.njit`` kernel ``(W, w, t_min, t_max, t_out) -> int``"""
    solver_name: ClassVar[str] = "kernel"
    """the ``solver`` of the solutions the kernel gives"""

    def solve(
        self, W: np.ndarray, w: np.ndarray, t_min: Bound = None, t_max: Bound = None
    ) -> TensionSolution:
        """The kernel's tensions [N], shape (m,), status ``"optimal"``, where they pass the
        checks; else the tension QP's (:meth:`QPTensions.solve`)."""
        lo, hi = self.bounds(t_min, t_max)
        W = np.ascontiguousarray(W, dtype=float)
        w = np.ascontiguousarray(w, dtype=float)
        t = np.empty(self.n_cables)
        kernel = _kernel_of(type(self))
        if kernel(W, w, lo, hi, t) == 0:
            found = checked_tensions(t, W, w, lo, hi, self.solver_name)
            if found.feasible:
                return replace(found, status=OPTIMAL)
        return super().solve(W, w, t_min, t_max)


def _kernel_of(cls: type) -> Any:
    """``kernel`` from the class body that sets it (a numba function is a descriptor, which an
    instance would bind)."""
    for c in cls.__mro__:
        if c.__dict__.get("kernel") is not None:
            return c.__dict__["kernel"]
    raise NotImplementedError(f"{cls.__name__} sets no kernel")
