r"""Closed forms of regular tensegrity prisms (Secs. 1.4.1, 3.6, 3.9, 3.11.1).

With :math:`p` bars, :math:`\phi = 2\pi/p`, twist :math:`\alpha` and radius
ratio :math:`\rho = r_t/r_b`, a minimal regular prism (p bars, 3p strings) is
in self-equilibrium only at the twist (3.50) (:func:`prism_twist`); adding p
diagonal strings (the non-minimal prism of Sec. 3.9) admits the range (3.67)
(:func:`prism_admissible_twist`).  The force densities are (3.49) and (3.66)
(:func:`prism_force_densities`), for the node placement of Sec. 3.11.1 with
the sign of ERRATA 16, the one :func:`tenseg.topologies.regular_prism` builds.
Under the crushing load :math:`f/p` on each of its 2p nodes a minimal prism is
in equilibrium at any twist in :math:`(\pi/2-\pi/p,\ \pi-2\pi/p]` (Sec. 1.4.1;
:func:`prism_loaded_twist_range`, :func:`check_loaded_twist`), with the force
densities of :func:`prism_loaded_force_densities`.

For the design: the member lengths with equal radii (1.2)
(:func:`prism_lengths`), the least bar mass of a crushed prism (1.1)
(:func:`prism_bar_mass`), the book's small-displacement design under a
crushing load (Sec. 3.6.2, :func:`prism_design_force_densities`) and its
mass (3.51) with ERRATA 15 (:func:`prism_mass_ratio`).

Pure functions of numbers, below :mod:`tenseg.topologies` and
:mod:`tenseg.design`; :mod:`tenseg.design.prism` exports every name.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from ..errors import StructureError
from ..materials import STEEL, Material
from ..validation import check_epsilon, check_int, check_positive, check_real, check_real_values
from ._common import as_output as _out
from ._common import check_magnitude

__all__ = ["TWIST_TOL", "PrismForceDensities", "PrismLengths", "PrismMassRatio", "check_aspect",
           "check_bar_count", "check_design_bar_count", "check_eps", "check_loaded_twist",
           "prism_admissible_twist", "prism_bar_mass", "prism_design_force_densities",
           "prism_force_densities", "prism_lengths", "prism_loaded_force_densities",
           "prism_loaded_twist_range", "prism_mass_ratio", "prism_twist"]


#: Twists within this distance (rad) of an admissible bound are snapped to it, so
#: that a twist typed in degrees on the command line is accepted.
TWIST_TOL = 1e-9


class PrismForceDensities(NamedTuple):
    """Force densities of a regular prism (N/m); compression positive for the bars."""

    lambda_b: float
    gamma_t: float
    gamma_b: float
    gamma_v: float
    gamma_d: float


def check_bar_count(p: Any, smallest: int = 2) -> int:
    """The number of bars p of a regular prism, an integer >= ``smallest``."""
    return check_int("p", p, smallest, "the number of bars of a regular prism")


def prism_twist(p: int) -> float:
    r"""Equilibrium twist of the minimal regular p-bar prism, (3.50) (book line 2162).

    .. math:: \alpha = \frac{\pi}{2} - \frac{\pi}{p}

    30 deg for p = 3, 45 deg for p = 4, 60 deg for p = 6 (book line 2164).

    Parameters
    ----------
    p : int
        Number of bars, p >= 2.

    Returns
    -------
    float
        The twist (rad).
    """
    p = check_bar_count(p)
    return float(np.pi / 2 - np.pi / p)


def prism_admissible_twist(p: int, alpha: float | None = None, *, diagonal: bool) -> float:
    r"""The twist ``alpha`` checked against (3.50) or, with diagonal strings, (3.67).

    .. math:: \alpha = \frac{\pi}{2} - \frac{\pi}{p}\ \text{(minimal, 3.50)},\qquad
              \frac{\pi}{2} - \frac{\pi}{p} \le \alpha \le \frac{\pi}{2}\
              \text{(with diagonals, 3.67)}.

    Twists within :data:`TWIST_TOL` of a bound are snapped to it.

    Parameters
    ----------
    p : int
        Number of bars, p >= 2.
    alpha : float, optional
        Twist (rad); default the minimal twist (3.50).
    diagonal : bool
        Whether the prism has diagonal strings (Sec. 3.9).

    Returns
    -------
    float
        The twist (rad).

    Raises
    ------
    StructureError
        Outside (3.50) for a minimal prism, outside (3.67) with diagonals.
    """
    p = check_bar_count(p)
    lo = prism_twist(p)
    if alpha is None:
        return lo
    alpha = check_real("alpha", alpha, hint="the twist, rad")
    if not diagonal:
        if abs(alpha - lo) > TWIST_TOL:
            raise StructureError(
                f"a minimal regular {p}-bar prism is in equilibrium only at the twist "
                f"alpha = pi/2 - pi/p = {np.degrees(lo):.6g} deg (3.50); got "
                f"{np.degrees(alpha):.6g} deg. Add diagonal strings (diagonal=True) for twists "
                f"in [{np.degrees(lo):.6g}, 90] deg (3.67)"
            )
        return lo
    if alpha < lo - TWIST_TOL or alpha > np.pi / 2 + TWIST_TOL:
        raise StructureError(
            f"twist alpha = {np.degrees(alpha):.6g} deg is outside the admissible range "
            f"pi/2 - pi/p <= alpha <= pi/2, i.e. [{np.degrees(lo):.6g}, 90] deg for p = {p} "
            "(3.67): outside it a vertical or diagonal string would have to push"
        )
    if abs(alpha - lo) <= TWIST_TOL:
        return lo
    if abs(alpha - np.pi / 2) <= TWIST_TOL:
        return float(np.pi / 2)
    return float(alpha)


def prism_force_densities(p: int, alpha: float | None = None, *, rho: float = 1.0,
                          lambda_: float = 1.0) -> PrismForceDensities:
    r"""Force densities of a regular p-bar prism in self-equilibrium, (3.49) and (3.66).

    With :math:`\rho = r_t/r_b` (Sec. 3.9.1, book line 2437; Sec. 3.11.1):

    .. math::
        \begin{pmatrix}\gamma_t\\ \gamma_b\\ \gamma_v\\ \gamma_d\end{pmatrix}
        = \frac{\lambda_b}{\cos(\alpha-\pi/p)}
        \begin{pmatrix}\rho^{-1}\cos(\pi/p)\\ \rho\cos(\pi/p)\\
        2\cos\alpha\cos(\pi/p)\\ -\cos(\alpha+\pi/p)\end{pmatrix},
        \qquad \frac{\pi}{2}-\frac{\pi}{p} \le \alpha \le \frac{\pi}{2}. \quad (3.66)

    At the minimal twist :math:`\alpha = \pi/2 - \pi/p` (3.50) the diagonal
    force density vanishes and (3.66) reduces to (3.49) (book line 2158),

    .. math:: (\gamma_t, \gamma_b, \gamma_v)
              = \lambda_b\left(\frac{\rho^{-1}}{2\sin(\pi/p)},
              \frac{\rho}{2\sin(\pi/p)}, 1\right);

    at :math:`\alpha = \pi/2` the vertical strings are slack.  Both hold for
    the node placement of ERRATA 16.

    Parameters
    ----------
    p : int
        Number of bars, p >= 2.
    alpha : float, optional
        Twist (rad); default the minimal twist (3.50).
    rho : float
        Radius ratio :math:`r_t / r_b > 0`.
    lambda_ : float
        Bar force density :math:`\lambda_b > 0` (compression).

    Returns
    -------
    PrismForceDensities

    Raises
    ------
    StructureError
        Outside the twist range (3.67), where some string would have to push.
    """
    p = check_bar_count(p)
    rho = check_positive("rho", rho, "the radius ratio r_t/r_b")
    lambda_ = check_positive("lambda_", lambda_, "the bar force density, N/m")
    alpha = prism_admissible_twist(p, alpha, diagonal=p > 2)
    if alpha == prism_twist(p):
        # (3.49) exactly; (3.66) is 0/0 there for p = 2
        ring = lambda_ / (2 * np.sin(np.pi / p))
        return PrismForceDensities(lambda_, float(ring / rho), float(ring * rho), lambda_, 0.0)
    c = np.cos(alpha - np.pi / p)
    cp = np.cos(np.pi / p)
    gv = 0.0 if alpha == np.pi / 2 else 2 * np.cos(alpha) * cp / c
    gd = -np.cos(alpha + np.pi / p) / c
    return PrismForceDensities(lambda_, float(lambda_ * cp / (rho * c)),
                               float(lambda_ * rho * cp / c), float(lambda_ * gv),
                               float(lambda_ * gd))


def check_design_bar_count(p: Any) -> int:
    """Bars p of a prism designed under load: an integer >= 3 (a 2-bar prism is planar)."""
    return check_int("p", p, 3, "the number of bars of a prism under a compressive load")


def prism_loaded_twist_range(p: int) -> tuple[float, float]:
    r"""Twists at which a loaded minimal regular prism is in equilibrium (book line 262).

    .. math:: \frac{\pi}{2} - \frac{\pi}{p} < \alpha \le \pi - \frac{2\pi}{p}.

    Sec. 1.4.1: under the crushing load :math:`f/p` at each of the 2p nodes
    the twist can be anywhere in this range; the upper bound is where the
    p bars meet on the axis (the vertical strings go slack there).  The
    lower bound is the unloaded twist (3.50), where the load is not carried
    (it would need infinite forces, see :func:`prism_loaded_force_densities`).

    Parameters
    ----------
    p : int
        Number of bars, p >= 3.

    Returns
    -------
    (float, float)
        The bounds (rad): open below, closed above.
    """
    p = check_design_bar_count(p)
    return prism_twist(p), float(np.pi - 2 * np.pi / p)


def check_loaded_twist(p: int, alpha: Any) -> Any:
    r"""``alpha`` (rad, number or array) in :math:`(\pi/2-\pi/p,\ \pi-2\pi/p]`, else StructureError.

    Values within :data:`TWIST_TOL` above the upper bound are snapped to it.
    """
    lo, hi = prism_loaded_twist_range(p)
    try:
        a = np.asarray(alpha, dtype=float)
    except (TypeError, ValueError):
        a = np.asarray(np.nan)
    if np.ndim(alpha) == 0 and not (np.isfinite(a) and lo < a <= hi + TWIST_TOL):
        raise StructureError(
            f"alpha = {np.degrees(a):.6g} deg is outside the loaded twist range "
            f"(pi/2 - pi/p, pi - 2pi/p] = ({np.degrees(lo):.6g}, {np.degrees(hi):.6g}] deg "
            f"for p = {p} (book line 262): at the lower bound (3.50) the prism cannot carry "
            "a crushing load, above the upper one the vertical strings would push")
    a = check_real_values("alpha", a, low=lo, high=hi + TWIST_TOL, low_open=True,
                          hint=f"twist in ({np.degrees(lo):.6g}, {np.degrees(hi):.6g}] deg (rad) "
                               "for a loaded prism, book line 262")
    return _out(np.minimum(a, hi))


def prism_loaded_force_densities(p: int, alpha: Any, load: float = 1.0, *,
                                 height: float = 1.0) -> PrismForceDensities:
    r"""Force densities of a loaded minimal regular prism at any twist of its range (Sec. 1.4.1).

    The exact equilibrium (no small-displacement assumption) of a minimal
    regular prism with :math:`r_t = r_b = r`, height h and twist
    :math:`\alpha`, crushed by :math:`f/p` on each of its 2p nodes (book line
    262): at a bottom node, in its radial, tangential and vertical directions,

    .. math::
        \lambda_b(1-\cos(\alpha+\phi)) - \gamma_v(1-\cos\alpha) - 2\gamma_b(1-\cos\phi) = 0,
        \quad -\lambda_b\sin(\alpha+\phi) + \gamma_v\sin\alpha = 0,
        \quad (\gamma_v - \lambda_b) h + f/p = 0,

    with :math:`\phi = 2\pi/p`, so

    .. math::
        \lambda_b = \frac{f}{p h}\,\frac{\sin\alpha}{\sin\alpha - \sin(\alpha+\phi)},\qquad
        \gamma_v = \lambda_b\frac{\sin(\alpha+\phi)}{\sin\alpha},\qquad
        \gamma_t = \gamma_b = \lambda_b\,
        \frac{\sin\alpha - \sin(\alpha+\phi) + \sin\phi}{2(1-\cos\phi)\sin\alpha},

    independent of r; the top nodes give the same by the prism's symmetry.
    All are positive exactly in :math:`\pi/2-\pi/p < \alpha \le \pi - 2\pi/p`
    (:math:`\gamma_v = 0` at the upper bound); at the lower bound
    :math:`\sin\alpha = \sin(\alpha+\phi)` and the forces grow without bound,
    the small-displacement reason for the book's design rule
    (:func:`prism_design_force_densities`).  The bar mass these forces need is
    (1.1) (:func:`prism_bar_mass`).

    Parameters
    ----------
    p : int
        Number of bars, p >= 3.
    alpha : float or array_like
        Twist (rad) in :math:`(\pi/2-\pi/p,\ \pi-2\pi/p]`.
    load : float
        Total crushing load f > 0 (N).
    height : float
        Prism height h > 0 (m).

    Returns
    -------
    PrismForceDensities
        Fields shaped like ``alpha``; ``gamma_d`` is 0.
    """
    p = check_design_bar_count(p)
    a = check_loaded_twist(p, alpha)
    f = check_positive("load", load, "the crushing load f, N")
    h = check_positive("height", height, "the prism height h, m")
    phi = 2 * np.pi / p
    sa, sap = np.sin(a), np.sin(np.asarray(a) + phi)
    lam = f / (p * h) * sa / (sa - sap)
    gv = lam * sap / sa
    ring = lam * (sa - sap + np.sin(phi)) / (2 * (1 - np.cos(phi)) * sa)
    return PrismForceDensities(_out(lam), _out(ring), _out(ring), _out(gv), _out(0.0 * lam))


class PrismLengths(NamedTuple):
    r"""Member lengths (m) of a regular prism with :math:`r_t = r_b = r`.

    ``bar`` :math:`\|\mathbf b\|`, ``vertical`` :math:`\|\mathbf s_v\|` and
    ``ring`` :math:`\|\mathbf s_t\| = \|\mathbf s_b\| = 2r\sin(\pi/p)`; each a
    float, or an array shaped like the twist given.
    """

    bar: Any
    vertical: Any
    ring: Any


class PrismMassRatio(NamedTuple):
    r"""Mass of a design over :math:`m(\ell_0) = c_b\ell_0^2\sqrt{f(\ell_0)}` (3.7).

    ``bars`` :math:`\mu_b`, ``strings`` :math:`\mu_s` and ``total``
    :math:`\mu = \mu_b + \mu_s`; floats, or arrays shaped like the broadcast
    inputs.
    """

    bars: Any
    strings: Any
    total: Any


def check_aspect(aspect: Any) -> Any:
    r"""The aspect ratio :math:`\ell_0/w = z^2` within 1e-50..1e50 (a number or an array).

    The formulas take :math:`z^{10} = (\ell_0/w)^5`: tenseg's range keeps it a
    finite float (:func:`~tenseg.formulas._common.check_magnitude`).
    """
    return check_magnitude("aspect", aspect, "the aspect ratio l0/w = z^2 of the design")


def check_eps(eps: Any) -> Any:
    r"""The string/bar parameter :math:`\epsilon \ge 0` of (3.11) (a number or an array)."""
    return check_epsilon(eps, arrays=True)


def prism_lengths(p: int, alpha: Any = None, *, radius: float = 1.0,
                  height: float = 1.0) -> PrismLengths:
    r"""Member lengths of a regular prism with equal radii, (1.2) and book line 2186.

    With the node placement of :func:`tenseg.topologies.regular_prism` (the
    bar spans the angle :math:`\alpha + 2\pi/p`, the vertical string
    :math:`\alpha`):

    .. math::
        \ell^2 = \|\mathbf b\|^2 = h^2 + 2r^2\bigl(1 - \cos(\alpha + 2\pi/p)\bigr),\quad (1.2)
        \qquad \|\mathbf s_v\|^2 = h^2 + 2r^2(1 - \cos\alpha),\qquad
        \|\mathbf s_t\| = \|\mathbf s_b\| = 2r\sin(\pi/p).

    At the twist (3.50) these are the book's
    :math:`\|\mathbf b\|^2 = \ell_0^2 + 2r^2[1 + \sin(\pi/p)]` and
    :math:`\|\mathbf s_v\|^2 = \ell_0^2 + 2r^2[1 - \sin(\pi/p)]` (book line 2186,
    :math:`h = \ell_0`).  (1.2) writes n for p (ERRATA 2).

    Parameters
    ----------
    p : int
        Number of bars, p >= 3.
    alpha : float or array_like, optional
        Twist (rad) in :math:`[\pi/2 - \pi/p,\ \pi - 2\pi/p]`; default (3.50).
    radius, height : float
        r and h (m).

    Returns
    -------
    PrismLengths
    """
    p = check_design_bar_count(p)
    r = check_positive("radius", radius, "the prism radius r, m")
    h = check_positive("height", height, "the prism height h, m")
    if alpha is None:
        a: Any = prism_twist(p)
    else:
        lo, hi = prism_loaded_twist_range(p)
        a = check_real_values("alpha", alpha, low=lo - TWIST_TOL, high=hi + TWIST_TOL,
                              hint=f"twist in [{np.degrees(lo):.6g}, {np.degrees(hi):.6g}] "
                                   "deg (rad)")
    bar = np.sqrt(h**2 + 2 * r**2 * (1 - np.cos(np.asarray(a) + 2 * np.pi / p)))
    vert = np.sqrt(h**2 + 2 * r**2 * (1 - np.cos(a)))
    return PrismLengths(_out(bar), _out(vert), float(2 * r * np.sin(np.pi / p)))


def prism_design_force_densities(p: int, load: float = 1.0, length: float = 1.0
                                 ) -> PrismForceDensities:
    r"""The book's small-displacement design of a prism under a crushing load (book line 2176).

    Sec. 3.6.2 keeps the unloaded geometry (twist (3.50), :math:`r_t = r_b`)
    and chooses the prestress (3.49) so large that the vertical force of each
    vertical string equals the load on its node, "the vertical component of
    the vertical string is zero" once the load :math:`f(\ell_0)/p` per node
    is applied (book line 2176):

    .. math:: f_v^z = \ell_0\gamma_v = \frac{f(\ell_0)}{p}\ \Longrightarrow\
              \lambda_b = \gamma_v = \frac{f(\ell_0)}{\ell_0 p},\qquad
              \gamma_t = \gamma_b = \frac{\lambda_b}{2\sin(\pi/p)}
              = \frac{f(\ell_0)}{2\ell_0 p\sin(\pi/p)}.

    This is the prism's self-stress, so the members are sized for an
    unloaded (prestress) case; the loaded case itself is not in equilibrium at
    this geometry under small displacements (the crushing load excites the
    twisting mechanism, see :func:`prism_loaded_force_densities`).

    Parameters
    ----------
    p : int
        Number of bars, p >= 3.
    load : float
        Total crushing load :math:`f(\ell_0) > 0` (N).
    length : float
        Prism height :math:`\ell_0 = h > 0` (m).

    Returns
    -------
    PrismForceDensities
        ``gamma_d`` is 0 (no diagonal strings).
    """
    p = check_design_bar_count(p)
    f = check_positive("load", load, "the crushing load f(l0), N")
    l0 = check_positive("length", length, "the prism height l0, m")
    return prism_force_densities(p, rho=1.0, lambda_=f / (l0 * p))


def prism_bar_mass(p: int, alpha: Any, load: float = 1.0, *, radius: float = 1.0,
                   height: float = 1.0, material: Material = STEEL) -> Any:
    r"""Least mass of each bar of a crushed minimal regular prism, (1.1) (book line 270).

    .. math:: m^2 = \frac{4 f\rho^2\sin\alpha\,\bigl[h^2 + 2r^2(1-\cos(\alpha+2\pi/p))\bigr]^{5/2}}
                        {\pi p h E\,(\sin\alpha - \sin(\alpha+2\pi/p))},

    the Euler-buckling mass :math:`c_b\ell^2\sqrt{\lambda_b\ell}` (3.7) of a bar
    of length (1.2) carrying the force density of
    :func:`prism_loaded_force_densities`, :math:`c_b = 2\rho/\sqrt{\pi E}`.
    The book writes n for p (ERRATA 2).

    Parameters
    ----------
    p : int
        Number of bars, p >= 3.
    alpha : float or array_like
        Twist (rad) in :math:`(\pi/2-\pi/p,\ \pi-2\pi/p]`.
    load : float
        Total crushing load f > 0 (N), f/p on each node.
    radius, height : float
        r and h (m).
    material : Material
        Bar material (default :data:`tenseg.materials.STEEL`).

    Returns
    -------
    float or numpy.ndarray
        Mass of one bar (kg), shaped like ``alpha``.
    """

    mat = material
    if not isinstance(mat, Material):
        raise StructureError(f"material must be a tenseg.materials.Material; got {mat!r}")
    p = check_design_bar_count(p)
    a = np.asarray(check_loaded_twist(p, alpha))
    f = check_positive("load", load, "the crushing load f, N")
    ell = np.asarray(prism_lengths(p, a, radius=radius, height=height).bar)
    h = float(height)
    phi = 2 * np.pi / p
    m2 = (4 * f * mat.density**2 * np.sin(a) * ell**5
          / (np.pi * p * h * mat.youngs_modulus * (np.sin(a) - np.sin(a + phi))))
    return _out(np.sqrt(m2))


def prism_mass_ratio(p: int, aspect: Any, eps: Any, *, alpha: Any = None,
                     printed: bool = False) -> PrismMassRatio:
    r"""Mass of a single minimal regular prism over the bar it replaces, (3.51) (book line 2204).

    With :math:`z^2 = \ell_0/w = \ell_0/(2r)` and :math:`\epsilon` of (3.11),
    the book's small-displacement design (``alpha=None``,
    :func:`prism_design_force_densities`) needs

    .. math::
        \mu_1 = \frac{\sqrt p}{z^5}\left(\frac{1 + 2z^4 + \sin(\pi/p)}{2}\right)^{5/4}
              + \epsilon\left(1 + \frac{1 + \sin(\pi/p)}{2z^4}\right),

    the sum of :math:`\mu_{b1}` and :math:`\mu_{s1}` derived on book lines
    2190-2200.  The printed (3.51) drops the :math:`1/z^5` of the bar term
    (ERRATA 15; ``printed=True`` returns it).  Since
    :math:`\mu_{b1} = \sqrt p\,(1 + (1+\sin(\pi/p))/(2z^4))^{5/4}`, the bound is
    :math:`\mu_1 > \sqrt p \ge \sqrt 3 > 1` (not the printed
    :math:`\sqrt p(1+\sin(\pi/p))^{5/4}`, ERRATA 15): one prism never saves mass.

    With a twist ``alpha`` in :math:`(\pi/2-\pi/p,\ \pi-2\pi/p]` the prism is
    designed for the exact loaded case instead
    (:func:`prism_loaded_force_densities`, bars by (1.1)): with
    :math:`\kappa = \sin\alpha/(\sin\alpha - \sin(\alpha+2\pi/p))`,

    .. math::
        \mu_b = \sqrt{p\kappa}\left(1 + \frac{1-\cos(\alpha+2\pi/p)}{2z^4}\right)^{5/4},\qquad
        \mu_s = \epsilon\kappa\left(\frac{2 g_r\sin^2(\pi/p)}{z^4}
              + g_v\Bigl(1 + \frac{1-\cos\alpha}{2z^4}\Bigr)\right),

    :math:`g_v = \gamma_v/\lambda_b`, :math:`g_r = \gamma_b/\lambda_b`.

    Parameters
    ----------
    p : int
        Number of bars, p >= 3.
    aspect : float or array_like
        :math:`\ell_0/w = z^2 > 0`.
    eps : float or array_like
        :math:`\epsilon \ge 0` (3.11).
    alpha : float or array_like, optional
        Twist of a prism designed for the exact loaded case (rad).
    printed : bool
        Return (3.51) as printed (only with ``alpha=None``).

    Returns
    -------
    PrismMassRatio
    """
    p = check_design_bar_count(p)
    z4 = np.asarray(check_aspect(aspect)) ** 2
    e = np.asarray(check_eps(eps))
    s = np.sin(np.pi / p)
    if alpha is None:
        bars = np.sqrt(float(p)) * ((1 + 2 * z4 + s) / 2) ** 1.25
        if not printed:
            bars = bars / z4**1.25
        strings = e * (1 + (1 + s) / (2 * z4))
    else:
        if printed:
            raise StructureError("printed=True is (3.51), the design at the twist (3.50); "
                                 "leave alpha unset")
        a = np.asarray(check_loaded_twist(p, alpha))
        fd = prism_loaded_force_densities(p, a, 1.0)
        kappa = np.asarray(fd.lambda_b) * float(p)  # f = h = 1
        gv = np.asarray(fd.gamma_v) / np.asarray(fd.lambda_b)
        gr = np.asarray(fd.gamma_b) / np.asarray(fd.lambda_b)
        phi = 2 * np.pi / p
        bars = np.sqrt(p * kappa) * (1 + (1 - np.cos(a + phi)) / (2 * z4)) ** 1.25
        strings = e * kappa * (2 * gr * s**2 / z4 + gv * (1 + (1 - np.cos(a)) / (2 * z4)))
    return PrismMassRatio(_out(bars), _out(strings), _out(bars + strings))
