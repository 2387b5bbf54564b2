"""The bytes of a scene message with only the per-message values left to fill in."""

from __future__ import annotations

import operator
import re
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
import orjson

from cablesim.evaluation import KernelChoice
from cablesim.recording.foxglove.constants import _DUMPS_OPTIONS, _NS_PER_S, BLUE, GREY, RED
from cablesim.recording.foxglove.geometry import SceneGeometry
from cablesim.recording.foxglove.messages import SceneStyle, scene_update
from cablesim.recording.json_rows import string_table
from cablesim.recording.packed import split_payloads

__all__ = []

#: a placeholder string in the template's JSON; no value of a scene contains "@@"
_SLOT = "@@slot:{}@@"
_SLOT_PATTERN = re.compile(rb'"@@slot:(\d+)@@"')
#: the longest timestamp object as orjson writes it (sorted keys, decimal integers)
_STAMP_BYTES = len(b'{"nsec":999999999,"sec":9223372036}')
#: the timestamp object as orjson writes it (sorted keys): nanoseconds, seconds
_STAMP = b'{"nsec":%d,"sec":%d}'
#: log times [ns] from here on do not fit the kernel's int64 (scene_update writes them)
_INT64_LIMIT = 1 << 63
#: the first per-message values: the timestamp object, the platform cube's centre (3) and
#: orientation (4); then the cable end points (3 m), their colours (4 m), their thickness and
#: slack texts (2 m) and their tensions (m)
_HEAD_VALUES = 8


