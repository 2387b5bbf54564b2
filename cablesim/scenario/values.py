"""Validators of single scenario values (gains, rates, integrator names) and the base model of
every scenario section (strict TOML types, unknown fields rejected)."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Annotated, Any

from pydantic import BaseModel, ConfigDict, Field, PlainValidator

__all__ = ["INTEGRATOR_NAMES"]

INTEGRATOR_NAMES = ("rk4", "euler", "implicit", "implicitfast")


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
