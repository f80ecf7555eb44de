"""Analyze stage: the pitch-loop simulation and the six-step derivation of TVC requirements.

Python API::

    from reqtool.analyze import run_analysis
    result = run_analysis("analyses/vls1.yaml")
    result.steps.critical_wind_factor, result.steps.design_point_hz, result.fingerprint

``load_analysis`` gives the validated file and the runnable ``FlightModel`` without running
the steps (for Monte Carlo or custom studies: ``model.run(factor, ...)``).
"""

from __future__ import annotations

import hashlib
import importlib
import sys
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from reqtool.load.diagnostics import SourceError

if TYPE_CHECKING:  # the names below are imported when first used (``__getattr__``)
    from reqtool.analyze.flight import FlightModel, Run
    from reqtool.analyze.flight_loads import FlightLoads
    from reqtool.analyze.six_steps import (
        StepResults,
        find_critical_wind_factor,
        find_loss_of_control_factor,
        first_crossing,
    )
    from reqtool.analyze.spec import AnalysisSpec
    from reqtool.analyze.stability_search import StabilityResult
    from reqtool.analyze.wind import WindProfile
    from reqtool.load.yaml_reader import LoadedYaml

__all__ = [
    "AnalysisResult",
    "FlightLoads",
    "FlightModel",
    "LoadedAnalysis",
    "Run",
    "StabilityResult",
    "StepResults",
    "WindProfile",
    "find_critical_wind_factor",
    "find_loss_of_control_factor",
    "first_crossing",
    "load_analysis",
    "run_analysis",
    "run_stability_only",
    "steps_loads",
]
# Importing a module of this package (``reqtool.analyze.spec``, which the language server
# validates analysis files with) must not load the flight kernels, numpy and numba: the
# package's own API imports them when it first runs, and these names when first used.
_LAZY = {"FlightModel": "flight", "Run": "flight", "StepResults": "six_steps",
         "find_critical_wind_factor": "six_steps", "find_loss_of_control_factor": "six_steps",
         "first_crossing": "six_steps", "StabilityResult": "stability_search",
         "FlightLoads": "flight_loads",
         "WindProfile": "wind"}


def __getattr__(name: str) -> Any:
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'reqtool.analyze' has no attribute '{name}'")
    return getattr(importlib.import_module(f"reqtool.analyze.{module}"), name)


@dataclass(slots=True)
class LoadedAnalysis:
    spec: AnalysisSpec
    source: LoadedYaml
    model: FlightModel
    fingerprint: str


@dataclass(slots=True)
class AnalysisResult:
    """The six steps of one analysis file, the recorded runs, and the inputs' fingerprint."""

    file: str
    title: str
    fingerprint: str
    steps: StepResults
    model: FlightModel
    runs: dict[str, Run] = field(default_factory=dict)
    stability: StabilityResult | None = None  # step 7, when the file has ``stability:``
    loads: FlightLoads | None = None  # the flights' loads, when the file has ``nozzle_load:``

    def steps_dict(self) -> dict[str, Any]:
        return asdict(self.steps)

    def result_values(self) -> dict[str, Any]:
        """The six steps' values and step 7's ``stability.*`` numbers, as verification
        links name them."""
        values = self.steps_dict()
        if self.stability is not None:
            values.update(self.stability.values())
        if self.loads is not None:
            values.update(self.loads.values())
        return values


def load_analysis(path: Path | str, display: str | None = None, *,
                  read: tuple[AnalysisSpec, LoadedYaml] | None = None) -> LoadedAnalysis:
    """Validate an analysis file and build its flight model (SourceError on bad input);
    ``read`` is the file's ``spec.load_spec`` when the caller has it already."""
    from reqtool.analyze.dispersions import check_dispersions
    from reqtool.analyze.flight import build_flight
    from reqtool.analyze.spec import load_spec

    path = Path(path)
    spec, loaded = read if read is not None else load_spec(path, display=display)
    model = build_flight(spec, loaded, path.parent)
    if spec.dispersions is not None:  # after the model: its rows bound table offsets
        from reqtool.analyze.stability import judged_rows

        check_dispersions(spec, loaded, judged_rows(spec, model))
    digest = hashlib.sha256()
    try:
        digest.update(path.read_bytes())
    except OSError as exc:  # pragma: no cover - read_yaml already read it
        raise SourceError(loaded.file, f"cannot read file: {exc}") from None
    if model.wind_bytes is not None:
        digest.update(model.wind_bytes)
    return LoadedAnalysis(spec, loaded, model, digest.hexdigest())


STAGE_SIX_STEPS = "the six steps"
STAGE_STABILITY = "step 7, the stability margins"


def run_analysis(path: Path | str, display: str | None = None, *,
                 stage: Callable[[str], None] | None = None) -> AnalysisResult:
    """Run the six steps of Section 4 on one analysis file (then step 7, when the file has
    ``stability:``); ``stage`` is told each stage's name as it starts."""
    from reqtool.analyze.six_steps import run_six_steps
    from reqtool.analyze.stability_search import run_stability

    analysis = load_analysis(path, display)
    if stage is not None:
        stage(STAGE_SIX_STEPS)
    six = run_six_steps(analysis.spec, analysis.source, analysis.model)
    stability = None
    if analysis.spec.stability is not None:
        if stage is not None:
            stage(STAGE_STABILITY)
        stability = run_stability(analysis.spec, analysis.source, analysis.model)
    return AnalysisResult(analysis.source.file, analysis.spec.analysis, analysis.fingerprint,
                          six.steps, analysis.model, six.runs, stability,
                          steps_loads(analysis.model, six.steps))


def steps_loads(model: FlightModel, steps: StepResults) -> FlightLoads | None:
    """The loads of the six steps' critical-factor and design-wind flights
    (``flight_loads``), None without ``nozzle_load:`` in the file; no figure when the
    flights diverge (``steps.no_value_reason``: a load from a diverging flight is none)."""
    from reqtool.analyze.flight_loads import FlightLoads, flight_loads

    if model.load.size and steps.no_value_reason is not None:
        return FlightLoads(None, None, steps.slew_rate_margin_factor)
    return flight_loads(model, steps.critical_wind_factor, steps.wind_factor,
                        steps.slew_rate_margin_factor)


def run_stability_only(path: Path | str, display: str | None = None
                       ) -> tuple[LoadedAnalysis, StabilityResult]:
    """Step 7 alone (``reqtool analyze --stability-only``): no time-domain flight."""
    from reqtool.analyze.stability_search import run_stability

    analysis = load_analysis(path, display)
    return analysis, run_stability(analysis.spec, analysis.source, analysis.model)


from reqtool import CallablePackage  # noqa: E402  (reqtool.analyze(file) is reqtool.api.analyze)

sys.modules[__name__].__class__ = CallablePackage
