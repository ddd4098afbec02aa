r"""T-Bar units and self-similar T-Bar columns: geometry, forces, mass and design (Secs. 3.1-3.2).

A T-Bar unit (Fig. 3.3, book line 1471) replaces a bar of length
:math:`\ell_{i-1}` by two axial bars :math:`\ell_i = \ell_{i-1}/2`, N radial
bars :math:`\ell_{vi}` and 2N strings :math:`s_i` (N = 2 in the plane).  The
self-similar rule (Sec. 3.2.2, book line 1646):

.. math:: \ell_{i+1} = \tfrac12\ell_i,\qquad s_i = \ell_i/\cos\alpha_i,\qquad
          \ell_{vi} = \ell_i\tan\alpha_i .

Contents: the yield-only volume of the unit (Sec. 3.1.1,
:func:`tbar_yield_volume`); the mass ratios (3.10) and (3.14)-(3.17)
(:func:`tbar_unit_mass_ratio`, :func:`tbar_mass_parts`,
:func:`tbar_mass_ratio`), with N radial bars as (3.27)-(3.29) print them
(``printed=True``) or force-consistent (default, ERRATA 12); the angle limits
(:func:`tbar_angle_limit`); the two-load unit of Example 3.2
(:func:`tbar_two_load_forces`, :func:`tbar_two_load_bar_mass_ratio`, the bar
part of (3.13)); the stationary point (3.20)-(3.21)/(3.30)
(:func:`tbar_optimal_complexity`) and the integer search
(:func:`tbar_complexity`); the constant-width column (3.22)-(3.23) and
Example 3.7 (:func:`constant_width_levels`, :func:`constant_width_phi`,
:func:`constant_width_mass_ratio`, :func:`constant_width_complexity`,
:func:`constant_width_bar_limit`); the yield limit (3.26)
(:func:`tbar_yield_limit`); the design (:func:`tbar_design`,
:func:`tbar_member_groups`) and its cross-validation against the built,
solved and sized structure (:func:`check_tbar`, registered as ``"tbar"``).
Angles are in radians except the ``alpha_deg`` options of the design and the
check.
"""

from __future__ import annotations

import math
from contextlib import nullcontext
from typing import Any, NamedTuple

import numpy as np

from ..errors import StructureError
from ..formulas.tbar import (
    TBarUnitForces,
    TBarUnitLengths,
    _aspect,
    constant_width_angles,
    constant_width_levels,
    tbar_unit_forces,
    tbar_unit_lengths,
)
from ..materials import STEEL, Material
from ..topologies.tbars import tbar as _generator
from ..validation import check_int, check_real
from ._checks import (
    DEG,
    check_angles,
    check_counts,
    check_epsilon,
    check_material,
    check_materials,
    check_positive,
    check_radial_count,
)
from ._common import (
    as_output,
    building,
    design_curve,
    design_load,
    member_group,
    reference_mass,
    yield_cap,
)
from .complexity import ComplexityCurve, optimal_complexity
from .family import Family
from .result import DesignResult, MemberGroup
from .verification import DesignCheck

__all__ = [
    "DEFAULT_ALPHA_DEG",
    "DEFAULT_EPS",
    "FAMILY",
    "MAX_BUILD_MEMBERS",
    "MAX_DESIGN_ORDER",
    "PLANAR_ANGLE_LIMIT",
    "TBarComplexity",
    "TBarMassRatio",
    "TBarTwoLoadForces",
    "TBarUnitForces",
    "TBarUnitLengths",
    "check_tbar",
    "constant_width_angles",
    "constant_width_bar_limit",
    "constant_width_complexity",
    "constant_width_levels",
    "constant_width_mass_ratio",
    "constant_width_phi",
    "tbar_angle_limit",
    "tbar_complexity",
    "tbar_design",
    "tbar_mass_parts",
    "tbar_mass_ratio",
    "tbar_member_counts",
    "tbar_member_groups",
    "tbar_optimal_complexity",
    "tbar_two_load_bar_mass_ratio",
    "tbar_two_load_forces",
    "tbar_unit_forces",
    "tbar_unit_lengths",
    "tbar_unit_mass_ratio",
    "tbar_yield_limit",
    "tbar_yield_volume",
]

#: Largest order a design accepts: the members of level n are about 2^-n l0 long, below
#: 1e-60 l0 beyond it (no structure; the closed forms would underflow).
MAX_DESIGN_ORDER = 200
_TOO_FINE = f"; at most {MAX_DESIGN_ORDER}: deeper levels have members below 1e-60 l0"


