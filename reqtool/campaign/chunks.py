"""The campaign's plan and chunks: what a chunk needs, and a chunk from inputs to statistics.

``CampaignPlan`` (picklable, shipped once to every Dask worker), the sampled inputs of runs
[start, stop), their evaluation by the kernel (``kernel``) and the chunk's
``CampaignStats``. Both the local runner (``runner.run_campaign``) and the Dask one
(``dask_runner``) build on this module, which imports neither of them: no import cycle.
"""

from __future__ import annotations

import dataclasses
import hashlib
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from reqtool.analyze.dispersions import Parameter
from reqtool.analyze.flex import FlexTemplate
from reqtool.analyze.flight import FlightModel
from reqtool.analyze.wind import WindProfile
from reqtool.campaign import kernel as ck
from reqtool.campaign.margins import MET, MarginPlan, chunk_margins
from reqtool.campaign.sampling import (
    apply_scalar,
    sample_profiles,
    sample_truncated,
    sampled_values,
)
from reqtool.campaign.stats import CampaignStats
from reqtool.physics import flight_loads as fl
from reqtool.physics import pitch_loop as pl
from reqtool.physics.units import DEG, SATURATION_TOLERANCE, TWO_PI

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]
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
    # the per-run window check (``kernel.window_unstable``): grid rows, drift threshold (s),
    # the nominal loop's fastest rate (rad/s)
    screen_rows: npt.NDArray[np.int64] = dataclasses.field(
        default_factory=lambda: np.zeros(0, dtype=np.int64))
    drift_threshold_s: float = math.inf
    fastest: float = 1.0
    # the file's modes and filters, when some of their parameters are dispersed
    flex_template: FlexTemplate | None = None
    margins: MarginPlan | None = None  # step 7's margins per run (``--margins``)
    # whether the flights fly the modes and filters (``simulation.flexible_body``): else a
    # run's dispersed modes and filters reach only step 7's margins
    flies_flex: bool = True

    @property
    def has_profiles(self) -> bool:
        """Whether runs draw their wind profile (``dispersions.wind.profiles``)."""
        return bool(self.profiles)

    @property
    def token(self) -> str:
        """Names the campaign (inputs and seed) for task keys."""
        return hashlib.sha256(f"{self.fingerprint}\0{self.seed}".encode()).hexdigest()[:16]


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
    delays: FloatArray  # s, flown exactly
    rate_limits: FloatArray  # rad/s, inf for none
    profiles: IntArray  # the wind profile (row of plan.winds) each run flies
    shown: dict[str, FloatArray]
    # each run's flex (its modes and filters: step 7's, and the flights' when they fly
    # them, ``CampaignPlan.flies_flex``), when modes or filters are dispersed
    flexes: FloatArray | None = None
    redraws: dict[str, int] = dataclasses.field(default_factory=dict)  # outside their range


def sample_inputs(plan: CampaignPlan, start: int, stop: int) -> SampleInputs:
    n = stop - start
    model = plan.model
    deltas, redrawn = sample_truncated(list(plan.parameters), plan.factor, plan.seed, start,
                                       stop)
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
               "actuator.bandwidth": np.full(n, model.omega / TWO_PI),
               "actuator.damping": np.full(n, model.zeta),
               "actuator.delay": np.full(n, model.delay),
               "actuator.rate_limit": np.full(n, model.rate_limit / DEG)}
    for j, p in enumerate(plan.parameters):
        if p.column is None:
            scalars[p.name] = apply_scalar(p, deltas[:, j])
    shown = sampled_values(list(plan.parameters), deltas)
    flexes = None
    if plan.flex_template is not None:
        names = [p.name for p in plan.parameters if p.name.startswith(("bending[",
                                                                        "controller.filters["))]
        flexes = np.ascontiguousarray(np.stack([
            plan.flex_template.flex_with({name: float(scalars[name][i]) for name in names})
            for i in range(n)]))
    profiles = np.zeros(n, dtype=np.int64)
    if plan.has_profiles:
        profiles = sample_profiles(plan.seed, plan.profile_probabilities, start, stop)
        shown[PROFILE_INPUT] = profiles.astype(np.float64)
    return SampleInputs(
        columns=np.array([p.column for _, p in table], dtype=np.int64),
        scales=scales, offsets=offsets, wind_factors=scalars["wind.factor"],
        beta_maxes=scalars["actuator.beta_max"] * DEG,
        omegas=scalars["actuator.bandwidth"] * TWO_PI,
        zetas=scalars["actuator.damping"],
        delays=np.ascontiguousarray(scalars["actuator.delay"], dtype=np.float64),
        rate_limits=np.ascontiguousarray(scalars["actuator.rate_limit"] * DEG),
        profiles=profiles, shown=shown, flexes=flexes,
        redraws={p.name: int(count) for p, count in zip(plan.parameters, redrawn,
                                                         strict=True) if p.bounds[0] > -math.inf
                 or p.bounds[2] < math.inf})


