"""The compiled trajectory kernel against :meth:`Trajectory.evaluate`, the Python reference.

Every trajectory is sampled at ≥ 2000 times spread over the motion, before it (t < 0 included)
and after it, plus every time where a piece or a blend starts or ends and the floats on either
side of those, ±∞ and NaN; each field of the kernel's :class:`KReference` must equal the
:class:`TrajectoryPoint`'s to ``ROUND_OFF_TOL`` relative to the field's size.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numba
import numpy as np
import pytest
from conftest import SCENARIO_FILES

from cablesim.compiled.buffers import KReference, kernel_reference
from cablesim.compiled.trajectories import compile_trajectory, trajectory_kernel
from cablesim.runner import prepare_run
from cablesim.scenario import load_scenario
from cablesim.trajectories import (
    LSPB,
    FigureEight,
    FixedAxisRotation,
    Hold,
    LSPBTimeLaw,
    MultiWaypoint,
    QuinticCircle,
    QuinticLine,
    QuinticTimeLaw,
    Spline,
    Step,
    StraightLine,
    Trajectory,
    TrajectoryPoint,
)

# The kernel repeats the Python operations in the same order, so the numbers agree to the bit
# except where the compiled cos/sin differ from Python's by ≤ 1 ulp; a quintic or a blend
# evaluated in double carries ≲ 10 ulp ≈ 2e-15 relative of round-off, and a cos/sin ulp moves a
# position, rate or quaternion by ≲ 1e-15 relative. 1e-12 relative to the field's magnitude
# (at least 1) leaves a margin of ~500 over both.
ROUND_OFF_TOL = 1e-12

# samples spread over [t0 − span, t_end + span] besides the boundaries
N_SAMPLES = 2001

SCENARIOS = [str(path) for path in SCENARIO_FILES]


def unit(q: list[float]) -> list[float]:
    n = math.sqrt(sum(x * x for x in q))
    return [x / n for x in q]


Q_A = unit([0.9, 0.1, -0.3, 0.2])
Q_B = unit([0.2, 0.7, 0.4, -0.5])
Q_C = unit([-0.6, 0.2, 0.1, 0.7])
Y_10DEG = [0.9961946980917455, 0.0, 0.08715574274765817, 0.0]  # 10° about y (kntu scenarios)


class _HalfLaw(QuinticTimeLaw):
    """A user-written law (a subclass): not covered."""


class _Tilted(FixedAxisRotation):
    """A user-written rotation (a subclass): not covered."""


class _MyLine(QuinticLine):
    """A subclass of a covered class: not covered (it may override evaluate)."""


# name → factory of trajectories beyond the scenario files, 2-D and 3-D
CASES: dict[str, Callable[[], Trajectory]] = {
    "hold_2d": lambda: Hold([0.1, -0.2]),
    "hold_2d_yaw": lambda: Hold([0.6, -2.0], orientation=0.3),
    "hold_3d_quat": lambda: Hold([0.0, 0.1, 0.5], orientation=Q_B),
    "step_2d": lambda: Step([0.0, 0.0], [0.1, 0.1]),
    "step_2d_yaw_late": lambda: Step(
        [0.0, 0.0], [0.1, -0.1], t_step=0.7, start_orientation=0.2, end_orientation=-1.1
    ),
    "step_3d_quat_negative_time": lambda: Step(
        [0, 0, 0], [0.1, 0.2, 0.3], t_step=-0.25, start_orientation=Q_A, end_orientation=Q_C
    ),
    "line_2d": lambda: QuinticLine([0, 0], [0.3, 0.3], 1.0),
    "line_2d_yaw": lambda: QuinticLine(
        [0.1, -0.2], [-0.4, 0.5], 1.5, t0=0.3, start_orientation=-0.4, end_orientation=2.9
    ),
    "line_2d_zero_length_yaw": lambda: QuinticLine(
        [0.1, 0.1], [0.1, 0.1], 0.4, t0=-0.2, start_orientation=0.0, end_orientation=-5.0
    ),
    "line_3d_quat": lambda: QuinticLine(
        [0, 0, 0.5], [0.2, -0.1, 0.8], 0.8, start_orientation=Q_A, end_orientation=Q_B
    ),
    "line_3d_same_orientation": lambda: QuinticLine(
        [0, 0, 0], [1, 2, 3], 7.0, t0=2.0, start_orientation=Q_A, end_orientation=Q_A
    ),
    "circle_2d_clockwise": lambda: QuinticCircle(
        [0.3, -0.1], 0.5, -2.0, 0.9, turns=-2.25, t0=-0.4, orientation=1.2
    ),
    "circle_3d_tilted": lambda: QuinticCircle(
        [0.1, 0.2, 1.0],
        0.3,
        0.7,
        1.2,
        turns=-1.5,
        t0=0.5,
        orientation=Q_A,
        basis=([1, 0, 0], [0, math.sqrt(0.5), math.sqrt(0.5)]),
    ),
    "lspb_3d_quat": lambda: LSPB(
        [0, 0, 0], [0.3, 0.2, -0.1], 2.0, blend_time=0.5, start_orientation=Q_A, end_orientation=Q_C
    ),
    "lspb_3d_bang_bang": lambda: LSPB(
        [0.1, 0, 0],
        [0.1, 0.2, 0.4],
        1.0,
        blend_time=0.5,
        start_orientation=Q_B,
        end_orientation=Q_A,
    ),
    "lspb_2d_acceleration_yaw": lambda: LSPB(
        [0, 0],
        [0.4, -0.3],
        1.0,
        acceleration=3.0,
        t0=0.2,
        start_orientation=0.0,
        end_orientation=4.0,
    ),
    "lspb_2d_minimum_acceleration": lambda: LSPB([0, 0], [0.5, 0.0], 2.0, acceleration=0.5),
    "straight_line_lspb_law_3d": lambda: StraightLine(
        [0, 0, 1], [0.2, 0.2, 1.1], LSPBTimeLaw(1.5, 0.3, t0=0.1), FixedAxisRotation.constant(Q_C)
    ),
    "waypoints_quintic_3d_quat": lambda: MultiWaypoint(
        [[0.0, 0.0, 0.0], [0.2, 0.0, 0.1], [0.2, 0.3, 0.1], [0.0, 0.0, 0.0]],
        [0.0, 0.5, 1.2, 2.0],
        orientations=[Q_A, Q_B, Q_C, Q_A],
    ),
    "waypoints_lspb_2d_yaw": lambda: MultiWaypoint(
        [[0.0, 0.0], [0.3, 0.0], [0.3, 0.3]],
        [1.0, 2.0, 2.5],
        segment="lspb",
        blend_fraction=0.2,
        orientations=[0.0, 2.5, 5.0],
    ),
    "waypoints_quintic_2d_plain": lambda: MultiWaypoint(
        [[0.0, 0.0], [0.1, 0.2], [0.0, 0.4], [-0.3, 0.1], [0.0, 0.0]], [-1.0, -0.5, 0.25, 0.5, 3.0]
    ),
    "waypoints_lspb_3d_bang_bang_two_points": lambda: MultiWaypoint(
        [[0.0, 0.0, 0.0], [0.1, 0.2, 0.3]],
        [0.5, 1.5],
        segment="lspb",
        blend_fraction=0.5,
        orientations=[[1.0, 0.0, 0.0, 0.0], Y_10DEG],
    ),
    "spline_3d_quat": lambda: Spline(
        [[0.0, 0.0, 0.0], [0.2, 0.0, 0.1], [0.2, 0.3, 0.1], [0.0, 0.0, 0.0]],
        times=[-0.5, 0.5, 1.2, 2.0],
        orientations=[Q_A, Q_B, Q_C, Q_A],
        end_velocity=[0.1, 0.0, -0.2],
        start_acceleration=[0.0, 1.0, 0.0],
    ),
    "spline_3d_small_turn": lambda: Spline(
        [[0.0, 0.0, 0.0], [0.1, 0.1, 0.1], [0.2, 0.0, 0.0]],
        times=[0.0, 1.0, 2.0],
        orientations=[[1.0, 0.0, 0.0, 0.0], [1.0, 1e-3, 0.0, 0.0], Y_10DEG],
    ),
    "spline_2d_yaw_max_speed": lambda: Spline(
        [[0.0, 0.0], [0.3, 0.1], [0.5, 0.4]], max_speed=1.2, t0=0.3, orientations=[0.0, 2.0, 7.0]
    ),
    "spline_2d_plain_two_points": lambda: Spline([[0.0, 0.0], [0.1, -0.2]], times=[0.0, 0.4]),
    "figure_eight_2d_yaw": lambda: FigureEight(
        [-0.2, 0.1], 0.36, 0.2, 1.0, laps=1.5, ramp_time=0.6, t0=-0.1, orientation=0.3
    ),
    "figure_eight_3d_tilted": lambda: FigureEight(
        [0.0, 0.1, 0.2],
        0.4,
        0.3,
        2.0,
        ramp_time=2.0,
        orientation=Q_B,
        basis=([1.0, 0.0, 0.0], [0.0, math.sqrt(0.5), math.sqrt(0.5)]),
    ),
}


def scenario_trajectory(path: str) -> Trajectory:
    """The scenario's reference as the runner builds it (a hold at the initial pose without one)."""
    _, _, trajectory, _ = prepare_run(load_scenario(path))
    return trajectory


