"""The analytic twin of the ``kntu_cdrpm`` robot (paper 002): parameters read from its MJCF.

:func:`params_from_robot` reads every parameter of :class:`~cablesim.analytic.kntu.KntuParams`
from the compiled MuJoCo model by name, so the analytic model follows the robot's overrides
(payload mass, gravity):

| parameter | read from |
|---|---|
| anchors A_i [m] | world position of site ``anchor_i`` (on the world body) |
| attachments b_i [m] | site ``attachment_i`` in the frame of body ``platform`` |
| M [kg], I [kg·m²] | body ``platform`` mass and (isotropic) principal inertia |
| ρ [kg/m] | ``CableInertia.density`` of the robot, else ``cablesim_cable_density`` |
| g⃗ [m/s²] | ``model.opt.gravity`` |

The analytic model's platform frame is the body frame of ``platform`` with the centre of mass G at
its origin and ``platform_center`` on G; a model that breaks this is refused (ModelError), since
the analytic equations would then describe another robot. The half-dimensions f_a, f_b, f_h and C
of :class:`KntuParams` are informative only once anchors and attachments are given; they are
filled from the extent of the sites.

:func:`analytic_plant` builds the :class:`~cablesim.analytic.kntu.KntuModel` with these parameters,
the robot's cable-inertia and cable-weight switches, and copies the robot's current state into it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import mujoco
import numpy as np

from cablesim.analytic.kntu import KntuModel, KntuParams
from cablesim.bridges.spatial_platform import cable_density
from cablesim.cable_inertia import CableInertia
from cablesim.exceptions import ModelError

if TYPE_CHECKING:
    from cablesim.robot import Robot

__all__ = ["CONSISTENCY_TOL", "analytic_plant", "cable_model_flags", "params_from_robot"]

# Agreement asked between two descriptions of the same MJCF quantity (the three principal moments
# the analytic model shares, the centre of mass on the body origin, platform_center on G). The
# MJCF writes ~16 significant digits, so a consistent file agrees to ~1e-14; 1e-9 rejects real
# inconsistencies without tripping on text rounding.
CONSISTENCY_TOL = 1e-9

N_CABLES = 8


def params_from_robot(robot: Robot) -> KntuParams:
    """The analytic model's parameters for ``robot`` (overrides included), read by name.

    Raises:
        ModelError: the model is not an eight-cable spatial robot that the analytic model can
            describe (anchors off the world body, attachments off the platform, an anisotropic or
            rotated platform inertia, the centre of mass or ``platform_center`` away from the
            platform body's origin).
    """
    model = robot.model
    if robot.n_cables != N_CABLES or robot.task != "spatial":
        raise ModelError(
            f"kntu_cdrpm: the analytic model has 8 cables and a spatial platform, got "
            f"{robot.n_cables} cables and task {robot.task!r}"
        )
    platform = model.body("platform")
    cables = range(1, N_CABLES + 1)
    for i in cables:
        if model.site_bodyid[model.site(f"anchor_{i}").id] != 0:
            raise ModelError(f"kntu_cdrpm: site anchor_{i} must sit on the world body")
        if model.site_bodyid[model.site(f"attachment_{i}").id] != platform.id:
            raise ModelError(f"kntu_cdrpm: site attachment_{i} must sit on body 'platform'")

    # Site positions from a scratch forward kinematics pass: anchors in the world, attachments in
    # the platform body's frame (the analytic model's frame B).
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    R = data.xmat[platform.id].reshape(3, 3)
    origin = data.xpos[platform.id]
    anchors = np.array([data.site(f"anchor_{i}").xpos for i in cables])
    attachments = np.array([(data.site(f"attachment_{i}").xpos - origin) @ R for i in cables])
    center = (data.site("platform_center").xpos - origin) @ R
    if np.max(np.abs(center)) > CONSISTENCY_TOL:
        raise ModelError(
            f"kntu_cdrpm: platform_center must sit on the platform body's origin, off by {center}"
        )

    mass = float(model.body_mass[platform.id])
    inertia = np.array(model.body_inertia[platform.id], dtype=float)
    com = np.array(model.body_ipos[platform.id], dtype=float)
    if np.max(np.abs(com)) > CONSISTENCY_TOL:
        raise ModelError(f"kntu_cdrpm: the platform's centre of mass must be at G, got {com}")
    if np.ptp(inertia) > CONSISTENCY_TOL * max(1.0, float(np.max(inertia))):
        # Only an isotropic inertia is independent of the principal axes' orientation (body_iquat)
        raise ModelError(
            f"kntu_cdrpm: the analytic model has one moment of inertia I, got {inertia}"
        )

    return KntuParams(
        f_a=float(np.max(np.abs(anchors[:, 0]))),
        f_b=float(np.max(np.abs(anchors[:, 1]))),
        f_h=float(np.max(np.abs(anchors[:, 2]))),
        C=float(np.max(np.abs(attachments))),
        M=mass,
        I=float(inertia[0]),
        rho=cable_density(robot),
        anchors=anchors,
        attachments=attachments,
        gravity=np.array(model.opt.gravity, dtype=float),
    )


def cable_model_flags(robot: Robot) -> tuple[bool, bool]:
    """(cable inertia on, cable weight on) as the robot simulates its cables."""
    hooks = [h for h in robot.hooks if isinstance(h, CableInertia)]
    if not hooks:
        return False, False
    return True, hooks[0].include_weight


def analytic_plant(robot: Robot) -> KntuModel:
    """A :class:`KntuModel` with ``robot``'s parameters and cable model, in ``robot``'s state."""
    inertia, weight = cable_model_flags(robot)
    plant = KntuModel(params_from_robot(robot), cable_inertia=inertia, cable_weight=weight)
    state = robot.state()
    plant.set_state(
        state.position, state.orientation, state.linear_velocity, state.angular_velocity
    )
    plant.t = state.t
    plant.u = np.array(robot.applied_tensions, dtype=float)
    return plant
