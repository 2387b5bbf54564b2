"""Cable interference geometry against independent references: closed-form distances of
hand-built configurations, and brute-force sampling of the segments (the distance from a point to
an axis-aligned box by clamping, the minimum over thousands of sample points)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from cablesim.robot import Robot
from cablesim.workspace.interference import (
    InterferenceModel,
    rotations_from_quaternions,
    segment_box_chords,
    segment_box_distances,
    segment_distances,
)

# Closed forms of the same numbers: only rounding separates them (~1e-16 m on unit lengths).
EXACT_TOL = 1e-12  # [m]
# Brute force: N samples per segment leave a sampled minimum at most one sample step (L/N) above
# the true distance; the closed form must never be above the sampled one (beyond rounding).
SAMPLES = 2001
ROUNDING = 1e-12  # [m]


def _rz(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


# ------------------------------------------------------------------------ closed forms by hand
@pytest.mark.parametrize(
    ("p0", "p1", "q0", "q1", "expected"),
    [
        # perpendicular skew segments crossing 0.3 apart in z
        ((-1, 0, 0), (1, 0, 0), (0, -1, 0.3), (0, 1, 0.3), 0.3),
        # parallel, overlapping, 0.25 apart
        ((0, 0, 0), (2, 0, 0), (1, 0.25, 0), (3, 0.25, 0), 0.25),
        # collinear, a gap of 0.5 between the ends
        ((0, 0, 0), (1, 0, 0), (1.5, 0, 0), (3, 0, 0), 0.5),
        # an end point facing the other segment's interior: the perpendicular, 2.0
        ((0, 2, 0), (0, 5, 0), (-1, 0, 0), (1, 0, 0), 2.0),
        # end point to end point across a corner: sqrt(1² + 1²)
        ((0, 0, 0), (-1, 0, 0), (1, 1, 0), (1, 2, 0), math.sqrt(2.0)),
        # two crossing cables in a plane (a planar robot's cables): they touch
        ((-1, -1, 0), (1, 1, 0), (-1, 1, 0), (1, -1, 0), 0.0),
        # zero-length segments: point to point, 3-4-5
        ((0, 0, 0), (0, 0, 0), (3, 4, 0), (3, 4, 0), 5.0),
        # a point and a segment: the perpendicular foot, 1.5
        ((0.5, 1.5, 0), (0.5, 1.5, 0), (0, 0, 0), (1, 0, 0), 1.5),
    ],
)
def test_segment_distance_closed_forms(p0, p1, q0, q1, expected) -> None:
    arrays = [np.array(v, dtype=float) for v in (p0, p1, q0, q1)]
    assert segment_distances(*arrays) == pytest.approx(expected, abs=EXACT_TOL)
    # symmetric in the two segments and in each segment's direction
    a, b, c, d = arrays
    assert segment_distances(c, d, a, b) == pytest.approx(expected, abs=EXACT_TOL)
    assert segment_distances(b, a, d, c) == pytest.approx(expected, abs=EXACT_TOL)


@pytest.mark.parametrize(
    ("a", "b", "rotation", "expected_distance", "expected_chord"),
    [
        # along x at y = 2 past the unit box (half sizes 1): 1 from its face
        ((-3, 2, 0), (3, 2, 0), np.eye(3), 1.0, 0.0),
        # from (2, 2, 0) outwards: the corner edge (1, 1, z) is sqrt(2) away
        ((2, 2, 0), (3, 3, 0), np.eye(3), math.sqrt(2.0), 0.0),
        # through the box along x: chord 2 (the box's width)
        ((-3, 0.5, 0.5), (3, 0.5, 0.5), np.eye(3), 0.0, 2.0),
        # the box turned 45° about z: its vertical edge sits at y = sqrt(2); a line at y = 1.5
        ((-3, 1.5, 0), (3, 1.5, 0), _rz(math.pi / 4), 1.5 - math.sqrt(2.0), 0.0),
        # through the turned box along its diagonal: chord = the diagonal 2·sqrt(2)
        ((-3, 0, 0), (3, 0, 0), _rz(math.pi / 4), 0.0, 2.0 * math.sqrt(2.0)),
        # starting at a corner and leaving outwards: touching (0), no chord
        ((1, 1, 1), (2, 3, 4), np.eye(3), 0.0, 0.0),
        # starting at a corner and cutting inwards to the opposite corner: the space diagonal
        ((1, 1, 1), (-1, -1, -1), np.eye(3), 0.0, 2.0 * math.sqrt(3.0)),
    ],
)
def test_segment_box_closed_forms(a, b, rotation, expected_distance, expected_chord) -> None:
    a, b = np.array(a, dtype=float), np.array(b, dtype=float)
    center, half = np.zeros(3), np.ones(3)
    assert segment_box_distances(a, b, center, rotation, half) == pytest.approx(
        expected_distance, abs=EXACT_TOL
    )
    assert segment_box_chords(a, b, center, rotation, half) == pytest.approx(
        expected_chord, abs=EXACT_TOL
    )


# ---------------------------------------------------------------------------------- brute force
def _sample(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    s = np.linspace(0.0, 1.0, SAMPLES)[:, None]
    return a + s * (b - a)


def test_segment_distance_against_sampling() -> None:
    rng = np.random.default_rng(7)
    for _ in range(200):
        p0, p1, q0, q1 = rng.uniform(-1.0, 1.0, (4, 3))
        if rng.random() < 0.2:  # near-parallel pairs, the closed form's delicate case
            q1 = q0 + (p1 - p0) * rng.uniform(0.5, 2.0) + rng.normal(0.0, 1e-9, 3)
        got = float(segment_distances(p0, p1, q0, q1))
        ps, qs = _sample(p0, p1), _sample(q0, q1)
        # min over all sample pairs via |p|² + |q|² − 2 p·q
        d2 = (ps * ps).sum(1)[:, None] + (qs * qs).sum(1)[None, :] - 2.0 * ps @ qs.T
        sampled = math.sqrt(max(float(d2.min()), 0.0))
        step = (np.linalg.norm(p1 - p0) + np.linalg.norm(q1 - q0)) / (SAMPLES - 1)
        assert got <= sampled + 1e-7  # sqrt of the rounding of d2 (~1e-15 m²)
        assert sampled <= got + step


def _point_box_distance(points: np.ndarray, half: np.ndarray) -> np.ndarray:
    """Distance of points (box frame) to the box: |p − clamp(p, −h, h)|."""
    return np.linalg.norm(points - np.clip(points, -half, half), axis=1)


def test_segment_box_against_sampling() -> None:
    rng = np.random.default_rng(11)
    for _ in range(300):
        half = rng.uniform(0.05, 0.5, 3)
        center = rng.uniform(-0.5, 0.5, 3)
        q = rng.normal(size=4)
        rot = rotations_from_quaternions(q[None])[0]
        a, b = rng.uniform(-1.5, 1.5, (2, 3))
        dist = float(segment_box_distances(a, b, center, rot, half))
        chord = float(segment_box_chords(a, b, center, rot, half))
        local = (_sample(a, b) - center) @ rot  # box frame
        sampled = _point_box_distance(local, half)
        length = float(np.linalg.norm(b - a))
        step = length / (SAMPLES - 1)
        assert dist <= sampled.min() + ROUNDING
        assert sampled.min() <= dist + step
        inside = float(np.mean(sampled == 0.0))
        # the fraction of samples inside, times the length, within two sample steps
        assert abs(chord - inside * length) <= 2.0 * step
        assert (chord > 0.0) == (dist == 0.0) or chord <= 2.0 * step


# ----------------------------------------------------------------------------- on the robots
def test_planar_elastic_home_is_free_and_turned_platform_interferes() -> None:
    robot = Robot.load("planar_elastic")
    model = InterferenceModel.from_robot(robot)
    # the four corner anchors, attachments on the bar's corners, 2 × width = 4 cm cables
    assert np.allclose(np.abs(model.anchors[:, :2]), 5.0)
    assert np.allclose(model.diameter, 0.04)
    assert len(model.pairs) == 6 and model.box_names == ("platform_bar",)
    centre = np.array([[0.0, 0.0, 0.0]])
    free = model.check(centre, np.eye(3)[None])
    assert not free.any[0]
    # at the centre every cable leaves its corner away from the others: the closest pair is
    # two neighbouring attachments, 2 × 0.1026 m = 0.205 m apart (the bar's short side)
    assert free.pair_distance.min() == pytest.approx(2 * 0.1026060429977006, abs=EXACT_TOL)
    # turned by π the bar's corners swap: cable 1 (anchor (−5, −5)) attaches at the top-right
    # corner and runs down-left through the bar, and so does every other cable
    turned = model.check(centre, _rz(math.pi)[None])
    assert turned.through.all()
    # cables 1 and 2 then cross each other in the plane (distance 0 < 4 cm)
    pair = [tuple(p) for p in model.pairs.tolist()].index((0, 1))
    assert turned.pair_distance[0, pair] == pytest.approx(0.0, abs=EXACT_TOL)
    assert turned.pair_hit[0, pair]


def test_shared_attachment_pairs_are_not_checked() -> None:
    robot = Robot.load("cddr_scara")
    model = InterferenceModel.from_robot(robot)
    # the four cables meet at the end effector: no pair can be checked, no box on the platform
    assert model.pairs.shape == (0, 2)
    assert model.box_half.shape == (0, 3)
    assert not model.check(np.zeros((1, 3)), np.eye(3)[None]).any[0]


def test_kntu_home_is_interference_free() -> None:
    robot = Robot.load("kntu_cdrpm", {"cable_inertia": False})
    model = InterferenceModel.from_robot(robot)
    assert len(model.pairs) == 28 and model.box_names == ("platform_cube",)
    result = model.check(np.zeros((1, 3)), np.eye(3)[None])
    assert not result.any[0]


def test_numba_kernel_matches_the_numpy_reference() -> None:
    rng = np.random.default_rng(5)
    for name in ("kntu_cdrpm", "planar_elastic", "caspr_cogiro", "caspr_fast"):
        robot = Robot.load(name, {"cable_inertia": False} if name == "kntu_cdrpm" else None)
        model = InterferenceModel.from_robot(robot)
        scale = np.ptp(model.attachments, axis=0).max()  # the platform's size
        home = robot.data.site("platform_center").xpos
        positions = home + rng.normal(0.0, 0.3 * scale, (300, 3))
        rotations = rotations_from_quaternions(rng.normal(size=(300, 4)))
        fast = model.check(positions, rotations, method="numba")
        reference = model.check(positions, rotations, method="numpy")
        assert np.abs(fast.pair_distance - reference.pair_distance).max() <= EXACT_TOL
        assert (fast.through == reference.through).all()
        assert fast.through.any() and not fast.through.all()  # both outcomes occur


@pytest.mark.parametrize("name", ["kntu_cdrpm", "planar_elastic", "caspr_caroca_pulleys"])
def test_contacts_kernel_finds_what_the_distances_say(name: str) -> None:
    """``contacts_block`` (the run diagnostics' test, pairs and hull clipping skipped where
    they cannot decide) gives ``check_block``'s booleans: a pair touches where its distance is
    below the contact distance, a cable passes through where ``check_block`` says so — with
    contact distances set to the distances themselves (a pair exactly at its contact distance
    does not touch), to their median (half the pairs touch) and far below, on turned poses and
    a non-finite one."""
    pytest.importorskip("numba")
    from cablesim.workspace.interference_kernel import check_block, contacts_block

    robot = Robot.load(name, {"cable_inertia": False} if name == "kntu_cdrpm" else None)
    model = InterferenceModel.from_robot(robot)
    rng = np.random.default_rng(11)
    scale = np.ptp(model.attachments, axis=0).max()
    home = robot.data.site("platform_center").xpos
    n = 400
    positions = home + rng.normal(0.0, 0.3 * scale, (n, 3))
    rotations = rotations_from_quaternions(rng.normal(size=(n, 4)))
    positions[7, 1] = np.nan  # a non-finite pose takes every test
    m, n_pairs = len(model.anchors), len(model.pairs)
    arguments = model.kernel_arguments()
    # the model's own through tolerance, and ones the size of the chords found (then some
    # chords are just above it and some just below: what the box-first skip must not change)
    for tol in (arguments[-1], 0.05 * scale, 0.2 * scale):
        inputs = (*arguments[:-1], tol)
        distance, through = np.empty((n, n_pairs)), np.empty((n, m), dtype=np.bool_)
        check_block(*inputs, positions, rotations, distance, through)
        if tol == arguments[-1]:
            assert through.any() and not through.all()  # both outcomes occur
        gaps = [
            distance[rng.integers(n)],  # exactly the distances of one pose
            np.nanmedian(distance, axis=0),
            model.contact_distances(),  # the cables' own: touching is rare
        ]
        for gap in gaps:
            touching = np.empty((n, n_pairs), dtype=np.bool_)
            passing = np.empty((n, m), dtype=np.bool_)
            contacts_block(*inputs, positions, rotations, gap, touching, passing)
            assert (touching == (distance < gap)).all()
            assert (passing == through).all()
    assert (distance < gaps[1]).any() and not (distance < gaps[1]).all()


def _walk(rng: np.random.Generator, home: np.ndarray, scale: float, n: int) -> tuple:
    """``n`` poses a run could log: a random walk of the position (steps of 0.3 % of
    ``scale``) and of the orientation (~0.1° per pose), with jumps (a far pose for one record,
    then back), slow sweeps to a far pose and back, and standing still."""
    steps = rng.normal(0.0, 0.003 * scale, (n, 3))
    steps[rng.random(n) < 0.2] = 0.0  # standing still
    positions = home + np.cumsum(steps, axis=0)
    quaternions = np.empty((n, 4))
    q = np.array([1.0, 0.0, 0.0, 0.0])
    for p in range(n):
        q = q + np.concatenate([[0.0], rng.normal(0.0, 1e-3, 3)])
        quaternions[p] = q = q / np.linalg.norm(q)
    for p in rng.choice(n, n // 50, replace=False):  # one record far away
        positions[p] = home + rng.normal(0.0, 0.3 * scale, 3)
        quaternions[p] = rng.normal(size=4)
    for a in rng.choice(n - 200, 4, replace=False):  # a slow sweep there and back
        far = home + rng.normal(0.0, 0.4 * scale, 3)
        ramp = np.concatenate([np.linspace(0.0, 1.0, 100), np.linspace(1.0, 0.0, 100)])
        positions[a : a + 200] = positions[a] + ramp[:, None] * (far - positions[a])
    return positions, rotations_from_quaternions(quaternions)


@pytest.mark.parametrize("name", ["kntu_cdrpm", "planar_elastic", "caspr_caroca_pulleys"])
def test_contacts_kernel_skips_hide_no_contact_along_a_run(name: str) -> None:
    """``contacts_block``'s skips from pose to pose (a pair not measured while its cables have
    moved less than its distance exceeded the contact distance by; a cable not tested
    against a box while its start has moved less than a face gave room) hide nothing: along
    random walks with jumps, sweeps and stops, in blocks cut anywhere, with a non-finite pose
    inside, it gives exactly the booleans of ``check_block``'s closed forms at every pose —
    with contact distances at which pairs come into contact and leave it along the walk
    (each pair's median distance, and a pose's exact distances) and through tolerances at
    which cables start and stop passing through a box."""
    pytest.importorskip("numba")
    from cablesim.workspace.interference_kernel import check_block, contacts_block

    robot = Robot.load(name, {"cable_inertia": False} if name == "kntu_cdrpm" else None)
    model = InterferenceModel.from_robot(robot)
    rng = np.random.default_rng(5)
    scale = np.ptp(model.attachments, axis=0).max()
    home = robot.data.site("platform_center").xpos
    n = 4000
    positions, rotations = _walk(rng, home, scale, n)
    positions[1234, 2] = np.inf  # non-finite poses
    positions[2345, 0] = np.nan
    m, n_pairs = len(model.anchors), len(model.pairs)
    arguments = model.kernel_arguments()
    cuts = np.sort(rng.choice(np.arange(1, n), 6, replace=False))
    blocks = [slice(a, b) for a, b in zip([0, *cuts], [*cuts, n], strict=True)]
    blocks.append(slice(0, n))  # and the whole walk as one block
    switches = {"touching": 0, "through": 0}
    for tol in (arguments[-1], 0.05 * scale, 0.3 * scale):
        inputs = (*arguments[:-1], tol)
        distance, through = np.empty((n, n_pairs)), np.empty((n, m), dtype=np.bool_)
        check_block(*inputs, positions, rotations, distance, through)
        switches["through"] += int(np.count_nonzero(through[1:] != through[:-1]))
        for gap in (np.nanmedian(distance, axis=0), distance[rng.integers(n)]):
            switches["touching"] += int(np.count_nonzero(np.diff(distance < gap, axis=0)))
            for block in blocks:
                k = block.stop - block.start
                touching = np.empty((k, n_pairs), dtype=np.bool_)
                passing = np.empty((k, m), dtype=np.bool_)
                contacts_block(*inputs, positions[block], rotations[block], gap, touching, passing)
                assert (touching == (distance[block] < gap)).all()
                assert (passing == through[block]).all()
    # the walk takes pairs into contact and out, and cables through a box and out, many times
    assert switches["touching"] > 100
    assert switches["through"] > 20


def test_contacts_kernel_skips_hide_no_contact_of_nearly_parallel_cables() -> None:
    """Two cables nearly parallel (where the closed form's parameters are least certain: a
    platform attachment offset as the anchors are, give or take 0 to 1e-3 of the length), 2 cm
    apart, on a platform that walks and turns by steps of 1e-9 to 1e-3 rad: ``contacts_block``
    finds each pose's contact as ``check_block``'s distances say, with the contact distance at
    their median and at one pose's distance exactly."""
    pytest.importorskip("numba")
    from cablesim.workspace.interference_kernel import check_block, contacts_block

    rng = np.random.default_rng(8)
    n = 1500
    empty, none3, none33 = np.zeros(0), np.zeros((0, 3)), np.zeros((0, 3, 3))
    checked = 0
    for length in (0.05, 1.0, 20.0):
        for skew in (0.0, 1e-9, 1e-6, 1e-3):
            for turn in (1e-9, 1e-6, 1e-3):
                offset = np.array([0.0, 0.02, 0.0])
                anchors = np.array([[0.0, 0.0, 0.0], offset])
                attachments = np.array([np.zeros(3), offset + skew * length * rng.normal(size=3)])
                arguments = (
                    anchors, np.zeros(2), np.repeat(np.eye(3)[None], 2, axis=0),
                    attachments, np.array([[0, 1]], dtype=np.int64),
                    none3, none33, none3, none3, empty, 1e-9,
                )  # fmt: skip
                positions = np.array([length, 0.0, 0.0]) + np.cumsum(
                    rng.normal(0.0, turn * length, (n, 3)), axis=0
                )
                steps = np.concatenate([np.zeros((n, 1)), rng.normal(0.0, turn, (n, 3))], axis=1)
                steps[:, 0] = 1.0
                quaternions = np.cumsum(steps, axis=0)
                rotations = rotations_from_quaternions(quaternions)
                distance, through = np.empty((n, 1)), np.empty((n, 2), dtype=np.bool_)
                check_block(*arguments, positions, rotations, distance, through)
                for gap in (np.median(distance, axis=0), distance[rng.integers(n)]):
                    touching = np.empty((n, 1), dtype=np.bool_)
                    passing = np.empty((n, 2), dtype=np.bool_)
                    contacts_block(*arguments, positions, rotations, gap, touching, passing)
                    assert (touching == (distance < gap)).all()
                    checked += int(touching.any() and not touching.all())
    assert checked >= 30  # in most cases the pair comes into contact and leaves it


