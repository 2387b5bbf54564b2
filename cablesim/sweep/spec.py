"""Sweep files: one TOML file describes a family of runs of one base scenario.

A sweep names a base scenario and the scenario fields to vary, by dotted path
(``"controller.kp"``, ``"robot.overrides.payload_mass"``, ``"controller.schedule[1].t"``):

* ``[grid]``: field → list of values; the cases are the cartesian product.
* ``[random]``: ``samples = N``, ``seed``, and field → distribution (``{ uniform = [lo, hi] }``,
  ``{ loguniform = [lo, hi] }``, ``{ choice = [...] }``); with a grid as well, every grid point
  runs with each of the N samples.
* ``[run]``: ``workers``, ``duration`` [s], ``out`` (folder, relative to the sweep file),
  ``compare`` (run the analytic plant beside each case).

:func:`load_sweep` checks the file's structure and loads the base scenario; the cases themselves
are built and validated by :func:`cablesim.sweep.cases.build_cases`. Problems are reported as
``FILE:LINE: path: reason`` (:class:`SweepError`, a :class:`~cablesim.scenario.ScenarioError`), the
path written the way the sweep file writes it: ``grid."controller.kp"[2]``. The format is
``docs/sweep-format.md``.
"""

from __future__ import annotations

import hashlib
import math
import os
import re
import sys
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any, ClassVar, TypeVar, get_type_hints

from pydantic import BaseModel, ConfigDict, Field, PlainValidator, ValidationError, model_validator

from cablesim.scenario import (
    Scenario,
    ScenarioError,
    ScenarioIssue,
    TomlLocator,
    load_scenario,
    read_text,
)
from cablesim.scenario.issues import _Collector, _model_in, _reason, _toml_issue
from cablesim.scenario.values import _Section

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

__all__ = [
    "DISTRIBUTIONS",
    "RESERVED_FIELDS",
    "Distribution",
    "FieldPath",
    "RandomSpec",
    "RunOptions",
    "SweepError",
    "SweepSpec",
    "load_sweep",
    "parse_field_path",
    "parse_sweep",
    "sweep_path",
]

FieldPath = tuple[str | int, ...]
DISTRIBUTIONS = ("uniform", "loguniform", "choice")
#: fields the sweep sets itself: each case's log goes to ``cases/<case id>.mcap``
RESERVED_FIELDS = ("recording.path",)
_SEGMENT = r"[A-Za-z0-9_-]+(?:\[\d+\])*"
_FIELD_PATH = re.compile(rf"{_SEGMENT}(?:\.{_SEGMENT})*")
_BARE = re.compile(r"[A-Za-z0-9_-]+")
_M = TypeVar("_M", bound=BaseModel)


class SweepError(ScenarioError):
    """A sweep file is unreadable, not TOML, or fails validation (``FILE:LINE: path: reason``),
    or one of its cases is not a valid scenario."""


# ----------------------------------------------------------------------------------- paths
def parse_field_path(text: str) -> FieldPath:
    """``"controller.schedule[1].t"`` → ``("controller", "schedule", 1, "t")``.

    Raises:
        ValueError: ``text`` is not a dotted path of bare keys and ``[index]`` suffixes.
    """
    if not _FIELD_PATH.fullmatch(text):
        raise ValueError(
            f"{text!r} is not a field path: bare keys joined by dots, with [index] for array "
            "entries (e.g. 'controller.kp', 'controller.schedule[1].t')"
        )
    out: list[str | int] = []
    for segment in text.split("."):
        name, *indices = segment.split("[")
        out.append(name)
        out.extend(int(i.rstrip("]")) for i in indices)
    return tuple(out)


def sweep_path(parts: Sequence[str | int]) -> str:
    """A path in the sweep file as TOML writes it: ``("grid", "controller.kp", 2)`` →
    ``grid."controller.kp"[2]``."""
    out = ""
    for part in parts:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            key = part if _BARE.fullmatch(part) else '"' + part.replace('"', '\\"') + '"'
            out += ("." if out else "") + key
    return out


# ------------------------------------------------------------------------------ the sections
@dataclass(frozen=True)
class Distribution:
    """How ``[random]`` draws one field: ``kind`` in :data:`DISTRIBUTIONS`.

    ``uniform``/``loguniform``: ``args = (lo, hi)``; ``choice``: ``args`` = the values.
    """

    kind: str
    args: tuple[Any, ...]

    def sample(self, seed: int, field: str, n: int) -> list[Any]:
        """``n`` draws for ``field``.

        Each field has its own stream, seeded by ``seed`` and the field's name, so adding,
        removing or reordering other fields leaves this field's values unchanged.
        """
        import numpy as np

        digest = hashlib.sha256(field.encode("utf-8")).digest()
        stream = np.random.SeedSequence([seed, int.from_bytes(digest[:8], "little")])
        rng = np.random.default_rng(stream)
        if self.kind == "uniform":
            lo, hi = self.args
            return [float(x) for x in rng.uniform(lo, hi, size=n)]
        if self.kind == "loguniform":
            lo, hi = self.args
            return [float(x) for x in np.exp(rng.uniform(math.log(lo), math.log(hi), size=n))]
        picks = rng.integers(0, len(self.args), size=n)
        return [self.args[int(k)] for k in picks]


