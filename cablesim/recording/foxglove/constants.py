"""Names, encodings, colours and defaults of the Foxglove scene channel."""

from __future__ import annotations

import orjson

__all__ = [
    "BLUE",
    "DEFAULT_ANCHOR_RADIUS",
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