# ---------------------------------------------------------------------------
# Mass of T-Bar units and self-similar T-Bar columns (Secs. 3.1.1, 3.2)
# ---------------------------------------------------------------------------

#: Default angle of the designs (deg): tan(alpha) = 0.25, Examples 3.1-3.4 (book line 1624).
DEFAULT_ALPHA_DEG = math.degrees(math.atan(0.25))

#: Default epsilon of (3.11) of the designs: 0.05, Figs. 3.8 and 3.16 (book lines 1699, 1843).
DEFAULT_EPS = 0.05

#: Largest structure :func:`tbar_design` builds and sizes (members).
MAX_BUILD_MEMBERS = 5000

#: Angle below which a planar T-Bar unit saves bar mass, 45 deg (book line 1596).
PLANAR_ANGLE_LIMIT = math.pi / 4

#: What the order n of a T-Bar counts (messages).
_ORDER = "order: number of T-Bar self-similar levels"


def _angles(name: str, value: Any, high: float = math.pi / 2, why: str = "") -> Any:
    """Angles (rad) in (0, high), a float or an array: :func:`._checks.check_angles`."""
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


# ---------------------------------------------------------------------------
# Constant-width columns (Sec. 3.2.3) and the yield limit (Sec. 3.2.4)
# ---------------------------------------------------------------------------


def constant_width_phi(n: Any, k: Any, aspect: float, eps: float) -> Any:
    r"""The function :math:`\phi(n, k)` of (3.23) (book line 1758), vectorised over n and k.

    With :math:`z = \sqrt{\ell_0/w}`, :math:`\tan\alpha_i = 2^{i-1}z^{-2}` for
    :math:`i \le k` and :math:`\alpha_i = \alpha_1` beyond:

    .. math:: \phi(n,k) = 2^{-n} + n\epsilon
              + \left(\frac{2^{3k/2} - 1}{2(2^{3/2} - 1)} + 2^{-k} - 2^{-n}\right)z^{-5}
              + \epsilon z^{-4}\left(\frac{4^k - 1}{3} + n - k\right),

    which is (3.16) summed in closed form.  :math:`\phi(n, n)` lets every
    level reach the boundary, past 45 deg (the dashed lines of Figs.
    3.11-3.12).

    Parameters
    ----------
    n, k : int or array_like of int
        Levels n >= 1 and boundary levels 1 <= k <= n.
    aspect : float
        :math:`\ell_0/w \ge 1`.
    eps : float
        :math:`\epsilon \ge 0`.
    """
    n = _levels(n)
    k = _levels(k) if np.ndim(k) else check_int("k", k, 1, "levels reaching the boundary")
    eps = check_epsilon(eps)
    z = math.sqrt(_aspect(aspect))
    nf, kf = np.asarray(n, dtype=float), np.asarray(k, dtype=float)
    bars = (np.exp2(1.5 * kf) - 1.0) / (2.0 * (2.0**1.5 - 1.0)) + np.exp2(-kf) - np.exp2(-nf)
    out = (np.exp2(-nf) + nf * eps + bars * z**-5
           + eps * z**-4 * ((4.0**kf - 1.0) / 3.0 + nf - kf))
    return as_output(out)


def constant_width_mass_ratio(n: Any, aspect: float, eps: float, *, capped: bool = True) -> Any:
    r"""Mass ratio of the constant-width T-Bar column, (3.23) (book line 1758).

    .. math:: \mu_n = \begin{cases}\phi(n, k), & n > k,\\ \phi(n, n), & n \le k,\end{cases}

    with k of (3.22) (:func:`constant_width_levels`).  ``capped=False`` gives
    :math:`\phi(n, n)` for every n: all radial bars on the boundary, angles
    past 45 deg (dashed lines of Figs. 3.11-3.12).

    Parameters
    ----------
    n : int or array_like of int
        Levels, n >= 1.
    aspect : float
        :math:`\ell_0/w \ge 1`.
    eps : float
        :math:`\epsilon \ge 0`.
    capped : bool
        Keep :math:`\alpha_i = \alpha_1` beyond level k, as the book's design.
    """
    n = _levels(n)
    k = constant_width_levels(aspect)
    levels = np.minimum(n, k) if capped else n
    return constant_width_phi(n, levels, aspect, eps)


