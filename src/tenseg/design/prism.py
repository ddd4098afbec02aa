r"""Regular tensegrity prisms: equilibrium twist and force densities (Secs. 3.6, 3.9, 3.11.1).

With :math:`p` bars, :math:`\phi = 2\pi/p`, twist :math:`\alpha` and radius
ratio :math:`\rho = r_t/r_b`, a minimal regular prism (p bars, 3p strings) is
in self-equilibrium only at the twist (3.50); adding p diagonal strings
(the non-minimal prism of Sec. 3.9) admits the range (3.67).  The force
densities are (3.49) and (3.66).  These closed forms hold for the node
placement of Sec. 3.11.1 with the sign of ERRATA 16, the one
:func:`tenseg.topologies.regular_prism` builds.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from ..errors import StructureError
from ..validation import check_int, check_positive, check_real

__all__ = ["TWIST_TOL", "PrismForceDensities", "check_bar_count", "prism_admissible_twist",
           "prism_force_densities", "prism_twist"]

#: Twists within this distance (rad) of an admissible bound are snapped to it, so
#: that a twist typed in degrees on the command line is accepted.
TWIST_TOL = 1e-9


class PrismForceDensities(NamedTuple):
    """Force densities of a regular prism (N/m); compression positive for the bars."""

    lambda_b: float
    gamma_t: float
    gamma_b: float
    gamma_v: float
    gamma_d: float


def check_bar_count(p: Any, smallest: int = 2) -> int:
    """The number of bars p of a regular prism, an integer >= ``smallest``."""
    return check_int("p", p, smallest, "the number of bars of a regular prism")


def prism_twist(p: int) -> float:
    r"""Equilibrium twist of the minimal regular p-bar prism, (3.50) (book line 2162).

    .. math:: \alpha = \frac{\pi}{2} - \frac{\pi}{p}

    30 deg for p = 3, 45 deg for p = 4, 60 deg for p = 6 (book line 2164).

    Parameters
    ----------
    p : int
        Number of bars, p >= 2.

    Returns
    -------
    float
        The twist (rad).
    """
    p = check_bar_count(p)
    return float(np.pi / 2 - np.pi / p)


def prism_admissible_twist(p: int, alpha: float | None = None, *, diagonal: bool) -> float:
    r"""The twist ``alpha`` checked against (3.50) or, with diagonal strings, (3.67).

    .. math:: \alpha = \frac{\pi}{2} - \frac{\pi}{p}\ \text{(minimal, 3.50)},\qquad
              \frac{\pi}{2} - \frac{\pi}{p} \le \alpha \le \frac{\pi}{2}\
              \text{(with diagonals, 3.67)}.

    Twists within :data:`TWIST_TOL` of a bound are snapped to it.

    Parameters
    ----------
    p : int
        Number of bars, p >= 2.
    alpha : float, optional
        Twist (rad); default the minimal twist (3.50).
    diagonal : bool
        Whether the prism has diagonal strings (Sec. 3.9).

    Returns
    -------
    float
        The twist (rad).

    Raises
    ------
    StructureError
        Outside (3.50) for a minimal prism, outside (3.67) with diagonals.
    """
    p = check_bar_count(p)
    lo = prism_twist(p)
    if alpha is None:
        return lo
    alpha = check_real("alpha", alpha, hint="the twist, rad")
    if not diagonal:
        if abs(alpha - lo) > TWIST_TOL:
            raise StructureError(
                f"a minimal regular {p}-bar prism is in equilibrium only at the twist "
                f"alpha = pi/2 - pi/p = {np.degrees(lo):.6g} deg (3.50); got "
                f"{np.degrees(alpha):.6g} deg. Add diagonal strings (diagonal=True) for twists "
                f"in [{np.degrees(lo):.6g}, 90] deg (3.67)"
            )
        return lo
    if alpha < lo - TWIST_TOL or alpha > np.pi / 2 + TWIST_TOL:
        raise StructureError(
            f"twist alpha = {np.degrees(alpha):.6g} deg is outside the admissible range "
            f"pi/2 - pi/p <= alpha <= pi/2, i.e. [{np.degrees(lo):.6g}, 90] deg for p = {p} "
            "(3.67): outside it a vertical or diagonal string would have to push"
        )
    if abs(alpha - lo) <= TWIST_TOL:
        return lo
    if abs(alpha - np.pi / 2) <= TWIST_TOL:
        return float(np.pi / 2)
    return float(alpha)


def prism_force_densities(p: int, alpha: float | None = None, *, rho: float = 1.0,
                          lambda_: float = 1.0) -> PrismForceDensities:
    r"""Force densities of a regular p-bar prism in self-equilibrium, (3.49) and (3.66).

    With :math:`\rho = r_t/r_b` (Sec. 3.9.1, book line 2437; Sec. 3.11.1):

    .. math::
        \begin{pmatrix}\gamma_t\\ \gamma_b\\ \gamma_v\\ \gamma_d\end{pmatrix}
        = \frac{\lambda_b}{\cos(\alpha-\pi/p)}
        \begin{pmatrix}\rho^{-1}\cos(\pi/p)\\ \rho\cos(\pi/p)\\
        2\cos\alpha\cos(\pi/p)\\ -\cos(\alpha+\pi/p)\end{pmatrix},
        \qquad \frac{\pi}{2}-\frac{\pi}{p} \le \alpha \le \frac{\pi}{2}. \quad (3.66)

    At the minimal twist :math:`\alpha = \pi/2 - \pi/p` (3.50) the diagonal
    force density vanishes and (3.66) reduces to (3.49) (book line 2158),

    .. math:: (\gamma_t, \gamma_b, \gamma_v)
              = \lambda_b\left(\frac{\rho^{-1}}{2\sin(\pi/p)},
              \frac{\rho}{2\sin(\pi/p)}, 1\right);

    at :math:`\alpha = \pi/2` the vertical strings are slack.  Both hold for
    the node placement of ERRATA 16.

    Parameters
    ----------
    p : int
        Number of bars, p >= 2.
    alpha : float, optional
        Twist (rad); default the minimal twist (3.50).
    rho : float
        Radius ratio :math:`r_t / r_b > 0`.
    lambda_ : float
        Bar force density :math:`\lambda_b > 0` (compression).

    Returns
    -------
    PrismForceDensities

    Raises
    ------
    StructureError
        Outside the twist range (3.67), where some string would have to push.
    """
    p = check_bar_count(p)
    rho = check_positive("rho", rho, "the radius ratio r_t/r_b")
    lambda_ = check_positive("lambda_", lambda_, "the bar force density, N/m")
    alpha = prism_admissible_twist(p, alpha, diagonal=p > 2)
    if alpha == prism_twist(p):
        # (3.49) exactly; (3.66) is 0/0 there for p = 2
        ring = lambda_ / (2 * np.sin(np.pi / p))
        return PrismForceDensities(lambda_, float(ring / rho), float(ring * rho), lambda_, 0.0)
    c = np.cos(alpha - np.pi / p)
    cp = np.cos(np.pi / p)
    gv = 0.0 if alpha == np.pi / 2 else 2 * np.cos(alpha) * cp / c
    gd = -np.cos(alpha + np.pi / p) / c
    return PrismForceDensities(lambda_, float(lambda_ * cp / (rho * c)),
                               float(lambda_ * rho * cp / c), float(lambda_ * gv),
                               float(lambda_ * gd))
