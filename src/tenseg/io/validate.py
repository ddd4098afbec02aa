r"""Validation of a parsed ``tenseg/1`` document, vectorised with numpy: the JSON Schema's rules.

:func:`validate_document` is the first pass of :func:`tenseg.io.from_dict`.
It checks, and reports every problem at once with its path in the document:

1. the ``format`` version (:func:`check_version`);
2. non-finite numbers and non-text keys anywhere (:func:`finite_problems`):
   Python's ``json`` and YAML accept ``NaN``; tenseg does not;
3. the rules of the JSON Schema ``tenseg/schemas/tenseg-1.schema.json``
   (draft 2020-12) (:func:`schema_problems`), with the schema's messages
   reworded for people.

:func:`schema_problems` implements the schema itself rather than running a
schema library over the document: the node and member lists are checked as
flat lists with a type test per element and one numpy comparison per rule,
so a file of 10,000 members is checked in milliseconds (``jsonschema``
resolves a ``$ref`` per member and takes seconds).  Only a list that breaks
a rule is walked again element by element, to name each offending value.
The result is the schema's verdict: ``tests/test_io_schema.py`` runs
``jsonschema`` (:func:`tenseg.io.validate_with_schema`) over valid and
invalid documents and checks that both report the same problems.

The checks between keys (node indices against the number of nodes, list
lengths against the number of members, ...) are in :mod:`.document`.
"""

from __future__ import annotations

import datetime
import math
import numbers
import re
import sys
from collections.abc import Iterable, Mapping
from itertools import chain
from typing import Any

import numpy as np

from .limits import MAX_DEPTH, HugeInteger
from .problems import Problems, fail, join_path, quote, short, suggest

__all__ = [
    "AXES",
    "FLOAT_AS_TEXT_HINT",
    "FORMAT",
    "MATERIAL_PROPERTIES",
    "PROPERTIES",
    "REQUIRED",
    "ROLLER_KEYS",
    "ROLLER_MESSAGE",
    "SECTION_GROUPS",
    "SECTION_KEYS",
    "SHAPES",
    "VERSION",
    "check_version",
    "finite_problems",
    "looks_like_float",
    "schema_problems",
    "shape_of",
    "validate_document",
]

#: The format and version read and written by :mod:`tenseg.io`.
FORMAT = "tenseg/1"
VERSION = 1
#: The coordinate letters of supports.
AXES = "xyz"
#: The keys of a document, in the schema's order, and those it must have.
PROPERTIES = ("format", "name", "description", "dim", "nodes", "bars", "strings", "supports",
              "loads", "force_density", "bar_stiffness", "string_stiffness", "rest_length",
              "mass", "materials", "member_materials", "sections", "node_names", "bar_names",
              "string_names")
REQUIRED = ("format", "dim", "nodes", "bars", "strings")
MATERIAL_PROPERTIES = ("density", "youngs_modulus", "yield_strength")
#: The keys of a roller entry of ``supports``: the node and one of the three others.
ROLLER_KEYS = ("node", "normal", "line", "fixed")
#: The groups of ``sections`` and the keys of a group.
SECTION_GROUPS = ("bars", "strings")
SECTION_KEYS = ("radius", "inner_radius")
#: The message of a roller entry without exactly one of normal, line and fixed.
ROLLER_MESSAGE = ("a roller is {\"node\": i} with exactly one of 'normal' (slides on a plane), "
                  "'line' (slides along a line) or 'fixed' (fixed directions); got ")

