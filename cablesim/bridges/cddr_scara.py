"""The cddr_scara robot (paper 001) seen by its analytic model: parameters and analytic twin.

:func:`params_from_robot` reads every parameter of
:class:`~cablesim.analytic.trevisani2006.TrevisaniParams` from the compiled MuJoCo model by name
(anchor sites, SCARA bodies, payload mass, pulley armature and damping, motor limits), so a
controller built on the analytic model follows the robot's overrides. It checks that the model has
the structure the analytic model assumes (a rectangle of anchors centred on {0}, the SCARA based at
the midpoint of side A1A2, uniform links, every cable attached at the end-effector point, no
in-plane gravity) and raises :class:`~cablesim.exceptions.ModelError` where it does not.

Works for both variants: ``cddr_scara`` (``rigid_pulley``: pulley inertia and friction as tendon
armature and damping) and ``cddr_scara_slack`` (``slack_pulley``: the same on the spool slides).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import mujoco
import numpy as np

from cablesim.analytic.trevisani2006 import TrevisaniModel, TrevisaniParams
from cablesim.exceptions import ModelError

if TYPE_CHECKING:
    from cablesim.robot import Robot

__all__ = ["analytic_plant", "params_from_robot", "scara_branch"]

N_CABLES = 4

# Geometry written in the MJCF with 16 significant digits and compiled in double precision: a
# position that should match the analytic layout does so to ~1e-16 m; 1e-9 m flags any real
# mismatch while tolerating hand-written decimals such as 0.245 for z/2.
GEOMETRY_TOL = 1e-9  # [m]
# Inertias and per-cable parameters compared relative to their size: the MJCF writes them with
# 6–16 digits (0.084035 = 4.2·0.49²/12 exactly to 6 digits).
PARAMETER_RTOL = 1e-6


def _custom_numeric(model: mujoco.MjModel, name: str) -> np.ndarray:
    try:
        return np.array(model.numeric(name).data, dtype=float)
    except KeyError:
        raise ModelError(f"cddr_scara: missing <numeric name={name!r}>") from None


def _close(a: Any, b: Any, tol: float = GEOMETRY_TOL) -> bool:
    return bool(np.allclose(a, b, rtol=0.0, atol=tol))


def _same(values: np.ndarray, what: str) -> float:
    """The common value of a per-cable parameter (the analytic model has one for all cables)."""
    if not np.allclose(values, values[0], rtol=PARAMETER_RTOL, atol=0.0):
        raise ModelError(f"cddr_scara: {what} differs between cables: {values.tolist()}")
    return float(values[0])


def _inertia_about_z(model: mujoco.MjModel, body: str) -> float:
    """Moment of inertia of ``body`` about the z axis through its centre of mass [kg·m²]."""
    b = model.body(body)
    rot = np.zeros(9)
    mujoco.mju_quat2Mat(rot, b.iquat)
    R = rot.reshape(3, 3)
    return float((R @ np.diag(b.inertia) @ R.T)[2, 2])


def params_from_robot(robot: Robot) -> TrevisaniParams:
    """The analytic model's parameters read from ``robot.model`` by name.

    Returns:
        :class:`TrevisaniParams` with L_A, L_B [m] from the anchor sites, z1, z2 [m] and the link
        mass [kg] from the SCARA bodies, m [kg] from the ``platform`` body, r [m] from
        ``cablesim_winch_radius``, J [kg·m²] and c [N·m·s] from the pulley armature and damping
        (× r²), and tau_max [N·m] from the ``winch_i`` actuators' control range.

    Raises:
        ModelError: the model is not the planar CDDR with passive SCARA the analytic model
            describes.
    """
    model = robot.model
    drive = robot.drive
    if drive.plant_family != "inextensible":  # taut inextensible cables on pulleys
        raise ModelError(
            f"cddr_scara: drive must be rigid_pulley or slack_pulley, got {str(drive)!r}"
        )
    gravity = np.asarray(model.opt.gravity)
    if not _close(gravity[:2], 0.0):
        # The analytic model has no in-plane gravity (paper §4: gravity is normal to the plane).
        raise ModelError(f"cddr_scara: gravity {gravity.tolist()} has a component in the plane")

    # Anchors: a rectangle centred on {0}, counter-clockwise from A1 = (−L_B/2, −L_A/2).
    anchors = []
    for i in range(1, N_CABLES + 1):
        site = model.site(f"anchor_{i}")
        if int(site.bodyid[0]) != 0:
            raise ModelError(f"cddr_scara: anchor_{i} must be fixed to the world")
        anchors.append(np.array(site.pos, dtype=float))
    A = np.array(anchors)
    b, a = float(A[1, 0]), float(A[2, 1])
    layout = np.array([[-b, -a, 0.0], [b, -a, 0.0], [b, a, 0.0], [-b, a, 0.0]])
    if not (a > 0 and b > 0 and _close(A, layout)):
        raise ModelError(f"cddr_scara: anchors {A.tolist()} are not a rectangle centred on {{0}}")

    # Passive SCARA: base at {1} = (0, −L_A/2), links along their body x axes.
    link_1, link_2 = model.body("scara_link_1"), model.body("scara_link_2")
    platform = model.body("platform")
    if int(link_1.parentid[0]) != 0 or not _close(link_1.pos, [0.0, -a, 0.0]):
        raise ModelError("cddr_scara: scara_link_1 must hang from the world at (0, −L_A/2, 0)")
    for name in ("scara_shoulder", "scara_elbow"):
        joint = model.joint(name)
        if not (_close(joint.pos, 0.0) and _close(joint.axis, [0.0, 0.0, 1.0])):
            raise ModelError(f"cddr_scara: {name} must be a hinge about z at its body's origin")
    z1_vec, z2_vec = np.array(link_2.pos), np.array(platform.pos)
    if not (_close(z1_vec[1:], 0.0) and _close(z2_vec[1:], 0.0)):
        raise ModelError("cddr_scara: the SCARA links must lie along their bodies' x axes")
    z1, z2 = float(z1_vec[0]), float(z2_vec[0])
    masses = np.array([float(link_1.mass[0]), float(link_2.mass[0])])
    link_mass = _same(masses, "SCARA link mass")
    for body, z in ((link_1, z1), (link_2, z2)):
        name = model.body(int(body.id)).name
        if not _close(body.ipos, [z / 2.0, 0.0, 0.0]):
            raise ModelError(f"cddr_scara: {name}'s centre of mass must be at mid-length")
        izz = _inertia_about_z(model, name)
        if not np.isclose(izz, link_mass * z**2 / 12.0, rtol=PARAMETER_RTOL, atol=0.0):
            raise ModelError(f"cddr_scara: {name} is not a uniform slender bar (Izz = {izz})")

    # End-effector point: every cable and the payload's centre of mass on the wrist axis.
    center = np.array(model.site("platform_center").pos)
    if not (_close(platform.ipos, center) and _close(center, 0.0)):
        raise ModelError("cddr_scara: the payload's centre of mass must be the platform origin")
    for i in range(1, N_CABLES + 1):
        site = model.site(f"attachment_{i}")
        if int(site.bodyid[0]) != int(platform.id) or not _close(site.pos, center):
            raise ModelError(f"cddr_scara: attachment_{i} must be the end-effector point")

    # Pulleys: radius, inertia and friction where MuJoCo applies them.
    r = float(_custom_numeric(model, "cablesim_winch_radius")[0])
    armature, damping = drive.winch_reflection(model, N_CABLES)
    J = _same(armature, "pulley armature") * r**2
    c = _same(damping, "pulley damping") * r**2
    actuators = [model.actuator(f"winch_{i}") for i in range(1, N_CABLES + 1)]
    gears = np.array([float(act.gear[0]) for act in actuators])
    if not np.allclose(gears, -1.0 / r, rtol=PARAMETER_RTOL, atol=0.0):
        raise ModelError(f"cddr_scara: winch gears must be −1/r = {-1.0 / r}, got {gears}")
    limits = []
    for act in actuators:
        lo, hi = (float(v) for v in act.ctrlrange)
        if not bool(act.ctrllimited[0]):
            lo, hi = -np.inf, np.inf
        if not np.isclose(lo, -hi, rtol=PARAMETER_RTOL, atol=0.0):
            raise ModelError(f"cddr_scara: torque range of {act.name} must be symmetric")
        limits.append(hi)
    tau_max = _same(np.array(limits), "torque limit")

    params = TrevisaniParams(
        L_A=2.0 * a,
        L_B=2.0 * b,
        z1=z1,
        z2=z2,
        link_mass=link_mass,
        m=float(platform.mass[0]),
        J=J,
        c=c,
        r=r,
        tau_max=tau_max,
    )
    L0 = _custom_numeric(model, "cablesim_reference_length")
    if not _close(L0, params.L0):
        raise ModelError(f"cddr_scara: reference lengths {L0.tolist()} must all be {params.L0}")
    return params


def scara_branch(robot: Robot) -> int:
    """The SCARA's inverse-kinematics branch at the robot's current pose: +1 if the relative
    elbow angle (joint ``scara_elbow``) is in (0, π), −1 otherwise."""
    elbow = float(robot.data.joint("scara_elbow").qpos[0])
    return 1 if np.sin(elbow) > 0.0 else -1


def analytic_plant(robot: Robot) -> TrevisaniModel:
    """The analytic twin of ``robot``: its parameters, SCARA branch and current state.

    The end-effector position and velocity [m, m/s] are those of site ``platform_center``, the
    time that of ``robot.data``, and the held torque (which the reported tension refers to) the
    current ``winch_i`` controls. The twin is rigid even for ``cddr_scara_slack``: it is the
    reference that variant agrees with while every cable is taut.
    """
    model, data = robot.model, robot.data
    plant = TrevisaniModel(params_from_robot(robot), branch=scara_branch(robot))
    mujoco.mj_kinematics(model, data)
    mujoco.mj_comPos(model, data)
    site = model.site("platform_center").id
    jacp = np.zeros((3, model.nv))
    mujoco.mj_jacSite(model, data, jacp, None, site)
    position = np.array(data.site("platform_center").xpos[:2])
    velocity = (jacp @ data.qvel)[:2]
    torque = np.array([float(data.actuator(f"winch_{i}").ctrl[0]) for i in range(1, N_CABLES + 1)])
    plant.set_state(position, velocity, t=float(data.time), torque=torque)
    return plant
