"""A first run without compiled kernels: the Python loop now, the kernels compiled in the
background for the next run; two compilers sharing one cache; ``cablesim warmup``.

Each test that compiles points numba at an empty cache folder of its own (``NUMBA_CACHE_DIR``,
read when numba is imported, so the runs are subprocesses) and compiles the cheapest seed loop
(``kntu_freefall``: open loop, the cable-inertia hook).
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from cablesim import warmup
from cablesim.recording.reader import read_mcap

ROOT = Path(__file__).resolve().parent.parent
SCENARIO = ROOT / "scenarios" / "kntu_freefall.toml"
#: how long a compile may take on a loaded 2-core machine before the test gives up [s] (one
#: loop compiles in 20–60 s alone; this is a hang guard, not a timing check)
COMPILE_GUARD_S = 900
#: the kernels every recorded run calls beside its loop (the pre-flight check's interference
#: test, run diagnostics, settling metrics, the log writer's JSON rows and MCAP message records
#: and indexes): numba's cache file stems
RUN_KERNELS = (
    "interference_kernel.check_block",
    "diagnostics_kernel.evaluate_block",
    "settling_kernel.settling_rows",
    "_kernels.json_rows",
    "_kernels.chunk_messages",
    "_kernels.message_indexes",
)


def _machine_code(cache: Path) -> set[Path]:
    """numba's machine-code files in ``cache``."""
    return set(cache.rglob("*.nbc"))


def _env(cache: Path, background: str = "1") -> dict[str, str]:
    env = dict(os.environ)
    env["NUMBA_CACHE_DIR"] = str(cache)
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    env[warmup.BACKGROUND_ENV] = background
    return env


_RUN = """
import json, sys
from cablesim.runner import run_scenario
r = run_scenario(sys.argv[1], sys.argv[2], quiet=True, quick_start=True)
print(json.dumps({"engine": r.summary["engine"], "status": r.status,
                  "pid": r.summary.get("background_compile_pid")}))
"""


def _run(cache: Path, out: Path, background: str = "1") -> dict[str, object]:
    done = subprocess.run(
        [sys.executable, "-c", _RUN, str(SCENARIO), str(out)],
        env=_env(cache, background),
        capture_output=True,
        text=True,
        timeout=COMPILE_GUARD_S,
        check=True,
    )
    result: dict[str, object] = json.loads(done.stdout.strip().splitlines()[-1])
    return result


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except (OSError, IndexError):
        return False
    return state != "Z"  # a zombie has exited, its parent has not reaped it yet


def _wait_gone(pid: int) -> None:
    deadline = time.monotonic() + COMPILE_GUARD_S
    try:
        while _alive(pid):
            if time.monotonic() > deadline:
                pytest.fail(f"the background compiler {pid} still runs after {COMPILE_GUARD_S} s")
            time.sleep(0.5)
    finally:
        if _alive(pid):  # never leave it running
            os.kill(pid, signal.SIGKILL)


@pytest.mark.slow  # one cold compile, then the loop's alone (~2 min on 2 loaded cores)
def test_a_cold_first_run_and_two_compilers_at_once(tmp_path: Path) -> None:
    """A cold first run takes the Python loop and compiles in the background, and the next run
    is compiled and compiles nothing; then, the loop's machine code taken out of that cache
    again, two ``cablesim warmup`` processes at once compile it once and share it. (One test,
    so that the second part finds the kernels beside the loop in the cache: it compiles the
    loop alone, the kernel that its lock is for.)"""
    cache = tmp_path / "cache"
    cache.mkdir()
    first = _run(cache, tmp_path / "first")
    assert first["status"] == "completed"
    assert str(first["engine"]).startswith("python (the compiled loop is not compiled yet")
    assert "compiling it in the background" in str(first["engine"])
    assert isinstance(first["pid"], int)
    # the log says which loop ran and why, as the summary does
    log = read_mcap(tmp_path / "first" / "kntu_freefall.mcap")
    assert log.metadata["control_loop"] == first["engine"]
    _wait_gone(first["pid"])
    # the background compile (what `cablesim warmup` does for the file) compiled the kernels
    # that the run calls beside its loop, too: the next run compiles nothing
    compiled = {path.name for path in _machine_code(cache)}
    for kernel in RUN_KERNELS:
        assert any(name.startswith(kernel + "-") for name in compiled), (kernel, compiled)
    before = _machine_code(cache)
    second = _run(cache, tmp_path / "second")
    assert second["engine"] == "compiled"
    assert second["pid"] is None
    assert _machine_code(cache) == before, "the run after the warmup compiled a kernel"
    a = read_mcap(tmp_path / "first" / "kntu_freefall.mcap")
    b = read_mcap(tmp_path / "second" / "kntu_freefall.mcap")
    assert len(a) == len(b)

    # two compilers at once: the loop's machine code and numba's index of it out of the cache
    loop_files = list(cache.rglob("*run_block*"))
    assert loop_files, "no machine code of the loop in the cache"
    for path in loop_files:
        path.unlink()
    command = [sys.executable, "-m", "cablesim.warmup", str(SCENARIO)]
    procs = [
        subprocess.Popen(
            command, env=_env(cache, "0"), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
        )
        for _ in range(2)
    ]
    outputs = []
    try:
        for proc in procs:
            out, err = proc.communicate(timeout=COMPILE_GUARD_S)
            assert proc.returncode == 0, err
            outputs.append(out)
    finally:
        for proc in procs:
            if proc.poll() is None:
                proc.kill()
    lines = sorted(o.splitlines()[0] for o in outputs)
    # one compiled; the other waited for the cache's lock and loaded what the first wrote
    assert lines[0].startswith("kntu_freefall: already in the cache"), lines
    assert lines[1].startswith("kntu_freefall: compiled"), lines
    # the cache serves a run afterwards
    again = _run(cache, tmp_path / "run", background="0")
    assert again["engine"] == "compiled"


