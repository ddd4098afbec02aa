r"""Class-1 tensegrity plates of three-bar minimal prisms (Sec. 3.8, Figs. 3.35-3.41).

Copies of one three-bar minimal regular prism (:math:`r_t = r_b = r`, height h,
twist :math:`\pi/6`) are translated in the plane so that nodes of one prism lie
exactly on strings of its neighbour (book line 2279):

* topology A: the bottom node :math:`\mathbf n'_0` of the second prism lies on
  the bottom string :math:`\mathbf n_1\mathbf n_2` of the first and its top node
  :math:`\mathbf n'_5` on the top string :math:`\mathbf n_3\mathbf n_4`, (3.56)-(3.57);
* topology B: :math:`\mathbf n'_0` lies on :math:`\mathbf n_1\mathbf n_2` and the
  top node :math:`\mathbf n_3` of the first prism on the top string
  :math:`\mathbf n'_4\mathbf n'_5` of the second, (3.59)-(3.60).

Node numbering is that of :func:`~tenseg.topologies.prism.regular_prism`
(Sec. 3.11.1 with ERRATA 16).  Each contact splits the string it lies on
(:func:`~tenseg.topologies.geometry.split_string_at_node`); the pieces keep
the string's tension, so every prism keeps its own equilibrium (3.49)
(Sec. 3.8.3: "the static equilibrium of the individual prisms remains
unaffected by such connections") and the plate is in self-equilibrium.
Hexagonal plates with :math:`n_r` rings (Sec. 3.8.4) place prisms on the
triangular lattice spanned by :math:`\mathbf t_3` and
:math:`\mathbf R_{\pi/3}\mathbf t_3`.
"""

from __future__ import annotations

import numpy as np

from ..errors import StructureError
from ..formulas.plate import PlateOffset as PlateOffset
from ..formulas.plate import plate_offset as plate_offset
from ..structure import Structure
from ..transforms import merge, translate
from ..validation import check_choice, check_int, check_positive
from .geometry import find_nodes_on_strings, split_string_at_node
from .prism import regular_prism
from .registry import Param, register

__all__ = ["PlateOffset", "hexagonal_lattice", "plate", "plate_offset", "plate_units"]


def _check_topology(topology: str) -> str:
    # Secs. 3.8.1 and 3.8.2
    return check_choice("topology", topology, ("A", "B"))


def hexagonal_lattice(rings: int) -> np.ndarray:
    r"""Lattice coordinates (a, b) of a hexagonal patch with ``rings`` rings, shape (n, 2).

    Ring 1 is the centre; ring k adds the :math:`6(k-1)` points at hexagonal
    distance k - 1, so there are :math:`n = 1 + 3 n_r (n_r - 1)` points (3.64).
    Points are ordered ring by ring, counter-clockwise.
    """
    m = check_int("rings", rings, 1, "the number of rings of a hexagonal plate") - 1
    a, b = (g.ravel() for g in np.meshgrid(np.arange(-m, m + 1), np.arange(-m, m + 1),
                                           indexing="ij"))
    dist = np.maximum(np.maximum(np.abs(a), np.abs(b)), np.abs(a + b))
    keep = dist <= m
    a, b, dist = a[keep], b[keep], dist[keep]
    # position angle in the lattice frame (basis at 60 deg) for a stable ring order
    ang = np.mod(np.arctan2(b * np.sqrt(3) / 2, a + b / 2), 2 * np.pi)
    order = np.lexsort((ang, dist))
    return np.column_stack([a[order], b[order]])


