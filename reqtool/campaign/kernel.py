"""The campaign's batched evaluation: every sample of a chunk, its own grid, all cores.

Every flight goes through the one integrator, ``loop_integrator.fly``, on the shared grid
read with the sample's scale/offset of the dispersed columns and its drawn wind profile (the
grid is never copied). Per sample:

1. the superposition pair (factor 0 and 1, no saturation, no rate limit) in one batch of
   two (slices of the samples in threads, ``threads.over_slices``), and from it
   ``superposition.superpose``: the critical factor f*, ω_SR at f*, and at the sample's
   own factor f_s the demand max |β|, max |dβ/dt| and max |θ - θ_ref|;
2. where that is exact it is the result: the flown values at f_s when β stays below β_max,
   the error below the limit and the rate limit cannot act for f in [0, f_s] (then the
   saturated, rate-limited flight is the linear one);
3. otherwise flights, all samples needing one in one parallel batch: the saturated and
   rate-limited flight at f_s (loss of control, flown values); the unsaturated
   rate-limited one at f_s for the demand.

The critical factor and ω_SR are those of the nozzle angle flown without saturation and
without rate limit (the requirement the actuator must meet, not what a given limit allows),
so they are always the superposition's, exact. ``critical_by_search`` gives the critical
factor flown with the rate limit (the six steps' "with the rate limit" line) by the six
steps' bracketing search (``factor_search.first_crossings``), for any batch of samples.

A critical factor above the search's maximum (``criteria.wind_factor_search.max``) is
``inf``, "none up to the maximum", without ω_SR, as the six steps report it (their ``min``
starts only the bracketing searches; the superposition's critical factor ignores it in
both). A sample whose flight at factor 0 already leaves the attitude-error limit, its loop
stable at the screen times (below), has lost control without wind: it is a
``STATUS_LOST_CONTROL`` with no value (NaN, ``R_LINEAR_OK`` 0), so none enters a metric.
Unless the step is outside RK4's stability region for that sample's loop
(``step_too_coarse``): then, as a pair that blows up otherwise (a step too coarse for a
dispersed sample), the sample is a ``STATUS_BLOW_UP``: counted, none of its values used.

No value from a diverging flight (issue 17): a sample whose own closed loop is unstable at
one of the plan's screen times (``window_unstable``: the sample's loop, its delay as step 7's
Padé approximant, at the file's table rows, ends, the nominal sweep's worst times and every
``SCREEN_SPACING_S``; the eigenvalues of all samples compiled and in parallel, classified
by ``classify_poles``; a drift is no veto), or whose pair grows (the
integrator's divergence monitor, where the step is not too coarse), is ``RUN_UNSTABLE``: no
value, not flown further, counted apart (before a loss of control without wind, after a
blow-up).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt
from numba import njit

from reqtool.analyze.factor_search import first_crossings
from reqtool.analyze.stability_sweep import pade_order
from reqtool.physics import closed_loop_batch as cb
from reqtool.physics import flight_loads as fl
from reqtool.physics import loop_integrator as li
from reqtool.physics import pitch_loop as pl
from reqtool.physics import superposition as sp
from reqtool.physics.closed_loop_poles import STABLE_TOLERANCE, UNSTABLE, classify_poles
from reqtool.physics.records import Actuator, Coefficients, Flights, Outputs, Span
from reqtool.physics.step_limit import rk4_growth
from reqtool.physics.threads import over_slices

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]
BoolArray = npt.NDArray[np.bool_]

# Columns of the per-sample result.
(R_STATUS, R_MAX_BETA, R_FLOWN_MAX_BETA, R_CRITICAL, R_REQUIRED_RATE, R_FLOWN_RATE,
 R_FLOWN_ERROR, R_LINEAR_OK, R_UNSTABLE_TIME) = range(9)
N_RESULTS = 9
RUN_UNSTABLE = 3  # a status beside pitch_loop's flight statuses: no value (module docstring)
SATURATION_TOLERANCE = 1e-9  # |β| ≥ β_max·(1 - this) counts as reaching β_max
FROZEN_EVERY_S = 2.5  # the frozen times at which ``step_too_coarse`` checks a loop's modes
SCREEN_SPACING_S = 1.0  # at most this between the times ``window_unstable`` checks
SCREEN_BATCH = 512  # samples per batch of eigenvalues

_INF = math.inf


@dataclass(frozen=True, slots=True)
class Samples:
    """A chunk's samples as the kernels read them (SI/rad; one entry per sample)."""

    grid: FloatArray
    winds: FloatArray  # (K, grid rows)
    profiles: IntArray
    columns: IntArray
    scales: FloatArray  # (n, len(columns))
    offsets: FloatArray
    dt: float
    n_steps: int
    x0: FloatArray
    wind_factors: FloatArray
    beta_maxes: FloatArray
    rate_limits: FloatArray
    actuator: int
    omegas: FloatArray
    zetas: FloatArray
    delays: FloatArray  # s
    error_limit: float
    search: tuple[float, float, float, float]  # min, max, scan step, resolution
    flex: FloatArray = field(default_factory=pl.no_flex)  # bending modes, command filters
    # each sample's own flex (n, len(flex)) when modes or filters are dispersed; None: flex
    flexes: FloatArray | None = None
    # The nozzle load (flight_loads.load_parameters; empty: none) and, filled by
    # ``superposed_pairs``, each sample's loads of its critical-factor flight (n, N_LOADS).
    load: FloatArray = field(default_factory=lambda: np.empty(0))
    loads: FloatArray = field(default_factory=lambda: np.empty((0, fl.N_LOADS)))
    # the window check (``window_unstable``): grid rows, the drift threshold (s), the
    # nominal loop's fastest rate (rad/s, for the Padé order); no rows: no check
    screen_rows: IntArray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    drift_threshold_s: float = math.inf
    fastest: float = 1.0
    grid_start: float = 0.0  # s, the time of grid row 0


    def flex_rows(self) -> FloatArray:
        """(n or 1, len(flex)): each sample's flex, or the one every sample shares."""
        return self.flexes if self.flexes is not None else self.flex.reshape(1, -1)

    def flex_of(self, i: int) -> FloatArray:
        return self.flex if self.flexes is None else self.flexes[i]


