"""Inputs that used to run to a plausible summary or a traceback are clear errors now.

Each test writes the exact input that went wrong (a shipped scenario or robot with one change),
runs the real command line as a subprocess and checks the exit code, the ``FILE:LINE: field``
message at the line where the field is written, and that no traceback is printed.
"""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
SCENARIOS = REPO / "scenarios"
ASSETS = REPO / "assets"
CABLESIM = [sys.executable, "-m", "cablesim.cli"]
EXIT_BAD_INPUT = 2


def cli(*args: str, cwd: Path = REPO) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [*CABLESIM, *args], capture_output=True, text=True, timeout=300, cwd=cwd, check=False
    )


def edited(source: Path, replacements: list[tuple[str, str]]) -> str:
    """``source``'s text with each (old, new) replaced once; every old text must be there."""
    text = source.read_text()
    for old, new in replacements:
        assert text.count(old) >= 1, f"{source.name} no longer contains {old!r}"
        text = text.replace(old, new, 1)
    return text


def line_of(text: str, pattern: str) -> int:
    """1-based line of the first line of ``text`` matching the regular expression ``pattern``."""
    for k, line in enumerate(text.splitlines(), start=1):
        if re.search(pattern, line):
            return k
    raise AssertionError(f"no line matches {pattern!r}")


def assert_bad_input(proc: subprocess.CompletedProcess[str], where: str) -> None:
    assert proc.returncode == EXIT_BAD_INPUT, (proc.returncode, proc.stdout, proc.stderr)
    assert "Traceback" not in proc.stderr + proc.stdout, proc.stderr
    assert where in proc.stderr, proc.stderr


# ------------------------------------------------------------- fields that do not apply
def test_orientation_on_a_robot_that_cannot_rotate_is_an_error(tmp_path: Path) -> None:
    """cddr_scara is planar_translational: a yaw reference used to be accepted and the summary
    then reported a "max orientation error" of 0.5 rad."""
    text = edited(
        SCENARIOS / "trevisani2006_step.toml",
        [("end = [0.1, 0.1]", "end = [0.1, 0.1]\nstart_orientation = 0.0\nend_orientation = 0.5")],
    )
    scenario = tmp_path / "scara_yaw.toml"
    scenario.write_text(text)
    proc = cli("run", str(scenario), "--out", str(tmp_path / "out"), "--quiet")
    line = line_of(text, r"^end_orientation")
    assert_bad_input(proc, f"{scenario}:{line}: trajectory.end_orientation: ")
    assert f"{scenario}:{line - 1}: trajectory.start_orientation: " in proc.stderr
    assert "cannot rotate" in proc.stderr
    assert not (tmp_path / "out").exists()  # nothing ran


def test_orientation_tolerance_on_a_robot_that_cannot_rotate_is_an_error(tmp_path: Path) -> None:
    text = edited(
        SCENARIOS / "trevisani2006_step.toml",
        [("position = 1e-6 ", "orientation = 1e-6\nposition = 1e-6 ")],
    )
    scenario = tmp_path / "scara_tol.toml"
    scenario.write_text(text)
    proc = cli("run", str(scenario), "--out", str(tmp_path / "out"), "--quiet")
    line = line_of(text, r"^orientation = 1e-6")
    assert_bad_input(proc, f"{scenario}:{line}: compare.tolerances.orientation: ")


def test_summary_shows_orientation_only_for_robots_that_rotate(tmp_path: Path) -> None:
    scara = cli(
        "run",
        str(SCENARIOS / "trevisani2006_step.toml"),
        "--out",
        str(tmp_path),
        "--duration",
        "0.01",
    )
    assert scara.returncode == 0, scara.stderr
    assert "position error" in scara.stdout and "orientation error" not in scara.stdout
    kntu = cli(
        "run", str(SCENARIOS / "kntu_static100.toml"), "--out", str(tmp_path), "--duration", "0.02"
    )
    assert kntu.returncode == 0, kntu.stderr
    assert "max orientation error [rad]" in kntu.stdout


# ------------------------------------------------------------------ own-robot mistakes
def _robot_scenario(
    tmp_path: Path, robot_xml: str, base: str, robot: str, extra: list[tuple[str, str]]
) -> tuple[Path, str]:
    (tmp_path / "robot.xml").write_text(robot_xml)
    text = edited(SCENARIOS / base, [(f'name = "{robot}"', 'name = "robot.xml"'), *extra])
    scenario = tmp_path / "scenario.toml"
    scenario.write_text(text)
    return scenario, text


