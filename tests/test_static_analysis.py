"""The code stays typed, linted and layered: ruff, mypy --strict and import-linter."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from tests.conftest import ROOT


def _run(*command: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(command, cwd=ROOT, capture_output=True, text=True, timeout=600)


def test_ruff_is_clean() -> None:
    proc = _run(sys.executable, "-m", "ruff", "check", "reqtool", "tests", "benchmarks", "analyses",
                "evidence", "tools")
    assert proc.returncode == 0, proc.stdout + proc.stderr


def test_mypy_strict_is_clean() -> None:
    proc = _run(sys.executable, "-m", "mypy", "--strict", "reqtool")
    assert proc.returncode == 0, proc.stdout + proc.stderr


def test_import_layers_hold() -> None:
    beside = Path(sys.executable).with_name("lint-imports")
    executable = str(beside) if beside.exists() else shutil.which("lint-imports")
    if executable is None:
        pytest.fail("lint-imports is not installed: pip install -e '.[test]'")
    proc = _run(executable)
    assert proc.returncode == 0, proc.stdout + proc.stderr


def test_every_package_is_listed_for_installation() -> None:
    import tomllib

    listed = set(tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"][
        "packages"])
    found = {".".join(p.relative_to(ROOT).parts[:-1])
             for p in (ROOT / "reqtool").rglob("__init__.py")}
    assert found | {"reqtool.templates"} == listed


def _pins() -> tuple[object, ...]:
    import importlib.util

    spec = importlib.util.spec_from_file_location("update_test_pins",
                                                  ROOT / "tools" / "update_test_pins.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return tuple(module.PINS)


def test_the_judging_tools_are_pinned_exactly_and_installed_at_their_pin() -> None:
    """ruff, mypy, its stubs, import-linter, pytest-xdist, pytest-timeout and the npm tools
    the tests fetch are pinned to one version each, where ``tools/update_test_pins.py``
    moves them; this venv has the pinned Python tools (a stale venv would judge with other
    versions)."""
    import json
    import re
    import tomllib
    from importlib.metadata import version

    pins = _pins()
    test_extra = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"][
        "optional-dependencies"]["test"]
    for pin in pins:
        pinned = pin.pinned()  # type: ignore[attr-defined]
        assert re.fullmatch(r"\d+(\.\d+)+", pinned), (pin, pinned)
        if pin.registry == "pypi":  # type: ignore[attr-defined]
            name = pin.name  # type: ignore[attr-defined]
            assert f"{name}=={pinned}" in test_extra
            assert version(name) == pinned, f"{name} {version(name)} installed, {pinned} pinned"
    judges = {"ruff", "mypy", "types-PyYAML", "import-linter"}
    assert judges <= {pin.name for pin in pins}  # type: ignore[attr-defined]
    for requirement in test_extra:  # no judge escapes its pin through a range
        name = re.split(r"[=<>!~\[ ]", requirement, maxsplit=1)[0]
        if name in judges:
            assert "==" in requirement, requirement
    package = json.loads((ROOT / "editors" / "vscode" / "package.json").read_text())
    lock = json.loads((ROOT / "editors" / "vscode" / "package-lock.json").read_text())
    for group in ("dependencies", "devDependencies"):
        for name, wanted in package[group].items():
            assert re.fullmatch(r"\d+(\.\d+)+", wanted), (name, wanted)  # no ^ or ~ ranges
            assert lock["packages"][f"node_modules/{name}"]["version"] == wanted
