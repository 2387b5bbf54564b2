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
from typing import Any

from cablesim.scenario import (
    Scenario,
    ScenarioError,
    ScenarioIssue,
    TomlLocator,
    load_scenario,
    read_text,
)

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
_TOP_KEYS = ("base", "grid", "random", "run")
_RUN_KEYS = ("workers", "duration", "out", "compare")
_SEGMENT = r"[A-Za-z0-9_-]+(?:\[\d+\])*"
_FIELD_PATH = re.compile(rf"{_SEGMENT}(?:\.{_SEGMENT})*")
_BARE = re.compile(r"[A-Za-z0-9_-]+")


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


# ---------------------------------------------------------------------------------- loading
class _Issues:
    def __init__(self, file: str, locator: TomlLocator) -> None:
        self.file = file
        self.locator = locator
        self.issues: list[ScenarioIssue] = []

    def add(self, path: Sequence[str | int], reason: str) -> None:
        self.issues.append(
            ScenarioIssue(self.file, self.locator.line(path), sweep_path(path), reason)
        )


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

    for key in raw:
        if key not in _TOP_KEYS:
            issues.add((key,), f"unknown field; expected one of: {', '.join(_TOP_KEYS)}")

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


def _toml_issue(name: str, text: str, err: Exception) -> ScenarioIssue:
    """The parser's complaint at its line (Python 3.11's tomllib gives it in the message only)."""
    message = getattr(err, "msg", None) or str(err)
    line = getattr(err, "lineno", None)
    m = re.search(r"\s*\((?:at line (\d+), column \d+|at end of document)\)", str(err))
    if m:
        if line is None:
            line = int(m.group(1)) if m.group(1) else text.count("\n") + 1
        if message == str(err):
            message = message[: m.start()]
    return ScenarioIssue(name, int(line or 1), "", f"invalid TOML: {message}")


def _base(value: Any, folder: Path, issues: _Issues) -> tuple[Path | None, Scenario | None]:
    if value is None:
        issues.add((), "missing required field 'base' (the base scenario file)")
        return None, None
    if not isinstance(value, str):
        issues.add(("base",), f"expected the path of a scenario file, got {_describe(value)}")
        return None, None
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
    if value is None:
        return {}
    if not isinstance(value, Mapping):
        issues.add(("grid",), f"expected a table of field = [values], got {_describe(value)}")
        return {}
    out: dict[str, list[Any]] = {}
    for key, values in value.items():
        if not _field("grid", key, issues):
            continue
        if not isinstance(values, list):
            issues.add(("grid", key), f"expected a list of values, got {_describe(values)}")
        elif not values:
            issues.add(("grid", key), "expected at least one value, got []")
        else:
            out[key] = values
    return out


def _random(value: Any, issues: _Issues) -> RandomSpec | None:
    if value is None:
        return None
    where = ("random",)
    if not isinstance(value, Mapping):
        issues.add(where, f"expected a table, got {_describe(value)}")
        return None
    samples = value.get("samples")
    if samples is None:
        issues.add(where, "missing required field 'samples' (number of random cases)")
    elif not _is_int(samples) or samples < 1:
        issues.add((*where, "samples"), f"expected an integer >= 1, got {_describe(samples)}")
    seed = value.get("seed", 0)
    if not _is_int(seed) or seed < 0:
        issues.add((*where, "seed"), f"expected an integer >= 0, got {_describe(seed)}")
    fields: dict[str, Distribution] = {}
    for key, spec in value.items():
        if key in ("samples", "seed") or not _field("random", key, issues):
            continue
        dist = _distribution(spec, ("random", key), issues)
        if dist is not None:
            fields[key] = dist
    if not (isinstance(samples, int) and isinstance(seed, int)) or samples < 1 or seed < 0:
        return None
    return RandomSpec(samples, seed, fields)


def _distribution(spec: Any, where: FieldPath, issues: _Issues) -> Distribution | None:
    kinds = " or ".join(f"{{ {k} = ... }}" for k in DISTRIBUTIONS)
    if not isinstance(spec, Mapping) or len(spec) != 1:
        issues.add(where, f"expected one distribution, {kinds}, got {_describe(spec)}")
        return None
    ((kind, args),) = spec.items()
    at = (*where, kind)
    if kind not in DISTRIBUTIONS:
        issues.add(at, f"unknown distribution; expected one of: {', '.join(DISTRIBUTIONS)}")
        return None
    if kind == "choice":
        if not isinstance(args, list) or not args:
            issues.add(at, f"expected a non-empty list of values, got {_describe(args)}")
            return None
        return Distribution(kind, tuple(args))
    if (
        not isinstance(args, list)
        or len(args) != 2
        or not all(_is_number(x) and math.isfinite(x) for x in args)
    ):
        issues.add(at, f"expected [lo, hi], two finite numbers, got {_describe(args)}")
        return None
    lo, hi = float(args[0]), float(args[1])
    if not lo < hi:
        issues.add(at, f"expected lo < hi, got [{lo}, {hi}]")
        return None
    if kind == "loguniform" and not lo > 0:
        issues.add(at, f"loguniform needs 0 < lo, got lo = {lo}")
        return None
    return Distribution(kind, (lo, hi))


def _run(value: Any, folder: Path, issues: _Issues) -> RunOptions:
    if value is None:
        return RunOptions()
    if not isinstance(value, Mapping):
        issues.add(("run",), f"expected a table, got {_describe(value)}")
        return RunOptions()
    for key in value:
        if key not in _RUN_KEYS:
            issues.add(("run", key), f"unknown field; expected one of: {', '.join(_RUN_KEYS)}")
    workers = value.get("workers")
    if workers is not None and (not _is_int(workers) or workers < 1):
        issues.add(("run", "workers"), f"expected an integer >= 1, got {_describe(workers)}")
        workers = None
    duration = value.get("duration")
    if duration is not None and not (
        _is_number(duration) and math.isfinite(duration) and duration > 0
    ):
        issues.add(
            ("run", "duration"), f"expected a number of seconds > 0, got {_describe(duration)}"
        )
        duration = None
    out = value.get("out")
    out_path = None
    if out is not None:
        if not isinstance(out, str) or not out:
            issues.add(("run", "out"), f"expected a folder path, got {_describe(out)}")
        else:
            candidate = Path(out).expanduser()
            out_path = candidate if candidate.is_absolute() else folder / candidate
    compare = value.get("compare", False)
    if not isinstance(compare, bool):
        issues.add(("run", "compare"), f"expected true or false, got {_describe(compare)}")
        compare = False
    return RunOptions(
        workers=workers,
        duration=float(duration) if duration is not None else None,
        out=out_path,
        compare=compare,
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
