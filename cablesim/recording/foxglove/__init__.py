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

Modules, one concept each: :mod:`.constants` (names, encodings, colours, defaults),
:mod:`.schema` (the SceneUpdate JSON Schema and Foxglove's reader's demands),
:mod:`.geometry` (:class:`SceneGeometry`), :mod:`.colors` (:func:`tension_colors`),
:mod:`.messages` (:func:`scene_update`), :mod:`.template` (the byte template that
:class:`SceneTopic` fills in) and :mod:`.topic` (:class:`SceneTopic`).
"""

from cablesim.recording.foxglove.colors import tension_colors
from cablesim.recording.foxglove.constants import (
    BLUE,
    DEFAULT_PLATFORM_HALF_SIZE,
    DEFAULT_RATE_HZ,
    GREY,
    LINE_LIST,
    LINE_LOOP,
    LINE_STRIP,
    MESSAGE_ENCODING,
    RED,
    SCENE_SCHEMA_NAME,
    SCENE_TOPIC,
    SCHEMA_ENCODING,
    SLACK_TENSION,
    WORLD_FRAME,
)
from cablesim.recording.foxglove.geometry import SceneGeometry, scene_geometry_from_robot
from cablesim.recording.foxglove.messages import SceneStyle, scene_update
from cablesim.recording.foxglove.schema import foxglove_schema_errors, scene_update_schema
from cablesim.recording.foxglove.topic import SceneTopic

# one JSON Schema validator serves the record and the scene schemas; re-exported here
from cablesim.recording.schema import validate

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
