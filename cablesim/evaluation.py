"""Which of a numba kernel and its numpy reference evaluates a run's blocks of records or poses.

The run diagnostics (:mod:`cablesim.diagnostics`), the settling metrics
(:mod:`cablesim.settling`), the pre-flight check's interference test
(:mod:`cablesim.checks.preflight`), the cable-space PD's torque law
(:mod:`cablesim.control.cable_space_pd`) and the log's scene messages
(:mod:`cablesim.recording.foxglove`) each have a numba kernel and a numpy evaluation that gives
the same results. :class:`KernelChoice` is the one place that decides between them, by the
:data:`EVALUATION_METHODS`, and calls the one chosen (:meth:`KernelChoice.call`):

- ``"numba"``: the kernel (``RuntimeError`` without numba);
- ``"numpy"``: the numpy reference;
- ``"auto"``: the kernel where numba imports (compiled on its first call if numba's cache does
  not hold it);
- ``"cached"``: looked at once, at the first block: the kernel where its machine code for that
  block's argument types is compiled in this process or in numba's disk cache
  (:func:`cablesim.compiled._cache.kernel_cached`), else numpy for the rest of the run. A run
  that must not wait seconds for a compile (the Python loop of a first run, which compiles its
  kernels in the background for the next one) takes this.

numba is imported on first use (a sweep's worker imports the callers before it sets its thread
environment).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

__all__ = ["EVALUATION_METHODS", "KernelChoice"]

#: how a block is evaluated: by the block's numba kernel ("numba"), by the numpy reference
#: ("numpy"), by the kernel where numba imports ("auto"), or by the kernel only where its machine
#: code is already in numba's cache at the first block ("cached")
EVALUATION_METHODS = ("auto", "numba", "numpy", "cached")


class KernelChoice:
    """The decision between a kernel and the numpy evaluation for one run (see the module
    docstring).

    Args:
        method: one of :data:`EVALUATION_METHODS`.
        load: returns the kernel (a numba dispatcher), or ``None`` where numba does not import;
            called once, on the first use of :attr:`kernel` (never for ``"numpy"``).
        what: what the kernel evaluates, for the error without numba ("the settling kernel").

    Raises:
        ValueError: an unknown ``method``.
    """

    def __init__(self, method: str, load: Callable[[], Any], what: str = "the kernel") -> None:
        if method not in EVALUATION_METHODS:
            raise ValueError(f"method must be one of {EVALUATION_METHODS}, got {method!r}")
        self.method = method
        self._load: Callable[[], Any] | None = None if method == "numpy" else load
        self._what = what
        self._kernel: Any = None
        self._look = method == "cached"  # the cache not looked at yet
        self.fell_back = False
        """``"cached"`` found the kernel's machine code missing: numpy for the run"""

    @property
    def kernel(self) -> Any:
        """The kernel as far as known: ``None`` for ``"numpy"``, without numba, and after
        ``"cached"`` found it missing (loaded on first use; ``"numba"`` without numba:
        ``RuntimeError``)."""
        if self._load is not None:
            load, self._load = self._load, None
            self._kernel = load()
            if self._kernel is None and self.method == "numba":
                raise RuntimeError(f"numba is not available for {self._what}")
        return self._kernel

    def use_kernel(self, *arguments: Any) -> bool:
        """Whether the block about to be evaluated goes to the kernel (called before every
        block; ``arguments``: the kernel's arguments for it, whose types ``"cached"`` looks up
        in the cache at the first block; only then are they read)."""
        kernel = self.kernel
        if kernel is None:
            return False
        if self._look:
            from cablesim.compiled._cache import kernel_cached

            self._look = False
            if not kernel_cached(kernel, *arguments):
                self._kernel, self.fell_back = None, True
                return False
        return True

    def call(self, *arguments: Any, otherwise: Callable[..., Any]) -> Any:
        """Evaluate one block: the kernel with ``arguments`` where :meth:`use_kernel` takes it
        for them, else ``otherwise(*arguments)`` (the numpy evaluation, which takes the kernel's
        arguments and fills its outputs). Returns what the one called returns (the kernels
        return nothing: their results are in the output arrays among ``arguments``)."""
        if self.use_kernel(*arguments):
            return self._kernel(*arguments)
        return otherwise(*arguments)

    def compile_on_use(self) -> None:
        """From here on as ``"auto"``: the kernel, compiled on its next call where numba's cache
        does not hold it (``cablesim warmup`` compiles a controller's kernels so)."""
        if self.method == "cached" and not self.fell_back:
            self.method, self._look = "auto", False

    @property
    def inner_method(self) -> str:
        """The method for kernels that the numpy evaluation calls in turn: ``"numpy"`` after a
        ``"cached"`` fall-back (they would compile too), else ``"auto"``."""
        return "numpy" if self.fell_back else "auto"
