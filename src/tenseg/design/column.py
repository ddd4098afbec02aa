r"""The prism-column design family (Sec. 3.7): ``tenseg design prism-column`` and its check.

A column of n stacked minimal regular prisms, each designed by the
small-displacement rule of Sec. 3.6.2.  The closed forms (the mass
(3.52)-(3.53), the bar optimum (3.54), (1.3), the mass there (3.55), the curve
over n) are in :mod:`tenseg.formulas.column`, and this module exports every
one of their names.  Its own are :func:`prism_column_design`,
:func:`check_prism_column`, the cross-validation against the generated, solved
and sized column, and the family's record :data:`FAMILY`.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..formulas.column import (
    _UNITS,
    _column_inputs,
    column_bar_optimum,
    column_mass_ratio,
    column_mass_ratios,
    column_optimal_mass_ratio,
    column_optimal_units,
)
from ..formulas.prism import prism_design_force_densities, prism_lengths
from ..materials import STEEL, Material, check_material
from ..structure import Structure
from ..topologies.columns import column
from ..validation import check_int
from ._common import building, design_curve, design_load, member_group, reference_mass
from .family import Family
from .result import DesignResult
from .sizing import size_members
from .verification import DesignCheck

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


def _column_cases(n: int, p: int, l0: float, w: float, f: float
                  ) -> tuple[Structure, list[Any]]:
    """The generated column and its prestress case: one vertical string given per unit."""
    from ..statics.forces import solve_member_forces  # SciPy: imported when it is solved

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
                design=prism_column_design, check=check_prism_column, generator=column,
                work_bytes_per_member=1200.0)
