"""The pre-flight check of a run: where the reference leaves the frame, the wrench-feasible set or
the interference-free set, and whether it starts at the initial pose — found before stepping.

The reference is sampled at control instants spread evenly over the run, one per
:data:`SAMPLE_SPACING` of its duration and at most :data:`PREFLIGHT_SAMPLES`
(:data:`PASSIVE_SAMPLES` for a platform on a passive mechanism; every instant for shorter runs);
where a condition changes between two samples, every control instant between them is evaluated,
so a reported time is the first control instant at which the condition holds (the run's own
clock). An excursion shorter than the sample spacing can be missed.

At each sampled instant the platform is placed at the reference pose at rest and must sustain the
wrench M a − g of the reference's acceleration a (M the task-space inertia, g the weight; the
velocity-product terms are left out, as in ``cablesim workspace --accel``) with tensions in the
run's bounds: the controller's ``[controller.tension]`` t_min and t_max, capped at the cables'
rating (:func:`~cablesim.workspace.default_tension_max`). The test is
:class:`~cablesim.workspace.FeasibilityChecker`'s exact tension margin, the one ``cablesim
workspace`` maps.
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import mujoco
import numpy as np

from cablesim.control.tension_solution import BOUND_TOL
from cablesim.exceptions import CablesimError
from cablesim.tasks import TASKS
from cablesim.trajectories.base import points_at
from cablesim.workspace.compute import default_tension_max, frame_bounds
from cablesim.workspace.feasibility import FeasibilityChecker
from cablesim.workspace.geometry import (
    GRID_DIM,
    TASK_ROWS,
    WorkspaceGeometry,
    structure_matrices,
    task_dynamics_mujoco,
)
from cablesim.workspace.interference import InterferenceModel, rotations_from_quaternions

if TYPE_CHECKING:
    from cablesim.robot import Robot
    from cablesim.scenario import Scenario
    from cablesim.state import RobotState

__all__ = [
    "KINDS",
    "NUMPY_POSE_CABLES",
    "PASSIVE_SAMPLES",
    "PREFLIGHT_SAMPLES",
    "SAMPLE_SPACING",
    "START_ANGLE_TOL",
    "START_TOL",
    "PreflightFailed",
    "PreflightIssue",
    "PreflightReport",
    "preflight_check",
    "tension_limits",
]

#: most control instants sampled along the reference: 3–5 µs each (the reference at all of them
#: by its ``evaluate_many``, ~0.6 µs each of that; instant by instant its ``evaluate`` cost ~8 µs
#: each: kntu_lspb_qp, 2 loaded cores) plus ~1.5 ms of set-up; a run longer than
#: 250 × SAMPLE_SPACING gets these
PREFLIGHT_SAMPLES = 250
#: the same for a platform carried by a passive mechanism (``cddr_scara``), where every sample
#: needs the mechanism's inverse kinematics and mass matrix from MuJoCo (~20 µs each)
PASSIVE_SAMPLES = 50
#: time between two samples of a shorter run [s]: 40 samples a second, 1/40 of the shortest seed
#: motion (1 s), half the spacing of the SCARA's 50 samples on its 2.5 s runs (the check's cost
#: on the short seed runs: docs/performance.md); an excursion shorter than this can be missed
SAMPLE_SPACING = 0.025
#: poses × cables the interference test evaluates with numpy before it turns to its kernel
#: (methods "auto" and "cached"). On a warm run, looking the kernel up in numba's cache and
#: loading its machine code at the first call cost the check 140–330 ms of CPU more than numpy
#: (the check 271–467 ms against 129–167 ms, after the imports a run makes either way: the seed
#: papers' 13 scenarios, 168–1448 poses × cables, fresh processes, medians of 5, 2 cores;
#: ``tools/bench_preflight.py --interference``), while the numpy test costs 0.3–0.45 µs per pose
#: and cable beyond 1000 poses (0.07 µs without cable pairs) and the kernel ~0.04 µs. 140 ms
#: buy ~300 000 poses × cables of numpy: a check within that pays less than the kernel's load,
#: and one beyond it at most twice the cheaper of the two
NUMPY_POSE_CABLES = 300_000
#: the reference starts at the initial pose when its position is within this [m]: the inverse
#: kinematics tolerance that placed the platform there
START_TOL = 1e-6
#: and its orientation within this angle [rad]
START_ANGLE_TOL = 1e-6
#: condition kind → what the reference leaves
KINDS = {
    "frame": "the frame",
    "wrench": "the wrench-feasible set",
    "interference": "the interference-free set",
}


#: Newton steps and tolerance [m, rad] of the passive mechanism's inverse kinematics (warm
#: started from the previous sample, it converges quadratically in 2–3 steps; the robot's own
#: inverse kinematics allows 50 steps too)
_IK_ITERATIONS = 50
_IK_TOL = 1e-12


class PreflightFailed(CablesimError):
    """``strict``: the pre-flight check found problems (nothing has been written)."""


@dataclass
class PreflightIssue:
    """One problem of the reference."""

    kind: str
    """"frame", "wrench", "interference", "start", or "unchecked" (the check could not run)"""
    t_start: float
    """first control instant at which it holds [s]"""
    t_end: float | None
    """first control instant at which it no longer holds [s]; None: until the end"""
    position: list[float]
    """the reference's task position at ``t_start``"""
    message: str


