"""The campaign's batched kernel: every sample of a chunk, its own grid, all cores.

Per sample (numba ``prange``): fly the loop without saturation, loss of control or rate
limit at wind factor 0 and 1 in one pass (``dual_flight.simulate_dual_wind``: the two
flights share every grid read, and the sample's scale/offset of the dispersed columns is
applied to each row as it is read, with the wind column taken from the sample's wind
profile, one of the campaign's pre-interpolated profiles, so the shared grid is never
copied), recording β(t) and the attitude error of both. The values are those of two
``pitch_loop.simulate`` flights on the copied, scaled grid (its wind column replaced by the
profile), to the last bit. Work arrays are allocated once per thread and chunk,
outside the parallel loop.

Unsaturated, the loop is linear in the wind factor (Eqs. 14-15, PI + rate law, linear
actuator, delay; RK4 of an affine system is affine), so for any factor f

    β(t; f) = β_0(t) + f·(β_1(t) - β_0(t))      (and likewise the attitude error)

exactly, up to rounding. That gives, from the two flights and without any search:

* the **critical wind factor** f* (step 4): the smallest f at which |β(t; f)| reaches β_max
  at some t, i.e. min over t of (±β_max - β_0)/(β_1 - β_0) on the side β moves to; until it
  touches β_max the saturated flight is the unsaturated one, so this is exactly what the
  six steps' scan and bisection bracket to their resolution;
* the **required slew rate** (step 5): max |dβ/dt| (backward differences) at f*;
* at the sample's own wind factor f_s: max |β| without saturation (the demand), and, when
  that demand stays below β_max and the error below the limit, the flown max |dβ/dt|, max
  attitude error and "control holds". Otherwise (saturation, loss of control, or a linear
  flight that blew up) a third, saturated flight at f_s gives them exactly (on a scaled
  copy of the grid in the thread's work array: the only copy, and only then).
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt
from numba import get_num_threads, njit, prange
from numba.np.ufunc.parallel import get_thread_id  # numba.get_thread_id, not in numba.__all__

from reqtool.physics import dual_flight as df
from reqtool.physics import pitch_loop as pl

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]

# Columns of the per-sample result.
(R_STATUS, R_MAX_BETA, R_FLOWN_MAX_BETA, R_CRITICAL, R_REQUIRED_RATE, R_FLOWN_RATE,
 R_FLOWN_ERROR, R_LINEAR_OK) = range(8)
N_RESULTS = 8

_INF = math.inf


@njit(cache=True)
def _scaled_grid(grid: FloatArray, wind: FloatArray, scale: FloatArray, offset: FloatArray,
                 g: FloatArray) -> None:
    """``g`` = the sample's grid: every column c is grid[:, c]·scale[c] + offset[c], with
    the wind column's values taken from ``wind`` (the sample's profile)."""
    for r in range(grid.shape[0]):
        for c in range(grid.shape[1]):
            value = wind[r] if c == pl.WIND else grid[r, c]
            g[r, c] = value * scale[c] + offset[c]


@njit(cache=True)
def _sample(grid: FloatArray, wind: FloatArray, columns: IntArray, scales: FloatArray,
            offsets: FloatArray, dt: float, n_steps: int, x0: FloatArray, wind_factor: float,
            beta_max: float, actuator: int, omega: float, zeta: float, delay_steps: int,
            error_limit: float, result: FloatArray, scale: FloatArray, offset: FloatArray,
            history: FloatArray, trace: FloatArray, g: FloatArray) -> None:
    """One sample. ``scale`` … ``g`` are the calling thread's scratch, overwritten."""
    scale[:] = 1.0
    offset[:] = 0.0
    for j in range(columns.size):  # the columns are distinct (one per dispersed input)
        scale[columns[j]] = scales[j]
        offset[columns[j]] = offsets[j]
    st0, st1, last = df.simulate_dual_wind(grid, wind, scale, offset, dt, n_steps, x0,
                                           actuator, omega, zeta, delay_steps, history,
                                           trace)
    critical = _INF
    for k in range(last + 1):
        b0 = trace[k, df.DUAL_BETA_0]
        bw = trace[k, df.DUAL_BETA_1] - b0
        if abs(b0) >= beta_max:
            critical = 0.0
            break
        if bw > 0.0:
            f = (beta_max - b0) / bw
        elif bw < 0.0:
            f = (-beta_max - b0) / bw
        else:
            continue
        if f < critical:
            critical = f
    fs = wind_factor
    max_beta = 0.0
    max_error = 0.0
    rate_fs = 0.0
    rate_critical = 0.0 if math.isfinite(critical) else math.nan
    for k in range(last + 1):
        b0 = trace[k, df.DUAL_BETA_0]
        bw = trace[k, df.DUAL_BETA_1] - b0
        beta = b0 + fs * bw
        if abs(beta) > max_beta:
            max_beta = abs(beta)
        e0 = trace[k, df.DUAL_ERROR_0]
        error = e0 + fs * (trace[k, df.DUAL_ERROR_1] - e0)
        if abs(error) > max_error:
            max_error = abs(error)
        if k > 0:
            p0 = trace[k - 1, df.DUAL_BETA_0]
            pw = trace[k - 1, df.DUAL_BETA_1] - p0
            rate = abs(beta - (p0 + fs * pw)) / dt
            if rate > rate_fs:
                rate_fs = rate
            if math.isfinite(critical):
                rate = abs((b0 + critical * bw) - (p0 + critical * pw)) / dt
                if rate > rate_critical:
                    rate_critical = rate
    linear_ok = st0 == pl.STATUS_OK and st1 == pl.STATUS_OK
    result[R_MAX_BETA] = max_beta
    result[R_CRITICAL] = critical
    result[R_REQUIRED_RATE] = rate_critical
    result[R_LINEAR_OK] = 1.0 if linear_ok else 0.0
    if linear_ok and max_beta < beta_max * (1.0 - 1e-9) and max_error <= error_limit:
        result[R_STATUS] = pl.STATUS_OK
        result[R_FLOWN_MAX_BETA] = max_beta
        result[R_FLOWN_RATE] = rate_fs
        result[R_FLOWN_ERROR] = max_error
        return
    _scaled_grid(grid, wind, scale, offset, g)
    status, _, mb, me, mr, _ = pl.simulate(g, dt, n_steps, x0, fs, beta_max, actuator, omega,
                                           zeta, delay_steps, _INF, error_limit, trace,
                                           False)
    result[R_STATUS] = status
    result[R_FLOWN_MAX_BETA] = mb
    result[R_FLOWN_RATE] = mr
    result[R_FLOWN_ERROR] = me


