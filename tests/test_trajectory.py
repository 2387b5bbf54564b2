"""Reference trajectories: derivatives against finite differences, boundary conditions, holds,
continuity at joins, paper 001's test motions and the dictionary factory."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pytest

from cablesim.trajectories import (
    LSPB,
    Hold,
    LSPBTimeLaw,
    MultiWaypoint,
    QuinticCircle,
    QuinticLine,
    QuinticTimeLaw,
    Step,
    Trajectory,
    TrajectoryPoint,
    trajectory_from_dict,
)

# Step [s] of the fourth-order central difference (five-point stencil). Truncation error
# h⁴/30·|x⁽⁵⁾|: the steepest catalogue entry (1.5 turns of R = 0.3 m in 1.2 s, θ̇ ≤ 15 rad/s) has
# |x⁽⁵⁾| ≲ R·θ̇⁶ ≈ 3e6 when differencing velocity, so ≲ 1e-11; round-off ≈ ε·|x|/h ≈
# 2e-16·20/1e-4 = 4e-11.
FD_STEP = 1e-4
# Agreement of analytic and finite-difference rates: about a hundred times the budget above.
FD_TOL = 1e-8
# Closed-form values (boundary points, waypoints, known peaks) are computed with a handful of
# floating-point operations on numbers of order 1: a few ulps.
EXACT_TOL = 1e-12
# Breakpoints (blend starts, segment ends) are avoided by this margin when differencing, since
# the acceleration or the jerk jumps there: beyond the stencil's reach of 2h.
KINK_MARGIN = 3 * FD_STEP
# Half-width [s] of the window around a waypoint join, and the tolerance on the jump of the rates
# across it (see test_waypoints_visited_at_rest_and_continuous).
JOIN_EPS = 1e-10
JOIN_RATE_TOL = 2e-7
# Paper 001 reports the tangential speed exceeding 1 m/s for t ≈ 0.828–1.176 s, read from its
# simulation; the exact quintic gives 0.8302–1.1698 s (symmetric about T/2), 6 ms inside the
# paper's upper end.
PAPER_INTERVAL_TOL = 0.01


def hamilton(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """p ⊗ q from the scalar/vector form (w₁w₂ − v₁·v₂, w₁v₂ + w₂v₁ + v₁×v₂)."""
    w = p[0] * q[0] - p[1:] @ q[1:]
    v = p[0] * q[1:] + q[0] * p[1:] + np.cross(p[1:], q[1:])
    return np.concatenate(([w], v))


def conj(q: np.ndarray) -> np.ndarray:
    return q * np.array([1.0, -1.0, -1.0, -1.0])


def rotz(phi: float) -> np.ndarray:
    return np.array([math.cos(phi / 2), 0.0, 0.0, math.sin(phi / 2)])


def unit(q: list[float]) -> np.ndarray:
    a = np.asarray(q, dtype=float)
    return a / np.linalg.norm(a)


def same_rotation(q1: np.ndarray, q2: np.ndarray, tol: float = EXACT_TOL) -> bool:
    """Quaternions q and −q are the same rotation."""
    return bool(min(np.abs(q1 - q2).max(), np.abs(q1 + q2).max()) <= tol)


def slerp(q0: np.ndarray, q1: np.ndarray, s: float) -> np.ndarray:
    """Shoemake's spherical interpolation (sine form), the shorter way."""
    if q0 @ q1 < 0:
        q1 = -q1
    omega = math.acos(min(1.0, float(q0 @ q1)))
    return (math.sin((1 - s) * omega) * q0 + math.sin(s * omega) * q1) / math.sin(omega)


Q_A = unit([0.9, 0.1, -0.3, 0.2])
Q_B = unit([0.2, 0.7, 0.4, -0.5])
Q_C = unit([-0.6, 0.2, 0.1, 0.7])