def test_the_kernel_arguments_of_n_poses_have_one_type_for_every_n() -> None:
    """What the kernel-or-numpy probe relies on: the arguments :meth:`block_arguments` builds
    for one pose have the numba types of those for many (one machine code serves all), and
    calling the kernel on them fills the outputs as :meth:`check` reports them."""
    numba = pytest.importorskip("numba")
    from cablesim.workspace.interference import interference_kernel

    robot = Robot.load("planar_elastic")
    model = InterferenceModel.from_robot(robot)
    one = model.block_arguments(np.zeros((1, 3)), np.eye(3))
    turns = np.stack([_rz(a) for a in np.linspace(0.0, math.pi, 5)])
    many = model.block_arguments(np.zeros((5, 3)), turns)
    assert [numba.typeof(a) for a in one] == [numba.typeof(a) for a in many]
    n_pairs, n_cables = len(model.pairs), len(model.anchors)
    assert one[-2].shape == (1, n_pairs) and one[-1].shape == (1, n_cables)
    assert many[-4].shape == (5, 3) and many[-3].shape == (5, 3, 3)
    interference_kernel()(*many)
    reference = model.check(np.zeros((5, 3)), turns, method="numpy")
    assert np.abs(many[-2] - reference.pair_distance).max() <= EXACT_TOL
    assert (many[-1] == reference.through).all()
    assert many[-1][-1].all() and not many[-1][0].any()  # turned by π: through the bar