@dataclass(frozen=True)
class RandomSpec:
    """``[random]``: ``samples`` draws of every field in ``fields``."""

    samples: int
    seed: int
    fields: dict[str, Distribution]


@dataclass(frozen=True)
class RunOptions:
    """``[run]``: defaults the command line can override."""

    workers: int | None = None
    duration: float | None = None
    """[s] every case runs this long"""
    out: Path | None = None
    """results folder (resolved against the sweep file's folder)"""
    compare: bool = False


@dataclass(frozen=True)
class SweepSpec:
    """A checked sweep file."""

    path: Path | None
    display: str
    """the file name used in messages"""
    text: str
    locator: TomlLocator
    base_path: Path
    base: Scenario
    """the validated base scenario"""
    grid: dict[str, list[Any]]
    """field path → values, in file order"""
    random: RandomSpec | None
    run: RunOptions

    @property
    def name(self) -> str:
        """The sweep file's stem, or ``"sweep"``."""
        return self.path.stem if self.path is not None else "sweep"

    @property
    def fields(self) -> tuple[str, ...]:
        """Every swept field: the grid's, then the random ones."""
        return (*self.grid, *(self.random.fields if self.random else ()))

    def field_location(self, field: str) -> tuple[FieldPath, int]:
        """(path in the sweep file, line) of where ``field`` is swept."""
        where: FieldPath = ("grid", field) if field in self.grid else ("random", field)
        return where, self.locator.line(where)


# ---------------------------------------------------------------------------------- models
# The sweep file's tables as pydantic models, on the scenario's strict base (TOML's own types,
# unknown keys refused, no nan or inf). Each section is validated on its own, so that one bad
# table does not hide the problems of the others; the checks between sections follow in
# parse_sweep. A check of one value is a validator here; a check across fields, a line there.
def _values(value: Any) -> list[Any]:
    if not isinstance(value, list):
        raise ValueError(f"expected a list of values, got {_describe(value)}")
    if not value:
        raise ValueError("expected at least one value, got []")
    return value


def _bounds(value: Any) -> tuple[float, float]:
    if (
        not isinstance(value, list)
        or len(value) != 2
        or not all(_is_number(x) and math.isfinite(x) for x in value)
    ):
        raise ValueError(f"expected [lo, hi], two finite numbers, got {_describe(value)}")
    lo, hi = float(value[0]), float(value[1])
    if not lo < hi:
        raise ValueError(f"expected lo < hi, got [{lo}, {hi}]")
    return lo, hi


def _log_bounds(value: Any) -> tuple[float, float]:
    lo, hi = _bounds(value)
    if not lo > 0:
        raise ValueError(f"loguniform needs 0 < lo, got lo = {lo}")
    return lo, hi


def _choices(value: Any) -> tuple[Any, ...]:
    if not isinstance(value, list) or not value:
        raise ValueError(f"expected a non-empty list of values, got {_describe(value)}")
    return tuple(value)


def _positive_int(value: Any) -> int:
    if not _is_int(value) or value < 1:
        raise ValueError(f"expected an integer >= 1, got {_describe(value)}")
    return int(value)


def _seed(value: Any) -> int:
    if not _is_int(value) or value < 0:
        raise ValueError(f"expected an integer >= 0, got {_describe(value)}")
    return int(value)


def _seconds(value: Any) -> float:
    if not (_is_number(value) and math.isfinite(value) and value > 0):
        raise ValueError(f"expected a number of seconds > 0, got {_describe(value)}")
    return float(value)


def _folder(value: Any) -> str:
    if not isinstance(value, str) or not value:
        raise ValueError(f"expected a folder path, got {_describe(value)}")
    return value


def _path_text(value: Any) -> str:
    if not isinstance(value, str):
        raise ValueError(f"expected the path of a scenario file, got {_describe(value)}")
    return value


def _table(value: Any) -> dict[str, Any]:
    if not isinstance(value, Mapping):
        raise ValueError(f"expected a table, got {_describe(value)}")
    return dict(value)


def _flag(value: Any) -> bool:
    if not isinstance(value, bool):
        raise ValueError(f"expected true or false, got {_describe(value)}")
    return value


Values = Annotated[Any, PlainValidator(_values)]
Table = Annotated[Any, PlainValidator(_table)]


