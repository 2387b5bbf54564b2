"""Paths and fixtures the test modules share.

Every path is absolute, anchored at this file, so a test collects and runs the same from any
working directory (``cd /tmp && python -m pytest /path/to/tests/test_x.py``). Test modules
import the constants (``from conftest import SCENARIO_FILES``) where a parametrisation needs
them at collection time, and take the fixtures otherwise.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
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
    "assert_same_logs",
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


def assert_same_logs(a: Any, b: Any, tolerance: Mapping[str, float], default: float) -> None:
    """Two logs (:func:`cablesim.recording.read_mcap`) hold the same records: the same number, at
    the same times, with the same fields; each numeric field within ``tolerance[field]`` (else
    ``default``) in absolute terms (NaN where the other is NaN), every other field equal."""
    assert len(a) == len(b)
    np.testing.assert_array_equal(a.t, b.t)
    assert sorted(a.fields) == sorted(b.fields)
    for field in sorted(a.fields):
        x, y = np.asarray(a[field]), np.asarray(b[field])
        if x.dtype.kind not in "fi":
            assert (x == y).all(), field
            continue
        tol = tolerance.get(field, default)
        np.testing.assert_allclose(x, y, rtol=0.0, atol=tol, equal_nan=True, err_msg=field)


def spool_cable_force(robot: Any) -> np.ndarray:
    """MuJoCo's tension of each cable that runs from a spool slide ``winch_<i>`` [N], shape (m,):
    the tendon's spring and damper act on its spool slide alone, qfrc_spring + qfrc_damper =
    −J_tendon,slide · T there, besides the slide's own joint damping −d·ṡ (which is taken out).
    An independent reference for a drive's tension law: MuJoCo's own passive forces."""
    model, data = robot.model, robot.data
    dense = np.zeros((model.ntendon, model.nv))
    mujoco.mju_sparse2dense(
        dense, data.ten_J, model.ten_J_rownnz, model.ten_J_rowadr, model.ten_J_colind
    )
    want = np.empty(robot.n_cables)
    for i in range(robot.n_cables):
        dof = int(model.joint(f"winch_{i + 1}").dofadr[0])
        tendon_force = (
            data.qfrc_spring[dof] + data.qfrc_damper[dof] + model.dof_damping[dof] * data.qvel[dof]
        )
        want[i] = -tendon_force / dense[model.tendon(f"cable_{i + 1}").id, dof]
    return want


def _first_chunks(slow: list[pytest.Item], fast: list[pytest.Item], workers: int) -> list[Any]:
    """The order for xdist's load scheduling on ``workers`` workers: it hands each worker one
    run of consecutive tests first (``len(items) // workers // 4`` of them, xdist 3's
    ``LoadScheduling.schedule``) and the rest as they finish. The slow tests are dealt to those
    runs in turn, in their order (so the long compiles of both halves start at once), fast
    tests fill each run, in order; slow tests that do not fit come next, then the other fast
    ones."""
    size = max((len(slow) + len(fast)) // workers // 4, 2)
    runs: list[list[pytest.Item]] = [slow[w::workers][:size] for w in range(workers)]
    rest = [item for w in range(workers) for item in slow[w::workers][size:]]
    queue = iter(fast)
    for run in runs:
        run.extend(item for _, item in zip(range(size - len(run)), queue, strict=False))
    return [item for run in runs for item in run] + rest + list(queue)


@pytest.hookimpl(trylast=True)
def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """The tests marked ``slow`` first, in their collection order, then the others: the long
    ones start early and the short ones fill in at the end, instead of one worker running a long
    test alone after the other has run out of work. Under ``-n`` (xdist's load scheduling,
    which gives each worker a run of consecutive tests first) the slow tests are shared among
    the workers' first runs (:func:`_first_chunks`): in one run, one worker would take them all
    (a module-scoped fixture of slow tests is then set up on each worker).
    The other tests keep their order, so that those which run the compiled loop on a cold
    kernel cache still come after the kernel tests that compile it. Last of the hooks, so that
    pytest's grouping of the tests that share a module-scoped fixture holds within each part
    (the sort is stable)."""
    items.sort(key=lambda item: item.get_closest_marker("slow") is None)
    workers = int(os.environ.get("PYTEST_XDIST_WORKER_COUNT", "1"))
    if workers > 1:
        slow = [item for item in items if item.get_closest_marker("slow") is not None]
        items[:] = _first_chunks(slow, items[len(slow) :], workers)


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
