r"""Closed forms of the D-Bar unit (Sec. 3.3): its lengths and forces (3.31), (3.32), (3.38).

A D-Bar unit (Fig. 3.4, book line 1475) replaces a bar of length
:math:`\ell_{i-1}` by 2N bars :math:`\ell_i` from its ends to N side nodes,
axial strings :math:`s_i` and lateral strings :math:`s_{vi}` (N = 2 in the
plane; a ring of N strings in space, Sec. 3.3.4).

Pure functions of numbers, below :mod:`tenseg.topologies` and
:mod:`tenseg.design`; :mod:`tenseg.design.dbar` exports every name.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

from ._checks import check_angle, check_case, check_positive_values, check_radial_count

__all__ = ["DBarUnitForces", "DBarUnitLengths", "dbar_unit_forces", "dbar_unit_lengths"]


class DBarUnitForces(NamedTuple):
    r"""Member forces (N, magnitudes) of one D-Bar unit.

    :math:`f(\ell_i)` (bars, compressive), :math:`t(s_i)` and :math:`t(s_{vi})`
    (strings, tensile).
    """

    bar: Any
    axial: Any
    lateral: Any


class DBarUnitLengths(NamedTuple):
    r"""Member lengths (m) of one D-Bar unit and the distance of its side nodes from the axis.

    :math:`\ell_i`, :math:`s_i`, :math:`s_{vi}` and :math:`\ell_i\sin\alpha_i`.
    """

    bar: Any
    axial: Any
    lateral: Any
    radius: Any


def dbar_unit_lengths(length: Any, alpha: float, *, N: int = 2) -> DBarUnitLengths:
    r"""Member lengths of a D-Bar unit replacing a bar of length :math:`\ell_{i-1}`, (3.31).

    Book line 1884 and Sec. 3.3.4 (book line 2044, with ERRATA 14):

    .. math:: \ell_i = \frac{\ell_{i-1}}{2\cos\alpha_i},\qquad s_i = \ell_i\cos\alpha_i,
              \qquad s_{vi} = \begin{cases} \ell_i\sin\alpha_i, & N = 2,\\
              2\ell_i\sin\alpha_i\sin(\pi/N), & N \ge 3. \end{cases}

    In the plane :math:`s_{vi}` joins a side node to the centre; in space
    the N side nodes lie on a circle of radius :math:`\ell_i\sin\alpha_i`
    and :math:`s_{vi}` is a side of their ring (the printed
    :math:`\cos(\pi/(2N))` is :math:`\sin(\pi/N)`, ERRATA 14; they agree for
    N = 3).

    Parameters
    ----------
    length : float or array_like
        Length :math:`\ell_{i-1}` of the replaced bar(s) (m).
    alpha : float
        Bar angle to the axis :math:`\alpha_i` (rad), in :math:`(0, \pi/2)`.
    N : int
        Bars at each loaded node: 2 planar, >= 3 spatial.

    Returns
    -------
    DBarUnitLengths
        ``bar`` :math:`\ell_i`, ``axial`` :math:`s_i`, ``lateral``
        :math:`s_{vi}` and ``radius`` :math:`\ell_i\sin\alpha_i` (the side
        nodes' distance from the axis), each shaped like ``length``.
    """
    ell = check_positive_values("length", length) / (2 * math.cos(check_angle("alpha", alpha)))
    N = check_radial_count(N)
    side = ell * math.sin(alpha)
    lateral = side if N == 2 else 2 * side * math.sin(math.pi / N)
    return DBarUnitLengths(ell, ell * math.cos(alpha), lateral, side)


def dbar_unit_forces(alpha: float, f: Any = 1.0, *, N: int = 2,
                     case: str = "unloaded") -> DBarUnitForces:
    r"""Forces in a D-Bar unit whose replaced bar carried :math:`f(\ell_{i-1})`, (3.32).

    Book line 1886 and Sec. 3.3.4 (book line 2046, with ERRATA 14):

    .. math:: N f(\ell_i)\cos\alpha_i = f(\ell_{i-1}),\qquad
              t(s_{vi}) = \begin{cases} 2 f(\ell_i)\sin\alpha_i, & N = 2,\\
              f(\ell_i)\sin\alpha_i/\sin(\pi/N), & N \ge 3; \end{cases}

    the axial strings carry :math:`t(s_i) = 0` in the loaded case and
    :math:`\bar t(s_i) = f(\ell_{i-1})` in the unloaded one (book line
    1912), where they replace the external load with the same geometry and
    the same bar forces.

    Parameters
    ----------
    alpha : float
        Bar angle to the axis (rad), :math:`0 < \alpha < \pi/2`.
    f : float or array_like
        Force :math:`f(\ell_{i-1})` of the replaced bar(s) (N).
    N : int
        Bars at each loaded node: 2 planar, >= 3 spatial.
    case : {"loaded", "unloaded"}

    Returns
    -------
    DBarUnitForces
        Shaped like ``f``.
    """
    alpha = check_angle("alpha", alpha)
    F = check_positive_values("f", f, "forces, N")
    N = check_radial_count(N)
    prestress = check_case(case)
    bar = F / (N * math.cos(alpha))
    lateral = (2 * bar * math.sin(alpha) if N == 2
               else bar * math.sin(alpha) / math.sin(math.pi / N))
    return DBarUnitForces(bar, F if prestress else 0.0 * F, lateral)
