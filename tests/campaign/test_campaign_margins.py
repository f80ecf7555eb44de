"""Step 7's margins per campaign run (``reqtool campaign --margins``, issue 17 item 6): a
zero-spread campaign's margins are ``reqtool analyze``'s step 7, and a dispersed run's
margins are step 7 of an analysis file written with that run's own sampled inputs (the
loader's path, not the campaign's); the percentiles, P(criteria met) and the result names
verification links read."""

from __future__ import annotations

import copy
import json
import math
import re
from pathlib import Path
from typing import Any

import pytest

from reqtool.analyze import run_stability_only
from reqtool.campaign.chunks import sample_inputs
from reqtool.campaign.margins import MARGIN_METRICS, chunk_margins
from reqtool.campaign.runner import campaign_plan, run_campaign
from reqtool.verify.campaign_results import flatten
from tests.analyze import stability_vehicles as vehicles
from tests.analyze.helpers import write_variant

STEP7 = {"gain_margin_low_db": "min_gain_margin_low_db",
         "gain_margin_high_db": "min_gain_margin_high_db",
         "phase_margin_deg": "min_phase_margin_deg", "delay_margin_s": "min_delay_margin_s",
         "bending_gain_margin_db": "min_bending_gain_margin_db"}


def _step7(path: Path) -> dict[str, float]:
    result = run_stability_only(path)[1]
    points = [p for p in result.points if p.has_margins]
    return {"gain_margin_low_db": min(p.gain_margin_low_db or math.inf for p in points),
            "gain_margin_high_db": min(p.gain_margin_high_db or math.inf for p in points),
            "phase_margin_deg": min(p.phase_margin_deg or math.inf for p in points),
            "delay_margin_s": min(p.delay_margin_s or math.inf for p in points),
            "bending_gain_margin_db": min(m.gain_margin_db for p in points
                                          for m in p.bending)}


def _heavy(dispersions: dict[str, Any]) -> dict[str, Any]:
    data = vehicles.heavy_lifter()
    data["simulation"]["flexible_body"] = True
    data["dispersions"] = {"runs": 20, "seed": 5, **dispersions}
    return data


def test_a_zero_spread_campaign_has_step_7_s_margins(tmp_path: Path) -> None:
    path = write_variant(tmp_path, _heavy({"wind": {"factor": {"std": 0}}}), "zero.yaml")
    expected = _step7(path)
    summary = run_campaign(campaign_plan(path, margins=True), 6).summary()
    for name in MARGIN_METRICS:
        metric = summary["metrics"][name]
        assert metric["count"] == 6
        assert metric["min"] == pytest.approx(expected[name], rel=1e-9), name
        assert metric["max"] == metric["min"]
    met = summary["probabilities"]["margins_met"]
    assert met["count"] == 6 and met["probability"] == 1.0  # the heavy lifter meets them
    values = flatten(summary)
    assert values["campaign.p_margins_met_percent"] == 100.0
    assert values["campaign.min.phase_margin_deg"] == pytest.approx(
        expected["phase_margin_deg"], rel=1e-9)
    assert "campaign.p1_ci_low.gain_margin_high_db" in values


DISPERSED = {"vehicle": {"mu_alpha": {"std": "20 %"}, "mu_beta": {"std": "0.2 1/s^2"}},
             "controller": {"K_p": {"std": "10 %"}},
             "actuator": {"bandwidth": {"std": "10 %"}, "delay": {"std": "5 ms"}},
             "bending": [{"frequency": {"std": "3 %"}, "damping": {"std": "20 %"}}]}


def _scaled(value: str, factor: float = 1.0, offset: float = 0.0) -> str:
    number, unit = value.split(" ", 1)
    return f"{float(number) * factor + offset!r} {unit}"


