"""Benchmark of step 7 (issue 10), side by side in one run.

1. The whole stability section of analyses/vls1.yaml, warm: every vehicle-table row, the
   bending modes and notch filters on, margins, closed-loop eigenvalues, the bandwidth
   search and the delay search (target < 2 s). The VLS-1 loop meets no bandwidth (its
   phase margin is short at any bandwidth), so the scan runs every point; a variant with a
   20° phase-margin criterion, whose search brackets and bisects, is timed too.
2. python-control's own ``stability_margins`` over the same frozen loops (the same
   state-space matrices, from ``pitch_loop.linear_loop``), without the bandwidth search.
   Prints both times and the ratio (target: step 7 within 5x of it).

Run:  python benchmarks/bench_stability.py
"""

from __future__ import annotations

import copy
import statistics
import sys
import tempfile
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from reqtool.analyze import load_analysis  # noqa: E402
from reqtool.analyze.stability import frozen_loops  # noqa: E402
from reqtool.analyze.stability_search import run_stability  # noqa: E402

ANALYSIS = ROOT / "analyses" / "vls1.yaml"


def best_of(function, repeat: int = 5) -> float:  # type: ignore[no-untyped-def]
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return min(times)


def control_margins(analysis) -> None:  # type: ignore[no-untyped-def]
    """python-control on the same frozen loops: L = -c (sI - a)^-1 b, ideal actuator."""
    import control

    for loop in frozen_loops(analysis.spec, analysis.model):
        system = control.ss(loop.path.a, loop.path.b, -loop.path.c, 0.0)
        control.stability_margins(system, returnall=True)


def main() -> None:
    analysis = load_analysis(ANALYSIS)
    data = yaml.safe_load(ANALYSIS.read_text(encoding="utf-8"))
    variant = copy.deepcopy(data)
    variant["stability"]["criteria"]["phase_margin"] = "20 deg"
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "vls1_pm20.yaml"
        path.write_text(yaml.safe_dump(variant, sort_keys=False, allow_unicode=True),
                        encoding="utf-8")
        relaxed = load_analysis(path)
    run_stability(analysis.spec, analysis.source, analysis.model)  # warm-up (imports, JIT)
    ours = best_of(lambda: run_stability(analysis.spec, analysis.source, analysis.model))
    searched = best_of(lambda: run_stability(relaxed.spec, relaxed.source, relaxed.model))
    found = run_stability(relaxed.spec, relaxed.source, relaxed.model)
    control_margins(analysis)
    reference = best_of(lambda: control_margins(analysis))
    rows = len(analysis.spec.vehicle.table)
    print(f"step 7 of analyses/vls1.yaml ({rows} frozen times, 2 modes, 2 notches, "
          f"bandwidth + delay search): {ours * 1e3:.0f} ms warm (target < 2000 ms)")
    print(f"  variant with a 20° phase-margin criterion (search brackets, B_w ≥ "
          f"{found.min_actuator_bandwidth_hz:.3g} Hz, max delay {found.max_delay_s:.3g} s): "
          f"{searched * 1e3:.0f} ms")
    print(f"python-control stability_margins over the same {rows} loops, no search: "
          f"{reference * 1e3:.1f} ms")
    print(f"ratio step 7 / python-control: {ours / reference:.2f}x (target <= 5x); "
          f"variant {searched / reference:.2f}x")
    print(f"  (median of 5 step-7 runs: "
          f"{statistics.median([best_of(lambda: run_stability(analysis.spec, analysis.source, analysis.model), 1) for _ in range(5)]) * 1e3:.0f} ms)")  # noqa: E501


if __name__ == "__main__":
    main()
