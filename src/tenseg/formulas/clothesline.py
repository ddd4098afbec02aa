r"""Closed forms of the minimal-mass clothesline of Chapter 1 (Fig. 1.7, book lines 107-115).

Half of a clothesline: a pole on a ball joint at the ground, leaning by
:math:`\beta` from the vertical away from the line, holds at height h the
horizontal line (tension t) and a guy wire at :math:`\alpha` from the vertical
down to a ground anchor.  Both angles are measured from the vertical
(ERRATA 1).  Equilibrium of the pole top,

.. math:: t = T\sin\alpha + C\sin\beta,\qquad T\cos\alpha = C\cos\beta,

gives the pole compression and the guy tension (:func:`clothesline_forces`)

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

:func:`clothesline_mass` is the mass over the pole angle,
:func:`clothesline_pole_angle` the book's buckling relation,
:func:`clothesline_yield_angle` and :func:`clothesline_yield_angles` the yield
optima, :func:`clothesline_optimal_angle` the least-mass angle of either mode.

Pure functions of numbers, below :mod:`tenseg.topologies` and
:mod:`tenseg.design`; :mod:`tenseg.design.clothesline` exports every name.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import numpy as np

from ..errors import StructureError
from ..materials import STEEL, Material, check_materials
from ..validation import DEG, check_choice, check_positive, check_real

__all__ = ["MODES", "ClotheslineForces", "ClotheslineMass", "clothesline_forces",
           "clothesline_mass", "clothesline_optimal_angle", "clothesline_pole_angle",
           "clothesline_yield_angle", "clothesline_yield_angles"]


class ClotheslineForces(NamedTuple):
    """Pole compression and guy tension (N, magnitudes)."""

    pole: Any
    guy: Any


# The clothesline's own angle checks, not validation.check_angles: both angles are measured from
# the vertical (ERRATA 1), alpha is one number and the pole may stand upright (beta = 0).
def _alpha(alpha: Any) -> float:
    a = check_real("alpha", alpha, hint="the guy wire angle from the vertical, rad")
    if not 0 < a < math.pi / 2:
        raise StructureError(f"alpha = {a * DEG:.6g} deg is outside (0, 90) deg: the guy wire "
                             "angle is measured from the vertical (ERRATA 1)")
    return a


def _beta(beta: Any) -> Any:
    """Pole angle(s) from the vertical in [0, pi/2)."""
    if np.ndim(beta) == 0:
        b = check_real("beta", beta, hint="the pole angle from the vertical, rad")
        if not 0 <= b < math.pi / 2:
            raise StructureError(f"beta = {b * DEG:.6g} deg is outside [0, 90) deg: the pole "
                                 "angle is measured from the vertical (ERRATA 1)")
        return b
    arr = np.asarray(beta, dtype=float)
    bad = np.flatnonzero(~(np.isfinite(arr) & (arr >= 0) & (arr < math.pi / 2)))
    if bad.size:
        k = int(bad[0])
        raise StructureError(f"beta[{k}] = {arr.ravel()[k] * DEG:.6g} deg is outside [0, 90) "
                             "deg: the pole angle is measured from the vertical (ERRATA 1)")
    return arr


def clothesline_forces(alpha: float, beta: Any, t: float = 1.0) -> ClotheslineForces:
    r"""Pole compression C and guy tension T of the clothesline (Fig. 1.7, book line 107).

    .. math:: C = \frac{t}{\cos\beta\tan\alpha + \sin\beta},\qquad
              T = C\,\frac{\cos\beta}{\cos\alpha}

    (equilibrium of the pole top; angles from the vertical, ERRATA 1).

    Parameters
    ----------
    alpha : float
        Guy wire angle from the vertical (rad), in (0, pi/2).
    beta : float or array_like
        Pole angle from the vertical (rad), in [0, pi/2), leaning away from
        the line.
    t : float
        Line tension (N).

    Returns
    -------
    ClotheslineForces
    """
    a = _alpha(alpha)
    b = _beta(beta)
    t = check_positive("t", t, "the clothesline tension, N")
    C = t / (np.cos(b) * math.tan(a) + np.sin(b))
    T = C * np.cos(b) / math.cos(a)
    if np.ndim(C) == 0:
        return ClotheslineForces(float(C), float(T))
    return ClotheslineForces(C, T)


def clothesline_pole_angle(alpha: float) -> float:
    r"""Pole angle of the minimal-mass clothesline under buckling (Fig. 1.7, book line 113).

    The positive root of :math:`4\tan^2\beta + 5\tan\alpha\tan\beta = 1`,

    .. math:: \tan\beta = \frac{-5\tan\alpha + \sqrt{25\tan^2\alpha + 16}}{8},

    with both angles measured from the vertical (ERRATA 1): for
    :math:`\alpha = 45^\circ`, :math:`\beta = 9.95^\circ` (the book's "80 deg" is
    measured from the ground).  It is where the pole's buckling mass
    :math:`\propto \sec^2\beta\,(\cos\beta\tan\alpha + \sin\beta)^{-1/2}` is
    stationary (the pole leaning away from the line, towards the guy
    anchor); the guy wire's mass, a factor :math:`c_s\sqrt t/(c_b h)`
    smaller, is left out (:func:`clothesline_optimal_angle` keeps it).

    Parameters
    ----------
    alpha : float
        Guy wire angle from the vertical (rad), in (0, pi/2).

    Returns
    -------
    float
        :math:`\beta` (rad) from the vertical.
    """
    ta = math.tan(_alpha(alpha))
    return math.atan((-5 * ta + math.sqrt(25 * ta * ta + 16)) / 8)


#: How the pole fails.
MODES = ("buckling", "yield")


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
