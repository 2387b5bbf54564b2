"""The compiled analytic plants: the DOP853 tableau against the order conditions, each compiled
plant (KNTU, Khosravi 2011, Trevisani 2006, the generic Newton–Euler one) against its scipy plant
over the seed scenarios' inputs, the state kernels against the models' states, and the compiled
comparison beside the compiled loop against the Python loop's."""

from __future__ import annotations

import copy
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from conftest import assert_same_logs

from cablesim.analytic.generic import GenericPlatformModel
from cablesim.analytic.khosravi2011 import KhosraviModel
from cablesim.analytic.kntu import KntuModel
from cablesim.analytic.trevisani2006 import TrevisaniModel
from cablesim.compiled.buffers import KState, kernel_state
from cablesim.compiled.plant_dop853 import TABLEAU
from cablesim.compiled.plants import (
    CompiledPlant,
    compiled_plant,
    plant_kernels,
    plant_unsupported,
)
from cablesim.control.registry import build_controller
from cablesim.exceptions import SimulationDiverged
from cablesim.plants import analytic_plant
from cablesim.recording.reader import read_mcap
from cablesim.recording.recorder import ANALYTIC_TOPIC
from cablesim.runner import prepare_run, run_scenario
from cablesim.runner.setup import _make_controller
from cablesim.scenario import load_scenario

REPO = Path(__file__).resolve().parents[1]
SCENARIOS = REPO / "scenarios"
KNTU_SEEDS = sorted(p.stem for p in SCENARIOS.glob("kntu_*.toml"))
#: the seed scenarios of the planar papers: elastic winches (Khosravi & Taghirad 2011) and the
#: pulley-driven point on a passive SCARA (Trevisani et al. 2006; the slack variant's analytic
#: plant is the rigid model too)
PAPER_SEEDS = sorted(
    p.stem for glob in ("khosravi2011_*.toml", "trevisani2006_*.toml") for p in SCENARIOS.glob(glob)
)
#: the seed scenarios the generic Newton–Euler plant compares with: imported robots on
#: force-controlled cables (straight, and over swivel pulleys) and a camera on rigid pulleys
GENERIC_SEEDS = [
    "cogiro_suspended_move",
    "ipanema1_pick_and_place",
    "caroca_pulleys_pick_and_place",
    "skycam4_circle",
]
ASSETS = Path(__file__).resolve().parent / "assets"
#: tendon damping of the damped copy of paper 000's robot below [N·s/m]: its damper is then a
#: tenth of the springs' ~400 N at 0.2 m/s of cable rate
CABLE_DAMPING = 200.0
#: horizon of the generic plant on the other drives [s]: the scipy plant costs ~1.3 ms per period
GENERIC_HORIZON = 0.5
#: state entries that are the pose's position [m], per plant
POSE_SIZE = {KntuModel: 3, KhosraviModel: 2, TrevisaniModel: 2, GenericPlatformModel: 3}

#: the brief's bound on compiled vs scipy plant positions [m]. Both take the same steps (same
#: step-size control, same tableau); they differ by the order of floating-point sums (the
#: linear solve, the matrix products), ~1e-15 relative per evaluation, far below the
#: integrators' own tolerance (rtol 1e-11)
PLANT_POSITION_TOL = 1e-10
#: the rest of the state (unit quaternion, m/s, rad/s, the Khosravi winch angles [rad] and
#: rates): the same argument, scaled by the state's magnitudes (velocities up to ~1 m/s, winch
#: angles up to 40 rad over the whole set-point move, where rtol 1e-11 is 4e-10 rad)
PLANT_STATE_TOL = 1e-9
#: the kernel state against the model's state() of the same y: the same formulas in another
#: order of floating-point operations (a 2×2 solve by Cramer's rule against LAPACK's); the
#: largest entries are tensions of ~1e3 N and a SCARA Jacobian inverse near 1e2 rad/m, 1e-12
#: relative leaves three orders of magnitude above the round-off
STATE_KERNEL_RTOL = 1e-12
STATE_KERNEL_ATOL = 1e-12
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


