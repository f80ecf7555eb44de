"""Safe YAML reading that keeps where every value came from.

Built on libyaml's event parser (``yaml.CSafeLoader``) and an iterative composer of our
own, so that:

* nothing but plain data is ever built: any tag other than the YAML core schema's
  (``!!python/object``, ``!custom``, ``!!binary``, ...) is refused, never executed;
* duplicate keys are an error instead of "last one wins";
* aliases cannot expand into a "billion laughs": the expanded size is budgeted;
* deep nesting cannot overflow a stack (the composer is iterative and depth-capped);
* every mapping key and sequence item gets a 1-based ``Position`` for diagnostics.
"""

from __future__ import annotations

import bisect
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from reqtool.load.diagnostics import Position, SourceError
from reqtool.load.text_positions import ScalarSpan, value_positions

PathKey = tuple[str | int, ...]

MAX_FILE_BYTES = 16 * 1024 * 1024
MAX_DEPTH = 64

_CORE = "tag:yaml.org,2002:"
_STR, _INT, _FLOAT, _BOOL, _NULL, _TIMESTAMP = (
    _CORE + name for name in ("str", "int", "float", "bool", "null", "timestamp")
)
_MAP, _SEQ, _MERGE = _CORE + "map", _CORE + "seq", _CORE + "merge"
_SCALAR_TAGS = {_STR, _INT, _FLOAT, _BOOL, _NULL, _TIMESTAMP}

_RESOLVER = yaml.resolver.Resolver()
_CONSTRUCTOR = yaml.constructor.SafeConstructor()

try:
    _Loader: Any = yaml.CSafeLoader
except AttributeError:  # PyYAML built without libyaml: same events, slower
    _Loader = yaml.SafeLoader


@dataclass(slots=True)
class LoadedYaml:
    """Plain data from one YAML file, with the position of every key and item."""

    file: str
    data: Any
    positions: dict[PathKey, Position] = field(default_factory=dict)
    text: str = ""  # the source text, for positions inside string values
    scalars: dict[PathKey, ScalarSpan] = field(default_factory=dict)
    _line_starts: list[int] | None = None
    _offsets: dict[PathKey, list[int] | None] = field(default_factory=dict)

    def position(self, path: PathKey) -> Position | None:
        """The position recorded for ``path``, or for its closest recorded ancestor."""
        while path:
            found = self.positions.get(path)
            if found is not None:
                return found
            path = path[:-1]
        return self.positions.get(())

    def text_position(self, path: PathKey, offset: int) -> Position | None:
        """The line and column of character ``offset`` of the string value at ``path``
        (the start of the value when the offset cannot be mapped, e.g. in a value that
        another tool built in memory)."""
        span = self.scalars.get(path)
        value = self._value(path)
        if span is None or not isinstance(value, str):
            return self.position(path)
        if path in self._offsets:
            where = self._offsets[path]
        else:
            where = self._offsets[path] = value_positions(self.text, span, value)
        if where is None or not where:
            return self.index_position(span.start)
        return self.index_position(where[min(max(offset, 0), len(where) - 1)])

    def index_position(self, index: int) -> Position:
        """The 1-based line and column of a character index of the source text."""
        if self._line_starts is None:
            starts = [0]
            find = self.text.find
            at = find("\n")
            while at >= 0:
                starts.append(at + 1)
                at = find("\n", at + 1)
            self._line_starts = starts
        line = bisect.bisect_right(self._line_starts, index) - 1
        return Position(line + 1, index - self._line_starts[line] + 1)

    def _value(self, path: PathKey) -> Any:
        value = self.data
        for part in path:
            try:
                value = value[part]
            except (KeyError, IndexError, TypeError):
                return None
        return value


def _pos(mark: Any) -> Position:
    return Position(mark.line + 1, mark.column + 1)


class _Frame:
    __slots__ = ("anchor", "container", "count", "key", "key_pos", "path")

    def __init__(self, container: dict[str, Any] | list[Any], path: PathKey, anchor: Any) -> None:
        self.container = container
        self.path = path
        self.anchor = anchor
        self.key: str | None = None
        self.key_pos: Position | None = None
        self.count = 1


