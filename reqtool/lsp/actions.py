"""Code actions: the findings' own suggestions as minimal text edits.

Each edit replaces or inserts only the characters it is about (located by the YAML parser's
positions), so comments, key order, quoting and layout stay as they were: the suggested
amplitude of ``bandwidth-without-amplitude`` and ``bandwidth-exceeds-slew-rate``, the
closest field, kind or id of ``unknown-field``, an unknown kind and ``unknown-link``, and the
unit spellings of ``reqtool check --fix`` (``reqtool.exchange.unit_fix``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from reqtool.exchange.unit_fix import find_text_fixes
from reqtool.load.diagnostics import Finding, Position, SourceError
from reqtool.load.plural import counted
from reqtool.lsp.project import FileState
from reqtool.lsp.text_spans import LineIndex, Span, position_span, value_span


@dataclass(frozen=True, slots=True)
class Edit:
    span: Span
    new_text: str


@dataclass(slots=True)
class Action:
    """One code action: a title, its edits, and the finding it resolves (if any)."""

    title: str
    edits: list[Edit]
    finding: Finding | None = None
    preferred: bool = False
    fix_all: bool = False
    notes: list[str] = field(default_factory=list)


def _add_amplitude(state: FileState, finding: Finding, amplitude: str) -> Action | None:
    if state.yaml is None or state.doc is None:
        return None
    entry = next((e for e in state.doc.entries if e.requirement.id == finding.requirement), None)
    if entry is None:
        return None
    key = state.yaml.positions.get(("requirements", entry.index, "min"))
    lines = state.lines
    if key is None or value_span(lines, key) is None:
        return None  # a flow mapping or a block scalar: no safe place for a new line
    row = key.line - 1
    text = lines[row]
    if "{" in text[:key.column - 1]:
        return None
    indent = " " * (key.column - 1)
    new_line = f"{indent}amplitude: {amplitude}"
    if row + 1 < len(lines):
        edit = Edit(Span(row + 1, 0, row + 1, 0), new_line + "\n")
    else:
        edit = Edit(Span(row, len(text), row, len(text)), "\n" + new_line)
    return Action(f"Add the suggested amplitude: {amplitude}", [edit], finding, preferred=True)


def _replace_value(state: FileState, finding: Finding, new: str, title: str) -> Action | None:
    if finding.position is None:
        return None
    span = value_span(state.lines, finding.position)
    if span is None:
        return None
    return Action(title, [Edit(span, new)], finding, preferred=True)


def _rename(state: FileState, finding: Finding, old: str, new: str, title: str
            ) -> Action | None:
    if finding.position is None:
        return None
    lines = state.lines
    row, column = finding.position.line - 1, finding.position.column - 1
    if not 0 <= row < len(lines):
        return None
    text = lines[row]
    if text[column:column + 1] in ("'", '"'):
        column += 1
    if text[column:column + len(old)] != old:
        return None
    span = Span(row, column, row, column + len(old))
    return Action(title, [Edit(span, new)], finding, preferred=True)


def finding_action(state: FileState, finding: Finding) -> Action | None:
    """The edit a finding suggests, or None when it suggests none."""
    data = finding.data
    suggestion = data.get("suggestion")
    if finding.rule == "bandwidth-without-amplitude" and data.get("suggested_amplitude"):
        return _add_amplitude(state, finding, str(data["suggested_amplitude"]))
    if finding.rule == "bandwidth-exceeds-slew-rate" and data.get("suggested_amplitude"):
        amplitude = str(data["suggested_amplitude"])
        return _replace_value(state, finding, amplitude,
                              f"Lower the amplitude to the reachable {amplitude}")
    if not isinstance(suggestion, str):
        return None
    if finding.rule == "unknown-field" and isinstance(data.get("field"), str):
        return _rename(state, finding, data["field"], suggestion,
                       f"Rename '{data['field']}' to '{suggestion}'")
    if finding.rule == "unknown-link" and isinstance(data.get("link"), str):
        return _rename(state, finding, data["link"], suggestion,
                       f"Derive from '{suggestion}' instead of '{data['link']}'")
    if finding.rule == "invalid-value" and isinstance(data.get("kind"), str):
        return _kind_action(state, finding, data["kind"], suggestion)
    return None


def _kind_action(state: FileState, finding: Finding, old: str, new: str) -> Action | None:
    if finding.position is None:
        return None
    span = value_span(state.lines, finding.position)
    if span is None:
        return None
    at = Finding(finding.rule, finding.severity, finding.file, finding.message,
                 position=Position(span.line + 1, span.column + 1))
    action = _rename(state, at, old, new, f"Change kind '{old}' to '{new}'")
    if action is not None:
        action.finding = finding
    return action


def unit_actions(state: FileState, first_line: int, last_line: int) -> list[Action]:
    """``check --fix``'s unit spellings on the lines asked for, and all of them at once."""
    try:
        fixes = find_text_fixes(state.text, state.display, state.path)
    except SourceError:
        return []
    if not fixes.fixes:
        return []
    index = LineIndex(state.text)
    edits = [(fix, Edit(index.span(fix.start, fix.end), fix.new)) for fix in fixes.fixes]
    actions = [Action(f"Write '{fix.old}' as '{fix.new.strip(chr(39) + chr(34))}'", [edit],
                      preferred=True)
               for fix, edit in edits if edit.span.touches(first_line, last_line)]
    if len(edits) > 1 or not actions:
        spellings = counted(len(edits), "unit spelling")
        every = "all " if len(edits) > 1 else ""
        actions.append(Action(f"Normalise {every}{spellings} of the file",
                              [edit for _, edit in edits], fix_all=True))
    return actions


def code_actions(state: FileState, findings: list[Finding], first_line: int,
                 last_line: int) -> list[Action]:
    """Every action for the 0-based lines ``first_line``..``last_line``."""
    lines = state.lines
    actions = []
    for finding in findings:
        span = position_span(lines, finding.position)
        if finding.position is None or not span.touches(first_line, last_line):
            continue
        action = finding_action(state, finding)
        if action is not None:
            actions.append(action)
    return actions + unit_actions(state, first_line, last_line)