# name → (factory, breakpoints where the acceleration may jump)
CATALOGUE: dict[str, tuple[Callable[[], Trajectory], list[float]]] = {
    "line_paper001": (lambda: QuinticLine([0, 0], [0.3, 0.3], 1.0), []),
    "line_planar_yaw": (
        lambda: QuinticLine(
            [0.1, -0.2], [-0.4, 0.5], 1.5, t0=0.3, start_orientation=-0.4, end_orientation=2.9
        ),
        [],
    ),
    "line_spatial_rotation": (
        lambda: QuinticLine(
            [0, 0, 0.5], [0.2, -0.1, 0.8], 0.8, start_orientation=Q_A, end_orientation=Q_B
        ),
        [],
    ),
    "circle_paper001": (lambda: QuinticCircle([-0.2, 0.1], 0.18, 0.0, 2.0), []),
    "circle_tilted_clockwise": (
        lambda: QuinticCircle(
            [0.1, 0.2, 1.0],
            0.3,
            0.7,
            1.2,
            turns=-1.5,
            t0=0.5,
            orientation=Q_A,
            basis=([1, 0, 0], [0, math.sqrt(0.5), math.sqrt(0.5)]),
        ),
        [],
    ),
    "lspb_spatial_rotation": (
        lambda: LSPB(
            [0, 0, 0],
            [0.3, 0.2, -0.1],
            2.0,
            blend_time=0.5,
            start_orientation=Q_A,
            end_orientation=Q_C,
        ),
        [0.0, 0.5, 1.5, 2.0],
    ),
    "lspb_planar_acceleration": (
        lambda: LSPB(
            [0, 0],
            [0.4, -0.3],
            1.0,
            acceleration=3.0,
            t0=0.2,
            start_orientation=0.0,
            end_orientation=4.0,
        ),
        # t_b = T/2 − √(a²T² − 4aD)/(2a) with D = 0.5: (3 − √(9 − 6))/6
        [0.2, 0.2 + (3 - math.sqrt(3)) / 6, 1.2 - (3 - math.sqrt(3)) / 6, 1.2],
    ),
    "waypoints_quintic_spatial": (
        lambda: MultiWaypoint(
            [[0.0, 0.0, 0.0], [0.2, 0.0, 0.1], [0.2, 0.3, 0.1], [0.0, 0.0, 0.0]],
            [0.0, 0.5, 1.2, 2.0],
            orientations=[Q_A, Q_B, Q_C, Q_A],
        ),
        [],
    ),
    "waypoints_lspb_planar": (
        lambda: MultiWaypoint(
            [[0.0, 0.0], [0.3, 0.0], [0.3, 0.3]],
            [1.0, 2.0, 2.5],
            segment="lspb",
            blend_fraction=0.2,
            orientations=[0.0, 2.5, 5.0],
        ),
        [1.0, 1.2, 1.8, 2.0, 2.1, 2.4, 2.5],
    ),
}


def make(name: str) -> Trajectory:
    return CATALOGUE[name][0]()


def sample_times(traj: Trajectory, kinks: list[float], n: int = 241) -> np.ndarray:
    """Times across the motion and the holds, away from ``kinks`` and from the start and end,
    where the jerk jumps (central differences of the velocity are first order there)."""
    t = np.linspace(traj.t0 - 0.1, traj.t_end + 0.1, n)
    joins = list(traj.times) if isinstance(traj, MultiWaypoint) else []
    k = np.asarray([traj.t0, traj.t_end, *joins, *kinks])
    return t[np.min(np.abs(t[:, None] - k[None, :]), axis=1) > KINK_MARGIN]


def central(f: Callable[[float], np.ndarray], t: float, h: float = FD_STEP) -> np.ndarray:
    """df/dt by the five-point stencil (f(t−2h) − 8f(t−h) + 8f(t+h) − f(t+2h)) / 12h."""
    fm2, fm1, fp1, fp2 = (np.asarray(f(t + k * h)) for k in (-2, -1, 1, 2))
    return (fm2 - 8 * fm1 + 8 * fp1 - fp2) / (12 * h)


# ---------------------------------------------------------------------------------------------
# time laws


def test_quintic_law_boundaries_and_peak() -> None:
    law = QuinticTimeLaw(2.0, t0=0.5)
    assert law.evaluate(0.5) == (0.0, 0.0, 0.0)
    assert law.evaluate(2.5) == (1.0, 0.0, 0.0)
    s, sd, sdd = law.evaluate(1.5)
    # s(½) = 10/8 − 15/16 + 6/32 = ½, ṡ(½) = 15/(8T), s̈(½) = 0
    assert s == pytest.approx(0.5, abs=EXACT_TOL)
    assert sd == pytest.approx(15 / 16, abs=EXACT_TOL)
    assert sdd == pytest.approx(0.0, abs=EXACT_TOL)
    # approaching the ends the rate and acceleration vanish like τ² and τ
    for t in (0.5 + 1e-6, 2.5 - 1e-6):
        _, sd, sdd = law.evaluate(t)
        assert abs(sd) < 1e-10 and abs(sdd) < 1e-4


