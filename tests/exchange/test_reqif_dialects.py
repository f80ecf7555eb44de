"""Each loss of issue 20 on a real export of the tool that has it (tests/data/reqif-samples,
see its README for the origin of each file): every SPEC-OBJECT arrives as one entry, with
its structure, its links and its text; what cannot be kept is a located note."""

from __future__ import annotations

import re
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from reqtool.exchange.field_mapping import build_field_map
from reqtool.exchange.imported import ImportedDocument
from reqtool.exchange.importing import convert_file
from reqtool.load.yaml_reader import read_yaml
from tests.processes import run_tool

Cli = Callable[..., tuple[int, str, str]]
SAMPLES = Path(__file__).parents[1] / "data" / "reqif-samples"


def _convert(name: str) -> tuple[list[ImportedDocument], list[dict[str, Any]], str]:
    documents, _ = convert_file(SAMPLES / name, build_field_map())
    entries = [e for doc in documents for e in doc.data["requirements"]]
    return documents, entries, "\n".join(n for doc in documents for n in doc.notes)


def _by_id(entries: list[dict[str, Any]]) -> dict[str, dict[str, Any]]:
    return {e["id"]: e for e in entries if "id" in e}


def _object_count(name: str) -> int:
    import zipfile

    path = SAMPLES / name
    if path.suffix == ".reqifz":
        with zipfile.ZipFile(path) as archive:
            text = "".join(archive.read(n).decode() for n in archive.namelist()
                           if n.endswith(".reqif"))
    else:
        text = path.read_text(encoding="utf-8")
    return len(re.findall(r"<SPEC-OBJECT\s", text))


@pytest.fixture(scope="module")
def ertms() -> tuple[list[ImportedDocument], list[dict[str, Any]], str]:
    """The 3,767-object subset-026 chapter 3 (18 MB inflated): imported once (~4 s)."""
    return _convert("ertms_subset026_chapter3.reqifz")


@pytest.mark.parametrize("name", sorted(p.name for p in SAMPLES.glob("*.reqif*")
                                        if "ertms" not in p.name))
def test_every_spec_object_is_one_entry(name: str) -> None:
    """Heading bodies add one entry each (counted in their note); nothing else differs."""
    _, entries, notes = _convert(name)
    bodies = re.search(r"(\d+) headings have body text", notes)
    assert len(entries) == _object_count(name) + (int(bodies[1]) if bodies else 0)


def test_ertms_chapter_every_object_headings_titled_and_nesting(ertms: Any) -> None:
    _documents, entries, notes = ertms
    assert len(entries) == 3767 == _object_count("ertms_subset026_chapter3.reqifz")
    headings = [e["heading"] for e in entries if "heading" in e]
    assert len(headings) == 307
    # titles with their section number, never the XML IDENTIFIER ('_3.3')
    assert "3.3 Introduction" in headings and not any(h.startswith("_") for h in headings)
    requirements = _by_id(entries)
    empty = [r for r in requirements.values() if r["text"] == ""]
    assert len(empty) == 358  # the placeholders, kept with their attributes
    assert sum(1 for r in empty if r.get("tags")) > 300
    assert "358 SPEC-OBJECTs have no text" in notes
    # a table nested under its placeholder keeps it as its parent
    assert requirements["3.1[2].[t]"]["derived_from"] == ["3.1[2]"]
    assert requirements["3.1[2].[t]"]["text"].startswith("| Issue Number")
    # the figures link to the images the import writes beside the documents
    linked = [r for r in requirements.values() if "](ertms_subset026_chapter3.attachments/"
              "media/" in r["text"]]
    assert len(linked) > 200 and "embedded objects name files" not in notes
    # the 496 relations: 488 kept as tags, the 8 from headings listed with their line
    tags = sum(1 for r in requirements.values() for t in r.get("tags", [])
               if t.startswith("relation "))
    assert tags == 488
    assert re.search(r"8 relations start at an object that cannot hold a link.*"
                     r"chapter3\.reqif:\d+", notes)


