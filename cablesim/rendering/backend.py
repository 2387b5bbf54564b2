"""Headless OpenGL for MuJoCo: choosing EGL or OSMesa and creating an offscreen context.

MuJoCo's Python bindings read ``MUJOCO_GL`` when ``mujoco`` is first imported, and PyOpenGL binds
one platform (``PYOPENGL_PLATFORM``) per process. :func:`configure_gl` therefore decides before
either is imported: it probes EGL through ``ctypes`` (no PyOpenGL involved), falls back to OSMesa
(software) when EGL cannot open a device, and sets both variables. :func:`create_context` then
makes the context of the chosen backend directly (``mujoco.egl`` / ``mujoco.osmesa``), so rendering
works even when ``mujoco`` itself was imported earlier without ``MUJOCO_GL``.

This module imports neither MuJoCo nor numpy: the command line can call :func:`configure_gl`
first thing.
"""

from __future__ import annotations

import ctypes
import ctypes.util
import os
import sys
import warnings
from functools import lru_cache
from typing import Any

from cablesim.exceptions import CablesimError

__all__ = [
    "BACKENDS",
    "EGL_FIX",
    "OSMESA_FIX",
    "RenderError",
    "configure_gl",
    "create_context",
    "egl_problem",
    "osmesa_problem",
]

#: headless backends, in order of preference
BACKENDS = ("egl", "osmesa")

#: what to install when EGL is missing (Mesa's EGL renders on the CPU when there is no GPU)
EGL_FIX = "apt-get install libegl1 libgl1-mesa-dri (or the GPU vendor's EGL driver)"
#: what to install for the software fallback
OSMESA_FIX = "apt-get install libosmesa6"

# EGL constants (EGL/egl.h, EGL/eglext.h)
_EGL_PLATFORM_DEVICE_EXT = 0x313F
_EGL_TRUE = 1

_chosen: str | None = None
_fallback_reported = False


class RenderError(CablesimError):
    """No headless OpenGL context could be created, or a frame could not be rendered/encoded.

    The message says what failed and what to install.
    """


@lru_cache(maxsize=1)
def egl_problem() -> str | None:
    """Why EGL cannot render headless here, or ``None`` if a device display initialises.

    Mirrors ``mujoco.egl``: enumerate devices with ``eglQueryDevicesEXT`` and initialise a
    display on the first one that works (``EGL_EXT_platform_device``). Only ``ctypes`` is used,
    so probing binds no PyOpenGL platform. The answer is cached for the process.
    """
    name = ctypes.util.find_library("EGL") or "libEGL.so.1"
    try:
        lib = ctypes.CDLL(name)
    except OSError as err:
        return f"libEGL not found ({err})"
    get_proc = lib.eglGetProcAddress
    get_proc.restype = ctypes.c_void_p
    get_proc.argtypes = [ctypes.c_char_p]
    query_ptr = get_proc(b"eglQueryDevicesEXT")
    display_ptr = get_proc(b"eglGetPlatformDisplayEXT")
    if not query_ptr or not display_ptr:
        return "the EGL library lacks EGL_EXT_device_enumeration / EGL_EXT_platform_device"
    query = ctypes.CFUNCTYPE(
        ctypes.c_uint, ctypes.c_int, ctypes.POINTER(ctypes.c_void_p), ctypes.POINTER(ctypes.c_int)
    )(query_ptr)
    get_display = ctypes.CFUNCTYPE(
        ctypes.c_void_p, ctypes.c_uint, ctypes.c_void_p, ctypes.c_void_p
    )(display_ptr)
    devices = (ctypes.c_void_p * 16)()
    count = ctypes.c_int(0)
    if query(16, devices, ctypes.byref(count)) != _EGL_TRUE or count.value < 1:
        return "EGL reports no device (no EGL vendor driver is installed or visible)"
    initialize = lib.eglInitialize
    initialize.restype = ctypes.c_uint
    initialize.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_void_p]
    terminate = lib.eglTerminate
    terminate.restype = ctypes.c_uint
    terminate.argtypes = [ctypes.c_void_p]
    for k in range(count.value):
        display = get_display(_EGL_PLATFORM_DEVICE_EXT, devices[k], None)
        if display and initialize(display, None, None) == _EGL_TRUE:
            terminate(display)
            return None
    return f"none of the {count.value} EGL device(s) could be initialised"


