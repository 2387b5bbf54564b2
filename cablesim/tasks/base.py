"""What a task kind (a motion pattern of the platform) is: its coordinates and their shapes.

A :class:`TaskKind` is the one description of a ``cablesim_task`` (docs/robot-conventions.md)
that the robot, the trajectories, the controllers, the workspace and the recording ask: how many
task coordinates it has, which rows of the spatial wrench (f_x, f_y, f_z, m_x, m_y, m_z) and of
the platform's point Jacobian [J_p; J_r] they keep, the platform joints it needs, the shape of a
reference position, and the map pose ↔ task coordinates. Each task kind lives in its own module
of :mod:`cablesim.tasks`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import numpy as np
    from numpy.typing import ArrayLike

__all__ = ["TaskKind"]


@dataclass(frozen=True)
class TaskKind:
    """One task kind (module docstring). Shapes: n task DOF, d = :attr:`dim`.

    The methods here are those of a platform whose task position is its point (translational
    kinds, and the spatial one, whose orientation is held apart); the planar kind overrides them."""

    name: str
    """the ``cablesim_task`` text, e.g. ``"spatial_translational"``"""
    motion: str
    """the motion pattern of a robot description (``1R2T``, ``2T``, ``3R3T``, ``3T``)"""
    coordinates: tuple[str, ...]
    """names of the task position's entries, e.g. ("x", "y", "φ"): lengths [m], φ an angle [rad]"""
    wrench_rows: tuple[int, ...]
    """rows of the spatial wrench (f_x, f_y, f_z, m_x, m_y, m_z) and of [J_p; J_r] that the task
    keeps: the structure matrix W has these n rows"""
    platform_joints: tuple[tuple[str, str], ...]
    """(name, MuJoCo joint type "slide" | "hinge" | "free") of the platform's joints, as
    docs/robot-conventions.md names them"""
    joints_required: bool = True
    """whether every robot of the task has :attr:`platform_joints` (not so where the platform
    may hang on other joints: a planar point on a passive arm)"""

    @property
    def dim(self) -> int:
        """Entries of a position vector (anchors, references, trajectory points): 3 where the
        task keeps f_z, else 2 (planar)."""
        return 3 if 2 in self.wrench_rows else 2

    @property
    def rotates(self) -> bool:
        """Whether the platform turns (the task keeps a moment row); else its orientation is the
        identity."""
        return any(row >= 3 for row in self.wrench_rows)

    @property
    def free_rotation(self) -> bool:
        """Whether the platform turns about every axis: its orientation is a quaternion held
        apart from the task position (the spatial task)."""
        return self.rotates and not self.planar

    @property
    def units(self) -> str:
        """The task position with its units, for messages, e.g. "(x, y, φ) [m, m, rad]"."""
        names = ", ".join(self.coordinates)
        units = ", ".join("rad" if c == "φ" else "m" for c in self.coordinates)
        return f"({names}) [{units}]" if "φ" in self.coordinates else f"({names}) [m]"

    @property
    def n_dof(self) -> int:
        """n: task DOF, rows of the structure matrix, entries of the task velocity."""
        return len(self.wrench_rows)

    @property
    def position_size(self) -> int:
        """Entries of the task position (3 for a spatial platform: x, y, z; its orientation is
        held separately as a quaternion)."""
        return len(self.coordinates)

    @property
    def planar(self) -> bool:
        """Whether the platform moves in the world x-y plane."""
        return self.dim == 2

    def task_position(self, position: ArrayLike, quaternion: ArrayLike) -> np.ndarray:
        """Task coordinates, shape (:attr:`position_size`,), of the platform point ``position``
        [m] (3,) and orientation ``quaternion`` [w, x, y, z] (4,). A planar yaw is wrapped to
        [−π, π)."""
        import numpy as np

        return np.array(position, dtype=float)[: self.dim]

    def reference_position(self, position: np.ndarray, yaw: float) -> np.ndarray:
        """Task coordinates of a trajectory point of position ``position`` [m] (d,) and yaw
        [rad] (planar)."""
        import numpy as np

        return np.array(position, dtype=float)

    def reference_rate(self, linear: np.ndarray, angular: np.ndarray) -> np.ndarray:
        """A trajectory point's task velocity (or acceleration), shape (n,), from its linear part
        (d,) and its angular part (3,), world frame."""
        import numpy as np

        if self.rotates:
            return np.concatenate((linear, angular))
        return np.array(linear, dtype=float)
