"""Keep numba's BLAS probe from importing scipy.linalg in reqtool's own processes.

When numba first compiles or loads a function from its cache it imports
``numba.np.arraymath``, which asks once whether a BLAS is available
(``_HAVE_BLAS = _check_blas()``) by importing ``scipy.linalg.cython_blas``. That import
loads all of ``scipy.linalg``: about 0.16 s of every ``reqtool analyze``, ``campaign`` or
``verify`` process, for ``np.dot``/``np.linalg`` inside compiled code, which reqtool's
kernels never use (reqtool's linear algebra runs in plain numpy).

``skip_numba_blas_probe()`` makes that one probe fail, so numba records "no BLAS" and goes
on; nothing else is affected: the finder answers only while ``numba.np.arraymath`` is being
imported, before its ``_HAVE_BLAS`` exists, and only for scipy; a later ``import scipy``
(python-control's margins) works as usual, and if scipy.linalg is loaded already the probe
finds it and numba keeps its BLAS. The CLI installs it for its own process; it is not
installed by importing reqtool, so a notebook's own numba code keeps ``np.dot``.
"""

from __future__ import annotations

import importlib.abc
import sys
from typing import Any

_PROBING_MODULE = "numba.np.arraymath"


def _probing() -> bool:
    module = sys.modules.get(_PROBING_MODULE)
    return module is not None and not hasattr(module, "_HAVE_BLAS")


class _BlasProbeBlocked(importlib.abc.MetaPathFinder):
    """Fails the import of scipy while numba's BLAS probe runs; inert before and after."""

    def find_spec(self, name: str, path: Any, target: Any = None) -> None:
        if name.partition(".")[0] == "scipy" and _probing():
            raise ImportError(f"{name}: numba's BLAS probe is skipped by reqtool")


def skip_numba_blas_probe() -> None:
    """Install the finder (once) unless numba has probed already."""
    module = sys.modules.get(_PROBING_MODULE)
    if module is not None and hasattr(module, "_HAVE_BLAS"):
        return
    if not any(isinstance(finder, _BlasProbeBlocked) for finder in sys.meta_path):
        sys.meta_path.insert(0, _BlasProbeBlocked())
