"""Step 7 over all frozen times: the summary, and the derived actuator bandwidth and delay.

``run_stability`` evaluates the file's loop at every frozen time (``evaluate_point``): an
unstable one is a result (it fails the criteria, has no margins and is reported with its
eigenvalue), a drifting one (a slow real pole, ``closed_loop_poles``) has its margins,
relative to its own count of unstable poles, and its time to double; the minimum margins
are over the times with margins. Then the actuator bandwidth and the transport delay the
criteria need (``actuator_search``). A result that does not exist is None with its reason in
``reasons``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from reqtool.analyze.actuator_search import search_bandwidth, search_delay
from reqtool.analyze.flight import FlightModel
from reqtool.analyze.spec import AnalysisSpec
from reqtool.analyze.stability import (
    DEFAULT_SEARCH_HZ,
    SEARCH_ZETA,
    TWO_PI,
    ActuatorCase,
    FrozenLoop,
    LoopDispersion,
    StabilityPoint,
    all_points,
    file_actuator,
    frozen_loops,
)
from reqtool.analyze.stability_robust import RobustResult, robust_json, run_robust
from reqtool.analyze.stability_spec import StabilityCriteria, StabilitySpec
from reqtool.analyze.stability_sweep import WindowSweep, step7_window
from reqtool.load.diagnostics import SourceError
from reqtool.load.yaml_reader import LoadedYaml
from reqtool.physics import pitch_loop as pl
from reqtool.physics.closed_loop_poles import DRIFT

UNSTABLE_KEY = "stability.unstable"  # in ``values()``: why the margins do not hold
RESULT_NAMES = ("min_gain_margin_db", "min_phase_margin_deg", "min_bending_gain_margin_db",
                "min_disk_gain_margin_db", "min_disk_phase_margin_deg", "min_delay_margin_s",
                "min_actuator_bandwidth_hz", "max_actuator_bandwidth_hz", "max_delay_s")
MARGIN_NAMES = RESULT_NAMES[:6]  # the margins a link fails on when a time is unstable


@dataclass(slots=True)
class StabilityResult:
    """Step 7. Margins in dB and degrees, frequencies in Hz, delays in s."""

    points: list[StabilityPoint]
    criteria: StabilityCriteria
    min_gain_margin_db: float | None
    min_phase_margin_deg: float | None
    min_bending_gain_margin_db: float | None
    criteria_met: bool
    min_actuator_bandwidth_hz: float | None
    max_actuator_bandwidth_hz: float | None
    max_delay_s: float | None
    search_actuator: str
    search_range_hz: tuple[float, float]
    reasons: dict[str, str] = field(default_factory=dict)
    loops: list[FrozenLoop] = field(default_factory=list)
    actuator: ActuatorCase | None = None
    window: WindowSweep | None = None  # the eigenvalues swept over the window
    min_disk_gain_margin_db: float | None = None
    min_disk_phase_margin_deg: float | None = None
    min_delay_margin_s: float | None = None
    robust: RobustResult | None = None  # the worst mode placements (mode_uncertainty)

    @property
    def unstable_times_s(self) -> list[float]:
        """The frozen times at which the file's closed loop is unstable (not a drift)."""
        return [p.time_s for p in self.points if not p.has_margins]

    @property
    def drift_times_s(self) -> list[float]:
        """The frozen times at which the closed loop drifts (a slow real pole)."""
        return [p.time_s for p in self.points if p.verdict == DRIFT]

    def values(self) -> dict[str, float | str]:
        """The numeric results as verification links name them (``stability.*``)."""
        names = RESULT_NAMES
        found = {f"stability.{n}": getattr(self, n) for n in names}
        values: dict[str, float | str] = {k: float(v) for k, v in found.items()
                                          if v is not None}
        if self.unstable_times_s:  # verify fails a margin link with this (not a number)
            values[UNSTABLE_KEY] = self.reasons["unstable"]
        if self.window is not None:
            values.update(self.window.values())
            if self.window.unstable and UNSTABLE_KEY not in values:
                values[UNSTABLE_KEY] = self.reasons["window"]
        if self.robust is not None:
            values.update(self.robust.values())
        return values


def _minimum(values: list[float | None]) -> float | None:
    present = [v for v in values if v is not None]
    return min(present) if present else None


