"""The spatial point task (motion pattern ``3T``): a point translating in space, task coordinates
(x, y, z) [m] — a suspended camera (Skycam) or a cable crane's hook.

The platform moves on three slides ``platform_x``, ``platform_y``, ``platform_z`` along the world
axes. Slides rather than a free joint with its rotation locked: with every cable on one point
(or on points whose cables are not meant to hold a moment) nothing would hold the rotation, and
locking it takes three more constraints; the slides give exactly the three DOF, a square 3×3
task Jacobian and the same structure as the planar point robots on ``platform_x``,
``platform_y``.
"""

from __future__ import annotations

from cablesim.tasks.base import TaskKind

__all__ = ["SPATIAL_TRANSLATIONAL"]

SPATIAL_TRANSLATIONAL = TaskKind(
    name="spatial_translational",
    motion="3T",
    coordinates=("x", "y", "z"),
    wrench_rows=(0, 1, 2),
    platform_joints=(("platform_x", "slide"), ("platform_y", "slide"), ("platform_z", "slide")),
)
