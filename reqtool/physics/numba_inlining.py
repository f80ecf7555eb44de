"""reqtool's kernels inlined without numba's two discarded copies of each callee's IR.

numba inlines a function marked ``inline="always"`` at the level of its IR
(``InlineInlinables``): for every call site, ``InlineWorker.inline_function`` builds the
callee's IR afresh and hands it to ``InlineWorker.inline_ir``, which deep-copies it block by
block twice, one copy to splice into the caller and one "unmutated" copy to return, which
``InlineInlinables`` throws away. Each block's deep copy also copies the callee's whole scope
(every variable), so the cost grows with blocks × variables of the callee: the RK4 stages
inlined into the flight loop spent about half of reqtool's first compile in these copies
(numba issue 8989, open; numba-cuda pull request 689 removes them the same way).

``install()`` replaces ``inline_function`` with one that, for a callee defined in reqtool,
lets ``inline_ir`` splice the fresh IR itself (nothing else holds it, and what is spliced is
the same IR the copy would be). Every other function is inlined by numba's own code, as
before. It only does so when numba's ``inline_function`` and ``inline_ir`` are the sources
this was written against (``KNOWN_SOURCES``, hashes of numba 0.68); with any other numba it
changes nothing, and the first compile is only slower. It changes how long the compile takes,
not what it compiles: the kernels' results are held by the whole test suite either way.
"""

from __future__ import annotations

import hashlib
import inspect
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

# sha256 (first 16 hex digits) of the sources of InlineWorker.inline_function and
# InlineWorker.inline_ir this module was written against (numba 0.68.1).
KNOWN_SOURCES = {"inline_function": "1b53f183258e659d", "inline_ir": "26fd2b7600c9d929"}
# Where the callees whose copies are skipped are defined.
OWN_PACKAGE = "reqtool."

# numba's own InlineWorker.inline_function, once ``install`` has replaced it.
numba_inline_function: Any = None


def source_hash(function: Any) -> str:
    """The first 16 hex digits of the sha256 of ``function``'s source ('' if unreadable)."""
    try:
        return hashlib.sha256(inspect.getsource(function).encode()).hexdigest()[:16]
    except (OSError, TypeError):
        return ""


def known_numba(worker: Any) -> bool:
    """Whether ``worker`` (numba's ``InlineWorker`` class) has the sources of ``KNOWN_SOURCES``."""
    return all(source_hash(getattr(worker, name, None)) == digest
               for name, digest in KNOWN_SOURCES.items())


class _NoCopy:
    """Stands for the ``copy`` module inside ``inline_ir`` while it splices fresh IR."""

    @staticmethod
    def deepcopy(value: Any, memo: Any = None) -> Any:
        return value


@contextmanager
def _copies_skipped(module: Any) -> Iterator[None]:
    """``module.copy`` (numba's ``inline_closurecall``) is ``_NoCopy`` in the block; numba
    compiles under its global compiler lock, so no other compile sees it."""
    saved = module.copy
    module.copy = _NoCopy
    try:
        yield
    finally:
        module.copy = saved


def inline_function(self: Any, caller_ir: Any, block: Any, i: int, function: Any,
                    arg_typs: Any = None) -> Any:
    """numba's ``InlineWorker.inline_function`` (which ``install`` replaces with this): for a
    callee defined in reqtool, the fresh IR is spliced in without the copies; any other
    function goes to numba's own."""
    if not getattr(function, "__module__", "").startswith(OWN_PACKAGE):
        return numba_inline_function(self, caller_ir, block, i, function, arg_typs)
    from numba.core import inline_closurecall

    callee_ir = self.run_untyped_passes(function)
    with _copies_skipped(inline_closurecall):
        return self.inline_ir(caller_ir, block, i, callee_ir, function.__code__.co_freevars,
                              arg_typs=arg_typs)


def install() -> bool:
    """Skip the copies for reqtool's callees (once per process); whether they are skipped."""
    global numba_inline_function
    if numba_inline_function is not None:
        return True
    from numba.core import inline_closurecall

    worker = inline_closurecall.InlineWorker
    if not known_numba(worker):
        return False
    numba_inline_function = worker.inline_function
    worker.inline_function = inline_function  # type: ignore[method-assign]
    return True


install()