#: Shapes named in messages when a list has the wrong number of items: (top key, depth).
SHAPES = {
    ("nodes", 2): "a point [x, y] or [x, y, z]",
    ("bars", 2): "a node index pair [i, j]",
    ("strings", 2): "a node index pair [i, j]",
    ("supports", 2): "a pair [node, 'xyz']",
    ("loads", 2): "a pair [node, [fx, fy, fz]]",
    ("loads", 3): "a force [fx, fy] or [fx, fy, fz]",
}
# The same inside a roller entry of supports: (key, depth).
_ROLLER_SHAPES = {
    ("normal", 3): "a direction [x, y] or [x, y, z]",
    ("line", 3): "a direction [x, y] or [x, y, z]",
    ("fixed", 3): "a list of 1 to 3 directions [[x, y, z], ...]",
    ("fixed", 4): "a direction [x, y] or [x, y, z]",
}
FLOAT_AS_TEXT_HINT = (" (YAML reads a number without a decimal point, such as 1e-5, as text: "
                      "write 1.0e-5)")

Parts = tuple[str | int, ...]
# A rule for one value: (type, minimum, exclusive minimum); the type is "number",
# "integer", "string" or "string|null".
Rule = tuple[str, float | None, float | None]
_NUMBER: Rule = ("number", None, None)
_INDEX: Rule = ("integer", 0, None)
_POSITIVE: Rule = ("number", None, 0)
_NON_NEGATIVE: Rule = ("number", 0, None)
_STRING: Rule = ("string", None, None)
_STRING_OR_NULL: Rule = ("string|null", None, None)
_TYPE_NAMES = {"number": "'number'", "integer": "'integer'", "string": "'string'",
               "string|null": "'string', 'null'"}
# The exact types of values that the numpy pass decides for a rule; anything else (a
# bool, a numpy scalar, text in a number list) is looked at one value at a time.
_FAST_TYPES: dict[str, frozenset[type]] = {
    "number": frozenset((int, float)), "integer": frozenset((int,)),
    "string": frozenset((str,)), "string|null": frozenset((str, type(None))),
}


# ------------------------------------------------------------ the version
def check_version(doc: Mapping[str, Any], source: str | None) -> None:
    """Raise unless ``doc["format"]`` is ``"tenseg/1"``, saying what to do."""
    fmt = doc.get("format")
    if fmt == FORMAT:
        return
    if fmt is None:
        raise fail("format", f"missing; a tenseg file starts with \"format\": \"{FORMAT}\"",
                   source)
    m = re.fullmatch(r"tenseg/([0-9]+)", fmt) if isinstance(fmt, str) else None
    shown = quote(fmt) if isinstance(fmt, str) else short(fmt)
    if m and _newer(m.group(1)):
        raise fail("format", f"format {shown} is newer than this tenseg reads ({FORMAT}); "
                             "upgrade tenseg to read this file", source)
    raise fail("format", f"{shown} is not a format this tenseg reads (expected {FORMAT!r})",
               source)


def _newer(digits: str) -> bool:
    """Whether a version number written in ``digits`` is above :data:`VERSION`.

    Compared as text: Python refuses ``int()`` of more than 4,300 digits.
    """
    digits = digits.lstrip("0") or "0"
    ours = str(VERSION)
    return (len(digits), digits) > (len(ours), ours)


# ------------------------------------ values: numbers, text, keys, depth
def _nonfinite_message(value: float) -> str:
    return (f"{value} is not a finite number (NaN and infinity are not allowed; a number "
            "beyond +-1.8e308 reads as infinity)")


def _huge_message(value: int | HugeInteger) -> str:
    digits = value.digits if isinstance(value, HugeInteger) else \
        int(abs(value).bit_length() * 0.30103) + 1
    return (f"an integer of {'about ' if isinstance(value, int) else ''}{digits} digits is "
            f"beyond the range of numbers (at most {_FLOAT_MAX:.4g} in magnitude)")


def _text_message(value: str) -> str:
    return (f"{short(value)} holds a lone surrogate (an unpaired \\ud800-\\udfff escape); text "
            "must be valid Unicode")


_FLOAT_MAX = sys.float_info.max
_SURROGATE = re.compile("[\ud800-\udfff]")