@dataclass
class PreflightReport:
    """What the pre-flight check found."""

    issues: list[PreflightIssue] = field(default_factory=list)
    samples: int = 0
    """control instants sampled (before the bisections)"""
    sample_step: float = 0.0
    """largest time between two samples [s]"""
    evaluations: int = 0
    """poses evaluated in all (samples and bisections)"""
    t_min: float = 0.0
    t_max: float = math.inf
    """tension bounds of the wrench test [N]"""
    wall_s: float = 0.0
    interference_method: str = ""
    """how the interference test was evaluated: "numba" (its kernel, for some poses) or "numpy"
    (the reference: for every pose of a check within :data:`NUMPY_POSE_CABLES`, or where the
    kernel was not to be compiled)"""
    interference_kernel_missing: bool = False
    """the check went beyond :data:`NUMPY_POSE_CABLES` and its kernel was not at hand (for
    "cached": its machine code not in numba's cache): numpy for the rest"""

    @property
    def warnings(self) -> list[str]:
        return [issue.message for issue in self.issues]

    def summary(self) -> dict[str, Any]:
        return {
            "warnings": self.warnings,
            "samples": self.samples,
            "sample_step_s": self.sample_step,
            "wall_time_s": self.wall_s,
            "issues": [
                {
                    "kind": i.kind,
                    "t_start_s": i.t_start,
                    "t_end_s": i.t_end,
                    "position": i.position,
                }
                for i in self.issues
            ],
        }

    def metadata(self) -> dict[str, str]:
        """Entries for the log's ``cablesim`` metadata record."""
        out = {
            "preflight.warnings": "\n".join(self.warnings),
            "preflight.samples": str(self.samples),
            "preflight.tension_bounds": f"{self.t_min!r},{self.t_max!r}",
        }
        for kind in (*KINDS, "start"):
            hits = [i for i in self.issues if i.kind == kind]
            out[f"preflight.{kind}"] = ";".join(
                f"{i.t_start!r}..{'end' if i.t_end is None else repr(i.t_end)}" for i in hits
            )
        return out