def kernel_samples(plan: CampaignPlan, start: int, stop: int,
                   ) -> tuple[ck.Samples, SampleInputs]:
    """Runs start..stop as the kernel reads them, and their sampled inputs."""
    model = plan.model
    inputs = sample_inputs(plan, start, stop)
    samples = ck.Samples(
        grid=model.grid, winds=plan.winds, profiles=inputs.profiles, columns=inputs.columns,
        scales=inputs.scales, offsets=inputs.offsets, dt=model.dt, n_steps=model.n_steps,
        x0=model.x0, wind_factors=inputs.wind_factors, beta_maxes=inputs.beta_maxes,
        rate_limits=inputs.rate_limits, actuator=model.actuator, omegas=inputs.omegas,
        zetas=inputs.zetas, delays=inputs.delays, error_limit=model.error_limit,
        search=model.search, flex=model.flex,
        flexes=inputs.flexes if plan.flies_flex else None, load=model.load,
        loads=np.full((stop - start if model.load.size else 0, fl.N_LOADS), math.nan),
        screen_rows=plan.screen_rows, drift_threshold_s=plan.drift_threshold_s,
        fastest=plan.fastest, grid_start=float(model.times[0]))
    return samples, inputs


def evaluate_samples(plan: CampaignPlan, start: int, stop: int,
                     ) -> tuple[FloatArray, SampleInputs]:
    """Raw kernel results (stop - start, kernel.N_RESULTS), SI/rad."""
    results, inputs, _ = evaluate_with_loads(plan, start, stop)
    return results, inputs


def evaluate_with_loads(plan: CampaignPlan, start: int, stop: int,
                        ) -> tuple[FloatArray, SampleInputs, FloatArray]:
    """``evaluate_samples`` and each run's loads of its critical-factor flight
    ((stop - start, N_LOADS), SI; (0, N_LOADS) without a nozzle load in the file)."""
    samples, inputs = kernel_samples(plan, start, stop)
    return ck.evaluate(samples), inputs, samples.loads


# The campaign's load metrics: name, column, factor. In kN, kN·m, kW and kJ, so that the
# statistics' histogram (1e-4 to 1e4, stats.LOW/HIGH) holds launcher-sized loads.
LOAD_METRICS = (("loads.peak_hinge_moment_knm", fl.L_PEAK_MOMENT, 1e-3),
                ("loads.peak_force_kn", fl.L_PEAK_FORCE, 1e-3),
                ("loads.rms_force_kn", fl.L_RMS_FORCE, 1e-3),
                ("loads.peak_speed_m_s", fl.L_PEAK_SPEED, 1.0),
                ("loads.peak_power_kw", fl.L_PEAK_POWER, 1e-3),
                ("loads.energy_kj", fl.L_ENERGY, 1e-3),
                ("loads.stroke_used_m", fl.L_STROKE_USED, 1.0))


@dataclass(frozen=True, slots=True)
class ChunkResult:
    index: int
    start: int
    stop: int
    stats: CampaignStats


def evaluate_chunk(plan: CampaignPlan, index: int, start: int, stop: int) -> ChunkResult:
    """One chunk, start to statistics: idempotent, keyed by ``index``."""
    results, inputs, loads = evaluate_with_loads(plan, start, stop)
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
    if loads.shape[0]:  # the critical-factor flight's loads: where ω_SR has a value
        valid = np.where(np.isfinite(results[:, ck.R_REQUIRED_RATE]), 1.0, np.nan)
        for name, column, factor in LOAD_METRICS:
            metrics[name] = valid * loads[:, column] * factor
    lost = status == pl.STATUS_LOST_CONTROL
    flags = {
        "lost_control": lost,
        "saturated": ~failed & (results[:, ck.R_FLOWN_MAX_BETA]
                                >= inputs.beta_maxes * (1 - SATURATION_TOLERANCE)),
        "blew_up": failed,
        # inf: none up to the search's maximum (NaN: a run without values, counted above)
        "no_critical_factor": np.isposinf(critical),
        "lost_control_without_wind": lost & np.isnan(critical),
        # the run's closed loop unstable in the window, or its response growing: no value
        "unstable": status == ck.RUN_UNSTABLE,
    }
    if plan.margins is not None:  # step 7 per run: none for a run without values
        failing: dict[str, npt.NDArray[np.bool_]] = {}
        margins, met = chunk_margins(
            plan.margins, plan.model.actuator, inputs.columns, inputs.scales, inputs.offsets,
            inputs.omegas, inputs.zetas, inputs.delays, inputs.flexes,
            ~failed & (status != ck.RUN_UNSTABLE), failing)
        metrics.update(margins)
        flags[MET] = met
        flags.update(failing)
    stats = CampaignStats()
    stats.add(start, metrics, flags, inputs.shown,
              inputs.profiles if plan.has_profiles else None,
              results[:, ck.R_UNSTABLE_TIME], inputs.redraws)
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
                   "dispersions": described, "notes": list(plan.model.notes),
                   **self.stats.summary()}
        if plan.has_profiles:  # per profile: its share, runs, statistics (no worst cases)
            summary["wind_profiles"] = [
                {"index": k, "profile": name, "probability": float(probability),
                 **self.stats.group_summary(k)}
                for k, (name, probability) in enumerate(
                    zip(plan.profile_names, plan.profile_probabilities, strict=True))]
        return summary


