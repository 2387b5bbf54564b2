"""A cable drive from outside cablesim, as docs/extending.md ("Adding a drive") describes it:
the worked example ``examples/viscoelastic_winch.py`` is loaded as ``--plugin`` loads it, a
robot file names the drive, the robot steps with it, its tension agrees with MuJoCo's own
passive forces on the spools, and a scenario with it runs in the Python loop and says why."""

from __future__ import annotations

import shutil
from pathlib import Path

import mujoco
import numpy as np
import pytest
from conftest import ASSETS, REPO

from cablesim import ModelError, Robot
from cablesim.drives import get_drive
from cablesim.plugins import load_plugin
from cablesim.recording import read_mcap
from cablesim.runner import run_scenario
from cablesim.scenario import load_scenario

EXAMPLE = REPO / "examples" / "viscoelastic_winch.py"
#: tendon damping of the test robot's cables [N·s/m]: the dashpot's force c·L̇ is then of the
#: order of the spring's at the winch rates set below
DAMPING = 200.0
#: relative to 1 + |T| [N]: the spring's force by two routes from the same MuJoCo arrays (its
#: generalised force on the spool divided by the tendon's Jacobian entry −1 there): ~1e-15 per
#: operation
FORCE_RTOL = 1e-10
#: step of the central difference of the tendon lengths [s]: its truncation error h²/6·L⃛ is
#: ~1e-12 m/s at these rates, its rounding ε·L_t/h ≈ 2.2e-16·30 m/1e-5 s ≈ 7e-10 m/s
FD_STEP = 1e-5
#: the dashpot's share c·L̇ [N] from that difference: c = 200 N·s/m times 7e-10 m/s ≈ 1.4e-7 N
DASHPOT_TOL = 1e-6


@pytest.fixture(scope="module")
def drive_loaded() -> None:
    load_plugin(EXAMPLE)


def _robot_files(folder: Path) -> Path:
    """planar_elastic with the drive renamed and tendon damping on its cables, written to
    ``folder``; returns the scene file."""
    folder.mkdir(parents=True, exist_ok=True)
    source = ASSETS / "planar_elastic"
    text = (source / "planar_elastic.xml").read_text()
    text = text.replace('data="elastic_winch"', 'data="viscoelastic_winch"')
    text = text.replace(
        '<tendon stiffness="100" damping="0"', f'<tendon stiffness="100" damping="{DAMPING}"'
    )
    assert "viscoelastic_winch" in text and f'damping="{DAMPING}"' in text
    (folder / "planar_elastic.xml").write_text(text)
    shutil.copy(source / "scene.xml", folder / "scene.xml")
    return folder / "scene.xml"


def _reference_tension(robot: Robot) -> np.ndarray:
    """T [N] from MuJoCo's spring force on each spool slide (the tendon's spring acts there as
    −J·T_spring, J the tendon's Jacobian entry on the slide) plus c·L̇ with L̇ a central
    difference of MuJoCo's tendon lengths along the current velocity."""
    model, data = robot.model, robot.data
    dense = np.zeros((model.ntendon, model.nv))
    mujoco.mju_sparse2dense(
        dense, data.ten_J, model.ten_J_rownnz, model.ten_J_rowadr, model.ten_J_colind
    )
    ids = [model.tendon(name).id for name in robot.cable_names]
    work = mujoco.MjData(model)
    lengths = []
    for sign in (1.0, -1.0):
        work.qpos[:] = data.qpos
        mujoco.mj_integratePos(model, work.qpos, data.qvel, sign * FD_STEP)
        mujoco.mj_fwdPosition(model, work)
        lengths.append(work.ten_length[ids].copy())
    rate = (lengths[0] - lengths[1]) / (2.0 * FD_STEP)
    spring = np.empty(robot.n_cables)
    for i, tendon in enumerate(ids):
        dof = int(model.joint(f"winch_{i + 1}").dofadr[0])
        spring[i] = -data.qfrc_spring[dof] / dense[tendon, dof]
    return spring + model.tendon_damping[ids] * rate


