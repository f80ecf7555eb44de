"""One fixed-step RK4 integrator for a batch of pitch-loop flights (n flights × states).

Every flight of the tool goes through ``fly``: the six steps fly n = 1 (or the pair of wind
factors 0 and 1), the campaign flies each sample's superposition pair (factor 0 and 1,
unsaturated) and, where the loop is not provably linear, its saturated/rate-limited flights.
The model is ``pitch_loop.loop_rates`` (Eqs. 14-15, Fig. 2, the actuator): nothing of it is
restated here. The flights of a batch share the coefficient grid and the actuator model;
each has its own wind factor, β_max and rate limit.

What is exact and what is approximated (classical RK4, step h):

* the loop without delay or ideal-actuator rate limit is integrated continuously at every
  RK4 stage: global error O(h⁴);
* a transport delay τ (any value, not rounded to steps) reads the command history at every
  stage time t - τ. The history holds the controller's command at every half step: at step
  boundaries from the state, at mid steps from RK4's continuous extension of the step
  (x_k + h·(5k₁ + 4k₂ + 4k₃ - k₄)/24, order 3, known as soon as the step is taken). The
  delayed command is the cubic Lagrange interpolant of the four nearest half-step samples
  (``delay_stencil``; one fixed set of weights per flight, since every stage is shifted by
  the same τ), so the delayed loop is a delay differential equation solved to O(h⁴). Where
  t - τ lies past the last sample known (τ under 1.5 steps), the same cubic extrapolates
  from the four last samples (still O(h⁴)); a delay that is a whole number of half steps
  reads its sample exactly. The command before the start is the initial one, held;
* the ideal actuator's rate limit: each step is first integrated without it; if the nozzle
  angle would move more than rate_limit·h over the step, the step is redone with β on a ramp
  at ±rate_limit, until the ramp meets the command. Switching happens at step boundaries
  (an O(h) error in when the limit starts and stops acting); a limit that never acts
  changes nothing, to the last bit;
* the lagged actuators' rate limit and β_max act inside the rates (continuous clips).

Divergence monitor (``S_DIVERGED``, ``growing_oscillation``): on every flight ``fly``
records, the swings (peak to peak, between confirmed extrema) of the nozzle angle at the step
boundaries. An oscillation whose swings grow ``MONITOR_SWINGS`` times in a row at a steady
period (each half period within ``MONITOR_PERIOD_SPREAD`` of the first), to at least
``MONITOR_GROWTH`` times the swing before the run and at least ``MONITOR_FLOOR``, is a
diverging loop; the summary gets the step at which that is first seen (-1: never, or not
recorded). It only observes the trace, after the flight: the flight, its status and every
other value are those without it, and the step loop is not slowed. A forced response (a
gust, the wind's build-up) swings once or twice and decays; a stable loop never grows three
periods in a row.

Compiled with numba's numpy error model (a division by zero gives inf/NaN, which the blow-up
check catches, instead of a Python exception check in every division: 2.5x faster).

``fly`` scales the grid once per batch, ``grid[r, c]·scale[c] + offset[c]`` with the wind
column from ``wind[r]`` instead (the campaign's dispersions and drawn wind profiles) and 1/u
recomputed, into its own array: the caller's grid is never changed, and the flights of the
batch (the superposition pair) read their rows from it without copying one per step (which
took a third of a flight's time).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any, TypeVar, cast

import numpy as np
from numba import njit

from reqtool.physics.pitch_loop import (
    ACT_1,
    ACT_2,
    ACTUATOR_IDEAL,
    ACTUATOR_SECOND_ORDER,
    INV_U,
    N_COLUMNS,
    N_RIGID,
    OUT_ALPHA,
    OUT_BETA,
    OUT_BETA_CMD,
    OUT_ERROR,
    OUT_Q,
    OUT_THETA,
    OUT_W,
    OUT_WIND,
    STATUS_BLOW_UP,
    STATUS_LOST_CONTROL,
    STATUS_OK,
    THETA,
    THETA_REF,
    WIND,
    Z_INT,
    FloatArray,
    Q,
    U,
    W,
    actuator_states_of,
    clip,
    command_of,
    flex_sizes,
    rates,
)
from reqtool.physics.records import (
    Actuator,
    Coefficients,
    Commands,
    FlexSizes,
    Flights,
    Inputs,
    Limits,
    Outputs,
    Scratch,
    Span,
)

_Function = TypeVar("_Function", bound=Callable[..., Any])


def jit_without_refcount(function: _Function) -> _Function:
    """``njit`` (cached, numpy error model) for a function that allocates nothing, compiled
    without numba's reference counting of its arrays (``_nrt=False``, a flag numba's type
    stubs do not list)."""
    compiled = njit(cache=True, error_model="numpy", _nrt=False)  # type: ignore[call-overload]
    return cast(_Function, compiled(function))


# A state beyond this magnitude (SI units, rad) is treated as numerical blow-up.
BLOW_UP_BOUND = 1.0e9
# So is a nozzle command + actuator state above RUNAWAY_FLOOR (rad) that grows more than
# RUNAWAY_RATIO-fold per step on two consecutive steps: what an integration step outside
# RK4's stability region does (beyond any rigid-body pitch loop).
RUNAWAY_FLOOR = 1.0e-2
RUNAWAY_RATIO = 3.0

# The divergence monitor (module docstring): growing swings in a row, their total growth,
# the smallest swing (rad) that counts, the spread of the half periods, and the hysteresis
# (a reversal smaller than this share of the last swing, or than MONITOR_NOISE rad, is no
# extremum).
MONITOR_SWINGS = 6
MONITOR_GROWTH = 2.0
MONITOR_FLOOR = 1.0e-4
MONITOR_PERIOD_SPREAD = 1.5
MONITOR_HYSTERESIS = 0.05
MONITOR_NOISE = 1.0e-9

# Columns of the per-flight summary.
(S_STATUS, S_LAST, S_MAX_BETA, S_MAX_ERROR, S_MAX_RATE, S_MAX_COMMAND,
 S_MAX_ACTUATOR_RATE, S_DIVERGED) = range(8)
N_SUMMARY = 8
# Delay stencil (``delay_stencil``): per stage kind (step start, mid step, step end) the
# offset of its lowest sample from the step start's (in half steps), then 4 weights.
N_STAGE_KINDS, N_STENCIL = 3, 5
# Columns of a compact trace (3 columns): β, θ - θ_ref and dβ/dt (the lagged actuator's
# rate state/derivative; backward differences for the ideal one). A full trace has the
# N_OUTPUTS columns of pitch_loop.OUTPUT_NAMES.
TRACE_BETA, TRACE_ERROR, TRACE_RATE = range(3)
N_TRACE = 3
# Scratch arrays of the tail states per flight (see ``_fly_one``).
N_TAIL_ARRAYS = 7


@njit(cache=True, error_model="numpy")
def scaled_rows(grid: FloatArray, wind: FloatArray, scale: FloatArray, offset: FloatArray,
                out: FloatArray) -> None:
    """``out[r, c] = grid[r, c]·scale[c] + offset[c]``, the wind column from ``wind``, and
    the derived 1/u from the scaled u (u may be dispersed)."""
    for r in range(grid.shape[0]):
        for c in range(N_COLUMNS):
            out[r, c] = grid[r, c] * scale[c] + offset[c]
        out[r, WIND] = wind[r] * scale[WIND] + offset[WIND]
        out[r, INV_U] = 1.0 / out[r, U]


@njit(cache=True, inline="always", error_model="numpy")
def _stage(w: float, th: float, q: float, z: float, a1: float, a2: float, tail: FloatArray,
           row: FloatArray, wind_factor: float, given: bool, command: float,
           actuator: Actuator, limits: Limits, flex: FloatArray, sizes: FlexSizes,
           d_tail: FloatArray) -> tuple[float, float, float, float, float, float, float]:
    """One rates evaluation; the command is the controller's (or ``command`` if given)."""
    u = command if given else command_of(th, q, z, row, flex, sizes, tail)
    return rates(w, th, q, z, a1, a2, tail, row, Inputs(wind_factor=wind_factor, command=u),
                 actuator, limits, flex, sizes, d_tail)


