"""The checks GitHub code scanning's ingestion applies to a SARIF file, as the SARIF
multitool's validation rules state them (``sarif validate --rule-kinds Ghas``).

The multitool itself runs in ``test_sarif_multitool.py`` (from npm, about 50 s with its
install); these restatements are the fast check that the other tests use, and that test holds
them against the real tool. Each rule is restated from its source, microsoft/sarif-sdk at
commit a4dbd243d9586b7d60b5ea21841d991e73b36f3b (MIT licence):
``src/Sarif.Multitool.Library/Rules/<rule>.cs``. The rules GitHub's policy file enables
(``policies/github.config.xml``: GH1001-GH1007 as errors) and the "Ghas" rule kind's
GH1011-GH1018 and GH2012 (their shared logic is in ``Base1011``-``Base1018``, ``Base2012``) are
all here; so is SARIF1004 (``ExpressUriBaseIdsCorrectly``), which governs the ``uriBaseId`` and
``originalUriBaseIds`` that reqtool writes. SARIF2007 applies only with
``versionControlProvenance``, which reqtool does not write.

Each check returns ``"RULE pointer: what is wrong"`` lines; an empty list is a pass.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterator
from typing import Any

_SCHEME = re.compile(r"^[A-Za-z][A-Za-z0-9+.\-]*:")

Json = dict[str, Any]


def _absolute(uri: str) -> bool:
    """.NET's ``Uri.IsAbsoluteUri`` for the URIs at stake: a scheme makes it absolute."""
    return bool(_SCHEME.match(uri))


def _results(log: Json) -> Iterator[tuple[Json, Json, str]]:
    for r, run in enumerate(log.get("runs") or []):
        for i, result in enumerate(run.get("results") or []):
            yield run, result, f"/runs/{r}/results/{i}"


def _locations(result: Json, pointer: str) -> Iterator[tuple[Json, str]]:
    for key in ("locations", "relatedLocations"):
        for i, location in enumerate(result.get(key) or []):
            yield location, f"{pointer}/{key}/{i}"


def gh1001_provide_required_location_properties(log: Json) -> list[str]:
    """GH1001: a result needs a non-empty ``locations``; every location (related ones too)
    needs ``physicalLocation.artifactLocation.uri``."""
    out = []
    for _, result, pointer in _results(log):
        if "locations" not in result:
            out.append(f"GH1001 {pointer}: no 'locations'")
        elif not result["locations"]:
            out.append(f"GH1001 {pointer}/locations: empty")
        for location, at in _locations(result, pointer):
            physical = location.get("physicalLocation")
            if physical is None:
                out.append(f"GH1001 {at}: no 'physicalLocation'")
            elif physical.get("artifactLocation") is None:
                out.append(f"GH1001 {at}/physicalLocation: no 'artifactLocation'")
            elif physical["artifactLocation"].get("uri") is None:
                out.append(f"GH1001 {at}/physicalLocation/artifactLocation: no 'uri'")
    return out


def gh1002_inline_thread_flow_locations(log: Json) -> list[str]:
    """GH1002: thread flow locations are inline, never an ``index`` into the run's array."""
    out = []
    for _, result, pointer in _results(log):
        for c, flow in enumerate(result.get("codeFlows") or []):
            for t, thread in enumerate(flow.get("threadFlows") or []):
                for k, location in enumerate(thread.get("locations") or []):
                    if location.get("index", -1) >= 0:
                        out.append(f"GH1002 {pointer}/codeFlows/{c}/threadFlows/{t}/locations/"
                                   f"{k}/index: refers to run.threadFlowLocations")
    return out


def gh1003_provide_required_region_properties(log: Json) -> list[str]:
    """GH1003: every result location's ``physicalLocation`` has a ``region`` with a
    ``startLine`` (the multitool reads an absent one as 0)."""
    out = []
    for _, result, pointer in _results(log):
        for i, location in enumerate(result.get("locations") or []):
            physical = location.get("physicalLocation")
            if physical is None:
                continue  # GH1001's
            at = f"{pointer}/locations/{i}/physicalLocation"
            if physical.get("region") is None:
                out.append(f"GH1003 {at}: no 'region'")
            elif not physical["region"].get("startLine"):
                out.append(f"GH1003 {at}/region: no 'startLine'")
    return out


