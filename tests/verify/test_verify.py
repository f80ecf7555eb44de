"""reqtool verify end to end: verdicts, links, suspect links, caching, bad links."""

from __future__ import annotations

import json
import re
import shutil
import sys
from collections.abc import Callable
from pathlib import Path

import pytest

from reqtool.verify.runner import verify_project

Cli = Callable[..., tuple[int, str, str]]


def verdicts(project: Path) -> dict[str, str]:
    result = verify_project([project / "requirements"], plots=False)
    return {v.id: v.verdict for v in result.verdicts}


def test_bundled_vls1_project_verifies(project: Path) -> None:
    result = verify_project([project / "requirements"], plots=False)
    by_id = {v.id: v for v in result.verdicts}
    assert by_id["VLS-TVC-2"].verdict == "verified"
    analysis, campaign, test = by_id["VLS-TVC-2"].links
    assert analysis.status == "pass" and analysis.result == "required_slew_rate_deg_s"
    assert "× 1.5 =" in analysis.detail
    assert campaign.status == "pass"
    assert campaign.result == "campaign.p99_7_ci_high.required_slew_rate_deg_s"
    assert "2000 runs, seed 1" in campaign.detail
    assert test.status == "pass" and test.result == "measured_slew_rate_deg_s"
    assert test.criterion == "min <= result"  # a test shows what the actuator has
    assert by_id["VLS-TVC-3"].links[1].result == "measured_bandwidth_hz"
    assert by_id["VLS-TVC-6"].verdict == "not verified"  # inspection, not yet accepted
    assert by_id["VLS-SYS-1"].children == ["VLS-TVC-1", "VLS-TVC-2", "VLS-TVC-4",
                                           "VLS-TVC-5", "VLS-TVC-6", "VLS-TVC-7"]
    stability = by_id["VLS-TVC-7"]  # verified by analysis now, not pending a review
    assert stability.verdict == "failed"
    gain, phase = stability.links
    assert gain.status == "pass" and gain.criterion == "gain_margin <= result"
    assert gain.result == "stability.min_gain_margin_db"
    assert phase.status == "fail" and phase.criterion == "phase_margin <= result"
    # the analysis's own criteria (30°) are not the requirement's (45°): said beside it
    assert phase.detail == ("stability.min_phase_margin_deg = 25.52° found, required >= 45° "
                            "(the requirement's phase_margin; analysis analyses/vls1.yaml); "
                            "note: analyses/vls1.yaml judges step 7 by phase margin ≥ 30° "
                            "(its stability.criteria: the verdicts 'criteria met' and the "
                            "bandwidth search), not this requirement's 45°")
    assert "note:" not in gain.detail  # 6 dB in both
    assert result.exit_status == 1  # that failure
    assert set(by_id["VLS-TVC-2"].inputs) == {"analyses/vls1.yaml", "evidence/vls1_step_3deg.csv",
                                              "analyses/vls1.yaml#dispersions"}  # a campaign
    assert set(by_id["VLS-TVC-1"].inputs) == {"analyses/vls1.yaml"}  # six steps only


def test_a_margin_requirement_equal_to_the_analysis_criteria_has_no_note(
        project: Path) -> None:
    """With the requirement's phase margin that of the analysis file's criteria (30°), the
    link says nothing more than its verdict (the same threshold: nothing to reconcile)."""
    doc = project / "requirements" / "vls1.yaml"
    doc.write_text(doc.read_text().replace("phase_margin: 45 deg", "phase_margin: 30 deg"))
    result = verify_project([project / "requirements"], plots=False)
    stability = next(v for v in result.verdicts if v.id == "VLS-TVC-7")
    phase = stability.links[1]
    assert phase.status == "fail" and "required >= 30°" in phase.detail
    assert "note:" not in phase.detail


def test_failed_verdict_carries_the_numbers(project: Path) -> None:
    doc = project / "requirements" / "vls1.yaml"
    doc.write_text(doc.read_text().replace("min: 4 deg/s", "min: 3 deg/s"))
    result = verify_project([project / "requirements"], plots=False)
    failed = next(v for v in result.verdicts if v.id == "VLS-TVC-2")
    assert failed.verdict == "failed"
    assert failed.links[0].detail.startswith("required_slew_rate_deg_s = ")
    assert "°/s × 1.5 = 3.7" in failed.links[0].detail
    assert "°/s found, required <= 3 °/s (the requirement's min; analysis " in \
        failed.links[0].detail
    assert result.exit_status == 1


