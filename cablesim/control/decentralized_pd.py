"""Decentralised task-space PD with inverse-dynamics feed-forward (paper 002, §IV, fig. 7).

For a spatial platform with pose (g, R) and world twist ν = (v, ω), and a reference (g_d, R_d) with
twist ν_d and its rate ν̇_d, the controller asks for the platform wrench [N, N·m], shape (6,)

    𝓕 = K_p e + K_d ė + 𝓕_ff,     e = (g_d − g, θ(R_d Rᵀ)),     ė = ν_d − ν

with one gain per task axis (diagonal K_p, K_d: "decentralised") and θ(·) the rotation vector
(axis × angle, world axes) of the rotation that carries the platform onto the reference. The
feed-forward comes from the controller's own model of the robot
(:mod:`cablesim.bridges.spatial_platform`: any rigid platform on m cables, its mass, centre of mass
and full inertia tensor read from the robot; paper 002's model of :mod:`cablesim.analytic.kntu`
where the centre of mass is on the reference point and the inertia isotropic):

- ``"full"``: 𝓕_ff = M(x) ν̇_d + h(x, ν) — the mass matrix at the measured pose times the
  reference acceleration, plus the bias (gravity, gyroscopic and, when on, the cable-rod terms) at
  the measured state. With an exact model the error obeys M ë + K_d ė + K_p e = 0.
- ``"gravity"``: 𝓕_ff = −M g⃗ (the platform's weight, and the rods' if the model has it).
- ``"none"``: the bare PD.

Redundancy (m cables, 6 DOF; paper 002's robot has 8) is resolved by the tension distribution
of :class:`TensionOptions`: ``method="pinv"`` is the paper's minimum-norm τ = J^{T†} 𝓕 (here
W⁺ 𝓕 with W = −Jᵀ), which has no bounds and asks cables to push wherever 𝓕 needs it; the
command is then clamped to the actuators' range [0, t_max] (what a real cable does) and the step
is reported as infeasible.
``method="qp"`` (the default) keeps every tension in [t_min, t_max] (min ½‖τ − t_ref‖²); ``"lp"``
minimises Σ τ. The default backend is DAQP through the reusable
:class:`~cablesim.control.tension_solver.TensionSolver`.

Gains of Table I: K_p = 100, K_d = 10 on every axis, in N/m and N·s/m for the translation,
N·m/rad and N·m·s/rad for the rotation.

Sampling. The tensions are held over each control period T (zero-order hold) while the cables turn
with the platform, so the wrench they give drifts from the one requested by ≈ ½ T (dW/dt) τ — for
the internal force of ~50 N per cable and 0.26 m/s that is ~0.03 N, a 0.3 mm error under
K_p = 100 N/m, three times paper 002's 0.1 mm (its simulation is continuous). With ``period`` set
the law is evaluated half a period ahead — the measured pose carried forward by the measured twist,
the twist by the reference acceleration, the reference by its own rates (or by ``evaluate`` when
the reference is a trajectory) — which removes that first-order error: 0.05 mm on the paper's
LSPB with a trajectory point per period (the remainder comes from the blends' acceleration jumps,
which a point cannot announce), 3e-7 m when the trajectory itself is passed.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from cablesim.analytic.kntu import CableGeometry, KntuParams, quat_multiply
from cablesim.bridges.spatial_platform import (
    MIN_CABLES,
    SpatialPlatformParams,
    bias,
    cable_geometry,
    dynamics_terms,
)
from cablesim.control.controller import Controller, ControlOutput
from cablesim.control.tension_options import TensionOptions
from cablesim.state import RobotState
from cablesim.tension.registry import make_distribution

if TYPE_CHECKING:
    from cablesim.robot import Robot

__all__ = [
    "FEEDFORWARD_MODES",
    "TABLE_I_KD",
    "TABLE_I_KP",
    "DecentralizedPD",
    "rotation_error",
]

#: Table I of paper 002: proportional gain [N/m, N·m/rad] and derivative gain [N·s/m, N·m·s/rad]
TABLE_I_KP = 100.0
TABLE_I_KD = 10.0

#: what the feed-forward wrench holds (see the module docstring)
FEEDFORWARD_MODES = ("full", "gravity", "none")

_N_DOF = 6


def rotation_error(q_ref: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Rotation vector θ of R_ref Rᵀ (world axes) [rad], shape (3,), |θ| ≤ π.

    ``q_ref`` and ``q`` are unit quaternions [w, x, y, z]; either sign of each gives the same θ
    (the shorter rotation is taken).
    """
    rw, rx, ry, rz = (float(c) for c in q_ref)
    # q_ref ⊗ q̄, q̄ = (w, −x, −y, −z)
    w, x, y, z = (float(c) for c in q)
    ew = rw * w + rx * x + ry * y + rz * z
    ex = -rw * x + rx * w - ry * z + rz * y
    ey = -rw * y + rx * z + ry * w - rz * x
    ez = -rw * z - rx * y + ry * x + rz * w
    if ew < 0.0:
        ew, ex, ey, ez = -ew, -ex, -ey, -ez
    s = math.sqrt(ex * ex + ey * ey + ez * ez)
    if s < 1e-12:
        # θ = 2 asin(s) ≈ 2 s: the vector part is half the rotation vector to O(s³)
        return np.array((2.0 * ex, 2.0 * ey, 2.0 * ez))
    k = 2.0 * math.atan2(s, ew) / s
    return np.array((k * ex, k * ey, k * ez))


