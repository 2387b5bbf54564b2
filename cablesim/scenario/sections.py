"""The sections of a scenario file other than ``[controller]`` and ``[trajectory]``: robot and
overrides, physics, control, initial state, recording, render, compare; and the whole file."""

from __future__ import annotations

import math
from typing import Annotated, Any

from pydantic import Field, field_validator

from cablesim.scenario.values import Integrator, NonNegativeFloat, PositiveFloat, Rate, _Section

__all__ = [
    "COMPARE_FIELDS",
    "CompareSection",
    "ControlSection",
    "InitialSection",
    "OverridesSection",
    "PhysicsSection",
    "RecordingSection",
    "RenderSection",
    "RobotSection",
    "ScenarioFile",
]

#: record fields the comparison with the analytic plant reports (and ``[compare.tolerances]`` keys)
COMPARE_FIELDS = (
    "position",
    "orientation",
    "linear_velocity",
    "angular_velocity",
    "cable_length",
    "cable_rest_length",
    "tension",
    "motor_angle",
    "motor_velocity",
)


# ------------------------------------------------------------------------------------- sections
class OverridesSection(_Section):
    """``[robot.overrides]``: parameter overrides (see ``cablesim.robot.Overrides``)."""

    gravity: bool | None = None
    payload_mass: PositiveFloat | None = None
    """[kg]"""
    cable_stiffness: PositiveFloat | None = None
    """[N/m]"""
    winch_inertia: NonNegativeFloat | None = None
    """[kg·m²]"""
    winch_damping: NonNegativeFloat | None = None
    """[N·m·s]"""
    tension_max: PositiveFloat | None = None
    """[N]"""
    cable_inertia: bool | None = None
    cable_weight: bool | None = None
    timestep: PositiveFloat | None = None
    """[s]"""
    integrator: Integrator | None = None


class RobotSection(_Section):
    """``[robot]``: a shipped robot's name or a path to an MJCF file (relative to the scenario)."""

    name: str
    overrides: OverridesSection = OverridesSection()


class PhysicsSection(_Section):
    """``[physics]``: the physics timestep [s] and integrator (default: the robot file's)."""

    timestep: PositiveFloat | None = None
    integrator: Integrator | None = None


class ControlSection(_Section):
    """``[control]``: the control period [s] (default: one physics step)."""

    period: PositiveFloat | None = None


class InitialSection(_Section):
    """``[initial]``: the initial state, applied after resetting to ``keyframe``."""

    keyframe: str | None = None
    position: list[float] | None = None
    """task position: planar (x, y, φ) [m, m, rad]; translational (x, y) [m]; spatial (x, y, z)"""
    velocity: list[float] | None = None
    """task velocity: planar (ẋ, ẏ, φ̇); translational (ẋ, ẏ); spatial (v, ω), shape (6,)"""
    orientation: list[float] | None = None
    """spatial robots: quaternion [w, x, y, z] (normalised on use)"""
    rest_length: list[float] | None = None
    """spool drives: unstretched cable lengths L2 [m], shape (m,)"""

    @field_validator("orientation")
    @classmethod
    def _quaternion(cls, q: list[float] | None) -> list[float] | None:
        if q is not None:
            if len(q) != 4:
                raise ValueError(f"expected a quaternion [w, x, y, z], got {len(q)} numbers")
            if math.sqrt(sum(x * x for x in q)) < 1e-9:
                raise ValueError("expected a non-zero quaternion")
        return q

    @field_validator("rest_length")
    @classmethod
    def _positive(cls, values: list[float] | None) -> list[float] | None:
        if values is not None and any(x <= 0 for x in values):
            raise ValueError(f"entries must be > 0 m, got {values}")
        return values


class RecordingSection(_Section):
    """``[recording]``: where and how often the run is logged."""

    path: str | None = None
    """MCAP file; relative paths resolve against the output directory"""
    rate: Rate = "every_step"
    """"every_step" (every control period) or a rate [Hz] that divides the control rate"""
    analytic: bool = True
    """log the analytic plant on /cablesim/analytic/state when the comparison runs"""
    scene: bool = True
    """log a Foxglove 3-D scene (frame, platform, cables coloured by tension) on /cablesim/scene"""


class RenderSection(_Section):
    """``[render]``: video of the run."""

    enabled: bool = False
    width: Annotated[int, Field(gt=0, le=8192)] = 1280
    """[px]"""
    height: Annotated[int, Field(gt=0, le=8192)] = 720
    """[px]"""
    fps: PositiveFloat = 30.0
    """[frames/s]"""
    camera: str | None = None


class CompareSection(_Section):
    """``[compare]``: run the analytic plant beside MuJoCo and check the deviation."""

    enabled: bool = False
    tolerances: dict[str, NonNegativeFloat] = Field(default_factory=dict)
    """record field → largest allowed deviation (field units; orientation: angle [rad])"""

    @field_validator("tolerances")
    @classmethod
    def _known(cls, tolerances: dict[str, float]) -> dict[str, float]:
        unknown = sorted(set(tolerances) - set(COMPARE_FIELDS))
        if unknown:
            raise ValueError(f"unknown field(s) {unknown}; choose from {list(COMPARE_FIELDS)}")
        return tolerances


class ScenarioFile(_Section):
    """The whole file; ``controller`` and ``trajectory`` are validated separately."""

    duration: PositiveFloat
    """[s]"""
    robot: RobotSection
    physics: PhysicsSection = PhysicsSection()
    control: ControlSection = ControlSection()
    initial: InitialSection = InitialSection()
    trajectory: dict[str, Any] | None = None
    controller: dict[str, Any]
    recording: RecordingSection = RecordingSection()
    render: RenderSection = RenderSection()
    compare: CompareSection = CompareSection()
