"""Open-loop commands: constant or piecewise-constant motor torques or cable tensions.

The command is what the robot's actuators take: motor torques [N·m] for winch and pulley drives,
cable tensions [N] for force-controlled cables (paper 002's open-loop tests set every tension to
0 N or 100 N). The state and the reference are ignored.

The law is :func:`schedule_entry` and :func:`write_open_loop_command`: plain functions over
arrays that :class:`OpenLoop` calls as they are and the compiled loop compiles
(:mod:`cablesim.compiled.open_loop`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from cablesim.control.controller import Controller, ControlOutput
from cablesim.control.solver_status import OPEN_LOOP
from cablesim.state import RobotState

__all__ = ["SCHEDULE_TIME_TOLERANCE", "OpenLoop", "schedule_entry", "write_open_loop_command"]

#: A schedule entry starting at t_k applies from the first control instant t >= t_k − tol with
#: tol = 1e-9·max(1, |t_k|) [s]: control instants k·T carry a few ulps of rounding, so an entry
#: written at a multiple of the period starts exactly there rather than one period late.
SCHEDULE_TIME_TOLERANCE = 1e-9


def schedule_entry(times: np.ndarray, t: float) -> int:
    """Index of the schedule entry in force at ``t`` [s]: the last k with
    t_k <= t + SCHEDULE_TIME_TOLERANCE·max(1, |t|) (0 before the first), for the start times
    ``times`` (K,) [s] in increasing order."""
    tol = SCHEDULE_TIME_TOLERANCE * max(1.0, abs(t))
    k = np.searchsorted(times, t + tol, side="right") - 1
    return max(k, 0)


def write_open_loop_command(
    times: np.ndarray,
    commands: np.ndarray,
    tension_is_command: bool,
    t: float,
    command: np.ndarray,
    tension_command: np.ndarray,
) -> None:
    """The command in force at ``t`` [s] into ``command`` (m,), and into ``tension_command``
    (m,) the tensions asked for: the command itself for force-controlled cables
    (``tension_is_command``), NaN for torque-driven winches. ``commands`` (K, m) holds the
    schedule's commands [N·m or N], one row per start time of ``times`` (K,) [s]."""
    row = commands[schedule_entry(times, t)]
    command[:] = row
    if tension_is_command:
        tension_command[:] = row
    else:
        tension_command[:] = np.nan


class OpenLoop(Controller):
    """Holds ``command`` (shape (m,)), or follows ``schedule`` = [(t_k [s], command_k)]:
    command_k applies on [t_k, t_{k+1}).

    Args:
        command: a constant command, shape (m,).
        schedule: (start time [s], command) pairs with strictly increasing times, the first at 0.
        input_kind: ``"motor_torque"`` [N·m] or ``"cable_tension"`` [N].

    ``tension_command`` is the command itself for force-controlled cables; for torque-driven
    winches no tension is asked for, so it is NaN.
    """

    def __init__(
        self,
        command: Sequence[float] | np.ndarray | None = None,
        schedule: Sequence[tuple[float, Sequence[float] | np.ndarray]] | None = None,
        input_kind: str = "motor_torque",
    ) -> None:
        if (command is None) == (schedule is None):
            raise ValueError("give exactly one of command and schedule")
        if input_kind not in ("motor_torque", "cable_tension"):
            raise ValueError(
                f"input_kind must be motor_torque or cable_tension, got {input_kind!r}"
            )
        self.input_kind = input_kind
        entries = [(0.0, command)] if schedule is None else list(schedule)
        if not entries:
            raise ValueError("schedule must have at least one entry")
        self.times = np.array([float(t) for t, _ in entries])
        commands = [np.array(c, dtype=float) for _, c in entries]
        if self.times[0] != 0.0:
            raise ValueError(f"the schedule must start at t = 0, not {self.times[0]}")
        if np.any(np.diff(self.times) <= 0):
            raise ValueError(f"schedule times must increase strictly, got {self.times.tolist()}")
        shapes = {c.shape for c in commands}
        if len(shapes) != 1 or commands[0].ndim != 1:
            raise ValueError(f"every command must have the same shape (m,), got {sorted(shapes)}")
        if not all(np.all(np.isfinite(c)) for c in commands):
            raise ValueError("commands must be finite")
        if input_kind == "cable_tension" and any(np.any(c < 0) for c in commands):
            raise ValueError("cable tensions must be >= 0 N")
        self._schedule = np.vstack(commands)  # (K, m), one row per entry
        self._schedule.flags.writeable = False
        self.commands = list(self._schedule)
        """the schedule's commands, shape (m,) each (read-only rows of one array)"""

    @property
    def n_cables(self) -> int:
        return int(self.commands[0].shape[0])

    def command_at(self, t: float) -> np.ndarray:
        """The command in force at time ``t`` [s], shape (m,) (read-only)."""
        return self.commands[schedule_entry(self.times, t)]

    def kernel_params(self) -> dict[str, Any]:
        """What :func:`write_open_loop_command` takes of the controller: ``times`` (K,) [s],
        ``commands`` (K, m) [N·m or N] (read-only) and ``tension_is_command``."""
        return {
            "times": self.times,
            "commands": self._schedule,
            "tension_is_command": self.input_kind == "cable_tension",
        }

    def compute(self, t: float, state: RobotState, reference: Any) -> ControlOutput:
        command = np.empty(self.n_cables)
        tension = np.empty(self.n_cables)
        write_open_loop_command(
            self.times,
            self._schedule,
            self.input_kind == "cable_tension",
            t,
            command,
            tension,
        )
        return ControlOutput(
            command=command, tension_command=tension, solver_status=OPEN_LOOP, feasible=True
        )

    @classmethod
    def from_config(cls, config: Mapping[str, Any], robot: Any) -> OpenLoop:
        """From a scenario's ``[controller]`` table (``command`` or ``schedule`` = [{t, command}]).

        The input kind follows ``robot.drive`` (its ``input_kind``: tensions for force-controlled
        cables, torques for winches and pulleys).
        """
        known = {"command", "schedule"}
        unknown = sorted(set(config) - known)
        if unknown:
            raise ValueError(f"open_loop: unknown field(s) {unknown}; expected {sorted(known)}")
        kind = robot.drive.input_kind
        schedule = config.get("schedule")
        entries = None
        if schedule is not None:
            entries = [(float(e["t"]), e["command"]) for e in schedule]
        controller = cls(command=config.get("command"), schedule=entries, input_kind=kind)
        if controller.n_cables != robot.n_cables:
            raise ValueError(
                f"open_loop: commands have {controller.n_cables} entries, the robot has "
                f"{robot.n_cables} cables"
            )
        return controller