def test_a_dispersed_run_s_margins_are_step_7_of_its_own_loop(tmp_path: Path) -> None:
    data = _heavy(DISPERSED)
    plan = campaign_plan(write_variant(tmp_path, data, "dispersed.yaml"), margins=True)
    checked = 0
    for index in range(4):
        inputs = sample_inputs(plan, index, index + 1)
        metrics, met = chunk_margins(plan.margins, plan.model.actuator,  # type: ignore[arg-type]
                                     inputs.columns, inputs.scales, inputs.offsets,
                                     inputs.omegas, inputs.zetas, inputs.delays,
                                     inputs.flexes, inputs.scales[:, 0] == inputs.scales[:, 0])
        shown = {k: float(v[0]) for k, v in inputs.shown.items()}
        own = copy.deepcopy(data)
        own.pop("dispersions")
        for row in own["vehicle"]["table"]:
            row["mu_alpha"] = _scaled(row["mu_alpha"], shown["vehicle.mu_alpha ×"])
            row["mu_beta"] = _scaled(row["mu_beta"], 1.0, shown["vehicle.mu_beta +"])
        for row in own["controller"]["gains"]:
            row["K_p"] = _scaled(row["K_p"], shown["controller.K_p ×"])
        own["actuator"]["bandwidth"] = f"{shown['actuator.bandwidth']!r} Hz"
        own["actuator"]["delay"] = f"{shown['actuator.delay']!r} s"
        own["bending"][0]["frequency"] = f"{shown['bending[0].frequency']!r} Hz"
        own["bending"][0]["damping"] = shown["bending[0].damping"]
        path = write_variant(tmp_path, own, f"run{index}.yaml")
        result = run_stability_only(path)[1]
        if not all(p.has_margins for p in result.points):
            assert all(math.isnan(v[0]) for v in metrics.values()) and not met[0]
            continue
        expected = _step7(path)
        for name in MARGIN_METRICS:
            assert metrics[name][0] == pytest.approx(expected[name], rel=1e-7), (index, name)
        assert bool(met[0]) == all(p.criteria_met for p in result.points)
        checked += 1
    assert checked >= 2


def test_the_cli_prints_the_margins_only_when_asked(tmp_path: Path, cli: Any) -> None:
    path = write_variant(tmp_path, _heavy({"vehicle": {"mu_alpha": {"std": "10 %"}}}),
                         "cli.yaml")
    status, out, err = cli("campaign", str(path), "--runs", "8", "--margins")
    assert status == 0, err
    assert "step 7 phase margin" in out
    assert "P(step 7's criteria met at every frozen time) = " in out
    # the worst cases name the runs with the least margins (JSON's, in the text too), so
    # that the one to re-run with analyze --case can be read off
    status, raw, err = cli("campaign", str(path), "--runs", "8", "--margins", "--format",
                           "json")
    assert status == 0, err
    worst = json.loads(raw)["metrics"]["phase_margin_deg"]["worst"][0]
    worst_line = out[out.index("worst cases"):]
    assert re.search(rf"step 7 phase margin: case {worst['case']} \(", worst_line), worst_line
    status, out, err = cli("campaign", str(path), "--runs", "8", "--format", "json")
    assert status == 0, err
    summary = json.loads(out)
    assert "phase_margin_deg" not in summary["metrics"]  # off unless --margins
    assert "margins_met" not in summary["probabilities"]


MARGIN_REQUIREMENT = """\
document: campaign margins
source: test
requirements:
  - id: CM-1
    title: Phase margin of the dispersed flight-control loop
    kind: stability_margin
    gain_margin: 1 dB
    phase_margin: {phase}
    verified_by:
      - method: analysis
        artifact: analyses/heavy.yaml
        result: campaign.min.phase_margin_deg
      - method: analysis
        artifact: analyses/heavy.yaml
        result: campaign.min.gain_margin_high_db
"""