def all_trajectories() -> list[Any]:
    cases = [pytest.param(path, id=path.split("/")[-1]) for path in SCENARIOS]
    return cases + [pytest.param(name, id=name) for name in CASES]


def build(name: str) -> Trajectory:
    return scenario_trajectory(name) if name.endswith(".toml") else CASES[name]()


def boundaries(traj: Trajectory) -> list[float]:
    """Times where a piece, a blend or the motion starts or ends [s]."""
    if isinstance(traj, MultiWaypoint):
        lines: list[Any] = list(traj.segments)
    elif isinstance(traj, StraightLine | QuinticCircle):
        lines = [traj]
    elif isinstance(traj, Spline):
        return list(traj.times)
    elif isinstance(traj, FigureEight):
        return [traj.t0, traj.t0 + traj.ramp_time, traj.t_end - traj.ramp_time, traj.t_end]
    else:
        return [traj.t0, traj.t_end]
    times = []
    for line in lines:
        law = line.time_law
        times += [law.t0, law.t_end]
        if isinstance(law, LSPBTimeLaw):
            times += [law.t0 + law.blend_time, law.t_end - law.blend_time]
    return times


def sample_times(traj: Trajectory) -> np.ndarray:
    span = max(traj.duration, 1.0)
    spread = np.linspace(traj.t0 - span - 1.0, traj.t_end + span, N_SAMPLES)
    edges = []
    for b in boundaries(traj):
        edges += [b, np.nextafter(b, -np.inf), np.nextafter(b, np.inf)]
    far = [-1e6, -3.0, -1e-300, 0.0, 1e6, -np.inf, np.inf, np.nan]
    return np.concatenate((spread, edges, far))


