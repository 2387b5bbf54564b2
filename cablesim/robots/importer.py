"""What the importers of other tools' robot formats share: errors located in the source file, the
imported description, and writing it out as a description file plus the built robot.

An importer (:mod:`cablesim.robots.caspr`, :mod:`cablesim.robots.wirex`) reads a source file
into an :class:`ImportedRobot`: the description data (a mapping that
:class:`~cablesim.robots.spec.RobotDescription` validates), the source and its licence, what was
chosen and what was not imported. :func:`write_imported` writes ``<name>.toml`` and builds it
(:func:`~cablesim.robots.build.build_file`), then adds an "Imported from" section to the built
README.
"""

from __future__ import annotations

import math
import os
import xml.etree.ElementTree as ET
import xml.parsers.expat
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from cablesim.scenario import ScenarioError, ScenarioIssue

__all__ = [
    "ImportedRobot",
    "LocatedXml",
    "RobotImportError",
    "parse_xml",
    "snake_name",
    "to_toml",
    "write_imported",
]


class RobotImportError(ScenarioError):
    """A source file cannot be imported (``issues``: each as ``FILE:LINE: element: why``)."""


def _issue(file: str | os.PathLike[str], line: int, where: str, why: str) -> RobotImportError:
    return RobotImportError([ScenarioIssue(str(file), line, where, why)])


@dataclass
class LocatedXml:
    """An XML document parsed with the source line of every element."""

    file: str
    root: ET.Element
    lines: dict[int, int]

    def line(self, element: ET.Element) -> int:
        """1-based source line of ``element``'s start tag."""
        return self.lines.get(id(element), 1)

    def error(self, element: ET.Element, why: str, where: str | None = None) -> RobotImportError:
        """An import error at ``element`` (named ``where``, default its tag)."""
        return _issue(self.file, self.line(element), where or f"<{element.tag}>", why)

    def text(self, parent: ET.Element, tag: str) -> tuple[str, ET.Element]:
        """The text of ``parent``'s child ``tag`` (required)."""
        child = parent.find(tag)
        if child is None or child.text is None or not child.text.strip():
            raise self.error(parent, f"missing <{tag}>")
        return child.text.strip(), child

    def floats(self, parent: ET.Element, tag: str, count: int | None = None) -> list[float]:
        """The numbers in ``parent``'s child ``tag`` (``count`` of them when given)."""
        text, child = self.text(parent, tag)
        return self.numbers(child, text, f"<{tag}>", count)

    def numbers(
        self, element: ET.Element, text: str, where: str, count: int | None = None
    ) -> list[float]:
        """Parse whitespace-separated finite numbers from ``text``."""
        try:
            values = [float(v) for v in text.split()]
        except ValueError:
            raise self.error(element, f"expected numbers, got {text!r}", where) from None
        if not all(math.isfinite(v) for v in values):
            raise self.error(element, f"expected finite numbers, got {text!r}", where)
        if count is not None and len(values) != count:
            raise self.error(element, f"expected {count} numbers, got {len(values)}", where)
        return values


def parse_xml(path: str | os.PathLike[str]) -> LocatedXml:
    """Parse the XML file ``path``, keeping each element's line (external DTDs are not read).

    Raises:
        RobotImportError: unreadable or not well-formed XML, with the line.
    """
    display = str(path)
    try:
        data = Path(path).read_bytes()
    except OSError as err:
        raise _issue(display, 1, "", f"cannot read: {err.strerror or err}") from None
    parser = xml.parsers.expat.ParserCreate()
    stack: list[ET.Element] = []
    roots: list[ET.Element] = []
    lines: dict[int, int] = {}
    keep: list[ET.Element] = []

    def start(tag: str, attrs: dict[str, str]) -> None:
        el = ET.Element(tag, attrs)
        keep.append(el)
        lines[id(el)] = parser.CurrentLineNumber
        if stack:
            stack[-1].append(el)
        else:
            roots.append(el)
        stack.append(el)

    def end(tag: str) -> None:
        stack.pop()

    def chars(text: str) -> None:
        if not stack:
            return
        el = stack[-1]
        if len(el):
            el[-1].tail = (el[-1].tail or "") + text
        else:
            el.text = (el.text or "") + text

    parser.StartElementHandler = start
    parser.EndElementHandler = end
    parser.CharacterDataHandler = chars
    try:
        parser.Parse(data, True)
    except xml.parsers.expat.ExpatError as err:
        raise _issue(display, err.lineno, "", f"not well-formed XML: {err}") from None
    return LocatedXml(display, roots[0], lines)


def snake_name(text: str) -> str:
    """A robot name (snake_case, starting with a letter) from a source's name."""
    out = []
    for ch in text.strip():
        out.append(ch.lower() if ch.isalnum() else "_")
    name = "_".join(part for part in "".join(out).split("_") if part)
    return name if name[:1].isalpha() else f"robot_{name}"


