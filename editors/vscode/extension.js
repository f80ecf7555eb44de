// VS Code extension of reqtool: starts `reqtool lsp` (stdio) for YAML files; the server
// itself decides which of them are requirement documents or analysis files.
"use strict";

const vscode = require("vscode");
const { LanguageClient, TransportKind } = require("vscode-languageclient/node");
const { serverCommand } = require("./server");

let client;

function activate(context) {
  const { command, args } = serverCommand(vscode.workspace.getConfiguration("reqtool"));
  const run = { command, args, transport: TransportKind.stdio };
  client = new LanguageClient(
    "reqtool",
    "reqtool",
    { run, debug: run },
    {
      documentSelector: [{ scheme: "file", language: "yaml" }],
      synchronize: {
        fileEvents: vscode.workspace.createFileSystemWatcher("**/{*.yaml,*.yml,reqtool.toml}"),
      },
    },
  );
  context.subscriptions.push(client);
  return client.start();
}

function deactivate() {
  return client ? client.stop() : undefined;
}

module.exports = { activate, deactivate };
