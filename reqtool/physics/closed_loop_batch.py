"""The closed-loop state matrices of many dispersed loops at many flight times, and their
eigenvalues, compiled.

Units-free (1/s, s). The campaign asks of every run whether its closed loop is unstable at
some time of the window (issue 17). Building each run's matrices in Python (``pitch_loop.
linear_loop``, ``linear_loop.pade``, ``open_loop.closed_loop_matrix``) and numpy's
eigenvalues of each (a few µs of overhead per small matrix) would cost more than its flights;
``ring_matrices`` builds the same matrices in one compiled loop, and ``ring_eigenvalues``
also their eigenvalues, in parallel:

* the loop's A, B, C at a coefficient row from the one model (``pitch_loop.
  linear_matrices``), the row being the run's dispersed grid row (``grid[r]·scale +
  offset`` on its dispersed columns, 1/u recomputed, as ``loop_integrator.scaled_rows``);
* the delay as the [m/m] Padé approximant of e^(-sτ) (``pade_state_space``: the
  realisation of ``linear_loop.pade``, its unit-delay matrices scaled), and the ring closed on
  itself, [[A + B·d_p·C, B·c_p], [b_p·C, A_p]], as ``open_loop.closed_loop_matrix`` closes
  the plant in series with the Padé piece. Without delay, A + B·C.

* the eigenvalues (``eigenvalues``): the matrix balanced (Parlett and Reinsch's scaling by
  powers of 2, which the Padé states' wide range of magnitudes needs), reduced to upper
  Hessenberg form by Householder reflections, and the Hessenberg matrix's eigenvalues by the
  Francis double-shift QR iteration with deflation at negligible subdiagonals (the EISPACK
  ``balanc``, ``orthes`` and ``hqr`` algorithms of Wilkinson and Reinsch's Handbook for
  Automatic Computation, vol. II, 1971). No convergence within 30 iterations per eigenvalue
  gives NaN (the caller asks numpy then).

The tests hold every matrix to those Python functions and every eigenvalue to numpy's.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt
from numba import njit

from reqtool.physics import linear_loop as ll
from reqtool.physics.open_loop import MAX_PADE_ORDER
from reqtool.physics.pitch_loop import INV_U, N_COLUMNS, FloatArray, U, linear_matrices
from reqtool.physics.records import Actuator
from reqtool.physics.threads import over_slices

IntArray = npt.NDArray[np.int64]


def _unit_pade_table() -> tuple[FloatArray, ...]:
    """``linear_loop.pade(1, m)`` for every order m ≤ ``MAX_PADE_ORDER``, and per entry the
    power of 1/τ that scales it to ``linear_loop.pade(τ, m)``.

    Each section of that realisation is in s = p/τ, so each entry of its A, B, C is one
    monomial in 1/τ (its power read off the realisations at τ = 1 and τ = 2, checked to be
    an integer): scaling the unit realisation gives ``linear_loop.pade``'s own matrices for
    any delay, with no polynomial roots in the compiled loop."""
    top = MAX_PADE_ORDER + 1
    a, pa = np.zeros((top, top, top)), np.zeros((top, top, top))
    b, pb = np.zeros((top, top)), np.zeros((top, top))
    c, pc = np.zeros((top, top)), np.zeros((top, top))
    d = np.ones(top)
    for m in range(1, top):
        one, two = ll.pade(1.0, m), ll.pade(2.0, m)
        for unit, doubled, value, power in ((one.a, two.a, a[m, :m, :m], pa[m, :m, :m]),
                                            (one.b[:, 0], two.b[:, 0], b[m, :m], pb[m, :m]),
                                            (one.c[0], two.c[0], c[m, :m], pc[m, :m])):
            value[...] = unit
            nonzero = unit != 0.0
            exponent = np.zeros_like(unit)
            exponent[nonzero] = -np.log2(doubled[nonzero] / unit[nonzero])
            whole = np.round(exponent)
            if not np.allclose(exponent, whole, atol=1e-9):
                raise AssertionError(f"Padé order {m}: an entry is not a monomial in 1/τ")
            power[...] = whole
        d[m] = one.d
    return a, pa, b, pb, c, pc, d


PADE_A, PADE_PA, PADE_B, PADE_PB, PADE_C, PADE_PC, PADE_D = _unit_pade_table()


@njit(cache=True, error_model="numpy")
def pade_state_space(delay: float, order: int, a: FloatArray, b: FloatArray,
                     c: FloatArray) -> float:
    """The [order/order] Padé approximant of e^(-s·delay) exactly as ``linear_loop.pade``
    realises it (its all-pass sections in series), into ``a`` (m, m), ``b`` (m), ``c`` (m);
    returns d. The unit-delay realisation scaled entry by entry (``_unit_pade_table``)."""
    m = order
    inverse = 1.0 / delay
    for i in range(m):
        for j in range(m):
            a[i, j] = PADE_A[m, i, j] * inverse ** PADE_PA[m, i, j]
        b[i] = PADE_B[m, i] * inverse ** PADE_PB[m, i]
        c[i] = PADE_C[m, i] * inverse ** PADE_PC[m, i]
    d: float = PADE_D[m]
    return d


@njit(cache=True, inline="always", error_model="numpy")
def dispersed_row(grid: FloatArray, r: int, columns: IntArray, scales: FloatArray,
                  offsets: FloatArray, row: FloatArray) -> None:
    """Grid row ``r`` with ``columns`` scaled and offset, 1/u recomputed, into ``row`` (as
    ``loop_integrator.scaled_rows``; the wind column is the grid's, unused by A, B, C)."""
    for col in range(N_COLUMNS):
        row[col] = grid[r, col]
    for j in range(columns.size):
        row[columns[j]] = grid[r, columns[j]] * scales[j] + offsets[j]
    row[INV_U] = 1.0 / row[U]


@njit(cache=True, error_model="numpy")
def sample_rings(grid: FloatArray, rows: IntArray, columns: IntArray, scale: FloatArray,
                 offset: FloatArray, actuator: Actuator, order: int, flex: FloatArray,
                 out: FloatArray) -> None:
    """``out[t]`` (n + m, n + m): one sample's closed-loop matrix at grid row ``rows[t]``
    (its ``scale`` and ``offset`` of ``columns``), its ``actuator``'s delay (if > 0) as the
    Padé approximant of ``order`` m (0 without delay; ``out`` is then n × n)."""
    delay = actuator.delay
    size = out.shape[1]
    m = order if delay > 0.0 else 0
    n = size - m
    row = np.empty(N_COLUMNS)
    a = np.empty((n, n))
    b = np.empty(n)
    c = np.empty(n)
    work = np.empty((3, n))
    a_p = np.empty((m, m))
    b_p = np.empty(m)
    c_p = np.empty(m)
    d_p = pade_state_space(delay, m, a_p, b_p, c_p) if m > 0 else 1.0
    for t in range(rows.size):
        dispersed_row(grid, rows[t], columns, scale, offset, row)
        linear_matrices(row, actuator, flex, a, b, c, work)
        ring = out[t]
        for p in range(n):
            for q in range(n):
                ring[p, q] = a[p, q] + b[p] * (d_p * c[q])
            for q in range(m):
                ring[p, n + q] = b[p] * c_p[q]
        for p in range(m):
            for q in range(n):
                ring[n + p, q] = b_p[p] * c[q]
            for q in range(m):
                ring[n + p, n + q] = a_p[p, q]


@njit(cache=True, nogil=True, error_model="numpy")
def ring_matrices_of(start: int, stop: int, grid: FloatArray, rows: IntArray,
                     columns: IntArray, scales: FloatArray, offsets: FloatArray,
                     samples: IntArray, actuator: int, omegas: FloatArray, zetas: FloatArray,
                     delays: FloatArray, order: int, flexes: FloatArray, out: FloatArray,
                     ) -> None:
    """``ring_matrices`` for k in start..stop (serial, without the GIL)."""
    for k in range(start, stop):
        i = samples[k]
        sample_rings(grid, rows, columns, scales[i], offsets[i],
                     Actuator(model=actuator, omega=omegas[i], zeta=zetas[i], delay=delays[i]),
                     order, flexes[i if flexes.shape[0] > 1 else 0], out[k])


def ring_matrices(grid: FloatArray, rows: IntArray, columns: IntArray, scales: FloatArray,
                  offsets: FloatArray, samples: IntArray, actuator: int, omegas: FloatArray,
                  zetas: FloatArray, delays: FloatArray, order: int, flexes: FloatArray,
                  out: FloatArray) -> None:
    """``out[k, t]`` (n + m, n + m): ``sample_rings`` of sample ``samples[k]`` (its row of
    ``scales``, ``offsets``, ``omegas``, ``zetas``, ``delays`` and of ``flexes``, or the one
    row of ``flexes`` every sample shares) at grid row ``rows[t]``; slices of the samples
    in parallel threads (``threads.over_slices``)."""
    over_slices(lambda start, stop: ring_matrices_of(
        start, stop, grid, rows, columns, scales, offsets, samples, actuator, omegas, zetas,
        delays, order, flexes, out), samples.size)


@njit(cache=True, error_model="numpy")
def balance(a: FloatArray) -> None:
    """Scale the rows and columns of ``a`` in place by powers of 2 (a similarity: the
    eigenvalues are unchanged, exactly) until each row and column have similar norms."""
    n = a.shape[0]
    done = False
    while not done:
        done = True
        for i in range(n):
            column = row = 0.0
            for j in range(n):
                if j != i:
                    column += abs(a[j, i])
                    row += abs(a[i, j])
            if column == 0.0 or row == 0.0:
                continue
            total = column + row
            factor = 1.0
            while column < row / 2.0:
                factor *= 2.0
                column *= 4.0
            while column > row * 2.0:
                factor /= 2.0
                column /= 4.0
            if (column + row) / factor < 0.95 * total:
                done = False
                for j in range(n):
                    a[i, j] /= factor
                for j in range(n):
                    a[j, i] *= factor


@njit(cache=True, error_model="numpy")
def hessenberg(h: FloatArray) -> None:
    """Reduce ``h`` in place to upper Hessenberg form by Householder reflections (a
    similarity), zeros below the first subdiagonal."""
    n = h.shape[0]
    for k in range(n - 2):
        norm = 0.0
        for i in range(k + 1, n):
            norm += h[i, k] * h[i, k]
        norm = math.sqrt(norm)
        if norm == 0.0:
            continue
        alpha = -norm if h[k + 1, k] >= 0.0 else norm
        h[k + 1, k] -= alpha  # v = x - alpha e_1 in column k, P = I - 2 v vᵀ / vᵀv
        vv = 0.0
        for i in range(k + 1, n):
            vv += h[i, k] * h[i, k]
        for j in range(k + 1, n):  # P·H
            dot = 0.0
            for i in range(k + 1, n):
                dot += h[i, k] * h[i, j]
            factor = 2.0 * dot / vv
            for i in range(k + 1, n):
                h[i, j] -= factor * h[i, k]
        for i in range(n):  # (P·H)·P
            dot = 0.0
            for j in range(k + 1, n):
                dot += h[i, j] * h[j, k]
            factor = 2.0 * dot / vv
            for j in range(k + 1, n):
                h[i, j] -= factor * h[j, k]
        h[k + 1, k] = alpha
        for i in range(k + 2, n):
            h[i, k] = 0.0


@njit(cache=True, error_model="numpy")
def hessenberg_eigenvalues(h: FloatArray, real: FloatArray, imag: FloatArray) -> bool:
    """The eigenvalues of the upper Hessenberg ``h`` (destroyed) into ``real``, ``imag`` by
    the Francis double-shift QR iteration; False (and NaN) without convergence."""
    n = h.shape[0]
    norm = 0.0
    for i in range(n):
        for j in range(max(i - 1, 0), n):
            norm += abs(h[i, j])
    last = n - 1
    shift = 0.0  # the exceptional shifts applied so far
    x = y = w = 0.0
    while last >= 0:
        iterations = 0
        while True:
            low = last  # the lowest row of the active block: a negligible subdiagonal above
            while low >= 1:
                size = abs(h[low - 1, low - 1]) + abs(h[low, low])
                if size == 0.0:
                    size = norm
                if abs(h[low, low - 1]) + size == size:
                    h[low, low - 1] = 0.0
                    break
                low -= 1
            x = h[last, last]
            if low == last:  # one real eigenvalue
                real[last], imag[last] = x + shift, 0.0
                last -= 1
                break
            y = h[last - 1, last - 1]
            w = h[last, last - 1] * h[last - 1, last]
            if low == last - 1:  # a 2 × 2 block: two eigenvalues
                p = 0.5 * (y - x)
                q = p * p + w
                z = math.sqrt(abs(q))
                x += shift
                if q >= 0.0:
                    z = p + (z if p >= 0.0 else -z)
                    real[last - 1] = real[last] = x + z
                    if z != 0.0:
                        real[last] = x - w / z
                    imag[last - 1] = imag[last] = 0.0
                else:
                    real[last - 1] = real[last] = x + p
                    imag[last - 1], imag[last] = -z, z
                last -= 2
                break
            if iterations == 30:
                for i in range(n):
                    real[i] = imag[i] = math.nan
                return False
            if iterations == 10 or iterations == 20:  # an exceptional shift
                shift += x
                for i in range(last + 1):
                    h[i, i] -= x
                size = abs(h[last, last - 1]) + abs(h[last - 1, last - 2])
                x = y = 0.75 * size
                w = -0.4375 * size * size
            iterations += 1
            m = last - 2  # where two consecutive subdiagonals are small enough to start
            p = q = r = 0.0
            while m >= low:
                z = h[m, m]
                r = x - z
                size = y - z
                p = (r * size - w) / h[m + 1, m] + h[m, m + 1]
                q = h[m + 1, m + 1] - z - r - size
                r = h[m + 2, m + 1]
                size = abs(p) + abs(q) + abs(r)
                p /= size
                q /= size
                r /= size
                if m == low:
                    break
                u = abs(h[m, m - 1]) * (abs(q) + abs(r))
                v = abs(p) * (abs(h[m - 1, m - 1]) + abs(z) + abs(h[m + 1, m + 1]))
                if u + v == v:
                    break
                m -= 1
            for i in range(m + 2, last + 1):
                h[i, i - 2] = 0.0
                if i != m + 2:
                    h[i, i - 3] = 0.0
            for k in range(m, last):  # the double QR step on rows and columns m..last
                if k != m:
                    p = h[k, k - 1]
                    q = h[k + 1, k - 1]
                    r = h[k + 2, k - 1] if k != last - 1 else 0.0
                    x = abs(p) + abs(q) + abs(r)
                    if x != 0.0:
                        p /= x
                        q /= x
                        r /= x
                size = math.sqrt(p * p + q * q + r * r)
                if p < 0.0:
                    size = -size
                if size == 0.0:
                    continue
                if k == m:
                    if low != m:
                        h[k, k - 1] = -h[k, k - 1]
                else:
                    h[k, k - 1] = -size * x
                p += size
                x = p / size
                y = q / size
                z = r / size
                q /= p
                r /= p
                for j in range(k, last + 1):
                    p = h[k, j] + q * h[k + 1, j]
                    if k != last - 1:
                        p += r * h[k + 2, j]
                        h[k + 2, j] -= p * z
                    h[k + 1, j] -= p * y
                    h[k, j] -= p * x
                for i in range(low, min(last, k + 3) + 1):
                    p = x * h[i, k] + y * h[i, k + 1]
                    if k != last - 1:
                        p += z * h[i, k + 2]
                        h[i, k + 2] -= p * r
                    h[i, k + 1] -= p * q
                    h[i, k] -= p
    return True


@njit(cache=True, error_model="numpy")
def eigenvalues(matrix: FloatArray, work: FloatArray, real: FloatArray,
                imag: FloatArray) -> bool:
    """The eigenvalues of ``matrix`` (kept) into ``real``, ``imag``: balanced, Hessenberg,
    Francis QR; ``work`` (n, n) is scratch. False (NaN) without convergence."""
    n = matrix.shape[0]
    for i in range(n):
        for j in range(n):
            work[i, j] = matrix[i, j]
    balance(work)
    hessenberg(work)
    return hessenberg_eigenvalues(work, real, imag)


@njit(cache=True, nogil=True, error_model="numpy")
def ring_eigenvalues_of(start: int, stop: int, grid: FloatArray, rows: IntArray,
                        columns: IntArray, scales: FloatArray, offsets: FloatArray,
                        samples: IntArray, actuator: int, omegas: FloatArray,
                        zetas: FloatArray, delays: FloatArray, order: int, flexes: FloatArray,
                        out: npt.NDArray[np.complex128]) -> None:
    """``ring_eigenvalues`` for k in start..stop (serial, without the GIL)."""
    size = out.shape[2]
    rings = np.empty((rows.size, size, size))
    work = np.empty((size, size))
    real = np.empty(size)
    imag = np.empty(size)
    for k in range(start, stop):
        i = samples[k]
        sample_rings(grid, rows, columns, scales[i], offsets[i],
                     Actuator(model=actuator, omega=omegas[i], zeta=zetas[i], delay=delays[i]),
                     order, flexes[i if flexes.shape[0] > 1 else 0], rings)
        for t in range(rows.size):
            eigenvalues(rings[t], work, real, imag)
            for j in range(size):
                out[k, t, j] = complex(real[j], imag[j])


def ring_eigenvalues(grid: FloatArray, rows: IntArray, columns: IntArray, scales: FloatArray,
                     offsets: FloatArray, samples: IntArray, actuator: int,
                     omegas: FloatArray, zetas: FloatArray, delays: FloatArray, order: int,
                     flexes: FloatArray, out: npt.NDArray[np.complex128]) -> None:
    """``out[k, t]`` (n + m): the eigenvalues of ``ring_matrices``' matrix of sample
    ``samples[k]`` at grid row ``rows[t]`` (NaN where the iteration did not converge);
    slices of the samples in parallel threads (``threads.over_slices``)."""
    over_slices(lambda start, stop: ring_eigenvalues_of(
        start, stop, grid, rows, columns, scales, offsets, samples, actuator, omegas, zetas,
        delays, order, flexes, out), samples.size)


__all__ = ["balance", "dispersed_row", "eigenvalues", "hessenberg", "hessenberg_eigenvalues",
           "pade_state_space", "ring_eigenvalues", "ring_eigenvalues_of", "ring_matrices",
           "ring_matrices_of", "sample_rings"]
