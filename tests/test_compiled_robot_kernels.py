"""The robot's state as the compiled loop reads it, against :meth:`cablesim.Robot.state`."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from cablesim.compiled.linalg import solve_in_place
from cablesim.compiled.loop import LOOP_RUNNING
from cablesim.compiled.robot_kernels import _free_platform_solve, _inverse, _solve_right
from cablesim.runner import compile_program, prepare_run
from cablesim.scenario import load_scenario

#: x a = b solved by partial pivoting against LAPACK (numpy) on a rotation block: condition 1,
#: ~1e-16 per operation over ~20 operations an entry (as tests/test_compiled_linalg.py)
SOLVE_RTOL = 1e-12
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


def _bits(a: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(a).view(np.int64)


def _whole_elimination(b: np.ndarray, a: np.ndarray) -> np.ndarray:
    # x a = b by the elimination of every column of aᵀ (what _solve_right does without the split)
    x = b.copy()
    solve_in_place(a.T.copy(), a.shape[0], x.T)
    return x


def _free_platform_jacobian(rng: np.random.Generator) -> np.ndarray:
    # [[I₃, 0], [0, R]]: a free joint's task Jacobian at its body's origin (R a rotation)
    q = rng.normal(size=4)
    w, x, y, z = q / np.linalg.norm(q)
    rot = np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )
    jt = np.zeros((6, 6))
    jt[:3, :3] = np.eye(3)
    jt[3:, 3:] = rot
    return jt


def test_the_free_platform_split_changes_no_bit() -> None:
    """The cable Jacobian of a free platform solved by eliminating its rotation block alone is
    the whole elimination's bit for bit, zeros' signs included, and LAPACK's to round-off; right-
    hand sides with a zero where the split would change a sign bit (−0.0 in the rotation columns,
    a zero in the translation columns), or a non-finite value, take the whole elimination."""
    rng = np.random.default_rng(5)
    split = 0
    for case in range(400):
        jt = _free_platform_jacobian(rng)
        b = rng.normal(size=(8, 6))
        if case % 4 == 1:
            b[rng.integers(8), 3 + rng.integers(3)] = -0.0  # would become +0.0 under the split
            b[:, :3] = -np.abs(b[:, :3])  # negative products: 0.0 · b = −0.0
        elif case % 4 == 2:
            b[rng.integers(8), rng.integers(3)] = rng.choice([0.0, -0.0])
        elif case % 4 == 3:
            b[rng.integers(8), rng.integers(6)] = rng.choice([np.inf, -np.inf, np.nan])
        split += bool(_free_platform_solve(b, jt, 6, 8, np.zeros((8, 6))))
        x = np.zeros((8, 6))
        _solve_right(b, jt, 6, 8, x, np.zeros((6, 6)))
        expected = _whole_elimination(b, jt)
        assert np.array_equal(_bits(x), _bits(expected)), case
        if np.isfinite(b).all():
            lapack = np.linalg.solve(jt.T, b.T).T
            np.testing.assert_allclose(x, lapack, rtol=0, atol=SOLVE_RTOL)
    assert split == 100  # the plain cases: the split is taken there and only there


def test_the_split_needs_the_exact_structure() -> None:
    # a −0.0 or a tiny coupling off the blocks, or a diagonal not exactly 1: the whole elimination
    rng = np.random.default_rng(9)
    b = rng.normal(size=(8, 6))
    jt = _free_platform_jacobian(rng)
    assert _free_platform_solve(b, jt, 6, 8, np.zeros((8, 6)))
    for i, j, v in ((0, 4, -0.0), (4, 1, 1e-300), (1, 1, 1.0 + 2e-16), (2, 0, -0.0)):
        bent = jt.copy()
        bent[i, j] = v
        assert not _free_platform_solve(b, bent, 6, 8, np.zeros((8, 6))), (i, j, v)
        x = np.zeros((8, 6))
        _solve_right(b, bent, 6, 8, x, np.zeros((6, 6)))
        assert np.array_equal(_bits(x), _bits(_whole_elimination(b, bent))), (i, j, v)