@pytest.mark.parametrize("law", [QuinticTimeLaw(1.3, 0.2), LSPBTimeLaw(1.3, 0.4, 0.2)])
def test_time_law_rates_match_finite_differences(law: QuinticTimeLaw | LSPBTimeLaw) -> None:
    kinks = [0.2, 1.5] + ([0.6, 1.1] if isinstance(law, LSPBTimeLaw) else [])
    for t in np.linspace(0.0, 1.7, 171):
        if min(abs(t - k) for k in kinks) < KINK_MARGIN:
            continue
        _, sd, sdd = law.evaluate(t)
        assert central(lambda x: np.array(law.evaluate(x)[0]), t) == pytest.approx(sd, abs=FD_TOL)
        assert central(lambda x: np.array(law.evaluate(x)[1]), t) == pytest.approx(sdd, abs=FD_TOL)


def test_lspb_law_trapezoidal_rate() -> None:
    T, tb = 2.0, 0.5
    law = LSPBTimeLaw(T, tb)
    v = 1 / (T - tb)
    assert law.evaluate(tb)[1] == pytest.approx(v, abs=EXACT_TOL)
    assert law.evaluate(1.0) == pytest.approx((v * (1.0 - tb / 2), v, 0.0), abs=EXACT_TOL)
    # position and rate are continuous across each blend boundary; the acceleration jumps ±V/t_b
    for k in (tb, T - tb):
        lo, hi = law.evaluate(k - 1e-12), law.evaluate(k + 1e-12)
        assert lo[0] == pytest.approx(hi[0], abs=1e-11)
        assert lo[1] == pytest.approx(hi[1], abs=1e-11)
    assert law.evaluate(0.1)[2] == pytest.approx(v / tb)
    assert law.evaluate(1.9)[2] == pytest.approx(-v / tb)
    # bang-bang limit t_b = T/2
    bang = LSPBTimeLaw(T, T / 2)
    assert bang.evaluate(1.0)[0] == pytest.approx(0.5, abs=EXACT_TOL)


def test_lspb_law_from_acceleration() -> None:
    D, T, a = 0.5, 1.0, 3.0
    law = LSPBTimeLaw.from_acceleration(D, T, a)
    # the blend acceleration in path units is a/D, and the blends cover the distance in time
    assert law.blend_acceleration * D == pytest.approx(a, abs=EXACT_TOL)
    assert law.blend_time == pytest.approx((3 - math.sqrt(3)) / 6, abs=EXACT_TOL)
    # minimum acceleration 4D/T² is the bang-bang law
    assert LSPBTimeLaw.from_acceleration(D, T, 4 * D / T**2).blend_time == pytest.approx(T / 2)
    with pytest.raises(ValueError, match="acceleration must be at least"):
        LSPBTimeLaw.from_acceleration(D, T, 1.9)
    with pytest.raises(ValueError, match="blend_time"):
        LSPBTimeLaw(T, 0.6 * T)


# ---------------------------------------------------------------------------------------------
# every trajectory: rates against finite differences, holds, unit quaternions


