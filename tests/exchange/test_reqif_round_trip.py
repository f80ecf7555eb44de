"""YAML -> ReqIF -> YAML keeps everything reqtool models, and the ReqIF is valid ReqIF 1.0."""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path

import pytest

from reqtool.exchange.exporting import collect_documents
from reqtool.exchange.reqif_export import render_reqif
from reqtool.load.model import RequirementDocument
from reqtool.load.yaml_reader import read_yaml
from tests.conftest import REQUIREMENTS

Cli = Callable[..., tuple[int, str, str]]
Write = Callable[[str, str], Path]

RICH = '''\
document: "Every field: yes, <all> & \\"quoted\\""
source: Test source
description: |
  Two lines,
  \tone with a tab.
version: "1.0"
requirements:
  - id: R-1
    title: "yes"
    kind: vector_angle
    max: 0.0872664625997 rad
    min: 300 arcmin
    text: |-
      The TVC shall deflect ±5°.
        Indented line, & <markup>, "quotes", 'single'.
      # not a comment
    rationale: "trailing   spaces kept inside"
    source: Paper, Table 1
    status: approved
    tags: [tvc, "a, b", "x\\ny", "[bracket]"]
  - id: R-2
    kind: slew_rate
    min: 15.123456789 deg/s
    derived_from: [R-1, OTHER-9]
  - id: R:3/a.b
    kind: bandwidth
    min: 62.8 rad/s
    max: 12 Hz
    amplitude: 0.23 deg
    criterion: both
    derived_from: [R-2]
  - id: R-4
    kind: duty_cycle
    points:
      - {amplitude: 1.5 deg, frequency: 1.5 Hz, duration: 10 s}
      - {amplitude: 0.5 deg, frequency: 3 Hz}
  - id: R-5
    kind: duty_cycle
    amplitude: 2 deg
    frequency: 0.5 Hz
    duration: 2 min
  - {id: R-6, kind: operating_time, min: 40 s, max: 1.5e2 s}
  - {id: R-7, kind: steady_state_error, max: 0.1 deg}
  - {id: R-8, kind: overshoot, max: 10 %}
  - {id: R-9, kind: acceleration, min: 500 deg/s^2}
  - {id: R-10, kind: stability_margin, gain_margin: 6 dB, phase_margin: 45 deg}
  - {id: R-11, kind: joint_torque, max: 5000 N*m}
  - {id: R-12, kind: geometry, dimension: stroke, max: 0.12 m}
  - id: R-13
    kind: controllability
    attitude_error: 2 deg
    wind_factor: 4
    verified_by:
      - {method: analysis, artifact: analyses/x.yaml, result: r, criterion: "min >= result"}
      - {method: review, text: "Design review.\\nSecond line."}
  - {id: R-14, kind: overshoot, max: 5 %, title: ""}
'''


def _model(path: Path) -> RequirementDocument:
    return RequirementDocument.model_validate(read_yaml(path).data)


def _round_trip(sources: list[Path], tmp_path: Path, cli: Cli) -> dict[str, Path]:
    reqif = tmp_path / "out.reqif"
    status, _, err = cli("export", "--reqif", *map(str, sources), "-o", str(reqif))
    assert status == 0, err
    back = tmp_path / "back"
    status, _, err = cli("import", str(reqif), "-o", str(back))
    assert status == 0, err
    return {p.name: p for p in back.rglob("*.yaml")}


def test_every_field_survives_the_round_trip(write: Write, tmp_path: Path, cli: Cli) -> None:
    source = write("project/rich.yaml", RICH)
    back = _round_trip([source], tmp_path, cli)
    assert set(back) == {"rich.yaml"}
    original, returned = _model(source), _model(back["rich.yaml"])
    assert returned == original
    # the digits and the unit as written, not the six digits of Quantity.__str__
    angle = returned.requirements[0]
    assert angle.max is not None and angle.max.magnitude == 0.0872664625997
    assert angle.max.unit == "rad"


def test_bundled_documents_survive_the_round_trip(tmp_path: Path, cli: Cli) -> None:
    sources = sorted(REQUIREMENTS.glob("*.yaml"))
    back = _round_trip(sources, tmp_path, cli)
    assert set(back) == {p.name for p in sources}
    for path in sources:
        assert _model(back[path.name]) == _model(path), path.name


def test_round_trip_changes_are_caught(write: Write, tmp_path: Path, cli: Cli) -> None:
    """The comparison above can fail: a changed digit makes the models differ."""
    source = write("project/rich.yaml", RICH)
    back = _round_trip([source], tmp_path, cli)["rich.yaml"]
    back.write_text(back.read_text(encoding="utf-8").replace("15.123456789", "15.12345679"),
                    encoding="utf-8")
    assert _model(back) != _model(source)


