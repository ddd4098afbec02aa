r"""Cable-strut structures with fixed boundaries: a Geiger cable dome and a tensegrity grid.

The grid is given by its topology, its fixed nodes and one force density per
member kind; the coordinates of the free nodes are the equilibrium of
:func:`tenseg.formfind.force_density_method` (one sparse solve,
:math:`\mathbf D_{ff}\mathbf N_f^T = -\mathbf D_{fx}\mathbf N_x^T`).  The dome's shape is
given (with every fixed node in one plane the force density method would make a
prestressed dome flat) and its prestress is the linear program of
:func:`tenseg.statics.prestress`.  Both are in exact equilibrium with the fixed
nodes as supports.

*Geiger cable dome* (D. H. Geiger's domes of the 1986 Seoul Olympics; in the
form of Yuan and Dong, "Feasible prestress modes for cable-strut structures",
Comput. Struct. 2003): n radial sectors and k hoops.  The compression ring
:math:`\mathbf B_i` (radius R, fixed) carries n *ridge* lines over the strut tops
:math:`\mathbf T_{j,i}` (j = 1..k) to a central hub C; every strut
:math:`\mathbf T_{j,i}\mathbf U_{j,i}` has its foot :math:`\mathbf U_{j,i}` held by the
*hoop* around its ring and by a *diagonal* up to the next strut top outwards
(:math:`\mathbf T_{j-1,i}`, the ring for j = 1); the hub lies level with the
innermost tops (every member there pulls outwards).  Class 1; :math:`(k + 1) n`
ridges, k n diagonals, k n hoops, k n struts.

*Tensegrity grid*: a double-layer grid of :math:`n_x \times n_y` cells, top nodes
:math:`\mathbf T_{ij}` and bottom nodes :math:`\mathbf B_{ij}` (i = 0..n_x,
j = 0..n_y), square string nets in both layers, a vertical string
:math:`\mathbf B_{ij}\mathbf T_{ij}` at every grid point and a strut from
:math:`\mathbf B_{ij}` to :math:`\mathbf T_{i+1,j+1}` in every cell (class 1);
the nodes of the perimeter are fixed.  6 n_x n_y + 2(n_x + n_y) + ... members:
:func:`tensegrity_grid` with :math:`n_x = n_y = 41` has 10,412.
"""

from __future__ import annotations

import numpy as np

from ..structure import Structure
from ..validation import check_int, check_positive
from .registry import Param, register, size_counts

__all__ = ["geiger_dome", "tensegrity_grid"]


def _dome_size(n: float, k: float = 2, **_: object) -> tuple[float, float]:
    """(nodes, members) of :func:`geiger_dome`: n (2k + 1) + 1 nodes, (4k + 1) n members."""
    n, k = float(n), float(k)
    return n * (2 * k + 1) + 1, (4 * k + 1) * n


def _grid_size(nx: float, ny: float | None = None, **_: object) -> tuple[float, float]:
    """(nodes, members) of :func:`tensegrity_grid`: 2 g nodes (g = (nx + 1)(ny + 1) grid
    points); nx ny struts, 2 (nx (ny + 1) + ny (nx + 1)) net strings, g verticals."""
    nx = float(nx)
    ny = nx if ny is None else float(ny)
    g = (nx + 1) * (ny + 1)
    return 2 * g, nx * ny + 2 * (nx * (ny + 1) + ny * (nx + 1)) + g


def _grid_bytes(nx: float, ny: float | None = None, **_: object) -> float:
    """Peak bytes a member of :func:`tensegrity_grid` costs: the SuperLU factors of D_ff
    fill a band as wide as the grid's narrow side, so 460 + 7.2 min(nx, ny) (measured
    with one BLAS thread: 524-532 at nx = 10 for ny = 1,000-4,000; 1,366, 1,637 and 1,888
    for square grids of 100, 150 and 200 cells)."""
    nx = float(nx)
    ny = nx if ny is None else float(ny)
    return 460.0 + 7.2 * min(nx, ny)


@register("dome",
          Param("n", int, 12, "radial sectors, n >= 3"),
          Param("k", int, 2, "hoops (struts per ridge), k >= 1"),
          Param("radius", float, 10.0, "radius of the compression ring (m)"),
          # the prestress LP (HiGHS) dominates, as in the Snelson tower: measured
          size=_dome_size, bytes_per_member=6500,
          summary="Geiger cable dome with its prestress (LP, ring fixed)")
