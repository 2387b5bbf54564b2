"""Cable drives: one module per drive, each holding everything drive-specific.

- :mod:`~cablesim.drives.elastic_winch` (paper 000), :mod:`~cablesim.drives.rigid_pulley`,
  :mod:`~cablesim.drives.slack_pulley` (paper 001), :mod:`~cablesim.drives.force` (paper 002);
- :mod:`~cablesim.drives.base`: the :class:`Drive` interface and :class:`DriveBinding`;
- :mod:`~cablesim.drives.spool`: the spool slide two drives share;
- :mod:`~cablesim.drives.tendon_spring`: the tendon spring and damper a tension law reads;
- :mod:`~cablesim.drives.registry`: the drives by name (:func:`get_drive`,
  :func:`register_drive`).

A robot asks its drive (``robot.drive``) what its MJCF must hold, the tension law, the motor ↔
cable maps and what a controller commands; see docs/extending.md, "Adding a drive".
"""

from cablesim.drives.base import CableBuild, CableRates, Drive, DriveBinding, model_ids
from cablesim.drives.elastic_winch import ElasticWinch
from cablesim.drives.force import Force
from cablesim.drives.registry import (
    UnknownDrive,
    drive_built_from,
    drive_names,
    find_drive,
    get_drive,
    register_drive,
)
from cablesim.drives.rigid_pulley import RigidPulley
from cablesim.drives.slack_pulley import SlackPulley
from cablesim.drives.spool import SpoolDrive
from cablesim.drives.tendon_spring import tendon_spring_state

__all__ = [
    "CableBuild",
    "CableRates",
    "Drive",
    "DriveBinding",
    "ElasticWinch",
    "Force",
    "RigidPulley",
    "SlackPulley",
    "SpoolDrive",
    "UnknownDrive",
    "drive_built_from",
    "drive_names",
    "find_drive",
    "get_drive",
    "model_ids",
    "register_drive",
    "tendon_spring_state",
]
