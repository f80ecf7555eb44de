"""Where numba keeps reqtool's compiled kernels: the user's cache folder, keyed by their source.

numba's default (``__pycache__`` beside the source) writes into the installed package; pip
does not remove those files on uninstall, and a leftover ``site-packages/reqtool`` folder
then shadows a later editable install. So the cache lives in the user's cache folder.

numba checks a cached function against its own file's time stamp only, not against the
files of the functions it inlined: after an upgrade that changes ``loop_integrator.py`` but
not ``campaign/kernel.py``, the campaign would go on running the old integrator compiled
into its cached kernel. The folder is therefore named after a hash of every kernel source
(``KERNEL_PACKAGES``), so changed physics can never meet old compiled code.

Import this module before numba. It only sets ``NUMBA_CACHE_DIR`` when the user has not
(a user's own folder is theirs to clear), and only takes effect if numba is not imported
yet (numba reads it once).
"""

from __future__ import annotations

import hashlib
import os
import time
from pathlib import Path
from types import ModuleType
from typing import Any

_PACKAGE = Path(__file__).resolve().parent.parent
# The subpackages whose modules are compiled by numba (or inlined into compiled code).
KERNEL_PACKAGES = ("physics", "campaign")


def source_key(package: Path = _PACKAGE, subpackages: tuple[str, ...] = KERNEL_PACKAGES) -> str:
    """12 hex digits of a hash of the names and bytes of every ``.py`` file of
    ``subpackages`` (default: the kernel's) of ``package``; any change to any of them gives a
    new key."""
    digest = hashlib.sha256()
    for sub in subpackages:
        for path in sorted((package / sub).glob("*.py")):
            digest.update(f"{sub}/{path.name}\0".encode())
            digest.update(path.read_bytes())
    return digest.hexdigest()[:12]


def cache_folder() -> Path:
    """``$XDG_CACHE_HOME/reqtool/numba/<source key>``, or ``~/.cache/reqtool/numba/<key>``."""
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "reqtool" / "numba" / source_key()


def kernels_cached(module: ModuleType) -> bool:
    """Whether numba's cache holds compiled code for every cached, callable kernel of
    ``module`` (those it does not inline), fresh for its source; False when unsure. Reads
    numba's own index of each kernel (``Dispatcher._cache``, not a public API: any surprise
    answers False, so the caller only compiles ahead what it would compile anyway)."""
    try:
        from numba.core.dispatcher import Dispatcher

        kernels = [v for v in vars(module).values() if isinstance(v, Dispatcher)
                   and v.targetoptions.get("inline") != "always"]
        return bool(kernels) and all(dispatcher_cached(k) for k in kernels)
    except Exception:  # numba's internals moved: say "not cached"
        return False


def dispatcher_cached(dispatcher: Any) -> bool:
    """Whether numba's cache holds compiled code of ``dispatcher`` (any signature); False
    when unsure (``kernels_cached``'s reading of numba's index)."""
    try:
        return bool(dispatcher._cache._cache_file._load_index())
    except Exception:  # numba's internals moved, or the index is being written
        return False


def wait_until_cached(dispatcher: Any, timeout_s: float, poll_s: float = 0.25) -> bool:
    """Until the parent process has put ``dispatcher`` into numba's cache, at most
    ``timeout_s`` and no longer than the parent runs; whether it is there."""
    parent = os.getppid()
    deadline = time.monotonic() + timeout_s
    while not dispatcher_cached(dispatcher):
        if time.monotonic() >= deadline or os.getppid() != parent:
            return False
        time.sleep(poll_s)
    return True


os.environ.setdefault("NUMBA_CACHE_DIR", str(cache_folder()))
