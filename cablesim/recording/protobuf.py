"""The ``protobuf`` encoding of the cable-robot record: its schema and its block encoder.

The record's protobuf message ``cablesim.RobotRecord`` has one field per field of the JSON
record, with the same name: ``t`` a ``double``, ``solver_status`` a ``string``, every array a
packed ``repeated double``. Field numbers (:data:`FIELD_NUMBERS`) are part of the file contract
and never change. The schema record of a log holds the message as a serialised
``google.protobuf.FileDescriptorSet`` (schema encoding ``protobuf``, message encoding
``protobuf``), which is what Foxglove reads.

For a robot the record's shape is fixed (the number of cables, motors, passive joints), so every
message of a channel has the same bytes up to its doubles and its status string: the tags and
lengths of a packed field do not depend on the values. :class:`RecordEncoder` therefore writes a
block of records in one compiled pass: a byte template per record, with the doubles
(little-endian IEEE 754, as the wire format prescribes) copied to fixed offsets. The
``solver_status`` string, the only field of variable length, is written last; protobuf parsers
accept fields in any order.

Doubles keep every bit: NaN and infinity stay what they were (JSON logs write them as
``null``, which reads back as NaN).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from cablesim.recording.errors import RecordingError
from cablesim.recording.schema import SCHEMA_NAME

__all__ = [
    "ENCODING",
    "FIELD_NUMBERS",
    "RecordEncoder",
    "encode_record",
    "file_descriptor_set",
]

#: MCAP schema and message encoding of a protobuf channel (the names Foxglove expects)
ENCODING = "protobuf"
#: record field -> protobuf field number: the file contract, as a .proto file fixes it (a
#: number is never reused; a new field takes the next one)
FIELD_NUMBERS: dict[str, int] = {
    "t": 1,
    "position": 2,
    "orientation": 3,
    "linear_velocity": 4,
    "angular_velocity": 5,
    "reference_position": 6,
    "reference_orientation": 7,
    "cable_length": 8,
    "cable_rest_length": 9,
    "tension": 10,
    "tension_command": 11,
    "solver_status": 12,
    "task_position": 13,
    "task_reference": 14,
    "motor_angle": 15,
    "motor_velocity": 16,
    "motor_torque": 17,
    "passive_joint_angle": 18,
    "passive_joint_velocity": 19,
}
_SCALARS = ("t",)  # singular double
_STRINGS = ("solver_status",)  # singular string
_PACKAGE, _MESSAGE = SCHEMA_NAME.rsplit(".", 1)
_WIRE_I64 = 1  # wire type of a double
_WIRE_LEN = 2  # wire type of a packed repeated field or a string
_DOUBLE = np.dtype("<f8")


def file_descriptor_set() -> bytes:
    """The serialised ``FileDescriptorSet`` of ``cablesim.RobotRecord`` (proto3): the data of a
    protobuf log's schema record."""
    from google.protobuf import descriptor_pb2

    field_type = descriptor_pb2.FieldDescriptorProto
    files = descriptor_pb2.FileDescriptorSet()
    proto = files.file.add(name="cablesim/robot_record.proto", package=_PACKAGE, syntax="proto3")
    message = proto.message_type.add(name=_MESSAGE)
    for name, number in FIELD_NUMBERS.items():
        field = message.field.add(name=name, number=number, json_name=name)
        if name in _SCALARS:
            field.type, field.label = field_type.TYPE_DOUBLE, field_type.LABEL_OPTIONAL
        elif name in _STRINGS:
            field.type, field.label = field_type.TYPE_STRING, field_type.LABEL_OPTIONAL
        else:
            field.type, field.label = field_type.TYPE_DOUBLE, field_type.LABEL_REPEATED
    return files.SerializeToString(deterministic=True)


def _varint(value: int) -> bytes:
    out = bytearray()
    while value >= 0x80:
        out.append((value & 0x7F) | 0x80)
        value >>= 7
    out.append(value)
    return bytes(out)


def _tag(name: str, wire_type: int) -> bytes:
    return _varint(FIELD_NUMBERS[name] << 3 | wire_type)


