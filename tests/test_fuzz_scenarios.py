"""Bad input to ``cablesim run``: mutated copies of the shipped scenario files.

Each mutated scenario must either run (a short ``--duration``) and end as a run does (exit 0, or
exit 1 with a message and a finalised log), or be refused before anything runs with exit 2 and one
``FILE:LINE: ...`` line per problem, where LINE is a line of the file. No mutation may end in a
Python traceback. Mutations: wrong types, unknown keys, removed keys, extreme values (negative,
zero, NaN, inf, 1e308, huge integers, tiny timesteps, huge durations), empty arrays, garbage TOML,
truncated files, and references far outside the robots' workspaces.

Most cases go through the Python API (``parse_scenario``, ``run_scenario``) for speed; a few run
the real command line in a subprocess. ``CABLESIM_FUZZ_EXAMPLES`` sets the number of random
examples per property (default 25, the CI budget).
"""

from __future__ import annotations

import json
import math
import os
import re
import subprocess
import sys
import traceback
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from mcap.reader import make_reader

from cablesim.plugins import load_plugin
from cablesim.runner import OutputNotWritable, RunResult, run_scenario
from cablesim.scenario import Scenario, ScenarioError, parse_scenario

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

REPO = Path(__file__).resolve().parents[1]
SCENARIOS = REPO / "scenarios"
SCENARIO_FILES = sorted(SCENARIOS.glob("*.toml"))
#: the shipped texts, read once: the examples must not depend on the files changing under them
SCENARIO_TEXTS = {p: p.read_text() for p in SCENARIO_FILES}
CABLESIM = [sys.executable, "-m", "cablesim.cli"]
DISPLAY = "fuzz.toml"

#: random examples per property: 50 take ~5 s in all on a 2-core machine (most are refused in
#: milliseconds; a run that passes costs ~0.1-0.5 s)
EXAMPLES = int(os.environ.get("CABLESIM_FUZZ_EXAMPLES", "50"))
#: the same examples on every run (CI), unless CABLESIM_FUZZ_RANDOM is set (exploration)
DERANDOMIZE = "CABLESIM_FUZZ_RANDOM" not in os.environ
#: simulated time of a run that passes validation [s]: long enough for several control periods
#: at the shipped 1-2 ms periods, short enough that a run costs well under a second
RUN_DURATION = 0.02
#: physics steps above which a valid mutant is only validated, not run (a mutated timestep of
#: 1e-300 s is valid input but would take longer than the universe to simulate)
MAX_PHYSICS_STEPS = 200
#: a subprocess start imports MuJoCo and numpy: a few seconds on a loaded 2-core machine
CLI_TIMEOUT = 120.0  # [s]
#: how runs may end (``RunResult.status``) and with which exit code
RUN_OUTCOMES = {"completed": 0, "diverged": 1, "failed": 1}
ISSUE_LINE = re.compile(r"^(?P<file>.+?):(?P<line>\d+): \S")


# ------------------------------------------------------------------------------- TOML writing
_BARE = re.compile(r"^[A-Za-z0-9_-]+$")


def _key(k: str) -> str:
    return k if _BARE.match(k) else json.dumps(k)


