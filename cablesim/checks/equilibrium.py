"""The initial state under overrides that change the static equilibrium.

A keyframe that holds the platform at rest for the file's parameters (``planar_elastic``'s
``home``: rest lengths and holding torques for K = 100 N/m) is no equilibrium once an override
changes the stiffness, the payload or gravity: with ``cable_stiffness = 1e4`` the same rest
lengths stretch the cables to ~40 kN. :func:`restore_equilibrium` notices this (the initial state
is at rest for the robot without those overrides, not for the robot with them) and re-solves
the initial state at the same pose:

1. the tensions t that hold the platform, W t = −g (g: the weight wrench from MuJoCo's bias
   forces), from the robot's own tension distribution (the controller's ``[controller.tension]``
   QP: bounds t_min, t_max capped at the rating, preferred tension t_ref);
2. the rest lengths L2 = L1 − t/K that make the elastic cables carry t;
3. the holding commands that keep each winch at rest against its cable;

and checks the result in MuJoCo: every generalised force of the model balances,
max |M q̈| ≤ :data:`EQUILIBRIUM_TOL`. Where no tensions within the bounds hold the platform, or the
rest lengths would not be positive, it refuses with the numbers (:class:`EquilibriumUnavailable`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any
from weakref import WeakKeyDictionary

import mujoco
import numpy as np

from cablesim.exceptions import CablesimError, InfeasibleTensions

if TYPE_CHECKING:
    from collections.abc import Callable

    from cablesim.robot import Robot
    from cablesim.scenario import Scenario

__all__ = [
    "EQUILIBRIUM_OVERRIDES",
    "EQUILIBRIUM_TOL",
    "EquilibriumOutcome",
    "EquilibriumUnavailable",
    "equilibrium_residual",
    "outcome_of",
    "restore_equilibrium",
]

#: the largest generalised force imbalance [N, N·m] of a state at rest that is an equilibrium
#: (the keyframes hold to ~1e-10 N; 1e-6 N is the tension solvers' own residual target)
EQUILIBRIUM_TOL = 1e-6
#: overrides that move the static equilibrium of an elastic-cable robot
EQUILIBRIUM_OVERRIDES = ("cable_stiffness", "payload_mass", "gravity")


class EquilibriumUnavailable(CablesimError):
    """The initial state is no equilibrium under the overrides and none can be solved for."""


@dataclass
class EquilibriumOutcome:
    """What :func:`restore_equilibrium` did."""

    action: str
    """"re-solved" (new rest lengths and holding commands) or "kept" (nothing to do)"""
    message: str
    residual_before: float = 0.0
    """max |M q̈| of the initial state as given [N, N·m]"""
    residual: float = 0.0
    """max |M q̈| after the re-solve [N, N·m]"""
    tensions: list[float] | None = None
    rest_lengths: list[float] | None = None
    commands: list[float] | None = None


#: the outcome of the last :func:`restore_equilibrium` that changed a robot, by robot
_OUTCOMES: WeakKeyDictionary[Any, EquilibriumOutcome] = WeakKeyDictionary()


def outcome_of(robot: Robot) -> EquilibriumOutcome | None:
    """What :func:`restore_equilibrium` did to ``robot`` (None: nothing)."""
    return _OUTCOMES.get(robot)


def equilibrium_residual(robot: Robot) -> float:
    """max |M q̈| [N, N·m] over every DOF at the current state and command: the generalised force
    imbalance (0 at an equilibrium). Leaves the robot's state as it is."""
    model, data = robot.model, robot.data
    robot.forward()
    force = np.zeros(model.nv)
    mujoco.mj_mulM(model, data, force, data.qacc)
    return float(np.max(np.abs(force))) if model.nv else 0.0


def _at_rest(robot: Robot) -> bool:
    return bool(np.all(robot.data.qvel == 0.0))