def test_rotations_from_quaternions_match_mujoco() -> None:
    import mujoco

    rng = np.random.default_rng(3)
    q = rng.normal(size=(20, 4))
    got = rotations_from_quaternions(q)
    for qi, r in zip(q, got, strict=True):
        expected = np.zeros(9)
        mujoco.mju_quat2Mat(expected, qi / np.linalg.norm(qi))
        assert r == pytest.approx(expected.reshape(3, 3), abs=EXACT_TOL)


def test_workspace_command_maps_the_interference_free_set(tmp_path: Path) -> None:
    from cablesim.workspace.cli import main

    args = ["planar_elastic", "--grid", "5", "--interference", "-o", str(tmp_path)]
    assert main([*args, "--orientation", "0,0,0", "--orientation", "0,0,180"]) == 0
    data = np.load(tmp_path / "planar_elastic_interference.npz")
    free = data["interference_free"]
    assert free.shape == (2, 25) and data["feasible"].shape == (2, 25)
    # level bar: every cable leaves its corner outwards anywhere in the frame; turned by pi:
    # every cable's anchor lies behind the bar (see the turned-platform test above)
    assert free[0].all() and not free[1].any()


@pytest.mark.parametrize("name", ["caspr_cogiro", "wirex_cogiro"])
def test_cogiro_cables_leave_the_platform_outwards(name: str) -> None:
    """CoGiRo's attachments are not the corners of one box: a cable leaves some of them from
    inside the attachments' bounding box. The box trimmed to the attachments' hull finds no cable
    through the platform at home and along the shipped scenario's path; the box alone did (the
    false alarm); and a cable whose anchor lies behind the platform still cuts through it."""
    from dataclasses import replace

    robot = Robot.load(name)
    model = InterferenceModel.from_robot(robot)
    assert model.box_names == ("platform_body",) and len(model.hull_offsets) >= 6
    # the builder's box is the attachments' bounding box: every attachment on or in it
    local = np.einsum("ji,mj->mi", model.box_rotations[0], model.attachments - model.box_centers[0])
    assert np.all(np.abs(local) <= model.box_half[0] + EXACT_TOL)
    # the lspb of scenarios/cogiro_suspended_move.toml, 0 → 20° about z
    s = np.linspace(0.0, 1.0, 21)[:, None]
    positions = np.array([-2.0, -1.5, 1.5]) + s * np.array([4.0, 3.0, 1.5])
    rotations = np.array([_rz(math.radians(20.0) * float(k)) for k in s[:, 0]])
    assert not model.check(positions, rotations).through.any()
    boxed = replace(model, hull_normals=np.zeros((0, 3)), hull_offsets=np.zeros(0))
    assert boxed.check(positions, rotations).through.any()
    # anchor 1 moved behind the platform, on the line from attachment 1 through the box's centre
    anchors = model.anchors.copy()
    attachment = positions[0] + rotations[0] @ model.attachments[0]
    centre = positions[0] + rotations[0] @ model.box_centers[0]
    anchors[0] = centre + 5.0 * (centre - attachment)
    behind = replace(model, anchors=anchors).check(positions[:1], rotations[:1])
    assert behind.through[0, 0] and not behind.through[0, 1:].any()
    numpy = replace(model, anchors=anchors).check(positions[:1], rotations[:1], method="numpy")
    assert (numpy.through == behind.through).all()


