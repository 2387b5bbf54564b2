"""The spatial point task (motion pattern 3T, ``cablesim_task`` ``spatial_translational``) end to
end, on the shipped suspended camera ``skycam4`` (robots/skycam4.toml, assets/skycam4): the task
kind's shapes, the point-mass model against MuJoCo's own mass matrix and gravity forces, the
controllers that fit it and those that refuse it, bad 3T description files, and the closed-loop
scenario scenarios/skycam4_circle.toml through :func:`~cablesim.runner.run_scenario` (compiled
loop, tracking and tension bounds derived from the trajectory and the gains, the Python loop,
``--compare`` against the generic Newton–Euler plant, the recording, the replay and the CLI).
"""

from __future__ import annotations

import math
from pathlib import Path

import mujoco
import numpy as np
import pytest
import tomllib
from test_cli import cli
from test_generic_robots import (
    COMPARE_POSITION_TOL,
    COMPARE_TENSION_TOL,
    LOOP_POSITION_TOL,
    _jerk_max,
    _smooth_bound,
    generic_comparison,
)
from test_robot_file_errors import assert_bad, build, line_of

from cablesim.control.computed_torque import ComputedTorque
from cablesim.control.decentralized_pd import DecentralizedPD
from cablesim.control.tension_solution import BOUND_TOL
from cablesim.recording import read_mcap
from cablesim.robot import Robot
from cablesim.robots import RobotDescription, build_robot
from cablesim.runner import RunResult, run_scenario
from cablesim.scenario import load_scenario
from cablesim.tasks import BY_MOTION, SPATIAL_TRANSLATIONAL, TASKS
from cablesim.trajectories.factory import trajectory_from_dict

REPO = Path(__file__).resolve().parent.parent
DESCRIPTION = REPO / "robots" / "skycam4.toml"
SCENARIO = REPO / "scenarios" / "skycam4_circle.toml"

# MuJoCo's mass matrix and bias forces are sums of a handful of products of O(1–100) numbers:
# they agree with the point-mass model's closed form to a few ulps of the largest term (the
# 15 kg + 4 × 5 kg of reflected drum inertia, times r = 0.1 m); 1e-12 is ~500 ulps of 3.5.
MODEL_TOL = 1e-12


def _description() -> dict:
    return tomllib.loads(DESCRIPTION.read_text())


# ------------------------------------------------------------------------------ the task kind
def test_every_motion_pattern_has_one_task_kind() -> None:
    """The four motion patterns and their shapes, as docs/robot-conventions.md tables them."""
    shapes = {n: (t.motion, t.n_dof, t.position_size, t.dim, t.rotates) for n, t in TASKS.items()}
    assert shapes == {
        "planar": ("1R2T", 3, 3, 2, True),
        "planar_translational": ("2T", 2, 2, 2, False),
        "spatial": ("3R3T", 6, 3, 3, True),
        "spatial_translational": ("3T", 3, 3, 3, False),
    }
    assert BY_MOTION["3T"] is SPATIAL_TRANSLATIONAL


def test_the_robot_and_a_trajectory_point_speak_3t() -> None:
    robot = Robot.load("skycam4")
    assert robot.task == "spatial_translational" and robot.n_dof == 3
    robot.set_task_state([1.0, -2.0, 6.5], velocity=[0.3, 0.2, -0.1])
    state = robot.state()
    np.testing.assert_allclose(state.task_position, [1.0, -2.0, 6.5], rtol=0, atol=1e-12)
    np.testing.assert_allclose(state.task_velocity, [0.3, 0.2, -0.1], rtol=0, atol=1e-12)
    np.testing.assert_array_equal(state.orientation, [1.0, 0.0, 0.0, 0.0])
    np.testing.assert_array_equal(state.angular_velocity, np.zeros(3))
    assert robot.structure_matrix().shape == (3, 4) and state.jacobian.shape == (4, 3)
    # the cable Jacobian's rows are the unit vectors from the anchors to the point
    anchors = np.array([robot.data.site(f"anchor_{i}").xpos for i in range(1, 5)])
    u = (state.position - anchors) / np.linalg.norm(state.position - anchors, axis=1)[:, None]
    np.testing.assert_allclose(state.jacobian, u, rtol=0, atol=1e-12)

    point = trajectory_from_dict(
        {"type": "quintic_line", "start": [0, 0, 8], "end": [3, 1, 7], "duration": 2.0}
    ).evaluate(1.0)
    assert point.task_position("spatial_translational").shape == (3,)
    assert point.task_velocity("spatial_translational").shape == (3,)
    planar = trajectory_from_dict(
        {"type": "quintic_line", "start": [0, 0], "end": [3, 1], "duration": 2.0}
    ).evaluate(1.0)
    with pytest.raises(ValueError, match="needs a 3-D trajectory"):
        planar.task_position("spatial_translational")


