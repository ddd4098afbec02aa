r"""Closed forms of T-Bar units and self-similar T-Bar columns (Secs. 3.1-3.2).

A T-Bar unit (Fig. 3.3, book line 1471) replaces a bar of length
:math:`\ell_{i-1}` by two axial bars :math:`\ell_i = \ell_{i-1}/2`, N radial
bars :math:`\ell_{vi}` and 2N strings :math:`s_i` (N = 2 in the plane).  The
self-similar rule (Sec. 3.2.2, book line 1646):

.. math:: \ell_{i+1} = \tfrac12\ell_i,\qquad s_i = \ell_i/\cos\alpha_i,\qquad
          \ell_{vi} = \ell_i\tan\alpha_i .

Contents: the unit's lengths and forces (:func:`tbar_unit_lengths`,
:func:`tbar_unit_forces`); the angles of the constant-width column (3.22)
(:func:`constant_width_angles`, :func:`constant_width_levels`); the
yield-only volume of the unit (Sec. 3.1.1, :func:`tbar_yield_volume`); the
mass ratios (3.10) and (3.14)-(3.17) (:func:`tbar_unit_mass_ratio`,
:func:`tbar_mass_parts`, :func:`tbar_mass_ratio`), with N radial bars as
(3.27)-(3.29) print them (``printed=True``) or force-consistent (default,
ERRATA 12); the angle limits (:func:`tbar_angle_limit`); the member counts
(:func:`tbar_member_counts`); the two-load unit of Example 3.2
(:func:`tbar_two_load_forces`, :func:`tbar_two_load_bar_mass_ratio`, the bar
part of (3.13)); the stationary point (3.20)-(3.21)/(3.30)
(:func:`tbar_optimal_complexity`).  The constant-width column's mass, the
yield limit and the integer search over n are in
:mod:`tenseg.formulas.tbar_complexity`.  Angles are in radians.

Pure functions of numbers, below :mod:`tenseg.topologies` and
:mod:`tenseg.design`; :mod:`tenseg.design.tbar` exports every name.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import numpy as np

from ..errors import StructureError
from ..validation import (
    MAX_MAGNITUDE,
    check_angle,
    check_angles,
    check_case,
    check_counts,
    check_epsilon,
    check_int,
    check_positive,
    check_positive_values,
    check_radial_count,
    check_real,
)
from ._common import as_output

__all__ = ["PLANAR_ANGLE_LIMIT", "TBarComplexity", "TBarMassRatio", "TBarTwoLoadForces",
           "TBarUnitForces", "TBarUnitLengths", "constant_width_angles", "constant_width_levels",
           "tbar_angle_limit", "tbar_mass_parts", "tbar_mass_ratio", "tbar_member_counts",
           "tbar_optimal_complexity", "tbar_two_load_bar_mass_ratio", "tbar_two_load_forces",
           "tbar_unit_forces", "tbar_unit_lengths", "tbar_unit_mass_ratio", "tbar_yield_volume"]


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


#: Angle below which a planar T-Bar unit saves bar mass, 45 deg (book line 1596).
PLANAR_ANGLE_LIMIT = math.pi / 4


#: What the order n of a T-Bar counts (messages).
_ORDER = "order: number of T-Bar self-similar levels"


def _angles(name: str, value: Any, high: float = math.pi / 2, why: str = "") -> Any:
    """Angles (rad) in (0, high), a float or an array: :func:`tenseg.validation.check_angles`."""
    return check_angles(name, value, high, why or "string angle to the axis")


def _levels(n: Any) -> Any:
    """n >= 1 as an int, or an int64 array of them (a complexity curve)."""
    return check_counts("n", n, 1, _ORDER)


def _factors(N: int, printed: bool) -> tuple[float, float]:
    r"""(bar factor a, string factor b) of the radial bars and strings for N radial bars.

    Force-consistent: :math:`a = \sqrt{N/2}`, :math:`b = 1`; as (3.27)
    prints it: :math:`a = b = N/2` (ERRATA 12).  Both are 1 for N = 2.
    """
    N = check_radial_count(N)
    if printed:
        return N / 2.0, N / 2.0
    return math.sqrt(N / 2.0), 1.0


def tbar_angle_limit(N: int = 2, *, printed: bool = False) -> float:
    r"""Largest string angle for which a T-Bar saves bar mass (book lines 1596, 1858).

    :math:`\mu_{b1} < 1` requires :math:`a\tan^{5/2}\alpha < 1`: in the plane
    (N = 2, book line 1596) :math:`\alpha < 45^\circ`; with N radial bars
    (3.27) as printed (book line 1858, :math:`a = N/2`)

    .. math:: \tan\alpha < (2/N)^{2/5}\quad(40.374^\circ \text{ for } N = 3),

    and with the forces a built unit carries (:math:`a = \sqrt{N/2}`,
    ERRATA 12)

    .. math:: \tan\alpha < (2/N)^{1/5}\quad(42.68^\circ \text{ for } N = 3).

    Parameters
    ----------
    N : int
        Radial bars per unit, N >= 2.
    printed : bool
        The book's (3.27) instead of the force-consistent form.

    Returns
    -------
    float
        The limit angle (rad).
    """
    a, _ = _factors(N, printed)
    return math.atan(a ** -0.4)


def tbar_yield_volume(alpha: Any, t_hat: Any) -> Any:
    r"""Normalised material volume of a T-Bar unit sized by yield only (Sec. 3.1.1).

    Book lines 1501-1508, with (3.3)-(3.4) and :math:`J_0 = \ell_0 f(\ell_0)`:

    .. math:: \hat J = \frac{2\ell_1 f(\ell_1) + 2\ell_{v1}f(\ell_{v1}) + 4 s_1 t(s_1)}
                            {\ell_0 f(\ell_0)} = 1 + \frac{4\hat t(s_1)}{\cos\alpha_1},

    :math:`\hat t = t(s_1)/f(\ell_0)`.  :math:`\hat J \ge 1`: under yield a
    T-Bar unit never has less mass than the bar it replaces.

    Parameters
    ----------
    alpha : float or array_like
        :math:`\alpha_1` (rad), in :math:`(0, \pi/2)`.
    t_hat : float or array_like
        Normalised string tension :math:`\hat t(s_1) \ge 0`.

    Returns
    -------
    float or numpy.ndarray
        :math:`\hat J`, broadcast over ``alpha`` and ``t_hat``.
    """
    alpha = _angles("alpha", alpha)
    t = np.asarray(t_hat, dtype=float) if np.ndim(t_hat) else check_real(
        "t_hat", t_hat, low=0.0, hint="normalised string tension t(s_1)/f(l0)")
    if np.ndim(t) and not np.all(np.isfinite(t) & (t >= 0)):
        raise StructureError(f"t_hat must be >= 0 (normalised string tension); got {t_hat!r}")
    out = 1.0 + 4.0 * t / np.cos(alpha)
    return as_output(out)


class TBarMassRatio(NamedTuple):
    r"""Mass of a T-Bar of order n over the bar it replaces, :math:`m(\ell_0) = c_b\ell_0^2\sqrt f`.

    ``axial`` (the :math:`2^n` bars :math:`\ell_n`, (3.14)), ``radial`` (the
    bars :math:`\ell_{vi}`, (3.15)), ``strings`` and ``total`` (3.16); each a
    float, or an array over n for a constant angle.
    """

    axial: Any
    radial: Any
    strings: Any
    total: Any

    @property
    def bars(self) -> Any:
        """Bar mass ratio :math:`\\mu_b`: axial plus radial."""
        return self.axial + self.radial


def tbar_mass_parts(n: Any, alpha: Any, eps: float, *, N: int = 2,
                    printed: bool = False) -> TBarMassRatio:
    r"""Mass ratio of a T-Bar of order n by member family, (3.14)-(3.17) and (3.27)-(3.29).

    Members sized by the larger force of the loaded and the unloaded case:
    axial bars by buckling under :math:`f(\ell_0)`, radial bars by buckling
    and strings by yield under the prestress of their level (book lines
    1646-1697).  With :math:`\tau_i = \tan^{5/2}\alpha_i`:

    .. math:: \mu_n = \frac{1}{2^n} + a\sum_{i=1}^n \frac{\tan^{5/2}\alpha_i}{2^i}
              + b\,\epsilon\sum_{i=1}^n (1 + \tan^2\alpha_i)

    and for :math:`\alpha_i = \alpha` ((3.17), book line 1697; (3.29), line 1863)

    .. math:: \mu_n = 2^{-n} + a\tan^{5/2}\alpha\,(1 - 2^{-n}) + b\,n\epsilon(1 + \tan^2\alpha).

    In the plane (N = 2) :math:`a = b = 1`: (3.16)/(3.17).  With N radial
    bars the book's (3.27)/(3.29) take :math:`a = b = N/2` (``printed=True``):
    the planar member forces times N/2 members.  A built unit in equilibrium
    carries :math:`\bar f(\ell_v) = 2 f\tan\alpha/N` and
    :math:`\bar t = f/(N\cos\alpha)` (:func:`tbar_unit_forces`), giving
    :math:`a = \sqrt{N/2}` and :math:`b = 1` (default; ERRATA 12).

    Parameters
    ----------
    n : int or array_like of int
        Order, n >= 1; an array of orders needs a constant ``alpha``.
    alpha : float or array_like
        One angle for all levels (rad), or n angles :math:`\alpha_1..\alpha_n`;
        each in :math:`(0, \pi/2)`.
    eps : float
        :math:`\epsilon` of (3.11), >= 0.
    N : int
        Radial bars per unit (2 planar).
    printed : bool
        Use the book's (3.27) for N > 2.

    Returns
    -------
    TBarMassRatio
    """
    n = _levels(n)
    eps = check_epsilon(eps)
    a, b = _factors(N, printed)
    if np.ndim(alpha) == 0:
        alpha = _angles("alpha", alpha)
        t = math.tan(alpha)
        half = np.exp2(-np.asarray(n, dtype=float))
        axial, radial, strings = half, a * t**2.5 * (1.0 - half), b * n * eps * (1.0 + t * t)
        if np.ndim(n) == 0:
            axial, radial, strings = float(axial), float(radial), float(strings)
    else:
        if np.ndim(n):
            raise StructureError("n must be one integer when alpha gives an angle per level")
        alphas = _angles("alpha", alpha)
        if alphas.shape != (n,):
            raise StructureError(f"alpha has {alphas.size} angles; n = {n} levels need {n} "
                                 "(one per level) or one for all")
        t = np.tan(alphas)
        i = np.arange(1, n + 1)
        axial = 2.0**-n
        radial = a * float(np.sum(t**2.5 * np.exp2(-i)))
        strings = b * eps * float(np.sum(1.0 + t * t))
    return TBarMassRatio(axial, radial, strings, axial + radial + strings)


def tbar_mass_ratio(n: Any, alpha: Any, eps: float, *, N: int = 2, printed: bool = False) -> Any:
    r"""Mass ratio :math:`\mu_n = m_n/m(\ell_0)` of a T-Bar of order n, (3.16)-(3.17), (3.27).

    The ``total`` of :func:`tbar_mass_parts` (same arguments):

    .. math:: \mu_n = 2^{-n} + a\sum_{i=1}^n 2^{-i}\tan^{5/2}\alpha_i
              + b\,\epsilon\sum_{i=1}^n (1 + \tan^2\alpha_i),

    :math:`a = b = 1` in the plane, :math:`a = \sqrt{N/2}, b = 1` for N
    radial bars in equilibrium, :math:`a = b = N/2` as (3.27) prints it
    (``printed=True``, ERRATA 12).  Example 3.3 (book line 1726):
    :math:`\tan\alpha = 0.25`, :math:`\epsilon = 0.001` give
    :math:`\mu_6 = 0.0528`.
    """
    return tbar_mass_parts(n, alpha, eps, N=N, printed=printed).total


def tbar_unit_mass_ratio(alpha: Any, eps: float = 0.0, *, N: int = 2,
                         printed: bool = False) -> Any:
    r"""Mass ratio :math:`\mu_1` of one T-Bar unit, (3.10) (book line 1606), vectorised over alpha.

    .. math:: \mu_1 = \tfrac12\left[a\tan^{5/2}\alpha_1 + 1\right]
              + b\,\epsilon(1 + \tan^2\alpha_1),

    with ``eps = 0`` the bar mass ratio :math:`\mu_{b1}` (book line 1594),
    below 1 iff :math:`\alpha_1` < :func:`tbar_angle_limit` (45 deg in the
    plane).  :math:`a, b` as in :func:`tbar_mass_ratio`.  Example 3.1 (book
    line 1624): :math:`\tan\alpha_1 = 0.25`, :math:`\epsilon = 0.001` give
    :math:`\mu_1 = 0.517`.

    Parameters
    ----------
    alpha : float or array_like
        :math:`\alpha_1` (rad), in :math:`(0, \pi/2)`.
    eps : float
        :math:`\epsilon` of (3.11), >= 0.
    N : int
    printed : bool
        As in :func:`tbar_mass_ratio`.

    Returns
    -------
    float or numpy.ndarray
        Shaped like ``alpha``.
    """
    alpha = _angles("alpha", alpha)
    eps = check_epsilon(eps)
    a, b = _factors(N, printed)
    t = np.tan(alpha)
    out = 0.5 * (a * t**2.5 + 1.0) + b * eps * (1.0 + t * t)
    return as_output(out)


class TBarComplexity(NamedTuple):
    r"""Optimal complexity of a constant-angle T-Bar from setting :math:`d\mu_n/dn = 0`.

    ``continuous``: the real :math:`n^*` of (3.20)/(3.30); ``floor``: (3.21),
    :math:`\lfloor n^*\rfloor` (may be < 1: no iteration pays);
    ``mass_ratio``: :math:`\mu_{n^*}` at the real :math:`n^*` (book line 1872),
    a lower bound of every integer :math:`\mu_n`.
    """

    continuous: float
    floor: int
    mass_ratio: float


def tbar_optimal_complexity(alpha: float, eps: float, *, N: int = 2,
                            printed: bool = False) -> TBarComplexity:
    r"""The stationary point of (3.17)/(3.29) in n: (3.20), (3.21), (3.30) and :math:`\mu_{n^*}`.

    Setting :math:`d\mu_n/dn = 0` in
    :math:`\mu_n = 2^{-n}(1 - a\tau) + a\tau + b\,n\epsilon c`,
    :math:`\tau = \tan^{5/2}\alpha`, :math:`c = 1 + \tan^2\alpha`
    (book lines 1711-1722, 1866-1872):

    .. math:: 2^{n^*} = \frac{\ln 2\,(1 - a\tau)}{b\,\epsilon c},\qquad
              n^* = \left\lfloor \frac{\ln[\ln 2\,(1 - a\tau)] - \ln[b\,\epsilon c]}{\ln 2}
              \right\rfloor,

    .. math:: \mu_{n^*} = a\tau + \frac{b\,\epsilon c}{\ln 2}\left[1 + \ln 2^{n^*}\right].

    Planar: :math:`a = b = 1`, (3.20)-(3.21).  ``printed=True``:
    :math:`a = b = N/2`, the book's (3.30) and :math:`\mu_{n^*}^N` (whose
    printed exponents are garbled, ERRATA 13); default force-consistent
    :math:`a = \sqrt{N/2}, b = 1` (ERRATA 12).  Example 3.4 (book line
    1730): :math:`\tan\alpha = 0.25`, :math:`\epsilon = 0.001` give
    :math:`n^* = 9`.  :math:`\mu_n` is convex in n, so the integer optimum is
    :math:`\lfloor n^*\rfloor` or :math:`\lceil n^*\rceil`:
    :func:`tbar_complexity` searches it.

    Parameters
    ----------
    alpha : float
        Angle (rad) below :func:`tbar_angle_limit`: beyond it mass only grows
        with n and there is no stationary point.
    eps : float
        :math:`\epsilon > 0`.
    N : int
    printed : bool

    Returns
    -------
    TBarComplexity
    """
    a, b = _factors(N, printed)
    limit = tbar_angle_limit(N, printed=printed)
    alpha = _angles("alpha", alpha, limit,
                    f"a T-Bar with N = {N} saves mass only below this angle (tbar_angle_limit)")
    eps = check_epsilon(eps, positive=True)
    tau, c = math.tan(alpha) ** 2.5, 1.0 + math.tan(alpha) ** 2
    power = math.log(2.0) * (1.0 - a * tau) / (b * eps * c)
    n_star = math.log2(power)
    mu = a * tau + b * eps * c / math.log(2.0) * (1.0 + math.log(power))
    return TBarComplexity(n_star, math.floor(n_star), mu)


def tbar_member_counts(n: int, N: int = 2) -> dict[str, int]:
    r"""Members of a T-Bar of order n with N radial bars per unit (Sec. 3.2.2, book line 1657).

    :math:`2^n` axial bars, :math:`N(2^n - 1)` radial bars (:math:`\sum 2^i`
    in the plane), :math:`2N(2^n - 1)` strings.  The "q = 3 (2^n) - 2
    components" of book line 1724 counts the bars only; the sum printed
    beside it, :math:`2^n + \sum_{i=1}^n (2^i + 2^{i+1})`, is all members,
    :math:`7\cdot 2^n - 6` in the plane (442 for n = 6, ERRATA 9).

    Returns
    -------
    dict
        ``axial``, ``radial``, ``bars``, ``strings``, ``members``.
    """
    n = check_int("n", n, 1, _ORDER)
    N = check_radial_count(N)
    units = 2**n - 1
    counts = {"axial": 2**n, "radial": N * units, "strings": 2 * N * units}
    counts["bars"] = counts["axial"] + counts["radial"]
    counts["members"] = counts["bars"] + counts["strings"]
    return counts


class TBarTwoLoadForces(NamedTuple):
    r"""Member forces (N, magnitudes) of the T-Bar unit under both loads of Example 3.2.

    ``axial`` :math:`f(\ell_1)` (both halves), ``radial`` :math:`f(\ell_{v1})`
    (both radial bars), ``lower_string`` :math:`t` of the two strings on the
    side away from :math:`f_1`, ``upper_string`` (0: slack), ``reaction`` the
    upward support force at each end node.
    """

    axial: float
    radial: float
    lower_string: float
    upper_string: float
    reaction: float


def tbar_two_load_forces(alpha: float, f0: float = 1.0, zeta: float = 0.0) -> TBarTwoLoadForces:
    r"""Forces of the planar T-Bar unit under :math:`f_0` along and :math:`f_1` across it (Ex. 3.2).

    Example 3.2 (book line 1628): besides the end loads :math:`f_0`, a force
    :math:`f_1 = \zeta f_0` pushes the upper tip towards the axis; the two
    upper strings are slack.  The ends rest on supports that carry
    :math:`f_1/2` each.  Equilibrium of the lower tip, the centre and an end
    node gives

    .. math:: t = \frac{f_1}{2\sin\alpha},\qquad f(\ell_{v1}) = f_1,\qquad
              f(\ell_1) = f_0 + t\cos\alpha = f_0\left(1 + \frac{\zeta}{2\tan\alpha}\right).

    Parameters
    ----------
    alpha : float
        :math:`\alpha_1` (rad), in :math:`(0, \pi/2)`.
    f0 : float
        Axial load (N), > 0.
    zeta : float
        :math:`\zeta = f_1/f_0 \ge 0`.

    Returns
    -------
    TBarTwoLoadForces
    """
    alpha = _angles("alpha", alpha)
    f0 = check_positive("f0", f0, "the axial compressive load, N")
    zeta = check_real("zeta", zeta, low=0.0, hint="zeta = f1/f0, the side load ratio")
    f1 = zeta * f0
    t = f1 / (2.0 * math.sin(alpha))
    return TBarTwoLoadForces(f0 + t * math.cos(alpha), f1, t, 0.0, 0.5 * f1)


def tbar_two_load_bar_mass_ratio(alpha: Any, zeta: Any, *, with_prestress: bool = False) -> Any:
    r"""Bar part of (3.13): bar mass of the T-Bar unit under :math:`f_0` and :math:`f_1` (Ex. 3.2).

    Book line 1632.  Sizing the bars of :func:`tbar_two_load_forces` by
    buckling, (3.7), over :math:`m(\ell_0) = c_b\ell_0^2\sqrt{f_0}`:

    .. math:: \mu_{b1}(f_0, f_1) = \frac12\left[\sqrt{1 + \frac{\zeta}{2\tan\alpha}}
              + \tan^2\alpha\,\sqrt{\zeta}\right],

    the bar terms of (3.13), whose "ζ/2 tan α" must be read
    :math:`\zeta/(2\tan\alpha)` (the axial bars take the horizontal part of
    the lower strings' pull).  (3.13) sizes the radial bars by this case
    alone; ``with_prestress=True`` sizes them by the larger of it and the
    unloaded case, :math:`\max(\zeta, \tan\alpha) f_0`.  The string term of
    (3.13), :math:`\tfrac12\epsilon(1 + \tan^2\alpha)(1 + 2\zeta)`, follows
    from no set of string forces we could find (ERRATA 13): the lower strings
    carry :math:`f_1/(2\sin\alpha)`, the upper ones nothing, and the prestress
    case :math:`f_0/(2\cos\alpha)`; so only the bar part is returned.

    Parameters
    ----------
    alpha : float or array_like
        :math:`\alpha` (rad), in :math:`(0, \pi/2)`.
    zeta : float or array_like
        :math:`f_1/f_0 \ge 0`.
    with_prestress : bool

    Returns
    -------
    float or numpy.ndarray
        Broadcast over ``alpha`` and ``zeta``.
    """
    alpha = _angles("alpha", alpha)
    z = np.asarray(zeta, dtype=float) if np.ndim(zeta) else check_real(
        "zeta", zeta, low=0.0, hint="zeta = f1/f0, the side load ratio")
    if np.ndim(z) and not np.all(np.isfinite(z) & (z >= 0)):
        raise StructureError(f"zeta must be >= 0 (zeta = f1/f0); got {zeta!r}")
    t = np.tan(alpha)
    radial = np.maximum(z, t) if with_prestress else z
    out = 0.5 * (np.sqrt(1.0 + z / (2.0 * t)) + t * t * np.sqrt(radial))
    return as_output(out)