def _inputs_and_states(
    name: str | Path, plant_of: Any = analytic_plant, horizon: float = HORIZON
) -> tuple[list[np.ndarray], list[np.ndarray], Any, float]:
    """The scenario's controller closed around the scipy plant (``plant_of(robot)``, default
    the robot's own analytic plant): its inputs, its states after each period and a copy of the
    plant at the start. ``name``: a seed scenario's name or a scenario file."""
    path = name if isinstance(name, Path) else SCENARIOS / f"{name}.toml"
    scenario = load_scenario(path)
    robot, _, trajectory, _ = prepare_run(scenario)
    plant = plant_of(robot)
    start = copy.deepcopy(plant)
    controller = _make_controller(build_controller, scenario, robot)
    controller.reset(plant.state())
    inputs, states = [], []
    for k in range(round(min(horizon, scenario.duration) / scenario.period)):
        t = k * scenario.period
        out = controller.compute(t, plant.state(), trajectory.evaluate(t))
        u = np.asarray(out.command, dtype=float)
        plant.advance(u, scenario.period)
        inputs.append(u)
        states.append(plant.y.copy())
    return inputs, states, start, scenario.period


def _damped_paper_000(folder: Path) -> Path:
    """A scenario on a copy of paper 000's robot with tendon damping on its cables (which paper
    000's model does not have: only the generic plant describes it)."""
    folder.mkdir(parents=True, exist_ok=True)
    source = REPO / "assets" / "planar_elastic"
    text = (source / "planar_elastic.xml").read_text(encoding="utf-8")
    undamped = '<tendon stiffness="100" damping="0"'
    assert undamped in text
    text = text.replace(undamped, f'<tendon stiffness="100" damping="{CABLE_DAMPING}"')
    (folder / "planar_elastic.xml").write_text(text, encoding="utf-8")
    (folder / "scene.xml").write_text(
        (source / "scene.xml").read_text(encoding="utf-8"), encoding="utf-8"
    )
    path = folder / "damped.toml"
    path.write_text(DAMPED_SCENARIO, encoding="utf-8")
    return path


#: paper 000's robot with damped cables released from its home pose under unbalanced winch
#: torques [N·m] (its paper's controller takes undamped cables only): the platform swings, the
#: cables' rates load their dampers
DAMPED_SCENARIO = (
    "duration = 0.5\n"
    'robot = { name = "scene.xml" }\n'
    'physics = { timestep = 0.001, integrator = "RK4" }\n'
    "control = { period = 0.001 }\n"
    'initial = { keyframe = "home" }\n'
    'controller = { type = "open_loop", command = [20.0, -20.0, 10.0, 0.0] }\n'
)


def _follows(name: str | Path, plant_of: Any = analytic_plant, horizon: float = HORIZON) -> None:
    """The compiled twin of the scipy plant under the inputs the scipy plant got, within the
    bounds above."""
    inputs, states, start, period = _inputs_and_states(name, plant_of, horizon)
    twin = compiled_plant(start)
    assert isinstance(twin, CompiledPlant) and isinstance(twin, type(start))
    n_pose = POSE_SIZE[type(start)]
    worst_position, worst_state = 0.0, 0.0
    for u, y in zip(inputs, states, strict=True):
        twin.advance(u, period)
        worst_position = max(worst_position, float(np.abs(twin.y[:n_pose] - y[:n_pose]).max()))
        worst_state = max(worst_state, float(np.abs(twin.y - y).max()))
    assert worst_position <= PLANT_POSITION_TOL, worst_position
    assert worst_state <= PLANT_STATE_TOL, worst_state
    assert math.isclose(twin.t, start.t + len(inputs) * period, rel_tol=1e-12)
    # the rest of the model is the Python one's, on the compiled state
    state = twin.state()
    assert np.allclose(state.position[:2], states[-1][:2], rtol=0, atol=PLANT_POSITION_TOL)


@pytest.mark.parametrize("name", KNTU_SEEDS + PAPER_SEEDS + GENERIC_SEEDS)
def test_the_compiled_plant_follows_the_scipy_one(name: str) -> None:
    _follows(name)


