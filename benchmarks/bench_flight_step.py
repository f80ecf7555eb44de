"""Issue 9: the cost of one flight-step of the one integrator, and how it scales with threads.

The campaign's time per run is its superposition pair (two flights of the file's n_steps)
through ``loop_integrator.fly``, slices of the runs in threads (``physics.threads``). This
prints the time per flight-step of that pair kernel (``campaign.kernel.superposed_pairs``)
on 2,000 sampled runs of the VLS-1 campaign of ``bench_campaign``, with 1 thread and with
all of them (best of 5), and the parallel speed-up: what bounds the campaign's throughput
on this machine.
Usage: ``python benchmarks/bench_flight_step.py [--samples N]``.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def main() -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument("--samples", type=int, default=2000)
    args = parser.parse_args()
    from numba import config, set_num_threads

    from benchmarks.bench_campaign import _variant
    from reqtool.campaign import kernel as ck
    from reqtool.campaign.chunks import kernel_samples
    from reqtool.campaign.runner import campaign_plan

    with tempfile.TemporaryDirectory() as folder:
        plan = campaign_plan(_variant(Path(folder), None, None), seed=1)
    model = plan.model
    samples, _ = kernel_samples(plan, 0, args.samples)
    flight_steps = 2 * model.n_steps * args.samples
    times = {}
    for threads in sorted({1, config.NUMBA_NUM_THREADS}):
        set_num_threads(threads)
        ck.superposed_pairs(samples)  # JIT or cache load
        best = float("inf")
        for _ in range(5):
            start = time.perf_counter()
            ck.superposed_pairs(samples)
            best = min(best, time.perf_counter() - start)
        times[threads] = best
        print(f"{threads} thread(s): {best * 1e3:.0f} ms for {args.samples} pairs of "
              f"{model.n_steps} steps, {best / flight_steps * 1e9:.1f} ns per flight-step "
              f"({best / args.samples * 1e3:.3f} ms per run)")
    if len(times) > 1:
        most = max(times)
        print(f"speed-up with {most} threads: {times[1] / times[most]:.2f}x")
    return 0


if __name__ == "__main__":
    sys.exit(main())
