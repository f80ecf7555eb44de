"""The README and the docs pages document what exists: every rule, every kind, every flag
they name."""

from __future__ import annotations

import re
from collections.abc import Callable
from pathlib import Path

import pytest

from reqtool.check.rules import RULES
from reqtool.check.runner import check_paths
from reqtool.cli.main import build_parser
from reqtool.load.model import KIND_NAMES
from tests.conftest import ROOT

README = (ROOT / "README.md").read_text(encoding="utf-8")
RULES_PAGE = (ROOT / "docs" / "reference" / "rules.md").read_text(encoding="utf-8")
FORMAT_PAGE = (ROOT / "docs" / "reference" / "format.md").read_text(encoding="utf-8")
DOCS = "\n".join(page.read_text(encoding="utf-8")
                 for page in sorted((ROOT / "docs").rglob("*.md")))


def _table_names(text: str, header: str) -> list[str]:
    section = text.split(header, 1)[1]
    return re.findall(r"^\| `([a-z_-]+)` \|", section.split("\n## ", 1)[0], re.M)


def test_rule_table_is_the_rule_catalogue() -> None:
    names = _table_names(RULES_PAGE, "## The rules at a glance")
    assert names == list(RULES)
    for name in names:
        row = next(line for line in RULES_PAGE.splitlines() if line.startswith(f"| `{name}` |"))
        assert f"| {RULES[name].severity.label} |" in row


def test_kind_table_lists_every_kind() -> None:
    assert sorted(_table_names(FORMAT_PAGE, "## At a glance")) == sorted(KIND_NAMES)


def test_readme_is_a_front_door() -> None:
    """The README leads to the docs (about 10,000 characters); every page it links exists."""
    assert len(README) <= 10_500, len(README)
    for target in re.findall(r"\]\((docs/[^)#]+)", README):
        assert (ROOT / target).is_file(), target


def test_every_flag_the_readme_names_exists() -> None:
    parser = build_parser()
    known: set[str] = set()
    for action in parser._subparsers._group_actions[0].choices.values():  # type: ignore[union-attr]
        for option in action._actions:
            known.update(option.option_strings)
    known.update({"--version"})
    commands = "\n".join(re.findall(r"`reqtool [^`]*`", README + DOCS))
    documented = set(re.findall(r"(?<![\w-])(--[a-z][a-z-]*|-[a-z])\b", commands))
    assert documented <= known, documented - known


def test_config_in_pyproject_tool_table_is_found(write: Callable[[str, str], Path]) -> None:
    write("pyproject.toml", '[project]\nname = "x"\n[tool.reqtool]\nrequired = []\n'
                            '[tool.reqtool.rules]\ndesign-point = "off"\n')
    doc = write("requirements/doc.yaml", "document: X\nrequirements:\n"
                "  - {id: A, kind: vector_angle, max: 5 deg}\n"
                "  - {id: B, kind: slew_rate, min: 15 deg/s}\n")
    result = check_paths([doc])
    assert result.config.file is not None and result.config.file.endswith("pyproject.toml")
    assert result.findings == []


def test_default_paths_and_exclude_come_from_the_config(
        write: Callable[[str, str], Path]) -> None:
    config = write("reqtool.toml", 'paths = ["specs"]\nexclude = ["specs/drafts/*"]\n'
                                   "required = []\n")
    write("specs/a.yaml", "document: A\nrequirements:\n  - {id: A, kind: overshoot, max: 5 %}\n")
    write("specs/drafts/b.yaml", "document: B\nrequirements: [oops\n")
    result = check_paths(config_file=config)
    assert [Path(f).name for f in result.files] == ["a.yaml"]
    assert result.exit_status == 0


def test_readme_shows_what_check_prints(cli: Callable[..., tuple[int, str, str]],
                                        monkeypatch: pytest.MonkeyPatch) -> None:
    """The README's "What it prints" block is the output of the command it names."""
    section = README.split("## What it prints", 1)[1]
    command = re.search(r"`(reqtool check [^`]+)`", section)
    block = re.search(r"```\n(.*?)```", section, re.S)
    assert command is not None and block is not None
    monkeypatch.chdir(ROOT)
    monkeypatch.setenv("NO_COLOR", "1")
    status, out, _ = cli(*command[1].split()[1:])
    assert status == 1  # the bandwidth without amplitude
    assert out == block[1]
