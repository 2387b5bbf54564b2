"""Parameter sweeps (``cablesim sweep``): local pool, Dask cluster, resume, failures, bad files.

References are independent of the sweep code: each case's metrics are recomputed from its MCAP
log (read with mcap's own reader and the standard library's json), a case is compared with the
same scenario written by hand and run alone through ``run_scenario``, and error lines are checked
against the line where the test's own text writes the offending value.
"""

from __future__ import annotations

import csv
import json
import math
import re
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from mcap.reader import make_reader

from cablesim.cli import main as cli_main_of
from cablesim.runner import run_scenario
from cablesim.scenario import ScenarioError
from cablesim.sweep import SweepError, build_cases, load_sweep, parse_sweep, run_sweep
from cablesim.sweep.results import METRIC_COLUMNS, settling_metrics
from cablesim.sweep.toml_text import dumps

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

REPO = Path(__file__).resolve().parents[1]
STEP = REPO / "scenarios" / "trevisani2006_step.toml"
KHOSRAVI = REPO / "scenarios" / "khosravi2011_setpoint.toml"
CABLESIM = [sys.executable, "-m", "cablesim.cli"]
STATE = "/cablesim/state"

# simulated time of every test case [s]: 200 control periods of the step scenario (~0.2 s wall)
DURATION = 0.2
KP = [289.0, 400.0]  # [1/s^2]: the paper's gain and a stiffer one
PAYLOAD = [10.0, 20.0]  # [kg]
# Same binary, same inputs: MuJoCo, the controllers and the LP are deterministic, and orjson
# writes the shortest repr that reads back to the same double. So the metrics of a case must agree
# exactly between backends and with its own log; any difference is a real one.
EXACT = 0.0
# math.dist and numpy's norm may round the last bit of a distance differently
ROUNDING = 1e-15
# Columns that measure the machine, not the simulation
TIME_COLUMNS = {"wall_time_s", "case_time_s", "case_cpu_s"}
# Random sampling check: the mean of 4000 draws lies within 5 standard errors of the
# distribution's mean (chance of a false alarm ~6e-7 for an independent draw).
N_SAMPLES = 4000
SIGMAS = 5.0

GRID_SWEEP = f"""\
# two gains x two payloads of the Trevisani double step
base = "{STEP.as_posix()}"

[grid]
"controller.kp" = {KP}
"robot.overrides.payload_mass" = {PAYLOAD}

[run]
workers = 2
"""


# ------------------------------------------------------------------------------------ helpers
def read_csv(path: Path) -> list[dict[str, str]]:
    with path.open(newline="") as f:
        return list(csv.DictReader(f))


def state_payloads(path: Path) -> list[bytes]:
    with path.open("rb") as f:
        return [m.data for _, _, m in make_reader(f).iter_messages(topics=[STATE])]


def attachment(path: Path, name: str) -> bytes:
    with path.open("rb") as f:
        for a in make_reader(f).iter_attachments():
            if a.name == name:
                return bytes(a.data)
    raise AssertionError(f"{path} has no attachment {name}")


def line_of(text: str, marker: str) -> int:
    """1-based line of the only line of ``text`` containing ``marker``."""
    lines = [k + 1 for k, line in enumerate(text.splitlines()) if marker in line]
    assert len(lines) == 1, (marker, lines)
    return lines[0]


def hand_written_case(kp: float, payload: float) -> str:
    """The step scenario with ``kp`` and ``payload_mass`` edited in by hand."""
    text = STEP.read_text()
    assert "kp = 289.0" in text and "[robot.overrides]" not in text
    text = text.replace("kp = 289.0", f"kp = {kp!r}")
    return text.replace(
        'name = "cddr_scara"\n',
        f'name = "cddr_scara"\n\n[robot.overrides]\npayload_mass = {payload!r}\n',
    )


@pytest.fixture(scope="module")
def grid_run(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path, Any]:
    """The 2 x 2 grid through the real command line, on the local pool (2 workers)."""
    root = tmp_path_factory.mktemp("sweep")
    sweep = root / "grid.toml"
    sweep.write_text(GRID_SWEEP)
    out = root / "out"
    proc = subprocess.run(
        [*CABLESIM, "sweep", str(sweep), "--out", str(out), "--duration", str(DURATION)],
        capture_output=True,
        text=True,
        timeout=300,
        check=False,
    )
    return sweep, out, proc


