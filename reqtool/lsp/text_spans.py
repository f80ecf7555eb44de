"""Where a finding sits in the text: 0-based lines and code-point columns of a buffer.

Findings carry the 1-based position of the key (or list item) they are about; an editor
wants a range. The range runs from that position to the end of the value on the line,
without a trailing comment, so a squiggle covers ``amplitude: 0.5 deg`` and not ``# why``.
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass

from reqtool.load.diagnostics import Position


@dataclass(frozen=True, slots=True)
class Span:
    """A range of a text: 0-based line and column (code points) of its start and end."""

    line: int
    column: int
    end_line: int
    end_column: int

    def touches(self, first_line: int, last_line: int) -> bool:
        return self.line <= last_line and self.end_line >= first_line


def content_end(line: str, start: int = 0) -> int:
    """The column where the line's content ends: before a ``# comment`` and blanks."""
    quote: str | None = None
    end = len(line)
    for index in range(start, len(line)):
        char = line[index]
        if quote is not None:
            if char == quote:
                quote = None
        elif char in "'\"" and (index == start or line[index - 1] in " [{,:"):
            quote = char
        elif char == "#" and (index == 0 or line[index - 1] in " \t"):
            end = index
            break
    return len(line[:end].rstrip())


def position_span(lines: list[str], position: Position | None, fallback_line: int = 0) -> Span:
    """The span of a finding at ``position`` (None: the whole ``fallback_line``)."""
    if not lines:
        return Span(0, 0, 0, 0)
    if position is None:
        row = min(max(fallback_line, 0), len(lines) - 1)
        text = lines[row]
        start = len(text) - len(text.lstrip())
        return Span(row, start, row, max(content_end(text), start))
    row = min(max(position.line - 1, 0), len(lines) - 1)
    text = lines[row]
    column = min(max(position.column - 1, 0), len(text))
    end = content_end(text, column)
    return Span(row, column, row, max(end, column))


def value_span(lines: list[str], key: Position) -> Span | None:
    """The span of the plain or quoted value written after the key at ``key`` on its line."""
    row = key.line - 1
    if not 0 <= row < len(lines):
        return None
    text = lines[row]
    colon = text.find(":", key.column - 1)
    if colon < 0:
        return None
    start = colon + 1
    while start < len(text) and text[start] in " \t":
        start += 1
    end = content_end(text, start)
    if end <= start or text[start] in "|>[{":
        return None
    return Span(row, start, row, end)


class LineIndex:
    """Converts character offsets of a text to (line, column) and back."""

    def __init__(self, text: str) -> None:
        self.starts = [0]
        for index, char in enumerate(text):
            if char == "\n":
                self.starts.append(index + 1)

    def position(self, offset: int) -> tuple[int, int]:
        line = bisect.bisect_right(self.starts, offset) - 1
        return line, offset - self.starts[line]

    def span(self, start: int, end: int) -> Span:
        return Span(*self.position(start), *self.position(end))
