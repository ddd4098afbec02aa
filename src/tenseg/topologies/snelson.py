r"""Snelson-style class-1 towers of overlapping left- and right-handed prisms (Sec. 1.4.3).

"The first method is to stack the prisms alternating between left- and
right-handed prisms while allowing the units to overlap.  This produces a
class 1 tensegrity column of the type that Kenneth Snelson uses in his
artwork" (book line 339, Fig. 1.14).  The book gives no equilibrium for it;
here the geometry is chosen so that a strictly feasible self-stress exists
and the general solver (:func:`tenseg.statics.feasibility.prestress`, a linear
program) finds it.

Geometry (stage k = 0..n-1, :math:`s_k = (-1)^k`, :math:`\phi = 2\pi/p`):
bottom nodes :math:`B_{k,j}` at angle :math:`\theta_k + j\phi`, height
:math:`k(h-\delta)`; top nodes :math:`T_{k,j}` at angle
:math:`\theta_k + j\phi + s_k\alpha`, height :math:`k(h-\delta) + h`, all on
radius r, with :math:`\theta_{k+1} = \theta_k + s_k\alpha + \phi/2`, so that
each bottom node of stage k+1 lies, in plan, midway between two top nodes of
stage k, a height :math:`\delta` below them (the overlap).  Each stage is a
regular prism of handedness :math:`s_k` (bars :math:`B_{k,j}\to T_{k,j+s_k}`,
verticals :math:`B_{k,j}\to T_{k,j}`, bottom and top rings).  Each overlap
adds 4p strings: two *saddle* strings from every :math:`B_{k+1,j}` to its two
neighbours :math:`T_{k,j}`, :math:`T_{k,j+1}`, a *bottom link* from
:math:`B_{k+1,j}` to the nearest (in angle) bottom node of stage k, and a *top
link* from :math:`T_{k,j}` to the nearest top node of stage k+1.

Why the links: saddle strings alone cannot all be in tension, because a rigid
vertical shift of stage k+1 against stage k shortens every saddle string by
the same amount, so by virtual work their force densities must sum to zero;
the links lengthen under that shift and close the balance.  With the default
twist :math:`\alpha = \alpha^* + (\pi/2 - \alpha^*)/6`, :math:`\alpha^* =
\pi/2-\pi/p`, and overlap :math:`\delta = 0.3h` the prestress is strictly
feasible for p = 3..8 and any number of stages (tested); other choices may
not be, and then :class:`~tenseg.errors.InfeasibleError` says so.
"""

from __future__ import annotations

import numpy as np

from ..errors import InfeasibleError, StructureError
from ..formulas.prism import check_bar_count as _check_p
from ..structure import Structure
from ..validation import check_int, check_positive, check_real
from .registry import Param, register, size_counts

__all__ = ["snelson_tower", "snelson_tower_geometry"]


def _wrap(x: np.ndarray) -> np.ndarray:
    return (x + np.pi) % (2 * np.pi) - np.pi


def snelson_tower_geometry(n: int = 3, p: int = 3, *, r: float = 1.0, h: float = 1.0,
                           overlap: float = 0.3, alpha: float | None = None) -> Structure:
    r"""Nodes, bars and strings of the Snelson-style tower, without force densities.

    See the module docstring for the layout and :func:`snelson_tower` for the
    parameters.  Node :math:`2pk + j` is :math:`B_{k,j}`, node
    :math:`2pk + p + j` is :math:`T_{k,j}`.  Members: bars (stage by stage),
    then strings grouped as verticals, bottom rings, top rings, saddle
    strings, bottom links, top links.
    """
    p = _check_p(p, 3)
    n = check_int("n", n, 2, "stages of a Snelson tower; one stage is regular_prism")
    r, h = (check_positive(name, v, "a length of the Snelson tower, m")
            for name, v in (("r", r), ("h", h)))
    overlap = check_real("overlap", overlap, hint="fraction of a stage's height")
    if not 0 < overlap < 1:
        raise StructureError(f"overlap is the fraction of a stage's height shared with the next "
                             f"and must lie strictly between 0 and 1; got {overlap}")
    lo = np.pi / 2 - np.pi / p
    a = lo + (np.pi / 2 - lo) / 6 if alpha is None else check_real("alpha", alpha,
                                                                    hint="the twist, rad")
    if not 0 < a < np.pi - 2 * np.pi / p:
        raise StructureError(f"twist alpha must lie in (0, 180 - 360/p) deg = (0, "
                             f"{180 - 360 / p:.6g}) deg, where the bars would meet on the axis; "
                             f"got {np.degrees(a):.6g} deg")
    n, phi = int(n), 2 * np.pi / p
    k = np.arange(n)
    s = np.where(k % 2 == 0, 1.0, -1.0)
    theta = np.concatenate([[0.0], np.cumsum(s * a + phi / 2)[:-1]])
    j = np.arange(p)
    ang_b = theta[:, None] + j * phi                       # (n, p)
    ang_t = ang_b + (s * a)[:, None]
    z_b = np.repeat(k * h * (1 - overlap), p).reshape(n, p)
    ang = np.concatenate([ang_b, ang_t], axis=1).ravel()
    z = np.concatenate([z_b, z_b + h], axis=1).ravel()
    nodes = np.vstack([r * np.cos(ang), r * np.sin(ang), z])
    B = 2 * p * k[:, None] + j                             # node indices (n, p)
    T = B + p
    sk = s.astype(int)[:, None]
    bars = np.column_stack([B.ravel(), T[k[:, None], (j + sk) % p].ravel()])
    vert = np.column_stack([B.ravel(), T.ravel()])
    ring_b = np.column_stack([B.ravel(), B[:, (j + 1) % p].ravel()])
    ring_t = np.column_stack([T.ravel(), T[:, (j + 1) % p].ravel()])
    ki = k[:-1]
    saddle = np.column_stack([np.repeat(B[ki + 1].ravel(), 2),
                              np.stack([T[ki], T[ki][:, (j + 1) % p]], axis=-1).ravel()])
    # nearest-in-angle partners: offsets depend only on the parity of the overlap
    o = np.arange(p)
    off_b = np.argmin(np.abs(_wrap((s[ki] * a + phi / 2)[:, None] - o * phi)), axis=1)
    off_t = np.argmin(np.abs(_wrap((phi / 2 - s[ki] * a)[:, None] + o * phi)), axis=1)
    link_b = np.column_stack([B[ki + 1].ravel(),
                              B[ki[:, None], (j + off_b[:, None]) % p].ravel()])
    link_t = np.column_stack([T[ki].ravel(),
                              T[ki[:, None] + 1, (j + off_t[:, None]) % p].ravel()])
    strings = np.vstack([vert, ring_b, ring_t, saddle, link_b, link_t])
    return Structure(nodes, bars=bars, strings=strings)


