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

from __future__ import annotations

import itertools
import math
import os
import re
import sys
from bisect import bisect_right
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated, Any, Literal, get_args

from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    PlainValidator,
    ValidationError,
    field_validator,
    model_validator,
)

from cablesim.exceptions import CablesimError, ModelError, RobotNotFound

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

__all__ = [
    "COMPARE_FIELDS",
    "CONTROLLER_TYPES",
    "PERIOD_TOLERANCE",
    "CableSpacePDConfig",
    "CompareSection",
    "ComputedTorqueConfig",
    "ControlSection",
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
    "ScenarioIssue",
    "TensionSection",
    "TomlLocator",
    "load_scenario",
    "parse_scenario",
    "robot_facts",
]

#: Relative tolerance of "is an integer multiple": the control period against the physics
#: timestep, the duration against the period, the control rate against the recording rate. 1e-9
#: absorbs the decimal→binary rounding of values such as 0.001 (relative error ~1e-16 each, a few
#: ulps after the division) while rejecting any period that is off by a real fraction of a step.
PERIOD_TOLERANCE = 1e-9

INTEGRATOR_NAMES = ("rk4", "euler", "implicit", "implicitfast")
#: the built-in controllers (every registered one: ``cablesim.plugins.controllers``)
CONTROLLER_TYPES = ("open_loop", "cable_space_pd", "computed_torque", "decentralized_pd")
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
_TASK_POSITION_SIZE = {"planar": 3, "planar_translational": 2, "spatial": 3}
_TASK_VELOCITY_SIZE = {"planar": 3, "planar_translational": 2, "spatial": 6}
_SPOOL_DRIVES = ("elastic_winch", "slack_pulley")
_WINCH_DRIVES = ("elastic_winch", "rigid_pulley", "slack_pulley")

Path_ = tuple[str | int, ...]


# ---------------------------------------------------------------------------------------- issues
@dataclass(frozen=True)
class ScenarioIssue:
    """One problem of a scenario file: ``file:line: path: reason``."""

    file: str
    line: int
    """1-based line in the TOML text"""
    path: str
    """dotted field path (``controller.schedule[1].t``); empty for whole-file problems"""
    reason: str

    def __str__(self) -> str:
        if self.path:
            return f"{self.file}:{self.line}: {self.path}: {self.reason}"
        return f"{self.file}:{self.line}: {self.reason}"


class ScenarioError(CablesimError):
    """A scenario file is unreadable, not TOML, or fails validation.

    Attributes:
        issues: every problem found, in file order.
    """

    def __init__(self, issues: Sequence[ScenarioIssue]) -> None:
        self.issues = sorted(issues, key=lambda i: (i.file, i.line, i.path))
        super().__init__("\n".join(str(i) for i in self.issues))


def format_path(path: Sequence[str | int]) -> str:
    """``("controller", "schedule", 1, "t")`` → ``"controller.schedule[1].t"``."""
    out = ""
    for part in path:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out


# ------------------------------------------------------------------------------- TOML locations
_BARE_KEY = re.compile(r"[A-Za-z0-9_-]+")


