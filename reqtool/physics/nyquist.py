"""The frequency response of an open loop on a grid that resolves it, its crossings, and the
Nyquist count (units-free: rad/s).

``scan`` puts points where L(jω) changes: a logarithmic grid over the loop's poles and zeros,
dense clusters on every lightly damped pole and zero (a mode with ζ = 0.005 has a half-power
band of ±0.5 % of ω: ``CLUSTER`` steps of its own half-width |Re p| resolve it, however few
points per decade the base grid has), a linear tail that follows the delay's phase, then
adaptive bisection of every interval where the phase of L or of 1 + L turns by more than
``MAX_TURN`` or |L| changes by more than ``MAX_LOG_STEP`` (natural log), or where L moves
by more than half its distance to -1 (a chord that could hide an encirclement).

``crossings`` finds every sign change of ln|L| (gain crossovers) and of Im L on the
negative real axis (phase crossovers) on that grid and refines each on the exact L
(vectorised regula falsi). ``encirclements`` counts the clockwise encirclements N of -1 by
the Nyquist contour (the argument principle on the line Re s = σ₀ just right of the
imaginary axis, so that poles on the axis, the integrators, are passed on the right), for
the check Z = N + P.

Each works on a batch of loops at once (``BatchResponse``; ``Scans``: every loop's grid,
concatenated, loop by loop): a campaign's runs and step 7's one loop (a batch of one,
``scan``, ``crossings``, ``encirclements``) go through the same arithmetic.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from reqtool.physics.open_loop import BatchResponse, LoopResponse
from reqtool.physics.units import TWO_PI

FloatArray = npt.NDArray[np.float64]
ComplexArray = npt.NDArray[np.complex128]
BoolArray = npt.NDArray[np.bool_]
IntArray = npt.NDArray[np.int64]

POINTS_PER_DECADE = 60
LIGHT_DAMPING = 0.3  # poles and zeros below this damping get a cluster of points
CLUSTER = np.array([0.0, 0.1, 0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 3.0, 5.0, 8.0, 13.0, 20.0, 35.0,
                    60.0])
MAX_TURN = math.pi / 8  # rad of phase per interval, of L and of 1 + L
MAX_LOG_STEP = 0.25  # of ln|L| per interval
REFINE_PASSES = 14
BISECTIONS = 40


@dataclass(slots=True)
class Scan:
    """L(jω) on ``omega`` (rad/s, increasing, > 0); ``at_zero`` is L(0) when finite."""

    omega: FloatArray
    value: ComplexArray
    at_zero: complex | None


@dataclass(slots=True)
class Scans:
    """The scans of K loops, concatenated: point i belongs to loop ``loop[i]``, sorted by
    loop then ω; ``at_zero[k]`` is L_k(0), NaN when not finite."""

    loop: IntArray
    omega: FloatArray
    value: ComplexArray
    at_zero: ComplexArray

    @property
    def starts(self) -> IntArray:
        """Index of each loop's first point, and the total (K + 1)."""
        return np.asarray(np.searchsorted(self.loop, np.arange(self.at_zero.size + 1)),
                          dtype=np.int64)

    def one(self, k: int) -> Scan:
        starts = self.starts
        zero = complex(self.at_zero[k])
        return Scan(self.omega[starts[k]:starts[k + 1]].copy(),
                    self.value[starts[k]:starts[k + 1]].copy(),
                    None if math.isnan(zero.real) else zero)

    @staticmethod
    def of(scans: list[Scan]) -> Scans:
        sizes = [scan.omega.size for scan in scans]
        return Scans(np.repeat(np.arange(len(scans), dtype=np.int64), sizes),
                     np.concatenate([scan.omega for scan in scans]),
                     np.concatenate([scan.value for scan in scans]),
                     np.array([math.nan if scan.at_zero is None else scan.at_zero
                               for scan in scans], dtype=np.complex128))


def characteristic(values: ComplexArray) -> FloatArray:
    """The moduli of the non-zero poles or zeros (rad/s)."""
    size = np.abs(values)
    return np.asarray(size[size > 1e-9], dtype=np.float64)


