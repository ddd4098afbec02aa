"""Mutation-based generators of malformed structure files.

Each generator takes a :class:`random.Random` and returns a :class:`Payload`: the bytes of
a file and the format the file claims (``"json"``, ``"yaml"``, ``"matlab-json"`` or
``"mat"``), with a short note of what was done.  A case is reproducible from its
generator name, index and run seed alone (:func:`make_payload`).

The mutations start from the valid documents of :mod:`.seeds` and cover: byte flips,
insertions and deletions; truncations; splices of two files; tree mutations (type swaps,
deleted and duplicated keys and list items, unknown keys, numbers replaced by extremes:
``1e308``, ``-0.0``, ``1e-320``, 5000-digit integers, ``2**1100``, ``NaN``, ``Infinity``;
``dim`` 2.0/4/"3"; node indices out of range, negative, fractional; duplicate and
self-joining members; names with control characters and lone surrogates); whole fields
scaled to the edges of the float range (coordinates near 1e154, stiffness 1e308);
deep nesting; YAML specifics (anchors and aliases, alias bombs, recursive aliases,
non-scalar keys, tags such as ``!!python/object``, YAML 1.1 scalars, several documents,
huge scalars); text encodings (BOMs, UTF-16, invalid UTF-8, NUL bytes); and MATLAB
``.mat`` files written by ``scipy.io.savemat`` and then mutated, truncated or rebuilt
from mutated workspace variables.
"""

from __future__ import annotations

import copy
import io
import json
import random
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from .seeds import Seed, mat_seeds, seeds


@dataclass(frozen=True)
class Payload:
    """The bytes of one input file, the format it claims and a note of how it was made."""

    data: bytes
    fmt: str  # "json", "yaml", "matlab-json", "mat"; for commands also "npz", "none"
    note: str
    #: a command line (:mod:`.surfaces`): ``"{in}"`` stands for the input file (``data``),
    #: ``"{out}"`` for the output file; empty for a structure file read by ``analyze``
    argv: tuple[str, ...] = ()
    out: str = ""  # the output file's name ("" when the command writes none)
    check: str = ""  # how an output written on exit 0 is read back (see oracle.OUTPUT_CHECKS)
    previous: bool = False  # an earlier complete file stands at the output path


class Raw:
    """A literal written as is into the text (numbers a serialiser cannot write)."""

    def __init__(self, json_text: str, yaml_text: str | None = None) -> None:
        self.json_text = json_text
        self.yaml_text = json_text if yaml_text is None else yaml_text


# ------------------------------------------------------------------ values

HUGE_INT = "9" * 5000  # beyond Python's 4,300-digit int/str limit
INT_2_1100 = str(2**1100)  # an int beyond the float range (written without str(int) limits)
EXTREME_RAW = [
    Raw("1e308"), Raw("-1e308"), Raw("1.7976931348623157e308"), Raw("1e309", ".inf"),
    Raw("-0.0"), Raw("1e-320"), Raw("5e-324"), Raw("1e-300"), Raw(HUGE_INT),
    Raw("-" + HUGE_INT), Raw(INT_2_1100), Raw("-" + INT_2_1100), Raw("NaN", ".nan"),
    Raw("Infinity", ".inf"), Raw("-Infinity", "-.inf"), Raw("1e154"), Raw("-1e154"),
    Raw("1e155"), Raw("1e-154"), Raw("9007199254740993"), Raw("18446744073709551617"),
    Raw("1" + "0" * 400), Raw("0." + "0" * 400 + "1"), Raw("1e100"), Raw("1e-100"),
]
EXTREME_FLOATS = [1e308, -1e308, 1e154, 1e155, -1e154, 1e200, 1e-320, 5e-324, 1e-300,
                  1e-160, -0.0, 0.0, 1e100, 1e-100, 2.0**1023, 2.0**-1074]
BAD_DIMS: list[Any] = [2.0, 3.0, 4, "3", "2", 3.5, True, False, 1, 0, -3, None, [3],
                       {"d": 3}, Raw(HUGE_INT), Raw("NaN", ".nan"), Raw("3e0"), Raw("1e308"),
                       2**63, 2**64 + 3]
#: mutated strings: every string field of a document (``format`` included) may get one
BAD_STRINGS: list[str] = [
    "tenseg/" + "9" * 4301, "tenseg/" + "1" * 5000, "tenseg/1.0", "tenseg/-1", "tenseg/+1",
    "tenseg/1e3", "tenseg/\u0661", "tenseg/\uff11", "tenseg/ 1", "tenseg/1 ", "tenseg/0",
    "tenseg/1_0", "tenseg/0x1", "tenseg/\ud800", "tenseg\u202e/1", "tenseg/1\n", "TENSEG/1",
    "tenseg/", "tenseg", "", " ", "\x00", "\ud800", "\udcff", "名前", "é" * 50,
    "x" * 100000, "1e308", "NaN", "-0", "\u2028", "\x1b[31m",
]
BAD_FORMATS: list[Any] = ["tenseg/2", "tenseg/1.0", "TENSEG/1", "tenseg/", "", 1, None,
                          ["tenseg/1"], "tenseg/1\x00", "tenseg/01", "tenseg/99999999999999",
                          "tenseg/" + "9" * 4301, "tenseg/-1", "tenseg/\u0661", "\ud800"]
