"""The robot's side of the compiled loop: its state (what :meth:`cablesim.Robot.state` returns)
and one control period of stepping (what :meth:`cablesim.Robot.step` does), as numba kernels on
views of the robot's ``MjModel``/``MjData`` arrays.

:func:`robot_params` gathers, once, the ids, addresses and array views the kernels read;
:func:`read_state` fills a :class:`~cablesim.compiled.buffers.KState`; :func:`step_period` sets
the command, runs the acceleration stage, notes the tensions the command produces and advances
the physics steps of one period with the step hook before every ``mj_step1``. The sequence of
MuJoCo calls is the Python robot's, call for call.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any, NamedTuple

import mujoco
import numpy as np
from numba import literally, njit

from cablesim.compiled import mjapi
from cablesim.compiled.dispatch import call_drive_state, call_drive_tension, call_hook, drive_kind
from cablesim.compiled.linalg import solve_in_place
from cablesim.compiled.swivel import swivel_length_ids
from cablesim.plugins import _resolve

if TYPE_CHECKING:
    from cablesim.robot import Robot

__all__ = [
    "TASK_CODES",
    "RobotParams",
    "acceleration_stage",
    "drive_kernels",
    "read_state",
    "read_state_kernel",
    "robot_params",
    "step_period",
    "update_tensions",
]

#: ``cablesim_task`` → the code the kernels branch on (1 and 3: the platform does not turn)
TASK_CODES = {"planar": 0, "planar_translational": 1, "spatial": 2, "spatial_translational": 3}
_TWO_PI = 2 * math.pi
_INTEGRATOR_CODES = {
    int(mujoco.mjtIntegrator.mjINT_RK4): 0,
    int(mujoco.mjtIntegrator.mjINT_EULER): 1,
}  # anything else: mj_implicit, as Robot.step


class RobotParams(NamedTuple):
    """The ids, constants and array views the kernels read (built by :func:`robot_params`); the
    MuJoCo arrays alias the model's and data's memory."""

    model: Any
    data: Any
    drive: Any
    drive_params: Any
    gear_sign: Any
    tension_needs_acceleration: Any
    task: Any
    tendons: Any
    anchors: Any
    attachments: Any
    center_site: Any
    platform_body: Any
    platform_dofs: Any
    task_rows: Any
    winch_qpos: Any
    winch_dof: Any
    passive_qpos: Any
    passive_dof: Any
    reference_length: Any
    winch_radius: Any
    actuators: Any
    sensor_adr: Any
    group_of: Any
    group_site: Any
    group_body: Any
    integrator: Any
    qpos: Any
    qvel: Any
    qacc: Any
    site_xpos: Any
    xquat: Any
    ten_length: Any
    ten_velocity: Any
    ten_J: Any
    jq_source: Any
    jq_row: Any
    jq_column: Any
    chain_dofs: Any
    task_velocity_rows: Any
    ctrl: Any
    sensordata: Any
    tendon_stiffness: Any
    tendon_lengthspring: Any
    tendon_armature: Any
    tendon_damping: Any
    jac6: Any
    jacp: Any
    jacp_dot: Any
    tension_now: Any
    jq: Any
    jt: Any
    warnings: Any
    point: Any
    swivel_rows: Any
    swivel_tendons: Any
    swivel_first_sites: Any
    swivel_anchors: Any
    velocity6: Any
    jq_row_jt: Any
    cable_rates: Any
    lu: Any
    inverse: Any
    gram: Any


def _owner(cls: type, name: str) -> type:
    """The class of ``cls``'s MRO whose body defines ``name``."""
    return next(c for c in cls.__mro__ if name in c.__dict__)