# GH1004's default limits (s_arraySizeLimitDictionary): GitHub shows no more than these.
GH1004_LIMITS = {"runs": 5, "rules": 1000, "results": 1000, "locations": 10,
                 "codeFlows": 100, "threadFlowLocations": 100}


def gh1004_review_arrays_that_exceed_configurable_defaults(log: Json) -> list[str]:
    """GH1004: runs per log, rules and results per run, locations and code flows per result,
    and locations per thread flow stay within GitHub's default limits."""
    out = []

    def check(items: list[Any] | None, limit: str, pointer: str) -> None:
        if items is not None and len(items) > GH1004_LIMITS[limit]:
            out.append(f"GH1004 {pointer}: {len(items)} elements, over the default limit of "
                       f"{GH1004_LIMITS[limit]}")

    check(log.get("runs"), "runs", "/runs")
    for r, run in enumerate(log.get("runs") or []):
        check(run.get("tool", {}).get("driver", {}).get("rules"), "rules",
              f"/runs/{r}/tool/driver/rules")
        check(run.get("results"), "results", f"/runs/{r}/results")
    for _, result, pointer in _results(log):
        check(result.get("locations"), "locations", f"{pointer}/locations")
        check(result.get("codeFlows"), "codeFlows", f"{pointer}/codeFlows")
        for c, flow in enumerate(result.get("codeFlows") or []):
            for t, thread in enumerate(flow.get("threadFlows") or []):
                check(thread.get("locations"), "threadFlowLocations",
                      f"{pointer}/codeFlows/{c}/threadFlows/{t}/locations")
    return out


def _working_directories(run: Json) -> list[str]:
    return [invocation["workingDirectory"]["uri"]
            for invocation in run.get("invocations") or []
            if (invocation.get("workingDirectory") or {}).get("uri")]


def gh1005_locations_must_be_relative_uris_or_file_paths(log: Json) -> list[str]:
    """GH1005: a location URI is a relative reference or a ``file:`` URI (or lies under an
    invocation's working directory)."""
    out = []
    for run, result, pointer in _results(log):
        for location, at in _locations(result, pointer):
            uri = ((location.get("physicalLocation") or {}).get("artifactLocation") or {}).get(
                "uri")
            if uri is None or not _absolute(uri) or uri.lower().startswith("file:"):
                continue
            if any(uri.lower().startswith(wd.lower()) for wd in _working_directories(run)):
                continue
            out.append(f"GH1005 {at}/physicalLocation/artifactLocation/uri: '{uri}' is not a "
                       "file path")
    return out


def gh1006_provide_checkout_path(log: Json) -> list[str]:
    """GH1006: an absolute ``file:`` location URI must lie under an invocation's
    ``workingDirectory`` (GitHub's "checkout path"), else GitHub rejects the file."""
    out = []
    for run, result, pointer in _results(log):
        for location, at in _locations(result, pointer):
            uri = ((location.get("physicalLocation") or {}).get("artifactLocation") or {}).get(
                "uri")
            if uri is None or not uri.lower().startswith("file:"):
                continue
            bases = [wd if wd.endswith("/") else wd + "/" for wd in _working_directories(run)
                     if _absolute(wd)]
            if not any(uri.startswith(base) for base in bases):
                out.append(f"GH1006 {at}/physicalLocation/artifactLocation/uri: absolute file "
                           "URI outside any invocations[].workingDirectory")
    return out


def gh1007_provide_fully_formatted_message_strings(log: Json) -> list[str]:
    """GH1007: ``message.text`` is given (GitHub does not format message arguments)."""
    return [f"GH1007 {pointer}/message: no 'text'" for _, result, pointer in _results(log)
            if not (result.get("message") or {}).get("text")]


def gh1011_reference_final_schema(log: Json) -> list[str]:
    """GH1011: ``$schema`` names the final SARIF 2.1.0 schema (ends in ``2.1.0`` or
    ``2.1.0.json``; VersionConstants.StableSarifVersion)."""
    schema = log.get("$schema")
    if schema is None or schema.endswith(("2.1.0", "2.1.0.json")):
        return []
    return [f"GH1011 /$schema: '{schema}' is not the final 2.1.0 schema"]