def point_array(point: TrajectoryPoint, field: str) -> np.ndarray:
    return np.atleast_1d(np.asarray(getattr(point, field), dtype=float))


def deviations(traj: Trajectory) -> dict[str, float]:
    """Max |kernel − evaluate| per field over the sample times, relative to max(1, |field|)."""
    compiled = compile_trajectory(traj)
    assert compiled is not None
    ref = kernel_reference(None, traj.dim)
    times = sample_times(traj)
    assert len(times) >= 2000
    worst = dict.fromkeys(KReference._fields, 0.0)
    for t in times:
        compiled.kernel(float(t), compiled.params, ref)
        point = traj.evaluate(float(t))
        for field in KReference._fields:
            got, want = getattr(ref, field), point_array(point, field)
            assert got.shape == want.shape, (field, t)
            # NaN where evaluate gives NaN, the same infinities (the field t at t = ±∞)
            finite = np.isfinite(want)
            np.testing.assert_array_equal(got[~finite], want[~finite], err_msg=f"{field} at t={t}")
            if not finite.any():
                continue
            scale = max(1.0, float(np.max(np.abs(want[finite]))))
            dev = float(np.max(np.abs(got[finite] - want[finite]))) / scale
            assert math.isfinite(dev), (field, t, got, want)
            worst[field] = max(worst[field], dev)
    return worst


