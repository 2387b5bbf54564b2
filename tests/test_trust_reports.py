"""What a run reports can be trusted: small traps of the summary, the video, the environments and
the sweep table, each with the input that showed it.
"""

from __future__ import annotations

import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[1]
SCENARIOS = REPO / "scenarios"
CABLESIM = [sys.executable, "-m", "cablesim.cli"]

# Paper 001's step under computed torque (Kp = 289, Kd = 34 = 2 sqrt(Kp)): the closed loop is
# e'' + Kd e' + Kp e = 0, critically damped at w = 17 rad/s, so from rest |e(t)| = |e0| (1 + w t)
# exp(-w t) and the 2 % band is entered for good at w t = 5.8339 (root of (1 + x) e^-x = 0.02).
STEP_OMEGA = 17.0  # [rad/s]
STEP_SETTLING = 5.833921701917 / STEP_OMEGA  # [s]
# The run logs every 1 ms control period and holds each command over it (zero-order hold): the
# recorded settling time lies within a few periods of the continuous one.
SETTLING_TOL = 3e-3  # [s]
# The computed-torque model is exact (cablesim/bridges/cddr_scara.py reads it from the MJCF): the
# error at 1 s is 0.1414 m (1 + 17) e^-17 = 1.0e-7 m; 1e-6 m allows for the hold.
FINAL_ERROR_TOL = 1e-6  # [m]


def cli(*args: str, cwd: Path = REPO) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [*CABLESIM, *args], capture_output=True, text=True, timeout=300, cwd=cwd, check=False
    )


def edited(source: Path, replacements: list[tuple[str, str]]) -> str:
    text = source.read_text()
    for old, new in replacements:
        assert old in text, f"{source.name} no longer contains {old!r}"
        text = text.replace(old, new, 1)
    return text


def table_value(stdout: str, name: str) -> str:
    """The value cell of the summary row ``name``."""
    for line in stdout.splitlines():
        cells = [c.strip() for c in line.strip("│ \n").split("│")]
        if len(cells) == 2 and cells[0] == name:
            return cells[1]
    raise AssertionError(f"no row {name!r} in\n{stdout}")


# A SCARA step whose pulleys may give only 0.5 N m: every period's tensions come from the
# least-violation fallback (the step needs 12.1 N m)
WEAK_MOTORS = [("torque_limit = 20.0", "torque_limit = 0.5")]


# ----------------------------------------------------------------------------- summary
def test_failed_run_names_the_file_and_keeps_the_log_path_whole(tmp_path: Path) -> None:
    """Without --quiet the failure used to lose the FILE prefix and the table cut the log's
    path (``…raise.mc…``)."""
    long_name = (
        "a_log_name_long_enough_to_be_cut_by_an_eighty_column_table_with_fallback_raise.mcap"
    )
    text = edited(
        SCENARIOS / "trevisani2006_step.toml",
        [
            *WEAK_MOTORS,
            ('fallback = "least_violation"', 'fallback = "raise"'),
            ('rate = "every_step"', f'rate = "every_step"\npath = "{long_name}"'),
        ],
    )
    scenario = tmp_path / "weak.toml"
    scenario.write_text(text)
    proc = cli("run", str(scenario), "--out", str(tmp_path / "out"), "--duration", "0.01")
    assert proc.returncode == 1, proc.stderr
    assert "Traceback" not in proc.stderr
    failure = [line for line in proc.stderr.splitlines() if line.strip()]
    assert failure[-1].startswith(f"{scenario}: failed: step 0 (t = 0 s)"), proc.stderr
    assert str(tmp_path / "out" / long_name) in proc.stdout  # whole, on one line


