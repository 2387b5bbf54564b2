"""A scenario's control loop, compiled: :func:`compile_run` gathers the kernels of the robot, its
step hook, the controller and the trajectory; :meth:`CompiledRun.run_block` runs control
periods; :meth:`CompiledRun.payloads` turns the rows they wrote into log messages.

Whatever the kernels do not cover (a controller, trajectory or hook without a kernel, a tension
backend other than DAQP, ...) makes :func:`compile_run` return ``None`` with the reason; the
runner then runs the Python loop, which gives the same results.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Iterator
from typing import TYPE_CHECKING, Any

import numpy as np

from cablesim.compiled.buffers import (
    STATUS_NAMES,
    CompiledController,
    CompiledHook,
    CompiledTrajectory,
    kernel_output,
    kernel_reference,
    kernel_state,
)
from cablesim.recording.json_rows import JsonRowEncoder
from cablesim.recording.protobuf import RecordEncoder
from cablesim.state import RobotState

if TYPE_CHECKING:
    from cablesim.robot import Robot

__all__ = ["BLOCK_PERIODS", "CompiledRun", "RecordRows", "compile_run"]

#: control periods per block: between blocks the runner writes the records, answers signals and
#: moves the progress bar (a block of 256 periods is a few milliseconds of wall time)
BLOCK_PERIODS = 256

_HOOKS = {
    "CableInertia": ("cablesim.compiled.cable_inertia", "compile_cable_inertia"),
    "SwivelHook": ("cablesim.compiled.swivel", "compile_swivel"),
}


def _kernel_builder(registry: Any, obj: Any) -> Callable[[Any], Any] | None:
    """The kernel builder of the registry entry whose factory is ``obj``'s class, or None."""
    entry = registry.entry_for(obj)
    return entry.kernel_builder if entry is not None else None


def _builder(table: dict[str, tuple[str, str]], obj: Any) -> Any:
    entry = table.get(type(obj).__name__)
    if entry is None:
        return None
    return getattr(importlib.import_module(entry[0]), entry[1])


