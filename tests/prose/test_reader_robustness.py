"""Any text can be read: the prose reader never raises, and what it reports is where it says."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from reqtool.load.prose import read_prose

TOKENS = ["The", "slew rate", "bandwidth", "vector angle", "duty cycle", "shall", "be",
          "at least", "not less than", "up to", "between", "and", "to", "±", "-", "−", "+",
          "5", "0.1", "1e999", "1,000", "0,5", "10.", ".5", "°", "°/s", "deg/s", "Hz", "rad/s",
          "s", "ms", "%", "dB", "arcmin", "°C", "after ignition", "T+", "(", ")", ",", ";", ".",
          "\n", "  ", "gain margin", "phase margin", "minimum", "or more", "TBD", "é", "^2"]


@settings(max_examples=400, deadline=None)
@given(st.lists(st.sampled_from(TOKENS), max_size=30), st.sampled_from(["", " "]))
def test_reading_never_fails_and_spans_are_the_text(tokens: list[str], sep: str) -> None:
    text = sep.join(tokens)
    reading = read_prose(text)
    for parameter in reading.parameters:
        assert parameter.quote == text[parameter.start:parameter.end]
        for value in parameter.values:
            assert parameter.start <= value.start <= value.end <= parameter.end
            if value.quantity is not None:
                assert value.quantity.value == value.quantity.value  # not NaN
    for bare in reading.bare_numbers:
        assert text[bare.start:bare.end].strip()


@settings(max_examples=200, deadline=None)
@given(st.text(max_size=200))
def test_arbitrary_unicode_is_read_without_error(text: str) -> None:
    read_prose(text)
