"""The choice between a numba kernel and its numpy reference (:mod:`cablesim.evaluation`), which
the run diagnostics, the settling metrics and the pre-flight check share.

The kernel here is a one-line function compiled in this process (no disk cache): "cached" must
find it missing before its first call and present after it, exactly as
:func:`cablesim.compiled._cache.kernel_cached` says.
"""

from __future__ import annotations

import numpy as np
import pytest
from numba import njit

from cablesim.evaluation import EVALUATION_METHODS, KernelChoice


def _kernel() -> object:
    @njit
    def double(x: np.ndarray) -> None:  # pragma: no cover - compiled
        x *= 2.0

    return double


def test_unknown_methods_are_refused() -> None:
    assert set(EVALUATION_METHODS) == {"auto", "numba", "numpy", "cached"}
    with pytest.raises(ValueError, match="method must be one of"):
        KernelChoice("fast", _kernel)


def test_numpy_never_loads_the_kernel() -> None:
    def load() -> object:
        raise AssertionError("loaded")

    choice = KernelChoice("numpy", load)
    assert choice.kernel is None
    assert not choice.use_kernel(np.ones(3))
    assert choice.inner_method == "auto" and not choice.fell_back


def test_without_numba_numba_is_an_error_and_the_others_take_numpy() -> None:
    with pytest.raises(RuntimeError, match="numba is not available for the test kernel"):
        _ = KernelChoice("numba", lambda: None, "the test kernel").kernel
    for method in ("auto", "cached"):
        choice = KernelChoice(method, lambda: None)
        assert not choice.use_kernel(np.ones(3))


def test_cached_looks_once_at_the_first_block() -> None:
    # not compiled yet: numpy for the whole run, and the kernels numpy calls in turn too
    choice = KernelChoice("cached", _kernel)
    kernel = choice.kernel
    assert not choice.use_kernel(np.ones(3))
    assert choice.fell_back and choice.inner_method == "numpy" and choice.kernel is None
    kernel(np.ones(3))  # compiled now: the choice made at the first block stands
    assert not choice.use_kernel(np.ones(3))
    # a choice made once the machine code is there takes the kernel, for every later block
    again = KernelChoice("cached", lambda: kernel)
    assert again.use_kernel(np.ones(3))
    assert again.use_kernel(np.ones(5)) and not again.fell_back and again.inner_method == "auto"


def test_auto_takes_the_kernel_without_looking() -> None:
    choice = KernelChoice("auto", _kernel)
    assert choice.use_kernel(np.ones(3))  # compiles at its call, not here
    assert len(choice.kernel.overloads) == 0


def _double_and_sum() -> object:
    @njit
    def double_and_sum(x: np.ndarray) -> float:  # pragma: no cover - compiled
        x *= 2.0
        return float(x.sum())

    return double_and_sum


def _add_one(x: np.ndarray) -> float:
    """A fallback unlike the kernel, so the result says which of them ran."""
    x += 1.0
    return -1.0


def test_call_takes_the_kernel_where_the_choice_does() -> None:
    for method in ("auto", "numba"):
        x = np.full(3, 3.0)
        assert KernelChoice(method, _double_and_sum).call(x, otherwise=_add_one) == 18.0
        np.testing.assert_array_equal(x, 6.0)
    # "cached" once the machine code is there: the kernel too
    kernel = _double_and_sum()
    kernel(np.ones(3))
    x = np.full(3, 3.0)
    assert KernelChoice("cached", lambda: kernel).call(x, otherwise=_add_one) == 18.0
    np.testing.assert_array_equal(x, 6.0)


def test_call_takes_the_fallback_with_the_same_arguments_otherwise() -> None:
    # "numpy", numba missing, and "cached" before the kernel is compiled: the fallback, given
    # the block's arrays, for every block of the run
    choices = [
        KernelChoice("numpy", _double_and_sum),
        KernelChoice("auto", lambda: None),
        KernelChoice("cached", _double_and_sum),
    ]
    for choice in choices:
        for _ in range(2):
            x = np.full(3, 3.0)
            assert choice.call(x, otherwise=_add_one) == -1.0
            np.testing.assert_array_equal(x, 4.0)
    assert choices[2].fell_back
