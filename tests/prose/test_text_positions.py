"""A finding about a word of a text value is located at that word in the YAML file.

The scanner of ``reqtool.load.text_positions`` is checked against PyYAML's own emitter:
random texts are written in every scalar style (plain, quoted, literal, folded, at several
widths, so that lines fold), read back by the loader, and the position of every word must
point at that word in the file.
"""

from __future__ import annotations

import yaml
from hypothesis import given, settings
from hypothesis import strategies as st

from reqtool.load.text_positions import ScalarSpan, value_positions
from reqtool.load.yaml_reader import parse_yaml

WORDS = ["shall", "adequate", "±5°", "15 °/s", "it's", 'say "so"', "a:b", "#x", "é", "tab\t",
         "back\\slash", "  ", "x" * 25, "TBD"]


@st.composite
def texts(draw: st.DrawFn) -> str:
    parts = draw(st.lists(st.sampled_from(WORDS), min_size=1, max_size=14))
    seps = draw(st.lists(st.sampled_from([" ", "\n", " \n ", "\n\n", "  "]),
                         min_size=len(parts), max_size=len(parts)))
    return "".join(p + s for p, s in zip(parts, seps, strict=True)).strip()


def _lines(text: str) -> list[str]:
    return text.split("\n")


@settings(max_examples=300, deadline=None)
@given(text=texts(), style=st.sampled_from([None, "'", '"', "|", ">"]),
       width=st.sampled_from([20, 40, 80]), unicode=st.booleans())
def test_every_word_of_a_text_is_located_in_the_file(text: str, style: str | None, width: int,
                                                     unicode: bool) -> None:
    source = yaml.dump({"requirements": [{"id": "T-1", "text": text}]}, default_style=style,
                       width=width, allow_unicode=unicode, sort_keys=False)
    loaded = parse_yaml(source, "t.yaml")
    value = loaded.data["requirements"][0]["text"]
    if value != text:  # PyYAML cannot write this text in this style
        return
    lines = _lines(source)
    for word in ("shall", "adequate", "TBD", "xxxxx"):
        at = value.find(word)
        if at < 0:
            continue
        position = loaded.text_position(("requirements", 0, "text"), at)
        assert position is not None
        found = lines[position.line - 1][position.column - 1:]
        assert found.startswith(word), (source, word, position)


def test_words_in_block_and_folded_scalars_are_at_their_line() -> None:
    source = (
        "requirements:\n"
        "  - id: T-1\n"
        "    text: |\n"
        "      The actuator shall\n"
        "        respond fast, if possible.\n"
        "  - id: T-2\n"
        "    text: >-\n"
        "      The slew rate\n\n"
        "      shall be adequate.\n"
        "  - id: T-3\n"
        "    text: \"The rate \\\"shall\\\"\n"
        "      be TBD\"\n")
    loaded = parse_yaml(source, "t.yaml")
    reqs = loaded.data["requirements"]
    assert reqs[1]["text"] == "The slew rate\nshall be adequate."

    def at(index: int, word: str) -> tuple[int, int]:
        position = loaded.text_position(("requirements", index, "text"),
                                        reqs[index]["text"].index(word))
        assert position is not None
        return position.line, position.column

    assert at(0, "fast") == (5, 17)
    assert at(0, "possible") == (5, 26)
    assert at(1, "adequate") == (10, 16)
    assert at(2, "TBD") == (13, 10)
    assert at(2, '"shall') == (12, 21), "an escape maps to its backslash"


def test_a_scalar_the_scanner_cannot_model_falls_back_to_the_value() -> None:
    source = "text: abc\n"
    assert value_positions(source, ScalarSpan(6, 9, ""), "abd") is None
    loaded = parse_yaml(source, "t.yaml")
    assert loaded.text_position(("text",), 2) is not None
