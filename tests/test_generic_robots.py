"""The built-in controllers and the generic analytic plant on robots that are none of the papers'.

``tests/assets/tri_point`` (three pulley-driven cables on a planar point mass) and
``tests/assets/quad_planar`` (four on a turning planar platform) run ``computed_torque``;
``tests/assets/box_spatial`` (eight force-controlled cables on a spatial platform of another
frame and size) runs ``decentralized_pd``. Each runs a line and a circle
closed loop through :func:`~cablesim.runner.run_scenario`, the compiled loop against the Python
loop, and ``--compare`` against the generic Newton–Euler plant of
:mod:`cablesim.analytic.generic`. Every tracking bound below is derived from the trajectory and
the gains (not from an earlier run); the comments say how.
"""

from __future__ import annotations

import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from cablesim.control.tension_solution import BOUND_TOL
from cablesim.recording import read_mcap
from cablesim.robot import Robot
from cablesim.runner import RunResult, prepare_run, run_scenario
from cablesim.scenario import Scenario, load_scenario
from cablesim.trajectories.factory import trajectory_from_dict

ASSETS = Path(__file__).resolve().parent / "assets"
TRI = ASSETS / "tri_point"
BOX = ASSETS / "box_spatial"
QUAD = ASSETS / "quad_planar"
REPO = Path(__file__).resolve().parents[1]

# The foundation bound of MuJoCo against an analytic model for rigid and massless
# force-controlled cables (tests/test_compare_scenarios.py: 1e-6 m over the seed scenarios).
COMPARE_POSITION_TOL = 1e-6  # [m]
COMPARE_ORIENTATION_TOL = 1e-6  # [rad], the same bound for the rotation
# The tensions of the rigid-pulley robot are derived from the accelerations:
# T = τ/r + (J/r²) L̈ + (c/r²) L̇; 1e-6 m of position through the 1 ms step is ~1 m/s² of L̈
# at worst, 0.5 kg × 1 m/s² = 0.5 N; what the runs reach is far below (5e-11 N), so 5e-4 N, the
# bound the cddr_scara scenarios give their tensions, is kept.
COMPARE_TENSION_TOL = 5e-4  # [N]
# Horizon of the comparisons [s] (as tests/test_compare_scenarios.py: the analytic plant takes
# ~10 ms per period here): the controllers act from the first period on.
COMPARE_HORIZON = 0.3
# The Python and the compiled loop run the same operations in another order in places
# (closed-form solves, loops instead of BLAS): the logs agree to rounding, well within 1e-8 m.
LOOP_POSITION_TOL = 1e-8  # [m]


def _jerk_max(trajectory: object, duration: float, dt: float = 1e-4) -> float:
    """max |d³p/dt³| [m/s³] of ``trajectory`` by central differences of its acceleration."""
    t = np.arange(dt, duration - dt, dt)
    acc = np.array([np.asarray(trajectory.evaluate(float(s)).acceleration) for s in t])  # type: ignore[attr-defined]
    return float(np.max(np.linalg.norm(np.diff(acc, axis=0), axis=1)) / dt)


def generic_comparison(scenario: Scenario, out: Path, engine: str = "compiled") -> dict:
    """``--compare`` of ``scenario`` over COMPARE_HORIZON against the generic Newton–Euler plant
    (checked to be the plant the run compares with), in compiled code (``engine="python"``:
    for a controller with no kernel): the largest deviations per field."""
    from cablesim.analytic.generic import GenericPlatformModel
    from cablesim.plants import analytic_plant

    robot, *_ = prepare_run(scenario)
    assert isinstance(analytic_plant(robot), GenericPlatformModel)
    result = run_scenario(
        scenario, out, quiet=True, duration=COMPARE_HORIZON, compare=True, engine=engine
    )
    assert result.status == "completed", result.message
    if engine == "compiled":
        assert result.summary["engine"] == "compiled"  # the loop and the plant beside it
    assert result.comparison is not None, result.summary.get("comparison")
    return dict(result.comparison)


