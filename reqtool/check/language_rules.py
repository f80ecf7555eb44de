"""Language rules on the text of requirements (INCOSE Guide to Writing Requirements,
ISO/IEC/IEEE 29148): vague terms, escape clauses, open-ended clauses, combinators,
placeholders, statements without or with several *shall*, numbers without units.

Each finding is located at its word: the line and column inside the YAML string (block
and quoted scalars included), with the character offsets in ``data`` for other sources.
The word lists are data files (``reqtool/check/vocabulary/<rule>.txt``); a project adds
its own words in its config (``[vocabulary] vague-term = ["nominal"]``).
"""

from __future__ import annotations

import functools
import re
from importlib import resources
from typing import Any

from reqtool.check.config import VOCABULARY_RULES, CheckConfig
from reqtool.check.rules import RULES
from reqtool.load.diagnostics import Finding, Severity
from reqtool.load.documents import Entry, LoadedDocument
from reqtool.load.prose import read_prose

_SHALL = re.compile(r"\b(?:shall|must)\b", re.I)
_HINTS = {
    "vague-term": "state the measurable value it stands for (INCOSE GtWR R7)",
    "escape-clause": "state the condition under which it applies, or drop it (INCOSE GtWR R8)",
    "open-ended": "close the list: name every item (INCOSE GtWR R9)",
    "combinator": "write one requirement per thought or condition (INCOSE GtWR R19)",
    "tbd": "the requirement is not complete until the value is given (ISO/IEC/IEEE 29148)",
}
_LABELS = {"vague-term": "vague term", "escape-clause": "escape clause",
           "open-ended": "open-ended clause", "combinator": "combinator",
           "tbd": "placeholder"}


def vocabulary(rule: str) -> tuple[str, ...]:
    """The words of ``rule`` shipped with reqtool (``vocabulary/<rule>.txt``)."""
    text = resources.files("reqtool.check").joinpath(f"vocabulary/{rule}.txt").read_text(
        encoding="utf-8")
    return tuple(line.strip() for line in text.splitlines()
                 if line.strip() and not line.lstrip().startswith("#"))


def _key(phrase: str) -> str:
    return " ".join(phrase.lower().split())


@functools.lru_cache(maxsize=16)
def _matcher(extra: tuple[tuple[str, tuple[str, ...]], ...]
             ) -> tuple[re.Pattern[str], dict[str, str]]:
    """One pattern over every phrase of every rule, longest first (so that "where
    appropriate" is one escape clause, not also the vague "appropriate"), and the rule of
    each phrase."""
    rule_of: dict[str, str] = {}
    added = dict(extra)
    for rule in VOCABULARY_RULES:
        for phrase in (*vocabulary(rule), *added.get(rule, ())):
            rule_of.setdefault(_key(phrase), rule)
    body = _trie(sorted(rule_of))
    return re.compile(rf"(?<![\w/-])(?:{body})(?![\w/]|-\w)", re.I), rule_of


def _trie(phrases: list[str]) -> str:
    """One regular expression for many phrases, their common prefixes factored out (much
    faster than a flat alternation); a longer phrase is tried before its prefix."""
    root: dict[str, Any] = {}
    for phrase in phrases:
        node = root
        for char in phrase:
            node = node.setdefault(char, {})
        node[""] = {}

    def emit(node: dict[str, Any]) -> str:
        branches = [(r"\s+" if char == " " else re.escape(char)) + emit(child)
                    for char, child in sorted(node.items()) if char]
        if not branches:
            return ""
        body = branches[0] if len(branches) == 1 else "(?:" + "|".join(branches) + ")"
        return f"(?:{body})?" if "" in node else body

    return emit(root)


def check_language(doc: LoadedDocument, config: CheckConfig) -> list[Finding]:
    """The language findings of every requirement text of ``doc``."""
    pattern, rule_of = _matcher(tuple(sorted(config.vocabulary.items())))
    levels = {name: config.severity(name, RULES[name].severity) for name in
              (*VOCABULARY_RULES, "no-shall", "multiple-shall", "missing-unit")}
    findings: list[Finding] = []
    for entry in doc.entries:
        text = entry.requirement.text
        if not text:
            continue
        for match in pattern.finditer(text):
            rule = rule_of.get(_key(match[0]))
            if rule is None or levels[rule] is None:
                continue
            _emit(findings, doc, entry, rule, levels, match.start(), match.end(),
                  f"{_LABELS[rule]} \"{match[0]}\": {_HINTS[rule]}.")
        shalls = list(_SHALL.finditer(text))
        if not shalls:
            _emit(findings, doc, entry, "no-shall", levels, 0, 0,
                  "the text has no 'shall' or 'must': it is not a requirement statement.",
                  ("Write it as \"The <subject> shall <verb> <value>\", or move a description "
                   "to `rationale`.",))
        elif len(shalls) > 1:
            second = shalls[1]
            _emit(findings, doc, entry, "multiple-shall", levels, second.start(), second.end(),
                  f"{len(shalls)} '{shalls[0][0].lower()}' in one statement: more than one "
                  "requirement (INCOSE GtWR R18).",
                  ("Split the text into one requirement per 'shall'.",))
        for bare in read_prose(text).bare_numbers:
            _emit(findings, doc, entry, "missing-unit", levels, bare.start, bare.end,
                  f"\"{text[bare.start:bare.end]}\" has no unit; write the unit of the "
                  f"{bare.kind.replace('_', ' ')} (INCOSE GtWR R6).")
    return findings


def _emit(findings: list[Finding], doc: LoadedDocument, entry: Entry, rule: str,
          levels: dict[str, Severity | None], start: int, end: int, message: str,
          notes: tuple[str, ...] = ()) -> None:
    level = levels[rule]
    if level is None:
        return
    findings.append(Finding(
        rule, level, doc.file, message,
        requirement=entry.requirement.id, position=entry.text_position(start), notes=notes,
        data={"text_field": "text", "text_offset": start, "text_end": end,
              "words": entry.requirement.text[start:end] if entry.requirement.text else ""}))

