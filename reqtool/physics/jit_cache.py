"""Where numba keeps reqtool's compiled kernels: the user's cache folder, not site-packages.

numba's default (``__pycache__`` beside the source) writes into the installed package; pip
does not remove those files on uninstall, and a leftover ``site-packages/reqtool`` folder
then shadows a later editable install. Import this module before numba. It only sets
``NUMBA_CACHE_DIR`` when the user has not, and only takes effect if numba is not imported
yet (numba reads it once).
"""

from __future__ import annotations

import os
from pathlib import Path


def cache_folder() -> Path:
    """``$XDG_CACHE_HOME/reqtool/numba``, or ``~/.cache/reqtool/numba``."""
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "reqtool" / "numba"


os.environ.setdefault("NUMBA_CACHE_DIR", str(cache_folder()))
