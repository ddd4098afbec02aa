r"""The validated topology of a structure: members, supports, names and what follows from them.

A :class:`Topology` holds everything about a structure that does not depend
on where its nodes are: the bars and strings as 0-based index pairs (bars
first), the supports (axis mask and :class:`~tenseg.supports.Roller` s), and
the names.  It is checked once, when it is built, and it caches what is
derived from it: the sparse connectivity matrices
:math:`\mathbf C_B, \mathbf C_S, \mathbf C`, the class-k partition (bars per
node), the free-coordinate maps (:attr:`free_dofs`, :attr:`free_basis`,
:meth:`restrict`, :meth:`expand`) and the sparsity patterns of the stiffness
matrix.  Every copy of a :class:`~tenseg.structure.Structure` that keeps its
members and supports (moved nodes, new force densities, stiffnesses, loads)
shares the same topology object, so none of this is recomputed.

Sign convention::

      node i  o------------------->o  node j
                 m_k = n_j - n_i
      row k of C:  -1 at column i, +1 at column j
"""

from __future__ import annotations

from functools import cached_property
from typing import TYPE_CHECKING, Any

import numpy as np

from .errors import StructureError
from .supports import Roller, split_supports

if TYPE_CHECKING:
    import scipy.sparse as sp

__all__ = ["Topology", "index_pairs"]


def _frozen(a: np.ndarray) -> np.ndarray:
    a.flags.writeable = False
    return a


def index_pairs(value: Any, what: str) -> np.ndarray:
    """Members given as index pairs, as an ``(m, 2)`` integer array.

    ``what`` is ``"bars"`` or ``"strings"``; messages name the member.
    Floats with integral values are accepted.
    """
    if value is None:
        return np.zeros((0, 2), dtype=np.intp)
    try:
        arr = np.asarray(value)
    except (TypeError, ValueError):
        raise StructureError(f"{what} must be a list of index pairs [i, j]",
                             path=(what,)) from None
    if arr.size == 0:
        return np.zeros((0, 2), dtype=np.intp)
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise StructureError(
            f"{what} must be a list of index pairs [i, j] (shape (m, 2)); got shape {arr.shape}",
            path=(what,))
    if not np.issubdtype(arr.dtype, np.integer):
        try:
            f = arr.astype(float)
        except (TypeError, ValueError):
            raise StructureError(f"{what} must hold integer node indices", path=(what,)) from None
        bad = np.flatnonzero(~(np.isfinite(f) & (f == np.round(f))).all(axis=1))
        if bad.size:
            k = int(bad[0])
            raise StructureError(f"{what[:-1]} {k} has a non-integer node index: "
                                 f"{arr[k].tolist()}", path=(what, k))
        arr = f
    return arr.astype(np.intp)


_KEEP: Any = object()  # with_names: leave these names as they are


def _names(names: Any, count: int, attr: str) -> tuple[str, ...] | None:
    if names is None:
        return None
    out = tuple(str(x) for x in names)
    if len(out) != count:
        raise StructureError(f"{attr} has {len(out)} entries; expected {count}", path=(attr,))
    return out