@njit(cache=True, inline="always", error_model="numpy")
def _scaling(columns: IntArray, scales: FloatArray, offsets: FloatArray,
             ) -> tuple[FloatArray, FloatArray]:
    scale = np.ones(pl.N_COLUMNS)
    offset = np.zeros(pl.N_COLUMNS)
    for j in range(columns.size):  # the columns are distinct (one per dispersed input)
        scale[columns[j]] = scales[j]
        offset[columns[j]] = offsets[j]
    return scale, offset


@njit(cache=True, nogil=True, error_model="numpy")
def _pairs(start: int, stop: int, grid: FloatArray, winds: FloatArray, profiles: IntArray,
           columns: IntArray, scales: FloatArray, offsets: FloatArray, span: Span,
           x0: FloatArray, wind_factors: FloatArray, beta_maxes: FloatArray, actuator: int,
           omegas: FloatArray, zetas: FloatArray, delays: FloatArray, pair_status: FloatArray,
           superposed: FloatArray, flexes: FloatArray, load: FloatArray,
           loads: FloatArray) -> None:
    """Samples start..stop's pairs: ``pair_status[i]`` (1.0 if both flights flew without
    blowing up, the first step at which the divergence monitor fired in either, -1: never),
    its ``superpose`` values and, with a nozzle load, ``loads[i]`` of its critical-factor
    flight. Serial, without the GIL (``threads.over_slices`` runs slices in parallel)."""
    dt = span.dt
    trace = np.empty((span.n_steps + 1, 2, li.N_TRACE))
    summary = np.empty((2, li.N_SUMMARY))
    with_loads = load.size > 0  # then also each sample's critical-factor loads
    scratch = np.empty(fl.PAIR_SCRATCH * (span.n_steps + 1) if with_loads else 0)
    ideal = actuator == pl.ACTUATOR_IDEAL
    factors = np.array([0.0, 1.0])
    free = np.array([_INF, _INF])
    shared = flexes.shape[0] == 1  # every sample's flex, or the one they share
    for i in range(start, stop):
        scale, offset = _scaling(columns, scales[i], offsets[i])
        li.fly(Coefficients(grid=grid, wind=winds[profiles[i]], scale=scale, offset=offset),
               span, Flights(x0=x0, wind_factors=factors, beta_maxes=free, rate_limits=free,
                             error_limit=_INF),
               Actuator(model=actuator, omega=omegas[i], zeta=zetas[i], delay=delays[i]),
               flexes[0 if shared else i], Outputs(trace=trace, summary=summary))
        ok = (summary[0, li.S_STATUS] == pl.STATUS_OK
              and summary[1, li.S_STATUS] == pl.STATUS_OK)
        pair_status[i, 0] = 1.0 if ok else 0.0
        first, second = summary[0, li.S_DIVERGED], summary[1, li.S_DIVERGED]
        pair_status[i, 1] = first if second < 0 or 0 <= first < second else second
        last = int(min(summary[0, li.S_LAST], summary[1, li.S_LAST]))
        sp.superpose(trace, last, dt, beta_maxes[i], wind_factors[i], superposed[i])
        if with_loads:
            fl.pair_loads(trace, last, dt, superposed[i, sp.P_CRITICAL], ideal, load,
                          scratch, loads[i])


