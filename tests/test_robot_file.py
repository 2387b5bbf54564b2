"""Robots built from description files: they load, start at rest, step cleanly, name every
element, and their structure matrix is the finite-difference −Jᵀ of their cable lengths."""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
import pytest
import tomllib

from cablesim.control import BOUND_TOL
from cablesim.robot import Robot
from cablesim.robots import HOME_RESIDUAL_TOL, RobotDescription, build_robot, load_description
from cablesim.scenario import load_scenario

REPO = Path(__file__).resolve().parent.parent
EXAMPLES = sorted((REPO / "robots").glob("*.toml"))

# Central differences of the tendon lengths with step h: truncation h²/6·|L'''| with |L'''| ≲ 1/L²
# ≲ 1 m⁻² here (cables ≥ 1 m, attachments ≤ 0.3 m from the platform origin), i.e. ~2e-13; rounding
# eps·L/h with the tendon length L ≤ 70 m (skycam_slack4: a 25 m cable and its 37 m spool segment
# d0): 2.2e-16·70/1e-6 ≈ 1.5e-8;
# the planar poses are set by Newton iterations converged to 1e-14 m
# (cablesim.robot._IK_TOLERANCE), which adds 1e-14/h = 1e-8. 1e-7 bounds the sum.
FD_STEP = 1e-6
FD_TOL = 1e-7
#: relative noise of the commands in the 1 s run
COMMAND_NOISE = 0.01


def _example(name: str) -> dict[str, Any]:
    return tomllib.loads((REPO / "robots" / f"{name}.toml").read_text())


def _variants() -> dict[str, dict[str, Any]]:
    """Description data for every drive and motion pattern the builder makes (an importer's
    path: plain data → RobotDescription → build_robot)."""
    out: dict[str, dict[str, Any]] = {}
    for path in EXAMPLES:
        out[path.stem] = tomllib.loads(path.read_text())
    # 1R2T elastic winch: the planar point robot with a bar platform and elastic cables
    planar = _example("planar_point4")
    planar.update(name="planar_elastic4", motion="1R2T")
    planar["platform"]["inertia"] = [0.01, 0.01, 0.02]
    planar["cables"] = {"model": "elastic", "stiffness": 2000.0, "t_min": 5.0, "t_max": 200.0}
    planar["drive"] = {"type": "winch", "radius": 0.02, "inertia": 1e-3, "friction": 1e-3}
    for k, c in enumerate(planar["cable"]):
        c["attachment"] = [[-0.1, -0.05], [0.1, -0.05], [0.1, 0.05], [-0.1, 0.05]][k]
    planar["home"]["orientation"] = 0.05
    planar.pop("visual")
    out["planar_elastic4"] = planar
    # 3R3T rigid pulleys without swivels, gear ratio and torque limit, rod model of cable inertia
    spatial = _example("spatial_winch8")
    spatial.update(name="spatial_rigid8")
    spatial["cables"]["model"] = "rigid"
    spatial["cables"]["density"] = 0.01  # [kg/m]: the rod model of the cables' inertia
    for c in spatial["cable"]:
        c.pop("pulley")
    spatial["home"]["orientation"] = [0.999, 0.02, -0.03, 0.01]
    spatial["home"]["position"] = [0.1, -0.2, 1.3]
    out["spatial_rigid8"] = spatial
    # 3R3T force-controlled, swivel pulleys
    force = copy.deepcopy(_example("spatial_winch8"))
    force.update(name="spatial_force8")
    force["cables"] = {"model": "rigid", "t_min": 10.0, "t_max": 500.0}
    force["drive"] = {"type": "force"}
    out["spatial_force8"] = force
    # 3R3T elastic winches over swivel pulleys, per-cable stiffness
    elastic = copy.deepcopy(_example("spatial_winch8"))
    elastic.update(name="spatial_elastic8")
    elastic["cables"] = {"model": "elastic", "stiffness": 5000.0, "t_min": 10.0, "t_max": 500.0}
    elastic["cable"][0]["stiffness"] = 8000.0
    elastic["home"]["position"] = [0.2, 0.1, 1.0]
    out["spatial_elastic8"] = elastic
    # 3T force-controlled and slack-capable pulleys: the suspended camera on the other drives
    camera = _example("skycam4")
    force_camera = copy.deepcopy(camera)
    force_camera.update(name="skycam_force4")
    force_camera["drive"] = {"type": "force"}
    out["skycam_force4"] = force_camera
    slack_camera = copy.deepcopy(camera)
    slack_camera.update(name="skycam_slack4")
    slack_camera["cables"]["model"] = "slack"
    slack_camera["home"]["position"] = [3.0, -2.0, 6.0]
    out["skycam_slack4"] = slack_camera
    return out


