"""``.pre-commit-hooks.yaml`` is valid and its entries run the real command."""

from __future__ import annotations

import re
import shlex
from collections.abc import Callable

import yaml

from tests.conftest import REQUIREMENTS, ROOT

Cli = Callable[..., tuple[int, str, str]]
REQUIRED = {"id", "name", "entry", "language"}


def _hooks() -> list[dict[str, object]]:
    hooks = yaml.safe_load((ROOT / ".pre-commit-hooks.yaml").read_text(encoding="utf-8"))
    assert isinstance(hooks, list) and hooks
    return hooks


def test_hooks_have_the_fields_pre_commit_needs() -> None:
    ids = [hook["id"] for hook in _hooks()]
    assert len(ids) == len(set(ids)) and "reqtool-check" in ids
    for hook in _hooks():
        assert set(hook) >= REQUIRED, hook
        language = hook["language"]
        assert language == "python", hook
        re.compile(str(hook.get("files", "")))


def test_hook_entries_are_reqtool_commands_that_run(cli: Cli) -> None:
    for hook in _hooks():
        program, *args = shlex.split(str(hook["entry"]))
        assert program == "reqtool"
        files = [] if hook.get("pass_filenames") is False else [str(REQUIREMENTS / "h2.yaml")]
        status, out, err = cli(*args, *files, str(REQUIREMENTS / "h2.yaml"))
        assert status in (0, 1), err  # ran and checked: 0 clean, 1 findings
        assert "requirements" in out
