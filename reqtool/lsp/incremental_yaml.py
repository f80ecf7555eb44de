"""Re-parse only the requirement an edit is in.

A keystroke changes one requirement of a document of a thousand; parsing the whole file
again is most of the time it takes to check it. When the lines that changed lie inside one
``requirements`` item, that item's lines are parsed alone, with the reader of
``reqtool.load.yaml_reader`` (same safety rules), and spliced into the previous parse: the
item's data replaced, the positions after it moved by the lines added or removed. Anything
less simple (an edit across items or outside the list, anchors and aliases, an item that no
longer parses alone as exactly one item) returns None, and the caller parses the whole text.
The result equals a full parse (tested on many edits).
"""

from __future__ import annotations

import re

from reqtool.load.diagnostics import Position, SourceError
from reqtool.load.yaml_reader import MAX_DEPTH, LoadedYaml, PathKey, parse_yaml

_ANCHOR_OR_ALIAS = re.compile(r"(?:^|[\s\[{,])[&*][^\s\]},]")


def _changed_lines(old: list[str], new: list[str]) -> tuple[int, int]:
    """(first changed line, lines unchanged at the end), over the shorter of the two."""
    limit = min(len(old), len(new))
    first = 0
    while first < limit and old[first] == new[first]:
        first += 1
    last = 0
    while last < limit - first and old[-1 - last] == new[-1 - last]:
        last += 1
    return first, last


def _item_end(old: LoadedYaml, item_lines: list[int], index: int, total: int) -> int:
    """The 0-based line after item ``index``: the next item, a later top-level key, or EOF."""
    if index + 1 < len(item_lines):
        return item_lines[index + 1] - 1
    start = item_lines[index]
    later = [p.line for path, p in old.positions.items() if len(path) == 1 and p.line > start]
    return min(later) - 1 if later else total


def has_anchors(text: str) -> bool:
    """Whether ``text`` may hold a YAML anchor or alias (then items are not independent)."""
    return _ANCHOR_OR_ALIAS.search(text) is not None


def reparse(old: LoadedYaml, old_text: str, new_text: str, item_lines: list[int]
            ) -> LoadedYaml | None:
    """The parse of ``new_text`` from ``old``, the parse of ``old_text`` (which must hold no
    anchors: ``has_anchors``), or None."""
    data = old.data
    items = data.get("requirements") if isinstance(data, dict) else None
    if not isinstance(items, list) or len(items) != len(item_lines) or not items:
        return None
    old_lines, new_lines = old_text.split("\n"), new_text.split("\n")
    first, same_tail = _changed_lines(old_lines, new_lines)
    if first == len(old_lines) == len(new_lines):
        return old
    index = None
    for number, line in enumerate(item_lines):
        if line - 1 <= first:
            index = number
    if index is None:
        return None
    start = item_lines[index] - 1
    end = _item_end(old, item_lines, index, len(old_lines))
    delta = len(new_lines) - len(old_lines)
    if len(old_lines) - same_tail > end or len(new_lines) - same_tail > end + delta:
        return None  # the edit reaches past this item
    block = new_lines[start:end + delta]
    dash = old.positions[("requirements", index)].column - 3  # "- " before the first key
    if not block or not re.match(rf"^ {{{dash}}}- ", block[0]):
        return None
    for text in block[1:]:
        stripped = text.lstrip(" ")
        if stripped and not stripped.startswith("#") and len(text) - len(stripped) <= dash:
            return None  # a new item, or a line outside the list
    # the line break after the item's last line belongs to it (a block scalar keeps it)
    text = "\n".join(block) + ("\n" if end + delta < len(new_lines) else "")
    if has_anchors(text):
        return None
    try:
        parsed = parse_yaml(text, old.file, max_depth=MAX_DEPTH - 1)
    except SourceError:
        return None  # the full parse reports it, at its place in the whole file
    if not isinstance(parsed.data, list) or len(parsed.data) != 1 \
            or not isinstance(parsed.data[0], dict):
        return None
    kept = ((path, where) for path, where in old.positions.items()
            if len(path) < 2 or path[1] != index or path[0] != "requirements")
    positions: dict[PathKey, Position] = (
        dict(kept) if delta == 0 else
        {path: where if where.line <= end else Position(where.line + delta, where.column)
         for path, where in kept})
    for path, where in parsed.positions.items():
        if path:
            positions[("requirements", index, *path[1:])] = Position(where.line + start,
                                                                     where.column)
    new_items = list(items)
    new_items[index] = parsed.data[0]
    return LoadedYaml(old.file, {**data, "requirements": new_items}, positions)
