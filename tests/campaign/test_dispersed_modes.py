"""Dispersed bending modes and command filters, and draws outside a physical range (issue 17
item 6): the modes' and filters' parameters are dispersed per run and flown by the kernel
(each run's own loop, checked against a direct flight and eigenvalues of that run's
model); a draw outside an input's physical range is redrawn, never clipped (the truncated
distribution, checked against scipy's truncated normal), counted per input and stated."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from scipy.stats import kstest, truncnorm

from reqtool.campaign import kernel as ck
from reqtool.campaign.chunks import sample_inputs
from reqtool.campaign.runner import campaign_plan, case_model, evaluate_samples
from reqtool.campaign.sampling import sample_deltas
from reqtool.physics import pitch_loop as pl
from tests.analyze.helpers import vls1_data, write_variant

DEG = math.pi / 180
LOCATION = re.compile(r"^(?P<file>[^:]+):(?P<line>\d+):(?P<col>\d+): (?P<message>.+)$")


def _file(tmp_path: Path, dispersions: dict[str, Any], flexible: bool = True,
          delay: str | None = "10 ms", name: str = "modes.yaml") -> Path:
    data = vls1_data()
    data["simulation"]["flexible_body"] = flexible
    if delay is not None:
        data["actuator"]["delay"] = delay
    data["dispersions"] = {"runs": 50, "seed": 3, **dispersions}
    return write_variant(tmp_path, data, name)


MODES = {"bending": [{"frequency": {"std": "3 %"},
                      "damping": {"distribution": "uniform", "half_width": "40 %"}},
                     {"nozzle_gain": {"std": "10 %"}}],
         "controller": {"filters": [{"notch": {"width": {"std": "10 %"},
                                               "depth": {"std": "2 dB"}}}]},
         "wind": {"factor": {"std": 0.3}}}


def test_each_run_flies_its_own_modes_and_filters(tmp_path: Path) -> None:
    """A run's flex carries its sampled mode frequency, damping, modal gain and notch; the
    campaign kernel's results equal direct flights of that run's own model."""
    plan = campaign_plan(_file(tmp_path, MODES))
    inputs = sample_inputs(plan, 0, 6)
    assert inputs.flexes is not None and inputs.flexes.shape[0] == 6
    mode_0 = pl.FLEX_HEADER
    mode_1 = pl.FLEX_HEADER + pl.MODE_FIELDS
    hz = inputs.shown["bending[0].frequency"]
    assert np.allclose(inputs.flexes[:, mode_0 + pl.MODE_OMEGA], 2 * math.pi * hz)
    assert np.allclose(inputs.flexes[:, mode_0 + pl.MODE_ZETA],
                       inputs.shown["bending[0].damping"])
    assert np.allclose(inputs.flexes[:, mode_1 + pl.MODE_GAIN],
                       inputs.shown["bending[1].nozzle_gain"])
    assert np.ptp(hz) > 0.01 and np.all(np.abs(inputs.shown["bending[0].damping"] / 0.005 - 1)
                                        <= 0.4 + 1e-12)
    results, _ = evaluate_samples(plan, 0, 6)
    spread = set()
    for i in range(6):
        model, factor, shown = case_model(plan, i)
        assert np.array_equal(model.flex, inputs.flexes[i])
        assert shown["controller.filters[0].notch.depth"] == pytest.approx(
            inputs.shown["controller.filters[0].notch.depth"][i])
        if results[i, ck.R_STATUS] == ck.RUN_UNSTABLE:
            continue
        free = model.run(factor, saturate=False)
        assert results[i, ck.R_MAX_BETA] / DEG == pytest.approx(free.max_beta_deg, rel=1e-9)
        spread.add(round(free.max_beta_deg, 9))
    assert len(spread) > 1


def test_a_dispersed_notch_changes_the_run_s_stability(tmp_path: Path) -> None:
    """Moving the 3 Hz mode by σ 5 % off its notch destabilises some runs (the physics of
    the mode uncertainty): the kernel's per-run window check calls them unstable, and the
    eigenvalues of each run's own loop (numpy, from ``pitch_loop``) agree run by run."""
    plan = campaign_plan(_file(tmp_path, {"bending": [{"frequency": {"std": "5 %"}}]},
                               delay=None))
    results, _ = evaluate_samples(plan, 0, 40)
    unstable = results[:, ck.R_STATUS] == ck.RUN_UNSTABLE
    assert 0 < unstable.sum() < 40
    model = plan.model
    rows = model.grid[plan.screen_rows]
    for i in range(40):
        flex = case_model(plan, i)[0].flex
        worst = max(float(np.linalg.eigvals(pl.closed_loop_matrix(
            row, model.actuator, model.omega, model.zeta, flex)).real.max()) for row in rows)
        assert (worst > 1e-6) == bool(unstable[i]), (i, worst)


