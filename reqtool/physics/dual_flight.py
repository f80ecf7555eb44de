"""Two flights in one pass: the campaign's RK4 kernel for wind factors 0 and 1 together.

The same model and arithmetic as ``pitch_loop.simulate`` (Eqs. 14-15 of the reference
paper, Fig. 2's PI + rate feedback, the actuator), flown unsaturated at wind factor 0 and 1
side by side: every grid row is read once and shared, the sample's dispersion (per-column
scale and offset) is applied as the row is read, the wind column can come from an
alternative profile, and only β and the attitude error of both flights are recorded. The
loop is linear in the wind factor there, so the campaign gets any factor by superposition.
"""

from __future__ import annotations

import math

from numba import njit

from reqtool.physics.pitch_loop import (
    ACT_1,
    ACT_2,
    ACTUATOR_FIRST_ORDER,
    ACTUATOR_IDEAL,
    BLOW_UP_BOUND,
    G_COS,
    G_SIN,
    K_D,
    K_I,
    K_P,
    MU_ALPHA,
    MU_BETA,
    MU_Q,
    RUNAWAY_FLOOR,
    RUNAWAY_RATIO,
    STATUS_BLOW_UP,
    STATUS_OK,
    THETA,
    THETA_0,
    THETA_REF,
    WIND,
    Z_ALPHA,
    Z_BETA,
    Z_INT,
    FloatArray,
    Q,
    U,
    W,
)

# Columns of ``simulate_dual``'s trace: β and θ - θ_ref of the wind-factor-0 and -1 flights.
DUAL_BETA_0, DUAL_BETA_1, DUAL_ERROR_0, DUAL_ERROR_1 = range(4)
N_DUAL = 4


@njit(cache=True, inline="always")
def _scaled_row(grid: FloatArray, wind: FloatArray, r: int, scale: FloatArray,
                offset: FloatArray) -> tuple[float, ...]:
    """Grid row ``r`` with every column c taken as grid[r, c]·scale[c] + offset[c], except
    the wind column, whose value is read from ``wind[r]`` instead of grid[r, WIND]."""
    g = grid[r]
    return (g[0] * scale[0] + offset[0], g[1] * scale[1] + offset[1],
            g[2] * scale[2] + offset[2], g[3] * scale[3] + offset[3],
            g[4] * scale[4] + offset[4], g[5] * scale[5] + offset[5],
            g[6] * scale[6] + offset[6], g[7] * scale[7] + offset[7],
            g[8] * scale[8] + offset[8], g[9] * scale[9] + offset[9],
            g[10] * scale[10] + offset[10], g[11] * scale[11] + offset[11],
            wind[r] * scale[12] + offset[12], g[13] * scale[13] + offset[13],
            g[14] * scale[14] + offset[14])


@njit(cache=True, inline="always")
def _linear_rates(w: float, theta: float, q: float, z: float, act_1: float, act_2: float,
                  row: tuple[float, ...], wind_factor: float, actuator: int, omega: float,
                  zeta: float, held: bool, held_value: float,
                  ) -> tuple[float, float, float, float, float, float]:
    """``_derivatives`` with no saturation and no rate limit (β_max = rate limit = ∞, where
    its clips are the identity), on scalars: (β, dw/dt, dq/dt, θ - θ_ref, dact_1, dact_2).
    The same operations in the same order, so the same rounding."""
    error = theta - row[THETA_REF]
    cmd = held_value if held else row[K_P] * error + row[K_I] * z + row[K_D] * q
    if actuator == ACTUATOR_IDEAL:
        beta = cmd
        d_1 = 0.0
        d_2 = 0.0
    else:
        beta = act_1
        if actuator == ACTUATOR_FIRST_ORDER:
            d_1 = omega * (cmd - act_1)
            d_2 = 0.0
        else:
            d_1 = act_2
            d_2 = omega * omega * (cmd - act_1) - 2.0 * zeta * omega * act_2
    alpha = (w - wind_factor * row[WIND]) / row[U]
    dw = (-row[Z_ALPHA] * alpha + row[Z_BETA] * beta - row[G_SIN]
          - row[G_COS] * (theta - row[THETA_0]) + row[U] * q)
    dq = -row[MU_Q] * q + row[MU_ALPHA] * alpha - row[MU_BETA] * beta
    return beta, dw, dq, error, d_1, d_2


@njit(cache=True, inline="always")
def _runaway(size: float, size_1: float, growth: int) -> int:
    if size > RUNAWAY_FLOOR and size > RUNAWAY_RATIO * size_1:
        return growth + 1
    return 0


@njit(cache=True, inline="always")
def _finite(w: float, theta: float, q: float, z: float, act_1: float, act_2: float,
            beta: float) -> bool:
    return (abs(w) < BLOW_UP_BOUND and abs(theta) < BLOW_UP_BOUND  # also catches NaN
            and abs(q) < BLOW_UP_BOUND and abs(z) < BLOW_UP_BOUND
            and abs(act_1) < BLOW_UP_BOUND and abs(act_2) < BLOW_UP_BOUND
            and math.isfinite(beta))