def _run(path: Path, out: Path, **kw: object) -> RunResult:
    result = run_scenario(load_scenario(path), out, quiet=True, **kw)  # type: ignore[arg-type]
    assert result.status == "completed", result.message
    return result


# ------------------------------------------------------------------ computed torque, tri_point
@pytest.mark.parametrize("asset", [TRI, QUAD], ids=["tri_point", "quad_planar"])
@pytest.mark.parametrize("name", ["line", "circle"])
def test_computed_torque_tracks_on_pulley_robots(asset: Path, name: str, tmp_path: Path) -> None:
    """Computed torque on three cables (a point) and four (a turning platform): the compiled
    loop runs it, tracking and tensions within their derived bounds, the Python loop logs the
    same."""
    path = asset / f"{name}.toml"
    scenario = load_scenario(path)
    cfg = scenario.controller_config
    kp, kd = float(cfg["kp"]), float(cfg["kd"])
    assert kd == pytest.approx(2.0 * math.sqrt(kp))  # critically damped: the bound below
    fast = _run(path, tmp_path / "compiled", engine="compiled")
    assert fast.summary["engine"] == "compiled"
    s = fast.summary

    # Tracking. The model is exact (the point-mass or planar model reads the platform and
    # pulleys of this MJCF), so the error obeys ë + K_d ė + K_p e = d, where d is the
    # acceleration the law misses by holding its torques over the period T while the
    # reference acceleration moves on: |d| ≤ T·max|jerk|. Critically damped, the impulse
    # response is non-negative and integrates to 1/K_p, so |e| ≤ T·max|jerk|/K_p. The torques
    # held over the period also drift with the velocity-dependent pulley terms (c/r²) L̇ and
    # (J/r²) h, of the same order in T: a factor 2 covers them. (The planar robot's turn
    # follows the same law; its error is compared with the generic plant's below rather than
    # bounded here, since the translation and the turn couple through the cables.)
    traj = trajectory_from_dict(scenario.file.trajectory)
    jerk = _jerk_max(traj, float(scenario.file.trajectory["duration"]))
    bound = 2.0 * scenario.period * jerk / kp
    assert 0.0 < s["max_position_error_m"] <= bound, (s["max_position_error_m"], bound)

    # Tensions. The LP keeps every commanded tension in [t_min, τ_max/r] (10 N·m over
    # r = 0.02 m: 500 N, on both robots). The logged tension is the one MuJoCo's accelerations give,
    # T = τ/r + (J/r²) L̈ + (c/r²) L̇: it misses the commanded one by (J/r²)|d| ≤ 0.5 kg × the
    # acceleration bound above (DAQP's primal tolerance BOUND_TOL on top).
    robot = Robot.load(asset / f"{asset.name}.xml")
    r = float(robot.winch_radius)
    ja = float(robot.model.tendon_armature[0])
    slack = ja * 2.0 * scenario.period * jerk + BOUND_TOL
    t_min = float(cfg["tension"]["t_min"])
    t_max = float(robot.model.actuator_ctrlrange[0, 1]) / r
    assert s["min_tension_n"] >= t_min - slack
    assert s["max_tension_n"] <= t_max
    assert s["infeasible_tension_steps"] == 0

    slow = _run(path, tmp_path / "python", engine="python")
    a, b = read_mcap(fast.path), read_mcap(slow.path)
    assert len(a) == len(b) > 0
    np.testing.assert_allclose(a["position"], b["position"], rtol=0.0, atol=LOOP_POSITION_TOL)


#: the point from its pulleys against MuJoCo's task state: the lengths L0 − r β are MuJoCo's
#: tendon lengths to round-off (~1e-15 m), the linear least squares of trilateration scale it
#: by the anchors' condition (~10 here): 1e-12 m, 1e-12 m/s leave two orders above it
PULLEY_FEEDBACK_TOL = 1e-12
#: the run on pulley feedback against the run on task feedback: the same law on the same
#: numbers to the bound above, which the closed loop carries along (the loops' own bound)
PULLEY_RUN_TOL = LOOP_POSITION_TOL