@njit(cache=True, inline="always", error_model="numpy")
def _rk4(w: float, th: float, q: float, z: float, a1: float, a2: float, tail: FloatArray,
         r0: FloatArray, r1: FloatArray, r2: FloatArray, wind_factor: float,
         commands: Commands, actuator: Actuator, limits: Limits, flex: FloatArray,
         sizes: FlexSizes, dt: float, scratch: Scratch, mid: bool,
         ) -> tuple[float, float, float, float, float, float, float, float, float, float, float,
                    float, float, float]:
    """One RK4 step from (w, θ, q, z, act_1, act_2, tail): returns β at the step start, the
    six scalar states at the step end, their rates at the start (k1) and, when ``mid``, the
    controller's command at the mid step from RK4's continuous extension (else 0); the tail's
    new states go into ``scratch.tail_new`` and its k1 into ``scratch.k1``. ``commands.start``
    is always the command at the step's start (the caller has it: the controller's, the
    delayed one or the ramp's); ``commands.mid`` (both mid stages) and ``commands.end`` are
    used where ``commands.given``, else the controller's. ``sizes`` is ``flex_sizes(flex)``."""
    k1, k2, k3, k4, xs, tail_new = (scratch.k1, scratch.k2, scratch.k3, scratch.k4, scratch.xs,
                                    scratch.tail_new)
    given = commands.given
    n = tail.size
    half = 0.5 * dt
    beta, k1w, k1t, k1q, k1z, k1a, k1b = _stage(
        w, th, q, z, a1, a2, tail, r0, wind_factor, True, commands.start, actuator, limits,
        flex, sizes, k1)
    for j in range(n):
        xs[j] = tail[j] + half * k1[j]
    _, k2w, k2t, k2q, k2z, k2a, k2b = _stage(
        w + half * k1w, th + half * k1t, q + half * k1q, z + half * k1z, a1 + half * k1a,
        a2 + half * k1b, xs, r1, wind_factor, given, commands.mid, actuator, limits, flex,
        sizes, k2)
    for j in range(n):
        xs[j] = tail[j] + half * k2[j]
    _, k3w, k3t, k3q, k3z, k3a, k3b = _stage(
        w + half * k2w, th + half * k2t, q + half * k2q, z + half * k2z, a1 + half * k2a,
        a2 + half * k2b, xs, r1, wind_factor, given, commands.mid, actuator, limits, flex,
        sizes, k3)
    for j in range(n):
        xs[j] = tail[j] + dt * k3[j]
    _, k4w, k4t, k4q, k4z, k4a, k4b = _stage(
        w + dt * k3w, th + dt * k3t, q + dt * k3q, z + dt * k3z, a1 + dt * k3a,
        a2 + dt * k3b, xs, r2, wind_factor, given, commands.end, actuator, limits, flex,
        sizes, k4)
    sixth = dt / 6.0
    for j in range(n):
        tail_new[j] = tail[j] + sixth * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j])
    command_mid = 0.0
    if mid:  # b(1/2) = (5, 4, 4, -1)/24: the continuous extension of classical RK4
        c = dt / 24.0
        for j in range(n):
            xs[j] = tail[j] + c * (5.0 * k1[j] + 4.0 * k2[j] + 4.0 * k3[j] - k4[j])
        command_mid = command_of(
            th + c * (5.0 * k1t + 4.0 * k2t + 4.0 * k3t - k4t),
            q + c * (5.0 * k1q + 4.0 * k2q + 4.0 * k3q - k4q),
            z + c * (5.0 * k1z + 4.0 * k2z + 4.0 * k3z - k4z), r1, flex, sizes, xs)
    return (beta, w + sixth * (k1w + 2.0 * k2w + 2.0 * k3w + k4w),
            th + sixth * (k1t + 2.0 * k2t + 2.0 * k3t + k4t),
            q + sixth * (k1q + 2.0 * k2q + 2.0 * k3q + k4q),
            z + sixth * (k1z + 2.0 * k2z + 2.0 * k3z + k4z),
            a1 + sixth * (k1a + 2.0 * k2a + 2.0 * k3a + k4a),
            a2 + sixth * (k1b + 2.0 * k2b + 2.0 * k3b + k4b),
            k1w, k1t, k1q, k1z, k1a, k1b, command_mid)


