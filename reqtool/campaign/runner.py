"""Monte Carlo dispersion campaigns over the pitch loop (``reqtool campaign``).

Python API::

    from reqtool.campaign.runner import campaign_plan, run_campaign
    plan = campaign_plan("analyses/vls1.yaml", seed=1)
    result = run_campaign(plan, runs=10_000)
    result.stats.summary()["metrics"]["required_slew_rate_deg_s"]["percentiles"]["p99_7"]

A campaign is cut into chunks of consecutive run indices. A chunk is a pure function of
(plan, start, stop): run i's inputs come from (seed, i) alone (``sampling.py``), the
kernel evaluates the chunk on all cores (``kernel.py``) and the chunk returns its
``CampaignStats``, which merge exactly in any order (``stats.py``). So the same
seed gives the same statistics whatever the chunk size, the worker count, the retries or
the order chunks finish in; locally the chunks run one after the other (each one parallel
inside), on Dask (``dask_runner.py``) as one task each.

Alternative wind profiles (``dispersions.wind.profiles``) are interpolated once, when the
campaign is planned, at the trajectory's altitude on the grid's half steps: ``winds``, one
row per candidate profile (row 0 the file's own unless ``include_nominal: false``). Each
run's drawn index picks the row the kernel reads as the grid's wind column. Without
profiles ``winds`` is the grid's own wind column, and the results are those of before.
"""

from __future__ import annotations

import dataclasses
import hashlib
import time
from pathlib import Path

import numpy as np
import numpy.typing as npt

from reqtool.analyze import AnalysisResult, load_analysis, steps_loads
from reqtool.analyze.dispersions import (
    ProfileCandidate,
    check_flex_dispersions,
    dispersion_plan,
    profile_candidates,
)
from reqtool.analyze.flex import FlexTemplate
from reqtool.analyze.flight import FlightModel, check_step
from reqtool.analyze.six_steps import run_six_steps
from reqtool.analyze.spec import AnalysisSpec
from reqtool.analyze.stability import ActuatorCase, LoopDispersion, judged_rows
from reqtool.analyze.stability_search import run_stability
from reqtool.analyze.stability_sweep import (
    SweptLoop,
    base_times,
    drift_threshold,
    fastest_rate,
    flight_window,
)
from reqtool.analyze.wind import Locate, WindProfile, build_wind
from reqtool.campaign import kernel as ck
from reqtool.campaign.chunks import (  # re-exported: the campaign's public API
    DEFAULT_CHUNK,
    PROFILE_INPUT,
    CampaignError,
    CampaignPlan,
    CampaignResult,
    ChunkResult,
    Progress,
    SampleInputs,
    chunks,
    evaluate_chunk,
    evaluate_samples,
    kernel_samples,
    sample_inputs,
)
from reqtool.campaign.kernel import FROZEN_EVERY_S, SCREEN_SPACING_S
from reqtool.campaign.margins import margin_plan
from reqtool.campaign.stats import CampaignStats
from reqtool.load.diagnostics import Position
from reqtool.load.yaml_reader import LoadedYaml
from reqtool.physics import pitch_loop as pl

__all__ = ["DEFAULT_CHUNK", "PROFILE_INPUT", "CampaignError", "CampaignPlan", "CampaignResult",
           "ChunkResult", "Progress", "SampleInputs", "campaign_plan", "case_dispersion",
           "case_model", "chunks", "compile_kernels", "evaluate_chunk", "evaluate_samples",
           "input_units", "run_campaign", "run_case", "sample_inputs"]

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]


