"""Towers of stacked regular minimal prisms (the benchmark towers).

Layer k (k = 0..n) holds p nodes on a circle of radius r at height k h,
rotated by k alpha; stage k is the minimal regular prism between layers k and
k+1.  Consecutive stages share a ring, so interior nodes join two bars
(class 2).  Each stage is in self-equilibrium with the force densities (3.49)
at rho = 1; the tower carries their sum (interior rings get twice the ring
force density), which is an equilibrium by superposition.
"""

from __future__ import annotations

from ..structure import Structure
from ..validation import check_int, check_positive
from .columns import column
from .registry import Param, register

__all__ = ["prism_tower"]


def _size(n: float, p: float = 3, **_: object) -> tuple[float, float]:
    """(nodes, members) of :func:`prism_tower`: p (n + 1) nodes, p n bars, p (2 n + 1) strings."""
    n, p = float(n), float(p)
    return p * (n + 1), p * n + p * (2 * n + 1)


@register("tower",
          Param("n", int, 10, "number of stages"),
          Param("p", int, 3, "bars per stage"),
          Param("r", float, 1.0, "radius of every ring (m)"),
          Param("h", float, 1.0, "height of one stage (m)"),
          Param("alpha-deg", float, None, "twist per stage (default 90 - 180/p)"),
          size=_size, bytes_per_member=200,
          summary="tower of n stacked regular minimal p-bar prisms (class 2)")
def prism_tower(n: int = 10, p: int = 3, r: float = 1.0, h: float = 1.0,
                alpha: float | None = None, lambda_: float = 1.0) -> Structure:
    r"""Tower of ``n`` stacked regular minimal ``p``-bar prisms.

    The 500-stage 3-bar tower has 1503 nodes, 1500 bars and 3003 strings.

    Parameters
    ----------
    n : int
        Number of stages (prisms), n >= 1.
    p : int
        Bars per stage, p >= 3.
    r, h : float
        Ring radius and stage height (m).
    alpha : float, optional
        Twist of each stage (rad); only the equilibrium twist
        :math:`\pi/2 - \pi/p` (3.50) of a minimal prism is accepted (the
        default).
    lambda_ : float
        Bar force density of every stage (N/m, compression positive).

    Returns
    -------
    Structure
        :math:`(n + 1) p` nodes, :math:`n p` bars and :math:`(2n + 1) p`
        strings in the order of the Notes, with the force densities below.

    Notes
    -----
    Node ``k p + i`` is node i of layer k.  Members, in order: the bars of
    each stage (bottom node i to top node i+1), then the vertical strings of
    each stage (bottom i to top i), then the rings of each layer.
    Force densities: bars :math:`-\lambda`, verticals :math:`\lambda`, end
    rings :math:`\lambda / (2\sin(\pi/p))` and interior rings twice that.
    """
    n = check_int("n", n, 1, "stages of a tower")
    p = check_int("p", p, 3, "bars per stage")
    r = check_positive("r", r, "ring radius, m")
    h = check_positive("h", h, "stage height, m")
    # The tower is the minimal column of Sec. 3.7 described by its stage height.
    return column(n, p=p, length=n * h, r=r, alpha=alpha, lambda_=lambda_)