@pytest.mark.parametrize("name", list(CATALOGUE))
def test_rates_match_finite_differences(name: str) -> None:
    traj = make(name)
    for t in sample_times(traj, CATALOGUE[name][1]):
        p = traj.evaluate(t)
        fd_v = central(lambda x: traj.evaluate(x).position, t)
        fd_a = central(lambda x: traj.evaluate(x).velocity, t)
        np.testing.assert_allclose(p.velocity, fd_v, rtol=0, atol=FD_TOL, err_msg=f"t={t}")
        np.testing.assert_allclose(p.acceleration, fd_a, rtol=0, atol=FD_TOL, err_msg=f"t={t}")
        # ω (world) = 2·q̇ ⊗ q̄; the scalar part vanishes for a unit quaternion
        omega = 2 * hamilton(
            central(lambda x: traj.evaluate(x).orientation, t), conj(p.orientation)
        )
        np.testing.assert_allclose(omega[0], 0.0, rtol=0, atol=FD_TOL, err_msg=f"t={t}")
        np.testing.assert_allclose(p.angular_velocity, omega[1:], rtol=0, atol=FD_TOL)
        fd_alpha = central(lambda x: traj.evaluate(x).angular_velocity, t)
        np.testing.assert_allclose(p.angular_acceleration, fd_alpha, rtol=0, atol=FD_TOL)
        assert np.linalg.norm(p.orientation) == pytest.approx(1.0, abs=EXACT_TOL)
        if not math.isnan(p.yaw):
            fd_yaw = central(lambda x: np.array(traj.evaluate(x).yaw), t)
            assert p.yaw_rate == pytest.approx(float(fd_yaw), abs=FD_TOL)
            assert same_rotation(p.orientation, rotz(p.yaw))


@pytest.mark.parametrize("name", list(CATALOGUE))
def test_holds_before_start_and_after_end(name: str) -> None:
    traj = make(name)
    first, last = traj.evaluate(traj.t0), traj.evaluate(traj.t_end)
    for ref, times in ((first, (traj.t0 - 5.0, traj.t0 - 1e-9)), (last, (traj.t_end + 1e-9, 1e3))):
        for t in times:
            p = traj.evaluate(t)
            np.testing.assert_allclose(p.position, ref.position, rtol=0, atol=1e-12)
            np.testing.assert_allclose(p.orientation, ref.orientation, rtol=0, atol=1e-12)
            assert p.yaw == ref.yaw or (math.isnan(p.yaw) and math.isnan(ref.yaw))
            for rate in (p.velocity, p.acceleration, p.angular_velocity, p.angular_acceleration):
                np.testing.assert_array_equal(rate, 0.0)
    # the motion starts and ends at rest (velocity continuous with the holds)
    for p in (first, last):
        np.testing.assert_allclose(p.velocity, 0.0, atol=EXACT_TOL)
        np.testing.assert_allclose(p.angular_velocity, 0.0, atol=EXACT_TOL)


# ---------------------------------------------------------------------------------------------
# paper 001's motions


def test_step_paper001_double_step() -> None:
    step = Step([0.0, 0.0], [0.1, 0.1], t_step=0.0)
    assert step.t_end == 0.0 and step.duration == 0.0
    np.testing.assert_array_equal(step.evaluate(-1e-9).position, [0.0, 0.0])
    for t in (0.0, 1e-9, 3.0):
        p = step.evaluate(t)
        np.testing.assert_array_equal(p.position, [0.1, 0.1])
        np.testing.assert_array_equal(p.velocity, [0.0, 0.0])
        np.testing.assert_array_equal(p.acceleration, [0.0, 0.0])
    late = Step([0, 0, 1], [0, 0, 2], t_step=0.5, start_orientation=0.0, end_orientation=Q_A)
    assert late.evaluate(0.49).yaw == 0.0
    assert same_rotation(late.evaluate(0.5).orientation, Q_A)
    assert math.isnan(late.evaluate(0.5).yaw)


def test_quintic_line_paper001() -> None:
    line = QuinticLine([0, 0], [0.3, 0.3], 1.0)
    assert line.t_end == 1.0
    start, mid, end = line.evaluate(0.0), line.evaluate(0.5), line.evaluate(1.0)
    np.testing.assert_allclose(start.position, [0, 0], atol=EXACT_TOL)
    np.testing.assert_allclose(end.position, [0.3, 0.3], atol=EXACT_TOL)
    for p in (start, end):
        np.testing.assert_allclose(p.velocity, 0.0, atol=EXACT_TOL)
        np.testing.assert_allclose(p.acceleration, 0.0, atol=EXACT_TOL)
    # peak speed 15/8 · |Δ| / T at mid-time, along the line
    np.testing.assert_allclose(mid.position, [0.15, 0.15], atol=EXACT_TOL)
    np.testing.assert_allclose(mid.velocity, [15 / 8 * 0.3] * 2, atol=EXACT_TOL)
    # peak acceleration 10/√3 · |Δ|/T² at τ = ½ − √3/6
    t_peak = 0.5 - math.sqrt(3) / 6
    np.testing.assert_allclose(
        line.evaluate(t_peak).acceleration, [10 / math.sqrt(3) * 0.3] * 2, atol=1e-12
    )