@dataclass
class ImportedRobot:
    """A robot read from another tool's files."""

    mapping: dict[str, Any]
    """description data (validated by :class:`~cablesim.robots.spec.RobotDescription`)"""
    tool: str
    """the tool whose format it is (``CASPR``, ``WireX``)"""
    sources: list[Path]
    """the source files read"""
    licence: str
    """the source's licence and copyright holder"""
    citation: str = ""
    """how the source asks to be cited (its README), if it does"""
    choices: list[str] = field(default_factory=list)
    """what the importer chose where the source says nothing"""
    not_imported: list[str] = field(default_factory=list)
    """what the source holds that the description does not"""

    @property
    def name(self) -> str:
        """The robot's name."""
        return str(self.mapping["name"])


# ------------------------------------------------------------------------------------ TOML
def _toml_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return repr(float(value))
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\n") + '"'
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{ " + ", ".join(f"{k} = {_toml_value(v)}" for k, v in value.items()) + " }"
    raise TypeError(f"cannot write {type(value).__name__} as TOML")


def to_toml(mapping: dict[str, Any], header: str = "") -> str:
    """A description mapping as TOML text: scalars first, then ``[tables]``, then
    ``[[arrays of tables]]`` (nested tables inline). Floats keep full precision (``repr``)."""
    lines = [f"# {row}".rstrip() for row in header.splitlines()]
    scalars = {k: v for k, v in mapping.items() if not isinstance(v, (dict, list)) or _plain(v)}
    tables = {k: v for k, v in mapping.items() if isinstance(v, dict)}
    arrays = {
        k: v
        for k, v in mapping.items()
        if isinstance(v, list) and v and all(isinstance(e, dict) for e in v)
    }
    for k, v in scalars.items():
        lines.append(f"{k} = {_toml_value(v)}")
    for k, table in tables.items():
        lines += ["", f"[{k}]"]
        lines += [f"{kk} = {_toml_value(vv)}" for kk, vv in table.items()]
    for k, entries in arrays.items():
        for entry in entries:
            lines += ["", f"[[{k}]]"]
            lines += [f"{kk} = {_toml_value(vv)}" for kk, vv in entry.items()]
    return "\n".join(lines) + "\n"


def _plain(value: Any) -> bool:
    return isinstance(value, list) and not (value and all(isinstance(e, dict) for e in value))


# ------------------------------------------------------------------------------------ writing
def write_imported(
    imported: ImportedRobot,
    out_dir: str | os.PathLike[str],
    description_file: str | os.PathLike[str] | None = None,
    source_display: str | None = None,
) -> Any:
    """Write ``imported`` as a description file and build it into ``out_dir``.

    Args:
        imported: the imported robot.
        out_dir: the built robot's folder (``<name>.xml``, ``scene.xml``, ``README.md``).
        description_file: where the description goes (default ``out_dir/<name>.toml``).
        source_display: how the README names the source files (default their paths).

    Returns:
        the :class:`~cablesim.robots.build.BuiltRobot`.

    Raises:
        RobotFileError: the imported description does not validate or build (e.g. its home pose
            is not wrench-feasible), each problem as ``FILE:LINE: field: why`` in the written
            description file.
    """
    from cablesim.robots.build import build_file

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    toml_path = Path(description_file) if description_file else out / f"{imported.name}.toml"
    toml_path.parent.mkdir(parents=True, exist_ok=True)
    sources = source_display or ", ".join(str(p) for p in imported.sources)
    header = (
        f"Imported by `cablesim robot import {imported.tool.lower()}` from {imported.tool}: "
        f"{sources}\n"
        f"Source licence: {imported.licence}\n"
        "What was chosen and what was not imported: see the built README.md."
    )
    toml_path.write_text(to_toml(imported.mapping, header))
    built = build_file(toml_path, out)
    readme = built.readme_file
    assert readme is not None
    readme.write_text(readme.read_text() + _import_section(imported, sources))
    return built


def _import_section(imported: ImportedRobot, sources: str) -> str:
    lines = [
        "",
        f"## Imported from {imported.tool}",
        "",
        f"- Source: {sources}",
        f"- Licence of the source data: {imported.licence}",
    ]
    if imported.citation:
        lines.append(f"- Attribution: {imported.citation}")
    lines += ["", "### Chosen by the importer (not in the source)", ""]
    lines += [f"- {c}" for c in imported.choices] or ["- nothing"]
    lines += ["", "### Not imported", ""]
    lines += [f"- {c}" for c in imported.not_imported] or ["- nothing"]
    return "\n".join(lines) + "\n"