BAD_INDICES: list[Any] = [-1, -2, 10**6, 2**31, 2**63, 2**64, 1.5, 0.0, 1.0, -0.0, "0", None,
                          True, Raw(HUGE_INT), Raw("1e308"), Raw("NaN", ".nan"), [0], {}]
BAD_NAMES = ["\ud800", "a\udfffb", "\udc00\ud800", "\x00", "tab\there", "new\nline",
             "\x1b[31mred\x1b[0m", "\u202eevil", "\ufeff", "\uffff", "\U0010ffff",
             "x" * 100000, "", " ", "\r", "\x7f", "\u2028", "名前", "é" * 50]
BAD_LETTERS = ["", "w", "xx", "xyzx", "X", "abc", "x y", "\ud800", "xyzw", "zyx", "0"]


def _random_scalar(rng: random.Random) -> Any:
    r = rng.random()
    if r < 0.15:
        return rng.choice([None, True, False])
    if r < 0.35:
        return rng.randint(-5, 20)
    if r < 0.5:
        return rng.uniform(-10, 10)
    if r < 0.6:
        return rng.choice(EXTREME_RAW)
    if r < 0.7:
        return rng.choice(EXTREME_FLOATS)
    if r < 0.85:
        return rng.choice(["", "x", "xyz", "steel", "tenseg/1", "bars", "nodes", "0"])
    return rng.choice(BAD_NAMES)


def random_value(rng: random.Random, depth: int = 0) -> Any:
    """A random JSON-like value (scalars, lists, mappings, raw literals)."""
    r = rng.random()
    if depth > 3 or r < 0.55:
        return _random_scalar(rng)
    if r < 0.8:
        return [random_value(rng, depth + 1) for _ in range(rng.randint(0, 4))]
    keys = ["a", "node", "normal", "line", "fixed", "radius", "inner_radius", "density",
            "bars", "strings", "x-y", "", "\ud800"]
    return {rng.choice(keys): random_value(rng, depth + 1) for _ in range(rng.randint(0, 3))}


def nested(depth: int, kind: str = "list") -> Raw:
    """A value nested ``depth`` deep, as a raw literal (no recursion to write it)."""
    if kind == "list":
        return Raw("[" * depth + "]" * depth)
    return Raw('{"a": ' * depth + "1" + "}" * depth, "{a: " * depth + "1" + "}" * depth)


# ------------------------------------------------------------------ writing

_MARK = "zzraw{:06d}zz"


def _with_marks(value: Any, raws: list[Raw]) -> Any:
    stack: list[tuple[Any, Any]] = []  # no recursion: the value may be deep
    if isinstance(value, Raw):
        raws.append(value)
        return _MARK.format(len(raws) - 1)
    root = copy.copy(value)
    if isinstance(root, dict | list):
        stack.append((root, None))
    while stack:
        node, _ = stack.pop()
        items = node.items() if isinstance(node, dict) else enumerate(node)
        for k, v in list(items):
            if isinstance(v, Raw):
                raws.append(v)
                node[k] = _MARK.format(len(raws) - 1)
            elif isinstance(v, dict | list):
                c = copy.copy(v)
                node[k] = c
                stack.append((c, None))
    return root


def to_text(doc: Any, fmt: str, rng: random.Random | None = None) -> str:
    """The document as JSON (``NaN``/``Infinity`` allowed) or YAML, raw literals in place."""
    raws: list[Raw] = []
    marked = _with_marks(doc, raws)
    if fmt == "yaml":
        import yaml

        try:
            text = yaml.safe_dump(marked, sort_keys=False, allow_unicode=bool(rng and
                                                                              rng.random() < .5),
                                  default_flow_style=rng.choice([None, True, False])
                                  if rng else None)
        except (yaml.YAMLError, UnicodeError, RecursionError):
            text = json.dumps(marked)  # JSON is YAML too
        for k, raw in enumerate(raws):
            text = text.replace(_MARK.format(k), raw.yaml_text)
        return text
    indent = rng.choice([None, 1, 2]) if rng else None
    text = json.dumps(marked, indent=indent, ensure_ascii=bool(rng is None or rng.random() < .7))
    for k, raw in enumerate(raws):
        text = text.replace(f'"{_MARK.format(k)}"', raw.json_text)
    return text


def _encode(text: str) -> bytes:
    return text.encode("utf-8", "surrogatepass")


# ------------------------------------------------------------------ tree mutations

def _paths(doc: Any) -> list[tuple[Any, Any]]:
    """Every (container, key) pair of the document (iteratively)."""
    out: list[tuple[Any, Any]] = []
    stack = [doc]
    while stack:
        node = stack.pop()
        items = list(node.items()) if isinstance(node, dict) else list(enumerate(node))
        for k, v in items:
            out.append((node, k))
            if isinstance(v, dict | list):
                stack.append(v)
    return out


