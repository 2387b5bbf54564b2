"""The compiled open-loop controller against :meth:`OpenLoop.compute`.

Reference: the Python controller itself, at every control instant of the closed loop run the way
``cablesim.runner.run_scenario`` runs it, and at instants placed on and around schedule times.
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

# Control periods stepped per scenario (the whole of kntu_freefall's 0.5 s at 1 ms).
PERIODS = 500
# The kernel copies the schedule's numbers: the command must be the same float64, bit for bit.
EXACT = 0.0


def _compare(controller: OpenLoop, compiled, t: float, state, ref) -> None:
    """Kernel output at ``t`` [s] equals ``controller.compute`` exactly (NaN where it is NaN)."""
    expected = controller.compute(t, state, ref)
    out = kernel_output(controller.n_cables)
    rc = compiled.kernel(t, kernel_state(state), kernel_reference(ref), compiled.params, out)
    assert rc == 0
    np.testing.assert_allclose(out.command, expected.command, rtol=0, atol=EXACT)
    np.testing.assert_allclose(
        out.tension_command, expected.tension_command, rtol=0, atol=EXACT, equal_nan=True
    )
    assert STATUS_NAMES[int(out.status[0])] == expected.solver_status
    assert bool(out.feasible[0]) == expected.feasible


@pytest.mark.parametrize(
    "name", ["kntu_freefall.toml", "kntu_static100.toml", "kntu_oscillation100.toml"]
)
def test_scenario_periods(name: str) -> None:
    scenario = load_scenario(SCENARIOS / name)
    robot, state, trajectory, controller = prepare_run(scenario)
    assert isinstance(controller, OpenLoop)
    compiled = compile_open_loop(controller)
    controller.reset(state)
    for k in range(PERIODS):
        t = k * scenario.period
        ref = trajectory.evaluate(t)
        _compare(controller, compiled, t, state, ref)
        out = controller.compute(t, state, ref)
        robot.step(out.command, scenario.steps_per_period)
        state = robot.state()


@pytest.mark.parametrize("input_kind", ["motor_torque", "cable_tension"])
def test_three_entry_schedule(input_kind: str) -> None:
    """Instants on each schedule time, within its tolerance before it, just outside that
    tolerance, between entries and past the last one."""
    schedule = [(0.0, [1.0, 2.0, 3.0]), (0.3, [4.0, 5.0, 6.0]), (1.7, [7.0, 8.0, 9.0])]
    controller = OpenLoop(schedule=schedule, input_kind=input_kind)
    compiled = compile_open_loop(controller)
    scenario = load_scenario(SCENARIOS / "kntu_static100.toml")
    _, state, trajectory, _ = prepare_run(scenario)
    ref = trajectory.evaluate(0.0)
    instants = [0.0, 1e-12, 0.1, 3 * 0.1, 0.3, 1.7, 17 * 0.1, 5.0, 1e6]
    for t_k, _ in schedule:
        tol = SCHEDULE_TIME_TOLERANCE * max(1.0, t_k)
        instants += [t_k - 0.5 * tol, t_k - 2.0 * tol, np.nextafter(t_k, -np.inf)]
    for t in instants:
        _compare(controller, compiled, float(t), state, ref)
    # 3·0.1 = 0.30000000000000004 and 17·0.1 = 1.7000000000000002: the entries apply there
    out = kernel_output(3)
    compiled.kernel(3 * 0.1, kernel_state(state), kernel_reference(ref), compiled.params, out)
    assert out.command.tolist() == [4.0, 5.0, 6.0]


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
