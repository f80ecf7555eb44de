"""Section 1 of issue 11: `kind: text` requirements and headings in the document format."""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import jsonschema
import pytest

from reqtool.load.documents import load_document
from reqtool.load.model import Heading, RequirementDocument, TextRequirement
from reqtool.load.yaml_reader import read_yaml
from tests.conftest import ROOT

Write = Callable[[str, str], Path]
Cli = Callable[..., tuple[int, str, str]]
SCHEMA = json.loads((ROOT / "schema" / "requirement-document.schema.json").read_text("utf-8"))

OUTLINED = """\
    document: Outlined
    requirements:
      - heading: 3 Actuation system
        level: 1
      - id: T-1
        kind: vector_angle
        max: 5 deg
      - heading: 3.2 Actuator performance
        level: 2
      - id: T-2
        kind: text
        text: The actuator shall provide a slew rate of at least 15 °/s.
      - heading: 3.2.1 Frequency response
        level: 3
      - id: T-3
        kind: text
        text: The bandwidth shall be at least 10 Hz at ±0.1°.
      - heading: 4 Verification
      - id: T-4
        kind: overshoot
        max: 10 %
    """


def test_headings_form_an_outline_and_requirements_belong_to_them(write: Write) -> None:
    doc = load_document(write("o.yaml", OUTLINED))
    assert doc.findings == []
    assert doc.items == 4, "headings are not requirements"
    assert [(h.title, h.level) for h in doc.headings] == [
        ("3 Actuation system", 1), ("3.2 Actuator performance", 2),
        ("3.2.1 Frequency response", 3), ("4 Verification", 1)]
    assert [h.title for h in doc.headings[2].path()] == [
        "3 Actuation system", "3.2 Actuator performance", "3.2.1 Frequency response"]
    assert doc.headings[3].parent is None
    sections = {e.requirement.id: e.section.title if e.section else None for e in doc.entries}
    assert sections == {"T-1": "3 Actuation system", "T-2": "3.2 Actuator performance",
                        "T-3": "3.2.1 Frequency response", "T-4": "4 Verification"}
    assert isinstance(doc.entries[1].requirement, TextRequirement)
    assert [e.index for e in doc.entries] == [1, 3, 5, 7], "indices are list positions"


def test_a_lower_level_after_a_deeper_one_closes_the_deeper_section(write: Write) -> None:
    doc = load_document(write("o.yaml", """\
        document: D
        requirements:
          - {heading: A, level: 1}
          - {heading: A.1.1, level: 3}
          - {heading: A.2, level: 2}
          - {id: X, kind: text, text: The actuator shall move.}
        """))
    a, a11, a2 = doc.headings
    assert a11.parent is a and a2.parent is a
    assert doc.entries[0].section is a2


@pytest.mark.parametrize(("entry", "rule", "words"), [
    ("{heading: H, id: H-1}", "unknown-field", "a heading has no id"),
    ("{heading: H, level: 0}", "invalid-value", "greater than or equal to 1"),
    ("{heading: '', level: 1}", "invalid-value", "at least 1 character"),
    ("{heading: H, levle: 2}", "unknown-field", "did you mean 'level'?"),
    ("{id: T-1, kind: text}", "missing-field", "missing field 'text'"),
    ("{id: T-1, kind: text, text: 5}", "invalid-value", "text: must be text"),
    ("{heading: H, kind: text, id: T-1, text: x}", "unknown-field", "unknown field 'heading'"),
])
def test_bad_headings_and_text_requirements_are_located_findings(
        write: Write, entry: str, rule: str, words: str) -> None:
    doc = load_document(write("bad.yaml", f"document: D\nrequirements:\n  - {entry}\n"))
    assert [(f.rule, f.line) for f in doc.findings] == [(rule, 3)]
    assert words in doc.findings[0].message


def test_a_misspelt_field_is_one_finding(write: Write) -> None:
    doc = load_document(write("t.yaml", """\
        document: D
        requirements:
          - id: T-1
            kind: overshoot
            maximum: 10 %
        """))
    assert [(f.rule, f.message) for f in doc.findings] == [
        ("unknown-field", "unknown field 'maximum'; did you mean 'max'?")]


def _schema_errors(data: Any) -> list[str]:
    validator = jsonschema.Draft202012Validator(SCHEMA)
    return [e.message for e in validator.iter_errors(data)]