def _logspaces(low: FloatArray, high: FloatArray, count: IntArray) -> tuple[IntArray,
                                                                          FloatArray]:
    """``np.logspace(log10(low_k), log10(high_k), count_k)`` of every k, concatenated."""
    loop = np.repeat(np.arange(count.size, dtype=np.int64), count)
    first = np.repeat(np.cumsum(count) - count, count)
    index = np.arange(loop.size) - first
    start, stop = np.log10(low), np.log10(high)
    step = (stop - start) / np.maximum(count - 1, 1)
    exponent = index * step[loop] + start[loop]
    last = index == count[loop] - 1
    exponent[last] = stop[loop[last]]
    return loop, np.asarray(10.0 ** exponent, dtype=np.float64)


def _sort_order(loop: IntArray, omega: FloatArray) -> IntArray:
    """The order that sorts points by loop, then ω."""
    return np.asarray(np.lexsort((omega, loop)), dtype=np.int64)


def base_grids(poles: ComplexArray, zeros: ComplexArray, delay: FloatArray,
               points_per_decade: int = POINTS_PER_DECADE) -> tuple[IntArray, FloatArray]:
    """The starting grid of each loop k (poles (K, n), zeros (K, m), 0 where absent):
    logarithmic from 1/100 of the slowest pole or zero to 20× the fastest, a cluster on
    each lightly damped one, and with a delay τ up to 2π/τ beyond (the delay's first phase
    crossover past the last pole, where |L| only falls: later crossovers have larger gain
    factors), in steps of at most π/(10τ) of its phase. Returns (loop, ω), sorted."""
    roots = np.concatenate([poles, zeros], axis=1)
    sizes = np.abs(roots)
    valid = sizes > 1e-9
    some = valid.any(axis=1)
    low = np.where(some, np.where(valid, sizes, np.inf).min(axis=1, initial=np.inf) / 100.0,
                   1e-3)
    high = np.where(some, np.where(valid, sizes, -np.inf).max(axis=1, initial=-np.inf)
                    * 20.0, 1e3)
    low = np.maximum(low, 1e-8)
    high = np.maximum(high, 10.0 * low)
    delayed = delay > 0.0
    safe = np.where(delayed, delay, 1.0)
    high = np.where(delayed, high + TWO_PI / safe, high)
    count = np.maximum(50, (points_per_decade * np.log10(high / low)).astype(np.int64))
    loops, omegas = _logspaces(low, high, count)
    parts_loop, parts = [loops], [omegas]
    light = valid & (roots.imag > 0.0) & ~(np.abs(roots.real) > LIGHT_DAMPING * sizes)
    if light.any():
        half = np.maximum(np.abs(roots.real), 1e-7 * sizes)[light]
        offsets = np.concatenate([-CLUSTER[:0:-1], CLUSTER])
        points = roots.imag[light][:, None] + offsets[None, :] * half[:, None]
        owner = np.broadcast_to(np.nonzero(light)[0][:, None], points.shape)
        keep = points > 0
        parts_loop.append(owner[keep])
        parts.append(points[keep])
    tail = delayed & (high * safe > 8.0)
    if tail.any():
        # where the logarithmic steps grow beyond π/(10τ) of the delay's phase
        first, step = 8.0 / safe[tail], math.pi / (10.0 * safe[tail])
        number = np.maximum(np.ceil((high[tail] - first) / step), 0).astype(np.int64)
        owner = np.repeat(np.nonzero(tail)[0], number)
        index = np.arange(owner.size) - np.repeat(np.cumsum(number) - number, number)
        where = np.repeat(np.arange(number.size), number)
        parts_loop.append(owner)
        parts.append(first[where] + index * step[where])
    loop = np.concatenate(parts_loop).astype(np.int64)
    omega = np.concatenate(parts).astype(np.float64)
    order = _sort_order(loop, omega)
    loop, omega = loop[order], omega[order]
    keep = np.ones(omega.size, dtype=np.bool_)
    keep[1:] = (loop[1:] != loop[:-1]) | (omega[1:] != omega[:-1])
    keep &= omega > 0
    return (np.asarray(loop[keep], dtype=np.int64),
            np.asarray(omega[keep], dtype=np.float64))


def base_grid(poles: ComplexArray, zeros: ComplexArray, delay: float,
              points_per_decade: int = POINTS_PER_DECADE) -> FloatArray:
    """``base_grids`` of one loop."""
    return base_grids(np.asarray(poles, dtype=np.complex128).reshape(1, -1),
                      np.asarray(zeros, dtype=np.complex128).reshape(1, -1),
                      np.array([delay]), points_per_decade)[1]