def _check(robot: Robot) -> None:
    got, want = robot.cable_tensions(), _reference_tension(robot)
    assert np.all(np.abs(got - want) <= FORCE_RTOL * (1.0 + np.abs(want)) + DASHPOT_TOL), (
        got,
        want,
    )


def test_plugin_drive_registers_by_name(drive_loaded: None) -> None:
    drive = get_drive("viscoelastic_winch")
    assert drive.input_kind == "motor_torque" and drive.kernel_code is None
    load_plugin(EXAMPLE)  # loading it again does nothing
    assert get_drive("viscoelastic_winch") is drive


def test_plugin_drive_tension_is_mujocos_passive_force(drive_loaded: None, tmp_path: Path) -> None:
    robot = Robot.load(_robot_files(tmp_path / "robot"))
    assert robot.drive == "viscoelastic_winch"
    robot.set_winch_velocities(np.array([0.02, -0.01, 0.015, -0.02]))  # [rad/s]
    _check(robot)
    # the dashpot's share is felt: without it the tension is the spring's alone
    model, data, ids = robot.model, robot.data, robot._binding.tendons
    spring = model.tendon_stiffness[ids] * np.maximum(
        data.ten_length[ids] - model.tendon_lengthspring[ids, 1], 0.0
    )
    assert np.abs(robot.cable_tensions() - spring).min() > 0.1  # [N]
    # stepping the Python robot: the platform moves too
    robot.step(np.zeros(robot.n_cables), 20)
    assert np.abs(robot.task_velocity()).max() > 0.0
    _check(robot)


def test_plugin_drive_checks_its_mjcf(drive_loaded: None, tmp_path: Path) -> None:
    scene = _robot_files(tmp_path / "robot")
    xml = scene.parent / "planar_elastic.xml"
    xml.write_text(xml.read_text().replace(f'damping="{DAMPING}"', 'damping="0"'))
    with pytest.raises(ModelError, match="needs tendon damping > 0 N·s/m; cable_1 has 0"):
        Robot.load(scene)


def test_plugin_drive_runs_in_the_python_loop(drive_loaded: None, tmp_path: Path) -> None:
    _robot_files(tmp_path / "robot")
    scenario = tmp_path / "s.toml"
    scenario.write_text(
        "\n".join(
            [
                "duration = 0.05",
                "[robot]",
                'name = "robot/scene.xml"',
                "[physics]",
                "timestep = 0.001",
                "[initial]",
                'keyframe = "home"',
                "[controller]",
                'type = "open_loop"',
                "command = [0.0, 0.0, 0.0, 0.0]",
            ]
        )
        + "\n"
    )
    result = run_scenario(load_scenario(scenario), tmp_path, quiet=True)
    assert result.status == "completed"
    assert "no compiled kernel for the viscoelastic_winch drive" in result.summary["engine"]
    log = read_mcap(result.path)
    assert log.fields["tension"].shape[1] == 4 and np.isfinite(log.fields["tension"]).all()


def test_extending_page_shows_this_example() -> None:
    page = (REPO / "docs" / "extending.md").read_text()
    assert "## Adding a drive" in page
    assert "--plugin examples/viscoelastic_winch.py" in page
    assert "no compiled kernel for the viscoelastic_winch drive" in page


def test_drive_from_an_installed_package(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """A package that declares ``[project.entry-points."cablesim.drives"]`` adds its drive
    without --plugin (a real distribution on sys.path, found by importlib.metadata)."""
    site = tmp_path / "site"
    info = site / "cable_drives-0.1.dist-info"
    info.mkdir(parents=True)
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: cable-drives\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text("[cablesim.drives]\ncapstan = cable_drives\n")
    (site / "cable_drives.py").write_text(
        "from cablesim.drives import Force, register_drive\n\n\n"
        "class Capstan(Force):\n"
        '    name = "capstan_force"\n'
        "    kernel_code = None\n\n\n"
        "register_drive(Capstan)\n"
    )
    monkeypatch.syspath_prepend(str(site))
    drive = get_drive("capstan_force")
    assert drive.input_kind == "cable_tension" and drive.kernel_code is None
