"""cablesim — MuJoCo simulation of cable-driven parallel robots, checked against the papers.

The heavy modules (MuJoCo, solvers) load on first use, so ``cablesim --help`` stays fast.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

__version__ = "0.1.0"

if TYPE_CHECKING:
    from cablesim.exceptions import (
        CablesimError,
        InfeasibleTensions,
        ModelError,
        RobotNotFound,
        SimulationDiverged,
    )
    from cablesim.plugins import (
        load_plugin,
        register_controller,
        register_tension_method,
        register_trajectory,
    )
    from cablesim.robot import Overrides, Robot
    from cablesim.state import RobotState

_LAZY = {
    "Robot": "cablesim.robot",
    "Overrides": "cablesim.robot",
    "RobotState": "cablesim.state",
    "CablesimError": "cablesim.exceptions",
    "InfeasibleTensions": "cablesim.exceptions",
    "ModelError": "cablesim.exceptions",
    "RobotNotFound": "cablesim.exceptions",
    "SimulationDiverged": "cablesim.exceptions",
    "available_robots": "cablesim.assets",
    "read_mcap": "cablesim.recording",
    "register_controller": "cablesim.plugins",
    "register_trajectory": "cablesim.plugins",
    "register_tension_method": "cablesim.plugins",
    "load_plugin": "cablesim.plugins",
}

__all__ = [
    "CablesimError",
    "InfeasibleTensions",
    "ModelError",
    "Overrides",
    "Robot",
    "RobotNotFound",
    "RobotState",
    "SimulationDiverged",
    "__version__",
    "available_robots",
    "load_plugin",
    "read_mcap",
    "register_controller",
    "register_tension_method",
    "register_trajectory",
]


def __getattr__(name: str) -> Any:
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'cablesim' has no attribute {name!r}")
    return getattr(importlib.import_module(module), name)
