"""The validated scenario: its sections and the exact derived quantities of the run (timestep,
steps per period, number of periods, recording stride)."""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from cablesim.scenario.controller import ControllerConfig, TensionSection
from cablesim.scenario.facts import RobotFacts
from cablesim.scenario.issues import ScenarioError, ScenarioIssue
from cablesim.scenario.locator import TomlLocator
from cablesim.scenario.sections import ScenarioFile

__all__ = ["PERIOD_TOLERANCE", "Scenario"]

#: Relative tolerance of "is an integer multiple": the control period against the physics
#: timestep, the duration against the period, the control rate against the recording rate. 1e-9
#: absorbs the decimal→binary rounding of values such as 0.001 (relative error ~1e-16 each, a few
#: ulps after the division) while rejecting any period that is off by a real fraction of a step.
PERIOD_TOLERANCE = 1e-9


# ------------------------------------------------------------------------------------ scenario
@dataclass(frozen=True)
class Scenario:
    """A validated scenario.

    The sections are the pydantic models of :mod:`cablesim.scenario.sections` and
    :mod:`cablesim.scenario.controller`; the derived quantities (timestep, steps per
    period, number of periods, recording stride) are exact integers and floats ready for the run.
    """

    file: ScenarioFile
    controller: ControllerConfig
    text: str
    """the TOML text, verbatim"""
    path: Path | None
    """the scenario file (``None`` when parsed from a string)"""
    robot_path: Path
    """the robot's MJCF file"""
    facts: RobotFacts
    timestep: float
    """physics timestep [s]"""
    integrator: str
    """integrator name as MuJoCo calls it (lower case)"""
    period: float
    """control period [s]"""
    steps_per_period: int
    n_periods: int
    record_every: int
    """log every ``record_every``-th control period"""
    locator: TomlLocator = field(repr=False)

    @property
    def name(self) -> str:
        """The scenario's stem (file name without ``.toml``), or ``"scenario"``."""
        return self.path.stem if self.path is not None else "scenario"

    @property
    def duration(self) -> float:
        """Simulated time [s] = n_periods · period."""
        return self.n_periods * self.period

    @property
    def robot_name(self) -> str:
        """The robot as the file names it (a shipped name or the resolved path)."""
        name = self.file.robot.name
        return str(self.robot_path) if _looks_like_path(name) else name

    @property
    def overrides(self) -> dict[str, Any]:
        """``cablesim.robot.Overrides`` fields, with ``[physics]`` folded in."""
        values = self.file.robot.overrides.model_dump(exclude_none=True)
        values["timestep"] = self.timestep
        values["integrator"] = self.integrator
        return values

    @property
    def controller_type(self) -> str:
        """The ``[controller]`` table's ``type``: the registered controller's name (every
        controller config model has the field, see :mod:`cablesim.plugins`)."""
        # a field of the registered config model, which the BaseModel annotation does not know
        return str(getattr(self.controller, "type"))  # noqa: B009

    @property
    def controller_config(self) -> dict[str, Any]:
        """The ``[controller]`` table without ``type``, with defaults filled in: what
        ``Controller.from_config`` receives. ``tension`` holds only the keys the file sets, so
        ``TensionOptions.from_dict`` applies its own defaults to the rest."""
        tension = getattr(self.controller, "tension", None)
        options = tension if isinstance(tension, TensionSection) else None
        values = self.controller.model_dump(
            exclude_none=True, exclude={"type", "tension"} if options is not None else {"type"}
        )
        if "schedule" in values:
            values["schedule"] = [dict(e) for e in values["schedule"]]
        if options is not None:
            values["tension"] = options.model_dump(exclude_unset=True)
        return values

    def with_duration(self, duration: float) -> Scenario:
        """The same scenario run for ``duration`` [s] (a positive multiple of the period).

        Raises:
            ScenarioError: ``duration`` is not a positive multiple of the control period.
        """
        n = _multiple(duration, self.period)
        if n is None or not math.isfinite(duration):
            raise ScenarioError(
                [
                    ScenarioIssue(
                        "--duration",
                        1,
                        "",
                        f"{duration} s must be a positive multiple of the control period "
                        f"{self.period} s",
                    )
                ]
            )
        from dataclasses import replace

        return replace(self, n_periods=n)


def _multiple(value: float, unit: float) -> int | None:
    """``value / unit`` if it is a positive integer within :data:`PERIOD_TOLERANCE`."""
    if not (value > 0 and unit > 0):
        return None
    ratio = value / unit
    if not math.isfinite(ratio):
        return None
    n = round(ratio)
    if n < 1 or abs(ratio - n) > PERIOD_TOLERANCE * ratio:
        return None
    return n


def _looks_like_path(name: str) -> bool:
    return name.lower().endswith((".xml", ".toml")) or "/" in name or os.sep in name