def test_quintic_circle_paper001_speed_above_1mps() -> None:
    circle = QuinticCircle([-0.2, 0.1], 0.18, 0.0, 2.0)
    np.testing.assert_allclose(circle.evaluate(0.0).position, [-0.02, 0.1], atol=EXACT_TOL)
    np.testing.assert_allclose(circle.evaluate(2.0).position, [-0.02, 0.1], atol=EXACT_TOL)
    np.testing.assert_allclose(circle.evaluate(1.0).position, [-0.38, 0.1], atol=EXACT_TOL)
    # on the circle, velocity tangent to it
    for t in np.linspace(0.0, 2.0, 41):
        p = circle.evaluate(t)
        r = p.position - circle.center
        assert np.linalg.norm(r) == pytest.approx(0.18, abs=EXACT_TOL)
        assert r @ p.velocity == pytest.approx(0.0, abs=EXACT_TOL)

    def speed_minus_one(t: float) -> float:
        return float(np.linalg.norm(circle.evaluate(t).velocity)) - 1.0

    def bisect(lo: float, hi: float) -> float:
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            if (speed_minus_one(mid) > 0) == (speed_minus_one(hi) > 0):
                hi = mid
            else:
                lo = mid
        return 0.5 * (lo + hi)

    grid = np.linspace(0.0, 2.0, 2001)
    fast = grid[[speed_minus_one(t) > 0 for t in grid]]
    t_on = bisect(fast[0] - 1e-3, fast[0])
    t_off = bisect(fast[-1], fast[-1] + 1e-3)
    # closed form: R·(2π/T)·30τ²(1−τ)² = 1 ⇒ τ(1−τ) = √(T/(60πR)), τ = ½ ∓ √(¼ − τ(1−τ))
    u = math.sqrt(2.0 / (60 * math.pi * 0.18))
    exact = (2.0 * (0.5 - math.sqrt(0.25 - u)), 2.0 * (0.5 + math.sqrt(0.25 - u)))
    assert (t_on, t_off) == pytest.approx(exact, abs=1e-9)
    assert t_on == pytest.approx(0.828, abs=PAPER_INTERVAL_TOL)
    assert t_off == pytest.approx(1.176, abs=PAPER_INTERVAL_TOL)
    assert len(fast) == pytest.approx((t_off - t_on) / 1e-3, abs=2)


def test_circle_turns_and_basis() -> None:
    circle = make("circle_tilted_clockwise")
    assert isinstance(circle, QuinticCircle)
    u, v = np.array([1, 0, 0]), np.array([0, math.sqrt(0.5), math.sqrt(0.5)])
    # 1.5 clockwise turns from θ0 = 0.7 end at θ0 − 3π, in the plane spanned by u, v
    theta = 0.7 - 3 * math.pi
    end = circle.evaluate(circle.t_end).position
    np.testing.assert_allclose(
        end, circle.center + 0.3 * (math.cos(theta) * u + math.sin(theta) * v), atol=EXACT_TOL
    )
    normal = np.cross(u, v)
    for t in np.linspace(circle.t0, circle.t_end, 13):
        p = circle.evaluate(t)
        assert (p.position - circle.center) @ normal == pytest.approx(0.0, abs=EXACT_TOL)
        assert same_rotation(p.orientation, Q_A)
    # clockwise about u × v: angular momentum of the point along −normal mid-way
    mid = circle.evaluate(circle.t0 + 0.6)
    assert np.cross(mid.position - circle.center, mid.velocity) @ normal < 0
    with pytest.raises(ValueError, match="orthonormal"):
        QuinticCircle([0, 0, 0], 1.0, 0.0, 1.0, basis=([1, 0, 0], [1, 1, 0]))


# ---------------------------------------------------------------------------------------------
# LSPB (paper 002)


