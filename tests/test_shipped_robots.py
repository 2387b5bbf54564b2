"""Every robot imported from CASPR and WireX and shipped under assets/imported: it is listed and
loads by name, its home keyframe is a static equilibrium within its tension limits, it steps one
second under seeded command noise without MuJoCo warnings, every element is named, and its
description file, source files and licence travel with it; and every shipped robot's structure
matrix equals −Jᵀ from finite differences of its cable lengths at random wrench-feasible poses."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import mujoco
import numpy as np
import pytest
from feasible_poses import feasible_poses, set_pose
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


#: the home residual of a winch robot on slack-capable cables [N]: its pay-outs are solved to the
#: rounding of the tendon-limit forces, a tendon length's last bit (eps·L, L ≤ 32 m here) times
#: the limit's stiffness (≤ 1e7 N/m at solreflimit 0.002 s), at most 3.6e-8 N over the shipped
#: robots (3.7e-8 N seen, on wirex_expoleft); 1e-7 N is ten times below HOME_RESIDUAL_TOL
SLACK_HOME_RESIDUAL = 1e-7


def test_home_is_an_equilibrium_within_the_limits(shipped: tuple[str, Robot]) -> None:
    name, robot = shipped
    desc = load_description(REPO / "robots" / "imported" / f"{name}.toml")
    robot.reset("home")
    bound = SLACK_HOME_RESIDUAL if robot.drive == "slack_pulley" else HOME_RESIDUAL_TOL
    assert np.max(np.abs(_net_force(robot))) <= bound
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


def test_the_shipped_assets_are_what_their_descriptions_build(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """assets/imported/<name> is `cablesim robot build robots/imported/<name>.toml` as the
    catalogue runs it (from the repository root), the README followed by the importer's
    section; a builder change that is not rebuilt into the assets fails here."""
    from cablesim.robots.build import build_file

    monkeypatch.chdir(REPO)  # the built files name the description relative to the root
    for name in NAMES:
        built = build_file(Path("robots") / "imported" / f"{name}.toml", tmp_path / name)
        shipped = REPO / "assets" / "imported" / name
        for fresh in (built.robot_file, built.scene_file):
            assert fresh.read_text() == (shipped / fresh.name).read_text(), f"{name}/{fresh.name}"
        readme = (shipped / "README.md").read_text()
        assert readme.startswith(built.readme_file.read_text()), f"{name}/README.md"


def test_the_index_and_its_comparison_table_are_current() -> None:
    from cablesim.robots.catalogue import index_text

    assert (REPO / "robots" / "imported" / "README.md").read_text() == index_text()


# W against central differences of the tendon lengths, step h = FD_STEP, at random wrench-feasible
# poses (tests/feasible_poses.py). The difference (L(q + h) − L(q − h))/2h is off by
# - truncation h²/6·|L‴|: for a cable of length L whose attachment sits r from the platform's
#   centre, |L‴| ≤ 3/L² along a translation and ≤ r + 3r²/L + 3r³/L² along a turn (the attachment
#   moves on a circle of radius r: |B′| = |B″| = |B‴| = r); over a swivel pulley the free
#   segment's direction turns with the exit point, which adds terms of the same form in the free
#   length; at h = 1e-6 all of it is ~1e-12 for every shipped robot;
# - rounding LENGTH_ULPS·eps·S/h: each length is formed from world coordinates (B = x + R b,
#   |B − A|, a wrapped arc) in a handful of operations, each within half an ulp of the largest
#   magnitude S in play (a coordinate or a tendon length: FAST hangs 180 m up on ~200 m cables),
#   so LENGTH_ULPS = 4 ulps bounds one length, and the difference of two over 2h;
# - for planar robots, the pose itself: set_task_state's Newton iterations stop within
#   IK_TOLERANCE, which moves a length by ≤ IK_TOLERANCE·(1 + r), i.e. IK_TOLERANCE·(1 + r)/h.
LENGTH_ULPS = 4
IK_TOLERANCE = 1e-14  # [m, rad]: cablesim.robot's inverse-kinematics stopping test
POSES = 5
_EPS = np.finfo(float).eps


def fd_tolerance(robot: Robot) -> float:
    """The bound above at the robot's current pose [m/m, m/rad]."""
    from test_robot_file import FD_STEP, _lengths

    h = FD_STEP
    xpos = robot.data.site_xpos
    centre = xpos[robot.model.site("platform_center").id]
    arm = float(np.max(np.linalg.norm(xpos[robot.kernel_ids()["attachments"]] - centre, axis=1)))
    shortest = float(np.min(robot.cable_lengths()))
    third = max(3 / shortest**2, arm + 3 * arm**2 / shortest + 3 * arm**3 / shortest**2)
    scale = max(float(np.max(_lengths(robot))), float(np.max(np.abs(xpos))))
    pose = IK_TOLERANCE * (1 + arm) / h if robot.task != "spatial" else 0.0
    return h**2 / 6 * third + LENGTH_ULPS * _EPS * scale / h + pose


@pytest.mark.parametrize("name", available_robots())
def test_structure_matrix_is_minus_jacobian_transpose(name: str) -> None:
    """Every shipped robot (imported or not): W (MuJoCo's tendon Jacobian, W = −Jᵀ) equals −Jᵀ
    from central differences of the cable lengths at random wrench-feasible poses
    (tests/feasible_poses.py: a box of a quarter of the frame around home, turns up to 0.2 rad,
    the weight held within the tension limits)."""
    from test_robot_file import fd_structure_matrix

    robot = Robot.load(name)
    for pose in feasible_poses(robot, POSES, seed=11):
        set_pose(robot, pose)
        W = robot.structure_matrix()
        tol = fd_tolerance(robot)
        fd = fd_structure_matrix(robot, pose.position, pose.quaternion)
        np.testing.assert_allclose(W, fd, rtol=0, atol=tol)