def drive_kernels(drive: Any) -> tuple[Any, Any]:
    """(tension kernel, motor-state kernel) of ``drive`` (its ``tension_kernel`` and
    ``motor_kernel``, resolved; :mod:`cablesim.compiled.drive_kernels`).

    Raises:
        ValueError: the drive has no tension kernel, or a subclass changed a law
            (``tension``, ``motor_angle``, ``motor_rate``, ``rest_length``) below the class
            that gives its kernel; the message says which.
        PluginError: a ``"module:attribute"`` reference cannot be imported.
    """
    cls = type(drive)
    if drive.tension_kernel is None:
        raise ValueError(f"no compiled kernel for the {drive} drive (a plug-in drive)")
    laws = {
        "tension_kernel": ("tension",),
        "motor_kernel": ("motor_angle", "motor_rate", "rest_length"),
    }
    for kernel, methods in laws.items():
        for method in methods:
            if not issubclass(_owner(cls, kernel), _owner(cls, method)):
                raise ValueError(
                    f"no compiled kernel for the {drive} drive ({_owner(cls, method).__name__}."
                    f"{method} is newer than its {kernel})"
                )
    # read from the class body: a numba function is a descriptor, which an instance would bind
    tension = _owner(cls, "tension_kernel").__dict__["tension_kernel"]
    motor = _owner(cls, "motor_kernel").__dict__["motor_kernel"]
    tension = _resolve(tension, f"the {drive} drive's tension_kernel")
    motor = _resolve(motor, f"the {drive} drive's motor_kernel")
    return tension, motor


