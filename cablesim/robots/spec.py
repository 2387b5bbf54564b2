"""A cable robot's description: the data a robot file holds, validated like a scenario.

A robot description file (TOML) names the frame anchors A_i (each optionally with a swivel
pulley), the platform attachments B_i, the platform's mass, centre of mass and inertia, the motion
pattern, the cable model, the drive, the tension limits, gravity and the home pose.
:func:`load_description` reads and checks it completely: every problem is reported at once as
``FILE:LINE: field: why`` (the scenario machinery of :mod:`cablesim.scenario`).

:class:`RobotDescription` is the data structure itself (a pydantic model): an importer of another
tool's robot format builds one in code (``RobotDescription.model_validate(mapping)``) and hands it
to :func:`cablesim.robots.build.build_robot`. Units are SI throughout (m, kg, s, N, N·m, rad).

Motion patterns and the coordinates they use:

| pattern | task | platform joints | vectors written as |
|---|---|---|---|
| ``1R2T`` | planar (x, y, φ) | ``platform_x``, ``platform_y``, ``platform_yaw`` | [x, y] |
| ``2T`` | planar_translational (x, y) | ``platform_x``, ``platform_y`` | [x, y] |
| ``3R3T`` | spatial (x, y, z + rotation) | ``platform_free`` | [x, y, z] |
| ``3T`` | spatial point (x, y, z): not built yet (no task kind) | — | [x, y, z] |

Planar robots move in the world x-y plane (z = 0); gravity is then usually in the plane (−y for a
vertical robot) or zero (a horizontal one).
"""

from __future__ import annotations

import math
import os
import sys
from collections.abc import Sequence
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from cablesim.scenario import ScenarioError, TomlLocator, format_path, read_text
from cablesim.scenario.issues import (
    _Collector,
    _nonfinite_paths,
    _oversized_int_paths,
    _reason,
    _toml_issue,
)

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

__all__ = [
    "MOTION_DOF",
    "MOTION_TASK",
    "CableDefaults",
    "CableSpec",
    "DriveSpec",
    "HomeSpec",
    "PlatformSpec",
    "PulleySpec",
    "RobotDescription",
    "RobotFileError",
    "VisualSpec",
    "check_description",
    "load_description",
    "parse_description",
    "parse_description_located",
]

#: motion pattern → the ``cablesim_task`` of the built robot
MOTION_TASK = {"1R2T": "planar", "2T": "planar_translational", "3R3T": "spatial", "3T": "spatial"}
#: motion pattern → degrees of freedom n (rows of the structure matrix)
MOTION_DOF = {"1R2T": 3, "2T": 2, "3R3T": 6, "3T": 3}
_PLANAR = ("1R2T", "2T")

PositiveFloat = Annotated[float, Field(gt=0)]
NonNegativeFloat = Annotated[float, Field(ge=0)]
Vector = list[float]


class RobotFileError(ScenarioError):
    """A robot description file is unreadable, not TOML, or fails validation (``issues``: every
    problem, in file order)."""


class _Section(BaseModel):
    # as the scenario sections: TOML has real types, so "1.0" is not a number
    model_config = ConfigDict(strict=True, extra="forbid", allow_inf_nan=False, frozen=True)


class PulleySpec(_Section):
    """``pulley = {...}`` of a cable: a swivel pulley whose entry point is the anchor A_i.

    The pulley frame has its origin at A_i and its z axis along ``axis``: the direction in which
    the cable runs into the pulley at A_i (from the winch), which is also the swivel axis. The
    wheel (radius ``radius``) turns about that axis with the swivel angle γ, measured from the
    frame's x axis ``reference``; its centre lies ``radius`` from the axis. See
    :mod:`cablesim.robots.swivel`.
    """

    radius: PositiveFloat
    """r_p [m]"""
    axis: Vector = [0.0, 0.0, -1.0]
    """z axis of the pulley frame (world), the cable's direction into the pulley at A_i"""
    reference: Vector | None = None
    """x axis of the pulley frame (world), perpendicular to ``axis``; default: the world axis
    least aligned with ``axis``, made perpendicular"""


