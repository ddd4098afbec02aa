"""Stages of long computations, for the command line's progress bars.

A computation names the stage it enters with :func:`stage` (``"solve"``,
``"size"``); whoever shows the progress (``tenseg design --verify``) sets the
callback for a block of code with :func:`reporting`.  Without a callback,
:func:`stage` is one look-up of a context variable, so library code can call
it freely; the callback never changes what is computed.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager
from contextvars import ContextVar

__all__ = ["reporting", "stage"]

_CALLBACK: ContextVar[Callable[[str], None] | None] = ContextVar("tenseg_progress",
                                                                  default=None)


def stage(name: str) -> None:
    """Report that the running computation enters stage ``name`` (to the callback, if any)."""
    callback = _CALLBACK.get()
    if callback is not None:
        callback(name)


@contextmanager
def reporting(callback: Callable[[str], None] | None) -> Iterator[None]:
    """Send the :func:`stage` calls made inside the block to ``callback``.

    None keeps the callback of an enclosing block (if any).
    """
    if callback is None:
        yield
        return
    token = _CALLBACK.set(callback)
    try:
        yield
    finally:
        _CALLBACK.reset(token)
