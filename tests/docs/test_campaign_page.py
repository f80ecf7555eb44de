"""docs/campaign.md names every input a campaign can disperse (the models are the truth)."""

from __future__ import annotations

import re

from reqtool.analyze.dispersion_spec import (
    ActuatorDispersions,
    ControllerDispersions,
    VehicleDispersions,
)
from tests.conftest import ROOT


def test_campaign_page_lists_every_dispersible_input() -> None:
    page = (ROOT / "docs" / "campaign.md").read_text(encoding="utf-8")
    sentence = page[page.index("Dispersible:"):]
    sentence = " ".join(sentence[:sentence.index("Each takes")].split())
    named = set(re.findall(r"`([A-Za-z_]+)`", sentence))
    for model in (VehicleDispersions, ControllerDispersions, ActuatorDispersions):
        missing = set(model.model_fields) - named
        assert not missing, f"{model.__name__}: {sorted(missing)} not listed in campaign.md"
    assert "factor" in named  # the wind factor
