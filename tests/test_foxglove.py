"""The Foxglove 3-D channel: its JSON Schema, the scene it draws, its rate and its MCAP round trip.

References are independent of the code under test: Foxglove's published SceneUpdate schema (its
required-field lists and enumerations, written out below from ``schemas/jsonschema/
SceneUpdate.json`` of foxglove/foxglove-sdk), MuJoCo's own site and geom positions at a rotated
pose, the frame's edge geoms in the MJCF, and exact rational arithmetic for the message times.
The payloads :meth:`SceneTopic.poll` writes (built from a cached template) are checked byte for
byte against ``orjson.dumps`` of :func:`scene_update`'s dict, the message's reference
implementation.
"""

from __future__ import annotations

import copy
import math
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import orjson
import pytest
from mcap.reader import make_reader
from mcap.writer import Writer

from cablesim.recording.foxglove import (
    BLUE,
    GREY,
    LINE_LIST,
    LINE_STRIP,
    RED,
    SCENE_SCHEMA_NAME,
    SCENE_TOPIC,
    SLACK_TENSION,
    SceneGeometry,
    SceneStyle,
    SceneTopic,
    foxglove_schema_errors,
    scene_geometry_from_robot,
    scene_update,
    scene_update_schema,
    tension_colors,
    validate,
)
from cablesim.robot import Robot

# Endpoints are R·b + p in float64 against MuJoCo's site_xpos (its own R·pos + xpos): a few
# roundings of O(1 m) coordinates, ~1e-15 m; 1e-12 m leaves room and still fails on any
# convention error (a transposed R or a swapped quaternion moves points by ~0.1 m).
POSITION_TOL = 1e-12
# Colour components are a linear blend of 0 and 1: exact to a few ulps.
COLOR_TOL = 1e-12
TENSION_RANGE = (10.0, 1000.0)  # [N] colour-map bounds used throughout
#: how the scene template evaluates its payloads: its compiled kernels, or their numpy twins
METHODS = ("auto", "numpy")

# Required fields of Foxglove's published schema (foxglove-sdk schemas/jsonschema/SceneUpdate.json)
FOXGLOVE_REQUIRED = {
    "SceneUpdate": ["deletions", "entities"],
    "SceneEntity": [
        "timestamp",
        "frame_id",
        "id",
        "lifetime",
        "frame_locked",
        "metadata",
        "arrows",
        "cubes",
        "spheres",
        "cylinders",
        "lines",
        "triangles",
        "texts",
        "models",
    ],
    "CubePrimitive": ["pose", "size", "color"],
    "SpherePrimitive": ["pose", "size", "color"],
    "LinePrimitive": [
        "type",
        "pose",
        "thickness",
        "scale_invariant",
        "points",
        "color",
        "colors",
        "indices",
    ],
    "Pose": ["position", "orientation"],
    "Quaternion": ["x", "y", "z", "w"],
    "Color": ["r", "g", "b", "a"],
    "KeyValuePair": ["key", "value"],
    "SceneEntityDeletion": ["timestamp", "type", "id"],
}
FOXGLOVE_LINE_TYPES = {"LINE_STRIP": 0, "LINE_LOOP": 1, "LINE_LIST": 2}

# JSON Schema draft 2020-12 keywords, by the kind of value each takes
_SCHEMA_MAP_KEYWORDS = {"properties"}
_SCHEMA_KEYWORDS = {"items"}
_SCHEMA_LIST_KEYWORDS = {"oneOf", "anyOf", "allOf"}
_ANNOTATIONS = {"title", "description", "$comment", "$schema"}
_NON_NEGATIVE_INT = {"minItems", "maxItems"}
_NUMBERS = {"minimum", "maximum"}
_JSON_TYPES = {"object", "array", "string", "number", "integer", "boolean", "null"}


def schema_errors(schema: Any, path: str = "$") -> list[str]:
    """Errors of ``schema`` as a JSON Schema (draft 2020-12) for the keywords it may use."""
    if not isinstance(schema, dict):
        return [f"{path}: a schema must be an object"]
    errors: list[str] = []
    for key, value in schema.items():
        where = f"{path}.{key}"
        if key in _ANNOTATIONS:
            if not isinstance(value, str):
                errors.append(f"{where}: must be a string")
        elif key == "type":
            kinds = [value] if isinstance(value, str) else value
            if not (isinstance(kinds, list) and kinds and set(kinds) <= _JSON_TYPES):
                errors.append(f"{where}: not a JSON type: {value!r}")
        elif key == "required":
            names = schema.get("properties", {})
            if not (isinstance(value, list) and all(isinstance(v, str) for v in value)):
                errors.append(f"{where}: must be a list of strings")
            elif len(set(value)) != len(value) or not set(value) <= set(names):
                errors.append(f"{where}: names must be unique and among the properties")
        elif key in _SCHEMA_MAP_KEYWORDS:
            for name, sub in value.items():
                errors.extend(schema_errors(sub, f"{where}.{name}"))
        elif key in _SCHEMA_KEYWORDS:
            errors.extend(schema_errors(value, where))
        elif key in _SCHEMA_LIST_KEYWORDS:
            if not (isinstance(value, list) and value):
                errors.append(f"{where}: must be a non-empty list")
            else:
                for i, sub in enumerate(value):
                    errors.extend(schema_errors(sub, f"{where}[{i}]"))
        elif key in _NON_NEGATIVE_INT:
            if not (isinstance(value, int) and not isinstance(value, bool) and value >= 0):
                errors.append(f"{where}: must be a non-negative integer")
        elif key in _NUMBERS:
            if not (isinstance(value, (int, float)) and not isinstance(value, bool)):
                errors.append(f"{where}: must be a number")
        elif key != "const":
            errors.append(f"{where}: keyword not used by this schema family")
    return errors


