"""Paths and fixtures the test modules share.

Every path is absolute, anchored at this file, so a test collects and runs the same from any
working directory (``cd /tmp && python -m pytest /path/to/tests/test_x.py``). Test modules
import the constants (``from conftest import SCENARIO_FILES``) where a parametrisation needs
them at collection time, and take the fixtures otherwise.
"""

from __future__ import annotations

import sys
from pathlib import Path

import pytest
from hypothesis.configuration import set_hypothesis_home_dir

__all__ = [
    "ASSETS",
    "CABLESIM",
    "DOCS",
    "REPO",
    "SCENARIOS",
    "SCENARIO_FILES",
    "TOOLS",
    "scenario_path",
]

#: the repository root (the folder holding ``pyproject.toml``)
REPO = Path(__file__).resolve().parents[1]
#: the shipped scenario files
SCENARIOS = REPO / "scenarios"
#: the robot models (MJCF) by robot name
ASSETS = REPO / "assets"
#: benchmarks and helper scripts
TOOLS = REPO / "tools"
#: the documentation
DOCS = REPO / "docs"
#: every shipped scenario file, sorted by name
SCENARIO_FILES: list[Path] = sorted(SCENARIOS.glob("*.toml"))
#: the command line, run with this interpreter
CABLESIM = [sys.executable, "-m", "cablesim.cli"]

# hypothesis keeps its example database beside the tests, not in the working directory
set_hypothesis_home_dir(REPO / ".hypothesis")


def scenario_path(name: str) -> str:
    """The absolute path of the shipped scenario ``name`` (with or without ``.toml``)."""
    path = SCENARIOS / (name if name.endswith(".toml") else f"{name}.toml")
    if not path.is_file():
        raise FileNotFoundError(f"no shipped scenario {path}; the files are {SCENARIO_FILES}")
    return str(path)


@pytest.fixture(scope="session")
def repo() -> Path:
    """:data:`REPO`."""
    return REPO


@pytest.fixture(scope="session")
def scenarios_dir() -> Path:
    """:data:`SCENARIOS`."""
    return SCENARIOS


@pytest.fixture(scope="session")
def assets_dir() -> Path:
    """:data:`ASSETS`."""
    return ASSETS
