"""The prose of requirements as data: values read from ``kind: text`` requirements become
typed entries the physics rules check; typed requirements whose text says otherwise are
``text-field-mismatch``.
"""

from __future__ import annotations

from typing import Any

from pydantic import TypeAdapter, ValidationError

from reqtool.check.config import CheckConfig
from reqtool.check.rules import RULES
from reqtool.load.diagnostics import Finding
from reqtool.load.documents import Entry, LoadedDocument
from reqtool.load.model import AnyRequirement, DutyCycle, Requirement, TextRequirement
from reqtool.load.plural import counted
from reqtool.load.prose import ReadParameter, ReadValue, read_parameters
from reqtool.load.quantities import Quantity

_ADAPTER: TypeAdapter[AnyRequirement] = TypeAdapter(Requirement)
_OTHER = {"min": "max", "max": "min"}
_SENSE = {"min": "a lower bound (min)", "max": "an upper bound (max)"}


def text_data(entry: Entry, value: ReadValue | None = None,
              parameter: ReadParameter | None = None) -> dict[str, Any]:
    """Where in the text a prose finding is: character offsets, for locators of other
    sources (a Word paragraph) than YAML."""
    start, end = (value.start, value.end) if value else (
        (parameter.start, parameter.end) if parameter else (0, 0))
    return {"text_field": "text", "text_offset": start, "text_end": end}


def inferred_entries(doc: LoadedDocument, config: CheckConfig
                     ) -> tuple[list[Entry], list[Finding]]:
    """Typed entries read from the ``kind: text`` requirements, and the info findings that
    list them."""
    entries: list[Entry] = []
    findings: list[Finding] = []
    level = config.severity("inferred-from-text", RULES["inferred-from-text"].severity)
    for entry in doc.entries:
        req = entry.requirement
        if not isinstance(req, TextRequirement):
            continue
        read, unusable = [], []
        for parameter in read_parameters(req.text):
            data = {"id": req.id, "kind": parameter.kind, **parameter.fields(quantities=True)}
            try:
                typed = _ADAPTER.validate_python(data)
            except ValidationError as exc:
                reason = exc.errors()[0]["msg"]
                unusable.append(f'"{parameter.quote}" ({parameter.kind}): {reason}')
                continue
            entries.append(Entry(typed, entry.index, entry.text_position(parameter.start),
                                 entry.source, entry.section, parameter))
            read.append(parameter)
        if level is None or not (read or unusable):
            continue
        summary = "; ".join(f"{p.kind} {_fields_text(p)} from \"{p.quote}\"" for p in read)
        notes = tuple(f"Read but not complete enough to check: {u}." for u in unusable)
        first = read[0] if read else None
        findings.append(Finding(
            "inferred-from-text", level, doc.file,
            f"read from the text: {summary}" if read else "nothing checkable read from the text",
            requirement=req.id,
            position=entry.text_position(first.start) if first else entry.position,
            notes=notes,
            data={**text_data(entry, parameter=first),
                  "parameters": [{"kind": p.kind, "fields": p.fields(), "quote": p.quote,
                                  "text_offset": p.start, "text_end": p.end} for p in read]}))
    return entries, findings


def _fields_text(parameter: ReadParameter) -> str:
    fields = parameter.fields()
    if "points" in fields:
        return "points " + ", ".join(
            "{" + ", ".join(f"{k}: {v}" for k, v in point.items()) + "}"
            for point in fields["points"])
    return ", ".join(f"{k}: {v}" for k, v in fields.items())


def _differs(value: ReadValue, typed: Quantity) -> bool:
    assert value.quantity is not None
    if value.quantity.kind is not typed.kind:
        return True
    slack = value.digits_step + 1e-9 * max(1.0, abs(typed.value))
    return abs(value.quantity.value - typed.value) > slack


def field_mismatches(doc: LoadedDocument, config: CheckConfig) -> list[Finding]:
    """``text-field-mismatch`` for typed requirements whose text states other values."""
    level = config.severity("text-field-mismatch", RULES["text-field-mismatch"].severity)
    if level is None:
        return []
    findings: list[Finding] = []
    for entry in doc.entries:
        req = entry.requirement
        if isinstance(req, TextRequirement) or not req.text:
            continue
        stated: set[str] = set()
        for parameter in read_parameters(req.text):
            if parameter.kind != req.kind:
                continue
            for value in parameter.values:
                stated.add(value.field)
                problem = _mismatch(req, value)
                if problem is None:
                    continue
                message, field = problem
                findings.append(Finding(
                    "text-field-mismatch", level, doc.file,
                    f"the text says \"{req.text[value.start:value.end]}\" but {message}",
                    requirement=req.id, position=entry.text_position(value.start),
                    notes=(f"The field is at line {entry.field_position(field).line}. Correct "
                           "the text or the field: one of the two is stale.",),
                    data={**text_data(entry, value), "field": field}))
        for name in req.inferred:
            if name not in stated and not (name == "points" and stated):
                findings.append(Finding(
                    "text-field-mismatch", level, doc.file,
                    f"'{name}' is marked as inferred from the text, but the text no longer "
                    "states it.", requirement=req.id,
                    position=entry.field_position("inferred"),
                    notes=("Remove it from `inferred` if it is now typed on purpose, or "
                           "restore the text.",), data={"field": name}))
    return findings


def _mismatch(req: AnyRequirement, value: ReadValue) -> tuple[str, str] | None:
    """What is wrong with the field ``value`` speaks of, and the field's name."""
    field = value.field
    if field == "criterion":
        typed_criterion = getattr(req, "criterion", None)
        if typed_criterion is not None and typed_criterion not in (value.text, "both"):
            return f"criterion is '{typed_criterion}'", "criterion"
        return None
    assert value.quantity is not None
    if isinstance(req, DutyCycle):
        points = req.all_points()
        if value.point >= len(points):
            return (f"the requirement has {counted(len(points), 'duty-cycle point')}, the text "
                    f"{value.point + 1} or more"), "points" if req.points else "amplitude"
        typed = getattr(points[value.point], field, None)
        path = "points" if req.points else field
        if typed is not None and _differs(value, typed):
            return f"{field} is {typed}{_canonical(value.quantity, typed)}", path
        return None
    typed = getattr(req, field, None)
    if field in _OTHER:
        other = getattr(req, _OTHER[field], None)
        if typed is None and isinstance(other, Quantity):
            if value.explicit:
                return (f"the text states {_SENSE[field]} and the fields {_SENSE[_OTHER[field]]}"
                        f" ({_OTHER[field]}: {other})", _OTHER[field])
            if _differs(value, other):
                return (f"{_OTHER[field]} is {other}{_canonical(value.quantity, other)}",
                        _OTHER[field])
            return None
    if isinstance(typed, Quantity) and _differs(value, typed):
        return f"{field} is {typed}{_canonical(value.quantity, typed)}", field
    return None


def _canonical(read: Quantity, typed: Quantity) -> str:
    """Both values in the canonical unit when the units differ: '(10 Hz against 9.5 Hz)'."""
    if read.unit == typed.unit:
        return ""
    return f" ({read.show()} in the text, {typed.show()} in the field)"
