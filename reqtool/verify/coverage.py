"""Which quantitative fields of a requirement its links check.

A requirement is verified only when every quantitative field it states is covered by a
passing link: a link covers the field its criterion compares (``min >= result`` covers
``min``); a human method (inspection, review, demonstration), once accepted, covers the whole
requirement. A field no link checks leaves the requirement *not verified* — a controllability
requirement with ``attitude_error: 0.1 deg`` is not verified by a link on its wind factor.

Conditions are not limits: a bandwidth's ``amplitude`` says at which amplitude ``min`` holds,
a duty cycle's ``frequency`` and ``duration`` qualify its amplitude.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol

from reqtool.load.quantities import Quantity
from reqtool.verify.criteria import Criterion, CriterionError

HUMAN_METHODS = ("inspection", "review", "demonstration")
CONDITIONS: dict[str, frozenset[str]] = {
    "bandwidth": frozenset({"amplitude"}),
    "duty_cycle": frozenset({"frequency", "duration"}),
}
_NOT_LIMITS = frozenset({"id", "kind", "title", "text", "rationale", "source", "derived_from",
                         "verified_by", "status", "tags"})


class _Link(Protocol):
    method: str
    status: str
    criterion: str | None


def stated_fields(requirement: object) -> list[str]:
    """The quantitative fields ``requirement`` states (quantities and numbers, set)."""
    kind = str(getattr(requirement, "kind", ""))
    skip = _NOT_LIMITS | CONDITIONS.get(kind, frozenset())
    names = []
    for name in type(requirement).model_fields:  # type: ignore[attr-defined]
        value = getattr(requirement, name)
        if name in skip or value is None or isinstance(value, bool):
            continue
        if isinstance(value, (Quantity, int, float)):
            names.append(name)
    return names


def uncovered_fields(requirement: object, links: Sequence[_Link]) -> list[str]:
    """The stated fields that no passing link checks (empty: all are covered)."""
    covered: set[str] = set()
    for link in links:
        if link.method in HUMAN_METHODS and link.status in ("pending", "accepted", "pass"):
            return []
        if link.status == "pass" and link.criterion:
            try:
                covered.add(Criterion.parse(link.criterion).field)
            except CriterionError:  # pragma: no cover - a passing link's criterion parsed
                continue
    return [name for name in stated_fields(requirement) if name not in covered]
