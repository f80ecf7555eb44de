"""One ReqIF SPEC-OBJECT as what it is in its tool: a heading, or a requirement.

Tools mark headings differently: DOORS writes the Object Heading as ``ReqIF.ChapterName``
and leaves ``ReqIF.Text`` empty, Polarion gives heading objects a SPEC-OBJECT-TYPE named
``Heading``, StrictDoc writes sections with a ``ReqIF.ChapterName`` only, and the ERTMS
subset-026 export has an enumeration ``kind`` whose value is ``Heading``. Each becomes a
heading entry, not a requirement.

A requirement's id is the tool's readable id (``ReqIF.ForeignID``, ``requirementID``,
DOORS's prefix + absolute number) before the XML IDENTIFIER; a foreign attribute fills
reqtool's ``kind`` only when its value is a reqtool kind, otherwise the requirement is
``kind: text`` (prose) and the value is kept as a tag.
"""

from __future__ import annotations

import re
from collections import defaultdict
from dataclasses import dataclass, field
from typing import Any

from reqtool.exchange.field_mapping import FieldMap, convert_value, name_key
from reqtool.load.model import KIND_NAMES

TEXT_KIND = "text"
ID_PATTERN = re.compile(r"^[A-Za-z0-9_][A-Za-z0-9_.:/\[\]-]*$")
_NOT_ID = re.compile(r"[^A-Za-z0-9_.:/\[\]-]+")
_HEADING_WORDS = frozenset({"heading", "section", "chapter", "header", "title"})
_TYPE_NAMES = frozenset({"kind", "type", "object_type", "element_type", "category", "typ",
                         "requirement_type", "item_type", "work_item_type"})
PREFIX_NAMES = _PREFIX_NAMES = frozenset({"reqif_prefix", "prefix", "object_prefix"})
_CHAPTER_NAMES = frozenset({"reqif_chaptername", "object_heading", "chapter_name"})
_TEXT_NAMES = frozenset({"reqif_text", "object_text"})
_TEXT_WORDS = ("text", "txt", "string", "content", "statement", "desc")


@dataclass(slots=True)
class NoteBook:
    """Notes of one import, one line per kind of event however often it happens."""

    name: str
    lines: list[str] = field(default_factory=list)
    kept: dict[str, list[str]] = field(default_factory=lambda: defaultdict(list))
    grouped: dict[str, list[str]] = field(default_factory=lambda: defaultdict(list))

    def add(self, text: str) -> None:
        self.lines.append(f"{self.name}: {text}")

    def keep(self, label: str, requirement: str) -> None:
        """``label`` (an attribute, ``relation <type>``) had no field on ``requirement``."""
        self.kept[label].append(requirement)

    def group(self, what: str, example: str) -> None:
        """One more case of ``what`` (a sentence taking a count and examples)."""
        self.grouped[what].append(example)

    def finish(self) -> list[str]:
        out = list(self.lines)
        for what, examples in self.grouped.items():
            shown = "; ".join(examples[:3]) + (" ..." if len(examples) > 3 else "")
            out.append(f"{self.name}: {what.format(count=len(examples))}: {shown}")
        for label, ids in self.kept.items():
            shown = ", ".join(ids[:3]) + (f" and {len(ids) - 3} more" if len(ids) > 3 else "")
            relation = label.removeprefix("relation ")
            what = (f"relation type '{relation}' maps to no field (map it with --map-relation "
                    f"'{relation}=derived_from')" if relation != label
                    else f"attribute '{label}' has no reqtool field")
            out.append(f"{self.name}: {what}; kept as the tag '{label}: ...' on {shown}")
        return out


@dataclass(slots=True)
class ObjectEntry:
    """A converted SPEC-OBJECT: a heading title, or a requirement's fields."""

    heading: str | None
    item: dict[str, Any]


def readable_id(raw: str) -> str:
    """``raw`` as an id the format accepts: other characters become ``-``."""
    if ID_PATTERN.match(raw):
        return raw
    mapped = _NOT_ID.sub("-", raw.strip()).strip("-.:/")
    if mapped and not ID_PATTERN.match(mapped):
        mapped = f"_{mapped}"
    return mapped


