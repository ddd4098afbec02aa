r"""The clothesline design family (Chapter 1, Fig. 1.7): ``tenseg design clothesline``.

Half of a clothesline: a pole holding the line at height h with a guy wire
to a ground anchor (ERRATA 1 for the angles).  The closed forms (forces, the
mass over the pole angle, the optimal angles under buckling and yield) are in
:mod:`tenseg.formulas.clothesline`, whose notes derive them, and this module
exports every one of their names.  Its own are :func:`clothesline_design`,
:func:`check_clothesline`, the cross-validation against the built, solved and
sized structure, and the family's record :data:`FAMILY`.
"""

from __future__ import annotations

import math
from typing import Any

from ..errors import StructureError
from ..formulas.clothesline import (
    MODES,
    ClotheslineForces,
    ClotheslineMass,
    clothesline_forces,
    clothesline_mass,
    clothesline_optimal_angle,
    clothesline_pole_angle,
    clothesline_yield_angle,
    clothesline_yield_angles,
)
from ..materials import STEEL, Material, check_constant, check_materials
from ..topologies.small import clothesline
from ..validation import check_choice, check_real
from ._common import bar_group, string_group
from .family import Family
from .result import DesignResult, MemberGroup
from .sizing import size_members
from .verification import DesignCheck

__all__ = ["FAMILY", "MODES", "ClotheslineForces", "ClotheslineMass", "check_clothesline",
           "clothesline_design", "clothesline_forces", "clothesline_mass",
           "clothesline_optimal_angle", "clothesline_pole_angle", "clothesline_yield_angle",
           "clothesline_yield_angles"]

# The smallest guy angle designed (deg): below it the pole force leaves the float range.
_MIN_ALPHA_DEG = 1e-50


def _inputs(alpha_deg: Any, mode: Any, material: Any, strings: Any, h: Any, t: Any
            ) -> tuple[float, float, str, Material, Material, float, float]:
    """The checked inputs of :func:`clothesline_design` and :func:`check_clothesline`.

    ``(alpha_deg, alpha (rad), mode, pole material, guy material, h, t)``.
    """
    alpha_deg = check_real("alpha_deg", alpha_deg, low=0.0, high=90.0, low_open=True,
                           high_open=True, hint="guy wire angle from the vertical, deg")
    if alpha_deg < _MIN_ALPHA_DEG:
        # the pole force t / (cos b tan a + sin b) overflows as the guy closes on the pole
        raise StructureError(f"alpha_deg = {alpha_deg:g} deg is below {_MIN_ALPHA_DEG:g} deg, "
                             "the smallest guy wire angle from the vertical designed (the pole "
                             "force grows as 1/alpha and leaves the float range)")
    mode = check_choice("mode", mode, MODES)
    mat, smat = check_materials(material, strings)
    # within 1e-50..1e50, as every constant: the masses multiply h^2, t and the materials'
    h = check_constant("h", h, "the pole height, m")
    t = check_constant("t", t, "the clothesline tension, N")
    return alpha_deg, math.radians(alpha_deg), mode, mat, smat, h, t


def _beta_deg(beta_deg: Any) -> float:
    """A given pole angle (deg) from the vertical, in [0, 90), as radians."""
    return math.radians(check_real("beta_deg", beta_deg, low=0.0, high=90.0, high_open=True,
                                   hint="pole angle from the vertical, deg"))


def _book_angle(alpha: float, mode: str, mat: Material, smat: Material) -> float:
    """The book's closed-form pole angle: buckling (guy neglected) or yield (pole and guy)."""
    if mode == "buckling":
        return clothesline_pole_angle(alpha)
    return clothesline_yield_angle(alpha, mat.c_yield / smat.c_string)


