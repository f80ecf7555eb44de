"""Step 7: stability margins at frozen flight times and the actuator bandwidth they need.

At each frozen time the coefficient row of the flight model (the same rows the kernel flies)
gives the linear loop of ``reqtool.physics.linear_loop``: rigid body (Eqs. 14-15), bending
modes, control law (Fig. 2), the command filters and the actuator with its exact delay. The
loop broken at the nozzle command gives the margins (``reqtool.physics.margins``); the
closed-loop eigenvalues (delay as a Padé approximant) say whether the loop is stable.
Then, over all times, the derived requirement: the smallest actuator bandwidth (the file's
model and damping; second order with ζ = 0.7 for an ideal actuator) at which every
criterion holds at every time, by a logarithmic scan plus bisection to 1 %, the largest one
when a bending criterion bounds it from above, and the largest transport delay.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from reqtool.analyze.flex import flex_array, mode_rows
from reqtool.analyze.flight import FlightModel, coefficient_rows
from reqtool.analyze.spec import AnalysisSpec
from reqtool.analyze.stability_spec import StabilityCriteria
from reqtool.physics import linear_loop as ll
from reqtool.physics import margins as mg
from reqtool.physics import pitch_loop as pl

FloatArray = npt.NDArray[np.float64]
ComplexArray = npt.NDArray[np.complex128]
TWO_PI = 2.0 * math.pi
SEARCH_ZETA = 0.7  # damping of the second-order actuator searched for an ideal one
SEARCH_POINTS = 25
RELATIVE_RESOLUTION = 0.01
DEFAULT_SEARCH_HZ = (0.1, 100.0)
STABLE_TOLERANCE = 1e-9  # 1/s: a real part above this is unstable


@dataclass(frozen=True, slots=True)
class ActuatorCase:
    """The actuator of one evaluation: kernel model code, ω_n (rad/s), ζ, delay (s)."""

    model: int
    omega: float
    zeta: float
    delay: float


@dataclass(slots=True)
class ModeResult:
    frequency_hz: float
    peak_hz: float
    gain_margin_db: float
    phase_margin_deg: float | None
    meets_criteria: bool


@dataclass(slots=True)
class StabilityPoint:
    """The margins at one frozen time (dB, degrees, Hz, s)."""

    time_s: float
    stable: bool
    max_eigenvalue_real: float  # 1/s
    worst_eigenvalue: complex
    gain_margin_low_db: float | None
    gain_margin_high_db: float | None
    phase_margin_deg: float | None
    crossover_hz: float | None
    delay_margin_s: float | None
    bending: list[ModeResult] = field(default_factory=list)
    failures: list[str] = field(default_factory=list)
    margins_reason: str | None = None  # why the margins are None (an unstable loop)

    @property
    def criteria_met(self) -> bool:
        return not self.failures


class FrozenLoop:
    """The loop at one time without its actuator, from the one model of the kernel
    (``pitch_loop.linear_loop`` with the ideal actuator and the file's ``flex``: rigid body,
    bending modes, control law, command filters): G·F on a grid, and exactly at any ω."""

    def __init__(self, time: float, row: FloatArray, flex: FloatArray,
                 mode_omegas: list[float], fastest: float) -> None:
        self.time = time
        self.row = row
        self.flex = flex
        self.mode_omegas = mode_omegas
        lin = pl.linear_loop(row, pl.ACTUATOR_IDEAL, 0.0, 0.0, flex)
        # u = y closes the physical loop: the path β -> command is c (sI - a)^-1 b
        self.path = ll.StateSpace(lin.a, lin.b, lin.c, 0.0)
        eigen = np.linalg.eigvals(self.path.a)
        self.fastest = max([fastest, *[abs(v) for v in eigen]])
        self.omega = mg.frequency_grid([*[abs(v) for v in eigen], fastest])
        self.response = self.path.response(self.omega)
        self.at_zero = _limit_at_zero(self.path)
        self._modal = _modal_form(self.path)

    def path_at(self, omega: FloatArray) -> ComplexArray:
        if self._modal is None:
            return self.path.response(omega)
        poles, residues, d = self._modal
        s = 1j * np.asarray(omega, dtype=np.float64)
        return np.asarray((residues[None, :] / (s[:, None] - poles[None, :])).sum(axis=1) + d,
                          dtype=np.complex128)

    def loop(self, actuator: ActuatorCase, omega: FloatArray | None = None) -> ComplexArray:
        """L(jω) = -A(jω)·e^(-jωτ)·F(jω)·G(jω) on the grid (or at ``omega``)."""
        if omega is None:
            omega, path = self.omega, self.response
        else:
            path = self.path_at(omega)
        act = ll.actuator_response(actuator.model, actuator.omega, actuator.zeta,
                                   actuator.delay, omega)
        return np.asarray(-act * path, dtype=np.complex128)

    def eigenvalues(self, actuator: ActuatorCase, loop_gain: float = 1.0
                    ) -> npt.NDArray[np.complex128]:
        """Closed-loop eigenvalues, the actuator and its states from the same one model
        (``pitch_loop.linear_loop``), the delay as a Padé approximant."""
        lin = pl.linear_loop(self.row, actuator.model, actuator.omega, actuator.zeta,
                             self.flex)
        fastest = max(self.fastest, actuator.omega)
        pieces = [ll.StateSpace(lin.a, lin.b, lin.c, 0.0),
                  ll.pade(actuator.delay, ll.pade_order(actuator.delay, fastest))]
        return np.asarray(np.linalg.eigvals(ll.closed_loop_ring(pieces, loop_gain)),
                          dtype=np.complex128)

    def margins(self, actuator: ActuatorCase) -> mg.LoopMargins:
        response = self.loop(actuator)
        at_zero = None if self.at_zero is None else complex(-self.at_zero)  # A(0) = 1
        return mg.loop_margins(self.omega, response, lambda w: self.loop(actuator, w),
                               self.mode_omegas, at_zero)


def _limit_at_zero(path: ll.StateSpace) -> complex | None:
    """G·F(0) when the limit ω -> 0 is finite (no integrator in the loop), else None.

    Evaluated at two tiny frequencies rather than by inverting a: uncontrollable or
    unobservable poles at the origin (the attitude integral with K_i = 0) make a singular
    although the transfer function is finite there."""
    near = path.response(np.array([1e-7, 1e-8]))
    if not np.all(np.isfinite(near)) or abs(near[1]) > 2.0 * abs(near[0]) + 1e-300:
        return None
    return complex(near[1].real, 0.0) if abs(near[1].imag) <= 1e-5 * abs(near[1]) else None


def _modal_form(path: ll.StateSpace) -> tuple[ComplexArray, ComplexArray, float] | None:
    """Poles and residues of G·F when its state matrix is safely diagonalisable."""
    if path.order == 0:
        return None
    poles, vectors = np.linalg.eig(path.a)
    if np.linalg.cond(vectors) > 1e7:
        return None
    left = np.linalg.solve(vectors, path.b.astype(np.complex128))[:, 0]
    right = (path.c.astype(np.complex128) @ vectors)[0]
    return poles, right * left, path.d


def frozen_times(spec: AnalysisSpec) -> list[float]:
    if spec.stability is not None and spec.stability.times is not None:
        return [t.value for t in spec.stability.times]
    return [row.t.value for row in spec.vehicle.table]


def frozen_loops(spec: AnalysisSpec, model: FlightModel) -> list[FrozenLoop]:
    """The loop at every frozen time, from the coefficient rows the kernel flies."""
    times = np.array(frozen_times(spec), dtype=np.float64)
    gains = None
    if model.gains_designed:
        gains = ([g[0] for g in model.gains_designed],
                 np.array([g[1:] for g in model.gains_designed]))
    rows = coefficient_rows(spec, times, model.wind, gains)
    omegas = [float(w) for w in mode_rows(spec)[:, pl.MODE_OMEGA]]
    fastest = max([model.omega, *omegas, 1.0])
    flex = flex_array(spec)  # always: the time domain may fly the rigid loop only
    return [FrozenLoop(float(t), np.ascontiguousarray(row), flex, omegas, fastest)
            for t, row in zip(times, rows, strict=True)]


def file_actuator(model: FlightModel, spec: AnalysisSpec) -> ActuatorCase:
    delay = spec.actuator.delay.value if spec.actuator.delay is not None else 0.0
    return ActuatorCase(model.actuator, model.omega, model.zeta, delay)


def search_actuator(base: ActuatorCase, bandwidth_hz: float) -> ActuatorCase:
    """The file's actuator at another bandwidth (an ideal one becomes second order, ζ 0.7)."""
    if base.model == pl.ACTUATOR_IDEAL:
        return ActuatorCase(pl.ACTUATOR_SECOND_ORDER, TWO_PI * bandwidth_hz, SEARCH_ZETA,
                            base.delay)
    return ActuatorCase(base.model, TWO_PI * bandwidth_hz, base.zeta, base.delay)


