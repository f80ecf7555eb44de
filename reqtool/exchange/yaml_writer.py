"""Writing requirement documents as YAML that reqtool's own reader reads back unchanged.

PyYAML's safe emitter resolves scalars with the same YAML 1.1 rules as the reader, so a
title such as ``yes`` or ``1e3`` is quoted rather than turned into a boolean or a number.
Multi-line prose is written as a literal block (``|``) when YAML can hold it that way.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

import yaml


class _DocumentDumper(yaml.SafeDumper):
    """Block style, keys in the given order, literal blocks for multi-line text."""

    def increase_indent(self, flow: bool = False, indentless: bool = False) -> None:
        # Indent list items under their key ("requirements:\n  - id: ..."), as the
        # bundled documents do.
        super().increase_indent(flow, False)


def _represent_text(dumper: yaml.SafeDumper, value: str) -> yaml.ScalarNode:
    style = "|" if "\n" in value else None
    return dumper.represent_scalar("tag:yaml.org,2002:str", value, style=style)


_DocumentDumper.add_representer(str, _represent_text)


def render_yaml(data: dict[str, Any], comments: Iterable[str] = ()) -> str:
    """``data`` as a YAML document, preceded by ``comments`` as ``#`` lines."""
    head = "".join(f"# {line}".rstrip() + "\n" for text in comments for line in text.split("\n"))
    body = yaml.dump(data, Dumper=_DocumentDumper, sort_keys=False, allow_unicode=True,
                     default_flow_style=False, width=100)
    return head + body
