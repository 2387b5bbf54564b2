"""The spatial platform model (:mod:`cablesim.bridges.spatial_platform`) against independent
references.

The model is one set of functions that the Python loop calls and the compiled loop compiles, so
what is checked here holds for both: the Jacobian rows (the structure matrix W = −Jᵀ) against
central finite differences of the model's own cable lengths, straight and over swivel pulleys;
the geometry against paper 002's analytic model (:mod:`cablesim.analytic.kntu`, its own code)
and against MuJoCo's tendons. M(x) and h(x, ν) are checked against MuJoCo's mj_fullM and
qfrc_bias and against paper 002's model in ``tests/test_generic_decentralized_pd.py``.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from cablesim.analytic import kntu
from cablesim.bridges import kntu_cdrpm, spatial_platform
from cablesim.robot import Robot

# Central differences of L(x) with step ε along a translation or a world-axis rotation:
# truncation ε²/6 · |L'''| (|L'''| ≲ 10 m⁻¹ for cables of 0.5–4 m, 45 mm pulleys) ~2e-12, and
# rounding 2 · 1e-16 · 4 m / (2ε) ~4e-10 with ε = 1e-6; 1e-8 leaves 25× room.
FD_STEP = 1e-6  # [m, rad]
FD_TOL = 1e-8  # [m/m, m/rad]
# Paper 002's model computes the same closed forms with numpy (R b_i by BLAS): the sums differ
# in order only, a few ulps of |B_i| ≲ 1 m; 1e-14 is ~50 ulps.
ANALYTIC_TOL = 1e-14  # [m, 1]
# MuJoCo's tendon lengths and Jacobian (mj_fwdPosition) against the closed forms: the same
# straight segments by other operations, ~1e-15 m on 1 m cables; 1e-12 leaves room.
MUJOCO_TOL = 1e-12  # [m, 1]


def _random_poses(
    rng: np.random.Generator, n: int, centre: np.ndarray, reach: float
) -> list[tuple[np.ndarray, np.ndarray]]:
    """n poses: positions within ``reach`` [m] of ``centre``, rotations up to ~15°."""
    poses = []
    for _ in range(n):
        q = np.array([1.0, 0.0, 0.0, 0.0]) + rng.normal(0.0, 0.1, 4)
        poses.append((centre + rng.uniform(-reach, reach, 3), q / np.linalg.norm(q)))
    return poses


def _rotated(q: np.ndarray, axis: int, angle: float) -> np.ndarray:
    """q turned by ``angle`` [rad] about world axis ``axis``: [cos ½θ, sin ½θ e] ⊗ q."""
    c, s = math.cos(0.5 * angle), math.sin(0.5 * angle)
    e = np.zeros(3)
    e[axis] = s
    w, v = q[0], q[1:]
    return np.concatenate(([c * w - e @ v], c * v + w * e + np.cross(e, v)))


def _length_gradient(
    params: spatial_platform.SpatialPlatformParams, p: np.ndarray, q: np.ndarray
) -> np.ndarray:
    """∂L/∂x (m, 6) by central differences: the translations, then world-axis rotations."""
    grad = np.empty((params.n_cables, 6))
    for k in range(3):
        step = np.zeros(3)
        step[k] = FD_STEP
        plus = spatial_platform.cable_geometry(params, p + step, q).length
        minus = spatial_platform.cable_geometry(params, p - step, q).length
        grad[:, k] = (plus - minus) / (2.0 * FD_STEP)
    for k in range(3):
        plus = spatial_platform.cable_geometry(params, p, _rotated(q, k, FD_STEP)).length
        minus = spatial_platform.cable_geometry(params, p, _rotated(q, k, -FD_STEP)).length
        grad[:, 3 + k] = (plus - minus) / (2.0 * FD_STEP)
    return grad


@pytest.mark.parametrize(
    "name,centre,reach",
    [("kntu_cdrpm", np.zeros(3), 0.2), ("caspr_caroca_pulleys", np.array([0.0, 0.0, 1.2]), 0.6)],
)
def test_jacobian_is_the_length_gradient(name: str, centre: np.ndarray, reach: float) -> None:
    """J (so W = −Jᵀ) is ∂L/∂x of the model's own lengths: straight cables (KNTU) and cables
    wrapped over swivel pulleys, length r_p β + l_f (CAROCA with pulleys)."""
    params = spatial_platform.params_from_robot(Robot.load(name))
    assert (len(params.swivel_rows) > 0) == (name == "caspr_caroca_pulleys")
    for p, q in _random_poses(np.random.default_rng(5), 10, centre, reach):
        geo = spatial_platform.cable_geometry(params, p, q)
        assert np.max(np.abs(geo.jacobian - _length_gradient(params, p, q))) <= FD_TOL
        np.testing.assert_allclose(np.linalg.norm(geo.unit, axis=1), 1.0, rtol=0, atol=1e-15)


def test_geometry_is_paper_002s_and_mujocos() -> None:
    """On kntu_cdrpm the geometry is paper 002's (rotation, arms, attachments, lengths, unit
    vectors and Jacobian of :mod:`cablesim.analytic.kntu`) and MuJoCo's (tendon lengths and
    Jacobian of ``Robot.state()``)."""
    robot = Robot.load("kntu_cdrpm")
    params = spatial_platform.params_from_robot(robot)
    reference = kntu_cdrpm.params_from_robot(robot)
    for p, q in _random_poses(np.random.default_rng(11), 10, np.zeros(3), 0.2):
        geo = spatial_platform.cable_geometry(params, p, q)
        ref = kntu.cable_geometry(reference, p, q)
        for got, want in (
            (geo.rotation, ref.rotation),
            (geo.arm, ref.arm),
            (geo.attachment, ref.attachment),
            (geo.length, ref.length),
            (geo.unit, ref.unit),
            (geo.jacobian, ref.jacobian),
        ):
            assert np.max(np.abs(got - want)) <= ANALYTIC_TOL
        robot.set_task_state(p, orientation=q)
        state = robot.state()
        assert np.max(np.abs(geo.length - state.cable_length)) <= MUJOCO_TOL
        assert np.max(np.abs(geo.jacobian - state.jacobian)) <= MUJOCO_TOL
