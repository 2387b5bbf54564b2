"""A cable drive from outside cablesim, as docs/extending.md ("Adding a drive") describes it:
the worked example ``examples/linear_viscoelastic_winch.py`` is loaded as ``--plugin`` loads
it, a robot file names the drive, the robot steps with it, its tension (Python and compiled)
agrees with MuJoCo's own passive forces on the spools, pushing included, and a scenario with it
runs in the compiled loop (the drive's own kernel) with the Python loop's log."""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from conftest import ASSETS, REPO, assert_same_logs, spool_cable_force

from cablesim import ModelError, Robot
from cablesim.drives import get_drive
from cablesim.drives.elastic_winch import tension_law as cable_tension_law
from cablesim.plugins import load_plugin
from cablesim.recording import read_mcap

EXAMPLE = REPO / "examples" / "linear_viscoelastic_winch.py"
NAME = "linear_viscoelastic_winch"
#: tendon damping of the test robot's cables [N·s/m]: the damper's force c·L̇ is then of the
#: order of the spring's at the rates set below
DAMPING = 200.0
#: relative to 1 + |T| [N]: the law against MuJoCo's spring and damper forces on the spool,
#: read from the same MuJoCo arrays (a force divided by the tendon's Jacobian entry −1 there):
#: ~1e-15 per operation over a few operations
FORCE_RTOL = 1e-10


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


def _robot_files(folder: Path, damping: float = DAMPING) -> Path:
    """planar_elastic with the drive renamed, one spring length per cable (no dead band) and
    tendon damping ``damping`` [N·s/m] on its cables, written to ``folder``; returns the scene
    file."""
    folder.mkdir(parents=True, exist_ok=True)
    source = ASSETS / "planar_elastic"
    text = (source / "planar_elastic.xml").read_text()
    text = text.replace('data="elastic_winch"', f'data="{NAME}"')
    text = text.replace(
        '<tendon stiffness="100" damping="0"', f'<tendon stiffness="100" damping="{damping}"'
    )
    text, cables = re.subn(r'springlength="0 ([^"]+)"', r'springlength="\1"', text)
    assert cables == 4 and NAME in text and f'damping="{damping}"' in text
    (folder / "planar_elastic.xml").write_text(text)
    shutil.copy(source / "scene.xml", folder / "scene.xml")
    return folder / "scene.xml"


def _tensions(robot: Robot, rp: Any) -> tuple[np.ndarray, np.ndarray]:
    """The drive's tension [N] at the robot's state: the Python robot's, and the compiled
    loop's (its kernel reached through the loop's dispatch on the drive's kind code, on the
    robot's kernel parameters ``rp``, :func:`cablesim.compiled.robot_kernels.robot_params`)."""
    from cablesim.compiled.robot_kernels import update_tensions

    update_tensions(rp, int(rp.drive))
    return robot.cable_tensions(), rp.tension_now.copy()


def _check(robot: Robot, rp: Any) -> np.ndarray:
    """Both tensions against MuJoCo's force; returns MuJoCo's [N]."""
    want = spool_cable_force(robot)
    for got in _tensions(robot, rp):
        assert np.all(np.abs(got - want) <= FORCE_RTOL * (1.0 + np.abs(want))), (got, want)
    return want


def test_plugin_drive_registers_by_name(drive_loaded: None) -> None:
    drive = get_drive(NAME)
    assert drive.input_kind == "motor_torque" and drive.tension_kernel is not None
    assert not drive.can_go_slack  # it pushes instead: the diagnostics count pushing
    load_plugin(EXAMPLE)  # loading it again does nothing
    assert get_drive(NAME) is drive


#: random states below: pay-outs around the taut length [m] (K = 100 N/m: ±5 N of spring) and
#: spool and platform rates [m/s, rad/s] (c = 200 N·s/m: tens of N of damper)
STRETCH, SPOOL_RATE, PLATFORM_RATE = 0.05, 0.1, 0.05
STATES = 50


def test_plugin_drive_tension_is_mujocos_force_at_random_states(
    drive_loaded: None, tmp_path: Path
) -> None:
    """MuJoCo's force with a single spring length is K·(L − L_s) + c·L̇, both signs of each
    term: cables shorter than L_s, damper pulling and pushing, pushing cables (T < 0)."""
    from cablesim.compiled.robot_kernels import robot_params

    robot = Robot.load(_robot_files(tmp_path / "robot"))
    assert robot.drive == NAME
    rp = robot_params(robot)  # views of MuJoCo's arrays: they follow every state set below
    model, data, ids = robot.model, robot.data, robot._binding.tendons
    spools = [int(model.joint(f"winch_{i}").dofadr[0]) for i in range(1, robot.n_cables + 1)]
    rng = np.random.default_rng(4)
    taut = robot.cable_lengths()
    seen = {"short": 0, "damper_pulls": 0, "damper_pushes": 0, "pushing": 0, "far": 0}
    for _ in range(STATES):
        robot.set_rest_lengths(taut + rng.uniform(-STRETCH, STRETCH, robot.n_cables))
        data.qvel[:3] = rng.uniform(-PLATFORM_RATE, PLATFORM_RATE, 3)
        data.qvel[spools] = rng.uniform(-SPOOL_RATE, SPOOL_RATE, robot.n_cables)
        robot.forward()
        want = _check(robot, rp)
        stretch = data.ten_length[ids] - model.tendon_lengthspring[ids, 1]
        seen["short"] += int((stretch < 0.0).sum())
        seen["damper_pulls"] += int((data.ten_velocity[ids] > 0.0).sum())
        seen["damper_pushes"] += int((data.ten_velocity[ids] < 0.0).sum())
        seen["pushing"] += int((want < 0.0).sum())
        # not MuJoCo's pull-only cable (the elastic_winch drive) at these states
        cable = cable_tension_law(
            model.tendon_stiffness[ids], DAMPING, data.ten_length[ids],
            model.tendon_lengthspring[ids, 1], data.ten_velocity[ids],
        )  # fmt: skip
        seen["far"] += int((np.abs(cable - want) > 1.0).sum())  # [N]
    assert min(seen.values()) >= 10, seen
    # stepping the Python robot: the platform moves, and the tension is still MuJoCo's
    robot.set_rest_lengths(taut)
    robot.step(np.zeros(robot.n_cables), 20)
    assert np.abs(robot.task_velocity()).max() > 0.0
    _check(robot, rp)


