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

Alternative wind profiles (``dispersions.wind.profiles``) are interpolated once, when the
campaign is planned, at the trajectory's altitude on the grid's half steps: ``winds``, one
row per candidate profile (row 0 the file's own unless ``include_nominal: false``). Each
run's drawn index picks the row the kernel reads as the grid's wind column. Without
profiles ``winds`` is the grid's own wind column, and the results are those of before.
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
    ProfileCandidate,
    apply_scalar,
    dispersion_plan,
    profile_candidates,
    sample_deltas,
    sample_profiles,
    sampled_values,
)
from reqtool.analyze.flight import FlightModel
from reqtool.analyze.six_steps import run_six_steps
from reqtool.analyze.spec import AnalysisSpec
from reqtool.analyze.wind import Locate, WindProfile, build_wind
from reqtool.load.diagnostics import Position
from reqtool.load.yaml_reader import LoadedYaml
from reqtool.physics import pitch_loop as pl

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]
DEG = math.pi / 180.0
PROFILE_INPUT = "wind.profile"  # the drawn profile's index among a run's sampled inputs
DEFAULT_CHUNK = 2500  # about 0.35 s of kernel work: Dask task overhead (ms) stays far below 5 %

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
    winds: FloatArray  # (K, grid rows): each candidate wind profile on the grid, factor 1
    profiles: tuple[WindProfile, ...] = ()  # the K candidates; () without wind.profiles
    profile_names: tuple[str, ...] = ()  # e.g. "dispersions.wind.profiles[0] (synthetic..."
    profile_probabilities: FloatArray = dataclasses.field(
        default_factory=lambda: np.ones(1))

    @property
    def has_profiles(self) -> bool:
        """Whether runs draw their wind profile (``dispersions.wind.profiles``)."""
        return bool(self.profiles)

    @property
    def token(self) -> str:
        """Names the campaign (inputs and seed) for task keys."""
        return hashlib.sha256(f"{self.fingerprint}\0{self.seed}".encode()).hexdigest()[:16]


def campaign_plan(path: Path | str, seed: int | None = None, display: str | None = None,
                  ) -> CampaignPlan:
    """Validate an analysis file with a ``dispersions:`` section and plan its campaign."""
    analysis = load_analysis(path, display)
    spec, loaded, model = analysis.spec, analysis.source, analysis.model
    parameters, factor = dispersion_plan(spec, loaded)
    dispersions = spec.dispersions
    assert dispersions is not None
    winds = np.ascontiguousarray(model.grid[:, pl.WIND]).reshape(1, -1)
    profiles: list[WindProfile] = []
    names: list[str] = []
    fingerprint = analysis.fingerprint
    candidates = profile_candidates(spec, loaded)
    if candidates:
        winds, profiles, csv_bytes = _candidate_winds(spec, loaded, model, candidates,
                                                      Path(path).parent)
        names = [candidate.describe() for candidate in candidates]
        if csv_bytes:  # the profiles' CSV files are inputs of the campaign too
            digest = hashlib.sha256(fingerprint.encode())
            for raw in csv_bytes:
                digest.update(b"\0" + raw)
            fingerprint = digest.hexdigest()
    return CampaignPlan(loaded.file, spec.analysis, fingerprint,
                        dispersions.seed if seed is None else seed, dispersions.runs,
                        tuple(parameters), factor, model, spec.wind.factor, winds,
                        tuple(profiles), tuple(names),
                        np.array([c.probability for c in candidates] or [1.0]))


def _locator(loaded: LoadedYaml, path: tuple[str | int, ...]) -> Locate:
    def locate(field: str) -> Position | None:
        return loaded.position((*path, field))

    return locate


def _candidate_winds(spec: AnalysisSpec, loaded: LoadedYaml, model: FlightModel,
                     candidates: list[ProfileCandidate], base_dir: Path,
                     ) -> tuple[FloatArray, list[WindProfile], list[bytes]]:
    """Each candidate profile (with the file's gust) at the trajectory's altitude on the
    grid's half steps, (K, grid rows); the file's own is the grid's wind column itself.
    Reads (and checks) the CSV files; returns their bytes for the fingerprint."""
    sim = spec.simulation
    half = np.asarray(sim.start.value + 0.5 * model.dt * np.arange(2 * model.n_steps + 1),
                      dtype=np.float64)  # the grid's half steps, as build_flight makes them
    points = spec.trajectory.altitude
    altitude = np.asarray(np.interp(half, np.array([p.t.value for p in points]),
                                    np.array([p.h.value for p in points])), dtype=np.float64)
    rows: list[FloatArray] = []
    profiles: list[WindProfile] = []
    csv_bytes: list[bytes] = []
    for candidate in candidates:
        if candidate.path == ("wind", "profile"):
            profile, row = model.wind, model.grid[:, pl.WIND]
        else:
            profile, raw = build_wind(candidate.spec, spec.wind.gust, base_dir, loaded.file,
                                      candidate.name, _locator(loaded, (*candidate.path, "csv")))
            row = profile.speed(altitude, half)
            if raw is not None:
                csv_bytes.append(raw)
        profiles.append(profile)
        rows.append(row)
    return np.ascontiguousarray(np.vstack(rows), dtype=np.float64), profiles, csv_bytes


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
    rate_limits: FloatArray  # rad/s, inf for none
    profiles: IntArray  # the wind profile (row of plan.winds) each run flies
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
               "actuator.delay": np.full(n, model.delay_steps * model.dt),
               "actuator.rate_limit": np.full(n, model.rate_limit / DEG)}
    for j, p in enumerate(plan.parameters):
        if p.column is None:
            scalars[p.name] = apply_scalar(p, deltas[:, j])
    shown = sampled_values(list(plan.parameters), deltas)
    profiles = np.zeros(n, dtype=np.int64)
    if plan.has_profiles:
        profiles = sample_profiles(plan.seed, plan.profile_probabilities, start, stop)
        shown[PROFILE_INPUT] = profiles.astype(np.float64)
    return SampleInputs(
        columns=np.array([p.column for _, p in table], dtype=np.int64),
        scales=scales, offsets=offsets, wind_factors=scalars["wind.factor"],
        beta_maxes=scalars["actuator.beta_max"] * DEG,
        omegas=scalars["actuator.bandwidth"] * 2 * math.pi,
        zetas=scalars["actuator.damping"],
        delays=np.round(scalars["actuator.delay"] / model.dt).astype(np.int64),
        rate_limits=np.ascontiguousarray(scalars["actuator.rate_limit"] * DEG),
        profiles=profiles, shown=shown)