def constant_width_bar_limit(aspect: float) -> float:
    r"""Bar mass ratio of the constant-width column for :math:`n \to \infty`, Ex. 3.7 (ERRATA 10).

    Book line 1782: with :math:`\epsilon = 0`,
    :math:`\phi(n,k) = 2^{-n}(1 - z^{-5}) + (\ldots)z^{-5}` decreases to

    .. math:: \inf_{n\ge1}\phi(n,k)
              = \left(\frac{2^{3k/2} - 1}{2(2^{3/2} - 1)} + 2^{-k}\right)z^{-5}.

    The book prints the bracket without :math:`z^{-5}` (ERRATA 10): for
    :math:`\ell_0/w = 10` that is 17.29, this is 0.05468.
    """
    k = constant_width_levels(aspect)
    z = math.sqrt(float(aspect))
    return ((2.0 ** (1.5 * k) - 1.0) / (2.0 * (2.0**1.5 - 1.0)) + 2.0**-k) * z**-5


def tbar_yield_limit(f: float, length: float = 1.0, *, material: Material = STEEL) -> float:
    r"""The order :math:`n^{**}` at which the axial bars yield before they buckle, (3.26).

    Book lines 1800-1815: yield, (3.24), needs :math:`r_n^2 = f/(\pi\sigma_b)`;
    buckling, (3.25), :math:`r_n^4 = 4 f\ell_0^2/(2^{2n}\pi^3 E)`.  They meet at

    .. math:: 2^{n^{**}} = \frac{2\ell_0\sigma_b}{\sqrt{\pi E f(\ell_0)}}
              = \frac{\rho_s/\sigma_s}{\rho_b/\sigma_b}\,\frac{1}{\epsilon}.

    For :math:`n > n^{**}` the axial bars are sized by yield and (3.17) no
    longer holds: their mass stays at :math:`2^{-n^{**}} m(\ell_0)`, so more
    levels only add strings and radial bars.  Steel, :math:`\ell_0 = 1` m,
    :math:`f = 1` N: :math:`n^{**} = 10.74`.  Example 3.9 (book line 1825)
    prints :math:`2^{n^{**}} = 232.9 f^{-1/4}` and :math:`n^{**} = 7.86 - 0.36\ln f`,
    which (3.26) cannot give: it depends on :math:`\ell_0` and scales as
    :math:`f^{-1/2}` (ERRATA 11).

    Parameters
    ----------
    f : float
        Design load :math:`f(\ell_0)` (N), > 0.
    length : float
        :math:`\ell_0` (m), > 0.
    material : Material
        The bars' material.

    Returns
    -------
    float
        :math:`n^{**}` (real; the last buckling-governed order is its floor).
    """
    f = check_positive("f", f, "the compressive design load f(l0), N")
    length = check_positive("length", length, "the column length l0, m")
    material = check_material("material", material)
    power = 2.0 * length * material.yield_strength / math.sqrt(
        math.pi * material.youngs_modulus * f)
    return math.log2(power)


# ---------------------------------------------------------------------------
# Optimal complexity as a true integer search (Secs. 3.2.2-3.2.5)
# ---------------------------------------------------------------------------

def _yield_cap(yield_limit: float | None) -> tuple[int | None, str]:
    """limit_n and its reason from the real yield limit n** of (3.26)."""
    limit_n, reason, n2 = yield_cap(yield_limit, equation="(3.26)", members="the axial bars",
                                    formula="(3.17)", section="Sec. 3.2.4", symbol="n** = ",
                                    hint="the real n** of (3.26)")
    if n2 is not None and n2 < 1.0:
        # a T-Bar search starts at n = 1 (n = 0 is no T-Bar), so the cap stays there, where
        # a D-Bar (whose n = 0 is the bar itself) refuses the design (dbar._yield_cap)
        return 1, (f"n** = {n2:.4g} < 1 (3.26): the axial bars of every T-Bar yield before "
                   "they buckle; (3.17) overstates what n = 1 saves")
    return limit_n, reason


def _n_max(n_max: int | None, *guesses: float) -> int:
    if n_max is not None:
        return check_int("n_max", n_max, 2, "the largest T-Bar order searched")
    # mu_n is convex on each branch: a few orders past the stationary points suffice
    return max([12] + [math.ceil(g) + 4 for g in guesses if math.isfinite(g)])


