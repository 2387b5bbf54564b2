"""The figure-eight: rates against finite differences, C² continuity where the phase law changes
(start, end of the ramps, stop), its shape and peak speed, the scenario schema, and the shipped
cddr_scara scenario tracked fast within 1 mm and 20 N·m."""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from cablesim.recording import read_mcap
from cablesim.runner import prepare_run, run_scenario
from cablesim.scenario import ScenarioError, load_scenario
from cablesim.trajectories import FigureEight, trajectory_from_dict

# Central differences (f(t+h) − f(t−h))/2h of a function with |f'''| ≤ M are off by at most
# h²/6·M (truncation) plus ~2ε·|f|/(2h) (round-off, ε = 2.2e-16 relative per evaluation).
FD_STEP = 1e-5  # [s]
# The third derivative of the differenced quantities: of the position (jerk) ≲ A·Ω³ and of the
# velocity (snap) ≲ A·(2Ω)⁴ with A = the largest of w/2, 2h of the cases (0.6 m) and
# Ω ≤ 2π/0.7 s: 0.6·18⁴ ≈ 6e4 (test_third_derivative_bound checks it).
THIRD_DERIVATIVE_BOUND = 2e5
VALUE_BOUND = 100.0  # |position|, |velocity|, |acceleration| of the cases [SI]
FD_TOL = THIRD_DERIVATIVE_BOUND * FD_STEP**2 / 6 + 2.2e-16 * VALUE_BOUND / FD_STEP
# Across a change of the phase law the quantities agree to round-off of sums of order 10.
KNOT_TOL = 1e-12
# Margin around the law changes where the differences straddle a jump of the jerk (the phase's
# fourth derivative, the snap's phase part, jumps there): beyond the stencil's reach.
KINK_MARGIN = 3 * FD_STEP
# sampled peak speed: 20001 samples a lap put one within Δθ = 3e-4 rad of the centre crossing,
# where the speed falls short by ≲ 2Δθ² ≈ 2e-7 relative
PEAK_SAMPLE_RTOL = 1e-6

# The shipped scenario's bounds (its task): peak speed above this, tracking error and motor
# torques within these.
SCENARIO = Path(__file__).resolve().parents[1] / "scenarios" / "cddr_scara_figure_eight.toml"
MIN_PEAK_SPEED = 1.5  # [m/s]
MAX_TRACKING_ERROR = 1e-3  # [m]
MAX_TORQUE = 20.0  # [N·m], paper 001's actuator limit

CASES: dict[str, Callable[[], FigureEight]] = {
    "2d_default_ramp": lambda: FigureEight([-0.2, 0.1], 0.36, 0.2, 1.0, laps=2.0),
    "2d_short_ramp_yaw": lambda: FigureEight(
        [0.1, 0.0], 0.5, 0.3, 0.7, laps=1.5, ramp_time=0.3, t0=-0.4, orientation=0.4
    ),
    "3d_tilted_basis": lambda: FigureEight(
        [0.0, 0.1, 0.2],
        0.4,
        0.3,
        2.0,
        laps=1.0,
        ramp_time=2.0,
        orientation=[0.9, 0.1, 0.0, 0.2],
        basis=([1.0, 0.0, 0.0], [0.0, math.sqrt(0.5), math.sqrt(0.5)]),
    ),
}


def law_changes(f: FigureEight) -> list[float]:
    return [f.t0, f.t0 + f.ramp_time, f.t_end - f.ramp_time, f.t_end]


def smooth_times(f: FigureEight, n: int = 600) -> np.ndarray:
    t = np.linspace(f.t0 - 0.2, f.t_end + 0.2, n)
    k = np.array(law_changes(f))
    return t[np.min(np.abs(t[:, None] - k[None, :]), axis=1) > KINK_MARGIN]


def central(g: Callable[[float], np.ndarray], t: float, h: float = FD_STEP) -> np.ndarray:
    return (np.asarray(g(t + h)) - np.asarray(g(t - h))) / (2 * h)


@pytest.mark.parametrize("name", list(CASES))
def test_rates_match_finite_differences(name: str) -> None:
    f = CASES[name]()
    for t in smooth_times(f):
        p = f.evaluate(t)
        fd_v = central(lambda x: f.evaluate(x).position, t)
        fd_a = central(lambda x: f.evaluate(x).velocity, t)
        np.testing.assert_allclose(p.velocity, fd_v, rtol=0, atol=FD_TOL)
        np.testing.assert_allclose(p.acceleration, fd_a, rtol=0, atol=FD_TOL)
        _, thd, thdd = f.phase(t)
        assert abs(thd - central(lambda x: np.array(f.phase(x)[0]), t)) <= FD_TOL
        assert abs(thdd - central(lambda x: np.array(f.phase(x)[1]), t)) <= FD_TOL


