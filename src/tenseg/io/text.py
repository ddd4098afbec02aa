"""The text of structure files: JSON and YAML parsed to documents and written from them.

JSON is parsed by :mod:`json`, rejecting duplicate keys, and written with one
top-level key per line and one node, member or load per line.  YAML is read
with PyYAML's safe loader (the C version when available), extended only to
reject duplicate keys, and written with every float in ``repr`` precision so
that the numbers read back bit for bit.  Parse errors are
:class:`~tenseg.FileFormatError` with the line and column.

Parsing is bounded (:mod:`.limits`): JSON text nested deeper than
:data:`~.limits.MAX_DEPTH` is refused by a linear scan before it is parsed;
a YAML document is composed first and, when it has anchors, its graph is
checked for depth, recursive aliases and alias expansion before any Python
object is built (without anchors the graph is a tree, bounded by libyaml's
1000 levels, and validation bounds its depth);
integer literals of more than :data:`~.limits.MAX_INT_DIGITS` digits become
:class:`~.limits.HugeInteger` markers that validation reports at their path;
a mapping key that is a list or a mapping (YAML's ``? [a, b]``) is refused.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from typing import Any

import yaml

from .limits import (
    MAX_DEPTH,
    MAX_INT_DIGITS,
    MAX_YAML_NODES,
    YAML_ALIAS_FACTOR,
    HugeInteger,
    json_depth,
    longest_digit_run,
    yaml_expanded_size,
)
from .problems import fail

__all__ = ["decode", "json_text", "parse_text", "yaml_text"]


def json_text(doc: Mapping[str, Any]) -> str:
    """JSON with one top-level key per line and one node/member/load per line."""
    def dump(v: Any) -> str:
        return json.dumps(v, allow_nan=False, ensure_ascii=False)

    lines = []
    for key, value in doc.items():
        if isinstance(value, list) and value and all(isinstance(r, list | dict) for r in value):
            text = "[\n    " + ",\n    ".join(dump(r) for r in value) + "\n  ]"
        elif isinstance(value, dict) and value:
            text = "{\n    " + ",\n    ".join(f"{dump(str(k))}: {dump(v)}"
                                             for k, v in value.items()) + "\n  }"
        else:
            text = dump(value)
        lines.append(f"  {dump(key)}: {text}")
    return "{\n" + ",\n".join(lines) + "\n}\n"


_YAML_LOADER_BASE: Any = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
_YAML_DUMPER_BASE: Any = getattr(yaml, "CSafeDumper", yaml.SafeDumper)


class _YamlLoader(_YAML_LOADER_BASE):  # type: ignore[misc]
    """PyYAML's safe loader (C version when available) that rejects duplicate keys."""

    def construct_mapping(self, node: Any, deep: bool = False) -> dict[Any, Any]:
        if not isinstance(node, yaml.MappingNode):  # !!set [..] or !!map on a scalar
            raise yaml.constructor.ConstructorError(
                None, None, f"expected a mapping; got a {node.id}", node.start_mark)
        seen = set()
        for key_node, _ in node.value:
            if not isinstance(key_node, yaml.ScalarNode):
                raise yaml.constructor.ConstructorError(
                    None, None, "a key is a list or a mapping; keys must be text",
                    key_node.start_mark)
            key = self.construct_object(key_node, deep=True)
            if isinstance(key, str) and key in seen:
                raise yaml.constructor.ConstructorError(
                    None, None, f"duplicate key {key!r}", key_node.start_mark)
            seen.add(key)
        mapping: dict[Any, Any] = super().construct_mapping(node, deep=deep)
        return mapping

    def construct_yaml_int(self, node: Any) -> Any:
        # Python refuses to convert more than 4,300 decimal digits, and far fewer are beyond
        # the float range: keep the literal for validation to report at its path.  Only the
        # decimal part before a sexagesimal ':' can be long (the others are 0..59); hex,
        # octal (YAML 1.1: a leading 0) and binary literals convert without a digit limit.
        text = str(node.value)
        if len(text) > MAX_INT_DIGITS:
            body = text.replace("_", "").lstrip("+-")
            decimal = not body.startswith("0") or body == "0"
            first = body.partition(":")[0]
            if decimal and len(first) > MAX_INT_DIGITS:
                return HugeInteger(("-" if text.lstrip().startswith("-") else "") + first)
        return super().construct_yaml_int(node)


_YamlLoader.add_constructor("tag:yaml.org,2002:int", _YamlLoader.construct_yaml_int)


class _FlowList(list[Any]):
    """A list written on one line in YAML (a node, a member, a load)."""


class _YamlDumper(_YAML_DUMPER_BASE):  # type: ignore[misc]
    def ignore_aliases(self, data: Any) -> bool:
        return True  # never write &id anchors: files are for people too


_YamlDumper.add_representer(
    _FlowList, lambda d, v: d.represent_sequence("tag:yaml.org,2002:seq", v, flow_style=True))


