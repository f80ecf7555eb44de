"""Every bad ``dispersions:`` input gives one line `file:line:col: message`, exit 2."""

from __future__ import annotations

import copy
import math
import re
from pathlib import Path
from typing import Any

import pytest

from tests.campaign.helpers import DISPERSIONS, campaign_file

LOCATION = re.compile(r"^(?P<file>[^:]+):(?P<line>\d+):(?P<col>\d+): (?P<message>.+)$")


def _error(cli: Any, path: Path, command: str = "campaign") -> tuple[str, str]:
    status, out, err = cli(command, str(path), "--runs", "10")
    assert status == 2, (out, err)
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err, err
    match = LOCATION.match(lines[0])
    assert match is not None, lines[0]
    assert match["file"] == str(path)
    text = path.read_text(encoding="utf-8").splitlines()[int(match["line"]) - 1]
    return match["message"], text


def _with(**section: Any) -> dict[str, Any]:
    data = copy.deepcopy(DISPERSIONS)
    data.pop("correlation")
    data.update(section)
    return data


def test_a_dispersion_on_a_field_that_does_not_exist(cli: Any, tmp_path: Path) -> None:
    path = campaign_file(tmp_path, _with(vehicle={"mu_alfa": {"std": "10 %"}}))
    message, line = _error(cli, path)
    assert "unknown field 'dispersions.vehicle.mu_alfa'" in message
    assert "did you mean 'mu_alpha'" in message
    assert "mu_alfa" in line


def test_a_negative_standard_deviation(cli: Any, tmp_path: Path) -> None:
    path = campaign_file(tmp_path, _with(vehicle={"mu_alpha": {"std": "-10 %"}}))
    message, line = _error(cli, path)
    assert message.startswith("dispersions.vehicle.mu_alpha.std: negative standard deviation")
    assert "-10 %" in line


def test_a_negative_absolute_half_width(cli: Any, tmp_path: Path) -> None:
    path = campaign_file(tmp_path, _with(
        actuator={"beta_max": {"distribution": "uniform", "half_width": "-0.1 deg"}}))
    message, _ = _error(cli, path)
    assert "actuator.beta_max.half_width: negative half width" in message


@pytest.mark.parametrize(("spread", "share"), [
    ({"std": "200 %"}, 0.309),
    ({"distribution": "uniform", "half_width": "4 deg"}, 0.125),  # beta_max 3 deg
])
def test_a_spread_reaching_below_zero_is_redrawn_and_said(cli: Any, tmp_path: Path,
                                                          spread: dict[str, str],
                                                          share: float) -> None:
    """β_max with a spread that puts 30.9 % (12.5 %) of first draws at or below zero: those
    are redrawn, never clipped (issue 17), and the text states how many; every run flies a
    positive β_max."""
    from reqtool.campaign.chunks import sample_inputs
    from reqtool.campaign.runner import campaign_plan

    path = campaign_file(tmp_path, _with(actuator={"beta_max": spread}))
    status, out, err = cli("campaign", str(path), "--runs", "40")
    assert status == 0, err
    count = int(re.search(r"actuator\.beta_max > 0 deg: (\d+) redrawn", out)[1])  # type: ignore[index]
    assert count >= 1
    inputs = sample_inputs(campaign_plan(path), 0, 2000)
    assert inputs.beta_maxes.min() > 0
    assert inputs.redraws["actuator.beta_max"] / 2000 == pytest.approx(share / (1 - share),
                                                                      rel=0.2)


@pytest.mark.parametrize(("name", "spread", "share"), [
    ("mu_alpha", {"std": "60 %"}, 0.5 * math.erfc(1 / 0.6 / math.sqrt(2))),  # Φ(-1/0.6)
    ("Z_alpha", {"distribution": "uniform", "half_width": "150 %"}, 1 / 6),
])
def test_a_table_factor_at_or_below_zero_is_redrawn_and_said(
        cli: Any, tmp_path: Path, name: str, spread: dict[str, str], share: float) -> None:
    """A relative spread of a vehicle coefficient flies the table times 1 + δ; a draw with
    1 + δ <= 0 would flip the coefficient's sign (an aerodynamically stable vehicle): it is
    redrawn, never flown, and the text states how many (issue 17: never silent)."""
    from reqtool.campaign.chunks import sample_inputs
    from reqtool.campaign.runner import campaign_plan

    path = campaign_file(tmp_path, _with(vehicle={name: spread}))
    status, out, err = cli("campaign", str(path), "--runs", "40")
    assert status == 0, err
    assert re.search(rf"vehicle\.{name} factor 1 \+ δ > 0: \d+ redrawn", out), out
    inputs = sample_inputs(campaign_plan(path), 0, 2000)
    factors = inputs.shown[f"vehicle.{name} ×"]
    assert factors.min() > 0
    assert inputs.redraws[f"vehicle.{name}"] / 2000 == pytest.approx(share / (1 - share),
                                                                    rel=0.25)


