r"""Closed form of the column of stacked minimal prisms (Sec. 3.7): its number of units.

The bar mass of a column of length :math:`\ell_0` and width :math:`w` is least
near the number of units (3.54), (1.3) (:func:`column_optimal_units`).

Pure functions of numbers, below :mod:`tenseg.topologies` and
:mod:`tenseg.design`; :mod:`tenseg.design.column` exports every name.
"""

from __future__ import annotations

import numpy as np

from ..errors import StructureError
from ..validation import check_positive
from .prism import check_bar_count

__all__ = ["column_optimal_units"]


def column_optimal_units(length: float, width: float | None = None, p: int = 3, *,
                         radius: float | None = None) -> int:
    r"""Number of units minimising the bar mass of a prism column, (3.54) and (1.3).

    (3.54) (book line 2240), with :math:`z^2 = \ell_0/w`:

    .. math:: n^* = \left\lfloor \frac{2z^2}{\sqrt{3(1+\sin(\pi/p))}}\right\rfloor
              = \left\lfloor \frac{2}{\sqrt{3(1+\sin(\pi/p))}}\,\frac{\ell_0}{w}\right\rfloor,

    at least 1; given the radius r = w/2 and the height :math:`h = \ell_0`
    this is Chapter 1's (1.3) (book line 343),

    .. math:: n^* = \left\lfloor \frac{1}{\sqrt{3(1+\sin(\pi/p))}}\,\frac{h}{r}\right\rfloor .

    It is the floor of the real minimiser of the bar mass (3.52)
    (:func:`column_bar_optimum`), which need not be the integer one (85, not
    84, for :math:`\ell_0/w = 100`, p = 3).  Example 3.15 (book line 2244):
    :math:`n^* = 4, 8, 84` for :math:`\ell_0/w = 5, 10, 100` and p = 3.

    Parameters
    ----------
    length : float
        Column length (height) :math:`\ell_0 = h` (m).
    width : float, optional
        Column width :math:`w = 2r` (m); give it or ``radius``.
    p : int
        Bars per unit, p >= 3.
    radius : float, optional
        Column radius r (m), for (1.3).

    Returns
    -------
    int
    """
    p = check_bar_count(p, 3)
    length = check_positive("length", length, "the column length l0, m")
    if (width is None) == (radius is None):
        raise StructureError("give the column's width w or its radius r (w = 2r), one of them; "
                             f"got width={width!r}, radius={radius!r}")
    if width is None:
        width = 2.0 * check_positive("radius", radius, "the column radius r, m")
    width = check_positive("width", width, "the column width w, m")
    return max(1, int(np.floor(2 * length / (width * np.sqrt(3 * (1 + np.sin(np.pi / p)))))))
