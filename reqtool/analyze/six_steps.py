"""The six steps of the paper's Section 4, automated.

1. simulate without wind: max |β|;  2. with the wind (factor of the file): max |β| and
whether control holds;  3. apply the saturation β_max;  4. find, by a coarse scan and then
bisection to the stated resolution, the wind factor at which max |β| first reaches β_max
(the critical factor) and the factor at which control is lost (|θ - θ_ref| above the stated
limit);  5. differentiate β(t) at the critical factor: the minimum required slew rate ω_SR;
6. the design point D_P = B_w,min = ω_SR / (2π β_max) (Eq. 16), then with the margins.
With a rate limit in the file, step 4 is re-run with it to show how it shrinks the margin.
Steps 1-2 run without saturation (the paper introduces it in step 3).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

from reqtool.analyze.flight import FlightModel, Run
from reqtool.analyze.spec import AnalysisSpec
from reqtool.load.diagnostics import SourceError
from reqtool.load.yaml_reader import LoadedYaml
from reqtool.physics.envelope import design_point


@dataclass(slots=True)
class StepResults:
    """What each step found. Angles in deg, rates in deg/s, frequencies in Hz, times in s."""

    nominal_max_deflection_deg: float
    nominal_max_attitude_error_deg: float
    wind_factor: float
    wind_max_deflection_deg: float
    wind_max_attitude_error_deg: float
    wind_control_holds: bool
    beta_max_deg: float
    wind_saturated_max_deflection_deg: float
    critical_wind_factor: float
    loss_of_control_wind_factor: float
    loss_of_control_time_s: float
    factor_resolution: float
    required_slew_rate_deg_s: float
    design_point_hz: float
    slew_rate_margin_factor: float
    required_slew_rate_with_margins_deg_s: float
    design_point_with_margins_hz: float
    rate_limit_deg_s: float | None = None
    rate_limited_critical_wind_factor: float | None = None
    rate_limited_loss_of_control_wind_factor: float | None = None


@dataclass(slots=True)
class SixSteps:
    steps: StepResults
    runs: dict[str, Run] = field(default_factory=dict)  # nominal, wind, critical, loss


class _Context:
    """Runs the flight and turns a numerical blow-up into a positioned SourceError."""

    def __init__(self, spec: AnalysisSpec, loaded: LoadedYaml, model: FlightModel) -> None:
        self.spec = spec
        self.loaded = loaded
        self.model = model

    def run(self, factor: float, *, saturate: bool = True, rate_limited: bool = False,
            record: bool = False) -> Run:
        result = self.model.run(factor, saturate=saturate, rate_limited=rate_limited,
                                record=record)
        if result.blew_up:
            step = self.spec.simulation.step
            raise SourceError(
                self.loaded.file,
                f"simulation.step: the simulation blew up at t = {result.end_time:.3f} s "
                f"(non-finite or runaway state at wind factor {factor:g}); reduce the step "
                f"(now {step}) below about 2.5 / (fastest loop frequency in rad/s), or check "
                "the actuator bandwidth and the coefficients near that time",
                self.loaded.position(("simulation", "step")))
        return result

    def error(self, key: str, message: str) -> SourceError:
        return SourceError(self.loaded.file, f"criteria.wind_factor_search.{key}: {message}",
                           self.loaded.position(("criteria", "wind_factor_search", key)))


def first_crossing(predicate: Callable[[float], bool], low: float, high: float,
                   scan_step: float, resolution: float) -> tuple[float, float] | None:
    """Smallest factor in [low, high] where ``predicate`` turns true, bracketed to
    ``resolution``: a coarse scan finds the first interval whose upper end is true, then
    bisection narrows it. Returns (last factor known false, first factor known true), or
    None if the predicate is false all the way to ``high``. ``predicate(low)`` must be false.
    """
    previous = low
    count = max(1, math.ceil((high - low) / scan_step - 1e-9))
    for index in range(1, count + 1):
        factor = min(high, low + index * scan_step)
        if predicate(factor):
            lo, hi = previous, factor
            while hi - lo > resolution:
                middle = 0.5 * (lo + hi)
                if predicate(middle):
                    hi = middle
                else:
                    lo = middle
            return lo, hi
        previous = factor
    return None


def _search(ctx: _Context, what: str, predicate: Callable[[float], bool]) -> float:
    search = ctx.spec.criteria.wind_factor_search
    if predicate(search.min):
        raise ctx.error("min", f"the search range brackets nothing: {what} already at the "
                        f"minimum factor {search.min:g}; lower 'min'")
    found = first_crossing(predicate, search.min, search.max, search.scan_step,
                           search.resolution)
    if found is None:
        raise ctx.error("max", f"the search range brackets nothing: {what} nowhere up to the "
                        f"maximum factor {search.max:g}; raise 'max'")
    return found[1]


def find_critical_wind_factor(ctx: _Context, rate_limited: bool = False) -> float:
    """Smallest wind factor at which max |β| reaches β_max (saturated runs)."""
    limit = ctx.model.beta_max * (1 - 1e-9) * 180.0 / math.pi
    return _search(ctx, "max |β| reaches β_max",
                   lambda f: ctx.run(f, rate_limited=rate_limited).max_beta_deg >= limit)


def find_loss_of_control_factor(ctx: _Context, rate_limited: bool = False) -> float:
    """Smallest wind factor at which |θ - θ_ref| exceeds the limit (saturated runs)."""
    return _search(ctx, "control is lost",
                   lambda f: ctx.run(f, rate_limited=rate_limited).lost_control)


def run_six_steps(spec: AnalysisSpec, loaded: LoadedYaml, model: FlightModel) -> SixSteps:
    ctx = _Context(spec, loaded, model)
    factor = spec.wind.factor
    nominal = ctx.run(0.0, saturate=False, record=True)
    if nominal.lost_control:
        raise SourceError(
            loaded.file, f"criteria.attitude_error_limit: control is lost without wind at "
            f"t = {nominal.end_time:.3f} s (attitude error above "
            f"{spec.criteria.attitude_error_limit}); check the pitch program and the gains",
            loaded.position(("criteria", "attitude_error_limit")))
    windy = ctx.run(factor, saturate=False, record=True)
    saturated = ctx.run(factor)
    critical = find_critical_wind_factor(ctx)
    loss = find_loss_of_control_factor(ctx)
    critical_run = ctx.run(critical, record=True)
    loss_run = ctx.run(loss, record=True)
    beta_max = model.beta_max * 180.0 / math.pi
    slew = critical_run.max_rate_deg_s
    margins = spec.criteria.margins
    margin = margins.slew_rate_factor * margins.uncertainty_factor
    steps = StepResults(
        nominal_max_deflection_deg=nominal.max_beta_deg,
        nominal_max_attitude_error_deg=nominal.max_error_deg,
        wind_factor=factor,
        wind_max_deflection_deg=windy.max_beta_deg,
        wind_max_attitude_error_deg=windy.max_error_deg,
        wind_control_holds=not windy.lost_control,
        beta_max_deg=beta_max,
        wind_saturated_max_deflection_deg=saturated.max_beta_deg,
        critical_wind_factor=critical,
        loss_of_control_wind_factor=loss,
        loss_of_control_time_s=loss_run.end_time,
        factor_resolution=spec.criteria.wind_factor_search.resolution,
        required_slew_rate_deg_s=slew,
        design_point_hz=design_point(slew, beta_max),
        slew_rate_margin_factor=margin,
        required_slew_rate_with_margins_deg_s=slew * margin,
        design_point_with_margins_hz=design_point(slew * margin, beta_max),
    )
    if math.isfinite(model.rate_limit):
        steps.rate_limit_deg_s = model.rate_limit * 180.0 / math.pi
        steps.rate_limited_critical_wind_factor = find_critical_wind_factor(ctx, True)
        steps.rate_limited_loss_of_control_wind_factor = find_loss_of_control_factor(ctx, True)
    return SixSteps(steps, {"nominal": nominal, "wind": windy, "critical": critical_run,
                            "loss": loss_run})