def evaluate_samples(plan: CampaignPlan, start: int, stop: int,
                     ) -> tuple[FloatArray, SampleInputs]:
    """Raw kernel results (stop - start, campaign_kernel.N_RESULTS), SI/rad."""
    model = plan.model
    inputs = sample_inputs(plan, start, stop)
    samples = ck.Samples(
        grid=model.grid, winds=plan.winds, profiles=inputs.profiles, columns=inputs.columns,
        scales=inputs.scales, offsets=inputs.offsets, dt=model.dt, n_steps=model.n_steps,
        x0=model.x0, wind_factors=inputs.wind_factors, beta_maxes=inputs.beta_maxes,
        rate_limits=inputs.rate_limits, actuator=model.actuator, omegas=inputs.omegas,
        zetas=inputs.zetas, delays=inputs.delays, error_limit=model.error_limit,
        search=model.search, flex=model.flex)
    results = ck.evaluate(samples)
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
        "blew_up": failed,
        "no_critical_factor": ~failed & ~np.isfinite(critical),
    }
    stats = CampaignStats()
    stats.add(start, metrics, flags, inputs.shown,
              inputs.profiles if plan.has_profiles else None)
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
        plan = self.plan
        described = [p.describe() for p in plan.parameters]
        if plan.has_profiles:
            shares = ", ".join(f"{100 * p:.4g} %" for p in plan.profile_probabilities)
            described.append(f"{PROFILE_INPUT}: one of {len(plan.profiles)} profiles "
                             f"({shares})")
        summary = {"file": plan.file, "analysis": plan.title,
                   "fingerprint": plan.fingerprint, "seed": plan.seed,
                   "runs_requested": self.requested, "runs_done": self.done,
                   "complete": self.done == self.requested and not self.interrupted,
                   "dispersions": described, **self.stats.summary()}
        if plan.has_profiles:  # per profile: its share, runs, statistics (no worst cases)
            summary["wind_profiles"] = [
                {"index": k, "profile": name, "probability": float(probability),
                 **self.stats.group_summary(k)}
                for k, (name, probability) in enumerate(
                    zip(plan.profile_names, plan.profile_probabilities, strict=True))]
        return summary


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
    """Run ``index``'s flight model (with its wind profile), wind factor and sampled
    inputs, for a re-run alone."""
    inputs = sample_inputs(plan, index, index + 1)
    grid = plan.model.grid.copy()
    profile = int(inputs.profiles[0])
    grid[:, pl.WIND] = plan.winds[profile]
    for k, column in enumerate(inputs.columns):
        grid[:, column] = grid[:, column] * inputs.scales[0, k] + inputs.offsets[0, k]
    model = dataclasses.replace(
        plan.model, grid=grid, beta_max=float(inputs.beta_maxes[0]),
        omega=float(inputs.omegas[0]), zeta=float(inputs.zetas[0]),
        delay_steps=int(inputs.delays[0]), rate_limit=float(inputs.rate_limits[0]),
        wind=plan.profiles[profile] if plan.has_profiles else plan.model.wind)
    shown = {name: float(values[0]) for name, values in inputs.shown.items()}
    return model, float(inputs.wind_factors[0]), shown


def input_units(path: Path | str) -> dict[str, str]:
    """The unit of each sampled input as ``sample_inputs`` shows it ("" dimensionless)."""
    analysis = load_analysis(path)
    parameters, _ = dispersion_plan(analysis.spec, analysis.source)
    units = {}
    for p in parameters:
        key = p.name if p.column is None else p.name + (" ×" if p.relative else " +")
        units[key] = p.unit
    return units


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
    if plan.has_profiles:
        profile = int(shown[PROFILE_INPUT])
        title += f", wind profile {profile}: {plan.profile_names[profile]}"
    return AnalysisResult(loaded.file, title, plan.fingerprint, six.steps, model,
                          six.runs), shown
