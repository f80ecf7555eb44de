"""Real ReqIF exports of other tools (tests/data/reqif-samples, see its README) import with
zero format errors and their structure intact: headings and their levels, readable ids,
relations, multi-file archives."""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from reqtool.exchange.field_mapping import build_field_map
from reqtool.exchange.importing import convert_file
from reqtool.exchange.source_check import check_sources
from reqtool.load.yaml_reader import read_yaml

Cli = Callable[..., tuple[int, str, str]]
SAMPLES = Path(__file__).parents[1] / "data" / "reqif-samples"
FORMAT_RULES = {"unknown-field", "missing-field", "invalid-value", "unit-mismatch",
                "duplicate-id", "unknown-parent"}


def _entries(name: str, *relations: str) -> list[dict[str, Any]]:
    documents, _ = convert_file(SAMPLES / name, build_field_map(relation_pairs=relations))
    return [entry for doc in documents for entry in doc.data["requirements"]]


@pytest.mark.parametrize("name", sorted(p.name for p in SAMPLES.glob("*.reqif*")))
def test_every_sample_checks_with_zero_format_errors(name: str) -> None:
    result = check_sources([str(SAMPLES / name)])
    assert not result.errors
    format_findings = [f for f in result.findings if f.rule in FORMAT_RULES]
    assert format_findings == [], [f.message for f in format_findings]
    assert all(name in f.file for f in result.findings)


def test_doors_object_headings_are_headings_not_requirements() -> None:
    entries = _entries("doors02_user.reqif")
    assert entries == [{"heading": "Carbon Trust Standard", "level": 1},
                       {"heading": "CRC and CCA", "level": 1},
                       {"heading": "Picture or Whitepaper", "level": 1}]


def test_strictdoc_sections_keep_their_nesting() -> None:
    entries = _entries("strictdoc_sample2.reqif")
    headings = [(e["heading"], e["level"]) for e in entries if "heading" in e]
    assert ("Section 1", 1) in headings and ("Section 1.1", 2) in headings
    assert max(level for _, level in headings) >= 3
    requirements = [e for e in entries if "id" in e]
    assert len(requirements) == 8 and all(r["kind"] == "text" and r["text"]
                                          for r in requirements)
    # a requirement follows the heading it is nested under in StrictDoc
    first = entries.index(requirements[0])
    assert "heading" in entries[first - 1]


def test_polarion_heading_type_and_repeated_anonymised_ids(capsys: Any) -> None:
    documents, _ = convert_file(SAMPLES / "polarion01.reqif", build_field_map())
    entries = documents[0].data["requirements"]
    headings = [e for e in entries if "heading" in e]
    requirements = [e for e in entries if "id" in e]
    assert len(headings) == 43 and len(requirements) == 58
    assert {e["level"] for e in headings} >= {1, 2, 3}
    ids = [r["id"] for r in requirements]
    assert len(set(ids)) == len(ids) and "aaa-2" in ids  # the anonymiser wrote 'aaa' 58 times
    assert any("ids repeat in the file; the repeats were renamed" in n
               for n in documents[0].notes)


def test_enterprise_architect_text_attribute_without_long_name() -> None:
    entries = _entries("ea8.reqif")
    assert [e["id"] for e in entries] == ["R001", "R002", "R003"]
    assert entries[0]["text"] == "The system shall observe the earths surface."
    assert entries[0]["title"] == "Observe earths surface." and entries[0]["kind"] == "text"


def test_multi_file_reqifz_relation_across_members() -> None:
    plain = _entries("tc1700_guide.reqifz")
    assert [e["text"] for e in plain] == ["Requirement 1", "Requirement 2"]
    assert plain[0]["tags"] == ["relation TC 1700 SpecRelationType: ID_TC1700_SpecObject2"]
    mapped = _entries("tc1700_guide.reqifz", "TC 1700 SpecRelationType=derived_from")
    assert mapped[0]["derived_from"] == ["ID_TC1700_SpecObject2"] and "tags" not in mapped[0]


