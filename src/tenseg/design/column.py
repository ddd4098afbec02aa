r"""Unit-self-similar columns of stacked minimal regular prisms (Sec. 3.7).

A column of length :math:`\ell_0` and width :math:`w = 2r` made of n units
of height :math:`\ell_n = \ell_0/n` (book line 2220); with
:math:`z = \sqrt{\ell_0/(2r)}` its bar mass (3.52) is least at the number of
units (3.54).
"""

from __future__ import annotations

import numpy as np

from ..validation import check_positive
from .prism import check_bar_count

__all__ = ["column_optimal_units"]


def column_optimal_units(length: float, width: float, p: int = 3) -> int:
    r"""Number of units minimising the bar mass of a prism column, (3.54) (book line 2240).

    .. math:: n^* = \left\lfloor \frac{2z^2}{\sqrt{3(1+\sin(\pi/p))}}\right\rfloor
              = \left\lfloor \frac{2}{\sqrt{3(1+\sin(\pi/p))}}\,\frac{\ell_0}{w}\right\rfloor,
              \qquad z^2 = \frac{\ell_0}{w},

    at least 1.  Example 3.15 (book line 2244): :math:`n^* = 4, 8, 84` for
    :math:`\ell_0/w = 5, 10, 100` and p = 3.

    Parameters
    ----------
    length, width : float
        Column length :math:`\ell_0` and width :math:`w = 2r` (m).
    p : int
        Bars per unit, p >= 3.

    Returns
    -------
    int
    """
    p = check_bar_count(p, 3)
    length = check_positive("length", length, "the column length l0, m")
    width = check_positive("width", width, "the column width w, m")
    return max(1, int(np.floor(2 * length / (width * np.sqrt(3 * (1 + np.sin(np.pi / p)))))))
