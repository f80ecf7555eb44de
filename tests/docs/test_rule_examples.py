"""Every rule has an example in docs/examples/rules/, and each example triggers exactly its rule.

The rule reference page shows these files and what reqtool prints for them; informational
findings (the design point, a bandwidth's reach) may accompany any example, every other rule
must stay quiet.
"""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import pytest

from reqtool.check.rules import RULES
from reqtool.check.runner import check_paths
from reqtool.load.diagnostics import Finding
from reqtool.trace.matrix import build_matrix
from reqtool.verify.runner import verify_project
from tests.conftest import ROOT

EXAMPLES = ROOT / "docs" / "examples" / "rules"
RUN = re.compile(r"^# Run: reqtool (check|verify) (\S+\.yaml)$", re.M)
INFO = {name for name, rule in RULES.items() if rule.severity.label == "info"}
VERIFY_STAGE = {"unknown-artifact", "invalid-artifact", "unknown-result", "invalid-criterion",
                "criterion-unit-mismatch", "link-outside-project", "orphan-requirement",
                "childless-parent"}


def test_every_rule_has_exactly_one_example() -> None:
    assert {path.stem for path in EXAMPLES.glob("*.yaml")} == set(RULES)


def fired(folder: Path, rule: str) -> tuple[str, list[Finding]]:
    text = (folder / f"{rule}.yaml").read_text(encoding="utf-8")
    assert text.startswith(f"# Triggers {rule}: "), "the first line names the rule"
    match = RUN.search(text)
    assert match is not None and match[2] == f"{rule}.yaml", "a '# Run:' line for this file"
    stage = match[1]
    assert (stage == "verify") == (rule in VERIFY_STAGE), "verify-stage rules need reqtool verify"
    if stage == "check":
        result = check_paths([folder / match[2]])
        assert not result.errors
        return stage, result.findings
    verification = verify_project([folder / match[2]], plots=False)
    assert not verification.check.errors
    return stage, [*verification.all_findings, *build_matrix(verification).findings]


@pytest.mark.parametrize("rule", sorted(RULES))
def test_example_triggers_exactly_its_rule(rule: str, tmp_path: Path) -> None:
    folder = tmp_path / "rules"
    shutil.copytree(EXAMPLES, folder)
    _, findings = fired(folder, rule)
    names = {f.rule for f in findings}
    assert rule in names
    others = {f.rule for f in findings if f.rule != rule}
    assert others <= INFO, f"{rule}'s example also triggers {sorted(others - INFO)}"


def test_examples_share_one_config_with_a_reduced_parameter_list() -> None:
    text = (EXAMPLES / "reqtool.toml").read_text(encoding="utf-8")
    assert 'required = ["vector_angle", "slew_rate"]' in text
