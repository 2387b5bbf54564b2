"""The minimum-jerk spline through waypoints: rates against finite differences, continuity of
position to snap at the knots, waypoints and end conditions, the speed limit, orientation in log
space, and the scenario schema."""

from __future__ import annotations

import math
import textwrap
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from cablesim.runner import prepare_run, run_scenario
from cablesim.scenario import ScenarioError, load_scenario
from cablesim.trajectories import QuinticLine, Spline, trajectory_from_dict
from cablesim.trajectories.spline import SERIES_BELOW, exp_map_coefficients

# Central differences (f(t+h) − f(t−h))/2h of a function with |f'''| ≤ M are off by at most
# h²/6·M (truncation) plus ~2ε·|f|/(2h) (round-off, ε = 2.2e-16 relative per evaluation).
FD_STEP = 1e-5  # [s]
# Largest third derivative of any differenced quantity (position → jerk, velocity → snap, the
# same for angles) over the cases below; test_third_derivative_bound checks it.
THIRD_DERIVATIVE_BOUND = 2e4  # [m/s⁴ or rad/s⁴ at most]
# Largest |f| differenced (positions, rates, accelerations of the cases; checked there too).
VALUE_BOUND = 50.0
FD_TOL = THIRD_DERIVATIVE_BOUND * FD_STEP**2 / 6 + 2.2e-16 * VALUE_BOUND / FD_STEP
# Waypoints, knot values and boundary values come out of a 2(k−2) linear solve and a Horner sum
# of coefficients of order 10: some 1e-14 of round-off; 1e-10 leaves ample margin.
KNOT_TOL = 1e-10
# Jerk and snap across a knot from one-sided differences of the acceleration with step H: off by
# H·(snap or crackle bound)/2 on each side. H = 1e-4 s and |crackle| ≲ 1e6 for these cases.
ONE_SIDED_STEP = 1e-4  # [s]
JERK_JUMP_TOL = 1e-1  # [m/s³]: 2·H/2·|snap| ≤ 1e-4·2e4 = 2, far below the jerk of ~1e2
# sampled peak speed: 4000 samples a piece put one within Δτ = 1.25e-4 of the maximum, where
# the speed falls short by ½|d²v/dτ²|Δτ² ≲ 1e-7 relative
PEAK_SAMPLE_RTOL = 1e-6


def unit(q: list[float]) -> list[float]:
    n = math.sqrt(sum(x * x for x in q))
    return [x / n for x in q]