class SweepFile(_Section):
    """The top level: ``base`` and the three tables (their contents are checked on their own)."""

    base: Annotated[Any, PlainValidator(_path_text)] = Field(description="the base scenario file")
    grid: Table | None = None
    random: Table | None = None
    run: Table | None = None


class GridTable(_Section):
    """``[grid]``: field path → a non-empty list of values (the keys are checked as field
    paths before, by :func:`parse_field_path`)."""

    model_config = ConfigDict(extra="allow")
    __pydantic_extra__: dict[str, Values]


class DistributionTable(_Section):
    """One ``[random]`` field: exactly one of the distributions."""

    #: the reason for a key that is none of the fields
    unknown_reason: ClassVar[str] = "unknown distribution"

    uniform: Annotated[Any, PlainValidator(_bounds)] | None = None
    loguniform: Annotated[Any, PlainValidator(_log_bounds)] | None = None
    choice: Annotated[Any, PlainValidator(_choices)] | None = None

    @model_validator(mode="before")
    @classmethod
    def _one(cls, value: Any) -> Any:
        if not isinstance(value, Mapping) or len(value) != 1:
            kinds = " or ".join(f"{{ {k} = ... }}" for k in DISTRIBUTIONS)
            raise ValueError(f"expected one distribution, {kinds}, got {_describe(value)}")
        return value

    def distribution(self) -> Distribution:
        ((kind, args),) = ((k, getattr(self, k)) for k in DISTRIBUTIONS if getattr(self, k))
        return Distribution(kind, tuple(args))


class RandomTable(_Section):
    """``[random]``: ``samples``, ``seed`` and field path → distribution."""

    model_config = ConfigDict(extra="allow")
    __pydantic_extra__: dict[str, DistributionTable]

    samples: Annotated[Any, PlainValidator(_positive_int)] = Field(
        description="number of random cases"
    )
    seed: Annotated[Any, PlainValidator(_seed)] = 0


class RunTable(_Section):
    """``[run]``: defaults the command line can override."""

    workers: Annotated[Any, PlainValidator(_positive_int)] | None = None
    duration: Annotated[Any, PlainValidator(_seconds)] | None = None
    out: Annotated[Any, PlainValidator(_folder)] | None = None
    compare: Annotated[Any, PlainValidator(_flag)] = False


# ---------------------------------------------------------------------------------- loading
class _Issues(_Collector):
    """The scenario's collector, with paths as the sweep file writes them
    (``grid."controller.kp"[2]``) and a missing field named at the table it belongs in."""

    def add(self, path: Sequence[str | int], reason: str) -> None:
        self.issues.append(
            ScenarioIssue(self.file, self.locator.line(path), sweep_path(path), reason)
        )

    def add_pydantic(
        self, err: ValidationError, model: type[BaseModel], prefix: FieldPath = ()
    ) -> None:
        for e in err.errors():
            loc: FieldPath = tuple(e["loc"])
            parent = _model_at(model, loc[:-1])
            if e["type"] == "missing":
                info = parent.model_fields[str(loc[-1])] if parent else None
                why = f" ({info.description})" if info and info.description else ""
                self.add((*prefix, *loc[:-1]), f"missing required field {loc[-1]!r}{why}")
                continue
            reason = _reason(e, model, loc)
            if e["type"] == "extra_forbidden" and parent is not None:
                unknown = getattr(parent, "unknown_reason", "unknown field")
                allowed = ", ".join(parent.model_fields)
                reason = f"{unknown}; expected one of: {allowed}"
            self.add((*prefix, *loc), reason)

    def check(self, model: type[_M], value: Any, prefix: FieldPath = ()) -> _M | None:
        """``value`` as ``model``, or ``None`` with its problems added."""
        try:
            return model.model_validate(value)
        except ValidationError as err:
            self.add_pydantic(err, model, prefix)
            return None


def _model_at(model: type[BaseModel], loc: FieldPath) -> type[BaseModel] | None:
    """The model that holds the value at ``loc`` inside ``model`` (extra fields included)."""
    current: Any = model
    for part in loc:
        if isinstance(part, int):
            continue
        if not (isinstance(current, type) and issubclass(current, BaseModel)):
            return None
        info = current.model_fields.get(str(part))
        if info is not None:
            current = _model_in(info.annotation)
        else:
            extra = get_type_hints(current).get("__pydantic_extra__")
            current = _model_in(extra) if extra else None
    return current if isinstance(current, type) and issubclass(current, BaseModel) else None


def load_sweep(path: str | os.PathLike[str]) -> SweepSpec:
    """Read and check the sweep file ``path`` and load its base scenario.

    Raises:
        SweepError: every problem found (the base scenario's too), each with its line.
    """
    text = read_text(path, SweepError)
    return parse_sweep(text, path=Path(path), display=str(path))