def _on_pulley_feedback(asset: Path, folder: Path) -> Path:
    """The asset's line scenario with ``feedback = "pulleys"``, written to ``folder``."""
    text = (asset / "line.toml").read_text(encoding="utf-8")
    law = 'type = "computed_torque"\n'
    assert text.count(law) == 1
    text = text.replace(law, law + 'feedback = "pulleys"\n')
    text = text.replace(f'name = "{asset.name}.xml"', f'name = "{asset / (asset.name + ".xml")}"')
    path = folder / "line_pulleys.toml"
    path.write_text(text, encoding="utf-8")
    return path


def test_pulley_feedback_on_a_point_robot(tmp_path: Path) -> None:
    """``feedback = "pulleys"`` on the three-cable point (not paper 001's SCARA): the position
    and velocity from the pulley angles are MuJoCo's, and a run on them tracks as the run on
    the task state does (the Python loop runs it: the kernel's pulley feedback is the SCARA's)."""
    from cablesim.control.computed_torque import ComputedTorque, point_from_pulleys

    robot = Robot.load(TRI / "tri_point.xml")
    law = ComputedTorque.from_config({"feedback": "pulleys"}, robot)
    robot.set_task_state([0.07, -0.04], velocity=[0.3, -0.2])
    state = robot.state()
    X, V = point_from_pulleys(law.params, state.motor_angle, state.motor_velocity)  # type: ignore[arg-type]
    np.testing.assert_allclose(X, state.task_position, rtol=0, atol=PULLEY_FEEDBACK_TOL)
    np.testing.assert_allclose(V, state.task_velocity, rtol=0, atol=PULLEY_FEEDBACK_TOL)
    assert np.abs(state.task_velocity).min() > 0.1  # a moving point

    scenario = load_scenario(_on_pulley_feedback(TRI, tmp_path)).with_duration(0.3)
    fast = run_scenario(scenario, tmp_path / "p", quiet=True)
    assert fast.status == "completed", fast.message
    assert fast.summary["engine"].startswith("python"), fast.summary["engine"]
    task = run_scenario(
        load_scenario(TRI / "line.toml").with_duration(0.3), tmp_path / "t", quiet=True,
        engine="python",
    )  # fmt: skip
    a, b = read_mcap(fast.path), read_mcap(task.path)
    assert len(a) == len(b) > 0
    np.testing.assert_allclose(a["position"], b["position"], rtol=0.0, atol=PULLEY_RUN_TOL)


def test_pulley_feedback_refuses_a_turning_platform(tmp_path: Path) -> None:
    """On the turning planar platform the pose has no closed form from the cable lengths: the
    scenario is refused at ``controller``, saying so and what to use."""
    from cablesim.scenario import ScenarioError

    with pytest.raises(ScenarioError) as info:
        prepare_run(load_scenario(_on_pulley_feedback(QUAD, tmp_path)))
    message = str(info.value)
    assert "turning platform has no closed form" in message and "use 'task'" in message


# ------------------------------------------------------------- decentralised PD, box_spatial
def _lspb_bound(traj_cfg: dict, period: float, kp: float, kd: float, mass: float) -> float:
    """Tracking bound of the decentralised PD on an LSPB (see the test)."""
    move = np.asarray(traj_cfg["end"], dtype=float) - np.asarray(traj_cfg["start"], dtype=float)
    T, tb = float(traj_cfg["duration"]), float(traj_cfg["blend_time"])
    a_blend = float(np.linalg.norm(move)) / ((T - tb) * tb)
    wn = math.sqrt(kp / mass)
    zeta = kd / (2.0 * math.sqrt(kp * mass))
    wd = wn * math.sqrt(1.0 - zeta**2)
    return 4.0 * a_blend * period / wd


def _smooth_bound(jerk: float, period: float, kp: float, kd: float, mass: float) -> float:
    """Tracking bound of the decentralised PD on a smooth trajectory (see the test)."""
    zeta = kd / (2.0 * math.sqrt(kp * mass))
    # ∫|g| dt of m ë + k_d ė + k_p e = f: coth(πζ / (2√(1 − ζ²)))/k_p for 0 < ζ < 1
    gain = 1.0 / math.tanh(math.pi * zeta / (2.0 * math.sqrt(1.0 - zeta**2))) / kp
    return mass * 0.5 * period * jerk * gain