@njit(cache=True, error_model="numpy")
def delay_stencil(delay: float, dt: float, stencil: FloatArray) -> None:
    """The history samples and weights that give the command at t - ``delay`` for each stage
    kind s of a step from t_k (0: t_k, 1: t_k + h/2, 2: t_k + h), into ``stencil``
    (N_STAGE_KINDS, N_STENCIL): the offset of the lowest of 4 consecutive half-step samples
    from t_k's, then their cubic Lagrange weights. Known at a step's stages are the samples
    up to t_k's; the 4 nearest of those around t - τ (extrapolating beyond t_k's when τ is
    shorter than that). A delay within 1e-9 of a whole number of half steps reads that one
    sample (weights 0, 0, 0, 1)."""
    r = delay / (0.5 * dt)  # τ in half steps
    nearest = float(round(r))
    if abs(r - nearest) <= 1e-9 * max(1.0, r):
        r = nearest
    for s in range(N_STAGE_KINDS):
        x = s - r  # where t - τ lies, in half steps from t_k
        if x == math.floor(x) and x <= 0.0:
            low = x - 3.0
            stencil[s, 1] = stencil[s, 2] = stencil[s, 3] = 0.0
            stencil[s, 4] = 1.0
        else:
            low = min(math.floor(x) + 2.0, 0.0) - 3.0
            for i in range(4):
                weight = 1.0
                for j in range(4):
                    if j != i:
                        weight *= (x - (low + j)) / (i - j)
                stencil[s, 1 + i] = weight
        stencil[s, 0] = low


