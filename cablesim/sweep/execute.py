"""Running a sweep: every case on a local process pool or a Dask cluster, into one results table.

:func:`run_sweep` builds and validates every case first (:func:`~cablesim.sweep.cases.build_cases`;
nothing runs if one is invalid), skips the cases an earlier run of the same sweep finished (a
results row with a final status and its MCAP file), and runs the rest:

* locally on a process pool whose workers are forked from a fork server that has imported
  cablesim, MuJoCo and numba once (:mod:`cablesim.sweep.pool`). Workers write their logs
  straight into ``DIR/cases``;
* on a Dask distributed cluster when a scheduler address is given; workers send each log back with
  its outcome and this process writes it, so workers need no shared file system.

Each finished case's row is appended to ``DIR/results.csv`` at once. A case that fails is
recorded, not fatal. Ctrl-C stops the sweep: queued cases are cancelled, running ones are
interrupted (local workers share the terminal's SIGINT and finalise their logs), and what finished
is kept for the rerun.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from cablesim.exceptions import CablesimError
from cablesim.sweep.pool import run_local, worker_context
from cablesim.sweep.results import (
    METRIC_COLUMNS,
    ResultsTable,
    format_cell,
    read_results,
    result_columns,
)
from cablesim.sweep.worker import CaseOutcome, CaseTask, lost_outcome, run_case

if TYPE_CHECKING:
    from cablesim.sweep.cases import Case
    from cablesim.sweep.spec import SweepSpec

__all__ = [
    "ENV_SCHEDULER",
    "EXIT_INTERRUPTED",
    "FINISHED_STATUSES",
    "SchedulerUnavailable",
    "SweepResult",
    "run_sweep",
]

#: environment variable with the Dask scheduler address (``tcp://host:8786``)
ENV_SCHEDULER = "CABLESIM_DASK_SCHEDULER"
#: statuses a rerun keeps: the run reached its outcome (the same inputs give the same outcome);
#: "interrupted" and "error" cases run again
FINISHED_STATUSES = ("completed", "diverged", "failed")
EXIT_INTERRUPTED = 130
#: how long to wait for the Dask scheduler to answer before giving up [s]
_CONNECT_TIMEOUT = 10.0

OnOutcome = Callable[[CaseOutcome], None]


class SchedulerUnavailable(CablesimError):
    """The Dask scheduler cannot be reached, or dask.distributed is not installed."""


@dataclass
class SweepResult:
    """What a sweep did."""

    out_dir: Path
    results_path: Path
    """``results.csv``"""
    parquet_path: Path | None
    rows: list[dict[str, str]]
    """the table's rows, in case order (``results.csv`` as strings)"""
    total: int
    """cases in the sweep"""
    ran: int
    """cases run this time"""
    skipped: int
    """cases finished by an earlier run"""
    interrupted: bool = False
    cases: list[Case] = field(default_factory=list, repr=False)
    wall_time_s: float = 0.0
    """[s] of the whole sweep: validation, workers' start-up, the cases, the table"""

    @property
    def cases_per_s(self) -> float:
        """Cases run this time per second of :attr:`wall_time_s`."""
        return self.ran / self.wall_time_s if self.wall_time_s > 0 else 0.0

    @property
    def failed(self) -> list[dict[str, str]]:
        """Rows of the cases that did not complete."""
        return [r for r in self.rows if r["status"] != "completed"]

    @property
    def exit_code(self) -> int:
        """0: every case completed; 1: one did not (or is missing); 130: interrupted."""
        if self.interrupted:
            return EXIT_INTERRUPTED
        return 1 if self.failed or len(self.rows) < self.total else 0


def run_sweep(
    sweep: SweepSpec | str | os.PathLike[str],
    out_dir: str | os.PathLike[str] | None = None,
    workers: int | None = None,
    scheduler: str | None = None,
    duration: float | None = None,
    quiet: bool = False,
    force: bool = False,
    plugins: Sequence[str] | None = None,
) -> SweepResult:
    """Run every case of ``sweep`` not finished already.

    Args:
        sweep: a checked sweep or a sweep file.
        out_dir: results folder (default ``[run] out``, else ``out/<sweep stem>``).
        workers: local worker processes (default ``[run] workers``, else the CPU count);
            ignored with a scheduler (the cluster has its own).
        scheduler: Dask scheduler address; ``None`` runs on the local pool.
        duration: simulated time [s] of every case, replacing ``[run] duration``.
        quiet: no progress bar.
        force: run every case again, ignoring earlier results.
        plugins: plug-ins (files or module names) every worker loads before its case; default
            the ones :func:`cablesim.plugins.load_plugin` has loaded in this process (load them
            before the sweep: its cases are validated here first).

    Raises:
        SweepError: invalid sweep file or case (nothing has run).
        OutputNotWritable: the results folder cannot be written.
        SchedulerUnavailable: the Dask scheduler cannot be reached.
    """
    start = time.perf_counter()
    if scheduler is None:
        # the fork server imports on the other core while this process validates the cases
        worker_context()
    from cablesim.runner import check_writable
    from cablesim.sweep.cases import build_cases
    from cablesim.sweep.spec import SweepSpec, load_sweep

    spec = sweep if isinstance(sweep, SweepSpec) else load_sweep(sweep)
    cases = build_cases(spec, duration)
    out = Path(out_dir) if out_dir is not None else spec.run.out or Path("out") / spec.name
    cases_dir = out / "cases"
    check_writable(cases_dir / "case.mcap")  # creates DIR/cases and tries a write there

    previous = {} if force else read_results(out / "results.csv")
    kept = [
        previous[c.case_id]
        for c in cases
        if c.case_id in previous and _finished(previous[c.case_id], out)
    ]
    done = {r["case_id"] for r in kept}
    todo = [c for c in cases if c.case_id not in done]

    # connect first: an unreachable cluster leaves no results table behind
    client = _connect(scheduler) if scheduler and todo else None
    try:
        table = ResultsTable(out, result_columns(spec.fields), kept)
        by_id = {c.case_id: c for c in todo}
        bar = None if quiet or not todo else _Progress(spec.name, len(cases), len(kept))

        def on_outcome(outcome: CaseOutcome) -> None:
            case = by_id[outcome.case_id]
            if outcome.log is not None:
                _write_atomic(cases_dir / f"{case.case_id}.mcap", outcome.log)
            table.append(_row(case, outcome, out))
            if bar is not None:
                bar.advance(case, outcome)

        from cablesim.plugins import loaded_plugins
        from cablesim.sweep.worker import task_plugins

        shipped = task_plugins(list(plugins) if plugins is not None else loaded_plugins())
        tasks = [
            CaseTask(
                c.case_id,
                c.text,
                str(spec.base_path),
                None if client is not None else str(cases_dir),
                spec.run.compare,
                shipped,
            )
            for c in todo
        ]
        interrupted = False
        try:
            if client is not None:
                interrupted = _run_dask(tasks, client, on_outcome)
            elif tasks:
                n = workers or spec.run.workers or os.cpu_count() or 1
                interrupted = run_local(tasks, n, on_outcome)
        finally:
            if bar is not None:
                bar.close()
            parquet = table.finish()
    finally:
        if client is not None:
            client.close()
    return SweepResult(
        out_dir=out,
        results_path=table.path,
        parquet_path=parquet,
        rows=table.rows,
        total=len(cases),
        ran=len(table.rows) - len(kept),
        skipped=len(kept),
        interrupted=interrupted,
        cases=cases,
        wall_time_s=time.perf_counter() - start,
    )


