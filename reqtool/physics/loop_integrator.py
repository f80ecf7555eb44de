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
* a transport delay of d steps (the delay rounded to a whole number of steps) reads the
  command history at the stage times t - d·h: at step boundaries the stored command, at
  mid steps the command of the cubic Hermite interpolant of the state (x_k, x_k+1 and their
  derivatives), so the delayed loop is a delay differential equation solved to O(h⁴); the
  command before the start is the initial one, held;
* the ideal actuator's rate limit: each step is first integrated without it; if the nozzle
  angle would move more than rate_limit·h over the step, the step is redone with β on a ramp
  at ±rate_limit, until the ramp meets the command. Switching happens at step boundaries
  (an O(h) error in when the limit starts and stops acting); a limit that never acts
  changes nothing, to the last bit;
* the lagged actuators' rate limit and β_max act inside the rates (continuous clips).

Compiled with numba's numpy error model (a division by zero gives inf/NaN, which the blow-up
check catches, instead of a Python exception check in every division: 2.5x faster).

A grid row is scaled as it is read, ``grid[r, c]·scale[c] + offset[c]``, with the wind
column read from ``wind[r]`` instead (the campaign's dispersions and drawn wind profiles), so
a dispersed grid is never copied.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from reqtool.physics.pitch_loop import (
    ACT_1,
    ACT_2,
    ACTUATOR_IDEAL,
    ACTUATOR_SECOND_ORDER,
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
    FloatArray,
    Q,
    U,
    W,
    clip,
    controller_command,
    loop_rates,
)

# A state beyond this magnitude (SI units, rad) is treated as numerical blow-up.
BLOW_UP_BOUND = 1.0e9
# So is a nozzle command + actuator state above RUNAWAY_FLOOR (rad) that grows more than
# RUNAWAY_RATIO-fold per step on two consecutive steps: what an integration step outside
# RK4's stability region does (beyond any rigid-body pitch loop).
RUNAWAY_FLOOR = 1.0e-2
RUNAWAY_RATIO = 3.0

# Columns of the per-flight summary.
(S_STATUS, S_LAST, S_MAX_BETA, S_MAX_ERROR, S_MAX_RATE, S_MAX_COMMAND,
 S_MAX_ACTUATOR_RATE) = range(7)
N_SUMMARY = 7
# Columns of a compact trace (3 columns): β, θ - θ_ref and dβ/dt (the lagged actuator's
# rate state/derivative; backward differences for the ideal one). A full trace has the
# N_OUTPUTS columns of pitch_loop.OUTPUT_NAMES.
TRACE_BETA, TRACE_ERROR, TRACE_RATE = range(3)
N_TRACE = 3


@njit(cache=True, inline="always", error_model="numpy")
def _row(grid: FloatArray, wind: FloatArray, r: int, scale: FloatArray, offset: FloatArray,
         out: FloatArray) -> None:
    for c in range(grid.shape[1]):
        out[c] = grid[r, c] * scale[c] + offset[c]
    out[WIND] = wind[r] * scale[WIND] + offset[WIND]


@njit(cache=True, inline="always", error_model="numpy")
def _stage(x: FloatArray, row: FloatArray, wind_factor: float, given: bool, command: float,
           beta_max: float, rate_limit: float, actuator: int, omega: float, zeta: float,
           flex: FloatArray, dx: FloatArray) -> float:
    """One rates evaluation; the command is the controller's (or ``command`` if given)."""
    u = command if given else controller_command(x, row, flex)
    return loop_rates(x, row, wind_factor, u, beta_max, rate_limit, actuator, omega, zeta,
                      flex, dx)


@njit(cache=True, inline="always", error_model="numpy")
def _rk4(x: FloatArray, r0: FloatArray, r1: FloatArray, r2: FloatArray, wind_factor: float,
         given: bool, u1: float, u2: float, u3: float, u4: float, beta_max: float,
         rate_limit: float, actuator: int, omega: float, zeta: float, flex: FloatArray,
         dt: float,
         k1: FloatArray, k2: FloatArray, k3: FloatArray, k4: FloatArray, xs: FloatArray,
         x_new: FloatArray) -> float:
    """x_new = one RK4 step from x; k1 is computed here. Returns β at the step start."""
    n = x.size
    half = 0.5 * dt
    beta = _stage(x, r0, wind_factor, given, u1, beta_max, rate_limit, actuator, omega, zeta, flex,
                  k1)
    for j in range(n):
        xs[j] = x[j] + half * k1[j]
    _stage(xs, r1, wind_factor, given, u2, beta_max, rate_limit, actuator, omega, zeta, flex,
           k2)
    for j in range(n):
        xs[j] = x[j] + half * k2[j]
    _stage(xs, r1, wind_factor, given, u3, beta_max, rate_limit, actuator, omega, zeta, flex,
           k3)
    for j in range(n):
        xs[j] = x[j] + dt * k3[j]
    _stage(xs, r2, wind_factor, given, u4, beta_max, rate_limit, actuator, omega, zeta, flex,
           k4)
    sixth = dt / 6.0
    for j in range(n):
        x_new[j] = x[j] + sixth * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j])
    return beta