def _value_message(x: Any) -> str | None:
    """The problem of one value that is not a list or a mapping, or None."""
    kind = type(x)
    if kind is float:
        return None if math.isfinite(x) else _nonfinite_message(x)
    if kind is int:
        return _huge_message(x) if abs(x) > _FLOAT_MAX else None
    if kind is str:
        return _text_message(x) if _SURROGATE.search(x) else None
    if kind is HugeInteger:
        return _huge_message(x)
    if isinstance(x, _NOT_JSON):
        return (f"a {_NOT_JSON_NAMES.get(kind, kind.__name__)} value ({short(x)}) cannot be "
                "written back to a file: use text, numbers, true/false, null, lists and "
                "mappings")
    return None


# What YAML's tags (!!binary, !!timestamp, !!set) build and JSON cannot hold.
_NOT_JSON = (bytes, bytearray, set, frozenset, datetime.date)
_NOT_JSON_NAMES = {bytes: "binary (!!binary)", datetime.date: "date",
                   datetime.datetime: "timestamp", set: "set (!!set)"}


def _level_ok(level: list[Any]) -> list[Any] | None:
    """The values one level down if no value of ``level`` has a problem, else None.

    A few passes over the whole level instead of one Python call per value:
    the numbers are checked with one numpy conversion, the texts with one
    search of their concatenation.
    """
    types = set(map(type, level))
    if types <= {int, float}:
        try:
            ok = bool(np.isfinite(np.array(level, dtype=float)).all())
        except OverflowError:  # an integer beyond the float range
            ok = False
        return [] if ok else None
    if not types <= {int, float, str, list, dict, bool, type(None)}:
        return None  # a HugeInteger, or a value of a type this pass does not decide
    # one pass per type present; the levels of one top-level key usually have one type
    groups: dict[type, list[Any]] = ({next(iter(types)): level} if len(types) == 1 else
                                     {t: [x for x in level if type(x) is t] for t in types})
    numbers = groups.get(int, []) + groups.get(float, [])
    if numbers and _level_ok(numbers) is None:
        return None
    texts = groups.get(str, [])
    dicts = groups.get(dict, [])
    keys = list(chain.from_iterable(dicts))
    if keys and set(map(type, keys)) != {str}:
        return None
    if _SURROGATE.search("".join(texts)) or _SURROGATE.search("".join(keys)):
        return None
    below = list(chain.from_iterable(groups.get(list, [])))
    below.extend(chain.from_iterable(d.values() for d in dicts))
    return below


def _document_ok(doc: Any) -> bool:
    """True when :func:`finite_problems` would find nothing; linear, and fast on large files."""
    if isinstance(doc, dict) and set(map(type, doc)) == {str}:
        # key by key: the levels of one key mostly hold one type each
        return (_SURROGATE.search("".join(doc)) is None
                and all(_value_ok(v) for v in doc.values()))
    return _value_ok(doc, 0)


def _value_ok(value: Any, depth: int = 1) -> bool:
    """:func:`_document_ok` for the value at depth ``depth`` (1: a top-level key's)."""
    level: list[Any] | None = [value]
    while level:
        depth += 1  # the lists and mappings of this level are nested this deep
        if depth > MAX_DEPTH and any(type(x) in (list, dict) for x in level):
            return False
        level = _level_ok(level)
        if level is None:
            return False
    return True