# ------------------------------------------------------------------------------ local pool
def test_grid_on_local_pool(grid_run: tuple[Path, Path, Any]) -> None:
    sweep, out, proc = grid_run
    assert proc.returncode == 0, proc.stderr
    # the summary line gives the sweep's rate
    assert re.search(r"4 run now in [0-9.]+ s, [0-9.]+ cases/s", proc.stdout), proc.stdout
    rows = read_csv(out / "results.csv")
    assert len(rows) == 4
    # each case ran on its worker, which spent CPU time on it
    assert all(float(r["case_cpu_s"]) > 0 for r in rows)
    assert [
        (float(r["controller.kp"]), float(r["robot.overrides.payload_mass"])) for r in rows
    ] == [(kp, m) for kp in KP for m in PAYLOAD]
    assert [r["case_id"] for r in rows] == [
        c.case_id for c in build_cases(load_sweep(sweep), DURATION)
    ]
    for row in rows:
        assert row["status"] == "completed" and row["exit_code"] == "0", row
        log = out / row["mcap"]
        assert log == out / "cases" / f"{row['case_id']}.mcap"
        # the case ran what its row says: the scenario attached to its log
        scenario = tomllib.loads(attachment(log, "scenario.toml").decode())
        assert scenario["controller"]["kp"] == float(row["controller.kp"])
        assert scenario["robot"]["overrides"]["payload_mass"] == float(
            row["robot.overrides.payload_mass"]
        )
        assert scenario["duration"] == DURATION
        # the metrics, recomputed from the log: every control period's record but the final
        # state (the run's extrema are over the periods run, k = 0 .. n-1)
        records = [json.loads(p) for p in state_payloads(log)]
        assert len(records) == round(DURATION / 0.001) + 1
        periods = records[:-1]
        error = max(math.dist(r["position"], r["reference_position"]) for r in periods)
        tensions = [t for r in periods for t in r["tension"]]
        assert abs(float(row["max_position_error_m"]) - error) <= EXACT
        assert abs(float(row["min_tension_n"]) - min(tensions)) <= EXACT
        assert abs(float(row["max_tension_n"]) - max(tensions)) <= EXACT
        # how the tracking ended, accumulated as the case ran: the last record's error, and
        # the settling time over the whole log at once
        last = records[-1]
        final = math.dist(last["position"], last["reference_position"])
        assert abs(float(row["final_position_error_m"]) - final) <= ROUNDING
        t = [r["t"] for r in records]
        position = [r["position"] for r in records]
        reference = [r["reference_position"] for r in records]
        settling = settling_metrics(t, position, reference)["settling_time_s"]
        assert row["settling_time_s"] == ("" if settling is None else repr(settling))
        assert float(row["simulated_time_s"]) == pytest.approx(DURATION, rel=1e-12)
    # the payload and the gain reach the physics: the four cases' tension ranges all differ
    assert len({r["max_tension_n"] for r in rows}) == 4


def test_case_equals_the_scenario_run_alone(
    grid_run: tuple[Path, Path, Any], tmp_path: Path
) -> None:
    _, out, proc = grid_run
    assert proc.returncode == 0, proc.stderr
    row = next(
        r
        for r in read_csv(out / "results.csv")
        if float(r["controller.kp"]) == KP[1]
        and float(r["robot.overrides.payload_mass"]) == PAYLOAD[1]
    )
    alone = tmp_path / "alone.toml"
    alone.write_text(hand_written_case(KP[1], PAYLOAD[1]))
    result = run_scenario(alone, tmp_path / "out", quiet=True, duration=DURATION)
    assert result.status == "completed"
    solo, swept = state_payloads(result.path), state_payloads(out / row["mcap"])
    assert len(solo) == len(swept) == round(DURATION / 0.001) + 1
    assert solo == swept  # byte for byte


