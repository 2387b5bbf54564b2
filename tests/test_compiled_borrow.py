"""Borrowed arrays (:func:`cablesim.compiled.borrow.borrowed`): numba arrays of the same dtype,
dimensions and layout, writable views of the owners' memory, with no reference counting."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit, types

from cablesim.compiled.borrow import BorrowedArray, borrowed


class Inner(NamedTuple):
    a: np.ndarray
    k: int


class Outer(NamedTuple):
    x: np.ndarray  # (3,)
    grid: np.ndarray  # (2, 3) C order
    column: np.ndarray  # a strided view (layout "A")
    inner: Inner
    pair: tuple[np.ndarray, float]
    nothing: tuple[()]


@njit
def _touch(value: Outer) -> float:
    value.x[0] += 1.0
    value.grid[1, 2] = 7.0
    value.column[1] = -3.0
    value.inner.a[:] = value.inner.k
    return value.x.sum() + value.grid.sum() + value.column.sum() + value.pair[1]


@njit
def _borrow_and_touch(value: Outer) -> tuple[float, float]:
    mine = borrowed(value)
    total = 0.0
    for _ in range(3):
        total = _touch(mine)
    return total, _touch(value)


def _outer() -> Outer:
    base = np.arange(12.0).reshape(3, 4)
    return Outer(
        np.zeros(3),
        np.ones((2, 3)),
        base[:, 1],
        Inner(np.zeros(4), 5),
        (np.zeros(2), 0.5),
        (),
    )


def test_borrowed_values_write_through_to_the_owners() -> None:
    value = _outer()
    base_column = value.column.copy()
    borrowed_total, owned_total = _borrow_and_touch(value)
    # four calls of _touch in all: x[0] counts them; the other writes are idempotent
    assert value.x[0] == 4.0
    assert value.grid[1, 2] == 7.0
    assert value.column[1] == -3.0 and value.column[0] == base_column[0]
    np.testing.assert_array_equal(value.inner.a, 5.0)
    expected = 4.0 + (5 * 1.0 + 7.0) + (base_column.sum() - base_column[1] - 3.0) + 0.5
    assert owned_total == expected
    assert borrowed_total == expected - 1.0  # before the last call's x[0] += 1


def _arrays(outer) -> list:  # type: ignore[no-untyped-def, type-arg]
    """The numba types of the arrays of an ``Outer``'s numba type (x, grid, column, inner.a,
    pair[0])."""
    return [outer[0], outer[1], outer[2], outer[3][0], outer[4][0]]


def _specialisations(kernel) -> tuple:  # type: ignore[no-untyped-def, type-arg]
    """(owned, borrowed) signatures of ``kernel`` (a function of an ``Outer``)."""
    signatures = list(kernel.signatures)
    assert len(signatures) == 2
    (owned,) = [s for s in signatures if not isinstance(s[0][0], BorrowedArray)]
    (lent,) = [s for s in signatures if isinstance(s[0][0], BorrowedArray)]
    return owned, lent


def test_borrowed_arrays_are_numba_arrays_of_their_own_type() -> None:
    # the borrowed tuple reaches _touch as the same arrays (dtype, dimensions, layout, the
    # column's "A" included) of the borrowed type: one specialisation for each
    _borrow_and_touch(_outer())
    owned, lent = _specialisations(_touch)
    for plain, mine in zip(_arrays(owned[0]), _arrays(lent[0]), strict=True):
        assert isinstance(mine, BorrowedArray) and isinstance(mine, types.Array)
        assert (mine.dtype, mine.ndim, mine.layout, mine.mutable) == (
            plain.dtype,
            plain.ndim,
            plain.layout,
            plain.mutable,
        )
        assert mine != plain
    assert lent[0][3][1] == owned[0][3][1] and lent[0][4][1] == owned[0][4][1]


def _nrt_calls(kernel, signature) -> int:  # type: ignore[no-untyped-def, type-arg]
    """Calls of numba's reference counting in the optimised machine code of one
    specialisation of ``kernel`` (its own function, not the functions it calls)."""
    llvm = kernel.inspect_llvm(signature)
    name = kernel.overloads[signature].fndesc.mangled_name
    lines = llvm.splitlines()
    (start,) = [
        i
        for i, line in enumerate(lines)
        if line.startswith("define") and (f"@{name}(" in line or f'@"{name}"(' in line)
    ]
    end = lines.index("}", start)
    body = "\n".join(lines[start:end])
    return body.count("@NRT_incref") + body.count("@NRT_decref")


def test_borrowed_arrays_are_not_reference_counted() -> None:
    # the same function of the same arrays: owned, numba counts the arrays it reads from
    # the tuple (increfs and decrefs, a call each); borrowed, it emits no counting at all
    _borrow_and_touch(_outer())
    owned, lent = _specialisations(_touch)
    assert _nrt_calls(_touch, owned) > 0
    assert _nrt_calls(_touch, lent) == 0


def test_borrowed_arrays_unify_as_borrowed() -> None:
    lent = BorrowedArray(types.float64, 1, "C")
    other = BorrowedArray(types.float64, 1, "A")
    plain = types.Array(types.float64, 1, "C")
    assert isinstance(lent.unify(None, other), BorrowedArray)
    assert lent.unify(None, other).layout == "A"
    # with an owned array the result is owned: its reference must be counted
    assert type(lent.unify(None, plain)) is types.Array
    assert type(plain.unify(None, lent)) is types.Array


def test_borrowed_is_the_identity_in_python() -> None:
    value = _outer()
    assert borrowed(value) is value


@njit
def _either(value: Outer, owned: np.ndarray, lend: bool) -> float:
    mine = borrowed(value)
    # one variable given a borrowed array or an owned one (numba unifies them as its array)
    x = mine.x if lend else owned
    x[1] = 2.0
    return x.sum()


def test_a_variable_of_borrowed_or_owned_arrays_is_an_array() -> None:
    value = _outer()
    owned = np.ones(3)
    assert _either(value, owned, True) == 2.0 and value.x[1] == 2.0
    assert _either(value, owned, False) == 4.0 and owned[1] == 2.0
