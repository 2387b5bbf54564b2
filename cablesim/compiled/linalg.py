"""The one small dense solver of the compiled kernels: Gaussian elimination with partial
pivoting, rows swapped whole (as LAPACK's ``gesv`` that ``np.linalg.solve`` calls), on the ≤ 6×6
systems of the loop and the analytic plants: the cable Jacobian J = J_q J_t⁻¹ of a spatial
platform (:mod:`cablesim.compiled.robot_kernels`, one right-hand side per cable) and the twist
rate M ν̇ = f of the generic plant (:mod:`~cablesim.compiled.plant_generic`, one right-hand
side; the KNTU plant solves its M by its block structure instead).

No LAPACK call and no allocation: the factors overwrite the matrix and the solution the
right-hand sides, which are eliminated with it (no pivot array: the kernels' parameter tuples stay
as small as they were, and every array in them costs at each call of a kernel).
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = ["solve_in_place"]


@njit(cache=True)
def solve_in_place(a: np.ndarray, n: int, b: np.ndarray) -> None:
    """b[:n, :] ← A⁻¹ b[:n, :] for A = a[:n, :n], by Gaussian elimination with partial pivoting;
    ``a`` is overwritten by its LU factors (L unit lower below the diagonal, U on and above),
    ``b`` (n, k) holds k right-hand sides (any strides: a transposed view solves x A = c)."""
    k_rhs = b.shape[1]
    for k in range(n):
        p = k
        big = abs(a[k, k])
        for i in range(k + 1, n):
            if abs(a[i, k]) > big:
                big = abs(a[i, k])
                p = i
        if p != k:
            for j in range(n):
                a[k, j], a[p, j] = a[p, j], a[k, j]
            for c in range(k_rhs):
                b[k, c], b[p, c] = b[p, c], b[k, c]
        pivot = a[k, k]
        for i in range(k + 1, n):
            f = a[i, k] / pivot
            a[i, k] = f
            for j in range(k + 1, n):
                a[i, j] -= f * a[k, j]
            for c in range(k_rhs):
                b[i, c] -= f * b[k, c]
    for c in range(k_rhs):
        for i in range(n - 1, -1, -1):
            s = b[i, c]
            for j in range(i + 1, n):
                s -= a[i, j] * b[j, c]
            b[i, c] = s / a[i, i]
