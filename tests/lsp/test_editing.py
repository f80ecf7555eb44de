"""Hover, code actions, completion and go to definition, over JSON-RPC as an editor asks."""

from __future__ import annotations

import math
import re
from pathlib import Path
from typing import Any

import yaml

from reqtool.load.model import KIND_NAMES
from reqtool.load.quantities import KINDS, parse_quantity
from reqtool.lsp.completion import UNITS
from tests.lsp.lsp_client import LspClient, apply_edits


def hover(server: LspClient, file_uri: str, line: int, character: int) -> str:
    result = server.request("textDocument/hover", {
        "textDocument": {"uri": file_uri}, "position": {"line": line, "character": character}})
    assert result is not None
    text: str = result["contents"]["value"]
    return text


def number(pattern: str, text: str) -> float:
    found = re.search(pattern, text)
    assert found is not None, (pattern, text)
    return float(found[1])


def line_of(text: str, needle: str) -> int:
    return next(i for i, line in enumerate(text.split("\n")) if needle in line)


def test_hover_gives_the_envelope_figures_computed_from_the_document(
        project: Path, server: LspClient) -> None:
    path = project / "requirements" / "ariane5.yaml"
    text = path.read_text(encoding="utf-8")
    data = yaml.safe_load(text)
    by_kind = {r["kind"]: r for r in data["requirements"]}
    beta = float(by_kind["vector_angle"]["max"].split()[0])       # deg
    rate = float(by_kind["slew_rate"]["min"].split()[0])          # deg/s
    frequency = float(by_kind["bandwidth"]["min"].split()[0])     # Hz
    file_uri = server.open(path)
    server.wait_diagnostics(file_uri)
    shown = hover(server, file_uri, line_of(text, "kind: bandwidth"), 6)
    # Eq. 4, Eq. 3 and Eq. 2 worked out here from the YAML's own numbers
    assert math.isclose(number(r"D_P = \*\*([\d.]+) Hz", shown), rate / (2 * math.pi * beta),
                        rel_tol=1e-3)
    assert math.isclose(number(r"reach at [\d.]+ Hz: \*\*±([\d.]+)°", shown),
                        rate / (2 * math.pi * frequency), rel_tol=1e-3)
    assert math.isclose(number(r"Slew rate needed at ±[\d.]+°.*?\*\*([\d.]+) °/s", shown),
                        2 * math.pi * frequency * beta, rel_tol=1e-3)
    assert by_kind["bandwidth"]["id"] in shown


def test_hover_on_a_quantity_gives_its_canonical_value(project: Path,
                                                       server: LspClient) -> None:
    text = ("document: Units\nrequirements:\n  - id: U-1\n    kind: vector_angle\n"
            "    max: 0.07 rad   # about 4 degrees\n  - id: U-2\n    kind: slew_rate\n"
            "    min: 0.5 rpm\n  - id: U-3\n    kind: duty_cycle\n    points:\n"
            "      - {amplitude: 1 deg, frequency: 500 mHz}\n")
    file_uri = server.open(project / "requirements" / "units.yaml", text)
    server.wait_diagnostics(file_uri)
    shown = hover(server, file_uri, 4, 6)
    assert math.isclose(number(r"\*\*([\d.]+)°\*\*", shown), 0.07 * 180 / math.pi, rel_tol=1e-5)
    shown = hover(server, file_uri, 7, 6)
    assert math.isclose(number(r"\*\*([\d.]+) °/s\*\*", shown), 0.5 * 360 / 60, rel_tol=1e-5)
    shown = hover(server, file_uri, 11, 30)  # frequency of the first duty-cycle point
    assert math.isclose(number(r"\*\*([\d.]+) Hz\*\*", shown), 0.5, rel_tol=1e-9)
    # the duty-cycle point needs 2π f β = 2π · 0.5 Hz · 1° (Eq. 2)
    assert math.isclose(number(r"Hz needs \*\*([\d.]+) °/s", shown), math.pi, rel_tol=1e-3)