def test_lspb_position_and_orientation_profiles() -> None:
    traj = make("lspb_spatial_rotation")
    assert isinstance(traj, LSPB)
    T, tb = 2.0, 0.5
    delta = np.array([0.3, 0.2, -0.1])
    v_cruise = delta / (T - tb)
    # trapezoidal velocity: ramps for t_b, cruises, ramps down
    np.testing.assert_allclose(traj.evaluate(0.25).velocity, 0.5 * v_cruise, atol=EXACT_TOL)
    np.testing.assert_allclose(traj.evaluate(1.0).velocity, v_cruise, atol=EXACT_TOL)
    np.testing.assert_allclose(traj.evaluate(1.0).acceleration, 0.0, atol=EXACT_TOL)
    np.testing.assert_allclose(traj.evaluate(1.75).velocity, 0.5 * v_cruise, atol=EXACT_TOL)
    np.testing.assert_allclose(traj.evaluate(T).position, delta, atol=EXACT_TOL)
    # the orientation follows the spherical interpolation between the end quaternions with the
    # same time law, and ends at the requested orientation
    law = LSPBTimeLaw(T, tb)
    for t in np.linspace(0, T, 21):
        q_ref = slerp(Q_A, Q_C, law.evaluate(t)[0])
        assert same_rotation(traj.evaluate(t).orientation, q_ref, 1e-12)
    # fixed axis: ω keeps its direction; its magnitude is the angle over (T − t_b) in cruise
    w = traj.evaluate(1.0).angular_velocity
    angle = 2 * math.acos(abs(float(Q_A @ Q_C)))
    assert np.linalg.norm(w) == pytest.approx(angle / (T - tb), abs=EXACT_TOL)
    for t in (0.1, 0.7, 1.9):
        wt = traj.evaluate(t).angular_velocity
        assert np.linalg.norm(np.cross(wt, w)) == pytest.approx(0.0, abs=1e-14)


def test_lspb_acceleration_argument() -> None:
    traj = make("lspb_planar_acceleration")
    assert isinstance(traj, LSPB)
    tb = (3 - math.sqrt(3)) / 6
    assert traj.blend_time == pytest.approx(tb, abs=EXACT_TOL)
    # the blend acceleration along the line is the one requested
    assert np.linalg.norm(traj.evaluate(0.2 + tb / 2).acceleration) == pytest.approx(3.0)
    assert np.linalg.norm(traj.evaluate(1.2 - tb / 2).acceleration) == pytest.approx(3.0)
    # yaw goes 0 → 4 rad the long way (more than π) since yaw angles were given
    assert traj.evaluate(1.2).yaw == pytest.approx(4.0, abs=EXACT_TOL)
    assert traj.evaluate(0.7).yaw == pytest.approx(2.0, abs=EXACT_TOL)
    with pytest.raises(ValueError, match="exactly one"):
        LSPB([0, 0], [1, 0], 1.0)
    with pytest.raises(ValueError, match="exactly one"):
        LSPB([0, 0], [1, 0], 1.0, blend_time=0.2, acceleration=5.0)
    with pytest.raises(ValueError, match="nonzero distance"):
        LSPB([0, 0], [0, 0], 1.0, acceleration=5.0, start_orientation=0.0, end_orientation=1.0)


def test_quaternion_path_takes_the_shorter_way() -> None:
    # yaw −170° → +170° as quaternions: 20° through ±180°, not 340°
    q0, q1 = rotz(math.radians(-170)), rotz(math.radians(170))
    traj = QuinticLine([0, 0], [0, 0], 1.0, start_orientation=q0, end_orientation=q1)
    assert traj.evaluate(1.0).yaw == pytest.approx(math.radians(-190), abs=EXACT_TOL)
    assert same_rotation(traj.evaluate(1.0).orientation, q1)
    assert traj.evaluate(0.5).yaw_rate == pytest.approx(-math.radians(20) * 15 / 8, abs=1e-12)


# ---------------------------------------------------------------------------------------------
# waypoints


