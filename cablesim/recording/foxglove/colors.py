"""Cable colours by tension: blue at the lower bound, red at the upper, grey when slack."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from cablesim.recording.foxglove.constants import BLUE, GREY, RED, SLACK_TENSION

__all__ = [
    "tension_colors",
]


def tension_colors(
    tensions: np.ndarray | Sequence[float],
    low: float,
    high: float,
    slack: float = SLACK_TENSION,
) -> np.ndarray:
    """RGBA colours of cables with ``tensions``, shape (m, 4), components in [0, 1].

    Args:
        tensions: cable tensions [N], shape (m,); NaN counts as slack.
        low, high: tension bounds [N]: ``low`` maps to :data:`BLUE`, ``high`` to :data:`RED`,
            linearly in between; values outside are clamped.
        slack: tensions at or below this [N] are :data:`GREY`.
    """
    t = np.asarray(tensions, dtype=float).reshape(-1)
    if not high > low:
        raise ValueError(f"the tension bounds must satisfy low < high, got ({low}, {high})")
    u = np.clip((np.nan_to_num(t, nan=low) - low) / (high - low), 0.0, 1.0)[:, None]
    rgba = (1.0 - u) * np.array(BLUE) + u * np.array(RED)
    rgba[~(t > slack)] = GREY  # NaN compares False: slack
    return rgba
