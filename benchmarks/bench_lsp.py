"""Benchmark: `reqtool lsp` diagnostics of a 1,000-requirement document after a change.

Target (issue 12): the diagnostics of the changed document arrive within 200 ms of the
`textDocument/didChange` that changed it, debounce included. A real `reqtool lsp` process
is driven over stdio by the JSON-RPC client of the test suite; each change edits one
amplitude (so the document is re-parsed, re-validated and re-checked and the project-wide
rules re-run), and the time runs from writing the change to reading the
`publishDiagnostics` of that version. Side by side: `reqtool check` of the same document in
a new process, the way the findings reached an editor before (e.g. a run-on-save task).

Run: python benchmarks/bench_lsp.py [--requirements 1000] [--changes 30] [--debounce 50]
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from benchmarks.bench_check import generate
from tests.lsp.lsp_client import REQTOOL, LspClient

TARGET_S = 0.200


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--requirements", type=int, default=1000)
    parser.add_argument("--changes", type=int, default=30)
    parser.add_argument("--debounce", type=float, default=50.0, help="ms (the default)")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        folder = root / "requirements"
        folder.mkdir()
        (path,) = generate(folder, 1, args.requirements)
        (root / "reqtool.toml").write_text("required = []\n", encoding="utf-8")
        text = path.read_text(encoding="utf-8")
        amplitude = text.index("amplitude: ") + len("amplitude: ")
        client = LspClient(root, "--debounce", f"{args.debounce:g}")
        try:
            client.initialize()
            file_uri = client.open(path, text)
            start = time.perf_counter()
            diagnostics, received = client.wait_diagnostics(file_uri, version=1)
            first = received - start
            times = []
            for version in range(2, args.changes + 2):
                changed = f"{text[:amplitude]}0.{version % 9 + 1}{text[amplitude + 3:]}"
                sent = time.perf_counter()
                client.change(file_uri, version, changed)
                diagnostics, received = client.wait_diagnostics(file_uri, version=version)
                times.append(received - sent)
        finally:
            client.close()
        cli = []
        for _ in range(3):
            began = time.perf_counter()
            subprocess.run([REQTOOL, "check", "-q", str(path)], cwd=root, check=False,
                           stdout=subprocess.DEVNULL)
            cli.append(time.perf_counter() - began)
    median = statistics.median(times)
    worst = max(times)
    p90 = sorted(times)[int(0.9 * (len(times) - 1))]
    print(f"document: {args.requirements} requirements, {len(diagnostics)} diagnostics, "
          f"debounce {args.debounce:g} ms, {args.changes} changes")
    print(f"first diagnostics after didOpen (cold)      : {1000 * first:7.1f} ms")
    print(f"didChange -> publishDiagnostics, median      : {1000 * median:7.1f} ms   "
          f"ratio {median / TARGET_S:.2f} of the 200 ms target")
    print(f"didChange -> publishDiagnostics, p90 / worst : {1000 * p90:7.1f} / "
          f"{1000 * worst:.1f} ms   worst ratio {worst / TARGET_S:.2f}")
    print(f"reqtool check of the document, new process   : {1000 * min(cli):7.1f} ms   "
          f"(lsp median is {min(cli) / median:.1f}x faster)")


if __name__ == "__main__":
    main()
