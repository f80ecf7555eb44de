"""MkDocs hook: the reference pages are generated from the code at build time, so they cannot rot.

* ``<!-- reqtool:format-reference -->`` becomes the format reference, rendered from the pydantic
  models of ``reqtool.load.model`` (fields, types, canonical units, descriptions).
* ``<!-- reqtool:analysis-reference -->`` becomes the analysis file reference, rendered from
  the pydantic models of ``reqtool.analyze.spec`` and ``reqtool.analyze.dispersion_spec``.
* ``<!-- reqtool:readme-section NAME -->`` becomes the section ``## NAME`` of ``README.md``.
* ``<!-- reqtool:rule-reference -->`` becomes the rule reference: every rule of
  ``reqtool.check.rules.RULES`` with its documentation, its example document from
  ``docs/examples/rules/<rule>.yaml`` and what reqtool prints for it, produced by running the
  example's own ``# Run:`` command on a copy of that folder.

The test suite (``tests/docs``) builds the site with ``mkdocs build --strict`` and checks the
examples and the generated text independently of this hook.
"""

from __future__ import annotations

import contextlib
import io
import re
import shlex
import shutil
import tempfile
import types
import typing
from pathlib import Path
from typing import Any, Literal, Union

from pydantic import BaseModel
from pydantic.fields import FieldInfo

from reqtool.check.rules import RULES
from reqtool.load import model
from reqtool.load.model import QuantityField
from reqtool.load.quantities import KINDS

DOCS = Path(__file__).resolve().parents[1]
README = DOCS.parent / "README.md"
EXAMPLES = DOCS / "examples" / "rules"
FORMAT_MARK = "<!-- reqtool:format-reference -->"
ANALYSIS_MARK = "<!-- reqtool:analysis-reference -->"
RULES_MARK = "<!-- reqtool:rule-reference -->"
README_MARK = re.compile(r"<!-- reqtool:readme-section (.+?) -->")
RUN_LINE = re.compile(r"^# Run: (reqtool (check|verify) (\S+\.yaml))$", re.M)
INFO_RULES = frozenset(name for name, rule in RULES.items() if rule.severity.label == "info")


# ---------------------------------------------------------------------------- format reference


def _describe(annotation: Any) -> tuple[str, str]:
    """A readable type and the canonical unit ('' when none) of a field's annotation."""
    origin = typing.get_origin(annotation)
    if origin is typing.Annotated:
        base, *extra = typing.get_args(annotation)
        for meta in extra:
            if isinstance(meta, QuantityField):
                kinds = " or ".join(k.name for k in meta.kinds)
                examples = ", ".join(f"`{k.example}`" for k in meta.kinds)
                unit = ", ".join(k.canonical for k in meta.kinds)
                return f"quantity: {kinds}, e.g. {examples}", unit
        return _describe(base)
    if origin in (Union, types.UnionType):
        parts = [a for a in typing.get_args(annotation) if a is not type(None)]
        if set(parts) == set(model.REQUIREMENT_CLASSES):
            return ("requirement (a mapping of one of the [kinds](#requirement-kinds), "
                    "by `kind`)", "")
        described = [_describe(a) for a in parts]
        return " or ".join(d[0] for d in described), ", ".join(d[1] for d in described if d[1])
    if origin is Literal:
        return "one of " + ", ".join(f"`{v}`" for v in typing.get_args(annotation)), ""
    if origin is list:
        (item,) = typing.get_args(annotation)
        text, unit = _describe(item)
        return f"list of {text}", unit
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return f"mapping ([{annotation.__name__}](#{annotation.__name__.lower()}))", ""
    names = {str: "text", float: "number", int: "integer", bool: "true/false"}
    return names.get(annotation, getattr(annotation, "__name__", str(annotation))), ""


def _description(name: str, info: FieldInfo) -> str:
    if info.description:
        return info.description
    if name == "id":
        return "Unique across the project, e.g. 'A5-TVC-1'"
    return ""


def _cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def _field_table(cls: type[BaseModel], skip: frozenset[str] = frozenset()) -> list[str]:
    lines = ["| field | type | canonical unit | required | description |",
             "| --- | --- | --- | --- | --- |"]
    for name, info in cls.model_fields.items():
        if name in skip:
            continue
        annotation: Any = info.annotation
        quantity = [m for m in info.metadata if isinstance(m, QuantityField)]
        if quantity:  # a required quantity: pydantic keeps its metadata on the field
            annotation = typing.Annotated[annotation, quantity[0]]
        text, unit = _describe(annotation)
        if name in ("id", "derived_from"):
            text = text.replace("text", "id")
        required = "yes" if info.is_required() else "no"
        if not info.is_required() and info.default not in (None, [], {}) and not callable(
                info.default):
            required += f" (default `{info.default}`)"
        lines.append(f"| `{name}` | {_cell(text)} | {unit or '—'} | {required} | "
                     f"{_cell(_description(name, info))} |")
    return lines


def _kind_of(cls: type[BaseModel]) -> str:
    return str(typing.get_args(cls.model_fields["kind"].annotation)[0])