def _size(n: float, p: float = 3, **_: object) -> tuple[float, float]:
    """(nodes, members) of :func:`snelson_tower`: 2 p n nodes, p n bars, p (7 n - 4) strings."""
    n, p = float(n), float(p)
    return 2 * p * n, p * n + p * (7 * n - 4)


@register("snelson-tower",
          Param("n", int, 3, "number of stages n >= 2"),
          Param("p", int, 3, "bars per stage p >= 3"),
          Param("r", float, 1.0, "radius (m)"),
          Param("h", float, 1.0, "height of one stage (m)"),
          Param("overlap", float, 0.3, "overlap of consecutive stages, fraction of h"),
          Param("alpha-deg", float, None, "twist of every stage (default a* + (90 - a*)/6)"),
          # the prestress LP (HiGHS) dominates: 5 to 9 kB a member, measured
          size=_size, bytes_per_member=6000,
          summary="Snelson-style class-1 tower of overlapping alternating prisms (Fig. 1.14)")
def snelson_tower(n: int = 3, p: int = 3, *, r: float = 1.0, h: float = 1.0,
                  overlap: float = 0.3, alpha: float | None = None,
                  lambda_: float = 1.0) -> Structure:
    r"""Snelson-style class-1 tower with its prestress found by the general solver (Fig. 1.14).

    Parameters
    ----------
    n : int
        Number of stages, n >= 2; stage k is right-handed for even k.
    p : int
        Bars per stage, p >= 3.
    r, h : float
        Radius and stage height (m).
    overlap : float
        :math:`\delta/h`, the fraction of a stage's height shared with the
        next stage, in (0, 1).
    alpha : float, optional
        Twist of every stage (rad); default
        :math:`\alpha^* + (\pi/2-\alpha^*)/6` with :math:`\alpha^* = \pi/2-\pi/p`.
    lambda_ : float
        The largest bar force density (N/m); the prestress is scaled to it.

    Returns
    -------
    Structure
        :func:`snelson_tower_geometry` with the force densities of
        :func:`tenseg.statics.feasibility.prestress`: every string strictly in
        tension, every bar in compression, in self-equilibrium.

    Raises
    ------
    InfeasibleError
        When this geometry admits no strictly feasible prestress (choose a
        twist nearer the default, or another overlap).
    """
    from ..resources import check_lp_members
    from ..statics.feasibility import prestress

    lambda_ = check_positive("lambda_", lambda_, "the bar force density, N/m")
    counts = size_counts(_size, {"n": n, "p": p})
    if counts is not None:
        check_lp_members(counts[1], f"the prestress of snelson_tower(n={n!r}, p={p!r})",
                         "give a smaller n or p")
    s = snelson_tower_geometry(n, p, r=r, h=h, overlap=overlap, alpha=alpha)
    result = prestress(s)
    if not result.feasible:
        raise InfeasibleError(
            f"this Snelson tower (n = {n}, p = {p}, overlap = {overlap}, alpha = "
            f"{'default' if alpha is None else f'{np.degrees(alpha):.6g} deg'}) has no strictly "
            f"feasible prestress ({result.status}); use the default twist or another overlap"
        )
    sigma = result.force_density
    return s.with_force_density(sigma * lambda_ / np.max(-sigma[: s.n_bars]))