VARIANTS = _variants()


@pytest.fixture(scope="module", params=sorted(VARIANTS))
def built(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory) -> Any:
    desc = RobotDescription.model_validate(VARIANTS[request.param])
    out = tmp_path_factory.mktemp(request.param)
    result = build_robot(desc, out, source=f"{request.param} (test data)")
    return desc, result, Robot.load(result.robot_file)


def _net_force(robot: Robot) -> np.ndarray:
    mujoco.mj_forward(robot.model, robot.data)
    return robot.data.qfrc_smooth + robot.data.qfrc_constraint


def test_examples_validate() -> None:
    for path in EXAMPLES:
        desc = load_description(path)
        assert desc.name == path.stem


def test_loads_with_the_conventions(built: Any) -> None:
    desc, result, robot = built
    assert robot.drive == desc.drive_kind
    assert robot.task == desc.task
    assert robot.n_cables == desc.n_cables
    # the scene file loads too, and is what a name resolves to
    scene = Robot.load(result.scene_file)
    assert scene.n_cables == desc.n_cables


def test_home_is_an_equilibrium_within_the_limits(built: Any) -> None:
    desc, result, robot = built
    robot.reset("home")
    # MuJoCo's own balance at the keyframe, read back from the written file
    net = _net_force(robot)
    assert np.max(np.abs(net)) <= HOME_RESIDUAL_TOL
    assert np.max(np.abs(robot.data.qacc)) < 1e-3  # at rest: no DOF accelerates
    t_lo, t_hi = (np.array(v) for v in desc.tension_bounds())
    tensions = robot.cable_tensions()
    assert np.all(tensions >= t_lo - BOUND_TOL) and np.all(tensions <= t_hi + BOUND_TOL)
    # the tensions MuJoCo carries are the QP's (elastic: K·stretch; slack: the limit force)
    np.testing.assert_allclose(tensions, result.home.tensions, rtol=0, atol=1e-6)
    np.testing.assert_allclose(robot.task_position()[:2], desc.home.position[:2], atol=1e-12)


def test_steps_one_second_under_noisy_commands(built: Any) -> None:
    _, result, robot = built
    robot.reset("home")
    rng = np.random.default_rng(20261220)
    home = result.home.ctrl[robot._actuator_ids]
    steps = round(1.0 / robot.timestep)
    for _ in range(steps):
        robot.step(home * (1.0 + COMMAND_NOISE * rng.standard_normal(home.shape)))
    assert robot.warning_counts() == {}
    assert np.isfinite(robot.data.qpos).all()
    assert robot.time == pytest.approx(1.0)


def test_every_element_is_named(built: Any) -> None:
    _, _, robot = built
    model = robot.model
    kinds = {
        mujoco.mjtObj.mjOBJ_BODY: model.nbody,
        mujoco.mjtObj.mjOBJ_JOINT: model.njnt,
        mujoco.mjtObj.mjOBJ_GEOM: model.ngeom,
        mujoco.mjtObj.mjOBJ_SITE: model.nsite,
        mujoco.mjtObj.mjOBJ_TENDON: model.ntendon,
        mujoco.mjtObj.mjOBJ_ACTUATOR: model.nu,
        mujoco.mjtObj.mjOBJ_SENSOR: model.nsensor,
        mujoco.mjtObj.mjOBJ_KEY: model.nkey,
    }
    for kind, count in kinds.items():
        for i in range(1 if kind == mujoco.mjtObj.mjOBJ_BODY else 0, count):
            assert mujoco.mj_id2name(model, kind, i), f"unnamed {kind.name} {i}"


def _lengths(robot: Robot) -> np.ndarray:
    # the tendon length is the cable length plus a segment that does not move with the platform
    # (spool → anchor at fixed pay-out, or a swivel's upstream segment)
    return robot.data.ten_length[robot._tendon_ids].copy()


