"""dm_control environments of the shipped cable robots.

    from cablesim import envs
    env = envs.load("cddr_scara", "circle", random=0)
    timestep = env.reset()
    while not timestep.last():
        timestep = env.step(policy(timestep.observation))

Each robot is a :class:`~dm_control.rl.control.Environment`: a :class:`CablePhysics` built from
the robot's MJCF as run, and a :class:`CableTrackingTask` that rewards following a reference
trajectory from the ``home`` pose (``"hold"``: stay; ``"line"``: a quintic straight line;
``"circle"``: a quintic circle through the home point). Actions are the robot's actuator
commands (motor torques [N·m] or cable tensions [N]); observations: task position and velocity,
cable lengths, tensions, the least tension, a slack flag and the reference point.

The cables are massless in these environments: cablesim's rod model of cable inertia is a hook
that ``cablesim.Robot`` runs before its own steps, and dm_control steps MuJoCo directly.
Rigid-cable tensions (``rigid_pulley``) are derived from the model, T = τ/r + (J/r²)L̈ + (c/r²)L̇
(see :class:`CablePhysics`).
"""

from __future__ import annotations

import os

# dm_control chooses a GL backend when imported; without a display GLFW fails, so a headless
# machine gets EGL unless the user chose otherwise. Rendering is not needed for stepping.
os.environ.setdefault("MUJOCO_GL", "egl")

from cablesim.envs.catalogue import (
    ALL_TASKS,
    CONTROL_TIMESTEP,
    default_time_limit,
    load,
    task_names,
)
from cablesim.envs.physics import CablePhysics
from cablesim.envs.tasks import SLACK_TENSION, TORQUE_BOUND, CableTrackingTask

__all__ = [
    "ALL_TASKS",
    "CONTROL_TIMESTEP",
    "SLACK_TENSION",
    "TORQUE_BOUND",
    "CablePhysics",
    "CableTrackingTask",
    "default_time_limit",
    "load",
    "task_names",
]
