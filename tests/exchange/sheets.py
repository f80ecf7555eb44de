"""Excel workbooks for the import and check-in-place tests, written with openpyxl."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import openpyxl


def write_sheet(path: Path, rows: list[list[Any]], title: str,
                formats: dict[str, str] | None = None) -> Path:
    """One sheet named ``title`` holding ``rows``; ``formats`` maps cells ("B2") to number
    formats ("0%"), so that cells can be read as Excel displays them."""
    workbook = openpyxl.Workbook()
    sheet = workbook.active
    sheet.title = title
    for row in rows:
        sheet.append(row)
    for cell, number_format in (formats or {}).items():
        sheet[cell].number_format = number_format
    workbook.save(path)
    return path