def test_rmf_tc1100_nested_hierarchy_is_parent_links() -> None:
    _, entries, _ = _convert("tc1100_guide.reqif")
    parents = {e["id"]: e.get("derived_from") for e in entries}
    assert parents == {"1": None, "1.1": ["1"], "1.1.1": ["1.1"], "1.2": ["1"], "2": None}


def test_objects_without_text_are_kept_with_their_attributes() -> None:
    _, entries, notes = _convert("doors01_date.reqif")  # a DOORS user's export: 1 object
    assert entries == [{"id": "1", "kind": "text", "text": "",
                        "tags": ["ReqIF.ForeignCreatedOn: 2010-05-21T00:00:00"]}]
    assert "1 SPEC-OBJECTs have no text" in notes
    assert re.search(r"1 SPEC-OBJECTs are in no SPECIFICATION's hierarchy \(the first at "
                     r".*doors01_date\.reqif:\d+\); added at the end", notes)
    _, entries, _ = _convert("rmf02_sample.reqif")  # ProR: an author and an age, no text
    assert [(e["text"], e["tags"]) for e in entries] == [
        ("", ["Author: Max Mustermann", "Age: 2"]), ("", ["Author: Hugo", "Age: 10"])]
    assert entries[1]["derived_from"] == [entries[0]["id"]]  # nested under the first


def test_doors_next_fragment_without_types() -> None:
    _, entries, notes = _convert("doors_next04_user.reqif")
    assert len(entries) == 1 and entries[0]["text"] == "<FOOOOO> BAR"
    assert re.search(r"11 attribute values name an ATTRIBUTE-DEFINITION the file does not "
                     r"hold; kept under that reference: .* at line 16", notes)


def test_simulink_requirements_are_requirements_with_both_links() -> None:
    _, entries, notes = _convert("simulink_reqs_and_links.reqif")
    assert not [e for e in entries if "heading" in e]
    by_id = _by_id(entries)
    assert [by_id[str(n)]["text"] for n in (1, 5, 4, 3, 2, 6)] == [
        "Req1", "Req2", "Req3", "Req4", "Req5", "Req6"]
    assert by_id["4"]["tags"] == ["relation Relate: 6"]  # requirement -> requirement
    assert "relation Implement: 1" in by_id["localvdp:6"]["tags"]  # model block -> req
    assert "'#1' as '1'" in notes


def test_doors_readable_ids_before_guids() -> None:
    _, entries, _ = _convert("doors03_user.reqif")  # IDENTIFIER _39_<GUID>, no ForeignID
    assert entries[0]["id"] == "39"
    _, entries, _ = _convert("doors_spielwiese_ole.reqifz")
    assert [e.get("id") for e in entries] == [None, "SP2", "SP3", "SP5"]


def test_cdp4_xhtml_statement_is_the_text() -> None:
    _, entries, notes = _convert("cdp4_output.reqif")
    first = _by_id(entries)["specobject_1"]
    assert first["text"] == "The mission duration shall not exceed 3 months from launch."
    assert "string attribute: a string value" in first["tags"]
    assert "'xhtml attribute' of specobject_1" in notes
    # a link to an object not in the file: kept, and located
    assert "relation Specification Relation Type: unknown-specobject" in first["tags"]
    assert re.search(r"links into other documents.*cdp4_output\.reqif:\d+", notes)


def test_polarion_heading_body_text_is_kept() -> None:
    _, entries, notes = _convert("polarion_sample1.reqif")
    heading = next(i for i, e in enumerate(entries) if "heading" in e)
    body = entries[heading + 1]
    assert body["kind"] == "text" and body["text"]
    assert "1 headings have body text; kept as a text requirement" in notes


def test_doors_ole_image_is_linked_and_written(tmp_path: Path, cli: Cli) -> None:
    status, _, err = cli("import", str(SAMPLES / "doors_spielwiese_ole.reqifz"), "-o",
                         str(tmp_path))
    assert status == 0, err
    path = next(tmp_path.glob("*.yaml"))
    text = next(r["text"] for r in read_yaml(path).data["requirements"]
                if r.get("id") == "SP5")
    link = re.fullmatch(r"!\[OLE Object\]\((?P<target>[^)]+\.png)\)", text)
    assert link is not None
    assert (path.parent / link["target"]).read_bytes().startswith(b"\x89PNG")


