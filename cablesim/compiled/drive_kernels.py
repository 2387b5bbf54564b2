"""The built-in drives' kernels for the compiled loop: each drive's tension law per cable and its
motor ↔ cable maps, in the form every drive gives them (:attr:`cablesim.drives.Drive.kernels`):

* ``tension(rp, params, out) -> None``: ``out`` ← the tension of each cable [N], shape (m,), at
  the current state and command (after MuJoCo's acceleration stage where the drive's
  ``tension_needs_acceleration``), as :meth:`Drive.tension` gives it;
* ``motor_state(rp, params, st) -> None``: ``st.motor_angle`` [rad], ``st.motor_velocity``
  [rad/s] (shape (m,), or (0,) for a drive without motors) and ``st.cable_rest_length`` [m],
  (m,), of a :class:`~cablesim.compiled.buffers.KState` whose ``cable_length`` and
  ``cable_velocity`` are filled, as :meth:`Drive.motor_angle`, :meth:`Drive.motor_rate` and
  :meth:`Drive.rest_length` give them.

``rp`` is the robot's :class:`~cablesim.compiled.robot_kernels.RobotParams` (ids and live views
of MuJoCo's arrays), ``params`` the tuple :meth:`Drive.kernel_params` built for the robot. The
laws are the drives' own functions (:mod:`cablesim.drives`, one home each), compiled.
:func:`cable_rates` is the compiled form of the ``rates`` callable :meth:`Drive.tension` gets.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numba import njit

from cablesim.compiled import mjapi
from cablesim.drives import elastic_winch, force, rigid_pulley, slack_pulley, spool

__all__ = [
    "cable_rates",
    "elastic_tension",
    "force_tension",
    "no_motor_state",
    "pulley_state",
    "rigid_tension",
    "slack_tension",
    "spool_state",
]

_elastic_law = njit(elastic_winch.tension_law)
_slack_law = njit(slack_pulley.tension_law)
_rigid_law = njit(rigid_pulley.tension_law)
_force_law = njit(force.tension_law)
_pulley_angle = njit(rigid_pulley.pulley_angle)
_pulley_rate = njit(rigid_pulley.pulley_rate)
_spool_angle = njit(spool.spool_angle)
_spool_rest_length = njit(spool.spool_rest_length)


@njit(cache=True)
def cable_rates(rp: Any, ldot: np.ndarray, lddot: np.ndarray) -> None:
    """L̇, L̈ [m/s, m/s²] of straight cables into ``ldot``, ``lddot``, shape (m,) each, at the
    current state and accelerations (Robot._cable_rates_accel).

    A call of its own: inlined into the loop's step (``inline="always"``) its loops' sums make
    numba's SSA pass print ``NumbaIRAssumptionWarning`` on every first compile, for no
    measurable gain."""
    mp, dp = rp.model, rp.data
    anchors, group_of = rp.anchors, rp.group_of
    group_site, group_body = rp.group_site, rp.group_body
    qvel, qacc, xpos = rp.qvel, rp.qacc, rp.site_xpos
    jacp, jacp_dot, point = rp.jacp, rp.jacp_dot, rp.point
    for g in range(group_site.shape[0]):
        site = group_site[g]
        for a in range(3):
            point[a] = xpos[site, a]
        mjapi.mj_jac(mp, dp, jacp.ctypes.data, 0, point.ctypes.data, group_body[g])
        mjapi.mj_jacDot(mp, dp, jacp_dot.ctypes.data, 0, point.ctypes.data, group_body[g])
        # the point's velocity v = J q̇ and acceleration J q̈ + J̇ q̇, in scalars (each sum over
        # the dofs in order, as a loop per coordinate sums it)
        v0 = v1 = v2 = a0 = a1 = a2 = 0.0
        for j in range(qvel.shape[0]):
            qv, qa = qvel[j], qacc[j]
            v0 += jacp[0, j] * qv
            v1 += jacp[1, j] * qv
            v2 += jacp[2, j] * qv
            a0 += jacp[0, j] * qa + jacp_dot[0, j] * qv
            a1 += jacp[1, j] * qa + jacp_dot[1, j] * qv
            a2 += jacp[2, j] * qa + jacp_dot[2, j] * qv
        p0, p1, p2 = point[0], point[1], point[2]
        vv = v0 * v0 + v1 * v1 + v2 * v2
        for i in range(group_of.shape[0]):
            if group_of[i] != g:
                continue
            anchor = anchors[i]
            d0 = p0 - xpos[anchor, 0]
            d1 = p1 - xpos[anchor, 1]
            d2 = p2 - xpos[anchor, 2]
            length = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
            s0, s1, s2 = d0 / length, d1 / length, d2 / length
            sv = s0 * v0 + s1 * v1 + s2 * v2
            ldot[i] = sv
            lddot[i] = s0 * a0 + s1 * a1 + s2 * a2 + (vv - sv * sv) / length


# ---------------------------------------------------------------------- tension laws
@njit(cache=True, inline="always")
def elastic_tension(rp: Any, params: Any, out: np.ndarray) -> None:
    """``elastic_winch``: MuJoCo's pull-only cable tension of each tendon, spring K·max(0, L −
    L_spring) and damper c·L̇ combined (:func:`cablesim.drives.elastic_winch.tension_law`)."""
    ids = rp.tendons
    stiffness, spring, length = rp.tendon_stiffness, rp.tendon_lengthspring, rp.ten_length
    damping, rate = rp.tendon_damping, rp.ten_velocity
    for i in range(ids.shape[0]):
        t = ids[i]
        out[i] = _elastic_law(stiffness[t], damping[t], length[t], spring[t, 1], rate[t])


@njit(cache=True, inline="always")
def force_tension(rp: Any, params: Any, out: np.ndarray) -> None:
    """``force``: the command clipped to the actuator's range; ``params`` = (lower, upper) [N],
    shape (m,) each (:func:`cablesim.drives.force.tension_bounds`)."""
    lower, upper = params
    ctrl, actuators = rp.ctrl, rp.actuators
    for i in range(actuators.shape[0]):
        out[i] = _force_law(ctrl[actuators[i]], lower[i], upper[i])


@njit(cache=True, inline="always")
def slack_tension(rp: Any, params: Any, out: np.ndarray) -> None:
    """``slack_pulley``: |f| of each tendon-length limit's force sensor."""
    sensordata, adr = rp.sensordata, rp.sensor_adr
    for i in range(adr.shape[0]):
        out[i] = _slack_law(sensordata[adr[i]])


