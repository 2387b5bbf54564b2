"""Reading a scenario file: TOML, the sections, the controller and trajectory tables, the robot,
then the checks that need it; every problem reported at once."""

from __future__ import annotations

import os
import re
import sys
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from pydantic import ValidationError

from cablesim.exceptions import ModelError, RobotNotFound
from cablesim.scenario.checks import _check_semantics
from cablesim.scenario.controller import ControllerConfig
from cablesim.scenario.facts import RobotFacts, robot_facts
from cablesim.scenario.issues import (
    ScenarioError,
    _Collector,
    _nonfinite_paths,
    _oversized_int_paths,
    _reason,
    _toml_issue,
    format_path,
    read_text,
)
from cablesim.scenario.locator import Path_, TomlLocator
from cablesim.scenario.sections import ScenarioFile
from cablesim.scenario.validated import Scenario, _looks_like_path

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

__all__ = ["load_scenario", "parse_scenario"]


def load_scenario(path: str | os.PathLike[str]) -> Scenario:
    """Read and validate the scenario file ``path``.

    Raises:
        ScenarioError: every problem found, each with its line.
    """
    return parse_scenario(read_text(path), path=Path(path), display=str(path))


def parse_scenario(
    text: str,
    path: str | os.PathLike[str] | None = None,
    display: str | None = None,
) -> Scenario:
    """Validate a scenario given as TOML ``text``.

    Args:
        text: the TOML text.
        path: where it came from; relative robot paths resolve against its folder (the current
            directory without one).
        display: the file name used in messages (default ``path`` or ``"<scenario>"``).

    Raises:
        ScenarioError: every problem found, each with its line.
    """
    file_path = Path(path) if path is not None else None
    name = display or (str(path) if path is not None else "<scenario>")
    try:
        raw = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise ScenarioError([_toml_issue(name, text, err)]) from None

    locator = TomlLocator(text)
    issues = _Collector(name, locator)

    for bad in _nonfinite_paths(raw, ()):
        issues.add(bad, "must be finite (nan and inf are out of range)")
    for bad in _oversized_int_paths(raw, ()):
        issues.add(bad, "integer out of range (TOML integers are 64-bit)")
    bad_paths = {
        format_path(p) for p in (*_nonfinite_paths(raw, ()), *_oversized_int_paths(raw, ()))
    }

    try:
        top = ScenarioFile.model_validate(raw)
    except ValidationError as err:
        top = None
        for e in err.errors():
            loc = tuple(e["loc"])
            if format_path(loc) in bad_paths:
                continue  # already reported as non-finite
            issues.add(loc, _reason(e, ScenarioFile, loc))

    controller = _validate_controller(raw.get("controller"), issues, bad_paths)
    trajectory = None
    spec = raw.get("trajectory")
    if isinstance(spec, Mapping) and not any(p.startswith("trajectory") for p in bad_paths):
        trajectory = _build_trajectory(dict(spec), issues)

    facts: RobotFacts | None = None
    robot_path: Path | None = None
    robot = raw.get("robot")
    if isinstance(robot, Mapping) and isinstance(robot.get("name"), str):
        base = file_path.parent if file_path is not None else Path.cwd()
        robot_path, facts = _resolve_robot(robot["name"], base, issues)

    if top is None or controller is None or facts is None or robot_path is None:
        if not issues.issues:  # pragma: no cover - every failure above adds an issue
            issues.add((), "invalid scenario")
        raise ScenarioError(issues.issues)

    if trajectory is not None:
        try:
            trajectory.evaluate(0.0).task_position(facts.task or "")
        except ValueError as err:
            issues.add(("trajectory",), f"does not suit a {facts.task} robot: {err}")
    derived = _check_semantics(top, controller, facts, issues)
    if issues.issues or derived is None:
        raise ScenarioError(issues.issues)
    timestep, integrator, period, nsub, n_periods, record_every = derived
    return Scenario(
        file=top,
        controller=controller,
        text=text,
        path=file_path,
        robot_path=robot_path,
        facts=facts,
        timestep=timestep,
        integrator=integrator,
        period=period,
        steps_per_period=nsub,
        n_periods=n_periods,
        record_every=record_every,
        locator=locator,
    )


