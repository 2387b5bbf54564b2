"""Build a robot's MJCF from its description, through ``mujoco.MjSpec``.

:func:`build_spec` turns a :class:`~cablesim.robots.spec.RobotDescription` into a model that
follows ``docs/robot-conventions.md`` (names, default classes, ``<custom>`` metadata, one of the
drives ``force``, ``elastic_winch``, ``rigid_pulley``, ``slack_pulley``); :func:`build_robot` adds
the computed ``home`` keyframe (:mod:`cablesim.robots.home`) and writes ``<robot>.xml``,
``scene.xml`` and ``README.md`` into a folder, so that ``Robot.load(DIR/<robot>.xml)`` and a
scenario's ``robot.name`` work as for the shipped robots.

Construction (per cable i, A_i the anchor, B_i the attachment, ê_i the unit vector from B_i at home
to A_i):

- force / rigid_pulley, no pulley: tendon ``anchor_i → attachment_i``.
- elastic_winch / slack_pulley, no pulley: the spool body ``winch_i`` sits d0 beyond A_i along ê_i
  and slides towards it (the slide collinear with spool→anchor, as the conventions require);
  tendon ``spool_i → anchor_i → attachment_i``.
- swivel pulley: the mocap body ``swivel_i`` at A_i, oriented as the pulley frame and turned about
  the swivel axis to the closed-form γ by :class:`~cablesim.robots.swivel.SwivelHook` before each
  step, carrying the wrap cylinder ``pulley_i`` (radius r_p, centre r_p along the frame's x axis)
  and its side site ``pulley_side_i``; the tendon starts on the
  swivel axis upstream of A_i (the spool, or the fixed site ``pulley_entry_i`` h = 0.1 m upstream)
  and wraps the cylinder to B_i (see :mod:`cablesim.robots.swivel`). The tendon's length is then
  the closed form's l plus the upstream segment.
"""

from __future__ import annotations

import hashlib
import itertools
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import mujoco
import numpy as np

from cablesim.drives import CableBuild, get_drive
from cablesim.robots.spec import RobotDescription
from cablesim.robots.swivel import pulley_frame, swivel_path

if TYPE_CHECKING:
    from cablesim.robots.home import HomeSolution

__all__ = [
    "ENTRY_OFFSET",
    "BuildError",
    "BuildInfo",
    "BuiltRobot",
    "build_file",
    "build_robot",
    "build_spec",
    "cache_build",
]

#: h [m]: the fixed upstream tendon point of a swivel pulley without a spool sits this far up the
#: swivel axis from A_i (any positive value gives the same dynamics: a constant length offset)
ENTRY_OFFSET = 0.1
#: placeholder mass [kg] of massless carrier bodies (spools): the compiler needs one; the slide's
#: inertia is its armature
_TINY_MASS = 1e-9
_TINY_INERTIA = 1e-12


class BuildError(ValueError):
    """A description that validates but cannot be built; ``path`` is the field to fix."""

    def __init__(self, path: tuple[str | int, ...], reason: str) -> None:
        super().__init__(reason)
        self.path = path
        self.reason = reason


@dataclass
class BuildInfo:
    """What the builder chose, for the home solver and the README."""

    drive: str
    task: str
    radius: float | None = None
    """effective winch radius r/G [m] (winch drives)"""
    inertia: float | None = None
    damping: float | None = None
    spool_offset: float | None = None
    reference_length: np.ndarray | None = None
    """L0 [m], shape (m,): the cable lengths at home"""
    tendon_offset: np.ndarray = field(default_factory=lambda: np.zeros(0))
    """tendon length minus cable length at zero pay-out [m], shape (m,)"""
    swivels: list[int] = field(default_factory=list)
    """0-based indices of the cables with a swivel pulley"""
    home_cable_length: np.ndarray | None = None


@dataclass
class BuiltRobot:
    """A built robot: the spec with its home keyframe, and where its files went."""

    spec: mujoco.MjSpec
    info: BuildInfo
    home: HomeSolution
    """the home keyframe and the tensions that hold it"""
    robot_file: Path | None = None
    scene_file: Path | None = None
    readme_file: Path | None = None


def _rot_of_quat(q: tuple[float, float, float, float]) -> np.ndarray:
    mat = np.zeros(9)
    mujoco.mju_quat2Mat(mat, np.asarray(q, dtype=float))
    return mat.reshape(3, 3)


def _quat_of_rot(rot: np.ndarray) -> np.ndarray:
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, np.ascontiguousarray(rot).reshape(9))
    return q