@njit(cache=True, nogil=True, error_model="numpy")
def _flights(start: int, stop: int, grid: FloatArray, winds: FloatArray, profiles: IntArray,
             columns: IntArray, scales: FloatArray, offsets: FloatArray, span: Span,
             x0: FloatArray, which: IntArray, factors: FloatArray, beta_maxes: FloatArray,
             rate_limits: FloatArray, error_limit: float, actuator: int, omegas: FloatArray,
             zetas: FloatArray, delays: FloatArray, summaries: FloatArray, flexes: FloatArray,
             ) -> None:
    """Flights start..stop: flight k of sample ``which[k]`` at ``factors[k]``,
    ``beta_maxes[k]``, ``rate_limits[k]`` (serial, without the GIL, as ``_pairs``)."""
    trace = np.empty((0, 1, 0))
    for k in range(start, stop):
        i = which[k]
        scale, offset = _scaling(columns, scales[i], offsets[i])
        li.fly(Coefficients(grid=grid, wind=winds[profiles[i]], scale=scale, offset=offset),
               span, Flights(x0=x0, wind_factors=factors[k:k + 1],
                             beta_maxes=beta_maxes[k:k + 1], rate_limits=rate_limits[k:k + 1],
                             error_limit=error_limit),
               Actuator(model=actuator, omega=omegas[i], zeta=zetas[i], delay=delays[i]),
               flexes[i if flexes.shape[0] > 1 else 0],
               Outputs(trace=trace, summary=summaries[k:k + 1]))


def fly_samples(s: Samples, which: IntArray, factors: FloatArray, beta_maxes: FloatArray,
                rate_limits: FloatArray) -> FloatArray:
    """One flight per entry (sample ``which[k]``), in parallel: (len(which), N_SUMMARY)."""
    summaries = np.empty((which.size, li.N_SUMMARY))
    span = Span(dt=float(s.dt), n_steps=int(s.n_steps))
    which = np.ascontiguousarray(which, dtype=np.int64)
    factors = np.ascontiguousarray(factors, dtype=np.float64)
    beta_maxes = np.ascontiguousarray(beta_maxes, dtype=np.float64)
    rate_limits = np.ascontiguousarray(rate_limits, dtype=np.float64)
    flexes = s.flex_rows()
    over_slices(lambda start, stop: _flights(
        start, stop, s.grid, s.winds, s.profiles, s.columns, s.scales, s.offsets, span, s.x0,
        which, factors, beta_maxes, rate_limits, s.error_limit, s.actuator, s.omegas,
        s.zetas, s.delays, summaries, flexes), which.size)
    return summaries


