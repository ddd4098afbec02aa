r"""Tensegrity plates of three-bar minimal prisms: offsets and counts (Sec. 3.8, 3.11.2).

Neighbouring units are translated by :math:`\mathbf t_3` so that nodes of
one lie on strings of the other (topology A: (3.56)-(3.57); topology B:
(3.59)-(3.60)); a hexagonal plate of :math:`n_r` rings has (3.64) units.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from ..formulas.plate import (
    PlateOffset,
    plate_offset,
)
from ..materials import STEEL, Material
from ..topologies.plates import plate as _generator
from ..validation import check_choice, check_int, check_positive, check_real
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
    check_eps,
    prism_design_force_densities,
    prism_lengths,
)
from .verification import DesignCheck

if TYPE_CHECKING:
    from .result import DesignResult

__all__ = ["FAMILY", "PLATE_AREA_FACTOR_LIMIT", "PLATE_BUILD_LIMIT", "PLATE_DEFAULTS",
           "PLATE_UNIT_SPACING", "PlateOffset", "check_area_ratio", "check_plate",
           "hexagonal_plate_mass_ratio",
           "hexagonal_plate_units", "plate_area_factor", "plate_design", "plate_mass_ratio",
           "plate_mass_ratios", "plate_offset", "plate_unit_radius"]

#: Defaults of :func:`plate_design`: Fig. 3.42's epsilon and middle area ratio.
PLATE_DEFAULTS = {"area_ratio": 10.0, "eps": 0.05}

#: Plates of more rings than this are designed but not built.
PLATE_BUILD_LIMIT = 12

#: :math:`\|\mathbf t_3\|/r = 3\sqrt{2-\sqrt3}`, the centre distance of neighbouring
#: units in both topologies (book line 2395).
PLATE_UNIT_SPACING = float(3 * np.sqrt(2 - np.sqrt(3)))

#: :math:`\lim_{n_r\to\infty}\xi(n_r) = \|\mathbf t_3\|^2/3 = 3(2-\sqrt3) \approx 0.804`
#: of (3.65) (book line 2403).
PLATE_AREA_FACTOR_LIMIT = float(3 * (2 - np.sqrt(3)))


def hexagonal_plate_units(rings: int) -> int:
    r"""Number of prisms in a hexagonal plate of :math:`n_r` rings, (3.64) (book line 2399).

    .. math:: n = 1 + 3 n_r (n_r - 1)

    Parameters
    ----------
    rings : int
        :math:`n_r \ge 1` (1: a single prism).

    Returns
    -------
    int
    """
    nr = check_int("rings", rings, 1, "the number of rings of a hexagonal plate")
    return 1 + 3 * nr * (nr - 1)


def _check_rings(rings: Any) -> Any:
    """Ring counts n_r >= 1: an int, or an int array (whole floats accepted)."""
    return check_counts("rings", rings, 1, "rings of a hexagonal plate", whole_floats=True)


def check_area_ratio(area_ratio: Any) -> Any:
    r"""The plate's area parameter :math:`A/\ell_0^2 = z^4 > 0` (a number or an array)."""
    return check_real_values("area_ratio", area_ratio, low=0.0, low_open=True,
                             hint="the plate area over its thickness squared, A/l0^2 = z^4 > 0")


def _area_ratio(area_ratio: Any) -> float:
    """One area ratio A/l0^2 = z^4 within 1e-50..1e50 (a design's; arrays: check_area_ratio)."""
    return float(check_magnitude("area_ratio", area_ratio,
                                 "the plate area over its thickness squared, A/l0^2 = z^4"))


def plate_area_factor(rings: Any) -> Any:
    r"""Overlap factor :math:`\xi(n_r)` of a hexagonal three-bar plate, (3.65) (book line 2403).

    .. math:: \xi(n_r) = \frac{A}{na} = \frac{R^2}{n r^2}
              = \frac{[1 + 2\|t_3\|(n_r-1)]^2}{4[1 + 3(n_r-1)n_r]},\qquad
              \|t_3\| = 3\sqrt{2-\sqrt3},

    with :math:`R = (\tfrac12 + \|t_3\|(n_r-1))r` and n of (3.64).  It grows
    with :math:`n_r`: 0.602, 0.684, 0.751 for :math:`n_r` = 2, 3, 6, and
    0.804 (:data:`PLATE_AREA_FACTOR_LIMIT`) as :math:`n_r\to\infty` (book line
    2405 prints them to two digits).  The book defines it for :math:`n_r > 1`;
    :math:`n_r = 1` gives 1/4.

    Parameters
    ----------
    rings : int or array_like of int
        :math:`n_r \ge 1`.

    Returns
    -------
    float or numpy.ndarray
    """
    nr = np.asarray(_check_rings(rings), dtype=float)
    return _out((1 + 2 * PLATE_UNIT_SPACING * (nr - 1)) ** 2 / (4 * (1 + 3 * (nr - 1) * nr)))


