"""A loop broken at one point: L(s) = e^(-sτ)·(c (sI - a)^-1 b + d), closed loop 1/(1 + k·L).

Units-free (rad/s, s). ``OpenLoop`` is a real single-input single-output state space and a
transport delay; the closed loop is negative feedback with a loop gain k (k = 1 nominal).
``LoopResponse`` evaluates L exactly (the delay as e^(-sτ), not approximated) at any complex
s, in modal form (poles and residues, one division per pole and point) when the state
matrix is safely diagonalisable, else by a batched linear solve.
``closed_loop_eigenvalues`` closes the loop with the delay as a Padé approximant
(``linear_loop.pade``), whose order ``pade_order_for`` chooses from the highest frequency
at which the loop matters.

The pitch loop's open loop is built from the one model of ``pitch_loop.linear_loop``:
``pitch_open_loop`` (β_cmd -> command with the actuator's states, L = -c (sI - a)^-1 b).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
from numba import njit

from reqtool.physics import linear_loop as ll
from reqtool.physics import pitch_loop as pl

FloatArray = npt.NDArray[np.float64]
ComplexArray = npt.NDArray[np.complex128]
IntArray = npt.NDArray[np.int64]

MODAL_CONDITION_LIMIT = 1e8  # eigenvector condition number above which the solve is used
MAX_PADE_ORDER = 16  # accurate to 1e-3 up to ωτ ≈ 22 (checked against control.pade)


@dataclass(frozen=True, slots=True)
class OpenLoop:
    """L(s) = e^(-s·delay)·(c (sI - a)^-1 b + d): a (n, n), b (n, 1), c (1, n) real."""

    a: FloatArray
    b: FloatArray
    c: FloatArray
    d: float
    delay: float

    @property
    def order(self) -> int:
        return int(self.a.shape[0])


@njit(cache=True, error_model="numpy")
def _modal_sums(s: ComplexArray, loop: IntArray, poles: ComplexArray,
                residues: ComplexArray, d: FloatArray, out: ComplexArray) -> None:
    """out[i] = Σ_j residues[loop[i], j] / (s[i] - poles[loop[i], j]) + d[loop[i]]."""
    n = poles.shape[1]
    for i in range(s.size):
        k = loop[i]
        re, im = 0.0, 0.0
        for j in range(n):
            xr = s[i].real - poles[k, j].real
            xi = s[i].imag - poles[k, j].imag
            rr, ri = residues[k, j].real, residues[k, j].imag
            size = xr * xr + xi * xi
            re += (rr * xr + ri * xi) / size
            im += (ri * xr - rr * xi) / size
        out[i] = complex(re + d[k], im)


class BatchResponse:
    """L of K ``OpenLoop`` s of one order at complex points, each point of its own loop
    (``at(s, loop)``: ``loop[i]`` is the index of the loop of ``s[i]``); ``poles`` (K, n)
    are the eigenvalues of their state matrices (one batched ``np.linalg.eig``). Each loop
    is evaluated in modal form (poles and residues) when its state matrix is safely
    diagonalisable, else by a linear solve. One loop's response is the batch of one
    (``LoopResponse``), so a campaign's batches and step 7's loops are the same arithmetic."""

    def __init__(self, loops: list[OpenLoop]) -> None:
        self.loops = loops
        k = len(loops)
        n = loops[0].order if loops else 0
        if any(loop.order != n for loop in loops):
            raise ValueError("a batch holds loops of one order")
        self.order = n
        self.d = np.array([loop.d for loop in loops], dtype=np.float64)
        self.delay = np.array([loop.delay for loop in loops], dtype=np.float64)
        self.residues = np.zeros((k, n), dtype=np.complex128)
        self.modal = np.zeros(k, dtype=np.bool_)
        if n == 0 or k == 0:
            self.poles = np.zeros((k, n), dtype=np.complex128)
            return
        self.a = np.stack([loop.a for loop in loops]).astype(np.float64)
        self.b = np.stack([loop.b for loop in loops]).astype(np.float64)
        self.c = np.stack([loop.c for loop in loops]).astype(np.float64)
        poles, vectors = np.linalg.eig(self.a)
        self.poles = np.asarray(poles, dtype=np.complex128)
        vectors = np.asarray(vectors, dtype=np.complex128)
        finite = np.all(np.isfinite(vectors), axis=(1, 2))
        inverse = np.full_like(vectors, np.nan)
        try:
            inverse[finite] = np.linalg.inv(vectors[finite])
        except np.linalg.LinAlgError:  # one is singular: each alone
            for i in np.flatnonzero(finite):
                try:
                    inverse[i] = np.linalg.inv(vectors[i])
                except np.linalg.LinAlgError:
                    finite[i] = False
        # the condition number in the Frobenius norm, an upper bound of the 2-norm's
        with np.errstate(invalid="ignore", over="ignore"):
            condition = np.linalg.norm(vectors, axis=(1, 2)) * np.linalg.norm(inverse,
                                                                              axis=(1, 2))
        self.modal = finite & (condition < MODAL_CONDITION_LIMIT)
        rows = np.flatnonzero(self.modal)
        left = (inverse[rows] @ self.b[rows].astype(np.complex128))[:, :, 0]
        right = (self.c[rows].astype(np.complex128) @ vectors[rows])[:, 0, :]
        self.residues[rows] = right * left

    def rational(self, s: ComplexArray, loop: IntArray) -> ComplexArray:
        """c (sI - a)^-1 b + d of loop ``loop[i]`` at ``s[i]`` (1/s)."""
        s = np.asarray(s, dtype=np.complex128).reshape(-1)
        loop = np.asarray(loop, dtype=np.int64).reshape(-1)
        if self.order == 0:
            return np.asarray(self.d[loop] + 0j, dtype=np.complex128)
        values = np.empty(s.size, dtype=np.complex128)
        modal = self.modal[loop]
        if modal.all():
            _modal_sums(s, loop, self.poles, self.residues, self.d, values)
        elif modal.any():
            part = np.empty(int(modal.sum()), dtype=np.complex128)
            _modal_sums(s[modal], loop[modal], self.poles, self.residues, self.d, part)
            values[modal] = part
        if not modal.all():
            rest = ~modal
            own = loop[rest]
            matrices = s[rest][:, None, None] * np.eye(self.order) - self.a[own]
            x = np.linalg.solve(matrices, self.b[own].astype(np.complex128))
            values[rest] = (self.c[own] @ x)[:, 0, 0] + self.d[own]
        return values

    def at(self, s: ComplexArray, loop: IntArray) -> ComplexArray:
        """L(s) with the delay exact."""
        s = np.asarray(s, dtype=np.complex128).reshape(-1)
        loop = np.asarray(loop, dtype=np.int64).reshape(-1)
        value = self.rational(s, loop)
        delay = self.delay[loop]
        return np.asarray(np.where(delay > 0.0, value * np.exp(-s * delay), value),
                          dtype=np.complex128)

    def jw(self, omega: FloatArray, loop: IntArray) -> ComplexArray:
        """L(jω) at the angular frequencies ``omega`` (rad/s) of loops ``loop``."""
        return self.at(np.asarray(1j * np.asarray(omega, dtype=np.float64).reshape(-1),
                                  dtype=np.complex128), loop)


class LoopResponse:
    """L of one ``OpenLoop`` at any complex s (``at``) or on the imaginary axis (``jw``);
    ``poles`` are the eigenvalues of its state matrix (the open-loop poles, 1/s). A batch
    of one loop (``BatchResponse``)."""

    def __init__(self, loop: OpenLoop) -> None:
        self.loop = loop
        self.batch = BatchResponse([loop])
        self.poles = self.batch.poles[0]

    @property
    def _modal(self) -> tuple[ComplexArray, ComplexArray] | None:
        """(poles, residues) when the modal form is used, else None (the solve)."""
        if not self.batch.modal[0]:
            return None
        return self.poles, self.batch.residues[0]

    def rational(self, s: ComplexArray) -> ComplexArray:
        """c (sI - a)^-1 b + d at the complex frequencies ``s`` (1/s)."""
        s = np.asarray(s, dtype=np.complex128)
        return np.asarray(self.batch.rational(s, np.zeros(s.size, dtype=np.int64))
                          .reshape(s.shape), dtype=np.complex128)

    def at(self, s: ComplexArray) -> ComplexArray:
        """L(s) with the delay exact."""
        s = np.asarray(s, dtype=np.complex128)
        return np.asarray(self.batch.at(s, np.zeros(s.size, dtype=np.int64))
                          .reshape(s.shape), dtype=np.complex128)

    def jw(self, omega: FloatArray) -> ComplexArray:
        """L(jω) at the angular frequencies ``omega`` (rad/s)."""
        return self.at(np.asarray(1j * np.asarray(omega, dtype=np.float64),
                                  dtype=np.complex128))


def transmission_zeros_batch(response: BatchResponse) -> list[ComplexArray]:
    """The finite zeros of each loop's c (sI - a)^-1 b + d (1/s), for placing frequency
    points.

    With d ≠ 0 the eigenvalues of a - b c / d. Otherwise, with relative degree r (the first
    Markov parameter c a^(r-1) b that is not negligible), the zero dynamics
    (I - b c a^(r-1) / (c a^(r-1) b))·a, whose spectrum is the n - r zeros and r
    eigenvalues at 0 (dropped, the r of smallest modulus). Batched eigenvalues."""
    k, n = response.poles.shape
    out: list[ComplexArray] = [np.zeros(0, dtype=np.complex128)] * k
    if n == 0 or k == 0:
        return out
    a, b, c, d = response.a, response.b, response.c, response.d
    direct = np.flatnonzero(d != 0.0)
    if direct.size:
        values = np.linalg.eigvals(a[direct] - b[direct] @ c[direct] / d[direct, None, None])
        for i, v in zip(direct, values, strict=True):
            out[i] = np.asarray(v, dtype=np.complex128)
    scale = np.linalg.norm(a, axis=(1, 2))
    scale = np.where(scale == 0.0, 1.0, scale)
    size_cb = np.linalg.norm(c, axis=(1, 2)) * np.linalg.norm(b, axis=(1, 2))
    todo = d == 0.0
    power = np.broadcast_to(np.eye(n), (k, n, n)).copy()
    eye = np.eye(n)
    for r in range(1, n + 1):
        if not todo.any():
            break
        markov = (c @ power @ b)[:, 0, 0]
        hit = todo & (np.abs(markov) > 1e-10 * size_cb * scale ** (r - 1))
        if hit.any():
            rows = np.flatnonzero(hit)
            zero_dynamics = (eye - b[rows] @ (c[rows] @ power[rows])
                             / markov[rows, None, None]) @ a[rows]
            values = np.linalg.eigvals(zero_dynamics)
            for i, v in zip(rows, values, strict=True):
                order = np.argsort(np.abs(v))
                out[i] = np.asarray(v[order[r:]], dtype=np.complex128)
            todo &= ~hit
        power = power @ a
    return out


def transmission_zeros(loop: OpenLoop) -> ComplexArray:
    """``transmission_zeros_batch`` of one loop."""
    return transmission_zeros_batch(BatchResponse([loop]))[0]


def pade_order_for(delay: float, omega: float) -> int:
    """A Padé order whose error |e^(-jωτ) - P(jω)| stays below about 1e-3 up to ``omega``
    (rad/s): order ≥ ωτ + 4 (measured: order 8 holds to ωτ ≈ 9, order 16 to ωτ ≈ 22)."""
    if delay <= 0.0:
        return 0
    return int(min(MAX_PADE_ORDER, max(4, math.ceil(omega * delay) + 4)))


def closed_loop_matrix(loop: OpenLoop, gain: float = 1.0, pade_order: int = 8) -> FloatArray:
    """State matrix of the closed loop u = -gain·y around L (the delay as the Padé
    approximant of ``pade_order`` at the loop's input); its eigenvalues decide stability."""
    delay = ll.pade(loop.delay, pade_order if loop.delay > 0 else 0)
    n, m = loop.order, delay.order
    # x' = a x + b (cp xp + dp u), xp' = ap xp + bp u, y = c x + d (cp xp + dp u)
    a = np.zeros((n + m, n + m))
    a[:n, :n] = loop.a
    a[:n, n:] = loop.b @ delay.c
    a[n:, n:] = delay.a
    b = np.vstack([loop.b * delay.d, delay.b])
    c = np.hstack([loop.c, loop.d * delay.c])
    d = loop.d * delay.d
    denominator = 1.0 + gain * d
    if abs(denominator) < 1e-12:
        raise ValueError("algebraic loop: 1 + k·D = 0")
    return np.asarray(a - gain * (b @ c) / denominator, dtype=np.float64)


def closed_loop_eigenvalues(loop: OpenLoop, gain: float = 1.0,
                            pade_order: int = 8) -> ComplexArray:
    """Eigenvalues (1/s) of ``closed_loop_matrix``."""
    matrix = closed_loop_matrix(loop, gain, pade_order)
    if matrix.size == 0:
        return np.zeros(0, dtype=np.complex128)
    return np.asarray(np.linalg.eigvals(matrix), dtype=np.complex128)


def pitch_open_loop(row: FloatArray, actuator: int, omega: float, zeta: float,
                    flex: FloatArray, delay: float) -> OpenLoop:
    """The pitch loop of ``pitch_loop`` at one coefficient row, broken at the nozzle command
    with the actuator's states and its transport delay (s): the physical loop is positive
    (u = y closes it), so L = -c (sI - a)^-1 b·e^(-sτ) and the closed loop is 1/(1 + L)."""
    lin = pl.linear_loop(row, actuator, omega, zeta, flex)
    return OpenLoop(lin.a, lin.b, -lin.c, 0.0, delay)
