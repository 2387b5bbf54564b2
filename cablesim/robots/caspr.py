"""Import a CASPR single-link model (``<Name>_bodies.xml`` + ``<Name>_cables.xml``).

CASPR (darwinlau/CASPR, BSD-3-Clause) describes a robot by its bodies (``<link_rigid>`` with a
``<joint type=...>``, mass, centre of mass and inertia) and its cables (``<cable_set>`` of
``<cable_ideal>`` / ``<cable_linear_spring>``, each with force limits and two attachments: link 0,
the frame, and link 1, the platform; or a ``<base_rotating_pulley>`` on the frame).

Mapping (CASPR → description):

- joint ``SPATIAL_EULER_XYZ`` or ``SPATIAL_QUATERNION`` (q = [x, y, z, e0, e1, e2, e3], e0 the
  scalar part) → ``3R3T``; ``T_XYZ`` (q = [x, y, z], CASPR's ``TranslationalXYZ``) → ``3T``;
  ``PLANAR_XY`` → ``1R2T`` (x, y, θ); ``P_XY`` / ``PRISMATIC_XY`` → ``2T``;
- ``q_initial`` → the home pose (Euler XYZ: R = Rx(a) Ry(b) Rz(c), CASPR's ``SpatialEulerXYZ``);
- ``<mass>``, ``<com_location>``, ``<inertia ref="com">`` → ``[platform]`` (an inertia given with
  ``ref="joint"`` is moved to the centre of mass);
- ``<cable_ideal>`` → a rigid cable, force drive (ctrl = tension); ``<cable_linear_spring>`` with
  ``<K>`` → an elastic cable on a winch (CASPR has no winch: a nominal one, named in the README);
- ``<force_min>``, ``<force_max>`` → ``t_min``, ``t_max``;
- ``attachment_reference="joint"`` / ``"com"``: the platform location is relative to the joint
  frame (the platform origin) / to the centre of mass;
- ``<base_rotating_pulley>`` (``fixed_location``, ``pulley_radius``, ``cable_entry_vector``) → a
  swivel pulley: anchor, radius and axis (CASPR's ``BaseRotatingPulleyAttachment``: the cable
  enters at the fixed point along the entry vector, the pulley turns about it).

CASPR's gravity is −z (9.81 m/s²); for ``PLANAR_XY`` robots it is normal to the plane and does
not act on them. Where the source gives a zero moment of inertia that the pattern uses (Izz of a
planar platform, any of a ``3T`` point), the platform gets a 0.1 m sphere's inertia (it does not
act on a platform that does not turn). Out of scope, with an error naming the element: more than
one link (CASPR's multi-link models), other joint types (rotations alone, one-axis and
other-plane joints: no cablesim motion pattern has their degrees of freedom), other cable models
(variable-stiffness ``cable_vsd_*``, passive springs), cables routed over more than two
attachments, other attachment kinds.
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Any

from cablesim.robots.importer import ImportedRobot, LocatedXml, parse_xml, snake_name

__all__ = ["CASPR_LICENCE", "find_model_files", "import_caspr"]

CASPR_LICENCE = (
    "BSD-3-Clause, Copyright (c) 2017, Darwin Lau (CASPR, https://github.com/darwinlau/CASPR, "
    "data/model_config/models/SCDM; the licence text is robots/sources/caspr/LICENSE)"
)
_JOINTS = {
    "SPATIAL_EULER_XYZ": "3R3T",
    "SPATIAL_QUATERNION": "3R3T",
    "T_XYZ": "3T",
    "PLANAR_XY": "1R2T",
    "P_XY": "2T",
    "PRISMATIC_XY": "2T",
}
_CABLES = {"cable_ideal": "rigid", "cable_linear_spring": "elastic"}
#: the winch of an elastic (cable_linear_spring) robot: CASPR has none; a light drum
_NOMINAL_WINCH = {"type": "winch", "radius": 0.02, "inertia": 1e-4, "friction": 1e-3}
_GRAVITY = 9.81


def find_model_files(path: str | os.PathLike[str]) -> tuple[Path, Path]:
    """(bodies file, cables file) of a CASPR model folder (or of either of its files).

    Raises:
        FileNotFoundError: with what is missing.
    """
    p = Path(path)
    if not p.exists():
        raise FileNotFoundError("no such file or folder")
    folder = p if p.is_dir() else p.parent
    bodies = sorted(folder.glob("*_bodies.xml"))
    if not bodies:
        raise FileNotFoundError(f"{folder}: no <Name>_bodies.xml (a CASPR model folder has one)")
    stem = bodies[0].name[: -len("_bodies.xml")]
    cables = folder / f"{stem}_cables.xml"
    if not cables.is_file():
        raise FileNotFoundError(f"{folder}: {stem}_bodies.xml has no {stem}_cables.xml beside it")
    return bodies[0], cables


def _rot_xyz(a: float, b: float, c: float) -> list[list[float]]:
    ca, sa, cb, sb, cc, sc = (
        math.cos(a),
        math.sin(a),
        math.cos(b),
        math.sin(b),
        math.cos(c),
        (math.sin(c)),
    )
    rx: list[list[float]] = [[1.0, 0.0, 0.0], [0.0, ca, -sa], [0.0, sa, ca]]
    ry: list[list[float]] = [[cb, 0.0, sb], [0.0, 1.0, 0.0], [-sb, 0.0, cb]]
    rz: list[list[float]] = [[cc, -sc, 0.0], [sc, cc, 0.0], [0.0, 0.0, 1.0]]

    def mul(p: list[list[float]], q: list[list[float]]) -> list[list[float]]:
        return [[sum(p[i][k] * q[k][j] for k in range(3)) for j in range(3)] for i in range(3)]

    return mul(mul(rx, ry), rz)


def _quat_of_rot(r: list[list[float]]) -> list[float]:
    import mujoco
    import numpy as np

    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, np.array(r, dtype=float).reshape(9))
    return [float(v) for v in q]


def import_caspr(
    path: str | os.PathLike[str],
    cable_set: str | None = None,
    name: str | None = None,
) -> ImportedRobot:
    """Read a CASPR single-link model into an :class:`ImportedRobot`.

    Args:
        path: the model folder (``<Name>_bodies.xml``, ``<Name>_cables.xml``) or either file.
        cable_set: the ``<cable_set id>`` to import (default: the file's ``default_cable_set``).
        name: the robot's name (default: ``<Name>`` in snake_case).

    Raises:
        RobotImportError: an element out of scope or malformed, as ``FILE:LINE: <element>: why``.
        FileNotFoundError: the folder lacks one of the two files.
    """
    bodies_file, cables_file = find_model_files(path)
    bodies = parse_xml(bodies_file)
    cables = parse_xml(cables_file)
    stem = bodies_file.name[: -len("_bodies.xml")]
    choices: list[str] = []
    not_imported: list[str] = []

    # ------------------------------------------------------------------ bodies
    links = bodies.root.find("links")
    if links is None:
        raise bodies.error(bodies.root, "missing <links>")
    rigid = list(links)
    for el in rigid:
        if el.tag != "link_rigid":
            raise bodies.error(el, "only <link_rigid> bodies are imported")
    if len(rigid) != 1:
        where = rigid[1] if len(rigid) > 1 else links
        raise bodies.error(
            where,
            f"{len(rigid)} links: only single-link (SCDM) robots are imported; multi-link "
            "(MCDM/HCDM) bodies are out of scope",
        )
    link = rigid[0]
    joint = link.find("joint")
    if joint is None:
        raise bodies.error(link, "missing <joint>")
    jtype = joint.get("type", "")
    if jtype not in _JOINTS:
        raise bodies.error(
            joint,
            f"joint type {jtype!r} is out of scope (no cablesim motion pattern has its degrees "
            f"of freedom); imported: {', '.join(_JOINTS)}",
            f'<joint type="{jtype}">',
        )
    motion = _JOINTS[jtype]
    planar = motion in ("1R2T", "2T")
    physical = link.find("physical")
    if physical is None:
        raise bodies.error(link, "missing <physical>")
    mass = bodies.floats(physical, "mass", 1)[0]
    com = bodies.floats(physical, "com_location", 3)
    inertia_el = physical.find("inertia")
    if inertia_el is None:
        raise bodies.error(physical, "missing <inertia>")
    moments = {k: bodies.floats(inertia_el, k, 1)[0] for k in ("Ixx", "Iyy", "Izz")}
    products = {
        k: (bodies.floats(inertia_el, k, 1)[0] if inertia_el.find(k) is not None else 0.0)
        for k in ("Ixy", "Ixz", "Iyz")
    }
    inertia = [
        [moments["Ixx"], products["Ixy"], products["Ixz"]],
        [products["Ixy"], moments["Iyy"], products["Iyz"]],
        [products["Ixz"], products["Iyz"], moments["Izz"]],
    ]
    ref = inertia_el.get("ref", "com")
    if ref == "joint":
        # parallel axes: I_joint = I_com + m (|c|² E − c cᵀ)
        c2 = sum(v * v for v in com)
        for i in range(3):
            for j in range(3):
                inertia[i][j] -= mass * ((c2 if i == j else 0.0) - com[i] * com[j])
        choices.append("the inertia given about the joint frame is moved to the centre of mass")
    elif ref != "com":
        raise bodies.error(inertia_el, f"ref {ref!r}: expected 'com' or 'joint'", "<inertia ref>")
    q0_text = joint.get("q_initial")
    if q0_text is None:
        raise bodies.error(joint, "missing q_initial (the home pose)", "<joint q_initial>")
    q0 = bodies.numbers(joint, q0_text, "<joint q_initial>")
    want = {"3R3T": 6, "3T": 3, "1R2T": 3, "2T": 2}[motion]
    if jtype == "SPATIAL_QUATERNION":
        want = 7
    if len(q0) != want:
        raise bodies.error(joint, f"expected {want} values, got {len(q0)}", "<joint q_initial>")
    home: dict[str, Any]
    if jtype == "SPATIAL_QUATERNION":
        home = {"position": q0[:3], "orientation": q0[3:7]}
    elif motion == "3R3T":
        home = {"position": q0[:3], "orientation": _quat_of_rot(_rot_xyz(*q0[3:6]))}
    elif motion == "1R2T":
        home = {"position": q0[:2], "orientation": q0[2]}
    elif motion == "3T":
        home = {"position": q0[:3]}
    else:
        home = {"position": q0[:2]}
    # the moments that act: Izz in the plane, none on a 3T point (it does not turn either); where
    # one the pattern uses (every one for 3T) is zero, the default (a 0.1 m sphere's) fills in
    used = (2,) if planar else (0, 1, 2) if motion == "3T" else ()
    if any(inertia[k][k] <= 0 for k in used):
        inertia = [[0.004 * mass, 0.0, 0.0], [0.0, 0.004 * mass, 0.0], [0.0, 0.0, 0.004 * mass]]
        choices.append(
            "inertia 2/5·m·(0.1 m)² about every axis (the source gives zero; it does not act "
            "on a platform that does not rotate)"
        )
    elif planar and (inertia[0][0] <= 0 or inertia[1][1] <= 0):
        # CASPR's planar models often give zero Ixx, Iyy
        half = 0.5 * inertia[2][2]
        inertia = [[half, 0.0, 0.0], [0.0, half, 0.0], [0.0, 0.0, inertia[2][2]]]
        choices.append(
            "out-of-plane moments Ixx = Iyy = Izz/2 (the source gives zero; they do not act on "
            "a planar platform)"
        )
    if planar and any(abs(v) > 0 for v in com[2:]):
        raise bodies.error(physical, "a planar robot's centre of mass must have z = 0")
    for tag in ("q_min", "q_max"):
        if joint.get(tag) is not None:
            not_imported.append(f"joint limits {tag} = {joint.get(tag)} (the workspace box)")
    not_imported.append(
        "<end_location>, display_range, view_angle and the operational spaces and trajectories "
        "files"
    )

    # ------------------------------------------------------------------ cables
    root = cables.root
    chosen = cable_set or root.get("default_cable_set")
    sets = root.findall("cable_set")
    match = [s for s in sets if s.get("id") == chosen]
    if not match:
        ids = ", ".join(repr(s.get("id")) for s in sets)
        raise cables.error(root, f"no cable set {chosen!r}; the file has {ids}", "cable_set")
    cset = match[0]
    for other in sets:
        if other is not cset:
            not_imported.append(f"cable set {other.get('id')!r} (imported: {chosen!r})")
    entries = []
    models = set()
    for cable in cset:
        if cable.tag not in _CABLES:
            raise cables.error(
                cable,
                f"cable model <{cable.tag}> is out of scope (variable-stiffness and passive "
                f"cables are not imported); imported: {', '.join(f'<{t}>' for t in _CABLES)}",
            )
        models.add(_CABLES[cable.tag])
        entries.append(_cable(cables, cable, com, planar))
    if len(models) > 1:
        raise cables.error(cset, "mixes cable models: one drive moves every cable", "cable_set")
    if not entries:
        raise cables.error(cset, "has no cables", "cable_set")
    model = models.pop()
    mapping: dict[str, Any] = {
        "name": name or snake_name(stem),
        "description": f"{stem.replace('_', ' ')} (imported from CASPR, cable set {chosen!r}).",
        "motion": motion,
        "gravity": [0.0, 0.0, -_GRAVITY],
        "platform": {"mass": mass, "com": com[:2] if planar else com, "inertia": inertia},
        "cables": {"model": model},
        "drive": {"type": "force"},
        "cable": entries,
        "home": home,
        "visual": {"platform": "box"},
    }
    if model == "elastic":
        mapping["drive"] = dict(_NOMINAL_WINCH)
        choices.append(
            f"the winch of the elastic cables (CASPR has none): drum radius "
            f"{_NOMINAL_WINCH['radius']} m, inertia {_NOMINAL_WINCH['inertia']} kg·m², friction "
            f"{_NOMINAL_WINCH['friction']} N·m·s"
        )
    else:
        choices.append("force-controlled drives (CASPR's ideal cables: ctrl = cable tension)")
    choices.append(f"gravity −z, {_GRAVITY} m/s² (CASPR's)")
    if planar:
        choices.append("the robot moves in the x-y plane; gravity is normal to it")
    return ImportedRobot(
        mapping=mapping,
        tool="CASPR",
        sources=[bodies_file, cables_file],
        licence=CASPR_LICENCE,
        citation=_citation(bodies_file.parent),
        choices=choices,
        not_imported=not_imported,
    )


def _cable(doc: LocatedXml, cable: Any, com: list[float], planar: bool) -> dict[str, Any]:
    props = cable.find("properties")
    if props is None:
        raise doc.error(cable, "missing <properties>")
    out: dict[str, Any] = {}
    lo = doc.floats(props, "force_min", 1)[0]
    hi = doc.floats(props, "force_max", 1)[0]
    if cable.tag == "cable_linear_spring":
        out["stiffness"] = doc.floats(props, "K", 1)[0]
    ref = cable.get("attachment_reference", "joint")
    if ref not in ("joint", "com"):
        raise doc.error(cable, f"{ref!r}: expected 'joint' or 'com'", "attachment_reference")
    attachments = cable.find("attachments")
    if attachments is None:
        raise doc.error(cable, "missing <attachments>")
    points = list(attachments)
    if len(points) != 2:
        raise doc.error(
            attachments,
            f"{len(points)} attachments: only cables from the frame to the platform (two "
            "attachments) are imported",
        )
    anchor: list[float] | None = None
    attach: list[float] | None = None
    pulley: dict[str, Any] | None = None
    for p in points:
        if p.tag == "base_rotating_pulley":
            anchor = doc.floats(p, "fixed_location", 3)
            axis = doc.floats(p, "cable_entry_vector", 3)
            pulley = {"radius": doc.floats(p, "pulley_radius", 1)[0], "axis": axis}
            continue
        if p.tag != "attachment":
            raise doc.error(
                p, "attachment kind out of scope; imported: <attachment>, <base_rotating_pulley>"
            )
        link = int(doc.floats(p, "link", 1)[0])
        loc = doc.floats(p, "location", 3)
        if link == 0:
            anchor = loc
        elif link == 1:
            attach = [loc[k] + (com[k] if ref == "com" else 0.0) for k in range(3)]
        else:
            raise doc.error(p, f"link {link}: expected 0 (frame) or 1 (platform)", "<link>")
    if anchor is None or attach is None:
        raise doc.error(attachments, "needs one attachment on link 0 and one on link 1")
    if planar:
        for vec, label in ((anchor, "frame"), (attach, "platform")):
            if abs(vec[2]) > 0:
                raise doc.error(attachments, f"a planar robot's {label} point must have z = 0")
        if pulley is not None:
            raise doc.error(attachments, "rotating pulleys need a spatial robot")
        anchor, attach = anchor[:2], attach[:2]
    out = {"anchor": anchor, "attachment": attach, **out, "t_min": lo, "t_max": hi}
    if pulley is not None:
        out["pulley"] = pulley
    return out


def _citation(folder: Path) -> str:
    readme = folder / "README.txt"
    if not readme.is_file():
        return ""
    lines = [ln.strip() for ln in readme.read_text(errors="replace").splitlines() if ln.strip()]
    body = [ln for ln in lines if not ln.lower().startswith("please cite")]
    return ("please cite " + " ".join(body)) if body else ""
