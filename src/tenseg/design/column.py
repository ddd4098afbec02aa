r"""Unit-self-similar columns of stacked minimal regular prisms (Sec. 3.7, Chapter 1).

A column of length :math:`\ell_0` and width :math:`w = 2r` made of n
units of height :math:`\ell_n = \ell_0/n` (book line 2220), each a minimal
regular p-bar prism designed by the small-displacement rule of Sec. 3.6.2
(:func:`tenseg.design.prism.prism_design_force_densities` with
:math:`\ell_0 \to \ell_n`).  With :math:`z = \sqrt{\ell_0/(2r)}` its mass
(3.52)-(3.53) has a bar part that is least near the number of units (3.54),
(1.3); (3.55) is the mass there.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from ..formulas.column import (
    column_optimal_units,
)
from ..materials import STEEL, Material
from ..topologies.columns import column as _generator
from ..validation import check_int
from ._checks import check_counts, check_material, check_real_values
from ._common import as_output as _out
from ._common import (
    building,
    check_curve_points,
    check_magnitude,
    design_curve,
    design_load,
    member_group,
    reference_mass,
)
from .family import Family
from .prism import (
    PrismMassRatio,
    check_aspect,
    check_design_bar_count,
    check_eps,
    prism_design_force_densities,
    prism_lengths,
)
from .verification import DesignCheck

if TYPE_CHECKING:
    from .result import DesignResult

__all__ = [
    "COLUMN_BUILD_LIMIT",
    "COLUMN_DEFAULTS",
    "FAMILY",
    "check_prism_column",
    "column_bar_optimum",
    "column_mass_ratio",
    "column_mass_ratios",
    "column_optimal_mass_ratio",
    "column_optimal_units",
    "prism_column_design",
]

#: Defaults of :func:`prism_column_design`: Fig. 3.33's aspect ratio, Fig. 3.32's epsilon.
COLUMN_DEFAULTS = {"aspect": 10.0, "eps": 0.001}

#: Columns with more members than this are designed but not built.
COLUMN_BUILD_LIMIT = 20000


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
                       ) -> Any:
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
    from .complexity import optimal_complexity

    p, z2 = _column_inputs(p, aspect)
    e = check_eps(eps)
    if n_max is None:
        n_max = max(20, 2 * int(np.ceil(column_bar_optimum(z2, p))))
    n_max = check_int("n_max", n_max, 1, "the largest number of units searched")
    check_curve_points(n_max, f"the prism column's mass-ratio curve (aspect = {z2:g})",
                       "give a smaller aspect, n or n_max")
    return optimal_complexity(lambda n: column_mass_ratio(n, z2, e, p=p).total, n_max=n_max,
                              formula="(3.52)-(3.53)")


def _column_cases(n: int, p: int, l0: float, w: float, f: float) -> tuple[Any, list[Any]]:
    """The generated column and its prestress case: one vertical string given per unit."""
    from ..statics.forces import solve_member_forces
    from ..topologies import column

    s = column(n, p, length=l0, width=w)
    fd = prism_design_force_densities(p, f, l0 / n)
    # members: n p bars, then the vertical strings unit by unit (bottom node i to top i)
    kv = n * p + p * np.arange(n)
    given = {int(k): float(fd.gamma_v * s.lengths[k]) for k in kv}
    return s, [solve_member_forces(s, loads=0, given=given)]


def prism_column_design(*, n: int | None = None, p: int = 3,
                        aspect: float = COLUMN_DEFAULTS["aspect"],
                        eps: float = COLUMN_DEFAULTS["eps"], material: Material = STEEL,
                        length: float = 1.0, n_max: int | None = None,
                        build: bool = True) -> DesignResult:
    r"""Minimal-mass class-2 column of n stacked minimal regular prisms (Sec. 3.7).

    The column of length :math:`\ell_0` = ``length`` and width
    :math:`w = \ell_0/\text{aspect}` carries the crushing load
    :math:`f(\ell_0)` of :math:`\epsilon` (3.11); each of its n units (height
    :math:`\ell_0/n`, twist (3.50)) is designed by the small-displacement rule
    of Sec. 3.6.2, :math:`\lambda_b = \gamma_v = nf/(p\ell_0)`.  The mass
    ratio is (3.52)-(3.53); without ``n`` the design takes the true integer
    optimum over n = 1..n_max (:func:`column_mass_ratios`), and the notes give
    (3.54)'s :math:`n^*` beside it.

    Parameters
    ----------
    n : int, optional
        Number of units, >= 1; default the optimum.
    p : int
        Bars per unit, p >= 3.
    aspect : float
        :math:`\ell_0/w > 0`; default 10 (Fig. 3.33).
    eps : float
        :math:`\epsilon > 0`; default 0.001 (Fig. 3.32).
    material : Material
        Bars and strings (default steel).
    length : float
        :math:`\ell_0` (m).
    n_max : int, optional
        Largest n of the curve (see :func:`column_mass_ratios`).
    build : bool
        Build, solve (one vertical string given per unit) and size the column
        (when it has at most :data:`COLUMN_BUILD_LIMIT` members).

    Returns
    -------
    DesignResult
        Groups: bars, vertical strings, end rings and interior rings (shared
        by two units, so carrying twice the ring tension).
    """
    from .result import DesignResult
    from .sizing import size_members

    mat = check_material("material", material)
    p, z2 = _column_inputs(p, aspect)
    e, l0, f = design_load(eps, length, mat)
    if n is not None:
        n = check_int("n", n, 1, _UNITS)
        if n_max is not None:
            n_max = max(check_int("n_max", n_max, 1, "the largest number of units searched"), n)
    curve, n_used = design_curve(lambda top: column_mass_ratios(z2, e, p=p, n_max=top), n, n_max)
    w = l0 / z2
    ln = l0 / n_used
    fd = prism_design_force_densities(p, f, ln)
    lens = prism_lengths(p, radius=w / 2, height=ln)
    ring_t = fd.gamma_b * lens.ring
    groups = [
        member_group("bars", "bar", n_used * p, lens.bar, fd.lambda_b * lens.bar, mat),
        member_group("vertical strings", "string", n_used * p, lens.vertical,
                     fd.gamma_v * lens.vertical, mat),
        member_group("end rings", "string", 2 * p, lens.ring, ring_t, mat),
    ]
    if n_used > 1:
        groups.append(member_group("interior rings", "string", (n_used - 1) * p, lens.ring,
                                   2 * ring_t, mat))
    structure = None
    if build and n_used * p * 2 + (n_used + 1) * p <= COLUMN_BUILD_LIMIT:
        with building("aspect", z2, f"{n_used}-unit prism column"):
            s, cases = _column_cases(n_used, p, l0, w, f)
        structure = size_members(s, mat, cases=cases).apply(s)
    n_star = column_optimal_units(l0, w, p)
    mu = column_mass_ratio(n_used, z2, e, p=p).total
    notes = (
        "units by the small-displacement rule of Sec. 3.6.2: lambda_b = gamma_v = n f/(p l0)",
        f"(3.54) gives n* = {n_star}; the integer optimum of (3.52)-(3.53) over n <= "
        f"{int(curve.n[-1])} is n = {curve.optimal_n} (mu = {curve.optimal_mass_ratio:.4g})",
        "the string mass increases with n (ERRATA 15)",
    )
    params = {"p": p, "aspect": z2, "eps": e, "material": mat.name, "length": l0, "width": w,
              "load": f, "n_star": n_star, "alpha_deg": float(90 - 180 / p)}
    return DesignResult(family="prism-column", parameters=params, n=n_used, mass_ratio=float(mu),
                        curve=curve, groups=tuple(groups), structure=structure, notes=notes)


def check_prism_column(*, n: int = 4, p: int = 3, aspect: float = COLUMN_DEFAULTS["aspect"],
                       eps: float = COLUMN_DEFAULTS["eps"], material: Material = STEEL,
                       length: float = 1.0, rtol: float = 1e-9) -> DesignCheck:
    r"""Cross-validate (3.52)-(3.53) against the generated, solved and sized column.

    :func:`tenseg.topologies.column` builds the n-unit column; its n
    self-stresses are fixed by giving one vertical string of each unit its
    tension :math:`\gamma_v\|\mathbf s_v\|` and the rest is solved by
    :func:`tenseg.statics.solve_member_forces` (loads 0); every member is sized
    by :func:`tenseg.design.sizing.size_members`.  The closed form counts the
    rings of neighbouring units as separate strings, the column merges them
    into one string of twice the tension: string mass is linear in tension,
    so nothing is dropped and the two agree to rounding.

    Parameters
    ----------
    n, p, aspect, eps, material, length
        As :func:`prism_column_design` (n is required here, default 4).
    rtol : float

    Returns
    -------
    DesignCheck
    """
    from .sizing import size_members

    mat = check_material("material", material)
    nn = check_int("n", n, 1, _UNITS)
    pp, z2 = _column_inputs(p, aspect)
    e, l0, f = design_load(eps, length, mat)
    s, cases = _column_cases(nn, pp, l0, l0 / z2, f)
    sized = size_members(s, mat, cases=cases)
    numerical = sized.total_mass / reference_mass(l0, f, mat)
    return DesignCheck.compare(
        "prism-column", {"n": nn, "p": pp, "aspect": z2, "eps": e, "material": mat.name,
                         "length": l0},
        closed_form=column_mass_ratio(nn, z2, e, p=pp).total, numerical=numerical,
        residuals=[c.residual for c in cases], members=s.n_members, cases=len(cases), rtol=rtol,
        quantity="mass ratio")


#: The prism-column family of ``tenseg design`` (:data:`tenseg.design.families.FAMILIES`).
FAMILY = Family(name="prism-column", summary="unit-self-similar prism columns (Sec. 3.7)",
                design=prism_column_design, check=check_prism_column, generator=_generator,
                work_bytes_per_member=1200.0)