class CableSpec(_Section):
    """``[[cable]]``: one cable, from the frame anchor A_i to the platform attachment B_i."""

    anchor: Vector
    """A_i in the world frame [m]"""
    attachment: Vector
    """B_i in the platform frame [m]"""
    pulley: PulleySpec | None = None
    model: Literal["rigid", "elastic", "slack"] | None = None
    """this cable's model (default ``[cables].model``)"""
    stiffness: PositiveFloat | None = None
    """[N/m] (elastic cables; default ``[cables].stiffness``)"""
    damping: NonNegativeFloat | None = None
    """[N·s/m] (elastic cables; default ``[cables].damping``)"""
    t_min: NonNegativeFloat | None = None
    """[N] (default ``[cables].t_min``)"""
    t_max: PositiveFloat | None = None
    """[N] (default ``[cables].t_max``)"""


class CableDefaults(_Section):
    """``[cables]``: what every cable has unless its ``[[cable]]`` entry says otherwise."""

    model: Literal["rigid", "elastic", "slack"] = "rigid"
    """``rigid`` (ideal, inextensible, massless), ``elastic`` (stiffness K, tension only) or
    ``slack`` (inextensible but may go slack; winch drive only)"""
    stiffness: PositiveFloat | None = None
    """K [N/m], elastic cables"""
    damping: NonNegativeFloat = 0.0
    """axial damping [N·s/m], elastic cables (MuJoCo tendon damping: it acts while slack too)"""
    density: NonNegativeFloat = 0.0
    """linear density ρ [kg/m]; > 0 enables the rod model of cable inertia"""
    t_min: NonNegativeFloat = 1.0
    """least tension [N] (the home distribution keeps every cable above it)"""
    t_max: PositiveFloat = 1000.0
    """largest tension [N] (force drive: the actuator's range)"""


class DriveSpec(_Section):
    """``[drive]``: how the cables are actuated."""

    type: Literal["force", "winch"]
    """``force``: ``ctrl`` is the cable tension [N]; ``winch``: ``ctrl`` is the motor torque [N·m]
    of a drum that winds the cable"""
    radius: PositiveFloat | None = None
    """drum radius r [m] (winch)"""
    inertia: NonNegativeFloat = 0.0
    """drum + motor inertia at the drum [kg·m²] (winch)"""
    friction: NonNegativeFloat = 0.0
    """viscous friction at the drum [N·m·s] (winch)"""
    gear_ratio: PositiveFloat = 1.0
    """drum turns per motor turn ⁻¹ (motor angle = gear_ratio × drum angle); ``ctrl`` is the
    motor torque"""
    torque_max: PositiveFloat | None = None
    """motor torque limit [N·m] (``ctrlrange = ±torque_max``); none = unbounded"""
    spool_offset: PositiveFloat | None = None
    """d0 [m]: spool→anchor distance at zero pay-out (elastic / slack cables); default: the
    largest anchor-to-anchor distance plus the platform's size (more than any pay-out)"""


class PlatformSpec(_Section):
    """``[platform]``: the moving platform's rigid-body data (in its own frame)."""

    mass: PositiveFloat
    """[kg]"""
    com: Vector | None = None
    """centre of mass in the platform frame [m] (default: the origin)"""
    inertia: list[float] | list[list[float]] | None = None
    """inertia tensor about the centre of mass [kg·m²]: [Ixx, Iyy, Izz] or a symmetric 3×3 list
    (default: a 0.1 m sphere's, 2/5 m (0.1)²)"""


class HomeSpec(_Section):
    """``[home]``: the pose the built robot starts in (its ``home`` keyframe)."""

    position: Vector
    """platform origin [m] (world): [x, y] planar, [x, y, z] spatial"""
    orientation: float | Vector | None = None
    """yaw φ [rad] (1R2T) or a quaternion [w, x, y, z] (3R3T); default: none / identity"""


class VisualSpec(_Section):
    """``[visual]``: display-only geometry (no effect on the dynamics)."""

    platform: Literal["box", "sphere", "none"] = "box"
    size: Vector | None = None
    """box half-sizes or [radius] [m] (default: the attachments' extent)"""
    frame: bool = True
    """draw the frame as capsules between neighbouring anchors"""
    color: Vector | None = None
    """platform RGBA"""


