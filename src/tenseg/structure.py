r"""The tensegrity structure model of Chapter 2.

A :class:`Structure` holds the node matrix :math:`\mathbf N \in \mathbb R^{d\times n}`
(nodes are columns, Sec. 2.1, eq. 2.2), the bars and strings as 0-based
index pairs, and optional supports, external loads, names and per-member
properties.  Everything derived from it (connectivity matrices, member
vectors, lengths, class k) is computed once, on first use, and cached.

Sign convention (the book's ``m_k = n_i - n_j`` is written here as the
member *from* node i *to* node j)::

      node i  o------------------->o  node j
                 m_k = n_j - n_i
      row k of C:  -1 at column i, +1 at column j

so that ``M = N C^T`` (2.3), ``C = [C_B; C_S]``, ``B = N C_B^T`` and
``S = N C_S^T``.  Members are always ordered bars first, then strings; every
per-member array (force density, stiffness, rest length, mass) follows that
order.  Force densities are positive in tension: bars carry
``lambda = -sigma`` and strings ``gamma = sigma``.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np
import scipy.sparse as sp

from .errors import StructureError
from .materials import Material
from .validation import check_member_values

__all__ = ["Structure", "as_structure", "derived", "parse_supports"]

_AXES = "xyz"


def _frozen(a: np.ndarray) -> np.ndarray:
    a.flags.writeable = False
    return a


def derived(structure: Structure, key: str, factory: Any) -> Any:
    """A quantity computed once per geometry and shared by the structure's copies.

    ``factory()`` is called the first time ``key`` is asked for; the value is
    kept in a cache that every copy of ``structure`` with the same nodes,
    members and supports shares (copies that change only force densities,
    stiffnesses, rest lengths, masses, loads or names), so an analysis that
    needs the equilibrium matrix, the rigid-body basis or the rank
    factorisation computes each once.  Values must depend on nothing but
    the geometry and topology, and must not be modified by their users.
    """
    cache = structure._geometry_cache
    try:
        return cache[key]
    except KeyError:
        value = cache[key] = factory()
        return value


def as_structure(obj: Any) -> Structure:
    """Return ``obj`` if it is a :class:`Structure`; otherwise raise a clear error.

    Every public function that takes a structure calls this first.
    """
    if not isinstance(obj, Structure):
        raise StructureError(
            f"expected a tenseg Structure, got {type(obj).__name__}; build one with "
            "tenseg.Structure(nodes, bars=..., strings=...), tenseg.load(path) or a "
            "generator from tenseg.topologies"
        )
    return obj


def parse_supports(spec: Any, dim: int, n_nodes: int) -> np.ndarray:
    """Normalise a support specification to a boolean ``(dim, n)`` array.

    Parameters
    ----------
    spec : None, array_like of bool with shape (dim, n), mapping or sequence
        ``None`` (no supports); a boolean array whose ``[c, i]`` entry fixes
        coordinate ``c`` of node ``i``; a mapping ``{node: "xyz"}``; or a
        sequence of pairs ``(node, "xz")`` as in the file format.  Letters name
        the fixed coordinates (``x``, ``y`` and, in 3-D, ``z``).
    dim, n_nodes : int
        Dimension and number of nodes of the structure.

    Returns
    -------
    numpy.ndarray of bool, shape (dim, n)
    """
    fixed = np.zeros((dim, n_nodes), dtype=bool)
    if spec is None:
        return fixed
    if isinstance(spec, np.ndarray) and spec.dtype == bool:
        if spec.shape != (dim, n_nodes):
            raise StructureError(
                f"supports array has shape {spec.shape}; expected ({dim}, {n_nodes}), "
                "one row per coordinate and one column per node"
            )
        return spec.copy()
    items = spec.items() if isinstance(spec, Mapping) else spec
    allowed = _AXES[:dim]
    for k, item in enumerate(items):
        try:
            node, axes = item
        except (TypeError, ValueError):
            raise StructureError(
                f"support {k} is {item!r}; write it as a pair (node, 'xyz')"
            ) from None
        if not isinstance(node, int | np.integer) or isinstance(node, bool):
            raise StructureError(f"support {k}: node {node!r} is not an integer index")
        if not 0 <= int(node) < n_nodes:
            raise StructureError(
                f"support {k} names node {node}, but the structure has nodes 0..{n_nodes - 1}"
            )
        if not isinstance(axes, str) or not axes or set(axes) - set(allowed):
            raise StructureError(
                f"support {k} on node {node}: {axes!r} must be a non-empty string of the "
                f"letters {allowed!r}"
            )
        for ch in axes:
            fixed[allowed.index(ch), int(node)] = True
    return fixed


def _index_pairs(value: Any, what: str) -> np.ndarray:
    if value is None:
        return np.zeros((0, 2), dtype=np.intp)
    arr = np.asarray(value)
    if arr.size == 0:
        return np.zeros((0, 2), dtype=np.intp)
    if arr.ndim != 2 or arr.shape[1] != 2:
        raise StructureError(
            f"{what} must be a list of index pairs [i, j] (shape (m, 2)); got shape {arr.shape}"
        )
    if not np.issubdtype(arr.dtype, np.integer):
        if arr.dtype.kind == "f" and np.all(np.isfinite(arr)) and np.all(arr == np.round(arr)):
            arr = arr.astype(np.intp)
        else:
            bad = np.argwhere(~np.isfinite(arr.astype(float)) | (arr != np.round(arr)))
            k = int(bad[0, 0]) if bad.size else 0
            raise StructureError(f"{what[:-1]} {k} has a non-integer node index: {arr[k].tolist()}")
    return arr.astype(np.intp)


@dataclass(frozen=True, eq=False)
class Structure:
    r"""A tensegrity structure: nodes, bars, strings and their properties.

    Parameters
    ----------
    nodes : array_like, shape (d, n)
        Node matrix N, one node per column, ``d`` in {2, 3} (eq. 2.2).
    bars, strings : array_like of int, shape (m_b, 2) and (m_s, 2)
        Members as 0-based node index pairs ``[i, j]``; the member vector is
        ``n_j - n_i``.
    supports : optional
        Fixed coordinates, see :func:`parse_supports`.
    loads : array_like, shape (d, n), optional
        External nodal forces W (Sec. 2.6), newtons.
    force_density : array_like, shape (m,), optional
        Force density sigma of every member (bars first), N/m, positive in
        tension.
    stiffness : array_like or float, shape (m,), optional
        Axial stiffness kappa = V'' of every member (Sec. 2.3), N/m.
    rest_length : array_like, shape (m,), optional
        Rest length l0 of every member, m.
    mass : array_like, shape (m,), optional
        Mass of every member, kg.
    materials : sequence of Material or None, optional
        Material of every member.
    node_names, bar_names, string_names : sequence of str, optional
        Labels used in messages, files and plots.

    Notes
    -----
    The object is immutable; ``with_*`` methods return modified copies.
    Construction validates everything and raises :class:`StructureError`
    naming the offending node or member.

    Examples
    --------
    >>> import numpy as np
    >>> s = Structure(np.array([[1.0, 0, -1, 0], [0, 1, 0, -1]]),
    ...               bars=[[0, 2], [1, 3]], strings=[[0, 1], [1, 2], [2, 3], [3, 0]])
    >>> s.dim, s.n_nodes, s.n_bars, s.n_strings, s.class_k
    (2, 4, 2, 4, 1)
    """

    nodes: np.ndarray
    bars: np.ndarray = field(default_factory=lambda: np.zeros((0, 2), dtype=np.intp))
    strings: np.ndarray = field(default_factory=lambda: np.zeros((0, 2), dtype=np.intp))
    supports: Any = None
    loads: np.ndarray | None = None
    force_density: np.ndarray | None = None
    stiffness: np.ndarray | None = None
    rest_length: np.ndarray | None = None
    mass: np.ndarray | None = None
    materials: tuple[Material | None, ...] | None = None
    node_names: tuple[str, ...] | None = None
    bar_names: tuple[str, ...] | None = None
    string_names: tuple[str, ...] | None = None

    # ------------------------------------------------------------------ build
    def __post_init__(self) -> None:
        set_ = object.__setattr__
        set_(self, "_geometry_cache", {})
        try:
            # C order whatever the input's layout (a loaded file gives the transpose of a
            # row list): the same numbers then give bit-identical statics results.
            nodes = np.array(self.nodes, dtype=float, order="C")
        except (TypeError, ValueError) as exc:
            raise StructureError(f"nodes must be a numeric array of shape (d, n): {exc}") from None
        if nodes.ndim != 2 or nodes.shape[0] not in (2, 3):
            raise StructureError(
                f"nodes has shape {nodes.shape}; expected (d, n) with d = 2 or 3 "
                "(one node per column; transpose a list of points)"
            )
        d, n = nodes.shape
        if n < 1:
            raise StructureError("a structure needs at least one node")
        bad = np.argwhere(~np.isfinite(nodes))
        if bad.size:
            c, i = bad[0]
            raise StructureError(
                f"node {i}{self._node_label(int(i))} has a non-finite coordinate "
                f"{_AXES[c]} = {nodes[c, i]}"
            )
        set_(self, "nodes", _frozen(nodes))
        bars = _index_pairs(self.bars, "bars")
        strings = _index_pairs(self.strings, "strings")
        set_(self, "bars", _frozen(bars))
        set_(self, "strings", _frozen(strings))
        self._check_names()
        self._check_members()
        set_(self, "supports", _frozen(parse_supports(self.supports, d, n)))
        if self.loads is not None:
            loads = np.array(self.loads, dtype=float)
            if loads.shape != (d, n):
                raise StructureError(
                    f"loads has shape {loads.shape}; expected ({d}, {n}), one column per node"
                )
            bad = np.argwhere(~np.isfinite(loads))
            if bad.size:
                raise StructureError(f"load on node {bad[0, 1]} is not finite")
            set_(self, "loads", _frozen(loads))
        m = self.n_members
        fd = self._member_array(self.force_density, "force density")
        st = self._member_array(self.stiffness, "stiffness", positive=True)
        rl = self._member_array(self.rest_length, "rest length", positive=True)
        ms = self._member_array(self.mass, "mass")
        if ms is not None and np.any(ms < 0):
            k = int(np.flatnonzero(ms < 0)[0])
            raise StructureError(
                f"mass of {self.member_label(k)} is {ms[k]}; it cannot be negative")
        for name, arr in (("force_density", fd), ("stiffness", st), ("rest_length", rl),
                          ("mass", ms)):
            set_(self, name, None if arr is None else _frozen(arr))
        if self.materials is not None:
            mats = tuple(self.materials)
            if len(mats) != m:
                raise StructureError(f"materials has {len(mats)} entries; expected {m}")
            for k, mat in enumerate(mats):
                if mat is not None and not isinstance(mat, Material):
                    raise StructureError(f"material of {self.member_label(k)} is not a Material")
            set_(self, "materials", mats)

    def _member_array(self, value: Any, what: str, *, positive: bool = False
                      ) -> np.ndarray | None:
        if value is None:
            return None
        arr = check_member_values(value, self.n_members, what, self.member_label)
        if positive:
            bad = np.flatnonzero(arr <= 0)
            if bad.size:
                k = int(bad[0])
                raise StructureError(
                    f"{what} of {self.member_label(k)} is {arr[k]}; it must be positive")
        return arr

    def _node_label(self, i: int) -> str:
        names = self.node_names
        return f" ({names[i]!r})" if names is not None and i < len(names) else ""

    def _check_names(self) -> None:
        counts = {"node_names": self.nodes.shape[1], "bar_names": len(self.bars),
                  "string_names": len(self.strings)}
        for attr, count in counts.items():
            names = getattr(self, attr)
            if names is None:
                continue
            names = tuple(str(x) for x in names)
            if len(names) != count:
                raise StructureError(f"{attr} has {len(names)} entries; expected {count}")
            object.__setattr__(self, attr, names)

    def _check_members(self) -> None:
        n = self.nodes.shape[1]
        for kind, pairs in (("bar", self.bars), ("string", self.strings)):
            out = np.flatnonzero((pairs < 0).any(axis=1) | (pairs >= n).any(axis=1))
            if out.size:
                k = int(out[0])
                raise StructureError(
                    f"{kind} {k}{self._name(kind, k)} joins nodes {pairs[k].tolist()}, but the "
                    f"structure has nodes 0..{n - 1}"
                )
            loop = np.flatnonzero(pairs[:, 0] == pairs[:, 1])
            if loop.size:
                k = int(loop[0])
                raise StructureError(
                    f"{kind} {k}{self._name(kind, k)} joins node {pairs[k, 0]} to itself"
                )
        members = np.vstack([self.bars, self.strings])
        if len(members):
            key = np.sort(members, axis=1)
            uniq, inverse, counts = np.unique(key, axis=0, return_inverse=True,
                                              return_counts=True)
            if np.any(counts > 1):
                group = int(np.flatnonzero(counts > 1)[0])
                dup_key = uniq[group]
                where = np.flatnonzero(inverse.ravel() == group)
                a, b = (self.member_label(int(k)) for k in where[:2])
                raise StructureError(
                    f"{b} duplicates {a}: both join nodes {dup_key.tolist()}; remove one "
                    "(give it the combined stiffness if two members were meant)"
                )
            vec = self.nodes[:, members[:, 1]] - self.nodes[:, members[:, 0]]
            length = np.sqrt(np.einsum("ij,ij->j", vec, vec))
            # relative to the size of the structure, so that nanometre models work too
            scale = float(np.ptp(self.nodes, axis=1).max())
            zero = np.flatnonzero(length <= 1e-12 * scale)
            if zero.size:
                k = int(zero[0])
                raise StructureError(
                    f"{self.member_label(k)} has zero length: nodes {members[k].tolist()} "
                    "coincide (merge them or move one)"
                )

    def _name(self, kind: str, k: int) -> str:
        names = self.bar_names if kind == "bar" else self.string_names
        return f" ({names[k]!r})" if names is not None else ""

    # --------------------------------------------------------------- labels
    def member_label(self, k: int) -> str:
        """Human-readable name of member ``k`` (bars first): ``"bar 2"``, ``"string 5 ('s5')"``."""
        if k < self.n_bars:
            return f"bar {k}{self._name('bar', k)}"
        j = k - self.n_bars
        return f"string {j}{self._name('string', j)}"

    # ----------------------------------------------------------------- sizes
    @property
    def dim(self) -> int:
        """Spatial dimension d (2 or 3)."""
        return int(self.nodes.shape[0])

    @property
    def n_nodes(self) -> int:
        """Number of nodes n."""
        return int(self.nodes.shape[1])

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

    @property
    def n_rigid_modes(self) -> int:
        """Rigid-body modes of the free structure: 3 in the plane, 6 in space."""
        return 3 if self.dim == 2 else 6

    # ------------------------------------------------------------ topology
    @cached_property
    def members(self) -> np.ndarray:
        """All members as index pairs, shape (m, 2), bars first."""
        return _frozen(np.vstack([self.bars, self.strings]))

    @cached_property
    def is_bar(self) -> np.ndarray:
        """Boolean mask of length m, True for bars."""
        mask = np.zeros(self.n_members, dtype=bool)
        mask[: self.n_bars] = True
        return _frozen(mask)

    @staticmethod
    def _connectivity(pairs: np.ndarray, n: int) -> sp.csr_matrix:
        m = len(pairs)
        rows = np.repeat(np.arange(m), 2)
        data = np.tile([-1.0, 1.0], m)
        C = sp.csr_matrix((data, (rows, pairs.ravel())), shape=(m, n))
        return C

    @cached_property
    def C_b(self) -> sp.csr_matrix:
        """Bar connectivity matrix C_B, sparse (m_b, n), -1 at the start node, +1 at the end."""
        return self._connectivity(self.bars, self.n_nodes)

    @cached_property
    def C_s(self) -> sp.csr_matrix:
        """String connectivity matrix C_S, sparse (m_s, n)."""
        return self._connectivity(self.strings, self.n_nodes)

    @cached_property
    def C(self) -> sp.csr_matrix:
        """Connectivity matrix C = [C_B; C_S], sparse (m, n); ``C 1_n = 0``."""
        return self._connectivity(self.members, self.n_nodes)

    @cached_property
    def bars_per_node(self) -> np.ndarray:
        """Number of bars meeting at each node, shape (n,)."""
        return _frozen(np.bincount(self.bars.ravel(), minlength=self.n_nodes))

    @cached_property
    def class_k(self) -> int:
        """Class k: the largest number of bars meeting at a node (Sec. 1.4.1).

        1 when no two bars share a node; 0 for a structure without bars.
        """
        return int(self.bars_per_node.max()) if self.n_bars else 0

    @cached_property
    def free_dofs(self) -> np.ndarray:
        """Indices into ``vec(N)`` of the coordinates not fixed by supports."""
        return _frozen(np.flatnonzero(~self.supports.T.ravel()))

    # ------------------------------------------------------------ geometry
    @cached_property
    def M(self) -> np.ndarray:
        """Member vectors M = N C^T = [B S], shape (d, m) (eq. 2.3)."""
        m = self.members
        return _frozen(self.nodes[:, m[:, 1]] - self.nodes[:, m[:, 0]])

    @property
    def B(self) -> np.ndarray:
        """Bar vectors B = N C_B^T, shape (d, m_b)."""
        return self.M[:, : self.n_bars]

    @property
    def S(self) -> np.ndarray:
        """String vectors S = N C_S^T, shape (d, m_s)."""
        return self.M[:, self.n_bars :]

    @cached_property
    def lengths(self) -> np.ndarray:
        """Member lengths ||m_k||, shape (m,), bars first."""
        M = self.M
        return _frozen(np.sqrt(np.einsum("ij,ij->j", M, M)))

    @property
    def bar_lengths(self) -> np.ndarray:
        """Bar lengths, shape (m_b,)."""
        return self.lengths[: self.n_bars]

    @property
    def string_lengths(self) -> np.ndarray:
        """String lengths, shape (m_s,)."""
        return self.lengths[self.n_bars :]

    @cached_property
    def directions(self) -> np.ndarray:
        """Unit member vectors m_k / ||m_k||, shape (d, m)."""
        return _frozen(self.M / self.lengths)

    # ----------------------------------------------------- member views
    def _split(self, arr: np.ndarray | None) -> tuple[np.ndarray | None, np.ndarray | None]:
        if arr is None:
            return None, None
        return arr[: self.n_bars], arr[self.n_bars :]

    @property
    def lambda_(self) -> np.ndarray | None:
        """Bar force densities lambda = -sigma_bars (positive in compression)."""
        b, _ = self._split(self.force_density)
        return None if b is None else -b

    @property
    def gamma(self) -> np.ndarray | None:
        """String force densities gamma = sigma_strings (positive in tension)."""
        return self._split(self.force_density)[1]

    @property
    def bar_stiffness(self) -> np.ndarray | None:
        """Axial stiffness of the bars, N/m."""
        return self._split(self.stiffness)[0]

    @property
    def string_stiffness(self) -> np.ndarray | None:
        """Axial stiffness of the strings, N/m."""
        return self._split(self.stiffness)[1]

    @property
    def member_forces(self) -> np.ndarray | None:
        """Axial member forces sigma_k ||m_k||, N, positive in tension."""
        if self.force_density is None:
            return None
        return self.force_density * self.lengths

    # ------------------------------------------------------------ copies
    def replace(self, **changes: Any) -> Structure:
        """Return a copy with the given fields replaced (validated again)."""
        unknown = set(changes) - {f.name for f in dataclasses.fields(self)}
        if unknown:
            raise StructureError(f"Structure has no field(s) {sorted(unknown)}")
        return dataclasses.replace(self, **changes)

    def with_nodes(self, nodes: Any) -> Structure:
        """Copy with a new node matrix of the same shape."""
        nodes = np.asarray(nodes, dtype=float)
        if nodes.shape != self.nodes.shape:
            raise StructureError(
                f"new nodes have shape {nodes.shape}; expected {self.nodes.shape}"
            )
        return self.replace(nodes=nodes)

    def with_force_density(self, force_density: Any) -> Structure:
        """Copy with force densities sigma (bars first, tension positive)."""
        return self.replace(force_density=force_density)

    def with_stiffness(self, stiffness: Any = None, *, bars: Any = None,
                       strings: Any = None) -> Structure:
        """Copy with axial stiffnesses: one array for all members, or per group.

        ``with_stiffness(bars=5.0, strings=2.0)`` sets every bar to 5 N/m and
        every string to 2 N/m.
        """
        if stiffness is not None:
            if bars is not None or strings is not None:
                raise StructureError("give either stiffness or bars=/strings=, not both")
            return self.replace(stiffness=stiffness)
        if bars is None or strings is None:
            raise StructureError("with_stiffness needs both bars= and strings= (N/m)")
        kb = np.broadcast_to(np.asarray(bars, dtype=float), (self.n_bars,))
        ks = np.broadcast_to(np.asarray(strings, dtype=float), (self.n_strings,))
        return self.replace(stiffness=np.concatenate([kb, ks]))

    def with_rest_length(self, rest_length: Any) -> Structure:
        """Copy with member rest lengths l0 (bars first)."""
        return self.replace(rest_length=rest_length)

    def with_supports(self, supports: Any) -> Structure:
        """Copy with new supports (see :func:`parse_supports`)."""
        return self.replace(supports=supports)

    def with_loads(self, loads: Any) -> Structure:
        """Copy with external nodal loads W, shape (d, n) (or ``None``)."""
        return self.replace(loads=loads)

    def with_names(self, *, nodes: Sequence[str] | None = None,
                   bars: Sequence[str] | None = None,
                   strings: Sequence[str] | None = None) -> Structure:
        """Copy with node, bar and/or string names."""
        return self.replace(
            node_names=self.node_names if nodes is None else tuple(nodes),
            bar_names=self.bar_names if bars is None else tuple(bars),
            string_names=self.string_names if strings is None else tuple(strings),
        )

    def dual(self) -> Structure:
        r"""The dual structure (Sec. 2.4.2): bars become strings and strings bars.

        Equilibrium is kept with reversed force densities,
        :math:`\mathbf N \mathbf C^T (-\boldsymbol\Sigma)\mathbf C = \mathbf 0`,
        so the stored force densities change sign.  Per-member data follow
        their members into the new order (the old strings first).  Loads are
        reversed with the force densities.
        """
        mb = self.n_bars

        def swap(a: Any) -> Any:
            if a is None:
                return None
            return np.concatenate([a[mb:], a[:mb]]) if isinstance(a, np.ndarray) else (
                tuple(a[mb:]) + tuple(a[:mb]))

        return Structure(
            nodes=self.nodes,
            bars=self.strings,
            strings=self.bars,
            supports=self.supports,
            loads=None if self.loads is None else -self.loads,
            force_density=None if self.force_density is None else -swap(self.force_density),
            stiffness=swap(self.stiffness),
            rest_length=swap(self.rest_length),
            mass=swap(self.mass),
            materials=swap(self.materials),
            node_names=self.node_names,
            bar_names=self.string_names,
            string_names=self.bar_names,
        )

    def affine(self, T: Any = None, t: Any = None) -> Structure:
        r"""Apply the affine node map N -> T N + t 1^T of Sec. 2.4.1.

        A nonsingular T keeps equilibrium and the force densities
        Sigma (member forces change with the lengths).  Loads, which are not
        preserved by a general affine map, are dropped unless T is orthogonal,
        in which case they are rotated with the structure.

        Parameters
        ----------
        T : array_like, shape (d, d), optional
            Nonsingular matrix; identity when omitted.
        t : array_like, shape (d,), optional
            Translation; zero when omitted.
        """
        d = self.dim
        Tm = np.eye(d) if T is None else np.asarray(T, dtype=float)
        if Tm.shape != (d, d):
            raise StructureError(f"T has shape {Tm.shape}; expected ({d}, {d})")
        if not np.all(np.isfinite(Tm)):
            raise StructureError("T has non-finite entries")
        cond = np.linalg.cond(Tm)
        if not np.isfinite(cond) or cond > 1e12:
            raise StructureError(
                f"T is singular (condition number {cond:.3g}); an affine map must be "
                "nonsingular to keep the structure"
            )
        tv = np.zeros(d) if t is None else np.asarray(t, dtype=float).reshape(-1)
        if tv.shape != (d,) or not np.all(np.isfinite(tv)):
            raise StructureError(f"t must be a finite vector of length {d}")
        loads = None
        if self.loads is not None and np.allclose(Tm.T @ Tm, np.eye(d), atol=1e-12):
            loads = Tm @ self.loads
        return self.replace(nodes=Tm @ self.nodes + tv[:, None], loads=loads)

    # ------------------------------------------------------------- misc
    def __repr__(self) -> str:
        extra = []
        if self.supports.any():
            extra.append(f"{int(self.supports.sum())} fixed coordinates")
        if self.force_density is not None:
            extra.append("force densities")
        if self.stiffness is not None:
            extra.append("stiffness")
        tail = (", " + ", ".join(extra)) if extra else ""
        return (f"Structure(dim={self.dim}, nodes={self.n_nodes}, bars={self.n_bars}, "
                f"strings={self.n_strings}, class_k={self.class_k}{tail})")

    @classmethod
    def from_points(cls, points: Iterable[Sequence[float]], **kwargs: Any) -> Structure:
        """Build from a list of points (one node per row) instead of the node matrix."""
        return cls(np.asarray(list(points), dtype=float).T, **kwargs)
