"""``reqtool import FILE.xlsx``: a requirement table in Excel, one requirement a row.

The first non-empty row is the header; its names map to fields through ``field_mapping``
(``--map 'Req ID=id'``). A column that maps to no field is kept, per row, as the tag
``'<header>: <value>'`` and reported once. The workbook is a zip of XML parts: it is checked
like a ``.reqifz`` (size, inflation, member names, no DTD) before openpyxl opens it.
"""

from __future__ import annotations

import warnings
from pathlib import Path
from typing import Any

from reqtool.exchange.field_mapping import FieldMap, convert_value
from reqtool.exchange.reqif_import import ImportedDocument
from reqtool.exchange.reqifz_archive import scan_archive
from reqtool.load.diagnostics import SourceError


def _cell(value: Any) -> Any:
    if isinstance(value, str):
        value = value.strip()
        return value or None
    if hasattr(value, "isoformat"):
        return value.isoformat()
    return value


def _column(index: int) -> str:
    """The spreadsheet letters of a 0-based column index: 0 -> A, 27 -> AB."""
    letters = ""
    index += 1
    while index:
        index, rest = divmod(index - 1, 26)
        letters = chr(ord("A") + rest) + letters
    return letters


def read_xlsx(path: Path, name: str, field_map: FieldMap, *, sheet: str | None = None,
              title: str | None = None) -> ImportedDocument:
    """One document from the rows of one worksheet."""
    scan_archive(path, name, screen_xml_members=True)
    import openpyxl

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # openpyxl warns about styles it ignores
            workbook = openpyxl.load_workbook(path, read_only=True, data_only=True)
    except Exception as exc:  # openpyxl raises many types on a broken workbook
        raise SourceError(name, f"not a readable .xlsx workbook: {exc}") from None
    try:
        if sheet is not None and sheet not in workbook.sheetnames:
            raise SourceError(name, f"no worksheet '{sheet}'; the workbook has: "
                              f"{', '.join(workbook.sheetnames)}")
        worksheet = workbook[sheet] if sheet is not None else workbook.worksheets[0]
        rows = [tuple(_cell(v) for v in row) for row in worksheet.iter_rows(values_only=True)]
        sheet_name = worksheet.title
    finally:
        workbook.close()
    numbered = [(number, row) for number, row in enumerate(rows, start=1)
                if any(v is not None for v in row)]
    if not numbered:
        raise SourceError(name, f"worksheet '{sheet_name}' is empty; put a header row "
                          "(e.g. id, title, kind, max) and one requirement a row")
    header_row, header = numbered[0]
    columns: list[tuple[int, str, str | None, str | None]] = []
    for index, label in enumerate(header):
        if label is None:
            continue
        target, unit = field_map.field_for(str(label))
        columns.append((index, str(label), target, unit))
    if not any(target == "id" for _, _, target, _ in columns):
        raise SourceError(name, f"{sheet_name}!row {header_row}: no column maps to 'id'; "
                          "name one 'id' or map it, e.g. --map 'Req ID=id'")
    notes: list[str] = []
    taken: dict[str, str] = {}
    for _, label, target, _ in columns:
        if target is None:
            notes.append(f"{name}: column '{label}' has no reqtool field; each value is kept "
                         f"as the tag '{label}: ...'")
        elif target not in taken:
            taken[target] = label
    requirements = []
    for number, row in numbered[1:]:
        item: dict[str, Any] = {}
        tags: list[str] = []
        source: dict[str, tuple[int, str]] = {}
        for index, label, target, unit in columns:
            value = row[index] if index < len(row) else None
            if value is None:
                continue
            if target is not None and target in source:
                # never a silent mix: 'Minimum [deg/s]' and 'Minimum [Hz]' both give 'min'
                first_index, first_label = source[target]
                raise SourceError(
                    name, f"{sheet_name}!{_column(first_index)}{number} and "
                    f"{_column(index)}{number}: columns '{first_label}' and '{label}' both "
                    f"give '{target}' of this row; keep one value, or map one column to "
                    f"another field (--map '{label}=<field>')")
            if target is None:
                tags.append(f"{label}: {convert_value('title', value, None)}")
            else:
                source[target] = (index, label)
                item[target] = convert_value(target, value, unit)
        if tags:
            existing = item.get("tags")
            item["tags"] = [*(existing if isinstance(existing, list) else []), *tags]
        if "id" not in item:
            notes.append(f"{name}: {sheet_name}!row {number}: the row has no id (its id "
                         "cell is empty); it is imported without one and the check reports "
                         "it as missing-field 'id'")
        requirements.append(item)
    data = {"document": title or Path(name).stem, "source": f"{Path(name).name}, worksheet "
            f"'{sheet_name}'", "requirements": requirements}
    return ImportedDocument(f"{Path(name).stem}.yaml", data, notes)