@njit(cache=True, error_model="numpy")
def fly(coefficients: Coefficients, span: Span, flights: Flights, actuator: Actuator,
        flex: FloatArray, out: Outputs) -> int:
    """Integrate len(flights.wind_factors) flights of the closed loop over ``span.n_steps``
    steps of ``span.dt``.

    ``coefficients`` (``records.Coefficients``) are the coefficient grid on the half-step
    times (row 2k is step k's start), read as described in the module docstring; its wind
    profile (unit factor) times each flight's ``flights.wind_factors[i]`` is the wind.
    ``flights.beta_maxes[i]`` (rad) saturates the nozzle, ``flights.rate_limits[i]`` (rad/s)
    limits its rate (``inf`` for none). ``actuator.delay`` (s, ≥ 0, any value) is the
    transport delay of the command (module docstring). ``flights.x0`` is the initial state,
    its w relative to the air (α(t0) = x0[W]/u).

    A flight stops early when |θ - θ_ref| exceeds ``flights.error_limit`` (rad), the loss
    of control, or on numerical blow-up: a state not finite or beyond ``BLOW_UP_BOUND``, or
    the runaway growth described at ``RUNAWAY_RATIO`` (checked first). The others go on.

    ``out.trace`` (n_steps + 1, n, N_TRACE or N_OUTPUTS) receives per step boundary a
    compact or a full record of every flight (a (0, n, 0) array records nothing);
    ``out.summary`` (n, N_SUMMARY) the per-flight status, last step index, max |β|, max
    |θ - θ_ref|, max |dβ/dt| (backward differences), max |command at the actuator|, max
    actuator rate (the lagged actuator's rate at step boundaries; the differences for the
    ideal one) and, for a recorded flight, the step at which the divergence monitor fired on
    its β (-1: never, or nothing recorded).
    ``flex`` (``pitch_loop.flex_parameters``) adds the bending modes and command filters,
    whose states are part of ``x0``. Returns the last step index any flight reached.
    """
    grid, wind = coefficients.grid, coefficients.wind
    if grid.shape[1] != N_COLUMNS or wind.size != grid.shape[0]:
        raise ValueError("grid must have pitch_loop.N_COLUMNS columns, wind one row per grid row")
    n = flights.wind_factors.size
    n_act = actuator_states_of(actuator.model)
    tails = np.empty((N_TAIL_ARRAYS, flights.x0.size - N_RIGID - n_act))
    rows = np.empty((grid.shape[0], N_COLUMNS))
    scaled_rows(grid, wind, coefficients.scale, coefficients.offset, rows)
    delayed = actuator.delay > 0.0
    history = np.empty(2 * span.n_steps + 3 if delayed else 1)
    stencil = np.empty((N_STAGE_KINDS if delayed else 0, N_STENCIL))
    if delayed:
        delay_stencil(actuator.delay, span.dt, stencil)
    scratch = Scratch(tail=tails[0], tail_new=tails[1], k1=tails[2], k2=tails[3], k3=tails[4],
                      k4=tails[5], xs=tails[6], history=history, stencil=stencil)
    trace = out.trace
    last_any = 0
    column = TRACE_BETA if trace.shape[2] == N_TRACE else OUT_BETA
    for i in range(n):
        last = _fly_one(rows, span, flights, i, actuator, flex, out, scratch)
        if trace.shape[0] > 0:
            out.summary[i, S_DIVERGED] = growing_oscillation(trace, i, column, last)
        last_any = max(last_any, last)
    return last_any


