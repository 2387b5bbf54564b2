"""Commands that take a robot take its description file too (built into the cache on first use):
`cablesim workspace robots/X.toml`, `cablesim render robots/X.toml`,
`Robot.load("robots/X.toml")`."""

from __future__ import annotations

import os
import subprocess
from pathlib import Path

import pytest
from conftest import CABLESIM, REPO

DESCRIPTION = REPO / "robots" / "planar_winch4.toml"


def _cli(tmp_path: Path, *args: str) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "CABLESIM_CACHE": str(tmp_path / "cache"), "MUJOCO_GL": "egl"}
    return subprocess.run(
        [*CABLESIM, *args], cwd=tmp_path, env=env, capture_output=True, text=True, timeout=300
    )


def test_workspace_of_a_description_file(tmp_path: Path) -> None:
    done = _cli(tmp_path, "workspace", str(DESCRIPTION), "--grid", "7", "-o", str(tmp_path))
    assert done.returncode == 0, done.stderr
    assert (tmp_path / "planar_winch4_workspace.png").stat().st_size > 0


def test_render_of_a_description_file(tmp_path: Path) -> None:
    still = tmp_path / "still.png"
    done = _cli(tmp_path, "render", str(DESCRIPTION), "-o", str(still))
    assert done.returncode == 0, done.stderr
    assert still.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_a_bad_description_file_is_bad_input(tmp_path: Path) -> None:
    bad = tmp_path / "bad.toml"
    bad.write_text(DESCRIPTION.read_text("utf-8").replace("mass = ", "mass = -", 1), "utf-8")
    done = _cli(tmp_path, "workspace", str(bad), "-o", str(tmp_path))
    assert done.returncode == 2
    assert "Traceback" not in done.stderr
    assert f"{bad}:" in done.stderr and "platform.mass" in done.stderr


def test_robot_load_takes_a_description_file(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from cablesim import Robot

    monkeypatch.setenv("CABLESIM_CACHE", str(tmp_path / "cache"))
    robot = Robot.load(DESCRIPTION)
    assert robot.n_cables == 4 and robot.drive == "rigid_pulley"