@pytest.mark.parametrize("name", ["line", "circle"])
def test_decentralized_pd_tracks_on_another_spatial_robot(name: str, tmp_path: Path) -> None:
    """Decentralised PD on the 8-cable box robot: compiled loop, tracking and tensions within
    their derived bounds, the Python loop logs the same."""
    path = BOX / f"{name}.toml"
    scenario = load_scenario(path)
    cfg = scenario.controller_config
    kp, kd = float(cfg["kp"]), float(cfg["kd"])
    mass = float(Robot.load(BOX / "box_spatial.xml").model.body("platform").mass[0])
    fast = _run(path, tmp_path / "compiled", engine="compiled")
    assert fast.summary["engine"] == "compiled"
    s = fast.summary

    # Tracking. The model is exact and the law is evaluated half a period ahead, but the runner
    # hands it one trajectory point per period: the feed-forward acceleration is that of the
    # sample, off by the reference's change over the period. The error obeys
    # m ë + k_d ė + k_p e = f with that force error f.
    # - LSPB: the acceleration is piecewise constant; at each of its 4 jumps (start and end of
    #   both blends) the feed-forward misses Δa = a_blend for at most one period, an impulse
    #   m a_blend T; an impulse P makes a peak of at most P/(m ω_d). Superposed: 4 a_blend T/ω_d.
    # - circle: the acceleration is smooth; the feed-forward misses m·(T/2)·max|jerk| on average
    #   over the period, and a bounded force f makes |e| ≤ ∫|g| dt · max|f| with the impulse
    #   response g of the (under-damped) error dynamics.
    if scenario.file.trajectory["type"] == "lspb":
        bound = _lspb_bound(scenario.file.trajectory, scenario.period, kp, kd, mass)
    else:
        traj = trajectory_from_dict(scenario.file.trajectory)
        jerk = _jerk_max(traj, float(scenario.file.trajectory["duration"]))
        bound = _smooth_bound(jerk, scenario.period, kp, kd, mass)
    assert 0.0 < s["max_position_error_m"] <= bound, (s["max_position_error_m"], bound)
    # Tensions: the QP keeps each in [t_min, t_max] up to DAQP's primal tolerance, and the
    # force-controlled cables carry exactly the (clipped) command.
    t_min, t_max = float(cfg["tension"]["t_min"]), float(cfg["tension"]["t_max"])
    assert s["min_tension_n"] >= t_min - BOUND_TOL
    assert s["max_tension_n"] <= t_max
    assert s["infeasible_tension_steps"] == 0

    slow = _run(path, tmp_path / "python", engine="python")
    a, b = read_mcap(fast.path), read_mcap(slow.path)
    assert len(a) == len(b) > 0
    np.testing.assert_allclose(a["position"], b["position"], rtol=0.0, atol=LOOP_POSITION_TOL)


# ----------------------------------------------------------------- comparison, generic plant
@pytest.mark.parametrize(
    "path",
    [TRI / "circle.toml", QUAD / "line.toml", BOX / "circle.toml"],
    ids=["tri", "quad", "box"],
)
def test_compare_against_the_generic_plant(path: Path, tmp_path: Path) -> None:
    """``--compare``: MuJoCo and the generic Newton–Euler plant under the same controller agree
    within the foundation bounds."""
    dev = generic_comparison(load_scenario(path), tmp_path)
    assert dev["position"] <= COMPARE_POSITION_TOL
    assert dev["orientation"] <= COMPARE_ORIENTATION_TOL
    assert dev["tension"] <= COMPARE_TENSION_TOL
    # 0 would mean the comparison compared a state with itself
    assert dev["position"] > 0.0


#: armature on quad_planar's slides [kg] and hinge [kg·m²] below: a sixth and a twelfth of the
#: platform's 3 kg, 1.6 times its 0.0125 kg·m² yaw inertia (tests/test_generic_plant.py shows a
#: plant without armature missing MuJoCo by far)
PLANAR_ARMATURE = {"platform_x": 0.5, "platform_y": 0.25, "platform_yaw": 0.02}


