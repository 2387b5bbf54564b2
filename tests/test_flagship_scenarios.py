"""The flagship scenarios on real imported robots, and the tools on an imported robot.

``scenarios/ipanema1_pick_and_place.toml`` (IPAnema 1, 8 cables, a three-segment LSPB
pick-and-place), ``scenarios/cogiro_suspended_move.toml`` (CoGiRo, 8 suspended cables, centre of
mass 0.26 m off the reference point, an LSPB move with a turn) and
``scenarios/caroca_pulleys_pick_and_place.toml`` (CAROCA, 8 cables over swivel pulleys, a
three-segment LSPB pick-and-place; controller and generic plant on the wrapped cables) run through
``cablesim run`` (a subprocess, the compiled loop): the logged tracking error within the bound
derived from the trajectory, the gains and the platform's mass matrix
(tests/test_generic_decentralized_pd.py's ``tracking_bound``), every tension within the QP's
bounds, the platform at the end point; and ``--compare`` against the generic Newton–Euler plant
within the foundation bound. Then a smoke test of ``cablesim workspace``, ``cablesim render``,
``cablesim plot`` and a dm_control environment on imported robots.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from test_generic_decentralized_pd import tracking_bound

from cablesim.control.decentralized_pd import rotation_error
from cablesim.control.tension_solution import BOUND_TOL
from cablesim.recording import read_mcap
from cablesim.robot import Robot
from cablesim.runner import prepare_run, run_scenario
from cablesim.scenario import load_scenario

REPO = Path(__file__).resolve().parents[1]
SCENARIOS = REPO / "scenarios"

# The foundation bound of MuJoCo against an analytic model for rigid, massless force-controlled
# cables (tests/test_compare_scenarios.py, tests/test_generic_robots.py: 1e-6 m).
COMPARE_POSITION_TOL = 1e-6  # [m]
COMPARE_ORIENTATION_TOL = 1e-6  # [rad]
# Horizon of the comparison [s] (the analytic plant takes ~10 ms per period).
COMPARE_HORIZON = 0.3

#: scenario → robot (all move on LSPB pieces: piecewise-constant accelerations)
FLAGSHIPS = {
    "ipanema1_pick_and_place": "caspr_ipanema_1",
    "cogiro_suspended_move": "caspr_cogiro",
    "caroca_pulleys_pick_and_place": "caspr_caroca_pulleys",
}


def _cli(*args: str, timeout: float = 900) -> subprocess.CompletedProcess[str]:
    proc = subprocess.run(
        [sys.executable, "-m", "cablesim.cli", *args],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=timeout,
    )
    assert proc.returncode == 0, (proc.stdout, proc.stderr)
    assert "Traceback" not in proc.stderr
    return proc


@pytest.mark.parametrize("name", sorted(FLAGSHIPS))
def test_the_flagship_runs_within_its_bounds(name: str, tmp_path: Path) -> None:
    """``cablesim run`` (compiled loop) on a real robot: tracking, tensions and the end pose."""
    path = SCENARIOS / f"{name}.toml"
    robot_name = FLAGSHIPS[name]
    _cli("run", str(path), "--out", str(tmp_path), "--quiet", "--engine", "compiled")
    log = read_mcap(tmp_path / f"{name}.mcap")
    assert log.metadata["control_loop"] == "compiled"
    assert log.metadata["robot"] == robot_name
    scenario = load_scenario(path)
    assert len(log) == scenario.n_periods + 1

    # Tracking (derivation in tracking_bound): position and rotation error together.
    bound = tracking_bound(scenario, Robot.load(robot_name), piecewise=True)
    position = np.linalg.norm(log["position"] - log["reference_position"], axis=1)
    turn = np.array(
        [
            np.linalg.norm(rotation_error(qr, q))
            for qr, q in zip(log["reference_orientation"], log["orientation"], strict=True)
        ]
    )
    assert 0.0 < float(np.max(position)) <= bound, (float(np.max(position)), bound)
    assert float(np.max(turn)) <= bound, (float(np.max(turn)), bound)

    # Tensions: every step solved by the QP (no fallback), each tension within its bounds up
    # to DAQP's primal tolerance; the force-controlled cables carry the command.
    cfg = scenario.controller_config["tension"]
    assert set(np.unique(log["solver_status"])) == {"optimal"}
    assert float(np.min(log["tension"])) >= float(cfg["t_min"]) - BOUND_TOL
    assert float(np.max(log["tension"])) <= float(cfg["t_max"])

    # The move happened: the platform rests at the end point (within the bound).
    spec = scenario.file.trajectory
    end = np.asarray(spec["waypoints"][-1] if "waypoints" in spec else spec["end"], dtype=float)
    assert np.linalg.norm(log["position"][-1] - end) <= bound
    start = np.asarray(scenario.file.initial.position, dtype=float)
    assert np.linalg.norm(end - start) > 1.0


@pytest.mark.parametrize("name", sorted(FLAGSHIPS))
def test_the_flagship_agrees_with_the_generic_plant(name: str, tmp_path: Path) -> None:
    """``--compare``: MuJoCo and the generic Newton–Euler plant under the decentralised PD."""
    from cablesim.analytic.generic import GenericPlatformModel
    from cablesim.plants import analytic_plant

    scenario = load_scenario(SCENARIOS / f"{name}.toml")
    robot, *_ = prepare_run(scenario)
    assert isinstance(analytic_plant(robot), GenericPlatformModel)
    result = run_scenario(scenario, tmp_path, quiet=True, duration=COMPARE_HORIZON, compare=True)
    assert result.status == "completed", result.message
    dev = result.comparison
    assert dev is not None, result.summary.get("comparison")
    assert 0.0 < dev["position"] <= COMPARE_POSITION_TOL
    assert dev["orientation"] <= COMPARE_ORIENTATION_TOL


# ------------------------------------------------------------------- tools, imported robots
def test_workspace_of_a_suspended_robot_reaches_below_its_anchors(tmp_path: Path) -> None:
    """``cablesim workspace caspr_cogiro``: every anchor is 5.4 m up, so the grid runs from the
    floor to the anchors (not over the anchors' flat box) and finds the home pose's region."""
    _cli("workspace", "caspr_cogiro", "--grid", "5", "--t-min", "100", "-o", str(tmp_path))
    data = np.load(tmp_path / "caspr_cogiro_workspace.npz")
    z = data["axis_z"]
    assert z.min() < 1.0 and z.max() > 4.0
    feasible = data["points"][data["feasible"][0]]
    assert len(feasible) > 0
    # the flagship's path lies in the feasible heights
    assert feasible[:, 2].min() < 1.5 and feasible[:, 2].max() > 3.0


def test_render_plot_and_environment_on_an_imported_robot(tmp_path: Path) -> None:
    """``cablesim render``, ``cablesim plot`` and ``cablesim.envs`` on IPAnema 1."""
    import matplotlib.image

    still = tmp_path / "still.png"
    _cli("render", "caspr_ipanema_1", "-o", str(still))
    image = matplotlib.image.imread(still)
    assert image.shape[:2] == (480, 640)
    assert float(np.std(image[..., :3])) > 0.01  # a picture, not a blank frame

    _cli(
        "run",
        str(SCENARIOS / "ipanema1_pick_and_place.toml"),
        "--out",
        str(tmp_path / "run"),
        "--quiet",
        "--duration",
        "0.2",
    )
    _cli("plot", str(tmp_path / "run" / "ipanema1_pick_and_place.mcap"), "-o", str(tmp_path / "p"))
    plots = sorted((tmp_path / "p").glob("*.png"))
    assert len(plots) >= 3, plots

    from cablesim import envs

    env = envs.load("caspr_ipanema_1", "line", random=0)
    step = env.reset()
    robot = Robot.load("caspr_ipanema_1")
    home = np.array(robot.model.key("home").ctrl, dtype=float)
    assert env.action_spec().shape == (robot.n_cables,)
    for _ in range(10):
        step = env.step(home)
    # the home tensions hold the platform at home (the importer solved them for it)
    assert np.linalg.norm(step.observation["position"] - robot.platform_position()) < 1e-3
    assert step.observation["tensions"].shape == (robot.n_cables,)
    assert np.isfinite(step.reward)