def test_map_relation_option_and_config(tmp_path: Path, cli: Cli, write: Any) -> None:
    status, _, err = cli("import", str(SAMPLES / "tc1700_guide.reqifz"), "-o",
                         str(tmp_path / "a"), "--map-relation",
                         "TC 1700 SpecRelationType=derived_from")
    assert status == 0, err
    data = read_yaml(next((tmp_path / "a").glob("*.yaml"))).data
    assert data["requirements"][0]["derived_from"] == ["ID_TC1700_SpecObject2"]
    write("proj/reqtool.toml", '[import.relations]\n"TC 1700 SpecRelationType" = '
          '"derived_from"\n')
    result = check_sources([str(SAMPLES / "tc1700_guide.reqifz")],
                           config_file=tmp_path / "proj" / "reqtool.toml")
    assert not [f for f in result.findings if f.rule in FORMAT_RULES]
    status, _, err = cli("import", str(SAMPLES / "tc1700_guide.reqifz"), "-o",
                         str(tmp_path / "b"), "--map-relation", "realizes=parent")
    assert status == 2 and "derived_from or tags, not 'parent'" in err
    assert not (tmp_path / "b").exists()


STAMP = 'LAST-CHANGE="2024-01-01T00:00:00"'


def _doors_module(prefix: str) -> str:
    """A DOORS-shaped export: the module prefix on the SPECIFICATION, absolute numbers as
    ReqIF.ForeignID, an Object Heading as ReqIF.ChapterName, a Type enumeration."""
    def value(ref: str, text: str) -> str:
        return (f'<ATTRIBUTE-VALUE-STRING THE-VALUE="{text}"><DEFINITION>'
                f"<ATTRIBUTE-DEFINITION-STRING-REF>{ref}</ATTRIBUTE-DEFINITION-STRING-REF>"
                "</DEFINITION></ATTRIBUTE-VALUE-STRING>")

    def spec_object(ident: str, *values: str) -> str:
        return (f'<SPEC-OBJECT IDENTIFIER="{ident}" {STAMP}><TYPE><SPEC-OBJECT-TYPE-REF>T'
                f"</SPEC-OBJECT-TYPE-REF></TYPE><VALUES>{''.join(values)}</VALUES>"
                "</SPEC-OBJECT>")

    def node(ident: str, ref: str, children: str = "") -> str:
        inner = f"<CHILDREN>{children}</CHILDREN>" if children else ""
        return (f'<SPEC-HIERARCHY IDENTIFIER="{ident}" {STAMP}><OBJECT><SPEC-OBJECT-REF>{ref}'
                f"</SPEC-OBJECT-REF></OBJECT>{inner}</SPEC-HIERARCHY>")

    def definitions(*pairs: tuple[str, str]) -> str:
        return "".join(
            f'<ATTRIBUTE-DEFINITION-STRING IDENTIFIER="{ref}" LONG-NAME="{name}" {STAMP}>'
            "<TYPE><DATATYPE-DEFINITION-STRING-REF>S</DATATYPE-DEFINITION-STRING-REF></TYPE>"
            "</ATTRIBUTE-DEFINITION-STRING>" for ref, name in pairs)

    return f"""<?xml version="1.0" encoding="UTF-8"?>
<REQ-IF xmlns="http://www.omg.org/spec/ReqIF/20110401/reqif.xsd">
<THE-HEADER><REQ-IF-HEADER IDENTIFIER="hdr"><TITLE>t</TITLE></REQ-IF-HEADER></THE-HEADER>
<CORE-CONTENT><REQ-IF-CONTENT>
<DATATYPES><DATATYPE-DEFINITION-STRING IDENTIFIER="S" MAX-LENGTH="1000" {STAMP}/>
</DATATYPES>
<SPEC-TYPES><SPEC-OBJECT-TYPE IDENTIFIER="T" {STAMP}><SPEC-ATTRIBUTES>
{definitions(("id", "ReqIF.ForeignID"), ("h", "ReqIF.ChapterName"), ("t", "ReqIF.Text"),
             ("k", "Type"))}
</SPEC-ATTRIBUTES></SPEC-OBJECT-TYPE>
<SPECIFICATION-TYPE IDENTIFIER="ST" {STAMP}><SPEC-ATTRIBUTES>
{definitions(("p", "ReqIF.Prefix"))}</SPEC-ATTRIBUTES></SPECIFICATION-TYPE></SPEC-TYPES>
<SPEC-OBJECTS>
{spec_object("o1", value("id", "1"), value("h", "3 Actuator"))}
{spec_object("o2", value("id", "2"), value("h", "3.2 Performance"))}
{spec_object("o3", value("id", "12"), value("t", "The actuator shall slew."),
             value("k", "Functional"))}
{spec_object("o4", value("id", "13"), value("t", "At least 15 deg/s."),
             value("k", "slew_rate"))}
</SPEC-OBJECTS>
<SPECIFICATIONS><SPECIFICATION IDENTIFIER="sp" LONG-NAME="SRS" {STAMP}><TYPE>
<SPECIFICATION-TYPE-REF>ST</SPECIFICATION-TYPE-REF></TYPE>
<VALUES>{value("p", prefix)}</VALUES><CHILDREN>
{node("n1", "o1", node("n2", "o2", node("n3", "o3") + node("n4", "o4")))}
</CHILDREN></SPECIFICATION></SPECIFICATIONS>
</REQ-IF-CONTENT></CORE-CONTENT></REQ-IF>
"""


