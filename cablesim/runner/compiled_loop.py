"""The compiled control loop (:mod:`cablesim.compiled`): building it for a run, stepping it in
blocks, and writing each block's records on a thread of its own while the next block runs."""

from __future__ import annotations

import signal
import threading
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from cablesim.runner.report import _ProgressBar
from cablesim.runner.tracking import _BAD_STATE_WARNINGS, _Stats
from cablesim.scenario import Scenario
from cablesim.signals import StopFlag

if TYPE_CHECKING:
    from cablesim.robot import Robot
    from cablesim.state import RobotState

__all__ = ["compile_loop", "compile_program"]


def compile_program(
    scenario: Scenario,
    robot: Robot,
    state: RobotState,
    trajectory: Any,
    controller: Any,
    *,
    cached_only: bool = False,
    every_period: bool = False,
    controller_kernel: Any = None,
) -> tuple[Any, str]:
    """The compiled loop of this run as :func:`run_scenario` builds it (after
    ``controller.reset(state)``), or ``(None, reason)`` where a part has no kernel.
    ``cached_only``: :class:`~cablesim.compiled._cache.KernelsNotCached` instead of compiling
    (:mod:`cablesim.warmup` uses this too); ``every_period``: a record row every control period
    (the analytic comparison compares each; the runner logs the file's rate);
    ``controller_kernel``: the registry entry's kernel builder of a controller it built."""
    import mujoco

    from cablesim.compiled.program import compile_run

    return compile_run(
        robot,
        state,
        trajectory,
        controller,
        n_periods=scenario.n_periods,
        steps_per_period=scenario.steps_per_period,
        record_every=1 if every_period else scenario.record_every,
        period=scenario.period,
        z0=float(state.position[2]),
        bad_warnings=[int(getattr(mujoco.mjtWarning, w)) for w in _BAD_STATE_WARNINGS],
        cached_only=cached_only,
        controller_kernel=controller_kernel,
    )


def compile_loop(
    scenario: Scenario,
    robot: Robot,
    state: RobotState,
    trajectory: Any,
    controller: Any,
    plant: Any = None,
    plant_controller: Any = None,
    *,
    cached_only: bool = False,
    controller_kernel: Any = None,
) -> tuple[Any, Any, str]:
    """(compiled loop, compiled analytic comparison or ``None``, reason): :func:`compile_program`
    and, with an analytic ``plant`` and its controller, the comparison beside it
    (:mod:`cablesim.compiled.compare`); ``(None, None, reason)`` where a part has no kernel."""
    if plant is not None:
        from cablesim.compiled.compare import comparison_unsupported

        why = comparison_unsupported(robot, plant)
        if why:  # before anything is compiled for nothing
            return None, None, f"the analytic comparison runs beside the loop: {why}"
    controller.reset(state)
    program, why = compile_program(
        scenario,
        robot,
        state,
        trajectory,
        controller,
        cached_only=cached_only,
        every_period=plant is not None,
        controller_kernel=controller_kernel,
    )
    if program is None or plant is None:
        return program, None, why
    from cablesim.compiled.compare import compile_comparison

    plant_controller.reset(plant.state())
    comparison, why = compile_comparison(program, plant, plant_controller, cached_only=cached_only)
    if comparison is None:
        return None, None, f"the analytic comparison runs beside the loop: {why}"
    return program, comparison, ""


class _BlockWriter:
    """Turns the compiled loop's record blocks into log messages on a thread of its own, while
    the loop (which runs without the interpreter lock) steps the next block.

    Blocks are written in the order given; a full queue makes :meth:`put` wait, so a writer
    that cannot keep up slows the loop instead of filling the memory. An error while writing
    stops the thread and is raised by the next :meth:`put` or by :meth:`close`.
    """

    _QUEUED_BLOCKS = 16

    def __init__(self, program: Any, recorder: Any, scene: Any, diagnostics: Any = None) -> None:
        import queue

        from cablesim.recording.recorder import ANALYTIC_TOPIC, STATE_TOPIC

        self._program, self._recorder, self._scene = program, recorder, scene
        self._diagnostics = diagnostics
        self._topic = STATE_TOPIC
        self._analytic_topic = ANALYTIC_TOPIC
        self._queue: queue.Queue[Any] = queue.Queue(self._QUEUED_BLOCKS)
        self._error: BaseException | None = None
        self._thread = threading.Thread(target=self._run, name="cablesim-blocks", daemon=True)
        self._thread.start()

    def put(self, block: Any, analytic: Any = None) -> None:
        """Queue the record rows ``block``; ``analytic``: the analytic plant's rows of the same
        periods (logged after each MuJoCo record, as the Python loop logs them)."""
        self._raise()
        if block.shape[0]:
            self._queue.put(block if analytic is None else (block, analytic))

    def close(self) -> None:
        """Write every block queued, then stop the thread."""
        self._queue.put(None)
        self._thread.join()
        self._raise()

    def _raise(self) -> None:
        if self._error is not None:
            error, self._error = self._error, None
            raise error

    def _run(self) -> None:
        program, recorder, scene, topic = self._program, self._recorder, self._scene, self._topic
        while True:
            block = self._queue.get()
            if block is None:
                return
            if self._error is not None:
                continue  # drain after a failure: the loop must not wait on a full queue
            try:
                analytic: list[tuple[float, bytes]] = []
                if isinstance(block, tuple):
                    block, rows = block
                    analytic = program.payloads(rows)
                for i, (row, (t, payload)) in enumerate(
                    zip(block, program.payloads(block), strict=True)
                ):
                    recorder.record_json(topic, t, payload)
                    if scene is not None and scene.due(t):
                        a = program.row_arrays(row)
                        update = scene.poll(t, a["position"], a["orientation"], a["tension"])
                        if update is not None:
                            recorder.record_raw(scene.topic, *update)
                    if i < len(analytic):
                        recorder.record_json(self._analytic_topic, *analytic[i])
                if self._diagnostics is not None:
                    self._diagnostics.add_compiled_rows(program, block)
            except BaseException as err:  # re-raised in the loop's thread
                self._error = err