def home_cable_geometry(desc: RobotDescription) -> tuple[np.ndarray, np.ndarray]:
    """(B_i at home in the world [m], (m, 3); cable lengths at home [m], (m,)), swivel paths
    included."""
    rot = _rot_of_quat(desc.home_quaternion())
    points = np.array(desc.attachments()) @ rot.T + np.array(desc.home_position())
    lengths = np.empty(desc.n_cables)
    for i, (c, a) in enumerate(zip(desc.cable, np.array(desc.anchors()), strict=True)):
        if c.pulley is None:
            lengths[i] = np.linalg.norm(points[i] - a)
        else:
            frame = pulley_frame(np.array(c.pulley.axis), _opt(c.pulley.reference))
            try:
                lengths[i] = swivel_path(a, frame, c.pulley.radius, points[i]).length
            except ValueError as err:
                raise BuildError(("cable", i, "pulley"), f"at the home pose {err}") from None
    return points, lengths


def _opt(v: list[float] | None) -> np.ndarray | None:
    return None if v is None else np.array(v, dtype=float)


def build_spec(desc: RobotDescription) -> tuple[mujoco.MjSpec, BuildInfo]:
    """The robot's model (no keyframe yet) and the builder's choices.

    Raises:
        ValueError: a choice the description leaves impossible (e.g. a spool drive without drum
            inertia), with the fix.
    """
    m = desc.n_cables
    drive = get_drive(desc.drive_kind)
    spool = drive.has_spool
    if spool and desc.drive.inertia <= 0.0:
        raise BuildError(
            ("drive", "inertia"),
            f"a {drive} drive needs a drum inertia > 0 kg·m² (the spool slide's only inertia)",
        )
    spec = mujoco.MjSpec()
    spec.modelname = desc.name
    spec.compiler.degree = False
    spec.compiler.autolimits = True
    spec.option.timestep = desc.timestep
    spec.option.integrator = {
        "RK4": mujoco.mjtIntegrator.mjINT_RK4,
        "Euler": mujoco.mjtIntegrator.mjINT_EULER,
        "implicit": mujoco.mjtIntegrator.mjINT_IMPLICIT,
        "implicitfast": mujoco.mjtIntegrator.mjINT_IMPLICITFAST,
    }[desc.integrator]
    spec.option.gravity = [float(g) for g in desc.gravity]

    anchors = np.array(desc.anchors())
    attach = np.array(desc.attachments())
    home_points, home_lengths = home_cable_geometry(desc)
    scale = float(max(np.ptp(anchors, axis=0).max(), 1e-3))
    info = BuildInfo(drive=drive, task=desc.task, home_cable_length=home_lengths)

    # -------------------------------------------------------------- metadata
    spec.add_text(name="cablesim_drive", data=drive.name)
    spec.add_text(name="cablesim_task", data=desc.task)
    radius = None
    if desc.drive.type == "winch":
        g = desc.drive.gear_ratio
        assert desc.drive.radius is not None
        radius = desc.drive.radius / g
        info.radius = radius
        info.inertia = desc.drive.inertia / g**2
        info.damping = desc.drive.friction / g**2
        spec.add_numeric(name="cablesim_winch_radius", data=[radius])
        spec.add_numeric(name="cablesim_winch_inertia", data=[info.inertia])
        spec.add_numeric(name="cablesim_winch_damping", data=[info.damping])
        info.reference_length = home_lengths.copy()
        if spool:
            # the pay-out s = L − L0 stays below the longest cable any pose can need (the largest
            # anchor-to-anchor distance plus the platform's size), so the spool → anchor
            # segment d0 − s stays positive
            diagonal = float(np.max(np.linalg.norm(anchors[:, None] - anchors[None], axis=2)))
            reach = float(np.linalg.norm(attach, axis=1).max())
            d0 = desc.drive.spool_offset or diagonal + 2.0 * reach + 0.1 * scale
            info.spool_offset = d0
            spec.add_numeric(name="cablesim_spool_offset", data=[d0])
        spec.add_numeric(name="cablesim_reference_length", data=list(home_lengths))
    if desc.cables.density > 0:
        spec.add_numeric(name="cablesim_cable_density", data=[desc.cables.density])
    t_lo, t_hi = desc.tension_bounds()
    spec.add_numeric(name="cablesim_tension_min", data=list(t_lo))
    spec.add_numeric(name="cablesim_tension_max", data=list(t_hi))

    # -------------------------------------------------------------- default classes
    width = 0.004 * scale
    d_cable = spec.add_default("cable", spec.default)
    d_cable.tendon.width = width
    d_cable.tendon.rgba = [0.9, 0.6, 0.1, 1.0]
    d_anchor = spec.add_default("anchor", spec.default)
    d_anchor.site.type = mujoco.mjtGeom.mjGEOM_SPHERE
    d_anchor.site.size = [0.012 * scale, 0, 0]
    d_anchor.site.rgba = [0.8, 0.1, 0.1, 1.0]
    d_attach = spec.add_default("attachment", spec.default)
    d_attach.site.type = mujoco.mjtGeom.mjGEOM_SPHERE
    d_attach.site.size = [0.006 * scale, 0, 0]
    d_attach.site.rgba = [0.1, 0.6, 0.1, 1.0]
    d_visual = spec.add_default("visual", spec.default)
    d_visual.geom.contype = 0
    d_visual.geom.conaffinity = 0
    d_visual.geom.group = 1
    d_visual.geom.density = 0.0
    d_visual.geom.rgba = [0.6, 0.6, 0.65, 1.0]
    world = spec.worldbody

    # -------------------------------------------------------------- frame (display)
    if desc.visual.frame:
        for k, (p, q) in enumerate(_frame_edges(anchors, desc.planar), start=1):
            world.add_geom(
                d_visual,
                name=f"frame_edge_{k}",
                type=mujoco.mjtGeom.mjGEOM_CAPSULE,
                size=[0.003 * scale, 0, 0],
                fromto=[*p, *q],
            )

    # -------------------------------------------------------------- anchors, pulleys, spools
    first_sites: list[str] = []
    wraps: list[tuple[str, str] | None] = []
    offsets = np.zeros(m)
    for i in range(1, m + 1):
        c = desc.cable[i - 1]
        a = anchors[i - 1]
        world.add_site(d_anchor, name=f"anchor_{i}", pos=list(a))
        if c.pulley is not None:
            info.swivels.append(i - 1)
            frame = pulley_frame(np.array(c.pulley.axis), _opt(c.pulley.reference))
            r_p = c.pulley.radius
            # kinematic swivel (mocap body): SwivelHook turns it to the closed-form γ
            body = world.add_body(name=f"swivel_{i}", pos=list(a), quat=list(_quat_of_rot(frame)))
            body.mocap = True
            body.add_geom(
                d_visual,
                name=f"pulley_{i}",
                type=mujoco.mjtGeom.mjGEOM_CYLINDER,
                size=[r_p, 0.15 * r_p, 0],
                pos=[r_p, 0.0, 0.0],
                quat=[np.sqrt(0.5), np.sqrt(0.5), 0.0, 0.0],
                rgba=[0.3, 0.3, 0.35, 1.0],
            )
            body.add_site(name=f"pulley_side_{i}", pos=[r_p, 0.0, 2.0 * r_p], size=[1e-3, 0, 0])
            wraps.append((f"pulley_{i}", f"pulley_side_{i}"))
            direction = -frame[:, 2]  # upstream along the swivel axis
        else:
            wraps.append(None)
            b = home_points[i - 1]
            direction = (a - b) / np.linalg.norm(a - b)
        if spool:
            assert info.spool_offset is not None and info.inertia is not None
            assert radius is not None
            d0 = info.spool_offset
            body = world.add_body(name=f"winch_{i}", pos=list(a + d0 * direction))
            body.gravcomp = 1.0
            body.explicitinertial = True
            body.mass = _TINY_MASS
            body.ipos = [0.0, 0.0, 0.0]
            body.inertia = [_TINY_INERTIA] * 3
            body.add_joint(
                name=f"winch_{i}",
                type=mujoco.mjtJoint.mjJNT_SLIDE,
                axis=list(-direction),
                armature=info.inertia / radius**2,
                damping=(info.damping or 0.0) / radius**2,
            )
            body.add_site(
                name=f"spool_{i}",
                type=mujoco.mjtGeom.mjGEOM_SPHERE,
                size=[0.008 * scale, 0, 0],
                rgba=[0.2, 0.7, 0.2, 1.0],
            )
            first_sites.append(f"spool_{i}")
            offsets[i - 1] = d0
        elif c.pulley is not None:
            world.add_site(
                name=f"pulley_entry_{i}", pos=list(a + ENTRY_OFFSET * direction), size=[1e-3, 0, 0]
            )
            first_sites.append(f"pulley_entry_{i}")
            offsets[i - 1] = ENTRY_OFFSET
        else:
            first_sites.append(f"anchor_{i}")
    info.tendon_offset = offsets

    # -------------------------------------------------------------- platform
    platform = world.add_body(name="platform", pos=[0.0, 0.0, 0.0])
    if desc.motion == "3R3T":
        platform.add_freejoint(name="platform_free")
    else:
        platform.add_joint(name="platform_x", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[1, 0, 0])
        platform.add_joint(name="platform_y", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[0, 1, 0])
        if desc.motion == "3T":
            platform.add_joint(name="platform_z", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[0, 0, 1])
        if desc.motion == "1R2T":
            platform.add_joint(
                name="platform_yaw", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0, 0, 1]
            )
    platform.explicitinertial = True
    platform.mass = desc.platform.mass
    platform.ipos = list(desc.com())
    principal, axes = np.linalg.eigh(np.array(desc.inertia_matrix()))
    if np.linalg.det(axes) < 0:
        axes[:, 0] = -axes[:, 0]
    platform.iquat = list(_quat_of_rot(axes))
    platform.inertia = [float(v) for v in principal]
    _platform_visual(desc, platform, d_visual, attach, scale)
    platform.add_site(
        name="platform_center",
        type=mujoco.mjtGeom.mjGEOM_SPHERE,
        size=[0.004 * scale, 0, 0],
        rgba=[1, 1, 1, 1],
    )
    for i in range(1, m + 1):
        platform.add_site(d_attach, name=f"attachment_{i}", pos=list(attach[i - 1]))
    if desc.cables.density > 0:
        for i in range(1, m + 1):
            carrier = platform.add_body(name=f"cable_mass_{i}", pos=list(attach[i - 1]))
            carrier.gravcomp = 1.0
            carrier.explicitinertial = True
            carrier.mass = 0.0
            carrier.ipos = [0.0, 0.0, 0.0]
            carrier.inertia = [0.0, 0.0, 0.0]

    # -------------------------------------------------------------- cables and actuators
    stiffness = desc.stiffness()
    damping = desc.damping()
    for i in range(1, m + 1):
        k = i - 1
        tendon = spec.add_tendon(d_cable, name=f"cable_{i}")
        tendon.wrap_site(first_sites[k])
        if spool and wraps[k] is None:
            tendon.wrap_site(f"anchor_{i}")
        if wraps[k] is not None:
            geom, side = wraps[k]  # type: ignore[misc]
            tendon.wrap_geom(geom, side)
        tendon.wrap_site(f"attachment_{i}")
        cable = CableBuild(
            rest=float(offsets[k] + home_lengths[k]),
            stiffness=stiffness[k],
            damping=float(damping[k]),
            timestep=desc.timestep,
            radius=radius,
            inertia=info.inertia,
            friction=info.damping,
        )
        drive.configure_tendon(tendon, cable)

    tmax = desc.drive.torque_max
    for i in range(1, m + 1):
        act = drive.add_motor(spec, i, radius)
        if drive.input_kind == "cable_tension":  # the command is the tension: [0, t_max]
            act.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
            act.ctrlrange = [0.0, float(t_hi[i - 1])]
        elif tmax is not None:
            act.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
            act.ctrlrange = [-float(tmax), float(tmax)]
    drive.add_sensors(spec, m)
    return spec, info


