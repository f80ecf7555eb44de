"""A campaign on an existing Dask distributed cluster (``--scheduler tcp://host:8786``).

The plan (the pre-interpolated grid and the dispersions, about 1 MB) is scattered once to
every worker; each chunk is one task whose key is (campaign token, chunk index), so a
resubmitted or retried chunk is the same task. A worker that dies mid-chunk makes the
scheduler run the chunk again elsewhere (``retries`` on top of Dask's own rescheduling);
the client merges each chunk index once, so nothing is counted twice. A chunk of 2500 runs
is about a third of a second of kernel work against a few milliseconds of task overhead and
a ~0.3 MB result (the fixed-size sketches, plus ~0.3 MB per wind profile drawn from):
measured 1.2 % overhead over the local run (benchmarks/bench_campaign_dask.py).
Unreachable scheduler: ``CampaignError`` after ``CONNECT_TIMEOUT`` seconds.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import Any

from reqtool.campaign.chunks import (
    CampaignError,
    CampaignPlan,
    CampaignResult,
    ChunkResult,
    Progress,
    chunks,
    evaluate_chunk,
)
from reqtool.campaign.stats import CampaignStats

CONNECT_TIMEOUT = 5.0
HANDSHAKE_GRACE = 2.0  # on top of the connect timeout: the whole attempt stays under 10 s
RETRIES = 3

ChunkFunction = Callable[[CampaignPlan, int, int, int], ChunkResult]


def connect(address: str, timeout: float = CONNECT_TIMEOUT) -> Any:
    """A ``dask.distributed.Client`` for ``address``, or CampaignError within ``timeout``.

    The connection is made in a daemon thread with a hard deadline: a server that accepts
    the TCP connection but does not speak Dask's protocol would otherwise hang the
    handshake forever.
    """
    try:
        from dask.distributed import Client
    except ImportError:
        raise CampaignError("--scheduler needs Dask: pip install 'reqtool[dask]'") from None
    outcome: dict[str, Any] = {}

    def attempt() -> None:
        try:
            outcome["client"] = Client(address, timeout=timeout)  # type: ignore[no-untyped-call]
        except BaseException as exc:  # refused, timed out, not a Dask scheduler at all, ...
            outcome["error"] = exc

    worker = threading.Thread(target=attempt, name="reqtool-dask-connect", daemon=True)
    worker.start()
    worker.join(timeout + HANDSHAKE_GRACE)
    if "client" in outcome:
        return outcome["client"]
    error = outcome.get("error")
    if error is None:
        raise CampaignError(f"no Dask scheduler answered at {address} within "
                            f"{timeout + HANDSHAKE_GRACE:g} s: something accepts connections "
                            "there but does not speak the Dask protocol; check the address")
    if isinstance(error, (TimeoutError, OSError)) or "Timed out" in str(error):
        raise CampaignError(f"cannot reach the Dask scheduler at {address} within "
                            f"{timeout:g} s ({type(error).__name__}: {error}); check the "
                            "address and that the scheduler is running")
    raise CampaignError(f"the server at {address} did not answer as a Dask scheduler "
                        f"({type(error).__name__}: {str(error)[:120]}); check the address")


def run_on_dask(plan: CampaignPlan, runs: int, chunk: int, address: str, *,
                progress: Progress | None = None, timeout: float = CONNECT_TIMEOUT,
                chunk_function: ChunkFunction = evaluate_chunk) -> CampaignResult:
    from dask.distributed import as_completed

    client = connect(address, timeout)
    result = CampaignResult(plan, runs, CampaignStats(), where=f"dask {address}")
    futures: list[Any] = []
    try:
        shared = client.scatter(plan, broadcast=True, hash=False)
        token = f"reqtool-campaign-{plan.token}-{runs}-{chunk}"
        futures = [client.submit(chunk_function, shared, index, start, stop,
                                 key=f"{token}-{index}", retries=RETRIES, pure=False)
                   for index, start, stop in chunks(runs, chunk)]
        merged: set[int] = set()
        for future in as_completed(futures):  # type: ignore[no-untyped-call]
            done: ChunkResult = future.result()
            if done.index in merged:  # pragma: no cover - as_completed yields each once
                continue
            merged.add(done.index)
            result.stats.merge(done.stats)
            if progress is not None:
                progress(result.stats.runs, runs)
    except KeyboardInterrupt:
        result.interrupted = True
        client.cancel(futures)
    finally:
        client.close()
    return result