@jit_without_refcount
def growing_oscillation(trace: FloatArray, i: int, column: int, last: int) -> int:
    """The divergence monitor (module docstring) on flight ``i``'s ``trace[:last + 1, i,
    column]`` (the nozzle angle β): the step at which its swings have grown
    ``MONITOR_SWINGS`` times in a row at a steady half period to ``MONITOR_GROWTH`` times the
    swing before and at least ``MONITOR_FLOOR``, or -1. An extremum is confirmed when the
    signal has turned back from it by more than the hysteresis; the turning threshold is
    kept beside the running extreme, so a step costs one or two comparisons."""
    rising = True
    extreme = last_extremum = trace[0, i, column]
    turn = extreme - MONITOR_NOISE
    known = False  # the first excursion's direction is not known yet
    extreme_step = last_step = chain = period = 0
    swing_before = base = 0.0
    for step in range(1, last + 1):
        x = trace[step, i, column]
        if rising:
            if x > extreme:
                extreme, extreme_step = x, step
                turn = x - max(MONITOR_NOISE, MONITOR_HYSTERESIS * swing_before)
                continue
            if x >= turn:
                continue
        else:
            if x < extreme:
                extreme, extreme_step = x, step
                turn = x + max(MONITOR_NOISE, MONITOR_HYSTERESIS * swing_before)
                continue
            if x <= turn:
                continue
        if not math.isfinite(x):
            return -1
        # the signal has turned back: ``extreme`` is an extremum, closing a swing
        swing = abs(extreme - last_extremum)
        half_period = extreme_step - last_step
        if not known or swing <= swing_before:
            chain = 0
        elif chain > 0 and (half_period * MONITOR_PERIOD_SPREAD >= period
                            and half_period <= MONITOR_PERIOD_SPREAD * period):
            chain += 1
        else:  # a new run of growing swings, at this half period
            chain, period = 1, half_period
            base = swing_before if swing_before > 0.0 else swing
        if (chain >= MONITOR_SWINGS and swing >= MONITOR_FLOOR
                and swing >= MONITOR_GROWTH * base):
            return step
        known = True
        swing_before = swing
        last_extremum, last_step = extreme, extreme_step
        rising = not rising
        extreme, extreme_step = x, step
        margin = max(MONITOR_NOISE, MONITOR_HYSTERESIS * swing)
        turn = x - margin if rising else x + margin
    return -1


