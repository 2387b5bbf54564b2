"""The compiled decentralised PD (paper 002) against its Python implementation.

The law's arithmetic (prediction, rotation error, PD wrench, feed-forward sum, clamp) is one set of
functions (``cablesim.control.decentralized_pd``, the PD wrench checked by hand in
``test_decentralized_pd.py``), and so is the platform model (cable geometry, M(x), h(x, ν):
``cablesim.bridges.spatial_platform``, checked against finite differences, paper 002's model and
MuJoCo in ``test_spatial_platform.py`` and ``test_generic_decentralized_pd.py``); what the
kernel does on its own is compared here: the choice of the model's terms from the controller's
options, the tension distribution and the statuses.

Each test steps the Python closed loop on the MuJoCo KNTU robot the way the runner does (a
trajectory point per period, the half-period prediction) and, at the visited states, calls the
kernel on the same state and reference: command, tension command, status and feasibility must be
those of :meth:`DecentralizedPD.compute`.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Callable
from typing import Any

import numba
import numpy as np
import pytest
from conftest import scenario_path
from scipy.optimize import linprog

from cablesim.analytic.kntu import KntuParams
from cablesim.compiled.buffers import (
    STATUS_NAMES,
    kernel_output,
    kernel_reference,
    kernel_state,
)
from cablesim.compiled.decentralized_pd import (
    ERROR_INFEASIBLE,
    STRUCTURE_PARAM,
    WRENCH_PARAM,
    compile_decentralized_pd,
    decentralized_pd_kernel,
)
from cablesim.control.decentralized_pd import DecentralizedPD
from cablesim.control.tension_options import TensionOptions
from cablesim.control.tension_solution import BOUND_TOL
from cablesim.exceptions import InfeasibleTensions
from cablesim.runner import prepare_run
from cablesim.scenario import load_scenario
from cablesim.trajectories import TrajectoryPoint

QP_SCENARIO = scenario_path("kntu_lspb_qp")
PINV_SCENARIO = scenario_path("kntu_lspb_pinv")

# Compare at every STRIDE-th period of the 3500: 700 states spread over the whole move and rest.
STRIDE = 5

# The pseudo-inverse: the kernel solves the normal equations Wᵀ(W Wᵀ)⁻¹ where Python uses
# lstsq's SVD. Tensions of 10–1000 N, a structure matrix with condition number ~10² (short
# moment arms): the normal equations lose cond(W)² ≈ 1e4 ulps, ~1e-12 relative; 1e-9 N is that
# with three decades of room.
ROUNDOFF_TOL = 1e-9  # [N]
# The requested wrench and W: the same functions, interpreted and compiled. numba compiles
# without fastmath (the same IEEE operations in the same order); only the library calls (sin,
# cos, atan2 of the rotation error) may round an ulp apart, carried through the PD gains:
# 1e-12 N is ~20 ulps of the largest term (|𝓕| ~ 50 N from the weight).
WRENCH_TOL = 1e-12  # [N, N·m]
# QP and LP through DAQP on both sides: the same active set, the tensions then solve the same
# equality-constrained system, so they differ by the round-off of that solve (above) unless the
# active set differs, which DAQP's primal tolerance (BOUND_TOL = 1e-6 N) can decide for a
# bound crossed by less than it. The solution agrees to DAQP's tolerance.
DAQP_TOL = BOUND_TOL  # [N]


# ---------------------------------------------------------------------------------- helpers
def kernel_call(compiled: Any, t: float, state: Any, point: Any) -> tuple[int, Any]:
    """(return code, KOutput) of the compiled controller for a RobotState and a point."""
    out = kernel_output(compiled.params[2].shape[0])
    code = compiled.kernel(t, kernel_state(state), kernel_reference(point), compiled.params, out)
    return int(code), out


class Deviation:
    """Largest deviations between kernel and Python over the visited states."""

    def __init__(self) -> None:
        self.command = 0.0
        self.tension = 0.0
        self.statuses: dict[str, int] = {}
        self.count = 0

    def add(self, compiled: Any, t: float, state: Any, point: Any, py: Any) -> Any:
        """Compare one period; returns the kernel's KOutput."""
        code, out = kernel_call(compiled, t, state, point)
        assert code == 0, compiled.errors.get(code, code)
        name = STATUS_NAMES[int(out.status[0])]
        assert name == py.solver_status, (t, name, py.solver_status)
        assert bool(out.feasible[0]) == bool(py.feasible), t
        self.command = max(self.command, float(np.max(np.abs(out.command - py.command))))
        self.tension = max(
            self.tension, float(np.max(np.abs(out.tension_command - py.tension_command)))
        )
        self.statuses[name] = self.statuses.get(name, 0) + 1
        self.count += 1
        return out


