"""Sweep file checks: every problem at once, each as ``FILE:LINE: path: why``, through the
scenario's own issue and locator classes.

The expected lines are where the test's own text writes the offending key or value (found by a
marker string), not what the checker reported before.
"""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest
from conftest import CABLESIM, SCENARIOS

from cablesim.scenario import ScenarioError, ScenarioIssue, TomlLocator
from cablesim.sweep import SweepError, load_sweep, parse_sweep
from cablesim.sweep.spec import Distribution

STEP = SCENARIOS / "trevisani2006_step.toml"

# (marker on the offending line, path as the sweep writes it, start of the reason)
PROBLEMS = [
    ("extra = 1", "extra", "unknown field; expected one of: base, grid, random, run"),
    ('"controller.kp" = 4', 'grid."controller.kp"', "expected a list of values, got int 4"),
    ('"recording.path"', 'grid."recording.path"', "set by the sweep"),
    ("[random]", "random", "missing required field 'samples' (number of random cases)"),
    ("seed = -1", "random.seed", "expected an integer >= 0, got int -1"),
    ('"controller.kd"', 'random."controller.kd"', "expected one distribution"),
    ('"controller.kv"', 'random."controller.kv"', "expected one distribution"),
    ("choice = []", 'random."controller.ks".choice', "expected a non-empty list of values"),
    ("normal", 'random."controller.kq".normal', "unknown distribution; expected one of: "),
    ("workers = 0", "run.workers", "expected an integer >= 1, got int 0"),
    ('duration = "1"', "run.duration", "expected a number of seconds > 0, got str '1'"),
    ('out = ""', "run.out", "expected a folder path, got str ''"),
    ("compare = 1", "run.compare", "expected true or false, got int 1"),
    ("speed = 3", "run.speed", "unknown field; expected one of: workers, duration, out, compare"),
]

BAD = f"""\
base = "{STEP.as_posix()}"
extra = 1
[grid]
"controller.kp" = 4
"recording.path" = ["x"]
[random]
seed = -1
"controller.kd" = {{ uniform = [1, 2], choice = [1] }}
"controller.kv" = 5
"controller.ks" = {{ choice = [] }}
"controller.kq" = {{ normal = [1, 2] }}
[run]
workers = 0
duration = "1"
out = ""
compare = 1
speed = 3
"""


def line_of(text: str, marker: str) -> int:
    (line,) = [k + 1 for k, row in enumerate(text.splitlines()) if marker in row]
    return line


def expected_lines(sweep: Path) -> list[tuple[str, str]]:
    return [
        (f"{sweep}:{line_of(BAD, marker)}: {path}: ", reason) for marker, path, reason in PROBLEMS
    ]


def test_every_problem_is_reported_at_its_line(tmp_path: Path) -> None:
    sweep = tmp_path / "bad.toml"
    sweep.write_text(BAD)
    with pytest.raises(SweepError) as info:
        load_sweep(sweep)
    issues = info.value.issues
    # the scenario's own classes: one issue type and one error family for every TOML input
    assert isinstance(info.value, ScenarioError)
    assert all(type(i) is ScenarioIssue for i in issues)
    got = [str(i) for i in issues]
    assert len(got) == len(PROBLEMS), "\n".join(got)
    for start, reason in expected_lines(sweep):
        assert any(g.startswith(start + reason) for g in got), (start + reason, got)


def test_every_problem_on_the_command_line_exit_2(tmp_path: Path) -> None:
    sweep = tmp_path / "bad.toml"
    sweep.write_text(BAD)
    proc = subprocess.run(
        [*CABLESIM, "sweep", str(sweep), "--out", str(tmp_path / "out")],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == len(PROBLEMS)
    for start, reason in expected_lines(sweep):
        assert sum(row.startswith(start + reason) for row in lines) == 1, (start, lines)
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize(
    ("text", "marker", "path", "reason"),
    [
        ("base = 3\n[grid]\nduration = [0.1]\n", "base", "base", "expected the path of a"),
        ('grid = 3\nbase = "x"\n', "grid", "grid", "expected a table, got int 3"),
        (
            '[random]\nsamples = true\n"duration" = { choice = [0.1] }\n',
            "samples",
            "random.samples",
            "expected an integer >= 1, got bool True",
        ),
        (
            '[random]\nsamples = 2\n"kp" = { uniform = [1, "2"] }\n',
            "uniform",
            "random.kp.uniform",
            "expected [lo, hi], two finite numbers",
        ),
    ],
)
def test_single_problems(text: str, marker: str, path: str, reason: str) -> None:
    with pytest.raises(SweepError) as info:
        parse_sweep(text, display="s.toml")
    start = f"s.toml:{line_of(text, marker)}: {path}: {reason}"
    assert any(str(i).startswith(start) for i in info.value.issues), str(info.value)


def test_a_good_sweep_reads_back_as_written(tmp_path: Path) -> None:
    sweep = tmp_path / "good.toml"
    sweep.write_text(
        f'base = "{STEP.as_posix()}"\n'
        '[grid]\n"controller.kp" = [289.0, 300.0]\n'
        "[random]\nsamples = 4\nseed = 7\n"
        '"controller.kd" = { loguniform = [10, 40] }\n'
        '"controller.torque_limit" = { choice = [15.0, 20.0] }\n'
        '[run]\nworkers = 2\nduration = 0.1\nout = "res"\ncompare = true\n'
    )
    spec = load_sweep(sweep)
    assert isinstance(spec.locator, TomlLocator)
    assert spec.base_path == STEP
    assert spec.grid == {"controller.kp": [289.0, 300.0]}
    assert spec.random is not None
    assert (spec.random.samples, spec.random.seed) == (4, 7)
    assert spec.random.fields == {
        "controller.kd": Distribution("loguniform", (10.0, 40.0)),
        "controller.torque_limit": Distribution("choice", (15.0, 20.0)),
    }
    run = spec.run
    assert (run.workers, run.duration, run.out, run.compare) == (2, 0.1, tmp_path / "res", True)
    assert spec.fields == ("controller.kp", "controller.kd", "controller.torque_limit")