class RecordEncoder:
    """Encodes records of one shape, given as rows of a float64 array.

    Args:
        columns: ``(name, start, stop)`` of each numeric field: the field is
            ``row[start:stop]`` (``t`` has one column; a field with ``start == stop`` is left
            out, as the JSON record leaves it out).

    Raises:
        RecordingError: a field the message does not have, or a string field among the columns.
    """

    def __init__(self, columns: Sequence[tuple[str, int, int]]) -> None:
        unknown = [name for name, _, _ in columns if name not in FIELD_NUMBERS]
        if unknown:
            raise RecordingError(
                f"fields {unknown} have no field in the protobuf message {SCHEMA_NAME} "
                f"(it has {list(FIELD_NUMBERS)}); log them with encoding 'json'"
            )
        template = bytearray()
        # per numeric field: its doubles' offset in the template, first column, width
        segments: list[tuple[int, int, int]] = []
        for name, start, stop in sorted(columns, key=lambda c: FIELD_NUMBERS[c[0]]):
            width = stop - start
            if name in _STRINGS:
                raise RecordingError(f"{name} is a string, not a column of numbers")
            if name in _SCALARS:
                if width != 1:
                    raise RecordingError(f"{name} is one number, got {width} columns")
                template += _tag(name, _WIRE_I64)
            elif width == 0:
                continue
            else:
                template += _tag(name, _WIRE_LEN) + _varint(8 * width)
            segments.append((len(template), start, width))
            template += bytes(8 * width)
        self.size = len(template)
        """bytes of a record up to its status string"""
        # the template as (bytes before a segment, its doubles' first and last byte in a row)
        self._literals: list[tuple[bytes, int, int]] = []
        end = 0
        for offset, start, width in segments:
            self._literals.append((bytes(template[end:offset]), 8 * start, 8 * (start + width)))
            end = offset + 8 * width
        self._template = np.frombuffer(bytes(template), dtype=np.uint8)
        self._segments = np.array(segments, dtype=np.int64).reshape(-1, 3)
        # the columns a row must have (the kernel copies unchecked)
        self._need = int((self._segments[:, 1] + self._segments[:, 2]).max(initial=0))
        # per tuple of status names: their fields back to back, the ends, the longest
        self._status: dict[tuple[str, ...], tuple[np.ndarray, np.ndarray, int]] = {}

    def _status_table(self, names: Sequence[str]) -> tuple[np.ndarray, np.ndarray, int]:
        """The ``solver_status`` fields (tag, length, UTF-8 bytes) of ``names`` as a string
        table (:func:`~cablesim.recording.json_rows.string_table`) and the longest's bytes."""
        from cablesim.recording.json_rows import string_table

        key = tuple(names)
        found = self._status.get(key)
        if found is None:
            pieces = [_status_field(status) for status in key]
            found = self._status[key] = (*string_table(pieces), max(map(len, pieces), default=0))
        return found

    def encode(self, rows: np.ndarray, statuses: Sequence[str]) -> list[bytes]:
        """The payloads of ``rows`` (shape (N, columns), float64), each with its
        ``solver_status`` string (N of them): :meth:`packed`'s bytes, joined from the template's
        pieces and the rows' doubles in Python (a record at a time, as :meth:`Recorder.record`
        logs them, costs about one compiled call, and needs no compile)."""
        n = rows.shape[0]
        if len(statuses) != n:
            raise RecordingError(f"{n} rows but {len(statuses)} solver statuses")
        values = self._values(rows)
        raw = values.tobytes()
        row_bytes = 8 * values.shape[1]
        out = []
        for r, status in enumerate(statuses):
            base = r * row_bytes
            parts: list[bytes] = []
            for literal, first, last in self._literals:
                parts += (literal, raw[base + first : base + last])
            parts.append(_status_field(status))
            out.append(b"".join(parts))
        return out

    def _values(self, rows: np.ndarray) -> np.ndarray:
        """``rows`` as a C-contiguous float64 array, checked to hold every segment's columns."""
        values = np.ascontiguousarray(rows, dtype=_DOUBLE)
        if values.ndim != 2 or values.shape[1] < self._need:  # the kernel copies unchecked
            raise RecordingError(f"rows of {self._need} columns needed, got shape {values.shape}")
        return values

    def packed(
        self, rows: np.ndarray, codes: np.ndarray, names: Sequence[str]
    ) -> tuple[np.ndarray, np.ndarray]:
        """(bytes, ends): the payloads of ``rows`` (shape (N, columns), float64) back to back,
        payload ``r`` ending at ``ends[r]``, its ``solver_status`` ``names[codes[r]]``: the
        template of each row with its doubles, then the string, in one compiled pass
        (:func:`cablesim.recording._kernels.protobuf_rows`)."""
        from cablesim.recording._kernels import protobuf_rows

        n = rows.shape[0]
        codes = np.asarray(codes, dtype=np.int64).reshape(-1)
        if codes.shape != (n,) or (n and (codes.min() < 0 or codes.max() >= len(names))):
            raise RecordingError(f"{n} rows need {n} status codes below {len(names)}")
        strings, string_ends, longest = self._status_table(names)
        values = self._values(rows)
        out = np.empty(n * (self.size + longest), dtype=np.uint8)
        ends = np.zeros(n, dtype=np.int64)
        if n:
            protobuf_rows(
                values.reshape(-1).view(np.uint8),
                values.shape[1],
                self._template,
                self._segments,
                codes,
                strings,
                string_ends,
                out,
                ends,
            )
        return out[: ends[-1] if n else 0], ends


def _status_field(status: str) -> bytes:
    """The ``solver_status`` field of a record: its tag, its length, its UTF-8 bytes."""
    data = status.encode()
    return _tag("solver_status", _WIRE_LEN) + _varint(len(data)) + data


def encode_record(fields: Mapping[str, Any], encoders: dict[Any, RecordEncoder]) -> bytes:
    """The payload of one record (its fields with ``t``, as :meth:`Recorder.record` logs it):
    numbers and arrays of numbers, and the ``solver_status`` string. ``encoders`` caches an
    encoder per record shape (pass the same dict for every record of a log).

    Raises:
        RecordingError: a field the message does not have or a value that is not numeric.
    """
    status = fields.get("solver_status", "")
    if not isinstance(status, str):
        raise RecordingError(f"solver_status must be a string, got {type(status).__name__}")
    names = [n for n in fields if n not in _STRINGS]
    try:
        values = [np.asarray(fields[n], dtype=_DOUBLE).ravel() for n in names]
    except (TypeError, ValueError) as err:
        raise RecordingError(f"a protobuf record holds numbers and solver_status: {err}") from None
    key = tuple(zip(names, (v.size for v in values), strict=True))
    encoder = encoders.get(key)
    if encoder is None:
        columns, at = [], 0
        for name, width in key:
            columns.append((name, at, at + width))
            at += width
        encoder = encoders[key] = RecordEncoder(columns)
    row = np.concatenate(values) if values else np.zeros(0)
    return encoder.encode(row[None, :], [status])[0]
