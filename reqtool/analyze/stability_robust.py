"""Step 7's robustness to the bending modes: the margins at the worst placement of the modes
within ``stability.mode_uncertainty`` (issue 17).

A mode whose frequency is known to ±x % and whose damping may be y % lower than assumed
moves under the notch that was tuned to its nominal frequency: the margins the review
signs are the worst ones over every such placement. At each frozen time with margins the
placement of mode i is (f_i, d_i): frequency ω_i·f_i with f_i in [1 - x, 1 + x], damping
ζ_i·d_i with d_i in [1 - y, 1]. The loop at a placement is the file's loop with those
modes (the same ``pitch_loop`` model, only the modes' ω and ζ changed), judged by
``stability.evaluate_point``. The search, for each of the judged quantities (``METRICS``:
the gain margins below and above crossover, the phase margin, the least mode gain margin,
and the criteria's slack):

1. a grid per mode: ``GRID_POINTS`` frequency factors over [1 - x, 1 + x] at the lowest
   damping, the other modes nominal (shared by every quantity);
2. for each quantity, every mode at its own worst grid point together, then, mode by mode,
   a refinement of its frequency (the other modes held where they are): ``REFINE_LEVELS``
   levels of ``REFINE_POINTS`` factors evenly spread within one spacing of the worst so far,
   each level's spacing 0.4 times the last (the grid's, then 0.4, 0.16, 0.064 of it), then
   its damping at both ends of its range;
3. the worst of every placement evaluated is the result for that quantity. A placement at
   which the closed loop is unstable is the worst result of all: it is reported (time,
   placement, eigenvalue), and the robust margins of that time do not exist.

The search is a grid plus local refinement, not a proof: a worse placement between grid
points that no refinement reaches is possible (``GRID_POINTS`` sets the density).

Every step is one batch over every frozen time and every quantity (``evaluate_points``, the
campaign's batched margins): a placed loop costs about 1.2 ms there against 6 ms alone, so
the search's ~500 placed loops of VLS-1 cost what a hundred would one by one.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from reqtool.analyze.stability import (
    TWO_PI,
    ActuatorCase,
    FrozenLoop,
    StabilityPoint,
    evaluate_points,
)
from reqtool.analyze.stability_spec import ModeUncertainty, StabilityCriteria
from reqtool.physics import pitch_loop as pl

GRID_POINTS = 9  # frequency factors per mode, over [1 - x, 1 + x]
REFINE_POINTS = 4  # frequency factors per level of the local refinement
REFINE_LEVELS = 3  # levels: each within one spacing of the last one's worst (× 0.4)
METRICS = ("gain_margin_low_db", "gain_margin_high_db", "phase_margin_deg",
           "bending_gain_margin_db", "slack")
RESULT_NAMES = ("min_gain_margin_db", "min_gain_margin_low_db", "min_gain_margin_high_db",
                "min_phase_margin_deg", "min_bending_gain_margin_db")
UNSTABLE_KEY = "stability.robust.unstable"  # in ``values()``: a placement is unstable

Placement = tuple[tuple[float, float], ...]  # per mode: (frequency factor, damping factor)


def placed_loop(loop: FrozenLoop, placement: Placement) -> FrozenLoop:
    """The frozen loop with each mode's ω and ζ multiplied by its placement's factors."""
    flex = loop.flex.copy()
    modes = []
    for index, ((omega, zeta), (f, d)) in enumerate(zip(loop.modes, placement, strict=True)):
        p = pl.FLEX_HEADER + pl.MODE_FIELDS * index
        flex[p + pl.MODE_OMEGA] = omega * f
        flex[p + pl.MODE_ZETA] = zeta * d
        modes.append((omega * f, zeta * d))
    return FrozenLoop(loop.time, loop.row, flex, modes, loop.drift_time_to_double_s)


def metric(point: StabilityPoint, name: str) -> float:
    """The judged quantity of a point, smaller is worse: -inf for an unstable loop, +inf
    for a margin that does not exist (no crossing of that kind: unbounded)."""
    if not point.has_margins:
        return -math.inf
    if name == "slack":
        return point.slack
    if name == "bending_gain_margin_db":
        value: float | None = min((m.gain_margin_db for m in point.bending), default=None)
    else:
        value = getattr(point, name)
    return math.inf if value is None else float(value)


@dataclass(slots=True)
class WorstCase:
    """The worst placement found for one quantity at one frozen time."""

    name: str
    value: float | None  # None: unbounded at every placement (no crossing of that kind)
    placement: Placement
    point: StabilityPoint
    modes: list[tuple[float, float]]  # the placed modes: (frequency Hz, damping)

    def to_json(self) -> dict[str, Any]:
        return {"value": self.value, "time_s": self.point.time_s,
                "modes": [{"frequency_hz": hz, "damping": zeta,
                           "frequency_factor": f, "damping_factor": d}
                          for (hz, zeta), (f, d) in zip(self.modes, self.placement,
                                                        strict=True)],
                "criteria_met": self.point.criteria_met, "failures": self.point.failures}


@dataclass(slots=True)
class RobustPoint:
    """The worst placements at one frozen time; ``unstable`` the placement found with the
    largest Re λ of those whose closed loop is unstable (None: none found)."""

    time_s: float
    nominal: StabilityPoint
    worst: dict[str, WorstCase]
    unstable: WorstCase | None
    evaluations: int
    placements: list[Placement] = field(default_factory=list)  # every one evaluated


@dataclass(slots=True)
class RobustResult:
    """``stability.robust``: the worst placements at every frozen time with margins."""

    frequency_fraction: float  # x: frequencies within ±x
    damping_fraction: float  # y: damping down by up to y
    points: list[RobustPoint]
    skipped_times_s: list[float] = field(default_factory=list)  # nominal loop unstable
    reasons: dict[str, str] = field(default_factory=dict)

    def _over_times(self, name: str) -> WorstCase | None:
        cases = [p.worst[name] for p in self.points if p.unstable is None]
        return min(cases, key=lambda c: math.inf if c.value is None else c.value,
                   default=None)

    def worst(self, name: str) -> WorstCase | None:
        """The worst case of a quantity over the frozen times (none if any is unstable)."""
        if self.unstable:
            return None
        return self._over_times(name)

    @property
    def unstable(self) -> list[WorstCase]:
        return [p.unstable for p in self.points if p.unstable is not None]

    @property
    def criteria_met(self) -> bool:
        worst = self.worst("slack")
        return (not self.unstable and not self.skipped_times_s and worst is not None
                and worst.point.criteria_met)

    def minimum(self, name: str) -> float | None:
        """``RESULT_NAMES`` as numbers (None: unbounded, or an unstable placement)."""
        if name == "min_gain_margin_db":
            values = [self.minimum("min_gain_margin_low_db"),
                      self.minimum("min_gain_margin_high_db")]
            present = [v for v in values if v is not None]
            return min(present) if present else None
        worst = self.worst(name.removeprefix("min_"))
        return None if worst is None else worst.value

    def values(self) -> dict[str, float | str]:
        """The results as verification links name them (``stability.robust.*``)."""
        found: dict[str, float | str] = {}
        for name in RESULT_NAMES:
            value = self.minimum(name)
            if value is not None:
                found[f"stability.robust.{name}"] = value
        if self.unstable:
            found[UNSTABLE_KEY] = self.reasons["unstable"]
        return found


def _modes_hz(loop: FrozenLoop) -> list[tuple[float, float]]:
    return [(omega / TWO_PI, zeta) for omega, zeta in loop.modes]


def placement_text(case: WorstCase) -> str:
    """``t = 25 s, modes 3.27 Hz ζ 0.0025, 8 Hz ζ 0.005``."""
    modes = ", ".join(f"{hz:.4g} Hz ζ {zeta:.3g}" for hz, zeta in case.modes)
    return f"t = {case.point.time_s:g} s, modes {modes}"


class _Search:
    """The placements of one frozen loop evaluated so far, each once (by placement)."""

    def __init__(self, loop: FrozenLoop, nominal: StabilityPoint) -> None:
        self.loop = loop
        self.cache: dict[Placement, tuple[StabilityPoint, list[tuple[float, float]]]] = {}
        identity: Placement = tuple((1.0, 1.0) for _ in loop.modes)
        self.cache[identity] = (nominal, _modes_hz(loop))

    def value(self, placement: Placement, name: str) -> float:
        return metric(self.cache[placement][0], name)

    def best(self, current: Placement, index: int, name: str) -> Placement:
        """The worst for ``name`` of the placements evaluated that place every mode but
        ``index`` as ``current`` does."""
        return min((p for p in self.cache if _same_but(p, current, index)),
                   key=lambda p: self.value(p, name), default=current)


def _evaluate(requests: list[tuple[_Search, Placement]], actuator: ActuatorCase,
              criteria: StabilityCriteria) -> None:
    """The placements not evaluated yet, of every frozen loop, in one batch
    (``evaluate_points``: each point is the one ``evaluate_point`` gives it alone)."""
    todo = list(dict.fromkeys((s, p) for s, p in requests if p not in s.cache))
    placed = [placed_loop(s.loop, p) for s, p in todo]
    found = evaluate_points([(q, actuator) for q in placed], criteria, disk=False)
    for (s, p), q, point in zip(todo, placed, found, strict=True):
        s.cache[p] = (point, _modes_hz(q))


def _with(placement: Placement, index: int, f: float | None = None,
          d: float | None = None) -> Placement:
    old = placement[index]
    item = (old[0] if f is None else f, old[1] if d is None else d)
    return (*placement[:index], item, *placement[index + 1:])


def _search(searches: list[_Search], actuator: ActuatorCase, criteria: StabilityCriteria,
            uncertainty: tuple[float, float]) -> None:
    """The steps of the module's docstring, for every frozen loop and every quantity at
    once: each step's placements are one batch."""
    x, y = uncertainty
    count = len(searches[0].loop.modes)
    low_damping = 1.0 - y
    grid = [float(v) for v in np.linspace(1.0 - x, 1.0 + x, GRID_POINTS)] if x > 0 else [1.0]
    spacing = grid[1] - grid[0] if len(grid) > 1 else 0.0
    base: Placement = tuple((1.0, 1.0) for _ in range(count))
    _evaluate([(s, _with(base, i, f, low_damping)) for s in searches
               for i in range(count) for f in grid], actuator, criteria)
    keys = [(s, name) for s in searches for name in METRICS]

    def worst_factor(s: _Search, index: int, name: str) -> float:
        """The grid's frequency factor of mode ``index`` worst for ``name``."""
        return min(grid, key=lambda f: s.value(_with(base, index, f, low_damping), name))

    current: dict[tuple[_Search, str], Placement] = {
        (s, name): tuple((worst_factor(s, i, name), low_damping) for i in range(count))
        for s, name in keys}
    _evaluate([(s, current[s, name]) for s, name in keys], actuator, criteria)
    for index in range(count):
        # the frequency: REFINE_LEVELS batches of REFINE_POINTS, each level within one
        # spacing of the last one's worst, starting with the grid's spacing
        width = spacing
        for _ in range(REFINE_LEVELS if x > 0 else 0):
            step = 2.0 * width / (REFINE_POINTS + 1)
            requests = []
            for s, name in keys:
                centre = current[s, name][index][0]
                requests += [(s, _with(current[s, name], index, f)) for f in
                             (centre - width + step * k for k in range(1, REFINE_POINTS + 1))
                             if 1.0 - x - 1e-12 <= f <= 1.0 + x + 1e-12]
            _evaluate(requests, actuator, criteria)
            for s, name in keys:
                current[s, name] = s.best(current[s, name], index, name)
            width = step
        # then its damping at both ends of its range
        _evaluate([(s, _with(current[s, name], index, d=d)) for s, name in keys
                   for d in (low_damping, 1.0)], actuator, criteria)
        for s, name in keys:
            current[s, name] = s.best(current[s, name], index, name)