class RobotDescription(_Section):
    """A whole robot description (the file's top level)."""

    name: Annotated[str, Field(pattern=r"^[a-z][a-z0-9_]*$")]
    """snake_case robot name: the built files are ``<name>.xml``, ``scene.xml``"""
    description: str = ""
    motion: Literal["1R2T", "2T", "3R3T", "3T"]
    gravity: Vector = [0.0, 0.0, -9.81]
    """[m/s²], world frame"""
    timestep: PositiveFloat = 0.001
    """[s]"""
    integrator: Literal["RK4", "Euler", "implicit", "implicitfast"] = "RK4"
    platform: PlatformSpec
    cables: CableDefaults = CableDefaults()
    drive: DriveSpec
    cable: list[CableSpec]
    home: HomeSpec
    visual: VisualSpec = VisualSpec()

    # ----------------------------------------------------------------- derived, resolved data
    @property
    def n_cables(self) -> int:
        """m."""
        return len(self.cable)

    @property
    def n_dof(self) -> int:
        """n of the motion pattern."""
        return MOTION_DOF[self.motion]

    @property
    def planar(self) -> bool:
        """Whether the platform moves in the x-y plane."""
        return self.motion in _PLANAR

    @property
    def task(self) -> str:
        """``cablesim_task`` of the built robot."""
        return MOTION_TASK[self.motion]

    @property
    def cable_model(self) -> str:
        """The (common) cable model: rigid, elastic or slack."""
        return self.cable[0].model or self.cables.model

    @property
    def drive_kind(self) -> str:
        """``cablesim_drive`` of the built robot."""
        if self.drive.type == "force":
            return "force"
        return {"rigid": "rigid_pulley", "elastic": "elastic_winch", "slack": "slack_pulley"}[
            self.cable_model
        ]

    def anchors(self) -> list[tuple[float, float, float]]:
        """A_i in the world frame [m], 3-vectors."""
        return [_as3(c.anchor) for c in self.cable]

    def attachments(self) -> list[tuple[float, float, float]]:
        """B_i in the platform frame [m], 3-vectors."""
        return [_as3(c.attachment) for c in self.cable]

    def stiffness(self) -> list[float | None]:
        """K_i [N/m] per cable (None where not set)."""
        return [c.stiffness or self.cables.stiffness for c in self.cable]

    def damping(self) -> list[float]:
        """Axial damping per cable [N·s/m]."""
        return [self.cables.damping if c.damping is None else c.damping for c in self.cable]

    def tension_bounds(self) -> tuple[list[float], list[float]]:
        """(t_min, t_max) per cable [N]."""
        lo = [self.cables.t_min if c.t_min is None else c.t_min for c in self.cable]
        hi = [self.cables.t_max if c.t_max is None else c.t_max for c in self.cable]
        return lo, hi

    def com(self) -> tuple[float, float, float]:
        """Centre of mass in the platform frame [m]."""
        return (0.0, 0.0, 0.0) if self.platform.com is None else _as3(self.platform.com)

    def inertia_matrix(self) -> list[list[float]]:
        """The platform's 3×3 inertia about its centre of mass [kg·m²]."""
        value = self.platform.inertia
        if value is None:
            i = 0.4 * self.platform.mass * 0.1**2
            return [[i, 0.0, 0.0], [0.0, i, 0.0], [0.0, 0.0, i]]
        if all(isinstance(v, (int, float)) for v in value):
            d = [float(v) for v in value]  # type: ignore[arg-type]
            return [[d[0], 0.0, 0.0], [0.0, d[1], 0.0], [0.0, 0.0, d[2]]]
        return [[float(x) for x in row] for row in value]  # type: ignore[union-attr]

    def home_position(self) -> tuple[float, float, float]:
        """Home platform origin [m] (world, z = 0 for planar robots)."""
        return _as3(self.home.position)

    def home_quaternion(self) -> tuple[float, float, float, float]:
        """Home orientation [w, x, y, z] (unit)."""
        o = self.home.orientation
        if o is None:
            return (1.0, 0.0, 0.0, 0.0)
        if isinstance(o, (int, float)):
            return (math.cos(0.5 * o), 0.0, 0.0, math.sin(0.5 * o))
        n = math.sqrt(sum(v * v for v in o))
        w, x, y, z = (v / n for v in o)
        return (w, x, y, z)


