"""Parameter sweeps: one base scenario run over a grid or random samples of its fields, on a
local process pool or a Dask cluster (``cablesim sweep SWEEP.toml``; ``docs/sweep-format.md``).

* :mod:`cablesim.sweep.spec`: the sweep file (:func:`load_sweep`).
* :mod:`cablesim.sweep.cases`: the cases, validated up front (:func:`build_cases`).
* :mod:`cablesim.sweep.worker`: one case on a worker (:func:`run_case`).
* :mod:`cablesim.sweep.results`: ``results.csv``.
* :mod:`cablesim.sweep.execute`: the whole sweep (:func:`run_sweep`).
"""

from cablesim.sweep.cases import Case, build_cases
from cablesim.sweep.execute import ENV_SCHEDULER, SchedulerUnavailable, SweepResult, run_sweep
from cablesim.sweep.spec import SweepError, SweepSpec, load_sweep, parse_sweep
from cablesim.sweep.worker import CaseOutcome, CaseTask, run_case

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