@pytest.mark.parametrize("name", ["waypoints_quintic_spatial", "waypoints_lspb_planar"])
def test_waypoints_visited_at_rest_and_continuous(name: str) -> None:
    traj = make(name)
    assert isinstance(traj, MultiWaypoint)
    for i, (w, t) in enumerate(zip(traj.waypoints, traj.times, strict=True)):
        p = traj.evaluate(float(t))
        np.testing.assert_allclose(p.position, w, atol=EXACT_TOL, err_msg=f"waypoint {i}")
        np.testing.assert_allclose(p.velocity, 0.0, atol=EXACT_TOL)
        np.testing.assert_allclose(p.angular_velocity, 0.0, atol=EXACT_TOL)
    # Either side of a join by JOIN_EPS: the acceleration moves by at most |jerk|·2ε ≲ 6e2·2e-10
    # there (quintic segments of 0.5 s turning ≤ π: jerk ≤ 60·π/T³), the velocity by far less.
    eps = JOIN_EPS
    for t in traj.times[1:-1]:
        lo, hi = traj.evaluate(float(t) - eps), traj.evaluate(float(t) + eps)
        np.testing.assert_allclose(lo.position, hi.position, atol=1e-12)
        np.testing.assert_allclose(lo.velocity, hi.velocity, atol=1e-7)
        np.testing.assert_allclose(lo.orientation, hi.orientation, atol=1e-12)  # same sign
        assert lo.yaw == pytest.approx(hi.yaw, abs=1e-12, nan_ok=True)
        if traj.segment == "quintic":
            np.testing.assert_allclose(lo.acceleration, hi.acceleration, atol=JOIN_RATE_TOL)
            np.testing.assert_allclose(
                lo.angular_acceleration, hi.angular_acceleration, atol=JOIN_RATE_TOL
            )


def test_waypoint_orientations() -> None:
    spatial = make("waypoints_quintic_spatial")
    for t, q in zip((0.0, 0.5, 1.2, 2.0), (Q_A, Q_B, Q_C, Q_A), strict=True):
        assert same_rotation(spatial.evaluate(t).orientation, q)
        assert math.isnan(spatial.evaluate(t).yaw)
    planar = make("waypoints_lspb_planar")
    # yaw angles unwrap: 0 → 2.5 → 5.0 rad continuously
    for t, yaw in ((1.0, 0.0), (2.0, 2.5), (2.5, 5.0), (9.0, 5.0)):
        assert planar.evaluate(t).yaw == pytest.approx(yaw, abs=EXACT_TOL)
    with pytest.raises(ValueError, match="strictly increasing"):
        MultiWaypoint([[0, 0], [1, 0]], [1.0, 1.0])
    with pytest.raises(ValueError, match="one time per waypoint"):
        MultiWaypoint([[0, 0], [1, 0]], [0.0])
    with pytest.raises(ValueError, match=r"waypoints\[1\]"):
        MultiWaypoint([[0, 0], [1, 0, 0]], [0.0, 1.0])


# ---------------------------------------------------------------------------------------------
# points: holds and task vectors


def test_hold_and_task_vectors() -> None:
    planar = Hold([0.1, 0.2], orientation=0.3).evaluate(7.0)
    assert planar.t == 7.0
    np.testing.assert_allclose(planar.task_position("planar"), [0.1, 0.2, 0.3])
    np.testing.assert_allclose(planar.task_position("planar_translational"), [0.1, 0.2])
    np.testing.assert_array_equal(planar.task_velocity("planar"), [0.0, 0.0, 0.0])
    assert same_rotation(planar.orientation, rotz(0.3))
    with pytest.raises(ValueError, match="3-D"):
        planar.task_position("spatial")
    with pytest.raises(ValueError, match="unknown task kind"):
        planar.task_position("cartesian")
    spatial = Hold([0.1, 0.2, 0.3], orientation=[2.0, 0.0, 0.0, 0.0]).evaluate(0.0)
    np.testing.assert_array_equal(spatial.orientation, [1.0, 0.0, 0.0, 0.0])  # normalised
    assert spatial.task_velocity("spatial").shape == (6,)
    tilted = Hold([0.0, 0.0], orientation=Q_A).evaluate(0.0)
    with pytest.raises(ValueError, match="rotates about z"):
        tilted.task_position("planar")
    # shared constant arrays are read-only
    with pytest.raises(ValueError):
        planar.velocity[0] = 1.0


def test_task_vectors_of_moving_points() -> None:
    p = make("line_planar_yaw").evaluate(0.9)
    np.testing.assert_allclose(p.task_velocity("planar"), [*p.velocity, p.angular_velocity[2]])
    np.testing.assert_allclose(p.task_acceleration("planar")[2], p.yaw_acceleration)
    s = make("line_spatial_rotation").evaluate(0.3)
    np.testing.assert_allclose(s.task_velocity("spatial"), [*s.velocity, *s.angular_velocity])
    np.testing.assert_allclose(
        s.task_acceleration("spatial"), [*s.acceleration, *s.angular_acceleration]
    )
    np.testing.assert_allclose(s.task_position("spatial"), s.position)


