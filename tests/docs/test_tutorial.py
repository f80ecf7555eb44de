"""The tutorial runs as written: its files are written and its commands give the output shown.

``docs/tutorial.md`` marks each file with ``<!-- file: PATH -->`` before its code block and each
command with ``<!-- run: exit N -->`` before a ``console`` block whose first line is
``$ reqtool ...`` and whose other lines are what reqtool prints. This test replays them in
order in an empty folder and compares every line and exit status.
"""

from __future__ import annotations

import re
import shlex
from collections.abc import Callable
from pathlib import Path

import pytest

from tests.conftest import ROOT

Cli = Callable[..., tuple[int, str, str]]
TUTORIAL = ROOT / "docs" / "tutorial.md"
STEP = re.compile(r"<!-- (file|run): ([^>]*?) -->\n```(\w+)\n(.*?)^```$", re.S | re.M)


def steps(text: str) -> list[tuple[str, str, str]]:
    """(marker, argument, block body) for every marked block, in order."""
    return [(kind, arg.strip(), body) for kind, arg, _, body in STEP.findall(text)]


def test_every_console_block_and_file_is_marked() -> None:
    text = TUTORIAL.read_text(encoding="utf-8")
    marked = steps(text)
    assert sum(kind == "run" for kind, _, _ in marked) == text.count("```console"), \
        "every console block needs a <!-- run: exit N --> marker"
    blocks = re.findall(r"^```(yaml|toml)$", text, re.M)
    assert sum(kind == "file" for kind, _, _ in marked) >= len(blocks), \
        "every yaml/toml block of the tutorial is a file it writes"
    runs = [body.splitlines()[0] for kind, _, body in marked if kind == "run"]
    assert "$ reqtool check" in runs and "$ reqtool verify --report out/" in runs


def test_tutorial_commands_give_the_output_shown(cli: Cli, tmp_path: Path,
                                                 monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("SOURCE_DATE_EPOCH", raising=False)
    ran = 0
    for kind, arg, body in steps(TUTORIAL.read_text(encoding="utf-8")):
        if kind == "file":
            target = tmp_path / arg
            assert tmp_path in target.resolve().parents, arg
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_text(body, encoding="utf-8")
            continue
        expected_status = int(re.fullmatch(r"exit (\d)", arg)[1])  # type: ignore[index]
        command, *expected = body.rstrip("\n").splitlines()
        assert command.startswith("$ reqtool "), command
        argv = shlex.split(command[2:])[1:]
        status, out, err = cli(*argv)
        shown = [line.rstrip() for line in (out + err).rstrip("\n").splitlines()]
        assert shown == [line.rstrip() for line in expected], command
        assert status == expected_status, command
        ran += 1
    assert ran >= 5
    # what the tutorial says it wrote
    assert (tmp_path / "out" / "report.html").is_file()
    assert (tmp_path / "out" / "traceability.xlsx").is_file()
    html = (tmp_path / "out" / "report.html").read_text(encoding="utf-8")
    assert "ACT-2" in html and "analyses/pitch.yaml" in html
