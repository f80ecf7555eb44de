"""The documentation site builds with ``mkdocs build --strict``, offline, and its generated
reference pages cover every kind, field and rule of the code."""

from __future__ import annotations

import os
import re
import subprocess
import sys
import typing
from pathlib import Path

import pytest

from reqtool.check.rules import RULES
from reqtool.load import model
from tests.conftest import ROOT

pytest.importorskip("mkdocs", reason="mkdocs is not installed: pip install -e '.[docs]'")

PAGES = ("index.html", "tutorial/index.html", "method/index.html",
         "reference/format/index.html", "reference/rules/index.html", "design/index.html",
         "ci/index.html")
EXTERNAL_ASSET = re.compile(r"<(?:script|link|img|iframe)\b[^>]*\b(?:src|href)=\"(?:https?:)?//",
                            re.I)


@pytest.fixture(scope="module")
def site(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("site")
    env = {**os.environ, "NO_COLOR": "1"}
    env.pop("SOURCE_DATE_EPOCH", None)
    done = subprocess.run(
        [sys.executable, "-m", "mkdocs", "build", "--strict", "--quiet",
         "-f", str(ROOT / "mkdocs.yml"), "-d", str(out)],
        capture_output=True, text=True, timeout=300, env=env, cwd=ROOT, check=False)
    assert done.returncode == 0, done.stdout + done.stderr
    return out


def page(site: Path, name: str) -> str:
    return (site / name).read_text(encoding="utf-8")


def test_every_page_is_built_and_uses_no_external_asset(site: Path) -> None:
    for name in PAGES:
        assert (site / name).is_file(), name
    for html in site.rglob("*.html"):
        found = EXTERNAL_ASSET.search(html.read_text(encoding="utf-8"))
        assert found is None, f"{html.relative_to(site)} loads {found and found[0]}"
    assert not (site / "hooks").exists()


def test_format_reference_is_generated_from_the_models(site: Path) -> None:
    html = page(site, "reference/format/index.html")
    assert "reqtool:format-reference" not in html
    for cls in (*model.REQUIREMENT_CLASSES, model.VerificationLink, model.DutyPoint,
                model.RequirementDocument):
        for name in cls.model_fields:
            assert f"<code>{name}</code>" in html, f"{cls.__name__}.{name}"
    for cls in model.REQUIREMENT_CLASSES:
        kind = typing.get_args(cls.model_fields["kind"].annotation)[0]
        assert f"<h3 id=\"{kind}\">" in html, kind
    # a quantity field shows its dimension and canonical unit
    assert re.search(r"<code>amplitude</code></td>\s*<td>quantity: angle, e\.g\. <code>5 deg</code>"
                     r"</td>\s*<td>deg</td>", html)


def test_rule_reference_shows_every_rule_with_its_example_and_output(site: Path) -> None:
    html = page(site, "reference/rules/index.html")
    assert "reqtool:rule-reference" not in html
    for name, rule in RULES.items():
        assert f"<h2 id=\"{name}\">" in html, name
        assert f"docs/examples/rules/{name}.yaml" in html
        assert f"{rule.severity.label}[{name}]" in html, f"the output of {name}'s example"


def test_method_page_gives_the_papers_equations(site: Path) -> None:
    html = page(site, "method/index.html")
    for number in (1, 2, 3, 4, 14, 15, 16):
        assert re.search(rf"\({number}\)\s*</code>", html) or f"({number})\n" in html, number
    assert "D_P = B_w,min = ω_SR / (2π · β_max)" in html
    assert "Wekerle, Brito and" in html


def test_design_page_is_the_readmes_design_section(site: Path) -> None:
    html = page(site, "design/index.html")
    assert "reqtool:readme-section" not in html
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    section = readme.split("\n## Design\n", 1)[1].split("\n## ", 1)[0]
    first_sentence = section.strip().splitlines()[0].split("**")[1]
    assert first_sentence in html  # "One direction of flow."
