"""The robot's state as the compiled loop reads it, against :meth:`cablesim.Robot.state`."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from numba import typeof, types

from cablesim.compiled._cache import entry_point
from cablesim.compiled.buffers import kernel_state
from cablesim.compiled.robot_kernels import _inverse, read_state_kernel, robot_params
from cablesim.runner import prepare_run
from cablesim.scenario import load_scenario

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"
#: one scenario per drive: elastic winches, rigid pulleys, slack-capable spools, force-driven
#: cables with the cable-inertia hook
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


def _read_state(rp: Any, st: Any, with_tension: bool, time: float) -> None:
    """:func:`read_state` for the drive of ``rp``, by the machine code of
    :func:`read_state_kernel` (the drive's kind a literal), called as the runner calls the loop:
    through its entry point.
    numba's dispatch of a call from Python would redo the literal-argument analysis on every call
    (~0.1 s each, most of this test's time); the types of every argument still pick the machine
    code, as the dispatch would."""
    signature = (typeof(rp), typeof(st), typeof(with_tension), typeof(time))
    signature += (types.literal(int(rp.drive)),)
    code = _READ_STATE.get(signature)
    if code is None:
        code = entry_point(read_state_kernel, signature, cached_only=False)[0]
        _READ_STATE[signature] = code
    code(rp, st, with_tension, time, int(rp.drive))


#: :func:`read_state_kernel`'s entry points by argument types
_READ_STATE: dict[tuple[Any, ...], Any] = {}


@pytest.mark.slow  # compiles the state kernel for the drive (30-50 s each in CI)
@pytest.mark.parametrize("name", CASES)
def test_read_state_is_robot_state(name: str) -> None:
    robot, state, trajectory, controller = prepare_run(load_scenario(SCENARIOS / f"{name}.toml"))
    controller.reset(state)
    params = robot_params(robot)
    nsub = load_scenario(SCENARIOS / f"{name}.toml").steps_per_period
    period = robot.timestep * nsub
    for k in range(PERIODS):
        out = controller.compute(k * period, state, trajectory.evaluate(k * period))
        robot.step(out.command, nsub)
        for with_tension in (False, True):
            expected = robot.state(tension=with_tension)
            got = kernel_state(expected)
            for field in got._fields:
                getattr(got, field)[...] = -1.0  # every field must be written
            _read_state(params, got, with_tension, robot.time)
            for field in got._fields:
                a = np.asarray(getattr(expected, field), dtype=float)
                b = getattr(got, field)
                if np.isnan(a).all() and a.size:
                    assert np.isnan(b).all(), (k, field)
                    continue
                err = np.abs(a - b) / (1.0 + np.abs(a))
                assert err.size == 0 or err.max() <= STATE_RTOL, (k, field, err.max())
        state = robot.state(tension=False)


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