def find_titled(schema: Any, title: str) -> list[dict[str, Any]]:
    """Every sub-schema titled ``title``."""
    found: list[dict[str, Any]] = []
    if isinstance(schema, dict):
        if schema.get("title") == title:
            found.append(schema)
        for value in schema.values():
            found.extend(find_titled(value, title))
    elif isinstance(schema, list):
        for value in schema:
            found.extend(find_titled(value, title))
    return found


def quat_axis_angle(axis: list[float], angle: float) -> np.ndarray:
    a = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    return np.concatenate([[math.cos(angle / 2)], math.sin(angle / 2) * a])


def point(p: dict[str, float]) -> np.ndarray:
    return np.array([p["x"], p["y"], p["z"]])


def rgba(c: dict[str, float]) -> np.ndarray:
    return np.array([c["r"], c["g"], c["b"], c["a"]])


def entities(message: dict[str, Any]) -> dict[str, dict[str, Any]]:
    return {e["id"]: e for e in message["entities"]}


@pytest.fixture(scope="module")
def kntu() -> Robot:
    return Robot.load("kntu_cdrpm")


@pytest.fixture(scope="module")
def kntu_geometry(kntu: Robot) -> SceneGeometry:
    kntu.reset()
    return scene_geometry_from_robot(kntu)


# ------------------------------------------------------------------------------------- schema


def test_schema_is_valid_json_schema_and_foxglove_reads_it() -> None:
    schema = scene_update_schema()
    assert schema["title"] == SCENE_SCHEMA_NAME
    assert schema_errors(schema) == []
    assert foxglove_schema_errors(schema) == []
    # the checks can fail: a type list Foxglove cannot read, an unknown keyword, a bad required
    broken = copy.deepcopy(schema)
    cube = find_titled(broken, "foxglove.CubePrimitive")[0]
    cube["properties"]["size"]["properties"]["x"]["type"] = ["number", "null"]
    cube["properties"]["pose"]["required"].append("scale")
    cube["properties"]["color"]["exclusiveMinimum"] = 0
    assert foxglove_schema_errors(broken) == [
        "$.entities[].cubes[].size.x: unsupported type ['number', 'null']"
    ]
    assert len(schema_errors(broken)) == 2


def test_schema_matches_foxglove_published_definitions() -> None:
    schema = scene_update_schema()
    assert schema["required"] == FOXGLOVE_REQUIRED["SceneUpdate"]
    for name, required in FOXGLOVE_REQUIRED.items():
        if name == "SceneUpdate":
            continue
        found = find_titled(schema, f"foxglove.{name}")
        assert found, name
        for sub in found:
            assert sub["type"] == "object"
            assert sub["required"] == required, name
    line_type = find_titled(schema, "foxglove.LineType")[0]
    assert {alt["title"]: alt["const"] for alt in line_type["oneOf"]} == FOXGLOVE_LINE_TYPES
    entity = find_titled(schema, "foxglove.SceneEntity")[0]
    stamp = entity["properties"]["timestamp"]["properties"]
    assert stamp["sec"] == {"type": "integer", "minimum": 0}
    assert stamp["nsec"] == {"type": "integer", "minimum": 0, "maximum": 999_999_999}
    # every declared primitive array is an array of objects, the unused ones always empty
    for kind in ("arrows", "cylinders", "triangles", "texts", "models"):
        assert entity["properties"][kind]["maxItems"] == 0
    for title in ("foxglove.Vector3", "foxglove.Point3", "foxglove.Quaternion", "foxglove.Color"):
        for sub in find_titled(schema, title):
            assert all(p["type"] == "number" for p in sub["properties"].values())


def test_messages_validate_and_broken_ones_do_not(kntu_geometry: SceneGeometry) -> None:
    schema = scene_update_schema()
    tensions = np.array([0.0, 10.0, 100.0, 500.0, 1000.0, 2000.0, np.nan, 50.0])
    q = quat_axis_angle([1.0, 2.0, 3.0], 0.4)
    message = scene_update(kntu_geometry, 12.345, [0.1, -0.2, 0.3], q, tensions, TENSION_RANGE)
    decoded = orjson.loads(orjson.dumps(message))
    assert validate(decoded, schema) == []
    for entity in decoded["entities"]:
        assert sorted(entity) == sorted(FOXGLOVE_REQUIRED["SceneEntity"])
        assert entity["frame_id"] == "world"
        assert entity["timestamp"] == {"sec": 12, "nsec": 345_000_000}
        assert entity["lifetime"] == {"sec": 0, "nsec": 0}

    def broken(edit: Any) -> list[str]:
        bad = copy.deepcopy(decoded)
        edit(bad)
        return validate(bad, schema)

    assert broken(lambda m: m["entities"][2]["lines"][0].__setitem__("type", 3))
    assert broken(lambda m: m["entities"][0]["timestamp"].__setitem__("nsec", 1_000_000_000))
    assert broken(lambda m: m["entities"][0].pop("models"))
    assert broken(lambda m: m["entities"][1]["cubes"][0]["color"].__setitem__("r", "1"))
    assert broken(lambda m: m["entities"][1]["arrows"].append({}))
    assert broken(lambda m: m["entities"][0]["lines"][0]["indices"].append(-1))
    assert broken(lambda m: m["entities"][0].__setitem__("frame_locked", 0))


