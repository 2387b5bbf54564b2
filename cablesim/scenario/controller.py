"""The ``[controller]`` tables of the built-in controllers (a plug-in brings its own model),
and the ``[controller.tension]`` options they share."""

from __future__ import annotations

import itertools
from typing import Literal

from pydantic import BaseModel, field_validator, model_validator

from cablesim.scenario.values import Feedforward, Gain, NonNegativeFloat, PositiveFloat, _Section

__all__ = [
    "CONTROLLER_TYPES",
    "CableSpacePDConfig",
    "ComputedTorqueConfig",
    "ControllerConfig",
    "DecentralizedPDConfig",
    "OpenLoopConfig",
    "ScheduleEntry",
    "TensionSection",
]

#: the built-in controllers (every registered one: ``cablesim.plugins.controllers``)
CONTROLLER_TYPES = ("open_loop", "cable_space_pd", "computed_torque", "decentralized_pd")


class TensionSection(_Section):
    """``[controller.tension]``: options of the tension distribution (``TensionOptions``)."""

    method: str = "qp"
    """a registered tension method (``cablesim.plugins.tension_methods``): "qp", "lp", "pinv"
    or a plug-in's"""
    solver: str = "daqp"
    t_min: NonNegativeFloat = 1.0
    """[N]"""
    t_max: PositiveFloat = 1000.0
    """[N]"""
    t_ref: NonNegativeFloat | None = None
    """[N]"""
    fallback: Literal["least_violation", "clip", "raise"] = "least_violation"

    @field_validator("method")
    @classmethod
    def _registered(cls, name: str) -> str:
        from cablesim.plugins import tension_methods

        if name not in tension_methods:
            raise ValueError(f"unknown tension method {name!r}; {tension_methods.known()}")
        return name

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
