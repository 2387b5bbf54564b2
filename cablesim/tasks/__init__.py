"""Task kinds: the motion patterns a cable robot's platform moves in, one module each.

| ``cablesim_task`` | motion | task position | task velocity | W rows |
|---|---|---|---|---|
| ``planar`` | ``1R2T`` | (x, y, φ) | (ẋ, ẏ, φ̇) | f_x, f_y, m_z |
| ``planar_translational`` | ``2T`` | (x, y) | (ẋ, ẏ) | f_x, f_y |
| ``spatial`` | ``3R3T`` | (x, y, z) + quaternion | (v, ω) | all six |
| ``spatial_translational`` | ``3T`` | (x, y, z) | (ẋ, ẏ, ż) | f_x, f_y, f_z |

:func:`task_kind` looks one up by its ``cablesim_task`` name, :data:`BY_MOTION` by the motion
pattern of a robot description.
"""

from __future__ import annotations

from cablesim.tasks.base import TaskKind
from cablesim.tasks.planar import PLANAR
from cablesim.tasks.planar_translational import PLANAR_TRANSLATIONAL
from cablesim.tasks.spatial import SPATIAL
from cablesim.tasks.spatial_translational import SPATIAL_TRANSLATIONAL

__all__ = [
    "BY_MOTION",
    "PLANAR",
    "PLANAR_TRANSLATIONAL",
    "SPATIAL",
    "SPATIAL_TRANSLATIONAL",
    "TASKS",
    "TaskKind",
    "task_kind",
]

#: ``cablesim_task`` name → task kind
TASKS: dict[str, TaskKind] = {
    t.name: t for t in (PLANAR, PLANAR_TRANSLATIONAL, SPATIAL, SPATIAL_TRANSLATIONAL)
}
#: motion pattern (``1R2T``, ``2T``, ``3R3T``, ``3T``) → task kind
BY_MOTION: dict[str, TaskKind] = {t.motion: t for t in TASKS.values()}


def task_kind(name: str) -> TaskKind:
    """The task kind named ``name`` (a ``cablesim_task`` text).

    Raises:
        ValueError: an unknown name, listing the known ones.
    """
    try:
        return TASKS[name]
    except KeyError:
        raise ValueError(f"unknown task kind {name!r}; expected one of {tuple(TASKS)}") from None
