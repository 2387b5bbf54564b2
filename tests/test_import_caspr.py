"""The CASPR importer: the built robot's structure matrix equals the one computed straight from
CASPR's XML (parsed here with xml.etree, no importer or builder code) at random wrench-feasible
poses (tests/feasible_poses.py), and what is out of scope is refused with the element named
(exit 2)."""

from __future__ import annotations

import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import mujoco
import numpy as np
import pytest
from feasible_poses import feasible_poses, set_pose

from cablesim.robot import Robot
from cablesim.robots.catalogue import CATALOGUE

REPO = Path(__file__).resolve().parent.parent
SOURCES = REPO / "robots" / "sources"
ENTRIES = [e for e in CATALOGUE if e.tool == "caspr"]

# W is assembled from unit vectors and lever arms of the same source numbers on both sides; the
# builder's side goes through MuJoCo's tendon Jacobian (double precision, ~1e-15 relative) and,
# for the planar robot, the inverse kinematics of set_task_state (converged to 1e-14 m); over a
# swivel pulley MuJoCo's tangent point on the wrap cylinder is exact to ~1e-12 m (a quadratic in
# closed form), so |ΔW| ≲ 1e-11 on cables ≥ 1 m. 1e-9 is the filed tolerance.
W_TOL = 1e-9
POSES = 5


def _floats(text: str | None) -> np.ndarray:
    assert text is not None
    return np.array([float(v) for v in text.split()])


def _caspr_cables(folder: Path, cable_set: str | None) -> list[dict[str, object]]:
    """Each cable's frame point (or rotating pulley) and platform point from CASPR's XML."""
    bodies = ET.parse(next(folder.glob("*_bodies.xml"))).getroot()
    links = bodies.findall("links/link_rigid")
    assert len(links) == 1
    com = _floats(links[0].findtext("physical/com_location"))
    root = ET.parse(next(folder.glob("*_cables.xml"))).getroot()
    wanted = cable_set or root.get("default_cable_set")
    cset = next(s for s in root.findall("cable_set") if s.get("id") == wanted)
    out: list[dict[str, object]] = []
    for cable in cset:
        entry: dict[str, object] = {}
        attachments = cable.find("attachments")
        assert attachments is not None
        for att in attachments:
            if att.tag == "base_rotating_pulley":
                entry["pulley"] = (
                    _floats(att.findtext("fixed_location")),
                    _floats(att.findtext("cable_entry_vector")),
                    float(att.findtext("pulley_radius") or "nan"),
                )
            elif int(att.findtext("link") or "-1") == 0:
                entry["anchor"] = _floats(att.findtext("location"))
            else:
                loc = _floats(att.findtext("location"))
                ref = cable.get("attachment_reference")
                entry["attachment"] = loc + com if ref == "com" else loc
        out.append(entry)
    return out


def _rotation(quat: np.ndarray) -> np.ndarray:
    w, x, y, z = quat / np.linalg.norm(quat)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def _pulley_exit(r_f: np.ndarray, v_f: np.ndarray, r_b: np.ndarray, radius: float) -> np.ndarray:
    """Where the cable leaves a base rotating pulley (the geometry of CASPR's
    BaseRotatingPulleyAttachment: the wheel turns about the entry vector through the fixed point,
    its centre in the plane of the entry vector and B, the cable tangent to it towards B)."""
    n = np.cross(v_f, r_b - r_f)
    n_hat = n / np.linalg.norm(n)
    v_fc = np.cross(n, v_f)
    r_c = r_f + radius * v_fc / np.linalg.norm(v_fc)
    d = r_b - r_c
    rho = radius / np.linalg.norm(d)
    return r_c + rho**2 * d - rho * np.sqrt(1 - rho**2) * np.cross(n_hat, d)


