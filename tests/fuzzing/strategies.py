"""Hypothesis strategies for structure files: documents following the schema, random JSON.

:func:`schema_documents` draws documents key by key after the schema
(``src/tenseg/schemas/tenseg-1.schema.json``, ``docs/file-format.md``): mostly values of
the right type and shape, so that they reach the checks between keys and the
:class:`~tenseg.Structure` checks, and now and then a value of the wrong type, a number at
the edges of the float range or a key the format does not know.  :func:`json_documents`
draws arbitrary JSON values, as the whole document or under one key of a valid one.
Both give a :class:`~fuzzing.mutations.Payload` (the text in JSON or YAML).
"""

from __future__ import annotations

import copy
from typing import Any

from hypothesis import strategies as st

from .mutations import (
    BAD_NAMES,
    EXTREME_FLOATS,
    EXTREME_RAW,
    Payload,
    Raw,
    _encode,
    to_text,
)
from .seeds import seeds

_SCHEMA_KEYS = ["supports", "loads", "force_density", "bar_stiffness", "string_stiffness",
                "rest_length", "mass", "materials", "member_materials", "sections",
                "node_names", "bar_names", "string_names", "name", "description", "x-extra"]

_raw = st.sampled_from(EXTREME_RAW)


def numbers(*, low: float = -10.0, high: float = 10.0) -> st.SearchStrategy[Any]:
    """Mostly finite numbers in [low, high]; sometimes zero, extremes or raw literals."""
    moderate = st.floats(low, high, allow_nan=False, allow_infinity=False)
    return st.one_of(*[moderate] * 30, st.integers(int(low), int(high)), st.just(0.0),
                     st.sampled_from(EXTREME_FLOATS), _raw)


json_scalars = st.one_of(st.none(), st.booleans(), st.integers(-2**70, 2**70),
                         st.floats(allow_nan=True, allow_infinity=True),
                         st.text(max_size=8), st.sampled_from(BAD_NAMES), _raw)
json_values = st.recursive(
    json_scalars,
    lambda children: st.one_of(st.lists(children, max_size=5),
                               st.dictionaries(st.text(max_size=6), children, max_size=5)),
    max_leaves=30,
)


def _wrong(value: st.SearchStrategy[Any]) -> st.SearchStrategy[Any]:
    """The value, or one time in twenty anything at all."""
    return st.integers(0, 19).flatmap(lambda k: json_values if k == 19 else value)


def _sometimes(k: int, usual: Any, other: st.SearchStrategy[Any]) -> st.SearchStrategy[Any]:
    """``usual``, or one time in ``k`` a value of ``other``."""
    return st.integers(0, k - 1).flatmap(lambda r: other if r == k - 1 else st.just(usual))


@st.composite
def _members(draw: st.DrawFn, n: int) -> list[list[Any]]:
    """Distinct index pairs of distinct nodes, now and then a bad one."""
    pairs = [[i, j] for i in range(n) for j in range(i + 1, n)]
    chosen: list[list[Any]] = []
    if pairs:
        chosen = draw(st.lists(st.sampled_from(pairs), unique_by=tuple,
                               max_size=min(12, len(pairs))))
        chosen = [p[::-1] if draw(st.booleans()) else p for p in chosen]
    if draw(st.integers(0, 9)) == 9:
        bad = st.one_of(st.integers(-2, n + 1), st.sampled_from([1.0, 0.5, "0", None, 2**64]))
        chosen.append(draw(st.lists(bad, min_size=1, max_size=3)))
    return chosen


@st.composite
def _document(draw: st.DrawFn) -> dict[str, Any]:
    dim = draw(_sometimes(10, draw(st.sampled_from([2, 3])),
                          st.sampled_from([2.0, 4, "3", 1, True, None])))
    d = dim if type(dim) is int and dim in (2, 3) else 3
    n = draw(st.integers(1, 8))
    coord = st.one_of(*[st.floats(-5, 5, allow_nan=False)] * 48, st.integers(-5, 5),
                      st.sampled_from(EXTREME_FLOATS), _raw)
    ncoord = draw(_sometimes(10, d, st.sampled_from([d - 1, d + 1, 0])))
    nodes = draw(_wrong(st.lists(st.lists(coord, min_size=ncoord, max_size=ncoord),
                                 min_size=n, max_size=n)))
    bars = draw(_wrong(_members(n)))
    strings = draw(_wrong(_members(n)))
    if isinstance(bars, list) and isinstance(strings, list):
        strings = [p for p in strings if not isinstance(p, list)
                   or (p not in bars and p[::-1] not in bars)]
    doc: dict[str, Any] = {"format": draw(_wrong(st.just("tenseg/1"))), "dim": dim,
                           "nodes": nodes, "bars": bars, "strings": strings}
    mb = len(bars) if isinstance(bars, list) else 0
    ms = len(strings) if isinstance(strings, list) else 0
    m = mb + ms
    for key in draw(st.lists(st.sampled_from(_SCHEMA_KEYS), unique=True, max_size=6)):
        count = draw(_sometimes(10, m, st.sampled_from([max(m - 1, 0), m + 1])))
        doc[key] = draw(_wrong(_optional(key, d, n, mb, ms, count)))
    if draw(st.integers(0, 19)) == 19:  # a key the format does not know
        doc[draw(st.sampled_from(["Nodes", "bar", "x", "", "nodes "]))] = draw(json_values)
    if draw(st.integers(0, 29)) == 29:
        del doc[draw(st.sampled_from(["format", "dim", "nodes", "bars", "strings"]))]
    return doc


