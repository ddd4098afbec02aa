r"""The tensegrity structure model of Chapter 2.

A :class:`Structure` holds the node matrix :math:`\mathbf N \in \mathbb R^{d\times n}`
(nodes are columns, Sec. 2.1, eq. 2.2), the bars and strings as 0-based
index pairs, and optional supports, external loads, names and per-member
data (force density, stiffness, rest length, mass, material, cross-section).

Internally it is three layers, each validated once and shared by copies:

* a :class:`~tenseg.topology.Topology` (members, supports, names, and what
  follows from them: connectivity, free-coordinate maps, class k, stiffness
  patterns), shared by every copy that keeps the members and supports;
* the geometry (nodes, member vectors and lengths) and a cache of derived
  geometric quantities (:func:`derived`: the equilibrium matrix, rigid-body
  basis, rank factorisation), shared by copies that keep the nodes;
* the member data and loads, tied by one elastic law
  (:mod:`tenseg.elastic`, :attr:`Structure.member_properties`).

What the analyses compute with is :meth:`Structure.resolved`, the arrays of all
three layers checked and completed once (:mod:`tenseg.resolved`); the field
checks are :mod:`tenseg._field_checks`.

``with_nodes`` re-checks only the nodes, ``with_force_density`` only the
force densities, and so on.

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
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING, Any, cast

import numpy as np
from numpy.typing import ArrayLike

from ._field_checks import (
    MEMBER_FIELDS,
    by_group,
    check_affine_map,
    check_derived,
    check_materials,
    check_member_field,
    check_nodes,
    check_sections,
    check_zero_lengths,
)
from ._field_checks import frozen as _frozen
from ._fields import data_fields, field_layout, take
from .elastic import MemberProperties, material_arrays, resolve_members
from .errors import StructureError
from .kernels import force_density_law, member_lengths, member_vectors
from .materials import Material
from .resolved import ResolvedStructure
from .sections import Sections
from .supports import Roller, parse_supports
from .topology import Topology
from .validation import check_loads, check_magnitudes

if TYPE_CHECKING:
    import scipy.sparse as sp  # the connectivity matrices; imported where they are built

__all__ = ["Structure", "as_structure", "derived", "parse_supports"]

_AXES = "xyz"
_TOPOLOGY_FIELDS = frozenset({"bars", "strings", "supports", "rollers", "node_names",
                              "bar_names", "string_names"})


def derived(structure: Structure, key: str, factory: Any) -> Any:
    """A quantity computed once per geometry and shared by the structure's copies.

    ``factory()`` is called the first time ``key`` is asked for; the value is
    kept in a cache that every copy of ``structure`` with the same nodes,
    members and supports shares (copies that change only force densities,
    stiffnesses, rest lengths, masses, materials, sections, loads or names),
    so an analysis that needs the equilibrium matrix, the rigid-body basis or
    the rank factorisation computes each once.  Values must depend on nothing
    but the geometry and topology, and must not be modified by their users.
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
        Fixed coordinates: ``(node, "xz")`` pairs, a mapping, a boolean
        ``(d, n)`` mask, and :class:`~tenseg.supports.Roller` items for nodes
        on oblique planes or lines (see :func:`tenseg.supports.split_supports`).
        After construction this attribute is the boolean axis mask and the
        rollers are in :attr:`rollers`.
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
    sections : Sections, CrossSection or array of radii, optional
        Cross-section of every member (:mod:`tenseg.sections`).  With a
        material it gives the stiffness E A / l0 and the mass rho A l where
        those are not given (:mod:`tenseg.elastic`).
    rollers : sequence of Roller, optional
        Oblique supports (also accepted inside ``supports``).

    Notes
    -----
    The object is immutable; ``with_*`` methods return modified copies that
    re-check only what changed.  Construction validates everything and raises
    :class:`StructureError` naming the offending node or member.  The given
    member data are kept as given; :attr:`member_properties` holds them
    completed by the elastic law, and given values that contradict (2.6)
    are an error.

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
    sections: Sections | None = None
    rollers: tuple[Roller, ...] = ()

    if TYPE_CHECKING:
        # Set in __post_init__ and not fields at run time: the checked topology, and the
        # cache of geometry-derived quantities shared by copies (see `derived`).
        _topology: Topology = field(init=False)
        _geometry_cache: dict[str, Any] = field(init=False)

        # What the generated __init__ accepts; the fields above hold the checked values.
        def __init__(
            self,
            nodes: ArrayLike,
            bars: ArrayLike = ...,
            strings: ArrayLike = ...,
            supports: Any = None,
            loads: ArrayLike | None = None,
            force_density: ArrayLike | None = None,
            stiffness: ArrayLike | None = None,
            rest_length: ArrayLike | None = None,
            mass: ArrayLike | None = None,
            materials: Material | Iterable[Material | None] | None = None,
            node_names: Sequence[str] | None = None,
            bar_names: Sequence[str] | None = None,
            string_names: Sequence[str] | None = None,
            sections: Any = None,
            rollers: Iterable[Roller] = (),
        ) -> None: ...

    # ------------------------------------------------------------------ build
    def __post_init__(self) -> None:
        set_ = object.__setattr__
        set_(self, "_geometry_cache", {})
        names = self.node_names
        nodes = check_nodes(self.nodes, None if names is None else
                             (lambda i: f"node {i}" + (f" ({names[i]!r})" if i < len(names)
                                                       else "")))
        set_(self, "nodes", nodes)
        d, n = nodes.shape
        topo = Topology.build(d, n, self.bars, self.strings, self.supports, self.rollers,
                              self.node_names, self.bar_names, self.string_names)
        self._adopt_topology(topo)
        self._check_lengths()
        set_(self, "loads", self._check_loads(self.loads))
        m, label = self.n_members, self.member_label
        for name in MEMBER_FIELDS:
            set_(self, name, check_member_field(name, getattr(self, name), m, label))
        set_(self, "materials", check_materials(self.materials, m, label))
        set_(self, "sections", check_sections(self.sections, m, label))
        self._check_law()

    def _adopt_topology(self, topo: Topology) -> None:
        set_ = object.__setattr__
        set_(self, "_topology", topo)
        for name in ("bars", "strings", "supports", "rollers", "node_names", "bar_names",
                     "string_names"):
            set_(self, name, getattr(topo, name))

    def _check_lengths(self) -> None:
        """Zero-length members, relative to the size of the structure (nanometre models work)."""
        if self.n_members:
            _ = self.M  # computing the member vectors checks their lengths

    def _check_loads(self, value: Any) -> np.ndarray | None:
        if value is None:
            return None
        d, n = self.nodes.shape
        return _frozen(check_loads(value, d, n, self._topology.node_label))

    def _check_law(self) -> None:
        """Over-determined member data must satisfy (2.6); computing the law checks it.

        What the law derives (E A / l0, rho A l, sigma from kappa and l0) must
        stay in the range of :func:`tenseg.validation.check_magnitudes` too.
        """
        derives = self.materials is not None and self.sections is not None
        if (self.force_density is not None and self.rest_length is not None) or derives:
            self.__dict__.pop("member_properties", None)
            check_derived(self.member_properties, self.member_label)

    # ------------------------------------------------------------- fast copies
    def _copy(self, **changes: Any) -> Structure:
        """A copy with ``changes`` (already validated), sharing the topology and caches."""
        new = object.__new__(Structure)
        set_ = object.__setattr__
        for name in _FIELD_NAMES:
            set_(new, name, changes.get(name, getattr(self, name)))
        topo = changes.get("_topology", self._topology)
        set_(new, "_topology", topo)
        same_supports = topo.supports is self._topology.supports and \
            topo.rollers is self._topology.rollers
        if "nodes" in changes or not same_supports:
            set_(new, "_geometry_cache", {})
        else:
            set_(new, "_geometry_cache", self._geometry_cache)
            for name in ("M", "lengths", "directions", "_material_arrays"):
                if name in self.__dict__:
                    new.__dict__[name] = self.__dict__[name]
        return new

    def replace(self, **changes: Any) -> Structure:
        """Return a copy with the given fields replaced.

        Only what changes is checked again: new nodes (shape, finiteness,
        zero-length members), new member data (one value per member, ranges,
        the elastic law), new loads, supports or names.  Members (``bars``,
        ``strings``) that change rebuild and re-check the topology.
        """
        fields = _FIELD_SET
        unknown = set(changes) - fields
        if unknown:
            raise StructureError(f"Structure has no field(s) {sorted(unknown)}")
        if "bars" in changes or "strings" in changes:
            current = {f: getattr(self, f) for f in fields if f not in ("supports", "rollers")}
            current["supports"] = self._support_spec()
            # the names of a member group that changes go with the old members
            if "bars" in changes and "bar_names" not in changes:
                current["bar_names"] = None
            if "strings" in changes and "string_names" not in changes:
                current["string_names"] = None
            current.update(changes)
            return Structure(**current)
        out: dict[str, Any] = {}
        if "nodes" in changes:
            out["nodes"] = self._new_nodes(changes["nodes"])
        if _TOPOLOGY_FIELDS & set(changes):
            topo = self._topology
            if "supports" in changes or "rollers" in changes:
                sup = changes.get("supports", self.supports)
                rol = changes.get("rollers", self.rollers if "supports" not in changes else ())
                topo = topo.with_supports(sup, rol)
            names = {short: changes[f"{short[:-1]}_names"] for short in ("nodes", "bars",
                     "strings") if f"{short[:-1]}_names" in changes}
            if names:
                topo = topo.with_names(**names)
            out["_topology"] = topo
            for name in _TOPOLOGY_FIELDS:
                out[name] = getattr(topo, name)
        new = self._copy(**out)
        if "loads" in changes:
            object.__setattr__(new, "loads", new._check_loads(changes["loads"]))
        m, label = new.n_members, new.member_label
        for name in MEMBER_FIELDS:
            if name in changes:
                object.__setattr__(new, name, check_member_field(name, changes[name], m, label))
        if "materials" in changes:
            object.__setattr__(new, "materials", check_materials(changes["materials"], m, label))
            new.__dict__.pop("_material_arrays", None)
        if "sections" in changes:
            object.__setattr__(new, "sections", check_sections(changes["sections"], m, label))
        member_change = set(changes) & {*MEMBER_FIELDS, "materials", "sections"}
        if "nodes" in out and not member_change and new._overdetermined():
            # The law ties sigma to the geometry: moved nodes give new force densities (2.6).
            l0 = cast(np.ndarray, new.rest_length)  # given: _overdetermined
            sigma = force_density_law(new._law_stiffness(), l0, new.lengths, new.is_bar)
            check_magnitudes(sigma, "force density (from the elastic law (2.6))",
                             new.member_label)
            object.__setattr__(new, "force_density", _frozen(sigma))
        elif member_change or "nodes" in out:
            new._check_law()
        return new

    def _overdetermined(self) -> bool:
        return self.force_density is not None and self.rest_length is not None and (
            self.stiffness is not None or (self.sections is not None
                                           and self.materials is not None))

    def _law_stiffness(self) -> np.ndarray:
        if self.stiffness is not None:
            return self.stiffness
        E, _, _ = self._material_arrays
        return E * self.sections.area / self.rest_length  # type: ignore[union-attr]

    def _support_spec(self) -> list[Any]:
        spec: list[Any] = [(int(i), "".join(_AXES[c] for c in np.flatnonzero(self.supports[:, i])))
                           for i in np.flatnonzero(self.supports.any(axis=0))]
        return spec + list(self.rollers)

    # --------------------------------------------------------------- labels
    def _node_label(self, i: int) -> str:
        names = self.node_names
        return f" ({names[i]!r})" if names is not None and i < len(names) else ""

    def member_label(self, k: int) -> str:
        """Human-readable name of member ``k`` (bars first): ``"bar 2"``, ``"string 5 ('s5')"``."""
        return self._topology.member_label(k)

    # ----------------------------------------------------------------- sizes
    @property
    def topology(self) -> Topology:
        """The validated topology shared by copies (:class:`~tenseg.topology.Topology`)."""
        return self._topology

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
        return self._topology.n_bars

    @property
    def n_strings(self) -> int:
        """Number of strings m_s."""
        return self._topology.n_strings

    @property
    def n_members(self) -> int:
        """Number of members m = m_b + m_s."""
        return self._topology.n_members

    @property
    def n_rigid_modes(self) -> int:
        """Rigid-body modes of the free structure: 3 in the plane, 6 in space."""
        return 3 if self.dim == 2 else 6

    # ------------------------------------------------------------ topology
    @property
    def members(self) -> np.ndarray:
        """All members as index pairs, shape (m, 2), bars first."""
        return self._topology.members

    @property
    def is_bar(self) -> np.ndarray:
        """Boolean mask of length m, True for bars."""
        return self._topology.is_bar

    @property
    def C_b(self) -> sp.csr_matrix:
        """Bar connectivity matrix C_B, sparse (m_b, n), -1 at the start node, +1 at the end."""
        return self._topology.C_b

    @property
    def C_s(self) -> sp.csr_matrix:
        """String connectivity matrix C_S, sparse (m_s, n)."""
        return self._topology.C_s

    @property
    def C(self) -> sp.csr_matrix:
        """Connectivity matrix C = [C_B; C_S], sparse (m, n); ``C 1_n = 0``."""
        return self._topology.C

    @property
    def bars_per_node(self) -> np.ndarray:
        """Number of bars meeting at each node, shape (n,)."""
        return self._topology.bars_per_node

    @property
    def class_k(self) -> int:
        """Class k: the largest number of bars meeting at a node (Sec. 1.4.1).

        1 when no two bars share a node; 0 for a structure without bars.
        """
        return self._topology.class_k

    @property
    def free_dofs(self) -> np.ndarray:
        """Indices into ``vec(N)`` of the coordinates not fixed by (axis) supports.

        With rollers the free coordinates are oblique: use :meth:`restrict`
        and :meth:`expand`.
        """
        return self._topology.free_dofs

    @property
    def n_free(self) -> int:
        """Number of free coordinates n_f."""
        return self._topology.n_free

    def restrict(self, V: Any) -> np.ndarray:
        """Nodal vectors (d, n) to the free coordinates (:meth:`Topology.restrict`)."""
        return self._topology.restrict(V)

    def expand(self, z: Any) -> np.ndarray:
        """Free coordinates to nodal vectors (d, n), zero along fixed directions."""
        return self._topology.expand(z)

    # ------------------------------------------------------------ geometry
    @cached_property
    def M(self) -> np.ndarray:
        """Member vectors M = N C^T = [B S], shape (d, m) (eq. 2.3).

        Computed on first use, with the lengths; a member of zero length
        raises :class:`StructureError` here (at construction, or at the first
        use of the geometry of a copy made by :meth:`with_nodes`).
        """
        M = _frozen(member_vectors(self.nodes, self.members))
        if M.shape[1]:
            length = _frozen(member_lengths(M))
            check_zero_lengths(self.nodes, length, self.members, self.member_label,
                               self._topology.member_path)
            self.__dict__["lengths"] = length
        return M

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
        if "M" not in self.__dict__ and self.n_members:
            _ = self.M  # sets the lengths too, after the zero-length check
            return self.__dict__["lengths"]
        return _frozen(member_lengths(self.M))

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

    @cached_property
    def _material_arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(E, rho, yield strength) per member, nan where a member has no material."""
        return material_arrays(self.materials, self.n_members)

    @cached_property
    def member_properties(self) -> MemberProperties:
        """Member data completed by the elastic law (:mod:`tenseg.elastic`).

        Force density, stiffness, rest length and mass of every member, from
        the given values, the materials and sections (E A / l0, rho A l) and
        (2.6)-(2.7), with ``nan`` where a value cannot be known, and the
        source of each quantity.
        """
        E, rho, fy = self._material_arrays
        area = None if self.sections is None else self.sections.area
        return resolve_members(
            self.lengths, self.is_bar, force_density=self.force_density,
            stiffness=self.stiffness, rest_length=self.rest_length, mass=self.mass,
            area=area, youngs_modulus=E, density=rho, yield_strength=fy,
            label=self.member_label)

    def resolved(self) -> ResolvedStructure:
        r"""The arrays the analyses compute with, built once (:mod:`tenseg.resolved`).

        The connectivity :math:`\mathbf C` (Sec. 2.1), the member vectors
        :math:`\mathbf M = \mathbf N\mathbf C^T` (2.3) and lengths, the free and
        fixed coordinates, the loads, and the member data completed by the elastic
        law (2.6)-(2.7) (:attr:`member_properties`).  Built on the first call and
        kept on this object: a copy (``with_*``) resolves its own, sharing the
        cache of geometry-derived quantities when it keeps the nodes, members and
        supports.

        >>> from tenseg.topologies import planar_cross
        >>> s = planar_cross()
        >>> s.resolved() is s.resolved(), s.resolved().n_free
        (True, 8)
        """
        try:
            return cast(ResolvedStructure, self.__dict__["_resolved"])
        except KeyError:
            pass
        topo, props = self._topology, self.member_properties
        value = ResolvedStructure(
            dim=self.dim, n_nodes=self.n_nodes, n_bars=topo.n_bars, n_strings=topo.n_strings,
            n_members=topo.n_members, nodes=self.nodes, members=self.members,
            is_bar=self.is_bar, C=topo.C, M=self.M, lengths=self.lengths,
            directions=self.directions, topology=topo, supports=topo.supports,
            has_rollers=topo.has_rollers, n_free=topo.n_free, loads=self.loads,
            force_density=props.force_density, stiffness=props.stiffness,
            rest_length=props.rest_length, mass=props.mass, properties=props,
            member_label=topo.member_label, node_label=topo.node_label,
            cache=self._geometry_cache)
        self.__dict__["_resolved"] = value
        return value

    @property
    def total_mass(self) -> float:
        """Sum of the member masses (given, or rho A l), kg."""
        return float(self.member_properties.require(
            "mass", "give masses, or materials and sections (with_materials, with_sections)"
        ).sum())

    # ------------------------------------------------------------ copies
    def with_nodes(self, nodes: Any) -> Structure:
        """Copy with a new node matrix of the same shape.

        The topology is shared and only the nodes are checked: their shape
        and finiteness now, the zero-length test of the members at the first
        use of the geometry (member vectors or lengths; every analysis starts
        there), so that the copy costs about as much as the node array.  When
        the member data determine the force densities through the elastic law
        (rest lengths with stiffnesses, or with materials and sections, and
        force densities), the force densities are those of the law at the new
        geometry.
        """
        if self._overdetermined():
            return self.replace(nodes=nodes)
        return self._copy(nodes=self._new_nodes(nodes))

    def _new_nodes(self, nodes: Any) -> np.ndarray:
        new = check_nodes(nodes, self._topology.node_label)
        if new.shape != self.nodes.shape:
            raise StructureError(
                f"new nodes have shape {new.shape}; expected {self.nodes.shape} (changing "
                "the number of nodes needs a new Structure)", path=("nodes",))
        return new

    def with_force_density(self, force_density: Any) -> Structure:
        """Copy with force densities sigma (bars first, tension positive)."""
        return self.replace(force_density=force_density)

    def with_stiffness(self, stiffness: Any = None, *, bars: Any = None,
                       strings: Any = None) -> Structure:
        """Copy with axial stiffnesses: one array for all members, or per group.

        ``with_stiffness(bars=5.0, strings=2.0)`` sets every bar to 5 N/m and
        every string to 2 N/m.
        """
        return self.replace(stiffness=self._by_group("stiffness", stiffness, bars, strings))

    def with_rest_length(self, rest_length: Any) -> Structure:
        """Copy with member rest lengths l0 (bars first)."""
        return self.replace(rest_length=rest_length)

    def with_mass(self, mass: Any) -> Structure:
        """Copy with member masses, kg (bars first; one value for all)."""
        return self.replace(mass=mass)

    def with_materials(self, material: Material | Sequence[Material | None] | None = None, *,
                       bars: Material | None = None, strings: Material | None = None
                       ) -> Structure:
        """Copy with materials: one for all members, one per member, or per group."""
        return self.replace(materials=self._by_group("materials", material, bars, strings))

    def with_sections(self, sections: Any = None, *, bars: Any = None, strings: Any = None
                      ) -> Structure:
        """Copy with cross-sections: a :class:`~tenseg.sections.Sections`, a
        :class:`~tenseg.sections.CrossSection` for all members, radii (solid), or
        ``bars=`` / ``strings=`` groups of either.

        >>> from tenseg.sections import CrossSection
        >>> from tenseg.topologies import planar_cross
        >>> s = planar_cross().with_sections(bars=CrossSection(0.01), strings=0.002)
        >>> [round(float(r), 4) for r in s.sections.radius[[0, 2]]]
        [0.01, 0.002]
        """
        return self.replace(sections=self._by_group("sections", sections, bars, strings))

    def _by_group(self, what: str, value: Any, bars: Any, strings: Any) -> Any:
        return by_group(what, value, bars, strings, self.n_bars, self.n_strings)

    def with_supports(self, supports: Any) -> Structure:
        """Copy with new supports (axis pairs, masks and Rollers; see :mod:`tenseg.supports`)."""
        return self.replace(supports=supports)

    def with_loads(self, loads: Any) -> Structure:
        """Copy with external nodal loads W, shape (d, n) (or ``None``)."""
        return self.replace(loads=loads)

    def with_names(self, *, nodes: Sequence[str] | None = None,
                   bars: Sequence[str] | None = None,
                   strings: Sequence[str] | None = None) -> Structure:
        """Copy with node, bar and/or string names."""
        changes: dict[str, Any] = {}
        for key, value in (("node_names", nodes), ("bar_names", bars),
                           ("string_names", strings)):
            if value is not None:
                changes[key] = tuple(value)
        return self.replace(**changes) if changes else self

    def dual(self) -> Structure:
        r"""The dual structure (Sec. 2.4.2): bars become strings and strings bars.

        See :func:`tenseg.transforms.dual`.
        """
        mb = self.n_bars
        swap = np.concatenate([np.arange(mb, self.n_members), np.arange(mb)])
        changes: dict[str, Any] = {
            "bars": self.strings, "strings": self.bars,
            "bar_names": self.string_names, "string_names": self.bar_names,
        }
        for f in data_fields(type(self)):
            value = getattr(self, f.name)
            if value is not None and field_layout(f.name, type(self), self) == "member":
                changes[f.name] = take(value, swap)
        if self.force_density is not None:
            changes["force_density"] = -changes["force_density"]
            if self.rest_length is not None and (self.stiffness is not None or (
                    self.sections is not None and self.materials is not None)):
                # -Sigma and the old rest lengths contradict (2.6): the rest lengths follow
                changes["rest_length"] = None
        if self.loads is not None:
            changes["loads"] = -self.loads
        return self.replace(**changes)

    def affine(self, T: Any = None, t: Any = None) -> Structure:
        r"""Apply the affine node map N -> T N + t 1^T of Sec. 2.4.1.

        See :func:`tenseg.transforms.affine`.
        """
        d = self.dim
        Tm, tv = check_affine_map(T, t, d)
        changes: dict[str, Any] = {"nodes": Tm @ self.nodes + tv[:, None], "loads": None}
        if self.loads is not None and np.allclose(Tm.T @ Tm, np.eye(d), atol=1e-12):
            changes["loads"] = Tm @ self.loads
        if self.rollers:
            # a fixed direction f (f . u = 0) maps to T^-T f: the rows F become F T^-1
            Tinv = np.linalg.inv(Tm)
            changes["rollers"] = tuple(Roller(r.node, r.fixed @ Tinv) for r in self.rollers)
        return self.replace(**changes)

    # ------------------------------------------------------------- misc
    def __repr__(self) -> str:
        extra = []
        if self.supports.any() or self.rollers:
            n_fixed = int(self.supports.sum()) + sum(r.fixed.shape[0] for r in self.rollers)
            extra.append(f"{n_fixed} fixed coordinates")
        if self.force_density is not None:
            extra.append("force densities")
        if self.stiffness is not None:
            extra.append("stiffness")
        if self.sections is not None:
            extra.append("sections")
        tail = (", " + ", ".join(extra)) if extra else ""
        return (f"Structure(dim={self.dim}, nodes={self.n_nodes}, bars={self.n_bars}, "
                f"strings={self.n_strings}, class_k={self.class_k}{tail})")

    def _repr_html_(self) -> str:
        """The notebook view: a summary table and a picture (:mod:`tenseg.plot.notebook`)."""
        from .plot.notebook import structure_html

        return structure_html(self)

    def _repr_png_(self) -> bytes | None:
        """The notebook picture as PNG bytes (:mod:`tenseg.plot.notebook`)."""
        from .plot.notebook import structure_png

        return structure_png(self)

    @classmethod
    def from_points(cls, points: Iterable[Sequence[float]], **kwargs: Any) -> Structure:
        """Build from a list of points (one node per row) instead of the node matrix."""
        return cls(np.asarray(list(points), dtype=float).T, **kwargs)



_FIELD_NAMES = tuple(f.name for f in dataclasses.fields(Structure))
_FIELD_SET = frozenset(_FIELD_NAMES)
