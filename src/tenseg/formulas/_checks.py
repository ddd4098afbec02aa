"""Argument checks of the formulas and the design functions (private).

Scalars go through :mod:`tenseg.validation`.

One place for the checks the family modules share: angles with the
admissible interval in degrees, epsilon of (3.11), counts (orders, units,
rings) given as an int or an integer array, numbers or arrays in an interval,
and the materials of a design.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..errors import StructureError
from ..materials import Material, check_material
from ..validation import check_choice, check_int, check_positive, check_real

__all__ = ["CASES", "DEG", "check_angle", "check_angles", "check_case", "check_counts",
           "check_epsilon", "check_material", "check_materials", "check_positive",
           "check_positive_values", "check_radial_count", "check_real_values", "show_deg"]

CASES = ("loaded", "unloaded")

#: Degrees per radian: messages give angles in degrees whatever unit they came in.
DEG = 180.0 / math.pi


def check_angle(name: str, value: Any, hint: str = "rad") -> float:
    r"""An angle strictly between 0 and :math:`\pi/2` (rad)."""
    return check_real(name, value, low=0.0, high=math.pi / 2, low_open=True, high_open=True,
                      hint=hint)


def show_deg(value: Any) -> str:
    """An angle (rad) as ``"<degrees> deg"`` for a message, or its repr if it is not a number."""
    try:
        return f"{float(value) * DEG:.6g} deg"
    except (TypeError, ValueError):
        return repr(value)


def check_angles(name: str, value: Any, high: float = math.pi / 2, why: str = "angle") -> Any:
    """Angles (rad) in (0, high): a float, or a float array checked entry by entry.

    The message gives the offending angle and the interval in degrees,
    ``"alpha = 50 deg is outside (0, 45) deg: <why> (angles in rad)"``; a
    ``name`` ending in ``_deg`` was given in degrees (converted by the
    caller), so the radian note is left out.
    """
    why += "" if name.endswith("_deg") else " (angles in rad)"
    if np.ndim(value) == 0:
        try:
            v = float(value) if not isinstance(value, bool | str | bytes) else math.nan
        except (TypeError, ValueError):
            v = math.nan
        if not (math.isfinite(v) and 0.0 < v < high):
            raise StructureError(
                f"{name} = {show_deg(value)} is outside (0, {high * DEG:.6g}) deg: {why}")
        return v
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise StructureError(f"{name} must be angles in rad; got {value!r}") from None
    bad = np.flatnonzero(~(np.isfinite(arr) & (arr > 0.0) & (arr < high)))
    if bad.size:
        k = int(bad[0])
        raise StructureError(
            f"{name}[{k}] = {show_deg(arr.ravel()[k])} is outside (0, {high * DEG:.6g}) deg: "
            f"{why}")
    return arr


def check_epsilon(value: Any, *, positive: bool = False) -> float:
    """The string-to-bar parameter epsilon of (3.11): >= 0 (0 neglects the strings).

    ``positive`` asks for eps > 0: an optimal complexity or a design needs
    the strings (with eps = 0 mass only falls with the order).
    """
    return check_real("eps", value, low=0.0, low_open=positive,
                      hint="epsilon of (3.11), c_s sqrt(f) / (c_b l0)"
                      + ("; > 0 for a design or an optimal complexity" if positive
                         else "; 0 drops strings"))


def check_radial_count(N: Any) -> int:
    """Bars (or radial bars) per loaded node: 2 in the plane, >= 3 in space."""
    return check_int("N", N, 2, "bars per loaded node: 2 planar, >= 3 three-dimensional")


def check_case(case: Any) -> bool:
    """True for the unloaded (prestressed) design case, False for the loaded one."""
    return check_choice("case", case, CASES) == "unloaded"


def check_counts(name: str, value: Any, minimum: int, what: str, *,
                 whole_floats: bool = False) -> Any:
    """A count >= ``minimum`` (an order, units, rings) as an int, or an int64 array of them.

    Scalars (also a 0-d array from a vectorised caller) go through
    :func:`tenseg.validation.check_int`.  Arrays must hold integers; with
    ``whole_floats`` a float array of whole numbers is accepted too (the
    prism-column and plate formulas are evaluated on float grids).  The
    message names the first count below ``minimum``.
    """
    if np.ndim(value) == 0:
        if isinstance(value, np.ndarray):
            value = value.item()
        return check_int(name, value, minimum, what)
    try:
        arr = np.asarray(value)
        ok = arr.dtype.kind in "iu" or (whole_floats and arr.dtype.kind == "f" and bool(
            np.all(np.isfinite(arr) & (arr == np.round(arr)))))
        # the order searches (T-Bar, D-Bar) take no empty curve; the float grids may be empty
        ok = ok and (whole_floats or arr.size > 0)
    except (TypeError, ValueError):
        ok = False
    if not ok:
        raise StructureError(f"{name} must be integers >= {minimum} ({what}); got {value!r}")
    bad = np.flatnonzero(arr.ravel() < minimum)
    if bad.size:
        k = int(bad[0])
        raise StructureError(f"{name}[{k}] = {arr.ravel()[k].item()!r}: {name} must be integers "
                             f">= {minimum} ({what})")
    return arr.astype(np.int64)


def check_real_values(name: str, value: Any, *, low: float | None = None,
                      high: float | None = None, low_open: bool = False,
                      high_open: bool = False, hint: str = "") -> Any:
    """A finite number, or an array of them, in the interval given; else a StructureError.

    Scalars go through :func:`tenseg.validation.check_real`; for arrays the
    message names the first offending element, its value and the interval.
    """
    if np.ndim(value) == 0:
        return check_real(name, value, low=low, high=high, low_open=low_open,
                          high_open=high_open, hint=hint)
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise StructureError(f"{name} must be numbers ({hint}); got {value!r}") from None
    ok = np.isfinite(arr)
    if low is not None:
        ok &= (arr > low) if low_open else (arr >= low)
    if high is not None:
        ok &= (arr < high) if high_open else (arr <= high)
    bad = np.flatnonzero(~ok.ravel())
    if bad.size:
        k = int(bad[0])
        lo = "" if low is None else f"{low:g} {'<' if low_open else '<='} "
        hi = "" if high is None else f" {'<' if high_open else '<='} {high:g}"
        raise StructureError(f"{name}[{k}] = {arr.ravel()[k].item()!r} is outside {lo}{name}{hi} "
                             f"({hint})")
    return arr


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
        raise StructureError(f"{name}[{k}] is {float(arr.ravel()[k]):g}; {name} must be "
                             f"positive and finite ({what})")
    return arr


def check_materials(material: Any, strings: Any = None) -> tuple[Material, Material]:
    """(bar material, string material) of a design: the strings default to the bars'."""
    mat = check_material("material", material)
    return mat, (mat if strings is None else check_material("strings", strings))
