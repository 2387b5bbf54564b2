"""The run's diagnostics (slack and pushing cables, tensions above the rating, the platform outside
the frame, commands at their limits, interference) and the initial state under overrides.

The counts are checked against a recount from the log's own arrays with the robot file's numbers
(anchors, torque limit, pulley radius), and between the two control loops. The re-solved initial
state is checked against its statics written out by hand from the robot file's geometry, and
against MuJoCo's generalised forces.
"""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
import pytest

from cablesim.recording import read_mcap
from cablesim.runner import prepare_run, run_scenario
from cablesim.scenario import load_scenario

REPO = Path(__file__).resolve().parents[1]
SCENARIOS = REPO / "scenarios"
CABLESIM = [sys.executable, "-m", "cablesim.cli"]

# cddr_scara (assets/cddr_scara/cddr_scara.xml): anchors at (±0.55, ±0.35) m, motors limited to
# ±20 N·m on pulleys of r = 9 mm (gear −1/r), so the tension rating is 20/0.009 N
SCARA_FRAME = ((-0.55, 0.55), (-0.35, 0.35))  # [m]
SCARA_TORQUE = 20.0  # [N·m]
SCARA_RATING = 20.0 / 0.009  # [N]
# planar_elastic (assets/planar_elastic/planar_elastic.xml): anchors at the corners of ±5 m, the
# bar's attachment corners, 50 kg under g = 9.81 m/s² along −y
PLANAR_ANCHORS = np.array([[-5.0, -5.0], [5.0, -5.0], [5.0, 5.0], [-5.0, 5.0]])
PLANAR_ATTACH = np.array([[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]]) * np.array(
    [0.2819077862357725, 0.1026060429977006]
)
PLANAR_WEIGHT = 50.0 * 9.81  # [N]
# The diagnostics' own thresholds, restated: a cable at or below 1e-6 N is slack (the tension
# solvers' bound tolerance), a command within 1e-9 relative of its range is at it.
SLACK = 1e-6  # [N]
LIMIT_REL = 1e-9
# Statics of the re-solved state: the tension QP's residual target (1e-6 N) on ~100-400 N
EQUILIBRIUM_TOL = 1e-6  # [N]


def _scenario(tmp_path: Path, seed: str, name: str, **lines: str) -> Path:
    """A seed scenario with some `key = value` lines replaced (the exact inputs that failed)."""
    out = []
    for line in (SCENARIOS / seed).read_text().splitlines():
        key = line.split("=")[0].strip()
        out.append(f"{key} = {lines[key]}" if key in lines and "=" in line else line)
    path = tmp_path / name
    path.write_text("\n".join(out) + "\n")
    return path


@pytest.fixture(scope="module")
def circle5(tmp_path_factory: pytest.TempPathFactory) -> tuple[Any, Any]:
    """The 5 m circle inside the 1.1 × 0.7 m frame, run to the end (compiled loop)."""
    tmp = tmp_path_factory.mktemp("circle5")
    path = _scenario(tmp, "trevisani2006_circle.toml", "circle5.toml", radius="5.0")
    result = run_scenario(path, tmp, quiet=True)
    return result, read_mcap(result.path)


