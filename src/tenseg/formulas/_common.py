"""Plumbing of the formulas (private): their result convention and the bounds they check.

* :func:`as_output`, a float for a 0-d result and the array otherwise;
* :func:`check_magnitude`, a ratio within 1e-50..1e50 (tenseg's range), so
  that the powers the formulas take of it stay finite;
* :func:`check_curve_points`, the memory of a complexity curve, checked before
  it is evaluated;
* :func:`yield_cap`, the largest order of a complexity curve whose bars still
  buckle before they yield (T-Bar (3.26), D-Bar (3.44)).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..errors import StructureError
from ..validation import MAX_MAGNITUDE, MIN_MAGNITUDE, check_real

__all__ = ["CURVE_BYTES_PER_POINT", "as_output", "check_curve_points", "check_magnitude",
           "yield_cap"]


def as_output(x: Any) -> Any:
    """A float for a 0-d result, the float array otherwise (the shape of the inputs)."""
    arr = np.asarray(x, dtype=float)
    return float(arr) if arr.ndim == 0 else arr


#: Peak memory of a complexity curve per order evaluated (bytes): the order array and the
#: few float arrays of the mass-ratio formulas (:func:`check_curve_points`; measured 40 to
#: 60 bytes with 10^5 to 3 10^6 orders).
CURVE_BYTES_PER_POINT = 100.0


def yield_cap(yield_limit: Any, *, equation: str, members: str, formula: str, section: str,
              symbol: str = "", hint: str) -> tuple[int | None, str, float | None]:
    r"""``(limit_n, limit_reason, n_y)`` of a complexity curve from a real yield limit.

    Beyond the real order :math:`n_y` at which ``members`` yield before they
    buckle (T-Bar :math:`n^{**}` (3.26), D-Bar (3.44)) the buckling mass
    ``formula`` no longer holds, so the optimum is searched on
    :math:`n \le \lfloor n_y\rfloor` ("the optimal complexity n is the smaller
    of the two numbers", book line 1821).  None or inf: no cap,
    ``(None, "", None)``.  What an :math:`n_y` below the first order means is
    the family's to decide (the returned ``n_y`` lets it).
    """
    if yield_limit is None or (isinstance(yield_limit, float) and yield_limit == math.inf):
        return None, "", None
    n_y = check_real("yield_limit", yield_limit, hint=hint)
    return math.floor(n_y), (f"n <= {symbol}{n_y:.4g} {equation}: beyond it {members} yield "
                             f"before they buckle and {formula} does not apply ({section})"), n_y


def check_magnitude(name: str, value: Any, hint: str) -> Any:
    """A positive ratio (a number or an array) within 1e-50..1e50, else a StructureError.

    The range of :func:`tenseg.materials.check_constant`
    (:data:`~tenseg.validation.MIN_MAGNITUDE` ..
    :data:`~tenseg.validation.MAX_MAGNITUDE`): the powers the design formulas
    take of it (``aspect**2.5``) stay finite floats, so nothing overflows.
    The message names the first value outside, ``"aspect must lie within
    1e-50..1e+50 (<hint>); got 1e+308"``.
    """
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise StructureError(f"{name} must be a positive finite number ({hint}); got {value!r}"
                             ) from None
    flat = arr.ravel()
    bad = np.flatnonzero(~(np.isfinite(flat) & (flat > 0)))
    where = "" if arr.ndim == 0 else "[{}]"
    if bad.size:
        k = int(bad[0])
        raise StructureError(f"{name}{where.format(k)} must be a positive finite number "
                             f"({hint}); got {float(flat[k]):g}")
    bad = np.flatnonzero((flat < MIN_MAGNITUDE) | (flat > MAX_MAGNITUDE))
    if bad.size:
        k = int(bad[0])
        raise StructureError(f"{name}{where.format(k)} must lie within {MIN_MAGNITUDE:g}.."
                             f"{MAX_MAGNITUDE:g} ({hint}); got {float(flat[k]):g}")
    return as_output(arr)


def check_curve_points(points: int, curve: str, fix: str) -> None:
    """Refuse a complexity curve of ``points`` orders whose memory exceeds the limit.

    :func:`tenseg.resources.check_memory` at :data:`CURVE_BYTES_PER_POINT` per
    order, before the curve is evaluated; ``curve`` names it (``"the box
    column's mass-ratio curve"``) and ``fix`` the parameters that shorten it.
    """
    from ..resources import check_memory

    shown = f"{points:,}" if points < 10**9 else f"{float(points):.3g}"
    check_memory(CURVE_BYTES_PER_POINT * float(points), f"{curve} over n = 1..{shown}", fix)