def run_stability(spec: AnalysisSpec, loaded: LoadedYaml, model: FlightModel,
                  dispersion: LoopDispersion | None = None) -> StabilityResult:
    """Step 7 of the analysis file (its ``stability:`` section, or the defaults);
    ``dispersion``: of one campaign run's own loop (``analyze --case``: its tables, modes,
    filters and actuator, at the same frozen times and over the same window)."""
    section = spec.stability or StabilitySpec()
    criteria = section.criteria
    for index, mode in enumerate(spec.bending or ()):
        if mode.damping <= 0.0:
            where: tuple[str | int, ...] = ("bending", index, "damping")
            raise SourceError(loaded.file, f"{'.'.join(map(str, where))}: an undamped mode "
                              "(damping 0) has an infinite resonance, so step 7 has no "
                              "margin for it; give its structural damping, e.g. 0.005",
                              loaded.position(where))
    loops = frozen_loops(spec, model)
    actuator = file_actuator(model, spec)
    if dispersion is not None:
        loops, actuator = dispersion.loops(loops), dispersion.actuator
    points = all_points(loops, actuator, criteria)
    gains = [g for p in points for g in (p.gain_margin_low_db, p.gain_margin_high_db)]
    bending: list[float | None] = [m.gain_margin_db for p in points for m in p.bending]
    search = section.bandwidth_search
    low, high = (search.min.value, search.max.value) if search else DEFAULT_SEARCH_HZ
    described = (f"second order, ζ {SEARCH_ZETA:g} (the file's actuator is ideal)"
                 if actuator.model == pl.ACTUATOR_IDEAL else
                 f"{spec.actuator.model}" + (f", ζ {actuator.zeta:g}"
                                             if actuator.model == pl.ACTUATOR_SECOND_ORDER
                                             else ""))
    if actuator.delay > 0:
        described += f", delay {actuator.delay:g} s"
    result = StabilityResult(
        points, criteria, _minimum(gains), _minimum([p.phase_margin_deg for p in points]),
        _minimum(bending), all(p.criteria_met for p in points),
        None, None, None, described, (low, high), loops=loops, actuator=actuator,
        min_disk_gain_margin_db=_minimum([p.disk_gain_margin_db for p in points]),
        min_disk_phase_margin_deg=_minimum([p.disk_phase_margin_deg for p in points]),
        min_delay_margin_s=_minimum([p.delay_margin_s for p in points]))
    _reasons(result)
    if section.mode_uncertainty is not None:
        result.robust = run_robust(loops, points, actuator, criteria, section.mode_uncertainty)
    found = search_bandwidth(loops, actuator, criteria, low, high)
    if found is None:
        path = ("stability", "bandwidth_search", "min")
        explicit = search is not None
        raise SourceError(loaded.file, f"{'.'.join(path)}: the bandwidth search brackets "
                          f"nothing: every criterion already holds at the minimum "
                          f"{low:g} Hz; lower 'min'" + ("" if explicit else
                                                        " (add stability.bandwidth_search)"),
                          loaded.position(path if explicit else ("stability",)))
    for name, item in zip(("min_actuator_bandwidth_hz", "max_actuator_bandwidth_hz"), found,
                          strict=True):
        setattr(result, name, item.value)
        if item.reason is not None:
            result.reasons[name] = item.reason
    delay = search_delay(loops, actuator, criteria)
    result.max_delay_s = delay.value
    if delay.reason is not None:
        result.reasons["max_delay_s"] = delay.reason
    result.window = step7_window(spec, model, actuator.delay, dispersion)
    if result.window.unstable:  # between or at the frozen times: the criteria cannot hold
        result.criteria_met = False
        result.reasons["window"] = result.window.describe_unstable()
    return result


def _reasons(result: StabilityResult) -> None:
    """Why a minimum margin is None, and which times are unstable or drift."""
    points = result.points
    unstable = result.unstable_times_s
    if unstable:
        result.reasons["unstable"] = (
            f"the closed loop is unstable at t = {', '.join(f'{t:g}' for t in unstable)} s: "
            + ("no margins at any frozen time" if len(unstable) == len(points) else
               "no margins there; the minimum margins are over the stable times only"))
    drifting = [p for p in points if p.verdict == DRIFT]
    if drifting:
        result.reasons["drift"] = (
            "the closed loop drifts (a slow real unstable pole) at t = "
            + ", ".join(f"{p.time_s:g} s (time to double {p.drift_time_to_double_s:.3g} s)"
                        for p in drifting)
            + ": a result, not a failure; its margins are relative to that pole")
    if len(unstable) == len(points):
        for name in MARGIN_NAMES:
            result.reasons[name] = "the closed loop is unstable at every frozen time"
    if result.min_gain_margin_db is None:
        result.reasons.setdefault("min_gain_margin_db",
                                  "no phase crossover: the gain is unbounded")
    if result.min_phase_margin_deg is None:
        result.reasons.setdefault("min_phase_margin_deg", "no gain crossover")
    if result.min_delay_margin_s is None:
        result.reasons.setdefault("min_delay_margin_s", "no gain crossover")
    if result.min_disk_gain_margin_db is None:
        result.reasons.setdefault("min_disk_gain_margin_db",
                                  "the disk margin α is 2 or more: the gain is unbounded")
    if not any(p.bending for p in points):
        result.reasons.setdefault("min_bending_gain_margin_db", "no bending modes in the file")


