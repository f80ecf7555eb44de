"""Benchmark: the campaign on a Dask cluster vs on this machine alone, same runs and seed.

Issue 5: chunks sized so that per-task overhead stays below 5 % of the work. Starts a
``dask.distributed.LocalCluster`` (2 worker processes, 1 thread each, loopback only), warms
the workers (numba loads its on-disk cache there), then runs the same 10,000-run campaign
locally and on the cluster, checks the results are identical, and prints the overhead:
(cluster wall time - local wall time) / local wall time, and the mean task time against
the scheduler's per-task overhead. Run: python benchmarks/bench_campaign_dask.py [--runs N]
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--runs", type=int, default=10_000)
    parser.add_argument("--chunk", type=int, default=2500)
    args = parser.parse_args()
    from dask.distributed import LocalCluster

    from reqtool.campaign.output import json_text
    from reqtool.campaign.runner import campaign_plan, run_campaign

    plan = campaign_plan(ROOT / "analyses" / "vls1.yaml", display="analyses/vls1.yaml")
    run_campaign(plan, 200)  # JIT load here
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      host="127.0.0.1", dashboard_address=None) as cluster:
        run_campaign(plan, 2 * args.chunk, args.chunk, scheduler=cluster.scheduler_address)
        begin = time.perf_counter()
        local = run_campaign(plan, args.runs, args.chunk)
        local_s = time.perf_counter() - begin
        begin = time.perf_counter()
        remote = run_campaign(plan, args.runs, args.chunk, scheduler=cluster.scheduler_address)
        remote_s = time.perf_counter() - begin
    same = json.loads(json_text(local, False)) == json.loads(json_text(remote, False))
    tasks = -(-args.runs // args.chunk)
    print(f"{args.runs} runs in {tasks} chunks of {args.chunk}")
    print(f"this machine (2 numba threads)      : {local_s:6.2f} s")
    print(f"LocalCluster (2 workers x 1 thread) : {remote_s:6.2f} s   identical results: {same}")
    print(f"overhead vs local                   : {100 * (remote_s - local_s) / local_s:+.1f} %"
          f"   (target < 5 % per-task overhead; {1000 * local_s / tasks:.0f} ms of work a task)")


if __name__ == "__main__":
    main()