def _needs_points(value: ComplexArray, shift: complex = 1.0) -> BoolArray:
    """Intervals to bisect: L or shift + L turns too far, |L| changes too much, or L moves
    by more than half its distance to -shift."""
    ratio = value[1:] / value[:-1]
    one = shift + value
    turn = np.abs(np.angle(ratio)) > MAX_TURN
    turn |= np.abs(np.angle(one[1:] / one[:-1])) > MAX_TURN
    turn |= np.abs(np.log(np.abs(ratio))) > MAX_LOG_STEP
    turn |= np.abs(value[1:] - value[:-1]) > 0.5 * np.minimum(np.abs(one[1:]), np.abs(one[:-1]))
    return np.asarray(turn, dtype=np.bool_)


Evaluate = Callable[[FloatArray, IntArray], ComplexArray]


def refine_batch(loop: IntArray, omega: FloatArray, value: ComplexArray, evaluate: Evaluate,
                 passes: int = REFINE_PASSES) -> tuple[IntArray, FloatArray, ComplexArray]:
    """Bisect (geometrically when both ends are > 0) every interval of one loop that
    ``_needs_points`` marks, up to ``passes`` times, evaluating ``evaluate(ω, loop)`` at the
    new points only."""
    for _ in range(passes):
        with np.errstate(divide="ignore", invalid="ignore"):
            marked = _needs_points(value)
        marked &= (loop[1:] == loop[:-1]) & (omega[1:] - omega[:-1] > 1e-12 * omega[1:])
        if not marked.any():
            break
        left, right = omega[:-1][marked], omega[1:][marked]
        owner = loop[:-1][marked]
        middle = np.where(left > 0, np.sqrt(np.abs(left * right)), 0.5 * (left + right))
        new_values = evaluate(middle, owner)
        at = np.flatnonzero(marked) + 1  # each new point between its interval's ends
        loop = np.insert(loop, at, owner)
        omega = np.insert(omega, at, middle)
        value = np.insert(value, at, new_values)
    return loop, omega, value


def refine(omega: FloatArray, value: ComplexArray, evaluate: Callable[[FloatArray],
                                                                      ComplexArray],
           passes: int = REFINE_PASSES) -> tuple[FloatArray, ComplexArray]:
    """``refine_batch`` of one loop."""
    _, omega, value = refine_batch(np.zeros(omega.size, dtype=np.int64), omega, value,
                                   lambda w, _: evaluate(w), passes)
    return omega, value


def limits_at_zero(response: BatchResponse, low: FloatArray) -> ComplexArray:
    """L_k(0) when the limit ω -> 0 is finite (no pole of L at the origin), else NaN.

    Read at two frequencies far below the grid, not at ω = 0: poles of the state matrix at
    the origin that L does not see (an unobservable integrator, K_i = 0) make the modal
    form or the solve singular there although L is finite."""
    k = low.size
    near = response.jw(np.stack([low * 1e-4, low * 1e-5], axis=1).reshape(-1),
                       np.repeat(np.arange(k, dtype=np.int64), 2)).reshape(k, 2)
    with np.errstate(invalid="ignore"):
        finite = np.all(np.isfinite(near), axis=1) & ~(
            np.abs(near[:, 1]) > 1.01 * np.abs(near[:, 0]) + 1e-300)
        real = np.abs(near[:, 1].imag) <= 1e-3 * np.abs(near[:, 1])
    return np.asarray(np.where(finite & real, near[:, 1].real + 0j, math.nan),
                      dtype=np.complex128)


def limit_at_zero(response: LoopResponse, low: float) -> complex | None:
    """``limits_at_zero`` of one loop (None: not finite)."""
    value = complex(limits_at_zero(response.batch, np.array([low]))[0])
    return None if math.isnan(value.real) else value


def scan_batch(response: BatchResponse, zeros: ComplexArray,
               points_per_decade: int = POINTS_PER_DECADE,
               passes: int = REFINE_PASSES) -> Scans:
    """L_k(jω) of every loop on a grid that resolves it (``base_grids`` then
    ``refine_batch``); ``zeros`` (K, m), 0 where a loop has fewer."""
    loop, grid = base_grids(response.poles, zeros, response.delay, points_per_decade)
    loop, omega, value = refine_batch(loop, grid, response.jw(grid, loop), response.jw,
                                      passes)
    starts = np.searchsorted(loop, np.arange(response.poles.shape[0]))
    return Scans(loop, omega, value, limits_at_zero(response, omega[starts]))


