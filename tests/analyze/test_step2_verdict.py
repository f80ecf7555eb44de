"""Step 2's "control holds" is judged as loss of control is defined (issue 9): |θ - θ_ref|
above the stated limit, flown WITH the saturation β_max and the rate limit when one is given,
the flight the campaign flies. The max |β| of step 2 stays the demand flown without
saturation (the paper's step 2, §4.2, before §4.3 introduces β_max).

Reviewer's case: VLS-1 at wind factor 5 (above the loss factor ≈4.69) used to print
"3.5° (control holds, max attitude error 1.76°)", the error of the unsaturated flight.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from reqtool.analyze import load_analysis, run_analysis
from reqtool.analyze.outputs import result_json, steps_table
from reqtool.campaign import kernel as ck
from reqtool.campaign.runner import campaign_plan, evaluate_samples
from reqtool.physics import pitch_loop as pl
from tests.analyze.helpers import vls1_data, write_variant

ZERO_SPREAD = {"runs": 2, "seed": 1, "vehicle": {"mu_alpha": {"std": "0 %"}}}
ACTUATORS: dict[str, dict[str, Any]] = {
    "ideal": {"model": "ideal"},
    "first order 2 Hz": {"model": "first_order", "bandwidth": "2 Hz"},
    "second order 5 Hz": {"model": "second_order", "bandwidth": "5 Hz", "damping": 0.7,
                          "delay": "0.02 s"},
    "ideal, rate limit 1.5 deg/s": {"model": "ideal", "rate_limit": "1.5 deg/s"},
}


def _variant(tmp_path: Path, factor: float, actuator: dict[str, Any],
             name: str = "variant.yaml") -> Path:
    data = vls1_data()
    data["actuator"] = {"beta_max": "3 deg", **actuator}
    data["wind"]["factor"] = factor
    data["dispersions"] = ZERO_SPREAD
    data.pop("stability", None)  # step 7 is not what is tested here
    return write_variant(tmp_path, data, name)


def _step2_lines(table: str) -> list[str]:
    return [line for line in table.splitlines() if line.startswith("  2 ")]


def test_above_the_loss_factor_step_2_says_control_is_lost(tmp_path: Path) -> None:
    """Ideal actuator, wind × 5: the saturated flight leaves the reference (as step 4 and
    the campaign say); the unsaturated one would not, and it no longer decides."""
    path = _variant(tmp_path, 5.0, ACTUATORS["ideal"])
    result = run_analysis(path)
    s = result.steps
    assert s.loss_of_control_wind_factor is not None and s.loss_of_control_wind_factor < 5.0
    limit = math.degrees(result.model.error_limit)
    assert s.attitude_error_limit_deg == pytest.approx(5.0, rel=1e-12)
    assert not s.wind_control_holds
    assert s.wind_max_attitude_error_deg > limit
    saturated = result.model.run(5.0, rate_limited=True)
    assert saturated.lost_control
    assert s.wind_max_attitude_error_deg == saturated.max_error_deg
    assert s.wind_loss_of_control_time_s == saturated.end_time
    # the unsaturated flight holds with a much smaller error: the old, wrong verdict
    free = result.model.run(5.0, saturate=False, rate_limited=True)
    assert not free.lost_control and free.max_error_deg < 0.5 * limit
    # step 2's max |β| is still the demand flown without saturation: above β_max
    assert s.wind_max_deflection_deg == free.max_beta_deg > s.beta_max_deg
    assert s.wind_saturated_max_deflection_deg == pytest.approx(s.beta_max_deg, rel=1e-9)
    demand, verdict = _step2_lines(steps_table(result))
    assert "no saturation" in demand and demand.rstrip().endswith("3.5°")
    assert "flown with saturation ±3°" in verdict and "rate limit" not in verdict
    assert "CONTROL LOST at t = " in verdict and "limit 5°" in verdict
    assert "control holds" not in verdict
    data = result_json(result, [])
    assert data["steps"]["wind_control_holds"] is False
    assert data["steps"]["wind_max_attitude_error_deg"] == saturated.max_error_deg
    # the recorded "wind" run is the unsaturated demand, and its JSON entry says so
    assert data["runs"]["wind"]["saturation_deg"] is None
    assert data["runs"]["wind"]["status"] == "ok"
    assert data["runs"]["loss"]["saturation_deg"] == pytest.approx(3.0, rel=1e-12)
    assert data["runs"]["loss"]["status"] == "lost_control"


def test_below_the_loss_factor_control_holds_with_the_saturated_error(tmp_path: Path) -> None:
    result = run_analysis(_variant(tmp_path, 4.5, ACTUATORS["ideal"]))
    s = result.steps
    assert s.wind_control_holds and s.wind_loss_of_control_time_s is None
    saturated = result.model.run(4.5, rate_limited=True)
    free = result.model.run(4.5, saturate=False, rate_limited=True)
    # 4.5 is above the critical factor: the saturation acts, so the two errors differ
    assert free.max_beta_deg > s.beta_max_deg
    assert s.wind_max_attitude_error_deg == saturated.max_error_deg != free.max_error_deg
    verdict = _step2_lines(steps_table(result))[1]
    assert "control holds (max attitude error " in verdict and "limit 5°" in verdict


def test_rate_limit_loses_control_at_factor_3_5(tmp_path: Path) -> None:
    """A 1.5 °/s limit loses control near factor 3.1: at 3.5 step 2 says lost, and says
    that the flight had the rate limit; without the limit the same wind holds."""
    limited = run_analysis(_variant(tmp_path, 3.5, ACTUATORS["ideal, rate limit 1.5 deg/s"]))
    s = limited.steps
    assert s.loss_of_control_wind_factor is not None and s.loss_of_control_wind_factor < 3.5
    assert not s.wind_control_holds
    assert s.wind_max_attitude_error_deg > s.attitude_error_limit_deg
    assert s.wind_max_attitude_error_deg == limited.model.run(
        3.5, rate_limited=True).max_error_deg
    verdict = _step2_lines(steps_table(limited))[1]
    assert "flown with saturation ±3° and rate limit 1.5 °/s" in verdict
    assert "CONTROL LOST" in verdict
    free = run_analysis(_variant(tmp_path, 3.5, ACTUATORS["ideal"], "free.yaml")).steps
    assert free.wind_control_holds
    assert free.wind_max_attitude_error_deg < free.attitude_error_limit_deg


@pytest.mark.parametrize("factor", [3.5, 5.0])
@pytest.mark.parametrize("name", list(ACTUATORS))
def test_step_2_agrees_with_a_zero_dispersion_campaign(tmp_path: Path, name: str,
                                                       factor: float) -> None:
    """Step 2's verdict and max attitude error are the campaign's (the same flight, an
    independent code path: the campaign's batch kernel), and agree with step 4's factor."""
    path = _variant(tmp_path, factor, ACTUATORS[name])
    s = run_analysis(path).steps
    results, _ = evaluate_samples(campaign_plan(path), 0, 2)
    assert np.all(results[:, ck.R_STATUS] == results[0, ck.R_STATUS])  # zero spread
    campaign_lost = bool(results[0, ck.R_STATUS] == pl.STATUS_LOST_CONTROL)
    assert s.wind_control_holds is not campaign_lost
    assert s.wind_max_attitude_error_deg == pytest.approx(
        math.degrees(results[0, ck.R_FLOWN_ERROR]), rel=1e-9)
    assert s.loss_of_control_wind_factor is not None
    assert s.wind_control_holds is (factor < s.loss_of_control_wind_factor)


def test_both_verdicts_occur_in_the_agreement_cases(tmp_path: Path) -> None:
    """The agreement test above is not vacuous: at 3.5 the unlimited actuators hold and the
    rate-limited one does not; at 5 every actuator loses control."""
    verdicts = {}
    for name in ("first order 2 Hz", "ideal, rate limit 1.5 deg/s"):
        for factor in (3.5, 5.0):
            model = load_analysis(_variant(tmp_path, factor, ACTUATORS[name])).model
            verdicts[name, factor] = model.run(factor, rate_limited=True).lost_control
    assert verdicts == {("first order 2 Hz", 3.5): False, ("first order 2 Hz", 5.0): True,
                        ("ideal, rate limit 1.5 deg/s", 3.5): True,
                        ("ideal, rate limit 1.5 deg/s", 5.0): True}
