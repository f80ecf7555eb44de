"""Shared helpers of the analyze tests: the VLS-1 file, variants of it, the CLI."""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

import yaml

from tests.conftest import ROOT

VLS1 = ROOT / "analyses" / "vls1.yaml"


def vls1_data() -> dict[str, Any]:
    data: dict[str, Any] = yaml.safe_load(VLS1.read_text(encoding="utf-8"))
    return copy.deepcopy(data)


def write_variant(tmp_path: Path, data: dict[str, Any], name: str = "variant.yaml") -> Path:
    path = tmp_path / name
    path.write_text(yaml.safe_dump(data, sort_keys=False, allow_unicode=True), encoding="utf-8")
    return path