def finite_problems(obj: Any, parts: Parts, problems: Problems, paths: set[str]) -> bool:
    """Report every value that no analysis could use, and what stops the schema's check.

    Reported, each at its path: non-finite numbers (NaN, infinity: Python's
    ``json`` and YAML accept them), integers beyond the float range (and the
    :class:`~.limits.HugeInteger` literals of the readers), text holding a
    lone surrogate (it cannot be written back as UTF-8), keys that are not
    text, and nesting deeper than :data:`~.limits.MAX_DEPTH`.  ``paths``
    receives the path of every value reported (not of keys).  Returns True
    when a key is not valid text or the nesting is too deep: the schema's
    rules cannot then be applied.  The walk is iterative and linear in the size of the document.
    """
    if _document_ok(obj):
        return False
    stop = False
    stack: list[tuple[Any, Parts]] = [(obj, parts)]
    while stack:
        value, here = stack.pop()
        if isinstance(value, list | dict) and len(here) - len(parts) >= MAX_DEPTH:
            path = join_path(here)
            problems.add(path, f"nested deeper than {MAX_DEPTH} levels of lists and mappings, "
                               "the most tenseg reads")
            return True
        if isinstance(value, list):
            items: Iterable[tuple[Any, Any]] = enumerate(value)
        elif isinstance(value, dict):
            items = value.items()
            for key in value:
                if not isinstance(key, str):
                    problems.add(join_path((*here, str(key))),
                                 f"key {key!r} is not text; keys must be strings")
                    stop = True
                elif _SURROGATE.search(key):
                    problems.add(join_path((*here, key)), "the key " + _text_message(key))
                    stop = True
        else:
            message = _value_message(value)
            if message is not None:
                path = join_path(here)
                problems.add(path, message)
                paths.add(path)
            continue
        children = [(item, (*here, k)) for k, item in items
                    if isinstance(k, str) or not isinstance(value, dict)]
        stack.extend(reversed(children))  # reversed: problems come in document order
    return stop


# ------------------------------------------------------ the schema's rules
def looks_like_float(text: str) -> bool:
    """Whether text reads as a number (YAML 1.1 reads ``1e-5`` as text)."""
    return re.fullmatch(r"[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?", text.strip()) is not None


def _type_message(value: Any, types: str) -> str:
    text = f"{value!r} is not of type {types}"
    if isinstance(value, str) and looks_like_float(value):
        text += FLOAT_AS_TEXT_HINT
    return text


def _is_number(x: Any) -> bool:
    return not isinstance(x, bool) and isinstance(x, numbers.Number)


def _is_integer(x: Any) -> bool:
    # Draft 2020-12: 1.0 is an integer, True is not.
    return not isinstance(x, bool) and (isinstance(x, int)
                                        or (isinstance(x, float) and x.is_integer()))


class _Report:
    """Problems with the path of the schema rule that found them, sorted like the schema's."""

    def __init__(self) -> None:
        self.found: list[tuple[list[tuple[bool, Any]], str, str]] = []

    def add(self, parts: Parts, message: str, at: str | None = None) -> None:
        key = [(isinstance(p, str), p) for p in parts]
        self.found.append((key, join_path(parts) if at is None else at, message))

    def sorted(self) -> list[tuple[str, str]]:
        return [(path, message) for _, path, message in sorted(self.found, key=lambda f: f[0])]


def _value_messages(x: Any, rule: Rule) -> list[str]:
    """The schema's messages for one value, in the schema's order (type, then bounds)."""
    kind, minimum, exclusive = rule
    if kind in ("string", "string|null"):
        ok = isinstance(x, str) or (kind == "string|null" and x is None)
        return [] if ok else [_type_message(x, _TYPE_NAMES[kind])]
    ok = _is_integer(x) if kind == "integer" else _is_number(x)
    out = [] if ok else [_type_message(x, _TYPE_NAMES[kind])]
    if _is_number(x):
        if minimum is not None and x < minimum:
            out.append(f"{x!r} is less than the minimum of {minimum!r}")
        if exclusive is not None and x <= exclusive:
            out.append(f"{x!r} is less than or equal to the minimum of {exclusive!r}")
    return out


def _all_pass(values: list[Any], rule: Rule) -> bool:
    """True when every value passes ``rule``, decided with one numpy comparison per bound.

    False means "look at each value": some value breaks the rule, or is of a
    type that this fast test does not decide.
    """
    kind, minimum, exclusive = rule
    if not set(map(type, values)) <= _FAST_TYPES[kind]:
        return False
    if minimum is None and exclusive is None:
        return True
    try:
        v = np.array(values, dtype=float)
    except OverflowError:
        return False
    # NaN fails both comparisons: it goes to the one-by-one pass, which decides like the schema.
    return bool((minimum is None or np.all(v >= minimum))
                and (exclusive is None or np.all(v > exclusive)))


