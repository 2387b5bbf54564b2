"""Controllers by name, as a scenario's ``[controller] type`` names them.

Each controller class offers ``from_config(config, robot)``, where ``config`` is the validated
``[controller]`` table without ``type``. Modules are imported on first use, so a controller whose
module is missing only fails when a scenario asks for it.
"""

from __future__ import annotations

import importlib
from collections.abc import Iterator, Mapping
from typing import TYPE_CHECKING, Any

from cablesim.exceptions import CablesimError

if TYPE_CHECKING:
    from cablesim.control.controller import Controller

__all__ = ["CONTROLLERS", "ControllerUnavailable", "build_controller"]

#: name → (module, class)
_LOCATIONS: dict[str, tuple[str, str]] = {
    "open_loop": ("cablesim.control.open_loop", "OpenLoop"),
    "cable_space_pd": ("cablesim.control.cable_space_pd", "CableSpacePD"),
    "computed_torque": ("cablesim.control.computed_torque", "ComputedTorque"),
    "decentralized_pd": ("cablesim.control.decentralized_pd", "DecentralizedPD"),
}


class ControllerUnavailable(CablesimError):
    """A controller name is unknown, or its module cannot be imported."""


class _Registry(Mapping[str, "type[Controller]"]):
    """Read-only mapping name → controller class that imports each class on first access."""

    def __getitem__(self, name: str) -> type[Controller]:
        location = _LOCATIONS.get(name)
        if location is None:
            raise KeyError(name)
        module_name, class_name = location
        try:
            module = importlib.import_module(module_name)
        except ModuleNotFoundError as err:
            if err.name is not None and module_name.startswith(err.name):
                raise ControllerUnavailable(
                    f"controller {name} is not available (module {module_name} is missing)"
                ) from None
            raise
        cls = getattr(module, class_name, None)
        if cls is None:
            raise ControllerUnavailable(
                f"controller {name} is not available ({module_name} has no {class_name})"
            )
        return cls

    def __iter__(self) -> Iterator[str]:
        return iter(_LOCATIONS)

    def __len__(self) -> int:
        return len(_LOCATIONS)

    def __contains__(self, name: object) -> bool:
        return name in _LOCATIONS


CONTROLLERS: Mapping[str, type[Controller]] = _Registry()


def build_controller(kind: str, config: Mapping[str, Any], robot: Any) -> Controller:
    """``CONTROLLERS[kind].from_config(config, robot)``.

    Args:
        kind: the controller's name (``"open_loop"``, ``"cable_space_pd"``, ...).
        config: the ``[controller]`` table without ``type``.
        robot: the plant the controller will drive (``cablesim.Robot``).

    Raises:
        ControllerUnavailable: unknown name, or the controller's module is missing.
    """
    if kind not in CONTROLLERS:
        raise ControllerUnavailable(
            f"unknown controller {kind!r}; known controllers: {', '.join(CONTROLLERS)}"
        )
    return CONTROLLERS[kind].from_config(dict(config), robot)  # type: ignore[attr-defined]