def _hz(omega: float | None) -> float | None:
    return None if omega is None else omega / TWO_PI


def _point_json(p: StabilityPoint) -> dict[str, Any]:
    m = p.margins
    modes = [mode.frequency_hz for mode in p.bending]

    def mode_hz(index: int | None) -> float | None:
        return None if index is None or index >= len(modes) else modes[index]

    item: dict[str, Any] = {
        "time_s": p.time_s, "stable": p.stable, "verdict": p.verdict,
        "drift_time_to_double_s": p.drift_time_to_double_s,
        "max_eigenvalue_real_per_s": p.max_eigenvalue_real,
        "gain_margin_low_db": p.gain_margin_low_db,
        "gain_margin_high_db": p.gain_margin_high_db,
        "phase_margin_deg": p.phase_margin_deg, "crossover_hz": p.crossover_hz,
        "delay_margin_s": p.delay_margin_s,
        "delay_crossover_hz": None if m is None else _hz(m.delay_crossover),
        "disk_gain_margin_db": p.disk_gain_margin_db,
        "disk_phase_margin_deg": p.disk_phase_margin_deg,
        "bending": [{"frequency_hz": b.frequency_hz, "peak_hz": b.peak_hz,
                     "gain_margin_db": b.gain_margin_db, "stabilised": b.stabilised,
                     "phase_margin_deg": b.phase_margin_deg,
                     "meets_criteria": b.meets_criteria} for b in p.bending],
        "criteria_met": p.criteria_met, "failures": p.failures,
        "margins_reason": p.margins_reason,
    }
    if m is not None:
        item["nyquist"] = {"open_loop_unstable_poles": m.open_loop_unstable,
                           "encirclements": m.encirclements,
                           "closed_loop_unstable_poles": m.closed_loop_unstable,
                           "consistent": m.nyquist_consistent,
                           "pade_order": m.pade_order}
        item["phase_crossovers"] = [{"frequency_hz": c.omega / TWO_PI,
                                     "gain_margin_db": c.margin_db,
                                     "mode_hz": mode_hz(c.mode)} for c in m.phase_crossovers]
        item["gain_crossovers"] = [{"frequency_hz": c.omega / TWO_PI,
                                    "phase_margin_deg": c.phase_margin_deg,
                                    "delay_margin_s": c.delay_margin_s,
                                    "mode_hz": mode_hz(c.mode)} for c in m.gain_crossovers]
    return item


def stability_json(result: StabilityResult) -> dict[str, Any]:
    """The ``stability`` object of ``reqtool analyze --format json`` (no NaN, null + reason)."""
    c = result.criteria
    return {
        "criteria": {"gain_margin_db": c.gain_margin.value,
                     "phase_margin_deg": c.phase_margin.value,
                     "bending_gain_margin_db": c.bending_gain_margin.value,
                     "bending_phase_margin_deg": (c.bending_phase_margin.value
                                                  if c.bending_phase_margin else None),
                     "min_time_to_double_s": (c.min_time_to_double.value
                                              if c.min_time_to_double else None)},
        "points": [_point_json(p) for p in result.points],
        "unstable_times_s": result.unstable_times_s,
        "drift_times_s": result.drift_times_s,
        "min_gain_margin_db": result.min_gain_margin_db,
        "min_phase_margin_deg": result.min_phase_margin_deg,
        "min_bending_gain_margin_db": result.min_bending_gain_margin_db,
        "min_disk_gain_margin_db": result.min_disk_gain_margin_db,
        "min_disk_phase_margin_deg": result.min_disk_phase_margin_deg,
        "min_delay_margin_s": result.min_delay_margin_s,
        "criteria_met": result.criteria_met,
        "min_actuator_bandwidth_hz": result.min_actuator_bandwidth_hz,
        "max_actuator_bandwidth_hz": result.max_actuator_bandwidth_hz,
        "max_delay_s": result.max_delay_s,
        "search_actuator": result.search_actuator,
        "bandwidth_search_hz": list(result.search_range_hz),
        "reasons": dict(result.reasons),
        **({"window": result.window.to_json()} if result.window is not None else {}),
        **({"robust": robust_json(result.robust)} if result.robust is not None else {}),
    }


__all__ = ["MARGIN_NAMES", "SEARCH_ZETA", "UNSTABLE_KEY", "StabilityResult", "run_stability",
           "stability_json"]