@njit(cache=True, error_model="numpy")
def fly(grid: FloatArray, wind: FloatArray, scale: FloatArray, offset: FloatArray, dt: float,
        n_steps: int, x0: FloatArray, wind_factors: FloatArray, beta_maxes: FloatArray,
        rate_limits: FloatArray, error_limit: float, actuator: int, omega: float,
        zeta: float, delay_steps: int, trace: FloatArray, summary: FloatArray,
        flex: FloatArray) -> int:
    """Integrate len(wind_factors) flights of the closed loop over ``n_steps`` steps of ``dt``.

    ``grid`` is the (2·n_steps + 1, 15) coefficient grid on the half-step times (row 2k is
    step k's start), read as described in the module docstring; its wind profile (unit
    factor) times each flight's ``wind_factors[i]`` is the wind. ``beta_maxes[i]`` (rad)
    saturates the nozzle, ``rate_limits[i]`` (rad/s) limits its rate (``inf`` for none).
    ``x0`` is the initial state, its w relative to the air (α(t0) = x0[W]/u).

    A flight stops early when |θ - θ_ref| exceeds ``error_limit`` (rad), the loss of
    control, or on numerical blow-up: a state not finite or beyond ``BLOW_UP_BOUND``, or
    the runaway growth described at ``RUNAWAY_RATIO`` (checked first). The others go on.

    ``trace`` (n_steps + 1, n, N_TRACE or N_OUTPUTS) receives per step boundary a compact
    or a full record of every flight (a (0, n, 0) array records nothing); ``summary``
    (n, N_SUMMARY) the per-flight status, last step index, max |β|, max |θ - θ_ref|, max
    |dβ/dt| (backward differences), max |command at the actuator| and max actuator rate
    (the lagged actuator's rate at step boundaries; the differences for the ideal one).
    ``flex`` (``pitch_loop.flex_parameters``) adds the bending modes and command filters,
    whose states are part of ``x0``. Returns the last step index any flight reached.
    """
    n = wind_factors.size
    last_any = 0
    for i in range(n):
        last = _fly_one(grid, wind, scale, offset, dt, n_steps, x0, wind_factors[i],
                        beta_maxes[i], rate_limits[i], error_limit, actuator, omega, zeta,
                        delay_steps, trace, i, summary, flex)
        last_any = max(last_any, last)
    return last_any