def test_the_committed_schema_accepts_headings_and_text_requirements(write: Write) -> None:
    data = read_yaml(write("o.yaml", OUTLINED)).data
    assert _schema_errors(data) == []
    model = RequirementDocument.model_validate(data)
    assert [type(r).__name__ for r in model.requirements][:3] == [
        "Heading", "VectorAngle", "Heading"]
    assert [r.id for r in model.requirement_list()] == ["T-1", "T-2", "T-3", "T-4"]


@pytest.mark.parametrize(("entry", "words"), [
    ({"heading": "H", "id": "H-1"}, "Additional properties"),
    ({"heading": "H", "level": 0}, "less than the minimum"),
    ({"id": "T-1", "kind": "text"}, "'text' is a required property"),
    ({"id": "T-1", "kind": "text", "text": "x", "heading": "H"}, "Additional properties"),
])
def test_the_schema_rejects_what_the_loader_rejects(entry: dict[str, Any], words: str,
                                                    write: Write) -> None:
    messages = " ".join(
        c.message for e in jsonschema.Draft202012Validator(SCHEMA).iter_errors(
            {"document": "D", "requirements": [entry]}) for c in [e, *(e.context or [])])
    assert words in messages
    path = write("x.yaml", "document: D\nrequirements:\n  - " + json.dumps(entry) + "\n")
    assert load_document(path).findings, "the loader rejects it too"


def test_reqif_export_nests_requirements_under_their_headings(write: Write, cli: Cli,
                                                               tmp_path: Path) -> None:
    from lxml import etree

    write("o.yaml", OUTLINED)
    out = tmp_path / "o.reqif"
    status, _, err = cli("export", "--reqif", str(tmp_path / "o.yaml"), "-o", str(out))
    assert status == 0, err
    assert "exported 4 requirements" in err
    ns = {"r": "http://www.omg.org/spec/ReqIF/20110401/reqif.xsd"}
    tree = etree.parse(str(out))
    names = {o.get("IDENTIFIER"): o.get("LONG-NAME")
             for o in tree.iterfind(".//r:SPEC-OBJECT", ns)}

    def outline(node: Any, depth: int) -> list[tuple[int, str]]:
        rows = []
        for child in node.iterfind("r:CHILDREN/r:SPEC-HIERARCHY", ns):
            ref = child.findtext("r:OBJECT/r:SPEC-OBJECT-REF", namespaces=ns)
            rows.append((depth, names[ref]))
            rows += outline(child, depth + 1)
        return rows

    spec = tree.find(".//r:SPECIFICATION", ns)
    assert outline(spec, 1) == [
        (1, "3 Actuation system"), (2, "T-1"), (2, "3.2 Actuator performance"), (3, "T-2"),
        (3, "3.2.1 Frequency response"), (4, "T-3"), (1, "4 Verification"), (2, "T-4")]
    chapter = tree.find(".//r:ATTRIBUTE-DEFINITION-STRING[@LONG-NAME='ReqIF.ChapterName']", ns)
    assert chapter is not None


def test_heading_model_defaults_to_level_one() -> None:
    assert Heading(heading="1 Scope").level == 1


def test_html_report_shows_the_outline_and_excel_the_section(write: Write) -> None:
    import io
    import re

    import openpyxl

    from reqtool.report.html_report import render_html
    from reqtool.report.report_data import build_report
    from reqtool.report.xlsx_report import render_xlsx
    from reqtool.verify.runner import verify_project

    path = write("o.yaml", OUTLINED)
    write("reqtool.toml", "required = []\n")
    data = build_report(verify_project([path], plots=False))
    html = render_html(data)
    outline = html.split('<h2 id="outline">', 1)[1].split("<h2", 1)[0]
    lines = re.findall(r'<li style="margin-left: ([\d.]+)rem">(.*?)</li>', outline)
    shown = [(float(margin), re.sub(r"<[^>]+>", "", body).strip()) for margin, body in lines]
    assert shown == [(0.0, "3 Actuation system"), (1.5, "T-1"),
                     (1.5, "3.2 Actuator performance"), (3.0, "T-2"),
                     (3.0, "3.2.1 Frequency response"), (4.5, "T-3"),
                     (0.0, "4 Verification"), (1.5, "T-4")]
    assert 'href="#req-1">T-1</a>' in outline
    sheet = openpyxl.load_workbook(io.BytesIO(render_xlsx(data)))["Requirements"]
    rows = list(sheet.iter_rows(values_only=True))
    column = rows[0].index("section")
    assert {r[0]: r[column] for r in rows[1:]}["T-3"] == (
        "3 Actuation system › 3.2 Actuator performance › 3.2.1 Frequency response")
