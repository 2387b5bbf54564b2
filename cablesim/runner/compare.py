"""The analytic plant run beside MuJoCo under the same controller, and the largest deviation per
record field."""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from cablesim.exceptions import CablesimError, MassiveCables
from cablesim.runner.setup import _field_error, _make_controller
from cablesim.runner.tracking import _quat_angle
from cablesim.scenario import COMPARE_FIELDS, Scenario

if TYPE_CHECKING:
    from cablesim.robot import Robot
    from cablesim.state import RobotState

__all__: list[str] = []


def _make_plant(
    build: Callable[..., Any], scenario: Scenario, robot: Robot
) -> tuple[Any, Any, str]:
    """(analytic plant, its own controller, note); the note says why the comparison is skipped."""
    try:
        from cablesim.plants import analytic_plant
    except ImportError as err:
        return None, None, f"skipped: no analytic plants (cablesim.plants: {err})"
    try:
        plant = analytic_plant(robot)
    except MassiveCables as err:  # a comparison that cannot be made: refused, exit 2
        raise _field_error(scenario, ("robot",), str(err)) from None
    except (CablesimError, KeyError) as err:
        return None, None, f"skipped: {err}"
    # a controller of its own: controllers may keep state (filters, previous commands)
    return plant, _make_controller(build, scenario, robot), ""


def _accumulate(deviation: dict[str, float], a: RobotState, b: RobotState) -> None:
    import numpy as np

    for key in COMPARE_FIELDS:
        x, y = getattr(a, key), getattr(b, key)
        if key == "orientation":
            d = _quat_angle(x, y)
        elif np.shape(x) != np.shape(y) or np.size(x) == 0:
            deviation[key] = math.nan
            continue
        else:
            d = float(np.max(np.abs(np.asarray(x) - np.asarray(y))))
        if not math.isnan(deviation[key]):
            deviation[key] = max(deviation[key], d) if math.isfinite(d) else math.inf