def plate_units(centres: np.ndarray, *, topology: str = "A", r: float = 1.0, h: float = 1.0,
                lambda_: float = 1.0) -> Structure:
    r"""Plate of minimal three-bar prisms at the given lattice points, connected.

    Parameters
    ----------
    centres : array_like of int, shape (n, 2)
        Lattice coordinates (a, b): the unit is translated by
        :math:`a\,\mathbf t_3 + b\,\mathbf R_{\pi/3}\mathbf t_3`.
    topology : {"A", "B"}
    r, h : float
        Radius and height of every unit (m).
    lambda_ : float
        Bar force density of every unit (N/m).

    Returns
    -------
    Structure
        Units in the order given (6 nodes each, numbered as in
        :func:`~tenseg.topologies.prism.regular_prism`); bars of every unit,
        then strings, then the second pieces of the strings split by a
        neighbour's node.
    """
    _check_topology(topology)
    cells = np.asarray(centres)
    if cells.ndim != 2 or cells.shape[1] != 2 or len(cells) == 0:
        raise StructureError(f"centres must be lattice coordinates of shape (n, 2); got shape "
                             f"{cells.shape}")
    if len(np.unique(cells, axis=0)) != len(cells):
        raise StructureError("centres lists the same lattice point twice")
    unit = regular_prism(3, rb=r, h=h, lambda_=lambda_)
    t0 = plate_offset(topology, r).t
    c, s = np.cos(np.pi / 3), np.sin(np.pi / 3)
    t1 = np.array([[c, -s], [s, c]]) @ t0
    shifts = cells[:, :1] * t0 + cells[:, 1:] * t1
    merged = merge([translate(unit, (dx, dy, 0.0)) for dx, dy in shifts])
    on_s, on_n = find_nodes_on_strings(merged, tol=1e-9 * max(r, h))
    return split_string_at_node(merged, on_s, on_n, tol=1e-9 * max(r, h))


def _size(rings: float, **_: object) -> tuple[float, float]:
    """(nodes, members) of :func:`plate`: u = 1 + 3 n_r (n_r - 1) prisms of 6 nodes, 3 bars
    and at most 14 strings each (9 of its own, the rest joining its neighbours)."""
    r = float(rings)
    units = 1 + 3 * r * (r - 1)
    return 6 * units, 17 * units


@register("plate",
          Param("rings", int, 2, "number of rings n_r >= 1 (n = 1 + 3 n_r (n_r - 1) prisms)"),
          Param("topology", str, "A", "how neighbouring prisms connect", ("A", "B")),
          Param("r", float, 1.0, "radius of every prism (m)"),
          Param("h", float, 1.0, "height of every prism (m)"),
          size=_size, bytes_per_member=500,
          summary="hexagonal class-1 plate of three-bar minimal prisms (Figs. 3.36-3.41)")
def plate(rings: int = 2, *, topology: str = "A", r: float = 1.0, h: float = 1.0,
          lambda_: float = 1.0) -> Structure:
    r"""Hexagonal flat plate of three-bar minimal prisms with :math:`n_r` rings (Sec. 3.8.4).

    Figs. 3.36 and 3.38 (two rings), 3.39 and 3.41 (three), 3.40 (four), book
    line 2385.  The plate has :math:`n = 1 + 3n_r(n_r-1)` prisms (3.64), each
    carrying the force densities (3.49) of a three-bar minimal prism; strings
    that hold a neighbour's node are split there and their pieces keep the
    string's tension.  Neighbouring prisms are :math:`\|\mathbf t_3\| =
    3\sqrt{2-\sqrt3}\,r` apart (book line 2398).

    Parameters
    ----------
    rings : int
        Number of rings :math:`n_r \ge 1` (1 gives a single prism).
    topology : {"A", "B"}
        Connection of Sec. 3.8.1 (two nodes of one prism on two strings of the
        other) or Sec. 3.8.2 (one node of each on a string of the other).
    r, h : float
        Radius and height of every prism (m).
    lambda_ : float
        Bar force density (N/m).

    Returns
    -------
    Structure
        As :func:`plate_units` over :func:`hexagonal_lattice` (rings) order:
        6 nodes per prism, numbered as in
        :func:`~tenseg.topologies.prism.regular_prism`, less the nodes merged
        onto a neighbour; bars of every prism, then strings, then the second
        pieces of the split strings; force densities (3.49) of every prism.
    """
    r, h = (check_positive(name, v, "a length of the plate units, m")
            for name, v in (("r", r), ("h", h)))
    return plate_units(hexagonal_lattice(rings), topology=_check_topology(topology), r=r, h=h,
                       lambda_=lambda_)
