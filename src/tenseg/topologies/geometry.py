r"""Editing tools: join coincident nodes, find nodes on strings, split strings.

All tools return new :class:`~tenseg.Structure` objects (structures are
immutable) and work on whole arrays: :func:`merge_coincident_nodes` clusters
nodes with a k-d tree; :func:`split_string_at_node` splits any number of
strings at once.

The transforms that move or combine whole structures (:func:`translate`,
:func:`rotate`, :func:`rotation_matrix`, :func:`mirror`, :func:`merge`) live
in :mod:`tenseg.transforms`; they are re-exported here so that older imports
keep working.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from ..errors import StructureError
from ..structure import Structure
from ..transforms import merge as merge
from ..transforms import mirror as mirror
from ..transforms import rotate as rotate
from ..transforms import rotation_matrix as rotation_matrix
from ..transforms import take_fields
from ..transforms import translate as translate

__all__ = [
    "find_nodes_on_strings",
    "merge",
    "merge_coincident_nodes",
    "mirror",
    "rotate",
    "rotation_matrix",
    "split_string_at_node",
    "translate",
]


#: Fields that merge_coincident_nodes combines itself (the others keep a first value).
_COMBINED = ("supports", "loads", "force_density", "stiffness", "rest_length", "mass")
#: Fields that split_string_at_node scales with the length of each piece.
_SCALED = ("force_density", "stiffness", "rest_length", "mass")


def _check(s: Any, what: str = "structure") -> Structure:
    if not isinstance(s, Structure):
        raise StructureError(f"{what} must be a tenseg Structure; got {type(s).__name__}")
    return s


def _size(s: Structure) -> float:
    return max(float(np.ptp(s.nodes, axis=1).max()), 1.0)


def merge_coincident_nodes(s: Structure, tol: float | None = None) -> Structure:
    r"""Join nodes closer than ``tol`` and combine the members that become duplicates.

    Nodes within ``tol`` of each other (transitively) form one node, placed at
    the position of the cluster's lowest-index node; node order follows the
    first node of each cluster.  Supports are combined (a coordinate fixed in
    any merged node stays fixed) and loads are added.

    Members that end up joining the same two nodes (in either direction) act
    in parallel and become one member: force densities add (so do member
    forces at the common length), stiffnesses add, masses add, and the rest
    length is the stiffness-weighted mean
    :math:`l^0 = \sum_k\kappa_k l^0_k / \sum_k\kappa_k`, the one for which
    :math:`\kappa(1 - l^0/L) = \sum_k \kappa_k(1 - l^0_k/L)` (2.6).  The first
    member's name and material are kept.  A bar and a string joining the same
    two nodes cannot be combined and raise :class:`StructureError`, as does a
    member whose two ends merge.

    Parameters
    ----------
    s : Structure
    tol : float, optional
        Distance (m) below which nodes coincide; default ``1e-9`` times the
        structure's size (or 1e-9 m for structures smaller than 1 m).

    Notes
    -----
    Vectorised: a k-d tree finds the close pairs, connected components form
    the clusters, and :func:`numpy.unique` finds duplicate members.
    """
    _check(s)
    if tol is None:
        tol = 1e-9 * _size(s)
    if not (np.isfinite(tol) and tol >= 0):
        raise StructureError(f"tol must be a non-negative distance; got {tol}")
    new, keep = _node_clusters(s.nodes, tol)
    supports, loads = _merged_node_fields(s, new, len(keep))
    members = new[s.members]
    gid, reps = _parallel_groups(s, members, tol)
    new_members = members[reps]
    mb = int(s.is_bar[reps].sum())
    force_density, stiffness, rest_length, mass = _combined_member_fields(s, gid, reps)

    def pick(names: tuple[str, ...] | None, offset: int, sel: np.ndarray) -> Any:
        return None if names is None else tuple(names[i - offset] for i in sel)

    # any other field (materials, node names, ...) keeps the first member's / node's value
    carried = take_fields(s, members=reps, nodes=keep, node_map=new, skip=_COMBINED)
    return Structure(
        s.nodes[:, keep], bars=new_members[:mb], strings=new_members[mb:], supports=supports,
        loads=loads, force_density=force_density, stiffness=stiffness, rest_length=rest_length,
        mass=mass, bar_names=pick(s.bar_names, 0, reps[:mb]),
        string_names=pick(s.string_names, s.n_bars, reps[mb:]), **carried)


def _node_clusters(nodes: np.ndarray, tol: float) -> tuple[np.ndarray, np.ndarray]:
    """(new index of every node, old index of every new node): the nodes within ``tol``
    of each other (transitively) are one, numbered in the order of their first node."""
    n = nodes.shape[1]
    import scipy.sparse as sp  # lazily: `import tenseg.topologies` stays fast
    from scipy.sparse.csgraph import connected_components
    from scipy.spatial import cKDTree

    pairs = cKDTree(nodes.T).query_pairs(tol, output_type="ndarray")
    graph = sp.coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(n, n))
    _, label = connected_components(graph, directed=False)
    # renumber clusters by their first node so that node order is kept
    first = np.full(label.max() + 1, n)
    np.minimum.at(first, label, np.arange(n))
    rank = np.empty_like(first)
    rank[np.argsort(first)] = np.arange(len(first))
    return rank[label], np.sort(first)


def _merged_node_fields(s: Structure, new: np.ndarray, n_new: int
                        ) -> tuple[np.ndarray, np.ndarray | None]:
    """(supports, loads) of the merged nodes: a coordinate fixed in any merged node stays
    fixed; loads add."""
    supports = np.zeros((s.dim, n_new), dtype=bool)
    for c in range(s.dim):
        supports[c] = np.bincount(new, weights=s.supports[c], minlength=n_new) > 0
    loads = None
    if s.loads is not None:
        loads = np.vstack([np.bincount(new, weights=s.loads[c], minlength=n_new)
                           for c in range(s.dim)])
    return supports, loads


def _parallel_groups(s: Structure, members: np.ndarray, tol: float
                     ) -> tuple[np.ndarray, np.ndarray]:
    """(group of every member, first member of every group): the members that join the
    same two merged nodes, groups in the order of their first member (bars first).

    Refuses a member whose ends merge, and a bar and a string on the same two nodes.
    """
    loop = np.flatnonzero(members[:, 0] == members[:, 1])
    if loop.size:
        k = int(loop[0])
        raise StructureError(
            f"{s.member_label(k)} would join node {members[k, 0]} to itself: its ends "
            f"{s.members[k].tolist()} are closer than tol = {tol:g}"
        )
    key = np.column_stack([np.sort(members, axis=1), ~s.is_bar])
    _, first_m, group = np.unique(key, axis=0, return_index=True, return_inverse=True)
    group = group.reshape(-1)
    pair_id = np.unique(key[:, :2], axis=0, return_inverse=True)[1].reshape(-1)
    n_bars_on = np.bincount(pair_id, weights=s.is_bar)
    mixed = (n_bars_on > 0) & (n_bars_on < np.bincount(pair_id))
    if mixed.any():
        k = int(np.flatnonzero(mixed[pair_id])[0])
        raise StructureError(
            f"{s.member_label(k)} and a member of the other kind both join nodes "
            f"{members[k].tolist()} after merging; a bar and a string cannot be combined"
        )
    # groups in order of their first member (bars come first, so bar groups stay first)
    g_rank = np.empty(len(first_m), dtype=np.intp)
    g_rank[np.argsort(first_m)] = np.arange(len(first_m))
    return g_rank[group], np.sort(first_m)


def _combined_member_fields(s: Structure, gid: np.ndarray, reps: np.ndarray
                            ) -> tuple[np.ndarray | None, ...]:
    r"""(force density, stiffness, rest length, mass) of the groups of parallel members:
    force densities, stiffnesses and masses add; the rest length is the stiffness-weighted
    mean (see :func:`merge_coincident_nodes`)."""
    n_groups = len(reps)

    def total(arr: np.ndarray) -> np.ndarray:
        return np.bincount(gid, weights=arr, minlength=n_groups)

    def add(arr: np.ndarray | None) -> np.ndarray | None:
        return None if arr is None else total(arr)

    rest = None
    if s.rest_length is not None:
        if s.stiffness is None:
            rest = s.rest_length[reps]
        else:
            rest = total(s.stiffness * s.rest_length) / total(s.stiffness)
    return add(s.force_density), add(s.stiffness), rest, add(s.mass)

def _segment_param(s: Structure, strings: np.ndarray, nodes: np.ndarray
                   ) -> tuple[np.ndarray, np.ndarray]:
    """Parameter t of the projection of each node on its string, and its distance."""
    ij = s.strings[strings]
    a = s.nodes[:, ij[:, 0]]
    v = s.nodes[:, ij[:, 1]] - a
    w = s.nodes[:, nodes] - a
    t = np.einsum("ij,ij->j", w, v) / np.einsum("ij,ij->j", v, v)
    dist = np.linalg.norm(w - t * v, axis=0)
    return t, dist


def find_nodes_on_strings(s: Structure, *, tol: float | None = None
                          ) -> tuple[np.ndarray, np.ndarray]:
    """All (string, node) pairs where a node lies inside a string's segment.

    A node counts when it is not an end of the string, its distance from the
    segment is at most ``tol`` and its projection falls strictly between the
    ends.  Used to connect plate units (Sec. 3.8), whose nodes lie on the
    strings of their neighbours.

    Parameters
    ----------
    s : Structure
    tol : float, optional
        Distance tolerance (m); default ``1e-9`` times the structure's size.

    Returns
    -------
    strings, nodes : numpy.ndarray of int
        Matching string indices (0-based among the strings) and node indices,
        sorted by string.
    """
    _check(s)
    if tol is None:
        tol = 1e-9 * _size(s)
    if s.n_strings == 0:
        return np.zeros(0, dtype=np.intp), np.zeros(0, dtype=np.intp)
    ij = s.strings
    mid = 0.5 * (s.nodes[:, ij[:, 0]] + s.nodes[:, ij[:, 1]])
    radius = 0.5 * s.string_lengths + tol
    from scipy.spatial import cKDTree

    hits = cKDTree(s.nodes.T).query_ball_point(mid.T, radius)
    counts = np.fromiter((len(h) for h in hits), dtype=np.intp, count=len(hits))
    cand_s = np.repeat(np.arange(s.n_strings), counts)
    cand_n = np.fromiter((i for h in hits for i in h), dtype=np.intp, count=int(counts.sum()))
    not_end = (cand_n != ij[cand_s, 0]) & (cand_n != ij[cand_s, 1])
    cand_s, cand_n = cand_s[not_end], cand_n[not_end]
    t, dist = _segment_param(s, cand_s, cand_n)
    L = s.string_lengths[cand_s]
    inside = (dist <= tol) & (t * L > tol) & ((1 - t) * L > tol)
    cand_s, cand_n = cand_s[inside], cand_n[inside]
    order = np.lexsort((cand_n, cand_s))
    return cand_s[order], cand_n[order]


def split_string_at_node(s: Structure, string: Any, node: Any, *,
                         tol: float | None = None) -> Structure:
    r"""Split strings at nodes lying on them (a plate unit's node on a neighbour's string).

    String k from node i to node j, with node c on its segment, becomes the
    two strings i -> c and c -> j.  The first piece keeps index k; the other
    pieces are appended after the existing strings, in the order given.
    ``string`` and ``node`` may be equal-length sequences to split many
    strings at once; a string listed with several nodes is split into a
    chain ordered along it.

    Each piece keeps the string's *tension* :math:`t = \sigma L`, so its force
    density is :math:`\sigma_k = \sigma L / L_k` (pieces of a straight string
    keep force, not force density: with force density kept, the node would
    not be in equilibrium).  The pieces keep the material's axial rigidity:
    rest length and mass are split in proportion to length,
    :math:`l^0_k = l^0 L_k / L`, :math:`m_k = m L_k / L`, and stiffness,
    :math:`\kappa = EA/l^0`, becomes :math:`\kappa_k = \kappa L / L_k`; then
    (2.6) gives back :math:`\sigma_k = \sigma L / L_k`.  Node positions are
    not changed.  Piece names are ``name/1``, ``name/2``, ....

    Parameters
    ----------
    s : Structure
    string, node : int or sequence of int
        String index (0-based among the strings) and the node on it.
    tol : float, optional
        Largest distance (m) of the node from the segment; default ``1e-9``
        times the string's length.

    Raises
    ------
    StructureError
        When an index is out of range, the node is an end of the string, or
        the node does not lie on the string's segment within ``tol``.
    """
    _check(s)
    k, c = _split_indices(s, string, node)
    if k.size == 0:
        return s
    t = _positions_on_strings(s, k, c, tol)
    # chain the split points of each string in order along it
    order = np.lexsort((t, k))
    pieces = _string_pieces(s, k[order], c[order], t[order])
    mb = s.n_bars
    replaced, extra = pieces.replaced, ~pieces.replaced
    strings = s.strings.copy()
    strings[pieces.source[replaced]] = pieces.ends[replaced]
    new_strings = np.vstack([strings, pieces.ends[extra]])
    src_member = np.concatenate([np.arange(s.n_members), mb + pieces.source[extra]])
    frac = np.ones(s.n_members)
    frac[mb + pieces.source[replaced]] = pieces.fraction[replaced]
    frac = np.concatenate([frac, pieces.fraction[extra]])

    def scaled(arr: np.ndarray | None, power: int) -> np.ndarray | None:
        return None if arr is None else arr[src_member] * frac ** power

    # any other per-member field (materials, ...) is copied to every piece
    carried = take_fields(s, members=src_member, skip=_SCALED)
    return Structure(
        s.nodes,
        bars=s.bars,
        strings=new_strings,
        force_density=scaled(s.force_density, -1),
        stiffness=scaled(s.stiffness, -1),
        rest_length=scaled(s.rest_length, 1),
        mass=scaled(s.mass, 1),
        bar_names=s.bar_names,
        string_names=_piece_names(s.string_names, pieces),
        **carried,
    )


def _split_indices(s: Structure, string: Any, node: Any) -> tuple[np.ndarray, np.ndarray]:
    """The string and node indices of :func:`split_string_at_node` as two equal-length
    integer arrays, each index in range and no node an end of its string."""
    k = np.atleast_1d(np.asarray(string))
    c = np.atleast_1d(np.asarray(node))
    if k.ndim != 1 or k.shape != c.shape:
        raise StructureError("string and node must be two integers or two sequences of equal "
                             f"length; got shapes {k.shape} and {c.shape}")
    if k.size == 0:
        return k, c
    for arr, what in ((k, "string"), (c, "node")):
        if not np.issubdtype(arr.dtype, np.integer):
            raise StructureError(f"{what} indices must be integers; got {arr.tolist()}")
    bad = np.flatnonzero((k < 0) | (k >= s.n_strings))
    if bad.size:
        raise StructureError(f"string {int(k[bad[0]])} does not exist; the structure has "
                             f"strings 0..{s.n_strings - 1}")
    bad = np.flatnonzero((c < 0) | (c >= s.n_nodes))
    if bad.size:
        raise StructureError(f"node {int(c[bad[0]])} does not exist; the structure has "
                             f"nodes 0..{s.n_nodes - 1}")
    ij = s.strings[k]
    end = np.flatnonzero((c == ij[:, 0]) | (c == ij[:, 1]))
    if end.size:
        e = int(end[0])
        raise StructureError(f"node {int(c[e])} is an end of string {int(k[e])}; it cannot "
                             "split it")
    return k, c


def _positions_on_strings(s: Structure, k: np.ndarray, c: np.ndarray,
                          tol: float | None) -> np.ndarray:
    """The position t in (0, 1) of node c[e] along string k[e], else a StructureError: the
    node must lie on the segment within ``tol`` (default 1e-9 of the string's length)."""
    t, dist = _segment_param(s, k, c)
    L = s.string_lengths[k]
    tl = 1e-9 * L if tol is None else np.full(k.shape, float(tol))
    off = np.flatnonzero((dist > tl) | (t * L <= tl) | ((1 - t) * L <= tl))
    if off.size:
        e = int(off[0])
        raise StructureError(
            f"node {int(c[e])} does not lie on string {int(k[e])} (nodes "
            f"{s.strings[k[e]].tolist()}): distance {dist[e]:.3g} m from the line, position "
            f"{t[e]:.3g} along it (must be strictly between 0 and 1 within tol = {tl[e]:.3g} m)"
        )
    return t


class _Pieces(NamedTuple):
    """The pieces of the split strings: the first piece of each string replaces it, the
    others are appended."""

    ends: np.ndarray      # (pieces, 2) node indices
    source: np.ndarray    # the string (0-based among the strings) each piece comes from
    fraction: np.ndarray  # its length over the string's length
    replaced: np.ndarray  # True for the first piece of a string (it keeps the index)
    number: np.ndarray    # 1, 2, ... along the string


def _string_pieces(s: Structure, k: np.ndarray, c: np.ndarray, t: np.ndarray) -> _Pieces:
    """The pieces when string k[e] is split at node c[e], position t[e]: (k, t) sorted,
    so that the split points of a string follow each other along it."""
    first = np.ones(k.size, dtype=bool)
    first[1:] = k[1:] != k[:-1]
    last = np.ones(k.size, dtype=bool)
    last[:-1] = k[:-1] != k[1:]
    start = np.where(first, s.strings[k, 0], np.roll(c, 1))
    t_start = np.where(first, 0.0, np.roll(t, 1))
    # pieces: (start -> c) for every entry, plus (c -> j) after the last entry of a string
    ends = np.vstack([np.column_stack([start, c]),
                      np.column_stack([c[last], s.strings[k[last], 1]])])
    n_last = int(last.sum())
    replaced = np.concatenate([first, np.zeros(n_last, dtype=bool)])
    # number the pieces of each string 1, 2, ... along it
    seq = np.arange(k.size) - np.flatnonzero(first)[np.cumsum(first) - 1]
    return _Pieces(ends=ends, source=np.concatenate([k, k[last]]),
                   fraction=np.concatenate([t - t_start, 1.0 - t[last]]), replaced=replaced,
                   number=np.concatenate([seq + 1, seq[last] + 2]).astype(np.intp))


def _piece_names(names: tuple[str, ...] | None, pieces: _Pieces) -> tuple[str, ...] | None:
    """String names with the pieces named ``name/1``, ``name/2``, ... (appended pieces
    after the existing strings)."""
    if names is None:
        return None
    replaced, extra = pieces.replaced, ~pieces.replaced
    nm = list(names)
    for idx, no in zip(pieces.source[replaced], pieces.number[replaced], strict=True):
        nm[idx] = f"{names[idx]}/{no}"
    nm += [f"{names[idx]}/{no}"
           for idx, no in zip(pieces.source[extra], pieces.number[extra], strict=True)]
    return tuple(nm)