def _result(search: _Search) -> RobustPoint:
    """The worst placement of each quantity, and the most unstable one, of one frozen loop."""
    nominal = search.cache[tuple((1.0, 1.0) for _ in search.loop.modes)][0]
    worst: dict[str, WorstCase] = {}
    stable = [p for p, item in search.cache.items() if item[0].has_margins]
    for name in METRICS:  # the nominal placement has margins: ``stable`` is not empty
        placement = min(stable, key=lambda p: search.value(p, name))
        point, modes = search.cache[placement]
        value = metric(point, name)
        worst[name] = WorstCase(name, None if math.isinf(value) else value, placement,
                                point, modes)
    unstable = [(p, item) for p, item in search.cache.items() if not item[0].has_margins]
    found = None
    if unstable:
        placement, (point, modes) = max(unstable, key=lambda u: u[1][0].max_eigenvalue_real)
        found = WorstCase("unstable", None, placement, point, modes)
    return RobustPoint(search.loop.time, nominal, worst, found, len(search.cache),
                       list(search.cache))


def robust_points(loops: list[FrozenLoop], nominals: list[StabilityPoint],
                  actuator: ActuatorCase, criteria: StabilityCriteria,
                  uncertainty: tuple[float, float]) -> list[RobustPoint]:
    """The worst placements of the modes of each frozen loop (see the module's docstring;
    each nominal point must have margins); ``uncertainty`` is (x, y) as fractions."""
    searches = [_Search(loop, nominal) for loop, nominal in zip(loops, nominals, strict=True)]
    if searches:
        _search(searches, actuator, criteria, uncertainty)
    return [_result(s) for s in searches]


