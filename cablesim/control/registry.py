"""Controllers by name, as a scenario's ``[controller] type`` names them.

The built-in controllers' entries are here, one :func:`~cablesim.plugins.register_controller`
call each; plug-ins add theirs the same way (:mod:`cablesim.plugins`). Every reference is a
``"module:attribute"`` string, so a controller's module (and its kernel's) is imported only when
a scenario asks for it.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from typing import TYPE_CHECKING, Any

from cablesim.plugins import ControllerUnavailable, controllers, register_controller

if TYPE_CHECKING:
    from cablesim.control.controller import Controller

__all__ = ["CONTROLLERS", "ControllerUnavailable", "build_controller"]

register_controller(
    "open_loop",
    config="cablesim.scenario:OpenLoopConfig",
    factory="cablesim.control.open_loop:OpenLoop",
    kernel="cablesim.compiled.open_loop:compile_open_loop",
    summary="constant or piecewise-constant motor torques or cable tensions",
)
register_controller(
    "cable_space_pd",
    config="cablesim.scenario:CableSpacePDConfig",
    factory="cablesim.control.cable_space_pd:CableSpacePD",
    kernel="cablesim.compiled.cable_space_pd:compile_cable_space_pd",
    drives=("elastic_winch",),
    tasks=("planar", "planar_translational", "spatial"),
    input_kind="motor_torque",
    summary="paper 000's cable-length-space PD with gravity compensation",
)
register_controller(
    "computed_torque",
    config="cablesim.scenario:ComputedTorqueConfig",
    factory="cablesim.control.computed_torque:ComputedTorque",
    kernel="cablesim.compiled.computed_torque:compile_computed_torque",
    drives=("rigid_pulley", "slack_pulley"),
    tasks=("planar_translational", "planar", "spatial_translational"),
    input_kind="motor_torque",
    summary="paper 001's computed-torque law with the tension LP",
)
register_controller(
    "decentralized_pd",
    config="cablesim.scenario:DecentralizedPDConfig",
    factory="cablesim.control.decentralized_pd:DecentralizedPD",
    kernel="cablesim.compiled.decentralized_pd:compile_decentralized_pd",
    drives=("force",),
    tasks=("spatial", "spatial_translational"),
    input_kind="cable_tension",
    summary="paper 002's task-space PD with redundancy resolution",
)


class _Classes(Mapping[str, "type[Controller]"]):
    """Read-only mapping name → controller class (or factory), imported on first access."""

    def __getitem__(self, name: str) -> type[Controller]:
        if name not in controllers:
            raise KeyError(name)
        return controllers.get(name).build  # type: ignore[return-value]

    def __iter__(self) -> Iterator[str]:
        return iter(controllers)

    def __len__(self) -> int:
        return len(controllers)

    def __contains__(self, name: object) -> bool:
        return name in controllers


#: name → controller class of every registered controller
CONTROLLERS: Mapping[str, type[Controller]] = _Classes()


def build_controller(kind: str, config: Mapping[str, Any], robot: Any) -> Controller:
    """The registered controller ``kind`` built from ``config`` for ``robot``.

    Args:
        kind: the controller's name (``"open_loop"``, ``"cable_space_pd"``, ...).
        config: the ``[controller]`` table without ``type``.
        robot: the plant the controller will drive (``cablesim.Robot``).

    Raises:
        ControllerUnavailable: unknown name, or the controller's module is missing.
    """
    return controllers.get(kind).make(dict(config), robot)
