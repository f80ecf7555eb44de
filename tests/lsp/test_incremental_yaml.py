"""Re-parsing one requirement gives what a parse of the whole file gives, on many edits."""

from __future__ import annotations

import random
from pathlib import Path

import pytest

from reqtool.load.diagnostics import SourceError
from reqtool.load.yaml_reader import LoadedYaml, parse_yaml
from reqtool.lsp.incremental_yaml import has_anchors, reparse
from tests.conftest import ROOT

SNIPPETS = ("    rationale: added  # a comment\n", "  # a comment between items\n",
            "    min: 3 deg\n", "  - id: NEW-1\n    kind: overshoot\n    max: 1 %\n",
            "version: '2'\n", "    text: |\n      a block\n      scalar\n", "    bad: [\n",
            "      - 1 Hz\n", "\n", "    kind: bandwidth\n", "    tags: [a, b]\n")


def item_lines(loaded: LoadedYaml) -> list[int]:
    items = loaded.data["requirements"]
    return [loaded.positions[("requirements", i)].line for i in range(len(items))]


def edit(rng: random.Random, text: str) -> str:
    lines = text.split("\n")
    row = rng.randrange(len(lines))
    choice = rng.randrange(4)
    if choice == 0 and lines[row]:  # retype one character
        column = rng.randrange(len(lines[row]))
        lines[row] = lines[row][:column] + rng.choice("x :-1#[ ") + lines[row][column + 1:]
    elif choice == 1:
        lines[row:row] = rng.choice(SNIPPETS).rstrip("\n").split("\n")
    elif choice == 2:
        del lines[row]
    else:
        lines[row] = lines[row] + rng.choice((" # note", "0", " deg", ""))
    return "\n".join(lines)


@pytest.mark.parametrize("name", ["ariane5.yaml", "vls1.yaml", "h2.yaml"])
def test_reparse_equals_a_full_parse(name: str) -> None:
    rng = random.Random(name)
    text = (ROOT / "requirements" / name).read_text(encoding="utf-8")
    assert not has_anchors(text)
    old = parse_yaml(text, name)
    reused = 0
    for _ in range(400):
        new = edit(rng, text)
        try:
            expected: LoadedYaml | None = parse_yaml(new, name)
        except SourceError:
            expected = None
        got = reparse(old, text, new, item_lines(old))
        if got is None:
            continue
        reused += 1
        assert expected is not None, new  # never a parse where the whole file has none
        assert got.data == expected.data
        assert got.positions == expected.positions
        if isinstance(expected.data, dict) and isinstance(expected.data.get("requirements"),
                                                          list) and expected.data["requirements"]:
            text, old = new, got  # go on editing from the spliced parse
    assert reused > 50  # most single-item edits are spliced, not parsed whole


def test_anchors_and_edits_across_items_are_parsed_whole(tmp_path: Path) -> None:
    text = ("document: A\nrequirements:\n  - id: A-1\n    kind: overshoot\n    max: &m 5 %\n"
            "  - id: A-2\n    kind: overshoot\n    max: *m\n")
    assert has_anchors(text)
    plain = text.replace("&m ", "").replace("*m", "5 %")
    old = parse_yaml(plain, "a.yaml")
    across = plain.replace("id: A-1", "id: B-1").replace("id: A-2", "id: B-2")
    assert reparse(old, plain, across, item_lines(old)) is None
    header = plain.replace("document: A", "document: B")
    assert reparse(old, plain, header, item_lines(old)) is None
    assert reparse(old, plain, plain, item_lines(old)) is old