def test_fmstudio_file_reads_with_located_notes(cli: Cli, tmp_path: Path) -> None:
    """fmStudio writes an XHTML default value as an attribute (the ``reqif`` parser stopped
    with "'NoneType' object has no attribute 'nsmap'"); its images are not in the file."""
    _documents, entries, notes = _convert("fmstudio_datatype_demo.reqif")
    assert [e["id"] for e in entries][::2] == ["REQ-1", "REQ-2"] and len(entries) == 3
    assert any(t.startswith("XHTML: Embedded Image: ![") and t.endswith(
        "](Datatype-Demo/ReqIF.png)") for t in _by_id(entries)["REQ-1"]["tags"])
    assert re.search(r"TOOL-EXTENSIONS of .*fmStudio.* \(.*fmstudio_datatype_demo\.reqif:"
                     r"\d+\)", notes)
    assert "embedded objects name files the import does not have (Datatype-Demo/ReqIF.png" \
        in notes
    status, _, err = cli("import", str(SAMPLES / "fmstudio_datatype_demo.reqif"), "-o",
                         str(tmp_path))
    assert status == 0 and "Traceback" not in err and "nsmap" not in err


def test_unknown_constructs_are_located_notes(write: Any) -> None:
    text = (SAMPLES / "tc1100_guide.reqif").read_text(encoding="utf-8")
    text = text.replace("<SPEC-OBJECTS>", "<SPEC-OBJECTS>", 1).replace(
        "</SPEC-RELATIONS>", "</SPEC-RELATIONS><VENDOR-THING/>", 1) if "</SPEC-RELATIONS>" \
        in text else text.replace("<SPECIFICATIONS>", "<VENDOR-THING/><SPECIFICATIONS>", 1)
    text = text.replace("<ATTRIBUTE-VALUE-STRING ", "<ATTRIBUTE-VALUE-COLOUR X='1'/>"
                        "<ATTRIBUTE-VALUE-STRING ", 1)
    path = write("odd.reqif", text)
    documents, _ = convert_file(path, build_field_map())
    notes = "\n".join(documents[0].notes)
    assert re.search(r"<VENDOR-THING> is not a ReqIF content section; not read "
                     r"\(.*odd\.reqif:\d+\)", notes)
    assert re.search(r"unknown kind <ATTRIBUTE-VALUE-COLOUR>; not read \(.*odd\.reqif:\d+\)",
                     notes)


def test_relations_and_levels_go_back_out(tmp_path: Path, cli: Cli, write: Any) -> None:
    """A real export (9 'realizes' relations) imported, exported and read by the ``reqif``
    library's parser: the relations are SPEC-RELATIONs again, of their type."""
    from reqif.parser import ReqIFParser

    status, _, err = cli("import", str(SAMPLES / "fmstudio_traceability_template.reqif"),
                         "-o", str(tmp_path / "yaml"))
    assert status == 0, err
    out = tmp_path / "back.reqif"
    status, _, err = cli("export", "--reqif", str(tmp_path / "yaml"), "-o", str(out))
    assert status == 0, err
    bundle = ReqIFParser.parse(str(out))
    content = bundle.core_content.req_if_content
    names = {t.identifier: t.long_name for t in content.spec_types}
    kinds = [names[r.relation_type_ref] for r in content.spec_relations]
    assert kinds.count("realizes") == 9
    _assert_schema_valid(out)
    status, _, err = cli("import", str(out), "-o", str(tmp_path / "again"))
    assert status == 0, err
    first = {p.name: read_yaml(p).data for p in (tmp_path / "yaml").glob("*.yaml")}
    again = {p.name: read_yaml(p).data for p in (tmp_path / "again").glob("*.yaml")}
    assert again == first


