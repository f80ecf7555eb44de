"""Benchmark of ``reqtool analyze`` (issues 3 and 9), side by side in one run.

1. One 100 s flight of analyses/vls1.yaml's model at the file's step: the one integrator
   (``reqtool.physics.loop_integrator.fly``, n = 1) vs python-control's
   ``input_output_response`` on the same model (same equations, same interpolated
   coefficients, same saturation); prints both times and the ratio (target >= 50x).
2. The whole six-step analysis of analyses/vls1.yaml, warm in-process (target < 1 s), and
   as a whole process (the default ``python -m reqtool analyze``: CSV, no plots, imports
   and all; issue 9 target: within 3x of one python-control run of the file's flight), read
   two ways:
   (a) the process (best of 3) vs one ``input_output_response`` run timed in this process
       (best of 3): the solver alone, python-control's import not counted;
   (b) process vs process: ``benchmarks/control_flight.py``, a process that imports numpy
       and python-control, loads the file's coefficient grid from an .npz written here and
       flies the file's flight once, as a user would. 7 pairs A B A B ... after one warm-up
       each; the medians of both and the median of the pairs' ratios. Before timing, the
       two flights are compared (max |θ difference|): the yardstick flies the same problem.
3. For issue 5: 10,000 such flights in one batch through ``fly`` (target < 10 s).

Run:  python benchmarks/bench_analyze.py
"""

from __future__ import annotations

import copy
import math
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from reqtool.analyze import run_analysis  # noqa: E402
from reqtool.analyze.flight import build_flight  # noqa: E402
from reqtool.analyze.spec import AnalysisSpec  # noqa: E402
from reqtool.load.yaml_reader import LoadedYaml, read_yaml  # noqa: E402
from reqtool.physics import pitch_loop as pl  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from control_flight import closed_loop  # noqa: E402

ANALYSIS = ROOT / "analyses" / "vls1.yaml"
FLIGHT_S = 100.0


def hundred_second_model():  # type: ignore[no-untyped-def]
    loaded = read_yaml(ANALYSIS)
    data = copy.deepcopy(loaded.data)
    start = AnalysisSpec.model_validate(loaded.data).simulation.start.value
    data["simulation"]["end"] = f"{start + FLIGHT_S:g} s"  # coefficients held past the table
    spec = AnalysisSpec.model_validate(data)
    return spec, build_flight(spec, LoadedYaml(loaded.file, data, loaded.positions),
                              ANALYSIS.parent)


def control_response(model, factor: float):  # type: ignore[no-untyped-def]
    """The same closed loop as a python-control nonlinear system, coefficients by np.interp
    (``control_flight.closed_loop``: the whole-process yardstick flies the same code)."""
    import control

    system = closed_loop(model.grid, list(pl.COLUMN_NAMES), float(model.times[0]), model.dt,
                         model.beta_max, factor)
    x0 = [factor * model.grid[0, pl.WIND], model.x0[1], 0.0, 0.0]
    return control.input_output_response(system, model.times, 0, x0)


def write_flight(model, factor: float, path: Path) -> None:  # type: ignore[no-untyped-def]
    """The flight for ``control_flight.py``: reqtool's coefficient grid of the file."""
    path.parent.mkdir(parents=True, exist_ok=True)
    np.savez(path, grid=model.grid, columns=np.array(pl.COLUMN_NAMES), times=model.times,
             dt=model.dt, beta_max=model.beta_max, theta_0=model.x0[1], wind_factor=factor)


def process_vs_process(model, factor: float, pairs: int = 7) -> None:  # type: ignore[no-untyped-def]
    """Reading (b): whole process vs whole process, paired, after checking the flights agree."""
    out = ROOT / "out" / "bench"
    flight = out / "vls1_flight.npz"
    write_flight(model, factor, flight)
    theta_file = out / "vls1_control_theta.npy"
    control_cmd = [sys.executable, str(Path(__file__).with_name("control_flight.py")),
                   str(flight)]
    subprocess.run([*control_cmd, "--theta-out", str(theta_file)], check=True,
                   capture_output=True)
    reqtool_theta = model.run(factor, record=True).series[:, pl.OUT_THETA]
    control_theta = np.load(theta_file)
    difference = float(np.degrees(np.max(np.abs(control_theta - reqtool_theta))))
    print(f"  same flight: python-control vs reqtool, max |θ difference| {difference:.2e} deg "
          f"over {reqtool_theta.size} points (max |θ| "
          f"{np.degrees(np.max(np.abs(reqtool_theta))):.3f} deg)")
    if not difference < 1e-2:
        raise SystemExit("the python-control yardstick does not fly reqtool's flight")
    analyze_cmd = [sys.executable, "-m", "reqtool", "analyze", str(ANALYSIS), "--out", str(out)]
    for command in (analyze_cmd, control_cmd):  # warm-up: disk caches, numba's cache
        subprocess.run(command, check=True, capture_output=True)
    a_times, b_times = [], []
    for _ in range(pairs):
        a_times.append(_timed(lambda: subprocess.run(analyze_cmd, check=True,
                                                     capture_output=True)))
        b_times.append(_timed(lambda: subprocess.run(control_cmd, check=True,
                                                     capture_output=True)))
    ratios = [a / b for a, b in zip(a_times, b_times, strict=True)]
    print(f"  whole process, {pairs} pairs A B A B ...: reqtool analyze median "
          f"{statistics.median(a_times):.2f} s (min {min(a_times):.2f}, max {max(a_times):.2f})"
          f" | python-control flight process median {statistics.median(b_times):.2f} s "
          f"(min {min(b_times):.2f}, max {max(b_times):.2f})")
    print(f"  paired ratio A/B median {statistics.median(ratios):.2f}x (min {min(ratios):.2f}, "
          f"max {max(ratios):.2f})   (target <= 3x)")


