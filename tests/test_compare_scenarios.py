"""`cablesim run --compare` on every shipped scenario: MuJoCo and the analytic plant, driven by the
same controller, agree within the foundation regression bounds."""

from __future__ import annotations

from pathlib import Path

import pytest

from cablesim.runner import run_scenario
from cablesim.scenario import load_scenario

SCENARIOS = sorted((Path(__file__).resolve().parents[1] / "scenarios").glob("*.toml"))

# The foundation bounds (open-loop regressions over 2 s): 1e-6 m for elastic cables, rigid cables
# and massless force-controlled cables, 1e-5 m with the cable-rod inertia model. A closed loop
# feeds the same bounded plant difference back through the same deterministic controller, so over
# these short horizons the bound carries over.
POSITION_TOL = {"planar_elastic": 1e-6, "cddr_scara": 1e-6, "kntu_cdrpm": 1e-5}
# the imported robots' scenarios: massless rigid force-controlled cables against the generic plant
POSITION_TOL.update({"caspr_": 1e-6, "wirex_": 1e-6})
# the suspended camera (robots/skycam4.toml): rigid cables on pulleys against the generic plant
POSITION_TOL["skycam4"] = 1e-6
# The slack-capable pulleys are compared with the rigid analytic model: the tendon limit's
# softness costs ~2e-6 m of position while the cables are taut (assets/cddr_scara/README.md), and
# a cable that goes slack may sag up to 7e-5 m — bounded here by the slack run's measured 6e-6 m
# deviation from the rigid MuJoCo run times 5.
SLACK_POSITION_TOL = 3e-5
# Horizon of each comparison [s]: long enough to leave the initial state (the controllers act
# within a few control periods), short enough that the analytic plants (~1 ms per period) keep CI
# fast.
HORIZON = 0.3


def _tolerance(robot: str) -> float:
    if robot.endswith("_slack"):
        return SLACK_POSITION_TOL
    for prefix, tol in POSITION_TOL.items():
        if robot.startswith(prefix):
            return tol
    raise AssertionError(f"no comparison bound for robot {robot}")


#: scenarios whose comparison took over 8 s in the full suite (2 workers on 2 shared cores, cold
#: kernel cache: 20-156 s, most of it compiling the loop with its plant): marked slow, so that
#: the quick loop (``-m "not slow"``) keeps the others and the full suite starts them first
SLOW_SCENARIOS = {
    "kntu_lspb_pinv",
    "kntu_lspb_qp",
    "kntu_freefall",
    "caroca_pulleys_pick_and_place",
    "cddr_scara_figure_eight",
    "cogiro_suspended_move",
    "trevisani2006_circle_slack",
    "skycam4_circle",
    "khosravi2011_pose_target",
    "khosravi2011_setpoint",
}


@pytest.mark.parametrize(
    "path",
    [pytest.param(p, marks=pytest.mark.slow) if p.stem in SLOW_SCENARIOS else p for p in SCENARIOS],
    ids=[p.stem for p in SCENARIOS],
)
def test_mujoco_and_analytic_plant_agree(path: Path, tmp_path: Path) -> None:
    scenario = load_scenario(path)
    period = scenario.period
    horizon = min(scenario.file.duration, max(period, round(HORIZON / period) * period))
    result = run_scenario(scenario, tmp_path, quiet=True, duration=horizon, compare=True)
    assert result.comparison is not None, result.summary.get("comparison")
    robot = scenario.file.robot.name
    deviation = result.comparison["position"]
    assert deviation <= _tolerance(robot), f"{path.name}: position deviation {deviation:.3e} m"
    assert result.summary["control_steps"] >= 1
