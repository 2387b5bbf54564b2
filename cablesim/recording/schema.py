"""The record logged once per control step: its JSON Schema, a builder from a
:class:`~cablesim.state.RobotState`, and a small validator for the subset of JSON Schema it uses.

Shapes use ``m`` for the number of cables. Every array is a JSON array of numbers.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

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


_TYPE_CHECKS = {
    "object": lambda v: isinstance(v, dict),
    "array": lambda v: isinstance(v, list),
    "string": lambda v: isinstance(v, str),
    # JSON has one number type; bool is not a number even though Python says it is an int
    "number": lambda v: isinstance(v, (int, float)) and not isinstance(v, bool),
    "integer": lambda v: isinstance(v, int) and not isinstance(v, bool),
    "boolean": lambda v: isinstance(v, bool),
    "null": lambda v: v is None,
}


def validate(instance: Any, schema: Mapping[str, Any], path: str = "$") -> list[str]:
    """Errors of ``instance`` (decoded JSON) against ``schema``; empty when it conforms.

    Supports the keywords the record schema and the Foxglove scene schema use: ``type``,
    ``properties``, ``required``, ``additionalProperties``, ``items``, ``minItems``,
    ``maxItems``, ``anyOf``, ``oneOf``, ``const``, ``minimum``, ``maximum``. Annotations
    (``title``, ``description``, ``$schema``) are ignored, as JSON Schema prescribes.
    """
    errors: list[str] = []
    kind = schema.get("type")
    if kind is not None:
        kinds = [kind] if isinstance(kind, str) else kind
        if not any(_TYPE_CHECKS[k](instance) for k in kinds):
            return [f"{path}: expected {' or '.join(kinds)}, got {type(instance).__name__}"]
    if "anyOf" in schema and not any(not validate(instance, s, path) for s in schema["anyOf"]):
        errors.append(f"{path}: matches none of anyOf")
    if "const" in schema and not (
        type(instance) is type(schema["const"]) and instance == schema["const"]
    ):
        errors.append(f"{path}: expected {schema['const']!r}, got {instance!r}")
    if "oneOf" in schema:
        matches = sum(not validate(instance, s, path) for s in schema["oneOf"])
        if matches != 1:
            errors.append(f"{path}: {instance!r} matches {matches} of oneOf, expected exactly 1")
    if _TYPE_CHECKS["number"](instance):
        if "minimum" in schema and instance < schema["minimum"]:
            errors.append(f"{path}: {instance} below the minimum {schema['minimum']}")
        if "maximum" in schema and instance > schema["maximum"]:
            errors.append(f"{path}: {instance} above the maximum {schema['maximum']}")
    if isinstance(instance, dict):
        properties = schema.get("properties", {})
        errors.extend(
            f"{path}: missing required field {name!r}"
            for name in schema.get("required", ())
            if name not in instance
        )
        extra = schema.get("additionalProperties", True)
        for key, value in instance.items():
            if key in properties:
                errors.extend(validate(value, properties[key], f"{path}.{key}"))
            elif extra is False:
                errors.append(f"{path}: unexpected field {key!r}")
            elif isinstance(extra, Mapping):
                errors.extend(validate(value, extra, f"{path}.{key}"))
    if isinstance(instance, list):
        if "minItems" in schema and len(instance) < schema["minItems"]:
            errors.append(f"{path}: {len(instance)} items, expected at least {schema['minItems']}")
        if "maxItems" in schema and len(instance) > schema["maxItems"]:
            errors.append(f"{path}: {len(instance)} items, expected at most {schema['maxItems']}")
        if "items" in schema:
            for i, item in enumerate(instance):
                errors.extend(validate(item, schema["items"], f"{path}[{i}]"))
    return errors