def superposed_pairs(s: Samples) -> tuple[BoolArray, FloatArray, IntArray]:
    """Whether each sample's pair flew without blowing up, its ``superpose`` values, and
    the first step at which its divergence monitor fired (-1: never)."""
    n = s.wind_factors.size
    pair_status = np.empty((n, 2))
    superposed = np.empty((n, sp.N_SUPERPOSED))
    loads = s.loads if s.load.size and s.loads.shape == (n, fl.N_LOADS) else np.empty(
        (0, fl.N_LOADS))
    span = Span(dt=float(s.dt), n_steps=int(s.n_steps))
    flexes = s.flex_rows()
    load = s.load if loads.shape[0] else np.empty(0)
    over_slices(lambda start, stop: _pairs(
        start, stop, s.grid, s.winds, s.profiles, s.columns, s.scales, s.offsets, span, s.x0,
        s.wind_factors, s.beta_maxes, s.actuator, s.omegas, s.zetas, s.delays, pair_status,
        superposed, flexes, load, loads), n)
    return pair_status[:, 0] == 1.0, superposed, pair_status[:, 1].astype(np.int64)


def critical_by_search(s: Samples, which: IntArray) -> tuple[FloatArray, FloatArray, BoolArray]:
    """The critical factor of samples ``which`` flown unsaturated with their rate limit
    (bracketing search, upper end), ω_SR there, and whether a flight blew up."""
    blew = np.zeros(which.size, dtype=bool)
    position = {int(sample): k for k, sample in enumerate(which)}

    def reaches(samples: IntArray, factors: FloatArray) -> BoolArray:
        summary = fly_samples(s, samples, factors, np.full(samples.size, _INF),
                              s.rate_limits[samples])
        failed = summary[:, li.S_STATUS] == pl.STATUS_BLOW_UP
        for sample in samples[failed]:
            blew[position[int(sample)]] = True
        limit = s.beta_maxes[samples] * (1 - SATURATION_TOLERANCE)
        return np.asarray((summary[:, li.S_MAX_BETA] >= limit) | failed, dtype=bool)

    low, high, scan, resolution = s.search
    _, hi = first_crossings(reaches, which, low, high, scan, resolution)
    rate = np.full(which.size, math.nan)
    found = np.flatnonzero(np.isfinite(hi) & ~blew)
    if found.size:
        summary = fly_samples(s, which[found], hi[found], np.full(found.size, _INF),
                              s.rate_limits[which[found]])
        rate[found] = summary[:, li.S_MAX_RATE]
    critical = np.where(np.isfinite(hi), hi, _INF)
    return critical, rate, blew


def step_too_coarse(s: Samples, which: IntArray) -> BoolArray:
    """Whether the step lies outside RK4's stability region (|R(λ·dt)| > 1) on a mode λ that
    the loop itself damps (Re λ ≤ 0), for sample ``which[k]``'s loop frozen every
    ``FROZEN_EVERY_S`` (no delay, no saturation): its flights' divergence is then numerical,
    whatever attitude error it reached first. ``flight.check_stability`` refuses such a
    step up front for the file's own inputs; a dispersed sample can still cross it."""
    rows = np.arange(0, s.grid.shape[0], max(1, 2 * round(FROZEN_EVERY_S / s.dt)))
    coarse = np.zeros(which.size, dtype=bool)
    for k, i in enumerate(which):
        scale, offset = _scaling(s.columns, s.scales[i], s.offsets[i])
        frozen = s.grid[rows] * scale + offset
        matrices = np.stack([pl.closed_loop_matrix(row, s.actuator, float(s.omegas[i]),
                                                   float(s.zetas[i]), s.flex_of(int(i)))
                             for row in frozen])
        modes = np.asarray(np.linalg.eigvals(matrices), dtype=np.complex128)
        damped = modes.real <= 0.0
        coarse[k] = bool(np.any(damped & (rk4_growth(modes * s.dt) > 1.0 + 1e-9)))
    return coarse


