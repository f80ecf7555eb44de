"""Units-free physics kernels on plain floats and arrays (degrees, seconds, hertz).

Importing the package points numba's on-disk JIT cache at the user's cache folder (see
``jit_cache``) before any kernel module imports numba.
"""

from reqtool.physics import jit_cache as _jit_cache  # noqa: F401