@pytest.mark.parametrize(
    "name",
    ["tri_point", "quad_planar", "paper_000", "paper_000_damped"],
)
def test_the_compiled_generic_plant_follows_the_scipy_one_on_every_drive(
    name: str, tmp_path: Path
) -> None:
    """The generic plant on pulleys (a point, a turning platform) and elastic winches (paper
    000's robot as it is, and with damped cables): compiled against scipy."""
    from cablesim.analytic.generic import analytic_plant as generic_plant

    path = {
        "tri_point": ASSETS / "tri_point" / "line.toml",
        "quad_planar": ASSETS / "quad_planar" / "circle.toml",
        "paper_000": SCENARIOS / "khosravi2011_setpoint.toml",
    }.get(name) or _damped_paper_000(tmp_path / "robot")
    _follows(path, generic_plant, GENERIC_HORIZON)


@pytest.mark.parametrize(
    "name",
    [
        "kntu_lspb_qp",
        "khosravi2011_setpoint",
        "trevisani2006_circle",
        "cogiro_suspended_move",
        "caroca_pulleys_pick_and_place",
        "skycam4_circle",
    ],
)
def test_the_state_kernel_gives_the_models_state(name: str) -> None:
    # after a few periods under the scenario's inputs, the kernel state of the compiled plant
    # against the Python model's state() of the same y and input
    inputs, _, start, period = _inputs_and_states(name)
    twin = compiled_plant(start)
    for u in inputs[:50]:
        twin.advance(u, period)
    kernels = plant_kernels(start)
    assert kernels is not None
    expected = twin.state()
    st = kernel_state(expected)
    for array in st:
        array[...] = np.nan
    held = np.array(kernels.held_input(twin), dtype=float)
    kernels.state(kernels.params(twin), np.array(twin.y), held, twin.t, st)
    for field in KState._fields:
        want = np.asarray(getattr(expected, field), dtype=float).reshape(getattr(st, field).shape)
        np.testing.assert_allclose(
            getattr(st, field), want, rtol=STATE_KERNEL_RTOL, atol=STATE_KERNEL_ATOL, err_msg=field
        )


#: seed scenarios whose analytic plants take one step per period, for the carried-step check:
#: the KNTU plant (a quaternion), the pulley SCARA (clipped torques) and the elastic winches
#: (whose first period takes several steps from Hairer's rule)
CARRY_SEEDS = ["kntu_lspb_pinv", "trevisani2006_circle", "khosravi2011_setpoint"]
#: periods of the carried-step check [s]
CARRY_HORIZON = 0.3


@pytest.mark.parametrize("name", CARRY_SEEDS)
def test_the_carried_step_is_the_step_of_the_initial_step_rule(name: str) -> None:
    """A period started from the step the period before proposed (the integrator's work arrays
    keep it) against one started from Hairer's rule, as scipy starts every period (a twin given
    fresh work arrays before each period): the same states, bit for bit, wherever the rule's
    step covers the period (every period here)."""
    inputs, _, start, period = _inputs_and_states(name, horizon=CARRY_HORIZON)
    carried, fresh = compiled_plant(start), compiled_plant(copy.deepcopy(start))
    for k, u in enumerate(inputs):
        carried.advance(u, period)
        fresh.__dict__.pop("_kernel_work", None)  # no step carried into this period
        fresh.advance(u, period)
        assert np.array_equal(carried.y, fresh.y), k
    # the carried step covered the periods (the check above compared the two ways of starting)
    assert carried._kernel_work[-1][0] >= period


def test_a_non_finite_input_stops_the_compiled_plant_after_a_carried_step() -> None:
    scenario = load_scenario(SCENARIOS / "kntu_freefall.toml")
    robot, *_ = prepare_run(scenario)
    twin = compiled_plant(analytic_plant(robot))
    twin.advance(np.zeros(8), 1e-3)  # a period that proposes a step covering the next
    with pytest.raises(SimulationDiverged, match="integration failed"):
        twin.advance(np.full(8, np.nan), 1e-3)


