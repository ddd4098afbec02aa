r"""Closed forms of columns of stacked minimal regular prisms (Sec. 3.7, Chapter 1).

A column of length :math:`\ell_0` and width :math:`w = 2r` made of n
units of height :math:`\ell_n = \ell_0/n` (book line 2220), each a minimal
regular p-bar prism designed by the small-displacement rule of Sec. 3.6.2
(:func:`tenseg.formulas.prism.prism_design_force_densities` with
:math:`\ell_0 \to \ell_n`).  With :math:`z = \sqrt{\ell_0/(2r)}` its mass
(3.52)-(3.53) (:func:`column_mass_ratio`) has a bar part that is least near
the number of units (3.54), (1.3) (:func:`column_bar_optimum`,
:func:`column_optimal_units`); (3.55) is the mass there
(:func:`column_optimal_mass_ratio`); :func:`column_mass_ratios` is the curve
over n with its integer optimum.

Pure functions of numbers, below :mod:`tenseg.topologies` and
:mod:`tenseg.design`; :mod:`tenseg.design.column` exports every name.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..errors import StructureError
from ..validation import check_counts, check_int, check_positive, check_real_values
from ._common import as_output as _out
from ._common import check_curve_points, check_magnitude
from .complexity import ComplexityCurve
from .prism import PrismMassRatio, check_aspect, check_bar_count, check_design_bar_count, check_eps

__all__ = ["column_bar_optimum", "column_mass_ratio", "column_mass_ratios",
           "column_optimal_mass_ratio", "column_optimal_units"]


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


def column_bar_optimum(aspect: Any, p: int = 3) -> Any:
    r"""The real number of units that minimises the bar mass (3.52) (book line 2238).

    .. math:: n_c = \frac{2z^2}{\sqrt{3(1+\sin(\pi/p))}},\qquad
              \frac{\partial\mu_{bn}}{\partial n}\Big|_{n_c} = 0,

    from :math:`\partial_n \ln\mu_{bn} = -1/n + \tfrac52 n(1+\sin(\pi/p))
    /(n^2(1+\sin(\pi/p)) + 2z^4) = 0`, i.e. :math:`3 n^2 (1+\sin(\pi/p)) = 4z^4`.
    (3.54) is its floor.

    Parameters
    ----------
    aspect : float or array_like
        :math:`\ell_0/w = z^2 > 0`.
    p : int
        Bars per unit, p >= 3.

    Returns
    -------
    float or numpy.ndarray
    """
    p = check_design_bar_count(p)
    z2 = np.asarray(check_aspect(aspect))
    return _out(2 * z2 / np.sqrt(3 * (1 + np.sin(np.pi / p))))


#: What the n of a prism column counts (messages).
_UNITS = "the number of units of a column"


def _column_inputs(p: Any, aspect: Any) -> tuple[int, float]:
    """Bars per unit p >= 3 and the aspect ratio l0/w of a column within 1e-50..1e50."""
    return (check_design_bar_count(p),
            float(check_magnitude("aspect", aspect,
                                  "the aspect ratio l0/w = z^2 of the column")))


def column_mass_ratio(n: Any, aspect: Any, eps: Any, *, p: int = 3,
                      continuous: bool = False) -> PrismMassRatio:
    r"""Mass of the n-unit prism column over the bar it replaces, (3.52)-(3.53) (book line 2226).

    .. math::
        \mu_n = \mu_{bn} + \mu_{sn},\qquad
        \mu_{bn} = \frac{\sqrt p}{n z^5}\left(\frac{n^2 + 2z^4 + n^2\sin(\pi/p)}{2}
                   \right)^{5/4},\quad (3.52)\qquad
        \mu_{sn} = \epsilon\left(1 + \frac{n^2[1+\sin(\pi/p)]}{2z^4}\right),\quad (3.53)

    with :math:`z^2 = \ell_0/w`: n prisms of height :math:`\ell_0/n`, each
    carrying the load :math:`f(\ell_0)` by the rule of Sec. 3.6.2
    (:math:`\lambda_b = \gamma_v = n f/(p\ell_0)`); n = 1 is (3.51).  The
    string mass *increases* with n (ERRATA 15; the book, line 2234, says it
    decreases).  Rings shared by two units carry the sum of their tensions,
    which has the same mass as two separate rings.

    Parameters
    ----------
    n : int or array_like of int
        Number of units, >= 1.
    aspect : float or array_like
        :math:`\ell_0/w = z^2 > 0`.
    eps : float or array_like
        :math:`\epsilon \ge 0` of (3.11).
    p : int
        Bars per unit, p >= 3.
    continuous : bool
        Accept any real n > 0 (the formula's continuation, used to evaluate
        (3.55) at :func:`column_bar_optimum`).

    Returns
    -------
    PrismMassRatio
        Broadcast over ``n``, ``aspect`` and ``eps``.
    """
    p = check_design_bar_count(p)
    if continuous:
        nn = np.asarray(check_real_values("n", n, low=0.0, low_open=True,
                                          hint="the number of units, continued to real values > 0"))
    else:
        nn = np.asarray(check_counts("n", n, 1, _UNITS, whole_floats=True), dtype=float)
    z4 = np.asarray(check_aspect(aspect)) ** 2
    e = np.asarray(check_eps(eps))
    s = np.sin(np.pi / p)
    bars = np.sqrt(float(p)) / (nn * z4**1.25) * ((nn**2 * (1 + s) + 2 * z4) / 2) ** 1.25
    strings = e * (1 + nn**2 * (1 + s) / (2 * z4))
    return PrismMassRatio(_out(bars), _out(strings), _out(bars + strings))


def column_optimal_mass_ratio(aspect: Any, eps: Any, *, p: int = 3) -> Any:
    r"""The column's mass at the bar optimum, (3.55) (book line 2262).

    .. math:: \mu_{n^*} = \frac{1}{\ell_0/w}\,\frac{5\times 15^{1/4}}{6}
              \sqrt{p[1+\sin(\pi/p)]} + \frac{10}{6}\epsilon,

    (3.52)-(3.53) at the real minimiser :math:`n_c` of
    :func:`column_bar_optimum` (not at its floor (3.54)): there
    :math:`n_c^2(1+\sin(\pi/p)) = \tfrac43 z^4`.  Its bar part is the least bar
    mass over all real n, so it never exceeds the bar mass of an integer
    design.  Example 3.17 (Fig. 3.34): mass is saved
    (:math:`\mu_{n^*} < 1`) only above the aspect ratio
    :math:`\tfrac{5\cdot 15^{1/4}}{6}\sqrt{p(1+\sin(\pi/p))}/(1 - \tfrac{10}{6}\epsilon)`.

    Parameters
    ----------
    aspect : float or array_like
        :math:`\ell_0/w > 0`.
    eps : float or array_like
        :math:`\epsilon \ge 0`.
    p : int
        Bars per unit, p >= 3.

    Returns
    -------
    float or numpy.ndarray
    """
    p = check_design_bar_count(p)
    a = np.asarray(check_aspect(aspect))
    e = np.asarray(check_eps(eps))
    c = 5 * 15**0.25 / 6 * np.sqrt(float(p) * (1 + np.sin(np.pi / p)))
    return _out(c / a + 10 / 6 * e)


def column_mass_ratios(aspect: float, eps: float, *, p: int = 3, n_max: int | None = None
                       ) -> ComplexityCurve:
    r"""The curve :math:`\mu_n`, n = 1..n_max, of (3.52)-(3.53) with its true integer optimum.

    Example 3.15 (book line 2244): for :math:`\ell_0/w = 100`,
    :math:`\epsilon = 0.001`, p = 3 the global minimum is
    :math:`\mu_{82} = 0.0405`, while (3.54) gives :math:`n^* = 84`; for
    :math:`\ell_0/w` = 5, 10 the two agree (4, 8).

    Parameters
    ----------
    aspect : float
        :math:`\ell_0/w > 0`.
    eps : float
        :math:`\epsilon \ge 0`.
    p : int
        Bars per unit, p >= 3.
    n_max : int, optional
        Largest n searched; default :math:`\max(20, 2\lceil n_c\rceil)` with
        :math:`n_c` of :func:`column_bar_optimum`.

    Returns
    -------
    ComplexityCurve
    """
    from ..formulas.complexity import optimal_complexity

    p, z2 = _column_inputs(p, aspect)
    e = check_eps(eps)
    if n_max is None:
        n_max = max(20, 2 * int(np.ceil(column_bar_optimum(z2, p))))
    n_max = check_int("n_max", n_max, 1, "the largest number of units searched")
    check_curve_points(n_max, f"the prism column's mass-ratio curve (aspect = {z2:g})",
                       "give a smaller aspect, n or n_max")
    return optimal_complexity(lambda n: column_mass_ratio(n, z2, e, p=p).total, n_max=n_max,
                              formula="(3.52)-(3.53)")
