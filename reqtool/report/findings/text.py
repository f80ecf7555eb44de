"""Human-readable check output: ``file:line:col: severity[rule] id: message``."""

from __future__ import annotations

from reqtool.check.runner import CheckResult
from reqtool.load.diagnostics import Finding, Severity

_COLOURS = {Severity.ERROR: "\033[1;31m", Severity.WARNING: "\033[1;33m",
            Severity.INFO: "\033[36m"}
_BOLD, _DIM, _RESET = "\033[1m", "\033[2m", "\033[0m"


def format_finding(finding: Finding, colour: bool = False) -> str:
    """One finding: its headline, then its notes indented by two spaces."""
    label = f"{finding.severity.label}[{finding.rule}]"
    where = f"{finding.location}:"
    if colour:
        label = f"{_COLOURS[finding.severity]}{label}{_RESET}"
        where = f"{_BOLD}{where}{_RESET}"
    subject = f"{finding.requirement}: " if finding.requirement else ""
    lines = [f"{where} {label} {subject}{finding.message}"]
    lines.extend(f"  {note}" for note in finding.notes)
    return "\n".join(lines)


def render(result: CheckResult, *, colour: bool = False, show_info: bool = True) -> str:
    """The whole report, ending with a one-line summary."""
    lines = [format_finding(f, colour) for f in result.findings
             if show_info or f.severity is not Severity.INFO]
    counts = result.count()
    requirements = sum(d.requirements for d in result.documents)
    files = len(result.files)
    summary = (f"{files} file{'s' * (files != 1)}, {requirements} requirement"
               f"{'s' * (requirements != 1)}: {counts[Severity.ERROR]} error"
               f"{'s' * (counts[Severity.ERROR] != 1)}, {counts[Severity.WARNING]} warning"
               f"{'s' * (counts[Severity.WARNING] != 1)}, {counts[Severity.INFO]} info")
    if result.errors:
        summary += f"; {len(result.errors)} file{'s' * (len(result.errors) != 1)} unreadable"
    lines.append(f"{_DIM}{summary}{_RESET}" if colour else summary)
    return "\n".join(lines) + "\n"