def tension_limits(scenario: Scenario, robot: Robot) -> tuple[float, np.ndarray]:
    """(t_min [N], t_max [N] shape (m,)) of the run: the controller's ``[controller.tension]``
    bounds capped at the cables' rating (t_min: the controller's default where the file sets
    none; t_max: the rating); a controller without a tension distribution: [0, rating]."""
    from cablesim.control.tension_options import TensionOptions

    rating = default_tension_max(robot)
    config = scenario.controller_config
    if "tension" not in config:
        return 0.0, rating
    table = config.get("tension")
    if not isinstance(table, Mapping):  # a plug-in's own field of that name: not a distribution
        return 0.0, rating
    given = dict(table)
    options = TensionOptions.from_dict(given)
    if "t_max" not in given:  # the controller's own default is no limit of the cables
        return float(options.t_min), rating
    return float(options.t_min), np.minimum(rating, float(options.t_max))


# --------------------------------------------------------------------------------- evaluation
def _skew_batch(c: np.ndarray) -> np.ndarray:
    z = np.zeros(c.shape[0])
    return np.stack(
        [
            np.stack([z, -c[:, 2], c[:, 1]], -1),
            np.stack([c[:, 2], z, -c[:, 0]], -1),
            np.stack([-c[:, 1], c[:, 0], z], -1),
        ],
        axis=1,
    )