#: XML attribute → MjSpec attribute, per element tag, for the full-precision rewrite
_PRECISE = {
    "body": {"pos": "pos", "quat": "quat"},
    "site": {"pos": "pos", "size": "size"},
    "joint": {"axis": "axis", "armature": "armature", "damping": "damping"},
    "spatial": {
        "springlength": "springlength",
        "range": "range",
        "stiffness": "stiffness",
        "damping": "damping",
        "armature": "armature",
        "solreflimit": "solref_limit",
    },
    "general": {"gear": "gear", "ctrlrange": "ctrlrange"},
    "numeric": {"data": "data"},
    "key": {"qpos": "qpos", "ctrl": "ctrl", "mpos": "mpos", "mquat": "mquat"},
}
_INERTIAL = {"pos": "ipos", "quat": "iquat", "mass": "mass", "diaginertia": "inertia"}


def _num(value: float) -> str:
    text = repr(float(value))
    return text[:-2] if text.endswith(".0") else text


def _values(value: object, count: int) -> str:
    flat = np.atleast_1d(np.asarray(value, dtype=float)).ravel()
    return " ".join(_num(v) for v in flat[:count])


def full_precision_xml(spec: mujoco.MjSpec) -> str:
    """``spec.to_xml()`` with every physical number rewritten at ``repr`` precision.

    MuJoCo's writer keeps 6 significant digits; a keyframe or a reference length rounded so would
    no longer be an equilibrium. The rewrite takes each attribute the writer emitted from the
    named spec element (bodies, sites, joints, tendons, actuators, numerics, keys, inertials and
    the options); display geoms keep the writer's digits.
    """
    import xml.etree.ElementTree as ET

    root = ET.fromstring(spec.to_xml())
    finders = {
        "body": spec.body,
        "site": spec.site,
        "joint": spec.joint,
        "spatial": spec.tendon,
        "general": spec.actuator,
        "numeric": spec.numeric,
        "key": spec.key,
    }
    for element in root.iter():
        tag = element.tag
        name = element.get("name")
        if tag in _PRECISE and name is not None:
            obj = finders[tag](name)
            if obj is None:
                continue
            for attr, field_name in _PRECISE[tag].items():
                if attr in element.attrib:
                    count = len(element.attrib[attr].split())
                    element.set(attr, _values(getattr(obj, field_name), count))
            if tag == "body":
                inertial = element.find("inertial")
                if inertial is None and obj.explicitinertial:
                    # the writer drops the placeholder inertial of a massless carrier
                    inertial = ET.Element(
                        "inertial", {"pos": "0 0 0", "mass": "0", "diaginertia": "0 0 0"}
                    )
                    element.insert(0, inertial)
                if inertial is not None:
                    for attr, field_name in _INERTIAL.items():
                        if attr in inertial.attrib:
                            count = len(inertial.attrib[attr].split())
                            inertial.set(attr, _values(getattr(obj, field_name), count))
    option = root.find("option")
    if option is not None:
        for attr in ("timestep", "gravity"):
            if attr in option.attrib:
                count = len(option.attrib[attr].split())
                option.set(attr, _values(getattr(spec.option, attr), count))
    ET.indent(root, space="  ")
    return ET.tostring(root, encoding="unicode") + "\n"


