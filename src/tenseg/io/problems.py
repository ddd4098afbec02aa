"""The problems of a file, each with its path in the document, and the error listing them.

A problem is a pair ``(path, message)``: ``("bars/3/1", "-1 is less than the
minimum of 0")``.  The path is the JSON Pointer of the offending value without
the leading slash (``""`` for the document itself).  Every reader of the
package collects all the problems of a pass in a :class:`Problems` and raises
them together as one :class:`~tenseg.FileFormatError`, whose ``problems``
attribute keeps the pairs.
"""

from __future__ import annotations

import difflib
import json
import unicodedata
from collections.abc import Iterable, Sequence
from typing import Any

from ..errors import FileFormatError

__all__ = ["MAX_SHOWN", "Problems", "error", "fail", "join_path", "printable", "quote", "short",
           "suggest"]

#: The number of problems a message lists before "... and k more".
MAX_SHOWN = 25


def join_path(parts: Iterable[str | int]) -> str:
    """``("bars", 3, 1)`` -> ``"bars/3/1"``; ``()`` -> ``""`` (the document root)."""
    return "/".join(map(str, parts))


class Problems:
    """Collects ``(path, message)`` pairs so that all of them are reported at once."""

    def __init__(self) -> None:
        self.items: list[tuple[str, str]] = []

    def add(self, path: str, message: str) -> None:
        self.items.append((path, message))

    def __bool__(self) -> bool:
        return bool(self.items)

    def raise_if_any(self, source: str | None) -> None:
        if self.items:
            raise error(self.items, source)


def error(items: Sequence[tuple[str, str]], source: str | None) -> FileFormatError:
    """A FileFormatError listing every problem, prefixed by the file name.

    The file name, the paths and the messages pass through :func:`printable`:
    a key, a name or a file name may hold a newline, a lone surrogate or a
    bidi override, and the message stays one printable line per problem.
    """
    lines = [f"{printable(p)}: {printable(m)}" if p else printable(m) for p, m in items]
    prefix = f"{printable(source)}: " if source else ""
    if len(lines) == 1:
        text = prefix + lines[0]
    else:
        shown = "\n  ".join(lines[:MAX_SHOWN])
        more = f"\n  ... and {len(lines) - MAX_SHOWN} more" if len(lines) > MAX_SHOWN else ""
        text = f"{prefix}{len(lines)} problems:\n  {shown}{more}"
    err = FileFormatError(text)
    err.problems = tuple(items)
    return err


# The categories of characters that printable() escapes: controls (Cc), format
# characters (Cf: bidi overrides and isolates, zero-width joiners, the byte-order
# mark), lone surrogates (Cs) and the line and paragraph separators (Zl, Zp).
_UNPRINTABLE = frozenset(("Cc", "Cf", "Cs", "Zl", "Zp"))


def printable(text: object) -> str:
    """User text (or ``str(text)``: a path, an exception) made safe to quote in a one-line message.

    Every control character, format character (bidi overrides such as
    U+202E, zero-width characters), lone surrogate (``"\\ud800"``: what
    :func:`os.fsdecode` makes of undecodable bytes in a file name) and line
    or paragraph separator becomes its Python escape (``"a\\nb"``,
    ``"\\u202e"``, ``"\\udcff"``); other text, accented letters included,
    is kept.  The result prints on any UTF-8 stream, and on an ASCII stream
    when the text was ASCII apart from the escaped characters.

    Examples
    --------
    >>> printable("node\\ud800\\n1")
    'node\\\\ud800\\\\n1'
    """
    s = str(text)
    if s.isascii() and s.isprintable():
        return s
    return "".join(repr(c)[1:-1] if unicodedata.category(c) in _UNPRINTABLE else c for c in s)


def quote(text: str, limit: int = 60) -> str:
    """User text in quotes for a message, made :func:`printable`, cut to about ``limit``."""
    cut = text if len(text) <= limit else text[:limit - 3]
    quoted = repr(cut)
    return quoted if cut is text else f"{quoted[:-1]}...{quoted[-1]} ({len(text)} characters)"


def fail(path: str, message: str, source: str | None = None) -> FileFormatError:
    """The error of a single problem."""
    return error([(path, message)], source)


def suggest(key: str, allowed: Sequence[str]) -> str:
    """`` (did you mean 'nodes'?)`` for a key close to an allowed one, else ``""``."""
    match = difflib.get_close_matches(key, list(allowed), n=1, cutoff=0.6)
    return f" (did you mean {match[0]!r}?)" if match else ""


def counted(n: int, noun: str) -> str:
    """``n`` and a plural noun, singular for one: ``counted(1, "values")`` is "1 value".

    Only the first word is changed: ``counted(1, "members (bars first)")`` is
    "1 member (bars first)".
    """
    if n == 1:
        first, sep, rest = noun.partition(" ")
        if first.endswith("s"):
            noun = first[:-1] + sep + rest
    return f"{n} {noun}"


def short(value: Any, limit: int = 60) -> str:
    """A value as JSON, cut to ``limit`` characters for a message."""
    text = json.dumps(value, default=repr)
    return text if len(text) <= limit else text[: limit - 3] + "..."
