"""Writing TOML: the text of a sweep case's scenario, built from the base scenario's parsed tables.

Only what ``tomllib`` reads back is written: tables, arrays (arrays of tables as arrays of inline
tables), strings, integers, floats, booleans and dates/times. Floats are written with ``repr``,
which Python reads back to the same binary value, so ``tomllib.loads(dumps(d)) == d``.
"""

from __future__ import annotations

import datetime as dt
import math
import re
from collections.abc import Mapping
from typing import Any

__all__ = ["dumps", "dumps_value"]

_BARE_KEY = re.compile(r"[A-Za-z0-9_-]+")
_ESCAPES = {
    '"': '\\"',
    "\\": "\\\\",
    "\b": "\\b",
    "\t": "\\t",
    "\n": "\\n",
    "\f": "\\f",
    "\r": "\\r",
}


def dumps(data: Mapping[str, Any]) -> str:
    """The TOML text of ``data`` (a table as ``tomllib.loads`` returns it).

    Raises:
        TypeError: a value TOML cannot hold (None, an object).
    """
    lines: list[str] = []
    _table(data, (), lines)
    return "\n".join(lines) + "\n"


def _table(table: Mapping[str, Any], prefix: tuple[str, ...], lines: list[str]) -> None:
    values = [(k, v) for k, v in table.items() if not isinstance(v, Mapping)]
    tables = [(k, v) for k, v in table.items() if isinstance(v, Mapping)]
    # an empty table still gets its header, so the key exists when the text is read back
    if prefix and (values or not tables):
        if lines:
            lines.append("")
        lines.append(f"[{'.'.join(_key(k) for k in prefix)}]")
    for key, value in values:
        lines.append(f"{_key(key)} = {_value(value)}")
    for key, value in tables:
        _table(value, (*prefix, key), lines)


def dumps_value(value: Any) -> str:
    """One value as TOML writes it (``400.0``, ``"lp"``, ``[1.0, 2.0]``, ``{ a = 1 }``)."""
    return _value(value)


def _key(key: str) -> str:
    return key if _BARE_KEY.fullmatch(key) else _string(key)


def _value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        return _string(value)
    if isinstance(value, (dt.datetime, dt.date, dt.time)):
        return value.isoformat()
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_value(v) for v in value) + "]"
    if isinstance(value, Mapping):
        return "{" + ", ".join(f"{_key(k)} = {_value(v)}" for k, v in value.items()) + "}"
    raise TypeError(f"TOML cannot hold {type(value).__name__} {value!r}")


def _string(text: str) -> str:
    out = []
    for c in text:
        if c in _ESCAPES:
            out.append(_ESCAPES[c])
        elif ord(c) < 0x20 or ord(c) == 0x7F:  # control characters must be escaped in TOML
            out.append(f"\\u{ord(c):04x}")
        else:
            out.append(c)
    return '"' + "".join(out) + '"'
