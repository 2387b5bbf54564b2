"""The generic analytic plant (cablesim.analytic.generic) against independent references, and the
clear errors for robots a controller cannot drive.

References: the papers' own models (paper 000's planar elastic-winch robot, paper 002's spatial
force-controlled robot without the cable rods), which share no code with the generic plant, and
MuJoCo on a robot with an anisotropic, rotated platform inertia that no paper's model describes.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import mujoco
import numpy as np
import pytest

from cablesim.analytic.generic import GenericPlatformModel
from cablesim.analytic.generic import analytic_plant as generic_plant
from cablesim.cli import main as cli_main
from cablesim.control.computed_torque import ComputedTorque
from cablesim.control.decentralized_pd import DecentralizedPD
from cablesim.plants import analytic_plant
from cablesim.runner import prepare_run, run_scenario
from cablesim.scenario import ScenarioError, load_scenario

REPO = Path(__file__).resolve().parents[1]
SCENARIOS = REPO / "scenarios"
ASSETS = Path(__file__).resolve().parent / "assets"

# Two independent models of one ODE, each integrated by DOP853 at rtol 1e-11, atol 1e-12
# (cablesim.analytic.base: ~1e-10 m of global error over a few seconds): 1e-9 m, 1e-9 rad.
MODEL_POSITION_TOL = 1e-9
# Their tensions: the elastic ones are K (L − L2) with K = 100 N/m, 1e-9 m of length is 1e-7 N.
MODEL_TENSION_TOL = 1e-6
# MuJoCo (RK4, 1 ms) against an analytic model of massless cables: the foundation bound
# (tests/test_compare_scenarios.py).
MUJOCO_POSITION_TOL = 1e-6
HORIZON = 0.3  # [s]: leaves the initial state within tens of periods, keeps the test short


def _drive_both(scenario_path: Path, horizon: float = HORIZON) -> tuple[dict, GenericPlatformModel]:
    """Run the scenario's controller on MuJoCo and feed each command to the paper's model and to
    the generic plant; the largest deviations between the two models."""
    scenario = load_scenario(scenario_path)
    robot, state, trajectory, controller = prepare_run(scenario)
    generic, paper = generic_plant(robot), analytic_plant(robot)
    assert not isinstance(paper, GenericPlatformModel)
    controller.reset(state)
    dev = {"position": 0.0, "orientation": 0.0, "tension": 0.0, "motor_angle": 0.0}
    for k in range(round(horizon / scenario.period)):
        t = k * scenario.period
        ref = trajectory.evaluate(t) if trajectory is not None else None
        out = controller.compute(t, state, ref)
        u = np.asarray(out.command, dtype=float)
        robot.step(u, nstep=scenario.steps_per_period)
        generic.advance(u, scenario.period)
        paper.advance(u, scenario.period)
        state = robot.state()
        a, b = generic.state(), paper.state()
        for key in dev:
            x, y = getattr(a, key), getattr(b, key)
            if np.size(x) and np.size(y):
                dev[key] = max(dev[key], float(np.max(np.abs(x - y))))
    return dev, generic


def test_generic_plant_is_paper_000s_model_on_the_planar_elastic_robot() -> None:
    """Elastic winches and a planar (x, y, φ) platform: the generic plant against paper 000's
    equations (cablesim.analytic.khosravi2011) under the cable-space PD's commands."""
    dev, generic = _drive_both(SCENARIOS / "khosravi2011_setpoint.toml")
    assert generic.params.drive == "elastic_winch" and generic.task == "planar"
    assert dev["position"] <= MODEL_POSITION_TOL
    assert dev["orientation"] <= MODEL_POSITION_TOL
    assert dev["tension"] <= MODEL_TENSION_TOL
    assert dev["motor_angle"] <= MODEL_POSITION_TOL / 0.1  # L2 − L0 = r q, r = 0.1 m