@pytest.mark.parametrize(("phase", "verdict"), [("20 deg", "verified"), ("80 deg", "failed")])
def test_verify_runs_the_campaign_with_margins_for_a_margin_link(
        tmp_path: Path, cli: Any, monkeypatch: pytest.MonkeyPatch, phase: str,
        verdict: str) -> None:
    data = _heavy({"vehicle": {"mu_alpha": {"std": "10 %"}}})
    data["dispersions"]["runs"] = 6
    (tmp_path / "analyses").mkdir()
    path = write_variant(tmp_path / "analyses", data, "heavy.yaml")
    (tmp_path / "requirements").mkdir()
    (tmp_path / "requirements" / "cm.yaml").write_text(
        MARGIN_REQUIREMENT.format(phase=phase), encoding="utf-8")
    (tmp_path / "reqtool.toml").write_text("required = []\n", encoding="utf-8")
    monkeypatch.chdir(tmp_path)
    _, out, err = cli("verify", "--no-plots", "--format", "json")
    assert "Traceback" not in err, err
    found = next(r for r in json.loads(out)["requirements"] if r["id"] == "CM-1")
    assert found["verdict"] == verdict, found
    least = run_campaign(campaign_plan(path, margins=True)).summary()["metrics"][
        "phase_margin_deg"]["min"]
    assert f"campaign.min.phase_margin_deg = {least:.3g}" in json.dumps(found)


def test_the_criteria_each_run_fails_are_those_its_margins_miss(cli: Any) -> None:
    """Per run with margins, the criteria it fails (``failing``) are exactly those whose
    least margin over the frozen times is below the file's bound (VLS-1: no mode is
    phase-stabilised, so every gain and phase crossover is judged as the metrics take
    them), and a run meets the criteria exactly when it fails none; the text and JSON
    count them, so that P(criteria met) = 0 % says why (VLS-1's phase margin < 30°)."""
    import numpy as np

    from reqtool.campaign.margins import FAILING
    from tests.conftest import ROOT

    analysis = ROOT / "analyses" / "vls1.yaml"
    plan = campaign_plan(analysis, margins=True)
    assert plan.margins is not None
    criteria = plan.margins.criteria
    inputs = sample_inputs(plan, 0, 12)
    failing: dict[str, Any] = {}
    metrics, met = chunk_margins(plan.margins, plan.model.actuator, inputs.columns,
                                 inputs.scales, inputs.offsets, inputs.omegas, inputs.zetas,
                                 inputs.delays, inputs.flexes, np.ones(12, dtype=np.bool_),
                                 failing)
    with_margins = np.isfinite(metrics["phase_margin_deg"])
    assert with_margins.sum() >= 10
    expected = {
        "phase_margin": metrics["phase_margin_deg"] < criteria.phase_margin.value,
        "gain_margin_low": metrics["gain_margin_low_db"] < criteria.gain_margin.value,
        "gain_margin_high": metrics["gain_margin_high_db"] < criteria.gain_margin.value,
        "bending": metrics["bending_gain_margin_db"] < criteria.bending_gain_margin.value}
    for key, values in expected.items():
        assert np.array_equal(failing[FAILING[key]][with_margins], values[with_margins]), key
    assert failing[FAILING["phase_margin"]][with_margins].all()  # VLS-1: < 30° somewhere
    any_failing = np.any([failing[name] for name in FAILING.values()], axis=0)
    assert np.array_equal(met[with_margins], ~any_failing[with_margins])
    status, out, err = cli("campaign", str(analysis), "--runs", "12", "--margins", "--format",
                           "json")
    assert status == 0, err
    counted = json.loads(out)["probabilities"]["margins_met"]["failing"]
    assert counted["phase_margin"] == int(failing[FAILING["phase_margin"]].sum())
    status, out, err = cli("campaign", str(analysis), "--runs", "12", "--margins")
    assert status == 0, err
    assert re.search(r"not met by runs with margins .*phase margin ≥ 30°: "
                     rf"{counted['phase_margin']} runs", out), out
