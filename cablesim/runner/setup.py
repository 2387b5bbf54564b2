"""Setting a run up: the robot in its initial state (re-solved where overrides broke its
equilibrium), the reference trajectory, the controller checked against the robot, the
pre-flight check of the reference."""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from typing import TYPE_CHECKING, Any

from cablesim.exceptions import CablesimError, ModelError
from cablesim.scenario import Scenario, ScenarioError, ScenarioIssue

if TYPE_CHECKING:
    from cablesim.robot import Robot
    from cablesim.state import RobotState

__all__ = ["prepare_run"]


def _field_error(scenario: Scenario, where: tuple[str, ...], reason: str) -> ScenarioError:
    """A :class:`ScenarioError` of one problem at the scenario field ``where`` (its path parts),
    ``FILE:LINE: field.path: reason`` as the schema's own errors read."""
    return ScenarioError(
        [
            ScenarioIssue(
                str(scenario.path or "<scenario>"),
                scenario.locator.line(where),
                ".".join(where),
                reason,
            )
        ]
    )


def _hold_at(state: RobotState, task: str) -> Any:
    """A trajectory that holds the initial pose (the reference when the scenario has none)."""
    from cablesim.tasks import TASKS
    from cablesim.trajectories import Hold

    kind = TASKS[task]
    if kind.rotates and not kind.planar:
        return Hold(state.position, [float(q) for q in state.orientation])
    if kind.rotates:
        return Hold(state.position[:2], float(state.task_position[2]))
    return Hold(state.position[: kind.dim])


def _set_initial_state(robot: Robot, scenario: Scenario, resolve: bool = True) -> None:
    import numpy as np

    ini = scenario.file.initial
    robot.reset(ini.keyframe or "home")
    if ini.rest_length is not None:
        robot.set_rest_lengths(ini.rest_length)
    if ini.position is not None or ini.velocity is not None or ini.orientation is not None:
        state = robot.state()
        position = ini.position if ini.position is not None else state.task_position
        orientation = ini.orientation
        if orientation is None and robot.task_kind.free_rotation:
            orientation = list(state.orientation)
        try:
            robot.set_task_state(position, velocity=ini.velocity, orientation=orientation)
        except (ValueError, ArithmeticError, np.linalg.LinAlgError) as err:
            # an initial pose the robot cannot take (out of the passive arm's reach, absurd
            # numbers): bad input, reported at the field like every other scenario error
            where = ("initial", "position") if ini.position is not None else ("initial",)
            raise _field_error(
                scenario, where, f"the robot cannot take this initial state: {err}"
            ) from None
    if resolve:
        _resolve_equilibrium(robot, scenario)


def _resolve_equilibrium(robot: Robot, scenario: Scenario) -> None:
    """Re-solve the initial state where overrides broke its equilibrium
    (:mod:`cablesim.checks.equilibrium`), or refuse at ``[robot.overrides]`` with the numbers."""
    from cablesim.checks.equilibrium import EquilibriumUnavailable, restore_equilibrium
    from cablesim.checks.preflight import tension_limits

    try:
        t_min, t_max = tension_limits(scenario, robot)
        table = scenario.controller_config.get("tension")
        t_ref = table.get("t_ref") if isinstance(table, Mapping) else None
        restore_equilibrium(
            robot,
            scenario,
            lambda base: _set_initial_state(base, scenario, resolve=False),
            t_min,
            t_max,
            t_ref,
        )
    except EquilibriumUnavailable as err:
        where = ("robot", "overrides")
        raise _field_error(
            scenario, where, f"{err}; set [initial] rest_length, or change the overrides"
        ) from None


def _preflight(
    scenario: Scenario, robot: Robot, state: RobotState, trajectory: Any, method: str = "auto"
) -> Any:
    """The pre-flight check of the run's reference (:mod:`cablesim.checks.preflight`;
    ``method``: how its interference test is evaluated, "cached" for a run that must not wait
    for its kernel's compile)."""
    import numpy as np

    from cablesim.checks.preflight import (
        PreflightIssue,
        PreflightReport,
        preflight_check,
        tension_limits,
    )

    t_min, t_max = tension_limits(scenario, robot)
    try:
        with np.errstate(over="ignore", invalid="ignore"):  # absurd references: flagged anyway
            return preflight_check(
                robot,
                trajectory,
                state,
                period=scenario.period,
                n_periods=scenario.n_periods,
                t_min=t_min,
                t_max=t_max,
                method=method,
            )
    except (ValueError, ArithmeticError, np.linalg.LinAlgError) as err:
        # numbers the check cannot work with (a reference 1e300 m away): said, not fatal
        message = f"the pre-flight check could not run: {type(err).__name__}: {err}"
        return PreflightReport(issues=[PreflightIssue("unchecked", 0.0, None, [], message)])


def _tension_bounds(scenario: Scenario, robot: Robot) -> tuple[float, float] | None:
    """(t_min, t_max) [N] for colour maps: the scenario's tension bounds, else the force
    actuators' control range, else ``None``."""
    config = scenario.controller_config
    # the built-ins' [controller.tension] table, else bounds a plug-in keeps at the top
    tension = config.get("tension")
    tension = dict(tension) if isinstance(tension, Mapping) else config
    lo, hi = tension.get("t_min"), tension.get("t_max")
    numbers = [x for x in (lo, hi) if isinstance(x, (int, float)) and not isinstance(x, bool)]
    if len(numbers) == 2 and math.isfinite(numbers[1]):  # both set, and an upper bound
        return float(numbers[0]), float(numbers[1])
    if robot.drive.input_kind == "cable_tension":  # the commands are the tensions
        ranges = robot.model.actuator_ctrlrange[robot._actuator_ids]
        if robot.model.actuator_ctrllimited[robot._actuator_ids].all():
            return float(ranges[:, 0].min()), float(ranges[:, 1].max())
    return None