def test_generic_plant_is_paper_002s_model_without_cable_rods(tmp_path: Path) -> None:
    """Force-controlled cables on a spatial platform: the generic plant against paper 002's
    Newton–Euler model (cablesim.analytic.kntu) with massless cables, under the decentralised
    PD's commands on the LSPB."""
    text = (SCENARIOS / "kntu_lspb_qp.toml").read_text(encoding="utf-8")
    text = text.replace("cable_inertia = true", "cable_inertia = false")
    path = tmp_path / "kntu_massless.toml"
    path.write_text(text, encoding="utf-8")
    dev, generic = _drive_both(path)
    assert generic.params.drive == "force" and generic.task == "spatial"
    assert dev["position"] <= MODEL_POSITION_TOL
    assert dev["orientation"] <= MODEL_POSITION_TOL


ANISOTROPIC = """\
# An open-loop spin of box_spatial with an anisotropic platform, its principal axes turned
duration = 0.5
[robot]
name = "box_aniso.xml"
[physics]
timestep = 0.001
integrator = "RK4"
[control]
period = 0.001
[initial]
keyframe = "home"
[controller]
type = "open_loop"
command = [90.0, 50.0, 90.0, 50.0, 40.0, 70.0, 40.0, 70.0]  # [N]: unbalanced, it turns
"""


def test_generic_plant_agrees_with_mujoco_on_an_anisotropic_turning_platform(
    tmp_path: Path,
) -> None:
    """A platform with a full inertia tensor (principal moments 0.03, 0.05, 0.07 kg·m² about
    axes turned off the body's) and its centre of mass off the origin, turning under unbalanced
    tensions: the generic plant's gyroscopic and offset terms against MuJoCo."""
    xml = (ASSETS / "box_spatial" / "box_spatial.xml").read_text(encoding="utf-8")
    old = '<inertial pos="0 0 0" mass="8" diaginertia="0.06 0.06 0.06"/>'
    assert old in xml
    xml = xml.replace(
        old,
        '<inertial pos="0.01 -0.02 0.005" quat="0.9 0.3 0.2 0.1" mass="8" '
        'diaginertia="0.03 0.05 0.07"/>',
    )
    (tmp_path / "box_aniso.xml").write_text(xml, encoding="utf-8")
    (tmp_path / "spin.toml").write_text(ANISOTROPIC, encoding="utf-8")
    result = run_scenario(tmp_path / "spin.toml", tmp_path / "out", quiet=True, compare=True)
    assert result.status == "completed", result.message
    dev = result.comparison
    assert dev is not None, result.summary.get("comparison")
    assert dev["position"] <= MUJOCO_POSITION_TOL
    assert dev["orientation"] <= MUJOCO_POSITION_TOL
    # it does turn (by 0.2 s, well beyond the bound): the comparison is not of a resting platform
    scenario = load_scenario(tmp_path / "spin.toml")
    robot, *_ = prepare_run(scenario)
    robot.step(np.array([90.0, 50.0, 90.0, 50.0, 40.0, 70.0, 40.0, 70.0]), nstep=200)
    assert float(np.linalg.norm(robot.state().angular_velocity)) > 0.1


#: armature of box_spatial's free joint below, per DOF (MuJoCo adds it to the diagonal of the
#: joint-space inertia): [kg] on the world-frame translations, against the platform's 8 kg, and
#: [kg·m²] on the body-frame rotations, anisotropic, against its 0.06 kg·m²
ARMATURE = np.array([0.4, 0.8, 1.2, 0.01, 0.03, 0.06])
#: the open-loop tensions [N] of the spin above: unbalanced, the platform turns and drifts
SPIN = np.array([90.0, 50.0, 90.0, 50.0, 40.0, 70.0, 40.0, 70.0])


