r"""The *classify* stage of the rod model: what each node and bar of a class-1 structure is.

Chapter 5 models class-1 structures (no two bars at a node, Sec. 1.4.1):
every bar is a rigid rod and its two nodes are the rod's ends (5.6), (5.9).
A bar fixed at both ends cannot move: its nodes are fixed (columns of
:math:`\mathbf Y` in (5.17)) and it is no rod.  A node on no rod is fixed (in
:math:`\mathbf Y`) when fixed in every direction; otherwise, beyond the book,
it is a point mass :math:`\mathbf p` of half the mass of every string that
meets it (a column of :math:`\mathbf P` in :math:`\mathbf Q = [\mathbf R\
\mathbf B\ \mathbf P]`); without mass it is an error if unsupported and held
fixed if partly supported.  See :mod:`tenseg.dynamics.model` for the whole
model.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import scipy.sparse as sp

from ..errors import StructureError
from ..members import lumped_node_masses
from ..structure import Structure
from .forces import DEFAULT_STRING_RADIUS, MemberData

__all__ = ["NodeRoles", "check_class_1", "classify", "held_still"]


class NodeRoles(NamedTuple):
    """The rods, point masses and fixed nodes of a structure.

    Attributes
    ----------
    rod_bars : numpy.ndarray of int, shape (k,)
        The bar of every rod (all bars but those held still).
    bars : numpy.ndarray of int, shape (k, 2)
        The (start, end) nodes of every rod.
    points : numpy.ndarray of int, shape (p,)
        The nodes that are point masses, in the order of the columns of P.
    point_masses : numpy.ndarray, shape (p,)
        Their masses (kg): half the mass of each string that meets them.
    fixed_nodes : numpy.ndarray of int
        The nodes on no rod that are no point mass (the columns of Y).
    defaulted : numpy.ndarray of bool, shape (strings,)
        The strings at point masses whose mass came from the defaults.
    """

    rod_bars: np.ndarray
    bars: np.ndarray
    points: np.ndarray
    point_masses: np.ndarray
    fixed_nodes: np.ndarray
    defaulted: np.ndarray


def _class_k_message(s: Structure, per_node: np.ndarray) -> str:
    """Why the rod model refuses a class-k structure (k > 1), naming where the bars meet.

    The class-1 snelson-tower is suggested only for what it replaces: a 3-D
    class-2 tower of stacked prisms, whose bars join end to end in chains of
    equal length (no bar loops).
    """
    i = int(np.argmax(per_node))
    k = int(per_node[i])
    text = (f"the structure is class {k}: {k} bars meet at {s.topology.node_label(i)}, but the "
            "rod model of Chapter 5 takes class-1 structures only (no two bars at a node)")
    if s.dim == 3 and k == 2:
        from scipy.sparse.csgraph import connected_components

        used = np.unique(s.bars)
        index = np.full(s.n_nodes, -1, dtype=np.intp)
        index[used] = np.arange(used.size)
        pairs = index[s.bars]
        graph = sp.coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])),
                              shape=(used.size, used.size))
        count, labels = connected_components(graph, directed=False)
        sizes = np.bincount(labels)
        if s.n_bars == used.size - count and np.all(sizes == sizes[0]):  # equal chains
            text += ("; for a tower of stacked prisms, simulate the class-1 snelson-tower "
                     "instead (tenseg simulate snelson-tower)")
    return text


def check_class_1(s: Structure) -> None:
    """Refuse a class-k structure, k > 1 (Chapter 5 models class 1, Sec. 5.2)."""
    per_node = s.bars_per_node
    if s.class_k > 1:
        raise StructureError(_class_k_message(s, per_node))


def held_still(s: Structure, fixed: dict[int, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """(nodes fixed in every direction (n,), bars with both nodes so fixed (bars,))."""
    d, n = s.dim, s.n_nodes
    full = np.array([i in fixed and fixed[i].shape[0] == d for i in range(n)], dtype=bool)
    return full, full[s.bars[:, 0]] & full[s.bars[:, 1]]


def _refuse_massless(s: Structure, i: int, count: int, unknown: np.ndarray,
                     known: np.ndarray, node_mass: np.ndarray) -> StructureError:
    """The error of a free node on no rod without mass (``count`` such nodes)."""
    if unknown[i]:
        j = s.n_bars + int(np.flatnonzero(~known & (s.strings == i).any(axis=1))[0])
        return StructureError(
            f"mass of {s.member_label(j)} is unknown, and {s.topology.node_label(i)} is on no "
            "rod and has no support, so it is a point mass of half the mass of its strings: "
            "give masses (with_mass), or build the model with defaults='steel' or 'unit'")
    return StructureError(
        f"{s.topology.node_label(i)} is on no rod and has no support, and it carries no "
        f"mass (point mass m_p = {node_mass[i]:g} kg: half the mass of each string that "
        "meets it, and these are massless): give it a support (it is then fixed), give its "
        f"strings a mass (with_mass), or put it on a bar ({count} such nodes)")


def _point_mass_note(s: Structure, pts: np.ndarray, mp: np.ndarray, given: np.ndarray,
                     defaults: str) -> tuple[str, np.ndarray]:
    """The note on the point masses, and the strings at them whose mass is a default."""
    nb = s.n_bars
    at = np.isin(s.strings, pts).any(axis=1)
    own = at & np.isfinite(given[nb:])
    what = ("" if own.all() or not at.any() else
            f"; {int((at & ~own).sum())} of their strings had no mass: " +
            ("steel wires of radius "
             f"{DEFAULT_STRING_RADIUS * 1e3:g} mm, rho A l" if defaults == "steel"
             else "1 kg each"))
    note = (f"{pts.size} nodes on no rod are point masses (e.g. "
            f"{s.topology.node_label(int(pts[0]))}, {mp[0]:.6g} kg): half the mass "
            f"of each string that meets them, {float(mp.sum()):.6g} kg in all{what}")
    return note, at & ~own


def classify(s: Structure, fixed: dict[int, np.ndarray], full: np.ndarray, still: np.ndarray,
             data: MemberData, given_mass: np.ndarray, defaults: str,
             notes: list[str]) -> NodeRoles:
    r"""Sort the nodes into rod ends, point masses and fixed nodes (Secs. 5.2, 5.4).

    ``full`` and ``still`` are :func:`held_still`; ``data.point_share`` is what each
    string gives a point mass, ``given_mass`` the structure's member masses (the
    elastic law's, ``nan`` where unknown).  The notes gain what was held and lumped.

    Raises
    ------
    StructureError
        An unsupported node on no rod without mass; nothing that moves.
    """
    n, nb = s.n_nodes, s.n_bars
    if still.any():
        notes.append(f"{int(still.sum())} bars fixed at both ends (e.g. "
                     f"{s.member_label(int(np.flatnonzero(still)[0]))}) are held still: their "
                     "nodes are fixed (in Y) and they are no rods")
    rod_bars = np.flatnonzero(~still)
    bars = s.bars[rod_bars]
    k = int(rod_bars.size)
    rod_of = np.full(n, -1, dtype=np.intp)
    rod_of[bars[:, 0]] = np.arange(k)
    rod_of[bars[:, 1]] = np.arange(k)
    # nodes on no rod: fixed (Y), or point masses of half the mass of their strings
    share = data.point_share
    known = np.isfinite(share)
    node_mass = lumped_node_masses(s, np.r_[np.zeros(nb), np.where(known, share, 0.0)])
    unknown = np.zeros(n, dtype=bool)
    unknown[s.strings[~known].ravel()] = True
    supported = np.zeros(n, dtype=bool)
    supported[list(fixed)] = True
    off = (rod_of < 0) & ~full                     # on no rod, not fixed in every direction
    massive = (node_mass > 0) & ~unknown
    loose = np.flatnonzero(off & ~supported & ~massive)
    if loose.size:
        raise _refuse_massless(s, int(loose[0]), loose.size, unknown, known, node_mass)
    held = np.flatnonzero(off & ~massive)
    if held.size:
        notes.append(f"{held.size} nodes on no rod are only partly supported and carry no mass "
                     f"(e.g. {s.topology.node_label(int(held[0]))}): they are held fixed")
    pts = np.flatnonzero(off & massive)
    mp = node_mass[pts].copy()
    defaulted = np.zeros(s.n_strings, dtype=bool)
    if pts.size:
        note, defaulted = _point_mass_note(s, pts, mp, given_mass, defaults)
        notes.append(note)
    if k == 0 and pts.size == 0:
        raise StructureError(
            "the structure has no bars (or only bars fixed at both ends) and no point masses: "
            "nothing moves; the rod model needs a bar that is free to move (each bar is a rigid "
            "rod, Chapter 5) or an unsupported node with a mass")
    fixed_nodes = np.flatnonzero((rod_of < 0) & ~np.isin(np.arange(n), pts))
    return NodeRoles(rod_bars, bars, pts, mp, fixed_nodes, defaulted)