def source_structure_matrix(
    cables: list[dict[str, object]], position: np.ndarray, rot: np.ndarray, motion: str
) -> np.ndarray:
    """W = [u_i; b_i × u_i] (n × m): u_i the unit vector from the platform point B_i to the frame
    point (a pulley's exit point), b_i = R B_i^local; planar robots keep (u_x, u_y, (b × u)_z)."""
    cols = []
    for c in cables:
        b = rot @ np.asarray(c["attachment"])
        point_b = np.asarray(position) + b
        if "pulley" in c:
            r_f, v_f, radius = c["pulley"]  # type: ignore[misc]
            a = _pulley_exit(r_f, v_f, point_b, radius)
        else:
            a = np.asarray(c["anchor"])
        u = (a - point_b) / np.linalg.norm(a - point_b)
        m = np.cross(b, u)
        cols.append({"3R3T": np.r_[u, m], "3T": u, "1R2T": np.r_[u[:2], m[2]], "2T": u[:2]}[motion])
    return np.array(cols).T


@pytest.mark.parametrize("entry", ENTRIES, ids=[e.name for e in ENTRIES])
def test_structure_matrix_matches_the_source(entry) -> None:  # type: ignore[no-untyped-def]
    cables = _caspr_cables(SOURCES / entry.source, entry.cable_set)
    robot = Robot.load(entry.name)
    motion = {"spatial": "3R3T", "planar": "1R2T", "planar_translational": "2T"}[robot.task]
    for pose in feasible_poses(robot, POSES, seed=20261220):
        set_pose(robot, pose)
        x = pose.position
        if motion == "3R3T":
            assert pose.quaternion is not None
            rot = _rotation(pose.quaternion)
        else:
            phi = x[2] if motion == "1R2T" else 0.0
            rot = _rotation(np.array([np.cos(phi / 2), 0.0, 0.0, np.sin(phi / 2)]))
        expected = source_structure_matrix(
            cables, np.r_[x[:2], 0.0] if motion != "3R3T" else x, rot, motion
        )
        np.testing.assert_allclose(robot.structure_matrix(), expected, rtol=0, atol=W_TOL)


def test_the_pulley_geometry_is_exercised() -> None:
    # the rotating-pulley cable set really wraps: its W differs from straight cables to the
    # fixed points by far more than the tolerance
    entry = next(e for e in ENTRIES if e.cable_set == "with_rotating_pulleys")
    cables = _caspr_cables(SOURCES / entry.source, entry.cable_set)
    straight = [{"anchor": c["pulley"][0], "attachment": c["attachment"]} for c in cables]  # type: ignore[index]
    x, rot = np.array([0.1, -0.2, 1.1]), np.eye(3)
    gap = np.abs(
        source_structure_matrix(cables, x, rot, "3R3T")
        - source_structure_matrix(straight, x, rot, "3R3T")
    ).max()
    assert gap > 1e3 * W_TOL


def _cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "cablesim.cli", *args],
        capture_output=True,
        text=True,
        cwd=REPO,
        env={"PYTHONPATH": str(REPO), "PATH": "/usr/bin:/bin"},
        timeout=120,
    )


def _copy_model(tmp_path: Path, name: str) -> Path:
    dst = tmp_path / name
    shutil.copytree(SOURCES / "caspr" / name, dst)
    return dst


@pytest.mark.parametrize(
    ("target", "old", "new", "element"),
    [
        # a variable-stiffness cable model
        ("cables", "cable_ideal", "cable_vsd_flexure_linear_spring", "<cable_vsd_flexure_linear"),
        # a second link: a multi-link (MCDM) body
        ("bodies", "</links>", '<link_rigid num="2" name="arm"/></links>', "<link_rigid>"),
        # a spherical joint (rotations alone): no motion pattern has them
        ("bodies", '"SPATIAL_EULER_XYZ"', '"S_EULER_XYZ"', 'joint type="S_EULER_XYZ"'),
    ],
)
def test_out_of_scope_elements_exit_2_naming_them(
    tmp_path: Path, target: str, old: str, new: str, element: str
) -> None:
    folder = _copy_model(tmp_path, "IPAnema_1")
    path = folder / f"IPAnema_1_{target}.xml"
    assert old in path.read_text()
    path.write_text(path.read_text().replace(old, new))
    done = _cli("robot", "import", "caspr", str(folder), "-o", str(tmp_path / "out"))
    assert done.returncode == 2, done.stderr
    assert "Traceback" not in done.stderr
    assert element in done.stderr
    # FILE:LINE: element: why
    line = done.stderr.strip().splitlines()[0]
    file, lineno, rest = line.split(":", 2)
    assert file == str(path) and int(lineno) >= 1 and rest.strip()


