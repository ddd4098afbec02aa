r"""Closed forms of the clothesline (Fig. 1.7, book lines 107-115, ERRATA 1).

A pole leaning by :math:`\beta` from the vertical holds at height h the line
(tension t) and a guy wire at :math:`\alpha` from the vertical.  Equilibrium
of the pole top gives the pole compression and the guy tension

.. math:: C = \frac{t}{\cos\beta\tan\alpha + \sin\beta},\qquad
          T = C\,\frac{\cos\beta}{\cos\alpha}

(:func:`clothesline_forces`); :func:`clothesline_pole_angle` is the pole
angle of least mass.

Pure functions of numbers, below :mod:`tenseg.topologies` and
:mod:`tenseg.design`; :mod:`tenseg.design.clothesline` exports every name.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import numpy as np

from ..errors import StructureError
from ..validation import check_positive, check_real
from ._checks import DEG

__all__ = ["ClotheslineForces", "clothesline_forces", "clothesline_pole_angle"]


class ClotheslineForces(NamedTuple):
    """Pole compression and guy tension (N, magnitudes)."""

    pole: Any
    guy: Any


# The clothesline's own angle checks, not _checks.check_angles: both angles are measured from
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
