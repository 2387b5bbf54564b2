"""The results table of a sweep: ``results.csv``, one row per case, and ``results.parquet`` when
pyarrow is installed.

Columns: ``case_id``, ``index``, one column per swept field (named by its path, values as TOML
writes them: ``400.0``, ``true``, ``"lp"`` without the quotes, ``[1.0, 2.0]``), then the run's
metrics (:data:`METRIC_COLUMNS`: the run's summary, with the errors after the reference settles
of :mod:`cablesim.settling`), ``status``, ``exit_code``, ``message`` and ``mcap`` (the case's
log, relative to the table's folder). Missing numbers are empty cells.

The file grows one row per finished case (appended and flushed at once), so a sweep that is
killed keeps every finished row; :func:`read_results` reads such a file back for the rerun, and
the end of a sweep rewrites the table in case order.
"""

from __future__ import annotations

import csv
import importlib.util
import math
import os
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import IO, Any

from cablesim.settling import SETTLING_FRACTION, settling_metrics
from cablesim.sweep.toml_text import dumps_value

__all__ = [
    "METRIC_COLUMNS",
    "SETTLING_FRACTION",
    "STATUS_COLUMNS",
    "ResultsTable",
    "check_results_file",
    "format_cell",
    "read_results",
    "result_columns",
    "settling_metrics",
]

#: columns taken from the run summary (:attr:`cablesim.runner.RunResult.summary`), named by its
#: keys, units in the suffix; wall_time_s is the simulation loop's, case_time_s the whole case's
#: (and case_cpu_s its worker process's CPU time, every thread)
METRIC_COLUMNS = (
    "max_position_error_m",
    "final_position_error_m",
    "settling_time_s",
    "max_orientation_error_rad",
    "min_tension_n",
    "max_tension_n",
    "max_motor_torque_nm",
    "infeasible_tension_steps",
    "simulated_time_s",
    "wall_time_s",
)
STATUS_COLUMNS = ("case_time_s", "case_cpu_s", "status", "exit_code", "message", "mcap")


def result_columns(fields: Sequence[str]) -> list[str]:
    """The table's header for a sweep over ``fields``."""
    return ["case_id", "index", *fields, *METRIC_COLUMNS, *STATUS_COLUMNS]


def format_cell(value: Any) -> str:
    """A value as a CSV cell: numbers with ``repr`` (exact), None as empty, strings verbatim,
    anything else as TOML writes it."""
    if value is None:
        return ""
    if isinstance(value, str):
        return value
    if isinstance(value, float) and math.isnan(value):
        return "nan"
    return dumps_value(value)


def read_results(path: str | os.PathLike[str]) -> dict[str, dict[str, str]]:
    """The rows of an existing table by case id (empty when there is none); a row cut short by
    a killed sweep is dropped."""
    p = Path(path)
    if not p.is_file():
        return {}
    rows: dict[str, dict[str, str]] = {}
    with p.open(newline="", encoding="utf-8") as f:
        reader = csv.DictReader(f)
        n = len(reader.fieldnames or ())
        for row in reader:
            if None in row or len(row) != n or any(v is None for v in row.values()):
                continue  # more or fewer cells than the header: a cut line
            if row.get("case_id") and row.get("mcap") is not None:
                rows[row["case_id"]] = row
    return rows


#: how each results file of a sweep begins: the table's header, Parquet's magic
_RESULTS_STARTS = {".csv": b"case_id,index,", ".parquet": b"PAR1"}


def check_results_file(path: Path) -> None:
    """Refuse to replace ``path`` unless it is a sweep's results table (``results.csv``,
    ``results.parquet``): the output folder a sweep file names may hold other files.

    Raises:
        OutputNotWritable: the file exists and is something else.
    """
    if not (path.exists() or path.is_symlink()):
        return
    start = _RESULTS_STARTS.get(path.suffix, b"")
    try:
        with path.open("rb") as f:
            head = f.read(len(start))
    except OSError:
        head = b""
    if path.is_symlink() or not path.is_file() or not start or head != start:
        from cablesim.runner import OutputNotWritable

        raise OutputNotWritable(
            f"refusing to overwrite {path}: it exists and is not a sweep's results table; "
            "move it away or choose another [run] out or --out folder"
        )


class ResultsTable:
    """``results.csv`` in ``folder``: started with the rows kept from an earlier run, grown one
    finished case at a time, rewritten in order by :meth:`finish`."""

    def __init__(
        self, folder: Path, columns: Sequence[str], kept: Iterable[Mapping[str, str]] = ()
    ) -> None:
        self.path = folder / "results.csv"
        check_results_file(self.path)
        check_results_file(self.path.with_suffix(".parquet"))
        self.columns = list(columns)
        self.rows: list[dict[str, str]] = [self._fit(r) for r in kept]
        self._write_all(self.rows)
        self._file: IO[str] | None = self.path.open("a", newline="", encoding="utf-8")
        self._writer = csv.DictWriter(self._file, self.columns, lineterminator="\n")

    def append(self, row: Mapping[str, str]) -> None:
        """Add one row and flush it to the file."""
        fitted = self._fit(row)
        self.rows.append(fitted)
        if self._file is not None:
            self._writer.writerow(fitted)
            self._file.flush()

    def finish(self) -> Path | None:
        """Rewrite the table sorted by case index; write ``results.parquet`` if pyarrow is
        installed. Returns the Parquet file, or None."""
        if self._file is not None:
            self._file.close()
            self._file = None
        self.rows.sort(key=lambda r: (int(r.get("index") or 0), r.get("case_id", "")))
        self._write_all(self.rows)
        if importlib.util.find_spec("pyarrow") is None:
            return None
        import pyarrow.csv as pa_csv
        import pyarrow.parquet as pq

        # pyarrow infers each column's type from the CSV (numbers, booleans, strings)
        table = pa_csv.read_csv(self.path)
        target = self.path.with_suffix(".parquet")
        pq.write_table(table, target)
        return target

    def _fit(self, row: Mapping[str, str]) -> dict[str, str]:
        return {c: str(row.get(c, "") or "") for c in self.columns}

    def _write_all(self, rows: Sequence[Mapping[str, str]]) -> None:
        # written next to the table and renamed over it: a killed sweep never leaves half a file
        tmp = self.path.with_name(f".{self.path.name}.tmp")
        with tmp.open("w", newline="", encoding="utf-8") as f:
            writer = csv.DictWriter(f, self.columns, lineterminator="\n")
            writer.writeheader()
            writer.writerows(rows)
        os.replace(tmp, self.path)
