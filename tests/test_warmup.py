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


def test_the_estimate_adds_the_costs_of_a_period() -> None:
    # the arithmetic, on given costs [s] (nothing timed): the loop's own, the controller's,
    # and with the comparison the plant's period and the comparison's bookkeeping
    controller, plant = 2.0e-4, 1.5e-3
    alone = warmup.python_loop_seconds(1000, False, controller, plant)
    assert alone == pytest.approx(1000 * (warmup.LOOP_PERIOD_SECONDS + controller))
    both = warmup.python_loop_seconds(1000, True, controller, plant)
    extra = plant + warmup.COMPARISON_PERIOD_SECONDS
    assert both == pytest.approx(alone + 1000 * extra)
    # the defaults are the typical costs, and the typical period is their sum
    assert warmup.python_loop_seconds(10) == pytest.approx(10 * warmup.PYTHON_PERIOD_SECONDS)
    assert warmup.present_slowdown() >= 1.0


def test_the_plant_period_probe_runs_the_comparisons_first_periods(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """The plant's period is timed on a copy of the plant under a controller built for it:
    each timed call is one ``compute`` at ``t = k·period`` on the copy's state and one
    ``advance`` over the period; the run's plant is left as it was."""
    import numpy as np

    from cablesim.plants import analytic_plant
    from cablesim.runner import prepare_run
    from cablesim.scenario import load_scenario

    scenario = load_scenario(ROOT / "scenarios" / "kntu_lspb_qp.toml")
    robot, _, trajectory, _ = prepare_run(scenario)
    plant = analytic_plant(robot)
    y, t = plant.y.copy(), plant.t
    names: list[str] = []
    times: list[float] = []

    class Counted:
        def __init__(self) -> None:
            self.inner = prepare_run(scenario)[3]

        def reset(self, state: object) -> None:
            self.inner.reset(state)

        def compute(self, t: float, state: object, reference: object) -> object:
            names.append("compute")
            times.append(t)
            return self.inner.compute(t, state, reference)

    advance = type(plant).advance

    def counted(self: object, u: object, duration: float, *args: object) -> None:
        names.append("advance")
        times.append(duration)
        advance(self, u, duration, *args)

    monkeypatch.setattr(type(plant), "advance", counted)
    seconds = warmup.plant_period_seconds(plant, Counted, trajectory, scenario.period)
    monkeypatch.undo()
    assert 0.0 < seconds < np.inf
    n = len(names) // 2  # the periods timed: a few, each one compute and one advance
    assert n >= 2 and names == ["compute", "advance"] * n
    period = scenario.period
    assert times == pytest.approx([x for k in range(n) for x in (k * period, period)])
    assert np.array_equal(plant.y, y) and plant.t == t
    # nothing to time: the typical cost
    typical = warmup.PLANT_PERIOD_SECONDS
    assert warmup.plant_period_seconds(None) == typical
    assert warmup.plant_period_seconds(plant, None, trajectory, period) == typical


def test_the_controller_probe_leaves_the_run_controller_as_it_was() -> None:
    import numpy as np

    from cablesim.runner import prepare_run
    from cablesim.scenario import load_scenario

    scenario = load_scenario(ROOT / "scenarios" / "kntu_lspb_qp.toml")
    _, state, trajectory, controller = prepare_run(scenario)
    built = []

    def make() -> object:  # a controller of the run's kind, for the probe to use up
        built.append(prepare_run(scenario)[3])
        return built[-1]

    assert 0.0 < warmup.controller_seconds(make, state, trajectory) < np.inf
    assert len(built) == 1 and built[0] is not controller
    # nothing to time: the typical cost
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
