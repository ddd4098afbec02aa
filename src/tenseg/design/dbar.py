r"""The D-Bar design family (Sec. 3.3): ``tenseg design dbar`` and its check.

A D-Bar of order n replaces a bar of length :math:`\ell_0` by n levels of
D-Bar units (Fig. 3.4): the closed forms (geometry and forces (3.31)-(3.38),
mass ratios (3.35)-(3.47), the stationary point (3.42)-(3.43) with ERRATA 13,
the integer search, the yield limit (3.44)-(3.45)) are in
:mod:`tenseg.formulas.dbar`, and this module exports every one of their names.
Its own are :func:`dbar_design` (``tenseg design dbar``), the member groups
of a design, :func:`check_dbar`, the cross-validation against the built,
solved and sized structure (``--verify``), and the family's record
:data:`FAMILY`.

Masses are over :math:`m(\ell_0) = c_b\ell_0^2\sqrt{f(\ell_0)}`, the bar of
the same length and buckling load (3.7); :math:`\epsilon` is (3.11).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..errors import StructureError
from ..formulas.complexity import ComplexityCurve
from ..formulas.dbar import (
    DBarComplexity,
    DBarMassRatio,
    DBarUnitForces,
    DBarUnitLengths,
    _angles,
    _orders,
    dbar_angle_limit,
    dbar_bar_force_ratio,
    dbar_complexity,
    dbar_mass_parts,
    dbar_mass_ratio,
    dbar_mass_ratio_levels,
    dbar_optimal_complexity,
    dbar_unit_forces,
    dbar_unit_lengths,
    dbar_unit_mass_ratio,
    dbar_yield_limit,
    dbar_yield_volume,
)
from ..materials import STEEL, Material, check_materials
from ..topologies.dbars import dbar
from ..validation import DEG, check_int, check_positive, check_radial_count, check_real
from ._common import bar_group, design_curve, design_load, reference_mass, string_group
from .family import Family
from .result import DesignResult, MemberGroup
from .sizing import size_members
from .verification import DesignCheck

__all__ = [
    "DEFAULT_ALPHA_DEG",
    "DEFAULT_EPS",
    "FAMILY",
    "MAX_BUILD_BARS",
    "MAX_DESIGN_ORDER",
    "DBarComplexity",
    "DBarMassRatio",
    "DBarUnitForces",
    "DBarUnitLengths",
    "check_dbar",
    "dbar_angle_limit",
    "dbar_bar_force_ratio",
    "dbar_complexity",
    "dbar_design",
    "dbar_mass_parts",
    "dbar_mass_ratio",
    "dbar_mass_ratio_levels",
    "dbar_member_groups",
    "dbar_optimal_complexity",
    "dbar_unit_forces",
    "dbar_unit_lengths",
    "dbar_unit_mass_ratio",
    "dbar_yield_limit",
    "dbar_yield_volume",
]

#: Largest order a design accepts: the members of level n are about 2^-n l0 long, below
#: 1e-60 l0 beyond it (no structure; the closed forms would underflow).
MAX_DESIGN_ORDER = 200
_TOO_FINE = f"; at most {MAX_DESIGN_ORDER}: deeper levels have members below 1e-60 l0"


# --------------------------------------------------------------------------------------
# Design (tenseg design dbar) and cross-validation (tenseg design dbar --verify)
# --------------------------------------------------------------------------------------

#: Default bar angle of :func:`dbar_design` (deg): Fig. 3.17 (book line 1893).
DEFAULT_ALPHA_DEG = 15.0
#: Default :math:`\epsilon` of :func:`dbar_design`: Figs. 3.20 and 3.23 (book lines 1979, 2052).
DEFAULT_EPS = 0.05
#: :func:`dbar_design` builds and sizes the structure up to this many bars.
MAX_BUILD_BARS = 1024


def dbar_member_groups(n: int, alpha: Any, f: float, length: float = 1.0, *, N: int = 2,
                       material: Material = STEEL,
                       strings: Material | None = None) -> tuple[MemberGroup, ...]:
    r"""The members of a D-Bar of order n by kind, with their closed-form design (Sec. 3.3).

    Level i (1..n) replaces :math:`(2N)^{i-1}` bars of length
    :math:`\ell_{i-1}` carrying :math:`f(\ell_{i-1})`; its axial strings are
    sized by the prestress :math:`\bar t(s_i) = f(\ell_{i-1})` (book lines
    1912, 1955), its lateral strings by (3.32) (the same in both cases); the
    :math:`(2N)^n` bars of the last level by buckling (3.7) under
    :math:`f(\ell_n)` (3.38).  Planar units have two axial halves
    :math:`s_i` and two lateral halves :math:`s_{vi}`; spatial units one
    axial string :math:`2s_i` end to end and a ring of N strings (ERRATA 14).
    n = 0 is the single bar.  The masses sum to :math:`\mu_n m(\ell_0)`,
    (3.40).

    Parameters
    ----------
    n : int
        Order, >= 0.
    alpha : float or sequence of n floats
        Bar angle(s) (rad), in :math:`(0, \pi/2)`.
    f, length : float
        :math:`f(\ell_0)` (N) and :math:`\ell_0` (m).
    N : int
        Bars per loaded node.
    material, strings : Material
        Bar and string materials (strings default to the bars').

    Returns
    -------
    tuple of MemberGroup
        Level by level (axial, lateral), then the bars.
    """
    n = _orders(n)
    N = check_radial_count(N)
    f = check_positive("f", f, "the compressive load f(l0), N")
    length = check_positive("length", length, "l0, m")
    mat, smat = check_materials(material, strings)
    alphas = _angles("alpha", np.full(n, alpha, dtype=float) if np.ndim(alpha) == 0
                     else np.asarray(alpha, dtype=float))
    if np.shape(alphas) != (n,):
        raise StructureError(f"alpha must be one angle or {n} angles (one per level); got "
                             f"{np.size(alphas)}")
    if n == 0:
        return (bar_group("bar l0", 1, length, f, mat),)
    groups = []
    ell, force = length, f
    for i, a in enumerate(alphas, start=1):
        units = (2 * N) ** (i - 1)
        L = dbar_unit_lengths(ell, float(a), N=N)
        F = dbar_unit_forces(float(a), force, N=N, case="unloaded")
        if N == 2:
            groups.append(string_group(f"axial strings s_{i}", 2 * units, L.axial, F.axial, smat))
            groups.append(string_group(f"lateral strings s_v{i}", 2 * units, L.lateral,
                                       F.lateral, smat))
        else:
            groups.append(string_group(f"axial strings 2 s_{i}", units, 2 * L.axial, F.axial,
                                       smat))
            groups.append(string_group(f"ring strings s_v{i}", N * units, L.lateral, F.lateral,
                                       smat))
        ell, force = L.bar, F.bar
    groups.append(bar_group(f"bars level {n}", (2 * N) ** n, ell, force, mat))
    return tuple(groups)


def _dbar_axial_strings(n: int, N: int) -> list[np.ndarray]:
    """Member indices (bars first) of each level's axial strings in ``dbar(n, N=N)``.

    The generator adds the last level's bars first, then per level: planar
    [axial P-c, axial c-Q, lateral, lateral] (one block of units each);
    spatial [axial, ring of N] per unit block.
    """
    start = (2 * N) ** n
    out = []
    for i in range(1, n + 1):
        units = (2 * N) ** (i - 1)
        axial = 2 * units if N == 2 else units
        out.append(np.arange(start, start + axial))
        start += 4 * units if N == 2 else (N + 1) * units
    return out


def _dbar_cases(structure: Any, n: int, alphas: np.ndarray, N: int, f: float) -> list[Any]:
    r"""The design cases of a D-Bar, solved by :func:`~tenseg.statics.solve_member_forces`.

    The loaded case (every axial string slack, :math:`t(s_i) = 0`) and, for
    each level i, the unloaded case in which the units of level i hold the
    prestress :math:`\bar t(s_i) = f(\ell_{i-1})` in their axial strings
    (each unit with its sub-units is self-equilibrated) and every other
    axial string is slack.  Sizing each member for its largest force over
    these n + 1 cases is the book's sizing (book lines 1912, 1955).
    """
    from ..statics.forces import solve_member_forces

    axial = _dbar_axial_strings(n, N)
    every = np.concatenate(axial)
    cases = [solve_member_forces(structure, zero=every)]
    carried = f / np.concatenate([[1.0], np.cumprod(N * np.cos(alphas))])
    for i, idx in enumerate(axial):
        others = np.setdiff1d(every, idx)
        cases.append(solve_member_forces(structure, loads=0,
                                         given={int(k): float(carried[i]) for k in idx},
                                         zero=others))
    return cases


def _check_alpha_deg(alpha_deg: Any) -> Any:
    """Degrees in (0, 90): a float, or one per level."""
    if np.ndim(alpha_deg) == 0:
        return check_real("alpha_deg", alpha_deg, low=0.0, high=90.0, low_open=True,
                          high_open=True, hint="bar angle to the axis, deg")
    return _angles("alpha", np.radians(np.asarray(alpha_deg, dtype=float))) * DEG


def dbar_design(*, n: int | None = None, alpha_deg: float | None = None,
                eps: float = DEFAULT_EPS, N: int = 2, material: Material = STEEL,
                strings: Material | None = None, length: float = 1.0,
                n_max: int | None = None, build: bool = True) -> DesignResult:
    r"""Minimal-mass D-Bar design (Sec. 3.3): the optimal order, its members and structure.

    The load follows from :math:`\epsilon` (3.11),
    :math:`f(\ell_0) = (\epsilon c_b\ell_0/c_s)^2`; the mass ratio is (3.41)
    (planar) or (3.46) (N bars per node) at a constant angle; the optimum is
    the true integer argmin of :math:`\mu_n` (:func:`dbar_complexity`) up to
    the yield limit (3.44) (:func:`dbar_yield_limit`).  The structure of
    that order is built with :func:`tenseg.topologies.dbar`, its loaded case
    and one prestress case per level are solved by
    :func:`~tenseg.statics.solve_member_forces`, and every member is sized by
    :func:`~tenseg.design.sizing.size_members` (bars by buckling, strings by
    yield); its mass equals the closed form (see :func:`check_dbar`).

    Parameters
    ----------
    n : int, optional
        Order (>= 0; 0 is the bar itself); default the optimum.
    alpha_deg : float, optional
        Bar angle of every level (deg), in (0, 90); default 15 (Fig. 3.17).
        Mass is saved only below :func:`dbar_angle_limit` (29.48 deg planar,
        19.25 deg for N = 3).
    eps : float
        :math:`\epsilon > 0` of (3.11); default 0.05 (Figs. 3.20, 3.23).
    N : int
        Bars per loaded node: 2 planar, >= 3 spatial.
    material, strings : Material
        Bar and string materials (strings default to the bars').
    length : float
        :math:`\ell_0` (m).
    n_max : int, optional
        Largest order of the curve (default: 12 or four past the stationary
        point).
    build : bool
        Build and size the structure (only up to :data:`MAX_BUILD_BARS` bars).

    Returns
    -------
    DesignResult
    """
    alpha_deg = DEFAULT_ALPHA_DEG if alpha_deg is None else _check_alpha_deg(alpha_deg)
    if np.ndim(alpha_deg) != 0:
        raise StructureError("alpha_deg must be one angle (deg) for dbar_design: the closed "
                             "forms (3.41)-(3.46) assume a constant angle")
    a = math.radians(alpha_deg)
    N = check_radial_count(N)
    mat, smat = check_materials(material, strings)
    eps, length, f = design_load(eps, length, mat, smat)
    if n is not None:
        n = check_int("n", n, 1, "order of the D-Bar: levels of D-Bar units" + _TOO_FINE,
                      maximum=MAX_DESIGN_ORDER)
    if n_max is not None:
        n_max = check_int("n_max", n_max, 1, "the largest D-Bar order of the curve" + _TOO_FINE,
                          maximum=MAX_DESIGN_ORDER)
    n_y = dbar_yield_limit(a, f, length, N=N, material=mat)
    curve, n_used = design_curve(
        lambda top: dbar_complexity(a, eps, N=N, n_max=top, yield_limit=n_y), n, n_max)
    mu = float(dbar_mass_ratio(n_used, a, eps, N=N))
    groups = dbar_member_groups(n_used, a, f, length, N=N, material=mat, strings=smat)
    notes = _design_notes(a, alpha_deg, eps, N, f, length, n_y, n_used, curve)
    structure = None
    if build and n_used >= 1 and (2 * N) ** n_used <= MAX_BUILD_BARS:
        s = dbar(n_used, a, N=N, length=length, f=f)
        cases = _dbar_cases(s, n_used, np.full(n_used, a), N, f)
        structure = size_members(s, mat, strings=smat, cases=cases, bars="buckling").apply(s)
    elif build and n_used >= 1:
        notes.append(f"structure not built: {(2 * N) ** n_used} bars exceed {MAX_BUILD_BARS}")
    parameters = {"n": n_used, "alpha_deg": float(alpha_deg), "eps": eps, "N": N,
                  "length": length, "load": f, "material": mat.name, "strings": smat.name,
                  "n_max": int(curve.n[-1])}
    return DesignResult(family="dbar", parameters=parameters, n=n_used, mass_ratio=mu,
                        curve=curve, groups=groups, structure=structure, notes=tuple(notes))


def _design_notes(a: float, alpha_deg: float, eps: float, N: int, f: float, length: float,
                  n_y: float, n_used: int, curve: ComplexityCurve) -> list[str]:
    """What the D-Bar design assumes and where its closed forms stop holding."""
    limit = dbar_angle_limit(N)
    notes = [f"f(l0) = {f:.6g} N from eps = {eps:g} (3.11) on l0 = {length:g} m",
             "bars sized by Euler buckling (3.7) in the loaded case; axial strings s_i by the "
             "prestress t(s_i) = f(l_{i-1}) of their own unit (book lines 1912, 1955), lateral "
             "strings by (3.32)"]
    if N > 2:
        notes.append("spatial unit: ring strings s_vi = 2 l_i sin(alpha) sin(pi/N) carrying "
                     "f(l_i) sin(alpha) / sin(pi/N), the book's cos(pi/(2N)) corrected "
                     "(ERRATA 14); the mass is unaffected")
    if a >= limit:
        notes.append(f"alpha = {alpha_deg:g} deg is not below the angle limit "
                     f"{limit * DEG:.4g} deg (3.35)/(3.47): every D-Bar of this angle is "
                     "heavier than the bar it replaces")
    else:
        star = dbar_optimal_complexity(a, eps, N=N)
        notes.append(f"stationary point (3.42) n* = {star.continuous:.4g}, floor (3.43) "
                     f"{star.floor}, with sin^2(alpha) in the denominator (ERRATA 13); the "
                     f"integer search gives n = {curve.optimal_n}")
    if math.isfinite(n_y):
        notes.append(f"yield limit (3.44): the last level's bars yield before they buckle for "
                     f"n > {n_y:.4g}")
        if n_used > n_y:
            notes.append(f"n = {n_used} is beyond the yield limit: (3.41) underestimates the "
                         "bar mass")
    return notes


def check_dbar(*, n: int = 3, alpha_deg: Any = 15.0, eps: float = DEFAULT_EPS, N: int = 2,
               material: Material = STEEL, strings: Material | None = None,
               length: float = 1.0, rtol: float = 1e-9) -> DesignCheck:
    r"""Cross-validate (3.40)/(3.41)/(3.46) against the built, solved and sized D-Bar.

    Build :func:`tenseg.topologies.dbar` of order n under
    :math:`f(\ell_0)` from :math:`\epsilon` (3.11); solve the loaded case and
    one prestress case per level (each level's units holding
    :math:`\bar t(s_i) = f(\ell_{i-1})` in their axial strings, every other
    axial string slack) with :func:`~tenseg.statics.solve_member_forces`;
    size every member for its largest force (bars by buckling, strings by
    yield) with :func:`~tenseg.design.sizing.size_members`; compare the total
    with :math:`\mu_n m(\ell_0)`.  Nothing is dropped: they agree to
    rounding.  (With only the generator's two cases, loaded and level-1
    prestress, the axial strings of levels >= 2 carry nothing and the built
    structure is lighter by :math:`\epsilon\sum_{i=2}^n\sec^{2(i-1)}\alpha\,m(\ell_0)`:
    the book sizes them by their own unit's prestress.)

    Parameters
    ----------
    n : int
        Order, >= 1.
    alpha_deg : float or sequence of n floats
        Bar angle(s) (deg); a sequence checks (3.40).
    eps, N, material, strings, length
        As in :func:`dbar_design`.
    rtol : float
        Agreement asked for.

    Returns
    -------
    DesignCheck
    """
    n = check_int("n", n, 1, "order of the D-Bar")
    deg = _check_alpha_deg(alpha_deg)
    alphas = np.radians(np.full(n, deg) if np.ndim(deg) == 0 else np.asarray(deg))
    if alphas.shape != (n,):
        raise StructureError(f"alpha_deg must be one angle or {n} angles (one per level); got "
                             f"{alphas.size}")
    N = check_radial_count(N)
    mat, smat = check_materials(material, strings)
    eps, length, f = design_load(eps, length, mat, smat)
    s = dbar(n, alphas if np.ndim(deg) else float(alphas[0]), N=N, length=length, f=f)
    cases = _dbar_cases(s, n, alphas, N, f)
    sizing = size_members(s, mat, strings=smat, cases=cases, bars="buckling")
    mu = (dbar_mass_ratio(n, float(alphas[0]), eps, N=N) if np.ndim(deg) == 0
          else dbar_mass_ratio_levels(alphas, eps, N=N))
    closed = mu * reference_mass(length, f, mat)
    params = {"n": n, "alpha_deg": deg if np.ndim(deg) == 0 else [float(x) for x in deg],
              "eps": eps, "N": N, "length": length, "load": f}
    return DesignCheck.compare("dbar", params, closed_form=closed, numerical=sizing.total_mass,
                               residuals=[c.residual for c in cases], members=s.n_members,
                               cases=len(cases), rtol=rtol)


#: The D-Bar family of ``tenseg design`` (:data:`tenseg.design.families.FAMILIES`).
FAMILY = Family(name="dbar", summary="D-Bar columns, planar or 3-D (Sec. 3.3)",
                design=dbar_design, check=check_dbar, generator=dbar,
                # with many bars at a node (large N) the dense blocks of the factorisation
                # dominate: the solve's own estimate (resources.normal_matrix_bytes) sees them
                work_bytes_per_member=1500.0)