# ----------------------------------------------------------------------------------- backends
def _connect(address: str) -> Any:
    """A ``distributed.Client`` of the scheduler at ``address``."""
    try:
        from distributed import Client
    except ImportError as err:
        raise SchedulerUnavailable(
            f"a scheduler address needs dask.distributed (pip install 'cablesim[sweep]'): {err}"
        ) from None
    try:
        return Client(address, timeout=_CONNECT_TIMEOUT)
    except (OSError, TimeoutError, ValueError) as err:
        raise SchedulerUnavailable(f"cannot reach the Dask scheduler at {address}: {err}") from None


def _run_dask(tasks: Sequence[CaseTask], client: Any, on_outcome: OnOutcome) -> bool:
    """Run ``tasks`` on the cluster of ``client``; True if interrupted."""
    from distributed import as_completed

    futures = {client.submit(run_case, t, pure=False): t for t in tasks}
    try:
        for f in as_completed(futures):
            try:
                outcome = f.result()
            except Exception as err:  # the task failed on the cluster (worker lost, ...)
                outcome = lost_outcome(futures[f], err)
            on_outcome(outcome)
    except KeyboardInterrupt:
        client.cancel(list(futures))
        return True
    return False


# ----------------------------------------------------------------------------------- results
def _finished(row: dict[str, str], out: Path) -> bool:
    mcap = row.get("mcap", "")
    return row.get("status") in FINISHED_STATUSES and bool(mcap) and (out / mcap).is_file()


def _row(case: Case, outcome: CaseOutcome, out: Path) -> dict[str, str]:
    mcap = Path("cases") / f"{case.case_id}.mcap"
    summary = outcome.summary
    row: dict[str, Any] = {"case_id": case.case_id, "index": case.index}
    row.update(case.values)
    row.update({k: summary.get(k) for k in METRIC_COLUMNS})
    row.update(
        case_time_s=outcome.case_time_s,
        case_cpu_s=outcome.case_cpu_s,
        status=outcome.status,
        exit_code=outcome.exit_code,
        # one line per row: a cell with line breaks is valid CSV but awkward in every viewer
        message=" | ".join(outcome.message.splitlines()),
        mcap=mcap.as_posix() if (out / mcap).is_file() else "",
    )
    return {k: format_cell(v) for k, v in row.items()}


def _write_atomic(path: Path, data: bytes) -> None:
    tmp = path.with_name(f".{path.name}.tmp")
    tmp.write_bytes(data)
    os.replace(tmp, path)


# ---------------------------------------------------------------------------------- progress
class _Progress:
    """A rich progress bar on stderr, with each failed case printed above it."""

    def __init__(self, name: str, total: int, done: int) -> None:
        from rich.console import Console
        from rich.progress import (
            BarColumn,
            MofNCompleteColumn,
            Progress,
            TextColumn,
            TimeElapsedColumn,
            TimeRemainingColumn,
        )

        self._progress = Progress(
            TextColumn("[bold]{task.description}"),
            BarColumn(),
            MofNCompleteColumn(),
            TextColumn("cases, {task.fields[failed]} failed"),
            TimeElapsedColumn(),
            TimeRemainingColumn(),
            console=Console(stderr=True),
        )
        self._failed = 0
        self._progress.start()
        self._task = self._progress.add_task(name, total=total, completed=done, failed=0)

    def advance(self, case: Case, outcome: CaseOutcome) -> None:
        from rich.markup import escape

        if outcome.status != "completed":
            self._failed += 1
            self._progress.console.print(
                f"[bold]{escape(case.case_id)}[/bold] {escape(outcome.status)}: "
                f"{escape(outcome.message)}",
                soft_wrap=True,
            )
        self._progress.update(self._task, advance=1, failed=self._failed)

    def close(self) -> None:
        self._progress.stop()
