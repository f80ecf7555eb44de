"""The fixed-step kernel agrees with an independent solver on the same model.

The reference is scipy's ``solve_ivp`` (DOP853, rtol 1e-10) on the right-hand side of
Eqs. 14-15 + Fig. 2 written out again here, with the coefficients interpolated at the
solver's own times. Stated tolerance: max |Δβ| and max |Δθ| below 1e-3 deg over the VLS-1
flight at its 10 ms step, unsaturated (wind × 1) and saturated (at the critical factor,
where β sits on ±β_max), with the ideal and with a second-order actuator.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from reqtool.analyze import load_analysis, run_analysis
from reqtool.analyze.flight import FlightModel
from reqtool.physics import loop_integrator as li
from reqtool.physics import pitch_loop as pl
from tests.analyze.helpers import VLS1, vls1_data, write_variant

TOLERANCE_DEG = 1e-3


def reference_solution(model: FlightModel, factor: float, beta_max: float,
                       ) -> tuple[np.ndarray, np.ndarray]:
    """β(t) and θ(t) in deg at the kernel's step times, by solve_ivp."""
    half = model.times[0] + 0.5 * model.dt * np.arange(model.grid.shape[0])
    columns = model.grid.T.copy()
    second = model.actuator == pl.ACTUATOR_SECOND_ORDER
    omega, zeta = model.omega, model.zeta

    def coefficients(t: float) -> list[float]:
        return [float(np.interp(t, half, column)) for column in columns]

    def beta_of(x: np.ndarray, c: list[float]) -> tuple[float, float]:
        command = (c[pl.K_P] * (x[1] - c[pl.THETA_REF]) + c[pl.K_I] * x[3]
                   + c[pl.K_D] * x[2])
        command = min(beta_max, max(-beta_max, command))
        beta = min(beta_max, max(-beta_max, x[4])) if second else command
        return beta, command

    def rhs(t: float, x: np.ndarray) -> list[float]:
        c = coefficients(t)
        beta, command = beta_of(x, c)
        alpha = (x[0] - factor * c[pl.WIND]) / c[pl.U]
        g, theta_0 = c[pl.GRAVITY], c[pl.THETA_0]
        dw = (-c[pl.Z_ALPHA] * alpha + c[pl.Z_BETA] * beta - g * math.sin(theta_0)
              - g * math.cos(theta_0) * (x[1] - theta_0) + c[pl.U] * x[2])
        dq = -c[pl.MU_Q] * x[2] + c[pl.MU_ALPHA] * alpha - c[pl.MU_BETA] * beta
        out = [dw, x[2], dq, x[1] - c[pl.THETA_REF], 0.0, 0.0]
        if second:
            out[4] = x[5]
            out[5] = omega**2 * (command - x[4]) - 2 * zeta * omega * x[5]
        return out

    x0 = [factor * model.grid[0, pl.WIND], model.x0[1], 0.0, 0.0, 0.0, 0.0]
    solution = solve_ivp(rhs, (model.times[0], model.times[-1]), x0, method="DOP853",
                         t_eval=model.times, rtol=1e-10, atol=1e-12, max_step=0.05)
    assert solution.success
    states = solution.y
    beta = np.array([beta_of(states[:, i], coefficients(t))[0]
                     for i, t in enumerate(model.times)])
    return np.degrees(beta), np.degrees(states[1])


def _compare(model: FlightModel, factor: float, saturate: bool,
             kernel_factor: float | None = None) -> float:
    run = model.run(factor if kernel_factor is None else kernel_factor, saturate=saturate,
                    record=True)
    assert run.series is not None and run.status == pl.STATUS_OK
    beta_max = model.beta_max if saturate else math.inf
    beta, theta = reference_solution(model, factor, beta_max)
    if saturate:
        assert np.max(np.abs(beta)) == pytest.approx(np.degrees(model.beta_max), abs=1e-9)
    d_beta = np.max(np.abs(np.degrees(run.series[:, pl.OUT_BETA]) - beta))
    d_theta = np.max(np.abs(np.degrees(run.series[:, pl.OUT_THETA]) - theta))
    assert d_beta < TOLERANCE_DEG, d_beta
    assert d_theta < TOLERANCE_DEG, d_theta
    return max(d_beta, d_theta)


@pytest.fixture(scope="module")
def vls1() -> Any:
    return run_analysis(VLS1)


def test_ideal_actuator_unsaturated(vls1: Any) -> None:
    _compare(vls1.model, vls1.steps.wind_factor, saturate=False)


def test_ideal_actuator_saturated(vls1: Any) -> None:
    _compare(vls1.model, vls1.steps.critical_wind_factor * 1.05, saturate=True)


def test_second_order_actuator_saturated(tmp_path: Path) -> None:
    data = vls1_data()
    data["actuator"].update({"model": "second_order", "bandwidth": "11 Hz", "damping": 0.7})
    data["simulation"]["step"] = "5 ms"
    model = load_analysis(write_variant(tmp_path, data)).model
    _compare(model, 4.6, saturate=True)


def test_the_tolerance_can_fail(vls1: Any) -> None:
    """A 1 % error in the wind factor is caught: the tolerance discriminates."""
    factor = vls1.steps.wind_factor
    with pytest.raises(AssertionError):
        _compare(vls1.model, factor, saturate=False, kernel_factor=factor * 1.01)


def test_batch_kernel_matches_single_runs(vls1: Any) -> None:
    """A batch of flights through the one integrator is each flight alone, to the bit."""
    model = vls1.model
    factors = np.array([0.0, 1.0, vls1.steps.critical_wind_factor, 6.0])
    summary, _ = model.fly(factors, np.full(factors.size, model.beta_max),
                           np.full(factors.size, math.inf))
    for factor, row in zip(factors, summary, strict=True):
        run = model.run(float(factor))
        assert row[li.S_STATUS] == run.status
        assert row[li.S_MAX_BETA] / (math.pi / 180) == run.max_beta_deg
        assert row[li.S_MAX_ERROR] / (math.pi / 180) == run.max_error_deg
    assert summary[-1, li.S_STATUS] == pl.STATUS_LOST_CONTROL
    assert summary[0, li.S_STATUS] == pl.STATUS_OK
