"""Refuse a Word, ReqIF or Excel file given to a command that reads YAML documents.

``reqtool check`` checks such files in place (``reqtool.exchange.source_check``); ``verify``,
``report``, ``envelope`` and ``export`` read YAML only, and would otherwise misread the file
as YAML (``not UTF-8 text`` for a .docx, ``invalid YAML`` for a .reqif). Folders are fine:
discovery takes only ``*.yaml``/``*.yml`` from them.
"""

from __future__ import annotations

from collections.abc import Sequence

from reqtool.load.diagnostics import SourceError


def refuse_foreign(paths: Sequence[str] | None, command: str) -> None:
    """Raise ``SourceError`` (one line, exit 2) for the first of ``paths`` that is a file of
    another tool, before anything is read or written."""
    from reqtool.exchange.formats import is_foreign

    for path in paths or ():
        if is_foreign(path):
            raise SourceError(path, f"reqtool {command} reads YAML documents: run `reqtool "
                              f"import {path}` first, or `reqtool check {path}` to check it "
                              "in place")