def _frame_edges(anchors: np.ndarray, planar: bool) -> list[tuple[list[float], list[float]]]:
    """Edges of the anchors' convex hull (planar: the polygon; spatial: the hull's edges, or the
    polygon and the posts of anchors that all sit at one height above the ground)."""
    from scipy.spatial import ConvexHull, QhullError

    height = float(anchors[0, 2])
    if not planar and np.ptp(anchors[:, 2]) <= 1e-9 and height > 0.0:
        # every anchor in one horizontal plane above the ground (masts, a ceiling frame): the
        # polygon of their hull there and a post from each down to z = 0, the masts that carry
        # them
        top = _frame_edges(anchors, True)
        lifted = [([p[0], p[1], height], [q[0], q[1], height]) for p, q in top]
        corners = np.unique(np.round(anchors, 12), axis=0)
        posts = [([float(c[0]), float(c[1]), 0.0], [float(v) for v in c]) for c in corners]
        return lifted + posts
    pts = anchors[:, :2] if planar else anchors
    unique = np.unique(np.round(pts, 12), axis=0)
    if len(unique) < (3 if planar else 4):
        return []
    try:
        hull = ConvexHull(unique)
    except QhullError:
        return []
    edges: set[tuple[int, int]] = set()
    if planar:
        edges = {tuple(sorted(e)) for e in hull.simplices.tolist()}
    else:
        for tri in hull.simplices:
            for a, b in itertools.combinations(tri.tolist(), 2):
                # skip the diagonals of flat faces: an edge is kept if its two faces differ
                edges.add((min(a, b), max(a, b)))
        edges = {e for e in edges if not _coplanar_diagonal(hull, e)}
    out = []
    for a, b in sorted(edges):
        p = list(unique[a]) + ([0.0] if planar else [])
        q = list(unique[b]) + ([0.0] if planar else [])
        out.append(([float(x) for x in p], [float(x) for x in q]))
    return out