def meets_criteria(loop: FrozenLoop, actuator: ActuatorCase, criteria: StabilityCriteria,
                   explain: bool = False) -> tuple[bool, list[str]]:
    """Whether every criterion holds at this time (the searches' question): the margins
    first, the eigenvalues only when the margins pass (or, ``explain``, to say "unstable"
    rather than quote the margins of an unstable loop)."""
    point = evaluate_point(loop, actuator, criteria, eigenvalues=False)
    if point.failures and not explain:
        return False, point.failures
    values = loop.eigenvalues(actuator)
    worst = complex(values[int(np.argmax(values.real))])
    if worst.real > STABLE_TOLERANCE:
        return False, [unstable_text(worst)]
    return not point.failures, point.failures


def evaluate_point(loop: FrozenLoop, actuator: ActuatorCase, criteria: StabilityCriteria,
                   eigenvalues: bool = True) -> StabilityPoint:
    """Margins, stability and the criteria's verdict at one frozen time (``eigenvalues``
    False: the margins' verdict alone, ``stable`` not computed)."""
    worst = 0j
    if eigenvalues:
        values = loop.eigenvalues(actuator)
        worst = complex(values[int(np.argmax(values.real))])
    stable = worst.real <= STABLE_TOLERANCE
    if not stable:
        return unstable_point(loop.time, worst)
    m = loop.margins(actuator)
    point = StabilityPoint(
        loop.time, stable, worst.real, worst, m.gain_margin_low_db, m.gain_margin_high_db,
        m.phase_margin_deg, None if m.crossover is None else m.crossover / TWO_PI,
        m.delay_margin_s)
    gm, pm = criteria.gain_margin.value, criteria.phase_margin.value
    bgm = criteria.bending_gain_margin.value
    bpm = criteria.bending_phase_margin.value if criteria.bending_phase_margin else None
    fail = point.failures
    if point.gain_margin_low_db is not None and point.gain_margin_low_db < gm:
        fail.append(f"gain margin below crossover {point.gain_margin_low_db:.3g} dB < {gm:g} dB")
    if point.gain_margin_high_db is not None and point.gain_margin_high_db < gm:
        fail.append(f"gain margin above crossover {point.gain_margin_high_db:.3g} dB < "
                    f"{gm:g} dB")
    if point.phase_margin_deg is None:
        fail.append("no rigid-body gain crossover")
    elif point.phase_margin_deg < pm:
        fail.append(f"phase margin {point.phase_margin_deg:.3g}° < {pm:g}°")
    for mode in m.bending:
        ok = mode.gain_margin_db >= bgm or (
            bpm is not None and mode.phase_margin_deg is not None
            and mode.phase_margin_deg >= bpm)
        point.bending.append(ModeResult(mode.omega / TWO_PI, mode.peak_omega / TWO_PI,
                                        mode.gain_margin_db, mode.phase_margin_deg, ok))
        if not ok:
            fail.append(f"bending mode {mode.omega / TWO_PI:.3g} Hz gain margin "
                        f"{mode.gain_margin_db:.3g} dB < {bgm:g} dB")
    return point


def all_points(loops: list[FrozenLoop], actuator: ActuatorCase,
               criteria: StabilityCriteria) -> list[StabilityPoint]:
    return [evaluate_point(loop, actuator, criteria) for loop in loops]


def unstable_text(worst: complex) -> str:
    """``unstable (eigenvalue 0.0766+3.17j 1/s, 0.505 Hz)``: the failure of an unstable time."""
    return (f"unstable (eigenvalue {worst.real:.3g}{worst.imag:+.3g}j 1/s, "
            f"{abs(worst.imag) / TWO_PI:.3g} Hz)")


def unstable_point(time: float, worst: complex) -> StabilityPoint:
    """A frozen time whose closed loop is unstable: a result (the criteria fail), with no
    margins (a margin measures the distance to instability of a stable loop)."""
    return StabilityPoint(time, False, worst.real, worst, None, None, None, None, None,
                          failures=[unstable_text(worst)],
                          margins_reason="the closed loop is unstable at this time: an "
                                         "unstable loop has no margins")
