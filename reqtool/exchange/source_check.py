"""``reqtool check spec.docx | export.reqif | .reqifz | sheet.xlsx``: check a document where
it is, without writing YAML.

The file is imported in memory (the same conversion as ``reqtool import``), validated as the
YAML the import would write would be, and checked with the YAML documents given alongside
(so links and duplicate ids across them are found). Each finding is then moved to the
place in the source the entry was read from: the XML line of the
SPEC-OBJECT, the Word paragraph (``spec.docx:¶42``, with the character offset for findings
at a word) or table row, the Excel cell (``Sheet1!C12``).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from reqtool.check.runner import CheckResult, check_paths, display_path, resolve_config
from reqtool.exchange.field_mapping import FieldMap, build_field_map
from reqtool.exchange.formats import is_foreign
from reqtool.exchange.imported import SourceLocation
from reqtool.exchange.importing import convert_file
from reqtool.load.diagnostics import Finding, Position, SourceError
from reqtool.load.documents import LoadedDocument, build_document
from reqtool.load.yaml_reader import LoadedYaml, PathKey


def memory_yaml(data: dict[str, Any], name: str) -> LoadedYaml:
    """``data`` as if read from YAML, with positions that name the entry, not a line.

    Entry ``i`` of ``requirements:`` and everything in it are on "line" ``i + 2`` (the
    header on line 1); the k-th field of an entry is at "column" ``k + 1``. Nothing is
    rendered or parsed (a 3,767-object ReqIF file is checked in a few seconds); each
    finding is then moved to the place in the source file (``_Placement.move``).
    """
    positions: dict[PathKey, Position] = {(): Position(1, 1)}

    def walk(value: Any, path: PathKey, at: Position) -> None:
        positions[path] = at
        if isinstance(value, dict):
            for key, item in value.items():
                walk(item, (*path, key), at)
        elif isinstance(value, list):
            for index, item in enumerate(value):
                walk(item, (*path, index), at)

    for column, (key, value) in enumerate(data.items(), start=1):
        if key != "requirements":
            walk(value, (key,), Position(1, column))
    entries = data.get("requirements")
    positions[("requirements",)] = Position(1, 1)
    for index, entry in enumerate(entries if isinstance(entries, list) else []):
        line = index + 2
        positions[("requirements", index)] = Position(line, 1)
        if isinstance(entry, dict):
            for column, (key, value) in enumerate(entry.items(), start=1):
                walk(value, ("requirements", index, key), Position(line, column))
    return LoadedYaml(name, data, positions)


@dataclass(slots=True)
class _Placement:
    """How the positions of one in-memory document map back to its source file."""

    display: str
    loaded: LoadedYaml
    locations: list[SourceLocation | None]

    def move(self, finding: Finding) -> None:
        finding.file = self.display
        at = finding.position
        finding.position = None
        if at is None or at.line < 2:
            return
        index = at.line - 2
        location = self.locations[index] if index < len(self.locations) else None
        if location is None:
            return
        finding.file = location.file
        finding.position = location.position
        finding.where = location.where
        if finding.rule != "missing-field":  # a missing field is at the entry, not a cell
            for name, cell in location.fields.items():
                if self.loaded.positions.get(("requirements", index, name)) == at:
                    finding.where = cell
        offset = finding.data.get("text_offset")  # prose findings say where in the text
        if isinstance(offset, int) and location.where is not None:
            name = finding.data.get("text_field", "text")  # an Excel row: the text cell
            place = location.fields.get(name, location.where) if isinstance(name, str) \
                else location.where
            finding.where = f"{place}:{location.text_offset + offset + 1}"


def check_sources(paths: Sequence[str | Path], *, config_file: str | Path | None = None,
                  field_map: FieldMap | None = None) -> CheckResult:
    """Check ``paths``: YAML documents and folders as ``check_paths`` does, files of other
    tools (.docx, .reqif, .reqifz, .xlsx) imported in memory and located in the source."""
    config = resolve_config(paths, config_file)
    mapping = field_map or build_field_map(configured=config.import_tables,
                                           config_file=config.file)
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
            loaded = memory_yaml(doc.data, internal)
            placements[internal] = _Placement(display, loaded, doc.locations)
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
            placement = placements[loaded_doc.file]
            shown = loaded_doc.file = placement.display
            locations = placement.locations
            for declared in loaded_doc.ids:
                declared.file = shown
                place = locations[declared.index] if declared.index < len(locations) else None
                if place is not None and place.position is not None:
                    declared.position = place.position  # JUnit's line: the SPEC-OBJECT's
                elif place is not None:
                    declared.where = place.where
    return result