def test_five_metre_circle_counts(circle5: tuple[Any, Any]) -> None:
    result, log = circle5
    s = result.summary
    assert s["engine"] == "compiled"
    assert s["min_tension_n"] < -1e4  # the tens of kN of "tension" a rigid cable cannot give
    d = s["diagnostics"]
    assert d["records"] == len(log) == 2501
    # recount from the log's arrays with the robot file's numbers
    t, pos, ten, tau = log.t, log["position"], log["tension"], log["motor_torque"]
    (xlo, xhi), (ylo, yhi) = SCARA_FRAME
    conditions = {
        "outside_frame": (pos[:, 0] < xlo)
        | (pos[:, 0] > xhi)
        | (pos[:, 1] < ylo)
        | (pos[:, 1] > yhi),
        "pushing": (ten < -SLACK).any(axis=1),
        "over_rating": (ten > SCARA_RATING * (1 + LIMIT_REL)).any(axis=1),
        "command_limit": (np.abs(tau) >= SCARA_TORQUE * (1 - LIMIT_REL)).any(axis=1),
    }
    for key, mask in conditions.items():
        assert mask.any(), key  # every one of them happens on this input
        assert d[key]["records"] == int(mask.sum()), key
        assert d[key]["first_t_s"] == pytest.approx(float(t[np.argmax(mask)])), key
        assert d[key]["time_s"] == pytest.approx(mask.sum() * 0.001), key
    assert d["cable_cable"]["records"] == 0 and d["cable_platform"]["records"] == 0
    # rigid cables cannot go slack: their 0 N (the LP's lower bound) is not counted as slack
    assert not d["slack_applies"] and d["slack"]["records"] == 0
    assert (ten <= SLACK).any()  # although some cable is at 0 N
    # which cables: those whose tension was ever negative
    pushing = {f"cable_{i + 1}" for i in np.flatnonzero((ten < -SLACK).any(axis=0))}
    assert set(d["pushing"]["which"]) == pushing
    # a warning line per condition, in the summary and in the log's metadata
    warnings = s["diagnostic_warnings"]
    assert any("the platform was outside the frame" in w for w in warnings)
    assert any("would have had to push" in w for w in warnings)
    meta = log.metadata_records["cablesim.diagnostics"]
    for key in conditions:
        assert meta[f"{key}.records"] == str(d[key]["records"])
        assert meta[f"{key}.first_t"] == repr(d[key]["first_t_s"])
    assert meta["warnings"].splitlines() == warnings
    # and the pre-flight check saw it coming
    assert len(s["preflight"]["warnings"]) == 3
    assert log.metadata["preflight.warnings"].splitlines() == s["preflight"]["warnings"]


