"""numba cache locators for the compiled loop: one source stamp for all kernel sources.

numba stamps a cached function with the hash of the file that defines it. The loop kernel
inlines the controllers, the trajectory, the step hooks and the tension solver from other files
(and constants from :mod:`cablesim.control`), so a change in any of them must invalidate every
cached kernel: the stamp here hashes all of those sources together.
"""

from __future__ import annotations

import functools
import hashlib
from pathlib import Path
from typing import Any

from numba.core import caching

__all__ = ["register_cache_locators", "source_stamp"]

_PACKAGE = Path(__file__).resolve().parent
# sources whose code or constants the kernels compile in
_SOURCES = (_PACKAGE, _PACKAGE.parent / "control")
# modules of this package that hold no kernel code and no constant a kernel reads (the Python
# side of the loop): changing them must not throw the compiled kernels away
_NOT_KERNELS = {"__init__.py", "_cache.py", "program.py"}


@functools.lru_cache(maxsize=1)
def source_stamp() -> str:
    """SHA-256 over the kernel sources (the ``.py`` files of this package but the ones in
    ``_NOT_KERNELS``, and every one of :mod:`cablesim.control`), computed once per process."""
    digest = hashlib.sha256()
    for folder in _SOURCES:
        for path in sorted(folder.glob("*.py")):
            if folder == _PACKAGE and path.name in _NOT_KERNELS:
                continue
            digest.update(path.name.encode())
            digest.update(path.read_bytes())
    return digest.hexdigest()


def _ours(py_file: str) -> bool:
    try:
        return Path(py_file).resolve().parent == _PACKAGE
    except OSError:
        return False


class _Stamped:
    """Applies to this package's sources only, stamped by :func:`source_stamp`."""

    def get_source_stamp(self) -> Any:
        return source_stamp()

    @classmethod
    def from_function(cls, py_func: Any, py_file: str) -> Any:
        if not _ours(py_file):
            return None
        return super().from_function(py_func, py_file)  # type: ignore[misc]


class _InTree(_Stamped, caching.InTreeCacheLocator):
    """``__pycache__`` beside the sources."""


class _UserWide(_Stamped, caching.UserWideCacheLocator):
    """numba's per-user cache folder (an installed package's folder is not writable)."""


def register_cache_locators() -> None:
    """Put the locators first in numba's list (idempotent). A user-set ``NUMBA_CACHE_DIR``
    still wins, with numba's own per-file stamps."""
    classes = caching.CacheImpl._locator_classes
    for locator in (_UserWide, _InTree):
        if locator not in classes:
            classes.insert(1, locator)