@njit(cache=True, parallel=True)
def _campaign_batch(grid: FloatArray, winds: FloatArray, profiles: IntArray,
                    columns: IntArray, scales: FloatArray, offsets: FloatArray, dt: float,
                    n_steps: int, x0: FloatArray, wind_factors: FloatArray,
                    beta_maxes: FloatArray, actuator: int, omegas: FloatArray,
                    zetas: FloatArray, delays: IntArray, error_limit: float,
                    results: FloatArray, threads: int) -> None:
    n = wind_factors.size
    max_delay = 0
    for i in range(n):
        max_delay = max(max_delay, delays[i])
    # One set of work arrays per thread (numba.get_thread_id() < threads), none in the loop.
    scale = np.empty((threads, pl.N_COLUMNS))
    offset = np.empty((threads, pl.N_COLUMNS))
    history = np.zeros((threads, 2, max_delay + 1))
    trace = np.empty((threads, n_steps + 1, df.N_DUAL))
    g = np.empty((threads, grid.shape[0], grid.shape[1]))  # pages touched only if needed
    for i in prange(n):
        t = get_thread_id()  # type: ignore[no-untyped-call]
        _sample(grid, winds[profiles[i]], columns, scales[i], offsets[i], dt, n_steps, x0,
                wind_factors[i], beta_maxes[i], actuator, omegas[i], zetas[i], delays[i],
                error_limit, results[i], scale[t], offset[t], history[t], trace[t], g[t])


def campaign_batch(grid: FloatArray, columns: IntArray, scales: FloatArray,
                   offsets: FloatArray, dt: float, n_steps: int, x0: FloatArray,
                   wind_factors: FloatArray, beta_maxes: FloatArray, actuator: int,
                   omegas: FloatArray, zetas: FloatArray, delays: IntArray,
                   error_limit: float, results: FloatArray, *,
                   winds: FloatArray | None = None, profiles: IntArray | None = None,
                   ) -> None:
    """Evaluate every sample: ``scales``/``offsets`` are (n, len(columns)) for the grid
    columns listed in ``columns``; scalars per sample; ``results`` (n, N_RESULTS), SI/rad.
    ``winds`` (K, grid rows) are the candidate wind profiles (unit factor, on the grid's
    half steps) and ``profiles`` (n) the one each sample flies, which replaces the grid's
    wind column; by default every sample flies the grid's own.

    Runs on numba's current thread count (``get_num_threads()`` is read here, not in the
    compiled loop, which would keep numba from caching it on disk)."""
    n = wind_factors.size
    if winds is None:
        winds = np.ascontiguousarray(grid[:, pl.WIND]).reshape(1, grid.shape[0])
    if profiles is None:
        profiles = np.zeros(n, dtype=np.int64)
    if winds.ndim != 2 or winds.shape[1] != grid.shape[0] or profiles.shape != (n,):
        raise ValueError("winds must be (K, grid rows) and profiles one index per sample")
    if n and (profiles.min() < 0 or profiles.max() >= winds.shape[0]):
        raise ValueError("a profile index is outside the candidate winds")
    _campaign_batch(grid, np.ascontiguousarray(winds, dtype=np.float64),
                    np.ascontiguousarray(profiles, dtype=np.int64), columns, scales, offsets,
                    dt, n_steps, x0, wind_factors, beta_maxes, actuator, omegas, zetas,
                    delays, error_limit, results, get_num_threads())
