"""The analytic twin of a MuJoCo robot: the paper's equations with the robot's parameters.

``analytic_plant(robot)`` returns an :class:`~cablesim.analytic.AnalyticModel` whose parameters
follow the robot's overrides and whose state is the robot's current state; ``model_params(robot)``
returns just the parameters (controllers use them as their model of the robot).

The papers' robots get their papers' models; any other robot gets the generic Newton–Euler plant
of :mod:`cablesim.analytic.generic` (a rigid platform on massless cables of the robot's drive).
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from cablesim.analytic.base import AnalyticModel
    from cablesim.robot import Robot

__all__ = ["analytic_plant", "model_params"]

# robot name (or variant prefix) → bridge module with params_from_robot / analytic_plant
_BRIDGES = {
    "planar_elastic": "cablesim.bridges.planar_elastic",
    "cddr_scara": "cablesim.bridges.cddr_scara",
    "kntu_cdrpm": "cablesim.bridges.kntu_cdrpm",
}


# every other robot
_GENERIC = "cablesim.analytic.generic"


def _bridge(robot: Robot) -> Any:
    for prefix, module in _BRIDGES.items():
        if robot.name == prefix or robot.name.startswith(prefix + "_"):
            return importlib.import_module(module)
    return importlib.import_module(_GENERIC)


def model_params(robot: Robot) -> Any:
    """The analytic model's parameters for ``robot`` (overrides included)."""
    return _bridge(robot).params_from_robot(robot)


def analytic_plant(robot: Robot) -> AnalyticModel:
    """An analytic plant with ``robot``'s parameters, started from ``robot``'s current state."""
    plant: AnalyticModel = _bridge(robot).analytic_plant(robot)
    return plant
