"""A cable drive from outside cablesim, as docs/extending.md ("Adding a drive") describes it:
the worked example ``examples/viscoelastic_winch.py`` is loaded as ``--plugin`` loads it, a
robot file names the drive, the robot steps with it, its tension agrees with MuJoCo's own
passive forces on the spools, and a scenario with it runs in the compiled loop (the drive's own
kernel) with the Python loop's log."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import mujoco
import numpy as np
import pytest
from conftest import ASSETS, REPO, assert_same_logs

from cablesim import ModelError, Robot
from cablesim.drives import get_drive
from cablesim.plugins import load_plugin
from cablesim.recording import read_mcap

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


CABLESIM = [sys.executable, "-m", "cablesim.cli"]
#: a subprocess imports MuJoCo, numpy and numba and compiles the plug-in's loop [s]
CLI_TIMEOUT = 600.0


def _cli(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    return subprocess.run(
        [*CABLESIM, *args], capture_output=True, text=True, timeout=CLI_TIMEOUT, cwd=cwd, env=env
    )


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
    assert drive.input_kind == "motor_torque" and drive.tension_kernel is not None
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


#: compiled log against the Python loop's, every field [m, m/s, rad, N, N·m]: the two loops make
#: the same MuJoCo calls in the same order, and the open-loop command does not read the state,
#: so the physics is the same and only the kernels' own arithmetic differs (lengths, Jacobians
#: and the law summed in another order: ~1e-15 relative per operation on lengths of ~10 m and
#: tensions of ~100 N, i.e. ~1e-13). 1e-8 is the compiled-against-Python bound of the seed
#: scenarios (tests/test_compiled_runner.py, KINEMATIC_TOL) and still catches a law that misses
#: its dashpot (c·L̇ ≥ 0.1 N here) or a state one physics step late (~1e-5 m).
LOOPS_TOL = 1e-8
#: the open-loop winch torques [N·m]: the platform moves, so L̇ ≠ 0 and the dashpot acts
COMMAND = "[0.5, -0.3, 0.4, -0.6]"


def _scenario_file(folder: Path) -> Path:
    _robot_files(folder / "robot")
    scenario = folder / "s.toml"
    scenario.write_text(
        "\n".join(
            [
                "duration = 0.2",
                "[robot]",
                'name = "robot/scene.xml"',
                "[physics]",
                "timestep = 0.001",
                "[initial]",
                'keyframe = "home"',
                "[controller]",
                'type = "open_loop"',
                f"command = {COMMAND}",
            ]
        )
        + "\n"
    )
    return scenario


def test_plugin_drive_law_compiled_is_the_hand_computed_law(drive_loaded: None) -> None:
    """The example's compiled law on numbers worked by hand: T = K·max(0, L − L_s) + c·L̇."""
    tension_kernel = load_plugin(EXAMPLE).tension_kernel  # loaded once: the same module
    params = (
        np.array([1, 0]),  # cable 1 on tendon 1, cable 2 on tendon 0
        np.array([100.0, 200.0]),  # K [N/m]
        np.array([2.0, 3.0]),  # c [N·s/m]
        np.array([[0.0, 1.0], [0.0, 2.0]]),  # springlength (lower, upper) [m]
        np.array([1.5, 2.25]),  # L_t [m]
        np.array([0.1, -0.2]),  # L̇_t [m/s]
    )
    out = np.zeros(2)
    tension_kernel(None, params, out)
    # tendon 1: 200·(2.25 − 2) + 3·(−0.2) = 49.4 N; tendon 0: 100·(1.5 − 1) + 2·0.1 = 50.2 N
    np.testing.assert_allclose(out, [49.4, 50.2], rtol=1e-15, atol=0.0)
    params[4][0] = 0.5  # tendon 0 shorter than its spring length: only the dashpot, 2·0.1 N
    tension_kernel(None, params, out)
    np.testing.assert_allclose(out, [49.4, 0.2], rtol=1e-15, atol=0.0)