def _rotate(q: np.ndarray, theta: np.ndarray) -> np.ndarray:
    """exp(θ) ⊗ q: the quaternion q turned by the world rotation vector θ [rad], shape (4,)."""
    angle = math.sqrt(float(theta @ theta))
    if angle == 0.0:
        return np.array(q, dtype=float)
    dq = np.concatenate(((math.cos(0.5 * angle),), (math.sin(0.5 * angle) / angle) * theta))
    return quat_multiply(dq, q)


def _extrapolate(
    p: np.ndarray,
    q: np.ndarray,
    v: np.ndarray,
    w: np.ndarray,
    a: np.ndarray,
    alpha: np.ndarray,
    h: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """A reference point carried ``h`` [s] ahead at constant acceleration: exact on the
    parabolic and linear pieces of an LSPB (a fixed rotation axis makes ω, α parallel)."""
    return (
        p + h * v + (0.5 * h * h) * a,
        _rotate(q, h * w + (0.5 * h * h) * alpha),
        v + h * a,
        w + h * alpha,
    )


def _gain(value: float | Sequence[float] | np.ndarray, name: str) -> np.ndarray:
    g = np.asarray(value, dtype=float)
    if g.shape not in ((), (_N_DOF,)):
        raise ValueError(f"{name} must be one value or six, got shape {g.shape}")
    g = np.broadcast_to(g, (_N_DOF,)).copy()
    if not np.all(np.isfinite(g)) or np.any(g < 0.0):
        raise ValueError(f"{name} must be finite and >= 0 (one value or six), got {value!r}")
    g.flags.writeable = False
    return g


class DecentralizedPD(Controller):
    """Paper 002's decentralised PD for a spatial robot on m ≥ 6 force-controlled cables.

    Args:
        params: the controller's model of the robot (geometry, mass, centre of mass, inertia
            tensor, ρ, gravity): a :class:`SpatialPlatformParams`, or paper 002's
            :class:`KntuParams` (converted by :meth:`SpatialPlatformParams.from_kntu`).
        kp: proportional gains, one or six values (x, y, z [N/m]; rotation about x, y, z
            [N·m/rad]).
        kd: derivative gains, one or six values [N·s/m, N·m·s/rad].
        tension: the tension distribution (``method`` "qp", "lp" or "pinv").
        feedforward: "full", "gravity" or "none" (``True``/``False`` mean "full"/"gravity").
        cable_inertia: the model's mass matrix and bias include the cable rods.
        cable_weight: the model's bias includes the rods' weight.
        command_max: upper end of the actuators' range [N]; ``None`` = ``tension.t_max``.
        period: control period T [s] for the half-period prediction (module docstring); ``None``
            evaluates the law at the sample instant.

    ``compute`` takes a trajectory point (``position`` [m], ``velocity``, ``acceleration``,
    ``orientation`` [w, x, y, z], ``angular_velocity``, ``angular_acceleration``, world axes) or a
    trajectory (anything with ``evaluate(t)``); with ``reference=None`` it holds the pose given to
    :meth:`reset` (or the first state seen).

    ``ControlOutput.info`` holds ``wrench`` (𝓕 requested, shape (6,)), ``structure_matrix`` (the
    W, shape (6, m), at the pose the wrench is meant for), ``position_error`` [m] and
    ``orientation_error`` [rad] (shape (3,) each, predicted for the middle of the period),
    ``wrench_residual`` ‖W τ − 𝓕‖ of the distribution, and ``clamped`` (pinv: cables clamped to
    the actuators' range) or ``active_lower``/``active_upper`` (QP/LP: cables at a bound),
    0-based.
    """

    input_kind = "cable_tension"

    def __init__(
        self,
        params: SpatialPlatformParams | KntuParams,
        kp: float | Sequence[float] | np.ndarray = TABLE_I_KP,
        kd: float | Sequence[float] | np.ndarray = TABLE_I_KD,
        tension: TensionOptions | None = None,
        feedforward: str | bool = "full",
        cable_inertia: bool = True,
        cable_weight: bool = False,
        command_max: float | None = None,
        period: float | None = None,
    ) -> None:
        if isinstance(params, KntuParams):
            params = SpatialPlatformParams.from_kntu(params)
        self.params: SpatialPlatformParams = params
        self.kp = _gain(kp, "kp")
        self.kd = _gain(kd, "kd")
        self.tension = tension if tension is not None else TensionOptions()
        if feedforward is True:
            feedforward = "full"
        elif feedforward is False:
            feedforward = "gravity"
        if feedforward not in FEEDFORWARD_MODES:
            raise ValueError(f"feedforward must be one of {FEEDFORWARD_MODES}, got {feedforward!r}")
        self.feedforward = feedforward
        self.cable_inertia = bool(cable_inertia)
        self.cable_weight = bool(cable_weight)
        self.command_max = float(self.tension.t_max if command_max is None else command_max)
        if period is not None and not period > 0.0:
            raise ValueError(f"period must be > 0 s or None, got {period!r}")
        self.period = None if period is None else float(period)
        """control period T [s] of the half-period prediction; None = evaluate at the sample"""
        self.n_cables = int(params.anchors.shape[0])
        # the registered tension method (cablesim.tension) for W of shape (6, m)
        self._distribution = make_distribution(
            self.tension, self.n_cables, _N_DOF, t_ref=self.tension.reference
        )
        self._hold: tuple[np.ndarray, np.ndarray] | None = None
        self._zero3 = np.zeros(3)

    @classmethod
    def fits(cls, facts: Any) -> str | None:
        """Why the law cannot drive the robot of ``facts`` (a
        :class:`~cablesim.scenario.RobotFacts` or a :class:`~cablesim.robot.Robot`: ``drive``,
        ``task``, ``n_cables``), or ``None`` where it can: force-controlled cables on a spatial
        platform, at least six of them (the structure matrix must reach every wrench
        direction; whether the tensions that hold a pose stay in their bounds is the tension
        distribution's answer, step by step). The platform's rigidity is checked on the
        compiled model by :meth:`from_config`."""
        if facts.drive != "force" or facts.task != "spatial":
            return (
                f"decentralized_pd drives force robots (spatial); this one is {facts.drive} "
                f"({facts.task})"
            )
        if facts.n_cables < MIN_CABLES:
            return (
                f"decentralized_pd controls six degrees of freedom and needs at least "
                f"{MIN_CABLES} cables; this robot has {facts.n_cables}"
            )
        return None

    # ------------------------------------------------------------------ construction
    @classmethod
    def from_config(cls, config: Mapping[str, Any], robot: Robot) -> DecentralizedPD:
        """Build from a scenario's ``[controller]`` table (without ``type``) for ``robot``.

        Keys: ``kp``, ``kd`` (one number or six), ``feedforward`` (bool or "full" | "gravity" |
        "none"; default "full"), ``tension`` (a :class:`TensionOptions` table). The model follows
        the robot: parameters from :func:`cablesim.bridges.spatial_platform.params_from_robot`,
        the cable rods as the robot simulates them, the command range from the actuators. The
        prediction's period is the robot's timestep; set :attr:`period` when the control period
        is a multiple of it.

        Raises:
            ValueError: an unknown key or a bad value.
        """
        from cablesim.bridges.kntu_cdrpm import cable_model_flags
        from cablesim.bridges.spatial_platform import params_from_robot
        from cablesim.exceptions import ModelError

        reason = cls.fits(robot)
        if reason is not None:
            raise ValueError(reason)
        try:
            model = params_from_robot(robot)
        except ModelError as err:
            raise ValueError(
                f"decentralized_pd: the robot is not one its platform model describes: {err}"
            ) from None
        values = dict(config)
        known = {"kp", "kd", "feedforward", "tension"}
        unknown = sorted(set(values) - known)
        if unknown:
            raise ValueError(f"decentralized_pd: unknown key(s) {unknown}; known: {sorted(known)}")
        tension = values.get("tension")
        options = (
            tension if isinstance(tension, TensionOptions) else TensionOptions.from_dict(tension)
        )
        inertia, weight = cable_model_flags(robot)
        ranges = np.array(
            [robot.model.actuator(f"cable_{i}").ctrlrange for i in range(1, robot.n_cables + 1)]
        )
        return cls(
            model,
            kp=values.get("kp", TABLE_I_KP),
            kd=values.get("kd", TABLE_I_KD),
            tension=options,
            feedforward=values.get("feedforward", "full"),
            cable_inertia=inertia,
            cable_weight=weight,
            command_max=min(options.t_max, float(ranges[:, 1].min())),
            period=robot.timestep,
        )

    def kernel_params(self) -> dict[str, Any]:
        """What a compiled kernel needs of the controller: ``params`` (the model), ``kp``,
        ``kd`` (copies, shape (6,)), ``feedforward``, ``cable_inertia``, ``cable_weight``,
        ``command_max`` [N], ``period`` [s] or None, ``tension`` (the options) and ``solver``
        (:meth:`TensionSolver.kernel_params` of the reusable DAQP solver, None where the law
        uses none)."""
        return {
            "params": self.params,
            "kp": np.array(self.kp, dtype=np.float64),
            "kd": np.array(self.kd, dtype=np.float64),
            "feedforward": self.feedforward,
            "cable_inertia": self.cable_inertia,
            "cable_weight": self.cable_weight,
            "command_max": self.command_max,
            "period": self.period,
            "tension": self.tension,
            "solver": self._distribution.kernel_params(),
        }

    # ------------------------------------------------------------------ control
    def reset(self, state: RobotState) -> None:
        """Remember the initial pose (the set point when no reference is given)."""
        self._hold = (state.position.copy(), state.orientation.copy())

    def _predict(
        self, state: RobotState, a_d: np.ndarray, alpha_d: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(g, q, v, ω) half a control period ahead of ``state`` (unchanged without a period).

        The tensions are held over the period while the pose moves; the wrench they give is, to
        second order in the period, the wrench at the middle of it. The pose advances with the
        measured twist, the twist with the reference acceleration (which the feed-forward makes
        the platform follow).
        """
        p, q = state.position, state.orientation
        v, w = state.linear_velocity, state.angular_velocity
        if self.period is None:
            return p, q, v, w
        h = 0.5 * self.period
        p = p + h * v
        # q̇ = ½ (0, ω) ⊗ q for the world-frame ω: q(t + h) = exp(½ h ω) ⊗ q for constant ω
        return p, _rotate(q, h * w), v + h * a_d, w + h * alpha_d

    def wrench(self, t: float, state: RobotState, reference: Any) -> tuple[np.ndarray, ...]:
        """(requested wrench 𝓕 [N, N·m], shape (6,); error e = (position [m], rotation [rad]),
        shape (6,); the pose (g [m], q) the wrench is meant for) for ``reference`` (a trajectory,
        a point, or None). With a period, e and the pose are those predicted for the middle of
        the period; without, those at the sample."""
        F, error, p, q, _ = self._wrench(t, state, reference)
        return F, error, p, q

    def _wrench(
        self, t: float, state: RobotState, reference: Any
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, CableGeometry | None]:
        """:meth:`wrench` and the cable geometry at its pose where the feed-forward computed it
        (``None`` otherwise): the tension distribution needs the same structure matrix."""
        geo: CableGeometry | None = None
        h = 0.0 if self.period is None else 0.5 * self.period
        point = reference.evaluate(t + h) if hasattr(reference, "evaluate") else reference
        if point is None:
            if self._hold is None:
                self.reset(state)
            assert self._hold is not None
            p_d, q_d = self._hold
            v_d = w_d = a_d = alpha_d = self._zero3
        else:
            p_d, q_d = point.position, point.orientation
            v_d, w_d = point.velocity, point.angular_velocity
            a_d, alpha_d = point.acceleration, point.angular_acceleration
            if h > 0.0 and not hasattr(reference, "evaluate"):
                p_d, q_d, v_d, w_d = _extrapolate(p_d, q_d, v_d, w_d, a_d, alpha_d, h)
        p, q, v, w = self._predict(state, a_d, alpha_d)
        error = np.empty(_N_DOF)
        error[:3] = p_d - p
        error[3:] = rotation_error(q_d, q)
        rate = np.concatenate((v_d - v, w_d - w))
        F = self.kp * error + self.kd * rate
        prm = self.params
        if self.feedforward == "full":
            geo, M, h_x = dynamics_terms(prm, p, q, v, w, self.cable_inertia, self.cable_weight)
            F += M @ np.concatenate((a_d, alpha_d))
            F += h_x
        elif self.feedforward == "gravity":
            # the static bias: weight of the platform (and of the rods when modelled)
            F += bias(prm, p, q, self._zero3, self._zero3, self.cable_inertia, self.cable_weight)
        return F, error, p, q, geo

    def compute(self, t: float, state: RobotState, reference: Any) -> ControlOutput:
        """Cable tensions [N], shape (m,), for the control period starting at ``t`` [s]."""
        F, error, p, q, geo = self._wrench(t, state, reference)
        if geo is None:
            geo = cable_geometry(self.params, p, q)
        W = -geo.jacobian.T
        info: dict[str, Any] = {
            "wrench": F,
            "structure_matrix": W,
            "position_error": error[:3],
            "orientation_error": error[3:],
        }
        if self._distribution.family == "pinv":
            # unbounded: clamped to the actuators' range, the step flagged
            requested = self._distribution.solve(W, F).tensions
            command = np.clip(requested, 0.0, self.command_max)
            clamped = np.flatnonzero(command != requested)
            info["clamped"] = clamped
            info["wrench_residual"] = float(np.linalg.norm(W @ command - F))
            ok = clamped.size == 0
            return ControlOutput(
                command=command,
                tension_command=requested,
                solver_status="pseudo_inverse" if ok else "pseudo_inverse:clamped",
                feasible=ok,
                info=info,
            )
        sol = self._distribution.solve(W, F)
        requested = sol.tensions
        info["wrench_residual"] = sol.residual
        info["active_lower"] = sol.active_lower
        info["active_upper"] = sol.active_upper
        # DAQP may leave an inactive bound crossed by up to its primal tolerance (BOUND_TOL):
        # the actuators' range is the hard limit, on the MuJoCo robot and the analytic plant alike
        command = np.clip(requested, 0.0, self.command_max)
        return ControlOutput(
            command=command,
            tension_command=requested,
            solver_status="optimal" if sol.feasible else f"fallback:{sol.fallback}",
            feasible=sol.feasible,
            info=info,
        )