def plate_mass_ratio(n: Any, area_ratio: Any, eps: Any, *, xi: Any) -> PrismMassRatio:
    r"""Mass of a plate of n three-bar prisms under a crushing load, (3.62)-(3.63) (book line 2367).

    n units of height :math:`h = \ell_0` and radius
    :math:`r = \sqrt{A/(\xi n\pi)}` cover the area :math:`A = \xi n\pi r^2`;
    each carries :math:`f(\ell_0)/n` by the rule of Sec. 3.6.2
    (:math:`f_v^z = f(\ell_0)/(3n)`), so

    .. math::
        \mu_{bn} = \frac{\sqrt3}{n^{3/4}\pi^{5/4}}
                   \left(n\pi + \xi^{-1}(2+\sqrt3)z^4\right)^{5/4},\quad (3.62)\qquad
        \mu_{sn} = \epsilon\left(1 + \frac{2+\sqrt3}{n\pi\xi}z^4\right),\quad (3.63)

    with :math:`z^4 = A/\ell_0^2`; the book's ":math:`z^2 = \sqrt{A/\ell_0}`" is
    dimensionally inconsistent (ERRATA 17).  The ratio is to
    :math:`m(\ell_0) = c_b\ell_0^2\sqrt{f(\ell_0)}` and need not be below 1
    (book line 2373).

    Parameters
    ----------
    n : int or array_like
        Number of prisms, >= 1.
    area_ratio : float or array_like
        :math:`A/\ell_0^2 = z^4 > 0`.
    eps : float or array_like
        :math:`\epsilon \ge 0` of (3.11).
    xi : float or array_like
        Overlap factor :math:`\xi \in (0, 1]`.

    Returns
    -------
    PrismMassRatio
    """
    nn = np.asarray(check_real_values("n", n, low=1.0,
                                      hint="the number of prisms of a plate, >= 1"))
    z4 = np.asarray(check_area_ratio(area_ratio))
    e = np.asarray(check_eps(eps))
    x = np.asarray(check_real_values("xi", xi, low=0.0, high=1.0, low_open=True,
                                     hint="the area factor of (3.62), 0 < xi <= 1"))
    k = 2 + np.sqrt(3.0)
    bars = np.sqrt(3.0) / (nn**0.75 * np.pi**1.25) * (nn * np.pi + k * z4 / x) ** 1.25
    strings = e * (1 + k * z4 / (nn * np.pi * x))
    return PrismMassRatio(_out(bars), _out(strings), _out(bars + strings))


def hexagonal_plate_mass_ratio(rings: Any, area_ratio: Any, eps: Any) -> PrismMassRatio:
    r"""Mass (3.62)-(3.63) of a hexagonal plate of :math:`n_r` rings, with (3.64) and (3.65).

    Example 3.18 and Fig. 3.42 (book line 2412): with :math:`\epsilon = 0.05`
    the least mass is at :math:`n_r` = 3, 4, 5 for :math:`A/\ell_0^2` = 5, 10, 20
    (with :math:`z^4 = A/\ell_0^2`, ERRATA 17).  Topologies A and B give the
    same mass (their :math:`\|t_3\|` is the same).

    Parameters
    ----------
    rings : int or array_like of int
        :math:`n_r \ge 1`.
    area_ratio : float or array_like
        :math:`A/\ell_0^2 > 0`.
    eps : float or array_like
        :math:`\epsilon \ge 0`.

    Returns
    -------
    PrismMassRatio
    """
    nr = np.asarray(_check_rings(rings))
    n = 1 + 3 * nr * (nr - 1)
    return plate_mass_ratio(n, area_ratio, eps, xi=plate_area_factor(nr))