def test_the_vsd_source_itself_is_refused(tmp_path: Path) -> None:
    done = _cli(
        "robot", "import", "caspr", str(SOURCES / "caspr" / "2_DoF_VSD"), "-o", str(tmp_path / "o")
    )
    assert done.returncode == 2
    assert "<cable_vsd_torsion_spring>" in done.stderr and "2_DoF_VSD_cables.xml:5:" in done.stderr


def test_import_writes_description_build_and_readme(tmp_path: Path) -> None:
    out = tmp_path / "ipanema"
    done = _cli("robot", "import", "caspr", str(SOURCES / "caspr" / "IPAnema_1"), "-o", str(out))
    assert done.returncode == 0, done.stderr
    desc = out / "ipanema_1.toml"
    assert desc.is_file() and (out / "ipanema_1.xml").is_file() and (out / "scene.xml").is_file()
    readme = (out / "README.md").read_text()
    assert "BSD-3-Clause" in readme and "IPAnema_1_cables.xml" in readme
    assert "### Not imported" in readme and "IROS_CASPR_2016" in readme
    # the description file rebuilds on its own
    rebuilt = _cli("robot", "build", str(desc), "-o", str(tmp_path / "again"))
    assert rebuilt.returncode == 0, rebuilt.stderr
    model = mujoco.MjModel.from_xml_path(str(tmp_path / "again" / "ipanema_1.xml"))
    assert model.ntendon == 8


def test_com_referenced_attachments_and_joint_referenced_inertia(tmp_path: Path) -> None:
    from cablesim.robots.caspr import import_caspr
    from cablesim.robots.importer import write_imported

    folder = _copy_model(tmp_path, "IPAnema_1")
    bodies = folder / "IPAnema_1_bodies.xml"
    com = np.array([0.01, -0.02, 0.03])
    text = bodies.read_text().replace(
        "<com_location>0.0 0.0 0.0</com_location>",
        f"<com_location>{' '.join(map(str, com))}</com_location>",
    )
    bodies.write_text(text.replace('<inertia ref="com">', '<inertia ref="joint">'))
    cables = folder / "IPAnema_1_cables.xml"
    cables.write_text(cables.read_text().replace('"joint"', '"com"'))
    built = write_imported(import_caspr(folder), tmp_path / "out")
    robot = Robot.load(built.robot_file)
    # the platform points are the locations plus the centre of mass
    parsed = _caspr_cables(folder, None)
    assert np.allclose(parsed[0]["attachment"], np.array([-0.06, 0.06, 0.0]) + com)  # type: ignore[arg-type]
    x, quat = np.array([0.1, 0.05, 1.05]), np.array([0.99, 0.05, -0.03, 0.02])
    quat /= np.linalg.norm(quat)
    robot.set_task_state(x, orientation=quat)
    expected = source_structure_matrix(parsed, x, _rotation(quat), "3R3T")
    np.testing.assert_allclose(robot.structure_matrix(), expected, rtol=0, atol=W_TOL)
    # the inertia about the joint frame, moved to the centre of mass (parallel axes)
    body = robot.model.body("platform")
    mass = float(body.mass[0])
    frame = np.zeros(9)
    mujoco.mju_quat2Mat(frame, body.iquat)
    rot = frame.reshape(3, 3)
    about_com = rot @ np.diag(body.inertia) @ rot.T
    about_joint = about_com + mass * (com @ com * np.eye(3) - np.outer(com, com))
    np.testing.assert_allclose(about_joint, 14.0 * np.eye(3), rtol=0, atol=1e-12)
    np.testing.assert_allclose(body.ipos, com, rtol=0, atol=1e-15)


