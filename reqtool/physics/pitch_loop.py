"""The launch vehicle's pitch loop of the reference paper (Eqs. 14-15, Fig. 2) as a kernel.

Units-free: SI and radians inside, plain float arrays in and out. The plant is the linearised
rigid body of Eqs. 14-15 (w is the normal velocity in m/s, α = (w - v_wind)/u):

    dw/dt  = -Z_α·α + Z_β·β - g·sin θ_0 - g·cos θ_0·(θ - θ_0) + u·q          (Eq. 14)
    dq/dt  = -μ_q·q + μ_α·α - μ_β·β,   dθ/dt = q                              (Eq. 15)

(the paper prints the gravity term as "- g sin θ_0 - g cos θ_0"; the second term is the
linearisation sin(θ_0 + Δθ) ≈ sin θ_0 + Δθ cos θ_0 of Section 3.2, so it multiplies Δθ).
The controller of Fig. 2 is PI on the attitude error plus angular-rate feedback; with
e = θ - θ_ref and z = ∫e dt the nozzle command is β_cmd = K_p·e + K_i·z + K_d·q (a positive β
pitches the nose down in Eq. 15's sign convention, so these gains are positive). The actuator
is an ideal gain (the paper's preliminary analysis) or a first/second-order lag, optionally
behind a transport delay and with a rate limit; the nozzle angle is saturated at ±β_max.

Integration is classical fixed-step RK4. Time-varying coefficients are sampled beforehand on
the half-step grid (``coefficient_grid``), so the inner loop only indexes arrays: no
interpolation, allocation or Python in it. A transport delay or a rate-limited ideal actuator
holds the delayed/limited command over one step (zero-order hold); everything else is
evaluated continuously at every RK4 stage. The kernel is compiled by numba with the compiled
code cached on disk (``cache=True``), so only the first process on a machine pays the JIT.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt
from numba import njit, prange

FloatArray = npt.NDArray[np.float64]

# Columns of the coefficient grid (one row per half step). The last two are derived
# (``add_gravity_columns``) so that the inner loop needs no sin/cos.
(U, Z_ALPHA, Z_BETA, MU_ALPHA, MU_BETA, MU_Q, THETA_0, GRAVITY, THETA_REF, K_P, K_I, K_D, WIND,
 G_SIN, G_COS) = range(15)
N_COLUMNS = 15
COLUMN_NAMES = ("u", "Z_alpha", "Z_beta", "mu_alpha", "mu_beta", "mu_q", "theta_0", "g",
                "theta_ref", "K_p", "K_i", "K_d", "wind", "g_sin_theta_0", "g_cos_theta_0")

# State vector: normal velocity, pitch angle, pitch rate, attitude-error integral, actuator.
W, THETA, Q, Z_INT, ACT_1, ACT_2 = range(6)
N_STATES = 6

# Recorded outputs, one row per step boundary.
OUT_BETA, OUT_BETA_CMD, OUT_THETA, OUT_Q, OUT_W, OUT_ERROR, OUT_ALPHA, OUT_WIND = range(8)
N_OUTPUTS = 8
OUTPUT_NAMES = ("beta", "beta_cmd", "theta", "q", "w", "attitude_error", "alpha", "wind")

ACTUATOR_IDEAL, ACTUATOR_FIRST_ORDER, ACTUATOR_SECOND_ORDER = 0, 1, 2

STATUS_OK, STATUS_LOST_CONTROL, STATUS_BLOW_UP = 0, 1, 2

# A state beyond this magnitude (SI units, rad) is treated as numerical blow-up.
BLOW_UP_BOUND = 1.0e9
# So is a nozzle command + actuator state above RUNAWAY_FLOOR (rad) that grows more than
# RUNAWAY_RATIO-fold per step on two consecutive steps: 0.57° -> 5° in two steps is over
# 100 °/s at a 10 ms step, beyond any rigid-body pitch loop, but it is what an integration
# step outside RK4's stability region does (an actuator mode with ω·dt above about 2.8).
RUNAWAY_FLOOR = 1.0e-2
RUNAWAY_RATIO = 3.0


def add_gravity_columns(rows: FloatArray) -> FloatArray:
    """Fill the derived columns g·sin θ_0 and g·cos θ_0 of Eq. 14's gravity term, in place."""
    rows[:, G_SIN] = rows[:, GRAVITY] * np.sin(rows[:, THETA_0])
    rows[:, G_COS] = rows[:, GRAVITY] * np.cos(rows[:, THETA_0])
    return rows


