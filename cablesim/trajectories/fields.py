"""Field types of the trajectory config models (the ``[trajectory]`` table of a scenario).

Each trajectory type has a pydantic model of its table, registered with it
(:func:`cablesim.plugins.register_trajectory`); these are the shared pieces: positions,
orientations, times. The models are strict like the rest of a scenario (``"1.0"`` is not a
number, ``true`` is not a number, integers are accepted where floats go) and forbid unknown
fields; errors read as pydantic's ("Input should be ...").
"""

from __future__ import annotations

import math
from typing import Annotated, Any

from pydantic import BaseModel, ConfigDict, Field, PlainValidator

__all__ = [
    "Duration",
    "OrientationField",
    "Position",
    "StartTime",
    "TrajectoryConfig",
    "check_same_dimension",
]


class TrajectoryConfig(BaseModel):
    """Base of the trajectory config models: strict types, no unknown fields, finite floats.

    A subclass declares ``type: Literal["<name>"]`` and the factory's keyword arguments.
    """

    model_config = ConfigDict(strict=True, extra="forbid", allow_inf_nan=False, frozen=True)

    def factory_arguments(self) -> dict[str, Any]:
        """The fields the file sets, without ``type``: the factory's keyword arguments."""
        return {k: getattr(self, k) for k in self.model_fields_set if k != "type"}


#: a position [m]: 2 numbers (planar robots) or 3 (spatial)
Position = Annotated[list[float], Field(min_length=2, max_length=3)]
#: a duration [s] > 0
Duration = Annotated[float, Field(gt=0)]
#: a start time [s] ≥ 0 (the run starts at t = 0)
StartTime = Annotated[float, Field(ge=0)]


def _orientation(value: Any) -> float | list[float]:
    """A yaw angle [rad] or a quaternion [w, x, y, z] (non-zero)."""
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        if not math.isfinite(value):
            raise ValueError(f"Input should be a finite number, got {value!r}")
        return float(value)
    if isinstance(value, list) and len(value) == 4:
        if all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in value):
            q = [float(x) for x in value]
            if not all(math.isfinite(x) for x in q):
                raise ValueError(f"Input should be finite, got {value!r}")
            if math.sqrt(sum(x * x for x in q)) < 1e-9:
                raise ValueError("Input should be a non-zero quaternion [w, x, y, z]")
            return q
    raise ValueError(
        f"Input should be a yaw angle [rad] or a quaternion [w, x, y, z] (4 numbers), got {value!r}"
    )


#: an orientation: a yaw angle about z [rad] or a quaternion [w, x, y, z]
OrientationField = Annotated[Any, PlainValidator(_orientation)]


def check_same_dimension(first: tuple[str, list[float]], *others: tuple[str, Any]) -> None:
    """ValueError unless every position in ``others`` has as many entries as ``first``."""
    name0, p0 = first
    for name, p in others:
        if p is not None and len(p) != len(p0):
            raise ValueError(
                f"{name} has {len(p)} entries but {name0} has {len(p0)}: give both in 2-D or "
                "both in 3-D"
            )


def check_orientation_pair(start: Any, end: Any) -> None:
    """ValueError unless both orientations are given or neither."""
    if (start is None) != (end is None):
        raise ValueError("give both start_orientation and end_orientation, or neither")
