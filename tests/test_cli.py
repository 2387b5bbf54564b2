"""The ``cablesim`` command line and the scenario runner, end to end on the real CLI.

Logs are read back with mcap's own reader and the standard library's json, not with cablesim's
reader. The KNTU runs are checked against an independent reference: by symmetry the platform of
paper 002's open-loop tests moves along z only, so its motion is the one-degree-of-freedom
Lagrangian of the platform plus eight rods (kinetic energy ½ (M + Σ ρ L_i/3) ż², paper 002
eq. 22 over the whole rod), integrated here with scipy at tight tolerances.
"""

from __future__ import annotations

import json
import math
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from mcap.reader import make_reader
from scipy.integrate import solve_ivp

REPO = Path(__file__).resolve().parents[1]
SCENARIOS = REPO / "scenarios"
CABLESIM = [sys.executable, "-m", "cablesim.cli"]
STATE = "/cablesim/state"
ANALYTIC = "/cablesim/analytic/state"

# `cablesim --help` must answer within this [s] (the command line's own budget), best of 3 runs
HELP_BUDGET = 0.3
# The rod model holds the cable masses and their velocity forces over each 1 ms step (first order
# in their change, cablesim/cable_inertia.py); measured ≤ 1e-9 m over a 0.2 s fall and ≤ 1e-7 m
# over 1 s of oscillation against the reference below. RK4's own error is ~1e-12 m here.
ROD_MODEL_TOL = 1e-6  # [m]
# All-100 N tensions on the centred platform cancel up to rounding (~1e-13 N on 5 kg): the
# platform drifts by ~1e-16 m in 0.2 s. 1e-12 m is far below any real imbalance.
STATIC_TOL = 1e-12  # [m]
# Integration tolerances of the reference ODE (DOP853): global error ~1e-12 m over 0.2 s.
REF_RTOL, REF_ATOL = 1e-12, 1e-14
# A killed run is given this long to start and write its first records: in a fresh checkout its
# first run compiles the loop's kernels before the log opens (~1-3 min on a loaded 2-core machine,
# the slow tests running first, before any other test has compiled them), as in test_live.py
START_WAIT = 400.0  # [s]

CONTRACT_FIELDS = {
    "t",
    "position",
    "orientation",
    "linear_velocity",
    "angular_velocity",
    "reference_position",
    "reference_orientation",
    "cable_length",
    "cable_rest_length",
    "tension",
    "tension_command",
    "solver_status",
    "task_position",
    "task_reference",
}
METADATA_KEYS = {
    "robot",
    "timestep",
    "integrator",
    "control_period",
    "control_loop",
    "cablesim_version",
    "mujoco_version",
    "numpy_version",
    "scipy_version",
    "qpsolvers_version",
    "daqp_version",
}


def cli(*args: str, timeout: float = 120.0) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [*CABLESIM, *args], capture_output=True, text=True, timeout=timeout, cwd=REPO
    )


