"""Parameter sweeps: one base scenario run over a grid or random samples of its fields, on a
local process pool or a Dask cluster (``cablesim sweep SWEEP.toml``; ``docs/sweep-format.md``).

* :mod:`cablesim.sweep.spec`: the sweep file (:func:`load_sweep`).
* :mod:`cablesim.sweep.cases`: the cases, validated up front (:func:`build_cases`).
* :mod:`cablesim.sweep.worker`: one case on a worker (:func:`run_case`).
* :mod:`cablesim.sweep.pool`: the local process pool and its fork server.
* :mod:`cablesim.sweep.results`: ``results.csv``.
* :mod:`cablesim.sweep.execute`: the whole sweep (:func:`run_sweep`).

The names load on first use: ``cablesim sweep`` starts the local pool's fork server before the
scenario modules are imported, so the server imports on the other core meanwhile.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from cablesim.sweep.cases import Case, build_cases
    from cablesim.sweep.execute import (
        ENV_SCHEDULER,
        SchedulerUnavailable,
        SweepResult,
        run_sweep,
    )
    from cablesim.sweep.spec import SweepError, SweepSpec, load_sweep, parse_sweep
    from cablesim.sweep.worker import CaseOutcome, CaseTask, run_case

_LAZY = {
    "Case": "cablesim.sweep.cases",
    "build_cases": "cablesim.sweep.cases",
    "ENV_SCHEDULER": "cablesim.sweep.execute",
    "SchedulerUnavailable": "cablesim.sweep.execute",
    "SweepResult": "cablesim.sweep.execute",
    "run_sweep": "cablesim.sweep.execute",
    "SweepError": "cablesim.sweep.spec",
    "SweepSpec": "cablesim.sweep.spec",
    "load_sweep": "cablesim.sweep.spec",
    "parse_sweep": "cablesim.sweep.spec",
    "CaseOutcome": "cablesim.sweep.worker",
    "CaseTask": "cablesim.sweep.worker",
    "run_case": "cablesim.sweep.worker",
}

__all__ = [
    "ENV_SCHEDULER",
    "Case",
    "CaseOutcome",
    "CaseTask",
    "SchedulerUnavailable",
    "SweepError",
    "SweepResult",
    "SweepSpec",
    "build_cases",
    "load_sweep",
    "parse_sweep",
    "run_case",
    "run_sweep",
]


def __getattr__(name: str) -> Any:
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'cablesim.sweep' has no attribute {name!r}")
    return getattr(importlib.import_module(module), name)
