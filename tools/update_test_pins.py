"""Move the pins of the tools that judge reqtool's code to their newest releases, if they pass.

The test suite runs ruff, mypy (with the PyYAML stubs) and import-linter, and installs npm
packages it drives (actionlint, Microsoft's SARIF multitool, vsce and the VS Code language
client). Each is pinned to one exact version (``PINS`` below says where), so that the README's
test command gives the next user the verdicts it gave the last: an unpinned ``mypy>=1.10``
once resolved to a mypy whose strict mode failed the suite on a fresh install. The pins are
moved on purpose, by this script, run on a schedule (weekly, say; ``docs/ci.md``):

1. asks the registries, through their own clients, for each tool's newest release
   (``pip index versions NAME``, ``npm view NAME version``);
2. rewrites the pins that are behind (``pyproject.toml``'s ``test`` extra, the constants of
   ``tests/docs``, ``editors/vscode/package.json`` and its lock file);
3. installs the project with the new pins in a scratch venv (``pip install -e '.[test]'``)
   and runs what the tools judge there: ``ruff check``, ``mypy --strict``, ``lint-imports``
   and the tests that drive the npm tools;
4. prints each pin that moved (old -> new) and the verdict. If a check fails the files are put
   back as they were (``--keep`` leaves them, to fix the code against the new release).

``--check`` only asks and lists the pins that are behind (exit status 1 if any): for a
scheduled job that opens an issue rather than a change. ``tests/test_static_analysis.py``
holds every pin of ``PINS`` exact (and the venv at its pin).

Run:  python tools/update_test_pins.py [--check] [--keep]
"""

from __future__ import annotations

import argparse
import json
import re
import shutil
import subprocess
import sys
import tempfile
import venv
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PYPROJECT = ROOT / "pyproject.toml"
PACKAGE_JSON = ROOT / "editors" / "vscode" / "package.json"


@dataclass(frozen=True)
class Pin:
    """One judging tool: its registry, its name there, the file that pins it and the exact
    text of the pin in that file (``{version}`` where the version goes)."""

    registry: str  # "pypi" or "npm"
    name: str
    file: Path
    pattern: str

    def regex(self) -> re.Pattern[str]:
        before, after = (re.escape(part) for part in self.pattern.split("{version}"))
        return re.compile(f"{before}(?P<version>[0-9][0-9A-Za-z.+-]*){after}")

    def pinned(self) -> str:
        found = self.regex().findall(self.file.read_text(encoding="utf-8"))
        if len(found) != 1:
            raise SystemExit(f"{self.file.relative_to(ROOT)}: {len(found)} pins of {self.name} "
                             f"in the form {self.pattern!r}; expected exactly one")
        return str(found[0])

    def rewrite(self, version: str) -> None:
        text = self.file.read_text(encoding="utf-8")
        self.file.write_text(self.regex().sub(self.pattern.replace("{version}", version), text),
                             encoding="utf-8")


def _python(name: str) -> Pin:
    return Pin("pypi", name, PYPROJECT, f'"{name}=={{version}}"')


PINS = (
    _python("ruff"),
    _python("mypy"),
    _python("types-PyYAML"),
    _python("import-linter"),
    _python("pytest-xdist"),
    _python("pytest-timeout"),
    Pin("npm", "actionlint", ROOT / "tests" / "docs" / "test_ci_workflow.py",
        'ACTIONLINT = "actionlint@{version}"'),
    Pin("npm", "@microsoft/sarif-multitool", ROOT / "tests" / "docs" / "test_sarif_multitool.py",
        'MULTITOOL = "@microsoft/sarif-multitool@{version}"'),
    Pin("npm", "@vscode/vsce", PACKAGE_JSON, '"@vscode/vsce": "{version}"'),
    Pin("npm", "vscode-languageclient", PACKAGE_JSON, '"vscode-languageclient": "{version}"'),
)
# What the judging tools judge, run in the scratch venv with the new pins.
CHECKS = (
    ("ruff", ["-m", "ruff", "check", "reqtool", "tests", "benchmarks", "analyses", "evidence",
              "tools"]),
    ("mypy --strict", ["-m", "mypy", "--strict", "reqtool"]),
    ("the npm tools' tests", ["-m", "pytest", "-q", "-p", "no:cacheprovider",
                              "tests/docs/test_ci_workflow.py",
                              "tests/docs/test_sarif_multitool.py", "tests/editors"]),
)