def test_compare_against_the_generic_plant_with_joint_armature(tmp_path: Path) -> None:
    """quad_planar with armature on its slides and hinge (MuJoCo adds it to the diagonal of the
    joint-space inertia): MuJoCo and the generic plant, compiled beside the compiled loop,
    agree within the foundation bounds."""
    xml = (QUAD / "quad_planar.xml").read_text(encoding="utf-8")
    for joint, value in PLANAR_ARMATURE.items():
        old = f'<joint name="{joint}" '
        assert xml.count(old) == 1
        xml = xml.replace(old, f'<joint name="{joint}" armature="{value}" ')
    (tmp_path / "quad_planar.xml").write_text(xml, encoding="utf-8")
    path = tmp_path / "line.toml"
    path.write_text((QUAD / "line.toml").read_text(encoding="utf-8"), encoding="utf-8")
    scenario = load_scenario(path)
    robot, *_ = prepare_run(scenario)
    from cablesim.analytic.generic import params_from_robot

    np.testing.assert_array_equal(params_from_robot(robot).armature, [0.5, 0.25, 0, 0, 0, 0.02])
    dev = generic_comparison(scenario, tmp_path / "out")
    assert 0.0 < dev["position"] <= COMPARE_POSITION_TOL
    assert dev["orientation"] <= COMPARE_ORIENTATION_TOL
    assert dev["tension"] <= COMPARE_TENSION_TOL


def test_cli_runs_the_three_cable_robot(tmp_path: Path) -> None:
    """``cablesim run`` on the three-cable robot (the failure this work removes: computed
    torque died with a KeyError on anchor_4)."""
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "cablesim.cli",
            "run",
            str(TRI / "line.toml"),
            "--out",
            str(tmp_path),
            "--quiet",
            "--duration",
            "0.2",
        ],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert proc.returncode == 0, proc.stderr
    assert "Traceback" not in proc.stderr


# ------------------------------------------------------- slack-capable pulleys, tri_point
def _slack_variant(tmp_path: Path) -> Path:
    """tri_point with slack-capable pulleys (drive ``slack_pulley``, docs/robot-conventions.md):
    each pulley a spool slide d0 = 1 m outside its anchor along the cable's home direction, with
    the pulley's armature J/r² and damping c/r², and the tendon spool → anchor → attachment
    limited to d0 + L0 (it can slacken, not stretch). Written next to a copy of line.toml."""
    xml = (TRI / "tri_point.xml").read_text(encoding="utf-8")
    robot = Robot.load(TRI / "tri_point.xml")
    model = robot.model
    d0, L0 = 1.0, 0.8
    armature, damping = float(model.tendon_armature[0]), float(model.tendon_damping[0])
    spools, tendons, actuators, sensors = [], [], [], []
    for i in (1, 2, 3):
        a = np.array(model.site(f"anchor_{i}").pos)
        e = a / np.linalg.norm(a)  # from the home point (the origin) out through A_i
        p, axis = [float(v) for v in a + d0 * e], [float(v) for v in -e]
        spools.append(
            f'    <body name="spool_body_{i}" pos="{p[0]!r} {p[1]!r} 0">\n'
            f'      <joint name="winch_{i}" type="slide" axis="{axis[0]!r} {axis[1]!r} 0" '
            f'armature="{armature!r}" damping="{damping!r}"/>\n'
            f'      <inertial pos="0 0 0" mass="1e-9" diaginertia="1e-12 1e-12 1e-12"/>\n'
            f'      <site name="spool_{i}"/>\n'
            f"    </body>"
        )
        tendons.append(
            f'    <spatial name="cable_{i}" limited="true" range="0 {d0 + L0!r}" '
            f'solreflimit="0.002 1"><site site="spool_{i}"/><site site="anchor_{i}"/>'
            f'<site site="attachment_{i}"/></spatial>'
        )
        actuators.append(f'    <motor name="winch_{i}" joint="winch_{i}"/>')
        sensors.append(f'    <tendonlimitfrc name="cable_{i}_tension" tendon="cable_{i}"/>')
    head = xml.split("<tendon>", 1)[0]
    head = head.replace('data="rigid_pulley"', 'data="slack_pulley"')
    head = head.replace(
        '<numeric name="cablesim_winch_damping"',
        f'<numeric name="cablesim_spool_offset" data="{d0!r}"/>\n'
        '    <numeric name="cablesim_winch_damping"',
    )
    head = head.replace("  </worldbody>", "\n".join(spools) + "\n  </worldbody>")
    text = (
        head
        + "<tendon>\n"
        + "\n".join(tendons)
        + "\n  </tendon>\n\n  <actuator>\n"
        + "\n".join(actuators)
        + "\n  </actuator>\n\n  <sensor>\n"
        + "\n".join(sensors)
        + '\n  </sensor>\n\n  <keyframe>\n    <key name="home" qpos="0 0 0 0 0"/>\n'
        "  </keyframe>\n</mujoco>\n"
    )
    (tmp_path / "tri_point.xml").write_text(text, encoding="utf-8")
    path = tmp_path / "line.toml"
    path.write_text((TRI / "line.toml").read_text(encoding="utf-8"), encoding="utf-8")
    return path


