"""What both control loops share: the reference at each control instant, the MuJoCo warnings that
end a run, and the running extrema of the tracking (errors, tensions, torques)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    import numpy as np

    from cablesim.state import RobotState

__all__: list[str] = []

#: MuJoCo warnings after which the run is no longer the scenario's: MuJoCo resets the state
#: (bad qpos/qvel/qacc) or zeroes the command (bad ctrl: non-finite or above 1e10)
_BAD_STATE_WARNINGS = ("mjWARN_BADQPOS", "mjWARN_BADQVEL", "mjWARN_BADQACC", "mjWARN_BADCTRL")


def _quat_angle(a: np.ndarray, b: np.ndarray) -> float:
    """Rotation angle between unit quaternions a and b [rad] (sign-insensitive)."""
    import numpy as np

    # |a|·|b| as np.linalg.norm computes it (sqrt of the dot product), without its overhead
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    norms = math.sqrt(a.dot(a)) * math.sqrt(b.dot(b))
    dot = abs(float(np.dot(a, b))) / max(norms, 1e-300)
    return 2.0 * math.acos(min(1.0, dot))


def _reference(trajectory: Any, t: float, task: str, z: float) -> tuple[Any, np.ndarray]:
    """(trajectory point, reference point [m] shape (3,)); planar references sit at height z."""
    import numpy as np

    point = trajectory.evaluate(t)
    p = np.asarray(point.position, dtype=float)
    if p.shape[0] == 2:
        p = np.array([p[0], p[1], z])
    return point, p


@dataclass
class _Stats:
    """Running extrema over every control period (not only the recorded ones)."""

    position_error: float = 0.0
    orientation_error: float = 0.0
    tension_min: float = math.inf
    tension_max: float = -math.inf
    torque_max: float = 0.0
    infeasible: int = 0
    periods: int = 0


def _update(
    stats: _Stats, s: RobotState, ref: Any, ref_pos: np.ndarray, torque: Any, out: Any
) -> None:
    import numpy as np

    stats.periods += 1
    d = s.position - ref_pos
    stats.position_error = max(stats.position_error, math.sqrt(d.dot(d)))  # = np.linalg.norm(d)
    stats.orientation_error = max(
        stats.orientation_error, _quat_angle(s.orientation, np.asarray(ref.orientation))
    )
    tension = s.tension
    if tension.size:
        stats.tension_min = min(stats.tension_min, float(tension.min()))
        stats.tension_max = max(stats.tension_max, float(tension.max()))
    if torque is not None and np.size(torque):
        stats.torque_max = max(stats.torque_max, float(np.max(np.abs(torque))))
    if not getattr(out, "feasible", True):
        stats.infeasible += 1
