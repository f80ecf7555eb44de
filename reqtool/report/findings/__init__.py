"""Writers of check results: ``text``, ``json``, ``sarif``, ``junit`` (one module each)."""

from __future__ import annotations

from collections.abc import Callable

from reqtool.check.runner import CheckResult

FORMATS = ("text", "json", "sarif", "junit")


def writer(name: str) -> Callable[..., str]:
    """The ``render(result, ...) -> str`` function of format ``name``."""
    if name == "text":
        from reqtool.report.findings import text

        return text.render
    if name == "json":
        from reqtool.report.findings import json_format

        return json_format.render
    if name == "sarif":
        from reqtool.report.findings import sarif

        return sarif.render
    if name == "junit":
        from reqtool.report.findings import junit

        return junit.render
    raise ValueError(name)


__all__ = ["FORMATS", "CheckResult", "writer"]
