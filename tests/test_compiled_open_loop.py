"""The open-loop schedule law against the schedule read by hand, as the Python controller and the
compiled kernel give it.

The law is one function (:func:`cablesim.control.open_loop.write_open_loop_command`), called as
it is by :class:`OpenLoop` and compiled into its kernel, so the two are checked against the
expected entries, not against each other; the logs of the Python and the compiled loop are
compared end to end in ``test_compiled_runner.py`` (kntu_freefall, kntu_static100,
kntu_oscillation100).
"""

from __future__ import annotations

from pathlib import Path

import numba
import numpy as np
import pytest

from cablesim.compiled.buffers import (
    STATUS_NAMES,
    kernel_output,
    kernel_reference,
    kernel_state,
)
from cablesim.compiled.open_loop import compile_open_loop
from cablesim.control.open_loop import SCHEDULE_TIME_TOLERANCE, OpenLoop
from cablesim.runner import prepare_run
from cablesim.scenario import load_scenario

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"

SCHEDULE = [(0.0, [1.0, 2.0, 3.0]), (0.3, [4.0, 5.0, 6.0]), (1.7, [7.0, 8.0, 9.0])]


def _instants() -> list[tuple[float, int]]:
    """(t [s], index of the entry in force) read off the schedule: on each start time, within
    its tolerance before it (the entry applies), just outside that tolerance (the one before),
    between entries and past the last one. 3·0.1 = 0.30000000000000004 and
    17·0.1 = 1.7000000000000002 lie on the second and third start times."""
    cases = [(0.0, 0), (1e-12, 0), (0.1, 0), (3 * 0.1, 1), (0.3, 1), (1.7, 2), (17 * 0.1, 2)]
    cases += [(5.0, 2), (1e6, 2)]
    for k, (t_k, _) in enumerate(SCHEDULE):
        tol = SCHEDULE_TIME_TOLERANCE * max(1.0, t_k)
        cases += [(t_k - 0.5 * tol, k), (float(np.nextafter(t_k, -np.inf)), k)]
        cases += [(t_k - 2.0 * tol, max(k - 1, 0))]  # before the first entry: the first
    return cases


@pytest.mark.parametrize("input_kind", ["motor_torque", "cable_tension"])
def test_three_entry_schedule_by_hand(input_kind: str) -> None:
    controller = OpenLoop(schedule=SCHEDULE, input_kind=input_kind)
    compiled = compile_open_loop(controller)
    scenario = load_scenario(SCENARIOS / "kntu_static100.toml")
    _, state, trajectory, _ = prepare_run(scenario)
    ref = trajectory.evaluate(0.0)
    ks, kr, out = kernel_state(state), kernel_reference(ref), kernel_output(3)
    for t, k in _instants():
        command = np.array(SCHEDULE[k][1])
        # the command itself for force-controlled cables; none asked of torque-driven winches
        tension = command if input_kind == "cable_tension" else np.full(3, np.nan)
        python = controller.compute(t, state, ref)
        assert compiled.kernel(t, ks, kr, compiled.params, out) == 0
        for got, status, feasible in (
            (python.command, python.solver_status, python.feasible),
            (out.command, STATUS_NAMES[int(out.status[0])], bool(out.feasible[0])),
        ):
            assert got.tolist() == command.tolist(), f"t = {t!r}"
            assert status == "open_loop" and feasible
        for got in (python.tension_command, out.tension_command):
            np.testing.assert_array_equal(got, tension)


def test_kernel_in_a_compiled_loop() -> None:
    """The kernel called from compiled code, as the step loop calls it (its cost per call is
    in ``tools/bench_kernels.py``): the last call, at t = 1.9999 s, gives the third entry."""
    controller = OpenLoop(schedule=[(0.0, [1.0] * 8), (0.5, [2.0] * 8), (1.0, [3.0] * 8)])
    compiled = compile_open_loop(controller)
    scenario = load_scenario(SCENARIOS / "kntu_static100.toml")
    _, state, trajectory, _ = prepare_run(scenario)
    ks, kr, out = kernel_state(state), kernel_reference(trajectory.evaluate(0.0)), kernel_output(8)
    compiled.kernel(0.0, ks, kr, compiled.params, out)
    _loop(compiled.kernel, 20000, ks, kr, compiled.params, out)
    assert out.command[0] == 3.0


@numba.njit
def _loop(kernel, calls, ks, kr, params, out):
    """``calls`` kernel calls from compiled code, as the step loop makes them."""
    for k in range(calls):
        kernel(k * 1e-4, ks, kr, params, out)
