"""A ReqIF file of the structure of the ERTMS/ETCS subset-026 exports, at any size.

The public conversions of UNISIG subset-026 to ReqIF (github.com/morido/subset026reqif,
written by its ``subset026-writer``) have the structure reqtool must survive: one
``Requirement Type`` with ``requirementID`` (``3.5.3.7``, ``3.5.3.7[2]``, ``3.5.3.7.a``,
``...[t]1.[r][2].[c][1]``, ``2.6.7.2.4.*[3]``), an enumeration attribute named ``kind``
whose values (``ordinary``, ``Heading``, ``Note``, ``Table``, ``Placeholder``...) are not
reqtool kinds, ``RichText`` XHTML with styled spans, ``PlainText``, ``implementerEnhanced``,
``Legal Obligation``, booleans, ``CrossRefLink`` relations, and a SPEC-HIERARCHY up to 9
deep. The 18 MB chapter of 3,767 objects named in issue 11 is not in the stored copy of
that repository (its large files are absent), so the benchmark generates a file of the same
structure and about the same size per object (chapter 2 of baseline 3.3.0: 299 objects,
1.4 MB, 4.7 kB per object); this module is that generator. The text is synthetic.
"""

from __future__ import annotations

import random
from html import escape

STAMP = "2015-12-10T23:47:41.118+01:00"
KINDS = ("ORDINARY", "TABLE", "FIGURE", "NOTE", "EXAMPLE", "JUSTIFICATION", "HEADING",
         "PLACEHOLDER", "DEFINITION")
OBLIGATIONS = ("MANDATORY", "OPTIONAL", "NA", "UNKNOWN")
SENTENCES = (
    "The on-board equipment shall supervise the permitted speed and the target distance",
    "When the train passes a balise group, the on-board shall report its position",
    "The RBC shall send a movement authority extending to the next danger point",
    "If the driver does not acknowledge within 5 s, the service brake shall be applied",
    "The supervised distance shall be computed with a confidence interval",
    "In Staff Responsible mode the ceiling speed is a national value",
    "The emergency brake command shall be revoked only at standstill",
    "Linking information shall be used to detect missed balise groups",
)


def _value(kind: str, ref: str, body: str) -> str:
    tag = f"ATTRIBUTE-DEFINITION-{kind}-REF"
    return (f"            <ATTRIBUTE-VALUE-{kind}{body}\n              <DEFINITION>\n"
            f"                <{tag}>{ref}</{tag}>\n              </DEFINITION>\n"
            f"            </ATTRIBUTE-VALUE-{kind}>\n")


def _xhtml(ref: str, markup: str) -> str:
    return _value("XHTML", ref, f">\n              <THE-VALUE>\n{markup}\n"
                  "              </THE-VALUE>")


def _string(ref: str, text: str) -> str:
    return _value("STRING", ref, f' THE-VALUE="{escape(text)}">')


def _spec_object(rng: random.Random, number: int, rid: str, kind: str) -> str:
    ident = "_" + rid.replace("[", "_BrLeft_").replace("]", "_BrRight_").replace("*", "_Ast_")
    if kind == "PLACEHOLDER":
        text = ""
    elif kind == "HEADING":
        text = f"{rng.choice(SENTENCES).split(',')[0][:48]}"
    else:
        text = ". ".join(rng.choice(SENTENCES) for _ in range(rng.randint(2, 6))) + "."
    rich = ("                <xhtml:div>\n                  <xhtml:p style=\"display:block;\">"
            f"<xhtml:span style=\"font-family:Arial; font-size:10pt;\">{escape(text)}"
            "</xhtml:span></xhtml:p>\n                </xhtml:div>")
    enum = (f">\n              <VALUES>\n                <ENUM-VALUE-REF>_enumVal_Kind_{kind}"
            "</ENUM-VALUE-REF>\n              </VALUES>")
    obligation = (f">\n              <VALUES>\n                <ENUM-VALUE-REF>_enumVal_"
                  f"LegalObligation_{rng.choice(OBLIGATIONS)}</ENUM-VALUE-REF>\n"
                  "              </VALUES>")
    values = "".join((
        _string("_stype_requirement_requirementID", rid),
        _value("ENUMERATION", "_stype_requirement_kind", enum),
        _xhtml("_stype_requirement_RichText", rich),
        _value("INTEGER", "_stype_requirement_WordTraceId", f' THE-VALUE="{number * 7}">'),
        _xhtml("_stype_requirement_implementerEnhanced",
               f"                <xhtml:div>{escape(text)}</xhtml:div>"),
        _value("BOOLEAN", "_stype_requirement_implement", ' THE-VALUE="true">'),
        _string("_stype_requirement_PlainText", text),
        _value("BOOLEAN", "_stype_requirement_atomic", ' THE-VALUE="false">'),
        _value("ENUMERATION", "_stype_requirement_Legal-Obligation", obligation),
        _string("_stype_requirement_ListNumberText", rid.rsplit(".", 1)[-1]),
    ))
    return (f'        <SPEC-OBJECT IDENTIFIER="{ident}" LAST-CHANGE="{STAMP}">\n'
            f"          <VALUES>\n{values}          </VALUES>\n          <TYPE>\n"
            "            <SPEC-OBJECT-TYPE-REF>_stype_requirement</SPEC-OBJECT-TYPE-REF>\n"
            "          </TYPE>\n        </SPEC-OBJECT>\n")


