r"""Class-2 tensegrity columns of stacked right-handed regular prisms (Sec. 3.7, Fig. 1.27).

A column of total length :math:`\ell_0` and width :math:`w = 2r` is made of n
right-handed regular prisms of height :math:`\ell_n = \ell_0/n` and radii
:math:`r_t = r_b = r`, stacked without overlap so that the top ring of unit k
is the bottom ring of unit k+1 (Fig. 3.31, book line 2218).  Interior nodes
join two bars: the column is class 2.  Every unit is in self-equilibrium with
the force densities of its prism, (3.49) or (3.66) at :math:`\rho = 1`; the
column carries their sum, so interior rings get twice the ring force density
(superposition).  With the default minimal units this is the benchmark tower
:func:`tenseg.topologies.tower.prism_tower` with ``r = w/2`` and
``h = length/n``, with the same numbering.
"""

from __future__ import annotations

import numpy as np

from ..errors import StructureError
from ..formulas.column import column_optimal_units as column_optimal_units
from ..formulas.prism import check_bar_count, prism_admissible_twist, prism_force_densities
from ..structure import Structure
from ..validation import check_int, check_positive
from .registry import Param, register

__all__ = ["column", "column_optimal_units"]


def _check_lengths(length: float, width: float) -> tuple[float, float]:
    return (check_positive("length", length, "the column length l0, m"),
            check_positive("width", width, "the column width w, m"))


def _size(n: float, p: float = 3, diagonal: bool = False, **_: object) -> tuple[float, float]:
    """(nodes, members) of :func:`column`: as the prism tower, p more strings per unit with
    diagonals."""
    n, p = float(n), float(p)
    return p * (n + 1), p * n + p * (2 * n + 1) + (p * n if diagonal else 0.0)


@register("column",
          Param("n", int, None, "number of units (default n* of (3.54))"),
          Param("p", int, 3, "bars per unit, p >= 3"),
          Param("length", float, 10.0, "total length l0 (m)"),
          Param("width", float, 1.0, "width w = 2r (m)"),
          Param("alpha-deg", float, None, "twist of every unit, default 90 - 180/p"),
          Param("diagonal", bool, False, "use non-minimal units with diagonal strings"),
          size=_size, bytes_per_member=200,
          summary="class-2 column of n stacked right-handed regular prisms (Figs. 1.27, 3.31)")
def column(n: int | None = None, p: int = 3, *, length: float = 10.0,
           width: float | None = None, r: float | None = None, alpha: float | None = None,
           diagonal: bool = False, lambda_: float = 1.0) -> Structure:
    r"""Class-2 column of n stacked right-handed regular p-bar prisms (Sec. 3.7, Fig. 3.31).

    Parameters
    ----------
    n : int, optional
        Number of units; default the mass-optimal :math:`n^*` of (3.54)
        (:func:`column_optimal_units`).
    p : int
        Bars per unit, p >= 3.
    length : float
        Total length :math:`\ell_0` (m); each unit has height :math:`\ell_0/n`.
    width, r : float
        Width :math:`w = 2r` or radius r (m); give at most one (default
        w = 1 m).
    alpha : float, optional
        Twist of every unit (rad).  Minimal units: only (3.50).  With
        ``diagonal=True``: any twist in (3.67), force densities (3.66); such a
        column has no mechanisms besides rigid motions for p = 3 (Sec. 3.9.1).
    diagonal : bool
        Use non-minimal units (p diagonal strings each, Sec. 3.9).
    lambda_ : float
        Bar force density (N/m, compression positive).

    Returns
    -------
    Structure
        Node ``k p + i`` is node i of ring k (k = 0..n, ring k at height
        :math:`k\ell_0/n`, turned by :math:`k\alpha`).  Members: the bars of
        every unit (bottom node i to top node i+1), the vertical strings
        (bottom i to top i), the diagonal strings if any (bottom i to top
        i-1), then the rings.
    """
    p = check_bar_count(p, 3)
    if width is not None and r is not None:
        raise StructureError("give the column's width or its radius r, not both (w = 2r)")
    if width is None:
        width = 1.0 if r is None else 2.0 * check_positive("r", r, "the column radius, m")
    length, width = _check_lengths(length, width)
    if n is None:
        n = column_optimal_units(length, width, p)
    n = check_int("n", n, 1, "the number of units of a column")
    lambda_ = check_positive("lambda_", lambda_, "the bar force density, N/m")
    alpha = prism_admissible_twist(p, alpha, diagonal=bool(diagonal))
    fd = prism_force_densities(p, alpha, lambda_=lambda_)
    radius, h = width / 2, length / n
    k = np.repeat(np.arange(n + 1), p)
    i = np.tile(np.arange(p), n + 1)
    theta = 2 * np.pi * i / p + k * alpha
    nodes = np.vstack([radius * np.cos(theta), radius * np.sin(theta), h * k])
    unit = np.repeat(np.arange(n), p)
    j = np.tile(np.arange(p), n)
    bottom = unit * p + j
    top = (unit + 1) * p
    bars = np.column_stack([bottom, top + (j + 1) % p])
    groups = [np.column_stack([bottom, top + j])]
    sigmas = [np.full(n * p, fd.gamma_v)]
    if diagonal:
        groups.append(np.column_stack([bottom, top + (j - 1) % p]))
        sigmas.append(np.full(n * p, fd.gamma_d))
    groups.append(np.column_stack([k * p + i, k * p + (i + 1) % p]))
    ring = np.full(n + 1, 2.0)
    ring[[0, -1]] = 1.0
    sigmas.append(np.repeat(ring, p) * fd.gamma_b)
    sigma = np.concatenate([np.full(n * p, -lambda_), *sigmas])
    return Structure(nodes, bars=bars, strings=np.vstack(groups), force_density=sigma)