@pytest.mark.parametrize(("name", "spread", "least", "share"), [
    # VLS-1's least flown μ_β is 7.1 1/s² (t = 10 s, the window's start): Φ(-7.1/5)
    ("mu_beta", {"std": "5 1/s^2"}, 7.1, 0.5 * math.erfc(7.1 / 5 / math.sqrt(2))),
    # its least flown Z_α is 1.7 m/s²/rad; uniform ±3: (3 - 1.7)/6
    ("Z_alpha", {"distribution": "uniform", "half_width": "3 m/s^2/rad"}, 1.7, 1.3 / 6),
])
def test_an_absolute_table_offset_across_the_schema_range_is_redrawn_and_said(
        cli: Any, tmp_path: Path, name: str, spread: dict[str, str], least: float,
        share: float) -> None:
    """An absolute spread of a vehicle coefficient flies the table plus δ; the file's own
    schema has μ_β > 0 and Z_α ≥ 0 at every row, so a draw that takes the least flown row
    across zero (δ below -least) is redrawn, never flown, and the text states the bound on
    δ and how many (issue 17: never silent). Before, μ_β + δ < 0 (reversed control) flew."""
    from reqtool.campaign.chunks import sample_inputs
    from reqtool.campaign.runner import campaign_plan
    from reqtool.physics import pitch_loop as pl

    path = campaign_file(tmp_path, _with(vehicle={name: spread}))
    status, out, err = cli("campaign", str(path), "--runs", "40")
    assert status == 0, err
    sign = "≥" if name == "Z_alpha" else ">"
    assert re.search(rf"vehicle\.{name} \+ δ {sign} 0 \S+ at every row flown or judged "
                     rf"\(δ {sign} -{least:g} \S+\): \d+ redrawn", out), out
    plan = campaign_plan(path)
    column = pl.Z_ALPHA if name == "Z_alpha" else pl.MU_BETA
    assert plan.model.grid[:, column].min() == pytest.approx(least, rel=1e-12)
    inputs = sample_inputs(plan, 0, 2000)
    offsets = inputs.shown[f"vehicle.{name} +"]
    assert offsets.min() > -least if name == "mu_beta" else offsets.min() >= -least
    assert (plan.model.grid[:, column][None, :] + offsets[:, None]).min() >= 0.0
    assert inputs.redraws[f"vehicle.{name}"] / 2000 == pytest.approx(share / (1 - share),
                                                                    rel=0.25)


def test_an_absolute_offset_is_bounded_over_step_7_s_rows_too(tmp_path: Path) -> None:
    """Step 7 (``--margins``, ``analyze --case``) judges every vehicle-table row, also one
    outside the simulated window: a row at t = 0 s with μ_β 2 1/s² (the flights start at
    10 s, where μ_β is 7.1) bounds the offset at δ > -2 1/s², so that no run's step 7 meets
    a reversed control power (review: the flights' grid alone let 43 of 200 through)."""
    from reqtool.analyze.spec import load_spec
    from reqtool.analyze.stability import frozen_times
    from reqtool.campaign.chunks import sample_inputs
    from reqtool.campaign.runner import campaign_plan
    from reqtool.physics import pitch_loop as pl
    from tests.analyze.helpers import vls1_data

    vehicle = vls1_data()["vehicle"]
    first = dict(vehicle["table"][0], t="0 s", mu_beta="2 1/s^2")
    vehicle["table"] = [first, *vehicle["table"]]
    path = campaign_file(tmp_path, _with(vehicle={"mu_beta": {"std": "3 1/s^2"}}),
                         vehicle=vehicle)
    assert 0.0 in frozen_times(load_spec(path)[0])
    plan = campaign_plan(path)
    parameter = next(p for p in plan.parameters if p.name == "vehicle.mu_beta")
    assert parameter.bounds[:2] == (pytest.approx(-2.0), False)
    assert plan.model.grid[:, pl.MU_BETA].min() == pytest.approx(7.1)  # the flights' least
    inputs = sample_inputs(plan, 0, 2000)
    assert inputs.shown["vehicle.mu_beta +"].min() > -2.0
    share = 0.5 * math.erfc(2 / 3 / math.sqrt(2))  # Φ(-2/3)
    assert inputs.redraws["vehicle.mu_beta"] / 2000 == pytest.approx(share / (1 - share),
                                                                    rel=0.2)


