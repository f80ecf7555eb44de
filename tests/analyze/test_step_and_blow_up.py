"""No numerical garbage: a step too coarse is refused up front; a run that still blows up is
counted and contributes no value to any campaign metric."""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

import numpy as np

from reqtool.analyze import run_analysis
from reqtool.campaign.output import json_text
from reqtool.campaign.runner import campaign_plan, run_campaign
from tests.analyze.helpers import vls1_data, write_variant

FAST = {"model": "second_order", "beta_max": "3 deg", "bandwidth": "50 Hz", "damping": 0.7}


def test_a_step_too_coarse_for_the_actuator_is_refused(cli: Any, tmp_path: Path) -> None:
    data = vls1_data()
    data["actuator"] = FAST
    path = write_variant(tmp_path, data)
    status, out, err = cli("analyze", str(path), "--out", str(tmp_path / "out"))
    assert status == 2, out
    assert "Traceback" not in err
    message = err.strip().splitlines()[-1]
    assert "simulation.step: 0.01 s is too coarse" in message and "actuator mode" in message
    largest = float(re.search(r"largest step that works is ([0-9.e-]+) s", message)[1])
    assert 0.005 < largest < 0.01  # |λ| = 2π·50 rad/s, RK4's region ends near |z| ≈ 2.6
    data["simulation"]["step"] = f"{largest} s"
    steps = run_analysis(write_variant(tmp_path, data)).steps  # it works at that step
    assert steps.critical_wind_factor is not None and 3.5 < steps.critical_wind_factor < 5


def test_blown_up_runs_are_counted_and_excluded(tmp_path: Path) -> None:
    """A dispersed bandwidth takes some samples beyond the 10 ms step's stability: they are
    counted in counters.blew_up and no metric holds a value of theirs."""
    data = vls1_data()
    data["actuator"] = {**FAST, "bandwidth": "30 Hz"}
    data["dispersions"] = {"seed": 5, "actuator": {
        "bandwidth": {"distribution": "uniform", "half_width": "80 %"}}}
    plan = campaign_plan(write_variant(tmp_path, data))
    summary = json.loads(json_text(run_campaign(plan, 40, 20), include_timing=False))
    blew = summary["counters"]["blew_up"]
    assert 0 < blew < 40
    metrics = summary["metrics"]
    assert metrics["critical_wind_factor"]["max"] < 6
    assert metrics["critical_wind_factor"]["min"] > 3
    assert metrics["required_slew_rate_deg_s"]["max"] < 10
    assert metrics["max_deflection_deg"]["max"] < 3
    for metric in metrics.values():
        assert np.isfinite(metric["max"])
