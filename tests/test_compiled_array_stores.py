"""Stores into arrays held in tuples survive numba's dead-code elimination
(:mod:`cablesim.compiled.array_stores`).

Each kernel writes into a field of a named tuple that it reaches the way the compiled loop
reaches its state: unpacked from an argument tuple, or through
:func:`cablesim.compiled.borrow.borrowed`. Each also calls an ``inline="always"`` overload, as
the loop calls the drive dispatch: inlining it makes numba run its dead-code elimination over
the kernel, which without the rule drops these stores (numba 0.68), and the arrays keep their
old values.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np
from numba import njit
from numba.core import ir, ir_utils
from numba.extending import overload

import cablesim.compiled  # noqa: F401  (registers the rule)
from cablesim.compiled.borrow import borrowed


class _State(NamedTuple):
    x: np.ndarray


def _inlined() -> None:
    """An overload numba inlines at the typed level (a trigger of its dead-code elimination)."""


@overload(_inlined, inline="always")
def _inlined_impl():  # (unannotated: numba matches it to the implementations' parameters)
    return lambda: None


@njit
def _store_unpacked(args: Any) -> None:
    _, st = args
    _inlined()
    for i in range(st.x.shape[0]):
        st.x[i] = i + 1.0


@njit
def _store_borrowed(args: Any) -> None:
    _, st = borrowed(args)
    _inlined()
    for i in range(st.x.shape[0]):
        st.x[i] = i + 1.0


@njit
def _add_in_place(args: Any) -> None:
    _, st = args
    _inlined()
    x = st.x
    x += 1.0


def test_stores_into_unpacked_and_borrowed_tuples_are_kept() -> None:
    for kernel in (_store_unpacked, _store_borrowed):
        st = _State(np.zeros(3))
        kernel((0, st))
        np.testing.assert_array_equal(st.x, [1.0, 2.0, 3.0], err_msg=kernel.__name__)


def test_an_in_place_update_of_an_unpacked_array_is_kept() -> None:
    st = _State(np.zeros(3))
    _add_in_place((0, st))
    np.testing.assert_array_equal(st.x, [1.0, 1.0, 1.0])


def test_the_rule_is_registered_once_for_both_statements() -> None:
    from cablesim.compiled.array_stores import keep_array_stores

    before = {node: ir_utils.remove_dead_extensions[node] for node in (ir.SetItem, ir.Assign)}
    keep_array_stores()
    for node, handler in before.items():
        assert ir_utils.remove_dead_extensions[node] is handler