def _coplanar_diagonal(hull: object, edge: tuple[int, int]) -> bool:
    eqs = []
    for tri, eq in zip(hull.simplices, hull.equations, strict=True):  # type: ignore[attr-defined]
        if edge[0] in tri and edge[1] in tri:
            eqs.append(eq)
    return len(eqs) == 2 and bool(np.allclose(eqs[0], eqs[1], atol=1e-9))


def _platform_visual(
    desc: RobotDescription,
    platform: mujoco.MjsBody,
    d_visual: mujoco.MjsDefault,
    attach: np.ndarray,
    scale: float,
) -> None:
    vis = desc.visual
    if vis.platform == "none":
        return
    color = list(vis.color) if vis.color is not None else [0.2, 0.4, 0.8, 1.0]
    if vis.platform == "box":
        # default: the attachments' bounding box, so that every attachment lies on (or in) the
        # box and a cable that leaves its attachment outwards does not cross it
        lo, hi = attach.min(axis=0), attach.max(axis=0)
        centre = 0.5 * (lo + hi) if vis.size is None else np.zeros(3)
        half = np.maximum(0.5 * (hi - lo), 0.01 * scale)
        size = list(vis.size) if vis.size is not None else [float(h) for h in half]
        if len(size) != 3:
            raise BuildError(("visual", "size"), "a box needs three half-sizes [m]")
        platform.add_geom(
            d_visual,
            name="platform_body",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            pos=[float(c) for c in centre],
            size=size,
            rgba=color,
        )
    else:
        r = vis.size[0] if vis.size else float(max(np.linalg.norm(attach, axis=1).max(), 0.02))
        platform.add_geom(
            d_visual,
            name="platform_body",
            type=mujoco.mjtGeom.mjGEOM_SPHERE,
            size=[r, 0, 0],
            rgba=color,
        )


