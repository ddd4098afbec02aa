r"""Closed forms of tensegrity plates of three-bar minimal prisms (Secs. 3.8, 3.11.2).

Neighbouring units are translated by :math:`\mathbf t_3` so that nodes of
one lie on strings of the other (topology A: (3.56)-(3.57); topology B:
(3.59)-(3.60)); :func:`plate_offset`.  A hexagonal plate of :math:`n_r`
rings has (3.64) units (:func:`hexagonal_plate_units`) and the overlap factor
(3.65) (:func:`plate_area_factor`); its mass under a crushing load is
(3.62)-(3.63) (:func:`plate_mass_ratio`, :func:`hexagonal_plate_mass_ratio`,
the curve over :math:`n_r` :func:`plate_mass_ratios`) with prisms of radius
:func:`plate_unit_radius`.

Pure functions of numbers, below :mod:`tenseg.topologies` and
:mod:`tenseg.design`; :mod:`tenseg.design.plate` exports every name.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from ..validation import (
    check_choice,
    check_counts,
    check_int,
    check_positive,
    check_real,
    check_real_values,
)
from ._common import as_output as _out
from ._common import check_curve_points, check_magnitude
from .complexity import ComplexityCurve
from .prism import PrismMassRatio, check_eps

__all__ = ["PLATE_AREA_FACTOR_LIMIT", "PLATE_UNIT_SPACING", "PlateOffset", "check_area_ratio",
           "hexagonal_plate_mass_ratio", "hexagonal_plate_units", "plate_area_factor",
           "plate_mass_ratio", "plate_mass_ratios", "plate_offset", "plate_unit_radius"]


class PlateOffset(NamedTuple):
    """Translation between two connected plate units and the contact positions."""

    t: np.ndarray
    beta_b: float
    beta_t: float


def plate_offset(topology: str = "A", r: float = 1.0, alpha: float = np.pi / 6) -> PlateOffset:
    r"""Translation :math:`\mathbf t_3` of the second unit and the contact parameters (Sec. 3.11.2).

    Topology A (book line 2557):

    .. math:: \beta_b = \beta_t = \tfrac12\left(1 + \sqrt3\tan(\alpha/2)\right),\qquad
              \mathbf t_{3A} = -\frac{3r}{2}\begin{bmatrix}1\\ \tan(\alpha/2)\end{bmatrix};

    topology B (book line 2581, with the factor r of ERRATA 17):

    .. math:: \beta_b = \beta_t = \frac{3 - 6\cos\alpha}{\sqrt3\sin\alpha - 3\cos\alpha} - 1,\qquad
              \mathbf t_{3B} = \frac{3r}{2}\begin{bmatrix} -1\\
              \dfrac{\sqrt3\cos\alpha + 3\sin\alpha - 2\sqrt3}{\sqrt3\sin\alpha - 3\cos\alpha}
              \end{bmatrix}.

    At :math:`\alpha = \pi/6` these are (3.58) and (3.61):
    :math:`\beta = \sqrt3 - 1`, :math:`\mathbf t_{3A} = \tfrac{3r}{2}(-1, \sqrt3-2)` and
    :math:`\beta = 2 - \sqrt3`, :math:`\mathbf t_{3B} = \tfrac{3r}{2}(-1, 2-\sqrt3)`, both of
    length :math:`3\sqrt{2-\sqrt3}\,r`.  The formulas hold for the node
    placement of ERRATA 16 (they were derived with it).

    Parameters
    ----------
    topology : {"A", "B"}
        Connection of Sec. 3.8.1 or 3.8.2.
    r : float
        Radius of the units (m).
    alpha : float
        Twist of the units (rad).

    Returns
    -------
    PlateOffset
    """
    check_choice("topology", topology, ("A", "B"))
    r = check_positive("r", r, "the plate unit radius, m")
    alpha = check_real("alpha", alpha, hint="the twist, rad")
    s3 = np.sqrt(3.0)
    if topology == "A":
        beta = 0.5 * (1 + s3 * np.tan(alpha / 2))
        t = -1.5 * r * np.array([1.0, np.tan(alpha / 2)])
    else:
        den = s3 * np.sin(alpha) - 3 * np.cos(alpha)
        beta = (3 - 6 * np.cos(alpha)) / den - 1
        t = 1.5 * r * np.array([-1.0, (s3 * np.cos(alpha) + 3 * np.sin(alpha) - 2 * s3) / den])
    return PlateOffset(t, float(beta), float(beta))


#: :math:`\|\mathbf t_3\|/r = 3\sqrt{2-\sqrt3}`, the centre distance of neighbouring
#: units in both topologies (book line 2395).
PLATE_UNIT_SPACING = float(3 * np.sqrt(2 - np.sqrt(3)))


#: :math:`\lim_{n_r\to\infty}\xi(n_r) = \|\mathbf t_3\|^2/3 = 3(2-\sqrt3) \approx 0.804`
#: of (3.65) (book line 2403).
PLATE_AREA_FACTOR_LIMIT = float(3 * (2 - np.sqrt(3)))


def hexagonal_plate_units(rings: int) -> int:
    r"""Number of prisms in a hexagonal plate of :math:`n_r` rings, (3.64) (book line 2399).

    .. math:: n = 1 + 3 n_r (n_r - 1)

    Parameters
    ----------
    rings : int
        :math:`n_r \ge 1` (1: a single prism).

    Returns
    -------
    int
    """
    nr = check_int("rings", rings, 1, "the number of rings of a hexagonal plate")
    return 1 + 3 * nr * (nr - 1)


def _check_rings(rings: Any) -> Any:
    """Ring counts n_r >= 1: an int, or an int array (whole floats accepted)."""
    return check_counts("rings", rings, 1, "rings of a hexagonal plate", whole_floats=True)


def check_area_ratio(area_ratio: Any) -> Any:
    r"""The plate's area parameter :math:`A/\ell_0^2 = z^4 > 0` (a number or an array)."""
    return check_real_values("area_ratio", area_ratio, low=0.0, low_open=True,
                             hint="the plate area over its thickness squared, A/l0^2 = z^4 > 0")