class TomlLocator:
    """Line numbers of the tables, keys and array elements of a TOML text.

    ``line(("controller", "schedule", 1, "t"))`` is the line where that value is written; for a
    path that is not in the text (a missing field), the line of its closest written ancestor
    (the table it belongs in), or 1.

    The text must be valid TOML (parse it first): on anything unexpected the scanner stops and
    keeps the locations found so far.
    """

    def __init__(self, text: str) -> None:
        self.text = text
        self.locations: dict[Path_, int] = {}
        self._line_starts = [0] + [m.end() for m in re.finditer("\n", text)]
        self._aot: dict[Path_, int] = {}
        try:
            self._scan()
        except (IndexError, ValueError):
            pass

    def line(self, path: Sequence[str | int]) -> int:
        """1-based line of ``path`` or of its closest ancestor in the text."""
        key = tuple(path)
        while key:
            if key in self.locations:
                return self.locations[key]
            key = key[:-1]
        return 1

    # -- scanner ---------------------------------------------------------------------------------
    def _line_of(self, i: int) -> int:
        return bisect_right(self._line_starts, i)

    def _record(self, path: Path_, i: int) -> None:
        self.locations.setdefault(path, self._line_of(i))

    def _skip(self, i: int, newlines: bool = True) -> int:
        """Skip blanks, comments and (if ``newlines``) line ends."""
        text = self.text
        n = len(text)
        while i < n:
            c = text[i]
            if c in " \t\r" or (newlines and c == "\n"):
                i += 1
            elif c == "#":
                while i < n and text[i] != "\n":
                    i += 1
            else:
                break
        return i

    def _key(self, i: int) -> tuple[list[str], int]:
        text = self.text
        keys: list[str] = []
        while True:
            i = self._skip(i, newlines=False)
            c = text[i]
            if c == '"':
                j = i + 1
                buf = []
                while text[j] != '"':
                    if text[j] == "\\":
                        buf.append(text[j : j + 2])
                        j += 2
                    else:
                        buf.append(text[j])
                        j += 1
                raw = "".join(buf)
                try:
                    keys.append(tomllib.loads(f'k = "{raw}"')["k"])
                except tomllib.TOMLDecodeError:
                    keys.append(raw)
                i = j + 1
            elif c == "'":
                j = text.index("'", i + 1)
                keys.append(text[i + 1 : j])
                i = j + 1
            else:
                m = _BARE_KEY.match(text, i)
                if m is None:
                    raise ValueError("bad key")
                keys.append(m.group())
                i = m.end()
            i = self._skip(i, newlines=False)
            if i < len(text) and text[i] == ".":
                i += 1
                continue
            return keys, i

    def _value(self, i: int, path: Path_) -> int:
        text = self.text
        c = text[i]
        if c == "[":
            i += 1
            index = 0
            while True:
                i = self._skip(i)
                if text[i] == "]":
                    return i + 1
                self._record((*path, index), i)
                i = self._value(i, (*path, index))
                i = self._skip(i)
                if text[i] == ",":
                    i += 1
                    index += 1
        if c == "{":
            i += 1
            while True:
                i = self._skip(i)
                if text[i] == "}":
                    return i + 1
                if text[i] == ",":
                    i += 1
                    continue
                start = i
                keys, i = self._key(i)
                full = (*path, *keys)
                for k in range(1, len(keys) + 1):
                    self._record((*path, *keys[:k]), start)
                i = self._skip(i)
                if text[i] != "=":
                    raise ValueError("expected =")
                i = self._value(self._skip(i + 1), full)
        for quote in ('"""', "'''"):
            if text.startswith(quote, i):
                j = i + 3
                while True:
                    j = text.index(quote, j)
                    if quote == '"""' and _escaped(text, j):
                        j += 1
                        continue
                    break
                j += 3
                while j < len(text) and text[j] == quote[0]:  # up to two quotes end the content
                    j += 1
                return j
        if c == '"':
            j = i + 1
            while text[j] != '"':
                j += 2 if text[j] == "\\" else 1
            return j + 1
        if c == "'":
            return text.index("'", i + 1) + 1
        j = i
        while j < len(text) and text[j] not in ",]}\n#":
            j += 1
        return j

    def _scan(self) -> None:
        text = self.text
        current: Path_ = ()
        i = 0
        while True:
            i = self._skip(i)
            if i >= len(text):
                return
            if text[i] == "[":
                array = text.startswith("[[", i)
                start = i
                keys, i = self._key(i + (2 if array else 1))
                i += 2 if array else 1
                resolved: Path_ = ()
                for k, key in enumerate(keys):
                    resolved = (*resolved, key)
                    last = k == len(keys) - 1
                    if resolved in self._aot and not (last and array):
                        resolved = (*resolved, self._aot[resolved])
                    self._record(resolved, start)
                if array:
                    index = self._aot.get(resolved, -1) + 1
                    self._aot[resolved] = index
                    resolved = (*resolved, index)
                    self._record(resolved, start)
                current = resolved
                continue
            start = i
            keys, i = self._key(i)
            for k in range(1, len(keys) + 1):
                self._record((*current, *keys[:k]), start)
            i = self._skip(i, newlines=False)
            if text[i] != "=":
                raise ValueError("expected =")
            i = self._value(self._skip(i + 1, newlines=False), (*current, *keys))


