"""Shared helpers of the campaign tests: VLS-1 variants with a ``dispersions:`` section."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from tests.analyze.helpers import vls1_data, write_variant

DISPERSIONS: dict[str, Any] = {
    "runs": 200, "seed": 7,
    "vehicle": {"mu_alpha": {"std": "10 %"},
                "Z_alpha": {"distribution": "uniform", "half_width": "20 %"},
                "mu_beta": {"std": "0.3 1/s^2"}},
    "controller": {"K_p": {"std": "3 %"}},
    "wind": {"factor": {"std": 0.3}},
    "correlation": {"names": ["vehicle.mu_alpha", "vehicle.Z_alpha"],
                    "matrix": [[1, 0.6], [0.6, 1]]},
}


def campaign_file(tmp_path: Path, dispersions: dict[str, Any] | None = None,
                  name: str = "campaign.yaml", **changes: Any) -> Path:
    data = vls1_data()
    data["dispersions"] = DISPERSIONS if dispersions is None else dispersions
    data.update(changes)
    return write_variant(tmp_path, data, name)


def die_once(marker: str, plan: Any, index: int, start: int, stop: int) -> Any:
    """A chunk function whose worker process dies the first time it meets chunk 1."""
    from reqtool.campaign.runner import evaluate_chunk

    if index == 1 and os.path.exists(marker):
        os.unlink(marker)
        os._exit(1)
    return evaluate_chunk(plan, index, start, stop)