def _assert_schema_valid(path: Path) -> None:
    """``path`` against the OMG ReqIF 1.0 schema (the copy the ``reqif`` library ships)."""
    xmlschema = pytest.importorskip("xmlschema")
    import reqif

    schema = xmlschema.XMLSchema(str(Path(reqif.__file__).parent / "reqif_schema/reqif.xsd"))
    assert [str(e.reason) for e in schema.iter_errors(str(path))] == []


NESTED = """\
document: Nested
requirements:
  - {heading: 3 Actuator, level: 1}
  - {heading: 3.1.1.1 Deep, level: 4}
  - {id: P-1, kind: text, text: The actuator shall move.}
  - {id: C-1, kind: text, text: It shall move fast., derived_from: [P-1]}
  - {id: C-2, kind: text, text: It shall move far., derived_from: [P-1]}
  - {id: Q-1, kind: text, text: It shall stop., tags: ["relation realizes: P-1"]}
  - {heading: 3.2 Other, level: 2}
"""


def test_heading_levels_and_nesting_survive_export_and_import(tmp_path: Path, cli: Cli,
                                                              write: Any) -> None:
    from reqif.parser import ReqIFParser

    source = write("p/nested.yaml", NESTED)
    out = tmp_path / "x.reqif"
    status, _, err = cli("export", "--reqif", str(source), "-o", str(out))
    assert status == 0, err
    _assert_schema_valid(out)
    bundle = ReqIFParser.parse(str(out))
    spec = bundle.core_content.req_if_content.specifications[0]
    objects = bundle.lookup.spec_objects_lookup

    def name(node: Any) -> str:
        return str(objects[node.spec_object].long_name)

    deep = spec.children[0].children[0]
    assert name(deep) == "3.1.1.1 Deep"
    parent = deep.children[0]
    assert name(parent) == "P-1" and [name(c) for c in parent.children] == ["C-1", "C-2"]
    assert [name(n) for n in deep.children] == ["P-1", "Q-1"]
    relation_types = {t.identifier: t.long_name
                      for t in bundle.core_content.req_if_content.spec_types}
    assert sorted(relation_types[r.relation_type_ref]
                  for r in bundle.core_content.req_if_content.spec_relations) == [
        "derived from", "derived from", "realizes"]
    status, _, err = cli("import", str(out), "-o", str(tmp_path / "back"))
    assert status == 0, err
    back = read_yaml(tmp_path / "back" / "nested.yaml").data
    assert back == read_yaml(source).data  # level 4 stays 4 (its depth is 2)


def test_strictdoc_reads_the_export(tmp_path: Path, cli: Cli, write: Any) -> None:
    """StrictDoc's own ReqIF import (``strictdoc convert x.reqif DIR``) reads what reqtool
    writes: the nested requirements and their statements arrive in its .sdoc."""
    import shutil
    import sys

    pytest.importorskip("strictdoc")
    strictdoc = shutil.which("strictdoc", path=str(Path(sys.executable).parent))
    assert strictdoc is not None
    source = write("p/nested.yaml", NESTED)
    out = tmp_path / "x.reqif"
    status, _, err = cli("export", "--reqif", str(source), "-o", str(out))
    assert status == 0, err
    run = run_tool([strictdoc, "convert", "--output-format", "sdoc", out, tmp_path / "sdoc"],
                   timeout=120)
    assert run.returncode == 0, (run.stdout + run.stderr)[-2000:]
    text = "".join(p.read_text(encoding="utf-8") for p in (tmp_path / "sdoc").rglob("*.sdoc"))
    for statement in ("The actuator shall move.", "It shall move fast.", "It shall stop."):
        assert statement in text
    assert "TITLE: 3.1.1.1 Deep\nHEADING_LEVEL: 4" in text
    # C-1 is a child of P-1 in StrictDoc's tree, and its parent link is a relation
    child = text.index("UID: C-1")
    assert text.index("UID: P-1") < child < text.index("[[/REQTOOL_REQUIREMENT]]")
    assert "- TYPE: Parent\n  VALUE: P-1" in text[child:]
