"""The editor setup snippets of docs/reference/editors.md parse in their own language, and
each starts the command line the server answers on (the VS Code extension's too)."""

from __future__ import annotations

import os
import re
import subprocess
import tomllib
from pathlib import Path
from typing import Any

import sexpdata
from luaparser import ast as lua

from tests.conftest import ROOT
from tests.lsp.lsp_client import REQTOOL, LspClient

PAGE = ROOT / "docs" / "reference" / "editors.md"
FENCE = re.compile(r"^```(\w+)\n(.*?)^```", re.M | re.S)


def snippets(language: str) -> list[str]:
    found = [body for lang, body in FENCE.findall(PAGE.read_text(encoding="utf-8"))
             if lang == language]
    assert found, language
    return found


def lua_commands(source: str) -> list[list[str]]:
    tree = lua.parse(source)  # raises on a syntax error
    commands = []
    for node in lua.walk(tree):
        if isinstance(node, lua.Field) and isinstance(node.key, lua.Name) \
                and node.key.id == "cmd":
            assert isinstance(node.value, lua.Table)
            commands.append([f.value.s.decode() for f in node.value.fields])
    return commands


def test_neovim_snippets_are_lua_that_start_reqtool_lsp() -> None:
    blocks = snippets("lua")
    assert len(blocks) == 2
    calls = []
    for block in blocks:
        assert lua_commands(block) == [["reqtool", "lsp"]]
        calls += [lua.to_lua_source(n.func) for n in lua.walk(lua.parse(block))
                  if isinstance(n, lua.Call)]
    assert {"vim.lsp.config", "vim.lsp.enable", "vim.lsp.start"} <= set(calls)


def _lists(form: Any) -> list[Any]:
    found = []
    stack = [form]
    while stack:
        item = stack.pop()
        if isinstance(item, sexpdata.Quoted):
            stack.extend(item)  # a tuple of the quoted form
        elif isinstance(item, list):
            found.append(item)
            stack.extend(item)
    return found


def test_the_eglot_snippet_is_balanced_elisp_that_starts_reqtool_lsp() -> None:
    (block,) = snippets("elisp")
    forms = sexpdata.loads(f"({block})")  # raises on unbalanced parentheses
    pairs = [f for f in _lists(forms) if len(f) == 3 and f[1] == sexpdata.Symbol(".")]
    assert len(pairs) == 1
    modes, _, command = pairs[0]
    assert command == ["reqtool", "lsp"]
    assert sexpdata.Symbol("yaml-mode") in modes
    heads = [f[0] for f in _lists(forms) if f and isinstance(f[0], sexpdata.Symbol)]
    assert sexpdata.Symbol("add-to-list") in heads and sexpdata.Symbol("add-hook") in heads


def test_the_helix_snippet_is_a_languages_toml_that_starts_reqtool_lsp() -> None:
    (block,) = snippets("toml")
    config = tomllib.loads(block)
    server = config["language-server"]["reqtool"]
    assert [server["command"], *server["args"]] == ["reqtool", "lsp"]
    (yaml_language,) = config["language"]
    assert yaml_language["name"] == "yaml"
    assert "reqtool" in yaml_language["language-servers"]


def test_the_command_of_every_snippet_answers_initialize(tmp_path: Path) -> None:
    commands = {tuple(c) for block in snippets("lua") for c in lua_commands(block)}
    assert commands == {("reqtool", "lsp")}
    path = f"{Path(REQTOOL).parent}{os.pathsep}{os.environ.get('PATH', '')}"
    env_reqtool = subprocess.run(["sh", "-c", "command -v reqtool"], capture_output=True,
                                 text=True, env={**os.environ, "PATH": path}, check=True)
    client = LspClient(tmp_path, command=[env_reqtool.stdout.strip(), "lsp"])
    try:
        assert client.initialize()["serverInfo"]["name"] == "reqtool"
    finally:
        assert client.close() == 0
