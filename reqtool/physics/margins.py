"""Stability margins of a loop L(s) broken at one point, closed loop 1/(1 + L), from the
Nyquist criterion (units-free: rad/s, dB, degrees, s).

``loop_margins`` takes an ``OpenLoop`` (a real state space and a transport delay) and the
(ω, ζ) of the modes to report, and returns:

- the nominal verdict from the closed-loop eigenvalues (delay as a Padé approximant), one
  classification for every verdict (``closed_loop_poles.classify_poles``: stable, a slow
  drift, or unstable), and the Nyquist check: P open-loop poles right of the imaginary axis
  (eigenvalues of the state matrix), N clockwise encirclements of -1 (the exact delay), and
  Z = N + P, which must equal the number of unstable closed-loop eigenvalues; the scan is
  refined when they disagree, and ``nyquist_consistent`` is False when they still do;
- every phase crossover (∠L = -180° mod 360°, ω = 0 included when L(0) is finite, real and
  negative) and every gain crossover (|L| = 1) over the whole frequency range; none is
  dropped or given to a mode by a frequency window;
- the gain margins: at a phase crossover ω_p the loop gain k = 1/|L(jω_p)| puts a
  closed-loop pole at ±jω_p, where the number of unstable closed-loop poles changes; so
  ``gain_margin_high_db`` = 20 log₁₀ of the smallest such k > 1 and ``gain_margin_low_db``
  = -20 log₁₀ of the largest k < 1 (both positive; None: no such k, the margin is
  unbounded). Relative to the nominal count, so a drifting loop has margins too;
- the phase margin: at a gain crossover ω_c, PM_c = 180° + ∠L(jω_c) wrapped to
  (-180°, 180°]; a phase change e^(∓j|PM_c|) puts a closed-loop pole at ±jω_c, so
  ``phase_margin_deg`` = min |PM_c| over all gain crossovers (a lag when PM_c > 0, a lead
  when PM_c < 0);
- the delay margin: a delay adds only lag, ω_c·Δτ, so the extra delay that brings crossover
  c to -180° is (PM_c taken in [0°, 360°))/ω_c; ``delay_margin_s`` the least over all;
- the symmetric disk margin (skew 0, as python-control's ``disk_margins`` and MATLAB's
  ``diskmargin``): α = 1 / max_ω |S - T|/2 = 1 / max_ω |1 - L| / (2|1 + L|); the loop keeps
  its pole count for every gain f in the disk whose real-axis ends are
  (1 - α/2)/(1 + α/2) and (1 + α/2)/(1 - α/2): ``disk_gain_margin_db`` = 20 log₁₀ of the
  latter (None for α ≥ 2), ``disk_phase_margin_deg`` = 2·atan(α/2);
- per mode (ω_n, ζ): ``peak_omega``, the local maximum of |L| inside its half-power band
  widened for the grid, ω_n·(1 ± ``mode_band(ζ)``), never the rigid roll-off outside it;
  ``gain_margin_db`` = -20 log₁₀ |L| there; ``stabilised`` "gain" when |L| < 1 there,
  "phase" otherwise, with ``phase_margin_deg`` the least |PM| of the gain crossovers that
  bound the |L| > 1 region around the peak. The crossings on the mode's resonance (between
  the minima of |L| on either side of its peak) are marked with the mode's index, so that a
  caller can judge them by the mode's criteria; the margins above take every crossing.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from reqtool.physics import nyquist as nq
from reqtool.physics import open_loop as ol
from reqtool.physics.closed_loop_poles import (
    STABLE_TOLERANCE,
    UNSTABLE,
    PoleVerdict,
    classify_poles,
)
from reqtool.physics.open_loop import (
    MAX_PADE_ORDER,
    LoopResponse,
    OpenLoop,
    closed_loop_eigenvalues,
    pade_order_for,
    transmission_zeros_batch,
)

FloatArray = npt.NDArray[np.float64]
ComplexArray = npt.NDArray[np.complex128]

RELEVANT_GAIN = 0.2  # |L| above which the Padé approximant must be accurate
_BAND = np.linspace(-1.0, 1.0, 81)  # a mode's band, in units of its half-width


def mode_band(zeta: float) -> float:
    """Half-width of a mode's band, relative to ω_n: its half-power band ±ζ, doubled, plus
    0.2 % for the grid, at most ±15 % (far narrower than a rigid-body roll-off)."""
    return min(2.0 * zeta + 0.002, 0.15)


def wrap_phase_margin(phase_deg: float) -> float:
    """180° + phase wrapped into (-180°, 180°]."""
    value = (180.0 + phase_deg) % 360.0
    return value - 360.0 if value > 180.0 else value


@dataclass(frozen=True, slots=True)
class PhaseCrossover:
    """∠L = -180° at ``omega`` (rad/s; 0 for L(0) < 0): the loop gain ``factor`` = 1/|L|
    puts a closed-loop pole there; ``mode``: index of the mode whose resonance it lies on."""

    omega: float
    factor: float
    mode: int | None = None

    @property
    def margin_db(self) -> float:
        """20 log₁₀ of the factor: > 0 above the nominal gain, < 0 below."""
        return 20.0 * math.log10(self.factor)


@dataclass(frozen=True, slots=True)
class GainCrossover:
    """|L| = 1 at ``omega`` (rad/s): ``phase_margin_deg`` = 180° + ∠L in (-180°, 180°],
    ``delay_margin_s`` the extra delay that brings it to -180°; ``mode`` as above."""

    omega: float
    phase_margin_deg: float
    delay_margin_s: float
    mode: int | None = None


@dataclass(slots=True)
class ModeMargin:
    omega: float  # the mode's natural frequency, rad/s
    zeta: float
    peak_omega: float  # the resonance: local maximum of |L| in the mode's band, rad/s
    gain_margin_db: float  # -20 log₁₀ |L(peak)|: < 0 when not gain-stabilised
    stabilised: str  # "gain" (|L| < 1 at the resonance) or "phase"
    phase_margin_deg: float | None  # phase-stabilised: least |PM| of its region's crossings
    crossings: list[float] = field(default_factory=list)  # those crossings, rad/s


@dataclass(slots=True)
class LoopMargins:
    """The margins of one loop (see the module's docstring); None where a margin does not
    exist (no crossing of that kind) or the nominal closed loop is unstable."""

    verdict: PoleVerdict
    eigenvalues: ComplexArray
    pade_order: int
    open_loop_unstable: int  # P
    closed_loop_unstable: int  # Z, from the eigenvalues
    encirclements: int | None  # N (clockwise, of -1); None if not resolved
    nyquist_consistent: bool
    phase_crossovers: list[PhaseCrossover] = field(default_factory=list)
    gain_crossovers: list[GainCrossover] = field(default_factory=list)
    gain_margin_low_db: float | None = None
    gain_margin_high_db: float | None = None
    phase_margin_deg: float | None = None
    crossover: float | None = None  # rad/s, of the phase margin
    delay_margin_s: float | None = None
    delay_crossover: float | None = None  # rad/s, of the delay margin
    disk_margin: float | None = None  # α
    disk_gain_margin_db: float | None = None
    disk_phase_margin_deg: float | None = None
    disk_omega: float | None = None  # rad/s, where |S - T| peaks
    modes: list[ModeMargin] = field(default_factory=list)
    scan: nq.Scan | None = None

    @property
    def has_margins(self) -> bool:
        """False when the nominal closed loop is unstable (not a drift): no margins."""
        return self.verdict.kind != UNSTABLE


def _count_unstable(values: ComplexArray) -> int:
    return int(np.count_nonzero(np.asarray(values).real > STABLE_TOLERANCE))


def _padded(values: list[ComplexArray]) -> ComplexArray:
    width = max((v.size for v in values), default=0)
    out = np.zeros((len(values), width), dtype=np.complex128)
    for i, v in enumerate(values):
        out[i, :v.size] = v
    return out


def _closed_loop_eigenvalues(response: ol.BatchResponse, orders: npt.NDArray[np.int64]
                             ) -> list[ComplexArray]:
    """Each loop's closed-loop eigenvalues at k = 1 (its delay as the Padé approximant of
    its order; ``closed_loop_matrix``), batched by order."""
    out: list[ComplexArray] = [np.zeros(0, dtype=np.complex128)] * len(response.loops)
    if response.order == 0:
        return [closed_loop_eigenvalues(loop, 1.0, int(order))
                for loop, order in zip(response.loops, orders, strict=True)]
    for order in np.unique(orders):
        rows = np.flatnonzero(orders == order)
        if order == 0:  # no delay: a - b c / (1 + d), as closed_loop_matrix
            denominator = 1.0 + response.d[rows]
            if np.any(np.abs(denominator) < 1e-12):
                raise ValueError("algebraic loop: 1 + k·D = 0")
            matrices = response.a[rows] - (response.b[rows] @ response.c[rows]
                                           ) / denominator[:, None, None]
        else:
            matrices = np.stack([ol.closed_loop_matrix(response.loops[i], 1.0, int(order))
                                 for i in rows])
        for i, values in zip(rows, np.linalg.eigvals(matrices), strict=True):
            out[i] = np.asarray(values, dtype=np.complex128)
    return out


def _nominal(response: ol.BatchResponse, data: nq.Scans, floors: npt.NDArray[np.int64]
             ) -> tuple[list[ComplexArray], npt.NDArray[np.int64], npt.NDArray[np.int64],
                        FloatArray]:
    """Per loop: closed-loop eigenvalues, the Padé order used, Z and N (NaN: unresolved)."""
    starts = data.starts
    strong = np.where(np.abs(data.value) >= RELEVANT_GAIN, data.omega, -np.inf)
    relevant = np.maximum.reduceat(strong, starts[:-1])
    relevant = np.where(np.isfinite(relevant), relevant, data.omega[starts[:-1]])
    orders = np.array([max(int(floor), pade_order_for(float(delay), float(w)))
                       if delay > 0 else 0 for floor, delay, w in zip(
                           floors, response.delay, relevant, strict=True)], dtype=np.int64)
    eigenvalues = _closed_loop_eigenvalues(response, orders)
    if len(response.loops) == 1:  # one loop: its own count (the same arithmetic)
        single = nq.encirclements(_view(response), data.one(0), STABLE_TOLERANCE)
        count = np.array([math.nan if single is None else float(single)])
    else:
        count = nq.encirclements_batch(response, data, STABLE_TOLERANCE)
    unstable = np.array([_count_unstable(v) for v in eigenvalues], dtype=np.int64)
    return eigenvalues, orders, unstable, count


def _view(response: ol.BatchResponse) -> LoopResponse:
    view = LoopResponse.__new__(LoopResponse)
    view.loop, view.batch, view.poles = response.loops[0], response, response.poles[0]
    return view


def loop_margins(loop: OpenLoop, modes: Sequence[tuple[float, float]] = (),
                 drift_time_to_double_s: float = math.inf, disk: bool = True) -> LoopMargins:
    """The margins of L (``OpenLoop``) with the (ω_n rad/s, ζ) of ``modes`` to report; a
    real unstable closed-loop pole whose time to double is at least
    ``drift_time_to_double_s`` (s) is a drift (``classify_poles``); ``disk`` False skips the
    disk margin (a search that judges criteria only). ``loop_margins_batch`` of one loop."""
    return loop_margins_batch([loop], [modes], [drift_time_to_double_s], disk)[0]


def loop_margins_batch(loops: Sequence[OpenLoop], modes: Sequence[Sequence[tuple[float,
                                                                              float]]],
                       drift_time_to_double_s: Sequence[float], disk: bool = True
                       ) -> list[LoopMargins]:
    """``loop_margins`` of many loops at once (a campaign's runs × frozen times): the
    eigen-decompositions, scans, counts, crossings and resonances of every loop as batched
    array operations; loop i's result is the one ``loop_margins`` gives it alone."""
    out: list[LoopMargins | None] = [None] * len(loops)
    for order in sorted({loop.order for loop in loops}):
        rows = [i for i, loop in enumerate(loops) if loop.order == order]
        for start in range(0, len(rows), BATCH):
            part = rows[start:start + BATCH]
            found = _margins([loops[i] for i in part], [modes[i] for i in part],
                             [drift_time_to_double_s[i] for i in part], disk)
            for i, result in zip(part, found, strict=True):
                out[i] = result
    return [result for result in out if result is not None]


BATCH = 256  # loops per batch: the scans of 256 loops of order 12 take about 30 MB


def _margins(loops: list[OpenLoop], modes: list[Sequence[tuple[float, float]]],
             drifts: list[float], disk: bool) -> list[LoopMargins]:
    response = ol.BatchResponse(loops)
    zero_values = _padded(transmission_zeros_batch(response))
    data = nq.scan_batch(response, zero_values)
    poles_unstable = np.count_nonzero(response.poles.real > STABLE_TOLERANCE, axis=1)
    eigenvalues, orders, unstable, count = _nominal(response, data,
                                                    np.zeros(len(loops), dtype=np.int64))
    scans = [data.one(k) for k in range(len(loops))]
    redo = np.flatnonzero(np.isnan(count) | (count + poles_unstable != unstable))
    if redo.size:
        # refine: a denser grid and, with a delay, a higher Padé order
        sub = ol.BatchResponse([loops[i] for i in redo])
        dense = nq.scan_batch(sub, zero_values[redo], 3 * nq.POINTS_PER_DECADE,
                              2 * nq.REFINE_PASSES)
        floors = np.where(sub.delay > 0, np.minimum(MAX_PADE_ORDER, orders[redo] + 4), 0)
        values, new_orders, new_unstable, new_count = _nominal(sub, dense, floors)
        for j, i in enumerate(redo):
            scans[i], eigenvalues[i] = dense.one(j), values[j]
            orders[i], unstable[i], count[i] = new_orders[j], new_unstable[j], new_count[j]
        data = nq.Scans.of(scans)
    results = []
    for k in range(len(loops)):
        n = None if math.isnan(count[k]) else int(count[k])
        p = int(poles_unstable[k])
        results.append(LoopMargins(classify_poles(eigenvalues[k], drifts[k]), eigenvalues[k],
                                   int(orders[k]), p, int(unstable[k]), n,
                                   n is not None and n + p == int(unstable[k]), scan=scans[k]))
    peaks = _mode_peaks(response, modes)
    with_margins = [k for k, r in enumerate(results) if r.has_margins]
    _crossings(results, with_margins, data, response, modes, peaks)
    for k, result in enumerate(results):
        if not result.has_margins:  # no margins; each mode's |L| at its resonance
            result.modes = [_mode_margin(omega, zeta, peak, gain, [])
                            for (omega, zeta), (peak, gain, _) in zip(
                                modes[k], peaks[k], strict=True)]
    if disk and with_margins:
        _disk(results, with_margins, data, response)
    return results


def _hills(data: nq.Scans, loop: npt.NDArray[np.int64], peaks: FloatArray
           ) -> tuple[FloatArray, FloatArray]:
    """For each resonance peak (rad/s; NaN: none) of loop ``loop[i]``, the minima of |L|
    either side of it on its scan (NaN for none)."""
    magnitude = np.abs(data.value)
    starts = data.starts
    size = magnitude.size
    index = np.arange(size)
    first = starts[data.loop]
    last = starts[data.loop + 1] - 1
    # left: walk down while |L| does not rise to the left; stops at its segment's start
    stop_left = index == first
    stop_left[1:] |= magnitude[:-1] > magnitude[1:]
    last_stop = np.maximum.accumulate(np.where(stop_left, index, -1))
    stop_right = index == last
    stop_right[:-1] |= magnitude[1:] > magnitude[:-1]
    next_stop = np.minimum.accumulate(np.where(stop_right, index, size)[::-1])[::-1]
    low = np.full(peaks.size, math.nan)
    high = np.full(peaks.size, math.nan)
    ok = np.isfinite(peaks)
    if not ok.any():
        return low, high
    own = loop[ok]
    begin, end = starts[own], starts[own + 1]
    where = np.array([begin[j] + np.searchsorted(data.omega[begin[j]:end[j]], peaks[ok][j])
                      for j in range(own.size)], dtype=np.int64)
    left = np.clip(where - 1, begin, end - 1)
    right = np.clip(where, begin, end - 1)
    low[ok] = data.omega[last_stop[left]]
    high[ok] = data.omega[next_stop[right]]
    return low, high


def _owner(omega: float, hills: list[tuple[float, float]]) -> int | None:
    for index, (low, high) in enumerate(hills):
        if low < omega < high:
            return index
    return None


def _crossings(results: list[LoopMargins], rows: list[int], data: nq.Scans,
               response: ol.BatchResponse, modes: list[Sequence[tuple[float, float]]],
               peaks: list[list[tuple[float, float, bool]]]) -> None:
    if not rows:
        return
    mode_loop = np.array([k for k in rows for _ in peaks[k]], dtype=np.int64)
    mode_peak = np.array([p[0] if p[2] else math.nan for k in rows for p in peaks[k]])
    low, high = _hills(data, mode_loop, mode_peak)
    hills: dict[int, list[tuple[float, float]]] = {k: [] for k in rows}
    for k, a, b in zip(mode_loop, low, high, strict=True):
        hills[int(k)].append((float(a), float(b)))
    wanted = np.zeros(len(results), dtype=np.bool_)
    wanted[rows] = True
    keep = wanted[data.loop]
    subset = nq.Scans(data.loop[keep], data.omega[keep], data.value[keep], data.at_zero)
    gain_loop, gain_at, phase_loop, phase_at = nq.crossings_batch(subset, response)
    gain_values = response.jw(gain_at, gain_loop)
    phase_values = response.jw(phase_at, phase_loop)
    gain_starts = np.searchsorted(gain_loop, np.arange(len(results) + 1))
    phase_starts = np.searchsorted(phase_loop, np.arange(len(results) + 1))
    for k in rows:
        result, own = results[k], hills[k]
        g0, g1 = gain_starts[k], gain_starts[k + 1]
        p0, p1 = phase_starts[k], phase_starts[k + 1]
        found = [PhaseCrossover(float(w), 1.0 / abs(complex(v)), _owner(float(w), own))
                 for w, v in zip(phase_at[p0:p1], phase_values[p0:p1], strict=True)]
        zero = complex(data.at_zero[k])
        if not math.isnan(zero.real) and zero.real < 0.0:
            found.insert(0, PhaseCrossover(0.0, 1.0 / abs(zero.real)))
        result.phase_crossovers = found
        above = [c.factor for c in found if c.factor > 1.0]
        below = [c.factor for c in found if c.factor < 1.0]
        result.gain_margin_high_db = 20.0 * math.log10(min(above)) if above else None
        result.gain_margin_low_db = -20.0 * math.log10(max(below)) if below else None
        crossings = []
        for w, v in zip(gain_at[g0:g1], gain_values[g0:g1], strict=True):
            margin = wrap_phase_margin(math.degrees(math.atan2(v.imag, v.real)))
            lag = margin % 360.0
            crossings.append(GainCrossover(float(w), margin, math.radians(lag) / float(w),
                                           _owner(float(w), own)))
        result.gain_crossovers = crossings
        if crossings:
            worst = min(crossings, key=lambda c: abs(c.phase_margin_deg))
            result.phase_margin_deg, result.crossover = abs(worst.phase_margin_deg), \
                worst.omega
            late = min(crossings, key=lambda c: c.delay_margin_s)
            result.delay_margin_s, result.delay_crossover = late.delay_margin_s, late.omega
        for (omega, zeta), (peak, gain, _) in zip(modes[k], peaks[k], strict=True):
            result.modes.append(_mode_margin(omega, zeta, peak, gain, crossings))


def _mode_peaks(response: ol.BatchResponse, modes: list[Sequence[tuple[float, float]]]
                ) -> list[list[tuple[float, float, bool]]]:
    """Per loop, per mode (ω of the largest interior local maximum of |L| in its band, |L|
    there, whether it is interior); the band's largest |L| when |L| has no local maximum
    inside (a resonance cancelled, e.g. by a notch on it). All modes of all loops at once."""
    owner = np.array([k for k, own in enumerate(modes) for _ in own], dtype=np.int64)
    if not owner.size:
        return [[] for _ in modes]
    omega = np.array([m[0] for own in modes for m in own], dtype=np.float64)
    width = np.array([mode_band(m[1]) for own in modes for m in own], dtype=np.float64)
    points = omega[:, None] * (1.0 + width[:, None] * _BAND[None, :])
    magnitude = np.abs(response.jw(points.reshape(-1), np.repeat(owner, _BAND.size))
                       ).reshape(points.shape)
    inner = magnitude[:, 1:-1]
    interior = (inner >= magnitude[:, :-2]) & (inner >= magnitude[:, 2:])
    has_interior = np.asarray(interior.any(axis=1), dtype=np.bool_)
    masked = np.where(interior, inner, -np.inf)
    best = np.where(has_interior, np.argmax(masked, axis=1) + 1, np.argmax(magnitude, axis=1))
    rows = np.arange(omega.size)
    centres, values = points[rows, best], magnitude[rows, best]
    if has_interior.any():  # an interior maximum, refined between its neighbours
        step = omega * width * (_BAND[1] - _BAND[0])
        zoom_owner = owner[has_interior]
        zoomed, found = nq.zoom_maxima(
            lambda w: np.abs(response.jw(w, np.repeat(zoom_owner, w.size // zoom_owner.size))),
            centres[has_interior], step[has_interior], 3)
        centres[has_interior], values[has_interior] = zoomed, found
    out: list[list[tuple[float, float, bool]]] = [[] for _ in modes]
    for j in range(omega.size):
        out[int(owner[j])].append((float(centres[j]), float(values[j]),
                                   bool(has_interior[j])))
    return out


def _mode_margin(omega: float, zeta: float, peak: float, gain: float,
                 crossings: list[GainCrossover]) -> ModeMargin:
    margin = -20.0 * math.log10(gain)
    if gain < 1.0:
        return ModeMargin(omega, zeta, peak, margin, "gain", None)
    below = [c for c in crossings if c.omega < peak]
    above = [c for c in crossings if c.omega > peak]
    bounds = ([max(below, key=lambda c: c.omega)] if below else []) + (
        [min(above, key=lambda c: c.omega)] if above else [])
    phase = min((abs(c.phase_margin_deg) for c in bounds), default=None)
    return ModeMargin(omega, zeta, peak, margin, "phase", phase, [c.omega for c in bounds])


def _disk(results: list[LoopMargins], rows: list[int], data: nq.Scans,
          response: ol.BatchResponse) -> None:
    """The symmetric disk margin: the peak of |1 - L| / (2|1 + L|), refined around the
    largest value of the scan (and L(0) when finite)."""
    def ratio(value: ComplexArray) -> FloatArray:
        return np.asarray(np.abs(1.0 - value) / (2.0 * np.abs(1.0 + value)),
                          dtype=np.float64)

    values = ratio(data.value)
    starts = data.starts
    best = np.array([starts[k] + int(np.argmax(values[starts[k]:starts[k + 1]]))
                     for k in rows], dtype=np.int64)
    first, last = starts[rows], starts[np.array(rows) + 1] - 1
    step = 0.5 * (data.omega[np.minimum(best + 1, last)] - data.omega[np.maximum(best - 1,
                                                                                first)])
    owner = np.array(rows, dtype=np.int64)
    centre, value = nq.zoom_maxima(
        lambda w: ratio(response.jw(w, np.repeat(owner, w.size // owner.size))),
        data.omega[best].copy(), step, 4)
    for j, k in enumerate(rows):
        result = results[k]
        peak, where = max((float(value[j]), float(centre[j])), (float(values[best[j]]),
                                                                float(data.omega[best[j]])))
        zero = complex(data.at_zero[k])
        if not math.isnan(zero.real):
            at_zero = float(ratio(np.array([zero]))[0])
            if at_zero > peak:
                peak, where = at_zero, 0.0
        alpha = 1.0 / peak
        result.disk_margin, result.disk_omega = alpha, where
        result.disk_phase_margin_deg = math.degrees(2.0 * math.atan(alpha / 2.0))
        if alpha < 2.0:
            result.disk_gain_margin_db = 20.0 * math.log10((1.0 + alpha / 2.0)
                                                           / (1.0 - alpha / 2.0))