def gh1013_provide_required_sarif_log_properties(log: Json) -> list[str]:
    """GH1013: ``runs`` is present, with ``$schema``, ``version`` 2.1.0 and at most 20 runs."""
    if log.get("runs") is None:
        return ["GH1013 : no 'runs'"]
    out = []
    if "$schema" not in log:
        out.append("GH1013 : no '$schema'")
    if log.get("version") != "2.1.0":
        out.append(f"GH1013 /version: {log.get('version')!r} is not 2.1.0")
    if len(log["runs"]) > 20:
        out.append(f"GH1013 /runs: {len(log['runs'])} runs, over the limit of 20")
    return out


def gh1014_provide_required_run_properties(log: Json) -> list[str]:
    """GH1014: every run has ``results`` and ``tool``."""
    out = []
    for r, run in enumerate(log.get("runs") or []):
        out += [f"GH1014 /runs/{r}: no '{key}'" for key in ("results", "tool") if key not in run]
    return out


def gh1015_provide_required_result_properties(log: Json) -> list[str]:
    """GH1015: every result has a ``message`` with non-blank ``text`` and a non-empty
    ``locations`` (a missing ``partialFingerprints`` is deliberately not flagged)."""
    out = []
    for _, result, pointer in _results(log):
        if result.get("message") is None:
            out.append(f"GH1015 {pointer}: no 'message'")
        elif not str(result["message"].get("text") or "").strip():
            out.append(f"GH1015 {pointer}/message: no 'text'")
        if result.get("locations") is None:
            out.append(f"GH1015 {pointer}: no 'locations'")
        elif not result["locations"]:
            out.append(f"GH1015 {pointer}: empty 'locations'")
    return out


def gh1016_provide_required_location_properties(log: Json) -> list[str]:
    """GH1016: every location object has a ``physicalLocation``."""
    return [f"GH1016 {at}: no 'physicalLocation'" for _, result, pointer in _results(log)
            for location, at in _locations(result, pointer)
            if location.get("physicalLocation") is None]


def gh1017_provide_required_physical_location_properties(log: Json) -> list[str]:
    """GH1017: a physical location has a ``region`` that is a text or binary region
    (``startLine``, ``charOffset`` or ``byteOffset``) with ``endLine >= startLine`` and, on one
    line, ``endColumn >= startColumn``; and an ``artifactLocation`` with a ``uri``."""
    out = []
    for _, result, pointer in _results(log):
        for location, at in _locations(result, pointer):
            physical = location.get("physicalLocation")
            if physical is None:
                continue  # GH1016's
            at = f"{at}/physicalLocation"
            region = physical.get("region")
            if region is None:
                out.append(f"GH1017 {at}: no 'region'")
            else:
                if not any(key in region for key in ("startLine", "charOffset", "byteOffset")):
                    out.append(f"GH1017 {at}/region: no startLine, charOffset or byteOffset")
                start, end = region.get("startLine", 0), region.get("endLine")
                if end is not None and end < start:
                    out.append(f"GH1017 {at}/region/endLine: {end} < startLine {start}")
                if ((end is None or end == start) and "endColumn" in region
                        and region["endColumn"] < region.get("startColumn", 1)):
                    out.append(f"GH1017 {at}/region/endColumn: before startColumn")
            artifact = physical.get("artifactLocation")
            if artifact is None:
                out.append(f"GH1017 {at}: no 'artifactLocation'")
            elif artifact.get("uri") is None:
                out.append(f"GH1017 {at}/artifactLocation: no 'uri'")
    return out


def gh1018_provide_required_tool_properties(log: Json) -> list[str]:
    """GH1018: a run's tool has a ``driver`` with a non-blank ``name`` and a ``rules`` array."""
    out = []
    for r, run in enumerate(log.get("runs") or []):
        tool = run.get("tool")
        if tool is None:
            continue  # GH1014's
        driver = tool.get("driver")
        if driver is None:
            out.append(f"GH1018 /runs/{r}/tool: no 'driver'")
            continue
        if not str(driver.get("name") or "").strip():
            out.append(f"GH1018 /runs/{r}/tool/driver: no 'name'")
        if driver.get("rules") is None:
            out.append(f"GH1018 /runs/{r}/tool/driver: no 'rules'")
    return out


