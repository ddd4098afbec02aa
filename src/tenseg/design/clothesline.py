r"""The minimal-mass clothesline of Chapter 1 (Fig. 1.7, book lines 107-115, ERRATA 1).

Half of a clothesline: a pole on a ball joint at the ground, leaning by
:math:`\beta` from the vertical away from the line, holds at height h the
horizontal line (tension t) and a guy wire at :math:`\alpha` from the vertical
down to a ground anchor.  Both angles are measured from the vertical
(ERRATA 1).  Equilibrium of the pole top,

.. math:: t = T\sin\alpha + C\sin\beta,\qquad T\cos\alpha = C\cos\beta,

gives the pole compression and the guy tension

.. math:: C = \frac{t}{\cos\beta\tan\alpha + \sin\beta},\qquad
          T = C\,\frac{\cos\beta}{\cos\alpha}.

With the pole :math:`L = h/\cos\beta` sized by buckling (3.7) or by yield and
the guy :math:`G = h/\cos\alpha` by yield (3.2), the mass as a function of
:math:`\beta` is

.. math:: m_{buckling}(\beta) = c_b h^2\sqrt t\,
          \frac{\sec^2\beta}{\sqrt{\cos\beta\tan\alpha + \sin\beta}}
          + c_s h t\,\frac{\sec^2\alpha}{\tan\alpha + \tan\beta},

.. math:: m_{yield}(\beta) = h t\,\frac{c_y\sec^2\beta + c_s\sec^2\alpha}
          {\tan\alpha + \tan\beta}.

* Buckling: the pole term alone is smallest where
  :math:`4\tan^2\beta + 5\tan\alpha\tan\beta = 1` (the book's relation):
  :math:`\beta = 9.95^\circ` from the vertical for :math:`\alpha = 45^\circ`,
  the "80 deg" of the text measured from the ground (ERRATA 1).  The guy
  term, :math:`\epsilon_c = c_s\sqrt t/(c_b h)` times smaller, moves the
  optimum slightly (to larger :math:`\beta`); the book's "independent of
  material and tension" holds in the limit :math:`\epsilon_c \to 0`.
* Yield, with :math:`k = c_y/c_s` (1 for one material): the optimum is
  :math:`\tan\beta = \sqrt{\tan^2\alpha + (k + 1 + \tan^2\alpha)/k} - \tan\alpha`,
  which for :math:`\alpha = 45^\circ`, k = 1 gives :math:`\beta = 45^\circ`;
  over both angles the optimum is :math:`\tan\alpha = \sqrt k`,
  :math:`\tan\beta = 1/\sqrt k` — the book's :math:`\alpha = \beta = 45^\circ`.
  The guy wire is needed for this result.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import numpy as np

from ..errors import StructureError
from ..formulas.clothesline import (
    ClotheslineForces,
    _alpha,
    _beta,
    clothesline_forces,
    clothesline_pole_angle,
)
from ..materials import STEEL, Material, check_constant
from ..topologies.small import clothesline as _generator
from ..validation import check_choice, check_positive, check_real
from ._checks import check_materials
from ._common import bar_group, string_group
from .family import Family
from .result import DesignResult, MemberGroup
from .sizing import size_members
from .verification import DesignCheck

__all__ = ["FAMILY", "MODES", "ClotheslineForces", "ClotheslineMass", "check_clothesline",
           "clothesline_design", "clothesline_forces", "clothesline_mass",
           "clothesline_optimal_angle", "clothesline_pole_angle", "clothesline_yield_angle",
           "clothesline_yield_angles"]

#: How the pole fails.
MODES = ("buckling", "yield")
# The smallest guy angle designed (deg): below it the pole force leaves the float range.
_MIN_ALPHA_DEG = 1e-50


class ClotheslineMass(NamedTuple):
    """Masses (kg) of the pole, the guy wire and both."""

    pole: Any
    guy: Any
    total: Any


def clothesline_mass(beta: Any, alpha: float = math.pi / 4, *, mode: str = "buckling",
                     h: float = 1.0, t: float = 1.0, material: Material = STEEL,
                     strings: Material | None = None) -> ClotheslineMass:
    r"""Mass of the pole and the guy wire as a function of the pole angle (module notes).

    .. math:: m(\beta) = \underbrace{c_b L^2\sqrt C}_{\text{buckling}}\ \text{or}\
              \underbrace{c_y L C}_{\text{yield}} + c_s G T,\qquad
              L = \frac{h}{\cos\beta},\quad G = \frac{h}{\cos\alpha}

    with C, T of :func:`clothesline_forces`, :math:`c_b` (3.7), :math:`c_s`
    (3.2) and :math:`c_y = \rho_b/\sigma_b` (Sec. 3.1.1).

    Parameters
    ----------
    beta : float or array_like
        Pole angle(s) from the vertical (rad), in [0, pi/2).
    alpha : float
        Guy wire angle from the vertical (rad).
    mode : {"buckling", "yield"}
        How the pole fails.
    h, t : float
        Height of the pole top (m) and line tension (N).
    material, strings : Material
        Pole and guy materials (guy defaults to the pole's).

    Returns
    -------
    ClotheslineMass
    """
    mode = check_choice("mode", mode, MODES)
    h = check_positive("h", h, "the pole height, m")
    mat, smat = check_materials(material, strings)
    C, T = clothesline_forces(alpha, beta, t)
    b = _beta(beta)
    L = h / np.cos(b)
    G = h / math.cos(alpha)
    pole = mat.c_bar * L**2 * np.sqrt(C) if mode == "buckling" else mat.c_yield * L * C
    guy = smat.c_string * G * T
    if np.ndim(pole) == 0:
        return ClotheslineMass(float(pole), float(guy), float(pole + guy))
    return ClotheslineMass(pole, guy, pole + guy)


def clothesline_yield_angle(alpha: float, ratio: float = 1.0) -> float:
    r"""Pole angle of the minimal-mass clothesline when the pole yields (Fig. 1.7, book line 115).

    Minimising :math:`(k\sec^2\beta + \sec^2\alpha)/(\tan\alpha + \tan\beta)`
    (module notes; pole by yield, guy by yield, :math:`k = c_y/c_s`):

    .. math:: k\tan^2\beta + 2k\tan\alpha\tan\beta - (k + 1 + \tan^2\alpha) = 0,

    .. math:: \tan\beta = \sqrt{\tan^2\alpha + (k + 1 + \tan^2\alpha)/k} - \tan\alpha ;

    :math:`\alpha = 45^\circ`, k = 1 give :math:`\beta = 45^\circ`, the book's
    result.

    Parameters
    ----------
    alpha : float
        Guy wire angle from the vertical (rad).
    ratio : float
        :math:`k = c_y/c_s = (\rho_b/\sigma_b)/(\rho_s/\sigma_s)` (1 for one
        material).

    Returns
    -------
    float
        :math:`\beta` (rad) from the vertical.
    """
    ta = math.tan(_alpha(alpha))
    k = check_positive("ratio", ratio, "c_y(pole) / c_s(guy)")
    return math.atan(math.sqrt(ta * ta + (k + 1 + ta * ta) / k) - ta)


def clothesline_yield_angles(ratio: float = 1.0) -> tuple[float, float]:
    r"""Guy and pole angles minimising the yield-designed clothesline over both (book line 115).

    The stationary point of :math:`(k(1 + \tan^2\beta) + 1 + \tan^2\alpha)/(\tan\alpha
    + \tan\beta)` in both angles has :math:`\tan\alpha = k\tan\beta` and
    :math:`k\tan^2\beta = 1`:

    .. math:: \tan\alpha = \sqrt k,\qquad \tan\beta = 1/\sqrt k,

    :math:`\alpha = \beta = 45^\circ` for one material ("the math of Chapter 3
    would require α = β = 45°").

    Parameters
    ----------
    ratio : float
        :math:`k = c_y/c_s`.

    Returns
    -------
    (float, float)
        :math:`(\alpha, \beta)` (rad) from the vertical.
    """
    k = check_positive("ratio", ratio, "c_y(pole) / c_s(guy)")
    return math.atan(math.sqrt(k)), math.atan(1 / math.sqrt(k))


def clothesline_optimal_angle(alpha: float = math.pi / 4, *, mode: str = "buckling",
                              h: float = 1.0, t: float = 1.0, material: Material = STEEL,
                              strings: Material | None = None, guy: bool = True) -> float:
    r"""Pole angle minimising :func:`clothesline_mass` (pole and, by default, guy wire).

    Buckling: with ``guy=False`` this is the book's relation
    (:func:`clothesline_pole_angle`); with the guy it is found numerically
    (bounded Brent search; a smooth minimum is located to about
    :math:`10^{-8}` rad) and lies slightly above.
    Yield: :func:`clothesline_yield_angle` with :math:`k = c_y/c_s` (exact);
    with ``guy=False`` the pole's :math:`\sec^2\beta/(\tan\alpha + \tan\beta)`
    alone is smallest at :math:`\tan\beta = \sec\alpha - \tan\alpha`, i.e.
    :math:`\beta = 45^\circ - \alpha/2` (22.5 deg for 45 deg): the book's
    45 deg needs the guy wire's mass.

    Parameters
    ----------
    alpha : float
        Guy angle from the vertical (rad).
    mode : {"buckling", "yield"}
    h, t : float
        Height (m) and line tension (N).
    material, strings : Material
    guy : bool
        Include the guy wire's mass.

    Returns
    -------
    float
        :math:`\beta` (rad) from the vertical.
    """
    from scipy.optimize import minimize_scalar

    a = _alpha(alpha)
    mode = check_choice("mode", mode, MODES)
    mat, smat = check_materials(material, strings)
    if mode == "yield":
        if not guy:
            return math.pi / 4 - a / 2
        return clothesline_yield_angle(a, mat.c_yield / smat.c_string)
    if not guy:
        return clothesline_pole_angle(a)

    def mass(b: float) -> float:
        return float(clothesline_mass(b, a, mode=mode, h=h, t=t, material=mat,
                                      strings=smat).total)

    # the pole term grows without bound towards 90 deg, so the minimum is interior
    res = minimize_scalar(mass, bounds=(0.0, math.radians(89.0)), method="bounded",
                          options={"xatol": 1e-12})
    return float(res.x)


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
        from ..statics.forces import solve_member_forces
        from ..topologies.small import clothesline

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
    from ..statics.forces import solve_member_forces
    from ..topologies.small import clothesline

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
                design=clothesline_design, check=check_clothesline, generator=_generator,
                work_bytes_per_member=3000.0)