# --------------------------------------------------------------- the point-mass model (3-D)
def test_point_mass_model_is_mujocos_mass_matrix_and_weight() -> None:
    """PulleyPointParams in three dimensions against MuJoCo's own equations of the built model:
    M_X / r is MuJoCo's mass matrix of the slides (the pod's mass plus the drums' J/r² through
    the tendon armature, Uᵀ diag(J/r²) U) and N_X / r at rest is minus its gravity force."""
    from cablesim.bridges.pulley_point import params_from_robot

    robot = Robot.load("skycam4")
    params = params_from_robot(robot)
    assert params.dim == 3 and params.anchors.shape == (4, 3)
    rng = np.random.default_rng(3)
    for _ in range(4):
        x = np.array([0.0, 0.0, 8.0]) + rng.uniform([-8, -5, -3], [8, 5, 3])
        robot.set_task_state(x)
        full = np.zeros((robot.model.nv, robot.model.nv))
        mujoco.mj_fullM(robot.model, robot.data, full)
        M_X, N_X, U, L = params.dynamics_terms(x, np.zeros(3))
        np.testing.assert_allclose(M_X / params.r, full, rtol=0, atol=MODEL_TOL)
        np.testing.assert_allclose(N_X / params.r, robot.data.qfrc_bias, rtol=0, atol=MODEL_TOL)
        np.testing.assert_allclose(U, robot.state().jacobian, rtol=0, atol=MODEL_TOL)
        np.testing.assert_allclose(L, robot.cable_lengths(), rtol=0, atol=MODEL_TOL)


# --------------------------------------------------------------- which controllers fit
def _variant(tmp_path: Path, name: str, **changes: object) -> Robot:
    data = _description()
    data["name"] = name
    for key, value in changes.items():
        data[key] = value
    built = build_robot(RobotDescription.model_validate(data), tmp_path / name)
    return Robot.load(built.robot_file)


def test_controllers_fit_or_refuse_with_a_reason(tmp_path: Path) -> None:
    camera = Robot.load("skycam4")
    assert ComputedTorque.fits(camera) is None
    assert "spatial" in (DecentralizedPD.fits(camera) or "")
    three = _description()["cable"][:3]
    # three cables hold the point inside their anchors' triangle, but none of them can be kept
    # above t_min by a fourth
    short = _variant(tmp_path, "camera3", cable=three, home={"position": [-5.0, 3.0, 8.0]})
    reason = ComputedTorque.fits(short)
    assert reason is not None and "at least 4 cables" in reason
    force = _variant(tmp_path, "camera_force", drive={"type": "force"})
    reason = ComputedTorque.fits(force)
    assert reason is not None and "force (spatial_translational)" in reason
    # decentralized_pd drives the force robot (its three forces), not the pulley one, and
    # needs four cables on a point
    assert DecentralizedPD.fits(force) is None
    short_force = _variant(
        tmp_path,
        "camera3_force",
        cable=three,
        home={"position": [-5.0, 3.0, 8.0]},
        drive={"type": "force"},
    )
    reason = DecentralizedPD.fits(short_force)
    assert reason is not None and "at least 4 cables" in reason


# ------------------------------------------------------------------- bad 3T descriptions
def test_bad_3t_descriptions_exit_2_at_the_line(tmp_path: Path) -> None:
    text = DESCRIPTION.read_text()
    # two cables for three DOF, and an anchor written as a planar 2-vector
    cut = text.index("[[cable]]\nanchor = [-15.0, -10.0, 15.0]")
    short = text[:cut] + text[text.index("[home]") :]
    short = short.replace("anchor = [-15.0, 10.0, 15.0]", "anchor = [-15.0, 10.0]")
    found = assert_bad(build(tmp_path, short))
    by_field = {field: (line, why) for line, field, why in found}
    assert "2 cable(s) for a 3T robot with 3 DOF" in by_field["cable"][1]
    assert by_field["cable"][0] == line_of(short, "[[cable]]")
    assert by_field["cable[1].anchor"][0] == line_of(short, "anchor = [-15.0, 10.0]")
    assert "expected 3 values ([x, y, z]) for a 3T robot, got 2" in by_field["cable[1].anchor"][1]
    # a 3T platform does not turn
    home = "position = [0.0, 0.0, 8.0]"
    turned = text.replace(home, home + "\norientation = 0.1")
    found = assert_bad(build(tmp_path, turned))
    assert [(line, field) for line, field, _ in found] == [
        (line_of(turned, "orientation = 0.1"), "home.orientation")
    ]


