"""Findings and source errors: what every stage reports to the user, with a location."""

from __future__ import annotations

import enum
from dataclasses import dataclass, field
from typing import Any


class Severity(enum.IntEnum):
    """How bad a finding is. Ordered so that ``max()`` gives the worst."""

    INFO = 1
    WARNING = 2
    ERROR = 3

    @property
    def label(self) -> str:
        return self.name.lower()

    @classmethod
    def parse(cls, text: str) -> Severity:
        try:
            return cls[text.strip().upper()]
        except KeyError:
            raise ValueError(text) from None


@dataclass(frozen=True, slots=True)
class Position:
    """A place in a source file, 1-based line and column."""

    line: int
    column: int


@dataclass(slots=True)
class Finding:
    """One diagnostic: a rule that fired on a requirement or a document.

    ``message`` is the one-line summary; ``notes`` are the lines that explain the numbers
    behind it and how to fix it; ``data`` holds those numbers for machine output.
    """

    rule: str
    severity: Severity
    file: str
    message: str
    requirement: str | None = None
    position: Position | None = None
    notes: tuple[str, ...] = ()
    data: dict[str, Any] = field(default_factory=dict)
    # A place that is not a line and column: a Word paragraph "¶42", an Excel cell
    # "Sheet1!C12" (findings of a document checked where it is, reqtool check spec.docx).
    where: str | None = None

    @property
    def line(self) -> int | None:
        return self.position.line if self.position else None

    @property
    def column(self) -> int | None:
        return self.position.column if self.position else None

    @property
    def location(self) -> str:
        if self.where is not None:
            return f"{self.file}:{self.where}"
        if self.position is None:
            return self.file
        return f"{self.file}:{self.position.line}:{self.position.column}"


class SourceError(Exception):
    """A file that cannot be read or parsed at all (exit status 2).

    Its ``str`` is the one line the user sees: ``file:line:column: message``.
    """

    def __init__(self, file: str, message: str, position: Position | None = None) -> None:
        self.file = file
        self.message = message
        self.position = position
        where = file if position is None else f"{file}:{position.line}:{position.column}"
        super().__init__(f"{where}: {message}")
