"""The cases of a sweep: the base scenario with the swept fields set, each validated up front.

Each case's scenario is built on the base scenario's parsed TOML tables, written back as TOML and
validated by :func:`cablesim.scenario.parse_scenario`, exactly as a scenario file would be. A bad
field path or value therefore fails before anything runs, reported where it is written: at the
swept value in the sweep file when the problem is in a swept field, otherwise at the base
scenario's line, in both cases naming the case (identical problems of many cases are reported once).

Case ids are ``<index>-<hash>``: the index in the sweep's order and the first 8 hex digits of the
SHA-256 of the case's scenario tables (the base with the values set and the duration override
applied, without ``recording.path``). The same sweep file and base scenario give the same ids, and
a changed value or base gives a new one, so a rerun reuses only results of the very same case.
"""

from __future__ import annotations

import copy
import hashlib
import itertools
import json
import os
import sys
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from cablesim.scenario import Scenario, ScenarioError, ScenarioIssue, format_path, parse_scenario
from cablesim.sweep.spec import FieldPath, SweepError, SweepSpec, parse_field_path, sweep_path
from cablesim.sweep.toml_text import dumps, dumps_value

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

__all__ = ["Case", "build_cases", "case_tables"]

#: hex digits of the case hash in its id: 32 bits, a collision among 10^4 cases has odds ~1e-2 %
_HASH_DIGITS = 8


@dataclass(frozen=True)
class Case:
    """One run of a sweep."""

    index: int
    """position in the sweep's order (grid-major, then random samples)"""
    case_id: str
    values: dict[str, Any]
    """swept field → value"""
    text: str
    """the case's scenario, TOML"""
    scenario: Scenario = field(repr=False, compare=False)
    """the validated scenario (``path`` = the base file, for relative robot paths)"""

    def label(self) -> str:
        """``case 0003-1a2b3c4d: controller.kp = 400.0, ...``."""
        return f"case {_label(self.case_id, self.values)}"


def case_tables(
    base: Mapping[str, Any], values: Mapping[str, Any], duration: float | None
) -> dict[str, Any]:
    """The base scenario's tables with ``values`` (field path → value) set and ``duration``
    [s] (if given) replacing the file's; ``recording.path`` removed.

    Raises:
        ValueError: a field path does not fit the base scenario's structure.
    """
    tables = copy.deepcopy(dict(base))
    for name, value in values.items():
        _assign(tables, parse_field_path(name), copy.deepcopy(value))
    if duration is not None:
        tables["duration"] = duration
    recording = tables.get("recording")
    if isinstance(recording, dict):
        recording.pop("path", None)
    return tables


def build_cases(spec: SweepSpec, duration: float | None = None) -> list[Case]:
    """Every case of ``spec``, validated.

    Args:
        spec: the sweep.
        duration: simulated time [s] of every case (``--duration``); default ``[run] duration``
            or the base scenario's.

    Raises:
        SweepError: a case is not a valid scenario (every problem, identical ones once) or
            ``duration`` conflicts with a swept duration.
    """
    override_at: tuple[str, int, str] | None = None
    if duration is not None:
        override_at = ("--duration", 1, "")
        if "duration" in spec.fields:
            swept_at, line = spec.field_location("duration")
            raise SweepError(
                [
                    ScenarioIssue(
                        "--duration",
                        1,
                        "",
                        f"the sweep varies duration ({spec.display}:"
                        f"{line}: {sweep_path(swept_at)}); remove one of the two",
                    )
                ]
            )
    elif spec.run.duration is not None:
        duration = spec.run.duration
        override_at = (spec.display, spec.locator.line(("run", "duration")), "run.duration")

    base_tables = tomllib.loads(spec.base.text)
    combos = _combinations(spec)
    width = max(4, len(str(len(combos) - 1)))
    # (file, line, path, reason, name the values?) → the cases with that problem
    problems: dict[tuple[str, int, str, str, bool], list[tuple[str, dict[str, Any]]]] = {}
    cases: list[Case] = []
    for index, (values, positions) in enumerate(combos):
        prefix = f"{index:0{width}d}"
        try:
            tables = case_tables(base_tables, values, duration)
        except _AssignError as err:
            at, line = _swept_location(spec, err.field, positions)
            key = (spec.display, line, at, f"{err.field}: {err}", False)
            problems.setdefault(key, []).append((prefix, values))
            continue
        digest = hashlib.sha256(
            json.dumps(tables, sort_keys=True, separators=(",", ":"), default=str).encode()
        ).hexdigest()[:_HASH_DIGITS]
        case_id = f"{prefix}-{digest}"
        tables.setdefault("recording", {})["path"] = f"{case_id}.mcap"
        text = dumps(tables)
        if tomllib.loads(text) != tables:  # pragma: no cover - guards the TOML writer
            raise RuntimeError(f"case {case_id}: the TOML text does not read back as written")
        try:
            scenario = parse_scenario(
                text, path=spec.base_path, display=f"case {_label(case_id, values)}"
            )
        except ScenarioError as err:
            for issue in err.issues:
                key = _locate(spec, base_tables, issue, positions, override_at)
                problems.setdefault(key, []).append((case_id, values))
            continue
        cases.append(Case(index, case_id, values, text, scenario))
    if problems:
        issues = []
        for (file, line, path, reason, name_values), found in problems.items():
            case_id, values = found[0]
            which = _label(case_id, values) if name_values else case_id
            more = f" and {len(found) - 1} more" if len(found) > 1 else ""
            issues.append(ScenarioIssue(file, line, path, f"{reason} (case {which}{more})"))
        raise SweepError(issues)
    return cases


