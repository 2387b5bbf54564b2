"""Cable colours: a tension colormap between the tension bounds, and the look of a slack cable.

Pure numpy; the renderer applies these to the cables' scene geoms each frame.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "SLACK_RGBA",
    "SLACK_TENSION",
    "SLACK_WIDTH_SCALE",
    "TENSION_STOPS",
    "tension_rgba",
]

#: Colormap stops from the lower to the upper tension bound: blue, cyan, green, yellow, red (a
#: coarse "jet"). Grey is kept out of it so that slack cables stand apart.
TENSION_STOPS = np.array(
    [
        [0.10, 0.25, 0.95],
        [0.05, 0.80, 0.90],
        [0.15, 0.80, 0.20],
        [0.95, 0.85, 0.10],
        [0.90, 0.10, 0.08],
    ]
)

#: A cable whose tension is at or below this [N] is drawn slack. Elastic cables read exactly 0 N
#: when slack; the unilateral pulley's soft tendon limit leaves forces of ~1e-6 N at the verge of
#: slackness; every controller bound (t_min, default 1 N) lies far above 1e-3 N.
SLACK_TENSION = 1e-3
#: colour of a slack cable (mid grey, opaque)
SLACK_RGBA = np.array([0.55, 0.55, 0.55, 1.0], dtype=np.float32)
#: a slack cable is drawn this fraction of the model's tendon width
SLACK_WIDTH_SCALE = 0.4


def tension_rgba(
    tensions: np.ndarray, low: float, high: float, slack: float = SLACK_TENSION
) -> tuple[np.ndarray, np.ndarray]:
    """Colours of cables with ``tensions``.

    Args:
        tensions: cable tensions [N], shape (m,); NaN counts as slack.
        low, high: tension bounds [N] mapped to the first and last colormap stop (values outside
            are clamped).
        slack: tensions at or below this [N] are drawn slack.

    Returns:
        (rgba, is_slack): float32 colours, shape (m, 4), and a bool mask, shape (m,).
    """
    t = np.asarray(tensions, dtype=float)
    span = high - low if high > low else 1.0
    u = np.clip((np.nan_to_num(t, nan=low) - low) / span, 0.0, 1.0)
    x = u * (len(TENSION_STOPS) - 1)
    k = np.minimum(x.astype(int), len(TENSION_STOPS) - 2)
    w = (x - k)[:, None]
    rgb = (1.0 - w) * TENSION_STOPS[k] + w * TENSION_STOPS[k + 1]
    rgba = np.concatenate([rgb, np.ones((t.size, 1))], axis=1).astype(np.float32)
    is_slack = ~(t > slack)  # NaN compares False: slack
    rgba[is_slack] = SLACK_RGBA
    return rgba, is_slack
