"""``--format sarif`` passes the real SARIF multitool (microsoft/sarif-sdk) with GitHub's rules:
``sarif validate --rule-kind "Sarif;Ghas" --config tests/data/sarif-github.config.xml``.

The multitool is a .NET program; its npm package ``@microsoft/sarif-multitool`` (MIT) ships it
self-contained for Linux, macOS and Windows, so the fixture installs it with npm (as the CI
machine's Node.js has it) into a temporary folder. The test also holds the restatement of the
GitHub rules in ``github_sarif_rules.py`` against the real thing: each defect made in a copy
of a good log is reported by both, under the rule named, except where the multitool itself
differs (noted below).
"""

from __future__ import annotations

import json
import os
import shutil
import stat
from collections import defaultdict
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from tests.conftest import REQUIREMENTS, ROOT
from tests.docs.test_ci_formats import MUTATIONS, mutated, nested_project, unreadable_project
from tests.npm_tools import npm_install
from tests.processes import run_tool

Cli = Callable[..., tuple[int, str, str]]
MULTITOOL = "@microsoft/sarif-multitool@5.7.0"
POLICY = ROOT / "tests" / "data" / "sarif-github.config.xml"
Validate = Callable[[list[Path]], dict[str, set[tuple[str, str]]]]

# Warnings of the multitool's general ("Sarif") rules that reqtool leaves, and why.
ACCEPTED_WARNINGS = {
    "SARIF2005",  # ProvideToolProperties: a tool.driver.informationUri; reqtool has no web page
}

# Where the multitool 5.7.0 departs from its own rule sources for a defect of MUTATIONS:
MULTITOOL_RULE = {
    # its GH1017 class derives from the *result* base class, so a region with endLine <
    # startLine is left to SARIF1007 (RegionPropertiesMustBeConsistent)
    "GH1017": "SARIF1007",
}
MULTITOOL_SKIPS = {
    "GH1016": "a location without physicalLocation crashes the engine (ERR999, FormatException "
              "in the GH1016 message), which is a failure too but not a report",
    "GH2012": "its GH2012 checks result messages (the result base class), not rule ids",
}


@pytest.fixture(scope="module")
def validate(tmp_path_factory: pytest.TempPathFactory) -> Validate:
    folder, node = npm_install(tmp_path_factory, MULTITOOL, "install the SARIF multitool",
                               timeout=600)
    located = run_tool([node, "-p", "require('@microsoft/sarif-multitool')"], cwd=folder,
                       timeout=60, check=True)
    binary = Path(located.stdout.strip())
    binary.chmod(binary.stat().st_mode | stat.S_IXUSR)  # npm may skip its postinstall chmod
    out = folder / "validation.sarif"

    def run(files: list[Path]) -> dict[str, set[tuple[str, str]]]:
        """(rule, level) of every result, by the name of the file validated."""
        done = run_tool(
            [binary, "validate", *files, "--rule-kind", "Sarif;Ghas", "--config", POLICY,
             "--level", "Error;Warning;Note", "--output", out, "--log", "ForceOverwrite"],
            timeout=300, env={**os.environ, "DOTNET_CLI_TELEMETRY_OPTOUT": "1"})
        assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
        log = json.loads(out.read_text(encoding="utf-8-sig"))
        found: dict[str, set[tuple[str, str]]] = defaultdict(set)
        for result in log["runs"][0]["results"]:
            uri = result["locations"][0]["physicalLocation"]["artifactLocation"]["uri"]
            found[uri.rsplit("/", 1)[-1]].add((result["ruleId"], result.get("level", "warning")))
        return found

    return run


def _problems(found: set[tuple[str, str]]) -> set[tuple[str, str]]:
    """What GitHub would object to: any error, any GitHub rule, warnings not accepted."""
    return {(rule, level) for rule, level in found
            if level == "error" or rule.startswith("GH")
            or (level == "warning" and rule not in ACCEPTED_WARNINGS)}


def test_the_multitool_finds_nothing_github_would_object_to(
        validate: Validate, cli: Cli, tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    logs = tmp_path / "logs"
    logs.mkdir()
    _, out, _ = cli("check", "--format", "sarif", str(REQUIREMENTS))
    (logs / "bundled.sarif").write_text(out, encoding="utf-8")
    project = tmp_path / "project"
    unreadable_project(project)
    monkeypatch.chdir(project)
    _, out, _ = cli("check", "--format", "sarif", "requirements")
    (logs / "unreadable.sarif").write_text(out, encoding="utf-8")
    repo, outside = nested_project(tmp_path / "nested")  # config in a subfolder, a file outside
    monkeypatch.chdir(repo / "tvc")
    _, out, _ = cli("check", "--format", "sarif", "specs", str(outside))
    (logs / "nested.sarif").write_text(out, encoding="utf-8")
    word = tmp_path / "word"  # a Word spec: paragraphs in word/document.xml, nested artifacts
    word.mkdir()
    shutil.copy(ROOT / "tests" / "exchange" / "data" / "taxengine-srs.docx", word / "srs.docx")
    monkeypatch.chdir(word)
    _, out, _ = cli("check", "--format", "sarif", "srs.docx")
    assert "relatedLocations" in out
    (logs / "word.sarif").write_text(out, encoding="utf-8")
    found = validate(sorted(logs.glob("*.sarif")))
    names = ("bundled.sarif", "unreadable.sarif", "nested.sarif", "word.sarif")
    for name in names:
        assert ("SARIF2005", "warning") in found[name]  # it read the file
    assert {name: _problems(found[name]) for name in names} == {name: set() for name in names}


def test_the_multitool_rejects_each_defect_the_restated_rules_name(
        validate: Validate, cli: Cli, tmp_path: Path) -> None:
    _, out, _ = cli("check", "--format", "sarif", str(REQUIREMENTS / "ariane5.yaml"))
    files = []
    for rule, change in MUTATIONS.items():
        if rule in MULTITOOL_SKIPS:
            continue
        path = tmp_path / f"{rule}.sarif"
        path.write_text(json.dumps(mutated(out, change)), encoding="utf-8")
        files.append(path)
    found = validate(files)
    missed: dict[str, Any] = {}
    for path in files:
        expected = MULTITOOL_RULE.get(path.stem, path.stem)
        if (expected, "error") not in found[path.name]:
            missed[path.stem] = sorted(found[path.name])
    assert missed == {}
