"""Decoding a log's messages into records (dicts), whatever their message encoding.

Every reader in cablesim goes through :func:`decoder`: one decode function per encoding,
``json`` (:func:`decode_json`) and ``protobuf`` (:func:`protobuf_decoder`, from the
``FileDescriptorSet`` in the channel's schema record). A record decodes to the same dict in both:
field names as keys in sorted order, arrays as lists of floats, ``t`` a float,
``solver_status`` a string.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import orjson

from cablesim.recording.errors import RecordingError

__all__ = ["ENCODINGS", "Decode", "decode_json", "decode_schema", "decoder", "protobuf_decoder"]

#: message encodings the readers decode
ENCODINGS = ("json", "protobuf")

Decode = Callable[[bytes], dict[str, Any]]


def decode_json(data: bytes) -> dict[str, Any]:
    """A ``json`` message: the JSON object (``null`` stays ``None``)."""
    return orjson.loads(data)


def protobuf_decoder(schema_name: str, schema_data: bytes) -> Decode:
    """The decode function of ``protobuf`` messages of the message ``schema_name`` whose
    serialised ``FileDescriptorSet`` is ``schema_data`` (a protobuf channel's schema record).

    The function gives the message's fields by name: repeated fields as lists (left out when
    empty, as a JSON record leaves an absent array out), singular ones always, enums by name.

    Raises:
        RecordingError: the descriptor set cannot be parsed or lacks ``schema_name``.
    """
    from google.protobuf import descriptor_pb2, descriptor_pool, message_factory
    from google.protobuf.message import DecodeError

    pool = descriptor_pool.DescriptorPool()
    try:
        for proto in descriptor_pb2.FileDescriptorSet.FromString(schema_data).file:
            pool.Add(proto)
        descriptor = pool.FindMessageTypeByName(schema_name)
    except (DecodeError, KeyError, TypeError) as err:
        raise RecordingError(f"protobuf schema {schema_name!r} cannot be read: {err}") from None
    parse = message_factory.GetMessageClass(descriptor).FromString
    fields = sorted(descriptor.fields, key=lambda f: f.name)
    repeated = {f.name: f.is_repeated for f in fields}
    enums = {
        f.name: {v.number: v.name for v in f.enum_type.values}
        for f in fields
        if f.enum_type is not None
    }
    names = [f.name for f in fields]

    def decode(data: bytes) -> dict[str, Any]:
        try:
            message = parse(data)
        except DecodeError as err:
            raise RecordingError(f"a {schema_name} message cannot be parsed: {err}") from None
        record: dict[str, Any] = {}
        for name in names:
            value = getattr(message, name)
            if repeated[name]:
                if len(value):
                    record[name] = list(value)
            elif name in enums:
                record[name] = enums[name].get(value, value)
            else:
                record[name] = value
        return record

    return decode


def decoder(topic: str, message_encoding: str, schema: Any) -> Decode:
    """The decode function of a channel: ``topic``, its message encoding and its schema record
    (``mcap.records.Schema`` or ``None``).

    Raises:
        RecordingError: an encoding cablesim does not read, or a protobuf channel without a
            readable schema.
    """
    if message_encoding == "json":
        return decode_json
    if message_encoding == "protobuf":
        if schema is None or schema.encoding != "protobuf":
            raise RecordingError(f"{topic}: a protobuf channel needs a protobuf schema record")
        return protobuf_decoder(schema.name, bytes(schema.data))
    raise RecordingError(
        f"{topic}: message encoding {message_encoding!r} is not one cablesim reads "
        f"(it reads {', '.join(ENCODINGS)})"
    )


def decode_schema(schema: Any) -> dict[str, Any] | None:
    """A channel's schema record as a dict: the JSON Schema of a ``jsonschema`` record,
    ``None`` for none or one of another encoding (a protobuf descriptor set)."""
    if schema is None or not schema.data or schema.encoding != "jsonschema":
        return None
    return orjson.loads(schema.data)