def scan(response: LoopResponse, zeros: ComplexArray,
         points_per_decade: int = POINTS_PER_DECADE,
         passes: int = REFINE_PASSES) -> Scan:
    """L(jω) on a grid that resolves it (``scan_batch`` of one loop)."""
    return scan_batch(response.batch, np.asarray(zeros, dtype=np.complex128).reshape(1, -1),
                      points_per_decade, passes).one(0)


def refine_roots(function: Callable[[FloatArray], FloatArray], low: FloatArray,
                 high: FloatArray, iterations: int = BISECTIONS) -> FloatArray:
    """Roots of ``function`` (vectorised: element i of its result belongs to bracket i) in
    each bracket [low_i, high_i] with a sign change, by the Illinois variant of regula falsi
    (superlinear, never leaves the bracket), to a relative width of 1e-12."""
    a, b = low.astype(np.float64).copy(), high.astype(np.float64).copy()
    if a.size == 0:
        return a
    fa, fb = function(a), function(b)
    c = 0.5 * (a + b)
    side = np.zeros(a.size)
    for _ in range(iterations):
        active = (np.abs(b - a) > 1e-12 * np.abs(b)) & (fa != 0.0) & (fb != 0.0)
        if not active.any():
            break
        c = np.where(active, (a * fb - b * fa) / np.where(fb != fa, fb - fa, 1.0), c)
        c = np.where(active & ~((c > np.minimum(a, b)) & (c < np.maximum(a, b))),
                     0.5 * (a + b), c)
        fc = function(c)
        right = active & (np.sign(fc) == np.sign(fb))  # c replaces b
        left = active & ~right & (np.sign(fc) == np.sign(fa))  # c replaces a
        fa = np.where(right & (side == -1), 0.5 * fa, fa)
        fb = np.where(left & (side == 1), 0.5 * fb, fb)
        b, fb = np.where(right, c, b), np.where(right, fc, fb)
        a, fa = np.where(left, c, a), np.where(left, fc, fa)
        side = np.where(right, -1, np.where(left, 1, side))
        exact = active & (fc == 0.0)
        a, b = np.where(exact, c, a), np.where(exact, c, b)
    return np.asarray(np.where(np.abs(fa) < np.abs(fb), a, b), dtype=np.float64)


def crossings_batch(data: Scans, response: BatchResponse
                    ) -> tuple[IntArray, FloatArray, IntArray, FloatArray]:
    """Every ω > 0 (rad/s) where |L(jω)| = 1 (gain crossovers) and every ω > 0 where L(jω)
    is real and negative, ∠L = -180° mod 360° (phase crossovers), each refined on the
    exact L from a sign change on the scan (of ln|L|, of Im L / |L| with Re L < 0).
    Returns (loop, ω) of the gain crossovers, then of the phase crossovers, by loop and ω."""
    value = data.value
    log_gain = np.log(np.abs(value))
    sine = value.imag / np.abs(value)
    same = data.loop[1:] == data.loop[:-1]
    gain_index = np.nonzero((np.sign(log_gain[:-1]) * np.sign(log_gain[1:]) < 0) & same)[0]
    phase_index = np.nonzero((np.sign(sine[:-1]) * np.sign(sine[1:]) < 0)
                             & (value.real[:-1] + value.real[1:] < 0) & same)[0]
    index = np.concatenate([gain_index, phase_index])
    owner = data.loop[index]
    is_gain = np.arange(index.size) < gain_index.size

    def function(w: FloatArray) -> FloatArray:
        v = response.jw(w, owner)
        return np.asarray(np.where(is_gain, np.log(np.abs(v)), v.imag / np.abs(v)),
                          dtype=np.float64)

    roots = refine_roots(function, data.omega[index], data.omega[index + 1])
    gain, phase = roots[is_gain], roots[~is_gain]
    gain_loop, phase_loop = owner[is_gain], owner[~is_gain]
    if phase.size:
        negative = response.jw(phase, phase_loop).real < 0
        phase, phase_loop = phase[negative], phase_loop[negative]
    return (np.asarray(gain_loop, dtype=np.int64), np.asarray(gain, dtype=np.float64),
            np.asarray(phase_loop, dtype=np.int64), np.asarray(phase, dtype=np.float64))


