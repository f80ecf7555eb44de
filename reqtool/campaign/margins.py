"""Step 7's margins per campaign run (``reqtool campaign --margins``, issue 17 item 6).

Each run's loop at step 7's frozen times is the file's (``analyze.stability.frozen_loops``:
the same coefficient rows, the file's modes and filters, its drift threshold) with the run's
own dispersed table columns (as the kernel scales them, ``closed_loop_batch.dispersed_row``),
modes and filters (its ``flex``) and actuator (bandwidth, damping, delay); its margins are
``analyze.stability.evaluate_point``'s (the Nyquist margins, no disk margin), judged by the
file's ``stability.criteria``. Per run: the least, over the frozen times, of the gain margins
below and above crossover, the phase margin, the delay margin and the modes' gain margins
(+inf where a margin is unbounded: no crossing of that kind), and whether the criteria hold
at every time. A run whose loop is unstable at a frozen time, or in its window (the kernel's
check, ``RUN_UNSTABLE``), or that blew up, has no margins (NaN: counted as undefined) and
does not meet the criteria.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from reqtool.analyze.flight import FlightModel
from reqtool.analyze.spec import AnalysisSpec
from reqtool.analyze.stability import (
    CRITERIA,
    ActuatorCase,
    FrozenLoop,
    StabilityPoint,
    evaluate_point,
    evaluate_points,
    flex_modes,
    frozen_loops,
)
from reqtool.analyze.stability_spec import StabilityCriteria, StabilitySpec
from reqtool.physics import closed_loop_batch as cb
from reqtool.physics import pitch_loop as pl

FloatArray = npt.NDArray[np.float64]
BoolArray = npt.NDArray[np.bool_]

# name -> (a larger value is worse, description), as ``stats.METRICS``
MARGIN_METRICS: dict[str, tuple[bool, str]] = {
    "gain_margin_low_db": (False, "step 7: least gain margin below crossover over the "
                                  "frozen times, the run's own loop (dB)"),
    "gain_margin_high_db": (False, "step 7: least gain margin above crossover (dB)"),
    "phase_margin_deg": (False, "step 7: least phase margin over every gain crossover (°)"),
    "delay_margin_s": (False, "step 7: least delay margin (s)"),
    "bending_gain_margin_db": (False, "step 7: least gain margin of the bending modes at "
                                      "their resonances (dB; < 0: not gain-stabilised)"),
}
MET = "margins_met"  # the counter of runs meeting every stability criterion at every time
# the counters of runs with margins that fail one criterion at some frozen time
FAILING = {key: f"{MET}.failing.{key}" for key in CRITERIA}


@dataclass(frozen=True, slots=True)
class MarginPlan:
    """Step 7's frozen loops of the file, as numbers (picklable)."""

    times: FloatArray
    rows: FloatArray  # (T, N_COLUMNS) coefficient rows at the frozen times
    flex: FloatArray  # the file's modes and filters (step 7 always has them)
    drift_time_to_double_s: float
    criteria: StabilityCriteria


def margin_plan(spec: AnalysisSpec, model: FlightModel) -> MarginPlan:
    loops = frozen_loops(spec, model)
    section = spec.stability or StabilitySpec()
    return MarginPlan(np.array([loop.time for loop in loops]),
                      np.ascontiguousarray(np.stack([loop.row for loop in loops])),
                      loops[0].flex, loops[0].drift_time_to_double_s, section.criteria)


def run_loops(mp: MarginPlan, columns: npt.NDArray[np.int64], scale: FloatArray,
              offset: FloatArray, flex: FloatArray | None) -> list[FrozenLoop]:
    """One run's frozen loops: its table columns scaled and offset, its flex (None: the
    file's)."""
    own = mp.flex if flex is None else flex
    loops = []
    for k, time in enumerate(mp.times):
        row = np.empty(pl.N_COLUMNS)
        cb.dispersed_row(mp.rows, k, columns, scale, offset, row)
        loops.append(FrozenLoop(float(time), row, own, flex_modes(own), mp.drift_time_to_double_s))
    return loops


def run_margins(mp: MarginPlan, loops: list[FrozenLoop], actuator: ActuatorCase
                ) -> tuple[dict[str, float], bool]:
    """One run's least margins over the frozen times and whether the criteria hold (NaN
    margins and False when its loop is unstable at a frozen time)."""
    return least_margins([evaluate_point(loop, actuator, mp.criteria, disk=False)
                          for loop in loops])


def least_margins(points: list[StabilityPoint]) -> tuple[dict[str, float], bool]:
    """The least margins of one run's frozen times (``run_margins``)."""
    if not all(p.has_margins for p in points):
        return dict.fromkeys(MARGIN_METRICS, math.nan), False

    def least(values: list[float | None]) -> float:
        return min((math.inf if v is None else v for v in values), default=math.inf)

    values = {
        "gain_margin_low_db": least([p.gain_margin_low_db for p in points]),
        "gain_margin_high_db": least([p.gain_margin_high_db for p in points]),
        "phase_margin_deg": least([p.phase_margin_deg for p in points]),
        "delay_margin_s": least([p.delay_margin_s for p in points]),
        "bending_gain_margin_db": least([m.gain_margin_db for p in points
                                         for m in p.bending]),
    }
    if not any(p.bending for p in points):
        values["bending_gain_margin_db"] = math.nan  # no modes: no such margin
    return values, all(p.criteria_met for p in points)


def chunk_margins(mp: MarginPlan, actuator_model: int, columns: npt.NDArray[np.int64],
                  scales: FloatArray, offsets: FloatArray, omegas: FloatArray,
                  zetas: FloatArray, delays: FloatArray, flexes: FloatArray | None,
                  valid: BoolArray, failing: dict[str, BoolArray] | None = None,
                  ) -> tuple[dict[str, FloatArray], BoolArray]:
    """The margins of every run of a chunk (NaN and not met where ``valid`` is False): the
    frozen loops of all its runs evaluated at once (``stability.evaluate_points``: the
    margins of step 7, in batches), then each run's least over its times. ``failing``, if
    given, receives per criterion (``FAILING``' names) whether each run with margins fails
    it at some frozen time."""
    n = valid.size
    metrics = {name: np.full(n, math.nan) for name in MARGIN_METRICS}
    met = np.zeros(n, dtype=np.bool_)
    if failing is not None:
        failing.update({name: np.zeros(n, dtype=np.bool_) for name in FAILING.values()})
    runs = np.flatnonzero(valid)
    cases: list[tuple[FrozenLoop, ActuatorCase]] = []
    for i in runs:
        actuator = ActuatorCase(actuator_model, float(omegas[i]), float(zetas[i]),
                                float(delays[i]))
        cases.extend((loop, actuator) for loop in run_loops(
            mp, columns, scales[i], offsets[i], None if flexes is None else flexes[i]))
    points = evaluate_points(cases, mp.criteria, disk=False)
    times = mp.times.size
    for j, i in enumerate(runs):
        own = points[j * times:(j + 1) * times]
        values, ok = least_margins(own)
        for name, value in values.items():
            metrics[name][i] = value
        met[i] = ok
        if failing is not None and all(p.has_margins for p in own):
            for key in set().union(*(p.failed for p in own)):
                failing[FAILING[key]][i] = True
    return metrics, met


__all__ = [
    "FAILING",
    "MARGIN_METRICS",
    "MET",
    "MarginPlan",
    "chunk_margins",
    "least_margins",
    "margin_plan",
    "run_loops",
    "run_margins",
]