def read_yaml(path: Path | str, *, display: str | None = None,
              max_bytes: int = MAX_FILE_BYTES) -> LoadedYaml:
    """Read one YAML file; raise ``SourceError`` with a precise position on any defect."""
    name = display if display is not None else str(path)
    try:
        size = os.stat(path).st_size
        if size > max_bytes:
            raise SourceError(
                name,
                f"file is {size / 2**20:.1f} MiB, over the {max_bytes / 2**20:g} MiB limit for a "
                "requirement document; split it into several documents",
            )
        with open(path, "rb") as handle:
            raw = handle.read(max_bytes + 1)
    except OSError as exc:
        raise SourceError(name, f"cannot read file: {exc.strerror or exc}") from None
    return parse_yaml(decode_text(raw, name), name)


def decode_text(raw: bytes, name: str) -> str:
    """Decode UTF-8 (with or without BOM); a binary file gets a positioned error."""
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        before = raw[: exc.start]
        line = before.count(b"\n") + 1
        column = exc.start - (before.rfind(b"\n") + 1) + 1
        raise SourceError(
            name,
            f"not UTF-8 text (byte 0x{raw[exc.start]:02x}); save the file as UTF-8",
            Position(line, column),
        ) from None


def parse_yaml(text: str, name: str, *, max_depth: int = MAX_DEPTH) -> LoadedYaml:
    """Compose YAML ``text`` into plain data and positions, refusing anything unsafe."""
    result = LoadedYaml(name, None, text=text)
    try:
        _compose(yaml.parse(text, Loader=_Loader), result, len(text) + 1000, max_depth)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        problem = exc.problem or exc.context or "invalid YAML"
        hint = ""
        if mark is not None and _char_at(text, mark.line, mark.column) == "\t":
            hint = " (a tab); indent with spaces, not tabs"
        context = exc.context_mark
        if context is not None and mark is not None and exc.context and \
                (context.line, context.column) != (mark.line, mark.column):
            hint += (f" ({exc.context} at line {context.line + 1}, column "
                     f"{context.column + 1}: close or fix it there)")
        raise SourceError(name, f"invalid YAML: {problem}{hint}",
                          _pos(mark) if mark is not None else None) from None
    except yaml.YAMLError as exc:
        raise SourceError(name, f"invalid YAML: {exc}") from None
    return result


def _char_at(text: str, line: int, column: int) -> str:
    lines = text.split("\n", line + 1)
    if line < len(lines) and column < len(lines[line]):
        return lines[line][column]
    return ""


def _tag_error(name: str, tag: str, mark: Any) -> SourceError:
    shown = tag.replace(_CORE, "!!")
    return SourceError(
        name,
        f"YAML tag '{shown}' is not allowed: requirement documents hold plain data only; "
        "remove the tag",
        _pos(mark),
    )


def _scalar(event: Any, name: str) -> Any:
    tag = event.tag
    if tag is None or tag == "!":
        tag = _RESOLVER.resolve(yaml.ScalarNode, event.value, event.implicit)  # type: ignore[no-untyped-call]
    if tag not in _SCALAR_TAGS:
        if tag == _MERGE:
            raise SourceError(name, "merge keys (<<) are not supported; write the fields out",
                              _pos(event.start_mark))
        raise _tag_error(name, tag, event.start_mark)
    if tag in (_STR, _TIMESTAMP):
        return event.value
    node = yaml.ScalarNode(tag, event.value)
    if tag == _INT:
        return _CONSTRUCTOR.construct_yaml_int(node)
    if tag == _FLOAT:
        return _CONSTRUCTOR.construct_yaml_float(node)
    if tag == _BOOL:
        return _CONSTRUCTOR.construct_yaml_bool(node)
    return None


