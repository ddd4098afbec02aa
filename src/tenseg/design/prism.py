r"""Regular tensegrity prisms: equilibrium, design under a crushing load (Secs. 3.6, 3.9, 3.11.1).

With :math:`p` bars, :math:`\phi = 2\pi/p`, twist :math:`\alpha` and radius
ratio :math:`\rho = r_t/r_b`, a minimal regular prism (p bars, 3p strings) is
in self-equilibrium only at the twist (3.50); adding p diagonal strings
(the non-minimal prism of Sec. 3.9) admits the range (3.67).  The force
densities are (3.49) and (3.66).  These closed forms hold for the node
placement of Sec. 3.11.1 with the sign of ERRATA 16, the one
:func:`tenseg.topologies.regular_prism` builds.

Under the crushing load :math:`f/p` on each of its 2p nodes a minimal prism
(:math:`r_t = r_b`) is in equilibrium at any twist in
:math:`(\pi/2-\pi/p,\ \pi-2\pi/p]` (Sec. 1.4.1), with the forces of
:func:`prism_loaded_force_densities` and the bar mass (1.1); the book's design
(Sec. 3.6.2) instead keeps the twist (3.50) and sizes the members for a
prestress whose vertical strings carry the load in z
(:func:`prism_design_force_densities`), with the mass (3.51) corrected as in
ERRATA 15 (:func:`prism_mass_ratio`).  :func:`prism_design` returns the design,
:func:`check_prism` cross-validates it against the general machinery.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np

from ..errors import StructureError
from ..formulas.prism import (
    TWIST_TOL,
    PrismForceDensities,
    check_bar_count,
    check_design_bar_count,
    check_loaded_twist,
    prism_admissible_twist,
    prism_force_densities,
    prism_loaded_force_densities,
    prism_loaded_twist_range,
    prism_twist,
)
from ..materials import STEEL, Material
from ..topologies.prism import regular_prism as _generator
from ..validation import check_positive, check_real
from ._checks import check_material, check_real_values
from ._common import as_output as _out
from ._common import building, check_magnitude, design_load, member_group, reference_mass
from .family import Family
from .verification import DesignCheck

if TYPE_CHECKING:
    from .result import DesignResult

__all__ = [
    "FAMILY",
    "PRISM_DEFAULTS",
    "TWIST_TOL",
    "PrismForceDensities",
    "PrismLengths",
    "PrismMassRatio",
    "check_aspect",
    "check_bar_count",
    "check_design_bar_count",
    "check_eps",
    "check_loaded_twist",
    "check_prism",
    "prism_admissible_twist",
    "prism_bar_mass",
    "prism_design",
    "prism_design_force_densities",
    "prism_force_densities",
    "prism_lengths",
    "prism_loaded_force_densities",
    "prism_loaded_twist_range",
    "prism_mass_ratio",
    "prism_twist",
]


# --------------------------------------------------------------------------------------------
# Design under compressive load (Sec. 3.6.2, book lines 2172-2208) and Chapter 1 (1.1)-(1.2)
# --------------------------------------------------------------------------------------------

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
    finite float (:func:`~tenseg.design._common.check_magnitude`).
    """
    return check_magnitude("aspect", aspect, "the aspect ratio l0/w = z^2 of the design")


def check_eps(eps: Any) -> Any:
    r"""The string/bar parameter :math:`\epsilon \ge 0` of (3.11) (a number or an array)."""
    return check_real_values("eps", eps, low=0.0,
                             hint="the string parameter epsilon of (3.11), >= 0")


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


# --------------------------------------------------------------------------------------------
# Design results and cross-validation (the family "prism")
# --------------------------------------------------------------------------------------------

#: Defaults of :func:`prism_design`: Fig. 3.32's epsilon and its smallest aspect ratio.
PRISM_DEFAULTS = {"eps": 0.001, "aspect": 5.0}


def _design_inputs(p: Any, alpha_deg: Any, aspect: Any, eps: Any, length: Any, material: Any
                   ) -> tuple[Material, int, float | None, float, float, float, float]:
    """The checked inputs of :func:`prism_design` and :func:`check_prism`, and the load (3.11).

    ``(material, p, twist or None, aspect z^2, eps, l0, f(l0))``.
    """
    mat = check_material("material", material)
    p = check_design_bar_count(p)
    alpha = _prism_twist_deg(p, alpha_deg)
    z2 = float(check_magnitude("aspect", aspect, "the aspect ratio l0/w = z^2 of the prism"))
    return (mat, p, alpha, z2, *design_load(eps, length, mat))


