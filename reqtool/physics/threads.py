"""The batched kernels' parallelism: serial numba kernels over index slices, in threads.

numba's ``parallel=True`` (``prange``) takes a kernel's loop through its parfor pipeline,
which makes the kernel's first compile (after an install or an upgrade) about four times a
serial one's: 9.7 s against 2.5 s for the campaign's superposition pairs, 6.1 s against
1.4 s for the closed-loop eigenvalues. The batched kernels are therefore serial loops over
``range(start, stop)``, compiled with ``nogil=True``, and ``over_slices`` runs disjoint
slices of the index range in ``numba.get_num_threads()`` threads (``NUMBA_NUM_THREADS``,
``numba.set_num_threads``: numba's own setting, as for ``prange``). A slice writes only its
own rows of the outputs; each allocates its scratch once.
"""

from __future__ import annotations

from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from itertools import pairwise

# Slices per thread: the runs of a batch cost unequal time (a flight that loses control
# stops early), so a thread that finishes first takes another slice.
SLICES_PER_THREAD = 4


def slice_bounds(n: int, threads: int) -> list[int]:
    """The bounds of ``over_slices``' slices of [0, n): contiguous, as equal as they come."""
    count = min(n, SLICES_PER_THREAD * threads) if threads > 1 else min(n, 1)
    return [n * k // count for k in range(count + 1)] if count else [0]


def over_slices(kernel: Callable[[int, int], object], n: int) -> None:
    """``kernel(start, stop)`` over the slices of [0, n), in numba's number of threads (in
    this thread when that is 1); a kernel's exception is raised here."""
    from numba import get_num_threads

    threads = min(get_num_threads(), n)
    bounds = slice_bounds(n, threads)
    if threads <= 1:
        for start, stop in pairwise(bounds):
            kernel(start, stop)
        return
    with ThreadPoolExecutor(max_workers=threads) as pool:
        for done in [pool.submit(kernel, start, stop)
                     for start, stop in pairwise(bounds)]:
            done.result()


__all__ = ["SLICES_PER_THREAD", "over_slices", "slice_bounds"]
