"""Options of the tension distribution, as a controller and a scenario's ``[controller.tension]``
table give them."""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any

__all__ = ["TensionOptions"]


@dataclass(frozen=True)
class TensionOptions:
    """How a controller turns a requested wrench into cable tensions.

    Attributes:
        method: a registered tension method (:mod:`cablesim.tension`): ``"qp"`` (min
            ½‖t − t_ref‖², the default), ``"lp"`` (min Σ t or Σ τ, paper 001), ``"pinv"``
            (minimum-norm pseudo-inverse without bounds, paper 002) or a plug-in's.
        solver: ``"daqp"`` (the fast direct path, default) or any qpsolvers backend name
            (``"clarabel"``, ``"quadprog"``, ...).
        t_min: lower tension bound [N] (all cables taut above it).
        t_max: upper tension bound [N].
        t_ref: preferred tension of the QP [N]; ``None`` = the middle of [t_min, t_max].
        fallback: what an infeasible wrench does: ``"least_violation"`` (the bounded tensions that
            come closest to the wrench; the step is flagged), ``"clip"`` or ``"raise"``.
    """

    method: str = "qp"
    solver: str = "daqp"
    t_min: float = 1.0
    t_max: float = 1000.0
    t_ref: float | None = None
    fallback: str = "least_violation"

    def __post_init__(self) -> None:
        from cablesim.plugins import tension_methods

        if self.method not in tension_methods:
            raise ValueError(f"unknown tension method {self.method!r}; {tension_methods.known()}")
        if self.fallback not in ("least_violation", "clip", "raise"):
            raise ValueError(
                f"fallback must be 'least_violation', 'clip' or 'raise', got {self.fallback!r}"
            )
        if not self.t_min < self.t_max:
            raise ValueError(f"t_min ({self.t_min}) must be below t_max ({self.t_max})")

    @property
    def reference(self) -> float:
        """The QP's preferred tension [N]."""
        return 0.5 * (self.t_min + self.t_max) if self.t_ref is None else self.t_ref

    @classmethod
    def from_dict(cls, values: dict[str, Any] | None) -> TensionOptions:
        """Build from a mapping; unknown keys raise ``ValueError``."""
        values = dict(values or {})
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(values) - known)
        if unknown:
            raise ValueError(f"unknown tension option(s) {unknown}; known: {sorted(known)}")
        return cls(**values)
