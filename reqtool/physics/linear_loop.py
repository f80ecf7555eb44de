"""Linear state-space pieces of the frozen pitch loop for the frequency domain.

Units-free: SI and radians, plain float arrays. The loop itself (rigid body of Eqs. 14-15,
bending modes, control law of Fig. 2, command filters, actuator) is defined once, in
``pitch_loop`` (``linear_loop`` extracts its matrices from the kernel's own rates); this
module adds what the frequency domain needs around it: single-input single-output
``StateSpace`` pieces and their frequency responses, the filters' transfer functions
(low-pass, notch, general rational function) that become the kernel's filter states, the
actuator's response A(jω)·e^(-jωτ) in closed form with the delay exact (cross-checked in the
tests against ``pitch_loop.linear_loop`` with the actuator included), a Padé approximant of
the delay for closed-loop eigenvalues, and the ring closure. Around the ring the physical
loop is positive (β = A·e^(-sτ)·F·G·β), so the loop broken at the nozzle command, with the
closed loop 1/(1 + L), is L(s) = -A(s)·e^(-sτ)·F(s)·G(s).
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


GAIN_ONE = StateSpace(np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), 1.0)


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


def closed_loop_ring(pieces: Sequence[StateSpace], loop_gain: float = 1.0) -> FloatArray:
    """State matrix of the ring of ``pieces`` closed on itself (the physical, positive loop),
    with ``loop_gain`` multiplying L. Its eigenvalues decide stability."""
    chain = series(*pieces)
    k = loop_gain
    if abs(1.0 - k * chain.d) < 1e-12:
        raise ValueError("algebraic loop: 1 - k·D = 0")
    return np.asarray(chain.a + chain.b @ (k * chain.c) / (1.0 - k * chain.d),
                      dtype=np.float64)
