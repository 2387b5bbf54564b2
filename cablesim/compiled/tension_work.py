"""Work arrays of the compiled tension distribution, made once per structure-matrix shape.

:func:`cablesim.compiled.tension.solve_distribution` and
:func:`~cablesim.compiled.tension.minimum_norm_in` write every intermediate of a solve into a
:class:`TensionWork` instead of allocating it: a numba ``np.empty`` costs a heap allocation and
its release (~34 ns each, ~14 arrays per active-set solve), a visible part of a control period.
Each controller's kernel parameters carry one :class:`TensionWork` made by :func:`tension_work`
for its W of shape (n, m); a solve overwrites it and leaves in it one thing the next one reads:
the active set it ended with (``last``), the first guess of the next period's solve (verified
before it is used, so any contents give the same tensions).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

__all__ = ["TensionWork", "tension_work"]


class TensionWork(NamedTuple):
    """Scratch arrays of one distribution for a structure matrix W of shape (n, m) (n wrench
    rows, m cables; mm = max(n, m)). Contents are meaningless between calls; units are those of
    the quantity a solve holds there (tensions [N], wrench rows [N or N·m])."""

    G: np.ndarray  # (n, n) W D⁻¹ Wᵀ or W Wᵀ and its Cholesky factor
    y: np.ndarray  # (n,) the minimum-norm solve's right-hand side and solution
    res: np.ndarray  # (n,) W t − w, or the closed form's right-hand side
    wt: np.ndarray  # (n,) the wrench the objective phase meets
    lam: np.ndarray  # (n,) multipliers λ of the free cables' columns
    U: np.ndarray  # (n, n) orthonormal basis of the free cables' columns
    t: np.ndarray  # (m,) tensions of the active-set phases [N]
    ref: np.ndarray  # (m,) the clip fallback's reference tensions [N]
    g: np.ndarray  # (m,) the objective's gradient
    h: np.ndarray  # (m,) the reduced step
    K: np.ndarray  # (m, m) the reduced Hessian Zᵀ D Z and its Cholesky factor
    Z: np.ndarray  # (m, m) null-space basis of the free cables' columns (rows)
    state: np.ndarray  # (m,) int64: each cable free, at its lower or at its upper bound
    F: np.ndarray  # (m,) int64: the free cables
    A: np.ndarray  # (mm, mm) the free columns (or rows), Householder R in place
    V: np.ndarray  # (mm, mm) Householder reflectors
    beta: np.ndarray  # (mm,) Householder factors
    p: np.ndarray  # (2 mm,) step of the free cables and its right-hand side
    last: np.ndarray  # (m,) int64: the active set of the last verified solve (all free at first)


def tension_work(n: int, m: int) -> TensionWork:
    """A :class:`TensionWork` for a structure matrix of n rows and m cables, all zeros.

    Plain numpy: the controllers' kernel builders call it from Python (also where the run then
    takes the Python loop, which must not wait for a compile); the compiled code only reads and
    overwrites the arrays it is given."""
    mm = max(n, m)
    return TensionWork(
        np.zeros((n, n)),
        np.zeros(n),
        np.zeros(n),
        np.zeros(n),
        np.zeros(n),
        np.zeros((n, n)),
        np.zeros(m),
        np.zeros(m),
        np.zeros(m),
        np.zeros(m),
        np.zeros((m, m)),
        np.zeros((m, m)),
        np.zeros(m, np.int64),
        np.zeros(m, np.int64),
        np.zeros((mm, mm)),
        np.zeros((mm, mm)),
        np.zeros(mm),
        np.zeros(2 * mm),
        np.zeros(m, np.int64),
    )
