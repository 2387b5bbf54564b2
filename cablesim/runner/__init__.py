"""Running a scenario: robot, initial state, trajectory, controller, control loop, MCAP log.

:func:`run_scenario` steps the robot one control period at a time: state → reference →
controller → ``robot.step(command, steps_per_period)`` (zero-order hold) → record. The record at
control instant t_k = k·T pairs the state at t_k with the command applied on [t_k, t_k + T) and the
tensions that command produced at t_k (``robot.applied_tensions``); the last record is the final
state at the end of the run, under the last command still held.

A run always leaves a finalised MCAP file: when the simulation diverges (non-finite state, a
MuJoCo bad-state warning), the controller fails, or SIGINT/SIGTERM arrives, the loop stops, the log
is closed with everything recorded so far, and :class:`RunResult` says why (exit code 1, or 130 /
143 for the signals).
"""

from cablesim.runner.compiled_loop import compile_loop, compile_program
from cablesim.runner.metadata import RUN_METADATA_NAME
from cablesim.runner.output import (
    MCAP_MAGIC,
    OutputNotWritable,
    check_writable,
    is_cablesim_log,
    output_path,
)
from cablesim.runner.report import TENSION_ZERO_TOL
from cablesim.runner.result import EXIT_DONE, EXIT_FAILED, RunResult
from cablesim.runner.run import ENGINES, EngineUnavailable, run_scenario
from cablesim.runner.setup import prepare_run

__all__ = [
    "ENGINES",
    "EXIT_DONE",
    "EXIT_FAILED",
    "MCAP_MAGIC",
    "RUN_METADATA_NAME",
    "TENSION_ZERO_TOL",
    "EngineUnavailable",
    "OutputNotWritable",
    "RunResult",
    "check_writable",
    "compile_loop",
    "compile_program",
    "is_cablesim_log",
    "output_path",
    "prepare_run",
    "run_scenario",
]
