"""Computed-torque control of planar pulley robots (paper 001, Trevisani et al. 2006: the CDDR
with passive SCARA, and any other planar robot on pulley-driven cables).

The Cartesian control force of eq. (26),

    S(X) τ = M_eqX(X) a + N_X(X, Ẋ),    a = Ẍ_ref + K_d ė + K_p e,    e = X_ref − X,

is what the pulley torques τ [N·m] (four on paper 001's robot) must produce; it makes the error
obey ë + K_d ė + K_p e = 0 when the model is exact. Among the torque vectors that produce it
(∞² on paper 001's robot), the linear program of
eqs. (27)–(28) takes

    min Σ τ_i   s.t.   S τ = S(X) τ (the control force),   τ_i ≥ J β̈_i + c β̇_i,   |τ_i| ≤ τ_max.

The lower bound is T_i ≥ 0 written with the pulley dynamics τ = r T + J β̈ + c β̇ (eq. 17), and β̈ is
the pulley acceleration the control law *commands*, β̈ = −(U a + h)/r, not a measured one: under an
exact model the motion follows a, so the cable tensions of the commanded torques are exactly those
of the LP. The same substitution turns the problem into a tension distribution for the fast
reusable solver: W T = w with W = S = −Uᵀ, w = (S(X)τ − S (J β̈ + c β̇))/r [N], cost r per newton
and per-step bounds max(t_min, (−τ_max − J β̈ − c β̇)/r) ≤ T ≤ min(t_max, (τ_max − J β̈ − c β̇)/r).

The model terms (M_eqX, N_X, S, the cable geometry) come from the robot: for the CDDR with its
passive SCARA (paper 001) from :mod:`cablesim.analytic.trevisani2006` with the controller's own
parameters, for any other point-mass robot (planar on n ≥ 3, spatial (x, y, z) on n ≥ 4
pulley-driven cables: a suspended camera) from
:class:`~cablesim.bridges.pulley_point.PulleyPointParams` (the platform's mass, the slides'
armature and damping, the pulleys' J_i, c_i, the in-plane weight), and for a planar (x, y, φ)
robot on n ≥ 4 from :class:`~cablesim.bridges.pulley_point.PulleyPlanarParams` (X, Ẋ and a then
hold the yaw too, U is the cable Jacobian, shape (n, 3), and h its rate term). The plant is
read only through :class:`~cablesim.state.RobotState`, so one controller drives the MuJoCo robot
and the analytic model alike.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any, Protocol, cast

import numpy as np

from cablesim.analytic.trevisani2006 import (
    TrevisaniParams,
    dynamics_terms,
    forward_kinematics,
    forward_velocity,
)
from cablesim.control.controller import Controller, ControlOutput
from cablesim.control.tension_distribution import solve_tensions
from cablesim.control.tension_options import TensionOptions
from cablesim.control.tension_problem import build_tension_lp
from cablesim.control.tension_solution import TensionSolution
from cablesim.control.tension_solver import TensionSolverParams
from cablesim.state import RobotState
from cablesim.tension.lp import LPTensions
from cablesim.tension.registry import make_distribution

if TYPE_CHECKING:
    from cablesim.bridges.pulley_point import PulleyPlanarParams, PulleyPointParams
    from cablesim.robot import Robot

__all__ = [
    "PAPER_GAINS",
    "PAPER_TENSION",
    "ComputedTorque",
    "ComputedTorqueKernelParams",
    "point_from_pulleys",
]

#: K_p [1/s²] and K_d [1/s] of §6: critically damped, K_d = 2√K_p.
PAPER_GAINS = (289.0, 34.0)

#: The distribution of eqs. (27)–(28): the LP (min Σ τ) with taut cables (T ≥ 0) and no tension
#: limit besides the motors' torque limit. A scenario's ``[controller.tension]`` table overrides
#: these keys one by one.
PAPER_TENSION: dict[str, Any] = {"method": "lp", "t_min": 0.0, "t_max": math.inf}

FEEDBACKS = ("task", "pulleys")

ArrayLike = Sequence[float] | np.ndarray

#: the drives and tasks the law is written for (see :meth:`ComputedTorque.fits`)
DRIVES = ("rigid_pulley", "slack_pulley")
TASKS = ("planar_translational", "planar", "spatial_translational")
#: per task: its DOF + 1, the fewest cables that can all stay taut
MIN_CABLES = {"planar_translational": 3, "planar": 4, "spatial_translational": 4}


class _DriveAndTask(Protocol):
    """What :meth:`ComputedTorque.fits` reads of a robot: a
    :class:`~cablesim.scenario.RobotFacts` or a ``cablesim.Robot``."""

    @property
    def drive(self) -> str | None: ...
    @property
    def task(self) -> str | None: ...
    @property
    def n_cables(self) -> int: ...


@dataclass(frozen=True, eq=False)
class ComputedTorqueKernelParams:
    """What the compiled kernel needs of a :class:`ComputedTorque` (see
    :meth:`ComputedTorque.kernel_params`)."""

    scara: bool
    """the model is paper 001's SCARA model (:class:`TrevisaniParams`)"""
    params: TrevisaniParams | PulleyPointParams | PulleyPlanarParams
    """the controller's model of the robot"""
    planar: bool
    """the model is the planar (x, y, φ) one: three task DOF"""
    anchors: np.ndarray
    """(effective) anchors [m], shape (n, 2)"""
    J: np.ndarray
    """pulley inertias [kg·m²], shape (n,)"""
    c: np.ndarray
    """pulley friction [N·m·s], shape (n,)"""
    kp: np.ndarray
    """K_p [1/s²], shape (d,)"""
    kd: np.ndarray
    """K_d [1/s], shape (d,)"""
    feedback: str
    """the feedback: "task" or "pulleys"."""
    branch: int
    """SCARA branch (±1)"""
    tension: TensionOptions
    """the distribution's options"""
    solver: TensionSolverParams | None
    """the reusable DAQP solver's configuration, None where the law uses none"""
    qp_target: float
    """the QP's fixed target tension [N]"""


