"""The pre-flight check: where the reference leaves the frame, the wrench-feasible set and the
interference-free set, and where it does not start at the initial pose.

References: the frame boundary is found by brute force over every control instant (the anchors'
box from the robot file); the wrench-feasible boundary is checked with ``cablesim workspace``'s own
computation (``wrench_feasible_workspace``) at the reported instant and the one before; the start
offset against the ``home`` keyframe's numbers in the robot file.
"""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from cablesim.recording import read_mcap
from cablesim.robot import Robot
from cablesim.runner import prepare_run, run_scenario
from cablesim.runner.setup import _preflight
from cablesim.scenario import load_scenario
from cablesim.workspace import wrench_feasible_workspace

REPO = Path(__file__).resolve().parents[1]
SCENARIOS = REPO / "scenarios"
CABLESIM = [sys.executable, "-m", "cablesim.cli"]
EXAMPLE = SCENARIOS / "kntu_tilt_beyond_workspace.toml"

# cddr_scara's anchors (assets/cddr_scara/cddr_scara.xml): the 1.1 m × 0.7 m frame
SCARA_FRAME = ((-0.55, 0.55), (-0.35, 0.35))  # [m]
# planar_elastic's home keyframe (assets/planar_elastic/planar_elastic.xml): x, y, yaw
HOME = (0.4299935439485704, -2.3354189201803037, 0.01976009751227765)
# Numbers the check computes from the same inputs in closed form: rounding only.
EXACT_TOL = 1e-9
# The decentralized PD's feedback adds K_p e + K_d ė to the reference wrench, so the controller
# meets the boundary within a step or two of the reference (measured: one period early, the
# platform lagging the tilt by ~1e-5 rad there).
FEEDBACK_PERIODS = 3


def _circle(tmp_path: Path, **lines: str) -> Path:
    """paper 001's circle with some lines replaced (the exact inputs that went wrong)."""
    text = (SCENARIOS / "trevisani2006_circle.toml").read_text()
    out = []
    for line in text.splitlines():
        key = line.split("=")[0].strip()
        out.append(f"{key} = {lines[key]}" if key in lines and "=" in line else line)
    path = tmp_path / "circle5.toml"
    path.write_text("\n".join(out) + "\n")
    return path