# The slack-capable pulleys' tendon limit is soft (solreflimit 0.002 s): while taut, the cables
# stretch by up to ~1e-5 m under these tensions (tests/test_compare_scenarios.py bounds the
# cddr_scara_slack comparison with the rigid analytic model by 3e-5 m); the same bound here.
SLACK_COMPARE_POSITION_TOL = 3e-5  # [m]


def test_computed_torque_drives_slack_capable_pulleys(tmp_path: Path) -> None:
    """tri_point with slack-capable pulleys: the point-mass model (pulley inertia on the spool
    slides) drives it in the compiled loop, and it agrees with the generic (rigid, taut) plant
    within the tendon limit's softness."""
    path = _slack_variant(tmp_path)
    scenario = load_scenario(path)
    assert scenario.facts.drive == "slack_pulley"
    fast = run_scenario(scenario, tmp_path / "compiled", quiet=True, engine="compiled")
    assert fast.status == "completed", fast.message
    assert fast.summary["engine"] == "compiled"
    assert fast.summary["infeasible_tension_steps"] == 0
    # the rigid robot's derived bound (test above, 9e-5 m on this line) plus the stretch
    assert fast.summary["max_position_error_m"] <= 1e-4 + SLACK_COMPARE_POSITION_TOL
    result = run_scenario(
        scenario, tmp_path / "compare", quiet=True, duration=COMPARE_HORIZON, compare=True
    )
    assert result.status == "completed", result.message
    assert result.comparison is not None, result.summary.get("comparison")
    assert result.comparison["position"] <= SLACK_COMPARE_POSITION_TOL