def _prism_twist_deg(p: int, alpha_deg: Any) -> float | None:
    """None for the small-displacement design at (3.50), else the loaded twist (rad)."""
    if alpha_deg is None:
        return None
    lo, hi = prism_loaded_twist_range(p)
    a = np.radians(check_real("alpha_deg", alpha_deg, hint="the twist, deg"))
    if abs(a - lo) <= TWIST_TOL:
        return None
    if not lo < a <= hi + TWIST_TOL:
        raise StructureError(
            f"alpha_deg = {np.degrees(a):.6g} deg is outside [{np.degrees(lo):.6g}, "
            f"{np.degrees(hi):.6g}] deg for p = {p}: {np.degrees(lo):.6g} deg (3.50) is the "
            "small-displacement design (3.51), larger twists up to 180 - 360/p deg the exact "
            "loaded prism (1.1) (book line 262); outside, a string would push")
    return float(min(a, hi))


def _prism_cases(p: int, alpha: float | None, r: float, l0: float, f: float
                 ) -> tuple[Any, list[Any]]:
    """The generated prism and its design cases solved by the general solver."""
    from ..statics.forces import solve_member_forces
    from ..topologies.prism import loaded_prism, regular_prism

    if alpha is None:
        s = regular_prism(p, rb=r, h=l0)
        fd = prism_design_force_densities(p, f, l0)
        kv = 3 * p  # the first vertical string: bars, bottom, top, vertical strings
        return s, [solve_member_forces(s, loads=0, given={kv: fd.gamma_v * s.lengths[kv]})]
    s = loaded_prism(p, alpha, load=f, r=r, h=l0)
    return s, [solve_member_forces(s)]


def prism_design(*, p: int = 3, alpha_deg: float | None = None,
                 eps: float = PRISM_DEFAULTS["eps"], aspect: float = PRISM_DEFAULTS["aspect"],
                 material: Material = STEEL, length: float = 1.0,
                 build: bool = True) -> DesignResult:
    r"""Minimal-mass minimal regular p-bar prism under a crushing load (Sec. 3.6.2, Chapter 1).

    A prism of height :math:`\ell_0` = ``length`` and width
    :math:`w = 2r = \ell_0/\text{aspect}` carries :math:`f(\ell_0)/p` on each of
    its 2p nodes, the load that gives ``eps`` (3.11) with ``material``.

    * ``alpha_deg=None`` (or :math:`90 - 180/p`): the book's small-displacement
      design at the twist (3.50), prestress :math:`\lambda_b = \gamma_v =
      f/(\ell_0 p)` (:func:`prism_design_force_densities`), mass (3.51) with
      ERRATA 15 (:func:`prism_mass_ratio`);
    * ``alpha_deg`` in :math:`(90 - 180/p,\ 180 - 360/p]`: the exact loaded
      prism at that twist (:func:`prism_loaded_force_densities`), bars by (1.1).

    Bars are sized by Euler buckling, strings by yield (3.1)-(3.7); a single
    prism never saves mass (:math:`\mu_1 > \sqrt p`).

    Parameters
    ----------
    p : int
        Number of bars, p >= 3.
    alpha_deg : float, optional
        Twist (deg); see above.
    eps : float
        :math:`\epsilon > 0` of (3.11); default 0.001 (Fig. 3.32).
    aspect : float
        :math:`\ell_0/w = z^2 > 0`; default 5 (Fig. 3.32's smallest).
    material : Material
        Bars and strings (default :data:`tenseg.STEEL`).
    length : float
        :math:`\ell_0` (m).
    build : bool
        Build the prism, solve its design case with
        :func:`tenseg.statics.solve_member_forces` and size it with
        :func:`tenseg.design.sizing.size_members`.

    Returns
    -------
    DesignResult
        ``n`` and ``curve`` are None (a single unit); ``mass_ratio`` is
        :math:`\mu_1`; groups: bars, bottom, top and vertical strings.
    """
    from .result import DesignResult
    from .sizing import size_members

    mat, p, alpha, z2, e, l0, f = _design_inputs(p, alpha_deg, aspect, eps, length, material)
    r = l0 / (2 * z2)
    mu = prism_mass_ratio(p, z2, e, alpha=alpha)
    notes: tuple[str, ...]
    if alpha is None:
        fd = prism_design_force_densities(p, f, l0)
        ln = prism_lengths(p, radius=r, height=l0)
        notes = ("small-displacement design of Sec. 3.6.2 at the twist (3.50): prestress "
                 "lambda_b = gamma_v = f/(l0 p); the crushing load itself is not carried at "
                 "this geometry (the twist mechanism)",
                 "(3.51) with the 1/z^5 of the bar term (ERRATA 15); mu_1 > sqrt(p)")
    else:
        fd = prism_loaded_force_densities(p, alpha, f, height=l0)
        ln = prism_lengths(p, alpha, radius=r, height=l0)
        notes = ("exact loaded prism at the given twist (book line 262), bars by (1.1); no "
                 "prestress: off the twist (3.50) a minimal prism has no self-stress",)
    groups = (
        member_group("bars", "bar", p, ln.bar, fd.lambda_b * ln.bar, mat),
        member_group("bottom strings", "string", p, ln.ring, fd.gamma_b * ln.ring, mat),
        member_group("top strings", "string", p, ln.ring, fd.gamma_t * ln.ring, mat),
        member_group("vertical strings", "string", p, ln.vertical, fd.gamma_v * ln.vertical,
                     mat),
    )
    structure = None
    if build:
        with building("aspect", z2, f"{p}-bar prism"):
            s, cases = _prism_cases(p, alpha, r, l0, f)
        structure = size_members(s, mat, cases=cases).apply(s)
    twist = prism_twist(p) if alpha is None else alpha
    params = {"p": p, "alpha_deg": float(np.degrees(twist)), "eps": e, "aspect": z2,
              "material": mat.name, "length": l0, "load": f, "radius": r,
              "rule": "small-displacement (3.51)" if alpha is None else "loaded (1.1)"}
    return DesignResult(family="prism", parameters=params, n=None, mass_ratio=float(mu.total),
                        curve=None, groups=groups, structure=structure, notes=notes)


