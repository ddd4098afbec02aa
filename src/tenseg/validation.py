"""Argument checks shared by the public entry points.

Each check returns the value converted to the type the code needs, or raises
:class:`~tenseg.errors.StructureError` naming the argument, the admissible
range and what was given: ``p must be an integer >= 2; got 'x'``.  Python's
own ``TypeError``/``ValueError`` from a failed conversion never reaches the
caller.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from .errors import StructureError

__all__ = ["check_choice", "check_int", "check_loads", "check_member_values", "check_positive",
           "check_real", "check_rtol"]


def check_int(name: str, value: Any, minimum: int | None = None, hint: str = "", *,
              maximum: int | None = None) -> int:
    """``value`` as an int in [minimum, maximum], else a StructureError naming it.

    Floats with an integral value (``3.0``) are accepted; booleans are not.
    """
    ok = (not isinstance(value, bool) and isinstance(value, int | np.integer | float)
          and math.isfinite(value) and float(value).is_integer())
    if ok:
        ok = (minimum is None or value >= minimum) and (maximum is None or value <= maximum)
    if not ok:
        if minimum is not None and maximum is not None:
            rng = f" from {minimum} to {maximum}"
        elif minimum is not None:
            rng = f" >= {minimum}"
        elif maximum is not None:
            rng = f" <= {maximum}"
        else:
            rng = ""
        extra = f" ({hint})" if hint else ""
        raise StructureError(f"{name} must be an integer{rng}{extra}; got {value!r}")
    return int(value)


def check_real(name: str, value: Any, *, low: float | None = None, high: float | None = None,
               low_open: bool = False, high_open: bool = False, hint: str = "") -> float:
    """``value`` as a finite float in the interval given, else a StructureError naming it.

    ``low``/``high`` bound the interval (``None``: unbounded); ``low_open`` and
    ``high_open`` exclude the end points.
    """
    try:
        if isinstance(value, bool) or isinstance(value, str | bytes):
            raise TypeError
        v = float(value)
    except (TypeError, ValueError):
        v = math.nan
    ok = math.isfinite(v)
    if ok and low is not None:
        ok = v > low if low_open else v >= low
    if ok and high is not None:
        ok = v < high if high_open else v <= high
    if not ok:
        lo = "" if low is None else f"{low:g} {'<' if low_open else '<='} "
        hi = "" if high is None else f" {'<' if high_open else '<='} {high:g}"
        extra = f" ({hint})" if hint else ""
        if low == 0 and low_open and high is None:
            raise StructureError(f"{name} must be positive and finite{extra}; got {value!r}")
        rng = f" with {lo}{name}{hi}" if (lo or hi) else ""
        raise StructureError(f"{name} must be a finite number{rng}{extra}; got {value!r}")
    return v


def check_positive(name: str, value: Any, hint: str = "") -> float:
    """``value`` as a finite float > 0, else a StructureError naming it."""
    return check_real(name, value, low=0.0, low_open=True, hint=hint)


def check_choice(name: str, value: Any, choices: Sequence[str]) -> str:
    """``value`` if it is one of ``choices``, else a StructureError listing them."""
    if not isinstance(value, str) or value not in choices:
        raise StructureError(
            f"{name} must be one of {', '.join(repr(c) for c in choices)}; got {value!r}"
        )
    return value


def check_member_values(value: Any, m: int, name: str, label: Any = None) -> np.ndarray:
    """One finite value per member (bars first): a scalar is repeated ``m`` times.

    ``label(k)`` names member k in messages (e.g. ``Structure.member_label``);
    without it members are named by index.
    """
    try:
        arr = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise StructureError(f"{name} must be numbers, one per member; got {value!r}") from None
    if arr.ndim == 0:
        arr = np.full(m, float(arr))
    if arr.shape != (m,):
        raise StructureError(
            f"{name} has shape {arr.shape}; expected ({m},), one value per member (bars first)"
        )
    bad = np.flatnonzero(~np.isfinite(arr))
    if bad.size:
        k = int(bad[0])
        who = label(k) if label is not None else f"member {k}"
        raise StructureError(f"{name} of {who} is {arr[k]}; it must be finite")
    return arr


def check_rtol(value: Any, *, name: str = "rtol", allow_zero: bool = False) -> float:
    """A relative tolerance in (0, 1), or [0, 1) with ``allow_zero``, else a StructureError.

    The one check of every ``rtol=`` argument (rank decisions, stability
    verdicts, condensation).
    """
    try:
        return check_real(name, value, low=0.0, high=1.0, low_open=not allow_zero,
                          high_open=True)
    except StructureError:
        lo = "[0" if allow_zero else "(0"
        raise StructureError(f"{name} must be a number in {lo}, 1); got {value!r}") from None


_AXES = "xyz"


def check_loads(value: Any, dim: int, n: int, node_label: Any = None) -> np.ndarray:
    """External nodal loads W as a fresh float array of shape (dim, n), else a StructureError.

    The one check of loads, used by :class:`~tenseg.Structure` and by every
    function that takes ``loads=``.  ``node_label(i)`` names node i.
    """
    try:
        W = np.array(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise StructureError(f"loads must be a numeric array of shape ({dim}, {n}): {exc}",
                             path=("loads",)) from None
    if W.shape != (dim, n):
        hint = " (transpose it: one column per node)" if W.shape == (n, dim) else ""
        raise StructureError(
            f"loads has shape {W.shape}; expected ({dim}, {n}), one column per node{hint}",
            path=("loads",))
    if not np.isfinite(W).all():
        c, i = (int(v) for v in np.argwhere(~np.isfinite(W.T))[0][::-1])
        who = node_label(i) if node_label is not None else f"node {i}"
        raise StructureError(
            f"load on {who} is not finite: non-finite {_AXES[c]} component ({W[c, i]}); loads must "
            "be finite", path=("loads", i))
    return W
