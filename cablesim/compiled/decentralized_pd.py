"""Paper 002's decentralised PD (:class:`~cablesim.control.decentralized_pd.DecentralizedPD`) as a
numba kernel.

The kernel does what ``DecentralizedPD.compute(t, state, point)`` does for a trajectory point,
with the law's own functions of :mod:`cablesim.control.decentralized_pd` compiled
(``pd_wrench_ahead``, ``add_feedforward``, ``clamp_command``) and the platform model's of
:mod:`cablesim.bridges.spatial_platform` (``platform_geometry``, ``swivel_geometry``,
``platform_dynamics``, registered here for numba): the reference carried half a
control period ahead at constant acceleration, the measured pose carried forward by the measured
twist (the twist by the reference acceleration), the PD wrench 𝓕 = K_p e + K_d ė plus the
feed-forward of the controller's platform model
(:mod:`cablesim.bridges.spatial_platform`, paper 002's :mod:`cablesim.analytic.kntu` for any m
cables, with the centre of mass anywhere on the platform and a full inertia tensor:
M(x) ν̇_d + h(x, ν), or the static bias, or nothing), then the tension distribution at the
structure matrix W = −Jᵀ of the predicted pose.

Covered:

- feed-forward ``"full"``, ``"gravity"`` and ``"none"``, with and without the cable rods in the
  model (``cable_inertia``: rod mass matrix and velocity terms; ``cable_weight``: rod weight);
- ``period`` set (half-period prediction) or ``None`` (law evaluated at the sample);
- tension methods ``"qp"`` and ``"lp"`` with the DAQP backend (the controller's reusable
  :class:`~cablesim.control.tension_solver.TensionSolver`; the kernel calls
  :func:`cablesim.compiled.tension.solve_distribution`) under every fallback policy, and
  ``"pinv"`` (minimum-norm tensions, command clamped to [0, command_max]).

Not covered (:func:`compile_decentralized_pd` returns ``None``): the qpsolvers backends
(``tension.solver`` other than ``"daqp"``) and the registered tension methods without a compiled
form (``cablesim.tension.kernel_method_code``: a plug-in's). The hold behaviour for
``reference=None`` is not ported: the kernel always reads the
:class:`~cablesim.compiled.buffers.KReference` it is given.

The kernel reads the controller's configuration (gains, model, bounds, period) when it is
compiled: change the controller afterwards (e.g. its ``period``) and compile it again.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numba
import numpy as np
from numba.extending import register_jitable

from cablesim.bridges.spatial_platform import (
    cable_direction,
    platform_dynamics,
    platform_geometry,
    rotation_matrix,
    swivel_geometry,
)
from cablesim.compiled import swivel as _swivel  # noqa: F401 - registers swivel_exit for numba
from cablesim.compiled.buffers import (
    ERROR_INFEASIBLE,
    ERROR_SOLVER,
    CompiledController,
    status_code,
    tension_errors,
)
from cablesim.compiled.tension import (
    FALLBACK_CLIP,
    FALLBACK_LEAST_VIOLATION,
    METHOD_PINV,
    METHOD_QP,
    RESULT_EDGE,
    RESULT_FAILED,
    RESULT_FALLBACK,
    RESULT_OPTIMAL,
    RESULT_RAISE,
    fallback_code,
    minimum_norm_in,
    solve_distribution,
)
from cablesim.compiled.tension_work import tension_work
from cablesim.control.decentralized_pd import (
    POSE_SIZE,
    add_feedforward,
    clamp_command,
    pd_wrench_ahead,
    pose_views,
    rotate_quaternion,
    write_rotation_error,
)
from cablesim.control.tension_solution import FALLBACKS
from cablesim.robots.swivel import per_cable
from cablesim.tension.registry import kernel_method_code

if TYPE_CHECKING:
    from cablesim.control.decentralized_pd import DecentralizedPD

__all__ = [
    "ERROR_INFEASIBLE",
    "ERROR_SOLVER",
    "FEEDFORWARD_FULL",
    "FEEDFORWARD_GRAVITY",
    "FEEDFORWARD_NONE",
    "STRUCTURE_PARAM",
    "WRENCH_PARAM",
    "compile_decentralized_pd",
    "decentralized_pd_kernel",
    "platform_dynamics",
    "platform_geometry",
    "rotation_matrix",
]

#: feed-forward modes of the kernel (``DecentralizedPD.feedforward``)
FEEDFORWARD_FULL = 0
FEEDFORWARD_GRAVITY = 1
FEEDFORWARD_NONE = 2
_FEEDFORWARD = {"full": FEEDFORWARD_FULL, "gravity": FEEDFORWARD_GRAVITY, "none": FEEDFORWARD_NONE}


#: where ``CompiledController.params`` holds, after each call, the requested wrench 𝓕 (6,)
#: [N, N·m] and the structure matrix W (6, m) it was distributed with (``info["wrench"]`` and
#: ``info["structure_matrix"]`` of the Python output)
WRENCH_PARAM = 31
STRUCTURE_PARAM = 30


_ST_OPTIMAL = status_code("optimal")
_ST_PINV = status_code("pseudo_inverse")
_ST_PINV_CLAMPED = status_code("pseudo_inverse:clamped")
_ST_LEAST_VIOLATION = status_code("fallback:least_violation")
_ST_CLIP = status_code("fallback:clip")
_ST_NONE = status_code("fallback:none")

# the law's plain functions (cablesim.control.decentralized_pd) and the platform model's
# (cablesim.bridges.spatial_platform), compiled where the kernels call them
for _law in (
    pose_views,
    rotate_quaternion,
    write_rotation_error,
    pd_wrench_ahead,
    add_feedforward,
    clamp_command,
    rotation_matrix,
    cable_direction,
    platform_geometry,
    swivel_geometry,
    platform_dynamics,
):
    register_jitable(_law)

# the law's steps of a period, inlined into the kernel (numba's ``inline="always"``): a call
# passes each array by value (seven to nine machine words), 10–19 arrays a step
_pd_wrench_ahead = numba.njit(inline="always")(pd_wrench_ahead)
_platform_geometry = numba.njit(inline="always")(platform_geometry)
_swivel_geometry = numba.njit(inline="always")(swivel_geometry)
_platform_dynamics = numba.njit(inline="always")(platform_dynamics)
_add_feedforward = numba.njit(inline="always")(add_feedforward)


# ---------------------------------------------------------------------------------- the law
@numba.njit(cache=True)
def decentralized_pd_kernel(t, state, ref, params, out):
    """``CompiledController`` kernel of :class:`DecentralizedPD` (see the module docstring).

    Writes ``out.command`` and ``out.tension_command`` (m,) [N], ``out.status`` and
    ``out.feasible``; returns 0, :data:`ERROR_INFEASIBLE` (fallback "raise" and the wrench out
    of reach) or :data:`ERROR_SOLVER` (DAQP failed on a reachable wrench)."""
    (
        kp,
        kd,
        anchors,
        attachments,
        gravity,
        inertia,
        mass,
        rho,
        half_period,
        feedforward,
        cable_inertia,
        cable_weight,
        method,
        fallback,
        t_min,
        t_max,
        t_ref,
        weights,
        cost,
        command_max,
        pose,
        R,
        arm,
        attach,
        length,
        unit,
        jac,
        Mm,
        hx,
        force,
        W,
        F,
        info,
        com,
        swivel_radii,
        swivel_frames,
        exit_point,
        zero3,
        work,
    ) = params
    hp = half_period
    # the reference carried half a period ahead at constant acceleration, the measured pose
    # carried forward by the measured twist, the PD wrench there
    a_d = ref.acceleration
    al_d = ref.angular_acceleration
    _pd_wrench_ahead(
        kp, kd, ref.position, ref.orientation, ref.velocity, ref.angular_velocity, a_d, al_d,
        hp, state.position, state.orientation, state.linear_velocity, state.angular_velocity,
        hp, pose, F,
    )  # fmt: skip
    _, _, _, _, p, q, v, w, _ = pose_views(pose)
    _platform_geometry(anchors, attachments, p, q, R, arm, attach, length, unit, jac)
    _swivel_geometry(
        anchors, swivel_radii, swivel_frames, attach, arm, length, unit, jac, exit_point
    )
    if feedforward != FEEDFORWARD_NONE:
        # "full": M(x) ν̇_d + h(x, ν); "gravity": the static bias, the weight of the platform
        # (and of the rods when modelled), at zero twist and without the acceleration term
        full = feedforward == FEEDFORWARD_FULL
        v_ff = v if full else zero3
        w_ff = w if full else zero3
        _platform_dynamics(
            mass, inertia, com, rho, gravity, anchors, R, arm, attach, length, unit, v_ff, w_ff,
            cable_inertia, cable_weight, full, Mm, hx, force,
        )  # fmt: skip
        _add_feedforward(F, Mm, hx, a_d, al_d, full)
    m = anchors.shape[0]
    for i in range(m):
        for j in range(6):
            W[j, i] = -jac[i, j]
    t_out = out.tension_command
    cmd = out.command
    if method == METHOD_PINV:
        minimum_norm_in(W, F, t_out, work)
        clamped = clamp_command(t_out, command_max, cmd)
        out.status[0] = _ST_PINV_CLAMPED if clamped else _ST_PINV
        out.feasible[0] = 0 if clamped else 1
        return 0
    result = solve_distribution(
        method, fallback, W, F, t_min, t_max, t_ref, weights, cost, t_out, info, work
    )
    if result == RESULT_RAISE:
        return ERROR_INFEASIBLE
    if result == RESULT_FAILED or (
        result != RESULT_OPTIMAL and result != RESULT_EDGE and result != RESULT_FALLBACK
    ):
        return ERROR_SOLVER
    # DAQP may leave an inactive bound crossed by up to its primal tolerance: the actuators'
    # range is the hard limit
    clamp_command(t_out, command_max, cmd)
    if result == RESULT_FALLBACK:
        out.feasible[0] = 0
        if fallback == FALLBACK_LEAST_VIOLATION:
            out.status[0] = _ST_LEAST_VIOLATION
        elif fallback == FALLBACK_CLIP:
            out.status[0] = _ST_CLIP
        else:
            out.status[0] = _ST_NONE
    else:
        out.feasible[0] = 1
        out.status[0] = _ST_OPTIMAL
    return 0


def compile_decentralized_pd(controller: DecentralizedPD) -> CompiledController | None:
    """The kernel of ``controller`` (a :class:`DecentralizedPD`) with its parameters and work
    buffers, or ``None`` when its tension distribution uses a solver other than DAQP or it
    drives a spatial point (three rows of the wrench).

    The configuration is read now (gains, model, feed-forward, bounds, period): compile again
    after changing the controller.
    """
    opts = controller.tension
    method = kernel_method_code(opts)  # the registered method's compiled form
    if method is None or opts.fallback not in FALLBACKS:
        return None
    if len(controller.rows) != 6:
        return None  # the kernel controls all six rows; a spatial point runs in Python
    solver = controller.kernel_params()["solver"]
    if method != METHOD_PINV and solver is None:
        return None
    prm = controller.params
    m = int(prm.anchors.shape[0])
    if method == METHOD_PINV:
        t_min = np.zeros(m)
        t_max = np.full(m, float(opts.t_max))
        t_ref = np.zeros(m)
        weights = np.ones(m)
        cost = np.ones(m)
    else:
        assert solver is not None  # qp and lp on DAQP always build it
        t_min = solver.t_min
        t_max = solver.t_max
        t_ref = solver.t_ref if method == METHOD_QP else np.zeros(m)
        weights = solver.weights
        cost = solver.cost
    half_period = 0.0 if controller.period is None else 0.5 * float(controller.period)
    radii, frames = per_cable(m, prm.swivel_rows, prm.swivel_frames, prm.swivel_radii)
    params = (
        np.ascontiguousarray(controller.kp, dtype=np.float64).copy(),
        np.ascontiguousarray(controller.kd, dtype=np.float64).copy(),
        np.ascontiguousarray(prm.anchors, dtype=np.float64).copy(),
        np.ascontiguousarray(prm.attachments, dtype=np.float64).copy(),
        np.ascontiguousarray(prm.gravity, dtype=np.float64).copy(),
        np.ascontiguousarray(prm.inertia, dtype=np.float64).copy(),
        float(prm.mass),
        float(prm.rho),
        half_period,
        int(_FEEDFORWARD[controller.feedforward]),
        bool(controller.cable_inertia),
        bool(controller.cable_weight),
        int(method),
        fallback_code(opts.fallback),
        t_min,
        t_max,
        t_ref,
        weights,
        cost,
        float(controller.command_max),
        np.zeros(POSE_SIZE),  # pose: reference and predicted pose, error (pose_views)
        np.zeros((3, 3)),  # R
        np.zeros((m, 3)),  # arm E_i
        np.zeros((m, 3)),  # attachment B_i
        np.zeros(m),  # length L_i
        np.zeros((m, 3)),  # unit ŝ_i
        np.zeros((m, 6)),  # cable Jacobian J
        np.zeros((6, 6)),  # mass matrix
        np.zeros(6),  # bias h
        np.zeros((m, 3)),  # rod forces
        np.zeros((6, m)),  # structure matrix W = −Jᵀ
        np.zeros(6),  # requested wrench 𝓕
        np.zeros(2),  # distribution info: [residual, iterations]
        np.ascontiguousarray(prm.com, dtype=np.float64).copy(),  # centre of mass c from P
        radii,  # swivel pulleys: r_p (0 for a cable without one)
        frames,  # and their frames R_P
        np.zeros(3),  # exit point C_i
        np.zeros(3),  # zero twist of the static bias (read only)
        tension_work(6, m),  # the distribution's work arrays
    )
    assert np.shape(params[WRENCH_PARAM]) == (6,)
    assert np.shape(params[STRUCTURE_PARAM]) == (6, m)
    errors = tension_errors("the wrench the decentralized PD requests")
    from cablesim.compiled.tension_plugins import with_tension_method  # (imports dispatch)

    # a plug-in method's own kernel in place of the compiled distribution, where it has one
    return with_tension_method(CompiledController(decentralized_pd_kernel, params, errors), opts)