# ------------------------------------------------------------------------- swivel pulleys
def _one_swivel_cable(radius: float) -> InterferenceModel:
    """One cable from A = (0.3, 0, 3) over a swivel pulley of ``radius`` (axis +z: the cable runs
    up into A) to B = (0.5, 0, 0) on the side face x = 0.5 of a 1 x 1 x 0.1 m platform box at the
    origin. The straight line from A reaches B from inside the face's plane (x < 0.5), the free
    segment from the exit point C (on the wheel's far side, x ≈ 0.3 + 2 r_p) from outside it."""
    from cablesim.robots.swivel import pulley_frame

    return InterferenceModel(
        cable_names=("cable_1",),
        anchors=np.array([[0.3, 0.0, 3.0]]),
        attachments=np.array([[0.5, 0.0, 0.0]]),
        diameter=np.array([0.01]),
        pairs=np.zeros((0, 2), dtype=int),
        box_centers=np.zeros((1, 3)),
        box_rotations=np.eye(3)[None],
        box_half=np.array([[0.5, 0.5, 0.05]]),
        swivel_rows=np.array([0]),
        swivel_frames=pulley_frame(np.array([0.0, 0.0, 1.0]))[None],
        swivel_radii=np.array([radius]),
    )


def _without_swivels(model: InterferenceModel) -> InterferenceModel:
    """The same cables drawn straight from their anchors A_i."""
    from dataclasses import replace

    return replace(
        model,
        swivel_rows=np.zeros(0, dtype=int),
        swivel_frames=np.zeros((0, 3, 3)),
        swivel_radii=np.zeros(0),
    )


