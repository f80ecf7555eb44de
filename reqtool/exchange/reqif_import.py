"""ReqIF -> reqtool documents: SPECIFICATIONs become documents, SPEC-OBJECTs requirements.

Parsing uses the ``reqif`` library, but only on text that ``xml_screening`` has passed (no
DTD, so no entity can be expanded or fetched). Attribute names map to fields through
``field_mapping``; a value that has no field is kept as a tag ``'<name>: <value>'`` and
reported in the notes, never dropped.
"""

from __future__ import annotations

import importlib
import re
from dataclasses import dataclass, field
from pathlib import PurePosixPath
from typing import Any

from reqif.models.reqif_spec_relation_type import (  # type: ignore[import-untyped]
    ReqIFSpecRelationType,
)
from reqif.models.reqif_types import SpecObjectAttributeType  # type: ignore[import-untyped]
from reqif.parser import ReqIFParser  # type: ignore[import-untyped]
from reqif.reqif_bundle import ReqIFBundle  # type: ignore[import-untyped]

from reqtool.exchange import reqif_profile as profile
from reqtool.exchange.field_mapping import FieldMap, convert_value, name_key
from reqtool.exchange.reqifz_archive import safe_member_path
from reqtool.exchange.xml_screening import screen_xml
from reqtool.load.diagnostics import SourceError

# lxml ships no type information; the few calls made here are checked by the tests.
etree: Any = importlib.import_module("lxml.etree")

_DERIVATION_WORDS = ("deriv", "parent", "refine", "trace", "decompos")
_BLOCKS = {"p", "div", "li", "tr", "h1", "h2", "h3", "h4", "h5", "h6", "table", "ul", "ol"}


@dataclass(slots=True)
class ImportedDocument:
    """One document converted from another tool, before it is written as YAML."""

    file_name: str
    data: dict[str, Any]
    notes: list[str] = field(default_factory=list)


def parse_reqif(raw: bytes, name: str) -> ReqIFBundle:
    """Screen and parse one ReqIF document; ``SourceError`` if it is unsafe or not ReqIF."""
    text = screen_xml(raw, name)
    try:
        bundle = ReqIFParser.parse_from_string(text)
    except Exception as exc:  # the library raises many types on malformed ReqIF
        describe = getattr(exc, "get_description", None)
        detail = (describe() if callable(describe) else str(exc)) or type(exc).__name__
        raise SourceError(name, f"not a valid ReqIF document: {detail}") from None
    return bundle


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
    return "\n".join(line.strip() for line in lines).strip()