# ---------------------------------------------------------------------------------------------
# factory


@pytest.mark.parametrize(
    ("spec", "direct"),
    [
        ({"type": "hold", "position": [0.1, 0.2], "orientation": 0.3}, Hold([0.1, 0.2], 0.3)),
        ({"type": "step", "start": [0, 0], "end": [0.1, 0.1]}, Step([0, 0], [0.1, 0.1])),
        (
            {"type": "quintic_line", "start": [0, 0], "end": [0.3, 0.3], "duration": 1.0},
            QuinticLine([0, 0], [0.3, 0.3], 1.0),
        ),
        (
            {
                "type": "quintic_circle",
                "center": [-0.2, 0.1],
                "radius": 0.18,
                "start_angle": 0.0,
                "duration": 2.0,
            },
            QuinticCircle([-0.2, 0.1], 0.18, 0.0, 2.0),
        ),
        (
            {
                "type": "lspb",
                "start": [0, 0, 0],
                "end": [0.3, 0.2, -0.1],
                "duration": 2.0,
                "blend_time": 0.5,
                "start_orientation": Q_A.tolist(),
                "end_orientation": Q_C.tolist(),
            },
            make("lspb_spatial_rotation"),
        ),
        (
            {
                "type": "multi_waypoint",
                "waypoints": [[0, 0], [0.3, 0], [0.3, 0.3]],
                "times": [1.0, 2.0, 2.5],
                "segment": "lspb",
                "blend_fraction": 0.2,
                "orientations": [0.0, 2.5, 5.0],
            },
            make("waypoints_lspb_planar"),
        ),
    ],
)
def test_factory_builds_the_same_trajectory(spec: dict, direct: Trajectory) -> None:
    built = trajectory_from_dict(spec)
    assert type(built) is type(direct)
    assert built.t_end == direct.t_end
    for t in np.linspace(-0.5, 3.0, 15):
        a, b = built.evaluate(t), direct.evaluate(t)
        for field in ("position", "velocity", "acceleration", "orientation", "angular_velocity"):
            np.testing.assert_array_equal(getattr(a, field), getattr(b, field))


@pytest.mark.parametrize(
    ("spec", "field"),
    [
        ({"start": [0, 0]}, "'type'"),
        ({"type": "bezier"}, "'type'"),
        ({"type": "quintic_line", "start": [0, 0], "end": [1, 1]}, "'duration'"),
        (
            {"type": "quintic_line", "start": [0, 0], "end": [1, 1], "duration": 1, "speed": 2},
            "'speed'",
        ),
        ({"type": "quintic_line", "start": [0], "end": [1, 1], "duration": 1}, "start"),
        ({"type": "quintic_line", "start": [0, 0], "end": [1, 1], "duration": -1}, "duration"),
        ({"type": "quintic_line", "start": [0, 0], "end": [1, 1], "duration": "x"}, "duration"),
        (
            {
                "type": "lspb",
                "start": [0, 0],
                "end": [1, 1],
                "duration": 1,
                "blend_time": 0.2,
                "start_orientation": [1, 0, 0],
                "end_orientation": 0.0,
            },
            "start_orientation",
        ),
        (
            {
                "type": "quintic_circle",
                "center": [0, 0],
                "radius": 0,
                "start_angle": 0,
                "duration": 1,
            },
            "radius",
        ),
        ({"type": "multi_waypoint", "waypoints": [[0, 0], [1, 1]], "times": 3.0}, "times"),
        (
            {
                "type": "multi_waypoint",
                "waypoints": [[0, 0], [1, 1]],
                "times": [0, 1],
                "segment": "cubic",
            },
            "segment",
        ),
    ],
)
def test_factory_names_the_bad_field(spec: dict, field: str) -> None:
    with pytest.raises(ValueError, match=field):
        trajectory_from_dict(spec)


def test_point_is_a_small_record() -> None:
    # evaluate() runs every control step: a moving line point carries only its own small arrays
    p = make("line_paper001").evaluate(0.4)
    assert isinstance(p, TrajectoryPoint)
    assert not hasattr(p, "__dict__")  # slotted