def test_a_non_finite_input_stops_the_compiled_plant() -> None:
    scenario = load_scenario(SCENARIOS / "kntu_freefall.toml")
    robot, *_ = prepare_run(scenario)
    twin = compiled_plant(analytic_plant(robot))
    with pytest.raises(SimulationDiverged, match="integration failed"):
        twin.advance(np.full(8, np.nan), 1e-3)


def test_a_plant_without_kernels_has_no_twin() -> None:
    assert compiled_plant(object()) is None
    assert "no compiled kernel" in plant_unsupported(object())
    # the generic plant has kernels for every drive it describes (elastic winches here)
    from cablesim.analytic.generic import params_from_robot

    robot, *_ = prepare_run(load_scenario(SCENARIOS / "khosravi2011_setpoint.toml"))
    elastic = GenericPlatformModel(params_from_robot(robot))
    assert isinstance(compiled_plant(elastic), GenericPlatformModel)
    assert plant_unsupported(elastic) == ""


@pytest.mark.parametrize(
    ("name", "duration"),
    [
        ("kntu_lspb_qp", 0.6),
        ("kntu_static100", 0.3),
        ("khosravi2011_setpoint", 0.3),
        ("trevisani2006_circle", 0.3),
        ("trevisani2006_circle_slack", 0.3),
        ("cogiro_suspended_move", 0.2),
        ("skycam4_circle", 0.2),
    ],
)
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
        assert len(a) > 0
        tensions = {field: FORCE_TOL for field in a.fields if "tension" in field}
        assert_same_logs(a, b, tensions, KINEMATIC_TOL)


#: MuJoCo (RK4, 1 ms) against the generic plant on damped elastic cables: the foundation bound
#: on positions (tests/test_compare_scenarios.py); on tensions K·1e-6 m + c·1e-6 m/s = 2e-4 N
#: (K = 100 N/m, c = 200 N·s/m), kept at the 5e-4 N the pulley robots' comparisons take
DAMPED_POSITION_TOL = 1e-6  # [m]
DAMPED_TENSION_TOL = 5e-4  # [N]


def test_the_compiled_comparison_agrees_with_mujoco_on_damped_elastic_cables(
    tmp_path: Path,
) -> None:
    """``--compare`` in compiled code on damped elastic cables: MuJoCo's cable tension (spring
    and damper combined) and the generic plant's agree, and the damper is felt (the tensions
    are not the springs')."""
    path = _damped_paper_000(tmp_path / "robot")
    result = run_scenario(path, tmp_path / "out", quiet=True, compare=True, engine="compiled")
    assert result.status == "completed", result.message
    assert result.summary["engine"] == "compiled"
    dev = result.comparison
    assert dev is not None, result.summary.get("comparison")
    assert 0.0 < dev["position"] <= DAMPED_POSITION_TOL, dev
    assert dev["tension"] <= DAMPED_TENSION_TOL, dev
    log = read_mcap(result.path)
    spring = 100.0 * np.maximum(
        np.asarray(log["cable_length"]) - np.asarray(log["cable_rest_length"]), 0.0
    )
    assert float(np.max(np.abs(np.asarray(log["tension"]) - spring))) > 1.0  # [N]


@pytest.mark.parametrize("name", ["khosravi2011_setpoint", "trevisani2006_step"])
def test_warmup_with_compare_compiles_the_plant_kernels(name: str) -> None:
    # `cablesim warmup FILE --compare`: afterwards the loop and the comparison beside it load
    # from the kernel cache alone (cached_only raises KernelsNotCached for anything missing)
    from cablesim.runner import compile_loop
    from cablesim.runner.compare import _make_plant
    from cablesim.warmup import warmup_scenario

    path = SCENARIOS / f"{name}.toml"
    result = warmup_scenario(path, compare=True)
    assert result.status in ("compiled", "cached"), result
    scenario = load_scenario(path)
    robot, state, trajectory, controller = prepare_run(scenario)
    plant, plant_controller, note = _make_plant(build_controller, scenario, robot)
    assert plant is not None, note
    program, comparison, why = compile_loop(
        scenario, robot, state, trajectory, controller, plant, plant_controller, cached_only=True
    )
    assert program is not None and comparison is not None, why
    assert type(plant) in (KhosraviModel, TrevisaniModel)
