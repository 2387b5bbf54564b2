"""What a controller's ``solver_status`` says (:attr:`ControlOutput.solver_status`, the log's
``solver_status`` field), and the integer code each name has in the compiled loop
(``KOutput.status``, the record rows): one home for both loops.

- ``optimal``: the tension distribution met the wrench within the bounds (verified);
- ``feasible`` / ``infeasible``: a method that does not keep the bounds itself, checked after it
  (:func:`cablesim.tension.method.checked_tensions`);
- ``pseudo_inverse`` / ``pseudo_inverse:clamped``: the minimum-norm tensions, within the bounds
  or clamped to them;
- ``open_loop``: no distribution (the command is given);
- ``fallback:<policy>``: the wrench was out of reach and the options' fallback policy
  (:data:`~cablesim.control.tension_solution.FALLBACKS` but ``raise``, which raises) gave the
  tensions.
"""

from __future__ import annotations

from cablesim.control.tension_solution import FALLBACKS

__all__ = [
    "FEASIBLE",
    "INFEASIBLE",
    "OPEN_LOOP",
    "OPTIMAL",
    "PSEUDO_INVERSE",
    "PSEUDO_INVERSE_CLAMPED",
    "SOLVER_STATUSES",
    "fallback_status",
    "status_code",
    "status_name",
]

OPTIMAL = "optimal"
FEASIBLE = "feasible"
INFEASIBLE = "infeasible"
PSEUDO_INVERSE = "pseudo_inverse"
PSEUDO_INVERSE_CLAMPED = "pseudo_inverse:clamped"
OPEN_LOOP = "open_loop"


def fallback_status(policy: str) -> str:
    """``"fallback:<policy>"``: the status of tensions a fallback policy gave."""
    return f"fallback:{policy}"


#: every status by its code (the compiled loop's ``KOutput.status[0]``, a record row's
#: ``solver_status`` column)
SOLVER_STATUSES: tuple[str, ...] = (
    OPTIMAL,
    FEASIBLE,
    INFEASIBLE,
    PSEUDO_INVERSE,
    PSEUDO_INVERSE_CLAMPED,
    OPEN_LOOP,
    *(fallback_status(policy) for policy in FALLBACKS if policy != "raise"),
)


def status_code(name: str) -> int:
    """The code of a ``solver_status`` name.

    Raises:
        ValueError: a name no controller reports (the message lists the known ones).
    """
    try:
        return SOLVER_STATUSES.index(name)
    except ValueError:
        raise ValueError(f"no solver status {name!r}; known: {SOLVER_STATUSES}") from None


def status_name(code: int) -> str:
    """The ``solver_status`` name of a code (:func:`status_code`'s inverse)."""
    return SOLVER_STATUSES[int(code)]