def _jq_pattern(
    model: Any, tendons: np.ndarray, dof_column: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(source, row, column), int64 arrays: the entries of the sparse ``data.ten_J`` (indices into
    it) that land in the cable Jacobian's platform columns ``jq[row, column]``, in the order the
    rows and their nonzeros come. The pattern is the model's (``ten_J_rownnz``, ``ten_J_rowadr``,
    ``ten_J_colind``): fixed for the model's life, so the entries of ``jq`` outside it stay at
    the zero they start at."""
    source, row, column = [], [], []
    for i, tendon in enumerate(np.asarray(tendons, dtype=np.int64)):
        adr = int(model.ten_J_rowadr[tendon])
        for k in range(int(model.ten_J_rownnz[tendon])):
            col = int(dof_column[int(model.ten_J_colind[adr + k])])
            if col >= 0:
                source.append(adr + k)
                row.append(i)
                column.append(col)
    return (
        np.asarray(source, dtype=np.int64),
        np.asarray(row, dtype=np.int64),
        np.asarray(column, dtype=np.int64),
    )


def _chain_dofs(model: Any, site: int) -> np.ndarray:
    """The dofs, ascending, whose columns of ``mj_jacSite`` at ``site`` can be nonzero: those of
    the site's body and its ancestors (``mj_jac`` zeroes every other column and walks this
    chain, from the first body with dofs up ``dof_parentid``)."""
    body = int(model.site_bodyid[site])
    while body and not model.body_dofnum[body]:
        body = int(model.body_parentid[body])
    dofs = []
    if body:
        i = int(model.body_dofadr[body] + model.body_dofnum[body] - 1)
        while i >= 0:
            dofs.append(i)
            i = int(model.dof_parentid[i])
    return np.asarray(sorted(dofs), dtype=np.int64)


def robot_params(robot: Robot) -> RobotParams:
    """The constants and array views the kernels read. The views alias MuJoCo's memory: the
    kernels see every change the physics makes.

    Raises:
        ValueError: the robot's drive has no compiled kernels (:func:`drive_kernels`).
        TypeError: a drive kernel is not an ``@numba.njit`` function.
    """
    model, data = robot.model, robot.data
    m = robot.n_cables
    drive = drive_kind(*drive_kernels(robot.drive))
    task = TASK_CODES[robot.task]
    k = robot.kernel_ids()
    dof_col = np.full(model.nv, -1, dtype=np.int64)
    for j, dof in enumerate(k["platform_dofs"]):
        dof_col[int(dof)] = j
    rows = list(robot.task_kind.wrench_rows)
    winch_qpos, winch_dof, sensor_adr = k["winch_qpos"], k["winch_dof"], k["limit_sensor_adr"]
    actuators = k["actuators"]
    groups = k["rate_groups"]
    group_of = np.zeros(m, dtype=np.int64)
    group_site = np.zeros(len(groups), dtype=np.int64)
    group_body = np.zeros(len(groups), dtype=np.int64)
    for g, (site, body, cables) in enumerate(groups):
        group_site[g] = site
        group_body[g] = body
        group_of[cables] = g
    ids = k["tendons"]
    swivel_rows, swivel_tendons, swivel_first, swivel_anchors = swivel_length_ids(robot)
    integrator = _INTEGRATOR_CODES.get(int(model.opt.integrator), 2)
    jq_source, jq_row, jq_column = _jq_pattern(model, ids, dof_col)
    chain = _chain_dofs(model, int(k["center_site"]))
    pdofs = np.asarray(k["platform_dofs"], dtype=np.int64)
    # the task velocity's rows of the centre's velocity [v; ω] where the platform's dofs are the
    # chain's, in its order (the same sums), else empty (summed on their own)
    same = pdofs.shape == chain.shape and bool(np.all(pdofs == chain))
    task_velocity_rows = np.asarray(rows if same else [], dtype=np.int64)
    return RobotParams(
        model=np.uint64(model._address),
        data=np.uint64(data._address),
        drive=np.int64(drive),  # the drive's kind code (dispatch.drive_kind), for callers
        drive_params=robot.drive.kernel_params(model, data, robot.binding),
        gear_sign=float(robot.drive.gear_sign),
        tension_needs_acceleration=bool(robot.drive.tension_needs_acceleration),
        task=np.int64(task),
        tendons=ids,
        anchors=k["anchors"],
        attachments=k["attachments"],
        center_site=np.int64(k["center_site"]),
        platform_body=np.int64(k["platform_body"]),
        platform_dofs=k["platform_dofs"],
        task_rows=np.asarray(rows, dtype=np.int64),  # task rows of [jacp; jacr]
        winch_qpos=winch_qpos,
        winch_dof=winch_dof,
        passive_qpos=k["passive_qpos"],
        passive_dof=k["passive_dof"],
        reference_length=np.asarray(
            robot.reference_length if robot.reference_length is not None else np.zeros(m),
            dtype=np.float64,
        ),
        winch_radius=float(robot.winch_radius or 0.0),
        actuators=actuators,
        sensor_adr=sensor_adr,
        group_of=group_of,
        group_site=group_site,
        group_body=group_body,
        integrator=np.int64(integrator),
        # live views of MuJoCo's arrays
        qpos=data.qpos,
        qvel=data.qvel,
        qacc=data.qacc,
        site_xpos=data.site_xpos,
        xquat=data.xquat,
        ten_length=data.ten_length,
        ten_velocity=data.ten_velocity,
        ten_J=data.ten_J,
        jq_source=jq_source,  # ten_J entries → jq[jq_row, jq_column] (_jq_pattern)
        jq_row=jq_row,
        jq_column=jq_column,
        chain_dofs=chain,  # the dofs that move the centre site (_chain_dofs)
        task_velocity_rows=task_velocity_rows,
        ctrl=data.ctrl,
        sensordata=data.sensordata,
        tendon_stiffness=model.tendon_stiffness,
        tendon_lengthspring=model.tendon_lengthspring,
        tendon_armature=model.tendon_armature,
        tendon_damping=model.tendon_damping,
        # work arrays
        jac6=np.zeros((6, model.nv)),  # [jacp; jacr] of the platform centre (C order: rows)
        jacp=np.zeros((3, model.nv)),  # jacp of a rate group
        jacp_dot=np.zeros((3, model.nv)),  # jacp_dot of a rate group
        tension_now=np.zeros(m),  # tensions under the current command
        # the cables' rows of ten_J, platform columns (only jq_pattern's entries are written)
        jq=np.zeros((m, len(k["platform_dofs"]))),
        jt=np.zeros((6, len(k["platform_dofs"]))),  # the task Jacobian
        warnings=data.warning.number,  # warning counters (int32, strided view)
        point=np.zeros(3),  # an attachment point
        # cables over swivel pulleys: their rows, tendons, first path sites and anchor sites
        swivel_rows=swivel_rows,
        swivel_tendons=swivel_tendons,
        swivel_first_sites=swivel_first,
        swivel_anchors=swivel_anchors,
        velocity6=np.zeros(6),  # [v; ω] of the centre site [m/s, rad/s]
        jq_row_jt=np.zeros(6),  # a row of jq jtᵀ
        cable_rates=np.zeros((2, m)),  # L̇ [m/s], L̈ [m/s²] of each cable (rigid pulleys)
        # ≤ 6×6 matrices of the cable Jacobian: LU factors, an inverse, a Gram matrix
        lu=np.zeros((6, 6)),
        inverse=np.zeros((6, 6)),
        gram=np.zeros((6, 6)),
    )


@njit(cache=True)
def _inverse(a: np.ndarray, n: int, out: np.ndarray) -> None:
    """a[:n, :n]⁻¹ into out[:n, :n]: the adjugate over the determinant for 2×2 and 3×3 (the
    planar robots' task Jacobians and Gram matrices: no LAPACK call and no allocation per
    period), LAPACK otherwise."""
    if n == 2:
        det = a[0, 0] * a[1, 1] - a[0, 1] * a[1, 0]
        out[0, 0] = a[1, 1] / det
        out[0, 1] = -a[0, 1] / det
        out[1, 0] = -a[1, 0] / det
        out[1, 1] = a[0, 0] / det
        return
    if n == 3:
        c00 = a[1, 1] * a[2, 2] - a[1, 2] * a[2, 1]
        c01 = a[1, 2] * a[2, 0] - a[1, 0] * a[2, 2]
        c02 = a[1, 0] * a[2, 1] - a[1, 1] * a[2, 0]
        det = a[0, 0] * c00 + a[0, 1] * c01 + a[0, 2] * c02
        out[0, 0] = c00 / det
        out[1, 0] = c01 / det
        out[2, 0] = c02 / det
        out[0, 1] = (a[0, 2] * a[2, 1] - a[0, 1] * a[2, 2]) / det
        out[1, 1] = (a[0, 0] * a[2, 2] - a[0, 2] * a[2, 0]) / det
        out[2, 1] = (a[0, 1] * a[2, 0] - a[0, 0] * a[2, 1]) / det
        out[0, 2] = (a[0, 1] * a[1, 2] - a[0, 2] * a[1, 1]) / det
        out[1, 2] = (a[0, 2] * a[1, 0] - a[0, 0] * a[1, 2]) / det
        out[2, 2] = (a[0, 0] * a[1, 1] - a[0, 1] * a[1, 0]) / det
        return
    out[:n, :n] = np.linalg.inv(np.ascontiguousarray(a[:n, :n]))


@njit(cache=True, inline="always")
def _positive_zero(v: float) -> bool:
    """Whether ``v`` is +0.0 (not −0.0)."""
    return v == 0.0 and math.copysign(1.0, v) > 0.0


@njit(cache=True)
def _free_platform_solve(b: np.ndarray, a: np.ndarray, n: int, rows: int, x: np.ndarray) -> bool:
    """x[:rows] = b[:rows] a[:n, :n]⁻¹ as :func:`_solve_right`'s elimination of every column of
    aᵀ gives it, bit for bit, by the elimination of a's last three columns alone, where that
    is exact; returns False (x partly written) where it is not.

    It is exact when n = 6, a = [[I₃, 0], [0, B]] exactly (ones on the diagonal, every zero
    +0.0: the task Jacobian of a free platform whose centre is its body's origin), b is finite,
    its first three columns hold no zero and its last three no −0.0, and the solution is
    finite. The whole elimination's steps k < 3 then take no pivot (every |a[i, k]| is 0 < 1),
    their multipliers are +0.0 and each of their updates subtracts a ±0.0 product from a
    nonzero or +0.0 value (no change); its back substitution of rows i < 3 subtracts ±0.0
    products from b[:, i] (nonzero) and divides by 1.0 (no change either). What is left is
    x[:, :3] = b[:, :3] and the elimination of Bᵀ on b[:, 3:]: the operations of
    :func:`cablesim.compiled.linalg.solve_in_place` (partial pivoting, rows swapped whole) in
    their order, Bᵀ's factors and each right-hand side held in scalars."""
    if n != 6:
        return False
    for i in range(3):
        if a[i, i] != 1.0:
            return False
        for j in range(6):
            if j != i and not (_positive_zero(a[i, j]) and _positive_zero(a[j, i])):
                return False
    # Bᵀ, row by row
    u00, u01, u02 = a[3, 3], a[4, 3], a[5, 3]
    u10, u11, u12 = a[3, 4], a[4, 4], a[5, 4]
    u20, u21, u22 = a[3, 5], a[4, 5], a[5, 5]
    # step 0: the pivot row of column 0 (the first largest), swapped to row 0
    p0 = 0
    big = abs(u00)
    if abs(u10) > big:
        big = abs(u10)
        p0 = 1
    if abs(u20) > big:
        p0 = 2
    if p0 == 1:
        u00, u01, u02, u10, u11, u12 = u10, u11, u12, u00, u01, u02
    elif p0 == 2:
        u00, u01, u02, u20, u21, u22 = u20, u21, u22, u00, u01, u02
    f10 = u10 / u00
    u11 -= f10 * u01
    u12 -= f10 * u02
    f20 = u20 / u00
    u21 -= f20 * u01
    u22 -= f20 * u02
    # step 1: column 1's pivot among rows 1 and 2
    p1 = 2 if abs(u21) > abs(u11) else 1
    if p1 == 2:
        u11, u12, u21, u22 = u21, u22, u11, u12
    f21 = u21 / u11
    u22 -= f21 * u12
    for r in range(rows):
        t0, t1, t2 = b[r, 0], b[r, 1], b[r, 2]
        c0, c1, c2 = b[r, 3], b[r, 4], b[r, 5]
        if t0 == 0.0 or t1 == 0.0 or t2 == 0.0:
            return False
        if (
            (c0 == 0.0 and not _positive_zero(c0))
            or (c1 == 0.0 and not _positive_zero(c1))
            or (c2 == 0.0 and not _positive_zero(c2))
        ):
            return False
        if not (
            math.isfinite(t0 + t1 + t2)
            and math.isfinite(c0)
            and math.isfinite(c1)
            and math.isfinite(c2)
        ):
            return False
        if p0 == 1:
            c0, c1 = c1, c0
        elif p0 == 2:
            c0, c2 = c2, c0
        c1 -= f10 * c0
        c2 -= f20 * c0
        if p1 == 2:
            c1, c2 = c2, c1
        c2 -= f21 * c1
        c2 = c2 / u22
        c1 = (c1 - u12 * c2) / u11
        c0 = ((c0 - u01 * c1) - u02 * c2) / u00
        if not (math.isfinite(c0) and math.isfinite(c1) and math.isfinite(c2)):
            return False
        x[r, 0] = t0
        x[r, 1] = t1
        x[r, 2] = t2
        x[r, 3] = c0
        x[r, 4] = c1
        x[r, 5] = c2
    return True


@njit(cache=True)
def _solve_right(
    b: np.ndarray, a: np.ndarray, n: int, rows: int, x: np.ndarray, lu: np.ndarray
) -> None:
    """x[:rows] = b[:rows] a[:n, :n]⁻¹ (x a = b, row by row), as ``np.linalg.solve(a.T, b.T).T``
    computes it: aᵀ xᵀ = bᵀ by :func:`cablesim.compiled.linalg.solve_in_place` on a copy of aᵀ
    in ``lu`` (≥ n×n, overwritten) and the transposed view of ``x``; no LAPACK call, no
    allocation. A free platform's task Jacobian takes the same operations' shortcut of
    :func:`_free_platform_solve` where it is exact."""
    if _free_platform_solve(b, a, n, rows, x):
        return
    for i in range(n):
        for j in range(n):
            lu[i, j] = a[j, i]  # aᵀ
    for r in range(rows):
        for i in range(n):
            x[r, i] = b[r, i]
    solve_in_place(lu, n, x[:rows, :n].T)


@njit(cache=True, inline="always")
def _jacobian(rp: Any, nt: int, jac_out: np.ndarray) -> None:
    """J (m, nt) from ten_J and the task Jacobian held in rp.jt[:nt]: J jt = jq."""
    ten_J, source, jq_row, jq_column = rp.ten_J, rp.jq_source, rp.jq_row, rp.jq_column
    jq, jt = rp.jq, rp.jt
    m = jq.shape[0]
    npd = jq.shape[1]
    # the model's sparsity pattern of ten_J, resolved once (robot_params): jq's other entries
    # hold the zeros they were made with
    for k in range(source.shape[0]):
        jq[jq_row[k], jq_column[k]] = ten_J[source[k]]
    if nt == npd and nt > 3:
        # J = jq jt⁻¹ by an LU solve in place (a spatial platform: 6×6, every period)
        _solve_right(jq, jt, nt, m, jac_out, rp.lu)
        return
    inv = rp.inverse
    if nt == npd:
        # J = jq jt⁻¹
        _inverse(jt, nt, inv)
        for i in range(m):
            for a in range(nt):
                s = 0.0
                for b in range(npd):
                    s += jq[i, b] * inv[b, a]
                jac_out[i, a] = s
        return
    # more platform DOFs than task coordinates: J = jq jtᵀ (jt jtᵀ)⁻¹
    gram = rp.gram
    for a in range(nt):
        for b in range(nt):
            s = 0.0
            for c in range(npd):
                s += jt[a, c] * jt[b, c]
            gram[a, b] = s
    _inverse(gram, nt, inv)
    jqjt = rp.jq_row_jt  # (jq jtᵀ)[i, :nt], once per cable
    for i in range(m):
        for b in range(nt):
            s = 0.0
            for c in range(npd):
                s += jq[i, c] * jt[b, c]
            jqjt[b] = s
        for a in range(nt):
            s = 0.0
            for b in range(nt):
                s += jqjt[b] * inv[b, a]
            jac_out[i, a] = s


@njit(inline="always")
def _tensions_now(rp: Any, drive: int) -> None:
    # rp.tension_now ← the tensions [N] (update_tensions), inlined: ``drive`` is a compile-time
    # constant of the caller
    call_drive_tension(drive, rp, rp.drive_params, rp.tension_now)


@njit
def update_tensions(rp: Any, drive: int) -> None:
    """rp.tension_now ← the tensions [N] at the current state and command
    (Robot._update_tension_now; pulley drives need the acceleration stage first), by the
    tension kernel of the drive of kind ``drive`` (:func:`cablesim.compiled.dispatch.drive_kind`,
    a compile-time constant). Not cached on disk (the cached loops compile it in): called from
    Python with a plug-in drive's kind, which means nothing in another process, it must not
    leave machine code there; a plug-in drive's loop calls a copy compiled in memory
    (:func:`cablesim.compiled.dispatch.loop_for`)."""
    literally(drive)
    _tensions_now(rp, drive)


@njit(cache=True, inline="always")
def acceleration_stage(rp: Any) -> None:
    """The acceleration stage at the current state and command (Robot._ensure_acceleration)."""
    mp, dp = rp.model, rp.data
    mjapi.mj_fwdActuation(mp, dp)
    mjapi.mj_fwdAcceleration(mp, dp)
    mjapi.mj_fwdConstraint(mp, dp)
    mjapi.mj_sensorAcc(mp, dp)
    mjapi.mj_checkAcc(mp, dp)


@njit(cache=True, inline="always")
def _swivel_lengths(rp: Any, lengths: np.ndarray) -> None:
    """The wrapped lengths l = r_p β + l_f [m] of the cables over swivel pulleys into
    ``lengths`` (SwivelLengths): the tendon's length less its straight upstream segment."""
    xpos, ten_length = rp.site_xpos, rp.ten_length
    first, anchors = rp.swivel_first_sites, rp.swivel_anchors
    for j in range(rp.swivel_rows.shape[0]):
        d0 = xpos[first[j], 0] - xpos[anchors[j], 0]
        d1 = xpos[first[j], 1] - xpos[anchors[j], 1]
        d2 = xpos[first[j], 2] - xpos[anchors[j], 2]
        upstream = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
        lengths[rp.swivel_rows[j]] = ten_length[rp.swivel_tendons[j]] - upstream


@njit(cache=True, inline="always")
def _wrapped_angle(angle: float) -> float:
    """(angle + π) mod 2π − π [rad], with Python's sign convention for the modulo, bit for bit.
    On (0, 2π) the modulo is its argument itself (``fmod`` is exact, and the result keeps its
    sign), so its call is skipped there: for every angle in (−π, π), a planar platform's yaw
    but where it turns past ±π."""
    shifted = angle + math.pi
    if not (0.0 < shifted < _TWO_PI):
        shifted = shifted % _TWO_PI
    return shifted - math.pi


@njit(inline="always")
def read_state(rp: Any, st: Any, with_tension: bool, time: float, drive: int) -> None:
    """Fill ``st`` (a KState) as ``Robot.state(tension=with_tension)`` does at simulation time
    ``time`` [s] (MuJoCo's ``data.time``, which the caller tracks); the kinematics of the
    current state must be fresh (after ``mj_step1``). ``drive``: the drive's kind code
    (``rp.drive``), a compile-time constant in the caller (``literally``), as for
    :func:`update_tensions`; from Python, :func:`read_state_kernel`.

    Inlined into its caller, as :func:`step_period`: a call would pass ``rp`` by value. The
    stores into ``st``'s fields then sit in the loop kernel, which reaches ``st`` by unpacking
    its borrowed argument tuple, and numba (0.68) would drop them as dead
    (:mod:`cablesim.compiled.array_stores` keeps them; its test shows the case)."""
    mp, dp = rp.model, rp.data
    task = rp.task
    anchors, attach, center, body = rp.anchors, rp.attachments, rp.center_site, rp.platform_body
    pdofs, rows = rp.platform_dofs, rp.task_rows
    qpos, qvel, xpos, xquat = rp.qpos, rp.qvel, rp.site_xpos, rp.xquat
    jac6, jt = rp.jac6, rp.jt
    m = anchors.shape[0]
    npd = pdofs.shape[0]
    mjapi.mj_jacSite(mp, dp, jac6[:3].ctypes.data, jac6[3:].ctypes.data, center)
    nt = rows.shape[0]
    for a in range(nt):
        for c in range(npd):
            jt[a, c] = jac6[rows[a], pdofs[c]]
    # [v; ω] = jac6 qvel over the dofs that move the centre: the other columns are +0.0, and a
    # sum from +0.0 is never −0.0, so leaving their ±0.0 terms out changes no bit
    chain, v6 = rp.chain_dofs, rp.velocity6
    for a in range(6):
        s = 0.0
        for c in range(chain.shape[0]):
            j = chain[c]
            s += jac6[a, j] * qvel[j]
        v6[a] = s
    tv_rows = rp.task_velocity_rows
    if tv_rows.shape[0] == nt:
        # the platform's dofs are the chain's, in its order: the task velocity's sums are these
        for a in range(nt):
            st.task_velocity[a] = v6[tv_rows[a]]
    else:
        for a in range(nt):
            s = 0.0
            for c in range(npd):
                s += jt[a, c] * qvel[pdofs[c]]
            st.task_velocity[a] = s
    _jacobian(rp, nt, st.jacobian)
    for i in range(m):
        s = 0.0
        for a in range(nt):
            s += st.jacobian[i, a] * st.task_velocity[a]
        st.cable_velocity[i] = s
        d0 = xpos[attach[i], 0] - xpos[anchors[i], 0]
        d1 = xpos[attach[i], 1] - xpos[anchors[i], 1]
        d2 = xpos[attach[i], 2] - xpos[anchors[i], 2]
        st.cable_length[i] = math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
    _swivel_lengths(rp, st.cable_length)
    call_drive_state(drive, rp, rp.drive_params, st)
    for a in range(3):
        st.position[a] = xpos[center, a]
    if task == 0:
        yaw = 2.0 * math.atan2(xquat[body, 3], xquat[body, 0])
        st.task_position[0] = st.position[0]
        st.task_position[1] = st.position[1]
        st.task_position[2] = _wrapped_angle(yaw)
    elif task == 1:
        st.task_position[0] = st.position[0]
        st.task_position[1] = st.position[1]
    else:
        for a in range(3):
            st.task_position[a] = st.position[a]
    for a in range(3):
        st.linear_velocity[a] = v6[a]
        st.angular_velocity[a] = v6[3 + a] if task != 1 and task != 3 else 0.0
    if task == 1 or task == 3:
        st.orientation[0] = 1.0
        st.orientation[1] = 0.0
        st.orientation[2] = 0.0
        st.orientation[3] = 0.0
    else:
        for a in range(4):
            st.orientation[a] = xquat[body, a]
    pq, pd = rp.passive_qpos, rp.passive_dof
    for j in range(pq.shape[0]):
        st.passive_joint_angle[j] = qpos[pq[j]]
        st.passive_joint_velocity[j] = qvel[pd[j]]
    if not rp.tension_needs_acceleration:
        _tensions_now(rp, drive)
        st.tension[:] = rp.tension_now
    elif with_tension:
        acceleration_stage(rp)
        _tensions_now(rp, drive)
        st.tension[:] = rp.tension_now
    else:
        st.tension[:] = np.nan
    st.t[0] = time


@njit
def read_state_kernel(rp: Any, st: Any, with_tension: bool, time: float, drive: int) -> None:
    """:func:`read_state` as a kernel of its own, to call from Python (``drive`` an ``int``).
    Not cached on disk, as :func:`update_tensions`."""
    literally(drive)
    read_state(rp, st, with_tension, time, drive)


@njit(cache=True, inline="always")
def _advance(rp: Any) -> None:
    mp, dp = rp.model, rp.data
    integrator = rp.integrator
    if integrator == 0:
        mjapi.mj_RungeKutta(mp, dp, 4)
    elif integrator == 1:
        mjapi.mj_Euler(mp, dp)
    else:
        mjapi.mj_implicit(mp, dp)


@njit(inline="always")
def step_period(
    rp: Any,
    hook: int,
    hook_params: Any,
    command: np.ndarray,
    nstep: int,
    applied: np.ndarray,
    drive: int,
) -> bool:
    """Robot.step(command, nstep) from fresh kinematics: the tensions the command produces at
    the period's start go to ``applied`` [N], shape (m,). Returns False when the state became
    non-finite (Robot.step raises SimulationDiverged there). ``hook``, ``drive``: the step hook's
    and the drive's kind codes (:mod:`cablesim.compiled.dispatch`), compile-time constants.

    Inlined into its caller (numba's ``inline="always"``): a call passes ``rp`` by value, its
    arrays flattened into hundreds of arguments, which cost ~0.7 µs per period (5 % of an
    ``mj_step``) on the machine the profile ran on."""

    mp, dp = rp.model, rp.data
    actuators = rp.actuators
    ctrl = rp.ctrl
    for i in range(actuators.shape[0]):
        ctrl[actuators[i]] = command[i]
    acceleration_stage(rp)
    _tensions_now(rp, drive)
    applied[:] = rp.tension_now
    _advance(rp)
    for _ in range(nstep - 1):
        call_hook(hook, hook_params)
        mjapi.mj_step1(mp, dp)
        acceleration_stage(rp)
        _advance(rp)
    call_hook(hook, hook_params)
    mjapi.mj_step1(mp, dp)
    qpos, qvel = rp.qpos, rp.qvel
    for j in range(qpos.shape[0]):
        if not math.isfinite(qpos[j]):
            return False
    for j in range(qvel.shape[0]):
        if not math.isfinite(qvel[j]):
            return False
    return True