def _label(case_id: str, values: Mapping[str, Any]) -> str:
    """``0003-1a2b3c4d: controller.kp = 400.0, ...``."""
    return f"{case_id}: " + ", ".join(f"{k} = {dumps_value(v)}" for k, v in values.items())


# ------------------------------------------------------------------------------- combinations
def _combinations(spec: SweepSpec) -> list[tuple[dict[str, Any], dict[str, int]]]:
    """(values, grid positions) of every case: the grid's product, each with every sample."""
    names = list(spec.grid)
    grid = [
        (dict(zip(names, combo, strict=True)), dict(zip(names, pos, strict=True)))
        for pos, combo in zip(
            itertools.product(*(range(len(v)) for v in spec.grid.values())),
            itertools.product(*spec.grid.values()),
            strict=True,
        )
    ]
    samples: list[dict[str, Any]] = [{}]
    if spec.random is not None and spec.random.fields:
        draws = {
            name: dist.sample(spec.random.seed, name, spec.random.samples)
            for name, dist in spec.random.fields.items()
        }
        samples = [{name: draws[name][k] for name in draws} for k in range(spec.random.samples)]
    return [({**g, **s}, pos) for g, pos in grid for s in samples]


# ------------------------------------------------------------------------------ assignment
class _AssignError(ValueError):
    def __init__(self, field: str, reason: str) -> None:
        self.field = field
        super().__init__(reason)


def _assign(tables: dict[str, Any], path: FieldPath, value: Any) -> None:
    name = format_path(path)
    node: Any = tables
    for depth, part in enumerate(path[:-1]):
        nxt = path[depth + 1]
        here = format_path(path[: depth + 1])
        if isinstance(part, str):
            if part not in node:
                if isinstance(nxt, int):
                    raise _AssignError(name, f"the base scenario has no array {here}")
                node[part] = {}
            node = node[part]
        else:
            if part >= len(node):
                raise _AssignError(
                    name,
                    f"{format_path(path[:depth])} has {len(node)} entries; there is no [{part}]",
                )
            node = node[part]
        if isinstance(nxt, int) and not isinstance(node, list):
            raise _AssignError(name, f"the base scenario's {here} is not an array")
        if isinstance(nxt, str) and not isinstance(node, dict):
            raise _AssignError(name, f"the base scenario's {here} is not a table")
    last = path[-1]
    if isinstance(last, int):
        if last >= len(node):
            raise _AssignError(
                name, f"{format_path(path[:-1])} has {len(node)} entries; there is no [{last}]"
            )
    node[last] = value


def _exists(tables: Mapping[str, Any], path: FieldPath) -> bool:
    node: Any = tables
    for part in path:
        if isinstance(part, str) and isinstance(node, Mapping) and part in node:
            node = node[part]
        elif isinstance(part, int) and isinstance(node, list) and part < len(node):
            node = node[part]
        else:
            return False
    return True


# ------------------------------------------------------------------------------- locations
def _swept_location(spec: SweepSpec, name: str, positions: Mapping[str, int]) -> tuple[str, int]:
    """(path, line) in the sweep file of the value ``name`` takes in this case."""
    where, _ = spec.field_location(name)
    if name in positions:
        where = (*where, positions[name])
    return sweep_path(where), spec.locator.line(where)


def _locate(
    spec: SweepSpec,
    base_tables: Mapping[str, Any],
    issue: ScenarioIssue,
    positions: Mapping[str, int],
    override_at: tuple[str, int, str] | None,
) -> tuple[str, int, str, str, bool]:
    """(file, line, path, reason, name the values?) of a case's scenario problem: at the swept
    value when the problem is in a swept field, else where the base scenario writes it."""
    p = issue.path
    for name in spec.fields:
        inside = p == name or p.startswith(name + ".") or p.startswith(name + "[")
        # a table the sweep created on the way to the field (a misspelt section)
        created = (name.startswith(p + ".") or name.startswith(p + "[")) and not _exists(
            base_tables, _path_tuple(p)
        )
        if p and (inside or created):
            where, line = _swept_location(spec, name, positions)
            return spec.display, line, where, f"{p}: {issue.reason}", False
    if p == "duration" and override_at is not None:
        return override_at[0], override_at[1], override_at[2], issue.reason, True
    line = spec.base.locator.line(_path_tuple(p)) if p else 1
    return os.path.normpath(spec.base_path), line, p, issue.reason, True


def _path_tuple(text: str) -> FieldPath:
    try:
        return parse_field_path(text)
    except ValueError:
        return (text,)
