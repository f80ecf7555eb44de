"""Project-wide rules: ids unique across all documents, links that resolve, no cycles."""

from __future__ import annotations

import difflib
from collections.abc import Iterable
from typing import Any

from reqtool.check.config import CheckConfig
from reqtool.check.rules import RULES
from reqtool.load.diagnostics import Finding
from reqtool.load.documents import DeclaredId, LoadedDocument


def check_project(documents: Iterable[LoadedDocument], config: CheckConfig) -> list[Finding]:
    """``duplicate-id``, ``unknown-link`` and ``derivation-cycle`` over every document."""
    findings: list[Finding] = []

    def emit(rule: str, decl: DeclaredId, message: str, position: object = None,
             notes: tuple[str, ...] = (), data: dict[str, Any] | None = None) -> None:
        level = config.severity(rule, RULES[rule].severity)
        if level is not None:
            findings.append(Finding(rule, level, decl.file, message, requirement=decl.id,
                                    position=position or decl.position,  # type: ignore[arg-type]
                                    notes=notes, data=data or {}))

    first: dict[str, DeclaredId] = {}
    declared: list[DeclaredId] = [d for doc in documents for d in doc.ids]
    for decl in declared:
        seen = first.get(decl.id)
        if seen is None:
            first[decl.id] = decl
            continue
        emit("duplicate-id", decl,
             f"id '{decl.id}' is already used at {seen.file}:{seen.position.line}:"
             f"{seen.position.column}; ids are unique across the project.")
    for decl in first.values():
        for parent, position in decl.parents:
            if parent == decl.id:
                emit("derivation-cycle", decl, f"{decl.id} is derived from itself.", position)
            elif parent not in first:
                close = difflib.get_close_matches(parent, [i for i in first if i != decl.id], n=1)
                hint = f"did you mean '{close[0]}'?" if close else \
                    "check the id, or include its document in the checked paths"
                emit("unknown-link", decl,
                     f"derived_from '{parent}' names no requirement of the project; {hint}",
                     position, data={"link": parent, **({"suggestion": close[0]} if close
                                                         else {})})
    for cycle in _cycles({d.id: [p for p, _ in d.parents if p in first and p != d.id]
                          for d in first.values()}):
        decl = first[cycle[0]]
        emit("derivation-cycle", decl,
             f"derived_from links form a cycle: {' -> '.join([*cycle, cycle[0]])}.",
             notes=("Break the cycle: a parent cannot derive from its own child.",))
    return findings


def _cycles(graph: dict[str, list[str]]) -> list[list[str]]:
    """Each elementary cycle found by an iterative depth-first search, reported once."""
    colour: dict[str, int] = {}
    found: list[list[str]] = []
    for start in graph:
        if colour.get(start):
            continue
        stack: list[tuple[str, int]] = [(start, 0)]
        path: list[str] = []
        while stack:
            node, index = stack.pop()
            if index == 0:
                colour[node] = 1
                path.append(node)
            children = graph.get(node, [])
            if index < len(children):
                stack.append((node, index + 1))
                child = children[index]
                state = colour.get(child, 0)
                if state == 0:
                    stack.append((child, 0))
                elif state == 1:
                    found.append(path[path.index(child):])
            else:
                colour[node] = 2
                path.pop()
    return found