def _swap_type(v: Any, rng: random.Random) -> Any:
    options: list[Any] = [None, True, 0, 1, -1, 2.5, "x", "", [], {}, [v], {"v": v},
                          rng.choice(EXTREME_RAW), rng.choice(BAD_NAMES)]
    if isinstance(v, list) and len(v) == 1:
        options.append(v[0])
    if isinstance(v, int | float) and not isinstance(v, bool):
        options += [str(v), [v, v], float(v), int(v) if np.isfinite(v) else 0]
    return rng.choice(options)


def mutate_tree(doc: Any, rng: random.Random) -> tuple[Any, str]:
    """One to three random structural mutations of a parsed document."""
    doc = copy.deepcopy(doc)
    notes = []
    for _ in range(rng.choice([1, 1, 1, 2, 3])):
        note = _one_tree_mutation(doc, rng)
        notes.append(note)
    return doc, "; ".join(notes)


def _count(doc: Any, key: str) -> int:
    """The length of a list in the document; 0 when it is missing or not a list (mutated)."""
    value = doc.get(key) if isinstance(doc, dict) else None
    return len(value) if isinstance(value, list) else 0


def _members_of(doc: dict[str, Any]) -> list[str]:
    return [k for k in ("bars", "strings", "C_b_in", "C_s_in", "Cb_in", "Cs_in")
            if isinstance(doc.get(k), list)]


def _one_tree_mutation(doc: Any, rng: random.Random) -> str:
    if not isinstance(doc, dict):
        return "not a mapping"
    op = rng.choice(["swap", "swap", "extreme", "extreme", "delete", "duplicate", "insert",
                     "dim", "format", "index", "member", "name", "unknown", "required",
                     "nest", "letters", "field", "roller", "empty", "string", "string"])
    paths = _paths(doc)
    if op in ("swap", "extreme", "delete", "duplicate", "insert", "nest") and not paths:
        op = "unknown"
    if op == "swap":
        node, k = rng.choice(paths)
        node[k] = _swap_type(node[k], rng)
        return f"swap {k!r}"
    if op == "extreme":
        numeric = [(n, k) for n, k in paths
                   if isinstance(n[k], int | float) and not isinstance(n[k], bool)]
        node, k = rng.choice(numeric or paths)
        node[k] = rng.choice(EXTREME_RAW + EXTREME_FLOATS)
        return f"extreme at {k!r}"
    if op == "delete":
        node, k = rng.choice(paths)
        del node[k]
        return f"delete {k!r}"
    if op == "duplicate":
        lists = [(n, k) for n, k in paths if isinstance(n[k], list) and n[k]]
        if lists:
            node, k = rng.choice(lists)
            item = rng.choice(node[k])
            node[k].insert(rng.randint(0, len(node[k])), copy.deepcopy(item))
            return f"duplicate an item of {k!r}"
        return "no list"
    if op == "insert":
        lists = [(n, k) for n, k in paths if isinstance(n[k], list)]
        if lists:
            node, k = rng.choice(lists)
            node[k].insert(rng.randint(0, len(node[k])), random_value(rng))
            return f"insert into {k!r}"
        return "no list"
    if op == "dim":
        doc["dim"] = rng.choice(BAD_DIMS)
        return "dim"
    if op == "format":
        doc["format"] = rng.choice(BAD_FORMATS)
        return "format"
    if op == "string":
        return _mutate_string(doc, paths, rng)
    if op == "index":
        keys = _members_of(doc) + [k for k in ("supports", "loads") if isinstance(doc.get(k),
                                                                                list)]
        keys = [k for k in keys if doc[k]]
        if keys:
            key = rng.choice(keys)
            row = rng.choice(doc[key])
            if isinstance(row, list) and row:
                row[rng.randrange(len(row)) if key in _members_of(doc) else 0] = rng.choice(
                    [*BAD_INDICES, _count(doc, "nodes"), _count(doc, "nodes") + 1])
            elif isinstance(row, dict):
                row["node"] = rng.choice(BAD_INDICES)
            return f"index in {key}"
        return "no members"
    if op == "member":
        keys = _members_of(doc)
        if keys:
            key = rng.choice(keys)
            rows = doc[key]
            if rows and isinstance(rows[0], list) and len(rows[0]) == 2:
                r = rng.choice(rows)
                if not isinstance(r, list) or not r:
                    return f"member in {key}: not a pair"
                kind = rng.choice(["same", "reversed", "self", "other-group"])
                if kind == "same":
                    rows.append(list(r))
                elif kind == "reversed":
                    rows.append(list(reversed(r)))
                elif kind == "self":
                    rows.append([r[0], r[0]])
                else:
                    other = [k for k in keys if k != key]
                    if other:
                        doc[other[0]].append(list(r))
                return f"member {kind} in {key}"
        return "no members"
    if op == "name":
        key = rng.choice(["node_names", "bar_names", "string_names", "name", "description",
                          "member_materials"])
        name = rng.choice(BAD_NAMES)
        if key in ("name", "description"):
            doc[key] = name
        else:
            count = {"node_names": _count(doc, "nodes"), "bar_names": _count(doc, "bars"),
                     "string_names": _count(doc, "strings")}.get(
                key, _count(doc, "bars") + _count(doc, "strings"))
            names = [f"n{k}" for k in range(count)]
            if names:
                names[rng.randrange(len(names))] = name
            doc[key] = names
        return f"name in {key}: {name[:10]!r}"
    if op == "unknown":
        key = rng.choice(["nodez", "Bars", "x-", "x-extra", "", "\ud800", "format ", "N",
                          "gamma", "C_b", "x-deep"])
        doc[key] = random_value(rng) if key != "x-deep" else nested(rng.choice([50, 2000]))
        return f"key {key!r}"
    if op == "required":
        key = rng.choice(["format", "dim", "nodes", "bars", "strings", "N"])
        doc.pop(key, None)
        return f"without {key}"
    if op == "nest":
        node, k = rng.choice(paths)
        node[k] = nested(rng.choice([3, 20, 100, 1000, 100000]), rng.choice(["list", "dict"]))
        return f"nest at {k!r}"
    if op == "letters":
        sup = doc.get("supports")
        if isinstance(sup, list):
            sup.append([rng.randrange(max(1, _count(doc, "nodes"))),
                        rng.choice(BAD_LETTERS)])
            return "support letters"
        doc["supports"] = [[0, rng.choice(BAD_LETTERS)]]
        return "support letters"
    if op == "field":
        return _extreme_field(doc, rng)
    if op == "roller":
        dim = doc["dim"] if doc.get("dim") in (1, 2, 3) and type(doc["dim"]) is int else 3
        direction = rng.choice([[0] * dim, [1e-320] * dim, [1e308] * dim, [1] * (dim + 1),
                                [Raw("NaN", ".nan")] * dim, [[1] * dim, [2] * dim],
                                [[1] * dim] * (dim + 1), [], "x"])
        sup = doc.setdefault("supports", []) if isinstance(doc.get("supports"), list) else []
        sup.append({"node": rng.randrange(max(1, _count(doc, "nodes"))),
                    rng.choice(["normal", "line", "fixed", "both", "node"]): direction})
        doc["supports"] = sup
        return "roller"
    # "empty": an emptied list or mapping
    containers = [(n, k) for n, k in paths if isinstance(n[k], list | dict)]
    if containers:
        node, k = rng.choice(containers)
        node[k] = type(node[k])()
        return f"empty {k!r}"
    return "nothing to empty"


