r"""The Box design family (Sec. 3.4): unit-self-similar columns, ``tenseg design box``.

A unit-self-similar (USS) column fills an :math:`\ell_0\times w` space with
n Box, D-Bar or T-Bar units whose members reach the boundary.  The closed
forms (unit angles and forces, the C4T16 unit, mass ratios, the optimal
number of units (3.48), the two-bar-unit column of Chapter 1) are in
:mod:`tenseg.formulas.selfsimilar`, and this module exports every one of their
names.  Its own are :func:`box_design` (``tenseg design box``), the member
groups of a column (:func:`uss_member_groups`), :func:`check_box`, the
cross-validation against the built column, and the family's record
:data:`FAMILY`.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ..formulas.selfsimilar import (
    _UNITS,
    USS_UNITS,
    BoxUnitForces,
    C4T16Forces,
    USSMassRatio,
    _aspect,
    _unit,
    box_column_bar_mass,
    box_optimal_units,
    box_unit_forces,
    c4t16_forces,
    two_bar_column_units,
    uss_complexity,
    uss_mass_parts,
    uss_mass_ratio,
    uss_stationary_units,
    uss_unit_angle,
)
from ..materials import STEEL, Material, check_materials
from ..structure import Structure
from ..topologies.selfsimilar import uss_box, uss_dbar, uss_tbar
from ..validation import check_int, check_positive
from ._common import bar_group, building, design_curve, design_load, reference_mass, string_group
from .family import Family
from .result import DesignResult, MemberGroup
from .sizing import size_members
from .verification import DesignCheck

__all__ = [
    "DEFAULT_ASPECT",
    "FAMILY",
    "USS_UNITS",
    "BoxUnitForces",
    "C4T16Forces",
    "USSMassRatio",
    "box_column_bar_mass",
    "box_design",
    "box_optimal_units",
    "box_unit_forces",
    "c4t16_forces",
    "check_box",
    "two_bar_column_units",
    "uss_complexity",
    "uss_mass_parts",
    "uss_mass_ratio",
    "uss_member_groups",
    "uss_stationary_units",
    "uss_unit_angle",
]


# --------------------------------------------------------------------------------------
# Mass of unit-self-similar columns (Sec. 3.4) and the two-bar-unit column (Ch. 1)
# --------------------------------------------------------------------------------------

#: Default aspect ratio l0 / w of :func:`box_design` (the generators' l0 = 1, w = 0.25).
DEFAULT_ASPECT = 4.0


def uss_member_groups(n: int, aspect: float, f: float, length: float = 1.0, *,
                      unit: str = "box", material: Material = STEEL,
                      strings: Material | None = None) -> tuple[MemberGroup, ...]:
    r"""The members of a USS column of n units by kind, with their closed-form design.

    See :func:`uss_mass_parts` for the forces; groups sum to
    :math:`\mu_n` times the reference mass (:math:`2c_b\ell_0^2\sqrt f` for
    Box units, :math:`c_b\ell_0^2\sqrt f` for D-Bar and T-Bar units).
    Boundary strings carry nothing (mass 0).

    Parameters
    ----------
    n : int
        Units, >= 1.
    aspect : float
        :math:`\ell_0/w`.
    f, length : float
        Load on each loaded node (N) and :math:`\ell_0` (m).
    unit : {"box", "dbar", "tbar"}
    material, strings : Material

    Returns
    -------
    tuple of MemberGroup
    """
    n = check_int("n", n, 1, _UNITS)
    aspect = _aspect(aspect)
    f = check_positive("f", f, "the load of a loaded node, N")
    length = check_positive("length", length, "the column length l0, m")
    unit = _unit(unit)
    mat, smat = check_materials(material, strings)
    width = length / aspect
    L = length / n
    x = n / aspect
    sec = math.sqrt(1 + x * x)
    if unit == "box":
        groups = [bar_group("bars", 2 * n, L * sec, f * sec, mat),
                  string_group("end verticals", 2, width, f * x, smat)]
        if n > 1:
            groups.append(string_group("inner verticals", n - 1, width, 2 * f * x, smat))
        groups.append(string_group("sides (unloaded case)", 2 * n, L, f, smat))
        return tuple(groups)
    if unit == "dbar":
        groups = [bar_group("bars", 4 * n, L * sec / 2, f * sec / 2, mat),
                  string_group("axial strings (unloaded case)", 2 * n, L / 2, f, smat),
                  string_group("lateral strings", 2 * n, width / 2, f * x, smat)]
    else:
        groups = [bar_group("axial bars", 2 * n, L / 2, f, mat),
                  bar_group("radial bars (unloaded case)", 2 * n, width / 2, f * x, mat),
                  string_group("strings (unloaded case)", 4 * n, L * sec / 2, f * sec / 2,
                               smat)]
    if n > 1:
        groups.append(string_group("boundary strings", 2 * (n - 1), L, 0.0, smat))
    return tuple(groups)


def _uss_cases(structure: Any, unit: str, f: float, width: float, alpha: float) -> list[Any]:
    """Loaded and unloaded cases of a USS column, solved by solve_member_forces.

    Members are told apart by their geometry: Box sides are horizontal
    strings; D-Bar axial strings lie on the axis (y = 0), boundary strings on
    y = +-w/2; T-Bar radial bars are vertical, unit strings touch the axis.
    """
    from ..statics.forces import solve_member_forces  # SciPy: imported when it is solved

    X = structure.nodes
    ij = structure.members
    y0, y1 = X[1, ij[:, 0]], X[1, ij[:, 1]]
    tol = 1e-9 * width
    string = ~structure.is_bar
    on_axis = (np.abs(y0) < tol) & (np.abs(y1) < tol)
    boundary = string & (np.abs(np.abs(y0) - width / 2) < tol) \
        & (np.abs(np.abs(y1) - width / 2) < tol) & (np.abs(y1 - y0) < tol)
    if unit == "box":
        sides = np.flatnonzero(string & (np.abs(y1 - y0) < tol))
        return [solve_member_forces(structure, zero=sides),
                solve_member_forces(structure, loads=0, given={int(k): f for k in sides})]
    idle = np.flatnonzero(boundary)
    if unit == "dbar":
        axial = np.flatnonzero(string & on_axis)
        return [solve_member_forces(structure, zero=np.concatenate([axial, idle])),
                solve_member_forces(structure, loads=0, given={int(k): f for k in axial},
                                    zero=idle)]
    x0, x1 = X[0, ij[:, 0]], X[0, ij[:, 1]]
    radial = np.flatnonzero(structure.is_bar & (np.abs(x1 - x0) < tol))
    unit_strings = np.flatnonzero(string & ~boundary)
    t = f / (2 * math.cos(alpha))
    return [solve_member_forces(structure, zero=np.concatenate([radial,
                                                                np.flatnonzero(string)])),
            solve_member_forces(structure, loads=0, given={int(k): t for k in unit_strings},
                                zero=idle)]


def _uss_build(n: int, unit: str, length: float, width: float, f: float) -> Structure:
    gen = {"box": uss_box, "dbar": uss_dbar, "tbar": uss_tbar}[unit]
    return gen(n, length=length, width=width, f=f)


def _uss_reference(unit: str, length: float, f: float, material: Material) -> float:
    """The reference mass: two bars l0 x f (Box), one bar l0 x f (D-Bar, T-Bar), (3.7)."""
    return (2.0 if unit == "box" else 1.0) * reference_mass(length, f, material)


def _uss_inputs(aspect: Any, unit: Any, material: Any, strings: Any, eps: Any, length: Any
                ) -> tuple[float, str, Material, Material, float, float, float]:
    """The checked inputs of :func:`box_design` and :func:`check_box`, and the load (3.11)."""
    aspect, unit = _aspect(aspect), _unit(unit)
    mat, smat = check_materials(material, strings)
    return (aspect, unit, mat, smat, *design_load(eps, length, mat, smat))


def box_design(*, n: int | None = None, aspect: float = DEFAULT_ASPECT, eps: float = 0.05,
               unit: str = "box", material: Material = STEEL, strings: Material | None = None,
               length: float = 1.0, build: bool = True) -> DesignResult:
    r"""Minimal-mass unit-self-similar column of Box (or D-Bar, T-Bar) units (Sec. 3.4).

    The load on each loaded node follows from :math:`\epsilon` (3.11); the
    mass ratio is :func:`uss_mass_ratio` (bars and strings), the optimum its
    true integer argmin (:func:`uss_complexity`); (3.48) (bars only) is in
    the notes.  The column of that n is built (:func:`tenseg.topologies.uss_box`,
    ``uss_dbar``, ``uss_tbar``), its loaded and unloaded cases solved by
    :func:`~tenseg.statics.solve_member_forces` and sized by
    :func:`~tenseg.design.sizing.size_members`.

    Parameters
    ----------
    n : int, optional
        Units (>= 1); default the optimum.
    aspect : float
        :math:`\ell_0/w > 0`; default 4 (the generators' 1 m x 0.25 m).
    eps : float
        :math:`\epsilon > 0`; default 0.05 (as Figs. 3.20, 3.23).
    unit : {"box", "dbar", "tbar"}
        Fig. 3.24, 3.25 or 3.26.
    material, strings : Material
    length : float
        :math:`\ell_0` (m).
    build : bool
        Build and size the column.

    Returns
    -------
    DesignResult
    """
    aspect, unit, mat, smat, eps, length, f = _uss_inputs(aspect, unit, material, strings, eps,
                                                          length)
    if n is not None:
        n = check_int("n", n, 1, _UNITS)
    curve, n_used = design_curve(lambda top: uss_complexity(aspect, eps, unit=unit, n_max=top),
                                 n)
    width = length / aspect
    mu = float(uss_mass_ratio(n_used, aspect, eps, unit=unit))
    with building("aspect", aspect, f"{unit} column"):
        groups = uss_member_groups(n_used, aspect, f, length, unit=unit, material=mat,
                                   strings=smat)
    star = uss_stationary_units(aspect, unit=unit)
    bars_only = uss_complexity(aspect, 0.0, unit=unit).optimal_n
    ref = "two bars l0 carrying f each" if unit == "box" else "one bar l0 carrying f"
    notes = [f"f = {f:.6g} N on each loaded node from eps = {eps:g} (3.11); mass ratio over "
             f"{ref} (3.7)",
             f"bars only: stationary n = {star:.4g} "
             + ("(3.48)" if unit != "tbar" else "((2/3)^(2/5) l0/w)")
             + f", integer optimum {bars_only}; with the strings the optimum is "
             f"n = {curve.optimal_n}"]
    structure = None
    if build:
        with building("aspect", aspect, f"{unit} column"):
            s = _uss_build(n_used, unit, length, width, f)
            cases = _uss_cases(s, unit, f, width, math.atan(n_used / aspect))
        sizing = size_members(s, mat, strings=smat, cases=cases, bars="buckling")
        if np.any(sizing.radius == 0):
            rmin = float(sizing.radius[sizing.radius > 0].min())
            notes.append(f"boundary strings carry nothing in both cases; the built structure "
                         f"gives them the smallest sized radius {rmin:.3g} m (not in the mass "
                         "ratio)")
            structure = sizing.apply(s, minimum_radius=rmin)
        else:
            structure = sizing.apply(s)
    parameters = {"n": n_used, "aspect": aspect, "eps": eps, "unit": unit, "length": length,
                  "width": width, "load": f, "material": mat.name, "strings": smat.name}
    return DesignResult(family="box", parameters=parameters, n=n_used, mass_ratio=mu,
                        curve=curve, groups=groups, structure=structure, notes=tuple(notes))


def check_box(*, n: int = 3, aspect: float = DEFAULT_ASPECT, eps: float = 0.05,
              unit: str = "box", material: Material = STEEL, strings: Material | None = None,
              length: float = 1.0, rtol: float = 1e-9) -> DesignCheck:
    r"""Cross-validate the USS column mass (:func:`uss_mass_ratio`) against the built column.

    Build the column of n units (:func:`tenseg.topologies.uss_box`,
    ``uss_dbar`` or ``uss_tbar``), solve the loaded case (Box sides, D-Bar
    axial strings, T-Bar radial bars and strings slack) and the unloaded
    case (Box sides at :math:`f`, D-Bar axial strings at :math:`f`, T-Bar
    strings at :math:`f/(2\cos\alpha)`; boundary strings slack) with
    :func:`~tenseg.statics.solve_member_forces`, size with
    :func:`~tenseg.design.sizing.size_members`, and compare the total with
    :math:`\mu_n` times the reference mass.  Nothing is dropped: they agree
    to rounding.  The book's (3.48) drops the strings; see
    :func:`uss_mass_parts`.

    Returns
    -------
    DesignCheck
    """
    n = check_int("n", n, 1, _UNITS)
    aspect, unit, mat, smat, eps, length, f = _uss_inputs(aspect, unit, material, strings, eps,
                                                          length)
    width = length / aspect
    s = _uss_build(n, unit, length, width, f)
    cases = _uss_cases(s, unit, f, width, math.atan(n / aspect))
    sizing = size_members(s, mat, strings=smat, cases=cases, bars="buckling")
    closed = float(uss_mass_ratio(n, aspect, eps, unit=unit)) * _uss_reference(unit, length, f,
                                                                               mat)
    params = {"n": n, "aspect": aspect, "eps": eps, "unit": unit, "length": length, "load": f}
    return DesignCheck.compare("box", params, closed_form=closed, numerical=sizing.total_mass,
                               residuals=[c.residual for c in cases], members=s.n_members,
                               cases=len(cases), rtol=rtol)


#: The Box family of ``tenseg design`` (:data:`tenseg.design.families.FAMILIES`).
FAMILY = Family(name="box", summary="unit-self-similar Box columns (Sec. 3.4.1, (3.48))",
                design=box_design, check=check_box, generator=uss_box,
                work_bytes_per_member=1000.0)
