"""npm packages that some tests drive (actionlint, the SARIF multitool), installed for the test
session from the npm registry into a scratch folder, never assumed present."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from tests.processes import run_tool


def npm_install(tmp_path_factory: pytest.TempPathFactory, package: str, purpose: str,
                timeout: float = 300) -> tuple[Path, str]:
    """Install ``package`` (``name@version``) into a new scratch folder; return the folder and
    the ``node`` executable. Fails (never skips) without Node.js and npm: CI installs them."""
    npm, node = shutil.which("npm"), shutil.which("node")
    if npm is None or node is None:
        pytest.fail(f"Node.js and npm are needed to {purpose} (Debian: apt-get install "
                    "nodejs npm)")
    folder = tmp_path_factory.mktemp(package.rsplit("@", 1)[0].lstrip("@").replace("/", "-"))
    installed = run_tool(
        [npm, "install", "--no-save", "--no-audit", "--no-fund", "--prefix", str(folder),
         package], timeout=timeout)
    assert installed.returncode == 0, installed.stdout + installed.stderr
    return folder, node
