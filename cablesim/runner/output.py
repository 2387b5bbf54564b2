"""Where a run writes: the log's path inside the output folder, recognising an earlier cablesim
log it may replace, and checking that the folder can be written before anything runs."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from cablesim.exceptions import CablesimError
from cablesim.scenario import Scenario

__all__ = ["MCAP_MAGIC", "OutputNotWritable", "check_writable", "is_cablesim_log", "output_path"]


class OutputNotWritable(CablesimError):
    """The output directory cannot be created or written (checked before the run starts)."""


#: the first bytes of every MCAP file (the format's magic)
MCAP_MAGIC = b"\x89MCAP0\r\n"
#: the MCAP header's library string of a log cablesim wrote starts with this
_LOG_LIBRARY_PREFIX = "cablesim"
#: bytes read to recognise a log (magic, header opcode and length, profile and library strings)
_LOG_PROBE_BYTES = 512


def output_path(scenario: Scenario, out_dir: str | os.PathLike[str]) -> Path:
    """The MCAP file of ``scenario``: ``[recording] path`` (relative to ``out_dir``) or
    ``out_dir/<scenario stem>.mcap``.

    Raises:
        OutputNotWritable: ``[recording] path`` leaves ``out_dir`` (absolute, ``~`` or ``..``;
            validation reports it at its line first, this guards scenarios built another way).
    """
    out = Path(out_dir)
    custom = scenario.file.recording.path
    if custom is None:
        return out / f"{scenario.name}.mcap"
    p = out / custom
    inside = os.path.normpath(p)
    base = os.path.normpath(out)
    if (
        Path(custom).is_absolute()
        or custom.startswith("~")
        or ".." in Path(custom).parts
        or os.path.commonpath([base, inside]) != base
    ):
        raise OutputNotWritable(
            f"recording.path {custom!r} is outside the output folder {out}; give a path inside it"
        )
    return p


def is_cablesim_log(path: str | os.PathLike[str]) -> bool:
    """Whether ``path`` is an MCAP file written by cablesim (also one cut short by a killed run):
    the MCAP magic followed by a header whose library string names cablesim."""
    import struct

    try:
        with open(path, "rb") as f:
            head = f.read(_LOG_PROBE_BYTES)
    except OSError:
        return False
    n = len(MCAP_MAGIC)
    if not head.startswith(MCAP_MAGIC) or head[n : n + 1] != b"\x01":
        return False
    try:
        at = n + 1 + 8  # opcode, record length
        (profile_len,) = struct.unpack_from("<I", head, at)
        at += 4 + profile_len
        (library_len,) = struct.unpack_from("<I", head, at)
        library = head[at + 4 : at + 4 + library_len].decode("utf-8")
    except (struct.error, UnicodeDecodeError):
        return False
    return library.startswith(_LOG_LIBRARY_PREFIX)


def check_writable(path: Path) -> bool:
    """Create ``path``'s folder if needed and check that a file can be written there.

    An existing file at ``path`` is replaced only if it is a cablesim log
    (:func:`is_cablesim_log`): any other file is left alone.

    Returns:
        whether ``path`` holds the log of an earlier run, which the run will replace.

    Raises:
        OutputNotWritable: naming the folder or file and the reason.
    """
    folder = path.parent
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise OutputNotWritable(
            f"cannot create the output directory {folder}: {err.strerror or err}"
        ) from None
    if path.is_dir():
        raise OutputNotWritable(f"cannot write {path}: it is a directory")
    replaces = path.exists() or path.is_symlink()
    if replaces and (path.is_symlink() or not is_cablesim_log(path)):
        raise OutputNotWritable(
            f"refusing to overwrite {path}: it exists and is not a cablesim log; move it away "
            "or choose another recording.path or --out folder"
        )
    try:
        with tempfile.NamedTemporaryFile(dir=folder, prefix=".cablesim-write-check-"):
            pass
    except OSError as err:
        raise OutputNotWritable(
            f"the output directory {folder} is not writable: {err.strerror or err}"
        ) from None
    return replaces


def _check_video(target: Path) -> None:
    """The live video's file may replace only an earlier video (before anything runs).

    Raises:
        OutputNotWritable: another file is there.
    """
    from cablesim.rendering.encoder import check_video_target

    try:
        check_video_target(target)
    except FileExistsError as err:
        raise OutputNotWritable(f"{target}: {err.strerror}") from None
