"""The campaign's one-pass dual kernel against the single-flight kernel it replaces.

``dual_flight.simulate_dual`` flies wind factors 0 and 1 together on a grid scaled on the fly;
it must give what two ``pitch_loop.simulate`` flights give on the sampled (copied, scaled)
grid, and the campaign's saturated fallback what a direct saturated flight gives.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numba
import numpy as np
import pytest

from reqtool.analyze import campaign_kernel as ck
from reqtool.analyze.campaign import CampaignPlan, campaign_plan, case_model, sample_inputs
from reqtool.physics import dual_flight as df
from reqtool.physics import pitch_loop as pl
from tests.campaign.helpers import campaign_file

INF = math.inf
DEG = math.pi / 180

WIDE: dict[str, Any] = {
    "vehicle": {"mu_alpha": {"std": "15 %"}, "Z_alpha": {"std": "20 %"},
                "mu_beta": {"std": "0.3 1/s^2"}, "u": {"std": "2 %"}},
    "controller": {"K_p": {"std": "5 %"}, "K_d": {"std": "10 %"}},
    "wind": {"factor": {"std": 2.0}},
}

ACTUATORS: dict[str, tuple[dict[str, Any], dict[str, Any]]] = {
    "ideal": ({"model": "ideal", "beta_max": "3 deg"}, {}),
    "ideal, delayed": ({"model": "ideal", "beta_max": "3 deg", "delay": "0.05 s"},
                       {"delay": {"std": "0.02 s"}}),
    "first order, delayed": ({"model": "first_order", "beta_max": "3 deg",
                              "bandwidth": "5 Hz", "delay": "0.03 s"},
                             {"bandwidth": {"std": "20 %"}}),
    "second order": ({"model": "second_order", "beta_max": "3 deg", "bandwidth": "1.5 Hz",
                      "damping": 0.5}, {"bandwidth": {"std": "30 %"}, "damping": {"std": 0.2}}),
}


def _plan(tmp_path: Path, actuator: str) -> CampaignPlan:
    spec, spread = ACTUATORS[actuator]
    dispersions = {**WIDE, "seed": 11, **({"actuator": spread} if spread else {})}
    return campaign_plan(campaign_file(tmp_path, dispersions, actuator=spec))


def _full_rows(plan: CampaignPlan, index: int) -> tuple[np.ndarray, np.ndarray]:
    inputs = sample_inputs(plan, index, index + 1)
    scale, offset = np.ones(pl.N_COLUMNS), np.zeros(pl.N_COLUMNS)
    scale[inputs.columns] = inputs.scales[0]
    offset[inputs.columns] = inputs.offsets[0]
    return scale, offset


def _close(actual: np.ndarray, expected: np.ndarray) -> None:
    scale = float(np.max(np.abs(expected)))
    np.testing.assert_allclose(actual, expected, rtol=1e-12, atol=1e-12 * scale)


@pytest.mark.parametrize("actuator", list(ACTUATORS))
def test_dual_flight_equals_two_single_flights(tmp_path: Path, actuator: str) -> None:
    plan = _plan(tmp_path, actuator)
    model = plan.model
    for index in (0, 1, 2):
        sampled, _, _ = case_model(plan, index)  # the grid copied and scaled, as before
        assert not np.array_equal(sampled.grid, model.grid)
        flights = []
        for factor in (0.0, 1.0):
            out = np.empty((model.n_steps + 1, pl.N_OUTPUTS))
            status, last, *_ = pl.simulate(
                sampled.grid, model.dt, model.n_steps, model.x0, factor, INF,
                sampled.actuator, sampled.omega, sampled.zeta, sampled.delay_steps, INF, INF,
                out, True)
            assert status == pl.STATUS_OK and last == model.n_steps
            flights.append(out)
        scale, offset = _full_rows(plan, index)
        trace = np.full((model.n_steps + 1, df.N_DUAL), np.nan)
        history = np.zeros((2, sampled.delay_steps + 1))
        status_0, status_1, last = df.simulate_dual(
            model.grid, scale, offset, model.dt, model.n_steps, model.x0, sampled.actuator,
            sampled.omega, sampled.zeta, sampled.delay_steps, history, trace)
        assert (status_0, status_1, last) == (pl.STATUS_OK, pl.STATUS_OK, model.n_steps)
        _close(trace[:, df.DUAL_BETA_0], flights[0][:, pl.OUT_BETA])
        _close(trace[:, df.DUAL_BETA_1], flights[1][:, pl.OUT_BETA])
        _close(trace[:, df.DUAL_ERROR_0], flights[0][:, pl.OUT_ERROR])
        _close(trace[:, df.DUAL_ERROR_1], flights[1][:, pl.OUT_ERROR])


def test_dual_flight_stops_where_the_first_single_flight_blows_up(tmp_path: Path) -> None:
    """A fast second-order actuator at 10 ms: ω·dt near RK4's limit, a runaway for some
    samples. The pass stops at the first blow-up, with the single flights' values to it."""
    spec = {"model": "second_order", "beta_max": "3 deg", "bandwidth": "40 Hz",
            "damping": 0.7, "delay": "0.02 s"}
    dispersions = {"seed": 5, "wind": {"factor": {"std": 1.0}},
                   "actuator": {"bandwidth": {"distribution": "uniform", "half_width": "50 %"}}}
    plan = campaign_plan(campaign_file(tmp_path, dispersions, actuator=spec))
    model = plan.model
    blown = 0
    for index in range(12):
        sampled, _, _ = case_model(plan, index)
        singles = []
        for factor in (0.0, 1.0):
            out = np.empty((model.n_steps + 1, pl.N_OUTPUTS))
            status, last, *_ = pl.simulate(
                sampled.grid, model.dt, model.n_steps, model.x0, factor, INF,
                sampled.actuator, sampled.omega, sampled.zeta, sampled.delay_steps, INF, INF,
                out, True)
            singles.append((status, last, out))
        scale, offset = _full_rows(plan, index)
        trace = np.empty((model.n_steps + 1, df.N_DUAL))
        history = np.zeros((2, sampled.delay_steps + 1))
        status_0, status_1, last = df.simulate_dual(
            model.grid, scale, offset, model.dt, model.n_steps, model.x0, sampled.actuator,
            sampled.omega, sampled.zeta, sampled.delay_steps, history, trace)
        assert last == min(singles[0][1], singles[1][1])
        for status, (single_status, single_last, _) in zip((status_0, status_1), singles,
                                                            strict=True):
            assert status == (single_status if single_last == last else pl.STATUS_OK)
        blown += status_0 == pl.STATUS_BLOW_UP or status_1 == pl.STATUS_BLOW_UP
        for column, (_, _, out), output in ((df.DUAL_BETA_0, singles[0], pl.OUT_BETA),
                                            (df.DUAL_BETA_1, singles[1], pl.OUT_BETA),
                                            (df.DUAL_ERROR_0, singles[0], pl.OUT_ERROR),
                                            (df.DUAL_ERROR_1, singles[1], pl.OUT_ERROR)):
            finite = np.isfinite(out[:last + 1, output])
            _close(trace[:last + 1, column][finite], out[:last + 1, output][finite])
    assert 0 < blown < 12, "the sample should hold both runaway and sound runs"


