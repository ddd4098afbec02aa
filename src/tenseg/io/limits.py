r"""The limits of what a structure file may hold, checked before the work they bound.

A file comes from anywhere, so every reader bounds its work by the size of the
file and refuses, with a :class:`~tenseg.FileFormatError` naming the file and
the limit, what would otherwise exhaust the stack, the memory or the time:

=======================  ==============  =============================================
limit                    value           checked
=======================  ==============  =============================================
file size                1 GiB           from the file system before reading; a file
                                         object is read up to the limit and no further
nesting depth            64 levels       a linear scan of JSON text before parsing
                                         (:func:`json_depth`); the composed YAML graph
                                         of a text with anchors before it is built into
                                         Python objects (without, libyaml's parser stops
                                         at 1000 levels); any document given to
                                         :func:`tenseg.io.from_dict` (iteratively)
integer literals         400 digits      a JSON or YAML integer longer than this is
                                         beyond the float range (1.8e308 has 309
                                         digits): refused at its path, never converted
YAML alias expansion     10 x the nodes  the composed graph, aliases counted each time
                         of the text     they are used (:func:`yaml_expanded_size`):
                         (10^6 nodes     an "alias bomb" of a few hundred bytes is
                         for any text)   refused before it is expanded
=======================  ==============  =============================================

The deepest value of a ``tenseg/1`` document proper is 5 levels down
(``supports/0/fixed/1/2``); 64 leaves room for ``x-`` extensions while every
recursive walk of a document (validation, the copy of the metadata, writing it
back) stays far below Python's recursion limit, whatever the caller's stack.
"""

from __future__ import annotations

import os
import re
from typing import IO, Any

import numpy as np

from .problems import fail

__all__ = ["MAX_DEPTH", "MAX_FILE_BYTES", "MAX_INT_DIGITS", "MAX_YAML_NODES", "YAML_ALIAS_FACTOR",
           "HugeInteger", "check_file_size", "json_depth", "longest_digit_run", "read_limited",
           "yaml_expanded_size"]

#: The largest file read, in bytes (1 GiB).
MAX_FILE_BYTES = 1 << 30
#: The deepest nesting of lists and mappings in a document.
MAX_DEPTH = 64
#: The most digits of an integer literal; longer ones are beyond the float range.
MAX_INT_DIGITS = 400
#: The expanded size of a YAML document may be this many times its composed size...
YAML_ALIAS_FACTOR = 10
#: ... and never more than this many nodes.
MAX_YAML_NODES = 1_000_000


def _size_text(n: int) -> str:
    return f"{n / (1 << 30):.1f} GiB" if n >= 1 << 30 else f"{n / (1 << 20):.1f} MiB"


def check_file_size(path: str | os.PathLike[str], source: str | None) -> None:
    """Refuse a file larger than :data:`MAX_FILE_BYTES` before reading it."""
    size = os.stat(path).st_size
    if size > MAX_FILE_BYTES:
        raise fail("", f"the file is {_size_text(size)}; tenseg reads structure files of at "
                       f"most {_size_text(MAX_FILE_BYTES)}", source)


def read_limited(file: IO[Any], source: str | None) -> Any:
    """Read an open file, refusing one longer than :data:`MAX_FILE_BYTES`."""
    data = file.read(MAX_FILE_BYTES + 1)
    if len(data) > MAX_FILE_BYTES:
        raise fail("", f"the file is larger than {_size_text(MAX_FILE_BYTES)}, the most tenseg "
                       "reads", source)
    return data


_ESCAPE = re.compile(r"\\.", re.S)
# 1 opens, -1 closes, 2 is a quote: the only bytes the depth of JSON text depends on
_KIND = np.zeros(256, dtype=np.int8)
_KIND[[ord("["), ord("{")]] = 1
_KIND[[ord("]"), ord("}")]] = -1
_KIND[ord('"')] = 2


def _bytes(text: str) -> np.ndarray:
    return np.frombuffer(text.encode("utf-8", "surrogatepass"), dtype=np.uint8)


def json_depth(text: str) -> int:
    """The deepest nesting of brackets in JSON text, outside strings; linear in its length.

    Brackets in malformed text count as they stand: the parser then reports
    the text's own error, and the depth is only used to refuse deeper texts
    before they are parsed.
    """
    if "\\" in text:  # an escaped character never opens or closes a string
        text = _ESCAPE.sub("", text)
    kind = _KIND[_bytes(text)]
    kind = kind[kind != 0]
    quote = kind == 2
    # a bracket after an odd number of quotes is inside a string
    step = np.where(quote | (np.cumsum(quote) % 2 == 1), 0, kind)
    return int(np.cumsum(step, dtype=np.int64).max()) if step.size else 0


def longest_digit_run(text: str) -> int:
    """The length of the longest run of decimal digits in ``text`` (in strings too)."""
    b = _bytes(text)
    digit = np.zeros(b.size + 2, dtype=np.int8)
    digit[1:-1] = (b >= 0x30) & (b <= 0x39)
    edges = np.flatnonzero(np.diff(digit))  # run starts and ends, alternately
    return int((edges[1::2] - edges[::2]).max()) if edges.size else 0


class HugeInteger:
    """An integer literal of more than :data:`MAX_INT_DIGITS` digits, kept unconverted.

    The readers put it where the number was, so that validation names its path
    (Python refuses to convert integers of more than 4,300 digits, and numbers
    beyond the float range overflow every computation).
    """

    __slots__ = ("digits", "negative")

    def __init__(self, text: str) -> None:
        body = text.strip().lstrip("+-").replace("_", "")
        self.negative = text.strip().startswith("-")
        self.digits = len(body.lstrip("0")) or 1

    def __float__(self) -> float:
        # numpy converts list items with float(): the MATLAB readers then report an overflow
        raise OverflowError(f"{self!r} is beyond the float range")

    def __repr__(self) -> str:
        return f"<{'-' if self.negative else ''}integer of {self.digits} digits>"


def yaml_expanded_size(root: Any) -> tuple[int, int, int, bool]:
    """The size of a composed YAML graph: ``(nodes, expanded, depth, cyclic)``.

    ``nodes`` counts distinct nodes, ``expanded`` every node each time it is
    reached (an alias repeats the whole node it names), ``depth`` the deepest
    nesting of lists and mappings (as JSON's brackets count it) and ``cyclic``
    whether an alias refers to a node that contains it.  The walk is
    iterative and memoised: linear in the number of distinct nodes, whatever
    the expansion, and safe for any depth.
    """
    size: dict[int, int] = {}
    height: dict[int, int] = {}
    on_path: set[int] = set()
    stack: list[tuple[Any, list[Any] | None]] = [(root, None)]
    while stack:
        node, kids = stack.pop()
        key = id(node)
        if kids is not None:  # every child is done
            on_path.discard(key)
            ids = list(map(id, kids))
            size[key] = 1 + sum(map(size.__getitem__, ids))
            height[key] = 1 + max(map(height.__getitem__, ids), default=0)
            continue
        if key in size:
            continue
        value = node.value
        if not isinstance(value, list):  # a scalar
            size[key], height[key] = 1, 0
            continue
        kids = [n for pair in value for n in pair] if value and isinstance(value[0], tuple) \
            else value
        if any(id(c) in on_path or id(c) == key for c in kids):
            return len(size), 0, 0, True
        on_path.add(key)
        stack.append((node, kids))
        stack.extend((c, None) for c in kids if id(c) not in size)
    return len(size), size[id(root)], height[id(root)], False
