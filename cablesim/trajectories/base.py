"""The interface every reference trajectory implements."""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from cablesim.trajectories.point import TrajectoryPoint, TrajectoryPoints

__all__ = ["Trajectory", "as_position", "as_times", "batch_applies", "points_at"]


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

    def evaluate_many(self, times: ArrayLike) -> TrajectoryPoints:
        """The reference at each of ``times`` [s], shape (n,): ``evaluate`` at each, stacked.

        The shipped trajectories override it with numpy over all the times at once (the same
        operations in the same order as ``evaluate``; numpy's sin and cos may differ from
        Python's by an ulp). Callers go through :func:`points_at`, which keeps to ``evaluate``
        for a subclass that overrides ``evaluate`` below the class that gives its
        ``evaluate_many``.
        """
        t = as_times(times)
        return TrajectoryPoints.stack([self.evaluate(float(x)) for x in t], self.dim)


def as_times(times: ArrayLike) -> np.ndarray:
    """``times`` [s] as a float64 array of shape (n,) (a scalar: n = 1).

    Raises:
        ValueError: not a number or a flat sequence of numbers.
    """
    try:
        t = np.array(times, dtype=float, ndmin=1)
    except (TypeError, ValueError):
        raise ValueError(f"times must be a list of numbers [s], got {times!r}") from None
    if t.ndim != 1:
        raise ValueError(f"times must have shape (n,), got {t.shape}")
    return t


def _owner(cls: type, name: str) -> type | None:
    """The class of ``cls``'s MRO whose body defines ``name`` (None: none does)."""
    return next((c for c in cls.__mro__ if name in c.__dict__), None)


def batch_applies(cls: type, batch: str, single: str) -> bool:
    """Whether the method ``batch`` of ``cls`` (all instants at once) computes what its method
    ``single`` (one instant) does: the class that defines ``batch`` is the one that defines
    ``single`` or a subclass of it. A subclass that overrides ``single`` alone gets False."""
    many, one = _owner(cls, batch), _owner(cls, single)
    return many is not None and one is not None and issubclass(many, one)


def points_at(trajectory: Any, times: ArrayLike) -> TrajectoryPoints:
    """The reference at each of ``times`` [s], shape (n,), of any trajectory: its
    ``evaluate_many`` where that computes what its ``evaluate`` does (:func:`batch_applies`),
    else ``evaluate`` at each instant (a plug-in trajectory with ``evaluate`` alone, whether a
    :class:`Trajectory` or not, or a subclass that changed ``evaluate``)."""
    t = as_times(times)
    if batch_applies(type(trajectory), "evaluate_many", "evaluate"):
        return trajectory.evaluate_many(t)
    points = [trajectory.evaluate(float(x)) for x in t]
    dim = points[0].position.shape[0] if points else int(getattr(trajectory, "dim", 3))
    return TrajectoryPoints.stack(points, dim)
