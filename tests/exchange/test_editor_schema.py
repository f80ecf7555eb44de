"""The YAML language server setup: a committed schema, the modeline, and documents that pass."""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import jsonschema
import pytest

from reqtool.load.yaml_reader import read_yaml
from tests.conftest import REQUIREMENTS, ROOT

Cli = Callable[..., tuple[int, str, str]]
SCHEMA_FILE = ROOT / "schema" / "requirement-document.schema.json"
MODELINE = "# yaml-language-server: $schema=../schema/requirement-document.schema.json"
BUNDLED = sorted(REQUIREMENTS.glob("*.yaml"))


def _validator() -> Any:
    schema = json.loads(SCHEMA_FILE.read_text(encoding="utf-8"))
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema)


def test_committed_schema_is_what_reqtool_schema_prints(cli: Cli) -> None:
    status, out, _ = cli("schema")
    assert status == 0
    assert SCHEMA_FILE.read_text(encoding="utf-8") == out, (
        "schema/requirement-document.schema.json is stale: run "
        "`reqtool schema -o schema/requirement-document.schema.json`")


@pytest.mark.parametrize("path", BUNDLED, ids=lambda p: p.name)
def test_bundled_document_names_the_schema_and_passes_it(path: Path) -> None:
    assert path.read_text(encoding="utf-8").split("\n", 1)[0] == MODELINE
    assert (path.parent / MODELINE.split("=", 1)[1]).resolve() == SCHEMA_FILE
    errors = [e.message for e in _validator().iter_errors(read_yaml(path).data)]
    assert errors == []


@pytest.mark.parametrize(("requirement", "words"), [
    ({"id": "A", "kind": "vector_angle", "max": 5}, "is not of type 'string'"),
    ({"id": "A", "kind": "vector_angle", "max": "5 deg", "amplitud": "1 deg"},
     "Additional properties"),
    ({"id": "A", "kind": "vector_angel", "max": "5 deg"}, "vector_angel"),
])
def test_schema_rejects_what_the_checker_rejects(requirement: dict[str, Any], words: str) -> None:
    document = {"document": "X", "requirements": [requirement]}
    errors = list(_validator().iter_errors(document))
    assert errors, "the schema must reject this document"
    # the kinds are a oneOf: the precise reason is in the branch of the matching kind
    messages = " ".join(c.message for e in errors for c in [e, *(e.context or [])])
    assert words in messages


def test_bundled_documents_exist() -> None:
    assert len(BUNDLED) >= 6
