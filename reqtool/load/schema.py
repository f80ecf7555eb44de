"""The JSON Schema of requirement documents, for editors (YAML language server) and CI."""

from __future__ import annotations

from typing import Any

from reqtool.load.model import RequirementDocument


def document_schema() -> dict[str, Any]:
    """JSON Schema (draft 2020-12) of a requirement document."""
    schema = RequirementDocument.model_json_schema(mode="validation")
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    schema["$id"] = "https://reqtool.invalid/schema/requirement-document.json"
    requirements = schema["properties"]["requirements"]
    heading, requirement = requirements["items"]["oneOf"]
    # An entry is a heading exactly when the loader takes it for one (a 'heading' key and
    # no 'kind'); otherwise it is a requirement, and a validator reports the reason from
    # the branch of its kind rather than "matches neither a heading nor a requirement".
    requirements["items"] = {
        "if": {"type": "object", "required": ["heading"], "not": {"required": ["kind"]}},
        "then": heading,
        "else": requirement,
    }
    return schema
