"""Benchmark of ``reqtool analyze`` (issues 3 and 9), side by side in one run.

1. One 100 s flight of analyses/vls1.yaml's model at the file's step: the one integrator
   (``reqtool.physics.loop_integrator.fly``, n = 1) vs python-control's
   ``input_output_response`` on the same model (same equations, same interpolated
   coefficients, same saturation); prints both times and the ratio (target >= 50x).
2. The whole six-step analysis of analyses/vls1.yaml, warm in-process (target < 1 s), and
   as a whole process (``python -m reqtool analyze``, imports and all; issue 9 target:
   within 3x of one python-control run of the file's flight, best of 3 on both sides).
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
    """The same closed loop as a python-control nonlinear system, coefficients by np.interp."""
    import control

    half_times = model.times[0] + 0.5 * model.dt * np.arange(model.grid.shape[0])
    columns = [model.grid[:, c] for c in range(pl.N_COLUMNS)]
    beta_max = model.beta_max

    def coefficients(t: float) -> list[float]:
        return [float(np.interp(t, half_times, column)) for column in columns]

    def update(t, x, u, params):  # type: ignore[no-untyped-def]
        c = coefficients(t)
        error = x[1] - c[pl.THETA_REF]
        beta = min(beta_max, max(-beta_max, c[pl.K_P] * error + c[pl.K_I] * x[3]
                                 + c[pl.K_D] * x[2]))
        alpha = (x[0] - factor * c[pl.WIND]) / c[pl.U]
        g, th0 = c[pl.GRAVITY], c[pl.THETA_0]
        return [-c[pl.Z_ALPHA] * alpha + c[pl.Z_BETA] * beta - g * math.sin(th0)
                - g * math.cos(th0) * (x[1] - th0) + c[pl.U] * x[2],
                x[2], -c[pl.MU_Q] * x[2] + c[pl.MU_ALPHA] * alpha - c[pl.MU_BETA] * beta,
                error]

    system = control.nlsys(update, None, states=4, inputs=0, outputs=4)
    x0 = [factor * model.grid[0, pl.WIND], model.x0[1], 0.0, 0.0]
    return control.input_output_response(system, model.times, 0, x0)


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
        [sys.executable, "-m", "reqtool", "analyze", str(ANALYSIS), "--no-plots", "--out",
         str(ROOT / "out" / "bench")], check=True, capture_output=True)) for _ in range(3))
    print(f"six-step analysis, whole process (python -m reqtool analyze, best of 3): "
          f"{process:.2f} s | one python-control run of the file's flight {control:.2f} s | "
          f"{process / control:.2f}x (target <= 3x)")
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
        zetas=np.full(runs, model.zeta), delays=np.full(runs, model.delay_steps),
        error_limit=model.error_limit, search=model.search)
    which = np.arange(runs)
    ck.fly_samples(samples, which[:2], factors[:2], limits[:2], free[:2])
    start = time.perf_counter()
    ck.fly_samples(samples, which, factors, limits, free)
    batch = time.perf_counter() - start
    print(f"{runs} x {FLIGHT_S:g} s flights, one parallel batch (loop_integrator.fly per "
          f"flight, prange): {batch:.2f} s   (issue 5 target < 10 s)")


def _timed(action) -> float:  # type: ignore[no-untyped-def]
    start = time.perf_counter()
    action()
    return time.perf_counter() - start


if __name__ == "__main__":
    main()