@pytest.mark.slow  # command-line processes and a loop compiled for the plug-in drive
def test_plugin_drive_runs_in_the_compiled_loop(tmp_path: Path) -> None:
    """``cablesim run … --plugin examples/viscoelastic_winch.py``: the compiled loop runs the
    drive's kernel (the summary says so), and its log is the Python loop's."""
    scenario = _scenario_file(tmp_path)
    logs = {}
    for engine in ("auto", "python"):
        out = tmp_path / engine
        proc = _cli(
            "run", str(scenario), "--plugin", str(EXAMPLE), "--engine", engine,
            "--out", str(out), cwd=tmp_path,
        )  # fmt: skip
        assert proc.returncode == 0, proc.stderr
        # the summary's row says which loop ran
        loop = re.search(r"control loop\W+(\w+)", proc.stdout)
        assert loop is not None, proc.stdout
        logs[engine] = (loop.group(1), read_mcap(next(out.glob("*.mcap"))))
    assert logs["auto"][0] == "compiled" and logs["python"][0] == "python"
    compiled, python = logs["auto"][1], logs["python"][1]
    assert compiled.metadata["control_loop"] == "compiled"
    assert_same_logs(compiled, python, {}, LOOPS_TOL)
    # the platform moved: the logged tensions carry the dashpot's share c·L̇
    assert np.abs(np.diff(python.fields["cable_length"], axis=0)).max() > 0.0


def test_a_plugin_drive_loop_never_reaches_the_kernel_cache(drive_loaded: None) -> None:
    """The plug-in drive's kind code is this process's: its loop, and every robot kernel in it
    that reads the drive's kind, is compiled in memory; a built-in drive's loop is the cached
    one."""
    from numba.core.caching import NullCache

    from cablesim.compiled import loop, robot_kernels
    from cablesim.compiled.dispatch import PLUGIN_KINDS, drive_kind, loop_for
    from cablesim.compiled.robot_kernels import drive_kernels
    from cablesim.compiled.trajectories import trajectory_kernel

    kind = drive_kind(*drive_kernels(get_drive("viscoelastic_winch")))
    assert kind >= PLUGIN_KINDS
    run_block = loop_for(0, trajectory_kernel, kind)
    assert run_block is not loop.run_block and isinstance(run_block._cache, NullCache)
    scope = run_block.py_func.__globals__
    for name in ("read_state", "step_period"):
        copy = scope[name]
        assert copy is not getattr(robot_kernels, name) and isinstance(copy._cache, NullCache)
    builtin = drive_kind(*drive_kernels(get_drive("elastic_winch")))
    assert builtin < PLUGIN_KINDS and loop_for(0, trajectory_kernel, builtin) is loop.run_block
    assert not isinstance(loop.run_block._cache, NullCache)


def test_a_subclass_that_changes_the_law_without_its_kernel_takes_the_python_loop() -> None:
    """A kernel counts only where the class that gives it defines the law (or is below it)."""
    from cablesim.compiled.robot_kernels import drive_kernels
    from cablesim.drives import Force

    class Capstan(Force):
        name = "capstan"

        def tension(self, model, data, binding, rates):  # type: ignore[no-untyped-def]
            return 0.9 * super().tension(model, data, binding, rates)

    class Relabelled(Force):
        name = "relabelled"  # the law unchanged: Force's kernel applies

    with pytest.raises(ValueError, match=r"Capstan.tension is newer than its tension_kernel"):
        drive_kernels(Capstan())
    tension, motor = drive_kernels(Relabelled())
    assert tension.__name__ == "force_tension" and motor.__name__ == "no_motor_state"


def test_extending_page_shows_this_example() -> None:
    page = (REPO / "docs" / "extending.md").read_text()
    assert "## Adding a drive" in page
    assert "--plugin examples/viscoelastic_winch.py" in page
    assert "tension_kernel" in page and "runs in the compiled loop" in page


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
        "    tension_kernel = None\n\n\n"
        "register_drive(Capstan)\n"
    )
    monkeypatch.syspath_prepend(str(site))
    drive = get_drive("capstan_force")
    assert drive.input_kind == "cable_tension" and drive.tension_kernel is None
