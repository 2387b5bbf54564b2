"""Import a WireX robot file (``.wcrfx``, the WireLib XML model, WireX is MIT-licensed).

A ``.wcrfx`` file holds one ``<robot motionpattern=...>`` whose ``<geometry>`` lists a
``<chain>`` per cable: ``<base x y z a11 … a33 radius>`` (the frame point A_i, the pulley frame's
rotation matrix, a_jk = row j, column k, and the pulley radius) and ``<platform x y z>`` (the
platform point B_i); then ``<platform mass>`` with ``<inertiatensor>`` and ``<centerofgravity>``,
optionally an ``<application min_cable_load max_cable_load>``, a ``<cable>`` and a ``<winch>``
(``<cable f_max>``, ``<motor inertia gear_ratio>``, ``<drum r_drum>``).

Mapping (WireX → description):

- ``motionpattern`` ``3R3T`` / ``3T`` / ``1R2T`` / ``2T`` → the same pattern (planar: the x-y
  plane; ``3T``: a point on three slides, its platform points kept as given);
- ``<base>`` x, y, z → anchor A_i; ``<platform>`` x, y, z → attachment B_i;
- ``<base radius>`` > 0 with a11 … a33 → a swivel pulley of radius r_p whose ``axis`` is the
  matrix's third column and ``reference`` its first (WireLib's ``doInverseKinematicsPulleyEx``:
  b = R_baseᵀ (B − A), γ = atan2(b_y, b_x), C = A + R_base Rz(γ)(r_p e_x + Ry(β)(−r_p e_x)),
  the closed form of :mod:`cablesim.robots.swivel`); the columns are orthonormalised (the file
  keeps 6 digits);
- ``<platform mass>``, ``<inertiatensor>``, ``<centerofgravity>`` → ``[platform]``;
- the winch's ``<cable f_max>`` and the cable's ``minimum_load`` → ``t_max``, ``t_min``; without
  them the ``<application>``'s ``min_cable_load`` / ``max_cable_load``;
- ``<drum r_drum>``, ``<motor gear_ratio inertia>`` → a winch drive (drum radius, gear ratio, the
  motor's inertia reflected to the drum, G² J_m) with slack-capable cables.

Without a ``<winch>`` the cables are force-controlled. WireLib's reader ignores the ``<platform>``
block; its writer fills it with its constructor's defaults (mass 25 kg, ``Ixx = 14``, centre of
gravity (0, 1, 0.2) m). The importer keeps mass and inertia as written (a lone ``Ixx`` is taken
for all three axes) but not the default centre of gravity (1 m off a platform a few decimetres
wide): the platform origin, recorded under "not imported". The file has no home pose: the
centre of the anchors' bounding box (identity orientation) unless one is given.

Out of scope, with an error naming the element: ``1T`` (a point on a line) and ``2R3T`` (an
axisymmetric platform: no cablesim motion pattern has the two rotations without the third) and
unknown motion patterns, a chain without ``<base>`` or ``<platform>``.
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Any

from cablesim.robots.importer import ImportedRobot, LocatedXml, parse_xml, snake_name

__all__ = ["WIRELIB_DEFAULT_COG", "WIREX_LICENCE", "import_wirex", "pulley_axes"]

WIREX_LICENCE = (
    "MIT, Copyright (c) 2006-2019 Andreas Pott (WireX, config/robots; the mirror "
    "https://github.com/gldkhoward/WireX; the licence text is robots/sources/wirex/LICENSE)"
)
#: WireLib's constructor default centre of gravity [m], written by its model writer
WIRELIB_DEFAULT_COG = (0.0, 1.0, 0.2)
_PATTERNS = ("3R3T", "3T", "1R2T", "2T")
#: why the other WireLib motion patterns are not imported
_NO_PATTERN = {
    "1T": "a point on a line: cablesim has no one-DOF motion pattern",
    "2R3T": "an axisymmetric platform: no cablesim motion pattern has two rotations without "
    "the third",
}
_AXES = ("a11", "a21", "a31", "a12", "a22", "a32", "a13", "a23", "a33")


def pulley_axes(matrix: list[list[float]]) -> tuple[list[float], list[float]]:
    """(z axis, x axis) of a pulley frame given as a rotation matrix (rows), orthonormalised:
    z = the third column normalised, x = the first column made perpendicular to z, normalised."""
    z = [matrix[r][2] for r in range(3)]
    nz = math.sqrt(sum(v * v for v in z))
    z = [v / nz for v in z]
    x = [matrix[r][0] for r in range(3)]
    d = sum(a * b for a, b in zip(x, z, strict=True))
    x = [a - d * b for a, b in zip(x, z, strict=True)]
    nx = math.sqrt(sum(v * v for v in x))
    return z, [v / nx for v in x]


def _attr(doc: LocatedXml, el: Any, key: str, default: float | None = None) -> float:
    text = el.get(key)
    if text is None:
        if default is None:
            raise doc.error(el, f"missing attribute {key}", f"<{el.tag} {key}>")
        return default
    return doc.numbers(el, text, f"<{el.tag} {key}>", 1)[0]


def import_wirex(
    path: str | os.PathLike[str],
    name: str | None = None,
    home: list[float] | None = None,
) -> ImportedRobot:
    """Read a WireX ``.wcrfx`` robot file into an :class:`ImportedRobot`.

    Args:
        path: the ``.wcrfx`` file.
        name: the robot's name (default: the robot's ``name`` attribute or the file's stem).
        home: the home position [m] (default: the centre of the anchors' bounding box).

    Raises:
        RobotImportError: an element out of scope or malformed, as ``FILE:LINE: <element>: why``.
    """
    doc = parse_xml(path)
    robot = doc.root.find("robot") if doc.root.tag == "models" else doc.root
    if robot is None or robot.tag != "robot":
        raise doc.error(doc.root, "no <robot> element (a WireX .wcrfx file has one)")
    choices: list[str] = []
    not_imported: list[str] = []
    pattern = robot.get("motionpattern", "3R3T")
    if pattern not in _PATTERNS:
        why = _NO_PATTERN.get(pattern, "out of scope")
        raise doc.error(
            robot,
            f"motion pattern {pattern!r}: {why}; imported: {', '.join(_PATTERNS)}",
            f'<robot motionpattern="{pattern}">',
        )
    planar = pattern in ("1R2T", "2T")
    geometry = robot.find("geometry")
    if geometry is None:
        raise doc.error(robot, "missing <geometry>")
    cables: list[dict[str, Any]] = []
    frames_fixed = False
    for chain in geometry.findall("chain"):
        base = chain.find("base")
        plat = chain.find("platform")
        if base is None or plat is None:
            raise doc.error(chain, "needs a <base> and a <platform> point")
        anchor = [_attr(doc, base, k) for k in ("x", "y", "z")]
        attach = [_attr(doc, plat, k) for k in ("x", "y", "z")]
        entry: dict[str, Any] = {"anchor": anchor, "attachment": attach}
        radius = _attr(doc, base, "radius", 0.0)
        if radius > 0 and not planar:
            flat = [_attr(doc, base, k, 1.0 if k in ("a11", "a22", "a33") else 0.0) for k in _AXES]
            matrix = [[flat[3 * c + r] for c in range(3)] for r in range(3)]
            axis, reference = pulley_axes(matrix)
            orth = max(
                abs(sum(matrix[r][i] * matrix[r][j] for r in range(3)) - (i == j))
                for i in range(3)
                for j in range(3)
            )
            frames_fixed = frames_fixed or orth > 1e-12
            entry["pulley"] = {"radius": radius, "axis": axis, "reference": reference}
        if planar:
            for vec, label in ((anchor, "base"), (attach, "platform")):
                if abs(vec[2]) > 0:
                    raise doc.error(chain, f"a planar robot's <{label}> point must have z = 0")
            entry = {"anchor": anchor[:2], "attachment": attach[:2]}
            if radius > 0:
                not_imported.append("pulley radii (a planar robot's cables are straight)")
        cables.append(entry)
    if not cables:
        raise doc.error(geometry, "has no <chain>")
    if frames_fixed:
        choices.append(
            "pulley frames orthonormalised (the file's 6-digit matrices): z = the third column, "
            "x = the first column made perpendicular to it"
        )
    for chain in geometry.findall("chain"):
        plat = chain.find("platform")
        if plat is not None and any(
            abs(
                _attr(doc, plat, k, 1.0 if k in ("a11", "a22", "a33") else 0.0)
                - (1.0 if k in ("a11", "a22", "a33") else 0.0)
            )
            > 0
            for k in _AXES
        ):
            not_imported.append("platform-point frames a11 … a33 (a point has no orientation)")
            break

    # ------------------------------------------------------------------ platform
    pel = robot.find("platform")
    if pel is None:
        raise doc.error(robot, "missing <platform> (mass, inertia)")
    mass = _attr(doc, pel, "mass")
    tensor = pel.find("inertiatensor")
    inertia: list[list[float]]
    if tensor is None:
        raise doc.error(pel, "missing <inertiatensor>")
    ixx = _attr(doc, tensor, "Ixx")
    if tensor.get("Iyy") is None and tensor.get("Izz") is None:
        inertia = [[ixx, 0.0, 0.0], [0.0, ixx, 0.0], [0.0, 0.0, ixx]]
        choices.append(f"inertia diag({ixx}, {ixx}, {ixx}) kg·m²: the file gives Ixx only")
    else:
        full = {
            k: _attr(doc, tensor, k, 0.0)
            for k in ("Ixx", "Iyy", "Izz", "Ixy", "Ixz", "Iyz", "Iyx", "Izx", "Izy")
        }
        ixy = full["Ixy"] or full["Iyx"]
        ixz = full["Ixz"] or full["Izx"]
        iyz = full["Iyz"] or full["Izy"]
        inertia = [
            [full["Ixx"], ixy, ixz],
            [ixy, full["Iyy"], iyz],
            [ixz, iyz, full["Izz"]],
        ]
    cog_el = pel.find("centerofgravity")
    com = [0.0, 0.0, 0.0]
    if cog_el is not None:
        cog = [_attr(doc, cog_el, k, 0.0) for k in ("x", "y", "z")]
        if tuple(cog) == WIRELIB_DEFAULT_COG:
            not_imported.append(
                f"the centre of gravity {list(WIRELIB_DEFAULT_COG)} m: WireLib's constructor "
                "default, which its writer puts in every file (its reader ignores <platform>); "
                "the platform origin instead"
            )
        else:
            com = cog
    if (mass, ixx) == (25.0, 14.0):
        choices.append(
            "mass 25 kg and Ixx = 14 kg·m² are WireLib's writer defaults: imported as given (the "
            "file has no other platform data)"
        )
    if planar:
        if abs(com[2]) > 0:
            raise doc.error(cog_el if cog_el is not None else pel, "planar: z must be 0")
        com = com[:2]

    # ------------------------------------------------------------------ limits, drive
    winch = doc.root.find("winch")
    wcable = winch.find("cable") if winch is not None else None
    cable_el = doc.root.find("cable")
    app = robot.find("application")
    t_max = _attr(doc, wcable, "f_max", 0.0) if wcable is not None else 0.0
    t_min = _attr(doc, cable_el, "minimum_load", 0.0) if cable_el is not None else 0.0
    limits = "the winch's f_max and the cable's minimum_load"
    if t_max <= 0 and app is not None:
        t_min = _attr(doc, app, "min_cable_load", 0.0)
        t_max = _attr(doc, app, "max_cable_load", 0.0)
        limits = "the <application>'s min_cable_load and max_cable_load"
    if t_max <= 0:
        t_min, t_max = 1.0, 1000.0
        choices.append("tension limits 1 … 1000 N (the file has none)")
    else:
        choices.append(f"tension limits {t_min} … {t_max} N from {limits}")
    drive: dict[str, Any] = {"type": "force"}
    model = "rigid"
    drum = winch.find("drum") if winch is not None else None
    if winch is not None and drum is not None and drum.get("r_drum") is not None and not planar:
        motor = winch.find("motor")
        gear = 1.0
        j_motor = 0.0
        if motor is not None:
            gear = _attr(doc, motor, "gear_ratio", 0.0) or _attr(doc, motor, "ratio", 1.0)
            j_motor = _attr(doc, motor, "inertia", 0.0)
        r_drum = _attr(doc, drum, "r_drum")
        j_drum = j_motor * gear**2
        if j_drum <= 0:
            j_drum = 1e-3
            choices.append("drum inertia 1e-3 kg·m² (the file gives no motor inertia)")
        drive = {
            "type": "winch",
            "radius": r_drum,
            "gear_ratio": gear,
            "inertia": j_drum,
            "friction": _attr(doc, drum, "dfriction", 0.0),
        }
        model = "slack"
        choices.append(
            f"winch drive from <winch {winch.get('name', '')!r}>: drum radius {r_drum} m, gear "
            f"ratio {gear}, the motor's inertia reflected to the drum G² J_m = {j_drum:.6g} "
            "kg·m²; slack-capable inextensible cables (MuJoCo puts no drum inertia on a tendon "
            "that wraps a pulley)"
        )
        not_imported.append(
            "the motor's torque, speed and power limits, the drum's length and grooves, the "
            "guiding limit and the cable's elasticity, radius, weight and breaking load"
        )
    else:
        choices.append("force-controlled drives (the file has no winch): ctrl = cable tension")
    if home is None:
        anchors = [c["anchor"] for c in cables]
        dim = len(anchors[0])
        # rounded to the file's own precision (6 decimals)
        home = [
            round(0.5 * (min(a[k] for a in anchors) + max(a[k] for a in anchors)), 6)
            for k in range(dim)
        ]
        posture = "" if pattern in ("2T", "3T") else ", identity orientation"
        choices.append(f"home pose {home} m{posture}: the anchors' box centre")
    else:
        choices.append(f"home pose {home} m (given; the file has none)")
    for tag in ("controller", "application"):
        if robot.find(tag) is not None and not (tag == "application" and "application" in limits):
            not_imported.append(f"<{tag}>")
    stem = Path(path).stem
    label = robot.get("name") or stem
    mapping: dict[str, Any] = {
        "name": name or snake_name(label),
        "description": f"{label} (imported from WireX, {Path(path).name}).",
        "motion": pattern,
        "gravity": [0.0, 0.0, -9.81],
        "platform": {"mass": mass, "com": com, "inertia": inertia},
        "cables": {"model": model, "t_min": t_min, "t_max": t_max},
        "drive": drive,
        "cable": cables,
        "home": {"position": home}
        if pattern in ("2T", "3T")
        else {
            "position": home,
            "orientation": 0.0 if planar else [1.0, 0.0, 0.0, 0.0],
        },
        "visual": {"platform": "box"},
    }
    author = robot.get("author")
    return ImportedRobot(
        mapping=mapping,
        tool="WireX",
        sources=[Path(path)],
        licence=WIREX_LICENCE,
        citation=f"model by {author} (the file's author)" if author else "",
        choices=choices,
        not_imported=not_imported,
    )
