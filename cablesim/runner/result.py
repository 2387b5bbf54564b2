"""What a run did: :class:`RunResult` and the command line's exit codes."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

__all__ = ["EXIT_DONE", "EXIT_FAILED", "RunResult"]

EXIT_DONE = 0
EXIT_FAILED = 1


@dataclass
class RunResult:
    """What a run did.

    ``status`` is ``"completed"``, ``"diverged"``, ``"failed"`` (the controller or the
    comparison failed), or ``"interrupted"``; ``exit_code`` is the command line's.
    """

    status: str
    exit_code: int
    path: Path
    """the MCAP file"""
    message: str = ""
    summary: dict[str, Any] = field(default_factory=dict)
    comparison: dict[str, float] | None = None
    """max deviation per field between MuJoCo and the analytic plant (orientation: angle [rad])"""
