"""What the local sweep pool's fork server loads before it forks the workers
(:func:`cablesim.sweep.execute.worker_context`): cablesim's modules with MuJoCo, numba, scipy and
the solvers, and numba's typing and target contexts (their registries, which a process otherwise
builds before its first kernel: ~0.25 s of CPU per worker). Imports and registries only: no
model, no thread, nothing that is unsafe to fork. Importing this module has those effects and
nothing else; only the fork server imports it.
"""

from __future__ import annotations

from numba.core.registry import cpu_target

import cablesim.compiled.loop
import cablesim.compiled.program
import cablesim.runner
import cablesim.sweep.worker
import cablesim.workspace.interference_kernel  # noqa: F401

__all__: list[str] = []

cpu_target.typing_context.refresh()
cpu_target.target_context.refresh()
