"""A temporary copy of the bundled VLS-1 project: requirements, analysis, evidence.

The campaign the VLS-1 requirements link to runs once per test session, with 2000 runs
(enough for the 99.7th percentile's upper confidence bound); each test's project starts
from a copy of that warm cache, as a user's second run would.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from tests.conftest import ROOT

CAMPAIGN_RUNS = 2000


def _copy_project(target: Path) -> Path:
    (target / "requirements").mkdir(parents=True)
    shutil.copy(ROOT / "requirements" / "vls1.yaml", target / "requirements" / "vls1.yaml")
    shutil.copytree(ROOT / "analyses", target / "analyses",
                    ignore=shutil.ignore_patterns("*.py", "__pycache__"))
    analysis = target / "analyses" / "vls1.yaml"
    text = analysis.read_text(encoding="utf-8")
    assert "  runs: 10000\n" in text
    analysis.write_text(text.replace("  runs: 10000\n", f"  runs: {CAMPAIGN_RUNS}\n"),
                        encoding="utf-8")
    shutil.copytree(ROOT / "evidence", target / "evidence",
                    ignore=shutil.ignore_patterns("*.py"))
    (target / "reqtool.toml").write_text('required = []\n', encoding="utf-8")
    return target


@pytest.fixture(scope="session")
def warm_project(tmp_path_factory: pytest.TempPathFactory) -> Path:
    from reqtool.verify.runner import verify_project

    base = _copy_project(tmp_path_factory.mktemp("warm") / "project")
    verify_project([base / "requirements"], plots=False)
    return base


@pytest.fixture
def project(tmp_path: Path, warm_project: Path) -> Path:
    """A project folder with the VLS-1 documents, analysis, evidence and a warm cache."""
    target = tmp_path / "project"
    shutil.copytree(warm_project, target)
    return target
