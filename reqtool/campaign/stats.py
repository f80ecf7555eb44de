"""Streaming campaign statistics in flat memory, mergeable exactly in any order.

Each metric keeps a fixed log-spaced histogram (``BINS_PER_DECADE`` bins per decade from
``LOW`` to ``HIGH``, plus an underflow bin holding zeros and an overflow bin), the exact min
and max, and a fixed-point integer sum for the mean. Counts and integer sums add exactly,
so the merged statistics are identical whatever the chunking, the number of workers or the
order in which chunks arrive. 10⁶ runs take the same memory as 10⁴.

A percentile q_p is read from the histogram at the bin holding the order statistic of rank
⌈p·n⌉ (geometric bin middle, clamped to [min, max]; relative error below
``RELATIVE_BIN_ERROR``). Its 95 % confidence interval is the distribution-free
order-statistic interval [X_(l), X_(u)] with l, u from Binomial(n, p) quantiles
(P(l <= B < u) >= 95 %), widened outwards to the bins' edges (so still >= 95 %). When n is
too small for a bound (l < 1 or u > n) the bound is None: "needs more runs".
The worst ``WORST`` runs of each metric are kept with their run index and sampled inputs.
Probabilities get a Clopper-Pearson (exact binomial) 95 % interval. Runs may also be
grouped (by the wind profile they fly): each group keeps its own sketches and counters
(``GroupStats``, about 0.3 MB each), merged as exactly as the whole.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import numpy.typing as npt

from reqtool.campaign.margins import FAILING, MARGIN_METRICS, MET

FloatArray = npt.NDArray[np.float64]

LOW, HIGH, BINS_PER_DECADE = 1e-4, 1e4, 1000
N_BINS = round(math.log10(HIGH / LOW) * BINS_PER_DECADE)
RELATIVE_BIN_ERROR = 10 ** (0.5 / BINS_PER_DECADE) - 1
FIXED_POINT = 2**20
WORST = 10
LEVELS = (0.003, 0.01, 0.1, 0.5, 0.9, 0.99, 0.997)
CONFIDENCE = 0.95


def level_name(level: float) -> str:
    """0.997 -> 'p99_7', 0.5 -> 'p50', 0.003 -> 'p0_3'."""
    return "p" + f"{100 * level:g}".replace(".", "_")


@dataclass(slots=True)
class Sketch:
    """Histogram of one non-negative metric; NaN values are counted apart."""

    counts: npt.NDArray[np.int64] = field(
        default_factory=lambda: np.zeros(N_BINS + 2, dtype=np.int64))
    minimum: float = math.inf
    maximum: float = -math.inf
    fixed_sum: int = 0  # Σ round(x·2²⁰) of finite values
    undefined: int = 0  # NaN values (not in the histogram)

    @property
    def count(self) -> int:
        return int(self.counts.sum())

    def add(self, values: FloatArray) -> None:
        values = np.asarray(values, dtype=np.float64)
        nan = np.isnan(values)
        self.undefined += int(nan.sum())
        values = values[~nan]
        if not values.size:
            return
        self.minimum = min(self.minimum, float(values.min()))
        self.maximum = max(self.maximum, float(values.max()))
        with np.errstate(divide="ignore", invalid="ignore"):
            position = np.floor(np.log10(np.maximum(values, 0.0) / LOW) * BINS_PER_DECADE)
        index = np.where(values < LOW, 0, np.where(values >= HIGH, N_BINS + 1,
                                                   np.clip(position, 0, N_BINS - 1) + 1))
        self.counts += np.bincount(index.astype(np.int64), minlength=N_BINS + 2)
        finite = values[np.isfinite(values)]
        clipped = np.clip(finite, -1e9, 1e9)
        self.fixed_sum += int(np.round(clipped * FIXED_POINT).astype(np.int64).sum(
            dtype=np.int64))

    def merge(self, other: Sketch) -> None:
        self.counts += other.counts
        self.minimum = min(self.minimum, other.minimum)
        self.maximum = max(self.maximum, other.maximum)
        self.fixed_sum += other.fixed_sum
        self.undefined += other.undefined

    def _edges(self, index: int) -> tuple[float, float]:
        if index == 0:
            return self.minimum, min(LOW, self.maximum)
        if index == N_BINS + 1:
            return max(HIGH, self.minimum), self.maximum
        low = LOW * 10 ** ((index - 1) / BINS_PER_DECADE)
        high = LOW * 10 ** (index / BINS_PER_DECADE)
        return max(low, self.minimum), min(high, self.maximum)

    def _bin_of_rank(self, rank: int) -> int:
        return int(np.searchsorted(np.cumsum(self.counts), rank))

    def order_statistic(self, rank: int) -> tuple[float, float]:
        """Bounds of the rank-th smallest value (1-based)."""
        return self._edges(self._bin_of_rank(rank))

    def percentile(self, level: float) -> dict[str, float | None]:
        """Estimate and 95 % CI of the ``level`` quantile."""
        n = self.count
        if n == 0:
            return {"value": None, "ci_low": None, "ci_high": None}
        rank = max(1, math.ceil(level * n))
        low, high = self.order_statistic(rank)
        value = math.sqrt(low * high) if low > 0 and math.isfinite(high) else low
        tail = (1.0 - CONFIDENCE) / 2
        lower_rank = binomial_quantile(tail, n, level)
        upper_rank = binomial_quantile(1.0 - tail, n, level) + 1
        ci_low = self.order_statistic(lower_rank)[0] if lower_rank >= 1 else None
        ci_high = self.order_statistic(upper_rank)[1] if upper_rank <= n else None
        return {"value": value, "ci_low": ci_low, "ci_high": ci_high}

    def mean(self) -> float | None:
        finite = self.count - int(self.counts[-1]) if self.maximum == math.inf else self.count
        return self.fixed_sum / FIXED_POINT / finite if finite else None

    def nbytes(self) -> int:
        return int(self.counts.nbytes) + 32


def binomial_quantile(q: float, n: int, p: float) -> int:
    """The q quantile of Binomial(n, p): the smallest k with P(B <= k) >= q (scipy's
    ``binom.ppf``, for 0 < q < 1), from ``scipy.special``'s binomial CDF (``bdtr``) and its
    inverse in k (``bdtrik``: a real k, then the integers next to it are checked).
    scipy.special is imported by the sampling already; scipy.stats, for two quantile
    functions, took 1.3-1.8 s of every campaign process (issue 21)."""
    from scipy.special import bdtr, bdtrik

    if p <= 0.0:
        return 0
    if p >= 1.0:
        return n
    k = min(n, max(0, math.ceil(float(bdtrik(q, n, p)))))
    while k > 0 and float(bdtr(k - 1, n, p)) >= q:
        k -= 1
    while k < n and float(bdtr(k, n, p)) < q:
        k += 1
    return k


def clopper_pearson(successes: int, trials: int) -> tuple[float, float]:
    """Exact binomial 95 % interval of a probability: the beta quantiles of Clopper and
    Pearson (1934), B(α/2; x, n - x + 1) and B(1 - α/2; x + 1, n - x), from
    ``scipy.special.betaincinv`` (the inverse regularised incomplete beta, which scipy's
    ``beta.ppf`` evaluates)."""
    from scipy.special import betaincinv

    if trials == 0:
        return 0.0, 1.0
    tail = (1.0 - CONFIDENCE) / 2
    low = 0.0 if successes == 0 else float(betaincinv(successes, trials - successes + 1, tail))
    high = 1.0 if successes == trials else float(
        betaincinv(successes + 1, trials - successes, 1.0 - tail))
    return low, high


@dataclass(frozen=True, slots=True)
class Case:
    """One run kept among the worst: its index, the metric value, all its results and its
    sampled inputs (so that ``reqtool analyze --case INDEX`` re-runs it)."""

    index: int
    value: float
    results: dict[str, float]
    inputs: dict[str, float]


@dataclass(slots=True)
class Worst:
    """The ``WORST`` runs with the highest (or lowest) value of one metric; ties by index."""

    highest: bool
    cases: list[Case] = field(default_factory=list)

    def _key(self, case: Case) -> tuple[float, int]:
        value = case.value if not math.isnan(case.value) else -math.inf
        return (-value if self.highest else value, case.index)

    def offer(self, cases: list[Case]) -> None:
        pool = [c for c in self.cases + cases if not math.isnan(c.value)]
        self.cases = sorted(pool, key=self._key)[:WORST]


# Metrics: name -> (worst direction is high?, description).
METRICS: dict[str, tuple[bool, str]] = {
    "max_deflection_deg": (True, "max |β| at the run's wind factor, without saturation "
                                 "(the deflection the vehicle asks for; step 2)"),
    "required_slew_rate_deg_s": (True, "max |dβ/dt| at the run's critical wind factor "
                                       "(step 5: the ω_SR this vehicle needs)"),
    "slew_rate_at_wind_deg_s": (True, "max |dβ/dt| flown at the run's wind factor, "
                                      "saturated at β_max"),
    "critical_wind_factor": (False, "wind factor at which max |β| first reaches β_max "
                                    "(step 4: a multiple of the design wind profile, "
                                    "not of the run's own wind)"),
    "max_attitude_error_deg": (True, "max |θ - θ_ref| flown at the run's wind factor"),
}
# The loads of a run's critical-factor flight, when the file has ``nozzle_load:``
# (``chunks.LOAD_METRICS``): their sketches are made when a chunk first brings them.
_LOADS = "of the run's critical-factor flight (one actuator, nozzle_load)"
OPTIONAL_METRICS: dict[str, tuple[bool, str]] = {
    "loads.peak_hinge_moment_knm": (True, f"peak hinge moment, kN·m, {_LOADS}"),
    "loads.peak_force_kn": (True, f"peak actuator force, kN, {_LOADS}"),
    "loads.rms_force_kn": (True, f"RMS actuator force, kN, {_LOADS}"),
    "loads.peak_speed_m_s": (True, f"peak actuator speed, m/s, {_LOADS}"),
    "loads.peak_power_kw": (True, f"peak actuator power, kW, {_LOADS}"),
    "loads.energy_kj": (True, f"positive mechanical work, kJ, {_LOADS}"),
    "loads.stroke_used_m": (True, f"actuator stroke used, m, {_LOADS}"),
    # step 7's margins per run (``margins.MARGIN_METRICS``), with ``campaign --margins``
    **MARGIN_METRICS,
}
ALL_METRICS = {**METRICS, **OPTIONAL_METRICS}
# lost_control_without_wind: the runs among lost_control whose flight without wind left the
# limit (their values enter no metric); no_critical_factor: the runs whose critical factor
# is above the search's maximum; unstable: the runs whose closed loop is unstable in the
# window or whose response grows (issue 17: no value of theirs enters a metric).
COUNTERS = ("lost_control", "saturated", "blew_up", "no_critical_factor",
            "lost_control_without_wind", "unstable")


def _metric_summary(name: str, sketch: Sketch) -> dict[str, Any]:
    return {"description": ALL_METRICS[name][1],
            "count": sketch.count, "undefined": sketch.undefined,
            "min": sketch.minimum if sketch.count else None,
            "max": sketch.maximum if sketch.count else None,
            "mean": sketch.mean(),
            "percentiles": {level_name(p): sketch.percentile(p) for p in LEVELS}}


def _probabilities(runs: int, counters: dict[str, int]) -> dict[str, Any]:
    """P(loss of control), P(saturation) and P(unstable loop), each over the runs that did
    not blow up (so the three add up: an unstable run is neither of the other two)."""
    flown = runs - counters["blew_up"]
    probabilities: dict[str, dict[str, Any]] = {}
    for name in ("lost_control", "saturated", "unstable") + ((MET,) if MET in counters else ()):
        low, high = clopper_pearson(counters[name], flown)
        probabilities[name] = {"count": counters[name], "runs": flown,
                               "probability": counters[name] / flown if flown else None,
                               "ci_low": low, "ci_high": high}
    if MET in counters:  # the runs with margins failing each criterion at some frozen time
        probabilities[MET]["failing"] = {key: counters.get(name, 0)
                                         for key, name in FAILING.items()}
    return probabilities


@dataclass(slots=True)
class GroupStats:
    """The sketches and counters of one group of runs (those flying one wind profile)."""

    runs: int = 0
    sketches: dict[str, Sketch] = field(
        default_factory=lambda: {name: Sketch() for name in METRICS})
    counters: dict[str, int] = field(default_factory=lambda: dict.fromkeys(COUNTERS, 0))

    def add(self, metrics: dict[str, FloatArray], flags: dict[str, Any]) -> None:
        self.runs += len(next(iter(metrics.values())))
        for name, values in metrics.items():
            self.sketches.setdefault(name, Sketch()).add(values)
        for name in (*COUNTERS, MET, *FAILING.values()):
            if name in flags:
                self.counters[name] = self.counters.get(name, 0) + int(
                    np.count_nonzero(flags[name]))

    def merge(self, other: GroupStats) -> None:
        self.runs += other.runs
        for name, sketch in other.sketches.items():
            self.sketches.setdefault(name, Sketch()).merge(sketch)
        for name, count in other.counters.items():
            self.counters[name] = self.counters.get(name, 0) + count

    def summary(self) -> dict[str, Any]:
        """Like ``CampaignStats.summary`` without the worst cases."""
        return {"runs": self.runs,
                "metrics": {name: _metric_summary(name, sketch)
                            for name, sketch in self.sketches.items()},
                "probabilities": _probabilities(self.runs, self.counters),
                "counters": dict(self.counters)}


@dataclass(slots=True)
class CampaignStats:
    """Everything a campaign keeps: per-metric sketches, counters and the worst cases, and
    per group of runs (``groups``, keyed by the group index; empty unless runs are grouped)
    their own sketches and counters."""

    runs: int = 0
    sketches: dict[str, Sketch] = field(
        default_factory=lambda: {name: Sketch() for name in METRICS})
    counters: dict[str, int] = field(default_factory=lambda: dict.fromkeys(COUNTERS, 0))
    worst: dict[str, Worst] = field(
        default_factory=lambda: {name: Worst(high) for name, (high, _) in METRICS.items()})
    lost_control_cases: list[int] = field(default_factory=list)  # first WORST indices
    groups: dict[int, GroupStats] = field(default_factory=dict)
    # the first WORST unstable runs: (index, from when (s): unstable or growing)
    unstable_cases: list[tuple[int, float]] = field(default_factory=list)
    # per bounded input: the draws redrawn because they fell outside its physical range
    redraws: dict[str, int] = field(default_factory=dict)

    def add(self, start: int, metrics: dict[str, FloatArray], flags: dict[str, Any],
            inputs: dict[str, FloatArray], groups: npt.NDArray[np.int64] | None = None,
            unstable_times: FloatArray | None = None,
            redraws: dict[str, int] | None = None) -> None:
        """Add runs start .. start + n - 1 (``metrics`` and ``flags`` arrays of length n);
        ``groups`` (length n) the group index of each run, if they are grouped;
        ``unstable_times`` (length n) from when each unstable run is unstable (s)."""
        n = len(next(iter(metrics.values())))
        self.runs += n
        for name, count in (redraws or {}).items():
            self.redraws[name] = self.redraws.get(name, 0) + count
        if groups is not None:
            for group in np.unique(groups):
                chosen = groups == group
                self.groups.setdefault(int(group), GroupStats()).add(
                    {k: v[chosen] for k, v in metrics.items()},
                    {k: np.asarray(v)[chosen] for k, v in flags.items()})
        for name, values in metrics.items():
            self.sketches.setdefault(name, Sketch()).add(values)
            high = ALL_METRICS[name][0]
            order = np.argsort(-values if high else values, kind="stable")
            chosen = [int(i) for i in order[:WORST] if not math.isnan(values[i])]
            self.worst.setdefault(name, Worst(high)).offer(
                [self._case(start, i, name, metrics, inputs) for i in chosen])
        for name in (*COUNTERS, MET, *FAILING.values()):
            if name in flags:
                self.counters[name] = self.counters.get(name, 0) + int(
                    np.count_nonzero(flags[name]))
        lost = np.flatnonzero(flags["lost_control"])[:WORST]
        self.lost_control_cases = sorted(self.lost_control_cases + [start + int(i)
                                                                    for i in lost])[:WORST]
        unstable = np.flatnonzero(flags["unstable"])[:WORST]
        self.unstable_cases = sorted(self.unstable_cases + [
            (start + int(i), float(unstable_times[i]) if unstable_times is not None
             else math.nan) for i in unstable])[:WORST]

    @staticmethod
    def _case(start: int, i: int, name: str, metrics: dict[str, FloatArray],
              inputs: dict[str, FloatArray]) -> Case:
        return Case(start + i, float(metrics[name][i]),
                    {k: float(v[i]) for k, v in metrics.items()},
                    {k: float(v[i]) for k, v in inputs.items()})

    def merge(self, other: CampaignStats) -> None:
        self.runs += other.runs
        for name, count in other.redraws.items():
            self.redraws[name] = self.redraws.get(name, 0) + count
        for name, sketch in other.sketches.items():
            self.sketches.setdefault(name, Sketch()).merge(sketch)
            self.worst.setdefault(name, Worst(ALL_METRICS[name][0])).offer(
                other.worst[name].cases)
        for name, count in other.counters.items():
            self.counters[name] = self.counters.get(name, 0) + count
        self.lost_control_cases = sorted(self.lost_control_cases
                                         + other.lost_control_cases)[:WORST]
        self.unstable_cases = sorted(self.unstable_cases + other.unstable_cases)[:WORST]
        for group, stats in other.groups.items():
            self.groups.setdefault(group, GroupStats()).merge(stats)

    def nbytes(self) -> int:
        """Bytes of the sketches: fixed, whatever the number of runs (a fixed amount more
        per group)."""
        return sum(s.nbytes() for s in self.sketches.values()) + sum(
            s.nbytes() for g in self.groups.values() for s in g.sketches.values())

    def kept_cases(self) -> int:
        """Runs kept with their inputs: at most WORST per metric plus WORST lost-control."""
        return sum(len(w.cases) for w in self.worst.values()) + len(self.lost_control_cases)

    def summary(self) -> dict[str, Any]:
        """JSON-ready: per metric the percentiles with CIs, mean, min, max; probabilities.
        (The groups' summaries: ``group_summary``.)"""
        metrics: dict[str, Any] = {}
        for name, sketch in self.sketches.items():
            metrics[name] = {
                **_metric_summary(name, sketch),
                "worst": [{"case": c.index, "value": c.value, "results": c.results,
                           "inputs": c.inputs} for c in self.worst[name].cases],
            }
        return {"runs": self.runs, "metrics": metrics,
                "probabilities": _probabilities(self.runs, self.counters),
                "counters": dict(self.counters),
                "redraws": dict(self.redraws),
                "lost_control_cases": list(self.lost_control_cases),
                "unstable_cases": [{"case": i, "from_s": t if math.isfinite(t) else None}
                                   for i, t in self.unstable_cases]}

    def group_summary(self, group: int) -> dict[str, Any]:
        """The summary of one group (no runs yet: an empty one)."""
        return self.groups.get(group, GroupStats()).summary()