@pytest.mark.parametrize("method", ["numpy", "numba"])
def test_swivel_cables_are_drawn_from_the_exit_point(method: str) -> None:
    """The line from A cuts through the platform, the free segment from C does not (chords by
    :func:`segment_box_chords`, C by :func:`cablesim.robots.swivel.swivel_path`): the model
    follows C; without the swivel (or at r_p → 0, C → A) it follows A."""
    from cablesim.robots.swivel import swivel_path

    model = _one_swivel_cable(0.15)
    pose, rot = np.zeros((1, 3)), np.eye(3)[None]
    a, b = model.anchors[0], model.attachments[0]
    c = swivel_path(a, model.swivel_frames[0], 0.15, b).exit_point
    box = (np.zeros(3), np.eye(3), model.box_half[0])
    assert segment_box_chords(a, b, *box) > 0.01  # [m]: A's line is 5 cm inside the box
    assert segment_box_chords(c, b, *box) == 0.0
    assert not model.check(pose, rot, method=method).through[0, 0]
    straight = _without_swivels(model)
    assert straight.check(pose, rot, method=method).through[0, 0]
    # a small wheel: C within 2 r_p = 2 cm of A, still behind the face's plane -> through
    assert (
        model.check(pose, rot, method=method).through[0, 0]
        != (_one_swivel_cable(0.01).check(pose, rot, method=method).through[0, 0])
    )


