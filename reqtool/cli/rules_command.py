"""``reqtool rules``: list every check rule with its default severity and documentation."""

from __future__ import annotations

import argparse
import json
import sys
import textwrap
from typing import Any


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser("rules", help="list the check rules and what they mean")
    parser.add_argument("--format", choices=("text", "json"), default="text")
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from reqtool.check.rules import RULES

    if args.format == "json":
        json.dump([{"name": r.name, "severity": r.severity.label, "summary": r.summary,
                    "doc": r.doc} for r in RULES.values()], sys.stdout, indent=2,
                  ensure_ascii=False)
        sys.stdout.write("\n")
        return 0
    for rule in RULES.values():
        print(f"{rule.name} ({rule.severity.label})")
        print(f"  {rule.summary}")
        print(textwrap.fill(rule.doc, width=92, initial_indent="    ",
                            subsequent_indent="    "))
        print()
    return 0