# ------------------------------------------------------------------------------------ Dask
def test_dask_cluster_gives_the_same_results(
    grid_run: tuple[Path, Path, Any], tmp_path: Path
) -> None:
    distributed = pytest.importorskip("distributed")
    sweep, local_out, proc = grid_run
    assert proc.returncode == 0, proc.stderr
    # a real scheduler and two worker processes (spawned, as `dask worker` runs them: each
    # imports cablesim and loads the kernels itself), talking over TCP
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster:
        result = run_sweep(
            sweep,
            out_dir=tmp_path / "dask",
            scheduler=cluster.scheduler_address,
            duration=DURATION,
            quiet=True,
        )
    assert result.exit_code == 0 and result.ran == 4
    local = read_csv(local_out / "results.csv")
    remote = read_csv(tmp_path / "dask" / "results.csv")
    assert [r["case_id"] for r in remote] == [r["case_id"] for r in local]
    for a, b in zip(local, remote, strict=True):
        for column in [*METRIC_COLUMNS, "status", "exit_code", "mcap"]:
            if column not in TIME_COLUMNS:
                assert a[column] == b[column], (a["case_id"], column)
        # the logs came back from the workers intact
        assert state_payloads(local_out / a["mcap"]) == state_payloads(
            tmp_path / "dask" / b["mcap"]
        )