def test_swivel_pairs_are_measured_between_free_segments() -> None:
    """CAROCA with pulleys at random poses: each pair's distance is the segment distance of the
    free segments C_i B_i (C by the scalar closed form, one cable at a time); numba equals numpy."""
    from cablesim.robots.swivel import swivel_path

    robot = Robot.load("caspr_caroca_pulleys")
    model = InterferenceModel.from_robot(robot)
    assert list(model.swivel_rows) == list(range(8)) and len(model.pairs) == 28
    rng = np.random.default_rng(9)
    positions = np.array([0.0, 0.0, 1.2]) + rng.uniform(-0.8, 0.8, (200, 3))
    rotations = rotations_from_quaternions(
        np.array([1.0, 0.0, 0.0, 0.0]) + rng.normal(0.0, 0.6, (200, 4))
    )
    fast = model.check(positions, rotations, method="numba")
    reference = model.check(positions, rotations, method="numpy")
    assert np.abs(fast.pair_distance - reference.pair_distance).max() <= EXACT_TOL
    assert (fast.through == reference.through).all()
    assert fast.through.any() and not fast.through.all()  # both outcomes occur
    attach = model.attachment_points(positions, rotations)
    for n in range(0, 200, 20):
        frames, radii = model.swivel_frames, model.swivel_radii
        exits = [
            swivel_path(model.anchors[k], frames[k], radii[k], attach[n, k]).exit_point
            for k in range(8)
        ]
        for q, (i, j) in enumerate(model.pairs):
            expected = segment_distances(exits[i], attach[n, i], exits[j], attach[n, j])
            assert reference.pair_distance[n, q] == pytest.approx(expected, abs=EXACT_TOL)
    # drawn from A instead, the distances differ by up to centimetres: another model
    straight = _without_swivels(model).check(positions, rotations)
    assert np.abs(straight.pair_distance - reference.pair_distance).max() > 1e-3