def _is_heading_word(text: str) -> bool:
    key = name_key(text)
    return key in _HEADING_WORDS or key.endswith("_heading")


def convert_object(attributes: list[tuple[str, str, bool]], identifier: str,
                   long_name: str | None, description: str | None, type_name: str | None,
                   field_map: FieldMap, notes: NoteBook, module_prefix: str = ""
                   ) -> ObjectEntry:
    """The entry for one SPEC-OBJECT from its ``(label, text, ours)`` attributes;
    ``module_prefix``: the ReqIF.Prefix of its DOORS module (the SPECIFICATION)."""
    by_key = {name_key(label): text for label, text, _ in attributes}
    chapter = next((by_key[k] for k in _CHAPTER_NAMES if by_key.get(k)), "")
    text = next((by_key[k] for k in _TEXT_NAMES if by_key.get(k)), "")
    typed_heading = any(
        name_key(label) in _TYPE_NAMES and text_value and _is_heading_word(text_value)
        for label, text_value, _ in attributes)
    if (type_name and _is_heading_word(type_name)) or typed_heading or (chapter and not text):
        title = chapter or next((t for label, t, _ in attributes
                                 if field_map.field_for(label)[0] in ("title", "text") and t),
                                long_name or identifier)
        return ObjectEntry(" ".join(title.split()), {})
    item: dict[str, Any] = {}
    extra: list[tuple[str, str]] = []
    prefix = next((by_key[k] for k in _PREFIX_NAMES if by_key.get(k)), module_prefix)
    for label, value, ours in attributes:
        if name_key(label) in _PREFIX_NAMES:
            continue
        target, unit = field_map.field_for(label)
        if target is None:
            extra.append((label, value))
            continue
        if value == "" and not ours:
            continue
        if target in item:
            if " ".join(str(item[target]).split()) != " ".join(value.split()):
                extra.append((label, value))
            continue
        converted = convert_value(target, value, unit)
        if target == "kind" and converted not in KIND_NAMES:
            extra.append((label, value))  # 'Functional', 'Note': not a reqtool kind
            notes.group(f"{{count}} values of '{label}' are not reqtool kinds, so it is not "
                        "read as the kind; kept as tags", value)
            continue
        item[target] = converted
    raw_id = str(item.get("id") or "")
    if raw_id and prefix and raw_id.isdigit() and not raw_id.startswith(prefix):
        raw_id = f"{prefix}{raw_id}"  # DOORS: prefix + absolute number
    if not raw_id and long_name and ID_PATTERN.match(long_name):
        raw_id = long_name
    if not raw_id:
        raw_id = identifier
    item["id"] = readable_id(raw_id) or readable_id(identifier)
    if item["id"] != raw_id:
        notes.group("{count} ids have characters an id cannot hold; written as",
                    f"'{raw_id}' as '{item['id']}'")
    if long_name and long_name != raw_id and long_name != item["id"]:
        if "title" not in item:
            item["title"] = long_name
        elif long_name != item["title"]:
            extra.append(("LONG-NAME", long_name))
    if description:
        extra.append(("DESC", description))
    declared = any(field_map.field_for(label)[0] == "text" for label, _, _ in attributes)
    if "text" not in item and not declared:
        found = next(((label, value) for label, value in extra if value.strip() and any(
            word in name_key(label) for word in _TEXT_WORDS)), None)
        if found is not None:
            extra.remove(found)
            item["text"] = found[1]
            notes.group("{count} objects have no attribute that maps to 'text'; their only "
                        "textual attribute was taken (map another with --map 'NAME=text')",
                        f"'{found[0]}' of {item['id']}")
    if "kind" not in item:
        item["kind"] = TEXT_KIND
        if not item.get("text") and item.get("title"):
            item["text"] = item.pop("title")
    for label, value in extra:
        tag = f"{label}: {' '.join(value.split())}"
        tags = item.get("tags")
        item["tags"] = [*tags, tag] if isinstance(tags, list) else [tag]
        notes.keep(label, item["id"])
    return ObjectEntry(None, item)
