"""The MuJoCo C library that the ``mujoco`` Python bindings ship (``libmujoco.so`` beside the
package): the one the bindings' ``mj_step`` runs, the compiled kernels call
(:mod:`cablesim.compiled.mjapi`) and :mod:`cablesim.stage_timers` switches the timers of.
"""

from __future__ import annotations

import glob
import os

import mujoco

__all__ = ["library_path"]


def library_path() -> str:
    """The path of the bindings' ``libmujoco.so`` (the exact version where it is there).

    Raises:
        ImportError: no ``libmujoco.so`` beside the ``mujoco`` package.
    """
    here = os.path.dirname(mujoco.__file__)
    version = getattr(mujoco, "__version__", "")
    exact = os.path.join(here, f"libmujoco.so.{version}")
    if os.path.exists(exact):
        return exact
    found = sorted(glob.glob(os.path.join(here, "libmujoco.so*")))
    if not found:
        raise ImportError(
            f"no libmujoco.so beside the mujoco package in {here}: the compiled step loop needs "
            "the C library the Python bindings ship (pip install mujoco)"
        )
    return found[0]