def campaign_plan(path: Path | str, seed: int | None = None, display: str | None = None,
                  margins: bool | None = None, *, require_use: bool = True) -> CampaignPlan:
    """Validate an analysis file with a ``dispersions:`` section and plan its campaign;
    ``margins``: step 7's margins per run (``--margins``; off by default: they cost about
    1.7-2.0 ms a run, 3.6-4.8× a VLS-1 campaign, see benchmarks/bench_campaign.py).
    ``require_use`` False skips the check that every dispersed mode or filter reaches the flights
    or the margins (``check_flex_dispersions``): for a plan that only compiles kernels."""
    analysis = load_analysis(path, display)
    spec, loaded, model = analysis.spec, analysis.source, analysis.model
    parameters, factor = dispersion_plan(spec, loaded, judged_rows(spec, model))
    if require_use:
        check_flex_dispersions(spec, loaded, bool(margins), "pass --margins")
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
    rows, fastest = screen_rows(spec, model)
    return CampaignPlan(loaded.file, spec.analysis, fingerprint,
                        dispersions.seed if seed is None else seed, dispersions.runs,
                        tuple(parameters), factor, model, spec.wind.factor, winds,
                        tuple(profiles), tuple(names),
                        np.array([c.probability for c in candidates] or [1.0]),
                        rows, drift_threshold(spec), fastest,
                        FlexTemplate.of(spec) if any(
                            p.name.startswith(("bending[", "controller.filters["))
                            for p in parameters) else None,
                        margin_plan(spec, model) if margins else None,
                        spec.simulation.flexible_body)