def format_reference() -> str:
    """The format reference, rendered from the models of ``reqtool.load.model``."""
    common = frozenset(model._Requirement.model_fields)
    out = ["## Quantities", "",
           "Every quantity is a string: a number and a unit. It keeps the unit it was written "
           "in and is converted once to the canonical unit of its kind for the checks.", "",
           "| kind of quantity | canonical unit | example |", "| --- | --- | --- |"]
    out += [f"| {k.name} | {k.canonical} | `{k.example}` |" for k in KINDS]
    out += ["", "## Document", "", _doc(model.RequirementDocument), ""]
    out += _field_table(model.RequirementDocument)
    out += ["", "Each entry of `requirements` is a requirement of one of the kinds below.", "",
            "## Fields of every requirement", "",
            "Every kind has these fields besides its own:", ""]
    out += _field_table(model._Requirement)
    for part in (model.VerificationLink, model.DutyPoint):
        out += ["", f"### {part.__name__}", "", _doc(part), ""]
        out += _field_table(part)
    out += ["", "## Requirement kinds", ""]
    for cls in model.REQUIREMENT_CLASSES:
        kind = _kind_of(cls)
        out += [f"### `{kind}`", "", _doc(cls)]
        if issubclass(cls, model._Bounded):
            out += ["", "Give `min`, `max` or both."]
        out += [""]
        out += _field_table(cls, skip=common)
        out += [""]
    return "\n".join(out)


def _doc(cls: type[BaseModel]) -> str:
    return " ".join((cls.__doc__ or "").split())


def _models_under(root: type[BaseModel]) -> list[type[BaseModel]]:
    """``root`` and every model its fields reach, in first-reached order."""
    found: list[type[BaseModel]] = []
    pending: list[Any] = [root]
    while pending:
        annotation = pending.pop(0)
        if isinstance(annotation, type) and issubclass(annotation, BaseModel):
            if annotation in found:
                continue
            found.append(annotation)
            pending += [info.annotation for info in annotation.model_fields.values()]
        else:
            pending += list(typing.get_args(annotation))
    return found


def analysis_reference() -> str:
    """The analysis file reference: every section and field, rendered from the models."""
    from reqtool.analyze.spec import AnalysisSpec

    out: list[str] = []
    for cls in _models_under(AnalysisSpec):
        title = "Analysis file (top level)" if cls is AnalysisSpec else cls.__name__
        out += [f"### {cls.__name__}" if cls is not AnalysisSpec else f"### {title}", ""]
        doc = _doc(cls)
        if doc and not doc.startswith("!!!"):
            out += [doc, ""]
        out += _field_table(cls)
        out += [""]
    return "\n".join(out)


# ------------------------------------------------------------------------------ rule reference


def example_command(text: str) -> tuple[str, str, str]:
    """The ``# Run:`` line of an example: (command line, stage, file name)."""
    match = RUN_LINE.search(text)
    if match is None:
        raise ValueError("an example needs a '# Run: reqtool check|verify FILE.yaml' line")
    return match[1], match[2], match[3]


def run_examples() -> dict[str, tuple[str, int, str]]:
    """Run every example's command on a copy of the examples: rule -> (command, status, output)."""
    from reqtool.cli.main import main

    results: dict[str, tuple[str, int, str]] = {}
    with tempfile.TemporaryDirectory() as tmp:
        copy = Path(tmp) / "rules"
        shutil.copytree(EXAMPLES, copy)
        with contextlib.chdir(copy):
            for path in sorted(copy.glob("*.yaml")):
                command, stage, _ = example_command(path.read_text(encoding="utf-8"))
                extra = ["--no-plots"] if stage == "verify" else []
                buffer = io.StringIO()
                with contextlib.redirect_stdout(buffer), contextlib.redirect_stderr(buffer):
                    try:
                        status = main([*shlex.split(command)[1:], *extra])
                    except SystemExit as exc:
                        status = int(exc.code or 0)
                results[path.stem] = (command, status, buffer.getvalue())
    return results


def rule_reference() -> str:
    """Every rule with its documentation, example and what reqtool prints for it."""
    runs = run_examples()
    out: list[str] = []
    for name, rule in RULES.items():
        source = (EXAMPLES / f"{name}.yaml").read_text(encoding="utf-8")
        command, status, printed = runs[name]
        stage = example_command(source)[1]
        out += [f"## `{name}`", "",
                f"**Default severity:** {rule.severity.label}. **Found by:** "
                f"`reqtool {stage}`. {rule.summary}", "",
                rule.doc, "",
                f"Example (`docs/examples/rules/{name}.yaml`):", "",
                "```yaml", source.rstrip("\n"), "```", "",
                f"`{command}` prints (exit status {status}):", "",
                "```text", printed.rstrip("\n"), "```", ""]
    return "\n".join(out)


# ------------------------------------------------------------------------------- README section


def readme_section(title: str) -> str:
    """The body of the section ``## title`` of README.md (up to the next ``## `` heading)."""
    text = README.read_text(encoding="utf-8")
    match = re.search(rf"^## {re.escape(title)}\n(.*?)(?=^## |\Z)", text, re.M | re.S)
    if match is None:
        raise ValueError(f"README.md has no section '## {title}'")
    return match[1].strip()


# ------------------------------------------------------------------------------ the MkDocs hook


def on_page_markdown(markdown: str, page: Any, config: Any, files: Any) -> str:
    if FORMAT_MARK in markdown:
        markdown = markdown.replace(FORMAT_MARK, format_reference())
    if ANALYSIS_MARK in markdown:
        markdown = markdown.replace(ANALYSIS_MARK, analysis_reference())
    if RULES_MARK in markdown:
        markdown = markdown.replace(RULES_MARK, rule_reference())
    return README_MARK.sub(lambda found: readme_section(found[1]), markdown)