# ------------------------------------------------------- elastic winches, quad_planar
def _elastic_variant(tmp_path: Path) -> Path:
    """quad_planar on elastic cables and winches (drive ``elastic_winch``,
    docs/robot-conventions.md): K = 2000 N/m, winch r = 0.05 m, Im = 0.01 kg·m², D = 0.05 N·m·s,
    each spool slide d0 = 1 m behind its anchor along the cable, unstretched at home."""
    K, r, Im, D, d0 = 2000.0, 0.05, 0.01, 0.05, 1.0
    xml = (QUAD / "quad_planar.xml").read_text(encoding="utf-8")
    model = Robot.load(QUAD / "quad_planar.xml").model
    L0 = [float(v) for v in model.numeric("cablesim_reference_length").data]
    spools, tendons, actuators = [], [], []
    for i in (1, 2, 3, 4):
        a = np.array(model.site(f"anchor_{i}").pos)
        b = np.array(model.site(f"attachment_{i}").pos)
        e = (a - b) / np.linalg.norm(a - b)
        p, axis = [float(v) for v in a + d0 * e], [float(v) for v in -e]
        spools.append(
            f'    <body name="spool_body_{i}" pos="{p[0]!r} {p[1]!r} 0">\n'
            f'      <joint name="winch_{i}" type="slide" axis="{axis[0]!r} {axis[1]!r} 0" '
            f'armature="{Im / r**2!r}" damping="{D / r**2!r}"/>\n'
            f'      <inertial pos="0 0 0" mass="1e-9" diaginertia="1e-12 1e-12 1e-12"/>\n'
            f'      <site name="spool_{i}"/>\n'
            f"    </body>"
        )
        tendons.append(
            f'    <spatial name="cable_{i}" stiffness="{K!r}" springlength="0 {d0 + L0[i - 1]!r}">'
            f'<site site="spool_{i}"/><site site="anchor_{i}"/><site site="attachment_{i}"/>'
            f"</spatial>"
        )
        actuators.append(
            f'    <motor name="winch_{i}" joint="winch_{i}" gear="{1 / r!r}" ctrllimited="false"/>'
        )
    head = xml.split("<tendon>", 1)[0].replace('data="rigid_pulley"', 'data="elastic_winch"')
    for key, value in (("radius", r), ("inertia", Im), ("damping", D)):
        head = re.sub(
            rf'<numeric name="cablesim_winch_{key}" data="[^"]*"/>',
            f'<numeric name="cablesim_winch_{key}" data="{value!r}"/>',
            head,
        )
    head = head.replace(
        "  </custom>", f'    <numeric name="cablesim_spool_offset" data="{d0!r}"/>\n  </custom>'
    )
    head = head.replace("  </worldbody>", "\n".join(spools) + "\n  </worldbody>")
    text = (
        head
        + "<tendon>\n"
        + "\n".join(tendons)
        + "\n  </tendon>\n\n  <actuator>\n"
        + "\n".join(actuators)
        + '\n  </actuator>\n\n  <keyframe>\n    <key name="home" qpos="0 0 0 0 0 0 0"/>\n'
        "  </keyframe>\n</mujoco>\n"
    )
    (tmp_path / "quad_elastic.xml").write_text(text, encoding="utf-8")
    path = tmp_path / "setpoint.toml"
    path.write_text(ELASTIC_SCENARIO, encoding="utf-8")
    return path


ELASTIC_SCENARIO = """\
duration = 3.0
[robot]
name = "quad_elastic.xml"
[physics]
timestep = 0.001
integrator = "RK4"
[control]
period = 0.001
[initial]
keyframe = "home"
[trajectory]
type = "quintic_line"
start = [0.0, 0.0]
end = [0.05, 0.02]
duration = 1.0
[controller]
type = "cable_space_pd"
kp = 50.0   # [N m/rad]: Im q'' + (D + Kv) q' + Kp q, about 70 rad/s
kv = 2.0    # [N m s/rad]
ks = 10.0   # [N m s/m]: Kv + D - r Ks = 1.55 > 0, the paper's stability condition
target = "trajectory"
gravity_compensation = true
[controller.tension]
method = "qp"
t_min = 10.0
t_max = 500.0
"""


def test_cable_space_pd_drives_another_elastic_robot(tmp_path: Path) -> None:
    """Paper 000's cable-space PD on four crossed elastic cables (not paper 000's robot): the
    compiled loop runs it, it comes to rest at the target (the law's fixed point is x_d exactly,
    control/cable_space_pd.py), and MuJoCo agrees with the generic plant."""
    path = _elastic_variant(tmp_path)
    scenario = load_scenario(path)
    assert scenario.facts.drive == "elastic_winch"
    result = run_scenario(scenario, tmp_path / "run", quiet=True, engine="compiled")
    assert result.status == "completed", result.message
    assert result.summary["engine"] == "compiled"
    log = read_mcap(result.path)
    end = np.array([0.05, 0.02])
    # 2 s at rest after the 1 s move: within 1 % of the move's 0.054 m
    assert float(np.linalg.norm(np.asarray(log["position"])[-1][:2] - end)) <= 0.01 * 0.054
    compare = run_scenario(
        scenario, tmp_path / "compare", quiet=True, duration=COMPARE_HORIZON, compare=True
    )
    assert compare.status == "completed", compare.message
    assert compare.comparison is not None, compare.summary.get("comparison")
    assert compare.comparison["position"] <= COMPARE_POSITION_TOL