def mutated_string(value: str, rng: random.Random) -> str:
    """A string of :data:`BAD_STRINGS`, or ``value`` cut, doubled, padded or with a bad
    character inside."""
    how = rng.choice(["bad", "bad", "bad", "cut", "double", "pad", "insert", "case"])
    if how == "bad" or not value:
        return rng.choice(BAD_STRINGS)
    if how == "cut":
        return value[:rng.randrange(len(value))]
    if how == "double":
        return value * rng.choice([2, 1000])
    if how == "pad":
        return rng.choice([" ", "\t", "\n", "\x00", "\ufeff"]) + value
    if how == "insert":
        k = rng.randrange(len(value) + 1)
        return value[:k] + rng.choice(["\ud800", "\x00", "/", "9" * 4301, "é", "\u202e"]) \
            + value[k:]
    return value.swapcase()


def _mutate_string(doc: dict[str, Any], paths: list[tuple[Any, Any]],
                   rng: random.Random) -> str:
    """One string value (``format``, a name, a material, support letters, ...) or one
    string key of a mapping (a material's name, an ``x-`` key) mutated."""
    values = [(n, k) for n, k in paths if isinstance(n[k], str)]
    keys = [(n, k) for n, k in paths if isinstance(n, dict) and isinstance(k, str)]
    if keys and (not values or rng.random() < 0.25):
        node, k = rng.choice(keys)
        new = mutated_string(k, rng)
        node[new] = node.pop(k)
        return f"key {k[:12]!r} -> {new[:12]!r}"
    if not values:
        doc["format"] = rng.choice(BAD_STRINGS)
        return "string format"
    node, k = rng.choice(values)
    node[k] = mutated_string(node[k], rng)
    return f"string at {k!r}: {node[k][:12]!r}"


#: numeric fields with the magnitudes that overflow the statics when set throughout
_FIELDS = ["nodes", "force_density", "bar_stiffness", "string_stiffness", "rest_length",
           "mass", "loads", "materials", "sections", "N", "W", "q", "gamma", "lambda"]


def _map_numbers(value: Any, f: Callable[[float], Any]) -> Any:
    if isinstance(value, bool) or value is None or isinstance(value, str | Raw):
        return value
    if isinstance(value, int | float):
        return f(value)
    if isinstance(value, list):
        return [_map_numbers(v, f) for v in value]
    if isinstance(value, dict):
        return {k: _map_numbers(v, f) for k, v in value.items()}
    return value


