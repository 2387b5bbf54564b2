"""A 3-D view of a cable robot for Foxglove: ``foxglove.SceneUpdate`` on ``/cablesim/scene``.

Foxglove's 3D panel draws a channel whose schema is named ``foxglove.SceneUpdate`` without any
plugin. The channel written here uses message encoding ``json`` and schema encoding
``jsonschema``; its schema (:func:`scene_update_schema`) is the part of Foxglove's published
SceneUpdate JSON Schema that cablesim writes, field for field (names, types, required lists,
enumerations), with the primitive kinds cablesim never draws declared empty.

Each message carries, in the frame ``"world"`` (the MuJoCo world frame, z up, as in Foxglove):

* ``frame`` — the 12 edges of the frame's bounding box (one line list) and a sphere at each
  anchor A_i;
* ``platform`` — a cube at the platform's pose;
* ``cable_<i>`` — a line strip A_i → R·b_i + p, coloured by tension from blue (lower bound) to
  red (upper bound), grey when slack; its metadata holds the tension.

Every message repeats the whole scene: Foxglove shows the last message at or before the
playback time, so a log opened or seeked anywhere shows the complete robot.

Shapes use ``m`` for the number of cables. Quaternions are [w, x, y, z] (MuJoCo's order) at the
interface; Foxglove's {x, y, z, w} appear only inside the messages.
"""

from __future__ import annotations

import math
import operator
import re
import sys
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
import orjson

# one JSON Schema validator serves the record and the scene schemas; re-exported here
from cablesim.recording.schema import validate

if TYPE_CHECKING:
    from mcap.writer import Writer

    from cablesim.robot import Robot
    from cablesim.state import RobotState

__all__ = [
    "BLUE",
    "DEFAULT_PLATFORM_HALF_SIZE",
    "DEFAULT_RATE_HZ",
    "GREY",
    "LINE_LIST",
    "LINE_LOOP",
    "LINE_STRIP",
    "MESSAGE_ENCODING",
    "RED",
    "SCENE_SCHEMA_NAME",
    "SCENE_TOPIC",
    "SCHEMA_ENCODING",
    "SLACK_TENSION",
    "WORLD_FRAME",
    "SceneGeometry",
    "SceneStyle",
    "SceneTopic",
    "foxglove_schema_errors",
    "scene_geometry_from_robot",
    "scene_update",
    "scene_update_schema",
    "tension_colors",
    "validate",
]

SCENE_TOPIC = "/cablesim/scene"
#: the schema name Foxglove recognises; the 3D panel picks channels by it
SCENE_SCHEMA_NAME = "foxglove.SceneUpdate"
SCHEMA_ENCODING = "jsonschema"
MESSAGE_ENCODING = "json"
WORLD_FRAME = "world"

#: foxglove.LineType values
LINE_STRIP = 0
LINE_LOOP = 1
LINE_LIST = 2

#: colour of a cable at (or below) the lower tension bound, RGBA in [0, 1]
BLUE = (0.0, 0.0, 1.0, 1.0)
#: colour of a cable at (or above) the upper tension bound
RED = (1.0, 0.0, 0.0, 1.0)
#: colour of a slack cable: grey lies off the blue-red line, so slack never reads as a tension
GREY = (0.5, 0.5, 0.5, 1.0)
#: a cable at or below this tension [N] is drawn slack. Elastic cables read exactly 0 N when
#: slack and the unilateral pulley's soft limit leaves ~1e-6 N; controller bounds lie ≥ 1 N
#: (the same threshold as the video renderer's).
SLACK_TENSION = 1e-3

#: platform cube half-size [m] when the platform body has no box geom
DEFAULT_PLATFORM_HALF_SIZE = 0.05
#: anchor sphere radius [m] when the model does not give one
DEFAULT_ANCHOR_RADIUS = 0.03
#: a typical video frame rate [Hz]: smooth playback at a fraction of a 1 kHz control loop's size
DEFAULT_RATE_HZ = 30.0

_NS_PER_S = 1_000_000_000
_DUMPS_OPTIONS = orjson.OPT_SORT_KEYS  # sorted keys: the same scene gives the same bytes

# the 12 edges of a box whose corner k has coordinates (x_k, y_k, z_k) picked by the bits of k
# (bit 0 → x, bit 1 → y, bit 2 → z): an edge joins corners differing in exactly one bit
_BOX_EDGES: tuple[tuple[int, int], ...] = tuple(
    (a, a | bit) for bit in (1, 2, 4) for a in range(8) if not a & bit
)


