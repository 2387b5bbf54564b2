"""Problems of a TOML input file, each at its line: ``FILE:LINE: field.path: reason``.

:class:`ScenarioIssue` and :class:`ScenarioError`, and the machinery scenario, sweep and robot
description files share to collect them: pydantic errors turned into reasons, out-of-range
numbers, TOML syntax errors, reading the file as UTF-8.
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, get_args

from pydantic import BaseModel, ValidationError

from cablesim.exceptions import CablesimError
from cablesim.scenario.locator import Path_, TomlLocator

__all__ = ["ScenarioError", "ScenarioIssue", "format_path", "read_text"]


# ---------------------------------------------------------------------------------------- issues
@dataclass(frozen=True)
class ScenarioIssue:
    """One problem of a scenario file: ``file:line: path: reason``."""

    file: str
    line: int
    """1-based line in the TOML text"""
    path: str
    """dotted field path (``controller.schedule[1].t``); empty for whole-file problems"""
    reason: str

    def __str__(self) -> str:
        if self.path:
            return f"{self.file}:{self.line}: {self.path}: {self.reason}"
        return f"{self.file}:{self.line}: {self.reason}"


class ScenarioError(CablesimError):
    """A scenario file is unreadable, not TOML, or fails validation.

    Attributes:
        issues: every problem found, in file order.
    """

    def __init__(self, issues: Sequence[ScenarioIssue]) -> None:
        self.issues = sorted(issues, key=lambda i: (i.file, i.line, i.path))
        super().__init__("\n".join(str(i) for i in self.issues))


def format_path(path: Sequence[str | int]) -> str:
    """``("controller", "schedule", 1, "t")`` → ``"controller.schedule[1].t"``."""
    out = ""
    for part in path:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out


# --------------------------------------------------------------------------------- validation
class _Collector:
    def __init__(self, file: str, locator: TomlLocator) -> None:
        self.file = file
        self.locator = locator
        self.issues: list[ScenarioIssue] = []

    def add(self, path: Sequence[str | int], reason: str) -> None:
        self.issues.append(
            ScenarioIssue(self.file, self.locator.line(path), format_path(path), reason)
        )

    def add_pydantic(
        self, err: ValidationError, model: type[BaseModel], prefix: Path_ = ()
    ) -> None:
        for e in err.errors():
            loc: Path_ = (*prefix, *e["loc"])
            self.add(loc, _reason(e, model, tuple(e["loc"])))


def _reason(error: Any, model: type[BaseModel], loc: Path_) -> str:
    kind = error["type"]
    if kind == "extra_forbidden":
        allowed = _allowed_keys(model, loc[:-1])
        return "unknown field" + (f"; expected one of: {', '.join(allowed)}" if allowed else "")
    if kind == "missing":
        return "missing required field"
    msg = str(error["msg"])
    if kind == "value_error":
        return msg.removeprefix("Value error, ")
    if kind == "assertion_error":
        return msg.removeprefix("Assertion failed, ")
    value = error.get("input")
    if isinstance(value, (dict, list)):
        return f"{msg}, got a {'table' if isinstance(value, dict) else 'list'}"
    return f"{msg}, got {value!r}"


def _allowed_keys(model: Any, loc: Path_) -> list[str]:
    """Field names of the model at ``loc`` inside ``model`` (for "unknown field" messages)."""
    current = model
    for part in loc:
        if isinstance(part, int):
            continue
        if not (isinstance(current, type) and issubclass(current, BaseModel)):
            return []
        info = current.model_fields.get(str(part))
        if info is None:
            return []
        current = _model_in(info.annotation)
    if isinstance(current, type) and issubclass(current, BaseModel):
        return [k for k in current.model_fields if k != "type"]
    return []


def _model_in(annotation: Any) -> Any:
    """The BaseModel class inside ``X``, ``X | None``, ``list[X]``."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return annotation
    for arg in get_args(annotation):
        found = _model_in(arg)
        if found is not None:
            return found
    return None


_INT64 = 2**63  # TOML integers are 64-bit; tomllib reads any size, and float() of 10**400 fails


def _oversized_int_paths(value: Any, path: Path_) -> list[Path_]:
    if isinstance(value, int) and not isinstance(value, bool) and not -_INT64 <= value < _INT64:
        return [path]
    if isinstance(value, Mapping):
        return [p for k, v in value.items() for p in _oversized_int_paths(v, (*path, k))]
    if isinstance(value, list):
        return [p for k, v in enumerate(value) for p in _oversized_int_paths(v, (*path, k))]
    return []


def _nonfinite_paths(value: Any, path: Path_) -> list[Path_]:
    if isinstance(value, float) and not math.isfinite(value):
        return [path]
    if isinstance(value, Mapping):
        return [p for k, v in value.items() for p in _nonfinite_paths(v, (*path, k))]
    if isinstance(value, list):
        return [p for k, v in enumerate(value) for p in _nonfinite_paths(v, (*path, k))]
    return []


def read_text(path: str | os.PathLike[str], error: type[ScenarioError] = ScenarioError) -> str:
    """The UTF-8 text of the file ``path``.

    Raises:
        ScenarioError (or ``error``): the file cannot be read or is not UTF-8, with its line.
    """
    try:
        data = Path(path).read_bytes()
    except OSError as err:
        raise error(
            [ScenarioIssue(str(path), 1, "", f"cannot read the file: {err.strerror or err}")]
        ) from None
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as err:
        line = data[: err.start].count(b"\n") + 1
        raise error([ScenarioIssue(str(path), line, "", "the file is not UTF-8 text")]) from None


def _toml_issue(name: str, text: str, err: Exception) -> ScenarioIssue:
    message = str(err)
    line = getattr(err, "lineno", None)
    m = re.search(r"\(at line (\d+), column \d+\)|\(at end of document\)", message)
    if m:
        if line is None:
            line = int(m.group(1)) if m.group(1) else text.count("\n") + 1
        message = message[: m.start()].rstrip()
    msg = getattr(err, "msg", None)
    if isinstance(msg, str) and msg:
        message = msg
    return ScenarioIssue(name, int(line or 1), "", f"invalid TOML: {message}")