@pytest.mark.parametrize("keyframe_fixed", [True, False])
def test_planar_robot_without_a_yaw_joint_is_an_error(tmp_path: Path, keyframe_fixed: bool) -> None:
    """Used to end in ``numpy.linalg.LinAlgError: Singular matrix`` (exit 1); with the keyframe
    left as it was, the missing joint is still the error named (not the keyframe's size)."""
    fix = [("-2.3354189201803037 0.01976009751227765", "-2.3354189201803037")]
    xml = edited(
        ASSETS / "planar_elastic" / "planar_elastic.xml",
        [
            ('      <joint name="platform_yaw" type="hinge" axis="0 0 1"/>\n', ""),
            # the keyframe loses the yaw entry with the joint
            *(fix if keyframe_fixed else []),
        ],
    )
    scenario, text = _robot_scenario(
        tmp_path,
        xml,
        "khosravi2011_setpoint.toml",
        "planar_elastic",
        [("duration = 80.0", "duration = 0.1")],
    )
    proc = cli("run", str(scenario), "--out", str(tmp_path / "out"), "--quiet")
    assert_bad_input(proc, f"{scenario}:{line_of(text, r'^name = ')}: robot.name: ")
    assert "platform_yaw" in proc.stderr and "LinAlgError" not in proc.stderr
    assert str(tmp_path / "robot.xml") in proc.stderr  # the robot's file is named


def test_force_motor_that_pushes_is_an_error(tmp_path: Path) -> None:
    """A gear of +1 on kntu_cdrpm's force actuators used to be accepted: the platform was pushed
    3.4 m away with "positive" tensions and exit 0."""
    xml = edited(
        ASSETS / "kntu_cdrpm" / "kntu_cdrpm.xml",
        [('ctrlrange="0 1000" gear="-1"', 'ctrlrange="0 1000" gear="1"')],
    )
    scenario, text = _robot_scenario(tmp_path, xml, "kntu_lspb_qp.toml", "kntu_cdrpm", [])
    proc = cli("run", str(scenario), "--out", str(tmp_path / "out"), "--quiet")
    assert_bad_input(proc, f"{scenario}:{line_of(text, r'^name = ')}: robot.name: ")
    assert "actuator 'cable_1' has gear 1" in proc.stderr and "push" in proc.stderr
    assert not (tmp_path / "out" / "scenario.mcap").exists()  # stopped before the run


def test_controller_that_does_not_fit_the_robot_is_an_error(tmp_path: Path) -> None:
    """computed_torque reads cddr_scara's SCARA links by name: on a copy with a renamed link it
    used to stop with a ``KeyError`` traceback."""
    xml = edited(ASSETS / "cddr_scara" / "cddr_scara.xml", [])
    xml = xml.replace("scara_link_1", "arm_link_1")
    scenario, text = _robot_scenario(
        tmp_path, xml, "trevisani2006_step.toml", "cddr_scara", [('camera = "top"', "")]
    )
    proc = cli("run", str(scenario), "--out", str(tmp_path / "out"), "--quiet")
    assert_bad_input(
        proc, f"{scenario}:{line_of(text, r'^type = .computed_torque')}: controller.type: "
    )
    assert "scara_link_1" in proc.stderr and "KeyError" not in proc.stderr


def test_mujoco_xml_error_keeps_its_whole_message(tmp_path: Path) -> None:
    """MuJoCo's parse error used to be cut to ``XML parse error 14:``, losing its line number."""
    xml = edited(
        ASSETS / "planar_elastic" / "planar_elastic.xml",
        [
            (
                '<option timestep="0.001" integrator="RK4" gravity="0 -9.81 0"/>',
                '<option timestep="0.001" integrator="RK4" gravity="0 -9.81 0">',
            )
        ],
    )
    xml_line = line_of(xml, r"<option timestep")
    scenario, text = _robot_scenario(
        tmp_path, xml, "khosravi2011_setpoint.toml", "planar_elastic", []
    )
    proc = cli("run", str(scenario), "--out", str(tmp_path / "out"), "--quiet")
    assert_bad_input(proc, f"{scenario}:{line_of(text, r'^name = ')}: robot.name: ")
    assert f"Line number={xml_line}" in proc.stderr, proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1  # one problem, one line


@pytest.mark.parametrize(
    "robot", ["planar_elastic", "cddr_scara", "cddr_scara_slack", "kntu_cdrpm"]
)
def test_every_drive_refuses_a_motor_gear_of_the_wrong_sign(robot: str) -> None:
    """Each shipped robot loads; with its first motor's gear negated it is refused, naming the
    actuator (elastic winches pay out with a positive gear, every other drive pulls with a
    negative one)."""
    import mujoco

    from cablesim.assets import resolve_robot
    from cablesim.exceptions import ModelError
    from cablesim.robot import Robot

    path = resolve_robot(robot)
    Robot(mujoco.MjSpec.from_file(str(path)), name=robot)
    spec = mujoco.MjSpec.from_file(str(path))
    first = "cable_1" if robot == "kntu_cdrpm" else "winch_1"
    actuator = spec.actuator(first)
    gear = list(actuator.gear)
    actuator.gear = [-gear[0], *gear[1:]]
    with pytest.raises(ModelError, match=rf"actuator '{first}' has gear -?\d"):
        Robot(spec, name=robot)