@njit(cache=True, error_model="numpy")
def _fly_one(grid: FloatArray, wind: FloatArray, scale: FloatArray, offset: FloatArray,
             dt: float, n_steps: int, x0: FloatArray, wf: float, bm: float, rl: float,
             error_limit: float, actuator: int, omega: float, zeta: float, delay_steps: int,
             trace: FloatArray, i: int, summary: FloatArray, flex: FloatArray) -> int:
    """Flight ``i`` of ``fly``: its locals only (no array views in the step loop)."""
    ns = x0.size
    compact = trace.shape[2] == 3
    record = trace.shape[0] > 0
    xi = np.empty(ns)
    x_new = np.empty(ns)
    x_prev = np.zeros(ns)
    f_prev = np.zeros(ns)
    k1 = np.empty(ns)
    k2 = np.empty(ns)
    k3 = np.empty(ns)
    k4 = np.empty(ns)
    xs = np.empty(ns)
    columns = grid.shape[1]
    r0 = np.empty(columns)
    r1 = np.empty(columns)
    r2 = np.empty(columns)
    r1_prev = np.empty(columns)
    delayed = delay_steps > 0
    history = np.zeros((1, n_steps + 2, 2)) if delayed else np.zeros((1, 1, 2))
    ideal_limited = actuator == ACTUATOR_IDEAL and math.isfinite(rl)
    tracking = True
    ramp = 0.0  # ideal actuator, rate-limited: β while on the ramp
    previous_beta = 0.0
    size_1 = 0.0
    growth = 0
    max_beta = 0.0
    max_error = 0.0
    max_rate = 0.0
    max_command = 0.0
    max_actuator_rate = 0.0
    status = STATUS_OK
    last = n_steps
    _row(grid, wind, 0, scale, offset, r0)
    for j in range(ns):
        xi[j] = x0[j]
    xi[W] += wf * r0[WIND]
    for step in range(n_steps + 1):
        if step > 0:
            for c in range(columns):
                r1_prev[c] = r1[c]
                r0[c] = r2[c]
        finishing = step == n_steps
        if not finishing:
            _row(grid, wind, 2 * step + 1, scale, offset, r1)
            _row(grid, wind, 2 * step + 2, scale, offset, r2)
        cmd_now = controller_command(xi, r0, flex)
        u1 = cmd_now
        u2 = 0.0
        u3 = 0.0
        u4 = 0.0
        if delayed:
            history[0, step, 0] = cmd_now
            if step > 0:  # the command at the previous mid step, from the Hermite cubic
                loop_rates(xi, r0, wf, _delayed(history, 0, step, 0, delay_steps), bm, rl,
                           actuator, omega, zeta, flex, k1)
                for j in range(ns):
                    xs[j] = 0.5 * (x_prev[j] + xi[j]) + 0.125 * dt * (f_prev[j] - k1[j])
                history[0, step - 1, 1] = controller_command(xs, r1_prev, flex)
            u1 = _delayed(history, 0, step, 0, delay_steps)
            u2 = _delayed(history, 0, step, 1, delay_steps)
            u3 = u2
            u4 = _delayed(history, 0, step + 1, 0, delay_steps)
        if finishing:
            if ideal_limited and not tracking:
                beta = loop_rates(xi, r0, wf, ramp, bm, rl, actuator, omega, zeta, flex, k1)
            else:
                beta = _stage(xi, r0, wf, delayed, u1, bm, rl, actuator, omega, zeta, flex,
                              k1)
        else:
            beta = math.nan
            target = 0.0
            if not (ideal_limited and not tracking):
                beta = _rk4(xi, r0, r1, r2, wf, delayed, u1, u2, u3, u4, bm, rl, actuator,
                            omega, zeta, flex, dt, k1, k2, k3, k4, xs, x_new)
                if ideal_limited:  # would β move faster than the limit over this step?
                    target = clip(u4 if delayed else controller_command(x_new, r2, flex), bm)
                    if abs(target - beta) > rl * dt:
                        tracking = False
                        ramp = beta
            else:
                target = clip(u1, bm)
            if ideal_limited and not tracking:  # the step on the ramp
                start = ramp
                s = 1.0 if target > start else (-1.0 if target < start else 0.0)
                middle = start + s * rl * 0.5 * dt
                beta = _rk4(xi, r0, r1, r2, wf, True, start, middle, middle,
                            start + s * rl * dt, bm, rl, actuator, omega, zeta, flex, dt,
                            k1, k2, k3, k4, xs, x_new)
                ramp = start + s * rl * dt
                after = clip(u4 if delayed else controller_command(x_new, r2, flex), bm)
                if s * (ramp - after) >= 0.0:  # the ramp has met the command
                    tracking = True
        error = xi[THETA] - r0[THETA_REF]
        if actuator == ACTUATOR_IDEAL:
            signed_rate = (beta - previous_beta) / dt if step > 0 else 0.0
        else:
            signed_rate = k1[ACT_1]
        max_beta = max(max_beta, abs(beta))
        max_error = max(max_error, abs(error))
        max_command = max(max_command, abs(u1))
        max_actuator_rate = max(max_actuator_rate, abs(signed_rate))
        if step > 0:
            max_rate = max(max_rate, abs(beta - previous_beta) / dt)
        previous_beta = beta
        if record:
            if compact:
                trace[step, i, TRACE_BETA] = beta
                trace[step, i, TRACE_ERROR] = error
                trace[step, i, TRACE_RATE] = signed_rate
            else:
                trace[step, i, OUT_BETA] = beta
                trace[step, i, OUT_BETA_CMD] = u1
                trace[step, i, OUT_THETA] = xi[THETA]
                trace[step, i, OUT_Q] = xi[Q]
                trace[step, i, OUT_W] = xi[W]
                trace[step, i, OUT_ERROR] = error
                trace[step, i, OUT_ALPHA] = (xi[W] - wf * r0[WIND]) / r0[U]
                trace[step, i, OUT_WIND] = wf * r0[WIND]
        finite = math.isfinite(beta)
        for j in range(ns):
            if not abs(xi[j]) < BLOW_UP_BOUND:  # also catches NaN
                finite = False
        size = abs(cmd_now)
        if actuator != ACTUATOR_IDEAL:  # the actuator's states (bending/filters follow)
            size += abs(xi[ACT_1])
        if actuator == ACTUATOR_SECOND_ORDER:
            size += dt * abs(xi[ACT_2])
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
        for j in range(ns):
            x_prev[j] = xi[j]
            f_prev[j] = k1[j]
            xi[j] = x_new[j]
    summary[i, S_STATUS] = status
    summary[i, S_LAST] = last
    summary[i, S_MAX_BETA] = max_beta
    summary[i, S_MAX_ERROR] = max_error
    summary[i, S_MAX_RATE] = max_rate
    summary[i, S_MAX_COMMAND] = max_command
    summary[i, S_MAX_ACTUATOR_RATE] = max_actuator_rate
    return last


@njit(cache=True, inline="always", error_model="numpy")
def _delayed(history: FloatArray, i: int, index: int, part: int, delay_steps: int) -> float:
    """The command d steps before boundary (part 0) or mid step (part 1) ``index``; before
    the start, the initial command."""
    source = index - delay_steps
    if source < 0:
        value: float = history[i, 0, 0]
        return value
    value = history[i, source, part]
    return value