class CompiledRun:
    """The compiled loop of one run (built by :func:`compile_run`)."""

    def __init__(
        self,
        robot: Robot,
        state: RobotState,
        reference: Any,
        controller: CompiledController,
        trajectory: CompiledTrajectory,
        hook: CompiledHook | None,
        *,
        n_periods: int,
        steps_per_period: int,
        record_every: int,
        period: float,
        z0: float,
        bad_warnings: list[int],
        cached_only: bool = False,
    ) -> None:
        from cablesim.compiled.dispatch import HOOK_KINDS, controller_kind, no_hook
        from cablesim.compiled.loop import RecordLayout
        from cablesim.compiled.robot_kernels import robot_params

        self.robot = robot
        self.controller = controller
        self.trajectory = trajectory
        self.hook = hook if hook is not None else CompiledHook(no_hook, (np.zeros(1),))
        self.rp = robot_params(robot)
        self.state = kernel_state(state)
        self.reference = kernel_reference(reference)
        self.output = kernel_output(robot.n_cables)
        self.applied = np.zeros(robot.n_cables)
        winch = robot.drive.input_kind == "motor_torque"  # commands are motor torques
        n_reference = robot.task_kind.position_size
        self.layout = RecordLayout.for_state(self.state, n_reference, winch)
        self.records = np.zeros((BLOCK_PERIODS + 1, self.layout.size))
        #: the states' own tensions beside the record rows, once :meth:`keep_state_tensions`
        #: asks for them (no rows: the loop skips them where they cost)
        self.state_tension = np.zeros((0, robot.n_cables))
        self.stats = np.array([0.0, 0.0, np.inf, -np.inf, 0.0, 0.0, 0.0])
        self.bad_warnings = np.array(bad_warnings, dtype=np.int64)
        self.warnings0 = np.array(
            [int(robot.data.warning[w].number) for w in bad_warnings], dtype=np.int64
        )
        self.clock = np.array([float(robot.data.time)])
        self.n_periods = int(n_periods)
        self.nsub = int(steps_per_period)
        self.stride = int(record_every)
        self.period = float(period)
        self.timestep = float(robot.model.opt.timestep)
        self.z0 = float(z0)
        self.winch = winch
        self.rows = RecordRows(self.layout)
        self._kinds = (
            controller_kind(controller.kernel),
            HOOK_KINDS[self.hook.kernel],
            int(self.rp.drive),
        )
        self._entry = self._entry_point(cached_only)

    def _args(self, k0: int, k1: int) -> tuple[Any, ...]:
        return (
            self.rp,
            self.hook.params,
            self.controller.params,
            self.trajectory.params,
            self.state,
            self.reference,
            self.output,
            self.applied,
            self.records,
            self.layout.start,
            self.layout.width,
            self.stats,
            self.warnings0,
            self.bad_warnings,
            self.clock,
            int(k0),
            int(k1),
            self.n_periods,
            self.nsub,
            self.stride,
            self.period,
            self.timestep,
            self.z0,
            self.winch,
            self.state_tension,
        )

    def _entry_point(self, cached_only: bool = False) -> Any:
        # the loop's machine code for these kinds and argument types, compiled (or loaded from
        # numba's cache) once; calling it directly skips numba's dispatch, which would redo the
        # literal-argument analysis on every call. ``cached_only``: KernelsNotCached instead of
        # compiling. A compile holds the kernel's lock (another process compiling the same
        # kernel is waited for, and its machine code loaded).
        from numba import typeof, types

        from cablesim.compiled import loop
        from cablesim.compiled._cache import KernelsNotCached, compile_locked, load_cached
        from cablesim.compiled.dispatch import loop_for

        run_block = loop_for(self._kinds[0], self.trajectory.kernel, self._kinds[2])
        # a plug-in's kernels make a loop compiled in memory (never cached): compiled here
        in_memory = run_block is not loop.run_block

        signature: tuple[Any, ...] = (
            types.literal(self._kinds[0]),
            types.literal(self._kinds[1]),
            types.literal(self._kinds[2]),
            typeof(self._args(0, 0)),
        )
        found = load_cached(run_block, signature)
        if found is False and cached_only and not in_memory:
            raise KernelsNotCached("the compiled loop of this run is not in the kernel cache")
        #: whether this process compiled the loop's machine code (not loaded it from the cache)
        self.compiled_here = False
        if not found and in_memory:
            run_block.compile(signature)
            self.compiled_here = True
        elif not found:
            self.compiled_here = compile_locked(run_block, signature)
        return getattr(run_block.overloads[signature], "entry_point")  # noqa: B009

    def block_end(self, k0: int) -> int:
        """The period after the last of the block from ``k0``: min(k0 + BLOCK_PERIODS, n + 1)."""
        return min(k0 + BLOCK_PERIODS, self.n_periods + 1)

    def run_block(self, k0: int) -> tuple[int, int, int, int]:
        """Run periods k0 … :meth:`block_end` − 1 (see :func:`cablesim.compiled.loop.run_block`
        for what it returns)."""
        return self.run_periods(k0, self.block_end(k0))

    def run_periods(self, k0: int, k1: int) -> tuple[int, int, int, int]:
        """Run periods k0 … k1 − 1 of the block from ``k0`` (k1 ≤ :meth:`block_end` (k0): the
        record rows hold one block), as :meth:`run_block`.

        Raises:
            ValueError: ``k1`` is past the block's end.
        """
        if k1 > self.block_end(k0):
            raise ValueError(f"periods {k0} … {k1 - 1}: past the block's end {self.block_end(k0)}")
        result = self._entry(*self._kinds, self._args(k0, k1))
        return int(result[0]), int(result[1]), int(result[2]), int(result[3])

    @property
    def kinds(self) -> tuple[int, int, int]:
        """The loop's (controller, step hook, drive) kind codes (:mod:`cablesim.compiled.dispatch`),
        the compile-time constants of its machine code."""
        return self._kinds

    def keep_state_tensions(self) -> None:
        """From the next block on, each record row's state carries its own tensions, in
        :attr:`state_tension` (the rows of the analytic comparison; see
        :func:`cablesim.compiled.loop.run_block`). The machine code is the same."""
        self.state_tension = np.zeros((BLOCK_PERIODS + 1, self.robot.n_cables))

    def records_of(self, rows: int) -> Iterator[tuple[float, dict[str, Any]]]:
        """(t [s], fields) of the first ``rows`` rows, as ``state_record`` builds them."""
        return self.rows.records_of(self.records[:rows])

    def take(self, rows: int) -> np.ndarray:
        """A copy of the first ``rows`` record rows (the buffer is reused by the next block)."""
        return self.records[:rows].copy()

    def payloads(self, block: np.ndarray) -> list[tuple[float, bytes]]:
        """(t [s], JSON payload) of each record row in ``block`` (:meth:`RecordRows.payloads`)."""
        return self.rows.payloads(block)

    def row_arrays(self, row: np.ndarray) -> dict[str, np.ndarray]:
        """The arrays of one record row (views), by field name."""
        return self.rows.row_arrays(row)


