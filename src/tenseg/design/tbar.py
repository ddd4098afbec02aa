r"""The T-Bar design family (Secs. 3.1-3.2): ``tenseg design tbar`` and its check.

A T-Bar of order n replaces a bar of length :math:`\ell_0` by n levels of T-Bar
units (Fig. 3.3): the closed forms are in :mod:`tenseg.formulas.tbar` (the
unit, the mass ratios (3.10)-(3.17) and (3.27)-(3.29), the stationary point
(3.20)-(3.21)) and :mod:`tenseg.formulas.tbar_complexity` (the constant-width
column (3.22)-(3.23), the yield limit (3.26), the integer search over n);
this module exports every one of their names.  Its own are the design
(:func:`tbar_design`, :func:`tbar_member_groups`), the cross-validation
against the built, solved and sized structure (:func:`check_tbar`) and the
family's record :data:`FAMILY`.  Angles are in radians except the
``alpha_deg`` options of the design and the check.
"""

from __future__ import annotations

import math
from contextlib import nullcontext
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np

from ..errors import StructureError
from ..formulas.complexity import ComplexityCurve
from ..formulas.tbar import (
    _ORDER,
    PLANAR_ANGLE_LIMIT,
    TBarComplexity,
    TBarMassRatio,
    TBarTwoLoadForces,
    TBarUnitForces,
    TBarUnitLengths,
    _angles,
    _aspect,
    constant_width_angles,
    constant_width_levels,
    tbar_angle_limit,
    tbar_mass_parts,
    tbar_mass_ratio,
    tbar_member_counts,
    tbar_optimal_complexity,
    tbar_two_load_bar_mass_ratio,
    tbar_two_load_forces,
    tbar_unit_forces,
    tbar_unit_lengths,
    tbar_unit_mass_ratio,
    tbar_yield_volume,
)
from ..formulas.tbar_complexity import (
    constant_width_bar_limit,
    constant_width_complexity,
    constant_width_mass_ratio,
    constant_width_phi,
    tbar_complexity,
    tbar_yield_limit,
)
from ..materials import STEEL, Material, check_material, check_materials
from ..structure import Structure
from ..topologies.tbars import tbar
from ..validation import DEG, check_int, check_positive, check_radial_count, check_real
from ._common import building, design_curve, design_load, member_group, reference_mass
from .family import Family
from .result import DesignResult, MemberGroup
from .sizing import size_members
from .verification import DesignCheck

if TYPE_CHECKING:
    from ..statics.forces import MemberForces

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

#: Default angle of the designs (deg): tan(alpha) = 0.25, Examples 3.1-3.4 (book line 1624).
DEFAULT_ALPHA_DEG = math.degrees(math.atan(0.25))

#: Default epsilon of (3.11) of the designs: 0.05, Figs. 3.8 and 3.16 (book lines 1699, 1843).
DEFAULT_EPS = 0.05

#: Largest structure :func:`tbar_design` builds and sizes (members).
MAX_BUILD_MEMBERS = 5000

#: The note of the printed (3.27), which the built 3-D T-Bar does not follow.
_PRINTED_NOTE = ("(3.27) as printed keeps the planar forces t = f/(2 cos a), f_v = f tan a on "
                 "N/2 times the members; the built unit in equilibrium carries f/(N cos a) and "
                 "2 f tan a/N (ERRATA 12), so the masses differ")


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


def _solved_cases(s: Structure, n: int, alphas: np.ndarray, N: int, f: float
                  ) -> list[MemberForces]:
    r"""The n + 1 design cases of the built T-Bar, solved by the general solver.

    The loaded case with the strings and the radial bars slack (book line
    1580), then for each level i the prestress
    :math:`\bar t_i = f/(N\cos\alpha_i)` given to its strings, every other
    string and the radial bars of the other levels slack, no load (book line
    1648).
    """
    from ..statics.forces import solve_member_forces  # SciPy: imported when a case is solved

    radial, _, strings = _member_levels(n, N)
    string_idx = s.n_bars + np.arange(strings.size)
    cases = [solve_member_forces(s, zero=np.concatenate([np.arange(radial.size), string_idx]))]
    for i in range(1, n + 1):
        mine = string_idx[strings == i]
        t_bar = f / (N * math.cos(float(alphas[i - 1])))
        zero = np.concatenate([np.flatnonzero(radial != i), string_idx[strings != i]])
        cases.append(solve_member_forces(s, loads=0, given=dict.fromkeys(mine.tolist(), t_bar),
                                         zero=zero))
    return cases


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
    alphas, mu, angle = _checked_angles(n, alpha_deg, N, eps, aspect, length, printed)
    params |= angle | {"printed": bool(printed)}
    s = tbar(n, alphas, N=N, length=length, f=f)
    cases = _solved_cases(s, n, alphas, N, f)
    sized = size_members(s, material, cases=cases, bars="buckling")
    closed = mu * reference_mass(length, f, material)
    return DesignCheck.compare("tbar", params, closed_form=closed, numerical=sized.total_mass,
                               residuals=[c.residual for c in cases], members=s.n_members,
                               cases=len(cases), rtol=rtol,
                               note=_PRINTED_NOTE if printed and N > 2 else "")