def _values(values: list[Any], parts: Parts, rule: Rule, rep: _Report,
            positions: Iterable[int] | None = None) -> None:
    """Check a flat list of values, reporting each offending one at ``parts + (k,)``."""
    if _all_pass(values if positions is None else [values[k] for k in positions], rule):
        return
    for k in range(len(values)) if positions is None else positions:
        for message in _value_messages(values[k], rule):
            rep.add((*parts, k), message)


def _array(value: Any, parts: Parts, rule: Rule, rep: _Report) -> None:
    """``{"type": "array", "items": rule}``."""
    if not isinstance(value, list):
        rep.add(parts, _type_message(value, "'array'"))
    else:
        _values(value, parts, rule, rep)


def shape_of(parts: Parts | list[Any]) -> str | None:
    """The shape named in a message about the list at ``parts``, or None (no such list)."""
    if len(parts) >= 3 and parts[0] == "supports" and isinstance(parts[2], str):
        return _ROLLER_SHAPES.get((parts[2], len(parts)))
    return SHAPES.get((str(parts[0]), len(parts))) if parts else None


def _shape(row: list[Any], parts: Parts, rep: _Report) -> None:
    rep.add(parts, f"expected {shape_of(parts)}; got {short(row)}")


def _rows(value: Any, key: str, rep: _Report, *, lo: int, hi: int, rule: Rule,
          tuple_items: bool) -> None:
    """Lists of ``lo`` to ``hi`` values under ``rule``: nodes (``tuple_items`` False: every
    item is checked) or index pairs (``prefixItems`` and ``"items": false``)."""
    parts: Parts = (key,)
    if not isinstance(value, list):
        rep.add(parts, _type_message(value, "'array'"))
        return
    if set(map(type, value)) <= {list}:
        lens = np.fromiter(map(len, value), dtype=np.intp, count=len(value))
        if not lens.size or (lens.min() >= lo and lens.max() <= hi):
            if _all_pass(list(chain.from_iterable(value)), rule):
                return
    for i, row in enumerate(value):
        if not isinstance(row, list):
            rep.add((*parts, i), _type_message(row, "'array'"))
            continue
        if not lo <= len(row) <= hi:
            _shape(row, (*parts, i), rep)
        _values(row, (*parts, i), rule, rep,
                range(min(len(row), hi)) if tuple_items else None)


def _pair_rows(value: Any, key: str, rep: _Report, second: Any, mapping: Any = None) -> None:
    """Supports and loads: lists of pairs ``[node, second]`` (or, with ``mapping``, objects
    checked by it: the schema's ``if object then ... else pair``)."""
    parts: Parts = (key,)
    if not isinstance(value, list):
        rep.add(parts, _type_message(value, "'array'"))
        return
    if _pairs_pass(value, second):
        return
    for i, row in enumerate(value):
        here = (*parts, i)
        if mapping is not None and isinstance(row, dict):
            mapping(row, here, rep)
            continue
        if not isinstance(row, list):
            rep.add(here, _type_message(row, "'array'"))
            continue
        if len(row) != 2:
            _shape(row, here, rep)
        if row:
            for message in _value_messages(row[0], _INDEX):
                rep.add((*here, 0), message)
        if len(row) > 1:
            second(row[1], (*here, 1), rep)


def _pairs_pass(rows: list[Any], second: Any) -> bool:
    """True when every row is a valid pair ``[node, letters]`` or ``[node, force]``, decided
    a column at a time; False means "look at each row"."""
    if not set(map(type, rows)) <= {list} or not set(map(len, rows)) <= {2}:
        return False
    if not rows or not _all_pass([r[0] for r in rows], _INDEX):
        return not rows
    seconds = [r[1] for r in rows]
    if second is _letters:
        return set(map(type, seconds)) <= {str} and all(map(_LETTERS.fullmatch, seconds))
    if not set(map(type, seconds)) <= {list}:
        return False
    lens = np.fromiter(map(len, seconds), dtype=np.intp, count=len(seconds))
    return bool(lens.min() >= 2 and lens.max() <= 3
                and _all_pass(list(chain.from_iterable(seconds)), _NUMBER))


