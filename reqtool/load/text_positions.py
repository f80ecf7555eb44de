"""Where each character of a YAML string value is written in its file.

A finding about a word of a requirement's text (a vague term, a value read from the prose)
is located at that word: line and column in the file, not the start of the value. YAML
changes a string between the file and the value: quotes and escapes (``''``, ``\\"``,
``\\n``), indentation of block scalars (``|``, ``>``), line folding (a line break becomes a
space, an empty line a line break). ``value_positions`` re-scans the scalar's source with
the rules of its style, character by character, and keeps the source index of each
character of the value. The result is checked against the value libyaml produced: if the
two differ (a construct this scanner does not model), it returns None and callers fall
back to the position of the value itself. Offsets are in characters (Python ``str``).
"""

from __future__ import annotations

from dataclasses import dataclass

_BLANK = " \t"
_ESCAPES = {
    "0": "\0", "a": "\a", "b": "\b", "t": "\t", "\t": "\t", "n": "\n", "v": "\v", "f": "\f",
    "r": "\r", "e": "\x1b", " ": " ", '"': '"', "/": "/", "\\": "\\", "N": "\x85",
    "_": "\xa0", "L": "\u2028", "P": "\u2029",
}
_HEX_ESCAPES = {"x": 2, "u": 4, "U": 8}


@dataclass(frozen=True, slots=True)
class ScalarSpan:
    """Where a string scalar is written: source indices of its first and past-last
    characters (quotes and block indicators included) and its YAML style:
    ``""`` plain, ``"'"``, ``'"'``, ``"|"`` or ``">"``."""

    start: int
    end: int
    style: str


def value_positions(source: str, span: ScalarSpan, value: str) -> list[int] | None:
    """The source index of every character of ``value`` (len(value) items), or None."""
    try:
        if span.style in ("|", ">"):
            found = _block(source, span, value)
        elif span.style in ("'", '"'):
            found = _flow(source, span.start + 1, span.end - 1, span.style)
        else:
            found = _flow(source, span.start, span.end, "")
    except IndexError:
        return None
    if found is None or found[0] != value:
        return None
    return found[1]


def _lines(source: str, start: int, end: int) -> list[tuple[int, int]]:
    """(start, end) source indices of each line in [start, end), without the break."""
    lines: list[tuple[int, int]] = []
    at = start
    while True:
        brk = source.find("\n", at, end)
        if brk < 0:
            lines.append((at, end))
            return lines
        stop = brk - 1 if brk > at and source[brk - 1] == "\r" else brk
        lines.append((at, stop))
        at = brk + 1


def _flow(source: str, start: int, end: int, quote: str) -> tuple[str, list[int]] | None:
    """Plain, single- and double-quoted scalars: escapes and line folding."""
    chars: list[str] = []
    where: list[int] = []
    lines = _lines(source, start, end)
    breaks = 0
    join = False  # the previous line ended in an escaped line break
    for number, (a, b) in enumerate(lines):
        last = number == len(lines) - 1
        if number > 0:
            while a < b and source[a] in _BLANK:
                a += 1
        if not last or quote == "":
            while b > a and source[b - 1] in _BLANK and not (
                    quote == '"' and b - 2 >= a and source[b - 2] == "\\"):
                b -= 1
        if number > 0 and a == b and not last:
            breaks += 1
            continue
        if number > 0 and not join:
            chars.extend(" " if breaks == 0 else "\n" * breaks)
            where.extend([a] * max(breaks, 1))
        join = False
        breaks = 0
        segment = source[a:b]
        if quote == "" or (quote == "'" and "'" not in segment) or (
                quote == '"' and "\\" not in segment):
            chars.append(segment)  # nothing to unescape on this line
            where.extend(range(a, b))
            continue
        i = a
        while i < b:
            c = source[i]
            if quote == "'" and c == "'" and i + 1 < b and source[i + 1] == "'":
                chars.append("'")
                where.append(i)
                i += 2
            elif quote == '"' and c == "\\":
                if i + 1 >= b:  # an escaped line break: join without a space
                    join = True
                    break
                code = source[i + 1]
                if code in _HEX_ESCAPES:
                    width = _HEX_ESCAPES[code]
                    chars.append(chr(int(source[i + 2:i + 2 + width], 16)))
                    where.append(i)
                    i += 2 + width
                elif code in _ESCAPES:
                    chars.append(_ESCAPES[code])
                    where.append(i)
                    i += 2
                else:
                    return None
            else:
                chars.append(c)
                where.append(i)
                i += 1
    return "".join(chars), where


def _block(source: str, span: ScalarSpan, value: str) -> tuple[str, list[int]] | None:
    """Literal and folded block scalars, following libyaml's scanner."""
    header_end = source.find("\n", span.start, max(span.end, span.start + 1))
    if header_end < 0:
        return ("", []) if span.end <= span.start + 8 else None
    header = source[span.start + 1:header_end].split("#", 1)[0].strip()
    chomp = "+" if "+" in header else "-" if "-" in header else ""
    lines = _lines(source, header_end + 1, span.end)
    if lines and lines[-1][0] == lines[-1][1] and span.end > 0 and source[span.end - 1] == "\n":
        lines.pop()  # the end mark is at the start of the next line
    content = [(a, b) for a, b in lines if source[a:b].strip(" ")]
    first = (len(source[content[0][0]:content[0][1]])
             - len(source[content[0][0]:content[0][1]].lstrip(" "))) if content else 0
    candidates = [first, *range(first - 1, -1, -1)]
    for indent in candidates:
        result = _block_with(source, lines, indent, span.style == ">", chomp)
        if result is not None and result[0] == value:
            return result
    return None


def _block_with(source: str, lines: list[tuple[int, int]], indent: int, folded: bool,
                chomp: str) -> tuple[str, list[int]] | None:
    chars: list[str] = []
    where: list[int] = []
    leading_break: list[int] = []  # source index of the break, if any
    trailing: list[int] = []
    leading_blank = False
    started = False
    for a, b in lines:
        text = source[a:b]
        if len(text) <= indent and not text.strip(" "):
            trailing.append(b)  # an empty line
            continue
        if text[:indent].strip(" "):
            return None  # a content line less indented than the block
        content_start = a + indent
        trailing_blank = source[content_start] in _BLANK
        if started and folded and leading_break and not leading_blank and not trailing_blank:
            if not trailing:
                chars.append(" ")
                where.append(leading_break[0])
            leading_break = []
        else:
            chars.extend("\n" * len(leading_break))
            where.extend(leading_break)
            leading_break = []
        chars.extend("\n" * len(trailing))
        where.extend(trailing)
        trailing = []
        leading_blank = trailing_blank
        chars.append(source[content_start:b])
        where.extend(range(content_start, b))
        leading_break = [b]
        started = True
    if chomp != "-":
        chars.extend("\n" * len(leading_break))
        where.extend(leading_break)
    if chomp == "+":
        chars.extend("\n" * len(trailing))
        where.extend(trailing)
    return "".join(chars), where