def coefficient_grid(times: FloatArray, table_times: FloatArray, table: FloatArray,
                     ) -> FloatArray:
    """Linearly interpolate ``table`` (rows at ``table_times``, 15 columns) onto ``times``.

    Outside the table the end rows are held (np.interp semantics): a one-row table is a
    frozen linearisation point. Returns a C-contiguous (len(times), columns) array.
    """
    grid = np.empty((times.size, table.shape[1]), dtype=np.float64)
    for column in range(table.shape[1]):
        grid[:, column] = np.interp(times, table_times, table[:, column])
    return grid


@njit(cache=True, inline="always")
def _clip(value: float, limit: float) -> float:
    if value > limit:
        return limit
    if value < -limit:
        return -limit
    return value


@njit(cache=True, inline="always")
def _derivatives(x: FloatArray, row: FloatArray, wind_factor: float, beta_max: float,
                 actuator: int, omega: float, zeta: float, rate_limit: float,
                 held: bool, held_value: float, dx: FloatArray) -> float:
    """Write dx/dt into ``dx``; return the nozzle angle β used (rad)."""
    error = x[THETA] - row[THETA_REF]
    if actuator == ACTUATOR_IDEAL:
        if held:
            beta = held_value
        else:
            cmd = row[K_P] * error + row[K_I] * x[Z_INT] + row[K_D] * x[Q]
            beta = _clip(cmd, beta_max)
        dx[ACT_1] = 0.0
        dx[ACT_2] = 0.0
    else:
        cmd = held_value if held else row[K_P] * error + row[K_I] * x[Z_INT] + row[K_D] * x[Q]
        cmd = _clip(cmd, beta_max)
        beta = _clip(x[ACT_1], beta_max)
        if actuator == ACTUATOR_FIRST_ORDER:
            dx[ACT_1] = _clip(omega * (cmd - x[ACT_1]), rate_limit)
            dx[ACT_2] = 0.0
        else:
            dx[ACT_1] = _clip(x[ACT_2], rate_limit)
            dx[ACT_2] = omega * omega * (cmd - x[ACT_1]) - 2.0 * zeta * omega * x[ACT_2]
    alpha = (x[W] - wind_factor * row[WIND]) / row[U]
    dx[W] = (-row[Z_ALPHA] * alpha + row[Z_BETA] * beta - row[G_SIN]
             - row[G_COS] * (x[THETA] - row[THETA_0]) + row[U] * x[Q])
    dx[THETA] = x[Q]
    dx[Q] = -row[MU_Q] * x[Q] + row[MU_ALPHA] * alpha - row[MU_BETA] * beta
    dx[Z_INT] = error
    return beta


@njit(cache=True, inline="always")
def _command(x: FloatArray, row: FloatArray) -> float:
    value: float = row[K_P] * (x[THETA] - row[THETA_REF]) + row[K_I] * x[Z_INT] + row[K_D] * x[Q]
    return value


