"""The pitch loop frozen at one flight time as linear state-space pieces (frequency domain).

Units-free: SI and radians, plain float arrays. The loop of Fig. 2 with the flexible body is
a ring of single-input single-output pieces, each a ``StateSpace``:

    β ──> plant + controller G(s) ──> command filters F(s) ──> e^(-sτ) ──> actuator A(s) ──> β

``G`` is the rigid body of Eqs. 14-15 (states w, θ, q) with the bending modes of the domain
model (η_i'' + 2ζ_i ω_i η_i' + ω_i² η_i = g_i β, sensed θ_s = θ + Σ σ_att,i η_i and
q_s = q + Σ σ_rate,i η_i'), the attitude-error integral z' = θ_s and the control law of Fig. 2,
u_c = K_p θ_s + K_i z + K_d q_s (the same coefficient row and signs as the time-domain kernel
``pitch_loop``). Around the ring the physical loop is positive (β = A·e^(-sτ)·F·G·β), so the
loop broken at the nozzle command, with the closed loop 1/(1 + L), is L(s) = -A·e^(-sτ)·F·G.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from reqtool.physics import pitch_loop as pl

FloatArray = npt.NDArray[np.float64]
ComplexArray = npt.NDArray[np.complex128]


@dataclass(frozen=True, slots=True)
class StateSpace:
    """x' = a x + b u, y = c x + d u (single input, single output; b (n, 1), c (1, n))."""

    a: FloatArray
    b: FloatArray
    c: FloatArray
    d: float

    @property
    def order(self) -> int:
        return int(self.a.shape[0])

    def response(self, omega: FloatArray) -> ComplexArray:
        """The frequency response at the angular frequencies ``omega`` (rad/s)."""
        omega = np.asarray(omega, dtype=np.float64)
        if self.order == 0:
            return np.full(omega.shape, complex(self.d), dtype=np.complex128)
        n = self.order
        flat = omega.reshape(-1)
        matrices = (1j * flat)[:, None, None] * np.eye(n) - self.a
        rhs = np.broadcast_to(self.b.astype(np.complex128), (flat.size, n, 1))
        x = np.linalg.solve(matrices, rhs)
        values = (self.c @ x)[:, 0, 0] + self.d
        return np.asarray(values.reshape(omega.shape), dtype=np.complex128)

    def dc_gain(self) -> complex | None:
        """G(0), or None when a pole sits at the origin (an integrator)."""
        if self.order == 0:
            return complex(self.d)
        try:
            x = np.linalg.solve(-self.a, self.b)
        except np.linalg.LinAlgError:
            return None
        if not np.all(np.isfinite(x)) or np.linalg.cond(self.a) > 1e13:
            return None
        return complex((self.c @ x)[0, 0] + self.d)


GAIN_ONE = StateSpace(np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), 1.0)


@dataclass(frozen=True, slots=True)
class BendingMode:
    """One bending mode: ω (rad/s), ζ, g (m/s² per rad of β), slopes σ (rad/m)."""

    omega: float
    zeta: float
    nozzle_gain: float
    attitude_slope: float
    rate_slope: float


def series(*pieces: StateSpace) -> StateSpace:
    """The pieces in a chain, the output of each driving the next."""
    result = GAIN_ONE
    for piece in pieces:
        n1, n2 = result.order, piece.order
        a = np.zeros((n1 + n2, n1 + n2))
        a[:n1, :n1] = result.a
        a[n1:, :n1] = piece.b @ result.c
        a[n1:, n1:] = piece.a
        b = np.vstack([result.b, piece.b * result.d])
        c = np.hstack([piece.d * result.c, piece.c])
        result = StateSpace(a, b, c, piece.d * result.d)
    return result


def transfer_function(num: Sequence[float], den: Sequence[float]) -> StateSpace:
    """A proper rational function in s (coefficients highest power first) in controllable
    canonical form. The caller checks properness (len(num) <= len(den), den[0] != 0)."""
    den_a = np.trim_zeros(np.asarray(den, dtype=np.float64), "f")
    n = den_a.size - 1
    lead = float(den_a[0])
    den_n = den_a / lead
    num_a = np.trim_zeros(np.asarray(num, dtype=np.float64), "f")
    num_n = np.concatenate([np.zeros(n + 1 - num_a.size), num_a]) / lead
    d = float(num_n[0])
    if n == 0:
        return StateSpace(np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), d)
    a = np.zeros((n, n))
    a[:-1, 1:] = np.eye(n - 1)
    a[-1, :] = -den_n[:0:-1]
    b = np.zeros((n, 1))
    b[-1, 0] = 1.0
    c = (num_n[:0:-1] - d * den_n[:0:-1]).reshape(1, n)
    return StateSpace(a, b, c, d)


def lowpass(omega: float, zeta: float) -> StateSpace:
    """Second-order low-pass ω²/(s² + 2ζωs + ω²)."""
    return transfer_function([omega * omega], [1.0, 2.0 * zeta * omega, omega * omega])


def notch_dampings(omega: float, width: float, depth_db: float) -> tuple[float, float]:
    """(ζ_zero, ζ_pole) of a notch at ω whose poles' half-power width is ``width`` (rad/s)
    and whose gain at ω is -``depth_db``: ζ_pole = width / (2ω), ζ_zero = ζ_pole·10^(-D/20)."""
    zeta_pole = width / (2.0 * omega)
    return zeta_pole * 10.0 ** (-depth_db / 20.0), zeta_pole