def _area_ratio(area_ratio: Any) -> float:
    """One area ratio A/l0^2 = z^4 within 1e-50..1e50 (a design's; arrays: check_area_ratio)."""
    return float(check_magnitude("area_ratio", area_ratio,
                                 "the plate area over its thickness squared, A/l0^2 = z^4"))


def plate_area_factor(rings: Any) -> Any:
    r"""Overlap factor :math:`\xi(n_r)` of a hexagonal three-bar plate, (3.65) (book line 2403).

    .. math:: \xi(n_r) = \frac{A}{na} = \frac{R^2}{n r^2}
              = \frac{[1 + 2\|t_3\|(n_r-1)]^2}{4[1 + 3(n_r-1)n_r]},\qquad
              \|t_3\| = 3\sqrt{2-\sqrt3},

    with :math:`R = (\tfrac12 + \|t_3\|(n_r-1))r` and n of (3.64).  It grows
    with :math:`n_r`: 0.602, 0.684, 0.751 for :math:`n_r` = 2, 3, 6, and
    0.804 (:data:`PLATE_AREA_FACTOR_LIMIT`) as :math:`n_r\to\infty` (book line
    2405 prints them to two digits).  The book defines it for :math:`n_r > 1`;
    :math:`n_r = 1` gives 1/4.

    Parameters
    ----------
    rings : int or array_like of int
        :math:`n_r \ge 1`.

    Returns
    -------
    float or numpy.ndarray
    """
    nr = np.asarray(_check_rings(rings), dtype=float)
    return _out((1 + 2 * PLATE_UNIT_SPACING * (nr - 1)) ** 2 / (4 * (1 + 3 * (nr - 1) * nr)))


def plate_mass_ratio(n: Any, area_ratio: Any, eps: Any, *, xi: Any) -> PrismMassRatio:
    r"""Mass of a plate of n three-bar prisms under a crushing load, (3.62)-(3.63) (book line 2367).

    n units of height :math:`h = \ell_0` and radius
    :math:`r = \sqrt{A/(\xi n\pi)}` cover the area :math:`A = \xi n\pi r^2`;
    each carries :math:`f(\ell_0)/n` by the rule of Sec. 3.6.2
    (:math:`f_v^z = f(\ell_0)/(3n)`), so

    .. math::
        \mu_{bn} = \frac{\sqrt3}{n^{3/4}\pi^{5/4}}
                   \left(n\pi + \xi^{-1}(2+\sqrt3)z^4\right)^{5/4},\quad (3.62)\qquad
        \mu_{sn} = \epsilon\left(1 + \frac{2+\sqrt3}{n\pi\xi}z^4\right),\quad (3.63)

    with :math:`z^4 = A/\ell_0^2`; the book's ":math:`z^2 = \sqrt{A/\ell_0}`" is
    dimensionally inconsistent (ERRATA 17).  The ratio is to
    :math:`m(\ell_0) = c_b\ell_0^2\sqrt{f(\ell_0)}` and need not be below 1
    (book line 2373).

    Parameters
    ----------
    n : int or array_like
        Number of prisms, >= 1.
    area_ratio : float or array_like
        :math:`A/\ell_0^2 = z^4 > 0`.
    eps : float or array_like
        :math:`\epsilon \ge 0` of (3.11).
    xi : float or array_like
        Overlap factor :math:`\xi \in (0, 1]`.

    Returns
    -------
    PrismMassRatio
    """
    nn = np.asarray(check_real_values("n", n, low=1.0,
                                      hint="the number of prisms of a plate, >= 1"))
    z4 = np.asarray(check_area_ratio(area_ratio))
    e = np.asarray(check_eps(eps))
    x = np.asarray(check_real_values("xi", xi, low=0.0, high=1.0, low_open=True,
                                     hint="the area factor of (3.62), 0 < xi <= 1"))
    k = 2 + np.sqrt(3.0)
    bars = np.sqrt(3.0) / (nn**0.75 * np.pi**1.25) * (nn * np.pi + k * z4 / x) ** 1.25
    strings = e * (1 + k * z4 / (nn * np.pi * x))
    return PrismMassRatio(_out(bars), _out(strings), _out(bars + strings))


