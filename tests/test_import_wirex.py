"""The WireX importer: the built robot's structure matrix equals the one computed straight from the
.wcrfx file (parsed here with xml.etree; WireLib's pulley kinematics written out here) at random
wrench-feasible poses (tests/feasible_poses.py), for the shipped robots, for pulley frames turned
away from the world axes and for a planar file; what is out of scope is refused with the element
named (exit 2)."""

from __future__ import annotations

import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np
import pytest
from feasible_poses import feasible_poses, set_pose

from cablesim.robot import Robot
from cablesim.robots.catalogue import CATALOGUE
from cablesim.robots.importer import write_imported
from cablesim.robots.wirex import import_wirex

REPO = Path(__file__).resolve().parent.parent
SOURCES = REPO / "robots" / "sources"
ENTRIES = [e for e in CATALOGUE if e.tool == "wirex"]

# as tests/test_import_caspr.py: both sides assemble W from the same source numbers; MuJoCo's
# tangent point on the wrap cylinder is exact to ~1e-12 m, so |ΔW| ≲ 1e-11. The filed tolerance:
W_TOL = 1e-9
POSES = 5
_AXES = ("a11", "a21", "a31", "a12", "a22", "a32", "a13", "a23", "a33")


def _wirex_chains(path: Path) -> list[dict[str, np.ndarray | float]]:
    """Each chain's base point, base frame (rows × columns), pulley radius and platform point."""
    root = ET.parse(path).getroot()
    out = []
    for chain in root.iter("chain"):
        base, plat = chain.find("base"), chain.find("platform")
        assert base is not None and plat is not None
        a = np.array([float(base.get(k, "nan")) for k in ("x", "y", "z")])
        flat = [float(base.get(k, "nan")) for k in _AXES]  # a_jk: row j, column k
        frame = _orthonormal(np.array(flat).reshape(3, 3).T)
        b = np.array([float(plat.get(k, "nan")) for k in ("x", "y", "z")])
        out.append({"a": a, "frame": frame, "radius": float(base.get("radius", "0")), "b": b})
    return out


def _orthonormal(frame: np.ndarray) -> np.ndarray:
    """The importer's documented reading of a 6-digit base frame: z = the third column
    normalised, x = the first column minus its z part, normalised, y = z × x. (The EXPO files'
    frames are orthonormal to ~1e-6 only; WireLib uses them as written, which moves W by ~1e-8,
    above the tolerance: this reading is part of what is tested.)"""
    z = frame[:, 2] / np.linalg.norm(frame[:, 2])
    x = frame[:, 0] - (frame[:, 0] @ z) * z
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(z, x), z])