def _tree(rng: random.Random, total: int) -> list[tuple[str, str, int]]:
    """(requirementID, kind, depth) in document order, ``total`` of them."""
    out: list[tuple[str, str, int]] = [("3", "HEADING", 1)]
    section = 0
    while len(out) < total:
        section += 1
        out.append((f"3.{section}", "HEADING", 2))
        for sub in range(1, rng.randint(2, 6)):
            out.append((f"3.{section}.{sub}", "HEADING", 3))
            for item in range(1, rng.randint(3, 9)):
                base = f"3.{section}.{sub}.{item}"
                out.append((base, "ORDINARY", 4))
                if rng.random() < 0.3:
                    out.append((f"{base}[2]", "PLACEHOLDER", 5))
                if rng.random() < 0.2:
                    out.append((f"{base}.*[{rng.randint(1, 7)}]", "NOTE", 5))
                for letter in "abcd"[:rng.randint(0, 4)]:
                    out.append((f"{base}.{letter}", "ORDINARY", 5))
                    for deeper in range(1, rng.randint(1, 3)):
                        out.append((f"{base}.{letter}.{deeper}", "ORDINARY", 6))
                if rng.random() < 0.15:
                    table = f"{base}[2].[t]1"
                    out.append((table, "TABLE", 5))
                    for row in range(1, 3):
                        cell = f"{table}.[r][{row}].[c][1]"
                        out.append((f"{table}.[r][{row}]", "ORDINARY", 6))
                        out.append((cell, "ORDINARY", 7))
                        out.append((f"{cell}.[1]", "ORDINARY", 8))
                        out.append((f"{cell}.[1].a", "ORDINARY", 9))
    return out[:total]


HEADER = f"""<?xml version="1.0" encoding="UTF-8"?>
<REQ-IF xmlns="http://www.omg.org/spec/ReqIF/20110401/reqif.xsd" \
xmlns:xhtml="http://www.w3.org/1999/xhtml">
  <THE-HEADER>
    <REQ-IF-HEADER IDENTIFIER="_Subset026-_reqif">
      <CREATION-TIME>{STAMP}</CREATION-TIME>
      <REQ-IF-TOOL-ID>subset026-writer</REQ-IF-TOOL-ID>
      <REQ-IF-VERSION>1.0</REQ-IF-VERSION>
      <SOURCE-TOOL-ID>subset026-writer</SOURCE-TOOL-ID>
      <TITLE>Subset026</TITLE>
    </REQ-IF-HEADER>
  </THE-HEADER>
  <CORE-CONTENT>
    <REQ-IF-CONTENT>
      <DATATYPES>
        <DATATYPE-DEFINITION-INTEGER IDENTIFIER="_dtype_Integer" LAST-CHANGE="{STAMP}" \
LONG-NAME="T_Integer" MAX="2147483647" MIN="0"/>
"""


def _enum(identifier: str, name: str, values: tuple[str, ...], labels: tuple[str, ...]) -> str:
    specified = "".join(
        f'            <ENUM-VALUE IDENTIFIER="_enumVal_{identifier}_{v}" LAST-CHANGE="{STAMP}"'
        f' LONG-NAME="{label}">\n              <PROPERTIES>\n                <EMBEDDED-VALUE '
        f'KEY="{k}" OTHER-CONTENT="{label}"/>\n              </PROPERTIES>\n'
        "            </ENUM-VALUE>\n"
        for k, (v, label) in enumerate(zip(values, labels, strict=True), start=1))
    return (f'        <DATATYPE-DEFINITION-ENUMERATION IDENTIFIER="_dtype_{identifier}" '
            f'LAST-CHANGE="{STAMP}" LONG-NAME="{name}">\n          <SPECIFIED-VALUES>\n'
            f"{specified}          </SPECIFIED-VALUES>\n"
            "        </DATATYPE-DEFINITION-ENUMERATION>\n")


def _definition(kind: str, name: str, datatype: str) -> str:
    return (f'            <ATTRIBUTE-DEFINITION-{kind} IDENTIFIER="_stype_requirement_'
            f'{name.replace(" ", "-")}" LAST-CHANGE="{STAMP}" LONG-NAME="{name}">\n'
            f"              <TYPE>\n                <DATATYPE-DEFINITION-{kind}-REF>"
            f"_dtype_{datatype}</DATATYPE-DEFINITION-{kind}-REF>\n              </TYPE>\n"
            f"            </ATTRIBUTE-DEFINITION-{kind}>\n")


