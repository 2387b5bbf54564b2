"""The JSON payloads of a block of records given as rows of a float64 array: the bytes
:meth:`Recorder.record` writes for each (``orjson.dumps`` of the record with ``t``, keys sorted,
numpy arrays), built for the whole block at once.

orjson writes the numbers of the block as one 2-D array (its shortest round-trip text of each
double, ``null`` for a non-finite one, the same text as for the field alone); a compiled kernel
(:func:`cablesim.recording._kernels.json_rows`) then cuts that text into the records, putting
each field's key before its numbers and the status string in its place. The numbers' columns are
taken field after field in key order, so a record's numbers come in the order of its text.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import orjson

from cablesim.recording.errors import RecordingError

__all__ = ["JsonRowEncoder", "string_table"]

_NUMPY = orjson.OPT_SERIALIZE_NUMPY
#: fields written as one number (the others are arrays)
_SCALARS = ("t",)
#: the string field of a record, given per row as a code into a table of names
_STRING = "solver_status"


def string_table(pieces: Sequence[bytes]) -> tuple[np.ndarray, np.ndarray]:
    """(bytes, ends) of ``pieces`` back to back: piece ``c`` ends at ``ends[c]``."""
    data = np.frombuffer(b"".join(pieces) or b"\0", dtype=np.uint8)
    return data, np.cumsum([len(p) for p in pieces], dtype=np.int64)


class JsonRowEncoder:
    """Encodes records of one shape, given as rows of a float64 array.

    Args:
        columns: ``(name, start, stop)`` of each numeric field: the field is
            ``row[start:stop]`` (``t`` one column, written as a number, the others arrays; a
            field with ``start == stop`` is left out, as :meth:`RecordRows.records_of` leaves
            it out). Every record also has the string field ``solver_status``.

    Raises:
        RecordingError: no numeric field, ``t`` is not one column, or a field is given twice.
    """

    def __init__(self, columns: Sequence[tuple[str, int, int]]) -> None:
        fields = {name: (start, stop) for name, start, stop in columns if stop > start}
        if len(fields) != len([c for c in columns if c[2] > c[1]]) or _STRING in fields:
            raise RecordingError(f"fields given twice or {_STRING} among the columns: {columns}")
        for name in _SCALARS:
            if name in fields and fields[name][1] - fields[name][0] != 1:
                raise RecordingError(f"{name} is one number, got columns {fields[name]}")
        if not fields:
            raise RecordingError("a record needs a numeric field")
        names = sorted([*fields, _STRING])
        arrays = [n in fields and n not in _SCALARS for n in names]
        prefixes: list[bytes] = []
        widths: list[int] = []
        order: list[int] = []
        for i, name in enumerate(names):
            close = b"]" if i > 0 and arrays[i - 1] else b""
            lead = b"{" if i == 0 else b","
            prefixes.append(close + lead + orjson.dumps(name) + b":" + (b"[" if arrays[i] else b""))
            if name in fields:
                start, stop = fields[name]
                widths.append(stop - start)
                order.extend(range(start, stop))
            else:
                widths.append(-1)
        self._prefixes, self._prefix_ends = string_table(prefixes)
        self._suffix = np.frombuffer((b"]" if arrays[-1] else b"") + b"}", dtype=np.uint8)
        self._widths = np.array(widths, dtype=np.int64)
        self._order = np.array(order, dtype=np.intp)
        # bytes of a record besides its numbers' text and its string
        self._fixed = int(self._prefix_ends[-1]) + self._suffix.shape[0]
        self._strings: dict[tuple[str, ...], tuple[np.ndarray, np.ndarray, int]] = {}

    def _string_table(self, names: Sequence[str]) -> tuple[np.ndarray, np.ndarray, int]:
        key = tuple(names)
        found = self._strings.get(key)
        if found is None:
            pieces = [orjson.dumps(name) for name in key]
            found = self._strings[key] = (*string_table(pieces), max(map(len, pieces)))
        return found

    def encode(
        self, rows: np.ndarray, codes: np.ndarray, names: Sequence[str]
    ) -> tuple[np.ndarray, np.ndarray]:
        """(bytes, ends): the JSON objects of ``rows`` (float64, shape (N, columns)) back to
        back, object ``r`` ending at ``ends[r]``; row ``r``'s ``solver_status`` is
        ``names[codes[r]]``."""
        from cablesim.recording._kernels import json_rows

        n = rows.shape[0]
        codes = np.asarray(codes, dtype=np.int64)
        if codes.shape != (n,) or (n and (codes.min() < 0 or codes.max() >= len(names))):
            raise RecordingError(f"{n} rows need {n} string codes below {len(names)}")
        ends = np.zeros(n, dtype=np.int64)
        if n == 0:
            return np.zeros(0, dtype=np.uint8), ends
        numbers = np.ascontiguousarray(rows[:, self._order], dtype=np.float64)
        dumped = orjson.dumps(numbers, option=_NUMPY)
        words = np.zeros(len(dumped) // 8 + 1, dtype="<u8")
        text = words.view(np.uint8)
        text[: len(dumped)] = np.frombuffer(dumped, dtype=np.uint8)
        strings, string_ends, longest = self._string_table(names)
        out = np.empty(text.shape[0] + n * (self._fixed + longest), dtype=np.uint8)
        json_rows(
            text,
            words,
            n,
            self._prefixes,
            self._prefix_ends,
            self._widths,
            codes,
            strings,
            string_ends,
            self._suffix,
            out,
            ends,
        )
        return out[: ends[-1]], ends