def _optional(key: str, d: int, n: int, mb: int, ms: int, m: int) -> st.SearchStrategy[Any]:
    node = st.one_of(*[st.integers(0, n - 1)] * 9, st.integers(-1, n))
    positive = numbers(low=0.0, high=1e3)
    names = st.one_of(st.text(max_size=5), st.sampled_from(BAD_NAMES))
    if key == "supports":
        letters = st.sampled_from(["x", "y", "z", "xy", "xyz", "yz", "xz", "", "w", "xx"])
        direction = st.lists(numbers(), min_size=d, max_size=d)
        roller = st.fixed_dictionaries(
            {"node": node},
            optional={"normal": direction, "line": direction,
                      "fixed": st.lists(direction, min_size=1, max_size=d + 1)})
        return st.lists(st.one_of(st.tuples(node, letters).map(list), roller), max_size=4)
    if key == "loads":
        force = st.lists(numbers(low=-1e3, high=1e3), min_size=d, max_size=d)
        return st.lists(st.tuples(node, force).map(list), max_size=n + 1)
    if key in ("force_density", "rest_length", "mass"):
        return st.lists(numbers(low=-1e3 if key == "force_density" else 0.0, high=1e3),
                        min_size=m, max_size=m)
    if key in ("bar_stiffness", "string_stiffness"):
        k = mb if key == "bar_stiffness" else ms
        return positive | st.lists(positive, min_size=k, max_size=k)
    if key == "materials":
        props = st.fixed_dictionaries({"density": positive, "youngs_modulus": positive,
                                       "yield_strength": positive},
                                      optional={"color": json_values})
        return st.dictionaries(st.sampled_from(["steel", "nylon", "", "\ud800"]), props,
                               max_size=2)
    if key == "member_materials":
        return st.lists(st.sampled_from(["steel", "nylon", None, "wood"]), min_size=m,
                        max_size=m)
    if key == "sections":
        group = st.fixed_dictionaries({"radius": positive | st.lists(positive, max_size=m)},
                                      optional={"inner_radius": positive})
        return st.fixed_dictionaries({}, optional={"bars": group, "strings": group})
    if key in ("node_names", "bar_names", "string_names"):
        k = {"node_names": n, "bar_names": mb, "string_names": ms}[key]
        return st.lists(names, min_size=k, max_size=k)
    if key in ("name", "description"):
        return names
    return json_values  # x-extra


@st.composite
def schema_documents(draw: st.DrawFn) -> Payload:
    """A document drawn after the schema, as JSON or YAML text."""
    doc = draw(_document())
    fmt = draw(st.sampled_from(["json", "yaml"]))
    return Payload(_encode(to_text(doc, fmt)), fmt, "schema document")


@st.composite
def json_documents(draw: st.DrawFn) -> Payload:
    """A random JSON value: the whole document, or one key of a valid document."""
    value = draw(json_values)
    fmt = draw(st.sampled_from(["json", "yaml"]))
    if draw(st.booleans()):
        seed = draw(st.sampled_from(seeds()))
        doc = copy.deepcopy(seed.doc)
        key = draw(st.sampled_from([*sorted(doc), "x-value"]))
        doc[key] = value
        return Payload(_encode(to_text(doc, fmt)), fmt, f"{seed.name}: random {key}")
    if isinstance(value, Raw):
        value = [value]
    return Payload(_encode(to_text(value, fmt)), fmt, "random JSON value")


#: name -> (strategy, weight in a run)
STRATEGIES: dict[str, tuple[st.SearchStrategy[Payload], float]] = {
    "hyp-schema": (schema_documents(), 3.0),
    "hyp-json": (json_documents(), 1.0),
}