def yaml_text(doc: Mapping[str, Any]) -> str:
    """YAML with one node/member/load per line, floats in ``repr`` precision."""
    # PyYAML writes floats with repr (shortest exact form) and adds ".0" before an
    # exponent, so that they read back as the same floats.
    out = {}
    for key, value in doc.items():
        if isinstance(value, list) and any(isinstance(r, list) for r in value):
            value = [_FlowList(r) if isinstance(r, list) else r for r in value]
        elif isinstance(value, list):
            value = _FlowList(value)
        out[key] = value
    text: str = yaml.dump(out, Dumper=_YamlDumper, sort_keys=False, allow_unicode=True,
                          width=100, default_flow_style=False)
    return text


def _json_int(text: str) -> int | HugeInteger:
    return HugeInteger(text) if len(text) > MAX_INT_DIGITS + 1 else int(text)


def _too_deep(source: str | None) -> Exception:
    return fail("", f"nested deeper than {MAX_DEPTH} levels of lists and mappings, the most "
                    "tenseg reads", source)


def _parse_json(text: str, source: str | None) -> Any:
    if json_depth(text) > MAX_DEPTH:
        raise _too_deep(source)

    def pairs(items: list[tuple[str, Any]]) -> dict[str, Any]:
        out: dict[str, Any] = {}
        for k, v in items:
            if k in out:
                raise fail("", f"not valid: duplicate key {k!r}", source)
            out[k] = v
        return out
    # The per-integer hook costs time: only a text with a long run of digits needs it.
    parse_int = _json_int if longest_digit_run(text) > MAX_INT_DIGITS else None
    try:
        return json.loads(text, object_pairs_hook=pairs, parse_int=parse_int)
    except json.JSONDecodeError as exc:
        # some of the json module's messages end in "at" ("Unterminated string starting at",
        # "Invalid control character at"): one "at" before the position
        what = exc.msg.removesuffix(" at")
        raise fail("", f"not valid JSON: {what} at line {exc.lineno}, "
                       f"column {exc.colno}", source) from None


def _parse_yaml(text: str, source: str | None) -> Any:
    loader = _YamlLoader(text)  # a SafeLoader subclass: safe
    try:
        root = loader.get_single_node()
        if root is None:
            return None
        # Without an anchor there is no alias: the graph is a tree as deep as libyaml's
        # parser allows (1000 levels; PyYAML builds it without recursion), and validation
        # then bounds the depth.  Only a text with anchors needs the walk.
        nodes, expanded, depth, cyclic = (yaml_expanded_size(root) if "&" in text
                                          else (0, 0, 0, False))
        if cyclic:
            raise fail("", "not valid YAML: an alias refers to a list or mapping that contains "
                           "it (a recursive alias)", source)
        if depth > MAX_DEPTH:
            raise _too_deep(source)
        allowed = max(YAML_ALIAS_FACTOR * nodes, MAX_YAML_NODES)
        if expanded > allowed:
            raise fail("", f"not valid YAML: its aliases expand {nodes} values to "
                           f"{expanded:.3g}; tenseg expands at most {allowed} (10 times the "
                           f"values written, or {MAX_YAML_NODES})", source)
        try:
            return loader.construct_document(root)
        except (AttributeError, LookupError, TypeError, ValueError, OverflowError):
            # PyYAML's constructors of explicit tags (!!timestamp, !!bool, !!binary, ...)
            # fail with whatever their parsing of a value of the wrong kind meets first.
            raise fail("", "not valid YAML: a value cannot be read as the type its tag "
                           "(!!...) names; drop the tag or correct the value", source) from None
    except yaml.reader.ReaderError as exc:  # no mark: a position in the text
        line = text.count("\n", 0, exc.position) + 1
        column = exc.position - (text.rfind("\n", 0, exc.position) + 1) + 1
        what = (f"unacceptable character #x{exc.character:04x}" if isinstance(exc.character, int)
                else "unacceptable character")
        raise fail("", f"not valid YAML: {what}: {exc.reason} at line {line}, column {column}",
                   source) from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise fail("", f"not valid YAML: {problem}{where}", source) from None
    except RecursionError:  # PyYAML's pure-Python composer, on text nested very deeply
        raise _too_deep(source) from None
    finally:
        loader.dispose()


def parse_text(text: str, fmt: str, source: str | None) -> Any:
    """Parse JSON (``fmt`` "json" or "matlab-json") or YAML (anything else), within the
    limits of :mod:`.limits`."""
    if fmt in ("json", "matlab-json"):
        return _parse_json(text, source)
    return _parse_yaml(text, source)


def decode(data: bytes, source: str | None) -> str:
    """UTF-8 text (a byte-order mark is dropped), or a FileFormatError."""
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError:
        raise fail("", "not UTF-8 text; a MATLAB file needs the .mat extension or "
                       "format='matlab'", source) from None