_LETTERS = re.compile("[xyz]+")


def _letters(value: Any, parts: Parts, rep: _Report) -> None:
    if not isinstance(value, str):
        rep.add(parts, _type_message(value, "'string'"))
    elif not re.search("^[xyz]+$", value):
        rep.add(parts, f"{value!r} must be made of the letters 'x', 'y', 'z' that name "
                       "the fixed coordinates")


def _point(value: Any, parts: Parts, rep: _Report) -> None:
    """``#/$defs/point``: 2 or 3 numbers (a force, a direction)."""
    if not isinstance(value, list):
        rep.add(parts, _type_message(value, "'array'"))
        return
    if not 2 <= len(value) <= 3:
        _shape(value, parts, rep)
    _values(value, parts, _NUMBER, rep)


def _number_or_list(value: Any, parts: Parts, rep: _Report, rule: Rule = _POSITIVE) -> None:
    """One number, or a list of them, under ``rule`` (positive: a stiffness, a radius)."""
    if isinstance(value, list):
        _values(value, parts, rule, rep)
    elif _is_number(value):
        for message in _value_messages(value, rule):
            rep.add(parts, message)
    else:
        rep.add(parts, _type_message(value, "'number', 'array'"))


def _object(value: Mapping[Any, Any], parts: Parts, rep: _Report, props: tuple[str, ...],
            required: tuple[str, ...], extensions: bool) -> list[Any]:
    """Required and unknown keys of an object; returns its known keys."""
    for key in required:
        if key not in value:
            rep.add(parts, "missing (a required key)", join_path((*parts, key)))
    known = []
    for key in value:
        if key in props:
            known.append(key)
        elif not (extensions and isinstance(key, str) and key.startswith("x-")):
            ext = " (keys of your own must start with 'x-')" if extensions else ""
            rep.add(parts, f"unknown key{suggest(str(key), props)}{ext}",
                    join_path((*parts, str(key))))
    return known


def _materials(value: Any, parts: Parts, rep: _Report) -> None:
    if not isinstance(value, dict):
        rep.add(parts, _type_message(value, "'object'"))
        return
    for name, props in value.items():
        here = (*parts, str(name))
        if not isinstance(props, dict):
            rep.add(here, _type_message(props, "'object'"))
            continue
        for key in _object(props, here, rep, MATERIAL_PROPERTIES, MATERIAL_PROPERTIES, False):
            for message in _value_messages(props[key], _POSITIVE):
                rep.add((*here, key), message)


def _roller(value: dict[Any, Any], parts: Parts, rep: _Report) -> None:
    """``#/$defs/roller``: ``{"node": i}`` and one of normal, line (a direction each) or
    fixed (1 to 3 directions)."""
    for key in _object(value, parts, rep, ROLLER_KEYS, ("node",), False):
        here = (*parts, key)
        if key == "node":
            _scalar(value[key], here, rep, _INDEX)
        elif key != "fixed":
            _point(value[key], here, rep)
        elif not isinstance(value[key], list):
            rep.add(here, _type_message(value[key], "'array'"))
        else:
            if not 1 <= len(value[key]) <= 3:
                _shape(value[key], here, rep)
            for j, row in enumerate(value[key]):
                _point(row, (*here, j), rep)
    if len(value) != 2:  # minProperties, maxProperties
        rep.add(parts, ROLLER_MESSAGE + short(value))


