"""Exceptions owned by cablesim. Every error the package raises on purpose derives from
:class:`CablesimError`."""

from __future__ import annotations

from typing import Any

__all__ = [
    "CablesimError",
    "InfeasibleTensions",
    "MassiveCables",
    "ModelError",
    "RobotNotFound",
    "SimulationDiverged",
]


class CablesimError(Exception):
    """Root of every cablesim exception."""


class RobotNotFound(CablesimError):
    """A robot name or MJCF path could not be resolved."""


class ModelError(CablesimError):
    """An MJCF model does not follow cablesim's naming conventions (docs/robot-conventions.md)."""


class MassiveCables(ModelError):
    """An analytic model of massless cables was asked to describe a robot that simulates the
    cables' mass: the comparison cannot be made (it is refused, not skipped)."""


class SimulationDiverged(CablesimError):
    """The simulated state became non-finite or MuJoCo raised a warning."""


class InfeasibleTensions(CablesimError):
    """No tension vector meets the wrench and the bounds.

    Attributes:
        problem: the problem that was solved (for example a ``qpsolvers.Problem``).
        solution: the best available (least-violation) solution, or ``None``.
        evidence: a mapping describing which bounds bind and the residuals.
    """

    def __init__(
        self,
        message: str,
        problem: Any = None,
        solution: Any = None,
        evidence: dict[str, Any] | None = None,
    ) -> None:
        super().__init__(message)
        self.problem = problem
        self.solution = solution
        self.evidence = evidence or {}
