"""Writing frames: H.264 MP4 through PyAV (libx264, yuv420p) and single PNG stills.

PyAV's wheels bundle FFmpeg with libx264, so no system ffmpeg is needed. The PNG writer is a few
lines of ``zlib``: stills need no imaging library.
"""

from __future__ import annotations

import os
import struct
import zlib
from fractions import Fraction
from pathlib import Path
from types import TracebackType
from typing import Any

import numpy as np

from cablesim.rendering.backend import RenderError

__all__ = [
    "DEFAULT_CRF",
    "DEFAULT_PRESET",
    "Mp4Writer",
    "check_video_target",
    "frame_rate",
    "is_mp4",
    "write_png",
]

#: x264 constant rate factor: 23 is x264's default, visually clean for these flat-shaded scenes
DEFAULT_CRF = 23
#: x264 speed preset: "veryfast" keeps encoding at a few ms per 640×480 frame on one CPU core
DEFAULT_PRESET = "veryfast"
#: largest denominator of the frame rate as a fraction (29.97 → 2997/100)
_MAX_RATE_DENOMINATOR = 1001


def frame_rate(fps: float) -> Fraction:
    """``fps`` [frames/s] as the fraction the container stores."""
    if not fps > 0:
        raise ValueError(f"fps must be > 0, got {fps}")
    return Fraction(fps).limit_denominator(_MAX_RATE_DENOMINATOR)


#: where the ISO base media file format (MP4) writes its first box type: bytes 4-8 are "ftyp"
_MP4_BRAND = (4, b"ftyp")


def is_mp4(path: str | os.PathLike[str]) -> bool:
    """Whether ``path`` is an MP4 file (its first box is ``ftyp``)."""
    offset, brand = _MP4_BRAND
    try:
        with open(path, "rb") as f:
            head = f.read(offset + len(brand))
    except OSError:
        return False
    return head[offset:] == brand


def check_video_target(path: str | os.PathLike[str]) -> None:
    """Refuse to replace ``path`` unless it is an MP4 video (or absent): a video's name derived
    from a log's or typed after ``-o`` must not destroy another file.

    Raises:
        FileExistsError: the file exists and is not an MP4 (``filename`` is ``path``).
    """
    p = Path(path)
    if (p.exists() or p.is_symlink()) and (p.is_symlink() or p.is_dir() or not is_mp4(p)):
        raise FileExistsError(
            17, "refusing to overwrite it: it exists and is not an MP4 video", str(path)
        )


class Mp4Writer:
    """An H.264 MP4 file, one RGB frame at a time.

    Args:
        path: the .mp4 file to create (an MP4 there is replaced, any other file refused; the
            folder must exist).
        width, height: frame size [px]; both even (yuv420p halves the chroma planes).
        fps: frames per second of the video.
        crf: x264 constant rate factor (0 lossless … 51 worst).
        preset: x264 speed preset (``"ultrafast"`` … ``"veryslow"``).

    Raises:
        ValueError: odd size or bad fps.
        RenderError: PyAV is missing or the file cannot be opened.
        FileExistsError: a file that is not an MP4 is at ``path``.
    """

    def __init__(
        self,
        path: str | os.PathLike[str],
        width: int,
        height: int,
        fps: float,
        *,
        crf: int = DEFAULT_CRF,
        preset: str = DEFAULT_PRESET,
    ) -> None:
        if width % 2 or height % 2:
            raise ValueError(f"H.264 yuv420p needs an even frame size, got {width}×{height}")
        try:
            import av
        except ImportError as err:
            raise RenderError(f"video needs PyAV: pip install av ({err})") from err
        check_video_target(path)
        self.path = Path(path)
        self.width, self.height = int(width), int(height)
        self.rate = frame_rate(fps)
        self.frames = 0
        try:
            self._container: Any = av.open(str(self.path), mode="w")
        except (OSError, av.FFmpegError) as err:
            raise RenderError(f"{self.path}: cannot create the video ({err})") from err
        stream: Any = self._container.add_stream("libx264", rate=self.rate)
        stream.width, stream.height = self.width, self.height
        stream.pix_fmt = "yuv420p"
        stream.options = {"crf": str(int(crf)), "preset": preset}
        self._stream = stream
        self._av = av

    def write(self, rgb: np.ndarray) -> None:
        """Append one frame: uint8 RGB, shape (height, width, 3), top row first."""
        if rgb.shape != (self.height, self.width, 3):
            raise ValueError(f"frame shape {rgb.shape}, expected {(self.height, self.width, 3)}")
        frame = self._av.VideoFrame.from_ndarray(np.ascontiguousarray(rgb), format="rgb24")
        # pts counts frames: the codec's time base is 1/rate
        frame.pts = self.frames
        for packet in self._stream.encode(frame):
            self._container.mux(packet)
        self.frames += 1

    def close(self) -> None:
        """Flush the encoder and finish the file (idempotent)."""
        if self._container is None:
            return
        try:
            for packet in self._stream.encode(None):
                self._container.mux(packet)
        finally:
            self._container.close()
            self._container = None

    def __enter__(self) -> Mp4Writer:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()


def write_png(path: str | os.PathLike[str], rgb: np.ndarray) -> Path:
    """Write an RGB image (uint8, shape (height, width, 3), top row first) as a PNG file."""
    image = np.ascontiguousarray(rgb, dtype=np.uint8)
    if image.ndim != 3 or image.shape[2] != 3:
        raise ValueError(f"expected an RGB image of shape (h, w, 3), got {image.shape}")
    height, width = image.shape[:2]

    def chunk(kind: bytes, body: bytes) -> bytes:
        crc = struct.pack(">I", zlib.crc32(kind + body))
        return struct.pack(">I", len(body)) + kind + body + crc

    # each scanline starts with filter type 0 (none)
    raw = np.concatenate([np.zeros((height, 1), np.uint8), image.reshape(height, -1)], axis=1)
    header = struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0)  # 8-bit RGB
    out = Path(path)
    out.write_bytes(
        b"\x89PNG\r\n\x1a\n"
        + chunk(b"IHDR", header)
        + chunk(b"IDAT", zlib.compress(raw.tobytes(), 6))
        + chunk(b"IEND", b"")
    )
    return out