@njit(cache=True, inline="always")
def rigid_tension(rp: Any, params: Any, out: np.ndarray) -> None:
    """``rigid_pulley``: τ/r + (J/r²) L̈ + (c/r²) L̇ of each cable."""
    ids, actuators, ctrl = rp.tendons, rp.actuators, rp.ctrl
    r = rp.winch_radius
    armature, damping = rp.tendon_armature, rp.tendon_damping
    m = ids.shape[0]
    ldot, lddot = rp.cable_rates[0], rp.cable_rates[1]
    cable_rates(rp, ldot, lddot)
    for i in range(m):
        t = ids[i]
        out[i] = _rigid_law(ctrl[actuators[i]], r, armature[t], damping[t], ldot[i], lddot[i])


# ---------------------------------------------------------------------- motor ↔ cable maps
@njit(cache=True, inline="always")
def spool_state(rp: Any, params: Any, st: Any) -> None:
    """Spool slides ``winch_<i>``: angle sign·s/r, rate sign·ṡ/r, rest length L0 + s."""
    wq, wd, sign, r = rp.winch_qpos, rp.winch_dof, rp.gear_sign, rp.winch_radius
    qpos, qvel, ref_length = rp.qpos, rp.qvel, rp.reference_length
    for i in range(wq.shape[0]):
        payout = qpos[wq[i]]
        st.motor_angle[i] = _spool_angle(sign, r, payout)
        st.motor_velocity[i] = _spool_angle(sign, r, qvel[wd[i]])
        st.cable_rest_length[i] = _spool_rest_length(ref_length[i], payout)


@njit(cache=True, inline="always")
def pulley_state(rp: Any, params: Any, st: Any) -> None:
    """Pulleys on inextensible cables: β = (L0 − L)/r, β̇ = −L̇/r, rest length L."""
    r, ref_length = rp.winch_radius, rp.reference_length
    for i in range(st.cable_length.shape[0]):
        st.motor_angle[i] = _pulley_angle(r, ref_length[i], st.cable_length[i])
        st.motor_velocity[i] = _pulley_rate(r, st.cable_velocity[i])
        st.cable_rest_length[i] = st.cable_length[i]


@njit(cache=True, inline="always")
def no_motor_state(rp: Any, params: Any, st: Any) -> None:
    """No motor angle (force-controlled cables): the rest length is the length."""
    for i in range(st.cable_length.shape[0]):
        st.cable_rest_length[i] = st.cable_length[i]