def crossings(data: Scan, response: LoopResponse) -> tuple[FloatArray, FloatArray]:
    """``crossings_batch`` of one loop: (gain crossovers, phase crossovers), rad/s."""
    _, gain, _, phase = crossings_batch(Scans.of([data]), response.batch)
    return gain, phase


_ZOOM = np.linspace(-1.0, 1.0, 21)


def zoom_maxima(function: Callable[[FloatArray], FloatArray], centres: FloatArray,
                widths: FloatArray, passes: int = 4) -> tuple[FloatArray, FloatArray]:
    """Local maxima of ``function`` (real, vectorised) near each centre: each pass samples
    21 points across centre ± width, moves the centre to the best and narrows the width
    tenfold. Returns (arguments, values); no centre moves below zero."""
    centres = centres.astype(np.float64).copy()
    widths = widths.astype(np.float64).copy()
    values = function(centres)
    for _ in range(passes):
        points = np.maximum(centres[:, None] + widths[:, None] * _ZOOM[None, :], 0.0)
        found = function(points.reshape(-1)).reshape(points.shape)
        best = np.argmax(found, axis=1)
        rows = np.arange(centres.size)
        better = found[rows, best] > values
        centres = np.where(better, points[rows, best], centres)
        values = np.where(better, found[rows, best], values)
        widths = widths * 0.1
    return centres, values


def encirclements_batch(response: BatchResponse, data: Scans, sigma: float) -> FloatArray:
    """Clockwise encirclements N of -1 by each L_k along the line Re s = ``sigma`` (1/s,
    > 0, just right of the imaginary axis), so that Z = N + P counts the closed-loop poles
    and P the open-loop poles right of it. By the argument principle on 1 + L: the contour
    up that line and round the right half-plane (where a strictly proper L vanishes) gives
    Z - P = -(1/π)·Δ arg(1 + L(σ + jω)) for ω from 0 to ∞ (the lower half mirrors it).
    NaN when the count is not an integer (the grid did not resolve the curve)."""
    def evaluate(w: FloatArray, loop: IntArray) -> ComplexArray:
        return response.at(sigma + 1j * w, loop)

    # Below the scan's first point the shift σ matters (poles at the origin): points from
    # σ/10 up, refined; from there on σ changes L by a relative σ/ω < 1e-4, and the scan
    # already resolves 1 + L, so its values are used as they are.
    k = data.at_zero.size
    starts = data.starts
    low = data.omega[starts[:-1]]
    far = low > sigma * 10
    with np.errstate(divide="ignore"):
        number = np.where(far, np.maximum(4, (4 * np.log10(low / sigma)).astype(np.int64)
                                          + 1), 0)
    spaced_loop, spaced = _logspaces(np.full(k, sigma / 10.0), low, number)
    head_loop = np.insert(spaced_loop, np.cumsum(number) - number,
                          np.arange(k, dtype=np.int64))
    head_omega = np.insert(spaced, np.cumsum(number) - number, 0.0)
    head_loop, head_omega, head = refine_batch(head_loop, head_omega,
                                               evaluate(head_omega, head_loop), evaluate)
    below = head_omega != low[head_loop]  # the scan has the point at its first ω
    head_loop, head = head_loop[below], head[below]
    # each loop's head (all below its scan's first ω) before its scan
    at = starts[:-1][head_loop]
    loop = np.insert(data.loop, at, head_loop)
    value = np.insert(data.value, at, head)
    one = 1.0 + value
    same = loop[1:] == loop[:-1]
    turns = np.angle(one[1:] / one[:-1])
    last = np.searchsorted(loop, np.arange(1, k + 1)) - 1
    turned = np.bincount(loop[:-1][same], weights=turns[same], minlength=k) \
        - np.angle(one[last])
    count = -turned / math.pi
    with np.errstate(invalid="ignore"):
        bad = ~np.isfinite(count) | (np.abs(count - np.round(count)) > 0.05)
    return np.asarray(np.where(bad, math.nan, np.round(count)), dtype=np.float64)


def encirclements(response: LoopResponse, data: Scan, sigma: float) -> int | None:
    """``encirclements_batch`` of one loop (None: not resolved)."""
    count = float(encirclements_batch(response.batch, Scans.of([data]), sigma)[0])
    return None if math.isnan(count) else round(count)
