"""The run's metadata in its log: robot, rates, scenario, package versions and git revision at
the start; the counts of the summary at the end."""

from __future__ import annotations

import functools
import subprocess
from importlib import metadata as importlib_metadata
from pathlib import Path
from typing import TYPE_CHECKING, Any

from cablesim.runner.tracking import _Stats
from cablesim.scenario import Scenario

if TYPE_CHECKING:
    from cablesim.robot import Robot

__all__ = ["RUN_METADATA_NAME"]

_VERSIONED_PACKAGES = ("cablesim", "mujoco", "numpy", "scipy", "qpsolvers", "daqp", "numba")


#: name of the metadata record written at the end of the log with the run's counts
RUN_METADATA_NAME = "cablesim_run"


@functools.lru_cache(maxsize=1)
def _versions() -> dict[str, str]:
    # read once per process: the modules this process has loaded do not change with a later
    # install (and a sweep's worker runs many cases)
    out = {}
    for name in _VERSIONED_PACKAGES:
        try:
            out[f"{name}_version"] = importlib_metadata.version(name)
        except importlib_metadata.PackageNotFoundError:
            out[f"{name}_version"] = "not installed"
    return out


def _git_revision() -> str | None:
    """The package's git revision (``+dirty`` with uncommitted changes), or None outside a repo."""
    here = Path(__file__).resolve().parent
    try:
        rev = subprocess.run(
            ["git", "-C", str(here), "rev-parse", "HEAD"],
            capture_output=True,
            text=True,
            timeout=5,
            check=False,
        )
        if rev.returncode != 0:
            return None
        dirty = subprocess.run(
            ["git", "-C", str(here), "status", "--porcelain", "--untracked-files=no"],
            capture_output=True,
            text=True,
            timeout=5,
            check=False,
        )
    except (OSError, subprocess.SubprocessError):
        return None
    return rev.stdout.strip() + ("+dirty" if dirty.stdout.strip() else "")


def _metadata(
    scenario: Scenario, robot: Robot, engine: str, controller: str | None = None
) -> dict[str, str]:
    meta = {
        "robot": robot.name,
        "robot_file": str(scenario.robot_path),
        "drive": robot.drive,
        "task": robot.task,
        "n_cables": str(robot.n_cables),
        "cable_names": ",".join(robot.cable_names),
        "timestep": repr(robot.timestep),
        "integrator": robot.integrator,
        "control_period": repr(scenario.period),
        "steps_per_period": str(scenario.steps_per_period),
        "record_period": repr(scenario.period * scenario.record_every),
        "duration": repr(scenario.duration),
        "scenario": scenario.name,
        "controller": controller or scenario.controller_type,
        "control_loop": engine,
        **_versions(),
    }
    rev = _git_revision()
    if rev is not None:
        meta["git_revision"] = rev
    return meta


def _run_counts(status: str, stats: _Stats, program: Any, out: Any) -> dict[str, str]:
    """The ``cablesim_run`` metadata written at the end of the log: the counts of the summary,
    so that the log says what the summary said."""
    return {
        "status": status,
        "control_steps": str(stats.periods),
        "infeasible_tension_steps": str(stats.infeasible),
        "infeasible_final_record": str(_final_record_flagged(status, program, out)).lower(),
    }


def _final_record_flagged(status: str, program: Any, out: Any) -> bool:
    """Whether the log's final record (the final state under the last command, written when the
    run completes) carries an infeasible tension status: the log then flags one record more
    than the control periods the summary counts."""
    if status != "completed":
        return False
    if program is not None:
        return not bool(program.output.feasible[0])
    return out is not None and not getattr(out, "feasible", True)
