"""The spatial task (motion pattern ``3R3T``): a free-floating rigid platform, task position
(x, y, z) [m] with the orientation as a quaternion, task velocity (v, ω) world frame."""

from __future__ import annotations

from cablesim.tasks.base import TaskKind

__all__ = ["SPATIAL"]

SPATIAL = TaskKind(
    name="spatial",
    motion="3R3T",
    coordinates=("x", "y", "z"),
    wrench_rows=(0, 1, 2, 3, 4, 5),
    platform_joints=(("platform_free", "free"),),
)