@pytest.mark.parametrize("name", list(CASES))
def test_third_derivative_bound(name: str) -> None:
    """The bound FD_TOL rests on, from second differences of the analytic rates."""
    f = CASES[name]()
    h = 1e-4
    for t in smooth_times(f, 300):
        m, c, p = (f.evaluate(t + k * h) for k in (-1, 0, 1))
        for field in ("velocity", "acceleration"):
            third = (getattr(p, field) - 2 * getattr(c, field) + getattr(m, field)) / h**2
            assert np.max(np.abs(third)) <= THIRD_DERIVATIVE_BOUND / 2, (field, t)
            assert np.max(np.abs(getattr(c, field))) <= VALUE_BOUND


@pytest.mark.parametrize("name", list(CASES))
def test_c2_where_the_phase_law_changes(name: str) -> None:
    """Position, velocity and acceleration have no jump at the start, at both ends of the ramps
    and at the stop (the last float before each against the instant itself), and the platform
    is at rest at the start and the stop."""
    f = CASES[name]()
    for knot in law_changes(f):
        before = f.evaluate(float(np.nextafter(knot, -np.inf)))
        at = f.evaluate(knot)
        after = f.evaluate(float(np.nextafter(knot, np.inf)))
        for field in ("position", "velocity", "acceleration"):
            for side in (before, after):
                diff = np.max(np.abs(getattr(side, field) - getattr(at, field)))
                assert diff <= KNOT_TOL, (field, knot, diff)
    for t in (f.t0, f.t_end):
        p = f.evaluate(t)
        assert np.max(np.abs(p.velocity)) <= KNOT_TOL
        assert np.max(np.abs(p.acceleration)) <= KNOT_TOL


def test_shape_start_end_and_extent() -> None:
    f = CASES["2d_default_ramp"]()
    assert f.duration == pytest.approx(2.0 * 1.0 + 1.0)
    np.testing.assert_allclose(f.evaluate(f.t0).position, [-0.2, 0.1], atol=KNOT_TOL)
    # whole laps: back at the centre
    np.testing.assert_allclose(f.evaluate(f.t_end).position, [-0.2, 0.1], atol=KNOT_TOL)
    pts = np.array([f.evaluate(t).position for t in np.linspace(f.t0, f.t_end, 20001)])
    np.testing.assert_allclose(pts.max(axis=0) - pts.min(axis=0), [0.36, 0.2], rtol=1e-6)
    # a lemniscate of Gerono: (x − cx)² scaled = … : y' = (h/2)·2·x'·√(1 − x'²) with x' = sin θ
    xs = (pts[:, 0] + 0.2) / 0.18
    ys = (pts[:, 1] - 0.1) / 0.1
    np.testing.assert_allclose(ys**2, 4 * xs**2 * (1 - xs**2), atol=1e-12)


@pytest.mark.parametrize("name", list(CASES))
def test_peak_speed(name: str) -> None:
    f = CASES[name]()
    speeds = [np.linalg.norm(f.evaluate(t).velocity) for t in np.linspace(f.t0, f.t_end, 40001)]
    assert max(speeds) <= f.peak_speed * (1 + 1e-12)
    assert max(speeds) >= f.peak_speed * (1 - PEAK_SAMPLE_RTOL)
    assert f.peak_speed == pytest.approx(2 * math.pi / f.period * math.hypot(f.width / 2, f.height))


def test_half_laps_end_on_the_far_side_at_rest() -> None:
    f = CASES["2d_short_ramp_yaw"]()
    end = f.evaluate(f.t_end + 1.0)
    # 1.5 laps: θ = 3π, sin θ = sin 2θ = 0: the centre again, at rest
    np.testing.assert_allclose(end.position, [0.1, 0.0], atol=KNOT_TOL)
    assert end.yaw == 0.4 and not np.any(end.velocity)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"width": 0.0}, "width"),
        ({"height": -1.0}, "height"),
        ({"period": 0.0}, "period"),
        ({"laps": 0.0}, "laps"),
        ({"ramp_time": 3.0}, "ramp_time must be at most"),
        ({"basis": ([1, 0], [1, 0])}, "orthonormal"),
        ({"center": [0, 0, 0, 0]}, "center"),
    ],
)
def test_bad_arguments_name_the_field(kwargs: dict, match: str) -> None:
    args = {"center": [0.0, 0.0], "width": 0.2, "height": 0.1, "period": 1.0} | kwargs
    with pytest.raises(ValueError, match=match):
        FigureEight(**args)