def _checked_angles(n: int, alpha_deg: Any, N: int, eps: float, aspect: Any, length: float,
                    printed: bool) -> tuple[np.ndarray, float, dict[str, float]]:
    """The angles of the checked T-Bar, its closed-form mass ratio and the angle parameter
    (``aspect`` or ``alpha_deg``)."""
    if aspect is not None:
        if alpha_deg is not None or N != 2:
            raise StructureError("aspect (the constant-width column, (3.22)) fixes the angles "
                                 "of a planar T-Bar: give neither alpha_deg nor N != 2 with it")
        aspect = _aspect(aspect)
        alphas, _ = constant_width_angles(n, length, length / aspect)
        return alphas, constant_width_mass_ratio(n, aspect, eps), {"aspect": aspect}
    alpha = _angles("alpha_deg", math.radians(DEFAULT_ALPHA_DEG if alpha_deg is None
                                              else check_real("alpha_deg", alpha_deg)))
    return (np.full(n, alpha), tbar_mass_ratio(n, alpha, eps, N=N, printed=printed),
            {"alpha_deg": math.degrees(alpha)})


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
    order = (_constant_width_order(aspect, alpha_deg, N, eps, n, n_max, n_y, length)
             if aspect is not None else _constant_angle_order(alpha_deg, N, eps, n, n_max, n_y))
    parameters |= order.parameters
    notes += [*order.notes, f"yield limit (3.26): n** = {n_y:.4g}; the axial bars yield before "
              "they buckle beyond it"]
    if order.n > n_y:
        notes.append(f"n = {order.n} is beyond the yield limit: the buckling mass (3.17) "
                     "understates the axial bars")
    groups = tbar_member_groups(order.n, order.alphas, f, length, N=N, material=mat,
                                strings=smat)
    structure = None
    members = tbar_member_counts(order.n, N)["members"]
    if build and members <= MAX_BUILD_MEMBERS:
        structure = _sized_structure(order, N, f, length, mat, smat, aspect)
    elif build:
        notes.append(f"structure not built: {members} members exceed {MAX_BUILD_MEMBERS}")
    parameters |= {"n": order.n, "n_max": int(order.curve.n[-1])}
    return DesignResult(family="tbar", parameters=parameters, n=order.n, mass_ratio=order.mu,
                        curve=order.curve, groups=groups, structure=structure,
                        notes=tuple(notes))


class _Order(NamedTuple):
    """The complexity curve of a design, the order it uses and the angles of its levels."""

    curve: ComplexityCurve
    n: int
    alphas: np.ndarray
    mu: float
    parameters: dict[str, Any]
    notes: list[str]


def _constant_width_order(aspect: Any, alpha_deg: Any, N: int, eps: float, n: int | None,
                          n_max: int | None, n_y: float, length: float) -> _Order:
    """The constant-width column (3.22)-(3.23): its curve, order and angles."""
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
    notes = [f"constant width w = l0/{aspect:g}: levels 1..{k} reach the boundary (3.22), "
             f"deeper levels keep alpha_1 = {alphas[0] * DEG:.4g} deg"]
    if curve.local_minima.size > 1:
        notes.append("mu_n has several local minima "
                     f"({', '.join(str(int(v)) for v in curve.local_minima)}): (3.23) is not "
                     "differentiable at n = k, a zero slope need not be the optimum "
                     "(Example 3.6)")
    return _Order(curve, n_used, alphas, float(constant_width_mass_ratio(n_used, aspect, eps)),
                  {"aspect": aspect, "width": length / aspect, "k": k}, notes)


def _constant_angle_order(alpha_deg: Any, N: int, eps: float, n: int | None,
                          n_max: int | None, n_y: float) -> _Order:
    """Every level at ``alpha_deg``, (3.17)/(3.29): the curve, order and angles."""
    limit = tbar_angle_limit(N)
    deg = DEFAULT_ALPHA_DEG if alpha_deg is None else check_real("alpha_deg", alpha_deg)
    alpha = _angles("alpha_deg", math.radians(deg), limit,
                    f"a T-Bar with N = {N} saves mass only below this angle "
                    + ("(book line 1596)" if N == 2 else "(tan alpha < (2/N)^(1/5), "
                                                         "ERRATA 12)"))
    curve, n_used = design_curve(
        lambda top: tbar_complexity(alpha, eps, N=N, n_max=top, yield_limit=n_y), n, n_max)
    star = tbar_optimal_complexity(alpha, eps, N=N)
    notes = [f"stationary point n* = {star.continuous:.4g} ((3.20)/(3.30)), floor (3.21) "
             f"{star.floor}; the integer search gives n = {curve.optimal_n}"]
    if N > 2:
        printed = float(tbar_mass_ratio(n_used, alpha, eps, N=N, printed=True))
        notes.append(f"N = {N}: force-consistent mass, radial bars 2 f tan(a)/N and strings "
                     f"f/(N cos a) (ERRATA 12); the printed (3.27) gives mu = {printed:.6g}")
    return _Order(curve, n_used, np.full(n_used, alpha),
                  float(tbar_mass_ratio(n_used, alpha, eps, N=N)), {"alpha_deg": deg}, notes)


def _sized_structure(order: _Order, N: int, f: float, length: float, mat: Material,
                     smat: Material, aspect: Any) -> Structure:
    """The T-Bar of the design, sized for the loaded and the n prestress cases."""
    with (building("aspect", aspect, f"order-{order.n} T-Bar column") if aspect is not None
          else nullcontext()):
        s = tbar(order.n, order.alphas, N=N, length=length, f=f)
        cases = list(_case_forces(order.n, order.alphas, N, f))
    return size_members(s, mat, strings=smat, cases=cases, bars="buckling").apply(s)


def _largest_buildable(N: int) -> int:
    """The largest order whose T-Bar has at most MAX_BUILD_MEMBERS members."""
    n = 1
    while tbar_member_counts(n + 1, N)["members"] <= MAX_BUILD_MEMBERS:
        n += 1
    return n


#: The T-Bar family of ``tenseg design`` (:data:`tenseg.design.families.FAMILIES`).
FAMILY = Family(name="tbar", summary="T-Bar columns, planar or 3-D (Sec. 3.2)",
                design=tbar_design, check=check_tbar, generator=tbar,
                work_bytes_per_member=1200.0)