def hamilton(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    w = p[0] * q[0] - p[1:] @ q[1:]
    v = p[0] * q[1:] + q[0] * p[1:] + np.cross(p[1:], q[1:])
    return np.concatenate(([w], v))


def conj(q: np.ndarray) -> np.ndarray:
    return q * np.array([1.0, -1.0, -1.0, -1.0])


Q = [
    [1.0, 0.0, 0.0, 0.0],
    unit([0.9, 0.1, -0.3, 0.2]),
    unit([0.95, 0.2, 0.1, -0.1]),
    unit([0.2, 0.1, 0.9, 0.0]),  # about 150° from the first
    unit([1.0, 0.0, 0.1, 0.0]),
]
WP3 = [[0.0, 0.0, 0.0], [0.2, 0.1, 0.0], [0.3, -0.1, 0.2], [0.1, 0.0, 0.3], [0.0, 0.0, 0.1]]

CASES: dict[str, Callable[[], Spline]] = {
    "3d_quaternions": lambda: Spline(WP3, times=[0.0, 0.7, 1.5, 2.2, 3.0], orientations=Q),
    "3d_end_rates": lambda: Spline(
        WP3,
        times=[-0.5, 0.1, 0.4, 1.4, 1.9],
        start_velocity=[0.2, 0.0, -0.1],
        end_velocity=[0.0, 0.3, 0.0],
        start_acceleration=[1.0, 0.5, 0.0],
        end_acceleration=[-0.5, 0.0, 2.0],
    ),
    "2d_yaw": lambda: Spline(
        [[0.0, 0.0], [0.1, 0.2], [0.3, 0.0], [0.0, -0.2]],
        times=[0.0, 0.5, 1.0, 2.0],
        orientations=[0.0, 1.0, 4.0, -0.5],
    ),
    "2d_max_speed": lambda: Spline(
        [[0.0, 0.0], [0.3, 0.1], [0.5, 0.4], [0.2, 0.5]], max_speed=1.5, t0=0.25
    ),
    "3d_two_points": lambda: Spline([[0.0, 0.0, 0.0], [0.1, 0.2, 0.3]], times=[0.0, 1.0]),
}


def inner_times(s: Spline, n: int = 400) -> np.ndarray:
    """Times inside the motion, away from the ends (the rates jump to zero there when the end
    values are nonzero) by more than the stencil."""
    margin = 2 * ONE_SIDED_STEP
    return np.linspace(s.t0 + margin, s.t_end - margin, n)


def angular_velocity_from_quaternion(s: Spline, t: float) -> np.ndarray:
    """ω = 2·q̇ ⊗ q̄ (world frame), q̇ by central differences."""
    dq = (s.evaluate(t + FD_STEP).orientation - s.evaluate(t - FD_STEP).orientation) / (2 * FD_STEP)
    return 2.0 * hamilton(dq, conj(s.evaluate(t).orientation))[1:]


def central(f: Callable[[float], np.ndarray], t: float, h: float = FD_STEP) -> np.ndarray:
    return (np.asarray(f(t + h)) - np.asarray(f(t - h))) / (2 * h)


@pytest.mark.parametrize("name", list(CASES))
def test_rates_match_finite_differences(name: str) -> None:
    s = CASES[name]()
    for t in inner_times(s):
        p = s.evaluate(t)
        fd_v = central(lambda x: s.evaluate(x).position, t)
        fd_a = central(lambda x: s.evaluate(x).velocity, t)
        fd_al = central(lambda x: s.evaluate(x).angular_velocity, t)
        np.testing.assert_allclose(p.velocity, fd_v, rtol=0, atol=FD_TOL)
        np.testing.assert_allclose(p.acceleration, fd_a, rtol=0, atol=FD_TOL)
        np.testing.assert_allclose(p.angular_acceleration, fd_al, rtol=0, atol=FD_TOL)
        # the quaternion's own rate: its truncation error carries |q⃛| ≤ |ω|³ + … , same budget
        np.testing.assert_allclose(
            p.angular_velocity, angular_velocity_from_quaternion(s, t), rtol=0, atol=FD_TOL
        )
        if not math.isnan(p.yaw):
            fd_yaw = central(lambda x: np.array([s.evaluate(x).yaw]), t)
            assert abs(p.yaw_rate - fd_yaw[0]) <= FD_TOL


@pytest.mark.parametrize("name", list(CASES))
def test_third_derivative_bound(name: str) -> None:
    """The bounds FD_TOL rests on: |f'''| of the differenced quantities, from second
    differences of the analytic rates, and |f| itself."""
    s = CASES[name]()
    h = ONE_SIDED_STEP
    for t in inner_times(s, 200):
        m, c, p = (s.evaluate(t + k * h) for k in (-1, 0, 1))
        for field in ("velocity", "acceleration", "angular_velocity", "angular_acceleration"):
            third = (getattr(p, field) - 2 * getattr(c, field) + getattr(m, field)) / h**2
            assert np.max(np.abs(third)) <= THIRD_DERIVATIVE_BOUND / 2, (field, t)
            assert np.max(np.abs(getattr(c, field))) <= VALUE_BOUND


@pytest.mark.parametrize("name", list(CASES))
def test_c2_at_the_knots_and_jerk_continuous(name: str) -> None:
    """Position, velocity and acceleration agree on both sides of every interior knot (the last
    float before it and the knot itself); the jerk from one-sided differences too (C⁴ spline)."""
    s = CASES[name]()
    h = ONE_SIDED_STEP
    for knot in s.times[1:-1]:
        before = s.evaluate(float(np.nextafter(knot, -np.inf)))
        at = s.evaluate(float(knot))
        for field in ("position", "velocity", "acceleration", "orientation", "angular_velocity"):
            scale = max(1.0, float(np.max(np.abs(getattr(at, field)))))
            diff = np.max(np.abs(getattr(before, field) - getattr(at, field)))
            assert diff <= KNOT_TOL * scale, (field, knot, diff)
        scale = max(1.0, float(np.max(np.abs(at.angular_acceleration))))
        assert np.max(np.abs(before.angular_acceleration - at.angular_acceleration)) <= (
            KNOT_TOL * scale
        )
        jerk_left = (at.acceleration - s.evaluate(knot - h).acceleration) / h
        jerk_right = (s.evaluate(knot + h).acceleration - at.acceleration) / h
        assert np.max(np.abs(jerk_left - jerk_right)) <= JERK_JUMP_TOL, knot


@pytest.mark.parametrize("name", list(CASES))
def test_waypoints_and_end_conditions(name: str) -> None:
    s = CASES[name]()
    for t, w in zip(s.times, s.waypoints, strict=True):
        np.testing.assert_allclose(s.evaluate(float(t)).position, w, rtol=0, atol=KNOT_TOL)
    inside0 = s.evaluate(float(np.nextafter(s.t0, np.inf)))
    inside1 = s.evaluate(float(np.nextafter(s.t_end, -np.inf)))
    for got, want in (
        (inside0.velocity, s.start_velocity),
        (inside1.velocity, s.end_velocity),
        (inside0.acceleration, s.start_acceleration),
        (inside1.acceleration, s.end_acceleration),
    ):
        np.testing.assert_allclose(got, want, rtol=0, atol=KNOT_TOL)
    # held at rest outside the motion
    for t in (s.t0 - 1.0, s.t_end, s.t_end + 1.0):
        p = s.evaluate(t)
        assert not np.any(p.velocity) and not np.any(p.acceleration)
        assert not np.any(p.angular_velocity) and not np.any(p.angular_acceleration)
    np.testing.assert_array_equal(s.evaluate(s.t0 - 1.0).position, s.waypoints[0])
    np.testing.assert_array_equal(s.evaluate(s.t_end + 1.0).position, s.waypoints[-1])


def test_two_points_at_rest_is_the_quintic_line() -> None:
    """With two waypoints and zero end rates the spline is p0 + (p1 − p0)(10τ³ − 15τ⁴ + 6τ⁵)."""
    s = Spline([[0.1, 0.2, 0.3], [0.4, -0.2, 0.5]], times=[0.5, 2.0])
    line = QuinticLine([0.1, 0.2, 0.3], [0.4, -0.2, 0.5], 1.5, t0=0.5)
    for t in np.linspace(0.0, 2.5, 101):
        a, b = s.evaluate(float(t)), line.evaluate(float(t))
        for field in ("position", "velocity", "acceleration"):
            np.testing.assert_allclose(getattr(a, field), getattr(b, field), rtol=0, atol=KNOT_TOL)


def test_minimum_jerk_among_perturbed_interpolants() -> None:
    """Changing the velocity or acceleration at an interior knot (keeping every piece a quintic
    through the same waypoints with the same end values) raises ∫|jerk|² dt."""
    from cablesim.trajectories.spline import _coefficients

    s = CASES["3d_end_rates"]()
    times, coef = s.times, s.coefficients

    def jerk_energy(c: np.ndarray) -> float:
        """∫|p⃛|² dt by the trapezoidal rule on 2001 points a piece."""
        tau = np.linspace(0.0, 1.0, 2001)[:, None]
        total = 0.0
        for h, ci in zip(np.diff(times), c, strict=True):
            jerk = (6 * ci[3] + 24 * ci[4] * tau + 60 * ci[5] * tau**2) / h**3
            total += float(np.trapezoid(np.sum(jerk**2, axis=1), tau[:, 0])) * h
        return total

    base = jerk_energy(coef)
    # knot velocities and accelerations of the spline (the last knot's are the end values)
    v = np.array([s.evaluate(float(t)).velocity for t in times[:-1]] + [s.end_velocity])
    a = np.array([s.evaluate(float(t)).acceleration for t in times[:-1]] + [s.end_acceleration])
    rng = np.random.default_rng(7)
    for _ in range(6):
        dv, da = v.copy(), a.copy()
        i = int(rng.integers(1, len(times) - 1))
        dv[i] += rng.normal(scale=0.05, size=3)
        da[i] += rng.normal(scale=0.5, size=3)
        assert jerk_energy(_coefficients(times, s.waypoints, dv, da)) > base


def test_max_speed_chooses_the_times() -> None:
    s = CASES["2d_max_speed"]()
    assert s.t0 == 0.25
    chords = np.linalg.norm(np.diff(s.waypoints, axis=0), axis=1)
    np.testing.assert_allclose(np.diff(s.times) / s.duration, chords / chords.sum(), rtol=1e-12)
    speeds = []
    for i in range(len(s.times) - 1):
        for t in np.linspace(s.times[i], s.times[i + 1], 4001):
            speeds.append(float(np.linalg.norm(s.evaluate(float(t)).velocity)))
    peak = max(speeds)
    assert peak <= 1.5 * (1 + 1e-9)
    assert peak >= 1.5 * (1 - PEAK_SAMPLE_RTOL)
    assert s.peak_speed() == pytest.approx(1.5, rel=1e-9)


def test_max_speed_with_end_velocities_reaches_the_limit() -> None:
    s = Spline(
        [[0.0, 0.0, 0.0], [0.2, 0.1, 0.0], [0.4, 0.0, 0.1]],
        max_speed=0.8,
        start_velocity=[0.3, 0.0, 0.0],
        end_acceleration=[0.0, 0.0, -1.0],
    )
    speeds = [
        float(np.linalg.norm(s.evaluate(float(t)).velocity))
        for t in np.linspace(s.t0, np.nextafter(s.t_end, 0.0), 8001)
    ]
    assert max(speeds) <= 0.8 * (1 + 1e-9)
    assert max(speeds) >= 0.8 * (1 - PEAK_SAMPLE_RTOL)


def test_orientation_passes_through_the_waypoints() -> None:
    s = CASES["3d_quaternions"]()
    for t, q in zip(s.times, Q, strict=True):
        got = s.evaluate(float(t)).orientation
        # the same rotation: |⟨q, got⟩| = 1
        assert abs(abs(float(np.dot(got, q))) - 1.0) <= KNOT_TOL
        assert abs(float(np.linalg.norm(got)) - 1.0) <= KNOT_TOL
    assert math.isnan(s.evaluate(1.0).yaw)


def test_yaw_angles_are_splined_unwrapped() -> None:
    s = CASES["2d_yaw"]()
    for t, yaw in zip(s.times, [0.0, 1.0, 4.0, -0.5], strict=True):
        p = s.evaluate(float(t))
        assert p.yaw == pytest.approx(yaw, abs=KNOT_TOL)
        # the quaternion is the rotation about z by the yaw
        np.testing.assert_allclose(
            abs(np.dot(p.orientation, [math.cos(yaw / 2), 0, 0, math.sin(yaw / 2)])),
            1.0,
            atol=KNOT_TOL,
        )
    p = s.evaluate(0.8)
    assert p.task_position("planar")[2] == p.yaw
    assert p.angular_velocity[0] == 0.0 and p.angular_velocity[1] == 0.0


def test_exp_map_series_meets_the_closed_form() -> None:
    """Both sides of SERIES_BELOW agree (closed forms evaluated in long double around it)."""
    below = exp_map_coefficients(float(np.nextafter(SERIES_BELOW, 0.0)))
    above = exp_map_coefficients(SERIES_BELOW)
    np.testing.assert_allclose(below, above, rtol=1e-12)
    assert exp_map_coefficients(0.0) == (0.5, 1.0 / 6.0, -1.0 / 12.0, -1.0 / 60.0)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"waypoints": [[0, 0]], "times": [0.0]}, "at least 2"),
        ({"waypoints": [[0, 0], [1, 0]]}, "exactly one of times"),
        ({"waypoints": [[0, 0], [1, 0]], "times": [0, 1], "max_speed": 1.0}, "exactly one"),
        ({"waypoints": [[0, 0], [1, 0]], "times": [1, 1]}, "strictly increasing"),
        ({"waypoints": [[0, 0], [1, 0]], "times": [0, 1, 2]}, "one time per waypoint"),
        ({"waypoints": [[0, 0], [1, 0, 0]], "times": [0, 1]}, "waypoints\\[1\\]"),
        ({"waypoints": [[0, 0], [0, 0]], "max_speed": 1.0}, "coincide"),
        ({"waypoints": [[0, 0], [1, 0]], "max_speed": -1.0}, "max_speed"),
        ({"waypoints": [[0, 0], [1, 0]], "times": [0, 1], "t0": 1.0}, "leave t0 out"),
        ({"waypoints": [[0, 0], [1, 0]], "times": [0, 1], "end_velocity": [1]}, "end_velocity"),
        ({"waypoints": [[0, 0], [1, 0]], "times": [0, 1], "orientations": [0.0]}, "orientations"),
        (
            {"waypoints": [[0, 0], [1, 0]], "max_speed": 1.0, "start_velocity": [2.0, 0.0]},
            "slower than max_speed",
        ),
        ({"waypoints": [[0, 0], [1e300, 0], [0, 1]], "times": [0, 1e-300, 1]}, "overflows"),
        ({"waypoints": [[0, 0], [1e308, 0]], "max_speed": 1e-300}, "overflows"),
    ],
)
def test_bad_arguments_name_the_field(kwargs: dict, match: str) -> None:
    with pytest.raises(ValueError, match=match):
        Spline(**kwargs)