def _as3(v: Sequence[float]) -> tuple[float, float, float]:
    values = [float(x) for x in v] + [0.0] * (3 - len(v))
    return values[0], values[1], values[2]


# ------------------------------------------------------------------------------- semantic checks
def check_description(desc: RobotDescription, add: Any) -> None:
    """Every check the schema cannot make; ``add(path, reason)`` receives each problem.

    Shapes (2-vectors for planar patterns, 3-vectors for spatial ones), the inertia tensor
    (symmetric, positive definite, triangle inequality), the cable count against the DOF, one cable
    model for all cables, the drive's parameters, the pulley frames, anchors outside the platform.
    The home pose's wrench feasibility is checked by the builder (it needs the model).
    """
    dim = 2 if desc.planar else 3
    shape = f"{dim} values ([x, y])" if dim == 2 else f"{dim} values ([x, y, z])"
    m, n = desc.n_cables, desc.n_dof
    if m < n:
        add(
            ("cable",),
            f"{m} cable(s) for a {desc.motion} robot with {n} DOF: a cable can only pull, so "
            f"at least {n} cables are needed (n + 1 = {n + 1} to hold the platform without "
            "gravity); add [[cable]] entries",
        )
    if len(desc.gravity) != 3:
        add(("gravity",), f"expected 3 values [gx, gy, gz] [m/s²], got {len(desc.gravity)}")
    good_shape = True
    for i, c in enumerate(desc.cable):
        for key in ("anchor", "attachment"):
            v = getattr(c, key)
            if len(v) != dim:
                add(("cable", i, key), f"expected {shape} for a {desc.motion} robot, got {len(v)}")
                good_shape = False
        if c.pulley is not None:
            _check_pulley(c.pulley, ("cable", i, "pulley"), add)
            if desc.planar:
                add(("cable", i, "pulley"), "swivel pulleys need a spatial motion pattern")
    if desc.platform.com is not None and len(desc.platform.com) != dim:
        add(("platform", "com"), f"expected {shape}, got {len(desc.platform.com)}")
        good_shape = False
    _check_inertia(desc, add)
    if len(desc.home.position) != dim:
        add(("home", "position"), f"expected {shape}, got {len(desc.home.position)}")
        good_shape = False
    o = desc.home.orientation
    if o is not None:
        if desc.motion == "1R2T" and not isinstance(o, (int, float)):
            add(("home", "orientation"), "expected the yaw angle φ [rad] (a number) for 1R2T")
        elif desc.motion == "3R3T" and (isinstance(o, (int, float)) or len(o) != 4):
            add(("home", "orientation"), "expected a quaternion [w, x, y, z] for 3R3T")
        elif desc.motion == "3R3T" and not any(abs(v) > 0 for v in o):  # type: ignore[union-attr]
            add(("home", "orientation"), "the quaternion must not be zero")
        elif desc.motion in ("2T", "3T"):
            add(("home", "orientation"), f"a {desc.motion} platform does not rotate; remove it")
    models = {c.model or desc.cables.model for c in desc.cable}
    if len(models) > 1:
        for i, c in enumerate(desc.cable):
            if c.model is not None and c.model != desc.cable_model:
                add(
                    ("cable", i, "model"),
                    f"{c.model!r} differs from cable 1's {desc.cable_model!r}: one drive moves "
                    "every cable, so all cables share one model",
                )
    model = desc.cable_model if desc.cable else desc.cables.model
    if desc.drive.type == "force" and model != "rigid":
        add(
            ("cables", "model"),
            f"force-controlled cables are rigid (ideal); {model!r} cables need drive.type = "
            "'winch'",
        )
    if desc.drive.type == "winch" and desc.drive.radius is None:
        add(("drive", "radius"), "a winch drive needs the drum radius r [m]")
    if desc.drive.type == "force":
        for key in ("radius", "torque_max", "spool_offset"):
            if getattr(desc.drive, key) is not None:
                add(("drive", key), "applies to winch drives only (drive.type = 'winch')")
    if model == "elastic":
        for i, k in enumerate(desc.stiffness()):
            if k is None:
                add(
                    ("cable", i, "stiffness"),
                    "elastic cables need a stiffness K [N/m] (here or in [cables])",
                )
    else:
        if desc.cables.stiffness is not None:
            add(("cables", "stiffness"), f"applies to elastic cables, these are {model}")
        for i, c in enumerate(desc.cable):
            if c.stiffness is not None:
                add(("cable", i, "stiffness"), f"applies to elastic cables, these are {model}")
    lo, hi = desc.tension_bounds()
    for i, (a, b) in enumerate(zip(lo, hi, strict=True)):
        if not a < b:
            add(("cable", i, "t_min"), f"t_min ({a} N) must be below t_max ({b} N)")
    if desc.drive.type == "winch" and model == "rigid":
        for i, c in enumerate(desc.cable):
            if c.pulley is not None:
                add(
                    ("cable", i, "pulley"),
                    "a rigid cable on a winch reflects the drum's inertia onto the tendon "
                    "(tendon armature), which MuJoCo does not allow on a tendon that wraps a "
                    "pulley; use model = 'slack' (the drum on a spool slide) or drive.type = "
                    "'force'",
                )
    if desc.cables.density > 0:
        why = None
        if desc.motion != "3R3T":
            why = f"a {desc.motion} platform (the model needs a free-floating 3R3T platform)"
        elif model in ("elastic", "slack"):
            why = f"{model} cables (the model needs straight anchor → attachment cables)"
        elif any(c.pulley is not None for c in desc.cable):
            why = "swivel pulleys (the model needs straight anchor → attachment cables)"
        if why is not None:
            add(
                ("cables", "density"),
                f"the rod model of cable inertia (cablesim.cable_inertia) does not apply to {why}",
            )
    if desc.motion == "3T":
        add(
            ("motion",),
            "3T (spatial point, e.g. a suspended camera) has no task kind in cablesim.robot yet "
            "(it knows planar, planar_translational and spatial); use 3R3T",
        )
    if good_shape and m > 0:
        _check_anchors_outside(desc, add)


