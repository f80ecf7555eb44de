"""Shared helpers of the analyze tests: the VLS-1 file, variants of it, the CLI."""

from __future__ import annotations

import copy
import re
from collections.abc import Callable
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


LOCATION = re.compile(r"^(?P<file>[^:]+):(?P<line>\d+):(?P<col>\d+): (?P<message>.+)$")


def located_error(cli: Callable[..., tuple[int, str, str]], path: Path, tmp_path: Path,
                  *flags: str) -> tuple[str, int]:
    """Run ``reqtool analyze PATH [flags]`` on bad input: exit 2, one line ``file:line:col:
    message`` on stderr naming ``path``, no traceback, no NaN. Returns (message, line)."""
    status, out, err = cli("analyze", str(path), *flags, "--out", str(tmp_path / "out"))
    assert status == 2, (out, err)
    assert "Traceback" not in err and "nan" not in out.lower()
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    match = LOCATION.match(lines[0])
    assert match is not None, lines[0]
    assert match["file"] == str(path)
    return match["message"], int(match["line"])


def line_of(path: Path, needle: str, after: int = 0) -> int:
    """The 1-based number of the first line of ``path`` after ``after`` containing ``needle``."""
    for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), start=1):
        if number > after and needle in line:
            return number
    raise AssertionError(needle)
