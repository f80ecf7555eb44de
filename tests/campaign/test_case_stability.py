"""``reqtool analyze --case N`` runs step 7 on run N's own loop: the loop the campaign's
``--margins`` judges for that run (its dispersed tables, modes, filters and actuator)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from reqtool.analyze import run_analysis
from reqtool.campaign.margins import chunk_margins
from reqtool.campaign.runner import campaign_plan, run_case, sample_inputs
from tests.conftest import ROOT

ANALYSIS = ROOT / "analyses" / "vls1.yaml"


def _campaign_margins(plan: Any, index: int) -> tuple[dict[str, float], bool]:
    inputs = sample_inputs(plan, index, index + 1)
    metrics, met = chunk_margins(plan.margins, plan.model.actuator, inputs.columns,
                                 inputs.scales, inputs.offsets, inputs.omegas, inputs.zetas,
                                 inputs.delays, inputs.flexes, np.ones(1, dtype=np.bool_))
    return {name: float(values[0]) for name, values in metrics.items()}, bool(met[0])


@pytest.mark.parametrize("index", [3, 41])
def test_the_case_s_step_7_is_the_run_the_campaign_judges(index: int) -> None:
    plan = campaign_plan(ANALYSIS, margins=True)
    result, shown = run_case(ANALYSIS, index)
    step7 = result.stability
    assert step7 is not None and shown
    campaign, met = _campaign_margins(plan, index)
    assert step7.min_gain_margin_db == pytest.approx(
        min(campaign["gain_margin_low_db"], campaign["gain_margin_high_db"]), rel=1e-12)
    assert step7.min_phase_margin_deg == pytest.approx(campaign["phase_margin_deg"], rel=1e-12)
    assert step7.min_delay_margin_s == pytest.approx(campaign["delay_margin_s"], rel=1e-12)
    assert step7.min_bending_gain_margin_db == pytest.approx(
        campaign["bending_gain_margin_db"], rel=1e-12)
    assert met == all(p.criteria_met for p in step7.points)


def test_the_case_s_step_7_is_not_the_nominal_one(cli: Any, tmp_path: Path) -> None:
    """The dispersed run's margins differ from the file's; the text prints step 7."""
    nominal = run_analysis(ANALYSIS).stability
    result, _ = run_case(ANALYSIS, 3)
    assert nominal is not None and result.stability is not None
    assert not math.isclose(result.stability.min_phase_margin_deg or 0.0,
                            nominal.min_phase_margin_deg or 0.0, rel_tol=1e-6)
    status, out, err = cli("analyze", str(ANALYSIS), "--case", "3", "--out", str(tmp_path))
    assert status == 0, err
    assert "stability margins, loop broken at the nozzle command" in out
    assert f"minimum margins: gain {result.stability.min_gain_margin_db:.3g} dB" in out
