"""reqtool's kernels are inlined without numba's discarded IR copies (issue 21: the first
compile), and the compiled code computes what numba's own inlining compiles, to the bit."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from numba import njit
from numba.core import inline_closurecall

from reqtool.physics import numba_inlining
from reqtool.physics import pitch_loop as pl
from reqtool.physics.records import Actuator

WORKER = inline_closurecall.InlineWorker
KNOWN = numba_inlining.numba_inline_function is not None


def _loop() -> tuple[np.ndarray, np.ndarray]:
    """A coefficient row and a flex with two bending modes and a 2-state command filter:
    every branch of ``loop_rates`` and ``command_of`` that ``linear_matrices`` inlines."""
    row = np.zeros((1, pl.N_COLUMNS))
    row[0, [pl.U, pl.Z_ALPHA, pl.Z_BETA, pl.MU_ALPHA, pl.MU_BETA, pl.MU_Q, pl.GRAVITY]] = (
        300.0, 80.0, 20.0, 2.0, 5.0, 0.05, 9.8)
    row[0, [pl.K_P, pl.K_I, pl.K_D]] = 3.0, 1.0, 0.5
    modes = np.array([[12.0, 0.02, 3.0, 0.1, -0.2], [31.0, 0.01, -1.5, 0.05, 0.3]])
    a = np.array([[0.0, 1.0], [-400.0, -28.0]])
    flex = pl.flex_parameters(modes, a, np.array([0.0, 400.0]), np.array([1.0, 0.0]), 0.0)
    return np.ascontiguousarray(pl.add_derived_columns(row)[0]), flex


def _matrices(kernel: Any) -> np.ndarray:
    row, flex = _loop()
    n = pl.N_RIGID + 2 + 2 * 2 + 2
    a, b, c = np.empty((n, n)), np.empty(n), np.empty(n)
    kernel(row, Actuator(model=pl.ACTUATOR_SECOND_ORDER, omega=60.0, zeta=0.7, delay=0.0),
           flex, a, b, c, np.empty((3, n)))
    return np.concatenate([a.ravel(), b, c])


@pytest.mark.skipif(not KNOWN, reason="numba's inliner is not the one numba_inlining knows")
def test_the_copies_are_skipped_on_the_numba_it_was_written_for() -> None:
    assert numba_inlining.install()  # once per process: the second call says so too
    assert WORKER.inline_function is not numba_inlining.numba_inline_function
    assert numba_inlining.known_numba(type("Original", (), {
        "inline_function": numba_inlining.numba_inline_function,
        "inline_ir": WORKER.inline_ir}))


@pytest.mark.skipif(not KNOWN, reason="numba's inliner is not the one numba_inlining knows")
def test_a_kernel_inlined_without_the_copies_computes_what_numba_compiles(
        monkeypatch: pytest.MonkeyPatch) -> None:
    """The same source compiled twice, afresh (no cache): with the copies skipped (what
    reqtool does) and with numba's own inline_function; every entry of A, B, C agrees to
    the bit, on a loop whose every inlined branch runs."""
    skipped = _matrices(njit(error_model="numpy")(pl.linear_matrices.py_func))
    monkeypatch.setattr(WORKER, "inline_function", numba_inlining.numba_inline_function)
    own = _matrices(njit(error_model="numpy")(pl.linear_matrices.py_func))
    assert np.count_nonzero(own) > 20  # a loop, not zeros
    assert np.array_equal(skipped, own)
    assert np.array_equal(skipped, _matrices(pl.linear_matrices))  # and the cached kernel


def test_other_numba_sources_are_left_alone() -> None:
    class Changed:  # a numba whose inliner changed: its sources hash differently
        def inline_function(self) -> None:
            """another inline_function"""

        def inline_ir(self) -> None:
            """another inline_ir"""

    assert not numba_inlining.known_numba(Changed)
    assert numba_inlining.source_hash(len) == ""  # a builtin has no source: not known


def test_only_reqtool_callees_skip_the_copies(monkeypatch: pytest.MonkeyPatch) -> None:
    """A function of another package goes to numba's own inline_function; a reqtool
    callee's fresh IR is spliced without the copies, and the copy module is back in place
    afterwards, even when the inlining fails."""
    calls: list[str] = []

    class Worker:
        def run_untyped_passes(self, function: Any) -> str:
            calls.append("passes")
            return "ir"

        def inline_ir(self, caller_ir: Any, block: Any, i: int, callee_ir: Any,
                      freevars: Any, arg_typs: Any = None) -> None:
            calls.append(f"{callee_ir} spliced, copy "
                         + ("skipped" if inline_closurecall.copy is numba_inlining._NoCopy
                            else "numba's"))
            raise RuntimeError("inlining failed")

    def foreign() -> None: ...

    monkeypatch.setattr(numba_inlining, "numba_inline_function",
                        lambda *args: calls.append(f"numba's own for {args[4].__name__}"))
    numba_inlining.inline_function(Worker(), None, None, 0, foreign)
    with pytest.raises(RuntimeError, match="inlining failed"):
        numba_inlining.inline_function(Worker(), None, None, 0, pl.clip.py_func)
    assert calls == ["numba's own for foreign", "passes", "ir spliced, copy skipped"]
    assert inline_closurecall.copy is not numba_inlining._NoCopy