def plate_unit_radius(rings: int, area_ratio: float, length: float = 1.0) -> float:
    r"""Radius of the prisms of a hexagonal plate covering :math:`A`, from (3.62) (book line 2367).

    .. math:: r = \sqrt{\frac{A}{\xi(n_r)\, n\,\pi}},\qquad A = (A/\ell_0^2)\,\ell_0^2,

    n of (3.64), :math:`\xi` of (3.65).  The book's unit area is :math:`\pi r^2`
    here but :math:`a = 3r^2\cos(\pi/6)` in (3.65) (book line 2393), so the
    hexagon of radius R that (3.65) describes covers
    :math:`(3\sqrt3/2)/\pi \approx 0.83` of A; the design follows (3.62) as
    Example 3.18 does.

    Parameters
    ----------
    rings : int
        :math:`n_r \ge 1`.
    area_ratio : float
        :math:`A/\ell_0^2 > 0`.
    length : float
        Plate thickness :math:`\ell_0` = prism height (m).

    Returns
    -------
    float
        r (m).
    """
    nr = check_int("rings", rings, 1, "the number of rings of a hexagonal plate")
    ar = check_real("area_ratio", area_ratio, low=0.0, low_open=True,
                    hint="the plate area over its thickness squared, A/l0^2 > 0")
    l0 = check_positive("length", length, "the plate thickness l0, m")
    n = hexagonal_plate_units(nr)
    return float(np.sqrt(ar * l0**2 / (plate_area_factor(nr) * n * np.pi)))


def _check_design_rings(rings: Any, name: str = "rings") -> int:
    return check_int(name, rings, 2, "rings of a hexagonal plate; (3.65) defines xi for n_r > 1, "
                     "a single prism is the design family prism")


def plate_mass_ratios(area_ratio: float, eps: float, *, rings_max: int | None = None) -> Any:
    r"""The curve :math:`\mu(n_r)`, :math:`n_r = 2..` ``rings_max``, of Example 3.18 (Fig. 3.42).

    (3.62)-(3.63) with n of (3.64) and :math:`\xi` of (3.65)
    (:func:`hexagonal_plate_mass_ratio`), and its integer optimum: 3, 4, 5 for
    :math:`A/\ell_0^2` = 5, 10, 20 at :math:`\epsilon = 0.05` (book line 2412).

    Parameters
    ----------
    area_ratio : float
        :math:`A/\ell_0^2 = z^4 > 0`.
    eps : float
        :math:`\epsilon \ge 0`.
    rings_max : int, optional
        Largest :math:`n_r`; default :math:`\max(12, 2\lceil\sqrt{n_c/3}\rceil + 2)`,
        :math:`n_c = 3(2+\sqrt3)z^4/(2\pi\xi_\infty)` the real minimiser of
        the bar mass (3.62) at the limit :math:`\xi_\infty` of (3.65).

    Returns
    -------
    ComplexityCurve
        Over :math:`n_r` (``n`` holds ring counts).
    """
    from .complexity import optimal_complexity

    z4 = _area_ratio(area_ratio)
    e = check_eps(eps)
    if rings_max is None:
        n_c = 3 * (2 + np.sqrt(3.0)) * z4 / (2 * np.pi * PLATE_AREA_FACTOR_LIMIT)
        rings_max = max(12, 2 * int(np.ceil(np.sqrt(n_c / 3))) + 2)
    rings_max = _check_design_rings(rings_max, "rings_max")
    check_curve_points(rings_max, f"the plate's mass-ratio curve (area_ratio = {z4:g})",
                       "give a smaller area_ratio or rings")
    return optimal_complexity(lambda nr: hexagonal_plate_mass_ratio(nr, z4, e).total,
                              n_min=2, n_max=rings_max, formula="(3.62)-(3.65)")


def _plate_cases(rings: int, topology: str, r: float, l0: float, f: float
                 ) -> tuple[Any, list[Any]]:
    """The generated plate and its prestress case: one vertical string given per prism."""
    from ..statics.forces import solve_member_forces
    from ..topologies import plate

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
    from .result import DesignResult
    from .sizing import size_members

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
    from .sizing import size_members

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


# the plate's hexagonal grid fills the factorisation most
#: The plate family of ``tenseg design`` (:data:`tenseg.design.families.FAMILIES`).
FAMILY = Family(name="plate", summary="three-bar tensegrity plates (Sec. 3.8)",
                design=plate_design, check=check_plate, generator=_generator,
                work_bytes_per_member=5500.0)