class Topology:
    """Members, supports and names of a structure, validated once (see the module notes).

    Build one with :meth:`build`; structures create theirs.  Instances are
    immutable; :meth:`with_supports` and :meth:`with_names` return copies
    that share the member arrays and connectivity.
    """

    dim: int
    n_nodes: int
    bars: np.ndarray
    strings: np.ndarray
    supports: np.ndarray
    rollers: tuple[Roller, ...]
    node_names: tuple[str, ...] | None
    bar_names: tuple[str, ...] | None
    string_names: tuple[str, ...] | None

    def __init__(self, dim: int, n_nodes: int, bars: np.ndarray, strings: np.ndarray,
                 supports: np.ndarray, rollers: tuple[Roller, ...],
                 node_names: tuple[str, ...] | None, bar_names: tuple[str, ...] | None,
                 string_names: tuple[str, ...] | None) -> None:
        # Private: the arguments are already checked (use build()).
        self.dim, self.n_nodes = dim, n_nodes
        self.bars, self.strings = bars, strings
        self.supports, self.rollers = supports, rollers
        self.node_names, self.bar_names, self.string_names = node_names, bar_names, string_names
        #: stiffness sparsity patterns, keyed by the assembly variant (see statics.stiffness)
        self.patterns: dict[Any, Any] = {}
        #: a topology with the same members whose connectivity this one shares
        self._source: Topology | None = None

    def __setattr__(self, name: str, value: Any) -> None:
        if name in self.__dict__ and name not in ("patterns", "_source"):
            raise AttributeError(f"Topology is immutable: cannot set {name!r}")
        object.__setattr__(self, name, value)

    # ------------------------------------------------------------------ build
    @classmethod
    def build(cls, dim: int, n_nodes: int, bars: Any = None, strings: Any = None,
              supports: Any = None, rollers: Any = (), node_names: Any = None,
              bar_names: Any = None, string_names: Any = None) -> Topology:
        """Check and build a topology.

        Raises
        ------
        StructureError
            Naming the first offending member (index out of range, a node
            joined to itself, a duplicate), support or name list.
        """
        b = _frozen(index_pairs(bars, "bars"))
        s = _frozen(index_pairs(strings, "strings"))
        names = (_names(node_names, n_nodes, "node_names"), _names(bar_names, len(b), "bar_names"),
                 _names(string_names, len(s), "string_names"))
        topo = cls(dim, n_nodes, b, s, np.zeros((dim, n_nodes), dtype=bool), (), *names)
        topo._check_members()
        return topo._with_supports(supports, rollers)

    def _check_members(self) -> None:
        n = self.n_nodes
        for kind, pairs in (("bar", self.bars), ("string", self.strings)):
            out = np.flatnonzero((pairs < 0).any(axis=1) | (pairs >= n).any(axis=1))
            if out.size:
                k = int(out[0])
                raise StructureError(
                    f"{kind} {k}{self._name(kind, k)} joins nodes {pairs[k].tolist()}, but the "
                    f"structure has nodes 0..{n - 1}", path=(kind + "s", k))
            loop = np.flatnonzero(pairs[:, 0] == pairs[:, 1])
            if loop.size:
                k = int(loop[0])
                raise StructureError(
                    f"{kind} {k}{self._name(kind, k)} joins node {pairs[k, 0]} to itself",
                    path=(kind + "s", k))
        members = self.members
        if len(members) < 2:
            return
        # One int64 key per unordered pair; a stable sort puts duplicates side by side.
        lo, hi = members.min(axis=1).astype(np.int64), members.max(axis=1).astype(np.int64)
        key = lo * n + hi
        order = np.argsort(key, kind="stable")
        same = np.flatnonzero(key[order[1:]] == key[order[:-1]])
        if same.size:
            a, b = sorted((int(order[same[0]]), int(order[same[0] + 1])))
            kind = "bars" if b < self.n_bars else "strings"
            raise StructureError(
                f"{self.member_label(b)} duplicates {self.member_label(a)}: both join nodes "
                f"{[int(lo[a]), int(hi[a])]}; remove one (give it the combined stiffness if two "
                "members were meant)",
                path=(kind, b if b < self.n_bars else b - self.n_bars))

    def _with_supports(self, supports: Any, rollers: Any = ()) -> Topology:
        mask, parsed = split_supports(supports, self.dim, self.n_nodes)
        extra = tuple(rollers or ())
        for r in extra:
            if not isinstance(r, Roller):
                raise StructureError(f"rollers must be Roller objects; got {r!r}",
                                     path=("supports",))
        if extra:
            _, merged = split_supports(list(parsed) + list(extra), self.dim, self.n_nodes)
            parsed = merged
        topo = Topology(self.dim, self.n_nodes, self.bars, self.strings, _frozen(mask), parsed,
                        self.node_names, self.bar_names, self.string_names)
        topo._source = self._source or self
        return topo

    def with_supports(self, supports: Any, rollers: Any = ()) -> Topology:
        """A copy with new supports; members, connectivity and class are shared."""
        return self._with_supports(supports, rollers)

    def with_names(self, *, nodes: Any = _KEEP, bars: Any = _KEEP, strings: Any = _KEEP
                   ) -> Topology:
        """A copy with new names; an argument left out keeps those names, ``None`` drops them.

        Members and supports are unchanged, so the connectivity, the free maps and
        the stiffness patterns are shared.
        """
        topo = Topology(
            self.dim, self.n_nodes, self.bars, self.strings, self.supports, self.rollers,
            self.node_names if nodes is _KEEP else _names(nodes, self.n_nodes, "node_names"),
            self.bar_names if bars is _KEEP else _names(bars, self.n_bars, "bar_names"),
            self.string_names if strings is _KEEP else _names(strings, self.n_strings,
                                                               "string_names"))
        topo._source = self._source or self
        for name in ("_axis_free", "free_basis", "_roller_frames", "n_free", "n_fixed",
                     "free_dofs", "supported_nodes"):
            if name in self.__dict__:
                object.__setattr__(topo, name, self.__dict__[name])
        object.__setattr__(topo, "patterns", self.patterns)
        return topo

    # ----------------------------------------------------------------- labels
    def _name(self, kind: str, k: int) -> str:
        names = self.bar_names if kind == "bar" else self.string_names
        return f" ({names[k]!r})" if names is not None else ""

    def node_label(self, i: int) -> str:
        """``"node 3"`` or ``"node 3 ('top')"``."""
        names = self.node_names
        return f"node {i}" + (f" ({names[i]!r})" if names is not None else "")

    def member_label(self, k: int) -> str:
        """Human-readable name of member ``k`` (bars first): ``"bar 2"``, ``"string 5 ('s5')"``."""
        if k < self.n_bars:
            return f"bar {k}{self._name('bar', k)}"
        j = k - self.n_bars
        return f"string {j}{self._name('string', j)}"

    def member_path(self, k: int) -> tuple[str, int]:
        """Document path of member k: ``("bars", k)`` or ``("strings", k - m_b)``."""
        return ("bars", k) if k < self.n_bars else ("strings", k - self.n_bars)

    # ------------------------------------------------------------------ sizes
    @property
    def n_bars(self) -> int:
        """Number of bars m_b."""
        return int(self.bars.shape[0])

    @property
    def n_strings(self) -> int:
        """Number of strings m_s."""
        return int(self.strings.shape[0])

    @property
    def n_members(self) -> int:
        """Number of members m = m_b + m_s."""
        return self.n_bars + self.n_strings

    # ------------------------------------------------------------ connectivity
    @cached_property
    def members(self) -> np.ndarray:
        """All members as index pairs, shape (m, 2), bars first."""
        if self._source is not None:
            return self._source.members
        return _frozen(np.vstack([self.bars, self.strings]))

    @cached_property
    def is_bar(self) -> np.ndarray:
        """Boolean mask of length m, True for bars."""
        if self._source is not None:
            return self._source.is_bar
        mask = np.zeros(self.n_members, dtype=bool)
        mask[: self.n_bars] = True
        return _frozen(mask)

    def _connectivity(self, pairs: np.ndarray) -> sp.csr_matrix:
        import scipy.sparse as sp  # here: building a structure needs no SciPy

        m = len(pairs)
        rows = np.repeat(np.arange(m), 2)
        data = np.tile([-1.0, 1.0], m)
        return sp.csr_matrix((data, (rows, pairs.ravel())), shape=(m, self.n_nodes))

    @cached_property
    def C_b(self) -> sp.csr_matrix:
        """Bar connectivity C_B, sparse (m_b, n)."""
        if self._source is not None:
            return self._source.C_b
        return self._connectivity(self.bars)

    @cached_property
    def C_s(self) -> sp.csr_matrix:
        """String connectivity C_S, sparse (m_s, n)."""
        if self._source is not None:
            return self._source.C_s
        return self._connectivity(self.strings)

    @cached_property
    def C(self) -> sp.csr_matrix:
        """Connectivity C = [C_B; C_S], sparse (m, n)."""
        if self._source is not None:
            return self._source.C
        return self._connectivity(self.members)

    @cached_property
    def bars_per_node(self) -> np.ndarray:
        """Number of bars meeting at each node, shape (n,)."""
        if self._source is not None:
            return self._source.bars_per_node
        return _frozen(np.bincount(self.bars.ravel(), minlength=self.n_nodes))

    @cached_property
    def class_k(self) -> int:
        """Class k: the largest number of bars meeting at a node (Sec. 1.4.1)."""
        if self._source is not None:
            return self._source.class_k
        return int(self.bars_per_node.max()) if self.n_bars else 0

    # ------------------------------------------------------ free coordinates
    @property
    def has_rollers(self) -> bool:
        """True when some node is constrained along an oblique direction."""
        return bool(self.rollers)

    @cached_property
    def _axis_free(self) -> np.ndarray:
        mask = self.supports.copy()
        for r in self.rollers:
            mask[:, r.node] = True
        return np.flatnonzero(~mask.T.ravel())

    @cached_property
    def free_dofs(self) -> np.ndarray:
        """Indices into ``vec(N)`` (node-major) of the coordinates not fixed by supports.

        Defined for axis supports only: with rollers the free coordinates are
        oblique (use :meth:`restrict`, :meth:`expand` and :attr:`free_basis`).
        """
        if self.rollers:
            raise StructureError(
                "the structure has oblique supports (rollers): its free coordinates are not a "
                "subset of the node coordinates; use restrict(), expand() or free_basis")
        return _frozen(self._axis_free)

    @cached_property
    def n_free(self) -> int:
        """Number of free coordinates n_f."""
        nf = len(self._axis_free)
        return nf + sum(self.dim - r.fixed.shape[0] for r in self.rollers)

    @cached_property
    def n_fixed(self) -> int:
        """Number of fixed directions d n - n_f."""
        return self.dim * self.n_nodes - self.n_free

    @cached_property
    def _roller_frames(self) -> list[tuple[int, np.ndarray, np.ndarray]]:
        """(node, F_i, G_i): orthonormal fixed and free directions of each roller node."""
        d = self.dim
        out = []
        for r in self.rollers:
            F = r.fixed
            axes = np.flatnonzero(self.supports[:, r.node])
            if axes.size:
                F = np.vstack([F, np.eye(d)[axes]])
            _, sv, Vt = np.linalg.svd(F)
            k = int(np.count_nonzero(sv > 1e-12 * sv[0]))
            out.append((r.node, Vt[:k].T.copy(), Vt[k:].T.copy()))
        return out

    @cached_property
    def free_basis(self) -> sp.csr_matrix:
        r"""The free basis :math:`\mathbf T`, sparse ``(d n, n_f)`` with orthonormal columns.

        Column order: node-major; for a node with axis supports its free axes
        in order x, y, z; for a roller node the directions of its plane or line.
        """
        import scipy.sparse as sp

        d, n = self.dim, self.n_nodes
        axis = self._axis_free
        rows = [axis]
        keys = [axis]
        vals = [np.ones(axis.size)]
        for node, _, G in self._roller_frames:
            g = G.shape[1]
            rows.append(np.repeat(d * node + np.arange(d), g))
            keys.append(np.tile(d * node + np.arange(g), d))
            vals.append(G.ravel())
        key = np.concatenate(keys)
        uniq, col = np.unique(key, return_inverse=True)
        T = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows), col.ravel())),
                          shape=(d * n, uniq.size))
        return T

    def restrict(self, V: np.ndarray) -> np.ndarray:
        r"""Nodal vectors (d, n) to the free coordinates, :math:`\mathbf T^T \mathbf v`."""
        flat = np.asarray(V).T.reshape(-1)
        if not self.rollers:
            return flat[self._axis_free]
        return np.asarray(self.free_basis.T @ flat)

    def expand(self, z: np.ndarray) -> np.ndarray:
        r"""Free coordinates to nodal vectors (d, n), :math:`\mathbf T\mathbf z` (0 where fixed)."""
        z = np.asarray(z)
        if not self.rollers:
            full = np.zeros(self.dim * self.n_nodes, dtype=np.result_type(z, float))
            full[self._axis_free] = z
        else:
            full = np.asarray(self.free_basis @ z)
        return full.reshape(self.n_nodes, self.dim).T

    def fixed_part(self, V: np.ndarray) -> np.ndarray:
        """The component of nodal vectors (d, n) along the fixed directions (reactions)."""
        V = np.asarray(V, dtype=float)
        return V - self.expand(self.restrict(V))

    @cached_property
    def supported_nodes(self) -> np.ndarray:
        """Mask over nodes: True where any direction is fixed."""
        mask = np.array(self.supports.any(axis=0), dtype=bool)
        for r in self.rollers:
            mask[r.node] = True
        return _frozen(mask)

    def restrict_rows(self, A: sp.spmatrix) -> sp.csr_matrix:
        """Rows of a full ``(d n, .)`` sparse matrix on the free coordinates, T^T A."""
        import scipy.sparse as sp

        if not self.rollers:
            if self.supports.any():
                return sp.csr_matrix(A)[self._axis_free]
            return sp.csr_matrix(A)
        return sp.csr_matrix(self.free_basis.T @ A)

    def restrict_matrix(self, K: sp.spmatrix) -> sp.csr_matrix:
        """A full ``(d n, d n)`` matrix on the free coordinates, T^T K T."""
        import scipy.sparse as sp

        if not self.rollers:
            if self.supports.any():
                f = self._axis_free
                return sp.csr_matrix(K)[f][:, f]
            return sp.csr_matrix(K)
        T = self.free_basis
        return sp.csr_matrix(T.T @ K @ T)