# --------------------------------------------------------------------------------------- schema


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


# ------------------------------------------------------------------------------------ geometry


def _vector(value: Any, shape: tuple[int, ...], name: str) -> np.ndarray:
    array = np.array(value, dtype=float)
    if array.shape != shape:
        raise ValueError(f"{name} must have shape {shape}, got {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"{name} must be finite, got {array.tolist()}")
    return array


def _rotation(quaternion: np.ndarray) -> np.ndarray:
    """Rotation matrix of the unit quaternion [w, x, y, z], shape (3, 3)."""
    w, x, y, z = quaternion
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def _multiply(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Hamilton product p ⊗ q of quaternions [w, x, y, z]."""
    pw, pv = p[0], p[1:]
    qw, qv = q[0], q[1:]
    return np.concatenate([[pw * qw - pv @ qv], pw * qv + qw * pv + np.cross(pv, qv)])


def _unit_quaternion(value: Any, name: str) -> np.ndarray:
    q = _vector(value, (4,), name)
    norm = float(np.linalg.norm(q))
    if norm == 0.0:
        raise ValueError(f"{name} must be a non-zero quaternion [w, x, y, z]")
    return q / norm


@dataclass(frozen=True)
class SceneGeometry:
    """The fixed geometry of a cable robot, as drawn in the scene.

    Attributes:
        anchors: A_i, cable exit points in the world frame [m], shape (m, 3).
        attachments: b_i, attachment points in the platform frame, relative to the platform's
            reference point (the logged ``position``) [m], shape (m, 3).
        platform_half_size: half-extents of the platform cube along its axes [m], shape (3,).
        frame_min, frame_max: opposite corners of the frame's axis-aligned bounding box in the
            world frame [m], shape (3,) each.
        platform_offset: centre of the platform cube in the platform frame, relative to the
            reference point [m], shape (3,).
        platform_box_quaternion: orientation of the cube in the platform frame [w, x, y, z],
            shape (4,).
        anchor_radius: radius of the anchor spheres [m].
    """

    anchors: np.ndarray
    attachments: np.ndarray
    platform_half_size: np.ndarray
    frame_min: np.ndarray
    frame_max: np.ndarray
    platform_offset: np.ndarray = field(default_factory=lambda: np.zeros(3))
    platform_box_quaternion: np.ndarray = field(
        default_factory=lambda: np.array([1.0, 0.0, 0.0, 0.0])
    )
    anchor_radius: float = DEFAULT_ANCHOR_RADIUS

    def __post_init__(self) -> None:
        anchors = np.array(self.anchors, dtype=float)
        if anchors.ndim != 2 or anchors.shape[1] != 3 or anchors.shape[0] == 0:
            raise ValueError(f"anchors must have shape (m, 3) with m ≥ 1, got {anchors.shape}")
        m = anchors.shape[0]
        # frozen dataclass: normalise the fields once, through object.__setattr__
        values = {
            "anchors": _vector(anchors, (m, 3), "anchors"),
            "attachments": _vector(self.attachments, (m, 3), "attachments"),
            "platform_half_size": _vector(self.platform_half_size, (3,), "platform_half_size"),
            "frame_min": _vector(self.frame_min, (3,), "frame_min"),
            "frame_max": _vector(self.frame_max, (3,), "frame_max"),
            "platform_offset": _vector(self.platform_offset, (3,), "platform_offset"),
            "platform_box_quaternion": _unit_quaternion(
                self.platform_box_quaternion, "platform_box_quaternion"
            ),
        }
        if np.any(values["platform_half_size"] < 0) or self.anchor_radius < 0:
            raise ValueError("sizes must not be negative")
        if np.any(values["frame_min"] > values["frame_max"]):
            raise ValueError("frame_min must not exceed frame_max on any axis")
        for name, value in values.items():
            value.flags.writeable = False
            object.__setattr__(self, name, value)

    @property
    def n_cables(self) -> int:
        return int(self.anchors.shape[0])

    @classmethod
    def from_anchors(
        cls,
        anchors: np.ndarray,
        attachments: np.ndarray,
        platform_half_size: float | Sequence[float] | np.ndarray = DEFAULT_PLATFORM_HALF_SIZE,
        **kwargs: Any,
    ) -> SceneGeometry:
        """Geometry whose frame box is the bounding box of the anchors (shapes as above)."""
        a = np.asarray(anchors, dtype=float)
        half = np.broadcast_to(np.asarray(platform_half_size, dtype=float), (3,))
        return cls(a, attachments, half, a.min(axis=0), a.max(axis=0), **kwargs)


def scene_geometry_from_robot(robot: Robot) -> SceneGeometry:
    """The scene geometry of a :class:`cablesim.Robot`, read at its current state.

    Anchors A_i are the world positions of the sites ``anchor_i``; attachments are
    b_i = Rᵀ (x_i − p), with x_i the site ``attachment_i``, p the platform's reference point and
    R its orientation as the robot reports them (``platform_position``,
    ``platform_quaternion``), so that R·b_i + p rebuilds the attachment from a logged pose at
    any later state. The platform cube is the first box geom of the ``platform`` body
    (its half-sizes, centre and orientation), or a cube of half-size
    :data:`DEFAULT_PLATFORM_HALF_SIZE` at the reference point when the body has none. The frame
    box is the bounding box of the anchors; the anchor spheres take the ``anchor_1`` site's
    radius.
    """
    model, data = robot.model, robot.data
    m = robot.n_cables
    anchors = np.array([data.site(f"anchor_{i}").xpos for i in range(1, m + 1)])
    p = np.asarray(robot.platform_position(), dtype=float)
    q = _unit_quaternion(robot.platform_quaternion(), "platform quaternion")
    rotation = _rotation(q)
    sites = np.array([data.site(f"attachment_{i}").xpos for i in range(1, m + 1)])
    attachments = (sites - p) @ rotation  # row-wise Rᵀ (x − p)

    half = np.full(3, DEFAULT_PLATFORM_HALF_SIZE)
    offset = np.zeros(3)
    box_quaternion = np.array([1.0, 0.0, 0.0, 0.0])
    platform = model.body("platform").id
    import mujoco  # the recording package itself does not need MuJoCo

    for g in range(model.ngeom):
        geom = model.geom(g)
        if int(geom.bodyid[0]) == platform and int(geom.type[0]) == mujoco.mjtGeom.mjGEOM_BOX:
            half = np.array(geom.size, dtype=float)
            offset = (np.asarray(data.geom(g).xpos) - p) @ rotation
            world = np.zeros(4)
            mujoco.mju_mat2Quat(world, np.asarray(data.geom(g).xmat, dtype=float))
            conjugate = q * np.array([1.0, -1.0, -1.0, -1.0])
            box_quaternion = _multiply(conjugate, world)
            break
    radius = float(model.site("anchor_1").size[0])
    return SceneGeometry.from_anchors(
        anchors,
        attachments,
        half,
        platform_offset=offset,
        platform_box_quaternion=box_quaternion,
        anchor_radius=radius if radius > 0 else DEFAULT_ANCHOR_RADIUS,
    )


# ------------------------------------------------------------------------------------- colours


def tension_colors(
    tensions: np.ndarray | Sequence[float],
    low: float,
    high: float,
    slack: float = SLACK_TENSION,
) -> np.ndarray:
    """RGBA colours of cables with ``tensions``, shape (m, 4), components in [0, 1].

    Args:
        tensions: cable tensions [N], shape (m,); NaN counts as slack.
        low, high: tension bounds [N]: ``low`` maps to :data:`BLUE`, ``high`` to :data:`RED`,
            linearly in between; values outside are clamped.
        slack: tensions at or below this [N] are :data:`GREY`.
    """
    t = np.asarray(tensions, dtype=float).reshape(-1)
    if not high > low:
        raise ValueError(f"the tension bounds must satisfy low < high, got ({low}, {high})")
    u = np.clip((np.nan_to_num(t, nan=low) - low) / (high - low), 0.0, 1.0)[:, None]
    rgba = (1.0 - u) * np.array(BLUE) + u * np.array(RED)
    rgba[~(t > slack)] = GREY  # NaN compares False: slack
    return rgba


# ------------------------------------------------------------------------------------ messages


@dataclass(frozen=True)
class SceneStyle:
    """How the scene looks. Line thicknesses are screen pixels (they stay visible at any zoom).

    Attributes:
        cable_thickness: taut cable line width [px].
        slack_thickness: slack cable line width [px].
        frame_thickness: frame edge line width [px].
        frame_color, anchor_color, platform_color: RGBA in [0, 1].
    """

    cable_thickness: float = 3.0
    slack_thickness: float = 1.5
    frame_thickness: float = 1.5
    frame_color: tuple[float, float, float, float] = (0.6, 0.6, 0.65, 1.0)
    anchor_color: tuple[float, float, float, float] = (0.8, 0.1, 0.1, 1.0)
    platform_color: tuple[float, float, float, float] = (0.2, 0.4, 0.8, 0.8)


def _nanoseconds(t: float) -> int:
    if not (math.isfinite(t) and t >= 0.0):
        raise ValueError(f"simulation time must be finite and non-negative, got {t}")
    return round(t * _NS_PER_S)  # the recorder's log time, so the channels line up


def _timestamp(t: float) -> dict[str, int]:
    ns = _nanoseconds(t)
    return {"sec": ns // _NS_PER_S, "nsec": ns % _NS_PER_S}


def _xyz_dict(v: np.ndarray) -> dict[str, float]:
    return {"x": float(v[0]), "y": float(v[1]), "z": float(v[2])}


def _pose_dict(position: np.ndarray, quaternion: np.ndarray) -> dict[str, Any]:
    w, x, y, z = (float(c) for c in quaternion)
    return {"position": _xyz_dict(position), "orientation": {"x": x, "y": y, "z": z, "w": w}}


def _color_dict(rgba: Sequence[float]) -> dict[str, float]:
    r, g, b, a = (float(c) for c in rgba)
    return {"r": r, "g": g, "b": b, "a": a}


def _identity_pose() -> dict[str, Any]:
    # a fresh dict per primitive: a caller editing one message must not change the next
    return {
        "position": {"x": 0.0, "y": 0.0, "z": 0.0},
        "orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0},
    }


_PRIMITIVE_KINDS = (
    "arrows",
    "cubes",
    "spheres",
    "cylinders",
    "lines",
    "triangles",
    "texts",
    "models",
)


def _entity(entity_id: str, stamp: dict[str, int], **primitives: Any) -> dict[str, Any]:
    entity: dict[str, Any] = {
        "timestamp": stamp,
        "frame_id": WORLD_FRAME,
        "id": entity_id,
        # zero lifetime: shown until the next message replaces it (same id)
        "lifetime": {"sec": 0, "nsec": 0},
        "frame_locked": False,
        "metadata": primitives.pop("metadata", []),
    }
    for kind in _PRIMITIVE_KINDS:
        entity[kind] = primitives.pop(kind, [])
    if primitives:
        raise ValueError(f"unknown primitive kinds {sorted(primitives)}")
    return entity


def _line(
    kind: int,
    points: np.ndarray,
    color: Sequence[float],
    thickness: float,
    indices: Sequence[int] = (),
) -> dict[str, Any]:
    return {
        "type": kind,
        "pose": _identity_pose(),
        "thickness": float(thickness),
        "scale_invariant": True,
        "points": [_xyz_dict(p) for p in points],
        "color": _color_dict(color),
        "colors": [],
        "indices": [int(i) for i in indices],
    }


def scene_update(
    geometry: SceneGeometry,
    t: float,
    position: np.ndarray | Sequence[float],
    orientation: np.ndarray | Sequence[float],
    tensions: np.ndarray | Sequence[float],
    tension_range: tuple[float, float],
    slack_tension: float = SLACK_TENSION,
    style: SceneStyle | None = None,
) -> dict[str, Any]:
    """One ``foxglove.SceneUpdate`` (a JSON-ready dict) of the robot at simulation time ``t``.

    Args:
        geometry: the robot's fixed geometry.
        t: simulation time [s], ≥ 0; the entities' timestamp.
        position: platform reference point p, world frame [m], shape (3,).
        orientation: platform orientation [w, x, y, z], shape (4,) (normalised here).
        tensions: cable tensions [N], shape (m,).
        tension_range: (low, high) [N] of the blue-to-red colour map.
        slack_tension: cables at or below this tension [N] are grey and thin.
        style: line widths and colours.

    Raises:
        ValueError: a shape is wrong, the pose is not finite or ``t`` is negative.
    """
    style = style or SceneStyle()
    stamp = _timestamp(t)
    m = geometry.n_cables
    p = _vector(position, (3,), "position")
    q = _unit_quaternion(orientation, "orientation")
    t_cable = np.asarray(tensions, dtype=float)
    if t_cable.shape != (m,):
        raise ValueError(f"tensions must have shape ({m},), got {t_cable.shape}")
    rotation = _rotation(q)
    ends = geometry.attachments @ rotation.T + p  # row-wise R b_i + p
    colors = tension_colors(t_cable, tension_range[0], tension_range[1], slack_tension)
    is_slack = ~(t_cable > slack_tension)  # as tension_colors: NaN is slack

    lo, hi = geometry.frame_min, geometry.frame_max
    corners = np.array(
        [[(hi if k & b else lo)[a] for a, b in enumerate((1, 2, 4))] for k in range(8)]
    )
    diameter = np.full(3, 2.0 * geometry.anchor_radius)
    frame = _entity(
        "frame",
        stamp,
        lines=[
            _line(
                LINE_LIST,
                corners,
                style.frame_color,
                style.frame_thickness,
                [k for edge in _BOX_EDGES for k in edge],
            )
        ],
        spheres=[
            {
                "pose": _pose_dict(a, np.array([1.0, 0.0, 0.0, 0.0])),
                "size": _xyz_dict(diameter),
                "color": _color_dict(style.anchor_color),
            }
            for a in geometry.anchors
        ],
    )
    platform = _entity(
        "platform",
        stamp,
        cubes=[
            {
                "pose": _pose_dict(
                    p + rotation @ geometry.platform_offset,
                    _multiply(q, geometry.platform_box_quaternion),
                ),
                "size": _xyz_dict(2.0 * geometry.platform_half_size),
                "color": _color_dict(style.platform_color),
            }
        ],
    )
    cables = []
    for i in range(m):
        slack = bool(is_slack[i])
        cables.append(
            _entity(
                f"cable_{i + 1}",
                stamp,
                lines=[
                    _line(
                        LINE_STRIP,
                        np.array([geometry.anchors[i], ends[i]]),
                        colors[i],
                        style.slack_thickness if slack else style.cable_thickness,
                    )
                ],
                metadata=[
                    {"key": "tension [N]", "value": f"{t_cable[i]:.6g}"},
                    {"key": "slack", "value": "true" if slack else "false"},
                ],
            )
        )
    return {"deletions": [], "entities": [frame, platform, *cables]}


# ----------------------------------------------------------------------------- message template

#: a placeholder string in the template's JSON; no value of a scene contains "@@"
_SLOT = "@@slot:{}@@"
_SLOT_PATTERN = re.compile(rb'"@@slot:(\d+)@@"')
#: np.nan_to_num's replacement of +inf (tension_colors clamps an infinite tension through it)
_FLOAT_MAX = sys.float_info.max
#: orjson writes integers up to 2⁶⁴ − 1: a timestamp's sec beyond it fails in scene_update too
_SEC_LIMIT = 1 << 64
#: a timestamp object as orjson writes it (sorted keys, decimal integers)
_STAMP_FORMAT = b'{"nsec":%d,"sec":%d}'
#: the first per-message values: the timestamp object, the platform cube's centre (3) and
#: orientation (4); then the cable end points (3 m), their colours (4 m), their thickness and
#: slack texts (2 m) and their tensions (m)
_HEAD_VALUES = 8


class _SceneTemplate:
    """The bytes of :func:`scene_update` with only the per-message values left to fill in.

    The frame entity, the platform's size and colour, the cables' anchor points, the line types
    and the entity layout do not change between messages of one topic. The template is
    ``orjson.dumps(scene_update(...), option=OPT_SORT_KEYS)`` of one message whose changing
    leaves (timestamps, platform pose, cable end points, colours, thicknesses, metadata values)
    were replaced by placeholders, cut at those placeholders into a ``bytes`` %-format. A
    message then costs the pose arithmetic of :func:`scene_update` and one serialisation of its
    7m + 7 changing floats, not a dict tree of ~60m + 120 nodes.

    Byte identity with :func:`scene_update` holds by construction: the numbers come from the
    same floating-point operations in the same order (the dot and matrix products through the
    very numpy calls of :func:`scene_update`, on arrays of the same shapes and layouts, since
    their summation order is the BLAS library's; the element-wise steps in Python floats,
    which round as numpy's float64 ufuncs and scalars do), the floats go through the same
    orjson writer, and the tension texts through the same ``.6g`` conversion (``%.6g`` of a
    float is ``format(x, ".6g")``).

    Args:
        geometry, style, tension_range, slack_tension: as :func:`scene_update`.
    """

    def __init__(
        self,
        geometry: SceneGeometry,
        style: SceneStyle,
        tension_range: tuple[float, float],
        slack_tension: float,
    ) -> None:
        self.geometry = geometry
        self.style = style
        self.tension_range = tension_range
        self.slack_tension = slack_tension
        self.n_cables = geometry.n_cables
        self.low, self.high = (float(v) for v in tension_range)
        self.slack = float(slack_tension)
        self.blue = tuple(float(c) for c in BLUE)
        self.red = tuple(float(c) for c in RED)
        self.grey = tuple(float(c) for c in GREY)
        self.attachments = geometry.attachments
        self.offset = geometry.platform_offset
        box = geometry.platform_box_quaternion
        self.box = tuple(float(c) for c in box)
        self.box_vector = box[1:]  # the operand of _multiply's dot product: the same view
        # a zero offset or box rotation (every robot's so far) makes a product ±0 in any BLAS
        # summation order, which a non-zero addend absorbs exactly: p_k + (R·0)_k = p_k and
        # w·bw − v·0 = w·bw; a zero addend would take that zero's sign, so it takes the product
        self.centred = not np.any(self.offset)
        self.aligned = not np.any(self.box_vector)
        self.taut = (orjson.dumps(float(style.cable_thickness)), b'"false"')
        self.slack_pair = (orjson.dumps(float(style.slack_thickness)), b'"true"')
        self.format, self.order = self._build()

    def _build(self) -> tuple[bytes, operator.itemgetter]:
        """The %-format and the getter that puts the per-message values in its order."""
        m = self.n_cables
        message = scene_update(
            self.geometry,
            0.0,
            np.zeros(3),
            np.array([1.0, 0.0, 0.0, 0.0]),
            np.zeros(m),
            self.tension_range,
            self.slack_tension,
            self.style,
        )
        ids = [entity["id"] for entity in message["entities"]]
        if ids != ["frame", "platform", *(f"cable_{i + 1}" for i in range(m))]:
            raise RuntimeError(f"unexpected scene entities {ids}")

        def slots(keys: str, first: int) -> dict[str, str]:
            return {k: _SLOT.format(first + j) for j, k in enumerate(keys)}

        for entity in message["entities"]:
            entity["timestamp"] = _SLOT.format(0)
        pose = message["entities"][1]["cubes"][0]["pose"]
        pose["position"] = slots("xyz", 1)
        pose["orientation"] = slots("xyzw", 4)
        ends, colours = _HEAD_VALUES, _HEAD_VALUES + 3 * m
        flags, tensions = colours + 4 * m, colours + 6 * m
        for i, cable in enumerate(message["entities"][2:]):
            (line,) = cable["lines"]
            line["points"][1] = slots("xyz", ends + 3 * i)
            line["color"] = slots("rgba", colours + 4 * i)
            line["thickness"] = _SLOT.format(flags + 2 * i)
            tension, slack = cable["metadata"]
            slack["value"] = _SLOT.format(flags + 2 * i + 1)
            tension["value"] = _SLOT.format(tensions + i)
        pieces = _SLOT_PATTERN.split(orjson.dumps(message, option=_DUMPS_OPTIONS))
        order = [int(k) for k in pieces[1::2]]
        if sorted(set(order)) != list(range(tensions + m)):
            raise RuntimeError("the scene template lost a placeholder")
        text = pieces[0].replace(b"%", b"%%")
        for k, piece in zip(order, pieces[2::2], strict=True):
            text += b'"%.6g"' if k >= tensions else b"%s"
            text += piece.replace(b"%", b"%%")
        return text, operator.itemgetter(*order)

    def matches(
        self,
        geometry: SceneGeometry,
        style: SceneStyle,
        tension_range: tuple[float, float],
        slack_tension: float,
    ) -> bool:
        """Whether the template was built for these (the same objects)."""
        return (
            self.geometry is geometry
            and self.style is style
            and self.tension_range is tension_range
            and self.slack_tension is slack_tension
        )

    def payload(
        self,
        ns: int,
        position: np.ndarray | Sequence[float],
        orientation: np.ndarray | Sequence[float],
        tensions: np.ndarray | Sequence[float],
    ) -> bytes | None:
        """The JSON of :func:`scene_update` at log time ``ns`` [ns] (shapes as there).

        ``None`` for input that :func:`scene_update` rejects, or that this path leaves to it
        (a pose whose coordinates' sum overflows), so that the caller gets its answer.
        """
        sec, nsec = divmod(ns, _NS_PER_S)
        if sec >= _SEC_LIMIT:
            return None
        p = np.array(position, dtype=float)  # as _vector
        if p.shape != (3,):
            return None
        px, py, pz = p.tolist()
        if not math.isfinite(px + py + pz):
            return None
        q = np.array(orientation, dtype=float)
        if q.shape != (4,):
            return None
        qw, qx, qy, qz = q.tolist()
        if not math.isfinite(qw + qx + qy + qz):
            return None
        norm = math.sqrt(float(q.dot(q)))  # np.linalg.norm of a 1-D float array
        if norm == 0.0:
            return None
        t_cable = np.asarray(tensions, dtype=float)
        if t_cable.shape != (self.n_cables,):
            return None
        q = q / norm
        w, x, y, z = q.tolist()
        rotation = np.array(
            [
                1 - 2 * (y * y + z * z),
                2 * (x * y - w * z),
                2 * (x * z + w * y),
                2 * (x * y + w * z),
                1 - 2 * (x * x + z * z),
                2 * (y * z - w * x),
                2 * (x * z - w * y),
                2 * (y * z + w * x),
                1 - 2 * (x * x + y * y),
            ]
        ).reshape(3, 3)
        if self.centred and px != 0.0 and py != 0.0 and pz != 0.0:
            numbers = [px, py, pz]
        else:
            numbers = (p + rotation @ self.offset).tolist()
        # _multiply(q, box): vector part w·bv + bw·v + v × bv, scalar part w·bw − v·bv
        bw, bx, by, bz = self.box
        numbers += (
            w * bx + bw * x + (y * bz - z * by),
            w * by + bw * y + (z * bx - x * bz),
            w * bz + bw * z + (x * by - y * bx),
            w * bw if self.aligned and w != 0.0 else w * bw - float(q[1:] @ self.box_vector),
        )
        numbers += (self.attachments @ rotation.T + p).ravel().tolist()
        ts = t_cable.tolist()
        low, span, slack = self.low, self.high - self.low, self.slack
        b0, b1, b2, b3 = self.blue
        r0, r1, r2, r3 = self.red
        flags: list[bytes] = []
        for tension in ts:
            if tension > slack:  # as tension_colors: NaN is slack
                u = ((_FLOAT_MAX if tension == math.inf else tension) - low) / span
                u = 0.0 if u < 0.0 else 1.0 if u > 1.0 else u  # np.clip; NaN passes
                v = 1.0 - u
                numbers += (v * b0 + u * r0, v * b1 + u * r1, v * b2 + u * r2, v * b3 + u * r3)
                flags += self.taut
            else:
                numbers += self.grey
                flags += self.slack_pair
        values: list[Any] = [_STAMP_FORMAT % (nsec, sec)]
        values += orjson.dumps(numbers)[1:-1].split(b",")  # a number's JSON has no comma
        values += flags
        values += ts
        return self.format % self.order(values)


class SceneTopic:
    """Publishes :func:`scene_update` messages at a chosen rate of simulated time.

    Args:
        geometry: the robot's fixed geometry (:func:`scene_geometry_from_robot`).
        tension_range: (low, high) [N] of the colour map, typically the controller's tension
            bounds.
        rate_hz: messages per simulated second; ``None`` publishes at every :meth:`poll`.
            Message k is due at t = k / rate_hz; a poll at or after that time publishes it, so
            over a run the count matches the rate whatever the control period.
        slack_tension: cables at or below this tension [N] are drawn slack.
        style: line widths and colours.
        topic: the channel's topic.

    Use :meth:`register` then :meth:`write` with an ``mcap.writer.Writer``, or :meth:`poll` to
    get (log time, payload) pairs for another writer.
    """

    def __init__(
        self,
        geometry: SceneGeometry,
        tension_range: tuple[float, float],
        rate_hz: float | None = DEFAULT_RATE_HZ,
        slack_tension: float = SLACK_TENSION,
        style: SceneStyle | None = None,
        topic: str = SCENE_TOPIC,
    ) -> None:
        if rate_hz is not None and not (math.isfinite(rate_hz) and rate_hz > 0):
            raise ValueError(f"rate_hz must be positive or None, got {rate_hz}")
        low, high = (float(v) for v in tension_range)
        if not high > low:
            raise ValueError(f"the tension bounds must satisfy low < high, got ({low}, {high})")
        self.geometry = geometry
        self.tension_range = (low, high)
        self.rate_hz = rate_hz
        self.slack_tension = slack_tension
        self.style = style or SceneStyle()
        self.topic = topic
        self.schema = scene_update_schema()
        self._period_ns = None if rate_hz is None else _NS_PER_S / rate_hz
        self._next_k = 0  # index of the next message due
        self._last_ns = -1
        self._sequence = 0
        self._template: _SceneTemplate | None = None

    @property
    def schema_bytes(self) -> bytes:
        """The schema as written to the MCAP schema record."""
        return orjson.dumps(self.schema, option=orjson.OPT_INDENT_2)

    def due(self, t: float) -> bool:
        """Whether a poll at simulation time ``t`` [s] publishes (does not change the state)."""
        return self._due_ns(_nanoseconds(t))

    def _due_ns(self, ns: int) -> bool:
        if ns <= self._last_ns:
            return False
        if self._period_ns is None:
            return True
        # integer nanoseconds on both sides: k/rate rounded as the poll times are
        return ns >= round(self._next_k * self._period_ns)

    def message(
        self,
        t: float,
        position: np.ndarray | Sequence[float],
        orientation: np.ndarray | Sequence[float],
        tensions: np.ndarray | Sequence[float],
    ) -> dict[str, Any]:
        """The scene at time ``t`` (see :func:`scene_update` for the arguments)."""
        return scene_update(
            self.geometry,
            t,
            position,
            orientation,
            tensions,
            self.tension_range,
            self.slack_tension,
            self.style,
        )

    def poll(
        self,
        t: float,
        position: np.ndarray | Sequence[float],
        orientation: np.ndarray | Sequence[float],
        tensions: np.ndarray | Sequence[float],
    ) -> tuple[int, bytes] | None:
        """(log time [ns], JSON payload) when a message is due at ``t``, else ``None``.

        Log time is round(t·1e9), the convention of :class:`cablesim.recording.Recorder`. The
        payload is ``orjson.dumps(self.message(t, ...), option=orjson.OPT_SORT_KEYS)`` byte for
        byte, filled into a template of the scene's fixed parts (~20 µs instead of ~200 µs).
        """
        ns = _nanoseconds(t)
        if not self._due_ns(ns):
            return None
        payload = self._payload(ns, t, position, orientation, tensions)
        self._last_ns = ns
        if self._period_ns is not None:
            # skip every slot this poll covers: a long control period publishes once, not a burst
            self._next_k = math.floor(ns / self._period_ns) + 1
            while round(self._next_k * self._period_ns) <= ns:
                self._next_k += 1
        return ns, payload

    def _payload(
        self,
        ns: int,
        t: float,
        position: np.ndarray | Sequence[float],
        orientation: np.ndarray | Sequence[float],
        tensions: np.ndarray | Sequence[float],
    ) -> bytes:
        """``orjson.dumps(self.message(t, ...), option=OPT_SORT_KEYS)``, through the template."""
        key = (self.geometry, self.style, self.tension_range, self.slack_tension)
        template = self._template
        if template is None or not template.matches(*key):
            template = self._template = _SceneTemplate(*key)
        payload = template.payload(ns, position, orientation, tensions)
        if payload is None:  # input scene_update rejects: let it raise its error
            payload = orjson.dumps(
                self.message(t, position, orientation, tensions), option=_DUMPS_OPTIONS
            )
        return payload

    def poll_state(self, state: RobotState) -> tuple[int, bytes] | None:
        """:meth:`poll` with the time, pose and tensions of a
        :class:`~cablesim.state.RobotState`."""
        return self.poll(state.t, state.position, state.orientation, state.tension)

    def register(self, writer: Writer) -> int:
        """Register the schema and the channel on a started ``mcap.writer.Writer``.

        Returns:
            the channel id to pass to :meth:`write`.
        """
        schema_id = writer.register_schema(SCENE_SCHEMA_NAME, SCHEMA_ENCODING, self.schema_bytes)
        return writer.register_channel(self.topic, MESSAGE_ENCODING, schema_id)

    def write(
        self,
        writer: Writer,
        channel_id: int,
        t: float,
        position: np.ndarray | Sequence[float],
        orientation: np.ndarray | Sequence[float],
        tensions: np.ndarray | Sequence[float],
    ) -> bool:
        """Write the scene at ``t`` to ``writer`` when due; whether a message was written.

        log_time = publish_time = round(t·1e9) [ns]; ``sequence`` counts this topic's messages.
        """
        out = self.poll(t, position, orientation, tensions)
        if out is None:
            return False
        ns, payload = out
        writer.add_message(
            channel_id=channel_id,
            log_time=ns,
            data=payload,
            publish_time=ns,
            sequence=self._sequence,
        )
        self._sequence += 1
        return True