def run_loop(
    scenario_path: str,
    controller: DecentralizedPD | None = None,
    stride: int = STRIDE,
    extra: Callable[[Any, Any], None] | None = None,
) -> tuple[Deviation, DecentralizedPD]:
    """Step the Python closed loop of a scenario (with ``controller`` in place of the
    scenario's when given) and compare the kernel at every ``stride``-th period;
    ``extra(python output, kernel output)`` runs after each comparison."""
    scenario = load_scenario(scenario_path)
    robot, state, trajectory, scenario_controller = prepare_run(scenario)
    ctrl = scenario_controller if controller is None else controller
    if controller is not None:
        # what the runner does to the controllers it builds
        ctrl.period = scenario.period
    compiled = compile_decentralized_pd(ctrl)
    assert compiled is not None
    ctrl.reset(state)
    dev = Deviation()
    for k in range(scenario.n_periods):
        t = k * scenario.period
        point = trajectory.evaluate(t)
        out = ctrl.compute(t, state, point)
        if k % stride == 0:
            kout = dev.add(compiled, t, state, point, out)
            if extra is not None:
                extra(out, kout)
        robot.step(np.asarray(out.command, dtype=float), scenario.steps_per_period)
        state = robot.state()
    return dev, ctrl


def modified(scenario_path: str, **changes: Any) -> tuple[dict[str, Any], Any]:
    """(the scenario's controller table with ``changes`` merged in, its robot)."""
    scenario = load_scenario(scenario_path)
    robot, _, _, _ = prepare_run(scenario)
    config = copy.deepcopy(dict(scenario.controller_config))
    tension = dict(config.get("tension") or {})
    tension.update(changes.pop("tension", {}))
    config["tension"] = tension
    config.update(changes)
    return config, robot


def point(
    position: Any,
    orientation: Any = (1.0, 0.0, 0.0, 0.0),
    velocity: Any = (0.0, 0.0, 0.0),
    acceleration: Any = (0.0, 0.0, 0.0),
    angular_velocity: Any = (0.0, 0.0, 0.0),
    angular_acceleration: Any = (0.0, 0.0, 0.0),
) -> TrajectoryPoint:
    return TrajectoryPoint(
        0.0,
        np.array(position, dtype=float),
        np.array(velocity, dtype=float),
        np.array(acceleration, dtype=float),
        np.array(orientation, dtype=float),
        np.array(angular_velocity, dtype=float),
        np.array(angular_acceleration, dtype=float),
        math.nan,
    )


# ---------------------------------------------------------------------------------- scenarios
def test_lspb_qp_matches_python() -> None:
    dev, _ = run_loop(QP_SCENARIO)
    assert dev.count >= 500
    assert dev.statuses == {"optimal": dev.count}
    assert dev.tension <= DAQP_TOL
    assert dev.command <= DAQP_TOL


def test_lspb_pinv_matches_python() -> None:
    dev, _ = run_loop(PINV_SCENARIO)
    assert dev.count >= 500
    # the lower cables are asked to push on every step (the scenario's comment)
    assert dev.statuses == {"pseudo_inverse:clamped": dev.count}
    assert dev.tension <= ROUNDOFF_TOL
    assert dev.command <= ROUNDOFF_TOL


@pytest.mark.parametrize("feedforward", ["gravity", "none"])
def test_feedforward_modes_match_python(feedforward: str) -> None:
    config, robot = modified(QP_SCENARIO, feedforward=feedforward)
    ctrl = DecentralizedPD.from_config(config, robot)
    assert ctrl.feedforward == feedforward
    dev, _ = run_loop(QP_SCENARIO, ctrl, stride=STRIDE)
    assert dev.count >= 500
    assert dev.tension <= DAQP_TOL
    assert dev.command <= DAQP_TOL


