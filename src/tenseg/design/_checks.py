"""Argument checks of the design formulas (private): scalars via :mod:`tenseg.validation`."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..errors import StructureError
from ..validation import check_choice, check_int, check_positive, check_real

__all__ = ["check_angle", "check_case", "check_positive", "check_positive_values",
           "check_radial_count"]

CASES = ("loaded", "unloaded")


def check_angle(name: str, value: Any, hint: str = "rad") -> float:
    r"""An angle strictly between 0 and :math:`\pi/2` (rad)."""
    return check_real(name, value, low=0.0, high=math.pi / 2, low_open=True, high_open=True,
                      hint=hint)


def check_case(case: Any) -> bool:
    """True for the unloaded (prestressed) design case, False for the loaded one."""
    return check_choice("case", case, CASES) == "unloaded"


def check_radial_count(N: Any) -> int:
    """Bars (or radial bars) per loaded node: 2 in the plane, >= 3 in space."""
    return check_int("N", N, 2, "bars per loaded node: 2 planar, >= 3 three-dimensional")


def check_positive_values(name: str, value: Any, what: str = "lengths, m") -> Any:
    """A positive number (float) or an array of them (one per unit), else a StructureError."""
    if np.ndim(value) == 0:
        return check_positive(name, value, what)
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise StructureError(f"{name} must be positive numbers ({what}); got {value!r}") from None
    bad = np.flatnonzero(~(np.isfinite(arr) & (arr > 0)))
    if bad.size:
        k = int(bad[0])
        raise StructureError(f"{name}[{k}] is {arr.ravel()[k]!r}; {name} must be positive "
                             f"and finite ({what})")
    return arr
