"""Reproducible samples of the dispersed inputs and of the wind profile, run by run.

Sampling is counter-based so that run *i* always gets the same inputs, whatever the chunk
or worker that draws it: a Philox generator keyed by ``SeedSequence(seed)`` is advanced to
run *i*'s own block of counters (one block of four 64-bit words per four inputs), the words
become uniforms in (0, 1), then standard normals by the inverse normal CDF, then correlated
normals z = L·n with L·Lᵀ = C. A normal input takes δ = σ·z; a uniform input takes
δ = h·(2Φ(z) - 1) (Gaussian copula).

The wind profile a run flies (``dispersions.wind.profiles``) is drawn from a second Philox
stream of the same seed (``PROFILE_STREAM``), one counter per run: a uniform u of run i's
counter picks candidate k where the cumulative weights first exceed u·Σw. It is independent
of every other input, and adding or removing profiles leaves the other inputs' samples as
they were. The inputs' spreads and correlation factor come from
``reqtool.analyze.dispersions.dispersion_plan``.

A draw that puts a bounded input outside its physical range (``Parameter.bounds``: a
negative delay or frequency, a mode damping of 1 or more, a notch wider than its frequency;
``dispersions.BOUNDS``; a vehicle coefficient or gain taken across its schema's range at a
row flown or judged, ``dispersions.table_offset_bounds``) is redrawn: the run's whole vector of
inputs is drawn again from the stream (``REDRAW_STREAM``, k) for the k-th attempt,
counter-based as above, until every input is inside (rejection sampling: the joint
distribution truncated to the physical ranges, correlations kept inside them).
``sample_truncated`` returns how many draws each input caused to be redrawn, which the
campaign states; nothing is clipped.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from reqtool.analyze.dispersions import Parameter

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]

PROFILE_STREAM = 1  # SeedSequence spawn key of the wind-profile draw's own Philox stream
REDRAW_STREAM = 2  # attempt k of the redraws uses spawn key (REDRAW_STREAM, k)
MAX_ATTEMPTS = 200  # redraws of one run before the campaign gives up (a spread is refused
# at load when more than dispersions.MAX_TRUNCATED_SHARE of its draws fall outside)


def sample_profiles(seed: int, probabilities: FloatArray, start: int, stop: int) -> IntArray:
    """The candidate profile index of runs [start, stop): run i's comes from counter i of
    the seed's own profile stream, the same whatever ``start``; candidate k is drawn with
    probability ``probabilities[k]`` (one of zero is never drawn)."""
    generator = np.random.Philox(key=philox_key(seed, PROFILE_STREAM))
    generator.advance(start)  # one counter (four words) per run; the first word is used
    raw = generator.random_raw((stop - start) * 4).reshape(stop - start, 4)[:, 0]
    uniform = ((raw >> np.uint64(11)).astype(np.float64) + 0.5) * 2.0**-53
    weights = np.asarray(probabilities, dtype=np.float64)
    cumulative = np.cumsum(weights)
    index = np.searchsorted(cumulative, uniform * cumulative[-1], side="right")
    last = int(np.flatnonzero(weights > 0)[-1])  # u·Σw rounded up to Σw: the last drawable
    return np.asarray(np.minimum(index, last), dtype=np.int64)


def philox_key(seed: int, stream: int | tuple[int, ...] = 0) -> npt.NDArray[np.uint64]:
    """The Philox key of ``seed``'s stream 0 (the dispersed inputs) or of another stream
    (``PROFILE_STREAM``, (``REDRAW_STREAM``, k)): independent streams of one seed."""
    key = (stream,) if isinstance(stream, int) else stream
    sequence = (np.random.SeedSequence(seed) if key == (0,)
                else np.random.SeedSequence(seed, spawn_key=key))
    return np.asarray(sequence.generate_state(2, np.uint64), dtype=np.uint64)


def standard_normals(seed: int, start: int, stop: int, count: int,
                     stream: int | tuple[int, ...] = 0) -> FloatArray:
    """Independent N(0, 1) draws, (stop - start, count): row i is run start + i's, the same
    whatever ``start`` (counter-based Philox keyed by the seed and ``stream``)."""
    from scipy.special import ndtri

    block = max(1, math.ceil(count / 4))  # Philox counters per run (four words each)
    generator = np.random.Philox(key=philox_key(seed, stream))
    generator.advance(start * block)
    raw = generator.random_raw((stop - start) * block * 4).reshape(stop - start, block * 4)
    uniform = ((raw[:, :count] >> np.uint64(11)).astype(np.float64) + 0.5) * 2.0**-53
    return np.asarray(ndtri(uniform), dtype=np.float64)


def sample_deltas(parameters: list[Parameter], factor: FloatArray, seed: int, start: int,
                  stop: int, stream: int | tuple[int, ...] = 0) -> FloatArray:
    """δ of every parameter for runs [start, stop): (stop - start, len(parameters)), the
    first draw (before any redraw: ``sample_truncated``)."""
    from scipy.special import ndtr

    z = standard_normals(seed, start, stop, len(parameters), stream) @ factor.T
    deltas = np.empty_like(z)
    for j, parameter in enumerate(parameters):
        if parameter.distribution == "normal":
            deltas[:, j] = parameter.spread * z[:, j]
        else:
            deltas[:, j] = parameter.spread * (2.0 * ndtr(z[:, j]) - 1.0)
    return deltas


def sampled_values(parameters: list[Parameter], deltas: FloatArray) -> dict[str, FloatArray]:
    """What a user reads for each run: the table factor (×) or offset, or the scalar's value.
    Keys: ``name`` plus ``' ×'`` (relative table), ``' +'`` (absolute table) or nothing."""
    shown: dict[str, FloatArray] = {}
    for j, p in enumerate(parameters):
        if p.column is not None:
            shown[p.name + (" ×" if p.relative else " +")] = (
                1.0 + deltas[:, j] if p.relative else deltas[:, j])
        else:
            shown[p.name] = apply_scalar(p, deltas[:, j])
    return shown


def apply_scalar(parameter: Parameter, delta: FloatArray) -> FloatArray:
    """A scalar input's sampled values (inside its physical range once ``sample_truncated``
    has redrawn the draws outside it)."""
    value = parameter.nominal * (1.0 + delta) if parameter.relative else parameter.nominal + delta
    return np.asarray(value, dtype=np.float64)


def outside(parameters: list[Parameter], deltas: FloatArray) -> npt.NDArray[np.bool_]:
    """(runs, parameters): whether each draw puts its input outside its physical range (a
    notch's width at or above that run's notch frequency included)."""
    found = np.zeros(deltas.shape, dtype=np.bool_)
    values = {p.name: apply_scalar(p, deltas[:, j]) for j, p in enumerate(parameters)
              if p.column is None}
    for j, p in enumerate(parameters):
        if p.column is not None:
            # the table times 1 + δ (FACTOR_BOUNDS), or plus δ (table_offset_bounds)
            found[:, j] = ~p.inside(1.0 + deltas[:, j] if p.relative else deltas[:, j])
            continue
        found[:, j] = ~p.inside(values[p.name])
        if p.name.endswith(".notch.width"):
            frequency = values.get(p.name.removesuffix("width") + "frequency")
            if frequency is not None:
                found[:, j] |= values[p.name] >= frequency
    return found


def sample_truncated(parameters: list[Parameter], factor: FloatArray, seed: int, start: int,
                     stop: int) -> tuple[FloatArray, npt.NDArray[np.int64]]:
    """δ of every parameter for runs [start, stop), every input inside its physical range
    (a run with any outside is redrawn whole, attempt k from stream (REDRAW_STREAM, k)),
    and per parameter the number of draws redrawn because it was outside."""
    deltas = sample_deltas(parameters, factor, seed, start, stop)
    redraws = np.zeros(len(parameters), dtype=np.int64)
    bad = outside(parameters, deltas)
    rows: npt.NDArray[np.bool_] = np.asarray(bad.any(axis=1), dtype=np.bool_)
    attempt = 0
    while rows.any():
        attempt += 1
        if attempt > MAX_ATTEMPTS:
            still = np.asarray(bad[rows], dtype=np.bool_)
            names = ", ".join(p.name for j, p in enumerate(parameters) if still[:, j].any())
            raise ValueError(f"{names}: still outside the physical range after "
                             f"{MAX_ATTEMPTS} redraws of run {start + int(np.argmax(rows))}")
        redraws += bad[rows].sum(axis=0)
        fresh = sample_deltas(parameters, factor, seed, start, stop, (REDRAW_STREAM, attempt))
        deltas[rows] = fresh[rows]
        bad = outside(parameters, deltas) & rows[:, None]
        rows = np.asarray(bad.any(axis=1), dtype=np.bool_)
    return deltas, redraws