def _same_but(p: Placement, q: Placement, index: int) -> bool:
    """p and q place every mode but ``index`` alike."""
    return all(a == b for i, (a, b) in enumerate(zip(p, q, strict=True)) if i != index)


def run_robust(loops: list[FrozenLoop], points: list[StabilityPoint], actuator: ActuatorCase,
               criteria: StabilityCriteria, uncertainty: ModeUncertainty) -> RobustResult:
    """``stability.robust`` over the frozen times whose nominal loop has margins."""
    x, y = uncertainty.frequency.value / 100.0, uncertainty.damping.value / 100.0
    result = RobustResult(x, y, [])
    searched = [(loop, point) for loop, point in zip(loops, points, strict=True)
                if point.has_margins]
    result.skipped_times_s = [loop.time for loop, point in zip(loops, points, strict=True)
                              if not point.has_margins]
    result.points = robust_points([loop for loop, _ in searched],
                                  [point for _, point in searched], actuator, criteria, (x, y))
    if result.skipped_times_s:
        result.reasons["skipped"] = (
            "the nominal closed loop is unstable at t = "
            + ", ".join(f"{t:g}" for t in result.skipped_times_s)
            + " s: no placement is searched there")
    if result.unstable:
        first = result.unstable[0]
        w = first.point.worst_eigenvalue
        result.reasons["unstable"] = (
            f"within the mode uncertainty the closed loop is unstable ({placement_text(first)}"
            f": eigenvalue {w.real:.3g}{w.imag:+.3g}j 1/s): no robust margins")
    return result


