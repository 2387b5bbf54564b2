"""The spring and damper MuJoCo puts on a cable's tendon, read for the drives whose tension law
is theirs (``elastic_winch``, plug-in drives such as examples/linear_viscoelastic_winch.py)."""

from __future__ import annotations

import mujoco
import numpy as np

__all__ = ["tendon_spring_state"]


def tendon_spring_state(
    model: mujoco.MjModel, data: mujoco.MjData, tendons: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(K [N/m], c [N·s/m], L [m], L_spring [m], L̇ [m/s]) of the tendons ``tendons`` (ids,
    shape (m,)), each of shape (m,): stiffness, damping, length, the spring length's upper end
    (the single value, or the dead band's top) and rate, at the current state: the arguments of
    a drive's ``tension_law``."""
    return (
        model.tendon_stiffness[tendons],
        model.tendon_damping[tendons],
        data.ten_length[tendons],
        model.tendon_lengthspring[tendons, 1],
        data.ten_velocity[tendons],
    )