def notch(omega: float, width: float, depth_db: float) -> StateSpace:
    """(s² + 2ζ_z ω s + ω²)/(s² + 2ζ_p ω s + ω²): unit gain far from ω, -depth at ω."""
    zeta_zero, zeta_pole = notch_dampings(omega, width, depth_db)
    w2 = omega * omega
    return transfer_function([1.0, 2.0 * zeta_zero * omega, w2],
                             [1.0, 2.0 * zeta_pole * omega, w2])


def actuator_piece(model: int, omega: float, zeta: float) -> StateSpace:
    """The actuator of the kernel (``pitch_loop.ACTUATOR_*``) as a state-space piece."""
    if model == pl.ACTUATOR_IDEAL:
        return GAIN_ONE
    if model == pl.ACTUATOR_FIRST_ORDER:
        return transfer_function([omega], [1.0, omega])
    return lowpass(omega, zeta)


def actuator_response(model: int, omega_n: float, zeta: float, delay: float,
                      omega: FloatArray) -> ComplexArray:
    """A(jω)·e^(-jωτ) in closed form: the delay is exact, not a Padé approximant."""
    s = 1j * np.asarray(omega, dtype=np.float64)
    if model == pl.ACTUATOR_IDEAL:
        value = np.ones_like(s)
    elif model == pl.ACTUATOR_FIRST_ORDER:
        value = omega_n / (s + omega_n)
    else:
        value = omega_n * omega_n / (s * s + 2.0 * zeta * omega_n * s + omega_n * omega_n)
    return np.asarray(value * np.exp(-s * delay), dtype=np.complex128)


def pade(delay: float, order: int) -> StateSpace:
    """The [order/order] Padé approximant of e^(-sτ), for closed-loop eigenvalues only."""
    if delay <= 0.0 or order <= 0:
        return GAIN_ONE
    coefficients = [math.factorial(2 * order - k) * math.factorial(order)
                    / (math.factorial(2 * order) * math.factorial(k)
                       * math.factorial(order - k)) for k in range(order + 1)]
    den = [c * delay ** k for k, c in enumerate(coefficients)][::-1]
    num = [c * (-delay) ** k for k, c in enumerate(coefficients)][::-1]
    return transfer_function(num, den)


def pade_order(delay: float, fastest: float) -> int:
    """A Padé order whose phase error is negligible up to ``fastest`` rad/s (ωτ ≲ order)."""
    if delay <= 0.0:
        return 0
    return int(min(10, max(3, math.ceil(1.5 * fastest * delay) + 2)))


def plant_controller(row: FloatArray, modes: Sequence[BendingMode] = ()) -> StateSpace:
    """G(s): nozzle angle β (rad) to the control-law output u_c (rad), frozen at ``row``.

    States (w, θ, q, z, η_1, η_1', ...): Eqs. 14-15 linearised about the row (no wind, the
    gravity term as -g cos θ_0 Δθ), the bending modes, the integral of the sensed attitude
    error, and u_c = K_p θ_s + K_i z + K_d q_s (Fig. 2, the kernel's control law).
    """
    n = 4 + 2 * len(modes)
    a = np.zeros((n, n))
    b = np.zeros((n, 1))
    c = np.zeros((1, n))
    u = row[pl.U]
    w_, theta, q, z = 0, 1, 2, 3
    a[w_, w_] = -row[pl.Z_ALPHA] / u
    a[w_, theta] = -row[pl.GRAVITY] * math.cos(row[pl.THETA_0])
    a[w_, q] = u
    b[w_, 0] = row[pl.Z_BETA]
    a[theta, q] = 1.0
    a[q, w_] = row[pl.MU_ALPHA] / u
    a[q, q] = -row[pl.MU_Q]
    b[q, 0] = -row[pl.MU_BETA]
    a[z, theta] = 1.0
    c[0, theta] = row[pl.K_P]
    c[0, q] = row[pl.K_D]
    c[0, z] = row[pl.K_I]
    for index, mode in enumerate(modes):
        eta, rate = 4 + 2 * index, 5 + 2 * index
        a[eta, rate] = 1.0
        a[rate, eta] = -mode.omega * mode.omega
        a[rate, rate] = -2.0 * mode.zeta * mode.omega
        b[rate, 0] = mode.nozzle_gain
        a[z, eta] = mode.attitude_slope  # z' = θ_s
        c[0, eta] = row[pl.K_P] * mode.attitude_slope
        c[0, rate] = row[pl.K_D] * mode.rate_slope
    return StateSpace(a, b, c, 0.0)


def closed_loop_ring(pieces: Sequence[StateSpace], loop_gain: float = 1.0) -> FloatArray:
    """State matrix of the ring of ``pieces`` closed on itself (the physical, positive loop),
    with ``loop_gain`` multiplying L. Its eigenvalues decide stability."""
    chain = series(*pieces)
    k = loop_gain
    if abs(1.0 - k * chain.d) < 1e-12:
        raise ValueError("algebraic loop: 1 - k·D = 0")
    return np.asarray(chain.a + chain.b @ (k * chain.c) / (1.0 - k * chain.d),
                      dtype=np.float64)