def test_factory_and_schema(tmp_path: Path) -> None:
    spec = {"type": "figure_eight", "center": [0, 0], "width": 0.2, "height": 0.1, "period": 1}
    assert isinstance(trajectory_from_dict(spec), FigureEight)
    text = SCENARIO.read_text(encoding="utf-8").replace("period = 1.0 ", "periods = 1.0 ", 1)
    bad = tmp_path / "bad.toml"
    bad.write_text(text, encoding="utf-8")
    with pytest.raises(ScenarioError) as info:
        load_scenario(bad)
    lines = text.splitlines()
    header = 1 + lines.index("[trajectory]")
    typo = 1 + next(k for k, x in enumerate(lines) if x.startswith("periods"))
    found = {(i.line, i.path, i.reason.split(";")[0]) for i in info.value.issues}
    assert found == {
        (header, "trajectory.period", "missing required field"),
        (typo, "trajectory.periods", "unknown field"),
    }


def test_shipped_scenario_within_the_workspace_and_fast() -> None:
    """The scenario's figure-eight is faster than MIN_PEAK_SPEED and lies inside the rectangle
    of anchors (the workspace `cablesim workspace cddr_scara` maps as wrench-feasible)."""
    robot, _, trajectory, _ = prepare_run(load_scenario(SCENARIO))
    assert isinstance(trajectory, FigureEight)
    assert trajectory.peak_speed > MIN_PEAK_SPEED
    from cablesim.bridges.cddr_scara import params_from_robot

    params = params_from_robot(robot)
    half = np.array([params.L_B, params.L_A]) / 2
    pts = np.array(
        [trajectory.evaluate(t).position for t in np.linspace(0.0, trajectory.t_end, 4001)]
    )
    assert np.all(np.abs(pts) < half)
    # and within the passive SCARA's reach from its base at the midpoint of side A1A2
    reach = np.linalg.norm(pts - np.array([0.0, -params.L_A / 2]), axis=1)
    assert reach.max() < params.z1 + params.z2


def test_shipped_scenario_tracks_within_1mm_and_20nm(tmp_path: Path) -> None:
    """Computed torque on cddr_scara follows the > 1.5 m/s figure-eight within 1 mm with every
    motor torque within 20 N·m, in the compiled loop."""
    result = run_scenario(SCENARIO, out_dir=tmp_path, quiet=True)
    assert result.status == "completed", result.message
    summary = result.summary
    assert summary["engine"] == "compiled"
    assert summary["max_position_error_m"] <= MAX_TRACKING_ERROR
    assert summary["max_motor_torque_nm"] <= MAX_TORQUE
    assert summary["infeasible_tension_steps"] == 0
    # the same from the log: the platform itself moved faster than MIN_PEAK_SPEED
    log = read_mcap(result.path)
    speed = np.linalg.norm(np.asarray(log["linear_velocity"]), axis=1)
    assert speed.max() > MIN_PEAK_SPEED
    error = np.linalg.norm(
        np.asarray(log["position"]) - np.asarray(log["reference_position"]), axis=1
    )
    assert error.max() <= MAX_TRACKING_ERROR
    assert np.abs(np.asarray(log["motor_torque"])).max() <= MAX_TORQUE


def test_error_found_by_the_construction_names_its_field(tmp_path: Path) -> None:
    """A value only the class rejects (a 2-entry orientation) is reported at its own line."""
    text = SCENARIO.read_text(encoding="utf-8").replace(
        "ramp_time = 1.0 ", "orientation = [1.0, 0.0]\nramp_time = 1.0 ", 1
    )
    bad = tmp_path / "bad.toml"
    bad.write_text(text, encoding="utf-8")
    with pytest.raises(ScenarioError) as info:
        load_scenario(bad)
    # (this robot cannot rotate, so the field is also refused as not applying: a second issue)
    (issue,) = [i for i in info.value.issues if "shape (4,)" in i.reason]
    assert issue.path == "trajectory.orientation"
    assert issue.line == 1 + text.splitlines().index("orientation = [1.0, 0.0]")