def _types() -> str:
    definitions = "".join(_definition(kind, name, datatype) for kind, name, datatype in (
        ("STRING", "requirementID", "String"), ("ENUMERATION", "kind", "Kind"),
        ("XHTML", "RichText", "XHTML"), ("INTEGER", "WordTraceId", "Integer"),
        ("XHTML", "implementerEnhanced", "XHTML"), ("BOOLEAN", "implement", "Boolean"),
        ("STRING", "PlainText", "String"), ("BOOLEAN", "atomic", "Boolean"),
        ("ENUMERATION", "Legal Obligation", "LegalObligation"),
        ("STRING", "ListNumberText", "String")))
    return (
        _enum("Kind", "T_Kind", KINDS, ("ordinary", "Table", "Figure", "Note", "Example",
                                         "Justification", "Heading", "Placeholder",
                                         "Definition"))
        + _enum("LegalObligation", "T_LegalObligation", OBLIGATIONS,
                ("mandatory", "optional", "not applicable", "unknown"))
        + f'        <DATATYPE-DEFINITION-XHTML IDENTIFIER="_dtype_XHTML" LAST-CHANGE="{STAMP}"'
          ' LONG-NAME="T_XHTML"/>\n'
        + f'        <DATATYPE-DEFINITION-STRING IDENTIFIER="_dtype_String" LAST-CHANGE="{STAMP}"'
          ' LONG-NAME="T_String" MAX-LENGTH="32000"/>\n'
        + f'        <DATATYPE-DEFINITION-BOOLEAN IDENTIFIER="_dtype_Boolean" '
          f'LAST-CHANGE="{STAMP}" LONG-NAME="T_Boolean"/>\n      </DATATYPES>\n'
        + "      <SPEC-TYPES>\n"
        + f'        <SPEC-OBJECT-TYPE IDENTIFIER="_stype_requirement" LAST-CHANGE="{STAMP}" '
          f'LONG-NAME="Requirement Type">\n          <SPEC-ATTRIBUTES>\n{definitions}'
          "          </SPEC-ATTRIBUTES>\n        </SPEC-OBJECT-TYPE>\n"
        + f'        <SPECIFICATION-TYPE IDENTIFIER="_stype_specification" LAST-CHANGE="{STAMP}"'
          ' LONG-NAME="Specification Type"/>\n'
        + f'        <SPEC-RELATION-TYPE IDENTIFIER="_stype_relation_crossref" '
          f'LAST-CHANGE="{STAMP}" LONG-NAME="CrossRefLink"/>\n      </SPEC-TYPES>\n')


def build(total: int = 3767, seed: int = 26) -> str:
    """The ReqIF text: ``total`` SPEC-OBJECTs, their hierarchy and some cross references."""
    rng = random.Random(seed)
    tree = _tree(rng, total)
    objects = "".join(_spec_object(rng, n, rid, kind) for n, (rid, kind, _) in enumerate(tree))
    idents = ["_" + rid.replace("[", "_BrLeft_").replace("]", "_BrRight_").replace("*", "_Ast_")
              for rid, _, _ in tree]
    relations = "".join(
        f'        <SPEC-RELATION IDENTIFIER="_rel_{n}" LAST-CHANGE="{STAMP}">\n'
        f"          <TARGET>\n            <SPEC-OBJECT-REF>{rng.choice(idents)}"
        "</SPEC-OBJECT-REF>\n          </TARGET>\n          <SOURCE>\n"
        f"            <SPEC-OBJECT-REF>{rng.choice(idents)}</SPEC-OBJECT-REF>\n"
        "          </SOURCE>\n          <TYPE>\n            <SPEC-RELATION-TYPE-REF>"
        "_stype_relation_crossref</SPEC-RELATION-TYPE-REF>\n          </TYPE>\n"
        "        </SPEC-RELATION>\n" for n in range(total // 20))
    hierarchy: list[str] = []
    depth = 0
    for n, (_, _, level) in enumerate(tree):
        while depth >= level:
            hierarchy.append("  " * depth + "</CHILDREN></SPEC-HIERARCHY>\n")
            depth -= 1
        hierarchy.append("  " * level + f'<SPEC-HIERARCHY IDENTIFIER="_h_{n}" '
                         f'LAST-CHANGE="{STAMP}"><OBJECT><SPEC-OBJECT-REF>{idents[n]}'
                         "</SPEC-OBJECT-REF></OBJECT><CHILDREN>\n")
        depth = level
    while depth > 0:
        hierarchy.append("  " * depth + "</CHILDREN></SPEC-HIERARCHY>\n")
        depth -= 1
    return (HEADER + _types() + f"      <SPEC-OBJECTS>\n{objects}      </SPEC-OBJECTS>\n"
            f"      <SPEC-RELATIONS>\n{relations}      </SPEC-RELATIONS>\n"
            "      <SPECIFICATIONS>\n"
            f'        <SPECIFICATION IDENTIFIER="_spec" LAST-CHANGE="{STAMP}" '
            'LONG-NAME="Specification Document">\n          <TYPE>\n'
            "            <SPECIFICATION-TYPE-REF>_stype_specification</SPECIFICATION-TYPE-REF>\n"
            f"          </TYPE>\n          <CHILDREN>\n{''.join(hierarchy)}"
            "          </CHILDREN>\n        </SPECIFICATION>\n      </SPECIFICATIONS>\n"
            "    </REQ-IF-CONTENT>\n  </CORE-CONTENT>\n</REQ-IF>\n")
