"""SARIF 2.1.0 check output, for CI code scanning to show findings inline."""

from __future__ import annotations

import json
from pathlib import PurePath
from typing import Any
from urllib.parse import quote

from reqtool import __version__
from reqtool.check.rules import RULES
from reqtool.check.runner import CheckResult
from reqtool.load.diagnostics import Finding, Severity

SCHEMA = "https://json.schemastore.org/sarif-2.1.0.json"
_LEVEL = {Severity.ERROR: "error", Severity.WARNING: "warning", Severity.INFO: "note"}
_RULE_INDEX = {name: index for index, name in enumerate(RULES)}


def _uri(file: str) -> str:
    """A relative URI reference (RFC 3986): ``my spec.yaml`` becomes ``my%20spec.yaml``."""
    return quote(PurePath(file).as_posix(), safe="/")


def _location(file: str, line: int | None, column: int | None,
              where: str | None = None) -> dict[str, Any]:
    physical: dict[str, Any] = {"artifactLocation": {"uri": _uri(file)}}
    if line is not None:
        physical["region"] = {"startLine": line, "startColumn": column or 1}
    location: dict[str, Any] = {"physicalLocation": physical}
    if where is not None:  # a Word paragraph or an Excel cell: no line in a binary file
        location["logicalLocations"] = [{"name": where, "fullyQualifiedName":
                                         f"{file}:{where}", "kind": "element"}]
    return location


def _result(finding: Finding) -> dict[str, Any]:
    text = " ".join((finding.message, *finding.notes))
    if finding.requirement:
        text = f"{finding.requirement}: {text}"
    result: dict[str, Any] = {
        "ruleId": finding.rule,
        "ruleIndex": _RULE_INDEX[finding.rule],
        "level": _LEVEL[finding.severity],
        "message": {"text": text},
        "locations": [_location(finding.file, finding.line, finding.column, finding.where)],
    }
    properties: dict[str, Any] = dict(finding.data)
    if finding.requirement:
        properties["requirement"] = finding.requirement
    if properties:
        result["properties"] = properties
    return result


def to_dict(result: CheckResult) -> dict[str, Any]:
    rules = [
        {"id": rule.name, "name": rule.name,
         "shortDescription": {"text": rule.summary},
         "fullDescription": {"text": rule.doc},
         "defaultConfiguration": {"level": _LEVEL[rule.severity]},
         "help": {"text": rule.doc}}
        for rule in RULES.values()
    ]
    notifications = [
        {"level": "error", "message": {"text": error.message},
         "locations": [_location(error.file, error.position.line if error.position else None,
                                 error.position.column if error.position else None)]}
        for error in result.errors
    ]
    return {
        "$schema": SCHEMA,
        "version": "2.1.0",
        "runs": [{
            "tool": {"driver": {"name": "reqtool", "version": __version__,
                                "semanticVersion": __version__, "rules": rules}},
            "invocations": [{"executionSuccessful": not result.errors,
                             "toolExecutionNotifications": notifications}],
            "artifacts": [{"location": {"uri": _uri(file)}} for file in result.files],
            "results": [_result(f) for f in result.findings],
        }],
    }


def render(result: CheckResult, **_: Any) -> str:
    return json.dumps(to_dict(result), indent=2, ensure_ascii=False, allow_nan=False) + "\n"