def test_log_and_summary_count_the_same_flagged_records(tmp_path: Path) -> None:
    """The log held one more ``fallback`` record than the summary counted: its final record (the
    final state under the last command) repeats the last command's status."""
    text = edited(SCENARIOS / "trevisani2006_step.toml", WEAK_MOTORS)
    scenario = tmp_path / "weak.toml"
    scenario.write_text(text)
    from cablesim.recording import read_mcap
    from cablesim.runner import run_scenario

    for engine in ("compiled", "python"):
        result = run_scenario(scenario, tmp_path / engine, quiet=True, duration=0.02, engine=engine)
        s = result.summary
        statuses = list(read_mcap(result.path)["solver_status"])
        flagged = sum(1 for x in statuses if str(x).startswith("fallback"))
        assert len(statuses) == s["control_steps"] + 1 == 21
        assert s["infeasible_tension_steps"] == 20 and s["infeasible_final_record"] is True
        assert flagged == s["infeasible_tension_steps"] + s["infeasible_final_record"], engine
        # the log's own account, written at its end
        counts = read_mcap(result.path).metadata_records["cablesim_run"]
        assert counts == {
            "status": "completed",
            "control_steps": "20",
            "infeasible_tension_steps": "20",
            "infeasible_final_record": "true",
        }
    proc = cli("run", str(scenario), "--out", str(tmp_path / "cli"), "--duration", "0.02")
    assert proc.returncode == 0, proc.stderr
    assert table_value(proc.stdout, "infeasible-tension steps") == (
        "20 (the log flags 21: also the final record)"
    )
    # a run whose last command is feasible says nothing more
    ok = cli(
        "run",
        str(SCENARIOS / "trevisani2006_step.toml"),
        "--out",
        str(tmp_path),
        "--duration",
        "0.01",
    )
    assert table_value(ok.stdout, "infeasible-tension steps") == "0"


@pytest.mark.slow  # 8 s (full suite, 2 workers)
def test_tension_within_the_solver_tolerance_is_shown_as_zero(tmp_path: Path) -> None:
    """Rigid pulleys at t_min = 0 report -1.8e-13 N from rounding; the table showed it as is."""
    from cablesim.runner import TENSION_ZERO_TOL, run_scenario

    result = run_scenario(
        SCENARIOS / "trevisani2006_step.toml", tmp_path / "api", quiet=True, duration=0.05
    )
    raw = result.summary["min_tension_n"]
    assert raw != 0.0 and abs(raw) <= TENSION_ZERO_TOL  # the rounding is there in the numbers
    proc = cli(
        "run",
        str(SCENARIOS / "trevisani2006_step.toml"),
        "--out",
        str(tmp_path),
        "--duration",
        "0.05",
    )
    assert proc.returncode == 0, proc.stderr
    assert table_value(proc.stdout, "min tension [N]") == "0"
    assert float(table_value(proc.stdout, "max tension [N]")) > 1.0