def restore_equilibrium(
    robot: Robot,
    scenario: Scenario,
    apply_initial: Callable[[Robot], None],
    t_min: float,
    t_max: np.ndarray,
    t_ref: float | None,
) -> EquilibriumOutcome | None:
    """Re-solve the initial state of an elastic-cable robot when overrides broke its equilibrium.

    Args:
        robot: the robot in the scenario's initial state (changed in place when re-solved).
        scenario: the scenario (its overrides and robot file).
        apply_initial: puts a robot into the scenario's initial state (used on the robot built
            without the equilibrium overrides).
        t_min, t_max, t_ref: tension bounds and preferred tension [N] of the distribution.

    Returns:
        None where nothing applies (no equilibrium override, not elastic cables, not at rest, or
        not an equilibrium even without the overrides); an outcome otherwise.

    Raises:
        EquilibriumUnavailable: no tensions within the bounds hold the platform at the initial
            pose, or the rest lengths they need are not positive.
    """
    if not robot.drive.elastic or not _at_rest(robot):
        return None
    overrides = dict(scenario.overrides or {})
    changed = [k for k in EQUILIBRIUM_OVERRIDES if overrides.get(k) is not None]
    if not changed:
        return None
    before = equilibrium_residual(robot)
    if before <= EQUILIBRIUM_TOL:
        return None
    from cablesim.robot import Robot as RobotClass

    base_overrides = {k: v for k, v in overrides.items() if k not in EQUILIBRIUM_OVERRIDES}
    source = scenario.robot_name if scenario.path is not None else str(scenario.robot_path)
    base = RobotClass.load(source, base_overrides)
    apply_initial(base)
    if equilibrium_residual(base) > EQUILIBRIUM_TOL:
        return None  # not an equilibrium for the file's values either: the scenario's choice
    names = ", ".join(f"{k} = {overrides[k]!r}" for k in changed)
    outcome = _resolve(robot, names, before, t_min, t_max, t_ref)
    _OUTCOMES[robot] = outcome
    return outcome


def _resolve(
    robot: Robot, names: str, before: float, t_min: float, t_max: np.ndarray, t_ref: float | None
) -> EquilibriumOutcome:
    from cablesim.control.tension_distribution import solve_tensions
    from cablesim.workspace.geometry import task_dynamics_mujoco

    model, data = robot.model, robot.data
    state = robot.state()
    held = state.tension
    quat = state.orientation if robot.task_kind.free_rotation else None
    _, gravity = task_dynamics_mujoco(robot, state.task_position, quat)
    W = robot.structure_matrix()
    pose = ", ".join(f"{v:.6g}" for v in state.task_position)
    try:
        solution = solve_tensions(W, -gravity, t_min, t_max, t_ref=t_ref, fallback="raise")
    except InfeasibleTensions as err:
        raise EquilibriumUnavailable(
            f"with {names} the initial state is no equilibrium (cables at "
            f"{_fmt(held)} N, force imbalance {before:.4g} N) and no tensions in "
            f"[{t_min:g}, {float(np.min(t_max)):g}] N hold the platform at ({pose}): {err}"
        ) from None
    t = np.asarray(solution.tensions, dtype=float)
    named = robot.kernel_ids()
    stiffness = model.tendon_stiffness[named["tendons"]]
    rest = state.cable_length - t / stiffness
    if not np.all(rest > 0.0):
        raise EquilibriumUnavailable(
            f"with {names} the cables would need rest lengths {_fmt(rest)} m to carry "
            f"{_fmt(t)} N at ({pose}): not all positive"
        )
    robot.set_rest_lengths(rest)
    # holding commands: with the command at zero, each winch DOF feels a force f0 (its cable's
    # pull, friction is zero at rest); the actuator adds gear·u there, so u = −f0/gear
    ids = named["actuators"]
    data.ctrl[ids] = 0.0
    robot.forward()
    force = np.zeros(model.nv)
    mujoco.mj_mulM(model, data, force, data.qacc)
    commands = np.empty(robot.n_cables)
    for k, act in enumerate(ids):
        dof = int(model.jnt_dofadr[int(model.actuator_trnid[act, 0])])
        commands[k] = -force[dof] / float(model.actuator_gear[act, 0])
    data.ctrl[ids] = commands
    residual = equilibrium_residual(robot)
    if residual > EQUILIBRIUM_TOL:
        raise EquilibriumUnavailable(
            f"with {names} the re-solved initial state still has a force imbalance of "
            f"{residual:.4g} N (tensions {_fmt(t)} N at ({pose}))"
        )
    message = (
        f"re-solved for {names}: the file's initial state held {_fmt(held)} N (force imbalance "
        f"{before:.4g} N); now tensions {_fmt(t)} N, rest lengths {_fmt(rest)} m, holding "
        f"commands {_fmt(commands)}, residual {residual:.2g} N"
    )
    return EquilibriumOutcome(
        "re-solved",
        message,
        residual_before=before,
        residual=residual,
        tensions=t.tolist(),
        rest_lengths=rest.tolist(),
        commands=commands.tolist(),
    )


def _fmt(values: Any) -> str:
    return "[" + ", ".join(f"{float(v):.6g}" for v in np.ravel(values)) + "]"
