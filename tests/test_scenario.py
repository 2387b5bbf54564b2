"""Scenario files: validation errors with their lines, the TOML locator, the shipped scenarios.

Every bad-input class is written into a small TOML text whose offending line is known by
construction; the check is the exact ``FILE:LINE: path: reason`` prefix. The locator is checked
against line numbers counted from the text itself (the line holding a marker comment), never
against its own earlier output.
"""

from __future__ import annotations

import os
import textwrap
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from cablesim.control.open_loop import OpenLoop
from cablesim.control.registry import CONTROLLERS, ControllerUnavailable, build_controller
from cablesim.drives import get_drive
from cablesim.scenario import (
    PERIOD_TOLERANCE,
    Scenario,
    ScenarioError,
    TomlLocator,
    load_scenario,
    parse_scenario,
)

REPO = Path(__file__).resolve().parents[1]
SCENARIOS = REPO / "scenarios"
KNTU = 'name = "kntu_cdrpm"'
ZEROS8 = "[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]"

# A valid spatial scenario; tests break one line of it at a time.
BASE = f"""\
duration = 0.2

[robot]
{KNTU}

[physics]
timestep = 0.001

[control]
period = 0.002

[controller]
type = "open_loop"
command = {ZEROS8}
"""


def write(tmp_path: Path, text: str, name: str = "s.toml") -> Path:
    path = tmp_path / name
    path.write_text(textwrap.dedent(text), encoding="utf-8")
    return path


def issues(path: Path) -> list[tuple[int, str, str]]:
    """(line, path, reason) of every problem ``load_scenario`` reports for ``path``."""
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    out = []
    for issue in info.value.issues:
        assert issue.file == str(path)
        assert str(issue).startswith(f"{path}:{issue.line}: ")
        out.append((issue.line, issue.path, issue.reason))
    # the exception's message is one line per problem
    assert len(str(info.value).splitlines()) == len(out)
    return out


def line_of(text: str, marker: str) -> int:
    """1-based line of the first line of ``text`` that contains ``marker``."""
    for k, line in enumerate(textwrap.dedent(text).splitlines(), start=1):
        if marker in line:
            return k
    raise AssertionError(f"no line with {marker!r}")


# ------------------------------------------------------------------------------- valid files
@pytest.mark.parametrize("name", ["kntu_freefall", "kntu_static100", "kntu_oscillation100"])
def test_shipped_scenarios_validate(name: str) -> None:
    scenario = load_scenario(SCENARIOS / f"{name}.toml")
    assert scenario.facts.drive == "force"
    assert scenario.facts.task == "spatial"
    assert scenario.facts.n_cables == 8
    assert scenario.text == (SCENARIOS / f"{name}.toml").read_text(encoding="utf-8")
    assert scenario.n_periods * scenario.period == pytest.approx(scenario.file.duration)
    # every shipped file says which test of paper 002 it reproduces
    assert "paper 002" in scenario.text.splitlines()[0]


@pytest.mark.parametrize("path", sorted(SCENARIOS.glob("*.toml")), ids=lambda p: p.stem)
def test_every_shipped_scenario_validates(path: Path) -> None:
    scenario = load_scenario(path)
    assert scenario.path == path and scenario.n_periods >= 1
    # the header comment names the paper the file reproduces
    assert scenario.text.startswith("#") and "paper" in scenario.text.split("\n\n")[0]


def test_derived_rates() -> None:
    scenario = load_scenario(SCENARIOS / "kntu_static100.toml")
    # 1 s at a 2 ms period over 1 ms steps, logged at 100 Hz = every fifth period
    assert (scenario.timestep, scenario.period) == (0.001, 0.002)
    assert (scenario.steps_per_period, scenario.n_periods, scenario.record_every) == (2, 500, 5)
    assert scenario.overrides == {
        "gravity": False,
        "tension_max": 1000.0,
        "timestep": 0.001,
        "integrator": "rk4",
    }
    assert scenario.controller_config == {"schedule": [{"t": 0.0, "command": [100.0] * 8}]}
    shorter = scenario.with_duration(0.2)
    assert shorter.n_periods == 100 and scenario.n_periods == 500
    with pytest.raises(ScenarioError, match="multiple of the control period"):
        scenario.with_duration(0.0031)


def test_defaults_come_from_the_robot(tmp_path: Path) -> None:
    path = write(
        tmp_path,
        f"""\
        duration = 0.01
        [robot]
        {KNTU}
        [controller]
        type = "open_loop"
        command = {ZEROS8}
        """,
    )
    scenario = load_scenario(path)
    # the MJCF's <option timestep="0.001" integrator="RK4"/>; the period defaults to one step
    assert (scenario.timestep, scenario.integrator, scenario.period) == (0.001, "rk4", 0.001)
    assert scenario.steps_per_period == 1 and scenario.n_periods == 10
    assert scenario.file.recording.rate == "every_step" and scenario.record_every == 1