def test_export_is_valid_reqif_with_relations(write: Write, tmp_path: Path) -> None:
    xmlschema = pytest.importorskip("xmlschema")
    import reqif

    source = write("project/rich.yaml", RICH)
    text = render_reqif(collect_documents([str(source)]))
    schema = xmlschema.XMLSchema(str(Path(reqif.__file__).parent / "reqif_schema/reqif.xsd"))
    out = tmp_path / "x.reqif"
    out.write_text(text, encoding="utf-8")
    errors = [str(e.reason) for e in schema.iter_errors(str(out))]
    assert errors == []
    # derived_from links inside the export are SPEC-RELATIONs other tools show as links
    assert text.count("<SPEC-RELATION ") == 2
    assert "ReqIF.ForeignID" in text and "ReqIF.Text" in text


def test_export_to_stdout_and_reqifz(write: Write, tmp_path: Path, cli: Cli) -> None:
    source = write("project/rich.yaml", RICH)
    status, out, _ = cli("export", "--reqif", str(source))
    assert status == 0 and out.startswith("<?xml") and "R:3/a.b" in out
    archive = tmp_path / "out.reqifz"
    status, _, err = cli("export", "--reqif", str(source), "-o", str(archive))
    assert status == 0, err
    status, _, err = cli("import", str(archive), "-o", str(tmp_path / "z"))
    assert status == 0, err
    assert _model(tmp_path / "z" / "rich.yaml") == _model(source)


@pytest.mark.parametrize(("text", "words", "line"), [
    ("document: X\nrequirements:\n  - {id: A, kind: vector_angle, max: 5}\n", "no unit", 3),
    ("document: X\nrequirements:\n  - {id: A, kind: vector_angle, maxx: 5 deg}\n",
     "unknown field", 3),
    ('document: X\nrequirements:\n  - {id: A, kind: overshoot, max: 1 %, title: "a\\x01"}\n',
     "U+0001", 3),
])
def test_export_refuses_what_it_cannot_model(text: str, words: str, line: int, write: Write,
                                             tmp_path: Path, cli: Cli) -> None:
    source = write("bad.yaml", text)
    out = tmp_path / "out.reqif"
    status, stdout, err = cli("export", "--reqif", str(source), "-o", str(out))
    assert status == 2
    assert err.count("\n") == 1 and words in err and f"bad.yaml:{line}:" in err, err
    assert "Traceback" not in err and stdout == ""
    assert not out.exists()


def test_export_refuses_duplicate_ids(write: Write, tmp_path: Path, cli: Cli) -> None:
    a = write("p/a.yaml", "document: A\nrequirements:\n  - {id: X-1, kind: overshoot, max: 1 %}\n")
    b = write("p/b.yaml", "document: B\nrequirements:\n  - {id: X-1, kind: overshoot, max: 2 %}\n")
    status, _, err = cli("export", "--reqif", str(a), str(b), "-o", str(tmp_path / "o.reqif"))
    assert status == 2 and "X-1" in err and "cannot export" in err
    assert not (tmp_path / "o.reqif").exists()


def test_text_is_xhtml_and_survives_the_strictdoc_reqif_parser(tmp_path: Path, cli: Cli,
                                                                write: Write) -> None:
    """StrictDoc's ``reqif`` library (what StrictDoc imports with) reads our text back as it
    was: non-ASCII (±3°), markup characters and line breaks."""
    from reqif.models.reqif_types import SpecObjectAttributeType
    from reqif.parser import ReqIFParser

    from reqtool.exchange.reqif_import import xhtml_text

    text = "The nozzle shall deflect ±3° within 0.1 s <in> any & direction.\nSecond line: µ."
    source = write("req/a.yaml", "document: D\nrequirements:\n  - id: D-1\n"
                   "    kind: vector_angle\n    max: 3 deg\n"
                   f"    text: {json.dumps(text, ensure_ascii=False)}\n")
    status, _, err = cli("export", "--reqif", str(source.parent), "-o",
                         str(tmp_path / "out.reqif"))
    assert status == 0, err
    bundle = ReqIFParser.parse(str(tmp_path / "out.reqif"))
    values = [a for o in bundle.core_content.req_if_content.spec_objects
              for a in o.attributes if a.definition_ref.endswith("-text")]
    assert [a.attribute_type for a in values] == [SpecObjectAttributeType.XHTML]
    # what an XHTML reader shows: the characters, with the <br/> as a line break
    assert xhtml_text(values[0].value_stripped_xhtml) == text
    assert "Â" not in values[0].value_stripped_xhtml
    status, _, err = cli("import", str(tmp_path / "out.reqif"), "-o", str(tmp_path / "back"))
    assert status == 0, err
    back = read_yaml(next((tmp_path / "back").glob("*.yaml"))).data["requirements"][0]
    assert back["text"] == text