# ------------------------------------------------------------------------------------ colours


def test_tension_colours_blue_to_red_and_grey_when_slack() -> None:
    low, high = TENSION_RANGE
    mid = 0.5 * (low + high)
    t = np.array([low, high, mid, 5.0, 5000.0, 0.0, SLACK_TENSION, np.nan, -3.0])
    colors = tension_colors(t, low, high)
    purple = 0.5 * (np.array(BLUE) + np.array(RED))
    expected = [BLUE, RED, purple, BLUE, RED, GREY, GREY, GREY, GREY]
    np.testing.assert_allclose(colors, np.array(expected), atol=COLOR_TOL)
    # a tension just above the slack threshold is coloured (clamped to blue), not grey
    np.testing.assert_allclose(tension_colors([2 * SLACK_TENSION], low, high)[0], BLUE)
    with pytest.raises(ValueError):
        tension_colors(t, high, low)


def test_cables_in_the_message_carry_the_colour_map(kntu_geometry: SceneGeometry) -> None:
    t = np.array([TENSION_RANGE[0], TENSION_RANGE[1], 0.0, 505.0, 20.0, 30.0, 40.0, 50.0])
    message = scene_update(
        kntu_geometry, 0.0, [0, 0, 0], [1, 0, 0, 0], t, TENSION_RANGE, style=SceneStyle()
    )
    cables = [entities(message)[f"cable_{i}"] for i in range(1, 9)]
    for cable, want in zip(cables, tension_colors(t, *TENSION_RANGE), strict=True):
        np.testing.assert_allclose(rgba(cable["lines"][0]["color"]), want, atol=COLOR_TOL)
    np.testing.assert_allclose(rgba(cables[0]["lines"][0]["color"]), BLUE)
    np.testing.assert_allclose(rgba(cables[1]["lines"][0]["color"]), RED)
    np.testing.assert_allclose(rgba(cables[2]["lines"][0]["color"]), GREY)
    np.testing.assert_allclose(rgba(cables[3]["lines"][0]["color"]), [0.5, 0, 0.5, 1])
    style = SceneStyle()
    assert cables[2]["lines"][0]["thickness"] == style.slack_thickness
    assert cables[0]["lines"][0]["thickness"] == style.cable_thickness
    meta = {kv["key"]: kv["value"] for kv in cables[2]["metadata"]}
    assert meta == {"tension [N]": "0", "slack": "true"}


# ----------------------------------------------------------------------------------- geometry


@pytest.mark.parametrize(
    ("name", "offset", "orientation"),
    [
        # spatial: a translation and a 0.4 rad turn about an oblique axis
        ("kntu_cdrpm", [0.12, -0.25, 0.3], quat_axis_angle([1.0, 2.0, 3.0], 0.4)),
        # planar: a translation and a yaw of 0.3 rad (task coordinates x, y, φ)
        ("planar_elastic", [0.4, -0.3, 0.3], None),
    ],
)
def test_cable_endpoints_are_the_anchor_and_attachment_sites(
    name: str, offset: list[float], orientation: np.ndarray | None
) -> None:
    robot = Robot.load(name)
    geometry = scene_geometry_from_robot(robot)  # read at the home pose
    target = np.asarray(robot.task_position()) + offset
    robot.set_task_state(target, orientation=orientation)
    state = robot.state()
    if orientation is not None:  # the pose really is rotated
        assert abs(abs(float(state.orientation @ orientation)) - 1) < 1e-12
    message = scene_update(
        geometry, state.t, state.position, state.orientation, state.tension, TENSION_RANGE
    )
    assert validate(message, scene_update_schema()) == []
    by_id = entities(message)
    data = robot.data
    for i in range(1, robot.n_cables + 1):
        line = by_id[f"cable_{i}"]["lines"][0]
        assert line["type"] == LINE_STRIP
        a, b = (point(p) for p in line["points"])
        np.testing.assert_allclose(a, data.site(f"anchor_{i}").xpos, rtol=0, atol=POSITION_TOL)
        np.testing.assert_allclose(b, data.site(f"attachment_{i}").xpos, rtol=0, atol=POSITION_TOL)
    # the geometry read at the rotated pose is the same as at home
    again = scene_geometry_from_robot(robot)
    np.testing.assert_allclose(again.attachments, geometry.attachments, atol=POSITION_TOL)
    np.testing.assert_allclose(again.platform_offset, geometry.platform_offset, atol=POSITION_TOL)


