"""JUnit XML test results as evidence, read from files that real producers wrote: pytest
(``--junitxml``, run here on a tiny test file), CTest (``ctest --output-junit``, a tiny
CMake project built here) and Maven Surefire (a report committed in the Jenkins JUnit
plugin's test data, tests/data/junit/), cross-checked against lxml's reading of the same
files."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from reqtool.verify.junit_evidence import read_junit
from reqtool.verify.runner import verify_project
from tests.conftest import ROOT
from tests.processes import run_tool

DATA = ROOT / "tests" / "data" / "junit"
SUREFIRE = DATA / "TEST-io.olamy.AlwaysFailTest.xml"
NESTED = DATA / "junit-report-nested-testsuites.xml"
XXE = DATA / "testXxe-xxe.xml"

RIG_TESTS = '''\
import pytest


def test_step_3deg(record_property):
    record_property("slew_rate", "14.2 deg/s")
    record_property("overshoot", "4.1")


def test_sweep():
    assert 0.9 > 1.1, "gain fell below -3 dB at 1.1 Hz"


@pytest.mark.skip(reason="rig offline")
def test_endurance():
    pass
'''

CMAKE = '''\
cmake_minimum_required(VERSION 3.21)
project(rig NONE)
enable_testing()
add_test(NAME tvc.step_3deg COMMAND ${CMAKE_COMMAND} -E echo "slew 14.2 deg/s")
add_test(NAME tvc.frequency_sweep COMMAND ${CMAKE_COMMAND} -E false)
add_test(NAME tvc.endurance COMMAND ${CMAKE_COMMAND} -E true)
set_tests_properties(tvc.endurance PROPERTIES DISABLED TRUE)
'''


@pytest.fixture(scope="module")
def pytest_xml(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A JUnit file written by pytest itself."""
    folder = tmp_path_factory.mktemp("pytest-rig")
    (folder / "test_rig.py").write_text(RIG_TESTS, encoding="utf-8")
    out = folder / "pytest.xml"
    subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                    "-p", "no:hypothesispytest", f"--junitxml={out}", "test_rig.py"],
                   cwd=folder, capture_output=True, check=False, timeout=120)
    assert out.is_file()
    return out