def test_hover_and_definition_on_a_parent_id(project: Path, server: LspClient) -> None:
    path = project / "requirements" / "vls1.yaml"
    text = path.read_text(encoding="utf-8")
    file_uri = server.open(path)
    server.wait_diagnostics(file_uri)
    row = line_of(text, "derived_from: [VLS-SYS-1]")
    column = text.split("\n")[row].index("VLS-SYS-1") + 3
    parent = next(r for r in yaml.safe_load(text)["requirements"] if r["id"] == "VLS-SYS-1")
    shown = hover(server, file_uri, row, column)
    assert parent["title"] in shown
    assert " ".join(parent["text"].split())[:60] in " ".join(shown.split())
    location = server.request("textDocument/definition", {
        "textDocument": {"uri": file_uri}, "position": {"line": row, "character": column}})
    assert location["uri"] == file_uri
    assert location["range"]["start"]["line"] == line_of(text, "id: VLS-SYS-1")
    # a parent in another file
    other = "document: Child\nrequirements:\n  - id: C-1\n    kind: overshoot\n" \
            "    max: 5 %\n    derived_from:\n      - VLS-TVC-2\n"
    child_uri = server.open(project / "requirements" / "child.yaml", other)
    server.wait_diagnostics(child_uri)
    location = server.request("textDocument/definition", {
        "textDocument": {"uri": child_uri}, "position": {"line": 6, "character": 9}})
    assert location["uri"] == file_uri
    assert location["range"]["start"]["line"] == line_of(text, "id: VLS-TVC-2")
    nothing = server.request("textDocument/definition", {
        "textDocument": {"uri": child_uri}, "position": {"line": 3, "character": 9}})
    assert nothing is None


def actions(server: LspClient, file_uri: str, line: int,
            diagnostics: list[dict[str, Any]]) -> list[dict[str, Any]]:
    result: list[dict[str, Any]] = server.request("textDocument/codeAction", {
        "textDocument": {"uri": file_uri},
        "range": {"start": {"line": line, "character": 0}, "end": {"line": line, "character": 0}},
        "context": {"diagnostics": [d for d in diagnostics
                                    if d["range"]["start"]["line"] == line]}})
    return result


def test_the_suggested_amplitude_is_added_as_one_line_and_fits_the_envelope(
        project: Path, server: LspClient) -> None:
    path = project / "requirements" / "ariane5.yaml"
    text = path.read_text(encoding="utf-8")
    file_uri = server.open(path)
    diagnostics, _ = server.wait_diagnostics(file_uri, version=1)
    finding = next(d for d in diagnostics if d["code"] == "bandwidth-without-amplitude")
    row = finding["range"]["start"]["line"]
    offered = actions(server, file_uri, row, diagnostics)
    add = next(a for a in offered if a["title"].startswith("Add the suggested amplitude"))
    assert add["kind"] == "quickfix" and add["diagnostics"][0]["code"] == finding["code"]
    fixed = apply_edits(text, add["edit"]["changes"][file_uri])
    before, after = text.split("\n"), fixed.split("\n")
    assert len(after) == len(before) + 1
    added = next(i for i, (a, b) in enumerate(zip(before, after, strict=False)) if a != b)
    assert after[:added] + after[added + 1:] == before  # every other byte kept
    assert re.fullmatch(r" {4}amplitude: [\d.]+ deg", after[added])
    # physics: the amplitude reaches 10 Hz with the document's 15 deg/s (Eq. 3)
    amplitude = float(after[added].split()[1])
    assert 0.9 * 15 / (2 * math.pi * 10) < amplitude <= 15 / (2 * math.pi * 10)
    server.change(file_uri, 2, fixed)
    diagnostics, _ = server.wait_diagnostics(file_uri, version=2)
    codes = {d["code"] for d in diagnostics}
    assert "bandwidth-without-amplitude" not in codes
    assert "bandwidth-exceeds-slew-rate" not in codes