def test_factory_builds_it() -> None:
    spec = {"type": "spline", "waypoints": [[0, 0], [0.1, 0.1], [0.2, 0.0]], "max_speed": 0.5}
    s = trajectory_from_dict(spec)
    assert isinstance(s, Spline) and s.peak_speed() == pytest.approx(0.5, rel=1e-9)


SCENARIO = """\
# spline scenario for the schema test (paper 002's robot)
duration = 2.0

[robot]
name = "kntu_cdrpm"

[controller]
type = "open_loop"
command = [0, 0, 0, 0, 0, 0, 0, 0]

[trajectory]
type = "spline"
waypoints = [[0.0, 0.0, 0.0], [0.1, 0.0, 0.05], [0.1, 0.1, 0.1]]
{extra}
"""


def _issues(tmp_path: Path, extra: str) -> list[tuple[int, str, str]]:
    path = tmp_path / "s.toml"
    path.write_text(SCENARIO.format(extra=textwrap.dedent(extra)), encoding="utf-8")
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    return [(i.line, i.path, i.reason) for i in info.value.issues]


def test_scenario_schema_accepts_a_spline(tmp_path: Path) -> None:
    path = tmp_path / "ok.toml"
    path.write_text(SCENARIO.format(extra="times = [0.0, 0.5, 1.5]"), encoding="utf-8")
    assert load_scenario(path).file.trajectory["type"] == "spline"