def test_generic_plant_agrees_with_mujoco_with_joint_armature(tmp_path: Path) -> None:
    """Armature on the platform's free joint, other on each DOF (set on the compiled model, as
    an XML free joint takes one value for all six): the generic plant, scipy and compiled,
    against MuJoCo under unbalanced tensions, within the foundation bound; without the armature
    the plant misses MuJoCo by far more."""
    from dataclasses import replace

    from cablesim import Robot
    from cablesim.analytic.generic import params_from_robot
    from cablesim.compiled.plants import compiled_plant

    robot = Robot.load(ASSETS / "box_spatial" / "box_spatial.xml")
    dof = int(robot.model.joint("platform_free").dofadr[0])
    robot.model.dof_armature[dof : dof + 6] = ARMATURE
    # the compiler's constants that hold the armature (dof_M0 of a simple body), as the XML
    # compiler would have set them
    mujoco.mj_setConst(robot.model, robot.data)
    robot.reset()
    robot.set_command(SPIN)
    robot.forward()
    plant = generic_plant(robot)
    np.testing.assert_array_equal(plant.params.armature, ARMATURE)
    twin = compiled_plant(plant)
    assert twin is not None
    bare = GenericPlatformModel(replace(params_from_robot(robot), armature=np.zeros(6)))
    bare.set_state(plant.y[:3], plant.y[3:7], np.zeros(3), np.zeros(3), command=SPIN)
    period, steps = 0.001, 1
    worst = {"plant": 0.0, "twin": 0.0, "bare": 0.0}
    for _ in range(round(HORIZON / period)):
        robot.step(SPIN, nstep=steps)
        state = robot.state()
        for key, model in (("plant", plant), ("twin", twin), ("bare", bare)):
            model.advance(SPIN, period)
            other = model.state()
            err = max(
                float(np.max(np.abs(other.position - state.position))),
                float(np.max(np.abs(other.orientation - state.orientation))),
            )
            worst[key] = max(worst[key], err)
    assert worst["plant"] <= MUJOCO_POSITION_TOL, worst
    assert worst["twin"] <= MUJOCO_POSITION_TOL, worst
    assert worst["bare"] > 1e3 * MUJOCO_POSITION_TOL, worst  # the armature is felt
    assert float(np.linalg.norm(robot.state().angular_velocity)) > 0.1  # it turns


def test_compare_refuses_massive_cables_with_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A robot that simulates its cables' mass (paper 002's asset under another name, so no
    paper's model claims it: its cable density turns the rod model on) has no generic plant,
    which is massless cables by definition: ``--compare`` exits 2 before the run with
    ``FILE:LINE: robot: ...`` saying why and what to do, no traceback."""
    folder = tmp_path / "massive"
    folder.mkdir()
    for name in ("scene.xml", "kntu_cdrpm.xml"):
        text = (REPO / "assets" / "kntu_cdrpm" / name).read_text(encoding="utf-8")
        (folder / name).write_text(text, encoding="utf-8")
    scenario = (SCENARIOS / "kntu_freefall.toml").read_text(encoding="utf-8")
    assert 'name = "kntu_cdrpm"' in scenario and "cable_inertia = true" in scenario
    path = tmp_path / "freefall.toml"
    path.write_text(scenario.replace('"kntu_cdrpm"', '"massive/scene.xml"'), encoding="utf-8")
    # the command in process: an exception that escaped it would fail the test here
    assert cli_main(["run", str(path), "--compare", "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert f"{path}:" in err and ": robot: " in err, err
    assert "massless cables" in err and "cable_inertia = false" in err


# ------------------------------------------------------------------ robots a law cannot drive
def _strip_cables(xml: str, cables: list[int]) -> str:
    """The MJCF without the lines that name the given cables' sites, tendons and actuators."""
    names = [f'{kind}_{i}"' for i in cables for kind in ("anchor", "attachment", "cable", "winch")]
    return "\n".join(line for line in xml.splitlines() if not any(n in line for n in names))


def _scenario_for(tmp_path: Path, asset: str, scenario: str, xml: str) -> Path:
    (tmp_path / f"{asset}.xml").write_text(xml, encoding="utf-8")
    text = (ASSETS / asset / f"{scenario}.toml").read_text(encoding="utf-8")
    path = tmp_path / f"{scenario}.toml"
    path.write_text(text, encoding="utf-8")
    return path