def read_log(path: Path) -> dict[str, Any]:
    """Messages per topic (decoded with json), attachments, metadata, summary of an MCAP file."""
    with path.open("rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        messages: dict[str, list[tuple[int, bytes]]] = {}
        for _, channel, message in reader.iter_messages():
            messages.setdefault(channel.topic, []).append((message.log_time, message.data))
        attachments = {a.name: (a.media_type, a.data) for a in reader.iter_attachments()}
        metadata = {m.name: dict(m.metadata) for m in reader.iter_metadata()}
    return {
        "summary": summary,
        "raw": messages,
        "records": {k: [json.loads(d) for _, d in v] for k, v in messages.items()},
        "log_time": {k: [t for t, _ in v] for k, v in messages.items()},
        "attachments": attachments,
        "metadata": metadata,
        "schemas": {s.name for s in summary.schemas.values()} if summary else set(),
    }


def vertical_reference(model: Any, tension: float, t: np.ndarray) -> np.ndarray:
    """z(t) [m] of the KNTU platform released at rest at the origin with every tension = tension.

    m(z) z̈ + ½ m'(z) ż² = Σ T (A_i − B_i(z))_z / L_i − M g,  m(z) = M + Σ ρ L_i / 3
    (Lagrange's equation of the kinetic energy ½ m(z) ż²; the cables' weight is neglected, as in
    paper 002). Geometry, masses and ρ come from the MJCF as run.
    """
    A = np.array([model.site(f"anchor_{i}").pos for i in range(1, 9)])
    B = np.array([model.site(f"attachment_{i}").pos for i in range(1, 9)])
    M = float(model.body("platform").mass[0])
    g = -float(model.opt.gravity[2])
    rho = float(model.numeric("cablesim_cable_density").data[0])

    def rhs(_: float, y: np.ndarray) -> list[float]:
        z, v = y
        d = A - (B + np.array([0.0, 0.0, z]))
        L = np.linalg.norm(d, axis=1)
        force = float(np.sum(tension * d[:, 2] / L)) - M * g
        mass = M + float(np.sum(rho * L / 3))
        dmass = float(np.sum(rho * (-d[:, 2] / L) / 3))
        return [v, (force - 0.5 * dmass * v * v) / mass]

    sol = solve_ivp(
        rhs,
        (0.0, float(t[-1])),
        [0.0, 0.0],
        t_eval=t,
        method="DOP853",
        rtol=REF_RTOL,
        atol=REF_ATOL,
    )
    assert sol.success
    return np.asarray(sol.y[0])


def write(tmp_path: Path, text: str, name: str = "s.toml") -> Path:
    path = tmp_path / name
    path.write_text(textwrap.dedent(text), encoding="utf-8")
    return path


# -------------------------------------------------------------------------------- the basics
def test_help_is_fast_and_imports_nothing_heavy() -> None:
    best = math.inf
    for _ in range(3):
        start = time.perf_counter()
        done = subprocess.run(
            [str(Path(sys.executable).parent / "cablesim"), "--help"],
            capture_output=True,
            text=True,
            timeout=30,
        )
        best = min(best, time.perf_counter() - start)
        assert done.returncode == 0 and "run" in done.stdout and "robots" in done.stdout
    assert best < HELP_BUDGET, f"cablesim --help took {best:.3f} s"
    probe = subprocess.run(
        [
            sys.executable,
            "-c",
            "import sys, cablesim.cli as c; c.build_parser([]); heavy = ('mujoco', 'numpy', "
            "'scipy', 'pydantic'); print(sorted(m for m in heavy if m in sys.modules))",
        ],
        capture_output=True,
        text=True,
        timeout=30,
    )
    assert probe.stdout.strip() == "[]"


#: the probe's BLAS work: two OpenBLAS libraries (numpy's, scipy's) each start their worker
#: threads at load unless told one thread; a matrix this size makes both run a level-3 call
_BLAS_PROBE = (
    "import os, gc, cablesim.cli as c; c._process_defaults(); import numpy as np, scipy.linalg; "
    "a = np.ones((300, 300)); a @ a; scipy.linalg.solve(a + 300 * np.eye(300), a[0]); "
    "print(len(os.listdir('/proc/self/task')), gc.get_threshold()[0], "
    "os.environ.get('OPENBLAS_NUM_THREADS'))"
)


@pytest.mark.skipif(not Path("/proc/self/task").is_dir(), reason="needs Linux's /proc")
def test_command_runs_one_blas_thread_unless_told_otherwise() -> None:
    import os

    from cablesim.cli import GC_THRESHOLD_0
    from cablesim.threads import THREAD_VARIABLES

    env = {k: v for k, v in os.environ.items() if k not in THREAD_VARIABLES}
    done = subprocess.run(
        [sys.executable, "-c", _BLAS_PROBE], capture_output=True, text=True, env=env, timeout=60
    )
    # one thread: no idle BLAS worker spinning beside the control loop
    assert done.stdout.split() == ["1", str(GC_THRESHOLD_0), "1"], done.stderr
    done = subprocess.run(
        [sys.executable, "-c", _BLAS_PROBE],
        capture_output=True,
        text=True,
        env={**env, "OPENBLAS_NUM_THREADS": "3"},
        timeout=60,
    )
    assert done.stdout.split()[2] == "3", done.stderr  # the user's setting wins


def test_robots_lists_the_shipped_robots() -> None:
    done = cli("robots")
    assert done.returncode == 0
    assert {"kntu_cdrpm", "planar_elastic"} <= set(done.stdout.split())


# ----------------------------------------------------------------------------- bad input: 2
BAD = {
    "unknown_key": (
        "[physics]\ntimestep = 0.001\n",
        "[physics]\ntimestepp = 0.001\n",
        "physics.timestepp: unknown field; expected one of: timestep, integrator",
    ),
    "wrong_type": (
        "duration = 0.2\n",
        'duration = "0.2"\n',
        "duration: Input should be a valid number, got '0.2'",
    ),
    "missing_field": ("duration = 0.2\n", "\n", "duration: missing required field"),
    "negative_mass": (
        "[physics]\n",
        "[robot.overrides]\npayload_mass = -5.0\n[physics]\n",
        "robot.overrides.payload_mass: Input should be greater than 0, got -5.0",
    ),
    "zero_timestep": (
        "timestep = 0.001\n",
        "timestep = 0.0\n",
        "physics.timestep: Input should be greater than 0, got 0.0",
    ),
    "negative_timestep": (
        "timestep = 0.001\n",
        "timestep = -0.001\n",
        "physics.timestep: Input should be greater than 0, got -0.001",
    ),
    "duration_not_multiple": (
        "duration = 0.2\n",
        "duration = 0.2005\n",
        "duration: 0.2005 s must be a positive integer multiple of the "
        "control period 0.001 s (within 1e-09 relative)",
    ),
    "unknown_robot": (
        'name = "kntu_cdrpm"\n',
        'name = "kntu"\n',
        "robot.name: unknown robot 'kntu'",
    ),
    "invalid_toml": ("[controller]\n", "[controller\n", "invalid TOML: "),
}
GOOD = """\
duration = 0.2
[robot]
name = "kntu_cdrpm"
[physics]
timestep = 0.001
[controller]
type = "open_loop"
command = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
"""


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_input_exits_2_with_file_line_path_reason(tmp_path: Path, case: str) -> None:
    old, new, reason = BAD[case]
    assert old in GOOD
    text = GOOD.replace(old, new, 1)
    path = write(tmp_path, text)
    done = cli("run", str(path), "--out", str(tmp_path / "out"))
    assert done.returncode == 2, done.stderr
    assert "Traceback" not in done.stderr
    lines = done.stderr.splitlines()
    assert len(lines) == 1, lines
    # the line that differs from the valid file is the one reported (line 1 for a missing field)
    changed = next(
        (
            k
            for k, (a, b) in enumerate(zip(GOOD.splitlines(), text.splitlines(), strict=False), 1)
            if a != b
        ),
        1,
    )
    if case == "negative_mass":
        changed += 1  # the offending key is the line after the inserted table header
    if case == "missing_field":
        changed = 1
    assert lines[0].startswith(f"{path}:{changed}: {reason}"), lines[0]
    assert not (tmp_path / "out").exists()  # nothing ran


def test_unreadable_file_and_bad_duration_flag(tmp_path: Path) -> None:
    done = cli("run", str(tmp_path / "absent.toml"))
    assert done.returncode == 2
    assert done.stderr.startswith(f"{tmp_path / 'absent.toml'}:1: cannot read the file")
    path = write(tmp_path, GOOD)
    done = cli("run", str(path), "--duration", "0.0005", "--out", str(tmp_path / "out"))
    assert done.returncode == 2 and "multiple of the control period" in done.stderr
    done = cli("run", str(path), "--duration", "soon")
    assert done.returncode == 2 and "invalid float value" in done.stderr


def test_unwritable_output_directory_fails_before_the_run(tmp_path: Path) -> None:
    # running as root ignores permission bits, so block the folder with a file in its path
    blocker = tmp_path / "blocker"
    blocker.write_text("not a folder")
    path = write(tmp_path, GOOD)
    start = time.perf_counter()
    done = cli("run", str(path), "--out", str(blocker / "out"))
    assert done.returncode == 2
    lines = done.stderr.splitlines()
    assert len(lines) == 1 and "cannot create the output directory" in lines[0]
    assert "Traceback" not in done.stderr
    assert time.perf_counter() - start < 30  # answered before any stepping


# ------------------------------------------------------------------------------ runs: 0 / 1
@pytest.mark.parametrize(
    ("name", "tension", "gravity"),
    [
        ("kntu_freefall", 0.0, True),
        ("kntu_static100", 100.0, False),
        ("kntu_oscillation100", 100.0, True),
    ],
)
def test_kntu_scenarios_write_the_contract(
    tmp_path: Path, name: str, tension: float, gravity: bool
) -> None:
    import mujoco

    scenario = SCENARIOS / f"{name}.toml"
    done = cli("run", str(scenario), "--out", str(tmp_path), "--duration", "0.2", "--quiet")
    assert done.returncode == 0, done.stderr
    assert done.stdout == ""  # --quiet
    log = read_log(tmp_path / f"{name}.mcap")
    assert log["summary"] is not None  # finalised: indexed, with a summary section
    assert "cablesim.RobotRecord" in log["schemas"]
    records = log["records"][STATE]
    # static100 runs a 2 ms period logged at 100 Hz: 20 records + the final state
    expected = 21 if name == "kntu_static100" else 201
    assert len(records) == expected
    t = np.array([r["t"] for r in records])
    assert t[0] == 0.0 and t[-1] == pytest.approx(0.2, abs=1e-12)
    assert log["log_time"][STATE] == [round(x * 1e9) for x in t]
    for record in records:
        assert CONTRACT_FIELDS <= set(record)
        assert len(record["cable_length"]) == 8 and len(record["tension"]) == 8
        assert "motor_torque" not in record  # force-controlled cables have no motor
        assert record["solver_status"] == "open_loop"
        assert record["tension"] == [tension] * 8
        assert record["tension_command"] == [tension] * 8
        assert record["reference_position"] == [0.0, 0.0, 0.0]
        assert record["reference_orientation"] == [1.0, 0.0, 0.0, 0.0]

    meta = log["metadata"]["cablesim"]
    assert METADATA_KEYS <= set(meta)
    assert meta["robot"] == "kntu_cdrpm" and meta["integrator"] == "rk4"
    assert float(meta["timestep"]) == 0.001
    media, text = log["attachments"]["scenario.toml"]
    assert media == "application/toml" and text == scenario.read_bytes()
    media, xml = log["attachments"]["model.xml"]
    assert media == "application/xml"
    model = mujoco.MjModel.from_xml_string(xml.decode())
    assert model.nu == 8 and model.ntendon == 8
    assert bool(np.any(model.opt.gravity)) == gravity

    p = np.array([r["position"] for r in records])
    assert np.max(np.abs(p[:, :2])) < STATIC_TOL  # symmetric: no sideways motion
    if name == "kntu_static100":
        assert np.max(np.abs(p)) < STATIC_TOL
        return
    z_ref = vertical_reference(model, tension, t)
    assert np.max(np.abs(p[:, 2] - z_ref)) < ROD_MODEL_TOL
    if name == "kntu_freefall":
        # slower than g: the cables' inertia holds the platform back
        free = -0.5 * 9.81 * t**2
        assert np.all(p[1:, 2] > free[1:]) and p[-1, 2] < 0.95 * free[-1]


def test_runs_are_deterministic(tmp_path: Path) -> None:
    scenario = SCENARIOS / "kntu_freefall.toml"
    payloads = []
    for run in ("a", "b"):
        done = cli(
            "run", str(scenario), "--out", str(tmp_path / run), "--duration", "0.05", "--quiet"
        )
        assert done.returncode == 0, done.stderr
        payloads.append(
            [d for _, d in read_log(tmp_path / run / "kntu_freefall.mcap")["raw"][STATE]]
        )
    assert len(payloads[0]) == 51
    assert payloads[0] == payloads[1]


@pytest.mark.slow  # the first of the two compiles the scenario's loop on a cold cache (~70 s in CI)
@pytest.mark.parametrize(("signum", "code"), [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_signal_mid_run_finalises_the_log(tmp_path: Path, signum: int, code: int) -> None:
    scenario = SCENARIOS / "kntu_oscillation100.toml"
    out = tmp_path / "kntu_oscillation100.mcap"
    # 100 s of simulated time: far longer than the test waits
    process = subprocess.Popen(
        [*CABLESIM, "run", str(scenario), "--out", str(tmp_path), "--duration", "100"],
        cwd=REPO,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        deadline = time.monotonic() + START_WAIT
        while not out.exists() and time.monotonic() < deadline:
            time.sleep(0.05)
        assert out.exists(), "the run did not start"
        time.sleep(0.5)  # inside the control loop
        process.send_signal(signum)
        stdout, stderr = process.communicate(timeout=60)
    finally:
        if process.poll() is None:
            process.kill()
            process.wait()
    assert process.returncode == code, stderr
    assert "interrupted" in stdout
    assert signal.Signals(signum).name in stderr
    log = read_log(out)
    assert log["summary"] is not None
    records = log["records"][STATE]
    assert 0 < len(records) < 100_001
    t = [r["t"] for r in records]
    assert t == sorted(t) and t[-1] < 100.0
    assert "scenario.toml" in log["attachments"]


def test_divergence_stops_cleanly(tmp_path: Path) -> None:
    # a command MuJoCo refuses (above its 1e10 limit on ctrl): it would zero it silently
    text = (
        GOOD.replace("duration = 0.2", "duration = 0.05").replace(
            "command = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]",
            "schedule = [{t = 0.0, command = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]},\n"
            "  {t = 0.01, command = [1e300, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]}]",
        )
        + "[robot.overrides]\ntension_max = 1e300\n"
    )
    path = write(tmp_path, text, "diverge.toml")
    done = cli("run", str(path), "--out", str(tmp_path), "--quiet")
    assert done.returncode == 1
    assert "Traceback" not in done.stderr
    assert "diverged" in done.stderr and "step 10" in done.stderr and "badctrl" in done.stderr
    log = read_log(tmp_path / "diverge.mcap")
    assert log["summary"] is not None
    records = log["records"][STATE]
    assert len(records) == 11 and records[-1]["t"] == pytest.approx(0.01)


def test_compare_logs_the_analytic_plant(tmp_path: Path) -> None:
    scenario = SCENARIOS / "kntu_static100.toml"
    done = cli("run", str(scenario), "--out", str(tmp_path), "--duration", "0.02", "--compare")
    assert done.returncode == 0, done.stderr + done.stdout
    assert "analytic deviation: position" in done.stdout
    log = read_log(tmp_path / "kntu_static100.mcap")
    mujoco_records, analytic = log["records"][STATE], log["records"][ANALYTIC]
    assert [r["t"] for r in analytic] == [r["t"] for r in mujoco_records]
    for a, b in zip(mujoco_records, analytic, strict=True):
        # at rest under balanced forces both plants stay at the origin
        assert np.max(np.abs(np.subtract(a["position"], b["position"]))) < STATIC_TOL


@pytest.mark.slow  # compiles the loop of kntu_static100 on a cold kernel cache (~70 s in CI)
def test_python_api_summary(tmp_path: Path) -> None:
    from cablesim.runner import run_scenario

    result = run_scenario(SCENARIOS / "kntu_static100.toml", tmp_path, quiet=True, duration=0.02)
    assert (result.status, result.exit_code) == ("completed", 0)
    s = result.summary
    assert (s["control_steps"], s["physics_steps"]) == (10, 20)
    assert s["simulated_time_s"] == pytest.approx(0.02)
    assert s["min_tension_n"] == s["max_tension_n"] == 100.0
    assert s["max_motor_torque_nm"] is None and s["infeasible_tension_steps"] == 0
    assert s["max_position_error_m"] < STATIC_TOL and s["max_orientation_error_rad"] < 1e-12
    assert s["mujoco_warnings"] == {} and s["records"] == 3  # t = 0, 0.01 s and the final state
    assert s["real_time_factor"] > 0 and result.path == tmp_path / "kntu_static100.mcap"


# ---------------------------------------------------------------------------- info, recover
def test_info_and_recover(tmp_path: Path) -> None:
    scenario = SCENARIOS / "kntu_freefall.toml"
    assert (
        cli("run", str(scenario), "--out", str(tmp_path), "--duration", "0.2", "--quiet").returncode
        == 0
    )
    log = tmp_path / "kntu_freefall.mcap"
    done = cli("info", str(log))
    assert done.returncode == 0 and STATE in done.stdout and "201" in done.stdout

    cut = tmp_path / "cut.mcap"
    data = log.read_bytes()
    cut.write_bytes(data[: int(len(data) * 0.9)])  # a killed writer: no summary, no footer
    fixed = tmp_path / "fixed.mcap"
    done = cli("recover", str(cut), "-o", str(fixed))
    assert done.returncode == 0, done.stderr
    recovered = read_log(fixed)
    assert recovered["summary"] is not None
    assert "model.xml" in recovered["attachments"]

    junk = tmp_path / "junk.mcap"
    junk.write_text("not mcap")
    for command in ("info", "recover"):
        done = cli(command, str(junk))
        assert done.returncode == 2 and "Traceback" not in done.stderr


def test_unknown_command_is_a_usage_error() -> None:
    done = cli("fly")
    assert done.returncode == 2 and "invalid choice" in done.stderr


def test_optional_commands_plug_in(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from cablesim import cli as cli_module

    (tmp_path / "bench_commands.py").write_text(
        textwrap.dedent(
            """\
            def add_cli_arguments(parser):
                parser.add_argument("--repeat", type=int, default=1)

            def cli_main(args):
                print("bench", args.repeat)
                return 7
            """
        )
    )
    (tmp_path / "no_entry.py").write_text("VALUE = 1\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    modules = {"bench": "bench_commands", "sweep": "no_entry"}
    monkeypatch.setattr(cli_module, "_module_for", modules.get)
    help_text = cli_module.build_parser(["--help"]).format_help()
    assert "bench" in help_text and "sweep" in help_text and "workspace" not in help_text
    assert cli_module.main(["bench", "--repeat", "3"]) == 7
    assert cli_module.main(["sweep"]) == 2  # present but without an entry point


def test_run_with_video_writes_a_decodable_mp4(tmp_path: Path) -> None:
    """`cablesim run --video`: the video is rendered live from the simulation (EGL), frame count =
    duration x fps."""
    import av

    scenario = SCENARIOS / "trevisani2006_line.toml"
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "cablesim.cli",
            "run",
            str(scenario),
            "--out",
            str(tmp_path),
            "--quiet",
            "--duration",
            "0.5",
            "--video",
        ],
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    video = tmp_path / "trevisani2006_line.mp4"
    with av.open(str(video)) as container:
        stream = container.streams.video[0]
        fps = float(stream.average_rate)
        frames = sum(1 for _ in container.decode(stream))
    assert frames == round(0.5 * fps)


def test_log_carries_a_foxglove_scene(tmp_path: Path) -> None:
    """/cablesim/scene: foxglove.SceneUpdate messages at 30 Hz that validate against the schema
    stored in the file, with one cable entity per cable."""
    from mcap.reader import make_reader

    from cablesim.recording.foxglove import SCENE_TOPIC, validate

    scenario = SCENARIOS / "kntu_oscillation100.toml"
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "cablesim.cli",
            "run",
            str(scenario),
            "--out",
            str(tmp_path),
            "--quiet",
            "--duration",
            "0.5",
        ],
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    with open(tmp_path / "kntu_oscillation100.mcap", "rb") as stream:
        messages = [
            (schema, message)
            for schema, channel, message in make_reader(stream).iter_messages()
            if channel.topic == SCENE_TOPIC
        ]
    # 0.5 s at 30 Hz: slots k/30 s for k = 0..15 (the log ends with the state at t = 0.5 s)
    assert len(messages) == 16
    schema = json.loads(messages[0][0].data)
    for _, message in messages:
        scene = json.loads(message.data)
        assert validate(scene, schema) == []
        cables = [e for e in scene["entities"] if e["id"].startswith("cable_")]
        assert len(cables) == 8