class _Poses:
    """Evaluates the conditions at control instants k (batched numpy)."""

    def __init__(
        self,
        robot: Robot,
        trajectory: Any,
        period: float,
        z0: float,
        t_min: float,
        t_max: np.ndarray,
        method: str = "auto",
    ) -> None:
        self.robot, self.trajectory, self.period, self.z0 = robot, trajectory, period, z0
        self.task = robot.task
        self.geometry = WorkspaceGeometry.from_robot(robot)  # (resets the robot)
        self.interference = InterferenceModel.from_robot(robot)
        self.method = method
        # how the batches so far were evaluated; the kernel's method once asked for
        self.interference_method = "numba" if method == "numba" else "numpy"
        self.kernel_method: str | None = None
        # poses × cables still evaluated with numpy before the kernel (NUMPY_POSE_CABLES)
        self.numpy_left = {"numpy": math.inf, "numba": 0.0}.get(method, NUMPY_POSE_CABLES)
        self.kernel_missing = False
        self.checker = FeasibilityChecker(robot.n_cables, self.geometry.n_dof, t_min, t_max)
        anchors = self.geometry.anchors
        d = GRID_DIM[self.task]
        self.frame_low, self.frame_high = frame_bounds(anchors, d)
        self.evaluations = 0

    def points(self, ks: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(positions (N, 3), quaternions (N, 4), task accelerations (N, n), task positions
        (N, n_task)) of the reference at the control instants ks."""
        # all the instants at once (the trajectory's evaluate_many, or evaluate at each)
        points = points_at(self.trajectory, np.asarray(ks, dtype=float) * self.period)
        p, quat, a = points.position, points.orientation, points.acceleration
        alpha = points.angular_acceleration
        pos = np.empty((len(ks), 3))
        pos[:, : p.shape[1]] = p
        if p.shape[1] == 2:
            pos[:, 2] = self.z0
        if self.task == "planar":
            acc = np.column_stack([a[:, 0], a[:, 1], alpha[:, 2]])
            task = np.column_stack([p[:, 0], p[:, 1], points.yaw])
        elif not TASKS[self.task].rotates:
            d = TASKS[self.task].dim
            acc, task = a[:, :d], p[:, :d]
        else:
            acc, task = np.concatenate([a, alpha], axis=1), p
        return pos, quat, acc, task

    def _rotations(self, quat: np.ndarray) -> np.ndarray:
        if not TASKS[self.task].rotates:
            return np.broadcast_to(self.geometry.home_rotation, (len(quat), 3, 3))
        return rotations_from_quaternions(quat)

    def _structure(self, pos: np.ndarray, rot: np.ndarray) -> np.ndarray:
        return structure_matrices(self.geometry, pos, rot)[0]

    def _wrenches(
        self, pos: np.ndarray, rot: np.ndarray, quat: np.ndarray, acc: np.ndarray, task: np.ndarray
    ) -> np.ndarray:
        """M a − g per pose, shape (N, n); NaN where the passive mechanism cannot reach."""
        g = self.geometry
        rows = list(TASK_ROWS[self.task])
        if not g.passive:
            c = np.einsum("nij,j->ni", rot, g.com)
            sc = _skew_batch(c)
            ic = rot @ g.inertia @ rot.transpose(0, 2, 1)
            m = g.mass
            n = len(pos)
            full = np.zeros((n, 6, 6))
            full[:, :3, :3] = m * np.eye(3)
            full[:, :3, 3:] = -m * sc
            full[:, 3:, :3] = m * sc
            full[:, 3:, 3:] = ic - m * sc @ sc
            weight = m * g.gravity
            g_full = np.concatenate([np.broadcast_to(weight, (n, 3)), np.cross(c, weight)], 1)
            mass = full[:, rows][:, :, rows]
            return np.einsum("nij,nj->ni", mass, acc) - g_full[:, rows]
        out = np.full((len(pos), len(rows)), np.nan)
        data = self.robot.data
        for row in range(len(pos)):
            # the inverse kinematics starts from the last pose it reached (the previous sample,
            # close by along the reference), never from a failed attempt
            good = data.qpos.copy()
            try:
                if self.task == "spatial":
                    mass, grav = task_dynamics_mujoco(self.robot, task[row], quat[row])
                else:
                    mass, grav = self.passive_dynamics(task[row])
            except (ValueError, np.linalg.LinAlgError):
                data.qpos[:] = good  # out of the passive mechanism's reach: infeasible
                continue
            out[row] = mass @ acc[row] - grav
        return out

    def passive_dynamics(self, target: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(M, g) of a planar platform on a passive mechanism at task position ``target``, as
        :func:`~cablesim.workspace.task_dynamics_mujoco` computes them, without its set-up per
        call: Newton steps of the inverse kinematics from the current configuration (the previous
        sample's, close by), then MuJoCo's mass matrix and gravity forces there, without the
        tendon armature (it acts on the motors). The robot is left at the pose.

        Raises:
            ValueError: the mechanism cannot reach ``target``.
        """
        robot = self.robot
        model, data = robot.model, robot.data
        if not hasattr(self, "_jac"):
            self._jac = np.zeros((6, model.nv))
            self._jacp, self._jacr = self._jac[:3], self._jac[3:]
            self._step = np.zeros(model.nv)
            self._full = np.zeros((model.nv, model.nv))
            self._bias = np.zeros(model.nv)
            self._site = model.site("platform_center").id
            self._body = model.body("platform").id
            # views into the robot's MuJoCo data (its buffers stay put while the check runs)
            self._xpos = data.site_xpos[self._site]
            self._xquat = data.xquat[self._body]
            self._dofs = robot.kernel_ids()["platform_dofs"]
            self._all_dofs = np.array_equal(self._dofs, np.arange(model.nv))
            rows = np.array(TASK_ROWS[self.task], dtype=int)
            self._rows = rows
            self._jt_ix = np.ix_(rows, self._dofs)
            self._minv_jt = np.zeros((len(rows), model.nv))
            self._mq_ix = np.ix_(self._dofs, self._dofs)
            self._zero_armature = np.zeros_like(model.tendon_armature)
        dofs = self._dofs
        planar = self.task == "planar"
        tx, ty = float(target[0]), float(target[1])
        tyaw = float(target[2]) if planar else 0.0
        if self._all_dofs and self.task == "planar_translational":
            jt = self._newton_xy(tx, ty)
            if jt is None:
                raise ValueError(f"{robot.name}: task position {target} is not reachable")
        else:
            jt = self._newton(target, tx, ty, tyaw, planar)
        data.qvel[:] = 0.0
        armature = model.tendon_armature.copy()
        model.tendon_armature[:] = self._zero_armature
        try:
            mujoco.mj_makeM(model, data)
            if self._all_dofs:
                # the platform's dofs are all of them: M⁻¹ Jᵀ from MuJoCo's own factorisation
                mujoco.mj_factorM(model, data)
            else:
                mujoco.mj_fullM(model, data, self._full)
            mujoco.mj_rne(model, data, 0, self._bias)
        finally:
            model.tendon_armature[:] = armature
        if self._all_dofs:
            mujoco.mj_solveM(model, data, self._minv_jt, np.ascontiguousarray(jt))
            minv_jt = self._minv_jt.T
            bias = self._bias
        else:
            minv_jt = np.linalg.solve(self._full[self._mq_ix], jt.T)
            bias = self._bias[dofs]
        lam = _inverse_small(jt @ minv_jt)
        return lam, -lam @ (minv_jt.T @ bias)

    def _newton(
        self, target: np.ndarray, tx: float, ty: float, tyaw: float, planar: bool
    ) -> np.ndarray:
        """Newton steps to the task position; the task Jacobian there (rows × platform dofs)."""
        model, data = self.robot.model, self.robot.data
        jac, dofs, step, xpos = self._jac, self._dofs, self._step, self._xpos
        for _ in range(_IK_ITERATIONS):
            mujoco.mj_kinematics(model, data)
            mujoco.mj_comPos(model, data)
            x, y, _ = xpos.tolist()
            err = [tx - x, ty - y]
            if planar:
                q = self._xquat
                yaw = 2.0 * math.atan2(q[3], q[0])
                err.append((tyaw - yaw + math.pi) % (2 * math.pi) - math.pi)
            mujoco.mj_jacSite(model, data, self._jacp, self._jacr, self._site)
            jt = jac[self._rows] if self._all_dofs else jac[self._jt_ix]
            if max(abs(e) for e in err) < _IK_TOL:
                break
            step[:] = 0.0
            step[dofs] = jt.T @ _solve_small(jt @ jt.T, err)
            mujoco.mj_integratePos(model, data.qpos, step, 1.0)
        else:
            raise ValueError(f"{self.robot.name}: task position {target} is not reachable")
        return jt

    def _newton_xy(self, tx: float, ty: float) -> np.ndarray | None:
        """:meth:`_newton` for a translational planar task on all the dofs (the SCARA), in floats
        with the calls looked up once: the same steps. None: not reached."""
        model, data = self.robot.model, self.robot.data
        kinematics, com_pos, jac_site = mujoco.mj_kinematics, mujoco.mj_comPos, mujoco.mj_jacSite
        integrate, qpos, step, xpos = mujoco.mj_integratePos, data.qpos, self._step, self._xpos
        jacp, jacr, site = self._jacp, self._jacr, self._site
        jt = self._jac[:2]  # rows x, y: a view, filled by each mj_jacSite
        for _ in range(_IK_ITERATIONS):
            kinematics(model, data)
            com_pos(model, data)
            x, y, _ = xpos.tolist()
            e0, e1 = tx - x, ty - y
            jac_site(model, data, jacp, jacr, site)
            if abs(e0) < _IK_TOL and abs(e1) < _IK_TOL:
                return jt
            step[:] = _newton_step_2(jt.tolist(), [e0, e1])
            integrate(model, qpos, step, 1.0)
        return None

    def _interference_for(self, n: int) -> str:
        """The :meth:`InterferenceModel.check` method for a batch of ``n`` poses: numpy while
        the check's poses × cables stay within :data:`NUMPY_POSE_CABLES` ("auto", "cached"),
        then the kernel where the method takes it (:func:`_interference_method`, asked once)."""
        cost = n * len(self.interference.anchors)
        if cost <= self.numpy_left:
            self.numpy_left -= cost
            return "numpy"
        if self.kernel_method is None:
            self.kernel_method = _interference_method(self.interference, self.method)
            self.kernel_missing = self.kernel_method == "numpy"
            self.interference_method = self.kernel_method
        return self.kernel_method

    def flags(self, ks: np.ndarray) -> tuple[dict[str, np.ndarray], np.ndarray]:
        """({kind: bool (N,) the condition holds}, task positions (N, n_task)) at instants ks."""
        ks = np.asarray(ks, dtype=int)
        self.evaluations += len(ks)
        pos, quat, acc, task = self.points(ks)
        every = task
        expand = None
        if not self.geometry.passive and len(ks) > 1:
            # the conditions are a function of (position, orientation, acceleration) alone: each
            # pose evaluated once (a reference at rest repeats its pose bit for bit)
            key = np.ascontiguousarray(np.concatenate([pos, quat, acc], axis=1))
            rows = key.view(np.dtype((np.void, key.itemsize * key.shape[1]))).ravel()
            _, first, inverse = np.unique(rows, return_index=True, return_inverse=True)
            if len(first) < len(ks):
                pos, quat, acc, task = pos[first], quat[first], acc[first], task[first]
                expand = inverse.reshape(-1)
        rot = self._rotations(quat)
        d = GRID_DIM[self.task]
        outside = np.any((pos[:, :d] < self.frame_low) | (pos[:, :d] > self.frame_high), axis=1)
        W = self._structure(pos, rot)
        w = self._wrenches(pos, rot, quat, acc, task)
        margin = self.checker.margins(W, w[:, None, :])
        infeasible = ~(margin >= -BOUND_TOL)
        irot = rot if TASKS[self.task].rotates else np.broadcast_to(np.eye(3), rot.shape)
        method = self._interference_for(len(pos))
        interference = self.interference.check(pos, irot, method).any
        flags = {"frame": outside, "wrench": infeasible, "interference": interference}
        if expand is not None:
            flags = {kind: value[expand] for kind, value in flags.items()}
        return flags, every


def _solve_small(a: np.ndarray, b: list[float]) -> np.ndarray:
    """a⁻¹ b for a symmetric 2×2 (closed form) or any small square a."""
    if len(b) == 2:
        a00, a01, a11 = float(a[0, 0]), float(a[0, 1]), float(a[1, 1])
        det = a00 * a11 - a01 * a01
        return np.array([a11 * b[0] - a01 * b[1], a00 * b[1] - a01 * b[0]]) / det
    return np.linalg.solve(a, np.array(b))


def _newton_step_2(jt: list[list[float]], err: list[float]) -> list[float]:
    """jtᵀ (jt jtᵀ)⁻¹ err for a 2×n jt (closed form, in floats): the least-norm Newton step."""
    r0, r1 = jt
    a00 = a01 = a11 = 0.0
    for v, w in zip(r0, r1, strict=True):
        a00 += v * v
        a01 += v * w
        a11 += w * w
    det = a00 * a11 - a01 * a01
    c0 = (a11 * err[0] - a01 * err[1]) / det
    c1 = (a00 * err[1] - a01 * err[0]) / det
    return [c0 * v + c1 * w for v, w in zip(r0, r1, strict=True)]


def _inverse_small(a: np.ndarray) -> np.ndarray:
    """a⁻¹ for a 2×2 (closed form) or any small square a."""
    if a.shape == (2, 2):
        a00, a01, a10, a11 = float(a[0, 0]), float(a[0, 1]), float(a[1, 0]), float(a[1, 1])
        det = a00 * a11 - a01 * a10
        if det == 0.0:
            raise np.linalg.LinAlgError("singular matrix")
        return np.array([[a11, -a01], [-a10, a00]]) / det
    return np.linalg.inv(a)


def _interference_method(model: InterferenceModel, method: str) -> str:
    """The :meth:`InterferenceModel.check` method of the check's poses for the evaluation
    ``method`` (:class:`cablesim.evaluation.KernelChoice`; "cached": the kernel's cache looked at
    once, for the types every batch of poses passes)."""
    from cablesim.evaluation import KernelChoice
    from cablesim.workspace.interference import interference_kernel

    choice = KernelChoice(method, interference_kernel, "the interference kernel")
    if choice.kernel is None:
        return "numpy"
    if method != "cached":
        return "numba"
    # one pose stands for all: the kernel's types do not depend on the number of poses
    arguments = model.block_arguments(np.zeros((1, 3)), np.eye(3))
    return "numba" if choice.use_kernel(*arguments) else "numpy"


# ----------------------------------------------------------------------------------- the check
def _fmt(values: np.ndarray | list[float]) -> str:
    return "(" + ", ".join(f"{float(v):.4g}" for v in values) + ")"


def _coordinates(task: str) -> str:
    return TASKS[task].units


def preflight_check(
    robot: Robot,
    trajectory: Any,
    state: RobotState,
    *,
    period: float,
    n_periods: int,
    t_min: float,
    t_max: np.ndarray | float,
    samples: int | None = None,
    method: str = "auto",
) -> PreflightReport:
    """Check the reference of a run before it steps.

    Args:
        robot: the robot in its initial state (left in it).
        trajectory: the reference (``evaluate(t)`` → TrajectoryPoint; its ``evaluate_many``
            samples all the instants at once, :func:`~cablesim.trajectories.base.points_at`).
        state: the initial state.
        period: control period [s]. n_periods: control periods of the run.
        t_min, t_max: tension bounds of the wrench test [N] (see :func:`tension_limits`).
        samples: control instants sampled before the boundaries are located (default: one per
            :data:`SAMPLE_SPACING` of the run, at most :data:`PREFLIGHT_SAMPLES`,
            :data:`PASSIVE_SAMPLES` for a passive mechanism).
        method: how the interference test is evaluated
            (:data:`cablesim.evaluation.EVALUATION_METHODS`): "auto" and "cached" by numpy for
            the first :data:`NUMPY_POSE_CABLES` poses × cables (cheaper than loading the
            kernel), then "cached" by its numba kernel only where numba's cache holds its
            machine code, else numpy (the same flags; a run in the Python loop that must not
            wait for a compile), "auto" by the kernel, compiled if need be.

    Returns:
        the issues found, each with the first control instant at which it holds and the first
        at which it no longer does.
    """
    start = time.perf_counter()
    data = robot.data
    snapshot = [a.copy() for a in (data.qpos, data.qvel, data.act, data.ctrl)]
    clock = float(data.time)
    poses = _Poses(
        robot, trajectory, period, float(state.position[2]), t_min, np.asarray(t_max), method
    )
    report = PreflightReport(
        t_min=float(t_min), t_max=float(np.min(np.broadcast_to(t_max, (robot.n_cables,))))
    )
    try:
        if samples is None:
            most = PASSIVE_SAMPLES if poses.geometry.passive else PREFLIGHT_SAMPLES
            samples = min(most, math.ceil(n_periods * period / SAMPLE_SPACING - 1e-9) + 1)
        count = max(2, min(int(n_periods) + 1, int(samples)))
        ks = np.unique(np.round(np.linspace(0, n_periods, count)).astype(int))
        report.samples = len(ks)
        report.sample_step = float(np.max(np.diff(ks)) * period) if len(ks) > 1 else 0.0
        flags, task = poses.flags(ks)
        for kind, label in KINDS.items():
            report.issues += _intervals(
                poses, kind, label, ks, flags[kind], task, period, n_periods, report, robot.task
            )
        report.issues += _start_issue(trajectory, state, robot.task, period)
    finally:
        arrays = (data.qpos, data.qvel, data.act, data.ctrl)
        for target, saved in zip(arrays, snapshot, strict=True):
            target[:] = saved
        data.time = clock
        robot.forward()
    report.evaluations = poses.evaluations
    report.interference_method = poses.interference_method
    report.interference_kernel_missing = poses.kernel_missing
    report.wall_s = time.perf_counter() - start
    return report


def _first_change(poses: _Poses, kind: str, lo: int, hi: int, value_lo: bool) -> int:
    """The first control instant in (lo, hi] whose flag differs from ``value_lo`` (hi's does):
    every instant between the two samples in one batch."""
    if hi - lo <= 1:
        return hi
    ks = np.arange(lo + 1, hi)
    changed = poses.flags(ks)[0][kind] != value_lo
    return int(ks[np.argmax(changed)]) if changed.any() else hi


def _intervals(
    poses: _Poses,
    kind: str,
    label: str,
    ks: np.ndarray,
    flag: np.ndarray,
    task: np.ndarray,
    period: float,
    n_periods: int,
    report: PreflightReport,
    task_kind: str,
) -> list[PreflightIssue]:
    issues = []
    i = 0
    while i < len(ks):
        if not flag[i]:
            i += 1
            continue
        k_in = (
            int(ks[0]) if i == 0 else _first_change(poses, kind, int(ks[i - 1]), int(ks[i]), False)
        )
        j = i
        while j < len(ks) and flag[j]:
            j += 1
        k_out = (
            None if j == len(ks) else _first_change(poses, kind, int(ks[j - 1]), int(ks[j]), True)
        )
        at = poses.points(np.array([k_in]))[3]  # the task position there
        if task_kind == "spatial":
            q = poses.trajectory.evaluate(k_in * period).orientation
            angle = 2.0 * math.degrees(math.acos(min(1.0, abs(float(q[0])))))
            turned = f" turned {angle:.4g}° (quaternion {_fmt(q)})"
        else:
            turned = ""
        t_in = k_in * period
        t_out = None if k_out is None else k_out * period
        verb = "starts outside" if k_in == 0 else "leaves"
        where = f"{_coordinates(task_kind)} = {_fmt(at[0])}{turned}"
        extra = ""
        if kind == "wrench":
            extra = (
                f" (tensions in [{report.t_min:g}, {report.t_max:g}] N at the reference's "
                "accelerations)"
            )
        until = (
            f"until the end (t = {n_periods * period:.6g} s)"
            if t_out is None
            else f"until t = {t_out:.6g} s"
        )
        message = (
            f"reference {verb} {label}{extra} at t = {t_in:.6g} s, {where}, {until}"
            if k_in
            else f"reference {verb} {label}{extra} at {where}, {until}"
        )
        issues.append(PreflightIssue(kind, t_in, t_out, [float(v) for v in at[0]], message))
        i = j
    return issues


def _start_issue(
    trajectory: Any, state: RobotState, task: str, period: float
) -> list[PreflightIssue]:
    point = trajectory.evaluate(0.0)
    p = np.asarray(point.position, dtype=float)
    here = np.asarray(state.position, dtype=float)[: p.shape[0]]
    offset = float(np.linalg.norm(p - here))
    angle = 0.0
    if TASKS[task].rotates:
        q0 = np.asarray(state.orientation, dtype=float)
        q1 = np.asarray(point.orientation, dtype=float)
        dot = abs(float(q0 @ q1)) / max(float(np.linalg.norm(q0) * np.linalg.norm(q1)), 1e-300)
        angle = 2.0 * math.acos(min(1.0, dot))
    if offset <= START_TOL and angle <= START_ANGLE_TOL:
        return []
    parts = []
    if offset > START_TOL:
        parts.append(f"{offset:.4g} m from the initial position {_fmt(here)} m")
    if angle > START_ANGLE_TOL:
        parts.append(f"{math.degrees(angle):.4g}° from the initial orientation")
    jump = f"a jump of {offset:.4g} m ({offset / period:.4g} m/s over the first control period)"
    if angle > START_ANGLE_TOL:
        jump += f" and {math.degrees(angle):.4g}° ({angle / period:.4g} rad/s)"
    message = f"reference starts {' and '.join(parts)}: {jump}"
    return [PreflightIssue("start", 0.0, None, [float(v) for v in p], message)]
