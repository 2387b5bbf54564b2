"""Checks of a run before it steps: the reference against the frame, the wrench-feasible set and
the interference-free set (:mod:`~cablesim.checks.preflight`), and the initial state against the
static equilibrium the overrides imply (:mod:`~cablesim.checks.equilibrium`)."""

from cablesim.checks.equilibrium import (
    EQUILIBRIUM_TOL,
    EquilibriumOutcome,
    EquilibriumUnavailable,
    equilibrium_residual,
    restore_equilibrium,
)
from cablesim.checks.preflight import (
    PREFLIGHT_SAMPLES,
    PreflightFailed,
    PreflightIssue,
    PreflightReport,
    preflight_check,
    tension_limits,
)

__all__ = [
    "EQUILIBRIUM_TOL",
    "PREFLIGHT_SAMPLES",
    "EquilibriumOutcome",
    "EquilibriumUnavailable",
    "PreflightFailed",
    "PreflightIssue",
    "PreflightReport",
    "equilibrium_residual",
    "preflight_check",
    "restore_equilibrium",
    "tension_limits",
]
