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
parameters, for any other planar point-mass robot on n ≥ 3 pulley-driven cables from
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
from typing import TYPE_CHECKING, Any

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
    from cablesim.scenario import RobotFacts

__all__ = ["PAPER_GAINS", "PAPER_TENSION", "ComputedTorque", "ComputedTorqueKernelParams"]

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
TASKS = ("planar_translational", "planar")
#: per task: its DOF + 1, the fewest cables that can all stay taut
MIN_CABLES = {"planar_translational": 3, "planar": 4}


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
            :class:`~cablesim.bridges.pulley_point.PulleyPointParams` for any planar point-mass
            pulley robot; the torque limit is ``params.tau_max``.
        kp: K_p [1/s², 1/s² on the yaw], scalar or diagonal, shape (d,) (d = 2, or 3 for a planar
            robot). kd: K_d [1/s], likewise.
        tension: the distribution. ``method="lp"`` is the paper's min Σ τ, ``"qp"`` the tensions
            closest to ``t_ref`` [N], ``"pinv"`` the minimum-norm tensions without bounds.
            ``solver="daqp"`` uses the reusable :class:`TensionSolver`; another qpsolvers name
            solves the LP in the torques themselves (eqs. 27–28 as written) each step. Default
            :data:`PAPER_TENSION`.
        branch: SCARA inverse-kinematics branch of the plant (+1: elbow angle in (0, π)).
        feedback: ``"task"`` reads X, Ẋ from ``state.task_position``/``task_velocity`` (the SCARA
            metrology of §5); ``"pulleys"`` computes them from pulley angles and rates 1, 2 by the
            forward kinematics of eqs. (3) and (8), as fig. 5 does (SCARA model only: it needs
            the rectangle of anchors).

    ``compute`` returns the torques [N·m], shape (n,), the tensions the distribution chose [N] and,
    in ``info``: ``error`` e [m], ``commanded_acceleration`` a [m/s²], ``control_force`` S(X)τ
    requested and ``control_force_achieved`` S τ [N·m], ``commanded_tension`` (τ − J β̈ − c β̇)/r [N]
    (equal to the tension the plant carries when it follows a).
    """

    input_kind = "motor_torque"

    def __init__(
        self,
        params: TrevisaniParams | None = None,
        kp: float | ArrayLike = PAPER_GAINS[0],
        kd: float | ArrayLike = PAPER_GAINS[1],
        tension: TensionOptions | None = None,
        branch: int = 1,
        feedback: str = "task",
    ) -> None:
        from cablesim.bridges.pulley_point import PulleyPlanarParams

        self.params = params if params is not None else TrevisaniParams()
        self.scara = isinstance(self.params, TrevisaniParams)
        """the model is paper 001's SCARA model; else the point-mass or the planar model"""
        self.planar = isinstance(self.params, PulleyPlanarParams)
        """the model is the planar (x, y, φ) one"""
        self.n_dof = 3 if self.planar else 2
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
        if feedback == "pulleys" and not self.scara:
            raise ValueError(
                "feedback = 'pulleys' reads the pose from pulleys 1, 2 by the forward kinematics "
                "of paper 001's rectangle of anchors; this robot has another layout: use 'task'"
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
    def fits(cls, facts: RobotFacts) -> str | None:
        """Why the law cannot drive the robot of ``facts`` (a
        :class:`~cablesim.scenario.RobotFacts`), or ``None`` where it can: pulley torques
        (drive rigid_pulley or slack_pulley), a planar translational task with n ≥ 3 cables or a
        planar (x, y, φ) one with n ≥ 4."""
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
        if self.feedback == "pulleys":
            X = forward_kinematics(self.params, state.motor_angle[:2])
            return X, forward_velocity(self.params, X, state.motor_velocity[:2])
        return (
            np.asarray(state.task_position, dtype=float)[: self.n_dof],
            np.asarray(state.task_velocity, dtype=float)[: self.n_dof],
        )

    def compute(self, t: float, state: RobotState, reference: Any) -> ControlOutput:
        """Pulley torques [N·m], shape (n,), for the period starting at ``t`` [s].

        ``reference`` is a trajectory point (``position``, ``velocity``, ``acceleration``,
        shape (2,); for a planar robot also ``yaw`` [rad], ``angular_velocity`` and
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
            e = np.asarray(reference.position, dtype=float)[:2] - X
            v_ref = np.asarray(reference.velocity, dtype=float)[:2]
            a_ref = np.asarray(reference.acceleration, dtype=float)[:2]
        e_dot = v_ref - V
        a = a_ref + self.kd * e_dot + self.kp * e
        if self.planar:
            mass, bias, U, Ldot, h = p.dynamics_terms(X, V)
        else:
            if self.scara:
                mass, bias, U, L = dynamics_terms(p, X, V, self.branch)
            else:
                mass, bias, U, L = p.dynamics_terms(X, V)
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
