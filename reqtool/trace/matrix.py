"""The traceability matrix: requirements x verification artifacts, with verdicts, and the
parent -> child coverage of ``derived_from`` links (orphans, childless parents)."""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field

from reqtool.check.rules import RULES
from reqtool.load.diagnostics import Finding
from reqtool.verify.runner import VerificationResult

TOP_LEVEL_KINDS = ("controllability",)
TOP_LEVEL_TAG = "system"


@dataclass(slots=True)
class MatrixRow:
    requirement: str
    file: str
    kind: str
    title: str | None
    verdict: str
    cells: dict[str, str]  # artifact label -> link status (pass, fail, pending, error)
    details: dict[str, str]  # artifact label -> the numbers behind the status
    parents: list[str]
    children: list[str]


@dataclass(slots=True)
class Coverage:
    """A parent requirement and how far its children are verified."""

    parent: str
    children: list[str]
    verified_children: int
    covered: bool


@dataclass(slots=True)
class TraceabilityMatrix:
    columns: list[str]
    rows: list[MatrixRow]
    coverage: list[Coverage]
    counts: Counter[str]
    findings: list[Finding] = field(default_factory=list)


def column_label(method: str, artifact: str | None) -> str:
    return artifact if artifact else f"({method})"


def is_top_level(kind: str, tags: list[str]) -> bool:
    return kind in TOP_LEVEL_KINDS or TOP_LEVEL_TAG in tags


def build_matrix(result: VerificationResult) -> TraceabilityMatrix:
    """Build the matrix and report orphans and childless parents as findings."""
    columns: set[str] = set()
    rows: list[MatrixRow] = []
    by_id = {v.id: v for v in result.verdicts}
    for verdict in result.verdicts:
        cells: dict[str, str] = {}
        details: dict[str, str] = {}
        for link in verdict.links:
            label = column_label(link.method, link.artifact)
            columns.add(label)
            previous = cells.get(label)
            cells[label] = link.status if previous in (None, "pass") else previous
            details[label] = "; ".join(filter(None, (details.get(label), link.detail)))
        rows.append(MatrixRow(verdict.id, verdict.file, verdict.kind, verdict.title,
                              verdict.verdict, cells, details, verdict.parents,
                              verdict.children))
    coverage = []
    for verdict in result.verdicts:
        if verdict.children:
            done = sum(1 for c in verdict.children if by_id[c].verdict == "verified")
            coverage.append(Coverage(verdict.id, list(verdict.children), done,
                                     done == len(verdict.children)))
    matrix = TraceabilityMatrix(sorted(columns), rows, coverage, result.counts())
    derived_files = {v.file for v in result.verdicts if v.parents}
    config = result.check.config
    for verdict in result.verdicts:
        entry = verdict.entry
        tags = list(entry.requirement.tags) if entry else []
        top = is_top_level(verdict.kind, tags)
        rule, message = None, ""
        if top and not verdict.children:
            rule = "childless-parent"
            message = ("top-level requirement with no requirement derived from it; derive "
                       "the actuator requirements from it (`derived_from`)")
        elif (verdict.file in derived_files and not top and not verdict.parents
              and not verdict.children):
            rule = "orphan-requirement"
            message = ("no parent and no child: link it to the requirement it derives from "
                       "(`derived_from`), or tag it `system` if it is a top-level requirement")
        if rule is None:
            continue
        level = config.severity(rule, RULES[rule].severity)
        if level is not None:
            matrix.findings.append(Finding(rule, level, verdict.file, message,
                                           requirement=verdict.id,
                                           position=entry.position if entry else None))
    return matrix
