"""The computed ``home`` keyframe: the robot at rest at its home pose.

At the home pose the cables must carry the platform's weight: tensions t with
A t = g, A = −(∂L/∂q)ᵀ over the platform's joints (MuJoCo's tendon Jacobian, i.e. the structure
matrix in joint coordinates) and g the generalised gravity force MuJoCo computes
(``qfrc_bias`` at rest). The robot's own tension QP (:class:`cablesim.control.TensionSolver`:
min ½‖t − t_ref‖² subject to that equality and t_min ≤ t ≤ t_max) picks them. The keyframe then
makes them the cables' tensions at rest:

- ``force``: ctrl = t;
- ``rigid_pulley``: ctrl = r t (the motor torque that holds the tension);
- ``elastic_winch``: pay-out s = −t/K (the stretch t/K against the reference L0, the home length),
  ctrl = −r t;
- ``slack_pulley``: ctrl = r t, and the pay-outs found by Newton's method so that the (soft)
  tendon-limit force equals t;
- swivel pulleys turned to the closed-form angle γ (their keyframe mocap orientation).

The result is checked by MuJoCo itself: ``mj_forward`` at the keyframe and the largest entry of
the net generalised force ``qfrc_smooth + qfrc_constraint`` over every DOF.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from cablesim.control import TensionSolver
from cablesim.drives import get_drive
from cablesim.exceptions import CablesimError, InfeasibleTensions
from cablesim.robots.spec import RobotDescription
from cablesim.robots.swivel import SwivelHook

__all__ = ["HOME_RESIDUAL_TOL", "HomeInfeasible", "HomeSolution", "solve_home"]

#: largest net generalised force [N, N·m] the home keyframe may leave. The QP meets its equality
#: to ~1e-12 N (DAQP factorises it) and the keyframe reproduces it to rounding for force, rigid and
#: elastic drives; slack pulleys carry their tension as a tendon-limit force, whose pay-outs are
#: solved to the rounding of that force (a tendon length's last bit times the limit's stiffness,
#: ~1e-8 N: see :func:`_solve_slack_payouts`). 1e-6 N is the accuracy asked of a robot that starts
#: at rest.
HOME_RESIDUAL_TOL = 1e-6
#: Newton's method on the slack-pulley pay-outs stops at this tension error [N]
_SLACK_TOL = 1e-10
_SLACK_MAX_ITER = 30
#: tension errors below this [N] are near the forces' rounding: a tendon length's last bit
#: (eps·L ≈ 2e-15 m at 8 m) times a tendon limit's stiffness (~1e7 N/m at solreflimit 0.002 s)
#: is ~1e-8 N, so Newton's steps stop halving the error somewhere below it
_SLACK_ROUNDING = 1e-6
#: finite-difference step of the pay-out [m] for the Newton Jacobian: the limit force is affine in
#: the penetration, so the step's size only trades rounding (eps·f/h) against nothing
_SLACK_FD = 1e-7


class HomeInfeasible(CablesimError):
    """The home pose is not wrench-feasible (or the keyframe fails its check).

    Attributes:
        evidence: the QP's evidence (requested and closest reachable wrench, residual, bounds that
            bind), as :class:`~cablesim.exceptions.InfeasibleTensions` gives it.
    """

    def __init__(
        self,
        message: str,
        evidence: dict[str, Any] | None = None,
        path: tuple[str | int, ...] = ("home", "position"),
    ) -> None:
        super().__init__(message)
        self.evidence = evidence or {}
        self.path = path
        """the description field to fix"""


@dataclass
class HomeSolution:
    """The home keyframe and what it rests on."""

    qpos: np.ndarray
    """keyframe qpos, shape (nq,)"""
    ctrl: np.ndarray
    """keyframe ctrl, shape (nu,): the holding commands"""
    tensions: np.ndarray
    """cable tensions [N], shape (m,), from the QP"""
    residual: float
    """largest |net generalised force| at the keyframe [N, N·m] (MuJoCo)"""
    wrench_residual: float
    """‖A t − g‖ of the QP [N, N·m]"""
    cable_length: np.ndarray
    """cable lengths at home [m], shape (m,) (swivel pulleys: the wrapped length)"""
    structure_matrix: np.ndarray
    """A = −(∂L/∂q)ᵀ over the platform joints, shape (n, m)"""
    mocap_pos: np.ndarray
    """keyframe mocap positions (the swivels), shape (nmocap, 3)"""
    mocap_quat: np.ndarray
    """keyframe mocap orientations (the swivels at their closed-form γ), shape (nmocap, 4)"""


def _platform_dofs(model: mujoco.MjModel) -> np.ndarray:
    names = ("platform_free", "platform_x", "platform_y", "platform_z", "platform_yaw")
    dofs: list[int] = []
    for name in names:
        jid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, name)
        if jid < 0:
            continue
        n = 6 if model.jnt_type[jid] == mujoco.mjtJoint.mjJNT_FREE else 1
        adr = int(model.jnt_dofadr[jid])
        dofs.extend(range(adr, adr + n))
    return np.array(sorted(dofs), dtype=int)


def _qpos_adr(model: mujoco.MjModel, name: str) -> int:
    return int(model.jnt_qposadr[model.joint(name).id])


def set_pose(
    desc: RobotDescription, model: mujoco.MjModel, data: mujoco.MjData, position: Any, quat: Any
) -> None:
    """Write the platform pose (origin [m], quaternion [w, x, y, z]) into ``data.qpos`` and turn
    each swivel to its closed-form γ (then ``mj_kinematics``)."""
    p = np.asarray(position, dtype=float)
    q = np.asarray(quat, dtype=float)
    if desc.motion == "3R3T":
        adr = _qpos_adr(model, "platform_free")
        data.qpos[adr : adr + 3] = p
        data.qpos[adr + 3 : adr + 7] = q / np.linalg.norm(q)
    else:
        data.qpos[_qpos_adr(model, "platform_x")] = p[0]
        data.qpos[_qpos_adr(model, "platform_y")] = p[1]
        if desc.motion == "3T":
            data.qpos[_qpos_adr(model, "platform_z")] = p[2]
        if desc.motion == "1R2T":
            data.qpos[_qpos_adr(model, "platform_yaw")] = 2.0 * np.arctan2(q[3], q[0])
    hook = SwivelHook.from_model(model)
    if hook is not None:
        hook.apply(model, data)
    mujoco.mj_kinematics(model, data)


def _tendon_jacobian(model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
    dense = np.zeros((model.ntendon, model.nv))
    mujoco.mju_sparse2dense(
        dense, data.ten_J, model.ten_J_rownnz, model.ten_J_rowadr, model.ten_J_colind
    )
    return dense


def _net_force(model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
    data.qacc_warmstart[:] = 0.0  # as a freshly loaded keyframe starts the constraint solver
    mujoco.mj_forward(model, data)
    return data.qfrc_smooth + data.qfrc_constraint


def solve_home(desc: RobotDescription, spec: mujoco.MjSpec, info: Any) -> HomeSolution:
    """Solve the home keyframe of the robot ``spec`` built from ``desc`` (``info``: the builder's
    :class:`~cablesim.robots.build.BuildInfo`).

    Raises:
        HomeInfeasible: no tensions within the limits hold the platform at the home pose (the QP's
            evidence in the message and in ``evidence``), or the keyframe misses
            :data:`HOME_RESIDUAL_TOL`.
    """
    model = spec.compile()
    data = mujoco.MjData(model)
    m = desc.n_cables
    set_pose(desc, model, data, desc.home_position(), desc.home_quaternion())
    mujoco.mj_forward(model, data)
    dofs = _platform_dofs(model)
    cables = np.array([model.tendon(f"cable_{i}").id for i in range(1, m + 1)])
    jac = _tendon_jacobian(model, data)[cables][:, dofs]
    W = -jac.T
    gravity = data.qfrc_bias[dofs] - data.qfrc_passive[dofs]
    t_lo, t_hi = (np.array(v, dtype=float) for v in desc.tension_bounds())
    r = info.radius
    if r is not None and desc.drive.torque_max is not None:
        t_hi = np.minimum(t_hi, desc.drive.torque_max / r)
        if np.any(t_hi <= t_lo):
            raise HomeInfeasible(
                f"drive.torque_max {desc.drive.torque_max} N·m holds at most "
                f"{desc.drive.torque_max / r:.6g} N per cable (effective radius {r:.6g} m), below "
                f"t_min {t_lo.max():.6g} N; raise torque_max or lower t_min",
                path=("drive", "torque_max"),
            )
    solver = TensionSolver(m, W.shape[0], t_lo, t_hi, method="qp", fallback="raise")
    where = f"home pose {list(desc.home.position)}"
    if desc.home.orientation is not None:
        where += f" (orientation {desc.home.orientation})"
    try:
        sol = solver.solve(W, gravity)
    except InfeasibleTensions as err:
        ev = err.evidence
        raise HomeInfeasible(
            f"{where} is not wrench-feasible: no tensions in [{t_lo.min():.6g}, "
            f"{t_hi.max():.6g}] N hold the platform's weight there (the tension QP has no "
            f"solution). The closest reachable generalised force misses the weight "
            f"{np.round(np.asarray(ev.get('requested_wrench')), 6).tolist()} by "
            f"{float(ev.get('residual', np.nan)):.6g} (cables at the lower bound "
            f"{(np.asarray(ev.get('active_lower', []), dtype=int) + 1).tolist()}, at the upper "
            f"bound {(np.asarray(ev.get('active_upper', []), dtype=int) + 1).tolist()}). Move the "
            "home pose inside the workspace (`cablesim workspace`) or widen the tension limits",
            evidence=ev,
        ) from None
    t = np.asarray(sol.tensions, dtype=float)

    drive = get_drive(info.drive)
    ctrl = np.zeros(model.nu)
    acts = np.array(
        [model.actuator(f"{drive.actuator_prefix}{i}").id for i in range(1, m + 1)], dtype=int
    )
    ctrl[acts] = drive.command_at_rest(t, r)
    if drive.elastic:  # each spring stretched by T/K: pay-out −T/K from the home length
        stiffness = model.tendon_stiffness[cables]
        for i in range(m):
            data.qpos[_qpos_adr(model, f"winch_{i + 1}")] = -t[i] / stiffness[i]
    elif drive.has_spool:  # inextensible cables on spools: pay out until each limit holds T
        _solve_slack_payouts(model, data, ctrl, t)
    data.ctrl[:] = ctrl
    data.qvel[:] = 0.0
    net = _net_force(model, data)
    residual = float(np.max(np.abs(net)))
    if not residual <= HOME_RESIDUAL_TOL:
        raise HomeInfeasible(
            f"{where}: the keyframe leaves a net generalised force of {residual:.3g} (largest at "
            f"DOF {int(np.argmax(np.abs(net)))}), above {HOME_RESIDUAL_TOL} N"
        )
    return HomeSolution(
        qpos=data.qpos.copy(),
        ctrl=ctrl,
        tensions=t,
        residual=residual,
        wrench_residual=float(sol.residual),
        cable_length=np.asarray(info.home_cable_length, dtype=float),
        structure_matrix=W,
        mocap_pos=data.mocap_pos.copy(),
        mocap_quat=data.mocap_quat.copy(),
    )


def _solve_slack_payouts(
    model: mujoco.MjModel, data: mujoco.MjData, ctrl: np.ndarray, t: np.ndarray
) -> None:
    """Pay-outs s at which the tendon-limit forces equal ``t`` (Newton, finite-difference
    Jacobian).

    The forces are the limits' *static* forces, at zero acceleration (``mj_constraintUpdate`` at
    qacc = 0): those the keyframe's equilibrium holds, a smooth function of the pay-outs. The
    tension sensors read the constraint solver's answer instead, which at a pose a little off
    equilibrium stops within its tolerance (opt.tolerance) after zero or one iteration — a
    function with steps of ~1e-7 N, on which Newton's method stalls there (it left IPAnema's
    keyframe 5.7e-7 N off balance)."""
    m = len(t)
    adrs = np.array([_qpos_adr(model, f"winch_{i}") for i in range(1, m + 1)])
    tendons = np.array([model.tendon(f"cable_{i}").id for i in range(1, m + 1)])
    data.ctrl[:] = ctrl
    data.qvel[:] = 0.0
    s = np.full(m, -1e-6)  # slightly past the limit: every limit active

    def force(x: np.ndarray) -> np.ndarray:
        data.qpos[adrs] = x
        mujoco.mj_forward(model, data)
        mujoco.mj_constraintUpdate(model, data, -data.efc_aref.copy(), None)  # qacc = 0
        limit = data.efc_type == mujoco.mjtConstraint.mjCNSTR_LIMIT_TENDON
        out = np.zeros(m)
        for row in np.flatnonzero(limit):
            out[tendons == data.efc_id[row]] += abs(float(data.efc_force[row]))
        return out

    # Newton's method, keeping the best iterate: it converges quadratically down to the
    # rounding of the forces (a tendon length's last bit, ~eps·L, times the limit's stiffness:
    # ~1e-8 N for the shipped winch robots) and wanders at that level afterwards
    best, best_err, previous = s, np.inf, np.inf
    for _ in range(_SLACK_MAX_ITER):
        residual = force(s) - t
        err = float(np.max(np.abs(residual)))
        if err < best_err:
            best, best_err = s, err
        if err < _SLACK_TOL or (err < _SLACK_ROUNDING and err > 0.5 * previous):
            break  # done, or at the forces' rounding, where a step no longer halves the error
        previous = err
        jac = np.empty((m, m))
        for k in range(m):
            ds = np.zeros(m)
            ds[k] = _SLACK_FD
            jac[:, k] = (force(s + ds) - force(s - ds)) / (2 * _SLACK_FD)
        s = s - np.linalg.solve(jac, residual)
    data.qpos[adrs] = best