def _escaped(text: str, j: int) -> bool:
    """Whether the character at ``j`` is preceded by an odd number of backslashes."""
    n = 0
    while j - n - 1 >= 0 and text[j - n - 1] == "\\":
        n += 1
    return n % 2 == 1


# ----------------------------------------------------------------------------- value validators
def _finite(value: float, what: str = "value") -> float:
    if not math.isfinite(value):
        raise ValueError(f"{what} must be finite, got {value}")
    return value


def _as_float(value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError(f"Input should be a valid number, got {value!r}")
    try:
        number = float(value)
    except OverflowError:
        raise ValueError("integer out of range (TOML integers are 64-bit)") from None
    return _finite(number)


def _describe(value: Any) -> str:
    return f"{type(value).__name__} {value!r}" if not isinstance(value, Mapping) else "a table"


def _gain(value: Any) -> float | list[float]:
    """A non-negative gain: one number, or a list of numbers (one per cable or task DOF)."""
    if isinstance(value, list):
        if not value:
            raise ValueError("Input should be a number or a non-empty list of numbers, got []")
        out = []
        for k, item in enumerate(value):
            try:
                x = _as_float(item)
            except ValueError as err:
                raise ValueError(f"entry {k}: {err}") from None
            if x < 0:
                raise ValueError(f"entry {k}: Input should be greater than or equal to 0, got {x}")
            out.append(x)
        return out
    x = _as_float(value)
    if x < 0:
        raise ValueError(f"Input should be greater than or equal to 0, got {x}")
    return x


def _rate(value: Any) -> str | float:
    if value == "every_step":
        return "every_step"
    if isinstance(value, str):
        raise ValueError(f"Input should be 'every_step' or a number of Hz, got {value!r}")
    x = _as_float(value)
    if not x > 0:
        raise ValueError(f"Input should be greater than 0 Hz, got {x}")
    return x


def _integrator(value: Any) -> str:
    if not isinstance(value, str) or value.lower() not in INTEGRATOR_NAMES:
        raise ValueError(
            f"Input should be 'RK4', 'Euler', 'implicit' or 'implicitfast', got {value!r}"
        )
    return value


def _feedforward(value: Any) -> str | bool:
    if isinstance(value, bool) or value in ("full", "gravity", "none"):
        return value
    raise ValueError(f"Input should be true, false, 'full', 'gravity' or 'none', got {value!r}")


Gain = Annotated[Any, PlainValidator(_gain)]
Feedforward = Annotated[Any, PlainValidator(_feedforward)]
Rate = Annotated[Any, PlainValidator(_rate)]
Integrator = Annotated[Any, PlainValidator(_integrator)]
PositiveFloat = Annotated[float, Field(gt=0)]
NonNegativeFloat = Annotated[float, Field(ge=0)]


class _Section(BaseModel):
    # strict: TOML has real types, so "1.0" is not a number and 1 is not a bool; ints are
    # accepted where floats are expected
    model_config = ConfigDict(strict=True, extra="forbid", allow_inf_nan=False, frozen=True)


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


class TensionSection(_Section):
    """``[controller.tension]``: options of the tension distribution (``TensionOptions``)."""

    method: Literal["qp", "lp", "pinv"] = "qp"
    solver: str = "daqp"
    t_min: NonNegativeFloat = 1.0
    """[N]"""
    t_max: PositiveFloat = 1000.0
    """[N]"""
    t_ref: NonNegativeFloat | None = None
    """[N]"""
    fallback: Literal["least_violation", "clip", "raise"] = "least_violation"

    @model_validator(mode="after")
    def _check(self) -> TensionSection:
        # each controller has its own defaults (computed_torque: t_max = ∞), so only bounds the
        # file sets are compared
        if {"t_min", "t_max"} <= self.model_fields_set and not self.t_min < self.t_max:
            raise ValueError(f"t_min ({self.t_min} N) must be below t_max ({self.t_max} N)")
        return self


class ScheduleEntry(_Section):
    """One piece of an open-loop schedule: ``command`` from time ``t`` [s] on."""

    t: NonNegativeFloat
    command: list[float]


class OpenLoopConfig(_Section):
    """``type = "open_loop"``: constant or piecewise-constant commands (torques [N·m] for winch
    drives, tensions [N] for force-controlled cables), shape (m,)."""

    type: Literal["open_loop"] = "open_loop"
    command: list[float] | None = None
    schedule: list[ScheduleEntry] | None = None

    @field_validator("schedule")
    @classmethod
    def _schedule(cls, schedule: list[ScheduleEntry] | None) -> list[ScheduleEntry] | None:
        if schedule is not None:
            if not schedule:
                raise ValueError("expected at least one entry")
            if schedule[0].t != 0.0:
                raise ValueError(f"the schedule must start at t = 0, not {schedule[0].t}")
            times = [e.t for e in schedule]
            if any(b <= a for a, b in itertools.pairwise(times)):
                raise ValueError(f"times must increase strictly, got {times}")
        return schedule

    @model_validator(mode="after")
    def _check(self) -> OpenLoopConfig:
        if (self.command is None) == (self.schedule is None):
            raise ValueError("give exactly one of 'command' and 'schedule'")
        return self


class CableSpacePDConfig(_Section):
    """``type = "cable_space_pd"``: paper 000's cable-length-space PD (eq. 18)."""

    type: Literal["cable_space_pd"] = "cable_space_pd"
    kp: Gain
    kv: Gain
    ks: Gain
    target_rest_length: list[float] | None = None
    """[m], shape (m,)"""
    target: Literal["trajectory"] | None = None
    gravity_compensation: bool = True
    internal_force: Literal["current", "target"] = "current"
    """internal-force term at the measured ("current") or the target pose"""
    tension: TensionSection = TensionSection()

    @field_validator("target_rest_length")
    @classmethod
    def _positive(cls, values: list[float] | None) -> list[float] | None:
        if values is not None and any(x <= 0 for x in values):
            raise ValueError(f"entries must be > 0 m, got {values}")
        return values

    @model_validator(mode="after")
    def _check(self) -> CableSpacePDConfig:
        if (self.target_rest_length is None) == (self.target is None):
            raise ValueError("give exactly one of 'target_rest_length' and 'target'")
        return self


class ComputedTorqueConfig(_Section):
    """``type = "computed_torque"``: paper 001's computed-torque law (eq. 26) with the LP."""

    type: Literal["computed_torque"] = "computed_torque"
    kp: Gain | None = None
    """[1/s²]; default the paper's 289"""
    kd: Gain | None = None
    """[1/s]; default the paper's 34"""
    torque_limit: PositiveFloat = 20.0
    """[N·m]"""
    feedback: Literal["task", "pulleys"] = "task"
    """measured task position, or forward kinematics of the pulley angles"""
    tension: TensionSection = TensionSection()


class DecentralizedPDConfig(_Section):
    """``type = "decentralized_pd"``: paper 002's task-space PD with redundancy resolution."""

    type: Literal["decentralized_pd"] = "decentralized_pd"
    kp: Gain | None = None
    """default Table I's 100"""
    kd: Gain | None = None
    """default Table I's 10"""
    feedforward: Feedforward = "full"
    """"full", "gravity" or "none" (true = "full", false = "gravity")"""
    tension: TensionSection = TensionSection()


#: a validated ``[controller]`` table: the config model of a registered controller (the
#: built-ins' above, a plug-in's own); see :mod:`cablesim.plugins`
ControllerConfig = BaseModel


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


# --------------------------------------------------------------------------------- robot facts
@dataclass(frozen=True)
class RobotFacts:
    """What validation needs to know of a robot's MJCF, read without compiling it."""

    path: Path
    drive: str | None
    task: str | None
    n_cables: int
    timestep: float
    """the file's physics timestep [s]"""
    integrator: str
    has_cable_density: bool
    keyframes: tuple[str, ...]
    cameras: tuple[str, ...]

    @property
    def n_dof(self) -> int:
        return _TASK_VELOCITY_SIZE.get(self.task or "", 0)


def robot_facts(path: str | os.PathLike[str]) -> RobotFacts:
    """Read ``path`` (an MJCF file) with ``mujoco.MjSpec``.

    Raises:
        ModelError: MuJoCo cannot parse it.
    """
    import mujoco

    try:
        spec = mujoco.MjSpec.from_file(os.fspath(path))
    except ValueError as err:
        # every line: an XML error's second line names the element and its line number
        lines = [line.strip() for line in str(err).strip().splitlines() if line.strip()]
        raise ModelError("; ".join(lines) or "bad MJCF") from None
    texts = {t.name: str(t.data).strip() for t in spec.texts}
    numerics = {n.name for n in spec.numerics}
    tendons = {t.name for t in spec.tendons}
    m = 0
    while f"cable_{m + 1}" in tendons:
        m += 1
    return RobotFacts(
        path=Path(path),
        drive=texts.get("cablesim_drive"),
        task=texts.get("cablesim_task"),
        n_cables=m,
        timestep=float(spec.option.timestep),
        integrator=mujoco.mjtIntegrator(spec.option.integrator).name[6:].lower(),
        has_cable_density="cablesim_cable_density" in numerics,
        keyframes=tuple(k.name for k in spec.keys),
        cameras=tuple(c.name for c in spec.cameras),
    )


# ------------------------------------------------------------------------------------ scenario
@dataclass(frozen=True)
class Scenario:
    """A validated scenario.

    The sections are the pydantic models above; the derived quantities (timestep, steps per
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
    def controller_config(self) -> dict[str, Any]:
        """The ``[controller]`` table without ``type``, with defaults filled in: what
        ``Controller.from_config`` receives. ``tension`` holds only the keys the file sets, so
        ``TensionOptions.from_dict`` applies its own defaults to the rest."""
        tension = getattr(self.controller, "tension", None)
        options = isinstance(tension, TensionSection)
        values = self.controller.model_dump(
            exclude_none=True, exclude={"type", "tension"} if options else {"type"}
        )
        if "schedule" in values:
            values["schedule"] = [dict(e) for e in values["schedule"]]
        if options:
            values["tension"] = tension.model_dump(exclude_unset=True)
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


def _controller_fits(kind: str, facts: RobotFacts) -> str | None:
    """Why the controller class registered as ``kind`` cannot drive the robot of ``facts``
    (its ``fits`` class method), or ``None`` where it can or says nothing."""
    from cablesim.control.registry import CONTROLLERS, ControllerUnavailable

    try:
        cls = CONTROLLERS[kind]
    except (KeyError, ControllerUnavailable):
        return None
    fits = getattr(cls, "fits", None)
    return None if fits is None else fits(facts)


def _looks_like_path(name: str) -> bool:
    return name.lower().endswith((".xml", ".toml")) or "/" in name or os.sep in name


# --------------------------------------------------------------------------------- validation
class _Collector:
    def __init__(self, file: str, locator: TomlLocator) -> None:
        self.file = file
        self.locator = locator
        self.issues: list[ScenarioIssue] = []

    def add(self, path: Sequence[str | int], reason: str) -> None:
        self.issues.append(
            ScenarioIssue(self.file, self.locator.line(path), format_path(path), reason)
        )

    def add_pydantic(
        self, err: ValidationError, model: type[BaseModel], prefix: Path_ = ()
    ) -> None:
        for e in err.errors():
            loc: Path_ = (*prefix, *e["loc"])
            self.add(loc, _reason(e, model, tuple(e["loc"])))


def _reason(error: Any, model: type[BaseModel], loc: Path_) -> str:
    kind = error["type"]
    if kind == "extra_forbidden":
        allowed = _allowed_keys(model, loc[:-1])
        return "unknown field" + (f"; expected one of: {', '.join(allowed)}" if allowed else "")
    if kind == "missing":
        return "missing required field"
    msg = str(error["msg"])
    if kind == "value_error":
        return msg.removeprefix("Value error, ")
    if kind == "assertion_error":
        return msg.removeprefix("Assertion failed, ")
    value = error.get("input")
    if isinstance(value, (dict, list)):
        return f"{msg}, got a {'table' if isinstance(value, dict) else 'list'}"
    return f"{msg}, got {value!r}"


def _allowed_keys(model: Any, loc: Path_) -> list[str]:
    """Field names of the model at ``loc`` inside ``model`` (for "unknown field" messages)."""
    current = model
    for part in loc:
        if isinstance(part, int):
            continue
        if not (isinstance(current, type) and issubclass(current, BaseModel)):
            return []
        info = current.model_fields.get(str(part))
        if info is None:
            return []
        current = _model_in(info.annotation)
    if isinstance(current, type) and issubclass(current, BaseModel):
        return [k for k in current.model_fields if k != "type"]
    return []


def _model_in(annotation: Any) -> Any:
    """The BaseModel class inside ``X``, ``X | None``, ``list[X]``."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    for arg in get_args(annotation):
        found = _model_in(arg)
        if found is not None:
            return found
    return None


_INT64 = 2**63  # TOML integers are 64-bit; tomllib reads any size, and float() of 10**400 fails


def _oversized_int_paths(value: Any, path: Path_) -> list[Path_]:
    if isinstance(value, int) and not isinstance(value, bool) and not -_INT64 <= value < _INT64:
        return [path]
    if isinstance(value, Mapping):
        return [p for k, v in value.items() for p in _oversized_int_paths(v, (*path, k))]
    if isinstance(value, list):
        return [p for k, v in enumerate(value) for p in _oversized_int_paths(v, (*path, k))]
    return []


def _nonfinite_paths(value: Any, path: Path_) -> list[Path_]:
    if isinstance(value, float) and not math.isfinite(value):
        return [path]
    if isinstance(value, Mapping):
        return [p for k, v in value.items() for p in _nonfinite_paths(v, (*path, k))]
    if isinstance(value, list):
        return [p for k, v in enumerate(value) for p in _nonfinite_paths(v, (*path, k))]
    return []


def read_text(path: str | os.PathLike[str], error: type[ScenarioError] = ScenarioError) -> str:
    """The UTF-8 text of the file ``path``.

    Raises:
        ScenarioError (or ``error``): the file cannot be read or is not UTF-8, with its line.
    """
    try:
        data = Path(path).read_bytes()
    except OSError as err:
        raise error(
            [ScenarioIssue(str(path), 1, "", f"cannot read the file: {err.strerror or err}")]
        ) from None
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as err:
        line = data[: err.start].count(b"\n") + 1
        raise error([ScenarioIssue(str(path), line, "", "the file is not UTF-8 text")]) from None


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


def _toml_issue(name: str, text: str, err: Exception) -> ScenarioIssue:
    message = str(err)
    line = getattr(err, "lineno", None)
    m = re.search(r"\(at line (\d+), column \d+\)|\(at end of document\)", message)
    if m:
        if line is None:
            line = int(m.group(1)) if m.group(1) else text.count("\n") + 1
        message = message[: m.start()].rstrip()
    msg = getattr(err, "msg", None)
    if isinstance(msg, str) and msg:
        message = msg
    return ScenarioIssue(name, int(line or 1), "", f"invalid TOML: {message}")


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
        return model.model_validate(dict(raw))  # type: ignore[return-value]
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


def _check_semantics(
    top: ScenarioFile, controller: ControllerConfig, facts: RobotFacts, issues: _Collector
) -> tuple[float, str, float, int, int, int] | None:
    """Checks that need the robot; returns (timestep, integrator, period, nsub, n, stride)."""
    m, task, drive = facts.n_cables, facts.task or "", facts.drive or ""
    ov = top.robot.overrides
    ovp = ("robot", "overrides")

    # ---- overrides that apply to this robot only
    if ov.cable_stiffness is not None and drive != "elastic_winch":
        issues.add(
            (*ovp, "cable_stiffness"), f"applies to elastic cables; this robot's are {drive}"
        )
    for key in ("winch_inertia", "winch_damping"):
        if getattr(ov, key) is not None and drive not in _WINCH_DRIVES:
            issues.add((*ovp, key), f"applies to winch/pulley drives; this robot's is {drive}")
    if ov.tension_max is not None and drive != "force":
        issues.add(
            (*ovp, "tension_max"), f"applies to force-controlled cables; this robot's is {drive}"
        )
    if ov.cable_inertia and not facts.has_cable_density:
        issues.add(
            (*ovp, "cable_inertia"), "this robot declares no cablesim_cable_density (rod model)"
        )
    inertia_on = ov.cable_inertia if ov.cable_inertia is not None else facts.has_cable_density
    if ov.cable_weight and not inertia_on:
        issues.add((*ovp, "cable_weight"), "needs the cable inertia model (cable_inertia = true)")

    # ---- rates
    for key in ("timestep", "integrator"):
        if getattr(ov, key) is not None and getattr(top.physics, key) is not None:
            issues.add((*ovp, key), "given twice: set it in [physics] only")
    timestep = top.physics.timestep or ov.timestep or facts.timestep
    integrator = str(top.physics.integrator or ov.integrator or facts.integrator).lower()
    period = top.control.period if top.control.period is not None else timestep
    nsub = _multiple(period, timestep)
    if nsub is None:
        issues.add(
            ("control", "period"),
            f"{period} s must be a positive integer multiple of the physics timestep "
            f"{timestep} s (within {PERIOD_TOLERANCE:g} relative)",
        )
    n_periods = _multiple(top.duration, period)
    if n_periods is None and nsub is not None:
        issues.add(
            ("duration",),
            f"{top.duration} s must be a positive integer multiple of the control period "
            f"{period} s (within {PERIOD_TOLERANCE:g} relative)",
        )
    record_every = 1
    if top.recording.rate != "every_step":
        stride = _multiple(1.0 / float(top.recording.rate), period)
        if stride is None:
            issues.add(
                ("recording", "rate"),
                f"{top.recording.rate} Hz must divide the control rate {1.0 / period:g} Hz",
            )
        else:
            record_every = stride

    # ---- initial state
    ini = top.initial
    ip = ("initial",)
    if ini.keyframe is not None and ini.keyframe not in facts.keyframes:
        issues.add(
            (*ip, "keyframe"),
            f"no keyframe {ini.keyframe!r}; the robot has {list(facts.keyframes)}",
        )
    if ini.position is not None and len(ini.position) != _TASK_POSITION_SIZE[task]:
        issues.add(
            (*ip, "position"),
            f"a {task} robot's task position has {_TASK_POSITION_SIZE[task]} entries, got "
            f"{len(ini.position)}",
        )
    if ini.velocity is not None and len(ini.velocity) != _TASK_VELOCITY_SIZE[task]:
        issues.add(
            (*ip, "velocity"),
            f"a {task} robot's task velocity has {_TASK_VELOCITY_SIZE[task]} entries, got "
            f"{len(ini.velocity)}",
        )
    if ini.orientation is not None and task != "spatial":
        issues.add(
            (*ip, "orientation"), f"only spatial robots take an orientation; this one is {task}"
        )
    if ini.rest_length is not None:
        if drive not in _SPOOL_DRIVES:
            issues.add((*ip, "rest_length"), f"{drive} cables have no rest length to set")
        elif len(ini.rest_length) != m:
            issues.add(
                (*ip, "rest_length"),
                f"expected {m} entries (one per cable), got {len(ini.rest_length)}",
            )

    # ---- controller
    cp = ("controller",)
    _check_controller_plugin(controller, facts, issues)
    if isinstance(controller, OpenLoopConfig):
        commands: list[tuple[Path_, list[float]]] = []
        if controller.command is not None:
            commands.append(((*cp, "command"), controller.command))
        for k, entry in enumerate(controller.schedule or []):
            commands.append(((*cp, "schedule", k, "command"), entry.command))
        for where, command in commands:
            if len(command) != m:
                issues.add(where, f"expected {m} entries (one per cable), got {len(command)}")
            elif drive == "force" and any(x < 0 for x in command):
                issues.add(where, "cable tensions must be >= 0 N (a cable cannot push)")
    elif isinstance(controller, (CableSpacePDConfig, ComputedTorqueConfig, DecentralizedPDConfig)):
        size = m if isinstance(controller, CableSpacePDConfig) else facts.n_dof
        what = "cable" if isinstance(controller, CableSpacePDConfig) else "task DOF"
        for key in ("kp", "kv", "ks", "kd"):
            gain = getattr(controller, key, None)
            if isinstance(gain, list) and len(gain) != size:
                issues.add(
                    (*cp, key), f"expected one number or {size} (one per {what}), got {len(gain)}"
                )
        if isinstance(controller, DecentralizedPDConfig) and controller.tension.method not in (
            "qp",
            "pinv",
        ):
            issues.add(
                (*cp, "tension", "method"),
                f"decentralized_pd resolves the redundancy with 'qp' or 'pinv', "
                f"not {controller.tension.method!r}",
            )
        if isinstance(controller, CableSpacePDConfig):
            if (
                controller.target_rest_length is not None
                and len(controller.target_rest_length) != m
            ):
                issues.add(
                    (*cp, "target_rest_length"),
                    f"expected {m} entries (one per cable), "
                    f"got {len(controller.target_rest_length)}",
                )
            if controller.target == "trajectory" and top.trajectory is None:
                issues.add((*cp, "target"), "target = 'trajectory' needs a [trajectory] table")

    # ---- fields that do not apply to this robot, paths that leave the output folder
    _check_rotation_fields(top, task, issues)
    _check_recording_path(top.recording.path, issues)

    # ---- render, compare
    cam = top.render.camera
    presets = ("front", "top", "iso", "track")  # the renderer synthesises those a model lacks
    if cam is not None and cam not in facts.cameras and cam not in presets:
        issues.add(
            ("render", "camera"),
            f"no camera {cam!r}; the model has {list(facts.cameras)}, presets {list(presets)}",
        )
    for key in ("width", "height"):
        if getattr(top.render, key) % 2:
            issues.add(("render", key), "must be even (H.264 with 4:2:0 chroma)")
    if top.compare.tolerances and drive == "force":
        for key in ("motor_angle", "motor_velocity"):
            if key in top.compare.tolerances:
                issues.add(("compare", "tolerances", key), "force-controlled cables have no motor")

    if nsub is None or n_periods is None:
        return None
    return timestep, integrator, period, nsub, n_periods, record_every


#: ``[trajectory]`` fields that set an orientation (every trajectory type's spelling)
_TRAJECTORY_ORIENTATION_FIELDS = (
    "orientation",
    "start_orientation",
    "end_orientation",
    "orientations",
)
#: record fields (``[compare.tolerances]`` keys) that are zero by construction on a robot that
#: cannot rotate
_ROTATION_FIELDS = ("orientation", "angular_velocity")


def _written_keys(section: Any) -> list[str]:
    """The keys a table of the file sets: a plain TOML table or a validated model."""
    if isinstance(section, Mapping):
        return [str(k) for k in section]
    return sorted(getattr(section, "model_fields_set", ()))


def _check_rotation_fields(top: ScenarioFile, task: str, issues: _Collector) -> None:
    """Orientations given to a robot that cannot rotate (``planar_translational``): the run
    would track a rotation the platform never makes and report it as an error."""
    if task != "planar_translational":
        return
    why = "a planar_translational robot cannot rotate (its platform only translates); remove it"
    if top.trajectory is not None:
        for key in _written_keys(top.trajectory):
            if key in _TRAJECTORY_ORIENTATION_FIELDS:
                issues.add(("trajectory", key), why)
    for key in _ROTATION_FIELDS:
        if key in top.compare.tolerances:
            issues.add(("compare", "tolerances", key), why)


def _check_recording_path(path: str | None, issues: _Collector) -> None:
    """``recording.path`` must name a file inside the output folder: relative, without ``..``
    segments or a home-folder ``~`` (a scenario from someone else must not write elsewhere)."""
    if path is None:
        return
    where = ("recording", "path")
    parts = re.split(r"[/\\]", path)
    if not path.strip() or not parts[-1] or parts[-1] in (".", ".."):
        issues.add(where, f"expected a file name inside the output folder, got {path!r}")
    elif path.startswith(("/", "\\", "~")) or re.match(r"^[A-Za-z]:", path):
        issues.add(
            where,
            f"{path!r} is outside the output folder: give a path relative to it "
            "(the folder is chosen with --out)",
        )
    elif ".." in parts:
        issues.add(
            where,
            f"{path!r} leaves the output folder ('..'): give a path inside it "
            "(the folder is chosen with --out)",
        )


def _check_controller_plugin(
    controller: ControllerConfig, facts: RobotFacts, issues: _Collector
) -> None:
    """The registry entry's checks: the drives and tasks it suits, its input kind, and its own
    ``check(config, facts)``."""
    from cablesim.plugins import controllers

    cp = ("controller",)
    entry = controllers.get(str(getattr(controller, "type", "")))
    why = entry.fits(facts.drive or "", facts.task or "")
    if why is not None:
        issues.add((*cp, "type"), why)
        return
    reason = _controller_fits(str(controller.type), facts)
    if reason is not None:
        issues.add((*cp, "type"), reason)
        return
    check = entry.check_function
    if check is not None:
        for path, reason in check(controller, facts) or ():
            issues.add((*cp, *path), reason)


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