def test_lp_matches_python_and_highs() -> None:
    config, robot = modified(QP_SCENARIO, tension={"method": "lp", "t_ref": None})
    ctrl = DecentralizedPD.from_config(config, robot)
    opts = ctrl.tension
    vertex = [0.0]

    def against_highs(py: Any, out: Any) -> None:
        # the optimal vertex of min Σ t, W t = 𝓕, t in the bounds, by HiGHS on the same W, 𝓕
        res = linprog(
            np.ones(8),
            A_eq=py.info["structure_matrix"],
            b_eq=py.info["wrench"],
            bounds=[(opts.t_min, opts.t_max)] * 8,
            method="highs",
        )
        assert res.status == 0
        vertex[0] = max(vertex[0], float(np.max(np.abs(out.tension_command - res.x))))

    dev, _ = run_loop(QP_SCENARIO, ctrl, stride=STRIDE, extra=against_highs)
    assert dev.count >= 500
    assert dev.statuses == {"optimal": dev.count}
    # DAQP's LP (proximal-point iterations) stops within its tolerance of the vertex
    assert dev.tension <= DAQP_TOL
    # the kernel's vertex is exact: HiGHS's basis solve gives the same one to round-off
    assert vertex[0] <= ROUNDOFF_TOL


def test_pinv_unclamped() -> None:
    # The minimum-norm tensions are orthogonal to the positive internal-force vectors of W's null
    # space, so any nonzero wrench has a cable pushing; the bare PD at rest on its reference asks
    # for no wrench at all: zero tensions, nothing clamped.
    config, robot = modified(PINV_SCENARIO, feedforward="none")
    ctrl = DecentralizedPD.from_config(config, robot)
    ctrl.period = 1e-3
    compiled = compile_decentralized_pd(ctrl)
    assert compiled is not None
    state = robot.state()
    ref = point(state.position, state.orientation)
    py = ctrl.compute(0.0, state, ref)
    code, out = kernel_call(compiled, 0.0, state, ref)
    assert code == 0
    assert STATUS_NAMES[int(out.status[0])] == py.solver_status
    assert bool(out.feasible[0]) == py.feasible
    assert np.max(np.abs(out.command - py.command)) <= ROUNDOFF_TOL


# ---------------------------------------------------------------------------------- model options
def random_states(robot: Any, rng: np.random.Generator, n: int) -> list[Any]:
    """RobotStates of the KNTU robot at random poses and twists near the frame's centre."""
    base = robot.state()
    states = []
    for _ in range(n):
        s = copy.copy(base)
        s.position = rng.uniform(-0.2, 0.2, 3)
        axis = rng.normal(size=3)
        angle = rng.uniform(0.0, math.radians(8.0))
        axis /= np.linalg.norm(axis)
        s.orientation = np.concatenate(([math.cos(angle / 2)], math.sin(angle / 2) * axis))
        s.linear_velocity = rng.uniform(-0.3, 0.3, 3)
        s.angular_velocity = rng.uniform(-0.5, 0.5, 3)
        states.append(s)
    return states


def random_points(rng: np.random.Generator, n: int) -> list[TrajectoryPoint]:
    pts = []
    for _ in range(n):
        axis = rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        angle = rng.uniform(0.0, math.radians(8.0))
        pts.append(
            point(
                rng.uniform(-0.2, 0.2, 3),
                np.concatenate(([math.cos(angle / 2)], math.sin(angle / 2) * axis)),
                rng.uniform(-0.3, 0.3, 3),
                rng.uniform(-1.0, 1.0, 3),
                rng.uniform(-0.5, 0.5, 3),
                rng.uniform(-1.0, 1.0, 3),
            )
        )
    return pts


# the kernel's choice of the model's terms (feed-forward mode, rod inertia, rod weight) and its
# half period, each setting once; the terms themselves are one code (module docstring)
@pytest.mark.parametrize(
    "feedforward,inertia,weight,period",
    [
        ("full", True, True, 2e-3),
        ("full", False, False, None),
        ("gravity", False, True, 2e-3),
        ("gravity", True, False, None),
        ("none", True, True, 2e-3),
    ],
)
def test_model_options_match_python(
    feedforward: str, inertia: bool, weight: bool, period: float | None
) -> None:
    scenario = load_scenario(QP_SCENARIO)
    robot, _, _, _ = prepare_run(scenario)
    ctrl = DecentralizedPD(
        KntuParams(rho=0.05),  # heavier rods than Table I: their terms count in the wrench
        kp=[100.0, 120.0, 140.0, 20.0, 30.0, 40.0],
        kd=[10.0, 11.0, 12.0, 2.0, 3.0, 4.0],
        tension=TensionOptions(method="pinv", t_max=1000.0),
        feedforward=feedforward,
        cable_inertia=inertia,
        cable_weight=weight,
        period=period,
    )
    compiled = compile_decentralized_pd(ctrl)
    assert compiled is not None
    rng = np.random.default_rng(7)
    worst = 0.0
    for s, p in zip(random_states(robot, rng, 50), random_points(rng, 50), strict=True):
        py = ctrl.compute(0.0, s, p)
        code, out = kernel_call(compiled, 0.0, s, p)
        assert code == 0
        assert np.max(np.abs(compiled.params[WRENCH_PARAM] - py.info["wrench"])) <= WRENCH_TOL
        W = compiled.params[STRUCTURE_PARAM]
        assert np.max(np.abs(W - py.info["structure_matrix"])) <= WRENCH_TOL
        assert STATUS_NAMES[int(out.status[0])] == py.solver_status
        assert bool(out.feasible[0]) == py.feasible
        worst = max(worst, float(np.max(np.abs(out.tension_command - py.tension_command))))
    assert worst <= ROUNDOFF_TOL


