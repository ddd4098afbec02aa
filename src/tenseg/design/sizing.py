r"""Member sizing for yield and Euler buckling, and the mass of any structure (Secs. 3.1, 2.6).

Strings fail by yield (3.1): a string of length s carrying the tension t
needs the area :math:`A = t/\sigma_s` and has the mass (3.2)

.. math:: m(s) = c_s\,s\,t,\qquad c_s = \rho_s/\sigma_s .

Bars fail by Euler buckling (3.6): a solid bar of length l, radius r buckles
at :math:`f = E\pi^3 r^4/(4\ell^2)` and so has the mass (3.7)

.. math:: m(\ell) = c_b\,\ell^2\sqrt{f},\qquad c_b = \frac{2\rho_b}{\sqrt{\pi E}} ;

a tube with :math:`r_i = \xi r` buckles at
:math:`E\pi^3 r^4(1 - \xi^4)/(4\ell^2)` (3.8), which lowers the mass by the
factor :math:`\sqrt{(1 - \xi^2)/(1 + \xi^2)}`; with a *given* inner radius the
mass solves the quadratic (3.9).  Bars may instead be sized by yield,
:math:`m = (\rho_b/\sigma_b)\ell f` (Sec. 3.1.1), or by whichever needs the
larger section.  A bar in tension in some case can only yield: that force is
always sized by yield.

A design carries several load cases with the same geometry (the loaded and the
unloaded case of Sec. 3.2.1, book line 1590): "the mass assigned to a member
is therefore the larger of the two masses, computed under both the loaded and
unloaded cases".  :func:`size_members` sizes each member for the largest force
it carries over the cases.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._progress import stage
from ..errors import StructureError
from ..materials import STEEL, Material
from ..materials import check_material as _material
from ..results import Result
from ..structure import Structure, as_structure
from ..validation import MAX_MAGNITUDE, check_choice, check_real

__all__ = ["SizingResult", "bar_mass_buckling", "bar_mass_yield", "bar_radius_buckling",
           "hollow_bar_mass", "size_members", "string_mass"]

BAR_RULES = ("buckling", "yield", "both")


def _values(name: str, value: Any, what: str, *, allow_zero: bool = True) -> np.ndarray:
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise StructureError(f"{name} must be numbers ({what}); got {value!r}") from None
    ok = np.isfinite(arr) & ((arr >= 0) if allow_zero else (arr > 0))
    bad = np.flatnonzero(~ok.ravel())
    if bad.size:
        k = int(bad[0])
        where = f"[{k}]" if arr.ndim else ""
        raise StructureError(f"{name}{where} is {float(arr.ravel()[k]):g}; it must be "
                             f"{'non-negative' if allow_zero else 'positive'} and finite ({what})")
    # refused before any mass or radius is formed: c_b l^2 sqrt(f) and rho l^4 f / E stay
    # finite floats for forces, lengths and radii within 1e50 (materials are within 1e+-50)
    big = np.flatnonzero(arr.ravel() > MAX_MAGNITUDE)
    if big.size:
        k = int(big[0])
        where = f"[{k}]" if arr.ndim else ""
        raise StructureError(f"{name}{where} is {float(arr.ravel()[k]):g}; it must be at most "
                             f"{MAX_MAGNITUDE:g} ({what}), the largest magnitude tenseg sizes "
                             "with; express it in other units")
    return arr


def string_mass(force: Any, length: Any, material: Material = STEEL) -> Any:
    r"""Mass (kg) of strings sized by yield, (3.2): :math:`m(s) = c_s s\,t(s)`.

    Parameters
    ----------
    force : float or array_like
        Tension t (N), >= 0.
    length : float or array_like
        Length s (m), > 0.
    material : Material
    """
    t = _values("force", force, "the string tension, N")
    s = _values("length", length, "the string length, m", allow_zero=False)
    return _material("material", material).c_string * s * t


def bar_mass_buckling(force: Any, length: Any, material: Material = STEEL) -> Any:
    r"""Mass (kg) of solid bars sized by Euler buckling, (3.7): :math:`c_b\ell^2\sqrt{f}`."""
    f = _values("force", force, "the compressive force, N")
    ell = _values("length", length, "the bar length, m", allow_zero=False)
    return _material("material", material).c_bar * ell**2 * np.sqrt(f)


def bar_mass_yield(force: Any, length: Any, material: Material = STEEL) -> Any:
    r"""Mass (kg) of bars sized by yield (Sec. 3.1.1): :math:`(\rho_b/\sigma_b)\,\ell f`."""
    f = _values("force", force, "the compressive force, N")
    ell = _values("length", length, "the bar length, m", allow_zero=False)
    return _material("material", material).c_yield * ell * f


def bar_radius_buckling(force: Any, length: Any, material: Material = STEEL, *,
                        inner_ratio: float = 0.0) -> Any:
    r"""Outer radius (m) at which a bar buckles under ``force``, (3.6) and (3.8).

    .. math:: r = \left(\frac{4 f\ell^2}{E\pi^3(1 - \xi^4)}\right)^{1/4},
              \qquad \xi = r_i/r .
    """
    f = _values("force", force, "the compressive force, N")
    ell = _values("length", length, "the bar length, m", allow_zero=False)
    xi = _inner_ratio(inner_ratio)
    E = _material("material", material).youngs_modulus
    return (4.0 * f * ell**2 / (E * math.pi**3 * (1.0 - xi**4))) ** 0.25


def hollow_bar_mass(force: Any, length: Any, inner_radius: Any,
                    material: Material = STEEL) -> Any:
    r"""Mass (kg) of a tube of given inner radius that buckles under ``force``, (3.9).

    The positive root of

    .. math:: m^2 + 2\pi\rho_b\ell_0 r_i^2\, m - \frac{4\rho_b^2\ell_0^4 f}{\pi E} = 0,

    which tends to zero as :math:`r_i \to \infty` (book line 1540): without
    wall buckling or yield, a wide enough tube weighs nothing.  ``r_i = 0``
    gives the solid bar, :func:`bar_mass_buckling`.
    """
    f = _values("force", force, "the compressive force, N")
    ell = _values("length", length, "the bar length, m", allow_zero=False)
    ri = _values("inner_radius", inner_radius, "the inner radius, m")
    mat = _material("material", material)
    b = math.pi * mat.density * ell * ri**2
    # m = -b + sqrt(b^2 + c) with c = 4 rho^2 l^4 f / (pi E), written without cancellation for
    # large r_i and without forming c or b^2 (beyond the float range for l, f and rho near
    # 1e50): m = sqrt(c) / (x + sqrt(x^2 + 1)), x = b / sqrt(c); no force, no mass
    root = 2.0 * mat.density * ell**2 * np.sqrt(f / (math.pi * mat.youngs_modulus))
    with np.errstate(divide="ignore", invalid="ignore"):
        x = b / root
    return np.where(root > 0, root / (x + np.hypot(x, 1.0)), 0.0)[()]


def _inner_ratio(value: Any) -> float:
    return check_real("inner_ratio", value, low=0.0, high=1.0, high_open=True,
                      hint="r_i / r of hollow bars, 0 for solid")


@dataclass(frozen=True, eq=False)
class SizingResult(Result):
    """Members sized for the largest force they carry over the load cases.

    Attributes
    ----------
    forces : numpy.ndarray, shape (cases, m)
        Member forces of each case (N, tension positive, bars first).
    design_force : numpy.ndarray, shape (m,)
        Largest force magnitude over the cases (N).
    governing_case : numpy.ndarray of int, shape (m,)
        The case that sized each member.
    mode : tuple of str
        Per member: ``"yield"``, ``"buckling"`` or ``"none"`` (carries nothing).
    radius, inner_radius, area : numpy.ndarray, shape (m,)
        Section (m, m, m^2); 0 for a member that carries nothing.
    mass : numpy.ndarray, shape (m,)
        Member masses (kg).
    bar_mass, string_mass, total_mass : float
        Sums (kg).
    bars, strings : Material
        The materials used.
    bar_rule : str
        How bars were sized: ``"buckling"``, ``"yield"`` or ``"both"``.
    is_bar : numpy.ndarray of bool, shape (m,)
        Which members are bars.
    """

    forces: np.ndarray
    design_force: np.ndarray
    governing_case: np.ndarray
    mode: tuple[str, ...]
    radius: np.ndarray
    inner_radius: np.ndarray
    area: np.ndarray
    mass: np.ndarray
    bar_mass: float
    string_mass: float
    total_mass: float
    bars: Material
    strings: Material
    bar_rule: str
    is_bar: np.ndarray

    def _export(self) -> dict[str, Any]:
        data = super()._export()
        data["mode"] = list(self.mode)
        for key in ("bars", "strings"):
            mat = getattr(self, key)
            data[key] = {"name": mat.name, "density": mat.density,
                         "youngs_modulus": mat.youngs_modulus,
                         "yield_strength": mat.yield_strength}
        return data

    def apply(self, structure: Structure, *, minimum_radius: float | None = None) -> Structure:
        """The structure with these materials and sections (its masses follow, rho A l).

        Parameters
        ----------
        structure : Structure
            The structure that was sized (same members).
        minimum_radius : float, optional
            Radius (m) given to members that carry nothing in every case; without
            it such members are an error (a section must have a positive radius).
        """
        as_structure(structure)
        if structure.n_members != self.mass.size:
            raise StructureError(f"this sizing is for {self.mass.size} members; the structure has "
                                 f"{structure.n_members}")
        r = self.radius.copy()
        ri = self.inner_radius.copy()
        idle = np.flatnonzero(r == 0)
        if idle.size:
            if minimum_radius is None:
                raise StructureError(
                    f"{structure.member_label(int(idle[0]))} carries nothing in every case "
                    f"({idle.size} such members), so it has no section; give "
                    "minimum_radius=... for them or remove them")
            rmin = check_real("minimum_radius", minimum_radius, low=0.0, low_open=True,
                              hint="m")
            r[idle] = rmin
            ri[idle] = 0.0
        from ..sections import Sections

        return structure.with_materials(bars=self.bars, strings=self.strings).with_sections(
            Sections(r, ri))


def _case_forces(structure: Structure, cases: Any) -> np.ndarray:
    from ..statics.forces import MemberForces

    m = structure.n_members
    if cases is None:
        cases = [structure]
    if isinstance(cases, Structure | MemberForces | np.ndarray):
        cases = [cases]
    if not isinstance(cases, Sequence) or not len(cases):
        raise StructureError("cases must be a non-empty sequence of load cases (Structures, "
                             "MemberForces or arrays of member forces)")
    rows = []
    for i, case in enumerate(cases):
        if isinstance(case, Structure):
            if case.n_members != m or not np.array_equal(case.members, structure.members):
                raise StructureError(f"case {i} is a structure with other members; every case "
                                     "must have the members of the sized structure")
            if case.member_forces is None:
                raise StructureError(f"case {i} has no force densities; give them "
                                     "(with_force_density) or pass its member forces")
            f = np.asarray(case.member_forces, dtype=float)
        elif isinstance(case, MemberForces):
            f = np.asarray(case.force, dtype=float)
        else:
            try:
                f = np.asarray(case, dtype=float)
            except (TypeError, ValueError):
                raise StructureError(f"case {i} is not a load case: give a Structure, a "
                                     "MemberForces or an array of member forces (N)") from None
        if f.shape != (m,):
            raise StructureError(f"case {i} has {f.size} member forces; expected {m} (bars "
                                 "first, tension positive)")
        bad = np.flatnonzero(~np.isfinite(f))
        if bad.size:
            raise StructureError(f"case {i}: force of {structure.member_label(int(bad[0]))} is "
                                 "not finite")
        rows.append(f)
    return np.vstack(rows)


def size_members(structure: Structure, material: Material = STEEL, *,
                 strings: Material | None = None, cases: Any = None, bars: str = "buckling",
                 inner_ratio: float = 0.0) -> SizingResult:
    r"""Size every member for its largest force over the load cases; masses and total.

    Strings by yield, :math:`A = t/\sigma_s` (3.1), mass :math:`c_s s t`
    (3.2).  Bars in compression by ``bars``: Euler buckling (3.6), solid or
    hollow (:math:`r_i = \xi r`, (3.8)), mass :math:`c_b\ell^2\sqrt f`
    (3.7) for solid bars; yield, :math:`A = f/\sigma_b`; or ``"both"``, the
    larger section.  Bar tension is sized by yield.

    Parameters
    ----------
    structure : Structure
        The geometry (member lengths) and the default load case (its force
        densities).
    material : Material
        Bar material (and string material unless ``strings`` is given).
    strings : Material, optional
        String material.
    cases : sequence, optional
        Load cases with this geometry; each a :class:`~tenseg.Structure` with
        the same members (forces = force density x length), a
        :class:`~tenseg.statics.MemberForces`, or an array of member forces (N,
        tension positive, bars first).  Default: ``[structure]``.
    bars : {"buckling", "yield", "both"}
        How compressed bars fail.
    inner_ratio : float
        :math:`\xi = r_i/r` of the bars, in [0, 1) (0: solid, the book's
        bars).

    Returns
    -------
    SizingResult

    Raises
    ------
    StructureError
        A string pushed in some case (naming string and case), cases of another
        structure, bad materials or options.

    Examples
    --------
    The unit T-Bar of Sec. 3.2.1 sized for its loaded and unloaded cases
    weighs :math:`\mu_1 m(\ell_0)` of (3.10):

    >>> import math
    >>> from tenseg.topologies import tbar
    >>> a = math.atan(0.25)
    >>> r = size_members(tbar(1, a), cases=[tbar(1, a), tbar(1, a, case="unloaded")])
    >>> round(r.bar_mass / STEEL.c_bar, 6)              # (1/2)(tan^(5/2) a + 1)
    0.515625
    """
    stage("size")  # for the progress bar of tenseg design
    as_structure(structure)
    bar_mat = _material("material", material)
    str_mat = bar_mat if strings is None else _material("strings", strings)
    rule = check_choice("bars", bars, BAR_RULES)
    xi = _inner_ratio(inner_ratio)
    F = _case_forces(structure, cases)
    is_bar = structure.is_bar
    _refuse_pushed_strings(structure, F, is_bar)
    ell = structure.lengths
    mag = np.abs(F)
    design = mag.max(axis=0)
    governing = mag.argmax(axis=0)
    area, mode = _areas(F, is_bar, ell, rule, xi, bar_mat, str_mat)
    ratio = np.where(is_bar, 1.0 - xi**2, 1.0)
    radius = np.sqrt(area / (math.pi * ratio))
    inner = np.where(is_bar, xi * radius, 0.0)
    density = np.where(is_bar, bar_mat.density, str_mat.density)
    mass = density * area * ell
    for arr in (radius, inner, area, mass, design, governing, F):
        arr.flags.writeable = False
    return SizingResult(
        forces=F, design_force=design, governing_case=governing, mode=tuple(mode.tolist()),
        radius=radius, inner_radius=inner, area=area, mass=mass,
        bar_mass=float(mass[is_bar].sum()), string_mass=float(mass[~is_bar].sum()),
        total_mass=float(mass.sum()), bars=bar_mat, strings=str_mat, bar_rule=rule,
        is_bar=is_bar)


def _refuse_pushed_strings(structure: Structure, F: np.ndarray, is_bar: np.ndarray) -> None:
    """A string pushed in some case (beyond rounding) is an error naming string and case."""
    scale = float(np.abs(F).max(initial=0.0))
    pushed = np.argwhere((F < -1e-12 * scale) & ~is_bar)
    if pushed.size:
        case, k = (int(v) for v in pushed[0])
        raise StructureError(
            f"{structure.member_label(k)} is pushed ({F[case, k]:.4g} N) in case {case}: strings "
            "cannot carry compression; that case is not a tensegrity design case")


def _areas(F: np.ndarray, is_bar: np.ndarray, ell: np.ndarray, rule: str, xi: float,
           bar_mat: Material, str_mat: Material) -> tuple[np.ndarray, np.ndarray]:
    r"""The area of every member (m^2) and what sized it: ``"yield"``, ``"buckling"``, ``"none"``.

    Each member takes the largest area its criteria ask for over the cases:
    bars in compression by ``rule`` (Euler buckling of a tube with
    :math:`r_i = \xi r`, (3.6)/(3.8), whose area is :math:`\pi r^2(1 - \xi^2)`;
    yield; or the larger), tension by yield, bars and strings alike.
    """
    compression = np.where(is_bar, np.maximum(-F, 0.0).max(axis=0), 0.0)
    tension = np.maximum(F, 0.0).max(axis=0)
    E = bar_mat.youngs_modulus
    r_buckle = (4.0 * compression * ell**2 / (E * math.pi**3 * (1.0 - xi**4))) ** 0.25
    a_buckle = math.pi * r_buckle**2 * (1.0 - xi**2)
    a_yield_c = compression / bar_mat.yield_strength
    a_tension = np.where(is_bar, tension / bar_mat.yield_strength,
                         tension / str_mat.yield_strength)
    if rule == "buckling":
        a_comp = a_buckle
    elif rule == "yield":
        a_comp = a_yield_c
    else:
        a_comp = np.maximum(a_buckle, a_yield_c)
    area = np.maximum(np.where(is_bar, a_comp, 0.0), a_tension)
    buckles = is_bar & (area > 0) & (area == a_buckle) & (rule != "yield") & (a_comp >= a_tension)
    mode = np.where(area == 0, "none", np.where(buckles, "buckling", "yield"))
    return area, mode