def gh2012_provide_required_reporting_descriptor_properties(log: Json) -> list[str]:
    """GH2012: every rule (reporting descriptor) has a non-blank ``id``."""
    out = []
    for r, run in enumerate(log.get("runs") or []):
        for i, rule in enumerate(((run.get("tool") or {}).get("driver") or {}).get("rules") or []):
            if not str(rule.get("id") or "").strip():
                out.append(f"GH2012 /runs/{r}/tool/driver/rules/{i}: no 'id'")
    return out


def _artifact_locations(value: Any, pointer: str = "") -> Iterator[tuple[Json, str]]:
    """Every ``artifactLocation`` object in the log (any object keyed so, and artifacts'
    ``location``), outside ``originalUriBaseIds``."""
    if isinstance(value, dict):
        for key, item in value.items():
            at = f"{pointer}/{key}"
            if key == "originalUriBaseIds":
                continue
            if key == "artifactLocation" or (key == "location" and isinstance(item, dict)
                                             and "uri" in item):
                yield item, at
            yield from _artifact_locations(item, at)
    elif isinstance(value, list):
        for i, item in enumerate(value):
            yield from _artifact_locations(item, f"{pointer}/{i}")


def sarif1004_express_uri_base_ids_correctly(log: Json) -> list[str]:
    """SARIF1004: with a ``uriBaseId`` the ``uri`` is relative; a relative ``uri`` does not
    start with a slash; each top-level ``originalUriBaseIds`` entry is an absolute URI that ends
    with a slash, without ``..`` segments, query or fragment."""
    out = []
    for location, at in _artifact_locations(log):
        uri = location.get("uri")
        if uri is None:
            continue
        if "uriBaseId" in location and _absolute(uri):
            out.append(f"SARIF1004 {at}: absolute uri '{uri}' with a uriBaseId")
        if not _absolute(uri) and uri.startswith("/"):
            out.append(f"SARIF1004 {at}/uri: relative reference '{uri}' starts with a slash")
    for r, run in enumerate(log.get("runs") or []):
        for name, entry in (run.get("originalUriBaseIds") or {}).items():
            uri = entry.get("uri")
            if uri is None:
                continue
            at = f"/runs/{r}/originalUriBaseIds/{name}"
            if "uriBaseId" not in entry and not _absolute(uri):
                out.append(f"SARIF1004 {at}: top-level base '{uri}' is not an absolute URI")
            if not uri.endswith("/"):
                out.append(f"SARIF1004 {at}: '{uri}' does not end with a slash")
            if ".." in uri.split("/"):
                out.append(f"SARIF1004 {at}: '{uri}' has a '..' segment")
            if _absolute(uri) and ("?" in uri or "#" in uri):
                out.append(f"SARIF1004 {at}: '{uri}' has a query or fragment")
    return out


RULES: tuple[Callable[[Json], list[str]], ...] = (
    gh1001_provide_required_location_properties,
    gh1002_inline_thread_flow_locations,
    gh1003_provide_required_region_properties,
    gh1004_review_arrays_that_exceed_configurable_defaults,
    gh1005_locations_must_be_relative_uris_or_file_paths,
    gh1006_provide_checkout_path,
    gh1007_provide_fully_formatted_message_strings,
    gh1011_reference_final_schema,
    gh1013_provide_required_sarif_log_properties,
    gh1014_provide_required_run_properties,
    gh1015_provide_required_result_properties,
    gh1016_provide_required_location_properties,
    gh1017_provide_required_physical_location_properties,
    gh1018_provide_required_tool_properties,
    gh2012_provide_required_reporting_descriptor_properties,
    sarif1004_express_uri_base_ids_correctly,
)


def github_problems(log: Json) -> list[str]:
    """Everything the rules above find in ``log``."""
    return [problem for rule in RULES for problem in rule(log)]
