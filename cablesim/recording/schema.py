"""The record logged once per control step: its JSON Schema, a builder from a
:class:`~cablesim.state.RobotState`, and a validator (the :mod:`jsonschema` library's) whose
errors read ``PATH: why``.

Shapes use ``m`` for the number of cables. Every array is a JSON array of numbers.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import jsonschema
import numpy as np

from cablesim.state import RobotState

__all__ = [
    "CABLE_FIELDS",
    "JSON_SCHEMA_DIALECT",
    "MOTOR_FIELDS",
    "REQUIRED_FIELDS",
    "SCHEMA_NAME",
    "record_schema",
    "state_record",
    "validate",
]

SCHEMA_NAME = "cablesim.RobotRecord"
JSON_SCHEMA_DIALECT = "https://json-schema.org/draft/2020-12/schema"

# JSON has no NaN or infinity: orjson writes them as null, the reader turns null back into NaN.
# The schema in the file says "number" all the same: Foxglove reads one type per field and
# refuses a channel whose schema has a type list such as ["number", "null"]
# (cablesim.recording.foxglove.foxglove_schema_errors); the recorder checks records against the
# nullable variant.
_NUMBER: dict[str, Any] = {"type": "number"}
_NULLABLE: dict[str, Any] = {"type": ["number", "null"]}

# name -> (description with unit, fixed length, None for one entry per cable, 0 for free length)
_ARRAYS: dict[str, tuple[str, int | None]] = {
    "position": ("platform reference point, world frame [m], shape (3,)", 3),
    "orientation": ("platform orientation quaternion [w, x, y, z], shape (4,)", 4),
    "linear_velocity": ("platform reference point velocity, world frame [m/s], shape (3,)", 3),
    "angular_velocity": ("platform angular velocity, world frame [rad/s], shape (3,)", 3),
    "reference_position": ("commanded platform reference point [m], shape (3,)", 3),
    "reference_orientation": ("commanded orientation quaternion [w, x, y, z], shape (4,)", 4),
    "cable_length": ("geometric (stretched) cable length L1 [m], shape (m,)", None),
    "cable_rest_length": ("unstretched cable length L2 [m], shape (m,)", None),
    "tension": ("tension each cable carries [N], shape (m,)", None),
    "tension_command": ("tension the controller asked for [N], shape (m,)", None),
    "motor_angle": ("winch/pulley angle [rad], shape (m,)", None),
    "motor_velocity": ("winch/pulley angular velocity [rad/s], shape (m,)", None),
    "motor_torque": ("winch/pulley motor torque [N·m], shape (m,)", None),
    "passive_joint_angle": ("passive joint angles [rad] (SCARA shoulder, elbow, ...)", None),
    "passive_joint_velocity": ("passive joint rates [rad/s], as passive_joint_angle", None),
    "task_position": (
        "task coordinates: planar (x, y, φ), translational (x, y), spatial (x, y, z) [m, rad]",
        0,
    ),
    "task_reference": ("commanded task coordinates, as task_position", 0),
}

#: fields every record carries
REQUIRED_FIELDS: tuple[str, ...] = (
    "t",
    "position",
    "orientation",
    "linear_velocity",
    "angular_velocity",
    "reference_position",
    "reference_orientation",
    "cable_length",
    "cable_rest_length",
    "tension",
    "tension_command",
    "solver_status",
)
#: per-cable arrays (length m)
CABLE_FIELDS: tuple[str, ...] = (
    "cable_length",
    "cable_rest_length",
    "tension",
    "tension_command",
    "motor_angle",
    "motor_velocity",
    "motor_torque",
)
#: present for winch and pulley drives, left out for force-controlled cables
MOTOR_FIELDS: tuple[str, ...] = ("motor_angle", "motor_velocity", "motor_torque")


def record_schema(n_cables: int | None = None, *, nullable: bool = False) -> dict[str, Any]:
    """The JSON Schema (draft 2020-12) of one record.

    Args:
        n_cables: m; when given, per-cable arrays must have exactly m entries.
        nullable: array items may be ``null`` (a non-finite value, as orjson writes it). The
            schema written to a log says plain ``number``, the one Foxglove can read; records
            are checked against the nullable one.

    Extra fields are allowed when they are a number or an array of numbers.
    """
    number = _NULLABLE if nullable else _NUMBER
    properties: dict[str, Any] = {
        "t": {"type": "number", "description": "simulation time [s]"},
        "solver_status": {
            "type": "string",
            "description": "status of the tension distribution (for example 'optimal')",
        },
    }
    for name, (description, length) in _ARRAYS.items():
        spec: dict[str, Any] = {"type": "array", "items": number}
        if length in (3, 4):
            spec["minItems"] = spec["maxItems"] = length
        elif length is None and n_cables is not None and not name.startswith("passive_joint"):
            spec["minItems"] = n_cables
            spec["maxItems"] = n_cables
        spec["description"] = description
        properties[name] = spec
    return {
        "$schema": JSON_SCHEMA_DIALECT,
        "title": SCHEMA_NAME,
        "description": "State of a cable-driven parallel robot at one control step.",
        "type": "object",
        "properties": properties,
        "required": list(REQUIRED_FIELDS),
        "additionalProperties": {"anyOf": [number, {"type": "array", "items": number}]},
    }


def state_record(
    state: RobotState,
    *,
    reference_position: np.ndarray,
    reference_orientation: np.ndarray,
    tension_command: np.ndarray,
    solver_status: str,
    motor_torque: np.ndarray | None = None,
    task_reference: np.ndarray | None = None,
) -> dict[str, Any]:
    """The record of one control step (without ``t``, which :meth:`Recorder.record` adds).

    Args:
        state: the plant's state.
        reference_position: commanded platform point [m], shape (3,).
        reference_orientation: commanded quaternion [w, x, y, z], shape (4,).
        tension_command: tensions the controller asked for [N], shape (m,).
        solver_status: status string of the tension distribution.
        motor_torque: winch/pulley torques [N·m], shape (m,); ``None`` for force-controlled cables.
        task_reference: commanded task coordinates, shape (n,), logged as ``task_reference``.

    The motor fields are left out when the state has no motor angles (force-controlled cables),
    ``passive_joint_angle`` when the robot has no passive joints.
    """
    record: dict[str, Any] = {
        "position": state.position,
        "orientation": state.orientation,
        "linear_velocity": state.linear_velocity,
        "angular_velocity": state.angular_velocity,
        "reference_position": reference_position,
        "reference_orientation": reference_orientation,
        "cable_length": state.cable_length,
        "cable_rest_length": state.cable_rest_length,
        "tension": state.tension,
        "tension_command": tension_command,
        "solver_status": solver_status,
        "task_position": state.task_position,
    }
    if task_reference is not None:
        record["task_reference"] = task_reference
    if state.motor_angle.size:
        record["motor_angle"] = state.motor_angle
        record["motor_velocity"] = state.motor_velocity
        if motor_torque is not None:
            record["motor_torque"] = motor_torque
    if state.passive_joint_angle.size:
        record["passive_joint_angle"] = state.passive_joint_angle
    return record


def _message(error: jsonschema.ValidationError) -> str:
    """One error as ``PATH: why``, in the wording the recorder's errors use."""
    keyword, value, instance = error.validator, error.validator_value, error.instance
    path = error.json_path
    if keyword == "type":
        kinds = [value] if isinstance(value, str) else list(value)
        return f"{path}: expected {' or '.join(kinds)}, got {type(instance).__name__}"
    if keyword == "required":
        # one error per missing name; the message quotes it as 'name' is a required property
        name = error.message.rsplit(" is a required property", 1)[0]
        return f"{path}: missing required field {name}"
    if keyword == "minItems":
        return f"{path}: {len(instance)} items, expected at least {value}"
    if keyword == "maxItems":
        return f"{path}: {len(instance)} items, expected at most {value}"
    if keyword == "minimum":
        return f"{path}: {instance} below the minimum {value}"
    if keyword == "maximum":
        return f"{path}: {instance} above the maximum {value}"
    if keyword == "const":
        return f"{path}: expected {value!r}, got {instance!r}"
    if keyword == "anyOf":
        return f"{path}: matches none of anyOf"
    if keyword == "oneOf":
        return f"{path}: {instance!r} matches none or several of oneOf, expected exactly 1"
    return f"{path}: {error.message}"


def validate(instance: Any, schema: Mapping[str, Any], path: str = "$") -> list[str]:
    """Errors of ``instance`` (decoded JSON) against ``schema`` (draft 2020-12); empty when it
    conforms.

    The check is :class:`jsonschema.Draft202012Validator`'s; each error reads ``PATH: why`` with
    ``PATH`` a JSON path below ``path`` (``$.entities[0].lines``). ``bool`` is not a number, as
    JSON Schema prescribes. The schema itself is not checked here (a test does that once with
    ``Draft202012Validator.check_schema``), so calling this stays cheap; the recorder calls it
    on a channel's first record only.
    """
    validator = jsonschema.Draft202012Validator(schema)
    errors = []
    for error in validator.iter_errors(instance):
        message = _message(error)
        if path != "$":
            message = path + message[1:]
        if message not in errors:
            errors.append(message)
    return errors
