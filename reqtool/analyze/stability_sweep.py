"""The closed loop's stability over the whole window: its eigenvalues swept along the flight.

Step 7's frozen times are a few points; a loop can be unstable between them (a delay margin
that shrinks with the dynamic pressure, a gain table that falls late in the flight).
``sweep_window`` computes the closed-loop eigenvalues at every vehicle and gain table row and
frozen time, at the window's ends, every ``SPACING_S`` between them, and at midpoints where
the largest real part changes by more than ``REFINE_CHANGE_PER_S`` between neighbours or the
verdict changes, down to ``RESOLUTION_S``. The loop is the one model
(``pitch_loop.linear_matrices``, the extraction behind ``pitch_loop.linear_loop``), with the
actuator and its delay as the Padé approximant that step 7's eigenvalues use, closed as
``open_loop.closed_loop_matrix`` closes it (``physics.closed_loop_batch``, compiled, one
batch of eigenvalues per round). Each time is classified by ``classify_poles`` (the drift
threshold: ``stability.criteria.min_time_to_double``, else the window). The result: the worst
time (largest Re λ), the unstable intervals (their ends to ``RESOLUTION_S``), the drift
intervals, and whether the loop only drifts.

Two loops are swept: step 7's (the tables' rows, the file's bending modes and filters, its
actuator: ``stability.window``) and the one the six steps fly (the kernel's grid rows, which
may be a campaign run's, its ``flex``: the flights' veto, ``flight_window``).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt

from reqtool.analyze.flex import flex_array
from reqtool.analyze.flight import FlightModel, coefficient_rows
from reqtool.analyze.spec import AnalysisSpec
from reqtool.analyze.stability import LoopDispersion, drift_threshold
from reqtool.physics import closed_loop_batch as cb
from reqtool.physics import open_loop as ol
from reqtool.physics import pitch_loop as pl
from reqtool.physics.closed_loop_poles import (
    DRIFT,
    STABLE,
    UNSTABLE,
    PoleVerdict,
    classify_poles,
)

FloatArray = npt.NDArray[np.float64]
ComplexArray = npt.NDArray[np.complex128]
SPACING_S = 0.5
RESOLUTION_S = 0.01
REFINE_CHANGE_PER_S = 0.05  # 1/s: a larger change of max Re λ between neighbours is refined
MAX_POINTS = 4000

RowsAt = Callable[[FloatArray], tuple[FloatArray, FloatArray]]  # times -> (times, rows)


@dataclass(frozen=True, slots=True)
class Interval:
    """[start_s, end_s]: the first and last swept time of a run of times of one verdict."""

    start_s: float
    end_s: float


@dataclass(slots=True)
class WindowSweep:
    """The closed-loop eigenvalues along the window. Times in s, real parts in 1/s."""

    times_s: FloatArray
    max_real_per_s: FloatArray
    worst_eigenvalues: ComplexArray  # per time, the eigenvalue with the largest real part
    kinds: list[str]  # per time: STABLE, DRIFT or UNSTABLE
    drift_threshold_s: float  # the time to double from which a real pole is a drift
    unstable: list[Interval] = field(default_factory=list)
    drift: list[Interval] = field(default_factory=list)
    min_drift_time_to_double_s: float | None = None

    @property
    def worst_index(self) -> int:
        return int(np.argmax(self.max_real_per_s))

    @property
    def worst_time_s(self) -> float:
        return float(self.times_s[self.worst_index])

    @property
    def worst_eigenvalue(self) -> complex:
        return complex(self.worst_eigenvalues[self.worst_index])

    @property
    def verdict(self) -> str:
        return UNSTABLE if self.unstable else (DRIFT if self.drift else STABLE)

    @property
    def only_drift(self) -> bool:
        """Unstable poles somewhere in the window, and all of them drifts."""
        return self.verdict == DRIFT

    @property
    def first_unstable_s(self) -> float | None:
        return self.unstable[0].start_s if self.unstable else None

    def describe_unstable(self) -> str:
        """``the closed loop is unstable at t = 28.1-55 s (worst Re λ 0.21 1/s at 55 s)``."""
        spans = ", ".join(_span(i) for i in self.unstable)
        worst = self.worst_eigenvalue
        return (f"the closed loop is unstable at t = {spans} s (worst eigenvalue "
                f"{worst.real:.3g}{worst.imag:+.3g}j 1/s at t = {self.worst_time_s:.4g} s)")

    def to_json(self) -> dict[str, Any]:
        """``stability.window`` of the analysis JSON."""
        return {
            "verdict": self.verdict,
            "times_swept": int(self.times_s.size),
            "start_s": float(self.times_s[0]), "end_s": float(self.times_s[-1]),
            "worst_time_s": self.worst_time_s,
            "max_eigenvalue_real_per_s": float(self.max_real_per_s[self.worst_index]),
            "worst_eigenvalue": {"real_per_s": self.worst_eigenvalue.real,
                                 "imag_rad_s": self.worst_eigenvalue.imag},
            "unstable_intervals_s": [[i.start_s, i.end_s] for i in self.unstable],
            "drift_intervals_s": [[i.start_s, i.end_s] for i in self.drift],
            "only_drift": self.only_drift,
            "min_drift_time_to_double_s": self.min_drift_time_to_double_s,
            "drift_threshold_s": self.drift_threshold_s,
        }

    def values(self) -> dict[str, float]:
        """The numbers verification links name (``stability.window.*``)."""
        found = {"stability.window.max_eigenvalue_real_per_s":
                 float(self.max_real_per_s[self.worst_index]),
                 "stability.window.worst_time_s": self.worst_time_s}
        if self.min_drift_time_to_double_s is not None:
            found["stability.window.min_drift_time_to_double_s"] = \
                self.min_drift_time_to_double_s
        if self.unstable:
            found["stability.window.first_unstable_time_s"] = self.unstable[0].start_s
        return found


def _span(interval: Interval) -> str:
    if interval.start_s == interval.end_s:
        return f"{interval.start_s:.4g}"
    return f"{interval.start_s:.4g}-{interval.end_s:.4g}"


def base_times(spec: AnalysisSpec, model: FlightModel, spacing: float = SPACING_S,
               ) -> FloatArray:
    """The window's ends, every vehicle and gain table row (or LQR schedule point) and frozen
    time inside it, and points every ``spacing`` (at most) between them."""
    start, end = float(model.times[0]), float(model.times[-1])
    points = {start, end, *(r.t.value for r in spec.vehicle.table)}
    if model.gains_designed:
        points.update(g[0] for g in model.gains_designed)
    elif spec.controller.gains is not None:
        points.update(g.t.value for g in spec.controller.gains)
    if spec.stability is not None and spec.stability.times is not None:
        points.update(t.value for t in spec.stability.times)
    inside = sorted(float(p) for p in points if start <= p <= end)
    times = [inside[0]]
    for low, high in itertools.pairwise(inside):
        pieces = max(1, math.ceil((high - low) / spacing - 1e-9))
        times += [low + (high - low) * k / pieces for k in range(1, pieces + 1)]
    return np.array(times, dtype=np.float64)


def table_rows(spec: AnalysisSpec, model: FlightModel) -> RowsAt:
    """Rows from the tables at any time (step 7's rows: ``flight.coefficient_rows``)."""
    gains = None
    if model.gains_designed:
        gains = ([g[0] for g in model.gains_designed],
                 np.array([g[1:] for g in model.gains_designed]))

    def rows_at(times: FloatArray) -> tuple[FloatArray, FloatArray]:
        return times, np.ascontiguousarray(coefficient_rows(spec, times, model.wind, gains))

    return rows_at


def grid_rows(model: FlightModel) -> RowsAt:
    """The kernel's own grid rows (half steps) nearest to the times: what the flights fly."""
    half = 0.5 * model.dt
    start = float(model.times[0])
    last = model.grid.shape[0] - 1

    def rows_at(times: FloatArray) -> tuple[FloatArray, FloatArray]:
        index = np.unique(np.clip(np.round((times - start) / half), 0, last).astype(np.int64))
        return start + half * index, np.ascontiguousarray(model.grid[index])

    return rows_at


@dataclass(frozen=True, slots=True)
class SweptLoop:
    """The loop swept: actuator model code, ω (rad/s), ζ, delay (s), ``flex``."""

    actuator: int
    omega: float
    zeta: float
    delay: float
    flex: FloatArray


def fastest_rate(loop: SweptLoop, rows: FloatArray) -> float:
    """The fastest of the actuator, the modes, 1 rad/s and the open path's poles at ``rows``
    (rad/s): what step 7's Padé order is chosen for."""
    modes = int(loop.flex[pl.FLEX_MODES])
    omegas = [loop.flex[pl.FLEX_HEADER + pl.MODE_FIELDS * i + pl.MODE_OMEGA]
              for i in range(modes)]
    fastest = max([loop.omega, 1.0, *omegas])
    for row in rows:
        path = pl.linear_loop(row, pl.ACTUATOR_IDEAL, 0.0, 0.0, loop.flex)
        fastest = max(fastest, float(np.max(np.abs(np.linalg.eigvals(path.a)), initial=0.0)))
    return float(fastest)


def pade_order(delay: float, fastest: float) -> int:
    """The Padé order of step 7's eigenvalues (``open_loop.pade_order_for``; 0 without
    delay)."""
    return ol.pade_order_for(delay, fastest) if delay > 0.0 else 0


def eigenvalues_at(loop: SweptLoop, rows: FloatArray, order: int) -> ComplexArray:
    """(len(rows), states) closed-loop eigenvalues at each coefficient row."""
    n = pl.state_layout(loop.actuator, loop.flex).n_states + (order if loop.delay > 0 else 0)
    out = np.empty((1, rows.shape[0], n, n))
    cb.ring_matrices(np.ascontiguousarray(rows), np.arange(rows.shape[0], dtype=np.int64),
                     np.zeros(0, dtype=np.int64), np.ones((1, 0)), np.zeros((1, 0)),
                     np.zeros(1, dtype=np.int64), loop.actuator, np.array([loop.omega]),
                     np.array([loop.zeta]), np.array([loop.delay]), order,
                     loop.flex.reshape(1, -1), out)
    return np.asarray(np.linalg.eigvals(out[0]), dtype=np.complex128)


def sweep_window(loop: SweptLoop, rows_at: RowsAt, times: FloatArray,
                 drift_threshold_s: float, resolution: float = RESOLUTION_S) -> WindowSweep:
    """The sweep of ``loop`` over ``times`` (refined as the module docstring says, down to
    ``resolution``)."""
    times, rows = rows_at(times)
    order = pade_order(loop.delay, fastest_rate(loop, rows[:: max(1, rows.shape[0] // 8)]))
    known: dict[float, PoleVerdict] = {}

    def evaluate(new_times: FloatArray, new_rows: FloatArray) -> None:
        for t, values in zip(new_times, eigenvalues_at(loop, new_rows, order), strict=True):
            known[float(t)] = classify_poles(values, drift_threshold_s)

    evaluate(times, rows)
    while len(known) < MAX_POINTS:
        ordered = sorted(known)
        middles = [0.5 * (low + high) for low, high in itertools.pairwise(ordered)
                   if high - low > 2 * resolution and (
                       known[low].kind != known[high].kind
                       or abs(known[high].worst.real - known[low].worst.real)
                       > REFINE_CHANGE_PER_S)]
        if not middles:
            break
        new_times, new_rows = rows_at(np.array(middles))
        fresh = [k for k, t in enumerate(new_times) if float(t) not in known]
        if not fresh:
            break
        evaluate(new_times[fresh], new_rows[fresh])
    ordered = sorted(known)
    worst = np.array([known[t].worst for t in ordered], dtype=np.complex128)
    kinds = [known[t].kind for t in ordered]
    result = WindowSweep(np.array(ordered), worst.real.copy(), worst, kinds,
                         drift_threshold_s)
    result.unstable = _intervals(ordered, kinds, UNSTABLE)
    result.drift = _intervals(ordered, kinds, DRIFT)
    doubling = [known[t].time_to_double_s for t in ordered if known[t].kind == DRIFT]
    result.min_drift_time_to_double_s = min(d for d in doubling if d is not None) \
        if doubling else None
    return result


def _intervals(times: list[float], kinds: list[str], kind: str) -> list[Interval]:
    found: list[Interval] = []
    start: float | None = None
    for index, (t, k) in enumerate(zip(times, kinds, strict=True)):
        if k == kind and start is None:
            start = t
        if start is not None and (index == len(times) - 1 or kinds[index + 1] != kind):
            found.append(Interval(start, t))
            start = None
    return found


def step7_window(spec: AnalysisSpec, model: FlightModel, delay: float,
                 dispersion: LoopDispersion | None = None) -> WindowSweep:
    """Step 7's loop (tables, the file's modes and filters, its actuator and ``delay``) over
    the window (``stability.window``); ``dispersion``: one campaign run's own loop."""
    file_rows = table_rows(spec, model)
    if dispersion is None:
        loop = SweptLoop(model.actuator, model.omega, model.zeta, delay, flex_array(spec))
        return sweep_window(loop, file_rows, base_times(spec, model), drift_threshold(spec))
    own = dispersion.actuator
    flex = flex_array(spec) if dispersion.flex is None else dispersion.flex
    run = dispersion

    def run_rows(times: FloatArray) -> tuple[FloatArray, FloatArray]:
        times, rows = file_rows(times)
        return times, np.ascontiguousarray(np.stack([run.row(r) for r in rows]))

    loop = SweptLoop(own.model, own.omega, own.zeta, own.delay, flex)
    return sweep_window(loop, run_rows, base_times(spec, model), drift_threshold(spec))


def flight_window(spec: AnalysisSpec, model: FlightModel) -> WindowSweep:
    """The loop the flights fly (the model's grid, ``flex``, actuator and delay) over the
    window: the six steps' veto."""
    loop = SweptLoop(model.actuator, model.omega, model.zeta, model.delay, model.flex)
    return sweep_window(loop, grid_rows(model), base_times(spec, model),
                        drift_threshold(spec), max(RESOLUTION_S, 0.5 * model.dt))


__all__ = ["Interval", "SweptLoop", "WindowSweep", "base_times", "drift_threshold",
           "eigenvalues_at", "fastest_rate", "flight_window", "grid_rows", "pade_order",
           "step7_window", "sweep_window", "table_rows"]