def _set_pose(robot: Robot, x: np.ndarray, quat: np.ndarray | None) -> None:
    if robot.task == "spatial":
        robot.set_task_state(x, orientation=quat)
    else:
        robot.set_task_state(x)


def _rotate(quat: np.ndarray, axis: int, angle: float) -> np.ndarray:
    """exp(angle·e_axis) ∘ quat: a rotation about a world axis (the frame of ω)."""
    rot = np.zeros(4)
    mujoco.mju_axisAngle2Quat(rot, np.eye(3)[axis], angle)
    out = np.zeros(4)
    mujoco.mju_mulQuat(out, rot, quat)
    return out


def test_structure_matrix_is_minus_jacobian_transpose(built: Any) -> None:
    desc, _, robot = built
    rng = np.random.default_rng(7)
    home = np.array(desc.home_position())
    for _ in range(5):
        robot.reset("home")
        if robot.task == "spatial":
            x = home + rng.uniform(-0.1, 0.1, 3)
            quat = _rotate(np.array(desc.home_quaternion()), int(rng.integers(3)), 0.1)
        else:
            n = robot.n_dof
            x = robot.task_position() + rng.uniform(-0.1, 0.1, n)
            quat = None
        _set_pose(robot, x, quat)
        W = robot.structure_matrix()
        np.testing.assert_allclose(W, fd_structure_matrix(robot, x, quat), rtol=0, atol=FD_TOL)


def fd_structure_matrix(robot: Robot, x: np.ndarray, quat: np.ndarray | None) -> np.ndarray:
    """−(dL/dx)ᵀ by central differences of the tendon lengths with step FD_STEP about the pose
    (x, quat), rotations about the world axes for spatial robots; shape (n, m)."""
    fd = np.empty((robot.n_cables, robot.n_dof))  # dL/dx, shape (m, n)
    for k in range(robot.n_dof):
        lengths = []
        for sign in (1.0, -1.0):
            if robot.task == "spatial" and k >= 3:
                assert quat is not None
                _set_pose(robot, x, _rotate(quat, k - 3, sign * FD_STEP))
            else:
                dx = np.zeros(len(x))
                dx[k] = sign * FD_STEP
                _set_pose(robot, x + dx, quat)
            lengths.append(_lengths(robot))
        fd[:, k] = (lengths[0] - lengths[1]) / (2 * FD_STEP)
    return -fd.T


def test_a_scenario_runs_a_description_file(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from cablesim.runner import run_scenario

    monkeypatch.setenv("CABLESIM_CACHE", str(tmp_path / "cache"))
    desc = load_description(REPO / "robots" / "planar_point4.toml")
    home = build_robot(desc).home
    scenario = tmp_path / "hold.toml"
    scenario.write_text(
        f"""duration = 0.2
[robot]
name = "{REPO / "robots" / "planar_point4.toml"}"
[physics]
timestep = 0.001
[control]
period = 0.001
[initial]
keyframe = "home"
[controller]
type = "open_loop"
command = {[float(u) for u in home.ctrl]}
"""
    )
    loaded = load_scenario(scenario)
    assert loaded.facts.n_cables == 4 and loaded.facts.task == "planar_translational"
    result = run_scenario(loaded, tmp_path / "out", quiet=True)
    assert result.exit_code == 0
    # a second load reuses the cached build
    assert load_scenario(scenario).robot_path == loaded.robot_path


def test_a_scenario_reports_the_description_problems(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from cablesim.scenario import ScenarioError

    monkeypatch.setenv("CABLESIM_CACHE", str(tmp_path / "cache"))
    text = (REPO / "robots" / "planar_point4.toml").read_text()
    (tmp_path / "bad_robot.toml").write_text(text.replace("mass = 2.0", "mass = 0.0"))
    scenario = tmp_path / "hold.toml"
    scenario.write_text(
        'duration = 0.2\n[robot]\nname = "bad_robot.toml"\n[controller]\ntype = "open_loop"\n'
        "command = [1.0, 1.0, 1.0, 1.0]\n"
    )
    with pytest.raises(ScenarioError) as err:
        load_scenario(scenario)
    lines = str(err.value).splitlines()
    mass_line = next(k for k, t in enumerate(text.splitlines(), 1) if "mass = 2.0" in t)
    assert f"bad_robot.toml:{mass_line}: platform.mass: " in "\n".join(lines)
    assert any(line.startswith(f"{scenario}:3: robot.name: ") for line in lines)
