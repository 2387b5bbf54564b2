"""Bring your own robot: a robot description file, its builder and its computed home keyframe.

- :mod:`cablesim.robots.spec`: the description (:class:`RobotDescription`) and its validation;
- :mod:`cablesim.robots.build`: the MJCF builder (``mujoco.MjSpec``) and the written files;
- :mod:`cablesim.robots.home`: the home keyframe as a static equilibrium (the tension QP);
- :mod:`cablesim.robots.swivel`: the closed-form path over a swivel pulley;
- :mod:`cablesim.robots.cli`: ``cablesim robot build``.

An importer of another tool's robot format builds a :class:`RobotDescription` and calls
:func:`build_robot`.
"""

from cablesim.robots.build import BuildInfo, BuiltRobot, build_robot, build_spec, cache_build
from cablesim.robots.home import HOME_RESIDUAL_TOL, HomeInfeasible, HomeSolution, solve_home
from cablesim.robots.spec import (
    RobotDescription,
    RobotFileError,
    load_description,
    parse_description,
)
from cablesim.robots.swivel import SwivelPath, pulley_frame, swivel_path

__all__ = [
    "HOME_RESIDUAL_TOL",
    "BuildInfo",
    "BuiltRobot",
    "HomeInfeasible",
    "HomeSolution",
    "RobotDescription",
    "RobotFileError",
    "SwivelPath",
    "build_robot",
    "build_spec",
    "cache_build",
    "load_description",
    "parse_description",
    "pulley_frame",
    "solve_home",
    "swivel_path",
]
