"""The analytic comparison beside the compiled loop: the analytic plant
(:mod:`cablesim.compiled.plants`) under a controller of its own, stepped period by period in
compiled code after each block of the MuJoCo loop, as the Python loop of
:func:`cablesim.runner.run_scenario` steps it beside MuJoCo.

:func:`compile_comparison` builds it; :meth:`CompiledComparison.run_block` runs the periods the
MuJoCo block ran and writes one record row per period (the layout of the MuJoCo loop's rows:
the analytic log topic's records, the same fields the Python loop logs there);
:class:`Deviation` takes the largest deviation of MuJoCo from the plant over the rows of both,
as the runner's ``_accumulate`` does state by state.

Where this runs: plants with kernels (:data:`cablesim.compiled.plants.PLANT_KINDS`), any drive
(the MuJoCo loop keeps each state's own tensions beside its rows, :class:`Deviation` compares
those), and a MuJoCo loop that writes a row every period (the runner asks for that and keeps
the rows it logs).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np
from numba import literally, njit

from cablesim.compiled.borrow import borrowed
from cablesim.compiled.buffers import kernel_output, kernel_reference, kernel_state
from cablesim.compiled.dispatch import call_controller
from cablesim.compiled.loop import FIELDS, RecordLayout, _reference_fields, _write_row
from cablesim.compiled.plant_dop853 import work_arrays
from cablesim.compiled.plants import (
    call_plant_advance,
    call_plant_state,
    plant_kernel_params,
    plant_kernels,
    plant_unsupported,
)
from cablesim.compiled.program import RecordRows
from cablesim.compiled.trajectories import trajectory_kernel

if TYPE_CHECKING:
    from cablesim.compiled.program import CompiledRun

__all__ = [
    "CompiledComparison",
    "Deviation",
    "comparison_unsupported",
    "compile_comparison",
    "plant_block",
]

PLANT_RUNNING = 0
PLANT_COMPLETED = 1
PLANT_CONTROLLER_ERROR = 2
PLANT_FAILED = 4  # the integration failed (the step size vanished)


@njit(cache=True, nogil=True)
def plant_block(controller: int, plant: int, args: tuple[Any, ...]) -> Any:
    """Periods k0 ≤ k < k1 of n of the analytic plant of kind ``plant`` under the controller
    kernel of kind ``controller`` (both compile-time constants), in the order of the runner's
    Python loop: reference → controller → record row → advance over one period → state.
    ``k = n``: the final state's row with the last command.

    ``args`` = (plant_params, controller_params, trajectory_params, st, ref, out, u, y, clock,
    records, start, width, k0, k1, n, period, z0, rtol, atol): ``st`` the plant's state at
    t = k0·period as a kernel state, ``u`` its last input, ``y`` its model state, ``clock[0]`` its
    time [s]. Returns (status, the period it stopped at, rows written, the controller's error
    code or 0)."""
    (
        plant_params_,
        controller_params_,
        trajectory_params_,
        st_,
        ref_,
        out_,
        u_,
        y_,
        clock_,
        records_,
        start_,
        width_,
        k0,
        k1,
        n,
        period,
        z0,
        rtol,
        atol,
    ) = args
    # no reference counting inside the block: the caller holds the arrays (each part borrowed
    # on its own, as the loop's)
    plant_params = borrowed(plant_params_)
    controller_params = borrowed(controller_params_)
    trajectory_params = borrowed(trajectory_params_)
    st = borrowed(st_)
    ref = borrowed(ref_)
    out = borrowed(out_)
    u = borrowed(u_)
    y = borrowed(y_)
    clock = borrowed(clock_)
    records = borrowed(records_)
    start = borrowed(start_)
    width = borrowed(width_)
    literally(controller)
    literally(plant)
    row = 0
    task_ref = np.zeros(width[13])
    ref_pos = np.zeros(3)
    planar = ref.position.shape[0] == 2
    work = work_arrays(y.shape[0])  # the integrator's, for every period of the block
    for k in range(k0, k1):
        t = k * period
        trajectory_kernel(t, trajectory_params, ref)
        _reference_fields(ref, z0, planar, ref_pos, task_ref)
        if k == n:
            if n > 0:
                _write_row(
                    records[row], start, width, t, st, st.tension, ref_pos, ref, task_ref, out
                )
                row += 1
            return PLANT_COMPLETED, k, row, 0
        code = call_controller(controller, t, st, ref, controller_params, out)
        if code != 0:
            return PLANT_CONTROLLER_ERROR, k, row, code
        _write_row(records[row], start, width, t, st, st.tension, ref_pos, ref, task_ref, out)
        row += 1
        for i in range(u.shape[0]):
            u[i] = out.command[i]
        status = call_plant_advance(plant, plant_params, y, u, clock[0], period, rtol, atol, work)
        if status != 0:
            return PLANT_FAILED, k, row, 0
        clock[0] = clock[0] + period
        call_plant_state(plant, plant_params, y, u, clock[0], st)
    return PLANT_RUNNING, k1, row, 0


class CompiledComparison:
    """The analytic plant and its controller in compiled code, beside a :class:`CompiledRun`
    (built by :func:`compile_comparison`)."""

    def __init__(
        self,
        program: CompiledRun,
        plant: Any,
        kind: int,
        plant_params: tuple[Any, ...],
        controller: Any,
        controller_kind: int,
        *,
        rtol: float,
        atol: float,
        cached_only: bool,
    ) -> None:
        self.program = program
        self.plant = plant
        self.controller = controller
        self._kinds = (controller_kind, kind)
        self.plant_params = plant_params
        self.state = kernel_state(plant.state())
        self.reference = kernel_reference(None, program.reference.position.shape[0])
        self.output = kernel_output(program.robot.n_cables)
        kernels = plant_kernels(plant)
        assert kernels is not None
        self._kernels = kernels
        self.u = np.array(self._kernels.held_input(plant), dtype=np.float64)
        self.y = np.array(plant.y, dtype=np.float64)
        self.clock = np.array([float(plant.t)])
        #: the plant's rows: its state's widths (a plant may model fewer passive joints)
        self.layout = RecordLayout.for_state(
            self.state, int(program.layout.width[FIELDS.index("task_reference")]), program.winch
        )
        self.rows = RecordRows(self.layout)
        self.records = np.zeros((program.records.shape[0], self.layout.size))
        self.rtol, self.atol = float(rtol), float(atol)
        self._entry, self.compiled_here = self._entry_point(cached_only)
        self._worker: Any = None  # the thread of start_block, made on first use
        self._pending: Any = None

    def _args(self, k0: int, k1: int) -> tuple[Any, ...]:
        p = self.program
        return (
            self.plant_params,
            self.controller.params,
            p.trajectory.params,
            self.state,
            self.reference,
            self.output,
            self.u,
            self.y,
            self.clock,
            self.records,
            self.layout.start,
            self.layout.width,
            int(k0),
            int(k1),
            p.n_periods,
            p.period,
            p.z0,
            self.rtol,
            self.atol,
        )

    def _entry_point(self, cached_only: bool) -> tuple[Any, bool]:
        from numba import typeof, types

        from cablesim.compiled._cache import entry_point

        signature = (
            types.literal(self._kinds[0]),
            types.literal(self._kinds[1]),
            typeof(self._args(0, 0)),
        )
        return entry_point(plant_block, signature, cached_only)

    def run_block(self, k0: int, k1: int) -> tuple[int, int, int, int]:
        """Run periods k0 … k1 − 1 (k1 ≤ n + 1; see :func:`plant_block`)."""
        result = self._entry(self._kinds[0], self._kinds[1], self._args(k0, k1))
        return int(result[0]), int(result[1]), int(result[2]), int(result[3])

    @property
    def kinds(self) -> tuple[int, int]:
        """The comparison's (controller, analytic plant) kind codes
        (:mod:`cablesim.compiled.dispatch`), the compile-time constants of its machine code."""
        return self._kinds

    def start_block(self, k0: int, k1: int) -> None:
        """Start :meth:`run_block` (k0, k1) on a thread of its own (the kernel runs without the
        interpreter lock, beside the MuJoCo loop's block); :meth:`finish_block` waits for it."""
        if self._worker is None:
            from concurrent.futures import ThreadPoolExecutor

            self._worker = ThreadPoolExecutor(1, thread_name_prefix="cablesim-plant")
        self._pending = self._worker.submit(self.run_block, k0, k1)

    def finish_block(self) -> tuple[int, int, int, int]:
        """What the block :meth:`start_block` started returns (its error, if any, is raised)."""
        assert self._pending is not None, "no block started"
        pending, self._pending = self._pending, None
        return pending.result()

    def close(self) -> None:
        """Wait for a block started and stop the thread of :meth:`start_block`."""
        if self._worker is not None:
            self._worker.shutdown(wait=True)
            self._worker = None
        self._pending = None

    def take(self, rows: int) -> np.ndarray:
        """A copy of the first ``rows`` record rows."""
        return self.records[:rows].copy()

    def payloads(self, block: np.ndarray) -> list[tuple[float, bytes]]:
        """(t [s], JSON payload) of each of the plant's record rows in ``block``."""
        return self.rows.payloads(block)

    def deviation(self, fields: tuple[str, ...]) -> Deviation:
        """A :class:`Deviation` of MuJoCo's rows from this plant's over ``fields``."""
        return Deviation(self.program, fields, plant_layout=self.layout)

    def sync(self) -> None:
        """Give the Python plant the compiled one's time, state and last input."""
        self.plant.t = float(self.clock[0])
        self.plant.y = self.y.copy()
        self._kernels.hold_input(self.plant, self.u.copy())


class Deviation:
    """The largest deviation of MuJoCo from the analytic plant per compared field, over record
    rows of both taken at the same periods (the runner's ``_accumulate``, row by row).

    A MuJoCo row at period k logs the tensions the command of period k produced; the state at
    k (what the Python loop compares) carries its own, under the command held into it: the
    loop keeps those beside the rows (:meth:`CompiledRun.keep_state_tensions`, which
    :func:`compile_comparison` asks for), and :meth:`update` reads them for the block the
    loop ran last (the initial state's included). ``plant_layout``: the plant's rows' layout
    (default: the loop's); a field of other widths on the two sides is NaN, as the runner's
    ``_accumulate`` makes it."""

    def __init__(
        self,
        program: CompiledRun,
        fields: tuple[str, ...],
        plant_layout: RecordLayout | None = None,
    ):
        self._program = program
        self.values = dict.fromkeys(fields, 0.0)
        # field → (MuJoCo's columns, the plant's columns)
        self._ranges: dict[str, tuple[tuple[int, int], tuple[int, int]]] = {}
        layouts = (program.layout, program.layout if plant_layout is None else plant_layout)
        for name in fields:
            i = FIELDS.index(name) if name in FIELDS else -1
            widths = [int(layout.width[i]) if i >= 0 else 0 for layout in layouts]
            if widths[0] == 0 or widths[0] != widths[1]:
                # absent, or of other shapes on the two sides (as np.size(x) == 0 or
                # np.shape(x) != np.shape(y))
                self.values[name] = math.nan
            else:
                a, b = (int(layout.start[i]) for layout in layouts)
                self._ranges[name] = ((a, a + widths[0]), (b, b + widths[1]))

    def update(self, mujoco_rows: np.ndarray, plant_rows: np.ndarray, final: bool) -> None:
        """Rows of the same periods, in order: those of the block the loop ran last (its
        states' tensions are read from the loop's buffer); ``final``: the last row is the final
        state's."""
        rows = min(mujoco_rows.shape[0], plant_rows.shape[0])
        if rows == 0:
            return
        a, b = mujoco_rows[:rows], plant_rows[:rows]
        for name, ((s, e), (sp, ep)) in self._ranges.items():
            x = self._program.state_tension[:rows] if name == "tension" else a[:, s:e]
            y = b[:, sp:ep]
            if name == "orientation":
                na = np.sqrt((x * x).sum(axis=1))
                nb = np.sqrt((y * y).sum(axis=1))
                dot = np.abs((x * y).sum(axis=1)) / np.maximum(na * nb, 1e-300)
                d = 2.0 * np.arccos(np.minimum(1.0, dot))
            else:
                d = np.abs(x - y).max(axis=1)
            self._merge(name, d)

    def _merge(self, name: str, d: np.ndarray) -> None:
        old = self.values[name]
        if math.isnan(old):
            return
        if not np.isfinite(d).all():
            self.values[name] = math.inf
            return
        self.values[name] = max(old, float(d.max()))


def comparison_unsupported(robot: Any, plant: Any) -> str:
    """Why the comparison of ``robot`` with ``plant`` cannot run compiled (``""``: it can)."""
    return plant_unsupported(plant)


def compile_comparison(
    program: CompiledRun,
    plant: Any,
    plant_controller: Any,
    *,
    cached_only: bool = False,
) -> tuple[CompiledComparison | None, str]:
    """The comparison beside ``program`` in compiled code, or ``(None, reason)``. Call after
    ``plant_controller.reset(plant.state())``. ``cached_only``: raise
    :class:`~cablesim.compiled._cache.KernelsNotCached` instead of compiling."""
    from cablesim.analytic.base import ATOL, RTOL
    from cablesim.compiled.dispatch import CONTROLLER_KINDS
    from cablesim.compiled.program import _kernel_builder
    from cablesim.plugins import controllers

    why = comparison_unsupported(program.robot, plant)
    if why:
        return None, why
    entry = plant_kernel_params(plant)
    assert entry is not None
    # the plant's controller is a built-in one (its registry entry's kernel, a built-in kind)
    build = _kernel_builder(controllers, plant_controller)
    compiled = build(plant_controller) if build is not None else None
    if compiled is None or compiled.kernel not in CONTROLLER_KINDS:
        return None, "no compiled kernel for the analytic plant's controller"
    kind, params = entry
    program.keep_state_tensions()
    comparison = CompiledComparison(
        program,
        plant,
        kind,
        params,
        compiled,
        CONTROLLER_KINDS[compiled.kernel],
        rtol=RTOL,
        atol=ATOL,
        cached_only=cached_only,
    )
    return comparison, ""
