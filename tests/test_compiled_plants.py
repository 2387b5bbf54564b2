"""The compiled analytic plants: the DOP853 tableau against the order conditions, the compiled KNTU
plant against the scipy one over the seed scenarios' inputs, and the compiled comparison beside
the compiled loop against the Python loop's."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from cablesim.analytic.kntu import KntuModel
from cablesim.compiled.plant_dop853 import TABLEAU
from cablesim.compiled.plants import CompiledKntuModel, compiled_plant
from cablesim.control.registry import build_controller
from cablesim.exceptions import SimulationDiverged
from cablesim.plants import analytic_plant
from cablesim.recording.reader import read_mcap
from cablesim.recording.recorder import ANALYTIC_TOPIC
from cablesim.runner import prepare_run, run_scenario
from cablesim.runner.setup import _make_controller
from cablesim.scenario import load_scenario

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"
KNTU_SEEDS = sorted(p.stem for p in SCENARIOS.glob("kntu_*.toml"))

#: the brief's bound on compiled vs scipy plant positions [m]. Both take the same steps (same
#: step-size control, same tableau); they differ by the order of floating-point sums (the
#: linear solve, the matrix products), ~1e-15 relative per evaluation, far below the
#: integrators' own tolerance (rtol 1e-11)
PLANT_POSITION_TOL = 1e-10
#: the rest of the state (unit quaternion, m/s, rad/s): the same argument, scaled by the state's
#: magnitudes (velocities up to ~1 m/s)
PLANT_STATE_TOL = 1e-9
#: horizon per seed scenario [s]: the scipy plant costs ~1.3 ms per period; 1.5 s covers the
#: LSPB moves' acceleration and cruise phases and several oscillation periods' worth of inputs
HORIZON = 1.5
#: compiled comparison vs the Python loop's: the MuJoCo side differs by the DAQP tolerance
#: (tests/test_compiled_runner.py: ≤ 1e-8 m kinematic, ≤ 1e-4 N forces), the plant side by the
#: round-off above; deviations are differences of those
KINEMATIC_TOL = 1e-8
FORCE_TOL = 1e-4


def test_the_dop853_tableau_meets_the_order_conditions() -> None:
    A, B, C, E3, E5 = TABLEAU
    assert A.shape == (12, 12) and B.shape == C.shape == (12,) and E3.shape == E5.shape == (13,)
    assert np.allclose(A.sum(axis=1), C, rtol=0, atol=1e-14)  # row sums are the nodes
    assert np.allclose(np.triu(A), 0.0)  # explicit
    # the quadrature conditions of order 8: Σ b_i c_i^q = 1 / (q + 1), q = 0 … 7
    for q in range(8):
        assert math.isclose(float(B @ C**q), 1.0 / (q + 1), rel_tol=0, abs_tol=1e-13), q
    # a condition with the coupling matrix: Σ b_i a_ij c_j = 1/6
    assert math.isclose(float(B @ A @ C), 1.0 / 6.0, abs_tol=1e-13)
    # the error estimators are differences of two consistent methods: weights summing to 0
    assert abs(E3.sum()) < 1e-13 and abs(E5.sum()) < 1e-13


def _inputs_and_states(name: str) -> tuple[list[np.ndarray], list[np.ndarray], KntuModel, float]:
    """The scenario's controller closed around the scipy plant: its inputs and states."""
    scenario = load_scenario(SCENARIOS / f"{name}.toml")
    robot, _, trajectory, _ = prepare_run(scenario)
    plant = analytic_plant(robot)
    start = KntuModel(plant.params, plant.cable_inertia, plant.cable_weight)
    start.t, start.y, start.u = plant.t, plant.y.copy(), plant.u.copy()
    controller = _make_controller(build_controller, scenario, robot)
    controller.reset(plant.state())
    inputs, states = [], []
    for k in range(round(min(HORIZON, scenario.duration) / scenario.period)):
        t = k * scenario.period
        out = controller.compute(t, plant.state(), trajectory.evaluate(t))
        u = np.asarray(out.command, dtype=float)
        plant.advance(u, scenario.period)
        inputs.append(u)
        states.append(plant.y.copy())
    return inputs, states, start, scenario.period


@pytest.mark.parametrize("name", KNTU_SEEDS)
def test_the_compiled_kntu_plant_follows_the_scipy_one(name: str) -> None:
    inputs, states, start, period = _inputs_and_states(name)
    twin = compiled_plant(start)
    assert isinstance(twin, CompiledKntuModel)
    worst_position, worst_state = 0.0, 0.0
    for u, y in zip(inputs, states, strict=True):
        twin.advance(u, period)
        worst_position = max(worst_position, float(np.abs(twin.y[:3] - y[:3]).max()))
        worst_state = max(worst_state, float(np.abs(twin.y - y).max()))
    assert worst_position <= PLANT_POSITION_TOL, worst_position
    assert worst_state <= PLANT_STATE_TOL, worst_state
    assert math.isclose(twin.t, len(inputs) * period, rel_tol=1e-12)
    # the rest of the model is the Python one's
    state = twin.state()
    assert np.allclose(state.position, states[-1][:3], atol=PLANT_POSITION_TOL)


def test_a_non_finite_input_stops_the_compiled_plant() -> None:
    scenario = load_scenario(SCENARIOS / "kntu_freefall.toml")
    robot, *_ = prepare_run(scenario)
    twin = compiled_plant(analytic_plant(robot))
    with pytest.raises(SimulationDiverged, match="integration failed"):
        twin.advance(np.full(8, np.nan), 1e-3)


def test_a_plant_without_kernels_has_no_twin() -> None:
    assert compiled_plant(object()) is None


@pytest.mark.parametrize(("name", "duration"), [("kntu_lspb_qp", 0.6), ("kntu_static100", 0.3)])
def test_the_compiled_comparison_gives_the_python_loops(
    name: str, duration: float, tmp_path: Path
) -> None:
    scenario = load_scenario(SCENARIOS / f"{name}.toml").with_duration(duration)
    fast = run_scenario(scenario, tmp_path / "c", quiet=True, compare=True, engine="compiled")
    slow = run_scenario(scenario, tmp_path / "p", quiet=True, compare=True, engine="python")
    assert fast.summary["engine"] == "compiled"
    assert fast.status == slow.status == "completed"
    assert fast.comparison is not None and slow.comparison is not None
    assert sorted(fast.comparison) == sorted(slow.comparison)
    for key, value in slow.comparison.items():
        if math.isnan(value):  # a field neither side has (no motors on the KNTU robot)
            assert math.isnan(fast.comparison[key]), key
            continue
        tol = FORCE_TOL if key == "tension" else KINEMATIC_TOL
        assert math.isclose(fast.comparison[key], value, abs_tol=tol), key
    assert fast.summary["records"] == slow.summary["records"]
    topics = [None, ANALYTIC_TOPIC] if scenario.file.recording.analytic else [None]
    for topic in topics:
        a = read_mcap(fast.path) if topic is None else read_mcap(fast.path, topic)
        b = read_mcap(slow.path) if topic is None else read_mcap(slow.path, topic)
        assert len(a) == len(b) > 0
        np.testing.assert_array_equal(a.t, b.t)
        assert sorted(a.fields) == sorted(b.fields)
        for field in sorted(a.fields):
            x, y = np.asarray(a[field]), np.asarray(b[field])
            if x.dtype.kind not in "fi":
                assert (x == y).all(), field
                continue
            tol = FORCE_TOL if "tension" in field else KINEMATIC_TOL
            np.testing.assert_allclose(x, y, rtol=0, atol=tol, equal_nan=True, err_msg=field)