# ------------------------------------------------------------------------------ files
def _scene_xml(desc: RobotDescription, anchors: np.ndarray) -> str:
    lo, hi = anchors.min(axis=0), anchors.max(axis=0)
    centre = 0.5 * (lo + hi)
    extent = float(max(np.ptp(anchors, axis=0).max(), 0.1))
    if desc.planar:
        floor_z = -0.05 * extent
        eye = f"{centre[0]:.6g} {centre[1]:.6g} {2.2 * extent:.6g}"
        front = f'<camera name="front" pos="{eye}" xyaxes="1 0 0  0 1 0" fovy="45"/>'
        top = f'<camera name="top" pos="{eye}" xyaxes="1 0 0  0 1 0" fovy="45"/>'
    else:
        # the lowest anchor, or z = 0 below a suspended robot's anchors (all of them high up on
        # masts or a ceiling frame: the ground is the world's z = 0 plane, not the anchors')
        floor_z = min(float(lo[2]), 0.0)
        front = (
            f'<camera name="front" pos="{centre[0]:.6g} {centre[1] - 2.4 * extent:.6g} '
            f'{centre[2]:.6g}" xyaxes="1 0 0  0 0 1" fovy="45"/>'
        )
        top = (
            f'<camera name="top" pos="{centre[0]:.6g} {centre[1]:.6g} '
            f'{hi[2] + 2.4 * extent:.6g}" xyaxes="1 0 0  0 1 0" fovy="45"/>'
        )
    return f"""<!-- {desc.name} in a lit world: the robot ({desc.name}.xml) plus light, floor and
     cameras. Built by `cablesim robot build` from the robot's description file. -->
<mujoco model="{desc.name}_scene">
  <include file="{desc.name}.xml"/>

  <statistic center="{centre[0]:.6g} {centre[1]:.6g} {centre[2]:.6g}" extent="{extent:.6g}"/>

  <visual>
    <headlight ambient="0.3 0.3 0.3" diffuse="0.5 0.5 0.5" specular="0 0 0"/>
    <global offwidth="1280" offheight="720"/>
  </visual>

  <asset>
    <texture name="floor_grid" type="2d" builtin="checker" width="512" height="512"
             rgb1="0.25 0.28 0.32" rgb2="0.32 0.35 0.4"/>
    <material name="floor_material" texture="floor_grid" texrepeat="8 8" reflectance="0.1"/>
  </asset>

  <worldbody>
    <light name="sun" pos="{centre[0]:.6g} {centre[1]:.6g} {hi[2] + 3 * extent:.6g}"
           dir="0 0 -1" directional="true" diffuse="0.6 0.6 0.6"/>
    <!-- The floor takes part in no dynamics: every robot geom has contype = 0. -->
    <geom name="floor" type="plane" pos="{centre[0]:.6g} {centre[1]:.6g} {floor_z:.6g}"
          size="{2 * extent:.6g} {2 * extent:.6g} 0.05" material="floor_material"/>
    {front}
    {top}
    <camera name="track" pos="{centre[0] + extent:.6g} {centre[1] - 1.5 * extent:.6g} \
{centre[2] + 0.5 * extent:.6g}" mode="targetbody" target="platform" fovy="45"/>
  </worldbody>
</mujoco>
"""


