"""The launch vehicle's pitch loop of the reference paper (Eqs. 14-15, Fig. 2), defined once.

Units-free: SI and radians inside, plain float arrays in and out. This module is the one
definition of the loop's equations; the time-domain integrator (``loop_integrator``), the
stability check, the LQR design model and every linear state-space matrix derive from
``rates`` and ``command_of`` below (the integrator calls them on scalar states, in
registers; ``loop_rates`` and ``controller_command`` are the same on a whole state vector, and
``linear_loop`` extracts A, B, C, E by evaluating those on unit vectors, which is exact for
the linear part), so a change of model is one change here.

The plant is the linearised rigid body of Eqs. 14-15 (w is the normal velocity in m/s,
α = (w - v_wind)/u):

    dw/dt  = -Z_α·α + Z_β·β - g·sin θ_0 - g·cos θ_0·(θ - θ_0) + u·q          (Eq. 14)
    dq/dt  = -μ_q·q + μ_α·α - μ_β·β,   dθ/dt = q                              (Eq. 15)

(the paper prints the gravity term as "- g sin θ_0 - g cos θ_0"; the second term is the
linearisation sin(θ_0 + Δθ) ≈ sin θ_0 + Δθ cos θ_0 of Section 3.2, so it multiplies Δθ).
The controller of Fig. 2 is PI on the attitude error plus angular-rate feedback; with
e = θ - θ_ref and z = ∫e dt the nozzle command is β_cmd = K_p·e + K_i·z + K_d·q (a positive β
pitches the nose down in Eq. 15's sign convention, so these gains are positive). The actuator
turns the nozzle command (after an optional transport delay, which the integrator applies)
into the nozzle angle β: an ideal gain (the paper's preliminary analysis), or a first-order
lag dβ/dt = ω·(β_cmd - β), or a second-order one d²β/dt² = ω²·(β_cmd - β) - 2ζω·dβ/dt, with
the command clipped to ±β_max and the actuator rate to ±rate_limit (the ideal actuator's rate
limit is applied by the integrator, which owns time).

State layout (``state_layout``): w, θ, q, z, then the actuator's states (none for the ideal
actuator, β for first order, β and dβ/dt for second order). The count comes from the
configuration; states added later go after the actuator's (see ``StateLayout``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
from numba import njit

from reqtool.physics import numba_inlining as _numba_inlining  # noqa: F401  (numba's inlining, faster)
from reqtool.physics.records import Actuator, FlexSizes, Inputs, Limits

FloatArray = npt.NDArray[np.float64]

# Columns of the coefficient grid (one row per half step). The last three are derived
# (``add_derived_columns``) so that the inner loop needs no sin/cos and no division.
(U, Z_ALPHA, Z_BETA, MU_ALPHA, MU_BETA, MU_Q, THETA_0, GRAVITY, THETA_REF, K_P, K_I, K_D, WIND,
 G_SIN, G_COS, INV_U) = range(16)
N_COLUMNS = 16
COLUMN_NAMES = ("u", "Z_alpha", "Z_beta", "mu_alpha", "mu_beta", "mu_q", "theta_0", "g",
                "theta_ref", "K_p", "K_i", "K_d", "wind", "g_sin_theta_0", "g_cos_theta_0",
                "inv_u")

# State indices. The rigid body and the controller's integral come first; the actuator's
# states (if any) start at ACT_1.
W, THETA, Q, Z_INT, ACT_1, ACT_2 = range(6)
N_RIGID = 4

# Recorded outputs, one row per step boundary.
OUT_BETA, OUT_BETA_CMD, OUT_THETA, OUT_Q, OUT_W, OUT_ERROR, OUT_ALPHA, OUT_WIND = range(8)
N_OUTPUTS = 8
OUTPUT_NAMES = ("beta", "beta_cmd", "theta", "q", "w", "attitude_error", "alpha", "wind")

ACTUATOR_IDEAL, ACTUATOR_FIRST_ORDER, ACTUATOR_SECOND_ORDER = 0, 1, 2
ACTUATOR_NAMES = ("ideal", "first_order", "second_order")

STATUS_OK, STATUS_LOST_CONTROL, STATUS_BLOW_UP = 0, 1, 2


def actuator_states(actuator: int) -> int:
    """How many states the actuator model adds (0, 1 or 2)."""
    return (0, 1, 2)[actuator]


@njit(cache=True, inline="always", error_model="numpy")
def actuator_states_of(model: int) -> int:
    """``actuator_states`` in compiled code."""
    return 0 if model == ACTUATOR_IDEAL else (1 if model == ACTUATOR_FIRST_ORDER else 2)


@dataclass(frozen=True, slots=True)
class StateLayout:
    """Names and order of the loop's states for one configuration.

    ``names[i]`` is state i: "w" (m/s), "theta" (rad), "q" (rad/s), "z" (∫e dt, rad·s),
    then "beta" (rad) and "beta_rate" (rad/s) as the actuator has them. To add states (e.g.
    bending modes, command-path filters) append their names here, give ``rates`` their
    derivatives (the tail after the actuator's states) and, if they feed the command,
    ``command_of`` their share; every array in the integrator and every matrix of
    ``linear_loop`` is sized by ``n_states``.
    """

    actuator: int
    names: tuple[str, ...]

    @property
    def n_states(self) -> int:
        return len(self.names)

    def index(self, name: str) -> int:
        return self.names.index(name)


def state_layout(actuator: int, flex: FloatArray | None = None) -> StateLayout:
    """The state layout of the loop with this actuator model and these flexible-body and
    command-filter parameters (``flex_parameters``): after the actuator's states, η_i and
    η_i' of every bending mode, then the command filters' states."""
    names: tuple[str, ...] = ("w", "theta", "q", "z",
                              *("beta", "beta_rate")[:actuator_states(actuator)])
    if flex is not None:
        modes, filters = int(flex[FLEX_MODES]), int(flex[FLEX_FILTER_STATES])
        for i in range(modes):
            names += (f"eta_{i + 1}", f"eta_rate_{i + 1}")
        names += tuple(f"filter_{j + 1}" for j in range(filters))
    return StateLayout(actuator, names)


# The flexible body and the command filters ride in one flat parameter array ``flex``:
# [number of modes m, number of filter states f, then per mode (ω rad/s, ζ, g m/s²/rad,
# σ_att rad/m, σ_rate rad/m), then the filters' state space in the command path
# (A f×f row-major, B f, C f, D)]; ``no_flex()`` is the rigid body without filter.
FLEX_MODES, FLEX_FILTER_STATES, FLEX_HEADER, MODE_FIELDS = 0, 1, 2, 5
MODE_OMEGA, MODE_ZETA, MODE_GAIN, MODE_ATTITUDE_SLOPE, MODE_RATE_SLOPE = range(5)


def no_flex() -> FloatArray:
    """The ``flex`` array of a rigid body with no command filter (filter D = 1)."""
    return flex_parameters(np.zeros((0, MODE_FIELDS)), np.zeros((0, 0)), np.zeros(0),
                           np.zeros(0), 1.0)


def flex_parameters(modes: FloatArray, a: FloatArray, b: FloatArray, c: FloatArray,
                    d: float) -> FloatArray:
    """Pack bending modes ((m, 5) rows ω, ζ, g, σ_att, σ_rate) and the command filters'
    state space (x_f' = a x_f + b u_c, command = c x_f + d u_c) into ``flex``."""
    f = a.shape[0]
    return np.concatenate([
        np.array([float(modes.shape[0]), float(f)]), np.asarray(modes, float).reshape(-1),
        np.asarray(a, float).reshape(-1), np.asarray(b, float).reshape(-1),
        np.asarray(c, float).reshape(-1), np.array([float(d)])]).astype(np.float64)


def add_derived_columns(rows: FloatArray) -> FloatArray:
    """Fill the derived columns, in place: g·sin θ_0 and g·cos θ_0 of Eq. 14's gravity term
    and 1/u of its angle of attack (α = (w - v_wind)·(1/u): the integrator's inner loop then
    multiplies where a division would sit on the critical path of every RK4 stage)."""
    rows[:, G_SIN] = rows[:, GRAVITY] * np.sin(rows[:, THETA_0])
    rows[:, G_COS] = rows[:, GRAVITY] * np.cos(rows[:, THETA_0])
    rows[:, INV_U] = 1.0 / rows[:, U]
    return rows


def coefficient_grid(times: FloatArray, table_times: FloatArray, table: FloatArray,
                     ) -> FloatArray:
    """Linearly interpolate ``table`` (rows at ``table_times``, its columns) onto ``times``.

    Outside the table the end rows are held (np.interp semantics): a one-row table is a
    frozen linearisation point. Returns a C-contiguous (len(times), columns) array.
    """
    grid = np.empty((times.size, table.shape[1]), dtype=np.float64)
    for column in range(table.shape[1]):
        grid[:, column] = np.interp(times, table_times, table[:, column])
    return grid


@njit(cache=True, inline="always", error_model="numpy")
def flex_sizes(flex: FloatArray) -> FlexSizes:
    """The number of bending modes and of command-filter states in ``flex``."""
    return FlexSizes(modes=int(flex[FLEX_MODES]), filters=int(flex[FLEX_FILTER_STATES]))


@njit(cache=True, inline="always", error_model="numpy")
def clip(value: float, limit: float) -> float:
    """``value`` limited to ±``limit`` (the identity for ``limit = inf``)."""
    if value > limit:
        return limit
    if value < -limit:
        return -limit
    return value


@njit(cache=True, inline="always", error_model="numpy")
def sensed_law(theta: float, q: float, z: float, row: FloatArray, flex: FloatArray,
               modes: int, tail: FloatArray) -> float:
    """The control law of Fig. 2 on the sensed signals, u_c = K_p·(θ_s - θ_ref) + K_i·z
    + K_d·q_s, with θ_s = θ + Σ σ_att,i·η_i and q_s = q + Σ σ_rate,i·η_i' (bending; the
    η's are in ``tail``, the states after the actuator's; ``modes`` is ``flex_sizes(flex)[0]``,
    decoded once per flight)."""
    for i in range(modes):
        p = FLEX_HEADER + MODE_FIELDS * i
        theta += flex[p + MODE_ATTITUDE_SLOPE] * tail[2 * i]
        q += flex[p + MODE_RATE_SLOPE] * tail[2 * i + 1]
    value: float = row[K_P] * (theta - row[THETA_REF]) + row[K_I] * z + row[K_D] * q
    return value


@njit(cache=True, inline="always", error_model="numpy")
def command_of(theta: float, q: float, z: float, row: FloatArray, flex: FloatArray,
               sizes: FlexSizes, tail: FloatArray) -> float:
    """The nozzle command at the actuator's input (before any delay): the control law
    (``sensed_law``; without bending the paper's β_cmd = K_p·(θ - θ_ref) + K_i·z + K_d·q)
    through the command filters, command = C_f x_f + D_f u_c (``sizes``:
    ``flex_sizes(flex)``, decoded once per flight)."""
    modes = sizes.modes
    u = sensed_law(theta, q, z, row, flex, modes, tail)
    f = sizes.filters
    p = FLEX_HEADER + MODE_FIELDS * modes + f * f + f
    gain = flex[p + f]  # D_f: 1 without filters (skipped then, off the critical path)
    value: float = u if gain == 1.0 else gain * u
    for j in range(f):
        value += flex[p + j] * tail[2 * modes + j]
    return value


@njit(cache=True, inline="always", error_model="numpy")
def rates(w: float, theta: float, q: float, z: float, act_1: float, act_2: float,
          tail: FloatArray, row: FloatArray, inputs: Inputs, actuator: Actuator,
          limits: Limits, flex: FloatArray, sizes: FlexSizes, d_tail: FloatArray,
          ) -> tuple[float, float, float, float, float, float, float]:
    """The loop's equations, once: (β, dw/dt, dθ/dt, dq/dt, dz/dt, d act_1/dt, d act_2/dt)
    (Eqs. 14-15, the actuator) and, into ``d_tail``, the rates of ``tail`` (the bending
    modes' η_i, η_i' and the command filters' states of ``flex``, in ``state_layout``'s
    order after the actuator's states).

    The rigid body and the actuator are scalars (``act_1``/``act_2``: β and dβ/dt of the
    lagged actuators, 0 where the model has no such state, and their rates are then 0), so
    the integrator keeps them in registers. ``inputs`` are the wind factor and the nozzle
    command (``Inputs``); ``row`` one coefficient row (``COLUMN_NAMES``), whose wind column
    times the wind factor is the wind speed (m/s). ``actuator`` is the model (``Actuator``;
    its delay is the integrator's), ``limits`` clip the command and the lagged actuator's
    rate (``Limits``); ``sizes`` is ``flex_sizes(flex)``.
    """
    command = inputs.command
    beta_max, rate_limit = limits.beta_max, limits.rate_limit
    omega, zeta = actuator.omega, actuator.zeta
    modes, filters = sizes.modes, sizes.filters
    d_1 = 0.0
    d_2 = 0.0
    if actuator.model == ACTUATOR_IDEAL:
        beta = clip(command, beta_max)
    else:
        beta = clip(act_1, beta_max)
        if actuator.model == ACTUATOR_FIRST_ORDER:
            d_1 = clip(omega * (clip(command, beta_max) - act_1), rate_limit)
        else:
            d_1 = clip(act_2, rate_limit)
            d_2 = (omega * omega * (clip(command, beta_max) - act_1)
                   - 2.0 * zeta * omega * act_2)
    alpha = (w - inputs.wind_factor * row[WIND]) * row[INV_U]
    d_w = (-row[Z_ALPHA] * alpha + row[Z_BETA] * beta - row[G_SIN]
           - row[G_COS] * (theta - row[THETA_0]) + row[U] * q)
    d_q = -row[MU_Q] * q + row[MU_ALPHA] * alpha - row[MU_BETA] * beta
    f = filters
    theta_s = theta
    for i in range(modes):  # η'' + 2ζωη' + ω²η = g·β, the domain model of the flexible body
        p = FLEX_HEADER + MODE_FIELDS * i
        wi = flex[p + MODE_OMEGA]
        eta, eta_rate = tail[2 * i], tail[2 * i + 1]
        d_tail[2 * i] = eta_rate
        d_tail[2 * i + 1] = (flex[p + MODE_GAIN] * beta - wi * wi * eta
                             - 2.0 * flex[p + MODE_ZETA] * wi * eta_rate)
        theta_s += flex[p + MODE_ATTITUDE_SLOPE] * eta
    d_z = theta_s - row[THETA_REF]
    if f > 0:  # x_f' = A_f x_f + B_f u_c
        u = sensed_law(theta, q, z, row, flex, modes, tail)
        start = 2 * modes
        p = FLEX_HEADER + MODE_FIELDS * modes
        for j in range(f):
            value = flex[p + f * f + j] * u
            for k in range(f):
                value += flex[p + f * j + k] * tail[start + k]
            d_tail[start + j] = value
    return beta, d_w, q, d_q, d_z, d_1, d_2


@njit(cache=True, inline="always", error_model="numpy")
def controller_command(x: FloatArray, row: FloatArray, flex: FloatArray) -> float:
    """``command_of`` on a whole state vector ``x`` (``state_layout``'s order)."""
    sizes = flex_sizes(flex)
    base = x.size - 2 * sizes.modes - sizes.filters
    return command_of(x[THETA], x[Q], x[Z_INT], row, flex, sizes, x[base:])


@njit(cache=True, inline="always", error_model="numpy")
def loop_rates(x: FloatArray, row: FloatArray, inputs: Inputs, actuator: Actuator,
               limits: Limits, flex: FloatArray, dx: FloatArray) -> float:
    """``rates`` on a whole state vector: dx/dt of every state into ``dx``; returns β (rad)."""
    n_act = actuator_states_of(actuator.model)
    act_1 = x[ACT_1] if n_act > 0 else 0.0
    act_2 = x[ACT_2] if n_act > 1 else 0.0
    base = N_RIGID + n_act
    beta, d_w, d_theta, d_q, d_z, d_1, d_2 = rates(
        x[W], x[THETA], x[Q], x[Z_INT], act_1, act_2, x[base:], row, inputs, actuator, limits,
        flex, flex_sizes(flex), dx[base:])
    dx[W] = d_w
    dx[THETA] = d_theta
    dx[Q] = d_q
    dx[Z_INT] = d_z
    if n_act > 0:
        dx[ACT_1] = d_1
    if n_act > 1:
        dx[ACT_2] = d_2
    return beta


@njit(cache=True, error_model="numpy")
def _rates_at(x: FloatArray, row: FloatArray, inputs: Inputs, actuator: Actuator,
              flex: FloatArray) -> FloatArray:
    dx = np.zeros(x.size)
    loop_rates(x, row, inputs, actuator, Limits(beta_max=math.inf, rate_limit=math.inf), flex, dx)
    return dx


@dataclass(frozen=True, slots=True)
class LinearLoop:
    """The loop at one coefficient row, linear, broken at the nozzle command.

    dx/dt = a·x + b·u + e·v,  y = c·x  with u the nozzle command at the actuator's input
    (rad), v the wind speed (m/s) and y the controller's command output (rad); no
    saturation, rate limit or delay (those are not linear). States as ``layout``. Closing
    the loop without delay (u = y) gives ``closed()``. Units: 1/s and SI/rad.
    """

    layout: StateLayout
    a: FloatArray  # (n, n)
    b: FloatArray  # (n, 1)
    c: FloatArray  # (1, n)
    e: FloatArray  # (n, 1)

    def closed(self) -> FloatArray:
        """State matrix of the closed loop, u = y (no delay)."""
        return np.asarray(self.a + self.b @ self.c, dtype=np.float64)


@njit(cache=True, error_model="numpy")
def linear_matrices(row: FloatArray, actuator: Actuator, flex: FloatArray, a: FloatArray,
                    b: FloatArray, c: FloatArray, work: FloatArray) -> None:
    """A (n, n), B (n) and C (n) of the loop at ``row`` into ``a``, ``b``, ``c``: ``loop_rates``
    and ``controller_command`` on unit vectors, their affine part (gravity, θ_ref) at the
    zero state subtracted, with no wind (``wind_factor`` 0). ``work`` is (3, n) scratch.
    Exact for the linear equations; the one extraction of ``linear_loop`` and of every
    batched linear analysis (``stability_screen``); the actuator's delay is not in them."""
    n = a.shape[0]
    unit, base, dx = work[0], work[1], work[2]
    free = Limits(beta_max=math.inf, rate_limit=math.inf)
    unit[:] = 0.0
    command_base = 0.0
    # j = -1: the zero state (the affine part); 0..n-1: the unit states; n: the unit
    # command. One call site of each inlined function (each site costs compile time).
    for j in range(-1, n + 1):
        if 0 <= j < n:
            unit[j] = 1.0
        dx[:] = 0.0
        loop_rates(unit, row, Inputs(wind_factor=0.0, command=1.0 if j == n else 0.0),
                   actuator, free, flex, dx)
        command = controller_command(unit, row, flex)
        if j < 0:
            for i in range(n):
                base[i] = dx[i]
            command_base = command
        elif j < n:
            for i in range(n):
                a[i, j] = dx[i] - base[i]
            c[j] = command - command_base
            unit[j] = 0.0
        else:
            for i in range(n):
                b[i] = dx[i] - base[i]


def linear_loop(row: FloatArray, actuator: int, omega: float, zeta: float,
                flex: FloatArray | None = None) -> LinearLoop:
    """A, B, C, E of the loop at ``row`` from ``loop_rates`` and ``controller_command``
    evaluated on unit vectors (the affine part, gravity and θ_ref, subtracted): exact for
    the linear equations, so every linear analysis uses the integrator's own model
    (``linear_matrices``; E, the wind's column, from a row whose wind is 1 m/s).
    ``flex`` adds the bending modes and command filters (``flex_parameters``)."""
    flex = no_flex() if flex is None else np.ascontiguousarray(flex, dtype=np.float64)
    layout = state_layout(actuator, flex)
    n = layout.n_states
    row = np.ascontiguousarray(row, dtype=np.float64)
    a = np.empty((n, n))
    b = np.empty(n)
    c = np.empty(n)
    model = Actuator(model=int(actuator), omega=float(omega), zeta=float(zeta), delay=0.0)
    linear_matrices(row, model, flex, a, b, c, np.empty((3, n)))
    still = row.copy()
    still[WIND] = 0.0
    zero = np.zeros(n)
    base = _rates_at(zero, still, Inputs(wind_factor=0.0, command=0.0), model, flex)
    windy = still.copy()
    windy[WIND] = 1.0
    e = (_rates_at(zero, windy, Inputs(wind_factor=1.0, command=0.0), model, flex)
         - base).reshape(n, 1)
    return LinearLoop(layout, a, b.reshape(n, 1), c.reshape(1, n), e)


def closed_loop_matrix(row: FloatArray, actuator: int, omega: float, zeta: float,
                       flex: FloatArray | None = None) -> FloatArray:
    """State matrix of the loop frozen at one coefficient row (no saturation, delay or limit),
    states as ``state_layout(actuator)``; its eigenvalues decide whether the closed loop is
    stable at that flight time. In 1/s."""
    return linear_loop(row, actuator, omega, zeta, flex).closed()