def test_five_metre_circle_cli_warns(tmp_path: Path) -> None:
    path = _scenario(tmp_path, "trevisani2006_circle.toml", "c.toml", radius="5.0")
    done = subprocess.run(
        [*CABLESIM, "run", str(path), "--out", str(tmp_path), "--duration", "0.2"],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert done.returncode == 0, done.stderr  # warnings, not errors, without --strict
    err = " ".join(done.stderr.split())
    assert "pre-flight warning: reference starts outside the frame" in err
    assert "physics warning: a cable would have had to push" in err
    assert "pushing cable [records]" in done.stdout


@pytest.mark.parametrize("rate", ['"every_step"', "200.0"])
def test_both_loops_count_the_same(tmp_path: Path, rate: str) -> None:
    # the 5 m circle's first 0.4 s, every record or every fifth; the two loops' controllers agree
    # to ~4e-6 N·m in the torques here, far from any threshold but the exact limits they clamp to
    path = _scenario(tmp_path, "trevisani2006_circle.toml", "c.toml", radius="5.0", rate=rate)
    summaries = {}
    for engine in ("compiled", "python"):
        result = run_scenario(path, tmp_path / engine, quiet=True, engine=engine, duration=0.4)
        summaries[engine] = result.summary["diagnostics"]
    compiled, python = summaries["compiled"], summaries["python"]
    assert compiled["records"] == python["records"] == (401 if rate.startswith('"') else 81)
    for key in compiled:
        if isinstance(compiled[key], dict):
            assert compiled[key]["records"] == python[key]["records"], key
            assert compiled[key]["which"] == python[key]["which"], key
            first_c, first_p = compiled[key]["first_t_s"], python[key]["first_t_s"]
            assert first_c == first_p, key
    assert compiled["outside_frame"]["records"] > 0


# ------------------------------------------------------------------------ the initial state
def _structure(xy: np.ndarray, yaw: float) -> np.ndarray:
    """W of planar_elastic at (x, y, yaw) from the robot file's geometry, shape (3, 4)."""
    c, s = math.cos(yaw), math.sin(yaw)
    rb = PLANAR_ATTACH @ np.array([[c, -s], [s, c]]).T
    d = PLANAR_ANCHORS - xy - rb
    u = d / np.linalg.norm(d, axis=1)[:, None]
    moment = rb[:, 0] * u[:, 1] - rb[:, 1] * u[:, 0]
    return np.vstack([u[:, 0], u[:, 1], moment])


def test_stiff_cables_initial_state_resolved(tmp_path: Path) -> None:
    # cable_stiffness = 1e4 on planar_elastic: home holds K = 100 N/m, i.e. ~50 kN at 1e4
    path = _scenario(tmp_path, "khosravi2011_pose_target.toml", "stiff.toml", cable_stiffness="1e4")
    scenario = load_scenario(path)
    robot, state, _, _ = prepare_run(scenario)
    # MuJoCo's generalised forces balance at the re-solved state: M qacc = 0
    mujoco.mj_forward(robot.model, robot.data)
    force = np.zeros(robot.model.nv)
    mujoco.mj_mulM(robot.model, robot.data, force, robot.data.qacc)
    assert np.max(np.abs(force)) <= EQUILIBRIUM_TOL
    # the statics written out from the file's geometry: W t + (0, −m g, 0) = 0, tensions in the
    # scenario's [50, 800] N, and t = K (L1 − L2) with the re-solved rest lengths
    t = 1e4 * (state.cable_length - state.cable_rest_length)
    assert t == pytest.approx(state.tension, rel=1e-9)
    W = _structure(state.position[:2], float(state.task_position[2]))
    assert np.abs(W @ t - np.array([0.0, PLANAR_WEIGHT, 0.0])).max() <= EQUILIBRIUM_TOL
    assert (t >= 50.0 - 1e-6).all() and (t <= 800.0 + 1e-6).all()
    # the pose is home's
    assert state.task_position == pytest.approx(
        [0.4299935439485704, -2.3354189201803037, 0.01976009751227765], abs=1e-12
    )

    result = run_scenario(scenario, tmp_path, quiet=True)
    s = result.summary
    assert s["initial_state"].startswith("re-solved for cable_stiffness = 10000.0")
    assert "residual" in s["initial_state"]
    log = read_mcap(result.path)
    assert log.metadata["initial_state"] == s["initial_state"]
    # the platform stays in the frame (it ended at y = −7.75 m before)
    assert s["diagnostics"]["outside_frame"]["records"] == 0
    assert np.abs(log["position"][:, :2]).max() < 5.0


def test_stiff_cables_refused_when_no_tensions_hold(tmp_path: Path) -> None:
    path = _scenario(
        tmp_path,
        "khosravi2011_pose_target.toml",
        "stiff.toml",
        cable_stiffness="1e4",
        t_max="60.0",
    )
    done = subprocess.run(
        [*CABLESIM, "run", str(path), "--out", str(tmp_path / "out")],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert done.returncode == 2
    assert "Traceback" not in done.stderr
    err = " ".join(done.stderr.split())
    assert "robot.overrides" in err
    assert "no tensions in [50, 60] N hold the platform" in err
    assert not (tmp_path / "out").exists() or not list((tmp_path / "out").glob("*.mcap"))


@pytest.mark.parametrize("mode", ["thread", "process", False])
def test_late_metadata_record(tmp_path: Path, mode: Any) -> None:
    from mcap.reader import make_reader

    from cablesim.recording.recorder import Recorder

    path = tmp_path / "late.mcap"
    recorder = Recorder(path, metadata={"robot": "x"}, background=mode)
    recorder.add_metadata("cablesim.diagnostics", {"slack.records": "3"})
    recorder.close()
    with path.open("rb") as f:  # mcap's own reader, through the summary's metadata index
        records = {m.name: dict(m.metadata) for m in make_reader(f).iter_metadata()}
    assert records == {"cablesim": {"robot": "x"}, "cablesim.diagnostics": {"slack.records": "3"}}


def test_both_loops_count_interference_the_same(tmp_path: Path) -> None:
    # planar_elastic held turned by pi: every cable runs through the bar, cables cross
    text = (SCENARIOS / "khosravi2011_pose_target.toml").read_text()
    path = tmp_path / "turned.toml"
    text = text.replace("orientation = 0.0 ", f"orientation = {math.pi!r} ")
    text = text.replace(
        'keyframe = "home"', f'keyframe = "home"\nposition = [0.43, -2.33, {math.pi!r}]'
    )
    path.write_text(text)
    summaries = {}
    for engine in ("compiled", "python"):
        result = run_scenario(path, tmp_path / engine, quiet=True, engine=engine, duration=0.3)
        assert result.summary["engine"].startswith(engine)
        summaries[engine] = result.summary["diagnostics"]
    compiled, python = summaries["compiled"], summaries["python"]
    assert compiled["records"] == python["records"] == 31  # 100 Hz records over 0.3 s
    for key in ("cable_cable", "cable_platform", "slack", "outside_frame"):
        assert compiled[key] == python[key], key
    assert compiled["cable_platform"]["records"] == 31  # from the start, the bar turned
    assert compiled["cable_cable"]["records"] > 0
