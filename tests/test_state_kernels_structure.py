"""The model-fixed structure the compiled state kernels resolve once (``robot_params``) against
what MuJoCo's arrays hold at a moving state, and the shortcut of the yaw's wrap."""

from __future__ import annotations

import math
from pathlib import Path

import mujoco
import numpy as np
import pytest
from numba import njit

from cablesim.compiled.robot_kernels import _wrapped_angle, robot_params
from cablesim.runner import prepare_run
from cablesim.scenario import load_scenario

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"
#: a planar elastic robot (winch dofs beside the platform's), the CDDR with its passive SCARA
#: (more platform dofs than task rows), a free platform, swivel pulleys
CASES = (
    "khosravi2011_setpoint",
    "trevisani2006_circle",
    "kntu_lspb_qp",
    "caroca_pulleys_pick_and_place",
)


def _moving_robot(name: str) -> object:
    robot, _, _, _ = prepare_run(load_scenario(SCENARIOS / f"{name}.toml"))
    model, data = robot.model, robot.data
    data.qvel[:] = 0.1 * np.random.default_rng(1).standard_normal(model.nv)
    for _ in range(20):
        mujoco.mj_step(model, data)
    mujoco.mj_forward(model, data)
    return robot


@pytest.mark.parametrize("name", CASES)
def test_jacobian_columns_outside_the_chain_are_positive_zeros(name: str) -> None:
    """read_state sums the centre's velocity over ``chain_dofs`` alone: every other column of
    ``mj_jacSite`` must be +0.0 exactly (then leaving out its ±0.0 terms changes no bit), and the
    platform's own dofs must be in the chain."""
    robot = _moving_robot(name)
    rp = robot_params(robot)
    jacp = np.full((3, robot.model.nv), np.nan)
    jacr = np.full((3, robot.model.nv), np.nan)
    mujoco.mj_jacSite(robot.model, robot.data, jacp, jacr, int(rp.center_site))
    jac = np.vstack([jacp, jacr])
    others = np.setdiff1d(np.arange(robot.model.nv), rp.chain_dofs)
    assert np.all(jac[:, others].view(np.int64) == 0), others
    assert np.all(np.diff(rp.chain_dofs) > 0)
    assert set(rp.platform_dofs.tolist()) <= set(rp.chain_dofs.tolist())
    # the task velocity is read from the chain's sums only where the dofs are the same, in order
    if rp.task_velocity_rows.shape[0]:
        assert np.array_equal(rp.platform_dofs, rp.chain_dofs)
        assert np.array_equal(rp.task_velocity_rows, rp.task_rows)


@pytest.mark.parametrize("name", CASES)
def test_jq_pattern_gives_the_platform_columns_of_ten_j(name: str) -> None:
    """The entries of ``jq`` written from the resolved pattern, on zeros, are the platform
    columns of the dense ten_J rows of the cables, bit for bit, every other entry zero."""
    robot = _moving_robot(name)
    model, data = robot.model, robot.data
    rp = robot_params(robot)
    dense = np.zeros((model.ntendon, model.nv))
    mujoco.mju_sparse2dense(
        dense, data.ten_J, model.ten_J_rownnz, model.ten_J_rowadr, model.ten_J_colind
    )
    expected = dense[np.ix_(rp.tendons, rp.platform_dofs)]
    got = np.zeros_like(expected)
    got[rp.jq_row, rp.jq_column] = data.ten_J[rp.jq_source]
    assert np.array_equal(got.view(np.int64), expected.view(np.int64))
    # every nonzero of the platform columns is in the pattern
    assert np.count_nonzero(expected) <= rp.jq_source.shape[0]


@njit
def _wrap_all(angles: np.ndarray, out: np.ndarray) -> None:
    for i in range(angles.shape[0]):
        out[i] = _wrapped_angle(angles[i])


def test_wrapped_angle_is_pythons_modulo_bit_for_bit() -> None:
    """The kernel's wrap skips the modulo on (0, 2π) after the shift: the same bits as Python's
    ``(a + π) % 2π − π`` everywhere, the edges (±π, ±2π, ±0.0, their neighbours) included."""
    edges = [0.0, -0.0, math.pi, -math.pi, 2 * math.pi, -2 * math.pi, 3 * math.pi, 1e-300]
    angles = list(edges)
    for e in edges:
        angles += [np.nextafter(e, np.inf), np.nextafter(e, -np.inf)]
    rng = np.random.default_rng(0)
    angles += list(rng.uniform(-2 * math.pi, 2 * math.pi, 2000))
    a = np.asarray(angles, dtype=np.float64)
    expected = np.array([(x + math.pi) % (2 * math.pi) - math.pi for x in a])
    got = np.empty_like(a)
    _wrap_all(a, got)
    assert np.array_equal(got.view(np.int64), expected.view(np.int64))
