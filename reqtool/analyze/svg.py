"""Deterministic SVG of a matplotlib figure: the one helper every plot of reqtool uses."""

from __future__ import annotations

import io
from typing import Any


def svg_text(figure: Any, salt: str = "reqtool") -> str:
    """The figure as SVG that is the same bytes for the same figure: no date, and element
    ids hashed with a fixed salt (matplotlib's default salt is random per process)."""
    import matplotlib

    buffer = io.StringIO()
    with matplotlib.rc_context({"svg.hashsalt": salt}):
        figure.savefig(buffer, format="svg", metadata={"Date": None})
    return buffer.getvalue()
