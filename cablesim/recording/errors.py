"""The exception raised by trajectory logging."""

from __future__ import annotations

from cablesim.exceptions import CablesimError

__all__ = ["RecordingError"]


class RecordingError(CablesimError):
    """A trajectory log could not be written, read or recovered (bad path, closed recorder,
    a record that does not match the schema, a file that is not MCAP)."""