# ---------------------------------------------------------------------------------- out of reach
def far_reference_case(fallback: str, method: str = "qp") -> tuple[DecentralizedPD, Any, Any]:
    config, robot = modified(QP_SCENARIO, tension={"fallback": fallback, "method": method})
    if method == "lp":
        config["tension"]["t_ref"] = None
    ctrl = DecentralizedPD.from_config(config, robot)
    state = robot.state()
    # 1 m off and 90° about x: K_p asks for 157 N·m about x, which tensions in [10, 1000] N on
    # the platform's short moment arms cannot give (30° still can at the centroid)
    turn = math.radians(90.0)
    ref = point((1.0, 0.0, 0.0), (math.cos(turn / 2), math.sin(turn / 2), 0.0, 0.0))
    return ctrl, state, ref


@pytest.mark.parametrize("method", ["qp", "lp"])
@pytest.mark.parametrize("fallback", ["least_violation", "clip"])
def test_fallback_matches_python(method: str, fallback: str) -> None:
    ctrl, state, ref = far_reference_case(fallback, method)
    compiled = compile_decentralized_pd(ctrl)
    assert compiled is not None
    py = ctrl.compute(0.0, state, ref)
    assert not py.feasible
    code, out = kernel_call(compiled, 0.0, state, ref)
    assert code == 0
    assert STATUS_NAMES[int(out.status[0])] == py.solver_status == f"fallback:{fallback}"
    assert int(out.feasible[0]) == 0
    assert np.max(np.abs(out.tension_command - py.tension_command)) <= DAQP_TOL
    assert np.max(np.abs(out.command - py.command)) <= DAQP_TOL


def test_raise_returns_error_code() -> None:
    ctrl, state, ref = far_reference_case("raise")
    compiled = compile_decentralized_pd(ctrl)
    assert compiled is not None
    with pytest.raises(InfeasibleTensions):
        ctrl.compute(0.0, state, ref)
    code, _ = kernel_call(compiled, 0.0, state, ref)
    assert code == ERROR_INFEASIBLE
    assert "InfeasibleTensions" in compiled.errors[code]


def test_other_backend_is_not_covered() -> None:
    config, robot = modified(QP_SCENARIO, tension={"solver": "clarabel"})
    assert compile_decentralized_pd(DecentralizedPD.from_config(config, robot)) is None


# ------------------------------------------------------------------------- compiled callers
# not cached: numba stamps a cached function by its own file alone, and this one's machine code
# holds the kernel's, so a cached copy would keep testing the kernel as it was before an edit
@numba.njit
def _call_loop(n, state, ref, params, out):
    code = 0
    for k in range(n):
        code |= decentralized_pd_kernel(k * 1e-3, state, ref, params, out)
    return code


@pytest.mark.parametrize("scenario_path", [QP_SCENARIO, PINV_SCENARIO], ids=["qp", "pinv"])
def test_kernel_in_a_compiled_loop(scenario_path: str) -> None:
    """The kernel called from compiled code returns 0: the platform at rest on its reference
    (t = 0), and at rest 1.5 s behind it (a large wrench, the QP's active set at work). Its cost
    per call is in ``tools/bench_kernels.py``."""
    _, state, trajectory, ctrl = prepare_run(load_scenario(scenario_path))
    compiled = compile_decentralized_pd(ctrl)
    assert compiled is not None
    out = kernel_output(8)
    for t_ref in (0.0, 1.5):
        ks, kr = kernel_state(state), kernel_reference(trajectory.evaluate(t_ref))
        assert _call_loop(10, ks, kr, compiled.params, out) == 0
