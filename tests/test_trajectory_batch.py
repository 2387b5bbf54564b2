"""``Trajectory.evaluate_many`` against ``evaluate`` at each instant, the Python reference.

Every shipped trajectory (the scenario files' and those of ``test_compiled_trajectories``, 2-D
and 3-D, every type) is sampled at once at the times that test samples one by one: ≥ 2000
spread over the motion, before it and after it, every time a piece or a blend starts or ends and
the floats on either side of it, ±∞ and NaN, and 500 random times from before the start to
after the end, in a shuffled order; each field of the batch must equal the point's to
``BATCH_TOL`` relative to the field's size. A trajectory with ``evaluate`` alone (a plug-in)
gets the same batch by :func:`points_at`, and so does the pre-flight check.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from test_compiled_trajectories import CASES, SCENARIOS, build, sample_times

from cablesim.checks.preflight import preflight_check, tension_limits
from cablesim.runner import prepare_run
from cablesim.scenario import load_scenario
from cablesim.trajectories import (
    FixedAxisRotation,
    MultiWaypoint,
    QuinticCircle,
    QuinticLine,
    QuinticTimeLaw,
    StraightLine,
    Trajectory,
    TrajectoryPoint,
    TrajectoryPoints,
)
from cablesim.trajectories.base import points_at

REPO = Path(__file__).resolve().parents[1]

#: the batch repeats ``evaluate``'s operations in the same order on arrays, so the numbers agree
#: to the bit except where numpy's sin and cos differ from Python's ``math`` ones, by ≤ 1 ulp
#: (2.2e-16 relative); through the few products after them (a radius, a rate squared, a
#: quaternion product) that moves a field by ≲ 1e-15 relative to its size. 1e-14 leaves 10×
#: (seen: 0, every field bit for bit, where numpy's and ``math``'s sin and cos agree)
BATCH_TOL = 1e-14

FIELDS = ("position", "velocity", "acceleration", "orientation", "angular_velocity")
FIELDS += ("angular_acceleration", "yaw", "t")


def all_trajectories() -> list[Any]:
    cases = [pytest.param(path, id=path.split("/")[-1]) for path in SCENARIOS]
    return cases + [pytest.param(name, id=name) for name in CASES]


def assert_same_points(batch: TrajectoryPoints, points: list[TrajectoryPoint]) -> float:
    """Each field of ``batch`` against the points' to :data:`BATCH_TOL` (NaN and ±∞ where they
    have them); the largest deviation relative to max(1, |field|)."""
    worst = 0.0
    assert len(batch) == len(points)
    for field in FIELDS:
        got = np.asarray(getattr(batch, field), dtype=float)
        want = np.array([getattr(p, field) for p in points], dtype=float).reshape(got.shape)
        finite = np.isfinite(want)
        np.testing.assert_array_equal(got[~finite], want[~finite], err_msg=field)
        if not finite.any():
            continue
        size = np.where(finite, np.abs(want), 0.0)
        rows = size.reshape(len(points), -1).max(axis=1, initial=0.0)
        scale = np.maximum(1.0, rows).reshape((-1,) + (1,) * (want.ndim - 1))
        dev = np.abs(np.where(finite, got, 0.0) - np.where(finite, want, 0.0)) / scale
        assert np.all(np.isfinite(dev)), field
        worst = max(worst, float(dev.max()))
        assert worst <= BATCH_TOL, (field, float(dev.max()))
    return worst


@pytest.mark.parametrize("name", all_trajectories())
def test_batch_matches_evaluate(name: str) -> None:
    traj = build(name)
    rng = np.random.default_rng(7)
    span = max(traj.duration, 1.0)
    random = rng.uniform(traj.t0 - span, traj.t_end + span, 500)
    times = np.concatenate((sample_times(traj), random))
    rng.shuffle(times)  # no order assumed
    assert len(times) >= 2500
    batch = points_at(traj, times)
    assert type(traj).evaluate_many is not Trajectory.evaluate_many  # the vectorised one
    assert_same_points(batch, [traj.evaluate(float(t)) for t in times])
    # one instant, and none
    assert_same_points(traj.evaluate_many([times[0]]), [traj.evaluate(float(times[0]))])
    empty = traj.evaluate_many(np.array([]))
    assert len(empty) == 0 and empty.position.shape == (0, traj.dim)


class _Pulse:
    """A plug-in trajectory with ``evaluate`` alone, not a :class:`Trajectory` (the extending
    guide's pulse): out 0.05 m along x and back."""

    def __init__(self, center: list[float], duration: float) -> None:
        self.center = np.asarray(center, dtype=float)
        self.dim, self.duration, self.t0 = len(self.center), float(duration), 0.0

    def evaluate(self, t: float) -> TrajectoryPoint:
        s = min(max((t - self.t0) / self.duration, 0.0), 1.0)
        e = np.zeros(self.dim)
        e[0] = 0.05
        w = np.pi / self.duration
        moving = 0.0 < s < 1.0
        return TrajectoryPoint(
            t,
            self.center + e * np.sin(np.pi * s) ** 2,
            e * w * np.sin(2 * np.pi * s) * moving,
            e * 2 * w**2 * np.cos(2 * np.pi * s) * moving,
            np.array([1.0, 0.0, 0.0, 0.0]),
            np.zeros(3),
            np.zeros(3),
            0.0,
        )


class _PulseTrajectory(Trajectory):
    """The same as a :class:`Trajectory` subclass: the base class's ``evaluate_many``."""

    def __init__(self, center: list[float], duration: float) -> None:
        self._pulse = _Pulse(center, duration)
        self.dim, self.duration, self.t0 = self._pulse.dim, self._pulse.duration, 0.0

    def evaluate(self, t: float) -> TrajectoryPoint:
        return self._pulse.evaluate(t)


class _ShiftedCircle(QuinticCircle):
    """A subclass that changes ``evaluate`` alone: its inherited ``evaluate_many`` computes
    another reference, so :func:`points_at` keeps to ``evaluate``."""

    def evaluate(self, t: float) -> TrajectoryPoint:
        point = super().evaluate(t)
        point.position = point.position + 1.0
        return point


def _waypoints_with_a_shifted_segment() -> MultiWaypoint:
    """Waypoints whose second segment a caller replaced by a subclass with its own
    ``evaluate``: the batch evaluates that segment instant by instant."""

    class Shifted(QuinticLine):
        def evaluate(self, t: float) -> TrajectoryPoint:
            point = super().evaluate(t)
            point.position = point.position + 0.01
            return point

    waypoints = MultiWaypoint([[0, 0], [1, 0], [1, 1]], [0.0, 0.5, 1.0])
    waypoints.segments[1] = Shifted([1, 0], [1, 1], 0.5, t0=0.5)
    return waypoints


class _SlowLaw(QuinticTimeLaw):
    """A user-written law that changes ``_inside`` alone: half the quintic's progress."""

    def _inside(self, tau: float) -> tuple[float, float, float]:
        s, sd, sdd = super()._inside(tau)
        return 0.5 * s, 0.5 * sd, 0.5 * sdd


class _TiltedStart(FixedAxisRotation):
    """A user-written rotation that changes ``_at`` alone."""

    def _at(self, s: float) -> tuple[np.ndarray, float]:
        q, yaw = super()._at(s)
        return q[[0, 2, 1, 3]], yaw


@pytest.mark.parametrize(
    "traj",
    [
        _Pulse([0.1, 0.2], 1.0),
        _PulseTrajectory([0.1, 0.2, 0.3], 1.0),
        _ShiftedCircle([0.0, 0.1], 0.2, 0.0, 1.0),
        StraightLine([0, 0], [0.3, 0.1], _SlowLaw(1.0)),
        StraightLine(
            [0, 0, 1],
            [0.1, 0, 1],
            QuinticTimeLaw(1.0),
            _TiltedStart(np.eye(4)[0], (1, 0, 0), 1.0, 0.0),
        ),
        _waypoints_with_a_shifted_segment(),
    ],
    ids=[
        "plug_in",
        "trajectory_subclass",
        "evaluate_overridden",
        "user_law",
        "user_rotation",
        "user_segment",
    ],
)
def test_a_trajectory_with_evaluate_alone_gets_its_own_points(traj: Any) -> None:
    times = np.concatenate((np.linspace(-0.5, 1.5, 101), [0.0, 1.0, np.inf]))
    assert_same_points(points_at(traj, times), [traj.evaluate(float(t)) for t in times])


def test_the_extending_guides_batch_is_its_evaluate() -> None:
    """docs/extending.md's ``Pulse`` with its optional ``evaluate_many``, as the guide shows
    them: the batch is ``evaluate`` at each instant, and :func:`points_at` takes it."""
    text = (REPO / "docs" / "extending.md").read_text()
    cls = text[text.index("class Pulse(Trajectory):") : text.index("class PulseConfig")]
    start = text.index("    def evaluate_many(self, times)")
    method = text[start : text.index("```", start)]
    scope: dict[str, Any] = {"np": np, "Trajectory": Trajectory}
    scope |= {"TrajectoryPoint": TrajectoryPoint, "TrajectoryPoints": TrajectoryPoints}
    exec(cls.rstrip() + "\n\n" + method, scope)  # the guide's code, as written
    pulse = scope["Pulse"]([0.1, 0.2, 0.3], 2.0, t0=0.5)
    assert "evaluate_many" in scope["Pulse"].__dict__
    times = np.concatenate((np.linspace(-1.0, 3.5, 201), [0.5, 2.5, np.inf]))
    assert_same_points(points_at(pulse, times), [pulse.evaluate(float(t)) for t in times])


def test_times_must_be_flat_numbers() -> None:
    line = QuinticLine([0, 0], [0.3, 0.3], 1.0)
    assert len(line.evaluate_many(0.5)) == 1
    with pytest.raises(ValueError, match="shape"):
        line.evaluate_many([[0.0, 1.0]])
    with pytest.raises(ValueError, match="numbers"):
        line.evaluate_many(["soon"])


@pytest.mark.parametrize("name", ["kntu_tilt_beyond_workspace", "trevisani2006_circle"])
def test_preflight_of_a_plug_in_is_that_of_the_same_reference(name: str) -> None:
    """The pre-flight check of a reference given by ``evaluate`` alone (the loop over instants)
    finds what it finds for the shipped trajectory it wraps (their batch)."""
    scenario = load_scenario(REPO / "scenarios" / f"{name}.toml")
    robot, state, trajectory, _ = prepare_run(scenario)

    class Wrapped:
        dim, t0, duration = trajectory.dim, trajectory.t0, trajectory.duration

        def evaluate(self, t: float) -> TrajectoryPoint:
            return trajectory.evaluate(t)

    t_min, t_max = tension_limits(scenario, robot)
    reports = [
        preflight_check(
            robot,
            traj,
            state,
            period=scenario.period,
            n_periods=scenario.n_periods,
            t_min=t_min,
            t_max=t_max,
        )
        for traj in (trajectory, Wrapped())
    ]
    batch, plug_in = (r.summary() for r in reports)
    for report in (batch, plug_in):
        del report["wall_time_s"]
    assert batch == plug_in
    assert reports[0].samples > 2 and math.isfinite(reports[0].sample_step)
