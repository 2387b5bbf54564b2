"""What the local sweep pool's fork server loads before it forks the workers
(:func:`cablesim.sweep.pool.worker_context`): cablesim's modules with MuJoCo, numba, scipy and
the solvers, and numba's typing and target contexts (their registries, which a process otherwise
builds before its first kernel: ~0.25 s of CPU per worker). Imports and registries only: no
model, no thread, nothing that is unsafe to fork. Importing this module has those effects and
nothing else; only the fork server imports it.

The server ends without the interpreter's teardown (``os._exit`` as its last exit handler): with
these modules loaded that teardown costs ~0.3 s of CPU, and the sweep's caller waits for it when
it reads the sweep's output to its end (the server holds the caller's stdout and stderr open).
The server has nothing to flush or save; the workers it forks end with ``os._exit`` anyway.
"""

from __future__ import annotations

import atexit
import os
import sys

import scipy.spatial  # noqa: F401  (the cases' interference model: its convex hulls)
from numba.core.registry import cpu_target

import cablesim.compiled.loop
import cablesim.compiled.program
import cablesim.runner
import cablesim.sweep.worker
import cablesim.workspace.interference_kernel  # noqa: F401

__all__: list[str] = []


def _exit_now() -> None:
    """End the process here, its output flushed, without the interpreter's teardown."""
    for stream in (sys.stdout, sys.stderr):
        if stream is not None:
            stream.flush()
    os._exit(0)


cpu_target.typing_context.refresh()
cpu_target.target_context.refresh()
# registered last, so it runs first at exit: the handlers of the modules above (teardown only;
# the server has opened no file) are skipped with the rest
atexit.register(_exit_now)