def test_unreachable_scheduler_is_bad_input(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    pytest.importorskip("distributed")
    sweep = tmp_path / "grid.toml"
    sweep.write_text(GRID_SWEEP)
    # port 9 (discard) on localhost: nothing listens there; give up after 1 s, not 10
    monkeypatch.setenv("CABLESIM_DASK_SCHEDULER", "tcp://127.0.0.1:9")
    monkeypatch.setattr("cablesim.sweep.execute._CONNECT_TIMEOUT", 1.0)
    code = cli_main_of(["sweep", str(sweep), "--out", str(tmp_path / "o"), "--quiet"])
    assert code == 2
    assert "cannot reach the Dask scheduler at tcp://127.0.0.1:9" in capsys.readouterr().err
    assert not (tmp_path / "o" / "results.csv").exists()  # nothing ran


# ---------------------------------------------------------------------------------- resume
def test_rerun_skips_finished_cases(grid_run: tuple[Path, Path, Any], tmp_path: Path) -> None:
    sweep, first, proc = grid_run
    assert proc.returncode == 0, proc.stderr
    out = tmp_path / "out"
    shutil.copytree(first, out)
    again = run_sweep(sweep, out_dir=out, duration=DURATION, quiet=True)
    assert (again.ran, again.skipped, again.exit_code) == (0, 4, 0)

    # an interrupted sweep: one log lost, one row never written, one case that errored
    rows = read_csv(out / "results.csv")
    (out / rows[0]["mcap"]).unlink()
    rows[2]["status"] = "error"
    kept = [rows[0], rows[2], rows[3]]
    with (out / "results.csv").open("w", newline="") as f:
        writer = csv.DictWriter(f, list(rows[0]), lineterminator="\n")
        writer.writeheader()
        writer.writerows(kept)
        f.write(rows[1]["case_id"] + ",1,289.0")  # a row cut short by the kill
    untouched = out / rows[3]["mcap"]
    stamp = untouched.stat().st_mtime_ns

    resumed = run_sweep(sweep, out_dir=out, duration=DURATION, quiet=True)
    assert (resumed.ran, resumed.skipped, resumed.exit_code) == (3, 1, 0)
    assert untouched.stat().st_mtime_ns == stamp
    final = read_csv(out / "results.csv")
    assert [r["case_id"] for r in final] == [r["case_id"] for r in rows]
    assert all(r["status"] == "completed" and (out / r["mcap"]).is_file() for r in final)
    # the rerun's numbers are the first run's
    for a, b in zip(read_csv(first / "results.csv"), final, strict=True):
        assert a["max_tension_n"] == b["max_tension_n"]


# -------------------------------------------------------------------------------- failures
def test_a_diverging_case_is_recorded(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    # paper 000's PD on the planar elastic robot: Kp = 1e9 N·m/rad with tensions allowed up to
    # 1e5 N drives the winch torques past MuJoCo's 1e10 control limit within the first period
    sweep = tmp_path / "gains.toml"
    sweep.write_text(
        f'base = "{KHOSRAVI.as_posix()}"\n\n[grid]\n"controller.kp" = [3000.0, 1e9]\n'
        '"controller.tension.t_max" = [1e5]\n'
    )
    monkeypatch.chdir(tmp_path)  # MuJoCo writes its MUJOCO_LOG.TXT into the workers' folder
    result = run_sweep(sweep, out_dir=tmp_path / "out", duration=0.05, workers=2, quiet=True)
    assert result.exit_code == 1
    ok, bad = read_csv(tmp_path / "out" / "results.csv")
    assert (ok["status"], ok["exit_code"]) == ("completed", "0")
    assert (bad["status"], bad["exit_code"]) == ("diverged", "1")
    assert "unstable" in bad["message"]
    # the diverged run still left its finalised log, up to the step that went wrong
    assert state_payloads(tmp_path / "out" / bad["mcap"])
    assert [r["case_id"] for r in result.failed] == [bad["case_id"]]


# ------------------------------------------------------------------------------- bad files
BASE = f'base = "{STEP.as_posix()}"\n'
BAD_FILES = {
    "unknown top-level key": (
        BASE + '[grid]\n"controller.kp" = [1.0]\n[runs]\nworkers = 2\n',
        "[runs]",
        "runs",
        "unknown field; expected one of: base, grid, random, run",
    ),
    "grid value not a list": (
        BASE + '[grid]\n"controller.kp" = 289.0\n',
        '"controller.kp"',
        'grid."controller.kp"',
        "expected a list of values",
    ),
    "empty grid list": (
        BASE + '[grid]\n"controller.kp" = []\n',
        '"controller.kp"',
        'grid."controller.kp"',
        "expected at least one value",
    ),
    "bad field path": (
        BASE + '[grid]\n"controller..kp" = [1.0]\n',
        "controller..kp",
        'grid."controller..kp"',
        "is not a field path",
    ),
    "unknown scenario field": (
        BASE + '[grid]\n"controller.kq" = [\n  1.0,\n  2.0,  # second\n]\n',
        "# second",
        'grid."controller.kq"[1]',
        "controller.kq: unknown field; expected one of: kp, kd, torque_limit",
    ),
    "misspelt table": (
        BASE + '[grid]\n"controler.kp" = [289.0]\n',
        "controler.kp",
        'grid."controler.kp"[0]',
        "controler: unknown field",
    ),
    "bad value": (
        BASE + '[grid]\n"controller.kp" = [\n  289.0,\n  -1.0,\n]\n',
        "-1.0",
        'grid."controller.kp"[1]',
        "controller.kp: Input should be greater than or equal to 0, got -1.0 (case 0001-",
    ),
    "override for another drive": (
        BASE + '[grid]\n"robot.overrides.cable_stiffness" = [1000.0]\n',
        "cable_stiffness",
        'grid."robot.overrides.cable_stiffness"[0]',
        "applies to elastic cables; this robot's are rigid_pulley",
    ),
    "no array in the base": (
        BASE + '[grid]\n"controller.schedule[0].t" = [0.0]\n',
        "schedule",
        'grid."controller.schedule[0].t"[0]',
        "the base scenario has no array controller.schedule",
    ),
    "duration off the period": (
        BASE + '[grid]\n"controller.kp" = [289.0]\n[run]\nduration = 0.0105\n',
        "duration = 0.0105",
        "run.duration",
        "must be a positive integer multiple of the control period",
    ),
    "reserved field": (
        BASE + '[grid]\n"recording.path" = ["a.mcap"]\n',
        "recording.path",
        'grid."recording.path"',
        "set by the sweep",
    ),
    "uniform bounds reversed": (
        BASE + '[random]\nsamples = 3\n"controller.kd" = { uniform = [40, 20] }\n',
        "uniform",
        'random."controller.kd".uniform',
        "expected lo < hi",
    ),
    "unknown distribution": (
        BASE + '[random]\nsamples = 3\n"controller.kd" = { normal = [30, 2] }\n',
        "normal",
        'random."controller.kd".normal',
        "unknown distribution; expected one of: uniform, loguniform, choice",
    ),
    "loguniform from zero": (
        BASE + '[random]\nsamples = 3\n"controller.kd" = { loguniform = [0, 2] }\n',
        "loguniform",
        'random."controller.kd".loguniform',
        "loguniform needs 0 < lo",
    ),
    "samples missing": (
        BASE + '[random]\n"controller.kd" = { choice = [30.0] }\n',
        "[random]",
        "random",
        "missing required field 'samples'",
    ),
    "base missing": (
        '[grid]\n"controller.kp" = [1.0]\n',
        None,
        "",
        "missing required field 'base'",
    ),
    "base not found": (
        'base = "no/such.toml"\n[grid]\n"controller.kp" = [1.0]\n',
        "no/such.toml",
        "base",
        "no scenario file",
    ),
    "nothing swept": (BASE, None, "", "nothing to sweep"),
    "invalid TOML": (BASE + "[grid\n", "[grid", "", "invalid TOML"),
}


@pytest.mark.parametrize("name", list(BAD_FILES))
def test_bad_sweep_files_name_file_and_line(name: str, tmp_path: Path) -> None:
    text, marker, path, reason = BAD_FILES[name]
    sweep = tmp_path / "bad.toml"
    sweep.write_text(text)
    with pytest.raises(SweepError) as info:
        build_cases(load_sweep(sweep))
    line = line_of(text, marker) if marker is not None else 1
    expected = f"{sweep}:{line}: {path + ': ' if path else ''}"
    assert any(str(i).startswith(expected) and reason in str(i) for i in info.value.issues), (
        expected,
        reason,
        str(info.value),
    )


def test_bad_base_scenario_is_reported_in_its_own_file(tmp_path: Path) -> None:
    base = tmp_path / "base.toml"
    base.write_text(STEP.read_text().replace("kd = 34.0", "kd = -34.0"))
    sweep = tmp_path / "s.toml"
    sweep.write_text('base = "base.toml"\n[grid]\n"controller.kp" = [289.0]\n')
    with pytest.raises(ScenarioError) as info:
        load_sweep(sweep)
    line = line_of(base.read_text(), "kd = -34.0")
    assert str(info.value).startswith(
        f"{base}:{line}: controller.kd: Input should be greater than or equal to 0"
    )


def test_bad_sweep_exits_2_on_the_command_line(tmp_path: Path) -> None:
    text, marker, path, _ = BAD_FILES["bad value"]
    assert marker is not None
    sweep = tmp_path / "bad.toml"
    sweep.write_text(text)
    proc = subprocess.run(
        [*CABLESIM, "sweep", str(sweep), "--out", str(tmp_path / "out")],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"{sweep}:{line_of(text, marker)}: {path}: ")
    assert not (tmp_path / "out").exists()  # nothing ran


# --------------------------------------------------------------------------- random, ids
def random_sweep(seed: int, samples: int = 3, extra: str = "") -> str:
    return BASE + textwrap.dedent(
        f"""\
        [grid]
        "robot.overrides.payload_mass" = [10.0, 20.0]
        [random]
        samples = {samples}
        seed = {seed}
        "controller.kd" = {{ uniform = [20.0, 40.0] }}
        "controller.kp" = {{ loguniform = [100.0, 1000.0] }}
        "controller.torque_limit" = {{ choice = [15.0, 20.0] }}
        {extra}"""
    )


def test_random_samples_follow_their_distributions() -> None:
    spec = parse_sweep(random_sweep(seed=7, samples=N_SAMPLES))
    assert spec.random is not None
    draws = {
        name: dist.sample(spec.random.seed, name, N_SAMPLES)
        for name, dist in spec.random.fields.items()
    }
    kd = draws["controller.kd"]
    log_kp = [math.log(x) for x in draws["controller.kp"]]
    limits = draws["controller.torque_limit"]
    assert all(20.0 <= x < 40.0 for x in kd)
    assert all(math.log(100.0) <= x < math.log(1000.0) for x in log_kp)
    for values, lo, hi in ((kd, 20.0, 40.0), (log_kp, math.log(100.0), math.log(1000.0))):
        mean = sum(values) / len(values)
        standard_error = (hi - lo) / math.sqrt(12.0 * len(values))
        assert abs(mean - (lo + hi) / 2) < SIGMAS * standard_error
    assert set(limits) == {15.0, 20.0}
    share = limits.count(20.0) / len(limits)
    assert abs(share - 0.5) < SIGMAS * math.sqrt(0.25 / len(limits))


def test_grid_times_samples_reach_the_case_scenarios() -> None:
    cases = build_cases(parse_sweep(random_sweep(seed=7, samples=3)), DURATION)
    assert len(cases) == 2 * 3
    # every grid point runs with the same samples, in the same order
    assert [c.values["controller.kd"] for c in cases[:3]] == [
        c.values["controller.kd"] for c in cases[3:]
    ]
    assert [c.values["robot.overrides.payload_mass"] for c in cases] == [10.0] * 3 + [20.0] * 3
    for case in cases:
        scenario = tomllib.loads(case.text)
        assert scenario["controller"]["kd"] == case.values["controller.kd"]
        assert scenario["controller"]["kp"] == case.values["controller.kp"]
        assert scenario["controller"]["torque_limit"] == case.values["controller.torque_limit"]
        assert (
            scenario["robot"]["overrides"]["payload_mass"]
            == case.values["robot.overrides.payload_mass"]
        )
        assert scenario["duration"] == DURATION
        assert scenario["recording"]["path"] == f"{case.case_id}.mcap"
        assert case.scenario.n_periods == round(DURATION / 0.001)


def test_case_ids_are_stable_and_follow_the_values() -> None:
    def ids(text: str, duration: float = DURATION) -> list[str]:
        return [c.case_id for c in build_cases(parse_sweep(text), duration)]

    first = ids(random_sweep(seed=7))
    assert first == ids(random_sweep(seed=7)) and len(set(first)) == len(first)
    assert all(re.fullmatch(r"\d{4}-[0-9a-f]{8}", i) for i in first)
    assert not set(first) & set(ids(random_sweep(seed=8)))
    # another duration is another case
    assert not set(first) & set(ids(random_sweep(seed=7), 2 * DURATION))
    # a field added to the sweep leaves the other fields' draws as they were
    extra = '"controller.tension.t_min" = { uniform = [0.0, 1.0] }\n'
    with_extra = build_cases(parse_sweep(random_sweep(seed=7, extra=extra)), DURATION)
    plain = build_cases(parse_sweep(random_sweep(seed=7)), DURATION)
    assert [c.values["controller.kp"] for c in with_extra] == [
        c.values["controller.kp"] for c in plain
    ]


# ------------------------------------------------------------------------------ TOML writer
_keys = st.text(min_size=0, max_size=8)
_scalars = (
    st.booleans()
    | st.integers(min_value=-(2**63), max_value=2**63 - 1)
    | st.floats(allow_nan=False)
    | st.text(max_size=12)
)
_values = st.recursive(
    _scalars,
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(_keys, inner, max_size=4),
    max_leaves=12,
)


@settings(max_examples=300, deadline=None)
@given(st.dictionaries(_keys, _values, max_size=6))
def test_toml_text_reads_back_as_written(data: dict[str, Any]) -> None:
    assert tomllib.loads(dumps(data)) == data


def test_run_table_and_duration_override(tmp_path: Path) -> None:
    sweep = tmp_path / "sub" / "s.toml"
    sweep.parent.mkdir()
    sweep.write_text(
        BASE + '[grid]\n"duration" = [0.1, 0.2]\n[run]\nworkers = 3\nout = "results"\n'
    )
    spec = load_sweep(sweep)
    assert (spec.run.workers, spec.run.out) == (3, sweep.parent / "results")
    assert [c.scenario.n_periods for c in build_cases(spec)] == [100, 200]
    # --duration would silently undo the swept one
    with pytest.raises(SweepError, match=r"^--duration:1: the sweep varies duration"):
        build_cases(spec, duration=0.5)


# ------------------------------------------------------------------------ the pool's start
#: modules the sweep's command must not have imported when it starts the fork server: the
#: scenario modules and the numerical libraries the server imports on the other core meanwhile
_HEAVY = ("cablesim.scenario", "numpy", "mujoco", "numba", "scipy", "pydantic")


def test_the_fork_server_starts_before_the_heavy_imports() -> None:
    # what `cablesim sweep` has imported when cli_main starts the fork server: its parser
    # (build_parser imports the command's module) and the pool
    code = (
        "import sys\n"
        "from cablesim.cli import build_parser\n"
        "build_parser(['sweep', 'x.toml'])\n"
        "import cablesim.sweep.pool, cablesim.sweep.execute\n"
        f"print(sorted(m for m in {_HEAVY!r} if m in sys.modules))\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=REPO
    )
    assert done.stdout.strip() == "[]"
    # the package's names still load on first use
    import cablesim.sweep as sweep_package

    assert sweep_package.run_sweep is run_sweep
    with pytest.raises(AttributeError, match="no attribute 'nothing'"):
        _ = sweep_package.nothing  # type: ignore[attr-defined]


def test_the_fork_servers_preload_ends_without_teardown() -> None:
    # an exit handler registered before the preload would run in the interpreter's teardown;
    # the preload's own handler runs first and ends the process, its output flushed
    code = (
        "import atexit, sys\n"
        "atexit.register(lambda: print('teardown', flush=True))\n"
        "import cablesim.sweep.preload\n"
        "sys.stdout.write('preloaded')\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=False, cwd=REPO
    )
    assert (done.returncode, done.stdout) == (0, "preloaded")
