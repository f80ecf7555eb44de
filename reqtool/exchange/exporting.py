"""``reqtool export``: the documents of a project as they are modelled, for ReqIF.

Only documents that load without format errors are exported: a requirement the format
cannot model (an unknown field, a quantity without a unit) would be lost, so the export
stops at the first such finding, with its position, and writes nothing.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path, PurePosixPath

from reqtool.check.runner import check_paths
from reqtool.exchange.reqif_export import ExportedDocument
from reqtool.load.diagnostics import Severity, SourceError
from reqtool.load.model import RequirementDocument

_BLOCKING_PROJECT_RULES = ("duplicate-id",)


def collect_documents(paths: Sequence[str] | None, config_file: str | None = None
                      ) -> list[ExportedDocument]:
    """The documents under ``paths`` (default: the config's), each fully modelled."""
    result = check_paths(paths or None, config_file=config_file)
    if result.errors:
        raise result.errors[0]
    for doc in result.loaded:
        for finding in doc.findings:
            if finding.severity is Severity.ERROR:
                raise SourceError(finding.file, f"cannot export: {finding.message} "
                                  f"[{finding.rule}]; fix it first (see reqtool check)",
                                  finding.position)
    for finding in result.findings:
        if finding.rule in _BLOCKING_PROJECT_RULES:
            raise SourceError(finding.file, f"cannot export: {finding.message}",
                              finding.position)
    if not result.loaded:
        raise SourceError(", ".join(paths or ["requirements"]), "no requirement documents")
    files = [Path(doc.file).resolve() for doc in result.loaded]
    base = Path(os.path.commonpath([f.parent for f in files]))
    exported = []
    for doc, path in zip(result.loaded, files, strict=True):
        data = doc.entries[0].source.data if doc.entries else None
        if data is None:
            from reqtool.load.yaml_reader import read_yaml

            data = read_yaml(path, display=doc.file).data
        source = doc.entries[0].source if doc.entries else None
        model = RequirementDocument.model_validate(data)
        exported.append(ExportedDocument(
            document=model, file_name=str(PurePosixPath(path.relative_to(base).as_posix())),
            display=doc.file, positions=dict(source.positions) if source else {}))
    return exported