def _scalar(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        # JSON string escapes (\uXXXX, \", \\, \n) are valid TOML basic-string escapes
        return json.dumps(v)
    if isinstance(v, list):
        return "[" + ", ".join(_scalar(x) for x in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(f"{_key(k)} = {_scalar(x)}" for k, x in v.items()) + "}"
    raise TypeError(f"no TOML form for {type(v).__name__}")


def to_toml(data: dict[str, Any]) -> str:
    """TOML text of ``data`` (tables as ``[a.b]`` headers, lists of tables inline)."""
    lines: list[str] = []

    def table(d: dict[str, Any], prefix: tuple[str, ...]) -> None:
        subs = [(k, v) for k, v in d.items() if isinstance(v, dict)]
        for k, v in d.items():
            if not isinstance(v, dict):
                lines.append(f"{_key(k)} = {_scalar(v)}")
        for k, v in subs:
            path = (*prefix, k)
            lines.append("")
            lines.append("[" + ".".join(_key(p) for p in path) + "]")
            table(v, path)

    table(data, ())
    return "\n".join(lines) + "\n"


def _paths(value: Any, path: tuple[Any, ...] = ()) -> Iterator[tuple[Any, ...]]:
    """Every key and list entry below ``value``, parents before children."""
    if isinstance(value, dict):
        for k, v in value.items():
            yield (*path, k)
            yield from _paths(v, (*path, k))
    elif isinstance(value, list):
        for i, v in enumerate(value):
            yield (*path, i)
            yield from _paths(v, (*path, i))


def _parent(data: Any, path: tuple[Any, ...]) -> Any:
    for p in path[:-1]:
        data = data[p]
    return data


# ------------------------------------------------------------------------------- strategies
EXTREME_FLOATS = [
    math.nan,
    math.inf,
    -math.inf,
    0.0,
    -0.0,
    -1.0,
    -1e-3,
    1e-300,
    5e-324,
    1e308,
    -1e308,
    1e12,
]
bad_values = st.one_of(
    st.sampled_from(EXTREME_FLOATS),
    st.integers(min_value=-(2**63), max_value=2**63 - 1),
    st.sampled_from([10**400, -(10**400)]),  # TOML allows no such integer; tomllib reads it
    st.text(max_size=8),
    st.booleans(),
    st.builds(list),  # new objects: a later mutation may write into them
    st.builds(dict),
    st.lists(st.sampled_from([*EXTREME_FLOATS, 1.0, 100.0]), min_size=1, max_size=9),
    st.dictionaries(st.sampled_from(["a", "type", "t", "value"]), st.integers(), max_size=2),
)
scale_factors = st.sampled_from([-1.0, 0.0, 1e-9, 1e-3, 10.0, 1e6, 1e300])


MUTATIONS = ("replace", "remove", "unknown", "scale", "empty")


@st.composite
def mutated(
    draw: st.DrawFn, kinds: tuple[str, ...] = MUTATIONS
) -> tuple[Path, dict[str, Any], list[str]]:
    """(shipped file, its mutated data, a description of each mutation).

    ``scale`` multiplies a number by an extreme factor (the type stays valid); the others
    replace a value with a badly typed or extreme one, remove a key, add an unknown key, or
    empty an array or table.
    """
    source = draw(st.sampled_from(SCENARIO_FILES))
    data = tomllib.loads(SCENARIO_TEXTS[source])
    done: list[str] = []
    for _ in range(draw(st.integers(min_value=1, max_value=3))):
        if kinds == ("scale",):
            paths = [p for p in _paths(data) if type(_parent(data, p)[p[-1]]) in (int, float)]
        else:
            paths = list(_paths(data))
        if not paths:
            break
        path = draw(st.sampled_from(paths))
        parent = _parent(data, path)
        key = path[-1]
        kind = draw(st.sampled_from(kinds))
        if kind == "remove":
            del parent[key]
        elif kind == "unknown":
            target = parent[key] if isinstance(parent[key], dict) else parent
            if isinstance(target, dict):
                target[draw(st.sampled_from(["bogus", "Duration", "kp_", "t-max"]))] = 1.0
        elif kind == "scale" and type(parent[key]) in (int, float):
            factor = draw(scale_factors)
            try:
                parent[key] = parent[key] * factor
            except OverflowError:  # an integer beyond the float range
                parent[key] = math.copysign(math.inf, factor)
        elif kind == "empty":
            parent[key] = [] if not isinstance(parent[key], dict) else {}
        else:
            parent[key] = draw(bad_values)
        done.append(f"{kind} {'.'.join(map(str, path))}")
    return source, data, done


# ------------------------------------------------------------------------------- checks
def check_issues(err: ScenarioError, text: str, display: str = DISPLAY) -> None:
    """Every line of the message is ``display:LINE: ...`` with LINE a line of ``text``."""
    n_lines = max(1, text.count("\n") + 1)
    message = str(err)
    assert message.strip(), "a ScenarioError without a message"
    assert err.issues, "a ScenarioError without issues"
    for line in message.splitlines():
        m = ISSUE_LINE.match(line)
        assert m is not None, f"not FILE:LINE: {line!r}"
        assert m["file"] == display, line
        assert 1 <= int(m["line"]) <= n_lines, f"line out of the file ({n_lines} lines): {line}"


def check_log(path: Path) -> int:
    """The MCAP file is finalised (it has a summary section); returns its count of robot records
    (the state channels, not the 3-D scene)."""
    with path.open("rb") as f:
        summary = make_reader(f).get_summary()
    assert summary is not None, f"{path} has no summary section: not finalised"
    assert summary.statistics is not None
    counts = summary.statistics.channel_message_counts
    return sum(
        int(counts.get(cid, 0))
        for cid, channel in summary.channels.items()
        if channel.topic in ("/cablesim/state", "/cablesim/analytic/state")
    )


def check_run(result: RunResult) -> None:
    """A run ended as runs end: a known status with its exit code, a message for a failure, a
    finalised log, a summary whose counts are consistent."""
    assert result.status in RUN_OUTCOMES, result.status
    assert result.exit_code == RUN_OUTCOMES[result.status], (result.status, result.exit_code)
    if result.exit_code != 0:
        assert result.message, "a failed run without a message"
    s = result.summary
    assert 0 <= s["infeasible_tension_steps"] <= s["control_steps"]
    assert s["physics_steps"] >= s["control_steps"] >= 0
    assert check_log(result.path) == s["records"]


def _short(scenario: Scenario) -> Scenario | None:
    """The scenario cut to about :data:`RUN_DURATION`, or None when even one control period
    needs more than :data:`MAX_PHYSICS_STEPS` physics steps."""
    periods = max(1, min(scenario.n_periods, round(RUN_DURATION / scenario.period)))
    if periods * scenario.steps_per_period > MAX_PHYSICS_STEPS:
        return None
    return scenario.with_duration(periods * scenario.period)


#: Exceptions that escape today as tracebacks: (exception types, a function the traceback
#: passes through, part of the message, cause); None matches anything. Each has strict-xfail
#: reproductions below (test_known_crash); the random properties let them through so that they
#: keep looking for new ones. Once a fix turns the reproductions into unexpected passes, drop
#: the entry.
KNOWN_CRASHES: tuple[tuple[tuple[str, ...], str | None, str | None, str], ...] = ()
"""Inputs known to escape as a traceback (exception kinds, function in the traceback, text of the
message, cause). Empty: every input found so far ends as a refusal or a clean run; a new find goes
here, with a pinned case in ``test_inputs_that_once_crashed_end_cleanly``, until it is fixed."""


def _known(err: BaseException) -> str | None:
    frames = {f.name for f in traceback.extract_tb(err.__traceback__)}
    for kinds, function, text, cause in KNOWN_CRASHES:
        if (
            type(err).__name__ in kinds
            and (function is None or function in frames)
            and (text is None or text in str(err))
        ):
            return cause
    return None


def validate_or_run(source: Path, text: str, out: Path) -> str:
    """Parse ``text`` as if it were ``source`` and run it briefly; returns the outcome.

    Fails the test on any exception other than the documented bad-input ones (and the
    :data:`KNOWN_CRASHES`).
    """
    try:
        return _validate_or_run(source, text, out)
    except Exception as err:
        if _known(err) is None:
            raise
        return "known crash"


def _validate_or_run(source: Path, text: str, out: Path) -> str:
    try:
        scenario = parse_scenario(text, path=source, display=DISPLAY)
    except ScenarioError as err:
        check_issues(err, text)
        return "refused"
    short = _short(scenario)
    if short is None:
        return "valid, too long to run"
    try:
        result = run_scenario(short, out, quiet=True)
    except ScenarioError as err:
        # the controller rejected a value the schema let through; the runner names the file
        # by its path (Scenario keeps no display name)
        check_issues(err, text, display=str(source))
        return "refused by the controller"
    except OutputNotWritable as err:  # [recording] path names something unwritable
        assert str(err)
        return "unwritable output"
    check_run(result)
    return result.status


# ------------------------------------------------------------------------------- properties
FUZZ = settings(
    max_examples=EXAMPLES,
    deadline=None,
    derandomize=DERANDOMIZE,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)


@FUZZ
@given(case=mutated())
def test_mutated_scenario_is_refused_with_lines_or_runs(
    case: tuple[Path, dict[str, Any], list[str]], tmp_path: Path
) -> None:
    source, data, _ = case
    text = to_toml(data)
    validate_or_run(source, text, tmp_path)


@FUZZ
@given(case=mutated(kinds=("scale",)))
def test_extreme_numbers_are_refused_with_lines_or_run(
    case: tuple[Path, dict[str, Any], list[str]], tmp_path: Path
) -> None:
    """Well-typed but extreme numbers (negated, zeroed, ×1e-9 … ×1e300): these pass the type
    checks and reach the robot, the trajectory and the controller."""
    source, data, _ = case
    validate_or_run(source, to_toml(data), tmp_path)


@FUZZ
@given(
    source=st.sampled_from(SCENARIO_FILES),
    cut=st.floats(min_value=0.0, max_value=1.0),
    junk=st.text(alphabet=st.characters(codec="utf-8"), max_size=12),
)
def test_garbage_toml_is_refused_with_a_line(
    source: Path, cut: float, junk: str, tmp_path: Path
) -> None:
    """A file cut anywhere with garbage appended: refused with a line, or (cut at a line end,
    harmless junk) valid and runs."""
    text = SCENARIO_TEXTS[source]
    text = text[: int(cut * len(text))] + junk
    validate_or_run(source, text, tmp_path)


# ------------------------------------------------------------------------------- fixed cases
def _shipped(name: str) -> dict[str, Any]:
    return tomllib.loads(SCENARIO_TEXTS[SCENARIOS / f"{name}.toml"])


def _refused(name: str, data: dict[str, Any]) -> list[str]:
    """The issues of the mutated ``name`` scenario; fails if it is accepted."""
    text = to_toml(data)
    with pytest.raises(ScenarioError) as info:
        parse_scenario(text, path=SCENARIOS / f"{name}.toml", display=DISPLAY)
    check_issues(info.value, text)
    return [str(i) for i in info.value.issues]


def _set(data: dict[str, Any], dotted: str, value: Any) -> dict[str, Any]:
    *head, last = dotted.split(".")
    d = data
    for p in head:
        d = d.setdefault(p, {})
    d[last] = value
    return data


def _drop(data: dict[str, Any], dotted: str) -> dict[str, Any]:
    *head, last = dotted.split(".")
    d = data
    for p in head:
        d = d[p]
    del d[last]
    return data


@pytest.mark.parametrize(
    ("name", "dotted", "value", "where"),
    [
        ("kntu_static100", "physics.timestep", 0.0, "physics.timestep"),
        ("kntu_static100", "physics.timestep", math.nan, "physics.timestep"),
        ("kntu_static100", "duration", math.inf, "duration"),
        ("kntu_static100", "duration", -1.0, "duration"),
        ("kntu_oscillation100", "robot.overrides.payload_mass", -5.0, "payload_mass"),
        ("kntu_oscillation100", "controller.command", [], "controller.command"),
        ("kntu_oscillation100", "controller.command", [100.0] * 7, "controller.command"),
        ("kntu_oscillation100", "controller.command", [-1.0] * 8, "controller.command"),
        ("kntu_lspb_qp", "controller.tension.t_min", 2000.0, "controller.tension"),
        ("kntu_lspb_qp", "initial.orientation", [0.0, 0.0, 0.0, 0.0], "initial.orientation"),
        ("trevisani2006_line", "initial.position", [], "initial.position"),
        ("trevisani2006_line", "controller.kp", "289", "controller.kp"),
        ("trevisani2006_line", "controller.bogus", 1.0, "controller.bogus"),
        ("trevisani2006_line", "control.period", 0.0015, "control.period"),
        ("khosravi2011_setpoint", "controller.kp", -3000.0, "controller.kp"),
        ("khosravi2011_setpoint", "physics.integrator", "leapfrog", "physics.integrator"),
        ("khosravi2011_setpoint", "robot.name", "no_such_robot", "robot.name"),
        ("trevisani2006_circle", "recording.rate", 7.0, "recording.rate"),
        ("trevisani2006_circle", "duration", 10**400, "duration"),
    ],
)
def test_bad_value_is_refused_at_its_field(name: str, dotted: str, value: Any, where: str) -> None:
    issues = _refused(name, _set(_shipped(name), dotted, value))
    assert any(where in i for i in issues), issues


@pytest.mark.parametrize(
    ("name", "dotted"),
    [
        ("kntu_static100", "duration"),
        ("kntu_static100", "robot"),
        ("kntu_static100", "robot.name"),
        ("kntu_static100", "controller"),
        ("kntu_static100", "controller.type"),
        ("khosravi2011_setpoint", "controller.kp"),
        ("trevisani2006_step", "trajectory.type"),
    ],
)
def test_removed_required_key_is_refused(name: str, dotted: str) -> None:
    issues = _refused(name, _drop(_shipped(name), dotted))
    assert any(dotted.split(".")[-1] in i for i in issues), issues


def test_huge_duration_is_valid_and_runs_when_cut(tmp_path: Path) -> None:
    """A 1e12 s scenario is valid input (10^15 control periods); `--duration` cuts it."""
    data = _set(_shipped("kntu_oscillation100"), "duration", 1e12)
    scenario = parse_scenario(
        to_toml(data), path=SCENARIOS / "kntu_oscillation100.toml", display=DISPLAY
    )
    assert scenario.n_periods == round(1e12 / scenario.period)
    result = run_scenario(scenario.with_duration(0.01), tmp_path, quiet=True)
    check_run(result)
    assert result.status == "completed"
    assert result.summary["control_steps"] == 10


def test_duration_that_is_not_a_multiple_is_refused() -> None:
    scenario = parse_scenario(SCENARIO_TEXTS[SCENARIOS / "kntu_static100.toml"])
    for bad in (0.0, -0.002, 0.003, 1e-300, math.nan):
        with pytest.raises(ScenarioError):
            scenario.with_duration(bad)


_HUGE_INT = 10**400  # TOML allows 64-bit integers only; tomllib reads any


@pytest.mark.parametrize(
    ("name", "dotted", "value", "duration"),
    [
        ("trevisani2006_line", "controller.kd", _HUGE_INT, None),
        ("trevisani2006_line", "trajectory.end", [_HUGE_INT, 0.3], None),
        ("khosravi2011_setpoint", "controller.kv", [_HUGE_INT] * 4, None),
        ("trevisani2006_line", "duration", 1e308, None),
        ("kntu_static100", "duration", 1.0, math.inf),
        ("trevisani2006_line", "trajectory.end", [0.3, 1e308], 0.01),
        ("trevisani2006_circle", "initial.position", [-0.02, 1.0], 0.01),
        ("trevisani2006_circle", "initial.position", [1e308, 0.1], 0.01),
        ("kntu_lspb_qp", "trajectory.end", [3e299, 0.3, 0.3], 0.01),
    ],
    ids=[
        "gain-int-1e400",
        "position-int-1e400",
        "gain-list-int-1e400",
        "duration-1e308",
        "duration-flag-inf",
        "trajectory-end-1e308",
        "initial-position-unreachable",
        "initial-position-1e308",
        "spatial-trajectory-end-3e299",
    ],
)
def test_inputs_that_once_crashed_end_cleanly(
    name: str, dotted: str, value: Any, duration: float | None, tmp_path: Path
) -> None:
    """Refused with lines, or a run that ends as runs end (each of these once escaped as a
    traceback: integers beyond 64 bits, step ratios beyond the float range, references so far
    away that the controller's numbers overflow, initial poses out of reach)."""
    text = to_toml(_set(_shipped(name), dotted, value))
    try:
        scenario = parse_scenario(text, path=SCENARIOS / f"{name}.toml", display=DISPLAY)
        if duration is not None:
            scenario = scenario.with_duration(duration)
    except ScenarioError as err:
        check_issues(err, text, display="--duration" if duration == math.inf else DISPLAY)
        return
    try:
        result = run_scenario(scenario, tmp_path, quiet=True)
    except ScenarioError as err:  # refused once the robot is built (the initial pose)
        check_issues(err, text, display=str(SCENARIOS / f"{name}.toml"))
        return
    check_run(result)


def test_unreachable_target_counts_infeasible_steps(tmp_path: Path) -> None:
    """A step to (1.0, 1.0) m, far outside cddr_scara's frame: the LP of eqs. 27-28 has no
    solution within the torque limit, so the least-violation torques are flagged infeasible on
    every step; the run goes on, the summary counts the steps and each record says so."""
    data = _shipped("trevisani2006_step")
    data["trajectory"]["end"] = [1.0, 1.0]
    scenario = parse_scenario(
        to_toml(data), path=SCENARIOS / "trevisani2006_step.toml", display=DISPLAY
    )
    result = run_scenario(scenario.with_duration(0.02), tmp_path, quiet=True)
    check_run(result)
    steps = result.summary["control_steps"]
    infeasible = result.summary["infeasible_tension_steps"]
    assert steps == 20, result.message
    assert infeasible == steps
    with result.path.open("rb") as f:
        statuses = [
            json.loads(message.data)["solver_status"]
            for _, _, message in make_reader(f).iter_messages(topics=["/cablesim/state"])
        ]
    # the last record is the final state under the last command: every record is infeasible
    assert len(statuses) == steps + 1
    assert all(s != "optimal" for s in statuses), statuses


def test_pose_outside_the_workspace_is_counted_not_fatal(tmp_path: Path) -> None:
    """kntu_lspb_qp turned 10 degrees about x instead of y: the scenario's own comment says this
    end pose is outside the wrench-feasible workspace. Held there, the QP cannot keep every
    tension in [10, 1000] N; the run must finish with the steps counted."""
    data = _shipped("kntu_lspb_qp")
    quat_x = [math.cos(math.radians(5.0)), math.sin(math.radians(5.0)), 0.0, 0.0]
    data["initial"]["position"] = [0.3, 0.3, 0.3]
    data["initial"]["orientation"] = quat_x
    data["trajectory"] = {
        "type": "hold",
        "position": [0.3, 0.3, 0.3],
        "orientation": quat_x,
    }
    data["compare"]["enabled"] = False
    scenario = parse_scenario(to_toml(data), path=SCENARIOS / "kntu_lspb_qp.toml")
    result = run_scenario(scenario.with_duration(0.01), tmp_path, quiet=True)
    check_run(result)
    assert result.summary["infeasible_tension_steps"] > 0, result.summary


# ------------------------------------------------------------------------------- command line
def cli(*args: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [*CABLESIM, *args], capture_output=True, text=True, timeout=CLI_TIMEOUT, cwd=cwd
    )


def _write(tmp_path: Path, data: dict[str, Any] | str) -> Path:
    text = data if isinstance(data, str) else to_toml(data)
    path = tmp_path / "fuzz.toml"
    path.write_text(text)
    return path


@pytest.mark.parametrize(
    ("case", "expect"),
    [
        ("garbage", 2),
        ("nan_timestep", 2),
        ("several_problems", 2),
        ("negative_duration_flag", 2),
        ("unreachable", 0),
    ],
)
def test_command_line_exit_codes_and_no_traceback(case: str, expect: int, tmp_path: Path) -> None:
    args: list[str] = []
    if case == "garbage":
        path = _write(tmp_path, 'duration = 1.0\n[robot\nname = "kntu_cdrpm"\n\x7f = ]]\n')
    elif case == "nan_timestep":
        path = _write(tmp_path, _set(_shipped("kntu_static100"), "physics.timestep", math.nan))
    elif case == "several_problems":
        data = _set(_shipped("kntu_static100"), "physics.timestep", -1.0)
        _set(data, "initial.bogus", 1)
        _set(data, "controller.schedule", [])
        path = _write(tmp_path, data)
    elif case == "negative_duration_flag":
        path = _write(tmp_path, _shipped("kntu_static100"))
        args = ["--duration", "-0.5"]
    else:
        data = _shipped("trevisani2006_step")
        data["trajectory"]["end"] = [1.0, 1.0]
        path = _write(tmp_path, data)
        args = ["--duration", "0.01"]
    proc = cli("run", str(path), "--out", str(tmp_path / "out"), *args, cwd=tmp_path)
    assert "Traceback" not in proc.stderr, proc.stderr
    assert proc.returncode == expect, (proc.returncode, proc.stderr)
    if expect == 2:
        lines = proc.stderr.strip().splitlines()
        assert lines, "exit 2 without a message"
        display = "--duration" if case == "negative_duration_flag" else str(path)
        n_lines = path.read_text().count("\n") + 1
        for line in lines:
            m = ISSUE_LINE.match(line)
            assert m is not None and m["file"] == display, line
            assert 1 <= int(m["line"]) <= n_lines, line
        if case == "several_problems":
            assert len(lines) >= 3, lines
    else:
        assert re.search(r"infeasible-tension steps\s*│?\s*10\b", proc.stdout), proc.stdout


# --------------------------------------------------------- trajectory and controller tables
#: the tables whose fields the plug-ins' config models check (every controller type and every
#: trajectory type of the shipped scenarios, and the plug-in example's controller)
PLUGIN_TABLES = ("trajectory", "controller")
PLUGIN_EXAMPLE = REPO / "examples" / "sliding_mode.toml"
PLUGIN_SOURCES = [*SCENARIO_FILES, PLUGIN_EXAMPLE]
SCENARIO_TEXTS[PLUGIN_EXAMPLE] = PLUGIN_EXAMPLE.read_text()
load_plugin(REPO / "examples" / "sliding_mode.py")
#: values of the wrong type where a number goes: numbers written as strings, booleans, tables,
#: lists of strings or booleans
wrong_types = st.one_of(
    st.sampled_from(["0.1", "0", "1.4", "-0.2", "1e3", "nan"]),
    # strings the TOML writer can spell (json.dumps escapes characters beyond the BMP as
    # surrogate pairs, which TOML refuses: that would test the TOML reader, not the field)
    st.text(alphabet=st.characters(max_codepoint=0xFFFF, exclude_categories=("Cs",)), max_size=6),
    st.booleans(),
    st.builds(dict),
    st.dictionaries(st.sampled_from(["value", "x"]), st.floats(0, 1), min_size=1, max_size=2),
    st.lists(st.booleans(), min_size=1, max_size=4),
    st.lists(st.sampled_from(["0.1", "1", "x"]), min_size=1, max_size=4),
)


def _number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _table_paths(data: dict[str, Any], want: Any) -> list[tuple[Any, ...]]:
    """Paths below the plug-in tables whose value satisfies ``want``."""
    return [
        p
        for p in _paths(data)
        if p[0] in PLUGIN_TABLES and len(p) >= 2 and want(_parent(data, p)[p[-1]])
    ]


def _field(path: tuple[Any, ...]) -> str:
    """``("controller", "schedule", 0, "t")`` → ``"controller.schedule"``: the field whose
    check must report the problem."""
    from cablesim.scenario import format_path

    return format_path(path[:2])


@st.composite
def wrongly_typed(draw: st.DrawFn) -> tuple[Path, dict[str, Any], tuple[Any, ...]]:
    """(shipped file, its data with one number of a plug-in table replaced, that number's
    path)."""
    source = draw(st.sampled_from(PLUGIN_SOURCES))
    data = tomllib.loads(SCENARIO_TEXTS[source])
    paths = _table_paths(data, _number)
    path = draw(st.sampled_from(paths))
    _parent(data, path)[path[-1]] = draw(wrong_types)
    return source, data, path


@st.composite
def wrongly_shaped(draw: st.DrawFn) -> tuple[Path, dict[str, Any], tuple[Any, ...]]:
    """(shipped file, its data with one list of numbers of a plug-in table one entry short,
    one entry long, or nested one level deeper, that list's path)."""
    source = draw(st.sampled_from(PLUGIN_SOURCES))
    data = tomllib.loads(SCENARIO_TEXTS[source])
    lists = _table_paths(data, lambda v: isinstance(v, list) and v and all(map(_number, v)))
    path = draw(st.sampled_from(lists))
    parent = _parent(data, path)
    value = list(parent[path[-1]])
    change = draw(st.sampled_from(["shorter", "longer", "nested"]))
    parent[path[-1]] = (
        value[:-1]
        if change == "shorter"
        else [*value, value[-1]]
        if change == "longer"
        else [value]
    )
    return source, data, path


@FUZZ
@given(case=wrongly_typed())
def test_wrong_type_in_a_plugin_table_is_refused_at_its_field(
    case: tuple[Path, dict[str, Any], tuple[Any, ...]],
) -> None:
    """A string, boolean, table or list where a number of [trajectory] or [controller] goes is
    never accepted (nothing is coerced): refused, at that field, with its line."""
    source, data, path = case
    text = to_toml(data)
    with pytest.raises(ScenarioError) as info:
        parse_scenario(text, path=source, display=DISPLAY)
    check_issues(info.value, text)
    field = _field(path)
    assert any(i.path.startswith(field) for i in info.value.issues), (field, str(info.value))


@FUZZ
@given(case=wrongly_shaped())
def test_wrong_shape_in_a_plugin_table_is_refused(
    case: tuple[Path, dict[str, Any], tuple[Any, ...]],
) -> None:
    """A list of numbers of [trajectory] or [controller] (a position, a quaternion, a command,
    a gain per DOF, a waypoint) one entry short, one long, or nested: refused within its table."""
    source, data, path = case
    text = to_toml(data)
    with pytest.raises(ScenarioError) as info:
        parse_scenario(text, path=source, display=DISPLAY)
    check_issues(info.value, text)
    assert any(i.path.startswith(path[0]) for i in info.value.issues), str(info.value)


#: the [trajectory] values that once ran with exit 0 (in trevisani2006_circle.toml): (the line
#: as written, the field the refusal names)
UNCHECKED_TRAJECTORY_VALUES = [
    ('center = [-0.2, "0.1"]', "trajectory.center[1]"),
    ('start_angle = "0"', "trajectory.start_angle"),
    ('duration = "1.4"', "trajectory.duration"),
    ("turns = true", "trajectory.turns"),
    ("t0 = true", "trajectory.t0"),
]


@pytest.mark.parametrize(("line", "where"), UNCHECKED_TRAJECTORY_VALUES)
def test_trajectory_value_of_the_wrong_type_exits_2(line: str, where: str, tmp_path: Path) -> None:
    text = SCENARIO_TEXTS[SCENARIOS / "trevisani2006_circle.toml"]
    key = line.split(" =")[0]
    lines = text.splitlines()
    start = lines.index("[trajectory]")
    end = next(i for i in range(start + 1, len(lines)) if lines[i].startswith("["))
    written = next((i for i in range(start + 1, end) if lines[i].startswith(f"{key} =")), None)
    if written is None:  # t0 is not in the file: add it to the table
        written = start + 1
        lines.insert(written, line)
    else:
        lines[written] = line
    path = _write(tmp_path, "\n".join(lines) + "\n")
    proc = cli("run", str(path), "--out", str(tmp_path / "out"), "--duration", "0.01", cwd=tmp_path)
    assert "Traceback" not in proc.stderr, proc.stderr
    assert proc.returncode == 2, (proc.returncode, proc.stdout, proc.stderr)
    assert proc.stderr.startswith(f"{path}:{written + 1}: {where}: Input should be"), proc.stderr
