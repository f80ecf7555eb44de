"""ReqIF -> reqtool documents: SPECIFICATIONs become documents, SPEC-OBJECTs requirements
or headings (``reqif_objects``), the SPEC-HIERARCHY their order and heading levels.

Parsing uses the ``reqif`` library, but only on text that ``xml_screening`` has passed (no
DTD, so no entity can be expanded or fetched). Attribute names map to fields through
``field_mapping``; a value that has no field is kept as a tag ``'<name>: <value>'`` and
reported in the notes, never dropped. The members of a multi-file ``.reqifz`` are converted
together, so that a relation in one member may join objects of another.
"""

from __future__ import annotations

import importlib
import re
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import PurePosixPath
from typing import Any

from reqif.models.reqif_spec_relation_type import (  # type: ignore[import-untyped]
    ReqIFSpecRelationType,
)
from reqif.models.reqif_types import SpecObjectAttributeType  # type: ignore[import-untyped]
from reqif.parser import ReqIFParser  # type: ignore[import-untyped]
from reqif.reqif_bundle import ReqIFBundle  # type: ignore[import-untyped]

from reqtool.exchange import reqif_profile as profile
from reqtool.exchange.field_mapping import FieldMap, name_key
from reqtool.exchange.imported import ImportedDocument, SourceLocation
from reqtool.exchange.reqif_objects import PREFIX_NAMES, NoteBook, ObjectEntry, convert_object
from reqtool.exchange.reqifz_archive import safe_member_path
from reqtool.exchange.xml_screening import screen_xml
from reqtool.load.diagnostics import Position, SourceError

# lxml ships no type information; the few calls made here are checked by the tests.
etree: Any = importlib.import_module("lxml.etree")

_DERIVATION_WORDS = ("deriv", "parent", "refine", "trace", "decompos")
_BLOCKS = {"p", "div", "li", "tr", "h1", "h2", "h3", "h4", "h5", "h6", "table", "ul", "ol"}
_SPEC_OBJECT = re.compile(r"<(?:\w+:)?SPEC-OBJECT\s[^>]*?IDENTIFIER\s*=\s*[\"']([^\"']+)")

__all__ = ["ImportedDocument", "ParsedReqif", "convert_reqif", "parse_reqif", "xhtml_text"]


@dataclass(slots=True)
class ParsedReqif:
    """One parsed ReqIF document, its display name and where each SPEC-OBJECT starts."""

    name: str
    bundle: ReqIFBundle
    lines: dict[str, Position]


def _object_lines(text: str) -> dict[str, Position]:
    lines: dict[str, Position] = {}
    line, last = 1, 0
    for match in _SPEC_OBJECT.finditer(text):
        line += text.count("\n", last, match.start())
        last = match.start()
        column = match.start() - (text.rfind("\n", 0, match.start()) + 1) + 1
        lines.setdefault(match[1], Position(line, column))
    return lines


def parse_reqif(raw: bytes, name: str) -> ParsedReqif:
    """Screen and parse one ReqIF document; ``SourceError`` if it is unsafe or not ReqIF."""
    text = screen_xml(raw, name)
    try:
        bundle = ReqIFParser.parse_from_string(text)
    except Exception as exc:  # the library raises many types on malformed ReqIF
        describe = getattr(exc, "get_description", None)
        detail = (describe() if callable(describe) else str(exc)) or type(exc).__name__
        raise SourceError(name, f"not a valid ReqIF document: {detail}") from None
    return ParsedReqif(name, bundle, _object_lines(text))


def xhtml_text(markup: str) -> str:
    """The plain text of an XHTML fragment: line breaks kept, tags dropped."""
    if "<" not in markup:
        return markup.strip()
    parser = etree.XMLParser(resolve_entities=False, no_network=True, load_dtd=False,
                             recover=True)
    root = etree.fromstring(f"<root>{markup}</root>".encode(), parser)
    if root is None:
        return re.sub(r"<[^>]+>", "", markup).strip()
    parts: list[str] = []

    def walk(node: Any) -> None:
        tag = etree.QName(node).localname.lower() if isinstance(node.tag, str) else ""
        if tag == "br" or (tag in _BLOCKS and parts and not parts[-1].endswith("\n")):
            parts.append("\n")
        if node.text:
            parts.append(node.text)
        for child in node:
            walk(child)
            if child.tail:
                parts.append(child.tail)
        if tag in _BLOCKS:
            parts.append("\n")

    walk(root)
    lines = "".join(parts).split("\n")
    text = "\n".join(line.strip() for line in lines).strip()
    return re.sub(r"\n{3,}", "\n\n", text)


def xhtml_exact(markup: str) -> str:
    """The text reqtool wrote as XHTML (``xhtml_value``), every character as it was."""
    parser = etree.XMLParser(resolve_entities=False, no_network=True, load_dtd=False)
    try:
        root = etree.fromstring(f"<root>{markup}</root>".encode(), parser)
    except etree.XMLSyntaxError:
        return xhtml_text(markup)
    parts: list[str] = []
    for node in root.iter():
        tag = etree.QName(node).localname if isinstance(node.tag, str) else ""
        if tag == "br":
            parts.append("\n")
        elif node.text and tag != "root":
            parts.append(node.text)
        if node is not root and node.tail and node.getparent() is not root:
            parts.append(node.tail)
    return "".join(parts)


