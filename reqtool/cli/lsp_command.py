"""``reqtool lsp``: the language server for editors (LSP over stdin/stdout)."""

from __future__ import annotations

import argparse
from typing import Any


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "lsp", help="run the language server (for editors; LSP over stdin/stdout)",
        description="Language server for requirement documents and analysis files: the "
                    "findings of `reqtool check` while typing, hover with the figures behind "
                    "a requirement, quick fixes, completion and go to definition. Editors "
                    "start it; it speaks JSON-RPC on stdin/stdout.")
    parser.add_argument("--stdio", action="store_true",
                        help="talk over stdin/stdout (the default and only transport; "
                             "accepted because clients such as VS Code pass it)")
    parser.add_argument("--debounce", type=float, default=50.0, metavar="MS",
                        help="wait this long after the last change before checking "
                             "(default: 50 ms)")
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from reqtool.cli.main import UsageError

    if not 0 <= args.debounce <= 10_000:
        raise UsageError("--debounce must be between 0 and 10000 ms")
    from reqtool.lsp.server import serve

    serve(args.debounce / 1000.0)
    return 0