def geiger_dome(n: int = 12, k: int = 2, *, radius: float = 10.0, rise: float = 0.15,
                strut: float = 0.12) -> Structure:
    r"""A Geiger cable dome (module notes) with a strictly feasible prestress.

    Parameters
    ----------
    n, k : int
        Sectors and hoops.
    radius : float
        Radius R of the fixed compression ring (m).
    rise, strut : float
        Height of the hub over the ring and length of the struts, relative to R;
        the strut tops lie on the paraboloid :math:`z = 	ext{rise}\,R(1 - r^2/R^2)`.

    Returns
    -------
    Structure
        Nodes: the ring ``B*`` (fixed in every direction), the tops ``T{j}_{i}``,
        the feet ``U{j}_{i}``, the hub ``C``; bars ``strut*``; strings ``ridge*``,
        ``diag*``, ``hoop*``; the force densities of the prestress LP
        (:func:`tenseg.statics.prestress`, largest 1 N/m), which balance every
        free node exactly.
    """
    from ..resources import check_lp_members

    n = check_int("n", n, 3, "sectors")
    k = check_int("k", k, 1, "hoops")
    counts = size_counts(_dome_size, {"n": n, "k": k})
    if counts is not None:
        check_lp_members(counts[1], f"the prestress of geiger_dome(n={n!r}, k={k!r})",
                         "give a smaller n or k")
    R = check_positive("radius", radius, "ring radius, m")
    rise = check_positive("rise", rise, "hub height over R")
    strut = check_positive("strut", strut, "strut length over R")
    ang = 2 * np.pi * np.arange(n) / n
    nodes: list[tuple[float, float, float]] = []
    names: list[str] = []

    def add(r: float, a: float, z: float, name: str) -> int:
        nodes.append((r * np.cos(a), r * np.sin(a), z))
        names.append(name)
        return len(nodes) - 1

    B = [add(R, a, 0.0, f"B{i}") for i, a in enumerate(ang)]
    T, U = [], []
    for j in range(1, k + 1):
        r = R * (1 - j / (k + 1))
        z = rise * R * (1 - (r / R) ** 2)
        T.append([add(r, a, z, f"T{j}_{i}") for i, a in enumerate(ang)])
        U.append([add(r, a, z - strut * R, f"U{j}_{i}") for i, a in enumerate(ang)])
    # the hub: every member there pulls outwards, so the ridges meet it level
    C = add(0.0, 0.0, nodes[T[-1][0]][2], "C")
    bars = [(T[j][i], U[j][i]) for j in range(k) for i in range(n)]
    tops = [B, *T]
    ridges = [(tops[j][i], tops[j + 1][i]) for j in range(k) for i in range(n)] + \
        [(T[-1][i], C) for i in range(n)]
    diags = [(U[j][i], tops[j][i]) for j in range(k) for i in range(n)]
    hoops = [(U[j][i], U[j][(i + 1) % n]) for j in range(k) for i in range(n)]
    s = Structure(np.array(nodes).T, bars=bars, strings=ridges + diags + hoops,
                  supports=[(b, "xyz") for b in B], node_names=names,
                  bar_names=[f"strut{m}" for m in range(len(bars))],
                  string_names=[f"ridge{m}" for m in range(len(ridges))]
                  + [f"diag{m}" for m in range(len(diags))]
                  + [f"hoop{m}" for m in range(len(hoops))])
    from ..statics import prestress  # the LP, loaded only when a dome is built

    return s.with_force_density(prestress(s, require=True).force_density)


@register("grid",
          Param("nx", int, 10, "cells along x"),
          Param("ny", int, None, "cells along y (default nx)"),
          Param("a", float, 1.0, "cell size (m)"),
          # one sparse LU of D_ff (SuperLU) on top of the build, whose fill grows with the
          # grid's width: measured
          size=_grid_size, bytes_per_member=_grid_bytes,
          summary="double-layer tensegrity grid form-found by the force "
                                   "density method (perimeter fixed)")
def tensegrity_grid(nx: int = 10, ny: int | None = None, *, a: float = 1.0, strut: float = 1.0,
                    net: float = 4.0, vertical: float = 2.0) -> Structure:
    r"""A double-layer tensegrity grid (module notes), form-found with its perimeter fixed.

    Parameters
    ----------
    nx, ny : int
        Cells along x and y (ny defaults to nx).
    a : float
        Cell size (m); the layers start a apart.
    strut, net, vertical : float
        Force densities (N/m): struts :math:`-\text{strut}`, the two nets and the
        vertical strings the others.

    Returns
    -------
    Structure
        Nodes ``T{i}_{j}`` then ``B{i}_{j}``; bars, then the top net, the
        bottom net and the vertical strings.
    """
    nx = check_int("nx", nx, 1, "cells along x")
    ny = nx if ny is None else check_int("ny", ny, 1, "cells along y")
    a = check_positive("a", a, "cell size, m")
    grid = np.meshgrid(np.arange(nx + 1), np.arange(ny + 1), indexing="ij")
    I, J = grid[0].reshape(-1), grid[1].reshape(-1)
    g = (nx + 1) * (ny + 1)

    def t(i: np.ndarray, j: np.ndarray) -> np.ndarray:
        return i * (ny + 1) + j

    nodes = np.vstack([np.concatenate([a * I, a * I]), np.concatenate([a * J, a * J]),
                       np.concatenate([np.full(g, a), np.zeros(g)])])
    cells = np.meshgrid(np.arange(nx), np.arange(ny), indexing="ij")
    ci, cj = cells[0].reshape(-1), cells[1].reshape(-1)
    bars = np.column_stack([g + t(ci, cj), t(ci + 1, cj + 1)])
    hx = np.column_stack([t(I[I < nx], J[I < nx]), t(I[I < nx] + 1, J[I < nx])])
    hy = np.column_stack([t(I[J < ny], J[J < ny]), t(I[J < ny], J[J < ny] + 1)])
    net_t = np.vstack([hx, hy])
    net_b = net_t + g
    vert = np.column_stack([g + np.arange(g), np.arange(g)])
    perimeter = (I == 0) | (I == nx) | (J == 0) | (J == ny)
    fixed = np.concatenate([np.flatnonzero(perimeter), g + np.flatnonzero(perimeter)])
    q = np.concatenate([np.full(len(bars), -strut), np.full(2 * len(net_t), net),
                        np.full(g, vertical)])
    s = Structure(nodes, bars=bars, strings=np.vstack([net_t, net_b, vert]),
                  supports=np.isin(np.arange(2 * g), fixed)[None, :].repeat(3, axis=0))
    from ..formfind import force_density_method  # SciPy, loaded only when a grid is built

    return force_density_method(s, q).structure
