"""The compiled computed-torque law (paper 001) against the Python ComputedTorque, period by
period over whole scenarios on the MuJoCo robots cddr_scara and cddr_scara_slack.

The model terms (``scara_dynamics_terms``: M_eqX, N_X, U, L) and the pulley feedback
(``pulley_position``, ``pulley_velocity``) are one implementation for both loops, checked in
``test_cddr_scara.py`` against MuJoCo's mass matrix and bias, the Lagrangian by finite
differences and the cable kinematics' round trip. What the kernel does on its own is compared
here: its tension distribution (against DAQP in the Python law), the per-step bounds, the
clipping, the status and the error codes."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from cablesim.compiled.buffers import (
    STATUS_NAMES,
    kernel_output,
    kernel_reference,
    kernel_state,
)
from cablesim.compiled.computed_torque import (
    ERR_REACH,
    ERROR_INFEASIBLE,
    compile_computed_torque,
)
from cablesim.control.computed_torque import ComputedTorque
from cablesim.control.tension_solution import BOUND_TOL
from cablesim.exceptions import InfeasibleTensions
from cablesim.runner import prepare_run
from cablesim.scenario import load_scenario

SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"

# Commanded torques [N·m], absolute. The kernel repeats the Python law's operations up to the
# distribution; there DAQP solves the LP by proximal-point iterations and stops with the active
# bounds and the wrench met to ~1e-11 N (observed: cables at T = 0 left at 5e-12 N, residual
# 2e-11 N), while the kernel's active-set method lands on the exact vertex; the free tensions then
# differ by ~1e-10 N, 1e-12 N·m after × r = 9 mm (the QP and the pseudo-inverse: 1e-14 N·m, the
# round-off of the 2×2 solves). 1e-9 N·m is the agreement the compiled loop must give, 1000× the
# observed differences and 9× below DAQP's primal tolerance in torque (BOUND_TOL × r), the size at
# which a bound DAQP leaves inactive would show.
TAU_ATOL = 1e-9
# Out of reach, the least-violation fallback: DAQP's least-violation QP (singular Hessian, proximal
# iterations) may stop with a bound-active tension off its bound by up to its primal tolerance
# primal_tol = BOUND_TOL [N] (observed: 3.5e-8 N below a lower bound); the kernel's exact active
# set sits on it. The tensions may then differ by BOUND_TOL, the torques by BOUND_TOL × r.
FALLBACK_T_ATOL = BOUND_TOL


def _compare(
    name: str,
    tension: dict | None = None,
    extra: dict | None = None,
    periods: int | None = None,
    t_atol: float | None = None,
) -> dict:
    """Run the Python loop of scenario ``name`` and check the kernel at every period: torques
    within ``t_atol`` × r (default TAU_ATOL), tensions within ``t_atol`` [N] (default
    TAU_ATOL / r: the tensions are (τ − offset)/r). Returns the maximum deviations, the status
    strings seen and the number of infeasible periods."""
    scenario = load_scenario(SCENARIOS / f"{name}.toml")
    robot, state, trajectory, controller = prepare_run(scenario)
    if tension is not None or extra is not None:
        cfg = dict(scenario.controller_config)
        cfg["tension"] = {**dict(cfg.get("tension") or {}), **(tension or {})}
        cfg.update(extra or {})
        controller = ComputedTorque.from_config(cfg, robot)
    compiled = compile_computed_torque(controller)
    assert compiled is not None
    r = controller.params.r
    tau_atol = TAU_ATOL if t_atol is None else t_atol * r
    ten_atol = tau_atol / r
    out_k = kernel_output(4)
    n = scenario.n_periods if periods is None else periods
    assert n <= 2500
    dev_tau = dev_t = 0.0
    statuses: set[str] = set()
    infeasible = 0
    controller.reset(state)
    for k in range(n):
        t = k * scenario.period
        ref = trajectory.evaluate(t)
        out = controller.compute(t, state, ref)
        rc = compiled.kernel(
            t, kernel_state(state), kernel_reference(ref, 2), compiled.params, out_k
        )
        assert rc == 0, compiled.errors.get(rc, rc)
        tau = np.asarray(out.command, dtype=float)
        ten = np.asarray(out.tension_command, dtype=float)
        np.testing.assert_allclose(
            out_k.command, tau, rtol=0.0, atol=tau_atol, err_msg=f"{name} period {k}"
        )
        np.testing.assert_allclose(
            out_k.tension_command, ten, rtol=0.0, atol=ten_atol, err_msg=f"{name} period {k}"
        )
        assert STATUS_NAMES[int(out_k.status[0])] == out.solver_status, (name, k)
        assert bool(out_k.feasible[0]) == bool(out.feasible), (name, k)
        dev_tau = max(dev_tau, float(np.max(np.abs(out_k.command - tau))))
        dev_t = max(dev_t, float(np.max(np.abs(out_k.tension_command - ten))))
        statuses.add(out.solver_status)
        infeasible += not out.feasible
        robot.step(tau, scenario.steps_per_period)
        state = robot.state(tension=False)
    return {"tau": dev_tau, "tension": dev_t, "statuses": statuses, "infeasible": infeasible}


@pytest.mark.parametrize(
    "name",
    [
        "trevisani2006_step",
        "trevisani2006_line",
        "trevisani2006_circle",
        "trevisani2006_circle_slack",
    ],
)
def test_scenarios(name: str) -> None:
    """The paper's runs (LP min Σ τ, least-violation fallback; the slack run with pulley
    feedback): the same torques, tensions, status and feasibility at every period."""
    _compare(name)


@pytest.mark.parametrize(
    ("name", "tension"),
    [
        ("trevisani2006_line", {"method": "qp"}),  # t_max = ∞: target t_min = 0
        ("trevisani2006_circle", {"method": "qp", "t_min": 1.0, "t_max": 400.0}),
        ("trevisani2006_circle_slack", {"method": "qp", "t_min": 2.0, "t_ref": 30.0}),
        ("trevisani2006_step", {"method": "pinv"}),
        ("trevisani2006_circle", {"method": "pinv"}),
        ("trevisani2006_circle_slack", {"method": "pinv", "t_min": 0.0}),
    ],
)
def test_qp_and_pinv(name: str, tension: dict) -> None:
    """QP towards a fixed target within the per-step torque bounds, and the minimum-norm
    tensions (feasibility flagged by t ≥ t_min and |τ| ≤ τ_max)."""
    _compare(name, tension)


@pytest.mark.parametrize("method", ["lp", "qp"])
@pytest.mark.parametrize("fallback", ["least_violation", "clip"])
def test_torque_limit_fallbacks(method: str, fallback: str) -> None:
    """A torque limit below the step's need (12.1 N·m at t = 0): the first periods are out of
    reach, so the fallback tensions, status and flag must match too."""
    dev = _compare(
        "trevisani2006_step",
        {"method": method, "fallback": fallback},
        {"torque_limit": 3.0},
        periods=400,
        t_atol=FALLBACK_T_ATOL if fallback == "least_violation" else None,
    )
    assert dev["infeasible"] > 0
    assert f"fallback:{fallback}" in dev["statuses"]


def test_raise_and_reach_errors() -> None:
    """fallback "raise": the kernel returns ERROR_INFEASIBLE where Python raises
    InfeasibleTensions; a position out of the SCARA's reach returns ERR_REACH (ValueError)."""
    scenario = load_scenario(SCENARIOS / "trevisani2006_step.toml")
    robot, state, trajectory, controller = prepare_run(scenario)
    cfg = dict(scenario.controller_config)
    cfg["tension"] = {**dict(cfg.get("tension") or {}), "fallback": "raise"}
    cfg["torque_limit"] = 3.0
    controller = ComputedTorque.from_config(cfg, robot)
    compiled = compile_computed_torque(controller)
    assert compiled is not None
    ref = trajectory.evaluate(0.0)
    with pytest.raises(InfeasibleTensions):
        controller.compute(0.0, state, ref)
    out_k = kernel_output(4)
    rc = compiled.kernel(0.0, kernel_state(state), kernel_reference(ref, 2), compiled.params, out_k)
    assert rc == ERROR_INFEASIBLE
    assert "InfeasibleTensions" in compiled.errors[rc]

    far = replace(state, task_position=np.array([0.0, 1.5]))  # 1.85 m from the SCARA base
    with pytest.raises(ValueError, match="reach"):
        controller.compute(0.0, far, ref)
    rc = compiled.kernel(0.0, kernel_state(far), kernel_reference(ref, 2), compiled.params, out_k)
    assert rc == ERR_REACH


def test_not_covered() -> None:
    """A qpsolvers backend other than DAQP for the LP/QP: the Python path (None); "pinv" uses
    no solver, so it compiles whatever the backend name."""
    scenario = load_scenario(SCENARIOS / "trevisani2006_step.toml")
    robot, *_ = prepare_run(scenario)
    cfg = dict(scenario.controller_config)
    for method, covered in (("lp", False), ("qp", False), ("pinv", True)):
        cfg["tension"] = {"method": method, "solver": "clarabel"}
        controller = ComputedTorque.from_config(cfg, robot)
        assert (compile_computed_torque(controller) is not None) is covered
