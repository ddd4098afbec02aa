r"""The prism design family (Secs. 3.6.2, Chapter 1): ``tenseg design prism`` and its check.

A minimal regular p-bar prism under a crushing load: the book's
small-displacement design at the twist (3.50) with the mass (3.51) (ERRATA 15),
or the exact loaded prism at a larger twist with the bar mass (1.1).  The
closed forms (twists, force densities (3.49), (3.66), lengths (1.2), masses)
are in :mod:`tenseg.formulas.prism`, and this module exports every one of
their names.  Its own are :func:`prism_design` (``tenseg design prism``),
:func:`check_prism`, the cross-validation against the general machinery, and
the family's record :data:`FAMILY`.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..errors import StructureError
from ..formulas._common import check_magnitude
from ..formulas.prism import (
    TWIST_TOL,
    PrismForceDensities,
    PrismLengths,
    PrismMassRatio,
    check_aspect,
    check_bar_count,
    check_design_bar_count,
    check_eps,
    check_loaded_twist,
    prism_admissible_twist,
    prism_bar_mass,
    prism_design_force_densities,
    prism_force_densities,
    prism_lengths,
    prism_loaded_force_densities,
    prism_loaded_twist_range,
    prism_mass_ratio,
    prism_twist,
)
from ..materials import STEEL, Material, check_material
from ..structure import Structure
from ..topologies.prism import loaded_prism, regular_prism
from ..validation import check_real
from ._common import building, design_load, member_group, reference_mass
from .family import Family
from .result import DesignResult
from .sizing import size_members
from .verification import DesignCheck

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
                 ) -> tuple[Structure, list[Any]]:
    """The generated prism and its design cases solved by the general solver."""
    from ..statics.forces import solve_member_forces  # SciPy: imported when it is solved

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
                design=prism_design, check=check_prism, generator=regular_prism,
                work_bytes_per_member=2000.0)
