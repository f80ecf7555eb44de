"""SARIF 2.1.0 check output, for CI code scanning to show findings inline.

What GitHub code scanning needs beyond the schema (microsoft/sarif-sdk, rules GH1001-GH1007):
every result has a location with a ``region.startLine`` (a document-level finding is shown at
the ``document:`` line, else line 1); URIs are relative to the project root (the config file's
folder, else the git root) through the ``%SRCROOT%`` base id, so they do not depend on the
folder reqtool ran from; and ``partialFingerprints`` name a finding by what it is, not by its
line, so an alert survives lines moving above it.
"""

from __future__ import annotations

import hashlib
import json
import re
from collections import Counter
from pathlib import Path
from typing import Any
from urllib.parse import quote

from reqtool import __version__
from reqtool.check.config import project_root
from reqtool.check.rules import RULES
from reqtool.check.runner import CheckResult
from reqtool.load.diagnostics import Finding, Position, Severity

SCHEMA = "https://json.schemastore.org/sarif-2.1.0.json"
SRCROOT = "%SRCROOT%"
FINGERPRINT = "reqtoolFinding/v1"
_LEVEL = {Severity.ERROR: "error", Severity.WARNING: "warning", Severity.INFO: "note"}
_RULE_INDEX = {name: index for index, name in enumerate(RULES)}
_NUMBER = re.compile(r"\d+(?:\.\d+)?(?:[eE][+-]?\d+)?")


class _Locator:
    """Turns the paths a check run shows (relative to the current folder) into URIs relative
    to the project root, and knows where each document's ``document:`` key is."""

    def __init__(self, result: CheckResult) -> None:
        near = Path(result.files[0]).resolve().parent if result.files else None
        self.root = project_root(result.config, near)
        self.document_line = {doc.file: doc.document_position for doc in result.loaded}

    def artifact(self, file: str) -> dict[str, Any]:
        """An ``artifactLocation``: a relative reference (RFC 3986) from ``%SRCROOT%``, or an
        absolute ``file:`` URI for a file outside the project."""
        path = Path(file).resolve()
        try:
            relative = path.relative_to(self.root)
        except ValueError:
            return {"uri": path.as_uri()}
        return {"uri": quote(relative.as_posix(), safe="/"), "uriBaseId": SRCROOT}

    def location(self, file: str, position: Position | None,
                 where: str | None = None) -> dict[str, Any]:
        at = position or self.document_line.get(file) or Position(1, 1)
        location: dict[str, Any] = {"physicalLocation": {
            "artifactLocation": self.artifact(file),
            "region": {"startLine": at.line, "startColumn": at.column},
        }}
        if where is not None:  # a Word paragraph or an Excel cell: no line in a binary file
            location["logicalLocations"] = [{"name": where, "fullyQualifiedName":
                                             f"{file}:{where}", "kind": "element"}]
        return location

    def base_ids(self) -> dict[str, Any]:
        return {SRCROOT: {
            "uri": self.root.as_uri().rstrip("/") + "/",
            "description": {"text": "The project root: the folder of the reqtool config "
                                    "file, else the git work tree."},
        }}


def _identity(finding: Finding, uri: str) -> str:
    """What a finding is, without where it is: rule, file, requirement and the message with
    its numbers blanked (a changed value is the same alert, a moved line too)."""
    return "\0".join((finding.rule, uri, finding.requirement or "",
                      _NUMBER.sub("#", finding.message)))


def _result(finding: Finding, locator: _Locator, fingerprint: str) -> dict[str, Any]:
    text = " ".join((finding.message, *finding.notes))
    if finding.requirement:
        text = f"{finding.requirement}: {text}"
    result: dict[str, Any] = {
        "ruleId": finding.rule,
        "ruleIndex": _RULE_INDEX[finding.rule],
        "level": _LEVEL[finding.severity],
        "message": {"text": text},
        "locations": [locator.location(finding.file, finding.position, finding.where)],
        "partialFingerprints": {FINGERPRINT: fingerprint},
    }
    properties: dict[str, Any] = dict(finding.data)
    if finding.requirement:
        properties["requirement"] = finding.requirement
    if properties:
        result["properties"] = properties
    return result


def _results(result: CheckResult, locator: _Locator) -> list[dict[str, Any]]:
    seen: Counter[str] = Counter()
    out = []
    for finding in result.findings:
        identity = _identity(finding, locator.artifact(finding.file)["uri"])
        seen[identity] += 1  # the same finding twice in one file: numbered in file order
        digest = hashlib.sha256(identity.encode("utf-8")).hexdigest()[:32]
        out.append(_result(finding, locator, f"{digest}:{seen[identity]}"))
    return out


def _display_name(rule: str) -> str:
    """A rule's ``name``: SARIF wants it different from the opaque ``id`` (multitool rule
    SARIF1001, which compares without case), so ``bandwidth-without-amplitude`` is named
    ``BandwidthWithoutAmplitude`` and a one-word id such as ``tbd`` is named ``TbdRule``."""
    name = "".join(part.capitalize() for part in rule.split("-"))
    return name if "-" in rule else f"{name}Rule"


def to_dict(result: CheckResult) -> dict[str, Any]:
    locator = _Locator(result)
    rules = [
        {"id": rule.name, "name": _display_name(rule.name),
         "shortDescription": {"text": rule.summary},
         "fullDescription": {"text": rule.doc},
         "defaultConfiguration": {"level": _LEVEL[rule.severity]},
         "help": {"text": rule.doc}}
        for rule in RULES.values()
    ]
    notifications = [
        {"level": "error", "message": {"text": error.message},
         "locations": [locator.location(error.file, error.position)]}
        for error in result.errors
    ]
    return {
        "$schema": SCHEMA,
        "version": "2.1.0",
        "runs": [{
            "tool": {"driver": {"name": "reqtool", "version": __version__,
                                "semanticVersion": __version__, "rules": rules}},
            "originalUriBaseIds": locator.base_ids(),
            "invocations": [{"executionSuccessful": not result.errors,
                             "toolExecutionNotifications": notifications}],
            "artifacts": [{"location": locator.artifact(file)} for file in result.files],
            "results": _results(result, locator),
            "columnKind": "unicodeCodePoints",
        }],
    }


def render(result: CheckResult, **_: Any) -> str:
    return json.dumps(to_dict(result), indent=2, ensure_ascii=False, allow_nan=False) + "\n"
