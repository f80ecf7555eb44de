"""The reference pages read complete in the repository: their generated parts are committed,
and this test fails when the committed text is not what the code generates now."""

from __future__ import annotations

import importlib.util
from types import ModuleType

from tests.conftest import ROOT


def _hook() -> ModuleType:
    spec = importlib.util.spec_from_file_location("reqtool_docs",
                                                  ROOT / "docs" / "hooks" / "reqtool_docs.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_committed_reference_pages_are_fresh() -> None:
    stale = _hook().stale_pages(write=False)
    assert stale == [], (f"{', '.join(stale)}: regenerate with "
                         "`python docs/hooks/reqtool_docs.py` and commit")


def test_pages_hold_their_generated_text_between_markers() -> None:
    hook = _hook()
    fmt = (ROOT / "docs" / "reference" / "format.md").read_text(encoding="utf-8")
    assert "<!-- reqtool:format-reference -->\n## Quantities" in fmt
    assert fmt.rstrip().endswith("<!-- /reqtool:format-reference -->")
    rules = (ROOT / "docs" / "reference" / "rules.md").read_text(encoding="utf-8")
    assert "## `unknown-artifact`" in rules and "/tmp" not in rules
    # A hand edit inside a generated part is stale, and regenerating undoes it.
    edited = fmt.replace("## Quantities", "## Quantities (edited by hand)", 1)
    assert hook.regenerate(edited) == fmt
    # An old-style lone marker gets its part and its end marker.
    lone = "# Format\n\n<!-- reqtool:format-reference -->\n"
    assert hook.regenerate(lone) == "# Format\n\n" + fmt[fmt.index("<!-- reqtool:format"):]
    # The site shows no marker.
    assert "reqtool:" not in hook.strip_markers(fmt)


def test_generated_pages_show_defaults_as_a_user_writes_them() -> None:
    """No Python repr leaks into a reference page: a quantity's default reads ``6 dB``, a
    section's default "all unset" or "see" its section, a required field "yes"."""
    hook = _hook()
    pages = {"format": hook.format_reference(), "analysis": hook.analysis_reference()}
    for name, text in pages.items():
        for leak in ("Quantity(", "PydanticUndefined", "=None ", "QuantityKind"):
            assert leak not in text, f"{name}: {leak}"
    analysis = pages["analysis"]
    assert "| `gain_margin` | quantity: gain, e.g. `6 dB` | dB | no (default `6 dB`) |" in analysis
    assert "| `phase_margin` | quantity: angle, e.g. `5 deg` | deg | no (default `30 deg`) |" \
        in analysis
    assert "no (default: see [StabilityCriteria](#stabilitycriteria))" in analysis
    assert "| `vehicle` | mapping ([VehicleDispersions](#vehicledispersions)) | — | no " \
        "(default: all unset) |" in analysis