def parse_sweep(
    text: str, path: str | os.PathLike[str] | None = None, display: str | None = None
) -> SweepSpec:
    """Check a sweep given as TOML ``text``; ``base`` and ``[run] out`` resolve against
    ``path``'s folder (the current directory without one).

    Raises:
        SweepError: every problem found, each with its line.
    """
    file_path = Path(path) if path is not None else None
    name = display or (str(path) if path is not None else "<sweep>")
    try:
        raw = tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise SweepError([_toml_issue(name, text, err)]) from None
    issues = _Issues(name, TomlLocator(text))
    folder = file_path.parent if file_path is not None else Path.cwd()

    issues.check(SweepFile, raw)
    base_path, base = _base(raw.get("base"), folder, issues)
    grid = _grid(raw.get("grid"), issues)
    random = _random(raw.get("random"), issues)
    run = _run(raw.get("run"), folder, issues)

    swept = [("grid", f) for f in grid] + [("random", f) for f in (random.fields if random else ())]
    if "grid" not in raw and "random" not in raw:
        issues.add((), "nothing to sweep: give a [grid] table, a [random] table, or both")
    elif not swept and not issues.issues:
        issues.add(("grid",) if "grid" in raw else ("random",), "no fields to sweep")
    _check_overlaps(swept, issues)
    if run.duration is not None and any(f == "duration" for _, f in swept):
        issues.add(("run", "duration"), "the sweep varies duration; remove one of the two")

    if issues.issues or base is None or base_path is None:
        raise SweepError(issues.issues)
    return SweepSpec(
        path=file_path,
        display=name,
        text=text,
        locator=issues.locator,
        base_path=base_path,
        base=base,
        grid=grid,
        random=random,
        run=run,
    )


def _base(value: Any, folder: Path, issues: _Issues) -> tuple[Path | None, Scenario | None]:
    if not isinstance(value, str):
        return None, None  # reported by SweepFile
    candidate = Path(value).expanduser()
    resolved = candidate if candidate.is_absolute() else folder / candidate
    if not resolved.is_file():
        issues.add(("base",), f"no scenario file {resolved}")
        return None, None
    try:
        return resolved, load_scenario(resolved)
    except ScenarioError as err:
        issues.issues.extend(err.issues)  # the base file's own FILE:LINE lines
        return None, None


def _field(section: str, key: str, issues: _Issues) -> bool:
    try:
        parse_field_path(key)
    except ValueError as err:
        issues.add((section, key), str(err))
        return False
    if key in RESERVED_FIELDS:
        issues.add((section, key), "set by the sweep: each case logs to cases/<case id>.mcap")
        return False
    return True


def _grid(value: Any, issues: _Issues) -> dict[str, list[Any]]:
    if not isinstance(value, Mapping):
        return {}  # absent, or reported by SweepFile
    keys = [key for key in value if _field("grid", key, issues)]
    table = issues.check(GridTable, {k: value[k] for k in keys}, ("grid",))
    return dict(table.model_extra or {}) if table is not None else {}


def _random(value: Any, issues: _Issues) -> RandomSpec | None:
    if not isinstance(value, Mapping):
        return None  # absent, or reported by SweepFile
    own = set(RandomTable.model_fields)
    keys = [key for key in value if key in own or _field("random", key, issues)]
    table = issues.check(RandomTable, {k: value[k] for k in keys}, ("random",))
    if table is None:
        return None
    fields = {key: spec.distribution() for key, spec in (table.model_extra or {}).items()}
    return RandomSpec(table.samples, table.seed, fields)


def _run(value: Any, folder: Path, issues: _Issues) -> RunOptions:
    if not isinstance(value, Mapping):
        return RunOptions()  # absent, or reported by SweepFile
    table = issues.check(RunTable, value, ("run",))
    if table is None:
        return RunOptions()
    out_path = None
    if table.out is not None:
        candidate = Path(table.out).expanduser()
        out_path = candidate if candidate.is_absolute() else folder / candidate
    return RunOptions(
        workers=table.workers, duration=table.duration, out=out_path, compare=table.compare
    )


def _check_overlaps(swept: list[tuple[str, str]], issues: _Issues) -> None:
    seen: dict[str, str] = {}
    for section, field in swept:
        if field in seen:
            issues.add((section, field), f"already swept in [{seen[field]}]")
            continue
        for other in seen:
            a, b = sorted((field, other), key=len)
            if b.startswith(a + ".") or b.startswith(a + "["):
                issues.add((section, field), f"overlaps the swept field {other!r}")
        seen[field] = section


def _is_int(value: Any) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _describe(value: Any) -> str:
    if isinstance(value, Mapping):
        return "a table"
    if isinstance(value, list):
        return f"a list {value!r}"
    return f"{type(value).__name__} {value!r}"
