"""A minimal LSP client: spawns ``reqtool lsp`` and speaks JSON-RPC over its stdin/stdout,
as an editor does (Content-Length framing, requests with ids, notifications)."""

from __future__ import annotations

import json
import os
import queue
import subprocess
import sys
import threading
import time
from pathlib import Path
from typing import Any

REQTOOL = str(Path(sys.executable).with_name("reqtool"))


def uri(path: Path) -> str:
    return path.resolve().as_uri()


class LspClient:
    """One server process; ``request`` waits for the answer, notifications are queued."""

    def __init__(self, root: Path, *args: str, command: list[str] | None = None) -> None:
        self.root = root
        self.process = subprocess.Popen(
            command or [REQTOOL, "lsp", *args], cwd=root, stdin=subprocess.PIPE,
            stdout=subprocess.PIPE, stderr=subprocess.PIPE,
            env={**os.environ, "PYTHONUNBUFFERED": "1"})
        self.next_id = 0
        self.responses: dict[int, Any] = {}
        self.notifications: queue.Queue[dict[str, Any]] = queue.Queue()
        self.diagnostics: dict[str, list[dict[str, Any]]] = {}
        self.versions: dict[str, list[int | None]] = {}  # of every publish, in order
        self.lock = threading.Condition()
        self.reader = threading.Thread(target=self._read, daemon=True)
        self.reader.start()

    # -- framing ---------------------------------------------------------------------
    def _send(self, message: dict[str, Any]) -> None:
        body = json.dumps({"jsonrpc": "2.0", **message}).encode("utf-8")
        assert self.process.stdin is not None
        self.process.stdin.write(b"Content-Length: %d\r\n\r\n" % len(body) + body)
        self.process.stdin.flush()

    def _read(self) -> None:
        stream = self.process.stdout
        assert stream is not None
        while True:
            headers: dict[str, str] = {}
            while True:
                line = stream.readline()
                if not line:
                    return
                if line in (b"\r\n", b"\n"):
                    break
                name, _, value = line.decode("ascii").partition(":")
                headers[name.strip().lower()] = value.strip()
            body = stream.read(int(headers["content-length"]))
            message = json.loads(body)
            if "id" in message and "method" not in message:
                with self.lock:
                    self.responses[message["id"]] = message
                    self.lock.notify_all()
            elif "id" in message:  # a request of the server (e.g. window/workDoneProgress)
                self._send({"id": message["id"], "result": None})
            else:
                if message["method"] == "textDocument/publishDiagnostics":
                    params = message["params"]
                    with self.lock:
                        self.diagnostics[params["uri"]] = params["diagnostics"]
                        self.versions.setdefault(params["uri"], []).append(params.get("version"))
                message["received"] = time.perf_counter()
                self.notifications.put(message)

    # -- messages --------------------------------------------------------------------
    def request(self, method: str, params: Any, timeout: float = 60.0) -> Any:
        self.next_id += 1
        number = self.next_id
        self._send({"id": number, "method": method, "params": params})
        deadline = time.monotonic() + timeout
        with self.lock:
            while number not in self.responses:
                left = deadline - time.monotonic()
                if left <= 0 or self.process.poll() is not None:
                    raise TimeoutError(f"no answer to {method}: {self.stderr_text()}")
                self.lock.wait(min(left, 0.5))
            answer = self.responses.pop(number)
        if "error" in answer:
            raise RuntimeError(f"{method}: {answer['error']}")
        return answer["result"]

    def notify(self, method: str, params: Any) -> None:
        self._send({"method": method, "params": params})

    def initialize(self, encoding: str | None = None) -> Any:
        capabilities: dict[str, Any] = {
            "textDocument": {"publishDiagnostics": {"versionSupport": True},
                             "hover": {"contentFormat": ["markdown", "plaintext"]},
                             "codeAction": {"codeActionLiteralSupport": {"codeActionKind": {
                                 "valueSet": ["quickfix", "source.fixAll"]}}}}}
        if encoding:
            capabilities["general"] = {"positionEncodings": [encoding]}
        result = self.request("initialize", {
            "processId": os.getpid(), "rootUri": uri(self.root),
            "workspaceFolders": [{"uri": uri(self.root), "name": self.root.name}],
            "capabilities": capabilities})
        self.notify("initialized", {})
        return result

    def wait_diagnostics(self, file_uri: str, version: int | None = None,
                         timeout: float = 60.0) -> tuple[list[dict[str, Any]], float]:
        """The next diagnostics published for ``file_uri`` (with ``version`` if given)."""
        deadline = time.monotonic() + timeout
        while True:
            left = deadline - time.monotonic()
            try:
                message = self.notifications.get(timeout=max(left, 0.01))
            except queue.Empty:
                raise TimeoutError(f"no diagnostics for {file_uri}: "
                                   f"{self.stderr_text()}") from None
            if message["method"] != "textDocument/publishDiagnostics":
                continue
            params = message["params"]
            if params["uri"] == file_uri and (version is None
                                              or params.get("version") == version):
                return params["diagnostics"], message["received"]

    def open(self, path: Path, text: str | None = None, version: int = 1) -> str:
        file_uri = uri(path)
        self.notify("textDocument/didOpen", {"textDocument": {
            "uri": file_uri, "languageId": "yaml", "version": version,
            "text": path.read_text(encoding="utf-8") if text is None else text}})
        return file_uri

    def change(self, file_uri: str, version: int, text: str) -> None:
        self.notify("textDocument/didChange", {
            "textDocument": {"uri": file_uri, "version": version},
            "contentChanges": [{"text": text}]})

    def stderr_text(self) -> str:
        if self.process.poll() is None:
            return "(server running)"
        assert self.process.stderr is not None
        return self.process.stderr.read().decode("utf-8", "replace")[-2000:]

    def close(self) -> int:
        try:
            self.request("shutdown", None, timeout=10)
            self.notify("exit", None)
            return self.process.wait(timeout=10)
        except Exception:
            self.process.kill()
            self.process.wait()
            raise


def apply_edits(text: str, edits: list[dict[str, Any]]) -> str:
    """Apply LSP TextEdits (UTF-16 positions, as the client announced nothing else)."""
    lines = text.split("\n")

    def offset(position: dict[str, int]) -> int:
        before = sum(len(line) + 1 for line in lines[:position["line"]])
        line = lines[position["line"]] if position["line"] < len(lines) else ""
        units = 0
        for index, char in enumerate(line):
            if units >= position["character"]:
                return before + index
            units += 2 if ord(char) > 0xFFFF else 1
        return before + len(line)

    spans = sorted(((offset(e["range"]["start"]), offset(e["range"]["end"]), e["newText"])
                    for e in edits), reverse=True)
    for start, end, new in spans:
        text = text[:start] + new + text[end:]
    return text