@pytest.mark.parametrize("actuator", list(ACTUATORS))
def test_campaign_results_equal_direct_flights_saturated_fallback_included(
        tmp_path: Path, actuator: str) -> None:
    """Per sample, against direct ``simulate`` flights on the sampled grid: the flown
    figures of the saturated third flight to 1e-12 (the same flight), those of the linear
    shortcut and the superposed max |β| to 1e-9 (superposition's rounding, as elsewhere)."""
    plan = _plan(tmp_path, actuator)
    model = plan.model
    n = 40
    inputs = sample_inputs(plan, 0, n)
    results = np.empty((n, ck.N_RESULTS))
    ck.campaign_batch(model.grid, inputs.columns, inputs.scales, inputs.offsets, model.dt,
                      model.n_steps, model.x0, inputs.wind_factors, inputs.beta_maxes,
                      model.actuator, inputs.omegas, inputs.zetas, inputs.delays,
                      model.error_limit, results)
    paths = set()
    scratch = np.empty((1, pl.N_OUTPUTS))
    for i in range(n):
        sampled, factor, _ = case_model(plan, i)
        free = pl.simulate(sampled.grid, model.dt, model.n_steps, model.x0, factor, INF,
                           sampled.actuator, sampled.omega, sampled.zeta,
                           sampled.delay_steps, INF, INF, scratch, False)
        linear = results[i, ck.R_LINEAR_OK] == 1.0
        if linear and free[0] == pl.STATUS_OK:  # else: a numerical failure, not superposed
            assert results[i, ck.R_MAX_BETA] == pytest.approx(free[2], rel=1e-9)
        status, _, max_beta, max_error, max_rate, _ = pl.simulate(
            sampled.grid, model.dt, model.n_steps, model.x0, factor, sampled.beta_max,
            sampled.actuator, sampled.omega, sampled.zeta, sampled.delay_steps, INF,
            model.error_limit, scratch, False)
        shortcut = (linear and status == pl.STATUS_OK
                    and max_beta < sampled.beta_max * (1 - 1e-9))
        rel = 1e-9 if shortcut else 1e-12
        assert results[i, ck.R_STATUS] == status
        assert results[i, ck.R_FLOWN_MAX_BETA] == pytest.approx(max_beta, rel=rel)
        assert results[i, ck.R_FLOWN_ERROR] == pytest.approx(max_error, rel=rel)
        assert results[i, ck.R_FLOWN_RATE] == pytest.approx(max_rate, rel=rel)
        paths.add("linear" if shortcut else "third flight")
    assert paths == {"linear", "third flight"}, "the sample should take both paths"


def test_results_do_not_depend_on_the_thread_count(tmp_path: Path) -> None:
    """Each thread has its own work arrays: one thread or all give the same bits."""
    plan = _plan(tmp_path, "first order, delayed")
    model = plan.model
    n = 30
    inputs = sample_inputs(plan, 0, n)
    runs = []
    threads = numba.get_num_threads()
    try:
        for count in sorted({1, threads}):
            numba.set_num_threads(count)
            results = np.empty((n, ck.N_RESULTS))
            ck.campaign_batch(model.grid, inputs.columns, inputs.scales, inputs.offsets,
                              model.dt, model.n_steps, model.x0, inputs.wind_factors,
                              inputs.beta_maxes, model.actuator, inputs.omegas, inputs.zetas,
                              inputs.delays, model.error_limit, results)
            runs.append(results)
    finally:
        numba.set_num_threads(threads)
    assert all(np.array_equal(runs[0], other, equal_nan=True) for other in runs[1:])
