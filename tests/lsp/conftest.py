"""A copy of the bundled project and a ``reqtool lsp`` process serving it."""

from __future__ import annotations

import shutil
from collections.abc import Iterator
from pathlib import Path

import pytest

from tests.lsp.lsp_client import LspClient

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture
def project(tmp_path: Path) -> Path:
    root = tmp_path / "eco"
    shutil.copytree(REPO / "requirements", root / "requirements")
    shutil.copytree(REPO / "analyses", root / "analyses")
    (root / "reqtool.toml").write_text(
        'paths = ["requirements"]\n\n[rules]\ndesign-point = "warning"\n', encoding="utf-8")
    return root


@pytest.fixture
def server(project: Path) -> Iterator[LspClient]:
    client = LspClient(project)
    client.initialize()
    yield client
    assert client.close() == 0