def newest(pin: Pin) -> str:
    """The newest release of ``pin``'s tool, from its registry's own client."""
    if pin.registry == "pypi":
        out = subprocess.run([sys.executable, "-m", "pip", "index", "versions", pin.name],
                             capture_output=True, text=True, check=True, timeout=120).stdout
        found = re.search(rf"^{re.escape(pin.name)} \(([^)]+)\)", out, re.M | re.I)
        if found is None:
            raise SystemExit(f"pip index versions {pin.name}: no version in {out!r}")
        return found[1]
    npm = shutil.which("npm")
    if npm is None:
        raise SystemExit("npm is needed to ask for the npm tools' releases")
    out = subprocess.run([npm, "view", pin.name, "version", "--json"], capture_output=True,
                         text=True, check=True, timeout=120).stdout
    return str(json.loads(out))


def _verify(python: Path) -> list[tuple[str, bool, str]]:
    results = []
    for name, args in CHECKS:
        done = subprocess.run([str(python), *args], cwd=ROOT, capture_output=True, text=True,
                              timeout=3600, check=False)
        results.append((name, done.returncode == 0, (done.stdout + done.stderr)[-3000:]))
    lint = python.with_name("lint-imports")
    done = subprocess.run([str(lint)], cwd=ROOT, capture_output=True, text=True, timeout=600,
                          check=False)
    results.append(("lint-imports", done.returncode == 0, done.stdout[-3000:]))
    return results


def scratch_venv(folder: Path) -> Path:
    """A new venv in ``folder`` with the project and its test extra, as the README installs
    them; returns its python."""
    venv.create(folder, with_pip=True)
    python = folder / "bin" / "python"
    subprocess.run([str(python), "-m", "pip", "install", "-q", "-e", f"{ROOT}[test]"],
                   check=True, timeout=3600)
    return python


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--check", action="store_true",
                        help="only list the pins behind the newest releases (exit 1 if any)")
    parser.add_argument("--keep", action="store_true",
                        help="keep the new pins even when a check fails with them")
    args = parser.parse_args(argv)
    moves = []
    for pin in PINS:
        old, new = pin.pinned(), newest(pin)
        print(f"{pin.registry:4} {pin.name:28} pinned {old:12} newest {new}")
        if old != new:
            moves.append((pin, old, new))
    if not moves:
        print("every pin is at the newest release")
        return 0
    if args.check:
        return 1
    saved = {p.file: p.file.read_text(encoding="utf-8") for p, _, _ in moves}
    lock = PACKAGE_JSON.with_name("package-lock.json")
    saved[lock] = lock.read_text(encoding="utf-8")
    for pin, _, new in moves:
        pin.rewrite(new)
    if any(pin.file == PACKAGE_JSON for pin, _, _ in moves):
        subprocess.run([shutil.which("npm") or "npm", "install", "--package-lock-only",
                        "--no-audit", "--no-fund"], cwd=PACKAGE_JSON.parent, check=True,
                       timeout=600)
    with tempfile.TemporaryDirectory(prefix="reqtool-pins-") as scratch:
        results = _verify(scratch_venv(Path(scratch)))
    for name, passed, output in results:
        print(f"{'pass' if passed else 'FAIL'}: {name}")
        if not passed:
            print(output)
    green = all(passed for _, passed, _ in results)
    for pin, old, new in moves:
        print(f"{pin.file.relative_to(ROOT)}: {pin.name} {old} -> {new}")
    if not green and not args.keep:
        for path, text in saved.items():
            path.write_text(text, encoding="utf-8")
        print("a check failed with the new pins: the files are as they were (--keep to keep "
              "the new pins and fix the code)")
        return 1
    print("the new pins pass every check: commit them" if green else
          "kept the new pins although a check failed (--keep)")
    return 0 if green else 1


if __name__ == "__main__":
    raise SystemExit(main())
