"""The compiled kernels' dense solver (cablesim.compiled.linalg) against LAPACK's (numpy)."""

from __future__ import annotations

import numpy as np

from cablesim.compiled.linalg import solve_in_place

#: relative to the solution's size: partial pivoting on matrices of condition ≲ 1e3, ~1e-16 per
#: operation (seen ~1e-15)
SOLVE_RTOL = 1e-12


def _solve(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    x = b.reshape(a.shape[0], -1).copy()
    solve_in_place(a.copy(), a.shape[0], x)
    return x.reshape(b.shape)


def test_solves_as_lapack() -> None:
    rng = np.random.default_rng(7)
    for n in (1, 2, 3, 4, 6):
        for k in (1, 8):
            for _ in range(20):
                a = rng.normal(size=(n, n)) + 0.5 * n * np.eye(n)
                b = rng.normal(size=(n, k))
                expected = np.linalg.solve(a, b)
                scale = 1.0 + np.abs(expected).max()
                np.testing.assert_allclose(_solve(a, b), expected, rtol=0, atol=SOLVE_RTOL * scale)


def test_a_transposed_view_solves_from_the_right() -> None:
    # x a = c row by row, through the transposed view of x (how the loop's cable Jacobian is solved)
    rng = np.random.default_rng(11)
    a = rng.normal(size=(6, 6)) + 3.0 * np.eye(6)
    c = rng.normal(size=(8, 6))
    x = c.copy()
    solve_in_place(a.T.copy(), 6, x.T)
    np.testing.assert_allclose(x @ a, c, rtol=0, atol=SOLVE_RTOL * 10)


def test_it_pivots_past_a_zero_diagonal() -> None:
    # without row swaps the first pivot is 0
    a = np.array([[0.0, 2.0, 1.0], [1.0, 0.0, 3.0], [4.0, 1.0, 0.0]])
    b = np.array([1.0, -2.0, 0.5])
    np.testing.assert_allclose(_solve(a, b), np.linalg.solve(a, b), rtol=0, atol=SOLVE_RTOL * 4)
