"""Bad robot description files: ``cablesim robot build`` exits 2 with ``FILE:LINE: field: why``
for every problem and no traceback (the CLI run as a subprocess)."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent
ENV = {**os.environ, "PYTHONPATH": str(REPO)}

GOOD = (REPO / "robots" / "planar_point4.toml").read_text()


def build(tmp_path: Path, text: str) -> subprocess.CompletedProcess[str]:
    path = tmp_path / "robot.toml"
    path.write_text(text)
    return subprocess.run(
        [
            sys.executable,
            "-m",
            "cablesim.cli",
            "robot",
            "build",
            str(path),
            "-o",
            str(tmp_path / "out"),
        ],
        capture_output=True,
        text=True,
        timeout=120,
        cwd=tmp_path,
        env=ENV,
    )


def line_of(text: str, fragment: str, occurrence: int = 1) -> int:
    """1-based line of the ``occurrence``-th line containing ``fragment``."""
    hits = [k for k, line in enumerate(text.splitlines(), start=1) if fragment in line]
    return hits[occurrence - 1]


def issues(stderr: str) -> list[tuple[int, str, str]]:
    """(line, field, reason) of each ``FILE:LINE: field: reason`` line; every line must match."""
    out = []
    for raw in stderr.strip().splitlines():
        m = re.match(r"^.*robot\.toml:(\d+): ([^:]+): (.+)$", raw)
        assert m, f"not FILE:LINE: field: why: {raw!r}"
        out.append((int(m.group(1)), m.group(2), m.group(3)))
    return out


def assert_bad(done: subprocess.CompletedProcess[str]) -> list[tuple[int, str, str]]:
    assert done.returncode == 2, done.stderr
    assert "Traceback" not in done.stderr
    assert done.stdout == ""
    return issues(done.stderr)


def test_the_good_file_builds(tmp_path: Path) -> None:
    done = build(tmp_path, GOOD)
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "out" / "planar_point4.xml").is_file()
    assert (tmp_path / "out" / "scene.xml").is_file()
    assert (tmp_path / "out" / "README.md").is_file()


def test_typo_and_negative_mass_are_reported_together(tmp_path: Path) -> None:
    text = GOOD.replace("mass = 2.0", "mass = -2.0").replace("t_min = 5.0", "t_mn = 5.0")
    found = assert_bad(build(tmp_path, text))
    by_field = {f: (line, why) for line, f, why in found}
    assert by_field["platform.mass"][0] == line_of(text, "mass = -2.0")
    assert "greater than 0" in by_field["platform.mass"][1]
    assert by_field["cables.t_mn"][0] == line_of(text, "t_mn = 5.0")
    assert "unknown field" in by_field["cables.t_mn"][1] and "t_min" in by_field["cables.t_mn"][1]


def test_wrong_shapes(tmp_path: Path) -> None:
    text = GOOD.replace("anchor = [1.0, 0.75]", "anchor = [1.0, 0.75, 0.0]").replace(
        "position = [0.1, 0.2]", "position = [0.1]"
    )
    found = assert_bad(build(tmp_path, text))
    by_field = {f: (line, why) for line, f, why in found}
    assert by_field["cable[2].anchor"][0] == line_of(text, "anchor = [1.0, 0.75, 0.0]")
    assert "expected 2 values" in by_field["cable[2].anchor"][1]
    assert by_field["home.position"][0] == line_of(text, "position = [0.1]")


def test_wrong_types(tmp_path: Path) -> None:
    text = GOOD.replace('motion = "2T"', 'motion = "2R"').replace(
        "inertia = [0.002, 0.002, 0.002]", 'inertia = "big"'
    )
    found = assert_bad(build(tmp_path, text))
    fields = {f: line for line, f, _ in found}
    assert fields["motion"] == line_of(text, 'motion = "2R"')
    assert fields["platform.inertia"] == line_of(text, 'inertia = "big"')


def test_anchor_inside_the_platform(tmp_path: Path) -> None:
    # a spatial robot whose platform box spans ±0.15 × ±0.1 × ±0.05 m around the home pose
    text = (REPO / "robots" / "spatial_winch8.toml").read_text()
    bad = text.replace("anchor = [-2.0, -1.5, 0.0]", "anchor = [0.05, 0.02, 1.25]")
    found = assert_bad(build(tmp_path, bad))
    assert [(line, f) for line, f, _ in found] == [
        (line_of(bad, "anchor = [0.05, 0.02, 1.25]"), "cable[6].anchor")
    ]
    assert "inside the platform" in found[0][2]


def test_fewer_cables_than_dof(tmp_path: Path) -> None:
    head, _, _ = GOOD.partition("[[cable]]")
    text = (
        head
        + "[[cable]]\nanchor = [-1.0, -0.75]\nattachment = [0.0, 0.0]\n"
        + ("\n[home]\nposition = [0.1, 0.2]\n")
    )
    found = assert_bad(build(tmp_path, text))
    ((line, f, why),) = found
    assert f == "cable" and line == line_of(text, "[[cable]]")
    assert "at least 2 cables" in why


def test_home_outside_the_workspace(tmp_path: Path) -> None:
    # above the frame's top edge (y = 0.75 m) no cable can pull the point up against gravity
    text = GOOD.replace("position = [0.1, 0.2]", "position = [0.1, 0.9]")
    found = assert_bad(build(tmp_path, text))
    ((line, f, why),) = found
    assert (line, f) == (line_of(text, "position = [0.1, 0.9]"), "home.position")
    assert "not wrench-feasible" in why and "misses the weight" in why
    assert "lower bound" in why


def test_not_toml(tmp_path: Path) -> None:
    text = GOOD.replace("mass = 2.0", "mass = = 2.0")
    done = build(tmp_path, text)
    assert done.returncode == 2 and "Traceback" not in done.stderr
    assert re.match(rf"^.*robot\.toml:{line_of(text, 'mass = = 2.0')}: invalid TOML", done.stderr)


@pytest.mark.parametrize(
    ("old", "new", "field"),
    [
        ('type = "force"', 'type = "winch"', "drive.radius"),
        ('model = "rigid"', 'model = "elastic"', "cables.model"),
    ],
)
def test_drive_and_cable_model_must_fit(tmp_path: Path, old: str, new: str, field: str) -> None:
    found = assert_bad(build(tmp_path, GOOD.replace(old, new)))
    assert field in {f for _, f, _ in found}
