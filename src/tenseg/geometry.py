r"""Warnings about geometry a user most likely got wrong.

:func:`geometry_warnings` looks for four mistakes that the statics would
otherwise report only as puzzling counts:

- *coincident nodes*: two or more nodes closer than :data:`COINCIDENT_RTOL`
  times the size of the structure (the diagonal of its bounding box), which
  were meant to be one node (merge them with
  :func:`tenseg.topologies.merge_coincident_nodes`);
- *isolated nodes*: nodes that no member touches.  Each free coordinate of
  one is a mechanism of the equilibrium matrix (Sec. 2.4: m - r counts them),
  but not an internal mechanism of the structure; the analysis counts them
  apart;
- *disconnected parts*: groups of nodes joined by members to each other but
  not to the rest, neither by members nor through supports (the ground joins
  every supported node).  Every part but one adds its own rigid motions to
  the internal mechanisms;
- *bars that intersect*: in three dimensions, two bars that share no node
  yet pass within :data:`BAR_CLEARANCE_RTOL` times the size of the structure
  of each other (``tenseg analyze prism --p 2``: the two bars of the planar
  unit cross).  In the plane, bars drawn across each other are the book's
  convention (the cross of Fig. 2.1 lies in parallel planes) and are not
  flagged.

Every test is vectorised: coincident nodes and candidate bar pairs come from a
k-d tree (:class:`scipy.spatial.cKDTree`), the parts from
:func:`scipy.sparse.csgraph.connected_components`, and the distances of all
candidate bar pairs from one vectorised closest-point computation.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from .results import Result
from .structure import Structure, as_structure

__all__ = ["BAR_CLEARANCE_RTOL", "COINCIDENT_RTOL", "MAX_BAR_PAIRS", "GeometryWarning",
           "geometry_warnings", "isolated_nodes", "segment_distances"]

#: Nodes closer than this times the structure size count as coincident.  Far above the
#: rounding of coordinates (1e-16 relative), far below any member of a real design.
COINCIDENT_RTOL = 1e-9

#: Bars (sharing no node) closer than this times the structure size count as intersecting.
BAR_CLEARANCE_RTOL = 1e-6

#: At most this many nodes or members are named in one message.
_SHOWN = 6


@dataclass(frozen=True, eq=False)
class GeometryWarning(Result):
    """One geometry problem, from :func:`geometry_warnings`.

    Attributes
    ----------
    kind : str
        ``"coincident nodes"``, ``"isolated nodes"``, ``"disconnected parts"``,
        ``"intersecting bars"`` or ``"crossings not checked"`` (more than
        :data:`MAX_BAR_PAIRS` pairs of bars within reach of each other).
    message : str
        One sentence naming the nodes or members and the fix.
    nodes : tuple of int
        The nodes concerned (0-based).
    members : tuple of int
        The members concerned (0-based, bars first).
    structure : Structure or None
        The structure the warning is about (not exported): ``.plot()`` draws it
        faintly with these nodes and members marked.
    """

    kind: str
    message: str
    nodes: tuple[int, ...] = ()
    members: tuple[int, ...] = ()
    structure: Structure | None = field(default=None, repr=False)

    def _export(self) -> dict[str, Any]:
        return {"kind": self.kind, "message": self.message, "nodes": self.nodes,
                "members": self.members}

    def __str__(self) -> str:
        return self.message


def _size(structure: Structure) -> float:
    N = structure.nodes
    if N.shape[1] == 0:
        return 0.0
    return float(np.linalg.norm(N.max(axis=1) - N.min(axis=1)))


def _names(labels: list[str]) -> str:
    shown = ", ".join(labels[:_SHOWN])
    return shown + (f" and {len(labels) - _SHOWN} more" if len(labels) > _SHOWN else "")


def _node_names(structure: Structure, nodes: Any) -> str:
    label = structure.topology.node_label
    nodes = np.asarray(nodes, dtype=np.intp).ravel()
    # label only those shown: a group can hold every node of a structure
    shown = ", ".join(label(int(i)) for i in nodes[:_SHOWN])
    return shown + (f" and {nodes.size - _SHOWN} more" if nodes.size > _SHOWN else "")


def isolated_nodes(structure: Structure) -> np.ndarray:
    """Indices of the nodes that no member touches."""
    as_structure(structure)
    touched = np.zeros(structure.n_nodes, dtype=bool)
    touched[structure.members.ravel()] = True
    return np.flatnonzero(~touched)


def segment_distances(P0: np.ndarray, P1: np.ndarray, Q0: np.ndarray, Q1: np.ndarray
                      ) -> np.ndarray:
    r"""Shortest distances between segments :math:`[P_0, P_1]` and :math:`[Q_0, Q_1]`.

    Vectorised over the columns (one segment pair per column, shape (d, k)):
    the closest points :math:`P_0 + s\,\mathbf u` and :math:`Q_0 + t\,\mathbf v`
    minimise :math:`\|\mathbf w_0 + s\mathbf u - t\mathbf v\|` over
    :math:`s, t \in [0, 1]`; the unconstrained minimiser is clamped to the
    square and re-projected (the standard two-step clamp, exact for segments
    of positive length).

    Returns
    -------
    numpy.ndarray, shape (k,)
    """
    u, v, w0 = P1 - P0, Q1 - Q0, P0 - Q0
    a = np.einsum("ij,ij->j", u, u)
    b = np.einsum("ij,ij->j", u, v)
    c = np.einsum("ij,ij->j", v, v)
    d = np.einsum("ij,ij->j", u, w0)
    e = np.einsum("ij,ij->j", v, w0)
    den = a * c - b * b
    tiny = 1e-14 * np.maximum(a * c, np.finfo(float).tiny)
    parallel = den <= tiny
    safe = np.where(parallel, 1.0, den)
    s = np.where(parallel, 0.0, np.clip((b * e - c * d) / safe, 0.0, 1.0))
    t = np.clip((b * s + e) / np.where(c > 0, c, 1.0), 0.0, 1.0)
    s = np.clip((b * t - d) / np.where(a > 0, a, 1.0), 0.0, 1.0)
    diff = w0 + s * u - t * v
    return np.sqrt(np.einsum("ij,ij->j", diff, diff))


# Up to this many points the close pairs come from all pairwise distances (NumPy); beyond,
# from a k-d tree (scipy.spatial.cKDTree, whose import alone takes ~0.1 s).
_DENSE_PAIRS_MAX = 256


def _close_pairs(points: np.ndarray, radius: float) -> np.ndarray:
    """Index pairs ``(i, j)``, ``i < j``, of the columns of ``points`` (d, k) within ``radius``.

    The pairs of :meth:`scipy.spatial.cKDTree.query_pairs` (distance <= radius),
    sorted; from the pairwise distances for at most :data:`_DENSE_PAIRS_MAX` points.
    """
    k = points.shape[1]
    if k <= _DENSE_PAIRS_MAX:
        diff = points[:, :, None] - points[:, None, :]
        close = np.sqrt(np.einsum("dij,dij->ij", diff, diff)) <= radius
        i, j = np.nonzero(np.triu(close, 1))
        return np.column_stack([i, j]).astype(np.intp)
    from scipy.spatial import cKDTree

    pairs = cKDTree(points.T).query_pairs(radius, output_type="ndarray")
    order = np.lexsort((pairs[:, 1], pairs[:, 0])) if pairs.size else np.zeros(0, np.intp)
    return np.asarray(pairs[order], dtype=np.intp).reshape(-1, 2)


#: The most candidate pairs of bars checked for crossings (each pair costs some 200 bytes
#: while checked): beyond, the check is skipped with a warning saying so.
MAX_BAR_PAIRS = 2_000_000


def _count_close_pairs(points: np.ndarray, radius: float) -> int:
    """The number of pairs ``i < j`` within ``radius``, without forming them.

    A dual-tree count (:meth:`scipy.spatial.cKDTree.count_neighbors`) takes
    whole boxes within reach at once: 10^5 points at one place (5e9 pairs)
    take a millisecond.
    """
    k = points.shape[1]
    if k <= _DENSE_PAIRS_MAX:
        return k * (k - 1) // 2  # at most 32,640: formed directly
    from scipy.spatial import cKDTree

    tree = cKDTree(points.T)
    return (int(tree.count_neighbors(tree, radius)) - k) // 2


# Each node is linked to at most this many of its nearest neighbours within the radius when
# the coincident nodes are grouped: O(n) links, where all pairs of m nodes at one place are
# m^2/2 (10^5 such nodes took 17 GB).
_NEAR_LINKS = 8


def _near_links(points: np.ndarray, radius: float) -> np.ndarray:
    """Pairs linking each point to its (at most :data:`_NEAR_LINKS`) nearest within ``radius``.

    Their connected components are those of all pairs within the radius wherever a
    point has at most that many such neighbours; a denser cluster still comes out as
    one group or a few (every point of it is linked), at O(n) memory.
    """
    from scipy.spatial import cKDTree

    # exact duplicates first, each linked to the first of its kind (a k-d tree over many
    # equal points degenerates: 10^5 nodes at one place took 37 s)
    uniq, first, inverse = np.unique(points.T, axis=0, return_index=True, return_inverse=True)
    inverse = inverse.ravel()
    rep = first[inverse]  # the first node at each node's exact position
    dup = np.flatnonzero(rep != np.arange(points.shape[1]))
    links = [np.column_stack([rep[dup], dup])]
    u = uniq.shape[0]
    if u > 1:
        k = min(_NEAR_LINKS + 1, u)
        dist, idx = cKDTree(uniq).query(uniq, k=k, distance_upper_bound=radius)
        rows = np.repeat(np.arange(u), k).reshape(u, k)
        keep = np.isfinite(dist) & (idx != rows) & (idx < u)
        links.append(np.column_stack([first[rows[keep]], first[idx[keep]]]))
    pairs = np.concatenate(links).astype(np.intp)
    return np.column_stack([pairs.min(axis=1), pairs.max(axis=1)])


def _coincident(structure: Structure, size: float) -> list[GeometryWarning]:
    n = structure.n_nodes
    if n < 2:
        return []
    radius = COINCIDENT_RTOL * max(size, np.finfo(float).tiny)
    if n <= _DENSE_PAIRS_MAX:
        pairs = _close_pairs(structure.nodes, radius)
    else:
        pairs = _near_links(structure.nodes, radius)
    if pairs.size == 0:
        return []
    import scipy.sparse as sp  # here: importing the module needs no SciPy
    from scipy.sparse.csgraph import connected_components

    graph = sp.coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    _, labels = connected_components(graph, directed=False)
    involved = np.unique(pairs.ravel())
    groups = [involved[labels[involved] == g] for g in np.unique(labels[involved])]
    out = []
    for group in groups:
        out.append(GeometryWarning(
            "coincident nodes",
            f"{_node_names(structure, group)} are at the same place (closer than "
            f"{COINCIDENT_RTOL:g} of the structure size): merge them into one node "
            "(tenseg.topologies.merge_coincident_nodes) or move them apart",
            nodes=tuple(int(i) for i in group)))
    return out


def _isolated(structure: Structure) -> list[GeometryWarning]:
    lonely = isolated_nodes(structure)
    if lonely.size == 0:
        return []
    dofs = int(np.count_nonzero(~structure.supports[:, lonely])) if not structure.rollers \
        else structure.dim * lonely.size
    return [GeometryWarning(
        "isolated nodes",
        f"{lonely.size} node(s) belong to no member: {_node_names(structure, lonely)}; their "
        f"{dofs} free coordinate(s) are mechanisms of no member, counted apart from the "
        "internal mechanisms; connect them or remove them",
        nodes=tuple(int(i) for i in lonely))]


def _parts(structure: Structure) -> list[GeometryWarning]:
    import scipy.sparse as sp
    from scipy.sparse.csgraph import connected_components

    n = structure.n_nodes
    mem = structure.members
    lonely = isolated_nodes(structure)
    # the ground is node n: every node with a fixed coordinate hangs on it
    grounded = np.flatnonzero(structure.supports.any(axis=0))
    rows = np.concatenate([mem[:, 0], grounded])
    cols = np.concatenate([mem[:, 1], np.full(grounded.size, n)])
    graph = sp.coo_matrix((np.ones(rows.size), (rows, cols)), shape=(n + 1, n + 1))
    _, labels = connected_components(graph, directed=False)
    keep = np.ones(n, dtype=bool)
    keep[lonely] = False
    node_labels = labels[:n][keep]
    parts = np.unique(node_labels)
    if parts.size <= 1:
        return []
    nodes = np.flatnonzero(keep)
    sizes = np.array([np.count_nonzero(node_labels == p) for p in parts])
    order = np.argsort(-sizes, kind="stable")
    listing = "; ".join(
        f"part {k + 1}: {sizes[i]} node(s) "
        f"({_node_names(structure, nodes[node_labels == parts[i]])})"
        for k, i in enumerate(order[:3]))
    more = f"; and {parts.size - 3} more parts" if parts.size > 3 else ""
    return [GeometryWarning(
        "disconnected parts",
        f"the structure falls into {parts.size} parts joined neither by members nor through "
        f"supports ({listing}{more}); each extra part moves rigidly on its own (those motions "
        "count as internal mechanisms): join the parts with members or analyse them apart",
        nodes=tuple(int(i) for i in nodes[node_labels != parts[order[0]]]))]


def _intersecting_bars(structure: Structure, size: float) -> list[GeometryWarning]:
    nb = structure.n_bars
    if structure.dim != 3 or nb < 2:
        return []
    N = structure.nodes
    bars = structure.members[:nb]
    P0, P1 = N[:, bars[:, 0]], N[:, bars[:, 1]]
    mid = 0.5 * (P0 + P1)
    half = 0.5 * np.linalg.norm(P1 - P0, axis=0)
    clearance = BAR_CLEARANCE_RTOL * size
    # two bars can come within the clearance only if their midpoints are within the sum
    # of their half lengths plus it: the tree finds those candidates without forming all pairs
    reach = 2 * float(half.max()) + clearance
    candidates = _count_close_pairs(mid, reach)
    if candidates > MAX_BAR_PAIRS:
        # all the pairs would not fit (10^5 bars about one point: 5e9 pairs, 17 GB)
        return [GeometryWarning(
            "crossings not checked",
            f"{candidates:,} pairs of bars lie within reach of each other, more than the "
            f"{MAX_BAR_PAIRS:,} tenseg checks for crossings; the check was skipped (many bars "
            "about one place: see the coincident-node warning, or check the geometry)")]
    pairs = _close_pairs(mid, reach)
    if pairs.size == 0:
        return []
    i, j = pairs[:, 0], pairs[:, 1]
    shared = ((bars[i, 0] == bars[j, 0]) | (bars[i, 0] == bars[j, 1])
              | (bars[i, 1] == bars[j, 0]) | (bars[i, 1] == bars[j, 1]))
    i, j = i[~shared], j[~shared]
    if i.size == 0:
        return []
    dist = segment_distances(P0[:, i], P1[:, i], P0[:, j], P1[:, j])
    close = np.flatnonzero(dist <= clearance)
    if close.size == 0:
        return []
    label = structure.member_label
    shown = [f"{label(int(i[k]))} and {label(int(j[k]))} ({dist[k]:.3g} m apart)"
             for k in close[:_SHOWN]]
    more = f" and {close.size - _SHOWN} more pairs" if close.size > _SHOWN else ""
    members = np.unique(np.concatenate([i[close], j[close]]))
    return [GeometryWarning(
        "intersecting bars",
        f"{close.size} pair(s) of bars pass through each other (closer than "
        f"{BAR_CLEARANCE_RTOL:g} of the structure size): {', '.join(shown)}{more}; bars cannot "
        "cross: change the geometry (e.g. the twist or the radii)",
        members=tuple(int(k) for k in members))]


def geometry_warnings(structure: Structure) -> tuple[GeometryWarning, ...]:
    """Geometry a user most likely got wrong (see the module notes).

    Parameters
    ----------
    structure : Structure

    Returns
    -------
    tuple of GeometryWarning
        Empty when nothing looks wrong; otherwise coincident nodes, isolated
        nodes, disconnected parts and intersecting bars, in that order.

    Examples
    --------
    >>> from tenseg.topologies import regular_prism
    >>> [w.kind for w in geometry_warnings(regular_prism(2))]
    ['intersecting bars']
    >>> geometry_warnings(regular_prism(3))
    ()
    """
    as_structure(structure)
    size = _size(structure)
    found = (_coincident(structure, size) + _isolated(structure) + _parts(structure)
             + _intersecting_bars(structure, size))
    return tuple(replace(w, structure=structure) for w in found)
