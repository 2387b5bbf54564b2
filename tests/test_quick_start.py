"""The command line's quick start (``run_scenario(..., quick_start=True)``): which loop a run
takes where the compiled loop is or is not in numba's cache, given what its periods cost.

The compile itself is stood in for (it takes minutes here; tests/test_warmup.py runs the real
one in fresh processes): ``compile_loop`` answers as the cache would, and the estimate's timing
probes return given costs, so the choice is tested on its arithmetic, not on a clock.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from cablesim import warmup
from cablesim.compiled._cache import KernelsNotCached
from cablesim.runner import run as run_module
from cablesim.runner import run_scenario
from cablesim.scenario import load_scenario

ROOT = Path(__file__).resolve().parent.parent
#: a short open-loop run of the KNTU robot (50 control periods of 1 ms): quick in the Python loop
SCENARIO = ROOT / "scenarios" / "kntu_freefall.toml"
DURATION_S = 0.05
#: the present machine's slowdown the tests stand in (present_slowdown reads the load average)
SLOWDOWN = 2.0
#: the last bytes of a complete MCAP file (its footer's magic)
MCAP_MAGIC = b"\x89MCAP0\r\n"


class _Spy:
    """What the run asked for: the pre-flight check's method, the estimates made, the loop
    compiles (``cached_only`` or not) and the background compiles started."""

    def __init__(
        self, monkeypatch: pytest.MonkeyPatch, cached: bool, compute_s: float, directory: Path
    ) -> None:
        self.directory = directory  # where the run writes its log
        self.methods: list[str] = []
        self.estimates: list[float] = []
        self.compiles: list[bool] = []
        self.background: list[float] = []
        self.log_closed: list[bool] = []  # at each background start: the run's log complete
        self.numpy_preflight = False
        preflight, estimate = run_module._preflight, warmup.python_loop_estimate

        def spied_preflight(*args: Any) -> Any:
            self.methods.append(args[4])
            report = preflight(*args)
            if self.numpy_preflight:  # as where the pre-flight kernel is not in the cache
                report.interference_method = "numpy"
                report.interference_kernel_missing = True
            return report

        def spied_estimate(*args: Any) -> float:
            self.estimates.append(estimate(*args))
            return self.estimates[-1]

        def compile_loop(*args: Any, cached_only: bool = False, **kwargs: Any) -> Any:
            self.compiles.append(cached_only)
            if cached_only and not cached:
                raise KernelsNotCached("stand-in: not in the cache")
            # a loaded or compiled loop stands in as a part without a kernel: the Python
            # loop runs the scenario, with this reason
            return None, None, "stand-in loop" + (" (cached)" if cached_only else " (compiled)")

        def start_background_compile(scenario: Any, compare: bool, defer: float = 0.0) -> None:
            self.background.append(defer)
            logs = list(self.directory.glob("*.mcap"))
            self.log_closed.append(bool(logs) and logs[0].read_bytes().endswith(MCAP_MAGIC))

        monkeypatch.setattr(run_module, "_preflight", spied_preflight)
        monkeypatch.setattr(warmup, "python_loop_estimate", spied_estimate)
        monkeypatch.setattr(run_module, "compile_loop", compile_loop)
        monkeypatch.setattr(warmup, "start_background_compile", start_background_compile)
        monkeypatch.setattr(warmup, "controller_seconds", lambda *args: compute_s)
        monkeypatch.setattr(warmup, "present_slowdown", lambda: SLOWDOWN)


def _run(tmp_path: Path, **kwargs: Any) -> str:
    scenario = load_scenario(SCENARIO).with_duration(DURATION_S)
    result = run_scenario(scenario, tmp_path, quiet=True, **kwargs)
    assert result.status == "completed"
    return str(result.summary["engine"])


def _compute_for(seconds: float) -> float:
    """The controller cost [s] that makes the run's Python loop take ``seconds``."""
    n = load_scenario(SCENARIO).with_duration(DURATION_S).n_periods
    return seconds / n - warmup.LOOP_PERIOD_SECONDS


def test_a_warm_quick_start_estimates_nothing(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    spy = _Spy(monkeypatch, cached=True, compute_s=_compute_for(1.0), directory=tmp_path)
    assert _run(tmp_path, quick_start=True) == "python (stand-in loop (cached))"
    assert spy.compiles == [True]  # the cache asked, nothing compiled
    assert spy.estimates == [], "a run whose loop is in the cache timed the Python loop"
    assert spy.methods == ["cached"]  # numba where its kernel is cached, else numpy
    assert spy.background == []


def test_a_cold_short_run_takes_the_python_loop(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    seconds = 0.5 * warmup.COMPILE_SECONDS  # the Python loop: half a compile
    spy = _Spy(monkeypatch, cached=False, compute_s=_compute_for(seconds), directory=tmp_path)
    engine = _run(tmp_path, quick_start=True)
    assert spy.estimates == [pytest.approx(seconds)]
    assert spy.compiles == [True], "the run compiled although the Python loop is quicker"
    assert spy.methods == ["cached"]
    at_present = seconds * SLOWDOWN
    assert engine == (
        "python (the compiled loop is not compiled yet, and this run is quicker in the Python "
        f"loop (~{at_present:.1f} s estimated) than compiling it)"
    )
    # the kernels compile for the next run once this one should be over (under pytest the
    # real one starts nothing; the stand-in records it)
    assert spy.background == [pytest.approx(at_present + 2.0)]
    assert spy.log_closed == [False]  # started before the run, waiting for it


@pytest.mark.parametrize("preflight_kernel_cached", [True, False])
def test_a_cold_long_run_compiles_first(
    preflight_kernel_cached: bool, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    seconds = 2.0 * warmup.COMPILE_SECONDS  # the Python loop: two compiles
    spy = _Spy(monkeypatch, cached=False, compute_s=_compute_for(seconds), directory=tmp_path)
    spy.numpy_preflight = not preflight_kernel_cached
    assert _run(tmp_path, quick_start=True) == "python (stand-in loop (compiled))"
    assert spy.estimates == [pytest.approx(seconds)]
    assert spy.compiles == [True, False]
    assert spy.methods == ["cached"]
    # the pre-flight kernel that did not compile on the run's way compiles in the background,
    # started once the run is over, its log closed (the next run finds it), at once: the
    # Python loop's estimate is no measure of the compiled run; where it is cached, nothing
    # is started
    assert spy.background == ([] if preflight_kernel_cached else [0.0])
    assert spy.log_closed == ([] if preflight_kernel_cached else [True])


def test_without_quick_start_a_cold_run_compiles_at_once(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    spy = _Spy(monkeypatch, cached=False, compute_s=_compute_for(1.0), directory=tmp_path)
    assert _run(tmp_path) == "python (stand-in loop (compiled))"
    assert spy.compiles == [True, False]
    assert spy.estimates == []
    assert spy.methods == ["auto"]  # it compiles the pre-flight kernel itself
    assert spy.background == []