class _Converter:
    def __init__(self, parts: Sequence[ParsedReqif], name: str, field_map: FieldMap) -> None:
        self.parts = parts
        self.field_map = field_map
        self.notes = NoteBook(name)
        self.types: dict[str, Any] = {}
        self.data_types: dict[str, Any] = {}
        self.objects: dict[str, tuple[Any, ParsedReqif]] = {}
        for part in parts:
            lookup = part.bundle.lookup
            self.types.update(lookup.spec_types_lookup)
            self.data_types.update(lookup.data_types_lookup)
            for ref, spec_object in lookup.spec_objects_lookup.items():
                self.objects.setdefault(ref, (spec_object, part))
        self.entries: dict[str, ObjectEntry] = {}
        self.prefix = ""  # the DOORS module prefix of the specification being read
        self.stated: set[str] = set()
        self.used: set[str] = set()  # derived_from given as an attribute (reqtool's own)
        self.empty = 0

    def definitions(self, type_ref: str | None) -> dict[str, Any]:
        spec_type = self.types.get(type_ref) if type_ref else None
        if spec_type is None:
            return {}
        found = getattr(spec_type, "attribute_definitions", None)
        if found is None:
            found = getattr(spec_type, "spec_attributes", None)
        return {d.identifier: d for d in found or []}

    def value_text(self, attribute: Any, definition: Any) -> str:
        kind = attribute.attribute_type
        if kind is SpecObjectAttributeType.XHTML and attribute.definition_ref.startswith(
                "reqtool-attribute-"):
            return xhtml_exact(attribute.value_stripped_xhtml or str(attribute.value))
        if kind is SpecObjectAttributeType.XHTML:
            return xhtml_text(attribute.value_stripped_xhtml or str(attribute.value))
        if kind is SpecObjectAttributeType.ENUMERATION:
            data_type = self.data_types.get(definition.datatype_definition) if definition else None
            values = getattr(data_type, "values_map", {}) if data_type is not None else {}
            shown = []
            for ref in attribute.value:
                enum = values.get(ref)
                shown.append(str(enum.long_name or enum.key or ref) if enum is not None else ref)
            return ", ".join(shown)
        return str(attribute.value)

    def attributes(self, values: list[Any] | None, type_ref: str | None
                   ) -> list[tuple[str, str, bool]]:
        definitions = self.definitions(type_ref)
        out = []
        for attribute in values or []:
            definition = definitions.get(attribute.definition_ref)
            label = (definition.long_name if definition is not None and definition.long_name
                     else attribute.definition_ref)
            out.append((str(label), self.value_text(attribute, definition),
                        attribute.definition_ref.startswith("reqtool-attribute-")))
        return out

    def entry(self, ref: str) -> ObjectEntry | None:
        """The converted object ``ref`` (None: not in the file, or empty prose)."""
        if ref not in self.entries:
            found = self.objects.get(ref)
            if found is None:
                self.notes.add(f"the hierarchy names SPEC-OBJECT {ref}, which the file does "
                               "not hold")
                return None
            spec_object, _ = found
            type_ref = spec_object.spec_object_type
            spec_type = self.types.get(type_ref) if type_ref else None
            self.entries[ref] = convert_object(
                self.attributes(spec_object.attributes, type_ref), spec_object.identifier,
                spec_object.long_name, spec_object.description,
                getattr(spec_type, "long_name", None), self.field_map, self.notes, self.prefix)
            item = self.entries[ref].item
            if "derived_from" in item:
                self.stated.add(ref)
            if "id" in item:
                self.unique_id(item)
        entry = self.entries[ref]
        if entry.heading is None and entry.item.get("kind") == "text" and not entry.item.get(
                "text"):
            return None
        return entry

    def unique_id(self, item: dict[str, Any]) -> None:
        given, number = str(item["id"]), 2
        while item["id"] in self.used:
            item["id"] = f"{given}-{number}"
            number += 1
        if item["id"] != given:
            self.notes.group("{count} ids repeat in the file; the repeats were renamed",
                             f"'{given}' as '{item['id']}'")
        self.used.add(str(item["id"]))

    def location(self, ref: str) -> SourceLocation | None:
        found = self.objects.get(ref)
        if found is None:
            return None
        return SourceLocation(found[1].name, found[1].lines.get(ref))

    def relations(self) -> None:
        for part in self.parts:
            content = part.bundle.core_content.req_if_content if part.bundle.core_content \
                else None
            for relation in (content.spec_relations if content else None) or []:
                self.relation(relation)

    def relation(self, relation: Any) -> None:
        source, target = self.entries.get(relation.source), self.entries.get(relation.target)
        spec_type = self.types.get(relation.relation_type_ref)
        label = str(spec_type.long_name if isinstance(spec_type, ReqIFSpecRelationType)
                    and spec_type.long_name else relation.relation_type_ref)
        if source is None or target is None or source.heading is not None or \
                target.heading is not None:
            self.notes.group("{count} relations do not join two imported requirements (an "
                             "end is a heading, empty or missing); not imported",
                             f"'{label}' from {relation.source} to {relation.target}")
            return
        mapped = (self.field_map.relation_field(label)
                  or self.field_map.relation_field(relation.relation_type_ref))
        derived = mapped == "derived_from" or (mapped is None and (
            relation.relation_type_ref == profile.DERIVED_FROM_TYPE
            or any(word in name_key(label) for word in _DERIVATION_WORDS)))
        item, target_id = source.item, str(target.item["id"])
        if derived:
            if relation.source not in self.stated:
                parents = item.setdefault("derived_from", [])
                if target_id not in parents:
                    parents.append(target_id)
            return
        tag = f"relation {label}: {target_id}"
        tags = item.get("tags")
        item["tags"] = [*tags, tag] if isinstance(tags, list) else [tag]
        if mapped is None:
            self.notes.keep(f"relation {label}", str(item["id"]))

    def specification(self, part: ParsedReqif, spec: Any, placed: set[str]
                      ) -> ImportedDocument:
        data: dict[str, Any] = {}
        extra: list[tuple[str, str]] = []
        file_name = None
        self.prefix = ""
        for label, text, _ in self.attributes(spec.values, spec.specification_type):
            key = name_key(label)
            if key in PREFIX_NAMES:
                self.prefix = text
            if key == profile.FILE_ATTRIBUTE:
                file_name = text
            elif key in profile.DOCUMENT_ATTRIBUTES and key not in data:
                data[key] = text
            else:
                extra.append((label, text))
        data.setdefault("document", spec.long_name or spec.identifier)
        if extra:
            lines = "\n".join(f"{label}: {text}" for label, text in extra)
            data["description"] = f"{data['description']}\n{lines}" if data.get(
                "description") else lines
            self.notes.add(f"specification '{data['document']}': attributes "
                           f"{', '.join(label for label, _ in extra)} kept in 'description'")
        doc = ImportedDocument(_file_name(file_name, data["document"]), data, source=part.name)
        entries: list[Any] = []
        for node in part.bundle.iterate_specification_hierarchy(spec):
            ref = node.spec_object
            if ref in placed:
                continue
            entry = self.entry(ref)
            if entry is None:
                self.empty += ref in self.entries
                continue
            placed.add(ref)
            location = self.location(ref)
            if entry.heading is not None:
                entries.append({"heading": entry.heading, "level": node.level})
                doc.locations.append(location)
                continue
            entries.append(entry.item)
            doc.locations.append(location)
        data["requirements"] = entries
        return doc

    def documents(self, stem: str) -> list[ImportedDocument]:
        results: list[ImportedDocument] = []
        placed: set[str] = set()
        for part in self.parts:
            content = part.bundle.core_content.req_if_content if part.bundle.core_content \
                else None
            for spec in (content.specifications if content else None) or []:
                results.append(self.specification(part, spec, placed))
        loose = [ref for ref in self.objects if ref not in placed]
        if loose:
            if not results:
                header = self.parts[0].bundle.req_if_header
                title = header.title if header is not None and header.title else stem
                results.append(ImportedDocument(_file_name(None, stem),
                                                {"document": title, "requirements": []},
                                                source=self.parts[0].name))
            else:
                self.notes.add(f"{len(loose)} SPEC-OBJECTs are in no specification; added to "
                               f"'{results[0].data['document']}'")
            for ref in loose:
                entry = self.entry(ref)
                if entry is None:
                    self.empty += ref in self.entries
                    continue
                results[0].data["requirements"].append(
                    {"heading": entry.heading, "level": 1} if entry.heading is not None
                    else entry.item)
                results[0].locations.append(self.location(ref))
        self.relations()
        if not results:
            raise SourceError(self.notes.name, "the ReqIF file holds no specification and no "
                              "requirement (SPEC-OBJECT)")
        if self.empty:
            self.notes.add(f"{self.empty} SPEC-OBJECTs have neither text nor a title (e.g. "
                           "placeholders); not imported")
        results[0].notes.extend(self.notes.finish())
        return results


def _file_name(written: str | None, title: str) -> str:
    if written:
        path = safe_member_path(written)
        if path is not None and path.parts:
            return str(path if path.suffix in (".yaml", ".yml") else
                       path.with_suffix(path.suffix + ".yaml"))
    slug = re.sub(r"[^a-z0-9]+", "-", title.lower()).strip("-")[:60] or "imported"
    return str(PurePosixPath(f"{slug}.yaml"))


def convert_reqif(parts: Sequence[ParsedReqif], name: str, field_map: FieldMap, stem: str
                  ) -> list[ImportedDocument]:
    """The documents of one ReqIF file, or of all members of a ``.reqifz`` together."""
    return _Converter(parts, name, field_map).documents(stem)
