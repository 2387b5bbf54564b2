"""Wrench-feasible workspace of cable robots: where the platform can hold (or accelerate) with
every cable tension within its bounds.

    from cablesim.workspace import wrench_feasible_workspace
    result = wrench_feasible_workspace("kntu_cdrpm", grid=21, t_min=1.0, t_max=100.0)
    result.plot("kntu_workspace.png"); result.save("kntu_workspace.npz")

Command line: ``cablesim workspace ROBOT [--grid N] [--t-min N] [--t-max N]
[--orientation RX,RY,RZ] [--accel ...] [--wrench ...] [-o DIR]``.
"""

from cablesim.workspace.cli import add_cli_arguments, cli_main, main
from cablesim.workspace.compute import (
    DEFAULT_T_MIN,
    default_tension_max,
    grid_points,
    wrench_feasible_workspace,
)
from cablesim.workspace.feasibility import FeasibilityChecker, FeasibilityStats
from cablesim.workspace.geometry import (
    WorkspaceGeometry,
    rotation_from_rpy,
    structure_matrices,
    task_dynamics_mujoco,
)
from cablesim.workspace.result import WorkspaceResult

__all__ = [
    "DEFAULT_T_MIN",
    "FeasibilityChecker",
    "FeasibilityStats",
    "WorkspaceGeometry",
    "WorkspaceResult",
    "add_cli_arguments",
    "cli_main",
    "default_tension_max",
    "grid_points",
    "main",
    "rotation_from_rpy",
    "structure_matrices",
    "task_dynamics_mujoco",
    "wrench_feasible_workspace",
]