def screen_rows(spec: AnalysisSpec, model: FlightModel) -> tuple[IntArray, float]:
    """The grid rows at which each run's closed loop is checked (``kernel.window_unstable``):
    the table rows, the window's ends and every ``SCREEN_SPACING_S`` (``stability_sweep.
    base_times``), and the times where the nominal sweep's largest real part peaks; and the
    nominal loop's fastest rate (for the Padé order)."""
    window = flight_window(spec, model)
    real = window.max_real_per_s
    peaks = [window.times_s[k] for k in range(real.size)
             if (k == 0 or real[k] >= real[k - 1]) and (k == real.size - 1
                                                        or real[k] >= real[k + 1])]
    times = np.concatenate([base_times(spec, model, SCREEN_SPACING_S), peaks])
    index = np.unique(np.clip(np.round((times - model.times[0]) / (0.5 * model.dt)), 0,
                              model.grid.shape[0] - 1).astype(np.int64))
    rows = model.grid[index]
    loop = SweptLoop(model.actuator, model.omega, model.zeta, model.delay, model.flex)
    return index, fastest_rate(loop, rows[:: max(1, rows.shape[0] // 8)])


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


def run_campaign(plan: CampaignPlan, runs: int | None = None, chunk: int = DEFAULT_CHUNK,
                 progress: Progress | None = None, scheduler: str | None = None,
                 ) -> CampaignResult:
    """Run the campaign here (all cores) or on the Dask scheduler at ``scheduler``.
    ``progress(done, total)`` is called at the start (0 done) and after each chunk.
    Ctrl-C stops it after the chunk in flight; the result then says how many runs it has."""
    total = plan.default_runs if runs is None else runs
    begin = time.perf_counter()
    if progress is not None:
        progress(0, total)
    if scheduler is not None:
        from reqtool.campaign.dask_runner import run_on_dask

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


def compile_kernels(path: Path | str, *, beside_analysis: bool = False) -> None:
    """Compile the campaign's kernels for the analysis file at ``path`` into numba's cache
    (or load them from it), by flying 4 of its runs: first the stability screen (their
    closed-loop eigenvalues at the screen times, and the step check), then the flights
    (their superposition pairs, and the same runs with a nozzle that saturates at once, a
    thousandth of β_max, as the campaign flies saturated runs in full). For a process that
    compiles ahead of a campaign: ``reqtool verify`` after an install, beside its analysis,
    and the test suite before its workers start. ``beside_analysis``: in a process beside
    one that analyzes the file (``compile_ahead``: first the kernels that analysis needs
    after its flight kernel, and the pairs only once it has cached the flight kernel, which
    is then loaded here instead of compiled a second time)."""
    from reqtool.campaign import compile_ahead

    plan = campaign_plan(path, require_use=False)
    if beside_analysis:
        compile_ahead.analysis_kernels(plan.model)
    samples, _ = kernel_samples(plan, 0, 4)
    which = np.arange(samples.wind_factors.size, dtype=np.int64)
    ck.window_unstable(samples, which)
    ck.step_too_coarse(samples, which)
    if beside_analysis:
        compile_ahead.wait_for_flight_kernel()
    ck.superposed_pairs(samples)
    ck.fly_samples(samples, which, samples.wind_factors, samples.beta_maxes * 1e-3,
                   samples.rate_limits)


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
        delay=float(inputs.delays[0]), rate_limit=float(inputs.rate_limits[0]),
        wind=plan.profiles[profile] if plan.has_profiles else plan.model.wind,
        flex=plan.model.flex if inputs.flexes is None or not plan.flies_flex
        else inputs.flexes[0].copy())
    shown = {name: float(values[0]) for name, values in inputs.shown.items()}
    return model, float(inputs.wind_factors[0]), shown


def input_units(path: Path | str) -> dict[str, str]:
    """The unit of each sampled input as ``sample_inputs`` shows it ("" dimensionless)."""
    analysis = load_analysis(path)
    parameters, _ = dispersion_plan(analysis.spec, analysis.source,
                                    judged_rows(analysis.spec, analysis.model))
    units = {}
    for p in parameters:
        key = p.name if p.column is None else p.name + (" ×" if p.relative else " +")
        units[key] = p.unit
    return units


def run_case(path: Path | str, index: int, seed: int | None = None,
             ) -> tuple[AnalysisResult, dict[str, float]]:
    """The six steps on campaign run ``index`` alone (``reqtool analyze --case``)."""
    analysis = load_analysis(path)
    # step 7 on the run's own loop when the file has a stability section: its dispersed
    # modes and filters reach the margins even where the flights are rigid
    plan = campaign_plan(path, seed, require_use=False)
    check_flex_dispersions(analysis.spec, analysis.source, analysis.spec.stability is not None,
                           "add a 'stability:' section (step 7 then judges each run's modes)")
    model, wind_factor, shown = case_model(plan, index)
    # a step outside RK4's region on this run's own loop: a blow-up in the campaign, and the
    # same located error here (at the frozen times the campaign checks it at)
    rows = np.arange(0, model.grid.shape[0], max(1, 2 * round(FROZEN_EVERY_S / model.dt)))
    check_step(analysis.source, model, model.times[0] + 0.5 * model.dt * rows,
               model.grid[rows])
    spec: AnalysisSpec = analysis.spec.model_copy(
        update={"wind": analysis.spec.wind.model_copy(update={"factor": wind_factor})})
    loaded: LoadedYaml = analysis.source
    six = run_six_steps(spec, loaded, model)
    stability = None
    if spec.stability is not None:  # step 7 on the run's own loop, as --margins judges it
        stability = run_stability(spec, loaded, model, case_dispersion(plan, index))
    title = f"{analysis.spec.analysis} — campaign case {index} (seed {plan.seed})"
    if index >= plan.default_runs:  # runs are drawn by index: any index is a run of some size
        title += (f", beyond the file's {plan.default_runs} runs: the run a campaign of "
                  f"--runs {index + 1} or more flies")
    if plan.has_profiles:
        profile = int(shown[PROFILE_INPUT])
        title += f", wind profile {profile}: {plan.profile_names[profile]}"
    return AnalysisResult(loaded.file, title, plan.fingerprint, six.steps, model,
                          six.runs, stability, loads=steps_loads(model, six.steps)), shown


def case_dispersion(plan: CampaignPlan, index: int) -> LoopDispersion:
    """Run ``index``'s own loop for step 7: its table columns, modes and filters, actuator
    (what ``campaign --margins`` judges for that run)."""
    inputs = sample_inputs(plan, index, index + 1)
    actuator = ActuatorCase(plan.model.actuator, float(inputs.omegas[0]),
                            float(inputs.zetas[0]), float(inputs.delays[0]))
    return LoopDispersion(inputs.columns, inputs.scales[0].copy(), inputs.offsets[0].copy(),
                          None if inputs.flexes is None else inputs.flexes[0].copy(), actuator)
