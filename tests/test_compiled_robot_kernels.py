"""The robot's state as the compiled loop reads it, against :meth:`cablesim.Robot.state`."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from cablesim.compiled.loop import LOOP_RUNNING
from cablesim.compiled.robot_kernels import _inverse
from cablesim.runner import compile_program, prepare_run
from cablesim.scenario import load_scenario

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"
#: one scenario per drive: elastic winches, rigid pulleys, slack-capable spools, force-driven
#: cables with the cable-inertia hook. Each is a seed scenario, so the loop's machine code these
#: cases run is the one ``test_compiled_runner`` compiles for the same run (one compile per
#: robot in the suite, shared through the kernel cache, not one more here)
CASES = (
    "khosravi2011_setpoint",
    "trevisani2006_line",
    "trevisani2006_circle_slack",
    "kntu_lspb_qp",
)
PERIODS = 200
#: relative to 1 + |value|: the same quantities from the same MuJoCo arrays, summed in another
#: order (scalar loops against numpy's BLAS calls, a closed-form 2×2/3×3 inverse against LAPACK);
#: ~1e-15 per operation through conditions ≤ 100 (seen 1.2e-14, the SCARA's Jacobian)
STATE_RTOL = 1e-11


@pytest.mark.slow  # loads (or, on a cold cache, compiles: 1-3 min) the loop of each robot
@pytest.mark.parametrize("name", CASES)
def test_read_state_is_robot_state(name: str) -> None:
    """After every control period of the compiled loop, the state its ``read_state`` left in the
    loop's state buffer is :meth:`Robot.state` of the same MuJoCo data, field by field: the
    machine code the run steps with, called as the runner calls it (through its entry point),
    a period per call. Two copies of the run side by side: one whose states skip the tensions
    where they need an acceleration stage (``tension=False``, a run's), one whose states carry
    them (``tension=True``, the analytic comparison's); the same machine code.

    Every field must be written: the loop's controller reads the buffer, so it cannot be filled
    with a sentinel before the period, but a missed store leaves the last period's value, which
    differs from the new state wherever the field changes along the run (the initial buffer is
    the Python state with its tensions: a missed NaN shows at once). A field constant along the
    run (a translational platform's fixed orientation) holds its value either way."""
    scenario = load_scenario(SCENARIOS / f"{name}.toml")
    periods = min(PERIODS, scenario.n_periods - 1)  # (the loop's last period reads tensions)
    runs = []
    for with_tension in (False, True):
        robot, state, trajectory, controller = prepare_run(scenario)
        controller.reset(state)
        program, why = compile_program(scenario, robot, state, trajectory, controller)
        assert program is not None, why
        if with_tension:
            program.keep_state_tensions()
        runs.append((with_tension, robot, program))
    for k in range(periods):
        for with_tension, robot, program in runs:
            got = program.state
            status, stopped, _, _ = program.run_periods(k, k + 1)
            assert (status, stopped) == (LOOP_RUNNING, k + 1), (k, status)
            # the Python robot's view of what the loop did: the command it holds, the
            # acceleration stage under it not computed yet
            robot.set_command(program.output.command)
            expected = robot.state(tension=with_tension)
            for field in got._fields:
                a = np.asarray(getattr(expected, field), dtype=float)
                b = getattr(got, field)
                if np.isnan(a).all() and a.size:
                    assert np.isnan(b).all(), (k, with_tension, field)
                    continue
                err = np.abs(a - b) / (1.0 + np.abs(a))
                assert err.size == 0 or err.max() <= STATE_RTOL, (k, with_tension, field, err)


def test_small_inverses_are_inverses() -> None:
    # round-off of a 2×2/3×3 adjugate on matrices of condition ≲ 100: ~1e-14
    rng = np.random.default_rng(3)
    for n in (2, 3, 4, 6):
        for _ in range(100):
            a = rng.normal(size=(n, n)) + n * np.eye(n)
            # the kernels' work array is 6×6: only its n×n corner is written
            inverse = np.full((6, 6), np.nan)
            _inverse(a, n, inverse)
            np.testing.assert_allclose(inverse[:n, :n] @ a, np.eye(n), atol=1e-12)
