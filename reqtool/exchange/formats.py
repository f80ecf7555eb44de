"""The files of other tools reqtool reads, by suffix, with nothing heavy imported: ``reqtool
check`` asks ``is_foreign`` of every path, and only a foreign one pulls in the readers
(lxml, reqif, openpyxl, python-docx)."""

from __future__ import annotations

from pathlib import Path

FORMATS = {".reqif": "reqif", ".xml": "reqif", ".reqifz": "reqifz", ".xlsx": "xlsx",
           ".docx": "docx"}


def is_foreign(path: str | Path) -> bool:
    """Whether ``path`` is a document of another tool that ``check`` imports in memory."""
    return Path(path).suffix.lower() in FORMATS