def tbar_complexity(alpha: float, eps: float, *, N: int = 2, printed: bool = False,
                    n_max: int | None = None, yield_limit: float | None = None
                    ) -> ComplexityCurve:
    r"""Mass ratio (3.17)/(3.29) over n = 1..n_max and its true integer optimum (Sec. 3.2).

    The book's (3.21) takes the floor of the stationary point (3.20); since
    :math:`\mu_n` is convex in n the integer optimum is the floor or the
    ceiling, and this search returns the right one (Example 3.4, book line
    1730: :math:`\tan\alpha = 0.25`, :math:`\epsilon = 0.001`, :math:`n^* = 9`,
    :math:`\mu_9 = 0.0427`).  With ``yield_limit`` (:math:`n^{**}` of (3.26),
    :func:`tbar_yield_limit`) the optimum is searched on
    :math:`n \le \lfloor n^{**}\rfloor`: "the optimal complexity n is the
    smaller of the two numbers computed from (3.20) and (3.26)" (book line
    1821).

    Parameters
    ----------
    alpha : float
        Angle of every level (rad), in :math:`(0, \pi/2)`.
    eps : float
        :math:`\epsilon \ge 0` of (3.11).
    N : int
        Radial bars per unit.
    printed : bool
        The book's (3.27)-(3.29) for N > 2 (ERRATA 12).
    n_max : int, optional
        Largest order evaluated (default: 12 or four past the stationary point).
    yield_limit : float, optional
        :math:`n^{**}`.

    Returns
    -------
    ComplexityCurve
    """
    alpha = _angles("alpha", alpha)
    eps = check_epsilon(eps)
    a, _ = _factors(N, printed)
    guess = math.nan
    if eps > 0 and a * math.tan(alpha) ** 2.5 < 1.0:
        guess = tbar_optimal_complexity(alpha, eps, N=N, printed=printed).continuous
    limit_n, reason = _yield_cap(yield_limit)
    formula = "(3.17)" if N == 2 else ("(3.29)" if printed else "(3.29), force-consistent")

    def mu(n: np.ndarray) -> Any:
        return tbar_mass_parts(n, alpha, eps, N=N, printed=printed).total

    return optimal_complexity(mu, n_max=_n_max(n_max, guess), limit_n=limit_n,
                              limit_reason=reason, formula=formula)


def constant_width_complexity(aspect: float, eps: float, *, capped: bool = True,
                              n_max: int | None = None, yield_limit: float | None = None
                              ) -> ComplexityCurve:
    r"""Mass ratio (3.23) of the constant-width column over n and its true integer optimum.

    (3.23) is not differentiable at n = k, so a zero slope need not be the
    optimum (Example 3.6, book line 1774): for :math:`\ell_0/w = 10` and
    :math:`\epsilon = 0.02` the curve has a local minimum at n = 3 and the
    global one at :math:`n^* = 5` (Example 3.8); for :math:`\epsilon = 0.05`
    the minimum at n = 3 is global.  The result's ``local_minima`` lists
    every interior local minimum.  ``yield_limit`` caps n at
    :math:`\lfloor n^{**}\rfloor` (Sec. 3.2.4, book line 1821).

    Parameters
    ----------
    aspect : float
        :math:`\ell_0/w \ge 1`.
    eps : float
        :math:`\epsilon \ge 0`.
    capped : bool
        False: :math:`\phi(n, n)` (angles past 45 deg; dashed lines).
    n_max : int, optional
        Largest order evaluated (default: 12 or four past k and the
        stationary point of the branch n > k).
    yield_limit : float, optional
        :math:`n^{**}` of (3.26).

    Returns
    -------
    ComplexityCurve
    """
    aspect = _aspect(aspect)
    eps = check_epsilon(eps)
    k = constant_width_levels(aspect)
    z = math.sqrt(aspect)
    guess = math.nan
    if eps > 0 and z > 1:
        # branch n > k: mu = 2^-n (1 - z^-5) + n eps (1 + z^-4) + const
        guess = math.log2(math.log(2.0) * (1 - z**-5) / (eps * (1 + z**-4)))
    limit_n, reason = _yield_cap(yield_limit)

    def mu(n: np.ndarray) -> Any:
        return constant_width_mass_ratio(n, aspect, eps, capped=capped)

    return optimal_complexity(mu, n_max=_n_max(n_max, guess, k), limit_n=limit_n,
                              limit_reason=reason,
                              formula="(3.23)" if capped else "(3.23), phi(n, n)")


# ---------------------------------------------------------------------------
# Member indices of the generated T-Bar and its design cases
# ---------------------------------------------------------------------------

