"""Step 7: stability margins at frozen flight times, judged against the criteria.

At each frozen time the coefficient row of the flight model (the same rows the kernel flies)
gives the linear loop of ``pitch_loop.linear_loop``: rigid body (Eqs. 14-15), bending modes,
control law (Fig. 2), command filters and the actuator, broken at the nozzle command, with
its exact delay (``physics.open_loop.pitch_open_loop``). ``physics.margins.loop_margins``
gives the verdict (stable, drift, unstable: ``closed_loop_poles.classify_poles``, the
drift threshold being ``criteria.min_time_to_double`` or the analysis window), the Nyquist
check and every margin; ``evaluate_point`` judges them:

- gain margins (every phase crossover) ≥ ``gain_margin``, except the phase crossovers on
  the resonance of a gain-stabilised mode, which that mode's own check covers (|L| there is
  below its peak);
- phase margin ≥ ``phase_margin`` over the gain crossovers, except those on the resonance
  of a phase-stabilised mode, which are the mode's (``bending_phase_margin``);
- each mode gain-stabilised by ≥ ``bending_gain_margin``, or, with
  ``bending_phase_margin`` given, phase-stabilised by at least that;
- a Nyquist count that disagrees with the eigenvalues fails (the margins are unconfirmed).

``slack`` is the worst relative distance to a criterion (≥ 0: every criterion holds), a
continuous measure the searches maximise between scan points.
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
from reqtool.physics import margins as mg
from reqtool.physics import open_loop as ol
from reqtool.physics import pitch_loop as pl
from reqtool.physics.closed_loop_poles import DRIFT, STABLE, UNSTABLE

FloatArray = npt.NDArray[np.float64]
ComplexArray = npt.NDArray[np.complex128]
TWO_PI = 2.0 * math.pi
SEARCH_ZETA = 0.7  # damping of the second-order actuator searched for an ideal one
SEARCH_POINTS = 25
RELATIVE_RESOLUTION = 0.01
DEFAULT_SEARCH_HZ = (0.1, 100.0)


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
    stabilised: str = "gain"  # "gain" or "phase"


# The criteria a frozen time is judged by (``StabilityPoint.failed``): key -> what fails.
CRITERIA = {"gain_margin_low": "gain margin below crossover",
            "gain_margin_high": "gain margin above crossover",
            "phase_margin": "phase margin",
            "bending": "a bending mode neither gain- nor phase-stabilised enough",
            "nyquist": "Nyquist count disagrees with the eigenvalues"}


@dataclass(slots=True)
class StabilityPoint:
    """The margins at one frozen time (dB, degrees, Hz, s)."""

    time_s: float
    stable: bool  # the verdict is "stable" (no closed-loop pole right of the axis)
    max_eigenvalue_real: float  # 1/s
    worst_eigenvalue: complex
    gain_margin_low_db: float | None
    gain_margin_high_db: float | None
    phase_margin_deg: float | None
    crossover_hz: float | None
    delay_margin_s: float | None
    bending: list[ModeResult] = field(default_factory=list)
    failures: list[str] = field(default_factory=list)
    # which criteria fail (``CRITERIA``' keys), one per failure text kind
    failed: set[str] = field(default_factory=set)
    margins_reason: str | None = None  # why the margins are None (an unstable loop)
    verdict: str = STABLE  # STABLE, DRIFT or UNSTABLE
    drift_time_to_double_s: float | None = None
    disk_gain_margin_db: float | None = None
    disk_phase_margin_deg: float | None = None
    margins: mg.LoopMargins | None = None
    slack: float = 0.0

    @property
    def criteria_met(self) -> bool:
        return not self.failures

    @property
    def has_margins(self) -> bool:
        return self.verdict != UNSTABLE


class FrozenLoop:
    """The loop at one time, from the one model of the kernel (``pitch_loop.linear_loop``
    with the file's ``flex``: rigid body, bending modes, control law, command filters), for
    any actuator; ``modes`` are the bending modes' (ω rad/s, ζ); a real unstable pole whose
    time to double is at least ``drift_time_to_double_s`` is a drift."""

    def __init__(self, time: float, row: FloatArray, flex: FloatArray,
                 modes: list[tuple[float, float]], drift_time_to_double_s: float = math.inf
                 ) -> None:
        self.time = time
        self.row = row
        self.flex = flex
        self.modes = modes
        self.drift_time_to_double_s = drift_time_to_double_s
        self._cached: tuple[ActuatorCase, ol.LoopResponse] | None = None

    @property
    def mode_omegas(self) -> list[float]:
        return [omega for omega, _ in self.modes]

    def open_loop(self, actuator: ActuatorCase) -> ol.OpenLoop:
        return ol.pitch_open_loop(self.row, actuator.model, actuator.omega, actuator.zeta,
                                  self.flex, actuator.delay)

    def response(self, actuator: ActuatorCase) -> ol.LoopResponse:
        if self._cached is None or self._cached[0] != actuator:
            self._cached = (actuator, ol.LoopResponse(self.open_loop(actuator)))
        return self._cached[1]

    def loop(self, actuator: ActuatorCase, omega: FloatArray) -> ComplexArray:
        """L(jω) = -A(jω)·e^(-jωτ)·F(jω)·G(jω) at ``omega`` (rad/s), the delay exact."""
        return self.response(actuator).jw(omega)

    def eigenvalues(self, actuator: ActuatorCase, loop_gain: float = 1.0,
                    pade_order: int | None = None) -> ComplexArray:
        """Closed-loop eigenvalues with ``loop_gain`` on L, the delay as a Padé
        approximant (by default the order the margins use at k = 1)."""
        loop = self.open_loop(actuator)
        if pade_order is None:
            pade_order = self.margins(actuator).pade_order
        return ol.closed_loop_eigenvalues(loop, loop_gain, pade_order)

    def margins(self, actuator: ActuatorCase, disk: bool = True) -> mg.LoopMargins:
        return mg.loop_margins(self.open_loop(actuator), self.modes,
                               self.drift_time_to_double_s, disk)


def drift_threshold(spec: AnalysisSpec) -> float:
    """The time to double (s) from which a real unstable pole is a drift: the criteria's
    ``min_time_to_double``, else the analysis window (simulation end - start)."""
    stability = spec.stability
    if stability is not None and stability.criteria.min_time_to_double is not None:
        return float(stability.criteria.min_time_to_double.value)
    return float(spec.simulation.end.value - spec.simulation.start.value)


def frozen_times(spec: AnalysisSpec) -> list[float]:
    if spec.stability is not None and spec.stability.times is not None:
        return [t.value for t in spec.stability.times]
    return [row.t.value for row in spec.vehicle.table]


def judged_rows(spec: AnalysisSpec, model: FlightModel) -> FloatArray:
    """Every coefficient row a campaign run's loop is flown or judged at: the flights' grid
    and step 7's frozen rows (``frozen_loops``: by default every vehicle-table row, also
    outside the simulated window). An offset of a table input is bounded over these."""
    times = np.array(frozen_times(spec), dtype=np.float64)
    rows = coefficient_rows(spec, times, model.wind, _designed_gains(model))
    return np.ascontiguousarray(np.vstack([model.grid, rows]))


def _designed_gains(model: FlightModel) -> tuple[list[float], FloatArray] | None:
    if not model.gains_designed:
        return None
    return ([g[0] for g in model.gains_designed],
            np.array([g[1:] for g in model.gains_designed]))


def frozen_loops(spec: AnalysisSpec, model: FlightModel) -> list[FrozenLoop]:
    """The loop at every frozen time, from the coefficient rows the kernel flies."""
    times = np.array(frozen_times(spec), dtype=np.float64)
    rows = coefficient_rows(spec, times, model.wind, _designed_gains(model))
    table = mode_rows(spec)
    modes = [(float(w), float(z)) for w, z in zip(table[:, pl.MODE_OMEGA],
                                                   table[:, pl.MODE_ZETA], strict=True)]
    flex = flex_array(spec)  # always: the time domain may fly the rigid loop only
    drift = drift_threshold(spec)
    return [FrozenLoop(float(t), np.ascontiguousarray(row), flex, modes, drift)
            for t, row in zip(times, rows, strict=True)]


@dataclass(frozen=True, slots=True)
class LoopDispersion:
    """One campaign run's own loop for step 7 (``reqtool analyze --case``): its table
    ``columns`` scaled and offset as the kernel flies them, its modes and filters (``flex``;
    None: the file's) and its actuator."""

    columns: npt.NDArray[np.int64]
    scale: FloatArray
    offset: FloatArray
    flex: FloatArray | None
    actuator: ActuatorCase

    def row(self, row: FloatArray) -> FloatArray:
        """A coefficient row of the file with the run's columns (1/u recomputed), as the
        campaign's margins make it (``closed_loop_batch.dispersed_row``)."""
        from reqtool.physics.closed_loop_batch import dispersed_row

        out = np.empty(pl.N_COLUMNS)
        dispersed_row(np.ascontiguousarray(row, dtype=np.float64).reshape(1, -1), 0,
                      self.columns, self.scale, self.offset, out)
        return out

    def loops(self, loops: list[FrozenLoop]) -> list[FrozenLoop]:
        """The file's frozen loops with the run's rows, modes and filters."""
        flex = loops[0].flex if self.flex is None else self.flex
        return [FrozenLoop(loop.time, self.row(loop.row), flex, flex_modes(flex),
                           loop.drift_time_to_double_s) for loop in loops]


def flex_modes(flex: FloatArray) -> list[tuple[float, float]]:
    """The bending modes (ω rad/s, ζ) a ``flex`` array holds."""
    return [(float(flex[pl.FLEX_HEADER + pl.MODE_FIELDS * i + pl.MODE_OMEGA]),
             float(flex[pl.FLEX_HEADER + pl.MODE_FIELDS * i + pl.MODE_ZETA]))
            for i in range(int(flex[pl.FLEX_MODES]))]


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
    """Whether every criterion holds at this time (the searches' question), and why not."""
    point = evaluate_point(loop, actuator, criteria)
    return point.criteria_met, point.failures


def _relative(value: float, criterion: float) -> float:
    """(value - criterion) relative to the criterion (at least 1 dB or 1°)."""
    return (value - criterion) / max(criterion, 1.0)


def evaluate_point(loop: FrozenLoop, actuator: ActuatorCase, criteria: StabilityCriteria,
                   disk: bool = True) -> StabilityPoint:
    """Margins, verdict and the criteria's judgement at one frozen time (``disk`` False: no
    disk margin, which no criterion uses; the searches)."""
    return judge_margins(loop.time, loop.margins(actuator, disk), criteria)


def evaluate_points(cases: list[tuple[FrozenLoop, ActuatorCase]],
                    criteria: StabilityCriteria, disk: bool = True) -> list[StabilityPoint]:
    """``evaluate_point`` of many (loop, actuator) pairs at once (a campaign's runs × frozen
    times): their margins in batches (``margins.loop_margins_batch``), each judged alone."""
    found = mg.loop_margins_batch([loop.open_loop(actuator) for loop, actuator in cases],
                                  [loop.modes for loop, _ in cases],
                                  [loop.drift_time_to_double_s for loop, _ in cases], disk)
    return [judge_margins(loop.time, m, criteria)
            for (loop, _), m in zip(cases, found, strict=True)]


def judge_margins(time: float, m: mg.LoopMargins, criteria: StabilityCriteria
                  ) -> StabilityPoint:
    """The ``StabilityPoint`` of the margins ``m`` at ``time``, judged by ``criteria``."""
    worst = m.verdict.worst
    if not m.has_margins:
        return unstable_point(time, worst, m)
    point = StabilityPoint(
        time, m.verdict.kind == STABLE, worst.real, worst, m.gain_margin_low_db,
        m.gain_margin_high_db, m.phase_margin_deg,
        None if m.crossover is None else m.crossover / TWO_PI, m.delay_margin_s,
        verdict=m.verdict.kind, drift_time_to_double_s=m.verdict.time_to_double_s,
        disk_gain_margin_db=m.disk_gain_margin_db,
        disk_phase_margin_deg=m.disk_phase_margin_deg, margins=m)
    _judge(point, m, criteria)
    return point


def _judge(point: StabilityPoint, m: mg.LoopMargins, criteria: StabilityCriteria) -> None:
    gm, pm = criteria.gain_margin.value, criteria.phase_margin.value
    bgm = criteria.bending_gain_margin.value
    bpm = criteria.bending_phase_margin.value if criteria.bending_phase_margin else None
    fail, terms = point.failures, [math.inf]
    if not m.nyquist_consistent:
        point.failed.add("nyquist")
        fail.append(f"the Nyquist count (N = {m.encirclements} encirclements of -1 with "
                    f"P = {m.open_loop_unstable} unstable open-loop poles) disagrees with "
                    f"the {m.closed_loop_unstable} unstable closed-loop eigenvalues: the "
                    "margins are not confirmed")
        terms.append(-1.0)
    by_gain = {i for i, mode in enumerate(m.modes) if mode.stabilised == "gain"}
    by_phase = {i for i, mode in enumerate(m.modes) if mode.stabilised == "phase"}
    if point.gain_margin_low_db is not None:
        terms.append(_relative(point.gain_margin_low_db, gm))
        if point.gain_margin_low_db < gm:
            point.failed.add("gain_margin_low")
            fail.append(f"gain margin below crossover {point.gain_margin_low_db:.3g} dB < "
                        f"{gm:g} dB")
    above = [c for c in m.phase_crossovers if c.factor > 1.0 and c.mode not in by_gain]
    if above:
        nearest = min(above, key=lambda c: c.factor)
        terms.append(_relative(nearest.margin_db, gm))
        if nearest.margin_db < gm:
            point.failed.add("gain_margin_high")
            fail.append(f"gain margin above crossover {nearest.margin_db:.3g} dB < {gm:g} dB"
                        f" (at {nearest.omega / TWO_PI:.3g} Hz)")
    rigid = [c for c in m.gain_crossovers if c.mode not in by_phase]
    if not rigid:
        point.failed.add("phase_margin")
        fail.append("no gain crossover outside the modes' resonances" if m.gain_crossovers
                    else "no gain crossover")
        terms.append(-1.0)
    else:
        worst = min(rigid, key=lambda c: abs(c.phase_margin_deg))
        margin = abs(worst.phase_margin_deg)
        terms.append(_relative(margin, pm))
        if margin < pm:
            point.failed.add("phase_margin")
            fail.append(f"phase margin {margin:.3g}° < {pm:g}°"
                        + ("" if worst.omega == m.crossover else
                           f" (at {worst.omega / TWO_PI:.3g} Hz)"))
    for mode in m.modes:
        ok_gain = mode.gain_margin_db >= bgm
        ok_phase = (bpm is not None and mode.phase_margin_deg is not None
                    and mode.phase_margin_deg >= bpm)
        term = _relative(mode.gain_margin_db, bgm)
        if bpm is not None and mode.phase_margin_deg is not None:
            term = max(term, _relative(mode.phase_margin_deg, bpm))
        terms.append(term)
        point.bending.append(ModeResult(mode.omega / TWO_PI, mode.peak_omega / TWO_PI,
                                        mode.gain_margin_db, mode.phase_margin_deg,
                                        ok_gain or ok_phase, mode.stabilised))
        if not (ok_gain or ok_phase):
            point.failed.add("bending")
            text = (f"bending mode {mode.omega / TWO_PI:.3g} Hz gain margin "
                    f"{mode.gain_margin_db:.3g} dB < {bgm:g} dB")
            if bpm is not None:
                text += (" and phase margin " + ("none" if mode.phase_margin_deg is None
                                                 else f"{mode.phase_margin_deg:.3g}°")
                         + f" < {bpm:g}°")
            fail.append(text)
    point.slack = min(terms)


def all_points(loops: list[FrozenLoop], actuator: ActuatorCase,
               criteria: StabilityCriteria) -> list[StabilityPoint]:
    return [evaluate_point(loop, actuator, criteria) for loop in loops]


def unstable_text(worst: complex) -> str:
    """``unstable (eigenvalue 0.0766+3.17j 1/s, 0.505 Hz)``: the failure of an unstable time."""
    return (f"unstable (eigenvalue {worst.real:.3g}{worst.imag:+.3g}j 1/s, "
            f"{abs(worst.imag) / TWO_PI:.3g} Hz)")


def unstable_point(time: float, worst: complex, margins: mg.LoopMargins | None = None
                   ) -> StabilityPoint:
    """A frozen time whose closed loop is unstable (not a drift): a result (the criteria
    fail), with no margins (a margin measures the distance to a change of stability of a
    loop that is stable, or drifts). Its slack lies in (-2, -1), nearer -1 as the worst
    pole nears the axis, so that the searches can climb towards stability."""
    return StabilityPoint(time, False, worst.real, worst, None, None, None, None, None,
                          failures=[unstable_text(worst)],
                          margins_reason="the closed loop is unstable at this time: an "
                                         "unstable loop has no margins",
                          verdict=UNSTABLE, margins=margins,
                          slack=-1.0 - worst.real / (1.0 + abs(worst.real)))


__all__ = ["DRIFT", "STABLE", "UNSTABLE", "ActuatorCase", "FrozenLoop", "LoopDispersion",
           "ModeResult", "StabilityPoint", "evaluate_point", "evaluate_points", "flex_modes",
           "frozen_loops", "meets_criteria"]