def _check_pulley(p: PulleySpec, where: tuple[Any, ...], add: Any) -> None:
    if len(p.axis) != 3 or not any(abs(v) > 0 for v in p.axis):
        add((*where, "axis"), "expected a non-zero 3-vector")
        return
    if p.reference is not None:
        if len(p.reference) != 3:
            add((*where, "reference"), "expected a 3-vector")
            return
        norm_a = math.sqrt(sum(v * v for v in p.axis))
        norm_r = math.sqrt(sum(v * v for v in p.reference))
        dot = sum(a * b for a, b in zip(p.axis, p.reference, strict=True))
        if norm_r == 0 or abs(dot) > 1e-9 * norm_a * norm_r:
            add((*where, "reference"), "must be a non-zero vector perpendicular to axis")


def _check_inertia(desc: RobotDescription, add: Any) -> None:
    value = desc.platform.inertia
    where = ("platform", "inertia")
    if value is None:
        return
    flat = all(isinstance(v, (int, float)) for v in value)
    if flat:
        if len(value) != 3:
            add(where, f"expected [Ixx, Iyy, Izz] or a 3×3 list, got {len(value)} values")
            return
    elif len(value) != 3 or any(not isinstance(r, list) or len(r) != 3 for r in value):
        add(where, "expected [Ixx, Iyy, Izz] or a 3×3 list of lists")
        return
    import numpy as np

    inertia = np.array(desc.inertia_matrix())
    if not np.allclose(inertia, inertia.T, rtol=0, atol=1e-12 * max(1.0, np.abs(inertia).max())):
        add(where, "the inertia tensor must be symmetric")
        return
    eig = np.linalg.eigvalsh(inertia)
    if eig[0] <= 0:
        add(where, f"the inertia tensor must be positive definite, its eigenvalues are {eig}")
        return
    a, b, c = eig
    if c > a + b + 1e-12 * c:
        add(
            where,
            f"principal moments {eig} break the triangle inequality (I3 ≤ I1 + I2): no rigid "
            "body has them",
        )