def _member_levels(n: int, N: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    r"""Level of each radial bar, slice of the axial bars, level of each string.

    The order of :func:`tenseg.topologies.tbar`: radial bars level by level
    (:math:`N 2^{i-1}` at level i), then the :math:`2^n` axial bars; strings
    level by level (:math:`2N 2^{i-1}`).  Levels are 1-based.
    """
    i = np.arange(1, n + 1)
    radial = np.repeat(i, N * 2 ** (i - 1))
    strings = np.repeat(i, 2 * N * 2 ** (i - 1))
    return radial, np.arange(radial.size, radial.size + 2**n), strings


def _case_forces(n: int, alphas: np.ndarray, N: int, f: float) -> np.ndarray:
    r"""Member forces (N, tension +) of the book's n + 1 design cases, one row each.

    Row 0 the loaded case (axial bars :math:`-f`, all else 0, book line
    1580); row i the prestress of level i: its strings
    :math:`\bar t_i = f/(N\cos\alpha_i)`, its radial bars
    :math:`-2 f\tan\alpha_i/N`, the axial bars :math:`-f` (the level-i units
    balance themselves; every other member is slack).
    """
    radial, axial, strings = _member_levels(n, N)
    nb = radial.size + axial.size
    F = np.zeros((n + 1, nb + strings.size))
    F[:, axial] = -f
    rows = np.arange(1, n + 1)
    lv = radial[None, :] == rows[:, None]
    sv = strings[None, :] == rows[:, None]
    F[1:, :radial.size] = np.where(lv, -2.0 * f * np.tan(alphas)[:, None] / N, 0.0)
    F[1:, nb:] = np.where(sv, f / (N * np.cos(alphas))[:, None], 0.0)
    return F


# ---------------------------------------------------------------------------
# Cross-validation against the general machinery
# ---------------------------------------------------------------------------

def check_tbar(n: int | None = None, alpha_deg: float | None = None, *, N: int = 2,
               eps: float = DEFAULT_EPS,
               aspect: float | None = None, length: float = 1.0, material: Material = STEEL,
               printed: bool = False, rtol: float = 1e-9) -> DesignCheck:
    r"""Build a T-Bar, solve its n + 1 design cases, size it and compare with (3.16)/(3.23)/(3.27).

    The T-Bar of order n (constant angle ``alpha_deg``, or the constant-width
    column of ``aspect`` = :math:`\ell_0/w`, (3.22)) is generated with
    :func:`tenseg.topologies.tbar` under :math:`f(\ell_0)` =
    :func:`~tenseg.materials.load_for_epsilon` ``(eps, length)``.  The general
    solver :func:`~tenseg.statics.solve_member_forces` finds the forces of

    * the loaded case: strings and radial bars slack (book line 1580);
    * the n unloaded cases, one per level i: the level-i strings given the
      prestress :math:`\bar t_i = f/(N\cos\alpha_i)` that keeps :math:`f` in
      the axial bars (book line 1648), every other string and the radial bars
      of the other levels slack, no load;

    :func:`~tenseg.design.sizing.size_members` sizes every member by its
    largest force (bars by buckling, strings by yield) and the total mass is
    compared with :math:`\mu_n\, c_b\ell_0^2\sqrt f`.  They agree to
    rounding for the planar T-Bar, the constant-width column and the
    force-consistent 3-D form.  With ``printed=True`` and N > 2 the closed
    form is the book's (3.27), which keeps the planar forces on N/2 times
    the members (ERRATA 12): the check then reports the size of that
    difference (``agrees`` is False, ``note`` says why).

    Parameters
    ----------
    n : int, optional
        Order, n >= 1; default the optimum of :func:`tbar_design` with these
        parameters, at most the largest order with :data:`MAX_BUILD_MEMBERS`
        members.
    alpha_deg : float, optional
        Angle of every level (deg), in (0, 90); default
        :math:`\arctan 0.25 = 14.04^\circ` (Examples 3.1-3.4).  Not with ``aspect``.
    N : int
        Radial bars per unit.
    eps : float
        :math:`\epsilon > 0` of (3.11) (fixes the load).
    aspect : float, optional
        :math:`\ell_0/w \ge 1`: the constant-width column (N = 2).
    length : float
        :math:`\ell_0` (m).
    material : Material
        Bars and strings.
    printed : bool
        Compare with the printed (3.27) (N > 2).
    rtol : float
        Agreement asked for.

    Returns
    -------
    DesignCheck
    """
    from ..statics.forces import solve_member_forces
    from ..topologies import tbar
    from .sizing import size_members

    N = check_radial_count(N)
    if n is None:
        best = tbar_design(alpha_deg=alpha_deg, eps=eps, N=N, aspect=aspect, material=material,
                           length=length, build=False).n
        n = max(1, min(int(best or 1), _largest_buildable(N)))
    n = check_int("n", n, 1, _ORDER)
    material = check_material("material", material)
    eps, length, f = design_load(eps, length, material)
    params: dict[str, Any] = {"n": n, "N": N, "eps": eps, "length": length,
                              "material": material.name}
    if aspect is not None:
        if alpha_deg is not None or N != 2:
            raise StructureError("aspect (the constant-width column, (3.22)) fixes the angles "
                                 "of a planar T-Bar: give neither alpha_deg nor N != 2 with it")
        aspect = _aspect(aspect)
        alphas, _ = constant_width_angles(n, length, length / aspect)
        params["aspect"] = aspect
        mu = constant_width_mass_ratio(n, aspect, eps)
    else:
        alpha = _angles("alpha_deg", math.radians(DEFAULT_ALPHA_DEG if alpha_deg is None
                                                  else check_real("alpha_deg", alpha_deg)))
        alphas = np.full(n, alpha)
        params["alpha_deg"] = math.degrees(alpha)
        mu = tbar_mass_ratio(n, alpha, eps, N=N, printed=printed)
    params["printed"] = bool(printed)
    s = tbar(n, alphas, N=N, length=length, f=f)
    radial, _, strings = _member_levels(n, N)
    nb = s.n_bars
    string_idx = nb + np.arange(strings.size)
    cases = [solve_member_forces(s, zero=np.concatenate([np.arange(radial.size), string_idx]))]
    for i in range(1, n + 1):
        mine = string_idx[strings == i]
        t_bar = f / (N * math.cos(float(alphas[i - 1])))
        zero = np.concatenate([np.flatnonzero(radial != i), string_idx[strings != i]])
        cases.append(solve_member_forces(s, loads=0, given=dict.fromkeys(mine.tolist(), t_bar),
                                         zero=zero))
    sized = size_members(s, material, cases=cases, bars="buckling")
    closed = mu * reference_mass(length, f, material)
    note = ""
    if printed and N > 2:
        note = ("(3.27) as printed keeps the planar forces t = f/(2 cos a), f_v = f tan a on "
                "N/2 times the members; the built unit in equilibrium carries f/(N cos a) and "
                "2 f tan a/N (ERRATA 12), so the masses differ")
    return DesignCheck.compare("tbar", params, closed_form=closed, numerical=sized.total_mass,
                               residuals=[c.residual for c in cases], members=s.n_members,
                               cases=len(cases), rtol=rtol, note=note)


# ---------------------------------------------------------------------------
# The design: curve, optimum, member groups and the sized structure
# ---------------------------------------------------------------------------

def tbar_member_groups(n: int, alpha: Any, f: float, length: float = 1.0, *, N: int = 2,
                       material: Material = STEEL,
                       strings: Material | None = None) -> tuple[MemberGroup, ...]:
    r"""The members of a T-Bar of order n by level, sized from the closed-form forces.

    Level i (book lines 1646-1689): :math:`N 2^{i-1}` radial bars of length
    :math:`\ell_0 2^{-i}\tan\alpha_i` carrying :math:`2f\tan\alpha_i/N`
    (buckling, (3.7)); :math:`2N 2^{i-1}` strings :math:`s_i` of length
    :math:`\ell_0 2^{-i}/\cos\alpha_i` carrying :math:`f/(N\cos\alpha_i)`
    (yield, (3.2)); and the :math:`2^n` axial bars :math:`\ell_n` carrying
    :math:`f` (buckling).  The masses sum to :math:`\mu_n m(\ell_0)` of
    :func:`tbar_mass_ratio` (force-consistent for N > 2).

    Parameters
    ----------
    n : int
        Order, n >= 1.
    alpha : float or array_like
        One angle (rad) or n angles.
    f : float
        Design load :math:`f(\ell_0)` (N).
    length : float
        :math:`\ell_0` (m).
    N : int
    material, strings : Material
        Bar and string materials (strings default to the bars').

    Returns
    -------
    tuple of MemberGroup
        Radial bars and strings level by level, then the axial bars.
    """
    n = check_int("n", n, 1, _ORDER)
    N = check_radial_count(N)
    alphas = _angles("alpha", alpha)
    alphas = np.full(n, alphas) if np.ndim(alphas) == 0 else alphas
    if alphas.shape != (n,):
        raise StructureError(f"alpha has {alphas.size} angles; n = {n} levels need {n} or one")
    f = check_positive("f", f, "the compressive design load f(l0), N")
    length = check_positive("length", length, "the column length l0, m")
    mat, smat = check_materials(material, strings)
    ell = length * np.exp2(-np.arange(1, n + 1))
    lv, fv = ell * np.tan(alphas), 2.0 * f * np.tan(alphas) / N
    s, t = ell / np.cos(alphas), f / (N * np.cos(alphas))
    groups: list[MemberGroup] = []
    for k in range(n):  # one pair of rows per level (n levels, not members)
        units = 2**k
        groups.append(member_group(f"radial bars l_v{k + 1}", "bar", N * units, float(lv[k]),
                                   float(fv[k]), mat))
        groups.append(member_group(f"strings s_{k + 1}", "string", 2 * N * units, float(s[k]),
                                   float(t[k]), smat))
    groups.append(member_group(f"axial bars l_{n}", "bar", 2**n, length * 2.0**-n, f, mat))
    return tuple(groups)


def tbar_design(*, n: int | None = None, alpha_deg: float | None = None,
                eps: float = DEFAULT_EPS, N: int = 2, aspect: float | None = None,
                material: Material = STEEL, strings: Material | None = None,
                length: float = 1.0, n_max: int | None = None,
                build: bool = True) -> DesignResult:
    r"""Minimal-mass T-Bar design (Sec. 3.2): the optimal order, its members and structure.

    The load follows from :math:`\epsilon` (3.11),
    :math:`f(\ell_0) = (\epsilon c_b\ell_0/c_s)^2`.  Without ``aspect`` every
    level has the angle ``alpha_deg`` and the mass ratio is (3.17) (planar)
    or (3.29) with the force-consistent factors (N radial bars, ERRATA 12);
    with ``aspect`` = :math:`\ell_0/w` it is the constant-width column,
    angles (3.22), mass (3.23).  The optimum is the true integer argmin of
    :math:`\mu_n` (:func:`tbar_complexity`, :func:`constant_width_complexity`)
    on :math:`n \le n^{**}`, the yield limit (3.26) for this material, load
    and length (Sec. 3.2.4, book line 1821).  The member groups come from the
    closed-form forces (:func:`tbar_member_groups`); when the structure has at
    most :data:`MAX_BUILD_MEMBERS` members it is generated
    (:func:`tenseg.topologies.tbar`), sized for the loaded case and the n
    prestress cases with :func:`~tenseg.design.sizing.size_members`, and
    returned with its materials and sections (its mass is the closed form,
    see :func:`check_tbar`).

    Parameters
    ----------
    n : int, optional
        Order, n >= 1; default the optimum.
    alpha_deg : float, optional
        Angle of every level (deg), in (0, limit): 45 deg planar, 42.68 deg
        for N = 3 (:func:`tbar_angle_limit`); default
        :math:`\arctan 0.25 = 14.04^\circ` (Examples 3.1-3.4).  Not with ``aspect``.
    eps : float
        :math:`\epsilon > 0` of (3.11); default 0.05 (Figs. 3.8, 3.16).
    N : int
        Radial bars per unit: 2 planar, >= 3 three-dimensional.
    aspect : float, optional
        :math:`\ell_0/w \ge 1` of the constant-width column (planar only).
    material, strings : Material
        Bar and string materials (strings default to the bars').
    length : float
        :math:`\ell_0` (m).
    n_max : int, optional
        Largest order of the curve (default: 12 or four past the stationary
        point).
    build : bool
        Build and size the structure.

    Returns
    -------
    DesignResult

    Raises
    ------
    StructureError
        alpha_deg outside (0, limit), n < 1, eps <= 0, aspect < 1, aspect
        with alpha_deg or with N != 2, bad materials.

    Examples
    --------
    >>> r = tbar_design(alpha_deg=DEFAULT_ALPHA_DEG, eps=1e-3, build=False)   # Example 3.4
    >>> r.n, round(r.mass_ratio, 4)
    (9, 0.0427)
    """
    N = check_radial_count(N)
    mat, smat = check_materials(material, strings)
    eps, length, f = design_load(eps, length, mat, smat)
    if n is not None:
        n = check_int("n", n, 1, _ORDER + _TOO_FINE, maximum=MAX_DESIGN_ORDER)
    if n_max is not None:
        n_max = check_int("n_max", n_max, 2, "the largest T-Bar order of the curve" + _TOO_FINE,
                          maximum=MAX_DESIGN_ORDER)
    n_y = tbar_yield_limit(f, length, material=mat)
    notes = [f"f(l0) = {f:.6g} N from eps = {eps:g} (3.11) on l0 = {length:g} m",
             "axial bars sized by Euler buckling (3.7) under f(l0) (loaded case); radial bars "
             "(buckling) and strings (yield) by the prestress of their own level (book line "
             "1648)"]
    parameters: dict[str, Any] = {"eps": eps, "N": N, "length": length, "load": f,
                                  "material": mat.name, "strings": smat.name}
    if aspect is not None:
        if alpha_deg is not None:
            raise StructureError("give aspect (the constant-width column, whose angles (3.22) "
                                 "fixes) or alpha_deg, not both")
        if N != 2:
            raise StructureError(f"aspect needs the planar T-Bar (N = 2): the constant-width "
                                 f"column (3.22)-(3.23) is planar; got N = {N}")
        aspect = _aspect(aspect)
        k = constant_width_levels(aspect)
        curve, n_used = design_curve(
            lambda top: constant_width_complexity(aspect, eps, n_max=top, yield_limit=n_y), n,
            n_max)
        alphas, _ = constant_width_angles(n_used, length, length / aspect)
        mu = float(constant_width_mass_ratio(n_used, aspect, eps))
        parameters |= {"aspect": aspect, "width": length / aspect, "k": k}
        notes.append(f"constant width w = l0/{aspect:g}: levels 1..{k} reach the boundary "
                     f"(3.22), deeper levels keep alpha_1 = {alphas[0] * DEG:.4g} deg")
        if curve.local_minima.size > 1:
            notes.append("mu_n has several local minima "
                         f"({', '.join(str(int(v)) for v in curve.local_minima)}): (3.23) is not "
                         "differentiable at n = k, a zero slope need not be the optimum "
                         "(Example 3.6)")
    else:
        limit = tbar_angle_limit(N)
        deg = DEFAULT_ALPHA_DEG if alpha_deg is None else check_real("alpha_deg", alpha_deg)
        alpha = _angles("alpha_deg", math.radians(deg), limit,
                        f"a T-Bar with N = {N} saves mass only below this angle "
                        + ("(book line 1596)" if N == 2 else "(tan alpha < (2/N)^(1/5), "
                                                             "ERRATA 12)"))
        curve, n_used = design_curve(
            lambda top: tbar_complexity(alpha, eps, N=N, n_max=top, yield_limit=n_y), n, n_max)
        alphas = np.full(n_used, alpha)
        mu = float(tbar_mass_ratio(n_used, alpha, eps, N=N))
        parameters["alpha_deg"] = deg
        star = tbar_optimal_complexity(alpha, eps, N=N)
        notes.append(f"stationary point n* = {star.continuous:.4g} ((3.20)/(3.30)), floor (3.21) "
                     f"{star.floor}; the integer search gives n = {curve.optimal_n}")
        if N > 2:
            printed = float(tbar_mass_ratio(n_used, alpha, eps, N=N, printed=True))
            notes.append(f"N = {N}: force-consistent mass, radial bars 2 f tan(a)/N and strings "
                         f"f/(N cos a) (ERRATA 12); the printed (3.27) gives mu = {printed:.6g}")
    notes.append(f"yield limit (3.26): n** = {n_y:.4g}; the axial bars yield before they "
                 "buckle beyond it")
    if n_used > n_y:
        notes.append(f"n = {n_used} is beyond the yield limit: the buckling mass (3.17) "
                     "understates the axial bars")
    groups = tbar_member_groups(n_used, alphas, f, length, N=N, material=mat, strings=smat)
    structure = None
    members = tbar_member_counts(n_used, N)["members"]
    if build and members <= MAX_BUILD_MEMBERS:
        from ..topologies import tbar
        from .sizing import size_members

        with (building("aspect", aspect, f"order-{n_used} T-Bar column") if aspect is not None
              else nullcontext()):
            s = tbar(n_used, alphas, N=N, length=length, f=f)
            cases = list(_case_forces(n_used, alphas, N, f))
        structure = size_members(s, mat, strings=smat, cases=cases, bars="buckling").apply(s)
    elif build:
        notes.append(f"structure not built: {members} members exceed {MAX_BUILD_MEMBERS}")
    parameters |= {"n": n_used, "n_max": int(curve.n[-1])}
    return DesignResult(family="tbar", parameters=parameters, n=n_used, mass_ratio=mu,
                        curve=curve, groups=groups, structure=structure, notes=tuple(notes))


def _largest_buildable(N: int) -> int:
    """The largest order whose T-Bar has at most MAX_BUILD_MEMBERS members."""
    n = 1
    while tbar_member_counts(n + 1, N)["members"] <= MAX_BUILD_MEMBERS:
        n += 1
    return n


#: The tbar family of ``tenseg design`` (:data:`tenseg.design.families.FAMILIES`).
FAMILY = Family(name="tbar", summary="T-Bar columns, planar or 3-D (Sec. 3.2)",
                design=tbar_design, check=check_tbar, generator=_generator,
                work_bytes_per_member=1200.0)