def test_relative_robot_path_resolves_against_the_scenario_folder(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    folder = tmp_path / "deep" / "er"
    folder.mkdir(parents=True)
    mjcf = REPO / "assets" / "kntu_cdrpm" / "kntu_cdrpm.xml"
    relative = os.path.relpath(mjcf, folder)
    path = write(folder, BASE.replace(KNTU, f'name = "{relative}"'))
    monkeypatch.chdir("/")  # so the path cannot resolve against the working directory
    scenario = load_scenario(path)
    assert scenario.robot_path == mjcf.resolve()
    assert scenario.robot_name == str(mjcf.resolve())


# --------------------------------------------------------------------------------- bad input
def test_unknown_keys_at_every_level(tmp_path: Path) -> None:
    text = f"""\
    duration = 0.2
    colour = "red"                           # top
    [robot]
    {KNTU}
    [robot.overrides]
    gravityy = true                          # overrides
    [controller]
    type = "open_loop"
    command = {ZEROS8}
    [recording]
    rate = "every_step"
    compress = true                          # recording
    """
    found = issues(write(tmp_path, text))
    assert [(line, p) for line, p, _ in found] == [
        (line_of(text, "# top"), "colour"),
        (line_of(text, "# overrides"), "robot.overrides.gravityy"),
        (line_of(text, "# recording"), "recording.compress"),
    ]
    assert all(reason.startswith("unknown field") for _, _, reason in found)
    assert "gravity" in found[1][2] and "payload_mass" in found[1][2]  # lists the known keys


def test_wrong_types(tmp_path: Path) -> None:
    text = f"""\
    duration = "long"                        # duration
    [robot]
    {KNTU}
    [robot.overrides]
    gravity = 1                              # bool
    [controller]
    type = "open_loop"
    command = [0.0, 0.0, "x", 0.0, 0.0, 0.0, 0.0, 0.0]   # element
    [render]
    width = 640.5                            # int
    """
    found = issues(write(tmp_path, text))
    assert [(line, p) for line, p, _ in found] == [
        (line_of(text, "# duration"), "duration"),
        (line_of(text, "# bool"), "robot.overrides.gravity"),
        (line_of(text, "# element"), "controller.command[2]"),
        (line_of(text, "# int"), "render.width"),
    ]
    assert "valid number" in found[0][2] and "'long'" in found[0][2]
    assert "valid boolean" in found[1][2]
    assert "valid integer" in found[3][2]


def test_missing_fields_point_at_their_table(tmp_path: Path) -> None:
    text = f"""\
    [robot]
    {KNTU}
    [controller]                             # controller
    type = "cable_space_pd"
    kp = 3000.0
    """
    found = issues(write(tmp_path, text))
    ctrl = line_of(text, "# controller")
    assert (1, "duration", "missing required field") in found
    assert (ctrl, "controller.kv", "missing required field") in found
    assert (ctrl, "controller.ks", "missing required field") in found
    assert len(found) == 3


def test_out_of_range_values(tmp_path: Path) -> None:
    text = f"""\
    duration = -1.0                          # duration
    [robot]
    {KNTU}
    [robot.overrides]
    payload_mass = -5.0                      # mass
    [physics]
    timestep = 0.0                           # timestep
    [control]
    period = -0.001                          # period
    [controller]
    type = "open_loop"
    command = {ZEROS8}
    [recording]
    rate = 0                                 # rate
    [render]
    fps = inf                                # fps
    """
    found = issues(write(tmp_path, text))
    got = {p: (line, reason) for line, p, reason in found}
    for marker, field in [
        ("# duration", "duration"),
        ("# mass", "robot.overrides.payload_mass"),
        ("# timestep", "physics.timestep"),
        ("# period", "control.period"),
        ("# rate", "recording.rate"),
        ("# fps", "render.fps"),
    ]:
        assert got[field][0] == line_of(text, marker), field
    assert "greater than 0" in got["robot.overrides.payload_mass"][1]
    assert "-5.0" in got["robot.overrides.payload_mass"][1]
    assert "finite" in got["render.fps"][1]


@pytest.mark.parametrize("literal", ["nan", "inf", "-inf", "+nan"])
def test_non_finite_floats_are_out_of_range_everywhere(tmp_path: Path, literal: str) -> None:
    text = f"""\
    duration = 0.2
    [robot]
    {KNTU}
    [initial]
    velocity = [0.0, 0.0, {literal}, 0.0, 0.0, 0.0]      # velocity
    [trajectory]
    type = "hold"
    position = [0.0, {literal}, 0.0]                   # trajectory
    [controller]
    type = "open_loop"
    command = {ZEROS8}
    """
    found = issues(write(tmp_path, text))
    assert [(line, p) for line, p, _ in found] == [
        (line_of(text, "# velocity"), "initial.velocity[2]"),
        (line_of(text, "# trajectory"), "trajectory.position[1]"),
    ]
    assert all("finite" in reason for _, _, reason in found)


def test_period_must_be_a_multiple_of_the_timestep(tmp_path: Path) -> None:
    text = BASE.replace("period = 0.002", "period = 0.0015    # period")
    found = issues(write(tmp_path, text))
    assert found == [
        (
            line_of(text, "# period"),
            "control.period",
            "0.0015 s must be a positive integer multiple of the physics timestep 0.001 s "
            f"(within {PERIOD_TOLERANCE:g} relative)",
        )
    ]


def test_duration_must_be_a_multiple_of_the_period(tmp_path: Path) -> None:
    text = BASE.replace("duration = 0.2", "duration = 0.201   # duration")
    found = issues(write(tmp_path, text))
    assert [(line, p) for line, p, _ in found] == [(line_of(text, "# duration"), "duration")]
    assert "multiple of the control period 0.002 s" in found[0][2]


@settings(max_examples=40, deadline=None)
@given(
    steps=st.integers(min_value=1, max_value=50),
    periods=st.integers(min_value=1, max_value=10_000),
    dt_ms=st.sampled_from([0.1, 0.25, 0.5, 1.0, 2.0]),
)
def test_decimal_multiples_are_accepted(steps: int, periods: int, dt_ms: float) -> None:
    # values as a person writes them in decimal: their binary rounding must not be rejected
    dt = dt_ms / 1000.0
    period = float(f"{steps * dt:.12g}")
    duration = float(f"{periods * period:.12g}")
    text = BASE.replace("0.2\n", f"{duration!r}\n", 1)
    text = text.replace("timestep = 0.001", f"timestep = {dt!r}")
    text = text.replace("period = 0.002", f"period = {period!r}")
    scenario = parse_scenario(text)
    assert (scenario.steps_per_period, scenario.n_periods) == (steps, periods)


def test_recording_rate_must_divide_the_control_rate(tmp_path: Path) -> None:
    text = BASE + "[recording]\nrate = 300.0   # rate\n"  # control rate 500 Hz
    found = issues(write(tmp_path, text))
    assert found == [
        (line_of(text, "# rate"), "recording.rate", "300.0 Hz must divide the control rate 500 Hz")
    ]
    ok = parse_scenario(BASE + "[recording]\nrate = 250\n")
    assert ok.record_every == 2


def test_unknown_robot(tmp_path: Path) -> None:
    text = BASE.replace(KNTU, 'name = "kntu_cdrpm_mk2"   # robot')
    found = issues(write(tmp_path, text))
    assert len(found) == 1
    line, p, reason = found[0]
    assert (line, p) == (line_of(text, "# robot"), "robot.name")
    assert "unknown robot 'kntu_cdrpm_mk2'" in reason and "kntu_cdrpm" in reason
    missing = issues(write(tmp_path, BASE.replace(KNTU, 'name = "no/such/robot.xml"'), "m.toml"))
    assert missing[0][1] == "robot.name" and "robot file not found" in missing[0][2]


def test_unreadable_file(tmp_path: Path) -> None:
    found = issues(tmp_path / "absent.toml")
    assert len(found) == 1 and found[0][0] == 1 and found[0][1] == ""
    assert found[0][2].startswith("cannot read the file")
    folder = tmp_path / "folder.toml"
    folder.mkdir()
    assert issues(folder)[0][2].startswith("cannot read the file")
    binary = tmp_path / "binary.toml"
    binary.write_bytes(b"duration = 1\n\xff\xfe\n")
    assert issues(binary) == [(2, "", "the file is not UTF-8 text")]


def test_invalid_toml(tmp_path: Path) -> None:
    text = BASE.replace("[physics]", "[physics\n")
    found = issues(write(tmp_path, text))
    assert len(found) == 1
    line, p, reason = found[0]
    assert line == line_of(text, "[physics") and p == ""
    assert reason.startswith("invalid TOML: ")
    dup = BASE + "duration = 0.4\n"
    assert issues(write(tmp_path, dup, "dup.toml"))[0][0] == len(dup.splitlines())


def test_every_error_is_reported_at_once(tmp_path: Path) -> None:
    text = f"""\
    duration = 0                             # duration
    [robot]
    {KNTU}
    [robot.overrides]
    cable_stiffness = 100.0                  # stiffness
    [initial]
    rest_length = [1.0, 1.0]                 # rest
    orientation = [0.0, 0.0, 0.0, 0.0]       # quat
    [controller]
    type = "open_loop"
    schedule = [
      {{ t = 0.0, command = [1.0, 2.0] }},     # short
      {{ t = 0.5, command = {ZEROS8}, dt = 1 }},   # extra
    ]
    """
    found = issues(write(tmp_path, text))
    where = [(line, p) for line, p, _ in found]
    assert where == [
        (line_of(text, "# duration"), "duration"),
        (line_of(text, "# quat"), "initial.orientation"),
        (line_of(text, "# extra"), "controller.schedule[1].dt"),
    ]
    assert "non-zero quaternion" in found[1][2]
    # the robot-dependent checks run once the file is well-formed
    text = text.replace("duration = 0 ", "duration = 1 ").replace(
        "0.0, 0.0, 0.0, 0.0]", "1.0, 0, 0, 0]"
    )
    text = text.replace(", dt = 1", "")
    found = issues(write(tmp_path, text, "second.toml"))
    assert [(line, p) for line, p, _ in found] == [
        (line_of(text, "# stiffness"), "robot.overrides.cable_stiffness"),
        (line_of(text, "# rest"), "initial.rest_length"),
        (line_of(text, "# short"), "controller.schedule[0].command"),
    ]
    assert "elastic cables" in found[0][2]
    assert "force cables have no rest length" in found[1][2]
    assert found[2][2] == "expected 8 entries (one per cable), got 2"


def test_robot_dependent_shapes(tmp_path: Path) -> None:
    text = """\
    duration = 0.1
    [robot]
    name = "planar_elastic"
    [initial]
    position = [0.0, 0.0]                    # position
    orientation = [1.0, 0.0, 0.0, 0.0]       # orientation
    [trajectory]                             # trajectory
    type = "hold"
    position = [0.0, 0.0, 0.0]
    [controller]
    type = "cable_space_pd"
    kp = [3000.0, 3000.0]                    # kp
    kv = 1500.0
    ks = 1000.0
    target_rest_length = [5.0, 2.0, 6.0, 8.0]
    """
    found = issues(write(tmp_path, text))
    assert [(line, p) for line, p, _ in found] == [
        (line_of(text, "# position"), "initial.position"),
        (line_of(text, "# orientation"), "initial.orientation"),
        (line_of(text, "# trajectory"), "trajectory"),
        (line_of(text, "# kp"), "controller.kp"),
    ]
    assert "planar robot's task position has 3 entries, got 2" in found[0][2]
    assert "2-D trajectory" in found[2][2]
    assert "4 (one per cable), got 2" in found[3][2]


def test_controller_type_and_trajectory_type(tmp_path: Path) -> None:
    text = f"""\
    duration = 0.2
    [robot]
    {KNTU}
    [trajectory]
    type = "spiral"                          # trajectory
    [controller]
    type = "bang_bang"                       # controller
    """
    found = issues(write(tmp_path, text))
    assert [(line, p) for line, p, _ in found] == [
        (line_of(text, "# trajectory"), "trajectory.type"),
        (line_of(text, "# controller"), "controller.type"),
    ]
    assert "open_loop" in found[1][2] and "'bang_bang'" in found[1][2]


def test_decentralized_pd_redundancy_resolution(tmp_path: Path) -> None:
    text = f"""\
    duration = 0.2
    [robot]
    {KNTU}
    [controller]
    type = "decentralized_pd"
    kp = 100.0
    kd = [10.0, 10.0, 10.0, 10.0, 10.0, 10.0]
    [controller.tension]
    method = "lp"                            # method
    """
    found = issues(write(tmp_path, text))
    assert found == [
        (
            line_of(text, "# method"),
            "controller.tension.method",
            "decentralized_pd resolves the redundancy with 'qp' or 'pinv', not 'lp'",
        )
    ]
    good = parse_scenario(textwrap.dedent(text).replace('"lp"', '"pinv"'))
    assert good.controller_config == {
        "kp": 100.0,
        "kd": [10.0] * 6,
        "feedforward": "full",
        "tension": {"method": "pinv"},
    }


def test_controller_must_suit_the_drive(tmp_path: Path) -> None:
    text = f"""\
    duration = 0.2
    [robot]
    {KNTU}
    [controller]
    type = "computed_torque"                 # type
    kp = [289.0, 289.0, 289.0]               # kp
    feedback = "motors"                      # feedback
    """
    found = issues(write(tmp_path, text))
    assert [(line, p) for line, p, _ in found] == [
        (line_of(text, "# feedback"), "controller.feedback")
    ]
    assert "'task' or 'pulleys'" in found[0][2]
    text = text.replace('"motors"', '"pulleys"')
    found = issues(write(tmp_path, text, "second.toml"))
    assert [(line, p) for line, p, _ in found] == [
        (line_of(text, "# type"), "controller.type"),
        (line_of(text, "# kp"), "controller.kp"),
    ]
    assert "rigid_pulley or slack_pulley robots" in found[0][2] and "force (spatial)" in found[0][2]
    assert "expected one number or 6 (one per task DOF), got 3" in found[1][2]


# ------------------------------------------------------------------------------ TOML locator
def test_locator_lines() -> None:
    text = textwrap.dedent(
        '''\
        title = "a [fake] = table # not a comment"
        multi = """
        [not.a.table]
        x = 1
        """
        [a]
        b.c = 1                                   # L7
        'quoted key' = 2
        [a.d]                                     # L9
        list = [
          1,
          { e = 2, f = [3,
                        4] },                     # L13
        ]
        [[g]]                                     # L15
        h = 1
        [[g]]                                     # L17
        h = 2                                     # L18
        [g.sub]                                   # L19
        i = 'x'
        '''
    )
    loc = TomlLocator(text)
    assert loc.line(("title",)) == 1
    assert loc.line(("multi",)) == 2
    assert ("not", "a", "table") not in loc.locations
    assert loc.line(("a",)) == 6
    assert loc.line(("a", "b")) == 7 and loc.line(("a", "b", "c")) == 7
    assert loc.line(("a", "quoted key")) == 8
    assert loc.line(("a", "d")) == 9
    assert loc.line(("a", "d", "list", 0)) == 11
    assert loc.line(("a", "d", "list", 1, "e")) == 12
    assert loc.line(("a", "d", "list", 1, "f", 1)) == 13
    assert loc.line(("g", 0)) == 15 and loc.line(("g", 0, "h")) == 16
    assert loc.line(("g", 1)) == 17 and loc.line(("g", 1, "h")) == 18
    assert loc.line(("g", 1, "sub")) == 19 and loc.line(("g", 1, "sub", "i")) == 20
    # a missing key reports its table; a missing table line 1
    assert loc.line(("a", "d", "missing")) == 9
    assert loc.line(("nowhere", "x")) == 1


# ------------------------------------------------------------------------------- controllers
def test_registry_names_every_scenario_controller() -> None:
    # plug-ins a test registered may be there too
    assert set(CONTROLLERS) >= {
        "open_loop",
        "cable_space_pd",
        "computed_torque",
        "decentralized_pd",
    }
    assert CONTROLLERS["open_loop"] is OpenLoop
    with pytest.raises(ControllerUnavailable, match="unknown controller 'pid'"):
        build_controller("pid", {}, None)


class _Robot:
    """Just the attributes ``OpenLoop.from_config`` reads."""

    def __init__(self, drive: str, n_cables: int) -> None:
        self.drive = get_drive(drive)
        self.n_cables = n_cables


def test_open_loop_schedule_is_piecewise_constant() -> None:
    scenario = parse_scenario(
        BASE.replace(
            f"command = {ZEROS8}",
            "schedule = [{t = 0.0, command = [1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]},\n"
            "  {t = 0.01, command = [2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0, 2.0]}]",
        )
    )
    assert isinstance(scenario, Scenario)
    ctrl = build_controller("open_loop", scenario.controller_config, _Robot("force", 8))
    assert ctrl.input_kind == "cable_tension"
    period = scenario.period
    # t = k·T accumulates rounding; the entry at 0.01 s starts exactly at k = 5
    values = [float(ctrl.compute(k * period, None, None).command[0]) for k in range(8)]  # type: ignore[arg-type]
    assert values == [1.0] * 5 + [2.0] * 3
    out = ctrl.compute(0.0, None, None)  # type: ignore[arg-type]
    assert out.solver_status == "open_loop" and out.feasible
    assert out.tension_command.tolist() == [1.0] * 8
    torque = build_controller("open_loop", {"command": [0.5] * 4}, _Robot("elastic_winch", 4))
    assert torque.input_kind == "motor_torque"
    with pytest.raises(ValueError, match="robot has 8 cables"):
        build_controller("open_loop", {"command": [0.5] * 4}, _Robot("force", 8))