def test_platform_cube_follows_the_box_geom(kntu: Robot, kntu_geometry: SceneGeometry) -> None:
    q = quat_axis_angle([-1.0, 0.5, 2.0], 0.7)
    kntu.set_task_state([-0.2, 0.3, -0.1], orientation=q)
    state = kntu.state()
    message = scene_update(
        kntu_geometry, state.t, state.position, state.orientation, state.tension, TENSION_RANGE
    )
    cube = entities(message)["platform"]["cubes"][0]
    geom = kntu.data.geom("platform_cube")
    np.testing.assert_allclose(point(cube["pose"]["position"]), geom.xpos, atol=POSITION_TOL)
    o = cube["pose"]["orientation"]
    w, x, y, z = o["w"], o["x"], o["y"], o["z"]
    # rotation matrix of the Foxglove quaternion against MuJoCo's geom_xmat
    rotation = np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )
    np.testing.assert_allclose(rotation, geom.xmat.reshape(3, 3), atol=POSITION_TOL)
    size = point(cube["size"])
    np.testing.assert_allclose(size, 2 * kntu.model.geom("platform_cube").size, rtol=0, atol=0)
    # attachments in the platform frame are the MJCF's site positions (platform_center is at
    # the body origin in this robot)
    assert np.all(kntu.model.site("platform_center").pos == 0)
    for i in range(1, 9):
        np.testing.assert_allclose(
            kntu_geometry.attachments[i - 1], kntu.model.site(f"attachment_{i}").pos, atol=1e-15
        )


def test_frame_box_edges_are_the_frame_geoms(kntu: Robot, kntu_geometry: SceneGeometry) -> None:
    message = scene_update(
        kntu_geometry, 0.0, [0, 0, 0], [1, 0, 0, 0], np.full(8, 100.0), TENSION_RANGE
    )
    frame = entities(message)["frame"]
    (lines,) = frame["lines"]
    assert lines["type"] == LINE_LIST and len(lines["indices"]) == 24
    points = [point(p) for p in lines["points"]]
    drawn = {
        frozenset(tuple(np.round(points[k], 9)) for k in lines["indices"][j : j + 2])
        for j in range(0, 24, 2)
    }
    # the MJCF draws the frame as 12 capsules named frame_edge_*: ends at pos ± half-length·z
    edges = set()
    model, data = kntu.model, kntu.data
    for g in range(model.ngeom):
        if model.geom(g).name.startswith("frame_edge_"):
            c, axis = data.geom(g).xpos, data.geom(g).xmat.reshape(3, 3)[:, 2]
            half = model.geom(g).size[1]
            edges.add(frozenset(tuple(np.round(c + s * half * axis, 9)) for s in (-1, 1)))
    assert len(edges) == 12
    assert drawn == edges
    spheres = frame["spheres"]
    assert len(spheres) == 8
    for i, sphere in enumerate(spheres, start=1):
        np.testing.assert_allclose(
            point(sphere["pose"]["position"]), data.site(f"anchor_{i}").xpos, atol=0
        )
        assert point(sphere["size"]) == pytest.approx(
            2 * model.site("anchor_1").size[0] * np.ones(3)
        )


def test_geometry_rejects_bad_shapes() -> None:
    anchors = np.eye(3)
    with pytest.raises(ValueError):
        SceneGeometry.from_anchors(anchors, np.zeros((2, 3)))
    geometry = SceneGeometry.from_anchors(anchors, np.zeros((3, 3)))
    np.testing.assert_array_equal(geometry.frame_min, [0, 0, 0])
    np.testing.assert_array_equal(geometry.frame_max, [1, 1, 1])
    with pytest.raises(ValueError):
        scene_update(geometry, 0.0, [0, 0, 0], [1, 0, 0, 0], [1.0, 2.0], TENSION_RANGE)
    with pytest.raises(ValueError):
        scene_update(geometry, -1.0, [0, 0, 0], [1, 0, 0, 0], [1.0, 2.0, 3.0], TENSION_RANGE)
    with pytest.raises(ValueError):
        scene_update(geometry, 0.0, [np.nan, 0, 0], [1, 0, 0, 0], [1.0, 2.0, 3.0], TENSION_RANGE)


# --------------------------------------------------------------------------------------- rate


