"""The planar task (motion pattern ``1R2T``): a platform translating in the x-y plane and turning
about z, task coordinates (x, y, φ) [m, m, rad]."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

from cablesim.tasks.base import TaskKind

if TYPE_CHECKING:
    import numpy as np
    from numpy.typing import ArrayLike

__all__ = ["PLANAR", "PlanarTask"]


@dataclass(frozen=True)
class PlanarTask(TaskKind):
    """A planar platform: the yaw φ about world z is the third task coordinate."""

    def task_position(self, position: ArrayLike, quaternion: ArrayLike) -> np.ndarray:
        """(x, y, φ) [m, m, rad], φ = 2 atan2(q_z, q_w) wrapped to [−π, π)."""
        import numpy as np

        p = np.asarray(position, dtype=float)
        q = np.asarray(quaternion, dtype=float)
        yaw = 2.0 * math.atan2(float(q[3]), float(q[0]))
        return np.array([p[0], p[1], (yaw + math.pi) % (2 * math.pi) - math.pi])

    def reference_position(self, position: np.ndarray, yaw: float) -> np.ndarray:
        """(x, y, φ) of a trajectory point (its yaw continuous, not wrapped)."""
        import numpy as np

        return np.array((position[0], position[1], yaw))

    def reference_rate(self, linear: np.ndarray, angular: np.ndarray) -> np.ndarray:
        """(ẋ, ẏ, ω_z) (or the accelerations)."""
        import numpy as np

        return np.array((linear[0], linear[1], angular[2]))


PLANAR = PlanarTask(
    name="planar",
    motion="1R2T",
    coordinates=("x", "y", "φ"),
    wrench_rows=(0, 1, 5),
    platform_joints=(("platform_x", "slide"), ("platform_y", "slide"), ("platform_yaw", "hinge")),
)
