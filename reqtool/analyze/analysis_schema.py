"""The JSON Schema of the analysis file format (``reqtool schema --analysis``), for editors.

Generated from the same pydantic models that validate the file (``spec.AnalysisSpec``, the
``dispersions:`` section of ``dispersion_spec``), so it cannot drift from what reqtool accepts.
"""

from __future__ import annotations

from typing import Any

from reqtool.analyze.spec import AnalysisSpec


def analysis_schema() -> dict[str, Any]:
    """JSON Schema (draft 2020-12) of an analysis file."""
    schema = AnalysisSpec.model_json_schema(mode="validation")
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    schema["$id"] = "https://reqtool.invalid/schema/analysis.json"
    return schema
