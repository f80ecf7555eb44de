"""A temporary copy of the bundled VLS-1 project: requirements, analysis, evidence."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from tests.conftest import ROOT


@pytest.fixture
def project(tmp_path: Path) -> Path:
    """A project folder with the VLS-1 documents, analysis and synthetic evidence."""
    (tmp_path / "requirements").mkdir()
    shutil.copy(ROOT / "requirements" / "vls1.yaml", tmp_path / "requirements" / "vls1.yaml")
    shutil.copytree(ROOT / "analyses", tmp_path / "analyses",
                    ignore=shutil.ignore_patterns("*.py", "__pycache__"))
    shutil.copytree(ROOT / "evidence", tmp_path / "evidence",
                    ignore=shutil.ignore_patterns("*.py"))
    (tmp_path / "reqtool.toml").write_text('required = []\n', encoding="utf-8")
    return tmp_path
