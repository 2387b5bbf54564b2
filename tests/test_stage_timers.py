"""MuJoCo's stage timers are off while a scenario runs and set back after
(:mod:`cablesim.stage_timers`)."""

from __future__ import annotations

import threading
from pathlib import Path

import mujoco
import pytest

from cablesim.assets import resolve_robot
from cablesim.runner import run_scenario
from cablesim.stage_timers import stage_timers_off, timer_callback

ROOT = Path(__file__).resolve().parents[1]

pytestmark = pytest.mark.skipif(
    timer_callback() is None, reason="the bindings' mjcb_time symbol is not found here"
)


def _step_duration(steps: int = 20) -> tuple[float, int]:
    """MuJoCo's own record of ``steps`` steps: (summed duration [s], stage count)."""
    model = mujoco.MjModel.from_xml_path(str(resolve_robot("planar_elastic")))
    data = mujoco.MjData(model)
    mujoco.mj_step(model, data, nstep=steps)
    timer = data.timer[mujoco.mjtTimer.mjTIMER_STEP]
    return float(timer.duration), int(timer.number)


def test_the_bindings_time_every_stage_by_default() -> None:
    # the premise: without cablesim the callback is set and the durations grow
    assert timer_callback() is not None
    duration, number = _step_duration()
    assert number == 20 and duration > 0.0


def test_inside_the_steps_are_counted_but_not_timed_and_the_callback_comes_back() -> None:
    before = timer_callback()
    with stage_timers_off():
        assert timer_callback() is None
        duration, number = _step_duration()
    assert number == 20 and duration == 0.0
    assert timer_callback() == before
    assert _step_duration()[0] > 0.0


def test_nested_and_concurrent_runs_set_it_back_once_the_last_leaves() -> None:
    before = timer_callback()
    inside, leave = threading.Event(), threading.Event()
    seen: list[int | None] = []

    def other_run() -> None:
        with stage_timers_off():
            inside.set()
            leave.wait(10)
            seen.append(timer_callback())

    thread = threading.Thread(target=other_run)
    with stage_timers_off():
        with stage_timers_off():
            assert timer_callback() is None
        assert timer_callback() is None  # the inner one left, the outer one is still inside
        thread.start()
        assert inside.wait(10)
    assert timer_callback() is None  # the thread is still inside
    leave.set()
    thread.join(10)
    assert seen == [None]
    assert timer_callback() == before


def test_a_run_steps_without_the_callback(tmp_path: Path) -> None:
    before = timer_callback()
    during: list[int | None] = []
    result = run_scenario(
        ROOT / "scenarios" / "trevisani2006_circle.toml",
        out_dir=tmp_path,
        quiet=True,
        duration=0.05,
        engine="python",
        progress=lambda done, total: during.append(timer_callback()),
    )
    assert result.exit_code == 0
    assert during and set(during) == {None}
    assert timer_callback() == before
