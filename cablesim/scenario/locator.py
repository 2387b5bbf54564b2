"""Line numbers in a TOML text: where each table, key and array element is written.

Scenario, sweep and robot description files report every problem at the line of its field
(:class:`TomlLocator`).
"""

from __future__ import annotations

import re
import sys
from bisect import bisect_right
from collections.abc import Sequence

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

__all__ = ["TomlLocator"]

#: a field path: keys and array indices (``("controller", "schedule", 1, "t")``)
Path_ = tuple[str | int, ...]


# ------------------------------------------------------------------------------- TOML locations
_BARE_KEY = re.compile(r"[A-Za-z0-9_-]+")


class TomlLocator:
    """Line numbers of the tables, keys and array elements of a TOML text.

    ``line(("controller", "schedule", 1, "t"))`` is the line where that value is written; for a
    path that is not in the text (a missing field), the line of its closest written ancestor
    (the table it belongs in), or 1.

    The text must be valid TOML (parse it first): on anything unexpected the scanner stops and
    keeps the locations found so far.
    """

    def __init__(self, text: str) -> None:
        self.text = text
        self.locations: dict[Path_, int] = {}
        self._line_starts = [0] + [m.end() for m in re.finditer("\n", text)]
        self._aot: dict[Path_, int] = {}
        try:
            self._scan()
        except (IndexError, ValueError):
            pass

    def line(self, path: Sequence[str | int]) -> int:
        """1-based line of ``path`` or of its closest ancestor in the text."""
        key = tuple(path)
        while key:
            if key in self.locations:
                return self.locations[key]
            key = key[:-1]
        return 1

    # -- scanner ---------------------------------------------------------------------------------
    def _line_of(self, i: int) -> int:
        return bisect_right(self._line_starts, i)

    def _record(self, path: Path_, i: int) -> None:
        self.locations.setdefault(path, self._line_of(i))

    def _skip(self, i: int, newlines: bool = True) -> int:
        """Skip blanks, comments and (if ``newlines``) line ends."""
        text = self.text
        n = len(text)
        while i < n:
            c = text[i]
            if c in " \t\r" or (newlines and c == "\n"):
                i += 1
            elif c == "#":
                while i < n and text[i] != "\n":
                    i += 1
            else:
                break
        return i

    def _key(self, i: int) -> tuple[list[str], int]:
        text = self.text
        keys: list[str] = []
        while True:
            i = self._skip(i, newlines=False)
            c = text[i]
            if c == '"':
                j = i + 1
                buf = []
                while text[j] != '"':
                    if text[j] == "\\":
                        buf.append(text[j : j + 2])
                        j += 2
                    else:
                        buf.append(text[j])
                        j += 1
                raw = "".join(buf)
                try:
                    keys.append(tomllib.loads(f'k = "{raw}"')["k"])
                except tomllib.TOMLDecodeError:
                    keys.append(raw)
                i = j + 1
            elif c == "'":
                j = text.index("'", i + 1)
                keys.append(text[i + 1 : j])
                i = j + 1
            else:
                m = _BARE_KEY.match(text, i)
                if m is None:
                    raise ValueError("bad key")
                keys.append(m.group())
                i = m.end()
            i = self._skip(i, newlines=False)
            if i < len(text) and text[i] == ".":
                i += 1
                continue
            return keys, i

    def _value(self, i: int, path: Path_) -> int:
        text = self.text
        c = text[i]
        if c == "[":
            i += 1
            index = 0
            while True:
                i = self._skip(i)
                if text[i] == "]":
                    return i + 1
                self._record((*path, index), i)
                i = self._value(i, (*path, index))
                i = self._skip(i)
                if text[i] == ",":
                    i += 1
                    index += 1
        if c == "{":
            i += 1
            while True:
                i = self._skip(i)
                if text[i] == "}":
                    return i + 1
                if text[i] == ",":
                    i += 1
                    continue
                start = i
                keys, i = self._key(i)
                full = (*path, *keys)
                for k in range(1, len(keys) + 1):
                    self._record((*path, *keys[:k]), start)
                i = self._skip(i)
                if text[i] != "=":
                    raise ValueError("expected =")
                i = self._value(self._skip(i + 1), full)
        for quote in ('"""', "'''"):
            if text.startswith(quote, i):
                j = i + 3
                while True:
                    j = text.index(quote, j)
                    if quote == '"""' and _escaped(text, j):
                        j += 1
                        continue
                    break
                j += 3
                while j < len(text) and text[j] == quote[0]:  # up to two quotes end the content
                    j += 1
                return j
        if c == '"':
            j = i + 1
            while text[j] != '"':
                j += 2 if text[j] == "\\" else 1
            return j + 1
        if c == "'":
            return text.index("'", i + 1) + 1
        j = i
        while j < len(text) and text[j] not in ",]}\n#":
            j += 1
        return j

    def _scan(self) -> None:
        text = self.text
        current: Path_ = ()
        i = 0
        while True:
            i = self._skip(i)
            if i >= len(text):
                return
            if text[i] == "[":
                array = text.startswith("[[", i)
                start = i
                keys, i = self._key(i + (2 if array else 1))
                i += 2 if array else 1
                resolved: Path_ = ()
                for k, key in enumerate(keys):
                    resolved = (*resolved, key)
                    last = k == len(keys) - 1
                    if resolved in self._aot and not (last and array):
                        resolved = (*resolved, self._aot[resolved])
                    self._record(resolved, start)
                if array:
                    index = self._aot.get(resolved, -1) + 1
                    self._aot[resolved] = index
                    resolved = (*resolved, index)
                    self._record(resolved, start)
                current = resolved
                continue
            start = i
            keys, i = self._key(i)
            for k in range(1, len(keys) + 1):
                self._record((*current, *keys[:k]), start)
            i = self._skip(i, newlines=False)
            if text[i] != "=":
                raise ValueError("expected =")
            i = self._value(self._skip(i + 1, newlines=False), (*current, *keys))


def _escaped(text: str, j: int) -> bool:
    """Whether the character at ``j`` is preceded by an odd number of backslashes."""
    n = 0
    while j - n - 1 >= 0 and text[j - n - 1] == "\\":
        n += 1
    return n % 2 == 1