def _extreme_field(doc: dict[str, Any], rng: random.Random) -> str:
    """Scale or replace every number of one field (keeping the node indices)."""
    present = [k for k in _FIELDS if k in doc] or ["nodes"]
    key = rng.choice(present)
    how = rng.choice(["scale", "set", "raw"])
    factor = rng.choice([1e154, 1e155, 1e200, 1e300, 1e-154, 1e-300, 1e-320, 1e100, 1e-100])
    value = rng.choice(EXTREME_RAW + EXTREME_FLOATS)
    if key == "loads" and isinstance(doc.get(key), list):
        # loads are [node, [fx, fy, fz]]: keep the node index
        doc[key] = [[r[0], _map_numbers(r[1], lambda x: x * factor)]
                    if isinstance(r, list) and len(r) == 2 else r for r in doc[key]]
        return f"loads x {factor:g}"
    if how == "scale":
        def f(x: float) -> Any:
            return x * factor
    elif how == "set":
        def f(x: float) -> Any:
            return value
    else:
        big = rng.choice([Raw(INT_2_1100), Raw(HUGE_INT), Raw("1e400", ".inf")])

        def f(x: float) -> Any:
            return big
    if key not in doc:
        doc[key] = [[1.0, 2.0, 3.0]]
    doc[key] = _map_numbers(doc[key], f)
    return f"field {key} {how}"


# ------------------------------------------------------------------ byte mutations

def mutate_bytes(data: bytes, rng: random.Random) -> tuple[bytes, str]:
    """Random byte flips, insertions, deletions and repeats."""
    buf = bytearray(data)
    notes = []
    for _ in range(rng.choice([1, 1, 2, 3, 5, 8])):
        op = rng.choice(["flip", "flip", "set", "insert", "delete", "repeat", "bit"])
        if not buf:
            buf.extend(rng.randbytes(rng.randint(1, 8)))
        k = rng.randrange(len(buf))
        if op == "flip":
            buf[k] = rng.randrange(256)
        elif op == "bit":
            buf[k] ^= 1 << rng.randrange(8)
        elif op == "set":
            buf[k] = ord(rng.choice('{}[]":,-.0123456789eE \n\t\\&*!?|>#'))
        elif op == "insert":
            ins = rng.choice([rng.randbytes(rng.randint(1, 6)), b"\x00", b"\xff\xfe",
                              b"\xed\xa0\x80", b"\\ud800", b"NaN", b"1e999", b"&a ", b"*a",
                              b"!!python/object:os.system ", b"- ", b": ", b"\t"])
            buf[k:k] = ins
        elif op == "delete":
            del buf[k:k + rng.randint(1, 16)]
        else:
            j = min(len(buf), k + rng.randint(1, 40))
            buf[k:k] = buf[k:j] * rng.randint(1, 5)
        notes.append(op)
    return bytes(buf), "bytes " + ",".join(notes)


# ------------------------------------------------------------------ generators

def _seed(rng: random.Random) -> Seed:
    return rng.choice(seeds())


def _text_fmt(seed: Seed, rng: random.Random) -> tuple[str, str]:
    fmt = rng.choice(["json", "yaml"])
    text = seed.json if fmt == "json" else seed.yaml
    if seed.matlab and fmt == "json" and rng.random() < 0.5:
        fmt = "matlab-json"
    return text, fmt


def gen_bytes(rng: random.Random) -> Payload:
    seed = _seed(rng)
    text, fmt = _text_fmt(seed, rng)
    data, note = mutate_bytes(_encode(text), rng)
    return Payload(data, fmt, f"{seed.name}: {note}")


