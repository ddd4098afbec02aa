r"""Closed forms of the T-Bar unit (Secs. 3.1-3.2): its lengths, forces and angles.

A T-Bar unit (Fig. 3.3, book line 1471) replaces a bar of length
:math:`\ell_{i-1}` by two axial bars :math:`\ell_i = \ell_{i-1}/2`, N radial
bars :math:`\ell_{vi}` and 2N strings :math:`s_i` (N = 2 in the plane):
:func:`tbar_unit_lengths`, :func:`tbar_unit_forces`; the angles of the
constant-width column (3.22) (:func:`constant_width_angles`).

Pure functions of numbers, below :mod:`tenseg.topologies` and
:mod:`tenseg.design`; :mod:`tenseg.design.tbar` exports every name.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import numpy as np

from ..errors import StructureError
from ..validation import MAX_MAGNITUDE, check_int, check_real
from ._checks import (
    check_angle,
    check_case,
    check_positive,
    check_positive_values,
    check_radial_count,
)

__all__ = ["TBarUnitForces", "TBarUnitLengths", "constant_width_angles", "constant_width_levels",
           "tbar_unit_forces", "tbar_unit_lengths"]


class TBarUnitForces(NamedTuple):
    """Member forces (N, magnitudes) of one T-Bar unit; bars compressive, strings tensile."""

    axial: float
    radial: float
    string: float


class TBarUnitLengths(NamedTuple):
    r"""Member lengths (m) of one T-Bar unit: :math:`\ell_i`, :math:`\ell_{vi}`, :math:`s_i`."""

    axial: Any
    radial: Any
    string: Any


def tbar_unit_lengths(length: Any, alpha: float) -> TBarUnitLengths:
    r"""Member lengths of a T-Bar unit replacing a bar of length :math:`\ell_{i-1}` (Fig. 3.7).

    Sec. 3.2.2 (book line 1646):

    .. math:: \ell_i = \frac{\ell_{i-1}}{2},\qquad \ell_{vi} = \ell_i\tan\alpha_i,\qquad
              s_i = \frac{\ell_i}{\cos\alpha_i} .

    The same for every number N of radial bars.

    Parameters
    ----------
    length : float or array_like
        Length :math:`\ell_{i-1}` of the replaced bar(s) (m).
    alpha : float
        String angle to the axis :math:`\alpha_i` (rad), in :math:`(0, \pi/2)`.

    Returns
    -------
    TBarUnitLengths
        ``axial`` :math:`\ell_i`, ``radial`` :math:`\ell_{vi}`, ``string``
        :math:`s_i`, each shaped like ``length``.
    """
    ell = 0.5 * check_positive_values("length", length)
    alpha = check_angle("alpha", alpha)
    return TBarUnitLengths(ell, ell * math.tan(alpha), ell / math.cos(alpha))


def tbar_unit_forces(alpha: float, f: float = 1.0, *, N: int = 2, case: str = "unloaded",
                     printed: bool = False) -> TBarUnitForces:
    r"""Forces in a T-Bar unit with N radial bars under the book's design cases.

    Loaded case ((3.4) with :math:`t(s_1) = 0`, book line 1580): axial
    :math:`f`, radial 0, strings 0.  Unloaded (prestress) case, from
    equilibrium of the built unit:

    .. math:: \bar f(\ell_1) = f,\qquad \bar t(s_1) = \frac{f}{N\cos\alpha},\qquad
              \bar f(\ell_{v1}) = 2\bar t(s_1)\sin\alpha = \frac{2 f\tan\alpha}{N}.

    For N = 2 these are the book's unloaded forces (book line 1575).

    Parameters
    ----------
    alpha : float
        Angle of the strings to the axis (rad), :math:`0 < \alpha < \pi/2`.
    f : float
        External compressive load f(l0) (N).
    N : int
        Radial bars per unit (2 = planar).
    case : {"loaded", "unloaded"}
    printed : bool
        Return instead the forces that (3.27) (book line 1848) assumes for N
        radial bars: the planar ones, :math:`\bar t = f/(2\cos\alpha)` and
        :math:`\bar f(\ell_v) = f\tan\alpha`.  They balance an end node only
        for N = 2 (ERRATA 12); for N > 2 the N strings pull the end node
        with :math:`(N/2) f`.

    Returns
    -------
    TBarUnitForces
    """
    alpha = check_angle("alpha", alpha)
    f = check_positive("f", f, "the compressive load, N")
    N = check_radial_count(N)
    if not check_case(case):
        return TBarUnitForces(f, 0.0, 0.0)
    k = 2 if printed else N
    return TBarUnitForces(f, 2.0 * f * math.tan(alpha) / k, f / (k * math.cos(alpha)))


def constant_width_angles(n: int, length: float, width: float) -> tuple[np.ndarray, int]:
    r"""Angles of the constant-width T-Bar column, eq. (3.22) (book lines 1740-1745).

    .. math:: \tan\alpha_i = 2^{i-1} w/\ell_0 \ (1 \le i \le \min\{k, n\}),\qquad
              \alpha_i = \alpha_1 \ (i > k),\qquad
              k = 1 + \left\lfloor \frac{\ln(\ell_0/w)}{\ln 2}\right\rfloor ,

    so the radial bars of levels up to k reach the boundary
    (:math:`\ell_{vi} = w/2`) and :math:`\alpha_k \le 45^\circ`.  Fig. 3.10:
    :math:`\ell_0/w = 2.3` gives k = 2; Fig. 3.13: :math:`\ell_0/w = 10`
    gives k = 4.

    Parameters
    ----------
    n : int
        Number of levels, n >= 1.
    length, width : float
        Column length :math:`\ell_0` and width :math:`w \le \ell_0` (m).

    Returns
    -------
    alphas : numpy.ndarray, shape (n,)
        :math:`\alpha_1, \dots, \alpha_n` (rad).
    k : int
    """
    n = check_int("n", n, 1, "order of the T-Bar")
    length = check_positive("length", length, "the column length l0, m")
    width = check_positive("width", width, "the column width w, m")
    if width > length:
        raise StructureError(
            f"width {width:g} exceeds length {length:g}: the constant-width rule (3.22) needs "
            "w <= l0 (tan alpha_1 = w/l0 <= 1)")
    k = constant_width_levels(length / width)
    i = np.arange(1, n + 1)
    tan = np.where(i <= k, 2.0 ** (i - 1) * width / length, width / length)
    return np.arctan(tan), k


def _aspect(aspect: Any) -> float:
    # l0/w >= 1, not only > 0 as for the unit-self-similar columns (selfsimilar._aspect):
    # the constant-width rule (3.22) starts from tan(alpha_1) = w/l0 <= 1
    # and at most 1e50 (tenseg's range): the curve takes powers of sqrt(l0/w)
    return check_real("aspect", aspect, low=1.0, high=MAX_MAGNITUDE,
                      hint="aspect = l0/w of the constant-width column; (3.22) needs w <= l0")


def constant_width_levels(aspect: float) -> int:
    r"""k of (3.22): the levels whose radial bars reach the boundary (book line 1745).

    .. math:: k = 1 + \left\lfloor \frac{\ln(\ell_0/w)}{\ln 2}\right\rfloor ,

    the largest i with :math:`\tan\alpha_i = 2^{i-1}w/\ell_0 \le 1`.

    Parameters
    ----------
    aspect : float
        :math:`\ell_0/w \ge 1`.
    """
    aspect = _aspect(aspect)
    # a tiny allowance keeps exact powers of two (l0/w = 8 -> k = 4, alpha_4 = 45 deg)
    return 1 + math.floor(math.log2(aspect) + 1e-12)