def test_computed_torque_refuses_two_cables_at_controller_type(tmp_path: Path) -> None:
    xml = (ASSETS / "tri_point" / "tri_point.xml").read_text(encoding="utf-8")
    xml = _strip_cables(xml, [3]).replace("0.8 0.8 0.8", "0.8 0.8")
    path = _scenario_for(tmp_path, "tri_point", "line", xml)
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    (issue,) = info.value.issues
    assert issue.path == "controller.type"
    assert "at least 3 cables" in issue.reason and "has 2" in issue.reason
    assert str(issue).startswith(f"{path}:{issue.line}: controller.type: ")


def test_decentralized_pd_refuses_five_cables_at_controller_type(tmp_path: Path) -> None:
    """Six platform degrees of freedom need a structure matrix of rank 6: five cables cannot."""
    xml = (ASSETS / "box_spatial" / "box_spatial.xml").read_text(encoding="utf-8")
    path = _scenario_for(tmp_path, "box_spatial", "line", _strip_cables(xml, [6, 7, 8]))
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    (issue,) = info.value.issues
    assert issue.path == "controller.type"
    assert "at least 6 cables" in issue.reason and "has 5" in issue.reason


def test_a_platform_the_model_does_not_describe_exits_2(tmp_path: Path) -> None:
    """decentralized_pd's platform model is one rigid body: a massive body swinging on the
    platform is refused before the run, exit 2, ``FILE:LINE: controller: ...``, no traceback."""
    xml = (ASSETS / "box_spatial" / "box_spatial.xml").read_text(encoding="utf-8")
    anchor = '      <site name="platform_center"'
    assert xml.count(anchor) == 1
    xml = xml.replace(
        anchor,
        '      <body name="pendulum" pos="0 0 -0.05">\n'
        '        <joint name="swing" type="hinge" axis="1 0 0"/>\n'
        '        <inertial pos="0 0 -0.05" mass="0.5" diaginertia="1e-3 1e-3 1e-3"/>\n'
        "      </body>\n" + anchor,
    )
    path = _scenario_for(tmp_path, "box_spatial", "line", xml)
    proc = subprocess.run(
        [sys.executable, "-m", "cablesim.cli", "run", str(path), "--out", str(tmp_path / "o")],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert proc.returncode == 2, (proc.stdout, proc.stderr)
    assert "Traceback" not in proc.stderr
    assert f"{path}:" in proc.stderr and ": controller: decentralized_pd:" in proc.stderr
    assert "moves against the platform" in proc.stderr


def test_fits_names_the_reason() -> None:
    """The fits class methods the registry can ask (drive, task, cables)."""
    from types import SimpleNamespace as Facts

    from cablesim.control.cable_space_pd import CableSpacePD

    assert (
        ComputedTorque.fits(Facts(drive="rigid_pulley", task="planar_translational", n_cables=3))
        is None
    )
    assert "force (spatial)" in ComputedTorque.fits(
        Facts(drive="force", task="spatial", n_cables=8)
    )
    assert DecentralizedPD.fits(Facts(drive="force", task="spatial", n_cables=8)) is None
    assert DecentralizedPD.fits(Facts(drive="force", task="spatial", n_cables=6)) is None
    assert "at least 6" in DecentralizedPD.fits(Facts(drive="force", task="spatial", n_cables=5))
    assert "elastic_winch" in DecentralizedPD.fits(
        Facts(drive="elastic_winch", task="planar", n_cables=4)
    )
    assert "at least 4" in ComputedTorque.fits(
        Facts(drive="rigid_pulley", task="planar", n_cables=3)
    )
    assert CableSpacePD.fits(Facts(drive="elastic_winch", task="planar", n_cables=4)) is None
    assert "planar" in CableSpacePD.fits(Facts(drive="elastic_winch", task="spatial", n_cables=8))
