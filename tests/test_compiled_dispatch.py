"""The controller kernel inlined into its caller (``dispatch.call_controller_inline``, as the
compiled loop calls it) against the same kernel called (``dispatch.call_controller``).

The inlined body's stores into the output go into arrays the caller reaches by unpacking a
borrowed argument tuple, as the loop reaches them: the case where numba's dead-code elimination
drops stores it cannot tie to an argument (:mod:`cablesim.compiled.array_stores`). The open-loop
kernel is the cheapest to compile; the logs of the loop with every built-in controller are
compared with the Python loop's in ``test_compiled_runner.py``.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numba import njit

from cablesim.compiled.borrow import borrowed
from cablesim.compiled.buffers import kernel_output
from cablesim.compiled.dispatch import CONTROLLER_KINDS, call_controller, call_controller_inline
from cablesim.compiled.open_loop import compile_open_loop
from cablesim.control.open_loop import OpenLoop

SCHEDULE = [(0.0, [1.0, 2.0, 3.0]), (0.3, [4.0, -5.0, 6.5])]


@njit
def _inlined(args: Any) -> Any:
    t, st_, ref_, params_, out_ = args
    st, ref, params, out = borrowed(st_), borrowed(ref_), borrowed(params_), borrowed(out_)
    code = 0
    for _ in range(3):
        code = call_controller_inline(0, t, st, ref, params, out)
    return code


@njit
def _called(args: Any) -> Any:
    t, st, ref, params, out = args
    return call_controller(0, t, st, ref, params, out)


def test_the_inlined_controller_writes_what_the_called_one_writes() -> None:
    controller = OpenLoop(schedule=SCHEDULE, input_kind="motor_torque")
    compiled = compile_open_loop(controller)
    assert CONTROLLER_KINDS[compiled.kernel] == 0
    unused = np.zeros(1)
    for t in (0.1, 0.5):
        inlined, called = kernel_output(3), kernel_output(3)
        code_inlined = _inlined((t, unused, unused, compiled.params, inlined))
        code_called = _called((t, unused, unused, compiled.params, called))
        assert code_inlined == code_called == 0
        expected = SCHEDULE[0 if t < 0.3 else 1][1]
        np.testing.assert_array_equal(called.command, expected)
        for a, b in zip(inlined, called, strict=True):
            np.testing.assert_array_equal(a, b)
        assert inlined.feasible[0] == 1
