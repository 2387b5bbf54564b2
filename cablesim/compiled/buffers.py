"""The arrays compiled kernels read and write: a robot state, a reference point and a controller
output, each a named tuple of preallocated float64 arrays that a kernel updates in place.

Shapes use ``m`` for the number of cables, ``n`` for the task coordinates, ``nt`` for the task
velocity (``n``, or 6 for spatial robots), ``d`` for the trajectory's position (2 or 3) and
``p`` for the passive joints. Scalars (time, yaw, status codes) are arrays of shape (1,) so that a
kernel can write them.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from cablesim.control.solver_status import SOLVER_STATUSES, status_code
from cablesim.state import RobotState

__all__ = [
    "ERROR_INFEASIBLE",
    "ERROR_SOLVER",
    "STATUS_NAMES",
    "CompiledController",
    "CompiledHook",
    "CompiledTrajectory",
    "KOutput",
    "KReference",
    "KState",
    "kernel_output",
    "kernel_reference",
    "kernel_state",
    "status_code",
    "tension_errors",
]

#: ``solver_status`` strings a compiled controller reports, by code (``KOutput.status[0]``): the
#: names and codes of :mod:`cablesim.control.solver_status`, their one home
STATUS_NAMES: tuple[str, ...] = SOLVER_STATUSES


class KState(NamedTuple):
    """:class:`~cablesim.state.RobotState` as arrays (same fields, same units)."""

    t: np.ndarray  # (1,) [s]
    task_position: np.ndarray  # (n,)
    task_velocity: np.ndarray  # (nt,)
    position: np.ndarray  # (3,) [m]
    orientation: np.ndarray  # (4,) [w, x, y, z]
    linear_velocity: np.ndarray  # (3,) [m/s]
    angular_velocity: np.ndarray  # (3,) [rad/s]
    cable_length: np.ndarray  # (m,) [m]
    cable_velocity: np.ndarray  # (m,) [m/s]
    cable_rest_length: np.ndarray  # (m,) [m]
    tension: np.ndarray  # (m,) [N]
    motor_angle: np.ndarray  # (m,) or (0,) [rad]
    motor_velocity: np.ndarray  # (m,) or (0,) [rad/s]
    passive_joint_angle: np.ndarray  # (p,) [rad]
    passive_joint_velocity: np.ndarray  # (p,) [rad/s]
    jacobian: np.ndarray  # (m, nt), C order


class KReference(NamedTuple):
    """:class:`~cablesim.trajectories.TrajectoryPoint` as arrays."""

    t: np.ndarray  # (1,) [s]
    position: np.ndarray  # (d,) [m]
    velocity: np.ndarray  # (d,) [m/s]
    acceleration: np.ndarray  # (d,) [m/s²]
    orientation: np.ndarray  # (4,) [w, x, y, z]
    angular_velocity: np.ndarray  # (3,) world [rad/s]
    angular_acceleration: np.ndarray  # (3,) world [rad/s²]
    yaw: np.ndarray  # (1,) [rad], NaN when the orientation is not a rotation about z


class KOutput(NamedTuple):
    """:class:`~cablesim.control.ControlOutput` as arrays."""

    command: np.ndarray  # (m,) motor torques [N·m] or cable tensions [N]
    tension_command: np.ndarray  # (m,) [N]
    status: np.ndarray  # (1,) int64: index into STATUS_NAMES
    feasible: np.ndarray  # (1,) int64: 1 feasible, 0 not


def _f64(value: Any, shape: tuple[int, ...] | None = None) -> np.ndarray:
    a = np.ascontiguousarray(np.asarray(value, dtype=np.float64))
    if shape is not None:
        a = a.reshape(shape)
    return a.copy()


def kernel_state(state: RobotState) -> KState:
    """A :class:`KState` holding copies of ``state``'s arrays."""
    jac = np.asarray(state.jacobian, dtype=np.float64)
    return KState(
        t=np.array([float(state.t)]),
        task_position=_f64(state.task_position),
        task_velocity=_f64(state.task_velocity),
        position=_f64(state.position, (3,)),
        orientation=_f64(state.orientation, (4,)),
        linear_velocity=_f64(state.linear_velocity, (3,)),
        angular_velocity=_f64(state.angular_velocity, (3,)),
        cable_length=_f64(state.cable_length),
        cable_velocity=_f64(state.cable_velocity),
        cable_rest_length=_f64(state.cable_rest_length),
        tension=_f64(state.tension),
        motor_angle=_f64(state.motor_angle),
        motor_velocity=_f64(state.motor_velocity),
        passive_joint_angle=_f64(state.passive_joint_angle),
        passive_joint_velocity=_f64(state.passive_joint_velocity),
        jacobian=np.ascontiguousarray(jac).copy(),
    )


