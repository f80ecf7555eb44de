"""Monte Carlo dispersion campaigns over the pitch loop (``reqtool campaign``).

Python API::

    from reqtool.analyze.campaign import campaign_plan, run_campaign
    plan = campaign_plan("analyses/vls1.yaml", seed=1)
    result = run_campaign(plan, runs=10_000)
    result.stats.summary()["metrics"]["required_slew_rate_deg_s"]["percentiles"]["p99_7"]

A campaign is cut into chunks of consecutive run indices. A chunk is a pure function of
(plan, start, stop): run i's inputs come from (seed, i) alone (``dispersions.py``), the
kernel evaluates the chunk on all cores (``campaign_kernel.py``) and the chunk returns its
``CampaignStats``, which merge exactly in any order (``campaign_stats.py``). So the same
seed gives the same statistics whatever the chunk size, the worker count, the retries or
the order chunks finish in; locally the chunks run one after the other (each one parallel
inside), on Dask (``campaign_dask.py``) as one task each.
"""

from __future__ import annotations

import dataclasses
import hashlib
import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from reqtool.analyze import AnalysisResult, load_analysis
from reqtool.analyze import campaign_kernel as ck
from reqtool.analyze.campaign_stats import CampaignStats
from reqtool.analyze.dispersions import (
    Parameter,
    apply_scalar,
    dispersion_plan,
    sample_deltas,
    sampled_values,
)
from reqtool.analyze.flight import FlightModel
from reqtool.analyze.six_steps import run_six_steps
from reqtool.analyze.spec import AnalysisSpec
from reqtool.load.yaml_reader import LoadedYaml
from reqtool.physics import pitch_loop as pl

FloatArray = npt.NDArray[np.float64]
DEG = math.pi / 180.0
DEFAULT_CHUNK = 1000

Progress = Callable[[int, int], None]


class CampaignError(Exception):
    """A campaign that cannot run (e.g. an unreachable scheduler): one line, exit 2."""


@dataclass(frozen=True, slots=True)
class CampaignPlan:
    """Everything a chunk needs, picklable (shipped once to every Dask worker)."""

    file: str
    title: str
    fingerprint: str
    seed: int
    default_runs: int
    parameters: tuple[Parameter, ...]
    factor: FloatArray  # correlation root L
    model: FlightModel
    wind_factor: float

    @property
    def token(self) -> str:
        """Names the campaign (inputs and seed) for task keys."""
        return hashlib.sha256(f"{self.fingerprint}\0{self.seed}".encode()).hexdigest()[:16]


def campaign_plan(path: Path | str, seed: int | None = None, display: str | None = None,
                  ) -> CampaignPlan:
    """Validate an analysis file with a ``dispersions:`` section and plan its campaign."""
    analysis = load_analysis(path, display)
    parameters, factor = dispersion_plan(analysis.spec, analysis.source)
    dispersions = analysis.spec.dispersions
    assert dispersions is not None
    return CampaignPlan(analysis.source.file, analysis.spec.analysis, analysis.fingerprint,
                        dispersions.seed if seed is None else seed, dispersions.runs,
                        tuple(parameters), factor, analysis.model, analysis.spec.wind.factor)


@dataclass(slots=True)
class SampleInputs:
    """Kernel inputs of runs [start, stop) and what the user reads of them."""

    columns: npt.NDArray[np.int64]
    scales: FloatArray
    offsets: FloatArray
    wind_factors: FloatArray
    beta_maxes: FloatArray  # rad
    omegas: FloatArray  # rad/s
    zetas: FloatArray
    delays: npt.NDArray[np.int64]  # steps
    shown: dict[str, FloatArray]


def sample_inputs(plan: CampaignPlan, start: int, stop: int) -> SampleInputs:
    n = stop - start
    model = plan.model
    deltas = sample_deltas(list(plan.parameters), plan.factor, plan.seed, start, stop)
    table = [(j, p) for j, p in enumerate(plan.parameters) if p.column is not None]
    scales = np.ones((n, len(table)))
    offsets = np.zeros((n, len(table)))
    for k, (j, p) in enumerate(table):
        if p.relative:
            scales[:, k] += deltas[:, j]
        else:
            offsets[:, k] = deltas[:, j]
    scalars = {"wind.factor": np.full(n, plan.wind_factor),
               "actuator.beta_max": np.full(n, model.beta_max / DEG),
               "actuator.bandwidth": np.full(n, model.omega / (2 * math.pi)),
               "actuator.damping": np.full(n, model.zeta),
               "actuator.delay": np.full(n, model.delay_steps * model.dt)}
    for j, p in enumerate(plan.parameters):
        if p.column is None:
            scalars[p.name] = apply_scalar(p, deltas[:, j])
    return SampleInputs(
        columns=np.array([p.column for _, p in table], dtype=np.int64),
        scales=scales, offsets=offsets, wind_factors=scalars["wind.factor"],
        beta_maxes=scalars["actuator.beta_max"] * DEG,
        omegas=scalars["actuator.bandwidth"] * 2 * math.pi,
        zetas=scalars["actuator.damping"],
        delays=np.round(scalars["actuator.delay"] / model.dt).astype(np.int64),
        shown=sampled_values(list(plan.parameters), deltas))