def _readme(desc: RobotDescription, info: BuildInfo, home: object, source: str | None) -> str:
    from cablesim.robots.home import HomeSolution

    assert isinstance(home, HomeSolution)
    m = desc.n_cables
    t_lo, t_hi = desc.tension_bounds()
    rows = [
        ("motion pattern", f"{desc.motion} (task `{info.task}`, {desc.n_dof} DOF)"),
        ("drive", f"`{info.drive}`"),
        ("cables", f"{m}, model `{desc.cable_model}`"),
        ("platform mass", f"{desc.platform.mass} kg, centre of mass {list(desc.com())} m"),
        ("platform inertia", f"{desc.inertia_matrix()} kg·m² about the centre of mass"),
        ("gravity", f"{list(desc.gravity)} m/s²"),
        ("tension limits", f"{t_lo} … {t_hi} N"),
        ("timestep, integrator", f"{desc.timestep} s, {desc.integrator}"),
    ]
    if info.radius is not None:
        rows.append(
            (
                "winch",
                f"drum radius {desc.drive.radius} m, gear ratio {desc.drive.gear_ratio} "
                f"(effective radius r/G = {info.radius:.6g} m), inertia {info.inertia:.6g} "
                f"kg·m², friction {info.damping:.6g} N·m·s at the motor, torque limit "
                f"{desc.drive.torque_max or 'none'}",
            )
        )
    if info.spool_offset is not None:
        rows.append(("spool offset d0", f"{info.spool_offset:.6g} m"))
    if desc.cables.density > 0:
        rows.append(("cable density ρ", f"{desc.cables.density} kg/m (rod model of inertia)"))
    lines = [
        f"# {desc.name}",
        "",
        desc.description.strip() or "A cable robot built from its description file.",
        "",
        f"Built by `cablesim robot build` from `{source or '(a description in code)'}`; edit the "
        "description and rebuild rather than this folder. Every value below comes from it.",
        "",
        "## Parameters",
        "",
        "| parameter | value |",
        "|---|---|",
        *[f"| {k} | {v} |" for k, v in rows],
        "",
        "| cable | anchor A_i [m] | attachment B_i [m] | pulley | home length [m] | "
        "home tension [N] |",
        "|---|---|---|---|---|---|",
    ]
    for i, c in enumerate(desc.cable):
        pulley = "—" if c.pulley is None else f"swivel, r_p = {c.pulley.radius} m"
        lines.append(
            f"| {i + 1} | {list(c.anchor)} | {list(c.attachment)} | {pulley} | "
            f"{home.cable_length[i]:.6f} | {home.tensions[i]:.6f} |"
        )
    lines += [
        "",
        "## Home keyframe",
        "",
        f"Pose {list(desc.home.position)}"
        + (f", orientation {desc.home.orientation}" if desc.home.orientation is not None else "")
        + ". The tensions solve the robot's tension QP (min ½‖t − t_ref‖² s.t. W t = gravity "
        "wrench, t_min ≤ t ≤ t_max; `cablesim.control.TensionSolver`); the keyframe's pay-outs "
        "and holding commands make them the cables' tensions, so the robot starts at rest. "
        f"MuJoCo's net generalised force at the keyframe (`mj_forward`): {home.residual:.3g} N.",
        "",
        "## Choices",
        "",
        "- Display geometry only (`visual` class: no contacts, no mass); masses come from "
        "`<inertial>`.",
        "- `cablesim_tension_min` / `cablesim_tension_max` record the description's tension "
        "limits.",
    ]
    if desc.motion == "3T":
        lines.append(
            "- 3T: the platform is a point on the three slides `platform_x`, `platform_y`, "
            "`platform_z` along the world axes (task `spatial_translational`, "
            "`cablesim.tasks.spatial_translational`): exactly its three DOF and a square task "
            "Jacobian; a free joint would leave the rotation to be locked by constraints, and "
            "nothing else holds it."
        )
    if info.reference_length is not None:
        lines.append(
            "- The winch reference L0 (`cablesim_reference_length`, the length at which the "
            "winch angle is zero) is each cable's length at the home pose."
        )
    if info.swivels:
        lines.append(
            "- Swivel pulleys: the mocap body `swivel_<i>` (kinematic, its inertia neglected; "
            "`cablesim.robots.swivel.SwivelHook` turns it to the closed-form swivel angle before "
            "each step: a free hinge would turn away, see that module) with the wrap "
            "cylinder `pulley_<i>`; the tendon's length is the closed-form r_p β + l_f plus an "
            f"upstream segment along the swivel axis (d0 − pay-out for spools, {ENTRY_OFFSET} m "
            "otherwise); `Robot.cable_lengths()` subtracts that segment."
        )
    if get_drive(info.drive).elastic and any(d > 0 for d in desc.damping()):
        lines.append(
            "- Cable damping is MuJoCo tendon damping: it also acts while a cable is slack."
        )
    return "\n".join(lines) + "\n"