class _SceneTemplate:
    """The bytes of :func:`scene_update` with only the per-message values left to fill in.

    The frame entity, the platform's size and colour, the cables' anchor points, the line types
    and the entity layout do not change between messages of one topic. The template is
    ``orjson.dumps(scene_update(...), option=OPT_SORT_KEYS)`` of one message whose changing
    leaves (timestamps, platform pose, cable end points, colours, thicknesses, metadata values)
    were replaced by placeholders, cut at those placeholders into the text between the
    values. A block of messages then costs one compiled call for their 7m + 7 changing floats
    (:func:`cablesim.recording._kernels.scene_numbers`), one orjson call for their text, one
    ``%`` of their tensions and one compiled call that fills the template
    (:func:`~cablesim.recording._kernels.scene_payloads`), not a dict tree of ~60m + 120
    nodes per message.

    Byte identity with :func:`scene_update` holds by construction: the kernel computes the
    numbers with the same floating-point operations in the same order (:func:`scene_update`
    makes its sums in a fixed order, without BLAS calls, and numba neither fuses nor reorders
    float operations), the floats go through the same orjson writer (a float64 array element
    is written as the same Python float), and the tension texts through the same ``.6g``
    conversion (``%.6g`` of a float is ``format(x, ".6g")``).

    Where ``method`` (:class:`~cablesim.evaluation.KernelChoice`) does not take the kernels, the
    numbers come from the numbers kernel's Python function run uncompiled (the same operations
    in the same order) and the fill from a ``%`` format of the pieces: a run that must not wait
    for a compile (``"cached"``: the Python loop of a first run) writes the same bytes without
    them.

    Args:
        geometry, style, tension_range, slack_tension: as :func:`scene_update`.
        method: how the numbers and the fill are evaluated, one of
            :data:`~cablesim.evaluation.EVALUATION_METHODS`.
    """

    def __init__(
        self,
        geometry: SceneGeometry,
        style: SceneStyle,
        tension_range: tuple[float, float],
        slack_tension: float,
        method: str = "auto",
    ) -> None:
        self.geometry = geometry
        self.style = style
        self.tension_range = tension_range
        self.slack_tension = slack_tension
        self.method = method
        self._numbers_choice = KernelChoice(method, _kernel("scene_numbers"), "the scene kernel")
        self._fill_choice = KernelChoice(method, _kernel("scene_payloads"), "the scene kernel")
        self._text_choice = KernelChoice(method, _kernel("g6_texts"), "the scene kernel")
        self.n_cables = geometry.n_cables
        self.low, self.high = (float(v) for v in tension_range)
        self.slack = float(slack_tension)
        # the kernel's operands
        self.attachments = np.ascontiguousarray(geometry.attachments, dtype=float)
        self.offset = np.ascontiguousarray(geometry.platform_offset, dtype=float)
        self.box = np.ascontiguousarray(geometry.platform_box_quaternion, dtype=float)
        self.colours = np.array([BLUE, RED, GREY], dtype=float)
        self.bounds = np.array([self.low, self.high, self.slack])
        # a cable's thickness when taut and when slack, its slack text when taut and when slack
        flags = [
            orjson.dumps(float(style.cable_thickness)),
            orjson.dumps(float(style.slack_thickness)),
        ]
        flags += [b'"false"', b'"true"']
        self.flags, self.flag_ends = string_table(flags)
        self._flag_texts = flags
        pieces, self.slots = self._build()
        self.pieces, self.piece_ends = string_table(pieces)
        # the fill without its kernel: the pieces as one format, the values picked in slot order
        self._format = b"%s".join(piece.replace(b"%", b"%%") for piece in pieces)
        self._slot_values = operator.itemgetter(*self.slots.tolist())
        # bytes of a message besides its numbers' and tensions' texts: the pieces, its
        # timestamps, thickness and slack texts, the tensions' quotes
        stamps = int(np.count_nonzero(self.slots == 0))
        self.fixed = len(b"".join(pieces)) + stamps * _STAMP_BYTES
        self.fixed += self.n_cables * (max(map(len, flags[:2])) + max(map(len, flags[2:])) + 2)

    def _build(self) -> tuple[list[bytes], np.ndarray]:
        """The message's text between its values, and which value each slot between two
        pieces holds (0: the timestamp, then the numbers, thickness and slack texts, tension
        texts in the order of :data:`_HEAD_VALUES`' comment)."""
        m = self.n_cables
        message = scene_update(
            self.geometry,
            0.0,
            np.zeros(3),
            np.array([1.0, 0.0, 0.0, 0.0]),
            np.zeros(m),
            self.tension_range,
            self.slack_tension,
            self.style,
        )
        ids = [entity["id"] for entity in message["entities"]]
        if ids != ["frame", "platform", *(f"cable_{i + 1}" for i in range(m))]:
            raise RuntimeError(f"unexpected scene entities {ids}")

        def slots(keys: str, first: int) -> dict[str, str]:
            return {k: _SLOT.format(first + j) for j, k in enumerate(keys)}

        for entity in message["entities"]:
            entity["timestamp"] = _SLOT.format(0)
        pose = message["entities"][1]["cubes"][0]["pose"]
        pose["position"] = slots("xyz", 1)
        pose["orientation"] = slots("xyzw", 4)
        ends, colours = _HEAD_VALUES, _HEAD_VALUES + 3 * m
        flags, tensions = colours + 4 * m, colours + 6 * m
        for i, cable in enumerate(message["entities"][2:]):
            (line,) = cable["lines"]
            line["points"][1] = slots("xyz", ends + 3 * i)
            line["color"] = slots("rgba", colours + 4 * i)
            line["thickness"] = _SLOT.format(flags + 2 * i)
            tension, slack = cable["metadata"]
            slack["value"] = _SLOT.format(flags + 2 * i + 1)
            tension["value"] = _SLOT.format(tensions + i)
        pieces = _SLOT_PATTERN.split(orjson.dumps(message, option=_DUMPS_OPTIONS))
        order = [int(k) for k in pieces[1::2]]
        if sorted(set(order)) != list(range(tensions + m)):
            raise RuntimeError("the scene template lost a placeholder")
        return pieces[0::2], np.array(order, dtype=np.int64)

    def matches(
        self,
        geometry: SceneGeometry,
        style: SceneStyle,
        tension_range: tuple[float, float],
        slack_tension: float,
        method: str = "auto",
    ) -> bool:
        """Whether the template was built for these (the same objects, the same method)."""
        return (
            self.geometry is geometry
            and self.style is style
            and self.tension_range is tension_range
            and self.slack_tension is slack_tension
            and self.method == method
        )

    def payload(
        self,
        ns: int,
        position: np.ndarray | Sequence[float],
        orientation: np.ndarray | Sequence[float],
        tensions: np.ndarray | Sequence[float],
    ) -> bytes | None:
        """The JSON of :func:`scene_update` at log time ``ns`` [ns] (shapes as there).

        ``None`` for input that :func:`scene_update` rejects, or that this path leaves to it
        (a pose whose coordinates' sum overflows), so that the caller gets its answer.
        """
        p = np.asarray(position, dtype=float)  # as _vector
        q = np.asarray(orientation, dtype=float)
        t_cable = np.asarray(tensions, dtype=float)
        if p.shape != (3,) or q.shape != (4,) or t_cable.shape != (self.n_cables,):
            return None
        return self.payloads([ns], p[None], q[None], t_cable[None])[0]

    def payloads(
        self,
        ns: Sequence[int],
        positions: np.ndarray,
        orientations: np.ndarray,
        tensions: np.ndarray,
    ) -> list[bytes | None]:
        """:meth:`payload` of k messages: log times ``ns`` [ns], ``positions`` (k, 3),
        ``orientations`` (k, 4), ``tensions`` (k, m) (:meth:`packed`, cut into payloads)."""
        k = len(ns)
        found = self.packed(ns, positions, orientations, tensions)
        if found is None:
            return [None] * k
        return _cut(*found)

    def packed(
        self,
        ns: Sequence[int] | np.ndarray,
        positions: np.ndarray,
        orientations: np.ndarray,
        tensions: np.ndarray,
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
        """(data, ends, ok): the payloads of k messages back to back in ``data`` (uint8,
        writable), payload ``r`` ending at ``ends[r]`` (int64) — log times ``ns`` [ns],
        ``positions`` (k, 3), ``orientations`` (k, 4), ``tensions`` (k, m) — where ``ok[r]``;
        a row that is not ok holds bytes to be replaced (input that :meth:`payload` leaves to
        :func:`scene_update`). ``None`` where a shape is wrong.

        The numbers and the fill each by their compiled kernel where :attr:`method` takes it
        (:class:`~cablesim.evaluation.KernelChoice`), else the numbers by the kernel's Python
        function (uncompiled: the same floating-point operations in the same order) and the
        fill by a ``%`` format of the same pieces: the same bytes."""
        k = len(ns)
        p = np.ascontiguousarray(positions, dtype=float)
        q = np.ascontiguousarray(orientations, dtype=float)
        t_cable = np.ascontiguousarray(tensions, dtype=float)
        m = self.n_cables
        if p.shape != (k, 3) or q.shape != (k, 4) or t_cable.shape != (k, m):
            return None
        numbers = np.empty((k, 7 + 7 * m))
        taut = np.empty((k, m), dtype=np.bool_)
        good = np.empty(k, dtype=np.bool_)
        arguments = (
            p, q, t_cable, self.attachments, self.offset, self.box, self.colours, self.bounds,
            numbers, taut, good,
        )  # fmt: skip
        self._numbers_choice.call(*arguments, otherwise=_scene_numbers_uncompiled)
        ok = good
        stamps = np.zeros(k, dtype=np.int64)
        for j, stamp in enumerate(ns.tolist() if isinstance(ns, np.ndarray) else ns):
            if 0 <= stamp < _INT64_LIMIT:  # beyond (~292 years), orjson's path in scene_update
                stamps[j] = stamp
            else:
                ok[j] = False
        if k == 0:
            return np.zeros(0, dtype=np.uint8), np.zeros(0, dtype=np.int64), ok
        text = orjson.dumps(numbers, option=orjson.OPT_SERIALIZE_NUMPY)
        tension_bytes = self._tension_texts(t_cable.ravel())
        out = np.empty(k * self.fixed + len(text) + tension_bytes.shape[0], dtype=np.uint8)
        ends = np.zeros(k, dtype=np.int64)
        fill = (
            self.pieces, self.piece_ends, self.slots, 7 + 7 * m,
            np.frombuffer(text, dtype=np.uint8), stamps, taut, self.flags, self.flag_ends,
            tension_bytes, out, ends,
        )  # fmt: skip
        self._fill_choice.call(*fill, otherwise=self._fill_format)
        return out[: ends[-1]], ends, ok

    def _tension_texts(self, values: np.ndarray) -> np.ndarray:
        """``b",".join(b"%.6g" % v for v in values)`` as uint8 (one zero byte for none): by
        the compiled :func:`~cablesim.recording._kernels.g6_texts` where :attr:`method` takes
        it and it takes every value, else by Python's ``%`` (the same bytes: the kernel leaves
        it every value it cannot round as that does)."""
        text = np.empty(13 * values.shape[0] + 1, dtype=np.uint8)  # 12 bytes and a comma each
        n = self._text_choice.call(values, text, otherwise=_no_texts)
        if n > 0:
            return text[:n]
        joined = b",".join([b"%.6g"] * values.shape[0]) % tuple(values.tolist())
        return np.frombuffer(joined or b"\0", dtype=np.uint8)

    def _fill_format(self, *fill: Any) -> None:
        """What :func:`~cablesim.recording._kernels.scene_payloads` writes for the same
        arguments ``fill``, by a ``%`` format of this template's own pieces (the fixed text, the
        slots and the flag texts that the kernel's first arguments hold): the payloads into
        ``out``, their ends into ``ends``."""
        # the kernel's arguments in its order; those of the pieces are not read
        _, _, _, _, numbers, ns, taut, _, _, tensions, out, ends = fill
        payloads = self._format_payloads(numbers.tobytes(), tensions.tobytes(), ns, taut)
        np.cumsum([len(b) for b in payloads], out=ends)
        out[: ends[-1]] = np.frombuffer(b"".join(payloads), dtype=np.uint8)

    def _format_payloads(
        self, text: bytes, tension_text: bytes, stamps: np.ndarray, taut: np.ndarray
    ) -> list[bytes]:
        """The payloads of :meth:`_fill_format`, one per row: ``text`` orjson's text of the
        rows' numbers, the tension texts comma-separated, log times ``stamps`` [ns], ``taut``
        (k, m)."""
        m = self.n_cables
        rows = text[2:-2].split(b"],[")  # "[[...],[...]]": no number's text has "," or "]"
        quoted = [b'"' + t + b'"' for t in tension_text.split(b",")]
        thickness, slack = self._flag_texts[:2], self._flag_texts[2:]
        out = []
        for r, (stamp, flags) in enumerate(zip(stamps.tolist(), taut.tolist(), strict=True)):
            values = [_STAMP % (stamp % _NS_PER_S, stamp // _NS_PER_S)]
            values += rows[r].split(b",")
            for f in flags:
                values += (thickness[0 if f else 1], slack[0 if f else 1])
            values += quoted[r * m : (r + 1) * m]
            out.append(self._format % self._slot_values(values))
        return out


def _no_texts(values: np.ndarray, text: np.ndarray) -> int:
    """In place of :func:`~cablesim.recording._kernels.g6_texts` where the kernel is not taken:
    −1, every value left to Python's ``%``."""
    return -1


def _scene_numbers_uncompiled(*arguments: Any) -> None:
    """:func:`~cablesim.recording._kernels.scene_numbers` by its own Python function: the same
    floating-point operations in the same order, uncompiled (the numpy evaluation of the scene
    numbers)."""
    from cablesim.recording._kernels import scene_numbers

    with np.errstate(all="ignore"):  # x / 0 is ±inf or NaN, as the kernel's
        scene_numbers.py_func(*arguments)


def _kernel(name: str) -> Callable[[], Any]:
    """A loader of the scene kernel ``name`` of :mod:`cablesim.recording._kernels` (``None``
    where numba does not import)."""

    def load() -> Any:
        try:
            from cablesim.recording import _kernels
        except ImportError:
            return None
        return getattr(_kernels, name)

    return load


def _cut(data: np.ndarray, ends: np.ndarray, ok: np.ndarray) -> list[bytes | None]:
    """The payloads of :meth:`_SceneTemplate.packed`'s (data, ends, ok), ``None`` where not ok."""
    payloads = split_payloads(data, ends)
    return [p if good else None for p, good in zip(payloads, ok.tolist(), strict=True)]