def test_background_compiles_are_off_under_pytest_unless_asked(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    assert "PYTEST_CURRENT_TEST" in os.environ
    monkeypatch.delenv(warmup.BACKGROUND_ENV, raising=False)
    assert not warmup.background_compile_allowed()
    monkeypatch.setenv(warmup.BACKGROUND_ENV, "1")
    assert warmup.background_compile_allowed()
    monkeypatch.setenv(warmup.BACKGROUND_ENV, "0")
    assert not warmup.background_compile_allowed()
    monkeypatch.delenv("PYTEST_CURRENT_TEST")
    assert not warmup.background_compile_allowed()
    monkeypatch.delenv(warmup.BACKGROUND_ENV)
    assert warmup.background_compile_allowed()


@pytest.mark.slow  # 9 s (full suite, 2 workers)
def test_without_a_background_compile_the_run_still_says_why_python(tmp_path: Path) -> None:
    cache = tmp_path / "cache"
    cache.mkdir()
    result = _run(cache, tmp_path / "out", background="0")
    assert result["status"] == "completed"
    assert result["pid"] is None
    assert str(result["engine"]).startswith("python (the compiled loop is not compiled yet")
    assert "background" not in str(result["engine"])
    assert not any(cache.rglob("*run_block*")), "nothing was to be compiled"
    # nor the pre-flight check's and the run diagnostics' kernels: the Python loop's run
    # evaluates them with numpy meanwhile
    for kernel in ("check_block", "evaluate_block", "settling_rows"):
        assert not any(cache.rglob(f"*{kernel}*")), f"{kernel} compiled on the run's way"


def test_the_python_loop_is_chosen_only_where_it_is_quicker() -> None:
    # the seed scenarios' lengths: 0.5 s … 20 s at 1 kHz run in the Python loop; a run
    # whose Python loop takes longer than a compile compiles
    assert warmup.python_loop_is_quicker(500)
    assert warmup.python_loop_is_quicker(20_000)
    too_long = int(warmup.COMPILE_SECONDS / warmup.PYTHON_PERIOD_SECONDS) + 1
    assert not warmup.python_loop_is_quicker(too_long)
    assert not warmup.python_loop_is_quicker(20_000, compare=True)


#: how far the estimate may be from the cost model built on the work counted in a real run
#: (the model's constants are the estimate's own; what differs is the counted number of plant
#: evaluations and controller calls per period against the estimate's fixed ones: DOP853 takes
#: a step more on some periods, 14–18 evaluations)
ESTIMATE_FACTOR = 1.25
#: costs [s] that stand in for the estimate's timing probes (no timed assertion here): a
#: controller's ``compute`` and a plant's right-hand side, of the order measured
PROBE_CONTROLLER_S = 2.0e-4
PROBE_EVALUATION_S = 6.5e-5


@pytest.mark.parametrize(
    "name", ["kntu_lspb_qp", "trevisani2006_circle", "khosravi2011_pose_target"]
)
def test_the_comparison_estimate_counts_the_work_of_its_periods(
    name: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The Python loop's estimate with the analytic comparison against a cost model of the
    work counted in the first periods of a real comparison run in the Python loop: controller
    calls, plant integrations and the plant's right-hand side evaluations per period, each at
    the estimate's (stand-in) cost."""
    from cablesim.analytic.base import AnalyticModel
    from cablesim.plants import analytic_plant
    from cablesim.runner import prepare_run, run_scenario
    from cablesim.scenario import load_scenario

    scenario = load_scenario(ROOT / "scenarios" / f"{name}.toml").with_duration(0.1)
    counts = {"compute": 0, "advance": 0, "derivative": 0}
    robot, _, _, controller = prepare_run(scenario)
    plant_class, controller_class = type(analytic_plant(robot)), type(controller)

    def counting(cls: type, method: str) -> None:
        original = getattr(cls, method)

        def counted(self: object, *args: object, **kwargs: object) -> object:
            counts[method] += 1
            return original(self, *args, **kwargs)

        monkeypatch.setattr(cls, method, counted)

    counting(controller_class, "compute")
    counting(plant_class, "derivative")
    counting(AnalyticModel, "advance")
    result = run_scenario(scenario, tmp_path, quiet=True, engine="python", compare=True)
    assert result.status == "completed" and result.summary["comparison"]
    n = scenario.n_periods
    per_period = {key: value / n for key, value in counts.items()}
    assert per_period["compute"] == pytest.approx(2.0)  # the run's controller and the plant's
    assert per_period["advance"] == pytest.approx(1.0)

    model = n * (
        warmup.LOOP_PERIOD_SECONDS
        + per_period["compute"] * PROBE_CONTROLLER_S
        + warmup.COMPARISON_PERIOD_SECONDS
        + per_period["advance"] * warmup.PLANT_CALL_SECONDS
        + per_period["derivative"] * PROBE_EVALUATION_S
    )
    monkeypatch.setattr(warmup, "plant_evaluation_seconds", lambda plant=None: PROBE_EVALUATION_S)
    estimate = warmup.python_loop_seconds(n, True, object(), PROBE_CONTROLLER_S)
    assert model / ESTIMATE_FACTOR <= estimate <= model * ESTIMATE_FACTOR, (estimate, model)
    # the plant's evaluations are the comparison's largest part: the estimate counts them
    evaluations = per_period["derivative"]
    assert evaluations / ESTIMATE_FACTOR <= warmup.PLANT_EVALUATIONS_PER_PERIOD, evaluations
    assert warmup.PLANT_EVALUATIONS_PER_PERIOD <= evaluations * ESTIMATE_FACTOR, evaluations


def test_the_probes_leave_the_plant_and_the_controller_as_they_were() -> None:
    import numpy as np

    from cablesim.plants import analytic_plant
    from cablesim.runner import prepare_run
    from cablesim.scenario import load_scenario

    scenario = load_scenario(ROOT / "scenarios" / "kntu_lspb_qp.toml")
    robot, state, trajectory, controller = prepare_run(scenario)
    plant = analytic_plant(robot)
    y, t = plant.y.copy(), plant.t
    assert 0.0 < warmup.plant_evaluation_seconds(plant) < np.inf
    assert np.array_equal(plant.y, y) and plant.t == t
    built = []

    def make() -> object:  # a controller of the run's kind, for the probe to use up
        built.append(prepare_run(scenario)[3])
        return built[-1]

    assert 0.0 < warmup.controller_seconds(make, state, trajectory) < np.inf
    assert len(built) == 1 and built[0] is not controller
    # nothing to time: the typical costs
    assert warmup.plant_evaluation_seconds(None) == warmup.PLANT_EVALUATION_SECONDS
    assert warmup.controller_seconds(None) == warmup.CONTROLLER_SECONDS


def test_the_shipped_scenarios_are_what_warmup_compiles() -> None:
    names = {p.stem for p in warmup.shipped_scenarios()}
    assert {"kntu_freefall", "trevisani2006_circle", "khosravi2011_setpoint"} <= names


def test_warmup_of_a_bad_file_exits_2(tmp_path: Path) -> None:
    bad = tmp_path / "bad.toml"
    bad.write_text("duration = -1\n")
    done = subprocess.run(
        [sys.executable, "-m", "cablesim.cli", "warmup", str(bad)],
        env=_env(tmp_path, "0"),
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 2
    assert "bad.toml" in done.stderr
    assert "Traceback" not in done.stderr


def test_the_background_compiler_waits_for_a_live_run_only() -> None:
    # it starts compiling when the run's process is gone (or after the run's expected time)
    assert warmup._alive(os.getpid())
    child = subprocess.Popen([sys.executable, "-c", "pass"])
    child.wait()
    assert not warmup._alive(child.pid)


def test_distinct_kernels_have_their_own_compile_locks(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # flock conflicts between two opens of one file even in one process: what another process
    # would see
    from cablesim.compiled._cache import cache_lock

    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path))
    with cache_lock(kernel="run_block(controller 1)") as held:
        assert held
        with cache_lock(wait=False, kernel="run_block(controller 1)") as again:
            assert not again  # the same kernel: wait for the compiler that holds it
        with cache_lock(wait=False, kernel="run_block(controller 2)") as other:
            assert other  # another kernel compiles at the same time
        with cache_lock(wait=False) as index:
            assert index  # the index lock is held only while numba writes its index


def test_warmup_compiles_one_file_of_each_loop_first() -> None:
    files = warmup.shipped_scenarios()
    order = warmup.compile_order(files)
    assert sorted(order) == list(range(len(files)))
    keys = [warmup.loop_key(files[i]) for i in order]
    distinct = len(set(keys))
    assert len(set(keys[:distinct])) == distinct  # every distinct loop before any repeat
    # the two LSPB files share their controller and the comparison; the free fall runs open loop
    lspb = [warmup.loop_key(ROOT / "scenarios" / f"kntu_lspb_{m}.toml") for m in ("qp", "pinv")]
    assert lspb[0] == lspb[1] != warmup.loop_key(ROOT / "scenarios" / "kntu_freefall.toml")