def test_second_run_recomputes_nothing_and_says_so(project: Path, cli: Cli,
                                                   monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(project)
    shutil.rmtree(project / "out")
    status, first, _ = cli("verify", "--no-plots")
    assert status == 1  # VLS-TVC-7 fails on its phase margin
    assert "analyses: 1 run, 0 from cache" in first
    assert "campaigns: 1 run, 0 from cache" in first
    status, second, _ = cli("verify", "--no-plots")
    assert "analyses: 0 run, 1 from cache (inputs unchanged: nothing recomputed)" in second
    assert "campaigns: 0 run, 1 from cache" in second
    evidence = project / "evidence" / "vls1_step_3deg.csv"
    evidence.write_text(evidence.read_text() + "3.001,3,2.985\n")
    _, third, _ = cli("verify", "--no-plots")
    assert "analyses: 0 run, 1 from cache" in third  # evidence is not an analysis input
    analysis = project / "analyses" / "vls1.yaml"
    analysis.write_text("# a comment changes no result\n" + analysis.read_text())
    _, fourth, _ = cli("verify", "--no-plots")
    assert "analyses: 0 run, 1 from cache" in fourth and "campaigns: 0 run" in fourth
    analysis.write_text(analysis.read_text().replace("attitude_error_limit: 5 deg",
                                                     "attitude_error_limit: 6 deg"))
    _, fifth, _ = cli("verify", "--no-plots")
    assert "analyses: 1 run, 0 from cache" in fifth
    assert "campaigns: 1 run, 0 from cache" in fifth


def test_progress_goes_to_stderr_and_leaves_stdout_byte_identical(
        project: Path, cli: Cli, monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    """A first run says what it computes (on stderr, with --progress or on a terminal); the
    machine-readable stdout is the same bytes as a run that says nothing."""
    twin = tmp_path / "twin"
    shutil.copytree(project, twin)  # the same inputs, modification times included
    for folder in (project, twin):
        shutil.rmtree(folder / "out")
    monkeypatch.chdir(project)
    status, told, err = cli("verify", "--no-plots", "--format", "json", "--progress")
    assert status == 1
    lines = err.splitlines()
    assert lines[0] == "analyzing analyses/vls1.yaml (six steps) ..."
    assert re.fullmatch(r"  analyses/vls1\.yaml: analyzed in \d+\.\d s", lines[1]), lines
    assert lines[2] == "campaign of analyses/vls1.yaml: 2000 runs ..."
    assert re.fullmatch(r"  analyses/vls1\.yaml: 2000 runs in \d+\.\d s", lines[3]), lines
    assert len(lines) == 4  # no run counter when stderr is not a terminal
    monkeypatch.chdir(twin)
    status, silent, err = cli("verify", "--no-plots", "--format", "json")
    assert status == 1 and err == ""  # auto: the captured stderr is no terminal
    # the same bytes but the project root the JSON names (each copy's own folder)
    assert json.loads(told)["root"] == str(project.resolve())
    assert silent.replace(str(twin.resolve()), str(project.resolve())) == told
    assert json.loads(told)["summary"]["analyses_run"] == 1
    _, text, err = cli("verify", "--no-plots", "--progress", "always")
    assert err == "analysis analyses/vls1.yaml (cached)\ncampaign of analyses/vls1.yaml (cached)\n"
    _, quiet_text, err = cli("verify", "--no-plots", "--progress", "never")
    assert err == "" and quiet_text == text
    monkeypatch.setattr(sys.stderr, "isatty", lambda: True)
    _, terminal_text, err = cli("verify", "--no-plots")
    assert err.endswith("(cached)\n") and terminal_text == text
    _, _, err = cli("verify", "--no-plots", "--progress", "never")
    assert err == ""


def test_suspect_until_accepted_again(project: Path) -> None:
    assert verdicts(project)["VLS-TVC-4"] == "verified"
    verify_project([project / "requirements"], plots=False, accept=True, accept_all=True)
    record = json.loads((project / "verified.json").read_text())
    assert record["requirements"]["VLS-TVC-6"]["verdict"] == "verified"  # inspection accepted
    assert verdicts(project)["VLS-TVC-6"] == "verified"
    accepted = verify_project([project / "requirements"], plots=False)
    [sign_off] = next(v for v in accepted.verdicts if v.id == "VLS-TVC-6").links
    assert sign_off.status == "accepted"  # shown as such in the matrix, not "pending"
    # reformatting the analysis file (a comment, quoting) changes no input: nothing suspect
    analysis = project / "analyses" / "vls1.yaml"
    analysis.write_text("# reviewed 2026-12-14\n" + analysis.read_text())
    assert "suspect" not in verdicts(project).values()
    # the evidence changes: every requirement it verifies turns suspect
    step = project / "evidence" / "vls1_step_3deg.csv"
    step.write_text(step.read_text() + "3.001,3,2.985\n")
    after = verify_project([project / "requirements"], plots=False)
    suspect = {v.id: v for v in after.verdicts if v.verdict == "suspect"}
    assert set(suspect) == {"VLS-TVC-2", "VLS-TVC-4", "VLS-TVC-5"}
    assert suspect["VLS-TVC-4"].suspect_reasons == [
        "evidence/vls1_step_3deg.csv changed since it was accepted"]
    assert suspect["VLS-TVC-4"].computed == "verified"
    assert after.exit_status == 1
    # the requirement changes: suspect too
    doc = project / "requirements" / "vls1.yaml"
    doc.write_text(doc.read_text().replace("max: 10 %", "max: 12 %"))
    assert verdicts(project)["VLS-TVC-4"] == "suspect"
    verify_project([project / "requirements"], plots=False, accept=True)
    assert verdicts(project)["VLS-TVC-4"] == "verified"


LINKS = {
    "missing file": ("artifact: analyses/none.yaml\n        result: x", "unknown-artifact",
                     "does not exist"),
    "escape": ("artifact: ../../etc/passwd", "link-outside-project", "leaves the project"),
    "absolute": ("artifact: /etc/passwd", "link-outside-project", "leaves the project"),
    "no such result": ("artifact: analyses/vls1.yaml\n        result: bogus_deg_s",
                       "unknown-result", "has no numeric result 'bogus_deg_s'; use one of:"),
    "no such statistic": ("artifact: analyses/vls1.yaml\n        result: "
                          "campaign.p42.required_slew_rate_deg_s", "unknown-result",
                          "the campaign of 'analyses/vls1.yaml' gives no"),
    "unit mismatch": ("artifact: analyses/vls1.yaml\n        result: design_point_hz",
                      "criterion-unit-mismatch", "compares min (deg/s) with Hz"),
    "bad criterion": ("artifact: analyses/vls1.yaml\n        result: design_point_hz\n"
                      "        criterion: min is big", "invalid-criterion", "is not of the form"),
    "bad evidence": ("artifact: evidence/broken.csv", "invalid-artifact", "broken.csv:2:"),
    "no such measurement": ("artifact: evidence/vls1_step_3deg.csv\n        result: "
                            "measured_bandwidth_hz", "unknown-result",
                            "gives no 'measured_bandwidth_hz'; it gives: measured_slew_rate"),
}


@pytest.mark.parametrize("case", sorted(LINKS))
def test_bad_link_is_a_positioned_finding(case: str, project: Path) -> None:
    link, rule, words = LINKS[case]
    (project / "evidence" / "broken.csv").write_text(
        "time [s],command [deg],position [deg]\n0,1,zero\n")
    (project / "requirements" / "extra.yaml").write_text(
        "document: Extra\nrequirements:\n  - id: X-1\n    kind: slew_rate\n    min: 5 deg/s\n"
        "    verified_by:\n      - method: analysis\n        " + link + "\n")
    result = verify_project([project / "requirements"], plots=False)
    [finding] = [f for f in result.findings if f.requirement == "X-1"]
    assert finding.rule == rule
    assert words in finding.message
    assert finding.file.endswith("extra.yaml") and finding.line is not None
    assert finding.line >= 7
    assert next(v for v in result.verdicts if v.id == "X-1").verdict == "not verified"
    assert result.exit_status == 1


def test_symlink_out_of_the_project_is_refused(project: Path, tmp_path_factory:
                                               pytest.TempPathFactory) -> None:
    outside = tmp_path_factory.mktemp("outside") / "secret.csv"
    outside.write_text("time [s],command [deg],position [deg]\n")
    (project / "evidence" / "link.csv").symlink_to(outside)
    (project / "requirements" / "extra.yaml").write_text(
        "document: Extra\nrequirements:\n  - id: X-1\n    kind: slew_rate\n    min: 5 deg/s\n"
        "    verified_by:\n      - {method: test, artifact: evidence/link.csv}\n")
    result = verify_project([project / "requirements"], plots=False)
    [finding] = [f for f in result.findings if f.requirement == "X-1"]
    assert finding.rule == "link-outside-project"


def test_broken_analysis_is_reported_with_its_own_location(project: Path) -> None:
    analysis = project / "analyses" / "vls1.yaml"
    analysis.write_text(analysis.read_text() + "\nunexpected_key: 1\n")
    result = verify_project([project / "requirements"], plots=False)
    findings = [f for f in result.findings if f.rule == "invalid-artifact"]
    assert len(findings) == 1  # reported once, though five links name the file
    assert "analyses/vls1.yaml:" in findings[0].message
    assert all(v.verdict != "verified" for v in result.verdicts
               if any(link.artifact == "analyses/vls1.yaml" for link in v.links))


def test_hierarchy_findings(project: Path) -> None:
    from reqtool.trace.matrix import build_matrix

    doc = project / "requirements" / "vls1.yaml"
    doc.write_text(doc.read_text() + "  - id: VLS-TVC-8\n    kind: overshoot\n    max: 5 %\n"
                   "  - id: VLS-SYS-2\n    kind: controllability\n    wind_factor: 2\n")
    matrix = build_matrix(verify_project([project / "requirements"], plots=False))
    rules = {(f.rule, f.requirement) for f in matrix.findings}
    assert rules == {("orphan-requirement", "VLS-TVC-8"), ("childless-parent", "VLS-SYS-2")}
    coverage = {c.parent: c for c in matrix.coverage}
    assert coverage["VLS-SYS-1"].verified_children == 4  # 6 children, 2 await a person
    assert not coverage["VLS-SYS-1"].covered


def test_invalid_and_defective_requirements_are_not_verified(project: Path) -> None:
    doc = project / "requirements" / "vls1.yaml"
    text = doc.read_text().replace("min: 4 deg/s", "min: 3 deg/s")  # now VLS-TVC-3 exceeds it
    text += "  - id: VLS-TVC-9\n    kind: overshoot\n    max: 5 Hz\n"
    doc.write_text(text)
    result = verify_project([project / "requirements"], plots=False)
    by_id = {v.id: v for v in result.verdicts}
    assert by_id["VLS-TVC-9"].verdict == "not verified"  # invalid, but still in the matrix
    assert "unit-mismatch" in by_id["VLS-TVC-9"].problems[0]
    band = by_id["VLS-TVC-3"]
    assert all(link.status == "pass" for link in band.links)
    assert band.verdict == "not verified"  # its links pass, but it contradicts VLS-TVC-2
    assert "bandwidth-exceeds-slew-rate" in band.problems[0]


def test_accept_only_the_named_requirements(project: Path) -> None:
    verify_project([project / "requirements"], plots=False, accept=True,
                   accept_ids=["VLS-TVC-6"])
    after = verdicts(project)
    assert after["VLS-TVC-6"] == "verified" and after["VLS-TVC-7"] == "failed"
    from reqtool.load.diagnostics import SourceError

    with pytest.raises(SourceError, match="unknown requirement"):
        verify_project([project / "requirements"], plots=False, accept=True,
                       accept_ids=["NOPE"])


def test_campaign_reruns_when_an_alternative_wind_profile_changes(
        project: Path, cli: Cli, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(project)
    winds = project / "analyses" / "winds.csv"
    winds.write_text("h_m,v_ms\n0,0\n2000,-8\n17500,-8\n20000,0\n40000,0\n")
    analysis = project / "analyses" / "vls1.yaml"
    analysis.write_text(analysis.read_text().replace(
        "    factor: {std: 0.3}\n",
        "    factor: {std: 0.3}\n    profiles:\n"
        "      - csv: {file: winds.csv, axis_column: h_m, speed_column: v_ms}\n"))
    _, first, _ = cli("verify", "--no-plots")
    assert "campaigns: 1 run, 0 from cache" in first
    _, second, _ = cli("verify", "--no-plots")
    assert "campaigns: 0 run, 1 from cache" in second
    winds.write_text(winds.read_text().replace("-8", "-9"))
    _, third, _ = cli("verify", "--no-plots")
    assert "campaigns: 1 run, 0 from cache" in third
