r"""Closed forms of D-Bar units and self-similar D-Bar columns (Sec. 3.3).

A D-Bar unit (Fig. 3.4, book line 1475) replaces a bar of length
:math:`\ell_{i-1}` by 2N bars :math:`\ell_i` from its ends to N side nodes,
axial strings :math:`s_i` and lateral strings :math:`s_{vi}` (N = 2 in the
plane; a ring of N strings in space, Sec. 3.3.4).

* geometry and forces: (3.31), (3.32), (3.38);
* yield volume of the unit (3.5), mass ratios (3.35)-(3.37), (3.40),
  (3.41), (3.46), (3.47), the angle limits (book lines 1910, 2070);
* optimal complexity: the stationary point (3.42)-(3.43) with ERRATA 13
  and the true integer search; the yield limit (3.44)-(3.45).

Masses are over :math:`m(\ell_0) = c_b\ell_0^2\sqrt{f(\ell_0)}`, the bar of
the same length and buckling load (3.7); :math:`\epsilon` is (3.11).

Pure functions of numbers, below :mod:`tenseg.topologies` and
:mod:`tenseg.design`; :mod:`tenseg.design.dbar` exports every name.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import numpy as np

from ..errors import StructureError
from ..materials import STEEL, Material, check_material
from ..validation import (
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
from ._common import as_output, yield_cap
from .complexity import ComplexityCurve, optimal_complexity

__all__ = ["DBarComplexity", "DBarMassRatio", "DBarUnitForces", "DBarUnitLengths",
           "dbar_angle_limit", "dbar_bar_force_ratio", "dbar_complexity", "dbar_mass_parts",
           "dbar_mass_ratio", "dbar_mass_ratio_levels", "dbar_optimal_complexity",
           "dbar_unit_forces", "dbar_unit_lengths", "dbar_unit_mass_ratio", "dbar_yield_limit",
           "dbar_yield_volume"]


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


def dbar_bar_force_ratio(alphas: Any, *, N: int = 2) -> float:
    r"""Force in the bars of the last level of a D-Bar of order n, (3.38) (book line 1950).

    .. math:: \frac{f(\ell_n)}{f(\ell_0)} = \frac{1}{\prod_{i=1}^n N\cos\alpha_i}

    (printed for N = 2; Sec. 3.3.4 gives :math:`(N\cos\alpha)^{-n}` for
    constant angles).

    Parameters
    ----------
    alphas : float or sequence of float
        Bar angles :math:`\alpha_1, \dots, \alpha_n` (rad), each in
        :math:`(0, \pi/2)`.
    N : int
        Bars at each loaded node.

    Returns
    -------
    float
    """
    a = [check_angle(f"alphas[{k}]", x) for k, x in enumerate(np.atleast_1d(alphas))]
    N = check_radial_count(N)
    return float(np.prod(1.0 / (N * np.cos(a))))


def _angles(name: str, value: Any, high: float = math.pi / 2, why: str = "") -> Any:
    """Angles (rad) in (0, high), a float or an array: :func:`tenseg.validation.check_angles`."""
    return check_angles(name, value, high, why or "bar angle to the axis")


def _orders(n: Any, minimum: int = 0, what: str = "order: number of D-Bar self-similar levels"
            ) -> Any:
    """n >= minimum as an int, or an int64 array of them (a complexity curve)."""
    return check_counts("n", n, minimum, what)


def dbar_angle_limit(N: int = 2) -> float:
    r"""Largest bar angle for which a D-Bar unit saves bar mass (book lines 1910, 2070).

    The bar mass ratio of one unit, (3.35) and (3.47), is
    :math:`\sqrt{N/(4\cos^5\alpha)}`; it is below 1 when

    .. math:: \cos^5\alpha > N/4:\qquad \alpha < 29.477^\circ\ (N = 2),\qquad
              \alpha < 19.250^\circ\ (N = 3),

    the book's "α_1 < 29.477°" (line 1910) and "4 cos^5 α > 3, α < 19.25°"
    (line 2070).  For N >= 4 no angle saves mass (the limit is 0): the 2N
    bars of length :math:`\ell_0/(2\cos\alpha)` weigh at least as much as
    the bar they replace.

    Parameters
    ----------
    N : int
        Bars at each loaded node, N >= 2.

    Returns
    -------
    float
        The limit angle (rad); 0.0 when N >= 4.
    """
    N = check_radial_count(N)
    return math.acos((N / 4.0) ** 0.2) if N < 4 else 0.0


def dbar_yield_volume(alpha: Any, t_hat: Any = 0.0) -> Any:
    r"""Normalised volume :math:`\hat J` of a D-Bar unit sized by yield, (3.5) (book line 1510).

    With every member sized by yield of one material the mass is
    :math:`c\,J`, :math:`J = \sum_i \ell_i f(\ell_i)` (3.3).  The unit's
    equilibrium (3.5), :math:`2\cos\alpha f(\ell_1) = f(\ell_0) + t(s_1)`,
    :math:`t(s_{v1}) = 2\sin\alpha f(\ell_1)`, gives, over
    :math:`J_0 = \ell_0 f(\ell_0)`,

    .. math:: \hat J = \frac{4\ell_1 f(\ell_1) + 2 s_{v1}t(s_{v1}) + 2 s_1 t(s_1)}
              {\ell_0 f(\ell_0)} = 1 + 2\tan^2\alpha + \frac{2\hat t(s_1)}{\cos^2\alpha}
              \ \ge 1,

    :math:`\hat t(s_1) = t(s_1)/f(\ell_0)`: under yield the single bar is
    lighter than any D-Bar unit.

    Parameters
    ----------
    alpha : float or array_like
        Bar angle (rad), in :math:`(0, \pi/2)`.
    t_hat : float or array_like
        :math:`\hat t(s_1) \ge 0`.

    Returns
    -------
    float or numpy.ndarray
        :math:`\hat J`, broadcast over the inputs.
    """
    a = _angles("alpha", alpha)
    t: Any
    if np.ndim(t_hat) == 0:
        t = check_real("t_hat", t_hat, low=0.0, hint="t(s_1) / f(l0), >= 0")
    else:
        t = np.asarray(t_hat, dtype=float)
        if not np.all(np.isfinite(t) & (t >= 0)):
            raise StructureError(f"t_hat must be numbers >= 0 (t(s_1) / f(l0)); got {t_hat!r}")
    c = np.cos(a)
    out = 1.0 + 2.0 * np.tan(a) ** 2 + 2.0 * t / c**2
    return as_output(out)


class DBarMassRatio(NamedTuple):
    r"""The mass ratio :math:`\mu_n` of a D-Bar split into bars and strings (3.40)-(3.46).

    Each is a float, or an array shaped like the broadcast inputs.
    """

    bars: Any
    strings: Any
    total: Any


def dbar_mass_parts(n: Any, alpha: Any, eps: float, *, N: int = 2) -> DBarMassRatio:
    r"""Bar and string parts of :math:`\mu_n` at a constant angle, (3.41) and (3.46).

    Book lines 1967-1975 (planar) and 2056 (N bars per node):

    .. math:: \mu_n^N = \left(\frac{N}{4\cos^5\alpha}\right)^{n/2}
              + \epsilon\,\frac{\cos^{-2n}\alpha - 1}{\sin^2\alpha}.

    The bar part: :math:`(2N)^n` bars of length :math:`\ell_0/(2\cos\alpha)^n`
    carrying :math:`f(\ell_0)/(N\cos\alpha)^n`, each of mass
    :math:`c_b\ell^2\sqrt f` (3.7), over :math:`m(\ell_0) = c_b\ell_0^2\sqrt{f(\ell_0)}`.
    The string part: every unit of level i (there are :math:`(2N)^{i-1}`)
    has axial strings sized by the prestress :math:`\bar t(s_i) = f(\ell_{i-1})`
    (total length :math:`\ell_{i-1}`) and lateral strings whose length times
    tension is :math:`\ell_{i-1} f(\ell_{i-1})\tan^2\alpha` (planar: two
    halves :math:`s_{vi} = \ell_i\sin\alpha` at :math:`2 f(\ell_i)\sin\alpha`;
    spatial: a ring of N, whose :math:`\sin(\pi/N)` cancels, ERRATA 14), so
    level i weighs :math:`\epsilon\sec^2\alpha\,\sec^{2(i-1)}\alpha\,m(\ell_0)`
    for every N; the geometric sum (3.18) gives the closed form.  n = 0 is
    the single bar, :math:`\mu_0 = 1`.

    Parameters
    ----------
    n : int or array_like of int
        Order(s), n >= 0.
    alpha : float or array_like
        Bar angle of every level (rad), in :math:`(0, \pi/2)`.
    eps : float
        :math:`\epsilon \ge 0` of (3.11) (0 drops the strings).
    N : int
        Bars at each loaded node: 2 planar, >= 3 spatial.

    Returns
    -------
    DBarMassRatio
    """
    n = _orders(n)
    a = _angles("alpha", alpha)
    eps = check_epsilon(eps)
    N = check_radial_count(N)
    c = np.cos(a)
    nn = np.asarray(n, dtype=float)
    bars = (N / (4.0 * c**5)) ** (nn / 2.0)
    # expm1 keeps the string part accurate for small angles, where cos^-2n - 1 ~ n a^2
    strings = eps * np.expm1(-2.0 * nn * np.log(c)) / np.sin(a) ** 2
    total = bars + strings
    if np.ndim(total) == 0:
        return DBarMassRatio(float(bars), float(strings), float(total))
    return DBarMassRatio(bars, strings, total)


def dbar_mass_ratio(n: Any, alpha: Any, eps: float, *, N: int = 2) -> Any:
    r"""Mass ratio :math:`\mu_n = m_n/m(\ell_0)` of a D-Bar at a constant angle, (3.41), (3.46).

    .. math:: \mu_n^N = \left(\frac{N}{4\cos^5\alpha}\right)^{n/2}
              + \epsilon\,\frac{\cos^{-2n}\alpha - 1}{\sin^2\alpha}

    (book lines 1975 and 2056; :func:`dbar_mass_parts` has the derivation).
    n = 1 is the unit, (3.37) and (3.47).  Example 3.10 (book line 1941):
    :math:`\epsilon = 0.001`, :math:`\alpha = 10^\circ` give
    :math:`\mu_1 = 0.7357` (printed "0.73").

    Parameters
    ----------
    n : int or array_like of int
        Order(s), n >= 0 (0: the bar itself).
    alpha : float or array_like
        Bar angle (rad), in :math:`(0, \pi/2)`.
    eps : float
        :math:`\epsilon \ge 0`.
    N : int
        Bars per loaded node.

    Returns
    -------
    float or numpy.ndarray
    """
    return dbar_mass_parts(n, alpha, eps, N=N).total


def dbar_unit_mass_ratio(alpha: Any, eps: float = 0.0, *, N: int = 2) -> Any:
    r"""Mass ratio of one D-Bar unit, (3.35)-(3.37) and (3.47) (book lines 1905-1930, 2062).

    .. math:: \mu_1 = \left(\frac{N}{4\cos^5\alpha}\right)^{1/2}
              + \epsilon(1 + \tan^2\alpha),

    planar :math:`(2\cos^5\alpha)^{-1/2} + \epsilon(1 + \tan^2\alpha)` (3.37).
    The bar part is at least :math:`1/\sqrt2` (N = 2) and below 1 only for
    :math:`\alpha <` :func:`dbar_angle_limit`; with eps = 0 this is the
    bar mass ratio (3.35).  Figure 3.19 plots it over :math:`\alpha` for
    several :math:`\epsilon`.

    Parameters
    ----------
    alpha : float or array_like
        Bar angle (rad), in :math:`(0, \pi/2)`.
    eps : float
        :math:`\epsilon \ge 0` (0: bars only, (3.35)).
    N : int
        Bars per loaded node.

    Returns
    -------
    float or numpy.ndarray
    """
    return dbar_mass_parts(1, alpha, eps, N=N).total


def dbar_mass_ratio_levels(alphas: Any, eps: float, *, N: int = 2) -> float:
    r"""Mass ratio of a D-Bar whose levels have their own angles :math:`\alpha_i`, (3.40).

    Book line 1963, with :math:`P_i = \prod_{k=1}^{i}(N\cos\alpha_k)` and
    :math:`Q_i = \prod_{k=1}^{i}(2\cos\alpha_k)`:

    .. math:: \mu_n = (2N)^n\,Q_n^{-2}P_n^{-1/2}
              + \epsilon\sum_{i=1}^n \frac{(2N)^{i-1}(1 + \tan^2\alpha_i)}{Q_{i-1}P_{i-1}},

    which for N = 2 is the printed
    :math:`2^{2n}Q_n^{-5/2} + \epsilon\sum_i 2^{2i-2}(1+\tan^2\alpha_i)/Q_{i-1}^2`.
    Level i's units replace bars of length :math:`\ell_0/Q_{i-1}` carrying
    :math:`f(\ell_0)/P_{i-1}`.

    Parameters
    ----------
    alphas : sequence of float
        :math:`\alpha_1, \dots, \alpha_n` (rad), each in :math:`(0, \pi/2)`.
    eps : float
        :math:`\epsilon \ge 0`.
    N : int
        Bars per loaded node.

    Returns
    -------
    float
    """
    a = np.atleast_1d(_angles("alphas", np.atleast_1d(np.asarray(alphas, dtype=float))))
    if a.ndim != 1:
        raise StructureError(f"alphas must be one angle per level (a 1-D sequence); got shape "
                             f"{a.shape}")
    eps = check_epsilon(eps)
    N = check_radial_count(N)
    c = np.cos(a)
    n = a.size
    P = np.concatenate([[1.0], np.cumprod(N * c)])
    Q = np.concatenate([[1.0], np.cumprod(2 * c)])
    units = (2.0 * N) ** np.arange(n)
    bars = (2.0 * N) ** n / (Q[n] ** 2 * math.sqrt(P[n]))
    strings = eps * float(np.sum(units * (1.0 + np.tan(a) ** 2) / (Q[:-1] * P[:-1])))
    return float(bars + strings)


class DBarComplexity(NamedTuple):
    r"""The stationary complexity of (3.42), its floor (3.43) and :math:`\mu` there."""

    continuous: float
    floor: int
    mass_ratio: float


def dbar_optimal_complexity(alpha: float, eps: float, *, N: int = 2,
                            printed: bool = False) -> DBarComplexity:
    r"""The stationary point of (3.41)/(3.46) in n: (3.42) and (3.43), with ERRATA 13.

    Setting :math:`d\mu_n/dn = 0` in (3.46) (book lines 1983-1991),
    :math:`B^n\ln B = 2\epsilon\ln(\cos\alpha)\cos^{-2n}\alpha/\sin^2\alpha` with
    :math:`B = \sqrt{N/(4\cos^5\alpha)}`, gives

    .. math:: \left(\sqrt{\frac{N}{4\cos\alpha}}\right)^{n^*}
              = \frac{-4\epsilon\ln\cos\alpha}{\sin^2\alpha\,[\ln(4/N) + 5\ln\cos\alpha]},
              \qquad n^* = \left\lfloor\frac{\ln(\mathrm{rhs})}
              {\ln\sqrt{N/(4\cos\alpha)}}\right\rfloor ,

    for N = 2 the book's :math:`(1/\sqrt{2\cos\alpha})^{n^*}` and
    :math:`\ln 2 + 5\ln\cos\alpha`.  The book prints :math:`\sin^2\alpha` in
    the numerator (3.42)-(3.43); it belongs in the denominator (ERRATA 13),
    ``printed=True`` evaluates the misprint.  Example 3.12 (book line 2010,
    :math:`\epsilon = 0.05`): :math:`n^* = 5.32, 4.05, 2.03` for
    :math:`\alpha = 10, 20, 25^\circ`, floors 5, 4, 2 (the book prints 4, 4,
    3, which no :math:`\epsilon` reproduces).  The floor need not be the
    integer optimum (it is the floor or the ceiling): :func:`dbar_complexity`
    searches it.  A negative floor means n = 0, the bar itself.

    Parameters
    ----------
    alpha : float
        Bar angle (rad), below :func:`dbar_angle_limit`: beyond it the bar
        mass grows with n and there is no stationary point.
    eps : float
        :math:`\epsilon > 0`.
    N : int
        Bars per loaded node (2 or 3: for N >= 4 no angle saves mass).
    printed : bool
        Evaluate the printed (3.42) (sin^2 in the numerator).

    Returns
    -------
    DBarComplexity
        ``continuous`` :math:`n^*` (real), ``floor`` (clipped at 0) and
        ``mass_ratio`` :math:`\mu` at the floor.
    """
    N = check_radial_count(N)
    limit = dbar_angle_limit(N)
    if limit == 0.0:
        raise StructureError(f"N = {N}: no bar angle lets a D-Bar with N >= 4 bars per node "
                             "save mass (cos^5 alpha > N/4 is impossible), so (3.42) has no "
                             "solution; use N = 2 or 3")
    a = _angles("alpha", alpha, limit,
                f"beyond the angle limit of (3.35)/(3.47) the bar mass grows with n and (3.42) "
                f"has no solution (N = {N})")
    eps = check_epsilon(eps, positive=True)
    c, s2 = math.cos(a), math.sin(a) ** 2
    trig = 1.0 / s2 if printed else s2
    rhs = -4.0 * eps * math.log(c) / (trig * (math.log(4.0 / N) + 5.0 * math.log(c)))
    base = math.log(math.sqrt(N / (4.0 * c)))
    n_star = math.log(rhs) / base
    floor = max(0, math.floor(n_star))
    return DBarComplexity(n_star, floor, float(dbar_mass_ratio(floor, a, eps, N=N)))


def dbar_yield_limit(alpha: float, f: float, length: float = 1.0, *, N: int = 2,
                     material: Material = STEEL) -> float:
    r"""The order at which the last level's bars yield before they buckle, (3.44)-(3.45).

    A bar sized for buckling (3.6) has the stress
    :math:`\sqrt{\pi E f}/(2\ell)`; it reaches the yield stress when
    :math:`f/\ell^2 = 4\sigma_b^2/(\pi E)` (book line 2022).  At level n,
    :math:`f(\ell_n)/\ell_n^2 = (f(\ell_0)/\ell_0^2)\,(4\cos\alpha/N)^n`, so

    .. math:: \left(\frac{4\cos\alpha}{N}\right)^{n} = \frac{4\sigma_b^2}{\pi E}
              \frac{\ell_0^2}{f(\ell_0)},

    for N = 2 the book's :math:`(2\cos\alpha)^n` (3.44).  Example 3.14 (book
    line 2030): steel, :math:`\alpha = \pi/18`, :math:`\ell_0^2/f(\ell_0) = 1`
    give :math:`n = 21.97` ("22", (3.45)).  For strings and bars of one
    material the right-hand side is :math:`\epsilon^{-2}`.  For
    :math:`n` above the limit (3.41) does not hold: the bars must be sized
    by yield.

    Parameters
    ----------
    alpha : float
        Bar angle (rad), in :math:`(0, \pi/2)`.
    f : float
        Design load :math:`f(\ell_0)` (N).
    length : float
        :math:`\ell_0` (m).
    N : int
        Bars per loaded node.
    material : Material
        The bars' material.

    Returns
    -------
    float
        The real order n (the last buckling-governed order is its floor); inf
        when :math:`4\cos\alpha \le N` (the level-n bars' buckling stress
        does not grow with n) and the original bar does not yield.
    """
    a = _angles("alpha", alpha)
    f = check_positive("f", f, "the compressive load f(l0), N")
    length = check_positive("length", length, "l0, m")
    N = check_radial_count(N)
    material = check_material("material", material)
    ratio = 4.0 * material.yield_strength**2 / (math.pi * material.youngs_modulus) \
        * length**2 / f
    growth = math.log(4.0 * math.cos(a) / N)
    if growth <= 0.0:
        return math.inf if ratio >= 1.0 else 0.0
    return math.log(ratio) / growth


def _yield_cap(yield_limit: float | None, n_min: int) -> tuple[int | None, str]:
    """limit_n and its reason from the real yield limit of (3.44)."""
    limit_n, reason, n_y = yield_cap(
        yield_limit, equation="(3.44)", members="the last level's bars", formula="(3.41)",
        section="Sec. 3.3.3", hint="the real order of (3.44) at which the bars yield, or inf")
    if n_y is not None and n_y < max(n_min, 1):
        # no D-Bar of the curve is buckling-governed: refuse rather than cap at the bar (n = 0)
        raise StructureError(
            f"yield_limit = {n_y:.4g}: the bars of every D-Bar order >= {max(n_min, 1)} yield "
            "before they buckle (3.44), so the buckling mass (3.41) never applies; lower the "
            "load (eps) or size the bars by yield")
    return limit_n, reason


def dbar_complexity(alpha: float, eps: float, *, N: int = 2, n_max: int | None = None,
                    n_min: int = 0, yield_limit: float | None = None) -> ComplexityCurve:
    r"""Mass ratio (3.41)/(3.46) over n = n_min..n_max and its true integer optimum.

    The book's (3.43) floors the stationary point of the smooth extension;
    this evaluates :math:`\mu_n` on every integer and returns the argmin
    (:func:`~tenseg.formulas.complexity.optimal_complexity`).  Example 3.12
    (book line 2010): :math:`\epsilon = 0.05` gives the optimum n = 5, 4, 2
    for :math:`\alpha = 10, 20, 25^\circ` (printed 4, 4, 3, ERRATA 13).
    With ``yield_limit`` (the real n of (3.44), :func:`dbar_yield_limit`) the
    optimum is searched on :math:`n \le \lfloor n_y\rfloor`: the optimal
    complexity is the smaller of the buckling optimum and the yield limit
    (Sec. 3.3.3).  n = 0 (the bar itself, :math:`\mu_0 = 1`) is the optimum
    when no D-Bar saves mass.

    Parameters
    ----------
    alpha : float
        Bar angle of every level (rad), in :math:`(0, \pi/2)`.
    eps : float
        :math:`\epsilon \ge 0`.
    N : int
        Bars per loaded node.
    n_max : int, optional
        Largest order evaluated (default: 12, or four past the stationary
        point when there is one).
    n_min : int
        Smallest order evaluated, >= 0.
    yield_limit : float, optional
        The real order of (3.44).

    Returns
    -------
    ComplexityCurve
    """
    a = _angles("alpha", alpha)
    eps = check_epsilon(eps)
    N = check_radial_count(N)
    n_min = check_int("n_min", n_min, 0, "the smallest D-Bar order searched")
    if n_max is None:
        guess = 0.0
        if eps > 0 and a < dbar_angle_limit(N):
            guess = dbar_optimal_complexity(a, eps, N=N).continuous
        n_max = max(12, n_min + 2, math.ceil(guess) + 4)
    n_max = check_int("n_max", n_max, n_min, f"the largest D-Bar order searched (>= n_min = "
                      f"{n_min})")
    limit_n, reason = _yield_cap(yield_limit, n_min)
    formula = "(3.41)" if N == 2 else "(3.46)"
    return optimal_complexity(lambda k: dbar_mass_ratio(k, a, eps, N=N), n_max=n_max,
                              n_min=n_min, limit_n=limit_n, limit_reason=reason,
                              formula=formula)