def test_bad_arguments_exit_2_without_a_traceback(tmp_path: Path) -> None:
    folder = str(SOURCES / "caspr" / "CAROCA")
    unknown_set = _cli(
        "robot", "import", "caspr", folder, "--cable-set", "nope", "-o", str(tmp_path)
    )
    assert unknown_set.returncode == 2
    assert "CAROCA_cables.xml:4: cable_set: no cable set 'nope'" in unknown_set.stderr
    assert "'with_rotating_pulleys'" in unknown_set.stderr  # the choices are listed
    missing = _cli("robot", "import", "caspr", str(tmp_path / "none"), "-o", str(tmp_path))
    assert missing.returncode == 2 and "no such file or folder" in missing.stderr
    for done in (unknown_set, missing):
        assert "Traceback" not in done.stderr


POINT_BODIES = """<?xml version="1.0" encoding="utf-8"?>
<bodies_system>
  <links>
    <link_rigid num="1" name="camera pod">
      <joint type="T_XYZ" q_initial="0.2 -0.1 0.8"/>
      <physical>
        <mass>3.0</mass>
        <com_location>0.0 0.0 0.0</com_location>
        <end_location>0.0 0.0 0.0</end_location>
        <inertia ref="com"><Ixx>0</Ixx><Iyy>0</Iyy><Izz>0</Izz></inertia>
      </physical>
      <parent><num>0</num><location>0.0 0.0 0.0</location></parent>
    </link_rigid>
  </links>
</bodies_system>
"""
POINT_CABLE = """    <cable_ideal name="cable {i}" attachment_reference="joint">
      <properties><force_min>5.0</force_min><force_max>400.0</force_max></properties>
      <attachments>
        <attachment><link>0</link><location>{a}</location></attachment>
        <attachment><link>1</link><location>0.0 0.0 0.0</location></attachment>
      </attachments>
    </cable_ideal>"""


def test_a_point_model_imports_as_3t(tmp_path: Path) -> None:
    """A T_XYZ (CASPR's TranslationalXYZ) point on four cables from high anchors: a 3T robot
    whose W = [u_i] (3 × m) equals the source's at a few points, with the source's mass; the
    zero inertia is replaced (it does not act on a point)."""
    from cablesim.robots.caspr import import_caspr
    from cablesim.robots.importer import write_imported

    folder = tmp_path / "Camera_pod"
    folder.mkdir()
    anchors = ["-2.0 1.5 2.0", "2.0 1.5 2.0", "2.0 -1.5 2.0", "-2.0 -1.5 2.0"]
    (folder / "Camera_pod_bodies.xml").write_text(POINT_BODIES)
    cables = "\n".join(POINT_CABLE.format(i=i + 1, a=a) for i, a in enumerate(anchors))
    (folder / "Camera_pod_cables.xml").write_text(
        '<cables default_cable_set="basic">\n  <cable_set id="basic">\n'
        f"{cables}\n  </cable_set>\n</cables>\n"
    )
    imported = import_caspr(folder)
    assert imported.mapping["motion"] == "3T"
    assert imported.mapping["home"] == {"position": [0.2, -0.1, 0.8]}
    assert any("inertia 2/5" in c for c in imported.choices)
    built = write_imported(imported, tmp_path / "out")
    robot = Robot.load(built.robot_file)
    assert robot.task == "spatial_translational"
    assert float(robot.model.body("platform").mass[0]) == 3.0
    parsed = _caspr_cables(folder, None)
    for x in ([0.2, -0.1, 0.8], [0.0, 0.0, 1.2], [-1.1, 0.7, 0.5], [1.5, -1.0, 1.6]):
        point = np.array(x)
        robot.set_task_state(point)
        expected = source_structure_matrix(parsed, point, np.eye(3), "3T")
        np.testing.assert_allclose(robot.structure_matrix(), expected, rtol=0, atol=W_TOL)