class RecordRows:
    """Record rows of one :class:`~cablesim.compiled.loop.RecordLayout` as log records: the
    MuJoCo loop's (:class:`CompiledRun`) and the analytic plant's beside it, whose state may
    have other widths (:mod:`cablesim.compiled.compare`)."""

    def __init__(self, layout: Any) -> None:
        from cablesim.compiled.loop import FIELDS

        self.layout = layout
        self._fields = [
            (name, int(s), int(s + w))
            for name, s, w in zip(FIELDS, layout.start, layout.width, strict=True)
            if w > 0 and name not in ("t", "solver_status")
        ]
        self._status_column = int(layout.start[FIELDS.index("solver_status")])
        self._json = JsonRowEncoder([("t", 0, 1), *self._fields])
        self._protobuf: RecordEncoder | None = None

    def records_of(self, block: np.ndarray) -> Iterator[tuple[float, dict[str, Any]]]:
        """(t [s], fields) of each row of ``block``, as ``state_record`` builds them."""
        fields = self._fields
        status_column = self._status_column
        for values in block.tolist():
            record: dict[str, Any] = {name: values[a:b] for name, a, b in fields}
            record["solver_status"] = STATUS_NAMES[int(values[status_column])]
            yield values[0], record

    def payloads(self, block: np.ndarray) -> list[tuple[float, bytes]]:
        """(t [s], JSON payload) of each record row in ``block``: the bytes
        :meth:`Recorder.record` writes for :meth:`records_of`'s fields (keys sorted), as
        :meth:`packed` builds them."""
        from cablesim.recording.packed import split_payloads

        data, ends = self.packed(block)
        return list(zip(block[:, 0].tolist(), split_payloads(data, ends), strict=True))

    def packed(self, block: np.ndarray, protobuf: bool = False) -> tuple[np.ndarray, np.ndarray]:
        """(bytes, ends): the payloads of the record rows in ``block`` back to back, payload
        ``r`` ending at ``ends[r]`` — JSON (:class:`~cablesim.recording.json_rows.JsonRowEncoder`:
        the bytes :meth:`Recorder.record` writes for :meth:`records_of`'s fields) or, with
        ``protobuf``, the messages a protobuf :class:`Recorder` writes for them — for the whole
        block in one pass."""
        codes = block[:, self._status_column].astype(np.int64)
        if not protobuf:
            return self._json.encode(block, codes, STATUS_NAMES)
        if self._protobuf is None:
            self._protobuf = RecordEncoder([("t", 0, 1), *self._fields])
        return self._protobuf.packed(block, codes, STATUS_NAMES)

    def row_arrays(self, row: np.ndarray) -> dict[str, np.ndarray]:
        """The arrays of one record row (views), by field name."""
        return {name: row[a:b] for name, a, b in self._fields}


def compile_run(
    robot: Robot,
    state: RobotState,
    trajectory: Any,
    controller: Any,
    *,
    n_periods: int,
    steps_per_period: int,
    record_every: int,
    period: float,
    z0: float,
    bad_warnings: list[int],
    controller_kernel: Callable[[Any], Any] | None = None,
    trajectory_kernel: Callable[[Any], Any] | None = None,
    cached_only: bool = False,
) -> tuple[CompiledRun | None, str]:
    """The compiled loop for this run, or ``(None, reason)`` when a part has no kernel.

    The kernels come from the registry entries (:mod:`cablesim.plugins`) whose factory is the
    controller's and the trajectory's class, unless ``controller_kernel`` /
    ``trajectory_kernel`` (an entry's kernel builder) are given.

    Call after ``controller.reset(state)``: the kernels start from the controller's memory then.
    ``cached_only``: raise :class:`~cablesim.compiled._cache.KernelsNotCached` instead of
    compiling machine code that numba's cache does not hold yet.
    """
    try:
        import numba  # noqa: F401
    except ImportError:
        return None, "numba is not installed"
    from cablesim.compiled.dispatch import drive_kind
    from cablesim.compiled.robot_kernels import drive_kernels

    try:
        drive_kind(*drive_kernels(robot.drive))
    except (ValueError, TypeError) as err:
        return None, str(err)
    from cablesim.plugins import controllers, trajectories

    name = type(controller).__name__
    build = controller_kernel or _kernel_builder(controllers, controller)
    if build is None:
        why = "its entry names none" if controllers.entry_for(controller) else "no registry entry"
        return None, f"no compiled kernel for the controller {name} ({why})"
    compiled_controller = build(controller)
    if compiled_controller is None:
        return None, f"the {name} configuration has no compiled kernel"
    build_trajectory = trajectory_kernel or _kernel_builder(trajectories, trajectory)
    compiled_trajectory = build_trajectory(trajectory) if build_trajectory is not None else None
    if compiled_trajectory is None:
        return None, f"no compiled kernel for the trajectory {type(trajectory).__name__}"
    hook = None
    if len(robot.hooks) > 1:
        return None, "more than one step hook"
    if robot.hooks:
        build_hook = _builder(_HOOKS, robot.hooks[0])
        if build_hook is None:
            return None, f"no compiled kernel for the step hook {type(robot.hooks[0]).__name__}"
        hook = build_hook(robot.hooks[0], robot.model, robot.data)
        if hook is None:
            return (
                None,
                f"the step hook {type(robot.hooks[0]).__name__} has no compiled kernel here",
            )
    from cablesim.compiled.dispatch import HOOK_KINDS, is_kernel

    if not is_kernel(compiled_controller.kernel):
        return None, f"the kernel of {name} is not an @numba.njit function"
    if not is_kernel(compiled_trajectory.kernel):
        return None, f"the kernel of {type(trajectory).__name__} is not an @numba.njit function"
    if hook is not None and hook.kernel not in HOOK_KINDS:
        return None, "no compiled loop for this step hook"
    reference = trajectory.evaluate(0.0)
    run = CompiledRun(
        robot,
        state,
        reference,
        compiled_controller,
        compiled_trajectory,
        hook,
        n_periods=n_periods,
        steps_per_period=steps_per_period,
        record_every=record_every,
        period=period,
        z0=z0,
        bad_warnings=bad_warnings,
        cached_only=cached_only,
    )
    return run, ""