def test_doors_prefix_absolute_number_levels_and_kind_values(write: Any) -> None:
    path = write("srs.reqif", _doors_module("SRS-"))
    documents, _ = convert_file(path, build_field_map())
    entries = documents[0].data["requirements"]
    assert entries[:2] == [{"heading": "3 Actuator", "level": 1},
                           {"heading": "3.2 Performance", "level": 2}]
    prose, typed = entries[2:]
    assert prose["id"] == "SRS-12" and prose["kind"] == "text"
    assert "Type: Functional" in prose["tags"]  # 'Functional' is not a reqtool kind
    assert typed["id"] == "SRS-13" and typed["kind"] == "slew_rate"
    # the typed slew rate has no bound: a content finding, located at its SPEC-OBJECT line
    checked = check_sources([str(path)])
    missing = [f for f in checked.findings if f.requirement == "SRS-13"]
    line = _doors_module("SRS-").splitlines().index(
        next(t for t in _doors_module("SRS-").splitlines() if 'IDENTIFIER="o4"' in t)) + 1
    assert missing and missing[0].position is not None and missing[0].position.line == line


def test_check_in_place_formats_json_and_sarif(tmp_path: Path, cli: Cli, write: Any) -> None:
    path = write("srs.reqif", _doors_module("SRS-"))
    status, out, _ = cli("check", str(path), "--format", "json")
    assert status == 1
    findings = json.loads(out)["findings"]
    assert any(f["requirement"] == "SRS-13" and f["file"].endswith("srs.reqif")
               and f["line"] == 16 and f["location"].endswith("srs.reqif:16:1")
               for f in findings)
    status, out, _ = cli("check", str(path), "--format", "sarif")
    sarif = json.loads(out)
    uris = {r["locations"][0]["physicalLocation"]["artifactLocation"]["uri"]
            for r in sarif["runs"][0]["results"]}
    assert uris and all(u.endswith("srs.reqif") for u in uris)
    status, out, _ = cli("check", str(path), "--format", "junit")
    assert "SRS-13" in out and "<failure" in out


def test_exported_project_checked_in_place_gives_the_yaml_findings(tmp_path: Path,
                                                                   cli: Cli) -> None:
    """All bundled documents (six specifications in one ReqIF file) checked where they are:
    the same rules fire on the same requirements as on the YAML, each at its SPEC-OBJECT."""
    root = Path(__file__).parents[2]
    target = tmp_path / "project.reqif"
    status, _, err = cli("export", "--reqif", str(root / "requirements"), "-o", str(target))
    assert status == 0, err
    yaml_result = check_sources([str(root / "requirements")])
    reqif_result = check_sources([str(target)])
    assert len(reqif_result.documents) == len(yaml_result.documents) >= 6

    def fired(result: Any) -> list[tuple[str, str | None, str]]:
        return sorted((f.rule, f.requirement, f.message) for f in result.findings)

    assert fired(reqif_result) == fired(yaml_result)
    lines = target.read_text(encoding="utf-8").splitlines()
    for finding in reqif_result.findings:
        assert finding.file.endswith("project.reqif")
        if finding.requirement is not None and finding.position is not None:
            assert "<SPEC-OBJECT " in lines[finding.position.line - 1]