def test_an_absolute_offset_of_a_signed_coefficient_is_not_bounded(cli: Any,
                                                                   tmp_path: Path) -> None:
    """μ_α is signed in the schema (> 0 an unstable vehicle, < 0 a stable one): an absolute
    offset may take it across zero, as an aerodynamic uncertainty does; nothing is redrawn
    and no range is stated for it."""
    from reqtool.campaign.chunks import sample_inputs
    from reqtool.campaign.runner import campaign_plan

    path = campaign_file(tmp_path, _with(vehicle={"mu_alpha": {"std": "2 1/s^2"}}))
    status, out, err = cli("campaign", str(path), "--runs", "10")
    assert status == 0, err
    assert "vehicle.mu_alpha +" not in out and "vehicle.mu_alpha factor" not in out
    inputs = sample_inputs(campaign_plan(path), 0, 500)
    assert inputs.shown["vehicle.mu_alpha +"].min() < -0.51  # VLS-1's least flown μ_α
    assert "vehicle.mu_alpha" not in inputs.redraws


def test_a_spread_mostly_outside_the_range_is_refused(cli: Any, tmp_path: Path) -> None:
    """A mode damping of 0.005 with σ 0.5: 51.9 % of draws outside (0, 1), most of the
    distribution written is not physical: refused, with the input named."""
    from tests.analyze.helpers import vls1_data

    simulation = vls1_data()["simulation"]
    simulation["flexible_body"] = True
    path = campaign_file(tmp_path, _with(bending=[{"damping": {"std": 0.5}}]),
                         simulation=simulation)
    message, _ = _error(cli, path)
    assert message.startswith("dispersions.bending[0].damping.std: this spread puts "
                              "bending[0].damping outside its physical range (in (0, 1)) in "
                              "51.9 % of runs: most draws would be redrawn"), message


def test_a_correlation_matrix_that_is_not_psd(cli: Any, tmp_path: Path) -> None:
    data = _with(correlation={
        "names": ["vehicle.mu_alpha", "vehicle.Z_alpha", "vehicle.mu_beta"],
        "matrix": [[1, 0.9, 0.9], [0.9, 1, -0.9], [0.9, -0.9, 1]]})
    path = campaign_file(tmp_path, data)
    message, line = _error(cli, path)
    assert "correlation.matrix: not positive semi-definite" in message
    assert "smallest eigenvalue -0.8" in message
    assert "matrix" in line


@pytest.mark.parametrize(("correlation", "expected"), [
    ({"names": ["vehicle.mu_alpha", "vehicle.mu_q"], "matrix": [[1, 0], [0, 1]]},
     "'vehicle.mu_q' is not a dispersed input"),
    ({"names": ["vehicle.mu_alpha", "vehicle.Z_alpha"], "matrix": [[1, 0.5], [0.4, 1]]},
     "not symmetric"),
    ({"names": ["vehicle.mu_alpha", "vehicle.Z_alpha"], "matrix": [[1, 1.5], [1.5, 1]]},
     "is not a correlation in [-1, 1]"),
    ({"names": ["vehicle.mu_alpha", "vehicle.Z_alpha"], "matrix": [[1, 0.5]]},
     "must be 2 × 2"),
])
def test_other_correlation_defects(cli: Any, tmp_path: Path, correlation: dict[str, Any],
                                   expected: str) -> None:
    path = campaign_file(tmp_path, _with(correlation=correlation))
    message, _ = _error(cli, path)
    assert expected in message


