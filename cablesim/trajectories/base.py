"""The interface every reference trajectory implements."""

from __future__ import annotations

from abc import ABC, abstractmethod

import numpy as np
from numpy.typing import ArrayLike

from cablesim.trajectories.point import TrajectoryPoint

__all__ = ["Trajectory", "as_position"]


def as_position(value: ArrayLike, name: str, dim: int | None = None) -> np.ndarray:
    """``value`` as a finite read-only position [m], shape (d,) with d = 2 or 3 (or ``dim``).

    Raises ValueError naming ``name``.
    """
    try:
        p = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a list of 2 or 3 numbers [m], got {value!r}") from None
    if p.ndim != 1 or p.shape[0] not in (2, 3):
        raise ValueError(f"{name} must have shape (2,) or (3,), got {p.shape}")
    if dim is not None and p.shape[0] != dim:
        raise ValueError(f"{name} must have {dim} components like the others, got {p.shape[0]}")
    if not np.all(np.isfinite(p)):
        raise ValueError(f"{name} must be finite, got {p.tolist()}")
    p.flags.writeable = False
    return p


class Trajectory(ABC):
    """A reference pose as a function of time.

    The motion takes place on [t0, t_end] with ``t_end = t0 + duration``; before ``t0`` the
    trajectory holds its first point and from ``t_end`` on its final point, both at rest.
    """

    #: dimension d of the position: 2 (planar) or 3 (spatial)
    dim: int
    #: start of the motion [s]
    t0: float
    #: length of the motion [s] (0 for a hold or a step)
    duration: float

    @property
    def t_end(self) -> float:
        """End of the motion [s]; the final point holds from here on."""
        return self.t0 + self.duration

    @abstractmethod
    def evaluate(self, t: float) -> TrajectoryPoint:
        """The reference at time ``t`` [s]."""