def kernel_reference(point: Any, d: int = 3) -> KReference:
    """A :class:`KReference` holding copies of a trajectory point's arrays (``None``: zeros of
    dimension ``d`` with the identity orientation)."""
    if point is None:
        zeros = np.zeros(d)
        return KReference(
            np.zeros(1),
            zeros.copy(),
            zeros.copy(),
            zeros.copy(),
            np.array([1.0, 0.0, 0.0, 0.0]),
            np.zeros(3),
            np.zeros(3),
            np.zeros(1),
        )
    return KReference(
        t=np.array([float(point.t)]),
        position=_f64(point.position),
        velocity=_f64(point.velocity),
        acceleration=_f64(point.acceleration),
        orientation=_f64(point.orientation, (4,)),
        angular_velocity=_f64(point.angular_velocity, (3,)),
        angular_acceleration=_f64(point.angular_acceleration, (3,)),
        yaw=np.array([float(point.yaw)]),
    )


def kernel_output(m: int) -> KOutput:
    """An empty :class:`KOutput` for ``m`` cables."""
    return KOutput(np.zeros(m), np.zeros(m), np.zeros(1, dtype=np.int64), np.zeros(1, np.int64))


#: a controller kernel's return code: no tensions in [t_min, t_max] produce the wrench its
#: distribution is asked for, under the tension fallback "raise" (``InfeasibleTensions``)
ERROR_INFEASIBLE = 1
#: a controller kernel's return code: the distribution found no valid tensions although the
#: wrench is reachable, or the wrench is not finite (``TensionSolverError``)
ERROR_SOLVER = 2


def tension_errors(wrench: str, infeasible_detail: str = "") -> dict[int, str]:
    """The messages of :data:`ERROR_INFEASIBLE` and :data:`ERROR_SOLVER` for a controller whose
    tension distribution is asked for ``wrench`` (e.g. ``"the wrench the decentralized PD
    requests"``), as ``CompiledController.errors``; ``infeasible_detail`` is added to the first."""
    return {
        ERROR_INFEASIBLE: (
            f"InfeasibleTensions: no tensions in [t_min, t_max] produce {wrench}"
            f"{infeasible_detail} (tension fallback 'raise')"
        ),
        ERROR_SOLVER: (
            f"TensionSolverError: the tension distribution found no valid tensions: {wrench} "
            "is not finite, or a reachable one found no verified answer"
        ),
    }


class CompiledController(NamedTuple):
    """A controller as a compiled kernel.

    ``kernel(t, state, ref, params, out) -> int`` writes ``out`` (a :class:`KOutput`) for the
    period starting at ``t`` [s] from ``state`` (:class:`KState`) and ``ref``
    (:class:`KReference`); it returns 0, or a key of ``errors`` (the message of the exception the
    Python controller raises there, e.g. ``InfeasibleTensions`` under ``fallback = "raise"``).
    ``params`` is a tuple of arrays and numbers; arrays in it may hold the controller's memory
    between calls (updated in place).
    """

    kernel: Any
    params: tuple[Any, ...]
    errors: dict[int, str]


class CompiledTrajectory(NamedTuple):
    """A trajectory as a compiled kernel: ``kernel(t, params, ref) -> None`` fills every field
    of ``ref`` (:class:`KReference`) with the point at ``t`` [s], as ``evaluate(t)`` gives it."""

    kernel: Any
    params: tuple[Any, ...]


class CompiledHook(NamedTuple):
    """A step hook as a compiled kernel: ``kernel(params) -> None`` does what
    ``hook.apply(model, data)`` does; ``params`` holds views of the model's and data's arrays
    (and the ``_address`` pointers where it calls MuJoCo)."""

    kernel: Any
    params: tuple[Any, ...]
