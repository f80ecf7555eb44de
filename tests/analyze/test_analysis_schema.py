"""``reqtool schema --analysis`` is a valid JSON Schema that a third-party validator
(jsonschema) accepts every bundled analysis file with, and rejects a misspelled field."""

from __future__ import annotations

import json
from typing import Any

import jsonschema
import yaml

from tests.analyze.helpers import VLS1, vls1_data
from tests.conftest import ROOT


def test_the_analysis_schema_validates_the_bundled_files(cli: Any) -> None:
    status, out, _ = cli("schema", "--analysis")
    assert status == 0
    schema = json.loads(out)
    jsonschema.Draft202012Validator.check_schema(schema)
    validator = jsonschema.Draft202012Validator(schema)
    files = [VLS1, *sorted((ROOT / "tests" / "campaign" / "data").glob("*.yaml"))]
    for path in files:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
        errors = list(validator.iter_errors(data))
        assert not errors, (path, [e.message for e in errors])
    bad = vls1_data()
    bad["actuator"]["modle"] = "ideal"
    assert list(validator.iter_errors(bad))
    assert "rate_limit" in schema["$defs"]["ActuatorDispersions"]["properties"]
    assert schema != json.loads(cli("schema")[1])  # not the requirement document schema
