"""``reqtool schema``: the JSON Schema of the requirement document format (or, with
``--analysis``, of the analysis file format)."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "schema", help="print the JSON Schema of requirement documents (for editors)")
    parser.add_argument("-o", "--output", metavar="FILE", help="write to FILE atomically")
    parser.add_argument("--analysis", action="store_true",
                        help="the analysis file format (reqtool analyze/campaign) instead")
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from reqtool.atomic_write import write_atomic

    if args.analysis:
        from reqtool.analyze.analysis_schema import analysis_schema

        schema = analysis_schema()
    else:
        from reqtool.load.schema import document_schema

        schema = document_schema()
    text = json.dumps(schema, indent=2, ensure_ascii=False) + "\n"
    if args.output:
        write_atomic(args.output, text)
    else:
        sys.stdout.write(text)
    return 0