@njit(cache=True)
def simulate(grid: FloatArray, dt: float, n_steps: int, x0: FloatArray, wind_factor: float,
             beta_max: float, actuator: int, omega: float, zeta: float, delay_steps: int,
             rate_limit: float, error_limit: float, out: FloatArray,
             record: bool) -> tuple[int, int, float, float, float, float]:
    """Integrate the closed pitch loop over ``n_steps`` steps of ``dt`` seconds (RK4).

    ``grid`` is the (2·n_steps + 1, 15) coefficient grid on the half-step times (row 2k is
    step k's start). The wind column is the unit profile; ``wind_factor`` multiplies it.
    ``beta_max`` (rad) saturates the nozzle (``inf`` for none); ``omega`` (rad/s) and
    ``zeta`` define a first-order (ω = 2π·bandwidth) or second-order actuator;
    ``delay_steps`` is the transport delay in steps; ``rate_limit`` (rad/s, ``inf`` for none).
    The run stops early when |θ - θ_ref| exceeds ``error_limit`` (rad), which is the loss
    of control, or on numerical blow-up: a state not finite or beyond ``BLOW_UP_BOUND``, or
    the runaway growth described at ``RUNAWAY_RATIO`` (checked first, so that a numerically
    unstable run is reported as such, with its time, not as a loss of control).

    With ``record`` the outputs (``OUTPUT_NAMES``) of every step boundary are written to
    ``out`` (shape (n_steps + 1, 8)); without it ``out`` may be any (1, 8) array.

    ``x0`` is the initial state with its w taken relative to the air (the kernel adds the
    initial wind, so x0[W] = 0 starts the flight at α = 0, drifting with the air mass).

    Returns (status, last step index reached, max |β| (rad), max |θ - θ_ref| (rad),
    max |dβ/dt| (rad/s, backward differences over steps), max |β_cmd| (rad)).
    """
    x = x0.copy()
    x[W] += wind_factor * grid[0, WIND]  # x0[W] is air-relative: α(t0) = x0[W] / u
    xs = np.empty(N_STATES)
    k1 = np.empty(N_STATES)
    k2 = np.empty(N_STATES)
    k3 = np.empty(N_STATES)
    k4 = np.empty(N_STATES)
    history = np.zeros(delay_steps + 1)
    held = delay_steps > 0 or (actuator == ACTUATOR_IDEAL and math.isfinite(rate_limit))
    max_beta = 0.0
    max_error = 0.0
    max_rate = 0.0
    max_cmd = 0.0
    status = STATUS_OK
    previous_beta = 0.0
    ideal_beta = 0.0
    size_1 = 0.0  # runaway detector: |β_cmd| + |actuator| one step back
    growth = 0
    last = n_steps
    for step in range(n_steps + 1):
        row = grid[2 * step]
        cmd_now = _command(x, row)
        if delay_steps > 0:
            slot = step % (delay_steps + 1)
            history[slot] = cmd_now
            if step < delay_steps:
                cmd_in = history[0]
            else:
                cmd_in = history[(step - delay_steps) % (delay_steps + 1)]
        else:
            cmd_in = cmd_now
        held_value = cmd_in
        if actuator == ACTUATOR_IDEAL and held:
            target = _clip(cmd_in, beta_max)
            # infinite rate_limit: clip is a no-op and β is the (delayed) command
            ideal_beta = ideal_beta + _clip(target - ideal_beta, rate_limit * dt)
            held_value = ideal_beta
        beta = _derivatives(x, row, wind_factor, beta_max, actuator, omega, zeta, rate_limit,
                            held, held_value, k1)
        error = x[THETA] - row[THETA_REF]
        if abs(beta) > max_beta:
            max_beta = abs(beta)
        if abs(error) > max_error:
            max_error = abs(error)
        if abs(cmd_in) > max_cmd:
            max_cmd = abs(cmd_in)
        if step > 0:
            rate = abs(beta - previous_beta) / dt
            if rate > max_rate:
                max_rate = rate
        previous_beta = beta
        if record:
            out[step, OUT_BETA] = beta
            out[step, OUT_BETA_CMD] = cmd_in
            out[step, OUT_THETA] = x[THETA]
            out[step, OUT_Q] = x[Q]
            out[step, OUT_W] = x[W]
            out[step, OUT_ERROR] = error
            out[step, OUT_ALPHA] = (x[W] - wind_factor * row[WIND]) / row[U]
            out[step, OUT_WIND] = wind_factor * row[WIND]
        finite = True
        for i in range(N_STATES):
            if not abs(x[i]) < BLOW_UP_BOUND:  # also catches NaN
                finite = False
        size = abs(cmd_now) + abs(x[ACT_1]) + dt * abs(x[ACT_2])
        if size > RUNAWAY_FLOOR and size > RUNAWAY_RATIO * size_1:
            growth += 1
        else:
            growth = 0
        size_1 = size
        if not finite or not math.isfinite(beta) or growth >= 2:
            status = STATUS_BLOW_UP
            last = step
            break
        if abs(error) > error_limit:
            status = STATUS_LOST_CONTROL
            last = step
            break
        if step == n_steps:
            break
        half = 0.5 * dt
        mid = grid[2 * step + 1]
        end = grid[2 * step + 2]
        for i in range(N_STATES):
            xs[i] = x[i] + half * k1[i]
        _derivatives(xs, mid, wind_factor, beta_max, actuator, omega, zeta, rate_limit,
                     held, held_value, k2)
        for i in range(N_STATES):
            xs[i] = x[i] + half * k2[i]
        _derivatives(xs, mid, wind_factor, beta_max, actuator, omega, zeta, rate_limit,
                     held, held_value, k3)
        for i in range(N_STATES):
            xs[i] = x[i] + dt * k3[i]
        _derivatives(xs, end, wind_factor, beta_max, actuator, omega, zeta, rate_limit,
                     held, held_value, k4)
        sixth = dt / 6.0
        for i in range(N_STATES):
            x[i] += sixth * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
    return status, last, max_beta, max_error, max_rate, max_cmd


