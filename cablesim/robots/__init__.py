"""Bring your own robot: a robot description file, its builder and its computed home keyframe.

- :mod:`cablesim.robots.spec`: the description (:class:`RobotDescription`) and its validation;
- :mod:`cablesim.robots.build`: the MJCF builder (``mujoco.MjSpec``) and the written files;
- :mod:`cablesim.robots.home`: the home keyframe as a static equilibrium (the tension QP);
- :mod:`cablesim.robots.swivel`: the closed-form path over a swivel pulley;
- :mod:`cablesim.robots.cli`: ``cablesim robot build``.

An importer of another tool's robot format builds a :class:`RobotDescription` and calls
:func:`build_robot`.
"""

from __future__ import annotations

import importlib
from typing import Any

# Names resolve on first use, so that importing one submodule (``Robot`` imports the light
# ``cablesim.robots.swivel``) does not import the builder, pydantic and the tension solvers.
_HOMES = {
    "BuildInfo": "build",
    "BuiltRobot": "build",
    "build_file": "build",
    "build_robot": "build",
    "build_spec": "build",
    "cache_build": "build",
    "HOME_RESIDUAL_TOL": "home",
    "HomeInfeasible": "home",
    "HomeSolution": "home",
    "solve_home": "home",
    "RobotDescription": "spec",
    "RobotFileError": "spec",
    "load_description": "spec",
    "parse_description": "spec",
    "SwivelHook": "swivel",
    "SwivelPath": "swivel",
    "per_cable": "swivel",
    "pulley_coordinates": "swivel",
    "pulley_frame": "swivel",
    "swivel_exit": "swivel",
    "swivel_exits": "swivel",
    "swivel_path": "swivel",
    "swivel_pulleys": "swivel",
    "swivel_rotation": "swivel",
    "wheel_closed_form": "swivel",
}


def __getattr__(name: str) -> Any:
    module = _HOMES.get(name)
    if module is None:
        raise AttributeError(f"module 'cablesim.robots' has no attribute {name!r}")
    return getattr(importlib.import_module(f"cablesim.robots.{module}"), name)


__all__ = [
    "HOME_RESIDUAL_TOL",
    "BuildInfo",
    "BuiltRobot",
    "HomeInfeasible",
    "HomeSolution",
    "RobotDescription",
    "RobotFileError",
    "SwivelHook",
    "SwivelPath",
    "build_file",
    "build_robot",
    "build_spec",
    "cache_build",
    "load_description",
    "parse_description",
    "per_cable",
    "pulley_coordinates",
    "pulley_frame",
    "solve_home",
    "swivel_exit",
    "swivel_exits",
    "swivel_path",
    "swivel_pulleys",
    "swivel_rotation",
    "wheel_closed_form",
]