def _validate_controller(
    raw: Any, issues: _Collector, bad_paths: set[str]
) -> ControllerConfig | None:
    from cablesim.plugins import PluginError, controllers

    if not isinstance(raw, Mapping):
        return None  # ScenarioFile reports a missing or non-table [controller]
    kind = raw.get("type")
    if kind is None:
        issues.add(("controller", "type"), f"missing required field; {controllers.known()}")
        return None
    if not isinstance(kind, str) or kind not in controllers:
        issues.add(("controller", "type"), f"unknown controller {kind!r}; {controllers.known()}")
        return None
    try:
        model = controllers.get(kind).config_model
    except PluginError as err:
        issues.add(("controller", "type"), str(err))
        return None
    try:
        return model.model_validate(dict(raw))
    except ValidationError as err:
        for e in err.errors():
            loc = ("controller", *e["loc"])
            if format_path(loc) in bad_paths:
                continue
            issues.add(loc, _reason(e, model, tuple(e["loc"])))
    return None


def _resolve_robot(
    name: str, base: Path, issues: _Collector
) -> tuple[Path | None, RobotFacts | None]:
    from cablesim.assets import resolve_robot

    where = ("robot", "name")
    target: str = name
    if _looks_like_path(name):
        candidate = Path(name).expanduser()
        if not candidate.is_absolute():
            candidate = base / candidate
        target = str(candidate)
    if target.lower().endswith(".toml"):
        # a robot description file: build it (cached by content) and use the built scene
        from cablesim.robots.build import cache_build
        from cablesim.robots.spec import RobotFileError

        try:
            target = str(cache_build(target))
        except RobotFileError as err:
            issues.issues.extend(err.issues)
            issues.add(where, f"the robot description {name} has {len(err.issues)} problem(s)")
            return None, None
        except OSError as err:
            issues.add(where, f"cannot write the built robot (set CABLESIM_CACHE): {err}")
            return None, None
    try:
        resolved = resolve_robot(target)
    except RobotNotFound as err:
        issues.add(where, str(err))
        return None, None
    try:
        facts = robot_facts(resolved)
    except ModelError as err:
        issues.add(where, f"cannot read {resolved}: {err}")
        return None, None
    if facts.drive is None or facts.task is None or facts.n_cables == 0:
        issues.add(
            where,
            f"{resolved} does not follow docs/robot-conventions.md (needs cablesim_drive, "
            "cablesim_task and tendons cable_1..cable_m)",
        )
        return None, None
    return resolved.resolve(), facts


def _build_trajectory(spec: dict[str, Any], issues: _Collector) -> Any:
    """The trajectory of ``[trajectory]``, or None after reporting why it cannot be built."""
    from cablesim.plugins import PluginError, trajectories
    from cablesim.trajectories.factory import TrajectorySpecError, trajectory_from_dict

    tp = ("trajectory",)
    kind = spec.get("type")
    config: Any = None
    if isinstance(kind, str) and kind in trajectories:
        try:
            config = trajectories.get(kind).config_model
        except PluginError as err:
            issues.add((*tp, "type"), str(err))
            return None
    if config is not None and hasattr(config, "build"):
        # a config model that builds its trajectory itself, and names the field a value the
        # construction rejects comes from ("FIELD[...] must ...")
        try:
            return config.model_validate(spec).build()
        except ValidationError as err:
            issues.add_pydantic(err, config, tp)
        except ValueError as err:
            field = re.match(r"\w*", str(err)).group()  # type: ignore[union-attr]
            issues.add((*tp, field) if field in spec else tp, str(err))
        return None
    try:
        return trajectory_from_dict(spec)
    except TrajectorySpecError as err:
        for path, reason in err.issues:
            issues.add((*tp, *path), reason)
    except PluginError as err:
        issues.add((*tp, "type"), str(err))
    except ValueError as err:
        message = str(err)
        m = re.search(r"field '([A-Za-z0-9_]+)'", message)
        where: Path_ = tp
        if m and m.group(1) in spec:
            where = (*tp, m.group(1))
        elif "type" in spec and "'type'" in message:
            where = (*tp, "type")
        issues.add(where, message)
    return None