def test_the_shipped_assets_are_what_the_description_builds(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """assets/skycam4 is `cablesim robot build robots/skycam4.toml` (test_robot_file.py checks
    that build: home equilibrium, noisy steps, named elements, W = −Jᵀ)."""
    from cablesim.robots import load_description

    built = build_robot(load_description(DESCRIPTION), tmp_path, source="robots/skycam4.toml")
    for name in ("skycam4.xml", "scene.xml", "README.md"):
        fresh = (tmp_path / name).read_text()
        assert fresh == (REPO / "assets" / "skycam4" / name).read_text(), name
    assert built.home.residual <= 1e-6
    from cablesim.cli import main

    assert main(["robots"]) == 0
    rows = {line.split()[0]: line.split() for line in capsys.readouterr().out.splitlines()[1:]}
    assert rows["skycam4"][1:3] == ["4", "3T"]


# ----------------------------------------------------------------------------- workspace
def test_the_scenarios_circle_is_in_the_workspace() -> None:
    """The circle of scenarios/skycam4_circle.toml lies in the wrench-feasible workspace for
    tensions in [20 N, the motors' 3000 N]: at rest, and with the centripetal acceleration of
    its peak speed (5.8 m/s² towards the centre) at each point."""
    from cablesim.workspace import wrench_feasible_workspace

    angles = np.linspace(0.0, 2.0 * np.pi, 25)
    ring = np.column_stack([6.0 * np.cos(angles), 6.0 * np.sin(angles), np.full(25, 8.0)])
    rest = wrench_feasible_workspace("skycam4", grid=ring, t_min=20.0)
    assert rest.task == "spatial_translational" and rest.margin.shape == (1, 25)
    assert np.all(rest.margin > 0.0)
    for point in ring:
        inward = -5.8 * np.append(point[:2] / 6.0, 0.0)
        turning = wrench_feasible_workspace(
            "skycam4", grid=point[None], t_min=20.0, accelerations=inward[None]
        )
        assert float(turning.margin.min()) > 0.0


# ----------------------------------------------------------------- the closed-loop scenario
def _run(out: Path, **kw: object) -> RunResult:
    result = run_scenario(load_scenario(SCENARIO), out, quiet=True, **kw)  # type: ignore[arg-type]
    assert result.status == "completed", result.message
    return result


def test_the_camera_flies_its_circle_in_the_compiled_loop(tmp_path: Path) -> None:
    """scenarios/skycam4_circle.toml: computed torque in the compiled loop, tracking and tensions
    within their derived bounds, and the Python loop logs the same."""
    scenario = load_scenario(SCENARIO)
    cfg = scenario.controller_config
    kp, kd = float(cfg["kp"]), float(cfg["kd"])
    assert kd == pytest.approx(2.0 * math.sqrt(kp))  # critically damped: the bound below
    fast = _run(tmp_path / "compiled", engine="compiled")
    s = fast.summary
    assert s["engine"] == "compiled"

    # Tracking, as for the planar point robots (tests/test_generic_robots.py): the model is
    # exact, so ë + K_d ė + K_p e = d with |d| ≤ T·max|jerk| from the torques held over the
    # period; critically damped, |e| ≤ T·max|jerk|/K_p, and a factor 2 covers the pulley terms
    # (c/r²) L̇, (J/r²) h held with them.
    traj = trajectory_from_dict(scenario.file.trajectory)
    jerk = _jerk_max(traj, float(scenario.file.trajectory["duration"]))
    bound = 2.0 * scenario.period * jerk / kp
    assert 0.0 < s["max_position_error_m"] <= bound, (s["max_position_error_m"], bound)

    # Tensions: the QP keeps each commanded one in [t_min, min(t_max, τ_max/r)]; the logged one,
    # T = τ/r + (J/r²) L̈ + (c/r²) L̇ from MuJoCo's accelerations, misses it by (J/r²)|d| (the
    # drums' 5 kg times the acceleration bound above) and DAQP's primal tolerance.
    robot = Robot.load("skycam4")
    r = float(robot.winch_radius)
    slack = float(robot.model.tendon_armature[0]) * 2.0 * scenario.period * jerk + BOUND_TOL
    t_min, t_max = float(cfg["tension"]["t_min"]), float(cfg["tension"]["t_max"])
    t_max = min(t_max, float(robot.model.actuator_ctrlrange[0, 1]) / r)
    assert s["min_tension_n"] >= t_min - slack
    assert s["max_tension_n"] <= t_max + slack
    assert s["infeasible_tension_steps"] == 0

    slow = _run(tmp_path / "python", engine="python")
    a, b = read_mcap(fast.path), read_mcap(slow.path)
    assert len(a) == len(b) > 0
    np.testing.assert_allclose(a["position"], b["position"], rtol=0.0, atol=LOOP_POSITION_TOL)
    # the log carries the point's pose: (x, y, z) and the identity orientation
    assert a["task_position"].shape[1] == 3
    np.testing.assert_array_equal(a["orientation"], np.tile([1.0, 0.0, 0.0, 0.0], (len(a), 1)))


def test_compare_against_the_generic_plant(tmp_path: Path) -> None:
    """``--compare``: MuJoCo and the generic Newton–Euler plant under the same controller agree
    within the foundation bounds."""
    dev = generic_comparison(load_scenario(SCENARIO), tmp_path)
    assert 0.0 < dev["position"] <= COMPARE_POSITION_TOL
    assert dev["tension"] <= COMPARE_TENSION_TOL


# The decentralised PD on the force-controlled camera: gains for the pod's 15 kg, ω_n = 5 rad/s
# at ζ = 140 / (2 √(375 · 15)) = 0.93 (the bound below is written for ζ < 1).
FORCE_GAINS = {"kp": 375.0, "kd": 140.0}
# Its Python loop over the first third of the circle (the fastest part is at 6 s): the bound is
# taken over the whole trajectory all the same.
FORCE_DURATION = 4.0  # [s]


def _force_scenario(tmp_path: Path) -> Path:
    """scenarios/skycam4_circle.toml on skycam4 with force-controlled cables (drive ``force``)
    under the decentralised PD, the same QP."""
    data = _description()
    data.update(name="skycam_force4", drive={"type": "force"})
    built = build_robot(RobotDescription.model_validate(data), tmp_path / "robot")
    text = SCENARIO.read_text()
    text = text.replace('name = "skycam4"', f'name = "{built.robot_file}"')
    head, rest = text.split("[controller]\n", 1)
    tension = rest[rest.index("[controller.tension]") :]
    controller = (
        '[controller]\ntype = "decentralized_pd"\n'
        f"kp = {FORCE_GAINS['kp']}\nkd = {FORCE_GAINS['kd']}\n\n"
    )
    path = tmp_path / "force_circle.toml"
    path.write_text(head + controller + tension)
    return path


@pytest.mark.slow  # the Python loop over 4 s of simulated time and a comparison: ~14 s
def test_decentralized_pd_flies_the_force_controlled_camera(tmp_path: Path) -> None:
    """The decentralised PD controls the three forces of a spatial point on force-controlled
    cables (the Python loop: its kernel is written for six rows): tracking within the bound
    derived for it (tests/test_generic_robots.py), tensions within the QP's bounds, and
    ``--compare`` against the generic plant within the foundation bounds."""
    path = _force_scenario(tmp_path)
    scenario = load_scenario(path)
    assert scenario.facts.drive == "force"
    result = run_scenario(scenario, tmp_path / "run", quiet=True, duration=FORCE_DURATION)
    assert result.status == "completed", result.message
    s = result.summary
    assert s["engine"].startswith("python")
    traj = trajectory_from_dict(scenario.file.trajectory)
    jerk = _jerk_max(traj, float(scenario.file.trajectory["duration"]))
    kp, kd = FORCE_GAINS["kp"], FORCE_GAINS["kd"]
    bound = _smooth_bound(jerk, scenario.period, kp, kd, float(_description()["platform"]["mass"]))
    assert 0.0 < s["max_position_error_m"] <= bound, (s["max_position_error_m"], bound)
    t_min, t_max = (float(scenario.controller_config["tension"][k]) for k in ("t_min", "t_max"))
    assert s["min_tension_n"] >= t_min - BOUND_TOL
    assert s["max_tension_n"] <= t_max
    assert s["infeasible_tension_steps"] == 0
    dev = generic_comparison(scenario, tmp_path / "compare", engine="python")
    assert 0.0 < dev["position"] <= COMPARE_POSITION_TOL


#: the CLI run's options: half a second is enough to log, replay and plot the point
QUICK = ("--quiet", "--duration", "0.5", "--out")


def test_cli_runs_replays_and_plots_the_camera(tmp_path: Path) -> None:
    """``cablesim run`` of the scenario (shortened), then the replay places the point where the
    log says and ``cablesim plot`` draws it."""
    from cablesim.cli import main
    from cablesim.rendering.replay import POSE_TOLERANCE, LogReplay

    run = cli("run", str(SCENARIO), *QUICK, str(tmp_path), timeout=600)
    assert run.returncode == 0, run.stderr
    log = tmp_path / "skycam4_circle.mcap"
    recorded = read_mcap(log)
    replay = LogReplay(log)
    k = len(recorded) // 2
    data = replay.pose(replay.state_at(float(recorded["t"][k])))
    # the replay's Newton solve of the three slides stops within POSE_TOLERANCE of the record
    np.testing.assert_allclose(
        data.site("platform_center").xpos, recorded["position"][k], rtol=0, atol=POSE_TOLERANCE
    )
    assert main(["plot", str(log), "-o", str(tmp_path / "plots")]) == 0
    assert (tmp_path / "plots" / "skycam4_circle_position.png").is_file()
