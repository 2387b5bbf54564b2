"""The compiled step loop: controllers, trajectories, step hooks and the robot's state as numba
kernels that call MuJoCo's C library directly, so that a control period costs about one physics
step instead of the Python work around it.

Importing this package imports numba (the kernels' modules need it) and registers how numba
caches the kernels: the machine code is kept on disk (in ``__pycache__`` beside the sources, or
numba's per-user cache where that is not writable) and is valid while the package's kernel
sources are unchanged. numba would otherwise check only the file that defines each function,
and the loop inlines kernels from every module here. It also keeps numba's dead-code
elimination from dropping stores into arrays held in tuples
(:mod:`cablesim.compiled.array_stores`).
"""

from cablesim.compiled._cache import register_cache_locators
from cablesim.compiled.array_stores import keep_array_stores

register_cache_locators()
keep_array_stores()