def window_unstable(s: Samples, which: IntArray) -> FloatArray:
    """The first screen time (s) at which sample ``which[k]``'s closed loop is unstable
    (``classify_poles``: not a drift), NaN where it is stable or only drifts at every one.

    The eigenvalues of every sample at every screen time come from ``closed_loop_batch.
    ring_eigenvalues`` (compiled, parallel), numpy's where that iteration did not converge.
    The verdict on a sample's eigenvalues at all its times together is the window's: a
    complex or fast real pole at any time is unstable there, slow real poles everywhere are
    a drift."""
    first = np.full(which.size, math.nan)
    rows = s.screen_rows
    if not rows.size or not which.size:
        return first
    times = s.grid_start + 0.5 * s.dt * rows
    orders = np.array([pade_order(float(s.delays[i]), max(s.fastest, float(s.omegas[i])))
                       for i in which], dtype=np.int64)
    n = pl.state_layout(s.actuator, s.flex).n_states
    for order in np.unique(orders):
        group = np.flatnonzero(orders == order)
        for chunk in range(0, group.size, SCREEN_BATCH):
            part = group[chunk:chunk + SCREEN_BATCH]
            samples = np.ascontiguousarray(which[part])
            values = np.empty((part.size, rows.size, n + order), dtype=np.complex128)
            cb.ring_eigenvalues(s.grid, rows, s.columns, s.scales, s.offsets, samples,
                                s.actuator, s.omegas, s.zetas, s.delays, int(order),
                                s.flex_rows(), values)
            failed = np.flatnonzero(np.isnan(values.real).any(axis=(1, 2)))
            if failed.size:  # the QR iteration did not converge: numpy's eigenvalues
                out = np.empty((failed.size, rows.size, n + order, n + order))
                cb.ring_matrices(s.grid, rows, s.columns, s.scales, s.offsets,
                                 samples[failed], s.actuator, s.omegas, s.zetas, s.delays,
                                 int(order), s.flex_rows(), out)
                values[failed] = np.linalg.eigvals(out)
            growing = np.flatnonzero(values.real.max(axis=(1, 2)) > STABLE_TOLERANCE)
            for k in growing:
                if classify_poles(values[k], s.drift_threshold_s).kind != UNSTABLE:
                    continue
                for t in range(rows.size):
                    if classify_poles(values[k, t], s.drift_threshold_s).kind == UNSTABLE:
                        first[part[k]] = times[t]
                        break
    return first