@pytest.fixture(scope="module")
def ctest_xml(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A JUnit file written by CTest (cmake's test driver) for a tiny project."""
    if shutil.which("cmake") is None or shutil.which("ctest") is None:
        if os.environ.get("CI") == "true":
            pytest.fail("CI must install cmake (.ci/run)")
        pytest.skip("cmake/ctest not installed (apt-get install cmake)")
    folder = tmp_path_factory.mktemp("ctest-rig")
    (folder / "src").mkdir()
    (folder / "src" / "CMakeLists.txt").write_text(CMAKE, encoding="utf-8")
    run_tool(["cmake", "-S", "src", "-B", "build"], cwd=folder, check=True, timeout=120)
    run_tool(["ctest", "--output-junit", "ctest.xml"], cwd=folder / "build", timeout=120)
    out = folder / "build" / "ctest.xml"
    assert out.is_file()
    return out


def _project(tmp_path: Path, results: dict[str, Path | bytes], links: str) -> Path:
    project = tmp_path / "project"
    (project / "requirements").mkdir(parents=True)
    (project / "results").mkdir()
    for name, source in results.items():
        data = source.read_bytes() if isinstance(source, Path) else source
        (project / "results" / name).write_bytes(data)
    (project / "reqtool.toml").write_text("required = []\n", encoding="utf-8")
    (project / "requirements" / "rig.yaml").write_text(
        "document: Rig\nrequirements:\n" + links, encoding="utf-8")
    return project


def _position(path: Path, marker: str) -> str:
    """Line:column of ``marker`` in the file, computed independently of reqtool."""
    text = path.read_text(encoding="utf-8")
    index = text.index(marker)
    line = text.count("\n", 0, index) + 1
    return f"{line}:{index - (text.rfind(chr(10), 0, index) + 1) + 1}"


def _lxml_cases(path: Path) -> list[tuple[str, str, str]]:
    """(classname, name, outcome) of every testcase, as lxml reads the file."""
    from lxml import etree

    tree = etree.parse(str(path), etree.XMLParser(resolve_entities=False, no_network=True))
    out = []
    for case in tree.iter("testcase"):
        kinds = [child.tag for child in case if child.tag in ("failure", "error", "skipped")]
        status = case.get("status")
        outcome = {"failure": "fail", "error": "error", "skipped": "skipped"}.get(
            kinds[0] if kinds else "", "skipped" if status in ("disabled", "notrun") else "pass")
        out.append((case.get("classname") or "", case.get("name") or "", outcome))
    return out


@pytest.mark.parametrize("which", ["pytest", "ctest", "surefire", "nested"])
def test_every_producer_reads_as_lxml_reads_it(which: str, request: pytest.FixtureRequest
                                               ) -> None:
    path = {"surefire": SUREFIRE, "nested": NESTED}.get(which) or \
        request.getfixturevalue(f"{which}_xml")
    report = read_junit(path, path.name)
    expected = _lxml_cases(path)
    assert [c.outcome for c in report.cases] == [o for _, _, o in expected]
    assert [c.id for c in report.cases] == [
        name if not cls or cls == name else f"{cls}.{name}" for cls, name, _ in expected]
    assert report.cases, "a real file with test cases"


def test_pytest_results_verify_requirements(tmp_path: Path, pytest_xml: Path) -> None:
    links = (
        "  - id: R-1\n    kind: slew_rate\n    min: 4 deg/s\n    verified_by:\n"
        "      - {method: test, artifact: results/pytest.xml, case: test_rig.test_step_3deg,"
        " result: slew_rate, criterion: min <= result}\n"
        "  - id: R-2\n    kind: slew_rate\n    min: 15 deg/s\n    verified_by:\n"
        "      - {method: test, artifact: results/pytest.xml, case: test_rig.test_step_3deg,"
        " result: slew_rate}\n"
        "  - id: R-3\n    kind: text\n    text: The rig shall sweep the frequency.\n"
        "    verified_by:\n"
        "      - {method: test, artifact: results/pytest.xml, case: test_rig.test_sweep}\n"
        "  - id: R-4\n    kind: text\n    text: The actuator shall endure 60 s.\n"
        "    verified_by:\n"
        "      - {method: test, artifact: results/pytest.xml, case: '*endurance'}\n")
    project = _project(tmp_path, {"pytest.xml": pytest_xml}, links)
    result = verify_project([project / "requirements"], plots=False)
    by_id = {v.id: v for v in result.verdicts}
    xml = project / "results" / "pytest.xml"
    step = _position(xml, '<testcase classname="test_rig" name="test_step_3deg"')
    assert by_id["R-1"].verdict == "verified"
    [link] = by_id["R-1"].links
    assert link.detail == ("slew_rate = 14.2 °/s found, >= 4 °/s as required (the "
                           "requirement's min; test case test_rig.test_step_3deg, "
                           f"results/pytest.xml:{step})")
    assert link.shown_result == "slew_rate = 14.2 °/s"
    assert by_id["R-1"].inputs.keys() == {"results/pytest.xml"}
    assert by_id["R-2"].verdict == "failed"  # 14.2 deg/s < 15 deg/s (default: min <= result)
    assert "required >= 15 °/s" in by_id["R-2"].links[0].detail
    sweep = _position(xml, '<testcase classname="test_rig" name="test_sweep"')
    assert by_id["R-3"].verdict == "failed"
    assert by_id["R-3"].links[0].detail == (
        "test case test_rig.test_sweep failed: AssertionError: gain fell below -3 dB at 1.1 Hz"
        f"\nassert 0.9 > 1.1 (results/pytest.xml:{sweep})")
    assert by_id["R-4"].verdict == "not verified"
    assert by_id["R-4"].links[0].status == "skipped"
    assert by_id["R-4"].why_not == [
        "test case test_rig.test_endurance was skipped: rig offline (results/pytest.xml:"
        + _position(xml, '<testcase classname="test_rig" name="test_endurance"') + ")"]
    assert not result.findings  # outcomes are results, not input errors


def test_ctest_results_and_several_files(tmp_path: Path, ctest_xml: Path, pytest_xml: Path
                                         ) -> None:
    links = (
        "  - id: R-1\n    kind: text\n    text: The rig shall step.\n    verified_by:\n"
        "      - {method: test, artifact: results/*.xml, case: tvc.step_3deg}\n"
        "      - {method: test, artifact: results/*.xml, case: test_rig.test_step_3deg}\n"
        "  - id: R-2\n    kind: text\n    text: The rig shall do all.\n    verified_by:\n"
        "      - {method: test, artifact: 'results/c*.xml', case: 'tvc.*'}\n"
        "  - id: R-3\n    kind: text\n    text: The rig shall endure.\n    verified_by:\n"
        "      - {method: test, artifact: results/ctest.xml, case: tvc.endurance}\n")
    project = _project(tmp_path, {"ctest.xml": ctest_xml, "pytest.xml": pytest_xml}, links)
    result = verify_project([project / "requirements"], plots=False)
    by_id = {v.id: v for v in result.verdicts}
    assert by_id["R-1"].verdict == "verified"  # one case in each file
    assert set(by_id["R-1"].inputs) == {"results/ctest.xml", "results/pytest.xml"}
    assert by_id["R-2"].verdict == "failed"
    xml = project / "results" / "ctest.xml"
    sweep = _position(xml, '<testcase name="tvc.frequency_sweep"')
    assert by_id["R-2"].links[0].detail.startswith(
        f"test case tvc.frequency_sweep failed (results/ctest.xml:{sweep})")
    assert by_id["R-3"].links[0].status == "skipped"  # CTest's status="disabled"
    assert "tvc.endurance was skipped: disabled" in by_id["R-3"].why_not[0]


def test_surefire_failure_and_nested_suites(tmp_path: Path) -> None:
    links = (
        "  - id: R-1\n    kind: text\n    text: The app shall work.\n    verified_by:\n"
        "      - {method: test, artifact: results/surefire.xml, case: "
        "io.olamy.AlwaysFailTest.testApp}\n"
        "  - id: R-2\n    kind: text\n    text: The file system shall work.\n"
        "    verified_by:\n"
        "      - {method: test, artifact: results/nested.xml, case: 'test.*'}\n")
    project = _project(tmp_path, {"surefire.xml": SUREFIRE, "nested.xml": NESTED}, links)
    by_id = {v.id: v for v in verify_project([project / "requirements"], plots=False).verdicts}
    assert by_id["R-1"].links[0].detail == ("test case io.olamy.AlwaysFailTest.testApp failed: "
                                            "built to fail (results/surefire.xml:56:3)")
    assert by_id["R-2"].verdict == "verified"
    assert by_id["R-2"].links[0].detail == (
        "2 test cases test.fs.FileSystemTest.testPrefix (results/nested.xml:5:7), "
        "test.db.DatabaseTest.testTable (results/nested.xml:13:7) passed")


def _finding(tmp_path: Path, xml: bytes, link: str, kind: str = "slew_rate\n    min: 4 deg/s"
             ) -> str:
    links = f"  - id: R-1\n    kind: {kind}\n    verified_by:\n      - {link}\n"
    project = _project(tmp_path, {"rig.xml": xml}, links)
    result = verify_project([project / "requirements"], plots=False)
    [finding] = [f for f in result.findings if f.requirement == "R-1"]
    assert finding.file.endswith("rig.yaml") and finding.line == 7
    assert next(v for v in result.verdicts if v.id == "R-1").verdict == "not verified"
    return f"{finding.rule}: {finding.message}"


GOOD = (b'<?xml version="1.0"?>\n<testsuites>\n  <testsuite name="rig">\n'
        b'    <properties><property name="bench" value="B2"/></properties>\n'
        b'    <testcase classname="tvc" name="step_3deg">\n'
        b'      <properties>\n        <property name="slew_rate" value="14.2"/>\n'
        b'        <property name="gain" value="3 Hz"/>\n'
        b'      </properties>\n    </testcase>\n  </testsuite>\n</testsuites>\n')
BASE = "{method: test, artifact: results/rig.xml"


@pytest.mark.parametrize(("xml", "link", "expected"), [
    (GOOD[:-30], BASE + ", case: tvc.step_3deg}",
     "invalid-artifact: results/rig.xml:10:16: not well-formed XML: no element found"),
    (GOOD, BASE + ", case: tvc.step_9deg}", "unknown-result: no test case 'tvc.step_9deg' in "
     "results/rig.xml (1 cases in 1 suites); closest: tvc.step_3deg"),
    (GOOD, BASE + "}", "unknown-result: a link to JUnit results ('results/rig.xml') names no "
     "test case; give 'case:'"),
    (GOOD, BASE + ", case: tvc.step_3deg, result: slew_rate}",
     "invalid-artifact: results/rig.xml:7:9: property 'slew_rate' = '14.2' has no unit, and "
     "the criterion compares it with a quantity"),
    (GOOD, BASE + ", case: tvc.step_3deg, result: gain}", "criterion-unit-mismatch: "
     "criterion 'min <= result' compares min (deg/s) with Hz"),
    (GOOD, BASE + ", case: tvc.step_3deg, result: torque}", "unknown-result: test case "
     "tvc.step_3deg (results/rig.xml:5:5) has no property 'torque'; it has: bench, gain, "
     "slew_rate"),
    (XXE.read_bytes(), BASE + ", case: r}", "invalid-artifact: results/rig.xml:2:1: XML "
     "<!DOCTYPE> declarations are not allowed in a JUnit report"),
    (b"<results><r/></results>\n", BASE + ", case: r}", "invalid-artifact: results/rig.xml:1:1:"
     " the root element is <results>, not <testsuites> or <testsuite>"),
    (GOOD, "{method: test, artifact: results/none*.xml, case: x}",
     "unknown-artifact: artifact 'results/none*.xml' matches no file"),
])
def test_bad_junit_is_a_located_error(tmp_path: Path, xml: bytes, link: str,
                                      expected: str) -> None:
    assert _finding(tmp_path, xml, link).startswith(expected)


def test_a_parametrized_pytest_name_is_matched_as_written(tmp_path: Path) -> None:
    xml = GOOD.replace(b'name="step_3deg"', b'name="test_step[3deg]"')
    links = ("  - id: R-1\n    kind: text\n    text: The rig shall step.\n    verified_by:\n"
             f"      - {BASE}, case: 'tvc.test_step[3deg]'}}\n"
             "  - id: R-2\n    kind: text\n    text: The rig shall step.\n    verified_by:\n"
             f"      - {BASE}, case: 'tvc.test_step[[]*'}}\n")
    project = _project(tmp_path, {"rig.xml": xml}, links)
    result = verify_project([project / "requirements"], plots=False)
    assert [v.verdict for v in result.verdicts] == ["verified", "verified"]


def test_a_unit_in_the_property_s_name_or_value(tmp_path: Path) -> None:
    xml = GOOD.replace(b'name="slew_rate" value="14.2"', b'name="slew_rate_deg_s" value="14.2"')
    links = ("  - id: R-1\n    kind: slew_rate\n    min: 4 deg/s\n    verified_by:\n"
             f"      - {BASE}, case: tvc.step_3deg, result: slew_rate_deg_s}}\n"
             "  - id: R-2\n    kind: controllability\n    wind_factor: 2\n    verified_by:\n"
             f"      - {BASE}, case: tvc.step_3deg, result: bench, "
             "criterion: 'wind_factor <= result'}\n")
    project = _project(tmp_path, {"rig.xml": xml}, links)
    result = verify_project([project / "requirements"], plots=False)
    by_id = {v.id: v for v in result.verdicts}
    assert by_id["R-1"].verdict == "verified"  # the unit is in the name
    assert "slew_rate_deg_s = 14.2 °/s found" in by_id["R-1"].links[0].detail
    [finding] = [f for f in result.findings if f.requirement == "R-2"]
    assert finding.message == ("results/rig.xml:4:17: property 'bench' = 'B2': 'B2' is not a "
                               "number followed by a unit; write e.g. '5 deg'")


def test_changed_results_turn_the_verdict_suspect(tmp_path: Path, pytest_xml: Path) -> None:
    links = ("  - id: R-1\n    kind: slew_rate\n    min: 4 deg/s\n    verified_by:\n"
             "      - {method: test, artifact: results/pytest.xml, case: "
             "test_rig.test_step_3deg, result: slew_rate}\n")
    project = _project(tmp_path, {"pytest.xml": pytest_xml}, links)
    verify_project([project / "requirements"], plots=False, accept=True)
    xml = project / "results" / "pytest.xml"
    xml.write_text(xml.read_text(encoding="utf-8").replace("14.2 deg/s", "13.9 deg/s"),
                   encoding="utf-8")
    [verdict] = verify_project([project / "requirements"], plots=False).verdicts
    assert verdict.verdict == "suspect"
    assert verdict.suspect_reasons == ["results/pytest.xml changed since it was accepted"]


def test_the_committed_files_are_unmodified() -> None:
    import hashlib
    import re

    readme = (DATA / "README.md").read_text(encoding="utf-8")
    for path in (SUREFIRE, NESTED, XXE):
        digest = hashlib.sha256(path.read_bytes()).hexdigest()
        assert re.search(rf"`{re.escape(path.name)}`.*?sha256\s+`{digest}`", readme, re.S), \
            path.name
