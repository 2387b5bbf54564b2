"""The drives by name: :func:`get_drive`, :func:`register_drive`, :func:`drive_names`.

The four built-in drives are registered on import; a plug-in (``--plugin FILE.py``) registers
its own with :func:`register_drive`, and a robot whose ``cablesim_drive`` text names it then
runs with it.
"""

from __future__ import annotations

from cablesim.drives.base import Drive
from cablesim.drives.elastic_winch import ElasticWinch
from cablesim.drives.force import Force
from cablesim.drives.rigid_pulley import RigidPulley
from cablesim.drives.slack_pulley import SlackPulley
from cablesim.exceptions import CablesimError
from cablesim.plugins import DRIVE_GROUP, INPUT_KINDS, PluginError, load_entry_points

__all__ = [
    "UnknownDrive",
    "drive_built_from",
    "drive_names",
    "find_drive",
    "get_drive",
    "register_drive",
]

_DRIVES: dict[str, Drive] = {}


class UnknownDrive(CablesimError, KeyError):
    """No drive of that name is registered."""

    def __str__(self) -> str:  # KeyError would quote the message
        return str(self.args[0]) if self.args else ""


def register_drive(drive: Drive | type[Drive], *, replace: bool = False) -> Drive:
    """Register ``drive`` (an instance or a :class:`Drive` subclass) under its ``name``.

    Returns:
        the registered instance.

    Raises:
        PluginError: ``drive`` is no :class:`Drive`, its name is no identifier or is taken
            (unless ``replace``), or its ``input_kind`` is not ``"cable_tension"`` /
            ``"motor_torque"``.
    """
    if isinstance(drive, type):
        if not issubclass(drive, Drive):
            raise PluginError(f"register_drive takes a Drive subclass, got {drive!r}")
        drive = drive()
    if not isinstance(drive, Drive):
        raise PluginError(f"register_drive takes a Drive, got {type(drive).__name__}")
    name = drive.name
    if not name.isidentifier():
        raise PluginError(f"drive name {name!r} must be a snake_case identifier")
    if drive.input_kind not in INPUT_KINDS:
        raise PluginError(
            f"drive {name!r}: input_kind must be one of {INPUT_KINDS}, got {drive.input_kind!r}"
        )
    old = _DRIVES.get(name)
    if old is not None and not replace and type(old) is not type(drive):
        raise PluginError(
            f"drive {name!r} is registered already (by {type(old).__module__}); pass "
            "replace=True to replace it"
        )
    _DRIVES[name] = drive
    return drive


def drive_names() -> tuple[str, ...]:
    """The registered drives' names, built-ins first."""
    return tuple(_DRIVES)


def find_drive(name: str | None) -> Drive | None:
    """The drive registered as ``name``, or ``None``. A name not registered yet is looked for
    in the entry-point group ``cablesim.drives`` of installed packages first."""
    if name is None:
        return None
    drive = _DRIVES.get(name)
    if drive is None:
        load_entry_points(DRIVE_GROUP)
        drive = _DRIVES.get(name)
    return drive


def get_drive(name: str) -> Drive:
    """The drive registered as ``name``.

    Raises:
        UnknownDrive: naming the registered drives.
    """
    drive = find_drive(name)
    if drive is None:
        raise UnknownDrive(
            f"unknown drive {name!r}; registered: {', '.join(_DRIVES)} "
            "(add your own with register_drive or --plugin FILE.py)"
        )
    return drive


def drive_built_from(kind: str, cable_model: str) -> Drive:
    """The drive the robot builder makes for a description's ``drive.type`` ``kind`` and cable
    ``model`` (``Drive.built_from``).

    Raises:
        UnknownDrive: no registered drive is built from them.
    """
    for drive in _DRIVES.values():
        if drive.built_from == (kind, cable_model):
            return drive
    raise UnknownDrive(
        f"no registered drive is built from drive.type {kind!r} and {cable_model!r} cables"
    )


for _builtin in (ElasticWinch, RigidPulley, SlackPulley, Force):
    register_drive(_builtin)