def evaluate(s: Samples) -> FloatArray:
    """Every sample's results (n, N_RESULTS), SI/rad (see the module docstring)."""
    n = s.wind_factors.size
    if s.winds.ndim != 2 or s.winds.shape[1] != s.grid.shape[0] or s.profiles.shape != (n,):
        raise ValueError("winds must be (K, grid rows) and profiles one index per sample")
    if n and (s.profiles.min() < 0 or s.profiles.max() >= s.winds.shape[0]):
        raise ValueError("a profile index is outside the candidate winds")
    results = np.full((n, N_RESULTS), math.nan)
    pair_ok, sup, diverged = superposed_pairs(s)
    limits = s.rate_limits
    # Control lost without wind (an unstable loop: the factor-0 flight leaves the limit; it
    # does so long before a physical divergence reaches the blow-up bound, so even a pair
    # that later blew up): a loss of control, and no value of it means anything.
    # A step outside RK4's stability region for a sample's loop diverges too, and may cross
    # the limit first (or grow, for the divergence monitor): that is a numerical failure (a
    # blow-up), not a loss of control nor an unstable loop.
    lost_without_wind = sup[:, sp.P_NO_WIND_ERROR] > s.error_limit
    grows = diverged >= 0
    suspect = np.flatnonzero(lost_without_wind | grows)
    numerical = np.zeros(n, dtype=bool)
    numerical[suspect] = step_too_coarse(s, suspect)
    first_unstable = window_unstable(s, np.arange(n, dtype=np.int64))
    grow_time = s.grid_start + s.dt * diverged
    unstable = (np.isfinite(first_unstable) | grows) & ~numerical
    results[:, R_UNSTABLE_TIME] = np.where(np.isfinite(first_unstable), first_unstable,
                                           np.where(grows, grow_time, math.nan))
    lost_without_wind &= ~numerical & ~unstable
    stable = ~(lost_without_wind | unstable)
    pair_ok = pair_ok & ~numerical
    results[:, R_STATUS] = pl.STATUS_OK
    # The six steps' meaning: a critical factor beyond the search's maximum is "none up to
    # the maximum" (inf here; no ω_SR either).
    beyond = sup[:, sp.P_CRITICAL] > s.search[1]
    results[:, R_CRITICAL] = np.where(beyond, _INF, sup[:, sp.P_CRITICAL])
    results[:, R_REQUIRED_RATE] = np.where(beyond, math.nan, sup[:, sp.P_CRITICAL_RATE])
    results[:, R_MAX_BETA] = sup[:, sp.P_DEMAND]
    quiet_fs = sup[:, sp.P_ACTUATOR_RATE] <= limits
    linear_fs = (pair_ok & stable & quiet_fs
                 & (sup[:, sp.P_DEMAND] < s.beta_maxes * (1 - SATURATION_TOLERANCE))
                 & (sup[:, sp.P_ERROR] <= s.error_limit))
    results[:, R_LINEAR_OK] = linear_fs
    results[linear_fs, R_FLOWN_MAX_BETA] = sup[linear_fs, sp.P_DEMAND]
    results[linear_fs, R_FLOWN_RATE] = sup[linear_fs, sp.P_RATE]
    results[linear_fs, R_FLOWN_ERROR] = sup[linear_fs, sp.P_ERROR]
    blew = ~pair_ok & stable
    flown = np.flatnonzero(pair_ok & stable & ~linear_fs)
    summary = fly_samples(s, flown, s.wind_factors[flown], s.beta_maxes[flown],
                          limits[flown])
    results[flown, R_STATUS] = summary[:, li.S_STATUS]
    results[flown, R_FLOWN_MAX_BETA] = summary[:, li.S_MAX_BETA]
    results[flown, R_FLOWN_RATE] = summary[:, li.S_MAX_RATE]
    results[flown, R_FLOWN_ERROR] = summary[:, li.S_MAX_ERROR]
    blew[flown] |= summary[:, li.S_STATUS] == pl.STATUS_BLOW_UP
    demand = np.flatnonzero(pair_ok & stable & ~quiet_fs)  # the rate limit acts at f_s
    summary = fly_samples(s, demand, s.wind_factors[demand], np.full(demand.size, _INF),
                          limits[demand])
    results[demand, R_MAX_BETA] = summary[:, li.S_MAX_BETA]
    blew[demand] |= summary[:, li.S_STATUS] == pl.STATUS_BLOW_UP
    results[blew, R_STATUS] = pl.STATUS_BLOW_UP
    results[lost_without_wind, R_STATUS] = pl.STATUS_LOST_CONTROL
    results[unstable, R_STATUS] = RUN_UNSTABLE
    void = blew | lost_without_wind | unstable
    for column in range(1, N_RESULTS - 2):  # a blown-up or unstable sample: no value
        results[void, column] = math.nan
    return results