def evaluate_samples(plan: CampaignPlan, start: int, stop: int,
                     ) -> tuple[FloatArray, SampleInputs]:
    """Raw kernel results (stop - start, campaign_kernel.N_RESULTS), SI/rad."""
    model = plan.model
    inputs = sample_inputs(plan, start, stop)
    results = np.empty((stop - start, ck.N_RESULTS))
    ck.campaign_batch(model.grid, inputs.columns, inputs.scales, inputs.offsets, model.dt,
                      model.n_steps, model.x0, inputs.wind_factors, inputs.beta_maxes,
                      model.actuator, inputs.omegas, inputs.zetas, inputs.delays,
                      model.error_limit, results)
    return results, inputs


@dataclass(frozen=True, slots=True)
class ChunkResult:
    index: int
    start: int
    stop: int
    stats: CampaignStats


def evaluate_chunk(plan: CampaignPlan, index: int, start: int, stop: int) -> ChunkResult:
    """One chunk, start to statistics: idempotent, keyed by ``index``."""
    results, inputs = evaluate_samples(plan, start, stop)
    status = results[:, ck.R_STATUS]
    failed = status == pl.STATUS_BLOW_UP
    critical = results[:, ck.R_CRITICAL]
    flown = np.where(failed, np.nan, 1.0)
    metrics = {
        "max_deflection_deg": results[:, ck.R_MAX_BETA] / DEG,
        "required_slew_rate_deg_s": results[:, ck.R_REQUIRED_RATE] / DEG,
        "slew_rate_at_wind_deg_s": flown * results[:, ck.R_FLOWN_RATE] / DEG,
        "critical_wind_factor": np.where(np.isfinite(critical), critical, np.nan),
        "max_attitude_error_deg": flown * results[:, ck.R_FLOWN_ERROR] / DEG,
    }
    flags = {
        "lost_control": status == pl.STATUS_LOST_CONTROL,
        "saturated": ~failed & (results[:, ck.R_FLOWN_MAX_BETA]
                                >= inputs.beta_maxes * (1 - 1e-9)),
        "numerical_failures": failed,
        "no_critical_factor": ~np.isfinite(critical),
    }
    stats = CampaignStats()
    stats.add(start, metrics, flags, inputs.shown)
    return ChunkResult(index, start, stop, stats)


def chunks(runs: int, chunk: int) -> list[tuple[int, int, int]]:
    """(index, start, stop) of every chunk."""
    return [(i, start, min(runs, start + chunk))
            for i, start in enumerate(range(0, runs, chunk))]


@dataclass(slots=True)
class CampaignResult:
    plan: CampaignPlan
    requested: int
    stats: CampaignStats
    interrupted: bool = False
    elapsed_s: float = 0.0
    where: str = "local"

    @property
    def done(self) -> int:
        return self.stats.runs

    def summary(self) -> dict[str, Any]:
        return {"file": self.plan.file, "analysis": self.plan.title,
                "fingerprint": self.plan.fingerprint, "seed": self.plan.seed,
                "runs_requested": self.requested, "runs_done": self.done,
                "complete": self.done == self.requested and not self.interrupted,
                "dispersions": [p.describe() for p in self.plan.parameters],
                **self.stats.summary()}


def run_campaign(plan: CampaignPlan, runs: int | None = None, chunk: int = DEFAULT_CHUNK,
                 progress: Progress | None = None, scheduler: str | None = None,
                 ) -> CampaignResult:
    """Run the campaign here (all cores) or on the Dask scheduler at ``scheduler``.
    Ctrl-C stops it after the chunk in flight; the result then says how many runs it has."""
    total = plan.default_runs if runs is None else runs
    begin = time.perf_counter()
    if scheduler is not None:
        from reqtool.analyze.campaign_dask import run_on_dask

        result = run_on_dask(plan, total, chunk, scheduler, progress=progress)
    else:
        result = CampaignResult(plan, total, CampaignStats())
        try:
            for index, start, stop in chunks(total, chunk):
                result.stats.merge(evaluate_chunk(plan, index, start, stop).stats)
                if progress is not None:
                    progress(result.stats.runs, total)
        except KeyboardInterrupt:
            result.interrupted = True
    result.elapsed_s = time.perf_counter() - begin
    return result


def case_model(plan: CampaignPlan, index: int) -> tuple[FlightModel, float, dict[str, float]]:
    """Run ``index``'s flight model, wind factor and sampled inputs, for a re-run alone."""
    inputs = sample_inputs(plan, index, index + 1)
    grid = plan.model.grid.copy()
    for k, column in enumerate(inputs.columns):
        grid[:, column] = grid[:, column] * inputs.scales[0, k] + inputs.offsets[0, k]
    model = dataclasses.replace(
        plan.model, grid=grid, beta_max=float(inputs.beta_maxes[0]),
        omega=float(inputs.omegas[0]), zeta=float(inputs.zetas[0]),
        delay_steps=int(inputs.delays[0]))
    shown = {name: float(values[0]) for name, values in inputs.shown.items()}
    return model, float(inputs.wind_factors[0]), shown


def run_case(path: Path | str, index: int, seed: int | None = None,
             ) -> tuple[AnalysisResult, dict[str, float]]:
    """The six steps on campaign run ``index`` alone (``reqtool analyze --case``)."""
    analysis = load_analysis(path)
    plan = campaign_plan(path, seed)
    model, wind_factor, shown = case_model(plan, index)
    spec: AnalysisSpec = analysis.spec.model_copy(
        update={"wind": analysis.spec.wind.model_copy(update={"factor": wind_factor})})
    loaded: LoadedYaml = analysis.source
    six = run_six_steps(spec, loaded, model)
    title = f"{analysis.spec.analysis} — campaign case {index} (seed {plan.seed})"
    return AnalysisResult(loaded.file, title, plan.fingerprint, six.steps, model,
                          six.runs), shown