def build_robot(
    desc: RobotDescription,
    out_dir: str | os.PathLike[str] | None = None,
    source: str | None = None,
) -> BuiltRobot:
    """Build the robot, solve its home keyframe and (with ``out_dir``) write its files.

    Writes ``out_dir/<name>.xml`` (the robot), ``out_dir/scene.xml`` (robot + world) and
    ``out_dir/README.md``.

    Raises:
        HomeInfeasible: the home pose is not wrench-feasible (with the QP's evidence).
        ValueError: the description leaves a choice impossible.
    """
    from cablesim.robots.home import solve_home

    spec, info = build_spec(desc)
    home = solve_home(desc, spec, info)
    # + 0.0: a computed zero written as 0, not -0 (MuJoCo writes the sign of a negative zero)
    key = spec.add_key(
        name="home",
        qpos=[float(q) + 0.0 for q in home.qpos],
        ctrl=[float(c) + 0.0 for c in home.ctrl],
    )
    if len(home.mocap_quat):
        key.mpos = [float(v) + 0.0 for v in home.mocap_pos.ravel()]
        key.mquat = [float(v) + 0.0 for v in home.mocap_quat.ravel()]
    built = BuiltRobot(spec=spec, info=info, home=home)
    if out_dir is not None:
        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        built.robot_file = out / f"{desc.name}.xml"
        header = (
            f"<!-- {desc.name}: built by `cablesim robot build` from "
            f"{source or 'a description'}; see README.md. -->\n"
        )
        built.robot_file.write_text(header + full_precision_xml(spec))
        built.scene_file = out / "scene.xml"
        built.scene_file.write_text(_scene_xml(desc, np.array(desc.anchors())))
        built.readme_file = out / "README.md"
        built.readme_file.write_text(_readme(desc, info, home, source))
    return built


def build_file(
    path: str | os.PathLike[str], out_dir: str | os.PathLike[str] | None = None
) -> BuiltRobot:
    """Load the description file ``path``, build it and (with ``out_dir``) write its files.

    Raises:
        RobotFileError: every problem, as ``FILE:LINE: field: why`` — validation, a description
            that cannot be built, or a home pose that is not wrench-feasible (at ``home``).
    """
    from cablesim.robots.home import HomeInfeasible
    from cablesim.robots.spec import RobotFileError, parse_description_located
    from cablesim.scenario import ScenarioIssue, format_path, read_text

    display = str(path)
    text = read_text(path, error=RobotFileError)
    desc, locator = parse_description_located(text, display)
    try:
        return build_robot(desc, out_dir, source=display)
    except BuildError as err:
        where: tuple[str | int, ...] = err.path
        reason = err.reason
    except HomeInfeasible as err:
        where, reason = err.path, str(err)
    raise RobotFileError([ScenarioIssue(display, locator.line(where), format_path(where), reason)])


def cache_build(path: str | os.PathLike[str]) -> Path:
    """Build the description file ``path`` into a cache folder keyed by its content and return
    the built ``scene.xml`` (reused while the file is unchanged).

    The cache lives under ``$CABLESIM_CACHE`` (default ``~/.cache/cablesim``)/``robots``.

    Raises:
        RobotFileError, HomeInfeasible, ValueError: as :func:`load_description` and
            :func:`build_robot`.
    """
    from cablesim.robots.spec import load_description

    desc = load_description(path)
    text = Path(path).read_bytes()
    digest = hashlib.sha256(text + mujoco.__version__.encode()).hexdigest()[:16]
    root = Path(os.environ.get("CABLESIM_CACHE", Path.home() / ".cache" / "cablesim"))
    folder = root / "robots" / f"{digest}" / desc.name
    scene = folder / "scene.xml"
    if not scene.is_file():
        tmp = folder.with_name(f"{desc.name}.tmp{os.getpid()}")
        build_file(path, tmp)
        if folder.exists():
            import shutil

            shutil.rmtree(tmp, ignore_errors=True)
        else:
            tmp.rename(folder)
    return scene