@njit(cache=True)
def simulate_dual(grid: FloatArray, scale: FloatArray, offset: FloatArray, dt: float,
                  n_steps: int, x0: FloatArray, actuator: int, omega: float, zeta: float,
                  delay_steps: int, history: FloatArray, out: FloatArray,
                  ) -> tuple[int, int, int]:
    """Fly the unsaturated loop at wind factors 0 and 1 in one pass, on a scaled grid:
    ``simulate_dual_wind`` with the grid's own wind column (see there)."""
    return simulate_dual_wind(grid, grid[:, WIND], scale, offset, dt, n_steps, x0, actuator,
                              omega, zeta, delay_steps, history, out)


@njit(cache=True)
def simulate_dual_wind(grid: FloatArray, wind: FloatArray, scale: FloatArray,
                       offset: FloatArray, dt: float, n_steps: int, x0: FloatArray,
                       actuator: int, omega: float, zeta: float, delay_steps: int,
                       history: FloatArray, out: FloatArray) -> tuple[int, int, int]:
    """Fly the unsaturated loop at wind factors 0 and 1 in one pass, on a scaled grid whose
    wind column is ``wind`` (length 2·n_steps + 1: a wind profile on the grid's half steps,
    at unit factor; ``grid[:, WIND]`` itself for the grid's own profile).

    Equivalent to two ``simulate`` calls (wind factor 0, then 1) with β_max, rate limit
    and error limit all ``inf`` on the grid whose every column c is
    ``grid[:, c]·scale[c] + offset[c]`` (``scale``/``offset``: length ``N_COLUMNS``, 1 and
    0 for a column left alone) after its wind column is replaced by ``wind``, and the same
    floating-point operations in the same order: the recorded values are the same to the
    last bit. The two flights share every grid read and the scaling, which is done row by
    row, so the grid is never copied (nor is its wind column replaced: the value is read
    from ``wind`` as each row is read).

    Records, per step boundary, β and θ - θ_ref of both flights in ``out``
    ((n_steps + 1, N_DUAL), columns ``DUAL_*``). ``history`` is scratch for the transport
    delay, shape (2, ≥ delay_steps + 1). The pass stops at the first step at which either
    flight blows up (as ``simulate`` decides it); a flight still running then is reported
    ``STATUS_OK``. Returns (status at factor 0, status at factor 1, last step recorded).
    """
    row = _scaled_row(grid, wind, 0, scale, offset)
    # Flight a: wind factor 0; flight b: wind factor 1 (x0[W] is air-relative).
    w_a = x0[W] + 0.0 * row[WIND]
    w_b = x0[W] + 1.0 * row[WIND]
    th_a = x0[THETA]
    th_b = x0[THETA]
    q_a = x0[Q]
    q_b = x0[Q]
    z_a = x0[Z_INT]
    z_b = x0[Z_INT]
    c1_a = x0[ACT_1]
    c1_b = x0[ACT_1]
    c2_a = x0[ACT_2]
    c2_b = x0[ACT_2]
    held = delay_steps > 0
    ideal_a = 0.0
    ideal_b = 0.0
    size_a = 0.0
    size_b = 0.0
    growth_a = 0
    growth_b = 0
    status_a = STATUS_OK
    status_b = STATUS_OK
    last = n_steps
    half = 0.5 * dt
    sixth = dt / 6.0
    for step in range(n_steps + 1):
        cmd_a = row[K_P] * (th_a - row[THETA_REF]) + row[K_I] * z_a + row[K_D] * q_a
        cmd_b = row[K_P] * (th_b - row[THETA_REF]) + row[K_I] * z_b + row[K_D] * q_b
        if held:
            slot = step % (delay_steps + 1)
            history[0, slot] = cmd_a
            history[1, slot] = cmd_b
            read = 0 if step < delay_steps else (step - delay_steps) % (delay_steps + 1)
            value_a = history[0, read]
            value_b = history[1, read]
            if actuator == ACTUATOR_IDEAL:
                ideal_a = ideal_a + (value_a - ideal_a)
                ideal_b = ideal_b + (value_b - ideal_b)
                value_a = ideal_a
                value_b = ideal_b
        else:
            value_a = cmd_a
            value_b = cmd_b
        beta_a, dw1_a, dq1_a, e_a, d11_a, d21_a = _linear_rates(
            w_a, th_a, q_a, z_a, c1_a, c2_a, row, 0.0, actuator, omega, zeta, held, value_a)
        beta_b, dw1_b, dq1_b, e_b, d11_b, d21_b = _linear_rates(
            w_b, th_b, q_b, z_b, c1_b, c2_b, row, 1.0, actuator, omega, zeta, held, value_b)
        out[step, DUAL_BETA_0] = beta_a
        out[step, DUAL_BETA_1] = beta_b
        out[step, DUAL_ERROR_0] = e_a
        out[step, DUAL_ERROR_1] = e_b
        size = abs(cmd_a) + abs(c1_a) + dt * abs(c2_a)
        growth_a = _runaway(size, size_a, growth_a)
        size_a = size
        size = abs(cmd_b) + abs(c1_b) + dt * abs(c2_b)
        growth_b = _runaway(size, size_b, growth_b)
        size_b = size
        if not _finite(w_a, th_a, q_a, z_a, c1_a, c2_a, beta_a) or growth_a >= 2:
            status_a = STATUS_BLOW_UP
        if not _finite(w_b, th_b, q_b, z_b, c1_b, c2_b, beta_b) or growth_b >= 2:
            status_b = STATUS_BLOW_UP
        if status_a != STATUS_OK or status_b != STATUS_OK:
            last = step
            break
        if step == n_steps:
            break
        mid = _scaled_row(grid, wind, 2 * step + 1, scale, offset)
        end = _scaled_row(grid, wind, 2 * step + 2, scale, offset)
        # k2
        _, dw2_a, dq2_a, e2_a, d12_a, d22_a = _linear_rates(
            w_a + half * dw1_a, th_a + half * q_a, q_a + half * dq1_a, z_a + half * e_a,
            c1_a + half * d11_a, c2_a + half * d21_a, mid, 0.0, actuator, omega, zeta, held,
            value_a)
        _, dw2_b, dq2_b, e2_b, d12_b, d22_b = _linear_rates(
            w_b + half * dw1_b, th_b + half * q_b, q_b + half * dq1_b, z_b + half * e_b,
            c1_b + half * d11_b, c2_b + half * d21_b, mid, 1.0, actuator, omega, zeta, held,
            value_b)
        qq2_a = q_a + half * dq1_a
        qq2_b = q_b + half * dq1_b
        # k3
        _, dw3_a, dq3_a, e3_a, d13_a, d23_a = _linear_rates(
            w_a + half * dw2_a, th_a + half * qq2_a, q_a + half * dq2_a, z_a + half * e2_a,
            c1_a + half * d12_a, c2_a + half * d22_a, mid, 0.0, actuator, omega, zeta, held,
            value_a)
        _, dw3_b, dq3_b, e3_b, d13_b, d23_b = _linear_rates(
            w_b + half * dw2_b, th_b + half * qq2_b, q_b + half * dq2_b, z_b + half * e2_b,
            c1_b + half * d12_b, c2_b + half * d22_b, mid, 1.0, actuator, omega, zeta, held,
            value_b)
        qq3_a = q_a + half * dq2_a
        qq3_b = q_b + half * dq2_b
        # k4
        _, dw4_a, dq4_a, e4_a, d14_a, d24_a = _linear_rates(
            w_a + dt * dw3_a, th_a + dt * qq3_a, q_a + dt * dq3_a, z_a + dt * e3_a,
            c1_a + dt * d13_a, c2_a + dt * d23_a, end, 0.0, actuator, omega, zeta, held,
            value_a)
        _, dw4_b, dq4_b, e4_b, d14_b, d24_b = _linear_rates(
            w_b + dt * dw3_b, th_b + dt * qq3_b, q_b + dt * dq3_b, z_b + dt * e3_b,
            c1_b + dt * d13_b, c2_b + dt * d23_b, end, 1.0, actuator, omega, zeta, held,
            value_b)
        qq4_a = q_a + dt * dq3_a
        qq4_b = q_b + dt * dq3_b
        w_a += sixth * (dw1_a + 2.0 * dw2_a + 2.0 * dw3_a + dw4_a)
        w_b += sixth * (dw1_b + 2.0 * dw2_b + 2.0 * dw3_b + dw4_b)
        th_a += sixth * (q_a + 2.0 * qq2_a + 2.0 * qq3_a + qq4_a)
        th_b += sixth * (q_b + 2.0 * qq2_b + 2.0 * qq3_b + qq4_b)
        z_a += sixth * (e_a + 2.0 * e2_a + 2.0 * e3_a + e4_a)
        z_b += sixth * (e_b + 2.0 * e2_b + 2.0 * e3_b + e4_b)
        c1_a += sixth * (d11_a + 2.0 * d12_a + 2.0 * d13_a + d14_a)
        c1_b += sixth * (d11_b + 2.0 * d12_b + 2.0 * d13_b + d14_b)
        c2_a += sixth * (d21_a + 2.0 * d22_a + 2.0 * d23_a + d24_a)
        c2_b += sixth * (d21_b + 2.0 * d22_b + 2.0 * d23_b + d24_b)
        q_a += sixth * (dq1_a + 2.0 * dq2_a + 2.0 * dq3_a + dq4_a)
        q_b += sixth * (dq1_b + 2.0 * dq2_b + 2.0 * dq3_b + dq4_b)
        row = end
    return status_a, status_b, last