def main() -> None:
    spec, model = hundred_second_model()
    factor = spec.wind.factor
    model.run(factor, record=True)  # JIT (or load from the on-disk cache)
    kernel_times = []
    for _ in range(20):
        start = time.perf_counter()
        run = model.run(factor, record=True)
        kernel_times.append(time.perf_counter() - start)
    kernel = statistics.median(kernel_times)
    start = time.perf_counter()
    response = control_response(model, factor)
    reference = time.perf_counter() - start
    assert run.series is not None
    difference = np.max(np.abs(np.degrees(response.states[1] - run.series[:, pl.OUT_THETA])))
    print(f"one {FLIGHT_S:g} s flight, step {model.dt * 1e3:g} ms ({model.n_steps} steps):")
    print(f"  kernel (numba RK4)                  {kernel * 1e3:9.3f} ms")
    print(f"  python-control input_output_response {reference * 1e3:9.1f} ms")
    print(f"  ratio                               {reference / kernel:9.0f}x   (target >= 50x)")
    print(f"  max |θ difference|                  {difference:9.2e} deg")
    run_analysis(ANALYSIS)
    warm = []
    for _ in range(5):
        start = time.perf_counter()
        run_analysis(ANALYSIS)
        warm.append(time.perf_counter() - start)
    print(f"six-step analysis of {ANALYSIS.relative_to(ROOT)}, warm (median of 5): "
          f"{statistics.median(warm) * 1e3:.0f} ms   (target < 1000 ms)")
    file_model = run_analysis(ANALYSIS).model
    control = min(_timed(lambda: control_response(file_model, factor)) for _ in range(3))
    process = min(_timed(lambda: subprocess.run(
        [sys.executable, "-m", "reqtool", "analyze", str(ANALYSIS), "--out",
         str(ROOT / "out" / "bench")], check=True, capture_output=True)) for _ in range(3))
    print("six-step analysis, whole process (issue 9 target: within 3x of one python-control "
          "run):")
    print(f"  (a) python -m reqtool analyze, best of 3: {process:.2f} s | one python-control "
          f"input_output_response of the file's flight, in-process, best of 3: {control:.2f} s "
          f"| {process / control:.2f}x")
    print("  (b) process vs process (benchmarks/control_flight.py):")
    process_vs_process(file_model, factor)
    runs = 10_000
    factors = np.linspace(0.0, 4.0, runs)
    limits = np.full(runs, model.beta_max)
    free = np.full(runs, math.inf)
    from reqtool.campaign import kernel as ck

    samples = ck.Samples(
        grid=model.grid, winds=np.ascontiguousarray(model.grid[:, pl.WIND]).reshape(1, -1),
        profiles=np.zeros(runs, dtype=np.int64), columns=np.zeros(0, dtype=np.int64),
        scales=np.ones((runs, 0)), offsets=np.zeros((runs, 0)), dt=model.dt,
        n_steps=model.n_steps, x0=model.x0, wind_factors=factors, beta_maxes=limits,
        rate_limits=free, actuator=model.actuator, omegas=np.full(runs, model.omega),
        zetas=np.full(runs, model.zeta), delays=np.full(runs, model.delay),
        error_limit=model.error_limit, search=model.search)
    which = np.arange(runs)
    ck.fly_samples(samples, which[:2], factors[:2], limits[:2], free[:2])
    start = time.perf_counter()
    ck.fly_samples(samples, which, factors, limits, free)
    batch = time.perf_counter() - start
    print(f"{runs} x {FLIGHT_S:g} s flights, one parallel batch (loop_integrator.fly per "
          f"flight, in threads): {batch:.2f} s   (issue 5 target < 10 s)")


def _timed(action) -> float:  # type: ignore[no-untyped-def]
    start = time.perf_counter()
    action()
    return time.perf_counter() - start


if __name__ == "__main__":
    main()
