"""The compiled control loop (:mod:`cablesim.compiled`): building it for a run, stepping it in
blocks, and writing each block's records on a thread of its own while the next block runs."""

from __future__ import annotations

import signal
import threading
from collections.abc import Callable, Iterator
from typing import TYPE_CHECKING, Any

from cablesim.runner.report import _ProgressBar
from cablesim.runner.tracking import _BAD_STATE_WARNINGS, _Stats
from cablesim.scenario import Scenario
from cablesim.signals import StopFlag

if TYPE_CHECKING:
    import numpy as np

    from cablesim.recording.packed import MessageBlock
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

    A block goes to the recorder as one :class:`~cablesim.recording.packed.MessageBlock`
    (:meth:`Recorder.record_packed`), in the order the
    Python loop logs a period: its record, the scene message when one is due, the analytic
    plant's record. Blocks are written in the order given; a full queue makes :meth:`put` wait,
    so a writer that cannot keep up slows the loop instead of filling the memory. An error while
    writing stops the thread and is raised by the next :meth:`put` or by :meth:`close`.
    """

    #: blocks of rows the queue holds at most (a recorder that publishes each message)
    _QUEUED_BLOCKS = 16
    #: groups of :data:`_JOINED_BLOCKS` blocks the queue holds at most (a packed recorder)
    _QUEUED_GROUPS = 2
    #: consecutive blocks of rows a packed recorder's thread takes as one (:meth:`_joined`):
    #: what a group costs the thread once (the wake-up, the kernels' calls from Python and
    #: numpy's small calls for the payloads, scene, diagnostics and message block, ~0.4 ms at
    #: load, more on a loaded machine) spread over its rows; the same messages in the same
    #: order. 16 blocks (4096 rows at 256): ~0.5 µs less of the thread's CPU per record than 4
    #: on the 8-cable KNTU robot at load ~6 (``tools/run_parts.py``). A group is queued whole
    #: (:meth:`put` holds its blocks until then), so the thread wakes once per group
    _JOINED_BLOCKS = 16

    def __init__(
        self,
        program: Any,
        recorder: Any,
        scene: Any,
        diagnostics: Any = None,
        comparison: Any = None,
    ) -> None:
        import queue

        self._program, self._recorder, self._scene = program, recorder, scene
        # the analytic plant's rows are in its own layout
        self._comparison = comparison
        self._diagnostics = diagnostics
        self._protobuf = getattr(recorder, "encoding", "json") == "protobuf"
        from cablesim.recording.recorder import Recorder

        self._packed = isinstance(recorder, Recorder)
        # the queue's items: a list of consecutive blocks of rows (one block unless packed), an
        # (rows, analytic rows) pair, or None (the end)
        self._queue: queue.Queue[Any] = queue.Queue(
            self._QUEUED_GROUPS if self._packed else self._QUEUED_BLOCKS
        )
        self._held: list[Any] = []  # blocks of rows not queued yet (the loop's thread)
        self._error: BaseException | None = None
        self._thread = threading.Thread(target=self._run, name="cablesim-blocks", daemon=True)
        self._thread.start()

    def put(self, block: Any, analytic: Any = None) -> None:
        """Queue the record rows ``block``; ``analytic``: the analytic plant's rows of the same
        periods (logged after each MuJoCo record, as the Python loop logs them). For a packed
        recorder, blocks without analytic rows are queued :data:`_JOINED_BLOCKS` at a time."""
        self._raise()
        if not block.shape[0]:
            return
        if analytic is None and self._packed:
            self._held.append(block)
            if len(self._held) >= self._JOINED_BLOCKS:
                self._queue_held()
            return
        self._queue_held()
        self._queue.put([block] if analytic is None else (block, analytic))

    def _queue_held(self) -> None:
        if self._held:
            self._queue.put(self._held)
            self._held = []

    def close(self) -> None:
        """Write every block queued, then stop the thread."""
        self._queue_held()
        self._queue.put(None)
        self._thread.join()
        self._raise()

    def _raise(self) -> None:
        if self._error is not None:
            error, self._error = self._error, None
            raise error

    def _joined(self) -> Iterator[Any]:
        """The queued items up to the end mark, in order: each group of blocks of rows (up to
        :data:`_JOINED_BLOCKS` consecutive blocks alone, not an analytic pair) joined into one
        block; an analytic pair as queued."""
        import numpy as np

        while True:
            item = self._queue.get()
            if item is None:
                return
            if isinstance(item, tuple):
                yield item
            else:
                yield item[0] if len(item) == 1 else np.concatenate(item)

    def _run(self) -> None:
        for block in self._joined():
            if self._error is not None:
                continue  # drain after a failure: the loop must not wait on a full queue
            try:
                analytic = None
                if isinstance(block, tuple):
                    block, analytic = block
                messages = self._messages(block, analytic)
                if self._packed:
                    self._recorder.record_packed(messages)
                else:  # a recorder that also publishes each message (the live view's)
                    self._recorder.record_batch(*messages.lists())
                if self._diagnostics is not None:
                    self._diagnostics.add_compiled_rows(self._program, block)
            except BaseException as err:  # re-raised in the loop's thread
                self._error = err

    def _messages(self, block: np.ndarray, analytic: np.ndarray | None) -> MessageBlock:
        """A block's messages in the log's order: per period its record, the scene message
        when one is due, the analytic plant's record (``analytic``: its rows of the first
        periods, in its own layout)."""
        import numpy as np

        from cablesim.recording.packed import MessageBlock
        from cablesim.recording.recorder import ANALYTIC_TOPIC, STATE_TOPIC

        program, recorder, scene = self._program, self._recorder, self._scene
        ns = _log_times(block)
        n = ns.shape[0]
        state_id = recorder.channel_id(STATE_TOPIC)
        state = program.rows.packed(block, self._protobuf)
        due = None  # the scene messages of the block: (rows, log times, data, ends)
        if scene is not None:
            columns = program.row_arrays(block.T)  # each field's columns, transposed
            due = scene.poll_block(
                ns,
                block[:, 0],
                columns["position"].T,
                columns["orientation"].T,
                columns["tension"].T,
            )
            if not due[0].shape[0]:
                due = None
        if analytic is None or not analytic.shape[0] or not n:
            if due is None:
                return MessageBlock.of_channel(state_id, ns, *state)
            # each scene message after its period's record, in one pass
            data, ends = state
            at, times, scene_data, scene_ends = due
            return MessageBlock.interleaved(
                state_id, ns, data, ends, recorder.channel_id(scene.topic),
                at, times, scene_data, scene_ends,
            )  # fmt: skip
        parts = [MessageBlock.of_channel(state_id, ns, *state)]
        # each message's period (its row) and its place in the period
        periods, places = [np.arange(n)], [np.zeros(n, dtype=np.int64)]
        rows = analytic[: min(analytic.shape[0], n)]
        payloads = self._comparison.rows.packed(rows, self._protobuf)
        channel_id = recorder.channel_id(ANALYTIC_TOPIC)
        parts.append(MessageBlock.of_channel(channel_id, _log_times(rows), *payloads))
        periods.append(np.arange(rows.shape[0]))
        places.append(np.full(rows.shape[0], 2))
        if due is not None:
            at, times, data, ends = due
            parts.append(
                MessageBlock.of_channel(recorder.channel_id(scene.topic), times, data, ends)
            )
            periods.append(at)
            places.append(np.ones(at.shape[0], dtype=np.int64))
        order = np.argsort(3 * np.concatenate(periods) + np.concatenate(places), kind="stable")
        return MessageBlock.merge(parts, order)


def _log_times(rows: np.ndarray) -> np.ndarray:
    """round(t·1e9) of the rows' times (column 0, [s]): the log times [ns] a recorder gives
    them (both round half to even, from the same float64 product)."""
    import numpy as np

    return np.rint(rows[:, 0] * 1e9).astype(np.int64)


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
    over each block's periods on a thread of its own while the loop runs them (both without the
    interpreter lock); the loop then writes a row every period, and the records of every
    ``stride``-th one (and the final state's) are logged. Its deviations go to ``deviation``;
    where the run stops early, the periods before the stop are compared (the plant has run to
    the block's end: its periods after MuJoCo's stop are left out, as the Python loop, which
    steps MuJoCo first, never runs them)."""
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
    writer = _BlockWriter(program, recorder, scene, diagnostics, comparison)
    tracker = None
    if comparison is not None:
        tracker = comparison.deviation(tuple(deviation or ()))
    try:
        while True:
            if stop.signum is not None:
                signame = signal.Signals(stop.signum).name
                status = "interrupted"
                message = f"{signame} at t = {k * period:.6g} s (step {k} of {n})"
                break
            k1 = program.block_end(k)
            if comparison is not None:
                comparison.start_block(k, k1)
            code, k_end, rows, detail = program.run_block(k)
            if comparison is None:
                writer.put(program.take(rows))
            else:
                block = program.take(rows)
                p_code, p_k, p_rows, p_detail = comparison.finish_block()
                if code not in (LOOP_RUNNING, LOOP_COMPLETED):  # MuJoCo stopped at k_end
                    if p_code not in (0, 1) and p_k >= k_end:
                        p_code = 0  # the plant stopped after MuJoCo did: not reached
                    p_rows = min(p_rows, k_end - k)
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
        if comparison is not None:
            comparison.close()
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