def test_draws_outside_the_range_are_redrawn_from_the_truncated_distribution(
        tmp_path: Path, cli: Any) -> None:
    """A 10 ms delay with σ 7.5 ms: ≈ 9 % of first draws are negative (the issue's case,
    which used to become 0 s). Every sampled delay is positive, their distribution is the
    normal truncated at 0 (Kolmogorov-Smirnov against scipy's truncnorm), the count of
    redraws is stated and equals the first draws below zero plus those of the redraws."""
    path = _file(tmp_path, {"actuator": {"delay": {"std": "7.5 ms"}}}, flexible=False)
    plan = campaign_plan(path)
    inputs = sample_inputs(plan, 0, 4000)
    delays = inputs.delays
    assert delays.min() > 0.0
    a = (0.0 - 0.010) / 0.0075
    assert kstest(delays, truncnorm(a, math.inf, loc=0.010, scale=0.0075).cdf).pvalue > 1e-3
    first = 0.010 + sample_deltas(list(plan.parameters), plan.factor, plan.seed, 0, 4000)[:, 0]
    below = int(np.sum(first < 0))
    assert 0.07 * 4000 < below < 0.11 * 4000
    assert below <= inputs.redraws["actuator.delay"] <= below * 1.2
    # the runs drawn inside at first are kept as they were: only the others are redrawn
    assert np.array_equal(delays[first >= 0], first[first >= 0])
    # counter-based: a run's delay does not depend on the chunk that draws it
    assert np.array_equal(sample_inputs(plan, 1000, 1100).delays, delays[1000:1100])
    status, out, err = cli("campaign", str(path), "--runs", "40", "--format", "json")
    assert status == 0, err
    summary = json.loads(out)
    count = summary["redraws"]["actuator.delay"]
    status, text, _ = cli("campaign", str(path), "--runs", "40")
    assert f"actuator.delay ≥ 0 s: {count} redrawn" in text
    assert "never clipped" in text


@pytest.mark.parametrize(("dispersions", "expected"), [
    ({"bending": [{"damping": {"distribution": "uniform", "half_width": 1.2}}]},
     "bending[0].damping.half_width: this spread puts bending[0].damping outside its "
     "physical range (in (0, 1)) in 58.3 % of runs"),
    ({"bending": [{}, {}, {"frequency": {"std": "1 %"}}]},
     "bending[2]: the file has 2 bending modes"),
    ({"controller": {"filters": [{"lowpass": {"frequency": {"std": "1 %"}}}]}},
     "controller.filters[0].lowpass: controller.filters[0] is no lowpass"),
    ({"controller": {"filters": [{}, {}, {"notch": {"depth": {"std": "1 dB"}}}]}},
     "controller.filters[2]: the file has 2 command filters"),
    ({"bending": [{"frequency": {"std": "1"}}]}, "bending[0].frequency.std"),
])
def test_a_bad_mode_or_filter_dispersion_is_a_located_error(
        tmp_path: Path, cli: Any, dispersions: dict[str, Any], expected: str) -> None:
    path = _file(tmp_path, dispersions)
    status, _, err = cli("campaign", str(path), "--runs", "5")
    assert status == 2 and "Traceback" not in err, err
    match = LOCATION.match(err.strip())
    assert match is not None, err
    assert f"dispersions.{expected}" in match["message"], match["message"]