def test_five_metre_circle_strict_exits_2_before_writing(tmp_path: Path) -> None:
    scenario = _circle(tmp_path, radius="5.0")  # a 5 m circle inside the 1.1 × 0.7 m frame
    out = tmp_path / "out"
    done = subprocess.run(
        [*CABLESIM, "run", str(scenario), "--out", str(out), "--strict", "--quiet"],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert done.returncode == 2, done.stderr
    assert "Traceback" not in done.stderr
    assert "pre-flight check failed" in done.stderr
    assert "reference starts outside the frame" in done.stderr
    assert "the wrench-feasible set" in done.stderr
    assert "reference starts 4.82 m from the initial position" in done.stderr
    assert not out.exists() or not list(out.glob("*.mcap"))  # nothing written


def test_frame_boundary_is_the_first_control_instant_outside(tmp_path: Path) -> None:
    # a 5 m circle through the start point: it leaves the frame upwards and comes back
    scenario = load_scenario(_circle(tmp_path, radius="5.0", center="[-5.02, 0.1]"))
    robot, state, trajectory, _ = prepare_run(scenario)
    report = _preflight(scenario, robot, state, trajectory)
    frame = [i for i in report.issues if i.kind == "frame"]
    assert len(frame) == 1
    # brute force: every control instant against the anchors' box
    period = scenario.period
    ks = np.arange(scenario.n_periods + 1)
    xy = np.array([trajectory.evaluate(k * period).position for k in ks])
    (xlo, xhi), (ylo, yhi) = SCARA_FRAME
    outside = (xy[:, 0] < xlo) | (xy[:, 0] > xhi) | (xy[:, 1] < ylo) | (xy[:, 1] > yhi)
    first = int(np.argmax(outside))
    back = first + int(np.argmax(~outside[first:]))
    assert outside[first] and not outside[:first].any() and not outside[back]
    assert frame[0].t_start == pytest.approx(first * period, abs=EXACT_TOL)
    assert frame[0].t_end == pytest.approx(back * period, abs=EXACT_TOL)
    assert frame[0].position == pytest.approx(xy[first].tolist(), abs=EXACT_TOL)
    assert f"leaves the frame at t = {first * period:.6g} s" in frame[0].message
    # the reference starts at the initial pose: no start warning
    assert not [i for i in report.issues if i.kind == "start"]


def test_start_offset_and_jump() -> None:
    # the pose target holds (0.6, -2.0) m, phi = 0 from t = 0: a set-point jump from home
    scenario = load_scenario(SCENARIOS / "khosravi2011_pose_target.toml")
    robot, state, trajectory, _ = prepare_run(scenario)
    report = _preflight(scenario, robot, state, trajectory)
    (start,) = [i for i in report.issues if i.kind == "start"]
    offset = math.hypot(0.6 - HOME[0], -2.0 - HOME[1])
    assert f"reference starts {offset:.4g} m from the initial position" in start.message
    assert f"{offset / scenario.period:.4g} m/s" in start.message
    assert f"{math.degrees(HOME[2]):.4g}° from the initial orientation" in start.message


def test_example_scenario_agrees_with_workspace_and_run(tmp_path: Path) -> None:
    scenario = load_scenario(EXAMPLE)
    robot, state, trajectory, _ = prepare_run(scenario)
    report = _preflight(scenario, robot, state, trajectory)
    (issue,) = report.issues
    assert issue.kind == "wrench" and issue.t_end is None
    duration = scenario.n_periods * scenario.period
    assert 0.4 * duration < issue.t_start < 0.6 * duration  # halfway, as the header says
    # cablesim workspace at the reference's pose and acceleration: infeasible at the reported
    # instant, feasible one control period before
    ws_robot = Robot.load("kntu_cdrpm", scenario.overrides)
    for t, feasible in ((issue.t_start, False), (issue.t_start - scenario.period, True)):
        point = trajectory.evaluate(t)
        q = np.asarray(point.orientation)
        assert q[2] == q[3] == 0.0  # a turn about x only
        rx = math.degrees(2.0 * math.atan2(q[1], q[0]))
        acc = np.concatenate([point.acceleration, point.angular_acceleration])
        result = wrench_feasible_workspace(
            ws_robot,
            grid=np.array([point.position]),
            orientations=[(rx, 0.0, 0.0)],
            t_min=10.0,
            t_max=1000.0,
            accelerations=acc[None],
        )
        assert bool(result.feasible[0, 0]) is feasible, (t, rx)
    # the run: its flagged steps (the tension fallback) start within a few periods of the check's
    # instant and last to the end
    result = run_scenario(scenario, tmp_path, quiet=True)
    assert result.exit_code == 0
    log = read_mcap(result.path)
    flagged = np.array([s != "optimal" for s in log["solver_status"]])
    t = log.t
    first = float(t[np.argmax(flagged)])
    assert abs(first - issue.t_start) <= FEEDBACK_PERIODS * scenario.period
    assert flagged[t >= issue.t_start + FEEDBACK_PERIODS * scenario.period].all()
    assert not flagged[t < issue.t_start - FEEDBACK_PERIODS * scenario.period].any()
    expected = round((duration - issue.t_start) / scenario.period)
    assert abs(result.summary["infeasible_tension_steps"] - expected) <= FEEDBACK_PERIODS
    # the summary and the log's metadata carry the warning
    assert result.summary["preflight"]["warnings"] == [issue.message]
    assert log.metadata["preflight.warnings"] == issue.message
    assert log.metadata["preflight.wrench"] == f"{issue.t_start!r}..end"


def test_example_scenario_strict_refuses(tmp_path: Path) -> None:
    done = subprocess.run(
        [*CABLESIM, "run", str(EXAMPLE), "--out", str(tmp_path), "--strict"],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert done.returncode == 2
    assert "leaves the wrench-feasible set" in done.stderr
    assert not list(tmp_path.glob("*.mcap"))


def test_interference_along_the_reference(tmp_path: Path) -> None:
    # planar_elastic's platform held turned by pi: every cable runs through the bar
    text = (SCENARIOS / "khosravi2011_pose_target.toml").read_text()
    text = text.replace("orientation = 0.0 ", f"orientation = {math.pi!r} ")
    path = tmp_path / "turned.toml"
    path.write_text(text)
    scenario = load_scenario(path)
    robot, state, trajectory, _ = prepare_run(scenario)
    report = _preflight(scenario, robot, state, trajectory)
    (issue,) = [i for i in report.issues if i.kind == "interference"]
    assert issue.t_start == 0.0 and issue.t_end is None
    assert "starts outside the interference-free set" in issue.message


@pytest.mark.parametrize("method", ["numpy", "cached"])
def test_the_interference_test_without_its_kernel_finds_the_same(
    method: str, tmp_path: Path
) -> None:
    """A run that must not wait for the interference kernel's compile evaluates it with numpy
    ("numpy"; "cached" where the kernel is not in the cache yet): the same report as with the
    kernel, on the turned platform (every cable through the bar) and on the SCARA's circle."""
    text = (SCENARIOS / "khosravi2011_pose_target.toml").read_text()
    turned = tmp_path / "turned.toml"
    turned.write_text(text.replace("orientation = 0.0 ", f"orientation = {math.pi!r} "))
    for path in (turned, SCENARIOS / "trevisani2006_circle.toml"):
        scenario = load_scenario(path)
        robot, state, trajectory, _ = prepare_run(scenario)
        kernel = _preflight(scenario, robot, state, trajectory, "numba")
        other = _preflight(scenario, robot, state, trajectory, method)
        assert other.summary()["issues"] == kernel.summary()["issues"]
        assert other.warnings == kernel.warnings
        assert other.evaluations == kernel.evaluations
        if path == turned:
            assert [i.kind for i in kernel.issues if i.kind == "interference"] == ["interference"]


def test_the_interference_test_turns_to_its_kernel_past_its_numpy_budget(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Within NUMPY_POSE_CABLES poses × cables "auto" and "cached" evaluate the interference
    test with numpy (no kernel loaded), beyond it with the kernel, and a budget that runs out
    after the first batch of poses: numpy, then the kernel. The same report every way, on the
    turned platform (every cable through the bar, the test's flags set)."""
    from cablesim.checks import preflight

    text = (SCENARIOS / "khosravi2011_pose_target.toml").read_text()
    turned = tmp_path / "turned.toml"
    turned.write_text(text.replace("orientation = 0.0 ", f"orientation = {math.pi!r} "))
    scenario = load_scenario(turned)
    robot, state, trajectory, _ = prepare_run(scenario)
    kernel = _preflight(scenario, robot, state, trajectory, "numba")
    assert kernel.interference_method == "numba"
    # the seed scenarios' checks are far within the budget (168-1448 poses x cables)
    assert kernel.evaluations * robot.n_cables < preflight.NUMPY_POSE_CABLES
    reports = []
    for method in ("auto", "cached"):
        report = _preflight(scenario, robot, state, trajectory, method)
        assert report.interference_method == "numpy" and not report.interference_kernel_missing
        reports.append(report)
    monkeypatch.setattr(preflight, "NUMPY_POSE_CABLES", 0)
    for method in ("auto", "cached"):  # the kernel is compiled: "cached" takes it too
        report = _preflight(scenario, robot, state, trajectory, method)
        assert report.interference_method == "numba" and not report.interference_kernel_missing
        reports.append(report)
    for report in reports:
        assert report.summary()["issues"] == kernel.summary()["issues"]
        assert report.evaluations == kernel.evaluations
    assert [i.kind for i in kernel.issues if i.kind == "interference"] == ["interference"]

    # the first batch (the samples) within the budget, the next ones (the bisection of where
    # the KNTU platform's tilt leaves the wrench-feasible set) not
    scenario = load_scenario(SCENARIOS / "kntu_tilt_beyond_workspace.toml")
    robot, state, trajectory, _ = prepare_run(scenario)
    kernel = _preflight(scenario, robot, state, trajectory, "numba")
    assert kernel.evaluations > kernel.samples
    monkeypatch.setattr(preflight, "NUMPY_POSE_CABLES", kernel.samples * robot.n_cables)
    spent: list[str] = []
    check = preflight.InterferenceModel.check

    def counted(model: object, positions: np.ndarray, rotations: np.ndarray, how: str) -> object:
        spent.append(how)
        return check(model, positions, rotations, how)  # type: ignore[arg-type]

    monkeypatch.setattr(preflight.InterferenceModel, "check", counted)
    mixed = _preflight(scenario, robot, state, trajectory, "auto")
    assert spent[0] == "numpy" and set(spent[1:]) == {"numba"}
    assert mixed.interference_method == "numba"
    assert mixed.summary()["issues"] == kernel.summary()["issues"]
    assert mixed.evaluations == kernel.evaluations


def test_passive_dynamics_match_the_workspace_computation() -> None:
    # the check's lean inverse kinematics and mass matrix of the SCARA against
    # cablesim.workspace.task_dynamics_mujoco (the workspace's own, from home every time)
    from cablesim.checks.preflight import _Poses
    from cablesim.workspace.geometry import task_dynamics_mujoco

    scenario = load_scenario(SCENARIOS / "trevisani2006_circle.toml")
    robot, _, trajectory, _ = prepare_run(scenario)
    poses = _Poses(robot, trajectory, scenario.period, 0.0, 0.0, np.full(4, 1e3))
    reference = Robot.load("cddr_scara", scenario.overrides)
    for target in ([-0.02, 0.1], [0.1, 0.2], [-0.3, -0.2], [0.4, 0.3]):
        mass, gravity = poses.passive_dynamics(np.array(target))
        reference.reset()
        mass_ref, gravity_ref = task_dynamics_mujoco(reference, np.array(target))
        assert mass == pytest.approx(mass_ref, abs=1e-9)  # [kg]: rounding of the two IKs
        assert gravity == pytest.approx(gravity_ref, abs=1e-9)
        assert robot.platform_position()[:2] == pytest.approx(target, abs=1e-12)
    with pytest.raises(ValueError, match="not reachable"):
        poses.passive_dynamics(np.array([5.0, 5.0]))