@lru_cache(maxsize=1)
def osmesa_problem() -> str | None:
    """Why OSMesa cannot render here, or ``None`` if its library loads."""
    name = ctypes.util.find_library("OSMesa") or "libOSMesa.so.8"
    try:
        ctypes.CDLL(name)
    except OSError as err:
        return f"libOSMesa not found ({err})"
    return None


def _pyopengl_platform() -> str | None:
    value = os.environ.get("PYOPENGL_PLATFORM")
    return value.lower().strip() if value else None


def configure_gl() -> str:
    """Choose the headless backend (``"egl"`` or ``"osmesa"``) and export it; call it before
    ``mujoco`` is imported when possible.

    An explicit ``MUJOCO_GL=egl|osmesa`` is kept when it works. Otherwise EGL is preferred and
    OSMesa used when EGL cannot open a device (with a warning saying what to install). When
    neither works the preferred name is still returned and :func:`create_context` raises
    :class:`RenderError` with the fix. Sets ``MUJOCO_GL`` and ``PYOPENGL_PLATFORM`` if unset.
    """
    global _chosen
    if _chosen is not None:
        return _chosen
    requested = (os.environ.get("MUJOCO_GL") or "").lower().strip()
    bound = _pyopengl_platform()
    if bound in BACKENDS:
        # PyOpenGL is (or will be) bound to this platform for the whole process
        _chosen = bound
    elif requested == "osmesa" and osmesa_problem() is None:
        _chosen = "osmesa"
    elif egl_problem() is None:
        _chosen = "egl"
    elif osmesa_problem() is None:
        _chosen = "osmesa"
    else:
        _chosen = requested if requested in BACKENDS else "egl"
    if "MUJOCO_GL" not in os.environ or requested not in BACKENDS:
        os.environ["MUJOCO_GL"] = _chosen
    os.environ.setdefault("PYOPENGL_PLATFORM", _chosen)
    return _chosen


def _report_fallback(egl_reason: str) -> None:
    global _fallback_reported
    if _fallback_reported:
        return
    _fallback_reported = True
    warnings.warn(
        f"EGL is unavailable ({egl_reason}); rendering with OSMesa (software, slower). "
        f"For EGL: {EGL_FIX}.",
        RuntimeWarning,
        stacklevel=3,
    )


def create_context(max_width: int, max_height: int) -> tuple[Any, str]:
    """A current headless OpenGL context and the name of its backend.

    Returns:
        (context, backend): a ``mujoco.egl.GLContext`` or ``mujoco.osmesa.GLContext`` made
        current in the calling thread, and ``"egl"`` or ``"osmesa"``.

    Raises:
        RenderError: neither EGL nor OSMesa works; the message names what to install.
    """
    backend = configure_gl()
    problems: dict[str, str] = {}
    bound = _pyopengl_platform()
    order = [backend] + [b for b in BACKENDS if b != backend]
    for name in order:
        if bound is not None and bound != name:
            problems[name] = f"PyOpenGL is bound to {bound!r} in this process"
            continue
        probe = egl_problem() if name == "egl" else osmesa_problem()
        if probe is not None:
            problems[name] = probe
            continue
        try:
            if name == "egl":
                from mujoco.egl import GLContext
            else:
                from mujoco.osmesa import GLContext
            context = GLContext(max_width, max_height)
            context.make_current()
        except Exception as err:  # PyOpenGL raises ImportError, RuntimeError, GLError, ...
            problems[name] = f"{type(err).__name__}: {err}"
            bound = _pyopengl_platform()
            continue
        if name == "osmesa" and "egl" in problems:
            _report_fallback(problems["egl"])
        return context, name
    lines = "; ".join(f"{name}: {why}" for name, why in problems.items())
    hint = ""
    if "mujoco" in sys.modules and bound is not None:
        hint = " (set MUJOCO_GL=egl or osmesa before Python starts to pick the backend)"
    raise RenderError(
        f"no headless OpenGL backend works ({lines}). Install EGL: {EGL_FIX}; or the "
        f"software fallback: {OSMESA_FIX}{hint}."
    )