def robust_json(result: RobustResult) -> dict[str, Any]:
    """The ``stability.robust`` object of ``reqtool analyze --format json``."""
    def case(c: WorstCase | None) -> dict[str, Any] | None:
        return None if c is None else c.to_json()

    return {
        "mode_uncertainty": {"frequency_fraction": result.frequency_fraction,
                             "damping_fraction": result.damping_fraction},
        **{name: result.minimum(name) for name in RESULT_NAMES},
        "criteria_met": result.criteria_met,
        "worst": {name: case(result.worst(name)) for name in METRICS},
        "unstable": [c.to_json() | {"eigenvalue_per_s": [c.point.worst_eigenvalue.real,
                                                         c.point.worst_eigenvalue.imag]}
                     for c in result.unstable],
        "points": [{"time_s": p.time_s, "evaluations": p.evaluations,
                    "worst": {name: p.worst[name].to_json() for name in METRICS},
                    "unstable": case(p.unstable)} for p in result.points],
        "skipped_times_s": result.skipped_times_s,
        "reasons": dict(result.reasons),
    }


__all__ = ["METRICS", "RESULT_NAMES", "UNSTABLE_KEY", "RobustPoint", "RobustResult",
           "WorstCase", "placed_loop", "robust_json", "robust_points", "run_robust"]