def test_plugin_drive_checks_its_mjcf(drive_loaded: None, tmp_path: Path) -> None:
    with pytest.raises(ModelError, match=r"cable_1: .*needs tendon damping > 0 N·s/m, got 0"):
        Robot.load(_robot_files(tmp_path / "undamped", damping=0.0))
    scene = _robot_files(tmp_path / "dead_band")
    xml = scene.parent / "planar_elastic.xml"
    xml.write_text(xml.read_text().replace('springlength="', 'springlength="0 '))
    fix = r'cable_1: springlength="0 14.8\d*" is a dead band .*needs one spring length, '
    with pytest.raises(ModelError, match=fix + r'springlength="14.8\d*"'):
        Robot.load(scene)


#: compiled log against the Python loop's, every field [m, m/s, rad, N, N·m]: the two loops make
#: the same MuJoCo calls in the same order, and the open-loop command does not read the state,
#: so the physics is the same and only the kernels' own arithmetic differs (lengths, Jacobians
#: and the law summed in another order: ~1e-15 relative per operation on lengths of ~10 m and
#: tensions of ~100 N, i.e. ~1e-13). 1e-8 is the compiled-against-Python bound of the seed
#: scenarios (tests/test_compiled_runner.py, KINEMATIC_TOL) and still catches a law that misses
#: its damper (c·L̇ ≥ 0.1 N here) or a state one physics step late (~1e-5 m).
LOOPS_TOL = 1e-8
#: the open-loop winch torques [N·m]: the platform moves, so L̇ ≠ 0 and the damper acts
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
    """The example's compiled law on numbers worked by hand: T = K·(L − L_s) + c·L̇."""
    tension_kernel = load_plugin(EXAMPLE).tension_kernel  # loaded once: the same module
    params = (
        np.array([1, 0]),  # cable 1 on tendon 1, cable 2 on tendon 0
        np.array([100.0, 200.0]),  # K [N/m]
        np.array([2.0, 3.0]),  # c [N·s/m]
        np.array([[1.0, 1.0], [2.0, 2.0]]),  # springlength (one value: both ends) [m]
        np.array([1.5, 2.25]),  # L_t [m]
        np.array([0.1, -0.2]),  # L̇_t [m/s]
    )
    out = np.zeros(2)
    tension_kernel(None, params, out)
    # tendon 1: 200·(2.25 − 2) + 3·(−0.2) = 49.4 N; tendon 0: 100·(1.5 − 1) + 2·0.1 = 50.2 N
    np.testing.assert_allclose(out, [49.4, 50.2], rtol=1e-15, atol=0.0)
    params[4][0] = 0.5  # tendon 0 shorter than its spring length: it pushes
    tension_kernel(None, params, out)
    # 100·(0.5 − 1) + 2·0.1 = −49.8 N
    np.testing.assert_allclose(out, [49.4, -49.8], rtol=1e-15, atol=0.0)


@pytest.mark.slow  # command-line processes and a loop compiled for the plug-in drive
def test_plugin_drive_runs_in_the_compiled_loop(tmp_path: Path) -> None:
    """``cablesim run … --plugin examples/linear_viscoelastic_winch.py``: the compiled loop runs the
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
    # the platform moved: the logged tensions carry the damper's share c·L̇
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

    kind = drive_kind(*drive_kernels(get_drive(NAME)))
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
    """The page's section names the file, and its listing is the file below its docstring."""
    page = (REPO / "docs" / "extending.md").read_text()
    section = page[page.index("## Adding a drive") :]
    section = section[: section.index("\n## ", 1)]
    assert "--plugin examples/linear_viscoelastic_winch.py" in section
    assert "tension_kernel" in section and "runs in the compiled loop" in section
    listing = re.search(r"below its module docstring:\n\n```python\n(.*?)```", section, re.S)
    assert listing is not None, "the section's listing of the file"
    source = EXAMPLE.read_text()
    docstring_end = source.index('"""\n', 3) + len('"""\n')
    assert listing.group(1) == source[docstring_end:].lstrip("\n")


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