def _rot_y(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def _rot_z(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def _exit_point(a: np.ndarray, frame: np.ndarray, rp: float, point_b: np.ndarray) -> np.ndarray:
    """WireLib's pulley kinematics (CKinematics::doInverseKinematicsPulleyEx): b in the base
    frame, γ = atan2(b_y, b_x), l_f, β = acos(l_f/BM) + acos(b_z/BM), and the exit point
    C = A + R_base Rz(γ) ((r_p, 0, 0) + Ry(β) (−r_p, 0, 0))."""
    bi = frame.T @ (point_b - a)
    bxy, bz = np.hypot(bi[0], bi[1]), bi[2]
    bm = np.sqrt((bxy - rp) ** 2 + bz**2)
    lf = np.sqrt(bz**2 + (bxy - rp) ** 2 - rp**2)
    gamma = np.arctan2(bi[1], bi[0])
    beta = np.arccos(lf / bm) + np.arccos(bz / bm)
    return a + frame @ (_rot_z(gamma) @ (np.array([rp, 0, 0]) + _rot_y(beta) @ [-rp, 0, 0]))


def _rotation(quat: np.ndarray) -> np.ndarray:
    w, x, y, z = quat / np.linalg.norm(quat)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def source_structure_matrix(
    chains: list[dict], position: np.ndarray, rot: np.ndarray
) -> np.ndarray:  # type: ignore[type-arg]
    """W = [u_i; b_i × u_i] (6 × m), u_i from B_i towards the pulley's exit point C_i."""
    cols = []
    for c in chains:
        b = rot @ c["b"]
        point_b = position + b
        a = c["a"] if c["radius"] <= 0 else _exit_point(c["a"], c["frame"], c["radius"], point_b)
        u = (a - point_b) / np.linalg.norm(a - point_b)
        cols.append(np.r_[u, np.cross(b, u)])
    return np.array(cols).T


def _check(robot: Robot, chains: list[dict], seed: int) -> None:  # type: ignore[type-arg]
    for pose in feasible_poses(robot, POSES, seed):
        set_pose(robot, pose)
        assert pose.quaternion is not None
        expected = source_structure_matrix(chains, pose.position, _rotation(pose.quaternion))
        np.testing.assert_allclose(robot.structure_matrix(), expected, rtol=0, atol=W_TOL)


@pytest.mark.parametrize("entry", ENTRIES, ids=[e.name for e in ENTRIES])
def test_structure_matrix_matches_the_source(entry) -> None:  # type: ignore[no-untyped-def]
    chains = _wirex_chains(SOURCES / entry.source)
    _check(Robot.load(entry.name), chains, 20261220)


def _turned_frames(tmp_path: Path) -> Path:
    """IPAnema.wcrfx with every base frame tilted 15° and turned about its axis (exact rotation
    matrices written at full precision)."""
    text = (SOURCES / "wirex" / "IPAnema.wcrfx").read_text()
    root = ET.fromstring(text)
    rng = np.random.default_rng(3)
    for chain in root.iter("chain"):
        base = chain.find("base")
        assert base is not None
        tilt = np.deg2rad(15.0) * rng.choice([-1.0, 1.0])
        c, s = np.cos(tilt), np.sin(tilt)
        frame = np.array([[1, 0, 0], [0, c, -s], [0, s, c]]) @ _rot_z(rng.uniform(-np.pi, np.pi))
        for k, key in enumerate(_AXES):
            row, col = k % 3, k // 3
            base.set(key, repr(float(frame[row, col])))
    path = tmp_path / "IPAnema_turned.wcrfx"
    path.write_text(ET.tostring(root, encoding="unicode"))
    return path


def test_turned_pulley_frames_match_the_source(tmp_path: Path) -> None:
    path = _turned_frames(tmp_path)
    chains = _wirex_chains(path)
    assert not np.allclose(chains[0]["frame"], np.eye(3))
    built = write_imported(import_wirex(path, name="turned"), tmp_path / "turned")
    _check(Robot.load(built.robot_file), chains, 11)


def _cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "cablesim.cli", *args],
        capture_output=True,
        text=True,
        cwd=REPO,
        env={"PYTHONPATH": str(REPO), "PATH": "/usr/bin:/bin"},
        timeout=120,
    )


@pytest.mark.parametrize("pattern", ["1T", "2R3T"])
def test_out_of_scope_motion_patterns_exit_2_naming_the_element(
    tmp_path: Path, pattern: str
) -> None:
    path = tmp_path / "crane.wcrfx"
    text = (SOURCES / "wirex" / "IPAnema.wcrfx").read_text()
    path.write_text(text.replace('motionpattern="3R3T"', f'motionpattern="{pattern}"'))
    done = _cli("robot", "import", "wirex", str(path), "-o", str(tmp_path / "out"))
    assert done.returncode == 2, done.stderr
    assert "Traceback" not in done.stderr
    assert f'<robot motionpattern="{pattern}">' in done.stderr
    assert done.stderr.startswith(f"{path}:2: ")


def test_import_writes_description_build_and_readme(tmp_path: Path) -> None:
    out = tmp_path / "ipanema"
    done = _cli(
        "robot", "import", "wirex", str(SOURCES / "wirex" / "IPAnema.wcrfx"), "-o", str(out)
    )
    assert done.returncode == 0, done.stderr
    assert (out / "ipanema.toml").is_file() and (out / "ipanema.xml").is_file()
    readme = (out / "README.md").read_text()
    assert "MIT" in readme and "IPAnema.wcrfx" in readme
    # WireLib's placeholder centre of gravity is named as not imported
    assert "[0.0, 1.0, 0.2]" in readme.split("### Not imported")[1]


#: a small .wcrfx file: the fields the tests set, the rest as WireLib writes them
WCRFX = """<models version="0.31">
  <robot name="{name}" motionpattern="{pattern}">
    <geometry>
{chains}
    </geometry>
    <platform name="platform" mass="{mass}">
      <inertiatensor {inertia} />
      <centerofgravity x="0.0" y="0.0" z="0.0" />
    </platform>
  </robot>
  <cable name="c" minimum_load="5.0" />
  <winch name="w"><cable f_max="{f_max}" /></winch>
</models>
"""