def clothesline_design(*, alpha_deg: float = 45.0, mode: str = "buckling",
                       material: Material = STEEL, strings: Material | None = None,
                       h: float = 1.0, t: float = 1.0, span: float | None = None,
                       beta_deg: float | None = None, build: bool = True) -> DesignResult:
    r"""Minimal-mass half clothesline (Fig. 1.7): pole angle, pole and guy sized (module notes).

    The pole angle is the minimum of the derived mass with the guy wire
    (:func:`clothesline_optimal_angle`); the book's closed forms
    (:func:`clothesline_pole_angle`: 9.95 deg at 45 deg, buckling;
    :func:`clothesline_yield_angle`: 45 deg, yield) are in the notes.
    ``mass_ratio`` is the pole and guy mass over that of the vertical pole
    (:math:`\beta = 0`, "typically one mounts a pole perpendicular to the
    ground", book line 107).  The structure (:func:`tenseg.topologies.clothesline`)
    is solved for the line tension with :func:`~tenseg.statics.solve_member_forces`
    and sized by :func:`~tenseg.design.sizing.size_members`.

    Parameters
    ----------
    alpha_deg : float
        Guy angle from the vertical (deg), in (0, 90); default 45 (Fig. 1.7).
    mode : {"buckling", "yield"}
        How the pole fails.
    material, strings : Material
        Pole and wire materials.
    h, t : float
        Height of the line (m) and its tension (N).
    span : float, optional
        Length of the line drawn (m); default 2 h.
    beta_deg : float, optional
        Pole angle (deg) from the vertical instead of the optimum.
    build : bool
        Build and size the structure.

    Returns
    -------
    DesignResult
    """
    alpha_deg, a, mode, mat, smat, h, t = _inputs(alpha_deg, mode, material, strings, h, t)
    span = 2.0 * h if span is None else check_constant("span", span, "the line drawn, m")
    book = _book_angle(a, mode, mat, smat)
    if beta_deg is None:
        b = clothesline_optimal_angle(a, mode=mode, h=h, t=t, material=mat, strings=smat)
    else:
        b = _beta_deg(beta_deg)
    m = clothesline_mass(b, a, mode=mode, h=h, t=t, material=mat, strings=smat)
    m0 = clothesline_mass(0.0, a, mode=mode, h=h, t=t, material=mat, strings=smat)
    C, T = clothesline_forces(a, b, t)
    L, G = h / math.cos(b), h / math.cos(a)
    if mode == "buckling":
        pole = bar_group("pole", 1, L, C, mat)
    else:
        pole = MemberGroup(name="pole", kind="bar", count=1, length=L, force=C,
                           radius=math.sqrt(C / (math.pi * mat.yield_strength)),
                           mass=mat.c_yield * L * C)
    groups = (pole, string_group("guy wire", 1, G, T, smat),
              string_group("clothesline (given tension)", 1, span, t, smat))
    notes = [f"angles from the vertical (ERRATA 1): beta = {math.degrees(b):.6g} deg, "
             f"{90 - math.degrees(b):.6g} deg from the ground",
             f"the book's closed form gives beta = {math.degrees(book):.6g} deg"
             + (" (4 tan^2 b + 5 tan a tan b = 1, guy wire mass neglected)"
                if mode == "buckling" else " (pole and guy by yield)"),
             "mass_ratio: pole and guy over the vertical pole (beta = 0); the line's own mass "
             "does not depend on beta"]
    structure = None
    if build:
        from ..statics.forces import solve_member_forces  # SciPy: imported when it is solved

        s = clothesline(a, b, h=h, t=t, span=span)
        case = solve_member_forces(s, loads=0, given={2: t})
        structure = size_members(s, mat, strings=smat, cases=[case], bars=mode).apply(s)
    parameters = {"alpha_deg": alpha_deg, "beta_deg": math.degrees(b), "mode": mode, "h": h,
                  "t": t, "span": span, "material": mat.name, "strings": smat.name}
    return DesignResult(family="clothesline", parameters=parameters, n=None,
                        mass_ratio=float(m.total / m0.total), curve=None, groups=groups,
                        structure=structure, notes=tuple(notes))


def check_clothesline(*, alpha_deg: float = 45.0, beta_deg: float | None = None,
                      mode: str = "buckling", h: float = 1.0, t: float = 1.0,
                      material: Material = STEEL, strings: Material | None = None,
                      rtol: float = 1e-9) -> DesignCheck:
    r"""Cross-validate :func:`clothesline_mass` against the built, solved and sized clothesline.

    Build :func:`tenseg.topologies.clothesline` at the given (default: the
    book's optimal) pole angle, solve the top node's equilibrium for the line
    tension (line given, pole and guy unknown, supports take the rest) with
    :func:`~tenseg.statics.solve_member_forces`, size the pole by ``mode``
    and the guy by yield with :func:`~tenseg.design.sizing.size_members`,
    and compare the pole and guy mass with the closed form.  Nothing is
    dropped: they agree to rounding.

    Returns
    -------
    DesignCheck
    """
    from ..statics.forces import solve_member_forces  # SciPy: imported when it is solved

    alpha_deg, a, mode, mat, smat, h, t = _inputs(alpha_deg, mode, material, strings, h, t)
    b = _book_angle(a, mode, mat, smat) if beta_deg is None else _beta_deg(beta_deg)
    s = clothesline(a, b, h=h, t=t)
    case = solve_member_forces(s, loads=0, given={2: t})
    sizing = size_members(s, mat, strings=smat, cases=[case], bars=mode)
    closed = clothesline_mass(b, a, mode=mode, h=h, t=t, material=mat, strings=smat).total
    params = {"alpha_deg": alpha_deg, "beta_deg": math.degrees(b), "mode": mode, "h": h,
              "t": t}
    return DesignCheck.compare("clothesline", params, closed_form=closed,
                               numerical=float(sizing.mass[:2].sum()),
                               residuals=[case.residual], members=s.n_members, cases=1,
                               rtol=rtol)


#: The clothesline family of ``tenseg design`` (:data:`tenseg.design.families.FAMILIES`).
FAMILY = Family(name="clothesline", summary="the clothesline of Fig. 1.7 (Chapter 1)",
                design=clothesline_design, check=check_clothesline, generator=clothesline,
                work_bytes_per_member=3000.0)
