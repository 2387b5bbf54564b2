"""A snapshot of a cable robot's state, shared by the MuJoCo robot and the analytic models.

Every plant (``cablesim.Robot`` and the models in ``cablesim.analytic``) returns a
:class:`RobotState` from ``state()``; controllers, the recorder and the comparison read only this.
Shapes use ``m`` for the number of cables and ``n`` for the task-space degrees of freedom.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["RobotState"]


def _empty() -> np.ndarray:
    return np.zeros(0)


@dataclass
class RobotState:
    """State of a cable robot at time ``t``.

    Planar robots fill z = 0 and rotate about z; translational robots carry the identity
    orientation.
    """

    t: float
    """simulation time [s]"""
    task_position: np.ndarray
    """task coordinates, shape (n,): planar (x, y, φ) [m, m, rad]; planar_translational (x, y) [m];
    spatial (x, y, z) [m] (orientation in ``orientation``)"""
    task_velocity: np.ndarray
    """task velocity, shape (n,): planar (ẋ, ẏ, φ̇); translational (ẋ, ẏ); spatial (v [m/s] world,
    ω [rad/s] world), shape (6,)"""
    position: np.ndarray
    """platform reference point [m], shape (3,)"""
    orientation: np.ndarray
    """platform orientation quaternion [w, x, y, z], shape (4,)"""
    linear_velocity: np.ndarray
    """platform reference point velocity, world frame [m/s], shape (3,)"""
    angular_velocity: np.ndarray
    """platform angular velocity, world frame [rad/s], shape (3,)"""
    cable_length: np.ndarray
    """geometric (stretched) cable length L1 = |B_i − A_i| [m], shape (m,)"""
    cable_velocity: np.ndarray
    """dL1/dt [m/s], shape (m,)"""
    cable_rest_length: np.ndarray
    """unstretched length L2 [m], shape (m,); equal to ``cable_length`` for rigid cables"""
    tension: np.ndarray
    """tension the cable carries [N], shape (m,)"""
    motor_angle: np.ndarray = field(default_factory=_empty)
    """winch/pulley angle [rad], shape (m,) (empty for force-controlled cables)"""
    motor_velocity: np.ndarray = field(default_factory=_empty)
    """winch/pulley angular velocity [rad/s], shape (m,) (empty for force-controlled cables)"""
    passive_joint_angle: np.ndarray = field(default_factory=_empty)
    """passive joint angles [rad] (SCARA shoulder, elbow), empty where none"""
    passive_joint_velocity: np.ndarray = field(default_factory=_empty)
    """passive joint rates [rad/s], empty where none"""
    jacobian: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    """cable Jacobian J, dL1/dt = J · task_velocity, shape (m, n). The structure matrix is W = −Jᵀ:
    the platform wrench of tensions t is W t."""

    @property
    def structure_matrix(self) -> np.ndarray:
        """W = −Jᵀ, shape (n, m): wrench on the platform [N, N·m] per unit cable tension."""
        return -self.jacobian.T
