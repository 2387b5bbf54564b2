"""Every robot imported from CASPR and WireX and shipped under assets/imported: it is listed and
loads by name, its home keyframe is a static equilibrium within its tension limits, it steps one
second under seeded command noise without MuJoCo warnings, every element is named, and its
description file, source files and licence travel with it."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import mujoco
import numpy as np
import pytest
from test_robot_file import COMMAND_NOISE, _net_force

from cablesim.assets import available_robots, resolve_robot
from cablesim.control import BOUND_TOL
from cablesim.robot import Robot
from cablesim.robots import HOME_RESIDUAL_TOL, load_description
from cablesim.robots.catalogue import CATALOGUE, source_of

REPO = Path(__file__).resolve().parent.parent
NAMES = [e.name for e in CATALOGUE]

pytestmark = pytest.mark.slow  # ~25 robots × 1 s of simulated time


def test_the_catalogue_is_listed_with_cables_motion_and_source() -> None:
    assert set(NAMES) <= set(available_robots())
    done = subprocess.run(
        [sys.executable, "-m", "cablesim.cli", "robots"],
        capture_output=True,
        text=True,
        cwd=REPO,
        env={"PYTHONPATH": str(REPO), "PATH": "/usr/bin:/bin"},
        timeout=120,
    )
    assert done.returncode == 0, done.stderr
    rows = {line.split()[0]: line.split() for line in done.stdout.splitlines()[1:]}
    for name in NAMES:
        desc = load_description(REPO / "robots" / "imported" / f"{name}.toml")
        row = rows[name]
        assert int(row[1]) == desc.n_cables and row[2] == desc.motion
        assert " ".join(row[3:]) == source_of(name)


@pytest.fixture(scope="module", params=NAMES)
def shipped(request: pytest.FixtureRequest) -> tuple[str, Robot]:
    return request.param, Robot.load(request.param)


def test_loads_by_name_and_matches_its_description(shipped: tuple[str, Robot]) -> None:
    name, robot = shipped
    assert resolve_robot(name).parent == REPO / "assets" / "imported" / name
    desc = load_description(REPO / "robots" / "imported" / f"{name}.toml")
    assert robot.n_cables == desc.n_cables
    assert robot.task == desc.task and robot.drive == desc.drive_kind


def test_home_is_an_equilibrium_within_the_limits(shipped: tuple[str, Robot]) -> None:
    name, robot = shipped
    desc = load_description(REPO / "robots" / "imported" / f"{name}.toml")
    robot.reset("home")
    assert np.max(np.abs(_net_force(robot))) <= HOME_RESIDUAL_TOL
    t_lo, t_hi = (np.array(v) for v in desc.tension_bounds())
    tensions = robot.cable_tensions()
    assert np.all(tensions >= t_lo - BOUND_TOL) and np.all(tensions <= t_hi + BOUND_TOL)
    # the platform holds: it is at the description's home pose
    np.testing.assert_allclose(
        robot.task_position()[: len(desc.home.position)][:2], desc.home.position[:2], atol=1e-12
    )


def test_steps_one_second_under_noisy_commands(shipped: tuple[str, Robot]) -> None:
    _, robot = shipped
    robot.reset("home")
    rng = np.random.default_rng(20261220)
    home = robot.data.ctrl.copy()
    for _ in range(round(1.0 / robot.timestep)):
        robot.step(home * (1.0 + COMMAND_NOISE * rng.standard_normal(home.shape)))
    assert robot.warning_counts() == {}
    assert np.isfinite(robot.data.qpos).all()
    assert robot.time == pytest.approx(1.0)


def test_every_element_is_named(shipped: tuple[str, Robot]) -> None:
    _, robot = shipped
    model = robot.model
    for kind, count in (
        (mujoco.mjtObj.mjOBJ_BODY, model.nbody),
        (mujoco.mjtObj.mjOBJ_JOINT, model.njnt),
        (mujoco.mjtObj.mjOBJ_GEOM, model.ngeom),
        (mujoco.mjtObj.mjOBJ_SITE, model.nsite),
        (mujoco.mjtObj.mjOBJ_TENDON, model.ntendon),
        (mujoco.mjtObj.mjOBJ_ACTUATOR, model.nu),
        (mujoco.mjtObj.mjOBJ_KEY, model.nkey),
    ):
        for i in range(1 if kind == mujoco.mjtObj.mjOBJ_BODY else 0, count):
            assert mujoco.mj_id2name(model, kind, i), f"unnamed {kind.name} {i}"


@pytest.mark.parametrize("entry", CATALOGUE, ids=NAMES)
def test_source_licence_and_choices_travel_with_it(entry) -> None:  # type: ignore[no-untyped-def]
    source = REPO / "robots" / "sources" / entry.source
    assert source.exists()
    licence = REPO / "robots" / "sources" / entry.tool / "LICENSE"
    assert licence.is_file()
    readme = (REPO / "assets" / "imported" / entry.name / "README.md").read_text()
    assert {"caspr": "BSD-3-Clause", "wirex": "MIT"}[entry.tool] in readme
    assert f"robots/sources/{entry.source}" in readme
    assert "### Not imported" in readme and "### Chosen by the importer" in readme


def test_the_shipped_files_are_what_the_sources_give(tmp_path: Path) -> None:
    # rebuilding two entries from their sources reproduces the shipped description files
    from cablesim.robots.catalogue import build_catalogue

    picks = ["caspr_caroca_pulleys", "wirex_ipanema"]
    build_catalogue(picks, robots_dir=tmp_path / "robots", assets=tmp_path / "assets")
    for name in picks:
        fresh = (tmp_path / "robots" / f"{name}.toml").read_text()
        assert fresh == (REPO / "robots" / "imported" / f"{name}.toml").read_text()


def test_the_index_and_its_comparison_table_are_current() -> None:
    from cablesim.robots.catalogue import index_text

    assert (REPO / "robots" / "imported" / "README.md").read_text() == index_text()


# Central differences with step FD_STEP of the tendon lengths: truncation h²/6·|L'''| ≲ 1e-12 for
# cables ≥ 1 m; rounding 2·eps·L/h for tendon lengths up to L (FAST hangs from 200 m cables:
# 2·2.2e-16·250/1e-6 ≈ 1.1e-7); poses of planar robots are set by Newton iterations converged to
# 1e-14 m (1e-14/h = 1e-8). The bound is taken per robot from its longest tendon.
_IK_TERM = 1e-8
_EPS = np.finfo(float).eps


def test_structure_matrix_is_minus_jacobian_transpose(shipped: tuple[str, Robot]) -> None:
    """W = −Jᵀ (MuJoCo's tendon Jacobian) equals the finite differences of the cable lengths at
    random poses near home (within 2 cm and 0.05 rad of the home equilibrium, which every shipped
    robot holds with its tensions inside their limits)."""
    from test_robot_file import FD_STEP, _lengths, _rotate, _set_pose, fd_structure_matrix

    _, robot = shipped
    rng = np.random.default_rng(11)
    robot.reset("home")
    home_x = robot.task_position().copy()
    home_q = robot.state().orientation.copy()
    for _ in range(3):
        robot.reset("home")
        x = home_x + rng.uniform(-0.02, 0.02, home_x.size)
        if robot.task == "planar":
            x[2] = home_x[2] + rng.uniform(-0.05, 0.05)
        quat = (
            _rotate(home_q, int(rng.integers(3)), float(rng.uniform(-0.05, 0.05)))
            if robot.task == "spatial"
            else None
        )
        _set_pose(robot, x, quat)
        W = robot.structure_matrix()
        tol = _IK_TERM + 2 * _EPS * float(np.max(_lengths(robot))) / FD_STEP + 1e-12
        np.testing.assert_allclose(W, fd_structure_matrix(robot, x, quat), rtol=0, atol=tol)