def test_rate_publishes_the_first_poll_at_or_after_each_slot(
    kntu_geometry: SceneGeometry,
) -> None:
    pose = ([0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0], np.full(8, 100.0))
    topic = SceneTopic(kntu_geometry, TENSION_RANGE, rate_hz=30.0)
    times = [j * 1e-3 for j in range(1000)]  # 1 kHz control loop over 1 s
    published = [ns for t in times if (out := topic.poll(t, *pose)) is not None for ns in out[:1]]
    # slot k is at k/30 s; the first 1 ms step at or after it is j = ceil(1000 k / 30) (exact)
    expected = [-(-1000 * k // 30) * 1_000_000 for k in range(30)]
    assert published == expected
    # a control period longer than 1/rate: one message per poll, never a burst
    slow = SceneTopic(kntu_geometry, TENSION_RANGE, rate_hz=30.0)
    assert sum(slow.poll(0.1 * j, *pose) is not None for j in range(10)) == 10
    # no rate: every poll, but never twice at the same time
    every = SceneTopic(kntu_geometry, TENSION_RANGE, rate_hz=None)
    assert sum(every.poll(t, *pose) is not None for t in times[:50]) == 50
    assert every.poll(times[49], *pose) is None


@pytest.mark.parametrize("rate_hz", [30.0, 7.0, 2000.0, None])
def test_first_due_finds_the_polls_that_publish(
    kntu_geometry: SceneGeometry, rate_hz: float | None
) -> None:
    # the block search against a poll at every time: the same messages at the same times
    pose = ([0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0], np.full(8, 100.0))
    times = [j * 1e-3 for j in range(700)] + [0.7] * 3 + [0.7005 + j * 0.3 for j in range(4)]
    every = SceneTopic(kntu_geometry, TENSION_RANGE, rate_hz=rate_hz)
    expected = [i for i, t in enumerate(times) if every.poll(t, *pose) is not None]
    topic = SceneTopic(kntu_geometry, TENSION_RANGE, rate_hz=rate_hz)
    found: list[int] = []
    for start in range(0, len(times), 256):  # blocks of the compiled loop
        block = times[start : start + 256]
        ns = np.array([round(t * 1e9) for t in block], dtype=np.int64)
        i = topic.first_due(ns)
        while i is not None:
            assert topic.poll(block[i], *pose) is not None
            found.append(start + i)
            i = topic.first_due(ns, i + 1)
    assert found == expected


# ------------------------------------------------------------------------------- MCAP round trip


def test_mcap_round_trip_of_a_simulated_run(tmp_path: Path, kntu: Robot) -> None:
    kntu.reset()
    geometry = scene_geometry_from_robot(kntu)
    topic = SceneTopic(geometry, TENSION_RANGE, rate_hz=30.0)
    path = tmp_path / "scene.mcap"
    sites: dict[int, np.ndarray] = {}  # log time → attachment site positions, (m, 3)
    command = np.full(kntu.n_cables, 100.0)  # [N] each: the platform sinks under gravity
    with path.open("wb") as stream:
        writer = Writer(stream)
        writer.start()
        channel = topic.register(writer)
        for _ in range(200):  # 0.2 s at 1 ms
            state = kntu.state()
            if topic.write(writer, channel, state.t, state.position, state.orientation, command):
                ns = round(state.t * 1e9)
                sites[ns] = np.array([kntu.data.site(f"attachment_{i}").xpos for i in range(1, 9)])
            kntu.step(command)
        writer.finish()
    assert len(sites) == 6  # slots 0, 1/30, ..., 5/30 s within 0.2 s

    with path.open("rb") as stream:
        reader = make_reader(stream)
        decoded = list(reader.iter_messages())
    assert [m.log_time for _, _, m in decoded] == sorted(sites)
    schema, channel_record, _ = decoded[0]
    assert schema is not None
    assert schema.name == "foxglove.SceneUpdate" and schema.encoding == "jsonschema"
    assert channel_record.topic == SCENE_TOPIC and channel_record.message_encoding == "json"
    file_schema = orjson.loads(schema.data)
    assert file_schema == scene_update_schema()
    for k, (_, _, message) in enumerate(decoded):
        assert message.sequence == k and message.publish_time == message.log_time
        payload = orjson.loads(message.data)
        assert validate(payload, file_schema) == []
        by_id = entities(payload)
        stamp = by_id["platform"]["timestamp"]
        assert stamp["sec"] * 1_000_000_000 + stamp["nsec"] == message.log_time
        ends = np.array([point(by_id[f"cable_{i}"]["lines"][0]["points"][1]) for i in range(1, 9)])
        np.testing.assert_allclose(ends, sites[message.log_time], rtol=0, atol=POSITION_TOL)
    # the platform moved during the run, so the comparison above is not of one pose
    first, last = (sites[ns] for ns in (min(sites), max(sites)))
    assert np.max(np.abs(last - first)) > 1e-3


# ------------------------------------------------------------------------ payload byte identity

ROBOTS = ("planar_elastic", "cddr_scara", "kntu_cdrpm")
# random poses/tensions per robot; each costs one scene_update (~0.2 ms)
N_RANDOM_MESSAGES = 600


def reference_payload(topic: SceneTopic, t: float, p: Any, q: Any, tensions: Any) -> bytes:
    """The log payload as the dict path writes it: orjson with sorted keys of scene_update."""
    message = scene_update(
        topic.geometry, t, p, q, tensions, topic.tension_range, topic.slack_tension, topic.style
    )
    return orjson.dumps(message, option=orjson.OPT_SORT_KEYS)


def block_messages(block: tuple[np.ndarray, ...]) -> list[tuple[int, int, bytes]]:
    """(row, log time [ns], payload) of each message of :meth:`SceneTopic.poll_block`."""
    rows, stamps, data, ends = block
    starts = [0, *ends[:-1].tolist()]
    return [
        (int(i), int(n), data[a:b].tobytes())
        for i, n, a, b in zip(rows, stamps, starts, ends.tolist(), strict=True)
    ]


def edge_tensions(m: int, low: float, high: float, rng: np.random.Generator) -> np.ndarray:
    """Tensions [N], shape (m,), drawn among the colour map's and the slack rule's edge cases."""
    special = np.array(
        [
            np.nan,
            0.0,
            -0.0,
            -5.0,
            SLACK_TENSION,
            np.nextafter(SLACK_TENSION, np.inf),
            low,
            high,
            np.nextafter(low, -np.inf),
            np.nextafter(high, np.inf),
            0.5 * (low + high),
            10.0 * high,
            np.inf,
            -np.inf,
            1.0 / 3.0,
        ]
    )
    t = rng.uniform(low - 0.5 * (high - low), high + 0.5 * (high - low), m)
    pick = rng.random(m) < 0.4
    t[pick] = rng.choice(special, int(pick.sum()))
    return t


def random_pose(rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """A position [m], shape (3,), and an unnormalised quaternion [w, x, y, z], shape (4,), with
    zero (and negative-zero) components now and then."""
    p = rng.normal(size=3) * 10.0 ** rng.uniform(-3.0, 1.0)
    q = rng.normal(size=4) * 10.0 ** rng.uniform(-3.0, 3.0)
    for v in (p, q):
        zero = rng.random(v.size) < 0.15
        v[zero] = rng.choice([0.0, -0.0], int(zero.sum()))
    if not q.any():
        q[0] = 1.0
    return p, q


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize("name", ROBOTS)
def test_poll_payloads_are_the_scene_update_bytes(name: str, method: str) -> None:
    robot = Robot.load(name)
    rng = np.random.default_rng(sum(map(ord, name)))
    # the runner's topic: geometry at the initial state, 30 Hz; colour ranges as it picks them
    # (the controller's bounds, or (0, max(1, 2·max tension)) without bounds)
    for low, high in (TENSION_RANGE, (0.0, 1.0)):
        geometry = scene_geometry_from_robot(robot)
        topic = SceneTopic(geometry, tension_range=(low, high), rate_hz=30, method=method)
        m = robot.n_cables
        # t = 0, then steps of 0.05 s (each past the next 1/30 s slot), then t ≈ 1e9 s
        times = [0.05 * k for k in range(N_RANDOM_MESSAGES // 2)]
        times += [1e9 + 0.05 * k for k in range(N_RANDOM_MESSAGES - len(times))]
        # signed zeros where a zero product meets a zero addend, then random poses
        fixed = [
            ([0.0, -0.0, 0.0], [-0.0, -1.0, -1.0, -1.0]),
            ([-0.0, -0.0, -0.0], [0.0, 1.0, -1.0, 0.0]),
            ([-0.0, 0.25, 0.0], [-0.0, -0.0, -0.0, -2.0]),
            ([0.0, 0.0, 0.0], [-1.0, -0.0, 0.0, -0.0]),
        ]
        for j, t in enumerate(times):
            p, q = fixed[j] if j < len(fixed) else random_pose(rng)
            tensions = edge_tensions(m, low, high, rng)
            out = topic.poll(t, p, q, tensions)
            assert out is not None
            assert out[0] == round(t * 1e9)
            assert out[1] == reference_payload(topic, t, p, q, tensions), (t, p, q, tensions)


@pytest.mark.parametrize(("rate", "method"), [(30, "auto"), (30, "numpy"), (None, "auto")])
@pytest.mark.parametrize("name", ROBOTS)
def test_poll_block_publishes_what_polls_row_by_row_do(
    name: str, rate: float | None, method: str
) -> None:
    # a block of control periods (1 ms, with a jump past several slots and repeated times) as
    # the compiled loop's writer polls it: the same rows publish as with one poll per row, and
    # each payload is the scene_update bytes of its row. The second block starts before the
    # first one's end (its first rows publish nothing), the last one starts off the 1 ms grid.
    robot = Robot.load(name)
    rng = np.random.default_rng(sum(map(ord, name)) + 1)
    m = robot.n_cables
    geometry = scene_geometry_from_robot(robot)
    by_row = SceneTopic(geometry, tension_range=TENSION_RANGE, rate_hz=rate)
    by_block = SceneTopic(geometry, tension_range=TENSION_RANGE, rate_hz=rate, method=method)
    for start in (0.0, 0.2561, 7.0 + 1 / 3):
        times = start + 1e-3 * np.arange(256)
        times[100:110] = times[100]  # a period repeated: it publishes once at most
        times[200:] += 0.1  # a gap over three slots: one message
        poses = [random_pose(rng) for _ in times]
        positions = np.array([p for p, _ in poses])
        orientations = np.array([q for _, q in poses])
        tensions = np.array([edge_tensions(m, *TENSION_RANGE, rng) for _ in times])
        want = []
        for i, t in enumerate(times.tolist()):
            out = by_row.poll(t, positions[i], orientations[i], tensions[i])
            if out is not None:
                want.append((i, *out))
        ns = np.rint(times * 1e9).astype(np.int64)
        got = block_messages(by_block.poll_block(ns, times, positions, orientations, tensions))
        assert [g[:2] for g in got] == [w[:2] for w in want]
        # 0.36 s of 1/30 s slots, the gap covering three of them; without a rate every new time
        assert len(got) >= (5 if rate else 100)
        for i, _, payload in got:
            ref = reference_payload(by_block, times[i], positions[i], orientations[i], tensions[i])
            assert payload == ref


@pytest.mark.parametrize("method", METHODS)
def test_poll_payloads_with_an_offset_rotated_cube_and_list_inputs(method: str) -> None:
    rng = np.random.default_rng(7)
    anchors = rng.uniform(-2.0, 2.0, (5, 3))
    geometry = SceneGeometry.from_anchors(
        anchors,
        rng.uniform(-0.2, 0.2, (5, 3)),
        [0.1, 0.05, 0.02],
        platform_offset=[0.01, -0.02, 0.03],
        platform_box_quaternion=[0.3, -0.5, 0.2, 0.7],  # unnormalised: normalised there
        anchor_radius=0.0125,
    )
    style = SceneStyle(cable_thickness=2.25, slack_thickness=0.7, platform_color=(1, 0, 0, 0.3))
    topic = SceneTopic(
        geometry, (2.0, 30.0), rate_hz=None, slack_tension=1.5, style=style, method=method
    )
    for k in range(200):
        t = 1e-3 * k + 1e-10 * (k % 3)  # times off the nanosecond grid round as log times do
        p, q = random_pose(rng)
        tensions = edge_tensions(5, 2.0, 30.0, rng)
        # plain lists (ints, floats) as a caller may pass them
        args = (p.tolist(), [int(c) for c in np.round(q * 10)] if k % 5 == 0 else q.tolist())
        if not any(args[1]):
            continue
        out = topic.poll(t, *args, tensions.tolist())
        assert out is not None
        assert out[1] == reference_payload(topic, t, *args, tensions), k
    # a colour range so wide that its span overflows: an infinite tension's colour is NaN
    wide = SceneTopic(geometry, (-1e308, 1e308), rate_hz=None, style=style, method=method)
    for k, t in enumerate([0.0, 1.0]):
        tensions = np.array([np.inf, -np.inf, 1e308, np.nan, 5.0])[np.roll(np.arange(5), k)]
        out = wide.poll(t, [0.1, 0.2, 0.3], [1.0, 0.0, 0.0, 0.0], tensions)
        assert out is not None
        with np.errstate(over="ignore", invalid="ignore"):  # the reference's ∞ − ∞ and ∞/∞
            want = reference_payload(wide, t, [0.1, 0.2, 0.3], [1, 0, 0, 0], tensions)
        assert out[1] == want
    # a pose whose coordinates' sum overflows is still a valid pose
    t = 1.0
    p, q = [1e308, 1e308, 0.0], [1.0, 0.0, 0.0, 0.0]
    tensions = np.full(5, 10.0)
    out = topic.poll(t, p, q, tensions)
    assert out is not None and out[1] == reference_payload(topic, t, p, q, tensions)


def test_poll_follows_changes_of_the_topic_settings(kntu_geometry: SceneGeometry) -> None:
    topic = SceneTopic(kntu_geometry, TENSION_RANGE, rate_hz=None)
    p, q = [0.1, -0.2, 0.3], quat_axis_angle([1.0, 2.0, 3.0], 0.4)
    tensions = np.array([0.0, 10.0, 100.0, 500.0, 1000.0, 2000.0, np.nan, 50.0])
    settings = [
        ("style", SceneStyle(cable_thickness=7.0, frame_color=(0.1, 0.2, 0.3, 0.4))),
        ("tension_range", (100.0, 600.0)),
        ("slack_tension", 20.0),
    ]
    for k, (attribute, value) in enumerate(settings):
        t = 0.1 * k
        assert topic.poll(t, p, q, tensions) is not None  # the template for the old settings
        stale = reference_payload(topic, t + 0.05, p, q, tensions)
        setattr(topic, attribute, value)
        out = topic.poll(t + 0.05, p, q, tensions)
        assert out is not None
        assert out[1] == reference_payload(topic, t + 0.05, p, q, tensions)
        assert out[1] != stale  # the setting changes the message


@pytest.mark.parametrize(
    ("t", "position", "orientation", "tensions", "error"),
    [
        (0.0, [np.nan, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0], np.ones(8), ValueError),
        (0.0, [np.inf, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0], np.ones(8), ValueError),
        (0.0, [0.0, 0.0], [1.0, 0.0, 0.0, 0.0], np.ones(8), ValueError),
        (0.0, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0], np.ones(8), ValueError),
        (0.0, [0.0, 0.0, 0.0], [1e-200, 0.0, 0.0, 0.0], np.ones(8), ValueError),  # |q|² = 0
        (0.0, [0.0, 0.0, 0.0], [1.0, 0.0, np.nan, 0.0], np.ones(8), ValueError),
        (0.0, [0.0, 0.0, 0.0], [1.0, 0.0, 0.0], np.ones(8), ValueError),
        (0.0, [0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0], np.ones(7), ValueError),
        (-1.0, [0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0], np.ones(8), ValueError),
        (np.inf, [0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0], np.ones(8), ValueError),
        # a timestamp past orjson's 64-bit integers
        (2e19, [0.0, 0.0, 0.0], [1.0, 0.0, 0.0, 0.0], np.ones(8), orjson.JSONEncodeError),
    ],
)
def test_poll_rejects_what_scene_update_rejects(
    kntu_geometry: SceneGeometry,
    t: float,
    position: list[float],
    orientation: list[float],
    tensions: np.ndarray,
    error: type[Exception],
) -> None:
    topic = SceneTopic(kntu_geometry, TENSION_RANGE, rate_hz=None)
    with pytest.raises(error):
        reference_payload(topic, t, position, orientation, tensions)
    with pytest.raises(error):
        topic.poll(t, position, orientation, tensions)


#: a run's scene on an empty kernel cache with method "cached" (the Python loop of a first run):
#: payloads of single polls and of a block, each the scene_update bytes, and no kernel compiled
COLD_SCENE_SCRIPT = """
import numpy as np
import orjson
from cablesim.recording import _kernels
from cablesim.recording.foxglove import SceneGeometry, SceneTopic, scene_update

geometry = SceneGeometry.from_anchors(np.eye(3), -0.1 * np.eye(3), [0.1, 0.1, 0.1])
topic = SceneTopic(geometry, (0.0, 2.0), method="cached")
rng = np.random.default_rng(3)
def reference(t, p, q, tensions):
    message = scene_update(
        geometry, t, p, q, tensions, topic.tension_range, topic.slack_tension, topic.style
    )
    return orjson.dumps(message, option=orjson.OPT_SORT_KEYS)
for k in range(3):
    p, q, tensions = rng.normal(size=3), rng.normal(size=4), rng.uniform(-1.0, 3.0, 3)
    ns, payload = topic.poll(0.1 * k, p, q, tensions)
    assert payload == reference(0.1 * k, p, q, tensions)
times = 1.0 + 1e-3 * np.arange(200)
p, q, tensions = rng.normal(size=(200, 3)), rng.normal(size=(200, 4)), rng.uniform(0, 2, (200, 3))
rows, stamps, data, ends = topic.poll_block(
    np.rint(times * 1e9).astype(np.int64), times, p, q, tensions
)
got = [(i, 0, data[a:b].tobytes()) for i, a, b in zip(rows, [0, *ends[:-1]], ends)]
assert len(got) == 6
for i, _, payload in got:
    assert payload == reference(times[i], p[i], q[i], tensions[i])
assert not _kernels.scene_numbers.signatures and not _kernels.scene_payloads.signatures
assert not _kernels.g6_texts.signatures
print("no kernel compiled")
"""


def test_a_scene_on_an_empty_kernel_cache_compiles_nothing(tmp_path: Path) -> None:
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path)}
    done = subprocess.run(
        [sys.executable, "-c", COLD_SCENE_SCRIPT],
        capture_output=True,
        text=True,
        timeout=600,
        env=env,
    )
    assert done.returncode == 0, done.stderr
    assert "no kernel compiled" in done.stdout


def _g6(values: np.ndarray) -> bytes | None:
    """:func:`~cablesim.recording._kernels.g6_texts` of ``values``, or ``None`` where it
    leaves them to Python's '%'."""
    from cablesim.recording._kernels import g6_texts

    values = np.ascontiguousarray(values, dtype=float)
    out = np.empty(13 * values.shape[0] + 1, dtype=np.uint8)
    n = g6_texts(values, out)
    return None if n < 0 else out[:n].tobytes()


#: doubles at the edges of '%.6g''s cases: zeros, powers of ten, the digit counts' bounds,
#: the rounding to 10⁶ and to 10⁻⁴ (exponent form), decimal ties and near-ties
G6_EDGES = (
    0.0, 1.0, 10.0, 1e5, 999999.0, 999999.4, 999999.5, 999999.6, 0.1, 0.01, 0.001, 1e-4,
    1.2345678e-4, 9.999995e-5, 9.9999949e-5, 123.456, 1.5, 2.5, 0.5, 123456.5, 12345.65,
    99999.95, 9.999995, 9.9999951, 1e-5, 5e-5, 0.3, 2.0 / 3.0, 1234.5, 100.00005,
)  # fmt: skip


@pytest.mark.parametrize("seed", range(6))
def test_tension_texts_are_pythons_g6(seed: int) -> None:
    """The scene's tension texts in compiled code: Python's ``%.6g`` byte for byte wherever
    the kernel writes them (it leaves every value it cannot round as that does to Python)."""
    rng = np.random.default_rng(seed)
    edges = np.array(G6_EDGES)
    edges = np.concatenate([edges, np.nextafter(edges, 0.0), np.nextafter(edges, np.inf)])
    values = [np.concatenate([edges, -edges])]
    values += [rng.uniform(0.0, 1.0, 4000) * 10.0 ** rng.integers(-7, 8, 4000)]  # all scales
    # decimals of 7 digits: the ties and near-ties of the sixth digit
    values += [rng.integers(1, 10**7, 4000) * 10.0 ** rng.integers(-12, 2, 4000)]
    values += [rng.integers(0, 2**64, 4000, dtype=np.uint64).view(np.float64)]  # any double
    values += [np.array([np.nan, np.inf, -np.inf, 1.0])]
    tensions = rng.uniform(-10.0, 2000.0, 4000)  # a run's: every block in compiled code
    written = 0
    for block in [*values, tensions]:
        for chunk in np.array_split(block, max(1, block.shape[0] // 4)):
            got = _g6(chunk)
            if got is not None:
                written += block is tensions
                assert got == b",".join(b"%.6g" % v for v in chunk.tolist()), chunk
    assert written == 1000
    assert _g6(np.zeros(0)) == b""
    assert _g6(np.array([np.nan])) is None
    assert _g6(np.array([-0.0, 0.0, 150.0])) == b"-0,0,150"