def prepare_run(
    scenario: Scenario, controller: Any = None, trajectory: Any = None
) -> tuple[Robot, RobotState, Any, Any]:
    """The scenario's robot in its initial state, that state, the reference trajectory and the
    controller — built the way :func:`run_scenario` builds them (benchmarks use it too).

    ``controller`` and ``trajectory`` replace the scenario's, as in :func:`run_scenario`.

    Raises:
        ScenarioError: the initial state or a controller value does not suit the robot.
        RobotNotFound, ModelError, ControllerUnavailable: as :func:`run_scenario`.
    """
    from cablesim.control.registry import build_controller
    from cablesim.plugins import ControllerUnavailable, PluginError
    from cablesim.robot import Robot
    from cablesim.trajectories import trajectory_from_dict

    if controller is not None or trajectory is not None:
        scenario = _with_plugins(scenario, controller, trajectory)
    try:
        robot = Robot.load(
            scenario.robot_name if scenario.path is not None else str(scenario.robot_path),
            scenario.overrides,
        )
    except ModelError as err:
        where = ("robot", "name")
        text = str(err)
        if str(scenario.robot_path) not in text:
            text = f"{scenario.robot_path}: {text}"
        raise _field_error(scenario, where, text) from None
    _set_initial_state(robot, scenario)
    state = robot.state()
    if trajectory is None or isinstance(trajectory, (str, Mapping)):
        trajectory = (
            trajectory_from_dict(scenario.file.trajectory)
            if scenario.file.trajectory is not None
            else _hold_at(state, robot.task)
        )
    try:
        if controller is None or isinstance(controller, str):
            controller = _make_controller(build_controller, scenario, robot)
        else:
            controller = _check_controller(controller, scenario, robot)
    except (ScenarioError, ControllerUnavailable, PluginError):
        raise
    except (CablesimError, KeyError, IndexError, ArithmeticError) as err:
        # the robot breaks what the controller assumes: a name, a drive, a shape
        raise _does_not_fit(scenario, robot, err) from None
    return robot, state, trajectory, controller


def _does_not_fit(scenario: Scenario, robot: Robot, err: Exception) -> ScenarioError:
    """A controller that cannot work with this robot (a name its model needs is missing, the
    robot breaks the controller's assumptions), reported at ``controller.type``."""
    text = str(err.args[0]) if isinstance(err, KeyError) and err.args else str(err)
    where = ("controller", "type")
    return _field_error(
        scenario,
        where,
        f"{scenario.controller_type} does not fit the robot {robot.name} "
        f"({scenario.robot_path}): {text}",
    )


def _with_plugins(scenario: Scenario, controller: Any, trajectory: Any) -> Scenario:
    """``scenario`` with the ``[controller]`` / ``[trajectory]`` a registered name (or a
    trajectory table) names instead of the file's; objects leave it as it is.

    Raises:
        ScenarioError: the name's config model rejects its defaults (it needs fields).
        ControllerUnavailable: no controller of that name is registered.
    """
    from dataclasses import replace

    from cablesim.plugins import controllers
    from cablesim.scenario.issues import _Collector
    from cablesim.scenario.load import _validate_controller

    if isinstance(controller, str) and controller != scenario.controller_type:
        controllers.get(controller)  # ControllerUnavailable for an unknown name
        issues = _Collector(str(scenario.path or "<scenario>"), scenario.locator)
        config = _validate_controller({"type": controller}, issues, set())
        if config is None:
            raise ScenarioError(issues.issues)
        scenario = replace(scenario, controller=config)
    if isinstance(trajectory, (str, Mapping)):
        spec = {"type": trajectory} if isinstance(trajectory, str) else dict(trajectory)
        scenario = replace(scenario, file=scenario.file.model_copy(update={"trajectory": spec}))
    return scenario


def _make_controller(build: Callable[..., Any], scenario: Scenario, robot: Robot) -> Any:
    try:
        controller = build(scenario.controller_type, scenario.controller_config, robot)
    except (ValueError, TypeError) as err:
        # the controller rejected a value the schema let through: report it at [controller]
        where = ("controller",)
        raise _field_error(scenario, where, str(err)) from None
    return _check_controller(controller, scenario, robot)


def _controller_name(controller: Any) -> str | None:
    """The registered name of a controller object's class, else its class name (None: none)."""
    if controller is None:
        return None
    from cablesim.plugins import controllers

    entry = controllers.entry_for(controller)
    return entry.name if entry is not None else type(controller).__name__


def _check_controller(controller: Any, scenario: Scenario, robot: Robot) -> Any:
    """``controller``, told the control period, once its command kind suits the robot's drive.

    Raises:
        CablesimError: it commands torques to force-controlled cables, or tensions to winches.
    """
    if not callable(getattr(controller, "compute", None)):
        raise CablesimError(
            f"a controller needs compute(t, state, reference); got {type(controller).__name__}"
        )
    if hasattr(controller, "period"):
        # controllers that predict over the hold interval need the control period, not the
        # physics timestep they assume by default
        controller.period = scenario.period
    want = robot.drive.input_kind
    if getattr(controller, "input_kind", want) != want:
        name = getattr(scenario.controller, "type", type(controller).__name__)
        raise CablesimError(
            f"controller {name} commands {controller.input_kind}, but "
            f"{robot.name}'s {robot.drive} drive takes {want}"
        )
    return controller
