"""Issue 5 benchmark: a 10,000-run Monte Carlo campaign vs python-control, side by side.

Flies the VLS-1 analysis (with a representative dispersions block: μ_α ±10 %, Z_α ±20 %
uniform, μ_β ±5 %, K_p ±3 %, wind factor σ 0.3) twice: as the file flies (10-55 s, 10 ms)
and a 100 s variant (10-110 s; the tables' end rows held). A campaign run = two linear
flights (wind 0 and 1, integrated together in one pass; superposition gives f*, ω_SR, and
the run's own wind) plus a third, saturated one only when the run saturates or loses
control. python-control's
``input_output_response`` flies the same nonlinear loop (``bench_analyze``'s model) on a
sample of runs; its time per campaign run counts the same two flights. Targets: 10,000 runs
in < 10 s, ≥ 200× python-control. Usage: ``python benchmarks/bench_campaign.py [--runs N]``.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

DISPERSIONS = {
    "vehicle": {"mu_alpha": {"std": "10 %"},
                "Z_alpha": {"distribution": "uniform", "half_width": "20 %"},
                "mu_beta": {"std": "5 %"}},
    "controller": {"K_p": {"std": "3 %"}},
    "wind": {"factor": {"std": 0.3}},
}


def _variant(folder: Path, end_s: float | None) -> Path:
    data = yaml.safe_load((ROOT / "analyses" / "vls1.yaml").read_text(encoding="utf-8"))
    data["dispersions"] = DISPERSIONS
    if end_s is not None:
        data["simulation"]["end"] = f"{end_s:g} s"
    path = folder / f"vls1_{'file' if end_s is None else f'{end_s:g}s'}.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False, allow_unicode=True), encoding="utf-8")
    return path


def _python_control_seconds_per_flight(plan: object, flights: int) -> float:
    """python-control on the first ``flights`` sampled runs (each its own model and wind)."""
    from benchmarks.bench_analyze import control_response  # the same loop, python-control
    from reqtool.analyze.campaign import CampaignPlan, case_model

    assert isinstance(plan, CampaignPlan)
    models = [case_model(plan, index)[:2] for index in range(flights)]
    begin = time.perf_counter()
    for model, factor in models:
        control_response(model, factor)
    return (time.perf_counter() - begin) / flights


def main() -> int:
    parser = argparse.ArgumentParser()
    parser.add_argument("--runs", type=int, default=10_000)
    parser.add_argument("--control-runs", type=int, default=20)
    args = parser.parse_args()
    from reqtool.analyze.campaign import campaign_plan, evaluate_chunk, run_campaign

    with tempfile.TemporaryDirectory() as folder:
        for label, end in (("as the file flies, 10-55 s", None), ("100 s flight, 10-110 s", 110.0)):
            path = _variant(Path(folder), end)
            plan = campaign_plan(path, seed=1)
            evaluate_chunk(plan, 0, 0, 4)  # JIT (cached on disk after the first process)
            result = run_campaign(plan, args.runs, 1000)
            rate = result.done / result.elapsed_s
            per_flight = _python_control_seconds_per_flight(plan, args.control_runs)
            control_rate = 1.0 / (2 * per_flight)  # two flights per campaign run
            print(f"{label}: {result.done} runs in {result.elapsed_s:.2f} s "
                  f"({rate:,.0f} runs/s; target < 10 s) | python-control "
                  f"input_output_response {per_flight * 1e3:.0f} ms/flight on "
                  f"{args.control_runs} flights -> {control_rate:.2f} runs/s, "
                  f"{args.runs / control_rate:,.0f} s for {args.runs} runs | ratio "
                  f"{rate / control_rate:,.0f}x (target >= 200x)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