class _Converter:
    def __init__(self, bundle: ReqIFBundle, name: str, field_map: FieldMap) -> None:
        self.bundle = bundle
        self.name = name
        self.field_map = field_map
        content = bundle.core_content.req_if_content if bundle.core_content else None
        self.content = content
        self.types = bundle.lookup.spec_types_lookup
        self.data_types = bundle.lookup.data_types_lookup
        self.objects = bundle.lookup.spec_objects_lookup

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
                   ) -> list[tuple[str, Any, Any]]:
        definitions = self.definitions(type_ref)
        out = []
        for attribute in values or []:
            definition = definitions.get(attribute.definition_ref)
            label = (definition.long_name if definition is not None and definition.long_name
                     else attribute.definition_ref)
            out.append((str(label), self.value_text(attribute, definition), attribute))
        return out

    def requirement(self, spec_object: Any, notes: list[str]) -> dict[str, Any]:
        item: dict[str, Any] = {}
        extra: list[tuple[str, str]] = []
        for label, text, attribute in self.attributes(spec_object.attributes,
                                                      spec_object.spec_object_type):
            target, unit = self.field_map.field_for(label)
            is_ours = attribute.definition_ref.startswith("reqtool-attribute-")
            if target is None or target in item:
                extra.append((label, text))
                continue
            if text == "" and not is_ours:
                continue
            item[target] = convert_value(target, text, unit)
        if "id" not in item:
            item = {"id": spec_object.identifier, **item}
            notes.append(f"{self.name}: SPEC-OBJECT {spec_object.identifier} has no id "
                         "attribute (ReqIF.ForeignID); its ReqIF IDENTIFIER is the id")
        if spec_object.long_name and spec_object.long_name != item["id"]:
            if "title" not in item:
                item["title"] = spec_object.long_name
            else:
                extra.append(("LONG-NAME", spec_object.long_name))
        if spec_object.description:
            extra.append(("DESC", spec_object.description))
        self.keep(item, extra, notes)
        return item

    def keep(self, item: dict[str, Any], extra: list[tuple[str, str]], notes: list[str]) -> None:
        for label, text in extra:
            tag = f"{label}: {text}"
            tags = item.get("tags")
            item["tags"] = [*tags, tag] if isinstance(tags, list) else [tag]
            notes.append(f"{self.name}: {item.get('id')}: attribute '{label}' has no reqtool "
                         f"field; kept as the tag '{tag[:60]}'")

    def relations(self, ids: dict[str, str], items: dict[str, dict[str, Any]],
                  notes: list[str]) -> None:
        relations = self.content.spec_relations if self.content else None
        stated = {ref for ref, item in items.items() if "derived_from" in item}
        for relation in relations or []:
            source, target = items.get(relation.source), ids.get(relation.target,
                                                                   relation.target)
            if source is None:
                continue
            spec_type = self.types.get(relation.relation_type_ref)
            label = (spec_type.long_name if isinstance(spec_type, ReqIFSpecRelationType)
                     and spec_type.long_name else relation.relation_type_ref)
            derived = relation.relation_type_ref == profile.DERIVED_FROM_TYPE or any(
                word in name_key(str(label)) for word in _DERIVATION_WORDS)
            if derived:
                if relation.source not in stated:
                    source.setdefault("derived_from", []).append(target)
            else:
                self.keep(source, [(f"relation {label}", target)], notes)

    def documents(self, stem: str) -> list[ImportedDocument]:
        specifications = (self.content.specifications if self.content else None) or []
        header = self.bundle.req_if_header
        results: list[ImportedDocument] = []
        items: dict[str, dict[str, Any]] = {}
        ids: dict[str, str] = {}
        placed: set[str] = set()
        notes: list[str] = []

        def item_for(ref: str) -> dict[str, Any] | None:
            if ref not in items:
                spec_object = self.objects.get(ref)
                if spec_object is None:
                    notes.append(f"{self.name}: the hierarchy names SPEC-OBJECT {ref}, which "
                                 "the file does not hold")
                    return None
                items[ref] = self.requirement(spec_object, notes)
                ids[ref] = str(items[ref]["id"])
            return items[ref]

        for spec in specifications:
            data: dict[str, Any] = {}
            extra: list[tuple[str, str]] = []
            file_name = None
            for label, text, _ in self.attributes(spec.values, spec.specification_type):
                key = name_key(label)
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
                notes.append(f"{self.name}: specification '{data['document']}': attributes "
                             f"{', '.join(label for label, _ in extra)} kept in 'description'")
            requirements = []
            for node in self.bundle.iterate_specification_hierarchy(spec):
                if node.spec_object in placed:
                    continue
                item = item_for(node.spec_object)
                if item is not None:
                    placed.add(node.spec_object)
                    requirements.append(item)
            data["requirements"] = requirements
            results.append(ImportedDocument(_file_name(file_name, data["document"]), data))
        loose = [ref for ref in self.objects if ref not in placed]
        if loose:
            if not results:
                title = header.title if header is not None and header.title else stem
                results.append(ImportedDocument(_file_name(None, stem),
                                                {"document": title, "requirements": []}))
            else:
                notes.append(f"{self.name}: {len(loose)} SPEC-OBJECTs are in no specification; "
                             f"added to '{results[0].data['document']}'")
            for ref in loose:
                item = item_for(ref)
                if item is not None:
                    results[0].data["requirements"].append(item)
        self.relations(ids, items, notes)
        if not results:
            raise SourceError(self.name, "the ReqIF file holds no specification and no "
                              "requirement (SPEC-OBJECT)")
        results[0].notes.extend(notes)
        return results


def _file_name(written: str | None, title: str) -> str:
    if written:
        path = safe_member_path(written)
        if path is not None and path.parts:
            return str(path if path.suffix in (".yaml", ".yml") else
                       path.with_suffix(path.suffix + ".yaml"))
    slug = re.sub(r"[^a-z0-9]+", "-", title.lower()).strip("-")[:60] or "imported"
    return str(PurePosixPath(f"{slug}.yaml"))


def convert_reqif(bundle: ReqIFBundle, name: str, field_map: FieldMap, stem: str
                  ) -> list[ImportedDocument]:
    """The documents of a parsed ReqIF bundle."""
    return _Converter(bundle, name, field_map).documents(stem)
