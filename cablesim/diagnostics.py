"""What went wrong physically during a run: slack cables, tensions above the rating, the platform
outside the frame, commands at their limits, and cable interference.

:class:`RunDiagnostics` is fed the recorded rows of a run — the compiled loop hands it each block
of record rows, the Python loop each record (buffered into blocks of the same size) — and
evaluates every condition over a block in one numba kernel
(:mod:`cablesim.diagnostics_kernel`; the numpy evaluation, vectorised over the block, is its
reference). Both loops record the same rows, so both give the same counts. The counts are over the
**recorded** control instants: with ``[recording] rate`` below the control rate, a condition that
lasts less than a record period between two records is not seen (the summary says the record period
the counts refer to). The same rows give how the tracking ended (:meth:`RunDiagnostics.settling`:
the error at the last record and the settling time, :class:`cablesim.settling.SettlingTracker`).

Conditions, per record (a record is the state at a control instant with the command applied
from it):

- **slack**: some cable carries at most :data:`SLACK_TENSION` (no tension), on robots whose
  cables can go slack (``robot.drive.can_go_slack``, :mod:`cablesim.drives`). A rigid cable
  (``rigid_pulley``) is an inextensible tendon that stays taut in the model: a tension of 0 N
  there is the tension
  distribution's lower bound t_min = 0 (paper 001's minimum-torque LP sets two of four cables to
  it on purpose), not slack, so it is not counted; a rigid cable that would have to push is;
- **pushing**: some tension below −:data:`SLACK_TENSION`: a rigid cable that would have to push,
  which no cable can (the rigid model is no longer the robot);
- **over rating**: some tension above the cable's rating (the actuators' range, see
  :func:`cablesim.workspace.default_tension_max`);
- **outside frame**: ``platform_center`` outside the anchors' bounding box (a flat axis of a
  suspended robot down to the floor, :func:`cablesim.workspace.compute.frame_bounds`; the task's
  coordinates: x, y for planar robots, x, y, z for spatial ones);
- **command at limit**: some command (motor torque, or tension for force drives) at or beyond
  its actuator's ``ctrlrange`` (MuJoCo clips it there);
- **cable–cable**: two cables closer than their diameter; **cable–platform**: a cable through a
  box of the platform (:mod:`cablesim.workspace.interference`).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from cablesim.control.tension_solution import BOUND_TOL
from cablesim.evaluation import KernelChoice
from cablesim.settling import SettlingTracker
from cablesim.workspace.interference import InterferenceModel, rotations_from_quaternions

if TYPE_CHECKING:
    from cablesim.robot import Robot

__all__ = [
    "BUFFER_ROWS",
    "CONDITIONS",
    "FRAME_TOL",
    "LIMIT_TOL",
    "SLACK_TENSION",
    "ConditionCount",
    "RunDiagnostics",
]

#: a cable at or below this tension [N] is slack: the tension solvers' bound tolerance (a cable
#: commanded to t_min = 0 comes out within it)
SLACK_TENSION = BOUND_TOL
#: relative tolerance of "at the limit": a command within 1e-9·max(1, |limit|) of its ctrlrange
#: bound is at it (the controllers clamp to the bound exactly; rounding is ~1e-16 relative)
LIMIT_TOL = 1e-9
#: the platform is outside the frame when more than this [m] beyond the anchors' bounding box
FRAME_TOL = 1e-9
#: rows the Python loop buffers before evaluating them (the compiled loop's block size)
BUFFER_ROWS = 256

#: condition key → (summary label, what the warning says)
CONDITIONS: dict[str, tuple[str, str]] = {
    "slack": ("slack cable", "a cable was slack"),
    "pushing": ("pushing cable", "a cable would have had to push (negative tension)"),
    "over_rating": ("tension above rating", "a tension exceeded the cable rating"),
    "outside_frame": ("platform outside frame", "the platform was outside the frame"),
    "command_limit": ("command at limit", "a command was at its actuator limit"),
    "cable_cable": ("cable-cable interference", "two cables were closer than their diameter"),
    "cable_platform": ("cable through platform", "a cable passed through the platform"),
}

#: condition key → its row in the evaluation's outputs (the kernel's order)
_ROW = {key: index for index, key in enumerate(CONDITIONS)}


def _kernel() -> Any:
    """The numba kernel (compiled or loaded from numba's cache on first use), None without
    numba."""
    try:
        from cablesim.diagnostics_kernel import evaluate_block
    except ImportError:
        return None
    return evaluate_block


@dataclass
class ConditionCount:
    """How often one condition held."""

    records: int = 0
    """records in which it held"""
    first_t: float = math.nan
    """time of the first such record [s] (NaN: never)"""
    which: set[str] = field(default_factory=set)
    """the cables (or cable pairs, or platform boxes) involved"""


class RunDiagnostics:
    """Counts of the physical conditions of a run, over its records.

    Args:
        robot: the robot (its ratings, frame, actuator ranges and interference model are read
            once; its state is not changed).
        record_period: time between records [s].
        method: "numba" (:mod:`cablesim.diagnostics_kernel`, ~0.1 µs a record plus the
            interference test), "numpy" (the reference, vectorised over a block), "auto"
            (numba where it imports), or "cached" (numba where its machine code for this robot
            is in numba's cache at the first block, else numpy: a run that must not wait
            seconds for the kernel's compile; the settling metrics' kernel likewise).
    """

    def __init__(self, robot: Robot, record_period: float, method: str = "auto") -> None:
        choice = KernelChoice(method, _kernel, "the diagnostics kernel")
        from cablesim.workspace.compute import default_tension_max
        from cablesim.workspace.geometry import GRID_DIM

        model = robot.model
        self.cable_names = tuple(robot.cable_names)
        self.slack_applies = robot.drive.can_go_slack
        self.record_period = float(record_period)
        self.rating = default_tension_max(robot)
        self._dims = GRID_DIM[robot.task]
        anchors = np.array(
            [robot.data.site(f"anchor_{i}").xpos for i in range(1, robot.n_cables + 1)]
        )
        from cablesim.workspace.compute import frame_bounds

        self.frame_low, self.frame_high = frame_bounds(anchors, self._dims)
        ids = robot.kernel_ids()["actuators"]
        limited = model.actuator_ctrllimited[ids].astype(bool)
        lo = np.where(limited, model.actuator_ctrlrange[ids, 0], -np.inf)
        hi = np.where(limited, model.actuator_ctrlrange[ids, 1], np.inf)
        self.command_low = lo
        self.command_high = hi
        # where "at the limit" starts (unlimited actuators: never)
        lo_r, hi_r = model.actuator_ctrlrange[ids, 0], model.actuator_ctrlrange[ids, 1]
        self._command_high_at = np.where(
            limited, hi_r - LIMIT_TOL * np.maximum(1.0, np.abs(hi_r)), np.inf
        )
        self._command_low_at = np.where(
            limited, lo_r + LIMIT_TOL * np.maximum(1.0, np.abs(lo_r)), -np.inf
        )
        self.interference = InterferenceModel.from_robot(robot)
        self._pair_names = self.interference.pair_names()
        self.records = 0
        self.cpu_s = 0.0
        """CPU time spent evaluating the records [s] (of the thread that evaluates them)"""
        self.counts = {key: ConditionCount() for key in CONDITIONS}
        self.tracking = SettlingTracker("cached" if method == "cached" else "auto")
        self._rows: list[tuple[float, Any, Any, Any, Any, Any]] = []
        self._choice = choice
        self._kernel_inputs = self._kernel_arguments()
        # per condition: the names of the columns of the evaluation's ``which``
        cables = self.cable_names
        self._names: tuple[tuple[str, ...], ...] = (cables,) * 3
        self._names += (("platform_center",), cables, tuple(self._pair_names), cables)
        width = max(len(cables), len(self._pair_names), 1)
        self._out_rows = np.zeros(len(CONDITIONS), dtype=np.int64)
        self._out_first = np.zeros(len(CONDITIONS), dtype=np.int64)
        self._out_which = np.zeros((len(CONDITIONS), width), dtype=np.bool_)

    def _kernel_arguments(self) -> tuple[Any, ...]:
        """The thresholds and the interference model as :func:`evaluate_block` takes them
        (the same products and sums the numpy evaluation forms)."""
        m = len(self.cable_names)
        model = self.interference
        return (
            bool(self.slack_applies),
            float(SLACK_TENSION),
            np.ascontiguousarray(np.broadcast_to(self.rating * (1.0 + LIMIT_TOL), (m,))),
            np.ascontiguousarray(self.frame_low - FRAME_TOL, dtype=float),
            np.ascontiguousarray(self.frame_high + FRAME_TOL, dtype=float),
            np.ascontiguousarray(self._command_high_at, dtype=float),
            np.ascontiguousarray(self._command_low_at, dtype=float),
            model.contact_distances(),
            model.kernel_arguments(),
        )

    # ------------------------------------------------------------------------------ feeding
    def add_record(
        self,
        t: float,
        position: np.ndarray,
        orientation: np.ndarray,
        tension: np.ndarray,
        command: np.ndarray,
        reference: np.ndarray | None = None,
    ) -> None:
        """One record (buffered; evaluated every :data:`BUFFER_ROWS` records and by
        :meth:`flush`). Arguments as :meth:`add_rows`, for one row."""
        self._rows.append(
            (
                float(t),
                np.array(position, dtype=float),
                np.array(orientation, dtype=float),
                np.array(tension, dtype=float),
                np.array(command, dtype=float),
                np.full(3, np.nan) if reference is None else np.array(reference, dtype=float),
            )
        )
        if len(self._rows) >= BUFFER_ROWS:
            self.flush()

    def flush(self) -> None:
        """Evaluate the buffered records."""
        if not self._rows:
            return
        rows, self._rows = self._rows, []
        t, p, q, ten, cmd, ref = (np.array(c) for c in zip(*rows, strict=True))
        self.add_rows(t, p, q, ten, cmd, ref)

    def add_rows(
        self,
        t: np.ndarray,
        position: np.ndarray,
        orientation: np.ndarray,
        tension: np.ndarray,
        command: np.ndarray,
        reference: np.ndarray | None = None,
    ) -> None:
        """Evaluate N records.

        Args:
            t: record times [s], shape (N,).
            position: ``platform_center`` [m], shape (N, 3).
            orientation: platform quaternions [w, x, y, z], shape (N, 4).
            tension: cable tensions [N], shape (N, m).
            command: the commands applied (motor torques [N·m], or tensions [N] for force
                drives), shape (N, m).
            reference: the reference position [m], shape (N, 3) (``None``: not followed, the
                tracking metrics stay empty).
        """
        t = np.asarray(t, dtype=float)
        if t.size == 0:
            return
        records = np.column_stack(
            [np.asarray(c, dtype=float) for c in (position, orientation, tension, command)]
        )
        m = len(self.cable_names)
        columns = np.array([0, 3, 7, 7 + m], dtype=np.int64)
        self._add_records(t, records, columns, position, reference)

    def _add_records(
        self,
        t: np.ndarray,
        records: np.ndarray,
        columns: np.ndarray,
        position: np.ndarray,
        reference: np.ndarray | None,
    ) -> None:
        """Evaluate N records, the rows of ``records`` (N, W) float64 whose position,
        orientation, tension and command (as :meth:`add_rows` takes them) start at the columns
        ``columns`` (4,) int64 (:func:`~cablesim.diagnostics_kernel.evaluate_block` reads them
        in place); ``position`` and ``reference`` (N, 3) as :meth:`add_rows` takes them."""
        start = time.thread_time()
        try:
            self._evaluate(t, records, columns)
            self.tracking.add(
                t, position, np.full((t.size, 3), np.nan) if reference is None else reference
            )
        finally:
            self.cpu_s += time.thread_time() - start

    def _evaluate(self, t: np.ndarray, records: np.ndarray, columns: np.ndarray) -> None:
        """Count the conditions of the records at times ``t`` (``records``, ``columns``: as
        :meth:`_add_records` takes them): by the kernel or the numpy reference
        (:meth:`_evaluate_numpy`), which fill the same outputs."""
        rows, first, which = self._out_rows, self._out_first, self._out_which
        self._choice.call(
            records, columns, *self._kernel_inputs, rows, first, which,
            otherwise=self._evaluate_numpy,
        )  # fmt: skip
        self.records += t.size
        for index, key in enumerate(CONDITIONS):
            n = int(rows[index])
            if not n:
                continue
            count = self.counts[key]
            count.records += n
            if math.isnan(count.first_t):
                count.first_t = float(t[first[index]])
            names = self._names[index]
            count.which.update(names[k] for k in np.flatnonzero(which[index, : len(names)]))

    def _evaluate_numpy(
        self, records: np.ndarray, columns: np.ndarray, *inputs_and_outputs: Any
    ) -> None:
        """The reference evaluation, vectorised over the block with numpy, of the thresholds
        and the interference model this object holds: called with the arguments of
        :func:`cablesim.diagnostics_kernel.evaluate_block`, it fills the same outputs, its last
        three (``rows``, ``first``, ``which``; the inputs between are the kernel's copies of
        the thresholds and the model, not read)."""
        rows, first, which = inputs_and_outputs[-3:]
        a, b, c, e = (int(k) for k in columns)
        m = len(self.cable_names)
        position, orientation = records[:, a : a + 3], records[:, b : b + 4]
        tension, command = records[:, c : c + m], records[:, e : e + m]
        rows[:] = 0
        first[:] = -1
        which[:, :] = False

        def mark(key: str, mask: np.ndarray) -> None:
            """Condition ``key`` held where ``mask`` (N, columns)."""
            index = _ROW[key]
            held = mask.any(axis=1)
            rows[index] = int(held.sum())
            if rows[index]:
                first[index] = int(np.argmax(held))
            which[index, : mask.shape[1]] = mask.any(axis=0)

        # NaN compares false: a NaN tension is not counted (it is not a slack cable)
        if self.slack_applies:
            mark("slack", tension <= SLACK_TENSION)
        mark("pushing", tension < -SLACK_TENSION)
        mark("over_rating", tension > self.rating * (1.0 + LIMIT_TOL))
        p = position[:, : self._dims]
        outside = (p < self.frame_low - FRAME_TOL) | (p > self.frame_high + FRAME_TOL)
        mark("outside_frame", outside.any(axis=1)[:, None])
        at_limit = (command >= self._command_high_at) | (command <= self._command_low_at)
        mark("command_limit", at_limit)
        finite = np.all(np.isfinite(position), axis=1) & np.all(np.isfinite(orientation), axis=1)
        if finite.any():
            q = np.where(finite[:, None], orientation, [1.0, 0.0, 0.0, 0.0])
            pos = np.where(finite[:, None], position, 0.0)
            rotations = rotations_from_quaternions(q)
            # a "cached" fall-back: the interference test in numpy too (its kernel would compile)
            result = self.interference.check(pos, rotations, self._choice.inner_method)
            mark("cable_cable", result.pair_hit & finite[:, None])
            mark("cable_platform", result.through & finite[:, None])

    def add_compiled_rows(self, program: Any, block: np.ndarray) -> None:
        """Evaluate a block of the compiled loop's record rows (``CompiledRun.take``)."""
        from cablesim.compiled.loop import FIELDS

        layout = program.layout

        def column(name: str) -> np.ndarray:
            i = FIELDS.index(name)
            a = int(layout.start[i])
            return block[:, a : a + int(layout.width[i])]

        command = "motor_torque" if program.winch else "tension_command"
        names = ("position", "orientation", "tension", command)
        columns = np.array([int(layout.start[FIELDS.index(name)]) for name in names], np.int64)
        records = np.ascontiguousarray(block, dtype=float)
        self._add_records(
            column("t")[:, 0],
            records,
            columns,
            column("position"),
            column("reference_position"),
        )

    # ------------------------------------------------------------------------------ reporting
    def summary(self) -> dict[str, Any]:
        """Counts per condition: {key: {"records", "time_s", "first_t_s", "which"}}, with
        "records" (all records evaluated) and "record_period_s"."""
        self.flush()
        out: dict[str, Any] = {
            "records": self.records,
            "record_period_s": self.record_period,
            "cpu_time_s": self.cpu_s,
            "slack_applies": self.slack_applies,
        }
        for key, c in self.counts.items():
            out[key] = {
                "records": c.records,
                "time_s": c.records * self.record_period,
                "first_t_s": None if math.isnan(c.first_t) else c.first_t,
                "which": sorted(c.which),
            }
        return out

    def settling(self) -> dict[str, float | None]:
        """How the tracking ended over the records fed with their reference
        (:meth:`cablesim.settling.SettlingTracker.metrics`): ``final_position_error_m`` [m],
        ``settling_time_s`` [s]."""
        self.flush()
        return self.tracking.metrics()

    def warnings(self) -> list[str]:
        """One line per condition that held at least once."""
        self.flush()
        lines = []
        for key, c in self.counts.items():
            if not c.records:
                continue
            what = CONDITIONS[key][1]
            which = f" ({', '.join(sorted(c.which))})" if c.which else ""
            lines.append(
                f"{what} in {c.records} of {self.records} records "
                f"({c.records * self.record_period:.6g} s), first at t = {c.first_t:.6g} s{which}"
            )
        return lines

    def metadata(self) -> dict[str, str]:
        """The counts as a flat str → str mapping for the log's metadata."""
        self.flush()
        out = {"records": str(self.records), "record_period": repr(self.record_period)}
        for key, c in self.counts.items():
            out[f"{key}.records"] = str(c.records)
            out[f"{key}.first_t"] = "" if math.isnan(c.first_t) else repr(c.first_t)
            out[f"{key}.which"] = ",".join(sorted(c.which))
        out["warnings"] = "\n".join(self.warnings())
        return out
