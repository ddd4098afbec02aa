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
import re
from collections.abc import Iterable, Sequence
from typing import Any

from ..errors import FileFormatError

__all__ = ["MAX_SHOWN", "Problems", "error", "fail", "join_path", "short", "suggest"]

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
    """A FileFormatError listing every problem, prefixed by the file name."""
    # a key may hold a newline: the message stays one line per problem
    lines = [f"{_printable(p)}: {m}" if p else m for p, m in items]
    prefix = f"{source}: " if source else ""
    if len(lines) == 1:
        text = prefix + lines[0]
    else:
        shown = "\n  ".join(lines[:MAX_SHOWN])
        more = f"\n  ... and {len(lines) - MAX_SHOWN} more" if len(lines) > MAX_SHOWN else ""
        text = f"{prefix}{len(lines)} problems:\n  {shown}{more}"
    err = FileFormatError(text)
    err.problems = tuple(items)
    return err


def _printable(path: str) -> str:
    """A path with its control characters escaped (``"a\nb"`` -> ``"a\\nb"``)."""
    return _CONTROL.sub(lambda m: repr(m.group())[1:-1], path)


_CONTROL = re.compile("[\x00-\x1f\x7f-\x9f\u2028\u2029]")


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