def test_a_mode_dispersion_of_the_rigid_flight_is_refused_without_margins(
        tmp_path: Path, cli: Any) -> None:
    """Rigid flights (flexible_body: false) and no step-7 margins: a dispersed mode would
    change nothing; refused, located, with what would use it."""
    path = _file(tmp_path, {"bending": [{"frequency": {"std": "2 %"}}]}, flexible=False)
    status, _, err = cli("campaign", str(path), "--runs", "5")
    assert status == 2 and "Traceback" not in err, err
    match = LOCATION.match(err.strip())
    assert match is not None, err
    message = match["message"]
    assert message.startswith("dispersions.bending[0].frequency: "), message
    assert "flexible_body: false" in message and "--margins" in message, message


def test_with_margins_a_rigid_flight_s_dispersed_modes_reach_step_7_only(
        tmp_path: Path, cli: Any) -> None:
    """With --margins, a mode dispersed on rigid flights is step 7's (which always has the
    modes and filters): each run's margins are those of its own loop with its own mode
    (``analyze --case``), while its flights stay the file's rigid loop, bit for bit those
    of the same campaign with a 0 % spread. Before, the campaign refused the file."""
    from reqtool.campaign.margins import chunk_margins
    from reqtool.campaign.runner import run_case

    wind = {"wind": {"factor": {"std": 0.3}}}
    # the second mode (8 Hz, its notch 2.5 Hz wide): the first's notch is not robust to a
    # few % (step 7's mode_uncertainty shows it), most such runs would have no margins
    spread = _file(tmp_path, {"bending": [{}, {"frequency": {"std": "3 %"}}], **wind},
                   flexible=False, delay=None, name="spread.yaml")
    still = _file(tmp_path, {"bending": [{}, {"frequency": {"std": "0 %"}}], **wind},
                  flexible=False, delay=None, name="still.yaml")
    plan = campaign_plan(spread, margins=True)
    assert not plan.flies_flex and int(plan.model.flex[pl.FLEX_MODES]) == 0
    results, inputs = evaluate_samples(plan, 0, 8)
    assert np.array_equal(results, evaluate_samples(campaign_plan(still, margins=True), 0, 8)[0],
                          equal_nan=True)
    assert inputs.flexes is not None and np.ptp(inputs.shown["bending[1].frequency"]) > 0.2
    metrics, _ = chunk_margins(plan.margins, plan.model.actuator,  # type: ignore[arg-type]
                               inputs.columns, inputs.scales, inputs.offsets, inputs.omegas,
                               inputs.zetas, inputs.delays, inputs.flexes,
                               np.ones(8, dtype=np.bool_))
    bending = metrics["bending_gain_margin_db"]
    assert np.isfinite(bending).sum() >= 6, bending
    assert np.ptp(bending[np.isfinite(bending)]) > 0.1, bending  # dB: each run its own mode
    for index in np.flatnonzero(np.isfinite(bending))[:2]:
        step7 = run_case(spread, int(index))[0].stability
        assert step7 is not None
        assert step7.min_bending_gain_margin_db == pytest.approx(bending[index], rel=1e-12)
    status, out, err = cli("campaign", str(spread), "--runs", "20", "--margins")
    assert status == 0, err
    assert "bending" in out and "step 7" in out, out


def test_a_case_of_rigid_flights_without_step_7_says_what_would_judge_its_modes(
        tmp_path: Path, cli: Any) -> None:
    """``analyze --case`` of such a file without a 'stability:' section: nothing would judge
    the run's modes; the located refusal says to add one (``analyze`` has no --margins)."""
    data = vls1_data()
    data.pop("stability")
    data["dispersions"] = {"runs": 50, "seed": 3,
                           "bending": [{"frequency": {"std": "2 %"}}]}
    path = write_variant(tmp_path, data, "nostep7.yaml")
    status, _, err = cli("analyze", str(path), "--case", "1", "--no-plots",
                         "--out", str(tmp_path / "o"))
    assert status == 2 and "Traceback" not in err, err
    match = LOCATION.match(err.strip())
    assert match is not None, err
    assert "add a 'stability:' section" in match["message"], match["message"]
    assert "--margins" not in match["message"]
