"""The analytic twin of the ``planar_elastic`` robot (paper 000): parameters read from its MJCF.

:func:`params_from_robot` reads every parameter of
:class:`~cablesim.analytic.khosravi2011.KhosraviParams` from the compiled MuJoCo model by name,
so the analytic model follows the robot's overrides (payload mass, cable stiffness, winch
inertia and damping, gravity):

| parameter | read from |
|---|---|
| anchors A_i [m] | world position of site ``anchor_i`` (x, y) |
| attachments b_i [m] | site ``attachment_i`` relative to site ``platform_center``, platform frame |
| m [kg], Iz [kg·m²] | body ``platform`` mass and inertia about z |
| K [N/m] | stiffness of tendon ``cable_i`` (one value for all cables) |
| r [m] | ``<numeric> cablesim_winch_radius`` (checked against the motor gear 1/r) |
| Im [kg·m²], D [N·m·s] | armature and damping of slide ``winch_i`` (in metres) times r² |
| L0 [m] | tendon spring length d0 + L0 minus the spool→anchor distance d0 at zero pay-out |
| g [m/s²] | ``model.opt.gravity`` (x, y) |

:func:`analytic_plant` builds the :class:`~cablesim.analytic.khosravi2011.KhosraviModel` with these
parameters and copies the robot's current state into it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import mujoco
import numpy as np

from cablesim.analytic.khosravi2011 import KhosraviModel, KhosraviParams
from cablesim.exceptions import ModelError

if TYPE_CHECKING:
    from cablesim.robot import Robot

__all__ = ["analytic_plant", "params_from_robot"]

# Agreement asked between two descriptions of the same MJCF quantity (the reference length from
# the spring lengths vs the <numeric>, the gear vs 1/r, per-cable values that the analytic model
# shares). The MJCF writes 16 significant digits, so a consistent file agrees to ~1e-14; 1e-9
# rejects real inconsistencies (a cable edited alone) without tripping on text rounding.
CONSISTENCY_TOL = 1e-9


def _numeric(model: mujoco.MjModel, name: str) -> np.ndarray:
    try:
        return np.array(model.numeric(name).data, dtype=float)
    except KeyError:
        raise ModelError(f"planar_elastic: missing <numeric name='{name}'>") from None


def _one_value(values: np.ndarray, what: str) -> float:
    """The common value of a per-cable quantity; the analytic model has one for all cables."""
    if np.ptp(values) > CONSISTENCY_TOL * max(1.0, float(np.max(np.abs(values)))):
        raise ModelError(
            f"planar_elastic: the analytic model needs one {what} for all cables, got {values}"
        )
    return float(values[0])


def params_from_robot(robot: Robot) -> KhosraviParams:
    """The analytic model's parameters for ``robot`` (overrides included), read by name.

    Raises:
        ModelError: the model is not a planar elastic-winch robot that the analytic model can
            describe (sites off the world body, cables with different parameters, centre of mass
            away from ``platform_center``, gear ≠ 1/r, inconsistent reference lengths).
    """
    model = robot.model
    m = robot.n_cables
    cables = range(1, m + 1)
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)  # qpos0: platform at its model pose, zero pay-out

    for i in cables:
        if model.site_bodyid[model.site(f"anchor_{i}").id] != 0:
            raise ModelError(f"planar_elastic: site anchor_{i} must sit on the world body")
    anchors = np.array([data.site(f"anchor_{i}").xpos[:2] for i in cables])

    platform = model.body("platform")
    center = model.site("platform_center")
    if model.site_bodyid[center.id] != platform.id:
        raise ModelError("planar_elastic: site platform_center must be on body platform")
    # attachments in the platform frame, relative to the reference point; the task yaw is the
    # platform body's yaw, so this frame is the body frame
    attachments = np.array([model.site(f"attachment_{i}").pos[:2] - center.pos[:2] for i in cables])
    # The analytic M = diag(m, m, Iz) without Coriolis terms needs the centre of mass on the
    # reference point.
    if np.max(np.abs(platform.ipos - center.pos)) > CONSISTENCY_TOL:
        raise ModelError(
            "planar_elastic: the platform's centre of mass must be at platform_center "
            f"(ipos {platform.ipos}, site {center.pos})"
        )
    flat = np.zeros(9)
    mujoco.mju_quat2Mat(flat, platform.iquat)
    rot = flat.reshape(3, 3)
    inertia_zz = float((rot @ np.diag(platform.inertia) @ rot.T)[2, 2])

    radius = float(_numeric(model, "cablesim_winch_radius")[0])
    gears = np.array([model.actuator(f"winch_{i}").gear[0] for i in cables])
    if np.max(np.abs(gears * radius - 1.0)) > CONSISTENCY_TOL:
        raise ModelError(f"planar_elastic: winch gears {gears} must be 1/r = {1.0 / radius}")
    armature = np.array([model.joint(f"winch_{i}").armature[0] for i in cables])
    damping = np.array([model.joint(f"winch_{i}").damping[0] for i in cables])
    tendon_ids = [model.tendon(f"cable_{i}").id for i in cables]
    stiffness = model.tendon_stiffness[tendon_ids].copy()
    # a linear spring: MuJoCo's polynomial stiffness/damping terms would add forces the
    # analytic model does not have
    for field in ("tendon_stiffnesspoly", "tendon_dampingpoly", "tendon_damping"):
        values = getattr(model, field, None)
        if values is not None and np.any(values[tendon_ids] != 0.0):
            raise ModelError(f"planar_elastic: {field} of the cables must be zero")

    # L2 = L0 + s: the spring is slack below lengthspring[1] = d0 + L0, where d0 is the
    # spool→anchor distance at zero pay-out — read from the geometry the physics uses.
    spool_offset = np.array(
        [
            np.linalg.norm(data.site(f"spool_{i}").xpos - data.site(f"anchor_{i}").xpos)
            for i in cables
        ]
    )
    spring_upper = model.tendon_lengthspring[tendon_ids, 1]
    reference = spring_upper - spool_offset
    declared = _numeric(model, "cablesim_reference_length")
    if declared.shape != (m,) or np.max(np.abs(declared - reference)) > CONSISTENCY_TOL:
        raise ModelError(
            f"planar_elastic: cablesim_reference_length {declared} disagrees with the tendon "
            f"spring lengths minus the spool offsets {reference}"
        )

    return KhosraviParams(
        anchors=anchors,
        attachments=attachments,
        mass=float(platform.mass[0]),
        inertia=inertia_zz,
        stiffness=_one_value(stiffness, "cable stiffness"),
        winch_inertia=_one_value(armature, "winch armature") * radius**2,
        winch_damping=_one_value(damping, "winch damping") * radius**2,
        winch_radius=radius,
        reference_length=reference,
        gravity=np.array(model.opt.gravity[:2], dtype=float),
    )


def analytic_plant(robot: Robot) -> KhosraviModel:
    """A :class:`KhosraviModel` with ``robot``'s parameters, in ``robot``'s current state
    (pose, winch angles, their rates and the time)."""
    plant = KhosraviModel(params_from_robot(robot))
    state = robot.state()
    plant.set_state(
        task_position=state.task_position,
        task_velocity=state.task_velocity,
        motor_angle=state.motor_angle,
        motor_velocity=state.motor_velocity,
        t=state.t,
    )
    return plant
