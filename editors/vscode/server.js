// How the extension starts the language server: `reqtool lsp` over stdio. Kept free of the
// `vscode` module so that a test can run it with plain node and start the same command.
"use strict";

function serverCommand(settings) {
  const get = (key, fallback) => {
    const value = settings && typeof settings.get === "function" ? settings.get(key) : undefined;
    return value === undefined || value === null || value === "" ? fallback : value;
  };
  const args = ["lsp", "--debounce", String(get("server.debounceMs", 50))];
  return { command: String(get("server.command", "reqtool")), args };
}

module.exports = { serverCommand };
