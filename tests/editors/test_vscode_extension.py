"""The VS Code extension: installed from the npm registry, packaged with vsce, and started
the way VS Code starts it (``reqtool lsp --stdio``, which then answers ``initialize``).

Needs node and npm (``.ci/run`` installs them when missing); in CI (``CI=true``) a machine
without them fails this test instead of skipping it.
"""

from __future__ import annotations

import json
import os
import shutil
import zipfile
from pathlib import Path

import pytest

from tests.lsp.lsp_client import REQTOOL, LspClient
from tests.processes import run_tool

REPO = Path(__file__).resolve().parents[2]
EXTENSION = REPO / "editors" / "vscode"

WIRING = r"""
// Load extension.js as VS Code would, with the `vscode` API and the language client
// replaced by recorders, and print how it starts the server.
const Module = require("module");
const recorded = {};
const vscode = {
  workspace: {
    getConfiguration: (section) => ({
      get: (key) => (section === "reqtool" && key === "server.command")
        ? process.argv[1] : undefined,
    }),
    createFileSystemWatcher: (glob) => ({ glob }),
  },
};
class LanguageClient {
  constructor(id, name, serverOptions, clientOptions) {
    Object.assign(recorded, { id, name, serverOptions, clientOptions });
  }
  start() { recorded.started = true; return Promise.resolve(); }
  stop() { return Promise.resolve(); }
}
const original = Module._load;
Module._load = function (request, parent, isMain) {
  if (request === "vscode") return vscode;
  if (request === "vscode-languageclient/node") {
    return { LanguageClient, TransportKind: { stdio: 0, ipc: 1 } };
  }
  return original.call(this, request, parent, isMain);
};
const extension = require("./extension.js");
const context = { subscriptions: [] };
Promise.resolve(extension.activate(context)).then(() => {
  recorded.subscriptions = context.subscriptions.length;
  console.log(JSON.stringify(recorded));
});
"""


def _node_tools() -> tuple[str, str]:
    node, npm = shutil.which("node"), shutil.which("npm")
    if node is None or npm is None:
        message = ("node and npm are needed to package the VS Code extension "
                   "(.ci/run installs them)")
        if os.environ.get("CI") == "true":
            pytest.fail(message)
        pytest.skip(message)
    return node, npm


@pytest.fixture(scope="module")
def built(tmp_path_factory: pytest.TempPathFactory) -> Path:
    _, npm = _node_tools()
    folder = tmp_path_factory.mktemp("vscode") / "reqtool"
    shutil.copytree(EXTENSION, folder, ignore=shutil.ignore_patterns("node_modules", "*.vsix"))
    run_tool([npm, "ci", "--no-audit", "--no-fund", "--loglevel=error"], cwd=folder,
             check=True, timeout=600)
    return folder


def test_vsce_packages_the_extension_with_its_language_client(built: Path) -> None:
    vsix = built / "reqtool.vsix"
    done = run_tool([built / "node_modules" / ".bin" / "vsce", "package", "--out", vsix],
                    cwd=built, timeout=300)
    assert done.returncode == 0, done.stdout + done.stderr
    with zipfile.ZipFile(vsix) as archive:
        names = set(archive.namelist())
        manifest = json.loads(archive.read("extension/package.json"))
    assert {"extension/extension.js", "extension/server.js",
            "extension/node_modules/vscode-languageclient/package.json"} <= names
    assert not any(n.startswith("extension/node_modules/@vscode/vsce/") for n in names)
    assert manifest["main"] == "./extension.js"
    assert "onLanguage:yaml" in manifest["activationEvents"]


def test_the_extension_starts_reqtool_lsp_over_stdio_and_it_answers(built: Path,
                                                                     tmp_path: Path) -> None:
    node, _ = _node_tools()
    done = run_tool([node, "-e", WIRING, REQTOOL], cwd=built, check=True, timeout=60)
    recorded = json.loads(done.stdout)
    run = recorded["serverOptions"]["run"]
    assert recorded["started"] and recorded["subscriptions"] == 1
    assert run["command"] == REQTOOL and run["args"][:1] == ["lsp"]
    assert run["transport"] == 0  # TransportKind.stdio: the client appends --stdio
    assert recorded["clientOptions"]["documentSelector"] == [{"scheme": "file",
                                                              "language": "yaml"}]
    client = LspClient(tmp_path, command=[run["command"], *run["args"], "--stdio"])
    try:
        answer = client.initialize()
        assert answer["serverInfo"]["name"] == "reqtool"
        assert {"hoverProvider", "codeActionProvider", "completionProvider",
                "definitionProvider"} <= set(answer["capabilities"])
    finally:
        assert client.close() == 0