@jit_without_refcount
def _fly_one(rows: FloatArray, span: Span, flights: Flights, i: int, actuator: Actuator,
             flex: FloatArray, out: Outputs, scratch: Scratch) -> int:
    """Flight ``i`` of ``fly``: the rigid body's and the actuator's states in locals, the
    tail of bending/filter states in ``fly``'s ``scratch`` arrays (``records.Scratch``; when
    delayed, its ``stencil`` and command ``history``), the coefficient rows read in
    place from ``rows`` (``fly``'s scaled grid). Compiled without numba's reference
    counting (``_nrt=False``: it allocates nothing), which would otherwise cost an atomic
    increment and decrement per array per rates call, three quarters of the time of a
    flight."""
    dt, n_steps = span.dt, span.n_steps
    x0, error_limit = flights.x0, flights.error_limit
    wf = flights.wind_factors[i]
    limits = Limits(beta_max=flights.beta_maxes[i], rate_limit=flights.rate_limits[i])
    bm, rl = limits.beta_max, limits.rate_limit
    model = actuator.model
    trace, summary = out.trace, out.summary
    stencil, history = scratch.stencil, scratch.history
    n_act = actuator_states_of(model)
    base = N_RIGID + n_act
    nt = x0.size - base
    sizes = flex_sizes(flex)  # decoded once, not at every rates call
    compact = trace.shape[2] == 3
    record = trace.shape[0] > 0
    tail, tail_new = scratch.tail, scratch.tail_new
    for j in range(nt):
        tail[j] = x0[base + j]
    r0 = r1 = r2 = rows[0]  # the coefficient rows at the step's start, middle and end
    delayed = stencil.shape[0] > 0
    ideal_limited = model == ACTUATOR_IDEAL and math.isfinite(rl)
    tracking = True
    ramp = 0.0  # ideal actuator, rate-limited: β while on the ramp
    previous_beta = 0.0
    size_1 = 0.0
    growth = 0
    max_beta = 0.0
    max_error = 0.0
    max_step = 0.0  # max |Δβ| over a step; max |dβ/dt| = max_step/dt, the same float as
    # the max of the quotients (rounding is monotonic), one division per flight
    max_command = 0.0
    max_actuator_rate = 0.0
    status = STATUS_OK
    last = n_steps
    w, th, q, z = x0[W], x0[THETA], x0[Q], x0[Z_INT]
    a1 = x0[ACT_1] if n_act > 0 else 0.0
    a2 = x0[ACT_2] if n_act > 1 else 0.0
    w += wf * r0[WIND]
    nw, nth, nq, nz, na1, na2 = w, th, q, z, a1, a2  # the state at the step's end
    redo = False  # the step is taken again, on the ramp
    target = sign = 0.0
    step = 0
    while True:
        r0 = rows[2 * step]
        finishing = step == n_steps
        if not finishing:
            r1 = rows[2 * step + 1]
            r2 = rows[2 * step + 2]
        cmd_now = command_of(th, q, z, r0, flex, sizes, tail)
        u1 = cmd_now
        u2 = 0.0
        u4 = 0.0
        if delayed:  # the history up to this step's start is known (module docstring)
            history[2 * step] = cmd_now
            u1 = _delayed(history, stencil, 0, 2 * step)
            u2 = _delayed(history, stencil, 1, 2 * step)
            u4 = _delayed(history, stencil, 2, 2 * step)
        # One RK4 step (on a finishing step only its first stage counts: β and the
        # actuator's rate at the last boundary). An ideal rate-limited actuator's step is
        # first taken on the command; if β would move faster than the limit over it, the
        # same step is taken again (``redo``), on the ramp (module docstring). One call
        # site of ``_rk4``: every site is inlined, and each costs seconds of the first compile.
        ramping = ideal_limited and not tracking
        if ramping:
            if not redo:
                target = clip(u1, bm)
            sign = 1.0 if target > ramp else (-1.0 if target < ramp else 0.0)
            commands = Commands(given=True, start=ramp, mid=ramp + sign * rl * 0.5 * dt,
                                end=ramp + sign * rl * dt)
        else:
            commands = Commands(given=delayed, start=u1, mid=u2, end=u4)
        (beta, nw, nth, nq, nz, na1, na2, _, _, _, _, k1a, _, command_mid) = _rk4(
            w, th, q, z, a1, a2, tail, r0, r1, r2, wf, commands, actuator, limits, flex,
            sizes, dt, scratch, delayed)
        redo = False
        if ideal_limited and not finishing:
            after = clip(u4 if delayed else command_of(
                nth, nq, nz, r2, flex, sizes, tail_new), bm)
            if ramping:  # the step on the ramp: has the ramp met the command?
                ramp = commands.end
                if sign * (ramp - after) >= 0.0:
                    tracking = True
            elif abs(after - beta) > rl * dt:  # faster than the limit: again, on the ramp
                tracking = False
                ramp = beta
                target = after
                redo = True
                continue
        if delayed and not finishing:
            history[2 * step + 1] = command_mid
        error = th - r0[THETA_REF]
        if model == ACTUATOR_IDEAL:
            signed_rate = (beta - previous_beta) / dt if step > 0 else 0.0
        else:
            signed_rate = k1a
        max_beta = max(max_beta, abs(beta))
        max_error = max(max_error, abs(error))
        max_command = max(max_command, abs(u1))
        max_actuator_rate = max(max_actuator_rate, abs(signed_rate))
        if step > 0:
            max_step = max(max_step, abs(beta - previous_beta))
        previous_beta = beta
        if record:
            if compact:
                trace[step, i, TRACE_BETA] = beta
                trace[step, i, TRACE_ERROR] = error
                trace[step, i, TRACE_RATE] = signed_rate
            else:
                trace[step, i, OUT_BETA] = beta
                trace[step, i, OUT_BETA_CMD] = u1
                trace[step, i, OUT_THETA] = th
                trace[step, i, OUT_Q] = q
                trace[step, i, OUT_W] = w
                trace[step, i, OUT_ERROR] = error
                trace[step, i, OUT_ALPHA] = (w - wf * r0[WIND]) * r0[INV_U]
                trace[step, i, OUT_WIND] = wf * r0[WIND]
        finite = (math.isfinite(beta) and abs(w) < BLOW_UP_BOUND  # also catches NaN
                  and abs(th) < BLOW_UP_BOUND and abs(q) < BLOW_UP_BOUND
                  and abs(z) < BLOW_UP_BOUND and abs(a1) < BLOW_UP_BOUND
                  and abs(a2) < BLOW_UP_BOUND)
        for j in range(nt):
            if not abs(tail[j]) < BLOW_UP_BOUND:
                finite = False
        size = abs(cmd_now)
        if model != ACTUATOR_IDEAL:  # the actuator's states (bending/filters follow)
            size += abs(a1)
        if model == ACTUATOR_SECOND_ORDER:
            size += dt * abs(a2)
        if size > RUNAWAY_FLOOR and size > RUNAWAY_RATIO * size_1:
            growth += 1
        else:
            growth = 0
        size_1 = size
        if not finite or growth >= 2:
            status = STATUS_BLOW_UP
        elif abs(error) > error_limit:
            status = STATUS_LOST_CONTROL
        if status != STATUS_OK or finishing:
            last = step
            break
        w, th, q, z, a1, a2 = nw, nth, nq, nz, na1, na2
        for j in range(nt):
            tail[j] = tail_new[j]
        step += 1
    summary[i, S_STATUS] = status
    summary[i, S_LAST] = last
    summary[i, S_MAX_BETA] = max_beta
    summary[i, S_MAX_ERROR] = max_error
    summary[i, S_MAX_RATE] = max_step / dt
    summary[i, S_MAX_COMMAND] = max_command
    summary[i, S_MAX_ACTUATOR_RATE] = max_actuator_rate
    summary[i, S_DIVERGED] = -1.0  # ``fly`` runs the monitor on a recorded trace
    return last


@njit(cache=True, inline="always", error_model="numpy")
def _delayed(history: FloatArray, stencil: FloatArray, kind: int, base: int) -> float:
    """The delayed command at stage ``kind`` of the step whose start is half step ``base``:
    ``stencil``'s weighted history samples (before the start, the initial command)."""
    low = base + int(stencil[kind, 0])
    value = 0.0
    for j in range(4):
        index = low + j
        value += stencil[kind, 1 + j] * history[index if index > 0 else 0]
    return value