def _sections(value: Any, parts: Parts, rep: _Report) -> None:
    """``{"bars": group, "strings": group}``, a group ``{"radius": r, "inner_radius": ri}``."""
    if not isinstance(value, dict):
        rep.add(parts, _type_message(value, "'object'"))
        return
    for group in _object(value, parts, rep, SECTION_GROUPS, (), False):
        here = (*parts, group)
        radii = value[group]
        if not isinstance(radii, dict):
            rep.add(here, _type_message(radii, "'object'"))
            continue
        for key in _object(radii, here, rep, SECTION_KEYS, ("radius",), False):
            _number_or_list(radii[key], (*here, key), rep,
                            _POSITIVE if key == "radius" else _NON_NEGATIVE)


def _scalar(value: Any, parts: Parts, rep: _Report, rule: Rule) -> None:
    for message in _value_messages(value, rule):
        rep.add(parts, message)


def _dim(value: Any, parts: Parts, rep: _Report) -> None:
    _scalar(value, parts, rep, ("integer", None, None))
    if isinstance(value, bool) or not _is_number(value) or value not in (2, 3):
        rep.add(parts, f"{value!r} is not one of [2, 3]")


def _check_key(key: str, value: Any, rep: _Report) -> None:
    parts: Parts = (key,)
    if key == "format":
        if value != FORMAT:
            rep.add(parts, f"{FORMAT!r} was expected")
    elif key in ("name", "description"):
        _scalar(value, parts, rep, _STRING)
    elif key == "dim":
        _dim(value, parts, rep)
    elif key == "nodes":
        if isinstance(value, list) and not value:
            rep.add(parts, "[] should be non-empty")
        _rows(value, key, rep, lo=2, hi=3, rule=_NUMBER, tuple_items=False)
    elif key in ("bars", "strings"):
        _rows(value, key, rep, lo=2, hi=2, rule=_INDEX, tuple_items=True)
    elif key == "supports":
        _pair_rows(value, key, rep, _letters, _roller)
    elif key == "loads":
        _pair_rows(value, key, rep, _point)
    elif key == "force_density":
        _array(value, parts, _NUMBER, rep)
    elif key in ("bar_stiffness", "string_stiffness"):
        _number_or_list(value, parts, rep)
    elif key == "rest_length":
        _array(value, parts, _POSITIVE, rep)
    elif key == "mass":
        _array(value, parts, _NON_NEGATIVE, rep)
    elif key == "materials":
        _materials(value, parts, rep)
    elif key == "member_materials":
        _array(value, parts, _STRING_OR_NULL, rep)
    elif key == "sections":
        _sections(value, parts, rep)
    else:  # node_names, bar_names, string_names
        _array(value, parts, _STRING, rep)


def schema_problems(doc: Any) -> list[tuple[str, str]]:
    """The ``(path, message)`` problems of a document under the ``tenseg/1`` JSON Schema.

    The same verdict, paths and messages as :func:`tenseg.io.validate_with_schema`
    (which runs ``jsonschema``), in milliseconds for large files; ``[]`` when
    the document follows the schema.  Numbers are not checked for being
    finite (the schema allows NaN): :func:`validate_document` does that.
    """
    rep = _Report()
    if not isinstance(doc, dict):
        rep.add((), _type_message(doc, "'object'"))
        return rep.sorted()
    for key in _object(doc, (), rep, PROPERTIES, REQUIRED, True):
        _check_key(key, doc[key], rep)
    return rep.sorted()


def validate_document(doc: Any, source: str | None) -> None:
    """Version, non-finite numbers and non-text keys, then the schema's rules.

    Raises
    ------
    FileFormatError
        Listing every problem with its path in the document.
    """
    if not isinstance(doc, dict):
        raise fail("", f"expected a mapping with keys format, dim, nodes, bars, strings; "
                       f"got {type(doc).__name__}", source)
    check_version(doc, source)
    problems = Problems()
    nonfinite: set[str] = set()
    # The schema's key patterns need text keys (YAML allows others).
    if not finite_problems(doc, (), problems, nonfinite):
        for path, message in schema_problems(doc):
            if path not in nonfinite:  # reported above, in plainer words
                problems.add(path, message)
    problems.raise_if_any(source)