def hexagonal_plate_mass_ratio(rings: Any, area_ratio: Any, eps: Any) -> PrismMassRatio:
    r"""Mass (3.62)-(3.63) of a hexagonal plate of :math:`n_r` rings, with (3.64) and (3.65).

    Example 3.18 and Fig. 3.42 (book line 2412): with :math:`\epsilon = 0.05`
    the least mass is at :math:`n_r` = 3, 4, 5 for :math:`A/\ell_0^2` = 5, 10, 20
    (with :math:`z^4 = A/\ell_0^2`, ERRATA 17).  Topologies A and B give the
    same mass (their :math:`\|t_3\|` is the same).

    Parameters
    ----------
    rings : int or array_like of int
        :math:`n_r \ge 1`.
    area_ratio : float or array_like
        :math:`A/\ell_0^2 > 0`.
    eps : float or array_like
        :math:`\epsilon \ge 0`.

    Returns
    -------
    PrismMassRatio
    """
    nr = np.asarray(_check_rings(rings))
    n = 1 + 3 * nr * (nr - 1)
    return plate_mass_ratio(n, area_ratio, eps, xi=plate_area_factor(nr))


def plate_unit_radius(rings: int, area_ratio: float, length: float = 1.0) -> float:
    r"""Radius of the prisms of a hexagonal plate covering :math:`A`, from (3.62) (book line 2367).

    .. math:: r = \sqrt{\frac{A}{\xi(n_r)\, n\,\pi}},\qquad A = (A/\ell_0^2)\,\ell_0^2,

    n of (3.64), :math:`\xi` of (3.65).  The book's unit area is :math:`\pi r^2`
    here but :math:`a = 3r^2\cos(\pi/6)` in (3.65) (book line 2393), so the
    hexagon of radius R that (3.65) describes covers
    :math:`(3\sqrt3/2)/\pi \approx 0.83` of A; the design follows (3.62) as
    Example 3.18 does.

    Parameters
    ----------
    rings : int
        :math:`n_r \ge 1`.
    area_ratio : float
        :math:`A/\ell_0^2 > 0`.
    length : float
        Plate thickness :math:`\ell_0` = prism height (m).

    Returns
    -------
    float
        r (m).
    """
    nr = check_int("rings", rings, 1, "the number of rings of a hexagonal plate")
    ar = check_real("area_ratio", area_ratio, low=0.0, low_open=True,
                    hint="the plate area over its thickness squared, A/l0^2 > 0")
    l0 = check_positive("length", length, "the plate thickness l0, m")
    n = hexagonal_plate_units(nr)
    return float(np.sqrt(ar * l0**2 / (plate_area_factor(nr) * n * np.pi)))


def _check_design_rings(rings: Any, name: str = "rings") -> int:
    return check_int(name, rings, 2, "rings of a hexagonal plate; (3.65) defines xi for n_r > 1, "
                     "a single prism is the design family prism")


def plate_mass_ratios(area_ratio: float, eps: float, *, rings_max: int | None = None
                      ) -> ComplexityCurve:
    r"""The curve :math:`\mu(n_r)`, :math:`n_r = 2..` ``rings_max``, of Example 3.18 (Fig. 3.42).

    (3.62)-(3.63) with n of (3.64) and :math:`\xi` of (3.65)
    (:func:`hexagonal_plate_mass_ratio`), and its integer optimum: 3, 4, 5 for
    :math:`A/\ell_0^2` = 5, 10, 20 at :math:`\epsilon = 0.05` (book line 2412).

    Parameters
    ----------
    area_ratio : float
        :math:`A/\ell_0^2 = z^4 > 0`.
    eps : float
        :math:`\epsilon \ge 0`.
    rings_max : int, optional
        Largest :math:`n_r`; default :math:`\max(12, 2\lceil\sqrt{n_c/3}\rceil + 2)`,
        :math:`n_c = 3(2+\sqrt3)z^4/(2\pi\xi_\infty)` the real minimiser of
        the bar mass (3.62) at the limit :math:`\xi_\infty` of (3.65).

    Returns
    -------
    ComplexityCurve
        Over :math:`n_r` (``n`` holds ring counts).
    """
    from ..formulas.complexity import optimal_complexity

    z4 = _area_ratio(area_ratio)
    e = check_eps(eps)
    if rings_max is None:
        n_c = 3 * (2 + np.sqrt(3.0)) * z4 / (2 * np.pi * PLATE_AREA_FACTOR_LIMIT)
        rings_max = max(12, 2 * int(np.ceil(np.sqrt(n_c / 3))) + 2)
    rings_max = _check_design_rings(rings_max, "rings_max")
    check_curve_points(rings_max, f"the plate's mass-ratio curve (area_ratio = {z4:g})",
                       "give a smaller area_ratio or rings")
    return optimal_complexity(lambda nr: hexagonal_plate_mass_ratio(nr, z4, e).total,
                              n_min=2, n_max=rings_max, formula="(3.62)-(3.65)")
