"""Scenario files: one TOML file describes one simulation run of a cable robot.

A scenario names the robot (and parameter overrides), the physics and control rates, the initial
state, the reference trajectory, the controller, and what to record. :func:`load_scenario` parses
and validates it completely before anything runs; every problem is reported at once, one line per
problem, as ``FILE:LINE: field.path: reason`` with the line taken from the TOML text. The field
table is ``docs/scenario-format.md``.

Values are data only: nothing in a scenario is ever evaluated as code. Floats must be finite
(TOML's ``nan`` and ``inf`` are out of range everywhere).

This module imports no MuJoCo or numpy at import time; :func:`load_scenario` reads the robot's MJCF
(through ``mujoco.MjSpec``) to check the fields that depend on the robot (number of cables, task
kind, drive, default timestep, keyframes, cameras).
"""

from cablesim.scenario.controller import (
    CONTROLLER_TYPES,
    CableSpacePDConfig,
    ComputedTorqueConfig,
    ControllerConfig,
    DecentralizedPDConfig,
    OpenLoopConfig,
    ScheduleEntry,
    TensionSection,
)
from cablesim.scenario.facts import RobotFacts, robot_facts
from cablesim.scenario.issues import ScenarioError, ScenarioIssue, format_path, read_text
from cablesim.scenario.load import load_scenario, parse_scenario
from cablesim.scenario.locator import TomlLocator
from cablesim.scenario.sections import (
    COMPARE_FIELDS,
    CompareSection,
    ControlSection,
    InitialSection,
    OverridesSection,
    PhysicsSection,
    RecordingSection,
    RenderSection,
    RobotSection,
    ScenarioFile,
)
from cablesim.scenario.validated import PERIOD_TOLERANCE, Scenario
from cablesim.scenario.values import INTEGRATOR_NAMES

__all__ = [
    "COMPARE_FIELDS",
    "CONTROLLER_TYPES",
    "INTEGRATOR_NAMES",
    "PERIOD_TOLERANCE",
    "CableSpacePDConfig",
    "CompareSection",
    "ComputedTorqueConfig",
    "ControlSection",
    "ControllerConfig",
    "DecentralizedPDConfig",
    "InitialSection",
    "OpenLoopConfig",
    "OverridesSection",
    "PhysicsSection",
    "RecordingSection",
    "RenderSection",
    "RobotFacts",
    "RobotSection",
    "Scenario",
    "ScenarioError",
    "ScenarioFile",
    "ScenarioIssue",
    "ScheduleEntry",
    "TensionSection",
    "TomlLocator",
    "format_path",
    "load_scenario",
    "parse_scenario",
    "read_text",
    "robot_facts",
]
