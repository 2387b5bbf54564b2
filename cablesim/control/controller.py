"""The controller interface: (time, robot state, reference) → motor commands.

Every controller in :mod:`cablesim.control` derives from :class:`Controller`. It reads the plant
only through a :class:`~cablesim.state.RobotState`, so the same controller drives the MuJoCo robot
and the analytic models; model terms it needs come from its own (analytic) model of the robot.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from cablesim.state import RobotState

__all__ = ["ControlOutput", "Controller"]


@dataclass
class ControlOutput:
    """What a controller commands for one control period."""

    command: np.ndarray
    """actuator command, shape (m,): motor torques [N·m] (winch/pulley drives) or cable
    tensions [N] (force-controlled cables)"""
    tension_command: np.ndarray
    """cable tensions the distribution asked for [N], shape (m,)"""
    solver_status: str = "optimal"
    """tension solver outcome: "optimal", "fallback:<policy>", "pseudo_inverse", "open_loop", ..."""
    feasible: bool = True
    """False when the requested wrench was not feasible and a fallback was used"""
    info: dict[str, Any] = field(default_factory=dict)
    """extra diagnostics (requested wrench, active bounds, ...)"""


class Controller(ABC):
    """Base class of the controllers.

    ``input_kind`` says what :attr:`ControlOutput.command` is: ``"motor_torque"`` or
    ``"cable_tension"``; the runner checks it against the robot's drive.
    """

    input_kind: str = "motor_torque"

    def reset(self, state: RobotState) -> None:  # noqa: B027 - optional hook
        """Called once with the initial state before the first :meth:`compute`."""

    @abstractmethod
    def compute(self, t: float, state: RobotState, reference: Any) -> ControlOutput:
        """Command for the control period starting at ``t`` [s].

        Args:
            t: time [s].
            state: the plant's state at ``t``.
            reference: the trajectory point at ``t`` (a ``cablesim.trajectory`` point, or ``None``
                for controllers that need none).
        """