def _check_anchors_outside(desc: RobotDescription, add: Any) -> None:
    """An anchor inside the platform (the convex hull of its attachments at the home pose, or on
    an attachment) makes a cable of zero or inward length."""
    import numpy as np

    q = np.array(desc.home_quaternion())
    w, x, y, z = q
    rot = np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )
    points = np.array(desc.attachments()) @ rot.T + np.array(desc.home_position())
    dim = 2 if desc.planar else 3
    hull_points = points[:, :dim]
    hull = None
    if len(hull_points) > dim:
        centred = hull_points - hull_points.mean(axis=0)
        if np.linalg.matrix_rank(centred, tol=1e-9) == dim:
            from scipy.spatial import Delaunay

            hull = Delaunay(hull_points)
    for i, a in enumerate(np.array(desc.anchors())):
        gap = float(np.linalg.norm(a - points[i]))
        if gap < 1e-6:
            add(("cable", i, "anchor"), "coincides with its attachment at the home pose")
        elif hull is not None and hull.find_simplex(a[:dim]) >= 0:
            add(
                ("cable", i, "anchor"),
                f"{list(a[:dim])} lies inside the platform (the hull of its attachments at the "
                "home pose); anchors belong on the frame",
            )


# ------------------------------------------------------------------------------------ loading
def load_description(path: str | os.PathLike[str]) -> RobotDescription:
    """Read and validate the robot description file ``path``.

    Raises:
        RobotFileError: every problem found, each as ``FILE:LINE: field: why``.
    """
    text = read_text(path, error=RobotFileError)
    return parse_description(text, display=str(path))


def parse_description(text: str, display: str = "<robot>") -> RobotDescription:
    """Validate a robot description given as TOML ``text`` (``display`` names it in messages).

    Raises:
        RobotFileError: every problem found.
    """
    desc, _ = parse_description_located(text, display)
    return desc


def parse_description_located(
    text: str, display: str = "<robot>"
) -> tuple[RobotDescription, TomlLocator]:
    """:func:`parse_description` plus the text's locator (for issues found later, by the
    builder)."""
    try:
        raw = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise RobotFileError([_toml_issue(display, text, err)]) from None
    locator = TomlLocator(text)
    issues = _Collector(display, locator)
    bad = [*_nonfinite_paths(raw, ()), *_oversized_int_paths(raw, ())]
    for p in _nonfinite_paths(raw, ()):
        issues.add(p, "must be finite (nan and inf are out of range)")
    for p in _oversized_int_paths(raw, ()):
        issues.add(p, "integer out of range (TOML integers are 64-bit)")
    bad_paths = {format_path(p) for p in bad}
    desc = None
    try:
        desc = RobotDescription.model_validate(raw)
    except ValidationError as err:
        for e in _dedupe_union_errors(err.errors()):
            loc = tuple(e["loc"])
            if format_path(loc) in bad_paths:
                continue
            issues.add(loc, _reason(e, RobotDescription, loc))
    if desc is not None:
        check_description(desc, issues.add)
    if issues.issues or desc is None:
        raise RobotFileError(issues.issues)
    return desc, locator


def _dedupe_union_errors(errors: list[Any]) -> list[Any]:
    """pydantic reports a union's failure once per member (``inertia.list[float][0]``, ...): keep
    one error per field, with the member tag removed from its location."""
    out: list[Any] = []
    seen: set[tuple[Any, ...]] = set()
    for e in errors:
        loc = tuple(
            part
            for part in e["loc"]
            if not (
                isinstance(part, str)
                and ("[" in part or part in ("float", "int", "list", "PulleySpec"))
            )
        )
        key = loc[:2] if loc and loc[0] == "platform" else loc
        if key in seen:
            continue
        seen.add(key)
        out.append({**e, "loc": loc})
    return out