@njit(cache=True, parallel=True)
def simulate_batch(grid: FloatArray, dt: float, n_steps: int, x0: FloatArray,
                   wind_factors: FloatArray, beta_maxes: FloatArray, actuator: int,
                   omega: float, zeta: float, delay_steps: int, rate_limit: float,
                   error_limit: float, summary: FloatArray) -> None:
    """Run ``simulate`` for every (wind factor, β_max) pair without recording time series.

    ``summary`` (len(wind_factors), 6) receives the six values ``simulate`` returns. Meant for
    Monte Carlo: a batch shares one coefficient grid; runs are spread over the cores
    (numba ``prange``), with a few small per-run work arrays as the only allocation.
    """
    for run in prange(wind_factors.size):
        scratch = np.empty((1, N_OUTPUTS))
        status, last, max_beta, max_error, max_rate, max_cmd = simulate(
            grid, dt, n_steps, x0, wind_factors[run], beta_maxes[run], actuator, omega, zeta,
            delay_steps, rate_limit, error_limit, scratch, False)
        summary[run, 0] = status
        summary[run, 1] = last
        summary[run, 2] = max_beta
        summary[run, 3] = max_error
        summary[run, 4] = max_rate
        summary[run, 5] = max_cmd


def closed_loop_matrix(row: FloatArray, actuator: int, omega: float, zeta: float) -> FloatArray:
    """State matrix of the loop frozen at one coefficient row (no saturation, delay or limit).

    States as in the kernel (w, θ, q, z, actuator states); the eigenvalues decide whether the
    closed loop is stable at that flight time. Returned in 1/s.
    """
    u, za, zb = row[U], row[Z_ALPHA], row[Z_BETA]
    ma, mb, mq = row[MU_ALPHA], row[MU_BETA], row[MU_Q]
    gain = np.array([0.0, row[K_P], row[K_D], row[K_I]])  # β_cmd = gain · (w, θ, q, z)
    a = np.zeros((N_STATES, N_STATES))
    if actuator == ACTUATOR_IDEAL:
        beta = np.concatenate([gain, [0.0, 0.0]])
    else:
        beta = np.zeros(N_STATES)
        beta[ACT_1] = 1.0
    a[W, W] = -za / u
    a[W, THETA] = -row[GRAVITY] * math.cos(row[THETA_0])
    a[W, Q] = u
    a[W] += zb * beta
    a[THETA, Q] = 1.0
    a[Q, W] = ma / u
    a[Q, Q] = -mq
    a[Q] -= mb * beta
    a[Z_INT, THETA] = 1.0
    if actuator == ACTUATOR_FIRST_ORDER:
        a[ACT_1, :4] = omega * gain
        a[ACT_1, ACT_1] = -omega
        return a[:5, :5]
    if actuator == ACTUATOR_SECOND_ORDER:
        a[ACT_1, ACT_2] = 1.0
        a[ACT_2, :4] = omega * omega * gain
        a[ACT_2, ACT_1] = -omega * omega
        a[ACT_2, ACT_2] = -2.0 * zeta * omega
        return a
    return a[:4, :4]
