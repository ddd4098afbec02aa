r"""Closed forms of unit-self-similar columns (Secs. 3.1, 3.4; Chapter 1).

Every unit of a unit-self-similar column has the angle
:math:`\tan\alpha_n = n w/\ell_0` (book line 2090, :func:`uss_unit_angle`);
the forces of the Box unit (Fig. 3.24, :func:`box_unit_forces`) and of the
C4T16 unit (:func:`c4t16_forces`); the optimal number of Box units (3.48)
(:func:`box_optimal_units`).

Pure functions of numbers, below :mod:`tenseg.topologies` and
:mod:`tenseg.design`; :mod:`tenseg.design.selfsimilar` exports every name.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from ..errors import StructureError
from ..validation import check_int
from ._checks import check_angle, check_positive

__all__ = ["BoxUnitForces", "C4T16Forces", "box_optimal_units", "box_unit_forces", "c4t16_forces",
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