def check_prism(*, p: int = 3, alpha_deg: float | None = None,
                eps: float = PRISM_DEFAULTS["eps"], aspect: float = PRISM_DEFAULTS["aspect"],
                material: Material = STEEL, length: float = 1.0, rtol: float = 1e-9) -> DesignCheck:
    r"""Cross-validate (3.51), or the loaded prism (1.1), against the general machinery.

    Generates the prism (:func:`tenseg.topologies.regular_prism`, or
    :func:`tenseg.topologies.prism.loaded_prism` at a loaded twist), solves
    its design case with :func:`tenseg.statics.solve_member_forces` (the
    prestress with one vertical string given :math:`\gamma_v\|\mathbf s_v\|`,
    or the crushing load with every member free), sizes every member with
    :func:`tenseg.design.sizing.size_members` and compares the summed mass
    over :math:`c_b\ell_0^2\sqrt f` with the closed form.  No term is
    dropped: they agree to rounding.  At the twist (3.50) the loaded case is
    not in equilibrium (the load excites the twist mechanism), which is why
    Sec. 3.6.2 designs for the prestress alone.

    Parameters
    ----------
    p, alpha_deg, eps, aspect, material, length
        As :func:`prism_design`.
    rtol : float
        Agreement asked for.

    Returns
    -------
    DesignCheck
    """
    from .sizing import size_members

    mat, pp, alpha, z2, e, l0, f = _design_inputs(p, alpha_deg, aspect, eps, length, material)
    s, cases = _prism_cases(pp, alpha, l0 / (2 * z2), l0, f)
    sized = size_members(s, mat, cases=cases)
    numerical = sized.total_mass / reference_mass(l0, f, mat)
    closed = prism_mass_ratio(pp, z2, e, alpha=alpha).total
    note = "" if alpha is None else "loaded case only: off (3.50) the prism has no self-stress"
    return DesignCheck.compare(
        "prism", {"p": pp, "alpha_deg": alpha_deg, "eps": e, "aspect": z2,
                  "material": mat.name, "length": l0},
        closed_form=closed, numerical=numerical, residuals=[c.residual for c in cases],
        members=s.n_members, cases=len(cases), rtol=rtol, note=note,
        quantity="mass ratio")


#: The prism family of ``tenseg design`` (:data:`tenseg.design.families.FAMILIES`).
FAMILY = Family(name="prism", summary="regular minimal prism under compression (Sec. 3.6.2)",
                design=prism_design, check=check_prism, generator=_generator,
                work_bytes_per_member=2000.0)
