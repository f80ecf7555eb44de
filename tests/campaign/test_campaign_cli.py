"""``reqtool campaign`` and ``reqtool analyze --case`` on the command line."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from tests.campaign.helpers import campaign_file


def test_text_and_json(cli: Any, tmp_path: Path) -> None:
    path = campaign_file(tmp_path)
    status, out, err = cli("campaign", str(path), "--runs", "60", "--seed", "1")
    assert status == 0, err
    assert "campaign: 60 runs, seed 1 (complete)" in out
    assert "required slew rate ω_SR" in out and "p99.7" in out and "P(loss of control)" in out
    status, out, _ = cli("campaign", str(path), "--runs", "60", "--seed", "1", "--format",
                         "json", "--chunk", "25")
    data = json.loads(out)
    assert status == 0 and data["runs_done"] == 60 and data["complete"]
    assert set(data["metrics"]["required_slew_rate_deg_s"]["percentiles"]) >= {
        "p50", "p90", "p99", "p99_7"}
    worst = data["metrics"]["critical_wind_factor"]["worst"][0]
    status, out, _ = cli("analyze", str(path), "--case", str(worst["case"]), "--seed", "1",
                         "--format", "json", "--no-plots", "--out", str(tmp_path / "o"))
    case = json.loads(out)
    assert status == 0 and case["case"]["inputs"] == worst["inputs"]
    assert worst["value"] <= case["steps"]["critical_wind_factor"] <= worst["value"] + 0.0101


def test_defaults_come_from_the_file(cli: Any, tmp_path: Path) -> None:
    path = campaign_file(tmp_path, {"runs": 12, "seed": 5, "wind": {"factor": {"std": 0.1}}})
    status, out, _ = cli("campaign", str(path), "--format", "json")
    data = json.loads(out)
    assert status == 0 and data["runs_done"] == 12 and data["seed"] == 5


@pytest.mark.parametrize("flags", [("--runs", "0"), ("--chunk", "0"), ("--seed", "-1")])
def test_bad_usage(cli: Any, tmp_path: Path, flags: tuple[str, str]) -> None:
    status, _, err = cli("campaign", str(campaign_file(tmp_path)), *flags)
    assert status == 2 and err.startswith("reqtool: --")


def test_ctrl_c_keeps_the_partial_statistics(cli: Any, tmp_path: Path,
                                             monkeypatch: pytest.MonkeyPatch) -> None:
    from reqtool.campaign import runner as campaign

    real = campaign.evaluate_chunk

    def interrupted(plan: Any, index: int, start: int, stop: int) -> Any:
        if index == 2:
            raise KeyboardInterrupt
        return real(plan, index, start, stop)

    monkeypatch.setattr(campaign, "evaluate_chunk", interrupted)
    status, out, err = cli("campaign", str(campaign_file(tmp_path)), "--runs", "100",
                           "--chunk", "20", "--format", "json")
    assert status == 130
    data = json.loads(out)
    assert data["runs_done"] == 40 and not data["complete"]
    assert data["metrics"]["max_deflection_deg"]["count"] == 40
    assert "cover 40 of 100 runs" in err