@pytest.mark.parametrize(("section", "expected"), [
    ({"vehicle": {"mu_alpha": {"std": "0.3 m/s"}}}, "this field takes per second squared"),
    ({"vehicle": {"mu_alpha": {"std": 0.3}}}, "0.3 has no unit"),
    # the unit suggested as the files write it (1/s^2), not pint's 1/s**2
    ({"vehicle": {"mu_alpha": {"std": 0.3}}}, "(e.g. '0.3 1/s^2', absolute)"),
    ({"wind": {"factor": {"std": "0.3 m/s"}}}, "dimensionless"),
    ({"actuator": {"bandwidth": {"std": "10 %"}}}, "the actuator has no bandwidth"),
    ({"vehicle": {"mu_alpha": {"distribution": "uniform", "std": "10 %"}}},
     "a uniform dispersion takes 'half_width'"),
    ({"vehicle": {}}, "nothing is dispersed"),
])
def test_spread_defects(cli: Any, tmp_path: Path, section: dict[str, Any], expected: str,
                        ) -> None:
    data = {"runs": 10, **section}
    path = campaign_file(tmp_path, data)
    message, _ = _error(cli, path)
    assert expected in message


def test_analyze_validates_dispersions_too(cli: Any, tmp_path: Path) -> None:
    path = campaign_file(tmp_path, _with(vehicle={"mu_alpha": {"std": "-1 %"}}))
    status, _, err = cli("analyze", str(path), "--out", str(tmp_path / "out"), "--no-plots")
    assert status == 2 and "negative standard deviation" in err


def test_a_campaign_needs_a_dispersions_section(cli: Any, tmp_path: Path) -> None:
    from tests.analyze.helpers import vls1_data, write_variant

    data = vls1_data()
    del data["dispersions"]
    status, _, err = cli("campaign", str(write_variant(tmp_path, data)), "--runs", "10")
    assert status == 2 and "no 'dispersions:' section" in err
    assert LOCATION.match(err.strip()) is not None


def test_the_error_for_a_wrong_spread_key_lists_the_valid_forms(cli: Any,
                                                                tmp_path: Path) -> None:
    path = campaign_file(tmp_path, {"runs": 10, "vehicle": {"mu_alpha": {"half_width": "15 %"}}})
    message, _ = _error(cli, path)
    assert "a normal dispersion takes 'std'" in message
    assert "distribution: uniform, half_width: 15 %" in message and "{std: 10 %}" in message
    assert ("{std: 10 %} or {distribution: normal, std: 2 m/s} (normal, σ relative or "
            "absolute) and {distribution: uniform, half_width: 15 %}") in message
    assert message.count("{") == message.count("}")


def test_rate_limit_is_dispersible_and_the_case_keeps_units(cli: Any, tmp_path: Path) -> None:
    """actuator.rate_limit takes a dispersion; runs fly their own limit, and `--case` and the
    campaign's description print every figure with its unit."""
    import numpy as np

    from reqtool.campaign.runner import campaign_plan, sample_inputs
    from tests.analyze.helpers import vls1_data, write_variant

    data = vls1_data()
    data["actuator"]["rate_limit"] = "2 deg/s"
    data["dispersions"] = {"runs": 6, "seed": 2, "actuator": {
        "rate_limit": {"std": "0.5 deg/s"}, "delay": {"distribution": "uniform",
                                                    "half_width": "0.01 s"}}}
    path = write_variant(tmp_path, data)
    plan = campaign_plan(path)
    inputs = sample_inputs(plan, 0, 6)
    limits = np.degrees(inputs.rate_limits)
    assert np.allclose(limits, inputs.shown["actuator.rate_limit"]) and np.std(limits) > 0.1
    described = [p.describe() for p in plan.parameters]
    assert "actuator.rate_limit: normal σ 0.5 deg/s" in described
    assert "actuator.delay: uniform ± 0.01 s" in described
    status, out, err = cli("analyze", str(path), "--case", "1", "--out",
                           str(tmp_path / "out"), "--no-plots")
    assert status == 0, err
    inputs_line = next(line for line in out.splitlines() if "case inputs:" in line)
    assert re.search(r"actuator\.rate_limit [0-9.]+ deg/s", inputs_line), inputs_line
    assert re.search(r"actuator\.delay [0-9.e-]+ s", inputs_line), inputs_line
    data["dispersions"]["actuator"] = {"rate_limit": {"std": "10 %"}}
    del data["actuator"]["rate_limit"]
    status, _, err = cli("campaign", str(write_variant(tmp_path, data, "none.yaml")))
    assert status == 2 and "the actuator has no rate limit" in err
