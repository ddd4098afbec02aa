r"""The plate design family (Sec. 3.8): ``tenseg design plate`` and its check.

A hexagonal plate of three-bar minimal prisms under a crushing load.  The
closed forms (offsets of neighbouring units (3.56)-(3.60), counts (3.64), the
overlap factor (3.65), the mass (3.62)-(3.63) and its curve over the rings)
are in :mod:`tenseg.formulas.plate`, and this module exports every one of
their names.  Its own are :func:`plate_design`, :func:`check_plate`, the
cross-validation against the generated, solved and sized plate, and the
family's record :data:`FAMILY`.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..formulas.plate import (
    PLATE_AREA_FACTOR_LIMIT,
    PLATE_UNIT_SPACING,
    PlateOffset,
    _area_ratio,
    _check_design_rings,
    check_area_ratio,
    hexagonal_plate_mass_ratio,
    hexagonal_plate_units,
    plate_area_factor,
    plate_mass_ratio,
    plate_mass_ratios,
    plate_offset,
    plate_unit_radius,
)
from ..formulas.prism import prism_design_force_densities, prism_lengths
from ..materials import STEEL, Material, check_material
from ..structure import Structure
from ..topologies.plates import plate
from ..validation import check_choice
from ._common import building, design_curve, design_load, member_group, reference_mass
from .family import Family
from .result import DesignResult
from .sizing import size_members
from .verification import DesignCheck

__all__ = ["FAMILY", "PLATE_AREA_FACTOR_LIMIT", "PLATE_BUILD_LIMIT", "PLATE_DEFAULTS",
           "PLATE_UNIT_SPACING", "PlateOffset", "check_area_ratio", "check_plate",
           "hexagonal_plate_mass_ratio", "hexagonal_plate_units", "plate_area_factor",
           "plate_design", "plate_mass_ratio", "plate_mass_ratios", "plate_offset",
           "plate_unit_radius"]

#: Defaults of :func:`plate_design`: Fig. 3.42's epsilon and middle area ratio.
PLATE_DEFAULTS = {"area_ratio": 10.0, "eps": 0.05}

#: Plates of more rings than this are designed but not built.
PLATE_BUILD_LIMIT = 12


def _plate_cases(rings: int, topology: str, r: float, l0: float, f: float
                 ) -> tuple[Structure, list[Any]]:
    """The generated plate and its prestress case: one vertical string given per prism."""
    from ..statics.forces import solve_member_forces  # SciPy: imported when it is solved

    s = plate(rings, topology=topology, r=r, h=l0)
    n = hexagonal_plate_units(rings)
    fd = prism_design_force_densities(3, f / n, l0)
    # members: 3n bars, then 9 strings per prism (bottom, top, vertical), then split pieces
    kv = 3 * n + 9 * np.arange(n) + 6
    given = {int(k): float(fd.gamma_v * s.lengths[k]) for k in kv}
    return s, [solve_member_forces(s, loads=0, given=given)]


def plate_design(*, rings: int | None = None, area_ratio: float = PLATE_DEFAULTS["area_ratio"],
                 eps: float = PLATE_DEFAULTS["eps"], material: Material = STEEL,
                 length: float = 1.0, topology: str = "A", rings_max: int | None = None,
                 build: bool = True) -> DesignResult:
    r"""Minimal-mass hexagonal plate of three-bar prisms under a crushing load (Secs. 3.8.3-3.8.4).

    The plate of thickness :math:`\ell_0` = ``length`` covers
    :math:`A = (A/\ell_0^2)\,\ell_0^2` with :math:`n = 1 + 3n_r(n_r-1)` prisms
    (3.64) of height :math:`\ell_0` and radius :math:`r = \sqrt{A/(\xi n\pi)}`
    (:func:`plate_unit_radius`); the crushing load :math:`f(\ell_0)` of
    :math:`\epsilon` (3.11) is shared by the n prisms, each designed by the
    small-displacement rule of Sec. 3.6.2 (:math:`f_v^z = f/(3n)`).  The mass
    ratio is (3.62)-(3.63) with (3.65) and :math:`z^4 = A/\ell_0^2` (ERRATA 17);
    without ``rings`` the design takes the integer optimum over
    :math:`n_r = 2..` ``rings_max`` (:func:`plate_mass_ratios`).  Topologies A
    and B have the same mass.

    Parameters
    ----------
    rings : int, optional
        :math:`n_r \ge 2`; default the optimum.
    area_ratio : float
        :math:`A/\ell_0^2 > 0`; default 10 (Fig. 3.42).
    eps : float
        :math:`\epsilon > 0`; default 0.05 (Fig. 3.42).
    material : Material
        Bars and strings (default steel).
    length : float
        Plate thickness :math:`\ell_0` (m).
    topology : {"A", "B"}
        How the prisms connect (Secs. 3.8.1-3.8.2); only the built plate differs.
    rings_max : int, optional
        Largest :math:`n_r` of the curve.
    build : bool
        Build, solve (one vertical string given per prism) and size the plate
        (up to :data:`PLATE_BUILD_LIMIT` rings).

    Returns
    -------
    DesignResult
        ``n`` is the ring count :math:`n_r`; ``parameters["units"]`` the prism
        count.  Groups: bars, top and bottom strings (whole; the built plate
        splits those that hold a neighbour's node, with the same tension and
        total length) and vertical strings.
    """
    mat = check_material("material", material)
    z4 = _area_ratio(area_ratio)
    e, l0, f = design_load(eps, length, mat)
    check_choice("topology", topology, ("A", "B"))
    if rings is not None:
        rings = _check_design_rings(rings)
        if rings_max is not None:
            rings_max = max(_check_design_rings(rings_max, "rings_max"), rings)
    curve, nr = design_curve(lambda top: plate_mass_ratios(z4, e, rings_max=top), rings,
                             rings_max)
    n = hexagonal_plate_units(nr)
    r = plate_unit_radius(nr, z4, l0)
    fd = prism_design_force_densities(3, f / n, l0)
    lens = prism_lengths(3, radius=r, height=l0)
    groups = (
        member_group("bars", "bar", 3 * n, lens.bar, fd.lambda_b * lens.bar, mat),
        member_group("bottom strings", "string", 3 * n, lens.ring, fd.gamma_b * lens.ring, mat),
        member_group("top strings", "string", 3 * n, lens.ring, fd.gamma_t * lens.ring, mat),
        member_group("vertical strings", "string", 3 * n, lens.vertical,
                     fd.gamma_v * lens.vertical, mat),
    )
    structure = None
    if build and nr <= PLATE_BUILD_LIMIT:
        with building("area_ratio", z4, f"{nr}-ring plate"):
            s, cases = _plate_cases(nr, topology, r, l0, f)
        structure = size_members(s, mat, cases=cases).apply(s)
    xi = float(plate_area_factor(nr))
    mu = hexagonal_plate_mass_ratio(nr, z4, e).total
    notes = (
        "prisms by the small-displacement rule of Sec. 3.6.2 with f_v^z = f/(3n)",
        "z^4 = A/l0^2 (ERRATA 17: the printed z^2 = sqrt(A/l0) is dimensionally inconsistent)",
        f"xi(n_r) = {xi:.4g} from (3.65) with A = xi n pi r^2 of (3.62); (3.65) takes the unit "
        "area as 3 r^2 cos(pi/6), not pi r^2",
        "mu is relative to a single bar under the lumped load and need not be below 1 "
        "(book line 2373)",
    )
    params = {"rings": nr, "units": n, "area_ratio": z4, "eps": e, "material": mat.name,
              "length": l0, "area": z4 * l0**2, "radius": r, "xi": xi, "load": f,
              "topology": topology, "alpha_deg": 30.0}
    return DesignResult(family="plate", parameters=params, n=nr, mass_ratio=float(mu),
                        curve=curve, groups=groups, structure=structure, notes=notes)


def check_plate(*, rings: int = 3, area_ratio: float = PLATE_DEFAULTS["area_ratio"],
                eps: float = PLATE_DEFAULTS["eps"], material: Material = STEEL,
                length: float = 1.0, topology: str = "A", rtol: float = 1e-9) -> DesignCheck:
    r"""Cross-validate (3.62)-(3.65) against the generated, solved and sized hexagonal plate.

    :func:`tenseg.topologies.plate` builds the plate of :math:`n_r` rings with
    the design radius; its n self-stresses (one per prism) are fixed by giving
    one vertical string of each prism its tension and the rest is solved by
    :func:`tenseg.statics.solve_member_forces` (loads 0); every member is
    sized by :func:`tenseg.design.sizing.size_members`.  Strings split at a
    neighbour's node keep their tension and total length, so string mass is
    unchanged and nothing is dropped: the two agree to rounding.

    Parameters
    ----------
    rings, area_ratio, eps, material, length, topology
        As :func:`plate_design` (``rings`` required here, default 3).
    rtol : float

    Returns
    -------
    DesignCheck
    """
    mat = check_material("material", material)
    nr = _check_design_rings(rings)
    z4 = _area_ratio(area_ratio)
    e, l0, f = design_load(eps, length, mat)
    check_choice("topology", topology, ("A", "B"))
    s, cases = _plate_cases(nr, topology, plate_unit_radius(nr, z4, l0), l0, f)
    sized = size_members(s, mat, cases=cases)
    numerical = sized.total_mass / reference_mass(l0, f, mat)
    return DesignCheck.compare(
        "plate", {"rings": nr, "area_ratio": z4, "eps": e, "material": mat.name, "length": l0,
                  "topology": topology},
        closed_form=hexagonal_plate_mass_ratio(nr, z4, e).total, numerical=numerical,
        residuals=[c.residual for c in cases], members=s.n_members, cases=len(cases), rtol=rtol,
        quantity="mass ratio")


#: The plate family of ``tenseg design`` (:data:`tenseg.design.families.FAMILIES`).
FAMILY = Family(name="plate", summary="three-bar tensegrity plates (Sec. 3.8)",
                design=plate_design, check=check_plate, generator=plate,
                # the most of any family: the hexagonal grid fills the factorisation most
                work_bytes_per_member=5500.0)
