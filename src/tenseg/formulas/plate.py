r"""Closed forms of tensegrity plates (Secs. 3.8, 3.11.2): the offset of neighbouring units.

Neighbouring units are translated by :math:`\mathbf t_3` so that nodes of
one lie on strings of the other (topology A: (3.56)-(3.57); topology B:
(3.59)-(3.60)); :func:`plate_offset`.

Pure functions of numbers, below :mod:`tenseg.topologies` and
:mod:`tenseg.design`; :mod:`tenseg.design.plate` exports every name.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..validation import check_choice, check_positive, check_real

__all__ = ["PlateOffset", "plate_offset"]


class PlateOffset(NamedTuple):
    """Translation between two connected plate units and the contact positions."""

    t: np.ndarray
    beta_b: float
    beta_t: float


def plate_offset(topology: str = "A", r: float = 1.0, alpha: float = np.pi / 6) -> PlateOffset:
    r"""Translation :math:`\mathbf t_3` of the second unit and the contact parameters (Sec. 3.11.2).

    Topology A (book line 2557):

    .. math:: \beta_b = \beta_t = \tfrac12\left(1 + \sqrt3\tan(\alpha/2)\right),\qquad
              \mathbf t_{3A} = -\frac{3r}{2}\begin{bmatrix}1\\ \tan(\alpha/2)\end{bmatrix};

    topology B (book line 2581, with the factor r of ERRATA 17):

    .. math:: \beta_b = \beta_t = \frac{3 - 6\cos\alpha}{\sqrt3\sin\alpha - 3\cos\alpha} - 1,\qquad
              \mathbf t_{3B} = \frac{3r}{2}\begin{bmatrix} -1\\
              \dfrac{\sqrt3\cos\alpha + 3\sin\alpha - 2\sqrt3}{\sqrt3\sin\alpha - 3\cos\alpha}
              \end{bmatrix}.

    At :math:`\alpha = \pi/6` these are (3.58) and (3.61):
    :math:`\beta = \sqrt3 - 1`, :math:`\mathbf t_{3A} = \tfrac{3r}{2}(-1, \sqrt3-2)` and
    :math:`\beta = 2 - \sqrt3`, :math:`\mathbf t_{3B} = \tfrac{3r}{2}(-1, 2-\sqrt3)`, both of
    length :math:`3\sqrt{2-\sqrt3}\,r`.  The formulas hold for the node
    placement of ERRATA 16 (they were derived with it).

    Parameters
    ----------
    topology : {"A", "B"}
        Connection of Sec. 3.8.1 or 3.8.2.
    r : float
        Radius of the units (m).
    alpha : float
        Twist of the units (rad).

    Returns
    -------
    PlateOffset
    """
    check_choice("topology", topology, ("A", "B"))
    r = check_positive("r", r, "the plate unit radius, m")
    alpha = check_real("alpha", alpha, hint="the twist, rad")
    s3 = np.sqrt(3.0)
    if topology == "A":
        beta = 0.5 * (1 + s3 * np.tan(alpha / 2))
        t = -1.5 * r * np.array([1.0, np.tan(alpha / 2)])
    else:
        den = s3 * np.sin(alpha) - 3 * np.cos(alpha)
        beta = (3 - 6 * np.cos(alpha)) / den - 1
        t = 1.5 * r * np.array([-1.0, (s3 * np.cos(alpha) + 3 * np.sin(alpha) - 2 * s3) / den])
    return PlateOffset(t, float(beta), float(beta))