@pytest.mark.parametrize(
    ("extra", "line", "where", "reason"),
    [
        ("times = [0.0, 0.5]", 14, "trajectory.times", "one entry per waypoint"),
        # a rule across fields: the [trajectory] header's line
        ("times = [0.0, 0.5, 1.0]\nmax_speed = 1.0", 11, "trajectory", "exactly one of"),
        (
            "times = [0.0, 0.5, 1.0]\nend_velocity = [1.0, 0.0]",
            15,
            "trajectory.end_velocity",
            "3 components",
        ),
        ("max_speed = 0.0", 14, "trajectory.max_speed", "greater than 0"),
        ("times = [0.0, 0.5, 1.5]\nspeed = 2.0", 15, "trajectory.speed", "unknown field"),
        ("times = [0.0, 'a', 1.5]", 14, "trajectory.times[1]", "number"),
        # found by the construction, located at the field it names
        ("times = [0.0, 0.5, 0.4]", 14, "trajectory.times", "strictly increasing"),
    ],
)
def test_scenario_errors_have_a_line(
    tmp_path: Path, extra: str, line: int, where: str, reason: str
) -> None:
    found = _issues(tmp_path, extra)
    assert len(found) == 1, found
    got_line, got_where, got_reason = found[0]
    assert got_where == where and reason in got_reason, found
    assert got_line == line, found