def _wcrfx(path: Path, name: str, pattern: str, chains: str, platform: str, f_max: float) -> Path:
    """Write a small .wcrfx file: ``platform`` is the mass and inertia attributes."""
    mass, inertia = platform.split(" ", 1)
    fields = {"name": name, "pattern": pattern, "chains": chains, "mass": mass}
    path.write_text(WCRFX.format(inertia=inertia, f_max=f_max, **fields))
    return path


def test_a_planar_file_matches_the_source(tmp_path: Path) -> None:
    anchors = [(-1.0, -0.75), (1.0, -0.75), (1.0, 0.75), (-1.0, 0.75)]
    points = [(-0.1, -0.05), (0.1, -0.05), (0.1, 0.05), (-0.1, 0.05)]
    chains = "\n".join(
        f'      <chain id="{i + 1}"><base x="{a[0]}" y="{a[1]}" z="0" radius="0.02" />'
        f'<platform x="{b[0]}" y="{b[1]}" z="0" /></chain>'
        for i, (a, b) in enumerate(zip(anchors, points, strict=True))
    )
    platform = '2.0 Ixx="0.01" Iyy="0.01" Izz="0.02"'
    path = _wcrfx(tmp_path / "bar.wcrfx", "planar bar", "1R2T", chains, platform, 200.0)
    imported = import_wirex(path, home=[0.1, 0.05])
    built = write_imported(imported, tmp_path / "bar")
    assert "pulley radii" in " ".join(imported.not_imported)
    robot = Robot.load(built.robot_file)
    assert robot.task == "planar"
    for pose in feasible_poses(robot, POSES, seed=5):
        set_pose(robot, pose)
        x = pose.position
        c, s = np.cos(x[2]), np.sin(x[2])
        cols = []
        for a, b in zip(anchors, points, strict=True):
            arm = np.array([c * b[0] - s * b[1], s * b[0] + c * b[1]])
            d = np.array(a) - (x[:2] + arm)
            u = d / np.linalg.norm(d)
            cols.append([u[0], u[1], arm[0] * u[1] - arm[1] * u[0]])
        np.testing.assert_allclose(robot.structure_matrix(), np.array(cols).T, rtol=0, atol=W_TOL)


def test_a_point_file_matches_the_source(tmp_path: Path) -> None:
    """A 3T file (a suspended point on four cables over swivel pulleys): W = [u_i] (3 × m), u_i
    from the point towards WireLib's pulley exit point, at a few points under the anchors."""
    anchors = [(-2.0, 1.5, 2.0), (2.0, 1.5, 2.0), (2.0, -1.5, 2.0), (-2.0, -1.5, 2.0)]
    # the pulley frames: turned 30° about z (a11 … a33 of Rz(30°), rows × columns)
    rot = _rot_z(np.pi / 6)
    frame = " ".join(f'a{j + 1}{k + 1}="{float(rot[j, k])!r}"' for j in range(3) for k in range(3))
    chains = "\n".join(
        f'      <chain id="{i + 1}"><base x="{a[0]}" y="{a[1]}" z="{a[2]}" {frame} '
        'radius="0.05" /><platform x="0" y="0" z="0" /></chain>'
        for i, a in enumerate(anchors)
    )
    path = _wcrfx(tmp_path / "camera.wcrfx", "field camera", "3T", chains, '5.0 Ixx="0.05"', 500.0)
    # the file has no home; the default (the anchors' box centre) is in the anchors' plane
    built = write_imported(import_wirex(path, home=[0.0, 0.0, 1.0]), tmp_path / "camera")
    robot = Robot.load(built.robot_file)
    assert robot.task == "spatial_translational"
    assert float(robot.model.body("platform").mass[0]) == 5.0
    parsed = _wirex_chains(path)
    for x in ([0.0, 0.0, 1.0], [0.3, -0.2, 0.8], [-0.9, 0.6, 1.4], [1.2, 0.9, 0.4]):
        point = np.array(x)
        robot.set_task_state(point)
        expected = source_structure_matrix(parsed, point, np.eye(3))[:3]
        np.testing.assert_allclose(robot.structure_matrix(), expected, rtol=0, atol=W_TOL)