def gen_truncate(rng: random.Random) -> Payload:
    seed = _seed(rng)
    text, fmt = _text_fmt(seed, rng)
    data = _encode(text)
    cut = rng.choice([0, 1, rng.randrange(len(data)), len(data) - 1, len(data) // 2])
    if rng.random() < 0.3:  # a truncated multi-byte character
        data = _encode(text.replace("a", "é", 3))
        cut = min(cut, len(data))
    return Payload(data[:cut], fmt, f"{seed.name}: truncated at {cut}")


def gen_splice(rng: random.Random) -> Payload:
    a, b = _seed(rng), _seed(rng)
    fmt = rng.choice(["json", "yaml"])
    ta = _encode(a.json if fmt == "json" else a.yaml)
    tb = _encode(b.json if fmt == "json" else b.yaml)
    i, j = rng.randrange(len(ta)), rng.randrange(len(tb))
    return Payload(ta[:i] + tb[j:], fmt, f"splice {a.name}[:{i}] + {b.name}[{j}:]")


def gen_tree(rng: random.Random) -> Payload:
    seed = _seed(rng)
    doc, note = mutate_tree(seed.doc, rng)
    fmt = rng.choice(["json", "yaml"])
    if seed.matlab and fmt == "json" and rng.random() < 0.5:
        fmt = "matlab-json"
    return Payload(_encode(to_text(doc, "yaml" if fmt == "yaml" else "json", rng)), fmt,
                   f"{seed.name}: {note}")


def gen_extreme(rng: random.Random) -> Payload:
    """Whole numeric fields at the edges of the float range, or beyond it."""
    seed = _seed(rng)
    doc = copy.deepcopy(seed.doc)
    notes = [_extreme_field(doc, rng) for _ in range(rng.choice([1, 1, 2]))]
    fmt = rng.choice(["json", "yaml"])
    return Payload(_encode(to_text(doc, fmt, rng)), fmt, f"{seed.name}: {'; '.join(notes)}")


def gen_nesting(rng: random.Random) -> Payload:
    depth = rng.choice([10, 64, 65, 100, 101, 500, 1000, 5000, 10**4, 10**5, 10**6])
    kind = rng.choice(["list", "dict"])
    fmt = rng.choice(["json", "yaml"])
    where = rng.choice(["top", "nodes", "x-", "bars", "name", "supports"])
    if where == "top":
        text = nested(depth, kind).json_text if fmt == "json" else nested(depth, kind).yaml_text
        if fmt == "yaml" and rng.random() < 0.5:  # block style: one indentation per level
            d = min(depth, 3000)
            text = "".join("  " * k + "- \n" for k in range(d))[:-2] + "1\n"
        return Payload(text.encode(), fmt, f"{kind} nested {depth} deep")
    doc = copy.deepcopy(_seed(rng).doc)
    doc["x-deep" if where == "x-" else where] = nested(depth, kind)
    return Payload(_encode(to_text(doc, fmt, rng)), fmt, f"{kind} {depth} deep at {where}")


_YAML_BASE = """format: tenseg/1
dim: 2
nodes: [[1, 0], [0, 1], [-1, 0], [0, -1]]
bars: [[0, 2], [1, 3]]
strings: [[0, 1], [1, 2], [2, 3], [3, 0]]
"""


def _alias_bomb(levels: int, width: int, key: str) -> str:
    lines = [f'{key}0: &a0 ["lol", 1.0, 2]']
    for k in range(1, levels):
        lines.append(f"{key}{k}: &a{k} [" + ", ".join([f"*a{k - 1}"] * width) + "]")
    return "\n".join(lines) + "\n"


def gen_yaml(rng: random.Random) -> Payload:
    """YAML-only constructs: anchors, aliases, bombs, tags, keys, scalars, documents."""
    kind = rng.choice(["bomb", "bomb-x", "recursive", "recursive-map", "key", "key-map",
                       "tag", "tag", "scalar11", "multi", "merge", "anchor-rows", "huge",
                       "directive", "tabs", "complex-key-top", "null-doc", "bomb-nodes"])
    base = _YAML_BASE
    if kind == "bomb":
        text = _alias_bomb(rng.choice([4, 6, 9, 12]), rng.choice([5, 9, 10]), "x-lol")
        text = base + text
    elif kind == "bomb-x":
        text = base + "x-a: &a [1, 2]\nx-b: &b [*a, *a, *a, *a, *a, *a, *a, *a]\n" + \
            "x-c: &c [*b, *b, *b, *b, *b, *b, *b, *b]\nx-d: [*c, *c, *c, *c, *c, *c, *c, *c]\n"
    elif kind == "bomb-nodes":
        text = ("format: tenseg/1\ndim: 2\nrow: &r [1.0, 2.0]\n" +
                _alias_bomb(rng.choice([5, 8, 10]), 10, "x-n") +
                "nodes: [*a3, *a3]\nbars: [[0, 1]]\nstrings: []\n")
    elif kind == "recursive":
        text = base.replace("bars: [[0, 2], [1, 3]]", rng.choice(
            ["bars: &a [[0, 2], *a]", "bars: &a [*a]", "bars: [&b [0, *b]]"]))
    elif kind == "recursive-map":
        text = base + rng.choice(["x-r: &r {a: *r}\n", "x-r: &r [1, {b: *r}]\n",
                                  "sections: &s {bars: *s}\n"])
    elif kind == "key":
        text = base + rng.choice(["? [a, b]\n: 1\n", "? {a: 1}\n: 2\n", "[1, 2]: 3\n",
                                  "{x: 1}: 2\n", "? !!binary aGk=\n: 1\n"])
    elif kind == "key-map":
        text = base + rng.choice(["materials: {[a]: {density: 1}}\n",
                                  "sections: {? [bars] : {radius: 1}}\n",
                                  "x-k: {1: a, 2.5: b, null: c, true: d}\n",
                                  "materials: {1: {density: 1, youngs_modulus: 1, "
                                  "yield_strength: 1}}\n"])
    elif kind == "tag":
        tag = rng.choice(["!!python/object:os.system", "!!python/object/apply:os.system",
                          "!!python/name:os.system", "!!binary", "!!timestamp", "!!set",
                          "!!omap", "!!pairs", "!foo", "!!float", "!!int", "!!str", "!!null",
                          "!<tag:yaml.org,2002:python/tuple>", "!!bool", "!!map", "!!seq"])
        value = rng.choice(["2001-12-14", "aGVsbG8=", "[1, 2]", "{a, b}", "'1e400'", "3",
                            "'0x1F'", "", "[[0, 1]]", "{a: 1}", "echo"])
        key = rng.choice(["dim", "nodes", "bars", "name", "x-t", "format"])
        text = re_key(base, key, f"{tag} {value}")
    elif kind == "scalar11":
        value = rng.choice(["0b11", "0o3", "03", "0x3", "3_0", "1:00", "+3", ".inf", ".NaN",
                            "~", "yes", "on", "1e3", "2.", "1_0.5", "-.inf", "0x_1", "190:20:30"])
        key = rng.choice(["dim", "nodes", "bars"])
        if key == "dim":
            text = re_key(base, "dim", value)
        else:
            text = base.replace("[1, 0]", f"[{value}, 0]").replace("[0, 2]", f"[{value}, 2]")
    elif kind == "multi":
        text = base + "---\n" + base
    elif kind == "merge":
        text = ("x-base: &b {format: tenseg/1, dim: 2}\n<<: *b\n" +
                "\n".join(base.splitlines()[2:]) + "\n")
    elif kind == "anchor-rows":  # aliases as rows: coincident nodes, repeated members
        text = ("format: tenseg/1\ndim: 2\nnodes: [&p [1, 0], [0, 1], *p, [0, -1]]\n"
                "bars: [&m [0, 1], *m]\nstrings: [[1, 2], [2, 3]]\n")
    elif kind == "huge":
        size = rng.choice([10**4, 10**5, 10**6])
        escapes = "\\u00e9" * (size // 6)
        text = base + rng.choice([f"name: {'y' * size}\n", f"x-n: {'9' * size}\n",
                                  f'description: "{escapes}"\n'])
    elif kind == "directive":
        text = rng.choice(["%YAML 1.2\n---\n", "%YAML 2.0\n---\n", "%TAG ! tag:x,2000:\n---\n",
                           "%FOO bar\n---\n"]) + base
    elif kind == "tabs":
        text = base.replace("dim: 2", "dim:\t2").replace("nodes:", "\tnodes:")
    elif kind == "complex-key-top":
        text = "? - a\n  - b\n: 1\n" + base
    else:  # "null-doc": empty, a bare scalar, a list
        text = rng.choice(["", "~\n", "3\n", "- 1\n- 2\n", "'tenseg/1'\n", "...\n", "---\n"])
    return Payload(_encode(text), "yaml", f"yaml {kind}")


def re_key(text: str, key: str, value: str) -> str:
    """The YAML text with the value of a top-level key replaced (or the key added)."""
    lines = text.splitlines()
    for k, line in enumerate(lines):
        if line.startswith(f"{key}:"):
            lines[k] = f"{key}: {value}"
            return "\n".join(lines) + "\n"
    return text + f"{key}: {value}\n"


def gen_unicode(rng: random.Random) -> Payload:
    """Text encodings and characters: BOMs, UTF-16/32, invalid UTF-8, NULs, surrogates."""
    seed = _seed(rng)
    text, fmt = _text_fmt(seed, rng)
    kind = rng.choice(["utf16", "utf32", "bom8", "latin1", "invalid", "nul", "surrogate-esc",
                       "surrogate-raw", "control-key", "cr", "bidi"])
    if kind == "utf16":
        data = text.encode(rng.choice(["utf-16", "utf-16-le", "utf-16-be"]))
    elif kind == "utf32":
        data = text.encode(rng.choice(["utf-32", "utf-32-le"]))
    elif kind == "bom8":
        data = b"\xef\xbb\xbf" + _encode(text)
    elif kind == "latin1":
        data = text.replace("a", "\xe9").encode("latin-1", "replace")
    elif kind == "invalid":
        k = rng.randrange(len(text) + 1)
        data = _encode(text[:k]) + rng.choice([b"\xff", b"\xc3", b"\xed\xa0\x80", b"\xf8\x88",
                                               b"\xc0\xaf", b"\x80"]) + _encode(text[k:])
    elif kind == "nul":
        k = rng.randrange(len(text) + 1)
        data = _encode(text[:k]) + b"\x00" + _encode(text[k:])
    elif kind == "surrogate-esc":
        doc = copy.deepcopy(seed.doc)
        n = _count(doc, "nodes") or 1
        doc["node_names"] = [rng.choice(["\ud800", "a\udc00", "\udfff\ud800"])] + \
            [f"n{k}" for k in range(1, n)]
        data, fmt = to_text(doc, "json").encode(), "json"
    elif kind == "surrogate-raw":
        data = _encode(text.replace('"', '"\ud800', 1) if fmt != "yaml" else
                       text + "name: \"\\ud800\"\n")
    elif kind == "control-key":
        doc = copy.deepcopy(seed.doc)
        doc[rng.choice(["x-\x00", "\x1b", "x-\ud800", "\u202e"])] = 1
        data, fmt = to_text(doc, "json").encode(), "json"
    elif kind == "cr":
        data = _encode(text.replace("\n", rng.choice(["\r", "\r\n", "\u2028", "\x0b"])))
    else:
        data = _encode(text.replace("tenseg/1", "tenseg\u202e/1"))
    return Payload(data, fmt, f"{seed.name}: unicode {kind}")


def gen_mat(rng: random.Random) -> Payload:
    """MATLAB ``.mat`` files: savemat outputs mutated, truncated or rebuilt from bad variables."""
    name, variables, data = rng.choice(mat_seeds())
    kind = rng.choice(["bytes", "bytes", "truncate", "header", "random", "variables",
                       "variables", "variables", "hdf5", "empty", "text"])
    if kind == "bytes":
        out, note = mutate_bytes(data, rng)
        return Payload(out, "mat", f"{name}: {note}")
    if kind == "truncate":
        cut = rng.randrange(len(data))
        return Payload(data[:cut], "mat", f"{name}: truncated at {cut}")
    if kind == "header":
        buf = bytearray(data)
        k = rng.choice([rng.randrange(128), 124, 125, 126, 127, rng.randrange(128, 140)])
        buf[k] = rng.randrange(256)
        return Payload(bytes(buf), "mat", f"{name}: header byte {k}")
    if kind == "random":
        return Payload(rng.randbytes(rng.randint(0, 400)), "mat", "random bytes")
    if kind == "hdf5":
        return Payload(b"\x89HDF\r\n\x1a\n" + data[8:], "mat", "HDF5 signature")
    if kind == "empty":
        return Payload(rng.choice([b"", b"MATLAB", data[:128]]), "mat", "empty or header only")
    if kind == "text":
        return Payload(_encode(seeds()[0].json), "mat", "a JSON text named .mat")
    return _mat_variables(name, variables, rng)


def _mat_variables(name: str, variables: dict[str, Any], rng: random.Random) -> Payload:
    import scipy.io
    import scipy.sparse

    d = {k: v for k, v in variables.items()}
    key = rng.choice([*d, "N", "W", "Pinned_nodes", "q", "Force_den", "C_b_in", "C_s_in",
                      "extra"])
    value = d.get(key, np.ones((3, 3)))
    base = np.asarray(value.toarray() if scipy.sparse.issparse(value) else value, dtype=float)
    with np.errstate(all="ignore"):  # the overflow to infinity is the point
        return _mat_variable(name, d, key, base, rng)


def _mat_variable(name: str, d: dict[str, Any], key: str, base: np.ndarray,
                  rng: random.Random) -> Payload:
    import scipy.io
    import scipy.sparse

    choice = rng.choice(["nan", "inf", "huge", "tiny", "transpose", "complex", "string",
                         "cell", "struct", "int8", "bool", "3d", "empty", "sparse", "negative",
                         "zero-index", "fraction", "delete", "scalar", "shape"])
    new: Any
    if choice == "nan":
        new = base.copy()
        new.flat[rng.randrange(max(1, new.size))] = np.nan if new.size else 0
    elif choice == "inf":
        new = np.full_like(base, np.inf)
    elif choice == "huge":
        new = base * rng.choice([1e154, 1e300, 1e308])
    elif choice == "tiny":
        new = base * rng.choice([1e-300, 1e-320])
    elif choice == "transpose":
        new = base.T
    elif choice == "complex":
        new = base + 1j
    elif choice == "string":
        new = rng.choice(["abc", "\u00e9", "N"])
    elif choice == "cell":
        new = np.array([base, "x"], dtype=object)
    elif choice == "struct":
        new = {"a": base, "b": 1.0}
    elif choice == "int8":
        new = base.astype(np.int8) if np.all(np.isfinite(base)) else base
    elif choice == "bool":
        new = base.astype(bool)
    elif choice == "3d":
        new = np.stack([base, base], axis=-1)
    elif choice == "empty":
        new = np.zeros((0, 0))
    elif choice == "sparse":
        new = scipy.sparse.random(4, 5, density=0.4, random_state=rng.randrange(10**6),
                                  format="csc")
    elif choice == "negative":
        new = -np.abs(base)
    elif choice == "zero-index":
        new = np.zeros_like(base)
    elif choice == "fraction":
        new = base + 0.5
    elif choice == "scalar":
        new = rng.choice([1.0, 0.0, -1.0, np.nan])
    elif choice == "shape":
        new = np.ones((rng.randint(1, 5), rng.randint(1, 5)))
    else:
        d.pop(key, None)
        new = None
    if new is not None:
        d[key] = new
    buf = io.BytesIO()
    try:
        scipy.io.savemat(buf, d, do_compression=rng.random() < 0.3)
    except Exception as exc:  # a value savemat itself refuses: the unmutated file instead
        return Payload(mat_seeds()[0][2], "mat", f"{name}: savemat refused {choice}: {exc}")
    return Payload(buf.getvalue(), "mat", f"{name}: variable {key} {choice}")


#: name -> (generator, weight in a run)
MUTATORS: dict[str, tuple[Callable[[random.Random], Payload], float]] = {
    "bytes": (gen_bytes, 3.0),
    "truncate": (gen_truncate, 1.0),
    "splice": (gen_splice, 1.0),
    "tree": (gen_tree, 4.0),
    "extreme": (gen_extreme, 2.0),
    "nesting": (gen_nesting, 0.5),
    "yaml": (gen_yaml, 1.0),
    "unicode": (gen_unicode, 1.0),
    "mat": (gen_mat, 1.5),
}


def make_payload(generator: str, index: int, run_seed: int) -> Payload:
    """The payload of case ``index`` of a mutation generator in the run ``run_seed``."""
    rng = random.Random(f"{run_seed}:{generator}:{index}")
    return MUTATORS[generator][0](rng)