def test_an_amplitude_beyond_the_envelope_is_lowered_to_the_reachable_one(
        project: Path, server: LspClient) -> None:
    path = project / "requirements" / "ariane5.yaml"
    text = path.read_text(encoding="utf-8").replace(
        "min: 10 Hz", 'min: 10 Hz\n    amplitude: "0.5 deg"   # from the old spec')
    file_uri = server.open(path, text)
    diagnostics, _ = server.wait_diagnostics(file_uri, version=1)
    finding = next(d for d in diagnostics if d["code"] == "bandwidth-exceeds-slew-rate")
    row = finding["range"]["start"]["line"]
    lower = next(a for a in actions(server, file_uri, row, diagnostics)
                 if a["title"].startswith("Lower the amplitude"))
    fixed = apply_edits(text, lower["edit"]["changes"][file_uri])
    assert fixed.split("\n")[row].endswith("   # from the old spec")
    new = fixed.split("\n")[row].split("amplitude:")[1].split("#")[0].strip()
    assert parse_quantity(new, (KINDS[0],)).value <= 15 / (2 * math.pi * 10)
    server.change(file_uri, 2, fixed)
    diagnostics, _ = server.wait_diagnostics(file_uri, version=2)
    assert "bandwidth-exceeds-slew-rate" not in {d["code"] for d in diagnostics}


def test_unknown_fields_kinds_and_links_are_renamed_to_the_closest_known_one(
        project: Path, server: LspClient) -> None:
    text = ("document: Typos\nrequirements:\n  - id: T-1\n    kind: vector_angel  # sic\n"
            "    max: 5 deg\n  - id: T-2\n    kind: bandwidth\n    min: 2 Hz\n"
            "    amplitud: 0.1 deg   # keep this comment\n    derived_from: [T-l]\n")
    file_uri = server.open(project / "requirements" / "typos.yaml", text)
    diagnostics, _ = server.wait_diagnostics(file_uri, version=1)
    fixed = text
    for row in (3, 8, 9):
        offered = actions(server, file_uri, row, diagnostics)
        assert offered, row
        fixed = apply_edits(fixed, offered[0]["edit"]["changes"][file_uri])
    assert fixed == text.replace("vector_angel", "vector_angle").replace(
        "amplitud:", "amplitude:").replace("[T-l]", "[T-1]")
    server.change(file_uri, 2, fixed)
    diagnostics, _ = server.wait_diagnostics(file_uri, version=2)
    assert {d["code"] for d in diagnostics}.isdisjoint(
        {"unknown-field", "invalid-value", "unknown-link"})


def test_unit_spellings_are_normalised_as_check_fix_does(project: Path,
                                                         server: LspClient) -> None:
    path = project / "requirements" / "ariane5.yaml"
    original = path.read_text(encoding="utf-8")
    text = original.replace("min: 15 deg/s", "min: 15 degrees/sec  # as written by hand")
    assert text != original
    file_uri = server.open(path, text)
    diagnostics, _ = server.wait_diagnostics(file_uri, version=1)
    row = line_of(text, "degrees/sec")
    offered = actions(server, file_uri, row, diagnostics)
    unit = next(a for a in offered if a["title"].startswith("Write '15 degrees/sec'"))
    fixed = apply_edits(text, unit["edit"]["changes"][file_uri])
    assert fixed == original.replace("min: 15 deg/s", "min: 15 deg/s  # as written by hand")
    # the same edit as `reqtool check --fix` makes on disk
    path.write_text(text, encoding="utf-8")
    import subprocess

    from tests.lsp.lsp_client import REQTOOL
    subprocess.run([REQTOOL, "check", "--fix", "requirements/ariane5.yaml"], cwd=project,
                   capture_output=True, check=False)
    assert path.read_text(encoding="utf-8") == fixed
    # two at once: the fix-all action equals `check --fix` on the whole file
    both = text.replace("max: 5 deg", "max: 5 degrees")
    assert both != text
    path.write_text(both, encoding="utf-8")
    server.change(file_uri, 2, both)
    diagnostics, _ = server.wait_diagnostics(file_uri, version=2)
    offered = actions(server, file_uri, 0, diagnostics)
    (fix_all,) = [a for a in offered if a["kind"] == "source.fixAll"]
    assert fix_all["title"] == "Normalise all 2 unit spellings of the file"
    subprocess.run([REQTOOL, "check", "--fix", "requirements/ariane5.yaml"], cwd=project,
                   capture_output=True, check=False)
    assert apply_edits(both, fix_all["edit"]["changes"][file_uri]) == path.read_text(
        encoding="utf-8")


