"""docs/your-robot.md runs as written: every ``$ cablesim …`` command of its console blocks, in
order, with the output the page shows.

The commands run as ``python -m cablesim.cli ARGS`` (the ``cablesim`` entry point is that module's
``main``) in a temporary folder that holds copies of the files they read (description files, the
scenario) and the two broken description files the page describes, so every output lands under
that folder's ``out/``. Each command's exit code and each stable line of its output are checked
against the page; lines that vary with the machine (wall time, real-time factor, timings, the
GL backend) are skipped or cut, and floating-point results are compared to the digits the page
shows.
"""

from __future__ import annotations

import math
import os
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOC = ROOT / "docs" / "your-robot.md"

#: the repository files the page's commands read, copied to the same relative paths
INPUTS = (
    "robots/planar_winch4.toml",
    "robots/planar_point4.toml",
    "robots/spatial_winch8.toml",
    "robots/skycam4.toml",
    "examples/planar_winch4_circle.toml",
)

#: the broken files of the page's "errors" part: robots/planar_point4.toml with the edits the page
#: names, as (old line start, new line) pairs
BROKEN = {
    "bad.toml": [('motion = "2T"', 'motion = "2R"'), ("mass = 2.0 ", "mass = -2.0")],
    "bad2.toml": [("position = [0.1, 0.2]", "position = [0.1, 0.9]")],
}

#: summary rows that depend on the machine's speed, not on the simulation: not compared
TIMING_ROWS = {"wall time [s]", "real-time factor"}

#: relative tolerance of a numeric summary row against the page: the page shows 4–6 significant
#: digits (rounding error ≤ 5e-4 relative on 4 digits); the simulation itself is deterministic, so
#: anything beyond rounding means the result changed
NUMBER_REL_TOL = 1e-3

#: the build's own bound on the home keyframe's net generalised force [N] (a larger residual fails
#: the build); the residual itself is round-off and differs between machines
RESIDUAL_MAX = 1e-6

RESIDUAL_PREFIX = "home net generalised force (mj_forward):"
NUMBER = re.compile(r"^[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$")


def console_steps(text: str) -> list[tuple[str, list[str]]]:
    """(command line after ``$ ``, the output lines shown after it) of every console block."""
    steps: list[tuple[str, list[str]]] = []
    for block in re.findall(r"^```console\n(.*?)^```", text, flags=re.S | re.M):
        for line in block.splitlines():
            if line.startswith("$ "):
                steps.append((line[2:], []))
            elif steps:
                steps[-1][1].append(line)
    return steps


def split_output(lines: list[str]) -> tuple[list[str], dict[str, str]]:
    """(the plain lines, the summary table's rows {label: value}) of one command's output; a
    table row that wraps continues the label above it."""
    plain: list[str] = []
    rows: dict[str, str] = {}
    last = None
    for line in lines:
        s = line.strip()
        if s.startswith("│"):
            cells = [c.strip() for c in s.strip("│").split("│")]
            label, value = cells[0], cells[-1]
            if label:
                rows[label] = value
                last = label
            elif last is not None:
                rows[last] = f"{rows[last]} {value}"
        elif s and s[0] not in "┌├└":
            plain.append(stable(s))
    return plain, rows


def stable(line: str) -> str:
    """A plain output line without what varies between machines."""
    # cablesim workspace: the timing line
    if "µs per pose" in line:
        return "<timing>"
    # cablesim render: "…, camera iso, egl; 4.56 s (23.0 frames/s)": GL backend and timing cut
    m = re.match(r"^(.*, camera \S+), \w+; .*$", line)
    if m:
        return m.group(1)
    if line.startswith(RESIDUAL_PREFIX):
        value = float(line[len(RESIDUAL_PREFIX) :])
        assert abs(value) <= RESIDUAL_MAX, line
        return RESIDUAL_PREFIX
    return line


def same_value(shown: str, got: str) -> bool:
    if NUMBER.match(shown) and NUMBER.match(got):
        return math.isclose(float(shown), float(got), rel_tol=NUMBER_REL_TOL, abs_tol=0.0)
    return shown == got


@pytest.fixture()
def workdir(tmp_path: Path) -> Path:
    for rel in INPUTS:
        (tmp_path / rel).parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(ROOT / rel, tmp_path / rel)
    source = (ROOT / "robots/planar_point4.toml").read_text(encoding="utf-8").splitlines()
    for name, edits in BROKEN.items():
        lines = list(source)
        for old, new in edits:
            hits = [i for i, line in enumerate(lines) if line.startswith(old)]
            assert len(hits) == 1, f"{name}: no single line of planar_point4.toml starts {old!r}"
            assert len(old) == len(new), "an edit keeps the line's comment column"
            lines[hits[0]] = new + lines[hits[0]][len(new) :]
        (tmp_path / name).write_text("\n".join(lines) + "\n", encoding="utf-8")
    return tmp_path


def test_doc_has_the_five_commands() -> None:
    """The main path: build, workspace, closed-loop run, video, plots, in this order."""
    commands = [shlex.split(c)[:2] for c, _ in console_steps(DOC.read_text(encoding="utf-8"))]
    assert [c[1] for c in commands[:5]] == ["robot", "workspace", "run", "render", "plot"]


@pytest.mark.slow
def test_tutorial_commands_run_as_written(workdir: Path) -> None:
    steps = console_steps(DOC.read_text(encoding="utf-8"))
    assert len(steps) >= 5
    env = dict(os.environ, PYTHONPATH=str(ROOT), CABLESIM_CACHE=str(workdir / "cache"))
    for command, shown in steps:
        args = shlex.split(command)
        assert args[0] == "cablesim", command
        proc = subprocess.run(
            [sys.executable, "-m", "cablesim.cli", *args[1:]],
            cwd=workdir,
            env=env,
            capture_output=True,
            text=True,
            timeout=600,
        )
        got = proc.stdout.splitlines() + proc.stderr.splitlines()
        expected_rc = 2 if any(a in BROKEN for a in args) else 0
        assert proc.returncode == expected_rc, f"$ {command}\n{proc.stdout}\n{proc.stderr}"
        shown_plain, shown_rows = split_output(shown)
        got_plain, got_rows = split_output(got)
        assert got_plain == shown_plain, f"$ {command}"
        assert list(got_rows) == list(shown_rows), f"$ {command}: summary rows"
        for label, value in shown_rows.items():
            if label in TIMING_ROWS:
                continue
            assert same_value(value, got_rows[label]), f"$ {command}: {label}: {got_rows[label]}"
    # what the main path promises to leave behind
    out = workdir / "out"
    assert (out / "planar_winch4_workspace.png").stat().st_size > 0
    assert (out / "planar_winch4_circle.mp4").stat().st_size > 0
    assert (out / "plots" / "planar_winch4_circle_position.png").stat().st_size > 0