# ------------------------------------------------------------------------------ render
@pytest.fixture(scope="module")
def lspb_log(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("lspb")
    proc = cli(
        "run",
        str(SCENARIOS / "kntu_lspb_qp.toml"),
        "--out",
        str(out),
        "--duration",
        "0.3",
        "--quiet",
    )
    assert proc.returncode == 0, proc.stderr
    return out / "kntu_lspb_qp.mcap"


def test_render_creates_the_output_folder(lspb_log: Path, tmp_path: Path) -> None:
    """``render LOG -o missing_dir/x.mp4`` used to fail naming the input file."""
    out = tmp_path / "missing_dir" / "x.mp4"
    proc = cli("render", str(lspb_log), "-o", str(out), "--width", "64", "--height", "48")
    assert proc.returncode == 0, proc.stderr
    assert out.is_file() and out.stat().st_size > 0
    blocker = tmp_path / "a_file"
    blocker.write_text("not a folder")
    bad = blocker / "x.mp4"
    proc = cli("render", str(lspb_log), "-o", str(bad), "--width", "64", "--height", "48")
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert proc.stderr.startswith(f"{bad}: cannot create the output folder {blocker}")


def test_video_colours_span_what_the_cables_carry(lspb_log: Path) -> None:
    """The LSPB move's cables carry 40-60 N inside bounds of 10-1000 N: coloured over the
    bounds every cable came out the same blue."""
    from cablesim.recording import read_mcap
    from cablesim.rendering.colors import tension_rgba
    from cablesim.rendering.frame import colour_bar_label
    from cablesim.rendering.replay import LogReplay
    from cablesim.rendering.video import video_tension_range

    tensions = read_mcap(lspb_log)["tension"]
    colours, marked = video_tension_range(LogReplay(lspb_log))
    assert colours == (float(tensions.min()), float(tensions.max()))
    assert marked == (10.0, 1000.0)  # the scenario's [controller.tension] bounds
    assert "bounds 10 - 1000 N" in colour_bar_label(*colours, marked)
    last = tensions[-1]
    spread = np.ptp(tension_rgba(last, *colours)[0][:, :3], axis=0).max()
    spread_over_bounds = np.ptp(tension_rgba(last, *marked)[0][:, :3], axis=0).max()
    assert spread > 0.2 > 0.05 > spread_over_bounds  # distinct colours now, one blue before
    # an explicit range is the user's
    assert video_tension_range(LogReplay(lspb_log), (0.0, 100.0)) == ((0.0, 100.0), (10.0, 1000.0))


# -------------------------------------------------------------------------- environments
def test_spatial_environment_observes_orientations() -> None:
    """The spatial robot's environments observed position and velocity only."""
    from cablesim.envs.tasks import make_environment
    from cablesim.robot import Robot
    from cablesim.trajectories import LSPB

    robot = Robot.load("kntu_cdrpm", {"cable_inertia": False})
    half = math.radians(10.0) / 2.0
    end_q = np.array([math.cos(half), 0.0, math.sin(half), 0.0])  # 10 degrees about y
    start = robot.platform_position()
    trajectory = LSPB(
        start, start, 0.05, blend_time=0.02, start_orientation=[1, 0, 0, 0], end_orientation=end_q
    )
    env = make_environment(robot, trajectory, time_limit=0.2, control_timestep=0.01)
    step = env.reset()
    assert set(env.observation_spec()) >= {"orientation", "reference_orientation"}
    np.testing.assert_array_equal(step.observation["reference_orientation"], [1.0, 0.0, 0.0, 0.0])
    np.testing.assert_array_equal(step.observation["orientation"], [1.0, 0.0, 0.0, 0.0])
    hold = np.full(robot.n_cables, 100.0)
    for _ in range(10):
        step = env.step(hold)
    # past the move: the reference is the end orientation (w >= 0 of the pair q, -q)
    np.testing.assert_allclose(step.observation["reference_orientation"], end_q, atol=1e-12)
    physics = env.physics
    # a platform turned by q with w < 0 is observed as -q
    q = np.array([-0.8, 0.0, 0.6, 0.0])
    with physics.reset_context():
        physics.named.data.qpos["platform_free"][3:7] = q
    observed = env.task.get_observation(physics)["orientation"]
    np.testing.assert_allclose(observed, -q, atol=1e-12)


# -------------------------------------------------------------------------------- sweep
def test_settling_metrics_of_a_first_order_decay() -> None:
    """|e(t)| = 0.1 exp(-t / 0.05) after a step of 0.1 m at t = 0.2 s: within 2 % of the step
    from t - 0.2 = 0.05 ln 50 = 0.1956 s on."""
    from cablesim.sweep.results import SETTLING_FRACTION, settling_metrics

    dt = 1e-3
    t = np.arange(0.0, 1.0 + dt / 2, dt)
    reference = np.zeros((t.size, 3))
    reference[t >= 0.2, 0] = 0.1
    error = np.where(t >= 0.2, 0.1 * np.exp(-(t - 0.2) / 0.05), 0.0)
    position = reference.copy()
    position[:, 0] -= error
    m = settling_metrics(t, position, reference)
    expected = 0.05 * math.log(1.0 / SETTLING_FRACTION)
    assert m["settling_time_s"] == pytest.approx(expected, abs=dt)
    assert m["final_position_error_m"] == pytest.approx(0.1 * math.exp(-0.8 / 0.05), rel=1e-9)
    # still outside at the end: never settled; a reference that never moves: no settling time
    assert settling_metrics(t[:300], position[:300], reference[:300])["settling_time_s"] == math.inf
    held = settling_metrics(t, position * 0.0, reference * 0.0)
    assert held == {"final_position_error_m": 0.0, "settling_time_s": None}


@pytest.mark.slow  # a sweep process that compiles its case's loop (~110 s in CI, cold cache)
def test_sweep_of_a_step_reports_errors_after_the_reference_settles(tmp_path: Path) -> None:
    """Every case's ``max_position_error_m`` of a step is the step itself (0.1414 m): the table
    now also has the final error and the settling time, against the closed loop's own."""
    sweep = tmp_path / "step.toml"
    sweep.write_text(
        f'base = "{SCENARIOS / "trevisani2006_step.toml"}"\n\n[grid]\n'
        '"robot.overrides.payload_mass" = [20.0]\n\n'
        '[run]\nduration = 1.0\nout = "out"\nworkers = 1\n'
    )
    proc = cli("sweep", str(sweep), "--quiet", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    import csv

    with (tmp_path / "out" / "results.csv").open() as f:
        (row,) = list(csv.DictReader(f))
    assert float(row["max_position_error_m"]) == pytest.approx(0.1 * math.sqrt(2.0), rel=1e-12)
    assert float(row["final_position_error_m"]) < FINAL_ERROR_TOL
    assert float(row["settling_time_s"]) == pytest.approx(STEP_SETTLING, abs=SETTLING_TOL)
    assert row["max_orientation_error_rad"] == ""  # cddr_scara cannot rotate
    assert re.fullmatch(r"cases/.+\.mcap", row["mcap"])
