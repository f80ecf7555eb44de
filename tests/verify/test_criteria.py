"""Acceptance criteria: parsing, units from result names, and every error path."""

from __future__ import annotations

import pytest

from reqtool.load.model import Bandwidth, Controllability, SlewRate
from reqtool.verify.criteria import Criterion, CriterionError, evaluate, result_kind

SLEW = SlewRate.model_validate({"id": "S", "kind": "slew_rate", "min": "4 deg/s"})
BAND = Bandwidth.model_validate({"id": "B", "kind": "bandwidth", "min": "0.21 Hz",
                                 "amplitude": "3 deg"})


def test_margin_factor_and_comparison_numbers() -> None:
    comparison = evaluate(Criterion.parse("min >= result * 1.5"), SLEW,
                          "required_slew_rate_deg_s", 2.5)
    assert comparison.passed and comparison.right_value == pytest.approx(3.75)
    assert "× 1.5 = 3.75 °/s" in comparison.right
    failing = evaluate(Criterion.parse("min >= 2 * result"), SLEW, "required_slew_rate_deg_s", 2.5)
    assert not failing.passed and failing.right_value == 5.0


def test_constant_right_side_in_other_units() -> None:
    assert evaluate(Criterion.parse("min >= 0.06 rad/s"), SLEW, None, None).passed  # 3.44 °/s
    assert not evaluate(Criterion.parse("min >= 0.08 rad/s"), SLEW, None, None).passed


def test_units_come_from_result_names() -> None:
    assert result_kind("design_point_hz").canonical == "Hz"  # type: ignore[union-attr]
    assert result_kind("required_slew_rate_deg_s").canonical == "deg/s"  # type: ignore[union-attr]
    assert result_kind("critical_wind_factor") is None


def test_comparing_a_slew_rate_with_a_frequency_is_refused() -> None:
    with pytest.raises(CriterionError) as caught:
        evaluate(Criterion.parse("min >= result"), SLEW, "design_point_hz", 0.13)
    assert caught.value.code == "criterion-unit-mismatch"
    assert "deg/s" in str(caught.value) and "Hz" in str(caught.value)


def test_plain_numbers_compare_with_plain_numbers() -> None:
    sys1 = Controllability.model_validate({"id": "C", "kind": "controllability",
                                           "wind_factor": 4.3})
    assert evaluate(Criterion.parse("wind_factor < result"), sys1,
                    "loss_of_control_wind_factor", 4.7).passed
    with pytest.raises(CriterionError):
        evaluate(Criterion.parse("wind_factor < result"), sys1, "design_point_hz", 4.7)


@pytest.mark.parametrize("text", ["min => result", "min >= result *", "min >= five",
                                  ">= result", "min >= result / 0"])
def test_malformed_criteria(text: str) -> None:
    with pytest.raises(CriterionError) as caught:
        Criterion.parse(text)
    assert caught.value.code == "invalid-criterion"


def test_unknown_or_unset_field() -> None:
    with pytest.raises(CriterionError, match="no field 'maximum'"):
        evaluate(Criterion.parse("maximum >= result"), BAND, "design_point_hz", 0.1)
    with pytest.raises(CriterionError, match="'max' is not set"):
        evaluate(Criterion.parse("max >= result"), BAND, "design_point_hz", 0.1)
