"""Cable-length-space PD control of an elastic-cable robot (Khosravi & Taghirad 2011, eq. 18).

The plant (paper 000 eqs. 13–14, with this repository's signs; ``cablesim.analytic.khosravi2011``):

    M ẍ = −Jᵀ τ + m g,    Im q̈ + D q̇ − r τ = u,    τ = K max(0, L1 − L2),    L2 = L0 + r q

with motor torques u [N·m] (positive pays cable out) and the holding torque u = −r τ. The law is

    u = Kp (q_d − q) − Kv q̇ + Q + r Q_G + Ks (L̇2 − L̇1)                              (18)

with L̇2 = r q̇, L̇1 = J ẋ (the state's ``cable_velocity``), Jᵀ Q = 0 (eq. 19) and Jᵀ Q_G = G
(eq. 20). Q and Q_G come from one positive-tension distribution: the tensions t ≥ t_min that hold
the platform against gravity, W t = −m g with W = −Jᵀ (for ``gravity_compensation=False`` the
wrench is zero and t is a pure internal force). Their holding torque −r t splits into

    r Q_G = −r t_G,   t_G = W⁺(−m g)   (minimum-norm part: Jᵀ Q_G = −Jᵀ t_G = −m g = G)
    Q     = −r (t − t_G)               (null-space part: Jᵀ Q = 0)

so Q + r Q_G = −r t. The paper's stability condition Kv + D − r Ks > 0 (positive definite) is
checked at construction (a :class:`RuntimeWarning` when it fails).

Targets:

- cable space (the paper's experiment): unstretched lengths L2_d [m], q_d = (L2_d − L0)/r;
- task space: a desired pose x_d (from the reference trajectory point): the distribution at x_d
  gives the desired tensions t_d, and the cables must be stretched by t_d/K there, so
  L2_d = L1(x_d) − t_d/K.

Where the internal force is evaluated (``internal_force``):

- ``"current"`` (default, as eqs. 19–20 write J = J(x)): the distribution at the measured pose,
  one solve per control step (the reusable DAQP solver);
- ``"target"``: the distribution at the target pose (x_d, or for a cable-space target the static
  equilibrium of L2_d), solved once per target; the feedforward is then constant.

Steady state. At rest (q̇ = ẋ = 0) eq. 14 gives Kp(q_d − q) = −r(τ − t), i.e.
L2 − L2_d = (r²/Kp)(τ − t): q = q_d exactly only if the cables' own tensions τ equal the commanded
distribution t at the rest pose. For a task-space target this holds by construction (L2_d
stretches the cables to exactly t_d at x_d), in both modes: the fixed point is exactly
(x_d, q_d). For a cable-space target the spring tensions τ_eq of the equilibrium of L2_d are
whatever the geometry makes them, generally not the distribution's choice; with τ = τ_eq −
K(L2 − L2_d) the loop rests at L2 − L2_d = (τ_eq − t)/(Kp/r² + K). Both τ_eq and t hold the
weight, so the offset lies in the null space of Jᵀ: the platform rests exactly at the
equilibrium pose of L2_d, and only the internal force differs. With the paper's Kp = 3000
N·m/rad and r = 0.1 m that is 3.3e-6 m per newton of mismatch (the servo is 3000 times stiffer
than the K = 100 N/m cables), about a millimetre for a few hundred newtons. The controller does
not hide this error; the tests predict it from the fixed-point equations and measure it.

Damping. The only path from the law to the platform's vibration is Ks L̇1 acting on the heavy,
stiffly servoed winch (Im/r² = 4000 kg reflected), whose small motion modulates the tension. With
the paper's gains on ``planar_elastic`` the loop linearised at the target is stable but its
platform modes (2.2, 2.5, 3.4 rad/s) decay at only 0.025, 0.034 and 0.003 1/s, so the platform
swings for minutes while L2 settles within seconds. The paper's condition is not sufficient
either: Ks = 14000 gives decay rates ≥ 0.12 1/s, but Ks = 15000 (Kv + D − r Ks = 15 > 0) or
Kp, Kv = 300, 150 with Ks = 1000 make the linearised loop unstable.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np

from cablesim.analytic.khosravi2011 import (
    KhosraviParams,
    cable_jacobian,
    cable_kinematics,
    static_equilibrium,
)
from cablesim.control.controller import Controller, ControlOutput
from cablesim.control.solver_status import PSEUDO_INVERSE, fallback_status
from cablesim.control.tension_distribution import pseudo_inverse_tensions
from cablesim.control.tension_options import TensionOptions
from cablesim.control.tension_solution import TensionSolution
from cablesim.evaluation import KernelChoice
from cablesim.state import RobotState
from cablesim.tension.registry import make_distribution

if TYPE_CHECKING:
    from cablesim.robot import Robot

__all__ = [
    "HAS_KEY",
    "HAS_POSE",
    "HAS_SOLUTION",
    "INTERNAL_FORCE_MODES",
    "CableSpacePD",
    "TargetMemory",
    "cable_space_pd_torques",
    "copy_target_memory",
    "forget_pose_target",
    "forget_solution",
    "gain_matrix",
    "hold_pose",
    "hold_pose_target",
    "hold_rest_length_target",
    "hold_solution",
    "is_new_pose_target",
    "motor_angle_of",
    "stretched_target",
    "target_memory",
]

#: where the internal force Q and the gravity term Q_G are evaluated (see the module docstring)
INTERNAL_FORCE_MODES = ("current", "target")

_TASK_DOF = 3  # planar: (x, y, φ)


def gain_matrix(gain: float | Sequence[float] | np.ndarray, m: int, name: str) -> np.ndarray:
    """A gain as an (m, m) matrix: a scalar k → k·I, shape (m,) → diag, shape (m, m) as given."""
    g = np.array(gain, dtype=float)
    if g.ndim == 0:
        return float(g) * np.eye(m)
    if g.shape == (m,):
        return np.diag(g)
    if g.shape == (m, m):
        return g
    raise ValueError(f"{name} must be a scalar, shape ({m},) or ({m}, {m}), got shape {g.shape}")


# ---------------------------------------------------------------------- the law (one home)
# Plain functions over arrays: CableSpacePD calls them as they are, the compiled loop compiles
# them (cablesim.compiled.cable_space_pd); written in numpy that numba also compiles.


def motor_angle_of(rest_length: np.ndarray, L0: np.ndarray, r: float) -> np.ndarray:
    """Motor angles q = (L2 − L0)/r [rad], shape (m,), that unwind the unstretched lengths
    L2 [m] from L0 [m] (q = 0) on winches of radius r [m]."""
    return (rest_length - L0) / r


def stretched_target(lengths: np.ndarray, tensions: np.ndarray, K: float) -> np.ndarray:
    """L2_d = L1(x_d) − t_d/K [m], shape (m,): the unstretched lengths at which cables of
    stiffness K [N/m] and lengths L1(x_d) [m] carry exactly the tensions t_d [N]."""
    return lengths - tensions / K


def cable_space_pd_torques(
    kp: np.ndarray,
    kv: np.ndarray,
    ks: np.ndarray,
    r: float,
    L0: np.ndarray,
    target_rest_length: np.ndarray,
    q: np.ndarray,
    qdot: np.ndarray,
    cable_velocity: np.ndarray,
    tensions: np.ndarray,
    gravity_tension: np.ndarray,
    command: np.ndarray,
    internal_force: np.ndarray,
) -> None:
    """Eq. 18, u = Kp (q_d − q) − Kv q̇ + Q + r Q_G + Ks (L̇2 − L̇1), into ``command`` (m,)
    [N·m], and Q = −r (t − t_G) [N·m] into ``internal_force`` (m,).

    Args:
        kp, kv, ks: gains (m, m) [N·m/rad, N·m·s/rad, N·m·s/m]; r: winch radius [m].
        L0: unstretched lengths at q = 0 [m]; target_rest_length: L2_d [m] (q_d follows).
        q, qdot: motor angles [rad] and rates [rad/s]; cable_velocity: L̇1 = J ẋ [m/s].
        tensions: the distribution's t [N]; gravity_tension: its minimum-norm part
            t_G = W⁺ w [N] (Q_G = −t_G, Jᵀ Q_G = G). All (m,).

    Written element by element, so that its compiled form (the kernel's) allocates nothing.
    """
    m = command.shape[0]
    for i in range(m):
        internal_force[i] = -r * (tensions[i] - gravity_tension[i])  # Q [N·m], Jᵀ Q = 0
    for i in range(m):
        position = 0.0  # Kp (q_d − q)
        rate = 0.0  # Kv q̇
        stretch = 0.0  # Ks (L̇2 − L̇1)
        for j in range(m):
            q_d = motor_angle_of(target_rest_length[j], L0[j], r)
            position += kp[i, j] * (q_d - q[j])
            rate += kv[i, j] * qdot[j]
            stretch += ks[i, j] * (r * qdot[j] - cable_velocity[j])
        command[i] = position - rate + internal_force[i] + r * (-gravity_tension[i]) + stretch


# ------------------------------------------------------------------ the target memory (one home)
# flags of TargetMemory
HAS_KEY, HAS_POSE, HAS_SOLUTION = 0, 1, 2


class TargetMemory(NamedTuple):
    """What the controller holds of its target between calls, as arrays (m cables): the Python
    controller keeps one, the compiled kernel a copy in its params, and both update it through
    the plain functions below (compiled there with ``register_jitable``)."""

    flags: np.ndarray  # (3,) int64: a trajectory pose key, the target pose, its distribution held
    key: np.ndarray  # (3,) the last trajectory pose target (x, y, φ) [m, m, rad]
    pose: np.ndarray  # (3,) the target pose: x_d, or the static equilibrium of L2_d [m, m, rad]
    rest_length: np.ndarray  # (m,) the target L2_d [m]
    tensions: np.ndarray  # (m,) the distribution at the target pose [N]
    W: np.ndarray  # (3, m) W = −J(x_d)ᵀ, where those tensions were distributed


def target_memory(m: int) -> TargetMemory:
    """An empty memory for m cables (nothing held, L2_d = 0)."""
    return TargetMemory(
        np.zeros(3, dtype=np.int64), np.zeros(3), np.zeros(3), np.zeros(m), np.zeros(m),
        np.zeros((3, m)),
    )  # fmt: skip


def copy_target_memory(memory: TargetMemory) -> TargetMemory:
    """An independent copy of ``memory`` (C-contiguous arrays)."""
    return TargetMemory(*(np.ascontiguousarray(a).copy() for a in memory))


def is_new_pose_target(memory: TargetMemory, x: float, y: float, phi: float) -> bool:
    """Whether the trajectory pose target (x, y, φ) differs from the one held (NaN always does)."""
    key = memory.key
    same = memory.flags[HAS_KEY] == 1 and x == key[0] and y == key[1] and phi == key[2]
    return not same


def hold_solution(memory: TargetMemory, W: np.ndarray, tensions: np.ndarray) -> None:
    """Hold the distribution ``tensions`` [N] (m,) at the target pose, with its W (3, m)."""
    memory.W[:, :] = W
    memory.tensions[:] = tensions
    memory.flags[HAS_SOLUTION] = 1


def hold_pose(memory: TargetMemory, x: float, y: float, phi: float) -> None:
    """Hold the target pose (x, y, φ) [m, m, rad]."""
    memory.pose[0] = x
    memory.pose[1] = y
    memory.pose[2] = phi
    memory.flags[HAS_POSE] = 1


def hold_pose_target(
    memory: TargetMemory, x: float, y: float, phi: float, lengths: np.ndarray, K: float
) -> None:
    """Hold the trajectory pose target x_d = (x, y, φ), its key, and the L2_d that stretches
    cables of stiffness K [N/m] and lengths L1(x_d) [m] (m,) to the held distribution (held
    first, by :func:`hold_solution`) exactly there."""
    memory.key[0] = x
    memory.key[1] = y
    memory.key[2] = phi
    memory.flags[HAS_KEY] = 1
    hold_pose(memory, x, y, phi)
    memory.rest_length[:] = stretched_target(lengths, memory.tensions, K)


def hold_rest_length_target(memory: TargetMemory, rest_length: np.ndarray) -> None:
    """Hold the cable-space target L2_d [m] (m,); its pose and distribution are then unknown."""
    memory.rest_length[:] = rest_length
    memory.flags[:] = 0


def forget_solution(memory: TargetMemory) -> None:
    """Drop the held distribution (the next call distributes at the target pose again)."""
    memory.flags[HAS_SOLUTION] = 0


def forget_pose_target(memory: TargetMemory) -> None:
    """Forget a trajectory target: its key, its pose and its distribution."""
    memory.flags[:] = 0


def _status(solution: TensionSolution) -> str:
    if solution.fallback is not None:
        return fallback_status(solution.fallback)
    if solution.solver == "pseudo_inverse":
        return PSEUDO_INVERSE
    return solution.status


def _minimum_norm(W: np.ndarray, wrench: np.ndarray, out: np.ndarray) -> None:
    """The minimum-norm tensions W⁺ w [N] into ``out`` (m,): the numpy evaluation of the
    compiled minimum-norm solve (``cablesim.compiled.tension.minimum_norm``), with its
    arguments."""
    out[:] = pseudo_inverse_tensions(W, wrench)


def _minimum_norm_kernel() -> Any:
    """The compiled distribution's minimum-norm solve (``cablesim.compiled.tension``)."""
    from cablesim.compiled.tension import minimum_norm

    return minimum_norm


def _torque_kernel() -> Any:
    """:func:`cable_space_pd_torques` compiled (``cablesim.compiled.cable_space_pd``)."""
    from cablesim.compiled.cable_space_pd import compiled_torques

    return compiled_torques


class CableSpacePD(Controller):
    """Paper 000's cable-space PD with internal force and gravity compensation (eq. 18).

    Args:
        params: the controller's model of the robot (geometry, K, r, L0, Im, D, m, g).
        kp: Kp [N·m/rad]; kv: Kv [N·m·s/rad]; ks: Ks [N·m·s/m] (on L̇2 − L̇1 [m/s]). Each a
            scalar, shape (m,) (diagonal) or (m, m).
        target_rest_length: cable-space target L2_d [m], shape (m,); ``None`` takes the target
            pose from the reference trajectory point given to :meth:`compute`.
        gravity_compensation: include r Q_G (the distribution holds the weight); False makes the
            feedforward a pure internal force (W t = 0).
        internal_force: ``"current"`` or ``"target"`` (see the module docstring).
        tension: tension distribution options (bounds t_min, t_max [N], method, solver, fallback).
    """

    input_kind = "motor_torque"

    def __init__(
        self,
        params: KhosraviParams,
        kp: float | Sequence[float] | np.ndarray,
        kv: float | Sequence[float] | np.ndarray,
        ks: float | Sequence[float] | np.ndarray,
        *,
        target_rest_length: Sequence[float] | np.ndarray | None = None,
        gravity_compensation: bool = True,
        internal_force: str = "current",
        tension: TensionOptions | None = None,
    ) -> None:
        if internal_force not in INTERNAL_FORCE_MODES:
            raise ValueError(
                f"internal_force must be one of {INTERNAL_FORCE_MODES}, got {internal_force!r}"
            )
        self.params = params
        m = params.n_cables
        self.n_cables = m
        self.kp = gain_matrix(kp, m, "kp")
        self.kv = gain_matrix(kv, m, "kv")
        self.ks = gain_matrix(ks, m, "ks")
        self.gravity_compensation = bool(gravity_compensation)
        self.internal_force = internal_force
        self.tension_options = tension or TensionOptions()
        # the registered tension method of the options (cablesim.tension), for W of shape (3, m)
        self._distribution = make_distribution(self.tension_options, m, _TASK_DOF)
        # t_G = W⁺ w and the torque law: the compiled distribution's own minimum-norm solve and
        # the law compiled (one implementation for both loops) where numba's cache holds their
        # machine code at the first step, else numpy's least squares (equal to rounding: ~1e-13
        # N·m in the torques of khosravi2011_pose_target) and the law run by Python (the same
        # operations; ~35 µs more per period): the Python loop of a first run does not wait
        # seconds for their compile (loaded on first use: importing this module needs no numba)
        self._minimum_norm = KernelChoice("cached", _minimum_norm_kernel, "the minimum-norm solve")
        self._torques = KernelChoice("cached", _torque_kernel, "the cable-space PD torque law")
        r = params.winch_radius
        # the wrench the distribution produces: W t = −m g (hold the weight) or 0
        self._wrench = -params.gravity_wrench if self.gravity_compensation else np.zeros(_TASK_DOF)

        # Paper 000 §3.3: V̇ ≤ 0 needs Kv + D − r Ks positive definite.
        margin = self.kv + params.winch_damping * np.eye(m) - r * self.ks
        self.stability_margin = float(np.min(np.linalg.eigvalsh(0.5 * (margin + margin.T))))
        """smallest eigenvalue of Kv + D − r Ks [N·m·s/rad]; the paper's proof needs it > 0"""
        if self.stability_margin <= 0.0:
            warnings.warn(
                f"Kv + D − r Ks is not positive definite (smallest eigenvalue "
                f"{self.stability_margin:.4g} N·m·s/rad): paper 000's stability proof does not "
                "apply",
                RuntimeWarning,
                stacklevel=2,
            )

        self._fixed_target = target_rest_length is not None
        self.target_memory = target_memory(m)
        """the target memory (:class:`TargetMemory`), as the compiled kernel keeps it"""
        # the held distribution as the Python loop reports it (status, residual); its tensions
        # and W are in the memory
        self._target_solution: TensionSolution | None = None
        if target_rest_length is not None:
            self.set_target_rest_length(target_rest_length)

    # ------------------------------------------------------------------ construction
    @classmethod
    def fits(cls, facts: Any) -> str | None:
        """Why the law cannot drive the robot of ``facts`` (a
        :class:`~cablesim.scenario.RobotFacts` or a :class:`~cablesim.robot.Robot`: ``drive``,
        ``task``, ``n_cables``), or ``None`` where it can: elastic cables on winches (any
        number of them, at least the task's three DOF), a planar platform (x, y, φ): the
        stiffness and gravity model it takes from paper 000 is planar."""
        if facts.drive != "elastic_winch":
            return (
                f"cable_space_pd drives elastic_winch robots; this one is {facts.drive} "
                f"({facts.task})"
            )
        if facts.task != "planar":
            return (
                f"cable_space_pd's model of the robot (paper 000) is planar (x, y, φ); this "
                f"robot's task is {facts.task}"
            )
        if facts.n_cables < _TASK_DOF:
            return (
                f"cable_space_pd needs at least {_TASK_DOF} cables; this robot has {facts.n_cables}"
            )
        return None

    def kernel_params(self) -> dict[str, Any]:
        """What a compiled kernel needs of the controller's memory: ``fixed_target`` (a
        cable-space target is set), ``wrench`` (the wrench the internal force balances [N, N·m],
        shape (3,), a copy) and ``solver`` (:meth:`TensionSolver.kernel_params` of the reusable
        DAQP solver, None where the distribution uses none)."""
        return {
            "fixed_target": bool(self._fixed_target),
            "wrench": np.array(self._wrench, dtype=np.float64),
            "solver": self._distribution.kernel_params(),
        }

    @classmethod
    def from_config(cls, config: dict[str, Any], robot: Robot) -> CableSpacePD:
        """Build from a scenario's ``[controller]`` table (without ``type``).

        Keys: ``kp``, ``kv``, ``ks`` (scalars or one per cable), exactly one of
        ``target_rest_length`` [m] and ``target = "trajectory"``, optional
        ``gravity_compensation`` (default true), ``internal_force`` ("current" | "target") and
        the ``tension`` sub-table (:class:`TensionOptions`). The model parameters are read from
        ``robot`` (overrides included).
        """
        from cablesim.bridges.planar_elastic import params_from_robot

        reason = cls.fits(robot)
        if reason is not None:
            raise ValueError(reason)

        values = dict(config)
        known = {
            "kp",
            "kv",
            "ks",
            "target_rest_length",
            "target",
            "gravity_compensation",
            "internal_force",
            "tension",
        }
        unknown = sorted(set(values) - known)
        if unknown:
            raise ValueError(f"cable_space_pd: unknown key(s) {unknown}; known: {sorted(known)}")
        missing = [k for k in ("kp", "kv", "ks") if k not in values]
        if missing:
            raise ValueError(f"cable_space_pd: missing gain(s) {missing}")
        rest = values.get("target_rest_length")
        target = values.get("target")
        if (rest is None) == (target is None):
            raise ValueError("cable_space_pd: give exactly one of target_rest_length and target")
        tension = values.get("tension")
        if target is not None and target != "trajectory":
            raise ValueError(f"cable_space_pd: target must be 'trajectory', got {target!r}")
        return cls(
            params_from_robot(robot),
            values["kp"],
            values["kv"],
            values["ks"],
            target_rest_length=rest,
            gravity_compensation=bool(values.get("gravity_compensation", True)),
            internal_force=str(values.get("internal_force", "current")),
            tension=tension
            if isinstance(tension, TensionOptions)
            else TensionOptions.from_dict(tension),
        )

    # ------------------------------------------------------------------ targets
    def set_target_rest_length(self, rest_length: Sequence[float] | np.ndarray) -> None:
        """Set a cable-space target L2_d [m], shape (m,); the reference is then ignored."""
        L2 = np.array(rest_length, dtype=float).reshape(-1)
        if L2.shape != (self.n_cables,):
            raise ValueError(f"target_rest_length must have shape ({self.n_cables},)")
        self._fixed_target = True
        hold_rest_length_target(self.target_memory, L2)
        self._target_solution = None

    @property
    def target_rest_length(self) -> np.ndarray:
        """The current target L2_d [m], shape (m,)."""
        return self.target_memory.rest_length.copy()

    @property
    def target_motor_angle(self) -> np.ndarray:
        """q_d = (L2_d − L0)/r [rad], shape (m,)."""
        p = self.params
        return motor_angle_of(self.target_memory.rest_length, p.L0, p.winch_radius)

    def target_pose(self) -> np.ndarray:
        """The target pose (x, y, φ) [m, m, rad]: x_d, or the static equilibrium of L2_d."""
        memory = self.target_memory
        if memory.flags[HAS_POSE] == 0:
            # a cable-space target: the pose where the cables of length L2_d hold the platform
            x, y, phi = static_equilibrium(memory.rest_length, self.params).pose
            hold_pose(memory, float(x), float(y), float(phi))
        return memory.pose.copy()

    def _set_pose_target(self, pose: np.ndarray) -> None:
        memory = self.target_memory
        x, y, phi = (float(v) for v in pose)
        if not is_new_pose_target(memory, x, y, phi):
            return
        p = self.params
        jac, lengths = cable_kinematics(pose, p)
        W, solution = self._distribute(jac)
        hold_solution(memory, W, solution.tensions)
        self._target_solution = solution
        # stretch the cables by t_d / K at x_d so that they carry exactly t_d there
        hold_pose_target(memory, x, y, phi, lengths, p.stiffness)

    def _target_feedforward(self) -> TensionSolution:
        memory = self.target_memory
        if memory.flags[HAS_SOLUTION] == 0 or self._target_solution is None:
            W, solution = self._distribute(cable_jacobian(self.target_pose(), self.params))
            hold_solution(memory, W, solution.tensions)
            self._target_solution = solution
        return self._target_solution

    # ------------------------------------------------------------------ the law
    def distribute(self, pose: np.ndarray) -> TensionSolution:
        """The distribution's tensions [N], shape (m,), at ``pose`` (x, y, φ) with the model's
        structure matrix W = −J(x)ᵀ and the wrench −m g (or 0 without gravity compensation)."""
        return self._distribute(cable_jacobian(pose, self.params))[1]

    def _distribute(self, jac: np.ndarray) -> tuple[np.ndarray, TensionSolution]:
        """(W = −Jᵀ, shape (3, m), the distribution's solution there) for the cable Jacobian J,
        shape (m, 3)."""
        W = -jac.T
        return W, self._distribution.solve(W, self._wrench)

    def reset(self, state: RobotState) -> None:
        """Forget a trajectory target (a cable-space target stays)."""
        if not self._fixed_target:
            forget_pose_target(self.target_memory)
            self._target_solution = None

    def compute(self, t: float, state: RobotState, reference: Any) -> ControlOutput:
        """Motor torques u [N·m], shape (m,), for the state at ``t`` [s].

        ``reference`` is a trajectory point (its planar pose is the target x_d) unless a
        cable-space target is set, in which case it is ignored (it may be ``None``).
        """
        p = self.params
        r = p.winch_radius
        if not self._fixed_target:
            if reference is None:
                raise ValueError("CableSpacePD without target_rest_length needs a reference")
            self._set_pose_target(np.asarray(reference.task_position("planar"), dtype=float))

        if self.internal_force == "current":
            jac = state.jacobian
            if jac.shape != (p.n_cables, 3):
                # a state without the cable Jacobian: from the pose, as the plant would give it
                jac = cable_jacobian(np.asarray(state.task_position, dtype=float), p)
            W, solution = self._distribute(jac)
            tensions = solution.tensions
        else:
            solution = self._target_feedforward()
            W = self.target_memory.W
            tensions = self.target_memory.tensions

        # minimum-norm part of the distribution carries the weight; the rest is internal force
        m = p.n_cables
        gravity_tension = np.empty(m)
        self._minimum_norm.call(W, self._wrench, gravity_tension, otherwise=_minimum_norm)
        u = np.empty(m)
        Q = np.empty(m)
        arguments = (
            self.kp,
            self.kv,
            self.ks,
            r,
            p.L0,
            self.target_memory.rest_length,
            np.asarray(state.motor_angle, dtype=float),
            np.asarray(state.motor_velocity, dtype=float),
            np.asarray(state.cable_velocity, dtype=float),
            tensions,
            gravity_tension,
            u,
            Q,
        )
        self._torques.call(*arguments, otherwise=cable_space_pd_torques)
        return ControlOutput(
            command=u,
            tension_command=tensions.copy(),
            solver_status=_status(solution),
            feasible=bool(solution.feasible),
            info={
                "target_rest_length": self.target_rest_length,
                "target_motor_angle": self.target_motor_angle,
                "internal_force": Q,
                "gravity_term": -gravity_tension,  # Q_G [N], Jᵀ Q_G = G
                "tension_residual": solution.residual,
            },
        )
