r"""Closed forms of unit-self-similar columns (Secs. 3.1, 3.4; Chapter 1).

Every unit of a unit-self-similar column has the angle
:math:`\tan\alpha_n = n w/\ell_0` (book line 2090, :func:`uss_unit_angle`);
the forces of the Box unit (Fig. 3.24, :func:`box_unit_forces`) and of the
C4T16 unit (:func:`c4t16_forces`); the optimal number of Box units (3.48)
(:func:`box_optimal_units`).  Columns of n Box units (Fig. 3.24), D-Bar
units (Fig. 3.25) or T-Bar units (Fig. 3.26) filling an
:math:`\ell_0\times w` space: their mass ratios with and without strings
(:func:`uss_mass_parts`, :func:`uss_mass_ratio`, the book's bar mass
:func:`box_column_bar_mass`), the stationary number of units (3.48)
(:func:`uss_stationary_units`), the same for the two-bar-unit column of
Chapter 1 (book line 474, :func:`two_bar_column_units`) and the true
integer optimum (:func:`uss_complexity`).

Pure functions of numbers, below :mod:`tenseg.topologies` and
:mod:`tenseg.design`; :mod:`tenseg.design.selfsimilar` exports every name.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import numpy as np

from ..errors import StructureError
from ..materials import STEEL, Material, check_materials
from ..validation import (
    check_angle,
    check_choice,
    check_counts,
    check_epsilon,
    check_int,
    check_positive,
)
from ._common import check_curve_points, check_magnitude
from .complexity import ComplexityCurve, optimal_complexity

__all__ = ["USS_UNITS", "BoxUnitForces", "C4T16Forces", "USSMassRatio", "box_column_bar_mass",
           "box_optimal_units", "box_unit_forces", "c4t16_forces", "two_bar_column_units",
           "uss_complexity", "uss_mass_parts", "uss_mass_ratio", "uss_stationary_units",
           "uss_unit_angle"]


class BoxUnitForces(NamedTuple):
    r"""Forces (N, magnitudes) of a Box unit: bars :math:`f(\ell_n)`, end verticals :math:`t(s)`."""

    bar: float
    vertical: float


class C4T16Forces(NamedTuple):
    """Loaded-case forces (N, magnitudes) of the C4T16 unit, see :func:`c4t16_forces`."""

    bar: float
    end_pair: float
    tip_pair: float
    inner_side: float


def uss_unit_angle(n: int, length: float, width: float) -> float:
    r"""Angle of the n units of a USS column filling :math:`\ell_0\times w` (book line 2090).

    .. math:: \tan\alpha_n = \frac{n w}{\ell_0}

    The Box units' bars (Sec. 3.4.1), the D-Bar units' bars and the T-Bar
    units' strings (Sec. 3.4.2) make this angle with the axis.

    Parameters
    ----------
    n : int
        Units, n >= 1.
    length, width : float
        Column length :math:`\ell_0` and width w (m).

    Returns
    -------
    float
        :math:`\alpha_n` (rad).
    """
    n = check_int("n", n, 1, "units of the column")
    length = check_positive("length", length, "the column length l0, m")
    width = check_positive("width", width, "the column width w, m")
    alpha = math.atan(n * width / length)
    if not alpha < 0.5 * math.pi * (1 - 1e-12):
        raise StructureError(
            f"width = {width:g} m is too large against length = {length:g} m for {n} units: "
            "the units' members would be horizontal (alpha = 90 degrees); give a smaller width")
    return alpha


def box_unit_forces(alpha: float, f: float = 1.0) -> BoxUnitForces:
    r"""Forces in a Box unit loaded by :math:`f(\ell_0)` at each corner (book lines 2092-2093).

    Equilibrium of a loaded corner node:

    .. math:: f(\ell_n)\cos\alpha_n = f(\ell_0),\qquad f(\ell_n)\sin\alpha_n = t(s),

    so the bars carry :math:`f(\ell_0)/\cos\alpha_n` and an end vertical
    :math:`t(s) = f(\ell_0)\tan\alpha_n` (a vertical shared by two units
    carries :math:`2t(s)`); the sides along the axis carry nothing.

    Parameters
    ----------
    alpha : float
        Bar angle :math:`\alpha_n` to the axis (rad), :func:`uss_unit_angle`.
    f : float
        Load :math:`f(\ell_0)` on each corner node (N).

    Returns
    -------
    BoxUnitForces
    """
    alpha = check_angle("alpha", alpha)
    f = check_positive("f", f, "the compressive load, N")
    return BoxUnitForces(f / math.cos(alpha), f * math.tan(alpha))


def box_optimal_units(length: float, width: float) -> int:
    r"""Optimal number of Box units in an :math:`\ell_0\times w` column, (3.48) (book line 2103).

    Minimising the bar mass
    :math:`m = 2nc_b[w^2 + (\ell_0/n)^2]\{f(\ell_0)^2[1 + (nw/\ell_0)^2]\}^{1/4}`
    (book line 2099) over n gives

    .. math:: n = \frac{\ell_0}{w}\sqrt{2/3},

    rounded to the nearest integer, at least 1.

    Parameters
    ----------
    length, width : float
        Column length :math:`\ell_0` and width w (m).

    Returns
    -------
    int
    """
    length = check_positive("length", length, "the column length l0, m")
    width = check_positive("width", width, "the column width w, m")
    return max(1, round(length / width * math.sqrt(2.0 / 3.0)))


def c4t16_forces(length: float, width: float, overlap: float, h: float,
                 f: float = 1.0) -> C4T16Forces:
    r"""Loaded-case forces of the C4T16 unit (Fig. 3.1), as reconstructed by the generator.

    With :math:`a = (\ell_0 + o)/2` and :math:`c = w/2 + h/2`, equilibrium of
    an end node and of a tip (box sides along the axis, crosses and
    end-to-end strings slack) gives

    .. math:: \lambda = f/a,\quad t_{end\,pair} = t_{inner\,side} = \lambda c,\quad
              t_{tip\,pair} = f,\quad f_{bar} = \lambda\sqrt{a^2 + c^2}.

    The book shows C4T16 only in its figure (book line 1463); see
    :func:`tenseg.topologies.c4t16` for the node placement.

    Parameters
    ----------
    length, width : float
        :math:`\ell_0` and w (m).
    overlap : float
        Overlap o of the two boxes, :math:`0 < o < \ell_0` (m).
    h : float
        Spacing of the two nodes of an end pair (m).
    f : float
        Load on each of the four end nodes (N).

    Returns
    -------
    C4T16Forces
    """
    length = check_positive("length", length, "l0, m")
    width = check_positive("width", width, "w, m")
    o = check_positive("overlap", overlap, "the overlap of the boxes, m")
    if o >= length:
        raise StructureError(f"overlap {o:g} must be smaller than length {length:g}")
    h = check_positive("h", h, "the end-pair spacing, m")
    f = check_positive("f", f, "the compressive load, N")
    a, c = length / 2 + o / 2, width / 2 + h / 2
    lam = f / a
    return C4T16Forces(lam * math.hypot(a, c), lam * c, f, lam * c)


#: The units of a unit-self-similar column: Box (Fig. 3.24), D-Bar (Fig. 3.25), T-Bar (Fig. 3.26).
USS_UNITS = ("box", "dbar", "tbar")


class USSMassRatio(NamedTuple):
    """The mass ratio of a unit-self-similar column split into bars and strings."""

    bars: Any
    strings: Any
    total: Any


#: What the n of a unit-self-similar column counts (messages).
_UNITS = "units of the column"


def _aspect(aspect: Any) -> float:
    # any l0/w > 0: a column of n units reaches its boundary at every n (tan alpha_n = n w/l0);
    # the constant-width T-Bar column needs l0/w >= 1 instead (tbar._aspect); within
    # 1e-50..1e50 so that (n w/l0)^2.5 stays finite
    return float(check_magnitude("aspect", aspect, "the column's aspect ratio l0 / w"))


def _unit(unit: Any) -> str:
    return check_choice("unit", unit, USS_UNITS)


def uss_mass_parts(n: Any, aspect: float, eps: float = 0.0, *,
                   unit: str = "box") -> USSMassRatio:
    r"""Bar and string mass of a column of n units filling :math:`\ell_0\times w` (Sec. 3.4).

    Every unit spans :math:`\ell_0/n` and reaches the boundary, so its angle
    is :math:`\tan\alpha_n = x = n w/\ell_0` (book line 2090).  With bars
    sized by buckling (3.7) and strings by yield (3.2), in the loaded case
    and the unloaded (prestressed) case of every unit:

    * Box units (Fig. 3.24, book lines 2090-2100), loads :math:`f(\ell_0)`
      on each of the four corners: 2n bars :math:`\sqrt{w^2 + (\ell_0/n)^2}`
      carrying :math:`f/\cos\alpha_n`, verticals :math:`f\tan\alpha_n` (twice
      that inside), sides :math:`f` (unloaded).  Over the mass of the two
      bars of length :math:`\ell_0` carrying :math:`f(\ell_0)` each,
      :math:`2c_b\ell_0^2\sqrt{f}`:

      .. math:: \mu_n = \frac{(1 + x^2)^{5/4}}{n} + \epsilon(1 + x^2);

    * D-Bar units (Fig. 3.25): n units (3.37) of length :math:`\ell_0/n`;
      over :math:`c_b\ell_0^2\sqrt f`,

      .. math:: \mu_n = \frac{(1 + x^2)^{5/4}}{\sqrt2\,n} + \epsilon(1 + x^2);

    * T-Bar units (Fig. 3.26): n units (3.10),

      .. math:: \mu_n = \frac{1 + x^{5/2}}{2n} + \epsilon(1 + x^2).

    The stabilising boundary strings carry nothing in either case.  The bar
    part of the Box column is the book's
    :math:`m = 2nc_b[w^2 + (\ell_0/n)^2]\{f^2[1 + (nw/\ell_0)^2]\}^{1/4}`
    (book line 2099, :func:`box_column_bar_mass`); the book drops the string
    part, whose :math:`\epsilon x^2` grows with n and moves the optimum below
    (3.48).

    Parameters
    ----------
    n : int or array_like of int
        Units, n >= 1.
    aspect : float
        :math:`\ell_0/w > 0`.
    eps : float
        :math:`\epsilon \ge 0` of (3.11) with :math:`f(\ell_0)` the load of one
        loaded node (0 drops the strings).
    unit : {"box", "dbar", "tbar"}

    Returns
    -------
    USSMassRatio
    """
    n = check_counts("n", n, 1, _UNITS)
    aspect = _aspect(aspect)
    eps = check_epsilon(eps)
    unit = _unit(unit)
    nn = np.asarray(n, dtype=float)
    x = nn / aspect
    if unit == "box":
        bars = (1.0 + x**2) ** 1.25 / nn
    elif unit == "dbar":
        bars = (1.0 + x**2) ** 1.25 / (math.sqrt(2.0) * nn)
    else:
        bars = (1.0 + x**2.5) / (2.0 * nn)
    strings = eps * (1.0 + x**2)
    total = bars + strings
    if np.ndim(total) == 0:
        return USSMassRatio(float(bars), float(strings), float(total))
    return USSMassRatio(bars, strings, total)


def uss_mass_ratio(n: Any, aspect: float, eps: float = 0.0, *, unit: str = "box") -> Any:
    r"""Mass ratio of a column of n Box, D-Bar or T-Bar units (Sec. 3.4), :func:`uss_mass_parts`.

    .. math:: \mu_n^{Box} = \frac{(1 + x^2)^{5/4}}{n} + \epsilon(1 + x^2),\quad
              x = \frac{n w}{\ell_0}.
    """
    return uss_mass_parts(n, aspect, eps, unit=unit).total


def box_column_bar_mass(n: Any, length: float, width: float, f: float = 1.0,
                        material: Material = STEEL) -> Any:
    r"""Bar mass (kg) of a column of n Box units, as printed on book line 2099.

    .. math:: m = 2 n c_b\,[w^2 + (\ell_0/n)^2]\,\{f(\ell_0)^2[1 + (nw/\ell_0)^2]\}^{1/4}

    (2n bars of length :math:`\sqrt{w^2 + (\ell_0/n)^2}` carrying
    :math:`f/\cos\alpha_n`).

    Parameters
    ----------
    n : int or array_like of int
        Units, >= 1.
    length, width : float
        :math:`\ell_0` and w (m).
    f : float
        Load on each corner node (N).
    material : Material

    Returns
    -------
    float or numpy.ndarray
    """
    n = check_counts("n", n, 1, _UNITS)
    length = check_positive("length", length, "the column length l0, m")
    width = check_positive("width", width, "the column width w, m")
    f = check_positive("f", f, "the load on each corner, N")
    mat, _ = check_materials(material)
    nn = np.asarray(n, dtype=float)
    m = 2 * nn * mat.c_bar * (width**2 + (length / nn) ** 2) \
        * (f**2 * (1 + (nn * width / length) ** 2)) ** 0.25
    return float(m) if np.ndim(m) == 0 else m


def uss_stationary_units(aspect: float, *, unit: str = "box") -> float:
    r"""The n at which the bar mass of a USS column is stationary: (3.48) and its T-Bar analogue.

    Box and D-Bar units, bar mass :math:`\propto (1 + x^2)^{5/4}/x`,
    :math:`x = nw/\ell_0`: zero slope at :math:`x^2 = 2/3`,

    .. math:: n = \frac{\ell_0}{w}\sqrt{2/3}\qquad (3.48),

    (book line 2103; Chapter 1, book line 474: :math:`p = (L/D)\sqrt{2/3}`).
    T-Bar units, bar mass :math:`\propto 1/n + (w/\ell_0)^{5/2}n^{3/2}`:
    :math:`n = (2/3)^{2/5}\,\ell_0/w`.  Strings are left out, as in the book.

    Parameters
    ----------
    aspect : float
        :math:`\ell_0/w`.
    unit : {"box", "dbar", "tbar"}

    Returns
    -------
    float
    """
    aspect = _aspect(aspect)
    return aspect * ((2.0 / 3.0) ** 0.4 if _unit(unit) == "tbar" else math.sqrt(2.0 / 3.0))


def two_bar_column_units(length: float, width: float) -> int:
    r"""Optimal number p of two-bar units in a column L x D (Chapter 1, Fig. 1.38, book line 474).

    "Subject to buckling constraints the optimal number is the closest
    integer to the value :math:`p = L/D\sqrt{2/3}`": the two-bar unit of
    Fig. 1.18 is the Box unit, and this is (3.48) (book line 2103) with
    :math:`\ell_0 = L`, :math:`w = D`, rounded to the nearest integer (at
    least 1).  The bar mass :math:`\propto(1 + x^2)^{5/4}/x` is not symmetric
    about its minimum, so the closest integer can miss the integer optimum:
    :func:`uss_complexity` finds the true one.

    Parameters
    ----------
    length, width : float
        L and D (m).

    Returns
    -------
    int
    """
    return box_optimal_units(length, width)


def uss_complexity(aspect: float, eps: float = 0.0, *, unit: str = "box",
                   n_max: int | None = None) -> ComplexityCurve:
    r"""The mass ratio of a USS column over n = 1..n_max and its integer optimum (Sec. 3.4).

    :func:`uss_mass_ratio` on every integer n; with eps = 0 (bars only) the
    optimum is the floor or the ceiling of (3.48) (:func:`uss_stationary_units`);
    the strings (:math:`\epsilon(1 + x^2)`) move it lower.

    Parameters
    ----------
    aspect : float
        :math:`\ell_0/w`.
    eps : float
        :math:`\epsilon \ge 0`.
    unit : {"box", "dbar", "tbar"}
    n_max : int, optional
        Default: twice the stationary n, at least 8.

    Returns
    -------
    ComplexityCurve
    """
    aspect = _aspect(aspect)
    unit = _unit(unit)
    star = uss_stationary_units(aspect, unit=unit)
    if n_max is None:
        n_max = max(8, math.ceil(2 * star) + 2)
    n_max = check_int("n_max", n_max, 1, "the largest number of units searched")
    eps = check_epsilon(eps)
    check_curve_points(n_max, f"the {unit} column's mass-ratio curve (aspect = {aspect:g})",
                       "give a smaller aspect or n")
    return optimal_complexity(lambda k: uss_mass_ratio(k, aspect, eps, unit=unit), n_max=n_max,
                              formula="(3.48)" if unit == "box" else "Sec. 3.4.2")
