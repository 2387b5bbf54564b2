"""The planar point task (motion pattern ``2T``): a point translating in the x-y plane, task
coordinates (x, y) [m]. Its platform moves on the slides ``platform_x``, ``platform_y`` or on a
passive arm (the SCARA of paper 001), so the slides are not required by name."""

from __future__ import annotations

from cablesim.tasks.base import TaskKind

__all__ = ["PLANAR_TRANSLATIONAL"]

PLANAR_TRANSLATIONAL = TaskKind(
    name="planar_translational",
    motion="2T",
    coordinates=("x", "y"),
    wrench_rows=(0, 1),
    platform_joints=(("platform_x", "slide"), ("platform_y", "slide")),
    joints_required=False,
)