def _run_compiled(
    program: Any,
    stop: StopFlag,
    recorder: Any,
    scene: Any,
    stats: _Stats,
    bar: _ProgressBar | None,
    progress: Callable[[int, int], None] | None,
    comparison: Any = None,
    deviation: dict[str, float] | None = None,
    log_analytic: bool = False,
    stride: int = 1,
    diagnostics: Any = None,
) -> tuple[str, str, int]:
    """The control loop in compiled blocks (:mod:`cablesim.compiled`): the records (on a writer
    thread), signals and progress between blocks; (status, message, the period it ended at).

    ``comparison``: the analytic plant in compiled code (:mod:`cablesim.compiled.compare`), run
    over each block's periods after it; the loop then writes a row every period, and the
    records of every ``stride``-th one (and the final state's) are logged. Its deviations go to
    ``deviation``; where the run stops early, the periods before the stop are compared."""
    import mujoco

    from cablesim.compiled.loop import (
        LOOP_COMPLETED,
        LOOP_CONTROLLER_ERROR,
        LOOP_DIVERGED,
        LOOP_NONFINITE_COMMAND,
        LOOP_RUNNING,
        LOOP_WARNING,
    )

    n, period = program.n_periods, program.period
    robot = program.robot
    status, message, k = "completed", "", 0
    writer = _BlockWriter(program, recorder, scene, diagnostics)
    tracker = None
    if comparison is not None:
        from cablesim.compiled.compare import Deviation

        tracker = Deviation(program, tuple(deviation or ()), comparison.program.state.tension)
    try:
        while True:
            if stop.signum is not None:
                signame = signal.Signals(stop.signum).name
                status = "interrupted"
                message = f"{signame} at t = {k * period:.6g} s (step {k} of {n})"
                break
            code, k_end, rows, detail = program.run_block(k)
            if comparison is None:
                writer.put(program.take(rows))
            else:
                block = program.take(rows)
                plant_end = n + 1 if code == LOOP_COMPLETED else k_end
                p_code, p_k, p_rows, p_detail = comparison.run_block(k, plant_end)
                analytic = comparison.take(p_rows)
                if tracker is not None:
                    tracker.update(block, analytic, final=p_code == 1)
                if p_code not in (0, 1):  # the plant stopped: MuJoCo's records up to there
                    block = block[: p_k - k + 1]
                kept = [i for i in range(block.shape[0]) if (k + i) % stride == 0 or k + i == n]
                writer.put(
                    block[kept], analytic[[i for i in kept if i < p_rows]] if log_analytic else None
                )
                if p_code not in (0, 1):
                    k = p_k
                    if p_code == 2:
                        status = "failed"
                        errors = comparison.controller.errors
                        message = (
                            f"step {k} (t = {k * period:.6g} s): analytic plant's controller: "
                        )
                        message += errors.get(p_detail, f"controller error code {p_detail}")
                    else:
                        status = "diverged"
                        message = (
                            f"step {k} (t = {k * period:.6g} s): SimulationDiverged: analytic "
                            "model integration failed: the step size fell below the spacing "
                            "of floating-point numbers"
                        )
                    break
            done = min(k_end, n)
            if bar is not None:
                bar.update(done)
            if progress is not None and done > k:
                progress(done, n)
            t = k_end * period
            k = k_end
            if code == LOOP_RUNNING:
                continue
            if code == LOOP_COMPLETED:
                break
            status = "diverged"
            if code == LOOP_CONTROLLER_ERROR:
                status = "failed"
                reason = program.controller.errors.get(detail, f"controller error code {detail}")
                message = f"step {k} (t = {t:.6g} s): {reason}"
            elif code == LOOP_NONFINITE_COMMAND:
                message = f"the controller returned a non-finite command at step {k}"
                message += f" (t = {t:.6g} s): {program.output.command.tolist()}"
            elif code == LOOP_DIVERGED:
                message = (
                    f"step {k} (t = {t:.6g} s): SimulationDiverged: {robot.name}: non-finite "
                    f"state at t = {robot.data.time:.6f} s"
                )
            elif code == LOOP_WARNING:
                kind = mujoco.mjtWarning(int(program.bad_warnings[detail])).name[7:].lower()
                message = (
                    f"MuJoCo warning {kind} during step {k} "
                    f"(t = {t:.6g} s .. {t + period:.6g} s): the simulation is unstable"
                )
            break
    finally:
        writer.close()
    if comparison is not None and tracker is not None and deviation is not None:
        deviation.update(tracker.values)
        comparison.sync()
    s = program.stats
    stats.position_error, stats.orientation_error = float(s[0]), float(s[1])
    stats.tension_min, stats.tension_max, stats.torque_max = float(s[2]), float(s[3]), float(s[4])
    stats.infeasible, stats.periods = int(s[5]), int(s[6])
    # the Python robot's view of what the loop did
    robot.applied_tensions = program.applied.copy()
    robot._fresh, robot._acc_fresh = True, False
    return status, message, k
