"""The MJCF text of a robot as run: includes flattened, overrides written in, full precision.

MuJoCo's own XML writer (``MjSpec.to_xml``) keeps 6 significant digits, so a model rebuilt from it
differs from the one that ran (a gear of −1/r = −111.1111 becomes −111.111). This module starts from
the source files instead: it inlines every ``<include>`` and writes each override into the element
it changes, with ``repr`` precision, so ``MjModel.from_xml_string`` of the result compiles to the
same numbers as the robot that ran.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path
from typing import TYPE_CHECKING

from cablesim.exceptions import ModelError

if TYPE_CHECKING:
    from cablesim.drives import Drive
    from cablesim.robot import Overrides

__all__ = ["flatten_includes", "model_xml"]

_INTEGRATOR_XML = {
    "rk4": "RK4",
    "euler": "Euler",
    "implicit": "implicit",
    "implicitfast": "implicitfast",
}


def _num(value: float) -> str:
    return repr(float(value))


def flatten_includes(path: Path) -> ET.Element:
    """Parse ``path`` with every ``<include file=…/>`` replaced by the included file's elements.

    Included paths resolve against the main file's folder, as MuJoCo resolves them.
    """
    root_dir = path.parent

    def load(file: Path) -> ET.Element:
        try:
            return ET.parse(file).getroot()
        except (OSError, ET.ParseError) as exc:
            raise ModelError(f"{file}: {exc}") from None

    def expand(element: ET.Element) -> None:
        children = list(element)
        for index, child in enumerate(children):
            if child.tag == "include":
                included = load(root_dir / child.attrib["file"])
                element.remove(child)
                for offset, grandchild in enumerate(list(included)):
                    element.insert(index + offset, grandchild)
                expand(element)  # the included elements may include further files
                return
            expand(child)

    root = load(path)
    expand(root)
    return root


def _find(root: ET.Element, tag: str, name: str) -> ET.Element:
    for element in root.iter(tag):
        if element.get("name") == name:
            return element
    raise ModelError(f"no <{tag} name='{name}'> in the model")


def _option(root: ET.Element) -> ET.Element:
    option = root.find("option")
    if option is None:
        option = ET.Element("option")
        root.insert(0, option)
    return option


def _set_numeric(root: ET.Element, name: str, value: float) -> None:
    for element in root.iter("numeric"):
        if element.get("name") == name:
            element.set("data", _num(value))


def model_xml(
    path: Path, overrides: Overrides, drive: Drive, n_cables: int, winch_radius: float | None
) -> str:
    """The MJCF of ``path`` with ``overrides`` written in (:class:`cablesim.robot.Overrides`);
    ``drive`` says where the winch inertia and friction sit (``drive.winch_reflected_on``)."""
    root = flatten_includes(path)
    option = _option(root)
    if overrides.gravity is not None:
        if not overrides.gravity:
            option.set("gravity", "0 0 0")
        elif not any(float(g) for g in option.get("gravity", "0 0 -9.81").split()):
            option.set("gravity", "0 0 -9.81")
    if overrides.timestep is not None:
        option.set("timestep", _num(overrides.timestep))
    if overrides.integrator is not None:
        option.set("integrator", _INTEGRATOR_XML[overrides.integrator.lower()])
    if overrides.payload_mass is not None:
        inertial = _find(root, "body", "platform").find("inertial")
        if inertial is None:
            raise ModelError("payload_mass needs an explicit <inertial> in body 'platform'")
        inertial.set("mass", _num(overrides.payload_mass))
    cables = [f"cable_{i}" for i in range(1, n_cables + 1)]
    if overrides.cable_stiffness is not None:
        for name in cables:
            _find(root, "spatial", name).set("stiffness", _num(overrides.cable_stiffness))
    for value, attr, numeric in (
        (overrides.winch_inertia, "armature", "cablesim_winch_inertia"),
        (overrides.winch_damping, "damping", "cablesim_winch_damping"),
    ):
        if value is None:
            continue
        assert winch_radius is not None
        reflected = _num(float(value) / winch_radius**2)
        for i, name in enumerate(cables, start=1):
            if drive.winch_reflected_on == "tendon":
                _find(root, "spatial", name).set(attr, reflected)
            else:
                _find(root, "joint", f"winch_{i}").set(attr, reflected)
        _set_numeric(root, numeric, float(value))
    if overrides.tension_max is not None:
        for name in cables:
            motor = _find(root, "motor", name)
            motor.set("ctrllimited", "true")
            motor.set("ctrlrange", f"0 {_num(overrides.tension_max)}")
    ET.indent(root, "  ")
    return ET.tostring(root, encoding="unicode")
