"""The generic analytic plant and the decentralised PD's model on swivel-pulley cables: their
wrapped geometry against MuJoCo's tendons at random poses, and the plant's l̈ = J ν̇ + h against
finite differences of its own length along a constant twist (an independent check of the
swivel's turn term in h)."""

from __future__ import annotations

import numpy as np
import pytest

from cablesim.analytic.generic import GenericPlatformModel, _swivel_terms, params_from_robot
from cablesim.robot import Robot
from cablesim.workspace.interference import rotations_from_quaternions

ROBOT = "caspr_caroca_pulleys"  # 8 cables, every one over a swivel pulley (r_p = 45 mm)
# Both sides evaluate the same exact path (tests/test_swivel.py: MuJoCo's wrapped tendon is the
# closed form's path to rounding, ~1e-14 m on 4 m cables); 1e-10 m / 1e-10 leave room for the
# wrap solver, far below any geometric difference (the straight cable from A is 6 cm longer).
LENGTH_TOL = 1e-10  # [m]
JACOBIAN_TOL = 1e-10
# Central second differences of L(t) with step ε: truncation ε²/12 · |L''''| (|L''''| ≲ 10 m/s⁴
# at these rates) and rounding 4 · 1e-16 · 4 m / ε² — with ε = 1e-3 s, ~1e-6 and ~2e-9 m/s².
FD_STEP = 1e-3  # [s]
FD_TOL = 1e-5  # [m/s²]


@pytest.fixture(scope="module")
def robot() -> Robot:
    return Robot.load(ROBOT)


def _poses(rng: np.random.Generator, n: int) -> tuple[np.ndarray, np.ndarray]:
    positions = np.array([0.0, 0.0, 1.2]) + rng.uniform(-0.6, 0.6, (n, 3))
    quats = np.array([1.0, 0.0, 0.0, 0.0]) + rng.normal(0.0, 0.15, (n, 4))
    return positions, quats / np.linalg.norm(quats, axis=1)[:, None]


def test_swivel_geometry_equals_mujocos(robot: Robot) -> None:
    """Lengths r_p β + l_f and the Jacobian rows (u, R b × u) at random poses equal MuJoCo's
    wrapped tendons (``Robot.state()``: the tendon lengths and Jacobian)."""
    params = params_from_robot(robot)
    assert list(params.swivel_rows) == list(range(8))
    plant = GenericPlatformModel(params)
    rng = np.random.default_rng(7)
    straight_gap = 0.0
    for position, quat in zip(*_poses(rng, 20), strict=True):
        robot.set_task_state(position, orientation=quat)
        expected = robot.state()
        plant.set_state(position, quat, np.zeros(3), np.zeros(3))
        got = plant.state()
        assert np.abs(got.cable_length - expected.cable_length).max() <= LENGTH_TOL
        assert np.abs(got.jacobian - expected.jacobian).max() <= JACOBIAN_TOL
        arms = params.attachments @ rotations_from_quaternions(quat[None])[0].T
        straight = np.linalg.norm(position + arms - params.anchors, axis=1)
        straight_gap = max(straight_gap, float(np.abs(straight - got.cable_length).min()))
    assert straight_gap > 1e-3  # the straight cable from A would be another model


def test_swivel_length_acceleration_against_finite_differences(robot: Robot) -> None:
    """At a constant world twist (ν̇ = 0), l̈ = h: central differences of the plant's wrapped
    length along p(t) = p + v t, R(t) = exp([ω] t) R."""
    params = params_from_robot(robot)
    plant = GenericPlatformModel(params)
    rng = np.random.default_rng(11)

    def lengths(position: np.ndarray, quat: np.ndarray, v: np.ndarray, w: np.ndarray) -> tuple:
        plant.set_state(position, quat, v, w)
        terms = plant._terms(plant.y)
        return terms["L"], terms["Ldot"], terms["h"]

    def moved(position, quat, v, w, t):  # type: ignore[no-untyped-def]
        angle = np.linalg.norm(w) * t
        axis = w / np.linalg.norm(w)
        dq = np.concatenate(([np.cos(angle / 2)], np.sin(angle / 2) * axis))
        w0, x0, y0, z0 = dq
        w1, x1, y1, z1 = quat
        q = np.array(
            [
                w0 * w1 - x0 * x1 - y0 * y1 - z0 * z1,
                w0 * x1 + x0 * w1 + y0 * z1 - z0 * y1,
                w0 * y1 - x0 * z1 + y0 * w1 + z0 * x1,
                w0 * z1 + x0 * y1 - y0 * x1 + z0 * w1,
            ]
        )
        return position + v * t, q

    turn_seen = 0.0
    for position, quat in zip(*_poses(rng, 10), strict=True):
        v = rng.normal(0.0, 1.0, 3)
        w = rng.normal(0.0, 0.5, 3)
        L0, Ldot, h = lengths(position, quat, v, w)
        Lp = lengths(*moved(position, quat, v, w, FD_STEP), v, w)[0]
        Lm = lengths(*moved(position, quat, v, w, -FD_STEP), v, w)[0]
        assert np.abs((Lp - Lm) / (2 * FD_STEP) - Ldot).max() <= FD_TOL
        assert np.abs((Lp - 2 * L0 + Lm) / FD_STEP**2 - h).max() <= FD_TOL
        # the swivel's turn term is no rounding: without it h would miss the differences
        R = rotations_from_quaternions(quat[None])[0]
        arms = params.attachments @ R.T
        free, _, turn = _swivel_terms(params, position + arms, v + np.cross(w, arms))
        turn_seen = max(turn_seen, float(np.max(turn / np.linalg.norm(free, axis=1))))
    assert turn_seen > 100.0 * FD_TOL


def test_the_decentralised_pd_model_follows_the_swivels(robot: Robot) -> None:
    """The controller's platform model (``spatial_platform.cable_geometry``): lengths and
    Jacobian rows of the wrapped cables equal MuJoCo's at random poses, as the plant's do."""
    from cablesim.bridges import spatial_platform

    params = spatial_platform.params_from_robot(robot)
    assert list(params.swivel_rows) == list(range(8))
    rng = np.random.default_rng(13)
    for position, quat in zip(*_poses(rng, 20), strict=True):
        robot.set_task_state(position, orientation=quat)
        expected = robot.state()
        geo = spatial_platform.cable_geometry(params, position, quat)
        jacobian = np.hstack((geo.unit, np.cross(geo.arm, geo.unit)))
        assert np.abs(geo.length - expected.cable_length).max() <= LENGTH_TOL
        assert np.abs(jacobian - expected.jacobian).max() <= JACOBIAN_TOL