def _compose(events: Any, out: LoadedYaml, budget: int, max_depth: int) -> None:
    name = out.file
    positions = out.positions
    scalars = out.scalars
    stack: list[_Frame] = []
    anchors: dict[str, tuple[Any, int]] = {}
    open_anchors: set[str] = set()
    total = 0
    documents = 0
    root_set = False

    def attach(value: Any, mark: Any, count: int) -> PathKey:
        """Put ``value`` in the current container; return its path."""
        nonlocal root_set
        if not stack:
            out.data = value
            root_set = True
            positions[()] = _pos(mark)
            return ()
        frame = stack[-1]
        frame.count += count
        container = frame.container
        if isinstance(container, list):
            path = (*frame.path, len(container))
            container.append(value)
            positions[path] = _pos(mark)
            return path
        assert frame.key is not None and frame.key_pos is not None
        path = (*frame.path, frame.key)
        container[frame.key] = value
        positions[path] = frame.key_pos
        frame.key = None
        return path

    def expecting_key() -> bool:
        return bool(stack) and isinstance(stack[-1].container, dict) and stack[-1].key is None

    for event in events:
        kind = type(event)
        if kind is yaml.ScalarEvent:
            total += 1
            value = _scalar(event, name)
            if expecting_key():
                if not isinstance(value, str):
                    raise SourceError(
                        name,
                        f"mapping key {event.value!r} is not a string; quote it: "
                        f"'{event.value}':",
                        _pos(event.start_mark),
                    )
                frame = stack[-1]
                if value in frame.container:
                    first = positions.get((*frame.path, value))
                    where = f" (first at line {first.line})" if first else ""
                    raise SourceError(name, f"duplicate key '{value}'{where}; keep one",
                                      _pos(event.start_mark))
                frame.key = value
                frame.key_pos = _pos(event.start_mark)
                continue
            at = attach(value, event.start_mark, 1)
            if isinstance(value, str) and stack:
                scalars[at] = ScalarSpan(event.start_mark.index, event.end_mark.index,
                                         event.style or "")
            if event.anchor is not None:
                anchors[event.anchor] = (value, 1)
        elif kind is yaml.MappingStartEvent or kind is yaml.SequenceStartEvent:
            is_map = kind is yaml.MappingStartEvent
            tag = event.tag
            if tag not in (None, "!", _MAP if is_map else _SEQ):
                raise _tag_error(name, tag, event.start_mark)
            if expecting_key():
                raise SourceError(name, "mapping keys must be plain strings, not "
                                  + ("mappings" if is_map else "lists"), _pos(event.start_mark))
            if len(stack) >= max_depth:
                raise SourceError(name, f"nesting deeper than {max_depth} levels",
                                  _pos(event.start_mark))
            total += 1
            container: dict[str, Any] | list[Any] = {} if is_map else []
            path = attach(container, event.start_mark, 0)
            stack.append(_Frame(container, path, event.anchor))
            if event.anchor is not None:
                open_anchors.add(event.anchor)
        elif kind is yaml.MappingEndEvent or kind is yaml.SequenceEndEvent:
            done = stack.pop()
            if stack:
                stack[-1].count += done.count
            if done.anchor is not None:
                open_anchors.discard(done.anchor)
                anchors[done.anchor] = (done.container, done.count)
        elif kind is yaml.AliasEvent:
            if event.anchor in open_anchors:
                raise SourceError(name, f"alias *{event.anchor} refers to itself",
                                  _pos(event.start_mark))
            if event.anchor not in anchors:
                raise SourceError(name, f"alias *{event.anchor} has no anchor &{event.anchor}",
                                  _pos(event.start_mark))
            if expecting_key():
                raise SourceError(name, "aliases cannot be mapping keys", _pos(event.start_mark))
            value, count = anchors[event.anchor]
            total += count
            if total > budget:
                raise SourceError(
                    name,
                    f"aliases expand to over {budget} values, more than the file could hold "
                    "(an alias bomb?); write the values out",
                    _pos(event.start_mark),
                )
            attach(value, event.start_mark, count)
        elif kind is yaml.DocumentStartEvent:
            documents += 1
            if documents > 1:
                raise SourceError(name, "more than one YAML document ('---') in the file; "
                                  "put each document in its own file", _pos(event.start_mark))
    if not root_set:
        out.data = None
