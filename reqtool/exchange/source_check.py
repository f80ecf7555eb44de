"""``reqtool check spec.docx | export.reqif | .reqifz | sheet.xlsx``: check a document where
it is, without writing YAML.

The file is imported in memory (the same conversion as ``reqtool import``), rendered as the
YAML the import would write, loaded and checked with the YAML documents given alongside
(so links and duplicate ids across them are found). Each finding is then moved from its
place in that YAML to the place in the source the entry was read from: the XML line of the
SPEC-OBJECT, the Word paragraph (``spec.docx:¶42``, with the character offset for findings
at a word) or table row, the Excel cell (``Sheet1!C12``).
"""

from __future__ import annotations

import bisect
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from reqtool.check.runner import CheckResult, check_paths, display_path, resolve_config
from reqtool.exchange.field_mapping import FieldMap, build_field_map
from reqtool.exchange.imported import ImportedDocument, SourceLocation
from reqtool.exchange.importing import FORMATS, convert_file
from reqtool.exchange.yaml_writer import render_yaml
from reqtool.load.diagnostics import Finding, Position, SourceError
from reqtool.load.documents import LoadedDocument, build_document
from reqtool.load.yaml_reader import LoadedYaml, parse_yaml

ONE_LINE = 1 << 30  # YAML width: one-line texts stay on one line (columns are offsets)


def is_foreign(path: str | Path) -> bool:
    """Whether ``path`` is a document of another tool that ``check`` imports in memory."""
    return Path(path).suffix.lower() in FORMATS


@dataclass(slots=True)
class _Placement:
    """How the positions of one in-memory YAML map back to its source file."""

    display: str
    loaded: LoadedYaml
    locations: list[SourceLocation | None]
    starts: list[int]  # YAML line of each entry of requirements:
    lines: list[str]

    def entry_at(self, line: int) -> int | None:
        index = bisect.bisect_right(self.starts, line) - 1
        return index if index >= 0 else None

    def text_offset(self, index: int, at: Position) -> int | None:
        """The character offset inside entry ``index``'s text of the YAML place ``at``."""
        key = self.loaded.positions.get(("requirements", index, "text"))
        if key is None or at.line < key.line:
            return None
        line = self.lines[key.line - 1]
        colon = line.find(":", key.column - 1)
        value = line[colon + 1:]
        column = colon + 2 + len(value) - len(value.lstrip())
        stripped = value.strip()
        if stripped[:1] in ("|", ">"):
            block = self.lines[key.line:at.line]
            if not block:
                return None
            indent = len(block[0]) - len(block[0].lstrip())
            before = sum(len(text[indent:]) + 1 for text in block[:-1])
            return max(before + at.column - 1 - indent, 0)
        if at.line != key.line or at.column < column:
            return None
        return at.column - column - (1 if stripped[:1] in ("'", '"') else 0)

    def move(self, finding: Finding) -> None:
        finding.file = self.display
        at = finding.position
        finding.position = None
        if at is None:
            return
        index = self.entry_at(at.line)
        location = self.locations[index] if index is not None and index < len(
            self.locations) else None
        if location is None or index is None:
            return
        finding.file = location.file
        finding.position = location.position
        finding.where = location.where
        for name, cell in (location.fields if finding.rule != "missing-field" else {}).items():
            place = self.loaded.positions.get(("requirements", index, name))
            if place is not None and place.line == at.line:
                finding.where = cell
        given = finding.data.get("text_offset")  # prose findings say where in the text
        offset = given if isinstance(given, int) else self.text_offset(index, at)
        if offset is not None and location.where is not None:
            finding.where = f"{location.where}:{location.text_offset + offset + 1}"


def _loaded(doc: ImportedDocument, internal: str) -> tuple[LoadedYaml, str]:
    text = render_yaml(doc.data, width=ONE_LINE)
    return parse_yaml(text, internal), text


def check_sources(paths: Sequence[str | Path], *, config_file: str | Path | None = None,
                  field_map: FieldMap | None = None) -> CheckResult:
    """Check ``paths``: YAML documents and folders as ``check_paths`` does, files of other
    tools (.docx, .reqif, .reqifz, .xlsx) imported in memory and located in the source."""
    config = resolve_config(paths, config_file)
    mapping = field_map or build_field_map(configured=config.import_tables)
    documents: list[LoadedDocument] = []
    placements: dict[str, _Placement] = {}
    errors: list[SourceError] = []
    yaml_paths = [p for p in paths if not is_foreign(p)]
    for path in (p for p in paths if is_foreign(p)):
        display = display_path(Path(path))
        try:
            imported, _ = convert_file(Path(display), mapping, id_pattern=config.id_pattern)
        except SourceError as exc:
            errors.append(exc)
            continue
        for number, doc in enumerate(imported):
            internal = display if len(imported) == 1 else f"{display}#{number + 1}"
            loaded, text = _loaded(doc, internal)
            starts = [loaded.positions[("requirements", i)].line
                      for i in range(len(doc.data.get("requirements", [])))]
            placements[internal] = _Placement(display, loaded, doc.locations, starts,
                                              text.split("\n"))
            documents.append(build_document(loaded))
    if not documents and not yaml_paths:
        result = CheckResult(config, errors=errors)
        return result
    result = check_paths(yaml_paths or None, config=config, documents=documents)
    result.errors.extend(errors)
    for finding in result.findings:
        placement = placements.get(finding.file)
        if placement is not None:
            placement.move(finding)
    for summary in result.documents:
        if summary.file in placements:
            summary.file = placements[summary.file].display
    result.files = list(dict.fromkeys(
        placements[f].display if f in placements else f for f in result.files))
    for loaded_doc in result.loaded:
        if loaded_doc.file in placements:
            shown = placements[loaded_doc.file].display
            loaded_doc.file = shown
            for declared in loaded_doc.ids:
                declared.file = shown
    return result