def point_from_pulleys(
    params: PulleyPointParams, angle: np.ndarray, rate: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """(X [m], Ẋ [m/s]), shape (d,) each, of a point on n ≥ d + 1 pulley-driven cables from
    the pulley angles β [rad] and rates β̇ [rad/s], shape (n,): the lengths L = L0 − r β about
    the (effective) anchors A_i, |X − A_i| = L_i, less the first cable's equation, are linear
    in X, 2 (A_i − A_1)·X = |A_i|² − |A_1|² − L_i² + L_1² (i ≥ 2), solved in least squares;
    then L̇ = −r β̇ = U Ẋ with the unit vectors u_i = (X − A_i)/L_i."""
    assert params.reference_length is not None
    anchors = np.asarray(params.anchors, dtype=float)
    lengths = params.reference_length - params.r * np.asarray(angle, dtype=float)
    sq = np.einsum("ij,ij->i", anchors, anchors) - lengths**2
    X = np.linalg.lstsq(2.0 * (anchors[1:] - anchors[0]), sq[1:] - sq[0], rcond=None)[0]
    d = X - anchors
    U = d / np.sqrt(np.einsum("ij,ij->i", d, d))[:, None]
    V = np.linalg.lstsq(U, -params.r * np.asarray(rate, dtype=float), rcond=None)[0]
    return X, V


def _gain(value: float | ArrayLike, name: str, n_dof: int = 2) -> np.ndarray:
    """A diagonal gain as its diagonal, shape (n_dof,)."""
    g = np.broadcast_to(np.asarray(value, dtype=float), (n_dof,)).copy()
    if not np.all(np.isfinite(g)) or np.any(g < 0.0):
        raise ValueError(f"{name} must be finite and ≥ 0, got {g.tolist()}")
    return g


class ComputedTorque(Controller):
    """Cartesian computed-torque law (eq. 26) with the torque distribution of eqs. (27)–(28).

    Args:
        params: the controller's model of the robot: :class:`TrevisaniParams`
            (``bridges.cddr_scara.params_from_robot``) for the SCARA robot of paper 001, or
            :class:`~cablesim.bridges.pulley_point.PulleyPointParams` for any (planar or spatial)
            point-mass pulley robot; the torque limit is ``params.tau_max``.
        kp: K_p [1/s², 1/s² on the yaw], scalar or diagonal, shape (d,) (d = 2, or 3 for a planar
            (x, y, φ) or a spatial point robot). kd: K_d [1/s], likewise.
        tension: the distribution. ``method="lp"`` is the paper's min Σ τ, ``"qp"`` the tensions
            closest to ``t_ref`` [N], ``"pinv"`` the minimum-norm tensions without bounds.
            ``solver="daqp"`` uses the reusable :class:`TensionSolver`; another qpsolvers name
            solves the LP in the torques themselves (eqs. 27–28 as written) each step. Default
            :data:`PAPER_TENSION`.
        branch: SCARA inverse-kinematics branch of the plant (+1: elbow angle in (0, π)).
        feedback: ``"task"`` reads X, Ẋ from ``state.task_position``/``task_velocity`` (the SCARA
            metrology of §5); ``"pulleys"`` computes them from pulley angles and rates 1, 2 by the
            forward kinematics of eqs. (3) and (8), as fig. 5 does, and on a point-mass robot
            from all its pulleys (:func:`point_from_pulleys`); not on a turning planar platform.

    ``compute`` returns the torques [N·m], shape (n,), the tensions the distribution chose [N] and,
    in ``info``: ``error`` e [m], ``commanded_acceleration`` a [m/s²], ``control_force`` S(X)τ
    requested and ``control_force_achieved`` S τ [N·m], ``commanded_tension`` (τ − J β̈ − c β̇)/r [N]
    (equal to the tension the plant carries when it follows a).
    """

    input_kind = "motor_torque"

    def __init__(
        self,
        params: TrevisaniParams | PulleyPointParams | PulleyPlanarParams | None = None,
        kp: float | ArrayLike = PAPER_GAINS[0],
        kd: float | ArrayLike = PAPER_GAINS[1],
        tension: TensionOptions | None = None,
        branch: int = 1,
        feedback: str = "task",
    ) -> None:
        from cablesim.bridges.pulley_point import PulleyPlanarParams

        self.params: TrevisaniParams | PulleyPointParams | PulleyPlanarParams = (
            params if params is not None else TrevisaniParams()
        )
        self.scara = isinstance(self.params, TrevisaniParams)
        """the model is paper 001's SCARA model; else the point-mass or the planar model"""
        self.planar = isinstance(self.params, PulleyPlanarParams)
        """the model is the planar (x, y, φ) one"""
        # the point's coordinates: (x, y) on the SCARA and planar points, (x, y, z) in space
        self.n_dof = 3 if self.planar else int(self.params.anchors.shape[1])
        self.n_cables = int(self.params.anchors.shape[0])
        if self.n_cables < self.n_dof + 1:
            raise ValueError(
                f"computed_torque needs at least {self.n_dof + 1} cables for {self.n_dof} DOF"
            )
        self.kp = _gain(kp, "kp", self.n_dof)
        self.kd = _gain(kd, "kd", self.n_dof)
        self.tension = tension if tension is not None else TensionOptions(**PAPER_TENSION)
        if branch not in (1, -1):
            raise ValueError(f"branch must be +1 or -1, got {branch}")
        self.branch = branch
        if feedback not in FEEDBACKS:
            raise ValueError(f"feedback must be one of {FEEDBACKS}, got {feedback!r}")
        if feedback == "pulleys" and self.planar:
            raise ValueError(
                "feedback = 'pulleys' finds a point's position from its cable lengths "
                "(L = L0 − r β); the pose (x, y, φ) of a turning platform has no closed form "
                "from them: use 'task'"
            )
        if feedback == "pulleys" and not self.scara:
            if getattr(self.params, "reference_length", None) is None:
                raise ValueError(
                    "feedback = 'pulleys' needs the cables' reference lengths L0 "
                    "(<numeric> cablesim_reference_length) to turn pulley angles into lengths"
                )
        self.feedback = feedback
        p = self.params
        if not p.tau_max > 0.0:
            raise ValueError(f"the torque limit must be > 0 N·m, got {p.tau_max}")
        # the registered tension method (cablesim.tension): the QP's target is fixed, so that
        # the per-step torque bounds do not move it; the LP's cost is r per newton (Σ τ)
        self._distribution = make_distribution(
            self.tension,
            self.n_cables,
            self.n_dof,
            t_max=self._initial_t_max(),
            t_ref=self._qp_target(),
            cost=np.full(self.n_cables, p.r),
        )

    @classmethod
    def fits(cls, facts: _DriveAndTask) -> str | None:
        """Why the law cannot drive the robot of ``facts`` (a
        :class:`~cablesim.scenario.RobotFacts` or a ``cablesim.Robot``), or ``None`` where it
        can: pulley torques (drive rigid_pulley or slack_pulley), a planar translational task
        with n ≥ 3 cables, a planar (x, y, φ) one or a spatial translational (x, y, z) one with
        n ≥ 4."""
        if facts.drive not in DRIVES or facts.task not in TASKS:
            return (
                f"computed_torque drives {' or '.join(DRIVES)} robots ({' or '.join(TASKS)}); "
                f"this one is {facts.drive} ({facts.task})"
            )
        least = MIN_CABLES[facts.task]
        if facts.n_cables < least:
            return (
                f"computed_torque needs at least {least} cables to keep them taut on "
                f"{least - 1} DOF; this robot has {facts.n_cables}"
            )
        return None

    def kernel_params(self) -> ComputedTorqueKernelParams:
        """The configuration a compiled kernel needs (copies of the gains; the model itself)."""
        p = self.params
        n = self.n_cables
        return ComputedTorqueKernelParams(
            scara=self.scara,
            params=p,
            planar=self.planar,
            anchors=np.ascontiguousarray(p.anchors, dtype=np.float64).copy(),
            J=np.broadcast_to(np.asarray(p.J, dtype=np.float64), (n,)).copy(),
            c=np.broadcast_to(np.asarray(p.c, dtype=np.float64), (n,)).copy(),
            kp=self.kp.astype(np.float64).copy(),
            kd=self.kd.astype(np.float64).copy(),
            feedback=self.feedback,
            branch=self.branch,
            tension=self.tension,
            solver=self._distribution.kernel_params(),
            qp_target=float(self._qp_target()),
        )

    def _qp_target(self) -> float:
        """The QP's preferred tension [N]: ``t_ref``, else the middle of [t_min, t_max], else
        (no upper limit) ``t_min``."""
        opts = self.tension
        if opts.t_ref is None and not math.isfinite(opts.t_max):
            return opts.t_min
        return opts.reference

    def _initial_t_max(self) -> float:
        return min(self.tension.t_max, self.params.tau_max / self.params.r)

    # ------------------------------------------------------------------ construction
    @classmethod
    def from_config(cls, config: Mapping[str, Any], robot: Robot) -> ComputedTorque:
        """Build from a scenario's ``[controller]`` table (without ``type``) for ``robot``.

        Keys: ``kp``, ``kd`` (scalars or one per task DOF), ``torque_limit`` [N·m] (the controller's
        limit; the robot's own motor limit caps it), ``feedback`` ("task" | "pulleys") and a
        ``tension`` table of :class:`TensionOptions` fields laid over :data:`PAPER_TENSION`. The
        model parameters and the SCARA branch come from ``robot`` (its overrides included): the
        SCARA model where the robot has the passive SCARA, else the point-mass model.

        Raises:
            ValueError: an unknown key or a bad value, or a robot the law cannot drive.
            ModelError: the robot's MJCF is not the structure its model assumes.
        """
        from cablesim.bridges import cddr_scara, pulley_point

        cfg = dict(config)
        tension = TensionOptions.from_dict({**PAPER_TENSION, **dict(cfg.pop("tension", {}) or {})})
        known = {"kp", "kd", "torque_limit", "feedback"}
        unknown = sorted(set(cfg) - known)
        if unknown:
            raise ValueError(f"computed_torque: unknown key(s) {unknown}; known: {sorted(known)}")
        reason = cls.fits(robot)
        if reason is not None:
            raise ValueError(reason)
        scara = pulley_point.has_scara(robot)
        params: TrevisaniParams | PulleyPointParams | PulleyPlanarParams
        if scara:
            params = cddr_scara.params_from_robot(robot)
        elif robot.task == "planar":
            params = pulley_point.planar_params_from_robot(robot)
        else:
            params = pulley_point.params_from_robot(robot)
        if "torque_limit" in cfg:
            limit = float(cfg["torque_limit"])
            if not limit > 0.0:
                raise ValueError(f"computed_torque: torque_limit must be > 0 N·m, got {limit}")
            params = replace(params, tau_max=min(limit, params.tau_max))
        return cls(
            params,
            kp=cfg.get("kp", PAPER_GAINS[0]),
            kd=cfg.get("kd", PAPER_GAINS[1]),
            tension=tension,
            branch=cddr_scara.scara_branch(robot) if scara else 1,
            feedback=cfg.get("feedback", "task"),
        )

    # ------------------------------------------------------------------ control law
    def measured(self, state: RobotState) -> tuple[np.ndarray, np.ndarray]:
        """(X [m], Ẋ [m/s]), each shape (d,) (planar: (x, y, φ) [m, m, rad] and its rates), as
        the controller's feedback sees them."""
        if self.feedback == "pulleys" and self.scara:
            scara = cast(TrevisaniParams, self.params)
            X = forward_kinematics(scara, state.motor_angle[:2])
            return X, forward_velocity(scara, X, state.motor_velocity[:2])
        if self.feedback == "pulleys":  # a point (checked at construction)
            return point_from_pulleys(
                cast("PulleyPointParams", self.params), state.motor_angle, state.motor_velocity
            )
        return (
            np.asarray(state.task_position, dtype=float)[: self.n_dof],
            np.asarray(state.task_velocity, dtype=float)[: self.n_dof],
        )

    def compute(self, t: float, state: RobotState, reference: Any) -> ControlOutput:
        """Pulley torques [N·m], shape (n,), for the period starting at ``t`` [s].

        ``reference`` is a trajectory point (``position``, ``velocity``, ``acceleration``,
        shape (d,); for a planar robot also ``yaw`` [rad], ``angular_velocity`` and
        ``angular_acceleration`` (their z components)).

        Raises:
            InfeasibleTensions: the control force is out of reach and the fallback is "raise".
        """
        if reference is None:
            raise ValueError("ComputedTorque needs a reference trajectory point")
        p = self.params
        X, V = self.measured(state)
        if self.planar:
            e = np.empty(3)
            e[:2] = np.asarray(reference.position, dtype=float)[:2] - X[:2]
            # the shorter turn to the reference yaw, in (−π, π]
            e[2] = math.remainder(float(reference.yaw) - X[2], 2.0 * math.pi)
            v_ref = np.concatenate(
                (np.asarray(reference.velocity, dtype=float)[:2], [reference.angular_velocity[2]])
            )
            a_ref = np.concatenate(
                (
                    np.asarray(reference.acceleration, dtype=float)[:2],
                    [reference.angular_acceleration[2]],
                )
            )
        else:
            d = self.n_dof
            e = np.asarray(reference.position, dtype=float)[:d] - X
            v_ref = np.asarray(reference.velocity, dtype=float)[:d]
            a_ref = np.asarray(reference.acceleration, dtype=float)[:d]
        e_dot = v_ref - V
        a = a_ref + self.kd * e_dot + self.kp * e
        # self.planar / self.scara say which of the three models self.params is
        if self.planar:
            mass, bias, U, Ldot, h = cast("PulleyPlanarParams", p).dynamics_terms(X, V)
        else:
            if self.scara:
                mass, bias, U, L = dynamics_terms(cast(TrevisaniParams, p), X, V, self.branch)
            else:
                mass, bias, U, L = cast("PulleyPointParams", p).dynamics_terms(X, V)
            Ldot = U @ V
            h = (V @ V - Ldot**2) / L
        force = mass @ a + bias  # S(X)τ [N·m], eq. 26

        # Pulley rates the law commands (eqs. 7, 12 with Ẍ = a) and the torque they absorb.
        beta_dot = -Ldot / p.r
        beta_ddot = -(U @ a + h) / p.r
        offset = p.J * beta_ddot + p.c * beta_dot  # [N·m], shape (n,)
        W = -U.T  # S of eq. 15

        opts = self.tension
        if self._distribution.family == "pinv":
            # unbounded: the law's own check of the tensions and torques
            tensions = self._distribution.solve(W, (force - W @ offset) / p.r).tensions
            tau = p.r * tensions + offset
            ok = bool(np.all(tensions >= opts.t_min) and np.all(np.abs(tau) <= p.tau_max))
            solution = None
            status = "pseudo_inverse"
        else:
            lo = np.maximum(opts.t_min, (-p.tau_max - offset) / p.r)
            hi = np.minimum(opts.t_max, (p.tau_max - offset) / p.r)
            # Where the pulleys' own inertia and friction need more than τ_max, no torque keeps
            # that cable taut; the torque limit wins (the plant saturates anyway).
            lo = np.minimum(lo, hi)
            solution = self._distribute(W, force, offset, lo, hi)
            tensions = solution.tensions
            tau = p.r * tensions + offset
            ok = solution.feasible
            status = "optimal" if ok else f"fallback:{solution.fallback}"
        # DAQP may cross an inactive bound by its primal tolerance (BOUND_TOL = 1e-6 N, × r).
        tau = np.clip(tau, -p.tau_max, p.tau_max)
        info: dict[str, Any] = {
            "error": e,
            "commanded_acceleration": a,
            "control_force": force,
            "control_force_achieved": W @ tau,
            "commanded_tension": (tau - offset) / p.r,
        }
        if solution is not None:
            info["solver"] = solution.solver
            info["residual"] = solution.residual
        return ControlOutput(tau, tensions, status, ok, info)

    def _distribute(
        self, W: np.ndarray, force: np.ndarray, offset: np.ndarray, lo: np.ndarray, hi: np.ndarray
    ) -> TensionSolution:
        """Tensions [N], shape (n,), of the LP/QP with the per-step bounds ``lo``, ``hi`` [N]."""
        p, opts = self.params, self.tension
        w = (force - W @ offset) / p.r
        if type(self._distribution) is LPTensions and opts.solver != "daqp":
            # The LP on a qpsolvers backend: eqs. 27–28 as written, in the torques: min Σ τ,
            # S τ = S(X)τ, T(τ) ≥ t_min, |τ| ≤ τ_max, with T = τ/r − (J β̈ + c β̇)/r.
            T_map = (np.eye(self.n_cables) / p.r, -offset / p.r)
            problem = build_tension_lp(
                W, w, 1.0, lo, hi, tension_map=T_map, x_min=-p.tau_max, x_max=p.tau_max
            )
            return solve_tensions(problem, solver=opts.solver, fallback=opts.fallback)
        return self._distribution.solve(W, w, lo, hi)