@pytest.mark.parametrize("name", all_trajectories())
def test_kernel_matches_evaluate(name: str) -> None:
    traj = build(name)
    worst = deviations(traj)
    for field, dev in worst.items():
        assert dev <= ROUND_OFF_TOL, f"{field}: {dev:.3e}"


def test_cases_cover_every_type_in_2d_and_3d() -> None:
    seen = {(type(build(name)).__name__, build(name).dim) for name in [*SCENARIOS, *CASES]}
    for cls in (
        "Hold",
        "Step",
        "QuinticLine",
        "QuinticCircle",
        "LSPB",
        "MultiWaypoint",
        "Spline",
        "FigureEight",
    ):
        assert {(cls, 2), (cls, 3)} <= seen, cls


def test_one_params_type_for_every_trajectory() -> None:
    """Every compiled trajectory has the same kernel and params types (a compiled loop that takes
    one compiles once for all)."""
    types = set()
    for name in [*SCENARIOS, *CASES]:
        compiled = compile_trajectory(build(name))
        assert compiled is not None
        assert compiled.kernel is trajectory_kernel
        types.add(numba.typeof(compiled.params))
    assert len(types) == 1, types


def test_params_are_copies() -> None:
    traj = QuinticLine([0, 0], [0.3, 0.3], 1.0)
    compiled = compile_trajectory(traj)
    assert compiled is not None
    before = traj.evaluate(0.5)
    traj.delta = np.array([1.0, 1.0])  # the object changes after compiling
    ref = kernel_reference(None, 2)
    compiled.kernel(0.5, compiled.params, ref)
    np.testing.assert_array_equal(ref.position, before.position)


def test_uncovered_trajectories_give_none() -> None:
    class Custom(Trajectory):
        dim, t0, duration = 2, 0.0, 1.0

        def evaluate(self, t: float) -> TrajectoryPoint:
            return Hold([0.0, 0.0]).evaluate(t)

    assert compile_trajectory(Custom()) is None
    assert compile_trajectory(_MyLine([0, 0], [1, 1], 1.0)) is None
    assert compile_trajectory(StraightLine([0, 0], [1, 1], _HalfLaw(1.0))) is None
    rot = _Tilted(np.array([1.0, 0.0, 0.0, 0.0]), (0.0, 0.0, 1.0), 0.5, 0.0)
    assert compile_trajectory(StraightLine([0, 0], [1, 1], QuinticTimeLaw(1.0), rot)) is None
    waypoints = MultiWaypoint([[0, 0], [1, 0], [1, 1]], [0.0, 1.0, 2.0])
    waypoints.segments[1] = _MyLine([1, 0], [1, 1], 1.0, t0=1.0)
    assert compile_trajectory(waypoints) is None
    assert compile_trajectory(object()) is None
    assert compile_trajectory(None) is None


def test_wrong_reference_dimension_raises() -> None:
    compiled = compile_trajectory(QuinticLine([0, 0], [0.3, 0.3], 1.0))
    assert compiled is not None
    with pytest.raises(ValueError, match="dimension"):
        compiled.kernel(0.5, compiled.params, kernel_reference(None, 3))