def complete(server: LspClient, file_uri: str, line: int, character: int) -> list[str]:
    result = server.request("textDocument/completion", {
        "textDocument": {"uri": file_uri}, "position": {"line": line, "character": character}})
    return [item["label"] for item in result["items"]]


def test_completion_of_kinds_fields_units_and_ids(project: Path, server: LspClient) -> None:
    ariane = server.open(project / "requirements" / "ariane5.yaml")
    server.wait_diagnostics(ariane)
    text = ("document: New\nrequirements:\n  - id: N-1\n    kind: \n"
            "  - id: N-2\n    kind: bandwidth\n    min: 12 \n    \n    derived_from:\n"
            "      - A5\n  - id: N-3\n    kind: duty_cycle\n    points:\n"
            "      - amplitude: 1 deg\n        frequency: 2 \n")
    file_uri = server.open(project / "requirements" / "new.yaml", text)
    server.wait_diagnostics(file_uri)
    assert complete(server, file_uri, 3, 10) == list(KIND_NAMES)
    units = complete(server, file_uri, 6, 12)
    assert units == list(UNITS["frequency"])
    fields = complete(server, file_uri, 7, 4)
    assert {"amplitude", "max", "criterion", "title"} <= set(fields)
    assert not {"min", "kind", "id", "derived_from"} & set(fields)  # already written
    ids = complete(server, file_uri, 9, 10)
    assert {"A5-TVC-1", "A5-TVC-2", "N-1", "VLS-SYS-1"} <= set(ids) and "N-2" not in ids
    assert complete(server, file_uri, 14, 21) == list(UNITS["frequency"])
    server.change(file_uri, 2, text + "  - ")
    started = complete(server, file_uri, 15, 4)
    assert started[:2] == ["kind", "id"] and "amplitude" not in started


def test_every_unit_offered_parses_as_its_kind() -> None:
    for kind in KINDS:
        for unit in UNITS.get(kind.name, ()):
            assert parse_quantity(f"2 {unit}", (kind,)).kind is kind, unit
    assert set(UNITS) <= {k.name for k in KINDS}


def test_positions_are_utf16_as_lsp_clients_count_them(project: Path,
                                                       server: LspClient) -> None:
    row = '  - {id: U-1, title: "𝛃 and ω", kind: overshoot, maxx: 5 %}'
    text = f"document: Wide\nrequirements:\n{row}\n"
    file_uri = server.open(project / "requirements" / "wide.yaml", text)
    diagnostics, _ = server.wait_diagnostics(file_uri, version=1)
    unknown = next(d for d in diagnostics if d["code"] == "unknown-field")
    # 𝛃 is outside the BMP: two UTF-16 code units, one character
    assert unknown["range"]["start"] == {"line": 2, "character": row.index("maxx") + 1}
    offered = actions(server, file_uri, 2, diagnostics)
    rename = next(a for a in offered if a["title"].startswith("Rename 'maxx'"))
    assert apply_edits(text, rename["edit"]["changes"][file_uri]) == text.replace("maxx", "max")


def test_no_requirement_completion_in_analysis_files(project: Path, server: LspClient) -> None:
    file_uri = server.open(project / "analyses" / "vls1.yaml")
    server.wait_diagnostics(file_uri)
    assert complete(server, file_uri, 0, 0) == []