# The shipped scenario's bounds: what its header states, with margin for other platforms.
SHIPPED = Path(__file__).resolve().parents[1] / "scenarios" / "kntu_spline.toml"
SHIPPED_MAX_POSITION_ERROR = 2e-4  # [m]; 8.3e-5 m here
SHIPPED_MAX_ORIENTATION_ERROR = 2e-5  # [rad]; 5.5e-6 rad here
SHIPPED_T_MIN, SHIPPED_T_MAX = 10.0, 1000.0  # [N]: its QP's bounds


def test_shipped_scenario_tracks_the_spline_in_the_compiled_loop(tmp_path: Path) -> None:
    """kntu_spline.toml: the spline with orientation runs in the compiled loop and the
    decentralised PD with feed-forward follows it closely with every tension in bounds."""
    result = run_scenario(SHIPPED, out_dir=tmp_path, quiet=True)
    assert result.status == "completed", result.message
    summary = result.summary
    assert summary["engine"] == "compiled"
    assert summary["max_position_error_m"] <= SHIPPED_MAX_POSITION_ERROR
    assert summary["max_orientation_error_rad"] <= SHIPPED_MAX_ORIENTATION_ERROR
    assert summary["infeasible_tension_steps"] == 0
    # the QP's bounds, to its solver's tolerance
    assert summary["min_tension_n"] >= SHIPPED_T_MIN - 1e-6
    assert summary["max_tension_n"] <= SHIPPED_T_MAX + 1e-6
    _, _, trajectory, _ = prepare_run(load_scenario(SHIPPED))
    assert isinstance(trajectory, Spline) and trajectory.rotation_coefficients is not None


def test_kernel_series_are_the_python_ones() -> None:
    """The compiled module keeps its own copy of the series (its cache is stamped with its own
    sources): the same numbers and threshold."""
    from cablesim.compiled import trajectories_smooth as k
    from cablesim.trajectories import spline as py

    assert k.SERIES_BELOW == py.SERIES_BELOW
    for mine, theirs in ((k._SA, py.SERIES_A), (k._SB, py.SERIES_B)):
        assert mine.tolist() == list(theirs)
    for mine, theirs in ((k._SDA, py.SERIES_DA), (k._SDB, py.SERIES_DB)):
        assert mine.tolist() == list(theirs)
