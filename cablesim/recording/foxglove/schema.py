"""The ``foxglove.SceneUpdate`` JSON Schema cablesim writes, and the check that Foxglove's
JSON Schema reader accepts a schema."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from cablesim.recording.foxglove.constants import (
    _NS_PER_S,
    LINE_LIST,
    LINE_LOOP,
    LINE_STRIP,
    SCENE_SCHEMA_NAME,
)

__all__ = [
    "foxglove_schema_errors",
    "scene_update_schema",
]


def _number(description: str) -> dict[str, Any]:
    return {"type": "number", "description": description}


def _object(
    title: str, description: str, properties: Mapping[str, Any], required: bool = True
) -> dict[str, Any]:
    schema: dict[str, Any] = {
        "title": title,
        "description": description,
        "type": "object",
        "properties": dict(properties),
    }
    if required:
        schema["required"] = list(properties)
    return schema


def _array(items: Mapping[str, Any], description: str) -> dict[str, Any]:
    return {"type": "array", "items": dict(items), "description": description}


def _xyz(title: str, description: str, what: str) -> dict[str, Any]:
    return _object(title, description, {a: _number(f"{a} coordinate {what}") for a in "xyz"})


def _time(title: str, description: str, signed_sec: bool) -> dict[str, Any]:
    # Foxglove: time has sec ≥ 0; duration's sec may be negative; nsec in [0, 1e9)
    sec: dict[str, Any] = {"type": "integer"} if signed_sec else {"type": "integer", "minimum": 0}
    schema = {
        "type": "object",
        "title": title,
        "properties": {
            "sec": sec,
            "nsec": {"type": "integer", "minimum": 0, "maximum": _NS_PER_S - 1},
        },
        "required": ["sec", "nsec"],
        "description": description,
    }
    return schema


def _vector3(description: str) -> dict[str, Any]:
    return _xyz("foxglove.Vector3", description, "length")


def _pose(description: str) -> dict[str, Any]:
    quaternion = _object(
        "foxglove.Quaternion",
        "Quaternion denoting orientation in 3D space",
        {a: _number(f"{a} value") for a in "xyzw"},
    )
    return _object(
        "foxglove.Pose",
        description,
        {"position": _vector3("Point denoting position in 3D space"), "orientation": quaternion},
    )


def _color(description: str) -> dict[str, Any]:
    names = {"r": "Red", "g": "Green", "b": "Blue", "a": "Alpha"}
    return _object(
        "foxglove.Color",
        description,
        {k: _number(f"{v} value between 0 and 1") for k, v in names.items()},
    )


def _enum(title: str, description: str, values: Sequence[tuple[str, int, str]]) -> dict[str, Any]:
    # Foxglove writes enumerations as oneOf over titled constants (its JSON reader requires it)
    return {
        "title": title,
        "description": description,
        "oneOf": [{"title": n, "const": v, "description": d} for n, v, d in values],
    }


def _unused(title: str, description: str, array_description: str) -> dict[str, Any]:
    """A primitive kind cablesim never draws: declared so that the entity is complete, and empty."""
    schema = _array(
        _object(title, f"{description} (none in cablesim scenes)", {}, required=False),
        array_description,
    )
    schema["maxItems"] = 0
    return schema


def scene_update_schema() -> dict[str, Any]:
    """The JSON Schema of the ``foxglove.SceneUpdate`` messages on :data:`SCENE_TOPIC`.

    It follows Foxglove's published ``SceneUpdate.json`` for every field cablesim writes:
    entities (timestamp, frame_id, id, lifetime, frame_locked, metadata, cubes, spheres, lines)
    and deletions. The other primitive arrays (arrows, cylinders, triangles, texts, models) are
    required by Foxglove and always empty here (``maxItems`` 0). Time and duration also require
    ``sec`` and ``nsec``, which cablesim always writes.
    """
    cube = _object(
        "foxglove.CubePrimitive",
        "A primitive representing a cube or rectangular prism",
        {
            "pose": _pose("Position of the center of the cube and orientation of the cube"),
            "size": _vector3("Size of the cube along each axis"),
            "color": _color("Color of the cube"),
        },
    )
    sphere = _object(
        "foxglove.SpherePrimitive",
        "A primitive representing a sphere or ellipsoid",
        {
            "pose": _pose("Position of the center of the sphere and orientation of the sphere"),
            "size": _vector3("Size (diameter) of the sphere along each axis"),
            "color": _color("Color of the sphere"),
        },
    )
    line_type = _enum(
        "foxglove.LineType",
        "Drawing primitive to use for lines",
        [
            ("LINE_STRIP", LINE_STRIP, "Connected line segments: 0-1, 1-2, ..., (n-1)-n"),
            ("LINE_LOOP", LINE_LOOP, "Closed polygon: 0-1, 1-2, ..., (n-1)-n, n-0"),
            ("LINE_LIST", LINE_LIST, "Individual line segments: 0-1, 2-3, 4-5, ..."),
        ],
    )
    point3 = _xyz("foxglove.Point3", "A point representing a position in 3D space", "position")
    line = _object(
        "foxglove.LinePrimitive",
        "A primitive representing a series of points connected by lines",
        {
            "type": line_type,
            "pose": _pose("Origin of lines relative to reference frame"),
            "thickness": _number("Line thickness"),
            "scale_invariant": {
                "type": "boolean",
                "description": "Indicates whether `thickness` is a fixed size in screen pixels "
                "(true), or specified in world coordinates and scales with distance from the "
                "camera (false)",
            },
            "points": _array(point3, "Points along the line"),
            "color": _color(
                "Solid color to use for the whole line. Ignored if `colors` is non-empty."
            ),
            "colors": _array(
                _color("A color in RGBA format"),
                "Per-point colors (if non-empty, must have the same length as `points`).",
            ),
            "indices": _array(
                {"type": "integer", "minimum": 0},
                "Indices into the `points` and `colors` attribute arrays, which can be used to "
                "avoid duplicating attribute data. If omitted or empty, indexing will not be used.",
            ),
        },
    )
    key_value = _object(
        "foxglove.KeyValuePair",
        "A key with its associated value",
        {
            "key": {"type": "string", "description": "Key"},
            "value": {"type": "string", "description": "Value"},
        },
    )
    entity = _object(
        "foxglove.SceneEntity",
        "A visual element in a 3D scene. An entity may be composed of multiple primitives which "
        "all share the same frame of reference.",
        {
            "timestamp": _time("time", "Timestamp of the entity", signed_sec=False),
            "frame_id": {"type": "string", "description": "Frame of reference"},
            "id": {
                "type": "string",
                "description": "Identifier for the entity. A entity will replace any prior "
                "entity on the same topic with the same `id`.",
            },
            "lifetime": _time(
                "duration",
                "Length of time (relative to `timestamp`) after which the entity should be "
                "automatically removed. Zero value indicates the entity should remain visible "
                "until it is replaced or deleted.",
                signed_sec=True,
            ),
            "frame_locked": {
                "type": "boolean",
                "description": "Whether the entity should keep its location in the fixed frame "
                "(false) or follow the frame specified in `frame_id` as it moves relative to the "
                "fixed frame (true)",
            },
            "metadata": _array(
                key_value,
                "Additional user-provided metadata associated with the entity. Keys must be "
                "unique.",
            ),
            "arrows": _unused(
                "foxglove.ArrowPrimitive", "A primitive representing an arrow", "Arrow primitives"
            ),
            "cubes": _array(cube, "Cube primitives"),
            "spheres": _array(sphere, "Sphere primitives"),
            "cylinders": _unused(
                "foxglove.CylinderPrimitive",
                "A primitive representing a cylinder, elliptic cylinder, or truncated cone",
                "Cylinder primitives",
            ),
            "lines": _array(line, "Line primitives"),
            "triangles": _unused(
                "foxglove.TriangleListPrimitive",
                "A primitive representing a set of triangles or a surface tiled by triangles",
                "Triangle list primitives",
            ),
            "texts": _unused(
                "foxglove.TextPrimitive", "A primitive representing a text label", "Text primitives"
            ),
            "models": _unused(
                "foxglove.ModelPrimitive",
                "A primitive representing a 3D model file loaded from an external URL or embedded "
                "data",
                "Model primitives",
            ),
        },
    )
    deletion = _object(
        "foxglove.SceneEntityDeletion",
        "Command to remove previously published entities",
        {
            "timestamp": _time(
                "time",
                "Timestamp of the deletion. Only matching entities earlier than this timestamp "
                "will be deleted.",
                signed_sec=False,
            ),
            "type": _enum(
                "foxglove.SceneEntityDeletionType",
                "Type of deletion action to perform",
                [
                    (
                        "MATCHING_ID",
                        0,
                        "Delete the existing entity on the same topic that has the provided `id`",
                    ),
                    ("ALL", 1, "Delete all existing entities on the same topic"),
                ],
            ),
            "id": {
                "type": "string",
                "description": "Identifier which must match if `type` is `MATCHING_ID`.",
            },
        },
    )
    return _object(
        SCENE_SCHEMA_NAME,
        "An update to the entities displayed in a 3D scene",
        {
            "deletions": _array(deletion, "Scene entities to delete"),
            "entities": _array(entity, "Scene entities to add or replace"),
        },
    )


# ---------------------------------------------------------------------------------- validation

_FOXGLOVE_SCALARS = ("boolean", "string", "number", "integer")


def foxglove_schema_errors(schema: Mapping[str, Any], path: str = "$") -> list[str]:
    """Why Foxglove's JSON Schema reader would reject ``schema``; empty when it accepts it.

    Foxglove turns a channel's JSON Schema into message definitions (for its message-path,
    plot and raw-message panels) and refuses a channel whose schema it cannot read. Its reader
    (``parseJsonSchema`` of Foxglove's MCAP support) demands: an object schema with
    ``properties``; each property either a ``oneOf`` of numeric ``const`` alternatives (an
    enumeration) or one ``type`` among boolean, string, number, integer, object (read
    recursively) and array; an array's ``items`` of one of those types except array. Type
    lists such as ``["number", "null"]`` are not read.
    """
    if schema.get("type") != "object":
        return [f"{path}: expected type 'object', got {schema.get('type')!r}"]
    properties = schema.get("properties")
    if not isinstance(properties, Mapping):
        return [f"{path}: an object schema needs 'properties'"]
    errors: list[str] = []
    for name, spec in properties.items():
        where = f"{path}.{name}"
        if "oneOf" in spec:
            if not all(isinstance(alt.get("const"), (int, float)) for alt in spec["oneOf"]):
                errors.append(f"{where}: oneOf alternatives must have number values")
            continue
        kind = spec.get("type")
        if kind in _FOXGLOVE_SCALARS:
            continue
        if kind == "object":
            errors.extend(foxglove_schema_errors(spec, where))
        elif kind == "array":
            items = spec.get("items")
            item_kind = items.get("type") if isinstance(items, Mapping) else None
            if item_kind == "object":
                errors.extend(foxglove_schema_errors(items, f"{where}[]"))
            elif item_kind not in _FOXGLOVE_SCALARS:
                errors.append(f"{where}: unsupported array item type {item_kind!r}")
        else:
            errors.append(f"{where}: unsupported type {kind!r}")
    return errors
