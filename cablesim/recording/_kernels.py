"""Compiled kernels (numba, without the interpreter lock) that build a block of log messages as
flat byte arrays: the JSON text of record rows, protobuf rows with their status strings, and the
MCAP message records and message indexes of a chunk.

Each works on a whole block in one call, so the writer threads make no Python object per
message. Imported on first use (numba takes a while to load); the machine code is compiled once,
into numba's disk cache, and loaded from there afterwards.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = [
    "block_channels",
    "chunk_messages",
    "compile_writer_kernels",
    "g6_texts",
    "interleave_messages",
    "json_rows",
    "message_indexes",
    "protobuf_rows",
    "scene_numbers",
    "scene_payloads",
]

_COMMA = 44  # ","
_CLOSE = 93  # "]"
#: the bytes of a message record before its data: opcode, record length, channel id,
#: sequence, log time, publish time
MESSAGE_HEAD = 1 + 8 + 2 + 4 + 8 + 8
#: the bytes of a message index record before its entries: opcode, record length, channel
#: id, the entries' byte length
MESSAGE_INDEX_HEAD = 1 + 8 + 2 + 4
_MESSAGE = 0x05
_MESSAGE_INDEX = 0x07


@njit(cache=True, nogil=True)
def _put(out: np.ndarray, at: int, value: int, size: int) -> None:
    """``value`` as a little-endian unsigned integer of ``size`` bytes at ``out[at]``."""
    for j in range(size):
        out[at + j] = (value >> (8 * j)) & 0xFF


@njit(cache=True, nogil=True)
def _copy(out: np.ndarray, at: int, source: np.ndarray, start: int, stop: int) -> int:
    """``source[start:stop]`` into ``out`` at ``at``; returns the position after it. (Unsigned
    indices: no check for negative ones, so the loop compiles to a block copy.)"""
    shift = np.uint64(at) - np.uint64(start)
    for j in range(np.uint64(start), np.uint64(stop)):
        out[j + shift] = source[j]
    return at + stop - start


# eight bytes at a time (SWAR): a word's bytes equal to "," or "]"
_LOW7 = np.uint64(0x7F7F7F7F7F7F7F7F)
_COMMAS = np.uint64(0x2C2C2C2C2C2C2C2C)
_CLOSES = np.uint64(0x5D5D5D5D5D5D5D5D)
#: (1 << 8·b) · this >> 56 == b: the index of a word's lowest marked byte
_BYTE_INDEX = np.uint64(0x0001020304050607)


@njit(cache=True, nogil=True)
def _zero_bytes(x: np.uint64) -> np.uint64:
    """The high bit of each byte of ``x`` that is zero (exact: no borrow between bytes)."""
    return ~(((x & _LOW7) + _LOW7) | x | _LOW7)


@njit(cache=True, nogil=True)
def _separators(word: np.uint64) -> np.uint64:
    return _zero_bytes(word ^ _COMMAS) | _zero_bytes(word ^ _CLOSES)


@njit(cache=True, nogil=True)
def _field_end(text: np.ndarray, words: np.ndarray, p: int, w: int) -> int:
    """The position of the ``w``-th comma from ``p`` on, or of the first "]" before it:
    where a field of ``w`` numbers from ``p`` ends (``words``: ``text`` as little-endian
    uint64, zero-padded)."""
    k = p >> 3
    mask = _separators(words[k]) & (~np.uint64(0) << np.uint64(8 * (p & 7)))
    seen = 0
    while True:
        while mask != 0:
            low = mask & (~mask + np.uint64(1))
            q = (k << 3) + np.int64(((low >> np.uint64(7)) * _BYTE_INDEX) >> np.uint64(56))
            if text[q] == _CLOSE:
                return q
            seen += 1
            if seen == w:
                return q
            mask ^= low
        k += 1
        mask = _separators(words[k])


@njit(cache=True, nogil=True)
def _copy_piece(out: np.ndarray, at: int, table: np.ndarray, ends: np.ndarray, c: int) -> int:
    """Piece ``c`` of ``table`` (pieces back to back, piece ``c`` ending at ``ends[c]``) into
    ``out`` at ``at``; returns the position after it."""
    return _copy(out, at, table, ends[c - 1] if c > 0 else 0, ends[c])


@njit(cache=True, nogil=True)
def json_rows(
    text: np.ndarray,
    words: np.ndarray,
    n_rows: int,
    prefixes: np.ndarray,
    prefix_ends: np.ndarray,
    widths: np.ndarray,
    codes: np.ndarray,
    strings: np.ndarray,
    string_ends: np.ndarray,
    suffix: np.ndarray,
    out: np.ndarray,
    ends: np.ndarray,
) -> None:
    """The JSON objects of ``n_rows`` rows into ``out``, object ``r`` ending at ``ends[r]``.

    ``text``: orjson's text of the rows' numbers as one 2-D array (``[[a,b,...],[...]]``: a
    number's text has no comma and no bracket), the columns field after field in key order;
    ``words``: the same bytes as little-endian uint64, zero-padded to whole words.
    Field ``f`` (in key order) is ``prefixes[prefix_ends[f-1]:prefix_ends[f]]`` (what precedes
    its value: the closing bracket of the field before, the comma or brace, the key, the
    opening bracket) followed by its ``widths[f]`` numbers, or, where ``widths[f] < 0``, by the
    string ``codes[r]`` of ``strings`` (``string_ends`` as ``prefix_ends``). ``suffix`` closes
    each object. ``out`` must hold them all.
    """
    p = 2  # after "[["
    at = 0
    n_fields = widths.shape[0]
    for r in range(n_rows):
        for f in range(n_fields):
            at = _copy_piece(out, at, prefixes, prefix_ends, f)
            w = widths[f]
            if w < 0:
                at = _copy_piece(out, at, strings, string_ends, codes[r])
                continue
            # the field's numbers run to the w-th comma, or to the row's closing bracket
            end = _field_end(text, words, p, w)
            at = _copy(out, at, text, p, end)
            p = end + 1  # after the comma or bracket
        if text[p] == _COMMA:  # "],[": the next row
            p += 2
        at = _copy(out, at, suffix, 0, suffix.shape[0])
        ends[r] = at


@njit(cache=True, nogil=True)
def protobuf_rows(
    values: np.ndarray,
    columns: int,
    template: np.ndarray,
    segments: np.ndarray,
    codes: np.ndarray,
    strings: np.ndarray,
    string_ends: np.ndarray,
    out: np.ndarray,
    ends: np.ndarray,
) -> None:
    """The protobuf messages of N rows into ``out``, message ``r`` ending at ``ends[r]``:
    ``template`` (the tags and lengths), each segment ``(offset, column, width)`` of
    ``segments`` filled with the row's ``width`` doubles from ``column`` on (``values``: the
    rows' float64 bytes, ``columns`` doubles a row), then the string ``codes[r]`` of
    ``strings`` (piece ``c`` ending at ``string_ends[c]``)."""
    at = 0
    size = template.shape[0]
    row_bytes = 8 * columns
    for r in range(codes.shape[0]):
        _copy(out, at, template, 0, size)
        for s in range(segments.shape[0]):
            first = r * row_bytes + 8 * segments[s, 1]
            _copy(out, at + segments[s, 0], values, first, first + 8 * segments[s, 2])
        ends[r] = at = _copy_piece(out, at + size, strings, string_ends, codes[r])


@njit(cache=True, nogil=True)
def block_channels(
    channel_ids: np.ndarray,
    log_times: np.ndarray,
    last: np.ndarray,
    first: np.ndarray,
    counts: np.ndarray,
    final: np.ndarray,
) -> bool:
    """Whether a block's messages (channel ids, log times [ns]) may follow a log whose channel
    ``c`` (1 … ``last.shape[0]`` − 1) had its last message at ``last[c]`` (−1: none): every id
    one of those channels, each channel's times non-decreasing from ``last[c]`` on. Per
    channel its first message's index, its message count and its last time go to ``first``,
    ``counts`` (zeros on entry) and ``final``; it stops at the first message that fails."""
    n_channels = last.shape[0]
    for i in range(channel_ids.shape[0]):
        channel = channel_ids[i]
        if channel < 1 or channel >= n_channels:
            return False
        time = log_times[i]
        if time < (last[channel] if counts[channel] == 0 else final[channel]):
            return False
        if counts[channel] == 0:
            first[channel] = i
        counts[channel] += 1
        final[channel] = time
    return True


@njit(cache=True, nogil=True)
def interleave_messages(
    first_channel: int,
    first_times: np.ndarray,
    first_data: np.ndarray,
    first_ends: np.ndarray,
    second_channel: int,
    second_rows: np.ndarray,
    second_times: np.ndarray,
    second_data: np.ndarray,
    second_ends: np.ndarray,
    channel_ids: np.ndarray,
    log_times: np.ndarray,
    data: np.ndarray,
    starts: np.ndarray,
    sizes: np.ndarray,
) -> bool:
    """Two channels' messages in one block, in file order: the N messages of the first
    (``first_channel``, log times ``first_times``, payloads back to back in ``first_data``,
    payload ``i`` ending at ``first_ends[i]``), each followed by the messages of the second
    whose row ``second_rows[j]`` (non-decreasing) is its index (``second_times``,
    ``second_data``, ``second_ends`` as the first's). Writes the N + K messages' channel ids,
    log times, starts and sizes (int64) and ``data`` (uint8): ``first_data`` then
    ``second_data``, whole (the second's starts shifted by ``first_data``'s length). False,
    nothing written, where a row lies outside 0 … N − 1 or the rows go back."""
    n, k = first_times.shape[0], second_rows.shape[0]
    for j in range(k):
        if second_rows[j] < 0 or second_rows[j] >= n or (j and second_rows[j] < second_rows[j - 1]):
            return False
    shift = first_data.shape[0]
    _copy(data, 0, first_data, 0, shift)
    _copy(data, shift, second_data, 0, second_data.shape[0])
    at = 0
    j = 0
    for i in range(n):
        channel_ids[at] = first_channel
        log_times[at] = first_times[i]
        starts[at] = first_ends[i - 1] if i else 0
        sizes[at] = first_ends[i] - starts[at]
        at += 1
        while j < k and second_rows[j] == i:
            channel_ids[at] = second_channel
            log_times[at] = second_times[j]
            start = second_ends[j - 1] if j else 0
            starts[at] = shift + start
            sizes[at] = second_ends[j] - start
            at += 1
            j += 1
    return True


@njit(cache=True, nogil=True)
def chunk_messages(
    channel_ids: np.ndarray,
    log_times: np.ndarray,
    data: np.ndarray,
    starts: np.ndarray,
    sizes: np.ndarray,
    first: int,
    stop: int,
    sequences: np.ndarray,
    out: np.ndarray,
    at: int,
    count: int,
    limit: int,
    entries: np.ndarray,
    k: int,
) -> tuple[int, int, int, int]:
    """The MCAP message records of messages ``first`` … into ``out`` from ``at`` on, until
    the chunk's byte count (``count`` before the first) exceeds ``limit`` or message
    ``stop - 1`` is written: each record its head (opcode, record length, channel id,
    sequence mod 2³², log time, publish time = log time; little-endian) and its ``sizes[i]``
    bytes of ``data`` from ``starts[i]``. A message's sequence is ``sequences[channel]``,
    which it then advances; its (channel, log time, offset in the chunk) goes to row ``k``,
    ``k + 1``, … of ``entries``. Returns (the next message, the position in ``out`` after the
    last record, the chunk's byte count, the next row of ``entries``); ``out`` and
    ``entries`` must hold what is written."""
    for i in range(first, stop):
        size = sizes[i]
        channel = channel_ids[i]
        time = log_times[i]
        out[at] = _MESSAGE
        _put(out, at + 1, MESSAGE_HEAD - 9 + size, 8)
        _put(out, at + 9, channel, 2)
        _put(out, at + 11, sequences[channel] & 0xFFFFFFFF, 4)
        sequences[channel] += 1
        _put(out, at + 15, time, 8)
        _put(out, at + 23, time, 8)
        at = _copy(out, at + MESSAGE_HEAD, data, starts[i], starts[i] + size)
        entries[k, 0] = channel
        entries[k, 1] = time
        entries[k, 2] = count
        k += 1
        count += MESSAGE_HEAD + size
        if count > limit:
            return i + 1, at, count, k
    return stop, at, count, k


@njit(cache=True, nogil=True)
def message_indexes(
    entries: np.ndarray, k: int, channels: np.ndarray, counts: np.ndarray, out: np.ndarray
) -> tuple[int, int, int, int]:
    """The MCAP message index records of a chunk's messages, rows ``0 … k - 1`` of
    ``entries`` (channel, log time, offset in the chunk; in file order), into ``out``: one
    record per channel, in the order of the channels' first message, each its (log time,
    offset) pairs in file order. The channels in that order go to ``channels``, their
    message counts to ``counts`` (zeros on entry). Returns (the number of channels, the
    records' byte length, the least and the greatest log time)."""
    n = 0
    start = entries[0, 1]
    end = start
    for i in range(k):
        channel = entries[i, 0]
        start = min(start, entries[i, 1])
        end = max(end, entries[i, 1])
        j = 0
        while j < n and channels[j] != channel:
            j += 1
        if j == n:
            channels[n] = channel
            n += 1
        counts[j] += 1
    at = 0
    for j in range(n):
        channel = channels[j]
        length = 16 * counts[j]
        out[at] = _MESSAGE_INDEX
        _put(out, at + 1, 2 + 4 + length, 8)
        _put(out, at + 9, channel, 2)
        _put(out, at + 11, length, 4)
        at += MESSAGE_INDEX_HEAD
        for i in range(k):
            if entries[i, 0] == channel:
                _put(out, at, entries[i, 1], 8)
                _put(out, at + 8, entries[i, 2], 8)
                at += 16
    return n, at, start, end


@njit(cache=True, nogil=True, error_model="numpy")  # x / 0 is ±inf or NaN, as numpy's
def scene_numbers(
    positions: np.ndarray,
    orientations: np.ndarray,
    tensions: np.ndarray,
    attachments: np.ndarray,
    offset: np.ndarray,
    box: np.ndarray,
    colours: np.ndarray,
    bounds: np.ndarray,
    numbers: np.ndarray,
    taut: np.ndarray,
    ok: np.ndarray,
) -> None:
    """The changing numbers of k scene messages (:func:`cablesim.recording.foxglove.
    scene_update`'s, with the same roundings in the same order) into ``numbers`` (k, 7 + 7m):
    the platform cube's centre p + R·offset (3) and orientation q ⊗ box (4, [x, y, z, w]),
    the cable end points R b_i + p (3m) and their colours (4m); whether each cable is taut
    (tension above the slack one) into ``taut`` (k, m).

    ``positions`` (k, 3) [m], ``orientations`` (k, 4) [w, x, y, z] (normalised here: a row
    whose norm is 0 gives NaN), ``tensions`` (k, m) [N]; ``attachments`` (m, 3), ``offset``
    (3,), ``box`` (4,) of the geometry; ``colours`` (3, 4): blue, red and grey; ``bounds``:
    the colour map's low and high tension and the slack tension [N]. ``ok[r]``: whether
    :func:`scene_update` takes row ``r`` as it is (finite coordinate sums, a non-zero
    quaternion; a sum that overflows is left to it).
    """
    m = attachments.shape[0]
    low, high, slack = bounds[0], bounds[1], bounds[2]
    span = high - low
    bw, bx, by, bz = box[0], box[1], box[2], box[3]
    big = np.finfo(np.float64).max
    for r in range(positions.shape[0]):
        px, py, pz = positions[r, 0], positions[r, 1], positions[r, 2]
        w, x, y, z = orientations[r, 0], orientations[r, 1], orientations[r, 2], orientations[r, 3]
        norm = math.sqrt(w * w + x * x + y * y + z * z)
        ok[r] = np.isfinite(px + py + pz) and np.isfinite(w + x + y + z) and norm != 0.0
        w, x, y, z = w / norm, x / norm, y / norm, z / norm
        r00 = 1 - 2 * (y * y + z * z)
        r01 = 2 * (x * y - w * z)
        r02 = 2 * (x * z + w * y)
        r10 = 2 * (x * y + w * z)
        r11 = 1 - 2 * (x * x + z * z)
        r12 = 2 * (y * z - w * x)
        r20 = 2 * (x * z - w * y)
        r21 = 2 * (y * z + w * x)
        r22 = 1 - 2 * (x * x + y * y)
        o0, o1, o2 = offset[0], offset[1], offset[2]
        numbers[r, 0] = px + (o0 * r00 + o1 * r01 + o2 * r02)
        numbers[r, 1] = py + (o0 * r10 + o1 * r11 + o2 * r12)
        numbers[r, 2] = pz + (o0 * r20 + o1 * r21 + o2 * r22)
        numbers[r, 3] = w * bx + bw * x + (y * bz - z * by)
        numbers[r, 4] = w * by + bw * y + (z * bx - x * bz)
        numbers[r, 5] = w * bz + bw * z + (x * by - y * bx)
        numbers[r, 6] = w * bw - (x * bx + y * by + z * bz)
        for i in range(m):
            a0, a1, a2 = attachments[i, 0], attachments[i, 1], attachments[i, 2]
            numbers[r, 7 + 3 * i] = (a0 * r00 + a1 * r01 + a2 * r02) + px
            numbers[r, 8 + 3 * i] = (a0 * r10 + a1 * r11 + a2 * r12) + py
            numbers[r, 9 + 3 * i] = (a0 * r20 + a1 * r21 + a2 * r22) + pz
            t = tensions[r, i]
            at = 7 + 3 * m + 4 * i
            if t > slack:  # NaN is slack
                u = ((big if t == np.inf else t) - low) / span
                u = 0.0 if u < 0.0 else 1.0 if u > 1.0 else u  # np.clip: NaN passes
                v = 1.0 - u
                for c in range(4):
                    numbers[r, at + c] = v * colours[0, c] + u * colours[1, c]
                taut[r, i] = True
            else:
                for c in range(4):
                    numbers[r, at + c] = colours[2, c]
                taut[r, i] = False


@njit(cache=True, nogil=True)
def _decimal(out: np.ndarray, at: int, value: int) -> int:
    """The decimal digits of ``value`` (≥ 0) at ``out[at]``; returns the position after them."""
    digits = 1
    rest = value // 10
    while rest > 0:
        digits += 1
        rest //= 10
    for j in range(digits - 1, -1, -1):
        out[at + j] = 48 + value % 10
        value //= 10
    return at + digits


#: 10**k, k = 0 … 9: exact doubles
_POW10 = np.array([10.0**k for k in range(10)])
#: how far [in units of the last digit] the scaled value must lie from a rounding tie or a
#: digit count's bound for :func:`g6_texts` to round it as the exact value rounds: the scaled
#: value (below 10⁶ < 2²⁰) is one product of doubles, within half an ulp (≤ 2⁻³⁴ < 6e-11) of
#: the exact one; 1e-9 leaves room for that sixteen times over
_G6_MARGIN = 1e-9
#: the longest '%.6g' text of fixed notation: sign, "0.000" and six digits
_G6_WIDTH = 12


@njit(cache=True, nogil=True)
def g6_texts(values: np.ndarray, out: np.ndarray) -> int:
    """``b",".join(b"%.6g" % v for v in values)`` into ``out`` (at least
    (:data:`_G6_WIDTH` + 1) bytes per value); returns its length, or −1 (``out`` then holds
    nothing of use) where a value is not finite, takes the exponent form (a decimal exponent
    below −4, or above 5 after the rounding to six digits) or lies within :data:`_G6_MARGIN`
    of a rounding tie or of a digit count's bound below 1: the caller formats those with
    Python's '%' (correctly rounded, half to even). Elsewhere the six digits are the exact
    value's, rounded: d = |v|·10^(5−e), for the e with 10⁵ ≤ d < 10⁶, is one product by an
    exact power of ten (e by exact comparisons with 10^e from 1 on, by d below), then '%g''s
    fixed notation without trailing zeros."""
    at = 0
    for i in range(values.shape[0]):
        if i:
            out[at] = _COMMA
            at += 1
        x = values[i]
        if not math.isfinite(x):
            return -1
        if x < 0.0 or (x == 0.0 and math.copysign(1.0, x) < 0.0):
            out[at] = 45  # "-"
            at += 1
            x = -x
        if x == 0.0:
            out[at] = 48
            at += 1
            continue
        if x >= 1e6:
            return -1
        if x >= 1.0:
            e = 5
            while x < _POW10[e]:  # stops at 10**0 = 1
                e -= 1
            d = x * _POW10[5 - e]
        else:
            e = -1
            d = x * _POW10[6]
            while True:
                if abs(d - 1e5) < _G6_MARGIN:
                    return -1
                if d > 1e5:
                    break
                e -= 1
                if e < -4:
                    return -1
                d = x * _POW10[5 - e]
        whole = math.floor(d)
        fraction = d - whole  # exact: d and its floor are within a factor of 2
        if abs(fraction - 0.5) < _G6_MARGIN:
            return -1
        digits = int(whole) + (1 if fraction > 0.5 else 0)
        if digits >= 1_000_000:  # rounded up to the next power of ten
            digits //= 10
            e += 1
            if e > 5:
                return -1
        # '%g': e + 1 digits before the point (e ≥ 0), or "0." and −e − 1 zeros; the digits
        # after the point without trailing zeros, and no point without digits after it
        kept = 6
        while kept > max(e + 1, 1) and digits % 10 == 0:
            digits //= 10
            kept -= 1
        if e < 0:
            out[at] = 48
            out[at + 1] = 46  # "."
            at += 2
            for _ in range(-e - 1):
                out[at] = 48
                at += 1
            at = _decimal(out, at, digits)
        elif kept == e + 1:
            at = _decimal(out, at, digits)
        else:
            end = _decimal(out, at + 1, digits)  # then the integer digits one place back
            for j in range(e + 1):
                out[at + j] = out[at + 1 + j]
            out[at + e + 1] = 46  # "."
            at = end
    return at


_STAMP_NSEC = np.frombuffer(b'{"nsec":', dtype=np.uint8)
_STAMP_SEC = np.frombuffer(b',"sec":', dtype=np.uint8)
_QUOTE = 34  # '"'


@njit(cache=True, nogil=True)
def scene_payloads(
    pieces: np.ndarray,
    piece_ends: np.ndarray,
    slots: np.ndarray,
    n_numbers: int,
    numbers: np.ndarray,
    ns: np.ndarray,
    taut: np.ndarray,
    flags: np.ndarray,
    flag_ends: np.ndarray,
    tensions: np.ndarray,
    out: np.ndarray,
    ends: np.ndarray,
) -> None:
    """The JSON of k scene messages into ``out``, message ``r`` ending at ``ends[r]``: the
    template's fixed text, piece ``s`` of ``pieces`` (``piece_ends`` as in :func:`json_rows`)
    before slot ``s``, which holds value ``slots[s]`` of the message — 0: its timestamp
    object (``ns[r]`` [ns] as sec and nsec), 1 … ``n_numbers``: its numbers in order, the
    text orjson wrote for them (``numbers``: ``[[...],[...]]`` of the k rows), then per cable
    its thickness and slack texts (pieces 0, 2 of ``flags`` when ``taut[r, cable]``, else
    1, 3), then per cable its tension text in quotes (``tensions``: the k·m texts,
    comma-separated) — and the last piece after the last slot."""
    m = taut.shape[1]
    flag_first = 1 + n_numbers
    tension_first = flag_first + 2 * m
    starts = np.empty(n_numbers + 1, dtype=np.int64)  # number j: starts[j] … starts[j+1] - 1
    at = 0
    p = 2  # after "[["
    q = 0  # in tensions
    tension_starts = np.empty(m + 1, dtype=np.int64)
    n_slots = slots.shape[0]
    for r in range(ns.shape[0]):
        starts[0] = p
        for j in range(n_numbers):
            while numbers[p] != _COMMA and numbers[p] != _CLOSE:
                p += 1
            p += 1
            starts[j + 1] = p
        p += 2  # "],[" : after "],", the next row's "[" (or past the end)
        tension_starts[0] = q
        for i in range(m):
            while q < tensions.shape[0] and tensions[q] != _COMMA:
                q += 1
            q += 1
            tension_starts[i + 1] = q
        for s in range(n_slots):
            at = _copy_piece(out, at, pieces, piece_ends, s)
            v = slots[s]
            if v == 0:
                sec = ns[r] // 1_000_000_000
                at = _copy(out, at, _STAMP_NSEC, 0, _STAMP_NSEC.shape[0])
                at = _decimal(out, at, ns[r] - sec * 1_000_000_000)
                at = _copy(out, at, _STAMP_SEC, 0, _STAMP_SEC.shape[0])
                at = _decimal(out, at, sec)
                out[at] = 125  # "}"
                at += 1
            elif v < flag_first:
                at = _copy(out, at, numbers, starts[v - 1], starts[v] - 1)
            elif v < tension_first:
                i = (v - flag_first) // 2
                kind = 2 * ((v - flag_first) % 2) + (0 if taut[r, i] else 1)
                at = _copy_piece(out, at, flags, flag_ends, kind)
            else:
                i = v - tension_first
                out[at] = _QUOTE
                at = _copy(out, at + 1, tensions, tension_starts[i], tension_starts[i + 1] - 1)
                out[at] = _QUOTE
                at += 1
        at = _copy_piece(out, at, pieces, piece_ends, n_slots)
        ends[r] = at


def compile_writer_kernels() -> None:
    """Compile (or load from the cache) this module's kernels for the argument types the log
    writer passes them, by polling two scene messages and writing a two-record block in each
    encoding to the null device:
    what ``cablesim warmup`` does so that a run's first block does not wait for them."""
    import os

    from cablesim.recording.foxglove import SceneGeometry, SceneTopic
    from cablesim.recording.json_rows import JsonRowEncoder
    from cablesim.recording.mcap_writer import McapWriter
    from cablesim.recording.packed import MessageBlock
    from cablesim.recording.protobuf import RecordEncoder

    columns = [("t", 0, 1), ("position", 1, 4)]
    rows = np.zeros((2, 4))
    codes = np.zeros(2, dtype=np.int64)
    names = ("optimal",)
    blocks = [
        JsonRowEncoder(columns).encode(rows, codes, names),
        RecordEncoder(columns).packed(rows, codes, names),
    ]
    geometry = SceneGeometry.from_anchors(np.eye(3), np.zeros((3, 3)), [0.1, 0.1, 0.1])
    SceneTopic(geometry, (0.0, 1.0)).poll_block(
        np.arange(2), np.arange(2) * 1e-9, np.zeros((2, 3)), np.eye(4)[[0, 0]], np.ones((2, 3))
    )
    writer = McapWriter(os.open(os.devnull, os.O_WRONLY), 1 << 20, "cablesim")
    writer.add_channel("/warmup", "json", 0)
    for data, ends in blocks:
        block = MessageBlock.of_channel(1, np.arange(2), data, ends)
        MessageBlock.interleaved(
            1, np.arange(2), data, ends, 1, np.arange(1), np.arange(1), data, ends[:1]
        )
        block.channels(np.full(2, -1, dtype=np.int64))
        writer.add_packed(block.channel_ids, block.log_times, block.data, block.starts, block.sizes)
    writer.finish()
